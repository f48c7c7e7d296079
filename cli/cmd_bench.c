/* rtg bench [CASE] [--d0 LIST] [--fis tuned.fll] [--out bench.csv] [--plot DIR] [-j N] [--set ...]
 *
 * The benchmark across the initial trolley distance D0 on the chapter-7
 * crane (cases/ch7.ini by default): for each D0 the rigid-body lower bound,
 * the time-optimal plan's T, the thesis controller's landing, and the tuned
 * tracking controller's landing and largest deviation from the plan. Prints
 * an aligned table and a performance section, writes the bench CSV of
 * ../shared/interfaces.md (plus touch-down speeds and timings), and with
 * --plot draws PNG figures with gnuplot. Exit 1 when a plan fails or a
 * controller does not land within the landing tolerance (the table says
 * which), 2 for bad input. */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "crane.h"
#include "fuzzy.h"
#include "plan.h"
#include "rtg_cli.h"
#ifdef RTG_HAVE_TUNER
#include "tune.h"
#endif

#ifndef RTG_CASES_DIR
#define RTG_CASES_DIR "cases"
#endif

/* ---- traces for the plots -------------------------------------------- */
typedef struct trace {
    int n, cap;
    int oom; /* a sample could not be recorded */
    double *t, *xs, *zs, *vT, *vl;
} trace;

static void trace_add(trace *tr, double t, const double *x, const double *p_s)
{
    if (tr->n == tr->cap) {
        int cap = tr->cap ? 2 * tr->cap : 1024;
        double **arr[5] = {&tr->t, &tr->xs, &tr->zs, &tr->vT, &tr->vl};
        for (int k = 0; k < 5; k++) {
            double *na = rtg_realloc(*arr[k], (size_t)cap * sizeof(double));
            if (!na) {
                tr->oom = 1;
                return;
            }
            *arr[k] = na;
        }
        tr->cap = cap;
    }
    tr->t[tr->n] = t;
    tr->xs[tr->n] = p_s[0];
    tr->zs[tr->n] = p_s[2];
    tr->vT[tr->n] = x[CRANE_RATE(CRANE_X_T)];
    tr->vl[tr->n] = x[CRANE_RATE(CRANE_L)];
    tr->n++;
}

static void trace_free(trace *tr)
{
    rtg_free(tr->t);
    rtg_free(tr->xs);
    rtg_free(tr->zs);
    rtg_free(tr->vT);
    rtg_free(tr->vl);
    memset(tr, 0, sizeof *tr);
}

static int plan_sample(void *user, const crane_sample *s)
{
    trace_add(user, s->t, s->x, s->p_s);
    return 0;
}

static int fly_sample(void *user, double t, const double *x, const double *u, const double *p_s)
{
    (void)u;
    trace_add(user, t, x, p_s);
    return 0;
}

/* ---- one row ---------------------------------------------------------- */
typedef struct bench_row {
    double d0;
    /* plan */
    int plan_ok;
    char plan_err[1024];
    double T_rigid, T_opt, plan_s;
    /* thesis controller */
    int th_landed, th_within;
    double T_th, eps_th, v_th, u_th, th_s;
    /* tuned controller */
    int tu_run, tu_landed, tu_within;
    double T_tu, eps_tu, dev_tu, v_tu, u_tu, tu_s;
    double T_ref; /* T of the reference the tuned controller flies (planned with the tuner's margin) */
    char err[1024];
    trace tr_plan, tr_th, tr_tu;
    int want_traces;
} bench_row;

typedef struct bench_job {
    const char *case_path;
    int nset;
    const char **sets;
    const char *fis_thesis_text; /* NULL: built-in */
    const char *fis_tuned;       /* NULL: none */
    bench_row *rows;
    int nrows;
    int next;
    pthread_mutex_t lock;
    int tty;
    int done;
} bench_job;

static crane_case *load_case(const bench_job *J, double d0, char *err, size_t errlen)
{
    char d0set[64];
    snprintf(d0set, sizeof d0set, "move.d0=%.17g", d0);
    const char **sets = rtg_malloc((size_t)(J->nset + 1) * sizeof *sets);
    if (!sets) return NULL;
    for (int i = 0; i < J->nset; i++) sets[i] = J->sets[i];
    sets[J->nset] = d0set;
    crane_case *c = crane_case_load(J->case_path, J->nset + 1, sets);
    rtg_free(sets);
    if (c && crane_case_status(c)) snprintf(err, errlen, "%s", crane_case_error(c));
    return c;
}

static void run_row(bench_job *J, bench_row *r)
{
    char err[1024] = "";
    r->T_rigid = r->T_opt = r->T_th = r->eps_th = r->T_tu = r->eps_tu = r->dev_tu = NAN;
    r->v_th = r->u_th = r->v_tu = r->u_tu = r->plan_s = r->th_s = r->tu_s = r->T_ref = NAN;
    crane_case *c = load_case(J, r->d0, err, sizeof err);
    if (!c || crane_case_status(c)) {
        snprintf(r->err, sizeof r->err, "%s", c ? err : "out of memory");
        crane_case_free(c);
        return;
    }
    plan_spec spec;
    fz_fly_opts fo;
#ifdef RTG_HAVE_TUNER
    tune_opts topt;
    tune_opts_default(&topt);
    if (tune_opts_from_case(c, &topt)) {
        snprintf(r->err, sizeof r->err, "%s", crane_case_error(c));
        crane_case_free(c);
        return;
    }
#endif
    if (plan_spec_from_case(c, &spec, err, sizeof err) != PLAN_OK || fz_fly_opts_from_case(c, &fo) ||
        crane_case_check_unused(c)) {
        snprintf(r->err, sizeof r->err, "%s", crane_case_status(c) ? crane_case_error(c) : err);
        crane_case_free(c);
        return;
    }
    /* plan */
    double t0 = rtg_now_s();
    plan *p = plan_create(&spec);
    plan_result pr = p ? plan_status(p) : PLAN_ERR_NOMEM;
    if (pr == PLAN_OPTIMAL) pr = plan_solve(p);
    r->plan_s = rtg_now_s() - t0;
    r->T_rigid = plan_rigid_time(&spec);
    if (pr == PLAN_OPTIMAL) {
        r->plan_ok = 1;
        r->T_opt = plan_get_T(p);
        if (r->want_traces) plan_trajectory(p, plan_sample, &r->tr_plan);
    } else {
        snprintf(r->plan_err, sizeof r->plan_err, "%s", p ? plan_error(p) : "out of memory");
    }
    /* thesis controller */
    fz_engine *e = J->fis_thesis_text ? fz_engine_load(J->fis_thesis_text)
                                      : fz_engine_parse(fz_thesis_fll(), "thesis (built in)");
    if (e && fz_engine_status(e) == FZ_OK) {
        fz_fly_result fr;
        t0 = rtg_now_s();
        fz_result rc = fz_fly(c, e, &fo, r->want_traces ? fly_sample : NULL, &r->tr_th, &fr, err, sizeof err);
        r->th_s = rtg_now_s() - t0;
        if (rc == FZ_OK) {
            r->th_landed = fr.landed;
            r->th_within = fr.within;
            r->T_th = fr.T_land;
            r->eps_th = fr.eps_m;
            r->v_th = fr.v_land_m_s;
            r->u_th = fr.u_land_m_s;
        } else {
            snprintf(r->err, sizeof r->err, "thesis controller: %s", err);
        }
    } else {
        snprintf(r->err, sizeof r->err, "thesis controller: %s", e ? fz_engine_error(e) : "out of memory");
    }
    fz_engine_free(e);
#ifdef RTG_HAVE_TUNER
    /* tuned tracking controller, flying the plan */
    if (J->fis_tuned && r->plan_ok) {
        fz_engine *te = fz_engine_load(J->fis_tuned);
        if (te && fz_engine_status(te) == FZ_OK) {
            tune_fly_result tr;
            tune_fly_opts to;
            tune_fly_opts_default(&to);
            tune_ref *ref = NULL;
            t0 = rtg_now_s();
            /* the controller flies a reference planned with the tuner's
             * authority margin ([tune] plan_margin), as rtg fuzzy does */
            tune_result rc = topt.plan_margin >= 1.0 && topt.plan_margin_hoist >= 1.0
                                 ? tune_ref_create(p, &ref, err, sizeof err)
                                 : tune_ref_plan_margin(&spec, topt.plan_margin, topt.plan_margin_hoist, &ref, err,
                                                        sizeof err);
            if (rc == TUNE_OK) r->T_ref = tune_ref_T(ref);
            t0 = rtg_now_s(); /* the flight alone, not the reference's planning */
            if (rc == TUNE_OK)
                rc = tune_fly(ref, te, NULL, &to, r->want_traces ? fly_sample : NULL, &r->tr_tu, &tr, err, sizeof err);
            r->tu_s = rtg_now_s() - t0;
            tune_ref_free(ref);
            if (rc == TUNE_OK) {
                r->tu_run = 1;
                r->tu_landed = tr.landed;
                r->tu_within = tr.within;
                r->T_tu = tr.T_land;
                r->eps_tu = tr.eps_m;
                r->dev_tu = tr.max_track_dev_m;
                r->v_tu = tr.v_land_m_s;
                r->u_tu = tr.u_land_m_s;
            } else {
                snprintf(r->err, sizeof r->err, "tuned controller: %s", err);
            }
        } else {
            snprintf(r->err, sizeof r->err, "%s", te ? fz_engine_error(te) : "out of memory");
        }
        fz_engine_free(te);
    }
#else
    if (J->fis_tuned) snprintf(r->err, sizeof r->err, "this build has no tuner: the tuned controller was not flown");
#endif
    plan_free(p);
    crane_case_free(c);
}

static void *worker(void *arg)
{
    bench_job *J = arg;
    for (;;) {
        pthread_mutex_lock(&J->lock);
        int k = J->next < J->nrows ? J->next++ : -1;
        pthread_mutex_unlock(&J->lock);
        if (k < 0) break;
        run_row(J, &J->rows[k]);
        pthread_mutex_lock(&J->lock);
        J->done++;
        bench_row *r = &J->rows[k];
        if (J->tty)
            fprintf(stderr, "\rbench: %d/%d moves done", J->done, J->nrows);
        else
            fprintf(stderr, "bench: D0 = %g m done (%d/%d): T_opt %.3f s, thesis %.3f s, tuned %.3f s\n", r->d0,
                    J->done, J->nrows, r->T_opt, r->T_th, r->T_tu);
        pthread_mutex_unlock(&J->lock);
    }
    return NULL;
}

/* ---- LIST parsing: "2,4,6" or "2:10:2" -------------------------------- */
int rtg_parse_list(const char *s, double **out, int *n, char *err, size_t errlen)
{
    *out = NULL;
    *n = 0;
    const char *colon = strchr(s, ':');
    if (colon) {
        double a, b, st;
        char tail;
        if (sscanf(s, "%lf:%lf:%lf%c", &a, &b, &st, &tail) != 3 || !isfinite(a) || !isfinite(b) || !(st > 0.0) ||
            b < a || (b - a) / st > 10000) {
            snprintf(err, errlen, "'%s': expected FROM:TO:STEP with STEP > 0 and TO >= FROM", s);
            return -1;
        }
        int m = (int)floor((b - a) / st + 1e-9) + 1;
        *out = rtg_malloc((size_t)m * sizeof **out);
        if (!*out) return -1;
        for (int i = 0; i < m; i++) (*out)[i] = a + st * i;
        *n = m;
        return 0;
    }
    int cap = 16;
    *out = rtg_malloc((size_t)cap * sizeof **out);
    if (!*out) return -1;
    const char *p = s;
    while (*p) {
        char *end;
        double v = strtod(p, &end);
        if (end == p || !isfinite(v) || (*end && *end != ',')) {
            snprintf(err, errlen, "'%s': expected numbers separated by commas, or FROM:TO:STEP", s);
            rtg_free(*out);
            *out = NULL;
            return -1;
        }
        if (*n == cap) {
            cap *= 2;
            double *nd = rtg_realloc(*out, (size_t)cap * sizeof *nd);
            if (!nd) { rtg_free(*out); *out = NULL; return -1; }
            *out = nd;
        }
        (*out)[(*n)++] = v;
        p = *end ? end + 1 : end;
    }
    if (*n == 0) {
        snprintf(err, errlen, "empty list");
        rtg_free(*out);
        *out = NULL;
        return -1;
    }
    return 0;
}

/* ---- plots -------------------------------------------------------------- */
/* The plot folder's files: data, the gnuplot script, the PNGs. They are
 * drawn in a fresh temporary folder inside DIR (mkdtemp) and each renamed
 * into DIR when all are complete, so a failed run leaves the previous files
 * (or none), never a truncated PNG. SIGINT, SIGTERM and SIGHUP are held
 * while the plots are drawn and moved (half a second): blocked in this
 * thread, so gnuplot inherits the mask and is not killed half-way either,
 * and caught by a handler that only notes them, should another thread
 * (a library's pool) take one; they take effect as soon as the files are in
 * place. Only a rename failing part-way (a full or read-only folder) can
 * leave a mix of new and previous files; the error says so. */
static volatile sig_atomic_t plot_signal = 0;
static void note_signal(int sig) { plot_signal = sig; }
static const char *const plot_files[] = {
    "bench.dat", "short_plan.dat", "short_thesis.dat", "short_tuned.dat", "long_plan.dat", "long_thesis.dat",
    "long_tuned.dat", "bench.gp", "landing_time.png", "misalignment.png", "path_short.png", "path_long.png",
    "speeds_short.png", "speeds_long.png"};
#define NPLOT_FILES (int)(sizeof plot_files / sizeof plot_files[0])

static int write_trace(const char *dir, const char *name, const trace *tr)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.dat", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "# t x_s z_s v_x_T v_l\n");
    for (int i = 0; i < tr->n; i++)
        fprintf(f, "%.4f %.6f %.6f %.6f %.6f\n", tr->t[i], tr->xs[i], tr->zs[i], tr->vT[i], tr->vl[i]);
    int bad = ferror(f);
    return fclose(f) || bad ? -1 : 0;
}

/* draw into the folder tdir; 0 or -1 with err */
static int draw(const char *tdir, const bench_row *rows, int n, int ishort, int ilong, double tol, int tuned,
                char *err, size_t errlen)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/bench.dat", tdir);
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "%.900s: cannot write", path);
        return -1;
    }
    fprintf(f, "# d0 T_rigid T_opt T_thesis eps_thesis_mm T_tuned eps_tuned_mm dev_tuned_mm\n");
    for (int i = 0; i < n; i++)
        fprintf(f, "%g %g %g %g %g %g %g %g\n", rows[i].d0, rows[i].T_rigid, rows[i].T_opt, rows[i].T_th,
                1e3 * rows[i].eps_th, rows[i].T_tu, 1e3 * rows[i].eps_tu, 1e3 * rows[i].dev_tu);
    int bad = ferror(f);
    if (fclose(f) || bad) {
        snprintf(err, errlen, "%.900s: write failed", path);
        return -1;
    }
    const int pick[2] = {ishort, ilong};
    const char *tag[2] = {"short", "long"};
    for (int k = 0; k < 2; k++) {
        const trace *tr[3] = {&rows[pick[k]].tr_plan, &rows[pick[k]].tr_th, &rows[pick[k]].tr_tu};
        const char *what[3] = {"plan", "thesis", "tuned"};
        for (int j = 0; j < 3; j++) {
            char nm[64];
            snprintf(nm, sizeof nm, "%s_%s", tag[k], what[j]);
            if (tr[j]->oom) {
                snprintf(err, errlen, "out of memory recording the D0 = %g m trajectory for the plots",
                         rows[pick[k]].d0);
                return -1;
            }
            if (write_trace(tdir, nm, tr[j])) {
                snprintf(err, errlen, "%.900s/%s.dat: cannot write", tdir, nm);
                return -1;
            }
        }
    }
    snprintf(path, sizeof path, "%s/bench.gp", tdir);
    f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "%.900s: cannot write", path);
        return -1;
    }
    fprintf(f, "set terminal pngcairo size 900,600 font 'Sans,11'\nset grid\nset key top left box opaque\n");
    fprintf(f, "set output 'landing_time.png'\nset title 'Landing time against the initial trolley distance D0'\n"
               "set xlabel 'D0 [m]'\nset ylabel 'time [s]'\nset yrange [0:*]\n"
               "plot 'bench.dat' u 1:2 w lp lw 2 pt 7 t 'rigid-body bound T_{rigid}', "
               "'' u 1:3 w lp lw 2 pt 5 t 'time-optimal plan T_{opt}', "
               "'' u 1:4 w lp lw 2 pt 9 t 'thesis fuzzy controller'%s\n",
            tuned ? ", '' u 1:6 w lp lw 2 pt 11 t 'tuned tracking controller (on its 0.9-margin plan)'" : "");
    fprintf(f, "set output 'misalignment.png'\nset title 'Touch-down misalignment eps = x_c - x_s'\n"
               "set ylabel 'eps [mm]'\nset key inside top right box opaque\nset yrange [%g:%g]\n"
               "plot %g w filledcurves y1=%g fc rgb '#d8f0d8' fs solid 0.5 t 'twistlock float (+-%g mm)', "
               "'bench.dat' u 1:5 w lp lw 2 pt 9 t 'thesis fuzzy controller'%s\n",
            -1.4e3 * tol, 1.4e3 * tol, 1e3 * tol, -1e3 * tol, 1e3 * tol, tuned ? ", '' u 1:7 w lp lw 2 pt 11 t 'tuned tracking controller (on its 0.9-margin plan)'" : "");
    for (int k = 0; k < 2; k++) {
        fprintf(f, "set output 'path_%s.png'\nset title 'Spreader path in the XZ plane, D0 = %g m'\n"
                   "set xlabel 'x_s [m]'\nset ylabel 'z_s above the container top [m]'\nset key inside bottom right box opaque\nset yrange [*:*]\n"
                   "plot '%s_plan.dat' u 2:3 w l lw 2 t 'time-optimal plan', '%s_thesis.dat' u 2:3 w l lw 2 t "
                   "'thesis fuzzy controller'%s%s%s, 0 w l lc rgb 'black' dt 2 t 'container top'\n",
                tag[k], rows[pick[k]].d0, tag[k], tag[k], tuned ? ", '" : "", tuned ? tag[k] : "",
                tuned ? "_tuned.dat' u 2:3 w l lw 2 dt 4 t 'tuned tracking controller (on its 0.9-margin plan)'" : "");
        fprintf(f, "set output 'speeds_%s.png'\nset title 'Trolley and hoist speeds, D0 = %g m'\n"
                   "set xlabel 't [s]'\nset ylabel 'speed [m/s]'\nset key inside bottom right box opaque\nset yrange [-1.1:1.1]\n"
                   "plot '%s_plan.dat' u 1:4 w l lw 2 lc 1 t 'trolley, plan', '%s_thesis.dat' u 1:4 w l lw 2 lc 2 t "
                   "'trolley, thesis'%s%s%s, '%s_plan.dat' u 1:5 w l lw 2 lc 1 dt 2 t 'hoist, plan', "
                   "'%s_thesis.dat' u 1:5 w l lw 2 lc 2 dt 2 t 'hoist, thesis'%s%s%s\n",
                tag[k], rows[pick[k]].d0, tag[k], tag[k], tuned ? ", '" : "", tuned ? tag[k] : "",
                tuned ? "_tuned.dat' u 1:4 w l lw 2 lc 3 t 'trolley, tuned'" : "", tag[k], tag[k],
                tuned ? ", '" : "", tuned ? tag[k] : "", tuned ? "_tuned.dat' u 1:5 w l lw 2 lc 3 dt 2 t 'hoist, tuned'" : "");
    }
    bad = ferror(f);
    if (fclose(f) || bad) {
        snprintf(err, errlen, "%.900s: write failed", path);
        return -1;
    }
    /* gnuplot runs in the folder: the script stays usable where it lands */
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot bench.gp 2>&1", tdir);
    FILE *g = popen(cmd, "r");
    char line[512], first[512] = "";
    while (g && fgets(line, sizeof line, g))
        if (!first[0]) snprintf(first, sizeof first, "%s", line);
    int st = g ? pclose(g) : -1;
    if (st != 0) {
        snprintf(err, errlen, "gnuplot failed on bench.gp: %.300s", first);
        return -1;
    }
    return 0;
}

/* 0 done, 1 skipped (no gnuplot; err says so), -1 failed (err) */
static int plot(const char *dir, const bench_row *rows, int n, int ishort, int ilong, double tol, int tuned,
                char *err, size_t errlen)
{
    if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
        snprintf(err, errlen, "gnuplot is not installed (Debian package gnuplot-nox): no plots drawn; the table and "
                              "CSV are complete");
        return 1;
    }
    if (strchr(dir, '\'')) {
        snprintf(err, errlen, "%.900s: a plot folder name with a ' cannot be passed to gnuplot", dir);
        return -1;
    }
    if (mkdir(dir, 0777) && (errno != EEXIST || access(dir, W_OK))) {
        snprintf(err, errlen, "%.900s: cannot create or write the plot folder: %s", dir, strerror(errno));
        return -1;
    }
    char *tdir = rtg_malloc(strlen(dir) + 32);
    char **tmp = rtg_calloc(NPLOT_FILES, sizeof *tmp);
    int rc = -1, made = 0, held = 0;
    static const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
    struct sigaction prev[3];
    sigset_t old;
    if (!tdir || !tmp) {
        snprintf(err, errlen, "out of memory");
        goto out;
    }
    sprintf(tdir, "%s/.rtg-plot.XXXXXX", dir);
    sigset_t hold;
    sigemptyset(&hold);
    for (int i = 0; i < 3; i++)
        sigaddset(&hold, sigs[i]);
    pthread_sigmask(SIG_BLOCK, &hold, &old);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = note_signal;
    sigemptyset(&sa.sa_mask);
    plot_signal = 0;
    for (int i = 0; i < 3; i++)
        sigaction(sigs[i], &sa, &prev[i]);
    held = 1;
    if (!mkdtemp(tdir)) {
        snprintf(err, errlen, "%.900s: cannot create a temporary folder: %s", dir, strerror(errno));
        goto out;
    }
    made = 1;
    for (int i = 0; i < NPLOT_FILES; i++) {
        tmp[i] = rtg_malloc(strlen(tdir) + strlen(plot_files[i]) + 2);
        if (!tmp[i]) {
            snprintf(err, errlen, "out of memory");
            goto out;
        }
        sprintf(tmp[i], "%s/%s", tdir, plot_files[i]);
    }
    if (draw(tdir, rows, n, ishort, ilong, tol, tuned, err, errlen))
        goto out;
    for (int i = 0; i < NPLOT_FILES; i++) {
        char final[4200];
        snprintf(final, sizeof final, "%s/%s", dir, plot_files[i]);
        if (rename(tmp[i], final)) {
            snprintf(err, errlen, "%.900s: cannot rename the finished file into place: %s%s", final, strerror(errno),
                     i ? " (the files before it in the folder are new, the others previous)" : "");
            goto out;
        }
    }
    rc = 0;
out:
    for (int i = 0; tmp && i < NPLOT_FILES; i++)
        if (tmp[i]) {
            if (made) unlink(tmp[i]); /* what was not renamed */
            rtg_free(tmp[i]);
        }
    if (made) rmdir(tdir);
    rtg_free(tmp);
    rtg_free(tdir);
    if (held) {
        /* the handlers back, the mask back: a signal that came meanwhile ends the run now */
        for (int i = 0; i < 3; i++)
            sigaction(sigs[i], &prev[i], NULL);
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        if (plot_signal) raise(plot_signal);
    }
    return rc;
}

/* ---- performance figures ------------------------------------------------ */
static double median(double *v, int n)
{
    int m = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i])) v[m++] = v[i];
    if (!m) return NAN;
    qsort(v, (size_t)m, sizeof *v, rtg_cmp_double);
    return v[m / 2];
}

static int count_sample(void *u, const crane_sample *s)
{
    (void)s;
    ++*(long *)u;
    return 0;
}

static double sim_speed(void)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/exp6_all_motions.ini", RTG_CASES_DIR);
    const char *sets[] = {"sim.dt_out=0.5"};
    crane_case *c = crane_case_load(path, 1, sets);
    if (!c || crane_case_status(c)) {
        crane_case_free(c);
        return NAN;
    }
    double t[9];
    char err[256];
    for (int i = 0; i < 9; i++) {
        long n = 0;
        double t0 = rtg_now_s();
        crane_simulate_case(c, count_sample, &n, err, sizeof err);
        t[i] = rtg_now_s() - t0;
    }
    double tend = crane_case_sim(c)->t_end;
    crane_case_free(c);
    return tend / median(t, 9);
}

static void fmt(char *buf, size_t n, double v, const char *f)
{
    if (isfinite(v)) snprintf(buf, n, f, v);
    else snprintf(buf, n, "-");
}

int cmd_bench(int argc, char **argv)
{
    const char *out_path = NULL, *plot_dir = NULL, *fis = NULL, *d0s = "2,4,6,8,10,12,14,16", *jobs_s = NULL;
    int jobs = (int)sysconf(_SC_NPROCESSORS_ONLN), no_tuned = 0;
    const rtg_opt opts[] = {{"--out", NULL, &out_path, NULL},  {"--plot", NULL, &plot_dir, NULL},
                            {"--fis", NULL, &fis, NULL},       {"--no-tuned", NULL, NULL, &no_tuned},
                            {"--d0", NULL, &d0s, NULL},        {"--jobs", "-j", &jobs_s, NULL},
                            {NULL, NULL, NULL, NULL}};
    rtg_args args;
    int rc0 = rtg_parse_args("bench", argc, argv, opts, 1, &args);
    if (rc0) return rc0;
    if (jobs_s && rtg_parse_jobs("bench", jobs_s, &jobs)) {
        rtg_args_free(&args);
        return RTG_EXIT_USAGE;
    }
    const char *case_path = args.npos ? args.pos[0] : NULL;
    const char **sets = args.sets;
    int nset = args.nset;
    char default_case[4096], default_fis[4096];
    snprintf(default_case, sizeof default_case, "%s/ch7.ini", RTG_CASES_DIR);
    snprintf(default_fis, sizeof default_fis, "%s/tuned.fll", RTG_CASES_DIR);
    if (!case_path) case_path = default_case;
    if (!fis && !no_tuned && access(default_fis, R_OK) == 0) fis = default_fis;
    char err[1024] = "";
    double *d0 = NULL;
    int n = 0;
    if (rtg_parse_list(d0s, &d0, &n, err, sizeof err)) {
        rtg_args_free(&args);
        return rtg_fail(RTG_EXIT_USAGE, "bench: --d0 %s", err);
    }
    /* validate the case and the controller once, before any work */
    bench_job J = {case_path, nset, sets, NULL, fis, NULL, n, 0, PTHREAD_MUTEX_INITIALIZER, isatty(2), 0};
    {
        crane_case *c = load_case(&J, d0[0], err, sizeof err);
        plan_spec spec;
        fz_fly_opts fo;
        int bad = !c || crane_case_status(c);
#ifdef RTG_HAVE_TUNER
        tune_opts topt;
        tune_opts_default(&topt);
        bad = bad || tune_opts_from_case(c, &topt);
#endif
        bad = bad || plan_spec_from_case(c, &spec, err, sizeof err) != PLAN_OK ||
                  fz_fly_opts_from_case(c, &fo) || crane_case_check_unused(c);
        if (bad) {
            if (c && crane_case_status(c)) snprintf(err, sizeof err, "%s", crane_case_error(c));
            crane_case_free(c);
            rtg_args_free(&args);
            rtg_free(d0);
            return rtg_fail(RTG_EXIT_USAGE, "bench: %s", err);
        }
        crane_case_free(c);
        if (fis) {
            fz_engine *e = fz_engine_load(fis);
            if (!e || fz_engine_status(e)) {
                rtg_fail(RTG_EXIT_USAGE, "bench: %s", e ? fz_engine_error(e) : "out of memory");
                fz_engine_free(e);
                rtg_args_free(&args);
                rtg_free(d0);
                return RTG_EXIT_USAGE;
            }
            fz_engine_free(e);
        }
    }
    J.rows = rtg_calloc((size_t)n, sizeof *J.rows);
    if (!J.rows) {
        rtg_args_free(&args);
        rtg_free(d0);
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }
    int ishort = 0, ilong = 0;
    for (int i = 0; i < n; i++) {
        J.rows[i].d0 = d0[i];
        if (d0[i] < d0[ishort]) ishort = i;
        if (d0[i] > d0[ilong]) ilong = i;
    }
    if (plot_dir) J.rows[ishort].want_traces = J.rows[ilong].want_traces = 1;
    if (jobs > n) jobs = n;
    pthread_t th[256];
    double t_all = rtg_now_s();
    int nth = 0;
    for (int k = 0; k < jobs; k++)
        if (pthread_create(&th[nth], NULL, worker, &J) == 0) nth++;
    if (nth == 0) worker(&J);
    for (int k = 0; k < nth; k++) pthread_join(th[k], NULL);
    t_all = rtg_now_s() - t_all;
    if (J.tty) fputc('\n', stderr);

    /* table */
    double tol = 0.025;
    {
        crane_case *c = load_case(&J, d0[0], err, sizeof err);
        if (c && !crane_case_status(c)) tol = crane_case_move(c)->landing_tolerance;
        crane_case_free(c);
    }
    int failed = 0;
    printf("rtg bench: %s, D0 = %s m%s%s\n\n", case_path, d0s, fis ? ", tuned controller " : "", fis ? fis : "");
    printf("%6s %9s %9s | %9s %9s %8s | %9s %9s %9s %8s\n", "D0", "T_rigid", "T_opt", "T_thesis", "eps_th", "v_th",
           "T_tuned", "eps_tu", "dev_tu", "v_tu");
    printf("%6s %9s %9s | %9s %9s %8s | %9s %9s %9s %8s\n", "[m]", "[s]", "[s]", "[s]", "[mm]", "[m/s]", "[s]", "[mm]",
           "[mm]", "[m/s]");
    for (int i = 0; i < n; i++) {
        bench_row *r = &J.rows[i];
        char a[8][32];
        fmt(a[0], 32, r->T_rigid, "%.3f");
        fmt(a[1], 32, r->T_opt, "%.3f");
        fmt(a[2], 32, r->th_landed ? r->T_th : NAN, "%.3f");
        fmt(a[3], 32, r->th_landed ? 1e3 * r->eps_th : NAN, "%+.2f");
        fmt(a[4], 32, r->th_landed ? r->v_th : NAN, "%.3f");
        fmt(a[5], 32, r->tu_landed ? r->T_tu : NAN, "%.3f");
        fmt(a[6], 32, r->tu_landed ? 1e3 * r->eps_tu : NAN, "%+.2f");
        fmt(a[7], 32, r->tu_run ? 1e3 * r->dev_tu : NAN, "%.2f");
        char vt[32];
        fmt(vt, 32, r->tu_landed ? r->v_tu : NAN, "%.3f");
        printf("%6g %9s %9s | %9s %9s %8s | %9s %9s %9s %8s", r->d0, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], vt);
        if (!r->plan_ok) printf("  plan failed: %s", r->plan_err);
        if (!r->th_within) printf("  thesis: %s", r->th_landed ? "outside the tolerance" : "did not land");
        if (fis && !r->tu_within) printf("  tuned: %s", r->tu_run ? (r->tu_landed ? "outside the tolerance" : "did not land") : "not run");
        if (r->err[0]) printf("  (%s)", r->err);
        printf("\n");
        if (!r->plan_ok || !r->th_within || (fis && !r->tu_within)) failed = 1;
    }
    printf("\nT_rigid: trolley and hoist each bang-coast-bang at their limits, swing ignored (a lower bound).\n"
           "T_opt: time-optimal plan, sway-free at touch-down. eps = x_c - x_s at touch-down; v: vertical\n"
           "touch-down speed. The tuned controller flies a plan made with the tuner's authority margin\n"
           "([tune] plan_margin: 0.9 of the trolley limits; its T is T_ref_tuned in the CSV); dev_tu: the\n"
           "largest distance between its spreader and that plan's.\n");
    /* performance */
    double *tp = rtg_malloc((size_t)n * sizeof *tp), *tt = rtg_malloc((size_t)n * sizeof *tt),
           *tu = rtg_malloc((size_t)n * sizeof *tu);
    int code = failed ? RTG_EXIT_FAIL : RTG_EXIT_OK;
    if (!tp || !tt || !tu) {
        rtg_free(tp);
        rtg_free(tt);
        rtg_free(tu);
        code = rtg_fail(RTG_EXIT_FAIL, "bench: out of memory (nothing written)");
        goto done;
    }
    for (int i = 0; i < n; i++) {
        tp[i] = J.rows[i].plan_s;
        tt[i] = J.rows[i].th_s;
        tu[i] = J.rows[i].tu_s;
    }
    double speed = sim_speed();
    printf("\nperformance (medians over the moves, %d thread%s, wall %.2f s):\n", nth ? nth : 1, nth == 1 ? "" : "s",
           t_all);
    printf("  simulation, thesis experiment 6 (50 s, CVODES rtol 1e-8): %.0f x real time\n", speed);
    printf("  plan time per move:                 %.3f s\n", median(tp, n));
    printf("  closed loop, thesis controller:     %.2f ms\n", 1e3 * median(tt, n));
    if (fis) printf("  closed loop, tuned controller:      %.2f ms\n", 1e3 * median(tu, n));
    rtg_free(tp);
    rtg_free(tt);
    rtg_free(tu);
    /* CSV */
    if (out_path) {
        rtg_out o;
        if (rtg_out_open(&o, out_path, err, sizeof err)) {
            rtg_fail(RTG_EXIT_USAGE, "bench: %s", err);
            code = RTG_EXIT_USAGE;
        } else {
            fprintf(o.f, "d0,T_rigid,T_opt,T_thesis,eps_thesis,T_tuned,eps_tuned,track_dev_tuned,"
                         "v_land_thesis,u_land_thesis,v_land_tuned,u_land_tuned,T_ref_tuned,plan_s,thesis_s,tuned_s\n");
            for (int i = 0; i < n; i++) {
                bench_row *r = &J.rows[i];
                double v[16] = {r->d0,  r->T_rigid, r->T_opt, r->th_landed ? r->T_th : NAN, r->th_landed ? r->eps_th : NAN,
                                r->tu_landed ? r->T_tu : NAN, r->tu_landed ? r->eps_tu : NAN, r->tu_run ? r->dev_tu : NAN,
                                r->th_landed ? r->v_th : NAN, r->th_landed ? r->u_th : NAN, r->tu_landed ? r->v_tu : NAN,
                                r->tu_landed ? r->u_tu : NAN, r->T_ref, r->plan_s, r->th_s, r->tu_s};
                for (int k = 0; k < 16; k++) fprintf(o.f, k ? ",%.10g" : "%.10g", v[k]);
                fprintf(o.f, "\n");
            }
            if (rtg_out_commit(&o, err, sizeof err)) {
                rtg_fail(RTG_EXIT_FAIL, "bench: %s", err);
                code = RTG_EXIT_FAIL;
            }
        }
    }
    if (plot_dir) {
        int pr = plot(plot_dir, J.rows, n, ishort, ilong, tol, fis != NULL, err, sizeof err);
        if (pr > 0) fprintf(stderr, "rtg bench: %s\n", err);
        else if (pr < 0) {
            rtg_fail(RTG_EXIT_FAIL, "bench: %s", err);
            code = RTG_EXIT_FAIL;
        } else
            printf("\nplots: %s/{landing_time,misalignment,path_short,path_long,speeds_short,speeds_long}.png\n",
                   plot_dir);
    }
    if (failed) fprintf(stderr, "rtg bench: some moves did not reach their goal (see the table)\n");
done:
    for (int i = 0; i < n; i++) {
        trace_free(&J.rows[i].tr_plan);
        trace_free(&J.rows[i].tr_th);
        trace_free(&J.rows[i].tr_tu);
    }
    rtg_free(J.rows);
    rtg_args_free(&args);
    rtg_free(d0);
    return code;
}
