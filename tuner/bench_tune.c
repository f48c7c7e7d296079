/* bench_tune.c: cost of one objective evaluation and wall time of a full
 * default tuning (not a test).
 * usage: rtg_tune_bench CASE [-j N] [--eval-only] [--fis start.fll] [--out tuned.fll]
 * Prints the planning time, the median of 5 objective evaluations of the
 * starting controller (j threads), the flights per evaluation, and, unless
 * --eval-only, the wall time of tune_run with the case's [tune] settings. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tune.h"

int main(int argc, char **argv)
{
    const char *path = NULL, *out = NULL, *fis = NULL;
    int j = 2, eval_only = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-j") && i + 1 < argc)
            j = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--eval-only"))
            eval_only = 1;
        else if (!strcmp(argv[i], "--fis") && i + 1 < argc)
            fis = argv[++i];
        else if (!strcmp(argv[i], "--out") && i + 1 < argc)
            out = argv[++i];
        else
            path = argv[i];
    }
    crane_case *c = crane_case_load(path, 0, NULL);
    tune_opts o;
    tune_opts_default(&o);
    if (!c || crane_case_status(c) || tune_opts_from_case(c, &o)) {
        fprintf(stderr, "%s\n", c ? crane_case_error(c) : "out of memory");
        return 2;
    }
    o.threads = j;
    o.progress = 1;
    fz_engine *start = fis ? fz_engine_load(fis) : NULL;
    if (fis && (!start || fz_engine_status(start))) {
        fprintf(stderr, "%s\n", start ? fz_engine_error(start) : "out of memory");
        return 2;
    }
    tune *t = tune_create(c, &o, start);
    fz_engine_free(start);
    if (!t || tune_status(t) < 0) {
        fprintf(stderr, "%s\n", t ? tune_error(t) : "out of memory");
        return 1;
    }
    double t0 = rtg_now_s();
    if (tune_plan(t) != TUNE_OK) {
        fprintf(stderr, "%s\n", tune_error(t));
        return 1;
    }
    printf("planning %d + %d moves: %.2f s\n", o.nd0, o.nval, rtg_now_s() - t0);
    double dt[5], J = 0, me = 0;
    for (int k = 0; k < 5; k++) {
        double a = rtg_now_s();
        tune_objective(t, tune_best(t), &J, &me);
        dt[k] = rtg_now_s() - a;
    }
    qsort(dt, 5, sizeof dt[0], rtg_cmp_double);
    printf("one objective evaluation (%d flights, -j %d): median %.1f ms (J = %.6g, max|eps| = %.3f mm)\n",
           o.nd0 * o.nplants, j, 1e3 * dt[2], J, 1e3 * me);
    {
        static tune_fly_result r[512];
        static double d[512];
        static const char *pn[512];
        for (int w = 0; w < 3; w++) {
            int n = tune_fly_set(t, tune_best(t), w, r, d, pn, 512);
            for (int i = 0; i < n; i++)
                printf("%s d0 %5.1f %-24s dev %7.2f mm eps %7.2f mm T_land %7.3f T_plan %7.3f (%+.2f%%)%s\n",
                       w == 0 ? "train" : w == 1 ? "valid" : "robust", d[i], pn[i], 1e3 * r[i].max_track_dev_m,
                       1e3 * r[i].eps_m, r[i].T_land, r[i].T_plan, 100 * (r[i].T_land / r[i].T_plan - 1),
                       r[i].landed ? "" : " NOT LANDED");
        }
    }
    if (!eval_only) {
        double a = rtg_now_s();
        tune_result r = tune_run(t);
        double w = rtg_now_s() - a;
        printf("full tuning (-j %d, %d + %d evaluations budget): %s, %ld evaluations, wall %.1f s "
               "(%.1f ms per evaluation), J %.6g -> %.6g\n",
               j, o.global_maxeval, o.local_maxeval, tune_result_to_string(r), tune_evaluations(t), w,
               1e3 * tune_seconds_per_eval(t), tune_start_objective(t), tune_best_objective(t));
        if (out) {
            FILE *f = fopen(out, "w");
            if (f) {
                tune_write_fll(t, f);
                fclose(f);
            }
        }
    }
    tune_free(t);
    crane_case_free(c);
    return 0;
}
