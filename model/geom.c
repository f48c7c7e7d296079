/* geom.c: geometry of the four-cable spreader suspension (thesis ch. 3, 4).
 *
 * Frame and data. Origin at the trolley centre P, X along the trolley and
 * spreader length b, Y along their width a, Z up (the thesis's local frame,
 * Appendix I: the diagonal PC makes the angle atan(a/b) with X). Trolley
 * corners, at z = 0:
 *     A(-b/2, -a/2)  B(-b/2, a/2)  C(b/2, a/2)  D(b/2, -a/2)
 * and the spreader corners E F G H hang from A B C D by four cables of
 * length l; in the body frame of the spreader they sit at the same (x, y).
 * At rest the spreader centre is Q = (0, 0, -l). R = sqrt(a^2 + b^2)/2 is
 * the half diagonal. SI units, radians.
 *
 * Translation (eqs 3.6-3.10): the spreader is moved horizontally by
 * (r cos alpha, r sin alpha) and, the four cables staying parallel, rises
 * by h_t = l - sqrt(l^2 - r^2): Q' = (r cos alpha, r sin alpha, -l cos psi),
 * sin psi = r / l. n = (P - Q') / l is the unit vector up the cables.
 *
 * Rotation (eqs 3.12-3.17, Appendix III, IV). The diagonal cables A-E and
 * C-G keep their length l and the centre moves from Q' along Q'P to Q''.
 * Writing w = A - P (= E' - Q'), u = E'' - Q'' and Q'' = P - rho n, the
 * two cable conditions |A - E''| = |C - G''| = l (G'' = Q'' - u) are
 *     (u - w) . n = 0,   rho^2 + |u - w|^2 = l^2,   |u| = |w| = R,
 * so u is w turned about the axis n by some angle phi (Rodrigues):
 *     u(phi) = w cos phi + (n x w) sin phi + n (n . w)(1 - cos phi)
 * and, with w_perp the part of w normal to n (|w_perp| = R sin Phi, Phi the
 * thesis's angle between PQ' and PC, eq 3.11),
 *     q = |Q'Q''| = l - sqrt(l^2 - 4 |w_perp|^2 sin^2(phi/2))        (3.17)
 *     h_r = q cos psi                                                 (3.12)
 * This is the thesis's eq 3.17 (its angle beta has sin beta = sin Phi sin
 * phi) written without the split into the two "parts of rotation".
 * theta_s is the angle from the horizontal projection of E'G' (that is, w)
 * to that of E''G'' (u), counter-clockwise seen from above:
 *     theta_s(phi) = atan2(z . (w x u), w . u).
 * It is 0 at phi = 0 and +-90 deg where w . u = 0, i.e. at
 *     phi = +-phi_90,  cos phi_90 = -(n . w)^2 / |w_perp|^2,
 * where 4 |w_perp|^2 sin^2(phi_90/2) = 2 R^2, so q = l - sqrt(l^2 - 2R^2)
 * whatever r and alpha (eq 3.20). d theta_s / d phi has the sign of
 *     g(phi) = n_z R^2 - (n . w) u_z(phi),
 * positive for small swings; where g > 0 on [-phi_90, phi_90] the map
 * phi -> theta_s is a strictly increasing bijection onto [-90, 90] deg and
 * theta_s -> phi is found by a safeguarded Newton iteration (Newton steps
 * inside a bisection bracket that always contains the root). g > 0 for every
 * alpha when psi < 45 deg (r < l / sqrt 2); beyond, the check is done for
 * the given alpha and the pose is rejected when it fails.
 *
 * Geometrical extension (ch. 4). The centre Q'' and its diagonal E''G'' are
 * those of the construction above. e_i = l - |K_i S_i''| for cable i from
 * trolley corner K_i to spreader corner S_i'' (eq 4.49): e_i < 0 where the
 * chord is longer than l (the cable must stretch), e_i > 0 where shorter.
 *   Method [a] (eqs 4.25-4.49): three cables keep length l, the fourth takes
 *   the whole extension. The ch. 3 construction is made on the diagonal
 *   whose two cables are both exact: relaxed D (the thesis's choice) or B,
 *   on A-C (the E''G'' and Q'' above); relaxed A or C, on B-D (F''H'' and
 *   its own Q'', theta_s measured on F''H''). The exact corner of the other
 *   diagonal (F'' for relaxed D) is where the circle of points at distances
 *   a and b from the diagonal's ends meets the sphere of radius l about its
 *   trolley corner; the relaxed corner is its mirror in Q''. (Relaxing D or
 *   B against A or C differs by 2.6% at theta_s = -10 deg for r = 3 m,
 *   alpha = 45 deg, l = 10 m, the figure of thesis 4.3.5.)
 *   Of the two circle-sphere roots, the one reached continuously from
 *   theta_s = 0 is taken: the pose is followed from 0 to theta_s in steps of
 *   at most 1 deg, each step taking the root nearest the previous one (a
 *   rule of thumb such as "the root towards the turned corner" picks the
 *   folded branch in extreme poses).
 *   Method [b] (section 4.2.2): centre Q'' (of the A-C construction, the
 *   centre of the thesis's datum, method [a] relaxing D) and the rigid
 *   rectangular shape are kept; the orientation (3 angles) minimises
 *   S = sum e_i^2. The thesis used a two-level grid search; here NLopt's LD_LBFGS with the exact
 *   gradient: the problem is smooth, unconstrained (wide box bounds only)
 *   and three-dimensional, so a quasi-Newton method with an analytic
 *   gradient converges in about ten evaluations. Three details make it
 *   converge tightly: (1) the residuals are evaluated relative to the start
 *   pose without cancellation (see b_resid), so S is smooth to round-off
 *   relative to its variation; (2) S is scaled to 1 and the angles to the
 *   scale max|e| / R, so NLopt sees an O(1) problem whatever the size of
 *   the extension; (3) the result is checked, and if need be polished, by
 *   Gauss-Newton steps on the residuals until |grad S| <= 1e-12 of its
 *   scale (measured: the polish moves e by under 1e-11 m over the
 *   thesis's range).
 *   It is started from each of the four method [a] poses and the smallest
 *   S kept. The averaged extension is the thesis's delta = sqrt(sum e_i^2)
 *   (eqs 4.68-4.70), which equals |e| for a method [a] pose, so delta_b <=
 *   |e_a| by construction for relaxed B and D (same centre); the RMS is
 *   delta / 2.
 *   Cable load (eq 4.71): F = E A e / l, E = 72 GPa, A = pi d^2 / 4,
 *   d = 0.024 m.
 * Worked example (thesis 4.3.6: r = 3 m, alpha = 45 deg, l = 10 m,
 * theta_s = -23 deg: 0.0034 m, 11.05 kN), with these conventions: delta =
 * 0.003371 m, F = 10.98 kN. 11.05 kN means the thesis's delta was 0.003392
 * m; its grid search can only find a value at or above the minimum. With
 * theta_s = +23 deg (the other sense, or a and b swapped) delta = 0.003279
 * m, which does not round to 0.0034.
 */
#include <float.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <string.h>

#include "crane.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ------------------------------------------------------------------ */
/* small vector helpers                                                */
/* ------------------------------------------------------------------ */
static double dot3(const double x[3], const double y[3])
{
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
}

static void cross3(const double x[3], const double y[3], double out[3])
{
    double t0 = x[1] * y[2] - x[2] * y[1];
    double t1 = x[2] * y[0] - x[0] * y[2];
    double t2 = x[0] * y[1] - x[1] * y[0];
    out[0] = t0;
    out[1] = t1;
    out[2] = t2;
}

static double norm3(const double x[3])
{
    return sqrt(dot3(x, x));
}

static double dist3(const double x[3], const double y[3])
{
    double d[3] = {x[0] - y[0], x[1] - y[1], x[2] - y[2]};
    return norm3(d);
}

/* body-frame (x, y) of corner i: A/E, B/F, C/G, D/H */
static void corner_xy(double a, double b, int i, double c[3])
{
    static const double sx[4] = {-1.0, -1.0, 1.0, 1.0};
    static const double sy[4] = {-1.0, 1.0, 1.0, -1.0};
    c[0] = sx[i] * 0.5 * b;
    c[1] = sy[i] * 0.5 * a;
    c[2] = 0.0;
}

/* ------------------------------------------------------------------ */
/* closed forms                                                        */
/* ------------------------------------------------------------------ */
double crane_geom_R(double a, double b)
{
    return 0.5 * hypot(a, b);
}

/* l - sqrt(l^2 - m2) without cancellation; NaN when m2 > l^2 */
static double hoist_of(double l, double m2)
{
    double s = l * l - m2;
    if (s < 0.0)
        return NAN;
    return m2 / (l + sqrt(s));
}

double crane_geom_q_quadratic(double R, double l, double theta_s)
{
    double k = 2.0 * theta_s / M_PI;
    return hoist_of(l, 2.0 * R * R) * k * k;
}

double crane_geom_q_r0(double R, double l, double theta_s)
{
    double s = sin(0.5 * theta_s);
    return hoist_of(l, 4.0 * R * R * s * s);
}

double crane_geom_cable_area(void)
{
    return M_PI * CRANE_GEOM_CABLE_D * CRANE_GEOM_CABLE_D / 4.0;
}

double crane_geom_cable_load(double e, double l)
{
    return CRANE_GEOM_CABLE_E * crane_geom_cable_area() * e / l;
}

/* ------------------------------------------------------------------ */
/* the construction of ch. 3                                           */
/* ------------------------------------------------------------------ */
/* Everything about a pose that does not depend on phi. */
typedef struct frame {
    double R;
    double Qp[3];   /* Q' */
    double n[3];    /* unit vector from Q' to P */
    double w[3];    /* A - P */
    double nxw[3];  /* n x w */
    double wn;      /* n . w */
    double wperp2;  /* |w - (n . w) n|^2 */
    double phi90;   /* phi where theta_s = 90 deg */
} frame;

/* the frame of the construction on diagonal idx: 0 for A-C (E''G''), 1 for B-D (F''H'') */
static void frame_init(frame *f, const crane_geom_pose *p, int idx)
{
    double lz = sqrt(p->l * p->l - p->r * p->r);
    f->R = crane_geom_R(p->a, p->b);
    f->Qp[0] = p->r * cos(p->alpha);
    f->Qp[1] = p->r * sin(p->alpha);
    f->Qp[2] = -lz;
    for (int k = 0; k < 3; k++)
        f->n[k] = -f->Qp[k] / p->l;
    corner_xy(p->a, p->b, idx, f->w);
    cross3(f->n, f->w, f->nxw);
    f->wn = dot3(f->n, f->w);
    f->wperp2 = f->R * f->R - f->wn * f->wn;
    double c = -f->wn * f->wn / f->wperp2;
    f->phi90 = (c >= -1.0) ? acos(c) : NAN;
}

/* u = w turned about n by phi (Rodrigues) */
static void rotate_w(const frame *f, const double w[3], const double nxw[3], double wn, double phi,
                     double u[3])
{
    double c = cos(phi), s = sin(phi);
    for (int k = 0; k < 3; k++)
        u[k] = w[k] * c + nxw[k] * s + f->n[k] * wn * (1.0 - c);
}

/* theta_s(phi) and its derivative */
static double theta_of_phi(const frame *f, double phi, double *dtheta)
{
    double u[3], du[3], wu[3], wdu[3];
    rotate_w(f, f->w, f->nxw, f->wn, phi, u);
    cross3(f->n, u, du);
    cross3(f->w, u, wu);
    cross3(f->w, du, wdu);
    double N = wu[2], D = dot3(f->w, u);
    double dN = wdu[2], dD = dot3(f->w, du);
    if (dtheta)
        *dtheta = (dN * D - N * dD) / (N * N + D * D);
    return atan2(N, D);
}

/* min of g(phi) = n_z R^2 - (n.w) u_z(phi) over [-phi90, phi90]; g is
 * A + B cos phi + C sin phi */
static double g_min(const frame *f)
{
    /* u_z = wn n_z (1 - cos phi) + (n x w)_z sin phi  (w_z = 0) */
    double A = f->n[2] * f->R * f->R - f->wn * f->wn * f->n[2];
    double B = f->wn * f->wn * f->n[2];
    double C = -f->wn * f->nxw[2];
    double h = f->phi90;
    double gmin = fmin(A + B * cos(h) + C * sin(h), A + B * cos(h) - C * sin(h));
    /* interior extremum of B cos + C sin: at atan2(C, B) (max) and +pi (min) */
    double pmin = atan2(C, B) + M_PI;
    if (pmin > M_PI)
        pmin -= 2.0 * M_PI;
    if (fabs(pmin) <= h)
        gmin = fmin(gmin, A - hypot(B, C));
    return gmin;
}

crane_result crane_geom_check(const crane_geom_pose *p, const char **field, char *why, size_t whylen)
{
    const char *fld = NULL;
    char buf[160] = "";
    if (!(isfinite(p->a) && p->a > 0.0)) {
        fld = "a";
        snprintf(buf, sizeof buf, "width must be a positive number (got %g)", p->a);
    } else if (!(isfinite(p->b) && p->b > 0.0)) {
        fld = "b";
        snprintf(buf, sizeof buf, "length must be a positive number (got %g)", p->b);
    } else if (!(isfinite(p->l) && p->l > 0.0)) {
        fld = "l";
        snprintf(buf, sizeof buf, "cable length must be a positive number (got %g)", p->l);
    } else if (!(isfinite(p->r) && p->r >= 0.0)) {
        fld = "r";
        snprintf(buf, sizeof buf, "swing r must be a number >= 0 (got %g)", p->r);
    } else if (!(p->r < p->l)) {
        fld = "r";
        snprintf(buf, sizeof buf, "swing r = %g m must be less than the cable length l = %g m", p->r,
                 p->l);
    } else if (!isfinite(p->alpha)) {
        fld = "alpha";
        snprintf(buf, sizeof buf, "swing direction must be a finite number");
    } else if (!(isfinite(p->theta_s) && fabs(p->theta_s) <= 0.5 * M_PI * (1.0 + 1e-15))) {
        fld = "theta_s";
        snprintf(buf, sizeof buf, "rotation must be within +-90 deg (got %g deg)",
                 p->theta_s * 180.0 / M_PI);
    } else {
        double R = crane_geom_R(p->a, p->b);
        if (!(p->l * p->l > 2.0 * R * R)) {
            fld = "l";
            snprintf(buf, sizeof buf,
                     "cable length l = %g m is too short for the rotation: it must exceed "
                     "sqrt(2) R = %.6g m",
                     p->l, sqrt(2.0) * R);
        } else {
            frame f;
            frame_init(&f, p, 0);
            if (!(f.wperp2 > f.wn * f.wn) || !(g_min(&f) > 0.0)) {
                fld = "r";
                snprintf(buf, sizeof buf,
                         "swing r = %g m at alpha = %g deg is too large for the rotation "
                         "construction (swing angle %.3g deg; below 45 deg always works)",
                         p->r, p->alpha * 180.0 / M_PI, asin(p->r / p->l) * 180.0 / M_PI);
            }
        }
    }
    if (field)
        *field = fld;
    if (why && whylen)
        snprintf(why, whylen, "%s", buf);
    return fld ? CRANE_ERR_INPUT : CRANE_OK;
}

/* theta_s -> phi on [-phi90, phi90], theta increasing: safeguarded Newton */
static double solve_phi(const frame *f, double theta)
{
    double lo = -f->phi90, hi = f->phi90;
    if (theta >= 0.5 * M_PI)
        return hi;
    if (theta <= -0.5 * M_PI)
        return lo;
    double x = theta; /* exact for r = 0 */
    if (!(x > lo && x < hi))
        x = 0.5 * (lo + hi);
    for (int it = 0; it < 200; it++) {
        double d;
        double fx = theta_of_phi(f, x, &d) - theta;
        if (fx == 0.0)
            return x;
        if (fx < 0.0)
            lo = x;
        else
            hi = x;
        double xn = x - fx / d;
        if (!(d > 0.0) || !(xn > lo && xn < hi))
            xn = 0.5 * (lo + hi);
        if (fabs(xn - x) <= 4.0 * DBL_EPSILON * fmax(1.0, fabs(x)) || hi - lo <= 4.0 * DBL_EPSILON) {
            x = xn;
            break;
        }
        x = xn;
    }
    return x;
}

/* The construction on diagonal idx (0: A-E and C-G exact, 1: B-F and D-H
 * exact), theta_s measured on that diagonal; out->E, out->G are its corners
 * (E'' G'' or F'' H''). The pose must have passed crane_geom_check (which
 * checks the A-C diagonal); -1 if the B-D one is outside its domain. */
static int hoist_diag(const crane_geom_pose *p, int idx, crane_geom_hoist *out)
{
    memset(out, 0, sizeof *out);
    frame f;
    frame_init(&f, p, idx);
    if (idx != 0 && (!(f.wperp2 > f.wn * f.wn) || !(g_min(&f) > 0.0)))
        return -1;
    double phi = (p->theta_s == 0.0) ? 0.0 : solve_phi(&f, p->theta_s);
    double s = sin(0.5 * phi);
    double q = hoist_of(p->l, 4.0 * f.wperp2 * s * s);
    if (!isfinite(q))
        return -1;
    double rho = p->l - q;
    double u[3];
    rotate_w(&f, f.w, f.nxw, f.wn, phi, u);
    out->phi = phi;
    out->psi = asin(p->r / p->l);
    out->h_t = hoist_of(p->l, p->r * p->r);
    out->q = q;
    out->h_r = q * (-f.Qp[2] / p->l);
    for (int k = 0; k < 3; k++) {
        out->Q[k] = -rho * f.n[k];
        out->E[k] = out->Q[k] + u[k];
        out->G[k] = out->Q[k] - u[k];
    }
    return 0;
}

crane_result crane_geom_hoist_exact(const crane_geom_pose *p, crane_geom_hoist *out)
{
    memset(out, 0, sizeof *out);
    if (crane_geom_check(p, NULL, NULL, 0) != CRANE_OK)
        return CRANE_ERR_INPUT;
    return hoist_diag(p, 0, out) == 0 ? CRANE_OK : CRANE_ERR_INPUT;
}

/* ------------------------------------------------------------------ */
/* method [a]                                                          */
/* ------------------------------------------------------------------ */
/* The two points Y with |Y - X1| = d1, |Y - X2| = d2 (X1, X2 the ends of a
 * spreader diagonal about Qc, |X2 - X1| = 2R, d1^2 + d2^2 = 4R^2: a circle
 * about the diagonal) and |Y - K| = l (a sphere about the trolley corner).
 * Returns 0, or -1 when the sphere misses the circle. */
static int circle_sphere(const double X1[3], const double X2[3], const double Qc[3], double R,
                         double d1, double d2, const double K[3], double l, double Y[2][3])
{
    double e[3] = {X2[0] - X1[0], X2[1] - X1[1], X2[2] - X1[2]};
    double ne = norm3(e);
    for (int k = 0; k < 3; k++)
        e[k] /= ne;
    double t = (d1 * d1 - d2 * d2) / (4.0 * R); /* foot of Y on the diagonal, from Qc */
    double rc = sqrt(fmax(d1 * d1 - (t + R) * (t + R), 0.0));
    /* orthonormal p1, p2 normal to e: p1 from the axis least aligned with e */
    double ax[3] = {0.0, 0.0, 0.0};
    int kmin = 0;
    for (int k = 1; k < 3; k++)
        if (fabs(e[k]) < fabs(e[kmin]))
            kmin = k;
    ax[kmin] = 1.0;
    double p1[3], p2[3];
    cross3(e, ax, p1);
    double np1 = norm3(p1);
    for (int k = 0; k < 3; k++)
        p1[k] /= np1;
    cross3(e, p1, p2);
    /* |V + rc (cos psi p1 + sin psi p2)|^2 = l^2 with V = Qc + t e - K */
    double V[3];
    for (int k = 0; k < 3; k++)
        V[k] = Qc[k] + t * e[k] - K[k];
    double a1 = dot3(V, p1), a2 = dot3(V, p2);
    double kap = (l * l - dot3(V, V) - rc * rc) / (2.0 * rc);
    double hyp = hypot(a1, a2);
    if (!(hyp > 0.0) || !(fabs(kap) <= hyp))
        return -1;
    double base = atan2(a2, a1), half = acos(kap / hyp);
    for (int j = 0; j < 2; j++) {
        double ps = base + (j ? half : -half);
        for (int k = 0; k < 3; k++)
            Y[j][k] = Qc[k] + t * e[k] + rc * (cos(ps) * p1[k] + sin(ps) * p2[k]);
    }
    return 0;
}

/* Of two candidates, the one nearer prev; -1 when the choice is not clear
 * (the nearer one not within half the distance of the other) */
static int pick_nearer(const double Y[2][3], const double prev[3], double out[3])
{
    double d0 = dist3(Y[0], prev), d1 = dist3(Y[1], prev);
    int j = d1 < d0;
    double dn = j ? d1 : d0, df = j ? d0 : d1;
    memcpy(out, Y[j], 3 * sizeof(double));
    return (dn <= 0.5 * df) ? 0 : -1;
}

static void ext_finish(const crane_geom_pose *p, crane_geom_ext *out)
{
    double s2 = 0.0, sa = 0.0, mx = 0.0;
    for (int i = 0; i < 4; i++) {
        double K[3];
        corner_xy(p->a, p->b, i, K);
        out->e[i] = p->l - dist3(K, out->corner[i]);
        s2 += out->e[i] * out->e[i];
        sa += fabs(out->e[i]);
        mx = fmax(mx, fabs(out->e[i]));
    }
    out->delta = sqrt(s2);
    out->rms = 0.5 * out->delta;
    out->mean_abs = 0.25 * sa;
    out->max_abs = mx;
}

/* Method [a] corners S[4][3] at the pose p, each two-way choice made
 * nearest to the corners S held on entry (the pose a little before).
 * Returns 0, -1 (no configuration), -2 (choice not clear: smaller step). */
static int a_step(const crane_geom_pose *p, int relaxed, double S[4][3], double Q[3])
{
    /* the diagonal with both cables exact: corners d0, d0 + 2 */
    int d0 = (relaxed == CRANE_GEOM_BF || relaxed == CRANE_GEOM_DH) ? 0 : 1;
    crane_geom_hoist h;
    if (hoist_diag(p, d0, &h) != 0)
        return -1;
    double R = crane_geom_R(p->a, p->b);
    double prev[4][3], Y[2][3];
    memcpy(prev, S, sizeof prev);
    memcpy(Q, h.Q, sizeof h.Q);
    memcpy(S[d0], h.E, sizeof h.E);
    memcpy(S[d0 + 2], h.G, sizeof h.G);
    /* the relaxed cable's diagonal partner keeps its cable: it lies on the
     * circle about the exact diagonal. Sides E-F = a, F-G = b, G-H = a, H-E = b. */
    int ex = (relaxed + 2) % 4;
    double side_next = (ex % 2 == 0) ? p->a : p->b; /* |S_ex - S_ex+1| */
    double side_prev = (ex % 2 == 0) ? p->b : p->a; /* |S_ex - S_ex-1| */
    double dd0 = ((ex + 1) % 4 == d0) ? side_next : side_prev;
    double dd1 = ((ex + 1) % 4 == d0 + 2) ? side_next : side_prev;
    double K[3];
    corner_xy(p->a, p->b, ex, K);
    if (circle_sphere(S[d0], S[d0 + 2], h.Q, R, dd0, dd1, K, p->l, Y) != 0)
        return -1;
    if (pick_nearer(Y, prev[ex], S[ex]) != 0)
        return -2;
    for (int k = 0; k < 3; k++)
        S[relaxed][k] = 2.0 * h.Q[k] - S[ex][k];
    return 0;
}

/* Method [a] follows the pose continuously from theta_s = 0 (where F'' = F'
 * and so on) to the requested theta_s in steps of at most 1 deg, taking at
 * each step the root nearest the previous corners: the two-way choices of
 * the construction are made by continuity, not by a rule of thumb, which in
 * extreme poses (large swing and rotation on short cables) picks the wrong
 * branch. */
crane_result crane_geom_ext_a(const crane_geom_pose *p, int relaxed, crane_geom_ext *out)
{
    memset(out, 0, sizeof *out);
    if (relaxed < 0 || relaxed > 3 || crane_geom_check(p, NULL, NULL, 0) != CRANE_OK)
        return CRANE_ERR_INPUT;
    int n = (int)ceil(fabs(p->theta_s) / (M_PI / 180.0));
    for (int attempt = 0; attempt < 3; attempt++, n *= 4) {
        if (n < 1)
            n = 1;
        double S[4][3], Q[3];
        double lz = sqrt(p->l * p->l - p->r * p->r);
        for (int i = 0; i < 4; i++) {
            corner_xy(p->a, p->b, i, S[i]);
            S[i][0] += p->r * cos(p->alpha);
            S[i][1] += p->r * sin(p->alpha);
            S[i][2] = -lz;
        }
        int rc = 0;
        for (int k = 1; k <= n && rc == 0; k++) {
            crane_geom_pose pk = *p;
            pk.theta_s = (k == n) ? p->theta_s : p->theta_s * k / n;
            rc = a_step(&pk, relaxed, S, Q);
        }
        if (rc == -1)
            return CRANE_ERR_INPUT;
        if (rc == 0) {
            memcpy(out->corner, S, sizeof S);
            memcpy(out->Q, Q, sizeof out->Q);
            ext_finish(p, out);
            return CRANE_OK;
        }
    }
    return CRANE_ERR_INPUT;
}

/* ------------------------------------------------------------------ */
/* method [b]                                                          */
/* ------------------------------------------------------------------ */
typedef struct bdata {
    const crane_geom_pose *p;
    double Q[3];
    double body[4][3]; /* S_i - Q'' in the reference (method [a]) pose */
    double K[4][3];
    double v0[4][3];   /* K_i - S_i'' in the reference pose */
    double L0[4];      /* |v0_i| */
    double e0[4];      /* l - L0_i */
    double scale;  /* 1 / S at the start: NLopt sees S of order 1 ... */
    double xscale; /* ... and angles y = x / xscale of order 1: xscale = max|e| / R */
    int nevals;
} bdata;

/* Rot = Rz(x2) Ry(x1) Rx(x0): M = Rot - I, computed without cancellation
 * (cos x - 1 = -2 sin^2(x/2)), and the three partial derivatives of Rot */
static void rot_zyx(const double *x, double M[3][3], double dR[3][3][3])
{
    double c[3], s[3], cm1[3];
    for (int k = 0; k < 3; k++) {
        double h = sin(0.5 * x[k]);
        c[k] = cos(x[k]);
        s[k] = sin(x[k]);
        cm1[k] = -2.0 * h * h;
    }
    /* E = R - I of each elementary rotation */
    double Ex[3][3] = {{0, 0, 0}, {0, cm1[0], -s[0]}, {0, s[0], cm1[0]}};
    double Ey[3][3] = {{cm1[1], 0, s[1]}, {0, 0, 0}, {-s[1], 0, cm1[1]}};
    double Ez[3][3] = {{cm1[2], -s[2], 0}, {s[2], cm1[2], 0}, {0, 0, 0}};
    double Rx[3][3] = {{1, 0, 0}, {0, c[0], -s[0]}, {0, s[0], c[0]}};
    double Ry[3][3] = {{c[1], 0, s[1]}, {0, 1, 0}, {-s[1], 0, c[1]}};
    double Rz[3][3] = {{c[2], -s[2], 0}, {s[2], c[2], 0}, {0, 0, 1}};
    double dRx[3][3] = {{0, 0, 0}, {0, -s[0], -c[0]}, {0, c[0], -s[0]}};
    double dRy[3][3] = {{-s[1], 0, c[1]}, {0, 0, 0}, {-c[1], 0, -s[1]}};
    double dRz[3][3] = {{-s[2], -c[2], 0}, {c[2], -s[2], 0}, {0, 0, 0}};
    /* (I + Ez)(I + Ey)(I + Ex) - I = Ez + Ey + Ex + Ez Ey + (I + Ez)(I + Ey) Ex - Ex
     * evaluated as Ez + Ey + Ez Ey + Rz Ry Ex */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double zy = 0.0, zyx = 0.0;
            for (int k = 0; k < 3; k++)
                zy += Ez[i][k] * Ey[k][j];
            for (int k = 0; k < 3; k++) {
                double rzry = 0.0;
                for (int m = 0; m < 3; m++)
                    rzry += Rz[i][m] * Ry[m][k];
                zyx += rzry * Ex[k][j];
            }
            M[i][j] = Ez[i][j] + Ey[i][j] + zy + zyx;
        }
    if (!dR)
        return;
    const double(*fz[3])[3] = {Rz, Rz, dRz};
    const double(*fy[3])[3] = {Ry, dRy, Ry};
    const double(*fx[3])[3] = {dRx, Rx, Rx};
    for (int m = 0; m < 3; m++) {
        double ZY[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                ZY[i][j] = fz[m][i][0] * fy[m][0][j] + fz[m][i][1] * fy[m][1][j] +
                           fz[m][i][2] * fy[m][2][j];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                dR[m][i][j] = ZY[i][0] * fx[m][0][j] + ZY[i][1] * fx[m][1][j] + ZY[i][2] * fx[m][2][j];
    }
}

static void mat_vec(double M[3][3], const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2];
}

/* Residuals e_i = l - |K_i - Q'' - Rot(x) body_i| and J[i][m] = d e_i / d x_m.
 * With dc = (Rot - I) body_i the corner's move from the reference pose and
 * v = v0 - dc, e_i = e0_i + dc . (2 v0 - dc) / (L0 + |v|): no difference of
 * nearly equal lengths is formed, so S(x) is smooth to round-off relative to
 * its variation, which NLopt's line searches need near the minimum. */
static void b_resid(const bdata *d, const double *x, double e[4], double J[4][3])
{
    double M[3][3], dR[3][3][3];
    rot_zyx(x, M, J ? dR : NULL);
    for (int i = 0; i < 4; i++) {
        double dc[3], v[3], t[3];
        mat_vec(M, d->body[i], dc);
        for (int k = 0; k < 3; k++) {
            v[k] = d->v0[i][k] - dc[k];
            t[k] = 2.0 * d->v0[i][k] - dc[k];
        }
        double L = norm3(v);
        e[i] = d->e0[i] + dot3(dc, t) / (d->L0[i] + L);
        if (J) {
            /* d e / d x_m = (v / L) . d(Rot body) / d x_m */
            for (int m = 0; m < 3; m++) {
                double dcm[3];
                mat_vec(dR[m], d->body[i], dcm);
                J[i][m] = dot3(v, dcm) / L;
            }
        }
    }
}

/* NLopt's objective: S = sum_i e_i^2 times d->scale, as a function of the
 * scaled angles y = x / d->xscale, and its gradient in y */
static double b_objective(unsigned n, const double *y, double *grad, void *data)
{
    (void)n;
    bdata *d = data;
    d->nevals++;
    double x[3] = {y[0] * d->xscale, y[1] * d->xscale, y[2] * d->xscale};
    double e[4], J[4][3];
    b_resid(d, x, e, grad ? J : NULL);
    double S = 0.0;
    for (int i = 0; i < 4; i++)
        S += e[i] * e[i];
    if (grad)
        for (int m = 0; m < 3; m++) {
            grad[m] = 0.0;
            for (int i = 0; i < 4; i++)
                grad[m] += 2.0 * e[i] * J[i][m] * d->scale * d->xscale;
        }
    return S * d->scale;
}

/* S at unscaled angles x (times d->scale) */
static double b_S(bdata *d, const double *x)
{
    double e[4];
    b_resid(d, x, e, NULL);
    return (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]) * d->scale;
}

/* One Gauss-Newton step x += dx, (J^T J) dx = -J^T e, by Cramer's rule.
 * Returns |J^T e| before the step (half the gradient of S). */
static double b_gauss_newton(const bdata *d, double *x)
{
    double e[4], J[4][3], A[3][3] = {{0}}, g[3] = {0};
    b_resid(d, x, e, J);
    for (int i = 0; i < 4; i++)
        for (int m = 0; m < 3; m++) {
            g[m] += J[i][m] * e[i];
            for (int k = 0; k < 3; k++)
                A[m][k] += J[i][m] * J[i][k];
        }
    double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                 A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                 A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    if (!(fabs(det) > 0.0))
        return norm3(g);
    for (int c = 0; c < 3; c++) {
        double M[3][3];
        memcpy(M, A, sizeof M);
        for (int r = 0; r < 3; r++)
            M[r][c] = -g[r];
        double dc = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                    M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                    M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
        x[c] += dc / det;
    }
    return norm3(g);
}

/* Method [b] started from the pose ref */
static crane_result b_from(const crane_geom_pose *p, const crane_geom_ext *ref_, crane_geom_ext *out)
{
    const crane_geom_ext ref = *ref_;
    memset(out, 0, sizeof *out);
    bdata d;
    memset(&d, 0, sizeof d);
    d.p = p;
    d.scale = 1.0;
    memcpy(d.Q, ref.Q, sizeof d.Q);
    for (int i = 0; i < 4; i++) {
        corner_xy(p->a, p->b, i, d.K[i]);
        for (int k = 0; k < 3; k++) {
            d.body[i][k] = ref.corner[i][k] - ref.Q[k];
            d.v0[i][k] = d.K[i][k] - ref.corner[i][k];
        }
        d.L0[i] = norm3(d.v0[i]);
        d.e0[i] = p->l - d.L0[i];
    }
    double x[3] = {0.0, 0.0, 0.0};
    double R = crane_geom_R(p->a, p->b);
    d.xscale = 1.0;
    /* A pose whose method [a] extension is at round-off (alpha = 0 or 90
     * deg, theta_s = 0) is its own least-squares solution. */
    if (ref.max_abs > 64.0 * DBL_EPSILON * p->l) {
        d.scale = 1.0 / b_S(&d, x);
        d.xscale = ref.max_abs / R;
        nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, 3);
        if (!opt)
            return CRANE_ERR_NOMEM;
        double y[3] = {0.0, 0.0, 0.0}, fmin_ = 0.0;
        double bnd = 1.0 / d.xscale; /* 1 rad, away from the Ry = pi/2 singularity */
        double lb[3] = {-bnd, -bnd, -bnd}, ub[3] = {bnd, bnd, bnd};
        nlopt_set_lower_bounds(opt, lb);
        nlopt_set_upper_bounds(opt, ub);
        nlopt_set_min_objective(opt, b_objective, &d);
        nlopt_set_xtol_abs1(opt, 1e-12); /* in y: 1e-12 of the angle scale */
        nlopt_set_maxeval(opt, 1000);
        nlopt_result res = nlopt_optimize(opt, y, &fmin_);
        nlopt_destroy(opt);
        for (int k = 0; k < 3; k++)
            x[k] = y[k] * d.xscale;
        out->nlopt_status = (int)res;
        out->evals = d.nevals;
        if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED)
            return CRANE_ERR_SOLVER;
        /* Check, and polish if need be, with Gauss-Newton steps on the
         * residuals (linear convergence at a rate of about |e| / l), which
         * work on the gradient rather than on S. The tolerance on |grad S|
         * is 1e-12 of its scale 4 R max|e|, or its round-off floor, about
         * 4 R eps l, whichever is larger. */
        double gtol = fmax(1e-12 * 4.0 * R * ref.max_abs, 64.0 * DBL_EPSILON * 4.0 * R * p->l);
        double S_nl = b_S(&d, x);
        double S_eps = 8.0 * sqrt(S_nl) * 16.0 * DBL_EPSILON * p->l * sqrt(d.scale);
        int it = 0;
        for (; it < 100; it++) {
            double xs[3], dx[3];
            memcpy(xs, x, sizeof xs);
            double g = 2.0 * b_gauss_newton(&d, x);
            if (g <= gtol) {
                memcpy(x, xs, sizeof xs); /* converged: keep the point measured */
                break;
            }
            /* damp the step while S grows beyond its round-off */
            double S_old = b_S(&d, xs);
            for (int k = 0; k < 3; k++)
                dx[k] = x[k] - xs[k];
            for (int h = 0; h < 40 && b_S(&d, x) > S_old * (1.0 + 1e-12) + S_eps; h++)
                for (int k = 0; k < 3; k++) {
                    dx[k] *= 0.5;
                    x[k] = xs[k] + dx[k];
                }
        }
        out->polish_steps = it;
        double e4[4], J4[4][3], gr[3] = {0, 0, 0};
        b_resid(&d, x, e4, J4);
        for (int m = 0; m < 3; m++)
            for (int i = 0; i < 4; i++)
                gr[m] += 2.0 * e4[i] * J4[i][m];
        out->grad_norm = norm3(gr);
        /* the polish must converge without raising S above NLopt's value */
        if (!(out->grad_norm <= gtol) || !(b_S(&d, x) <= S_nl * (1.0 + 1e-12) + S_eps))
            return CRANE_ERR_SOLVER;
    } else {
        out->nlopt_status = (int)NLOPT_SUCCESS;
    }
    double M[3][3];
    rot_zyx(x, M, NULL);
    memcpy(out->Q, d.Q, sizeof d.Q);
    for (int i = 0; i < 4; i++) {
        double dc[3];
        mat_vec(M, d.body[i], dc);
        for (int k = 0; k < 3; k++)
            out->corner[i][k] = ref.corner[i][k] + dc[k];
    }
    memcpy(out->angles, x, sizeof out->angles);
    ext_finish(p, out);
    return CRANE_OK;
}

crane_result crane_geom_ext_b(const crane_geom_pose *p, crane_geom_ext *out)
{
    /* Start from the orientation of each of the four method [a] poses and
     * keep the smallest S: in the physical range all four runs end at the
     * same minimum, in extreme poses (large swing and rotation on short
     * cables) they guard against a local minimum near a poor start. */
    crane_result rc = CRANE_ERR_INPUT, rci;
    memset(out, 0, sizeof *out);
    if (crane_geom_check(p, NULL, NULL, 0) != CRANE_OK)
        return CRANE_ERR_INPUT;
    crane_geom_hoist h;
    if (hoist_diag(p, 0, &h) != 0)
        return CRANE_ERR_INPUT;
    int evals = 0;
    for (int k = 0; k < 4; k++) {
        crane_geom_ext ref, res;
        if (crane_geom_ext_a(p, k, &ref) != CRANE_OK)
            continue;
        /* relaxing A or C puts the centre where the B-D construction does:
         * keep the orientation, move it to the centre Q'' method [b] keeps */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 3; j++)
                ref.corner[i][j] += h.Q[j] - ref.Q[j];
        memcpy(ref.Q, h.Q, sizeof h.Q);
        ext_finish(p, &ref);
        rci = b_from(p, &ref, &res);
        evals += res.evals;
        if (rci == CRANE_ERR_NOMEM)
            return rci;
        if (rci != CRANE_OK) {
            if (rc != CRANE_OK)
                rc = rci;
            continue;
        }
        if (rc != CRANE_OK || res.delta < out->delta)
            *out = res;
        rc = CRANE_OK;
    }
    out->evals = evals;
    return rc;
}
