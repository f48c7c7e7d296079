/* crane.c: parameters and the equations of motion of the crane model.
 *
 * The equations are generated from the Lagrangian by model/gen/gen_eom.py
 * (see there for the derivation; ../shared/model.md for the physics,
 * thesis eqs 2.8-2.10, 2.19-2.27, 3.21, 5.3-5.9). This file solves the 3x3
 * mass-matrix system M(x) qf'' = b(x, u) for the free accelerations
 * (r_x'', r_y'', theta_s'') and forms the exact Jacobian
 *   d qf'' / dx = M^-1 (db/dx - dM/dx qf'').
 * Units: SI, radians.
 */
#include <math.h>
#include <string.h>

#include "crane.h"
#include "crane_eom_gen.h"

/* Regularisation of the radial/tangential split of the swing damping at
 * r = 0 (model/gen/gen_eom.py): the tangential part r_perp (r_perp . r') /
 * (r.r + eps^2) is the one regularised, so a planar swing (r' parallel to r)
 * sees D_r exactly, also through r = 0 (tests/test_logs.c planar); only a
 * swing passing within about eps of r = 0 off a line sees a blend. m */
#define CRANE_DAMPING_EPS 1e-4

const char *crane_result_to_string(crane_result r)
{
    switch (r) {
    case CRANE_OK: return "ok";
    case CRANE_ERR_INPUT: return "bad input";
    case CRANE_ERR_SOLVER: return "integrator failure";
    case CRANE_ERR_NOMEM: return "out of memory";
    case CRANE_ERR_IO: return "input/output error";
    }
    return "unknown result";
}

void crane_params_default(crane_params *p)
{
    memset(p, 0, sizeof *p);
    p->a = 1.765;
    p->b = 4.938;
    p->m_s = 10000.0;
    p->I_s = 50000.0;
    p->D_r = 0.1;
    p->D_alpha = 0.02;
    p->D_theta = 0.09;
    p->z_T = 12.59;
    p->g = 9.81;
    p->hoist = CRANE_HOIST_QUADRATIC;
    p->kind = CRANE_MODEL_MCM;
    /* E = 72 GPa, cable diameter 0.024 m (thesis ch. 4) */
    p->EA = 72e9 * M_PI * 0.024 * 0.024 / 4.0;
    p->cable_damping = 0.0;
}

double crane_params_R(const crane_params *p)
{
    return 0.5 * sqrt(p->a * p->a + p->b * p->b);
}

double crane_hoist_q(const crane_params *p, double l, double theta_s)
{
    double R = crane_params_R(p);
    switch (p->hoist) {
    case CRANE_HOIST_NONE:
        return 0.0;
    case CRANE_HOIST_QUADRATIC: {
        double k = 2.0 * theta_s / M_PI;
        return (l - sqrt(l * l - 2.0 * R * R)) * k * k;
    }
    case CRANE_HOIST_EXACT: {
        double s = sin(0.5 * theta_s);
        return l - sqrt(l * l - 4.0 * R * R * s * s);
    }
    }
    return 0.0;
}

void crane_limits_default(crane_limits *lim)
{
    memset(lim, 0, sizeof *lim);
    lim->acc[CRANE_X_V] = lim->acc[CRANE_Y_V] = 0.25;
    lim->vel[CRANE_X_V] = lim->vel[CRANE_Y_V] = 2.23;
    lim->acc[CRANE_THETA_V] = 1.0 * M_PI / 180.0;
    lim->vel[CRANE_THETA_V] = 15.1 * M_PI / 180.0;
    lim->acc[CRANE_X_T] = 0.25;
    lim->vel[CRANE_X_T] = 0.87;
    lim->acc[CRANE_L] = 0.1;
    lim->vel[CRANE_L] = 0.452;
    lim->cable_min = 4.0;
    lim->cable_max = 10.0;
    /* operating width 18.2 m, centred on the top beam */
    lim->trolley_min = -9.1;
    lim->trolley_max = 9.1;
}

static void gen_par(const crane_params *p, crane_gen_par *g)
{
    g->m_s = p->m_s;
    g->I_s = p->I_s;
    g->g = p->g;
    g->z_T = p->z_T;
    g->R = crane_params_R(p);
    g->D_r = p->D_r;
    g->D_alpha = p->D_alpha;
    g->D_theta = p->D_theta;
    g->eps = CRANE_DAMPING_EPS;
}

/* 0 if the state is inside the model's domain, 1 otherwise (recoverable for
 * CVODES: it retries with a smaller step). */
static int domain_check(const crane_params *p, const double *x)
{
    double l = x[CRANE_L], rx = x[CRANE_R_X], ry = x[CRANE_R_Y];
    if (!(l > 0.0) || !(l * l - rx * rx - ry * ry > 1e-6 * l * l))
        return 1;
    if (p->hoist != CRANE_HOIST_NONE) {
        double R = crane_params_R(p);
        double s = sin(0.5 * x[CRANE_THETA_S]);
        double rad = p->hoist == CRANE_HOIST_EXACT ? l * l - 4.0 * R * R * s * s : l * l - 2.0 * R * R;
        if (!(rad > 0.0))
            return 1;
    }
    return 0;
}

/* Solve the packed symmetric 3x3 system M y = rhs (ncol right-hand sides,
 * rhs[k*3 + i]) by Cholesky. M is positive definite in the domain. */
static int chol3(const double *Mp, double L[6])
{
    /* Mp: 00 01 02 11 12 22 ; L lower: l00 l10 l20 l11 l21 l22 */
    double l00 = sqrt(Mp[0]);
    if (!(l00 > 0.0)) return 1;
    double l10 = Mp[1] / l00, l20 = Mp[2] / l00;
    double d11 = Mp[3] - l10 * l10;
    if (!(d11 > 0.0)) return 1;
    double l11 = sqrt(d11);
    double l21 = (Mp[4] - l20 * l10) / l11;
    double d22 = Mp[5] - l20 * l20 - l21 * l21;
    if (!(d22 > 0.0)) return 1;
    L[0] = l00; L[1] = l10; L[2] = l20; L[3] = l11; L[4] = l21; L[5] = sqrt(d22);
    return 0;
}

static void chol3_solve(const double L[6], double y[3])
{
    double z0 = y[0] / L[0];
    double z1 = (y[1] - L[1] * z0) / L[3];
    double z2 = (y[2] - L[2] * z0 - L[4] * z1) / L[5];
    y[2] = z2 / L[5];
    y[1] = (z1 - L[4] * y[2]) / L[3];
    y[0] = (z0 - L[1] * y[1] - L[2] * y[2]) / L[0];
}

/* Generalised force of the external force F_s on the free coordinates:
 * Q_f = (dp_s/dq_f)^T F (f = r_x, r_y, theta_s), added to b. The 'none'
 * model's theta_s row is the decoupled theta_s'' = 0 and gets nothing. */
static void add_force(const crane_params *p, const crane_gen_par *g, const double *x, double b[3]);

#define DISPATCH(H, fn, ...)                                            \
    do {                                                                \
        switch (H) {                                                    \
        case CRANE_HOIST_NONE: crane_gen_none_##fn(__VA_ARGS__); break;  \
        case CRANE_HOIST_QUADRATIC: crane_gen_quad_##fn(__VA_ARGS__); break; \
        case CRANE_HOIST_EXACT: crane_gen_exact_##fn(__VA_ARGS__); break; \
        }                                                               \
    } while (0)

/* The planar state: theta_v, r_y, theta_s and their rates zero, no y_v or
 * theta_v acceleration and no force across the plane (the chapter-7 task).
 * There M is diagonal with M_00 = m l^2 / w^2 (w^2 = l^2 - r_x^2), r_y'' =
 * theta_s'' = 0 and, for every hoist model (q and dq/dtheta_s vanish at
 * theta_s = 0),
 *   r_x'' = (w^2 / l^2) (-D_r r_x' - g r_x / w - x_v'' - x_T'' + l'' l r_x / w^2
 *           - (l'^2 r_x^3 - 2 l' r_x' l r_x^2 + r_x'^2 l^2 r_x) / w^4) + F_x w^2 / (m l^2)
 * (model/gen/gen_eom.py's equations with those coordinates set to zero, by
 * sympy; tests/test_model.c planar checks it against the generated code). */
static int planar_state(const crane_params *p, const double *x, const double *u)
{
    return x[CRANE_THETA_V] == 0.0 && x[CRANE_R_Y] == 0.0 && x[CRANE_THETA_S] == 0.0 &&
           x[CRANE_RATE(CRANE_THETA_V)] == 0.0 && x[CRANE_RATE(CRANE_R_Y)] == 0.0 &&
           x[CRANE_RATE(CRANE_THETA_S)] == 0.0 && (!u || (u[CRANE_Y_V] == 0.0 && u[CRANE_THETA_V] == 0.0)) &&
           p->F_s[1] == 0.0;
}

/* crane_rhs in the planar state: 0, or 1 outside the domain (as domain_check) */
static int planar_rhs(const crane_params *p, const double *x, const double *u, double *xdot)
{
    const double l = x[CRANE_L], r = x[CRANE_R_X], ld = x[CRANE_RATE(CRANE_L)], rd = x[CRANE_RATE(CRANE_R_X)];
    const double l2 = l * l, w2 = l2 - r * r;
    if (!(l > 0.0) || !(w2 > 1e-6 * l2))
        return 1;
    /* the hoist models' domain at theta_s = 0: l^2 - 2 R^2 > 0 for the quadratic one */
    if (p->hoist == CRANE_HOIST_QUADRATIC && !(l2 - 0.5 * (p->a * p->a + p->b * p->b) > 0.0))
        return 1;
    const double w = sqrt(w2), iw2 = 1.0 / w2;
    const double cor = (ld * ld * r * r * r - 2.0 * ld * rd * l * r * r + rd * rd * l2 * r) * iw2 * iw2;
    double a = -p->D_r * rd - p->g * r / w - u[CRANE_X_V] - u[CRANE_X_T] + u[CRANE_L] * l * r * iw2 - cor;
    a += p->F_s[0] / p->m_s;
    memcpy(xdot, x + CRANE_NQ, CRANE_NQ * sizeof(double));
    memcpy(xdot + CRANE_NQ, u, CRANE_NU * sizeof(double));
    xdot[CRANE_RATE(CRANE_R_X)] = a * w2 / l2;
    xdot[CRANE_RATE(CRANE_R_Y)] = 0.0;
    xdot[CRANE_RATE(CRANE_THETA_S)] = 0.0;
    return 0;
}

/* The derivatives of planar_rhs's r_x'' = s A, s = w^2 / l^2, with
 * N = l'^2 r^3 - 2 l' r' l r^2 + r'^2 l^2 r (the Coriolis numerator):
 *   dA/dl  = g r l / w^3 + l'' r (w^2 - 2 l^2) / w^4 - N_l / w^4 + 4 l N / w^6
 *   dA/dr  = -g l^2 / w^3 + l'' l (w^2 + 2 r^2) / w^4 - N_r / w^4 - 4 r N / w^6
 *   dA/dl' = -N_l' / w^4,  dA/dr' = -D_r - N_r' / w^4,
 *   dA/dx_v'' = dA/dx_T'' = -1,  dA/dl'' = l r / w^2,
 *   ds/dl = 2 r^2 / l^3,  ds/dr = -2 r / l^2  (tests/test_model.c plane
 * checks them against the generated Jacobian). */
int crane_rhs_jac_plane(const crane_params *p, const double x[CRANE_NX], const double u[CRANE_NU],
                        double xdot[CRANE_NX], double *J, double *Ju)
{
    if (!planar_state(p, x, u))
        return -1;
    double xd[CRANE_NX];
    if (planar_rhs(p, x, u, xd))
        return 1;
    if (xdot)
        memcpy(xdot, xd, sizeof xd);
    const double l = x[CRANE_L], r = x[CRANE_R_X], ld = x[CRANE_RATE(CRANE_L)], rd = x[CRANE_RATE(CRANE_R_X)];
    const double l2 = l * l, w2 = l2 - r * r, w = sqrt(w2), iw2 = 1.0 / w2, iw4 = iw2 * iw2, iw3 = iw2 / w;
    const double ul = u[CRANE_L], g = p->g;
    const double N = ld * ld * r * r * r - 2.0 * ld * rd * l * r * r + rd * rd * l2 * r;
    const double N_l = -2.0 * ld * rd * r * r + 2.0 * rd * rd * l * r;
    const double N_r = 3.0 * ld * ld * r * r - 4.0 * ld * rd * l * r + rd * rd * l2;
    const double N_ld = 2.0 * ld * r * r * r - 2.0 * rd * l * r * r;
    const double N_rd = -2.0 * ld * l * r * r + 2.0 * rd * l2 * r;
    /* the force along X: F_x / m_s in the bracket (planar_rhs), no derivative of its own */
    const double A =
        -p->D_r * rd - g * r / w - u[CRANE_X_V] - u[CRANE_X_T] + ul * l * r * iw2 - N * iw4 + p->F_s[0] / p->m_s;
    const double s = w2 / l2, s_l = 2.0 * r * r / (l2 * l), s_r = -2.0 * r / l2;
    const double A_l = g * r * l * iw3 + ul * r * (w2 - 2.0 * l2) * iw4 - N_l * iw4 + 4.0 * l * N * iw4 * iw2;
    const double A_r = -g * l2 * iw3 + ul * l * (w2 + 2.0 * r * r) * iw4 - N_r * iw4 - 4.0 * r * N * iw4 * iw2;
    const int rr = CRANE_RATE(CRANE_R_X);
    if (J) {
        memset(J, 0, CRANE_NX * CRANE_NX * sizeof(double));
        for (int i = 0; i < CRANE_NQ; i++)
            J[i * CRANE_NX + CRANE_NQ + i] = 1.0;
        J[rr * CRANE_NX + CRANE_L] = s_l * A + s * A_l;
        J[rr * CRANE_NX + CRANE_R_X] = s_r * A + s * A_r;
        J[rr * CRANE_NX + CRANE_RATE(CRANE_L)] = -s * N_ld * iw4;
        J[rr * CRANE_NX + rr] = s * (-p->D_r - N_rd * iw4);
    }
    if (Ju) {
        memset(Ju, 0, CRANE_NX * CRANE_NU * sizeof(double));
        for (int k = 0; k < CRANE_NU; k++)
            Ju[(CRANE_NQ + k) * CRANE_NU + k] = 1.0;
        Ju[rr * CRANE_NU + CRANE_X_V] = -s;
        Ju[rr * CRANE_NU + CRANE_X_T] = -s;
        Ju[rr * CRANE_NU + CRANE_L] = s * l * r * iw2;
    }
    return 0;
}

int crane_rhs(const crane_params *p, const double x[CRANE_NX], const double u[CRANE_NU],
              double xdot[CRANE_NX])
{
    if (planar_state(p, x, u))
        return planar_rhs(p, x, u, xdot);
    if (domain_check(p, x))
        return 1;
    crane_gen_par g;
    gen_par(p, &g);
    double M[6], b[3], L[6];
    DISPATCH(p->hoist, mb, &g, x, u, M, b);
    if (p->F_s[0] != 0.0 || p->F_s[1] != 0.0)
        add_force(p, &g, x, b);
    if (chol3(M, L))
        return 1;
    chol3_solve(L, b);
    memcpy(xdot, x + CRANE_NQ, CRANE_NQ * sizeof(double));
    memcpy(xdot + CRANE_NQ, u, CRANE_NU * sizeof(double));
    xdot[CRANE_RATE(CRANE_R_X)] = b[0];
    xdot[CRANE_RATE(CRANE_R_Y)] = b[1];
    xdot[CRANE_RATE(CRANE_THETA_S)] = b[2];
    return 0;
}

int crane_rhs_jac(const crane_params *p, const double x[CRANE_NX], const double u[CRANE_NU],
                  double xdot[CRANE_NX], double *J, double *Ju)
{
    if (domain_check(p, x))
        return 1;
    crane_gen_par g;
    gen_par(p, &g);
    double M[6], b[3], L[6], dM[6 * CRANE_NX], db[3 * CRANE_NX], dbu[3 * CRANE_NU];
    DISPATCH(p->hoist, mb_jac, &g, x, u, M, b, dM, db, dbu);
    if (p->F_s[0] != 0.0 || p->F_s[1] != 0.0) {
        add_force(p, &g, x, b);
        /* d Q_f / dx by central differences of dp_s/dq_f (second derivatives of
         * the kinematics are not generated; a planned force, the 2D re-plan's
         * observed wind, is planar and takes crane_rhs_jac_plane's exact
         * closed form; the 3D re-plan's comes here) */
        double xp[CRANE_NX];
        memcpy(xp, x, sizeof xp);
        for (int j = 0; j < CRANE_NX; j++) {
            double h = 1e-6 * (1.0 + fabs(x[j])), qp[3] = {0, 0, 0}, qm[3] = {0, 0, 0};
            xp[j] = x[j] + h;
            add_force(p, &g, xp, qp);
            xp[j] = x[j] - h;
            add_force(p, &g, xp, qm);
            xp[j] = x[j];
            for (int i = 0; i < 3; i++)
                db[i * CRANE_NX + j] += (qp[i] - qm[i]) / (2.0 * h);
        }
    }
    if (chol3(M, L))
        return 1;
    double a[3] = {b[0], b[1], b[2]};
    chol3_solve(L, a); /* free accelerations */
    if (xdot) {
        memcpy(xdot, x + CRANE_NQ, CRANE_NQ * sizeof(double));
        memcpy(xdot + CRANE_NQ, u, CRANE_NU * sizeof(double));
        xdot[CRANE_RATE(CRANE_R_X)] = a[0];
        xdot[CRANE_RATE(CRANE_R_Y)] = a[1];
        xdot[CRANE_RATE(CRANE_THETA_S)] = a[2];
    }
    if (J) {
        memset(J, 0, CRANE_NX * CRANE_NX * sizeof(double));
        for (int i = 0; i < CRANE_NQ; i++)
            J[i * CRANE_NX + CRANE_NQ + i] = 1.0;
        for (int j = 0; j < CRANE_NX; j++) {
            /* packed dM column j: 00 01 02 11 12 22 */
            const double m00 = dM[0 * CRANE_NX + j], m01 = dM[1 * CRANE_NX + j], m02 = dM[2 * CRANE_NX + j];
            const double m11 = dM[3 * CRANE_NX + j], m12 = dM[4 * CRANE_NX + j], m22 = dM[5 * CRANE_NX + j];
            double y[3] = {
                db[0 * CRANE_NX + j] - (m00 * a[0] + m01 * a[1] + m02 * a[2]),
                db[1 * CRANE_NX + j] - (m01 * a[0] + m11 * a[1] + m12 * a[2]),
                db[2 * CRANE_NX + j] - (m02 * a[0] + m12 * a[1] + m22 * a[2]),
            };
            chol3_solve(L, y);
            J[CRANE_RATE(CRANE_R_X) * CRANE_NX + j] = y[0];
            J[CRANE_RATE(CRANE_R_Y) * CRANE_NX + j] = y[1];
            J[CRANE_RATE(CRANE_THETA_S) * CRANE_NX + j] = y[2];
        }
    }
    if (Ju) {
        memset(Ju, 0, CRANE_NX * CRANE_NU * sizeof(double));
        for (int k = 0; k < CRANE_NU; k++) {
            Ju[(CRANE_NQ + k) * CRANE_NU + k] = 1.0;
            double y[3] = {dbu[0 * CRANE_NU + k], dbu[1 * CRANE_NU + k], dbu[2 * CRANE_NU + k]};
            chol3_solve(L, y);
            Ju[CRANE_RATE(CRANE_R_X) * CRANE_NU + k] = y[0];
            Ju[CRANE_RATE(CRANE_R_Y) * CRANE_NU + k] = y[1];
            Ju[CRANE_RATE(CRANE_THETA_S) * CRANE_NU + k] = y[2];
        }
    }
    return 0;
}

static void add_force(const crane_params *p, const crane_gen_par *g, const double *x, double b[3])
{
    double dps[3 * CRANE_NX], dvs[3 * CRANE_NX];
    DISPATCH(p->hoist, kin_jac, g, x, dps, dvs);
    int nf = p->hoist == CRANE_HOIST_NONE ? 2 : 3;
    for (int f = 0; f < nf; f++) {
        int j = CRANE_R_X + f;
        b[f] += p->F_s[0] * dps[0 * CRANE_NX + j] + p->F_s[1] * dps[1 * CRANE_NX + j];
    }
}

void crane_spreader(const crane_params *p, const double x[CRANE_NX], double p_s[3], double v_s[3],
                    double *energy)
{
    if (planar_state(p, x, NULL) && x[CRANE_L] > 0.0) {
        /* p_s = (x_v + x_T + r_x, y_v, z_T - w), w = sqrt(l^2 - r_x^2) (every hoist model at theta_s = 0) */
        const double l = x[CRANE_L], r = x[CRANE_R_X], w = sqrt(l * l - r * r);
        const double ps[3] = {x[CRANE_X_V] + x[CRANE_X_T] + r, x[CRANE_Y_V], p->z_T - w};
        const double vs[3] = {x[CRANE_RATE(CRANE_X_V)] + x[CRANE_RATE(CRANE_X_T)] + x[CRANE_RATE(CRANE_R_X)],
                              x[CRANE_RATE(CRANE_Y_V)],
                              (r * x[CRANE_RATE(CRANE_R_X)] - l * x[CRANE_RATE(CRANE_L)]) / w};
        if (p_s) memcpy(p_s, ps, sizeof ps);
        if (v_s) memcpy(v_s, vs, sizeof vs);
        if (energy) *energy = p->m_s * (0.5 * (vs[0] * vs[0] + vs[1] * vs[1] + vs[2] * vs[2]) + p->g * ps[2]);
        return;
    }
    crane_gen_par g;
    gen_par(p, &g);
    double ps[3], vs[3], E;
    DISPATCH(p->hoist, kin, &g, x, ps, vs, &E);
    if (p_s) memcpy(p_s, ps, sizeof ps);
    if (v_s) memcpy(v_s, vs, sizeof vs);
    if (energy) *energy = E;
}

void crane_spreader_jac(const crane_params *p, const double x[CRANE_NX], double *dp_s, double *dv_s)
{
    crane_gen_par g;
    gen_par(p, &g);
    double dps[3 * CRANE_NX], dvs[3 * CRANE_NX];
    DISPATCH(p->hoist, kin_jac, &g, x, dps, dvs);
    if (dp_s) memcpy(dp_s, dps, sizeof dps);
    if (dv_s) memcpy(dv_s, dvs, sizeof dvs);
}

/* crane_rk4's steps from a planar state (planar_state(p, x, u)): every
 * stage stays planar (the zero coordinates and rates get +-0 increments and
 * u and F_s do not change), so each stage's r_x'' is planar_rhs's (planar_acc,
 * the same arithmetic with the constants taken out of the stages) and the
 * rest of its derivative is the state's rates and u. Written out per
 * component (r2, r3, r4: the rates of the stage states y2, y3, y4), the same
 * operations as crane_rk4's loops: the same bits. 0, or 1 when a stage
 * leaves the domain (x may then be partly advanced). */
typedef struct planar_k {
    double hq;         /* the quadratic hoist model's domain l^2 > hq = 0.5 (a^2 + b^2) (others: -inf) */
    double D_r, g;
    double fm;         /* F_x / m_s */
} planar_k;

/* r_x'' at l, r_x, l', r_x' (planar_rhs's); 0, or 1 outside the domain */
static inline int planar_acc(const planar_k *c, double l, double r, double ld, double rd, const double *u, double *acc)
{
    const double l2 = l * l, w2 = l2 - r * r;
    if (!(l > 0.0) || !(w2 > 1e-6 * l2))
        return 1;
    if (!(l2 - c->hq > 0.0)) /* (hq = -inf: no such domain) */
        return 1;
    const double w = sqrt(w2), iw2 = 1.0 / w2;
    const double cor = (ld * ld * r * r * r - 2.0 * ld * rd * l * r * r + rd * rd * l2 * r) * iw2 * iw2;
    double a = -c->D_r * rd - c->g * r / w - u[CRANE_X_V] - u[CRANE_X_T] + u[CRANE_L] * l * r * iw2 - cor;
    a += c->fm;
    *acc = a * w2 / l2;
    return 0;
}

static int rk4_planar(const crane_params *p, double x[CRANE_NX], const double u[CRANE_NU], double dt, long long n)
{
    const planar_k c = {p->hoist == CRANE_HOIST_QUADRATIC ? 0.5 * (p->a * p->a + p->b * p->b) : -INFINITY, p->D_r,
                        p->g, p->F_s[0] / p->m_s};
    const double h2 = 0.5 * dt, h6 = dt / 6.0;
    enum { L = CRANE_L, R = CRANE_R_X, NQ = CRANE_NQ };
    for (long long s = 0; s < n; s++) {
        double r2[NQ], r3[NQ], r4[NQ], A1, A2, A3, A4;
        for (int i = 0; i < CRANE_NU; i++) {
            r2[i] = x[NQ + i] + h2 * u[i];
            r3[i] = r2[i];
            r4[i] = x[NQ + i] + dt * u[i];
        }
        for (int i = R + 1; i < NQ; i++) { /* r_y', theta_s': their derivatives are 0 */
            r2[i] = r3[i] = x[NQ + i] + h2 * 0.0;
            r4[i] = x[NQ + i] + dt * 0.0;
        }
        if (planar_acc(&c, x[L], x[R], x[NQ + L], x[NQ + R], u, &A1))
            return 1;
        r2[R] = x[NQ + R] + h2 * A1;
        if (planar_acc(&c, x[L] + h2 * x[NQ + L], x[R] + h2 * x[NQ + R], r2[L], r2[R], u, &A2))
            return 1;
        r3[R] = x[NQ + R] + h2 * A2;
        if (planar_acc(&c, x[L] + h2 * r2[L], x[R] + h2 * r2[R], r3[L], r3[R], u, &A3))
            return 1;
        r4[R] = x[NQ + R] + dt * A3;
        if (planar_acc(&c, x[L] + dt * r3[L], x[R] + dt * r3[R], r4[L], r4[R], u, &A4))
            return 1;
        for (int i = 0; i < NQ; i++) /* the coordinates (their derivatives: the rates, old ones first) */
            x[i] += h6 * (x[NQ + i] + 2.0 * r2[i] + 2.0 * r3[i] + r4[i]);
        for (int i = 0; i < CRANE_NU; i++)
            x[NQ + i] += h6 * (u[i] + 2.0 * u[i] + 2.0 * u[i] + u[i]);
        x[NQ + R] += h6 * (A1 + 2.0 * A2 + 2.0 * A3 + A4);
        for (int i = R + 1; i < NQ; i++)
            x[NQ + i] += h6 * (0.0 + 2.0 * 0.0 + 2.0 * 0.0 + 0.0);
    }
    return 0;
}

static void rk4_general(const crane_params *p, double x[CRANE_NX], const double u[CRANE_NU], double dt,
                        long long n);
void crane_rk4(const crane_params *p, double x[CRANE_NX], const double u[CRANE_NU], double tau, double h)
{
    if (!(tau > 0.0)) return;
    double steps = ceil(tau / h - 1e-9);
    long long n = steps < 1.0 ? 1 : steps > 1e12 ? (long long)1e12 : (long long)steps; /* (a huge ratio would not fit) */
    double dt = tau / (double)n;
    if (planar_state(p, x, u)) {
        /* the planar fast path; a step leaving the domain is redone below from the start */
        double y[CRANE_NX];
        memcpy(y, x, sizeof y);
        if (!rk4_planar(p, x, u, dt, n))
            return;
        memcpy(x, y, sizeof y);
    }
    rk4_general(p, x, u, dt, n);
}

/* crane_rk4's general steps (every state; its own function, noinline: the planar path's code
 * together, not spread through the general one's; the same operations) */
__attribute__((noinline)) static void rk4_general(const crane_params *p, double x[CRANE_NX], const double u[CRANE_NU],
                                                  double dt, long long n)
{
    double k1[CRANE_NX], k2[CRANE_NX], k3[CRANE_NX], k4[CRANE_NX], y[CRANE_NX];
    for (long long s = 0; s < n; s++) {
        crane_rhs(p, x, u, k1);
        for (int i = 0; i < CRANE_NX; i++) y[i] = x[i] + 0.5 * dt * k1[i];
        crane_rhs(p, y, u, k2);
        for (int i = 0; i < CRANE_NX; i++) y[i] = x[i] + 0.5 * dt * k2[i];
        crane_rhs(p, y, u, k3);
        for (int i = 0; i < CRANE_NX; i++) y[i] = x[i] + dt * k3[i];
        crane_rhs(p, y, u, k4);
        for (int i = 0; i < CRANE_NX; i++)
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

int crane_rhs_dpar(const crane_params *p, const double x[CRANE_NX], const double u[CRANE_NU],
                   double dfdp[CRANE_NX * CRANE_NPAR])
{
    if (domain_check(p, x))
        return 1;
    crane_gen_par g;
    gen_par(p, &g);
    double M[6], b[3], L[6];
    DISPATCH(p->hoist, mb, &g, x, u, M, b);
    if (chol3(M, L))
        return 1;
    memset(dfdp, 0, CRANE_NX * CRANE_NPAR * sizeof *dfdp);
    /* Q_(r_x,r_y) = -m (D_alpha (I - P) + D_r P) r', P = (r r^T + eps^2 I) / (r.r + eps^2)
     * (model/gen/gen_eom.py); Q_theta_s = -I D_theta theta_s' */
    const double rx = x[CRANE_R_X], ry = x[CRANE_R_Y], vx = x[CRANE_RATE(CRANE_R_X)], vy = x[CRANE_RATE(CRANE_R_Y)];
    const double e2 = CRANE_DAMPING_EPS * CRANE_DAMPING_EPS, rr = rx * rx + ry * ry + e2;
    const double Pv[2] = {((rx * rx + e2) * vx + rx * ry * vy) / rr, (rx * ry * vx + (ry * ry + e2) * vy) / rr};
    double col[CRANE_NPAR][3] = {
        {-p->m_s * Pv[0], -p->m_s * Pv[1], 0.0},
        {-p->m_s * (vx - Pv[0]), -p->m_s * (vy - Pv[1]), 0.0},
        {0.0, 0.0, p->hoist == CRANE_HOIST_NONE ? 0.0 : -p->I_s * x[CRANE_RATE(CRANE_THETA_S)]},
    };
    for (int k = 0; k < CRANE_NPAR; k++) {
        chol3_solve(L, col[k]);
        dfdp[CRANE_RATE(CRANE_R_X) * CRANE_NPAR + k] = col[k][0];
        dfdp[CRANE_RATE(CRANE_R_Y) * CRANE_NPAR + k] = col[k][1];
        dfdp[CRANE_RATE(CRANE_THETA_S) * CRANE_NPAR + k] = col[k][2];
    }
    return 0;
}
