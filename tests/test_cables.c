/* test_cables.c: the four-cable multibody reference model (model/cables.c)
 * against the MCM and against statics.
 *
 *   hang    hanging still (motors still, several l, vehicle turned, trolley
 *           off centre): each cable carries m g / 4 to 1e-6 relative at the
 *           start and after 20 s, the spreader moves < 1e-9 m, and hangs at
 *           z_T - l (1 + m g / (4 EA))
 *   energy  no damping, motors still, swinging, turning and tilting spreader:
 *           energy (kinetic, gravity, cable strain) drift < 1e-7 of the
 *           motion's energy at rtol 1e-10; the position error against an
 *           rtol 1e-12 run falls as rtol tightens, < 0.1 mm at rtol 1e-8
 *   swing   small swing (1 mm) at l = 4, 7.2, 10 m, no damping: period from
 *           up-crossings within 1% of the MCM's (exact hoist, by
 *           crane_sim_propagate), printed beside 2 pi sqrt(l/g)
 *   hoist   the rotational hoist emerges: a free 20 deg yaw lifts the
 *           spreader by the exact four-cable rise within the dynamic stretch
 *   yaw     small yaw (0.5 deg) at l = 4.2, 7.2, 10 m, no damping: period
 *           within 1% of the `exact` hoist MCM's; the `quadratic` model's
 *           period is printed beside it (it differs by several percent)
 *   extension  the quasi-static start of a swung and turned spreader: axial
 *           and tilt accelerations vanish, no cable slack, equal tensions
 *           for theta_s = 0; the tensions' spread (the geometrical
 *           extension with the tilt free) printed for the thesis's pose
 *   adams   the thesis's ADAMS-comparison runs (cases/adams1_*.ini,
 *           adams2_*.ini, section 6.2.2) in both models (MCM with the case's
 *           quadratic hoist and with the exact one); the largest spreader
 *           position difference against a bound built from the static cable
 *           stretch (see bound_adams)
 * Run: test_cables NAME [CASES_DIR]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"

#include "check.h"

static void base_params(crane_params *p, crane_hoist h)
{
    crane_params_default(p);
    p->hoist = h;
    p->z_T = 12.59;
    p->D_r = p->D_alpha = p->D_theta = 0.0;
}

/* ------------------------------------------------------------------ hang */
static void test_hang(void)
{
    const double ls[] = {4.0, 7.2, 10.0};
    for (int i = 0; i < 3; i++) {
        crane_params p;
        base_params(&p, CRANE_HOIST_EXACT);
        p.D_r = 0.1; /* damping must not matter at rest */
        p.cable_damping = i == 1 ? 0.05 : 0.0;
        double x0[CRANE_NX] = {0};
        x0[CRANE_X_V] = 3.0;
        x0[CRANE_Y_V] = -2.0;
        x0[CRANE_THETA_V] = (30.0 + 40.0 * i) * M_PI / 180.0;
        x0[CRANE_X_T] = 4.5 - 3.0 * i;
        x0[CRANE_L] = ls[i];
        double y0[CRANE_CABLES_NY], T0[4];
        CHECK(crane_cables_init(&p, x0, y0) == CRANE_OK, "init failed");
        crane_cables_tensions(&p, y0, T0);
        const double W = p.m_s * p.g / 4.0;
        const double z_exp = p.z_T - ls[i] * (1.0 + W / p.EA);
        crane_cables_sim *s = crane_cables_sim_create(&p, 1e-9, 1e-11);
        const int n = 20;
        double *ys = malloc((size_t)n * CRANE_CABLES_NY * sizeof *ys);
        const double u[CRANE_NU] = {0};
        crane_result rc = crane_cables_sim_propagate(s, y0, u, 20.0, n, ys);
        CHECK(rc == CRANE_OK, "hang: %s", crane_cables_sim_error(s));
        double worst0 = 0.0, worst = 0.0, move = 0.0;
        for (int k = 0; k < 4; k++) worst0 = fmax(worst0, fabs(T0[k] - W) / W);
        for (int j = 0; j < n && rc == CRANE_OK; j++) {
            double T[4];
            const double *y = ys + (size_t)j * CRANE_CABLES_NY;
            crane_cables_tensions(&p, y, T);
            for (int k = 0; k < 4; k++) worst = fmax(worst, fabs(T[k] - W) / W);
            for (int k = 0; k < 3; k++) move = fmax(move, fabs(y[CRANE_CABLES_P + k] - y0[CRANE_CABLES_P + k]));
        }
        double x[CRANE_NX];
        crane_cables_to_mcm(&p, y0, x, NULL);
        printf("hang l = %4.1f m, theta_v = %3.0f deg: m g/4 = %.3f N, T(0) rel. err %.2e, max over 20 s %.2e, "
               "spreader moved %.2e m, z_s - expected %.2e m, stretch %.3f mm, r = (%.1e, %.1e), theta_s %.1e\n",
               ls[i], x0[CRANE_THETA_V] * 180.0 / M_PI, W, worst0, worst, move, y0[CRANE_CABLES_P + 2] - z_exp,
               1e3 * ls[i] * W / p.EA, x[CRANE_R_X], x[CRANE_R_Y], x[CRANE_THETA_S]);
        CHECK(worst0 < 1e-6 && worst < 1e-6, "hang: tension off m g / 4 by %.3e (start %.3e)", worst, worst0);
        CHECK(move < 1e-9, "hang: the spreader moved %.3e m", move);
        CHECK(fabs(y0[CRANE_CABLES_P + 2] - z_exp) < 1e-12 * p.z_T * 10, "hang: z_s off by %.3e m",
              y0[CRANE_CABLES_P + 2] - z_exp);
        CHECK(fabs(x[CRANE_R_X]) < 1e-12 && fabs(x[CRANE_R_Y]) < 1e-12 && fabs(x[CRANE_THETA_S]) < 1e-12,
              "hang: not below the trolley");
        free(ys);
        crane_cables_sim_free(s);
    }
}

/* ---------------------------------------------------------------- energy */
/* No damping, motors still (vehicle turned, trolley off centre), a spreader
 * swinging, turning and tilting: kinetic + gravity + strain energy drifts by
 * < 1e-7 of the motion's energy over 30 s; and the error against an
 * rtol 1e-12 reference falls as rtol tightens (the cvsPendulum pattern). */
static void test_energy(void)
{
    crane_params p;
    base_params(&p, CRANE_HOIST_EXACT);
    double x0[CRANE_NX] = {0};
    x0[CRANE_X_V] = 2.0;
    x0[CRANE_THETA_V] = 0.4;
    x0[CRANE_X_T] = -3.0;
    x0[CRANE_L] = 6.0;
    x0[CRANE_R_X] = 0.5;
    x0[CRANE_R_Y] = -0.3;
    x0[CRANE_THETA_S] = 15.0 * M_PI / 180.0;
    x0[CRANE_RATE(CRANE_R_Y)] = 0.2;
    x0[CRANE_RATE(CRANE_THETA_S)] = 0.05;
    double y0[CRANE_CABLES_NY];
    CHECK(crane_cables_init(&p, x0, y0) == CRANE_OK, "init");
    y0[CRANE_CABLES_W + 0] = 0.01; /* tilt modes too */
    y0[CRANE_CABLES_W + 1] = -0.005;
    double yr[CRANE_CABLES_NY];
    crane_cables_init(&p, (double[CRANE_NX]){2.0, 0.0, 0.4, -3.0, 6.0}, yr);
    const double E0 = crane_cables_energy(&p, y0), Erest = crane_cables_energy(&p, yr);
    const int n = 300;
    const double tend = 30.0, u[CRANE_NU] = {0};
    const double rtols[] = {1e-6, 1e-8, 1e-10, 1e-12};
    double *ys[4];
    for (int k = 0; k < 4; k++) {
        ys[k] = malloc((size_t)n * CRANE_CABLES_NY * sizeof(double));
        crane_cables_sim *s = crane_cables_sim_create(&p, rtols[k], rtols[k] * 1e-2);
        CHECK(crane_cables_sim_propagate(s, y0, u, tend, n, ys[k]) == CRANE_OK, "energy: %s",
              crane_cables_sim_error(s));
        double worst = 0.0;
        for (int j = 0; j < n; j++)
            worst = fmax(worst, fabs(crane_cables_energy(&p, ys[k] + (size_t)j * CRANE_CABLES_NY) - E0));
        printf("energy rtol %.0e: %ld BDF steps, drift %.2e J of the motion's %.3f J (%.1e)\n", rtols[k],
               crane_cables_sim_nsteps(s), worst, E0 - Erest, worst / (E0 - Erest));
        if (k == 2) CHECK(worst < 1e-7 * (E0 - Erest), "energy: drift %.3e J at rtol 1e-10", worst);
        crane_cables_sim_free(s);
    }
    double err[3];
    for (int k = 0; k < 3; k++) {
        err[k] = 0.0;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < 3; i++)
                err[k] = fmax(err[k], fabs(ys[k][(size_t)j * CRANE_CABLES_NY + CRANE_CABLES_P + i] -
                                           ys[3][(size_t)j * CRANE_CABLES_NY + CRANE_CABLES_P + i]));
        printf("converge rtol %.0e: max |p_s - p_s(rtol 1e-12)| = %.2e m\n", rtols[k], err[k]);
    }
    CHECK(err[0] > err[1] && err[1] > err[2], "converge: the error does not fall as rtol tightens");
    CHECK(err[1] < 1e-6, "converge: error %.3e m at rtol 1e-8 (the cases' default)", err[1]);
    for (int k = 0; k < 4; k++) free(ys[k]);
}

/* --------------------------------------------------------------- periods */
/* zero up-crossing times of a sampled signal (v - mean), linearly interpolated */
static double period_of(const double *v, int n, double dt)
{
    double mean = 0.0;
    for (int i = 0; i < n; i++) mean += v[i];
    mean /= n;
    double tc[256];
    int nc = 0;
    for (int i = 1; i < n && nc < 256; i++) {
        double a = v[i - 1] - mean, b = v[i] - mean;
        if (a < 0.0 && b >= 0.0) tc[nc++] = dt * (i - 1 + a / (a - b));
    }
    return nc >= 2 ? (tc[nc - 1] - tc[0]) / (nc - 1) : NAN;
}

/* period of MCM coordinate `coord` from x0 (motors still) */
static double mcm_period(const crane_params *p, const double *x0, int coord, double tend, int nsamp)
{
    crane_sim *s = crane_sim_create(p, 1e-11, 1e-14);
    double *xs = malloc((size_t)nsamp * CRANE_NX * sizeof *xs);
    double *v = malloc((size_t)(nsamp + 1) * sizeof *v);
    const double u[CRANE_NU] = {0};
    double T = NAN;
    if (crane_sim_propagate(s, x0, u, NULL, tend, nsamp, xs, NULL, NULL, NAN, NULL) == CRANE_OK) {
        v[0] = x0[coord];
        for (int j = 0; j < nsamp; j++) v[j + 1] = xs[(size_t)j * CRANE_NX + coord];
        T = period_of(v, nsamp + 1, tend / nsamp);
    } else
        printf("MCM: %s\n", crane_sim_error(s));
    free(xs);
    free(v);
    crane_sim_free(s);
    return T;
}

/* period of the multibody model's MCM-like coordinate `coord` */
static double cables_period(const crane_params *p, const double *x0, int coord, double tend, int nsamp,
                            long *nsteps)
{
    double y0[CRANE_CABLES_NY];
    if (crane_cables_init(p, x0, y0)) return NAN;
    crane_cables_sim *s = crane_cables_sim_create(p, 1e-10, 1e-12);
    double *ys = malloc((size_t)nsamp * CRANE_CABLES_NY * sizeof *ys);
    double *v = malloc((size_t)(nsamp + 1) * sizeof *v);
    const double u[CRANE_NU] = {0};
    double T = NAN, x[CRANE_NX];
    if (crane_cables_sim_propagate(s, y0, u, tend, nsamp, ys) == CRANE_OK) {
        crane_cables_to_mcm(p, y0, x, NULL);
        v[0] = x[coord];
        for (int j = 0; j < nsamp; j++) {
            crane_cables_to_mcm(p, ys + (size_t)j * CRANE_CABLES_NY, x, NULL);
            v[j + 1] = x[coord];
        }
        T = period_of(v, nsamp + 1, tend / nsamp);
    } else
        printf("cables: %s\n", crane_cables_sim_error(s));
    *nsteps = crane_cables_sim_nsteps(s);
    free(ys);
    free(v);
    crane_cables_sim_free(s);
    return T;
}

static void test_swing(void)
{
    const double ls[] = {4.0, 7.2, 10.0};
    for (int i = 0; i < 3; i++) {
        crane_params p;
        base_params(&p, CRANE_HOIST_EXACT);
        double x0[CRANE_NX] = {0};
        x0[CRANE_L] = ls[i];
        x0[CRANE_R_X] = -1e-3;
        double T0 = 2.0 * M_PI * sqrt(ls[i] / p.g);
        long nst = 0;
        double Tm = mcm_period(&p, x0, CRANE_R_X, 10.5 * T0, 21000);
        double Tc = cables_period(&p, x0, CRANE_R_X, 10.5 * T0, 21000, &nst);
        /* the pendulum is longer by the static stretch: the MCM at that length */
        double xs0[CRANE_NX];
        memcpy(xs0, x0, sizeof xs0);
        xs0[CRANE_L] = ls[i] * (1.0 + p.m_s * p.g / (4.0 * p.EA));
        double Ts = mcm_period(&p, xs0, CRANE_R_X, 10.5 * T0, 21000);
        double rel = fabs(Tc - Tm) / Tm, rels = fabs(Tc - Ts) / Ts;
        printf("swing l = %4.1f m: cables %.6f s, MCM exact %.6f s, rel. diff %.2e; 2 pi sqrt(l/g) %.6f s; "
               "MCM at the stretched length %.6f s, rel. diff %.1e (%ld BDF steps)\n",
               ls[i], Tc, Tm, rel, T0, Ts, rels, nst);
        CHECK(rel < 1e-2, "swing period differs by %.3e", rel);
        CHECK(rels < 1e-6, "swing period %.6f s vs the MCM at the stretched length %.6f s", Tc, Ts);
    }
}

static void test_yaw(void)
{
    const double ls[] = {4.2, 7.2, 10.0};
    for (int i = 0; i < 3; i++) {
        crane_params p, pq;
        base_params(&p, CRANE_HOIST_EXACT);
        base_params(&pq, CRANE_HOIST_QUADRATIC);
        const double l = ls[i], R = crane_params_R(&p);
        double x0[CRANE_NX] = {0};
        x0[CRANE_L] = l;
        x0[CRANE_THETA_S] = -0.5 * M_PI / 180.0;
        double T0 = 2.0 * M_PI * sqrt(p.I_s * l / (p.m_s * p.g * R * R));
        long nst = 0;
        double Te = mcm_period(&p, x0, CRANE_THETA_S, 8.5 * T0, 17000);
        double Tq = mcm_period(&pq, x0, CRANE_THETA_S, 8.5 * T0, 17000);
        double Tc = cables_period(&p, x0, CRANE_THETA_S, 8.5 * T0, 17000, &nst);
        double xs0[CRANE_NX];
        memcpy(xs0, x0, sizeof xs0);
        xs0[CRANE_L] = l * (1.0 + p.m_s * p.g / (4.0 * p.EA));
        double Ts = mcm_period(&p, xs0, CRANE_THETA_S, 8.5 * T0, 17000);
        double rel = fabs(Tc - Te) / Te, rels = fabs(Tc - Ts) / Ts;
        printf("yaw l = %4.1f m: cables %.5f s, MCM exact %.5f s (rel. diff %.2e), MCM quadratic %.5f s "
               "(%+.1f%% from the cables); MCM exact at the stretched length: rel. diff %.1e (%ld BDF steps)\n",
               l, Tc, Te, rel, Tq, 100.0 * (Tq - Tc) / Tc, rels, nst);
        CHECK(rel < 1e-2, "yaw period differs from the exact hoist model by %.3e", rel);
        CHECK(rels < 1e-6, "yaw period differs from the exact hoist model at the stretched length by %.3e", rels);
        CHECK(fabs(Tq - Tc) / Tc > 0.03, "the quadratic hoist's yaw period was expected to differ by > 3%%");
    }
}

/* ----------------------------------------------------------------- hoist */
/* The rotational hoist emerges: a free 20 deg yaw oscillation at r = 0 lifts
 * the spreader by the exact four-parallel-cable rise q(L, theta_s) = L -
 * sqrt(L^2 - 4 R^2 sin^2(theta_s/2)) with L the statically stretched length,
 * to within the dynamic stretch; the quadratic formula is visibly off. */
static void test_hoist(void)
{
    crane_params p;
    base_params(&p, CRANE_HOIST_EXACT);
    const double l = 7.2, R = crane_params_R(&p), L = l * (1.0 + p.m_s * p.g / (4.0 * p.EA));
    const double W = p.m_s * p.g / 4.0;
    double x0[CRANE_NX] = {0};
    x0[CRANE_L] = l;
    x0[CRANE_THETA_S] = 20.0 * M_PI / 180.0;
    double y0[CRANE_CABLES_NY];
    CHECK(crane_cables_init(&p, x0, y0) == CRANE_OK, "init");
    const int n = 2000;
    const double tend = 6.0; /* more than a yaw period */
    double *ys = malloc((size_t)n * CRANE_CABLES_NY * sizeof *ys);
    crane_cables_sim *s = crane_cables_sim_create(&p, 1e-10, 1e-12);
    const double u[CRANE_NU] = {0};
    CHECK(crane_cables_sim_propagate(s, y0, u, tend, n, ys) == CRANE_OK, "hoist: %s", crane_cables_sim_error(s));
    double err_e = 0.0, err_q = 0.0, qmax = 0.0, dyn = 0.0, rmax = 0.0, thmin = 1.0;
    for (int j = 0; j < n; j++) {
        const double *y = ys + (size_t)j * CRANE_CABLES_NY;
        double x[CRANE_NX], ps[3], T[4];
        crane_cables_to_mcm(&p, y, x, ps);
        crane_cables_tensions(&p, y, T);
        double th = x[CRANE_THETA_S], sn = sin(0.5 * th);
        double rise = ps[2] - (p.z_T - L);
        double qe = L - sqrt(L * L - 4.0 * R * R * sn * sn);
        double kq = 2.0 * th / M_PI, qq = (L - sqrt(L * L - 2.0 * R * R)) * kq * kq;
        err_e = fmax(err_e, fabs(rise - qe));
        err_q = fmax(err_q, fabs(rise - qq));
        qmax = fmax(qmax, qe);
        for (int k = 0; k < 4; k++) dyn = fmax(dyn, fabs(T[k] - W) * l / p.EA);
        rmax = fmax(rmax, hypot(x[CRANE_R_X], x[CRANE_R_Y]));
        thmin = fmin(thmin, th);
    }
    printf("hoist: 20 deg yaw at l = 7.2 m (theta_s down to %.2f deg): rise up to %.2f mm; |rise - exact q| <= %.3f mm, "
           "|rise - quadratic q| <= %.3f mm; dynamic stretch <= %.3f mm; centre stays within %.1e m of the axis\n",
           thmin * 180.0 / M_PI, 1e3 * qmax, 1e3 * err_e, 1e3 * err_q, 1e3 * dyn, rmax);
    /* the rise differs from the rigid-cable value only by how much the
     * cables stretch beyond the static stretch, times d/h (a cable inclined
     * from the vertical moves its end vertically by more than its change of
     * length): d/h <= L / sqrt(L^2 - 4 R^2 sin^2(10 deg)) = 1.008 here */
    const double sn10 = sin(10.0 * M_PI / 180.0), incl = L / sqrt(L * L - 4.0 * R * R * sn10 * sn10);
    CHECK(err_e <= 1.02 * incl * dyn + 1e-6, "hoist: rise off the exact hoist by %.3e m (dynamic stretch %.3e m)",
          err_e, dyn);
    CHECK(err_q > 0.05 * qmax, "hoist: the quadratic hoist was expected to be off by > 5%% of the rise");
    CHECK(thmin < -19.0 * M_PI / 180.0, "hoist: the yaw did not swing through");
    CHECK(rmax < 1e-8, "hoist: the centre left the axis by %.3e m", rmax);
    free(ys);
    crane_cables_sim_free(s);
}

/* ------------------------------------------------------------- extension */
/* The quasi-static start of a swung and turned spreader (crane_cables_init):
 * height and tilt balance the cables, so the fast axial and tilt modes start
 * at rest (their accelerations vanish); the tensions then differ from cable
 * to cable: the geometrical extension of ch. 4, here with the tilt free. The
 * thesis's worked example pose (r = 3 m, alpha = 45 deg, l = 10 m,
 * theta_s = -23 deg: an averaged extension of 3.4 mm, 11.05 kN by method
 * [b], centre and shape kept level) is printed beside the poses alpha = 0
 * and theta_s = 0, for which the thesis finds no extension. */
static void test_extension(void)
{
    const double poses[][4] = {{3.0, 45.0, 10.0, -23.0}, {3.0, 0.0, 10.0, -23.0}, {3.0, 45.0, 10.0, 0.0},
                               {1.0, 45.0, 7.2, -10.0}};
    for (int k = 0; k < 4; k++) {
        crane_params p;
        base_params(&p, CRANE_HOIST_EXACT);
        const double r = poses[k][0], al = poses[k][1] * M_PI / 180.0, l = poses[k][2];
        double x0[CRANE_NX] = {0};
        x0[CRANE_L] = l;
        x0[CRANE_R_X] = r * cos(al);
        x0[CRANE_R_Y] = r * sin(al);
        x0[CRANE_THETA_S] = poses[k][3] * M_PI / 180.0;
        double y[CRANE_CABLES_NY], yd[CRANE_CABLES_NY], T[4];
        crane_result rc = crane_cables_init(&p, x0, y);
        CHECK(rc == CRANE_OK, "extension: no quasi-static start");
        if (rc) continue;
        const double u[CRANE_NU] = {0};
        crane_cables_rhs(&p, y, u, yd, T);
        /* acceleration along the line to the trolley */
        const double *ps = y + CRANE_CABLES_P;
        double e[3] = {-ps[0], -ps[1], p.z_T - ps[2]}; /* the trolley is at (0, 0, z_T) */
        double ne = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), a_ax = 0.0;
        for (int i = 0; i < 3; i++) a_ax += yd[CRANE_CABLES_V + i] * e[i] / ne;
        double Tlo = INFINITY, Thi = 0.0, mean = 0.0;
        for (int j = 0; j < 4; j++) {
            Tlo = fmin(Tlo, T[j]);
            Thi = fmax(Thi, T[j]);
            mean += 0.25 * T[j];
        }
        double dev = 0.0;
        for (int j = 0; j < 4; j++) dev = fmax(dev, fabs(T[j] - mean));
        const double tilt = 2.0 * hypot(y[CRANE_CABLES_Q + 1], y[CRANE_CABLES_Q + 2]);
        printf("extension r = %.1f m, alpha = %2.0f deg, l = %4.1f m, theta_s = %+4.0f deg: tensions %.0f %.0f %.0f "
               "%.0f N, largest deviation from their mean %.0f N (%.3f mm of stretch); tilt %.2f deg; axial and "
               "tilt accelerations %.1e m/s^2, %.1e %.1e rad/s^2\n",
               r, poses[k][1], l, poses[k][3], T[0], T[1], T[2], T[3], dev, 1e3 * dev * l / p.EA,
               tilt * 180.0 / M_PI, a_ax, yd[CRANE_CABLES_W], yd[CRANE_CABLES_W + 1]);
        CHECK(fabs(a_ax) < 1e-8 && fabs(yd[CRANE_CABLES_W]) < 1e-8 && fabs(yd[CRANE_CABLES_W + 1]) < 1e-8,
              "extension: the start is not quasi-static");
        CHECK(Tlo > 0.0, "extension: a cable is slack at the start");
        if (poses[k][3] == 0.0) CHECK(dev < 1e-6 * mean, "extension: theta_s = 0 must load the cables equally");
    }
}

/* ------------------------------------------------------------------ adams */
typedef struct traj {
    double *ps; /* 3 per sample */
    double *T;  /* 4 per sample (cables only) */
    double *rs; /* swing radius per sample */
    int n, cap;
} traj;

static int keep_mcm(void *user, const crane_sample *smp)
{
    traj *t = user;
    if (t->n >= t->cap) return 1;
    memcpy(t->ps + 3 * t->n, smp->p_s, 3 * sizeof(double));
    t->rs[t->n] = hypot(smp->x[CRANE_R_X], smp->x[CRANE_R_Y]);
    t->n++;
    return 0;
}

static int keep_cables(void *user, const crane_cables_sample *smp)
{
    traj *t = user;
    if (t->n >= t->cap) return 1;
    memcpy(t->ps + 3 * t->n, smp->s.p_s, 3 * sizeof(double));
    memcpy(t->T + 4 * t->n, smp->T, 4 * sizeof(double));
    t->rs[t->n] = hypot(smp->s.x[CRANE_R_X], smp->s.x[CRANE_R_Y]);
    t->n++;
    return 0;
}

static crane_case *load(const char *path, const char *s1, const char *s2, const char *s3)
{
    const char *sets[3];
    int n = 0;
    if (s1) sets[n++] = s1;
    if (s2) sets[n++] = s2;
    if (s3) sets[n++] = s3;
    crane_case *c = crane_case_load(path, n, sets);
    if (!c || crane_case_status(c)) {
        printf("FAIL loading %s: %s\n", path, c ? crane_case_error(c) : "out of memory");
        exit(1);
    }
    return c;
}

static void alloc_traj(traj *t, int cap)
{
    t->cap = cap;
    t->n = 0;
    t->ps = malloc((size_t)cap * 3 * sizeof(double));
    t->T = malloc((size_t)cap * 4 * sizeof(double));
    t->rs = malloc((size_t)cap * sizeof(double));
}

static void free_traj(traj *t)
{
    free(t->ps);
    free(t->T);
    free(t->rs);
}

/* largest difference of spreader positions: 3D, horizontal, vertical */
static void diff(const traj *a, const traj *b, double *d3, double *dh, double *dz)
{
    *d3 = *dh = *dz = 0.0;
    for (int i = 0; i < a->n && i < b->n; i++) {
        double ex = a->ps[3 * i] - b->ps[3 * i], ey = a->ps[3 * i + 1] - b->ps[3 * i + 1],
               ez = a->ps[3 * i + 2] - b->ps[3 * i + 2];
        *d3 = fmax(*d3, sqrt(ex * ex + ey * ey + ez * ez));
        *dh = fmax(*dh, hypot(ex, ey));
        *dz = fmax(*dz, fabs(ez));
    }
}

static void test_adams(const char *dir)
{
    const char *names[] = {"adams1_trolley_gantry.ini", "adams2_trolley_rotation.ini"};
    for (int k = 0; k < 2; k++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, names[k]);
        crane_case *cc = load(path, "crane.model=cables", NULL, NULL);
        const crane_params *p = crane_case_params(cc);
        const double l = crane_case_initial(cc)[CRANE_L], t_end = crane_case_sim(cc)->t_end;
        const double delta = p->m_s * p->g * l / (4.0 * p->EA); /* static stretch */
        const int cap = (int)(t_end / crane_case_sim(cc)->dt_out) + 8;
        traj tc, tq, te, ts;
        alloc_traj(&tc, cap);
        alloc_traj(&tq, cap);
        alloc_traj(&te, cap);
        alloc_traj(&ts, cap);
        char err[1024];
        crane_cables_stats st;
        crane_result rc = crane_cables_simulate_case(cc, keep_cables, &tc, err, sizeof err, &st);
        const long nst = st.nsteps;
        CHECK(rc == CRANE_OK, "%s cables: %s", names[k], err);
        crane_case *cq = load(path, "crane.hoist_model=quadratic", NULL, NULL);
        rc = crane_simulate_case(cq, keep_mcm, &tq, err, sizeof err);
        CHECK(rc == CRANE_OK, "%s MCM: %s", names[k], err);
        crane_case *ce = load(path, "crane.hoist_model=exact", NULL, NULL);
        rc = crane_simulate_case(ce, keep_mcm, &te, err, sizeof err);
        CHECK(rc == CRANE_OK, "%s MCM exact: %s", names[k], err);
        /* the MCM with the cables' stretched length: what is left is the
         * dynamic stretch, the geometrical extension and the hoist model */
        char lset[64];
        snprintf(lset, sizeof lset, "initial.l=%.17g", l + delta);
        crane_case *cs = load(path, "crane.hoist_model=exact", lset, NULL);
        rc = crane_simulate_case(cs, keep_mcm, &ts, err, sizeof err);
        CHECK(rc == CRANE_OK, "%s MCM exact stretched: %s", names[k], err);
        CHECK(tc.n == tq.n && tc.n == te.n && tc.n == ts.n, "sample counts differ");
        double d3q, dhq, dzq, d3e, dhe, dze, d3s, dhs, dzs;
        diff(&tc, &tq, &d3q, &dhq, &dzq);
        diff(&tc, &te, &d3e, &dhe, &dze);
        diff(&tc, &ts, &d3s, &dhs, &dzs);
        const double W = p->m_s * p->g / 4.0;
        double rmax = 0.0, Tmin = INFINITY, Tmax = 0.0, spread = 0.0, dyn = 0.0;
        for (int i = 0; i < tc.n; i++) {
            rmax = fmax(rmax, tc.rs[i]);
            double lo = INFINITY, hi = 0.0;
            for (int j = 0; j < 4; j++) {
                double Tj = tc.T[4 * i + j];
                lo = fmin(lo, Tj);
                hi = fmax(hi, Tj);
                dyn = fmax(dyn, fabs(Tj - W) * l / p->EA);
            }
            Tmin = fmin(Tmin, lo);
            Tmax = fmax(Tmax, hi);
            spread = fmax(spread, hi - lo);
        }
        /* Bound (the sources of the difference, each bounded from the run):
         * - static stretch delta = m g l / (4 EA): the cables hang lower by
         *   delta (vertical), and the pendulum is longer by delta, so for the
         *   same swing angle the spreader is farther out by delta r/l
         *   (horizontal);
         * - the longer pendulum swings slower by delta/(2l) in frequency: a
         *   phase lag growing to phi = 2 pi (t_end / T_swing) delta / (2l),
         *   which moves the spreader by at most r_max phi horizontally and
         *   r_max (r_max phi)/l vertically (the pendulum's height r^2/(2l));
         * - the dynamic stretch (tension changes, max |T - m g/4| l / EA),
         *   the geometrical extension and the hoist-model difference: an
         *   allowance of the dynamic stretch plus 0.5 mm (theta_s stays
         *   within a few degrees, where both are far below 1 mm). */
        const double Tsw = 2.0 * M_PI * sqrt(l / p->g);
        const double phi = 2.0 * M_PI * (t_end / Tsw) * delta / (2.0 * l);
        const double allow = dyn + 5e-4;
        const double bound_h = delta * rmax / l + rmax * phi + allow;
        const double bound_z = delta + rmax * rmax * phi / l + allow;
        const double bound = hypot(bound_h, bound_z);
        printf("%s: %d samples, %ld BDF steps; static stretch %.2f mm, dynamic stretch <= %.3f mm; tensions "
               "%.0f .. %.0f N (m g/4 = %.0f N), largest spread among the four at one time %.1f N; largest swing "
               "%.3f m\n",
               names[k], tc.n, nst, 1e3 * delta, 1e3 * dyn, Tmin, Tmax, W, spread, rmax);
        printf("  |p_s(cables) - p_s(MCM quadratic)| <= %.2f mm (horizontal %.2f, vertical %.2f)\n", 1e3 * d3q,
               1e3 * dhq, 1e3 * dzq);
        printf("  |p_s(cables) - p_s(MCM exact)|     <= %.2f mm (horizontal %.2f, vertical %.2f)\n", 1e3 * d3e,
               1e3 * dhe, 1e3 * dze);
        printf("  bound %.2f mm (horizontal %.2f, vertical %.2f)\n", 1e3 * bound, 1e3 * bound_h, 1e3 * bound_z);
        printf("  MCM exact at l + delta (static stretch removed): %.3f mm (horizontal %.3f, vertical %.3f), "
               "bound 3 x dynamic stretch %.3f mm\n",
               1e3 * d3s, 1e3 * dhs, 1e3 * dzs, 3e3 * dyn);
        CHECK(d3q < bound && d3e < bound, "%s: difference %.3e / %.3e m above the bound %.3e m", names[k], d3q, d3e,
              bound);
        CHECK(dhq < bound_h && dhe < bound_h, "%s: horizontal difference above %.3e m", names[k], bound_h);
        CHECK(dzq < bound_z && dze < bound_z, "%s: vertical difference above %.3e m", names[k], bound_z);
        CHECK(dzq > 0.9 * delta, "%s: the cables should hang lower by about the static stretch", names[k]);
        CHECK(d3s < 3.0 * dyn, "%s: with the static stretch removed the difference %.3e m should be within "
              "3 x the dynamic stretch", names[k], d3s);
        CHECK(Tmin > 0.0, "%s: a cable went slack", names[k]);
        free_traj(&tc);
        free_traj(&tq);
        free_traj(&te);
        free_traj(&ts);
        crane_case_free(cc);
        crane_case_free(cq);
        crane_case_free(ce);
        crane_case_free(cs);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_cables hang|energy|swing|yaw|hoist|extension|adams [CASES_DIR]\n");
        return 2;
    }
    const char *t = argv[1];
    if (!strcmp(t, "hang")) test_hang();
    else if (!strcmp(t, "energy")) test_energy();
    else if (!strcmp(t, "swing")) test_swing();
    else if (!strcmp(t, "yaw")) test_yaw();
    else if (!strcmp(t, "hoist")) test_hoist();
    else if (!strcmp(t, "extension")) test_extension();
    else if (!strcmp(t, "adams")) test_adams(argc > 2 ? argv[2] : "cases");
    else {
        fprintf(stderr, "unknown test %s\n", t);
        return 2;
    }
    if (failures) printf("%d failure(s)\n", failures);
    else printf("ok\n");
    return failures ? 1 : 0;
}
