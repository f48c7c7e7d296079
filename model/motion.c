/* motion.c: crane logs (measured motor positions, and the measured spreader
 * for rtg fit) from a CSV, replayed through a penalised regression spline.
 *
 * CSV: a header row naming the columns, "t" (s) and any of x_v y_v theta_v
 * x_T l (motors, m, rad) and x_s y_s z_s theta_s (the measured spreader, m,
 * rad: read for rtg fit, not replayed); one row per sample, times strictly
 * increasing, no gap longer than 5 median sample intervals.
 *
 * Smoothing: each motor column y_i = s(t_i) + noise is fitted by a cubic
 * B-spline s = sum c_q B_q (GSL gsl_bspline; uniform knots every [inputs]
 * spline_dt, 0.5 s, at most as many coefficients as samples) minimising
 *   |y - X c|^2 + lambda |D c|^2
 * with the penalty |D c|^2 = integral of s'''(t)^2, the jerk, over the log
 * (O'Sullivan's penalised regression spline). The jerk, not the
 * acceleration, is penalised: a drive's acceleration profile (piecewise
 * constant up to its jerk) is then not shrunk towards zero, and the swing,
 * which the acceleration drives, is replayed closer (on the test log of
 * tests/test_logs.c replay, with GCV: x_s within 1.33 x the noise floor,
 * against 1.72 x with the integral of s''^2). The normal equations (X'X +
 * lambda D'D) c = X'y are banded (half-bandwidth 3) and solved by a banded
 * Cholesky factorisation. lambda:
 * - with a stated noise level sigma ([inputs] noise_x_T, noise_l, ... in m,
 *   noise_theta_v_deg in degrees) the discrepancy principle in its
 *   degrees-of-freedom form: RSS(lambda) = sigma^2 (n - tr H(lambda)), the
 *   expected residual of a linear smoother (the plain RSS = n sigma^2
 *   oversmooths: it takes the fitted degrees of freedom for noise);
 *   bisection on log lambda;
 * - otherwise generalised cross-validation, GCV(lambda) = n RSS /
 *   (n - tr H)^2, H = X (X'X + lambda D'D)^-1 X', minimised over log lambda.
 * The spline's second derivative drives the motored coordinate; its value and
 * slope at the start give the initial position and rate. Time: the
 * simulation's t = 0 is [inputs] file_from (a time of the log's t column;
 * default its first sample). After the log's last sample each motor brakes
 * at its [limits] acceleration to rest (none when it ended at rest) and is
 * held there. The fitted motion is checked against the [limits]
 * (acceleration, speed, trolley and cable range): beyond them is an error
 * naming coordinate, time and value, unless [inputs] clip = true: then
 * the smoothing is raised (lambda, bisection on its log) to the least that
 * keeps the fitted acceleration and speed within the limits, so the
 * replayed motion stays a smooth fit of the log (clipping the acceleration
 * itself would let the motor drift away from the log); a position outside
 * the range stays an error.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_bspline.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit.h>

#include "case_impl.h"

struct case_motion {
    double t0, t1;                      /* fitted range in simulation time (t0 <= 0 < t1), s */
    double tlog0;                       /* log time of the simulation's t = 0, s */
    gsl_bspline_workspace *bw[CRANE_NU]; /* NULL where the CSV has no column */
    gsl_vector *coef[CRANE_NU];
    gsl_matrix *dB;
    double amax[CRANE_NU];              /* acceleration limit (braking) */
    double p1[CRANE_NU], v1[CRANE_NU];  /* state at t1 */
    double tstop[CRANE_NU];             /* braking to rest ends at t1 + tstop */
    crane_motion_fit rep[CRANE_NU];
    /* the log itself, simulation time (for rtg fit) */
    size_t n;
    double *t;
    double *col[CRANE_NU + CASE_NMEAS]; /* NULL where absent */
};

static const char *const motion_cols[CRANE_NU + CASE_NMEAS] = {"x_v", "y_v", "theta_v", "x_T", "l",
                                                               "x_s", "y_s", "z_s", "theta_s"};

static crane_result fail(crane_case *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
#include <stdarg.h>
static crane_result fail(crane_case *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err, sizeof c->err, fmt, ap);
    va_end(ap);
    c->status = CRANE_ERR_INPUT;
    return CRANE_ERR_INPUT;
}

static char *resolve(const crane_case *c, const char *name)
{
    size_t dn = 0;
    if (name[0] != '/' && c->motion_entry->line > 0 && c->path) {
        const char *slash = strrchr(c->path, '/');
        if (slash) dn = (size_t)(slash - c->path) + 1;
    }
    char *p = rtg_malloc(dn + strlen(name) + 1);
    if (!p) return NULL;
    memcpy(p, c->path ? c->path : "", dn);
    strcpy(p + dn, name);
    return p;
}

void case_free_motion(crane_case *c)
{
    case_motion *m = c->motion;
    if (!m) return;
    for (int i = 0; i < CRANE_NU; i++) {
        if (m->bw[i]) gsl_bspline_free(m->bw[i]);
        if (m->coef[i]) gsl_vector_free(m->coef[i]);
    }
    for (int i = 0; i < CRANE_NU + CASE_NMEAS; i++) rtg_free(m->col[i]);
    rtg_free(m->t);
    if (m->dB) gsl_matrix_free(m->dB);
    rtg_free(m);
    c->motion = NULL;
}

/* ---- the penalised regression spline -------------------------------------- */

#define HB 3 /* half-bandwidth of X'X and of the penalty matrix (cubic B-splines) */

/* Banded symmetric positive definite matrix, A[i*(HB+1) + d] = A(i, i+d). */
typedef struct pspline {
    size_t n, p;
    size_t *first;   /* first nonzero basis function of each row of X */
    double *xv;      /* its 4 values, xv[r*4 + k] */
    const double *y;
    double *G;       /* X'X, banded */
    double *P;       /* the penalty integral of B_i''' B_j''', banded */
    double *Xty;     /* X'y */
    double *A, *c, *z;
    double yy;
} pspline;

/* in-place banded Cholesky A = R'R (upper R in the same storage); 1 if not positive definite */
static int band_chol(double *A, size_t p)
{
    for (size_t i = 0; i < p; i++) {
        double d = A[i * (HB + 1)];
        for (size_t k = (i > HB ? i - HB : 0); k < i; k++) {
            double r = A[k * (HB + 1) + (i - k)];
            d -= r * r;
        }
        if (!(d > 0.0)) return 1;
        d = sqrt(d);
        A[i * (HB + 1)] = d;
        for (size_t j = i + 1; j <= i + HB && j < p; j++) {
            double v = A[i * (HB + 1) + (j - i)];
            for (size_t k = (j > HB ? j - HB : 0); k < i; k++)
                v -= A[k * (HB + 1) + (i - k)] * A[k * (HB + 1) + (j - k)];
            A[i * (HB + 1) + (j - i)] = v / d;
        }
    }
    return 0;
}

/* solve R'R x = b in place */
static void band_solve(const double *R, size_t p, double *b)
{
    for (size_t i = 0; i < p; i++) {
        double v = b[i];
        for (size_t k = (i > HB ? i - HB : 0); k < i; k++) v -= R[k * (HB + 1) + (i - k)] * b[k];
        b[i] = v / R[i * (HB + 1)];
    }
    for (size_t ii = p; ii-- > 0;) {
        double v = b[ii];
        for (size_t j = ii + 1; j <= ii + HB && j < p; j++) v -= R[ii * (HB + 1) + (j - ii)] * b[j];
        b[ii] = v / R[ii * (HB + 1)];
    }
}

/* fit at lambda: coefficients into ps->c, returns RSS (or -1 if singular);
 * trH (may be NULL) gets tr H = tr(A^-1 X'X) */
static double ps_fit(pspline *ps, double lambda, double *trH)
{
    size_t p = ps->p;
    for (size_t i = 0; i < p * (HB + 1); i++) ps->A[i] = ps->G[i] + lambda * ps->P[i];
    if (band_chol(ps->A, p)) return -1.0;
    memcpy(ps->c, ps->Xty, p * sizeof *ps->c);
    band_solve(ps->A, p, ps->c);
    double rss = 0.0;
    for (size_t r = 0; r < ps->n; r++) {
        double f = 0.0;
        for (int k = 0; k < 4; k++) f += ps->xv[r * 4 + k] * ps->c[ps->first[r] + k];
        double e = ps->y[r] - f;
        rss += e * e;
    }
    if (trH) {
        /* tr(A^-1 G) = sum_j (A^-1 G e_j)_j: column j of G has at most 2 HB + 1 entries */
        double tr = 0.0;
        for (size_t j = 0; j < p; j++) {
            memset(ps->z, 0, p * sizeof *ps->z);
            for (size_t i = (j > HB ? j - HB : 0); i <= j + HB && i < p; i++)
                ps->z[i] = i <= j ? ps->G[i * (HB + 1) + (j - i)] : ps->G[j * (HB + 1) + (i - j)];
            band_solve(ps->A, p, ps->z);
            tr += ps->z[j];
        }
        *trH = tr;
    }
    return rss;
}

static double ps_gcv(pspline *ps, double loglam)
{
    double tr;
    double rss = ps_fit(ps, pow(10.0, loglam), &tr);
    if (rss < 0) return INFINITY;
    double d = (double)ps->n - tr;
    return d > 0 ? (double)ps->n * rss / (d * d) : INFINITY;
}

/* Choose lambda and fit: noise > 0: discrepancy principle, else GCV. The
 * scale of lambda is tr(X'X)/tr(D'D), searched over 10^-10..10^8 of it. */
static int ps_choose(pspline *ps, double noise, crane_motion_fit *rep)
{
    double tg = 0, tp = 0;
    for (size_t i = 0; i < ps->p; i++) { tg += ps->G[i * (HB + 1)]; tp += ps->P[i * (HB + 1)]; }
    const double base = log10(tg / tp);
    double lo = base - 10.0, hi = base + 8.0, ll = base;
    if (noise > 0) {
        /* E[RSS] = sigma^2 (n - 2 tr H + tr H^2) ~ sigma^2 (n - tr H) for a
         * linear smoother: solve RSS(lambda) = sigma^2 (n - tr H(lambda)) */
        const double s2 = noise * noise;
        rep->method = "discrepancy";
        /* g(lambda) = RSS - sigma^2 (n - tr H): positive for the smoothest
         * fits, negative in between, and back to 0 at interpolation (tr H ->
         * n): the root wanted is the first sign change coming from the
         * smooth side, found on a grid and then by bisection */
        double tr, gprev = 0, lprev = hi;
        int found = 0;
        for (int k = 0; k <= 72; k++) {
            double x = hi - (hi - lo) * k / 72.0, r = ps_fit(ps, pow(10.0, x), &tr);
            if (r < 0) return 1;
            double g = r - s2 * ((double)ps->n - tr);
            if (k == 0 && g <= 0) break;
            /* (a sign change next to interpolation, tr H near n, is not a fit) */
            if (tr > 0.8 * (double)ps->n) break;
            if (k > 0 && gprev > 0 && g <= 0) { found = 1; lo = x; hi = lprev; break; }
            gprev = g;
            lprev = x;
        }
        if (!found && gprev > 0) {
            /* the log is noisier than stated: interpolating it would be worse than GCV */
            rep->note = "the log's residual exceeds the stated noise at every smoothing: lambda by GCV instead";
            noise = 0;
        } else if (!found) {
            ll = hi;
            rep->note = "the stated noise exceeds the residual of the smoothest fit";
        } else {
            for (int it = 0; it < 40; it++) {
                double mid = 0.5 * (lo + hi);
                double r = ps_fit(ps, pow(10.0, mid), &tr);
                if (r < 0) return 1;
                if (r - s2 * ((double)ps->n - tr) <= 0) lo = mid;
                else hi = mid;
            }
            ll = 0.5 * (lo + hi);
        }
    }
    if (!(noise > 0)) {
        rep->method = "gcv";
        /* grid, then golden section around the best point */
        double best = INFINITY, bl = lo;
        for (int k = 0; k <= 36; k++) {
            double x = lo + (hi - lo) * k / 36.0, g = ps_gcv(ps, x);
            if (g < best) { best = g; bl = x; }
        }
        double a = bl - 0.5, b = bl + 0.5;
        const double gr = 0.5 * (sqrt(5.0) - 1.0);
        double x1 = b - gr * (b - a), x2 = a + gr * (b - a), g1 = ps_gcv(ps, x1), g2 = ps_gcv(ps, x2);
        for (int it = 0; it < 30; it++) {
            if (g1 < g2) { b = x2; x2 = x1; g2 = g1; x1 = b - gr * (b - a); g1 = ps_gcv(ps, x1); }
            else { a = x1; x1 = x2; g1 = g2; x2 = a + gr * (b - a); g2 = ps_gcv(ps, x2); }
        }
        ll = g1 < g2 ? x1 : x2;
        if (!(fmin(g1, g2) <= best)) ll = bl;
    }
    double tr;
    double rss = ps_fit(ps, pow(10.0, ll), &tr);
    if (rss < 0) return 1;
    rep->loglam_max = base + 8.0;
    rep->lambda = pow(10.0, ll);
    rep->edf = tr;
    rep->rms = sqrt(rss / (double)ps->n);
    return 0;
}

/* spline value, slope and curvature at t (inside [t0, t1]) */
static void spline_eval(const case_motion *m, int i, double t, double *p, double *v, double *a)
{
    gsl_bspline_deriv_eval(t, 2, m->dB, m->bw[i]);
    double pp = 0, vv = 0, aa = 0;
    for (size_t q = 0; q < m->coef[i]->size; q++) {
        double cq = gsl_vector_get(m->coef[i], q);
        pp += cq * gsl_matrix_get(m->dB, q, 0);
        vv += cq * gsl_matrix_get(m->dB, q, 1);
        aa += cq * gsl_matrix_get(m->dB, q, 2);
    }
    *p = pp;
    *v = vv;
    *a = aa;
}

static const char *const coord_name[CRANE_NU] = {"gantry X (x_v)", "gantry Y (y_v)", "gantry yaw (theta_v)",
                                                  "trolley (x_T)", "hoist (l)"};
static const char *const acc_key[CRANE_NU] = {"gantry_acc", "gantry_acc", "yaw_acc_deg", "trolley_acc", "hoist_acc"};
static const char *const vel_key[CRANE_NU] = {"gantry_vel", "gantry_vel", "yaw_vel_deg", "trolley_vel", "hoist_vel"};

/* Scan the replayed part [0, t1] against the limits; peaks into the
 * report. Returns 0 when within, else 1 (acceleration), 2 (speed),
 * 3 (position) with the first violation's time and value and the limit's
 * description in lim. */
static int scan_limits(crane_case *c, int i, double *tv, double *val, char *lim, size_t limlen)
{
    case_motion *m = c->motion;
    crane_motion_fit *rep = &m->rep[i];
    const crane_limits *L = &c->limits;
    const double deg = i == CRANE_THETA_V ? 180.0 / M_PI : 1.0;
    const char *unit = i == CRANE_THETA_V ? "deg" : "m";
    double lo = -INFINITY, hi = INFINITY;
    const char *rkey = "";
    if (i == CRANE_X_T) { lo = L->trolley_min; hi = L->trolley_max; rkey = "trolley_min/trolley_max"; }
    if (i == CRANE_L) { lo = L->cable_min; hi = L->cable_max; rkey = "cable_min/cable_max"; }
    double span = m->t1;
    size_t nstep = (size_t)fmin(2e5, ceil(span / (c->spline_dt / 20.0)));
    if (nstep < 200) nstep = 200;
    const double tol = 1e-9;
    rep->peak_vel = rep->peak_acc = 0.0;
    int found = 0;
    for (size_t k = 0; k <= nstep; k++) {
        double t = span * (double)k / (double)nstep, p, v, a;
        spline_eval(m, i, t, &p, &v, &a);
        if (fabs(v) > rep->peak_vel) { rep->peak_vel = fabs(v); rep->t_peak_vel = t; }
        if (fabs(a) > rep->peak_acc) { rep->peak_acc = fabs(a); rep->t_peak_acc = t; }
        if (found) continue;
        if (fabs(a) > L->acc[i] * (1.0 + tol)) {
            found = 1;
            *val = a * deg;
            snprintf(lim, limlen, "[limits] %s = %g", acc_key[i], L->acc[i] * deg);
        } else if (fabs(v) > L->vel[i] * (1.0 + tol)) {
            found = 2;
            *val = v * deg;
            snprintf(lim, limlen, "[limits] %s = %g", vel_key[i], L->vel[i] * deg);
        } else if (p < lo - 1e-9 || p > hi + 1e-9) {
            found = 3;
            *val = p;
            snprintf(lim, limlen, "the range [%g, %g] %s ([limits] %s)", lo, hi, unit, rkey);
        }
        if (found) *tv = t;
    }
    /* braking to rest after the last sample */
    double pstop = m->p1[i] + (m->v1[i] >= 0 ? 1.0 : -1.0) * m->v1[i] * m->v1[i] / (2.0 * m->amax[i]);
    if (!found && (pstop < lo - 1e-9 || pstop > hi + 1e-9)) {
        found = 3;
        *val = pstop;
        *tv = m->t1 + m->tstop[i];
        snprintf(lim, limlen, "the range [%g, %g] %s ([limits] %s; braking at %s after the log's end)", lo, hi, unit,
                 rkey, acc_key[i]);
    }
    return found;
}

/* coefficients of ps into column i, its end state and braking */
static void set_column(case_motion *m, int i, const pspline *ps)
{
    for (size_t q = 0; q < ps->p; q++) gsl_vector_set(m->coef[i], q, ps->c[q]);
    double a1;
    spline_eval(m, i, m->t1, &m->p1[i], &m->v1[i], &a1);
    m->tstop[i] = fabs(m->v1[i]) / m->amax[i];
}

static crane_result check_limits(crane_case *c, const char *path, int i, pspline *ps)
{
    case_motion *m = c->motion;
    crane_motion_fit *rep = &m->rep[i];
    static const char *const what_s[4] = {"", "acceleration", "speed", "position"};
    const double deg = i == CRANE_THETA_V ? 180.0 / M_PI : 1.0;
    double tv = 0, val = 0;
    char lim[200];
    int w = scan_limits(c, i, &tv, &val, lim, sizeof lim);
    if (w && w < 3 && c->clip) {
        /* the least extra smoothing that keeps acceleration and speed within the limits */
        double lo = log10(rep->lambda), hi = rep->loglam_max, tr;
        if (ps_fit(ps, pow(10.0, hi), NULL) < 0) return CRANE_ERR_NOMEM;
        set_column(m, i, ps);
        int wh = scan_limits(c, i, &tv, &val, lim, sizeof lim);
        if (!wh) {
            for (int it = 0; it < 40; it++) {
                double mid = 0.5 * (lo + hi);
                ps_fit(ps, pow(10.0, mid), NULL);
                set_column(m, i, ps);
                if (scan_limits(c, i, &tv, &val, lim, sizeof lim)) lo = mid;
                else hi = mid;
            }
            rep->lambda_chosen = rep->lambda;
            rep->lambda = pow(10.0, hi);
            double rss = ps_fit(ps, rep->lambda, &tr);
            set_column(m, i, ps);
            rep->rms = sqrt(rss / (double)ps->n);
            rep->edf = tr;
            rep->clipped = 1;
            w = scan_limits(c, i, &tv, &val, lim, sizeof lim);
        } else {
            w = wh;
        }
    }
    if (w)
        return fail(c, "%s: column %s: the fitted %s motion reaches %s %.4g at t = %.3f s (log time), beyond %s "
                       "(residual RMS %.3g, lambda by %s)%s",
                    path, motion_cols[i], coord_name[i], what_s[w], val, tv + m->tlog0, lim, rep->rms * deg,
                    rep->method,
                    w == 3 ? "" : c->clip ? ": even the smoothest fit does" :
                    ": state the log's noise ([inputs] noise_...) or set [inputs] clip = true to smooth it "
                    "within the limits");
    return CRANE_OK;
}

static crane_result fit_log(crane_case *c, const char *path, const double *data, size_t nrow, int ncol, int tcol,
                            const int *col_of)
{
    case_motion *m = rtg_calloc(1, sizeof *m);
    if (!m) return CRANE_ERR_NOMEM;
    c->motion = m;
    const double tfirst = data[tcol], tlast = data[(nrow - 1) * (size_t)ncol + tcol];
    /* gaps: longer than 5 median intervals */
    double *dt = rtg_malloc((nrow - 1) * sizeof *dt);
    if (!dt) return CRANE_ERR_NOMEM;
    for (size_t r = 0; r + 1 < nrow; r++) dt[r] = data[(r + 1) * (size_t)ncol + tcol] - data[r * (size_t)ncol + tcol];
    double med = rtg_median(dt, nrow - 1);
    for (size_t r = 0; r + 1 < nrow; r++) {
        double a = data[r * (size_t)ncol + tcol], b = data[(r + 1) * (size_t)ncol + tcol];
        if (b - a > 5.0 * med) {
            rtg_free(dt);
            return fail(c, "%s: a gap of %g s between the samples at t = %g s and t = %g s (the median sample "
                           "interval is %g s): the log must be sampled without gaps (split it, or give --from after "
                           "the gap)",
                        path, b - a, a, b, med);
        }
    }
    rtg_free(dt);
    double tstart = isnan(c->file_from) ? tfirst : c->file_from;
    if (!(tstart >= tfirst && tstart < tlast))
        return crane_case_fail(c, "inputs", "file_from", "%g s is outside the log's time range [%g, %g] s", tstart,
                               tfirst, tlast);
    m->tlog0 = tstart;
    m->t0 = tfirst - tstart;
    m->t1 = tlast - tstart;
    m->n = nrow;
    m->t = rtg_malloc(nrow * sizeof *m->t);
    if (!m->t) return CRANE_ERR_NOMEM;
    for (size_t r = 0; r < nrow; r++) m->t[r] = data[r * (size_t)ncol + tcol] - tstart;
    for (int j = 0; j < ncol; j++) {
        int k = col_of[j];
        if (k < 0) continue;
        m->col[k] = rtg_malloc(nrow * sizeof *m->col[k]);
        if (!m->col[k]) return CRANE_ERR_NOMEM;
        for (size_t r = 0; r < nrow; r++) m->col[k][r] = data[r * (size_t)ncol + j];
    }
    /* knots every spline_dt, but no more than the samples can fix (nbreak + 2
     * coefficients <= nrow); clamped in floating point first, since a long
     * log over a tiny spline_dt does not fit a size_t */
    double span = m->t1 - m->t0;
    double nb = ceil(span / c->spline_dt) + 1.0;
    size_t nbreak = nb < (double)nrow ? (size_t)nb : nrow;
    if (nbreak < 2) nbreak = 2;
    if (nbreak > 2 && nbreak + 2 > nrow) nbreak = nrow > 4 ? nrow - 2 : 2;
    const size_t p = nbreak + 2;
    m->dB = gsl_matrix_alloc(p, 3);
    gsl_vector *B4 = gsl_vector_alloc(4);
    pspline ps = {0};
    ps.n = nrow;
    ps.p = p;
    ps.first = rtg_malloc(nrow * sizeof *ps.first);
    ps.xv = rtg_malloc(nrow * 4 * sizeof *ps.xv);
    ps.G = rtg_calloc(p * (HB + 1), sizeof *ps.G);
    ps.P = rtg_calloc(p * (HB + 1), sizeof *ps.P);
    ps.A = rtg_malloc(p * (HB + 1) * sizeof *ps.A);
    ps.Xty = rtg_malloc(p * sizeof *ps.Xty);
    ps.c = rtg_malloc(p * sizeof *ps.c);
    ps.z = rtg_malloc(p * sizeof *ps.z);
    crane_result rc = CRANE_OK;
    if (!m->dB || !B4 || !ps.first || !ps.xv || !ps.G || !ps.P || !ps.A || !ps.Xty || !ps.c || !ps.z)
        rc = CRANE_ERR_NOMEM;
    /* D'D of the second differences (1, -2, 1), banded */
    int first_col = 1;
    for (int j = 0; j < ncol && !rc; j++) {
        int k = col_of[j];
        if (k < 0 || k >= CRANE_NU) continue;
        m->bw[k] = gsl_bspline_alloc(4, nbreak);
        m->coef[k] = gsl_vector_alloc(p);
        if (!m->bw[k] || !m->coef[k]) { rc = CRANE_ERR_NOMEM; break; }
        gsl_bspline_knots_uniform(m->t0, m->t1, m->bw[k]);
        if (first_col) {
            /* the same knots for every column: X, X'X once */
            for (size_t r = 0; r < nrow; r++) {
                size_t istart, iend;
                if (gsl_bspline_eval_nonzero(m->t[r], B4, &istart, &iend, m->bw[k])) { rc = CRANE_ERR_NOMEM; break; }
                ps.first[r] = istart;
                for (int q = 0; q < 4; q++) ps.xv[r * 4 + q] = gsl_vector_get(B4, (size_t)q);
            }
            if (rc) break;
            for (size_t r = 0; r < nrow; r++)
                for (int a = 0; a < 4; a++)
                    for (int b = a; b < 4; b++)
                        ps.G[(ps.first[r] + (size_t)a) * (HB + 1) + (size_t)(b - a)] += ps.xv[r * 4 + a] * ps.xv[r * 4 + b];
            /* the penalty integral of s'''^2: B''' is constant on each knot
             * interval, so the 2-point Gauss-Legendre rule is exact */
            gsl_matrix *dB4 = gsl_matrix_alloc(4, 4);
            if (!dB4) { rc = CRANE_ERR_NOMEM; break; }
            const double h = (m->t1 - m->t0) / (double)(nbreak - 1), gq = 0.5 / sqrt(3.0);
            for (size_t iv = 0; iv + 1 < nbreak; iv++)
                for (int g = 0; g < 2; g++) {
                    double tq = m->t0 + h * ((double)iv + 0.5 + (g ? gq : -gq));
                    size_t istart, iend;
                    gsl_bspline_deriv_eval_nonzero(tq, 3, dB4, &istart, &iend, m->bw[k]);
                    for (int a = 0; a < 4; a++)
                        for (int b = a; b < 4; b++)
                            ps.P[(istart + (size_t)a) * (HB + 1) + (size_t)(b - a)] +=
                                0.5 * h * gsl_matrix_get(dB4, (size_t)a, 3) * gsl_matrix_get(dB4, (size_t)b, 3);
                }
            gsl_matrix_free(dB4);
            first_col = 0;
        }
        ps.y = m->col[k];
        memset(ps.Xty, 0, p * sizeof *ps.Xty);
        for (size_t r = 0; r < nrow; r++)
            for (int a = 0; a < 4; a++) ps.Xty[ps.first[r] + (size_t)a] += ps.xv[r * 4 + a] * ps.y[r];
        crane_motion_fit *rep = &m->rep[k];
        rep->present = 1;
        rep->column = motion_cols[k];
        rep->noise = c->noise[k] > 0 ? c->noise[k] : 0.0;
        rep->ncoef = (int)p;
        rep->nsamples = (int)nrow;
        rep->clip = c->clip;
        if (ps_choose(&ps, rep->noise, rep)) {
            rc = fail(c, "%s: the spline fit of column '%s' failed (singular system)", path, motion_cols[k]);
            break;
        }
        m->amax[k] = c->limits.acc[k];
        set_column(m, k, &ps);
        rc = check_limits(c, path, k, &ps);
    }
    gsl_vector_free(B4);
    rtg_free(ps.first);
    rtg_free(ps.xv);
    rtg_free(ps.G);
    rtg_free(ps.P);
    rtg_free(ps.A);
    rtg_free(ps.Xty);
    rtg_free(ps.c);
    rtg_free(ps.z);
    if (!rc) {
        int have[CRANE_NU];
        double pos[CRANE_NU], vel[CRANE_NU], acc[CRANE_NU];
        case_motion_eval(c, 0.0, have, pos, vel, acc);
        for (int i = 0; i < CRANE_NU; i++)
            if (have[i]) {
                c->x0[i] = pos[i] - (i == CRANE_L ? c->cable_offset : 0.0);
                c->x0[CRANE_RATE(i)] = vel[i];
            }
    }
    return rc;
}

crane_result case_load_motion(crane_case *c)
{
    case_entry *e = c->motion_entry;
    char *path = resolve(c, e->value);
    if (!path) return CRANE_ERR_NOMEM;
    FILE *f = fopen(path, "r");
    if (!f) {
        crane_result r = fail(c, "%s:%d: [inputs] file: cannot open '%s': %s", e->file, e->line, path,
                              strerror(errno));
        rtg_free(path);
        return r;
    }
    crane_result rc = CRANE_OK;
    int col_of[16], ncol = 0, tcol = -1;
    double *data = NULL;
    size_t nrow = 0, cap = 0;
    char line[4096];
    int lineno = 0;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    rtg_input_note(path);
    /* lines through rtg_read_line: a byte-order mark skipped, a NUL byte or
     * an over-long line an error */
#define MOTION_LINE(lr)                                                                                      \
    ((lr) == RTG_LINE_LONG  ? fail(c, "%s:%d: line longer than %zu characters", path, lineno, sizeof line - 2) \
     : (lr) == RTG_LINE_NUL ? fail(c, "%s:%d: NUL byte in the line (not a text file?)", path, lineno)          \
                            : CRANE_OK)
    int lr = rtg_read_line(f, line, sizeof line, &lineno);
    if (lr <= RTG_LINE_EOF) {
        rc = lr == RTG_LINE_EOF || lr == RTG_LINE_ERROR ? fail(c, "%s:1: empty motion file", path) : MOTION_LINE(lr);
        goto out;
    }
    for (char *tok = strtok(line, ",\r\n"); tok; tok = strtok(NULL, ",\r\n")) {
        while (*tok == ' ') tok++;
        char *end = tok + strlen(tok);
        while (end > tok && end[-1] == ' ') *--end = '\0';
        if (ncol == 16) { rc = fail(c, "%s:1: too many columns", path); goto out; }
        int k = -2;
        if (!strcmp(tok, "t")) { k = -1; tcol = ncol; }
        for (int i = 0; i < CRANE_NU + CASE_NMEAS; i++)
            if (!strcmp(tok, motion_cols[i])) k = i;
        if (k == -2) {
            rc = fail(c, "%s:1: unknown column '%s' (known: t x_v y_v theta_v x_T l x_s y_s z_s theta_s)", path, tok);
            goto out;
        }
        for (int j = 0; j < ncol; j++)
            if (col_of[j] == k) { rc = fail(c, "%s:1: column '%s' given twice", path, tok); goto out; }
        col_of[ncol++] = k;
    }
    int nmotor = 0;
    for (int j = 0; j < ncol; j++)
        if (col_of[j] >= 0 && col_of[j] < CRANE_NU) {
            nmotor++;
            case_entry *pe = c->input_entry[col_of[j]];
            if (pe) {
                char where[600];
                if (pe->line > 0) snprintf(where, sizeof where, "%s:%d: [inputs] %s", pe->file, pe->line, pe->key);
                else snprintf(where, sizeof where, "--set inputs.%s", pe->key);
                rc = fail(c, "%s: a profile for a coordinate the motion file '%s' also drives (column %s): give one "
                          "or the other", where, path, motion_cols[col_of[j]]);
                goto out;
            }
        }
    if (tcol < 0 || nmotor < 1) { rc = fail(c, "%s:1: need a 't' column and at least one motor column (x_v y_v theta_v x_T l)", path); goto out; }
    while ((lr = rtg_read_line(f, line, sizeof line, &lineno)) != RTG_LINE_EOF && lr != RTG_LINE_ERROR) {
        if (lr != RTG_LINE_OK) { rc = MOTION_LINE(lr); goto out; }
        char *s = line;
        while (*s == ' ' || *s == '\t') s++;
        if (*s == '\n' || *s == '\r' || *s == '\0' || *s == '#') continue;
        if (nrow == cap) {
            cap = cap ? 2 * cap : 256;
            double *nd = rtg_realloc(data, cap * (size_t)ncol * sizeof *nd);
            if (!nd) { rc = CRANE_ERR_NOMEM; goto out; }
            data = nd;
        }
        double *row = data + nrow * (size_t)ncol;
        for (int j = 0; j < ncol; j++) {
            char *end;
            errno = 0;
            double v = strtod(s, &end);
            if (end == s || errno == ERANGE || !isfinite(v)) {
                rc = fail(c, "%s:%d: column %d: expected a finite number", path, lineno, j + 1);
                goto out;
            }
            row[j] = v;
            s = end;
            while (*s == ' ' || *s == '\t') s++;
            if (j < ncol - 1) {
                if (*s != ',') { rc = fail(c, "%s:%d: expected %d columns", path, lineno, ncol); goto out; }
                s++;
            }
        }
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') s++;
        if (*s) { rc = fail(c, "%s:%d: expected %d columns", path, lineno, ncol); goto out; }
        if (nrow > 0 && !(row[tcol] > data[(nrow - 1) * (size_t)ncol + tcol])) {
            rc = fail(c, "%s:%d: time %g is not after the previous time %g", path, lineno, row[tcol],
                      data[(nrow - 1) * (size_t)ncol + tcol]);
            goto out;
        }
        nrow++;
    }
    if (lr == RTG_LINE_ERROR) { rc = fail(c, "%s: read error", path); goto out; }
    if (nrow < 8) { rc = fail(c, "%s: need at least 8 samples, got %zu", path, nrow); goto out; }
    rc = fit_log(c, path, data, nrow, ncol, tcol, col_of);
out:
    gsl_set_error_handler(old);
    if (rc == CRANE_ERR_NOMEM) { c->status = rc; snprintf(c->err, sizeof c->err, "out of memory"); }
    rtg_free(data);
    fclose(f);
    rtg_free(path);
    return rc;
}

int case_motion_eval(const crane_case *c, double t, int have[CRANE_NU], double pos[CRANE_NU],
                     double vel[CRANE_NU], double acc[CRANE_NU])
{
    case_motion *m = c->motion;
    for (int i = 0; i < CRANE_NU; i++) {
        have[i] = m && m->bw[i];
        if (!have[i]) continue;
        double p, v, a;
        if (t <= m->t1) {
            spline_eval(m, i, t < m->t0 ? m->t0 : t, &p, &v, &a);
        } else {
            /* braking at the acceleration limit to rest, then held */
            double s = m->v1[i] >= 0 ? 1.0 : -1.0, tb = fmin(t - m->t1, m->tstop[i]);
            a = t - m->t1 < m->tstop[i] ? -s * m->amax[i] : 0.0;
            v = m->v1[i] - s * m->amax[i] * tb;
            p = m->p1[i] + m->v1[i] * tb - 0.5 * s * m->amax[i] * tb * tb;
            if (!(t - m->t1 < m->tstop[i])) v = 0.0;
        }
        pos[i] = p;
        vel[i] = v;
        acc[i] = a;
    }
    return 0;
}

void case_motion_range(const crane_case *c, double *t0, double *t1)
{
    *t0 = c->motion ? c->motion->t0 : 0.0;
    *t1 = c->motion ? c->motion->t1 : 0.0;
}

int case_motion_switches(const crane_case *c, double *sw)
{
    case_motion *m = c->motion;
    if (!m) return 0;
    int n = 0;
    sw[n++] = m->t1;
    for (int i = 0; i < CRANE_NU; i++)
        if (m->bw[i] && m->tstop[i] > 0) sw[n++] = m->t1 + m->tstop[i];
    return n;
}

int crane_case_motion_fit(const crane_case *c, int coord, crane_motion_fit *out)
{
    memset(out, 0, sizeof *out);
    if (!c->motion || coord < 0 || coord >= CRANE_NU || !c->motion->bw[coord]) return 0;
    *out = c->motion->rep[coord];
    out->end_speed = c->motion->v1[coord];
    return 1;
}

int case_log(const crane_case *c, size_t *n, const double **t, const double *const **cols)
{
    if (!c->motion) return 0;
    *n = c->motion->n;
    *t = c->motion->t;
    *cols = (const double *const *)c->motion->col;
    return 1;
}

int case_motion_breaks(const crane_case *c, double **out)
{
    case_motion *m = c->motion;
    *out = NULL;
    if (!m) return 0;
    for (int i = 0; i < CRANE_NU; i++)
        if (m->bw[i]) {
            size_t nb = gsl_bspline_nbreak(m->bw[i]);
            double *b = rtg_malloc((nb ? nb : 1) * sizeof *b);
            if (!b) return -1;
            for (size_t k = 0; k < nb; k++) b[k] = gsl_bspline_breakpoint(k, m->bw[i]);
            *out = b;
            return (int)nb;
        }
    return 0;
}

double case_log_t0(const crane_case *c) { return c->motion ? c->motion->tlog0 : 0.0; }
