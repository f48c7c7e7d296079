/* tune.h: a fuzzy tracking controller for the planner's time-optimal moves,
 * and its automatic tuning with NLopt (public header of tuner/, prefix tune_).
 *
 * Task: thesis ch. 7 (../shared/model.md, "The thesis controller"): gantry
 * still, planar (x_T, l, r_x), the spreader fully hoisted at rest, the
 * trolley D0 from the container; land on the container top with
 * |eps| = |x_c - x_s| <= 25 mm. The planner (planner/plan.h) gives the
 * time-optimal move; the tracking controller flies it in closed loop:
 *
 *   a_T = sat( (a_T,plan - a_eq + dT(ex, ev) + dS(es, esd)) / g_T ),   a_l = sat( (a_l,plan + dl(el, evl)) / g_l )
 *
 * with the feed-forward a_plan the plan's acceleration averaged over the
 * control period, and three fuzzy corrections (one Mamdani engine, three
 * rule blocks, FLL: cases/tracking_start.fll, cases/tuned.fll):
 *   ex  = x_T,ref - e_eq - x_T   m     ev  = x_T,ref' - e_eq' - x_T'   m/s
 *   es  = r_x^ - r_x,ref - e_eq  m     esd = r_x^' - r_x,ref' - e_eq'  m/s
 *   el  = l_ref - l              m     evl = l_ref' - l'          m/s
 *   dT, dS: trolley corrections, m/s^2; dl: hoist correction, m/s^2
 * (r_x^ and its rate come from a swing observer fed by the measured
 * spreader position, the drives' real accelerations from the encoders;
 * e_eq = b^ l_ref / g is the swing a steady force (wind) the observer
 * estimates holds; g_T, g_l the drives' gains estimated from the encoders;
 * see track.c). sat() is the acceleration limit and
 * (+-v_max - v)/period, as fuzzy/fly.c does. See track.c for the loop and
 * param.c for the parameterisation of the breakpoints; tune.c for the
 * objective and the optimiser.
 *
 * Conventions (one across rtg): 0 OK, negative values failures, positive
 * values informative successes (why a run stopped); the last error
 * message is kept on the handle (tune_error) or written into err. Objects
 * from *_create are released by *_free, which accepts NULL. All memory goes
 * through rtg_malloc/rtg_free. Arrays passed in are copied.
 */
#ifndef RTG_TUNE_H
#define RTG_TUNE_H

#include <signal.h>
#include <stdio.h>

#include "crane.h"
#include "fuzzy.h"
#include "plan.h"

typedef enum tune_result {
    TUNE_OK = 0,           /* done: a flight, or a tuning run to its evaluation budget */
    TUNE_INTERRUPTED = 1,  /* a tuning run stopped on request (signal): the best so far is kept */
    TUNE_ERR_INPUT = -1,   /* bad input: option, case key, FLL not a tracking controller (exit 2) */
    TUNE_ERR_PLAN = -2,    /* a reference move could not be planned (exit 1) */
    TUNE_ERR_MODEL = -3,   /* the crane model or the controller failed in the loop (exit 1) */
    TUNE_ERR_NOMEM = -4,   /* out of memory (exit 1) */
    TUNE_ERR_IO = -5,      /* a file could not be written (exit 2) */
    TUNE_ERR_NLOPT = -6    /* NLopt failed (exit 1) */
} tune_result;
const char *tune_result_to_string(tune_result r);

/* ------------------------------------------------------------------ */
/* Reference moves                                                     */
/* ------------------------------------------------------------------ */
/* A reference: the solved plan's piecewise-constant accelerations (exact
 * trolley and hoist motion in closed form) and its swing and spreader,
 * sampled densely (every 0.01 s or finer) from plan_trajectory and
 * interpolated (cubic Hermite on r_x, r_x'). After the plan's T the trolley
 * reference is held; the hoist reference creeps on at creep_speed (reached
 * at half the hoist acceleration limit) so the touch-down, a tangency at T
 * in the plan, happens: see track.c. */
typedef struct tune_ref tune_ref;

/* From a solved plan (plan_solve returned PLAN_OPTIMAL). The reference keeps
 * a copy of everything it needs; the plan may be freed afterwards. Returns
 * TUNE_OK, TUNE_ERR_INPUT (plan not solved), TUNE_ERR_PLAN (the
 * trajectory could not be flown) or TUNE_ERR_NOMEM; *out is NULL on failure. */
tune_result tune_ref_create(plan *p, tune_ref **out, char *err, size_t errlen);
/* Plan the move of spec (plan_create, plan_solve, tune_ref_create). */
tune_result tune_ref_plan(const plan_spec *spec, tune_ref **out, char *err, size_t errlen);
/* Plan the reference with reduced actuator limits: trolley acceleration and
 * speed limits times margin_trolley, hoist's times margin_hoist (each in
 * (0, 1]; 1 = the time-optimal move), so that the feedback keeps
 * (1 - margin) of the actuators' authority at every instant of the move,
 * the end included. The loop (tune_fly) still saturates at the true limits
 * of spec. The reference's T is then longer than the time optimum. */
tune_result tune_ref_plan_margin(const plan_spec *spec, double margin_trolley, double margin_hoist, tune_ref **out,
                                 char *err, size_t errlen);
void tune_ref_free(tune_ref *r);
double tune_ref_T(const tune_ref *r);    /* the reference plan's T, s */
/* The true time optimum (the move planned at the true limits), s; NaN when
 * not known (tune_ref_plan_margin with a margin < 1 does not plan it). */
double tune_ref_T_true(const tune_ref *r);
void tune_ref_set_T_true(tune_ref *r, double T);
double tune_ref_d0(const tune_ref *r);   /* the move's D0 (trolley start - target), m */
/* Reference at time t (t > T: held / creeping): trolley x_T, x_T', hoist l,
 * l', swing r_x, r_x' and the planned spreader x_s, z_s (global). Any output
 * may be NULL. */
void tune_ref_eval(const tune_ref *r, double t, double *xT, double *vT, double *l, double *vl, double *rx,
                   double *vrx, double *xs, double *zs);

/* Plants are the flight core's (fuzzy.h: fz_plant, the case's [plant],
 * plant files). */
/* The move of ref planned on plant pl itself (tuner/plant_opt.c): at the true
 * limits, the accelerations times the drives' gains, the plant's damping and
 * payload, the initial swing; not lags, noise, the camera or the cable
 * offset (information, not capacity), nor the wind (plant_opt.c). *T: its time
 * optimum, s, the landing time a perfect controller of that plant could
 * reach (NaN on failure). Returns TUNE_OK, TUNE_ERR_PLAN (why in err),
 * TUNE_ERR_INPUT or TUNE_ERR_NOMEM. Thread safe. */
tune_result tune_plant_T_opt(const tune_ref *ref, const fz_plant *pl, double *T, char *err, size_t errlen);

/* ------------------------------------------------------------------ */
/* The tracking controller and its closed loop                         */
/* ------------------------------------------------------------------ */
/* The untuned starting controller (the text of cases/tracking_start.fll,
 * generated for the given limits: output ranges are the acceleration
 * limits). NULL when out of memory; check fz_engine_status. */
fz_engine *tune_controller_default(const crane_limits *lim);
/* FLL text of the same (NUL-terminated, caller frees with rtg_free). */
char *tune_controller_default_fll(const crane_limits *lim);
/* 1 if e is a tracking controller: outputs dT, dS, dl and inputs among
 * ex ev es esd el evl (the names above), 0 otherwise (why in err). */
int tune_is_tracking(const fz_engine *e, char *err, size_t errlen);

typedef struct tune_fly_opts {
    fz_fly_opts fly;       /* the flight core's options ([fuzzy], [sim] rtol/atol) */
    double t_after;        /* give up t_after past the plan's T, s (20) */
    double obs_bandwidth;  /* swing observer: its double pole (swing error and rate), rad/s (3) */
    double obs_disturbance; /* its disturbance pole, rad/s (0.5): the observer estimates a steady
                              force (wind) and the trolley reference is offset by its swing; 0: none */
    double obs_slow_bandwidth; /* 2D: in (obs_disturbance, obs_bandwidth) rad/s: once the camera is found
                              slow and noisy from its samples (an interval of TUNE_SLOW_INTERVAL, 0.05 s, or
                              more between new samples, and a noise, from the first TUNE_SLOW_SAMPLES (20)
                              second differences of the measured swing error, of obs_slow_noise or more), the
                              loop's swing and wind inputs come from a second observer with its double pole
                              here (the loop's observer, the banks and the re-plans as before: track.c
                              track_slow); 0: off, the default */
    double obs_slow_noise; /* its noise threshold, m (0.005) */
    double obs_slow_early; /* 2D: 0 or in [obs_slow_noise, 0.1] m: the noise at the first TUNE_SLOW_SAMPLES second
                              differences starts the second observer only at this or more; below it the count goes
                              on to 2 TUNE_SLOW_SAMPLES and the observer starts there where their median absolute
                              value reads obs_slow_noise or more; 0: off, the default (decided at TUNE_SLOW_SAMPLES) */
    double gain_time;      /* drive gain estimate: forgetting time, s (2); 0: gains taken as 1 */
    double damp_adapt;     /* swing damping error estimate: adaptation rate, 1/s (0: none) */
    double damp_cancel;    /* fraction of the estimated damping error cancelled by the trolley (1) */
    double camera_delay_max; /* the observer looks for the camera's delay in [0, this], s (0: none, the default) */
    double camera_delay_ratio; /* a delay replaces the current one when it explains the samples with
                                  this fraction of the squared innovations (0.1) */
    double camera_delay;   /* the camera's delay, known, s (0); when > 0 it replaces the search */
    double camera_stamp;   /* 1: the innovation's delay is each sample's age from the camera's frame
                              time stamp (fz_sense.t_x_s), where the camera stamps its frames; it
                              replaces camera_delay and the search there (0, the default; 1 in
                              cases/ch7.ini, cases/tune_ch7.ini and cases/plan_3d.ini; in 3D x_s, y_s
                              and theta_s, one camera clock) */
    double touchdown_speed; /* hoist braking curve near touch-down: the lowering speed allowed at
                              touchdown_margin above the planned landing (and below), m/s (0.16; 0: off) */
    double touchdown_margin; /* how far early the spreader may meet the container (a cable reading
                                short), m (0.05) */
    double replan;         /* re-plan the rest of the move from the observed state every replan s (0: never) */
    double replan_stop;    /* no re-plan within replan_stop s of the reference's end (2) */
    double replan_deficit; /* re-plan the rest of the move when the trolley's saturation has cost this
                              much speed (the command clipped at the limit, integrated) since the last
                              re-plan, m/s (0: never, the default) */
    double replan_margin;  /* such a re-plan is made at this fraction of the trolley's acceleration
                              limit, leaving the feedback authority for the rest (0.95) */
    double replan_gap;     /* at least this long between two such re-plans, s (3) */
    double replan_brake;   /* the same re-plan (replan_margin, replan_gap) on the deficit summed only while
                              the reference brakes the trolley (its acceleration against its speed) and
                              the trolley's settled gain (replan_gain's watch, needed) is 0.01 or more
                              below the plan's: the final braking at the limit, m/s (0: never, the
                              default; 2D only) */
    double replan_wind;    /* re-plan the rest of the move when the observed steady disturbance (the
                              swing observers' b^ double-smoothed over TUNE_WIND_TIME, a wind) differs from
                              the one the reference was planned with by this much, m/s^2 (0: never, the
                              default; plan_3d.ini 0.02, ch7.ini 0.05); at least replan_gap apart, none
                              within replan_stop of the end. 3D: with the force in the model. 2D
                              (track.c replan_wind_check): once a flight, only when the wind holds the
                              spreader back (against the trolley's remaining travel) and the rest of the
                              reference cruises at the trolley's speed limit, the rest then planned
                              without the force at 0.97 of that speed limit (the wind offset stays the
                              feedback's) */
    double replan_damping; /* re-plan the rest of the move with the swing's radial damping D_r
                              estimated in flight (a bank of swing observers over D_r x 0.25..4,
                              tuner/track.c tune_damp_settle) when the estimate has settled and
                              differs from the D_r the reference was planned with by more than this
                              fraction (0: never, the default; plan_3d.ini 0.1); at least
                              replan_gap apart, none within replan_stop of the end */
    double replan_damping_grid; /* 2D: > 0: the first damping re-plan of a flight (from the reference
                              given) starts not from the measured state but from the reference's own
                              state at that time plus the measured deviations rounded to this grid (m
                              and m/s for x_T, l, r_x and their rates; the rest of them carried over to
                              the feedback), without the observed force, D_r times the estimate and the
                              limits times the drives' gains below 1 rounded to 1% (track.c
                              tune_replan_proto): a function of the reference, the time and the rounded
                              values alone, kept in the reference, so that the tuner's evaluations
                              re-plan a training flight once; 0 (default): from the measured state */
    double replan_gain;    /* re-plan the rest of the move at the drives' estimated gains (the
                              acceleration limits times the gains below 1) when the trolley's (3D:
                              or the gantry's along X or Y, track3d.c) estimate
                              has settled and differs from the gain the reference was planned with (1
                              at first) by more than this (a weak hoist is left to the braking curve) (0: never, the default; ch7.ini and plan_3d.ini 0.06); at least
                              replan_gap apart, none within replan_stop of the end (track.c) */
    double replan_gain_margin; /* such a re-plan is made at this fraction of the trolley's limit times
                              its gain (1) */
    double damp_bank_disturbance; /* 2D: the damping bank's candidates' disturbance pole, rad/s (0: the
                              observer's obs_disturbance, the default): faster than the observer's, a
                              wind's onset is taken up as wind, not as damping (measured, off: README);
                              3D: only damp_bank_wind's second bank's pole */
    double damp_bank_wind; /* 2D and 3D: > 0: a second damping bank at damp_bank_disturbance from the
                              start, whose estimate the damping re-plan takes once the steady wind
                              estimated (replan_wind's, m/s^2; 3D: |b^| of both swing channels) exceeds
                              this in magnitude, the first bank's (at the observer's pole) until then
                              (0, the default: no second bank, the 2D bank at damp_bank_disturbance from
                              the start; needs damp_bank_disturbance): a windless flight is
                              the flight without it, the same bits (track.c, track3d.c, tune_impl.h) */
    double damp_bank_wind_edge; /* 2D and 3D, with damp_bank_wind_ratio: 1: that looser settling also takes the
                              range's upper end (x4) as the estimate (track.c tune_wind_watch_settle_edge);
                              0: off, the default */
    double damp_bank_wind_drive; /* 2D and 3D, with damp_bank_wind_ratio: in (0, 1]: that looser settling only
                              while both drives' gains estimated in flight (replan_gain's) are at least
                              this (3D: the trolley's, the hoist's and the gantry's; a drive's lag or
                              weakness read as damping: tune_impl.h tune_wind_drives_fit); 0: off, the default */
    double damp_bank_calm; /* 2D, with damp_bank_wind: in (0.1, 1): no wind seen and the first damping bank
                              unsettled, the second bank's settled estimate is taken for the damping re-plan
                              where the first bank's best candidate leaves less than this fraction of the
                              observer's smoothed squared innovations and lies within one candidate of the
                              second's (a damping between two candidates: track.c track_damp_calm); 0: off,
                              the default */
    double damp_bank_wind_low; /* 2D and 3D, with damp_bank_wind: in (0.1, 1): the wind seen, the second damping bank
                              settles also where its best candidate leaves less than this fraction of the
                              observer's smoothed squared innovations, when its estimate is at most
                              TUNE_DAMP_LOW_FAR (x0.75) the damping planned (tune_impl.h tune_wind_watch_low); 0: off,
                              the default */
    double damp_bank_low_ratio; /* 2D: in (0.1, 1): the first damping bank settles also where its best
                              candidate leaves less than this fraction of the observer's smoothed squared
                              innovations, when its estimate is at most TUNE_DAMP_LOW_FAR (x0.75) the
                              damping planned (track.c track_damp_settle_low); 0: off, the default */
    double damp_bank_wind_ratio; /* 2D and 3D (track3d.c: the same tune_impl.h settling): > 0.1: damp_bank_wind's second bank settles also where its best
                              candidate leaves less than this fraction of the observer's smoothed squared
                              innovations (not only TUNE_DAMP_RATIO's 0.1), when its estimate is at least
                              TUNE_WIND_FAR (x1.8) the damping planned (a gust's swell leaves 0.13 of
                              them unexplained on a x2.5 damping error: README issue 16); 0: off, the
                              default; needs damp_bank_wind; a flight whose wind stays unseen the same bits */
    double damp_bank_rate; /* 2D: 1: the damping bank's candidates estimate the disturbance's rate too
                              (e, e', b^, b^'; a ramp: a gust's slow swell is not taken for damping),
                              the two disturbance poles at damp_bank_disturbance (else the observer's),
                              the gains placed for the camera's sample interval (track.c); 0: off, the
                              default */
    double replan_damping_late; /* 2D: a damping re-plan whose reference ends later than the reference
                              flown by more than this fraction of the flight's first reference's T is
                              refused (the reference flown kept; 0: none refused, the default): a
                              re-plan from a state late in a move that the planner can only stop
                              slowly lands nowhere near its end (track.c) */
    double replan_damping_iso; /* 3D (the planar swing has no tangential part, no skew: the 2D
                              controller ignores it), needs replan_damping: whether the swing's tangential
                              damping D_alpha and the skew's D_theta are the model's times the radial
                              D_r's estimated scale too (a damping that scales alike in every direction):
                              a second bank of the damping's candidates with D_alpha scaled as D_r, and a
                              second skew observer with D_theta times the D_r scale flown; after a
                              damping re-plan, when either leaves less than this fraction (0..1) of the
                              squared innovations of its counterpart at the model's damping, the rest of
                              the move is re-planned with that damping scaled too (0: off, the default;
                              tuner/track3d.c) */
    double replan_end_late; /* 3D: a wind's or damping's re-plan whose reference ends more than this
                              fraction of the first reference's T after the first reference's end is
                              refused, the reference flown kept (0: none refused, the default; the gain's
                              and the cable's re-plans never are; a wind's at drives' gains below 1 is
                              first tried again at the nominal gains): a re-plan that moves the landing
                              past 1.05 T_opt misses the time whatever it does to the landing
                              (tuner/track3d.c) */
    double wind_offset_lead; /* 3D: the wind offsets (the trolley's and the gantry's references shifted by
                              the swing observers' b^ l / g) from b^ led by this time (s: b^ + lead (b^ - L
                              b^) / TRACK3D_LEAD_SMOOTH, L the low-pass over it) in a swing channel whose
                              reference flown was planned with a wind of at least replan_wind along it,
                              against the observer's disturbance lag on a gust (0: off, the default; 0.4 in
                              plan_3d.ini; tuner/track3d.c) */
    double touchdown_lead_calm; /* 3D, with touchdown_lead: 1: the lead only where the reference flown was
                              not planned with a wind of at least replan_wind (> 0) along either swing
                              channel (a wind's offset still closing at T is landed on 0.29 of the lead
                              earlier: the training wind_1.5kN 23.2 -> 32.3 mm); 0: off, the default (the
                              lead wherever touchdown_lead_late lets it; tuner/track3d.c) */
    double damp_bank_high_ratio; /* 3D, with replan_damping: in (0.1, 1): the first damping bank settles also
                              where its best candidate leaves less than this of the observer's smoothed
                              squared innovations (not 0.1 alone) when its estimate is at least TUNE_WIND_FAR
                              (x1.8) the damping planned (damp_bank_low_ratio's above the plan); 0: off, the
                              default (tuner/track3d.c) */
    double replan_damping_nominal; /* 3D, with replan_end_late: 1: a damping re-plan refused as ending late
                              at the drives' estimated gains is tried again at their nominal gains (the
                              true limits), as a wind's is; 0: off, the default (refused; tuner/track3d.c) */
    double cable_bank_ratio; /* 3D, with replan_cable: in (0.2, 1): the cable bank's estimate is taken where its best
                              candidate leaves less than this of the squared innovations at the offset corrected
                              so far (TUNE_CABLE_RATIO's 0.2 in 2D and by default; the other tests of
                              tune_cable_settle as before); 0: off, the default (tuner/track3d.c) */
    double replan_damping_margin_gantry; /* 3D, with replan_damping: in (0, 1): a damping re-plan (the first bank's,
                              damp_bank_wind's, replan_damping_iso's) at a damping estimated below the model's
                              (a lighter swing) plans the gantry's X and Y accelerations
                              at this fraction of their true limits (times their gains below 1), the yaw, the
                              trolley and the hoist at theirs, authority left to the gantry's feedback (mix_11
                              on bay4_row12: the yaw at its limit, the skew 0.261 deg); replan_end_late's retry
                              at the nominal gains at the true limits as before; 0: off, the default (every
                              damping re-plan at the true limits; tuner/track3d.c) */
    double damp_bank_start; /* 3D, with replan_damping: 1: the damping banks' candidates start from the first
                              measured swing errors, as the observers do (the 2D controller's banks always
                              do); 0: off, the default (they start from 0 and carry an initial swing's
                              transient in their squared innovations: mix_21's r_x -0.156 m held the first
                              bank's ratio above 0.1 until 14.3 s; tuner/track3d.c) */
    double replan_cable;   /* 2D: the cable-length sensor's offset (measured minus true l, m) estimated in
                              flight from the swing's frequency (a bank of swing observers over offsets
                              -0.15..0.15 m, tuner/track.c track_cable_*); when the estimate has settled and
                              differs from the offset corrected so far by more than this (m), the cable is
                              corrected by it from then on and the rest of the move re-planned from the
                              corrected state (0: never, the default); at least replan_gap apart, none
                              within replan_stop of the end */
    double drive_lag_max;  /* 2D: the drives' first-order lags estimated in flight over [0, this] s (track.c
                              track_lag_*: per drive a bank of candidate lags, each fitting the encoder
                              acceleration to the lag-filtered command by least squares); the
                              trolley's lag is led in the feed-forward (the plan's acceleration
                              commanded that lag ahead) and each lag's fit gives its drive's gain (0:
                              off, the default) */
    double replan_behind;  /* 2D: > 0: while the reference cruises at the trolley's speed limit and the
                              trolley cruises with it, but behind it by more than this (m; a drive lag
                              tau costs tau v_max at the start, which no command at the limits makes
                              up), the rest of the move is re-planned once from the measured state
                              with the trolley's acceleration limit times replan_behind_margin and its
                              lag-fitted gain (a bank of candidate lags watches from the start), and
                              from then on the trolley's lag is led in the feed-forward (track.c
                              track_behind); 0: off, the default */
    double replan_behind_margin; /* that re-plan's factor on the trolley's acceleration limit (0.85) */
    int behind_log;        /* periods replan_behind's lag bank logs before it replays them (track.c,
                              1..4096, the default 4096; not a case key: the flight is the same bits
                              at any value, which the tests check at 1 and 7) */
    double replan_behind_damping; /* 2D, with replan_damping: > 0: replan_behind's re-plan takes the damping
                              bank's best candidate's D_r (refined as tune_damp_settle's) where it is
                              interior to the bank, leaves less than this ratio of the observer's squared
                              innovations and differs from the planned D_r by more than replan_damping,
                              though not settled yet (the observer and the bank then the damping
                              re-plan's: its candidate's state, the sums restarted); 0: off, the default */
    double replan_behind_keep; /* 2D: 1: once replan_behind's re-plan is made, every later re-plan of the
                              flight (track.c replan and replan_ref: cable, gain, damping, periodic,
                              deficit; not the wind's, which comes only before the cruise) at most at
                              replan_behind_margin of the trolley's acceleration limit (the lag led
                              needs it as much); 0: off, the default */
    double replan_behind_lag; /* 2D, with replan_behind: > 0: where replan_behind's lag bank has found a
                              trolley lag of at least this (s) and it is not led yet, a re-plan of track.c
                              replan (cable, gain, damping, periodic, deficit; not the wind's nor a
                              replan_damping_grid prototype) is made as replan_behind's: the
                              lag-fitted gain, at most replan_behind_margin of the trolley's limit,
                              the lag led from then on (track.c replan); 0: off, the default */
    double replan_damping_lag; /* 2D, with replan_damping and replan_behind: > 0 (s): the damping re-plan
                              refused while replan_behind's lag bank has found a trolley lag of at least
                              this and it is not led yet (a lag's swing read as damping: mix_19; track.c
                              track_step); 0: off, the default */
    double replan_damping_lag_ratio; /* 2D, with replan_damping_lag: > 0 (below TUNE_DAMP_RATIO's 0.1):
                              such a re-plan made still where the estimate's candidate leaves less
                              than this of the observer's squared innovations; 0: always refused */
    double replan_hoist_fit; /* 2D, with replan_gain: in (0, 1): a re-plan takes the hoist's gain estimate
                              (its acceleration limit times it below 1) only where the gain watch's fit of
                              the hoist's encoder acceleration on its command leaves less than this of the
                              acceleration's square unexplained (a hoist lag fits no gain), else 1
                              (track.c track_replan_hoist_gain); 0: the estimate always, the default */
    double touchdown_lead; /* 2D: > 0 (s): the hoist's reference creeps from this long before the
                              reference's end instead of from its end at rest: from the planned state
                              at T - touchdown_lead, still lowering, it accelerates at the creep's
                              TUNE_CREEP_ACC to TUNE_CREEP_SPEED (track.c track_td_lead), so a spreader
                              left above the container (a cable read long) is met at speed, not from
                              rest; the planned touch-down comes 0.59 of the lead early, at 1.41 times the
                              hoist's limit times the lead; 0: off, the default */
    double touchdown_lead_late; /* 2D, with touchdown_lead: > 0: the lead only where the reference flown
                              (re-planned) ends more than this ratio of the first reference's T after
                              the first reference's end (a landing on time can afford the creep from
                              rest; a re-plan that has spent the time cannot); 0: always, the default */
    double touchdown_lead_damped; /* 2D, with touchdown_lead and replan_cable: > 0 (m): the lead also where
                              the reference flown was planned at a damping other than the model's (a damping
                              re-plan, wherever it ends) and the cable bank's best candidate (settled or not)
                              reads the cable at least this long (track.c track_td_lead_on); 0:
                              touchdown_lead_late's gate alone, the default */
    double replan_arrive; /* 2D and 3D: > 0 (m/s): after a damping re-plan (the swing model was wrong, so the
                              cable bank, which fits the swing's frequency at the planned damping, has not
                              seen the cable's offset), the re-planned hoist reference reaches the planned
                              landing at its end at this speed instead of at rest (track.c tune_arrive_set):
                              a cable read short by d touches down d / v before the end, not
                              sqrt(2 d / a); 0: off, the default */
    double replan_wind_eq; /* 2D: 1: a re-plan of track.c replan (cable, gain, damping, behind, periodic,
                              deficit) is planned about the wind's equilibrium: with the force the
                              reference flown was planned with (b_plan), the start's trolley and swing
                              shifted by the rest of the observed wind's offset e_eq = (b - b_plan) l / g
                              (and its rate), which the feedback keeps offsetting as before; the
                              planner's end (r_x = 0 at rest) is an equilibrium only without a force,
                              and with a heavy damping under a wind no such end is reachable (Ipopt:
                              infeasible); 2: so only where the re-plan with the observed wind in the
                              model failed (a retry: every other flight the same bits), refused where it
                              ends more than TRACK_WIND_EQ_LATE (0.02) of the first reference's T after
                              the reference flown (2 in cases/ch7.ini); 0: off, the default (the
                              observed wind in the model) */
    double replan_wind_eq_late; /* 2D, with replan_wind_eq = 2 and replan_damping_late: > 0 (of the first
                              reference's T): a damping re-plan with the observed wind in the model that
                              replan_damping_late refuses (it ends too late: the planner's end, r_x = 0 at
                              rest, is no equilibrium under the force) is tried once more about the wind's
                              equilibrium, as replan_wind_eq's retry of a failed one, and taken where it
                              ends at most the key after the reference flown (else refused as before);
                              0: off, the default (README issue 16, "A damping re-plan under a wind
                              refused late") */
    double replan_wind_eq_min; /* 3D: > 0 (m/s^2): a failed re-plan of track3d.c replan3 where the observed
                              steady disturbance |b| is at least the key is tried again about the wind's
                              equilibrium (track.c's tune_wind_eq_shift in each swing channel whose drive
                              the move drives), with the force the reference flown was planned with
                              (replan_wind_eq's retry), then without a force about the whole observed
                              one's; 0: off, the default (docs/tracking3d.md, "Failed re-plans under
                              mix_03's wind") */
    double replan_hoist_curve; /* 2D: in (0, 1]: a re-plan of track.c replan that failed (with replan_wind_eq's
                              retry) where the hoist's measured rate toward the end's cable is past its
                              braking curve sqrt(2 a d) (a its limit times the gain the re-plan takes, d
                              the cable left: no plan can stop it there) is tried once more (and its
                              retries) from that rate cut to the key times the curve, the rest of the
                              hoist's error left to the feedback; 0: off, the default (README issue 16,
                              "A hoist past its braking curve at a re-plan") */
    double replan_damping_hoist; /* 2D: in (0, 1]: a damping re-plan (track.c replan) where the gain watch's
                              fit of the hoist's acceleration on its command leaves at least 0.002 of it
                              unexplained (a hoist lag) planned once more with the hoist's limit times the
                              key, taken where it ends at most 0.005 T after the plan at the full limit
                              (feedback authority in the hoist's final braking); 0: off, the default (README
                              issue 16, "A damping re-plan braking a lagged hoist at its limit") */
    double replan_start_clamp; /* 2D: 1: a re-plan's start (track.c replan_start) takes an encoder speed past
                              the trolley's or hoist's speed limit at that limit (the planner refuses such a
                              start: the drive settles on its limit from above, e.g. 4e-7 m/s over it, and
                              the re-plan always failed there); 0: off, the default (docs/tracking.md issue
                              16, "A re-plan's start past a speed limit") */
    double replan_hoist_lag; /* 2D, with replan_hoist_fit: in [0.5, 1): where replan_hoist_fit refuses the
                              hoist's gain estimate (its fit leaves the key or more unexplained: a hoist lag),
                              the re-plan takes the hoist's acceleration limit times this instead of 1, so
                              that the lagged drive has authority left in the final braking (track.c
                              track_replan_hoist_gain); 0: 1 there, the default (docs/tracking.md issue 16,
                              "A hoist lag's braking after a re-plan") */
} tune_fly_opts;
void tune_fly_opts_default(tune_fly_opts *o);

/* The flight core's result (fuzzy.h); T_plan is the reference's T (the 2%
 * landing-time criterion's base), T_opt the move's true time optimum. */
typedef fz_fly_result tune_fly_result;

/* Fly reference ref with controller e (a tracking controller) on plant pl
 * (NULL: the model) through the flight core (fz_flight): the task is the
 * plan's (its crane, start state and target) with the true actuator limits
 * (those of the reference's spec before any plan margin). Returns TUNE_OK
 * (landed or not: see res), TUNE_ERR_INPUT (e not a tracking controller, a
 * bad plant), TUNE_ERR_MODEL, TUNE_ERR_NOMEM. e is used (its lock-previous
 * state reset), not kept. Thread safe for distinct e. */
tune_result tune_fly(const tune_ref *ref, fz_engine *e, const fz_plant *pl, const tune_fly_opts *o,
                     fz_fly_sample_fn fn, void *user, tune_fly_result *res, char *err, size_t errlen);

/* ------------------------------------------------------------------ */
/* 3D moves (issue 17): gantry X, Y, yaw, trolley and hoist            */
/* ------------------------------------------------------------------ */
/* A 3D reference is a tune_ref (one structure and one construction for
 * both controllers: tune_ref_create takes a solved 2D or 3D plan): the
 * plan's accelerations of all five motored axes in closed form, the swing
 * in both directions and the skew sampled densely (plan_trajectory) and
 * interpolated; after T held, the hoist creeping on. See track.c. */
/* [tune] plan_margin_gantry of a case (default 1, in (0, 1]): the 3D references are planned at
 * that fraction of the gantry's (X, Y, yaw) acceleration and speed limits, the trolley's and
 * the hoist's at [tune] plan_margin and plan_margin_hoist. Errors land on the case; returns
 * TUNE_OK or TUNE_ERR_INPUT. */
tune_result tune3d_margin_from_case(crane_case *c, double *margin_gantry);
/* Plan with reduced limits (as tune_ref_plan_margin): the trolley's, the
 * hoist's and the gantry's (X, Y and yaw) acceleration and speed limits
 * times the margins (each in (0, 1]), Ipopt silent; the loop saturates at
 * spec's. T_true: the move planned at spec's limits too (when a margin < 1). */
tune_result tune_ref_plan_margin3(const plan_spec *spec, double m_trolley, double m_hoist, double m_gantry,
                                  tune_ref **out, char *err, size_t errlen);
const plan_spec *tune_ref_spec(const tune_ref *r);
/* At t: motored positions q[CRANE_NU] and rates v[CRANE_NU] (CRANE_X_V ..
 * CRANE_L), sw[6] = r_x, r_y, theta_s and their rates, the planned spreader
 * ps[3] (global X, Y, height). Any output may be NULL. */
void tune_ref_eval3(const tune_ref *r, double t, double q[CRANE_NU], double v[CRANE_NU], double sw[6],
                    double ps[3]);
/* Fly ref with tracking controller e (the 2D rule base: trolley, hoist)
 * and e_gantry (the gantry's X and Y and the yaw's, by symmetry the same
 * structure scaled by their limits; NULL: e) on plant pl
 * (NULL: the model) through fz_flight on the full model (fz_task.full).
 * res gets eps_m, eps_y_m, skew_rad (against the plan's end heading),
 * within3 (0.24 deg). Options damp_adapt, camera_delay, camera_delay_max,
 * replan_deficit must be 0; replan, replan_wind and replan_damping re-plan
 * the rest of the move (track3d.c). Returns as tune_fly. Thread safe for distinct engines. */
tune_result tune_fly3d(const tune_ref *ref, fz_engine *e, fz_engine *e_gantry, const fz_plant *pl,
                       const tune_fly_opts *o, fz_fly_sample_fn fn, void *user, tune_fly_result *res, char *err,
                       size_t errlen);

/* Tuning the 3D controller's gantry and yaw engine on 3D moves
 * (tune3d.c): the case's [tune] moves3d (a moves CSV, relative to the
 * case) planned at the limits and flown on the training plants ([tune]
 * plants, training_plants) with the 2D controller e2d fixed on the trolley
 * and the hoist; LN_COBYLA over the gantry engine's breakpoints of ex, ev,
 * es, esd, dT, dS ([tune] local_maxeval evaluations, seed, threads, w_eps,
 * w_time, w_skew), from start (NULL: e2d's). Objective: the mean over the
 * flights of w_eps (max(|eps_x|, |eps_y|) / 25 mm)^2 + w_skew (skew /
 * 0.24 deg)^2 + w_time (max(0, T_land / T_opt - 1) / 2 %)^2 (1e4 for a
 * flight that does not land). The same seed gives the same result at any
 * thread count. NULL only when out of memory; check tune3d_status.
 * Progress (a line every 25 evaluations) goes to stderr. */
typedef struct tune3d tune3d;
/* threads > 0, seed >= 0 override [tune] threads, seed. */
tune3d *tune3d_create(crane_case *c, const fz_engine *e2d, const fz_engine *start, int threads, long seed);
void tune3d_free(tune3d *t);
tune_result tune3d_status(const tune3d *t);
const char *tune3d_error(const tune3d *t);
void tune3d_set_stop_flag(tune3d *t, volatile sig_atomic_t *flag);
void tune3d_set_progress(tune3d *t, int on); /* a line on stderr every 50 evaluations */
tune_result tune3d_plan(tune3d *t);  /* plan the training moves (serially) */
tune_result tune3d_run(tune3d *t);   /* TUNE_OK, TUNE_INTERRUPTED (best kept) or a failure */
const fz_engine *tune3d_best(const tune3d *t);
double tune3d_best_objective(const tune3d *t);
double tune3d_start_objective(const tune3d *t);
double tune3d_best_max_eps(const tune3d *t);  /* max over the flights of max(|eps_x|, |eps_y|), m */
double tune3d_start_max_eps(const tune3d *t);
long tune3d_evaluations(const tune3d *t);
double tune3d_seconds_per_eval(const tune3d *t);
int tune3d_nmoves(const tune3d *t);
int tune3d_nplants(const tune3d *t);
/* J and max |eps| of gantry engine eg over the training flights. */
tune_result tune3d_objective(tune3d *t, const fz_engine *eg, double *J, double *max_eps);
/* The training flights of eg (move-major), at most max; the count or -1. */
int tune3d_fly_set(tune3d *t, const fz_engine *eg, tune_fly_result *res, const char **move, const char **plant,
                   int max);
tune_result tune3d_write_fll(tune3d *t, FILE *f);
/* JSON: evaluations, J and max |eps| of the start and the tuned engine, every training flight of both. */
tune_result tune3d_write_report(tune3d *t, FILE *f);

/* ------------------------------------------------------------------ */
/* Flying a case's move with either kind of controller                 */
/* ------------------------------------------------------------------ */
/* Everything a flight of a case's move needs, read once from the case:
 * the move and [plan] (the reference), [fuzzy] and [sim] tolerances (the
 * loop), [plant] (the crane flown), [tune] plan_margin and
 * plan_margin_hoist (the tracking controller's reference). */
typedef struct tune_setup {
    plan_spec spec;
    fz_task task;
    tune_fly_opts fly;
    fz_plant plant;
    double plan_margin, plan_margin_hoist;
    double plan_margin_gantry; /* [tune] plan_margin_gantry (3D moves, issue 17) */
} tune_setup;
/* Read it (the whole [tune] section is checked); errors land on the case.
 * Returns TUNE_OK or TUNE_ERR_INPUT. */
tune_result tune_setup_from_case(crane_case *c, tune_setup *s);

/* Fly the setup's move, the trolley started d0 from the target (NaN: the
 * case's), with controller e on plant pl (NULL: the setup's [plant]):
 *   - a thesis-style controller (fz_is_thesis_compatible: outputs aT, al)
 *     flies the move by feedback alone (fz_fly);
 *   - a tracking controller (tune_is_tracking) flies the move's plan, made
 *     at the plan margins; the true time optimum is planned too (for
 *     res->T_opt) unless opt, the move's solved time-optimal plan, is given
 *     (it is then also the reference when both margins are 1).
 * fn samples as fz_flight. plan_s (may be NULL) gets the seconds spent
 * planning. Returns TUNE_OK (landed or not: see res), TUNE_ERR_INPUT (e
 * fits neither), TUNE_ERR_PLAN (the move could not be planned), or a flight
 * failure; the reason in err. */
/* The reference a tracking controller flies on the setup's move, the
 * trolley started d0 from the target (NaN: the case's): planned at the
 * plan margins (or taken from opt, the move's solved time-optimal plan,
 * when both margins are 1), its T_true from opt or planned. */
tune_result tune_setup_ref(const tune_setup *s, double d0, plan *opt, tune_ref **out, char *err, size_t errlen);
tune_result tune_fly_move(const tune_setup *s, double d0, fz_engine *e, const fz_plant *pl, plan *opt,
                          fz_fly_sample_fn fn, void *user, tune_fly_result *res, double *plan_s, char *err,
                          size_t errlen);
/* A 3D move of the setup (plan_is_3d; tune_fly_move calls it for a tracking
 * controller): planned at the setup's margins (tune_ref_plan_margin3) and
 * flown by tune_fly3d with e on every channel. */
tune_result tune_fly_move3d(const tune_setup *s, double d0, fz_engine *e, const fz_plant *pl, fz_fly_sample_fn fn,
                            void *user, tune_fly_result *res, double *plan_s, char *err, size_t errlen);

/* ------------------------------------------------------------------ */
/* Parameterisation of the breakpoints                                 */
/* ------------------------------------------------------------------ */
/* Every variable's terms form a chain (a strong fuzzy partition): peaks
 * p_1 < ... < p_K inside the range (lo, hi); term k is Triangle(p_{k-1},
 * p_k, p_{k+1}); the end terms are shoulders Trapezoid(-inf -inf p_1 p_2) /
 * (p_{K-1} p_K inf inf) on inputs and Triangle(lo p_1 p_2) / (p_{K-1} p_K
 * hi) on outputs. The K+1 gaps lo..p_1..p_K..hi are a softmax of K+1
 * logits, the first fixed at 0, so the K free logits z in
 * [-TUNE_Z_MAX, TUNE_Z_MAX] give ordered peaks strictly inside the range
 * for any z. Symmetric (default): K odd, the middle peak at 0 of a
 * symmetric range, p_{K+1-k} = -p_k: the (K+1)/2 gaps 0..p_m..hi of the
 * upper half are a softmax, (K-1)/2 free logits per variable. */
#define TUNE_Z_MAX 4.0
typedef struct tune_pmap tune_pmap;
/* Analyse e's terms. NULL when out of memory; check tune_pmap_error ("" when
 * fine; otherwise the variable or term that does not fit). */
tune_pmap *tune_pmap_create(const fz_engine *e, int symmetric);
void tune_pmap_free(tune_pmap *m);
const char *tune_pmap_error(const tune_pmap *m);
int tune_pmap_count(const tune_pmap *m);   /* number of logits z */
/* z of engine e (the inverse map; logits clamped to the box). */
void tune_pmap_get(const tune_pmap *m, const fz_engine *e, double *z);
/* Breakpoints of z into e (an engine of the same structure). */
fz_result tune_pmap_set(const tune_pmap *m, fz_engine *e, const double *z);
/* "var.gapN" into buf. */
const char *tune_pmap_name(const tune_pmap *m, int k, char *buf, size_t len);

/* ------------------------------------------------------------------ */
/* Tuning                                                              */
/* ------------------------------------------------------------------ */
#define TUNE_MAX_MOVES 64
#define TUNE_MAX_PLANTS 16
#define TUNE_MAX_STARTS 16

typedef struct tune_opts {
    int nd0;                        /* training moves */
    double d0[TUNE_MAX_MOVES];      /* (3, 5, 7, 9, 12, 15 m) */
    int nval;                       /* validation moves */
    double val[TUNE_MAX_MOVES];     /* (2.5, 4.5, 6.5, 8.5, 11, 13, 16 m) */
    int nplants;                    /* training plants (see tune_opts_default) */
    fz_plant plants[TUNE_MAX_PLANTS];
    int nrobust;                    /* robustness plants of the report */
    fz_plant robust[TUNE_MAX_PLANTS];
    int nselect;                    /* [tune] select_plants: the multi-start's held-out selection plants
                                       (0, the default: the best training result is kept) */
    fz_plant select[TUNE_MAX_PLANTS];
    unsigned seed;                  /* nlopt_srand and the training noise (1) */
    int threads;                    /* flights of one evaluation in parallel (1) */
    int symmetric;                  /* breakpoints symmetric about ZE (1) */
    int global_maxeval;             /* GN_ISRES evaluations (2400) */
    int global_population;          /* ISRES population (0: 4 (n + 1)) */
    int local_maxeval;              /* LN_COBYLA evaluations (1200) */
    int starts;                     /* independent tunings (ISRES + COBYLA from the start controller),
                                       NLopt seeded by tune_start_seed(seed, k), k = 0..starts-1;
                                       the one with the best TRAINING objective is kept (1; 1..TUNE_MAX_STARTS),
                                       or with select plants the one that misses fewest of their flights */
    double w_dev, w_eps, w_time;    /* objective weights (1, 1, 1) */
    double dev_scale, eps_scale, time_frac; /* normalisers (0.025 m, 0.025 m, 0.02) */
    double plan_margin;             /* reference moves planned at plan_margin x the trolley's
                                       acceleration and speed limits (see tune_ref_plan_margin) */
    double plan_margin_hoist;       /* the same for the hoist (1) */
    /* 3D (issue 17, tune3d.c): */
    double plan_margin_gantry;      /* the gantry's (X, Y, yaw) plan margin (1) */
    double w_skew;                  /* the 3D tuning's skew weight (1) */
    char moves3d[1024];             /* the 3D tuning's moves file as given ("": a 2D tuning) */
    int progress;                   /* 0 none, 1 a line per 100 evaluations, 2 a terminal line */
    int read_plants;                /* 1: tune_opts_from_case loads the plant files; 0: it only reads their
                                       keys (a flight that needs no training plants, e.g. rtg fuzzy) */
    tune_fly_opts fly;
} tune_opts;
/* The defaults above, with the nominal plant alone for training and no
 * robustness plants: tune_opts_from_case reads the plant files. */
void tune_opts_default(tune_opts *o);
/* Read the case's [tune] section over o (keys: d0, validation, plants (the
 * training plants: a plant file or list, fuzzy.h fz_plant_load; relative to
 * the case's folder, the default plants/train.list also to the shipped
 * cases folder: nominal, D_r x0.6 and x1.7, swing 0.05 m, noise 2.5 mm,
 * hoist and trolley 3% slow, a 1.5 kN wind against the move),
 * robust_plants (the report's, default
 * plants/robust.list: D_r x0.5 and x2, swing 0.1 m, noise 5 mm, hoist 5%
 * slow), select_plants (no default: the multi-start's selection plants,
 * tune_start_select), seed, threads, symmetric, training_plants (the first N of
 * plants), global_maxeval, global_population,
 * local_maxeval, starts, w_dev, w_eps, w_time, plan_margin (1), plan_margin_hoist
 * (1), the loop's obs_bandwidth, obs_disturbance, gain_time, damp_adapt,
 * damp_cancel, camera_delay_max, camera_delay_ratio, camera_delay, touchdown_speed,
 * touchdown_margin, replan, replan_stop, replan_deficit, replan_margin, replan_gap,
 * replan_wind, replan_damping, replan_damping_grid, replan_gain, replan_gain_margin
 * (tune_fly_opts); and
 * the [fuzzy] section and [sim] rtol, atol through fz_fly_opts_from_case).
 * Errors land on the case (crane_case_fail). Returns TUNE_OK or
 * TUNE_ERR_INPUT. */
tune_result tune_opts_from_case(crane_case *c, tune_opts *o);
/* The 3D keys of tune_opts: defaults; [tune] plan_margin_gantry, w_skew, moves3d
 * (tune_opts_from_case calls it). */
void tune3d_opts_default(tune_opts *o);
tune_result tune3d_opts_from_case(crane_case *c, tune_opts *o);
/* Parse a D0 list "3,5,7" or "2:10:2" (from:to:step, to included). Returns
 * the count (>= 1) or -1 with the reason in err. */
int tune_parse_list(const char *text, double *out, int max, char *err, size_t errlen);

typedef struct tune tune;

/* A tuning run for the case's crane, limits and move (target, cable start
 * and end; D0 from opts). start: the controller to start from (copied; NULL:
 * tune_controller_default). NULL only when out of memory; check tune_status. */
tune *tune_create(crane_case *c, const tune_opts *o, const fz_engine *start);
void tune_free(tune *t);
tune_result tune_status(const tune *t);
/* The planning problem of the run's moves (the case's [plan], move and crane). */
const plan_spec *tune_spec(const tune *t);
const char *tune_error(const tune *t);
/* A flag (set by a signal handler) that stops the run at the next evaluation. */
void tune_set_stop_flag(tune *t, volatile sig_atomic_t *flag);

/* Plan every training and validation move (in parallel), with the plan
 * margins of the options (tune_ref_plan_margin). */
tune_result tune_plan(tune *t);
/* Plan the same moves at the true limits, for their true time optima
 * (tune_ref_T_true, tune_fly_result.T_opt; nothing to do when the margins
 * are 1). tune_write_report calls it. A failure is not kept on t->status. */
tune_result tune_plan_true(tune *t);
/* Global stage (GN_ISRES) then local polish (LN_COBYLA), both with the
 * constraint max |eps| <= landing tolerance. TUNE_OK or
 * TUNE_INTERRUPTED (best so far kept) or a failure. */
tune_result tune_run(tune *t);
/* The best controller so far (the start before tune_run); owned by t. */
const fz_engine *tune_best(const tune *t);
double tune_best_objective(const tune *t);
double tune_start_objective(const tune *t);
/* The largest training |eps| (m) of the best and of the start controller:
 * the search ranks a controller by it first while it misses the landing
 * tolerance, so J may rise while it falls. */
double tune_best_max_eps(const tune *t);
double tune_start_max_eps(const tune *t);
long tune_evaluations(const tune *t);
/* Objective of a controller of the tuned structure over the training set
 * (J, and the largest |eps|, m). */
tune_result tune_objective(tune *t, const fz_engine *e, double *J, double *max_eps);
/* Seconds per evaluation of the objective (mean over the run). */
double tune_seconds_per_eval(const tune *t);
/* Multi-start ([tune] starts): NLopt's seed of start k (k = 0: seed itself,
 * so starts = 1 is the single tuning; the training noise stays on seed for
 * every start: one training objective). */
unsigned tune_start_seed(unsigned seed, int k);
/* Starts run so far, the one kept (its controller is tune_best; -1 before
 * tune_run) and start k's best J, max |eps| (m) and evaluations (NaN / -1
 * for a start not run). */
int tune_starts_run(const tune *t);
int tune_best_start(const tune *t);
double tune_start_J(const tune *t, int k, double *max_eps, long *evals);
/* With [tune] select_plants (tune_opts nselect > 0) the kept start is chosen
 * on them, not on the training result: each start's controller flies every
 * select plant at the training and validation moves; the start with the
 * fewest misses (not landed, |eps| > the landing tolerance, T_land > 1.05
 * T_opt or a touch-down faster than 0.2 m/s: rtg_track_family's criterion)
 * among the starts that meet the training constraint (max |eps| <= the
 * landing tolerance; all starts when none does) is kept, then the smaller
 * worst |eps|, then the better training result (better()), then the earlier
 * start. Start k's misses and worst |eps| (m)
 * of those flights (-1 / NaN without select plants or for a start not run). */
int tune_start_select(const tune *t, int k, double *worst_eps);
/* Start k's controller as FLL (the kept start's is tune_write_fll's, byte for
 * byte). TUNE_ERR_INPUT for a start not run. */
tune_result tune_write_start_fll(tune *t, int k, FILE *f);

/* The requirements of issue 6 checked on controller e: validation moves
 * (nominal plant): landed, tracking deviation <= dev_scale (25 mm), |eps| <=
 * the landing tolerance, |T_land - T_plan| <= time_frac (2%) of T_plan;
 * robustness plants: landed with |eps| <= the landing tolerance; training
 * flights: max |eps| <= the landing tolerance (the optimiser's constraint). */
typedef struct tune_check_result {
    int met;                                /* all of them */
    int val_fail, rob_fail, train_fail;     /* flights that miss */
    double val_max_dev, val_max_eps, val_max_trel, rob_max_eps, train_max_eps;
    char msg[2048];                         /* the misses, "; "-separated ("" when met) */
} tune_check_result;
/* 0, or -1 (a flight could not be made: message on t). */
int tune_check(tune *t, const fz_engine *e, tune_check_result *cr);

/* The tuned controller as FLL (fz_engine_write). */
tune_result tune_write_fll(tune *t, FILE *f);
/* JSON report: the plan margins, the requirements (tune_check of the tuned
 * and the starting controller), training, validation, robustness flights of
 * the tuned and the starting controller with a per-plant summary of each
 * set, the objective's history. Plans the true time optima first
 * (tune_plan_true). */
tune_result tune_write_report(tune *t, FILE *f);

/* Fly the validation (which = 1), training (0), robustness (2) or select (3:
 * every select plant at the training then the validation moves) flights of
 * controller e: n results into res[] (at most max). The order is the
 * report's. Returns the count, or -1 (message on t). */
int tune_fly_set(tune *t, const fz_engine *e, int which, tune_fly_result *res, double *d0, const char **plant,
                 int max);

#endif
