/* test_logs.c: crane logs, the smoothing replay, rtg fit, and the swing damping.
 *   planar   a planar swing through r = 0 (r_y = 0) sees D_r exactly: the
 *            model's r_x against the single-cable pendulum with the same
 *            damping, phi'' = -(g/l) sin phi - D_r cos^2 phi phi' (an
 *            independent ODE in the swing angle, r_x = l sin phi, integrated
 *            by GSL's rk8pd at 1e-13), for hoist models none and quadratic:
 *            within 1e-6 m over 30 s
 * Run: test_logs NAME [ARGS]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "crane.h"

#include "check.h"

/* ---- planar swing --------------------------------------------------------- */

typedef struct pend {
    double g, l, D;
} pend;

static int pend_rhs(double t, const double y[], double f[], void *params)
{
    (void)t;
    const pend *p = params;
    double c = cos(y[0]);
    f[0] = y[1];
    f[1] = -(p->g / p->l) * sin(y[0]) - p->D * c * c * y[1];
    return GSL_SUCCESS;
}

typedef struct rxrec {
    int n;
    double t[2048], rx[2048], ry[2048];
} rxrec;

static int rec_rx(void *user, const crane_sample *smp)
{
    rxrec *r = user;
    if (r->n < 2048) {
        r->t[r->n] = smp->t;
        r->rx[r->n] = smp->x[CRANE_R_X];
        r->ry[r->n] = smp->x[CRANE_R_Y];
        r->n++;
    }
    return 0;
}

static void test_planar(void)
{
    const char *hoists[] = {"none", "quadratic"};
    for (int h = 0; h < 2; h++) {
        char s_hoist[64];
        snprintf(s_hoist, sizeof s_hoist, "crane.hoist_model=%s", hoists[h]);
        const char *sets[] = {s_hoist, "crane.damping_r=0.1", "crane.damping_alpha=0.02", "initial.l=10",
                              "initial.r_x=0.5", "sim.t_end=30", "sim.dt_out=0.05", "sim.rtol=1e-11",
                              "sim.atol=1e-13"};
        crane_case *c = crane_case_load(NULL, 9, sets);
        CHECK(crane_case_status(c) == CRANE_OK, "case: %s", crane_case_error(c));
        rxrec *r = calloc(1, sizeof *r);
        char err[512];
        crane_result rc = crane_simulate_case(c, rec_rx, r, err, sizeof err);
        CHECK(rc == CRANE_OK, "simulate: %s", err);
        pend P = {crane_case_params(c)->g, 10.0, 0.1};
        gsl_odeiv2_system sys = {pend_rhs, NULL, 2, &P};
        gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, 1e-13, 1e-13);
        double y[2] = {asin(0.5 / 10.0), 0.0}, t = 0.0, maxd = 0.0, maxy = 0.0, tmax = 0.0;
        int zero_crossings = 0;
        for (int k = 0; k < r->n; k++) {
            if (r->t[k] > t) gsl_odeiv2_driver_apply(d, &t, r->t[k], y);
            double rx_ref = 10.0 * sin(y[0]);
            double dd = fabs(r->rx[k] - rx_ref);
            if (dd > maxd) { maxd = dd; tmax = r->t[k]; }
            if (fabs(r->ry[k]) > maxy) maxy = fabs(r->ry[k]);
            if (k > 0 && (r->rx[k] > 0) != (r->rx[k - 1] > 0)) zero_crossings++;
        }
        gsl_odeiv2_driver_free(d);
        printf("planar (%s): %d samples, %d passes through r = 0, max |r_x - pendulum| = %.3e m at t = %.2f s, "
               "max |r_y| = %.1e m\n", hoists[h], r->n, zero_crossings, maxd, tmax, maxy);
        CHECK(r->n == 601, "expected 601 samples, got %d", r->n);
        CHECK(zero_crossings >= 8, "the swing should pass through zero repeatedly (%d)", zero_crossings);
        CHECK(maxd < 1e-6, "planar swing differs from the damped pendulum by %.3e m (> 1e-6)", maxd);
        CHECK(maxy == 0.0, "a planar swing stays planar (|r_y| = %.3e)", maxy);
        free(r);
        crane_case_free(c);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_logs planar | ...\n");
        return 2;
    }
    if (!strcmp(argv[1], "planar")) test_planar();
    else {
        fprintf(stderr, "unknown test %s\n", argv[1]);
        return 2;
    }
    printf("%d checks, %d failed\n", checks, failures);
    return failures != 0;
}
