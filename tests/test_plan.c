/* test_plan.c: planner tests (issue 4), one ctest per mode and problem.
 *
 *   test_plan move CASE D0 [--set ...]   the chapter-7 move at D0:
 *     P1 T >= T_rigid
 *     P2 re-flying the plan's controls from the start state (not the
 *        shooting nodes) with an independent loop over crane_sim_propagate
 *        at rtol 1e-11: residual sway sqrt(r^2 + (r'/omega)^2) below
 *        move.sway_tolerance, misalignment |x_c - x_s(T)| below 1 mm
 *     P3 every limit (trolley/hoist acceleration and velocity, cable and
 *        trolley range) holds at every output sample of the plan to 1e-9
 *     P4 T changes by less than 0.5 % from N to 2N segments
 *   test_plan jacobian CASE [--set ...]  NLP constraint Jacobian vs central
 *     finite differences (step 1e-5), max |J - J_fd| / max(|J|, 1) <= 1e-5,
 *     near the initial guess (perturbed 2 %, fixed seed; integrator at rtol
 *     1e-12 so the FD noise is ~1e-7)
 *   test_plan hessian CASE [--set ...]   the Lagrangian's Hessian of a planar
 *     move over stacks ([plan] stack_hessian = exact) vs central finite
 *     differences of the Lagrangian's gradient from the constraint Jacobian
 *     (step RTG_FD_H, 1e-5), max |H - H_fd| / max(|H_fd|, 1) <= 5e-3 over all
 *     n x n entries, at the perturbed guess with pseudo-random multipliers
 *   test_plan stack CASE [--set ...]     a move over a stack: optimal, the
 *     load's underside (the spreader's, or the container's: [plan]
 *     container_height, footprint container_width, container_length) keeps
 *     stack_margin to 1 mm over every stack its footprint overlaps at every
 *     output sample ([sim] dt_out; issue 17: before, only clearance >= 0
 *     was checked, and plan_stack.ini kept 0.27 m against 0.3 m)
 *   test_plan warm CASE                  a warm start from a neighbouring D0
 *     reaches the same T as a cold start (1e-4 relative)
 * Known answers (issue 12), numbers the planner does not compute:
 *   test_plan rigid CASE D0 [--set ...]  a hoist-limited move: T_rigid from
 *     the closed-form bang-coast-bang time written here (not plan_rigid_time);
 *     the hoist's time must exceed the trolley's (else the case is not
 *     hoist-limited and the test says so), and
 *       T_rigid (1 - 1e-9) <= T <= T_rigid (1 + 5e-4)
 *     (below is impossible: no move beats its rigid bound; above means the
 *     planner lost time: N = 40 costs it 3.3e-4 at D0 = 2..10 m)
 *   test_plan answer CASE D0 FILE [--set ...]  a trolley-limited move against
 *     the time-optimal T of the answer file (d0,T rows, '#' comments; made by
 *     tests/answers/ch7_topt.py, an independent collocation of the
 *     continuous-time problem):
 *       T_ans (1 - 1e-4) <= T <= T_ans (1 + 2e-3)
 *     The lower side is the strict one: a plan faster than the continuous
 *     optimum by more than the answer's uncertainty (~1e-5) is impossible
 *     (its piecewise-constant controls are admissible controls of that
 *     problem), so it is a planner that stopped imposing a constraint. The
 *     upper side allows for the planner's N = 40 piecewise-constant controls
 *     (about 0.18 % above the continuous optimum at these D0) and fails a
 *     planner that lost a further ~0.02 %.
 * 3D moves (issue 17):
 *   test_plan move3d CASE [--set ...]    a 3D move: optimal; re-flown
 *     independently (every coordinate integrated, CVODES rtol 1e-11) the
 *     sway sqrt(r_x^2 + r_y^2 + (r_x'^2 + r_y'^2)/omega^2) below
 *     move.sway_tolerance, the misalignment (horizontal distance to
 *     (target, target_y)) below 1 mm, the largest |theta_s| over 30 s after
 *     T with the drives still below move.skew_tolerance_deg; every drive's
 *     acceleration and speed limit at every output sample to 1e-9; T >=
 *     each driven axis's rigid time (closed form written here)
 *   test_plan sym CASE D0 [--set ...]    symmetry: the trolley-only move of
 *     D0 with the trolley's limits set to the gantry's, and the gantry-only
 *     move (gantry_d0 = D0, trolley still): the same dynamics (p_T = x_v +
 *     x_T at theta_v = 0), so the same time optimum, |T_g / T_t - 1| <= 1e-5
 *     (each is solved to ~1e-6); the gantry plan never drives the trolley
 *   test_plan replan3d CASE [--set ...]  re-planning a 3D move from the
 *     state its plan reaches at T/4, T/2, 3T/4 (gantry moving): see
 *     test_replan3d
 *   test_plan combined CASE [--set ...]  a gantry + trolley + hoist move:
 *     T >= every single axis's rigid time and T < their sum (the axes
 *     one after another), time saved printed
 *   test_plan cables CASE [--set ...]    a move with yaw planned on the MCM
 *     and re-flown on the four-cable multibody model ([crane] model =
 *     cables): the largest |theta_s| over 30 s after T below
 *     move.skew_tolerance_deg
 * Exit 0 on success; a failure prints which check and the numbers.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan.h"

#include "check.h"

static int load(const char *path, int nset, const char **sets, plan_spec *s)
{
    crane_case *c = crane_case_load(path, nset, sets);
    char err[1024];
    if (!c || plan_spec_from_case(c, s, err, sizeof err) != PLAN_OK ||
        crane_case_check_unused(c) != CRANE_OK) {
        fprintf(stderr, "case %s: %s\n", path, c ? crane_case_error(c) : "out of memory");
        crane_case_free(c);
        return -1;
    }
    crane_case_free(c);
    return 0;
}

static plan *solve(const plan_spec *s)
{
    plan *p = plan_create(s);
    if (!p)
        return NULL;
    plan_result r = plan_solve(p);
    fprintf(stderr, "  N = %d: %s, T = %.6f s, T_rigid = %.6f s, %d iterations, %.2f s (%.2f s integrating)%s%s\n",
            s->segments, plan_result_to_string(r), plan_get_T(p), plan_get_T_rigid(p), plan_get_iterations(p),
            plan_get_solve_seconds(p), plan_get_sim_seconds(p), r == PLAN_OPTIMAL ? "" : ": ",
            r == PLAN_OPTIMAL ? "" : plan_error(p));
    return p;
}

/* P3: limits at every output sample */
typedef struct lim_check {
    const plan_spec *s;
    double worst;
    char what[128];
    double tmin_clear;
    int n;
} lim_check;

static void excess(lim_check *lc, double v, const char *name, double t)
{
    if (v > lc->worst) {
        lc->worst = v;
        snprintf(lc->what, sizeof lc->what, "%s at t = %.4f s", name, t);
    }
}

static int sample_limits(void *user, const crane_sample *smp)
{
    lim_check *lc = user;
    const crane_limits *L = &lc->s->limits;
    const double *x = smp->x;
    excess(lc, fabs(smp->u[CRANE_X_T]) - L->acc[CRANE_X_T], "trolley acceleration", smp->t);
    excess(lc, fabs(smp->u[CRANE_L]) - L->acc[CRANE_L], "hoist acceleration", smp->t);
    excess(lc, fabs(x[CRANE_RATE(CRANE_X_T)]) - L->vel[CRANE_X_T], "trolley velocity", smp->t);
    excess(lc, fabs(x[CRANE_RATE(CRANE_L)]) - L->vel[CRANE_L], "hoist velocity", smp->t);
    excess(lc, L->trolley_min - x[CRANE_X_T], "trolley range (min)", smp->t);
    excess(lc, x[CRANE_X_T] - L->trolley_max, "trolley range (max)", smp->t);
    excess(lc, L->cable_min - x[CRANE_L], "cable range (min)", smp->t);
    excess(lc, x[CRANE_L] - L->cable_max, "cable range (max)", smp->t);
    /* the load's footprint along X: the spreader's or the container's
     * (width along X, length across, turned by theta_v + theta_s) */
    const plan_spec *ps = lc->s;
    double psi = x[CRANE_THETA_V] + x[CRANE_THETA_S];
    double hw = fmax(ps->spreader_half_width, 0.5 * ps->container_width) * fabs(cos(psi)) +
                0.5 * ps->container_length * fabs(sin(psi));
    if (!(ps->container_length > 0))
        hw = fmax(ps->spreader_half_width, 0.5 * ps->container_width);
    for (int i = 0; i < lc->s->nstack; i++) {
        const plan_stack *k = &lc->s->stacks[i];
        if (smp->p_s[0] + hw > k->x_from && smp->p_s[0] - hw < k->x_to) {
            double c = smp->p_s[2] - ps->container_height - k->height;
            if (c < lc->tmin_clear)
                lc->tmin_clear = c;
        }
    }
    lc->n++;
    return 0;
}

/* Fly segments k0 .. k1-1 of the plan's controls (acc, tau) from x, in
 * place, with sim (CVODES at the re-flight tolerance). 0, or -1 after
 * saying why on stderr. */
static int fly_controls(crane_sim *sim, const double *acc, double tau, int k0, int k1, double x[CRANE_NX])
{
    double x1[CRANE_NX];
    for (int k = k0; k < k1; k++) {
        if (!sim || crane_sim_propagate(sim, x, acc + (size_t)k * CRANE_NU, NULL, tau, 1, x1, NULL, NULL, NAN,
                                        NULL) != CRANE_OK) {
            fprintf(stderr, "re-flight failed: %s\n", sim ? crane_sim_error(sim) : "out of memory");
            return -1;
        }
        memcpy(x, x1, sizeof x1);
    }
    return 0;
}

/* residual sway amplitude over both directions, sqrt(r^2 + (r'/omega)^2), m */
static double sway_of(const plan_spec *s, const double x[CRANE_NX])
{
    double w2 = s->params.g / x[CRANE_L];
    double rx = x[CRANE_R_X], vx = x[CRANE_RATE(CRANE_R_X)], ry = x[CRANE_R_Y], vy = x[CRANE_RATE(CRANE_R_Y)];
    return sqrt(rx * rx + ry * ry + (vx * vx + vy * vy) / w2);
}

/* P2: independent re-flight of the controls from the start state */
static void refly(plan *p, double *sway, double *mis)
{
    const plan_spec *s = plan_get_spec(p);
    double tau;
    const double *acc;
    int N = plan_get_controls(p, &tau, &acc);
    crane_sim *sim = crane_sim_create(&s->params, 1e-11, 1e-13);
    double x[CRANE_NX], ps[3];
    memcpy(x, s->x0, sizeof x);
    if (fly_controls(sim, acc, tau, 0, N, x)) {
        *sway = *mis = INFINITY;
        crane_sim_free(sim);
        return;
    }
    *sway = sway_of(s, x);
    crane_spreader(&s->params, x, ps, NULL, NULL);
    *mis = fabs(s->target - ps[0]);
    fprintf(stderr, "  re-flight: x_T(T) = %.9f (target %.9f), l(T) = %.9f, sway %.3g m, misalignment %.3g m\n",
            x[CRANE_X_T], s->x_T1, x[CRANE_L], *sway, *mis);
    crane_sim_free(sim);
}

static int test_move(const char *path, double d0, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    plan_spec_set_move(&s, s.target, d0, s.x0[CRANE_L], s.l1);
    fprintf(stderr, "move D0 = %g m\n", d0);
    plan *p = solve(&s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        plan_free(p);
        return 1;
    }
    double T = plan_get_T(p), Tr = plan_get_T_rigid(p);
    CHECK(T >= Tr, "P1: T = %.9g < T_rigid = %.9g", T, Tr);
    double sway, mis;
    refly(p, &sway, &mis);
    CHECK(sway < s.sway_tolerance, "P2: residual sway %.3g m >= %.3g m", sway, s.sway_tolerance);
    CHECK(mis < 1e-3, "P2: misalignment %.3g m >= 1 mm", mis);
    lim_check lc = {&s, 0.0, "none", INFINITY, 0};
    CHECK(plan_trajectory(p, sample_limits, &lc) == PLAN_OPTIMAL, "trajectory: %s", plan_error(p));
    fprintf(stderr, "  limits: %d samples, worst excess %.3g (%s)\n", lc.n, lc.worst, lc.what);
    CHECK(lc.worst <= 1e-9, "P3: limit exceeded by %.3g: %s", lc.worst, lc.what);
    CHECK(lc.n > 10, "P3: only %d samples", lc.n);
    /* P4 (jerk-limited plans converge more slowly: reported, not asserted) */
    int jerk = s.jerk_trolley > 0 || s.jerk_hoist > 0;
    plan_spec s2 = s;
    s2.segments = 2 * s.segments;
    plan *p2 = solve(&s2);
    CHECK(p2 && plan_status(p2) == PLAN_OPTIMAL, "2N plan not optimal: %s", p2 ? plan_error(p2) : "no memory");
    if (p2 && plan_status(p2) == PLAN_OPTIMAL) {
        double T2 = plan_get_T(p2), rel = fabs(T2 - T) / T;
        fprintf(stderr, "  T(N) = %.6f, T(2N) = %.6f: change %.3f %%\n", T, T2, 100 * rel);
        CHECK(jerk || rel < 0.005, "P4: T changes by %.3f %% from N to 2N", 100 * rel);
        CHECK(T2 >= Tr, "P1 (2N): T = %.9g < T_rigid = %.9g", T2, Tr);
    }
    plan_free(p2);
    plan_free(p);
    return failures ? 1 : 0;
}

static int test_jacobian(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    s.rtol = 1e-12;
    s.atol = 1e-14;
    plan *p = plan_create(&s);
    double err = 0;
    int r = -1, c = -1;
    double h = getenv("RTG_FD_H") ? atof(getenv("RTG_FD_H")) : 1e-5;
    plan_result res = plan_check_jacobian(p, h, 0.02, &err, &r, &c);
    CHECK(res == PLAN_OPTIMAL, "check failed: %s", plan_error(p));
    fprintf(stderr, "Jacobian vs FD: max scaled error %.3g (row %d, column %d), N = %d, %d stacks, jerk %g/%g\n", err,
            r, c, s.segments, s.nstack, s.jerk_trolley, s.jerk_hoist);
    CHECK(err <= 1e-5, "Jacobian differs from finite differences by %.3g (row %d, column %d)", err, r, c);
    plan_free(p);
    return failures ? 1 : 0;
}

/* the Lagrangian's Hessian of a planar move over stacks (stack_hessian =
 * exact) against central differences of its gradient (plan_check_hessian) */
static int test_hessian(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    s.stack_hessian = PLAN_HESS_EXACT;
    plan *p = plan_create(&s);
    double err = 0;
    int r = -1, c = -1, nnz = 0;
    double h = getenv("RTG_FD_H") ? atof(getenv("RTG_FD_H")) : 1e-5;
    plan_result res = plan_check_hessian(p, h, 0.02, &err, &r, &c, &nnz);
    CHECK(res == PLAN_OPTIMAL, "check failed: %s", plan_error(p));
    fprintf(stderr, "Hessian vs FD of the Lagrangian's gradient: max scaled error %.3g (row %d, column %d), %d entries, N = %d, %d stacks\n",
            err, r, c, nnz, s.segments, s.nstack);
    /* the Hessian is itself a forward difference (step 1e-7): O(h) truncation,
     * measured 2.2e-3 on the yard move y00044 (N = 40) against the central
     * difference at 1e-5, 1.3e-3 at 1e-6; a wrong or missing entry is O(1) */
    CHECK(err <= 5e-3, "Hessian differs from finite differences by %.3g (row %d, column %d)", err, r, c);
    plan_free(p);
    return failures ? 1 : 0;
}

static double rigid_axis_time(double d, double a, double v);

/* A bound on a planar move over stacks that anyone can fly (written here):
 * the hoist takes the load up at its limits to the level that clears the
 * highest stack the footprint can meet on the way (cable z_T -
 * container_height - height - margin, or stays at the start when higher),
 * then the trolley crosses, then the hoist lowers, one after another:
 * T_seq = t_up + t_cross + t_down. 0 when no such level exists. */
static double sequential_time(const plan_spec *s)
{
    const crane_limits *L = &s->limits;
    double hw = s->spreader_half_width > 0.5 * s->container_width ? s->spreader_half_width : 0.5 * s->container_width;
    double xs0 = s->x0[CRANE_X_V] + s->x0[CRANE_X_T], xs1 = s->target;
    double lo = xs0 < xs1 ? xs0 : xs1, hi = xs0 < xs1 ? xs1 : xs0, hmax = -INFINITY;
    for (int i = 0; i < s->nstack; i++)
        if (s->stacks[i].x_to + hw > lo && s->stacks[i].x_from - hw < hi && s->stacks[i].height > hmax)
            hmax = s->stacks[i].height;
    double l0 = s->x0[CRANE_L], lu = s->params.z_T - s->container_height - hmax - s->stack_margin;
    if (lu > l0)
        lu = l0;
    if (!(lu >= L->cable_min))
        return 0.0;
    return rigid_axis_time(l0 - lu, L->acc[CRANE_L], L->vel[CRANE_L]) +
           rigid_axis_time(s->x_T1 - s->x0[CRANE_X_T], L->acc[CRANE_X_T], L->vel[CRANE_X_T]) +
           rigid_axis_time(s->l1 - lu, L->acc[CRANE_L], L->vel[CRANE_L]);
}

static int test_stack(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    CHECK(s.nstack > 0, "the case has no stacks");
    plan *p = solve(&s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        plan_free(p);
        return 1;
    }
    lim_check lc = {&s, 0.0, "none", INFINITY, 0};
    plan_trajectory(p, sample_limits, &lc);
    fprintf(stderr, "  stacks: min clearance %.4f m (margin %.3f m), limits worst excess %.3g (%s)\n", lc.tmin_clear,
            s.stack_margin, lc.worst, lc.what);
    CHECK(lc.tmin_clear >= s.stack_margin - 1e-3, "the load comes within %.4f m of a stack (margin %.3f m)",
          lc.tmin_clear, s.stack_margin);
    CHECK(lc.worst <= 1e-9, "limit exceeded by %.3g: %s", lc.worst, lc.what);
    CHECK(plan_get_T(p) >= plan_get_T_rigid(p), "T < T_rigid");
    if (!plan_is_3d(&s)) {
        /* no worse than the sequential hoist-up, cross, lower move (a local
         * optimum above it is a planner that lost its way: at main before the
         * skyline guess, yard moves ended up to 12 % above better optima) */
        double ts = sequential_time(&s);
        fprintf(stderr, "  T = %.4f s, T_rigid %.4f s, sequential hoist-up, cross, lower %.4f s\n", plan_get_T(p),
                plan_get_T_rigid(p), ts);
        CHECK(!(ts > 0) || plan_get_T(p) <= ts, "T = %.4f s above the sequential move's %.4f s", plan_get_T(p), ts);
    }
    double sway, mis;
    refly(p, &sway, &mis);
    CHECK(sway < s.sway_tolerance && mis < 1e-3, "sway %.3g, misalignment %.3g", sway, mis);
    plan_free(p);
    return failures ? 1 : 0;
}

/* a stack move whose line searches backtrack (issue 13): the rows are
 * evaluated at every trial point, their Jacobian (the sensitivities, most
 * of an evaluation's cost) only at the first trial of a line search and at
 * the accepted points: optimal, verified clear of the stacks, and no more
 * Jacobians than maxjac (measured + 5 %), under half the row evaluations */
static int test_trials(const char *path, double maxjac, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    plan *p = solve(&s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        plan_free(p);
        return 1;
    }
    long rows = 0, jac = 0;
    plan_get_evaluations(p, &rows, &jac);
    fprintf(stderr,
            "  T = %.6f s, %d iterations, %ld row evaluations, %ld with the Jacobian (guard %g), clearance %.4f m\n",
            plan_get_T(p), plan_get_iterations(p), rows, jac, maxjac, plan_get_min_clearance(p));
    CHECK(jac <= maxjac, "%ld Jacobian evaluations > %g", jac, maxjac);
    CHECK(2 * jac < rows, "%ld Jacobian evaluations of %ld: the trial points are not evaluated without", jac, rows);
    CHECK(jac > plan_get_iterations(p), "%ld Jacobians for %d iterations", jac, plan_get_iterations(p));
    CHECK(plan_get_min_clearance(p) >= s.stack_margin - 1e-3, "clearance %.4f m on the re-flight",
          plan_get_min_clearance(p));
    plan_free(p);
    return failures ? 1 : 0;
}

/* [plan] stack_plain_first (issue 13): a planar move over stacks planned
 * first without its stacks. taken = 1: the move's plan is the plain move's
 * own plan (the same T, bits, and iterations as plan_solve of the spec
 * without stacks), it clears the stacks on an independent dense re-flight
 * (sample_limits), its T is not above the stack NLP's
 * (stack_plain_first = 0) by more than 1e-5, and it takes fewer
 * iterations. taken = 0: the plain plan does not clear, and the move plans
 * the same bits as the stack NLP alone, its iterations that plan's and the
 * plain plan's. taken = 2: not tried (a stack higher than both end cables
 * allow): the stack NLP alone, the same bits and iterations. */
static int test_plainfirst(const char *path, int taken, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    CHECK(s.nstack > 0 && s.stack_plain_first == 1, "the case has no stacks or stack_plain_first is off");
    plan_spec s0 = s, sp = s;
    s0.stack_plain_first = 0;
    sp.nstack = 0;
    plan *p = solve(&s), *p0 = solve(&s0), *pp = solve(&sp);
    int ok = p && p0 && pp && plan_status(p) == PLAN_OPTIMAL && plan_status(p0) == PLAN_OPTIMAL &&
             plan_status(pp) == PLAN_OPTIMAL;
    CHECK(ok, "a plan is not optimal: %s / %s / %s", p ? plan_error(p) : "no memory", p0 ? plan_error(p0) : "no memory",
          pp ? plan_error(pp) : "no memory");
    if (ok) {
        fprintf(stderr,
                "  plain first: T = %.9f s, %d iterations; stack NLP alone: T = %.9f s, %d iterations; without the "
                "stacks: T = %.9f s, %d iterations\n",
                plan_get_T(p), plan_get_iterations(p), plan_get_T(p0), plan_get_iterations(p0), plan_get_T(pp),
                plan_get_iterations(pp));
        if (taken == 1) {
            CHECK(plan_get_T(p) == plan_get_T(pp) && plan_get_iterations(p) == plan_get_iterations(pp),
                  "not the plain plan");
            CHECK(plan_get_T(p) <= plan_get_T(p0) * (1 + 1e-5), "T %.9f s above the stack NLP's %.9f s", plan_get_T(p),
                  plan_get_T(p0));
            CHECK(plan_get_iterations(p) < plan_get_iterations(p0), "%d iterations, the stack NLP %d",
                  plan_get_iterations(p), plan_get_iterations(p0));
            lim_check lc = {&s, 0.0, "none", INFINITY, 0};
            plan_trajectory(p, sample_limits, &lc);
            fprintf(stderr, "  min clearance %.4f m (margin %.3f m), limits worst excess %.3g (%s)\n", lc.tmin_clear,
                    s.stack_margin, lc.worst, lc.what);
            CHECK(lc.tmin_clear >= s.stack_margin - 1e-3, "the load comes within %.4f m of a stack", lc.tmin_clear);
            CHECK(lc.worst <= 1e-9, "limit exceeded by %.3g: %s", lc.worst, lc.what);
            double sway, mis;
            refly(p, &sway, &mis);
            CHECK(sway < s.sway_tolerance && mis < 1e-3, "sway %.3g, misalignment %.3g", sway, mis);
        } else {
            CHECK(plan_get_T(p) == plan_get_T(p0), "T %.9f s, the stack NLP alone %.9f s", plan_get_T(p),
                  plan_get_T(p0));
            int want = plan_get_iterations(p0) + (taken == 2 ? 0 : plan_get_iterations(pp));
            CHECK(plan_get_iterations(p) == want, "%d iterations, not %d", plan_get_iterations(p), want);
        }
    }
    plan_free(p);
    plan_free(p0);
    plan_free(pp);
    return failures ? 1 : 0;
}

static int test_warm(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    plan_spec a = s, b = s;
    plan_spec_set_move(&a, s.target, 9.5, s.x0[CRANE_L], s.l1);
    plan_spec_set_move(&b, s.target, 10.0, s.x0[CRANE_L], s.l1);
    plan *pa = solve(&a), *cold = solve(&b), *warm = plan_create(&b);
    CHECK(plan_set_guess(warm, pa) == PLAN_OPTIMAL, "set_guess: %s", plan_error(warm));
    plan_result r = plan_solve(warm);
    fprintf(stderr, "  warm: %s, T = %.6f s, %d iterations, %.2f s\n", plan_result_to_string(r), plan_get_T(warm),
            plan_get_iterations(warm), plan_get_solve_seconds(warm));
    CHECK(r == PLAN_OPTIMAL, "warm start failed: %s", plan_error(warm));
    double rel = fabs(plan_get_T(warm) - plan_get_T(cold)) / plan_get_T(cold);
    CHECK(rel < 1e-4, "warm T %.9g differs from cold T %.9g", plan_get_T(warm), plan_get_T(cold));
    /* the neighbour's profile scaled to this move's distances (issue 13)
     * against the neighbour's profile as it is (before_warm): the scaled
     * start lands, so it takes fewer iterations (measured: 1 against 7) */
    plan_spec bb = b;
    bb.before_warm = 1;
    plan *before = plan_create(&bb);
    CHECK(plan_set_guess(before, pa) == PLAN_OPTIMAL, "set_guess: %s", plan_error(before));
    r = plan_solve(before);
    fprintf(stderr, "  warm as before: %s, T = %.6f s, %d iterations\n", plan_result_to_string(r), plan_get_T(before),
            plan_get_iterations(before));
    CHECK(r == PLAN_OPTIMAL, "warm start as before failed: %s", plan_error(before));
    CHECK(plan_get_iterations(warm) < plan_get_iterations(before), "scaled warm start: %d iterations, as before %d",
          plan_get_iterations(warm), plan_get_iterations(before));
    plan_free(before);
    plan_free(pa);
    plan_free(cold);
    plan_free(warm);
    /* hoist-limited moves warm from a neighbour on either side: the same
     * status and T as cold to 1e-6 (measured within 2e-8) */
    for (double d = 3.0; d <= 11.0; d += 4.0)
        for (int sg = -1; sg <= 1; sg += 2) {
            plan_spec c = s, nbs = s;
            plan_spec_set_move(&c, s.target, d, s.x0[CRANE_L], s.l1);
            plan_spec_set_move(&nbs, s.target, d + 0.5 * sg, s.x0[CRANE_L], s.l1);
            plan *pn = solve(&nbs), *pc = solve(&c), *pw = plan_create(&c);
            CHECK(plan_set_guess(pw, pn) == PLAN_OPTIMAL, "set_guess: %s", plan_error(pw));
            plan_result rw = plan_solve(pw);
            double e = (plan_get_T(pw) - plan_get_T(pc)) / plan_get_T(pc);
            fprintf(stderr, "  D0 = %g m from %g m: %s, T - T_cold = %.2e relative, %d iterations (cold %d)\n", d,
                    d + 0.5 * sg, plan_result_to_string(rw), e, plan_get_iterations(pw), plan_get_iterations(pc));
            CHECK(rw == PLAN_OPTIMAL && plan_status(pc) == PLAN_OPTIMAL, "D0 = %g m warm %s, cold %s", d,
                  plan_result_to_string(rw), plan_result_to_string(plan_status(pc)));
            CHECK(fabs(e) < 1e-6, "D0 = %g m: warm T %.9g, cold T %.9g", d, plan_get_T(pw), plan_get_T(pc));
            plan_free(pn);
            plan_free(pc);
            plan_free(pw);
        }
    return failures ? 1 : 0;
}

/* rest-to-rest minimum time over distance d, |acc| <= a, |vel| <= v: the
 * triangular profile while the peak speed sqrt(a d) stays within v, else
 * accelerate to v, coast, brake (written here, independent of the planner) */
static double rigid_axis_time(double d, double a, double v)
{
    d = fabs(d);
    double t_acc = v / a, d_acc = 0.5 * a * t_acc * t_acc;
    if (2.0 * d_acc >= d)
        return 2.0 * sqrt(d / a);
    return 2.0 * t_acc + (d - 2.0 * d_acc) / v;
}

static int test_rigid(const char *path, double d0, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    plan_spec_set_move(&s, s.target, d0, s.x0[CRANE_L], s.l1);
    const crane_limits *L = &s.limits;
    double tT = rigid_axis_time(s.x_T1 - s.x0[CRANE_X_T], L->acc[CRANE_X_T], L->vel[CRANE_X_T]);
    double tL = rigid_axis_time(s.l1 - s.x0[CRANE_L], L->acc[CRANE_L], L->vel[CRANE_L]);
    double Tr = fmax(tT, tL);
    fprintf(stderr, "rigid bound D0 = %g m: trolley %.9f s, hoist %.9f s\n", d0, tT, tL);
    CHECK(tL > tT, "D0 = %g m is not hoist-limited (trolley %.6f s >= hoist %.6f s): use the answer test", d0, tT, tL);
    plan *p = solve(&s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        plan_free(p);
        return 1;
    }
    double T = plan_get_T(p);
    fprintf(stderr, "  T = %.9f s, T / T_rigid - 1 = %.3e (allowed [-1e-9, 5e-4])\n", T, T / Tr - 1.0);
    CHECK(T >= Tr * (1.0 - 1e-9), "T = %.9f s below the rigid bound %.9f s", T, Tr);
    CHECK(T <= Tr * (1.0 + 5e-4), "T = %.9f s more than 5e-4 above the rigid bound %.9f s (%.3e)", T, Tr, T / Tr - 1);
    CHECK(fabs(plan_get_T_rigid(p) - Tr) <= 1e-12 * Tr, "plan_get_T_rigid %.12g differs from the closed form %.12g",
          plan_get_T_rigid(p), Tr);
    plan_free(p);
    return failures ? 1 : 0;
}

/* T of row d0 in an answer file (d0,T; '#' comment lines, a header line), or NaN */
static double answer_T(const char *file, double d0)
{
    FILE *f = fopen(file, "r");
    if (!f) {
        fprintf(stderr, "cannot open the answer file %s\n", file);
        return NAN;
    }
    char line[512];
    double T = NAN;
    while (fgets(line, sizeof line, f)) {
        double d, t;
        if (line[0] == '#' || sscanf(line, "%lf,%lf", &d, &t) != 2)
            continue;
        if (fabs(d - d0) < 1e-9)
            T = t;
    }
    fclose(f);
    return T;
}

/* The known answer for d0 and the plan of the move at d0: 0 and *out
 * optimal, or the test's exit status (1 failed, 2 bad case). */
static int plan_with_answer(const char *path, double d0, const char *file, int nset, const char **sets,
                            plan_spec *s, double *Ta, plan **out)
{
    *out = NULL;
    *Ta = answer_T(file, d0);
    CHECK(isfinite(*Ta) && *Ta > 0, "no answer for D0 = %g m in %s", d0, file);
    if (!(isfinite(*Ta) && *Ta > 0))
        return 1;
    if (load(path, nset, sets, s))
        return 2;
    plan_spec_set_move(s, s->target, d0, s->x0[CRANE_L], s->l1);
    plan *p = solve(s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        plan_free(p);
        return 1;
    }
    *out = p;
    return 0;
}

static int test_answer(const char *path, double d0, const char *file, int nset, const char **sets)
{
    plan_spec s;
    double Ta;
    plan *p;
    int rc = plan_with_answer(path, d0, file, nset, sets, &s, &Ta, &p);
    if (rc)
        return rc;
    double T = plan_get_T(p), rel = T / Ta - 1.0;
    fprintf(stderr, "  D0 = %g m: T = %.9f s, answer %.9f s, T / T_ans - 1 = %+.3e (allowed [-1e-4, +2e-3])\n", d0, T,
            Ta, rel);
    CHECK(rel >= -1e-4, "T = %.9f s is below the time-optimal answer %.9f s by %.3e: impossible", T, Ta, -rel);
    CHECK(rel <= 2e-3, "T = %.9f s is %.3f %% above the time-optimal answer %.9f s (allowed 0.2 %%)", T, 100 * rel, Ta);
    plan_free(p);
    return failures ? 1 : 0;
}

/* Re-planning from a state on the plan (issue 16's re-planning, found by its
 * helper: each re-plan from a moving state landed later). Bellman: the rest of
 * a time-optimal move, planned again from the state the plan reaches at
 * t_cut, takes no longer than the plan's remainder (up to the transcription:
 * N segments over the rest), and the whole can never beat the continuous
 * optimum of the answer file. For each cut t_cut = T/4, T/2, 3T/4:
 *   T_ans (1 - 1e-4) <= t_cut + T_rest <= T (1 + 1e-3)
 * The state at t_cut is re-flown here with CVODES at rtol 1e-11 from the
 * start (not the shooting nodes). */
static int test_replan(const char *path, double d0, const char *file, int nset, const char **sets)
{
    plan_spec s;
    double Ta;
    plan *p;
    int rc = plan_with_answer(path, d0, file, nset, sets, &s, &Ta, &p);
    if (rc)
        return rc;
    double T = plan_get_T(p), tau;
    const double *acc;
    int N = plan_get_controls(p, &tau, &acc);
    crane_sim *sim = crane_sim_create(&s.params, 1e-11, 1e-13);
    double x[CRANE_NX];
    memcpy(x, s.x0, sizeof x);
    int next_cut = 1;
    for (int k = 0; k < N && next_cut <= 3; k++) {
        if (fly_controls(sim, acc, tau, k, k + 1, x)) {
            CHECK(0, "re-flight of the plan failed");
            break;
        }
        if (k + 1 != next_cut * N / 4)
            continue;
        double t_cut = (k + 1) * tau;
        plan_spec s2 = s;
        memcpy(s2.x0, x, sizeof x);
        plan *q = plan_create(&s2);
        if (q && plan_set_guess_tail(q, acc, N, tau, t_cut) == PLAN_OPTIMAL) {
            plan_solve(q);
            fprintf(stderr, "  re-plan (warm from the plan's rest): %s, T = %.6f s, %d iterations%s%s\n",
                    plan_result_to_string(plan_status(q)), plan_get_T(q), plan_get_iterations(q),
                    plan_status(q) == PLAN_OPTIMAL ? "" : ": ", plan_status(q) == PLAN_OPTIMAL ? "" : plan_error(q));
        }
        int ok = q && plan_status(q) == PLAN_OPTIMAL;
        CHECK(ok, "re-plan at t = %.3f s not optimal: %s", t_cut, q ? plan_error(q) : "no memory");
        if (ok) {
            double tot = t_cut + plan_get_T(q);
            fprintf(stderr,
                    "  D0 = %g m, cut at %.3f s (v_T %.3f m/s, v_l %.3f m/s, r_x %.4f m): rest %.6f s, total %.6f s,"
                    " plan %.6f s (%+.2e), answer %.6f s (%+.2e)\n",
                    d0, t_cut, x[CRANE_RATE(CRANE_X_T)], x[CRANE_RATE(CRANE_L)], x[CRANE_R_X], plan_get_T(q), tot, T,
                    tot / T - 1, Ta, tot / Ta - 1);
            CHECK(tot >= Ta * (1 - 1e-4), "cut %.3f s: %.6f s beats the time optimum %.6f s: impossible", t_cut, tot,
                  Ta);
            CHECK(tot <= T * (1 + 1e-3), "cut %.3f s: re-planned total %.6f s is %.3f %% over the plan's %.6f s", t_cut,
                  tot, 100 * (tot / T - 1), T);
        }
        plan_free(q);
        next_cut++;
    }
    crane_sim_free(sim);
    plan_free(p);
    return failures ? 1 : 0;
}

/* ---- 3D moves (issue 17) ---------------------------------------------- */
static const char *const axis_name[CRANE_NU] = {"gantry X", "gantry Y", "gantry yaw", "trolley", "hoist"};

static int sample_limits3d(void *user, const crane_sample *smp)
{
    lim_check *lc = user;
    const crane_limits *L = &lc->s->limits;
    char nm[64];
    for (int q = 0; q < CRANE_NU; q++) {
        snprintf(nm, sizeof nm, "%s acceleration", axis_name[q]);
        excess(lc, fabs(smp->u[q]) - L->acc[q] * (1 + 1e-9), nm, smp->t);
        snprintf(nm, sizeof nm, "%s velocity", axis_name[q]);
        excess(lc, fabs(smp->x[CRANE_RATE(q)]) - L->vel[q], nm, smp->t);
    }
    return sample_limits(user, smp);
}

/* independent re-flight of a 3D plan, all eight coordinates, then 30 s with
 * the drives still: end sway, misalignment, the largest |theta_s| after T */
static void refly3d(plan *p, double *sway, double *mis, double *skew, double xend[CRANE_NX])
{
    const plan_spec *s = plan_get_spec(p);
    double tau;
    const double *acc;
    int N = plan_get_controls(p, &tau, &acc);
    crane_sim *sim = crane_sim_create(&s->params, 1e-11, 1e-13);
    double x[CRANE_NX], xs[CRANE_NX * 60], u0[CRANE_NU] = {0, 0, 0, 0, 0}, ps[3];
    memcpy(x, s->x0, sizeof x);
    *sway = *mis = *skew = INFINITY;
    if (fly_controls(sim, acc, tau, 0, N, x)) {
        crane_sim_free(sim);
        return;
    }
    *sway = sway_of(s, x);
    crane_spreader(&s->params, x, ps, NULL, NULL);
    *mis = hypot(s->target - ps[0], s->target_y - ps[1]);
    memcpy(xend, x, sizeof x);
    /* the motored rates are zero at T to the planner's accuracy: set them
     * exactly still for the free flight after the move */
    for (int q = 0; q < CRANE_NU; q++)
        x[CRANE_RATE(q)] = 0.0;
    double sk = fabs(x[CRANE_THETA_S]);
    if (crane_sim_propagate(sim, x, u0, NULL, 30.0, 60, xs, NULL, NULL, NAN, NULL) == CRANE_OK) {
        for (int j = 0; j < 60; j++)
            sk = fmax(sk, fabs(xs[j * CRANE_NX + CRANE_THETA_S]));
        *skew = sk;
    }
    fprintf(stderr,
            "  re-flight: x_v %.6f, y_v %.6f, theta_v %.6f deg, x_T %.6f, l %.6f; sway %.3g m, misalignment %.3g m, "
            "max |theta_s| after T %.3g deg\n",
            x[CRANE_X_V], x[CRANE_Y_V], x[CRANE_THETA_V] * 180 / M_PI, x[CRANE_X_T], x[CRANE_L], *sway, *mis,
            *skew * 180 / M_PI);
    crane_sim_free(sim);
}

static double axis_rigid(const plan_spec *s, int q)
{
    return rigid_axis_time(plan_end_of(s, q) - s->x0[q], s->limits.acc[q], s->limits.vel[q]);
}

static int test_move3d(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    CHECK(plan_is_3d(&s), "the case is not a 3D move");
    plan *p = solve(&s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        plan_free(p);
        return 1;
    }
    double T = plan_get_T(p);
    double sway, mis, skew, xe[CRANE_NX];
    refly3d(p, &sway, &mis, &skew, xe);
    /* the rigid time of the distance each axis travelled on the re-flight
     * (the planned end is exact only to the NLP's accuracy, ~1e-7 m, which
     * at full speed is ~1e-7 s: more than the 1e-9 relative allowed here) */
    for (int q = 0; q < CRANE_NU; q++) {
        double tq = rigid_axis_time(xe[q] - s.x0[q], s.limits.acc[q], s.limits.vel[q]);
        CHECK(T >= tq * (1 - 1e-9), "T = %.9f s below the %s's rigid time %.9f s", T, axis_name[q], tq);
    }
    CHECK(sway < s.sway_tolerance, "residual sway %.3g m >= %.3g m", sway, s.sway_tolerance);
    CHECK(mis < 1e-3, "misalignment %.3g m >= 1 mm", mis);
    CHECK(skew < s.skew_tolerance, "residual skew %.3g deg >= %.3g deg", skew * 180 / M_PI,
          s.skew_tolerance * 180 / M_PI);
    lim_check lc = {&s, 0.0, "none", INFINITY, 0};
    CHECK(plan_trajectory(p, sample_limits3d, &lc) == PLAN_OPTIMAL, "trajectory: %s", plan_error(p));
    fprintf(stderr, "  limits: %d samples, worst excess %.3g (%s)\n", lc.n, lc.worst, lc.what);
    CHECK(lc.worst <= 1e-9, "limit exceeded by %.3g: %s", lc.worst, lc.what);
    plan_free(p);
    return failures ? 1 : 0;
}

/* Minimum time of a double integrator, |acc| <= A, |vel| <= V, from speed v0
 * to rest over the distance d (independent of the planner's plan_min_time:
 * bisection on T over the reachable set). Ending at rest at T, the farthest
 * reach is the profile v(t) = min(v0 + A t, V, A (T - t)) and the nearest
 * max(v0 - A t, -V, -A (T - t)) (T >= |v0| / A); T is feasible when d lies
 * between their integrals (exact: the trapezoid rule between the profile's
 * kinks, all of which are among the lines' crossings), and the feasible T
 * form a half-line. */
static double reach_v(double v0, double A, double V, double T, int far, double t)
{
    return far ? fmin(fmin(v0 + A * t, V), A * (T - t)) : fmax(fmax(v0 - A * t, -V), -A * (T - t));
}

static double reach_dist(double v0, double A, double V, double T, int far)
{
    double sg = far ? 1.0 : -1.0, tk[8] = {0.0, T, (sg * V - v0) / (sg * A), T - V / A, (A * T - sg * v0) / (2.0 * A)};
    int n = 5;
    for (int i = 1; i < n; i++) /* sort (insertion) */
        for (int j = i; j > 0 && tk[j] < tk[j - 1]; j--) {
            double w = tk[j];
            tk[j] = tk[j - 1];
            tk[j - 1] = w;
        }
    double sum = 0.0;
    for (int i = 0; i + 1 < n; i++) {
        double a = fmax(0.0, fmin(T, tk[i])), b = fmax(0.0, fmin(T, tk[i + 1]));
        sum += 0.5 * (b - a) * (reach_v(v0, A, V, T, far, a) + reach_v(v0, A, V, T, far, b));
    }
    return sum;
}

static double reach_time(double d, double v0, double A, double V)
{
    double lo = fabs(v0) / A, hi = lo + 2.0 * sqrt(fabs(d) / A + 1.0) + fabs(d) / V + 2.0 * V / A + 1.0;
    double eps = 1e-12 * (1.0 + fabs(d));
    if (reach_dist(v0, A, V, lo, 0) <= d + eps && d <= reach_dist(v0, A, V, lo, 1) + eps)
        return lo;
    for (int it = 0; it < 60; it++) {
        double m = 0.5 * (lo + hi);
        if (reach_dist(v0, A, V, m, 0) <= d + eps && d <= reach_dist(v0, A, V, m, 1) + eps)
            hi = m;
        else
            lo = m;
    }
    return hi;
}

/* test_plan replan3d CASE: re-planning a 3D move from a moving start. The
 * case's move planned from rest (T), its controls flown independently to
 * t = T/4, T/2, 3T/4 (every coordinate, CVODES rtol 1e-11), the rest
 * re-planned from the state there (the gantry moving, the swing and skew
 * as they are; warm from the plan's rest, plan_set_guess_tail, as the 3D
 * tracking controller re-plans): optimal; re-flown it meets the same sway,
 * misalignment and skew figures as test_plan move3d; its time is at least
 * each driven axis's double-integrator time from its speed there
 * (reach_time, written here) and, Bellman, t + T_rest reproduces T: not
 * below T (1 - 1e-4) (the re-plan's N segments are finer than the plan's,
 * so it may be a little faster: measured on plan_3d.ini -4.1e-5, -1.4e-5,
 * +1e-9), not above T (1 + 1e-3) (test_plan replan's bound in 2D; measured
 * +1.6e-4 at T/4 of the gantry X move, a neighbouring local optimum). From
 * the cold guess instead the cut at T/2 ends 0.37 % over T (another local
 * optimum) and the one at 3T/4 fails (the hoist's guess starts from rest,
 * not at the 0.45 m/s it has there). */
static int test_replan3d(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    CHECK(plan_is_3d(&s), "the case is not a 3D move");
    plan *p = solve(&s);
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        CHECK(0, "plan not optimal: %s", p ? plan_error(p) : "no memory");
        plan_free(p);
        return 1;
    }
    double T = plan_get_T(p), tau;
    const double *acc;
    int N = plan_get_controls(p, &tau, &acc);
    crane_sim *sim = crane_sim_create(&s.params, 1e-11, 1e-13);
    double x[CRANE_NX], vg = 0.0;
    memcpy(x, s.x0, sizeof x);
    int k0 = 0;
    for (int cut = 1; cut <= 3; cut++) {
        int k1 = cut * N / 4;
        if (fly_controls(sim, acc, tau, k0, k1, x)) {
            CHECK(0, "re-flight of the plan failed");
            break;
        }
        k0 = k1;
        double t_cut = k1 * tau;
        plan_spec s2 = s;
        memcpy(s2.x0, x, sizeof x);
        for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++)
            vg = fmax(vg, fabs(x[CRANE_RATE(q)]));
        plan *q = plan_create(&s2);
        if (q && plan_set_guess_tail(q, acc, N, tau, t_cut) == PLAN_OPTIMAL) {
            plan_solve(q);
            fprintf(stderr, "  re-plan (warm from the plan's rest): %s, T = %.6f s, %d iterations%s%s\n",
                    plan_result_to_string(plan_status(q)), plan_get_T(q), plan_get_iterations(q),
                    plan_status(q) == PLAN_OPTIMAL ? "" : ": ", plan_status(q) == PLAN_OPTIMAL ? "" : plan_error(q));
        }
        int ok = q && plan_status(q) == PLAN_OPTIMAL;
        CHECK(ok, "re-plan at t = %.3f s not optimal: %s", t_cut, q ? plan_error(q) : "no memory");
        if (ok) {
            double Tr = plan_get_T(q), tot = t_cut + Tr;
            fprintf(stderr,
                    "  cut at %.3f s (v_x_v %.3f, v_y_v %.3f m/s, v_theta_v %.3f deg/s, v_T %.3f, v_l %.3f m/s, r_y "
                    "%.4f m, theta_s %.4f deg): rest %.6f s, total %.6f s, plan %.6f s (%+.2e)\n",
                    t_cut, x[CRANE_RATE(CRANE_X_V)], x[CRANE_RATE(CRANE_Y_V)], x[CRANE_RATE(CRANE_THETA_V)] * 180 / M_PI,
                    x[CRANE_RATE(CRANE_X_T)], x[CRANE_RATE(CRANE_L)], x[CRANE_R_Y], x[CRANE_THETA_S] * 180 / M_PI, Tr,
                    tot, T, tot / T - 1);
            CHECK(tot >= T * (1 - 1e-4), "cut %.3f s: re-planned total %.6f s is %+.3e under the plan's %.6f s",
                  t_cut, tot, tot / T - 1, T);
            CHECK(tot <= T * (1 + 1e-3), "cut %.3f s: re-planned total %.6f s is %+.3e over the plan's %.6f s",
                  t_cut, tot, tot / T - 1, T);
            double sway, mis, skew, xe[CRANE_NX];
            refly3d(q, &sway, &mis, &skew, xe);
            /* the distance each axis travelled on the re-flight (the planned end is exact to the NLP's
             * accuracy), the least time within 1e-7 m of it (a start braking just onto the target,
             * as the hoist at 3T/4, puts the time on a square root's edge in the distance) */
            for (int a = 0; a < CRANE_NU; a++) {
                if (!plan_drives(&s2, a))
                    continue;
                double d = xe[a] - x[a], tq = INFINITY;
                for (int j = -1; j <= 1; j++)
                    tq = fmin(tq, reach_time(d + j * 1e-7, x[CRANE_RATE(a)], s.limits.acc[a], s.limits.vel[a]));
                CHECK(Tr >= tq * (1 - 1e-9), "cut %.3f s: T_rest = %.9f s below the %s's time %.9f s from its speed",
                      t_cut, Tr, axis_name[a], tq);
            }
            CHECK(sway < s.sway_tolerance, "cut %.3f s: residual sway %.3g m >= %.3g m", t_cut, sway, s.sway_tolerance);
            CHECK(mis < 1e-3, "cut %.3f s: misalignment %.3g m >= 1 mm", t_cut, mis);
            CHECK(skew < s.skew_tolerance, "cut %.3f s: residual skew %.3g deg >= %.3g deg", t_cut, skew * 180 / M_PI,
                  s.skew_tolerance * 180 / M_PI);
        }
        plan_free(q);
    }
    CHECK(vg > 0.1, "no cut had the gantry moving (largest speed %.3g): not a test of a moving start", vg);
    /* the bisection itself against cases done by hand (A = 1 m/s^2, V = 10 m/s): 4 m from rest, the
     * triangle, 4 s; moving away at 1 m/s, 1 s to stop (0.5 m further), then 4.5 m from rest,
     * 1 + 2 sqrt(4.5) s */
    CHECK(fabs(reach_time(4.0, 0.0, 1.0, 10.0) - 4.0) < 1e-6, "reach_time(4, 0) = %.9f, not 4", reach_time(4.0, 0.0, 1.0, 10.0));
    CHECK(fabs(reach_time(4.0, -1.0, 1.0, 10.0) - (1.0 + 2.0 * sqrt(4.5))) < 1e-6, "reach_time(4, -1) = %.9f",
          reach_time(4.0, -1.0, 1.0, 10.0));
    for (int i = 0; i < 5; i++) {
        /* the library's closed form against the bisection */
        double dd[5] = {4.0, 0.2, -3.0, 30.0, 1.0}, vv[5] = {1.0, 1.5, 0.7, -2.0, 0.0};
        double a = reach_time(dd[i], vv[i], 0.25, 2.2), b = plan_min_time(dd[i], vv[i], 0.25, 2.2);
        CHECK(fabs(a - b) < 1e-6 * (1 + b), "plan_min_time(%g, %g) = %.9f, the bisection %.9f", dd[i], vv[i], b, a);
    }
    crane_sim_free(sim);
    plan_free(p);
    return failures ? 1 : 0;
}

static int test_sym(const char *path, double d0, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    plan_spec t = s, g = s;
    /* trolley-only: the trolley gets the gantry's limits */
    t.limits.acc[CRANE_X_T] = s.limits.acc[CRANE_X_V];
    t.limits.vel[CRANE_X_T] = s.limits.vel[CRANE_X_V];
    plan_spec_set_move(&t, s.target, d0, s.x0[CRANE_L], s.l1);
    /* gantry-only: the gantry travels d0, the trolley stays where it starts;
     * the same objective (a 3D move's smoothing weight is smooth_3d) */
    plan_spec_set_move3d(&g, s.target, NAN, d0, d0, 0.0, s.x0[CRANE_L], s.l1);
    g.smooth_3d = g.smooth;
    CHECK(!plan_is_3d(&t) && plan_is_3d(&g) && !plan_drives(&g, CRANE_X_T), "set-up: not a trolley-only and a gantry-only move");
    CHECK(fabs(g.x_T1 - g.x0[CRANE_X_T]) < 1e-12, "set-up: the gantry-only move moves the trolley");
    fprintf(stderr, "trolley-only (trolley at the gantry's limits %g m/s^2, %g m/s), D0 = %g m:\n",
            t.limits.acc[CRANE_X_T], t.limits.vel[CRANE_X_T], d0);
    plan *pt = solve(&t);
    fprintf(stderr, "gantry-only, gantry_d0 = %g m:\n", d0);
    plan *pg = solve(&g);
    int ok = pt && pg && plan_status(pt) == PLAN_OPTIMAL && plan_status(pg) == PLAN_OPTIMAL;
    CHECK(ok, "plans not optimal: %s / %s", pt ? plan_error(pt) : "no memory", pg ? plan_error(pg) : "no memory");
    if (ok) {
        double Tt = plan_get_T(pt), Tg = plan_get_T(pg), rel = Tg / Tt - 1;
        double Tr = plan_get_T_rigid(pt);
        fprintf(stderr, "  T trolley %.9f s, T gantry %.9f s: T_g / T_t - 1 = %+.3e (allowed 1e-5); T_rigid %.6f s\n",
                Tt, Tg, rel, Tr);
        CHECK(fabs(rel) <= 1e-5, "gantry-only T %.9f s differs from trolley-only T %.9f s by %.3e", Tg, Tt, rel);
        double tau;
        const double *acc;
        int N = plan_get_controls(pg, &tau, &acc), moved = 0;
        for (int k = 0; k < N; k++) {
            CHECK(acc[k * CRANE_NU + CRANE_X_T] == 0.0, "the gantry-only plan drives the trolley (segment %d)", k);
            moved |= acc[k * CRANE_NU + CRANE_X_V] != 0.0;
        }
        CHECK(moved, "the gantry-only plan does not drive the gantry");
    }
    plan_free(pt);
    plan_free(pg);
    return failures ? 1 : 0;
}

static int test_combined(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    double sum = 0, mx = 0;
    int n = 0;
    for (int q = 0; q < CRANE_NU; q++) {
        double tq = axis_rigid(&s, q);
        if (tq > 0) {
            fprintf(stderr, "  %s alone (rigid): %.6f s\n", axis_name[q], tq);
            sum += tq;
            mx = fmax(mx, tq);
            n++;
        }
    }
    CHECK(n >= 3 && plan_drives(&s, CRANE_X_T) && plan_drives(&s, CRANE_L) &&
              (plan_drives(&s, CRANE_X_V) || plan_drives(&s, CRANE_Y_V)),
          "the case is not a gantry + trolley + hoist move");
    plan *p = solve(&s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (p && plan_status(p) == PLAN_OPTIMAL) {
        double T = plan_get_T(p);
        fprintf(stderr, "  combined T = %.6f s; slowest axis %.6f s; one after another %.6f s: saved %.6f s (%.1f %%)\n",
                T, mx, sum, sum - T, 100 * (sum - T) / sum);
        CHECK(T >= mx * (1 - 1e-9), "T = %.9f s below the slowest axis's rigid time %.9f s", T, mx);
        CHECK(T < sum, "T = %.9f s not below the axes one after another, %.9f s", T, sum);
    }
    plan_free(p);
    return failures ? 1 : 0;
}

static int test_cables(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    CHECK(plan_drives(&s, CRANE_THETA_V), "the case has no yaw");
    crane_params P = s.params;
    s.params.kind = CRANE_MODEL_MCM; /* planned on the MCM */
    plan *p = solve(&s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        plan_free(p);
        return 1;
    }
    P.kind = CRANE_MODEL_CABLES;
    double tau;
    const double *acc;
    int N = plan_get_controls(p, &tau, &acc);
    double y[CRANE_CABLES_NY], ys[CRANE_CABLES_NY * 300], xm[CRANE_NX], u0[CRANE_NU] = {0, 0, 0, 0, 0};
    CHECK(crane_cables_init(&P, s.x0, y) == CRANE_OK, "cables: no static start");
    crane_cables_sim *cs = crane_cables_sim_create(&P, 1e-9, 1e-11);
    CHECK(cs != NULL, "cables: no integrator");
    double sk_move = 0, sk_after = 0;
    int ok = cs != NULL;
    for (int k = 0; k < N && ok; k++) {
        ok = crane_cables_sim_propagate(cs, y, acc + (size_t)k * CRANE_NU, tau, 4, ys) == CRANE_OK;
        for (int j = 0; ok && j < 4; j++) {
            crane_cables_to_mcm(&P, ys + j * CRANE_CABLES_NY, xm, NULL);
            sk_move = fmax(sk_move, fabs(xm[CRANE_THETA_S]));
        }
        if (ok)
            memcpy(y, ys + 3 * CRANE_CABLES_NY, sizeof y);
    }
    /* the motored rates are zero at T to the planner's accuracy: exactly still after it */
    for (int q = 0; q < CRANE_NU; q++)
        y[CRANE_NU + q] = 0.0;
    if (ok)
        ok = crane_cables_sim_propagate(cs, y, u0, 30.0, 300, ys) == CRANE_OK;
    for (int j = 0; ok && j < 300; j++) {
        crane_cables_to_mcm(&P, ys + j * CRANE_CABLES_NY, xm, NULL);
        sk_after = fmax(sk_after, fabs(xm[CRANE_THETA_S]));
    }
    CHECK(ok, "cables re-flight failed: %s", cs ? crane_cables_sim_error(cs) : "");
    fprintf(stderr, "  four-cable re-flight: max |theta_s| during the move %.4f deg, over 30 s after T %.4f deg "
                    "(allowed %.3g deg); MCM planner's residual skew %.3g deg\n",
            sk_move * 180 / M_PI, sk_after * 180 / M_PI, s.skew_tolerance * 180 / M_PI,
            plan_get_residual_skew(p) * 180 / M_PI);
    CHECK(ok && sk_after <= s.skew_tolerance, "residual skew on the four-cable model %.4f deg above %.3g deg",
          sk_after * 180 / M_PI, s.skew_tolerance * 180 / M_PI);
    crane_cables_sim_free(cs);
    plan_free(p);
    return failures ? 1 : 0;
}

/* test_plan stacks CASE [--set ...]: the case's stacks after reading (a
 * [plan] block_file's grid merged into rectangles), one per line as
 * x_from,x_to,y_from,y_to,height (%.17g) on stdout, for
 * tests/plan_block_grid.sh to compare with an independent conversion */
static int print_stacks(const char *path, int nset, const char **sets)
{
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    printf("x_from,x_to,y_from,y_to,height\n");
    for (int i = 0; i < s.nstack; i++)
        printf("%.17g,%.17g,%.17g,%.17g,%.17g\n", s.stacks[i].x_from, s.stacks[i].x_to, s.stacks[i].y_from,
               s.stacks[i].y_to, s.stacks[i].height);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_plan move CASE D0 [KEY=VALUE...] | rigid CASE D0 [..] | answer CASE D0 FILE [..] |\n"
                        "       replan CASE D0 FILE [..] |\n"
                        "       jacobian CASE [..] | hessian CASE [..] | stack CASE [..] | trials CASE MAXJAC [..] |\n"
                        "       plainfirst CASE TAKEN(0|1) [..] |\n"
                        "       warm CASE | move3d CASE [..] | sym CASE D0 [..] |\n"
                        "       combined CASE [..] | cables CASE [..] | stacks CASE [..] | replan3d CASE [..]\n");
        return 2;
    }
    const char *mode = argv[1], *path = argv[2];
    int first = 3;
    double d0 = 0;
    const char *file = NULL;
    if (!strcmp(mode, "move") || !strcmp(mode, "rigid") || !strcmp(mode, "answer") || !strcmp(mode, "sym") ||
        !strcmp(mode, "replan") || !strcmp(mode, "trials") || !strcmp(mode, "plainfirst")) {
        if (argc < 4)
            return 2;
        d0 = atof(argv[3]);
        first = 4;
        if (!strcmp(mode, "answer") || !strcmp(mode, "replan")) {
            if (argc < 5)
                return 2;
            file = argv[4];
            first = 5;
        }
    }
    int nset = argc - first;
    const char **sets = (const char **)(argv + first);
    if (!strcmp(mode, "move"))
        return test_move(path, d0, nset, sets);
    if (!strcmp(mode, "rigid"))
        return test_rigid(path, d0, nset, sets);
    if (!strcmp(mode, "answer"))
        return test_answer(path, d0, file, nset, sets);
    if (!strcmp(mode, "replan"))
        return test_replan(path, d0, file, nset, sets);
    if (!strcmp(mode, "jacobian"))
        return test_jacobian(path, nset, sets);
    if (!strcmp(mode, "hessian"))
        return test_hessian(path, nset, sets);
    if (!strcmp(mode, "stack"))
        return test_stack(path, nset, sets);
    if (!strcmp(mode, "trials"))
        return test_trials(path, d0, nset, sets);
    if (!strcmp(mode, "warm"))
        return test_warm(path, nset, sets);
    if (!strcmp(mode, "plainfirst"))
        return test_plainfirst(path, (int)d0, nset, sets);
    if (!strcmp(mode, "move3d"))
        return test_move3d(path, nset, sets);
    if (!strcmp(mode, "sym"))
        return test_sym(path, d0, nset, sets);
    if (!strcmp(mode, "replan3d"))
        return test_replan3d(path, nset, sets);
    if (!strcmp(mode, "combined"))
        return test_combined(path, nset, sets);
    if (!strcmp(mode, "stacks"))
        return print_stacks(path, nset, sets);
    if (!strcmp(mode, "cables"))
        return test_cables(path, nset, sets);
    fprintf(stderr, "unknown mode %s\n", mode);
    return 2;
}
