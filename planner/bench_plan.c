/* bench_plan.c: planner benchmark (built, not a test).
 *
 *   rtg_plan_bench [CASE] [REPEATS] [BATCH]   (CASE default: cases/ch7.ini, 7 repeats, 100 moves)
 *
 * For each NLP method ([plan] integrator = rk4, the default, rk4 as before
 * the warm-start work (plan_spec.before_warm), and cvodes with
 * tol = 1e-4 and retries = 0: the method before issue 13) in the same run: the median wall time of the
 * D0 = 10 m chapter-7 move planned cold and warm-started from the D0 = 9.5 m
 * plan, its iterations, the share of the time integrating inside the NLP and
 * in the verification re-flight (CVODES at check_rtol), T; then T at
 * D0 = 2..18 m for both methods side by side (the relative difference), and
 * the throughput (moves/s) of a BATCH-move batch (D0 from 2 to 17 m, cold
 * plans, the default method) in 1 and 2 worker processes of util's
 * rtg_process_for (as rtg batch; threads would serialise on the planner's
 * Ipopt lock) and the speed-up. A 3D case (cases/plan_3d.ini, issue 17)
 * keeps its gantry travel, yaw and Y target while D0 changes
 * (plan_spec_set_move): `rtg_plan_bench cases/plan_3d.ini 5 0` measures a
 * 3D move cold and warm. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan.h"
#include "rtg_util.h"

#ifndef RTG_SOURCE_DIR
#define RTG_SOURCE_DIR "."
#endif

typedef struct bjob {
    plan_spec base;
    int n, ok;
} bjob;

/* in a worker process: plan move i cold, return 1 byte (optimal or not) */
static size_t batch_one(void *user, int i, int worker, void *out, size_t cap)
{
    (void)worker;
    (void)cap;
    bjob *b = user;
    plan_spec s = b->base;
    plan_spec_set_move(&s, s.target, 2.0 + 15.0 * i / (b->n > 1 ? b->n - 1 : 1), s.x0[CRANE_L], s.l1);
    plan *p = plan_create(&s);
    *(char *)out = p && plan_solve(p) == PLAN_OPTIMAL;
    plan_free(p);
    return 1;
}

static void batch_done(void *user, int i, const void *res, size_t len)
{
    (void)i;
    bjob *b = user;
    b->ok += res && len == 1 && *(const char *)res;
}

static double run_batch(const plan_spec *base, int n, int procs, int *ok)
{
    bjob b;
    b.base = *base;
    b.n = n;
    b.ok = 0;
    double t0 = rtg_now_s();
    rtg_process_for(n, NULL, procs, 1, batch_one, batch_done, &b);
    double dt = rtg_now_s() - t0;
    *ok = b.ok;
    return n / dt;
}

typedef struct mres {
    double cold, warm, T, sim_c, ver_c, sim_w, ver_w;
    int itc, itw;
} mres;

static int bench_method(const plan_spec *s10, const plan_spec *s95, int reps, mres *o)
{
    double cold[100], warm[100], simc = 0, solc = 0, verc = 0, simw = 0, solw = 0, verw = 0;
    for (int r = 0; r < reps; r++) {
        double t0 = rtg_now_s();
        plan *p = plan_create(s10);
        if (plan_solve(p) != PLAN_OPTIMAL) {
            fprintf(stderr, "cold solve failed: %s\n", plan_error(p));
            return 1;
        }
        cold[r] = rtg_now_s() - t0;
        simc += plan_get_sim_seconds(p) - plan_get_verify_seconds(p);
        verc += plan_get_verify_seconds(p);
        solc += plan_get_solve_seconds(p);
        o->itc = plan_get_iterations(p);
        o->T = plan_get_T(p);
        plan_free(p);
    }
    plan *nb = plan_create(s95);
    if (plan_solve(nb) != PLAN_OPTIMAL) {
        fprintf(stderr, "neighbour solve failed: %s\n", plan_error(nb));
        return 1;
    }
    for (int r = 0; r < reps; r++) {
        double t0 = rtg_now_s();
        plan *p = plan_create(s10);
        plan_set_guess(p, nb);
        if (plan_solve(p) != PLAN_OPTIMAL) {
            fprintf(stderr, "warm solve failed: %s\n", plan_error(p));
            return 1;
        }
        warm[r] = rtg_now_s() - t0;
        simw += plan_get_sim_seconds(p) - plan_get_verify_seconds(p);
        verw += plan_get_verify_seconds(p);
        solw += plan_get_solve_seconds(p);
        o->itw = plan_get_iterations(p);
        plan_free(p);
    }
    plan_free(nb);
    o->cold = rtg_median(cold, reps);
    o->warm = rtg_median(warm, reps);
    o->sim_c = simc / solc;
    o->ver_c = verc / solc;
    o->sim_w = simw / solw;
    o->ver_w = verw / solw;
    return 0;
}

int main(int argc, char **argv)
{
    rtg_malloc_tune(); /* (as rtg's main) */
    const char *path = argc > 1 ? argv[1] : RTG_SOURCE_DIR "/cases/ch7.ini";
    int reps = argc > 2 ? atoi(argv[2]) : 7;
    int nb = argc > 3 ? atoi(argv[3]) : 100;
    if (reps < 1 || reps > 100)
        reps = 7;
    if (nb < 0 || nb > 100000)
        nb = 100;
    crane_case *c = crane_case_load(path, 0, NULL);
    plan_spec s;
    char err[1024];
    if (!c || plan_spec_from_case(c, &s, err, sizeof err) != PLAN_OK) {
        fprintf(stderr, "%s: %s\n", path, c ? crane_case_error(c) : "out of memory");
        return 2;
    }
    crane_case_free(c);
    static const char *name[3] = {"rk4 (new)", "rk4 (before)", "cvodes (old)"};
    static const int meth[3] = {PLAN_INTEGRATOR_RK4, PLAN_INTEGRATOR_RK4, PLAN_INTEGRATOR_CVODES};
    printf("planner benchmark, %s, N = %d segments, D0 = 10 m (T_rigid = %.4f s), medians over %d runs\n", path,
           s.segments, plan_rigid_time(&s), reps);
    printf("  %-13s %9s %5s %6s %6s %9s %5s %6s %6s %12s\n", "method", "cold [s]", "iter", "nlp%", "ver%",
           "warm [s]", "iter", "nlp%", "ver%", "T [s]");
    for (int m = 0; m < 3; m++) {
        plan_spec s10 = s, s95 = s;
        s10.integrator = s95.integrator = meth[m];
        s10.before_warm = s95.before_warm = m > 0; /* (plan.h) */
        if (meth[m] == PLAN_INTEGRATOR_CVODES) /* the method before issue 13: tol 1e-4, no retries */
            s10.tol = s95.tol = 1e-4, s10.retries = s95.retries = 0;
        plan_spec_set_move(&s10, s.target, 10.0, s.x0[CRANE_L], s.l1);
        plan_spec_set_move(&s95, s.target, 9.5, s.x0[CRANE_L], s.l1);
        mres o;
        if (bench_method(&s10, &s95, reps, &o))
            return 1;
        printf("  %-13s %9.4f %5d %6.0f %6.0f %9.4f %5d %6.0f %6.0f %12.6f\n", name[m], o.cold, o.itc, 100 * o.sim_c,
               100 * o.ver_c, o.warm, o.itw, 100 * o.sim_w, 100 * o.ver_w, o.T);
    }
    printf("  (nlp%%: integrating inside the NLP; ver%%: the CVODES re-flight at check_rtol = %g; rk4 (before):\n"
           "  before the warm-start work, plan_spec.before_warm: the neighbour's profile not scaled to the move,\n"
           "  the re-flight with Newton's iteration, MUMPS's automatic ordering, Ipopt's getrusage clock)\n",
           s.check_rtol);
    printf("  T across D0, cold plans:\n  %6s %12s %12s %10s %6s %6s\n", "D0", "T rk4", "T cvodes", "rel diff", "it", "it");
    for (int d = 2; d <= 18; d++) {
        double T[2];
        int it[2];
        for (int m = 0; m < 2; m++) {
            plan_spec sd = s;
            sd.integrator = meth[2 * m]; /* rk4 (new), cvodes (old) */
            sd.before_warm = m;
            if (sd.integrator == PLAN_INTEGRATOR_CVODES)
                sd.tol = 1e-4, sd.retries = 0;
            plan_spec_set_move(&sd, s.target, d, s.x0[CRANE_L], s.l1);
            plan *p = plan_create(&sd);
            T[m] = plan_solve(p) == PLAN_OPTIMAL ? plan_get_T(p) : NAN;
            it[m] = plan_get_iterations(p);
            plan_free(p);
        }
        printf("  %6d %12.6f %12.6f %10.2e %6d %6d\n", d, T[0], T[1], (T[0] - T[1]) / T[1], it[0], it[1]);
    }
    double mps1 = 0;
    for (int th = 1; th <= 2 && nb > 0; th++) {
        int ok;
        double mps = run_batch(&s, nb, th, &ok);
        if (th == 1)
            mps1 = mps;
        printf("  batch of %d moves (D0 2..17 m, cold, rk4), %d process%s: %.2f moves/s, %d optimal", nb, th,
               th > 1 ? "es" : "", mps, ok);
        if (th > 1)
            printf(", %.2fx the one-process rate", mps / mps1);
        printf("\n");
    }
    return 0;
}
