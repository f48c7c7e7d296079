/* track3d.c: the tracking controller on 3D moves (issue 17).
 *
 * Task: a plan of planner/plan.h that drives any of gantry X (x_v), gantry
 * Y (y_v), gantry yaw (theta_v), trolley (x_T) and hoist (l), flown by the
 * flight core on the full model (fz_task.full: every state active, the
 * plan's hoist_model), landing on the container at (target, target_y) with
 * the heading theta_v1 of the plan's end: |eps_x|, |eps_y| <= the landing
 * tolerance and |skew| = |theta_v + theta_s - theta_v1| <= 0.24 deg.
 *
 * Reference: track.c's tune_ref (tune_ref_create, tune_ref_eval3): the
 * plan's piecewise-constant accelerations of all five motored axes in
 * closed form, the swing in both directions (r_x, r_y) and the skew
 * theta_s with their rates sampled by plan_trajectory (every <= 0.01 s at
 * the check tolerance) and interpolated by cubic Hermite; after T held,
 * the hoist creeping on (TUNE_CREEP_SPEED, TUNE_CREEP_ACC).
 *
 * Channels, every period T_c, all through ONE tracking rule base (the 2D
 * controller's FLL: dT(ex, ev), dS(es, esd), dl(el, evl)):
 *   trolley + hoist  exactly the 2D law of track.c (feed-forward, dT + dS
 *                    on the trolley about the wind offset; the hoist's law
 *                    tune_hoist_law: dl and the touch-down braking curve,
 *                    touchdown_speed, touchdown_margin), the swing r_x in
 *                    the vehicle frame;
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
 * Drive gains: track.c's least squares per drive (tune_gain_update:
 *   trolley, hoist, gantry X, Y, yaw), clamped to [0.7, 1.4].
 * Drive lags (issue 16's lags up to 0.3 s; the gantry's 0.1 s missed by
 *   99 mm across the beam on bay3_yaw): per drive, a bank of first-order
 *   lag candidates 0, 0.05, ..., 0.3 s, each the flight core's lag model
 *   (the period's mean acceleration) of the commands, its gain and residual
 *   by least squares against the encoder's acceleration (forgotten over
 *   gain_time); a candidate is taken when it leaves 0.3 of the current one's
 *   residual and the current one explains less than 1 - 1e-4 of the
 *   acceleration's energy (the lag-free one explains an ideal drive
 *   exactly: the nominal flights do not change). With a lag tau taken, the
 *   drive is commanded the plan's acceleration at t + tau (its gain from
 *   the same fit); the observers keep the plan's acceleration at t.
 * Re-planning (off by default): the rest of the move re-planned from the
 *   observed state (track.c's tune_replan, the 2D replan's: the driven axes
 *   from the encoders, swing and skew from the observers, the steady
 *   disturbance as a wind force in the model, global, the true limits times
 *   the drives' estimated gains below 1, a wind's re-plan the gantry's and
 *   the yaw's accelerations at the first reference's margin; warm from the
 *   rest of the flown reference, plan_set_guess_tail), every replan s, or
 *   (replan_wind) when the steady part of the swing observers' disturbance
 *   (b^ low-passed over TRACK3D_WIND_TIME without the low-pass's lag: 2 L b^
 *   - L L b^) has moved replan_wind from the one planned with, at least
 *   replan_gap apart; none within replan_stop of the reference's end.
 *   The observers and the wind offsets then take the disturbance less the
 *   planned one (its projection at the heading now); the tracking deviation
 *   is against the reference flown.
 *   replan_damping (0.1 in plan_3d.ini): the radial damping D_r estimated
 *   by a bank of TUNE_NDAMP swing observer pairs (r_x, r_y) over D_r x
 *   0.25..4, each predicted with its D_r on the observed swing and
 *   corrected by its own innovation (tune_damp_settle); when the settled
 *   estimate differs from the D_r the reference was planned with by more
 *   than replan_damping, the rest of the move is re-planned with it (the
 *   model's D_r scaled; D_alpha the model's), the observers taking the
 *   chosen candidate's states. The bank only watches: without a re-plan
 *   the flight is the same bits.
 * Camera stamps (camera_stamp, 1 in plan_3d.ini): the three cameras share
 *   one clock (fz_sense.t_x_s); a new sample of age d (tune_stamp_lag) is
 *   compared with what the observers say the camera saw then: the encoders'
 *   X_T, Y_T, theta_v and the reference's r_x, r_y, theta_s d ago (rings of
 *   TRACK3D_NHIST periods, tune_ring_at), the swing turned into the vehicle
 *   frame of then, against the observers' errors taken back along their
 *   rates (e - d e', as track.c's track_xs_delayed), the damping bank's
 *   candidates the same; a re-plan re-expresses the histories with the
 *   observers. Age 0 (a prompt camera): the undelayed innovation, the same
 *   bits.
 * Gain re-plan (replan_gain, 0.06 in plan_3d.ini): track.c's watch
 *   (tune_gain_fit_update, tune_gain_demand) on the trolley and the gantry
 *   along Y and X; a settled estimate more than replan_gain from the gain
 *   planned with, on a reference asking more of that drive than it gives,
 *   re-plans the rest at the true limits times the gains (the trolley's
 *   times replan_gain_margin), replan_gap apart.
 * Cable offset (replan_cable, 0.04 in plan_3d.ini): track.c's bank over cable offsets
 *   (tune_impl.h's TUNE_CABLE_*, tune_cable_settle, tune_cable_due), each candidate a pair of
 *   swing observers (r_x, r_y; cable_predict, cable_correct) predicted with the pendulum's w^2
 *   on the measured cable less its offset, corrected at the sample's age, the two directions'
 *   smoothed squared innovations summed; a settled estimate more than replan_cable from the
 *   offset corrected so far corrects the loop's cable (tune_cable_sense) and re-plans the rest
 *   from the corrected state, the trolley at TUNE_CABLE_MARGIN, replan_gap apart. The bank only
 *   watches: without a re-plan the flight is the same bits.
 * Isotropic damping (replan_damping_iso, a ratio; off in code): the damping re-plan scales D_r
 *   alone, but a damping that scales alike in every direction (the family's damping_x3: D_r, D_alpha
 *   and D_theta x3) leaves the moves that travel the gantry and yaw 34-282 mm off across the beam.
 *   After a damping re-plan two tests: a second bank of the damping's candidates with D_alpha scaled
 *   as their D_r, against the first's best; a second skew observer with D_theta times the D_r scale
 *   flown, against the skew observer; either leaving less than the ratio of its counterpart's
 *   smoothed squared innovations re-plans the rest with that damping scaled too (replan_gap apart,
 *   not within replan_stop; not once damp_bank_wind's watch has seen a wind). A plant whose D_alpha
 *   and D_theta are the model's does not fire it (3d, train and robust lists: the same bits).
 * Late re-plans (replan_end_late, a fraction; off in code, 0.02 in plan_3d.ini): a wind's or a
 *   damping's re-plan whose reference ends more than that fraction of the first reference's T
 *   after the first reference's end is refused, the reference flown kept (the gain's and the
 *   cable's re-plans never are: a weak drive or a cable read long needs the time); a wind's at
 *   drives' gains below 1 is first tried again at their nominal gains.
 * Wind offsets led (wind_offset_lead, s; off in code, 0.4 in plan_3d.ini): the observer's b^ lags a
 *   gust by its disturbance pole (0.5 rad/s against the family's 8 s gust: about 0.84 of the gust's
 *   static deflection left at the touch-down); in a swing channel whose reference flown was planned
 *   with a wind of at least replan_wind (> 0) along it, the wind offset takes b^ + lead (b^ - L b^) / 0.5 s
 *   (L: b^ low-passed over TRACK3D_LEAD_SMOOTH), its rate read from the low-pass's lag. A flight that
 *   never plans with such a wind is the same bits (the nominal and damping plants: b^ also swings
 *   with a damping error, which the lead would amplify: robust D_r x2 on bay3_yaw 21 -> 29 mm
 *   ungated).
 * The touch-down's lead (touchdown_lead, s, with touchdown_lead_late; off in code): track.c's, the
 *   hoist's reference creeping from T - lead (tune_td_lead; its feed-forward and the drive lag's
 *   look-ahead too) where tune_td_lead_on's gate lets it (a re-plan that has made the reference flown
 *   end late), so a spreader left above the container (a cable read long) is met at speed;
 *   touchdown_lead_calm (0/1, off in code): not where the reference flown was planned with a wind of
 *   at least replan_wind along either swing channel (its offset still closing at T).
 * The damping banks' start (damp_bank_start, 0/1; off in code, 1 in plan_3d.ini): the banks' candidates (the first bank,
 *   damp_bank_wind's, replan_damping_iso's) start from the first measured swing errors, as the
 *   observers do (track.c's track_first: the 2D banks always do); off, they start from 0 and an initial
 *   swing's transient fills their squared innovations for 10 s and more (mix_21, r_x -0.156 m under D_r
 *   x2.35: the first bank's best candidate right from 4.5 s, under 0.1 of the observer's sums only at
 *   14.3 s).
 * A damping above the plan under noise (damp_bank_high_ratio, a ratio; off in code, 0.4 in plan_3d.ini):
 *   damp_bank_low_ratio's looser settling of the first bank (tune_damp_settle_ratio, its own hold) taken
 *   where the estimate is at least TUNE_WIND_FAR (x1.8) the damping planned.
 * A damping re-plan at the nominal gains (replan_damping_nominal, 0/1; off in code, 1 in plan_3d.ini): a damping re-plan
 *   that replan_end_late refuses at the drives' estimated gains is tried again at their nominal gains
 *   (the true limits), as a wind's is (mix_21, a hoist 8 % weak: every damping re-plan refused so).
 * A damping re-plan's gantry margin (replan_damping_margin_gantry, a fraction; off in code): a damping
 *   re-plan at a damping estimated below the model's plans the gantry's X and Y at that fraction of their
 *   true limits (times their gains below 1), the yaw, the trolley and the hoist at theirs (off: every
 *   axis at its true limit).
 * The cable bank's looser ratio (cable_bank_ratio, off in code): tune_cable_settle's estimate taken where
 *   the best candidate leaves less than the key of the squared innovations at the offset corrected so far
 *   (not TUNE_CABLE_RATIO's 0.2, the 2D controller's).
 * A failed re-plan about the wind's equilibrium (replan_wind_eq_min, m/s^2; off in code): under an
 *   observed steady wind of at least the key, tried again with the force the reference flown was
 *   planned with and the start shifted by the rest of the observed one's offset (2D's retry), then
 *   without a force about the whole observed one's (replan3).
 * Not in 3D (rejected): damp_adapt, camera_delay, camera_delay_max,
 *   replan_deficit (track.c).
 * Plan margins: the reference is planned at plan_margin (trolley),
 *   plan_margin_hoist and plan_margin_gantry of the limits
 *   (tune_ref_plan_margin3), T_opt at the true limits.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tune_impl.h"

/* ------------------------------------------------------------------ */
/* The controller                                                      */
/* ------------------------------------------------------------------ */
#define TRACK3D_NDAMP TUNE_NDAMP
#define damp_scale tune_damp_scale

enum { CH_X, CH_Y, CH_TH, CH_N };       /* observed channels: r_x, r_y, theta_s */

typedef struct obs3 {
    double eh, edh, bh; /* error, its rate, the disturbance */
    double aff0;        /* the feed-forward acceleration (vehicle frame) the last period was commanded with */
} obs3;

/* A drive's lag (first order, tau) is found among candidates 0, 0.05, ... 0.3 s: for each, the
 * drive's mean acceleration over a period modelled from the commands (the flight core's lag,
 * fuzzy/flight.c), its gain by least squares against the encoder's, forgotten over gain_time;
 * the candidate taken is the one whose residual is TRACK3D_LAG_RATIO of the current one's. */
#define TRACK3D_NLAG 7
#define TRACK3D_LAG_RATIO 0.3
#define TRACK3D_LAG_UNEXPLAINED 1e-4
static double lag_tau(int j) { return 0.05 * (double)j; }

typedef struct lag3 {
    double s[TRACK3D_NLAG];      /* the modelled drive acceleration at the period's start, per candidate */
    double S[TRACK3D_NLAG][3];   /* sums a m, m m, a a (forgotten) */
    int j;                       /* the candidate taken */
} lag3;

#define TRACK3D_NHIST 32 /* camera_stamp's histories: 0 .. 31 periods (0.31 s at 0.01 s; track.c's) */

#define TRACK3D_NGAIN 3

#define TRACK3D_LEAD_SMOOTH 0.5 /* wind_offset_lead's low-pass, s */
typedef struct ctl3 {
    const tune_ref *ref;
    fz_engine *e, *ey;  /* trolley and hoist engine; gantry (X, Y) and yaw engine */
    const tune_fly_opts *o;
    int ni, map[TUNE_IN_N], jo[TUNE_OUT_N];
    int niy, mapy[TUNE_IN_N], joy[TUNE_OUT_N];
    double out[16];
    double k_x, k_y, k_th; /* scales: gantry X, Y and yaw limits over the trolley's */
    double g, Dr0, Da0;
    /* replan_damping_iso: D_alpha and D_theta tested for D_r's scale. A bank of the damping's
     * candidates with D_alpha scaled as D_r (abank, its smoothed innovations am and squares asse,
     * its estimate a_est as the first bank's); a second skew observer (obt) with D_theta times the
     * D_r scale flown, both skew observers' innovations smoothed and squared (tm, tsse: obt's; tm0,
     * tsse0: the skew observer's) */
    int iso;             /* replan_damping_iso > 0 */
    double Da_plan;      /* the swing observers' D_alpha (1/s): Da0 times ascale */
    double ascale, tscale; /* the reference flown was planned with D_alpha, D_theta times these */
    double Daj[TRACK3D_NDAMP], Da_model[TRACK3D_NDAMP]; /* the candidates' D_alpha: scaled as Dj, the model's */
    double abank[TRACK3D_NDAMP][2][3], asse[TRACK3D_NDAMP], am[TRACK3D_NDAMP][2];
    double a_est, a_ref, a_since;
    int a_jb;
    obs3 obt;
    double tm, tm0, tsse, tsse0, Dth0;
    crane_params par;    /* the model skew_lin linearises: the plan's, D_theta times tscale */
    double sw0[6];       /* the reference swing of the last period */
    double k1, k2, k3;
    obs3 ob[CH_N];
    lag3 lag[CRANE_NU];  /* the drives' lags */
    double gn[CRANE_NU], S[CRANE_NU][2];
    double v0[CRANE_NU], u0[CRANE_NU];
    double l0, w2th, Dth, Bth;
    double meas0[3];
    /* camera_stamp: the last TRACK3D_NHIST periods' X_T, Y_T, theta_v (encoders) and the
     * reference's r_x, r_y, theta_s (ring by k, tune_ring_at), re-expressed with the observers
     * about a re-planned reference */
    double hist[TRACK3D_NHIST][6];
    long k, k_sample;
    int first;
    /* re-planning (replan): the reference re-planned from the observed state (NULL: ref) */
    tune_ref *cur;
    double t0;           /* cur's time 0 in the flight's time, s */
    double b_plan[2];    /* the swing channels' disturbances (m/s^2, vehicle frame) cur was planned with */
    double f_plan[2];    /* that force over m_s, global (m/s^2): b_plan is its projection at the heading now */
    double next_replan;  /* s */
    double bf[2];        /* the steady part of the swing channels' disturbances: 2 bl - bl2 (TRACK3D_WIND_TIME) */
    double bl[2], bl2[2]; /* b^ low-passed, and that low-passed again (TRACK3D_WIND_TIME each) */
    double next_wind;    /* no re-plan on the disturbance before this time, s */
    int nreplan, nreplan_fail;
    /* replan_arrive (tune_arrive_set, track.c's): the hoist's profile after a damping re-plan */
    tune_arrive arr;
    /* replan_damping: the radial damping estimated by a bank of swing observers (r_x, r_y: e, e',
     * b^ each) over D_r scales (damp_scale), each predicted with its D_r on the observed swing and
     * corrected by its own innovation; their squared innovations forgotten over TRACK3D_DAMP_MEMORY */
    double dscale;       /* the reference flown was planned with D_r times this */
    double Dr_plan;      /* that D_r (the observers' model), 1/s */
    double dbank[TRACK3D_NDAMP][2][3];
    double Dj[TRACK3D_NDAMP]; /* the candidates' D_r, 1/s: Dr0 * damp_scale(j), once a flight */
    double dsse[TRACK3D_NDAMP], dsse_plan, dn; /* the candidates', the observers' (D_r_plan), samples */
    double dm[TRACK3D_NDAMP + 1][2]; /* their innovations (and the observers', last) smoothed over TUNE_DAMP_SMOOTH */
    double damp_est;     /* the estimated D_r scale (0: not settled) */
    int damp_jb;         /* its candidate */
    double damp_ref, damp_since; /* the estimate has stayed within TRACK3D_DAMP_SETTLE of damp_ref since
                                    damp_since, s (< 0: no estimate) */
    double damp_lref, damp_lsince; /* damp_bank_low_ratio's own hold (track.c's, tune_damp_settle_low) */
    double damp_href, damp_hsince; /* damp_bank_high_ratio's own hold */
    int damp_low;        /* the estimate is that looser ratio's */
    double next_damp;    /* no re-plan on the damping before this time, s */
    /* damp_bank_wind (track.c's, tune_impl.h): a second bank of the same candidates at
     * damp_bank_disturbance's pole from the start (wk1..wk3), its smoothed innovations and their
     * squares (the observers' sums dsse_plan, dn the first bank's), its estimate's watch (ww): the
     * damping re-plan takes its estimate once the steady wind estimated (|bf|) exceeded the key */
    double wbank[TRACK3D_NDAMP][2][3];
    double wsse[TRACK3D_NDAMP], wm[TRACK3D_NDAMP][2];
    double wk1, wk2, wk3;
    tune_wind_watch ww;
    double wl_ref, wl_since; /* damp_bank_wind_low: the second bank's looser settling's own hold (track.c's) */
    /* replan_gain: the watched drives' (gain_q) gain fits, the gains (<= 1) the reference flown was
     * planned with, no gain re-plan before gnext (s) */
    tune_gain_fit gfit[TRACK3D_NGAIN];
    double gplan[TRACK3D_NGAIN], gnext;
    /* replan_cable (track.c's, tune_impl.h's TUNE_CABLE_*): the cable offset corrected (the loop's
     * cable is the measured less loff, m) and a bank of swing observer pairs (r_x, r_y: e, e', b^
     * each) over offsets TUNE_CABLE_OFF(j), each predicted with its cable on the observed swing and
     * corrected by its own innovation, their smoothed squared innovations (both channels) forgotten
     * over TUNE_CABLE_MEMORY */
    double loff;
    double lr0, alr0;    /* the last period's reference cable (m) and hoist acceleration (m/s^2) */
    double cbank[TUNE_NCABLE][2][3];
    double csse[TUNE_NCABLE], cn;
    double cm[TUNE_NCABLE][2];
    tune_cable_watch cw;
    double ck1, ck2, ck3; /* the bank's observer gains (tune_cable_gains) */
    double bhs[2]; /* wind_offset_lead: the swing observers' b^ low-passed over TRACK3D_LEAD_SMOOTH */
} ctl3;

/* replan_gain's drives: the trolley, the gantry along Y and along X (not the hoist: track.c) */
static const int gain_q[TRACK3D_NGAIN] = {CRANE_X_T, CRANE_Y_V, CRANE_X_V};

/* the steady part of the swing channels' disturbances (replan_wind, and the force a re-plan
 * models): b^ low-passed over this time, s, about a swing period at the cables here (2 pi /
 * sqrt(g / l): 4-6 s), so that a damping error, whose b^ swings with the spreader, is not taken
 * for a wind; without the low-pass's lag (Brown's double smoothing: 2 L b^ - L L b^, L the
 * low-pass; exact on a ramp): b^ grows over the first 5-10 s of a wind (the observer's
 * convergence), and the single low-pass, 0.03 m/s^2 (20 %) short of the 1.5 kN wind at the last
 * re-plan (t = 11.6 s), left 4 of the 777 checks of README's command failing (7, 7, 4, 5, 5 with
 * this time 3, 3.5, 4, 4.5, 5 s), the double one 2 (5, 2, 2, 1, 3); with the planned force
 * global and a wind's re-plan at the gantry's margin (replan3) 1 (6, 1, 1, 2, 3) */
#define TRACK3D_WIND_TIME TUNE_WIND_TIME /* (tune_impl.h: the 2D loop's too) */

static fz_result ctl3_reset(void *self, const fz_task *task)
{
    (void)task;
    ctl3 *c = self;
    memset(c->ob, 0, sizeof c->ob);
    memset(c->lag, 0, sizeof c->lag);
    for (int i = 0; i < CRANE_NU; i++)
        c->gn[i] = 1.0;
    memset(c->S, 0, sizeof c->S);
    c->k = c->k_sample = 0;
    c->first = 1;
    tune_ref_free(c->cur);
    c->cur = NULL;
    c->t0 = c->b_plan[0] = c->b_plan[1] = 0.0;
    c->f_plan[0] = c->f_plan[1] = 0.0;
    c->next_replan = c->o->replan;
    c->bf[0] = c->bf[1] = 0.0;
    memset(c->bl, 0, sizeof c->bl);
    memset(c->bl2, 0, sizeof c->bl2);
    c->next_wind = 0.0;
    c->nreplan = c->nreplan_fail = 0;
    c->arr.ref = NULL;
    c->dscale = 1.0;
    c->Dr_plan = c->Dr0;
    c->Da_plan = c->Da0;
    c->ascale = 1.0;
    memset(&c->obt, 0, sizeof c->obt);
    c->tm = c->tm0 = c->tsse = c->tsse0 = 0.0;
    c->tscale = 1.0;
    c->par = c->ref->spec.params;
    memset(c->abank, 0, sizeof c->abank);
    memset(c->asse, 0, sizeof c->asse);
    memset(c->am, 0, sizeof c->am);
    c->a_est = c->a_ref = 0.0;
    c->a_since = -1.0;
    c->a_jb = 0;
    memset(c->dbank, 0, sizeof c->dbank);
    memset(c->dsse, 0, sizeof c->dsse);
    memset(c->dm, 0, sizeof c->dm);
    c->dsse_plan = c->dn = 0.0;
    c->damp_est = 0.0;
    c->damp_ref = 0.0;
    c->damp_since = -1.0;
    c->damp_lref = 0.0;
    c->damp_lsince = -1.0;
    c->damp_href = 0.0;
    c->damp_hsince = -1.0;
    c->damp_low = 0;
    c->next_damp = 0.0;
    memset(c->wbank, 0, sizeof c->wbank);
    memset(c->wsse, 0, sizeof c->wsse);
    memset(c->wm, 0, sizeof c->wm);
    c->wk1 = c->wk2 = c->wk3 = 0.0;
    tune_wind_watch_reset(&c->ww);
    c->wl_ref = 0.0;
    c->wl_since = -1.0;
    for (int i = 0; i < TRACK3D_NGAIN; i++) {
        tune_gain_fit_reset(&c->gfit[i]);
        c->gplan[i] = 1.0;
    }
    c->gnext = 0.0;
    c->loff = c->lr0 = c->alr0 = 0.0;
    memset(c->cbank, 0, sizeof c->cbank);
    memset(c->csse, 0, sizeof c->csse);
    memset(c->cm, 0, sizeof c->cm);
    c->cn = 0.0;
    tune_cable_watch_reset(&c->cw);
    c->bhs[0] = c->bhs[1] = 0.0;
    fz_engine_reset(c->e);
    if (c->ey != c->e)
        fz_engine_reset(c->ey);
    return FZ_OK;
}

/* the lag of drive i: its mean acceleration a over the last period, commanded u */
static void lag_update(ctl3 *c, int i, double a, double u, double Tc)
{
    const tune_fly_opts *o = c->o;
    lag3 *L = &c->lag[i];
    if (!(o->gain_time > 0.0))
        return;
    double f = exp(-Tc / o->gain_time), umin = 0.02 * c->ref->act.acc[i];
    int jb = 0;
    for (int j = 0; j < TRACK3D_NLAG; j++) {
        double tau = lag_tau(j), m = u, e = tau > 0.0 ? exp(-Tc / tau) : 0.0;
        if (tau > 0.0)
            m = u + (L->s[j] - u) * (tau / Tc) * (1.0 - e);
        L->s[j] = u + (L->s[j] - u) * e;
        double *S = L->S[j];
        S[0] = f * S[0] + a * m;
        S[1] = f * S[1] + m * m;
        S[2] = f * S[2] + a * a;
    }
    if (L->S[0][1] <= umin * umin / (1.0 - f))
        return;
    double res[TRACK3D_NLAG];
    for (int j = 0; j < TRACK3D_NLAG; j++) {
        const double *S = L->S[j];
        res[j] = S[1] > 0.0 ? fmax(S[2] - S[0] * S[0] / S[1], 0.0) : INFINITY;
        if (res[j] < res[jb]) jb = j;
    }
    /* the current candidate must leave TRACK3D_LAG_UNEXPLAINED of the acceleration's energy
     * unexplained (not rounding), the new one explain it clearly better */
    if (res[L->j] > TRACK3D_LAG_UNEXPLAINED * L->S[L->j][2] && res[jb] < TRACK3D_LAG_RATIO * res[L->j])
        L->j = jb;
    if (L->j > 0) {
        double g = L->S[L->j][0] / L->S[L->j][1];
        c->gn[i] = g < 0.7 ? 0.7 : g > 1.4 ? 1.4 : g;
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
    if (crane_rhs_jac(&c->par, x, u, f, J, Ju) == 0 && isfinite(J[row * CRANE_NX + CRANE_THETA_S])) {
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
    swing_damping(c->Dr_plan, c->Da_plan, c->sw0[0] + bx->eh, c->sw0[1] + by->eh, c->sw0[3] + bx->edh,
                  c->sw0[4] + by->edh, dh);
    swing_damping(c->Dr_plan, c->Da_plan, c->sw0[0], c->sw0[1], c->sw0[3], c->sw0[4], dr);
    bx->edh += Tc * (-w2 * bx->eh - (dh[0] - dr[0]) - (ax - bx->aff0) + (bx->bh - c->b_plan[0]));
    by->edh += Tc * (-w2 * by->eh - (dh[1] - dr[1]) - (ay - by->aff0) + (by->bh - c->b_plan[1]));
    bx->eh += Tc * bx->edh;
    by->eh += Tc * by->edh;
}

/* replan_damping's bank (dbank, or damp_bank_wind's wbank): each candidate's two swing observers
 * predicted as obs_predict_swing's, with its own D_r on the observed swing (the reference's swing
 * damped at D_r_plan) */
static void damp_predict(ctl3 *c, double bank[TRACK3D_NDAMP][2][3], const double *Da, double w2, double ax, double ay,
                         double Tc)
{
    double dr[2];
    swing_damping(c->Dr_plan, c->Da_plan, c->sw0[0], c->sw0[1], c->sw0[3], c->sw0[4], dr);
    for (int j = 0; j < TRACK3D_NDAMP; j++) {
        double *x = bank[j][0], *y = bank[j][1], dh[2];
        swing_damping(c->Dj[j], Da[j], c->sw0[0] + x[0], c->sw0[1] + y[0], c->sw0[3] + x[1],
                      c->sw0[4] + y[1], dh);
        x[1] += Tc * (-w2 * x[0] - (dh[0] - dr[0]) - (ax - c->ob[CH_X].aff0) + (x[2] - c->b_plan[0]));
        y[1] += Tc * (-w2 * y[0] - (dh[1] - dr[1]) - (ay - c->ob[CH_Y].aff0) + (y[2] - c->b_plan[1]));
        x[0] += Tc * x[1];
        y[0] += Tc * y[1];
    }
}

/* camera_stamp: an observer's error (e, e') taken back jT = the sample's age (s) along its rate,
 * against the current estimate as track.c's track_xs_delayed (0: e itself, the same bits) */
static double err_at(double e, double ed, double jT)
{
    return jT > 0.0 ? e - jT * ed : e;
}

/* camera_stamp: the measured errors em[CH_N] of a sample jf periods old (tune_stamp_lag): the
 * swing the camera saw, (x_s - X_T, y_s - Y_T) then in the vehicle frame then, and the skew, less
 * the reference's then (the histories, interpolated); returns the age, s (jf cut to the
 * histories) */
static double stamp_errors(ctl3 *c, const fz_sense *s, double jf, double em[CH_N])
{
    long i0, i1;
    double w = tune_ring_at(c->k, TRACK3D_NHIST, &jf, &i0, &i1), h[6];
    for (int q = 0; q < 6; q++)
        h[q] = (1.0 - w) * c->hist[i0][q] + w * c->hist[i1][q];
    double ct = cos(h[2]), st = sin(h[2]), dx = s->x_s - h[0], dy = s->y_s - h[1];
    em[CH_X] = dx * ct + dy * st - h[3];
    em[CH_Y] = -dx * st + dy * ct - h[4];
    em[CH_TH] = s->theta_s - h[5];
    return jf * s->period;
}

/* a new sample (the measured errors em[2] of the swing channels, the sample's age jT, s:
 * camera_stamp; innovations nu[2] of the observers, their n periods): the candidates' squared
 * smoothed innovations (TUNE_DAMP_SMOOTH), their corrections (obs_correct's gains), the estimate
 * (tune_damp_settle) */
/* one bank's candidates on the sample (bank, its smoothed innovations m and squares sse; the
 * observers' gains k1..k3 corrected n periods after the last; al the smoothing, f the forgetting) */
static void damp_bank_correct(double bank[TRACK3D_NDAMP][2][3], double m[][2], double sse[TRACK3D_NDAMP],
                              const double em[2], double jT, long n, double k1, double k2, double k3, double al,
                              double f)
{
    double g1 = 1.0 - pow(1.0 - k1, (double)n), gn = (double)n;
    if (g1 > 0.5) g1 = 0.5;
    for (int j = 0; j < TRACK3D_NDAMP; j++) {
        double s = 0.0;
        for (int ch = 0; ch < 2; ch++) {
            double *b = bank[j][ch], d = em[ch] - err_at(b[0], b[1], jT);
            m[j][ch] += al * (d - m[j][ch]);
            s += m[j][ch] * m[j][ch];
            b[0] += g1 * d;
            b[1] += gn * k2 * d;
            b[2] += gn * k3 * d;
        }
        sse[j] = f * sse[j] + s;
    }
}

static void damp_correct(ctl3 *c, const double em[2], double jT, const double nu[2], long n, double Tc, double t)
{
    double f = exp(-(double)n * Tc / TUNE_DAMP_MEMORY);
    double al = 1.0 - exp(-(double)n * Tc / TUNE_DAMP_SMOOTH);
    double *mp = c->dm[TRACK3D_NDAMP];
    mp[0] += al * (nu[0] - mp[0]);
    mp[1] += al * (nu[1] - mp[1]);
    c->dsse_plan = f * c->dsse_plan + mp[0] * mp[0] + mp[1] * mp[1];
    c->dn = f * c->dn + 1.0;
    damp_bank_correct(c->dbank, c->dm, c->dsse, em, jT, n, c->k1, c->k2, c->k3, al, f);
    /* damp_bank_low_ratio (2D's, README "A damping below the plan under noise"; 0, off: tune_damp_settle's) */
    const int jd = tune_argmin(c->dsse, TRACK3D_NDAMP);
    c->damp_est = tune_damp_settle_low(c->dsse, jd, c->dsse_plan, c->dn, t, &c->damp_ref, &c->damp_since, &c->damp_jb,
                                       c->o->damp_bank_low_ratio, c->dscale, &c->damp_lref, &c->damp_lsince,
                                       &c->damp_low);
    /* damp_bank_high_ratio: the same looser settling above the plan, taken at TUNE_WIND_FAR of it or more
     * (its own hold; mix_22, D_r x2.18 under 4.3 mm of noise at 10 Hz: its best candidate x2.378 from 1.5
     * s at 0.13-0.38 of the observer's sums) */
    if (c->o->damp_bank_high_ratio > 0.0 && !(c->damp_est > 0.0)) {
        int jh = c->damp_jb;
        double eh = tune_damp_settle_ratio(c->dsse, jd, c->dsse_plan, c->dn, t, &c->damp_href, &c->damp_hsince, &jh,
                                           c->o->damp_bank_high_ratio);
        if (eh > 0.0 && eh / c->dscale >= TUNE_WIND_FAR) {
            c->damp_est = eh;
            c->damp_jb = jh;
        }
    }
    if (c->iso) {
        damp_bank_correct(c->abank, c->am, c->asse, em, jT, n, c->k1, c->k2, c->k3, al, f);
        c->a_est = tune_damp_settle(c->asse, c->dsse_plan, c->dn, t, &c->a_ref, &c->a_since, &c->a_jb);
    }
    /* damp_bank_wind's second bank: its own pole, the observers' sums the first bank's; its settling with
     * the 2D wind keys (damp_bank_wind_ratio, _edge, _drive, _low; tune_impl.h
     * tune_wind_watch_settle_keys; all off: tune_wind_watch_settle's), damp_bank_wind_drive's gate on the
     * trolley's, the hoist's and the gantry's gains (gw) */
    if (tune_wind_bank(c->o)) {
        damp_bank_correct(c->wbank, c->wm, c->wsse, em, jT, n, c->wk1, c->wk2, c->wk3, al, f);
        const double gw[4] = {c->gn[CRANE_X_T], c->gn[CRANE_L], c->gn[CRANE_Y_V], c->gn[CRANE_X_V]};
        tune_wind_watch_settle_keys(&c->ww, c->o, c->wsse, tune_argmin(c->wsse, TRACK3D_NDAMP), c->dsse_plan, c->dn,
                                    t, c->dscale, gw, 4, &c->wl_ref, &c->wl_since);
    }
}

/* replan_cable's bank: each candidate's two swing observers predicted as obs_predict_swing's, the
 * pendulum's w_j^2 on the cable measured less its offset (at the hoist's measured acceleration al),
 * about the reference's (its cable and hoist acceleration, w_ref^2): e'' = -w_j^2 e - (D(r^) r^' -
 * D(r_ref) r_ref') - (w_j^2 - w_ref^2) r_ref - (a - a_ff) + b - b_plan, as track.c's (a hoist off
 * its reference is no offset) */
static void cable_predict(ctl3 *c, double al, double ax, double ay, double Tc)
{
    double dr[2], lm = c->l0 + c->loff, w2r = (c->g - c->alr0) / c->lr0;
    const double a[2] = {ax - c->ob[CH_X].aff0, ay - c->ob[CH_Y].aff0};
    swing_damping(c->Dr_plan, c->Da_plan, c->sw0[0], c->sw0[1], c->sw0[3], c->sw0[4], dr);
    for (int j = 0; j < TUNE_NCABLE; j++) {
        double *x = c->cbank[j][0], *y = c->cbank[j][1], dh[2], w2j = (c->g - al) / (lm - TUNE_CABLE_OFF(j));
        swing_damping(c->Dr_plan, c->Da_plan, c->sw0[0] + x[0], c->sw0[1] + y[0], c->sw0[3] + x[1], c->sw0[4] + y[1],
                      dh);
        for (int ch = 0; ch < 2; ch++) {
            double *b = c->cbank[j][ch];
            b[1] += Tc * (-w2j * b[0] - (dh[ch] - dr[ch]) - (w2j - w2r) * c->sw0[ch] - a[ch] + (b[2] - c->b_plan[ch]));
            b[0] += Tc * b[1];
        }
    }
}

/* replan_cable's bank on a new sample (the measured errors em[2] of the swing channels of age jT,
 * s; n periods after the last): the candidates' smoothed squared innovations, their corrections
 * (tune_cable_gains), the estimate (tune_cable_settle) */
static void cable_correct(ctl3 *c, const double em[2], double jT, long n, double Tc, double t)
{
    double f, as, g1, gn = (double)n;
    tune_cable_consts(n, Tc, c->ck1, &f, &as, &g1);
    c->cn = f * c->cn + 1.0;
    for (int j = 0; j < TUNE_NCABLE; j++) {
        double q = 0.0;
        for (int ch = 0; ch < 2; ch++) {
            double *b = c->cbank[j][ch], d = em[ch] - err_at(b[0], b[1], jT);
            c->cm[j][ch] += as * (d - c->cm[j][ch]);
            q += c->cm[j][ch] * c->cm[j][ch];
            b[0] += g1 * d;
            b[1] += gn * c->ck2 * d;
            b[2] += gn * c->ck3 * d;
        }
        c->csse[j] = f * c->csse[j] + q;
    }
    /* cable_bank_ratio: the estimate taken also where it leaves less than that of the squared innovations at
     * the offset corrected so far (not TUNE_CABLE_RATIO's 0.2 alone: mix_01, 6.1 mm of noise and a 0.15 s
     * trolley lag, had its best candidate at -0.05 m, the true -0.059, from 6 s on at 0.22-0.27 of them) */
    tune_cable_settle(&c->cw, c->csse, c->cn, c->loff, t,
                      c->o->cable_bank_ratio > 0.0 ? c->o->cable_bank_ratio : TUNE_CABLE_RATIO);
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

/* Re-plan the rest of the move from the sensed and observed state (track.c's tune_replan, as the 2D
 * controller's replan): the axes the move drives from the encoders (the others held at the plan's
 * start, at rest), the swing r_x, r_y and the skew with their rates from the observers (the
 * reference sw[6] at the time of the flown reference plus the observed errors), the observed steady
 * disturbances of the swing channels (low-passed, bf: vehicle frame) as a force on the spreader
 * (global; the observers' b^ itself, which a damping error swings, measured worse: 29 failures
 * against 27), the
 * drives' true limits (as in 2D; the reference's, at its plan margins, measured 27 against 26
 * failures with replan_wind = 0.02) times their estimated gains below 1, warm from the rest of
 * the flown reference, no retry (plan_spec retries 0: a failed re-plan keeps the reference). On success the observed errors are re-expressed about the new
 * reference; a failed re-plan keeps the reference flown so far. */
static int replan3(ctl3 *c, const fz_sense *s, const tune_ref *ref, double tr, const double sw[6], double dscale,
                   double as, double ts, int damp, double margin)
{
    const tune_ref *base = c->ref;
    const plan_spec *bs = &base->spec;
    double x0[CRANE_NX];
    memcpy(x0, bs->x0, sizeof x0);
    const double pos[CRANE_NU] = {s->x_v, s->y_v, s->theta_v, s->x_T, s->l};
    const double vel[CRANE_NU] = {s->v_x_v, s->v_y_v, s->v_theta_v, s->v_T, s->v_l};
    for (int q = 0; q < CRANE_NU; q++)
        if (plan_drives(bs, q)) {
            x0[q] = pos[q];
            x0[CRANE_RATE(q)] = vel[q];
        } else {
            x0[CRANE_RATE(q)] = 0.0;
        }
    static const int fq[CH_N] = {CRANE_R_X, CRANE_R_Y, CRANE_THETA_S};
    for (int ch = 0; ch < CH_N; ch++) {
        x0[fq[ch]] = sw[ch] + c->ob[ch].eh;
        x0[CRANE_RATE(fq[ch])] = sw[3 + ch] + c->ob[ch].edh;
    }
    /* the damping's re-plan: the single low-pass (its b^ swings with the damping error, which the
     * double smoothing passes twice as much of: D_r x2 5.51 mm against 2.93) */
    const double *bs_ = damp ? c->bl : c->bf;
    double bx = bs_[0], by = bs_[1], ct = cos(s->theta_v), st = sin(s->theta_v), m = bs->params.m_s;
    const double bo[2] = {bx, by}; /* (replan_wind_eq_min's retries: the observed) */
    double F[2] = {m * (bx * ct - by * st), m * (bx * st + by * ct)};
    tune_ref *nr = NULL;
    plan *p = NULL;
    /* a wind's re-plan: the gantry's and the yaw's accelerations at the first reference's margin
     * (plan_margin_gantry, as bs's limits), authority left to the feedback (at the true limits the
     * 1.5 kN wind along X re-planned bay4_row12 at 19.6 s with the gantry 39 mm behind, 2.8 s
     * longer: 73.6 mm across the beam at 1.13 T_opt; 8.2 mm at 1.025 so); the damping's at the
     * true limits (at the margin D_r x1.7 6.1 mm against 4.8, every damping flight ~1.024 T_opt);
     * the gain's (gain: replan_gain) at the true limits times the gains, the trolley's times
     * replan_gain_margin, as in 2D (a gantry 10% weak at the margin: bay4_row12 / bay3_yaw land
     * within 0.2 mm at 1.066 / 1.077 T_opt, at the true limits as well at 1.044 / 1.051); margin > 0
     * (the gain's: replan_gain_margin, the cable's: TUNE_CABLE_MARGIN) the gain's way */
    const int gain = margin > 0.0;
    double gq[CRANE_NU];
    for (int q = 0; q < CRANE_NU; q++) {
        gq[q] = c->gn[q];
        if (!damp && !gain && (q == CRANE_X_V || q == CRANE_Y_V || q == CRANE_THETA_V))
            gq[q] = fmin(gq[q], 1.0) * bs->limits.acc[q] / base->act.acc[q];
    }
    /* replan_damping_margin_gantry: a damping re-plan at a damping below the model's with the gantry's X and
     * Y at that fraction of their true limits (times their gains below 1), authority left to their feedback
     * (above the model's, ungated, the 777 set's wind_y_500N, whose wind settles the bank at x1.8 and more,
     * missed bay2_row6 by 85 mm at 0.9, 31 at 0.95, 248 at 0.97): at the true limits the
     * re-planned gantry and yaw used 0.94 of theirs to the end and the skew was left to a saturated yaw
     * (mix_11 on bay4_row12: 0.261 deg, -77.2 mm across the beam; at 0.9 0.155 deg, 22.2 mm) */
    if (damp && c->o->replan_damping_margin_gantry > 0.0 && dscale < 1.0) {
        gq[CRANE_X_V] = fmin(gq[CRANE_X_V], 1.0) * c->o->replan_damping_margin_gantry;
        gq[CRANE_Y_V] = fmin(gq[CRANE_Y_V], 1.0) * c->o->replan_damping_margin_gantry;
    }
    tune_ref b2;
    if (as != 1.0 || ts != 1.0) {
        b2 = *base;
        b2.spec.params.D_alpha = c->Da0 * as;
        b2.spec.params.D_theta = c->Dth0 * ts;
        base = &b2;
    }
    /* replan_wind_eq_min (README issue 17): a failed re-plan under an observed wind of at least the key
     * tried again about the wind's equilibrium (tune_wind_eq_shift in each swing channel whose drive
     * the move drives: the trolley along X, the gantry's y_v along Y, as the loop's offsets), first
     * with the force the reference
     * flown was planned with (2D's retry), then without a force about the whole observed one's (the
     * planner's end, r = 0 at rest, the equilibrium): the reference's planned disturbance b_plan that
     * one's */
    int rc = tune_replan(base, x0, F, gq, gain ? margin : 1.0, 0, NULL, ref, tr, 0, dscale, &nr, &p);
    const int weq = c->o->replan_wind_eq_min > 0.0 && hypot(bo[0], bo[1]) >= c->o->replan_wind_eq_min;
    for (int pass = 1; rc && weq && pass <= 2; pass++) {
        static const int pq[2] = {CRANE_X_T, CRANE_Y_V}, rq[2] = {CRANE_R_X, CRANE_R_Y};
        const double b0[2] = {pass == 1 ? c->b_plan[0] : 0.0, pass == 1 ? c->b_plan[1] : 0.0};
        double x1[CRANE_NX];
        memcpy(x1, x0, sizeof x1);
        for (int ch = 0; ch < 2; ch++)
            if (plan_drives(bs, pq[ch]))
                tune_wind_eq_shift(bo[ch] - b0[ch], c->g, s->l, s->v_l, &x1[pq[ch]], &x1[CRANE_RATE(pq[ch])],
                                   &x1[rq[ch]], &x1[CRANE_RATE(rq[ch])]);
        const double F1[2] = {pass == 1 ? m * c->f_plan[0] : 0.0, pass == 1 ? m * c->f_plan[1] : 0.0};
        rc = tune_replan(base, x1, F1, gq, gain ? margin : 1.0, 0, NULL, ref, tr, 0, dscale, &nr, &p);
        if (!rc) {
            memcpy(x0, x1, sizeof x1);
            F[0] = F1[0];
            F[1] = F1[1];
            bx = b0[0];
            by = b0[1];
        }
    }
    if (rc) {
        c->nreplan_fail++;
        return -1;
    }
    plan_free(p);
    /* replan_end_late: a wind's or damping's re-plan ending more than that fraction of the first
     * reference's T after its end is refused (the flight started at 0 on c->ref), the reference
     * flown kept: landing past 1.05 T_opt misses the time whatever it does to the landing
     * (combined_strong's damping re-plan at 18.8 s ended 3.5 s late on bay4_row12). A wind's, at
     * drives' gains below 1, is first tried again at their nominal gains (the gantry's and the
     * yaw's at the margin), a weak drive's lag then the feedback's: mix_18 (a hoist 9 % weak)
     * 5 -> 3 failed checks, mix_09 10 -> 8, combined_weak 11 -> 10 against refusing it outright */
    const double end_max = (1.0 + c->o->replan_end_late) * c->ref->T;
    if (c->o->replan_end_late > 0.0 && !gain && s->t + nr->T > end_max) {
        tune_ref_free(nr);
        nr = NULL;
        /* replan_damping_nominal: a damping's too (at the true limits, its own; mix_21, a hoist 8 % weak
         * under D_r x2.35, had every damping re-plan refused so) */
        const int dnom = damp && c->o->replan_damping_nominal > 0.0;
        int weak = 0;
        for (int q = 0; q < CRANE_NU; q++) {
            double g1 = !dnom && (q == CRANE_X_V || q == CRANE_Y_V || q == CRANE_THETA_V)
                            ? bs->limits.acc[q] / base->act.acc[q]
                            : 1.0;
            weak |= gq[q] != g1;
            gq[q] = g1;
        }
        if ((damp && !dnom) || !weak)
            return -1;
        if (tune_replan(base, x0, F, gq, 1.0, 0, NULL, ref, tr, 0, dscale, &nr, &p)) {
            c->nreplan_fail++;
            return -1;
        }
        plan_free(p);
        if (s->t + nr->T > end_max) {
            tune_ref_free(nr);
            return -1;
        }
    }
    double sw1[6];
    tune_ref_eval3(nr, 0.0, NULL, NULL, sw1, NULL);
    for (int ch = 0; ch < CH_N; ch++) {
        c->ob[ch].eh += sw[ch] - sw1[ch];
        c->ob[ch].edh += sw[3 + ch] - sw1[3 + ch];
    }
    /* camera_stamp: the reference's histories re-expressed with the observers (the spreader they
     * predict at each age, the reference's then plus the error taken back along its rate, kept) */
    for (int j = 0; j < TRACK3D_NHIST && c->o->camera_stamp > 0.0; j++) {
        double *h = c->hist[((c->k - j) % TRACK3D_NHIST + TRACK3D_NHIST) % TRACK3D_NHIST], jT = (double)j * s->period;
        for (int ch = 0; ch < CH_N; ch++)
            h[3 + ch] -= (sw[ch] - sw1[ch]) - jT * (sw[3 + ch] - sw1[3 + ch]);
    }
    for (int j = 0; j < TRACK3D_NDAMP && c->o->replan_damping > 0.0; j++)
        for (int ch = 0; ch < 2; ch++) {
            c->dbank[j][ch][0] += sw[ch] - sw1[ch];
            c->dbank[j][ch][1] += sw[3 + ch] - sw1[3 + ch];
        }
    for (int j = 0; j < TRACK3D_NDAMP && c->o->replan_damping > 0.0 && tune_wind_bank(c->o); j++)
        for (int ch = 0; ch < 2; ch++) {
            c->wbank[j][ch][0] += sw[ch] - sw1[ch];
            c->wbank[j][ch][1] += sw[3 + ch] - sw1[3 + ch];
        }
    for (int j = 0; j < TRACK3D_NDAMP && c->o->replan_damping > 0.0 && c->iso; j++)
        for (int ch = 0; ch < 2; ch++) {
            c->abank[j][ch][0] += sw[ch] - sw1[ch];
            c->abank[j][ch][1] += sw[3 + ch] - sw1[3 + ch];
        }
    for (int j = 0; j < TUNE_NCABLE && c->o->replan_cable > 0.0; j++)
        for (int ch = 0; ch < 2; ch++) {
            c->cbank[j][ch][0] += sw[ch] - sw1[ch];
            c->cbank[j][ch][1] += sw[3 + ch] - sw1[3 + ch];
        }
    c->dscale = dscale;
    c->Dr_plan = c->Dr0 * dscale;
    c->ascale = as;
    c->tscale = ts;
    c->par.D_theta = c->Dth0 * ts;
    c->obt.eh += sw[2] - sw1[2];
    c->obt.edh += sw[5] - sw1[5];
    c->Da_plan = c->Da0 * as;
    tune_ref_free(c->cur);
    c->cur = nr;
    c->t0 = s->t;
    c->b_plan[0] = bx;
    c->b_plan[1] = by;
    c->f_plan[0] = F[0] / m;
    c->f_plan[1] = F[1] / m;
    c->nreplan++;
    return 0;
}

/* replan_gain (track.c's track_gain_watch, on the trolley and the gantry): the period's encoder
 * accelerations am on the last commands into the drives' fits (forgotten by f); 1 when some
 * drive's fit has settled, its estimated gain (below 1) differs from the one planned with by more
 * than replan_gain, and it is stronger than planned or the rest of ref from tr asks more of it
 * than it gives (the moves the hoist bounds: no re-plan) */
static int gain_watch(ctl3 *c, const double am[CRANE_NU], double f, double t, const tune_ref *ref, double tr)
{
    int fire = 0;
    for (int i = 0; i < TRACK3D_NGAIN; i++) {
        int q = gain_q[i];
        double acc = c->ref->act.acc[q];
        if (!tune_gain_fit_update(&c->gfit[i], am[q], c->u0[q], acc, f, t))
            continue;
        double ge = c->gn[q] < 1.0 ? c->gn[q] : 1.0;
        if (fabs(ge - c->gplan[i]) > c->o->replan_gain &&
            (ge > c->gplan[i] || tune_gain_demand(ref, tr, q) > ge * acc))
            fire = 1;
    }
    return fire;
}

static fz_result ctl3_step(void *self, const fz_sense *s_in, double u[CRANE_NU], char *err, size_t errlen)
{
    ctl3 *c = self;
    const tune_fly_opts *o = c->o;
    /* replan_cable: the loop reads the cable corrected by the offset estimated (tune_cable_sense) */
    fz_sense sc;
    const fz_sense *s = tune_cable_sense(o, s_in, c->loff, &sc);
    const tune_ref *ref = c->cur ? c->cur : c->ref;
    double Tc = s->period, t = s->t, tr = t - c->t0;
    double qr[CRANE_NU], vr[CRANE_NU], vr1[CRANE_NU], sw[6];
    tune_ref_eval3(ref, tr, qr, vr, sw, NULL);
    tune_ref_eval3(ref, tr + Tc, NULL, vr1, NULL, NULL);
    double vel[CRANE_NU] = {s->v_x_v, s->v_y_v, s->v_theta_v, s->v_T, s->v_l};
    double ct = cos(s->theta_v), st = sin(s->theta_v);
    /* the measured swing in the vehicle frame, the skew */
    double dx = s->x_s - s->X_T, dy = s->y_s - s->Y_T;
    double rm[CH_N] = {dx * ct + dy * st, -dx * st + dy * ct, s->theta_s};
    if (c->cur) {
        /* the force re-planned with is global (a wind): in the vehicle frame at the heading now (held
         * at the heading of the re-plan, the yawing moves' planned force turned with the gantry and
         * b^ took the difference across the beam: the 1.5 kN wind along X 23.4 / 34.0 mm across the
         * beam on bay2_row6 / bay2_row10, 1.3 / 14.7 mm so) */
        c->b_plan[0] = c->f_plan[0] * ct + c->f_plan[1] * st;
        c->b_plan[1] = -c->f_plan[0] * st + c->f_plan[1] * ct;
    }
    skew_lin(c, s, sw);
    int was_first = c->first, gwatch = 0;
    /* the cable bank watches while a re-plan can still come (track.c's) */
    const int cbank_on = o->replan_cable > 0.0 && tr < ref->T - o->replan_stop;
    if (c->first) {
        tune_obs_gains(o, Tc, &c->k1, &c->k2, &c->k3);
        if (tune_wind_bank(o))
            tune_wind_bank_gains(o, Tc, &c->wk1, &c->wk2, &c->wk3);
        for (int ch = 0; ch < CH_N; ch++) {
            c->ob[ch].eh = rm[ch] - sw[ch];
            c->ob[ch].edh = c->ob[ch].bh = 0.0;
        }
        /* damp_bank_start: the damping banks' candidates from the first measured errors, as the
         * observers (track.c's track_first; off: from 0, an initial swing's transient in their sums) */
        for (int j = 0; j < TRACK3D_NDAMP && o->damp_bank_start > 0.0; j++)
            for (int ch = 0; ch < 2; ch++)
                c->dbank[j][ch][0] = c->wbank[j][ch][0] = c->abank[j][ch][0] = c->ob[ch].eh;
        if (o->replan_cable > 0.0) {
            tune_cable_gains(o, Tc, &c->ck1, &c->ck2, &c->ck3);
            for (int j = 0; j < TUNE_NCABLE; j++)
                for (int ch = 0; ch < 2; ch++)
                    c->cbank[j][ch][0] = c->ob[ch].eh;
        }
        c->meas0[0] = s->x_s;
        c->meas0[1] = s->y_s;
        c->meas0[2] = s->theta_s;
        for (int j = 0; j < TRACK3D_NHIST && o->camera_stamp > 0.0; j++) {
            const double h[6] = {s->X_T, s->Y_T, s->theta_v, sw[0], sw[1], sw[2]};
            memcpy(c->hist[j], h, sizeof h);
        }
        c->first = 0;
    } else {
        double am[CRANE_NU], gf = tune_gain_forget(o, Tc);
        for (int i = 0; i < CRANE_NU; i++) {
            am[i] = (vel[i] - c->v0[i]) / Tc;
            tune_gain_update(o, c->S[i], &c->gn[i], am[i], c->u0[i], c->ref->act.acc[i], gf);
            lag_update(c, i, am[i], c->u0[i], Tc);
        }
        if (o->replan_gain > 0.0)
            gwatch = gain_watch(c, am, gf, t, ref, tr);
        double w2 = (c->g - am[CRANE_L]) / c->l0;
        double ax = am[CRANE_X_T] + am[CRANE_X_V] * ct + am[CRANE_Y_V] * st;
        double ay = -am[CRANE_X_V] * st + am[CRANE_Y_V] * ct + s->x_T * am[CRANE_THETA_V];
        obs_predict_swing(c, w2, ax, ay, Tc);
        if (o->replan_damping > 0.0)
            damp_predict(c, c->dbank, c->Da_model, w2, ax, ay, Tc);
        if (o->replan_damping > 0.0 && c->iso)
            damp_predict(c, c->abank, c->Daj, w2, ax, ay, Tc);
        if (o->replan_damping > 0.0 && tune_wind_bank(o))
            damp_predict(c, c->wbank, c->Da_model, w2, ax, ay, Tc);
        if (cbank_on)
            cable_predict(c, am[CRANE_L], ax, ay, Tc);
        if (c->iso) {
            /* replan_damping_iso's skew observer: e'' = -w2 e - D e' - dD (theta_ref' + e') + B (a - a_ff)
             * + b, dD the D_theta it adds (the linearisation's damping is D_theta: crane_rhs_jac's
             * -d theta_s'' / d theta_s' = 0.0900 / 0.2700 at D_theta 0.09 / 0.27 over bay4_row12) */
            obs3 *b = &c->obt;
            double dD = (c->dscale / c->tscale - 1.0) * c->par.D_theta;
            b->edh += Tc * (-c->w2th * b->eh - c->Dth * b->edh - dD * (c->sw0[5] + b->edh) +
                            c->Bth * (am[CRANE_THETA_V] - c->ob[CH_TH].aff0) + b->bh);
            b->eh += Tc * b->edh;
        }
        obs_predict(c, CH_TH, c->w2th, c->Dth, c->Bth, am[CRANE_THETA_V], Tc);
        c->k++;
        if (o->camera_stamp > 0.0) {
            const double h[6] = {s->X_T, s->Y_T, s->theta_v, sw[0], sw[1], sw[2]};
            memcpy(c->hist[c->k % TRACK3D_NHIST], h, sizeof h);
        }
        if (s->x_s != c->meas0[0] || s->y_s != c->meas0[1] || s->theta_s != c->meas0[2]) {
            long n = c->k - c->k_sample;
            /* the measured errors: now's (rm - sw), or (camera_stamp) the sample's age's */
            double em[CH_N], jT = 0.0, jf = tune_stamp_lag(o, s, Tc, (double)(TRACK3D_NHIST - 1));
            if (jf > 0.0)
                jT = stamp_errors(c, s, jf, em);
            else
                for (int ch = 0; ch < CH_N; ch++)
                    em[ch] = rm[ch] - sw[ch];
            if (o->replan_damping > 0.0) {
                double nu[2] = {em[0] - err_at(c->ob[CH_X].eh, c->ob[CH_X].edh, jT),
                                em[1] - err_at(c->ob[CH_Y].eh, c->ob[CH_Y].edh, jT)};
                damp_correct(c, em, jT, nu, n, Tc, t);
            }
            if (cbank_on)
                cable_correct(c, em, jT, n, Tc, t);
            if (c->iso) {
                double nt = em[CH_TH] - err_at(c->obt.eh, c->obt.edh, jT),
                       n0 = em[CH_TH] - err_at(c->ob[CH_TH].eh, c->ob[CH_TH].edh, jT);
                double ft = exp(-(double)n * Tc / TUNE_DAMP_MEMORY), at = 1.0 - exp(-(double)n * Tc / TUNE_DAMP_SMOOTH);
                c->tm += at * (nt - c->tm);
                c->tm0 += at * (n0 - c->tm0);
                c->tsse = ft * c->tsse + c->tm * c->tm;
                c->tsse0 = ft * c->tsse0 + c->tm0 * c->tm0;
                double g1 = 1.0 - pow(1.0 - c->k1, (double)n), gn = (double)n;
                if (g1 > 0.5) g1 = 0.5;
                c->obt.eh += g1 * nt;
                c->obt.edh += gn * c->k2 * nt;
                c->obt.bh += gn * c->k3 * nt;
            }
            for (int ch = 0; ch < CH_N; ch++)
                obs_correct(c, ch, em[ch] - err_at(c->ob[ch].eh, c->ob[ch].edh, jT), n);
            c->meas0[0] = s->x_s;
            c->meas0[1] = s->y_s;
            c->meas0[2] = s->theta_s;
            c->k_sample = c->k;
        }
    }
    /* re-planning: the rest of the move from the observed state, every replan s or when the steady
     * disturbance has moved by replan_wind from the planned one */
    int due = 0;
    if (!was_first) {
        double f = Tc / TRACK3D_WIND_TIME;
        for (int ch = 0; ch < 2; ch++) {
            c->bf[ch] = tune_wind_smooth(&c->bl[ch], &c->bl2[ch], c->ob[ch].bh, f);
        }
        tune_wind_watch_see(&c->ww, o, hypot(c->bf[0], c->bf[1]));
        if (o->replan > 0.0 && t >= c->next_replan) {
            c->next_replan += o->replan;
            due = 1;
        }
        if (o->replan_wind > 0.0 && t >= c->next_wind &&
            hypot(c->bf[0] - c->b_plan[0], c->bf[1] - c->b_plan[1]) > o->replan_wind) {
            due = 1;
            c->next_wind = t + o->replan_gap;
        }
    }
    /* replan_gain: the rest at the drives' estimated gains, replan_gap apart */
    int gdue = 0;
    if (gwatch && t >= c->gnext) {
        c->gnext = t + o->replan_gap;
        if (!due) {
            due = 1;
            gdue = 1;
        }
    }
    double dscale = c->dscale;
    int ddue = 0;
    /* damp_bank_wind: the wind seen, the second bank's estimate (its candidate's state then the observers') */
    const int wb = tune_wind_watch_on(&c->ww, o);
    const double dest = wb ? c->ww.est : c->damp_est;
    if (!was_first && o->replan_damping > 0.0 && dest > 0.0 && t >= c->next_damp &&
        fabs(dest / dscale - 1.0) > o->replan_damping && tr < ref->T - o->replan_stop) {
        due = 1;
        dscale = dest;
        ddue = 1;
        c->next_damp = t + o->replan_gap;
    }
    /* replan_damping_iso: after a damping re-plan at the model's D_alpha (D_theta), the bank with
     * D_alpha scaled as D_r (the skew observer with D_theta times the D_r scale flown) leaves less than
     * replan_damping_iso of its counterpart's squared innovations: the rest re-planned with that damping
     * at the D_r scale flown too, the swing observers taking that bank's best candidate's states (the
     * skew observer the scaled one's). Before, at the first damping estimate, the two banks cannot be
     * told apart (0.7 s into bay2_row6 on D_r x3: the scaled bank wins on D_r x3 alone, whose D_alpha is
     * the model's); 5-7 s in, they are (2-8 times each other's). A later damping re-plan keeps each
     * scaled damping at the new scale. Not once damp_bank_wind's watch has seen a wind (wb: the damping
     * then the second bank's, which the first bank, at the observer's pole, does not share: mix_07 on
     * bay2_row6 13.7 mm against 6.3 with both keys) */
    double ascale = c->ascale;
    int adue = 0;
    if (!was_first && c->iso && !wb && !ddue && c->dscale != 1.0 && c->ascale == 1.0 && t >= c->next_damp &&
        tr < ref->T - o->replan_stop && c->dn > 0.0) {
        double ma = INFINITY, md = INFINITY;
        int ja = 0;
        for (int j = 0; j < TRACK3D_NDAMP; j++) {
            if (c->asse[j] < ma) {
                ma = c->asse[j];
                ja = j;
            }
            md = fmin(md, c->dsse[j]);
        }
        if (ma < o->replan_damping_iso * md) {
            due = 1;
            adue = 1;
            c->a_jb = ja;
            ascale = c->dscale;
            c->next_damp = t + o->replan_gap;
        }
    }
    if (ddue)
        ascale = c->ascale == 1.0 ? 1.0 : dscale;
    double tscale = c->tscale;
    int tdue = 0;
    if (!was_first && c->iso && !wb && !ddue && c->dscale != 1.0 && c->tscale == 1.0 && t >= c->next_damp &&
        tr < ref->T - o->replan_stop && c->tsse0 > 0.0 && c->tsse < o->replan_damping_iso * c->tsse0) {
        due = 1;
        tdue = 1;
        tscale = c->dscale;
        c->next_damp = t + o->replan_gap;
    }
    if (ddue)
        tscale = c->tscale == 1.0 ? 1.0 : dscale;
    /* replan_cable (track.c's track_cable_replan): the settled estimate differs from the offset
     * corrected so far by more than replan_cable: the loop's cable is the measured less the estimate
     * from now on and the rest re-planned from the corrected state at TUNE_CABLE_MARGIN of the
     * trolley's limit (with any other re-plan due now; a failed re-plan keeps the correction flown
     * so far) */
    double loff_old = c->loff;
    int cdue = 0;
    if (!was_first && tune_cable_due(&c->cw, o, c->loff, t) && tr < ref->T - o->replan_stop) {
        c->cw.next = t + o->replan_gap;
        c->loff = c->cw.est;
        c->l0 -= c->loff - loff_old;
        sc.l = s_in->l - c->loff;
        due = cdue = 1;
    }
    if (due) {
        double margin = cdue ? TUNE_CABLE_MARGIN : gdue && !ddue ? o->replan_gain_margin : 0.0;
        if (!(tr < ref->T - o->replan_stop &&
              replan3(c, s, ref, tr, sw, dscale, ascale, tscale, ddue || adue || tdue, margin) == 0)) {
            if (cdue) {
                c->l0 += c->loff - loff_old;
                c->loff = loff_old;
                sc.l = s_in->l - c->loff;
            }
        } else {
            for (int i = 0; i < TRACK3D_NGAIN; i++) /* (every re-plan is at the gains now: replan3) */
                c->gplan[i] = c->gn[gain_q[i]] < 1.0 ? c->gn[gain_q[i]] : 1.0;
            if (ddue || adue) {
                /* the swing observers become the chosen candidate's (its error, rate and disturbance
                 * explain the swing with the damping now planned: worst landing of the damping plants
                 * 4.65 mm against 11.45 keeping the observers' own, 6.16 taking all but b^), and the
                 * candidates' innovations start again against the new model */
                const double(*jb)[3] = wb ? c->wbank[c->ww.jb] : adue ? c->abank[c->a_jb] : c->dbank[c->damp_jb];
                for (int ch = 0; ch < 2; ch++) {
                    c->ob[ch].eh = jb[ch][0];
                    c->ob[ch].edh = jb[ch][1];
                    c->ob[ch].bh = jb[ch][2];
                    c->bhs[ch] = c->ob[ch].bh;
                }
                memset(c->dsse, 0, sizeof c->dsse);
                memset(c->dm, 0, sizeof c->dm);
                c->dsse_plan = c->dn = 0.0;
                c->damp_est = 0.0;
                c->damp_since = -1.0;
                c->damp_lsince = -1.0;
                c->damp_hsince = -1.0;
                c->damp_low = 0;
                memset(c->wsse, 0, sizeof c->wsse);
                memset(c->wm, 0, sizeof c->wm);
                tune_wind_watch_restart(&c->ww);
                c->wl_since = -1.0;
                memset(c->asse, 0, sizeof c->asse);
                memset(c->am, 0, sizeof c->am);
                c->a_est = 0.0;
                c->a_since = -1.0;
            }
            if (tdue)
                c->ob[CH_TH] = c->obt;
            if (ddue || adue || tdue) {
                c->obt = c->ob[CH_TH];
                c->tm = c->tm0 = c->tsse = c->tsse0 = 0.0;
            }
            ref = c->cur;
            tr = 0.0;
            tune_ref_eval3(ref, tr, qr, vr, sw, NULL);
            tune_ref_eval3(ref, tr + Tc, NULL, vr1, NULL, NULL);
            /* replan_arrive (track.c's): after a damping re-plan, the hoist arriving at the key's speed */
            if (ddue && o->replan_arrive > 0.0)
                tune_arrive_set(&c->arr, c->cur, c->gn[CRANE_L], o->replan_arrive, c->nreplan);
        }
    }
    /* touchdown_lead (track.c's): the hoist's reference creeping from T - lead where the gate lets it */
    /* (touchdown_lead_calm: not where the reference flown was planned with a wind of replan_wind) */
    const int tdl = tune_td_lead_on(o, c->t0, ref, c->ref) &&
                    !(o->touchdown_lead_calm > 0.0 && o->replan_wind > 0.0 &&
                      (fabs(c->b_plan[0]) >= o->replan_wind || fabs(c->b_plan[1]) >= o->replan_wind));
    if (tdl) {
        tune_td_lead(ref, o->touchdown_lead, tr, &qr[CRANE_L], &vr[CRANE_L]);
        tune_td_lead(ref, o->touchdown_lead, tr + Tc, NULL, &vr1[CRANE_L]);
    }
    const int arr = o->replan_arrive > 0.0 && tune_arrive_on(&c->arr, ref, c->nreplan);
    if (arr) {
        if (tr >= c->arr.ts)
            tune_arrive_eval(&c->arr, tr - c->arr.ts, &qr[CRANE_L], &vr[CRANE_L]);
        if (tr + Tc >= c->arr.ts)
            tune_arrive_eval(&c->arr, tr + Tc - c->arr.ts, NULL, &vr1[CRANE_L]);
    }
    /* the wind offsets of the two swing channels (track.c) along the planned cable */
    double lr = qr[CRANE_L], vlr = vr[CRANE_L], alr = (vr1[CRANE_L] - vr[CRANE_L]) / Tc;
    double eeq[2], veq[2], aeq[2];
    for (int ch = 0; ch < 2; ch++) {
        double bh = c->ob[ch].bh;
        if (o->wind_offset_lead > 0.0)
            c->bhs[ch] += (1.0 - exp(-Tc / TRACK3D_LEAD_SMOOTH)) * (bh - c->bhs[ch]);
        /* wind_offset_lead: in a channel whose reference flown was planned with a wind of at least
         * replan_wind along it, b^ led by the key's time (its rate from the low-pass's lag) */
        if (o->wind_offset_lead > 0.0 && o->replan_wind > 0.0 && fabs(c->b_plan[ch]) >= o->replan_wind)
            bh += o->wind_offset_lead * (bh - c->bhs[ch]) / TRACK3D_LEAD_SMOOTH;
        double beq = (bh - c->b_plan[ch]) / c->g;
        if (beq > 0.1) beq = 0.1;
        if (beq < -0.1) beq = -0.1;
        eeq[ch] = beq * lr;
        veq[ch] = beq * vlr;
        aeq[ch] = beq * alr;
    }
    double aff[CRANE_NU];
    for (int i = 0; i < CRANE_NU; i++)
        aff[i] = (vr1[i] - vr[i]) / Tc;
    /* a drive's lag: the plan's acceleration commanded the lag earlier (dlag: the command's
     * feed-forward less the plan's; the observers take the plan's) */
    double dlag[CRANE_NU] = {0};
    for (int i = 0; i < CRANE_NU; i++)
        if (c->lag[i].j > 0) {
            double va[CRANE_NU], vb[CRANE_NU], tl = lag_tau(c->lag[i].j);
            tune_ref_eval3(ref, tr + tl, NULL, va, NULL, NULL);
            tune_ref_eval3(ref, tr + tl + Tc, NULL, vb, NULL, NULL);
            if (tdl && i == CRANE_L) {
                tune_td_lead(ref, o->touchdown_lead, tr + tl, NULL, &va[CRANE_L]);
                tune_td_lead(ref, o->touchdown_lead, tr + tl + Tc, NULL, &vb[CRANE_L]);
            }
            if (arr && i == CRANE_L) {
                if (tr + tl >= c->arr.ts)
                    tune_arrive_eval(&c->arr, tr + tl - c->arr.ts, NULL, &va[CRANE_L]);
                if (tr + tl + Tc >= c->arr.ts)
                    tune_arrive_eval(&c->arr, tr + tl + Tc - c->arr.ts, NULL, &vb[CRANE_L]);
            }
            dlag[i] = (vb[i] - va[i]) / Tc - aff[i];
        }
    fz_result fr;
    /* trolley and hoist: track.c's law */
    const obs3 *bx = &c->ob[CH_X], *by = &c->ob[CH_Y], *bt = &c->ob[CH_TH];
    double vin[TUNE_IN_N] = {qr[CRANE_X_T] - eeq[0] - s->x_T, vr[CRANE_X_T] - veq[0] - s->v_T, bx->eh - eeq[0],
                             bx->edh - veq[0], lr - s->l, vlr - s->v_l};
    if ((fr = infer(c->e, c->ni, c->map, vin, c->out, t, err, errlen)) != FZ_OK)
        return fr;
    double ffT = aff[CRANE_X_T] - aeq[0];
    u[CRANE_X_T] =
        (ffT + dlag[CRANE_X_T] + c->out[c->jo[TUNE_OUT_DT]] + c->out[c->jo[TUNE_OUT_DS]]) / c->gn[CRANE_X_T];
    u[CRANE_L] = tune_hoist_law(ref, o, aff[CRANE_L] + dlag[CRANE_L], c->out[c->jo[TUNE_OUT_DL]], c->gn[CRANE_L], s->l,
                                s->v_l, Tc);
    /* gantry Y: the same rule base on r_y, scaled by k_y */
    double ky = c->k_y;
    double vy[TUNE_IN_N] = {(qr[CRANE_Y_V] - eeq[1] - s->y_v) / ky, (vr[CRANE_Y_V] - veq[1] - s->v_y_v) / ky,
                            (by->eh - eeq[1]) / ky, (by->edh - veq[1]) / ky, 0.0, 0.0};
    if ((fr = infer(c->ey, c->niy, c->mapy, vy, c->out, t, err, errlen)) != FZ_OK)
        return fr;
    double ffY = aff[CRANE_Y_V] - aeq[1];
    u[CRANE_Y_V] = (ffY + dlag[CRANE_Y_V] + ky * (c->out[c->joy[TUNE_OUT_DT]] + c->out[c->joy[TUNE_OUT_DS]])) /
                   c->gn[CRANE_Y_V];
    /* gantry X: position tracking */
    double kx = c->k_x;
    double vx[TUNE_IN_N] = {(qr[CRANE_X_V] - s->x_v) / kx, (vr[CRANE_X_V] - s->v_x_v) / kx, 0.0, 0.0, 0.0, 0.0};
    if ((fr = infer(c->ey, c->niy, c->mapy, vx, c->out, t, err, errlen)) != FZ_OK)
        return fr;
    u[CRANE_X_V] = (aff[CRANE_X_V] + dlag[CRANE_X_V] + kx * c->out[c->joy[TUNE_OUT_DT]]) / c->gn[CRANE_X_V];
    /* yaw: the skew as a swing, s = theta_s / (-B) */
    double kt = c->k_th, sb = -1.0 / c->Bth;
    double vt[TUNE_IN_N] = {(qr[CRANE_THETA_V] - s->theta_v) / kt, (vr[CRANE_THETA_V] - s->v_theta_v) / kt,
                            sb * bt->eh / kt, sb * bt->edh / kt, 0.0, 0.0};
    if ((fr = infer(c->ey, c->niy, c->mapy, vt, c->out, t, err, errlen)) != FZ_OK)
        return fr;
    u[CRANE_THETA_V] = (aff[CRANE_THETA_V] + dlag[CRANE_THETA_V] +
                        kt * (c->out[c->joy[TUNE_OUT_DT]] + c->out[c->joy[TUNE_OUT_DS]])) /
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
    c->lr0 = lr;
    c->alr0 = alr;
    memcpy(c->sw0, sw, sizeof c->sw0);
    return FZ_OK;
}

/* the planned spreader: the reference flown (re-planned: the latest, from its start) */
static void ctl3_reference(void *self, double t, double p[3])
{
    ctl3 *c = self;
    const tune_ref *ref = c->cur ? c->cur : c->ref;
    const double tr = t - c->t0;
    if (c->o->replan_arrive > 0.0 && tune_arrive_on(&c->arr, ref, c->nreplan) && tr >= c->arr.ts && tr < ref->T) {
        /* (replan_arrive: the planned spreader on the hoist's profile flown) */
        double q[CRANE_NU], v[CRANE_NU], sw[TUNE_SW_N];
        tune_ref_eval3(ref, tr, q, v, sw, NULL);
        tune_arrive_eval(&c->arr, tr - c->arr.ts, &q[CRANE_L], &v[CRANE_L]);
        tune_ref_spreader3(ref, q, v, sw, p);
        return;
    }
    tune_ref_eval3(ref, tr, NULL, NULL, NULL, p);
}

tune_result tune_fly3d(const tune_ref *ref, fz_engine *e, fz_engine *e_gantry, const fz_plant *pl,
                       const tune_fly_opts *o, fz_fly_sample_fn fn, void *user, tune_fly_result *res, char *err,
                       size_t errlen)
{
    memset(res, 0, sizeof *res);
    tune_fly_opts od;
    if (!o) {
        tune_fly_opts_default(&od);
        o = &od;
    }
    if (o->damp_adapt > 0.0 || o->camera_delay > 0.0 || o->camera_delay_max > 0.0 || o->replan_deficit > 0.0) {
        snprintf(err, errlen, "the 3D tracking controller has no damp_adapt, camera_delay, camera_delay_max "
                              "or replan_deficit (give 0)");
        return TUNE_ERR_INPUT;
    }
    if (o->drive_lag_max > 0.0) {
        snprintf(err, errlen, "the 3D tracking controller has no drive_lag_max (2D only: give 0)");
        return TUNE_ERR_INPUT;
    }
    if (o->replan_behind > 0.0) {
        snprintf(err, errlen, "the 3D tracking controller has no replan_behind (2D only: give 0)");
        return TUNE_ERR_INPUT;
    }
    ctl3 c;
    memset(&c, 0, sizeof c);
    c.ref = ref;
    c.e = e;
    c.ey = e_gantry ? e_gantry : e;
    c.o = o;
    if (tune_map_engine(c.e, &c.ni, c.map, c.jo, err, errlen) ||
        tune_map_engine(c.ey, &c.niy, c.mapy, c.joy, err, errlen))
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
    for (int j = 0; j < TRACK3D_NDAMP; j++)
        c.Dj[j] = c.Dr0 * damp_scale(j);
    c.Da0 = sp->params.D_alpha;
    c.Dth0 = sp->params.D_theta;
    c.iso = o->replan_damping_iso > 0.0;
    for (int j = 0; j < TRACK3D_NDAMP; j++) {
        c.Daj[j] = c.Da0 * damp_scale(j);
        c.Da_model[j] = c.Da0;
    }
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
    tune_ref_free(c.cur);
    res->T_opt = ref->T_true;
    return tune_of_flight(fr);
}

tune_result tune_fly_move3d(const tune_setup *s, double d0, fz_engine *e, const fz_plant *pl, fz_fly_sample_fn fn,
                            void *user, tune_fly_result *res, double *plan_s, char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    plan_spec spec = s->spec;
    if (!isnan(d0))
        plan_spec_set_move(&spec, spec.target, d0, spec.x0[CRANE_L], spec.l1);
    double t0 = rtg_now_s();
    tune_ref *ref = NULL;
    tune_result q =
        tune_ref_plan_margin3(&spec, s->plan_margin, s->plan_margin_hoist, s->plan_margin_gantry, &ref, err, errlen);
    if (plan_s)
        *plan_s = rtg_now_s() - t0;
    if (q == TUNE_OK)
        q = tune_fly3d(ref, e, NULL, pl ? pl : &s->plant, &s->fly, fn, user, res, err, errlen);
    tune_ref_free(ref);
    return q;
}
