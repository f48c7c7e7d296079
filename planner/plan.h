/* plan.h: the time-optimal move planner (public header of planner/, prefix plan_).
 *
 * Problem (issue 4, ../shared/model.md ch. 7): gantry still, the trolley
 * moves along the beam and the hoist pays out or takes in cable. Starting
 * from the case's [initial] state with the trolley at x_T0 and the cable at
 * l0, reach at the free final time T the trolley over the target (x_T1), the
 * cable at l1, trolley and hoist at rest and the swing at rest, and minimise
 * T, within the case's [limits] (trolley and hoist acceleration and
 * velocity, cable and trolley range), optional jerk limits and optional
 * container stacks the spreader underside must clear.
 *
 * 3D moves (issue 17): a move whose gantry end pose (x_v1, y_v1, theta_v1;
 * plan_spec_set_move3d) differs from its start also drives those gantry
 * axes within their [limits] (a still axis stays still; with a gantry axis
 * moving, the trolley is driven only when its own end differs), on the full
 * model (r_y, theta_s in the state); the end puts the spreader over
 * (target, target_y) with r_y, theta_s at rest where a driven axis steers
 * them, and the re-flight checks the residual skew against skew_tolerance.
 * Laden moves: [plan] container_height, container_width, container_length;
 * over stacks the re-flight checks stack_margin densely (plan.c).
 *
 * Transcription: multiple shooting over N equal segments of duration T/N
 * (one time variable), piecewise-constant trolley and hoist accelerations,
 * the continuity defects from a fixed-step RK4 with exact discrete
 * sensitivities (crane_rk4_propagate; [plan] integrator = cvodes: the
 * model's CVODES integrator with forward sensitivities, the method before
 * issue 13), Ipopt (C interface) with a limited-memory Hessian. Every plan
 * is re-flown with CVODES at check_rtol before it is called optimal. A
 * failed solve is retried and an infeasible verdict checked by a phase-1
 * feasibility solve ([plan] retries). See plan.c for the details of scaling
 * and the constraints between the nodes.
 *
 * Call order: plan_spec_from_case (or fill a plan_spec by hand) ->
 * plan_create -> [plan_set_guess] -> plan_solve -> plan_get_* / plan_write_*
 * -> plan_free. A plan handle is used by one thread at a time; different
 * handles may solve concurrently in different threads (Ipopt's linear
 * solver MUMPS is not thread safe, so the planner serialises every call into
 * Ipopt with one process-wide lock, released while the planner's own
 * callbacks integrate the model). Since the RK4 NLP, Ipopt's own work
 * dominates: for parallel planning use processes (util's rtg_process_for,
 * as rtg batch does).
 *
 * Ownership: every pointer passed in is copied or only read during the
 * call; every array returned by a getter belongs to the handle and lives
 * until the next plan_solve or plan_free.
 */
#ifndef RTG_PLAN_H
#define RTG_PLAN_H

#include <stdio.h>

#include "crane.h"

/* Results (one convention across rtg): 0 OK, negative values failures,
 * positive values informative successes. */
typedef enum plan_result {
    PLAN_OK = 0,              /* done; for plan_solve: Ipopt converged and the plan passed verification */
    PLAN_OPTIMAL = PLAN_OK,   /* the name plan_solve's success goes by */
    PLAN_ERR_INPUT = -1,      /* bad input: key, value, stack list (exit status 2) */
    PLAN_ERR_INFEASIBLE = -2, /* the move cannot be made within the limits (exit 1) */
    PLAN_ERR_SOLVER = -3,     /* Ipopt did not converge, or the integrator failed (exit 1) */
    PLAN_ERR_CHECK = -4,      /* the solved plan failed the re-simulation check (exit 1) */
    PLAN_ERR_NOMEM = -5       /* out of memory (exit 1) */
} plan_result;
const char *plan_result_to_string(plan_result r);

#define PLAN_MAX_STACKS 32

/* The integrator inside the NLP ([plan] integrator). The verification
 * re-flight is CVODES at check_rtol either way. */
typedef enum plan_integrator {
    PLAN_INTEGRATOR_RK4 = 0,   /* fixed-step RK4, exact discrete sensitivities (crane_rk4_propagate) */
    PLAN_INTEGRATOR_CVODES = 1 /* CVODES Adams with forward sensitivities at rtol, atol (the method before issue 13) */
} plan_integrator;

/* How a planar move over stacks is solved ([plan] stack_strategy). */
typedef enum plan_stack_strategy {
    PLAN_STACKS_SKYLINE = 0, /* the cold guess: a rigid hoist-up, cross, lower profile that clears the
                              * stacks (plan.c, sky_profile; issues 13, 17) */
    PLAN_STACKS_PLAIN = 1    /* the method before: the plain move's guess, the samples as points */
} plan_stack_strategy;

/* Ipopt's Hessian of the Lagrangian for a planar move over stacks ([plan]
 * stack_hessian; plain and 3D moves keep their quasi-Newton update). */
typedef enum plan_stack_hessian {
    PLAN_HESS_SR1 = 0,       /* limited-memory SR1 (the method before) */
    PLAN_HESS_EXACT = 1      /* the Lagrangian's Hessian, block-arrow, by differences of the exact
                              * segment gradients (plan.c, cb_h; rk4 integrator only) */
} plan_stack_hessian;

/* Ipopt's linear solver for the KKT systems of a planar move over stacks
 * ([plan] stack_linear_solver) or of a planar move without stacks ([plan]
 * plain_linear_solver); 3D moves keep MUMPS. */
typedef enum plan_stack_linear_solver {
    PLAN_LS_MUMPS = 0,       /* MUMPS (Debian's libdmumps_seq; the method before) */
    PLAN_LS_LDL = 1          /* SuiteSparse's LDL^T behind Ipopt's MA27 interface: CAMD with the primal rows
                              * first, no pivoting, the dense rows' Schur complement by LAPACK's
                              * Bunch-Kaufman (planner/ma27_ldl.c) */
} plan_stack_linear_solver;

/* A container stack: the spreader underside must stay at least `margin`
 * above `height` wherever the spreader's footprint (centre +- half width)
 * overlaps [x_from, x_to] (global X, m) and, for a stack laid out along
 * both axes (issue 17: a block of rows along X and bays along Y),
 * [y_from, y_to] (global Y, m; -inf..+inf: the whole gantry travel, the
 * stacks of a planar move). */
typedef struct plan_stack {
    double x_from, x_to, height;
    double y_from, y_to;
} plan_stack;

/* Everything that defines one planning problem; a plain value (copyable).
 * plan_spec_from_case fills it from a case; the batch command copies it
 * and changes the move. */
typedef struct plan_spec {
    crane_params params;
    crane_limits limits;
    double x0[CRANE_NX];     /* start state; x0[CRANE_X_T], x0[CRANE_L] are the move's start */
    double x_T1;             /* trolley target, vehicle frame, m */
    double l1;               /* cable at the end, m */
    double target;           /* container centre x_c, global X, m (misalignment reference) */
    double landing_tolerance, sway_tolerance; /* m */
    /* 3D moves (issue 17): the gantry's end pose, NAN = where it starts (a
     * still axis; the planar move has all three NAN). plan_spec_set_move3d
     * sets them with x_T1 and target_y from the container's position. */
    double x_v1, y_v1, theta_v1;  /* m, m, rad */
    double target_y;         /* container centre, global Y, m (NAN: the trolley's end Y) */
    double skew_tolerance;   /* residual skew, rad (0.1 deg) */
    /* [plan] options */
    int segments;            /* N, shooting segments (40) */
    int samples;             /* stack-clearance samples per segment (4) */
    double tol;              /* Ipopt tol (also dual and complementarity) on the scaled NLP (1e-5; the
                              * objective is T in units of 0.03 T_rigid: T is found to ~1e-6 relative
                              * whatever the start, so warm and cold starts agree to 1e-5; before
                              * issue 13 it was 1e-4, and T could differ by 2e-5 between starts) */
    double constr_tol;       /* Ipopt constr_viol_tol on the scaled constraints (1e-6) */
    int max_iter;            /* Ipopt iterations (500) */
    int retries;             /* 1: retry a failed solve (cold monotone, hoist-up guess) before reporting it (1) */
    int integrator;          /* NLP integrator: PLAN_INTEGRATOR_RK4 (default) or PLAN_INTEGRATOR_CVODES */
    double rk4_step;         /* rk4: largest step, s (0.05); the step count per segment is fixed per move */
    double rtol, atol;       /* cvodes: integrator tolerances inside the NLP (1e-6, 1e-8) */
    double check_rtol, check_atol; /* verification re-simulation (1e-11, 1e-13) */
    double jerk_trolley, jerk_hoist; /* m/s^3, 0 = none */
    double jerk_gantry;      /* gantry X and Y, m/s^3, 0 = none (issue 17) */
    double jerk_yaw;         /* gantry yaw, rad/s^3 ([plan] jerk_yaw_deg), 0 = none */
    double smooth;           /* weight of the control-smoothing term (1e-4) */
    double smooth_3d;        /* the same for a 3D move without stacks (0; over stacks: smooth) */
    double stack_margin;     /* m (0.3) */
    double stack_edge;       /* 1/m (20): curvature of the clearance relief beside a stack (plan.c) */
    int stack_strategy;      /* PLAN_STACKS_SKYLINE (default) or PLAN_STACKS_PLAIN (planar moves over stacks) */
    double stack_mu_max;     /* planar moves over stacks: cap of Ipopt's adaptive barrier parameter (1e-2;
                              * 0: Ipopt's own, the method before; plan.c run_ipopt) */
    double stack_mu_max_3d;  /* the same cap on 3D moves over stacks (0, Ipopt's own: the default;
                              * cases/yard3d.ini 1e-2) */
    int stack_hessian;       /* planar moves over stacks: PLAN_HESS_SR1 (default) or PLAN_HESS_EXACT */
    int stack_linear_solver; /* planar moves over stacks: PLAN_LS_MUMPS (default) or PLAN_LS_LDL */
    int plain_linear_solver; /* planar moves without stacks (and the plain-first solve of a move over stacks):
                              * PLAN_LS_MUMPS (default) or PLAN_LS_LDL */
    double stack_aggregate;  /* 1/m, planar moves over stacks: 0 (default) a clearance row per sample; rho > 0
                              * one per segment and stack, the samples' Kreisselmeier-Steinhauser minimum */
    double stack_smin;       /* 1/m, planar moves over two or more stacks: 0 (default) a clearance row per sample
                              * and stack; rho > 0 one per sample, the stacks' Kreisselmeier-Steinhauser minimum */
    int stack_plain_first;   /* planar moves over stacks from rest: 1 (default) first the move planned without
                              * its stacks, taken when it clears them (plan.c plain_first); 0: the method before */
    int stack_skyline_3d;    /* 3D moves over stacks from rest (issue 17): 1 (default) the skyline guess with the
                              * gantry's axes moving with the trolley (plan.c sky_clears3); 0: the plain guess */
    double stack_edge_retry; /* 1/m, moves over stacks (issue 17): > 0, when the first attempt fails, the
                              * cold guess once more with this stack_edge before the other attempts; 0 off */
    int stack_warm;          /* rtg batch, moves over stacks: 1 (default) warm-started from the nearest solved
                              * move of the chain over the same stacks; 0: each from its own cold start */
    double stack_second_mu_max; /* rtg batch, planar moves over stacks: > 0, a second start from the move's
                              * own cold guess with this stack_mu_max, the lower T kept; 0 (default) off */
    double spreader_half_width; /* m (1.219, half an ISO container width) */
    /* laden moves (issue 17): the container below the spreader; its underside
     * and footprint must clear the stacks. 0: the empty spreader. */
    double container_height; /* m below the spreader's underside (0; ISO 2.591, high cube 2.896) */
    double container_width;  /* m along the beam X at zero yaw (0: the footprint is spreader_half_width) */
    double container_length; /* m across the beam (0: none); with yaw it widens the footprint along X */
    double dt_out;           /* plan CSV output interval bound, s */
    int print_level;         /* Ipopt print level (0) */
    int full_state;          /* 1: include r_y, theta_s in the NLP state (3D swing) */
    char ipopt[256];         /* extra Ipopt options "name=value, ..." (expert use) */
    int before_warm;         /* no case key, for rtg_plan_bench's side by side: 1 plans as before the
                              * warm-start work of issue 13 (the neighbour's profile not scaled to
                              * the move, the re-flight with Newton's iteration, MUMPS's automatic
                              * ordering, Ipopt's getrusage clock); 0 (default) */
    int nstack;
    plan_stack stacks[PLAN_MAX_STACKS];
} plan_spec;

/* Default options (no stacks, no jerk limits) around a given model. */
void plan_spec_default(plan_spec *s);

/* Fill *s from a loaded case: [crane], [limits], [initial], [move], [sim]
 * through the model's accessors and the [plan] section (keys: segments,
 * samples, tol, constr_tol, max_iter, retries, integrator (rk4 | cvodes),
 * rk4_step, rtol, atol, check_rtol, check_atol, jerk_trolley, jerk_hoist,
 * jerk_gantry, jerk_yaw_deg, smooth, smooth_3d, stacks, stack_file,
 * block_file with block_origin_x, block_origin_y, block_row_pitch,
 * block_bay_pitch, block_container_width, block_container_length,
 * block_tier_height (plan_read_block_file), stack_margin, stack_edge,
 * stack_strategy (skyline | plain), stack_mu_max, stack_mu_max_3d, stack_hessian (sr1 | exact),
 * stack_linear_solver (mumps | ldl), plain_linear_solver (mumps | ldl), stack_aggregate, stack_smin,
 * stack_plain_first (0 | 1), stack_skyline_3d (0 | 1), stack_edge_retry, stack_warm (0 | 1),
 * stack_second_mu_max,
 * spreader_half_width, container_height, container_width, container_length, print_level,
 * full_state, ipopt). The move's start: x_T0 = target + d0 - x_v,
 * l0 = cable_start (unless [initial] gives x_T or l); the target x_T1 = target - x_v. Returns
 * PLAN_OK on success or PLAN_ERR_INPUT with the message in err. */
plan_result plan_spec_from_case(crane_case *c, plan_spec *s, char *err, size_t errlen);

/* Parse a stack list "x_from x_to height; x_from x_to height; ..." into s
 * (an entry of five numbers: "x_from x_to y_from y_to height"). */
plan_result plan_parse_stacks(const char *text, plan_spec *s, char *err, size_t errlen);
/* Read a stack CSV file (header x_from,x_to,height, or
 * x_from,x_to,y_from,y_to,height: stacks along both axes) into s. */
plan_result plan_read_stack_file(const char *path, plan_spec *s, char *err, size_t errlen);

/* A block of container stacks given as a grid (issue 17, [plan]
 * block_file): a CSV file with a line per bay (along global Y) and a
 * column per row (along global X), each cell the tier count of that
 * stack (a whole number, 0: no container). The cell of bay i, row j
 * (from 0) is a container of width along X and length along Y centred at
 * (origin_x + j row_pitch, origin_y + i bay_pitch), tiers x tier high.
 * Lines starting with '#' are comments; blank lines only at the end. */
typedef struct plan_block {
    double origin_x, origin_y; /* global X, Y of the centre of row 1 of bay 1 (the file's first cell), m */
    double row_pitch;          /* rows' centre distance along X (the trolley's direction), m */
    double bay_pitch;          /* bays' centre distance along Y (the gantry's direction), m */
    double width, length;      /* a container's extent along X and along Y, m (20 ft ISO: 2.438, 6.058) */
    double tier;               /* a tier's height, m (8'6" ISO: 2.591) */
} plan_block;
/* Read a block file into stacks of s (appended): equal neighbouring cells
 * are merged into one stack where that is exact, i.e. where the load's
 * footprint (s's spreader_half_width, container_width, container_length,
 * at any yaw) overlaps the merged rectangle exactly where it overlaps one
 * of the cells: cells that touch, or whose gap is narrower than the
 * footprint's smallest extent along that axis. Runs of equal cells along X
 * within a bay first, then equal runs of consecutive bays. PLAN_OK, or
 * PLAN_ERR_INPUT with "file:line:column: ..." in err. */
plan_result plan_read_block_file(const char *path, const plan_block *b, plan_spec *s, char *err, size_t errlen);

/* Move helper: container centre (global X), trolley start at global X =
 * target + d0, cable start/end (uses x0[CRANE_X_V]). */
void plan_spec_set_move(plan_spec *s, double target, double d0, double cable_start,
                        double cable_end);

/* 3D move (issue 17): the container centre at global (target, target_y)
 * (target_y NAN: the gantry stays at its Y), the trolley starting at
 * global X = target + d0 (as plan_spec_set_move, along the beam at the
 * start yaw: x_T0 = (target + d0 - x_v0) / cos theta_v0), the gantry
 * travelling gantry_d0 along X (x_v1 = x_v0 - gantry_d0, as d0: start =
 * end + d0) and yawing from x0[CRANE_THETA_V] to theta_v1 (rad); the
 * trolley's end x_T1 = (target - x_v1) / cos theta_v1 and the gantry's end
 * y_v1 = target_y - x_T1 sin theta_v1 put it over the container. With
 * gantry_d0 = 0, theta_v1 = theta_v0 = 0 and target_y NAN this is
 * plan_spec_set_move. */
void plan_spec_set_move3d(plan_spec *s, double target, double target_y, double d0, double gantry_d0,
                          double theta_v1, double cable_start, double cable_end);

/* End value of motored coordinate q (CRANE_X_V .. CRANE_L) of the move. */
double plan_end_of(const plan_spec *s, int q);
/* 1 if the move drives coordinate q: the hoist always, a gantry axis when
 * its end differs from its start, the trolley when it moves or no gantry
 * axis does (a still drive stays still: it is not used to damp sway). */
int plan_drives(const plan_spec *s, int q);
/* 1 if a gantry axis moves (a 3D move). */
int plan_is_3d(const plan_spec *s);

/* Rigid-body lower bound: every driven axis (trolley, hoist, gantry X, Y,
 * yaw) bang-coast-bang under its own acceleration and velocity limits from
 * its start speed to rest at its end (plan_min_time), swing ignored; max
 * over the axes. From a moving start (re-planning) it is the moving start's
 * bound, not the rest-to-rest one, which is longer: the planner bounds T
 * below by 0.9 T_rigid, and with the rest-to-rest bound a re-plan from a
 * state on a time-optimal plan came out 2-6% late (test plan_replan_*). */
double plan_rigid_time(const plan_spec *s);
/* Minimum time of a rest-to-rest double integrator over distance d. */
double plan_bcb_time(double d, double acc, double vel);
/* Minimum time from speed v0 to rest over the signed distance d under
 * |a| <= acc, |v| <= vel (a double integrator; v0 = 0: plan_bcb_time). */
double plan_min_time(double d, double v0, double acc, double vel);

typedef struct plan plan;

/* Create a planner for a copy of *spec. Returns NULL only when out of
 * memory; otherwise check plan_status (PLAN_ERR_INPUT for an invalid spec). */
plan *plan_create(const plan_spec *spec);
void plan_free(plan *p);
plan_result plan_status(const plan *p);
const char *plan_error(const plan *p);
const plan_spec *plan_get_spec(const plan *p);

/* Warm start: use the solution of another solved plan (any N) as the
 * initial guess of the next plan_solve, with its multipliers when the
 * layouts agree. Its controls are resampled onto this plan's segments (a
 * coasting axis's coast lengthened or shortened by the difference of the
 * durations when both moves start at rest, else in normalised time), and
 * each motored axis's acceleration scaled to this move's distance when it
 * starts and ends at rest (plan.c: warm_acc, warm_scale). */
plan_result plan_set_guess(plan *p, const plan *from);

/* Warm start from the rest of a move: the controls acc[M * CRANE_NU] of M
 * segments of tau (a solved plan's, plan_get_controls) over [t, M tau],
 * resampled in normalised time, and M tau - t as the guess of a plan that
 * starts from the state they reach at t (a re-plan in closed loop). No
 * multipliers. */
plan_result plan_set_guess_tail(plan *p, const double *acc, int M, double tau, double t);

/* Solve. Returns PLAN_OPTIMAL or a failure (message on the handle); a
 * failed solve never yields PLAN_OPTIMAL. */
plan_result plan_solve(plan *p);

/* Summary of the last solve (valid after plan_solve, also after a failed
 * one where a number is known; NaN otherwise). */
double plan_get_T(const plan *p);
double plan_get_T_rigid(const plan *p);
double plan_get_residual_sway(const plan *p);  /* m, from the verification re-simulation */
double plan_get_residual_skew(const plan *p);  /* rad, amplitude sqrt(theta_s^2 + (theta_s'/w)^2) at T */
/* A start skew that no driven axis steers (a move without gantry yaw,
 * [initial] theta_s_deg or v_theta_s_deg != 0): the move ends at T where the
 * drives may, and the plan then holds at the end (drives at rest) for the
 * damping until the skew is within skew_tolerance (verified by re-flying
 * the hold). skew_wait: that hold, s (0: none); the estimate 2 ln(A_T /
 * tol) / c from the yaw's damping c at the end; the skew amplitude at T
 * (residual_skew is then the one after the hold). plan_skew_note: the note
 * for stderr and the JSON (returns 0 and "" when there is no hold). */
double plan_get_skew_wait(const plan *p);
double plan_get_skew_wait_estimate(const plan *p);
double plan_get_skew_at_T(const plan *p);
int plan_skew_note(const plan *p, char *buf, size_t len);
double plan_get_misalignment(const plan *p);   /* m, |x_c - x_s(T)| (3D: horizontal distance) */
double plan_get_min_clearance(const plan *p);  /* m above the stacks (+inf without stacks) */
double plan_get_limit_violation(const plan *p);/* largest limit excess, >= 0 */
int plan_get_iterations(const plan *p);
double plan_get_solve_seconds(const plan *p);  /* wall time of plan_solve */
double plan_get_sim_seconds(const plan *p);    /* part of it spent integrating the model */
double plan_get_verify_seconds(const plan *p); /* of that, the verification re-flight (CVODES, check_rtol) */
/* evaluations of the NLP's rows over the last plan_solve (every attempt)
 * into *rows, and of those the ones with the Jacobian (sensitivities) into
 * *jacobians: a line search's rejected trial points need no Jacobian */
void plan_get_evaluations(const plan *p, long *rows, long *jacobians);

/* The plan's controls: nseg segments of duration *tau, accelerations
 * acc[k*CRANE_NU + i] of the motored coordinates (zero for the gantry). */
int plan_get_controls(const plan *p, double *tau, const double **acc);

/* Fly the plan's controls from the start state at the check tolerance and
 * call fn at t = 0 and every output time (uniform, at most spec.dt_out,
 * segment boundaries included). The motored coordinates are given in
 * closed form (they are prescribed double integrators). */
plan_result plan_trajectory(plan *p, crane_sample_fn fn, void *user);

/* Outputs of ../shared/interfaces.md. Return PLAN_OK or an error. */
plan_result plan_write_csv(plan *p, FILE *f);
void plan_write_json(const plan *p, FILE *f, const char *status_text);
/* The plan as a case file whose [inputs] replay its acceleration profile. */
void plan_write_case(const plan *p, FILE *f);

/* Diagnostic: compare the NLP constraint Jacobian (scaled, at the current
 * initial guess or solution, every free variable moved by up to perturb
 * (relative, fixed seed) to a generic point) with central finite
 * differences of step h (relative).
 * *max_err gets max |J - J_fd| / max(|J|, 1) over all entries (structural
 * zeros included: a missing nonzero shows up). */
plan_result plan_check_jacobian(plan *p, double h, double perturb, double *max_err, int *worst_row,
                                int *worst_col);
/* The Hessian of the Lagrangian that Ipopt gets for a planar move over
 * stacks with stack_hessian = exact, against central differences (step h
 * relative) of the Lagrangian's gradient from the constraint Jacobian, at
 * the guess perturbed as plan_check_jacobian, pseudo-random multipliers:
 * *max_err the largest |H - FD| / max(1, |FD|) over all n x n entries
 * (those outside the declared structure against 0), its row and column,
 * *nnz the declared entries. PLAN_ERR_INPUT when the move has no Hessian. */
plan_result plan_check_hessian(plan *p, double h, double perturb, double *max_err, int *worst_row, int *worst_col,
                               int *nnz);

#endif
