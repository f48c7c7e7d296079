/* bench_geom: median wall time per pose of the exact rotational hoist,
 * method [a] (one relaxed cable, D-H) and method [b] (least squares, NLopt),
 * over a fixed set of poses in the thesis's range (l = 4..10 m, r = 0.5..3 m,
 * alpha = 5..85 deg, theta_s = -30..30 deg). Targets: [a] < 1 ms, [b] < 20 ms.
 * usage: bench_geom [REPEATS]   (default 5 timings of each pose) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "crane.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    if (reps < 1)
        reps = 1;
    enum { NP = 7 * 6 * 5 * 7 };
    static crane_geom_pose poses[NP];
    int n = 0;
    for (double l = 4; l <= 10; l += 1)
        for (double r = 0.5; r <= 3.0; r += 0.5)
            for (double al = 5; al <= 85; al += 20)
                for (double th = -30; th <= 30; th += 10) {
                    crane_geom_pose p = {1.765, 4.938, l, r, al * M_PI / 180, th * M_PI / 180};
                    if (crane_geom_check(&p, NULL, NULL, 0) == CRANE_OK && n < NP)
                        poses[n++] = p;
                }
    double *t[3];
    for (int m = 0; m < 3; m++)
        t[m] = malloc(sizeof(double) * (size_t)n);
    if (!t[0] || !t[1] || !t[2])
        return 1;
    volatile double sink = 0.0;
    int fails = 0;
    for (int i = 0; i < n; i++) {
        double best[3] = {INFINITY, INFINITY, INFINITY};
        for (int k = 0; k < reps; k++) {
            crane_geom_hoist h;
            crane_geom_ext e;
            double t0 = rtg_now_s();
            fails += crane_geom_hoist_exact(&poses[i], &h) != CRANE_OK;
            double t1 = rtg_now_s();
            fails += crane_geom_ext_a(&poses[i], CRANE_GEOM_DH, &e) != CRANE_OK;
            double t2 = rtg_now_s();
            sink += e.e[3];
            fails += crane_geom_ext_b(&poses[i], &e) != CRANE_OK;
            double t3 = rtg_now_s();
            sink += e.delta + h.q;
            best[0] = fmin(best[0], t1 - t0);
            best[1] = fmin(best[1], t2 - t1);
            best[2] = fmin(best[2], t3 - t2);
        }
        for (int m = 0; m < 3; m++)
            t[m][i] = best[m];
    }
    const char *names[3] = {"exact hoist", "method [a]", "method [b]"};
    const double target[3] = {1e-3, 1e-3, 20e-3};
    printf("%d poses, best of %d runs each; median and largest time per pose:\n", n, reps);
    for (int m = 0; m < 3; m++) {
        qsort(t[m], (size_t)n, sizeof(double), rtg_cmp_double);
        printf("  %-12s median %8.1f us   max %8.1f us   (target < %.0f us)\n", names[m],
               1e6 * t[m][n / 2], 1e6 * t[m][n - 1], 1e6 * target[m]);
        free(t[m]);
    }
    if (fails)
        printf("  %d calls failed\n", fails);
    (void)sink;
    return fails ? 1 : 0;
}
