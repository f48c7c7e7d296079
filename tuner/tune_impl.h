/* tune_impl.h: private structures of tuner/ (not installed). */
#ifndef RTG_TUNE_IMPL_H
#define RTG_TUNE_IMPL_H

#include "tune.h"

/* Hoist creep after the plan's T (track.c): the plan ends at rest exactly on
 * the container top, a tangency the closed loop may just miss; the hoist
 * reference therefore goes on lowering at TUNE_CREEP_SPEED, reached at
 * TUNE_CREEP_ACC, until touch-down. */
#define TUNE_CREEP_SPEED 0.15 /* m/s */
#define TUNE_CREEP_ACC 0.1    /* m/s^2 */

/* plan_create and plan_solve of s (track.c): TUNE_OK with *out the solved plan (the caller frees
 * it), else the failure (TUNE_ERR_NOMEM, _INPUT, _PLAN) with the plan's error in err, *out NULL */
tune_result tune_solve_plan(const plan_spec *s, plan **out, char *err, size_t errlen);

/* A reference (track.c), 2D or 3D: the plan's piecewise-constant
 * accelerations of the five motored axes in closed form, the swing in both
 * directions and the skew sampled densely. */
enum { TUNE_SW_RX, TUNE_SW_RY, TUNE_SW_TH, TUNE_SW_N = 6 }; /* sw: r_x, r_y, theta_s, then their rates */
struct tune_ref {
    plan_spec spec;     /* the plan's problem: crane, limits (the reference's, maybe reduced by a
                           plan margin), start state, target */
    crane_limits act;   /* the actuators' true limits: the loop saturates to these */
    double T_true;      /* time-optimal T at the true limits, s (NaN: not planned) */
    double T;           /* plan's final time, s */
    double d0;          /* trolley start - target, m */
    int nseg;           /* segments of equal duration tau */
    double tau;
    double *a;          /* [nseg * CRANE_NU] accelerations of the motored axes */
    double *q, *v;      /* [(nseg + 1) * CRANE_NU] their positions and rates at the segment starts (closed form) */
    int ns;             /* dense samples of the swing and the skew */
    double *ts;         /* [ns] times (increasing) */
    double *sw;         /* [ns * TUNE_SW_N] r_x, r_y, theta_s, r_x', r_y', theta_s' */
    double xs_T, zs_T;  /* planned spreader at T (held afterwards), global: the planar reference's */
    double ps_T[3];     /* the same, the 3D reference's (every state of the plan) */
    int have_end;       /* xs_T, zs_T, ps_T known */
    double target_y, target_theta; /* the landing's Y and heading (3D) */
    struct tune_protos *protos; /* the 2D re-plans' warm starts from this reference (tune_replan's proto) */
};

/* The hoist's law, both controllers' (track.c): the plan's acceleration
 * affl and the fuzzy correction dl over the drive's estimated gain gn,
 * limited by the touch-down braking curve (tune_fly_opts touchdown_speed,
 * touchdown_margin) at the sensed cable l and its rate v_l. */
double tune_hoist_law(const tune_ref *ref, const tune_fly_opts *o, double affl, double dl, double gn, double l,
                      double v_l, double Tc);
/* touchdown_lead, both controllers' (track.c): the hoist's reference (l, its rate; either may be
 * NULL) at tr of r from T - lead on, creeping at TUNE_CREEP_ACC up to TUNE_CREEP_SPEED from the
 * planned state at T - lead where the plan still lowers there; tune_td_lead_on: whether it applies
 * (touchdown_lead > 0 and touchdown_lead_late's gate: the reference flown, ref from the flight's
 * t0 on, ending more than that ratio of the first reference's T after first's end; 0: always). */
void tune_td_lead(const tune_ref *r, double lead, double tr, double *l, double *vl);
/* replan_wind_eq, both controllers' (track.c): a re-plan's start about the wind's equilibrium: the
 * drive's position q and rate vq shifted by the rest of the wind's offset e_eq = db l / g (db the
 * observed disturbance less the one planned with, clamped to the feedback's 0.1 rad) and its rate
 * db l' / g, the swing r, vr by -e_eq (the loop's errors the same before and after) */
void tune_wind_eq_shift(double db, double g, double l, double v_l, double *q, double *vq, double *r, double *vr);
int tune_td_lead_on(const tune_fly_opts *o, double t0, const tune_ref *ref, const tune_ref *first);
/* replan_arrive, both controllers' (track.c): after a damping re-plan, the hoist's reference over the
 * last TUNE_ARRIVE_WINDOW s of that re-plan's reference r (all of it where shorter) a profile from the
 * planned state there (l0, v0) to r's landing at its end T reached at the key's speed va instead of at
 * rest: to vm at the hoist's limit a (times its estimated gain gn below 1), at vm, to va at a in the
 * last t3 s, on at va after T. tune_arrive_set: the profile for r (nrep: the controller's re-plan
 * count then; none fits: ref NULL, r's own hoist kept); tune_arrive_on: it applies to ref, no re-plan
 * since (nrep: the count now; a later re-plan's reference may reuse the address); tune_arrive_eval:
 * the profile's cable and rate (either may be NULL) at tr from ts (the profile's start in r's time). */
#define TUNE_ARRIVE_WINDOW 3.0
typedef struct tune_arrive {
    const tune_ref *ref;
    int nrep;
    double l0, v0, vm, va, a, t1, t3, T, ts;
} tune_arrive;
void tune_arrive_set(tune_arrive *arr, const tune_ref *r, double gn, double va, int nrep);
void tune_arrive_eval(const tune_arrive *arr, double tr, double *l, double *vl);
static inline int tune_arrive_on(const tune_arrive *arr, const tune_ref *ref, int nrep)
{
    return arr->ref && arr->ref == ref && arr->nrep == nrep;
}
/* The planned spreader (global) of r's state q, v (the motored axes), sw (tune_ref_eval3's) */
void tune_ref_spreader3(const tune_ref *r, const double q[CRANE_NU], const double v[CRANE_NU],
                        const double sw[TUNE_SW_N], double ps[3]);
/* A drive's gain estimate (track.c): least squares of the actual
 * acceleration a on the command u, forgotten over o->gain_time; S[2] the
 * sums, *gn the estimate (clamped to [0.7, 1.4]), acc the drive's limit, f the
 * forgetting factor of one period, tune_gain_forget(o, Tc) (the same for
 * every drive and period: computed once). */
double tune_gain_forget(const tune_fly_opts *o, double Tc);
void tune_gain_update(const tune_fly_opts *o, double S[2], double *gn, double a, double u, double acc, double f);
/* replan_gain's watch of a drive's gain (track.c, track3d.c): least squares of the encoder
 * acceleration a on the command u, forgotten by f a period (tune_gain_forget); S the sums a a,
 * a u, u u. tune_gain_fit_update adds a period (t, s; acc the drive's limit: below 0.02 of it
 * over the memory the drive is not excited, no estimate) and returns 1 when the fit's gain has
 * stayed within TUNE_GAIN_SETTLE (relative) of one value (ref, since since; < 0: none) for
 * TUNE_GAIN_HOLD s while explaining all but TUNE_GAIN_FIT of the acceleration's square (a lag
 * fits no gain). tune_gain_demand: the largest acceleration of motored axis q that ref asks for
 * from its time tr on, m/s^2. */
#define TUNE_GAIN_SETTLE 0.005
#define TUNE_GAIN_HOLD 0.5
#define TUNE_GAIN_FIT 1e-3
typedef struct tune_gain_fit {
    double S[3];
    double ref, since;
} tune_gain_fit;
void tune_gain_fit_reset(tune_gain_fit *g);
int tune_gain_fit_update(tune_gain_fit *g, double a, double u, double acc, double f, double t);
double tune_gain_demand(const tune_ref *ref, double tr, int q);
/* The observer's gains (track.c: the poles obs_bandwidth, obs_disturbance) at period Tc. */
void tune_obs_gains(const tune_fly_opts *o, double Tc, double *k1, double *k2, double *k3);
/* A tracking engine's inputs by name (map[ni]: TUNE_IN_*) and outputs (jo[TUNE_OUT_N]); -1 (why in err)
 * when e is not a tracking controller. */
int tune_map_engine(fz_engine *e, int *ni, int *map, int *jo, char *err, size_t errlen);
/* Re-plan the rest of base's move in closed loop (track.c; the 2D and the 3D
 * controller's): from the state x0 (every coordinate and rate: the
 * encoders' and the observers'), the steady force F_s (global X, Y, N: the
 * observed wind) in the model, base's true limits (act) with each drive's
 * acceleration limit times its estimated gain gn[q] where that is below 1
 * and the trolley's times margin, retries the spec's retries (plan_spec);
 * warm from the rest of tail_of's controls
 * from its time tail (plan_set_guess_tail), else from the plan last
 * (plan_set_guess), else cold. 0 and *nr (its act and T_true base's), *p
 * (the plan, a later warm start) on success; -1, nothing allocated, else.
 * D_r_scale: the model's radial swing damping D_r times this (1: base's; the 3D controller's
 * replan_damping). */
int tune_replan(const tune_ref *base, const double x0[CRANE_NX], const double F_s[2],
                const double gn[CRANE_NU], double margin, int retries, const plan *last, const tune_ref *tail_of,
                double tail, int proto, double D_r_scale, tune_ref **nr, plan **p);
/* tune_replan's proto (the 2D controller's first re-plan of a flight, from the reference it
 * was given): the warm start is not the rest of tail_of's controls but the prototype, the
 * re-plan of the same rest from tail_of's own state at tail (the reference's x_T, l, r_x and
 * rates; the other coordinates base's start), without a force, at base's true limits (the
 * trolley's times margin) times the gains gn below 1 and D_r times D_r_scale, these rounded to
 * TUNE_PROTO_DSCALE (relative, a step of the logarithm), itself
 * warm from the rest of tail_of's controls: a solved plan of the same layout, so its
 * multipliers start the interior point too (plan_set_guess; a flight's state is within
 * millimetres of its reference's when the damping is found: 3-4 iterations instead of 13-40).
 * The prototype is a function of (tail_of, tail, margin, the rounded scale) alone, kept in
 * tail_of (at most TUNE_PROTO_MAX, thread safe: the tuner's flights of one reference share
 * it; when they are all taken, solved and not kept), so a flight re-plans the same bits whether
 * it was kept or solved again: the tuner's evaluations on one reference re-plan at the same
 * time with the same rounded estimate and solve it once. A prototype that failed is kept as
 * failed (the tail's warm start then). */
#define TUNE_PROTO_MAX 64
#define TUNE_PROTO_DSCALE 0.01
/* replan_damping_grid's re-plan: the prototype of tail_of at tail from its state plus the
 * measured one's deviation from it (meas: x_T, x_T', l, l', r_x, r_x') rounded to grid (m, m/s;
 * 0: none, the reference's state), at the limits times the gains gn below 1, D_r times
 * D_r_scale (both rounded as above), and its reference: kept in tail_of with the prototype
 * (*kept 1: not the caller's to free; 0: all TUNE_PROTO_MAX taken, the caller's), NULL when the
 * prototype failed; *dq the rounded D_r scale it was planned with. */
tune_ref *tune_replan_proto(const tune_ref *base, const tune_ref *tail_of, double tail, double margin, int retries,
                            double D_r_scale, const double gn[CRANE_NU], double grid, const double meas[6],
                            double *dq, int *kept);
/* replan_damping's bank of swing observers (track.c, track3d.c): TUNE_NDAMP candidates, D_r
 * times tune_damp_scale(j) = 2^((j - 8) / 4), 0.25 .. 4, their squared innovations forgotten
 * over TUNE_DAMP_MEMORY s. tune_damp_settle: the estimate (a D_r scale; 0: none) from the
 * candidates' squared innovations sse, the observers' own sse_plan (the reference's D_r) over
 * dn samples at time t: the best candidate refined by a parabola through its neighbours' (log
 * D_r), taken when it is interior to the bank, leaves less than TUNE_DAMP_RATIO of sse_plan
 * after TUNE_DAMP_SAMPLES samples, and has stayed within TUNE_DAMP_SETTLE of one value (*ref,
 * since *since; < 0: none) for TUNE_DAMP_HOLD s; *jb its candidate.
 * (The damping plants' right candidate leaves 1e-4 of sse_plan, a wind's onset, which the
 * candidates' slow disturbance states take up over seconds, 0.14-0.2 with a wrong damping: at
 * a ratio of 0.5 the 3D 500 N wind across the beam re-planned bay2_row6 with D_r x2.2 and
 * missed by 45 mm against 20; at 0.1, 0.03, 0.01 no wind plant re-plans.)
 * The innovations squared are first smoothed (exponentially, over TUNE_DAMP_SMOOTH s): camera
 * noise, white, then weighs Tc / (2 TUNE_DAMP_SMOOTH) of its variance, a damping's error, at the
 * swing's frequency, nearly all of its; unsmoothed, 2.5 and 5 mm of noise left the right
 * candidate 0.7-0.9 of sse_plan and D_r x2 missed on 6 of 8 3D moves (162 mm), smoothed over 1 s
 * on none (24 mm), over 0.3 s a D_r x2 flight re-planned wrong (26 mm). */
#define TUNE_NDAMP 17
#define TUNE_DAMP_MEMORY 3.0
#define TUNE_DAMP_RATIO 0.1
#define TUNE_DAMP_SAMPLES 20.0
#define TUNE_DAMP_SETTLE 0.05
#define TUNE_DAMP_HOLD 0.5
#define TUNE_DAMP_SMOOTH 1.0
double tune_damp_scale(int j);
/* damp_bank_rate's gains (track.c): the bank's four-state observer (e, e', b, b') corrected
 * after a sample n periods of Tc after the last, its poles exp(-w_a n Tc) twice and exp(-w_b n Tc)
 * twice */
void tune_bank_rate_gains(double Tc, long n, double w_a, double w_b, double L[4]);
/* drive_lag_max's bank of drive lags (track.c track_lag_*), one per drive: TUNE_NLAG candidate
 * first-order lags tau_j = j lag_max / (TUNE_NLAG - 1), each the plant's discrete lag (fuzzy/flight.c)
 * applied to the commands given, its state d and period mean m, and the least squares sums of
 * a a, a m, m m of the encoder acceleration a on m forgotten by f per period. tune_lag_consts: the
 * candidates' e = exp(-T_c / tau_j) and be = (tau_j / T_c)(1 - e) (0 for tau_0 = 0).
 * tune_lag_update: one period's command u and acceleration a; the candidate taken (j) moves to the
 * best fitting one where the command so far is above umin (as the gain estimator's: S_mm of the lag 0
 * above umin^2 / (1 - f)), the lag 0 misfits by more than TUNE_LAG_FIT and the best one's misfit
 * 1 - S_am^2 / (S_aa S_mm) is below TUNE_LAG_RATIO of the taken one's; then, for j > 0, g is its
 * fit's gain S_am / S_mm clamped to [0.7, 1.4] */
#define TUNE_NLAG 41
#define TUNE_LAG_RATIO 0.5
#define TUNE_LAG_FIT 1e-6
typedef struct tune_lag_bank {
    /* d: each candidate's lagged command; the exponentially weighted sums of a^2 (S0, the same
     * for every candidate), a m (S1) and m^2 (S2), m the candidate's period mean (track.c) */
    double d[TUNE_NLAG], S1[TUNE_NLAG], S2[TUNE_NLAG], S0;
    int j;
    double g;
} tune_lag_bank;
void tune_lag_consts(double lag_max, double Tc, double e[TUNE_NLAG], double be[TUNE_NLAG]);
void tune_lag_update(tune_lag_bank *b, const double e[TUNE_NLAG], const double be[TUNE_NLAG], double f, double u,
                     double a, double umin);

double tune_damp_settle(const double sse[TUNE_NDAMP], double sse_plan, double dn, double t, double *ref, double *since,
                        int *jb);
/* tune_damp_settle with the best candidate jb0 given (tune_argmin's of sse) */
double tune_damp_settle_jb(const double sse[TUNE_NDAMP], int jb0, double sse_plan, double dn, double t, double *ref,
                           double *since, int *jb);
/* tune_damp_settle_jb with the settling ratio given (TUNE_DAMP_RATIO there) */
double tune_damp_settle_ratio(const double sse[TUNE_NDAMP], int jb0, double sse_plan, double dn, double t, double *ref,
                              double *since, int *jb, double ratio);
/* the first index of the least of x[0..n) (n >= 1): x[j] < x[jb], jb so far (a NaN never taken, but at 0;
 * the least so far kept in a register, not loaded through jb: a short dependency chain per candidate).
 * tune_argmin2: the same of x and of y, in one loop (two independent chains) */
static inline int tune_argmin(const double *x, int n)
{
    int jb = 0;
    double mb = x[0];
    for (int j = 1; j < n; j++)
        if (x[j] < mb) {
            mb = x[j];
            jb = j;
        }
    return jb;
}
static inline void tune_argmin2(const double *x, const double *y, int n, int *jx, int *jy)
{
    int ja = 0, jb = 0;
    double ma = x[0], mb = y[0];
    for (int j = 1; j < n; j++) {
        if (x[j] < ma) {
            ma = x[j];
            ja = j;
        }
        if (y[j] < mb) {
            mb = y[j];
            jb = j;
        }
    }
    *jx = ja;
    *jy = jb;
}
/* damp_bank_wind's second damping bank (track.c, track3d.c; README): on when damp_bank_wind > 0 and
 * damp_bank_disturbance > 0 (its candidates' disturbance pole; tune_wind_bank_gains: tune_obs_gains
 * there), it runs from the flight's start beside the first bank (the same TUNE_NDAMP candidates, the
 * first bank's sse_plan and dn); its estimate's watch (tune_damp_settle's est, ref, since, jb) and
 * seen: 1 once the steady wind estimated (tune_wind_smooth's, m/s^2, in magnitude) has exceeded
 * damp_bank_wind (tune_wind_watch_see), from then on the damping re-plan takes this bank's estimate
 * and its candidate's state (tune_wind_watch_on). tune_wind_watch_settle: the estimate of the bank's
 * squared innovations sse at time t (returned, in w->est); tune_wind_watch_restart: none (after a
 * damping re-plan, the bank's sums cleared by the caller). */
typedef struct tune_wind_watch {
    double est, ref, since;
    int jb, seen;
} tune_wind_watch;
static inline int tune_wind_bank(const tune_fly_opts *o)
{
    return o->damp_bank_wind > 0.0 && o->damp_bank_disturbance > 0.0;
}
static inline int tune_wind_watch_on(const tune_wind_watch *w, const tune_fly_opts *o)
{
    return tune_wind_bank(o) && w->seen;
}
void tune_wind_bank_gains(const tune_fly_opts *o, double Tc, double *k1, double *k2, double *k3);
void tune_wind_watch_reset(tune_wind_watch *w);
void tune_wind_watch_restart(tune_wind_watch *w);
void tune_wind_watch_see(tune_wind_watch *w, const tune_fly_opts *o, double wind);
double tune_wind_watch_settle(tune_wind_watch *w, const double sse[TUNE_NDAMP], double sse_plan, double dn, double t);
double tune_wind_watch_settle_jb(tune_wind_watch *w, const double sse[TUNE_NDAMP], int jb0, double sse_plan, double dn,
                                 double t);
/* damp_bank_wind_ratio (2D; README issue 16): tune_wind_watch_settle_jb with the settling ratio
 * `ratio` (> TUNE_DAMP_RATIO) in place of TUNE_DAMP_RATIO, the estimate then taken only where it is
 * at least TUNE_WIND_FAR times dscale, the damping scale planned, or
 * passes TUNE_DAMP_RATIO too: near the plan a gust's or a lag's residue is taken for damping */
#define TUNE_WIND_FAR 1.8
/* damp_bank_low_ratio (track.c track_damp_settle_low): the first bank's looser ratio takes only an
 * estimate at most this times the damping planned (a damping well below the plan: mix_11's x0.536) */
#define TUNE_DAMP_LOW_FAR 0.75
/* obs_slow_bandwidth (2D; README issue 16, "Camera noise at 10 Hz"): the camera is slow where its new
 * samples come at least this far apart (s; a 10 Hz camera: 0.1), and its noise is read once, from the
 * first TUNE_SLOW_SAMPLES second differences of the measured swing error at equal intervals */
#define TUNE_SLOW_INTERVAL 0.05
#define TUNE_SLOW_SAMPLES 20
/* and only where its best candidate's smoothed squared innovations over the samples counted are at
 * least this squared (m): a residue of the camera's noise (mix_11's 9 mm: 0.9 mm), not a drive lag's
 * misfit (mix_19's 0.17 s: 0.1 mm) */
#define TUNE_DAMP_LOW_RMS 0.5e-3
/* damp_bank_low_ratio's settling (2D track.c, 3D track3d.c): tune_damp_settle_jb (ref, since, jb), and
 * where that has nothing, the looser ratio lr (> 0; 0: tune_damp_settle_jb alone) with its own hold
 * (lref, lsince) when the best candidate jd's residue is at least TUNE_DAMP_LOW_RMS, its estimate taken
 * only at most TUNE_DAMP_LOW_FAR times dscale, the damping scale planned (*low = 1 then, *jb its
 * candidate) */
double tune_damp_settle_low(const double sse[TUNE_NDAMP], int jd, double sse_plan, double dn, double t, double *ref,
                            double *since, int *jb, double lr, double dscale, double *lref, double *lsince, int *low);
double tune_wind_watch_settle_ratio(tune_wind_watch *w, const double sse[TUNE_NDAMP], int jb0, double sse_plan,
                                    double dn, double t, double ratio, double dscale);
/* damp_bank_wind_edge (2D; README issue 16): tune_wind_watch_settle_ratio where edge is nonzero also
 * takes the range's upper end (TUNE_NDAMP - 1, x4) as the estimate (x4, no parabola), under the same
 * ratio, TUNE_WIND_FAR and hold; edge 0: tune_wind_watch_settle_ratio */
double tune_wind_watch_settle_edge(tune_wind_watch *w, const double sse[TUNE_NDAMP], int jb0, double sse_plan,
                                   double dn, double t, double ratio, double dscale, int edge);
/* damp_bank_wind_low (2D track.c, 3D track3d.c; README issue 16): where w has no estimate, the second
 * bank settles also at the ratio low (its own hold lref, lsince) on its best candidate jw, the estimate
 * taken (w->est, w->jb) only at most TUNE_DAMP_LOW_FAR times dscale, the damping scale planned; w
 * holding an estimate, the hold is cleared */
void tune_wind_watch_low(tune_wind_watch *w, const double sse[TUNE_NDAMP], int jw, double sse_plan, double dn,
                         double t, double low, double dscale, double *lref, double *lsince);
/* damp_bank_wind_drive (2D track.c, 3D track3d.c): 1 where the key is off or each of the n drives'
 * gains estimated in flight gn[0..n) is at least the key (a drive's lag or weakness read as damping) */
static inline int tune_wind_drives_fit(const tune_fly_opts *o, const double *gn, int n)
{
    const double g = o->damp_bank_wind_drive;
    if (!(g > 0.0))
        return 1;
    for (int i = 0; i < n; i++)
        if (!(gn[i] >= g))
            return 0;
    return 1;
}
/* damp_bank_wind's second bank's settling with the wind keys (2D track.c, 3D track3d.c): on its best
 * candidate jw of its squared innovations sse, damp_bank_wind_ratio's looser settling (its edge:
 * damp_bank_wind_edge) while the drives' gains gn[0..n) fit (damp_bank_wind_drive), else the bank's own
 * ratio; then damp_bank_wind_low's (its hold lref, lsince). Every key off: tune_wind_watch_settle_jb */
static inline double tune_wind_watch_settle_keys(tune_wind_watch *w, const tune_fly_opts *o,
                                                 const double sse[TUNE_NDAMP], int jw, double sse_plan, double dn,
                                                 double t, double dscale, const double *gn, int n, double *lref,
                                                 double *lsince)
{
    if (o->damp_bank_wind_ratio > 0.0 && tune_wind_drives_fit(o, gn, n)) /* (its ratio looser well above the plan) */
        tune_wind_watch_settle_edge(w, sse, jw, sse_plan, dn, t, o->damp_bank_wind_ratio, dscale,
                                    o->damp_bank_wind_edge > 0.0);
    else
        tune_wind_watch_settle_jb(w, sse, jw, sse_plan, dn, t);
    if (o->damp_bank_wind_low > 0.0)
        tune_wind_watch_low(w, sse, jw, sse_plan, dn, t, o->damp_bank_wind_low, dscale, lref, lsince);
    return w->est;
}
/* replan_cable's bank (track.c, track3d.c; issue 16, README): TUNE_NCABLE candidate cable offsets
 * (measured minus true l) TUNE_CABLE_STEP (m) apart about 0, -0.15..0.15 m; their observers' poles
 * at TUNE_CABLE_BANDWIDTH rad/s (the loop's obs_bandwidth, 3, absorbs an offset's model error:
 * innovations of 0.03 mm rms on a 0.1 m offset, lost in any camera noise; tune_cable_gains), their
 * innovations smoothed over TUNE_DAMP_SMOOTH s, squared and forgotten over TUNE_CABLE_MEMORY s; the
 * estimate taken (tune_cable_settle) from TUNE_CABLE_WAIT s on (an initial swing's transient first)
 * after TUNE_CABLE_SAMPLES samples, when it leaves less than TUNE_CABLE_RATIO (the argument ratio:
 * 3D's [tune] cable_bank_ratio where set) of the squared
 * innovations of the candidate at the offset corrected so far and has stayed within
 * TUNE_CABLE_SETTLE m for TUNE_CABLE_HOLD s; the re-plan at TUNE_CABLE_MARGIN of the trolley's
 * limit (at 1 a lagging 2D trolley landing on time was 124 mm off: mix_15 at 12 m) */
#define TUNE_NCABLE 13
#define TUNE_CABLE_STEP 0.025
#define TUNE_CABLE_OFF(j) (TUNE_CABLE_STEP * (double)((j) - TUNE_NCABLE / 2))
#define TUNE_CABLE_MEMORY 4.0
#define TUNE_CABLE_BANDWIDTH 0.7
#define TUNE_CABLE_RATIO 0.2
#define TUNE_CABLE_SAMPLES 20.0
#define TUNE_CABLE_SETTLE 0.01
#define TUNE_CABLE_HOLD 1.0
#define TUNE_CABLE_WAIT 2.0
#define TUNE_CABLE_MARGIN 0.97
/* replan_cable's watch of the estimate (track.c, track3d.c): est the settled estimate (m; ok 1 when
 * it is), ref and since the settling's value and since when (s; < 0: none), no re-plan before next
 * (s). tune_cable_settle: the estimate from the bank's squared innovations csse over cn samples at
 * time t, loff the offset corrected so far: the candidate explaining the samples best, refined by
 * the parabola through it and its neighbours, taken (w->ok 1, w->est; returned) when it is interior
 * to the bank and passes the tests above; w->est kept else. tune_cable_due: 1 when replan_cable is
 * on and the settled estimate differs from loff by more than it, from w->next on.
 * tune_cable_gains: the bank's observer gains at Tc (tune_obs_gains at TUNE_CABLE_BANDWIDTH).
 * tune_cable_consts: a sample n periods of Tc after the last, the forgetting exp(-n Tc /
 * TUNE_CABLE_MEMORY) (*f), the smoothing's 1 - exp(-n Tc / TUNE_DAMP_SMOOTH) (*as) and the error's
 * gain 1 - (1 - k1)^n, at most 0.5 (*g1). */
typedef struct tune_cable_watch {
    double est, ref, since, next;
    int ok;
} tune_cable_watch;
void tune_cable_watch_reset(tune_cable_watch *w);
int tune_cable_settle(tune_cable_watch *w, const double csse[TUNE_NCABLE], double cn, double loff, double t,
                      double ratio);
int tune_cable_due(const tune_cable_watch *w, const tune_fly_opts *o, double loff, double t);
void tune_cable_gains(const tune_fly_opts *o, double Tc, double *k1, double *k2, double *k3);
/* the sense the loop reads (track.c, track3d.c): with replan_cable on, s_in with the cable the measured
 * less loff (in *sc, returned), else s_in itself */
const fz_sense *tune_cable_sense(const tune_fly_opts *o, const fz_sense *s_in, double loff, fz_sense *sc);
void tune_cable_consts(long n, double Tc, double k1, double *f, double *as, double *g1);
/* replan_wind's steady disturbance (track.c, track3d.c): the observer's b^ low-passed over
 * TUNE_WIND_TIME s (f = T_c / TUNE_WIND_TIME a period), *bl, and that low-passed again, *bl2,
 * each period; returns 2 bl - bl2 (Brown's double smoothing: the low-pass without its lag,
 * exact on a ramp; track3d.c says why 4 s and why double). */
#define TUNE_WIND_TIME 4.0
double tune_wind_smooth(double *bl, double *bl2, double bh, double f);
/* camera_stamp (track.c, track3d.c): the held camera sample's age from its frame's time stamp
 * (fz_sense.t_x_s: x_s's, and in 3D y_s's and theta_s's, one camera clock), in periods of Tc,
 * the innovation's delay; -1 when o->camera_stamp is off or the camera does not stamp its frames.
 * Rounded to 1e-9 periods (a 0.1 s camera at 0.01 s: 10 periods, not 10 plus the clocks'
 * rounding); a stamp ahead of the clock (a stamp error) is a sample of now, one older than max
 * periods (the controller's histories) max. Without a delay the age is 0: the observers'
 * undelayed innovation, the same bits. */
double tune_stamp_lag(const tune_fly_opts *o, const fz_sense *s, double Tc, double max);
/* A history of the last n periods in a ring (entry k % n at period k, k the period now): the
 * entries *i0, *i1 to interpolate between, (1 - w) at *i0 and w (returned) at *i1, for the value
 * *jf (fractional) periods ago; *jf is cut to k (the start's, held before it). */
double tune_ring_at(long k, int n, double *jf, long *i0, long *i1);
/* a flight core result as the tuner's */
tune_result tune_of_flight(fz_result fr);

/* The six tracking inputs and three outputs, by name. */
enum { TUNE_IN_EX, TUNE_IN_EV, TUNE_IN_ES, TUNE_IN_ESD, TUNE_IN_EL, TUNE_IN_EVL, TUNE_IN_N };
enum { TUNE_OUT_DT, TUNE_OUT_DS, TUNE_OUT_DL, TUNE_OUT_N };
extern const char *const tune_in_names[TUNE_IN_N];
extern const char *const tune_out_names[TUNE_OUT_N];

/* One engine parameter (fz_engine_get_params order) = peak `peak` of
 * variable `var`, or a constant (peak < 0: the range end `value`). */
typedef struct tune_pref {
    int var, peak;
    double value;
} tune_pref;

typedef struct tune_pvar {
    char name[128];
    double lo, hi;
    int K;           /* terms (peaks) */
    int z0;          /* first logit of this variable in z */
    int nz;          /* its free logits */
} tune_pvar;

struct tune_pmap {
    int symmetric;
    int nvar;
    tune_pvar *vars;
    int np;            /* engine parameters */
    tune_pref *refs;   /* [np] */
    int nz;
    double *peaks;     /* scratch [sum K] (not thread safe: tune_pmap_set uses a local buffer) */
    int npeaks;
    int *peak0;        /* [nvar] first peak of each variable in a flat peak array */
    char err[1024];
};

#endif
