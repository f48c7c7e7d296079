/* crane.h: the RTG crane model (public header of model/, prefix crane_).
 *
 * Physics: ../shared/model.md (thesis L. Morrish 1996, chs 2, 3, 5). The
 * multi-cable model (MCM) has eight generalized coordinates, in this order:
 *   0 x_v      vehicle (gantry) position X, m          motored
 *   1 y_v      vehicle position Y, m                   motored
 *   2 theta_v  vehicle yaw, rad                        motored
 *   3 x_T      trolley position along the beam, m      motored
 *   4 l        cable length, m                         motored
 *   5 r_x      spreader swing, vehicle X, m            free
 *   6 r_y      spreader swing, vehicle Y, m            free
 *   7 theta_s  spreader rotation rel. to trolley, rad  free (frozen for hoist model none)
 * The state x[16] is the eight positions followed by their eight rates. The
 * input u[5] is the acceleration of the five motored coordinates (m/s^2,
 * rad/s^2 for theta_v).
 *
 * Conventions (SUNDIALS/NLopt style): every function returning crane_result
 * returns CRANE_OK (0) on success and a negative code on failure, with the
 * message kept on the handle (crane_case_error, crane_sim_error). Objects are
 * created by *_create / *_load and released by *_free, which accepts NULL.
 * Arrays passed in are copied; output arrays are owned by the caller.
 */
#ifndef RTG_CRANE_H
#define RTG_CRANE_H

#include <stddef.h>
#include <stdio.h>

#include "rtg_util.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define CRANE_NQ 8
#define CRANE_NX 16
#define CRANE_NU 5

enum crane_coord {
    CRANE_X_V = 0, CRANE_Y_V, CRANE_THETA_V, CRANE_X_T, CRANE_L,
    CRANE_R_X, CRANE_R_Y, CRANE_THETA_S
};
/* rate of coordinate i is x[CRANE_NQ + i] */
#define CRANE_RATE(i) (CRANE_NQ + (i))

typedef enum crane_result {
    CRANE_OK = 0,
    CRANE_ERR_INPUT = -1,   /* bad input: case file, key, value, CSV (exit status 2) */
    CRANE_ERR_SOLVER = -2,  /* the integrator failed (exit status 1) */
    CRANE_ERR_NOMEM = -3,   /* out of memory (exit status 1) */
    CRANE_ERR_IO = -4       /* a file could not be read or written (exit status 2) */
} crane_result;
const char *crane_result_to_string(crane_result r);

typedef enum crane_hoist { CRANE_HOIST_NONE = 0, CRANE_HOIST_QUADRATIC, CRANE_HOIST_EXACT } crane_hoist;
typedef enum crane_kind { CRANE_MODEL_MCM = 0, CRANE_MODEL_CABLES } crane_kind;

/* Physical parameters, SI. Defaults (crane_params_default) are the thesis data. */
typedef struct crane_params {
    double a;          /* trolley/spreader width, m (1.765) */
    double b;          /* trolley/spreader length, m (4.938) */
    double m_s;        /* spreader mass, kg */
    double I_s;        /* spreader yaw inertia, kg m^2 */
    double D_r;        /* radial swing damping, 1/s */
    double D_alpha;    /* tangential swing damping, 1/s */
    double D_theta;    /* rotational damping, 1/s */
    double z_T;        /* trolley height above the reference (container top in ch. 7), m */
    double g;          /* gravity, m/s^2 */
    crane_hoist hoist; /* rotational hoist model */
    crane_kind kind;   /* MCM (Lagrangian) or the four-cable multibody reference */
    double EA;         /* cable axial stiffness E*A, N (multibody model) */
    double cable_damping; /* cable axial damping ratio (multibody model), 1 */
    double F_s[2];     /* external horizontal force on the spreader (wind), global X and Y, N (0): the
                        * generalised force (dp_s/dq_f)^T F on the free coordinates (MCM only) */
} crane_params;
void crane_params_default(crane_params *p);
/* half diagonal R = sqrt(a^2 + b^2)/2, m */
double crane_params_R(const crane_params *p);
/* rotational hoist q(l, theta_s) of the dynamics' hoist model, m */
double crane_hoist_q(const crane_params *p, double l, double theta_s);

/* Limits (magnitudes), SI. acc[i], vel[i] for motored coordinate i (0..4). */
typedef struct crane_limits {
    double acc[CRANE_NU];
    double vel[CRANE_NU];
    double cable_min, cable_max;     /* m */
    double trolley_min, trolley_max; /* m, vehicle frame */
} crane_limits;
void crane_limits_default(crane_limits *lim);

/* ------------------------------------------------------------------ */
/* Case files                                                          */
/* ------------------------------------------------------------------ */
/* A case is an INI file plus --set overrides. The model module parses the
 * sections [crane] [limits] [initial] [inputs] [move] [sim]; other modules
 * read their own sections ([plan], [fuzzy], [tune] ...) through the
 * crane_case_get_* accessors. Every entry records its file and line; an
 * entry nobody read is reported by crane_case_check_unused, so a typo is an
 * error, not a silent default. */
typedef struct crane_case crane_case;

/* One motored coordinate's input: piecewise-constant accelerations. */
typedef struct crane_profile {
    int n;            /* number of pieces */
    double *acc;      /* acceleration of piece k (SI) */
    double *dur;      /* duration of piece k, s */
} crane_profile;

typedef struct crane_move {
    double target;            /* container centre x_c (global X), m */
    double d0;                /* trolley start: global X = target + d0 (so D_x = x_c - x_T0 = -d0), m */
    double cable_start, cable_end; /* m */
    double landing_tolerance; /* m (0.025) */
    double sway_tolerance;    /* m (0.001) */
    /* 3D moves (issue 17; read by the planner, plan_spec_set_move3d) */
    double gantry_d0;         /* gantry X travel: x_v at the start minus x_v at the end, m (0) */
    double target_y;          /* container centre, global Y, m (NAN: the gantry keeps its Y) */
    double theta_v_end;       /* gantry yaw at the end, rad (NAN: as at the start); key theta_v_end_deg */
    double skew_tolerance;    /* residual spreader skew, rad (0.1 deg); key skew_tolerance_deg */
} crane_move;

/* [sim] method: cvodes (Adams, variable order), rk4 (fixed step dt_rk4), erk (ARKODE's explicit
 * Verner 8(5)6 pair with error control at rtol/atol: whole-case runs without sensitivities) */
typedef enum crane_method { CRANE_METHOD_CVODES = 0, CRANE_METHOD_RK4, CRANE_METHOD_ERK } crane_method;

typedef struct crane_simopts {
    double t_end;   /* s */
    double dt_out;  /* output interval, s */
    double rtol, atol;
    crane_method method;
    double dt_rk4;  /* fixed step of the RK4 option, s (0.01, as the thesis) */
    double max_steps; /* CVODES steps allowed between two outputs (200000) */
    double h_min;     /* smallest CVODES step, s (0: none) */
    double max_output_bytes; /* largest trajectory CSV a case may ask for (4e9) */
} crane_simopts;

/* Load a case: path may be NULL (defaults only). sets[] are "section.key=value"
 * strings. Returns NULL only on allocation failure; check crane_case_status. */
crane_case *crane_case_load(const char *path, int nset, const char *const *sets);
crane_result crane_case_status(const crane_case *c);
const char *crane_case_error(const crane_case *c);
void crane_case_free(crane_case *c);
const char *crane_case_path(const crane_case *c);

/* The model's parsed sections (valid when status is CRANE_OK). */
const crane_params *crane_case_params(const crane_case *c);
const crane_limits *crane_case_limits(const crane_case *c);
const double *crane_case_initial(const crane_case *c);   /* x0[16] */
const crane_profile *crane_case_inputs(const crane_case *c); /* [CRANE_NU] */
int crane_case_has_motion_file(const crane_case *c);
/* How a motion file's motor column was smoothed (model/motion.c): returns 1
 * and fills out for a motored coordinate the log drives, 0 otherwise. */
typedef struct crane_motion_fit {
    int present;
    const char *column;   /* "x_T", ... */
    const char *method;   /* "discrepancy" (a noise level was stated) or "gcv" */
    const char *note;     /* NULL, or why lambda sits at the end of its range */
    double noise;         /* stated noise (m, rad), 0: none */
    double lambda;        /* penalty weight on the integral of s'''(t)^2 (the jerk), s^5 */
    double edf;           /* effective degrees of freedom, tr H */
    double rms;           /* residual RMS of the fit (m, rad) */
    double peak_vel, t_peak_vel; /* fitted peak |speed| over the replay and when (simulation time) */
    double peak_acc, t_peak_acc; /* fitted peak |acceleration| (before any clipping) and when */
    int ncoef, nsamples;
    int clip;             /* [inputs] clip = true */
    int clipped;          /* lambda was raised from lambda_chosen to keep within the limits */
    double lambda_chosen; /* the discrepancy/GCV choice before that */
    double loglam_max;    /* (internal) top of the searched range */
    double end_speed;     /* fitted speed at the log's last sample: braked to rest at the acceleration limit after it */
} crane_motion_fit;
int crane_case_motion_fit(const crane_case *c, int coord, crane_motion_fit *out);
const crane_move *crane_case_move(const crane_case *c);
const crane_simopts *crane_case_sim(const crane_case *c);
/* true if the key was given in the file or by --set */
int crane_case_given(const crane_case *c, const char *section, const char *key);

/* Accessors for other modules' sections. Each marks the entry used. They
 * return CRANE_OK with *out = def when the key is absent, CRANE_ERR_INPUT
 * with a "file:line: [sec] key: ..." message on the case otherwise. */
crane_result crane_case_get_double(crane_case *c, const char *section, const char *key,
                                   double def, double *out);
crane_result crane_case_get_int(crane_case *c, const char *section, const char *key,
                                int def, int *out);
/* string: returns pointer into the case (or def); valid while the case lives */
crane_result crane_case_get_string(crane_case *c, const char *section, const char *key,
                                   const char *def, const char **out);
/* An output of rows x columns numbers (up to 16 bytes each) against [sim]
 * max_output_bytes, before the run: CRANE_OK, or CRANE_ERR_INPUT with the
 * message naming section.key (the key that sets the rows, e.g. [fuzzy]
 * dt_out). The model checks its own trajectory CSV ([sim] dt_out). */
crane_result crane_case_check_output(crane_case *c, const char *section, const char *key, double rows, int columns);
/* Set an error on the case for an entry (used by other modules' validation). */
crane_result crane_case_fail(crane_case *c, const char *section, const char *key, const char *fmt, ...);
/* After every module has read its sections: error for any entry not read. */
crane_result crane_case_check_unused(crane_case *c);

/* ------------------------------------------------------------------ */
/* Equations of motion                                                 */
/* ------------------------------------------------------------------ */
/* xdot = f(x, u) for the MCM/SCM. Returns 0, or 1 (recoverable: cable
 * nearly horizontal or l outside sqrt(2)R with rotation). */
int crane_rhs(const crane_params *p, const double x[CRANE_NX], const double u[CRANE_NU],
              double xdot[CRANE_NX]);
/* Exact Jacobians: J[i*16 + j] = d xdot_i / d x_j, Ju[i*5 + k] = d xdot_i / d u_k
 * (row major). Either may be NULL. */
int crane_rhs_jac(const crane_params *p, const double x[CRANE_NX], const double u[CRANE_NU],
                  double xdot[CRANE_NX], double *J, double *Ju);
/* crane_rhs_jac's in-plane block, closed form, in the planar state (theta_v,
 * r_y, theta_s and their rates 0, u_y_v = u_theta_v = 0, no force across the
 * plane, F_s[1] = 0; a force along X, F_s[0], enters r_x'' as the constant
 * F_x / m_s inside the bracket of planar_rhs, so its derivatives are the
 * bracket's times the same factor: exact, where crane_rhs_jac takes the
 * force's by central differences): xdot as crane_rhs; of J and Ju the rows and columns of x_v,
 * x_T, l, r_x and their rates (the entries that couple
 * them; every other entry is 0, not the out-of-plane pendulum's). For
 * callers that integrate only in-plane states (the planner's RK4 with
 * sensitivities). Returns 0; 1 outside the domain; -1 when (x, u, p) is not
 * planar (call crane_rhs_jac). */
int crane_rhs_jac_plane(const crane_params *p, const double x[CRANE_NX], const double u[CRANE_NU],
                        double xdot[CRANE_NX], double *J, double *Ju);
/* Parameters with exact sensitivities: d xdot / d par, J[i*CRANE_NPAR + k]
 * (the damping enters the free accelerations linearly: M^-1 db/dD). */
enum { CRANE_PAR_D_R = 0, CRANE_PAR_D_ALPHA, CRANE_PAR_D_THETA, CRANE_NPAR };
int crane_rhs_dpar(const crane_params *p, const double x[CRANE_NX], const double u[CRANE_NU],
                   double dfdp[CRANE_NX * CRANE_NPAR]);
/* Spreader centre position and velocity (global frame) and total energy
 * T + U (J). Any output may be NULL. */
void crane_spreader(const crane_params *p, const double x[CRANE_NX], double p_s[3], double v_s[3],
                    double *energy);
/* d p_s / d x and d v_s / d x, row major 3 x 16. Either may be NULL. */
void crane_spreader_jac(const crane_params *p, const double x[CRANE_NX], double *dp_s, double *dv_s);

/* ------------------------------------------------------------------ */
/* Integration with CVODES                                             */
/* ------------------------------------------------------------------ */
typedef struct crane_sim crane_sim;

crane_sim *crane_sim_create(const crane_params *p, double rtol, double atol);
void crane_sim_free(crane_sim *s);
const char *crane_sim_error(const crane_sim *s);
/* Integrate only the positions and rates of coordinates coords[0..nq-1]
 * (default: all eight). The others are held at their values in x0, which
 * is exact when they are at rest and unexcited: a frozen motored coordinate
 * needs zero rate and input; a frozen r_y needs y_v and theta_v frozen, a
 * frozen theta_s needs theta_v frozen, a frozen r_x needs x_v, x_T and
 * theta_v frozen, each at rest at zero. The 2D chapter-7 task integrates
 * {x_T, l, r_x}: 6 states instead of 16. crane_sim_propagate checks this and
 * fails with CRANE_ERR_INPUT otherwise. Sensitivities may be requested only
 * for active states; rows of frozen states are zero. */
crane_result crane_sim_set_active(crane_sim *s, int nq, const int *coords);
/* Adams with fixed-point (functional) iteration instead of Newton's (on != 0;
 * default off), for integrations without sensitivities: no Jacobian and no
 * linear solve, cheaper on the nonstiff swing at tight tolerances (the
 * planner's re-flight at rtol 1e-11: the ch. 7 move's 25.5e6 -> 19.9e6
 * instructions, the 3D move of cases/plan_3d.ini 78e6 -> 46e6), at the same
 * tolerances. Rebuilds the integrator (as crane_sim_set_active). */
crane_result crane_sim_set_fixed_point(crane_sim *s, int on);
/* CVODES steps allowed per call (between two outputs or samples; 200000) */
crane_result crane_sim_set_max_steps(crane_sim *s, long n);
/* counters since creation */
long crane_sim_nsteps(const crane_sim *s);
/* CVODES counters of the last integration, one line on f */
void crane_sim_stats(const crane_sim *s, FILE *f);

/* Sensitivity request for crane_sim_propagate. Columns of the result, in
 * order: d x1 / d x0[x0_idx[k]] (nx0 of them), d x1 / d ua[k] for
 * ua_idx[k] (nua), d x1 / d ub[k] for ub_idx[k] (nub), then d x1 / d tau
 * when want_tau, then d x1 / d par for par_idx[k] (npar). Each column has CRANE_NX entries (column major matrix). */
typedef struct crane_sens_req {
    int nx0; const int *x0_idx;
    int nua; const int *ua_idx;
    int nub; const int *ub_idx;
    int want_tau;
    /* after tau: d x1 / d par[par_idx[k]] (CRANE_PAR_*), npar of them */
    int npar; const int *par_idx;
    /* initial sensitivities, CRANE_NX per column for every column (full
     * state), or NULL: unit vectors for the x0 columns, zero for the others.
     * With S0 a chain of segments carries its sensitivities on. */
    const double *S0;
} crane_sens_req;
int crane_sens_count(const crane_sens_req *r);

/* One segment: from x0, inputs u(t) = ua + (ub - ua) t / tau for t in
 * [0, tau] (ub == NULL: constant ua), integrate to tau. The integrator is
 * restarted at the segment start (a known input switch).
 *   nsamp > 0: states at t = tau*j/nsamp, j = 1..nsamp, into xs[j-1][16]
 *              (xs[(nsamp-1)*16..] is x1), and, when sens != NULL and S !=
 *              NULL, sensitivities at each sample into S[(j-1)*16*ns ...].
 *   nsamp = 0 is the same as 1 (only the end).
 *   z_stop: if finite, stop where the spreader height z_s reaches z_stop
 *           (CVODES root function); *t_hit gets the time (or tau if not hit).
 * Returns CRANE_OK, CRANE_ERR_SOLVER (message on s). */
crane_result crane_sim_propagate(crane_sim *s, const double x0[CRANE_NX], const double *ua,
                                 const double *ub, double tau, int nsamp, double *xs,
                                 const crane_sens_req *sens, double *S,
                                 double z_stop, double *t_hit);

/* Whole piecewise-constant profile with sensitivities, chained over the
 * segments: u[k*5 + i], tau[k] for k < nseg. Outputs x1[16], and (each may
 * be NULL) dx1/dx0 (16 x 16), dx1/du (16 x 5 nseg), dx1/dtau (16 x nseg),
 * all column major. */
crane_result crane_sim_profile(crane_sim *s, const double x0[CRANE_NX], int nseg,
                               const double *u, const double *tau, double x1[CRANE_NX],
                               double *dx1_dx0, double *dx1_du, double *dx1_dtau);

/* Classical fixed-step RK4 (the thesis's integrator) over one segment with
 * constant u, steps of at most h. */
void crane_rk4(const crane_params *p, double x[CRANE_NX], const double u[CRANE_NU], double tau, double h);

/* Fixed-step RK4 with exact discrete forward sensitivities (model/rk4sens.c):
 * nsteps steps of h = tau / nsteps (rounded up to a multiple of nsamp) from
 * x0 with constant inputs u; only the na states A[0..na-1] (full-state
 * indices, e.g. the positions and rates of the active coordinates) move,
 * the others keep their x0 values. Outputs as crane_sim_propagate: states
 * at t = tau j / nsamp, j = 1..nsamp, into xs[(j-1)*16 ...] and, when sens
 * and S are given, the sensitivities of the discrete map (columns d/dx0 for
 * sens->x0_idx (active states only), d/du for sens->ua_idx, then d/dtau;
 * nub must be 0) into S[(j-1)*16*ns + col*16 + i], rows of inactive states
 * zero. Returns CRANE_OK, CRANE_ERR_SOLVER when a stage leaves the model's
 * domain, CRANE_ERR_INPUT for a bad request. */
crane_result crane_rk4_propagate(const crane_params *p, int na, const int *A, const double x0[CRANE_NX],
                                 const double u[CRANE_NU], double tau, int nsteps, int nsamp, double *xs,
                                 const crane_sens_req *sens, double *S);

/* The states alone of crane_rk4_propagate with sensitivities (the same
 * samples into xs, bit for bit: each stage's f from the functions that
 * sweep calls), for the points where a caller needs no derivatives (the
 * planner's line-search trial points, issue 13). Returns as it. */
crane_result crane_rk4_states(const crane_params *p, int na, const int *A, const double x0[CRANE_NX],
                              const double u[CRANE_NU], double tau, int nsteps, int nsamp, double *xs);

/* The adjoint of crane_rk4_propagate's map (model/rk4sens.c): the gradient
 * of L = sum_j w_j . x_j over its samples x_j (the same steps and samples,
 * into xs), where wfn gives w_j (16 entries, zeroed before the call; only
 * the active ones count) at each sample after the forward sweep, so a
 * weight may depend on the sample (a Lagrangian's rows at it). Outputs
 * gx0[a] = dL/dx0[A[a]], gu[c] = dL/du[uidx[c]] (c < nua), *gtau = dL/dtau.
 * work: crane_rk4_adjoint_work(na, nua, nsteps, nsamp) doubles. Returns as
 * crane_rk4_propagate. One gradient for the price of about one forward
 * sweep with Jacobians (the forward sensitivities of all columns cost 3-4). */
typedef void (*crane_rk4_weights_fn)(void *user, int j, const double x[CRANE_NX], double w[CRANE_NX]);
size_t crane_rk4_adjoint_work(int na, int nua, int nsteps, int nsamp);
crane_result crane_rk4_adjoint(const crane_params *p, int na, const int *A, const double x0[CRANE_NX],
                               const double u[CRANE_NU], double tau, int nsteps, int nsamp, double *xs,
                               crane_rk4_weights_fn wfn, void *user, int nua, const int *uidx, double *gx0,
                               double *gu, double *gtau, double *work);

/* ------------------------------------------------------------------ */
/* Simulation of a case                                                */
/* ------------------------------------------------------------------ */
/* Trajectory sample: t, state, inputs at t. */
typedef struct crane_sample {
    double t;
    double x[CRANE_NX];
    double u[CRANE_NU];
    double p_s[3];
} crane_sample;
typedef int (*crane_sample_fn)(void *user, const crane_sample *smp); /* nonzero stops */

/* Simulate the case's inputs from its initial state to sim.t_end, calling fn
 * at every dt_out (and t = 0). The integrator is stopped and restarted at
 * every switch of the piecewise inputs. */
crane_result crane_simulate_case(const crane_case *c, crane_sample_fn fn, void *user, char *err,
                                 size_t errlen);

/* Trajectory CSV of ../shared/interfaces.md */
void crane_csv_header(FILE *f);
void crane_csv_row(FILE *f, const crane_sample *smp);
/* The same with the gantry's rates and accelerations appended
 * (v_x_v,a_x_v,v_y_v,a_y_v,v_theta_v,a_theta_v): rtg plan's trajectory. */
void crane_csv_header_gantry(FILE *f);
void crane_csv_row_gantry(FILE *f, const crane_sample *smp);

/* ------------------------------------------------------------------ */
/* Calibration from a crane log (rtg fit, model/fit.c)                 */
/* ------------------------------------------------------------------ */
/* The case must replay a log ([inputs] file, its t = 0 at [inputs]
 * file_from: the start of the fit) whose spreader columns x_s y_s z_s
 * theta_s are the measurements. Nonlinear least squares (GSL
 * gsl_multifit_nlinear, Levenberg-Marquardt with geodesic acceleration) on
 *   r_j = (pred_k(t_j; p) + o_k - meas_k(t_j)) / sigma_k
 * over the samples from t = 0 to the log's end, sigma_k = [inputs]
 * noise_x_s ... (1 when not stated: the standard errors are then scaled by
 * sqrt(chi^2/dof)). Parameters p: the swing r_x, v_r_x (and r_y, v_r_y with
 * a y_s column) at t = 0, D_r (and D_alpha with y_s; theta_s, v_theta_s,
 * D_theta with a theta_s column), the cable offset (log's l minus true l),
 * offsets o_k of the measured spreader. The Jacobian is exact: CVODES
 * forward sensitivities to the initial state and to the damping parameters
 * (crane_rhs_dpar), carried from sample to sample (crane_sens_req.S0). */
#define CRANE_FIT_MAXP 16
typedef struct crane_fit_param {
    const char *name;    /* "r_x", "v_r_x", "damping_r", "cable_offset", "offset_x_s", ... */
    const char *unit;
    double initial, value, se;
} crane_fit_param;
typedef struct crane_fit {
    int np;
    crane_fit_param par[CRANE_FIT_MAXP];
    int ncol;
    const char *col[4];         /* measured columns used */
    double sigma[4];            /* their weights' noise (m, rad), 0: not stated */
    double rms_before[4], rms_after[4]; /* residual RMS per column, m (rad) */
    size_t n;                   /* samples used */
    double *t;                  /* their times (simulation time: log time - file_from) */
    double *meas[4], *pred[4];  /* measured and predicted (after the fit, offsets included) */
    int iterations;
    double chi2, dof;
    double t_from;              /* log time of t = 0 */
    double seconds;             /* wall time of the fit */
    char msg[512];              /* failure message */
} crane_fit;
/* CRANE_OK, CRANE_ERR_INPUT (bad log: too short, a constant column, no
 * measured column; message in f->msg), CRANE_ERR_SOLVER (integration or
 * the solver failed), CRANE_ERR_NOMEM. Free with crane_fit_free. */
crane_result crane_fit_log(const crane_case *c, crane_fit *f);
void crane_fit_free(crane_fit *f);
/* The fitted case: the case's entries with [initial] swing, [crane]
 * damping, [inputs] cable_offset and [sim] t_end replaced, [inputs] file =
 * log_path (absolute) and file_from; replayable by rtg simulate. */
void crane_fit_write_case(const crane_case *c, const crane_fit *f, const char *log_path, FILE *out);

/* ------------------------------------------------------------------ */
/* Multibody reference (four elastic cables)                           */
/* ------------------------------------------------------------------ */
/* [crane] model = cables (model/cables.c, where the equations, frames and
 * the inertias chosen are stated). The spreader is a 6-DOF rigid body hung
 * from the trolley frame's corners by four elastic cables of unstretched
 * length l (the motored hoist coordinate), tension
 *   T_k = max(0, EA (d_k - l)/l + c (d_k' - l')),  c = cable_damping sqrt(EA m_s / l),
 * pull only. No hoist formula is used: the rotational hoist and the
 * geometrical extension follow from the mechanics. The MCM's swing and yaw
 * damping act with the same meaning. Cable k joins corner k of the trolley
 * frame and of the spreader, body frame X along b, Y along a:
 *   1 (-b/2, -a/2)  2 (-b/2, a/2)  3 (b/2, a/2)  4 (b/2, -a/2).
 * State y[CRANE_CABLES_NY]: motored positions (0..4, as the MCM) and rates
 * (5..9), spreader centre p (global, 10..12), velocity (13..15), unit
 * quaternion body -> global (w, x, y, z; 16..19), body angular velocity
 * (20..22). */
#define CRANE_CABLES_NY 23
#define CRANE_CABLES_P 10
#define CRANE_CABLES_V 13
#define CRANE_CABLES_Q 16
#define CRANE_CABLES_W 20

/* Principal inertias about body X, Y, Z (kg m^2): thin plate,
 * I_xx = m_s a^2/12, I_yy = I_s - I_xx, I_zz = I_s. */
void crane_cables_inertia(const crane_params *p, double I[3]);
/* per-cable axial damping coefficient c at length l, N s/m */
double crane_cables_damping_coef(const crane_params *p, double l);
/* ydot = f(y, u); tensions into T[4] (may be NULL). Returns 0, or 1
 * (recoverable: non-finite state, cable of zero length, l <= 0). */
int crane_cables_rhs(const crane_params *p, const double y[CRANE_CABLES_NY], const double u[CRANE_NU],
                     double ydot[CRANE_CABLES_NY], double T[4]);
/* spreader energy: kinetic (translation and rotation) + m_s g z_s + the
 * cables' strain energy sum EA/(2l) max(0, d_k - l)^2, J. Conserved when the
 * motors are still and every damping is zero. */
double crane_cables_energy(const crane_params *p, const double y[CRANE_CABLES_NY]);
/* cable tensions T[4] (N) of state y (NaN outside the domain) */
void crane_cables_tensions(const crane_params *p, const double y[CRANE_CABLES_NY], double T[4]);
/* Multibody state from an MCM state x0[16], quasi-static in the fast
 * (elastic) coordinates: the spreader's centre offset from the trolley is
 * (r_x, r_y, -h) in the vehicle frame, its yaw theta_v + theta_s; h and the
 * two tilt angles are solved (least-squares cable lengths, then Newton) so
 * that the static cable forces plus gravity have no component along the
 * line to the trolley and no moment about the body X and Y axes. At r = 0,
 * theta_s = 0 that is exactly the hanging stretch m_s g l / (4 EA). A swung
 * AND turned spreader comes out tilted (it turns about the pendulum axis,
 * about 7 deg at r = 3 m, l = 10 m, theta_s = -23 deg), its cables unequally
 * loaded (the geometrical extension). Rates from x0, with |rho|' = l' and
 * the spin psi' about the vertical. CRANE_ERR_INPUT if there is no such
 * balance (e.g. a cable would be slack). */
crane_result crane_cables_init(const crane_params *p, const double x0[CRANE_NX], double y[CRANE_CABLES_NY]);
/* MCM-like view of a multibody state: x[16] with r_x, r_y the spreader
 * centre's horizontal offset from the trolley in the vehicle frame (the MCM's
 * r times (1 - q/l)), theta_s the yaw of the spreader's body X axis relative
 * to the trolley in (-pi, pi], and their rates; p_s[3] (may be NULL). */
void crane_cables_to_mcm(const crane_params *p, const double y[CRANE_CABLES_NY], double x[CRANE_NX],
                         double p_s[3]);

/* Integrator (CVODES BDF, dense difference-quotient Jacobian). */
typedef struct crane_cables_sim crane_cables_sim;
crane_cables_sim *crane_cables_sim_create(const crane_params *p, double rtol, double atol);
void crane_cables_sim_free(crane_cables_sim *s);
const char *crane_cables_sim_error(const crane_cables_sim *s);
long crane_cables_sim_nsteps(const crane_cables_sim *s);
long crane_cables_sim_nrhs(const crane_cables_sim *s);
long crane_cables_sim_njac(const crane_cables_sim *s);
/* From y0 with constant inputs u for tau seconds (restarted at its start):
 * states at tau j/nsamp, j = 1..nsamp, into ys[(j-1)*CRANE_CABLES_NY ...]. */
crane_result crane_cables_sim_propagate(crane_cables_sim *s, const double y0[CRANE_CABLES_NY],
                                        const double u[CRANE_NU], double tau, int nsamp, double *ys);

/* Simulation of a case: as crane_simulate_case (same [inputs], restarts at
 * every switch, outputs every dt_out), from crane_cables_init of the case's
 * [initial] state. stats (may be NULL) gets the integrator's counters. */
typedef struct crane_cables_stats {
    long nsteps; /* BDF steps */
    long nrhs;   /* right-hand side evaluations, those of the difference-quotient Jacobians included */
    long njac;   /* Jacobian evaluations */
} crane_cables_stats;
typedef struct crane_cables_sample {
    crane_sample s;              /* t, MCM-like state (crane_cables_to_mcm), inputs, p_s */
    double T[4];                 /* cable tensions, N */
    double y[CRANE_CABLES_NY];   /* multibody state */
} crane_cables_sample;
typedef int (*crane_cables_sample_fn)(void *user, const crane_cables_sample *smp); /* nonzero stops */
crane_result crane_cables_simulate_case(const crane_case *c, crane_cables_sample_fn fn, void *user, char *err,
                                        size_t errlen, crane_cables_stats *stats);
/* The trajectory CSV of crane_csv_header/row plus T1,T2,T3,T4 (N). */
void crane_cables_csv_header(FILE *f);
void crane_cables_csv_row(FILE *f, const crane_cables_sample *smp);

/* ------------------------------------------------------------------ */
/* Suspension geometry (ch. 3, 4)                                      */
/* ------------------------------------------------------------------ */
/* Pure functions of one pose; the equations, frames and thesis equation
 * numbers are at the top of model/geom.c. Frame: origin at the trolley
 * centre P, X along the length b, Y along the width a, Z up. Trolley corners
 * A(-b/2,-a/2,0) B(-b/2,a/2,0) C(b/2,a/2,0) D(b/2,-a/2,0) carry the cables
 * to the spreader corners E F G H (same body-frame x, y). SI units, radians;
 * theta_s > 0 turns the spreader counter-clockwise seen from above.
 * Nothing here allocates memory that outlives a call. */
#define CRANE_GEOM_CABLE_E 72e9   /* cable Young's modulus, Pa (thesis 4.3.6) */
#define CRANE_GEOM_CABLE_D 0.024  /* cable diameter, m */

/* cable index: the trolley corner / spreader corner pair */
enum { CRANE_GEOM_AE = 0, CRANE_GEOM_BF = 1, CRANE_GEOM_CG = 2, CRANE_GEOM_DH = 3 };

typedef struct crane_geom_pose {
    double a, b;     /* trolley/spreader width (along Y) and length (along X), m */
    double l;        /* cable length, m */
    double r;        /* swing magnitude, m (>= 0, < l) */
    double alpha;    /* swing direction from X, rad */
    double theta_s;  /* spreader rotation, rad, |theta_s| <= pi/2 */
} crane_geom_pose;

/* The exact construction of ch. 3 for one pose. */
typedef struct crane_geom_hoist {
    double h_t;      /* translational hoist l - sqrt(l^2 - r^2), m (vertical) */
    double q;        /* exact rotational hoist |Q'Q''| along Q'P, m */
    double h_r;      /* its vertical part q cos(psi), m (eq 3.12) */
    double psi;      /* swing angle asin(r / l), rad */
    double phi;      /* angle the diagonal turned about the axis Q'P, rad */
    double Q[3];     /* spreader centre Q'', m */
    double E[3];     /* spreader corner E'' (|A E''| = l), m */
    double G[3];     /* spreader corner G'' (|C G''| = l), m */
} crane_geom_hoist;

/* Geometrical extension of ch. 4 for one pose. */
typedef struct crane_geom_ext {
    double e[4];         /* extension of cable i (CRANE_GEOM_AE..DH): e_i = l - |K_i S_i''|, m */
    double corner[4][3]; /* spreader corners E'' F'' G'' H'', m */
    double Q[3];         /* spreader centre Q'', m: of the ch. 3 construction on A-C (method [b],
                          * method [a] relaxing B or D) or on B-D (method [a] relaxing A or C) */
    double delta;        /* the thesis's averaged extension sqrt(e_0^2 + e_1^2 + e_2^2 + e_3^2), m
                          * (eqs 4.68-4.70); for method [a] it is |e_relaxed| */
    double rms;          /* sqrt((e_0^2 + e_1^2 + e_2^2 + e_3^2) / 4) = delta / 2, m */
    double mean_abs;     /* (|e_0| + |e_1| + |e_2| + |e_3|) / 4, m */
    double max_abs;      /* max |e_i|, m */
    double angles[3];    /* method [b]: rotation from the method [a] pose, Rz Ry Rx, rad */
    double grad_norm;    /* method [b]: |grad S| at the result, m^2/rad */
    int evals;           /* method [b]: objective evaluations by NLopt */
    int polish_steps;    /* method [b]: Gauss-Newton steps after NLopt */
    int nlopt_status;    /* method [b]: the nlopt_result of the run */
} crane_geom_ext;

/* R = sqrt(a^2 + b^2) / 2, m */
double crane_geom_R(double a, double b);
/* Validate a pose. On failure returns CRANE_ERR_INPUT, sets *field to the
 * offending member's name ("a", "b", "l", "r", "alpha", "theta_s") and
 * writes a sentence into why. field and why may be NULL. Rejected: a, b,
 * l not positive; r < 0 or r >= l; |theta_s| > pi/2; l^2 <= 2 R^2 (the
 * rotation to 90 deg impossible); a swing so large (above 45 deg in the
 * worst direction) that theta_s is not monotonic in the diagonal's turn. */
crane_result crane_geom_check(const crane_geom_pose *p, const char **field, char *why, size_t whylen);
/* The exact rotational hoist (ch. 3). CRANE_ERR_INPUT if crane_geom_check fails. */
crane_result crane_geom_hoist_exact(const crane_geom_pose *p, crane_geom_hoist *out);
/* |Q'Q''| of the thesis's quadratic approximation (eq 3.21):
 * (l - sqrt(l^2 - 2R^2)) (2 theta_s / pi)^2, m; NaN if l^2 < 2R^2 */
double crane_geom_q_quadratic(double R, double l, double theta_s);
/* |Q'Q''| for r = 0: l - sqrt(l^2 - 4 R^2 sin^2(theta_s / 2)), m; NaN if infeasible */
double crane_geom_q_r0(double R, double l, double theta_s);
/* Method [a]: the cable `relaxed` (CRANE_GEOM_AE..DH) takes the whole
 * extension, the other three keep length l; the ch. 3 construction is made
 * on the diagonal whose cables are both exact (A-C when relaxing B or D,
 * B-D when relaxing A or C). CRANE_ERR_INPUT for a bad pose or relaxed
 * index, or when no such configuration exists (extreme poses: l near
 * sqrt(2) R with |theta_s| near 90 deg). */
crane_result crane_geom_ext_a(const crane_geom_pose *p, int relaxed, crane_geom_ext *out);
/* Method [b]: centre Q'' and shape kept, orientation minimising sum e_i^2
 * (NLopt LD_LBFGS, exact gradient). CRANE_ERR_SOLVER if NLopt fails,
 * CRANE_ERR_NOMEM if it cannot be created. */
crane_result crane_geom_ext_b(const crane_geom_pose *p, crane_geom_ext *out);
/* cable cross-section pi d^2 / 4, m^2 */
double crane_geom_cable_area(void);
/* cable load F = E A e / l, N */
double crane_geom_cable_load(double e, double l);

#endif
