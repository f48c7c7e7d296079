/* track3d.c: the tracking controller on 3D moves (issue 17).
 *
 * Task: a plan of planner/plan.h that drives any of gantry X (x_v), gantry
 * Y (y_v), gantry yaw (theta_v), trolley (x_T) and hoist (l), flown by the
 * flight core on the full model (fz_task.full: every state active, the
 * plan's hoist_model), landing on the container at (target, target_y) with
 * the heading theta_v1 of the plan's end: |eps_x|, |eps_y| <= the landing
 * tolerance and |skew| = |theta_v + theta_s - theta_v1| <= 0.24 deg.
 *
 * Reference (tune_ref3): the plan's piecewise-constant accelerations of all
 * five motored axes in closed form, the swing in both directions (r_x,
 * r_y) and the skew theta_s with their rates sampled by plan_trajectory
 * (every <= 0.01 s at the check tolerance) and interpolated by cubic
 * Hermite; after T held, the hoist creeping on as in track.c
 * (TUNE_CREEP_SPEED, TUNE_CREEP_ACC).
 *
 * Channels, every period T_c, all through ONE tracking rule base (the 2D
 * controller's FLL: dT(ex, ev), dS(es, esd), dl(el, evl)):
 *   trolley + hoist  exactly the 2D law of track.c (feed-forward, dT + dS
 *                    on the trolley about the wind offset, dl on the hoist),
 *                    the swing r_x in the vehicle frame;
 *   gantry Y (y_v)   the same rule base along Y, on the swing r_y, its
 *                    inputs divided and its outputs multiplied by
 *                    k = A_gantry / A_trolley (the acceleration limits): on
 *                    the linear pendulum, lengths, speeds and accelerations
 *                    scaled by k are the same motion, so a gantry-only move
 *                    is the trolley-only move at the gantry's limits
 *                    (symmetry; k = 1 at the thesis's limits);
 *   gantry X (x_v)   the same rule base, position tracking only (dT; the
 *                    trolley damps r_x);
 *   yaw (theta_v)    the same rule base on the yaw's tracking error and
 *                    the skew: with theta_s'' = -w^2 theta_s - D theta_s' +
 *                    B theta_v'' (w^2, D, B from the model's exact Jacobian
 *                    at the sensed state, crane_rhs_jac; B ~ -1), s =
 *                    theta_s / (-B) follows the pendulum's equation with
 *                    theta_v'' in place of the trolley's acceleration, and
 *                    the inputs are scaled by k = A_yaw / A_trolley as for
 *                    the gantry.
 * The gantry's and the yaw's channels may run a different engine of the
 * same structure (tune_fly3d's e_gantry: the 3D tuning's, cases/tuned3d.fll)
 * than the trolley's and the hoist's (the 2D controller, cases/tuned.fll).
 * Observers: track.c's (swing error, its rate, a steady disturbance; the
 *   poles obs_bandwidth, obs_disturbance; corrected when the camera gives a
 *   new sample), one per channel (r_x, r_y, theta_s), each predicted with
 *   the drives' real accelerations (encoder speed differences) expressed in
 *   the vehicle frame (the trolley's X acceleration x_T'' + x_v'' cos
 *   theta_v + y_v'' sin theta_v, its Y acceleration -x_v'' sin theta_v +
 *   y_v'' cos theta_v + x_T theta_v''), the measured swing the camera's
 *   (x_s - X_T, y_s - Y_T) turned into the vehicle frame, the skew the
 *   camera's theta_s. The swing's damping in the prediction is the
 *   model's: radial D_r, tangential D_alpha (model/crane.c), about the
 *   observed swing r_ref + e (the error's damping is D_alpha, not D_r,
 *   across a swing the gantry's travel holds).
 * Drive gains: track.c's least squares per drive (trolley, hoist, gantry
 *   X, Y, yaw), clamped to [0.7, 1.4].
 * Not in 3D (rejected): damp_adapt, camera_delay, camera_delay_max, replan, replan_deficit;
 *   plan margins (the reference is the time-optimal plan). Not in 3D either:
 *   issue 16's touch-down braking curve (touchdown_speed, a 2D default: the
 *   3D hoist channel lowers as the plan and the creep say).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tune_impl.h"

struct tune_ref3 {
    plan_spec spec;     /* the plan's problem */
    crane_limits act;   /* actuator limits (the loop saturates to these) */
    double T, tau, T_true;
    int nseg;
    double *a;          /* [nseg * CRANE_NU] accelerations */
    double *q, *v;      /* [(nseg + 1) * CRANE_NU] motored positions and rates at the segment starts */
    int ns;
    double *ts;         /* [ns] */
    double *sw;         /* [ns * 6]: r_x, r_y, theta_s, r_x', r_y', theta_s' */
    double ps_T[3];     /* planned spreader at T */
    int have_end;
    double target_y, target_theta;
};

enum { SW_RX, SW_RY, SW_TH, SW_N = 6 };

typedef struct col3 {
    tune_ref3 *r;
    int cap, fail;
} col3;

static int col3_sample(void *user, const crane_sample *smp)
{
    col3 *c = user;
    tune_ref3 *r = c->r;
    if (r->ns > 0 && smp->t <= r->ts[r->ns - 1])
        return 0;
    if (r->ns == c->cap) {
        int cap = c->cap ? 2 * c->cap : 4096;
        double *a = rtg_realloc(r->ts, sizeof(double) * (size_t)cap);
        if (a) r->ts = a;
        double *b = a ? rtg_realloc(r->sw, sizeof(double) * (size_t)cap * SW_N) : NULL;
        if (b) r->sw = b;
        if (!b) {
            c->fail = 1;
            return 1;
        }
        c->cap = cap;
    }
    r->ts[r->ns] = smp->t;
    double *w = r->sw + (size_t)r->ns * SW_N;
    w[0] = smp->x[CRANE_R_X];
    w[1] = smp->x[CRANE_R_Y];
    w[2] = smp->x[CRANE_THETA_S];
    w[3] = smp->x[CRANE_RATE(CRANE_R_X)];
    w[4] = smp->x[CRANE_RATE(CRANE_R_Y)];
    w[5] = smp->x[CRANE_RATE(CRANE_THETA_S)];
    r->ns++;
    return 0;
}

void tune_ref3_free(tune_ref3 *r)
{
    if (!r)
        return;
    rtg_free(r->a);
    rtg_free(r->q);
    rtg_free(r->v);
    rtg_free(r->ts);
    rtg_free(r->sw);
    rtg_free(r);
}

tune_result tune_ref3_create(plan *p, tune_ref3 **out, char *err, size_t errlen)
{
    *out = NULL;
    double tau = 0.0;
    const double *acc = NULL;
    int n = plan_get_controls(p, &tau, &acc);
    if (n <= 0 || !(tau > 0.0)) {
        snprintf(err, errlen, "tune_ref3_create: the plan is not solved");
        return TUNE_ERR_INPUT;
    }
    tune_ref3 *r = rtg_calloc(1, sizeof *r);
    if (!r)
        goto nomem;
    r->spec = *plan_get_spec(p);
    r->act = r->spec.limits;
    r->T_true = NAN;
    r->nseg = n;
    r->tau = tau;
    r->T = tau * n;
    r->a = rtg_malloc(sizeof(double) * (size_t)n * CRANE_NU);
    r->q = rtg_malloc(sizeof(double) * (size_t)(n + 1) * CRANE_NU);
    r->v = rtg_malloc(sizeof(double) * (size_t)(n + 1) * CRANE_NU);
    if (!r->a || !r->q || !r->v)
        goto nomem;
    for (int i = 0; i < CRANE_NU; i++) {
        r->q[i] = r->spec.x0[i];
        r->v[i] = r->spec.x0[CRANE_RATE(i)];
    }
    for (int k = 0; k < n; k++)
        for (int i = 0; i < CRANE_NU; i++) {
            double a = acc[k * CRANE_NU + i];
            r->a[k * CRANE_NU + i] = a;
            r->q[(k + 1) * CRANE_NU + i] = r->q[k * CRANE_NU + i] + r->v[k * CRANE_NU + i] * tau + 0.5 * a * tau * tau;
            r->v[(k + 1) * CRANE_NU + i] = r->v[k * CRANE_NU + i] + a * tau;
        }
    col3 col = {r, 0, 0};
    plan_result pr = plan_trajectory(p, col3_sample, &col);
    if (col.fail)
        goto nomem;
    if (pr != PLAN_OPTIMAL || r->ns < 2) {
        snprintf(err, errlen, "tune_ref3_create: %s", plan_error(p));
        tune_ref3_free(r);
        return TUNE_ERR_PLAN;
    }
    tune_ref3_eval(r, r->T, NULL, NULL, NULL, r->ps_T);
    r->have_end = 1;
    r->target_theta = plan_end_of(&r->spec, CRANE_THETA_V);
    r->target_y = isnan(r->spec.target_y) ? r->ps_T[1] : r->spec.target_y;
    *out = r;
    return TUNE_OK;
nomem:
    tune_ref3_free(r);
    snprintf(err, errlen, "out of memory");
    return TUNE_ERR_NOMEM;
}

static tune_result plan3(const plan_spec *s0, tune_ref3 **out, plan **keep, char *err, size_t errlen)
{
    plan_spec s = *s0;
    if (!(s.dt_out > 0.0) || s.dt_out > 0.01)
        s.dt_out = 0.01;
    s.print_level = 0;
    plan *p = plan_create(&s);
    if (!p) {
        snprintf(err, errlen, "out of memory");
        return TUNE_ERR_NOMEM;
    }
    plan_result pr = plan_status(p);
    if (pr == PLAN_OPTIMAL)
        pr = plan_solve(p);
    if (pr != PLAN_OPTIMAL) {
        snprintf(err, errlen, "plan: %s", plan_error(p));
        plan_free(p);
        return pr == PLAN_ERR_NOMEM ? TUNE_ERR_NOMEM : pr == PLAN_ERR_INPUT ? TUNE_ERR_INPUT : TUNE_ERR_PLAN;
    }
    tune_result tr = out ? tune_ref3_create(p, out, err, errlen) : TUNE_OK;
    if (keep && tr == TUNE_OK)
        *keep = p;
    else
        plan_free(p);
    return tr;
}

tune_result tune_ref3_plan_margin(const plan_spec *spec, double m_trolley, double m_hoist, double m_gantry,
                                  tune_ref3 **out, char *err, size_t errlen)
{
    *out = NULL;
    if (!(m_trolley > 0.0 && m_trolley <= 1.0) || !(m_hoist > 0.0 && m_hoist <= 1.0) ||
        !(m_gantry > 0.0 && m_gantry <= 1.0)) {
        snprintf(err, errlen, "plan margins must be in (0, 1], got %g, %g and %g", m_trolley, m_hoist, m_gantry);
        return TUNE_ERR_INPUT;
    }
    plan_spec s = *spec;
    const double m[CRANE_NU] = {m_gantry, m_gantry, m_gantry, m_trolley, m_hoist};
    for (int i = 0; i < CRANE_NU; i++) {
        s.limits.acc[i] *= m[i];
        s.limits.vel[i] *= m[i];
    }
    tune_result tr = plan3(&s, out, NULL, err, errlen);
    if (tr != TUNE_OK)
        return tr;
    (*out)->act = spec->limits;
    if (m_trolley == 1.0 && m_hoist == 1.0 && m_gantry == 1.0) {
        (*out)->T_true = (*out)->T;
    } else {
        plan *p = NULL; /* the true time optimum, for the report */
        tr = plan3(spec, NULL, &p, err, errlen);
        if (tr != TUNE_OK) {
            tune_ref3_free(*out);
            *out = NULL;
            return tr;
        }
        (*out)->T_true = plan_get_T(p);
        plan_free(p);
    }
    return TUNE_OK;
}

tune_result tune_ref3_plan(const plan_spec *spec, tune_ref3 **out, char *err, size_t errlen)
{
    return tune_ref3_plan_margin(spec, 1.0, 1.0, 1.0, out, err, errlen);
}

double tune_ref3_T(const tune_ref3 *r) { return r->T; }
double tune_ref3_T_true(const tune_ref3 *r) { return r->T_true; }
const plan_spec *tune_ref3_spec(const tune_ref3 *r) { return &r->spec; }

void tune_ref3_eval(const tune_ref3 *r, double t, double q[CRANE_NU], double v[CRANE_NU], double sw[6], double ps[3])
{
    double Q[CRANE_NU], V[CRANE_NU], W[SW_N];
    int n = r->nseg;
    if (t >= r->T) {
        for (int i = 0; i < CRANE_NU; i++) {
            Q[i] = r->q[n * CRANE_NU + i];
            V[i] = r->v[n * CRANE_NU + i];
        }
        double s = t - r->T, vc = TUNE_CREEP_SPEED, ac = TUNE_CREEP_ACC, s1 = vc / ac;
        Q[CRANE_L] += s <= s1 ? 0.5 * ac * s * s : 0.5 * ac * s1 * s1 + vc * (s - s1);
        V[CRANE_L] += s <= s1 ? ac * s : vc;
        const double *w = r->sw + (size_t)(r->ns - 1) * SW_N;
        for (int j = 0; j < 3; j++) {
            W[j] = w[j];
            W[3 + j] = 0.0;
        }
    } else {
        if (t < 0.0)
            t = 0.0;
        int k = (int)(t / r->tau);
        if (k >= n)
            k = n - 1;
        double s = t - k * r->tau;
        for (int i = 0; i < CRANE_NU; i++) {
            double a = r->a[k * CRANE_NU + i], v0 = r->v[k * CRANE_NU + i];
            Q[i] = r->q[k * CRANE_NU + i] + v0 * s + 0.5 * a * s * s;
            V[i] = v0 + a * s;
        }
        int lo = 0, hi = r->ns - 1;
        if (t >= r->ts[hi]) {
            memcpy(W, r->sw + (size_t)hi * SW_N, sizeof W);
        } else {
            while (hi - lo > 1) {
                int mid = (lo + hi) / 2;
                if (r->ts[mid] <= t)
                    lo = mid;
                else
                    hi = mid;
            }
            double h = r->ts[hi] - r->ts[lo], u = (t - r->ts[lo]) / h, u2 = u * u, u3 = u2 * u;
            const double *a = r->sw + (size_t)lo * SW_N, *b = r->sw + (size_t)hi * SW_N;
            for (int j = 0; j < 3; j++) {
                double y0 = a[j], y1 = b[j], m0 = a[3 + j] * h, m1 = b[3 + j] * h;
                W[j] = (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * y1 + (u3 - u2) * m1;
                W[3 + j] = ((6 * u2 - 6 * u) * y0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * y1 +
                            (3 * u2 - 2 * u) * m1) / h;
            }
        }
    }
    if (q) memcpy(q, Q, sizeof Q);
    if (v) memcpy(v, V, sizeof V);
    if (sw) memcpy(sw, W, sizeof W);
    if (ps) {
        if (t >= r->T && r->have_end) {
            memcpy(ps, r->ps_T, 3 * sizeof(double));
        } else {
            double x[CRANE_NX];
            memcpy(x, r->spec.x0, sizeof x);
            for (int i = 0; i < CRANE_NU; i++) {
                x[i] = Q[i];
                x[CRANE_RATE(i)] = V[i];
            }
            x[CRANE_R_X] = W[0];
            x[CRANE_R_Y] = W[1];
            x[CRANE_THETA_S] = W[2];
            x[CRANE_RATE(CRANE_R_X)] = W[3];
            x[CRANE_RATE(CRANE_R_Y)] = W[4];
            x[CRANE_RATE(CRANE_THETA_S)] = W[5];
            crane_spreader(&r->spec.params, x, ps, NULL, NULL);
        }
    }
}

/* ------------------------------------------------------------------ */
/* The controller                                                      */
/* ------------------------------------------------------------------ */
enum { CH_X, CH_Y, CH_TH, CH_N };       /* observed channels: r_x, r_y, theta_s */

typedef struct obs3 {
    double eh, edh, bh; /* error, its rate, the disturbance */
    double aff0;        /* the feed-forward acceleration (vehicle frame) the last period was commanded with */
} obs3;

typedef struct ctl3 {
    const tune_ref3 *ref;
    fz_engine *e, *ey;  /* trolley and hoist engine; gantry (X, Y) and yaw engine */
    const tune_fly_opts *o;
    int ni, map[TUNE_IN_N], jo[TUNE_OUT_N];
    int niy, mapy[TUNE_IN_N], joy[TUNE_OUT_N];
    double out[16];
    double k_x, k_y, k_th; /* scales: gantry X, Y and yaw limits over the trolley's */
    double g, Dr0, Da0;
    double sw0[6];       /* the reference swing of the last period */
    double k1, k2, k3;
    obs3 ob[CH_N];
    double gn[CRANE_NU], S[CRANE_NU][2];
    double v0[CRANE_NU], u0[CRANE_NU];
    double l0, w2th, Dth, Bth;
    double meas0[3];
    long k, k_sample;
    int first;
} ctl3;

static fz_result ctl3_reset(void *self, const fz_task *task)
{
    (void)task;
    ctl3 *c = self;
    memset(c->ob, 0, sizeof c->ob);
    for (int i = 0; i < CRANE_NU; i++)
        c->gn[i] = 1.0;
    memset(c->S, 0, sizeof c->S);
    c->k = c->k_sample = 0;
    c->first = 1;
    fz_engine_reset(c->e);
    if (c->ey != c->e)
        fz_engine_reset(c->ey);
    return FZ_OK;
}

/* track.c's drive gain estimate, for drive i (a CRANE_NU index) */
static void gain3(ctl3 *c, int i, double a, double u, double Tc)
{
    const tune_fly_opts *o = c->o;
    if (!(o->gain_time > 0.0))
        return;
    double f = exp(-Tc / o->gain_time);
    c->S[i][0] = f * c->S[i][0] + a * u;
    c->S[i][1] = f * c->S[i][1] + u * u;
    double umin = 0.02 * c->ref->act.acc[i];
    if (c->S[i][1] > umin * umin / (1.0 - f)) {
        double gn = c->S[i][0] / c->S[i][1];
        c->gn[i] = gn < 0.7 ? 0.7 : gn > 1.4 ? 1.4 : gn;
    }
}

/* one inference with the tracking inputs v[TUNE_IN_N] */
static fz_result infer(fz_engine *e, int ni, const int *map, const double *v, double *out, double t, char *err,
                       size_t errlen)
{
    double in[TUNE_IN_N];
    for (int i = 0; i < ni; i++)
        in[i] = v[map[i]];
    fz_result fr = fz_engine_process(e, in, out);
    if (fr != FZ_OK)
        snprintf(err, errlen, "t = %.2f s: controller: %s", t, fz_engine_error(e));
    return fr;
}

/* the skew's linearisation at the sensed state: theta_s'' = -w2 theta_s - D theta_s' + B theta_v'' */
static void skew_lin(ctl3 *c, const fz_sense *s, const double sw[6])
{
    double x[CRANE_NX] = {0}, u[CRANE_NU] = {0}, f[CRANE_NX], J[CRANE_NX * CRANE_NX], Ju[CRANE_NX * CRANE_NU];
    x[CRANE_X_V] = s->x_v;
    x[CRANE_Y_V] = s->y_v;
    x[CRANE_THETA_V] = s->theta_v;
    x[CRANE_X_T] = s->x_T;
    x[CRANE_L] = s->l;
    x[CRANE_R_X] = sw[0];
    x[CRANE_R_Y] = sw[1];
    x[CRANE_THETA_S] = sw[2];
    x[CRANE_RATE(CRANE_THETA_V)] = s->v_theta_v;
    x[CRANE_RATE(CRANE_X_T)] = s->v_T;
    x[CRANE_RATE(CRANE_L)] = s->v_l;
    int row = CRANE_RATE(CRANE_THETA_S);
    if (crane_rhs_jac(&c->ref->spec.params, x, u, f, J, Ju) == 0 && isfinite(J[row * CRANE_NX + CRANE_THETA_S])) {
        c->w2th = -J[row * CRANE_NX + CRANE_THETA_S];
        c->Dth = -J[row * CRANE_NX + row];
        c->Bth = Ju[row * CRANE_NU + CRANE_THETA_V];
    }
    if (!(fabs(c->Bth) > 0.1))
        c->Bth = -1.0;
}

/* the skew channel: e'' = -w2 e - D e' + coup (a - a_ff) + b */
static void obs_predict(ctl3 *c, int ch, double w2, double D, double coup, double a, double Tc)
{
    obs3 *b = &c->ob[ch];
    b->edh += Tc * (-w2 * b->eh - D * b->edh + coup * (a - b->aff0) + b->bh);
    b->eh += Tc * b->edh;
}

/* the swing's damping, the model's (model/crane.c): the rate split into its
 * radial part, damped at D_r, and its tangential part, at D_alpha:
 * D (r) r' = (D_alpha (I - P) + D_r P) r', P = (r r^T + eps^2 I) / (r.r + eps^2) */
#define TRACK3D_DAMPING_EPS 1e-4 /* model/crane.c's CRANE_DAMPING_EPS */
static void swing_damping(double Dr, double Da, double rx, double ry, double vx, double vy, double out[2])
{
    double e2 = TRACK3D_DAMPING_EPS * TRACK3D_DAMPING_EPS, rr = rx * rx + ry * ry + e2;
    double px = ((rx * rx + e2) * vx + rx * ry * vy) / rr, py = (rx * ry * vx + (ry * ry + e2) * vy) / rr;
    out[0] = Da * (vx - px) + Dr * px;
    out[1] = Da * (vy - py) + Dr * py;
}

/* the two swing channels together: e'' = -w2 e - (D(r^) r^' - D(r_ref) r_ref') - (a - a_ff) + b,
 * r^ = r_ref + e the observed swing (the damping of r_y is D_alpha, not D_r, while the
 * spreader swings along X) */
static void obs_predict_swing(ctl3 *c, double w2, double ax, double ay, double Tc)
{
    obs3 *bx = &c->ob[CH_X], *by = &c->ob[CH_Y];
    double dh[2], dr[2];
    swing_damping(c->Dr0, c->Da0, c->sw0[0] + bx->eh, c->sw0[1] + by->eh, c->sw0[3] + bx->edh, c->sw0[4] + by->edh,
                  dh);
    swing_damping(c->Dr0, c->Da0, c->sw0[0], c->sw0[1], c->sw0[3], c->sw0[4], dr);
    bx->edh += Tc * (-w2 * bx->eh - (dh[0] - dr[0]) - (ax - bx->aff0) + bx->bh);
    by->edh += Tc * (-w2 * by->eh - (dh[1] - dr[1]) - (ay - by->aff0) + by->bh);
    bx->eh += Tc * bx->edh;
    by->eh += Tc * by->edh;
}

static void obs_correct(ctl3 *c, int ch, double nu, long n)
{
    obs3 *b = &c->ob[ch];
    double g1 = 1.0 - pow(1.0 - c->k1, (double)n), gn = (double)n;
    if (g1 > 0.5) g1 = 0.5;
    b->eh += g1 * nu;
    b->edh += gn * c->k2 * nu;
    b->bh += gn * c->k3 * nu;
}

static fz_result ctl3_step(void *self, const fz_sense *s, double u[CRANE_NU], char *err, size_t errlen)
{
    ctl3 *c = self;
    const tune_fly_opts *o = c->o;
    const tune_ref3 *ref = c->ref;
    double Tc = s->period, t = s->t;
    double qr[CRANE_NU], vr[CRANE_NU], vr1[CRANE_NU], sw[6];
    tune_ref3_eval(ref, t, qr, vr, sw, NULL);
    tune_ref3_eval(ref, t + Tc, NULL, vr1, NULL, NULL);
    double vel[CRANE_NU] = {s->v_x_v, s->v_y_v, s->v_theta_v, s->v_T, s->v_l};
    double ct = cos(s->theta_v), st = sin(s->theta_v);
    /* the measured swing in the vehicle frame, the skew */
    double dx = s->x_s - s->X_T, dy = s->y_s - s->Y_T;
    double rm[CH_N] = {dx * ct + dy * st, -dx * st + dy * ct, s->theta_s};
    skew_lin(c, s, sw);
    if (c->first) {
        double a = exp(-o->obs_bandwidth * Tc), b = o->obs_disturbance > 0.0 ? exp(-o->obs_disturbance * Tc) : 1.0;
        c->k1 = 1.0 - a * a * b;
        c->k2 = (1.0 - a) * (1.0 + a - 2.0 * a * b) / Tc;
        c->k3 = (1.0 - a) * (1.0 - a) * (1.0 - b) / (Tc * Tc);
        for (int ch = 0; ch < CH_N; ch++) {
            c->ob[ch].eh = rm[ch] - sw[ch];
            c->ob[ch].edh = c->ob[ch].bh = 0.0;
        }
        c->meas0[0] = s->x_s;
        c->meas0[1] = s->y_s;
        c->meas0[2] = s->theta_s;
        c->first = 0;
    } else {
        double am[CRANE_NU];
        for (int i = 0; i < CRANE_NU; i++) {
            am[i] = (vel[i] - c->v0[i]) / Tc;
            gain3(c, i, am[i], c->u0[i], Tc);
        }
        double w2 = (c->g - am[CRANE_L]) / c->l0;
        double ax = am[CRANE_X_T] + am[CRANE_X_V] * ct + am[CRANE_Y_V] * st;
        double ay = -am[CRANE_X_V] * st + am[CRANE_Y_V] * ct + s->x_T * am[CRANE_THETA_V];
        obs_predict_swing(c, w2, ax, ay, Tc);
        obs_predict(c, CH_TH, c->w2th, c->Dth, c->Bth, am[CRANE_THETA_V], Tc);
        c->k++;
        if (s->x_s != c->meas0[0] || s->y_s != c->meas0[1] || s->theta_s != c->meas0[2]) {
            long n = c->k - c->k_sample;
            for (int ch = 0; ch < CH_N; ch++)
                obs_correct(c, ch, rm[ch] - sw[ch] - c->ob[ch].eh, n);
            c->meas0[0] = s->x_s;
            c->meas0[1] = s->y_s;
            c->meas0[2] = s->theta_s;
            c->k_sample = c->k;
        }
    }
    /* the wind offsets of the two swing channels (track.c) along the planned cable */
    double lr = qr[CRANE_L], vlr = vr[CRANE_L], alr = (vr1[CRANE_L] - vr[CRANE_L]) / Tc;
    double eeq[2], veq[2], aeq[2];
    for (int ch = 0; ch < 2; ch++) {
        double beq = c->ob[ch].bh / c->g;
        if (beq > 0.1) beq = 0.1;
        if (beq < -0.1) beq = -0.1;
        eeq[ch] = beq * lr;
        veq[ch] = beq * vlr;
        aeq[ch] = beq * alr;
    }
    double aff[CRANE_NU];
    for (int i = 0; i < CRANE_NU; i++)
        aff[i] = (vr1[i] - vr[i]) / Tc;
    fz_result fr;
    /* trolley and hoist: track.c's law */
    const obs3 *bx = &c->ob[CH_X], *by = &c->ob[CH_Y], *bt = &c->ob[CH_TH];
    double vin[TUNE_IN_N] = {qr[CRANE_X_T] - eeq[0] - s->x_T, vr[CRANE_X_T] - veq[0] - s->v_T, bx->eh - eeq[0],
                             bx->edh - veq[0], lr - s->l, vlr - s->v_l};
    if ((fr = infer(c->e, c->ni, c->map, vin, c->out, t, err, errlen)) != FZ_OK)
        return fr;
    double ffT = aff[CRANE_X_T] - aeq[0];
    u[CRANE_X_T] = (ffT + c->out[c->jo[TUNE_OUT_DT]] + c->out[c->jo[TUNE_OUT_DS]]) / c->gn[CRANE_X_T];
    u[CRANE_L] = (aff[CRANE_L] + c->out[c->jo[TUNE_OUT_DL]]) / c->gn[CRANE_L];
    /* gantry Y: the same rule base on r_y, scaled by k_y */
    double ky = c->k_y;
    double vy[TUNE_IN_N] = {(qr[CRANE_Y_V] - eeq[1] - s->y_v) / ky, (vr[CRANE_Y_V] - veq[1] - s->v_y_v) / ky,
                            (by->eh - eeq[1]) / ky, (by->edh - veq[1]) / ky, 0.0, 0.0};
    if ((fr = infer(c->ey, c->niy, c->mapy, vy, c->out, t, err, errlen)) != FZ_OK)
        return fr;
    double ffY = aff[CRANE_Y_V] - aeq[1];
    u[CRANE_Y_V] = (ffY + ky * (c->out[c->joy[TUNE_OUT_DT]] + c->out[c->joy[TUNE_OUT_DS]])) / c->gn[CRANE_Y_V];
    /* gantry X: position tracking */
    double kx = c->k_x;
    double vx[TUNE_IN_N] = {(qr[CRANE_X_V] - s->x_v) / kx, (vr[CRANE_X_V] - s->v_x_v) / kx, 0.0, 0.0, 0.0, 0.0};
    if ((fr = infer(c->ey, c->niy, c->mapy, vx, c->out, t, err, errlen)) != FZ_OK)
        return fr;
    u[CRANE_X_V] = (aff[CRANE_X_V] + kx * c->out[c->joy[TUNE_OUT_DT]]) / c->gn[CRANE_X_V];
    /* yaw: the skew as a swing, s = theta_s / (-B) */
    double kt = c->k_th, sb = -1.0 / c->Bth;
    double vt[TUNE_IN_N] = {(qr[CRANE_THETA_V] - s->theta_v) / kt, (vr[CRANE_THETA_V] - s->v_theta_v) / kt,
                            sb * bt->eh / kt, sb * bt->edh / kt, 0.0, 0.0};
    if ((fr = infer(c->ey, c->niy, c->mapy, vt, c->out, t, err, errlen)) != FZ_OK)
        return fr;
    u[CRANE_THETA_V] = (aff[CRANE_THETA_V] + kt * (c->out[c->joy[TUNE_OUT_DT]] + c->out[c->joy[TUNE_OUT_DS]])) /
                       c->gn[CRANE_THETA_V];
    fz_saturate(&ref->act, vel, Tc, u);
    /* what the observers predict the next period with: the feed-forward in the vehicle frame */
    c->ob[CH_X].aff0 = ffT + aff[CRANE_X_V] * ct + ffY * st;
    c->ob[CH_Y].aff0 = -aff[CRANE_X_V] * st + ffY * ct + s->x_T * aff[CRANE_THETA_V];
    c->ob[CH_TH].aff0 = aff[CRANE_THETA_V];
    for (int i = 0; i < CRANE_NU; i++) {
        c->v0[i] = vel[i];
        c->u0[i] = u[i];
    }
    c->l0 = s->l;
    memcpy(c->sw0, sw, sizeof c->sw0);
    return FZ_OK;
}

static void ctl3_reference(void *self, double t, double p[3])
{
    ctl3 *c = self;
    tune_ref3_eval(c->ref, t, NULL, NULL, NULL, p);
}

static int map_engine(fz_engine *e, int *ni, int *map, int *jo, char *err, size_t errlen)
{
    *ni = fz_engine_ninputs(e);
    if (*ni > TUNE_IN_N || !tune_is_tracking(e, err, errlen)) {
        if (*ni > TUNE_IN_N)
            snprintf(err, errlen, "tracking controller has %d inputs (at most %d)", *ni, TUNE_IN_N);
        return -1;
    }
    if (fz_engine_noutputs(e) > 16) {
        snprintf(err, errlen, "tracking controller has %d outputs (at most 16)", fz_engine_noutputs(e));
        return -1;
    }
    for (int i = 0; i < *ni; i++)
        for (int k = 0; k < TUNE_IN_N; k++)
            if (!strcmp(fz_engine_input_name(e, i), tune_in_names[k]))
                map[i] = k;
    for (int j = 0; j < TUNE_OUT_N; j++)
        jo[j] = fz_engine_output_index(e, tune_out_names[j]);
    return 0;
}

tune_result tune_fly3d(const tune_ref3 *ref, fz_engine *e, fz_engine *e_gantry, const fz_plant *pl,
                       const tune_fly_opts *o, fz_fly_sample_fn fn, void *user, tune_fly_result *res, char *err,
                       size_t errlen)
{
    memset(res, 0, sizeof *res);
    tune_fly_opts od;
    if (!o) {
        tune_fly_opts_default(&od);
        o = &od;
    }
    if (o->damp_adapt > 0.0 || o->camera_delay > 0.0 || o->camera_delay_max > 0.0 || o->replan > 0.0 ||
        o->replan_deficit > 0.0) {
        snprintf(err, errlen,
                 "the 3D tracking controller has no damp_adapt, camera_delay, camera_delay_max, replan or replan_deficit (give 0)");
        return TUNE_ERR_INPUT;
    }
    ctl3 c;
    memset(&c, 0, sizeof c);
    c.ref = ref;
    c.e = e;
    c.ey = e_gantry ? e_gantry : e;
    c.o = o;
    if (map_engine(c.e, &c.ni, c.map, c.jo, err, errlen) || map_engine(c.ey, &c.niy, c.mapy, c.joy, err, errlen))
        return TUNE_ERR_INPUT;
    const plan_spec *sp = &ref->spec;
    const crane_limits *L = &ref->act;
    c.k_x = L->acc[CRANE_X_V] / L->acc[CRANE_X_T];
    c.k_y = L->acc[CRANE_Y_V] / L->acc[CRANE_X_T];
    c.k_th = L->acc[CRANE_THETA_V] / L->acc[CRANE_X_T];
    if (!(c.k_x > 0.0) || !(c.k_y > 0.0) || !(c.k_th > 0.0)) {
        snprintf(err, errlen, "the 3D tracking controller needs acceleration limits > 0 on every drive");
        return TUNE_ERR_INPUT;
    }
    c.g = sp->params.g;
    c.Dr0 = sp->params.D_r;
    c.Da0 = sp->params.D_alpha;
    c.Bth = -1.0;
    fz_task task;
    memset(&task, 0, sizeof task);
    task.params = sp->params;
    task.limits = ref->act;
    memcpy(task.x0, sp->x0, sizeof task.x0);
    task.target = sp->target;
    task.landing_tolerance = sp->landing_tolerance;
    task.full = 1;
    task.target_y = ref->target_y;
    task.target_theta = ref->target_theta;
    fz_controller ctl = {&c, ctl3_reset, ctl3_step, NULL, ref->T + o->t_after, ref->T, ctl3_reference};
    fz_result fr = fz_flight(&task, &ctl, pl, &o->fly, fn, user, res, err, errlen);
    res->T_opt = ref->T_true;
    return fr == FZ_OK ? TUNE_OK : fr == FZ_ERR_INPUT ? TUNE_ERR_INPUT : fr == FZ_ERR_NOMEM ? TUNE_ERR_NOMEM
                                                                                            : TUNE_ERR_MODEL;
}

tune_result tune_fly_move3d(const tune_setup *s, double d0, fz_engine *e, const fz_plant *pl, fz_fly_sample_fn fn,
                            void *user, tune_fly_result *res, double *plan_s, char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    plan_spec spec = s->spec;
    if (!isnan(d0))
        plan_spec_set_move(&spec, spec.target, d0, spec.x0[CRANE_L], spec.l1);
    double t0 = rtg_now_s();
    tune_ref3 *ref = NULL;
    tune_result q =
        tune_ref3_plan_margin(&spec, s->plan_margin, s->plan_margin_hoist, s->plan_margin_gantry, &ref, err, errlen);
    if (plan_s)
        *plan_s = rtg_now_s() - t0;
    if (q == TUNE_OK)
        q = tune_fly3d(ref, e, NULL, pl ? pl : &s->plant, &s->fly, fn, user, res, err, errlen);
    tune_ref3_free(ref);
    return q;
}
