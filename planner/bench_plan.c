/* bench_plan.c: planner benchmark (built, not a test).
 *
 *   rtg_plan_bench [CASE] [REPEATS]     (CASE default: cases/ch7.ini)
 *
 * Prints the median wall time of the D0 = 10 m chapter-7 move planned cold
 * and warm-started from the D0 = 9.5 m plan, the share of the time spent
 * integrating the model (CVODES with sensitivities) against Ipopt's own
 * work, and the throughput (moves/s) of a 100-move batch (D0 from 2 to 17 m)
 * on 1 and 2 threads, each thread with its own planner. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan.h"

#ifndef RTG_SOURCE_DIR
#define RTG_SOURCE_DIR "."
#endif

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, rtg_cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct pool {
    plan_spec base;
    int n, next, ok;
    double sim_s, solve_s;
    pthread_mutex_t mu;
} pool;

static void *worker(void *arg)
{
    pool *b = arg;
    for (;;) {
        pthread_mutex_lock(&b->mu);
        int i = b->next < b->n ? b->next++ : -1;
        pthread_mutex_unlock(&b->mu);
        if (i < 0)
            break;
        plan_spec s = b->base;
        plan_spec_set_move(&s, s.target, 2.0 + 15.0 * i / (b->n - 1), s.x0[CRANE_L], s.l1);
        plan *p = plan_create(&s);
        int ok = p && plan_solve(p) == PLAN_OPTIMAL;
        pthread_mutex_lock(&b->mu);
        b->ok += ok;
        if (p) {
            b->sim_s += plan_get_sim_seconds(p);
            b->solve_s += plan_get_solve_seconds(p);
        }
        pthread_mutex_unlock(&b->mu);
        plan_free(p);
    }
    return NULL;
}

static double run_batch(const plan_spec *base, int n, int threads, int *ok, double *sim_share)
{
    pool b;
    memset(&b, 0, sizeof b);
    b.base = *base;
    b.n = n;
    pthread_mutex_init(&b.mu, NULL);
    pthread_t th[16];
    double t0 = rtg_now_s();
    for (int t = 0; t < threads; t++)
        pthread_create(&th[t], NULL, worker, &b);
    for (int t = 0; t < threads; t++)
        pthread_join(th[t], NULL);
    double dt = rtg_now_s() - t0;
    pthread_mutex_destroy(&b.mu);
    *ok = b.ok;
    *sim_share = b.solve_s > 0 ? b.sim_s / b.solve_s : 0;
    return n / dt;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : RTG_SOURCE_DIR "/cases/ch7.ini";
    int reps = argc > 2 ? atoi(argv[2]) : 7;
    if (reps < 1 || reps > 100)
        reps = 7;
    crane_case *c = crane_case_load(path, 0, NULL);
    plan_spec s;
    char err[1024];
    if (!c || plan_spec_from_case(c, &s, err, sizeof err) != PLAN_OK) {
        fprintf(stderr, "%s: %s\n", path, c ? crane_case_error(c) : "out of memory");
        return 2;
    }
    crane_case_free(c);
    plan_spec s10 = s, s95 = s;
    plan_spec_set_move(&s10, s.target, 10.0, s.x0[CRANE_L], s.l1);
    plan_spec_set_move(&s95, s.target, 9.5, s.x0[CRANE_L], s.l1);

    double cold[100], warm[100], simc = 0, solc = 0, simw = 0, solw = 0, T = 0;
    int itc = 0, itw = 0;
    for (int r = 0; r < reps; r++) {
        double t0 = rtg_now_s();
        plan *p = plan_create(&s10);
        if (plan_solve(p) != PLAN_OPTIMAL) {
            fprintf(stderr, "cold solve failed: %s\n", plan_error(p));
            return 1;
        }
        cold[r] = rtg_now_s() - t0;
        simc += plan_get_sim_seconds(p);
        solc += plan_get_solve_seconds(p);
        itc = plan_get_iterations(p);
        T = plan_get_T(p);
        plan_free(p);
    }
    plan *nb = plan_create(&s95);
    if (plan_solve(nb) != PLAN_OPTIMAL) {
        fprintf(stderr, "neighbour solve failed: %s\n", plan_error(nb));
        return 1;
    }
    for (int r = 0; r < reps; r++) {
        double t0 = rtg_now_s();
        plan *p = plan_create(&s10);
        plan_set_guess(p, nb);
        if (plan_solve(p) != PLAN_OPTIMAL) {
            fprintf(stderr, "warm solve failed: %s\n", plan_error(p));
            return 1;
        }
        warm[r] = rtg_now_s() - t0;
        simw += plan_get_sim_seconds(p);
        solw += plan_get_solve_seconds(p);
        itw = plan_get_iterations(p);
        plan_free(p);
    }
    plan_free(nb);
    printf("planner benchmark, %s, N = %d segments, D0 = 10 m (T = %.4f s, T_rigid = %.4f s)\n", path, s.segments, T,
           plan_rigid_time(&s10));
    printf("  cold:  median %.3f s over %d runs, %d iterations, %.0f %% of the time integrating (CVODES + sensitivities)\n",
           median(cold, reps), reps, itc, 100 * simc / solc);
    printf("  warm (from D0 = 9.5 m): median %.3f s, %d iterations, %.0f %% integrating\n", median(warm, reps), itw,
           100 * simw / solw);
    for (int th = 1; th <= 2; th++) {
        int ok;
        double share;
        double mps = run_batch(&s, 100, th, &ok, &share);
        printf("  batch of 100 moves (D0 2..17 m), %d thread%s: %.2f moves/s, %d optimal, %.0f %% integrating\n", th,
               th > 1 ? "s" : "", mps, ok, 100 * share);
    }
    return 0;
}
