/* fuzzy.h: Mamdani fuzzy inference, fuzzylite FLL files, and the thesis's
 * fuzzy positioning controller flown in closed loop with the crane model
 * (public header of fuzzy/, prefix fz_).
 *
 * Thesis: L. Morrish 1996, ch. 7 (../shared/model.md, "The thesis
 * controller"). The engine is general; the flight core (fz_flight) is one
 * closed loop for every controller, on a plant that may differ from the
 * model; the thesis controller (fz_fly) is one of its back ends.
 *
 * Inference, as fuzzylite 6.0 does it (so results can be cross-checked with
 * Debian's `fuzzylite` program: the discretised centroid to 1e-7 of an
 * output's range, the exact one to fuzzylite's discretisation error):
 *   - membership functions, fuzzylite's formulas and edge conventions (its
 *     tolerance 1e-6 in comparisons with breakpoints), each with an optional
 *     height h in [0, 1] as last parameter:
 *       Triangle a b c, Trapezoid a b c d (a = -inf or d = inf give
 *       shoulders, as fuzzylite writes them), Ramp start end,
 *       Rectangle start end (h on [start, end]; -inf/inf ends allowed),
 *       Gaussian mean sd (sd > 0), GaussianProduct meanA sdA meanB sdB
 *       (1 between the means), Bell center width slope
 *       h / (1 + |(x - c)/w|^(2 slope)), Sigmoid inflection slope,
 *       SShape start end, ZShape start end, PiShape bl tl tr br (the
 *       product of an S and a Z; bl < tl <= tr < br), Cosine center width
 *       (h (1 + cos(2 pi (x - c) / w)) / 2 on |x - c| <= w/2), Spike center
 *       width h exp(-|10 (x - c) / w|), Discrete x1 y1 x2 y2 ... (linear
 *       between the pairs, x increasing, constant beyond the ends).
 *   - a rule's antecedent is propositions `V is [hedge]... TERM` (or
 *     `V is [hedge]... any`) joined by `and` (conjunction) and `or`
 *     (disjunction) with parentheses; as fuzzylite's parser, `and` binds
 *     tighter than `or` and both group from the left. Hedges, applied
 *     right to left: not 1 - x, very x^2, somewhat sqrt(x), seldom and
 *     extremely fuzzylite's piecewise ones, any (always 1). A proposition
 *     on a disabled input is 0. The degree is weight * antecedent.
 *   - a rule fires when its degree is >= 1e-6 (fuzzylite: Op::isGt(d, 0)) and
 *     its block is enabled; each consequent term (`W is [hedge]... T`, the
 *     hedges applied to the degree, and as in fuzzylite to the degree of the
 *     later conclusions of the rule too) is clipped (implication Minimum) or
 *     scaled (AlgebraicProduct) by the degree; aggregation Maximum. Several
 *     rules on one term reduce to the largest degree.
 *   - centroid defuzzification over the output's range, either
 *       FZ_CENTROID_EXACT:    with piecewise-linear terms only (Triangle,
 *                             Trapezoid, Ramp, Rectangle, Discrete) the exact
 *                             integral of the aggregated shape (upper
 *                             envelope of the clipped terms, integrated
 *                             analytically); when a curved term is active,
 *                             adaptive Gauss-Kronrod 7-15 between the
 *                             breakpoints and clip points, to about 1e-11 of
 *                             the range in the centroid (at most 5000
 *                             panels an output), or
 *       FZ_CENTROID_DISCRETE: fuzzylite's midpoint sum with the N of
 *                             `defuzzifier: Centroid N` (default 100,
 *                             1 <= N <= 10^6).
 *   - an output no rule fired takes its `default:` value (or, with
 *     `lock-previous: true`, its last finite value); with `lock-range: true`
 *     the value (default included) is bounded to the range. Inputs with
 *     `lock-range: true` are bounded to their range before inference.
 *
 * Conventions (NLopt/SUNDIALS style): functions returning fz_result return
 * FZ_OK (0) or a negative code, the message kept on the engine
 * (fz_engine_error). Loaders return NULL only when out of memory; check
 * fz_engine_status. *_free accepts NULL. The caller owns arrays it passes.
 */
#ifndef RTG_FUZZY_H
#define RTG_FUZZY_H

#include <stddef.h>
#include <stdio.h>

#include "crane.h"

typedef enum fz_result {
    FZ_OK = 0,
    FZ_ERR_PARSE = -1,  /* malformed FLL: "file:line: what is wrong" (exit status 2) */
    FZ_ERR_INPUT = -2,  /* bad argument or case value (exit status 2) */
    FZ_ERR_NOMEM = -3,  /* out of memory (exit status 1) */
    FZ_ERR_IO = -4,     /* a file could not be read or written (exit status 2) */
    FZ_ERR_MODEL = -5,  /* the crane model failed in the closed loop (exit status 1) */
    FZ_ERR_NAN = -6     /* an output came out NaN (no rule fired, default nan) */
} fz_result;
const char *fz_result_to_string(fz_result r);

/* ------------------------------------------------------------------ */
/* Engine                                                              */
/* ------------------------------------------------------------------ */
typedef struct fz_engine fz_engine;

typedef enum fz_centroid { FZ_CENTROID_EXACT = 0, FZ_CENTROID_DISCRETE = 1 } fz_centroid;

/* Read an FLL file / FLL text. name labels error messages ("name:line: ...").
 * The result has all inference buffers allocated; process never allocates. */
fz_engine *fz_engine_load(const char *path);
fz_engine *fz_engine_parse(const char *text, const char *name);
/* Deep copy (e.g. one per thread). NULL when out of memory. */
fz_engine *fz_engine_clone(const fz_engine *e);
void fz_engine_free(fz_engine *e);
fz_result fz_engine_status(const fz_engine *e);
const char *fz_engine_error(const fz_engine *e);   /* "" when none */
const char *fz_engine_name(const fz_engine *e);

/* Write as fuzzylite 6.0 FLL (numbers round-trip exactly). */
fz_result fz_engine_write(fz_engine *e, FILE *f);

/* Variables, in file order. Names are owned by the engine. */
int fz_engine_ninputs(const fz_engine *e);
int fz_engine_noutputs(const fz_engine *e);
const char *fz_engine_input_name(const fz_engine *e, int i);
const char *fz_engine_output_name(const fz_engine *e, int j);
int fz_engine_input_index(const fz_engine *e, const char *name);  /* -1 if absent */
int fz_engine_output_index(const fz_engine *e, const char *name); /* -1 if absent */
void fz_engine_input_range(const fz_engine *e, int i, double *min, double *max);
void fz_engine_output_range(const fz_engine *e, int j, double *min, double *max);

/* Centroid method of every output (default FZ_CENTROID_EXACT), and the
 * discretised centroid's N of output j (1 <= N <= 10^6; j = -1: all outputs). */
void fz_engine_set_centroid(fz_engine *e, fz_centroid mode);
fz_result fz_engine_set_resolution(fz_engine *e, int j, int n);
int fz_engine_resolution(const fz_engine *e, int j);

/* One inference: in[ninputs] -> out[noutputs]. Allocation-free. Returns
 * FZ_OK, FZ_ERR_INPUT (a NaN input; outputs set to NaN) or FZ_ERR_NAN (an
 * output is NaN, e.g. nothing fired and its default is nan). */
fz_result fz_engine_process(fz_engine *e, const double *in, double *out);
/* Forget lock-previous values. */
void fz_engine_reset(fz_engine *e);
/* Number of rules fired by the last process call (all blocks). */
int fz_engine_nfired(const fz_engine *e);

/* Rule blocks and rules (the thesis's "rules modifier" switches by these).
 * Rules are numbered over all blocks in file order. */
int fz_engine_nblocks(const fz_engine *e);
const char *fz_engine_block_name(const fz_engine *e, int b);
int fz_engine_block_index(const fz_engine *e, const char *name); /* -1 if absent */
fz_result fz_engine_set_block_enabled(fz_engine *e, int b, int enabled);
int fz_engine_nrules(const fz_engine *e);
double fz_engine_rule_weight(const fz_engine *e, int r);
fz_result fz_engine_set_rule_weight(fz_engine *e, int r, double w); /* 0 <= w <= 1 */

/* Tunable parameters: every finite parameter of every term, in file order
 * (inputs, then outputs; within a term its parameters in FLL order, for
 * Discrete the x of each pair). Heights, Discrete's membership values and
 * infinite shoulder ends are not parameters. set validates each term as the
 * reader does (Triangle a<=b<=c, Trapezoid a<=b<=c<=d, Ramp start != end,
 * widths and standard deviations > 0, Discrete x increasing, ...), all
 * finite, and changes nothing on failure. */
int fz_engine_nparams(const fz_engine *e);
void fz_engine_get_params(const fz_engine *e, double *p);
fz_result fz_engine_set_params(fz_engine *e, const double *p);
/* "var.term.k" (k = the parameter's index within its term) into buf; returns buf. */
const char *fz_engine_param_name(const fz_engine *e, int k, char *buf, size_t len);
/* The FLL line of the term parameter k belongs to (0 if unknown, e.g. out of
 * range), and the name the engine was read under (the file path given to
 * fz_engine_load, the name given to fz_engine_parse): for "file:line: ..." */
int fz_engine_param_line(const fz_engine *e, int k);
const char *fz_engine_source(const fz_engine *e);

/* ------------------------------------------------------------------ */
/* The flight core: one closed loop for every controller               */
/* ------------------------------------------------------------------ */
/* fz_flight flies a task (the crane model the controller knows, its start
 * and its target) with any controller behind the small fz_controller
 * interface, on a plant (the crane the controller really flies: fz_plant,
 * the case's [plant]). The thesis controller (fz_fly, below) and the
 * tuner's tracking controller (tuner/tune.h, tune_fly) are its two back
 * ends. Every control period T_c (0.01 s):
 *   1. the controller reads the sensed state (fz_sense: encoders exact, the
 *      cable length with the plant's offset, the spreader position through
 *      the plant's camera: noise, delay, sample rate) and returns commanded
 *      accelerations of the motored coordinates;
 *   2. the commands are saturated (fz_saturate): to the acceleration limits
 *      and to (+-v_max - v)/T_c, so no speed limit is exceeded at the next
 *      period;
 *   3. the plant's drives turn a command a_c into gain a_c through a
 *      first-order lag (time constant lag; 0: none), the acceleration over
 *      the period being the lag's exact mean;
 *   4. the plant (the task's model with the plant's damping, payload and
 *      wind force) is integrated over the period: one classical RK4 step
 *      (crane_rk4, [fuzzy] integrator = rk4, the default) or CVODES
 *      (integrator = cvodes);
 *   5. touch-down, the one rule for every controller: the period in which
 *      the spreader height z_s reaches 0 is redone by CVODES with its z_s
 *      root function (crane_sim_propagate, the case's [sim] rtol and atol),
 *      and there eps = x_c - x_s, the vertical and horizontal spreader
 *      speeds are taken.
 * The hoist is not stopped at cable_max: with z_T = cable_max the spreader
 * touches down at l = sqrt(z_T^2 + r^2) >= cable_max, an overrun of
 * r^2/(2 l) (micrometres), which the result reports (max_l). A swing that
 * grows beyond 0.9 l ends the flight as FZ_ERR_MODEL. */

/* The case handle type of model/crane.h. */
struct crane_case;

/* What a flight flies: the controller's nominal crane, the true actuator
 * limits (commands are saturated to these), the start state and the target. */
typedef struct fz_task {
    crane_params params;      /* the nominal model (the plant perturbs a copy) */
    crane_limits limits;      /* actuator limits */
    double x0[CRANE_NX];      /* start state */
    double target;            /* container centre x_c, global X, m */
    double landing_tolerance; /* |eps| allowed at touch-down, m */
    double skew_tolerance;    /* |skew| allowed at touch-down (within3), rad (0: 0.24 deg, a 25 mm
                               * corner offset on a 40 ft container) */
    /* 3D flights (issue 17; all 0 from memset or fz_task_from_case: planar) */
    int full;                 /* 1: integrate every state (gantry X, Y, yaw, trolley, hoist, swing in
                               * both directions, skew) even where the start is planar */
    double target_y;          /* container centre y_c, global Y, m (planar: the gantry's y_v) */
    double target_theta;      /* container heading, global yaw, rad: the skew at touch-down is
                               * theta_v + theta_s - target_theta */
} fz_task;
/* The ch. 7 task of a case: crane parameters and limits from the case,
 * start from [initial] with the trolley at global X = target + d0 (x_T =
 * target + d0 - x_v, vehicle frame) and l = cable_start unless [initial]
 * gives x_T or l, at rest; the target and landing tolerance from [move].
 * The case must have loaded (crane_case_status CRANE_OK). */
void fz_task_from_case(const struct crane_case *c, fz_task *t);
/* The same task with the trolley started d0 from the target instead. */
void fz_task_set_d0(fz_task *t, double d0);

/* The crane a controller really flies, when it differs from its model
 * (the case's [plant] section; key names in ../shared/interfaces.md). */
typedef struct fz_plant {
    char name[64];              /* label in reports ([plant] name; default "nominal", "custom" when a key is given) */
    double damping_r_scale;     /* plant D_r = scale * model D_r (1) */
    double damping_alpha_scale; /* D_alpha (1) */
    double damping_theta_scale; /* D_theta (1) */
    double r_x, r_y;            /* initial swing added to the start state, m (0) */
    double v_r_x, v_r_y;        /* initial swing rate added, m/s (0) */
    double trolley_gain, hoist_gain, gantry_gain; /* actual / commanded acceleration, 1 (1) */
    double trolley_lag, hoist_lag, gantry_lag;    /* first-order drive lag, s (0) */
    double noise_sd;            /* sensed spreader position: Gaussian noise, standard deviation, m (0) */
    double sense_delay;         /* its delay, s (0) */
    double sense_rate;          /* its sample rate, Hz (0: every control period) */
    double sense_stamp;         /* 1 (the default): the camera time-stamps its frames, the stamp the
                                 * exposure's time on the controller's clock (fz_sense.t_x_s); 0: it
                                 * does not (t_x_s NAN) */
    double sense_stamp_error;   /* the stamp's constant error, s (0): a camera clock off the controller's */
    unsigned long long seed;    /* of the noise (splitmix64 + Box-Muller) (0) */
    double cable_offset;        /* measured minus true cable length, m (0) */
    double wind_force;          /* steady horizontal force on the spreader along global X, N (0) */
    double wind_force_y;        /* the same along global Y, N (0) */
    double wind_gust;           /* gust amplitude, N (0): the force is
                                 * F (1 + wind_gust/|F| (1 - cos(2 pi t / wind_gust_period)) / 2),
                                 * along +X when there is no steady force */
    double wind_gust_period;    /* s (8) */
    double payload_mass;        /* container on the spreader, kg (0): adds to m_s, I_s scales in proportion */
} fz_plant;
void fz_plant_nominal(fz_plant *p);
/* Read [plant] over *p (nominal first). Every key is range-checked;
 * errors land on the case (crane_case_fail). Returns FZ_OK or FZ_ERR_INPUT. */
fz_result fz_plant_from_case(struct crane_case *c, fz_plant *p);
/* Plant files: a file ending in ".ini" is one plant (its [plant] section,
 * name defaulting to the file's base name); any other file is a list, one
 * plant file per line (relative to the list's folder; '#' starts a
 * comment). Loads at most max plants into out[]; returns the count, or -1
 * with "file:line: what is wrong" in err. */
int fz_plant_load(const char *path, fz_plant *out, int max, char *err, size_t errlen);
/* The plant's version of the task's model parameters (damping, payload). */
void fz_plant_params(const fz_plant *pl, const crane_params *model, crane_params *out);

/* What the controller senses at the start of a period. */
typedef struct fz_sense {
    double t;          /* s */
    double x_T, v_T;   /* trolley position (vehicle frame), m, and speed, m/s (encoder, exact) */
    double X_T;        /* trolley global X, m */
    double l, v_l;     /* cable length as measured (true + cable_offset), m; its rate, m/s */
    double x_s;        /* spreader centre, global X, m, through the camera (noise, delay, sample and hold) */
    double t_x_s;      /* the held x_s's frame time stamp: the time its image was taken (the true
                        * x_s then), plus the plant's sense_stamp_error, on the controller's clock, s;
                        * t - t_x_s is the sample's age. NAN when the camera does not stamp its frames */
    double z_s;        /* spreader height above the container top from the measured cable, m */
    double target;     /* x_c, m */
    double period;     /* T_c, s */
    /* 3D (issue 17), sensed in every flight (planar flights: still gantry,
     * y_s and theta_s near 0; planar controllers ignore them): */
    double x_v, y_v, theta_v;       /* gantry position, m, and yaw, rad (encoders, exact) */
    double v_x_v, v_y_v, v_theta_v; /* their rates, m/s, rad/s */
    double Y_T;        /* trolley global Y, m */
    double y_s;        /* spreader centre, global Y, m, through the camera (noise_sd, delay, rate as x_s;
                        * its own noise stream) */
    double theta_s;    /* spreader skew relative to the trolley, rad, through the camera (delay and rate
                        * as x_s; noise sqrt(2) noise_sd / b: the two ends of the spreader, b apart) */
    double target_y;   /* y_c, m */
    double target_theta; /* container heading, rad */
} fz_sense;

/* Speed-aware saturation of commanded accelerations u[CRANE_NU] (motored
 * coordinates) against lim: |u_i| <= acc_i and |v_i + u_i T_c| <= vel_i. */
void fz_saturate(const crane_limits *lim, const double v[CRANE_NU], double period, double u[CRANE_NU]);

/* A controller. step returns commanded accelerations u[CRANE_NU] (entries
 * it leaves alone stay 0) and FZ_OK, or a failure with the reason in err.
 * reference (may be NULL) gives the planned spreader at t (global X and
 * height), for the tracking deviation. t_max (INFINITY: none) ends the
 * flight earlier than the options' t_max; T_ref is the reference's T (NaN
 * without one). */
typedef struct fz_controller {
    void *self;
    fz_result (*reset)(void *self, const fz_task *task);
    fz_result (*step)(void *self, const fz_sense *s, double u[CRANE_NU], char *err, size_t errlen);
    void (*reference)(void *self, double t, double *x_s, double *z_s);
    double t_max;
    double T_ref;
    /* 3D reference (may be NULL; when given it is used instead of reference):
     * the planned spreader p[3] (global X, Y, height) at t, the tracking
     * deviation then the 3D distance. */
    void (*reference3)(void *self, double t, double p[3]);
} fz_controller;

typedef struct fz_fly_opts {
    double control_period; /* s (0.01, the thesis's) */
    double t_max;          /* give up after this long, s (120) */
    double tgo_switch;     /* the thesis controller's lowering gate, s (20/3) */
    double dt_out;         /* trajectory sample interval, s (0.05); 0: every period */
    int rk4;               /* 1 (default): one classical RK4 step per period (the
                            * thesis's integrator); 0: each period by CVODES; both
                            * redo the touch-down period by CVODES. [fuzzy]
                            * integrator = rk4 | cvodes */
    double rtol, atol;     /* CVODES tolerances (the case's [sim] rtol, atol; 1e-8, 1e-10) */
} fz_fly_opts;
void fz_fly_opts_default(fz_fly_opts *o);
/* Read the [fuzzy] section (control_period, t_max, tgo_switch, dt_out,
 * integrator) and [sim] rtol, atol into o (defaults first); errors land
 * on the case. Returns FZ_OK or FZ_ERR_INPUT. */
fz_result fz_fly_opts_from_case(struct crane_case *c, fz_fly_opts *o);

typedef struct fz_fly_result {
    int landed;          /* touched down (z_s reached 0) before t_max */
    int within;          /* landed and |eps| <= landing_tolerance */
    double T_land;       /* s (t_max if not landed) */
    double eps_m;        /* x_c - x_s at touch-down, m */
    double v_land_m_s;   /* vertical touch-down speed (downwards positive), m/s */
    double u_land_m_s;   /* horizontal spreader speed rel. to the container, m/s */
    double max_abs_aT, max_abs_vT, max_abs_al, max_abs_vl; /* commanded acc., speeds, over the flight */
    double min_l, max_l;
    long nperiods;
    double max_track_dev_m; /* max |(x_s, z_s) - reference| over the flight (NaN: no reference) */
    double T_plan;       /* the reference's T, s (NaN: none) */
    double T_opt;        /* the move's time optimum, s (NaN: not known) */
    /* 3D (issue 17), set in every flight that lands: */
    double eps_y_m;      /* y_c - y_s at touch-down, m */
    double skew_rad;     /* theta_v + theta_s - target_theta at touch-down, rad */
    int within3;         /* landed, |eps|, |eps_y| <= landing_tolerance and |skew| <= skew_tolerance */
    double cable_offset_est; /* 2D tracking controller (tuner/track.c replan_cable): the cable sensor's
                              offset it corrected at the end of the flight, m (0: none) */
    int nreplan, nreplan_fail; /* 2D tracking controller (tuner/track.c): the re-plans installed, and
                              those that failed in Ipopt (the reference flown kept; a re-plan refused
                              as ending too late, replan_damping_late, is neither) */
} fz_fly_result;

/* Per sample (t = 0, every dt_out, touch-down): t, true state x[16],
 * commanded inputs u[5], true spreader position p_s[3]. Nonzero stops. */
typedef int (*fz_fly_sample_fn)(void *user, double t, const double *x, const double *u,
                                const double *p_s);

/* Fly task with controller ctl on plant pl (NULL: the model itself).
 * Returns FZ_OK (landed or not: see res), FZ_ERR_INPUT (the spreader starts
 * at or below the container, a bad plant), FZ_ERR_MODEL (the model or the
 * controller failed; err says when), FZ_ERR_NOMEM. res->T_plan is
 * ctl->T_ref; T_opt is left NaN. Thread safe for distinct controllers. */
fz_result fz_flight(const fz_task *task, fz_controller *ctl, const fz_plant *pl, const fz_fly_opts *o,
                    fz_fly_sample_fn fn, void *user, fz_fly_result *res, char *err, size_t errlen);

/* ------------------------------------------------------------------ */
/* The thesis controller (ch. 7)                                       */
/* ------------------------------------------------------------------ */
/* A compatible controller (the shipped cases/thesis.fll, or any FLL) has
 * outputs named `aT` (trolley acceleration x_T'', m/s^2) and `al`
 * (lowering acceleration l'', m/s^2) and inputs among
 *   Dx   x_c - x_T (global), m             vT   trolley speed x_T', m/s
 *   D    spreader height above the container top z_s, m
 *   vl   lowering speed l', m/s            tgo  the rules modifier's time
 *                                               to go |Dx|/|vT|, s (latched
 *                                               to 0 once below tgo_switch)
 * The rules modifier is expressed inside the FLL (see cases/thesis.fll): the
 * two trolley rule sets are gated by crisp terms of Dx (|Dx| <= 6 m: set 1,
 * else set 2) and the lowering rules by a crisp term of tgo, so a rule's
 * effective weight is 0 or 1 exactly as the thesis's rule weights, and
 * fuzzylite evaluates the same controller from the same inputs. */

/* The shipped controller cases/thesis.fll, compiled in (NUL-terminated
 * FLL text, static storage): fz_engine_parse(fz_thesis_fll(), name). */
const char *fz_thesis_fll(void);
/* 1 if e has the thesis controller's outputs and inputs (why not in err). */
int fz_is_thesis_compatible(const fz_engine *e, char *err, size_t errlen);

/* Fly task with the thesis-style controller e (its lock-previous state
 * reset; used, not kept) on plant pl (NULL: the model) through fz_flight.
 * FZ_ERR_INPUT when e is not compatible. */
fz_result fz_fly(const fz_task *task, fz_engine *e, const fz_plant *pl, const fz_fly_opts *o,
                 fz_fly_sample_fn fn, void *user, fz_fly_result *res, char *err, size_t errlen);

#endif
