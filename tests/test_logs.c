/* test_logs.c: crane logs, the smoothing replay, rtg fit, and the swing damping.
 *   planar   a planar swing through r = 0 (r_y = 0) sees D_r exactly: the
 *            model's r_x against the single-cable pendulum with the same
 *            damping, phi'' = -(g/l) sin phi - D_r cos^2 phi phi' (an
 *            independent ODE in the swing angle, r_x = l sin phi, integrated
 *            by GSL's rk8pd at 1e-13), for hoist models none and quadratic:
 *            within 1e-6 m over 30 s
 *   replay   a known simulated run (trolley 0.6 m/s and lowering 0.24 m/s,
 *            initial swing 0.3 m, D_r = 0.3 1/s, 30 s) logged at 2 Hz, every
 *            column quantised in 4 cm steps plus 1 cm Gaussian noise
 *            (make_log, seed fixed), replayed from the log's motors: the
 *            spreader x_s within 1.5 x the log's noise floor (RMS of measured
 *            minus true x_s) of the measured x_s with lambda by GCV (clip =
 *            true) and by the discrepancy principle with the log's motor
 *            noise stated; with the nominal noise sqrt(q^2/12 + sigma^2),
 *            larger than this log's, within 2.5 x only (2.18 x measured);
 *            each time the fitted peak speed within 5% of the true one and
 *            the motion at rest after the log
 *   fit      the same log fitted from log time 112 s (t = 12 s of the run,
 *            trolley and hoist at rest, the swing free) through the API
 *            (crane_fit_log): D_r within 10% of the true 0.3 1/s, the swing
 *            r_x at 12 s within 1 cm of the true run's (its standard error is
 *            1.0 cm) and v_r_x within 3 of its standard errors,
 *            the x_s residual RMS within 1.15 x the log's noise floor over
 *            the fitted samples and below the residual before the fit
 *   dpar     the damping sensitivities: crane_rhs_dpar against central
 *            differences of crane_rhs (1e-7 relative), and the CVODES
 *            parameter columns of crane_sim_propagate (carried over two
 *            segments through S0) against central differences of the
 *            integration (1e-5 relative), for the three hoist models
 * Run: test_logs NAME [DIR]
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

/* ---- a known run, logged ---------------------------------------------------- */

#define LOG_Q 0.04      /* quantisation step, m */
#define LOG_SIGMA 0.01  /* Gaussian noise, m */
#define LOG_DT 0.5      /* 2 Hz */
#define LOG_T 30.0
#define TRUE_DR 0.3
#define TRUE_RX 0.3
#define TRUE_VRX 0.1
#define TRUE_VMAX 0.6
static const char *const truth_sets[] = {
    "crane.damping_r=0.3", "initial.l=6", "initial.x_T=-5", "initial.r_x=0.3", "initial.v_r_x=0.1",
    "inputs.x_T=0.2 for 3, 0 for 5, -0.2 for 3", "inputs.l=0.08 for 3, 0 for 4, -0.08 for 3",
    "sim.t_end=30", "sim.dt_out=0.5", "sim.rtol=1e-10", "sim.atol=1e-12"};
#define NTRUTH ((int)(sizeof truth_sets / sizeof truth_sets[0]))

typedef struct run {
    int n;
    double t[256], xT[256], l[256], xs[256], zs[256];
} run;

static int rec_run(void *user, const crane_sample *smp)
{
    run *r = user;
    if (r->n < 256) {
        r->t[r->n] = smp->t;
        r->xT[r->n] = smp->x[CRANE_X_T];
        r->l[r->n] = smp->x[CRANE_L];
        r->xs[r->n] = smp->p_s[0];
        r->zs[r->n] = smp->p_s[2];
        r->n++;
    }
    return 0;
}

static unsigned long long rng_state = 12345;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((rng_state >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) { return sqrt(-2.0 * log(urand())) * cos(2.0 * M_PI * urand()); }
static double measure(double v) { return LOG_Q * round(v / LOG_Q) + LOG_SIGMA * gauss(); }

/* the true run into *truth, the log (t,x_T,l,x_s,z_s; log clock starting at
 * 100 s) into DIR/log.csv; floor[] = RMS(measured - true) of x_T, l, x_s, z_s */
static void make_log(const char *dir, run *truth, double floor_[4])
{
    crane_case *c = crane_case_load(NULL, NTRUTH, truth_sets);
    CHECK(crane_case_status(c) == CRANE_OK, "truth case: %s", crane_case_error(c));
    char err[512];
    truth->n = 0;
    CHECK(crane_simulate_case(c, rec_run, truth, err, sizeof err) == CRANE_OK, "truth: %s", err);
    crane_case_free(c);
    char path[600];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *f = fopen(path, "w");
    fprintf(f, "t,x_T,l,x_s,z_s\n");
    double ss[4] = {0};
    rng_state = 12345;
    for (int k = 0; k < truth->n; k++) {
        double v[4] = {truth->xT[k], truth->l[k], truth->xs[k], truth->zs[k]}, mv[4];
        for (int j = 0; j < 4; j++) {
            mv[j] = measure(v[j]);
            ss[j] += (mv[j] - v[j]) * (mv[j] - v[j]);
        }
        fprintf(f, "%.2f,%.6f,%.6f,%.6f,%.6f\n", 100.0 + truth->t[k], mv[0], mv[1], mv[2], mv[3]);
    }
    fclose(f);
    for (int j = 0; j < 4; j++) floor_[j] = sqrt(ss[j] / truth->n);
}

static double *read_col(const char *path, int col, int *n)
{
    FILE *f = fopen(path, "r");
    if (!f) return NULL;
    char line[1024];
    double *v = calloc(4096, sizeof *v);
    *n = 0;
    if (!fgets(line, sizeof line, f)) { fclose(f); return v; }
    while (fgets(line, sizeof line, f) && *n < 4096) {
        char *s = line;
        for (int j = 0; j < col; j++) {
            s = strchr(s, ',');
            if (!s) break;
            s++;
        }
        if (s) v[(*n)++] = strtod(s, NULL);
    }
    fclose(f);
    return v;
}

/* one replay variant: returns the x_s RMS against the measured */
static double replay_variant(const char *dir, const char *label, const char *inputs_extra, const run *truth,
                             const double *fl, double bound)
{
    char ini[600];
    snprintf(ini, sizeof ini, "%s/replay.ini", dir);
    FILE *f = fopen(ini, "w");
    fprintf(f, "[crane]\ndamping_r = %g\n[initial]\nr_x = %g\nv_r_x = %g\n[inputs]\nfile = log.csv\n%s"
               "[sim]\nt_end = 40\ndt_out = 0.5\nrtol = 1e-10\natol = 1e-12\n",
            TRUE_DR, TRUE_RX, TRUE_VRX, inputs_extra);
    fclose(f);
    crane_case *c = crane_case_load(ini, 0, NULL);
    CHECK(crane_case_status(c) == CRANE_OK, "replay case (%s): %s", label, crane_case_error(c));
    if (crane_case_status(c)) { crane_case_free(c); return NAN; }
    run *rp = calloc(1, sizeof *rp);
    char err[512];
    CHECK(crane_simulate_case(c, rec_run, rp, err, sizeof err) == CRANE_OK, "replay: %s", err);
    crane_motion_fit mf;
    CHECK(crane_case_motion_fit(c, CRANE_X_T, &mf) == 1, "no fit report for x_T");
    printf("replay (%s): x_T by %s%s, lambda %.3g, edf %.1f of %d coefficients, residual RMS %.4f m, peak speed "
           "%.3f m/s at %.2f s (true %.3f), peak acc %.3f m/s^2 at %.2f s (true 0.2)\n",
           label, mf.method, mf.clipped ? " then raised to keep within the limits" : "", mf.lambda, mf.edf, mf.ncoef,
           mf.rms, mf.peak_vel, mf.t_peak_vel, TRUE_VMAX, mf.peak_acc, mf.t_peak_acc);
    int n;
    snprintf(ini, sizeof ini, "%s/log.csv", dir);
    double *xs_meas = read_col(ini, 3, &n);
    CHECK(n == truth->n && rp->n >= n, "log rows %d, truth %d, replay %d", n, truth->n, rp->n);
    double sm = 0, st = 0, sx = 0;
    for (int k = 0; k < n && k < rp->n; k++) {
        sm += pow(rp->xs[k] - xs_meas[k], 2);
        st += pow(rp->xs[k] - truth->xs[k], 2);
        sx += pow(rp->xT[k] - truth->xT[k], 2);
    }
    sm = sqrt(sm / n);
    st = sqrt(st / n);
    printf("replay (%s): x_s RMS vs measured %.4f m, vs true %.4f m (x_T vs true %.4f m); noise floor %.4f m: "
           "ratio %.2f (bound %.1f)\n", label, sm, st, sqrt(sx / n), fl[2], sm / fl[2], bound);
    CHECK(sm < bound * fl[2], "%s: replayed x_s is %.4f m RMS from the measured, above %.1f x the noise floor %.4f",
          label, sm, bound, fl[2]);
    CHECK(fabs(mf.peak_vel - TRUE_VMAX) < 0.05 * TRUE_VMAX, "fitted peak speed %.3f vs true %.3f", mf.peak_vel,
          TRUE_VMAX);
    /* after the log (t > 30 s): at rest */
    double vmax_after = 0;
    for (int k = 1; k < rp->n; k++)
        if (rp->t[k] > LOG_T + 2.0) vmax_after = fmax(vmax_after, fabs(rp->xT[k] - rp->xT[k - 1]) / LOG_DT);
    CHECK(vmax_after < 1e-7, "after the log the trolley moves at %.3e m/s", vmax_after);
    free(xs_meas);
    free(rp);
    crane_case_free(c);
    return sm;
}

static void test_replay(const char *dir)
{
    run *truth = calloc(1, sizeof *truth);
    double fl[4];
    make_log(dir, truth, fl);
    printf("replay: the log's noise floors (RMS measured - true) x_T %.4f l %.4f x_s %.4f z_s %.4f m\n", fl[0], fl[1],
           fl[2], fl[3]);
    char extra[300];
    /* no noise stated: GCV; clip = true because GCV's fit overshoots the hoist limit at the log's start by 1.3% */
    replay_variant(dir, "GCV, clip", "clip = true\n", truth, fl, 1.5);
    /* the motors' noise stated as it is in this log (clip: the hoist fit overshoots its limit at the start) */
    snprintf(extra, sizeof extra, "noise_x_T = %.6f\nnoise_l = %.6f\nclip = true\n", fl[0], fl[1]);
    replay_variant(dir, "noise stated", extra, truth, fl, 1.5);
    /* the nominal noise sqrt(q^2/12 + sigma^2), larger than this log's (positions at rest sit on
     * the 4 cm grid): the discrepancy principle smooths more; NOT within 1.5 x, bound 2.5 x */
    const double nominal = sqrt(LOG_Q * LOG_Q / 12.0 + LOG_SIGMA * LOG_SIGMA);
    snprintf(extra, sizeof extra, "noise_x_T = %.6f\nnoise_l = %.6f\n", nominal, nominal);
    replay_variant(dir, "nominal noise", extra, truth, fl, 2.5);
    free(truth);
}

typedef struct swing {
    int n;
    double t[256], rx[256], vrx[256];
} swing;

static int rec_swing(void *user, const crane_sample *smp)
{
    swing *r = user;
    if (r->n < 256) {
        r->t[r->n] = smp->t;
        r->rx[r->n] = smp->x[CRANE_R_X];
        r->vrx[r->n] = smp->x[CRANE_RATE(CRANE_R_X)];
        r->n++;
    }
    return 0;
}

static void test_fit(const char *dir)
{
    run *truth = calloc(1, sizeof *truth);
    double fl[4];
    make_log(dir, truth, fl);
    swing *sw = calloc(1, sizeof *sw);
    crane_case *tc = crane_case_load(NULL, NTRUTH, truth_sets);
    char err[512];
    CHECK(crane_simulate_case(tc, rec_swing, sw, err, sizeof err) == CRANE_OK, "truth: %s", err);
    crane_case_free(tc);
    const int k12 = 24; /* t = 12 s */
    CHECK(fabs(sw->t[k12] - 12.0) < 1e-9, "sample %d is at %g s", k12, sw->t[k12]);
    const double noise = sqrt(LOG_Q * LOG_Q / 12.0 + LOG_SIGMA * LOG_SIGMA);
    char ini[600], logp[600];
    snprintf(ini, sizeof ini, "%s/fit.ini", dir);
    snprintf(logp, sizeof logp, "%s/log.csv", dir);
    FILE *f = fopen(ini, "w");
    /* the motors by GCV (clip: see replay), the spreader weighted by the nominal noise */
    fprintf(f, "[inputs]\nfile = log.csv\nfile_from = 112\nclip = true\nnoise_x_s = %.6f\nnoise_z_s = %.6f\n", noise,
            noise);
    fclose(f);
    crane_case *c = crane_case_load(ini, 0, NULL);
    CHECK(crane_case_status(c) == CRANE_OK, "fit case: %s", crane_case_error(c));
    if (crane_case_status(c)) { free(truth); free(sw); crane_case_free(c); return; }
    crane_fit fit;
    crane_result rc = crane_fit_log(c, &fit);
    CHECK(rc == CRANE_OK, "fit: %s", fit.msg);
    double D = NAN, rx = NAN, vrx = NAN, seD = NAN, serx = NAN, sev = NAN;
    for (int k = 0; k < fit.np; k++) {
        if (!strcmp(fit.par[k].name, "damping_r")) { D = fit.par[k].value; seD = fit.par[k].se; }
        if (!strcmp(fit.par[k].name, "r_x")) { rx = fit.par[k].value; serx = fit.par[k].se; }
        if (!strcmp(fit.par[k].name, "v_r_x")) { vrx = fit.par[k].value; sev = fit.par[k].se; }
    }
    /* the noise floor over the fitted samples (t >= 12 s) */
    int n;
    double *xs_meas = read_col(logp, 3, &n), ss = 0;
    int nf = 0;
    for (int k = k12; k < n && k < truth->n; k++, nf++) ss += pow(xs_meas[k] - truth->xs[k], 2);
    double floor_x = sqrt(ss / nf);
    int qx = -1;
    for (int q = 0; q < fit.ncol; q++) if (!strcmp(fit.col[q], "x_s")) qx = q;
    printf("fit: %zu samples, %d iterations, %.2f s; D_r %.4f +- %.4f (true %.2f, %+.1f%%); r_x(12 s) %.4f +- %.4f (true %.4f); "
           "v_r_x %.4f +- %.4f (true %.4f)\n", fit.n, fit.iterations, fit.seconds, D, seD, TRUE_DR,
           100.0 * (D - TRUE_DR) / TRUE_DR, rx, serx, sw->rx[k12], vrx, sev, sw->vrx[k12]);
    CHECK(qx >= 0, "x_s not fitted");
    if (qx >= 0) {
        printf("fit: x_s residual RMS %.4f m before, %.4f m after; noise floor %.4f m (ratio %.2f)\n",
               fit.rms_before[qx], fit.rms_after[qx], floor_x, fit.rms_after[qx] / floor_x);
        CHECK(fit.rms_after[qx] < 1.15 * floor_x, "x_s residual %.4f above 1.15 x the floor %.4f", fit.rms_after[qx],
              floor_x);
        CHECK(fit.rms_after[qx] < fit.rms_before[qx], "the residual did not fall");
    }
    CHECK(fabs(D - TRUE_DR) < 0.1 * TRUE_DR, "D_r %.4f not within 10%% of %.2f", D, TRUE_DR);
    CHECK(fabs(rx - sw->rx[k12]) < 0.01, "r_x %.4f vs true %.4f", rx, sw->rx[k12]);
    CHECK(fabs(vrx - sw->vrx[k12]) < 3.0 * sev, "v_r_x %.4f vs true %.4f: more than 3 standard errors (%.4f)", vrx,
          sw->vrx[k12], sev);
    crane_fit_free(&fit);
    free(xs_meas);
    free(truth);
    free(sw);
    crane_case_free(c);
}

static void test_dpar(void)
{
    const crane_hoist hs[3] = {CRANE_HOIST_NONE, CRANE_HOIST_QUADRATIC, CRANE_HOIST_EXACT};
    for (int h = 0; h < 3; h++) {
        crane_params p;
        crane_params_default(&p);
        p.hoist = hs[h];
        double x[CRANE_NX] = {0};
        x[CRANE_L] = 8.0;
        x[CRANE_R_X] = 0.4; x[CRANE_R_Y] = -0.2; x[CRANE_RATE(CRANE_R_X)] = 0.1; x[CRANE_RATE(CRANE_R_Y)] = 0.3;
        x[CRANE_RATE(CRANE_X_T)] = 0.5; x[CRANE_RATE(CRANE_L)] = 0.2;
        if (hs[h] != CRANE_HOIST_NONE) { x[CRANE_THETA_S] = 0.3; x[CRANE_RATE(CRANE_THETA_S)] = -0.1; }
        double u[CRANE_NU] = {0.1, 0, 0.001, 0.2, -0.05}, J[CRANE_NX * CRANE_NPAR];
        CHECK(crane_rhs_dpar(&p, x, u, J) == 0, "crane_rhs_dpar failed");
        double worst = 0;
        for (int k = 0; k < CRANE_NPAR; k++) {
            double *D = k == 0 ? &p.D_r : k == 1 ? &p.D_alpha : &p.D_theta, d0 = *D, e = 1e-6;
            double fp[CRANE_NX], fm[CRANE_NX];
            *D = d0 + e; crane_rhs(&p, x, u, fp);
            *D = d0 - e; crane_rhs(&p, x, u, fm);
            *D = d0;
            for (int i = 0; i < CRANE_NX; i++) {
                double fd = (fp[i] - fm[i]) / (2 * e), an = J[i * CRANE_NPAR + k];
                double err = fabs(fd - an) / (fabs(fd) + 1e-3);
                if (err > worst) worst = err;
            }
        }
        /* the integration: two segments of 2 s, sensitivities carried through S0 */
        int pidx[3] = {0, 1, 2}, xidx[1] = {CRANE_R_X};
        crane_sens_req req = {1, xidx, 0, NULL, 0, NULL, 0, 3, pidx, NULL};
        double S[4 * CRANE_NX], S1[4 * CRANE_NX], x1[CRANE_NX], x2[CRANE_NX];
        crane_sim *s = crane_sim_create(&p, 1e-11, 1e-13);
        CHECK(crane_sim_propagate(s, x, u, NULL, 2.0, 1, x1, &req, S1, NAN, NULL) == CRANE_OK, "%s", crane_sim_error(s));
        req.S0 = S1;
        CHECK(crane_sim_propagate(s, x1, u, NULL, 2.0, 1, x2, &req, S, NAN, NULL) == CRANE_OK, "%s", crane_sim_error(s));
        crane_sim_free(s);
        double worst_int = 0;
        for (int k = 0; k < CRANE_NPAR; k++) {
            crane_params q = p;
            double *D = k == 0 ? &q.D_r : k == 1 ? &q.D_alpha : &q.D_theta, d0 = *D, e = 1e-4, xp[CRANE_NX], xm[CRANE_NX];
            for (int sgn = 0; sgn < 2; sgn++) {
                *D = d0 + (sgn ? -e : e);
                crane_sim *t = crane_sim_create(&q, 1e-12, 1e-14);
                double xa[CRANE_NX];
                crane_sim_propagate(t, x, u, NULL, 2.0, 1, xa, NULL, NULL, NAN, NULL);
                crane_sim_propagate(t, xa, u, NULL, 2.0, 1, sgn ? xm : xp, NULL, NULL, NAN, NULL);
                crane_sim_free(t);
            }
            double nrm = 0;
            for (int i = 0; i < CRANE_NX; i++) nrm = fmax(nrm, fabs(S[(1 + k) * CRANE_NX + i]));
            for (int i = 0; i < CRANE_NX; i++) {
                double fd = (xp[i] - xm[i]) / (2 * e);
                worst_int = fmax(worst_int, fabs(fd - S[(1 + k) * CRANE_NX + i]) / (nrm + 1e-12));
            }
        }
        printf("dpar (hoist %d): d xdot / dD vs central differences %.2e relative; CVODES parameter sensitivities "
               "over two chained segments vs central differences %.2e relative\n", h, worst, worst_int);
        CHECK(worst < 1e-7, "crane_rhs_dpar off by %.2e", worst);
        CHECK(worst_int < 1e-5, "parameter sensitivities off by %.2e", worst_int);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_logs planar | ...\n");
        return 2;
    }
    const char *dir = argc > 2 ? argv[2] : ".";
    if (!strcmp(argv[1], "planar")) test_planar();
    else if (!strcmp(argv[1], "replay")) test_replay(dir);
    else if (!strcmp(argv[1], "fit")) test_fit(dir);
    else if (!strcmp(argv[1], "dpar")) test_dpar();
    else {
        fprintf(stderr, "unknown test %s\n", argv[1]);
        return 2;
    }
    printf("%d checks, %d failed\n", checks, failures);
    return failures != 0;
}
