/* bench_fuzzy.c: timing of the thesis controller (not a test).
 * usage: bench_fuzzy CH7.ini [runs]
 * Prints the median wall time of one closed-loop D0 = 10 m flight (target
 * < 20 ms) and of one inference of the thesis controller with the exact
 * centroid (target < 2 us), over a fixed pseudo-random set of inputs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "crane.h"
#include "fuzzy.h"

int main(int argc, char **argv)
{
    if (argc < 2)
        return 2;
    int runs = argc > 2 ? atoi(argv[2]) : 21;
    if (runs < 1 || runs > 1000)
        runs = 21;
    fz_engine *e = fz_engine_parse(fz_thesis_fll(), "thesis.fll");
    const char *sets[1] = {"move.d0=10"};
    crane_case *c = crane_case_load(argv[1], 1, sets);
    fz_fly_opts o;
    if (fz_engine_status(e) || crane_case_status(c) || fz_fly_opts_from_case(c, &o)) {
        fprintf(stderr, "set-up failed\n");
        return 1;
    }
    fz_task task;
    fz_task_from_case(c, &task);
    double t[1000];
    fz_fly_result r;
    char err[256];
    o.rk4 = 0; /* first CVODES per period, then the default RK4 */
    for (int i = 0; i < runs; i++) {
        double t0 = rtg_now_s();
        fz_fly(&task, e, NULL, &o, NULL, NULL, &r, err, sizeof err);
        t[i] = rtg_now_s() - t0;
    }
    qsort(t, (size_t)runs, sizeof *t, rtg_cmp_double);
    printf("closed loop D0 = 10 m, CVODES per period: median %.2f ms over %d runs (%ld periods, T_land %.3f s, "
           "eps %.3f mm)\n", 1e3 * t[runs / 2], runs, r.nperiods, r.T_land, 1e3 * r.eps_m);
    o.rk4 = 1;
    for (int i = 0; i < runs; i++) {
        double t0 = rtg_now_s();
        fz_fly(&task, e, NULL, &o, NULL, NULL, &r, err, sizeof err);
        t[i] = rtg_now_s() - t0;
    }
    qsort(t, (size_t)runs, sizeof *t, rtg_cmp_double);
    printf("closed loop D0 = 10 m, RK4 per period: median %.2f ms over %d runs (%ld periods, T_land %.3f s, "
           "eps %.3f mm)\n", 1e3 * t[runs / 2], runs, r.nperiods, r.T_land, 1e3 * r.eps_m);
    /* inference */
    enum { NIN = 4096 };
    static double in[NIN][5];
    unsigned long long s = 12345;
    for (int k = 0; k < NIN; k++)
        for (int i = 0; i < 5; i++) {
            s = s * 6364136223846793005ULL + 1442695040888963407ULL;
            double u = (double)(s >> 11) / 9007199254740992.0, lo, hi;
            fz_engine_input_range(e, i, &lo, &hi);
            in[k][i] = i == 4 ? (u < 0.5 ? 0.0 : 50.0) : lo + (hi - lo) * u;
        }
    double out[2], sink = 0.0, ti[15];
    for (int rep = 0; rep < 15; rep++) {
        double t0 = rtg_now_s();
        for (int k = 0; k < NIN; k++) {
            fz_engine_process(e, in[k], out);
            sink += out[0];
        }
        ti[rep] = (rtg_now_s() - t0) / NIN;
    }
    qsort(ti, 15, sizeof *ti, rtg_cmp_double);
    printf("one inference (exact centroid): median %.3f us (checksum %.6g)\n", 1e6 * ti[7], sink);
    fz_engine_set_centroid(e, FZ_CENTROID_DISCRETE);
    double t0 = rtg_now_s();
    for (int k = 0; k < 256; k++)
        fz_engine_process(e, in[k], out);
    printf("one inference (discretised centroid, N = %d): %.3f us\n", fz_engine_resolution(e, 0),
           1e6 * (rtg_now_s() - t0) / 256);
    fz_engine_free(e);
    crane_case_free(c);
    return 0;
}
