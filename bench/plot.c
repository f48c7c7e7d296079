/* plot.c: the benchmark's gnuplot figures (bench_plot, bench.h). */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bench_impl.h"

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
#include <stdarg.h>
static bench_result fail_plot(bench *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(b->err, sizeof b->err, fmt, ap);
    va_end(ap);
    return BENCH_ERR_PLOT; /* not kept as the handle's status: the rows are fine */
}

static volatile sig_atomic_t plot_signal = 0;
static void note_signal(int sig) { plot_signal = sig; }
static const char *const plot_files[] = {
    "bench.dat", "short_plan.dat", "short_thesis.dat", "short_tuned.dat", "long_plan.dat", "long_thesis.dat",
    "long_tuned.dat", "bench.gp", "landing_time.png", "misalignment.png", "path_short.png", "path_long.png",
    "speeds_short.png", "speeds_long.png", "robust.dat", "robust_eps.png", "robust_time.png"};
#define NPLOT_FILES (int)(sizeof plot_files / sizeof plot_files[0])

static int write_trace(const char *dir, const char *name, const bench_trace *tr)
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
static int draw(const char *tdir, const bench *b, const char *tuned_legend, char *err, size_t errlen)
{
    const bench_row *rows = b->rows;
    int n = b->nrows, ishort = b->ishort, ilong = b->ilong, tuned = b->tuned != NULL, rob = b->nplants > 0;
    double tol = b->setup.task.landing_tolerance;
    char path[4200];
    snprintf(path, sizeof path, "%s/bench.dat", tdir);
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "%.900s: cannot write", path);
        return -1;
    }
    fprintf(f, "# d0 T_rigid T_opt T_thesis eps_thesis_mm T_tuned eps_tuned_mm dev_tuned_mm\n");
    for (int i = 0; i < n; i++)
        fprintf(f, "%g %g %g %g %g %g %g %g\n", rows[i].d0, rows[i].T_rigid, rows[i].T_opt, rows[i].th.T_land,
                1e3 * rows[i].th.eps, rows[i].tu.T_land, 1e3 * rows[i].tu.eps, 1e3 * rows[i].tu.dev);
    int bad = ferror(f);
    if (fclose(f) || bad) {
        snprintf(err, errlen, "%.900s: write failed", path);
        return -1;
    }
    snprintf(path, sizeof path, "%s/robust.dat", tdir);
    f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "%.900s: cannot write", path);
        return -1;
    }
    fprintf(f, "# d0 worst_eps_mm(thesis untuned tuned) worst_T_land/T_opt(thesis untuned tuned), over %d plants\n",
            b->nplants);
    for (int i = 0; i < n; i++)
        fprintf(f, "%g %g %g %g %g %g %g\n", rows[i].d0, 1e3 * rows[i].rob_eps[0], 1e3 * rows[i].rob_eps[1],
                1e3 * rows[i].rob_eps[2], rows[i].rob_trel[0], rows[i].rob_trel[1], rows[i].rob_trel[2]);
    bad = ferror(f);
    if (fclose(f) || bad) {
        snprintf(err, errlen, "%.900s: write failed", path);
        return -1;
    }
    const int pick[2] = {ishort, ilong};
    const char *tag[2] = {"short", "long"};
    for (int k = 0; k < 2; k++) {
        const bench_trace *tr[3] = {&rows[pick[k]].tr_plan, &rows[pick[k]].tr_th, &rows[pick[k]].tr_tu};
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
               "'' u 1:4 w lp lw 2 pt 9 t 'thesis fuzzy controller'%s%s%s\n",
            tuned ? ", '' u 1:6 w lp lw 2 pt 11 t '" : "", tuned ? tuned_legend : "", tuned ? "'" : "");
    fprintf(f, "set output 'misalignment.png'\nset title 'Touch-down misalignment eps = x_c - x_s'\n"
               "set ylabel 'eps [mm]'\nset key inside top right box opaque\nset yrange [%g:%g]\n"
               "plot %g w filledcurves y1=%g fc rgb '#d8f0d8' fs solid 0.5 t 'twistlock float (+-%g mm)', "
               "'bench.dat' u 1:5 w lp lw 2 pt 9 t 'thesis fuzzy controller'%s%s%s\n",
            -1.4e3 * tol, 1.4e3 * tol, 1e3 * tol, -1e3 * tol, 1e3 * tol, tuned ? ", '' u 1:7 w lp lw 2 pt 11 t '" : "",
            tuned ? tuned_legend : "", tuned ? "'" : "");
    for (int k = 0; k < 2; k++) {
        fprintf(f, "set output 'path_%s.png'\nset title 'Spreader path in the XZ plane, D0 = %g m'\n"
                   "set xlabel 'x_s [m]'\nset ylabel 'z_s above the container top [m]'\nset key inside bottom right box opaque\nset yrange [*:*]\n"
                   "plot '%s_plan.dat' u 2:3 w l lw 2 t 'time-optimal plan', '%s_thesis.dat' u 2:3 w l lw 2 t "
                   "'thesis fuzzy controller'%s%s%s%s%s, 0 w l lc rgb 'black' dt 2 t 'container top'\n",
                tag[k], rows[pick[k]].d0, tag[k], tag[k], tuned ? ", '" : "", tuned ? tag[k] : "",
                tuned ? "_tuned.dat' u 2:3 w l lw 2 dt 4 t '" : "", tuned ? tuned_legend : "", tuned ? "'" : "");
        fprintf(f, "set output 'speeds_%s.png'\nset title 'Trolley and hoist speeds, D0 = %g m'\n"
                   "set xlabel 't [s]'\nset ylabel 'speed [m/s]'\nset key inside bottom right box opaque\nset yrange [-1.1:1.1]\n"
                   "plot '%s_plan.dat' u 1:4 w l lw 2 lc 1 t 'trolley, plan', '%s_thesis.dat' u 1:4 w l lw 2 lc 2 t "
                   "'trolley, thesis'%s%s%s, '%s_plan.dat' u 1:5 w l lw 2 lc 1 dt 2 t 'hoist, plan', "
                   "'%s_thesis.dat' u 1:5 w l lw 2 lc 2 dt 2 t 'hoist, thesis'%s%s%s\n",
                tag[k], rows[pick[k]].d0, tag[k], tag[k], tuned ? ", '" : "", tuned ? tag[k] : "",
                tuned ? "_tuned.dat' u 1:4 w l lw 2 lc 3 t 'trolley, tuned'" : "", tag[k], tag[k],
                tuned ? ", '" : "", tuned ? tag[k] : "", tuned ? "_tuned.dat' u 1:5 w l lw 2 lc 3 dt 2 t 'hoist, tuned'" : "");
    }
    if (rob) {
        fprintf(f, "set output 'robust_eps.png'\nset title 'Worst touch-down misalignment over %d plants'\n"
                   "set xlabel 'D0 [m]'\nset ylabel 'worst |eps| [mm]'\nset key inside top left box opaque\n"
                   "set yrange [0:*]\n"
                   "plot %g w filledcurves y1=0 fc rgb '#d8f0d8' fs solid 0.5 t 'twistlock float (%g mm)', "
                   "'robust.dat' u 1:2 w lp lw 2 pt 9 t 'thesis fuzzy controller', "
                   "'' u 1:3 w lp lw 2 pt 7 t 'untuned tracking controller'%s\n",
                b->nplants, 1e3 * tol, 1e3 * tol, tuned ? ", '' u 1:4 w lp lw 2 pt 11 t 'tuned tracking controller'" : "");
        fprintf(f, "set output 'robust_time.png'\nset title 'Worst landing time over %d plants, relative to the time optimum'\n"
                   "set ylabel 'worst T_{land} / T_{opt}'\nset yrange [0.9:*]\n"
                   "plot 'robust.dat' u 1:5 w lp lw 2 pt 9 t 'thesis fuzzy controller', "
                   "'' u 1:6 w lp lw 2 pt 7 t 'untuned tracking controller'%s, 1.05 w l lc rgb 'black' dt 2 t '1.05'\n",
                b->nplants, tuned ? ", '' u 1:7 w lp lw 2 pt 11 t 'tuned tracking controller'" : "");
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

/* 0 done, -1 failed (err) */
static int plot(const char *dir, const bench *b, const char *tuned_legend, char *err, size_t errlen)
{
    if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
        snprintf(err, errlen, "gnuplot is not installed (Debian package gnuplot-nox): no plots drawn");
        return -1;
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
    if (draw(tdir, b, tuned_legend, err, errlen))
        goto out;
    for (int i = 0; i < NPLOT_FILES; i++) {
        if (access(tmp[i], F_OK) != 0)
            continue; /* not drawn (the robustness figures without plants) */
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


bench_result bench_plot(bench *b, const char *dir, char *files, size_t fileslen)
{
    if (b->status < 0)
        return b->status;
    if (!b->rows)
        return fail_plot(b, "bench_plot: nothing run yet");
    char legend[256];
    double m = b->setup.plan_margin, mh = b->setup.plan_margin_hoist;
    if (m >= 1.0 && mh >= 1.0)
        snprintf(legend, sizeof legend, "tuned tracking controller (on the time-optimal plan)");
    else if (mh >= 1.0)
        snprintf(legend, sizeof legend, "tuned tracking controller (on its plan at %g of the trolley limits)", m);
    else
        snprintf(legend, sizeof legend, "tuned tracking controller (on its plan at %g / %g of the trolley / hoist limits)",
                 m, mh);
    char err[1024];
    if (plot(dir, b, legend, err, sizeof err))
        return fail_plot(b, "%s", err);
    if (files)
        snprintf(files, fileslen, "%s/{landing_time,misalignment,path_short,path_long,speeds_short,speeds_long%s}.png",
                 dir, b->nplants ? ",robust_eps,robust_time" : "");
    return BENCH_OK;
}
