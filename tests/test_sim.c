/* test_sim.c: the integration paths of the model.
 *   root     touch-down root function: a straight lowering at constant hoist
 *            acceleration reaches z_s = z_stop at t = sqrt(2 d / a), to 1e-8 s
 *   spline   measured positions replayed through the smoothing spline: a
 *            trolley log x_T(t) = A (1 - cos(w t)) sampled at 20 Hz drives the
 *            model; the trolley follows the log to 1e-4 m and the swing agrees
 *            with a simulation driven by the analytic acceleration to 1e-3 m
 *   rk4      the thesis's RK4 at 1 ms against CVODES at rtol 1e-10 on every
 *            case in cases/ (independent integrators): spreader within 1e-6 m
 * Run: test_sim NAME [ARGS]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"

#include "check.h"

static void test_root(void)
{
    crane_params p;
    crane_params_default(&p);
    p.z_T = 10.0;
    double x[CRANE_NX] = {0};
    x[CRANE_L] = 4.0;
    const double a = 0.1, d = 3.0; /* lower 3 m from rest: z_s from 6 to 3 */
    double u[CRANE_NU] = {0, 0, 0, 0, a};
    crane_sim *s = crane_sim_create(&p, 1e-10, 1e-12);
    double xs[CRANE_NX], t_hit = -1;
    crane_result rc = crane_sim_propagate(s, x, u, NULL, 20.0, 1, xs, NULL, NULL, p.z_T - 4.0 - d, &t_hit);
    double t_exact = sqrt(2.0 * d / a);
    double ps[3];
    crane_spreader(&p, xs, ps, NULL, NULL);
    printf("root: z_s reaches %.3f m at t = %.10f s (exact %.10f s); state there z_s = %.3e off\n", p.z_T - 4.0 - d,
           t_hit, t_exact, ps[2] - (p.z_T - 4.0 - d));
    CHECK(rc == CRANE_OK, "propagate failed: %s", crane_sim_error(s));
    CHECK(fabs(t_hit - t_exact) < 1e-8, "root time off by %.3e s", t_hit - t_exact);
    CHECK(fabs(ps[2] - (p.z_T - 4.0 - d)) < 1e-8, "state at the root off");
    crane_sim_free(s);
}

typedef struct rec {
    int n;
    double t[4096], xT[4096], rx[4096];
} rec;

static int record(void *user, const crane_sample *smp)
{
    rec *r = user;
    if (r->n < 4096) {
        r->t[r->n] = smp->t;
        r->xT[r->n] = smp->x[CRANE_X_T];
        r->rx[r->n] = smp->x[CRANE_R_X];
        r->n++;
    }
    return 0;
}

static void test_spline(const char *dir)
{
    const double A = 2.0, w = 2.0 * M_PI / 20.0; /* peak speed A w = 0.63 m/s, acc A w^2 = 0.197 m/s^2 */
    char csv[512], ini[512];
    snprintf(csv, sizeof csv, "%s/spline_log.csv", dir);
    snprintf(ini, sizeof ini, "%s/spline_case.ini", dir);
    FILE *f = fopen(csv, "w");
    fprintf(f, "t,x_T\n");
    for (int i = 0; i <= 400; i++) {
        double t = 100.0 + 0.05 * i; /* a log that does not start at 0 */
        fprintf(f, "%.3f,%.9f\n", t, A * (1.0 - cos(w * (t - 100.0))));
    }
    fclose(f);
    f = fopen(ini, "w");
    fprintf(f, "[inputs]\nfile = spline_log.csv\nspline_dt = 0.5\n[sim]\nt_end = 20\ndt_out = 0.1\nrtol = 1e-10\natol = 1e-12\n");
    fclose(f);
    crane_case *c = crane_case_load(ini, 0, NULL);
    CHECK(crane_case_status(c) == CRANE_OK, "case: %s", crane_case_error(c));
    rec *r = calloc(1, sizeof *r);
    char err[512];
    crane_result rc = crane_simulate_case(c, record, r, err, sizeof err);
    CHECK(rc == CRANE_OK, "simulate: %s", err);
    /* reference: the analytic acceleration in 1 ms linear pieces */
    crane_params p = *crane_case_params(c);
    crane_sim *s = crane_sim_create(&p, 1e-10, 1e-12);
    double x[CRANE_NX] = {0};
    x[CRANE_L] = 4.0;
    double worst_x = 0, worst_r = 0;
    int k = 1;
    for (int i = 0; i < 20000; i++) {
        double t0 = 1e-3 * i, t1 = t0 + 1e-3;
        double ua[CRANE_NU] = {0, 0, 0, A * w * w * cos(w * t0), 0}, ub[CRANE_NU] = {0, 0, 0, A * w * w * cos(w * t1), 0};
        double xn[CRANE_NX];
        crane_sim_propagate(s, x, ua, ub, 1e-3, 1, xn, NULL, NULL, NAN, NULL);
        memcpy(x, xn, sizeof x);
        while (k < r->n && fabs(r->t[k] - t1) < 1e-9) {
            double dx = fabs(r->xT[k] - A * (1.0 - cos(w * t1)));
            double dr = fabs(r->rx[k] - x[CRANE_R_X]);
            if (dx > worst_x) worst_x = dx;
            if (dr > worst_r) worst_r = dr;
            k++;
        }
    }
    printf("spline: %d samples compared; trolley vs log %.2e m, swing vs analytic-input run %.2e m\n", k, worst_x,
           worst_r);
    CHECK(k > 150, "too few samples compared (%d)", k);
    CHECK(worst_x < 1e-4, "trolley off the log by %.3e m", worst_x);
    CHECK(worst_r < 1e-3, "swing off by %.3e m", worst_r);
    crane_sim_free(s);
    crane_case_free(c);
    free(r);
}

typedef struct trace {
    int n;
    double p[3 * 20000];
} trace;

static int keep_ps(void *user, const crane_sample *smp)
{
    trace *t = user;
    if (t->n < 20000) memcpy(t->p + 3 * t->n, smp->p_s, sizeof smp->p_s);
    t->n++;
    return 0;
}

static void test_rk4(int ncase, char **cases)
{
    for (int i = 0; i < ncase; i++) {
        const char *s1[] = {"sim.method=cvodes", "sim.rtol=1e-10", "sim.atol=1e-12", "sim.dt_out=0.1"};
        const char *s2[] = {"sim.method=rk4", "sim.dt_rk4=0.001", "sim.dt_out=0.1"};
        crane_case *a = crane_case_load(cases[i], 4, s1), *b = crane_case_load(cases[i], 3, s2);
        CHECK(!crane_case_status(a) && !crane_case_status(b), "%s: %s", cases[i], crane_case_error(a));
        trace *ta = calloc(1, sizeof *ta), *tb = calloc(1, sizeof *tb);
        char err[512];
        CHECK(crane_simulate_case(a, keep_ps, ta, err, sizeof err) == CRANE_OK, "%s", err);
        CHECK(crane_simulate_case(b, keep_ps, tb, err, sizeof err) == CRANE_OK, "%s", err);
        CHECK(ta->n == tb->n, "%s: %d vs %d samples", cases[i], ta->n, tb->n);
        double worst = 0;
        for (int j = 0; j < 3 * (ta->n < 20000 ? ta->n : 20000); j++)
            if (fabs(ta->p[j] - tb->p[j]) > worst) worst = fabs(ta->p[j] - tb->p[j]);
        const char *base = strrchr(cases[i], '/');
        printf("rk4 %-36s %5d samples: largest |CVODES - RK4| = %.2e m\n", base ? base + 1 : cases[i], ta->n, worst);
        CHECK(worst < 1e-6, "%s: integrators disagree by %.3e m", cases[i], worst);
        free(ta);
        free(tb);
        crane_case_free(a);
        crane_case_free(b);
    }
}

/* [sim] method = erk at rtol 1e-8 against CVODES at rtol 1e-12 (an independent integrator, four
 * orders tighter): the spreader within 1e-7 m at every output, on every case (CVODES itself at
 * rtol 1e-8 is 1.3e-7 m off on experiment 6: tests/bench_sim); outputs every 0.1 s and every
 * 0.013 s (several inside one step of about 0.13 s, none on a step's end: the dense output) */
static void test_erk(int ncase, char **cases)
{
    for (int i = 0; i < 2 * ncase; i++) {
        const char *dt = i < ncase ? "sim.dt_out=0.1" : "sim.dt_out=0.013";
        const char *s1[] = {"sim.method=cvodes", "sim.rtol=1e-12", "sim.atol=1e-14", dt};
        const char *s2[] = {"sim.method=erk", "sim.rtol=1e-8", "sim.atol=1e-10", dt};
        const char *cs = cases[i % ncase];
        crane_case *a = crane_case_load(cs, 4, s1), *b = crane_case_load(cs, 4, s2);
        CHECK(!crane_case_status(a) && !crane_case_status(b), "%s: %s", cs, crane_case_error(a));
        trace *ta = calloc(1, sizeof *ta), *tb = calloc(1, sizeof *tb);
        char err[512];
        CHECK(crane_simulate_case(a, keep_ps, ta, err, sizeof err) == CRANE_OK, "%s", err);
        CHECK(crane_simulate_case(b, keep_ps, tb, err, sizeof err) == CRANE_OK, "%s", err);
        CHECK(ta->n == tb->n, "%s: %d vs %d samples", cs, ta->n, tb->n);
        double worst = 0;
        for (int j = 0; j < 3 * (ta->n < 20000 ? ta->n : 20000); j++)
            if (fabs(ta->p[j] - tb->p[j]) > worst) worst = fabs(ta->p[j] - tb->p[j]);
        const char *base = strrchr(cs, '/');
        printf("erk %-36s %5d samples (%s): largest |CVODES 1e-12 - ERK 1e-8| = %.2e m\n", base ? base + 1 : cs,
               ta->n, dt + 4, worst);
        CHECK(worst < 1e-7, "%s (%s): ERK at rtol 1e-8 is %.3e m off", cs, dt + 4, worst);
        free(ta);
        free(tb);
        crane_case_free(a);
        crane_case_free(b);
    }
}

int main(int argc, char **argv)
{
    const char *name = argc > 1 ? argv[1] : "";
    if (!strcmp(name, "root")) test_root();
    else if (!strcmp(name, "spline") && argc > 2) test_spline(argv[2]);
    else if (!strcmp(name, "rk4")) test_rk4(argc - 2, argv + 2);
    else if (!strcmp(name, "erk")) test_erk(argc - 2, argv + 2);
    else {
        fprintf(stderr, "usage: test_sim root | spline DIR | rk4 CASE... | erk CASE...\n");
        return 2;
    }
    printf("%s: %s\n", name, failures ? "FAILED" : "passed");
    return failures ? 1 : 0;
}
