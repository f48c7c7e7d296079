/* rtg fit CASE LOG.csv [--set ...] [--from SECONDS] [--out fitted.ini] [--json report.json] [--plot DIR]
 *
 * Calibrates the model from a crane log (model/fit.c): the case replays the
 * log's motors ([inputs] file = LOG, file_from = --from) and the log's
 * spreader columns are the measurements. Prints the fitted parameters with
 * standard errors and the residual RMS per column before and after. */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "crane.h"
#include "rtg_cli.h"

void rtg_motion_note(const crane_case *c)
{
    static const char *const unit[CRANE_NU] = {"m", "m", "deg", "m", "m"};
    for (int i = 0; i < CRANE_NU; i++) {
        crane_motion_fit m;
        if (!crane_case_motion_fit(c, i, &m)) continue;
        double k = i == CRANE_THETA_V ? 180.0 / M_PI : 1.0;
        char nz[64] = "", brake[160] = "held at rest after the log";
        if (fabs(m.end_speed) > 1e-6)
            snprintf(brake, sizeof brake, "the log ends at %.3g %s/s: then braked at the acceleration limit to rest "
                     "and held", m.end_speed * k, unit[i]);
        if (m.noise > 0) snprintf(nz, sizeof nz, ", noise %.3g %s", m.noise * k, unit[i]);
        fprintf(stderr,
                "rtg: log column %s: smoothed with lambda %.3g (%s%s), %.1f degrees of freedom of %d coefficients, "
                "residual RMS %.3g %s over %d samples; fitted peak speed %.4g %s/s at t = %.2f s of the replay, peak "
                "acceleration %.4g %s/s^2 at t = %.2f s%s; %s\n",
                m.column, m.lambda, m.method, nz, m.edf, m.ncoef, m.rms * k, unit[i], m.nsamples, m.peak_vel * k,
                unit[i], m.t_peak_vel, m.peak_acc * k, unit[i], m.t_peak_acc,
                m.clipped ? " (smoothing raised to keep within the limits)" : "", brake);
        if (m.note) fprintf(stderr, "rtg:   %s\n", m.note);
    }
}

static void write_json(FILE *o, const crane_case *c, const crane_fit *f)
{
    rtg_json j;
    rtg_json_init(&j, o);
    rtg_json_object(&j, NULL);
    rtg_json_num(&j, "t_from", f->t_from, 10);
    rtg_json_int(&j, "samples", (long long)f->n);
    rtg_json_int(&j, "iterations", f->iterations);
    rtg_json_num(&j, "chi2", f->chi2, 8);
    rtg_json_num(&j, "dof", f->dof, 8);
    rtg_json_num(&j, "seconds", f->seconds, 4);
    rtg_json_object(&j, "parameters");
    for (int k = 0; k < f->np; k++) {
        rtg_json_object(&j, f->par[k].name);
        rtg_json_num(&j, "value", f->par[k].value, 10);
        rtg_json_num(&j, "se", f->par[k].se, 4);
        rtg_json_num(&j, "initial", f->par[k].initial, 10);
        rtg_json_str(&j, "unit", f->par[k].unit);
        rtg_json_end(&j);
    }
    rtg_json_end(&j);
    rtg_json_object(&j, "smoothing");
    for (int i = 0; i < CRANE_NU; i++) {
        crane_motion_fit m;
        if (!crane_case_motion_fit(c, i, &m)) continue;
        rtg_json_object(&j, m.column);
        rtg_json_str(&j, "method", m.method);
        rtg_json_num(&j, "lambda", m.lambda, 6);
        rtg_json_num(&j, "edf", m.edf, 6);
        rtg_json_num(&j, "residual_rms", m.rms, 6);
        rtg_json_num(&j, "peak_speed", m.peak_vel, 6);
        rtg_json_num(&j, "peak_acc", m.peak_acc, 6);
        rtg_json_bool(&j, "raised_to_limits", m.clipped);
        rtg_json_end(&j);
    }
    rtg_json_end(&j);
    rtg_json_object(&j, "residual_rms");
    for (int q = 0; q < f->ncol; q++) {
        rtg_json_object(&j, f->col[q]);
        rtg_json_num(&j, "before", f->rms_before[q], 6);
        rtg_json_num(&j, "after", f->rms_after[q], 6);
        if (f->sigma[q] > 0) rtg_json_num(&j, "noise", f->sigma[q], 6);
        else rtg_json_null(&j, "noise");
        rtg_json_end(&j);
    }
    rtg_json_end(&j);
    rtg_json_end(&j);
}

static int plot(const char *dir, const crane_fit *f, char *err, size_t errlen)
{
    if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
        snprintf(err, errlen, "gnuplot is not installed (Debian package gnuplot-nox): no plot drawn");
        return 1;
    }
    if (strchr(dir, '\'')) { snprintf(err, errlen, "%s: a plot folder name with a ' cannot be passed to gnuplot", dir); return -1; }
    if (mkdir(dir, 0777) && errno != EEXIST) { snprintf(err, errlen, "%s: cannot create: %s", dir, strerror(errno)); return -1; }
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/fit.dat", dir);
    FILE *d = fopen(path, "w");
    if (!d) { snprintf(err, errlen, "%.900s: cannot write: %s", path, strerror(errno)); return -1; }
    fprintf(d, "# t");
    for (int q = 0; q < f->ncol; q++) fprintf(d, " %s_measured %s_predicted", f->col[q], f->col[q]);
    fprintf(d, "\n");
    for (size_t i = 0; i < f->n; i++) {
        fprintf(d, "%.6f", f->t[i] + f->t_from);
        for (int q = 0; q < f->ncol; q++) fprintf(d, " %.9g %.9g", f->meas[q][i], f->pred[q][i]);
        fprintf(d, "\n");
    }
    fclose(d);
    snprintf(path, sizeof path, "%s/fit.gp", dir);
    FILE *g = fopen(path, "w");
    if (!g) { snprintf(err, errlen, "%.900s: cannot write: %s", path, strerror(errno)); return -1; }
    fprintf(g, "set terminal pngcairo size 900,%d\nset output 'fit.png'\nset multiplot layout %d,1\n", 300 * f->ncol,
            f->ncol);
    for (int q = 0; q < f->ncol; q++)
        fprintf(g, "set xlabel 't [s] (log time)'\nset ylabel '%s [%s]'\nset key top right\nset grid\n"
                   "plot 'fit.dat' u 1:%d w p pt 7 ps 0.6 t 'measured', '' u 1:%d w l lw 2 t 'fitted model'\n",
                f->col[q], q == 3 ? "rad" : "m", 2 + 2 * q, 3 + 2 * q);
    fprintf(g, "unset multiplot\n");
    fclose(g);
    char cmd[PATH_MAX + 64];
    snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot fit.gp 2>&1 >/dev/null", dir);
    if (system(cmd) != 0) { snprintf(err, errlen, "gnuplot failed on %s/fit.gp", dir); return -1; }
    return 0;
}

int cmd_fit(int argc, char **argv)
{
    const char *out_path = NULL, *json_path = NULL, *plot_dir = NULL, *from = NULL;
    const rtg_opt opts[] = {{"--out", NULL, &out_path, NULL}, {"--json", NULL, &json_path, NULL},
                            {"--plot", NULL, &plot_dir, NULL}, {"--from", NULL, &from, NULL},
                            {NULL, NULL, NULL, NULL}};
    rtg_args a;
    int rc0 = rtg_parse_args("fit", argc, argv, opts, 2, &a);
    if (rc0) return rc0;
    if (a.npos < 2) {
        rtg_args_free(&a);
        return rtg_fail(RTG_EXIT_USAGE, "fit: missing CASE or LOG.csv (usage: %s)", rtg_usage("fit"));
    }
    const char *case_path = a.pos[0], *log_path = a.pos[1];
    char abs_log[PATH_MAX];
    if (!realpath(log_path, abs_log)) {
        rtg_args_free(&a);
        return rtg_fail(RTG_EXIT_USAGE, "fit: %s: %s", log_path, strerror(errno));
    }
    if (from) {
        char *end;
        double v = strtod(from, &end);
        if (end == from || *end || !(v == v)) {
            rtg_args_free(&a);
            return rtg_fail(RTG_EXIT_USAGE, "fit: --from %s: expected a time in seconds (the log's t column)", from);
        }
    }
    int nset = a.nset + 2;
    const char **sets = rtg_calloc((size_t)nset, sizeof *sets);
    char s_file[PATH_MAX + 32], s_from[128];
    if (!sets) { rtg_args_free(&a); return rtg_fail(RTG_EXIT_FAIL, "out of memory"); }
    for (int i = 0; i < a.nset; i++) sets[i] = a.sets[i];
    snprintf(s_file, sizeof s_file, "inputs.file=%s", abs_log);
    sets[a.nset] = s_file;
    nset = a.nset + 1;
    if (from) {
        snprintf(s_from, sizeof s_from, "inputs.file_from=%s", from);
        sets[nset++] = s_from;
    }
    crane_case *c = crane_case_load(case_path, nset, sets);
    rtg_free(sets);
    rtg_args_free(&a);
    if (!c) return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    if (!crane_case_status(c)) crane_case_check_unused(c);
    int bad = rtg_case_failed(c);
    if (bad) { crane_case_free(c); return bad; }
    rtg_motion_note(c);
    /* the outputs (their temporaries) before the fit: a bad path, or an output
     * that is an input, costs nothing */
    char err[1024] = "";
    rtg_out oc = {0}, oj = {0};
    if (out_path && rtg_out_open(&oc, out_path, err, sizeof err)) {
        crane_case_free(c);
        return rtg_fail(RTG_EXIT_USAGE, "%s", err);
    }
    if (json_path && rtg_out_open(&oj, json_path, err, sizeof err)) {
        if (out_path) rtg_out_abort(&oc);
        crane_case_free(c);
        return rtg_fail(RTG_EXIT_USAGE, "%s", err);
    }
    crane_fit f;
    crane_result rc = crane_fit_log(c, &f);
    if (rc) {
        int code = rtg_exit_status(RTG_MOD_CRANE, rc);
        rtg_fail(code, "fit %s: %s", log_path, f.msg);
        if (out_path) rtg_out_abort(&oc);
        if (json_path) rtg_out_abort(&oj);
        crane_fit_free(&f);
        crane_case_free(c);
        return code;
    }
    printf("fit of %s from t = %g s: %zu samples, %d iterations, %.2f s\n", log_path, f.t_from, f.n, f.iterations,
           f.seconds);
    printf("%-14s %14s %12s %14s\n", "parameter", "value", "std error", "initial");
    for (int k = 0; k < f.np; k++)
        printf("%-14s %14.6g %12.3g %14.6g  %s\n", f.par[k].name, f.par[k].value, f.par[k].se, f.par[k].initial,
               f.par[k].unit);
    printf("%-14s %14s %12s %14s\n", "residual RMS", "before", "after", "noise");
    for (int q = 0; q < f.ncol; q++)
        printf("%-14s %14.4g %12.4g %14.4g\n", f.col[q], f.rms_before[q], f.rms_after[q], f.sigma[q]);
    int code = RTG_EXIT_OK;
    if (out_path) {
        crane_fit_write_case(c, &f, abs_log, oc.f);
        if (rtg_out_commit(&oc, err, sizeof err)) code = rtg_fail(RTG_EXIT_FAIL, "%s", err);
    }
    if (json_path) {
        if (code) {
            rtg_out_abort(&oj);
        } else {
            write_json(oj.f, c, &f);
            if (rtg_out_commit(&oj, err, sizeof err)) code = rtg_fail(RTG_EXIT_FAIL, "%s", err);
        }
    }
    if (!code && plot_dir) {
        int pr = plot(plot_dir, &f, err, sizeof err);
        if (pr > 0) fprintf(stderr, "rtg: fit: %s\n", err);
        if (pr < 0) code = rtg_fail(RTG_EXIT_FAIL, "fit: %s", err);
    }
    crane_fit_free(&f);
    crane_case_free(c);
    return code;
}
