/* fit.c: calibration of the model from a crane log (rtg fit); see crane.h.
 *
 * The motors are replayed from the log's smoothing spline (model/motion.c);
 * the spline's acceleration is linear between knots, so each stretch
 * between two consecutive sample, knot or switch times is one
 * crane_sim_propagate segment with inputs linear from ua to ub, exact. The
 * sensitivities to the initial swing (state columns) and to the damping
 * rates (parameter columns, d xdot / dD from crane_rhs_dpar) are carried
 * across segments as the next segment's initial sensitivities. The cable
 * offset d shifts the initial cable length (l0 = l_log(0) - d: l is
 * integrated from its acceleration), so its column is minus the l0 column.
 * RTG_FIT_TRACE=1 in the environment prints every simulation's parameters.
 * Units: SI, radians.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include "case_impl.h"

enum { P_STATE = 0, P_DAMP, P_CABLE, P_OFFSET };
typedef struct pdef {
    int kind;
    int idx;       /* state index, CRANE_PAR_*, or measured column */
} pdef;

static const char *const meas_name[4] = {"x_s", "y_s", "z_s", "theta_s"};

typedef struct fitctx {
    const crane_case *c;
    crane_fit *f;
    int np;
    pdef pd[CRANE_FIT_MAXP];
    int ncol, colk[4];       /* measured column k (0..3) of each used column */
    double w[4];             /* 1 / sigma */
    size_t n;                /* samples */
    const double *ts;        /* sample times */
    const double *meas[4];
    double *tseg;            /* segment boundaries */
    int nseg;
    double *pred;            /* n * ncol predictions (without offsets) */
    double *J;               /* (n * ncol) x np, row major, of the residuals */
    double *cache_p;
    int have_cache;
    int nsim, nfail;
    char err[400];
} fitctx;

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* inputs at t: spline accelerations where the log drives, else the case's
 * profile on the piece containing tm (the segment's midpoint) */
static void inputs(const crane_case *c, double t, double tm, double u[CRANE_NU])
{
    int have[CRANE_NU];
    double pos[CRANE_NU], vel[CRANE_NU], acc[CRANE_NU];
    case_motion_eval(c, t, have, pos, vel, acc);
    for (int i = 0; i < CRANE_NU; i++) u[i] = have[i] ? acc[i] : case_profile_at(&c->inputs[i], tm);
}

/* simulate with parameters p: predictions, and the Jacobian when J != NULL */
static int simulate(fitctx *x, const double *p, int want_jac)
{
    crane_params par = x->c->params;
    double x0[CRANE_NX];
    memcpy(x0, x->c->x0, sizeof x0);
    int sidx[CRANE_FIT_MAXP], nsx = 0, didx[CRANE_FIT_MAXP], nd = 0;
    int col_of[CRANE_FIT_MAXP]; /* parameter -> sensitivity column, -1 none */
    for (int k = 0; k < x->np; k++) {
        col_of[k] = -1;
        switch (x->pd[k].kind) {
        case P_STATE: x0[x->pd[k].idx] = p[k]; break;
        case P_CABLE: x0[CRANE_L] -= p[k]; break;
        case P_DAMP: /* p = log D: the damping stays positive (a negative one makes the swing grow) */
            if (x->pd[k].idx == CRANE_PAR_D_R) par.D_r = exp(p[k]);
            if (x->pd[k].idx == CRANE_PAR_D_ALPHA) par.D_alpha = exp(p[k]);
            if (x->pd[k].idx == CRANE_PAR_D_THETA) par.D_theta = exp(p[k]);
            break;
        default: break;
        }
    }
    /* sensitivity columns: state columns first, then damping */
    int lcol = -1;
    for (int k = 0; k < x->np; k++)
        if (x->pd[k].kind == P_STATE) { col_of[k] = nsx; sidx[nsx++] = x->pd[k].idx; }
    for (int k = 0; k < x->np; k++)
        if (x->pd[k].kind == P_CABLE) {
            int found = -1;
            for (int q = 0; q < nsx; q++) if (sidx[q] == CRANE_L) found = q;
            if (found < 0) { found = nsx; sidx[nsx++] = CRANE_L; }
            lcol = found;
        }
    for (int k = 0; k < x->np; k++)
        if (x->pd[k].kind == P_DAMP) { col_of[k] = nsx + nd; didx[nd++] = x->pd[k].idx; }
    const int ns = want_jac ? nsx + nd : 0;
    crane_sim *s = crane_sim_create(&par, x->c->sim.rtol, x->c->sim.atol);
    if (!s) { snprintf(x->err, sizeof x->err, "out of memory"); return CRANE_ERR_NOMEM; }
    /* a trial step that makes the swing run away fails fast (the solver then shrinks its step) */
    crane_sim_set_max_steps(s, (long)fmin(x->c->sim.max_steps, 20000));
    crane_sens_req req = {nsx, sidx, 0, NULL, 0, NULL, 0, nd, didx, NULL};
    double *S = rtg_calloc((size_t)(ns > 0 ? ns : 1) * CRANE_NX, sizeof *S);
    double *S0 = rtg_calloc((size_t)(ns > 0 ? ns : 1) * CRANE_NX, sizeof *S0);
    if (!S || !S0) { rtg_free(S); rtg_free(S0); crane_sim_free(s); return CRANE_ERR_NOMEM; }
    double xs[CRANE_NX], xcur[CRANE_NX];
    memcpy(xcur, x0, sizeof xcur);
    size_t js = 0;
    int rc = CRANE_OK;
    for (int g = 0; g <= x->nseg && js < x->n; g++) {
        double ta = g == 0 ? 0.0 : x->tseg[g - 1];
        /* a sample at ta: record */
        while (js < x->n && x->ts[js] <= ta + 1e-9) {
            double ps[3], dps[3 * CRANE_NX];
            crane_spreader(&par, xcur, ps, NULL, NULL);
            if (want_jac) crane_spreader_jac(&par, xcur, dps, NULL);
            for (int q = 0; q < x->ncol; q++) {
                int k = x->colk[q];
                size_t row = js * (size_t)x->ncol + (size_t)q;
                x->pred[row] = k < 3 ? ps[k] : xcur[CRANE_THETA_S];
                if (!want_jac) continue;
                for (int pk = 0; pk < x->np; pk++) {
                    double d = 0.0;
                    int sc = x->pd[pk].kind == P_CABLE ? lcol : col_of[pk];
                    if (x->pd[pk].kind == P_OFFSET) d = x->pd[pk].idx == k ? 1.0 : 0.0;
                    else if (sc >= 0) {
                        const double *col = (g == 0) ? NULL : S0 + (size_t)sc * CRANE_NX;
                        if (col) {
                            if (k < 3) for (int i = 0; i < CRANE_NX; i++) d += dps[k * CRANE_NX + i] * col[i];
                            else d = col[CRANE_THETA_S];
                        } else if (x->pd[pk].kind != P_DAMP) {
                            int st = sidx[sc];
                            d = k < 3 ? dps[k * CRANE_NX + st] : (st == CRANE_THETA_S ? 1.0 : 0.0);
                        }
                        if (x->pd[pk].kind == P_CABLE) d = -d;
                        if (x->pd[pk].kind == P_DAMP) d *= exp(p[pk]);
                    }
                    x->J[row * (size_t)x->np + (size_t)pk] = d * x->w[q];
                }
            }
            js++;
        }
        if (g == x->nseg || js >= x->n) break;
        double tb = x->tseg[g];
        double ua[CRANE_NU], ub[CRANE_NU];
        inputs(x->c, ta, 0.5 * (ta + tb), ua);
        inputs(x->c, tb, 0.5 * (ta + tb), ub);
        req.S0 = g == 0 ? NULL : S0;
        rc = crane_sim_propagate(s, xcur, ua, ub, tb - ta, 1, xs, ns ? &req : NULL, ns ? S : NULL, NAN, NULL);
        if (rc) {
            snprintf(x->err, sizeof x->err, "the model's integration from t = %g s failed: %s", ta, crane_sim_error(s));
            break;
        }
        memcpy(xcur, xs, sizeof xcur);
        if (ns) memcpy(S0, S, (size_t)ns * CRANE_NX * sizeof *S);
    }
    x->nsim++;
    if (getenv("RTG_FIT_TRACE")) {
        fprintf(stderr, "fit: simulation %d (%s):", x->nsim, want_jac ? "jacobian" : "residual");
        for (int k = 0; k < x->np; k++)
            fprintf(stderr, " %s=%.6g", x->f->par[k].name, x->pd[k].kind == P_DAMP ? exp(p[k]) : p[k]);
        fprintf(stderr, " steps %ld rc %d\n", crane_sim_nsteps(s), rc);
    }
    rtg_free(S);
    rtg_free(S0);
    crane_sim_free(s);
    return rc;
}

static int f_res(const gsl_vector *pv, void *data, gsl_vector *r)
{
    fitctx *x = data;
    if (simulate(x, pv->data, 1)) {
        /* the integration failed at this trial point: a huge residual, so
         * the trust region rejects the step and shrinks */
        x->have_cache = 0;
        gsl_vector_set_all(r, 1e6);
        x->nfail++;
        return GSL_SUCCESS;
    }
    memcpy(x->cache_p, pv->data, (size_t)x->np * sizeof *x->cache_p);
    x->have_cache = 1;
    for (size_t j = 0; j < x->n; j++)
        for (int q = 0; q < x->ncol; q++) {
            int k = x->colk[q];
            double off = 0.0;
            for (int pk = 0; pk < x->np; pk++)
                if (x->pd[pk].kind == P_OFFSET && x->pd[pk].idx == k) off = pv->data[pk];
            size_t row = j * (size_t)x->ncol + (size_t)q;
            gsl_vector_set(r, row, (x->pred[row] + off - x->meas[q][j]) * x->w[q]);
        }
    return GSL_SUCCESS;
}

static int df_res(const gsl_vector *pv, void *data, gsl_matrix *Jm)
{
    fitctx *x = data;
    if (!x->have_cache || memcmp(x->cache_p, pv->data, (size_t)x->np * sizeof *x->cache_p)) {
        if (simulate(x, pv->data, 1)) return GSL_EFAILED;
        memcpy(x->cache_p, pv->data, (size_t)x->np * sizeof *x->cache_p);
        x->have_cache = 1;
    }
    for (size_t i = 0; i < x->n * (size_t)x->ncol; i++)
        for (int k = 0; k < x->np; k++) gsl_matrix_set(Jm, i, (size_t)k, x->J[i * (size_t)x->np + (size_t)k]);
    return GSL_SUCCESS;
}

static void add_par(fitctx *x, int kind, int idx, const char *name, const char *unit, double init)
{
    crane_fit_param *p = &x->f->par[x->np];
    x->pd[x->np].kind = kind;
    x->pd[x->np].idx = idx;
    p->name = name;
    p->unit = unit;
    p->initial = init;
    x->np++;
}

static void col_rms(fitctx *x, const double *p, double *rms)
{
    for (int q = 0; q < x->ncol; q++) {
        int k = x->colk[q];
        double off = 0.0, ss = 0.0;
        for (int pk = 0; pk < x->np; pk++)
            if (x->pd[pk].kind == P_OFFSET && x->pd[pk].idx == k) off = p[pk];
        for (size_t j = 0; j < x->n; j++) {
            double e = x->pred[j * (size_t)x->ncol + (size_t)q] + off - x->meas[q][j];
            ss += e * e;
        }
        rms[q] = sqrt(ss / (double)x->n);
    }
}

crane_result crane_fit_log(const crane_case *c, crane_fit *f)
{
    memset(f, 0, sizeof *f);
    double t_start = rtg_now_s();
    size_t n;
    const double *t;
    const double *const *cols;
    if (!case_log(c, &n, &t, &cols)) {
        snprintf(f->msg, sizeof f->msg, "the case has no log ([inputs] file)");
        return CRANE_ERR_INPUT;
    }
    /* log time of t = 0: file_from, else the first sample (simulation time 0) */
    f->t_from = !isnan(c->file_from) ? c->file_from : case_log_t0(c);
    fitctx X = {0};
    X.c = c;
    X.f = f;
    /* samples from t = 0 */
    size_t j0 = 0;
    while (j0 < n && t[j0] < -1e-9) j0++;
    X.n = n - j0;
    X.ts = t + j0;
    for (int k = 0; k < CASE_NMEAS; k++) {
        const double *col = cols[CRANE_NU + k];
        if (!col) continue;
        if (k == 3 && c->params.hoist == CRANE_HOIST_NONE) continue;
        double lo = col[j0], hi = col[j0];
        for (size_t j = j0; j < n; j++) { lo = fmin(lo, col[j]); hi = fmax(hi, col[j]); }
        if (hi == lo) {
            snprintf(f->msg, sizeof f->msg, "the log's column %s is constant (%g) over the %zu samples fitted: a stuck "
                     "or missing measurement carries no information; drop the column", meas_name[k], lo, X.n);
            return CRANE_ERR_INPUT;
        }
        X.colk[X.ncol] = k;
        X.meas[X.ncol] = col + j0;
        f->col[X.ncol] = meas_name[k];
        double sg = c->noise[CRANE_NU + k];
        f->sigma[X.ncol] = sg;
        X.w[X.ncol] = sg > 0 ? 1.0 / sg : 1.0;
        X.ncol++;
    }
    f->ncol = X.ncol;
    if (X.ncol == 0) {
        snprintf(f->msg, sizeof f->msg, "the log has no measured spreader column (x_s y_s z_s theta_s) to fit");
        return CRANE_ERR_INPUT;
    }
    int has[4] = {0};
    for (int q = 0; q < X.ncol; q++) has[X.colk[q]] = 1;
    const double *x0 = c->x0;
    add_par(&X, P_STATE, CRANE_R_X, "r_x", "m", x0[CRANE_R_X]);
    add_par(&X, P_STATE, CRANE_RATE(CRANE_R_X), "v_r_x", "m/s", x0[CRANE_RATE(CRANE_R_X)]);
    if (has[1]) {
        add_par(&X, P_STATE, CRANE_R_Y, "r_y", "m", x0[CRANE_R_Y]);
        add_par(&X, P_STATE, CRANE_RATE(CRANE_R_Y), "v_r_y", "m/s", x0[CRANE_RATE(CRANE_R_Y)]);
    }
    add_par(&X, P_DAMP, CRANE_PAR_D_R, "damping_r", "1/s", c->params.D_r);
    if (has[1]) add_par(&X, P_DAMP, CRANE_PAR_D_ALPHA, "damping_alpha", "1/s", c->params.D_alpha);
    if (has[3]) {
        add_par(&X, P_STATE, CRANE_THETA_S, "theta_s", "rad", x0[CRANE_THETA_S]);
        add_par(&X, P_STATE, CRANE_RATE(CRANE_THETA_S), "v_theta_s", "rad/s", x0[CRANE_RATE(CRANE_THETA_S)]);
        add_par(&X, P_DAMP, CRANE_PAR_D_THETA, "damping_theta", "1/s", c->params.D_theta);
    }
    add_par(&X, P_CABLE, CRANE_L, "cable_offset", "m", 0.0);
    static const char *const off_name[3] = {"offset_x_s", "offset_y_s", "offset_z_s"};
    for (int k = 0; k < 3; k++)
        if (has[k]) add_par(&X, P_OFFSET, k, off_name[k], "m", 0.0);
    const size_t nres = X.n * (size_t)X.ncol;
    if (X.n < 8 || nres < 3 * (size_t)X.np) {
        snprintf(f->msg, sizeof f->msg, "the log is too short for the fit: %zu samples from t = %g s give %zu "
                 "residuals for %d parameters (need at least 8 samples and 3 residuals a parameter)",
                 X.n, f->t_from, nres, X.np);
        return CRANE_ERR_INPUT;
    }
    /* segment boundaries: samples, knots (where the acceleration's slope changes), switches */
    double *sw = NULL;
    int nsw = case_switch_times(c, &sw);
    if (nsw < 0) return CRANE_ERR_NOMEM;
    double *kn = NULL;
    int nkn = case_motion_breaks(c, &kn);
    if (nkn < 0) { rtg_free(sw); return CRANE_ERR_NOMEM; }
    const double tlast = X.ts[X.n - 1];
    X.tseg = rtg_malloc((X.n + (size_t)nsw + (size_t)nkn + 1) * sizeof *X.tseg);
    X.pred = rtg_malloc(nres * sizeof *X.pred);
    X.J = rtg_malloc(nres * (size_t)X.np * sizeof *X.J);
    X.cache_p = rtg_malloc((size_t)X.np * sizeof *X.cache_p);
    f->t = rtg_malloc(X.n * sizeof *f->t);
    for (int q = 0; q < X.ncol; q++) {
        f->meas[q] = rtg_malloc(X.n * sizeof *f->meas[q]);
        f->pred[q] = rtg_malloc(X.n * sizeof *f->pred[q]);
    }
    int oom = !X.tseg || !X.pred || !X.J || !X.cache_p || !f->t;
    for (int q = 0; q < X.ncol; q++) oom |= !f->meas[q] || !f->pred[q];
    crane_result rc = CRANE_OK;
    if (oom) { rc = CRANE_ERR_NOMEM; snprintf(f->msg, sizeof f->msg, "out of memory"); goto out; }
    int m = 0;
    for (size_t j = 0; j < X.n; j++) if (X.ts[j] > 1e-9) X.tseg[m++] = X.ts[j];
    for (int k = 0; k < nsw; k++) if (sw[k] > 1e-9 && sw[k] < tlast) X.tseg[m++] = sw[k];
    for (int k = 0; k < nkn; k++) if (kn[k] > 1e-9 && kn[k] < tlast) X.tseg[m++] = kn[k];
    qsort(X.tseg, (size_t)m, sizeof *X.tseg, cmp_d);
    X.nseg = 0;
    for (int k = 0; k < m; k++)
        if (X.nseg == 0 ? X.tseg[k] > 1e-9 : X.tseg[k] > X.tseg[X.nseg - 1] + 1e-9) X.tseg[X.nseg++] = X.tseg[k];
    f->n = X.n;
    f->np = X.np;
    for (size_t j = 0; j < X.n; j++) f->t[j] = X.ts[j];
    for (int q = 0; q < X.ncol; q++) memcpy(f->meas[q], X.meas[q], X.n * sizeof *X.meas[q]);
    double p0[CRANE_FIT_MAXP];
    for (int k = 0; k < X.np; k++) {
        p0[k] = f->par[k].initial;
        if (X.pd[k].kind == P_DAMP) p0[k] = log(p0[k] > 1e-3 ? p0[k] : 1e-3);
    }
    /* before: the case as given (offsets zero) */
    if (simulate(&X, p0, 0)) { rc = CRANE_ERR_SOLVER; snprintf(f->msg, sizeof f->msg, "%s", X.err); goto out; }
    col_rms(&X, p0, f->rms_before);
    {
        gsl_error_handler_t *old = gsl_set_error_handler_off();
        gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
        fp.trs = gsl_multifit_nlinear_trs_lm;
        fp.scale = gsl_multifit_nlinear_scale_more;
        gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, nres,
                                                                       (size_t)X.np);
        gsl_matrix *cov = gsl_matrix_alloc((size_t)X.np, (size_t)X.np);
        if (!w || !cov) {
            if (w) gsl_multifit_nlinear_free(w);
            if (cov) gsl_matrix_free(cov);
            gsl_set_error_handler(old);
            rc = CRANE_ERR_NOMEM;
            snprintf(f->msg, sizeof f->msg, "out of memory");
            goto out;
        }
        gsl_multifit_nlinear_fdf fdf = {f_res, df_res, NULL, nres, (size_t)X.np, &X, 0, 0, 0};
        gsl_vector_view pv = gsl_vector_view_array(p0, (size_t)X.np);
        int info = 0;
        int st = gsl_multifit_nlinear_init(&pv.vector, &fdf, w);
        if (!st) st = gsl_multifit_nlinear_driver(100, 1e-10, 1e-10, 1e-10, NULL, NULL, &info, w);
        f->iterations = (int)gsl_multifit_nlinear_niter(w);
        if (st && st != GSL_EMAXITER) {
            snprintf(f->msg, sizeof f->msg, "the least-squares solver failed after %d iterations: %s%s%s", f->iterations,
                     gsl_strerror(st), X.err[0] ? "; " : "", X.err);
            rc = CRANE_ERR_SOLVER;
        } else if (st == GSL_EMAXITER) {
            snprintf(f->msg, sizeof f->msg, "the least-squares solver did not converge in 100 iterations");
            rc = CRANE_ERR_SOLVER;
        }
        const gsl_vector *pr = gsl_multifit_nlinear_position(w);
        const gsl_vector *rr = gsl_multifit_nlinear_residual(w);
        double chi2;
        gsl_blas_ddot(rr, rr, &chi2);
        f->chi2 = chi2;
        f->dof = (double)nres - X.np;
        gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
        int stated = 1;
        for (int q = 0; q < X.ncol; q++) stated &= f->sigma[q] > 0;
        double scale = stated ? 1.0 : sqrt(chi2 / f->dof);
        double pf[CRANE_FIT_MAXP];
        for (int k = 0; k < X.np; k++) {
            pf[k] = gsl_vector_get(pr, (size_t)k);
            f->par[k].value = pf[k];
            f->par[k].se = scale * sqrt(gsl_matrix_get(cov, (size_t)k, (size_t)k));
            if (X.pd[k].kind == P_DAMP) { /* estimated as log D: se(D) = D se(log D) */
                f->par[k].value = exp(pf[k]);
                f->par[k].se *= f->par[k].value;
            }
        }
        gsl_multifit_nlinear_free(w);
        gsl_matrix_free(cov);
        gsl_set_error_handler(old);
        if (!rc) {
            if (simulate(&X, pf, 0)) { rc = CRANE_ERR_SOLVER; snprintf(f->msg, sizeof f->msg, "%s", X.err); goto out; }
            col_rms(&X, pf, f->rms_after);
            for (int q = 0; q < X.ncol; q++) {
                double off = 0.0;
                for (int pk = 0; pk < X.np; pk++)
                    if (X.pd[pk].kind == P_OFFSET && X.pd[pk].idx == X.colk[q]) off = pf[pk];
                for (size_t j = 0; j < X.n; j++) f->pred[q][j] = X.pred[j * (size_t)X.ncol + (size_t)q] + off;
            }
        }
    }
out:
    f->seconds = rtg_now_s() - t_start;
    rtg_free(sw);
    rtg_free(kn);
    rtg_free(X.tseg);
    rtg_free(X.pred);
    rtg_free(X.J);
    rtg_free(X.cache_p);
    return rc;
}

void crane_fit_free(crane_fit *f)
{
    if (!f) return;
    rtg_free(f->t);
    for (int q = 0; q < 4; q++) {
        rtg_free(f->meas[q]);
        rtg_free(f->pred[q]);
    }
    memset(f, 0, sizeof *f);
}

static const crane_fit_param *fpar(const crane_fit *f, const char *name)
{
    for (int k = 0; k < f->np; k++)
        if (!strcmp(f->par[k].name, name)) return &f->par[k];
    return NULL;
}

void crane_fit_write_case(const crane_case *c, const crane_fit *f, const char *log_path, FILE *out)
{
    static const char *const secs[] = {"crane", "limits", "initial", "inputs", "move", "sim",
                                       "plan", "fuzzy", "tune", "bench", NULL};
    /* replaced keys, per section, with their new values */
    char repl[24][2][64];
    char vals[24][600];
    int nr = 0;
#define REPL(S, K, ...) do { snprintf(repl[nr][0], 64, "%s", S); snprintf(repl[nr][1], 64, "%s", K); \
        snprintf(vals[nr], sizeof vals[nr], __VA_ARGS__); nr++; } while (0)
    static const char *const init_keys[] = {"r_x", "v_r_x", "r_y", "v_r_y"};
    for (int k = 0; k < 4; k++) {
        const crane_fit_param *p = fpar(f, init_keys[k]);
        if (p) REPL("initial", init_keys[k], "%.10g", p->value);
    }
    const crane_fit_param *p;
    if ((p = fpar(f, "theta_s"))) REPL("initial", "theta_s_deg", "%.10g", p->value * 180.0 / M_PI);
    if ((p = fpar(f, "v_theta_s"))) REPL("initial", "v_theta_s_deg", "%.10g", p->value * 180.0 / M_PI);
    if ((p = fpar(f, "damping_r"))) REPL("crane", "damping_r", "%.10g", p->value);
    if ((p = fpar(f, "damping_alpha"))) REPL("crane", "damping_alpha", "%.10g", p->value);
    if ((p = fpar(f, "damping_theta"))) REPL("crane", "damping_theta", "%.10g", p->value);
    if ((p = fpar(f, "cable_offset"))) REPL("inputs", "cable_offset", "%.10g", c->cable_offset + p->value);
    REPL("inputs", "file", "%s", log_path);
    REPL("inputs", "file_from", "%.10g", f->t_from);
    REPL("sim", "t_end", "%.10g", f->n ? f->t[f->n - 1] : c->sim.t_end);
#undef REPL
    fprintf(out, "; fitted by rtg fit from %s and the log %s (t = 0 at log time %.6g s)\n",
            c->path ? c->path : "(defaults)", log_path, f->t_from);
    for (int k = 0; k < 3; k++) {
        static const char *const on[3] = {"offset_x_s", "offset_y_s", "offset_z_s"};
        if ((p = fpar(f, on[k])))
            fprintf(out, "; measured spreader offset %s = %.6g m (measured minus model; not a replay key)\n", on[k],
                    p->value);
    }
    for (int si = 0; secs[si]; si++) {
        int header = 0;
        for (int i = 0; i < c->n; i++) {
            const case_entry *e = &c->e[i];
            if (strcmp(e->section, secs[si])) continue;
            int skip = 0;
            for (int r = 0; r < nr; r++)
                if (!strcmp(repl[r][0], e->section) && !strcmp(repl[r][1], e->key)) skip = 1;
            for (int j = i + 1; j < c->n; j++) /* a later entry (--set) wins */
                if (!strcmp(c->e[j].section, e->section) && !strcmp(c->e[j].key, e->key)) skip = 1;
            if (skip) continue;
            if (!header) { fprintf(out, "\n[%s]\n", secs[si]); header = 1; }
            fprintf(out, "%s = %s\n", e->key, e->value);
        }
        for (int r = 0; r < nr; r++) {
            if (strcmp(repl[r][0], secs[si])) continue;
            if (!header) { fprintf(out, "\n[%s]\n", secs[si]); header = 1; }
            fprintf(out, "%s = %s\n", repl[r][1], vals[r]);
        }
    }
}
