/* plan.c: time-optimal trolley and hoist moves by multiple shooting + Ipopt
 * (and the gantry's travel and yaw in a 3D move, issue 17: the controls are
 * x_T, l then the driven gantry axes, the state adds their coordinates and
 * r_y, theta_s; the gantry has no range; its jerk rows, [plan] jerk_gantry
 * and jerk_yaw_deg, are the trolley's).
 *
 * Unknowns (all scaled, z = value / scale):
 *   T                      total time, scale T_rigid; every segment lasts tau = T/N
 *   u_k[c], k < N          piecewise-constant acceleration of motored coordinate
 *                          cu[c] (trolley x_T, hoist l) on segment k, scale = its limit
 *   s_k[a], 1 <= k <= N    node state: the active components A[a] of the model's
 *                          16-vector (2D: x_T, l, r_x and their rates; with
 *                          full_state also r_y, theta_s); s_0 is the start state
 * laid out per segment: z = [T, u_0, s_1, u_1, s_2, ..., u_{N-1}, s_N] (banded).
 *
 * Constraints, in this row order per segment k, then the jerk rows:
 *   defect   (F(s_k, u_k, tau) - s_{k+1}) / scale = 0, F = crane_sim_propagate,
 *            Jacobian from its forward sensitivities (exact to the integrator)
 *   range    trolley and cable range inside every segment: a smooth bound on
 *            the overshoot of the segment's parabola beyond its start (closed
 *            form: the motored coordinates are double integrators), so that
 *            with the node bounds the whole segment is in range
 *   stacks   z_s - height - margin + C d(x_s)^2 >= 0 at every sample point for
 *            every stack, d = distance of the spreader centre outside the stack
 *            widened by the spreader half width (C = [plan] stack_edge, 20 1/m: a
 *            conservative C1 edge; full clearance whenever the footprint
 *            overlaps the stack; at C = 20 the relief 0.41 m beside a stack, the
 *            gap between container rows 2.85 m apart, is 3.4 m, so landing
 *            beside a stack of two tiers needs a steeper edge: the yard case
 *            uses 100; per stack C is raised where the move's start or end
 *            point would violate the row, stack_C),
 *            from the integrator's intermediate samples and their sensitivities;
 *            planar moves measure d beyond kap |v_x| dt_s instead (kap =
 *            EDGE_STEPS = 1, v_x the spreader's speed along X, dt_s = tau /
 *            samples the time between samples): the sample just after (or
 *            before) the instant the footprint leaves (or reaches) the stack
 *            lies within about one step of the edge and keeps the full
 *            clearance, so the NLP cuts the corner between two samples less
 *            (with d from the edge the dense re-flight dipped 2-7 cm below
 *            the margin on half of the yard's stack moves, each dip a re-solve)
 *   jerk     |u_k - u_{k-1}| <= J tau, and |u_0|, |u_{N-1}| <= J tau / 2 (the
 *            drive rests at both ends): the staircase samples, at the segment
 *            midpoints, a profile ramping at most at J
 * Bounds: |u| <= acc limit; node velocities |v| <= vel limit (1 - 1e-7) (the
 * velocity is piecewise linear, so node bounds hold between nodes); node
 * positions in range; the final node fixed: trolley over the target, cable
 * at l1, rates zero, swing zero (r_x = r_x' = 0); in 3D r_y and theta_s,
 * which the trolley and hoist cannot excite or damp, must only have decayed
 * into a box of half the sway tolerance.
 *
 * Objective: T / T_rigid + smooth / N * sum_k sum_c ((u_k - u_{k-1}) / acc_c)^2,
 * a small term that picks the least-chattering profile where the time-optimal
 * one is not unique (the axis that does not set T).
 *
 * Hessian: Ipopt's limited-memory update (BFGS; SR1 for planar moves over
 * stacks), or there with [plan] stack_hessian = exact the Lagrangian's own,
 * block-arrow, from differences of adjoint gradients (cb_h and above it).
 *
 * Scales (from the limits): positions v^2/a of their axis, rates v, swing
 * r0 = a_T/g l_max, swing rates r0 sqrt(g/l_min); defect rows share the
 * scale of their state. nlp_scaling_method none.
 *
 * Over stacks the re-flight samples every segment at least 32 times and
 * needs the load's underside (container_height below the spreader) to keep
 * stack_margin to 1 mm wherever its footprint overlaps a stack; a dip
 * between the NLP's samples is solved again with the NLP's margin raised by
 * the dip (attempt). A 3D plan that misses sway, skew or landing on the
 * re-flight is solved again at half the RK4 step.
 *
 * After the solve: controls clipped to their bounds, the motored end
 * conditions made exact by a minimum-norm correction of the unsaturated
 * controls (~1e-9), the limits checked in closed form (velocity at the nodes,
 * position extremes inside every segment), and the controls re-flown from
 * the start state at check_rtol; residual sway sqrt(r^2 + (r'/omega)^2),
 * omega = sqrt(g/l(T)), and misalignment |x_c - x_s(T)| are measured there.
 */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "IpStdCInterface.h"
#include "plan.h"
#include "plan_ipopt.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define TIME_SCALE 0.03     /* scale of T relative to T_rigid */
#define VEL_MARGIN 1e-7     /* relative margin on velocity bounds in the NLP */
#define INF_BOUND 1e19
#define CLEAR_TOL 1e-3      /* the dense re-flight keeps stack_margin to 1 mm */
#define EDGE_STEPS 1.0      /* planar: the stack rows' relief starts this many sample steps beyond the edge */
#define FOOT_SKEW (2.0 * M_PI / 180.0) /* rad: the spreader skew the NLP's footprint allows for (foot_hw) */
#define FOOT_YAW (1.0 * M_PI / 180.0)  /* rad: over stacks, the gantry's yaw stays within its start and end
                                        * widened by this (node bounds), inside FOOT_SKEW */

/* Ipopt's MUMPS is not thread safe: every call into Ipopt holds this lock;
 * the evaluation callbacks release it while they integrate. */
static pthread_mutex_t ipopt_lock = PTHREAD_MUTEX_INITIALIZER;

struct plan {
    plan_spec s;            /* the problem (copy) */
    plan_result status;     /* of creation / the last solve */
    char err[1024];         /* last error message */
    crane_sim *sim;         /* integrator inside the NLP (rtol, atol) */
    crane_sim *chk;         /* verification integrator (check_rtol, check_atol) */
    /* layout */
    int N;                  /* segments */
    int m;                  /* stack-clearance samples per segment */
    int nsamp;              /* samples requested from the integrator: m with stacks, else 1 */
    int rk4_n;              /* rk4: steps per segment (fixed for the move, from its cold guess) */
    crane_params npar;      /* rk4: the model inside the NLP (see choose_steps) */
    int guess_high;         /* retry guess: hoist fully up, cross, lower, with more time */
    int mu_monotone;        /* retry: Ipopt's monotone barrier update instead of the adaptive one */
    int mu_uncap;           /* retry over stacks: the adaptive barrier parameter not capped (stack_mu_max) */
    int iter_cap;           /* Ipopt max_iter of this attempt */
    int step_div;           /* rk4: the step is rk4_step / step_div (3D refinement: 2) */
    int check_dyn;          /* the last verification failed on sway, skew or misalignment */
    int check_clear;        /* ... on the stack clearance (the dense re-flight dips below the margin) */
    double margin_extra;    /* added to stack_margin in the NLP (raised when the dense re-flight dips) */
    int samp_mul;           /* the clearance samples per segment are samples x samp_mul (a second dip: 2) */
    int seg_add;            /* segments beyond the spec's (the last attempt of a plain move: a fifth more) */
    int sr1;                /* the symmetric rank-one quasi-Newton update instead of BFGS (a last attempt) */
    int nst;                /* the NLP's stacks (merge_stacks): the spec's, adjacent equal ones merged */
    int ngrp;               /* stack_smin: groups of stacks apart (smin_groups), one clearance row each a sample */
    int grp[PLAN_MAX_STACKS]; /* ... the group of each stack */
    plan_stack st[PLAN_MAX_STACKS];
    double end_r2[2][PLAN_MAX_STACKS]; /* stack_ends: (d^2 + e^2) of each NLP stack at the start (0) and end (1) */
    double end_z[2];        /* ... and the spreader's height there */
    int iters_total;        /* over every attempt of the last solve */
    int sky_ok;             /* the skyline guess was found (planar moves over stacks) */
    double sky_T, sky_ts, sky_tx, sky_lu, sky_tu, sky_td; /* its T, trolley start and duration, hoist level and times */
    int na, nu;             /* active states, controls */
    int A[CRANE_NX];        /* active state indices */
    int apos[CRANE_NX];     /* state index -> active slot, or -1 */
    int cu[CRANE_NU];       /* input index of each control: x_T, l (planar), then the driven gantry axes */
    int steer_y, steer_th;  /* 3D: r_y, theta_s are steered (driven to rest), not only decayed */
    int n, ncon, nnz;       /* NLP sizes */
    double sT;              /* time scale */
    double Tref;            /* objective reference time: T_rigid (or 1 s) */
    double *sc;             /* scale of every variable [n] */
    double *xL, *xU, *gL, *gU;
    int *irow, *jcol;
    int *rinfo;             /* [3 * ncon] what each row is: kind, segment or node, component */
    double *rsc;            /* [ncon] SI units per unit of the row's (scaled) value */
    /* evaluation cache (one point) */
    double *zc, *gc, *jc;
    int cvalid, jvalid, cok; /* the cache at zc: the rows' values, and their Jacobian (jvalid) */
    long n_rows, n_jac;     /* row evaluations of the last solve, of them with the Jacobian */
    int trial_full;         /* the next constraint evaluation is a line search's first trial: with the Jacobian */
    double *seg_x, *seg_S;  /* per segment samples and sensitivities */
    int seg_xstride, seg_Sstride;
    /* the Lagrangian's Hessian (stack_hessian = exact: use_hessian) */
    int hess;               /* this layout gives Ipopt eval_h */
    int hnnz;               /* its lower-triangle entries: the T column, a block per segment, the smoothing band */
    int *hrow, *hcol;
    double *hz;             /* [n]: the perturbed point */
    double *hG0, *hG1;      /* [n]: the gradient of lambda^T g at the point and at the perturbed one (hess_grad) */
    double *hD;             /* [N * nb * nb]: each segment's block, column by column */
    double *hT;             /* [n]: the T column */
    int *hrow0;             /* [N]: each segment's first row */
    double *hwork;          /* the adjoint's tape (crane_rk4_adjoint_work) */
    size_t hwork_n;
    /* guess and solution */
    double *zg;
    int have_guess;
    double *zs, *lam, *mzl, *mzu;
    int have_sol;
    double warm_T;          /* warm start: T and controls from another plan */
    double warm_Tf;         /* ... that plan's T */
    int warm_rest;          /* ... both plans start at rest (the coast is lengthened: warm_acc) */
    int warm_self;          /* ... is this plan's own solution (again): taken as it is */
    int warm_N;
    double *warm_u;         /* [warm_N * CRANE_NU] */
    int warm;
    double *warm_lam, *warm_zl, *warm_zu; /* multipliers of the other plan (same layout) */
    int warm_n, warm_m;
    /* results */
    double T, T_rigid, sway, skew, mis, clear, viol, solve_s, sim_s, verify_s;
    double skew_T, skew_wait, skew_wait_est; /* a skew nothing steers: its amplitude at T, the verified hold, the estimate */
    int iters;
    double tau;
    double *acc;            /* [N * CRANE_NU] final controls */
    double *mot;            /* [(N+1) * nu * 2] exact motored position/rate at nodes */
};

/* ------------------------------------------------------------------ */
static plan_result fail(plan *p, plan_result r, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static plan_result fail(plan *p, plan_result r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(p->err, sizeof p->err, fmt, ap);
    va_end(ap);
    p->status = r;
    return r;
}

/* the retries' list of a failed plan (plan_solve's message): appends one
 * entry, "; "-separated, truncated at n like snprintf */
static void tried_add(char *tried, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void tried_add(char *tried, size_t n, const char *fmt, ...)
{
    size_t len = strlen(tried);
    if (len + 1 >= n)
        return;
    if (len) {
        snprintf(tried + len, n - len, "; ");
        len = strlen(tried);
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(tried + len, n - len, fmt, ap);
    va_end(ap);
}

static void free_layout(plan *p)
{
    rtg_free(p->sc); rtg_free(p->xL); rtg_free(p->xU); rtg_free(p->gL); rtg_free(p->gU);
    rtg_free(p->irow); rtg_free(p->jcol); rtg_free(p->zc); rtg_free(p->gc); rtg_free(p->jc);
    rtg_free(p->seg_x); rtg_free(p->seg_S); rtg_free(p->zg); rtg_free(p->zs); rtg_free(p->lam);
    rtg_free(p->mzl); rtg_free(p->mzu); rtg_free(p->acc); rtg_free(p->mot);
    rtg_free(p->rinfo); rtg_free(p->rsc);
    rtg_free(p->hrow); rtg_free(p->hcol); rtg_free(p->hz);
    rtg_free(p->hG0); rtg_free(p->hG1); rtg_free(p->hD); rtg_free(p->hT);
    rtg_free(p->hrow0); rtg_free(p->hwork);
    p->hrow0 = NULL;
    p->hwork = NULL;
    p->hwork_n = 0;
    p->hrow = p->hcol = NULL;
    p->hz = p->hG0 = p->hG1 = p->hD = p->hT = NULL;
    p->hess = 0;
    p->hnnz = 0;
    p->rinfo = NULL;
    p->rsc = NULL;
    p->sc = p->xL = p->xU = p->gL = p->gU = NULL;
    p->irow = p->jcol = NULL;
    p->zc = p->gc = p->jc = p->seg_x = p->seg_S = p->zg = p->zs = p->lam = NULL;
    p->mzl = p->mzu = p->acc = p->mot = NULL;
    p->n = p->ncon = p->nnz = 0;
    p->cvalid = 0;
    p->have_sol = 0;
}

void plan_free(plan *p)
{
    if (!p)
        return;
    free_layout(p);
    rtg_free(p->warm_u);
    rtg_free(p->warm_lam);
    rtg_free(p->warm_zl);
    rtg_free(p->warm_zu);
    crane_sim_free(p->sim);
    crane_sim_free(p->chk);
    rtg_free(p);
}

plan_result plan_status(const plan *p) { return p->status; }
const char *plan_error(const plan *p) { return p->err; }
const plan_spec *plan_get_spec(const plan *p) { return &p->s; }
double plan_get_T(const plan *p) { return p->T; }
double plan_get_T_rigid(const plan *p) { return p->T_rigid; }
double plan_get_residual_sway(const plan *p) { return p->sway; }
double plan_get_residual_skew(const plan *p) { return p->skew; }
double plan_get_skew_wait(const plan *p) { return p->skew_wait; }
double plan_get_skew_wait_estimate(const plan *p) { return p->skew_wait_est; }
double plan_get_skew_at_T(const plan *p) { return p->skew_T; }
double plan_get_misalignment(const plan *p) { return p->mis; }
double plan_get_min_clearance(const plan *p) { return p->clear; }
double plan_get_limit_violation(const plan *p) { return p->viol; }
int plan_get_iterations(const plan *p) { return p->iters; }
double plan_get_solve_seconds(const plan *p) { return p->solve_s; }
double plan_get_sim_seconds(const plan *p) { return p->sim_s; }
double plan_get_verify_seconds(const plan *p) { return p->verify_s; }
void plan_get_evaluations(const plan *p, long *rows, long *jacobians)
{
    *rows = p->n_rows;
    *jacobians = p->n_jac;
}

int plan_get_controls(const plan *p, double *tau, const double **acc)
{
    if (!p->have_sol)
        return 0;
    if (tau)
        *tau = p->tau;
    if (acc)
        *acc = p->acc;
    return p->N;
}

static void reset_results(plan *p)
{
    p->T = p->sway = p->skew = p->mis = p->viol = NAN;
    p->skew_T = NAN;
    p->skew_wait = p->skew_wait_est = 0.0;
    p->clear = INFINITY;
    p->iters = 0;
    p->solve_s = p->sim_s = p->verify_s = 0.0;
    p->T_rigid = plan_rigid_time(&p->s);
}

plan *plan_create(const plan_spec *spec)
{
    plan *p = rtg_calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->s = *spec;
    p->status = PLAN_OPTIMAL;
    reset_results(p);
    const plan_spec *s = &p->s;
    if (s->segments < 2 || s->samples < 1 || s->nstack < 0 || s->nstack > PLAN_MAX_STACKS ||
        !(s->tol > 0) || s->max_iter < 1 || !(s->rtol > 0) || !(s->atol > 0)) {
        fail(p, PLAN_ERR_INPUT, "plan: invalid options (segments >= 2, samples >= 1, tolerances > 0)");
        return p;
    }
    const crane_limits *L = &s->limits;
    if (!(L->acc[CRANE_X_T] > 0 && L->vel[CRANE_X_T] > 0 && L->acc[CRANE_L] > 0 && L->vel[CRANE_L] > 0)) {
        fail(p, PLAN_ERR_INPUT, "plan: trolley and hoist acceleration and velocity limits must be > 0");
        return p;
    }
    for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++)
        if (plan_drives(s, q) && !(L->acc[q] > 0 && L->vel[q] > 0 && isfinite(plan_end_of(s, q)))) {
            fail(p, PLAN_ERR_INPUT, "plan: a driven gantry axis needs acceleration and velocity limits > 0 and a finite end");
            return p;
        }
    p->sim = crane_sim_create(&s->params, s->rtol, s->atol);
    p->chk = crane_sim_create(&s->params, s->check_rtol, s->check_atol);
    /* the re-flight without Newton's iteration: a fifth of its work on the
     * ch. 7 move, two fifths in 3D, at check_rtol (crane_sim_set_fixed_point).
     * Not over stacks: the clearance the re-flight measures moves at the
     * 1e-10 m level, which raises the NLP's margin (attempt) by as much, and
     * the solve over stacks takes another path (the yard move y00164 of
     * gen_yard.py 1000: 523 -> 481 iterations, T 26.313 -> 26.584 s) */
    if (!p->sim || !p->chk ||
        (!s->before_warm && s->nstack == 0 && crane_sim_set_fixed_point(p->chk, 1) != CRANE_OK)) {
        fail(p, PLAN_ERR_NOMEM, "plan: cannot create the integrator");
        return p;
    }
    return p;
}

/* ------------------------------------------------------------------ */
/* Layout                                                              */
/* ------------------------------------------------------------------ */
static int iu(const plan *p, int k, int c) { return 1 + k * (p->nu + p->na) + c; }
static int is_(const plan *p, int k, int a) { return 1 + (k - 1) * (p->nu + p->na) + p->nu + a; }

static double state_scale(const plan *p, int i)
{
    const crane_limits *L = &p->s.limits;
    double g = p->s.params.g > 0 ? p->s.params.g : 9.81;
    double r0 = L->acc[CRANE_X_T] / g * (L->cable_max > 0 ? L->cable_max : 10.0);
    if (r0 < 0.05)
        r0 = 0.05;
    double w = sqrt(g / (L->cable_min > 0.5 ? L->cable_min : 0.5));
    int q = i % CRANE_NQ, rate = i >= CRANE_NQ;
    switch (q) {
    case CRANE_X_T:
    case CRANE_L:
    case CRANE_X_V:
    case CRANE_Y_V: {
        double v = L->vel[q], a = L->acc[q];
        return rate ? v : fmax(v * v / a, 0.5);
    }
    case CRANE_THETA_V:
        return rate ? L->vel[q] : 0.1;
    case CRANE_R_X:
    case CRANE_R_Y:
        return rate ? r0 * w : r0;
    case CRANE_THETA_S:
        return 0.1;
    default:
        return 1.0;
    }
}

/* the active state set: planar x_T, l, r_x (and r_y, theta_s with
 * full_state); a 3D move adds the driven gantry coordinates (the trolley's
 * only when it moves) and the out-of-plane swing they excite */
static void choose_states(plan *p)
{
    const plan_spec *s = &p->s;
    int full = s->full_state;
    const double *x0 = s->x0;
    if (x0[CRANE_R_Y] != 0 || x0[CRANE_RATE(CRANE_R_Y)] != 0 || x0[CRANE_THETA_S] != 0 ||
        x0[CRANE_RATE(CRANE_THETA_S)] != 0)
        full = 1;
    int dxv = plan_drives(s, CRANE_X_V), dyv = plan_drives(s, CRANE_Y_V), dth = plan_drives(s, CRANE_THETA_V);
    /* y_v and yaw swing the spreader across the beam, so does x_v when the gantry is turned */
    p->steer_y = dyv || dth || (dxv && x0[CRANE_THETA_V] != 0);
    p->steer_th = dth && s->params.hoist != CRANE_HOIST_NONE;
    if (p->steer_y || p->steer_th)
        full = 1;
    int q[CRANE_NQ], nq = 0;
    if (plan_drives(s, CRANE_X_T))
        q[nq++] = CRANE_X_T;
    q[nq++] = CRANE_L;
    q[nq++] = CRANE_R_X;
    if (full) {
        q[nq++] = CRANE_R_Y;
        if (s->params.hoist != CRANE_HOIST_NONE)
            q[nq++] = CRANE_THETA_S;
    }
    for (int g = CRANE_X_V; g <= CRANE_THETA_V; g++)
        if (plan_drives(s, g))
            q[nq++] = g;
    p->na = 0;
    for (int i = 0; i < CRANE_NX; i++)
        p->apos[i] = -1;
    for (int r = 0; r < 2; r++)
        for (int j = 0; j < nq; j++) {
            int i = r ? CRANE_RATE(q[j]) : q[j];
            p->apos[i] = p->na;
            p->A[p->na++] = i;
        }
    p->nu = 0;
    if (plan_drives(s, CRANE_X_T))
        p->cu[p->nu++] = CRANE_X_T;
    p->cu[p->nu++] = CRANE_L;
    for (int g = CRANE_X_V; g <= CRANE_THETA_V; g++)
        if (plan_drives(s, g))
            p->cu[p->nu++] = g;
}

/* jerk limit of motored coordinate q (0: none; the gantry's X and Y share
 * jerk_gantry, its yaw jerk_yaw: issue 17) */
static double jerk_of(const plan *p, int q)
{
    switch (q) {
    case CRANE_X_T: return p->s.jerk_trolley;
    case CRANE_L: return p->s.jerk_hoist;
    case CRANE_X_V:
    case CRANE_Y_V: return p->s.jerk_gantry;
    case CRANE_THETA_V: return p->s.jerk_yaw;
    default: return 0.0;
    }
}

/* coordinates with a range (trolley, cable); the gantry has none */
static int has_range(int q) { return q == CRANE_X_T || q == CRANE_L; }

/* Laden moves: the half extent along global X of the load's footprint
 * (the spreader's, or the container's when wider) at spreader yaw psi
 * (global: theta_v + theta_s): w/2 |cos psi| + L/2 |sin psi|, the width w
 * along X at psi = 0 */
static double foot_hw_at(const plan_spec *s, double psi)
{
    double w = fmax(s->spreader_half_width, 0.5 * s->container_width);
    if (!(s->container_length > 0))
        return w;
    return w * fabs(cos(psi)) + 0.5 * s->container_length * fabs(sin(psi));
}

/* the NLP's constant footprint: at the largest gantry yaw of the move plus
 * 2 deg of spreader skew (the dense re-flight checks the true footprint) */
static double foot_hw(const plan_spec *s)
{
    if (!(s->container_length > 0))
        return fmax(s->spreader_half_width, 0.5 * s->container_width);
    double psi = fmax(fabs(s->x0[CRANE_THETA_V]), fabs(plan_end_of(s, CRANE_THETA_V))) + FOOT_SKEW;
    return foot_hw_at(s, psi);
}

/* the footprint's half extent across the beam (global Y at zero gantry
 * yaw) at yaw psi: the container's half length (0 without a container
 * length: the spreader's centre line) turned by psi */
static double foot_hy_at(const plan_spec *s, double psi)
{
    double w = fmax(s->spreader_half_width, 0.5 * s->container_width), L = 0.5 * s->container_length;
    if (!(s->container_length > 0))
        return w * fabs(sin(psi));
    return w * fabs(sin(psi)) + L * fabs(cos(psi));
}

/* the NLP's constant extent across the beam: the largest over the move's
 * yaw plus 2 deg of skew (sin grows, cos <= 1) */
static double foot_hy(const plan_spec *s)
{
    double psi = fmax(fabs(s->x0[CRANE_THETA_V]), fabs(plan_end_of(s, CRANE_THETA_V))) + FOOT_SKEW;
    double w = fmax(s->spreader_half_width, 0.5 * s->container_width);
    return w * sin(psi) + 0.5 * s->container_length;
}

/* Row walk: mode 0 counts rows/entries and (when p->irow) records the
 * structure and the row bounds; mode 1 computes g and Jacobian values from
 * the segment buffers. One routine, so structure and values cannot drift. */
typedef struct walker {
    plan *p;
    int mode;
    int row, e;
    const double *z;
    double *g, *jv;
    int rk, rseg, rq;       /* the next row: kind, segment (node for jerk rows), component */
    double rsc;             /* and its SI units per unit */
} walker;

/* row kinds, for saying where a failed solve is stuck */
enum { ROW_DEFECT, ROW_RANGE_LO, ROW_RANGE_HI, ROW_STACK, ROW_JERK };

static void row_is(walker *w, int kind, int seg, int q, double si)
{
    w->rk = kind;
    w->rseg = seg;
    w->rq = q;
    w->rsc = si;
}

static void put(walker *w, int col, double v)
{
    if (w->mode == 0) {
        if (w->p->irow) {
            w->p->irow[w->e] = w->row;
            w->p->jcol[w->e] = col;
        }
    } else if (w->mode == 1) {
        w->jv[w->e] = v;
    }
    w->e++;
}

static void row_end(walker *w, double gval, double lo, double hi)
{
    if (w->mode == 0) {
        if (w->p->gL) {
            w->p->gL[w->row] = lo;
            w->p->gU[w->row] = hi;
        }
        if (w->p->rinfo) {
            int *ri = w->p->rinfo + 3 * w->row;
            ri[0] = w->rk;
            ri[1] = w->rseg;
            ri[2] = w->rq;
            w->p->rsc[w->row] = w->rsc;
        }
    } else {
        w->g[w->row] = gval;
    }
    w->row++;
}

static double zval(const walker *w, int col) { return w->z ? w->z[col] * w->p->sc[col] : 0.0; }

/* node state component a of node k (k = 0: start state) */
static double node(const walker *w, int k, int a)
{
    if (k == 0)
        return w->p->s.x0[w->p->A[a]];
    return zval(w, is_(w->p, k, a));
}

static void range_of(const plan *p, int q, double *lo, double *hi)
{
    const crane_limits *L = &p->s.limits;
    if (q == CRANE_THETA_V) {
        double a = p->s.x0[CRANE_THETA_V], b = plan_end_of(&p->s, CRANE_THETA_V);
        *lo = fmin(a, b) - FOOT_YAW;
        *hi = fmax(a, b) + FOOT_YAW;
    } else if (q == CRANE_X_T) {
        *lo = L->trolley_min;
        *hi = L->trolley_max;
    } else {
        *lo = L->cable_min;
        *hi = L->cable_max;
    }
}

static double dot16(const double *g, const double *S, int col)
{
    double s = 0;
    for (int i = 0; i < CRANE_NX; i++)
        s += g[i] * S[col * CRANE_NX + i];
    return s;
}

/* The distances (d^2 + e^2, as in stack_row) of the move's start and end
 * spreader positions outside each NLP stack's footprint-widened extent, and
 * the spreader's heights there (build, after merge_stacks). The end state:
 * the driven coordinates at their ends, at rest, the swing zero (the final
 * node's bounds; r_y and theta_s only in a box about zero). */
static void stack_ends(plan *p)
{
    const plan_spec *s = &p->s;
    double x[2][CRANE_NX];
    memcpy(x[0], s->x0, sizeof(double) * CRANE_NX);
    memcpy(x[1], s->x0, sizeof(double) * CRANE_NX);
    for (int q = 0; q < CRANE_NQ; q++) {
        x[1][q] = q < CRANE_NU ? plan_end_of(s, q) : 0.0;
        x[1][CRANE_RATE(q)] = 0.0;
    }
    double hw = foot_hw(s), hy = foot_hy(s);
    for (int e = 0; e < 2; e++) {
        double ps[3], vs[3];
        crane_spreader(&s->params, x[e], ps, vs, NULL);
        p->end_z[e] = ps[2];
        for (int st = 0; st < p->nst; st++) {
            const plan_stack *sk = &p->st[st];
            double d = fmax(0.0, fmax(sk->x_from - hw - ps[0], ps[0] - (sk->x_to + hw)));
            double ey = fmax(0.0, fmax(sk->y_from - hy - ps[1], ps[1] - (sk->y_to + hy)));
            p->end_r2[e][st] = d * d + ey * ey;
        }
    }
}

/* The relief coefficient C of stack st's clearance rows (moves over stacks,
 * issue 17). The relief C (d^2 + e^2) lets the load pass low beside a stack
 * (a conservative C1 edge instead of the footprint's step), but at the move's
 * start and end the load is at its container's height right next to the
 * stack: at [plan] stack_edge alone the row can be infeasible at the NLP's own
 * fixed end node (cases/yard3d.ini, row 1 of bay 1 a stack of 1 tier beside
 * the truck lane: 20 d^2 >= container height + margin = 2.891 m needs d >=
 * 0.380 m, the target is 0.307 m outside the widened footprint, every attempt
 * infeasible by 0.0732 m). So where an end point (start or end) violates the
 * row at stack_edge, C is raised to the coefficient that satisfies it with
 * room, C (d^2 + e^2) = RELIEF_ROOM x the clearance it needs there (4: of the
 * 12 moves of cases/yard3d_grid.csv to bays 0-1, max_iter 600, 11 plan at 2
 * and at 4; row 5 to bay 1 with the case's max_iter 3000 plans in 1419
 * iterations to T = 27.150 s at 2, in 636 to 26.456 s at 4, and was still
 * running after 4 minutes at 10); elsewhere C is
 * exactly stack_edge (every plan whose end points the default satisfies: the
 * same bits). Not raised where it cannot help (the end point inside the
 * widened footprint, d = e = 0) or would exceed stack_edge's own bound, 1e4
 * 1/m (then the move stays infeasible as before). The margin counts
 * margin_extra (raised by the re-flight's dips) and stack_edge the retry's
 * (stack_edge_retry), both changed between solves of one build. */
#define RELIEF_ROOM 4.0
#define RELIEF_MAX 1e4
static double stack_C(const plan *p, const plan_stack *sk)
{
    const int st = (int)(sk - p->st);
    double C = p->s.stack_edge, Cr = C;
    for (int e = 0; e < 2; e++) {
        double need = p->s.container_height + sk->height + (p->s.stack_margin + p->margin_extra) - p->end_z[e];
        double r2 = p->end_r2[e][st];
        if (need > 0 && r2 > 0 && C * r2 < need)
            Cr = fmax(Cr, RELIEF_ROOM * need / r2);
    }
    return Cr <= RELIEF_MAX ? Cr : C;
}

/* the clearance row of stack sk at one sample (walk): the spreader's
 * position ps and velocity vs there and, with vals, their Jacobians dps,
 * dvs over the full state (NULL: the value only); kap, dts as in walk. Returns the row's value;
 * gx gets its gradient over the sample's state (vals), *dlt the direct part
 * of its derivative per unit of tau (the relief's kap |v_x| dts) to be
 * subtracted. */
static double stack_row(const plan *p, const plan_stack *sk, int vals, const double ps[3], const double vs[3],
                        const double *dps, const double *dvs, double kap, double dts, double gx[CRANE_NX],
                        double *dlt)
{
    double hw = foot_hw(&p->s), lo = sk->x_from - hw, hi = sk->x_to + hw;
    double hy = foot_hy(&p->s), ylo = sk->y_from - hy, yhi = sk->y_to + hy;
    double d = 0, dd = 0, e = 0, de = 0;
    if (ps[0] < lo) {
        d = lo - ps[0];
        dd = -1;
    } else if (ps[0] > hi) {
        d = ps[0] - hi;
        dd = 1;
    }
    /* a stack of a block (bounded in Y): the relief grows
     * with the distance outside it in X and Y, C (d^2 + e^2) */
    if (ps[1] < ylo) {
        e = ylo - ps[1];
        de = -1;
    } else if (ps[1] > yhi) {
        e = ps[1] - yhi;
        de = 1;
    }
    /* planar (kap > 0): the relief from d - kap |v_x| dts, the
     * distance outside less what the spreader covers in kap
     * sample steps at its speed v_x (smoothed at 1 mm/s), so
     * that the sample next to where the footprint crosses the
     * edge asks the full clearance (see the head comment) */
    double dl = 0, ddl[CRANE_NX] = {0}, dlT = 0;
    for (int i = 0; i < CRANE_NX; i++)
        gx[i] = 0.0;
    if (vals && kap > 0 && d > 0) {
        double va = sqrt(vs[0] * vs[0] + 1e-6);
        dl = kap * dts * va;
        if (d > dl) {
            for (int i = 0; dvs && i < CRANE_NX; i++)
                ddl[i] = kap * dts * vs[0] / va * dvs[i];
            dlT = kap * va / p->nsamp;
            d -= dl;
        } else {
            d = 0;
        }
    }
    const double C = stack_C(p, sk); /* stack_edge, or the end points' relief */
    if (vals && dps)
        for (int i = 0; i < CRANE_NX; i++)
            gx[i] = dps[2 * CRANE_NX + i] + 2.0 * C * (d * (dd * dps[i] - ddl[i]) + e * de * dps[CRANE_NX + i]);
    *dlt = 2.0 * C * d * dlT;
    return ps[2] - p->s.container_height - sk->height - (p->s.stack_margin + p->margin_extra) +
           C * (d * d + e * e);
}

#define SCL(j) (p->sc ? p->sc[j] : 1.0)
/* [plan] stack_aggregate = rho > 0 (planar moves over stacks): one row per
 * segment and stack instead of one per sample, the samples' rows g_j
 * aggregated by the Kreisselmeier-Steinhauser function
 *     G = g_min - log(sum_j exp(-rho (g_j - g_min))) / rho <= min_j g_j
 * (conservative by at most log(samples) / rho), its gradient the
 * exp-weighted mean of the samples' (issue 13: fewer rows in Ipopt's KKT
 * system, the same samples checked) */
static int stack_agg(const plan *p) { return p->s.stack_aggregate > 0 && !plan_is_3d(&p->s); }

#define AGG_MAXS 100        /* samples (50) x samp_mul (2) */
#define AGG_MAXC (1 + CRANE_NU + CRANE_NX)
static void stack_rows_agg(walker *w, int k, const double *xs, const double *S, int ns, int cx0, int cuu, int ctau,
                           double tau)
{
    plan *p = w->p;
    const int N = p->N, na = p->na, nu = p->nu, vals = w->mode >= 1, jac = w->mode == 1, m = p->nsamp;
    const double rho = p->s.stack_aggregate, kap = EDGE_STEPS, dts = tau / m;
    static _Thread_local double ps[AGG_MAXS][3], vs[AGG_MAXS][3];
    static _Thread_local double dps[AGG_MAXS][3 * CRANE_NX], dvs[AGG_MAXS][3 * CRANE_NX];
    if (vals)
        for (int j = 0; j < m; j++) {
            const double *xj = xs + (size_t)j * CRANE_NX;
            crane_spreader(&p->s.params, xj, ps[j], vs[j], NULL);
            if (jac)
                crane_spreader_jac(&p->s.params, xj, dps[j], dvs[j]);
        }
    for (int st = 0; st < p->nst; st++) {
        const plan_stack *sk = &p->st[st];
        double gv[AGG_MAXS], col[AGG_MAXC] = {0}, gmin = INFINITY;
        for (int j = 0; j < m && vals; j++) {
            double gx[CRANE_NX], dlt;
            gv[j] = stack_row(p, sk, 1, ps[j], vs[j], jac ? dps[j] : NULL, jac ? dvs[j] : NULL, kap, dts, gx, &dlt);
            if (gv[j] < gmin)
                gmin = gv[j];
        }
        double W = 0, G = 0;
        for (int j = 0; j < m && vals; j++)
            W += exp(-rho * (gv[j] - gmin));
        if (vals)
            G = gmin - log(W) / rho;
        for (int j = 0; j < m && jac; j++) {
            double wj = exp(-rho * (gv[j] - gmin)) / W;
            if (wj < 1e-300)
                continue;
            double gx[CRANE_NX], dlt;
            stack_row(p, sk, 1, ps[j], vs[j], dps[j], dvs[j], kap, dts, gx, &dlt);
            const double *Sj = S + (size_t)j * CRANE_NX * ns;
            col[0] += wj * (dot16(gx, Sj, ctau) - dlt) * p->sT / N;
            for (int c = 0; c < nu; c++)
                col[1 + c] += wj * dot16(gx, Sj, cuu + c) * SCL(iu(p, k, c));
            if (k >= 1)
                for (int b = 0; b < na; b++)
                    col[1 + nu + b] += wj * dot16(gx, Sj, cx0 + b) * SCL(is_(p, k, b));
        }
        put(w, 0, col[0]);
        for (int c = 0; c < nu; c++)
            put(w, iu(p, k, c), col[1 + c]);
        if (k >= 1)
            for (int b = 0; b < na; b++)
                put(w, is_(p, k, b), col[1 + nu + b]);
        row_is(w, ROW_STACK, k, st, 1.0);
        row_end(w, G, 0.0, INF_BOUND);
    }
}

/* [plan] stack_smin = rho > 0 (planar moves over stacks apart): one
 * clearance row per sample and group of stacks (smin_groups) instead of one
 * per sample and stack, the group's rows g_s at the sample aggregated by
 * the Kreisselmeier-Steinhauser function
 *     G = g_min - log(sum_s exp(-rho (g_s - g_min))) / rho <= min_s g_s
 * (conservative by at most log(stacks) / rho, and by ~exp(-rho dg) / rho
 * where one stack's row is dg below every other's), its gradient the
 * exp-weighted mean of the stacks'. At a sample the load is over one stack
 * of a group or none: the others' rows carry the relief stack_edge d^2 of a
 * stack beside it (metres), so G is the nearest stack's row. Issue 13: the
 * stack rows are the bulk of Ipopt's KKT system over several stacks (y00454, 4 after the merging: 640 of its 1355 rows; MUMPS
 * about 17e3 instructions a row and factorisation) */
static int stack_smin(const plan *p)
{
    return p->s.stack_smin > 0 && p->ngrp < p->nst && !plan_is_3d(&p->s) && !stack_agg(p);
}

static void stack_row_smin(walker *w, int k, const double ps[3], const double vs[3], const double *dps,
                           const double *dvs, double kap, double dts, const double *Sj, int cx0, int cuu, int ctau)
{
    plan *p = w->p;
    const int N = p->N, na = p->na, nu = p->nu, vals = w->mode >= 1, jac = w->mode == 1;
    const double rho = p->s.stack_smin, sT = p->sT;
    double gv[PLAN_MAX_STACKS], gxs[PLAN_MAX_STACKS][CRANE_NX], dl[PLAN_MAX_STACKS];
    for (int st = 0; vals && st < p->nst; st++)
        gv[st] = stack_row(p, &p->st[st], vals, ps, vs, jac ? dps : NULL, jac ? dvs : NULL, kap, dts, gxs[st], &dl[st]);
    for (int g = 0; g < p->ngrp; g++) {
        double G = 0, gx[CRANE_NX] = {0}, dlt = 0, gmin = INFINITY, W = 0;
        int first = -1;
        for (int st = 0; st < p->nst; st++)
            if (p->grp[st] == g) {
                if (first < 0)
                    first = st;
                if (vals && gv[st] < gmin)
                    gmin = gv[st];
            }
        if (vals) {
            for (int st = 0; st < p->nst; st++)
                if (p->grp[st] == g)
                    W += exp(-rho * (gv[st] - gmin));
            G = gmin - log(W) / rho;
            for (int st = 0; jac && st < p->nst; st++) {
                if (p->grp[st] != g)
                    continue;
                double ws = exp(-rho * (gv[st] - gmin)) / W;
                for (int i = 0; i < CRANE_NX; i++)
                    gx[i] += ws * gxs[st][i];
                dlt += ws * dl[st];
            }
        }
        put(w, 0, jac ? (dot16(gx, Sj, ctau) - dlt) * sT / N : 0);
        for (int c = 0; c < nu; c++)
            put(w, iu(p, k, c), jac ? dot16(gx, Sj, cuu + c) * SCL(iu(p, k, c)) : 0);
        if (k >= 1)
            for (int b = 0; b < na; b++)
                put(w, is_(p, k, b), jac ? dot16(gx, Sj, cx0 + b) * SCL(is_(p, k, b)) : 0);
        /* a group of one stack names it; of several: -1, the stacks */
        int multi = 0;
        for (int st = first + 1; st < p->nst; st++)
            multi |= p->grp[st] == g;
        row_is(w, ROW_STACK, k, multi ? -1 : first, 1.0);
        row_end(w, G, 0.0, INF_BOUND);
    }
}

/* stack_smin's groups: stacks sorted along X, each into the first group
 * whose stacks all lie SMIN_GAP or more beyond it (the footprint-widened
 * extents, and apart in Y or not), so that within a group at most one stack's row
 * is near the load at a time: between two of them the relief stack_edge d^2
 * of both is at least stack_edge (SMIN_GAP / 2)^2 (6 m at the yard's 100 1/m,
 * 0.41 m gaps between container rows: stacks two rows apart share a group,
 * neighbours do not). ngrp = nst: no row is saved, the method before */
#define SMIN_GAP 0.5
static void smin_groups(plan *p)
{
    p->ngrp = p->nst;
    for (int st = 0; st < p->nst; st++)
        p->grp[st] = st;
    if (!(p->s.stack_smin > 0) || p->nst < 2 || plan_is_3d(&p->s))
        return;
    double hw = foot_hw(&p->s);
    int ord[PLAN_MAX_STACKS];
    for (int i = 0; i < p->nst; i++)
        ord[i] = i;
    for (int i = 1; i < p->nst; i++) /* insertion sort by x_from */
        for (int j = i; j > 0 && p->st[ord[j]].x_from < p->st[ord[j - 1]].x_from; j--) {
            int t = ord[j];
            ord[j] = ord[j - 1];
            ord[j - 1] = t;
        }
    double end[PLAN_MAX_STACKS]; /* each group's furthest widened right edge so far */
    int ng = 0;
    for (int i = 0; i < p->nst; i++) {
        const plan_stack *a = &p->st[ord[i]];
        int g = 0;
        while (g < ng && !(a->x_from - hw - end[g] >= SMIN_GAP))
            g++;
        if (g == ng)
            end[ng++] = a->x_to + hw;
        else
            end[g] = fmax(end[g], a->x_to + hw);
        p->grp[ord[i]] = g;
    }
    p->ngrp = ng;
}

static void walk(walker *w)
{
    plan *p = w->p;
    const int N = p->N, na = p->na, nu = p->nu, ns_full = na + nu + 1;
    const double sT = p->sT;
    const int vals = w->mode >= 1, jac = w->mode == 1; /* mode 2: the rows' values only */
    double T = vals ? zval(w, 0) : 0.0, tau = T / N;
    w->row = 0;
    w->e = 0;
    for (int k = 0; k < N; k++) {
        const int ns = k == 0 ? nu + 1 : ns_full;
        const int cx0 = 0, cuu = k == 0 ? 0 : na, ctau = cuu + nu;
        const double *xs = vals ? p->seg_x + (size_t)k * p->seg_xstride : NULL;
        const double *S = jac ? p->seg_S + (size_t)k * p->seg_Sstride : NULL;
        const double *xe = vals ? xs + (size_t)(p->nsamp - 1) * CRANE_NX : NULL;
        const double *Se = jac ? S + (size_t)(p->nsamp - 1) * CRANE_NX * ns : NULL;
        /* defects */
        for (int a = 0; a < na; a++) {
            int i = p->A[a];
            double sa = SCL(is_(p, k + 1, a));
            put(w, 0, jac ? Se[ctau * CRANE_NX + i] * sT / N / sa : 0);
            for (int c = 0; c < nu; c++)
                put(w, iu(p, k, c), jac ? Se[(cuu + c) * CRANE_NX + i] * SCL(iu(p, k, c)) / sa : 0);
            if (k >= 1)
                for (int b = 0; b < na; b++)
                    put(w, is_(p, k, b), jac ? Se[(cx0 + b) * CRANE_NX + i] * SCL(is_(p, k, b)) / sa : 0);
            put(w, is_(p, k + 1, a), -1.0);
            row_is(w, ROW_DEFECT, k, i, sa);
            row_end(w, vals ? (xe[i] - node(w, k + 1, a)) / sa : 0, 0.0, 0.0);
        }
        /* range rows, closed form: x(s) = x0 + v0 s + u s^2/2 on [0, tau]
         * leaves the range between its (node-bounded) ends only at an
         * interior vertex, which needs the motion towards the bound to turn
         * within the segment, and then dips at most |v0| tau / 2 beyond x0.
         * So the rows
         *     x0 - tau/2 phi(-v0) >= lo,   x0 + tau/2 phi(v0) <= hi,
         * phi(v) = (v + sqrt(v^2 + eps^2)) / 2 >= max(0, v) (smooth), make the
         * whole segment stay in range; they are conservative by at most
         * |v0| tau / 2 + tau eps / 4 (eps = 1e-3 of the speed limit), i.e.
         * where a motion turns round right at a bound. Segment 0 starting at
         * rest and the last segment ending at rest cannot turn inside: their
         * rows are x0. */
        for (int c = 0; c < nu; c++) {
            int q = p->cu[c], ap = p->apos[q], av = p->apos[CRANE_RATE(q)];
            if (!has_range(q))
                continue;
            double sp = SCL(is_(p, k + 1, ap)), eps = 1e-3 * p->s.limits.vel[q];
            double p0 = vals ? node(w, k, ap) : 0, v0 = vals ? node(w, k, av) : 0;
            /* monotone segments: the first starting at rest, the last ending at
             * rest (fixed final node) */
            int rest = (k == 0 && p->s.x0[CRANE_RATE(q)] == 0.0) || k == N - 1;
            double lo, hi;
            range_of(p, q, &lo, &hi);
            for (int side = -1; side <= 1; side += 2) {
                double vv = side * v0, rt = sqrt(vv * vv + eps * eps);
                double phi = rest ? 0.0 : 0.5 * (vv + rt), dphi = rest ? 0.0 : 0.5 * (1.0 + vv / rt);
                put(w, 0, side * 0.5 * phi / N * sT / sp);
                if (k >= 1) {
                    int c1 = is_(p, k, ap), c2 = is_(p, k, av);
                    /* d/dv0 of side tau/2 phi(side v0) = tau/2 phi'(side v0) */
                    double dv = 0.5 * tau * dphi * SCL(c2) / sp;
                    if (c1 < c2) {
                        put(w, c1, 1.0);
                        put(w, c2, dv);
                    } else {
                        put(w, c2, dv);
                        put(w, c1, 1.0);
                    }
                }
                double gv = (p0 + side * 0.5 * tau * phi) / sp;
                row_is(w, side < 0 ? ROW_RANGE_LO : ROW_RANGE_HI, k, q, sp);
                if (side < 0)
                    row_end(w, gv, lo / sp, INF_BOUND);
                else
                    row_end(w, gv, -INF_BOUND, hi / sp);
            }
        }
        /* stack clearance at the integrator's samples */
        if (p->nst > 0 && stack_agg(p)) {
            stack_rows_agg(w, k, xs, S, ns, cx0, cuu, ctau, tau);
        } else if (p->nst > 0) {
            for (int j = 1; j <= p->nsamp; j++) {
                const double *xj = vals ? xs + (size_t)(j - 1) * CRANE_NX : NULL;
                const double *Sj = jac ? S + (size_t)(j - 1) * CRANE_NX * ns : NULL;
                double ps[3] = {0, 0, 0}, vs[3] = {0, 0, 0}, dps[3 * CRANE_NX], dvs[3 * CRANE_NX];
                if (vals) {
                    crane_spreader(&p->s.params, xj, ps, vs, NULL);
                    if (jac)
                        crane_spreader_jac(&p->s.params, xj, dps, dvs);
                }
                /* planar: the relief starts EDGE_STEPS sample steps beyond the edge */
                const double kap = plan_is_3d(&p->s) ? 0.0 : EDGE_STEPS, dts = tau / p->nsamp;
                if (stack_smin(p)) {
                    stack_row_smin(w, k, ps, vs, jac ? dps : NULL, jac ? dvs : NULL, kap, dts, Sj, cx0, cuu, ctau);
                    continue;
                }
                for (int st = 0; st < p->nst; st++) {
                    const plan_stack *sk = &p->st[st];
                    double gx[CRANE_NX], dlt;
                    double gv = stack_row(p, sk, vals, ps, vs, jac ? dps : NULL, jac ? dvs : NULL, kap, dts, gx, &dlt);
                    put(w, 0, jac ? (dot16(gx, Sj, ctau) - dlt) * sT / N : 0);
                    for (int c = 0; c < nu; c++)
                        put(w, iu(p, k, c), jac ? dot16(gx, Sj, cuu + c) * SCL(iu(p, k, c)) : 0);
                    if (k >= 1)
                        for (int b = 0; b < na; b++)
                            put(w, is_(p, k, b), jac ? dot16(gx, Sj, cx0 + b) * SCL(is_(p, k, b)) : 0);
                    row_is(w, ROW_STACK, k, st, 1.0);
                    row_end(w, gv, 0.0, INF_BOUND);
                }
            }
        }
    }
    /* jerk rows */
    for (int c = 0; c < nu; c++) {
        double J = jerk_of(p, p->cu[c]);
        if (!(J > 0))
            continue;
        double a = p->s.limits.acc[p->cu[c]];
        for (int k = 0; k <= N; k++) {
            double uk = (k < N && vals) ? w->z[iu(p, k, c)] : 0;
            double um = (k >= 1 && vals) ? w->z[iu(p, k - 1, c)] : 0;
            /* the staircase samples a jerk-limited ramp at segment midpoints:
             * interior steps |du| <= J tau, the first and last |u| <= J tau / 2 */
            double jt = J * sT / (N * a) * ((k == 0 || k == N) ? 0.5 : 1.0);
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                put(w, 0, sgn * jt);
                if (k >= 1)
                    put(w, iu(p, k - 1, c), -1.0);
                if (k < N)
                    put(w, iu(p, k, c), 1.0);
                double gv = (uk - um) + sgn * jt * (vals ? w->z[0] : 0);
                row_is(w, ROW_JERK, k, p->cu[c], a);
                if (sgn < 0)
                    row_end(w, gv, -INF_BOUND, 0.0);
                else
                    row_end(w, gv, 0.0, INF_BOUND);
            }
        }
    }
}

#undef SCL

/* The NLP's stacks: the spec's, with stacks of the same height and the same
 * extent along Y whose gap along X is narrower than the footprint (2
 * foot_hw) merged into one (skyline strategy). The merge is exact for the
 * NLP's rows: a footprint over the gap overlaps one of them, so in the gap
 * either row asks the full clearance, and outside the pair the nearer row's
 * relief is the merged row's. Two such rows are the same row where both ask
 * the full clearance: duplicate active constraints, a degenerate NLP (issue
 * 17 noted that two adjacent rows of a block listed apart did not converge;
 * at the commit before this one they did, plan_block3d.ini over
 * tests/data/block3d_rows.csv: T = 22.57 s in 251 iterations, another local
 * optimum than the one rectangle's 22.86 s, which the merged rows now give).
 * The verification flies the spec's stacks. */
static void merge_stacks(plan *p)
{
    const plan_spec *s = &p->s;
    p->nst = s->nstack;
    memcpy(p->st, s->stacks, sizeof(plan_stack) * (size_t)s->nstack);
    if (s->stack_strategy != PLAN_STACKS_SKYLINE)
        return;
    double gap_max = 2.0 * foot_hw(s);
    for (int merged = 1; merged;) {
        merged = 0;
        for (int i = 0; i < p->nst && !merged; i++)
            for (int j = i + 1; j < p->nst && !merged; j++) {
                plan_stack *a = &p->st[i], *b = &p->st[j];
                if (a->height != b->height || a->y_from != b->y_from || a->y_to != b->y_to)
                    continue;
                double gap = fmax(a->x_from, b->x_from) - fmin(a->x_to, b->x_to);
                if (!(gap < gap_max))
                    continue;
                a->x_from = fmin(a->x_from, b->x_from);
                a->x_to = fmax(a->x_to, b->x_to);
                memmove(b, b + 1, sizeof(plan_stack) * (size_t)(p->nst - j - 1));
                p->nst--;
                merged = 1;
            }
    }
}

static int use_hessian(const plan *p);
static int hess_layout(plan *p);

static plan_result build(plan *p)
{
    free_layout(p);
    const plan_spec *s = &p->s;
    choose_states(p);
    {
        /* the NLP integrator integrates only the active coordinates (2D: 6 states) */
        int coords[CRANE_NQ], nq = 0;
        for (int a = 0; a < p->na; a++)
            if (p->A[a] < CRANE_NQ)
                coords[nq++] = p->A[a];
        if (crane_sim_set_active(p->sim, nq, coords) != CRANE_OK)
            return fail(p, PLAN_ERR_INPUT, "plan: %s", crane_sim_error(p->sim));
        /* the verification too: the frozen coordinates are at rest and
         * unexcited, which crane_sim_propagate checks (it refuses a frozen
         * coordinate that would move), so this is the full model's answer */
        if (crane_sim_set_active(p->chk, nq, coords) != CRANE_OK)
            return fail(p, PLAN_ERR_INPUT, "plan: %s", crane_sim_error(p->chk));
    }
    p->N = s->segments + p->seg_add;
    p->m = s->samples * (p->samp_mul > 1 ? p->samp_mul : 1);
    p->nsamp = s->nstack > 0 ? p->m : 1;
    merge_stacks(p);
    stack_ends(p);
    smin_groups(p);
    const int N = p->N, na = p->na, nu = p->nu;
    p->n = 1 + N * (nu + na);
    p->seg_xstride = p->nsamp * CRANE_NX;
    p->seg_Sstride = p->nsamp * CRANE_NX * (na + nu + 1);
    p->Tref = p->T_rigid > 1.0 ? p->T_rigid : 1.0;
    /* T couples every defect: scaled by T_rigid, the first quasi-Newton steps
     * (identity Hessian) put most of a correction into T (T grew eightfold
     * before coming back); a small scale makes it a stiff variable */
    p->sT = p->Tref * TIME_SCALE;

    /* count */
    walker w = {p, 0, 0, 0, NULL, NULL, NULL, 0, 0, 0, 1.0};
    walk(&w);
    p->ncon = w.row;
    p->nnz = w.e;
    size_t n = (size_t)p->n, mcon = (size_t)p->ncon, nnz = (size_t)p->nnz;
    p->sc = rtg_malloc(n * sizeof(double));
    p->xL = rtg_malloc(n * sizeof(double));
    p->xU = rtg_malloc(n * sizeof(double));
    p->zc = rtg_malloc(n * sizeof(double));
    p->zg = rtg_malloc(n * sizeof(double));
    p->zs = rtg_malloc(n * sizeof(double));
    p->mzl = rtg_calloc(n, sizeof(double));
    p->mzu = rtg_calloc(n, sizeof(double));
    p->gL = rtg_malloc((mcon + 1) * sizeof(double));
    p->gU = rtg_malloc((mcon + 1) * sizeof(double));
    p->gc = rtg_malloc((mcon + 1) * sizeof(double));
    p->lam = rtg_calloc(mcon + 1, sizeof(double));
    p->irow = rtg_malloc((nnz + 1) * sizeof(int));
    p->jcol = rtg_malloc((nnz + 1) * sizeof(int));
    p->jc = rtg_malloc((nnz + 1) * sizeof(double));
    p->rinfo = rtg_malloc((3 * mcon + 3) * sizeof(int));
    p->rsc = rtg_malloc((mcon + 1) * sizeof(double));
    p->seg_x = rtg_calloc((size_t)N * p->seg_xstride, sizeof(double));
    p->seg_S = rtg_calloc((size_t)N * p->seg_Sstride, sizeof(double));
    p->acc = rtg_calloc((size_t)N * CRANE_NU, sizeof(double));
    p->mot = rtg_calloc((size_t)(N + 1) * nu * 2, sizeof(double));
    if (!p->sc || !p->xL || !p->xU || !p->zc || !p->zg || !p->zs || !p->mzl || !p->mzu || !p->gL ||
        !p->gU || !p->gc || !p->lam || !p->irow || !p->jcol || !p->jc || !p->rinfo || !p->rsc || !p->seg_x || !p->seg_S ||
        !p->acc || !p->mot)
        return fail(p, PLAN_ERR_NOMEM, "plan: out of memory (%d variables, %d constraints)", p->n, p->ncon);

    /* scales and bounds */
    const crane_limits *L = &s->limits;
    p->sc[0] = p->sT;
    p->xL[0] = fmax(0.9 * p->T_rigid, 0.1) / p->sT;
    p->xU[0] = (20.0 * p->T_rigid + 120.0) / p->sT;
    for (int k = 0; k < N; k++) {
        for (int c = 0; c < nu; c++) {
            int j = iu(p, k, c);
            double a = L->acc[p->cu[c]];
            p->sc[j] = a;
            p->xL[j] = -1.0;
            p->xU[j] = 1.0;
        }
        for (int a = 0; a < na; a++) {
            int j = is_(p, k + 1, a), i = p->A[a];
            double sc = state_scale(p, i);
            int q = i % CRANE_NQ, rate = i >= CRANE_NQ;
            double lo = -INF_BOUND, hi = INF_BOUND;
            if (q < CRANE_NU) {
                if (rate) {
                    lo = -L->vel[q] * (1.0 - VEL_MARGIN);
                    hi = -lo;
                } else if (has_range(q) || (q == CRANE_THETA_V && s->nstack > 0)) {
                    /* over stacks the yaw too (issue 17): the NLP's footprint (foot_hw, foot_hy)
                     * assumes the start's or end's yaw plus FOOT_SKEW; a plan that yawed further
                     * would leave the clearance model it is solved on */
                    range_of(p, q, &lo, &hi);
                }
            }
            if (k + 1 == N) { /* the end: at rest over the target */
                if (rate)
                    lo = hi = 0.0;
                else if (q < CRANE_NU)
                    lo = hi = plan_end_of(s, q);
                else
                    lo = hi = 0.0;
                if (q == CRANE_THETA_S && !p->steer_th &&
                    (s->x0[CRANE_THETA_S] != 0 || s->x0[CRANE_RATE(CRANE_THETA_S)] != 0)) {
                    /* a start skew no driven axis steers (no yaw): the
                     * move ends where it may, and the plan then holds for
                     * the damping (extract_and_verify: skew_wait) */
                    lo = -INF_BOUND;
                    hi = INF_BOUND;
                } else if ((q == CRANE_R_Y && !p->steer_y) || (q == CRANE_THETA_S && !p->steer_th)) {
                    /* out of the plane the trolley and hoist cannot act: the
                     * swing only has to decay into a box whose amplitude is
                     * half the sway tolerance (theta_s: at the corner radius) */
                    double A = 0.5 * s->sway_tolerance / sqrt(2.0), om = sqrt(s->params.g / s->l1);
                    if (q == CRANE_THETA_S)
                        A /= crane_params_R(&s->params);
                    hi = rate ? om * A : A;
                    lo = -hi;
                }
            }
            p->sc[j] = sc;
            p->xL[j] = lo <= -INF_BOUND ? -INF_BOUND : lo / sc;
            p->xU[j] = hi >= INF_BOUND ? INF_BOUND : hi / sc;
        }
    }
    /* structure and row bounds */
    w.mode = 0;
    walk(&w);
    if (use_hessian(p) && !hess_layout(p))
        return fail(p, PLAN_ERR_NOMEM, "plan: out of memory (the Hessian of %d variables)", p->n);
    return PLAN_OPTIMAL;
}

/* ------------------------------------------------------------------ */
/* Evaluation                                                          */
/* ------------------------------------------------------------------ */
/* full 16-state of node k from z (inactive components from x0) */
static void full_state(const plan *p, const double *z, int k, double x[CRANE_NX])
{
    memcpy(x, p->s.x0, sizeof(double) * CRANE_NX);
    if (k == 0)
        return;
    for (int a = 0; a < p->na; a++)
        x[p->A[a]] = z[is_(p, k, a)] * p->sc[is_(p, k, a)];
}

static void seg_input(const plan *p, const double *z, int k, double u[CRANE_NU])
{
    memset(u, 0, sizeof(double) * CRANE_NU);
    for (int c = 0; c < p->nu; c++)
        u[p->cu[c]] = z[iu(p, k, c)] * p->sc[iu(p, k, c)];
}

/* integrate all segments with sensitivities, the rows into g and the
 * Jacobian's values into jv; no lock held. jv NULL: the rows' values
 * only (rk4: the states without sensitivities, crane_rk4_states, the same
 * bits; seg_S is then not that point's) */
static int compute_rows(plan *p, const double *z, double *g, double *jv)
{
    const int jac = jv != NULL || p->s.integrator != PLAN_INTEGRATOR_RK4;
    const int N = p->N, na = p->na, nu = p->nu;
    int xidx[CRANE_NX], uidx[CRANE_NU];
    for (int a = 0; a < na; a++)
        xidx[a] = p->A[a];
    for (int c = 0; c < nu; c++)
        uidx[c] = p->cu[c];
    double tau = z[0] * p->sc[0] / N;
    int ok = isfinite(tau) && tau > 0;
    for (int k = 0; k < N && ok; k++) {
        double x[CRANE_NX], u[CRANE_NU];
        full_state(p, z, k, x);
        seg_input(p, z, k, u);
        crane_sens_req req = {k == 0 ? 0 : na, xidx, nu, uidx, 0, NULL, 1, 0, NULL, NULL};
        double *xs = p->seg_x + (size_t)k * p->seg_xstride, *S = p->seg_S + (size_t)k * p->seg_Sstride;
        if (!jac) {
            if (crane_rk4_states(&p->npar, na, p->A, x, u, tau, p->rk4_n, p->nsamp, xs) != CRANE_OK)
                ok = 0;
        } else if (p->s.integrator == PLAN_INTEGRATOR_RK4) {
            if (crane_rk4_propagate(&p->npar, na, p->A, x, u, tau, p->rk4_n, p->nsamp, xs, &req, S) != CRANE_OK)
                ok = 0;
        } else if (crane_sim_propagate(p->sim, x, u, NULL, tau, p->nsamp, xs, &req, S, INFINITY, NULL) != CRANE_OK) {
            ok = 0;
        }
    }
    if (ok) {
        walker w = {p, jv ? 1 : 2, 0, 0, z, g, jv, 0, 0, 0, 1.0};
        walk(&w);
        for (int i = 0; i < p->ncon && ok; i++)
            if (!isfinite(g[i]))
                ok = 0;
        for (int i = 0; jv && i < p->nnz && ok; i++)
            if (!isfinite(jv[i]))
                ok = 0;
    }
    return ok;
}

/* compute_rows at z into the cache; jac 0: the rows' values only */
static int compute_at(plan *p, const double *z, int jac)
{
    double t0 = rtg_now_s();
    int ok = compute_rows(p, z, p->gc, jac ? p->jc : NULL);
    memcpy(p->zc, z, sizeof(double) * (size_t)p->n);
    p->cvalid = 1;
    p->jvalid = jac;
    p->cok = ok;
    p->n_rows++;
    p->n_jac += jac;
    p->sim_s += rtg_now_s() - t0;
    return ok;
}
static int compute(plan *p, const double *z) { return compute_at(p, z, 1); }

/* called from Ipopt (lock held): release the lock around the integration.
 * jac 0: the rows' values only. Ipopt asks the constraints at every
 * line-search trial point and the Jacobian only at the accepted one; the
 * stack moves' trial points were 8 for each accepted on y00622 of the
 * 1000-move yard (945 evaluations, 120 Jacobians): their sensitivities
 * are not computed (issue 13) */
static int ensure_at(plan *p, const double *z, int jac)
{
    if (p->cvalid && (p->jvalid || !jac) && !memcmp(z, p->zc, sizeof(double) * (size_t)p->n))
        return p->cok;
    pthread_mutex_unlock(&ipopt_lock);
    int ok = compute_at(p, z, jac);
    pthread_mutex_lock(&ipopt_lock);
    return ok;
}
static int ensure(plan *p, const double *z) { return ensure_at(p, z, 1); }

/* the objective's weight of a squared control step (objective) */
static double smooth_weight(const plan *p)
{
    return (plan_is_3d(&p->s) && p->s.nstack == 0 ? p->s.smooth_3d : p->s.smooth) / p->N / TIME_SCALE;
}

static double objective(const plan *p, const double *z, double *grad)
{
    const int N = p->N;
    /* in units of sT (so the dual tolerances are relative to T), i.e.
     * (T / T_rigid + smoothing) / TIME_SCALE */
    double f = z[0] * p->sT / p->Tref / TIME_SCALE;
    if (grad) {
        memset(grad, 0, sizeof(double) * (size_t)p->n);
        grad[0] = p->sT / p->Tref / TIME_SCALE;
    }
    /* 3D moves without stacks: their own weight (smooth_3d, 0 by default:
     * with four or five controls the smoothing term slowed L-BFGS down, e.g.
     * 342 against 20 iterations for the 30 m gantry move of
     * cases/moves3d.csv); over stacks it helps (plan_stack.ini with
     * target_y = 3 m: 315 iterations with it, 2171 without) */
    double wgt = smooth_weight(p);
    if (wgt > 0)
        for (int c = 0; c < p->nu; c++)
            for (int k = 1; k < N; k++) {
                int j1 = iu(p, k, c), j0 = iu(p, k - 1, c);
                double d = z[j1] - z[j0];
                f += wgt * d * d;
                if (grad) {
                    grad[j1] += 2 * wgt * d;
                    grad[j0] -= 2 * wgt * d;
                }
            }
    return f;
}

/* ------------------------------------------------------------------ */
/* The Lagrangian's Hessian (planar moves over stacks, stack_hessian = exact) */
/* ------------------------------------------------------------------ */
/* Every row of segment k depends on T, u_k and s_k only, and on s_{k+1}
 * linearly (the defect's -s_{k+1}); the jerk rows are linear; the
 * objective is T plus a constant quadratic in u_k - u_{k-1}. So the
 * Hessian of L = obj_factor f + lambda^T g is block-arrow: the T row and
 * column, a dense block over segment k's (s_k, u_k) (contiguous in z; segment
 * 0: u_0 only), and the smoothing's band between u_{k-1} and u_k. Its
 * constraint part is a forward difference of G(z) = J(z)^T lambda, the
 * exact gradient of the discrete (RK4) rows, computed per segment by the
 * adjoint of its RK4 map (crane_rk4_adjoint: one reverse sweep instead of
 * the forward sensitivities' na + nu + 1 columns; eval_h 1383 -> 897 M
 * instructions on the yard's y00044): one perturbation of T, then one per
 * local variable l of a block, every segment's l at once (the segments'
 * gradients do not share variables: G's entries of block k change only
 * with block k's variables), 2 + na + nu gradients in all; each block
 * symmetrised. The T column is G's change under T's perturbation.
 * Ipopt then factors the true KKT matrix, no low-rank update (the yard's
 * 69 stack moves: about half the iterations of SR1; the problem is not
 * convex, and the moves end in other local optima as often shorter as
 * longer: README). */
#define HESS_STEP 1e-7 /* forward-difference step, relative to max(1, |z_j|) (scaled variables): its
                        * truncation error, 1e-3 relative on the largest curvatures of the yard's
                        * y00044 (1e-8: 1e-4), does not slow Newton's iteration down */

static int use_hessian(const plan *p)
{
    return p->s.stack_hessian == PLAN_HESS_EXACT && p->nst > 0 && !plan_is_3d(&p->s) && !stack_agg(p) &&
           !stack_smin(p) &&
           p->s.integrator == PLAN_INTEGRATOR_RK4;
}

/* column of local variable l of segment k's block (l < na: s_k[l], else
 * u_k[l - na]), -1 where segment 0 has none (s_0 is fixed) */
static int hblk_col(const plan *p, int k, int l)
{
    if (k == 0)
        return l >= p->na ? iu(p, 0, l - p->na) : -1;
    return is_(p, k, 0) + l;
}

/* the entries in order: mode 0 counts them (and records the structure when
 * p->hrow is set), mode 1 writes the values from hT, hD and the objective */
static int hess_walk(plan *p, int mode, double obj_factor, double *val)
{
    const int N = p->N, na = p->na, nu = p->nu, nb = na + nu;
    int e = 0;
#define HPUT(r, c, v)                         \
    do {                                      \
        if (mode == 0 && p->hrow) {           \
            p->hrow[e] = (r);                 \
            p->hcol[e] = (c);                 \
        } else if (mode == 1) {               \
            val[e] = (v);                     \
        }                                     \
        e++;                                  \
    } while (0)
    const int nvar = is_(p, N, 0); /* s_N enters linearly: no entries */
    for (int j = 0; j < nvar; j++)
        HPUT(j, 0, mode == 1 ? p->hT[j] : 0.0);
    double wgt = smooth_weight(p);
    for (int k = 0; k < N; k++) {
        const double *D = mode == 1 ? p->hD + (size_t)k * nb * nb : NULL;
        for (int l = 0; l < nb; l++) {
            int cl = hblk_col(p, k, l);
            if (cl < 0)
                continue;
            for (int i = l; i < nb; i++) {
                double v = 0.0;
                if (mode == 1) {
                    v = 0.5 * (D[i * nb + l] + D[l * nb + i]);
                    if (i == l && l >= na && wgt > 0) /* u_k's squared steps: to u_{k-1} and u_{k+1} */
                        v += obj_factor * 2.0 * wgt * ((k >= 1) + (k + 1 < N));
                }
                HPUT(hblk_col(p, k, i), cl, v);
            }
        }
        if (k >= 1 && wgt > 0)
            for (int c = 0; c < nu; c++)
                HPUT(iu(p, k, c), iu(p, k - 1, c), -obj_factor * 2.0 * wgt);
    }
#undef HPUT
    return e;
}

/* lay the Hessian out (build, when use_hessian) */
static int hess_layout(plan *p)
{
    const int nb = p->na + p->nu;
    p->hess = 1;
    p->hnnz = hess_walk(p, 0, 0.0, NULL);
    p->hrow = rtg_malloc(sizeof(int) * (size_t)p->hnnz);
    p->hcol = rtg_malloc(sizeof(int) * (size_t)p->hnnz);
    p->hz = rtg_malloc(sizeof(double) * (size_t)p->n);
    p->hG0 = rtg_malloc(sizeof(double) * (size_t)p->n);
    p->hG1 = rtg_malloc(sizeof(double) * (size_t)p->n);
    p->hT = rtg_malloc(sizeof(double) * (size_t)p->n);
    p->hD = rtg_calloc((size_t)p->N * nb * nb, sizeof(double));
    p->hrow0 = rtg_malloc(sizeof(int) * (size_t)p->N);
    if (!p->hrow || !p->hcol || !p->hz || !p->hG0 || !p->hG1 || !p->hT || !p->hD || !p->hrow0)
        return 0;
    hess_walk(p, 0, 0.0, NULL);
    for (int r = p->ncon - 1; r >= 0; r--)
        if (p->rinfo[3 * r] != ROW_JERK)
            p->hrow0[p->rinfo[3 * r + 1]] = r;
    return 1;
}

/* G = J^T lambda from Jacobian values jv */
static void lag_grad(const plan *p, const double *jv, const double *lam, double *G)
{
    memset(G, 0, sizeof(double) * (size_t)p->n);
    for (int e = 0; e < p->nnz; e++)
        G[p->jcol[e]] += jv[e] * lam[p->irow[e]];
}

/* segment k's Lagrangian sum_i lambda_i g_i over its rows: the weights of
 * its samples for crane_rk4_adjoint (stack rows at every sample, the
 * defects at the last), collecting the stack rows' direct tau terms */
typedef struct seg_lag {
    plan *p;
    int k;
    const double *lam;
    double tau;
    double dtau;            /* direct d/dtau of the stack rows' relief, lambda-weighted */
} seg_lag;

static void seg_weights(void *user, int j, const double x[CRANE_NX], double w[CRANE_NX])
{
    seg_lag *L = user;
    plan *p = L->p;
    const int na = p->na, r0 = p->hrow0[L->k];
    int nr = 0;
    for (int c = 0; c < p->nu; c++)
        nr += has_range(p->cu[c]) ? 2 : 0;
    if (p->nst > 0) {
        double ps[3], vs[3], dps[3 * CRANE_NX], dvs[3 * CRANE_NX];
        crane_spreader(&p->s.params, x, ps, vs, NULL);
        crane_spreader_jac(&p->s.params, x, dps, dvs);
        const double kap = plan_is_3d(&p->s) ? 0.0 : EDGE_STEPS, dts = L->tau / p->nsamp;
        for (int st = 0; st < p->nst; st++) {
            double lam = L->lam[r0 + na + nr + j * p->nst + st], gx[CRANE_NX], dlt;
            if (lam == 0.0)
                continue;
            stack_row(p, &p->st[st], 1, ps, vs, dps, dvs, kap, dts, gx, &dlt);
            for (int i = 0; i < CRANE_NX; i++)
                w[i] += lam * gx[i];
            L->dtau -= lam * dlt;
        }
    }
    if (j == p->nsamp - 1)
        for (int a = 0; a < na; a++)
            w[p->A[a]] += L->lam[r0 + a] / p->sc[is_(p, L->k + 1, a)];
}

/* G = the gradient of lambda^T g over T and every segment's block (the
 * entries that depend on z nonlinearly; the defects' -s_{k+1} and the jerk
 * rows are left out), by the adjoint of each segment's RK4 map and the
 * range rows in closed form (walk). 0 if an evaluation failed. */
static int hess_grad(plan *p, const double *z, const double *lam, double *G)
{
    const int N = p->N, na = p->na, nu = p->nu;
    memset(G, 0, sizeof(double) * (size_t)p->n);
    double tau = z[0] * p->sc[0] / N;
    if (!(isfinite(tau) && tau > 0))
        return 0;
    size_t need = crane_rk4_adjoint_work(na, nu, p->rk4_n, p->nsamp);
    if (need > p->hwork_n) {
        double *wk = rtg_realloc(p->hwork, sizeof(double) * need);
        if (!wk)
            return 0;
        p->hwork = wk;
        p->hwork_n = need;
    }
    const double sT = p->sT;
    for (int k = 0; k < N; k++) {
        double x[CRANE_NX], u[CRANE_NU], gx0[CRANE_NX], gu[CRANE_NU], gtau = 0;
        full_state(p, z, k, x);
        seg_input(p, z, k, u);
        seg_lag L = {p, k, lam, tau, 0.0};
        if (crane_rk4_adjoint(&p->npar, na, p->A, x, u, tau, p->rk4_n, p->nsamp, p->seg_x, seg_weights, &L, nu, p->cu,
                              gx0, gu, &gtau, p->hwork) != CRANE_OK)
            return 0;
        G[0] += (gtau + L.dtau) * sT / N;
        for (int c = 0; c < nu; c++)
            G[iu(p, k, c)] = gu[c] * p->sc[iu(p, k, c)];
        if (k >= 1)
            for (int b = 0; b < na; b++)
                G[is_(p, k, b)] = gx0[b] * p->sc[is_(p, k, b)];
        /* the range rows (walk): p0 + side tau/2 phi(side v0), scaled by sp */
        int r = p->hrow0[k] + na;
        for (int c = 0; c < nu; c++) {
            int q = p->cu[c], ap = p->apos[q], av = p->apos[CRANE_RATE(q)];
            if (!has_range(q))
                continue;
            double sp = p->sc[is_(p, k + 1, ap)], eps = 1e-3 * p->s.limits.vel[q];
            double v0 = k == 0 ? p->s.x0[p->A[av]] : z[is_(p, k, av)] * p->sc[is_(p, k, av)];
            int rest = (k == 0 && p->s.x0[CRANE_RATE(q)] == 0.0) || k == N - 1;
            for (int side = -1; side <= 1; side += 2, r++) {
                double vv = side * v0, rt = sqrt(vv * vv + eps * eps);
                double phi = rest ? 0.0 : 0.5 * (vv + rt), dphi = rest ? 0.0 : 0.5 * (1.0 + vv / rt);
                G[0] += lam[r] * side * 0.5 * phi / N * sT / sp;
                if (k >= 1) {
                    G[is_(p, k, ap)] += lam[r] * p->sc[is_(p, k, ap)] / sp;
                    G[is_(p, k, av)] += lam[r] * 0.5 * tau * dphi * p->sc[is_(p, k, av)] / sp;
                }
            }
        }
    }
    return 1;
}

/* the constraint part of the Hessian at z into hT and hD; no lock held.
 * 0 if an evaluation failed. */
static int hess_fd(plan *p, const double *z, const double *lam)
{
    const int n = p->n, N = p->N, nb = p->na + p->nu;
    if (!hess_grad(p, z, lam, p->hG0))
        return 0;
    /* T (a step that leaves the model's domain: the other way) */
    double h0 = 0.0;
    for (int sg = 1; sg >= -1; sg -= 2) {
        memcpy(p->hz, z, sizeof(double) * (size_t)n);
        p->hz[0] = z[0] + sg * HESS_STEP * fmax(1.0, fabs(z[0]));
        h0 = p->hz[0] - z[0];
        if (hess_grad(p, p->hz, lam, p->hG1))
            break;
        if (sg < 0)
            return 0;
    }
    for (int j = 0; j < n; j++)
        p->hT[j] = (p->hG1[j] - p->hG0[j]) / h0;
    /* the blocks, local variable l of every segment at once */
    for (int l = 0; l < nb; l++) {
        for (int sg = 1; sg >= -1; sg -= 2) {
            memcpy(p->hz, z, sizeof(double) * (size_t)n);
            for (int k = 0; k < N; k++) {
                int c = hblk_col(p, k, l);
                if (c >= 0)
                    p->hz[c] = z[c] + sg * HESS_STEP * fmax(1.0, fabs(z[c]));
            }
            if (hess_grad(p, p->hz, lam, p->hG1))
                break;
            if (sg < 0)
                return 0;
        }
        for (int k = 0; k < N; k++) {
            int c = hblk_col(p, k, l);
            if (c < 0)
                continue;
            double h = p->hz[c] - z[c], *D = p->hD + (size_t)k * nb * nb;
            for (int i = 0; i < nb; i++) {
                int ci = hblk_col(p, k, i);
                D[i * nb + l] = ci >= 0 ? (p->hG1[ci] - p->hG0[ci]) / h : 0.0;
            }
        }
    }
    return 1;
}

/* called from Ipopt (lock held) */
static Bool cb_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda, Bool new_lambda,
                 Index nele, Index *iRow, Index *jCol, Number *values, UserDataPtr ud)
{
    (void)n; (void)new_x; (void)m; (void)new_lambda;
    plan *p = ud;
    if (!p->hess || nele != p->hnnz)
        return FALSE;
    if (!values) {
        memcpy(iRow, p->hrow, sizeof(int) * (size_t)nele);
        memcpy(jCol, p->hcol, sizeof(int) * (size_t)nele);
        return TRUE;
    }
    pthread_mutex_unlock(&ipopt_lock);
    double t0 = rtg_now_s();
    int ok = hess_fd(p, x, lambda);
    p->sim_s += rtg_now_s() - t0;
    pthread_mutex_lock(&ipopt_lock);
    if (!ok)
        return FALSE;
    hess_walk(p, 1, obj_factor, values);
    return TRUE;
}

static Bool cb_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr ud)
{
    (void)n; (void)new_x;
    *obj = objective(ud, x, NULL);
    return TRUE;
}

static Bool cb_grad_f(Index n, Number *x, Bool new_x, Number *grad, UserDataPtr ud)
{
    (void)n; (void)new_x;
    objective(ud, x, grad);
    return TRUE;
}

static Bool cb_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr ud)
{
    (void)n; (void)new_x;
    plan *p = ud;
    /* the first trial point of a line search is most often accepted:
     * with its Jacobian; a backtracking or second-order-correction trial
     * without (ensure_at) */
    int jac = p->trial_full;
    p->trial_full = 0;
    if (!ensure_at(p, x, jac))
        return FALSE;
    memcpy(g, p->gc, sizeof(double) * (size_t)m);
    return TRUE;
}

static Bool cb_jac(Index n, Number *x, Bool new_x, Index m, Index nele, Index *iRow, Index *jCol,
                   Number *values, UserDataPtr ud)
{
    (void)n; (void)new_x; (void)m;
    plan *p = ud;
    if (!values) {
        memcpy(iRow, p->irow, sizeof(int) * (size_t)nele);
        memcpy(jCol, p->jcol, sizeof(int) * (size_t)nele);
        return TRUE;
    }
    if (!ensure(p, x))
        return FALSE;
    memcpy(values, p->jc, sizeof(double) * (size_t)nele);
    return TRUE;
}

static Bool cb_no_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda, Bool new_lambda,
                    Index nele, Index *iRow, Index *jCol, Number *values, UserDataPtr ud)
{
    (void)n; (void)x; (void)new_x; (void)obj_factor; (void)m; (void)lambda; (void)new_lambda;
    (void)nele; (void)iRow; (void)jCol; (void)values; (void)ud;
    return FALSE; /* limited-memory Hessian only (phase 1) */
}

static Bool cb_iter(Index alg_mod, Index iter, Number obj, Number inf_pr, Number inf_du, Number mu, Number d_norm,
                    Number reg, Number alpha_du, Number alpha_pr, Index ls, UserDataPtr ud)
{
    (void)alg_mod; (void)obj; (void)inf_pr; (void)inf_du; (void)mu; (void)d_norm; (void)reg;
    (void)alpha_du; (void)alpha_pr; (void)ls;
    ((plan *)ud)->iters = iter;
    ((plan *)ud)->trial_full = 1;
    return TRUE;
}

/* ------------------------------------------------------------------ */
/* Initial guess                                                       */
/* ------------------------------------------------------------------ */
/* integral over [t0, t1] of a rest-to-rest trapezoid profile moving d in
 * [ts, ts + dur] at acceleration magnitude a (the fastest that fits; the
 * duration must be at least the bang-coast-bang minimum) */
static double overlap(double a0, double a1, double b0, double b1)
{
    double lo = a0 > b0 ? a0 : b0, hi = a1 < b1 ? a1 : b1;
    return hi > lo ? hi - lo : 0.0;
}

static double trap_int(double d, double a, double ts, double dur, double t0, double t1)
{
    if (d == 0.0 || dur <= 0)
        return 0.0;
    double D = fabs(d), disc = dur * dur - 4.0 * D / a;
    if (disc < 0)
        disc = 0;
    double ta = 0.5 * (dur - sqrt(disc));
    double sg = d > 0 ? 1.0 : -1.0;
    return sg * a * (overlap(t0, t1, ts, ts + ta) - overlap(t0, t1, ts + dur - ta, ts + dur));
}

/* as trap_int from the start speed v0 (a re-plan's moving gantry), ending
 * at rest at ts + dur: moving towards the target with room to brake, it
 * coasts at v0 and brakes at a to stop on it (if that ends in time); else
 * it brakes to rest at once and moves the rest of d as a trapezoid in the
 * time left. v0 = 0: trap_int (bit for bit). A guess only. */
static double move_int(double d, double v0, double a, double ts, double dur, double t0, double t1)
{
    if (v0 == 0.0)
        return trap_int(d, a, ts, dur, t0, t1);
    double te = ts + dur, tb = fabs(v0) / a, db = 0.5 * v0 * tb, sg = v0 > 0 ? 1.0 : -1.0;
    if (d * sg > 0 && fabs(d) >= fabs(db)) {
        double tc = (d - db) / v0;
        if (tc + tb <= te)
            return -sg * a * overlap(t0, t1, tc, tc + tb);
    }
    return -sg * a * overlap(t0, t1, 0.0, tb) + trap_int(d - db, a, tb, te - tb, t0, t1);
}

/* 1 when stack k lies off the move's band across the beam (global Y from
 * the spreader's start to target_y, widened by the footprint): a stack of
 * another bay */
static int off_path_y(const plan_spec *s, const plan_stack *k)
{
    double ps[3];
    crane_spreader(&s->params, s->x0, ps, NULL, NULL);
    double y1 = isfinite(s->target_y) ? s->target_y : ps[1], hy = foot_hy(s);
    return k->y_to + hy < fmin(ps[1], y1) || k->y_from - hy > fmax(ps[1], y1);
}

/* the lowest cable the stacks on the way allow (l_req), or +inf */
static double stack_cable(const plan *p)
{
    const plan_spec *s = &p->s;
    double xs0 = s->x0[CRANE_X_V] + s->x0[CRANE_X_T], xs1 = s->target;
    double lo = fmin(xs0, xs1), hi = fmax(xs0, xs1), req = INFINITY;
    for (int i = 0; i < s->nstack; i++) {
        const plan_stack *k = &s->stacks[i];
        double hw = foot_hw(s);
        if (k->x_to + hw < lo || k->x_from - hw > hi || off_path_y(s, k))
            continue;
        double l = s->params.z_T - s->container_height - k->height - s->stack_margin;
        if (l < req)
            req = l;
    }
    return req;
}

/* ---- the skyline guess (planar moves over stacks) ----
 * A rigid profile that clears the stacks with room to spare, swing ignored
 * but covered: the hoist takes the load up at its limits from l0 to lu (the
 * lowest cable the stacks on the way allow, less SKY_DZ; or l0 when the load
 * starts higher), holds, and lowers to l1 at its limits to end at T; the
 * trolley runs one rest-to-rest trapezoid (acceleration limit, duration tx
 * >= its bang-coast-bang minimum) starting at ts. The shortest T for which
 * some (ts, tx) keeps the load's underside SKY_DZ + stack_margin over every
 * stack the footprint, widened by the swing bound 2 a_T l / g, overlaps
 * (the trolley at its end points excepted: the start and the target are
 * checked by precheck) is searched by bisection, (ts, tx) on a grid. The
 * sequential profile (up, cross at lu, lower) always clears, so the search
 * has a feasible upper end. With [plan] stack_strategy = skyline (the
 * default) this is the cold guess of a planar move over stacks, from rest,
 * instead of the plain move's profile (issues 13, 17). On the 69 stack moves
 * of gen_yard.py 1000 (cases/yard/bench_stacks.py): 68 optimal against 60
 * (the plain guess's 9 failures were iteration limits in every attempt; the
 * skyline's one, y00905, too), 129 s of CPU against 275 s. The NLP is not
 * convex, and either start can lead to the better local optimum: against
 * the plain guess's plans 10 came out more than 0.1 % shorter (down to 0.78
 * of it; y00044 22.60 s, T_rigid, against 25.46 s) and 8 longer (up to 1.08;
 * y00662 24.80 s against 22.91 s), the median ratio 1.000. */
#define SKY_DZ 0.2      /* m of vertical room of the guess over the margin (0.05: no better on the
                         * yard's moves, where the guess's T fell by 1-2 s and the optimum it led to
                         * did not) */
#define SKY_NT 160      /* time samples of the check */
#define SKY_NS 24       /* trolley start times tried */
#define SKY_NX 8        /* trolley durations tried */

/* position of a rest-to-rest trapezoid moving d in dur at acceleration a
 * (as trap_int), at time tau after its start */
static double trap_pos(double d, double a, double dur, double tau)
{
    if (d == 0.0 || dur <= 0)
        return 0.0;
    if (tau <= 0)
        return 0.0;
    if (tau >= dur)
        return d;
    double D = fabs(d), disc = dur * dur - 4.0 * D / a;
    if (disc < 0)
        disc = 0;
    double ta = 0.5 * (dur - sqrt(disc)), x;
    if (tau < ta)
        x = 0.5 * a * tau * tau;
    else if (tau <= dur - ta)
        x = 0.5 * a * ta * ta + a * ta * (tau - ta);
    else
        x = D - 0.5 * a * (dur - tau) * (dur - tau);
    return d > 0 ? x : -x;
}

/* 1 if the skyline profile with these times clears every stack */
static int sky_clears(const plan *p, double T, double ts, double tx, double lu, double tu, double td)
{
    const plan_spec *s = &p->s;
    const crane_limits *L = &s->limits;
    double xs0 = s->x0[CRANE_X_V] + s->x0[CRANE_X_T], dx = s->target - xs0;
    double l0 = s->x0[CRANE_L], aT = L->acc[CRANE_X_T], aL = L->acc[CRANE_L], hw = foot_hw(s);
    double g = s->params.g > 0 ? s->params.g : 9.81, zc = s->params.z_T - s->container_height;
    double lo = fmin(xs0, s->target), hi = fmax(xs0, s->target);
    for (int i = 1; i < SKY_NT; i++) {
        double t = T * i / SKY_NT;
        if (t <= ts || t >= ts + tx)
            continue; /* the trolley at rest at its start or end */
        double x = xs0 + trap_pos(dx, aT, tx, t - ts);
        double l = t < tu ? l0 + trap_pos(lu - l0, aL, tu, t)
                 : t > T - td ? lu + trap_pos(s->l1 - lu, aL, td, t - (T - td)) : lu;
        double dl = 2.0 * aT / g * l, z = zc - l;
        for (int k = 0; k < s->nstack; k++) {
            const plan_stack *st = &s->stacks[k];
            if (st->x_to + hw < lo || st->x_from - hw > hi || off_path_y(s, st))
                continue; /* as stack_cable: not on the way */
            if (x > st->x_from - hw - dl && x < st->x_to + hw + dl && z < st->height + s->stack_margin + SKY_DZ - 1e-6)
                return 0;
        }
    }
    return 1;
}

/* 3D (issue 17): the axes the skyline guess moves besides the trolley, every driven gantry
 * axis, each a rest-to-rest trapezoid at its acceleration limit over the trolley's [ts, ts + tx]
 * (a straight path in the plane when the yaw is still) */
static int sky_gantry(const plan_spec *s, int g)
{
    return plan_is_3d(s) && g >= CRANE_X_V && g <= CRANE_THETA_V && plan_drives(s, g);
}

/* as sky_clears on the 3D model: the load's rigid position (swing zero) from crane_spreader, every
 * stack of the block checked on the footprint (foot_hw along X, foot_hy along Y), each widened by
 * the swing bound 2 a l / g of the axis that moves the load that way */
static int sky_clears3(const plan *p, double T, double ts, double tx, double lu, double tu, double td)
{
    const plan_spec *s = &p->s;
    const crane_limits *L = &s->limits;
    double l0 = s->x0[CRANE_L], aL = L->acc[CRANE_L], hw = foot_hw(s), hy = foot_hy(s);
    double g = s->params.g > 0 ? s->params.g : 9.81, ax = L->acc[CRANE_X_T], ay = 0.0;
    if (sky_gantry(s, CRANE_X_V))
        ax = fmax(ax, L->acc[CRANE_X_V]);
    if (sky_gantry(s, CRANE_Y_V))
        ay = L->acc[CRANE_Y_V];
    double x[CRANE_NX];
    for (int i = 1; i < SKY_NT; i++) {
        double t = T * i / SKY_NT;
        if (t <= ts || t >= ts + tx)
            continue; /* the trolley and the gantry at rest at their start or end */
        memcpy(x, s->x0, sizeof x);
        for (int i2 = CRANE_NU; i2 < CRANE_NX; i2++)
            x[i2] = 0.0; /* rates and swing */
        x[CRANE_X_T] = s->x0[CRANE_X_T] + trap_pos(s->x_T1 - s->x0[CRANE_X_T], L->acc[CRANE_X_T], tx, t - ts);
        for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++)
            if (sky_gantry(s, q))
                x[q] = s->x0[q] + trap_pos(plan_end_of(s, q) - s->x0[q], L->acc[q], tx, t - ts);
        double l = t < tu ? l0 + trap_pos(lu - l0, aL, tu, t)
                 : t > T - td ? lu + trap_pos(s->l1 - lu, aL, td, t - (T - td)) : lu;
        x[CRANE_L] = l;
        double ps[3];
        crane_spreader(&s->params, x, ps, NULL, NULL);
        double dx = 2.0 * ax / g * l, dy = 2.0 * ay / g * l, z = ps[2] - s->container_height;
        for (int k = 0; k < p->nst; k++) {
            const plan_stack *st = &p->st[k];
            if (ps[0] > st->x_from - hw - dx && ps[0] < st->x_to + hw + dx && ps[1] > st->y_from - hy - dy &&
                ps[1] < st->y_to + hy + dy && z < st->height + s->stack_margin + SKY_DZ - 1e-6)
                return 0;
        }
    }
    return 1;
}

/* the skyline profile into p->sky_*; returns 1 when found */
static int sky_profile(plan *p)
{
    const plan_spec *s = &p->s;
    const crane_limits *L = &s->limits;
    double lreq = stack_cable(p) - SKY_DZ, l0 = s->x0[CRANE_L];
    if (!(isfinite(lreq)) || lreq < L->cable_min)
        return 0;
    double lu = fmin(l0, lreq), aL = L->acc[CRANE_L], vL = L->vel[CRANE_L];
    double aT = L->acc[CRANE_X_T], vT = L->vel[CRANE_X_T];
    double dx = s->x_T1 - s->x0[CRANE_X_T];
    double tu = plan_bcb_time(lu - l0, aL, vL), td = plan_bcb_time(s->l1 - lu, aL, vL);
    double tx0 = plan_bcb_time(dx, aT, vT);
    const int d3 = plan_is_3d(s);
    int (*clears)(const plan *, double, double, double, double, double, double) = d3 ? sky_clears3 : sky_clears;
    for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++) /* 3D: the slowest horizontal axis */
        if (sky_gantry(s, q))
            tx0 = fmax(tx0, plan_bcb_time(plan_end_of(s, q) - s->x0[q], L->acc[q], L->vel[q]));
    /* sequential: always clears */
    double Thi = tu + tx0 + td, Tlo = fmax(p->T_rigid, fmax(tu + td, tx0));
    double best_ts = tu, best_tx = tx0;
    if (!clears(p, Thi, tu, tx0, lu, tu, td))
        return 0;
    while (Thi - Tlo > 0.02) {
        double T = 0.5 * (Tlo + Thi);
        int found = 0;
        double fts = 0, ftx = 0;
        for (int ix = 0; ix < SKY_NX && !found; ix++) {
            double tx = tx0 + (T - tx0) * ix / SKY_NX;
            for (int is = 0; is <= SKY_NS && !found; is++) {
                double ts = (T - tx) * is / SKY_NS;
                if (clears(p, T, ts, tx, lu, tu, td)) {
                    found = 1;
                    fts = ts;
                    ftx = tx;
                }
            }
        }
        if (found) {
            Thi = T;
            best_ts = fts;
            best_tx = ftx;
        } else {
            Tlo = T;
        }
    }
    p->sky_T = Thi;
    p->sky_ts = best_ts;
    p->sky_tx = best_tx;
    p->sky_lu = lu;
    p->sky_tu = tu;
    p->sky_td = td;
    return 1;
}

/* integral of the other plan's control q over its time [s0, s1] */
static double warm_int(const plan *p, int q, double s0, double s1)
{
    double to = p->warm_Tf / p->warm_N, v = 0.0;
    if (!(s1 > s0))
        return 0.0;
    for (int j = 0; j < p->warm_N; j++)
        v += overlap(s0, s1, j * to, (j + 1) * to) * p->warm_u[j * CRANE_NU + q];
    return v;
}

/* the centre (the other plan's time) of the longest run of its segments
 * where axis q coasts (|u| <= 1e-3 of its limit), its length in *len; -1 if none */
static double warm_coast(const plan *p, int q, double *len)
{
    double to = p->warm_Tf / p->warm_N, best = 0.0, c = -1.0, lim = 1e-3 * p->s.limits.acc[q];
    for (int j = 0; j < p->warm_N;) {
        if (!(fabs(p->warm_u[j * CRANE_NU + q]) <= lim)) {
            j++;
            continue;
        }
        int j0 = j;
        while (j < p->warm_N && fabs(p->warm_u[j * CRANE_NU + q]) <= lim)
            j++;
        if ((j - j0) * to > best && j0 > 0 && j < p->warm_N) {
            best = (j - j0) * to;
            c = 0.5 * (j0 + j) * to;
        }
    }
    *len = best;
    return c;
}

/* The other plan's controls on segment k of this one (segment averages,
 * by input index). From a plan of another duration, both from rest: on
 * each axis that coasts (a run of segments at zero acceleration inside its
 * profile) the coast is lengthened, or shortened at its centre, by the
 * difference of the durations, the acceleration phases kept in time (a
 * longer trolley move is the same move with a longer coast; the swing the
 * phases excite and cancel keeps its timing); an axis without a coast, or
 * with a coast shorter than the cut, is stretched in time, as are all
 * axes when a plan starts moving (a re-plan in closed loop) or the durations
 * agree (the neighbour of a hoist-limited move). Trolley-limited moves of
 * ch7.ini (D0 = 11.5..17 m) warm from 0.5 m away: 15.8 -> 12.4 iterations
 * (D0 = 2..17 m: 8.0 -> 6.7, T as cold to 1e-5). */
static void warm_acc(const plan *p, int k, double acc[CRANE_NU])
{
    const int N = p->N;
    for (int i = 0; i < CRANE_NU; i++)
        acc[i] = 0.0;
    double T0 = p->warm_T, dT = T0 - p->warm_Tf, t0 = k * T0 / N, t1 = (k + 1) * T0 / N;
    if (p->warm_rest && !p->s.before_warm && fabs(dT) > 1e-9 * T0) {
        for (int c = 0; c < p->nu; c++) {
            int q = p->cu[c];
            double len, cc = warm_coast(p, q, &len);
            if (cc >= 0 && (dT > 0 || len >= -dT)) {
                /* the coast lengthened (dT > 0) or shortened at its centre */
                double a = dT > 0 ? cc : cc + 0.5 * dT, b = a + (dT > 0 ? dT : 0.0);
                double v = warm_int(p, q, t0, fmin(t1, a)) + warm_int(p, q, fmax(t0, b) - dT, t1 - dT);
                acc[q] = v / (t1 - t0);
                continue;
            }
            /* else stretched in time */
            acc[q] = warm_int(p, q, (double)k / N * p->warm_Tf, (double)(k + 1) / N * p->warm_Tf) / (p->warm_Tf / N);
        }
        return;
    }
    for (int j = 0; j < p->warm_N; j++) {
        double o = overlap((double)k / N, (double)(k + 1) / N, (double)j / p->warm_N, (double)(j + 1) / p->warm_N);
        for (int c = 0; c < p->nu; c++)
            acc[p->cu[c]] += o * p->warm_u[j * CRANE_NU + p->cu[c]];
    }
    for (int i = 0; i < CRANE_NU; i++)
        acc[i] *= N;
}

/* Warm start from a neighbouring move: the factor on each motored axis's
 * acceleration profile (by input index) that makes it travel this move's
 * distance in T0. A motored coordinate is a double integrator, so from
 * rest a profile that ends at rest still ends at rest scaled, and lands
 * exactly; the swing it excites scales with it to first order (the end
 * swing stays near zero). 1 where the axis does not start at rest, the
 * profile does not end at rest, either distance is zero, or the factor is
 * outside [0.5, 2] (then the neighbour is not near). */
static void warm_scale(const plan *p, double T0, double f[CRANE_NU])
{
    const plan_spec *s = &p->s;
    const int N = p->N;
    double tau = T0 / N, disp[CRANE_NU] = {0, 0, 0, 0, 0}, vend[CRANE_NU] = {0, 0, 0, 0, 0};
    double amax[CRANE_NU] = {0, 0, 0, 0, 0}, vmax[CRANE_NU] = {0, 0, 0, 0, 0};
    for (int k = 0; k < N; k++) {
        double acc[CRANE_NU];
        warm_acc(p, k, acc);
        for (int c = 0; c < p->nu; c++) {
            int q = p->cu[c];
            disp[q] += acc[q] * tau * tau * (N - k - 0.5);
            vend[q] += acc[q] * tau;
            amax[q] = fmax(amax[q], fabs(acc[q]));
            vmax[q] = fmax(vmax[q], fabs(vend[q]));
        }
    }
    for (int i = 0; i < CRANE_NU; i++)
        f[i] = 1.0;
    for (int c = 0; c < p->nu; c++) {
        int q = p->cu[c];
        double D = plan_end_of(s, q) - s->x0[q], k = D / disp[q];
        /* a profile at its acceleration or velocity limit is scaled up only
         * as far as the limit (the rest is the coast's, warm_acc: scaled
         * past its limits, the guess stalled warm starts of the yard) */
        double kmax = fmin(amax[q] > 0 ? s->limits.acc[q] / amax[q] : INFINITY,
                           vmax[q] > 0 ? s->limits.vel[q] * (1.0 - VEL_MARGIN) / vmax[q] : INFINITY);
        if (k > kmax)
            k = fmax(1.0, kmax);
        if (s->x0[CRANE_RATE(q)] == 0.0 && fabs(vend[q]) <= 1e-6 * s->limits.vel[q] && D != 0.0 && k >= 0.5 &&
            k <= 2.0)
            f[q] = k;
    }
}

static void guess_controls(plan *p, double *z)
{
    const plan_spec *s = &p->s;
    const int N = p->N;
    const crane_limits *L = &s->limits;
    double dx = s->x_T1 - s->x0[CRANE_X_T], l0 = s->x0[CRANE_L], l1 = s->l1;
    double aT = L->acc[CRANE_X_T], vT = L->vel[CRANE_X_T], aL = L->acc[CRANE_L], vL = L->vel[CRANE_L];
    double lreq = stack_cable(p) - 0.2;
    int up = lreq < fmax(l0, l1) && lreq >= L->cable_min;
    if (p->guess_high && s->nstack > 0) {
        /* the retry over stacks: right up to the hoist's limit, then across */
        lreq = L->cable_min;
        up = 1;
    }
    double T0;
    int sky = !p->warm && !p->guess_high && p->sky_ok;
    if (p->warm) {
        T0 = p->warm_T;
    } else if (sky) {
        T0 = p->sky_T;
    } else if (up) {
        double lu = fmin(lreq, fmin(l0, l1));
        double t1 = plan_bcb_time(lu - l0, aL, vL), t2 = plan_bcb_time(l1 - lu, aL, vL);
        double tt = plan_bcb_time(dx, aT, vT);
        for (int g = CRANE_X_V; g <= CRANE_THETA_V; g++) /* 3D: the slowest horizontal axis */
            if (plan_drives(s, g))
                tt = fmax(tt, plan_min_time(plan_end_of(s, g) - s->x0[g], s->x0[CRANE_RATE(g)], L->acc[g], L->vel[g]));
        T0 = 1.2 * fmax(t1 + t2 + 0.5 * tt, fmax(tt + t1, tt + t2)) + 1.0;
        if (p->guess_high)
            T0 = 1.1 * (t1 + t2 + tt) + 2.0; /* hoist up, then cross, then lower: sequential */
    } else {
        T0 = (p->guess_high ? 1.4 : 1.15) * p->T_rigid + 1.0;
    }
    z[0] = T0 / p->sT;
    double tau = T0 / N, wf[CRANE_NU] = {1, 1, 1, 1, 1};
    if (p->warm && !p->warm_self && !s->before_warm)
        warm_scale(p, T0, wf);
    for (int k = 0; k < N; k++) {
        double t0 = k * tau, t1 = t0 + tau, uT, uL;
        double ug[CRANE_NU] = {0, 0, 0, 0, 0}; /* 3D: the gantry axes, as the trolley */
        if (p->warm) {
            /* controls of the other plan in normalised time, scaled to this move's distances */
            double acc[CRANE_NU];
            warm_acc(p, k, acc);
            uT = acc[CRANE_X_T] * wf[CRANE_X_T];
            uL = acc[CRANE_L] * wf[CRANE_L];
            for (int g = CRANE_X_V; g <= CRANE_THETA_V; g++)
                ug[g] = acc[g] * wf[g];
        } else if (sky) {
            uT = trap_int(dx, aT, p->sky_ts, p->sky_tx, t0, t1) / tau;
            uL = (trap_int(p->sky_lu - l0, aL, 0, p->sky_tu, t0, t1) +
                  trap_int(l1 - p->sky_lu, aL, T0 - p->sky_td, p->sky_td, t0, t1)) / tau;
            for (int g = CRANE_X_V; g <= CRANE_THETA_V; g++)
                if (sky_gantry(s, g))
                    ug[g] = trap_int(plan_end_of(s, g) - s->x0[g], L->acc[g], p->sky_ts, p->sky_tx, t0, t1) / tau;
        } else if (up) {
            double lu = fmin(lreq, fmin(l0, l1));
            double t1h = plan_bcb_time(lu - l0, aL, vL) * 1.1, t2h = plan_bcb_time(l1 - lu, aL, vL) * 1.1;
            double lag = p->guess_high ? 1.0 : 0.8; /* the trolley starts when the hoist is (nearly) up */
            uT = trap_int(dx, aT, t1h * lag, T0 - lag * (t1h + t2h), t0, t1) / tau;
            uL = (trap_int(lu - l0, aL, 0, t1h, t0, t1) + trap_int(l1 - lu, aL, T0 - t2h, t2h, t0, t1)) / tau;
            for (int g = CRANE_X_V; g <= CRANE_THETA_V; g++)
                if (plan_drives(s, g))
                    ug[g] = move_int(plan_end_of(s, g) - s->x0[g], s->x0[CRANE_RATE(g)], L->acc[g], t1h * lag,
                                     T0 - lag * (t1h + t2h), t0, t1) / tau;
        } else {
            uT = trap_int(dx, aT, 0, T0, t0, t1) / tau;
            uL = trap_int(l1 - l0, aL, 0, T0, t0, t1) / tau;
            for (int g = CRANE_X_V; g <= CRANE_THETA_V; g++)
                if (plan_drives(s, g))
                    ug[g] = move_int(plan_end_of(s, g) - s->x0[g], s->x0[CRANE_RATE(g)], L->acc[g], 0, T0, t0, t1) /
                            tau;
        }
        for (int c = 0; c < p->nu; c++) {
            int q = p->cu[c];
            double u = q == CRANE_X_T ? uT : q == CRANE_L ? uL : ug[q];
            z[iu(p, k, c)] = fmax(-1.0, fmin(1.0, u / L->acc[q]));
        }
    }
}

/* nodes from flying the guessed controls; returns 0 on integrator failure;
 * *drift gets the largest change of an inactive state component */
static int guess_nodes(plan *p, double *z, double *drift)
{
    const int N = p->N;
    double tau = z[0] * p->sc[0] / N, x[CRANE_NX], u[CRANE_NU], x1[CRANE_NX];
    memcpy(x, p->s.x0, sizeof x);
    *drift = 0;
    for (int k = 0; k < N; k++) {
        seg_input(p, z, k, u);
        if (p->s.integrator == PLAN_INTEGRATOR_RK4) {
            /* all 16 states, so that a swing leaving the plane shows as drift */
            static const int all[CRANE_NX] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
            if (crane_rk4_propagate(&p->npar, CRANE_NX, all, x, u, tau, p->rk4_n, 1, x1, NULL, NULL) != CRANE_OK)
                return 0;
        } else if (crane_sim_propagate(p->sim, x, u, NULL, tau, 1, x1, NULL, NULL, INFINITY, NULL) != CRANE_OK) {
            return 0;
        }
        for (int i = 0; i < CRANE_NX; i++)
            if (p->apos[i] < 0) {
                double dlt = fabs(x1[i] - p->s.x0[i]);
                if (dlt > *drift)
                    *drift = dlt;
            }
        for (int a = 0; a < p->na; a++) {
            int j = is_(p, k + 1, a);
            double v = x1[p->A[a]] / p->sc[j];
            if (v < p->xL[j]) v = p->xL[j];
            if (v > p->xU[j]) v = p->xU[j];
            z[j] = v;
        }
        memcpy(x, x1, sizeof x);
    }
    return 1;
}

/* ------------------------------------------------------------------ */
/* Checks before and after the solve                                   */
/* ------------------------------------------------------------------ */
static plan_result precheck(plan *p)
{
    const plan_spec *s = &p->s;
    const crane_limits *L = &s->limits;
    const double *x0 = s->x0;
    for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++)
        if (!(fabs(x0[CRANE_RATE(q)]) <= L->vel[q])) /* NaN too */
            return fail(p, PLAN_ERR_INFEASIBLE,
                        "infeasible: the start gantry speed exceeds its limit ([initial] v_x_v, v_y_v: limits.gantry_vel; "
                        "v_theta_v_deg: limits.yaw_vel_deg)");
    if (!(fabs(x0[CRANE_THETA_V]) < M_PI / 4) || !(fabs(plan_end_of(s, CRANE_THETA_V)) < M_PI / 4))
        return fail(p, PLAN_ERR_INPUT, "plan: the planner needs the gantry yaw within (-45, 45) deg at both ends");
    if (s->x_T1 < L->trolley_min || s->x_T1 > L->trolley_max)
        return fail(p, PLAN_ERR_INFEASIBLE,
                    "infeasible: target outside the trolley range: the container at x_c = %g m needs the trolley at x_T = %g m, "
                    "outside limits.trolley_min..trolley_max = [%g, %g] m",
                    s->target, s->x_T1, L->trolley_min, L->trolley_max);
    if (x0[CRANE_X_T] < L->trolley_min || x0[CRANE_X_T] > L->trolley_max)
        return fail(p, PLAN_ERR_INFEASIBLE,
                    "infeasible: start outside the trolley range: x_T0 = %g m (move.d0), limits.trolley_min..trolley_max = [%g, %g] m",
                    x0[CRANE_X_T], L->trolley_min, L->trolley_max);
    if (s->l1 < L->cable_min || s->l1 > L->cable_max)
        return fail(p, PLAN_ERR_INFEASIBLE,
                    "infeasible: move.cable_end = %g m is outside the cable range limits.cable_min..cable_max = [%g, %g] m",
                    s->l1, L->cable_min, L->cable_max);
    if (x0[CRANE_L] < L->cable_min || x0[CRANE_L] > L->cable_max)
        return fail(p, PLAN_ERR_INFEASIBLE,
                    "infeasible: move.cable_start = %g m is outside the cable range limits.cable_min..cable_max = [%g, %g] m",
                    x0[CRANE_L], L->cable_min, L->cable_max);
    if (fabs(x0[CRANE_RATE(CRANE_X_T)]) > L->vel[CRANE_X_T] || fabs(x0[CRANE_RATE(CRANE_L)]) > L->vel[CRANE_L])
        return fail(p, PLAN_ERR_INFEASIBLE, "infeasible: the start trolley or hoist speed exceeds its limit");
    /* stacks */
    double zmax = s->params.z_T - L->cable_min - s->container_height; /* highest underside of the load (r = 0) */
    double xs0 = x0[CRANE_X_V] + x0[CRANE_X_T], xs1 = s->target;
    double lo = fmin(xs0, xs1), hi = fmax(xs0, xs1), hw = foot_hw(s);
    for (int i = 0; i < s->nstack; i++) {
        const plan_stack *k = &s->stacks[i];
        double a = k->x_from - hw, b = k->x_to + hw;
        if (b < lo || a > hi || off_path_y(s, k))
            continue;
        if (k->height + s->stack_margin > zmax)
            return fail(p, PLAN_ERR_INFEASIBLE,
                        "infeasible: stack %d (x %g..%g m, height %g m + margin %g m) is higher than the hoist can clear: "
                        "the %s underside reaches at most z_T - cable_min%s = %g m",
                        i + 1, k->x_from, k->x_to, k->height, s->stack_margin,
                        s->container_height > 0 ? "container's" : "spreader's",
                        s->container_height > 0 ? " - container_height" : "", zmax);
        double z0 = s->params.z_T - x0[CRANE_L] - s->container_height, z1 = s->params.z_T - s->l1 - s->container_height;
        double ps0[3], hy = foot_hy(s);
        crane_spreader(&s->params, x0, ps0, NULL, NULL);
        double ys1 = isfinite(s->target_y) ? s->target_y : ps0[1];
        int in0 = ps0[1] > k->y_from - hy && ps0[1] < k->y_to + hy, in1 = ys1 > k->y_from - hy && ys1 < k->y_to + hy;
        if (in0 && xs0 > a && xs0 < b && z0 < k->height + s->stack_margin)
            return fail(p, PLAN_ERR_INFEASIBLE, "infeasible: the spreader starts inside stack %d (with its margin)", i + 1);
        if (in1 && xs1 > a && xs1 < b && z1 < k->height + s->stack_margin)
            return fail(p, PLAN_ERR_INFEASIBLE, "infeasible: the target lies inside stack %d (with its margin)", i + 1);
    }
    return PLAN_OPTIMAL;
}

/* exact motored kinematics of the current controls: positions and rates at
 * the nodes into p->mot[(k*nu + c)*2 + {0,1}] */
static void motored_nodes(plan *p)
{
    const int N = p->N;
    double tau = p->tau;
    for (int c = 0; c < p->nu; c++) {
        int q = p->cu[c];
        double x = p->s.x0[q], v = p->s.x0[CRANE_RATE(q)];
        for (int k = 0; k <= N; k++) {
            p->mot[(k * p->nu + c) * 2] = x;
            p->mot[(k * p->nu + c) * 2 + 1] = v;
            if (k < N) {
                double u = p->acc[k * CRANE_NU + q];
                x += v * tau + 0.5 * u * tau * tau;
                v += u * tau;
            }
        }
    }
}

/* minimum-norm correction of the unsaturated controls of one axis so that
 * the final position and rate are exact */
static void exact_ends(plan *p)
{
    const int N = p->N;
    double tau = p->tau;
    for (int c = 0; c < p->nu; c++) {
        int q = p->cu[c];
        double amax = p->s.limits.acc[q], xt = plan_end_of(&p->s, q);
        for (int pass = 0; pass < 8; pass++) {
            double x = p->s.x0[q], v = p->s.x0[CRANE_RATE(q)];
            for (int k = 0; k < N; k++) {
                double u = p->acc[k * CRANE_NU + q];
                x += v * tau + 0.5 * u * tau * tau;
                v += u * tau;
            }
            double rv = v, rx = x - xt;
            if (fabs(rv) < 1e-14 && fabs(rx) < 1e-13)
                break;
            /* dv = tau sum du, dx = tau^2 sum du (N - k - 1/2); du = al + be w_k */
            double n0 = 0, s1 = 0, s2 = 0;
            for (int k = 0; k < N; k++)
                if (fabs(p->acc[k * CRANE_NU + q]) < amax * (1 - 1e-6)) {
                    double wk = N - k - 0.5;
                    n0 += 1;
                    s1 += wk;
                    s2 += wk * wk;
                }
            double det = n0 * s2 - s1 * s1;
            if (n0 < 2 || fabs(det) < 1e-12)
                break;
            double bv = -rv / tau, bx = -rx / (tau * tau);
            double al = (bv * s2 - bx * s1) / det, be = (n0 * bx - s1 * bv) / det;
            for (int k = 0; k < N; k++)
                if (fabs(p->acc[k * CRANE_NU + q]) < amax * (1 - 1e-6)) {
                    double u = p->acc[k * CRANE_NU + q] + al + be * (N - k - 0.5);
                    p->acc[k * CRANE_NU + q] = fmax(-amax, fmin(amax, u));
                }
        }
    }
    motored_nodes(p);
}

/* Largest excess over a limit of the exact motored trajectory (returned),
 * and *bad = 1 when some excess is above its tolerance, described in what.
 * The tolerances are the accuracy the NLP was asked for (issue 13): a
 * position (range, end position) constr_tol times the axis's position scale
 * (v^2/a, at least 0.5 m: 2e-6 m for the hoist and 3e-6 m for the trolley
 * with the defaults), a speed constr_tol times the speed limit (4.5e-7 m/s
 * for the hoist); the accelerations are clipped to their limits exactly
 * (1e-9 relative); the jerk rule itself is an approximation (1e-6 relative).
 * The motored coordinates are given in closed form, so the check does not
 * depend on any integrator. */
static double limit_excess(const plan *p, char *what, size_t wlen, int *bad)
{
    const int N = p->N;
    const crane_limits *L = &p->s.limits;
    double tau = p->tau, worst = 0, wratio = 1.0;
    *bad = 0;
    snprintf(what, wlen, "none");
#define EXCESS(val, tl, name, kk)                                                                      \
    do {                                                                                               \
        double v_ = (val), t_ = (tl);                                                                  \
        if (v_ > worst)                                                                                \
            worst = v_;                                                                                \
        if (v_ > t_ && v_ / t_ > wratio) {                                                             \
            wratio = v_ / t_;                                                                          \
            *bad = 1;                                                                                  \
            snprintf(what, wlen, "%s on segment %d (by %.3g, tolerance %.3g)", name, kk, v_, t_);      \
        }                                                                                              \
    } while (0)
    for (int c = 0; c < p->nu; c++) {
        int q = p->cu[c];
        static const char *const axis[CRANE_NU] = {"gantry X", "gantry Y", "gantry yaw", "trolley", "hoist"};
        double lo = -INFINITY, hi = INFINITY;
        if (has_range(q))
            range_of(p, q, &lo, &hi);
        double amax = L->acc[q], vmax = L->vel[q];
        double tol_x = p->s.constr_tol * state_scale(p, q), tol_v = p->s.constr_tol * vmax, tol_a = 1e-9 * amax;
        double J = jerk_of(p, q);
        const char *nm = axis[q];
        char buf[64];
        for (int k = 0; k < N; k++) {
            double u = p->acc[k * CRANE_NU + q];
            double x0 = p->mot[(k * p->nu + c) * 2], v0 = p->mot[(k * p->nu + c) * 2 + 1];
            double x1 = p->mot[((k + 1) * p->nu + c) * 2], v1 = p->mot[((k + 1) * p->nu + c) * 2 + 1];
            snprintf(buf, sizeof buf, "%s acceleration", nm);
            EXCESS(fabs(u) - amax, tol_a, buf, k);
            snprintf(buf, sizeof buf, "%s velocity", nm);
            EXCESS(fabs(v1) - vmax, tol_v, buf, k);
            double xmin = fmin(x0, x1), xmax = fmax(x0, x1);
            if (v0 * v1 < 0 && u != 0) { /* extremum inside the segment */
                double xe = x0 - v0 * v0 / (2 * u);
                xmin = fmin(xmin, xe);
                xmax = fmax(xmax, xe);
            }
            if (has_range(q)) {
                snprintf(buf, sizeof buf, "%s range", q == CRANE_X_T ? "trolley" : "cable");
                EXCESS(lo - xmin, tol_x, buf, k);
                EXCESS(xmax - hi, tol_x, buf, k);
            }
            if (J > 0) {
                double um = k > 0 ? p->acc[(k - 1) * CRANE_NU + q] : 0;
                snprintf(buf, sizeof buf, "%s jerk", nm);
                /* the jerk rule is itself an approximation: relative 1e-6 */
                EXCESS(fabs(u - um) - J * tau * (k == 0 ? 0.5 : 1.0) * (1 + 1e-6), tol_a, buf, k);
                if (k == N - 1)
                    EXCESS(fabs(u) - 0.5 * J * tau * (1 + 1e-6), tol_a, buf, k);
            }
        }
        double xe = p->mot[(N * p->nu + c) * 2], ve = p->mot[(N * p->nu + c) * 2 + 1];
        double xt = plan_end_of(&p->s, q);
        snprintf(buf, sizeof buf, "%s end position", nm);
        EXCESS(fabs(xe - xt), tol_x, buf, N - 1);
        snprintf(buf, sizeof buf, "%s end speed", nm);
        EXCESS(fabs(ve), tol_v, buf, N - 1);
    }
#undef EXCESS
    return worst;
}

/* ------------------------------------------------------------------ */
/* Flying the plan                                                     */
/* ------------------------------------------------------------------ */
typedef struct fly_stats {
    double x_end[CRANE_NX];
    double p_end[3];
    double min_clear;
} fly_stats;

/* narrows [*s0, *s1] (within [0, 1]) to where lo < c + s dc < hi (either bound infinite) */
static void band(double c, double dc, double lo, double hi, double *s0, double *s1)
{
    if (dc == 0.0) {
        if (!(lo < c && c < hi))
            *s1 = -1.0;
        return;
    }
    double u = (lo - c) / dc, v = (hi - c) / dc; /* -inf, +inf from an infinite bound */
    if (dc < 0.0) {
        double w = u;
        u = v;
        v = w;
    }
    *s0 = fmax(*s0, u);
    *s1 = fmin(*s1, v);
}

/* clearance of the load's underside over the stacks its footprint overlaps
 * between two consecutive re-flight samples a and b (states xa, xb, the
 * spreader at pa, pb moving at va, vb; b = a for a single sample, dt = 0).
 * The footprint is the box of half extents foot_hw_at, foot_hy_at at the
 * spreader's yaw theta_v + theta_s, the larger of the two samples'; the load
 * moves on the straight line from a to b, which it leaves by at most
 * |a| dt^2 / 8 for an acceleration a constant over the step (the drives' are:
 * the samples split the segments), |vb - va| dt / 8, taken twice over. The
 * box so widened overlaps a stack on a part of the step (band), and there
 * the underside is lowest at one end of that part. So an overlap shorter
 * than a sample step counts (issue 17: a footprint crossing a stack's corner
 * for 10 ms between two samples 17 ms apart), and at the samples the check
 * is the one before. */
static double clearance_at(const plan *p, const double xa[CRANE_NX], const double pa[3], const double va[3],
                           const double xb[CRANE_NX], const double pb[3], const double vb[3], double dt)
{
    double d = 0.25 * dt * sqrt((vb[0] - va[0]) * (vb[0] - va[0]) + (vb[1] - va[1]) * (vb[1] - va[1]) +
                                (vb[2] - va[2]) * (vb[2] - va[2]));
    double psa = xa[CRANE_THETA_V] + xa[CRANE_THETA_S], psb = xb[CRANE_THETA_V] + xb[CRANE_THETA_S];
    double hw = fmax(foot_hw_at(&p->s, psa), foot_hw_at(&p->s, psb)) + d;
    double hy = fmax(foot_hy_at(&p->s, psa), foot_hy_at(&p->s, psb)) + d;
    double c = INFINITY;
    for (int i = 0; i < p->s.nstack; i++) {
        const plan_stack *k = &p->s.stacks[i];
        double s0 = 0.0, s1 = 1.0;
        band(pa[0], pb[0] - pa[0], k->x_from - hw, k->x_to + hw, &s0, &s1);
        band(pa[1], pb[1] - pa[1], k->y_from - hy, k->y_to + hy, &s0, &s1);
        if (!(s0 <= s1))
            continue;
        double z = fmin(pa[2] + s0 * (pb[2] - pa[2]), pa[2] + s1 * (pb[2] - pa[2])) - d;
        if (z - p->s.container_height - k->height < c)
            c = z - p->s.container_height - k->height;
    }
    return c;
}

static void fix_motored(const plan *p, int k, double t, double x[CRANE_NX])
{
    for (int c = 0; c < p->nu; c++) {
        int q = p->cu[c];
        double x0 = p->mot[(k * p->nu + c) * 2], v0 = p->mot[(k * p->nu + c) * 2 + 1];
        double u = k < p->N ? p->acc[k * CRANE_NU + q] : 0;
        x[q] = x0 + v0 * t + 0.5 * u * t * t;
        x[CRANE_RATE(q)] = v0 + u * t;
    }
}

static plan_result fly(plan *p, crane_sample_fn fn, void *user, fly_stats *st)
{
    const int N = p->N;
    double tau = p->tau;
    double nsub = ceil(tau / p->s.dt_out - 1e-9); /* clamped as a double: tau / dt_out may not fit an int */
    int sub = nsub < 1.0 ? 1 : nsub > 10000.0 ? 10000 : (int)nsub;
    /* the verification over stacks: at least 32 samples per segment (a
     * segment of 0.5 s at 0.87 m/s: 14 mm of travel between samples) */
    if (!fn && p->s.nstack > 0 && sub < 32)
        sub = 32;
    double *xs = rtg_malloc(sizeof(double) * CRANE_NX * (size_t)sub);
    if (!xs)
        return fail(p, PLAN_ERR_NOMEM, "plan: out of memory");
    double x[CRANE_NX];
    memcpy(x, p->s.x0, sizeof x);
    st->min_clear = INFINITY;
    crane_sample smp;
    memset(&smp, 0, sizeof smp);
    smp.t = 0;
    memcpy(smp.x, x, sizeof x);
    memcpy(smp.u, p->acc, sizeof smp.u);
    double vp[3], vc[3];
    crane_spreader(&p->s.params, smp.x, smp.p_s, vp, NULL);
    st->min_clear = fmin(st->min_clear, clearance_at(p, smp.x, smp.p_s, vp, smp.x, smp.p_s, vp, 0.0));
    double xp[CRANE_NX], pp[3]; /* the sample before (vp its velocity) */
    memcpy(xp, smp.x, sizeof xp);
    memcpy(pp, smp.p_s, sizeof pp);
    int stop = fn ? fn(user, &smp) : 0;
    for (int k = 0; k < N && !stop; k++) {
        double u[CRANE_NU];
        memcpy(u, p->acc + (size_t)k * CRANE_NU, sizeof u);
        if (crane_sim_propagate(p->chk, x, u, NULL, tau, sub, xs, NULL, NULL, INFINITY, NULL) != CRANE_OK) {
            rtg_free(xs);
            return fail(p, PLAN_ERR_SOLVER, "plan: re-simulation failed on segment %d: %s", k, crane_sim_error(p->chk));
        }
        for (int j = 1; j <= sub && !stop; j++) {
            double *xj = xs + (size_t)(j - 1) * CRANE_NX;
            double tl = tau * j / sub;
            smp.t = k * tau + tl;
            memcpy(smp.x, xj, sizeof smp.x);
            if (j == sub) {
                fix_motored(p, k + 1, 0.0, smp.x);
                if (k + 1 < N)
                    memcpy(smp.u, p->acc + (size_t)(k + 1) * CRANE_NU, sizeof smp.u);
                else
                    memset(smp.u, 0, sizeof smp.u);
            } else {
                fix_motored(p, k, tl, smp.x);
            }
            crane_spreader(&p->s.params, smp.x, smp.p_s, p->s.nstack > 0 ? vc : NULL, NULL);
            if (p->s.nstack > 0) {
                double c = clearance_at(p, xp, pp, vp, smp.x, smp.p_s, vc, tau / sub);
                st->min_clear = fmin(st->min_clear, c);
                memcpy(xp, smp.x, sizeof xp);
                memcpy(pp, smp.p_s, sizeof pp);
                memcpy(vp, vc, sizeof vp);
            }
            if (fn)
                stop = fn(user, &smp);
        }
        /* carry the integrated swing on, motored coordinates exact */
        memcpy(x, xs + (size_t)(sub - 1) * CRANE_NX, sizeof x);
        fix_motored(p, k + 1, 0.0, x);
    }
    memcpy(st->x_end, x, sizeof x);
    crane_spreader(&p->s.params, x, st->p_end, NULL, NULL);
    rtg_free(xs);
    return PLAN_OPTIMAL;
}

plan_result plan_trajectory(plan *p, crane_sample_fn fn, void *user)
{
    if (!p->have_sol)
        return fail(p, PLAN_ERR_INPUT, "plan: no plan to fly (solve first)");
    fly_stats st;
    return fly(p, fn, user, &st);
}

/* ------------------------------------------------------------------ */
/* Solve                                                               */
/* ------------------------------------------------------------------ */
static const char *ipopt_status_text(int st)
{
    switch (st) {
    case Solve_Succeeded: return "solve succeeded";
    case Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Infeasible_Problem_Detected: return "the constraints look infeasible (locally)";
    case Search_Direction_Becomes_Too_Small: return "search direction became too small";
    case Diverging_Iterates: return "iterates diverged";
    case User_Requested_Stop: return "stopped";
    case Feasible_Point_Found: return "feasible point found";
    case Maximum_Iterations_Exceeded: return "maximum number of iterations exceeded";
    case Restoration_Failed: return "restoration phase failed";
    case Error_In_Step_Computation: return "error in step computation";
    case Maximum_CpuTime_Exceeded: return "CPU time limit exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "not enough degrees of freedom";
    case Invalid_Problem_Definition: return "invalid problem definition";
    case Invalid_Option: return "invalid option";
    case Invalid_Number_Detected: return "invalid number (NaN/Inf) in an evaluation";
    case Insufficient_Memory: return "insufficient memory";
    default: return "internal error";
    }
}

/* name and SI unit of state component i */
static void state_name(int i, char *buf, size_t n, const char **unit)
{
    static const char *const q[CRANE_NQ] = {"x_v", "y_v", "theta_v", "x_T", "l", "r_x", "r_y", "theta_s"};
    int rate = i >= CRANE_NQ, c = rate ? i - CRANE_NQ : i;
    int ang = c == CRANE_THETA_V || c == CRANE_THETA_S;
    snprintf(buf, n, "%s%s", rate ? "the rate of " : "", q[c]);
    *unit = ang ? (rate ? "rad/s" : "rad") : (rate ? "m/s" : "m");
}

/* Where a failed solve is stuck: the most violated constraint at the last
 * iterate (Ipopt's final point), as a phrase "...; the largest ..." */
static void describe_stuck(plan *p, char *buf, size_t n)
{
    buf[0] = 0;
    if (!p->rinfo || !p->zs || p->ncon <= 0)
        return;
    if (!compute(p, p->zs)) {
        snprintf(buf, n, "; the last iterate (T = %.4g s) cannot be integrated", p->zs[0] * p->sc[0]);
        return;
    }
    int worst = -1;
    double vw = 0;
    for (int r = 0; r < p->ncon; r++) {
        double g = p->gc[r], v = fmax(p->gL[r] - g, g - p->gU[r]);
        if (v > vw) {
            vw = v;
            worst = r;
        }
    }
    double T = p->zs[0] * p->sc[0], tau = T / p->N;
    if (worst < 0 || vw * p->rsc[worst] < 1e-9) {
        snprintf(buf, n, "; the last iterate (T = %.4g s) meets every constraint but is not optimal", T);
        return;
    }
    const int *ri = p->rinfo + 3 * worst;
    int k = ri[1], q = ri[2];
    double si = vw * p->rsc[worst];
    char what[96];
    const char *unit = "m";
    switch (ri[0]) {
    case ROW_DEFECT: {
        char nm[32];
        state_name(q, nm, sizeof nm, &unit);
        snprintf(what, sizeof what, "continuity of %s", nm);
        break;
    }
    case ROW_RANGE_LO:
    case ROW_RANGE_HI:
        snprintf(what, sizeof what, "the %s range (%s end)", q == CRANE_X_T ? "trolley" : "cable",
                 ri[0] == ROW_RANGE_LO ? "lower" : "upper");
        break;
    case ROW_STACK:
        if (q < 0)
            snprintf(what, sizeof what, "the clearance over the stacks");
        else
            snprintf(what, sizeof what, "the clearance over stack %d", q + 1);
        break;
    default:
        snprintf(what, sizeof what, "the %s jerk limit",
                 q == CRANE_X_T ? "trolley"
                 : q == CRANE_L ? "hoist"
                 : q == CRANE_X_V ? "gantry X"
                 : q == CRANE_Y_V ? "gantry Y"
                                  : "gantry yaw");
        unit = q == CRANE_THETA_V ? "rad/s^2" : "m/s^2";
        break;
    }
    if (ri[0] == ROW_JERK)
        snprintf(buf, n, "; the largest violation at the last iterate (T = %.4g s): %s at t = %.3g s, by %.3g %s", T,
                 what, k * tau, si, unit);
    else
        snprintf(buf, n,
                 "; the largest violation at the last iterate (T = %.4g s): %s in segment %d of %d (t = %.3g..%.3g s), "
                 "by %.3g %s",
                 T, what, k + 1, p->N, k * tau, (k + 1) * tau, si, unit);
}

/* what to try after Ipopt status st */
static const char *ipopt_hint(int st)
{
    switch (st) {
    case Infeasible_Problem_Detected:
        return "try: check that the [limits] ranges, speeds and accelerations and the stacks leave room for this "
               "move, or raise [plan] segments";
    case Maximum_Iterations_Exceeded:
        return "try: raise [plan] max_iter, or plan it after a neighbouring move (rtg batch warm-starts from one)";
    case Restoration_Failed:
        return "try: another [plan] segments, a looser [plan] constr_tol, or without custom [plan] ipopt options; "
               "a move at the edge of the limits often ends here";
    case Invalid_Option:
        return "try: check the [plan] ipopt options";
    case Maximum_CpuTime_Exceeded:
        return "try: raise max_cpu_time in [plan] ipopt, or remove it";
    default:
        return "try: another [plan] segments, a tighter [plan] rtol, or a looser [plan] tol";
    }
}

/* rk4 steps per segment: from the cold guess's duration (not a warm
 * start's, so that a move's NLP does not depend on its neighbour) */
static void choose_steps(plan *p)
{
    /* The model inside the rk4 NLP. In the plane (r_y = 0) the swing rate
     * is radial wherever r > 0.1 mm, so only the radial damping D_r acts;
     * the model blends to the tangential D_alpha inside |r| < 0.1 mm, where
     * the radial split is undefined. That 0.1 mm band is far narrower than a
     * fixed step: whether a stage lands in it would make the discrete map's
     * derivatives jump from one iterate to the next (L-BFGS then stalls), so
     * the planar NLP uses D_alpha = D_r; the effect on the trajectory is of
     * the order of the band's width times the damping difference over a
     * crossing, and the verification flies the true model. */
    p->npar = p->s.params;
    if (p->apos[CRANE_R_Y] < 0)
        p->npar.D_alpha = p->npar.D_r;
    int warm = p->warm;
    p->warm = 0;
    guess_controls(p, p->zg);
    p->warm = warm;
    /* 3D refinement (attempt): a plan that misses the sway, skew or
     * landing tolerance on the re-flight is solved again at half the step.
     * Off the plane the radial and tangential damping differ (D_r, D_alpha)
     * and their split turns with the swing's direction, fast where the swing
     * is small: RK4's error at the 0.1 s step reached 0.7 mm of residual sway
     * on the re-flight (ch7.ini, gantry X and Y with the trolley, D0 = 14 m,
     * quadratic hoist), 3e-5 m at 0.05 s */
    double h = p->s.rk4_step / (p->step_div > 1 ? p->step_div : 1);
    double tau = p->zg[0] * p->sT / p->N, n = ceil(tau / h - 1e-9);
    p->rk4_n = n < 1 ? 1 : n > 10000 ? 10000 : (int)n;
    if (p->rk4_n % p->nsamp)
        p->rk4_n += p->nsamp - p->rk4_n % p->nsamp;
}

static plan_result prepare_guess(plan *p)
{
    double drift = 0;
    choose_steps(p);
    guess_controls(p, p->zg);
    if (!guess_nodes(p, p->zg, &drift))
        return fail(p, PLAN_ERR_SOLVER, "plan: the initial guess could not be simulated: %s", crane_sim_error(p->sim));
    if (drift > 1e-9 && !p->s.full_state) {
        /* the swing leaves the plane: plan with the full swing state */
        p->s.full_state = 1;
        plan_result r = build(p);
        if (r != PLAN_OPTIMAL)
            return r;
        choose_steps(p);
        guess_controls(p, p->zg);
        if (!guess_nodes(p, p->zg, &drift))
            return fail(p, PLAN_ERR_SOLVER, "plan: the initial guess could not be simulated: %s", crane_sim_error(p->sim));
    }
    p->have_guess = 1;
    return PLAN_OPTIMAL;
}

plan_result plan_set_guess(plan *p, const plan *from)
{
    if (!from || !from->have_sol)
        return fail(p, PLAN_ERR_INPUT, "plan: warm start needs a solved plan");
    double *u = rtg_realloc(p->warm_u, sizeof(double) * CRANE_NU * (size_t)from->N);
    if (!u)
        return fail(p, PLAN_ERR_NOMEM, "plan: out of memory");
    p->warm_u = u;
    p->warm_N = from->N;
    memcpy(u, from->acc, sizeof(double) * CRANE_NU * (size_t)from->N);
    /* multipliers, usable when the layouts agree (checked again at the solve) */
    rtg_free(p->warm_lam);
    rtg_free(p->warm_zl);
    rtg_free(p->warm_zu);
    p->warm_lam = p->warm_zl = p->warm_zu = NULL;
    p->warm_n = p->warm_m = 0;
    if (from->ncon > 0 && from->n > 0) {
        p->warm_lam = rtg_malloc(sizeof(double) * (size_t)from->ncon);
        p->warm_zl = rtg_malloc(sizeof(double) * (size_t)from->n);
        p->warm_zu = rtg_malloc(sizeof(double) * (size_t)from->n);
        if (p->warm_lam && p->warm_zl && p->warm_zu) {
            memcpy(p->warm_lam, from->lam, sizeof(double) * (size_t)from->ncon);
            memcpy(p->warm_zl, from->mzl, sizeof(double) * (size_t)from->n);
            memcpy(p->warm_zu, from->mzu, sizeof(double) * (size_t)from->n);
            p->warm_n = from->n;
            p->warm_m = from->ncon;
        }
    }
    p->warm_Tf = from->T;
    p->warm_self = 0;
    p->warm_rest = 1; /* both moves start with every motored axis at rest */
    for (int c = 0; c < from->nu; c++)
        if (from->s.x0[CRANE_RATE(from->cu[c])] != 0.0)
            p->warm_rest = 0;
    for (int c = 0; c < p->nu; c++)
        if (p->s.x0[CRANE_RATE(p->cu[c])] != 0.0)
            p->warm_rest = 0;
    p->warm_T = from->T * (p->T_rigid > 0 && from->T_rigid > 0 ? p->T_rigid / from->T_rigid : 1.0);
    if (!(p->warm_T > 0))
        p->warm_T = from->T;
    p->warm = 1;
    return PLAN_OPTIMAL;
}

plan_result plan_set_guess_tail(plan *p, const double *acc, int M, double tau, double t)
{
    double Tf = M * tau, rest = Tf - t;
    if (!acc || M < 1 || !(tau > 0.0) || !(t >= 0.0) || !(rest > 0.0))
        return fail(p, PLAN_ERR_INPUT, "plan: the rest of %d controls of %g s from t = %g s is empty", M, tau, t);
    double *u = rtg_realloc(p->warm_u, sizeof(double) * CRANE_NU * (size_t)M);
    if (!u)
        return fail(p, PLAN_ERR_NOMEM, "plan: out of memory");
    p->warm_u = u;
    p->warm_N = M;
    /* the controls over [t, T] resampled onto M segments of the rest */
    double to = Tf / M, tn = rest / M;
    for (int j = 0; j < M; j++)
        for (int q = 0; q < CRANE_NU; q++) {
            double a = t + j * tn, b = a + tn, v = 0.0;
            for (int i = (int)fmax(0.0, floor(a / to) - 1); i < M && i * to < b; i++)
                v += overlap(a, b, i * to, (i + 1) * to) * acc[i * CRANE_NU + q];
            u[j * CRANE_NU + q] = v / tn;
        }
    rtg_free(p->warm_lam);
    rtg_free(p->warm_zl);
    rtg_free(p->warm_zu);
    p->warm_lam = p->warm_zl = p->warm_zu = NULL;
    p->warm_n = p->warm_m = 0;
    p->warm_Tf = p->warm_T = rest;
    p->warm_self = 0;
    p->warm_rest = 0;
    p->warm = 1;
    return PLAN_OPTIMAL;
}

/* the cap of the move's adaptive barrier parameter over stacks (run_ipopt):
 * [plan] stack_mu_max on planar moves, stack_mu_max_3d on 3D ones; 0 none */
static double stack_mu_cap(const plan *p)
{
    return p->nst > 0 ? (plan_is_3d(&p->s) ? p->s.stack_mu_max_3d : p->s.stack_mu_max) : 0.0;
}
static int stack_mu_capped(const plan *p) { return stack_mu_cap(p) > 0; }

static void add_str(IpoptProblem nlp, const char *k, const char *v) { AddIpoptStrOption(nlp, (char *)k, (char *)v); }
static void add_num(IpoptProblem nlp, const char *k, double v) { AddIpoptNumOption(nlp, (char *)k, v); }
static void add_int(IpoptProblem nlp, const char *k, int v) { AddIpoptIntOption(nlp, (char *)k, v); }

static plan_result run_ipopt(plan *p, int *ipopt_status)
{
    pthread_mutex_lock(&ipopt_lock);
    IpoptProblem nlp = CreateIpoptProblem(p->n, p->xL, p->xU, p->ncon, p->gL, p->gU, p->nnz, p->hess ? p->hnnz : 0,
                                          0, cb_f, cb_g, cb_grad_f, cb_jac, p->hess ? cb_h : cb_no_h);
    if (!nlp) {
        pthread_mutex_unlock(&ipopt_lock);
        return fail(p, PLAN_ERR_SOLVER, "plan: Ipopt rejected the problem definition");
    }
    add_str(nlp, "sb", "yes");
    add_int(nlp, "print_level", p->s.print_level);
    if (p->hess) {
        /* planar moves over stacks with stack_hessian = exact: cb_h */
        add_str(nlp, "hessian_approximation", "exact");
    } else if (p->s.integrator == PLAN_INTEGRATOR_RK4) {
        add_str(nlp, "hessian_approximation", "limited-memory");
        /* the low-rank update inside the factorised system instead of
         * Sherman-Morrison's 2 x history extra solves per iteration, and a
         * shorter history: MUMPS's solves were half of the time (issue 13,
         * callgrind: 1.17e9 -> 0.64e9 instructions for D0 = 10 m cold, the
         * same iterations) */
        add_str(nlp, "limited_memory_aug_solver", "extended");
        add_int(nlp, "limited_memory_max_history", 3);
    } else {
        add_str(nlp, "hessian_approximation", "limited-memory");
        add_int(nlp, "limited_memory_max_history", 6);
    }
    if (!p->hess && (p->sr1 || (p->nst > 0 && !plan_is_3d(&p->s)))) {
        /* planar moves over stacks: the symmetric rank-one update instead of BFGS: the
         * active clearance rows' relief (stack_edge d^2) and the smooth range
         * rows at the hoist's top give the Lagrangian strong curvature of
         * either sign in a few directions; BFGS (kept positive definite)
         * took full steps (alpha = 1) that gained 1e-4 of T each for
         * hundreds of iterations at mu = 1e-11 with inf_du ~ 1e-2 (no
         * restoration, no regularisation), SR1 follows it (the 69 stack
         * moves of gen_yard.py 1000, rtg batch: 69 of 69 optimal against 64, the iterations
         * 29102 -> 15153, CPU -30 %; 3D moves keep BFGS: plan_block3d.ini
         * took 704 iterations with SR1 against 557); p->sr1: the last attempt of a
         * plain move (plan_solve) */
        add_str(nlp, "limited_memory_update_type", "sr1");
    }
    add_str(nlp, "nlp_scaling_method", "none");
    if (!p->hess && !plan_is_3d(&p->s) &&
        (p->nst > 0 ? p->s.stack_linear_solver : p->s.plain_linear_solver) == PLAN_LS_LDL && plan_ldl_linked())
        /* [plan] stack_linear_solver = ldl (moves over stacks), plain_linear_solver = ldl
         * (moves without: BFGS or, in the last attempt, SR1; with the rk4 integrator the
         * low-rank rows of limited_memory_aug_solver = extended, the dense tail of
         * ma27_ldl.c): MA27's entry points, which planner/ma27_ldl.c defines on
         * SuiteSparse's LDL^T */
        add_str(nlp, "linear_solver", "ma27");
    add_num(nlp, "tol", p->s.tol);
    add_num(nlp, "constr_viol_tol", p->s.constr_tol);
    add_num(nlp, "dual_inf_tol", p->s.tol);
    add_num(nlp, "compl_inf_tol", p->s.tol);
    add_num(nlp, "acceptable_tol", 10 * p->s.tol);
    add_num(nlp, "acceptable_constr_viol_tol", 10 * p->s.constr_tol);
    add_int(nlp, "acceptable_iter", 10);
    add_int(nlp, "max_iter", p->iter_cap > 0 ? p->iter_cap : p->s.max_iter);
    add_str(nlp, "mu_strategy", p->mu_monotone ? "monotone" : "adaptive");
    if (!p->mu_monotone && !p->mu_uncap && stack_mu_capped(p)) {
        /* planar moves over stacks: the adaptive barrier parameter capped
         * ([plan] stack_mu_max, 1e-2). Uncapped, Ipopt's quality-function
         * oracle chose mu ~ 1 from the (infeasible, near-optimal) skyline
         * guess, the barrier pushed the iterate off to ~3 x T_rigid and
         * 100 iterations brought it back (yard y00045: 156 iterations,
         * capped at 1e-2: 59, 1e-3: 26). The 69 stack moves of gen_yard.py
         * 1000 (rtg batch -j 1, the same machine and load): iterations 13530
         * -> 7659; 1e-3: 8840, 1e-4: 10745, monotone from 1e-2: 7574 (the
         * local optima of either side: see README). 3D moves over stacks
         * ([plan] stack_mu_max_3d, off in code, 1e-2 in cases/yard3d.ini):
         * the same drift, to ~10 x T_rigid on yard3d's moves to bay 1 (row
         * 5: 636 iterations uncapped, 129 capped; row 4: 9072 over four
         * attempts, 151 in one; the same T) */
        add_num(nlp, "mu_max", stack_mu_cap(p));
    }
    add_num(nlp, "nlp_lower_bound_inf", -INF_BOUND);
    add_num(nlp, "nlp_upper_bound_inf", INF_BOUND);
    if (p->s.ipopt[0]) {
        /* "name=value, ...", each typed as Ipopt registers the option
         * (plan_ipopt.h; plan_spec_from_case has checked the list) */
        char buf[sizeof p->s.ipopt], *save = NULL, cerr[400];
        snprintf(buf, sizeof buf, "%s", p->s.ipopt);
        if (plan_ipopt_check(p->s.ipopt, cerr, sizeof cerr) != 0) {
            FreeIpoptProblem(nlp);
            pthread_mutex_unlock(&ipopt_lock);
            return fail(p, PLAN_ERR_INPUT, "plan: [plan] ipopt: %s", cerr);
        }
        for (char *tok = strtok_r(buf, ", \t", &save); tok; tok = strtok_r(NULL, ", \t", &save)) {
            char *eq = strchr(tok, '=');
            *eq = 0;
            char type = plan_ipopt_type(tok);
            Bool ok;
            if (type == 'S')
                ok = AddIpoptStrOption(nlp, tok, eq + 1);
            else if (type == 'N')
                ok = AddIpoptNumOption(nlp, tok, strtod(eq + 1, NULL));
            else
                ok = AddIpoptIntOption(nlp, tok, (int)strtol(eq + 1, NULL, 10));
            if (!ok) {
                FreeIpoptProblem(nlp);
                pthread_mutex_unlock(&ipopt_lock);
                return fail(p, PLAN_ERR_INPUT, "plan: [plan] ipopt: Ipopt rejects option '%s'", tok);
            }
        }
    }
    if (p->warm && p->warm_n == p->n && p->warm_m == p->ncon) {
        /* warm start of the interior point: the neighbour's multipliers, a
         * small barrier parameter, the point kept close to its bounds */
        memcpy(p->lam, p->warm_lam, sizeof(double) * (size_t)p->ncon);
        memcpy(p->mzl, p->warm_zl, sizeof(double) * (size_t)p->n);
        memcpy(p->mzu, p->warm_zu, sizeof(double) * (size_t)p->n);
        add_str(nlp, "warm_start_init_point", "yes");
        add_num(nlp, "warm_start_bound_push", 1e-6);
        add_num(nlp, "warm_start_slack_bound_push", 1e-6);
        add_num(nlp, "warm_start_mult_bound_push", 1e-6);
        add_num(nlp, "mu_init", 1e-4);
    }
    SetIntermediateCallback(nlp, cb_iter);
    p->trial_full = 1;
    memcpy(p->zs, p->zg, sizeof(double) * (size_t)p->n);
    double obj = 0;
    /* Ipopt's timing clock from the wall clock, not getrusage (a third of
     * the plan's time, ipopt_clock.c), unless the options read it */
    plan_ipopt_clock_fast(!strstr(p->s.ipopt, "cpu_time") && !strstr(p->s.ipopt, "timing") && !p->s.before_warm);
    /* nor MUMPS's save-file sizes (mumps_save.c; the same bits either way) */
    plan_mumps_skip_save_size(!p->s.before_warm);
    enum ApplicationReturnStatus st = IpoptSolve(nlp, p->zs, NULL, &obj, p->lam, p->mzl, p->mzu, p);
    plan_mumps_skip_save_size(0);
    plan_ipopt_clock_fast(0);
    FreeIpoptProblem(nlp);
    pthread_mutex_unlock(&ipopt_lock);
    *ipopt_status = (int)st;
    if (st == Solve_Succeeded || st == Solved_To_Acceptable_Level)
        return PLAN_OPTIMAL;
    char where[640] = "";
    if (p->iters > 0 && st != Invalid_Option) /* else Ipopt never left the initial guess */
        describe_stuck(p, where, sizeof where);
    const double *x0 = p->s.x0;
    double om2 = p->s.params.g / x0[CRANE_L], vy = x0[CRANE_RATE(CRANE_R_Y)];
    if (sqrt(x0[CRANE_R_Y] * x0[CRANE_R_Y] + vy * vy / om2) > 0.5 * p->s.sway_tolerance) {
        size_t len = strlen(where);
        snprintf(where + len, sizeof where - len,
                 "; note: the start's out-of-plane swing (r_y = %.3g m, r_y' = %.3g m/s) is steered by neither the "
                 "trolley nor the hoist, only damped, and the move cannot end before it has decayed to half the "
                 "sway tolerance: start the move later, or from r_y = 0",
                 x0[CRANE_R_Y], vy);
    }
    if (st == Infeasible_Problem_Detected)
        return fail(p, PLAN_ERR_INFEASIBLE,
                    "infeasible: Ipopt: %s after %d iterations (limits, stacks or tolerances cannot all be met)%s; %s",
                    ipopt_status_text(st), p->iters, where, ipopt_hint(st));
    return fail(p, PLAN_ERR_SOLVER, "solver failure: Ipopt: %s after %d iterations%s; %s", ipopt_status_text(st),
                p->iters, where, ipopt_hint(st));
}

/* amplitude sqrt(theta_s^2 + (theta_s'/w)^2) of the spreader's yaw
 * oscillation at x, its frequency from the model's exact Jacobian; *c gets
 * the yaw's damping -d(theta_s'')/d(theta_s') (1/s; the amplitude decays as
 * exp(-c t / 2)) */
static double skew_amplitude(const plan *p, const double *x, double *c)
{
    double J[CRANE_NX * CRANE_NX], u0[CRANE_NU] = {0, 0, 0, 0, 0}, xd[CRANE_NX];
    double th = x[CRANE_THETA_S], vth = x[CRANE_RATE(CRANE_THETA_S)], om2 = 0;
    const int r = CRANE_RATE(CRANE_THETA_S);
    if (c)
        *c = 0;
    if (crane_rhs_jac(&p->s.params, x, u0, xd, J, NULL) == 0) {
        om2 = -J[r * CRANE_NX + CRANE_THETA_S];
        if (c)
            *c = -J[r * CRANE_NX + r];
    }
    return om2 > 0 ? sqrt(th * th + vth * vth / om2) : fabs(th) + (vth != 0 ? INFINITY : 0);
}

/* A skew left at T that no driven axis steers (no yaw): the plan holds at
 * the end, every drive at rest, until the damping has brought it within
 * skew_tolerance. The estimate t = 2 ln(A_T / tol) / c (the amplitude's
 * exponential decay at the end state's damping c); the hold is verified by
 * flying on from the end at check_rtol, lengthened by 5 % of the estimate
 * until the skew is within the tolerance (and the sway still is). Returns
 * PLAN_OPTIMAL (p->skew, p->sway then at the end of the hold) or a failure. */
static plan_result wait_for_skew(plan *p, const double *xe)
{
    double c = 0, A = skew_amplitude(p, xe, &c), tol = p->s.skew_tolerance;
    p->skew_T = A;
    if (!(c > 0) || !isfinite(A))
        return fail(p, PLAN_ERR_INFEASIBLE,
                    "infeasible: the start's skew (theta_s) is steered by no driven axis (no gantry yaw) and not "
                    "damped ([crane] D_theta = 0): %.3g deg left at T above move.skew_tolerance_deg = %g deg",
                    A * 180.0 / M_PI, tol * 180.0 / M_PI);
    double est = 2.0 * log(A / tol) / c, t = est;
    p->skew_wait_est = est;
    double u0[CRANE_NU] = {0, 0, 0, 0, 0}, x[CRANE_NX];
    for (int it = 0; it < 200; it++) {
        if (crane_sim_propagate(p->chk, xe, u0, NULL, t, 1, x, NULL, NULL, INFINITY, NULL) != CRANE_OK)
            return fail(p, PLAN_ERR_SOLVER, "plan: the re-flight of the hold for the skew failed: %s",
                        crane_sim_error(p->chk));
        double a = skew_amplitude(p, x, NULL);
        if (a <= tol) {
            double w2 = p->s.params.g / x[CRANE_L], rx = x[CRANE_R_X], ry = x[CRANE_R_Y];
            double vx = x[CRANE_RATE(CRANE_R_X)], vy = x[CRANE_RATE(CRANE_R_Y)];
            p->skew = a;
            p->skew_wait = t;
            p->sway = fmax(p->sway, sqrt(rx * rx + ry * ry + (vx * vx + vy * vy) / w2));
            return PLAN_OPTIMAL;
        }
        t += 0.05 * est + 0.01;
    }
    return fail(p, PLAN_ERR_CHECK, "verification failed: the skew nothing steers has not decayed within %.3g s", t);
}

/* extract the controls of Ipopt's solution, make the motored ends exact,
 * check the limits and re-fly the plan from the start state with CVODES at
 * check_rtol (the verification) */
static plan_result extract_and_verify(plan *p)
{
    const int N = p->N;
    p->T = p->zs[0] * p->sc[0];
    p->tau = p->T / N;
    memset(p->acc, 0, sizeof(double) * (size_t)N * CRANE_NU);
    for (int k = 0; k < N; k++)
        for (int c = 0; c < p->nu; c++) {
            double v = fmax(-1.0, fmin(1.0, p->zs[iu(p, k, c)]));
            p->acc[k * CRANE_NU + p->cu[c]] = v * p->sc[iu(p, k, c)];
        }
    p->have_sol = 1;
    exact_ends(p);
    char what[200];
    int bad = 0;
    p->viol = limit_excess(p, what, sizeof what, &bad);
    fly_stats st;
    double ts = rtg_now_s();
    plan_result r = fly(p, NULL, NULL, &st);
    p->verify_s += rtg_now_s() - ts;
    p->sim_s += rtg_now_s() - ts;
    if (r == PLAN_OPTIMAL) {
        const double *xe = st.x_end;
        double g = p->s.params.g, le = xe[CRANE_L];
        double w2 = g / le;
        double rx = xe[CRANE_R_X], ry = xe[CRANE_R_Y], vx = xe[CRANE_RATE(CRANE_R_X)], vy = xe[CRANE_RATE(CRANE_R_Y)];
        p->sway = sqrt(rx * rx + ry * ry + (vx * vx + vy * vy) / w2);
        p->mis = fabs(p->s.target - st.p_end[0]);
        p->skew = 0.0;
        int d3 = plan_is_3d(&p->s);
        if (d3)
            p->mis = hypot(p->s.target - st.p_end[0], p->s.target_y - st.p_end[1]);
        if (p->apos[CRANE_THETA_S] >= 0) {
            /* amplitude of the spreader's yaw oscillation left at T */
            p->skew = p->skew_T = skew_amplitude(p, xe, NULL);
            if (!p->steer_th && !(p->skew <= p->s.skew_tolerance)) {
                d3 = 1; /* the skew is checked (after the hold) whatever the move */
                plan_result rw = wait_for_skew(p, xe);
                if (rw != PLAN_OPTIMAL) {
                    if (rw != PLAN_ERR_CHECK)
                        p->have_sol = 0;
                    return rw;
                }
            }
        }
        p->clear = st.min_clear;
        p->check_clear = 0;
        p->check_dyn = !bad && !(p->sway <= p->s.sway_tolerance && p->mis <= p->s.landing_tolerance &&
                                 (!d3 || p->skew <= p->s.skew_tolerance));
        if (bad)
            r = fail(p, PLAN_ERR_CHECK, "verification failed: %s", what);
        else if (!(p->sway <= p->s.sway_tolerance))
            r = fail(p, PLAN_ERR_CHECK, "verification failed: residual sway %.3g m above move.sway_tolerance = %g m",
                     p->sway, p->s.sway_tolerance);
        else if (d3 && !(p->skew <= p->s.skew_tolerance))
            r = fail(p, PLAN_ERR_CHECK,
                     "verification failed: residual skew %.3g deg above move.skew_tolerance_deg = %g deg",
                     p->skew * 180.0 / M_PI, p->s.skew_tolerance * 180.0 / M_PI);
        else if (!(p->mis <= p->s.landing_tolerance))
            r = fail(p, PLAN_ERR_CHECK,
                     "verification failed: misalignment %.3g m above move.landing_tolerance = %g m", p->mis,
                     p->s.landing_tolerance);
        else if (p->s.nstack > 0 && !(p->clear >= p->s.stack_margin - CLEAR_TOL)) {
            p->check_clear = 1;
            r = fail(p, PLAN_ERR_CHECK,
                     "verification failed: the %s underside comes within %.3g m of a stack on the re-flight "
                     "(plan.stack_margin = %g m)",
                     p->s.container_height > 0 ? "container's" : "spreader's", p->clear, p->s.stack_margin);
        }
    }
    if (r != PLAN_OPTIMAL && r != PLAN_ERR_CHECK)
        p->have_sol = 0;
    return r;
}

/* The attempts of one solve (issue 13: a plan fails only when it is
 * infeasible, and an infeasible verdict is checked before it is reported):
 *   0  the given start (the neighbour's plan when warm, else the cold guess),
 *      Ipopt's adaptive barrier update, at most FIRST_CAP iterations when
 *      there are retries left and no stacks;
 *   1  the cold guess with the monotone barrier update (the adaptive one
 *      can drive mu to its floor early and then crawl: the iteration-limit
 *      moves of the issue);
 *   2  with stacks, or after an infeasible verdict: a hoist-up, cross,
 *      lower guess (cable at its minimum over the stacks) with more time.
 * Over stacks with stack_strategy = skyline, attempts 0 and 1 start from the
 * skyline guess (sky_profile), and a plan whose dense re-flight dips below
 * the margin a second time is solved again with twice the samples.
 * The first that passes verification is the plan; the attempts stop at a
 * bad input or out of memory. */
#define FIRST_CAP 150
static double phase1(plan *p);

/* solve again warm from this plan (its controls, T and multipliers);
 * rebuild: lay the NLP out again first (more clearance samples: the
 * multipliers then do not fit, the controls and T still start it) */
static plan_result again(plan *p, int rebuild)
{
    double *u = rtg_realloc(p->warm_u, sizeof(double) * CRANE_NU * (size_t)p->N);
    double *lam = rtg_realloc(p->warm_lam, sizeof(double) * (size_t)(p->ncon + 1));
    if (u)
        p->warm_u = u;
    if (lam)
        p->warm_lam = lam;
    double *zl = rtg_realloc(p->warm_zl, sizeof(double) * (size_t)p->n);
    if (zl)
        p->warm_zl = zl;
    double *zu = rtg_realloc(p->warm_zu, sizeof(double) * (size_t)p->n);
    if (zu)
        p->warm_zu = zu;
    if (!u || !lam || !zl || !zu)
        return fail(p, PLAN_ERR_NOMEM, "plan: out of memory");
    memcpy(u, p->acc, sizeof(double) * CRANE_NU * (size_t)p->N);
    memcpy(lam, p->lam, sizeof(double) * (size_t)p->ncon);
    memcpy(zl, p->mzl, sizeof(double) * (size_t)p->n);
    memcpy(zu, p->mzu, sizeof(double) * (size_t)p->n);
    p->warm_n = p->n;
    p->warm_m = p->ncon;
    p->warm_N = p->N;
    p->warm_T = p->warm_Tf = p->T;
    p->warm_rest = 0;
    p->warm_self = 1;
    p->warm = 1;
    p->iters = 0;
    int ist = 0;
    plan_result r = rebuild ? build(p) : PLAN_OPTIMAL;
    if (r == PLAN_OPTIMAL)
        r = prepare_guess(p);
    if (r == PLAN_OPTIMAL)
        r = run_ipopt(p, &ist);
    p->iters_total += p->iters;
    if (r == PLAN_OPTIMAL)
        r = extract_and_verify(p);
    return r;
}
static plan_result attempt(plan *p, int a, int retries)
{
    p->guess_high = a == 2;
    p->mu_monotone = a == 1;
    /* moves over stacks take a few hundred iterations: no cap for them */
    p->iter_cap = (a == 0 && retries && p->s.nstack == 0 && p->s.max_iter > FIRST_CAP) ? FIRST_CAP : p->s.max_iter;
    if (a > 0)
        p->warm = 0;
    p->iters = 0;
    p->T = p->sway = p->mis = p->viol = NAN;
    p->clear = INFINITY;
    plan_result r = prepare_guess(p);
    int ist = 0;
    if (r == PLAN_OPTIMAL)
        r = run_ipopt(p, &ist);
    p->iters_total += p->iters;
    if (r == PLAN_OPTIMAL)
        r = extract_and_verify(p);
    /* a verified failure of a solved plan: solve again from it
     *   3D sway, skew or landing missed: at half the RK4 step (choose_steps)
     *   the dense re-flight dips below stack_margin between the NLP's
     *   samples: with the NLP's margin raised by the dip (up to 3 times) */
    for (int round = 0; round < 4 && r == PLAN_ERR_CHECK && p->have_sol; round++) {
        int rebuild = 0;
        if (p->check_dyn && plan_is_3d(&p->s) && p->s.integrator == PLAN_INTEGRATOR_RK4 && p->step_div == 1)
            p->step_div = 2;
        else if (p->check_clear && !p->check_dyn && round < 3 && isfinite(p->clear)) {
            p->margin_extra += p->s.stack_margin - p->clear + 2e-3;
            /* skyline strategy: a second dip doubles the samples (the plan
             * passed its corner between them again) */
            if (p->sky_ok && round >= 1 && p->samp_mul == 1) {
                p->samp_mul = 2;
                rebuild = 1;
            }
        } else
            break;
        r = again(p, rebuild);
    }
    return r;
}

/* attempt 0 again from the move's own cold guess, the refinement state of
 * the attempts before (step_div, margin_extra, doubled samples) reset */
static plan_result cold_restart(plan *p, int retry)
{
    p->warm = 0;
    p->step_div = 1;
    p->margin_extra = 0.0;
    plan_result r = PLAN_OPTIMAL;
    if (p->samp_mul != 1) {
        p->samp_mul = 1;
        r = build(p);
    }
    if (r == PLAN_OPTIMAL)
        r = attempt(p, 0, retry);
    return r;
}

/* [plan] stack_plain_first (planar moves over stacks from rest, issue 13):
 * first the move planned without its stacks (the plain move's own cold
 * plan, bit for bit, a few dozen cheap iterations on the small KKT system
 * where the stack NLP takes 20-400 on a large one), taken as this move's
 * plan when it has this NLP's layout and scaling (the same segments: not
 * the plain retries' fifth more) and its dense re-flight passes this move's
 * verification over the stacks (extract_and_verify: the load's underside
 * keeps stack_margin over every stack its footprint overlaps, as every
 * plan). A plan of the move without the stacks that clears them is a plan
 * of the move, and none over the stacks is shorter near it (its T is the
 * optimum of the larger feasible set). Otherwise the stack NLP is solved as
 * before (its start and every attempt unchanged: the same bits). Tried only
 * when the shorter of the end cables is within PLAIN_FIRST_DL of the
 * lowest cable the stacks on the way allow (stack_cable): a plain plan
 * hoists between its end cables, so it passes under a stack higher than
 * both ends. Returns PLAN_OPTIMAL when taken; the plain solve's iterations
 * go into iters_total either way. */
#define PLAIN_FIRST_DL 0.1 /* m: tried only when the shorter end cable is within this of the stacks' (l_req) */
static plan_result plain_first(plan *p)
{
    plan_spec s = p->s;
    s.nstack = 0;
    plan *q = plan_create(&s);
    if (!q)
        return PLAN_ERR_NOMEM;
    plan_result r = plan_status(q) == PLAN_OPTIMAL ? plan_solve(q) : plan_status(q);
    p->iters_total += q->iters;
    p->sim_s += q->sim_s;
    p->verify_s += q->verify_s;
    int ok = r == PLAN_OPTIMAL && q->N == p->N && q->n == p->n && q->na == p->na && q->nu == p->nu &&
             !memcmp(q->A, p->A, sizeof p->A) && !memcmp(q->cu, p->cu, sizeof p->cu) &&
             !memcmp(q->sc, p->sc, sizeof(double) * (size_t)p->n) && q->sT == p->sT;
    if (ok) {
        /* the multipliers (a neighbour's warm start): the plain rows in the
         * same order, the clearance rows' zero */
        int j = 0;
        for (int i = 0; i < p->ncon && ok; i++) {
            if (p->rinfo[3 * i] == ROW_STACK) {
                p->lam[i] = 0.0;
                continue;
            }
            if (j >= q->ncon || memcmp(p->rinfo + 3 * i, q->rinfo + 3 * j, 3 * sizeof(int)))
                ok = 0;
            else
                p->lam[i] = q->lam[j++];
        }
        ok = ok && j == q->ncon;
    }
    if (ok) {
        memcpy(p->zs, q->zs, sizeof(double) * (size_t)p->n);
        memcpy(p->mzl, q->mzl, sizeof(double) * (size_t)p->n);
        memcpy(p->mzu, q->mzu, sizeof(double) * (size_t)p->n);
        p->iters = q->iters;
        r = extract_and_verify(p);
    } else {
        r = PLAN_ERR_SOLVER;
    }
    plan_free(q);
    if (r != PLAN_OPTIMAL) {
        /* not taken: the stack NLP from its own start, as before */
        p->have_sol = 0;
        p->err[0] = 0;
        p->status = PLAN_OPTIMAL;
        p->T = p->sway = p->mis = p->viol = p->skew = NAN;
        p->clear = INFINITY;
        p->check_clear = p->check_dyn = 0;
    }
    return r;
}

plan_result plan_solve(plan *p)
{
    if (p->status == PLAN_ERR_NOMEM || !p->sim)
        return p->status;
    double t0 = rtg_now_s();
    p->status = PLAN_OPTIMAL;
    p->err[0] = 0;
    reset_results(p);
    p->iters_total = 0;
    p->n_rows = p->n_jac = 0;
    p->step_div = 1;
    p->margin_extra = 0.0;
    p->samp_mul = 1;
    p->seg_add = 0;
    p->sr1 = 0;
    plan_result r = precheck(p);
    if (r == PLAN_OPTIMAL)
        r = build(p);
    /* over stacks (planar, from rest): the skyline guess */
    {
        const double *x0 = p->s.x0;
        int rest = 1; /* every axis from rest (3D: the gantry's too) */
        for (int q = 0; q < CRANE_NU; q++)
            rest = rest && x0[CRANE_RATE(q)] == 0;
        p->sky_ok = r == PLAN_OPTIMAL && p->s.nstack > 0 && p->s.stack_strategy == PLAN_STACKS_SKYLINE &&
                    (!plan_is_3d(&p->s) || p->s.stack_skyline_3d) && rest && sky_profile(p);
    }
    int plain_taken = 0;
    if (r == PLAN_OPTIMAL && p->sky_ok && p->s.stack_plain_first && !plan_is_3d(&p->s) &&
        fmin(p->s.x0[CRANE_L], p->s.l1) <= stack_cable(p) + PLAIN_FIRST_DL) {
        plan_result rp = plain_first(p);
        if (rp == PLAN_ERR_NOMEM)
            r = fail(p, rp, "plan: out of memory");
        plain_taken = rp == PLAN_OPTIMAL;
    }
    if (r == PLAN_OPTIMAL && !plain_taken) {
        char first[sizeof p->err];
        plan_result r0 = PLAN_OPTIMAL;
        char tried[640] = ""; /* the attempts tried, for the message (fail: p->err, 1024 in all) */
        int retry = p->s.retries;
        const int warm0 = p->warm;
        const double edge0 = p->s.stack_edge; /* stack_edge_retry changes it for one attempt */
        for (int a = 0; a < 3; a++) {
            if (a == 2 && !(p->s.nstack > 0 || r == PLAN_ERR_INFEASIBLE || r0 == PLAN_ERR_INFEASIBLE))
                break;
            r = attempt(p, a, retry);
            if (r == PLAN_OPTIMAL || r == PLAN_ERR_INPUT || r == PLAN_ERR_NOMEM || !retry)
                break;
            if (a == 0) {
                snprintf(first, sizeof first, "%s", p->err);
                r0 = r;
                if (warm0) {
                    /* the neighbour's start failed: first the start this
                     * move has alone (attempt 0 cold), so that a move never
                     * plans worse in a batch than by itself */
                    r = cold_restart(p, retry);
                    if (r == PLAN_OPTIMAL || r == PLAN_ERR_INPUT || r == PLAN_ERR_NOMEM)
                        break;
                    tried_add(tried, sizeof tried, "from the cold guess (%s after %d iterations)",
                              plan_result_to_string(r), p->iters);
                }
                double e0 = p->s.stack_edge, e1 = p->s.stack_edge_retry;
                if (p->s.nstack > 0 && e1 > 0 && e1 != e0) {
                    /* [plan] stack_edge_retry (moves over stacks, issue 17): the cold guess with
                     * the other relief (cases/yard3d.ini: the moves from bays 0 and 1 fail at 20
                     * and plan at 100, the others plan faster at 20) */
                    p->s.stack_edge = e1;
                    r = cold_restart(p, retry);
                    if (r == PLAN_OPTIMAL || r == PLAN_ERR_INPUT || r == PLAN_ERR_NOMEM)
                        break;
                    p->s.stack_edge = e0;
                    tried_add(tried, sizeof tried, "with stack_edge = %g (%s after %d iterations)", e1,
                              plan_result_to_string(r), p->iters);
                }
            } else {
                tried_add(tried, sizeof tried, "%s (%s after %d iterations)",
                          a == 1 ? "from the cold guess with the monotone barrier update"
                                 : "from a hoist-up, cross, lower guess",
                          plan_result_to_string(r), p->iters);
            }
        }
        p->s.stack_edge = edge0;
        if (r != PLAN_OPTIMAL && r != PLAN_ERR_INPUT && r != PLAN_ERR_NOMEM && retry && p->sky_ok &&
            plan_is_3d(&p->s)) {
            /* a 3D move over stacks that the skyline guess did not solve: attempt 0 from the plain
             * cold guess (the method before stack_skyline_3d), so that no move plans worse with it */
            p->sky_ok = 0;
            r = cold_restart(p, retry);
            p->sky_ok = 1;
            if (r != PLAN_OPTIMAL && r != PLAN_ERR_INPUT && r != PLAN_ERR_NOMEM) {
                tried_add(tried, sizeof tried, "from the plain cold guess (%s after %d iterations)",
                          plan_result_to_string(r), p->iters);
            }
        }
        if (r == PLAN_ERR_SOLVER && retry && stack_mu_capped(p)) {
            /* a planar move over stacks that no attempt solved with the
             * barrier parameter capped: attempt 0 again with Ipopt's own
             * (the method before; y08345 of gen_yard.py's 10,000: 500
             * iterations in each capped attempt, uncapped optimal in 405) */
            p->mu_uncap = 1;
            r = cold_restart(p, retry);
            p->mu_uncap = 0;
            if (r != PLAN_OPTIMAL && r != PLAN_ERR_INPUT && r != PLAN_ERR_NOMEM) {
                tried_add(tried, sizeof tried, "with the barrier parameter uncapped (%s after %d iterations)",
                          plan_result_to_string(r), p->iters);
            }
        }
        for (int last = 0; last < 2 && r == PLAN_ERR_SOLVER && retry && p->s.nstack == 0 && r0 == PLAN_ERR_SOLVER;
             last++) {
            /* a move without stacks that no start solved: BFGS crawls with
             * full steps, mu at its floor and the dual infeasibility stuck
             * (y00043 of `gen_yard.py 120 3`: 1e-3 for hundreds of
             * iterations, whatever the barrier update, history or
             * tolerance). Cold, from the move's own guess: the symmetric
             * rank-one update (optimal in 38 iterations), then a fifth more
             * segments (BFGS: optimal in 115) */
            p->sr1 = last == 0;
            p->seg_add = last == 0 ? 0 : p->s.segments / 5 > 2 ? p->s.segments / 5 : 2;
            p->step_div = 1;
            p->margin_extra = 0.0;
            p->warm = 0;
            r = last == 0 ? PLAN_OPTIMAL : build(p);
            if (r == PLAN_OPTIMAL)
                r = attempt(p, 0, 0);
            if (r != PLAN_OPTIMAL && r != PLAN_ERR_INPUT && r != PLAN_ERR_NOMEM) {
                tried_add(tried, sizeof tried, "with %s (%s after %d iterations)",
                          last == 0 ? "the SR1 update" : "a fifth more segments", plan_result_to_string(r), p->iters);
            }
        }
        if (r != PLAN_OPTIMAL && retry && tried[0] && r != PLAN_ERR_INPUT && r != PLAN_ERR_NOMEM &&
            r != PLAN_ERR_CHECK && r0 != PLAN_ERR_CHECK) {
            /* Every attempt failed in Ipopt: is there a feasible point? */
            double v = phase1(p);
            int feasible = 0; /* a phase-1 solve found a point meeting every constraint */
            if (v <= 10.0 * p->s.constr_tol) {
                feasible = 1;
                /* yes: optimise from it */
                memcpy(p->zg, p->zs, sizeof(double) * (size_t)p->n);
                p->mu_monotone = 0;
                p->iter_cap = p->s.max_iter;
                p->iters = 0;
                int ist = 0;
                r = run_ipopt(p, &ist);
                p->iters_total += p->iters;
                if (r == PLAN_OPTIMAL)
                    r = extract_and_verify(p);
                if (r != PLAN_OPTIMAL) {
                    tried_add(tried, sizeof tried, "from the feasible point a phase-1 solve found (%s)",
                              plan_result_to_string(r));
                }
            } else if (isfinite(v)) {
                /* no: the verdict is infeasible, and checked */
                char where[640] = "";
                describe_stuck(p, where, sizeof where);
                r0 = r = PLAN_ERR_INFEASIBLE;
                snprintf(first, sizeof first,
                         "infeasible: Ipopt: the constraints look infeasible (locally): a feasibility solve (phase 1, "
                         "least squares of the constraint violations from the cold guess) ends with a violation of "
                         "%.3g (scaled)%s; %s",
                         v, where, ipopt_hint(Infeasible_Problem_Detected));
            }
            if (r != PLAN_OPTIMAL && !feasible && !isfinite(v) && r0 == PLAN_ERR_INFEASIBLE) {
                /* every attempt ended "infeasible (locally)" but the phase-1 solve neither
                 * found a feasible point nor converged to an infeasible one: the verdict is
                 * not checked, so it is not reported as infeasible (issue 13) */
                r = PLAN_ERR_SOLVER;
                fail(p, r,
                     "solver failure: Ipopt found no feasible point, but a feasibility solve (phase 1) did not "
                     "confirm that there is none (it did not converge): the move may be feasible; try: raise "
                     "[plan] max_iter or segments, or plan it after a neighbouring move; the first attempt: %s; "
                     "checked by retrying %s",
                     first, tried);
            } else if (r != PLAN_OPTIMAL && feasible && r0 == PLAN_ERR_INFEASIBLE) {
                /* the first attempt said infeasible, but the phase-1 solve found a
                 * feasible point: never report a feasible move as infeasible (issue 13) */
                r = PLAN_ERR_SOLVER;
                fail(p, r,
                     "solver failure: no attempt converged, but the move is feasible (a phase-1 solve found a "
                     "point meeting every constraint; try: raise [plan] max_iter or segments, or plan it after "
                     "a neighbouring move); the first attempt: %s; checked by retrying %s",
                     first, tried);
            } else if (r != PLAN_OPTIMAL) {
                /* report the first attempt's diagnosis, and that it was checked */
                r = r0;
                fail(p, r, "%s; checked by retrying %s", first, tried);
            }
        } else if (r != PLAN_OPTIMAL && retry && tried[0] && r != PLAN_ERR_INPUT && r != PLAN_ERR_NOMEM) {
            r = r0;
            fail(p, r, "%s; checked by retrying %s", first, tried);
        }
    }
    p->warm = 0;
    p->iters = p->iters_total;
    p->solve_s = rtg_now_s() - t0;
    p->status = r;
    return r;
}

/* ------------------------------------------------------------------ */
/* Phase 1: is there a feasible point at all?                          */
/* ------------------------------------------------------------------ */
/* Least squares of the constraint violations (scaled rows), under the
 * variable bounds, no constraints: f = 1/2 sum_r v_r^2 with v_r = g_r - gL_r
 * on equality rows and the excess over a violated bound on inequality rows
 * (a smooth squared hinge). Its minimum is zero exactly when the NLP has a
 * feasible point (locally): the check behind an infeasible verdict. */
static double p1_viol(const plan *p, int r, double *sgn)
{
    double g = p->gc[r], lo = p->gL[r], hi = p->gU[r];
    *sgn = 1.0;
    if (lo == hi)
        return g - lo;
    if (g < lo) {
        *sgn = 1.0;
        return g - lo;
    }
    if (g > hi)
        return g - hi;
    return 0.0;
}

static Bool p1_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr ud)
{
    (void)n; (void)new_x;
    plan *p = ud;
    if (!ensure_at(p, x, 0))
        return FALSE;
    double f = 0, sg;
    for (int r = 0; r < p->ncon; r++) {
        double v = p1_viol(p, r, &sg);
        f += 0.5 * v * v;
    }
    *obj = f;
    return TRUE;
}

static Bool p1_grad(Index n, Number *x, Bool new_x, Number *grad, UserDataPtr ud)
{
    (void)new_x;
    plan *p = ud;
    if (!ensure(p, x))
        return FALSE;
    memset(grad, 0, sizeof(double) * (size_t)n);
    double sg;
    for (int e = 0; e < p->nnz; e++) {
        double v = p1_viol(p, p->irow[e], &sg);
        if (v != 0.0)
            grad[p->jcol[e]] += v * p->jc[e];
    }
    return TRUE;
}

static Bool p1_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr ud)
{
    (void)n; (void)x; (void)new_x; (void)m; (void)g; (void)ud;
    return TRUE;
}

static Bool p1_jac(Index n, Number *x, Bool new_x, Index m, Index nele, Index *iRow, Index *jCol, Number *values,
                   UserDataPtr ud)
{
    (void)n; (void)x; (void)new_x; (void)m; (void)nele; (void)iRow; (void)jCol; (void)values; (void)ud;
    return TRUE;
}

/* Runs phase 1 from the cold guess; the result is left in p->zs. Returns the
 * largest scaled violation reached (NaN if the solve could not run or did
 * not converge: then it proves nothing either way, unless it reached a
 * feasible point). */
static double phase1(plan *p)
{
    p->warm = 0;
    p->guess_high = 0;
    if (prepare_guess(p) != PLAN_OPTIMAL)
        return NAN;
    pthread_mutex_lock(&ipopt_lock);
    IpoptProblem nlp = CreateIpoptProblem(p->n, p->xL, p->xU, 0, NULL, NULL, 0, 0, 0, p1_f, p1_g, p1_grad, p1_jac, cb_no_h);
    if (!nlp) {
        pthread_mutex_unlock(&ipopt_lock);
        return NAN;
    }
    add_str(nlp, "sb", "yes");
    add_int(nlp, "print_level", p->s.print_level);
    add_str(nlp, "hessian_approximation", "limited-memory");
    add_str(nlp, "nlp_scaling_method", "none");
    /* stationarity of the least squares: at a feasible point f = 0, at an
     * infeasible local minimum the gradient J^T v vanishes with v > 0 */
    add_num(nlp, "tol", 1e-12);
    add_num(nlp, "acceptable_tol", 1e-9);
    add_int(nlp, "acceptable_iter", 10);
    add_int(nlp, "max_iter", p->s.max_iter < 300 ? p->s.max_iter : 300);
    add_num(nlp, "nlp_lower_bound_inf", -INF_BOUND);
    add_num(nlp, "nlp_upper_bound_inf", INF_BOUND);
    SetIntermediateCallback(nlp, cb_iter);
    p->trial_full = 1;
    memcpy(p->zs, p->zg, sizeof(double) * (size_t)p->n);
    double obj = 0;
    p->iters = 0;
    plan_ipopt_clock_fast(1); /* (no [plan] ipopt options here) */
    plan_mumps_skip_save_size(1);
    enum ApplicationReturnStatus st = IpoptSolve(nlp, p->zs, NULL, &obj, NULL, p->mzl, p->mzu, p);
    plan_mumps_skip_save_size(0);
    plan_ipopt_clock_fast(0);
    FreeIpoptProblem(nlp);
    pthread_mutex_unlock(&ipopt_lock);
    p->iters_total += p->iters;
    if (!compute(p, p->zs))
        return NAN;
    double worst = 0, sg;
    for (int r = 0; r < p->ncon; r++)
        worst = fmax(worst, fabs(p1_viol(p, r, &sg)));
    memset(p->mzl, 0, sizeof(double) * (size_t)p->n);
    memset(p->mzu, 0, sizeof(double) * (size_t)p->n);
    if (worst > 10.0 * p->s.constr_tol && st != Solve_Succeeded && st != Solved_To_Acceptable_Level)
        return NAN;
    return worst;
}

/* ------------------------------------------------------------------ */
/* Outputs                                                             */
/* ------------------------------------------------------------------ */
static int csv_row(void *user, const crane_sample *smp)
{
    crane_csv_row_gantry((FILE *)user, smp);
    return 0;
}

plan_result plan_write_csv(plan *p, FILE *f)
{
    crane_csv_header_gantry(f);
    return plan_trajectory(p, csv_row, f);
}

int plan_skew_note(const plan *p, char *buf, size_t len)
{
    if (!(p->skew_wait > 0)) {
        if (len)
            buf[0] = 0;
        return 0;
    }
    snprintf(buf, len,
             "the start's skew is steered by no driven axis (no gantry yaw): %.3g deg left at T = %.4g s; the plan "
             "holds at the end, drives at rest, %.3g s for the damping (estimated %.3g s from the decay rate; "
             "re-flown: %.3g deg after the hold, move.skew_tolerance_deg = %g), ready at %.4g s",
             p->skew_T * 180.0 / M_PI, p->T, p->skew_wait, p->skew_wait_est, p->skew * 180.0 / M_PI,
             p->s.skew_tolerance * 180.0 / M_PI, p->T + p->skew_wait);
    return 1;
}

void plan_write_json(const plan *p, FILE *f, const char *status_text)
{
    rtg_json j;
    rtg_json_init(&j, f);
    rtg_json_object(&j, NULL);
    rtg_json_str(&j, "status",
                 status_text ? status_text : (p->status == PLAN_OPTIMAL ? "optimal" : plan_result_to_string(p->status)));
    if (p->status != PLAN_OPTIMAL)
        rtg_json_str(&j, "message", p->err);
    rtg_json_num(&j, "T", p->T, 10);
    rtg_json_num(&j, "T_rigid", p->T_rigid, 10);
    rtg_json_num(&j, "residual_sway_m", p->sway, 10);
    if (plan_is_3d(&p->s) || p->skew_wait > 0)
        rtg_json_num(&j, "residual_skew_deg", p->skew * 180.0 / M_PI, 10);
    if (p->skew_wait > 0) {
        /* the plan holds at the end for the damping of a skew nothing steers */
        rtg_json_num(&j, "skew_at_T_deg", p->skew_T * 180.0 / M_PI, 10);
        rtg_json_num(&j, "skew_wait_s", p->skew_wait, 10);
        rtg_json_num(&j, "skew_wait_estimate_s", p->skew_wait_est, 10);
        rtg_json_num(&j, "T_ready", p->T + p->skew_wait, 10);
        char note[512];
        plan_skew_note(p, note, sizeof note);
        rtg_json_str(&j, "note", note);
    }
    rtg_json_num(&j, "misalignment_m", p->mis, 10);
    if (p->s.nstack > 0)
        rtg_json_num(&j, "min_stack_clearance_m", p->clear, 10);
    rtg_json_num(&j, "limit_excess", p->viol, 10);
    rtg_json_int(&j, "segments", p->N);
    rtg_json_int(&j, "iterations", p->iters);
    rtg_json_num(&j, "solve_s", p->solve_s, 10);
    rtg_json_end(&j);
}

static void write_profile(FILE *f, const char *key, const plan *p, int q)
{
    fprintf(f, "%s = ", key);
    for (int k = 0; k < p->N; k++)
        fprintf(f, "%s%.17g for %.17g", k ? ", " : "", p->acc[k * CRANE_NU + q], p->tau);
    fputc('\n', f);
}

void plan_write_case(const plan *p, FILE *f)
{
    const plan_spec *s = &p->s;
    const crane_params *P = &s->params;
    const crane_limits *L = &s->limits;
    static const char *hoist[] = {"none", "quadratic", "exact"};
    fprintf(f, "# Replay of a time-optimal plan (rtg plan): T = %.17g s, N = %d segments of %.17g s.\n", p->T, p->N,
            p->tau);
    fprintf(f, "# 'rtg simulate' on this file re-flies the plan from its start state.\n\n");
    fprintf(f, "[crane]\nwidth = %.17g\nlength = %.17g\nmass = %.17g\ninertia = %.17g\n", P->a, P->b, P->m_s, P->I_s);
    fprintf(f, "damping_r = %.17g\ndamping_alpha = %.17g\ndamping_theta = %.17g\n", P->D_r, P->D_alpha, P->D_theta);
    fprintf(f, "trolley_height = %.17g\nhoist_model = %s\ng = %.17g\n\n", P->z_T,
            (unsigned)P->hoist < 3 ? hoist[P->hoist] : "none", P->g);
    fprintf(f, "[limits]\ntrolley_acc = %.17g\ntrolley_vel = %.17g\nhoist_acc = %.17g\nhoist_vel = %.17g\n",
            L->acc[CRANE_X_T], L->vel[CRANE_X_T], L->acc[CRANE_L], L->vel[CRANE_L]);
    if (plan_is_3d(s))
        fprintf(f, "gantry_acc = %.17g\ngantry_vel = %.17g\nyaw_acc_deg = %.17g\nyaw_vel_deg = %.17g\n", L->acc[CRANE_X_V],
                L->vel[CRANE_X_V], L->acc[CRANE_THETA_V] * 180.0 / M_PI, L->vel[CRANE_THETA_V] * 180.0 / M_PI);
    fprintf(f, "cable_min = %.17g\ncable_max = %.17g\ntrolley_min = %.17g\ntrolley_max = %.17g\n\n", L->cable_min,
            L->cable_max, L->trolley_min, L->trolley_max);
    fprintf(f, "[initial]\nx_v = %.17g\ny_v = %.17g\nx_T = %.17g\nl = %.17g\nr_x = %.17g\nr_y = %.17g\n",
            s->x0[CRANE_X_V], s->x0[CRANE_Y_V], s->x0[CRANE_X_T], s->x0[CRANE_L], s->x0[CRANE_R_X], s->x0[CRANE_R_Y]);
    fprintf(f, "theta_s_deg = %.17g\n", s->x0[CRANE_THETA_S] * 180.0 / M_PI);
    int d3 = plan_is_3d(s);
    if (d3 || s->x0[CRANE_THETA_V] != 0)
        fprintf(f, "theta_v_deg = %.17g\n", s->x0[CRANE_THETA_V] * 180.0 / M_PI);
    static const char *rate[] = {"v_x_v", "v_y_v", "v_theta_v_deg", "v_x_T", "v_l", "v_r_x", "v_r_y", "v_theta_s_deg"};
    for (int q = 0; q < CRANE_NQ; q++)
        if (s->x0[CRANE_RATE(q)] != 0)
            fprintf(f, "%s = %.17g\n", rate[q],
                    s->x0[CRANE_RATE(q)] * (q == CRANE_THETA_V || q == CRANE_THETA_S ? 180.0 / M_PI : 1.0));
    fprintf(f, "\n[inputs]\n");
    write_profile(f, "x_T", p, CRANE_X_T);
    write_profile(f, "l", p, CRANE_L);
    if (d3) {
        static const char *const gk[3] = {"x_v", "y_v", "theta_v_deg"};
        for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++)
            if (plan_drives(s, q)) {
                /* theta_v_deg: the profile in deg/s^2 */
                fprintf(f, "%s = ", gk[q]);
                double sc = q == CRANE_THETA_V ? 180.0 / M_PI : 1.0;
                for (int k = 0; k < p->N; k++)
                    fprintf(f, "%s%.17g for %.17g", k ? ", " : "", p->acc[k * CRANE_NU + q] * sc, p->tau);
                fputc('\n', f);
            }
    }
    fprintf(f, "\n[move]\ntarget = %.17g\nd0 = %.17g\ncable_start = %.17g\ncable_end = %.17g\n", s->target,
            s->x0[CRANE_X_V] + s->x0[CRANE_X_T] - s->target, s->x0[CRANE_L], s->l1);
    fprintf(f, "landing_tolerance = %.17g\nsway_tolerance = %.17g\n", s->landing_tolerance, s->sway_tolerance);
    if (d3)
        fprintf(f, "gantry_d0 = %.17g\ntarget_y = %.17g\ntheta_v_end_deg = %.17g\nskew_tolerance_deg = %.17g\n",
                s->x0[CRANE_X_V] - plan_end_of(s, CRANE_X_V), s->target_y, plan_end_of(s, CRANE_THETA_V) * 180.0 / M_PI,
                s->skew_tolerance * 180.0 / M_PI);
    fputc('\n', f);
    fprintf(f, "[sim]\nt_end = %.17g\ndt_out = %.17g\nrtol = %.17g\natol = %.17g\n", p->T, s->dt_out, s->check_rtol,
            s->check_atol);
}

/* ------------------------------------------------------------------ */
/* Derivative check                                                    */
/* ------------------------------------------------------------------ */
/* the point the checks differentiate at: the solution (or the guess), each
 * free unknown moved by up to perturb of max(1, |z|) from a fixed-seed
 * generator (*seed, advanced), inside its bounds: a generic point near the
 * guess (the range rows have kinks at u = 0 in coasts, which a guess hits
 * exactly) */
static void check_point(const plan *p, double *z, double perturb, unsigned long long *seed)
{
    const int n = p->n;
    memcpy(z, p->have_sol ? p->zs : p->zg, sizeof(double) * (size_t)n);
    for (int j = 0; j < n && perturb > 0; j++) {
        *seed = *seed * 6364136223846793005ULL + 1442695040888963407ULL;
        double rnd = (double)(*seed >> 11) / 9007199254740992.0 * 2.0 - 1.0;
        if (p->xL[j] < p->xU[j]) {
            double v = z[j] + perturb * rnd * fmax(1.0, fabs(z[j]));
            if (v < p->xL[j]) v = p->xL[j];
            if (v > p->xU[j]) v = p->xU[j];
            z[j] = v;
        }
    }
}

plan_result plan_check_jacobian(plan *p, double h, double perturb, double *max_err, int *worst_row, int *worst_col)
{
    plan_result r = PLAN_OPTIMAL;
    if (!p->have_guess && !p->have_sol) {
        r = precheck(p);
        if (r == PLAN_OPTIMAL)
            r = build(p);
        if (r == PLAN_OPTIMAL)
            r = prepare_guess(p);
        if (r != PLAN_OPTIMAL)
            return r;
    }
    const int n = p->n, m = p->ncon;
    double *z = rtg_malloc(sizeof(double) * (size_t)n), *J = rtg_calloc((size_t)n * m, sizeof(double));
    double *gp = rtg_malloc(sizeof(double) * (size_t)m), *gm = rtg_malloc(sizeof(double) * (size_t)m);
    if (!z || !J || !gp || !gm) {
        rtg_free(z); rtg_free(J); rtg_free(gp); rtg_free(gm);
        return fail(p, PLAN_ERR_NOMEM, "plan: out of memory");
    }
    unsigned long long seed = 12345;
    check_point(p, z, perturb, &seed);
    /* keep the point strictly inside the time bounds */
    if (!compute(p, z)) {
        rtg_free(z); rtg_free(J); rtg_free(gp); rtg_free(gm);
        return fail(p, PLAN_ERR_SOLVER, "plan: evaluation failed at the check point");
    }
    for (int e = 0; e < p->nnz; e++)
        J[(size_t)p->irow[e] * n + p->jcol[e]] += p->jc[e];
    double worst = 0;
    int wr = -1, wc = -1;
    for (int j = 0; j < n && r == PLAN_OPTIMAL; j++) {
        if (p->xL[j] == p->xU[j])
            continue; /* fixed variable: Ipopt never moves it */
        double hj = h * fmax(1.0, fabs(z[j])), zj = z[j];
        z[j] = zj + hj;
        if (!compute(p, z))
            r = fail(p, PLAN_ERR_SOLVER, "plan: evaluation failed in the FD check");
        memcpy(gp, p->gc, sizeof(double) * (size_t)m);
        z[j] = zj - hj;
        if (r == PLAN_OPTIMAL && !compute(p, z))
            r = fail(p, PLAN_ERR_SOLVER, "plan: evaluation failed in the FD check");
        memcpy(gm, p->gc, sizeof(double) * (size_t)m);
        z[j] = zj;
        for (int i = 0; i < m && r == PLAN_OPTIMAL; i++) {
            double fd = (gp[i] - gm[i]) / (2 * hj), an = J[(size_t)i * n + j];
            double err = fabs(fd - an) / fmax(fabs(an), 1.0);
            if (err > worst) {
                worst = err;
                wr = i;
                wc = j;
            }
        }
    }
    p->cvalid = 0;
    rtg_free(z); rtg_free(J); rtg_free(gp); rtg_free(gm);
    if (max_err)
        *max_err = worst;
    if (worst_row)
        *worst_row = wr;
    if (worst_col)
        *worst_col = wc;
    return r;
}

/* The Hessian of the Lagrangian (stack_hessian = exact) against central
 * differences of the full Lagrangian's gradient, grad f + J^T lambda, from
 * the objective and the forward-sensitivity Jacobian (compute; independent
 * of the adjoint that cb_h differentiates), at the perturbed guess as
 * plan_check_jacobian, lambda pseudo-random in [-1, 1], obj_factor 1. Every
 * entry of the n x n matrix counts (one outside the declared structure is
 * compared with 0). *max_err: the largest |H - FD| / max(1, |FD|). */
plan_result plan_check_hessian(plan *p, double h, double perturb, double *max_err, int *worst_row, int *worst_col,
                               int *nnz)
{
    plan_result r = PLAN_OPTIMAL;
    if (!p->have_guess && !p->have_sol) {
        r = precheck(p);
        if (r == PLAN_OPTIMAL)
            r = build(p);
        if (r == PLAN_OPTIMAL)
            r = prepare_guess(p);
        if (r != PLAN_OPTIMAL)
            return r;
    }
    if (!p->hess)
        return fail(p, PLAN_ERR_INPUT, "plan: this move has no Hessian (stack_hessian = exact: planar, over stacks, rk4)");
    const int n = p->n, m = p->ncon;
    double *z = rtg_malloc(sizeof(double) * (size_t)n), *H = rtg_calloc((size_t)n * n, sizeof(double));
    double *lam = rtg_malloc(sizeof(double) * (size_t)m), *val = rtg_malloc(sizeof(double) * (size_t)p->hnnz);
    double *gp = rtg_malloc(sizeof(double) * (size_t)n), *gm = rtg_malloc(sizeof(double) * (size_t)n);
    double *fg = rtg_malloc(sizeof(double) * (size_t)n);
    if (!z || !H || !lam || !val || !gp || !gm || !fg) {
        rtg_free(z); rtg_free(H); rtg_free(lam); rtg_free(val); rtg_free(gp); rtg_free(gm); rtg_free(fg);
        return fail(p, PLAN_ERR_NOMEM, "plan: out of memory");
    }
    unsigned long long seed = 12345;
    check_point(p, z, perturb, &seed);
    for (int i = 0; i < m; i++) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        lam[i] = (double)(seed >> 11) / 9007199254740992.0 * 2.0 - 1.0;
    }
    if (!hess_fd(p, z, lam)) {
        r = fail(p, PLAN_ERR_SOLVER, "plan: the Hessian's evaluation failed at the check point");
    } else {
        hess_walk(p, 1, 1.0, val);
        for (int e = 0; e < p->hnnz; e++) {
            H[(size_t)p->hrow[e] * n + p->hcol[e]] += val[e];
            if (p->hrow[e] != p->hcol[e])
                H[(size_t)p->hcol[e] * n + p->hrow[e]] += val[e];
        }
    }
    double worst = 0;
    int wr = -1, wc = -1;
    for (int j = 0; j < n && r == PLAN_OPTIMAL; j++) {
        if (p->xL[j] == p->xU[j])
            continue; /* fixed variable: Ipopt never moves it */
        double hj = h * fmax(1.0, fabs(z[j])), zj = z[j];
        for (int sd = 0; sd < 2 && r == PLAN_OPTIMAL; sd++) {
            double *gl = sd ? gm : gp;
            z[j] = zj + (sd ? -hj : hj);
            if (!compute(p, z)) {
                r = fail(p, PLAN_ERR_SOLVER, "plan: evaluation failed in the FD check");
                break;
            }
            objective(p, z, fg);
            lag_grad(p, p->jc, lam, gl);
            for (int i = 0; i < n; i++)
                gl[i] += fg[i];
        }
        z[j] = zj;
        for (int i = 0; i < n && r == PLAN_OPTIMAL; i++) {
            if (p->xL[i] == p->xU[i])
                continue;
            double fd = (gp[i] - gm[i]) / (2 * hj), an = H[(size_t)i * n + j];
            double err = fabs(fd - an) / fmax(fabs(fd), 1.0);
            if (err > worst) {
                worst = err;
                wr = i;
                wc = j;
            }
        }
    }
    p->cvalid = 0;
    if (nnz)
        *nnz = p->hnnz;
    rtg_free(z); rtg_free(H); rtg_free(lam); rtg_free(val); rtg_free(gp); rtg_free(gm); rtg_free(fg);
    if (max_err)
        *max_err = worst;
    if (worst_row)
        *worst_row = wr;
    if (worst_col)
        *worst_col = wc;
    return r;
}
