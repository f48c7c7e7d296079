/* bench_model: speed of the crane model (a benchmark, not a test).
 *   bench_model [CASE] [REPEATS]
 * Simulates the case (default cases/exp6_all_motions.ini: the thesis's
 * experiment 6, all motions, 50 s) with CVODES at rtol 1e-8, REPEATS times
 * (default 21), and prints the median wall time and the speed-up over real
 * time; then the thesis's fixed-step RK4 at 0.01 s beside it, with its
 * error against a tight (rtol 1e-12) CVODES solution. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"

typedef struct last {
    crane_sample s;
    double *ps; /* spreader positions at every output */
    int n, cap;
} last;

static int keep(void *user, const crane_sample *smp)
{
    last *l = user;
    l->s = *smp;
    if (l->n < l->cap) memcpy(l->ps + 3 * l->n, smp->p_s, 3 * sizeof(double));
    l->n++;
    return 0;
}

static double run(const char *path, const char *method, const char *rtol, const char *dt, int reps, last *out)
{
    char s1[64], s2[64], s3[64], s4[64];
    snprintf(s1, sizeof s1, "sim.method=%s", method);
    snprintf(s2, sizeof s2, "sim.rtol=%s", rtol);
    snprintf(s3, sizeof s3, "sim.dt_out=%s", dt);
    snprintf(s4, sizeof s4, "sim.atol=1e-%d", (int)(-log10(atof(rtol))) + 2);
    const char *sets[] = {s1, s2, s3, s4};
    crane_case *c = crane_case_load(path, 4, sets);
    if (!c || crane_case_status(c)) {
        fprintf(stderr, "bench_model: %s\n", c ? crane_case_error(c) : "out of memory");
        exit(2);
    }
    double *t = malloc((size_t)reps * sizeof *t);
    char err[512];
    for (int r = 0; r < reps; r++) {
        out->n = 0;
        double t0 = rtg_now_s();
        if (crane_simulate_case(c, keep, out, err, sizeof err)) {
            fprintf(stderr, "bench_model: %s\n", err);
            exit(1);
        }
        t[r] = rtg_now_s() - t0;
    }
    qsort(t, (size_t)reps, sizeof *t, rtg_cmp_double);
    double med = t[reps / 2];
    free(t);
    crane_case_free(c);
    return med;
}

static double maxerr(const last *ref, const last *a)
{
    double m = 0.0;
    for (int i = 0; i < ref->n && i < ref->cap && i < a->n; i++)
        for (int k = 0; k < 3; k++) {
            double d = fabs(a->ps[3 * i + k] - ref->ps[3 * i + k]);
            if (d > m) m = d;
        }
    return m;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "cases/exp6_all_motions.ini";
    int reps = argc > 2 ? atoi(argv[2]) : 21;
    last ref = {0}, a = {0}, b = {0}, e = {0};
    ref.cap = a.cap = b.cap = e.cap = 100000;
    e.ps = malloc(3 * 100000 * sizeof(double));
    ref.ps = malloc(3 * 100000 * sizeof(double));
    a.ps = malloc(3 * 100000 * sizeof(double));
    b.ps = malloc(3 * 100000 * sizeof(double));
    run(path, "cvodes", "1e-12", "0.5", 1, &ref);
    double tend = ref.s.t;
    double tc = run(path, "cvodes", "1e-8", "0.5", reps, &a);
    double tr = run(path, "rk4", "1e-8", "0.5", reps, &b);
    double te = run(path, "erk", "1e-8", "0.5", reps, &e);
    double ec = maxerr(&ref, &a), er = maxerr(&ref, &b), ee = maxerr(&ref, &e);
    printf("case %s, %.1f s simulated, median of %d runs, outputs every 0.5 s\n", path, tend, reps);
    printf("%-34s %10s %14s %22s\n", "integrator", "wall [ms]", "x real time", "max |p_s - ref| [m]");
    printf("%-34s %10.3f %14.0f %22.3e\n", "CVODES Adams, rtol 1e-8 (before)", 1e3 * tc, tend / tc, ec);
    printf("%-34s %10.3f %14.0f %22.3e\n", "ERK Verner 6(5), rtol 1e-8 (new)", 1e3 * te, tend / te, ee);
    printf("%-34s %10.3f %14.0f %22.3e\n", "RK4, fixed 0.01 s (thesis)", 1e3 * tr, tend / tr, er);
    printf("(reference: CVODES at rtol 1e-12)\n");
    free(ref.ps);
    free(a.ps);
    free(b.ps);
    free(e.ps);
    return 0;
}
