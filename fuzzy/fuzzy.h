/* fuzzy.h: Mamdani fuzzy inference, fuzzylite FLL files, and the thesis's
 * fuzzy positioning controller flown in closed loop with the crane model
 * (public header of fuzzy/, prefix fz_).
 *
 * Thesis: L. Morrish 1996, ch. 7 (../shared/model.md, "The thesis
 * controller"). The engine is general; the closed loop (fz_fly_*) is the
 * ch. 7 two-dimensional task.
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
/* The thesis controller in closed loop (ch. 7)                        */
/* ------------------------------------------------------------------ */
/* A compatible controller (the shipped cases/thesis.fll, a tuner's output)
 * has outputs named `aT` (trolley acceleration x_T'', m/s^2) and `al`
 * (lowering acceleration l'', m/s^2) and inputs among
 *   Dx   x_c - x_T, m                      vT   trolley speed x_T', m/s
 *   D    spreader height above the container top z_s, m
 *   vl   lowering speed l', m/s            tgo  the rules modifier's time
 *                                               to go |Dx|/|vT|, s (latched
 *                                               to 0 once below 20/3 s)
 * The rules modifier is expressed inside the FLL (see cases/thesis.fll): the
 * two trolley rule sets are gated by crisp terms of Dx (|Dx| <= 6 m: set 1,
 * else set 2) and the lowering rules by a crisp term of tgo, so a rule's
 * effective weight is 0 or 1 exactly as the thesis's rule weights, and
 * fuzzylite evaluates the same controller from the same inputs. */
typedef struct fz_fly_opts {
    double control_period; /* s (0.01, the thesis's) */
    double t_max;          /* give up after this long, s (120) */
    double tgo_switch;     /* lowering gate, s (20/3) */
    double dt_out;         /* trajectory sample interval, s (0.05); 0: every period */
    int rk4;               /* 1 (default): one classical RK4 step per period (the
                            * thesis's integrator), the touch-down period redone
                            * by CVODES with its z_s root function; 12x faster
                            * than 0: each period by CVODES (crane_sim_propagate,
                            * the case's [sim] rtol/atol), which it matches to
                            * 0.01 mm in eps. [fuzzy] integrator = rk4 | cvodes */
} fz_fly_opts;
void fz_fly_opts_default(fz_fly_opts *o);

typedef struct fz_fly_result {
    int landed;          /* touched down (z_s reached 0) before t_max */
    int within;          /* landed and |eps| <= landing_tolerance */
    double T_land;       /* s (t_max if not landed) */
    double eps_m;        /* x_c - x_s at touch-down, m */
    double v_land_m_s;   /* vertical touch-down speed (downwards positive), m/s */
    double u_land_m_s;   /* horizontal spreader speed rel. to the container, m/s */
    double max_abs_aT, max_abs_vT, max_abs_al, max_abs_vl; /* over the flight */
    double min_l, max_l;
    long nperiods;
} fz_fly_result;

/* Per sample: t, state x[16], inputs u[5], spreader position p_s[3]. */
typedef int (*fz_fly_sample_fn)(void *user, double t, const double *x, const double *u,
                                const double *p_s);

/* The shipped controller cases/thesis.fll, compiled in (NUL-terminated
 * FLL text, static storage): fz_engine_parse(fz_thesis_fll(), name). */
const char *fz_thesis_fll(void);

/* The case handle type of model/crane.h. */
struct crane_case;
/* Fly the case's [move] with controller e from the ch. 7 start state: crane
 * parameters and limits from the case, gantry still at [initial] x_v,
 * trolley at x_T = target - d0 - x_v (vehicle frame), l = cable_start, at
 * rest. Controls are held over each period (crane_sim_propagate), touch-down
 * is found by the model's z_s root function. Limits: the controller's
 * outputs are saturated to the acceleration limits and, so no speed limit
 * is exceeded at the next period, to (+-v_max - v)/period; lowering stops at
 * cable_max. err receives a message on failure. fn may be NULL. */
fz_result fz_fly(const struct crane_case *c, fz_engine *e, const fz_fly_opts *o,
                 fz_fly_sample_fn fn, void *user, fz_fly_result *res, char *err, size_t errlen);

/* Read the [fuzzy] section (control_period, t_max, tgo_switch, dt_out) into o
 * (defaults first); errors land on the case. Returns 0 or -1. */
int fz_fly_opts_from_case(struct crane_case *c, fz_fly_opts *o);

#endif
