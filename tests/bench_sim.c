/* bench_sim.c: simulation speed of issue 13 (a benchmark, not a test).
 *   bench_sim [RUNS]        (from the source tree: reads cases/)
 * Prints, medians of RUNS (default 21) runs measured side by side in one
 * process:
 *   - the thesis's experiment 6 (cases/exp6_all_motions.ini, 50 s, rtol 1e-8,
 *     atol 1e-10, outputs every 0.05 s as the case says and every 0.5 s):
 *     wall time and real-time factor of CVODES Adams (the method before
 *     issue 13) and of [sim] method = erk (the new one), with each one's
 *     largest spreader-position error against CVODES at rtol 1e-12;
 *   - one closed-loop flight of the ch. 7 move (cases/ch7.ini, D0 = 10 m):
 *     the thesis controller (built in) and the tracking controller
 *     (cases/tuned.fll, flying its plan; the plan is made once, outside the
 *     timing), in ms.
 * Wall time and this process's CPU time (on a busy machine the wall time
 * includes waiting for a core); the real-time factor is 50 s over the CPU time. The batch's peak memory is measured by
 * tests/bench_sim.sh (a child process). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "crane.h"
#include "fuzzy.h"
#include "tune.h"

enum { MAXOUT = 4096 };

/* this process's CPU time, s (not inflated by waiting for a core on a busy machine) */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct rec {
    double ps[MAXOUT][3];
    int n;
} rec;

static int keep(void *user, const crane_sample *smp)
{
    rec *r = user;
    if (r->n < MAXOUT) memcpy(r->ps[r->n], smp->p_s, sizeof smp->p_s);
    r->n++;
    return 0;
}

static crane_case *load(const char *path, int nset, const char *const *sets)
{
    crane_case *c = crane_case_load(path, nset, sets);
    if (!c || crane_case_status(c)) {
        fprintf(stderr, "bench_sim: %s: %s\n", path, c ? crane_case_error(c) : "out of memory");
        exit(2);
    }
    return c;
}

/* median wall time of runs simulations; the last run's outputs in *r */
static double sim_median(const char *method, const char *rtol, const char *atol, const char *dt, int runs, rec *r,
                         double *cpu)
{
    char s1[64], s2[64], s3[64], s4[64];
    snprintf(s1, sizeof s1, "sim.method=%s", method);
    snprintf(s2, sizeof s2, "sim.rtol=%s", rtol);
    snprintf(s3, sizeof s3, "sim.atol=%s", atol);
    snprintf(s4, sizeof s4, "sim.dt_out=%s", dt);
    const char *sets[] = {s1, s2, s3, s4};
    crane_case *c = load("cases/exp6_all_motions.ini", 4, sets);
    double t[1000], tc[1000];
    char err[512];
    for (int k = 0; k < runs; k++) {
        r->n = 0;
        double t0 = rtg_now_s(), c0 = cpu_s();
        if (crane_simulate_case(c, keep, r, err, sizeof err)) {
            fprintf(stderr, "bench_sim: experiment 6 (%s): %s\n", method, err);
            exit(1);
        }
        tc[k] = cpu_s() - c0;
        t[k] = rtg_now_s() - t0;
    }
    crane_case_free(c);
    if (cpu) *cpu = rtg_median(tc, runs);
    return rtg_median(t, runs);
}

static double maxerr(const rec *a, const rec *ref)
{
    double m = 0.0;
    for (int i = 0; i < a->n && i < ref->n && i < MAXOUT; i++)
        for (int k = 0; k < 3; k++)
            m = fmax(m, fabs(a->ps[i][k] - ref->ps[i][k]));
    return a->n == ref->n ? m : INFINITY;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 21;
    if (runs < 1 || runs > 1000) runs = 21;
    static rec ref, a, b;
    printf("experiment 6 (cases/exp6_all_motions.ini, 50 s simulated), rtol 1e-8, atol 1e-10, median of %d runs\n",
           runs);
    printf("%-8s %-24s %10s %10s %14s %20s\n", "outputs", "integrator", "wall [ms]", "cpu [ms]", "x real (cpu)",
           "max |p_s - ref| [m]");
    const char *dts[2] = {"0.05", "0.5"};
    for (int q = 0; q < 2; q++) {
        double cc, ce;
        sim_median("cvodes", "1e-12", "1e-14", dts[q], 1, &ref, NULL);
        double tc = sim_median("cvodes", "1e-8", "1e-10", dts[q], runs, &a, &cc);
        double te = sim_median("erk", "1e-8", "1e-10", dts[q], runs, &b, &ce);
        printf("%-8s %-24s %10.3f %10.3f %14.0f %20.3e\n", dts[q], "CVODES Adams (before)", 1e3 * tc, 1e3 * cc,
               50.0 / cc, maxerr(&a, &ref));
        printf("%-8s %-24s %10.3f %10.3f %14.0f %20.3e\n", dts[q], "erk: Verner 6(5) (new)", 1e3 * te, 1e3 * ce,
               50.0 / ce, maxerr(&b, &ref));
    }
    printf("(ref: CVODES at rtol 1e-12, atol 1e-14)\n\n");

    /* closed-loop flights of the ch. 7 move */
    const char *sets[1] = {"move.d0=10"};
    crane_case *c = load("cases/ch7.ini", 1, sets);
    tune_setup setup;
    if (tune_setup_from_case(c, &setup) != TUNE_OK) {
        fprintf(stderr, "bench_sim: cases/ch7.ini: %s\n", crane_case_error(c));
        return 2;
    }
    fz_engine *th = fz_engine_parse(fz_thesis_fll(), "thesis.fll");
    fz_engine *tr = fz_engine_load("cases/tuned.fll");
    if (fz_engine_status(th) || fz_engine_status(tr)) {
        fprintf(stderr, "bench_sim: controller: %s\n", fz_engine_error(fz_engine_status(th) ? th : tr));
        return 2;
    }
    char err[1024];
    tune_ref *ref7 = NULL;
    if (tune_setup_ref(&setup, NAN, NULL, &ref7, err, sizeof err) != TUNE_OK) {
        fprintf(stderr, "bench_sim: plan: %s\n", err);
        return 1;
    }
    double t1[1000], t2[1000], c1[1000], c2[1000];
    fz_fly_result r1, r2;
    for (int k = 0; k < runs; k++) {
        double t0 = rtg_now_s(), u0 = cpu_s();
        fz_result f1 = fz_fly(&setup.task, th, NULL, &setup.fly.fly, NULL, NULL, &r1, err, sizeof err);
        double tm = rtg_now_s(), um = cpu_s();
        tune_result f2 = tune_fly(ref7, tr, NULL, &setup.fly, NULL, NULL, &r2, err, sizeof err);
        t2[k] = rtg_now_s() - tm;
        c2[k] = cpu_s() - um;
        t1[k] = tm - t0;
        c1[k] = um - u0;
        if (f1 != FZ_OK || f2 != TUNE_OK || !r1.landed || !r2.landed) {
            fprintf(stderr, "bench_sim: flight failed: %s\n", err);
            return 1;
        }
    }
    printf("closed-loop flight, ch. 7 move D0 = 10 m (cases/ch7.ini), RK4 per 0.01 s period, median of %d\n", runs);
    printf("%-30s %10s %10s %9s %10s %10s\n", "controller", "wall [ms]", "cpu [ms]", "periods", "T_land [s]",
           "eps [mm]");
    printf("%-30s %10.3f %10.3f %9ld %10.4f %10.4f\n", "thesis (built in)", 1e3 * rtg_median(t1, runs),
           1e3 * rtg_median(c1, runs), r1.nperiods, r1.T_land, 1e3 * r1.eps_m);
    printf("%-30s %10.3f %10.3f %9ld %10.4f %10.4f\n", "tracking (cases/tuned.fll)", 1e3 * rtg_median(t2, runs),
           1e3 * rtg_median(c2, runs), r2.nperiods, r2.T_land, 1e3 * r2.eps_m);
    tune_ref_free(ref7);
    fz_engine_free(th);
    fz_engine_free(tr);
    crane_case_free(c);
    return 0;
}
