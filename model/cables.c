/* cables.c: the four-cable multibody reference model (prefix crane_cables_).
 *
 * What it replaces: the thesis (ch. 6.2.1) checked the MCM against a
 * three-cable ADAMS model because four rigid cables locked ADAMS up. Here the
 * spreader is a free 6-DOF rigid body hung by four ELASTIC cables, so the
 * rotational hoist (ch. 3) and the geometrical extension (ch. 4) come out of
 * the mechanics by themselves: no hoist formula q(l, theta_s) is used.
 *
 * Frames (as model/geom.c and the thesis's local frame): the trolley frame
 * and the spreader are rectangles b x a, body X along the length b, body Y
 * along the width a, corners
 *     1 (-b/2, -a/2)  2 (-b/2, a/2)  3 (b/2, a/2)  4 (b/2, -a/2)
 * (the thesis's A B C D on the trolley, E F G H on the spreader); cable k
 * joins trolley corner k to spreader corner k. The trolley frame sits at
 *     p_T = (x_v + x_T cos theta_v, y_v + x_T sin theta_v, z_T)
 * turned by theta_v about Z. The spreader's centre of mass is the centre of
 * its corner rectangle (a thin plate).
 *
 * State y[CRANE_CABLES_NY], SI:
 *   0..4    motored positions x_v y_v theta_v x_T l (as the MCM)
 *   5..9    their rates
 *   10..12  spreader centre p (global)
 *   13..15  its velocity v (global)
 *   16..19  unit quaternion q = (w, x, y, z), body -> global
 *   20..22  angular velocity omega in the body frame
 * Equations (u: the five motored accelerations):
 *   motored:   positions' = rates, rates' = u
 *   cable k:   A_k = p_T + Rz(theta_v) c_k, B_k = p + R(q) c_k,
 *              d_k = |A_k - B_k|, e_k = (A_k - B_k) / d_k,
 *              T_k = max(0, EA (d_k - l) / l + c (d_k' - l')), T_k = 0 if d_k <= l
 *              with c = zeta sqrt(EA m_s / l) (zeta = cable_damping: the
 *              damping ratio of the spreader's vertical bounce on the four
 *              cables, whose stiffness is 4 EA / l)
 *   m_s v'   = sum T_k e_k - m_s g Z + F_d
 *   I w'     = R^T (sum (B_k - p) x T_k e_k + tau_d) - w x I w
 *   q'       = 1/2 q (x) (0, w)
 * The MCM's empirical damping (thesis eqs 2.26, 2.27; model.md) is applied
 * with the same meaning: with rho = Rz(-theta_v) (p - p_T) the spreader's
 * offset in the vehicle frame and rho' its rate in that (turning) frame,
 *   F_d = -m_s Rz(theta_v) (D_r P + D_alpha (I - P)) rho'_h,  P = rho_h rho_h^T / (|rho_h|^2 + eps^2),
 *   tau_d = -I_s D_theta (omega_z,global - theta_v') Z,
 * so the virtual work matches the MCM's Q_r, Q_alpha and Q_theta.
 *
 * Inertias: I = diag(I_xx, I_yy, I_zz) about the body axes, I_zz = I_s (the
 * thesis's yaw inertia, 50 000 kg m^2, of the fully extended spreader). The
 * thesis gives no usable roll/pitch values (its ADAMS section 6.2.1 quotes
 * about 50 000 and 5 000 kg m^2 for a 1.765 x 4.938 x 0.5 m box, partly
 * illegible), so we take a thin plate: tilt about the long body X axis only
 * sees the width a, I_xx = m_s a^2 / 12 (2 596 kg m^2), and the
 * perpendicular-axis theorem of a plate, I_zz = I_xx + I_yy, gives
 * I_yy = I_s - I_xx (47 404 kg m^2). They only set the (fast, ~50-70 rad/s)
 * tilt modes; the swing and yaw motions the MCM describes do not depend on
 * them to first order.
 *
 * Start (crane_cables_init): the slow coordinates (swing r_x, r_y, yaw
 * theta_s and their rates) from [initial]; the fast ones (height, two tilts)
 * at the quasi-static balance of the cables, so the spreader does not bounce
 * or rock at t = 0, and hangs still when it should.
 *
 * The quaternion is normalised wherever it is used (and at every restart),
 * so its norm drift is harmless. Integration: CVODES BDF (the axial and
 * tilt modes, sqrt(4 EA / (l m_s)) ~ 40-60 rad/s, against swing and yaw at
 * ~1 rad/s), Newton iteration with the dense Jacobian by CVODES's difference
 * quotients, stability-limit detection on. Restarted at every input switch.
 */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "case_impl.h"
#include "cv_impl.h"
#include "crane.h"

/* the radial/tangential damping split blends into D_alpha below this swing
 * radius (as CRANE_DAMPING_EPS in crane.c), m */
#define CABLES_DAMPING_EPS 1e-4

static const double corner_sx[4] = {-1.0, -1.0, 1.0, 1.0}; /* along b */
static const double corner_sy[4] = {-1.0, 1.0, 1.0, -1.0}; /* along a */

static void corner(const crane_params *p, int k, double c[3])
{
    c[0] = corner_sx[k] * 0.5 * p->b;
    c[1] = corner_sy[k] * 0.5 * p->a;
    c[2] = 0.0;
}

void crane_cables_inertia(const crane_params *p, double I[3])
{
    I[0] = p->m_s * p->a * p->a / 12.0;
    I[1] = p->I_s - I[0];
    if (!(I[1] > 0.0)) I[1] = p->m_s * p->b * p->b / 12.0; /* plate estimate if I_s is too small */
    I[2] = p->I_s;
}

double crane_cables_damping_coef(const crane_params *p, double l)
{
    return p->cable_damping * sqrt(p->EA * p->m_s / l);
}

/* rotation matrix (row major) of the normalised quaternion */
static void quat_R(const double *q, double R[9])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
    R[0] = 1.0 - 2.0 * (y * y + z * z);
    R[1] = 2.0 * (x * y - w * z);
    R[2] = 2.0 * (x * z + w * y);
    R[3] = 2.0 * (x * y + w * z);
    R[4] = 1.0 - 2.0 * (x * x + z * z);
    R[5] = 2.0 * (y * z - w * x);
    R[6] = 2.0 * (x * z - w * y);
    R[7] = 2.0 * (y * z + w * x);
    R[8] = 1.0 - 2.0 * (x * x + y * y);
}

static void matvec(const double M[9], const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = M[3 * i] * v[0] + M[3 * i + 1] * v[1] + M[3 * i + 2] * v[2];
}

static void mattvec(const double M[9], const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = M[i] * v[0] + M[3 + i] * v[1] + M[6 + i] * v[2];
}

static void cross(const double a[3], const double b[3], double o[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x;
    o[1] = y;
    o[2] = z;
}

/* trolley frame position and velocity from the motored coordinates */
static void trolley(const crane_params *p, const double *y, double pT[3], double vT[3])
{
    double th = y[CRANE_THETA_V], c = cos(th), s = sin(th), xT = y[CRANE_X_T];
    double dth = y[5 + CRANE_THETA_V], dxT = y[5 + CRANE_X_T];
    pT[0] = y[CRANE_X_V] + xT * c;
    pT[1] = y[CRANE_Y_V] + xT * s;
    pT[2] = p->z_T;
    vT[0] = y[5 + CRANE_X_V] + dxT * c - xT * dth * s;
    vT[1] = y[5 + CRANE_Y_V] + dxT * s + xT * dth * c;
    vT[2] = 0.0;
}

/* Cable forces on the spreader: total force F and moment M about p (global),
 * tensions T[4]. `stat`: no damping term (static stretch only). Returns 1 if
 * the state is outside the model's domain. */
static int cable_forces(const crane_params *p, const double *y, const double R[9], int stat, double F[3],
                        double M[3], double T[4])
{
    const double l = y[CRANE_L], dl = y[5 + CRANE_L], th = y[CRANE_THETA_V], dth = y[5 + CRANE_THETA_V];
    if (!(l > 0.0)) return 1;
    const double c = cos(th), s = sin(th);
    const double k = p->EA / l, cd = stat ? 0.0 : crane_cables_damping_coef(p, l);
    double pT[3], vT[3], wg[3];
    trolley(p, y, pT, vT);
    const double *ps = y + CRANE_CABLES_P, *vs = y + CRANE_CABLES_V;
    matvec(R, y + CRANE_CABLES_W, wg);
    F[0] = F[1] = F[2] = M[0] = M[1] = M[2] = 0.0;
    for (int j = 0; j < 4; j++) {
        double cj[3], rt[3], rb[3], A[3], Ad[3], B[3], Bd[3], wr[3], e[3];
        corner(p, j, cj);
        rt[0] = c * cj[0] - s * cj[1];
        rt[1] = s * cj[0] + c * cj[1];
        rt[2] = 0.0;
        matvec(R, cj, rb);
        cross(wg, rb, wr);
        for (int i = 0; i < 3; i++) {
            A[i] = pT[i] + rt[i];
            B[i] = ps[i] + rb[i];
            Bd[i] = vs[i] + wr[i];
        }
        Ad[0] = vT[0] - dth * rt[1];
        Ad[1] = vT[1] + dth * rt[0];
        Ad[2] = 0.0;
        double d2 = 0.0;
        for (int i = 0; i < 3; i++) {
            e[i] = A[i] - B[i];
            d2 += e[i] * e[i];
        }
        double d = sqrt(d2);
        if (!(d > 1e-9 * l)) return 1;
        double dd = 0.0;
        for (int i = 0; i < 3; i++) {
            e[i] /= d;
            dd += e[i] * (Ad[i] - Bd[i]);
        }
        double stretch = d - l, Tj = 0.0;
        if (stretch > 0.0) {
            Tj = k * stretch + cd * (dd - dl);
            if (Tj < 0.0) Tj = 0.0;
        }
        T[j] = Tj;
        double f[3] = {Tj * e[0], Tj * e[1], Tj * e[2]}, mf[3];
        cross(rb, f, mf);
        for (int i = 0; i < 3; i++) {
            F[i] += f[i];
            M[i] += mf[i];
        }
    }
    return 0;
}

int crane_cables_rhs(const crane_params *p, const double y[CRANE_CABLES_NY], const double u[CRANE_NU],
                     double ydot[CRANE_CABLES_NY], double T[4])
{
    for (int i = 0; i < CRANE_CABLES_NY; i++)
        if (!isfinite(y[i])) return 1;
    double R[9], F[3], M[3], Tl[4];
    quat_R(y + CRANE_CABLES_Q, R);
    if (cable_forces(p, y, R, 0, F, M, Tl)) return 1;
    if (T) memcpy(T, Tl, sizeof Tl);
    const double m = p->m_s;
    F[2] -= m * p->g;
    /* the MCM's empirical swing and yaw damping */
    const double th = y[CRANE_THETA_V], dth = y[5 + CRANE_THETA_V], c = cos(th), s = sin(th);
    double pT[3], vT[3], wg[3];
    trolley(p, y, pT, vT);
    matvec(R, y + CRANE_CABLES_W, wg);
    if (p->D_r != 0.0 || p->D_alpha != 0.0) {
        double dx = y[CRANE_CABLES_P] - pT[0], dy = y[CRANE_CABLES_P + 1] - pT[1];
        double dvx = y[CRANE_CABLES_V] - vT[0], dvy = y[CRANE_CABLES_V + 1] - vT[1];
        double rx = c * dx + s * dy, ry = -s * dx + c * dy;
        /* rate in the turning vehicle frame: Rz^T (v - v_T) - theta_v' Z x rho */
        double rvx = c * dvx + s * dvy + dth * ry, rvy = -s * dvx + c * dvy - dth * rx;
        double n2 = rx * rx + ry * ry + CABLES_DAMPING_EPS * CABLES_DAMPING_EPS;
        double rad = (rx * rvx + ry * rvy) / n2; /* P rho' = rho (rho . rho') / |rho|^2 */
        double fx = -m * (p->D_alpha * rvx + (p->D_r - p->D_alpha) * rad * rx);
        double fy = -m * (p->D_alpha * rvy + (p->D_r - p->D_alpha) * rad * ry);
        F[0] += c * fx - s * fy;
        F[1] += s * fx + c * fy;
    }
    M[2] -= p->I_s * p->D_theta * (wg[2] - dth);
    /* motored coordinates */
    for (int i = 0; i < CRANE_NU; i++) {
        ydot[i] = y[5 + i];
        ydot[5 + i] = u[i];
    }
    for (int i = 0; i < 3; i++) {
        ydot[CRANE_CABLES_P + i] = y[CRANE_CABLES_V + i];
        ydot[CRANE_CABLES_V + i] = F[i] / m;
    }
    /* Euler's equations in the body frame */
    double I[3], Mb[3], Iw[3], wxIw[3];
    crane_cables_inertia(p, I);
    const double *w = y + CRANE_CABLES_W;
    mattvec(R, M, Mb);
    for (int i = 0; i < 3; i++) Iw[i] = I[i] * w[i];
    cross(w, Iw, wxIw);
    for (int i = 0; i < 3; i++) ydot[CRANE_CABLES_W + i] = (Mb[i] - wxIw[i]) / I[i];
    /* q' = 1/2 q (x) (0, w) */
    const double *q = y + CRANE_CABLES_Q;
    ydot[CRANE_CABLES_Q + 0] = 0.5 * (-q[1] * w[0] - q[2] * w[1] - q[3] * w[2]);
    ydot[CRANE_CABLES_Q + 1] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
    ydot[CRANE_CABLES_Q + 2] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
    ydot[CRANE_CABLES_Q + 3] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
    return 0;
}

void crane_cables_tensions(const crane_params *p, const double y[CRANE_CABLES_NY], double T[4])
{
    double R[9], F[3], M[3];
    quat_R(y + CRANE_CABLES_Q, R);
    if (cable_forces(p, y, R, 0, F, M, T)) T[0] = T[1] = T[2] = T[3] = NAN;
}

double crane_cables_energy(const crane_params *p, const double y[CRANE_CABLES_NY])
{
    double I[3], R[9], E = 0.0;
    crane_cables_inertia(p, I);
    quat_R(y + CRANE_CABLES_Q, R);
    const double *v = y + CRANE_CABLES_V, *w = y + CRANE_CABLES_W;
    E += 0.5 * p->m_s * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    E += 0.5 * (I[0] * w[0] * w[0] + I[1] * w[1] * w[1] + I[2] * w[2] * w[2]);
    E += p->m_s * p->g * y[CRANE_CABLES_P + 2];
    const double l = y[CRANE_L], th = y[CRANE_THETA_V], c = cos(th), s = sin(th);
    double pT[3], vT[3];
    trolley(p, y, pT, vT);
    for (int j = 0; j < 4; j++) {
        double cj[3], rb[3], e2 = 0.0;
        corner(p, j, cj);
        matvec(R, cj, rb);
        double A[3] = {pT[0] + c * cj[0] - s * cj[1], pT[1] + s * cj[0] + c * cj[1], pT[2]};
        for (int i = 0; i < 3; i++) {
            double di = A[i] - y[CRANE_CABLES_P + i] - rb[i];
            e2 += di * di;
        }
        double st = sqrt(e2) - l;
        if (st > 0.0) E += 0.5 * p->EA / l * st * st;
    }
    return E;
}

/* Place the spreader at height h below the trolley (offset rho = (r_x, r_y,
 * -h) in the vehicle frame), turned by psi = theta_v + theta_s and tilted by
 * the body-frame rotation vector (tx, ty, 0), with the rates of x0. */
static void place(const crane_params *p, const double x0[CRANE_NX], const double z[3], double y[CRANE_CABLES_NY])
{
    const double h = z[0];
    memset(y, 0, CRANE_CABLES_NY * sizeof *y);
    for (int i = 0; i < CRANE_NU; i++) {
        y[i] = x0[i];
        y[5 + i] = x0[CRANE_NQ + i];
    }
    const double th = x0[CRANE_THETA_V], dth = x0[CRANE_RATE(CRANE_THETA_V)], c = cos(th), s = sin(th);
    const double rx = x0[CRANE_R_X], ry = x0[CRANE_R_Y], drx = x0[CRANE_RATE(CRANE_R_X)],
                 dry = x0[CRANE_RATE(CRANE_R_Y)];
    double pT[3], vT[3];
    trolley(p, y, pT, vT);
    /* the distance to the trolley follows the paid-out length: |rho|' = l' */
    double nr = sqrt(rx * rx + ry * ry + h * h);
    double dh = (nr * x0[CRANE_RATE(CRANE_L)] - rx * drx - ry * dry) / h;
    double rho[3] = {rx, ry, -h};
    /* rate in the global frame: Rz (rho' + theta_v' Z x rho) */
    double rv[3] = {drx - dth * ry, dry + dth * rx, -dh};
    y[CRANE_CABLES_P + 0] = pT[0] + c * rho[0] - s * rho[1];
    y[CRANE_CABLES_P + 1] = pT[1] + s * rho[0] + c * rho[1];
    y[CRANE_CABLES_P + 2] = pT[2] + rho[2];
    y[CRANE_CABLES_V + 0] = vT[0] + c * rv[0] - s * rv[1];
    y[CRANE_CABLES_V + 1] = vT[1] + s * rv[0] + c * rv[1];
    y[CRANE_CABLES_V + 2] = vT[2] + rv[2];
    /* q = q_yaw(psi) (x) q_tilt(tx, ty) */
    const double psi = th + x0[CRANE_THETA_S], tx = z[1], ty = z[2];
    const double ang = sqrt(tx * tx + ty * ty);
    double qt[4] = {1.0, 0.5 * tx, 0.5 * ty, 0.0};
    if (ang > 0.0) {
        double k = sin(0.5 * ang) / ang;
        qt[0] = cos(0.5 * ang);
        qt[1] = k * tx;
        qt[2] = k * ty;
    }
    const double cw = cos(0.5 * psi), sw = sin(0.5 * psi);
    double *q = y + CRANE_CABLES_Q;
    q[0] = cw * qt[0] - sw * qt[3];
    q[1] = cw * qt[1] - sw * qt[2];
    q[2] = cw * qt[2] + sw * qt[1];
    q[3] = cw * qt[3] + sw * qt[0];
    /* spin psi' about the global vertical, in the body frame */
    double R[9], ez[3] = {0.0, 0.0, dth + x0[CRANE_RATE(CRANE_THETA_S)]};
    quat_R(q, R);
    mattvec(R, ez, y + CRANE_CABLES_W);
}

/* Quasi-static balance of the fast (elastic) coordinates at the slow pose
 * (r_x, r_y, theta_s): res[0] = (cable forces + gravity) . (unit vector to
 * the trolley), res[1..2] = the cables' moment about the body X and Y axes,
 * with the static tensions (no damping). */
static int balance(const crane_params *p, const double x0[CRANE_NX], const double z[3], double res[3])
{
    double y[CRANE_CABLES_NY], R[9], F[3], M[3], T[4], Mb[3];
    place(p, x0, z, y);
    quat_R(y + CRANE_CABLES_Q, R);
    if (cable_forces(p, y, R, 1, F, M, T)) return 1;
    F[2] -= p->m_s * p->g;
    const double th = x0[CRANE_THETA_V], c = cos(th), s = sin(th);
    const double rx = x0[CRANE_R_X], ry = x0[CRANE_R_Y];
    double e[3] = {-(c * rx - s * ry), -(s * rx + c * ry), z[0]};
    double n = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    mattvec(R, M, Mb);
    res[0] = (F[0] * e[0] + F[1] * e[1] + F[2] * e[2]) / n;
    res[1] = Mb[0];
    res[2] = Mb[1];
    return 0;
}

/* the four cable lengths at the placement z */
static int lengths(const crane_params *p, const double x0[CRANE_NX], const double z[3], double d[4])
{
    double y[CRANE_CABLES_NY], R[9], pT[3], vT[3];
    place(p, x0, z, y);
    quat_R(y + CRANE_CABLES_Q, R);
    trolley(p, y, pT, vT);
    const double c = cos(y[CRANE_THETA_V]), s = sin(y[CRANE_THETA_V]);
    for (int j = 0; j < 4; j++) {
        double cj[3], rb[3], e2 = 0.0;
        corner(p, j, cj);
        matvec(R, cj, rb);
        double A[3] = {pT[0] + c * cj[0] - s * cj[1], pT[1] + s * cj[0] + c * cj[1], pT[2]};
        for (int i = 0; i < 3; i++) {
            double di = A[i] - y[CRANE_CABLES_P + i] - rb[i];
            e2 += di * di;
        }
        d[j] = sqrt(e2);
        if (!(d[j] > 0.0)) return 1;
    }
    return 0;
}

/* solve the 3x3 system A d = b (Gaussian elimination, partial pivoting) */
static int solve3(double A[9], double b[3])
{
    for (int k = 0; k < 3; k++) {
        int piv = k;
        for (int i = k + 1; i < 3; i++)
            if (fabs(A[3 * i + k]) > fabs(A[3 * piv + k])) piv = i;
        if (!(fabs(A[3 * piv + k]) > 0.0)) return 1;
        if (piv != k) {
            for (int j = 0; j < 3; j++) {
                double t = A[3 * k + j];
                A[3 * k + j] = A[3 * piv + j];
                A[3 * piv + j] = t;
            }
            double t = b[k];
            b[k] = b[piv];
            b[piv] = t;
        }
        for (int i = k + 1; i < 3; i++) {
            double f = A[3 * i + k] / A[3 * k + k];
            for (int j = k; j < 3; j++) A[3 * i + j] -= f * A[3 * k + j];
            b[i] -= f * b[k];
        }
    }
    for (int i = 2; i >= 0; i--) {
        for (int j = i + 1; j < 3; j++) b[i] -= A[3 * i + j] * b[j];
        b[i] /= A[3 * i + i];
    }
    return 0;
}

crane_result crane_cables_init(const crane_params *p, const double x0[CRANE_NX], double y[CRANE_CABLES_NY])
{
    const double l = x0[CRANE_L], r2 = x0[CRANE_R_X] * x0[CRANE_R_X] + x0[CRANE_R_Y] * x0[CRANE_R_Y];
    if (!(l > 0.0) || !(r2 < l * l) || !(p->EA > 0.0)) return CRANE_ERR_INPUT;
    for (int i = 0; i < CRANE_NX; i++)
        if (!isfinite(x0[i])) return CRANE_ERR_INPUT;
    /* Stage 1, geometry: (h, tilt_x, tilt_y) making the four cable lengths
     * closest to the statically stretched length L in least squares
     * (Gauss-Newton; smooth, unlike the tensions, which have a kink at
     * slack). A level spreader that is both swung and turned would have
     * cables differing by centimetres; the tilt takes most of that up.
     * Stage 2, statics: Newton on the balance with a central-difference
     * Jacobian and step halving on the scaled residual. */
    const double L = l * (1.0 + p->m_s * p->g / (4.0 * p->EA)), R = crane_params_R(p);
    const double sn = sin(0.5 * x0[CRANE_THETA_S]);
    double h2 = L * L - r2 - 4.0 * R * R * sn * sn;
    double z[3] = {sqrt(h2 > 0.01 * L * L ? h2 : 0.01 * L * L), 0.0, 0.0};
    const double dz[3] = {1e-7 * l, 1e-7, 1e-7};
    for (int it = 0; it < 50; it++) {
        double d0[4], J[12], A[9] = {0}, g[3] = {0};
        if (lengths(p, x0, z, d0)) return CRANE_ERR_INPUT;
        for (int j = 0; j < 3; j++) {
            double zp[3] = {z[0], z[1], z[2]}, zm[3] = {z[0], z[1], z[2]}, dp[4], dm[4];
            zp[j] += dz[j];
            zm[j] -= dz[j];
            if (lengths(p, x0, zp, dp) || lengths(p, x0, zm, dm)) return CRANE_ERR_INPUT;
            for (int k = 0; k < 4; k++) J[3 * k + j] = (dp[k] - dm[k]) / (2.0 * dz[j]);
        }
        for (int i = 0; i < 3; i++) {
            for (int k = 0; k < 4; k++) g[i] += J[3 * k + i] * (d0[k] - L);
            for (int j = 0; j < 3; j++)
                for (int k = 0; k < 4; k++) A[3 * i + j] += J[3 * k + i] * J[3 * k + j];
        }
        if (solve3(A, g)) return CRANE_ERR_INPUT;
        for (int i = 0; i < 3; i++) z[i] -= g[i];
        if (!(z[0] > 0.0)) return CRANE_ERR_INPUT;
        if (fabs(g[0]) < 1e-14 * l && fabs(g[1]) < 1e-14 && fabs(g[2]) < 1e-14) break;
    }
    const double W = p->m_s * p->g, sc[3] = {1.0 / W, 1.0 / (W * p->b), 1.0 / (W * p->b)};
    double f[3];
    if (balance(p, x0, z, f)) return CRANE_ERR_INPUT;
    double nf = 0.0;
    for (int i = 0; i < 3; i++) nf = fmax(nf, fabs(f[i]) * sc[i]);
    for (int it = 0; it < 60 && nf > 1e-13; it++) {
        double J[9];
        for (int j = 0; j < 3; j++) {
            double zp[3] = {z[0], z[1], z[2]}, zm[3] = {z[0], z[1], z[2]}, fp[3], fm[3];
            zp[j] += dz[j];
            zm[j] -= dz[j];
            if (balance(p, x0, zp, fp) || balance(p, x0, zm, fm)) return CRANE_ERR_INPUT;
            for (int i = 0; i < 3; i++) J[3 * i + j] = (fp[i] - fm[i]) / (2.0 * dz[j]);
        }
        double d[3] = {f[0], f[1], f[2]};
        if (solve3(J, d)) return CRANE_ERR_INPUT;
        double lam = 1.0, zn[3], fn[3], nn = INFINITY;
        for (int k = 0; k < 30; k++, lam *= 0.5) {
            for (int i = 0; i < 3; i++) zn[i] = z[i] - lam * d[i];
            if (!(zn[0] > 0.0) || balance(p, x0, zn, fn)) continue;
            nn = 0.0;
            for (int i = 0; i < 3; i++) nn = fmax(nn, fabs(fn[i]) * sc[i]);
            if (nn < nf) break;
        }
        if (!(nn < nf)) break; /* no more progress: round-off level */
        memcpy(z, zn, sizeof z);
        memcpy(f, fn, sizeof f);
        nf = nn;
    }
    if (!(nf < 1e-9)) return CRANE_ERR_INPUT;
    place(p, x0, z, y);
    return CRANE_OK;
}

void crane_cables_to_mcm(const crane_params *p, const double y[CRANE_CABLES_NY], double x[CRANE_NX],
                         double p_s[3])
{
    memset(x, 0, CRANE_NX * sizeof *x);
    for (int i = 0; i < CRANE_NU; i++) {
        x[i] = y[i];
        x[CRANE_NQ + i] = y[5 + i];
    }
    const double th = y[CRANE_THETA_V], dth = y[5 + CRANE_THETA_V], c = cos(th), s = sin(th);
    double pT[3], vT[3], R[9], wg[3];
    trolley(p, y, pT, vT);
    quat_R(y + CRANE_CABLES_Q, R);
    matvec(R, y + CRANE_CABLES_W, wg);
    double dx = y[CRANE_CABLES_P] - pT[0], dy = y[CRANE_CABLES_P + 1] - pT[1];
    double dvx = y[CRANE_CABLES_V] - vT[0], dvy = y[CRANE_CABLES_V + 1] - vT[1];
    double rx = c * dx + s * dy, ry = -s * dx + c * dy;
    x[CRANE_R_X] = rx;
    x[CRANE_R_Y] = ry;
    x[CRANE_RATE(CRANE_R_X)] = c * dvx + s * dvy + dth * ry;
    x[CRANE_RATE(CRANE_R_Y)] = -s * dvx + c * dvy - dth * rx;
    /* yaw of the spreader's body X axis relative to the trolley frame */
    double ex = c * R[0] + s * R[3], ey = -s * R[0] + c * R[3];
    x[CRANE_THETA_S] = atan2(ey, ex);
    x[CRANE_RATE(CRANE_THETA_S)] = wg[2] - dth;
    if (p_s) memcpy(p_s, y + CRANE_CABLES_P, 3 * sizeof *p_s);
}

/* ------------------------------------------------------------------ */
/* Integration                                                         */
/* ------------------------------------------------------------------ */
struct crane_cables_sim {
    SUNContext ctx;
    void *cv;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
    crane_params par;
    double u[CRANE_NU];
    const crane_case *motion; /* spline inputs, or NULL */
    long nsteps, nrhs, njac;
    char err[CRANE_CV_ERRLEN];
};

static void sim_error(crane_cables_sim *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->err, sizeof s->err, fmt, ap);
    va_end(ap);
}

static void inputs_at(const crane_cables_sim *s, double t, double u[CRANE_NU])
{
    memcpy(u, s->u, sizeof s->u);
    if (s->motion) {
        int have[CRANE_NU];
        double pos[CRANE_NU], vel[CRANE_NU], acc[CRANE_NU];
        case_motion_eval(s->motion, t, have, pos, vel, acc);
        for (int i = 0; i < CRANE_NU; i++)
            if (have[i]) u[i] = acc[i];
    }
}

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
    crane_cables_sim *s = data;
    double u[CRANE_NU];
    inputs_at(s, t, u);
    s->nrhs++;
    return crane_cables_rhs(&s->par, N_VGetArrayPointer(y), u, N_VGetArrayPointer(ydot), NULL) ? 1 : 0;
}

void crane_cables_sim_free(crane_cables_sim *s)
{
    if (!s) return;
    if (s->cv) CVodeFree(&s->cv);
    if (s->LS) SUNLinSolFree(s->LS);
    if (s->A) SUNMatDestroy(s->A);
    if (s->y) N_VDestroy(s->y);
    if (s->ctx) SUNContext_Free(&s->ctx);
    rtg_free(s);
}

crane_cables_sim *crane_cables_sim_create(const crane_params *p, double rtol, double atol)
{
    crane_cables_sim *s = rtg_calloc(1, sizeof *s);
    if (!s) return NULL;
    s->par = *p;
    if (SUNContext_Create(NULL, &s->ctx)) goto fail;
    s->y = N_VNew_Serial(CRANE_CABLES_NY, s->ctx);
    if (!s->y) goto fail;
    {
        /* a valid placeholder state: hanging still at l = 10 m */
        double x0[CRANE_NX] = {0};
        x0[CRANE_L] = 10.0;
        if (crane_cables_init(p, x0, N_VGetArrayPointer(s->y))) N_VConst(0.0, s->y);
    }
    s->cv = CVodeCreate(CV_BDF, s->ctx);
    if (!s->cv) goto fail;
    if (CVodeInit(s->cv, cv_rhs, 0.0, s->y)) goto fail;
    if (CVodeSetErrHandlerFn(s->cv, crane_cv_errhandler, s->err)) goto fail;
    if (CVodeSStolerances(s->cv, rtol, atol)) goto fail;
    if (CVodeSetUserData(s->cv, s)) goto fail;
    s->A = SUNDenseMatrix(CRANE_CABLES_NY, CRANE_CABLES_NY, s->ctx);
    if (!s->A) goto fail;
    s->LS = SUNLinSol_Dense(s->y, s->A, s->ctx);
    if (!s->LS) goto fail;
    if (CVodeSetLinearSolver(s->cv, s->LS, s->A)) goto fail; /* no JacFn: difference quotients */
    if (CVodeSetMaxNumSteps(s->cv, 2000000)) goto fail;
    if (CVodeSetStabLimDet(s->cv, SUNTRUE)) goto fail;
    return s;
fail:
    crane_cables_sim_free(s);
    return NULL;
}

const char *crane_cables_sim_error(const crane_cables_sim *s) { return s->err; }
long crane_cables_sim_nsteps(const crane_cables_sim *s) { return s->nsteps; }
long crane_cables_sim_nrhs(const crane_cables_sim *s) { return s->nrhs; }
long crane_cables_sim_njac(const crane_cables_sim *s) { return s->njac; }

static const char *hint(int flag)
{
    switch (flag) {
    case CV_TOO_MUCH_WORK: return "too many steps: loosen [sim] rtol/atol or shorten the run";
    case CV_TOO_MUCH_ACC: return "the tolerances are below machine precision: loosen [sim] rtol/atol";
    case CV_ERR_FAILURE:
    case CV_CONV_FAILURE:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
        return "the state probably left the model's domain (a cable of zero length or a non-finite state): "
               "check the inputs and the initial state";
    default: return "check the inputs and tolerances";
    }
}

static crane_result cv_fail(crane_cables_sim *s, int flag, double t, const char *where)
{
    char detail[512];
    snprintf(detail, sizeof detail, "%s", s->err);
    sim_error(s, "CVODES (cables model) failed at t = %.6g s%s: %s (%s)%s%s", t, where,
              crane_cv_flag_text(flag, (char[64]){0}), hint(flag), detail[0] ? "; CVODES said: " : "", detail);
    return CRANE_ERR_SOLVER;
}

static void normalise_q(double *y)
{
    double *q = y + CRANE_CABLES_Q;
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; i++) q[i] /= n;
}

/* restart at t0 from y0 with inputs u, stop at t1 */
static crane_result restart(crane_cables_sim *s, double t0, const double *y0, double t1)
{
    double *yv = N_VGetArrayPointer(s->y);
    memcpy(yv, y0, CRANE_CABLES_NY * sizeof *yv);
    normalise_q(yv);
    int flag = CVodeReInit(s->cv, t0, s->y);
    if (!flag) flag = CVodeSetStopTime(s->cv, t1);
    if (flag) return cv_fail(s, flag, t0, " (restart)");
    return CRANE_OK;
}

/* counters of the current (re)start, added to the totals */
static void count_steps(crane_cables_sim *s)
{
    long nst = 0, nje = 0;
    CVodeGetNumSteps(s->cv, &nst);
    CVodeGetNumJacEvals(s->cv, &nje);
    s->nsteps += nst;
    s->njac += nje;
}

crane_result crane_cables_sim_propagate(crane_cables_sim *s, const double y0[CRANE_CABLES_NY],
                                        const double u[CRANE_NU], double tau, int nsamp, double *ys)
{
    s->err[0] = '\0';
    if (!(tau > 0.0) || !isfinite(tau)) {
        sim_error(s, "segment duration must be positive and finite, got %g s", tau);
        return CRANE_ERR_INPUT;
    }
    if (nsamp < 1) nsamp = 1;
    memcpy(s->u, u, sizeof s->u);
    s->motion = NULL;
    crane_result rc = restart(s, 0.0, y0, tau);
    if (rc) return rc;
    for (int j = 1; j <= nsamp; j++) {
        double tout = j == nsamp ? tau : tau * j / nsamp, t;
        int flag = CVode(s->cv, tout, s->y, &t, CV_NORMAL);
        if (flag < 0) {
            count_steps(s);
            return cv_fail(s, flag, t, "");
        }
        memcpy(ys + (size_t)(j - 1) * CRANE_CABLES_NY, N_VGetArrayPointer(s->y), CRANE_CABLES_NY * sizeof *ys);
    }
    count_steps(s);
    return CRANE_OK;
}

/* ---- simulation of a case --------------------------------------------- */


static int emit(crane_cables_sim *s, crane_cables_sample_fn fn, void *user, double t, const double *y)
{
    crane_cables_sample smp;
    memset(&smp, 0, sizeof smp);
    smp.s.t = t;
    crane_cables_to_mcm(&s->par, y, smp.s.x, smp.s.p_s);
    inputs_at(s, t, smp.s.u);
    crane_cables_tensions(&s->par, y, smp.T);
    memcpy(smp.y, y, sizeof smp.y);
    return fn(user, &smp);
}

crane_result crane_cables_simulate_case(const crane_case *c, crane_cables_sample_fn fn, void *user, char *err,
                                        size_t errlen, crane_cables_stats *stats)
{
    const crane_simopts *so = &c->sim;
    if (so->method != CRANE_METHOD_CVODES) {
        snprintf(err, errlen, "[sim] method = %s is not available for [crane] model = cables (stiff: use cvodes)", so->method == CRANE_METHOD_RK4 ? "rk4" : "erk");
        return CRANE_ERR_INPUT;
    }
    double y[CRANE_CABLES_NY];
    if (crane_cables_init(&c->params, c->x0, y)) {
        snprintf(err, errlen, "no static equilibrium stretch for the [initial] state (check [initial] and "
                 "[crane] cable_EA)");
        return CRANE_ERR_INPUT;
    }
    crane_cables_sim *s = crane_cables_sim_create(&c->params, so->rtol, so->atol);
    if (!s) {
        snprintf(err, errlen, "out of memory creating the integrator");
        return CRANE_ERR_NOMEM;
    }
    double *sw = NULL;
    int m = case_switch_times(c, &sw);
    if (m < 0) {
        crane_cables_sim_free(s);
        snprintf(err, errlen, "out of memory");
        return CRANE_ERR_NOMEM;
    }
    s->motion = c->motion ? c : NULL;
    crane_result rc = CRANE_OK;
    double ta = 0.0;
    long iout = 1;
    for (int i = 0; i < CRANE_NU; i++) s->u[i] = case_profile_at(&c->inputs[i], 0.5 * sw[0]);
    if (emit(s, fn, user, 0.0, y)) goto done;
    for (int w = 0; w < m; w++) {
        double tb = sw[w];
        if (!(tb > ta + 1e-12)) continue;
        for (int i = 0; i < CRANE_NU; i++) s->u[i] = case_profile_at(&c->inputs[i], 0.5 * (ta + tb));
        if ((rc = restart(s, ta, y, tb))) break;
        for (;;) {
            double tout = iout * so->dt_out;
            int is_out = tout <= tb + 1e-9 * so->dt_out;
            double target = is_out ? (tout < tb ? tout : tb) : tb, tret;
            int flag = CVode(s->cv, target, s->y, &tret, CV_NORMAL);
            if (flag < 0) {
                count_steps(s);
                rc = cv_fail(s, flag, tret, "");
                goto done;
            }
            memcpy(y, N_VGetArrayPointer(s->y), sizeof y);
            if (is_out) {
                if (emit(s, fn, user, tout < tb ? tout : tb, y)) {
                    count_steps(s);
                    goto done;
                }
                iout++;
            }
            if (!is_out || target >= tb) break;
        }
        count_steps(s);
        ta = tb;
    }
done:
    if (rc) snprintf(err, errlen, "%s", s->err);
    if (stats) {
        stats->nsteps = s->nsteps;
        stats->nrhs = s->nrhs;
        stats->njac = s->njac;
    }
    rtg_free(sw);
    crane_cables_sim_free(s);
    return rc;
}

void crane_cables_csv_header(FILE *f)
{
    fputs("t,x_v,y_v,theta_v,x_T,l,r_x,r_y,theta_s,x_s,y_s,z_s,v_x_T,a_x_T,v_l,a_l,T1,T2,T3,T4\n", f);
}

void crane_cables_csv_row(FILE *f, const crane_cables_sample *smp)
{
    const crane_sample *s = &smp->s;
    fprintf(f, "%.6f", s->t);
    for (int i = 0; i < CRANE_NQ; i++) fprintf(f, ",%.9g", s->x[i]);
    for (int i = 0; i < 3; i++) fprintf(f, ",%.9g", s->p_s[i]);
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g", s->x[CRANE_RATE(CRANE_X_T)], s->u[CRANE_X_T], s->x[CRANE_RATE(CRANE_L)],
            s->u[CRANE_L]);
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g\n", smp->T[0], smp->T[1], smp->T[2], smp->T[3]);
}
