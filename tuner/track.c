/* track.c: the tracking controller's closed loop (issue 6).
 *
 * Task (thesis ch. 7, ../shared/model.md): gantry still, the XZ plane, the
 * active states {x_T, l, r_x} (crane_sim_set_active); container top centre
 * at the origin; land with eps = x_c - x_s within 25 mm.
 *
 * Reference. The planner's solution is N segments of duration tau with
 * constant trolley and hoist accelerations a_k, so x_T,ref(t), l_ref(t) and
 * their rates are closed-form piecewise quadratics. The swing r_x,ref(t) is
 * sampled by plan_trajectory every <= 0.01 s (at the check tolerance
 * 1e-11) and interpolated by cubic Hermite on (r_x, r_x'). The planned
 * spreader is the model's crane_spreader of (x_T,ref, l_ref, r_x,ref).
 * After T the trolley and swing references are held at their final values
 * and the planned spreader at its landed position; the hoist reference
 * creeps on at TUNE_CREEP_SPEED (ramped at TUNE_CREEP_ACC), because the plan
 * reaches z_s = 0 at rest at T, a tangency that a loop ending a fraction of
 * a millimetre short would never touch, and a cable sensor that reads long
 * leaves the spreader above the container at T: the creep (0.15 m/s at
 * 0.1 m/s^2, the hoist's acceleration limit) lowers a 0.1 m offset in 1.4 s
 * and touches down below 0.2 m/s.
 *
 * Control law, every period T_c (0.01 s) from t_k:
 *   feed-forward  a_ff = (v_ref(t_k + T_c) - v_ref(t_k)) / T_c, the plan's
 *                 acceleration averaged over the period: the period's
 *                 velocity change is the plan's exactly, although the
 *                 plan's switches do not fall on period boundaries;
 *   corrections   (dT, dS, dl) = fuzzy(ex, ev, es, esd, el, evl), see tune.h;
 *   a_T = (a_ffT - a_eq + dT + dS) / g_T, a_l = (a_ffl + dl) / g_l (a_eq:
 *   the wind offset's acceleration, g: the drives' estimated gains, both
 *   below), each saturated to the acceleration limit and to
 *   (+-v_max - v)/T_c (fuzzy/fly.c), held over the period.
 * Touch-down (touchdown_speed v_td 0.16 m/s, touchdown_margin m 0.05 m):
 *   the hoist lowers at most v_c(h) = sqrt(v_td^2 + 2 a_l,max max(0, h - m)),
 *   h = l_ref(end) - l - l' T_c the cable still to pay out (measured) at
 *   the period's end, a braking
 *   curve at the hoist's limit that the plan (decelerating at that limit
 *   onto z_s = 0 at rest) never reaches (v_td^2 > 2 a_l,max m). A spreader
 *   that meets the container early, a cable read short that the loop
 *   catches up with late or a weak hoist overrunning, touches down at no
 *   more than sqrt(v_td^2 + 2 a_l,max (0.1 - m)) = 0.19 m/s for 0.1 m; the
 *   price, where the spreader is really higher than measured (a cable read
 *   long), is braking early: 1.03 T_opt.
 * Measurements: trolley and hoist positions and speeds exactly (encoders;
 * the cable length with the plant's offset); the spreader's x_s through
 * the plant's camera (noise, delay, sample and hold).
 * Observer (issue 16), per period, on the swing error e = r_x - r_x,ref:
 *   prediction over the last period with the accelerations the drives
 *   really gave, a = (v(t_k) - v(t_k-1)) / T_c from the encoder speeds
 *   (a drive gain or lag is then not mistaken for swing), by the linear
 *   pendulum about the reference (small angles, variable length)
 *     e'' = -((g - a_l) / l) e - D_r e' - (a_T - a_T,ff) + b,   b' = 0,
 *   with b the acceleration of a steady force (wind) not in the model;
 *   correction by the innovation nu = x_s,meas - (X_T + r_x,ref)(t - d) -
 *   (e^ - d e^') (the camera's delay d: the sample's age t - t_x_s from the
 *   camera's frame time stamp where it stamps its frames and camera_stamp
 *   is on (cases/ch7.ini), else camera_delay, known, or searched, below; 0
 *   by default: nu = x_s,meas - X_T - r_x,ref - e^), the trolley
 *   and the reference taken from their histories at t - d, the swing
 *   error from its current estimate, only
 *   when the camera gives a new sample (a changed value; a 10 Hz camera is
 *   held 10 periods), with the gains of the n periods since the last one:
 *     e^ += k1 nu, e^' += n k2 nu, b^ += n k3 nu,
 *   k1..k3 placing the error dynamics' poles at exp(-w T_c) (double, w =
 *   obs_bandwidth 3 rad/s) and exp(-w_b T_c) (w_b = obs_disturbance 0.5
 *   rad/s). Noise-free and on the nominal plant the error stays at zero,
 *   so the loop reproduces the plan.
 * Wind: a steady b holds the swing at e_eq = b l / g; the trolley reference
 *   is offset by -e_eq (along the planned cable l_ref, its rate and
 *   acceleration fed forward) and the swing error taken about e_eq, so the
 *   spreader, not the trolley, follows the plan and lands on the target.
 * Drive gains: least squares of the encoder acceleration on the command,
 *   forgotten over gain_time (2 s), clamped to [0.7, 1.4]; the commands are
 *   divided by the estimate (a weak drive at its limit still saturates).
 * Options measured and left off by default (tune.h): an adapted damping
 *   error cancelled through the trolley (damp_adapt), a camera delay found
 *   among candidates (camera_delay_max, on in cases/ch7.ini for cameras
 *   that do not stamp their frames: a bank of observers, one per
 *   candidate delay of 0, T_c, ..., each corrected by its own innovation,
 *   the one whose squared innovations are camera_delay_ratio, 0.1, of the
 *   current one's taken; the loop's observer taken back into the chosen
 *   candidate before each sample, so a zero delay leaves it untouched; an
 *   unconverged wind estimate also looks like a delay, hence the strict
 *   ratio), re-planning the rest of the move
 *   from the observed state with the observed wind and the drives' gains
 *   (replan), and re-planning it with the radial damping D_r estimated in
 *   flight (replan_damping: a bank of TUNE_NDAMP observers over D_r scales
 *   0.25..4, each corrected by its own innovation at the camera's delay,
 *   tune_damp_settle; re-planned when the estimate has settled and differs
 *   from the planned D_r by more than replan_damping, the observer then
 *   the chosen candidate's; off in 2D by default: on, the training plants'
 *   flights move, and with them the tuning); re-planning it at the drives'
 *   estimated gains (replan_gain, track_gain_*: a settled trolley estimate that a
 *   gain explains, more than replan_gain from the gain planned with, on a
 *   reference that asks more of that drive than it gives; off by default,
 *   0.06 in cases/ch7.ini); and re-planning it once at
 *   0.97 of the trolley's speed limit when a steady wind holds the spreader
 *   back while the plan cruises at that limit (replan_wind, below
 *   replan_wind_check; ch7.ini 0.05 m/s^2); and re-planning it with the cable corrected by
 *   the cable sensor's offset estimated in flight from the swing's frequency (replan_cable, a
 *   bank of observers over offsets, track_cable_*; ch7.ini 0.04 m).
 * Plant: the flight core's (fuzzy/flight.c, fz_plant).
 * Tracking deviation: |(x_s, z_s) - (x_s,ref, z_s,ref)| at every period end
 * and at touch-down, the largest over the flight.
 */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tune_impl.h"

const char *const tune_in_names[TUNE_IN_N] = {"ex", "ev", "es", "esd", "el", "evl"};
const char *const tune_out_names[TUNE_OUT_N] = {"dT", "dS", "dl"};

const char *tune_result_to_string(tune_result r)
{
    switch (r) {
    case TUNE_OK: return "success";
    case TUNE_INTERRUPTED: return "interrupted (best controller so far kept)";
    case TUNE_ERR_INPUT: return "bad input";
    case TUNE_ERR_PLAN: return "a reference move could not be planned";
    case TUNE_ERR_MODEL: return "the closed loop failed";
    case TUNE_ERR_NOMEM: return "out of memory";
    case TUNE_ERR_IO: return "file could not be written";
    case TUNE_ERR_NLOPT: return "NLopt failed";
    }
    return "unknown result";
}

/* replan_behind's lag bank: periods logged before a replay (41 s at 0.01 s; track_lag_update) */
#define TRACK_LAG_LOG 4096

void tune_fly_opts_default(tune_fly_opts *o)
{
    fz_fly_opts_default(&o->fly);
    o->t_after = 20.0;
    o->obs_bandwidth = 3.0;
    o->obs_disturbance = 0.5;
    o->obs_slow_bandwidth = 0.0;
    o->obs_slow_noise = 0.005;
    o->obs_slow_early = 0.0;
    o->gain_time = 2.0;
    o->damp_adapt = 0.0;
    o->damp_cancel = 1.0;
    o->camera_delay_max = 0.0;
    o->camera_delay_ratio = 0.1;
    o->camera_delay = 0.0;
    o->camera_stamp = 0.0;
    o->touchdown_speed = 0.16;
    o->touchdown_margin = 0.05;
    o->replan = 0.0;
    o->replan_stop = 2.0;
    o->replan_deficit = 0.0;
    o->replan_margin = 0.95;
    o->replan_gap = 3.0;
    o->replan_brake = 0.0;
    o->replan_wind = 0.0;
    o->replan_damping = 0.0;
    o->replan_damping_grid = 0.0;
    o->replan_gain = 0.0;
    o->replan_gain_margin = 1.0;
    o->damp_bank_disturbance = 0.0;
    o->damp_bank_wind = 0.0;
    o->damp_bank_wind_ratio = 0.0;
    o->damp_bank_wind_edge = 0.0;
    o->damp_bank_wind_drive = 0.0;
    o->damp_bank_low_ratio = 0.0;
    o->damp_bank_calm = 0.0;
    o->damp_bank_wind_low = 0.0;
    o->replan_cable = 0.0;
    o->replan_damping_late = 0.0;
    o->replan_damping_iso = 0.0;
    o->replan_end_late = 0.0;
    o->wind_offset_lead = 0.0;
    o->touchdown_lead_calm = 0.0;
    o->damp_bank_start = 0.0;
    o->replan_damping_nominal = 0.0;
    o->damp_bank_high_ratio = 0.0;
    o->replan_damping_margin_gantry = 0.0;
    o->cable_bank_ratio = 0.0;
    o->damp_bank_rate = 0.0;
    o->drive_lag_max = 0.0;
    o->replan_behind = 0.0;
    o->replan_behind_margin = 0.85;
    o->behind_log = TRACK_LAG_LOG;
    o->replan_behind_damping = 0.0;
    o->replan_behind_keep = 0.0;
    o->replan_behind_lag = 0.0;
    o->replan_damping_lag = 0.0;
    o->replan_damping_lag_ratio = 0.0;
    o->touchdown_lead = 0.0;
    o->touchdown_lead_late = 0.0;
    o->replan_arrive = 0.0;
    o->replan_wind_eq = 0.0;
    o->replan_wind_eq_late = 0.0;
    o->replan_wind_eq_min = 0.0;
    o->replan_hoist_curve = 0.0;
    o->replan_damping_hoist = 0.0;
    o->replan_start_clamp = 0.0;
    o->replan_hoist_lag = 0.0;
    o->replan_hoist_fit = 0.0;
    o->touchdown_lead_damped = 0.0;
}

/* ------------------------------------------------------------------ */
/* Reference                                                           */
/* ------------------------------------------------------------------ */
/* One reference for both controllers: the 2D one reads the trolley's, the
 * hoist's and r_x's channels (tune_ref_eval), the 3D one every channel
 * (tune_ref_eval3, track3d.c). */
typedef struct collect {
    tune_ref *r;
    int cap;
    int fail;
} collect;

static int collect_sample(void *user, const crane_sample *smp)
{
    collect *c = user;
    tune_ref *r = c->r;
    if (r->ns > 0 && smp->t <= r->ts[r->ns - 1])
        return 0; /* a repeated boundary time */
    if (r->ns == c->cap) {
        int cap = c->cap ? 2 * c->cap : 4096;
        double *a = rtg_realloc(r->ts, sizeof(double) * (size_t)cap);
        if (a) r->ts = a;
        double *b = a ? rtg_realloc(r->sw, sizeof(double) * (size_t)cap * TUNE_SW_N) : NULL;
        if (b) r->sw = b;
        if (!b) {
            c->fail = 1;
            return 1;
        }
        c->cap = cap;
    }
    r->ts[r->ns] = smp->t;
    double *w = r->sw + (size_t)r->ns * TUNE_SW_N;
    w[TUNE_SW_RX] = smp->x[CRANE_R_X];
    w[TUNE_SW_RY] = smp->x[CRANE_R_Y];
    w[TUNE_SW_TH] = smp->x[CRANE_THETA_S];
    w[3 + TUNE_SW_RX] = smp->x[CRANE_RATE(CRANE_R_X)];
    w[3 + TUNE_SW_RY] = smp->x[CRANE_RATE(CRANE_R_Y)];
    w[3 + TUNE_SW_TH] = smp->x[CRANE_RATE(CRANE_THETA_S)];
    r->ns++;
    return 0;
}

/* tune_replan's prototypes of one reference (tune_impl.h): a ring of TUNE_PROTO_MAX */
typedef struct tune_proto {
    double tail, margin; /* the key: the reference's time, the trolley's margin */
    long q[3];           /* and the rounded logs (TUNE_PROTO_DSCALE) of the D_r scale, the trolley's
                          * and the hoist's gain (0: >= 1) */
    double grid;         /* and the start: tail_of's state at tail plus grid times dx */
    long dx[6];          /* (x_T, x_T', l, l', r_x, r_x') */
    plan *p;             /* the solved prototype (NULL: it failed) */
    tune_ref *ref;       /* its reference (tune_replan_proto; NULL: not yet made) */
    int ref_failed;
} tune_proto;
struct tune_protos {
    pthread_mutex_t lock;
    int n;
    tune_proto e[TUNE_PROTO_MAX]; /* kept until the reference is freed (a flight may fly e[i].ref) */
};

static void protos_free(struct tune_protos *c)
{
    if (!c)
        return;
    for (int i = 0; i < c->n; i++) {
        plan_free(c->e[i].p);
        tune_ref_free(c->e[i].ref);
    }
    pthread_mutex_destroy(&c->lock);
    rtg_free(c);
}

void tune_ref_free(tune_ref *r)
{
    if (!r)
        return;
    protos_free(r->protos);
    rtg_free(r->a);
    rtg_free(r->q);
    rtg_free(r->v);
    rtg_free(r->ts);
    rtg_free(r->sw);
    rtg_free(r);
}

tune_result tune_ref_create(plan *p, tune_ref **out, char *err, size_t errlen)
{
    *out = NULL;
    double tau = 0.0;
    const double *acc = NULL;
    int n = plan_get_controls(p, &tau, &acc);
    if (n <= 0 || !(tau > 0.0)) {
        snprintf(err, errlen, "tune_ref_create: the plan is not solved");
        return TUNE_ERR_INPUT;
    }
    tune_ref *r = rtg_calloc(1, sizeof *r);
    if (!r)
        goto nomem;
    r->spec = *plan_get_spec(p);
    r->act = r->spec.limits;
    r->protos = rtg_calloc(1, sizeof *r->protos);
    if (!r->protos || pthread_mutex_init(&r->protos->lock, NULL)) {
        rtg_free(r->protos);
        r->protos = NULL;
        goto nomem;
    }
    r->T_true = NAN;
    r->nseg = n;
    r->tau = tau;
    r->T = tau * n;
    r->d0 = r->spec.x0[CRANE_X_T] + r->spec.x0[CRANE_X_V] - r->spec.target;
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
            const double *q = r->q + k * CRANE_NU, *v = r->v + k * CRANE_NU;
            r->a[k * CRANE_NU + i] = a;
            r->q[(k + 1) * CRANE_NU + i] = q[i] + v[i] * tau + 0.5 * a * tau * tau;
            r->v[(k + 1) * CRANE_NU + i] = v[i] + a * tau;
        }
    /* dense swing samples: every <= 0.01 s */
    collect col = {r, 0, 0};
    plan_result pr = plan_trajectory(p, collect_sample, &col);
    if (col.fail)
        goto nomem;
    if (pr != PLAN_OPTIMAL || r->ns < 2) {
        snprintf(err, errlen, "tune_ref_create: %s", plan_error(p));
        tune_ref_free(r);
        return TUNE_ERR_PLAN;
    }
    r->have_end = 0;
    tune_ref_eval(r, r->T, NULL, NULL, NULL, NULL, NULL, NULL, &r->xs_T, &r->zs_T);
    tune_ref_eval3(r, r->T, NULL, NULL, NULL, r->ps_T);
    r->have_end = 1;
    r->target_theta = plan_end_of(&r->spec, CRANE_THETA_V);
    r->target_y = isnan(r->spec.target_y) ? r->ps_T[1] : r->spec.target_y;
    *out = r;
    return TUNE_OK;
nomem:
    tune_ref_free(r);
    snprintf(err, errlen, "out of memory");
    return TUNE_ERR_NOMEM;
}

tune_result tune_solve_plan(const plan_spec *s, plan **out, char *err, size_t errlen)
{
    *out = NULL;
    plan *p = plan_create(s);
    if (!p) {
        snprintf(err, errlen, "out of memory");
        return TUNE_ERR_NOMEM;
    }
    plan_result pr = plan_status(p);
    if (pr == PLAN_OPTIMAL)
        pr = plan_solve(p);
    if (pr != PLAN_OPTIMAL) {
        snprintf(err, errlen, "%s", plan_error(p));
        plan_free(p);
        return pr == PLAN_ERR_NOMEM ? TUNE_ERR_NOMEM : pr == PLAN_ERR_INPUT ? TUNE_ERR_INPUT : TUNE_ERR_PLAN;
    }
    *out = p;
    return TUNE_OK;
}

/* plan s0 at the fraction m[i] of drive i's limits (quiet: Ipopt silent), its reference in *out
 * (NULL: none), the solved plan in *keep (NULL: freed) */
static tune_result ref_plan(const plan_spec *s0, const double m[CRANE_NU], int quiet, tune_ref **out, plan **keep,
                            char *err, size_t errlen)
{
    plan_spec s = *s0;
    if (!(s.dt_out > 0.0) || s.dt_out > 0.01)
        s.dt_out = 0.01;
    if (quiet)
        s.print_level = 0;
    for (int i = 0; i < CRANE_NU; i++)
        if (m[i] != 1.0) {
            s.limits.acc[i] *= m[i];
            s.limits.vel[i] *= m[i];
        }
    plan *p = NULL;
    char why[1024];
    tune_result q = tune_solve_plan(&s, &p, why, sizeof why);
    if (q != TUNE_OK) {
        snprintf(err, errlen, "plan D0 = %g m: %s", s.x0[CRANE_X_T] + s.x0[CRANE_X_V] - s.target, why);
        return q;
    }
    tune_result tr = out ? tune_ref_create(p, out, err, errlen) : TUNE_OK;
    if (out && tr == TUNE_OK)
        (*out)->act = s0->limits;
    if (keep && tr == TUNE_OK)
        *keep = p;
    else
        plan_free(p);
    return tr;
}

tune_result tune_ref_plan_margin(const plan_spec *spec, double margin_trolley, double margin_hoist, tune_ref **out,
                                 char *err, size_t errlen)
{
    *out = NULL;
    if (!(margin_trolley > 0.0 && margin_trolley <= 1.0) || !(margin_hoist > 0.0 && margin_hoist <= 1.0)) {
        snprintf(err, errlen, "plan margins must be in (0, 1], got %g and %g", margin_trolley, margin_hoist);
        return TUNE_ERR_INPUT;
    }
    double m[CRANE_NU] = {1.0, 1.0, 1.0, margin_trolley, margin_hoist};
    tune_result tr = ref_plan(spec, m, 0, out, NULL, err, errlen);
    if (tr == TUNE_OK && margin_trolley == 1.0 && margin_hoist == 1.0)
        (*out)->T_true = (*out)->T;
    return tr;
}

tune_result tune_ref_plan(const plan_spec *spec, tune_ref **out, char *err, size_t errlen)
{
    return tune_ref_plan_margin(spec, 1.0, 1.0, out, err, errlen);
}

tune_result tune_ref_plan_margin3(const plan_spec *spec, double m_trolley, double m_hoist, double m_gantry,
                                  tune_ref **out, char *err, size_t errlen)
{
    *out = NULL;
    if (!(m_trolley > 0.0 && m_trolley <= 1.0) || !(m_hoist > 0.0 && m_hoist <= 1.0) ||
        !(m_gantry > 0.0 && m_gantry <= 1.0)) {
        snprintf(err, errlen, "plan margins must be in (0, 1], got %g, %g and %g", m_trolley, m_hoist, m_gantry);
        return TUNE_ERR_INPUT;
    }
    const double m[CRANE_NU] = {m_gantry, m_gantry, m_gantry, m_trolley, m_hoist}, one[CRANE_NU] = {1, 1, 1, 1, 1};
    tune_result tr = ref_plan(spec, m, 1, out, NULL, err, errlen);
    if (tr != TUNE_OK)
        return tr;
    if (m_trolley == 1.0 && m_hoist == 1.0 && m_gantry == 1.0) {
        (*out)->T_true = (*out)->T;
    } else {
        plan *p = NULL; /* the true time optimum, for the report */
        tr = ref_plan(spec, one, 1, NULL, &p, err, errlen);
        if (tr != TUNE_OK) {
            tune_ref_free(*out);
            *out = NULL;
            return tr;
        }
        (*out)->T_true = plan_get_T(p);
        plan_free(p);
    }
    return TUNE_OK;
}

double tune_ref_T(const tune_ref *r) { return r->T; }
double tune_ref_d0(const tune_ref *r) { return r->d0; }
double tune_ref_T_true(const tune_ref *r) { return r->T_true; }
void tune_ref_set_T_true(tune_ref *r, double T) { r->T_true = T; }
const plan_spec *tune_ref_spec(const tune_ref *r) { return &r->spec; }

/* motored axis i at t (t >= T: held, the hoist creeping: v = min(a_c s, v_c)) */
static void ref_axis(const tune_ref *r, double t, int i, double *q, double *v)
{
    int n = r->nseg;
    if (t >= r->T) {
        *q = r->q[n * CRANE_NU + i];
        *v = r->v[n * CRANE_NU + i];
        if (i == CRANE_L) {
            double s = t - r->T, vc = TUNE_CREEP_SPEED, ac = TUNE_CREEP_ACC, s1 = vc / ac;
            *q += s <= s1 ? 0.5 * ac * s * s : 0.5 * ac * s1 * s1 + vc * (s - s1);
            *v += s <= s1 ? ac * s : vc;
        }
        return;
    }
    if (t < 0.0)
        t = 0.0;
    int k = (int)(t / r->tau);
    if (k >= n)
        k = n - 1;
    double s = t - k * r->tau, a = r->a[k * CRANE_NU + i], v0 = r->v[k * CRANE_NU + i];
    *q = r->q[k * CRANE_NU + i] + v0 * s + 0.5 * a * s * s;
    *v = v0 + a * s;
}

/* the trolley's and the hoist's speeds at t alone (the tracking loop's look-ahead): ref_axis's
 * operations for v, the segment found once for both (the same bits) */
static inline void ref_speeds(const tune_ref *r, double t, double *vT, double *vl)
{
    const int n = r->nseg;
    if (t >= r->T) {
        *vT = r->v[n * CRANE_NU + CRANE_X_T];
        *vl = r->v[n * CRANE_NU + CRANE_L];
        double s = t - r->T, vc = TUNE_CREEP_SPEED, ac = TUNE_CREEP_ACC, s1 = vc / ac;
        *vl += s <= s1 ? ac * s : vc;
        return;
    }
    if (t < 0.0)
        t = 0.0;
    int k = (int)(t / r->tau);
    if (k >= n)
        k = n - 1;
    const double s = t - k * r->tau;
    *vT = r->v[k * CRANE_NU + CRANE_X_T] + r->a[k * CRANE_NU + CRANE_X_T] * s;
    *vl = r->v[k * CRANE_NU + CRANE_L] + r->a[k * CRANE_NU + CRANE_L] * s;
}

/* the swing channels j0 .. j1 - 1 (TUNE_SW_*) at t into w[j], their rates into w[3 + j]: cubic
 * Hermite on the sample bracket ts[lo] <= t < ts[lo + 1] (unique: ts is increasing), found from
 * the index the sample spacing suggests (plan_trajectory's are nearly even); after T held at rest */
static void ref_swing(const tune_ref *r, double t, int j0, int j1, double w[TUNE_SW_N])
{
    int lo = 0, hi = r->ns - 1;
    if (t >= r->T) {
        for (int j = j0; j < j1; j++) {
            w[j] = r->sw[(size_t)hi * TUNE_SW_N + j];
            w[3 + j] = 0.0;
        }
        return;
    }
    if (t < 0.0)
        t = 0.0;
    if (t >= r->ts[hi]) {
        for (int j = j0; j < j1; j++) {
            w[j] = r->sw[(size_t)hi * TUNE_SW_N + j];
            w[3 + j] = r->sw[(size_t)hi * TUNE_SW_N + 3 + j];
        }
        return;
    }
    lo = (int)(t / r->ts[hi] * (double)hi);
    if (lo > hi - 1)
        lo = hi - 1;
    while (lo > 0 && r->ts[lo] > t)
        lo--;
    while (lo + 1 < hi && r->ts[lo + 1] <= t)
        lo++;
    hi = lo + 1;
    double h = r->ts[hi] - r->ts[lo], u = (t - r->ts[lo]) / h, u2 = u * u, u3 = u2 * u;
    const double *a = r->sw + (size_t)lo * TUNE_SW_N, *b = r->sw + (size_t)hi * TUNE_SW_N;
    for (int j = j0; j < j1; j++) {
        double y0 = a[j], y1 = b[j], m0 = a[3 + j] * h, m1 = b[3 + j] * h;
        w[j] = (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * y1 + (u3 - u2) * m1;
        w[3 + j] = ((6 * u2 - 6 * u) * y0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * y1 + (3 * u2 - 2 * u) * m1) / h;
    }
}

void tune_ref_eval(const tune_ref *r, double t, double *xT, double *vT, double *l, double *vl, double *rx,
                   double *vrx, double *xs, double *zs)
{
    double x_T, v_T, L, v_L, w[TUNE_SW_N];
    ref_axis(r, t, CRANE_X_T, &x_T, &v_T);
    ref_axis(r, t, CRANE_L, &L, &v_L);
    if (xT) *xT = x_T;
    if (vT) *vT = v_T;
    if (l) *l = L;
    if (vl) *vl = v_L;
    if (!(rx || vrx || xs || zs)) /* (the tracking loop's look-ahead asks for speeds only) */
        return;
    ref_swing(r, t, TUNE_SW_RX, TUNE_SW_RX + 1, w);
    if (rx) *rx = w[TUNE_SW_RX];
    if (vrx) *vrx = w[3 + TUNE_SW_RX];
    if (xs || zs) {
        if (t >= r->T && r->have_end) {
            if (xs) *xs = r->xs_T;
            if (zs) *zs = r->zs_T;
        } else {
            double x[CRANE_NX], ps[3];
            memcpy(x, r->spec.x0, sizeof x);
            x[CRANE_X_T] = x_T;
            x[CRANE_L] = L;
            x[CRANE_R_X] = w[TUNE_SW_RX];
            x[CRANE_RATE(CRANE_X_T)] = v_T;
            x[CRANE_RATE(CRANE_L)] = v_L;
            x[CRANE_RATE(CRANE_R_X)] = w[3 + TUNE_SW_RX];
            crane_spreader(&r->spec.params, x, ps, NULL, NULL);
            if (xs) *xs = ps[0];
            if (zs) *zs = ps[2];
        }
    }
}

void tune_ref_spreader3(const tune_ref *r, const double q[CRANE_NU], const double v[CRANE_NU],
                        const double sw[TUNE_SW_N], double ps[3])
{
    double x[CRANE_NX];
    memcpy(x, r->spec.x0, sizeof x);
    for (int i = 0; i < CRANE_NU; i++) {
        x[i] = q[i];
        x[CRANE_RATE(i)] = v[i];
    }
    x[CRANE_R_X] = sw[TUNE_SW_RX];
    x[CRANE_R_Y] = sw[TUNE_SW_RY];
    x[CRANE_THETA_S] = sw[TUNE_SW_TH];
    x[CRANE_RATE(CRANE_R_X)] = sw[3 + TUNE_SW_RX];
    x[CRANE_RATE(CRANE_R_Y)] = sw[3 + TUNE_SW_RY];
    x[CRANE_RATE(CRANE_THETA_S)] = sw[3 + TUNE_SW_TH];
    crane_spreader(&r->spec.params, x, ps, NULL, NULL);
}

void tune_ref_eval3(const tune_ref *r, double t, double q[CRANE_NU], double v[CRANE_NU], double sw[6], double ps[3])
{
    double Q[CRANE_NU], V[CRANE_NU], W[TUNE_SW_N];
    for (int i = 0; i < CRANE_NU; i++)
        ref_axis(r, t, i, &Q[i], &V[i]);
    ref_swing(r, t, 0, 3, W);
    if (q) memcpy(q, Q, sizeof Q);
    if (v) memcpy(v, V, sizeof V);
    if (sw) memcpy(sw, W, sizeof W);
    if (ps) {
        if (t >= r->T && r->have_end)
            memcpy(ps, r->ps_T, 3 * sizeof(double));
        else
            tune_ref_spreader3(r, Q, V, W, ps);
    }
}

/* ------------------------------------------------------------------ */
/* The starting controller                                             */
/* ------------------------------------------------------------------ */
static const char *const lv5[5] = {"NB", "NS", "ZE", "PS", "PB"};
static const char *const lv7[7] = {"NB", "NM", "NS", "ZE", "PS", "PM", "PB"};

typedef struct sbuf {
    char *s;
    size_t n, cap;
    int fail;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (b->fail)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->fail = 1;
            return;
        }
        if ((size_t)k < b->cap - b->n) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = 2 * b->cap + (size_t)k + 1;
        char *s = rtg_realloc(b->s, cap);
        if (!s) {
            b->fail = 1;
            return;
        }
        b->s = s;
        b->cap = cap;
    }
}

static void input_var(sbuf *b, const char *name, const char *desc, double R)
{
    /* peaks 0, +-0.25 R, +-0.6 R */
    double p1 = 0.25 * R, p2 = 0.6 * R;
    sb_printf(b, "InputVariable: %s\n  description: %s\n  enabled: true\n  range: %.17g %.17g\n  lock-range: true\n",
              name, desc, -R, R);
    sb_printf(b, "  term: NB Trapezoid -inf -inf %.17g %.17g\n", -p2, -p1);
    sb_printf(b, "  term: NS Triangle %.17g %.17g %.17g\n", -p2, -p1, 0.0);
    sb_printf(b, "  term: ZE Triangle %.17g %.17g %.17g\n", -p1, 0.0, p1);
    sb_printf(b, "  term: PS Triangle %.17g %.17g %.17g\n", 0.0, p1, p2);
    sb_printf(b, "  term: PB Trapezoid %.17g %.17g inf inf\n", p1, p2);
}

static void output_var(sbuf *b, const char *name, const char *desc, double R)
{
    /* peaks 0, +-0.15 R, +-0.4 R, +-0.75 R; the outer feet at the range ends */
    double pk[7] = {-0.75 * R, -0.4 * R, -0.15 * R, 0.0, 0.15 * R, 0.4 * R, 0.75 * R};
    sb_printf(b, "OutputVariable: %s\n  description: %s\n  enabled: true\n  range: %.17g %.17g\n  lock-range: true\n"
                 "  aggregation: Maximum\n  defuzzifier: Centroid 10000\n  default: 0\n  lock-previous: false\n",
              name, desc, -R, R);
    for (int k = 0; k < 7; k++)
        sb_printf(b, "  term: %s Triangle %.17g %.17g %.17g\n", lv7[k], k ? pk[k - 1] : -R, pk[k], k < 6 ? pk[k + 1] : R);
}

static void rule_block(sbuf *b, const char *name, const char *desc, const char *in1, const char *in2, const char *out)
{
    sb_printf(b, "RuleBlock: %s\n  description: %s\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n"
                 "  implication: Minimum\n  activation: General\n",
              name, desc);
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++) {
            int lvl = (i - 2) + (j - 2);
            if (lvl < -3) lvl = -3;
            if (lvl > 3) lvl = 3;
            sb_printf(b, "  rule: if %s is %s and %s is %s then %s is %s\n", in1, lv5[i], in2, lv5[j], out, lv7[lvl + 3]);
        }
}

char *tune_controller_default_fll(const crane_limits *lim)
{
    sbuf b = {rtg_malloc(8192), 0, 8192, 0};
    if (!b.s)
        return NULL;
    b.s[0] = 0;
    sb_printf(&b, "Engine: tracking\n  description: rtg tracking controller: plan feed-forward + fuzzy corrections "
                  "(tuner/tune.h); aT = a_plan + dT + dS, al = a_plan + dl\n");
    input_var(&b, "ex", "trolley position error x_T,ref - x_T (m)", 0.2);
    input_var(&b, "ev", "trolley speed error x_T,ref' - x_T' (m/s)", 0.2);
    input_var(&b, "es", "swing error r_x - r_x,ref, observed (m)", 0.2);
    input_var(&b, "esd", "swing rate error r_x' - r_x,ref', observed (m/s)", 0.2);
    input_var(&b, "el", "cable length error l_ref - l (m)", 0.1);
    input_var(&b, "evl", "hoist speed error l_ref' - l' (m/s)", 0.1);
    output_var(&b, "dT", "trolley tracking correction (m/s^2)", lim->acc[CRANE_X_T]);
    output_var(&b, "dS", "trolley anti-sway correction (m/s^2)", lim->acc[CRANE_X_T]);
    output_var(&b, "dl", "hoist tracking correction (m/s^2)", lim->acc[CRANE_L]);
    rule_block(&b, "trolley", "position/speed error to trolley correction (diagonal table)", "ex", "ev", "dT");
    rule_block(&b, "swing", "swing error and rate to trolley correction (diagonal table)", "es", "esd", "dS");
    rule_block(&b, "hoist", "length/speed error to hoist correction (diagonal table)", "el", "evl", "dl");
    if (b.fail) {
        rtg_free(b.s);
        return NULL;
    }
    return b.s;
}

fz_engine *tune_controller_default(const crane_limits *lim)
{
    char *text = tune_controller_default_fll(lim);
    if (!text)
        return NULL;
    fz_engine *e = fz_engine_parse(text, "tracking (built in)");
    rtg_free(text);
    return e;
}

int tune_is_tracking(const fz_engine *e, char *err, size_t errlen)
{
    for (int j = 0; j < TUNE_OUT_N; j++)
        if (fz_engine_output_index(e, tune_out_names[j]) < 0) {
            snprintf(err, errlen, "not a tracking controller: no output '%s' (needs dT dS dl)", tune_out_names[j]);
            return 0;
        }
    int ni = fz_engine_ninputs(e);
    for (int i = 0; i < ni; i++) {
        int found = 0;
        for (int k = 0; k < TUNE_IN_N; k++)
            if (!strcmp(fz_engine_input_name(e, i), tune_in_names[k]))
                found = 1;
        if (!found) {
            snprintf(err, errlen, "tracking controller input '%s' is not one of ex ev es esd el evl",
                     fz_engine_input_name(e, i));
            return 0;
        }
    }
    return 1;
}

/* ------------------------------------------------------------------ */
/* The tracking controller: a back end of the flight core               */
/* ------------------------------------------------------------------ */
/* the camera delay search (camera_delay_max): one observer per candidate delay, each corrected by its
 * own innovation; a candidate is chosen on at least TRACK_DELAY_SAMPLES samples (forgotten over
 * TRACK_DELAY_MEMORY s), not before TRACK_DELAY_WAIT s (the trolley moving: a noisy first second
 * otherwise locks a wrong delay in, and in a steady cruise every candidate's observer explains the
 * samples as well: the delay's offset looks like a steady force) */
#define TRACK_DELAY_SAMPLES 10.0
#define TRACK_DELAY_MEMORY 5.0
#define TRACK_DELAY_WAIT 1.0
#define TRACK_NDELAY 32 /* camera delays considered: 0 .. 31 periods (0.31 s at 0.01 s) */
/* replan_cable's bank (issue 16, README): tune_impl.h's TUNE_CABLE_* (the 3D controller's too) */
#define TRACK_NCABLE TUNE_NCABLE
/* the damping banks' rows (both banks' 2 TUNE_NDAMP candidates) and the cable bank's, rounded up to
 * whole 32-byte vectors */
#define TRACK_DROW ((2 * TUNE_NDAMP + 3) / 4 * 4)
#define TRACK_CROW ((TRACK_NCABLE + 3) / 4 * 4)
#define TRACK_CABLE_STEP TUNE_CABLE_STEP
#define TRACK_CABLE_OFF(j) TUNE_CABLE_OFF(j)
#define TRACK_CABLE_MEMORY TUNE_CABLE_MEMORY
#define TRACK_CABLE_BANDWIDTH TUNE_CABLE_BANDWIDTH
#define TRACK_CABLE_MARGIN TUNE_CABLE_MARGIN

typedef struct track_ctl {
    const tune_ref *ref;
    fz_engine *e;
    const tune_fly_opts *o;
    int ni, map[TUNE_IN_N], jo[TUNE_OUT_N];
    double out[16];
    double g, Dr0;       /* the observer's model: nominal gravity and D_r */
    double k1, k2, k3;   /* observer gains (their poles: see track_step) */
    double eh, edh, bh;  /* observed swing error, its rate, the disturbance (m/s^2) */
    double vT0, vl0, l0; /* trolley and hoist speeds, cable, at the last period's start */
    double u0[2];        /* last commanded trolley and hoist accelerations */
    double aff0;         /* last period's planned trolley acceleration */
    double S[2][2];      /* drive gain estimates: sum a u, sum u u (forgetting) */
    double bw, dD;       /* the steady disturbance (m/s^2) and the damping error (1/s) */
    double sd[2];        /* sensitivity of the observed swing error (and rate) to dD */
    double vrr0;         /* last period's reference swing rate */
    /* the camera: a new sample is a changed value; its delay is the candidate
     * (0 .. TRACK_NDELAY - 1 periods) whose predicted spreader positions
     * explain the samples best (squared innovations, forgotten) */
    double xT_hist[TRACK_NDELAY]; /* trolley X_T (encoder) at the last periods (ring, by k), m */
    double rr_hist[TRACK_NDELAY]; /* the reference swing r_x,ref (and wind offset) there, m */
    double sse[TRACK_NDELAY];
    double nsse;         /* the samples in sse (forgotten the same way) */
    double bank[TRACK_NDELAY][3]; /* camera_delay_max: one observer (e^, e^', b^) per candidate delay */
    double meas0;        /* last sample */
    long k, k_sample;    /* period count, period of the last new sample */
    int jd;              /* the delay chosen, periods */
    double gn[2];        /* estimated drive gains (trolley, hoist) */
    tune_ref *cur;       /* the reference re-planned from the measured state (NULL: ref) */
    int cur_kept;        /* cur is the reference's prototype's (tune_replan_proto): not the flight's to free */
    long iters_replan;   /* the successful re-plans' Ipopt iterations (plan_get_iterations) */
    double t0;           /* cur's time 0 in the flight's time, s */
    double b_plan;       /* the disturbance (m/s^2) cur was planned with */
    double next_replan;  /* s */
    double lost;         /* trolley speed the saturation has cost since the last re-plan, m/s */
    double next_deficit; /* no re-plan on the deficit before this time, s */
    int nreplan, nreplan_fail;
    /* replan_arrive (tune_arrive_set): the hoist's profile for the reference arr.ref (a damping re-plan's) */
    tune_arrive arr;
    int nbehind;         /* replan_behind: its re-plan tried (once a flight) */
    int behind_ok;       /* and made (replan_behind_keep: the later re-plans at its margin) */
    int first;
    /* replan_damping: a bank of swing observers (e, e', b^) over D_r scales (tune_damp_scale),
     * each predicted with its D_r on the observed swing and corrected by its own innovation (at
     * the camera's delay as the observer's), their squared innovations forgotten over
     * TUNE_DAMP_MEMORY; the estimate tune_damp_settle's */
    double dscale, Dr_plan;  /* the reference flown was planned with D_r times dscale, Dr_plan (the observer's) */
    /* (the banks' rows TRACK_DROW, TRACK_CROW long and 64-byte aligned: their loops' vector loads and
     * stores never split a cache line, a load then takes the value of the last period's store) */
    _Alignas(64) double dbank[4][TRACK_DROW]; /* [i][j]: candidate j's e, e', b^ (and b^' with damp_bank_rate),
                                               * by component (the bank's loops vectorise); damp_bank_wind's
                                               * second bank's candidate j at TUNE_NDAMP + j (both in one loop) */
    double bL[4];        /* damp_bank_rate: the bank's gains for a sample bL_n periods of bL_Tc s after the last */
    long bL_n;
    double bL_Tc;
    _Alignas(64) double Dj[TRACK_DROW]; /* the candidates' D_r, 1/s: Dr0 * tune_damp_scale(j), once a flight (the
                                * second bank's the same, at TUNE_NDAMP + j) */
    _Alignas(64) double dsse[TRACK_DROW]; /* (the second bank's at TUNE_NDAMP + j) */
    double dsse_plan, dn;
    _Alignas(64) double dm[TRACK_DROW]; /* their innovations (and the observer's) smoothed over TUNE_DAMP_SMOOTH */
    double dm_obs;
    _Alignas(64) double bg[3][TRACK_DROW]; /* damp_bank_wind: both banks' gains by candidate, for the gains bg_key */
    double bg_key[6];
    double damp_est, damp_ref, damp_since, next_damp;
    int damp_jb;
    double bk1, bk2, bk3; /* the bank's observer gains (damp_bank_disturbance; else the observer's k1..k3) */
    /* damp_bank_wind: a second bank, at damp_bank_disturbance's pole from the start (its candidates'
     * e, e', b^; smoothed innovations; squared; the estimate and its settling), whose estimate the
     * damping re-plan takes once the steady wind estimated exceeds damp_bank_wind (ww.seen); the
     * observer's own sums (dsse_plan, dn) the first bank's; its e, e', b^, smoothed and squared
     * innovations in dbank, dm, dsse at TUNE_NDAMP + j */
    double wk1, wk2, wk3, wg1;
    long wg_n;
    tune_wind_watch ww; /* its estimate, and whether the wind was seen (tune_impl.h) */
    double dfd, das, dfd_Tc; /* exp(-n Tc / TUNE_DAMP_MEMORY), 1 - exp(-n Tc / TUNE_DAMP_SMOOTH) at n = dfd_n */
    double dg1;              /* 1 - pow(1 - bk1, n) there (bk1 is set once a flight) */
    long dfd_n;
    /* replan_gain (track_gain_*): per drive (trolley, hoist) the fit of the encoder acceleration
     * on the command (tune_gain_fit: its quality, a lag is no gain; the settling estimate and since
     * when), the gains (<= 1) the reference flown was planned with */
    struct {
        tune_gain_fit fit[2];
        double plan[2], next;
        double f, f_Tc; /* tune_gain_forget(o, f_Tc) (f_Tc 0: none yet) */
        int nrep; /* c->nreplan when plan was last set */
        int weak; /* replan_brake: the trolley's fit last settled below the gain planned with */
    } gq;
    double gf, gf_Tc; /* tune_gain_forget(o, gf_Tc) (gf_Tc 0: none yet) */
    /* drive_lag_max (track_lag_*): per drive (trolley, hoist) the bank of candidate lags
     * (tune_lag_update), the lag taken (s); the candidates' constants at Tc */
    struct {
        tune_lag_bank b[2];
        double tau[2];
        int on[2]; /* the drive's lag led (the trolley's) and its fit its gain: drive_lag_max, or
                    * replan_behind's re-plan made (the bank then watched until it) */
        double e[TUNE_NLAG], be[TUNE_NLAG], Tc;
        /* replan_behind alone (no drive_lag_max): the trolley bank's periods logged (the command
         * u and acceleration a; log_Tc, log_f, log_umin the same for every logged period) and
         * replayed only when track_behind reads the bank, when the log is full, or when Tc, f or
         * umin change: a flight that never falls behind never pays for the bank; the same
         * operations in the same order, the same bits */
        double (*log)[2]; /* TRACK_LAG_LOG entries, tune_fly's (not cleared: each written before it is read) */
        double log_Tc, log_f, log_umin;
        int log_n;
    } lq;
    /* per-period constants computed once (the same values: the same bits) */
    double df, df_Tc;        /* exp(-n Tc / TRACK_DELAY_MEMORY) at n = df_n, Tc = df_Tc */
    long df_n;
    double pg, pg_k1;        /* pow(1 - k1, n) at n = pg_n, k1 = pg_k1 */
    long pg_n;
    /* replan_cable (track_cable_*): the cable offset corrected (the loop's cable is the measured
     * less loff, m) and a bank of swing observers (e, e', b^) over offsets TRACK_CABLE_OFF(j),
     * each predicted with its cable on the observed swing and corrected by its own innovation,
     * their smoothed squared innovations forgotten over TRACK_CABLE_MEMORY, as the damping bank's */
    double loff;
    double lr0, alr0; /* the last period's reference cable (m) and hoist acceleration (m/s^2) */
    _Alignas(64) double cbank[3][TRACK_CROW]; /* [i][j]: candidate j's e, e', b^, by component (its loops vectorise) */
    _Alignas(64) double csse[TRACK_CROW];
    double cn;
    _Alignas(64) double cm[TRACK_CROW];
    tune_cable_watch cw;
    double ck1, ck2, ck3; /* the cable bank's observer gains (TRACK_CABLE_BANDWIDTH) */
    double cf, cas, cf_Tc; /* exp(-n Tc / TRACK_CABLE_MEMORY), 1 - exp(-n Tc / TUNE_DAMP_SMOOTH) at n = cf_n */
    double cg1;            /* 1 - pow(1 - ck1, n) there (ck1 is set once a flight) */
    long cf_n;
    /* replan_wind: the steady part of the disturbance, tune_wind_smooth's 2 wl - wl2 */
    double wf, wl, wl2;
    double next_wind;        /* no re-plan on the wind before this time, s */
    int nwind;               /* the wind's re-plans so far */
    /* the reference at the period's end as track_reference evaluated it for the flight core's
     * deviation (the next period's start: track_step takes it from here instead of evaluating
     * it again, the same values), valid for the reference re_ref at re_tr after re_nreplan
     * re-plans */
    struct {
        const tune_ref *ref;
        double tr;
        int nreplan;
        double xT, vT, l, vl, rx, vrx;
    } re;
    int damp_low; /* damp_bank_low_ratio: the first bank's estimate taken at that looser ratio only */
    double damp_lref, damp_lsince; /* (its own hold) */
    double wl_ref, wl_since; /* damp_bank_wind_low: the second bank's looser settling's own hold */
    /* obs_slow_bandwidth: the measured swing error at the last two samples, the interval between
     * them (periods), the sum of the squared second differences and their count; the slow observer on */
    double sz[2], sd2;
    double sa[2 * TUNE_SLOW_SAMPLES]; /* obs_slow_early: the |second differences|, for their median */
    long sn, snd2;
    int sk, slow; /* (sk: the samples in sz at the interval sn, up to the current) */
    double fe[3], fk[3]; /* the slow observer (e^, e^', b^) the loop then reads, its gains */
} track_ctl;

/* the re-plan's problem: base's with the start x0, the force F_s, D_r times D_r_scale, the true
 * limits times the estimated gains below 1 (and the trolley's times margin) */
static void replan_spec(const tune_ref *base, const double x0[CRANE_NX], const double F_s[2], const double gn[CRANE_NU],
                        double margin, int retries, double D_r_scale, plan_spec *sp)
{
    *sp = base->spec;
    sp->params.D_r *= D_r_scale;
    sp->retries = retries;
    sp->limits = base->act;
    sp->limits.acc[CRANE_X_T] *= margin;
    for (int q = 0; q < CRANE_NU; q++)
        if (gn[q] < 1.0)
            sp->limits.acc[q] *= gn[q];
    memcpy(sp->x0, x0, sizeof sp->x0);
    sp->params.F_s[0] = F_s[0];
    sp->params.F_s[1] = F_s[1];
    sp->print_level = 0;
}

/* the prototype of (tail_of, tail, margin, D_r_scale rounded) (tune_impl.h): solved, or NULL */
static int proto_same(const tune_proto *e, double tail, double margin, const long q[3], double grid, const long dx[6])
{
    return e->tail == tail && e->margin == margin && !memcmp(e->q, q, sizeof e->q) && e->grid == grid &&
           !memcmp(e->dx, dx, sizeof e->dx);
}
static double proto_unq(long q) { return pow(1.0 + TUNE_PROTO_DSCALE, (double)q); }
static long proto_q(double x) { return lround(log(x) / log1p(TUNE_PROTO_DSCALE)); }
/* the key of a D_r scale and the drives' estimated gains (those below 1 scale the limits) */
static void proto_key(double D_r_scale, const double gn[CRANE_NU], long q[3])
{
    q[0] = proto_q(D_r_scale);
    q[1] = gn[CRANE_X_T] < 1.0 ? proto_q(gn[CRANE_X_T]) : 0;
    q[2] = gn[CRANE_L] < 1.0 ? proto_q(gn[CRANE_L]) : 0;
}

static plan *proto_solve(const tune_ref *base, const tune_ref *tail_of, double tail, double margin, int retries,
                         const long q[3], double grid, const long dx[6])
{
    double x0[CRANE_NX], gn[CRANE_NU] = {1.0, 1.0, 1.0, proto_unq(q[1]), proto_unq(q[2])}, dq = proto_unq(q[0]);
    memcpy(x0, base->spec.x0, sizeof x0);
    tune_ref_eval(tail_of, tail, &x0[CRANE_X_T], &x0[CRANE_RATE(CRANE_X_T)], &x0[CRANE_L], &x0[CRANE_RATE(CRANE_L)],
                  &x0[CRANE_R_X], &x0[CRANE_RATE(CRANE_R_X)], NULL, NULL);
    static const int xi[6] = {CRANE_X_T, CRANE_RATE(CRANE_X_T), CRANE_L, CRANE_RATE(CRANE_L), CRANE_R_X,
                              CRANE_RATE(CRANE_R_X)};
    for (int k = 0; k < 6; k++)
        x0[xi[k]] += grid * (double)dx[k];
    plan_spec sp;
    replan_spec(base, x0, base->spec.params.F_s, gn, margin, retries, dq, &sp);
    plan *p = plan_create(&sp);
    if (p && plan_status(p) == PLAN_OPTIMAL &&
        plan_set_guess_tail(p, tail_of->a, tail_of->nseg, tail_of->tau, tail) == PLAN_OPTIMAL &&
        plan_solve(p) == PLAN_OPTIMAL)
        return p;
    plan_free(p);
    return NULL;
}

/* the kept entry of tail_of's prototype at (tail, margin, q, grid, dx), solved and kept when missing;
 * returns with c->lock held; NULL when the ring is full (then *own the prototype solved, or
 * NULL: the caller's to free) */
static tune_proto *proto_entry(struct tune_protos *c, const tune_ref *base, const tune_ref *tail_of, double tail,
                               double margin, int retries, const long q[3], double grid, const long dx[6],
                               plan **own)
{
    *own = NULL;
    pthread_mutex_lock(&c->lock);
    for (int i = 0; i < c->n; i++)
        if (proto_same(&c->e[i], tail, margin, q, grid, dx))
            return &c->e[i];
    pthread_mutex_unlock(&c->lock);
    plan *pp = proto_solve(base, tail_of, tail, margin, retries, q, grid, dx);
    pthread_mutex_lock(&c->lock);
    for (int i = 0; i < c->n; i++)
        if (proto_same(&c->e[i], tail, margin, q, grid, dx)) {
            plan_free(pp); /* another thread kept the same prototype meanwhile */
            return &c->e[i];
        }
    if (c->n == TUNE_PROTO_MAX) {
        *own = pp;
        return NULL;
    }
    tune_proto *e = &c->e[c->n++];
    memset(e, 0, sizeof *e);
    e->tail = tail;
    e->margin = margin;
    memcpy(e->q, q, sizeof e->q);
    e->grid = grid;
    memcpy(e->dx, dx, sizeof e->dx);
    e->p = pp;
    return e;
}


/* p's warm start from the prototype of tail_of at tail (kept, else solved and kept): 1 when
 * set, 0 when the prototype failed (or memory), -1 on a failed plan_set_guess */
static int proto_guess(plan *p, const tune_ref *base, const tune_ref *tail_of, double tail, double margin, int retries,
                       double D_r_scale, const double gn[CRANE_NU])
{
    long q[3];
    proto_key(D_r_scale, gn, q);
    struct tune_protos *c = tail_of->protos;
    if (!c)
        return 0;
    plan *own = NULL;
    static const long dx0[6] = {0, 0, 0, 0, 0, 0};
    tune_proto *e = proto_entry(c, base, tail_of, tail, margin, retries, q, 0.0, dx0, &own);
    const plan *from = e ? e->p : own;
    int r = from ? (plan_set_guess(p, from) == PLAN_OPTIMAL ? 1 : -1) : 0;
    pthread_mutex_unlock(&c->lock);
    plan_free(own);
    return r;
}

tune_ref *tune_replan_proto(const tune_ref *base, const tune_ref *tail_of, double tail, double margin, int retries,
                            double D_r_scale, const double gn[CRANE_NU], double grid, const double meas[6],
                            double *dq, int *kept)
{
    struct tune_protos *c = tail_of->protos;
    *kept = 0;
    if (!c)
        return NULL;
    long q[3];
    proto_key(D_r_scale, gn, q);
    *dq = proto_unq(q[0]);
    plan *own = NULL;
    tune_ref *r = NULL;
    char err[512];
    double ref[6];
    long dx[6];
    tune_ref_eval(tail_of, tail, &ref[0], &ref[1], &ref[2], &ref[3], &ref[4], &ref[5], NULL, NULL);
    for (int k = 0; k < 6; k++)
        dx[k] = grid > 0.0 ? lround((meas[k] - ref[k]) / grid) : 0;
    tune_proto *e = proto_entry(c, base, tail_of, tail, margin, retries, q, grid, dx, &own);
    if (e && e->p && !e->ref && !e->ref_failed) {
        if (tune_ref_create(e->p, &e->ref, err, sizeof err) == TUNE_OK) {
            e->ref->act = base->act;
            e->ref->T_true = base->T_true;
        } else {
            e->ref_failed = 1;
        }
    }
    if (e) {
        r = e->ref;
        *kept = r != NULL;
    } else if (own && tune_ref_create(own, &r, err, sizeof err) == TUNE_OK) {
        r->act = base->act;
        r->T_true = base->T_true;
    }
    pthread_mutex_unlock(&c->lock);
    plan_free(own);
    return r;
}

int tune_replan(const tune_ref *base, const double x0[CRANE_NX], const double F_s[2],
                const double gn[CRANE_NU], double margin, int retries, const plan *last, const tune_ref *tail_of,
                double tail, int proto, double D_r_scale, tune_ref **nr_out, plan **p_out)
{
    plan_spec sp;
    replan_spec(base, x0, F_s, gn, margin, retries, D_r_scale, &sp);
    plan *p = plan_create(&sp);
    tune_ref *nr = NULL;
    char err[512];
    int guess = 1;
    if (p && plan_status(p) == PLAN_OPTIMAL) {
        int pg = proto && tail_of ? proto_guess(p, base, tail_of, tail, margin, retries, D_r_scale, gn) : 0;
        if (pg)
            guess = pg > 0;
        else if (tail_of)
            guess = plan_set_guess_tail(p, tail_of->a, tail_of->nseg, tail_of->tau, tail) == PLAN_OPTIMAL;
        else if (last)
            guess = plan_set_guess(p, last) == PLAN_OPTIMAL;
    }
    if (p && plan_status(p) == PLAN_OPTIMAL && guess && plan_solve(p) == PLAN_OPTIMAL &&
        tune_ref_create(p, &nr, err, sizeof err) == TUNE_OK) {
        nr->act = base->act;
        nr->T_true = base->T_true;
        *nr_out = nr;
        *p_out = p;
        return 0;
    }
    plan_free(p);
    return -1;
}

double tune_damp_scale(int j) { return exp2(0.25 * (double)(j - TUNE_NDAMP / 2)); }

/* damp_bank_wind's second bank (tune_impl.h; the 2D and the 3D controller's) */
void tune_wind_bank_gains(const tune_fly_opts *o, double Tc, double *k1, double *k2, double *k3)
{
    tune_fly_opts ob = *o;
    ob.obs_disturbance = o->damp_bank_disturbance;
    tune_obs_gains(&ob, Tc, k1, k2, k3);
}
void tune_wind_watch_reset(tune_wind_watch *w)
{
    w->est = w->ref = 0.0;
    w->since = -1.0;
    w->jb = TUNE_NDAMP / 2;
    w->seen = 0;
}
void tune_wind_watch_restart(tune_wind_watch *w)
{
    w->est = 0.0;
    w->since = -1.0;
}
void tune_wind_watch_see(tune_wind_watch *w, const tune_fly_opts *o, double wind)
{
    if (tune_wind_bank(o) && fabs(wind) > o->damp_bank_wind)
        w->seen = 1; /* (the wind seen: the second bank's estimate from now on) */
}
double tune_wind_watch_settle(tune_wind_watch *w, const double sse[TUNE_NDAMP], double sse_plan, double dn, double t)
{
    w->est = tune_damp_settle(sse, sse_plan, dn, t, &w->ref, &w->since, &w->jb);
    return w->est;
}
double tune_wind_watch_settle_jb(tune_wind_watch *w, const double sse[TUNE_NDAMP], int jb0, double sse_plan, double dn,
                                 double t)
{
    w->est = tune_damp_settle_jb(sse, jb0, sse_plan, dn, t, &w->ref, &w->since, &w->jb);
    return w->est;
}

/* tune_damp_settle_ratio's estimate: the best candidate jb0 leaving less than ratio of the
 * observer's squared innovations, refined by a parabola through its neighbours, once it has held
 * within TUNE_DAMP_SETTLE for TUNE_DAMP_HOLD; edge (damp_bank_wind_edge): the range's upper end
 * too, taken as it is (no parabola there: tune_damp_scale(TUNE_NDAMP - 1), x4) */
static double damp_settle(const double sse[TUNE_NDAMP], int jb0, double sse_plan, double dn, double t, double *ref,
                          double *since, int *jb_out, double ratio, int edge)
{
    const int jb = jb0;
    const int top = edge && jb == TUNE_NDAMP - 1;
    if (dn < TUNE_DAMP_SAMPLES || !(sse[jb] < ratio * sse_plan) || jb == 0 || (jb == TUNE_NDAMP - 1 && !top)) {
        *since = -1.0;
        return 0.0;
    }
    double off = 0.0;
    if (!top) {
        const double y0 = sse[jb - 1], y1 = sse[jb], y2 = sse[jb + 1], q = y0 - 2.0 * y1 + y2;
        if (q > 0.0) off = 0.5 * (y0 - y2) / q;
    }
    double est = exp2(0.25 * ((double)jb + off - (double)(TUNE_NDAMP / 2)));
    if (*since < 0.0 || fabs(est / *ref - 1.0) > TUNE_DAMP_SETTLE) {
        *ref = est;
        *since = t;
    }
    if (t - *since < TUNE_DAMP_HOLD)
        return 0.0;
    *jb_out = jb;
    return est;
}

/* damp_bank_wind_ratio (tune_impl.h): a gust that swells near the swing's frequency (mix_03: 436 N
 * of gust on 1791 N, 8 s period) leaves the second bank's best candidate, right within a step
 * (x2.38-2.83 for the true x2.47), 0.13 of the observer's squared innovations for the whole move:
 * at TUNE_DAMP_RATIO it settles 3.6 s before the end, where the re-plan fails; the estimates such a
 * ratio settles wrongly lie near the plan (x0.8-1.1 on wind_2kN, mix_04, mix_18) or below it (x0.48
 * for select_mix_09's x0.715), so the looser ratio takes only an estimate at least TUNE_WIND_FAR
 * times the damping planned (a gust's swell reads as more damping, not less) */
double tune_wind_watch_settle_ratio(tune_wind_watch *w, const double sse[TUNE_NDAMP], int jb0, double sse_plan,
                                    double dn, double t, double ratio, double dscale)
{
    return tune_wind_watch_settle_edge(w, sse, jb0, sse_plan, dn, t, ratio, dscale, 0);
}
/* damp_bank_wind_edge: mix_03 (D_r x2.47 under 1791 N and 436 N of gust) at 7 m has the second bank's
 * best candidate at the range's end, x4, from 5.5 s to the end (x3.36 within 0.01 of its sums: the bank
 * cannot tell them apart), at 0.15 -> 0.11 of the observer's sums: never interior, nothing settles
 * (+55.02 mm); taken at 0.16 it re-plans at x4 at 5.79 s and then at x1.90 at 8.84 s: +10.02 mm */
double tune_wind_watch_settle_edge(tune_wind_watch *w, const double sse[TUNE_NDAMP], int jb0, double sse_plan,
                                   double dn, double t, double ratio, double dscale, int edge)
{
    w->est = damp_settle(sse, jb0, sse_plan, dn, t, &w->ref, &w->since, &w->jb, ratio, edge);
    if (w->est > 0.0 && !(sse[jb0] < TUNE_DAMP_RATIO * sse_plan) && w->est / dscale < TUNE_WIND_FAR)
        w->est = 0.0;
    return w->est;
}

double tune_damp_settle(const double sse[TUNE_NDAMP], double sse_plan, double dn, double t, double *ref, double *since,
                        int *jb_out)
{
    return tune_damp_settle_jb(sse, tune_argmin(sse, TUNE_NDAMP), sse_plan, dn, t, ref, since, jb_out);
}
double tune_damp_settle_jb(const double sse[TUNE_NDAMP], int jb0, double sse_plan, double dn, double t, double *ref,
                           double *since, int *jb_out)
{
    return tune_damp_settle_ratio(sse, jb0, sse_plan, dn, t, ref, since, jb_out, TUNE_DAMP_RATIO);
}
double tune_damp_settle_ratio(const double sse[TUNE_NDAMP], int jb0, double sse_plan, double dn, double t, double *ref,
                              double *since, int *jb_out, double ratio)
{
    return damp_settle(sse, jb0, sse_plan, dn, t, ref, since, jb_out, ratio, 0);
}

/* damp_bank_low_ratio (README issue 16, "A damping below the plan under noise"): the first damping
 * bank settles also where its best candidate jd leaves less than the key of the observer's smoothed
 * squared innovations (not only TUNE_DAMP_RATIO's), when its estimate is at most TUNE_DAMP_LOW_FAR
 * times the damping planned: mix_11 (D_r x0.536, 9 mm of noise at 10 Hz) has its best candidate right
 * (x0.59-0.71) from 2 s on at 0.33-0.55 of those sums, never under 0.1; 0: the bank's own ratio */
double tune_damp_settle_low(const double sse[TUNE_NDAMP], int jd, double sse_plan, double dn, double t, double *ref,
                            double *since, int *jb, double lr, double dscale, double *lref, double *lsince, int *low)
{
    const double est = tune_damp_settle_jb(sse, jd, sse_plan, dn, t, ref, since, jb);
    *low = 0;
    if (!(lr > 0.0))
        return est;
    /* (its own hold: where the bank's own ratio settles, the flight as without the key) */
    int jl = *jb;
    const double rms = sqrt(sse[jd] / (dn > 1.0 ? dn : 1.0));
    double el = 0.0;
    if (rms >= TUNE_DAMP_LOW_RMS)
        el = tune_damp_settle_ratio(sse, jd, sse_plan, dn, t, lref, lsince, &jl, lr);
    else
        *lsince = -1.0;
    if (est > 0.0 || !(el > 0.0 && el / dscale <= TUNE_DAMP_LOW_FAR))
        return est;
    *jb = jl;
    *low = 1;
    return el;
}
static double track_damp_settle_low(track_ctl *c, int jd, double t)
{
    return tune_damp_settle_low(c->dsse, jd, c->dsse_plan, c->dn, t, &c->damp_ref, &c->damp_since, &c->damp_jb,
                                c->o->damp_bank_low_ratio, c->dscale, &c->damp_lref, &c->damp_lsince, &c->damp_low);
}

/* damp_bank_calm (README issue 16, "A damping between the bank's candidates"): select_mix_11's and
 * train_mix_10's D_r x1.29 alone (their other effects removed; no wind) lie between the first bank's candidates x1.19 and x1.41: its
 * best, x1.19, leaves 0.116-0.121 of the observer's squared innovations the whole move, never under
 * TUNE_DAMP_RATIO, and nothing re-plans (+36.7 / +37.0 mm at 12 m), while the second bank (its
 * disturbance state takes up the candidate's misfit) settles at x1.286-1.292 from 1.5 s on. Without a
 * wind seen and with the first bank unsettled, the second bank's settled estimate is taken where the
 * first's best candidate leaves less than the key and is within one candidate of the second's */
#define TUNE_DAMP_CALM_NEAR 0.5 /* (log2: two candidates, x1.41, of the damping planned) */
static int track_damp_calm(const track_ctl *c)
{
    const tune_fly_opts *o = c->o;
    if (!(o->damp_bank_calm > 0.0) || c->damp_est > 0.0 || !(c->ww.est > 0.0) || !(c->dn >= TUNE_DAMP_SAMPLES))
        return 0;
    if (!(fabs(log2(c->ww.est / c->dscale)) <= TUNE_DAMP_CALM_NEAR))
        return 0;
    const int jd = tune_argmin(c->dsse, TUNE_NDAMP);
    return abs(jd - c->ww.jb) <= 1 && c->dsse[jd] < o->damp_bank_calm * c->dsse_plan;
}

/* damp_bank_wind_low (README issue 16, "A damping below the plan under a wind"): select_mix_06 (D_r x0.331,
 * 1740 N with 168 N of gust, a 0.183 s hoist lag, 9.6 mm of noise) at 3 / 7 m: the wind seen, the second
 * bank's best candidate is right (x0.30-0.35 from 7 s on) but leaves 0.12-0.14 of the observer's squared
 * innovations, never under 0.1 (damp_bank_wind_ratio's looser settling takes only estimates x1.8 the plan
 * or more, and its drives' gate blocks it: the hoist's gain read 0.70): nothing re-planned, -96.55 / -77.96
 * mm. The same bank settles also at the key's ratio (its own hold) where its own has nothing and the
 * estimate is at most TUNE_DAMP_LOW_FAR (x0.75) the damping planned (damp_bank_low_ratio's rule for the
 * first bank); 0: off. tune_impl.h (the 3D controller's too) */
void tune_wind_watch_low(tune_wind_watch *w, const double sse[TUNE_NDAMP], int jw, double sse_plan, double dn,
                         double t, double low, double dscale, double *lref, double *lsince)
{
    if (w->est > 0.0) {
        *lsince = -1.0;
        return;
    }
    int jl = w->jb;
    const double el = tune_damp_settle_ratio(sse, jw, sse_plan, dn, t, lref, lsince, &jl, low);
    if (el > 0.0 && el / dscale <= TUNE_DAMP_LOW_FAR) {
        w->est = el;
        w->jb = jl;
    }
}

/* damp_bank_wind_drive (README issue 16, "The looser wind settling gated on the drives"): the
 * looser settling (damp_bank_wind_ratio, its edge) takes a residue the second bank leaves for
 * damping; a drive off its model leaves one of its own that reads as more damping (select_mix_02's
 * 0.29 s hoist lag: x2.44 at 5.93 s for the true x1.81, its hoist's gain estimated 0.70;
 * train_mix_07's 0.063 s trolley lag, its gain 0.89): so only while both drives' gains estimated in
 * flight are at least the key (mix_03's 1.035 and 1.0); 0: always (the key off). tune_impl.h
 * tune_wind_drives_fit (the 3D controller's too), on c->gn[0..2) here */

/* Re-plan the rest of the move from the sensed and observed state
 * (tune_replan): the trolley and hoist from the encoders (the cable as
 * measured), the swing and its rate from the observer, the observed
 * steady force (wind) in the model, the acceleration limits scaled by the
 * drives' estimated gains where these are below 1 (what the drives can
 * really give), the trolley's by margin too (replan_margin: authority left
 * to the feedback; 1 for the periodic re-plan), warm from the last
 * re-plan. A failed re-plan keeps the reference flown so far. */

/* the re-planned reference nr (kept: the reference's prototype, not the flight's to free) from
 * now on: the errors re-expressed about it; planned with the disturbance b (m/s^2) and D_r
 * times dscale */
static void replan_install(track_ctl *c, const fz_sense *s, tune_ref *nr, int kept, double rr, double vrr, double b,
                           double dscale)
{
    if (!c->cur_kept)
        tune_ref_free(c->cur);
    c->cur = nr;
    c->cur_kept = kept;
    c->t0 = s->t;
    c->b_plan = b;
    /* the errors are now about the new reference */
    double r1, v1;
    tune_ref_eval(nr, 0.0, NULL, NULL, NULL, NULL, &r1, &v1, NULL, NULL);
    c->eh = rr + c->eh - r1;
    c->edh = vrr + c->edh - v1;
    c->fe[0] += rr - r1; /* (obs_slow_bandwidth's observer too) */
    c->fe[1] += vrr - v1;
    for (int j = 0, nb = tune_wind_bank(c->o) ? 2 * TUNE_NDAMP : TUNE_NDAMP; j < nb && c->o->replan_damping > 0.0; j++) {
        c->dbank[0][j] += rr - r1; /* (and damp_bank_wind's second bank) */
        c->dbank[1][j] += vrr - v1;
    }
    for (int j = 0; j < TRACK_NCABLE && c->o->replan_cable > 0.0; j++) {
        c->cbank[0][j] += rr - r1;
        c->cbank[1][j] += vrr - v1;
    }
    for (int j = 0; j < TRACK_NDELAY && c->o->camera_delay_max > 0.0; j++) { /* (the delay bank too) */
        c->bank[j][0] += rr - r1;
        c->bank[j][1] += vrr - v1;
    }
    c->dscale = dscale;
    c->Dr_plan = c->Dr0 * dscale;
    c->nreplan++;
}

/* replan_hoist_fit (README issue 16, "A hoist lag read as a weak hoist in the re-plans"): the hoist's gain
 * a re-plan takes (its acceleration limit times it where below 1): the loop's estimate only where the
 * gain watch's least squares fit of the hoist's encoder acceleration on its command (track_gain_watch's,
 * forgotten over gain_time) leaves less than the key of the acceleration's square unexplained, else 1. A
 * hoist lag of 0.23-0.27 s reads as a gain at the 0.7 clamp early in the move or after its cruise
 * (train_mix_12 0.727 at 0.72 s, its fit leaving 0.11; select_mix_05 0.700 at 7.99 s, 0.69), and the
 * damping or cable re-plan then slows the hoist: its reference ends 0.06-0.10 T late (train_mix_12 3 m
 * 19.52 s for 17.80). A hoist that is only weak fits its gain exactly (mix_21 0.921, mix_15 0.908: the
 * misfit 1e-15); 0: the estimate always, the default.
 * replan_hoist_lag (docs/tracking.md issue 16, "A hoist lag's braking after a re-plan"): where the fit
 * refuses the estimate, the key instead of 1. A re-plan at the hoist's full limit brakes it at the limit
 * to the end's cable; a hoist that lags (select_mix_06's 0.183 s) starts its braking late, the loop's
 * command saturated at the limit cannot make that up, and the spreader touches down 0.7-0.9 s early at
 * 0.10-0.11 m/s, the trolley still placing it (3 / 7 / 12 m -46.58 / -61.41 / -64.35 mm; with the hoist
 * lag removed +5.82 / +4.12 / -19.08 mm at 1.00 T_opt): the re-plan at 0.85 of the limit (cases/ch7.ini)
 * leaves the loop that authority (-11.45 / -16.31 / -21.72 mm at 1.0118 / 1.0128 / 0.9918 T_opt) */
/* the fraction of the hoist's encoder acceleration's square that the gain watch's least squares fit on its
 * command leaves unexplained (0 for a drive that is only weak, more for a lag); -1 before the fit has data
 * (read by replan_hoist_fit / replan_hoist_lag and replan_damping_hoist) */
static double track_hoist_misfit(const track_ctl *c)
{
    const double *S = c->gq.fit[1].S;
    return S[0] > 0.0 && S[2] > 0.0 ? 1.0 - S[1] * S[1] / (S[0] * S[2]) : -1.0;
}
static double track_replan_hoist_gain(const track_ctl *c)
{
    const double r = c->o->replan_hoist_fit;
    if (!(r > 0.0) || !(c->gn[1] < 1.0) || track_hoist_misfit(c) < r)
        return c->gn[1];
    return c->o->replan_hoist_lag > 0.0 ? c->o->replan_hoist_lag : 1.0;
}

/* a re-plan's start: the first reference's state with the trolley and hoist from the encoders
 * (the cable as measured) and the swing and its rate from the observer about the reference's
 * rr, vrr */
static void replan_start(const track_ctl *c, const fz_sense *s, double rr, double vrr, double x0[CRANE_NX])
{
    memcpy(x0, c->ref->spec.x0, sizeof(double) * CRANE_NX);
    x0[CRANE_X_T] = s->x_T;
    x0[CRANE_RATE(CRANE_X_T)] = s->v_T;
    x0[CRANE_L] = s->l;
    x0[CRANE_RATE(CRANE_L)] = s->v_l;
    /* replan_start_clamp (docs/tracking.md issue 16, "A re-plan's start past a speed limit"): an
     * encoder speed past the drive's speed limit taken at the limit. The plant's drive settles on
     * its limit from above (select_mix_02 7 m's hoist at 12.89 s: 0.452000403 m/s of the 0.452)
     * and the planner refuses a start past it (plan.c: "the start trolley or hoist speed exceeds
     * its limit"): such a re-plan always failed; a speed within the limit is taken as it is */
    if (c->o->replan_start_clamp > 0.0)
        for (int q = 0; q < 2; q++) {
            const int i = q ? CRANE_L : CRANE_X_T;
            const double vm = c->ref->act.vel[i];
            if (fabs(x0[CRANE_RATE(i)]) > vm)
                x0[CRANE_RATE(i)] = copysign(vm, x0[CRANE_RATE(i)]);
        }
    x0[CRANE_R_X] = rr + c->eh;
    x0[CRANE_RATE(CRANE_R_X)] = vrr + c->edh;
}

/* Re-plan the rest of the move from the sensed and observed state
 * (tune_replan): the trolley and hoist from the encoders (the cable as
 * measured), the swing and its rate from the observer, the observed
 * steady force (wind) in the model, the acceleration limits scaled by the
 * drives' estimated gains where these are below 1 (what the drives can
 * really give), the trolley's by margin too (replan_margin: authority left
 * to the feedback; 1 for the periodic re-plan; replan_behind_keep: at most
 * replan_behind_margin once replan_behind's re-plan is made, the lag led;
 * replan_behind_lag: made as replan_behind's where the lag bank has found
 * a trolley lag of at least the key, not led yet),
 * warm from the rest of the reference flown (the first re-plan of a flight
 * from its reference's prototype: tune_replan's proto). A failed re-plan
 * keeps the reference flown so far. */
/* replan_wind_eq = 2: the retry about the wind's equilibrium is refused where it ends more than this
 * (of the first reference's T) after the reference flown. The retries measured on the mix and the
 * family that run longer (0.83-1.66 s, 0.047-0.09 T: the damping re-plans under a wind 3.3-3.6 s before
 * the end at D_r x2.9-3.1, mix_19's at x1.2 13 s before it) land late (mix_03 3 m 1.0626 T_opt) or,
 * where the cable reads short and the spreader touches down 1.2-1.4 s before the plan's end, off
 * (combined_strong 3 / 12 m +124 / +199 mm): such a rest has its spreader reach the target only at
 * its end (118-236 mm from it while the planned spreader descends its last 0.1 m) */
#define TRACK_WIND_EQ_LATE 0.02
/* replan_hoist_curve (README issue 16, "A hoist past its braking curve at a re-plan"): x0 (replan_start's)
 * with the hoist's rate toward the end's cable l1 cut to the key times the braking curve sqrt(2 a |l1 - l|),
 * a the hoist's limit times its gain taken below 1 (gn), where the measured rate is past that cut (at the
 * curve itself the planner finds no point either: select_mix_16 15 m at 19.54 s, 0.3775 m/s at a curve of
 * 0.37747): 1 so, 0 (x0 as replan_start's) where it is not. Past the curve no plan stops the hoist at l1
 * within its limit (the planner's end), whatever the damping, the force or the trolley's limit:
 * select_mix_16 3 m at 13.80 s, 0.7735 m left at 0.3994 m/s, needs 0.1031 m/s^2 of the 0.1 */
void tune_wind_eq_shift(double db, double g, double l, double v_l, double *q, double *vq, double *r, double *vr)
{
    double beq = db / g;
    beq = beq > 0.1 ? 0.1 : beq < -0.1 ? -0.1 : beq; /* (the feedback's clamp) */
    *q += beq * l;
    *vq += beq * v_l;
    *r -= beq * l;
    *vr -= beq * v_l;
}
static int track_hoist_curve(const track_ctl *c, const fz_sense *s, double rr, double vrr, const double gn[CRANE_NU],
                             double x0[CRANE_NX])
{
    const tune_ref *base = c->ref;
    replan_start(c, s, rr, vrr, x0);
    const double a = base->act.acc[CRANE_L] * (gn[CRANE_L] < 1.0 ? gn[CRANE_L] : 1.0);
    const double d = base->spec.l1 - x0[CRANE_L], v = x0[CRANE_RATE(CRANE_L)];
    const double f = c->o->replan_hoist_curve;
    if (!(v * d > 0.0) || !(v * v > f * f * 2.0 * a * fabs(d)))
        return 0;
    x0[CRANE_RATE(CRANE_L)] = copysign(f * sqrt(2.0 * a * fabs(d)), v);
    return 1;
}
/* replan_damping_hoist (README issue 16, "A damping re-plan braking a lagged hoist at its limit"): a
 * damping re-plan is planned a second time with the hoist's limit times the key where the gain watch's
 * least squares fit of the hoist's encoder acceleration on its command (track_replan_hoist_gain's) leaves
 * at least TRACK_HOIST_LAG_FIT of the acceleration's square unexplained (a lag fits no gain: train_mix_15
 * 0.0066 at 3.71 s, its hoist lagged 0.107 s; train_mix_05 0.021, 0.273 s; a hoist without a lag 0 to
 * 1e-15), and the second plan taken where it ends at most TRACK_HOIST_LAG_LATE (of the first reference's T)
 * after the first: the plan at the hoist's full limit brakes it onto the landing at that limit, a lagged
 * hoist runs ahead of it there with no authority left to the feedback (train_mix_15 12 m: 37 mm ahead at
 * 17.75 s with its cable read 49 mm short, touching down 1.3 s before the re-plan's end, the spreader 70 mm
 * short of the target) */
#define TRACK_HOIST_LAG_FIT 0.002
#define TRACK_HOIST_LAG_LATE 0.005
static int track_hoist_lagged(const track_ctl *c) { return track_hoist_misfit(c) >= TRACK_HOIST_LAG_FIT; }
static void track_lag_flush(track_ctl *c);
/* (cold, as replan_ref and track_first: out of track_step's hot text, where their calls' blocks
 * move too; the flight 3-5 % faster side by side, the same bits) */
__attribute__((noinline, cold)) static int replan(track_ctl *c, const fz_sense *s, double rr, double vrr, double margin,
                                                  double dscale, double end_max)
{
    const tune_ref *base = c->ref;
    double x0[CRANE_NX], F[2] = {c->bw * base->spec.params.m_s, base->spec.params.F_s[1]};
    double gn[CRANE_NU] = {1.0, 1.0, 1.0, c->gn[0], track_replan_hoist_gain(c)};
    if (c->behind_ok && c->o->replan_behind_keep > 0.0 && margin > c->o->replan_behind_margin)
        margin = c->o->replan_behind_margin; /* (replan_behind_keep) */
    /* replan_behind_lag: a trolley lag of at least the key found, not led yet: this re-plan as
     * replan_behind's (the lag-fitted gain, its margin, the lag led once it is made) */
    if (c->o->replan_behind_lag > 0.0 && !c->lq.on[0])
        track_lag_flush(c); /* (the lazy bank read: its logged periods first) */
    const int lead = c->o->replan_behind_lag > 0.0 && !c->lq.on[0] && c->lq.b[0].j > 0 &&
                     c->lq.tau[0] >= c->o->replan_behind_lag - 1e-9;
    if (lead) {
        gn[3] = c->lq.b[0].g;
        if (margin > c->o->replan_behind_margin)
            margin = c->o->replan_behind_margin;
    }
    replan_start(c, s, rr, vrr, x0);
    double bplan = c->bw;
    tune_ref *nr = NULL;
    plan *p = NULL;
    const tune_ref *rf = c->cur ? c->cur : c->ref;
    const double weq = c->o->replan_wind_eq;
    int late = 0; /* (replan_wind_eq_late: the first pass refused by replan_damping_late) */
    /* replan_hoist_curve: the re-plan failed (with replan_wind_eq's retry), tried again from the hoist's
     * rate cut to its braking curve where it is past it (hc 1) */
    for (int hc = 0; hc < (c->o->replan_hoist_curve > 0.0 ? 2 : 1); hc++) {
        if (hc == 1) {
            if (!track_hoist_curve(c, s, rr, vrr, gn, x0))
                break;
            bplan = c->bw;
            F[0] = c->bw * base->spec.params.m_s;
            late = 0;
        }
        for (int pass = weq == 1.0 ? 1 : 0; pass < (weq > 0.0 ? 2 : 1); pass++) {
            if (pass == 1) {
                /* (replan_wind_eq: about the rest of the wind's equilibrium, as the feedback's offset;
                 * 2: only where the re-plan with the observed wind in the model failed) */
                bplan = c->b_plan;
                F[0] = bplan * base->spec.params.m_s;
                tune_wind_eq_shift(c->bw - c->b_plan, c->g, s->l, s->v_l, &x0[CRANE_X_T], &x0[CRANE_RATE(CRANE_X_T)],
                                   &x0[CRANE_R_X], &x0[CRANE_RATE(CRANE_R_X)]);
            }
            if (tune_replan(base, x0, F, gn, margin, base->spec.retries, NULL, rf, s->t - c->t0, !c->cur, dscale, &nr,
                            &p)) {
                if (late)
                    return 1; /* (replan_wind_eq_late's retry failed: refused late, as without it) */
                continue;
            }
            c->iters_replan += plan_get_iterations(p);
            plan_free(p);
            if (pass == 1 && weq == 2.0 &&
                s->t + nr->T > c->t0 + rf->T + (late ? c->o->replan_wind_eq_late : TRACK_WIND_EQ_LATE) * c->ref->T) {
                tune_ref_free(nr); /* (replan_wind_eq's retry ending late: refused, the failure kept) */
                if (late)
                    return 1;
                break;
            }
            if (s->t + nr->T > end_max) { /* (replan_damping_late) */
                tune_ref_free(nr);
                /* replan_wind_eq_late: the damping re-plan with the observed wind in the model refused late,
                 * tried once more about the wind's equilibrium (pass 1) where the wind is off the plan's */
                if (pass == 0 && weq == 2.0 && c->o->replan_wind_eq_late > 0.0 && c->bw != c->b_plan) {
                    late = 1;
                    continue;
                }
                return 1;
            }
            if (c->o->replan_damping_hoist > 0.0 && dscale != c->dscale && track_hoist_lagged(c)) {
                /* replan_damping_hoist: the same problem with the hoist's limit times the key, taken where
                 * it ends at most TRACK_HOIST_LAG_LATE after the plan at the full limit */
                double gh[CRANE_NU];
                memcpy(gh, gn, sizeof gh);
                gh[CRANE_L] = (gh[CRANE_L] < 1.0 ? gh[CRANE_L] : 1.0) * c->o->replan_damping_hoist;
                tune_ref *nh = NULL;
                plan *ph = NULL;
                if (!tune_replan(base, x0, F, gh, margin, base->spec.retries, NULL, rf, s->t - c->t0, 0, dscale, &nh,
                                 &ph)) {
                    c->iters_replan += plan_get_iterations(ph);
                    plan_free(ph);
                    if (nh->T <= nr->T + TRACK_HOIST_LAG_LATE * c->ref->T) {
                        tune_ref_free(nr);
                        nr = nh;
                    } else {
                        tune_ref_free(nh);
                    }
                }
            }
            replan_install(c, s, nr, 0, rr, vrr, bplan, dscale);
            if (lead) { /* (replan_behind_lag: as track_behind's) */
                c->gn[0] = gn[3];
                c->lq.on[0] = 1;
                c->behind_ok = 1;
            }
            return 0;
        }
    }
    c->nreplan_fail++;
    return -1;
}

/* replan_damping_grid: the damping re-plan of the reference given from the measured state rounded
 * to the grid about the reference's (its prototype, kept in it: tune_replan_proto), D_r times
 * dscale and the limits times the gains rounded, the base's force; the rest of the errors
 * carried over (re-expressed about the new reference) */
__attribute__((noinline, cold)) static int replan_ref(track_ctl *c, const fz_sense *s, double rr, double vrr,
                                                      double dscale, double end_max)
{
    const tune_ref *base = c->ref;
    double dq = 1.0;
    int kept = 0;
    const double gn[CRANE_NU] = {1.0, 1.0, 1.0, c->gn[0], track_replan_hoist_gain(c)};
    const double meas[6] = {s->x_T, s->v_T, s->l, s->v_l, rr + c->eh, vrr + c->edh};
    const double margin = c->behind_ok && c->o->replan_behind_keep > 0.0 ? c->o->replan_behind_margin : 1.0;
    tune_ref *nr = tune_replan_proto(base, base, s->t - c->t0, margin, base->spec.retries, dscale, gn,
                                     c->o->replan_damping_grid, meas, &dq, &kept);
    if (!nr) {
        c->nreplan_fail++;
        return -1;
    }
    if (s->t + nr->T > end_max) { /* (replan_damping_late; a kept prototype stays the reference's) */
        if (!kept)
            tune_ref_free(nr);
        return 1;
    }
    replan_install(c, s, nr, kept, rr, vrr, base->spec.params.F_s[0] / base->spec.params.m_s, dq);
    return 0;
}

/* replan_gain: re-plan the rest of the move at the drives' estimated gains (replan's: the
 * acceleration limits times the gains below 1; the plant's speed limit stays: a weak drive's
 * saturated command (v_max - v) / T_c still closes the gap to v_max by its gain each period) when
 * the trolley's estimate has settled (tune_gain_fit_update, tune_impl.h: within TUNE_GAIN_SETTLE
 * for TUNE_GAIN_HOLD s, the least squares fit explaining all but TUNE_GAIN_FIT of the
 * acceleration's square: a lag fits no gain) and differs from the gain the reference was planned
 * with (1 at first) by more than replan_gain; replan_gap apart, none within replan_stop of the
 * reference's end. The plant's weak drive gives g a_c of the command a_c: a plan at the true limits asks a_max of a drive that
 * gives g a_max, its feed-forward divided by g saturates, and the loop lands on time but off
 * target (trolley 10% weak, 12 m: 42 mm); the plan at g a_max it can follow. */
void tune_gain_fit_reset(tune_gain_fit *g)
{
    memset(g, 0, sizeof *g);
    g->ref = 1.0;
    g->since = -1.0;
}

int tune_gain_fit_update(tune_gain_fit *g, double a, double u, double acc, double f, double t)
{
    double *S = g->S;
    S[0] = f * S[0] + a * a;
    S[1] = f * S[1] + a * u;
    S[2] = f * S[2] + u * u;
    double umin = 0.02 * acc;
    if (!(S[2] > umin * umin / (1.0 - f)) || !(S[0] > 0.0)) {
        g->since = -1.0;
        return 0;
    }
    double gg = S[1] / S[2], miss = 1.0 - S[1] * S[1] / (S[0] * S[2]);
    if (g->since < 0.0 || fabs(gg / g->ref - 1.0) > TUNE_GAIN_SETTLE || !(miss < TUNE_GAIN_FIT)) {
        g->ref = gg;
        g->since = miss < TUNE_GAIN_FIT ? t : -1.0;
        return 0;
    }
    return t - g->since >= TUNE_GAIN_HOLD;
}

static void track_gain_reset(track_ctl *c)
{
    memset(&c->gq, 0, sizeof c->gq);
    for (int i = 0; i < 2; i++) {
        tune_gain_fit_reset(&c->gq.fit[i]);
        c->gq.plan[i] = 1.0;
    }
}

double tune_gain_demand(const tune_ref *ref, double tr, int q)
{
    int k0 = tr > 0.0 ? (int)(tr / ref->tau) : 0;
    double m = 0.0;
    for (int k = k0; k < ref->nseg; k++)
        m = fmax(m, fabs(ref->a[k * CRANE_NU + q]));
    return m;
}

/* the period's encoder accelerations a[i] on the last commands into the fit's sums; 1 when the
 * gain of some drive has settled and differs from the planned one by more than replan_gain, and
 * the drive is stronger than planned or the rest of the reference asks more of it than it gives
 * (a weak trolley on a hoist-limited move follows its plan: no re-plan) */
/* replan_brake: the trolley's settled estimate at least this far below the gain planned with (train_mix_16's
 * 0.986; without it, any settled estimate below the plan: wind_2kN 12 m -110.6 mm, 1.19 T_opt, the family 3 -> 6
 * of 38) */
#define TRACK_BRAKE_WEAK 0.01

static int track_gain_watch(track_ctl *c, const fz_sense *s, double t, const double a[2])
{
    const tune_fly_opts *o = c->o;
    if (c->gq.nrep != c->nreplan) {
        /* another trigger re-planned: at the gains then (replan_spec's) */
        for (int i = 0; i < 2; i++)
            c->gq.plan[i] = c->gn[i] < 1.0 ? c->gn[i] : 1.0;
        c->gq.nrep = c->nreplan;
    }
    double Tc = s->period;
    if (!(Tc == c->gq.f_Tc)) { /* exp(-Tc / gain_time), once a period length */
        c->gq.f = tune_gain_forget(o, Tc);
        c->gq.f_Tc = Tc;
    }
    const double f = c->gq.f;
    const double acc[2] = {c->ref->act.acc[CRANE_X_T], c->ref->act.acc[CRANE_L]};
    int fire = 0;
    for (int i = 0; i < 2; i++) {
        if (!tune_gain_fit_update(&c->gq.fit[i], a[i], c->u0[i], acc[i], f, t))
            continue;
        double ge = c->gn[i] < 1.0 ? c->gn[i] : 1.0;
        if (i == 0)
            c->gq.weak = ge < c->gq.plan[0] - TRACK_BRAKE_WEAK;
        /* the trolley's only: a weak hoist is left to the braking curve (touchdown_speed). Re-planned,
         * a hoist-limited move lands at rest but late (hoist_weak 3 m 0.961 -> 1.028 T_opt), which a
         * cable read long then pushes past 1.05 (gen_mix.py's mix_15, 0.908 hoist and 56 mm: 1.013 ->
         * 1.082 at 3 m, 1.023 -> 1.139 at 12 m; the mix 44 -> 43 misses of 96 trolley-only) */
        if (i == 0 && fabs(ge - c->gq.plan[i]) > o->replan_gain) {
            const tune_ref *rf = c->cur ? c->cur : c->ref;
            int q = i ? CRANE_L : CRANE_X_T;
            if (ge > c->gq.plan[i] || tune_gain_demand(rf, t - c->t0, q) > ge * acc[i])
                fire = 1;
        }
    }
    return fire;
}

/* the trigger (track_step's start): the rest of the move re-planned at the gains */
static void track_gain_replan(track_ctl *c, const fz_sense *s, double t, const double a[2])
{
    const tune_fly_opts *o = c->o;
    if (!track_gain_watch(c, s, t, a) || t < c->gq.next)
        return;
    const tune_ref *rf = c->cur ? c->cur : c->ref;
    c->gq.next = t + o->replan_gap;
    if (!(t - c->t0 < rf->T - o->replan_stop))
        return;
    double rr0, vrr0;
    tune_ref_eval(rf, t - c->t0, NULL, NULL, NULL, NULL, &rr0, &vrr0, NULL, NULL);
    if (replan(c, s, rr0, vrr0, o->replan_gain_margin, c->dscale, INFINITY) == 0) {
        for (int i = 0; i < 2; i++)
            c->gq.plan[i] = c->gn[i] < 1.0 ? c->gn[i] : 1.0;
        c->gq.nrep = c->nreplan;
    }
}


/* drive_lag_max (issue 16): the drives' first-order lags estimated in flight, led in the
 * feed-forward. Why (rtg_track_family, drive_lags: both drives 0.3 s): a lagged drive gives
 * its acceleration tau late, so the trolley trails its plan by tau v; at the speed limit it cannot
 * catch up (0.25 m behind over the whole cruise at 15 m), and the loop's gain estimate, a least
 * squares of the encoder acceleration on the command that a lag fits badly, falls to its 0.7
 * clamp, so every command is 1.43 times too strong; the deficit is made up at the end, during
 * the plan's swing-cancelling approach: 17.6 mm at 12 m, +62 / -55 mm at 15 / 16 m. Per drive
 * a bank of TUNE_NLAG candidate lags tau_j (0 .. drive_lag_max), each the plant's discrete lag
 * (fuzzy/flight.c) applied to the commands given: its state d and its period mean
 * m = u + (d - u) (tau/T_c)(1 - e^{-T_c/tau}), d = u + (d - u) e^{-T_c/tau}; the least squares
 * of the encoder acceleration on m per candidate, forgotten as the gain's (gain_time), its misfit
 * 1 - (sum a m)^2 / (sum a a sum m m); a candidate is taken where its misfit is below
 * TUNE_LAG_RATIO of the one taken (at first the lag 0, which is the loop's own estimator's fit:
 * the encoders are exact, so without a lag no candidate fits better and nothing changes, the
 * same bits), and then the drive's gain is its fit's, S_am / S_mm, clamped as the loop's (the gain
 * re-plan's watch keeps the raw command: its misfit gate still blocks a lagged drive). Led (the
 * trolley's; the hoist's lag gives only its gain: track_lag_lead): the feed-forward commands the
 * plan's acceleration tau ahead, (v_ref(t + tau + T_c) - v_ref(t + tau)) / T_c, so the lagged drive
 * gives it about on time (the velocity change a lag holds back after a step, a tau, is what the lead
 * gives early); the observer's planned acceleration stays the plan's at t. Measured and left off
 * (README, "Drive lags"): the lag is found within the first periods of a move (its start, at the
 * acceleration limit from rest, is a step) and the gain no longer collapses, but the start is what a
 * lag cannot follow and at the speed limit no lead makes it up (the trolley still 0.25 m behind at
 * 15 m); the family is no worse (5 of 38 at 3 and 12 m, worst 47.7 -> 46.0 mm; 9 -> 7 at 15 and 16
 * m, drive_lags met) but the mix trades six misses for five (32 -> 31 of 96) */
void tune_lag_consts(double lag_max, double Tc, double e[TUNE_NLAG], double be[TUNE_NLAG])
{
    for (int j = 0; j < TUNE_NLAG; j++) {
        double tau = lag_max * (double)j / (double)(TUNE_NLAG - 1);
        e[j] = j ? exp(-Tc / tau) : 0.0;
        be[j] = j ? tau / Tc * (1.0 - e[j]) : 0.0;
    }
}

void tune_lag_update(tune_lag_bank *b, const double e[TUNE_NLAG], const double be[TUNE_NLAG], double f, double u,
                     double a, double umin)
{
    const double S0 = f * b->S0 + a * a; /* the same sum for every candidate */
    b->S0 = S0;
    /* the candidates' sums in one loop over arrays (it vectorises), then their misfits
     * mis_j = 1 - S1_j^2 / (S0 S2_j) and the first least of them only where the choice can
     * change: with enough command and the lag 0 not fitting (a plant without a lag fits it, so
     * a nominal flight skips the 41 divisions a period); per candidate the same operations as
     * before, the same bits */
    for (int j = 0; j < TUNE_NLAG; j++) {
        double m = u + (b->d[j] - u) * be[j];
        b->d[j] = u + (b->d[j] - u) * e[j];
        b->S1[j] = f * b->S1[j] + a * m;
        b->S2[j] = f * b->S2[j] + m * m;
    }
#define LAG_MIS(j) (S0 > 0.0 && b->S2[j] > 0.0 ? 1.0 - b->S1[j] * b->S1[j] / (S0 * b->S2[j]) : INFINITY)
    /* (too little command yet, or the lag 0 fitting: the choice stays) */
    if (b->S2[0] > umin * umin / (1.0 - f) && LAG_MIS(0) > TUNE_LAG_FIT) {
        double best = INFINITY, mis[TUNE_NLAG];
        int jb = 0;
        for (int j = 0; j < TUNE_NLAG; j++)
            mis[j] = LAG_MIS(j);
        for (int j = 0; j < TUNE_NLAG; j++)
            if (mis[j] < best) {
                best = mis[j];
                jb = j;
            }
        if (jb != b->j && mis[jb] < TUNE_LAG_RATIO * mis[b->j])
            b->j = jb;
    }
#undef LAG_MIS
    if (b->j) {
        double g = b->S1[b->j] / b->S2[b->j];
        b->g = g < 0.7 ? 0.7 : g > 1.4 ? 1.4 : g;
    }
}

/* the lag bank's range: drive_lag_max, else replan_behind's TRACK_BEHIND_LAG_MAX (0: no bank) */
#define TRACK_BEHIND_LAG_MAX 0.4
static double track_lag_max(const tune_fly_opts *o)
{
    return o->drive_lag_max > 0.0 ? o->drive_lag_max : o->replan_behind > 0.0 ? TRACK_BEHIND_LAG_MAX : 0.0;
}

static void track_lag_reset(track_ctl *c)
{
    c->lq.log_n = 0;
    memset(c->lq.b, 0, sizeof c->lq.b);
    c->lq.tau[0] = c->lq.tau[1] = 0.0;
    c->lq.on[0] = c->lq.on[1] = c->o->drive_lag_max > 0.0;
}

/* one period into drive i's bank: the lag taken */
static void track_lag_period(track_ctl *c, int i, double Tc, double f, double u, double a, double umin)
{
    const tune_fly_opts *o = c->o;
    if (!(Tc == c->lq.Tc)) {
        tune_lag_consts(track_lag_max(o), Tc, c->lq.e, c->lq.be);
        c->lq.Tc = Tc;
    }
    tune_lag_update(&c->lq.b[i], c->lq.e, c->lq.be, f, u, a, umin);
    c->lq.tau[i] = track_lag_max(o) * (double)c->lq.b[i].j / (double)(TUNE_NLAG - 1);
}

/* the trolley bank's logged periods replayed (track_lag_update's lazy case): before its state is read */
__attribute__((noinline)) static void track_lag_flush(track_ctl *c)
{
    for (int k = 0; k < c->lq.log_n; k++)
        track_lag_period(c, 0, c->lq.log_Tc, c->lq.log_f, c->lq.log[k][0], c->lq.log[k][1], c->lq.log_umin);
    c->lq.log_n = 0;
}

/* the drives' banks run on the period (track_lag_update's other case: drive_lag_max, or the
 * trolley's bank once replan_behind has fired and taken its lag) */
__attribute__((noinline)) static void track_lag_banks(track_ctl *c, int nd, double Tc, const double a[2],
                                                      const double acc[2])
{
    for (int i = 0; i < nd; i++)
        track_lag_period(c, i, Tc, c->gf, c->u0[i], a[i], 0.02 * acc[i]);
}

/* the period's encoder accelerations a[i] on the last commands into the drives' banks: the lag taken.
 * Inline in track_step, the banks' replay and runs out of line: replan_behind's watch (every period of
 * a flight that does not fall behind) only logs two doubles */
static inline void track_lag_update(track_ctl *c, double Tc, const double a[2])
{
    const tune_fly_opts *o = c->o;
    const double acc[2] = {c->ref->act.acc[CRANE_X_T], c->ref->act.acc[CRANE_L]};
    /* the hoist's bank only for drive_lag_max: replan_behind reads the trolley's alone (lq.on[1]
     * stays 0), and the bank's 41 candidates a drive cost ~0.2 ms a flight */
    const int nd = o->drive_lag_max > 0.0 ? 2 : 1;
    if (!c->lq.on[0] && nd == 1) {
        /* replan_behind watching: read only when it fires (track_behind) or, with
         * replan_behind_lag, when a re-plan is made (replan); not after replan_behind fired and
         * failed unless replan_behind_lag reads it; logged until read */
        if (c->nbehind && !(o->replan_behind_lag > 0.0))
            return;
        const double umin = 0.02 * acc[0];
        if (c->lq.log_n >= (o->behind_log >= 1 && o->behind_log < TRACK_LAG_LOG ? o->behind_log : TRACK_LAG_LOG) ||
            (c->lq.log_n && !(Tc == c->lq.log_Tc && c->gf == c->lq.log_f && umin == c->lq.log_umin)))
            track_lag_flush(c);
        c->lq.log_Tc = Tc;
        c->lq.log_f = c->gf;
        c->lq.log_umin = umin;
        c->lq.log[c->lq.log_n][0] = c->u0[0];
        c->lq.log[c->lq.log_n][1] = a[0];
        c->lq.log_n++;
        return;
    }
    track_lag_banks(c, nd, Tc, a, acc);
}

/* the trolley's feed-forward from ref at tr: the plan's acceleration over the period led by the
 * trolley's estimated lag (aff itself without one). (The hoist's lag is estimated, its fit giving
 * the hoist's gain, but not led: led too, the mix 31 -> 30 misses of 96 but the family 5 -> 6 of
 * 38 at 3 and 12 m, combined_weak 12 m +46.0 -> -218.4 mm, and 7 -> 7 at 15 and 16 m, worst 71.8 ->
 * 132.3 mm) */
static double track_lag_lead(const track_ctl *c, const tune_ref *ref, double tr, double Tc, double aff)
{
    double tau = c->lq.tau[0];
    if (!c->lq.on[0] || !(tau > 0.0))
        return aff;
    double va, vb;
    tune_ref_eval(ref, tr + tau, NULL, &va, NULL, NULL, NULL, NULL, NULL, NULL);
    tune_ref_eval(ref, tr + tau + Tc, NULL, &vb, NULL, NULL, NULL, NULL, NULL, NULL);
    return (vb - va) / Tc;
}

/* replan_wind in 2D (issue 16): the wind's re-plan of the rest of the move at TRACK_WIND_VEL of
 * the trolley's speed limit, without the wind in the model. Why (rtg_track_family, the family
 * at D0 = 3, 12 m): at 12 m the plan cruises at the trolley's speed limit; a wind against the
 * move holds the spreader back by e_eq = b l / g, which grows with the cable (0.08 -> 0.2 m for
 * 2 kN), so the trolley, to keep the spreader on the plan, has to lead by more and more while it
 * may not go faster: it ended 0.11 m short of its offset reference (eps -99 mm); a wind along
 * the move asks it to lag, which it can (0.6 mm). The 3D controller's re-plan, the rest planned
 * with the steady force in the model, lands the 2 kN wind at 12 m within 12 mm, but the
 * planner's end state (r_x = 0 at rest, an equilibrium only without a force) then has the
 * planned swing pass through r_x = 0 at T, off its equilibrium by e_eq: a touch-down away from
 * T (a cable read 0.1 m short or long, the combinations) lands 0.3-0.5 m off. So the trolley's
 * speed is what the re-plan gives back: the rest planned from the observed state (the trolley's
 * gain below 1 as replan's, the base's force) at TRACK_WIND_VEL of the speed limit, the wind offset
 * left to the feedback (b_plan unchanged), once a flight, when the steady part of the
 * disturbance (wf: b^ double-smoothed over TUNE_WIND_TIME, as in 3D) exceeds replan_wind from
 * the planned one, the wind holds the spreader back (wf against the trolley's remaining travel)
 * and the rest of the reference reaches the trolley's speed limit; not within replan_stop of
 * the end, not in a period that re-planned already. Without it nothing of the flight changes
 * (wf only watches). */
#define TRACK_WIND_VEL 0.97

double tune_wind_smooth(double *bl, double *bl2, double bh, double f)
{
    *bl += f * (bh - *bl);
    *bl2 += f * (*bl - *bl2);
    return 2.0 * *bl - *bl2;
}

/* 1 when the rest of rf from tr has the trolley at (0.999 of) its speed limit */
static int wind_cruise_ahead(const tune_ref *rf, double tr)
{
    int k0 = tr > 0.0 ? (int)(tr / rf->tau) : 0;
    double vmax = 0.999 * rf->act.vel[CRANE_X_T];
    for (int k = k0; k <= rf->nseg; k++)
        if (fabs(rf->v[k * CRANE_NU + CRANE_X_T]) >= vmax)
            return 1;
    return 0;
}

static void replan_wind_check(track_ctl *c, const fz_sense *s)
{
    const tune_fly_opts *o = c->o;
    double t = s->t;
    if (!(o->replan_wind > 0.0) || c->first || c->nwind > 0 || t < c->next_wind || c->t0 == t ||
        !(fabs(c->wf - c->b_plan) > o->replan_wind))
        return;
    const tune_ref *rf = c->cur ? c->cur : c->ref;
    double tr = t - c->t0;
    if (!(tr < rf->T - o->replan_stop))
        return;
    double rest = rf->q[rf->nseg * CRANE_NU + CRANE_X_T] - s->x_T;
    if (!((c->wf - c->b_plan) * rest < 0.0) || !wind_cruise_ahead(rf, tr))
        return;
    /* (the planner takes no start faster than its limits: a wind seen once the trolley cruises
     * at its limit is left to the feedback, the one re-plan spent) */
    c->next_wind = t + o->replan_gap;
    c->nwind++;
    if (!(fabs(s->v_T) < TRACK_WIND_VEL * c->ref->act.vel[CRANE_X_T]))
        return;
    double rr0, vrr0;
    tune_ref_eval(rf, tr, NULL, NULL, NULL, NULL, &rr0, &vrr0, NULL, NULL);
    /* the trolley's gain as replan's, the hoist's not (as the gain re-plan's, track_gain_*: a hoist
     * estimate under 1 early in a flight is mostly its lag, and the re-planned hoist then lands
     * late: combined_weak at 12 m 1.163 T_opt with it, 1.028 without) */
    double x0[CRANE_NX], gn[CRANE_NU] = {1.0, 1.0, 1.0, c->gn[0], 1.0};
    replan_start(c, s, rr0, vrr0, x0);
    /* the base with the trolley's speed limit reduced (tune_replan plans at base->act); the new
     * reference then saturates at the true limits again */
    tune_ref b2 = *c->ref;
    b2.act.vel[CRANE_X_T] *= TRACK_WIND_VEL;
    b2.protos = NULL;
    tune_ref *nr = NULL;
    plan *p = NULL;
    if (tune_replan(&b2, x0, c->ref->spec.params.F_s, gn, 1.0, c->ref->spec.retries, NULL, rf, tr, 0, c->dscale, &nr,
                    &p) == 0) {
        c->iters_replan += plan_get_iterations(p);
        plan_free(p);
        nr->act = c->ref->act;
        replan_install(c, s, nr, 0, rr0, vrr0, c->b_plan, c->dscale);
    } else {
        c->nreplan_fail++;
    }
}

static fz_result track_reset(void *self, const fz_task *task)
{
    (void)task;
    track_ctl *c = self;
    c->re.ref = NULL; /* (a reference freed since may come back at the same address) */
    c->eh = c->edh = c->bh = 0.0;
    c->gn[0] = c->gn[1] = 1.0;
    memset(c->S, 0, sizeof c->S);
    c->bw = c->dD = 0.0;
    c->sd[0] = c->sd[1] = 0.0;
    memset(c->xT_hist, 0, sizeof c->xT_hist);
    memset(c->rr_hist, 0, sizeof c->rr_hist);
    memset(c->sse, 0, sizeof c->sse);
    c->nsse = 0.0;
    c->k = c->k_sample = 0;
    c->jd = 0;
    if (!c->cur_kept)
        tune_ref_free(c->cur);
    c->cur = NULL;
    c->cur_kept = 0;
    c->iters_replan = 0;
    c->t0 = c->b_plan = 0.0;
    c->next_replan = c->o->replan;
    c->lost = 0.0;
    c->next_deficit = 0.0;
    c->nreplan = c->nreplan_fail = 0;
    c->nbehind = 0;
    c->behind_ok = 0;
    c->first = 1;
    c->dscale = 1.0;
    c->Dr_plan = c->Dr0;
    memset(c->dbank, 0, sizeof c->dbank);
    c->bL_n = 0;
    c->bL_Tc = 0.0;
    memset(c->dsse, 0, sizeof c->dsse);
    memset(c->dm, 0, sizeof c->dm);
    c->dm_obs = 0.0;
    c->dsse_plan = c->dn = 0.0;
    c->damp_est = c->damp_ref = 0.0;
    c->damp_since = -1.0;
    c->damp_low = 0;
    c->damp_lref = 0.0;
    c->damp_lsince = -1.0;
    c->wl_ref = 0.0;
    c->wl_since = -1.0;
    c->next_damp = 0.0;
    c->damp_jb = TUNE_NDAMP / 2;
    memset(c->bg_key, 0, sizeof c->bg_key);
    tune_wind_watch_reset(&c->ww);
    c->wg_n = -1;
    track_gain_reset(c);
    track_lag_reset(c);
    c->wf = c->wl = c->wl2 = 0.0;
    c->next_wind = 0.0;
    c->nwind = 0;
    c->loff = 0.0;
    memset(c->cbank, 0, sizeof c->cbank);
    memset(c->csse, 0, sizeof c->csse);
    memset(c->cm, 0, sizeof c->cm);
    c->cn = 0.0;
    tune_cable_watch_reset(&c->cw);
    c->arr.ref = NULL;
    c->sz[0] = c->sz[1] = c->sd2 = 0.0;
    c->sn = -1;
    c->snd2 = 0;
    c->sk = 0;
    c->slow = 0;
    fz_engine_reset(c->e);
    return FZ_OK;
}

/* a ring history's entries jf periods ago (tune_impl.h) */
double tune_ring_at(long k, int n, double *jf, long *i0, long *i1)
{
    if (*jf > (double)k) *jf = (double)k;
    long j0 = (long)floor(*jf);
    double w = *jf - (double)j0;
    *i0 = (k - j0) % n;
    *i1 = (k - j0 - (w > 0.0)) % n;
    return w;
}

/* The spreader X the camera should see with a delay of jf periods
 * (fractional): the trolley's and the reference swing's values then
 * (histories, exact), the swing error from its current estimate taken
 * back along its rate. Against the current estimate, not the prediction
 * made then: corrections since then are not lost. */
static double track_xr_delayed(const track_ctl *c, double *jf)
{
    long i0, i1;
    double w = tune_ring_at(c->k, TRACK_NDELAY, jf, &i0, &i1);
    return (1.0 - w) * (c->xT_hist[i0] + c->rr_hist[i0]) + w * (c->xT_hist[i1] + c->rr_hist[i1]);
}
static double track_xs_delayed(const track_ctl *c, double jf, double Tc, double eh, double edh)
{
    double xr = track_xr_delayed(c, &jf);
    return xr + eh - jf * Tc * edh;
}

/* camera_stamp (issue 16): the held sample's age from its frame's time stamp (tune_stamp_lag,
 * tune_impl.h), at most the histories' oldest (0.31 s at 0.01 s). */
double tune_stamp_lag(const tune_fly_opts *o, const fz_sense *s, double Tc, double max)
{
    if (!(o->camera_stamp > 0.0) || isnan(s->t_x_s))
        return -1.0;
    if (s->t_x_s == s->t) /* a prompt sample (what the rounding below gives for it, cheaper) */
        return 0.0;
    double jf = floor((s->t - s->t_x_s) / Tc * 1e9 + 0.5) * 1e-9;
    if (!(jf > 0.0))
        return 0.0;
    return jf > max ? max : jf;
}
static double track_stamp_lag(const tune_fly_opts *o, const fz_sense *s, double Tc)
{
    return tune_stamp_lag(o, s, Tc, (double)(TRACK_NDELAY - 1));
}
/* the delay searched (camera_delay_max): neither stamped nor known (camera_delay) */
static int track_searching(const tune_fly_opts *o, const fz_sense *s, double Tc)
{
    return o->camera_delay_max > 0.0 && !(o->camera_delay > 0.0) && track_stamp_lag(o, s, Tc) < 0.0;
}
/* the innovation's delay in periods: the stamp's age, else the known camera_delay, else the search's */
static double track_lag(const track_ctl *c, const fz_sense *s, double Tc)
{
    double js = track_stamp_lag(c->o, s, Tc);
    return js >= 0.0 ? js : c->o->camera_delay > 0.0 ? c->o->camera_delay / Tc : (double)c->jd;
}

/* camera_delay_max: the chosen candidate's observer is the loop's (the loop's own is the chosen one's
 * after every sample), except where the loop's was changed since: re-expressed about a re-planned
 * reference (replan_install shifts the bank too) or set to a damping candidate's at a damping
 * re-plan. Taken back into the chosen candidate before its innovation, so that the observer the
 * loop flies is never replaced by a stale one: while the delay chosen is 0 the loop's observer is
 * then never changed by the bank (candidate 0's arithmetic is the loop's: the same bits). */
/* A bank's correction at a camera sample (the damping bank's and the cable bank's, by component:
 * e0, e1, e2 the candidates' swing errors, their rates and disturbances; m, sse their smoothed
 * innovations and forgotten sums): candidate j's innovation d = x_s - (xr_d + e0 - jT e1) (its error
 * taken back along its rate to the sample's age), smoothed by as, its square into sse forgotten by
 * fd, and the three gains. The same operations in the same order for every candidate (restrict: the
 * loop runs two at a time) */
static inline void bank_correct(double *restrict e0, double *restrict e1, double *restrict e2, double *restrict m,
                                   double *restrict sse, int n, double xs, double xr_d, double jT, double as, double fd,
                                   double g1, double g2, double g3)
{
    for (int j = 0; j < n; j++) {
        double d = xs - (xr_d + e0[j] - jT * e1[j]);
        double mj = m[j] + as * (d - m[j]);
        m[j] = mj;
        sse[j] = fd * sse[j] + mj * mj;
        e0[j] += g1 * d;
        e1[j] += g2 * d;
        e2[j] += g3 * d;
    }
}

/* the damping banks' prediction over a period (n candidates: the first bank's, damp_bank_wind's second
 * bank's after them): e'' = -w^2 e - D_plan e' - (D_j - D_plan) (r_ref' + e') - (a - a_ff) + b - b_plan */
static inline void damp_bank_predict(double *restrict e0, double *restrict e1, const double *restrict e2,
                                     const double *restrict Dj, int n, double Tc, double w2, double Dp, double vr0,
                                     double da, double bp)
{
    for (int j = 0; j < n; j++) {
        const double D = Dj[j];
        e1[j] += Tc * (-w2 * e0[j] - Dp * e1[j] - (D - Dp) * (e1[j] + vr0) - da + e2[j] - bp);
        e0[j] += Tc * e1[j];
    }
}

/* bank_correct with candidate j's gains g1[j], g2[j], g3[j] (damp_bank_wind: the two damping banks in
 * one loop) */
static inline void bank_correct_g(double *restrict e0, double *restrict e1, double *restrict e2, double *restrict m,
                                  double *restrict sse, int n, double xs, double xr_d, double jT, double as, double fd,
                                  const double *restrict g1, const double *restrict g2, const double *restrict g3)
{
    for (int j = 0; j < n; j++) {
        double d = xs - (xr_d + e0[j] - jT * e1[j]);
        double mj = m[j] + as * (d - m[j]);
        m[j] = mj;
        sse[j] = fd * sse[j] + mj * mj;
        e0[j] += g1[j] * d;
        e1[j] += g2[j] * d;
        e2[j] += g3[j] * d;
    }
}

static void track_bank_sync(track_ctl *c, int nd)
{
    if (nd <= 1)
        return;
    int j = c->jd < nd ? c->jd : nd - 1;
    c->bank[j][0] = c->eh;
    c->bank[j][1] = c->edh;
    c->bank[j][2] = c->bh;
}

/* drive gain: least squares of the actual acceleration a (from the
 * encoder's speed change) on the command u, exponentially forgotten */
double tune_gain_forget(const tune_fly_opts *o, double Tc)
{
    return o->gain_time > 0.0 ? exp(-Tc / o->gain_time) : 0.0;
}
void tune_gain_update(const tune_fly_opts *o, double S[2], double *gn, double a, double u, double acc, double f)
{
    if (!(o->gain_time > 0.0))
        return;
    S[0] = f * S[0] + a * u;
    S[1] = f * S[1] + u * u;
    double umin = 0.02 * acc;
    if (S[1] > umin * umin / (1.0 - f)) {
        double g = S[0] / S[1];
        *gn = g < 0.7 ? 0.7 : g > 1.4 ? 1.4 : g;
    }
}

/* poles a (double: swing) and b (the disturbance) of the observer's error dynamics */
void tune_obs_gains(const tune_fly_opts *o, double Tc, double *k1, double *k2, double *k3)
{
    double a = exp(-o->obs_bandwidth * Tc), b = o->obs_disturbance > 0.0 ? exp(-o->obs_disturbance * Tc) : 1.0;
    *k1 = 1.0 - a * a * b;
    *k2 = (1.0 - a) * (1.0 + a - 2.0 * a * b) / Tc;
    *k3 = (1.0 - a) * (1.0 - a) * (1.0 - b) / (Tc * Tc);
}

double tune_hoist_law(const tune_ref *ref, const tune_fly_opts *o, double affl, double dl, double gn, double l,
                      double v_l, double Tc)
{
    double u = (affl + dl) / gn;
    if (o->touchdown_speed > 0.0) {
        /* braking curve: lowering at most v_c(h) = sqrt(v_td^2 + 2 a_b max(0, h - m)), h the cable
         * still to pay out to the planned landing (measured), a_b the hoist's limit times its
         * estimated gain (below 1), m = touchdown_margin: a spreader that meets the container up to
         * m early (a cable reading short, a weak hoist overrunning) touches down at v_td */
        double h = ref->q[ref->nseg * CRANE_NU + CRANE_L] - l - v_l * Tc, ab = ref->act.acc[CRANE_L]; /* at the period's end */
        double hm = h - o->touchdown_margin, vtd = o->touchdown_speed;
        double vc = sqrt(vtd * vtd + 2.0 * ab * (hm > 0.0 ? hm : 0.0));
        double ub = (vc - v_l) / (Tc * gn);
        if (u > ub)
            u = ub;
    }
    return u;
}

/* M x = the last column of M (4 x 5), Gaussian elimination with partial pivoting */
static void solve4(double M[4][5], double x[4])
{
    for (int c = 0; c < 4; c++) {
        int p = c;
        for (int r = c + 1; r < 4; r++)
            if (fabs(M[r][c]) > fabs(M[p][c])) p = r;
        for (int j = 0; j < 5; j++) {
            double tmp = M[c][j];
            M[c][j] = M[p][j];
            M[p][j] = tmp;
        }
        for (int r = 0; r < 4; r++)
            if (r != c) {
                double f = M[r][c] / M[c][c];
                for (int j = c; j < 5; j++)
                    M[r][j] -= f * M[c][j];
            }
    }
    for (int i = 0; i < 4; i++)
        x[i] = M[i][4] / M[i][i];
}

/* damp_bank_rate: the gains L of the bank's four-state observers (e, e', b, b': the periods'
 * prediction e' += T_c b, e += T_c e', b += T_c b', the swing's own dynamics left out as in
 * tune_obs_gains) for a sample n periods after the last: A the prediction over the n periods
 * (A1^n), the correction x += L (y - x_0); the corrected error's dynamics (I - L C) A, whose
 * poles are those of A - (A L) C, placed (Ackermann) at exp(-w_a n T_c) twice (the swing, w_a
 * = obs_bandwidth) and exp(-w_b n T_c) twice (the disturbance and its rate). (The same
 * construction on the three-state observer gives tune_obs_gains' k1..k3 at n = 1.) */
void tune_bank_rate_gains(double Tc, long n, double w_a, double w_b, double L[4])
{
    double A1[4][4] = {{1, Tc, Tc * Tc, 0}, {0, 1, Tc, 0}, {0, 0, 1, Tc}, {0, 0, 0, 1}}, A[4][4], P[5][4][4];
    memset(A, 0, sizeof A);
    for (int i = 0; i < 4; i++)
        A[i][i] = 1.0;
    for (long k = 0; k < n; k++) {
        double B[4][4];
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                B[i][j] = 0.0;
                for (int m = 0; m < 4; m++)
                    B[i][j] += A[i][m] * A1[m][j];
            }
        memcpy(A, B, sizeof A);
    }
    /* P[k] = A^k */
    memset(P, 0, sizeof P);
    for (int i = 0; i < 4; i++)
        P[0][i][i] = 1.0;
    for (int k = 1; k <= 4; k++)
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                for (int m = 0; m < 4; m++)
                    P[k][i][j] += P[k - 1][i][m] * A[m][j];
    /* the desired characteristic polynomial, z^4 + c1 z^3 + ... + c4 */
    double za = exp(-w_a * (double)n * Tc), zb = exp(-w_b * (double)n * Tc), r[4] = {za, za, zb, zb}, co[5] = {1, 0, 0, 0, 0};
    for (int q = 0; q < 4; q++)
        for (int k = q + 1; k >= 1; k--)
            co[k] -= r[q] * co[k - 1];
    /* the observability matrix's rows C A^k (C = (1 0 0 0)): solve O x = e_4 */
    double M[4][5];
    for (int k = 0; k < 4; k++) {
        for (int j = 0; j < 4; j++)
            M[k][j] = P[k][0][j];
        M[k][4] = k == 3 ? 1.0 : 0.0;
    }
    double x[4], Lp[4];
    solve4(M, x);
    for (int i = 0; i < 4; i++) {
        Lp[i] = 0.0;
        for (int k = 0; k <= 4; k++)
            for (int j = 0; j < 4; j++)
                Lp[i] += co[k] * P[4 - k][i][j] * x[j];
    }
    /* L = A^-1 L' */
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++)
            M[i][j] = A[i][j];
        M[i][4] = Lp[i];
    }
    solve4(M, L);
}

/* replan_cable's estimate (tune_impl.h) from the bank's squared innovations: the candidate explaining
 * the samples best, refined by the parabola through it and its neighbours, taken (returns 1, w->est)
 * from TUNE_CABLE_WAIT s on when it is interior to the bank, leaves less than ratio (TUNE_CABLE_RATIO; 3D:
 * cable_bank_ratio where set) of
 * the squared innovations at the offset corrected so far (interpolated between its candidates)
 * after TUNE_CABLE_SAMPLES samples and has stayed within TUNE_CABLE_SETTLE of one value for
 * TUNE_CABLE_HOLD s */
int tune_cable_settle(tune_cable_watch *w, const double csse[TUNE_NCABLE], double cn, double loff, double t,
                      double ratio)
{
    w->ok = 0;
    int jb = 0;
    for (int j = 1; j < TUNE_NCABLE; j++)
        if (csse[j] < csse[jb]) jb = j;
    /* the bank's squared innovations at the offset corrected so far (interpolated) */
    double uj = loff / TUNE_CABLE_STEP + (double)(TUNE_NCABLE / 2);
    int j0 = (int)floor(uj);
    if (j0 < 0) j0 = 0;
    if (j0 > TUNE_NCABLE - 2) j0 = TUNE_NCABLE - 2;
    double wj = uj - (double)j0, s_cur = (1.0 - wj) * csse[j0] + wj * csse[j0 + 1];
    if (t < TUNE_CABLE_WAIT || cn < TUNE_CABLE_SAMPLES || !(csse[jb] < ratio * s_cur) || jb == 0 ||
        jb == TUNE_NCABLE - 1) {
        w->since = -1.0;
        return 0;
    }
    double off = 0.0, y0 = csse[jb - 1], y1 = csse[jb], y2 = csse[jb + 1], q = y0 - 2.0 * y1 + y2;
    if (q > 0.0) off = 0.5 * (y0 - y2) / q;
    double e = TUNE_CABLE_OFF(jb) + off * TUNE_CABLE_STEP;
    if (w->since < 0.0 || fabs(e - w->ref) > TUNE_CABLE_SETTLE) {
        w->ref = e;
        w->since = t;
    }
    if (t - w->since < TUNE_CABLE_HOLD)
        return 0;
    w->est = e;
    w->ok = 1;
    return 1;
}

void tune_cable_watch_reset(tune_cable_watch *w)
{
    w->est = w->ref = w->next = 0.0;
    w->since = -1.0;
    w->ok = 0;
}

int tune_cable_due(const tune_cable_watch *w, const tune_fly_opts *o, double loff, double t)
{
    return o->replan_cable > 0.0 && w->ok && t >= w->next && fabs(w->est - loff) > o->replan_cable;
}

const fz_sense *tune_cable_sense(const tune_fly_opts *o, const fz_sense *s_in, double loff, fz_sense *sc)
{
    if (!(o->replan_cable > 0.0))
        return s_in;
    *sc = *s_in;
    sc->l = s_in->l - loff;
    return sc;
}

void tune_cable_gains(const tune_fly_opts *o, double Tc, double *k1, double *k2, double *k3)
{
    tune_fly_opts ob = *o;
    ob.obs_bandwidth = TUNE_CABLE_BANDWIDTH;
    tune_obs_gains(&ob, Tc, k1, k2, k3);
}

void tune_cable_consts(long n, double Tc, double k1, double *f, double *as, double *g1)
{
    *f = exp(-(double)n * Tc / TUNE_CABLE_MEMORY);
    *as = 1.0 - exp(-(double)n * Tc / TUNE_DAMP_SMOOTH);
    double g = 1.0 - pow(1.0 - k1, (double)n);
    *g1 = g > 0.5 ? 0.5 : g;
}

static void track_cable_settle(track_ctl *c, double t)
{
    tune_cable_settle(&c->cw, c->csse, c->cn, c->loff, t, TUNE_CABLE_RATIO);
}

/* replan_cable's trigger (track_step's start): the settled estimate differs from the offset corrected
 * so far by more than replan_cable: the loop's cable is the measured less the estimate from now on
 * (*sc, the sense the loop reads, too) and the rest of the move re-planned from the corrected state
 * (a failed re-plan keeps the reference and the correction flown so far) */
static void track_cable_replan(track_ctl *c, const fz_sense *s, fz_sense *sc)
{
    const tune_fly_opts *o = c->o;
    double t = s->t;
    if (c->first || !tune_cable_due(&c->cw, o, c->loff, t))
        return;
    const tune_ref *rf = c->cur ? c->cur : c->ref;
    c->cw.next = t + o->replan_gap;
    if (!(t - c->t0 < rf->T - o->replan_stop))
        return;
    double old = c->loff, rr0, vrr0;
    c->loff = c->cw.est;
    c->l0 -= c->loff - old;
    sc->l = s->l - c->loff;
    tune_ref_eval(rf, t - c->t0, NULL, NULL, NULL, NULL, &rr0, &vrr0, NULL, NULL);
    if (replan(c, sc, rr0, vrr0, TRACK_CABLE_MARGIN, c->dscale, INFINITY) != 0) {
        c->l0 += c->loff - old;
        c->loff = old;
        sc->l = s->l - c->loff;
    }
}

/* after a re-plan at a damping candidate's D_r: the observer takes candidate j's state (j indexes
 * both banks' columns, TUNE_NDAMP + j the wind bank's) and both banks' sums and the damping and wind
 * watches restart against the new model */
static void track_damp_take(track_ctl *c, int j)
{
    c->eh = c->dbank[0][j];
    c->edh = c->dbank[1][j];
    c->bh = c->bw = c->dbank[2][j];
    memset(c->dsse, 0, sizeof c->dsse);
    memset(c->dm, 0, sizeof c->dm);
    c->dm_obs = 0.0;
    c->dsse_plan = c->dn = 0.0;
    c->damp_est = 0.0;
    c->damp_low = 0;
    c->damp_lsince = -1.0;
    c->damp_since = -1.0;
    c->wl_since = -1.0;
    tune_wind_watch_restart(&c->ww);
}

/* replan_behind (issue 16): the trolley cruising at its speed limit behind the reference cruising
 * there too, by more than the key (m): a drive lag tau has cost tau v_max at the start (the plan
 * starts at the acceleration limit from rest, which a lagged drive cannot follow, and no command at
 * the limits makes it up; the feedback then catches up in the approach, a draw), a weak drive its
 * deficit. Then the rest of the move is re-planned once from the measured state (replan, the
 * speeds clamped to the limits: a lagged drive overshoots them a little) with the trolley's
 * acceleration limit times replan_behind_margin and its gain: the lag-fitted gain where the lag
 * bank (tune_lag_update over 0 .. TRACK_BEHIND_LAG_MAX, or drive_lag_max) found a lag (the shared
 * estimate reads a lag as a gain, down to its 0.7 clamp, and a re-plan at 0.7 lands late), the
 * shared estimate otherwise; from then on the trolley's lag is led in the feed-forward and its fit
 * is the trolley's gain (drive_lag_max's track_lag_lead): the rest starts at cruise, where a lag
 * costs nothing, and its approach's steps are commanded tau early, at a margin the led steps and
 * the feedback fit in. Only where the reference cruises at TRACK_BEHIND_CRUISE of the speed limit,
 * the trolley within TRACK_BEHIND_DV of that speed, the deficit along the move (from the feedback's
 * wind-offset trolley reference) above the key; not within replan_stop of the reference's end, not
 * in a period that re-planned already. A failed re-plan keeps the reference flown and the gains.
 * Until it fires the flight is the flight without the key, the same bits (the lag bank only
 * watches: lq.on). replan_behind_damping (a ratio, with replan_damping): that re-plan is made at
 * the damping bank's best candidate's D_r (refined by the parabola through its neighbours, as
 * tune_damp_settle's) where the candidate is interior to the bank, leaves less than the ratio of
 * the observer's own squared innovations and is more than replan_damping off the D_r planned,
 * though the estimate has not settled (TUNE_DAMP_RATIO, TUNE_DAMP_HOLD): the re-plan comes 3.7-4 s
 * into the move, before the damping bank settles under camera noise, and a plan from the start of
 * the cruise on the wrong damping lands its approach off (mix_11, D_r x0.54, 9 mm noise, 12 m:
 * -116 mm; the bank's best x0.53 at 0.28 of the observer's: -1.5 mm); then the observer and the bank
 * are the damping re-plan's after it (the candidate's state, the sums restarted) */
#define TRACK_BEHIND_CRUISE 0.999
#define TRACK_BEHIND_DV 0.005

/* (track_behind where the trolley cruises with its reference: the rest out of line) */
__attribute__((noinline)) static void track_behind_cruise(track_ctl *c, const fz_sense *s, const tune_ref *rf,
                                                          double tr)
{
    const tune_fly_opts *o = c->o;
    const double vTm = rf->act.vel[CRANE_X_T], vlm = rf->act.vel[CRANE_L];
    double xr, vr, lr, rr0, vrr0;
    tune_ref_eval(rf, tr, &xr, &vr, &lr, NULL, &rr0, &vrr0, NULL, NULL);
    double beq = (c->bw - c->b_plan) / c->g;
    beq = beq > 0.1 ? 0.1 : beq < -0.1 ? -0.1 : beq;
    const double d = (xr - beq * lr - s->x_T) * (vr > 0.0 ? 1.0 : -1.0);
    if (!(d > o->replan_behind))
        return;
    c->nbehind++;
    const double g0 = c->gn[0];
    track_lag_flush(c);
    if (c->lq.b[0].j)
        c->gn[0] = c->lq.b[0].g;
    fz_sense sb = *s;
    sb.v_T = sb.v_T > vTm ? vTm : sb.v_T < -vTm ? -vTm : sb.v_T;
    sb.v_l = sb.v_l > vlm ? vlm : sb.v_l < -vlm ? -vlm : sb.v_l;
    /* replan_behind_damping: the damping bank's best candidate, not settled yet */
    int jc = -1;
    double ds = c->dscale;
    if (o->replan_behind_damping > 0.0 && o->replan_damping > 0.0) {
        const int wb = tune_wind_watch_on(&c->ww, o);
        const double *sse = c->dsse + (wb ? TUNE_NDAMP : 0);
        const int jb = tune_argmin(sse, TUNE_NDAMP);
        if (c->dn >= TUNE_DAMP_SAMPLES && jb > 0 && jb < TUNE_NDAMP - 1 &&
            sse[jb] < o->replan_behind_damping * c->dsse_plan) {
            double off = 0.0, y0 = sse[jb - 1], y1 = sse[jb], y2 = sse[jb + 1], q = y0 - 2.0 * y1 + y2;
            if (q > 0.0)
                off = 0.5 * (y0 - y2) / q;
            const double est = exp2(0.25 * ((double)jb + off - (double)(TUNE_NDAMP / 2)));
            if (fabs(est / c->dscale - 1.0) > o->replan_damping) {
                ds = est;
                jc = (wb ? TUNE_NDAMP : 0) + jb;
            }
        }
    }
    if (replan(c, &sb, rr0, vrr0, o->replan_behind_margin, ds, INFINITY) == 0) {
        c->lq.on[0] = 1;
        c->behind_ok = 1;
        if (jc >= 0) /* (as the damping re-plan) */
            track_damp_take(c, jc);
    } else {
        c->gn[0] = g0;
    }
}

/* replan_behind's watch, every period: inline in track_step; the cruise test on the reference's
 * speeds alone (ref_speeds: tune_ref_eval's bits), the whole evaluation (positions, swing) and the
 * re-plan out of line, only where it passes */
static inline void track_behind(track_ctl *c, const fz_sense *s)
{
    const tune_fly_opts *o = c->o;
    const tune_ref *rf = c->cur ? c->cur : c->ref;
    const double tr = s->t - c->t0, vTm = rf->act.vel[CRANE_X_T];
    if (c->nbehind || !(tr < rf->T - o->replan_stop) || c->t0 == s->t)
        return;
    double vr, vlr;
    ref_speeds(rf, tr, &vr, &vlr);
    if (!(fabs(vr) >= TRACK_BEHIND_CRUISE * vTm) || !(fabs(s->v_T - vr) < TRACK_BEHIND_DV))
        return;
    track_behind_cruise(c, s, rf, tr);
}

/* touchdown_lead: the hoist's reference (l, its rate; either may be NULL) at tr from T - lead on,
 * where the plan is still lowering there: from the planned state at T - lead it accelerates at
 * TUNE_CREEP_ACC up to TUNE_CREEP_SPEED (the creep's, which otherwise starts from rest at T), instead
 * of decelerating onto the container at rest. The plan's last deceleration at the hoist's limit a
 * puts the planned landing 0.59 of the lead early (the cable reaches its end where
 * v_a s + a s^2 / 2 = a lead^2 / 2, v_a = a lead: s = 0.41 lead) at 1.41 a lead; a spreader the
 * cable reads h higher than it is is met at that speed, not from rest at T (sqrt(2 h / a) later) */
void tune_td_lead(const tune_ref *r, double lead, double tr, double *l, double *vl)
{
    const double ta = r->T - lead;
    if (!(tr > ta))
        return;
    double qa, va;
    ref_axis(r, ta, CRANE_L, &qa, &va);
    if (!(va > 0.0))
        return; /* (the hoist not lowering there: the plan's) */
    const double vc = TUNE_CREEP_SPEED, ac = TUNE_CREEP_ACC, s = tr - ta;
    double q, v;
    if (va >= vc) {
        q = qa + va * s;
        v = va;
    } else {
        const double s1 = (vc - va) / ac;
        q = s <= s1 ? qa + va * s + 0.5 * ac * s * s : qa + va * s1 + 0.5 * ac * s1 * s1 + vc * (s - s1);
        v = s <= s1 ? va + ac * s : vc;
    }
    if (l) *l = q;
    if (vl) *vl = v;
}

/* touchdown_lead's gate (touchdown_lead_late: the lead only where the reference flown, ref from t0 on,
 * ends more than the key's ratio of the first reference's T after the first's end; 0: always) */
int tune_td_lead_on(const tune_fly_opts *o, double t0, const tune_ref *ref, const tune_ref *first)
{
    return o->touchdown_lead > 0.0 &&
           (!(o->touchdown_lead_late > 0.0) || t0 + ref->T > (1.0 + o->touchdown_lead_late) * first->T);
}

/* touchdown_lead_damped (README issue 16, "A cable read long after a damping re-plan on time"): the lead
 * also where the reference flown was planned at a damping other than the model's (a damping re-plan,
 * wherever it ends), not only past touchdown_lead_late. Such a re-plan can end on time (train_mix_08 3 m
 * at 1.0020 T, train_mix_09 3 m at 0.9940 T) while the cable reads 61-76 mm long, unseen (the cable bank
 * fits the swing's frequency at the planned damping, so it does not settle): the spreader at rest above the
 * container at T, lowered from rest, lands at 1.0713 / 1.0561 T_opt. Only where the cable bank's best
 * candidate, settled or not, reads the cable at least the key (m) long: +0.150 / +0.100 m on these, at most
 * +0.025 on the damping re-plans whose cable is right (combined_mild 12 m, damping_x3, damping_r_halved;
 * -0.150 on mix_03, mix_07, train_mix_06), which the lead only costs eps; 0: touchdown_lead_late's gate
 * alone, the default. (The bank stops replan_stop before the end: its candidates' sums are those of then) */
static int track_td_lead_on(const track_ctl *c, const tune_ref *ref)
{
    const tune_fly_opts *o = c->o;
    if (tune_td_lead_on(o, c->t0, ref, c->ref))
        return 1;
    if (!(o->touchdown_lead > 0.0 && o->touchdown_lead_damped > 0.0 && ref != c->ref && c->dscale != 1.0))
        return 0;
    int jb = 0;
    for (int j = 1; j < TRACK_NCABLE; j++)
        if (c->csse[j] < c->csse[jb])
            jb = j;
    return TRACK_CABLE_OFF(jb) >= o->touchdown_lead_damped - 1e-9;
}

/* replan_arrive: over the last TUNE_ARRIVE_WINDOW s of a damping re-plan's reference (all of it where
 * shorter), the hoist's profile from the planned state there (l0, v0) to the reference's end (l(T),
 * reached at T at the key's speed v_a instead of at rest): to v_m at the hoist's limit a (times its
 * estimated gain below 1), at v_m, to v_a at a in the last t3 s; v_m found by bisection so that the
 * travel is the reference's in the window (none: the reference's own hoist kept, arr->ref NULL; so
 * where the plan's hoist decelerates at its limit through the window, as on the moves the hoist's time
 * sets, no profile arrives at speed and the flight is the same bits). A spreader the cable reads d
 * short then touches down d / v_a before the end, not sqrt(2 d / a) (mix_05, 54 mm: 0.45 s, not 1.04) */
static double arrive_travel(double v0, double vm, double va, double a, double T, double *t1, double *t3)
{
    *t1 = fabs(vm - v0) / a;
    *t3 = fabs(va - vm) / a;
    const double d1 = 0.5 * (v0 + vm) * *t1, d3 = 0.5 * (vm + va) * *t3, tc = T - *t1 - *t3;
    return tc < 0.0 ? NAN : d1 + d3 + vm * tc;
}

__attribute__((noinline, cold)) void tune_arrive_set(tune_arrive *arr, const tune_ref *r, double gn, double va, int nrep)
{
    arr->ref = NULL;
    if (!r)
        return;
    /* (the last TUNE_ARRIVE_WINDOW s of the reference only: from its planned state there) */
    const double W = TUNE_ARRIVE_WINDOW, ts = r->T > W ? r->T - W : 0.0, Tw = r->T - ts;
    double l0, v0;
    ref_axis(r, ts, CRANE_L, &l0, &v0);
    const double D = r->q[r->nseg * CRANE_NU + CRANE_L] - l0;
    const double a = r->act.acc[CRANE_L] * (gn < 1.0 ? gn : 1.0);
    const double vmax = r->act.vel[CRANE_L];
    if (!(D > 0.0 && v0 >= 0.0 && a > 0.0))
        return;
    /* v_m where the profile fits in T: t1 + t3 = |v0 - v_a| / a between v0 and v_a, growing by 2 / a outside */
    const double slack = Tw - fabs(v0 - va) / a;
    if (!(slack >= 0.0))
        return;
    const double w = 0.5 * a * slack * (1.0 - 1e-9); /* (inside: tc >= 0 after rounding) */
    double lo = fmin(v0, va) - w, hi = fmax(v0, va) + w, t1, t3;
    lo = lo < 0.0 ? 0.0 : lo;
    hi = hi > vmax ? vmax : hi;
    if (!(arrive_travel(v0, lo, va, a, Tw, &t1, &t3) <= D && arrive_travel(v0, hi, va, a, Tw, &t1, &t3) >= D))
        return;
    for (int k = 0; k < 60; k++) {
        double mid = 0.5 * (lo + hi);
        if (arrive_travel(v0, mid, va, a, Tw, &t1, &t3) > D)
            hi = mid;
        else
            lo = mid;
    }
    double vm = 0.5 * (lo + hi);
    if (isnan(arrive_travel(v0, vm, va, a, Tw, &t1, &t3)))
        return;
    arr->ref = r;
    arr->nrep = nrep;
    arr->l0 = l0;
    arr->v0 = v0;
    arr->vm = vm;
    arr->va = va;
    arr->a = a;
    arr->t1 = t1;
    arr->t3 = t3;
    arr->T = Tw;
    arr->ts = ts;
}

/* replan_arrive's profile applies to ref: set for it (tune_arrive_set) and no re-plan since (a later
 * re-plan's reference may reuse the address) */
static inline int track_arrive_on(const track_ctl *c, const tune_ref *ref)
{
    return c->o->replan_arrive > 0.0 && tune_arrive_on(&c->arr, ref, c->nreplan);
}

/* the profile's cable and rate at tr (either may be NULL); after T on at v_a */
__attribute__((noinline)) void tune_arrive_eval(const tune_arrive *arr, double tr, double *l, double *vl)
{
    const double v0 = arr->v0, vm = arr->vm, va = arr->va, t1 = arr->t1, t3 = arr->t3, T = arr->T;
    const double tc = T - t1 - t3, d1 = 0.5 * (v0 + vm) * t1, d3 = 0.5 * (vm + va) * t3;
    double q, v;
    if (tr < 0.0)
        tr = 0.0;
    if (tr < t1) {
        const double s1 = t1 > 0.0 ? (vm - v0) / t1 : 0.0;
        v = v0 + s1 * tr;
        q = v0 * tr + 0.5 * s1 * tr * tr;
    } else if (tr < t1 + tc) {
        v = vm;
        q = d1 + vm * (tr - t1);
    } else if (tr < T) {
        const double s3 = t3 > 0.0 ? (va - vm) / t3 : 0.0, u = tr - t1 - tc;
        v = vm + s3 * u;
        q = d1 + vm * tc + vm * u + 0.5 * s3 * u * u;
    } else {
        v = va;
        q = d1 + vm * tc + d3 + va * (tr - T);
    }
    if (l) *l = arr->l0 + q;
    if (vl) *vl = v;
}

/* replan_damping_lag: a trolley lag of at least the key found by replan_behind's lag bank (read:
 * its logged periods first) and not led yet: the damping re-plan refused. A lag holds the trolley's
 * acceleration back, and the swing it leaves (the step's response tau late) is what the damping bank
 * fits with a wrong D_r: mix_19 (0.172 s trolley lag, the model's damping) at 12 m is read as x0.74
 * at 2.2 s (the lag bank has 0.170 s by then) and re-planned so, -17.05 mm at 1.087 T_opt (a later
 * re-plan at x1.20 fails) */
static int track_damp_lag(track_ctl *c, int wb)
{
    const tune_fly_opts *o = c->o;
    if (!(o->replan_damping_lag > 0.0) || c->lq.on[0] || !(track_lag_max(o) > 0.0))
        return 0;
    track_lag_flush(c);
    if (!(c->lq.b[0].j > 0 && c->lq.tau[0] >= o->replan_damping_lag - 1e-9))
        return 0;
    /* replan_damping_lag_ratio: taken still where the estimate's candidate leaves less than it of
     * the observer's squared innovations */
    const double sse = c->dsse[wb ? TUNE_NDAMP + c->ww.jb : c->damp_jb];
    if (!wb && c->damp_low) /* (damp_bank_low_ratio's estimate: a noise's residue, not a lag's: taken) */
        return 0;
    return !(o->replan_damping_lag_ratio > 0.0 && sse < o->replan_damping_lag_ratio * c->dsse_plan);
}

/* obs_slow_bandwidth (README issue 16, "Camera noise at 10 Hz"): at each new sample, n periods after
 * the last, z = x_s - x_s,ref(t - d) the measured swing error. Samples TUNE_SLOW_INTERVAL or more
 * apart at equal intervals give the second difference z_k - 2 z_k-1 + z_k-2, the noise's 6 sd^2 in
 * the mean of its square (the swing's own: under a millimetre at 10 Hz). At the TUNE_SLOW_SAMPLES-th
 * (2 s of a 10 Hz camera), sd >= obs_slow_noise starts a second observer from the loop's, the same
 * model with its double pole at obs_slow_bandwidth, corrected by its own innovation; the loop's
 * inputs es, esd and the wind offset's b^ are then that observer's (the wind's b^ moved by the noise
 * through the offset b^ l / g: the trolley's reference chased the noise). The loop's observer, the
 * banks and the re-plans keep their gains and states (a slower observer's larger innovations made the
 * damping bank's settling ratio read low: train_mix_13 3 m re-planned to x1.37, +75 mm). A camera of
 * every period, or quiet, leaves the flight the same bits. obs_slow_early (0: off): the first
 * TUNE_SLOW_SAMPLES start the observer only at a noise of obs_slow_early or more; below it the count
 * goes on to 2 TUNE_SLOW_SAMPLES (4 s at 10 Hz) and starts it there where the median of their
 * absolute values reads obs_slow_noise or more: a 20-sample read is a draw of +-20 % (8 seeds each:
 * mix_22's 4.3 mm read 3.8-6.1, select_mix_12's 7.5 mm 4.4-9.8), a clear noise still starts at 2 s,
 * and the median leaves out the reference's jumps that the mean square over 4 s reads on quiet
 * plants (select_mix_15, train_mix_09 at 12 m: 6.7 / 6.5 mm, their median 0.9 / 1.0). Called at the
 * slow samples only, before the observer starts. */
static void track_slow(track_ctl *c, const tune_fly_opts *o, long n, double Tc, double z)
{
    /* obs_slow_early: the first TUNE_SLOW_SAMPLES decide at it, below it the count goes on to twice them */
    const int late = o->obs_slow_early > 0.0;
    if (c->snd2 >= (late ? 2 * TUNE_SLOW_SAMPLES : TUNE_SLOW_SAMPLES)) /* (decided, once) */
        return;
    if (n == c->sn && c->sk >= 2) {
        double d2 = z - 2.0 * c->sz[0] + c->sz[1];
        c->sd2 += d2 * d2;
        c->snd2++;
        int take;
        if (!late) {
            take = c->snd2 == TUNE_SLOW_SAMPLES &&
                   c->sd2 >= 6.0 * (double)c->snd2 * o->obs_slow_noise * o->obs_slow_noise;
        } else {
            c->sa[c->snd2 - 1] = fabs(d2);
            take = c->snd2 == TUNE_SLOW_SAMPLES &&
                   c->sd2 >= 6.0 * (double)c->snd2 * o->obs_slow_early * o->obs_slow_early;
            if (c->snd2 == 2 * TUNE_SLOW_SAMPLES) {
                /* the median |second difference|, 0.6745 sqrt(6) sd of a white noise: a re-plan's or the delay
                 * bank's jump of the reference (a quiet plant's mean square read 6.5 mm at 4 s) is not in it */
                double *a = c->sa;
                for (int i = 1; i < 2 * TUNE_SLOW_SAMPLES; i++)
                    for (int j = i; j > 0 && a[j - 1] > a[j]; j--) {
                        double t = a[j];
                        a[j] = a[j - 1];
                        a[j - 1] = t;
                    }
                const double med = 0.5 * (a[TUNE_SLOW_SAMPLES - 1] + a[TUNE_SLOW_SAMPLES]);
                take = med >= 0.6745 * sqrt(6.0) * o->obs_slow_noise;
            }
        }
        if (take) {
            tune_fly_opts os = *o;
            os.obs_bandwidth = o->obs_slow_bandwidth;
            tune_obs_gains(&os, Tc, &c->fk[0], &c->fk[1], &c->fk[2]);
            c->fe[0] = c->eh;
            c->fe[1] = c->edh;
            c->fe[2] = c->bh;
            c->slow = 1;
        }
    }
    c->sk = n == c->sn ? c->sk + 1 : 1;
    c->sz[1] = c->sz[0];
    c->sz[0] = z;
    c->sn = n;
}

/* track_step's first period: the observers' gains and the banks' states from the first measurement
 * (cold: once a flight, out of the periods' code) */
__attribute__((noinline, cold)) static void track_first(track_ctl *c, const tune_fly_opts *o, const fz_sense *s,
                                                         double Tc, double rm, double rr)
{
    tune_obs_gains(o, Tc, &c->k1, &c->k2, &c->k3);
    c->bk1 = c->k1;
    c->bk2 = c->k2;
    c->bk3 = c->k3;
    if (tune_wind_bank(o))
        tune_wind_bank_gains(o, Tc, &c->wk1, &c->wk2, &c->wk3);
    if (o->damp_bank_disturbance > 0.0 && !(tune_wind_bank(o))) {
        tune_fly_opts ob = *o;
        ob.obs_disturbance = o->damp_bank_disturbance;
        tune_obs_gains(&ob, Tc, &c->bk1, &c->bk2, &c->bk3);
    }
    if (o->replan_cable > 0.0)
        tune_cable_gains(o, Tc, &c->ck1, &c->ck2, &c->ck3);
    c->eh = rm - rr;
    c->edh = 0.0;
    c->first = 0;
    c->meas0 = s->x_s;
    for (int j = 0; j < TRACK_NDELAY; j++) {
        c->xT_hist[j] = s->X_T;
        c->rr_hist[j] = rr;
        c->bank[j][0] = c->eh;
        c->bank[j][1] = c->bank[j][2] = 0.0;
    }
    for (int j = 0; j < TUNE_NDAMP; j++)
        c->dbank[0][j] = c->eh;
    for (int j = TUNE_NDAMP; j < 2 * TUNE_NDAMP && tune_wind_bank(o); j++)
        c->dbank[0][j] = c->eh;
    for (int j = 0; j < TRACK_NCABLE; j++)
        c->cbank[0][j] = c->eh;
}

/* (RTG_CLONES_AVX2: also for AVX2, chosen at load; the same bits) */
RTG_CLONES_AVX2 static fz_result track_step(void *self, const fz_sense *s_in, double u[CRANE_NU], char *err,
                                            size_t errlen)
{
    track_ctl *c = self;
    const tune_fly_opts *o = c->o;
    /* replan_cable: the loop reads the cable corrected by the offset estimated (tune_cable_sense) */
    fz_sense sc;
    const fz_sense *s = tune_cable_sense(o, s_in, c->loff, &sc);
    /* (period, time and speeds from s_in: *s is its copy but for the cable, so the same values,
     * without waiting on the copy's stores just made) */
    double Tc = s_in->period, t = s_in->t;
    /* the encoders' accelerations over the last period (trolley, hoist), once for every use below
     * (the same operations: the same bits) */
    double aenc[2] = {0.0, 0.0};
    int dsettle = 0, csettle = 0; /* the banks' estimates to update this period */
    if (!c->first) {
        aenc[0] = (s_in->v_T - c->vT0) / Tc;
        aenc[1] = (s_in->v_l - c->vl0) / Tc;
    }
    if (o->replan > 0.0 && !c->first && t >= c->next_replan) {
        const tune_ref *rf = c->cur ? c->cur : c->ref;
        c->next_replan += o->replan;
        if (t - c->t0 < rf->T - o->replan_stop) {
            double rr0, vrr0;
            tune_ref_eval(rf, t - c->t0, NULL, NULL, NULL, NULL, &rr0, &vrr0, NULL, NULL);
            replan(c, s, rr0, vrr0, 1.0, c->dscale, INFINITY);
        }
    }
    /* damp_bank_wind: the wind seen, the second bank's estimate (its candidate's state then the observer's);
     * damp_bank_calm: so too without a wind where the first bank's best candidate is near but unsettled */
    const int wb = tune_wind_watch_on(&c->ww, o) || track_damp_calm(c);
    const double dest = wb ? c->ww.est : c->damp_est;
    if (o->replan_damping > 0.0 && !c->first && dest > 0.0 && t >= c->next_damp &&
        fabs(dest / c->dscale - 1.0) > o->replan_damping && !track_damp_lag(c, wb)) {
        /* the damping estimated differs from the planned: the rest of the move with it; the
         * observer then the chosen candidate's, the candidates' innovations against the new model */
        const tune_ref *rf = c->cur ? c->cur : c->ref;
        c->next_damp = t + o->replan_gap;
        if (t - c->t0 < rf->T - o->replan_stop) {
            double rr0, vrr0;
            tune_ref_eval(rf, t - c->t0, NULL, NULL, NULL, NULL, &rr0, &vrr0, NULL, NULL);
            /* replan_damping_late: refused when it ends that much later than the reference flown */
            double end_max = o->replan_damping_late > 0.0 ? c->t0 + rf->T + o->replan_damping_late * c->ref->T : INFINITY;
            int rc = o->replan_damping_grid > 0.0 && !c->cur ? replan_ref(c, s, rr0, vrr0, dest, end_max)
                                                      : replan(c, s, rr0, vrr0, 1.0, dest, end_max);
            if (rc == 0) {
                track_damp_take(c, wb ? TUNE_NDAMP + c->ww.jb : c->damp_jb);
                if (o->replan_arrive > 0.0)
                    tune_arrive_set(&c->arr, c->cur, c->gn[1], o->replan_arrive, c->nreplan);
            }
        }
    }
    if (track_lag_max(o) > 0.0 && !c->first) {
        const double al2[2] = {aenc[0], aenc[1]};
        if (!(Tc == c->gf_Tc)) {
            c->gf = tune_gain_forget(o, Tc);
            c->gf_Tc = Tc;
        }
        track_lag_update(c, Tc, al2);
    }
    if (o->replan_gain > 0.0 && !c->first)
        track_gain_replan(c, s, t, aenc);
    replan_wind_check(c, s);
    if (o->replan_cable > 0.0)
        track_cable_replan(c, s_in, &sc);
    if (o->replan_behind > 0.0 && !c->first)
        track_behind(c, s);
    const tune_ref *ref = c->cur ? c->cur : c->ref;
    double tr = t - c->t0;
    /* the damping bank watches while a re-plan can still come: no trigger re-plans within
     * replan_stop of the reference's end, so t0 and the window stay as they are once it closes
     * (the flight the same bits as with the bank running on) */
    const int dbank_on = o->replan_damping > 0.0 && tr < ref->T - o->replan_stop;
    const int cbank_on = o->replan_cable > 0.0 && tr < ref->T - o->replan_stop;
    double xr, vr, lr, vlr, rr, vrr, vr1, vlr1;
    if (c->re.ref == ref && c->re.tr == tr && c->re.nreplan == c->nreplan) {
        xr = c->re.xT;
        vr = c->re.vT;
        lr = c->re.l;
        vlr = c->re.vl;
        rr = c->re.rx;
        vrr = c->re.vrx;
    } else {
        tune_ref_eval(ref, tr, &xr, &vr, &lr, &vlr, &rr, &vrr, NULL, NULL);
    }
    ref_speeds(ref, tr + Tc, &vr1, &vlr1);
    /* (the hoist's reference creeping early; touchdown_lead_late: only where a re-plan has made the
     * reference flown end that much after the first's) */
    if (track_td_lead_on(c, ref)) { /* (touchdown_lead_damped: also after a damping re-plan) */
        tune_td_lead(ref, o->touchdown_lead, tr, &lr, &vlr);
        tune_td_lead(ref, o->touchdown_lead, tr + Tc, NULL, &vlr1);
    }
    if (track_arrive_on(c, ref)) {
        if (tr >= c->arr.ts)
            tune_arrive_eval(&c->arr, tr - c->arr.ts, &lr, &vlr);
        if (tr + Tc >= c->arr.ts)
            tune_arrive_eval(&c->arr, tr + Tc - c->arr.ts, NULL, &vlr1);
    }
    /* measurement (the camera's x_s less the trolley) */
    double rm = s->x_s - s->X_T;
    if (c->first) {
        track_first(c, o, s, Tc, rm, rr);
    } else {
        /* the last period again, with the accelerations the drives really
         * gave (encoder speeds): a drive gain or lag does not look like swing */
        double aT = aenc[0], al = aenc[1];
        if (!(Tc == c->gf_Tc)) {
            c->gf = tune_gain_forget(o, Tc);
            c->gf_Tc = Tc;
        }
        tune_gain_update(o, c->S[0], &c->gn[0], aT, c->u0[0], c->ref->act.acc[CRANE_X_T], c->gf);
        tune_gain_update(o, c->S[1], &c->gn[1], al, c->u0[1], c->ref->act.acc[CRANE_L], c->gf);
        for (int i = 0; i < 2; i++)
            if (c->lq.on[i] && c->lq.b[i].j) /* (drive_lag_max: a lag found, the gain its fit's) */
                c->gn[i] = c->lq.b[i].g;
        double w2 = (c->g - al) / c->l0;
        double rdot = c->edh + c->vrr0; /* the swing rate, observed */
        if (o->damp_adapt > 0.0) {
            /* sensitivity of e to the damping error: s'' = -w^2 s - D s' - r' */
            c->sd[1] += Tc * (-w2 * c->sd[0] - (c->Dr0 + c->dD) * c->sd[1] - rdot);
            c->sd[0] += Tc * c->sd[1];
        }
        c->edh += Tc * (-w2 * c->eh - c->Dr_plan * c->edh - c->dD * rdot - (aT - c->aff0) + c->bh - c->b_plan);
        c->eh += Tc * c->edh;
        if (c->slow) { /* (obs_slow_bandwidth's observer: the same model) */
            c->fe[1] += Tc * (-w2 * c->fe[0] - c->Dr_plan * c->fe[1] - c->dD * (c->fe[1] + c->vrr0) - (aT - c->aff0) +
                              c->fe[2] - c->b_plan);
            c->fe[0] += Tc * c->fe[1];
        }
        if (dbank_on) {
            /* e'' = -w^2 e - D_plan e' - (D_j - D_plan) (r_ref' + e') - (a - a_ff) + b - b_plan
             * (the loop's invariants in locals: the same operations, in the same order) */
            const double Dp = c->Dr_plan, vr0 = c->vrr0, da = aT - c->aff0, bp = c->b_plan;
            /* (damp_bank_wind's second bank in the same loop: its candidates after the first's) */
            if (tune_wind_bank(o))
                damp_bank_predict(c->dbank[0], c->dbank[1], c->dbank[2], c->Dj, 2 * TUNE_NDAMP, Tc, w2, Dp, vr0, da, bp);
            else
                damp_bank_predict(c->dbank[0], c->dbank[1], c->dbank[2], c->Dj, TUNE_NDAMP, Tc, w2, Dp, vr0, da, bp);
            if (o->damp_bank_rate > 0.0)
                for (int j = 0; j < TUNE_NDAMP; j++)
                    c->dbank[2][j] += Tc * c->dbank[3][j];
        }
        if (cbank_on) {
            /* e'' = -w_j^2 e - D_plan e' - (w_j^2 - w_ref^2) r_ref - (a - a_ff) + b - b_plan, w_j^2 the
             * pendulum's on the cable measured less candidate j's offset (at the hoist's measured
             * acceleration), w_ref^2 the reference's (its cable and hoist acceleration): a hoist off
             * its reference (a lag, a weak drive) is then no offset */
            const double Dp = c->Dr_plan, rr0 = c->rr_hist[c->k % TRACK_NDELAY], da = aT - c->aff0, bp = c->b_plan;
            const double lm = c->l0 + c->loff, w2r = (c->g - c->alr0) / c->lr0;
            double w2c[TRACK_NCABLE]; /* (the candidates' w_j^2 first: the same operations) */
            for (int j = 0; j < TRACK_NCABLE; j++)
                w2c[j] = (c->g - al) / (lm - TRACK_CABLE_OFF(j));
            double *restrict e0 = c->cbank[0], *restrict e1 = c->cbank[1], *restrict e2 = c->cbank[2];
            for (int j = 0; j < TRACK_NCABLE; j++) {
                const double w2j = w2c[j];
                e1[j] += Tc * (-w2j * e0[j] - Dp * e1[j] - (w2j - w2r) * rr0 - da + e2[j] - bp);
                e0[j] += Tc * e1[j];
            }
        }
        if (track_searching(o, s, Tc))
            for (int j = 0, nb = (int)ceil(o->camera_delay_max / Tc - 1e-9) + 1; j < TRACK_NDELAY && j < nb; j++) {
                double *bk = c->bank[j];
                bk[1] += Tc * (-w2 * bk[0] - c->Dr_plan * bk[1] - c->dD * (bk[1] + c->vrr0) - (aT - c->aff0) + bk[2] -
                               c->b_plan);
                bk[0] += Tc * bk[1];
            }
        c->k++;
        c->xT_hist[c->k % TRACK_NDELAY] = s->X_T;
        c->rr_hist[c->k % TRACK_NDELAY] = rr;
        double nu = 0.0;
        long n = c->k - c->k_sample;
        if (s->x_s != c->meas0) {
            /* a new sample: its delay, then the correction, with the gains
             * of n periods (the camera's sample interval) */
            int nd = track_searching(o, s, Tc) ? (int)ceil(o->camera_delay_max / Tc - 1e-9) + 1 : 1;
            if (nd > TRACK_NDELAY) nd = TRACK_NDELAY;
            if ((long)nd > c->k + 1) nd = (int)c->k + 1;
            track_bank_sync(c, nd);
            if (!(n == c->df_n && Tc == c->df_Tc)) {
                c->df = exp(-(double)n * Tc / TRACK_DELAY_MEMORY);
                c->df_n = n;
                c->df_Tc = Tc;
            }
            double f = c->df;
            int jb = 0;
            for (int j = 0; j < nd; j++) {
                double *bk = c->bank[j];
                double d = s->x_s - track_xs_delayed(c, (double)j, Tc, bk[0], bk[1]);
                c->sse[j] = f * c->sse[j] + d * d;
                if (c->sse[j] < c->sse[jb]) jb = j;
            }
            /* a delay is taken only where it explains the samples clearly
             * better (a model error also looks a little like a delay) */
            if (c->jd >= nd) c->jd = nd - 1;
            c->nsse = f * c->nsse + 1.0;
            if (c->nsse >= TRACK_DELAY_SAMPLES && t >= TRACK_DELAY_WAIT && c->sse[jb] < o->camera_delay_ratio * c->sse[c->jd])
                c->jd = jb;
            /* the innovation's delay (clamped to the histories) and the reference spreader then, once
             * for the observer and both banks (track_xs_delayed's operations; the same bits) */
            double jf_d = track_lag(c, s, Tc);
            const double xr_dd = track_xr_delayed(c, &jf_d);
            nu = s->x_s - (xr_dd + c->eh - jf_d * Tc * c->edh);
            if (!(n == c->pg_n && c->k1 == c->pg_k1)) {
                c->pg = pow(1.0 - c->k1, (double)n);
                c->pg_n = n;
                c->pg_k1 = c->k1;
            }
            double g1 = 1.0 - c->pg, gn = (double)n;
            if (g1 > 0.5) g1 = 0.5;
            if (dbank_on) {
                double jf = jf_d;
                if (!(n == c->dfd_n && Tc == c->dfd_Tc)) {
                    c->dfd = exp(-(double)n * Tc / TUNE_DAMP_MEMORY);
                    c->das = 1.0 - exp(-(double)n * Tc / TUNE_DAMP_SMOOTH);
                    c->dg1 = 1.0 - pow(1.0 - c->bk1, (double)n);
                    c->dfd_n = n;
                    c->dfd_Tc = Tc;
                }
                double fd = c->dfd, as = c->das;
                double xr_d = xr_dd; /* (the same for every candidate) */
                c->dm_obs += as * (nu - c->dm_obs);
                c->dsse_plan = fd * c->dsse_plan + c->dm_obs * c->dm_obs;
                c->dn = fd * c->dn + 1.0;
                const double xs = s->x_s, jT = jf * Tc, gk2 = gn * c->bk2, gk3 = gn * c->bk3;
                /* (the observer's g1 where the bank's pole is the observer's: the same bits) */
                double g1b = c->bk1 == c->k1 ? g1 : c->dg1;
                if (g1b > 0.5)
                    g1b = 0.5;
                if (o->damp_bank_rate > 0.0 && !(n == c->bL_n && Tc == c->bL_Tc)) {
                    tune_bank_rate_gains(Tc, n, o->obs_bandwidth,
                                         o->damp_bank_disturbance > 0.0 ? o->damp_bank_disturbance : o->obs_disturbance,
                                         c->bL);
                    c->bL_n = n;
                    c->bL_Tc = Tc;
                }
                /* (one loop per gain set, the gains in locals: the same operations, in the same order) */
                if (o->damp_bank_rate > 0.0) {
                    double *restrict e0 = c->dbank[0], *restrict e1 = c->dbank[1], *restrict e2 = c->dbank[2];
                    double *restrict e3 = c->dbank[3], *restrict dm = c->dm, *restrict dsse = c->dsse;
                    const double L0 = c->bL[0], L1 = c->bL[1], L2 = c->bL[2], L3 = c->bL[3];
                    for (int j = 0; j < TUNE_NDAMP; j++) {
                        double d = xs - (xr_d + e0[j] - jT * e1[j]);
                        double m = dm[j] + as * (d - dm[j]);
                        dm[j] = m;
                        dsse[j] = fd * dsse[j] + m * m;
                        e0[j] += L0 * d;
                        e1[j] += L1 * d;
                        e2[j] += L2 * d;
                        e3[j] += L3 * d;
                    }
                } else if (!tune_wind_bank(o)) {
                    bank_correct(c->dbank[0], c->dbank[1], c->dbank[2], c->dm, c->dsse, TUNE_NDAMP, xs, xr_d, jT, as,
                                 fd, g1b, gk2, gk3);
                }
                dsettle = 1; /* (tune_damp_settle after the engine: below) */
                if (tune_wind_bank(o)) {
                    if (!(n == c->wg_n)) {
                        c->wg1 = 1.0 - pow(1.0 - c->wk1, (double)n);
                        c->wg_n = n;
                    }
                    double g1w = c->wg1 > 0.5 ? 0.5 : c->wg1;
                    const double gw2 = gn * c->wk2, gw3 = gn * c->wk3;
                    if (o->damp_bank_rate > 0.0) {
                        bank_correct(c->dbank[0] + TUNE_NDAMP, c->dbank[1] + TUNE_NDAMP, c->dbank[2] + TUNE_NDAMP,
                                     c->dm + TUNE_NDAMP, c->dsse + TUNE_NDAMP, TUNE_NDAMP, xs, xr_d, jT, as, fd, g1w,
                                     gw2, gw3);
                    } else {
                        /* both banks in one loop, each candidate with its bank's gains (the same operations) */
                        if (!(c->bg_key[0] == g1b && c->bg_key[1] == gk2 && c->bg_key[2] == gk3 && c->bg_key[3] == g1w &&
                              c->bg_key[4] == gw2 && c->bg_key[5] == gw3)) {
                            for (int j = 0; j < TUNE_NDAMP; j++) {
                                c->bg[0][j] = g1b;
                                c->bg[1][j] = gk2;
                                c->bg[2][j] = gk3;
                                c->bg[0][TUNE_NDAMP + j] = g1w;
                                c->bg[1][TUNE_NDAMP + j] = gw2;
                                c->bg[2][TUNE_NDAMP + j] = gw3;
                            }
                            c->bg_key[0] = g1b;
                            c->bg_key[1] = gk2;
                            c->bg_key[2] = gk3;
                            c->bg_key[3] = g1w;
                            c->bg_key[4] = gw2;
                            c->bg_key[5] = gw3;
                        }
                        bank_correct_g(c->dbank[0], c->dbank[1], c->dbank[2], c->dm, c->dsse, 2 * TUNE_NDAMP, xs, xr_d,
                                       jT, as, fd, c->bg[0], c->bg[1], c->bg[2]);
                    }
                }
            }
            if (cbank_on) {
                double jf = jf_d;
                if (!(n == c->cf_n && Tc == c->cf_Tc)) {
                    c->cf = exp(-(double)n * Tc / TRACK_CABLE_MEMORY);
                    c->cas = 1.0 - exp(-(double)n * Tc / TUNE_DAMP_SMOOTH);
                    c->cg1 = 1.0 - pow(1.0 - c->ck1, (double)n);
                    c->cf_n = n;
                    c->cf_Tc = Tc;
                }
                double fd = c->cf, as = c->cas;
                double xr_d = xr_dd;
                c->cn = fd * c->cn + 1.0;
                const double xs = s->x_s, jT = jf * Tc, gk2 = gn * c->ck2, gk3 = gn * c->ck3;
                double g1b = c->cg1;
                if (g1b > 0.5)
                    g1b = 0.5;
                bank_correct(c->cbank[0], c->cbank[1], c->cbank[2], c->cm, c->csse, TRACK_NCABLE, xs, xr_d, jT, as, fd,
                             g1b, gk2, gk3);
                csettle = 1; /* (track_cable_settle after the engine: below) */
            }
            for (int j = 0; j < nd && nd > 1; j++) {
                /* each candidate's observer corrected by its own innovation */
                double *bk = c->bank[j], d = s->x_s - track_xs_delayed(c, (double)j, Tc, bk[0], bk[1]);
                bk[0] += g1 * d;
                bk[1] += gn * c->k2 * d;
                bk[2] += gn * c->k3 * d;
            }
            c->eh += g1 * nu;
            c->edh += gn * c->k2 * nu;
            c->bh += gn * c->k3 * nu;
            c->meas0 = s->x_s;
            c->k_sample = c->k;
            if (nd > 1) {
                /* the observer is the chosen candidate's */
                c->eh = c->bank[c->jd][0];
                c->edh = c->bank[c->jd][1];
                c->bh = c->bank[c->jd][2];
            }
            if (c->slow) {
                /* obs_slow_bandwidth's observer, by its own innovation */
                double df = s->x_s - (xr_dd + c->fe[0] - jf_d * Tc * c->fe[1]);
                double gf = 1.0 - pow(1.0 - c->fk[0], gn);
                c->fe[0] += (gf > 0.5 ? 0.5 : gf) * df;
                c->fe[1] += gn * c->fk[1] * df;
                c->fe[2] += gn * c->fk[2] * df;
            } else if (o->obs_slow_bandwidth > 0.0 && (double)n * Tc >= TUNE_SLOW_INTERVAL - 1e-9) {
                track_slow(c, o, n, Tc, s->x_s - xr_dd); /* (a camera of every period: nothing to do) */
            }
        }
        /* the damping error: a normalised gradient step along the
         * sensitivity of the observed swing to it */
        if (o->damp_adapt > 0.0) {
            double sn = c->sd[0];
            c->dD += o->damp_adapt * Tc * nu * sn / (1e-4 + sn * sn);
            double lo = -0.9 * c->Dr0, hi = 4.0 * c->Dr0;
            c->dD = c->dD < lo ? lo : c->dD > hi ? hi : c->dD;
            c->sd[0] -= c->k1 * sn;
            c->sd[1] -= c->k2 * sn;
        }
        c->bw = c->bh;
        if (o->replan_wind > 0.0 || tune_wind_bank(o))
            c->wf = tune_wind_smooth(&c->wl, &c->wl2, c->bh, Tc / TUNE_WIND_TIME);
        tune_wind_watch_see(&c->ww, o, c->wf);
    }
    /* a steady disturbance (wind) holds the swing at e_eq = b / w^2: the
     * trolley reference is shifted by -e_eq so that the spreader, not the
     * trolley, is on the plan, and the swing is corrected about e_eq */
    /* (obs_slow_bandwidth: the slow observer's, once the camera is found slow and noisy) */
    double beq = ((c->slow ? c->fe[2] : c->bw) - c->b_plan) / c->g;
    if (beq > 0.1) beq = 0.1;
    if (beq < -0.1) beq = -0.1;
    /* along the planned cable: the offset's rate and acceleration are fed
     * forward too (the swing offset grows with the cable) */
    double eeq = beq * lr, veq = beq * vlr, aeq = beq * (vlr1 - vlr) / Tc;
    const double es = c->slow ? c->fe[0] : c->eh, esd = c->slow ? c->fe[1] : c->edh;
    double v[TUNE_IN_N] = {xr - eeq - s->x_T, vr - veq - s->v_T, es - eeq, esd - veq, lr - s->l, vlr - s->v_l};
    double in[TUNE_IN_N];
    for (int i = 0; i < c->ni; i++)
        in[i] = v[c->map[i]];
    fz_result fr = fz_engine_process(c->e, in, c->out);
    /* the damping and cable banks' estimates from their squared innovations of this sample, read
     * at the next period's start only: here, after the engine, not straight after the banks' vector
     * stores (their scalar loads then wait less); nothing between changes what they read */
    if (dsettle && tune_wind_bank(o)) {
        /* damp_bank_wind's second bank, read at the next period's start too (both banks' best
         * candidates in one loop) */
        int jd, jw;
        tune_argmin2(c->dsse, c->dsse + TUNE_NDAMP, TUNE_NDAMP, &jd, &jw);
        c->damp_est = track_damp_settle_low(c, jd, t);
        /* (the wind keys' settling, tune_impl.h: the 3D controller's too; both drives' gains) */
        tune_wind_watch_settle_keys(&c->ww, o, c->dsse + TUNE_NDAMP, jw, c->dsse_plan, c->dn, t, c->dscale, c->gn, 2,
                                    &c->wl_ref, &c->wl_since);
    } else if (dsettle) {
        c->damp_est = track_damp_settle_low(c, tune_argmin(c->dsse, TUNE_NDAMP), t);
    }
    if (csettle)
        track_cable_settle(c, t);
    if (fr != FZ_OK) {
        snprintf(err, errlen, "t = %.2f s: controller: %s", t, fz_engine_error(c->e));
        return fr;
    }
    double affT = (vr1 - vr) / Tc, affl = (vlr1 - vlr) / Tc;
    /* drive_lag_max: the plan's trolley acceleration led by the trolley's lag (the observer's stays affT) */
    const double affTc = track_lag_lead(c, ref, tr, Tc, affT);
    /* a damping error is cancelled through the trolley: the swing then
     * follows the planned (nominal) dynamics */
    double acan = -o->damp_cancel * c->dD * (vrr + c->edh);
    u[CRANE_X_T] = (affTc - aeq + acan + c->out[c->jo[TUNE_OUT_DT]] + c->out[c->jo[TUNE_OUT_DS]]) / c->gn[0];
    u[CRANE_L] = tune_hoist_law(ref, o, affl, c->out[c->jo[TUNE_OUT_DL]], c->gn[1], s->l, s->v_l, Tc);
    /* the flight core saturates the same way; the observer needs the result */
    double vel[CRANE_NU] = {0, 0, 0, s->v_T, s->v_l};
    double uT = u[CRANE_X_T];
    fz_saturate(&ref->act, vel, Tc, u);
    if (o->replan_deficit > 0.0) {
        /* the speed the trolley's saturation cost this period (in the drive's real acceleration),
         * summed since the last re-plan: the plan at the limits leaves the feedback no authority,
         * so the rest of the move is re-planned from the state reached, below the limit */
        c->lost += Tc * fabs(uT - u[CRANE_X_T]) * c->gn[0];
        if (c->lost > o->replan_deficit && t >= c->next_deficit && tr < ref->T - o->replan_stop) {
            replan(c, s, rr, vrr, o->replan_margin, c->dscale, INFINITY); /* (ref may be freed: not used below) */
            c->lost = 0.0;
            c->next_deficit = t + o->replan_gap;
        }
    } else if (o->replan_brake > 0.0) {
        /* replan_brake: the same sum, only while the reference brakes the trolley (the final
         * braking at the limit, where the feedback has no authority left); not with
         * replan_deficit, whose sum it would read (tune.c refuses both in a case) */
        if (affT * vr < 0.0 && c->gq.weak)
            c->lost += Tc * fabs(uT - u[CRANE_X_T]) * c->gn[0];
        if (c->lost > o->replan_brake && t >= c->next_deficit && tr < ref->T - o->replan_stop) {
            replan(c, s, rr, vrr, o->replan_margin, c->dscale, INFINITY); /* (ref may be freed: not used below) */
            c->lost = 0.0;
            c->next_deficit = t + o->replan_gap;
        }
    }
    c->vT0 = s->v_T;
    c->vl0 = s->v_l;
    c->l0 = s->l;
    c->u0[0] = u[CRANE_X_T];
    c->u0[1] = u[CRANE_L];
    c->aff0 = affT - aeq + acan;
    c->vrr0 = vrr;
    c->lr0 = lr;
    c->alr0 = affl;
    return FZ_OK;
}

/* replan_arrive: the planned spreader (x_s, z_s) on the hoist's profile flown at tr (track_reference's;
 * out of line: its frame and call stay off the flight's per-period path) */
__attribute__((noinline, cold)) static void track_arrive_spreader(const track_ctl *c, const tune_ref *ref, double tr,
                                                                  double *x_s, double *z_s)
{
    double x[CRANE_NX], ps[3];
    memcpy(x, ref->spec.x0, sizeof x);
    x[CRANE_X_T] = c->re.xT;
    x[CRANE_R_X] = c->re.rx;
    x[CRANE_RATE(CRANE_X_T)] = c->re.vT;
    x[CRANE_RATE(CRANE_R_X)] = c->re.vrx;
    tune_arrive_eval(&c->arr, tr - c->arr.ts, &x[CRANE_L], &x[CRANE_RATE(CRANE_L)]);
    crane_spreader(&ref->spec.params, x, ps, NULL, NULL);
    *x_s = ps[0];
    *z_s = ps[2];
}

/* the planned spreader: the reference flown (re-planned: the latest, from its start; as the 3D
 * controller's), so that a flight's tracking deviation is from what it flies, not from a plan
 * it has left (before, a re-planned flight's deviation grew by the re-plan's difference: 302-1094
 * mm on the damping plants, and rtg tune's dev term was that); without a re-plan the same */
static void track_reference(void *self, double t, double *x_s, double *z_s)
{
    track_ctl *c = self;
    const tune_ref *ref = c->cur ? c->cur : c->ref;
    const double tr = t - c->t0;
    tune_ref_eval(ref, tr, &c->re.xT, &c->re.vT, &c->re.l, &c->re.vl, &c->re.rx, &c->re.vrx, x_s, z_s);
    if (track_arrive_on(c, ref) &&
        tr >= c->arr.ts && tr < ref->T) {
        track_arrive_spreader(c, ref, tr, x_s, z_s); /* (replan_arrive: the planned spreader on the hoist's profile flown) */
    }
    c->re.ref = ref;
    c->re.tr = tr;
    c->re.nreplan = c->nreplan;
}

tune_result tune_of_flight(fz_result fr)
{
    return fr == FZ_OK ? TUNE_OK : fr == FZ_ERR_INPUT ? TUNE_ERR_INPUT : fr == FZ_ERR_NOMEM ? TUNE_ERR_NOMEM : TUNE_ERR_MODEL;
}

int tune_map_engine(fz_engine *e, int *ni, int *map, int *jo, char *err, size_t errlen)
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

tune_result tune_fly(const tune_ref *ref, fz_engine *e, const fz_plant *pl, const tune_fly_opts *o,
                     fz_fly_sample_fn fn, void *user, tune_fly_result *res, char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    tune_fly_opts od;
    if (!o) {
        tune_fly_opts_default(&od);
        o = &od;
    }
    track_ctl c;
    memset(&c, 0, sizeof c);
    double lag_log[TRACK_LAG_LOG][2]; /* (outside c: clearing its 64 KB cost ~5 % of a flight's wall time) */
    c.lq.log = lag_log;
    c.df_n = c.pg_n = c.dfd_n = c.cf_n = -1; /* (no cached constants yet) */
    c.ref = ref;
    c.e = e;
    c.o = o;
    if (tune_map_engine(e, &c.ni, c.map, c.jo, err, errlen))
        return TUNE_ERR_INPUT;
    const plan_spec *sp = &ref->spec;
    c.g = sp->params.g;
    c.Dr0 = sp->params.D_r;
    for (int j = 0; j < TUNE_NDAMP; j++)
        c.Dj[j] = c.Dj[TUNE_NDAMP + j] = c.Dr0 * tune_damp_scale(j);
    fz_task task;
    memset(&task, 0, sizeof task);
    task.params = sp->params;
    task.limits = ref->act; /* the true actuator limits, not the reference's */
    memcpy(task.x0, sp->x0, sizeof task.x0);
    task.target = sp->target;
    task.landing_tolerance = sp->landing_tolerance;
    task.target_y = sp->x0[CRANE_Y_V];
    task.target_theta = sp->x0[CRANE_THETA_V];
    fz_controller ctl = {&c, track_reset, track_step, track_reference, ref->T + o->t_after, ref->T, NULL};
    fz_result fr = fz_flight(&task, &ctl, pl, &o->fly, fn, user, res, err, errlen);
    res->T_opt = ref->T_true;
    res->cable_offset_est = c.loff;
    res->nreplan = c.nreplan;
    res->nreplan_fail = c.nreplan_fail;
    if (!c.cur_kept)
        tune_ref_free(c.cur);
    return tune_of_flight(fr);
}

/* ------------------------------------------------------------------ */
/* Flying a case's move                                                */
/* ------------------------------------------------------------------ */
tune_result tune_setup_from_case(crane_case *c, tune_setup *s)
{
    memset(s, 0, sizeof *s);
    tune_opts to;
    tune_opts_default(&to);
    to.read_plants = 0; /* a flight needs no training plants */
    char err[1024];
    if (tune_opts_from_case(c, &to) != TUNE_OK)
        return TUNE_ERR_INPUT;
    if (plan_spec_from_case(c, &s->spec, err, sizeof err) != PLAN_OK) {
        if (!crane_case_status(c))
            crane_case_fail(c, "plan", "segments", "%s", err);
        return TUNE_ERR_INPUT;
    }
    if (fz_plant_from_case(c, &s->plant) != FZ_OK)
        return TUNE_ERR_INPUT;
    fz_task_from_case(c, &s->task);
    s->fly = to.fly;
    s->plan_margin = to.plan_margin;
    s->plan_margin_hoist = to.plan_margin_hoist;
    s->plan_margin_gantry = to.plan_margin_gantry;
    return TUNE_OK;
}

tune_result tune_setup_ref(const tune_setup *s, double d0, plan *opt, tune_ref **out, char *err, size_t errlen)
{
    *out = NULL;
    plan_spec spec = s->spec;
    if (!isnan(d0))
        plan_spec_set_move(&spec, spec.target, d0, spec.x0[CRANE_L], spec.l1);
    tune_ref *ref = NULL;
    int margins = s->plan_margin < 1.0 || s->plan_margin_hoist < 1.0;
    /* opt is the reference only where its trajectory is sampled as ref_plan's (dt_out <= 0.01 s):
     * a plan sampled at the case's dt_out made a coarser swing reference, and rtg bench (which
     * passes its T_opt plan) flew other flights than rtg fuzzy (combined_weak at 12 m 61.7
     * against 47.7 mm) */
    const double dto = opt ? plan_get_spec(opt)->dt_out : 0.0;
    if (opt && !(dto > 0.0 && dto <= 0.01))
        opt = NULL;
    tune_result q = opt && !margins ? tune_ref_create(opt, &ref, err, errlen)
                                    : tune_ref_plan_margin(&spec, s->plan_margin, s->plan_margin_hoist, &ref, err, errlen);
    if (q == TUNE_OK && isnan(tune_ref_T_true(ref))) {
        if (opt) {
            tune_ref_set_T_true(ref, plan_get_T(opt));
        } else {
            tune_ref *best = NULL; /* the true time optimum, for the report */
            q = tune_ref_plan(&spec, &best, err, errlen);
            if (q == TUNE_OK)
                tune_ref_set_T_true(ref, tune_ref_T(best));
            tune_ref_free(best);
        }
    }
    if (q != TUNE_OK) {
        tune_ref_free(ref);
        return q;
    }
    *out = ref;
    return TUNE_OK;
}

tune_result tune_fly_move(const tune_setup *s, double d0, fz_engine *e, const fz_plant *pl, plan *opt,
                          fz_fly_sample_fn fn, void *user, tune_fly_result *res, double *plan_s, char *err,
                          size_t errlen)
{
    memset(res, 0, sizeof *res);
    if (plan_s)
        *plan_s = 0.0;
    if (!pl)
        pl = &s->plant;
    fz_task task = s->task;
    if (!isnan(d0))
        fz_task_set_d0(&task, d0);
    if (fz_is_thesis_compatible(e, NULL, 0)) {
        fz_result fr = fz_fly(&task, e, pl, &s->fly.fly, fn, user, res, err, errlen);
        if (opt)
            res->T_opt = plan_get_T(opt);
        return tune_of_flight(fr);
    }
    if (!tune_is_tracking(e, err, errlen)) {
        char why[512];
        snprintf(why, sizeof why, "%s", err);
        snprintf(err, errlen, "the controller is neither a thesis-style (outputs aT, al) nor a tracking controller "
                              "(outputs dT dS dl): %s", why);
        return TUNE_ERR_INPUT;
    }
    if (plan_is_3d(&s->spec)) /* issue 17: the 3D controller (track3d.c) */
        return tune_fly_move3d(s, d0, e, pl, fn, user, res, plan_s, err, errlen);
    double t0 = rtg_now_s();
    tune_ref *ref = NULL;
    tune_result q = tune_setup_ref(s, d0, opt, &ref, err, errlen);
    if (plan_s)
        *plan_s = rtg_now_s() - t0;
    if (q == TUNE_OK)
        q = tune_fly(ref, e, pl, &s->fly, fn, user, res, err, errlen);
    tune_ref_free(ref);
    return q;
}
