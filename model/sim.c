/* sim.c: integration of the crane model with SUNDIALS CVODES.
 *
 * Two modes share one CVODES instance (Adams-Moulton, Newton iteration with
 * the exact dense Jacobian of crane_rhs_jac):
 * - segment mode (crane_sim_propagate): one input segment of duration tau,
 *   inputs linear in time, integrated in the scaled time s = t / tau in
 *   [0, 1]:  dx/ds = tau f(x, ua + (ub - ua) s). The duration is then an
 *   ordinary parameter, and the forward sensitivities with respect to the
 *   initial state, ua, ub and tau come from CVODES (staggered corrector,
 *   sensitivity error control on) with the exact sensitivity right-hand side
 *     dS/ds = tau J S + d(tau f)/dp.
 *   The integrator is re-initialised at every segment start: a known input
 *   switch is never stepped across.
 * - real-time mode (crane_simulate_case): the case's piecewise-constant
 *   profiles, restarted at every switch, and measured motions replayed
 *   through their smoothing spline.
 * - [sim] method = erk (crane_simulate_case only): an explicit embedded
 *   Runge-Kutta pair, ARKODE's Butcher table (ERK_TABLE below), stepped
 *   here on plain arrays (ARKODE's own ERKStep spends most of its time in
 *   N_Vector operations at 16 states, and its Hermite dense output is less
 *   accurate than the steps), with the local-extrapolation error estimate in
 *   CVODES's weighted RMS norm (rtol |y| + atol), a standard step controller,
 *   steps that end exactly on every input switch, and the outputs between
 *   from a quintic Hermite interpolant of each step (erk_dense: the steps'
 *   own length, not the outputs', sets the cost). No sensitivities.
 * Units: SI, radians, seconds.
 */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <stdio.h>

#include <arkode/arkode_butcher_erk.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "case_impl.h"
#include "cv_impl.h"
#include "crane.h"

#define MAX_SENS (CRANE_NX + 2 * CRANE_NU + 1 + CRANE_NPAR)

struct crane_sim {
    SUNContext ctx;
    void *cv;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
    SUNNonlinearSolver NLS; /* fixed-point iteration (crane_sim_set_fixed_point), or NULL: CVODES's Newton */
    int fixed_point;
    N_Vector *yS;      /* sensitivity vectors, ns_alloc of them */
    int ns_alloc;      /* CVodeSensInit done with this many (0: none) */
    int sens_active;
    crane_params par;
    double rtol, atol;
    /* Active coordinates: CVODES integrates n = 2 nact states, the
     * positions and rates of coordinates full_of[0..nact-1]; the others stay
     * at their values in xfull (see crane_sim_set_active). */
    int nact, n;
    int full_of[CRANE_NX]; /* reduced state index -> full state index */
    int red_of[CRANE_NX];  /* full -> reduced, -1 if frozen */
    double xfull[CRANE_NX];
    /* current segment */
    int scaled;        /* 1: segment mode (s in [0,1]); 0: real time */
    int has_ub;        /* segment inputs linear from ua to ub (else constant ua) */
    double sigma;      /* time scale: tau in segment mode, 1 otherwise */
    double ua[CRANE_NU], slope[CRANE_NU];
    int ncol_x0, ncol_ua, ncol_ub, want_tau, ncol_par;
    int idx_x0[CRANE_NX], idx_ua[CRANE_NU], idx_ub[CRANE_NU], idx_par[CRANE_NPAR];
    const double *S0;  /* initial sensitivities (full-state columns), or NULL */
    double z_stop;
    const crane_case *motion; /* real-time mode with a spline input */
    long nsteps;
    long max_steps;    /* CVODES mxstep */
    double h_min;      /* the [sim] h_min floor in effect, s (0: none; whole-case runs only) */
    long domain_hits;  /* right-hand side calls outside the model's domain since the last start */
    double domain_t;   /* (scaled) time of the last one */
    char err[CRANE_CV_ERRLEN];
};

static void sim_error(crane_sim *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->err, sizeof s->err, fmt, ap);
    va_end(ap);
}

static void inputs_at(const crane_sim *s, double t, double u[CRANE_NU])
{
    for (int i = 0; i < CRANE_NU; i++) u[i] = s->ua[i] + s->slope[i] * t;
    if (s->motion) {
        int have[CRANE_NU];
        double pos[CRANE_NU], vel[CRANE_NU], acc[CRANE_NU];
        case_motion_eval(s->motion, t, have, pos, vel, acc);
        for (int i = 0; i < CRANE_NU; i++)
            if (have[i]) u[i] = acc[i];
    }
}

/* full 16-state from the reduced one */
static void expand(const crane_sim *s, const double *y, double *x)
{
    memcpy(x, s->xfull, CRANE_NX * sizeof *x);
    for (int k = 0; k < s->n; k++) x[s->full_of[k]] = y[k];
}

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
    crane_sim *s = data;
    double u[CRANE_NU], x[CRANE_NX], f[CRANE_NX];
    inputs_at(s, t, u);
    expand(s, N_VGetArrayPointer(y), x);
    if (crane_rhs(&s->par, x, u, f)) {
        s->domain_hits++;
        s->domain_t = t;
        return 1;
    }
    double *yd = N_VGetArrayPointer(ydot);
    for (int k = 0; k < s->n; k++) yd[k] = s->sigma * f[s->full_of[k]];
    return 0;
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *data, N_Vector t1, N_Vector t2,
                  N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    crane_sim *s = data;
    double u[CRANE_NU], J[CRANE_NX * CRANE_NX], x[CRANE_NX];
    inputs_at(s, t, u);
    expand(s, N_VGetArrayPointer(y), x);
    if (crane_rhs_jac(&s->par, x, u, NULL, J, NULL)) return 1;
    for (int j = 0; j < s->n; j++) {
        sunrealtype *col = SUNDenseMatrix_Column(Jm, j);
        for (int i = 0; i < s->n; i++) col[i] = s->sigma * J[s->full_of[i] * CRANE_NX + s->full_of[j]];
    }
    return 0;
}

static int cv_sens(int Ns, sunrealtype t, N_Vector y, N_Vector ydot, N_Vector *yS, N_Vector *ySdot, void *data,
                   N_Vector tmp1, N_Vector tmp2)
{
    (void)tmp1;
    (void)tmp2;
    crane_sim *s = data;
    double u[CRANE_NU], Jf[CRANE_NX * CRANE_NX], Juf[CRANE_NX * CRANE_NU], x[CRANE_NX];
    double J[CRANE_NX * CRANE_NX], Ju[CRANE_NX * CRANE_NU];
    inputs_at(s, t, u);
    expand(s, N_VGetArrayPointer(y), x);
    if (crane_rhs_jac(&s->par, x, u, NULL, Jf, Juf)) return 1;
    const int n = s->n;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) J[i * n + j] = Jf[s->full_of[i] * CRANE_NX + s->full_of[j]];
        for (int q = 0; q < CRANE_NU; q++) Ju[i * CRANE_NU + q] = Juf[s->full_of[i] * CRANE_NU + q];
    }
    const double sg = s->sigma;
    for (int k = 0; k < Ns; k++) {
        const double *S = N_VGetArrayPointer(yS[k]);
        double *dS = N_VGetArrayPointer(ySdot[k]);
        for (int i = 0; i < n; i++) {
            double acc = 0.0;
            for (int j = 0; j < n; j++) acc += J[i * n + j] * S[j];
            dS[i] = sg * acc;
        }
        int c = k - s->ncol_x0;
        if (c < 0) continue;
        if (c < s->ncol_ua) {
            int q = s->idx_ua[c];
            /* u = ua (1 - s) + ub s when ub is given, else u = ua */
            double w = (s->scaled && s->has_ub) ? (1.0 - t) : 1.0;
            for (int i = 0; i < n; i++) dS[i] += sg * w * Ju[i * CRANE_NU + q];
            continue;
        }
        c -= s->ncol_ua;
        if (c < s->ncol_ub) {
            int q = s->idx_ub[c];
            for (int i = 0; i < n; i++) dS[i] += sg * t * Ju[i * CRANE_NU + q];
            continue;
        }
        c -= s->ncol_ub;
        if (c == 0 && s->want_tau) {
            /* d(tau f)/dtau = f = ydot / tau */
            const double *fd = N_VGetArrayPointer(ydot);
            for (int i = 0; i < n; i++) dS[i] += fd[i] / sg;
            continue;
        }
        c -= s->want_tau ? 1 : 0;
        if (c < s->ncol_par) {
            double dfp[CRANE_NX * CRANE_NPAR];
            if (crane_rhs_dpar(&s->par, x, u, dfp)) return 1;
            int q = s->idx_par[c];
            for (int i = 0; i < n; i++) dS[i] += sg * dfp[s->full_of[i] * CRANE_NPAR + q];
        }
    }
    return 0;
}

static int cv_root(sunrealtype t, N_Vector y, sunrealtype *g, void *data)
{
    (void)t;
    crane_sim *s = data;
    double p_s[3], x[CRANE_NX];
    expand(s, N_VGetArrayPointer(y), x);
    crane_spreader(&s->par, x, p_s, NULL, NULL);
    g[0] = p_s[2] - s->z_stop;
    return 0;
}

/* (Re)build the CVODES objects for the current active set. */
static int sim_build(crane_sim *s)
{
    if (s->yS) N_VDestroyVectorArray(s->yS, s->ns_alloc);
    s->yS = NULL;
    s->ns_alloc = 0;
    s->sens_active = 0;
    if (s->cv) CVodeFree(&s->cv);
    if (s->LS) SUNLinSolFree(s->LS);
    if (s->NLS) SUNNonlinSolFree(s->NLS);
    if (s->A) SUNMatDestroy(s->A);
    if (s->y) N_VDestroy(s->y);
    s->NLS = NULL;
    s->LS = NULL;
    s->A = NULL;
    s->y = NULL;
    s->y = N_VNew_Serial(s->n, s->ctx);
    if (!s->y) return 1;
    double x[CRANE_NX] = {0};
    x[CRANE_L] = 10.0;
    for (int k = 0; k < s->n; k++) N_VGetArrayPointer(s->y)[k] = x[s->full_of[k]];
    s->cv = CVodeCreate(CV_ADAMS, s->ctx);
    if (!s->cv) return 1;
    if (CVodeInit(s->cv, cv_rhs, 0.0, s->y)) return 1;
    if (CVodeSetErrHandlerFn(s->cv, crane_cv_errhandler, s->err)) return 1;
    if (CVodeSStolerances(s->cv, s->rtol, s->atol)) return 1;
    if (CVodeSetUserData(s->cv, s)) return 1;
    s->A = SUNDenseMatrix(s->n, s->n, s->ctx);
    if (!s->A) return 1;
    s->LS = SUNLinSol_Dense(s->y, s->A, s->ctx);
    if (!s->LS) return 1;
    if (CVodeSetLinearSolver(s->cv, s->LS, s->A)) return 1;
    if (CVodeSetJacFn(s->cv, cv_jac)) return 1;
    if (CVodeSetMaxNumSteps(s->cv, s->max_steps)) return 1;
    if (s->fixed_point) {
        s->NLS = SUNNonlinSol_FixedPoint(s->y, 0, s->ctx);
        if (!s->NLS || CVodeSetNonlinearSolver(s->cv, s->NLS)) return 1;
    }
    return 0;
}

static void set_map(crane_sim *s, int nq, const int *coords)
{
    s->nact = nq;
    s->n = 2 * nq;
    for (int i = 0; i < CRANE_NX; i++) s->red_of[i] = -1;
    for (int k = 0; k < nq; k++) {
        s->full_of[k] = coords[k];
        s->full_of[nq + k] = CRANE_NQ + coords[k];
    }
    for (int k = 0; k < s->n; k++) s->red_of[s->full_of[k]] = k;
}

crane_sim *crane_sim_create(const crane_params *p, double rtol, double atol)
{
    crane_sim *s = rtg_calloc(1, sizeof *s);
    if (!s) return NULL;
    s->par = *p;
    s->rtol = rtol;
    s->atol = atol;
    s->sigma = 1.0;
    s->z_stop = NAN;
    s->max_steps = 200000;
    const int all[CRANE_NQ] = {0, 1, 2, 3, 4, 5, 6, 7};
    set_map(s, CRANE_NQ, all);
    if (SUNContext_Create(NULL, &s->ctx) || sim_build(s)) {
        crane_sim_free(s);
        return NULL;
    }
    return s;
}

crane_result crane_sim_set_active(crane_sim *s, int nq, const int *coords)
{
    if (nq < 1 || nq > CRANE_NQ) {
        sim_error(s, "crane_sim_set_active: %d coordinates (1 to %d)", nq, CRANE_NQ);
        return CRANE_ERR_INPUT;
    }
    int seen[CRANE_NQ] = {0};
    for (int k = 0; k < nq; k++) {
        if (coords[k] < 0 || coords[k] >= CRANE_NQ || seen[coords[k]]++) {
            sim_error(s, "crane_sim_set_active: bad or repeated coordinate %d", coords[k]);
            return CRANE_ERR_INPUT;
        }
    }
    set_map(s, nq, coords);
    if (sim_build(s)) {
        sim_error(s, "out of memory rebuilding the integrator");
        return CRANE_ERR_NOMEM;
    }
    return CRANE_OK;
}

crane_result crane_sim_set_fixed_point(crane_sim *s, int on)
{
    s->fixed_point = on != 0;
    if (sim_build(s)) {
        sim_error(s, "out of memory rebuilding the integrator");
        return CRANE_ERR_NOMEM;
    }
    return CRANE_OK;
}

void crane_sim_free(crane_sim *s)
{
    if (!s) return;
    if (s->yS) N_VDestroyVectorArray(s->yS, s->ns_alloc);
    if (s->cv) CVodeFree(&s->cv);
    if (s->LS) SUNLinSolFree(s->LS);
    if (s->NLS) SUNNonlinSolFree(s->NLS);
    if (s->A) SUNMatDestroy(s->A);
    if (s->y) N_VDestroy(s->y);
    if (s->ctx) SUNContext_Free(&s->ctx);
    rtg_free(s);
}

const char *crane_sim_error(const crane_sim *s) { return s->err; }

crane_result crane_sim_set_max_steps(crane_sim *s, long n)
{
    s->max_steps = n;
    if (n < 1 || CVodeSetMaxNumSteps(s->cv, n)) {
        sim_error(s, "max_steps must be positive, got %ld", n);
        return CRANE_ERR_INPUT;
    }
    return CRANE_OK;
}
long crane_sim_nsteps(const crane_sim *s) { return s->nsteps; }

int crane_sens_count(const crane_sens_req *r)
{
    if (!r) return 0;
    return r->nx0 + r->nua + r->nub + (r->want_tau ? 1 : 0) + r->npar;
}

static const char *hint(int flag, double h_min)
{
    if (h_min > 0 && flag == CV_ERR_FAILURE)
        return "the error test failed repeatedly: [sim] h_min may be too large for rtol/atol, or the state "
               "left the model's domain (cable nearly horizontal, or l <= sqrt(2) R with a rotating spreader): "
               "lower h_min, check the inputs and the initial state";
    if (h_min > 0 && flag == CV_CONV_FAILURE)
        return "Newton's iteration failed repeatedly: [sim] h_min may be too large, or the state left the "
               "model's domain (cable nearly horizontal, or l <= sqrt(2) R with a rotating spreader): lower "
               "h_min, check the inputs and the initial state";
    switch (flag) {
    case CV_TOO_MUCH_WORK: return "too many steps: raise [sim] max_steps or loosen [sim] rtol/atol";
    case CV_TOO_MUCH_ACC: return "the tolerances are below machine precision: loosen [sim] rtol/atol";
    case CV_ERR_FAILURE:
    case CV_CONV_FAILURE:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
        return "the state probably left the model's domain (cable nearly horizontal, or l <= sqrt(2) R "
               "with a rotating spreader): check the inputs and the initial state";
    default: return "check the inputs and tolerances";
    }
}

static crane_result cv_fail(crane_sim *s, int flag, double t_phys, const char *where)
{
    char detail[512];
    snprintf(detail, sizeof detail, "%s", s->err);
    if (s->domain_hits > 0) {
        double td = s->scaled ? s->domain_t * s->sigma : s->domain_t;
        sim_error(s, "CVODES failed at t = %.6g s%s: %s: the state reached the edge of the model's domain at "
                     "t = %.6g s (swing radius close to the cable length, or l <= sqrt(2) R with a rotating "
                     "spreader): check the initial swing and the inputs",
                  t_phys, where, crane_cv_flag_text(flag, (char[64]){0}), td);
        return CRANE_ERR_SOLVER;
    }
    sim_error(s, "CVODES failed at t = %.6g s%s: %s (%s)%s%s", t_phys, where, crane_cv_flag_text(flag, (char[64]){0}),
              hint(flag, s->h_min), detail[0] ? "; CVODES said: " : "", detail);
    return CRANE_ERR_SOLVER;
}

static crane_result setup_sens(crane_sim *s, int ns)
{
    if (ns == 0) {
        if (s->sens_active) CVodeSensToggleOff(s->cv);
        s->sens_active = 0;
        return CRANE_OK;
    }
    int flag;
    if (s->ns_alloc == ns) {
        for (int k = 0; k < ns; k++) {
            N_VConst(0.0, s->yS[k]);
            if (s->S0)
                for (int q = 0; q < s->n; q++) N_VGetArrayPointer(s->yS[k])[q] = s->S0[(size_t)k * CRANE_NX + s->full_of[q]];
            else if (k < s->ncol_x0) N_VGetArrayPointer(s->yS[k])[s->idx_x0[k]] = 1.0;
        }
        flag = CVodeSensReInit(s->cv, CV_STAGGERED, s->yS);
    } else {
        if (s->ns_alloc) {
            CVodeSensFree(s->cv);
            N_VDestroyVectorArray(s->yS, s->ns_alloc);
            s->yS = NULL;
            s->ns_alloc = 0;
        }
        s->yS = N_VCloneVectorArray(ns, s->y);
        if (!s->yS) return CRANE_ERR_NOMEM;
        s->ns_alloc = ns;
        for (int k = 0; k < ns; k++) {
            N_VConst(0.0, s->yS[k]);
            if (s->S0)
                for (int q = 0; q < s->n; q++) N_VGetArrayPointer(s->yS[k])[q] = s->S0[(size_t)k * CRANE_NX + s->full_of[q]];
            else if (k < s->ncol_x0) N_VGetArrayPointer(s->yS[k])[s->idx_x0[k]] = 1.0;
        }
        flag = CVodeSensInit(s->cv, ns, CV_STAGGERED, cv_sens, s->yS);
        if (!flag) {
            double abstol[MAX_SENS];
            for (int k = 0; k < ns; k++) abstol[k] = s->atol;
            flag = CVodeSensSStolerances(s->cv, s->rtol, abstol);
        }
        if (!flag) flag = CVodeSetSensErrCon(s->cv, SUNTRUE);
    }
    if (flag) {
        sim_error(s, "CVODES sensitivity set-up failed: %s", crane_cv_flag_text(flag, (char[64]){0}));
        return CRANE_ERR_SOLVER;
    }
    s->sens_active = 1;
    return CRANE_OK;
}

/* A frozen coordinate must stay where it is: a motored one needs zero rate
 * and input, a free one must be at rest at zero with nothing to excite it
 * (see crane_sim_set_active). Returns the first offending coordinate or -1. */
static int frozen_violation(const crane_sim *s, const double *x0, const double *ua, const double *ub)
{
    for (int i = 0; i < CRANE_NQ; i++) {
        if (s->red_of[i] >= 0) continue;
        if (x0[CRANE_RATE(i)] != 0.0) return i;
        if (i < CRANE_NU && (ua[i] != 0.0 || (ub && ub[i] != 0.0))) return i;
        if (i >= CRANE_NU && x0[i] != 0.0) return i;
    }
    int act_yv = s->red_of[CRANE_Y_V] >= 0, act_thv = s->red_of[CRANE_THETA_V] >= 0;
    int act_xv = s->red_of[CRANE_X_V] >= 0, act_xT = s->red_of[CRANE_X_T] >= 0;
    if (s->red_of[CRANE_R_Y] < 0 && (act_yv || act_thv)) return CRANE_R_Y;
    if (s->red_of[CRANE_THETA_S] < 0 && act_thv) return CRANE_THETA_S;
    if (s->red_of[CRANE_R_X] < 0 && (act_xv || act_xT || act_thv)) return CRANE_R_X;
    return -1;
}

crane_result crane_sim_propagate(crane_sim *s, const double x0[CRANE_NX], const double *ua, const double *ub,
                                 double tau, int nsamp, double *xs, const crane_sens_req *sens, double *S,
                                 double z_stop, double *t_hit)
{
    s->err[0] = '\0';
    if (!(tau > 0.0) || !isfinite(tau)) {
        sim_error(s, "segment duration must be positive and finite, got %g s", tau);
        return CRANE_ERR_INPUT;
    }
    for (int i = 0; i < CRANE_NX; i++)
        if (!isfinite(x0[i])) {
            sim_error(s, "non-finite initial state component %d", i);
            return CRANE_ERR_INPUT;
        }
    if (nsamp < 1) nsamp = 1;
    int ns = S ? crane_sens_count(sens) : 0;
    if (ns > MAX_SENS || (sens && (sens->nx0 > CRANE_NX || sens->nua > CRANE_NU || sens->nub > CRANE_NU ||
                                   sens->npar < 0 || sens->npar > CRANE_NPAR))) {
        sim_error(s, "too many sensitivities requested");
        return CRANE_ERR_INPUT;
    }
    int bad = frozen_violation(s, x0, ua, ub);
    if (bad >= 0) {
        sim_error(s, "coordinate %d is frozen by crane_sim_set_active but would move", bad);
        return CRANE_ERR_INPUT;
    }
    s->scaled = 1;
    s->has_ub = ub != NULL;
    s->sigma = tau;
    s->motion = NULL;
    for (int i = 0; i < CRANE_NU; i++) {
        s->ua[i] = ua[i];
        s->slope[i] = ub ? ub[i] - ua[i] : 0.0;
    }
    s->ncol_x0 = s->ncol_ua = s->ncol_ub = s->want_tau = s->ncol_par = 0;
    s->S0 = NULL;
    if (ns) {
        s->S0 = sens->S0;
        s->ncol_par = sens->npar;
        for (int k = 0; k < sens->npar; k++) {
            if (sens->par_idx[k] < 0 || sens->par_idx[k] >= CRANE_NPAR) {
                sim_error(s, "sensitivity to parameter %d requested (0 to %d)", sens->par_idx[k], CRANE_NPAR - 1);
                return CRANE_ERR_INPUT;
            }
            s->idx_par[k] = sens->par_idx[k];
        }
        s->ncol_x0 = sens->nx0;
        s->ncol_ua = sens->nua;
        s->ncol_ub = sens->nub;
        s->want_tau = sens->want_tau;
        for (int k = 0; k < sens->nx0; k++) {
            int r = (sens->x0_idx[k] >= 0 && sens->x0_idx[k] < CRANE_NX) ? s->red_of[sens->x0_idx[k]] : -1;
            if (r < 0) {
                sim_error(s, "sensitivity to state %d requested, but it is not an active state", sens->x0_idx[k]);
                return CRANE_ERR_INPUT;
            }
            s->idx_x0[k] = r;
        }
        for (int k = 0; k < sens->nua; k++) s->idx_ua[k] = sens->ua_idx[k];
        for (int k = 0; k < sens->nub; k++) s->idx_ub[k] = sens->ub_idx[k];
    }
    memcpy(s->xfull, x0, sizeof s->xfull);
    s->domain_hits = 0;
    for (int k = 0; k < s->n; k++) N_VGetArrayPointer(s->y)[k] = x0[s->full_of[k]];
    int flag = CVodeReInit(s->cv, 0.0, s->y);
    if (!flag) flag = CVodeSetStopTime(s->cv, 1.0);
    s->z_stop = z_stop;
    if (!flag) flag = CVodeRootInit(s->cv, isfinite(z_stop) ? 1 : 0, cv_root);
    if (flag) return cv_fail(s, flag, 0.0, " (set-up)");
    crane_result rc = setup_sens(s, ns);
    if (rc) return rc;
    if (t_hit) *t_hit = tau;
    int hit = 0;
    double t = 0.0;
    for (int j = 1; j <= nsamp; j++) {
        double *xj = xs + (size_t)(j - 1) * CRANE_NX;
        if (!hit) {
            double tout = (j == nsamp) ? 1.0 : (double)j / nsamp;
            flag = CVode(s->cv, tout, s->y, &t, CV_NORMAL);
            if (flag < 0) {
                long nst = 0;
                CVodeGetNumSteps(s->cv, &nst);
                s->nsteps += nst;
                return cv_fail(s, flag, t * tau, " within the segment");
            }
            if (flag == CV_ROOT_RETURN) {
                hit = 1;
                if (t_hit) *t_hit = t * tau;
            }
            if (ns) {
                flag = CVodeGetSens(s->cv, &t, s->yS);
                if (flag < 0) return cv_fail(s, flag, t * tau, " (sensitivities)");
            }
        }
        expand(s, N_VGetArrayPointer(s->y), xj);
        if (ns)
            for (int k = 0; k < ns; k++) {
                double *col = S + ((size_t)(j - 1) * ns + k) * CRANE_NX;
                const double *v = N_VGetArrayPointer(s->yS[k]);
                memset(col, 0, CRANE_NX * sizeof *col);
                for (int q = 0; q < s->n; q++) col[s->full_of[q]] = v[q];
            }
    }
    long nst = 0;
    CVodeGetNumSteps(s->cv, &nst);
    s->nsteps += nst;
    return CRANE_OK;
}

/* C = A * B, all column major 16 x 16 times 16 x m */
static void matmul16(const double *A, const double *B, int m, double *C)
{
    for (int j = 0; j < m; j++)
        for (int i = 0; i < CRANE_NX; i++) {
            double acc = 0.0;
            for (int k = 0; k < CRANE_NX; k++) acc += A[k * CRANE_NX + i] * B[j * CRANE_NX + k];
            C[j * CRANE_NX + i] = acc;
        }
}

crane_result crane_sim_profile(crane_sim *s, const double x0[CRANE_NX], int nseg, const double *u,
                               const double *tau, double x1[CRANE_NX], double *dx1_dx0, double *dx1_du,
                               double *dx1_dtau)
{
    int all_x[CRANE_NX], all_u[CRANE_NU];
    for (int i = 0; i < CRANE_NX; i++) all_x[i] = i;
    for (int i = 0; i < CRANE_NU; i++) all_u[i] = i;
    const crane_sens_req req = {CRANE_NX, all_x, CRANE_NU, all_u, 0, NULL, 1, 0, NULL, NULL};
    const int ns = crane_sens_count(&req);
    double *S = rtg_malloc((size_t)ns * CRANE_NX * sizeof *S);
    double *Phi = rtg_malloc(CRANE_NX * CRANE_NX * sizeof *Phi);
    double *tmp = rtg_malloc((size_t)CRANE_NX * CRANE_NX * sizeof *tmp);
    double *Bu = rtg_calloc((size_t)CRANE_NX * CRANE_NU * (nseg > 0 ? nseg : 1), sizeof *Bu);
    double *Bt = rtg_calloc((size_t)CRANE_NX * (nseg > 0 ? nseg : 1), sizeof *Bt);
    crane_result rc = CRANE_OK;
    if (!S || !Phi || !tmp || !Bu || !Bt) { rc = CRANE_ERR_NOMEM; goto out; }
    double x[CRANE_NX];
    memcpy(x, x0, sizeof x);
    memset(Phi, 0, CRANE_NX * CRANE_NX * sizeof *Phi);
    for (int i = 0; i < CRANE_NX; i++) Phi[i * CRANE_NX + i] = 1.0;
    for (int k = 0; k < nseg; k++) {
        double xn[CRANE_NX];
        rc = crane_sim_propagate(s, x, u + (size_t)k * CRANE_NU, NULL, tau[k], 1, xn, &req, S, NAN, NULL);
        if (rc) {
            char e[512];
            snprintf(e, sizeof e, "%s", s->err);
            sim_error(s, "segment %d of %d: %s", k + 1, nseg, e);
            goto out;
        }
        const double *Sx = S; /* 16 x 16 */
        /* earlier segments' columns are carried through this segment */
        matmul16(Sx, Phi, CRANE_NX, tmp);
        memcpy(Phi, tmp, CRANE_NX * CRANE_NX * sizeof *Phi);
        if (k > 0) {
            for (int j = 0; j < k; j++) {
                matmul16(Sx, Bu + (size_t)j * CRANE_NX * CRANE_NU, CRANE_NU, tmp);
                memcpy(Bu + (size_t)j * CRANE_NX * CRANE_NU, tmp, CRANE_NX * CRANE_NU * sizeof *tmp);
                matmul16(Sx, Bt + (size_t)j * CRANE_NX, 1, tmp);
                memcpy(Bt + (size_t)j * CRANE_NX, tmp, CRANE_NX * sizeof *tmp);
            }
        }
        memcpy(Bu + (size_t)k * CRANE_NX * CRANE_NU, S + CRANE_NX * CRANE_NX, CRANE_NX * CRANE_NU * sizeof *S);
        memcpy(Bt + (size_t)k * CRANE_NX, S + (size_t)(CRANE_NX + CRANE_NU) * CRANE_NX, CRANE_NX * sizeof *S);
        memcpy(x, xn, sizeof x);
    }
    memcpy(x1, x, sizeof x);
    if (dx1_dx0) memcpy(dx1_dx0, Phi, CRANE_NX * CRANE_NX * sizeof *Phi);
    if (dx1_du) memcpy(dx1_du, Bu, (size_t)CRANE_NX * CRANE_NU * nseg * sizeof *Bu);
    if (dx1_dtau) memcpy(dx1_dtau, Bt, (size_t)CRANE_NX * nseg * sizeof *Bt);
out:
    rtg_free(S);
    rtg_free(Phi);
    rtg_free(tmp);
    rtg_free(Bu);
    rtg_free(Bt);
    return rc;
}

/* ---- simulation of a case --------------------------------------------- */

static int emit(const crane_sim *s, crane_sample_fn fn, void *user, double t, const double *x)
{
    crane_sample smp;
    smp.t = t;
    memcpy(smp.x, x, sizeof smp.x);
    inputs_at(s, t, smp.u);
    crane_spreader(&s->par, x, smp.p_s, NULL, NULL);
    return fn(user, &smp);
}

/* one RK4 step with the time-varying inputs of the simulation */
static void rk4_step(crane_sim *s, double t, double *x, double h)
{
    double k1[CRANE_NX], k2[CRANE_NX], k3[CRANE_NX], k4[CRANE_NX], y[CRANE_NX], u[CRANE_NU];
    inputs_at(s, t, u);
    crane_rhs(&s->par, x, u, k1);
    for (int i = 0; i < CRANE_NX; i++) y[i] = x[i] + 0.5 * h * k1[i];
    inputs_at(s, t + 0.5 * h, u);
    crane_rhs(&s->par, y, u, k2);
    for (int i = 0; i < CRANE_NX; i++) y[i] = x[i] + 0.5 * h * k2[i];
    crane_rhs(&s->par, y, u, k3);
    for (int i = 0; i < CRANE_NX; i++) y[i] = x[i] + h * k3[i];
    inputs_at(s, t + h, u);
    crane_rhs(&s->par, y, u, k4);
    for (int i = 0; i < CRANE_NX; i++) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* ---- explicit embedded Runge-Kutta ([sim] method = erk) ----------------- */

/* The pair: ARKODE's Verner 6(5) (8 stages), the fastest at rtol 1e-8 on experiment 6 of the pairs
 * measured (tests/bench_model: Cash-Karp 5(4), Dormand-Prince 5(4), ARK 5(4), Fehlberg 8(7), whose
 * error estimate is of its lower order and misses the tolerance); RTG_ERK_TABLE in the
 * environment of tests/bench_model picks another, by number. */
#define ERK_TABLE ARKODE_VERNER_8_5_6
#define ERK_MAXS 13

typedef struct erk_tab {
    int s, q, p, fsal;
    double A[ERK_MAXS][ERK_MAXS], b[ERK_MAXS], c[ERK_MAXS], e[ERK_MAXS]; /* e = b - d (the error weights) */
} erk_tab;

static int erk_load(erk_tab *T)
{
    const char *env = getenv("RTG_ERK_TABLE"); /* for measuring other pairs */
    ARKodeButcherTable B = ARKodeButcherTable_LoadERK(env ? (ARKODE_ERKTableID)atoi(env) : ERK_TABLE);
    if (!B) return 1;
    if (B->stages > ERK_MAXS || !B->d) {
        ARKodeButcherTable_Free(B);
        return 1;
    }
    memset(T, 0, sizeof *T);
    T->s = B->stages;
    T->q = B->q;
    T->p = B->p;
    for (int i = 0; i < T->s; i++) {
        for (int j = 0; j < T->s; j++) T->A[i][j] = B->A[i][j];
        T->b[i] = B->b[i];
        T->c[i] = B->c[i];
        T->e[i] = B->b[i] - B->d[i];
    }
    T->fsal = T->c[T->s - 1] == 1.0;
    for (int j = 0; j < T->s && T->fsal; j++)
        if (T->A[T->s - 1][j] != T->b[j]) T->fsal = 0;
    ARKodeButcherTable_Free(B);
    return 0;
}

typedef struct erk_state {
    erk_tab T;
    double h;        /* next step to try (0: estimate) */
    double k[ERK_MAXS][CRANE_NX];
    int k0_valid;    /* k[0] holds f(t, x) (FSAL) */
    double a0[CRANE_NX]; /* d^2x/dt^2 at the step's start (the dense output's), if a0_valid */
    int a0_valid;
    long nrhs, nrej;
} erk_state;

/* The outputs of one input segment [ta, tb] (crane_simulate_case): the next is
 * t = *iout dt_out (at tb if it falls within 1e-9 dt_out beyond it). */
typedef struct erk_out {
    crane_sim *s;
    crane_sample_fn fn;
    void *user;
    double dt_out, tb;
    long *iout;
    int stop; /* fn asked to stop */
} erk_out;

static int erk_f(crane_sim *s, double t, const double *x, double *f)
{
    double u[CRANE_NU];
    inputs_at(s, t, u);
    if (crane_rhs(&s->par, x, u, f)) {
        s->domain_hits++;
        s->domain_t = t;
        return 1;
    }
    return 0;
}

static double erk_norm(const crane_sim *s, const double *v, const double *y0, const double *y1)
{
    double acc = 0.0;
    for (int i = 0; i < CRANE_NX; i++) {
        double w = s->rtol * fmax(fabs(y0[i]), fabs(y1[i])) + s->atol, r = v[i] / w;
        acc += r * r;
    }
    return sqrt(acc / CRANE_NX);
}

/* d^2x/dt^2 at (t, x) with f = f(t, x): the derivative of f along the
 * solution, (f(t + d, x + d f) - f) / d, d = 1e-7 s (its truncation error
 * ~ 5e-8 |x'''|, its rounding ~ 2e-9 |f|: in the dense output below it is
 * multiplied by h^2 / 60 at most, under 1e-11 m at the steps of rtol 1e-8).
 * Returns 1 outside the model's domain. */
static int erk_accel(crane_sim *s, erk_state *E, double t, const double *x, const double *f, double *a)
{
    const double d = 1e-7;
    double y[CRANE_NX], g[CRANE_NX];
    for (int q = 0; q < CRANE_NX; q++) y[q] = x[q] + d * f[q];
    E->nrhs++;
    if (erk_f(s, t + d, y, g)) return 1;
    for (int q = 0; q < CRANE_NX; q++) a[q] = (g[q] - f[q]) / d;
    return 0;
}

/* The outputs that fall in the accepted step [t0, t1] (x0 -> x1, f0 = f(t0, x0)
 * in E->k[0] before the step): from the quintic Hermite interpolant of x, f
 * and d^2x/dt^2 at both ends (error O(h^6), one right-hand side a step for the
 * second derivative; the step's own x1 at t1 itself), so the steps need not
 * end on the output times. f1 = f(t1, x1) (f1s: the FSAL stage, or NULL) is
 * left in E->k[0] for the next step and *dense set. Returns 1 outside the
 * model's domain (message on s). */
static int erk_dense(crane_sim *s, erk_state *E, erk_out *o, double t0, const double *x0, const double *f1s,
                     double t1, const double *x1, int *dense)
{
    double tn = (double)*o->iout * o->dt_out;
    if (tn > o->tb + 1e-9 * o->dt_out || (tn < o->tb ? tn : o->tb) > t1) return 0; /* none in this step */
    const double *f0 = E->k[0];
    double f1[CRANE_NX], a1[CRANE_NX];
    int bad = 0;
    if (!E->a0_valid) bad = erk_accel(s, E, t0, x0, f0, E->a0);
    if (!bad && f1s) {
        memcpy(f1, f1s, sizeof f1); /* FSAL: the last stage */
    } else if (!bad) {
        E->nrhs++;
        bad = erk_f(s, t1, x1, f1);
    }
    if (!bad) bad = erk_accel(s, E, t1, x1, f1, a1);
    if (bad) {
        sim_error(s, "ERK failed at t = %.6g s: the state left the model's domain (cable nearly horizontal, or "
                     "l <= sqrt(2) R with a rotating spreader): check the initial swing and the inputs", t1);
        return 1;
    }
    const double h = t1 - t0;
    for (;;) {
        double tout = (double)*o->iout * o->dt_out;
        if (tout > o->tb + 1e-9 * o->dt_out) break;
        double te = tout < o->tb ? tout : o->tb;
        if (te > t1) break;
        double xe[CRANE_NX];
        if (te >= t1) {
            memcpy(xe, x1, sizeof xe);
        } else {
            double th = (te - t0) / h, t2 = th * th, t3 = t2 * th, t4 = t3 * th, t5 = t4 * th;
            double H0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5, H5 = 1.0 - H0;
            double H1 = th - 6.0 * t3 + 8.0 * t4 - 3.0 * t5, H4 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5;
            double H2 = 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5), H3 = 0.5 * (t3 - 2.0 * t4 + t5);
            for (int q = 0; q < CRANE_NX; q++)
                xe[q] = H0 * x0[q] + H5 * x1[q] + h * (H1 * f0[q] + H4 * f1[q]) + h * h * (H2 * E->a0[q] + H3 * a1[q]);
        }
        (*o->iout)++;
        if (emit(s, o->fn, o->user, te, xe)) {
            o->stop = 1;
            break;
        }
    }
    memcpy(E->k[0], f1, sizeof f1);
    E->k0_valid = 1;
    memcpy(E->a0, a1, sizeof a1);
    E->a0_valid = 1;
    *dense = 1;
    return 0;
}

/* Integrate x from t to tout (inputs constant in s->ua, or the motion's
 * spline); with o, the outputs on the way from the dense output (erk_dense).
 * Returns 0, or 1 with the message on s. */
static int erk_advance(crane_sim *s, erk_state *E, double *t, double *x, double tout, long max_steps, erk_out *o)
{
    const erk_tab *T = &E->T;
    const int ns = T->s;
    double y[CRANE_NX], y1[CRANE_NX], err[CRANE_NX];
    long steps = 0;
    int nfail = 0;
    while (*t < tout) {
        double span = tout - *t;
        if (!E->k0_valid) {
            if (erk_f(s, *t, x, E->k[0])) {
                sim_error(s, "ERK failed at t = %.6g s: the state is outside the model's domain (cable nearly "
                             "horizontal, or l <= sqrt(2) R with a rotating spreader): check the initial swing and "
                             "the inputs", *t);
                return 1;
            }
            E->nrhs++;
            E->k0_valid = 1;
        }
        if (!(E->h > 0.0)) {
            /* first step: Hairer and Wanner's estimate 0.01 ||x|| / ||f|| */
            double zero[CRANE_NX] = {0};
            double d0 = erk_norm(s, x, x, zero), d1 = erk_norm(s, E->k[0], x, zero);
            E->h = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
        }
        double h = E->h, hs = h;
        int last = 0;
        if (h >= span * (1.0 - 1e-12)) {
            h = span;
            last = 1;
        } else if (h > 0.5 * span) {
            h = 0.5 * span; /* two equal steps rather than a long and a sliver */
        }
        if (++steps > max_steps) {
            sim_error(s, "ERK failed at t = %.6g s: more than %ld steps before t = %.6g s: raise [sim] max_steps or "
                         "loosen [sim] rtol/atol", *t, max_steps, tout);
            return 1;
        }
        int bad = 0;
        for (int i = 1; i < ns && !bad; i++) {
            for (int q = 0; q < CRANE_NX; q++) {
                double acc = 0.0;
                for (int j = 0; j < i; j++) acc += T->A[i][j] * E->k[j][q];
                y[q] = x[q] + h * acc;
            }
            bad = erk_f(s, *t + T->c[i] * h, y, E->k[i]);
            E->nrhs++;
        }
        double en = INFINITY;
        if (!bad) {
            for (int q = 0; q < CRANE_NX; q++) {
                double acc = 0.0, ea = 0.0;
                for (int j = 0; j < ns; j++) {
                    acc += T->b[j] * E->k[j][q];
                    ea += T->e[j] * E->k[j][q];
                }
                y1[q] = T->fsal ? y[q] : x[q] + h * acc;
                err[q] = h * ea;
            }
            en = erk_norm(s, err, x, y1);
        }
        int order = (T->p < T->q ? T->p : T->q) + 1;
        if (!(en <= 1.0)) {
            E->nrej++;
            if (++nfail > 50 || h < 1e-14 * fmax(1.0, fabs(*t))) {
                sim_error(s, "ERK failed at t = %.6g s: %s", *t,
                          bad ? "the state left the model's domain (cable nearly horizontal, or l <= sqrt(2) R with "
                                "a rotating spreader): check the initial swing and the inputs"
                              : "the error test failed repeatedly: loosen [sim] rtol/atol");
                return 1;
            }
            double fac = isfinite(en) ? fmax(0.1, 0.9 * pow(en, -1.0 / order)) : 0.25;
            E->h = h * fac;
            continue;
        }
        nfail = 0;
        double t0 = *t, x0[CRANE_NX];
        *t = last ? tout : *t + h;
        if (o) memcpy(x0, x, sizeof x0);
        memcpy(x, y1, sizeof y1);
        int dense = 0; /* erk_dense left f(t, x) in k[0], d^2x/dt^2 in a0 */
        if (o && erk_dense(s, E, o, t0, x0, T->fsal ? E->k[ns - 1] : NULL, *t, x, &dense)) return 1;
        if (dense) {
        } else if (T->fsal) {
            memcpy(E->k[0], E->k[ns - 1], sizeof E->k[0]);
            E->a0_valid = 0;
        } else {
            E->k0_valid = 0;
            E->a0_valid = 0;
        }
        if (o && o->stop) break;
        double fac = en > 0.0 ? fmin(5.0, fmax(0.2, 0.9 * pow(en, -1.0 / order))) : 5.0;
        /* a step shortened to land on tout keeps the step it would have taken */
        E->h = (last && h < hs ? hs : h) * fac;
        if (E->h > hs * 5.0) E->h = hs * 5.0;
    }
    s->nsteps += steps;
    return 0;
}

crane_result crane_simulate_case(const crane_case *c, crane_sample_fn fn, void *user, char *err, size_t errlen)
{
    const crane_simopts *so = &c->sim;
    crane_sim *s = crane_sim_create(&c->params, so->rtol, so->atol);
    if (!s) {
        snprintf(err, errlen, "out of memory creating the integrator");
        return CRANE_ERR_NOMEM;
    }
    crane_sim_set_max_steps(s, (long)so->max_steps);
    s->h_min = so->method == CRANE_METHOD_CVODES ? so->h_min : 0.0;
    double *sw = NULL;
    int m = case_switch_times(c, &sw);
    if (m < 0) {
        crane_sim_free(s);
        snprintf(err, errlen, "out of memory");
        return CRANE_ERR_NOMEM;
    }
    s->scaled = 0;
    s->sigma = 1.0;
    s->motion = c->motion ? c : NULL;
    memset(s->slope, 0, sizeof s->slope);
    s->domain_hits = 0;
    double x[CRANE_NX];
    memcpy(x, c->x0, sizeof x);
    crane_result rc = CRANE_OK;
    double ta = 0.0;
    long iout = 1; /* next output index: t = iout * dt_out */
    for (int i = 0; i < CRANE_NU; i++) s->ua[i] = case_profile_at(&c->inputs[i], 0.5 * (0.0 + sw[0]));
    erk_state *E = NULL;
    if (so->method == CRANE_METHOD_ERK) {
        E = rtg_calloc(1, sizeof *E);
        if (!E) {
            snprintf(s->err, sizeof s->err, "out of memory");
            rc = CRANE_ERR_NOMEM;
            goto done;
        }
        if (erk_load(&E->T)) {
            snprintf(s->err, sizeof s->err, "the ERK table could not be loaded");
            rc = CRANE_ERR_SOLVER;
            goto done;
        }
    }
    if (emit(s, fn, user, 0.0, x)) goto done;
    for (int w = 0; w < m; w++) {
        double tb = sw[w];
        if (!(tb > ta + 1e-12)) continue;
        for (int i = 0; i < CRANE_NU; i++) s->ua[i] = case_profile_at(&c->inputs[i], 0.5 * (ta + tb));
        if (so->method == CRANE_METHOD_CVODES) {
            memcpy(s->xfull, x, sizeof x); /* all coordinates active: the identity map */
            memcpy(N_VGetArrayPointer(s->y), x, sizeof x);
            int flag = CVodeReInit(s->cv, ta, s->y);
            if (!flag) flag = CVodeSetStopTime(s->cv, tb);
            /* a floor on the step, but never beyond the segment (CVODES refuses hmin > the span to tstop) */
            if (!flag && so->h_min > 0) flag = CVodeSetMinStep(s->cv, fmin(so->h_min, 0.5 * (tb - ta)));
            if (!flag) flag = CVodeRootInit(s->cv, 0, NULL);
            if (!flag && s->sens_active) { CVodeSensToggleOff(s->cv); s->sens_active = 0; }
            if (flag) { rc = cv_fail(s, flag, ta, " (restart)"); break; }
        } else if (E) {
            E->k0_valid = 0; /* the input switched: f(ta, x) is new */
            E->a0_valid = 0;
        }
        double t = ta;
        if (E) {
            /* natural steps to the switch, the outputs on the way from the dense output */
            erk_out o = {s, fn, user, so->dt_out, tb, &iout, 0};
            if (erk_advance(s, E, &t, x, tb, (long)so->max_steps, &o)) { rc = CRANE_ERR_SOLVER; goto done; }
            if (o.stop) goto done;
            ta = tb;
            continue;
        }
        for (;;) {
            double tout = iout * so->dt_out;
            int is_out = tout <= tb + 1e-9 * so->dt_out;
            double target = is_out ? (tout < tb ? tout : tb) : tb;
            if (so->method == CRANE_METHOD_CVODES) {
                double tret;
                int flag = CVode(s->cv, target, s->y, &tret, CV_NORMAL);
                if (flag < 0) { rc = cv_fail(s, flag, tret, ""); goto done; }
                memcpy(x, N_VGetArrayPointer(s->y), sizeof x);
            } else {
                double span = target - t;
                if (span > 0.0) {
                    long long n = (long long)ceil(span / so->dt_rk4 - 1e-9); /* t_end / dt_rk4 <= 1e12: checked with the case */
                    if (n < 1) n = 1;
                    double h = span / (double)n;
                    for (long long k = 0; k < n; k++) rk4_step(s, t + (double)k * h, x, h);
                }
            }
            t = target;
            for (int i = 0; i < CRANE_NX; i++)
                if (!isfinite(x[i])) {
                    snprintf(s->err, sizeof s->err, "the RK4 solution became non-finite at t = %g s", t);
                    rc = CRANE_ERR_SOLVER;
                    goto done;
                }
            if (is_out) {
                if (emit(s, fn, user, tout < tb ? tout : tb, x)) goto done;
                iout++;
            }
            if (!is_out || target >= tb) break;
        }
        if (so->method == CRANE_METHOD_CVODES) {
            long nst = 0;
            CVodeGetNumSteps(s->cv, &nst);
            s->nsteps += nst;
        }
        ta = tb;
    }
done:
    if (E && getenv("RTG_ERK_STATS"))
        fprintf(stderr, "erk: %ld steps, %ld rejected, %ld rhs\n", s->nsteps, E->nrej, E->nrhs);
    rtg_free(E);
    if (rc) snprintf(err, errlen, "%s", s->err);
    rtg_free(sw);
    crane_sim_free(s);
    return rc;
}

void crane_sim_stats(const crane_sim *s, FILE *f)
{
    long nst = 0, nfe = 0, nsetups = 0, nni = 0, ncfn = 0, netf = 0, nfSe = 0, nfeS = 0, nsetupsS = 0, netfS = 0,
         nniS = 0, ncfnS = 0, nje = 0;
    CVodeGetIntegratorStats(s->cv, &nst, &nfe, &nsetups, &netf, &(int){0}, &(int){0}, &(double){0}, &(double){0},
                            &(double){0}, &(double){0});
    CVodeGetNonlinSolvStats(s->cv, &nni, &ncfn);
    CVodeGetNumJacEvals(s->cv, &nje);
    if (s->sens_active) {
        CVodeGetSensStats(s->cv, &nfSe, &nfeS, &netfS, &nsetupsS);
        CVodeGetSensNonlinSolvStats(s->cv, &nniS, &ncfnS);
    }
    fprintf(f, "steps %ld rhs %ld setups %ld err-fails %ld newton %ld conv-fails %ld jac %ld | sens rhs %ld "
               "err-fails %ld newton %ld conv-fails %ld\n",
            nst, nfe, nsetups, netf, nni, ncfn, nje, nfSe, netfS, nniS, ncfnS);
}
