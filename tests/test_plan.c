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
 *   test_plan stack CASE [--set ...]     a move over a stack: optimal, the
 *     spreader underside clears every stack at every output sample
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
    double hw = lc->s->spreader_half_width;
    for (int i = 0; i < lc->s->nstack; i++) {
        const plan_stack *k = &lc->s->stacks[i];
        if (smp->p_s[0] + hw > k->x_from && smp->p_s[0] - hw < k->x_to) {
            double c = smp->p_s[2] - k->height;
            if (c < lc->tmin_clear)
                lc->tmin_clear = c;
        }
    }
    lc->n++;
    return 0;
}

/* P2: independent re-flight of the controls from the start state */
static void refly(plan *p, double *sway, double *mis)
{
    const plan_spec *s = plan_get_spec(p);
    double tau;
    const double *acc;
    int N = plan_get_controls(p, &tau, &acc);
    crane_sim *sim = crane_sim_create(&s->params, 1e-11, 1e-13);
    double x[CRANE_NX], x1[CRANE_NX];
    memcpy(x, s->x0, sizeof x);
    for (int k = 0; k < N; k++) {
        if (crane_sim_propagate(sim, x, acc + (size_t)k * CRANE_NU, NULL, tau, 1, x1, NULL, NULL, NAN, NULL) !=
            CRANE_OK) {
            fprintf(stderr, "re-flight failed: %s\n", crane_sim_error(sim));
            *sway = *mis = INFINITY;
            crane_sim_free(sim);
            return;
        }
        memcpy(x, x1, sizeof x);
    }
    double w2 = s->params.g / x[CRANE_L], ps[3];
    double rx = x[CRANE_R_X], vx = x[CRANE_RATE(CRANE_R_X)], ry = x[CRANE_R_Y], vy = x[CRANE_RATE(CRANE_R_Y)];
    *sway = sqrt(rx * rx + ry * ry + (vx * vx + vy * vy) / w2);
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
    CHECK(lc.tmin_clear >= 0.0, "the spreader hits a stack: clearance %.4f m", lc.tmin_clear);
    CHECK(lc.worst <= 1e-9, "limit exceeded by %.3g: %s", lc.worst, lc.what);
    CHECK(plan_get_T(p) >= plan_get_T_rigid(p), "T < T_rigid");
    double sway, mis;
    refly(p, &sway, &mis);
    CHECK(sway < s.sway_tolerance && mis < 1e-3, "sway %.3g, misalignment %.3g", sway, mis);
    plan_free(p);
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
    plan_free(pa);
    plan_free(cold);
    plan_free(warm);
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

static int test_answer(const char *path, double d0, const char *file, int nset, const char **sets)
{
    double Ta = answer_T(file, d0);
    CHECK(isfinite(Ta) && Ta > 0, "no answer for D0 = %g m in %s", d0, file);
    if (!(isfinite(Ta) && Ta > 0))
        return 1;
    plan_spec s;
    if (load(path, nset, sets, &s))
        return 2;
    plan_spec_set_move(&s, s.target, d0, s.x0[CRANE_L], s.l1);
    plan *p = solve(&s);
    CHECK(p && plan_status(p) == PLAN_OPTIMAL, "plan not optimal: %s", p ? plan_error(p) : "no memory");
    if (!p || plan_status(p) != PLAN_OPTIMAL) {
        plan_free(p);
        return 1;
    }
    double T = plan_get_T(p), rel = T / Ta - 1.0;
    fprintf(stderr, "  D0 = %g m: T = %.9f s, answer %.9f s, T / T_ans - 1 = %+.3e (allowed [-1e-4, +2e-3])\n", d0, T,
            Ta, rel);
    CHECK(rel >= -1e-4, "T = %.9f s is below the time-optimal answer %.9f s by %.3e: impossible", T, Ta, -rel);
    CHECK(rel <= 2e-3, "T = %.9f s is %.3f %% above the time-optimal answer %.9f s (allowed 0.2 %%)", T, 100 * rel, Ta);
    plan_free(p);
    return failures ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_plan move CASE D0 [KEY=VALUE...] | rigid CASE D0 [..] | answer CASE D0 FILE [..] |\n"
                        "       jacobian CASE [..] | stack CASE [..] | warm CASE\n");
        return 2;
    }
    const char *mode = argv[1], *path = argv[2];
    int first = 3;
    double d0 = 0;
    const char *file = NULL;
    if (!strcmp(mode, "move") || !strcmp(mode, "rigid") || !strcmp(mode, "answer")) {
        if (argc < 4)
            return 2;
        d0 = atof(argv[3]);
        first = 4;
        if (!strcmp(mode, "answer")) {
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
    if (!strcmp(mode, "jacobian"))
        return test_jacobian(path, nset, sets);
    if (!strcmp(mode, "stack"))
        return test_stack(path, nset, sets);
    if (!strcmp(mode, "warm"))
        return test_warm(path, nset, sets);
    fprintf(stderr, "unknown mode %s\n", mode);
    return 2;
}
