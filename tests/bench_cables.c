/* bench_cables: cost of the four-cable multibody model beside the MCM (a
 * benchmark, not a test).
 *   bench_cables [CASE...] [-r REPEATS] [--rtol RTOL]
 * For each case (default: cases/adams1_trolley_gantry.ini,
 * cases/adams2_trolley_rotation.ini, cases/exp6_all_motions.ini) simulates
 * the case with the MCM (CVODES Adams, exact Jacobian) and with
 * [crane] model = cables (CVODES BDF, difference-quotient Jacobian), both at
 * the case's tolerances (rtol 1e-8, atol 1e-10 unless --rtol, with atol =
 * rtol / 100), outputs every 0.05 s, REPEATS times (default 5), and prints
 * the median wall time per simulated second, the multibody model's BDF steps
 * and right-hand side count per simulated second, and the largest spreader
 * position difference between the two models. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"

typedef struct traj {
    double *ps;
    int n, cap;
} traj;

static int keep_mcm(void *user, const crane_sample *smp)
{
    traj *t = user;
    if (t->n < t->cap) memcpy(t->ps + 3 * t->n, smp->p_s, 3 * sizeof(double));
    t->n++;
    return 0;
}

static int keep_cables(void *user, const crane_cables_sample *smp)
{
    return keep_mcm(user, &smp->s);
}

static crane_case *load(const char *path, const char *model, const char *rtol)
{
    char s1[64], s2[64], s3[64];
    snprintf(s1, sizeof s1, "crane.model=%s", model);
    const char *sets[4] = {s1, "sim.dt_out=0.05", s2, s3};
    int n = 2;
    if (rtol) {
        snprintf(s2, sizeof s2, "sim.rtol=%s", rtol);
        snprintf(s3, sizeof s3, "sim.atol=%.3g", atof(rtol) / 100.0);
        n = 4;
    }
    crane_case *c = crane_case_load(path, n, sets);
    if (!c || crane_case_status(c)) {
        fprintf(stderr, "bench_cables: %s\n", c ? crane_case_error(c) : "out of memory");
        exit(2);
    }
    return c;
}

int main(int argc, char **argv)
{
    const char *defaults[] = {"cases/adams1_trolley_gantry.ini", "cases/adams2_trolley_rotation.ini",
                              "cases/exp6_all_motions.ini"};
    const char *paths[32];
    int np = 0, reps = 5;
    const char *rtol = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-r") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--rtol") && i + 1 < argc) rtol = argv[++i];
        else if (np < 32) paths[np++] = argv[i];
    }
    if (np == 0)
        for (int i = 0; i < 3; i++) paths[np++] = defaults[i];
    if (reps < 1) reps = 1;
    printf("median of %d runs, outputs every 0.05 s, rtol %s\n", reps, rtol ? rtol : "of the case");
    printf("%-30s %6s %11s %14s %6s %12s %12s %10s %15s\n", "case", "t_end", "MCM [ms/s]", "cables [ms/s]",
           "ratio", "BDF steps/s", "RHS evals/s", "Jacobians", "max|dp_s| [mm]");
    for (int k = 0; k < np; k++) {
        crane_case *cm = load(paths[k], "mcm", rtol), *cc = load(paths[k], "cables", rtol);
        const double t_end = crane_case_sim(cm)->t_end;
        const int cap = (int)(t_end / 0.05) + 8;
        traj a = {malloc((size_t)cap * 3 * sizeof(double)), 0, cap};
        traj b = {malloc((size_t)cap * 3 * sizeof(double)), 0, cap};
        double *tm = malloc((size_t)reps * sizeof *tm), *tc = malloc((size_t)reps * sizeof *tc);
        char err[1024];
        crane_cables_stats st = {0, 0, 0};
        for (int r = 0; r < reps; r++) {
            a.n = b.n = 0;
            double t0 = rtg_now_s();
            if (crane_simulate_case(cm, keep_mcm, &a, err, sizeof err)) {
                fprintf(stderr, "bench_cables: MCM %s: %s\n", paths[k], err);
                return 1;
            }
            double t1 = rtg_now_s();
            if (crane_cables_simulate_case(cc, keep_cables, &b, err, sizeof err, &st)) {
                fprintf(stderr, "bench_cables: cables %s: %s\n", paths[k], err);
                return 1;
            }
            double t2 = rtg_now_s();
            tm[r] = t1 - t0;
            tc[r] = t2 - t1;
        }
        qsort(tm, (size_t)reps, sizeof *tm, rtg_cmp_double);
        qsort(tc, (size_t)reps, sizeof *tc, rtg_cmp_double);
        double dmax = 0.0;
        for (int i = 0; i < a.n && i < b.n && i < cap; i++) {
            double ex = a.ps[3 * i] - b.ps[3 * i], ey = a.ps[3 * i + 1] - b.ps[3 * i + 1],
                   ez = a.ps[3 * i + 2] - b.ps[3 * i + 2];
            dmax = fmax(dmax, sqrt(ex * ex + ey * ey + ez * ez));
        }
        const char *base = strrchr(paths[k], '/');
        base = base ? base + 1 : paths[k];
        double mm = 1e3 * tm[reps / 2] / t_end, mc = 1e3 * tc[reps / 2] / t_end;
        printf("%-30s %6.1f %11.3f %14.3f %6.1f %12.0f %12.0f %10ld %15.2f\n", base, t_end, mm, mc, mc / mm,
               st.nsteps / t_end, st.nrhs / t_end, st.njac, 1e3 * dmax);
        free(a.ps);
        free(b.ps);
        free(tm);
        free(tc);
        crane_case_free(cm);
        crane_case_free(cc);
    }
    return 0;
}
