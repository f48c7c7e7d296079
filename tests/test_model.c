/* test_model.c: the crane model against invariants and independent
 * formulations (the cvsPendulum_dns pattern of SUNDIALS).
 *
 *   energy     zero damping, motors still, swinging and turning spreader:
 *              T + U drifts by < 1e-8 of the swing energy over 100 s
 *   swing      small swing at l = 4, 7, 10 m: period within 0.1% of 2 pi sqrt(l/g)
 *   rotation   small rotation: period within 0.5% of the linearised value,
 *              sqrt(I / (2 m g k)) 2 pi with q ~ k theta^2, for each hoist model
 *   polar      Cartesian model against the independently derived polar
 *              (thesis-form) equations, r(0) = 0.1 m, a 3D run with every
 *              motion: spreader positions within 1e-6 m
 *   jacobian   the exact RHS Jacobians against central differences
 *   sens       CVODES sensitivities of a whole three-segment profile (initial
 *              state, accelerations, durations) and of a piecewise-linear
 *              segment against central finite differences of whole
 *              simulations: 1e-5 relative
 *   converge   the error against a 1e-12 reference falls as rtol tightens
 *   adjoint    crane_rk4_adjoint's gradient of a sample-dependent weighted sum
 *              against the same from crane_rk4_propagate's forward
 *              sensitivities (60 planar segments): 1e-12 relative, the
 *              samples bit for bit
 * Run: test_model NAME
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "crane.h"
#include "polar_eom_gen.h"

#include "check.h"

static void base_params(crane_params *p, crane_hoist h, int damped)
{
    crane_params_default(p);
    p->hoist = h;
    p->z_T = 12.59;
    if (!damped) p->D_r = p->D_alpha = p->D_theta = 0.0;
}

static const char *hname(crane_hoist h)
{
    return h == CRANE_HOIST_NONE ? "none" : h == CRANE_HOIST_QUADRATIC ? "quadratic" : "exact";
}

/* ---------------------------------------------------------------- energy */
static void test_energy(void)
{
    const crane_hoist hs[] = {CRANE_HOIST_NONE, CRANE_HOIST_QUADRATIC, CRANE_HOIST_EXACT};
    for (int k = 0; k < 3; k++) {
        crane_params p;
        base_params(&p, hs[k], 0);
        double x[CRANE_NX] = {0};
        x[CRANE_X_V] = 3.0;
        x[CRANE_X_T] = 1.0;
        x[CRANE_L] = 8.0;
        x[CRANE_R_X] = 0.6;
        x[CRANE_R_Y] = -0.3;
        x[CRANE_RATE(CRANE_R_X)] = 0.05;
        x[CRANE_RATE(CRANE_R_Y)] = 0.4;
        if (hs[k] != CRANE_HOIST_NONE) {
            x[CRANE_THETA_S] = 20.0 * M_PI / 180.0;
            x[CRANE_RATE(CRANE_THETA_S)] = 0.05;
        }
        double E0, ps[3];
        crane_spreader(&p, x, ps, NULL, &E0);
        double Erest = p.m_s * p.g * (p.z_T - x[CRANE_L]); /* hanging still, turned back */
        double Eswing = E0 - Erest;
        crane_sim *s = crane_sim_create(&p, 1e-12, 1e-13);
        const double u[CRANE_NU] = {0};
        double xs[100 * CRANE_NX];
        crane_result rc = crane_sim_propagate(s, x, u, NULL, 100.0, 100, xs, NULL, NULL, NAN, NULL);
        CHECK(rc == CRANE_OK, "energy %s: propagate failed: %s", hname(hs[k]), crane_sim_error(s));
        double worst = 0.0;
        for (int j = 0; j < 100 && rc == CRANE_OK; j++) {
            double E;
            crane_spreader(&p, xs + j * CRANE_NX, NULL, NULL, &E);
            double d = fabs(E - E0) / Eswing;
            if (d > worst) worst = d;
        }
        printf("energy %-9s swing energy %.4g J, largest drift over 100 s %.3e of it (%ld steps)\n",
               hname(hs[k]), Eswing, worst, crane_sim_nsteps(s));
        CHECK(worst < 1e-8, "energy %s: drift %.3e >= 1e-8", hname(hs[k]), worst);
        crane_sim_free(s);
    }
}

/* zero up-crossing times of a sampled signal, linearly interpolated */
static int crossings(const double *v, int n, double dt, double *tc, int maxc)
{
    int nc = 0;
    for (int i = 1; i < n && nc < maxc; i++)
        if (v[i - 1] < 0.0 && v[i] >= 0.0) tc[nc++] = dt * (i - 1 + v[i - 1] / (v[i - 1] - v[i]));
    return nc;
}

/* integrate and return the period of coordinate `coord` from its up-crossings;
 * a quadratic fit through three samples around each crossing would do
 * better, so sample finely instead (dt = period/2000). */
static double measure_period(const crane_params *p, double *x, int coord, double tend, int nsamp)
{
    crane_sim *s = crane_sim_create(p, 1e-11, 1e-14);
    double *xs = malloc((size_t)nsamp * CRANE_NX * sizeof *xs);
    double *v = malloc((size_t)(nsamp + 1) * sizeof *v);
    const double u[CRANE_NU] = {0};
    crane_result rc = crane_sim_propagate(s, x, u, NULL, tend, nsamp, xs, NULL, NULL, NAN, NULL);
    double period = NAN;
    if (rc == CRANE_OK) {
        v[0] = x[coord];
        for (int j = 0; j < nsamp; j++) v[j + 1] = xs[j * CRANE_NX + coord];
        double tc[64];
        int nc = crossings(v, nsamp + 1, tend / nsamp, tc, 64);
        if (nc >= 2) period = (tc[nc - 1] - tc[0]) / (nc - 1);
    }
    free(xs);
    free(v);
    crane_sim_free(s);
    return period;
}

static void test_swing(void)
{
    const double ls[] = {4.0, 7.0, 10.0};
    const crane_hoist hs[] = {CRANE_HOIST_NONE, CRANE_HOIST_QUADRATIC, CRANE_HOIST_EXACT};
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++) {
            crane_params p;
            base_params(&p, hs[k], 0);
            double x[CRANE_NX] = {0};
            x[CRANE_L] = ls[i];
            x[CRANE_R_X] = -1e-3; /* 1 mm: amplitude error ~ (r/l)^2/16 */
            double T0 = 2.0 * M_PI * sqrt(ls[i] / p.g);
            double T = measure_period(&p, x, CRANE_R_X, 10.5 * T0, 21000);
            double rel = fabs(T - T0) / T0;
            printf("swing %-9s l = %4.1f m: period %.6f s, 2 pi sqrt(l/g) = %.6f s, rel. diff %.2e\n", hname(hs[k]),
                   ls[i], T, T0, rel);
            CHECK(rel < 1e-3, "swing period off by %.3e", rel);
        }
}

static void test_rotation(void)
{
    const double ls[] = {4.0, 7.0, 10.0};
    const crane_hoist hs[] = {CRANE_HOIST_QUADRATIC, CRANE_HOIST_EXACT};
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < 3; i++) {
            crane_params p;
            base_params(&p, hs[k], 0);
            double R = crane_params_R(&p), l = ls[i];
            /* q ~ k theta^2 */
            double kq = hs[k] == CRANE_HOIST_EXACT ? R * R / (2.0 * l)
                                                   : 4.0 / (M_PI * M_PI) * (l - sqrt(l * l - 2.0 * R * R));
            double T0 = 2.0 * M_PI * sqrt(p.I_s / (2.0 * p.m_s * p.g * kq));
            double x[CRANE_NX] = {0};
            x[CRANE_L] = l;
            x[CRANE_THETA_S] = -0.5 * M_PI / 180.0;
            double T = measure_period(&p, x, CRANE_THETA_S, 8.5 * T0, 17000);
            double rel = fabs(T - T0) / T0;
            printf("rotation %-9s l = %4.1f m: period %.5f s, linearised %.5f s, rel. diff %.2e\n", hname(hs[k]), l, T,
                   T0, rel);
            CHECK(rel < 5e-3, "rotation period off by %.3e", rel);
        }
}

/* ---------------------------------------------------------------- polar */
typedef struct polar_ud {
    polar_par par;
    int exact;
    const double *u;
} polar_ud;

static int polar_rhs(sunrealtype t, N_Vector y, N_Vector yd, void *data)
{
    (void)t;
    polar_ud *d = data;
    const double *x = N_VGetArrayPointer(y);
    double *f = N_VGetArrayPointer(yd);
    double M[9], b[3];
    if (d->exact) polar_gen_exact_mb(&d->par, x, d->u, M, b);
    else polar_gen_quad_mb(&d->par, x, d->u, M, b);
    /* Gaussian elimination with partial pivoting, 3 x 3 */
    double A[3][4];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) A[i][j] = M[3 * i + j];
        A[i][3] = b[i];
    }
    for (int c = 0; c < 3; c++) {
        int piv = c;
        for (int r = c + 1; r < 3; r++)
            if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
        for (int j = 0; j < 4; j++) {
            double tmp = A[c][j];
            A[c][j] = A[piv][j];
            A[piv][j] = tmp;
        }
        for (int r = c + 1; r < 3; r++) {
            double fct = A[r][c] / A[c][c];
            for (int j = c; j < 4; j++) A[r][j] -= fct * A[c][j];
        }
    }
    double sol[3];
    for (int i = 2; i >= 0; i--) {
        double s = A[i][3];
        for (int j = i + 1; j < 3; j++) s -= A[i][j] * sol[j];
        sol[i] = s / A[i][i];
    }
    for (int i = 0; i < 8; i++) f[i] = x[8 + i];
    for (int i = 0; i < 5; i++) f[8 + i] = d->u[i];
    for (int i = 0; i < 3; i++) f[13 + i] = sol[i];
    return 0;
}

static void test_polar(void)
{
    /* a 3D run: gantry X and Y, yaw, trolley and hoist all move, in three
     * segments; the spreader starts at r = 0.1 m (the thesis's start) with
     * a tangential rate so r stays away from the polar singularity */
    const double useg[3][CRANE_NU] = {
        {0.2, 0.1, 0.8 * M_PI / 180.0, 0.25, 0.08},
        {0.0, -0.1, 0.0, 0.0, 0.0},
        {-0.2, 0.05, -0.8 * M_PI / 180.0, -0.2, -0.05},
    };
    const double tseg[3] = {5.0, 4.0, 6.0};
    for (int e = 0; e < 2; e++) {
        crane_params p;
        base_params(&p, e ? CRANE_HOIST_EXACT : CRANE_HOIST_QUADRATIC, 1);
        polar_ud d;
        d.par = (polar_par){p.m_s, p.I_s, p.g, p.z_T, crane_params_R(&p), p.D_r, p.D_alpha, p.D_theta};
        d.exact = e;
        const double r0 = 0.1, a0 = 0.3, th0 = 5.0 * M_PI / 180.0, l0 = 5.0;
        const double rdot0 = 0.0, adot0 = 0.9; /* rad/s */
        double xc[CRANE_NX] = {0}, xp[CRANE_NX] = {0};
        xc[CRANE_X_T] = xp[CRANE_X_T] = -4.0;
        xc[CRANE_L] = xp[CRANE_L] = l0;
        xc[CRANE_THETA_S] = xp[7] = th0;
        xc[CRANE_R_X] = r0 * cos(a0);
        xc[CRANE_R_Y] = r0 * sin(a0);
        xc[CRANE_RATE(CRANE_R_X)] = rdot0 * cos(a0) - r0 * adot0 * sin(a0);
        xc[CRANE_RATE(CRANE_R_Y)] = rdot0 * sin(a0) + r0 * adot0 * cos(a0);
        xp[5] = r0;
        xp[6] = a0;
        xp[13] = rdot0;
        xp[14] = adot0;
        crane_sim *s = crane_sim_create(&p, 1e-12, 1e-13);
        SUNContext ctx;
        SUNContext_Create(NULL, &ctx);
        N_Vector y = N_VNew_Serial(16, ctx);
        void *cv = CVodeCreate(CV_BDF, ctx);
        memcpy(N_VGetArrayPointer(y), xp, sizeof xp);
        CVodeInit(cv, polar_rhs, 0.0, y);
        CVodeSStolerances(cv, 1e-12, 1e-13);
        CVodeSetUserData(cv, &d);
        CVodeSetMaxNumSteps(cv, 1000000);
        SUNMatrix A = SUNDenseMatrix(16, 16, ctx);
        SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
        CVodeSetLinearSolver(cv, LS, A);
        double worst = 0.0, rmin = 1e9, t0 = 0.0;
        for (int k = 0; k < 3; k++) {
            const int ns = 50;
            double xs[50 * CRANE_NX];
            crane_result rc = crane_sim_propagate(s, xc, useg[k], NULL, tseg[k], ns, xs, NULL, NULL, NAN, NULL);
            CHECK(rc == CRANE_OK, "polar: propagate failed: %s", crane_sim_error(s));
            d.u = useg[k];
            CVodeReInit(cv, t0, y);
            for (int j = 1; j <= ns; j++) {
                double tout = t0 + tseg[k] * j / ns, tret;
                int flag = CVode(cv, tout, y, &tret, CV_NORMAL);
                CHECK(flag >= 0, "polar CVODES flag %d", flag);
                double psp[3], psc[3];
                if (e) polar_gen_exact_ps(&d.par, N_VGetArrayPointer(y), psp);
                else polar_gen_quad_ps(&d.par, N_VGetArrayPointer(y), psp);
                crane_spreader(&p, xs + (j - 1) * CRANE_NX, psc, NULL, NULL);
                double dist = sqrt((psp[0] - psc[0]) * (psp[0] - psc[0]) + (psp[1] - psc[1]) * (psp[1] - psc[1]) +
                                   (psp[2] - psc[2]) * (psp[2] - psc[2]));
                if (dist > worst) worst = dist;
                double r = N_VGetArrayPointer(y)[5];
                if (r < rmin) rmin = r;
            }
            memcpy(xc, xs + (ns - 1) * CRANE_NX, sizeof xc);
            t0 += tseg[k];
        }
        printf("polar %-9s 15 s 3D run: largest spreader distance Cartesian vs polar %.3e m (r stays >= %.3f m)\n",
               e ? "exact" : "quadratic", worst, rmin);
        CHECK(worst < 1e-6, "polar vs Cartesian %.3e m", worst);
        CHECK(rmin > 1e-3, "the polar run came near its singularity (r = %g)", rmin);
        CVodeFree(&cv);
        SUNLinSolFree(LS);
        SUNMatDestroy(A);
        N_VDestroy(y);
        SUNContext_Free(&ctx);
        crane_sim_free(s);
    }
}

/* ---------------------------------------------------------------- jacobian */
static void test_jacobian(void)
{
    const crane_hoist hs[] = {CRANE_HOIST_NONE, CRANE_HOIST_QUADRATIC, CRANE_HOIST_EXACT};
    for (int k = 0; k < 3; k++) {
        crane_params p;
        base_params(&p, hs[k], 1);
        double x[CRANE_NX] = {1.0, -0.5, 0.2, 2.0, 6.0, 0.4, -0.3, hs[k] ? 0.3 : 0.0,
                              0.5, 0.2, 0.05, 0.3, -0.2, 0.1, 0.15, hs[k] ? -0.1 : 0.0};
        double u[CRANE_NU] = {0.1, -0.2, 0.01, 0.2, -0.05};
        double J[CRANE_NX * CRANE_NX], Ju[CRANE_NX * CRANE_NU], f0[CRANE_NX];
        crane_rhs_jac(&p, x, u, f0, J, Ju);
        double worst = 0.0;
        for (int j = 0; j < CRANE_NX + CRANE_NU; j++) {
            double xp[CRANE_NX], xm[CRANE_NX], up[CRANE_NU], um[CRANE_NU], fp[CRANE_NX], fm[CRANE_NX];
            memcpy(xp, x, sizeof x);
            memcpy(xm, x, sizeof x);
            memcpy(up, u, sizeof u);
            memcpy(um, u, sizeof u);
            const double h = 1e-6;
            if (j < CRANE_NX) { xp[j] += h; xm[j] -= h; }
            else { up[j - CRANE_NX] += h; um[j - CRANE_NX] -= h; }
            crane_rhs(&p, xp, up, fp);
            crane_rhs(&p, xm, um, fm);
            for (int i = 0; i < CRANE_NX; i++) {
                double fd = (fp[i] - fm[i]) / (2 * h);
                double an = j < CRANE_NX ? J[i * CRANE_NX + j] : Ju[i * CRANE_NU + j - CRANE_NX];
                double err = fabs(fd - an) / (1.0 + fabs(fd));
                if (err > worst) worst = err;
            }
        }
        printf("jacobian %-9s largest |exact - central difference| / (1 + |fd|) = %.2e\n", hname(hs[k]), worst);
        CHECK(worst < 1e-6, "Jacobian mismatch %.3e", worst);
    }
}

/* ---------------------------------------------------------------- sensitivities */
static double colerr(const double *a, const double *b, int n)
{
    double num = 0.0, den = 0.0;
    for (int i = 0; i < n; i++) {
        if (fabs(a[i] - b[i]) > num) num = fabs(a[i] - b[i]);
        if (fabs(b[i]) > den) den = fabs(b[i]);
    }
    return den > 1e-8 ? num / den : num;
}

static void test_sens(void)
{
    crane_params p;
    base_params(&p, CRANE_HOIST_QUADRATIC, 1);
    const int nseg = 3;
    double u[3 * CRANE_NU] = {0.2, 0.1, 0.01, 0.25, 0.1, 0.0, 0.0, 0.0, 0.0, -0.05,
                              -0.2, -0.1, -0.01, -0.25, 0.0};
    double tau[3] = {3.0, 2.5, 3.5};
    double x0[CRANE_NX] = {0};
    x0[CRANE_X_T] = -3.0;
    x0[CRANE_L] = 5.0;
    x0[CRANE_R_X] = 0.05;
    x0[CRANE_R_Y] = 0.02;
    x0[CRANE_THETA_S] = 0.1;
    crane_sim *s = crane_sim_create(&p, 1e-11, 1e-12);
    double x1[CRANE_NX], Dx0[CRANE_NX * CRANE_NX], Du[CRANE_NX * 3 * CRANE_NU], Dt[CRANE_NX * 3];
    crane_result rc = crane_sim_profile(s, x0, nseg, u, tau, x1, Dx0, Du, Dt);
    CHECK(rc == CRANE_OK, "profile failed: %s", crane_sim_error(s));
    double worst_x = 0, worst_u = 0, worst_t = 0;
    double xp[CRANE_NX], xm[CRANE_NX], fd[CRANE_NX];
    for (int j = 0; j < CRANE_NX; j++) {
        double a[CRANE_NX], b[CRANE_NX];
        memcpy(a, x0, sizeof a);
        memcpy(b, x0, sizeof b);
        const double h = 1e-5;
        a[j] += h;
        b[j] -= h;
        crane_sim_profile(s, a, nseg, u, tau, xp, NULL, NULL, NULL);
        crane_sim_profile(s, b, nseg, u, tau, xm, NULL, NULL, NULL);
        for (int i = 0; i < CRANE_NX; i++) fd[i] = (xp[i] - xm[i]) / (2 * h);
        double e = colerr(Dx0 + j * CRANE_NX, fd, CRANE_NX);
        if (e > worst_x) worst_x = e;
    }
    for (int j = 0; j < nseg * CRANE_NU; j++) {
        double a[3 * CRANE_NU], b[3 * CRANE_NU];
        memcpy(a, u, sizeof a);
        memcpy(b, u, sizeof b);
        const double h = 1e-5;
        a[j] += h;
        b[j] -= h;
        crane_sim_profile(s, x0, nseg, a, tau, xp, NULL, NULL, NULL);
        crane_sim_profile(s, x0, nseg, b, tau, xm, NULL, NULL, NULL);
        for (int i = 0; i < CRANE_NX; i++) fd[i] = (xp[i] - xm[i]) / (2 * h);
        double e = colerr(Du + j * CRANE_NX, fd, CRANE_NX);
        if (e > 1e-5) printf("  du column %d: error %.3e\n", j, e);
        if (e > worst_u) worst_u = e;
    }
    for (int j = 0; j < nseg; j++) {
        double a[3], b[3];
        memcpy(a, tau, sizeof a);
        memcpy(b, tau, sizeof b);
        const double h = 1e-5;
        a[j] += h;
        b[j] -= h;
        crane_sim_profile(s, x0, nseg, u, a, xp, NULL, NULL, NULL);
        crane_sim_profile(s, x0, nseg, u, b, xm, NULL, NULL, NULL);
        for (int i = 0; i < CRANE_NX; i++) fd[i] = (xp[i] - xm[i]) / (2 * h);
        double e = colerr(Dt + j * CRANE_NX, fd, CRANE_NX);
        if (e > worst_t) worst_t = e;
    }
    printf("sens profile: largest relative column error vs central FD: x0 %.2e, accelerations %.2e, durations %.2e\n",
           worst_x, worst_u, worst_t);
    CHECK(worst_x < 1e-5 && worst_u < 1e-5 && worst_t < 1e-5, "sensitivities disagree with FD");

    /* piecewise-linear segment with intermediate samples: d/d ua, d/d ub */
    const int ua_idx[2] = {CRANE_X_T, CRANE_L}, ub_idx[2] = {CRANE_X_T, CRANE_L}, x_idx[3] = {CRANE_X_T, CRANE_R_X,
                                                                                              CRANE_RATE(CRANE_R_X)};
    crane_sens_req req = {3, x_idx, 2, ua_idx, 2, ub_idx, 1, 0, NULL, NULL};
    int ns = crane_sens_count(&req);
    double ua[CRANE_NU] = {0, 0, 0, 0.2, 0.05}, ub[CRANE_NU] = {0, 0, 0, -0.1, 0.08};
    double xs[4 * CRANE_NX], S[4 * 8 * CRANE_NX];
    rc = crane_sim_propagate(s, x0, ua, ub, 4.0, 4, xs, &req, S, NAN, NULL);
    CHECK(rc == CRANE_OK, "propagate failed");
    double worst = 0.0;
    for (int k = 0; k < ns; k++) {
        double ap[CRANE_NX], am[CRANE_NX], uap[CRANE_NU], uam[CRANE_NU], ubp[CRANE_NU], ubm[CRANE_NU];
        memcpy(ap, x0, sizeof ap);
        memcpy(am, x0, sizeof am);
        memcpy(uap, ua, sizeof ua);
        memcpy(uam, ua, sizeof ua);
        memcpy(ubp, ub, sizeof ub);
        memcpy(ubm, ub, sizeof ub);
        double tp = 4.0, tm = 4.0;
        const double h = 1e-5;
        if (k < 3) { ap[x_idx[k]] += h; am[x_idx[k]] -= h; }
        else if (k < 5) { uap[ua_idx[k - 3]] += h; uam[ua_idx[k - 3]] -= h; }
        else if (k < 7) { ubp[ub_idx[k - 5]] += h; ubm[ub_idx[k - 5]] -= h; }
        else { tp += h; tm -= h; }
        double xsp[4 * CRANE_NX], xsm[4 * CRANE_NX];
        crane_sim_propagate(s, ap, uap, ubp, tp, 4, xsp, NULL, NULL, NAN, NULL);
        crane_sim_propagate(s, am, uam, ubm, tm, 4, xsm, NULL, NULL, NAN, NULL);
        for (int j = 0; j < 4; j++) {
            /* with tau perturbed the samples are at other times: only the end compares */
            if (k == 7 && j < 3) continue;
            for (int i = 0; i < CRANE_NX; i++) fd[i] = (xsp[j * CRANE_NX + i] - xsm[j * CRANE_NX + i]) / (2 * h);
            double e = colerr(S + (j * ns + k) * CRANE_NX, fd, CRANE_NX);
            if (e > worst) worst = e;
        }
    }
    printf("sens piecewise-linear segment, 4 samples: largest relative column error %.2e\n", worst);
    CHECK(worst < 1e-5, "segment sensitivities disagree with FD: %.3e", worst);
    crane_sim_free(s);

    /* the reduced 2D state (x_T, l, r_x: 6 states) against the full 16 */
    crane_params p2;
    base_params(&p2, CRANE_HOIST_QUADRATIC, 1);
    crane_sim *full = crane_sim_create(&p2, 1e-10, 1e-12), *red = crane_sim_create(&p2, 1e-10, 1e-12);
    const int act[3] = {CRANE_X_T, CRANE_L, CRANE_R_X};
    CHECK(crane_sim_set_active(red, 3, act) == CRANE_OK, "set_active failed");
    double x2[CRANE_NX] = {0};
    x2[CRANE_X_V] = 8.0;
    x2[CRANE_X_T] = 2.0;
    x2[CRANE_L] = 4.0;
    x2[CRANE_R_X] = 0.02;
    const int xi2[6] = {CRANE_X_T, CRANE_L, CRANE_R_X, CRANE_RATE(CRANE_X_T), CRANE_RATE(CRANE_L),
                        CRANE_RATE(CRANE_R_X)};
    const int ui2[2] = {CRANE_X_T, CRANE_L};
    crane_sens_req r2 = {6, xi2, 2, ui2, 0, NULL, 1, 0, NULL, NULL};
    double ua2[CRANE_NU] = {0, 0, 0, -0.25, 0.1};
    double xf[2 * CRANE_NX], xr[2 * CRANE_NX], Sf[2 * 9 * CRANE_NX], Sr[2 * 9 * CRANE_NX];
    crane_sim_propagate(full, x2, ua2, NULL, 3.0, 2, xf, &r2, Sf, NAN, NULL);
    crane_sim_propagate(red, x2, ua2, NULL, 3.0, 2, xr, &r2, Sr, NAN, NULL);
    double dx = 0, dS = 0;
    for (int i = 0; i < 2 * CRANE_NX; i++) dx = fmax(dx, fabs(xf[i] - xr[i]));
    for (int i = 0; i < 2 * 9 * CRANE_NX; i++) dS = fmax(dS, fabs(Sf[i] - Sr[i]) / (1.0 + fabs(Sf[i])));
    printf("sens reduced 2D state vs full: states %.2e, sensitivities %.2e\n", dx, dS);
    CHECK(dx < 1e-8 && dS < 1e-6, "reduced state disagrees with the full one");
    /* a frozen coordinate that would move is refused */
    double ua3[CRANE_NU] = {0.1, 0, 0, 0, 0};
    CHECK(crane_sim_propagate(red, x2, ua3, NULL, 1.0, 1, xr, NULL, NULL, NAN, NULL) == CRANE_ERR_INPUT,
          "moving a frozen coordinate was accepted");
    crane_sim_free(full);
    crane_sim_free(red);
}

/* ---------------------------------------------------------------- convergence */
static void test_converge(void)
{
    crane_params p;
    base_params(&p, CRANE_HOIST_QUADRATIC, 1);
    double x0[CRANE_NX] = {0};
    x0[CRANE_L] = 6.0;
    x0[CRANE_THETA_S] = 0.2;
    const double u[CRANE_NU] = {0.2, 0.0, 0.01, 0.2, 0.05};
    double ref[CRANE_NX];
    crane_sim *s = crane_sim_create(&p, 1e-13, 1e-14);
    crane_sim_propagate(s, x0, u, NULL, 8.0, 1, ref, NULL, NULL, NAN, NULL);
    crane_sim_free(s);
    double prev = INFINITY;
    for (int e = 4; e <= 10; e += 2) {
        double rtol = pow(10.0, -e), x1[CRANE_NX];
        s = crane_sim_create(&p, rtol, rtol * 1e-2);
        crane_sim_propagate(s, x0, u, NULL, 8.0, 1, x1, NULL, NULL, NAN, NULL);
        double ps[3], pr[3];
        crane_spreader(&p, x1, ps, NULL, NULL);
        crane_spreader(&p, ref, pr, NULL, NULL);
        double err = fabs(ps[0] - pr[0]) + fabs(ps[1] - pr[1]) + fabs(ps[2] - pr[2]);
        printf("converge rtol 1e-%02d: spreader error %.3e m (%ld steps)\n", e, err, crane_sim_nsteps(s));
        CHECK(err < prev || err < 1e-11, "error did not fall as rtol tightened");
        CHECK(err < 1000 * rtol, "error %.3e far above rtol %.0e", err, rtol);
        prev = err;
        crane_sim_free(s);
    }
}

/* The planar fast path of crane_rhs / crane_spreader (model/crane.c, the
 * chapter-7 state: theta_v, r_y, theta_s at rest at zero) against the
 * generated equations: crane_rhs_jac's xdot (the generated mb_jac, never the
 * fast path) and crane_spreader at r_y = 1e-300 (not planar, so the
 * generated kinematics; physically the same state), for every hoist model,
 * at random states, inputs and X forces: within 1e-12 relative; and
 * crane_rhs_jac_plane's in-plane Jacobian block against crane_rhs_jac's
 * (generated; its force term by central differences) at the states without
 * and with a force along X: within 1e-11 relative; -1 (not planar) with a
 * force across the plane. */
/* the tests' random numbers: uniform in [0, 1), the 64-bit LCG's top 53 bits */
static double lcg01(unsigned long long *seed)
{
    *seed = *seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*seed >> 11) / 9007199254740992.0;
}

static void test_planar(void)
{
    unsigned long long sd = 7;
    double worst = 0.0, worst_k = 0.0, worst_j = 0.0, worst_jf = 0.0;
    for (int hm = 0; hm < 3; hm++)
        for (int n = 0; n < 2000; n++) {
            crane_params p;
            crane_params_default(&p);
            p.hoist = (crane_hoist)hm;
            double r01[16];
            for (int i = 0; i < 16; i++)
                r01[i] = lcg01(&sd);
            double x[CRANE_NX] = {0}, u[CRANE_NU] = {0}, f1[CRANE_NX], f2[CRANE_NX];
            x[CRANE_X_V] = 10 * r01[0] - 5;
            x[CRANE_Y_V] = 10 * r01[1] - 5;
            x[CRANE_X_T] = 18 * r01[2] - 9;
            x[CRANE_L] = 4 + 6 * r01[3];
            x[CRANE_R_X] = (2 * r01[4] - 1) * 0.5 * x[CRANE_L];
            x[CRANE_RATE(CRANE_X_V)] = 4 * r01[5] - 2;
            x[CRANE_RATE(CRANE_Y_V)] = 4 * r01[6] - 2;
            x[CRANE_RATE(CRANE_X_T)] = 2 * r01[7] - 1;
            x[CRANE_RATE(CRANE_L)] = r01[8] - 0.5;
            x[CRANE_RATE(CRANE_R_X)] = 2 * r01[9] - 1;
            u[CRANE_X_V] = 0.5 * r01[10] - 0.25;
            u[CRANE_X_T] = 0.5 * r01[11] - 0.25;
            u[CRANE_L] = 0.2 * r01[12] - 0.1;
            p.F_s[0] = n % 2 ? 4e4 * r01[13] - 2e4 : 0.0;
            CHECK(crane_rhs(&p, x, u, f1) == 0 && crane_rhs_jac(&p, x, u, f2, NULL, NULL) == 0, "domain at n = %d", n);
            for (int i = 0; i < CRANE_NX; i++) {
                double d = fabs(f1[i] - f2[i]) / (1.0 + fabs(f2[i]));
                if (d > worst) worst = d;
            }
            double ps1[3], vs1[3], e1, ps2[3], vs2[3], e2, xg[CRANE_NX];
            memcpy(xg, x, sizeof xg);
            xg[CRANE_R_Y] = 1e-300;
            crane_spreader(&p, x, ps1, vs1, &e1);
            crane_spreader(&p, xg, ps2, vs2, &e2);
            for (int i = 0; i < 3; i++) {
                worst_k = fmax(worst_k, fabs(ps1[i] - ps2[i]) / (1.0 + fabs(ps2[i])));
                worst_k = fmax(worst_k, fabs(vs1[i] - vs2[i]) / (1.0 + fabs(vs2[i])));
            }
            worst_k = fmax(worst_k, fabs(e1 - e2) / (1.0 + fabs(e2)));
            /* crane_rhs_jac_plane's in-plane block, with and without a force along X (a force
             * across the plane: -1, not planar) */
            double J1[CRANE_NX * CRANE_NX], Ju1[CRANE_NX * CRANE_NU], J2[CRANE_NX * CRANE_NX], Ju2[CRANE_NX * CRANE_NU];
            p.F_s[1] = 1.0;
            CHECK(crane_rhs_jac_plane(&p, x, u, f1, J1, Ju1) == -1, "plane jacobian with a force across the plane");
            p.F_s[1] = 0.0;
            int rc = crane_rhs_jac_plane(&p, x, u, f1, J1, Ju1);
            CHECK(rc == 0 && crane_rhs_jac(&p, x, u, f2, J2, Ju2) == 0, "plane jacobian domain at n = %d", n);
            double *wj = p.F_s[0] != 0.0 ? &worst_jf : &worst_j;
            static const int in_plane[8] = {CRANE_X_V, CRANE_X_T, CRANE_L, CRANE_R_X, CRANE_RATE(CRANE_X_V),
                                            CRANE_RATE(CRANE_X_T), CRANE_RATE(CRANE_L), CRANE_RATE(CRANE_R_X)};
            for (int a = 0; a < 8; a++) {
                int i = in_plane[a];
                *wj = fmax(*wj, fabs(f1[i] - f2[i]) / (1.0 + fabs(f2[i])));
                for (int b = 0; b < 8; b++) {
                    int j = in_plane[b];
                    *wj = fmax(*wj, fabs(J1[i * CRANE_NX + j] - J2[i * CRANE_NX + j]) / (1.0 + fabs(J2[i * CRANE_NX + j])));
                }
                for (int k = 0; k < CRANE_NU; k++)
                    if (k == CRANE_X_V || k == CRANE_X_T || k == CRANE_L)
                        *wj = fmax(*wj, fabs(Ju1[i * CRANE_NU + k] - Ju2[i * CRANE_NU + k]) /
                                            (1.0 + fabs(Ju2[i * CRANE_NU + k])));
            }
        }
    printf("planar fast path vs generated equations, 6000 states: rhs %.2e, spreader/energy %.2e relative\n", worst,
           worst_k);
    CHECK(worst < 1e-12, "planar rhs off by %.3e", worst);
    CHECK(worst_k < 1e-12, "planar spreader off by %.3e", worst_k);
    printf("crane_rhs_jac_plane vs the generated Jacobian, 3000 states: in-plane block %.2e relative; 3000 with a "
           "force along X (the generated one's force term by central differences) %.2e\n",
           worst_j, worst_jf);
    CHECK(worst_j < 1e-11, "plane jacobian off by %.3e", worst_j);
    CHECK(worst_jf < 1e-11, "plane jacobian with a force off by %.3e", worst_jf);
}

/* ---------------------------------------------------------------- adjoint */
/* crane_rk4_adjoint's sum_j w_j^T dx_j/dp (p = x0, u, tau) with weights
 * that depend on the sample, w_j = c_j + x_j (as the planner's rows'
 * gradients at a sample do), against the same from crane_rk4_propagate's
 * forward sensitivities, sum_j w_j^T S_j, on planar segments (x_T, l, r_x
 * and rates active; inputs x_T, l), for every hoist model: to rounding */
typedef struct adj_w {
    double c[8][CRANE_NX];
} adj_w;

static void adj_weights(void *user, int j, const double x[CRANE_NX], double w[CRANE_NX])
{
    const adj_w *a = user;
    for (int i = 0; i < CRANE_NX; i++)
        w[i] = a->c[j][i] + x[i];
}

/* a random segment about the ch. 7 crane (the adjoint and states checks): r[0..nr) uniform in
 * [0, 1) from the LCG seed; the planar start state, the inputs from r[0..7], tau r[8], the steps
 * r[9], the samples r[10] */
static void random_segment(unsigned long long *seed, double *r, int nr, double x0[CRANE_NX], double u[CRANE_NU],
                           double *tau, int *nsteps, int *nsamp)
{
    for (int i = 0; i < nr; i++)
        r[i] = lcg01(seed);
    memset(x0, 0, sizeof(double) * CRANE_NX);
    memset(u, 0, sizeof(double) * CRANE_NU);
    x0[CRANE_X_V] = 3.0;
    x0[CRANE_X_T] = 8.0 * r[0] - 4.0;
    x0[CRANE_L] = 4.0 + 6.0 * r[1];
    x0[CRANE_R_X] = 0.4 * r[2] - 0.2;
    x0[CRANE_RATE(CRANE_X_T)] = 1.6 * r[3] - 0.8;
    x0[CRANE_RATE(CRANE_L)] = 0.8 * r[4] - 0.4;
    x0[CRANE_RATE(CRANE_R_X)] = 0.2 * r[5] - 0.1;
    u[CRANE_X_T] = 0.8 * r[6] - 0.4;
    u[CRANE_L] = 0.2 * r[7] - 0.1;
    *tau = 0.3 + r[8];
    *nsteps = 4 + (int)(8 * r[9]);
    *nsamp = 1 + (int)(4 * r[10]);
}

static void test_adjoint(void)
{
    const crane_hoist hs[] = {CRANE_HOIST_NONE, CRANE_HOIST_QUADRATIC, CRANE_HOIST_EXACT};
    const int A[6] = {CRANE_X_T, CRANE_L, CRANE_R_X, CRANE_RATE(CRANE_X_T), CRANE_RATE(CRANE_L), CRANE_RATE(CRANE_R_X)};
    const int ui[2] = {CRANE_X_T, CRANE_L};
    double worst = 0, scale = 0;
    unsigned long long seed = 7;
    for (int h = 0; h < 3; h++)
        for (int n = 0; n < 20; n++) {
            crane_params p;
            base_params(&p, hs[h], 1);
            double r[12], x0[CRANE_NX], u[CRANE_NU], tau;
            int nsteps, nsamp;
            random_segment(&seed, r, 12, x0, u, &tau, &nsteps, &nsamp);
            adj_w wt;
            for (int j = 0; j < 8; j++)
                for (int i = 0; i < CRANE_NX; i++)
                    wt.c[j][i] = lcg01(&seed) * 2.0 - 1.0;
            /* forward: 6 + 2 + 1 columns */
            crane_sens_req req = {6, A, 2, ui, 0, NULL, 1, 0, NULL, NULL};
            double xs[8 * CRANE_NX], S[8 * CRANE_NX * 9], xa[8 * CRANE_NX];
            CHECK(crane_rk4_propagate(&p, 6, A, x0, u, tau, nsteps, nsamp, xs, &req, S) == CRANE_OK, "propagate");
            double gf[9] = {0};
            for (int j = 0; j < nsamp; j++)
                for (int c = 0; c < 9; c++)
                    for (int i = 0; i < CRANE_NX; i++)
                        gf[c] += (wt.c[j][i] + xs[j * CRANE_NX + i]) * S[(size_t)j * CRANE_NX * 9 + c * CRANE_NX + i];
            size_t nw = crane_rk4_adjoint_work(6, 2, nsteps, nsamp);
            double *work = malloc(sizeof(double) * nw), gx[6], gu[2], gt = 0;
            CHECK(work && crane_rk4_adjoint(&p, 6, A, x0, u, tau, nsteps, nsamp, xa, adj_weights, &wt, 2, ui, gx, gu, &gt,
                                            work) == CRANE_OK,
                  "adjoint");
            free(work);
            double ga[9] = {gx[0], gx[1], gx[2], gx[3], gx[4], gx[5], gu[0], gu[1], gt};
            for (int c = 0; c < 9; c++) {
                worst = fmax(worst, fabs(ga[c] - gf[c]) / (1.0 + fabs(gf[c])));
                scale = fmax(scale, fabs(gf[c]));
            }
            for (int i = 0; i < nsamp * CRANE_NX; i++)
                CHECK(xa[i] == xs[i], "adjoint's samples differ from propagate's at %d", i);
        }
    printf("crane_rk4_adjoint vs forward sensitivities, 60 segments: gradient %.2e relative (largest entry %.3g)\n",
           worst, scale);
    CHECK(worst < 1e-12, "adjoint gradient off by %.3e", worst);
}

/* ---------------------------------------------------------------- states */
/* crane_rk4_states (the planner's line-search trial points, issue 13)
 * against crane_rk4_propagate with sensitivities: the same samples, bit for
 * bit, in the plane (x_T, l, r_x and rates; crane_rhs_jac_plane) and off it
 * (r_y, theta_s too, swinging across: crane_rhs_jac), every hoist model; and
 * crane_rk4_propagate without sensitivities (crane_rhs) differs off the
 * plane on some segment, so the comparison can see a wrong stage function */
static void test_states(void)
{
    const crane_hoist hs[] = {CRANE_HOIST_NONE, CRANE_HOIST_QUADRATIC, CRANE_HOIST_EXACT};
    const int A[10] = {CRANE_X_T, CRANE_L, CRANE_R_X, CRANE_R_Y, CRANE_THETA_S, CRANE_RATE(CRANE_X_T),
                       CRANE_RATE(CRANE_L), CRANE_RATE(CRANE_R_X), CRANE_RATE(CRANE_R_Y), CRANE_RATE(CRANE_THETA_S)};
    const int A6[6] = {CRANE_X_T,           CRANE_L,           CRANE_R_X,
                       CRANE_RATE(CRANE_X_T), CRANE_RATE(CRANE_L), CRANE_RATE(CRANE_R_X)};
    const int ui[2] = {CRANE_X_T, CRANE_L};
    unsigned long long seed = 11;
    int n_seg = 0, n_other = 0;
    for (int h = 0; h < 3; h++)
        for (int plane = 0; plane < 2; plane++)
            for (int n = 0; n < 20; n++) {
                crane_params p;
                base_params(&p, hs[h], 1);
                double r[14], x0[CRANE_NX], u[CRANE_NU], tau;
                int nsteps, nsamp;
                random_segment(&seed, r, 14, x0, u, &tau, &nsteps, &nsamp);
                if (!plane) {
                    x0[CRANE_R_Y] = 0.3 * r[11] - 0.15;
                    x0[CRANE_RATE(CRANE_R_Y)] = 0.2 * r[12] - 0.1;
                    x0[CRANE_THETA_S] = 0.02 * r[13] - 0.01;
                }
                int na = plane ? 6 : 10;
                const int *AA = plane ? A6 : A;
                crane_sens_req req = {na, AA, 2, ui, 0, NULL, 1, 0, NULL, NULL};
                double xs[8 * CRANE_NX], S[8 * CRANE_NX * 13], xv[8 * CRANE_NX], xr[8 * CRANE_NX];
                CHECK(crane_rk4_propagate(&p, na, AA, x0, u, tau, nsteps, nsamp, xs, &req, S) == CRANE_OK, "propagate");
                CHECK(crane_rk4_states(&p, na, AA, x0, u, tau, nsteps, nsamp, xv) == CRANE_OK, "states");
                CHECK(crane_rk4_propagate(&p, na, AA, x0, u, tau, nsteps, nsamp, xr, NULL, NULL) == CRANE_OK, "plain");
                int same = 1, other = 0;
                for (int i = 0; i < nsamp * CRANE_NX; i++) {
                    same &= memcmp(&xv[i], &xs[i], sizeof(double)) == 0;
                    other |= memcmp(&xr[i], &xs[i], sizeof(double)) != 0;
                }
                CHECK(same, "crane_rk4_states differs from the sensitivity sweep's samples (hoist %d, %s, segment %d)",
                      h, plane ? "planar" : "3D", n);
                n_seg++;
                n_other += other;
            }
    printf("crane_rk4_states vs crane_rk4_propagate with sensitivities, %d segments: the same bits; without "
           "sensitivities (crane_rhs) %d differ\n",
           n_seg, n_other);
    CHECK(n_other > 0, "no segment tells crane_rhs's stages from the sensitivity sweep's: the check sees nothing");
}

int main(int argc, char **argv)
{
    const char *name = argc > 1 ? argv[1] : "";
    if (!strcmp(name, "energy")) test_energy();
    else if (!strcmp(name, "swing")) test_swing();
    else if (!strcmp(name, "rotation")) test_rotation();
    else if (!strcmp(name, "polar")) test_polar();
    else if (!strcmp(name, "jacobian")) test_jacobian();
    else if (!strcmp(name, "sens")) test_sens();
    else if (!strcmp(name, "converge")) test_converge();
    else if (!strcmp(name, "planar")) test_planar();
    else if (!strcmp(name, "adjoint")) test_adjoint();
    else if (!strcmp(name, "states")) test_states();
    else {
        fprintf(stderr, "usage: test_model energy|swing|rotation|polar|jacobian|sens|converge|planar|adjoint|states\n");
        return 2;
    }
    printf("%s: %s\n", name, failures ? "FAILED" : "passed");
    return failures ? 1 : 0;
}
