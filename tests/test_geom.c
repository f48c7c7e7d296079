/* test_geom: the suspension geometry of model/geom.c (thesis ch. 3, 4).
 *
 * Data: a = 1.765 m, b = 4.938 m (R = 2.622 m), SI units; angles in degrees
 * in this file only. Each case is numbered and says what it covers; the
 * exact construction is checked against invariants computed here from the
 * corner coordinates (an independent formulation), against the closed forms
 * where they hold (r = 0; theta_s = +-90 deg), and for its symmetries.
 * Tolerances: 1e-12 m for identities, stated where looser. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define DEG (M_PI / 180.0)

static const double A_W = 1.765, B_L = 4.938;
#include "check.h"

static crane_geom_pose pose(double l, double r, double alpha_deg, double theta_deg)
{
    crane_geom_pose p = {A_W, B_L, l, r, alpha_deg * DEG, theta_deg * DEG};
    return p;
}

static double q_of(double l, double r, double alpha_deg, double theta_deg)
{
    crane_geom_pose p = pose(l, r, alpha_deg, theta_deg);
    crane_geom_hoist h;
    if (crane_geom_hoist_exact(&p, &h) != CRANE_OK)
        return NAN;
    return h.q;
}

static double dist(const double x[3], const double y[3])
{
    return sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) +
                (x[2] - y[2]) * (x[2] - y[2]));
}

static void trolley_corner(int i, double K[3])
{
    static const double sx[4] = {-1, -1, 1, 1}, sy[4] = {-1, 1, 1, -1};
    K[0] = sx[i] * B_L / 2;
    K[1] = sy[i] * A_W / 2;
    K[2] = 0.0;
}

static double delta_b(double l, double r, double alpha_deg, double theta_deg)
{
    crane_geom_pose p = pose(l, r, alpha_deg, theta_deg);
    crane_geom_ext e;
    if (crane_geom_ext_b(&p, &e) != CRANE_OK)
        return NAN;
    return e.delta;
}

static double e_a(double l, double r, double alpha_deg, double theta_deg, int relaxed)
{
    crane_geom_pose p = pose(l, r, alpha_deg, theta_deg);
    crane_geom_ext e;
    if (crane_geom_ext_a(&p, relaxed, &e) != CRANE_OK)
        return NAN;
    return e.e[relaxed];
}

int main(void)
{
    const double R = crane_geom_R(A_W, B_L);
    const double ls[] = {3.75, 4.0, 6.0, 8.0, 10.0};
    const double rs[] = {0.5, 1.0, 1.5, 2.0, 2.5};
    const double als[] = {0, 10, 20, 30, 45, 60, 70, 89, 90, 135, 200, 250, 315};
    const int nl = 5, nr = 5, nal = 13;

    /* 1. R = sqrt(a^2 + b^2)/2 = 2.622 m; rotation needs l > sqrt(2) R = 3.708 m */
    CHECK(fabs(R - 2.6219777) < 1e-6, "R = %.9f", R);

    /* 2. r = 0: the exact hoist equals l - sqrt(l^2 - 4R^2 sin^2(theta/2)) to 1e-12 m */
    {
        double worst = 0.0;
        for (int il = 0; il < nl; il++)
            for (int ia = 0; ia < nal; ia++)
                for (double th = -90; th <= 90; th += 2.5) {
                    double q = q_of(ls[il], 0.0, als[ia], th);
                    double c = ls[il] - sqrt(ls[il] * ls[il] - 4 * R * R * pow(sin(th * DEG / 2), 2));
                    worst = fmax(worst, fabs(q - c));
                    CHECK(fabs(q - crane_geom_q_r0(R, ls[il], th * DEG)) <= 1e-12,
                          "r=0 l=%g alpha=%g theta=%g: q=%.15g closed form %.15g", ls[il], als[ia], th,
                          q, crane_geom_q_r0(R, ls[il], th * DEG));
                }
        CHECK(worst <= 1e-12, "r = 0: largest |q - closed form| = %.3g m", worst);
        printf("2. r = 0: largest |q_exact - q_r0| = %.3g m\n", worst);
    }

    /* 3. theta_s = +-90 deg: q = l - sqrt(l^2 - 2R^2) whatever r, alpha (eq 3.20) */
    {
        double worst = 0.0;
        int n = 0;
        for (int il = 0; il < nl; il++)
            for (int ir = 0; ir < nr; ir++)
                for (int ia = 0; ia < nal; ia++)
                    for (int sg = -1; sg <= 1; sg += 2) {
                        crane_geom_pose p = pose(ls[il], rs[ir], als[ia], sg * 90.0);
                        if (crane_geom_check(&p, NULL, NULL, 0) != CRANE_OK)
                            continue; /* swing above 45 deg on short cables */
                        double q = q_of(ls[il], rs[ir], als[ia], sg * 90.0);
                        double c = ls[il] - sqrt(ls[il] * ls[il] - 2 * R * R);
                        worst = fmax(worst, fabs(q - c));
                        n++;
                        CHECK(fabs(q - c) <= 1e-12, "theta=%d l=%g r=%g alpha=%g: q=%.15g, want %.15g",
                              sg * 90, ls[il], rs[ir], als[ia], q, c);
                    }
        CHECK(n > 500, "only %d poses at +-90 deg", n);
        printf("3. theta = +-90 deg: %d poses, largest |q - (l - sqrt(l^2 - 2R^2))| = %.3g m\n", n, worst);
    }

    /* 4. the construction itself, checked from the corners: |A E''| = |C G''| = l,
     *    |Q'' E''| = |Q'' G''| = R, Q'' on the segment Q'P at distance q from Q',
     *    theta_s the angle between the horizontal projections of E''G'' and E'G',
     *    h_r = q cos psi, h_t = l - sqrt(l^2 - r^2) */
    {
        double worst_len = 0.0, worst_ang = 0.0;
        for (int il = 0; il < nl; il++)
            for (int ir = 0; ir < nr; ir++)
                for (int ia = 0; ia < nal; ia++)
                    for (double th = -90; th <= 90; th += 7.5) {
                        double l = ls[il], r = rs[ir];
                        crane_geom_pose p = pose(l, r, als[ia], th);
                        crane_geom_hoist h;
                        if (crane_geom_check(&p, NULL, NULL, 0) != CRANE_OK)
                            continue;
                        CHECK(crane_geom_hoist_exact(&p, &h) == CRANE_OK, "hoist failed");
                        double A[3], C[3];
                        trolley_corner(0, A);
                        trolley_corner(2, C);
                        double Qp[3] = {r * cos(p.alpha), r * sin(p.alpha), -sqrt(l * l - r * r)};
                        double err = fmax(fabs(dist(A, h.E) - l), fabs(dist(C, h.G) - l));
                        err = fmax(err, fabs(dist(h.Q, h.E) - R));
                        err = fmax(err, fabs(dist(h.Q, h.G) - R));
                        double P[3] = {0, 0, 0};
                        /* on the segment: |Q'Q''| + |Q''P| = |Q'P| = l */
                        err = fmax(err, fabs(dist(Qp, h.Q) + dist(h.Q, P) - l));
                        err = fmax(err, fabs(dist(Qp, h.Q) - h.q));
                        err = fmax(err, fabs(h.h_r - h.q * sqrt(l * l - r * r) / l));
                        err = fmax(err, fabs(h.h_t - (l - sqrt(l * l - r * r))));
                        worst_len = fmax(worst_len, err);
                        double dx = h.G[0] - h.E[0], dy = h.G[1] - h.E[1];
                        double ang = atan2(dy, dx) - atan2(C[1] - A[1], C[0] - A[0]);
                        ang = atan2(sin(ang), cos(ang));
                        worst_ang = fmax(worst_ang, fabs(ang - p.theta_s));
                        CHECK(err <= 1e-12 && fabs(ang - p.theta_s) <= 1e-12,
                              "construction l=%g r=%g alpha=%g theta=%g: length err %.3g, angle err %.3g",
                              l, r, als[ia], th, err, ang - p.theta_s);
                    }
        printf("4. construction invariants: largest length error %.3g m, angle error %.3g rad\n",
               worst_len, worst_ang);
    }

    /* 5. symmetries that map the trolley rectangle and its diagonal AC (the one
     *    the construction keeps exact) onto themselves: the half turn about Z,
     *    q(alpha + 180) = q(alpha); the reflection in the line y = x, which swaps
     *    a and b and turns theta_s over: q(a, b, alpha, theta) = q(b, a, 90 -
     *    alpha, -theta). (The reflection y -> -y maps AC to BD, so the
     *    construction is not symmetric under theta -> -theta for r > 0.) */
    for (int il = 1; il < nl; il++)
        for (int ir = 0; ir < nr; ir++)
            for (int ia = 0; ia < nal; ia++)
                for (double th = -80; th <= 80; th += 20) {
                    double q = q_of(ls[il], rs[ir], als[ia], th);
                    if (isnan(q))
                        continue;
                    double q1 = q_of(ls[il], rs[ir], als[ia] + 180, th);
                    crane_geom_pose p = pose(ls[il], rs[ir], 90 - als[ia], -th);
                    p.a = B_L;
                    p.b = A_W;
                    crane_geom_hoist h;
                    CHECK(crane_geom_hoist_exact(&p, &h) == CRANE_OK, "hoist");
                    CHECK(fabs(q - q1) <= 1e-12 && fabs(q - h.q) <= 1e-12,
                          "symmetry l=%g r=%g alpha=%g theta=%g: %.15g %.15g %.15g", ls[il], rs[ir],
                          als[ia], th, q, q1, h.q);
                }

    /* 6. quadratic approximation (eq 3.21): zero at 0, exact at +-90 deg; its
     *    small-angle coefficient against the exact r = 0 one, R^2/(2l) per rad^2
     *    (model.md: about 19% lower at l = 10, 15% higher at l = 4) */
    for (int il = 0; il < nl; il++) {
        double l = ls[il];
        CHECK(crane_geom_q_quadratic(R, l, 0.0) == 0.0, "quadratic at 0");
        CHECK(fabs(crane_geom_q_quadratic(R, l, M_PI / 2) - (l - sqrt(l * l - 2 * R * R))) <= 1e-12,
              "quadratic at 90 deg, l=%g", l);
    }
    {
        double k10 = (R * R / 20.0) / (4 / (M_PI * M_PI) * (10 - sqrt(100 - 2 * R * R)));
        double k4 = (R * R / 8.0) / (4 / (M_PI * M_PI) * (4 - sqrt(16 - 2 * R * R)));
        printf("6. small-angle coefficient exact/quadratic: %.4f at l = 10 m, %.4f at l = 4 m\n", k10, k4);
        CHECK(k10 > 1.15 && k10 < 1.25 && k4 > 0.8 && k4 < 0.9, "coefficients %g %g", k10, k4);
        /* numerically, the construction's curvature at theta = 0 for r = 0 */
        double h = 1e-3;
        double c = q_of(10, 0, 0, h / DEG) / (h * h);
        CHECK(fabs(c - R * R / 20.0) < 1e-6, "curvature %.9g vs %.9g", c, R * R / 20.0);
    }

    /* 7. extension zero (1e-12 m) for alpha = 0, 90 (180, 270) deg at any
     *    theta_s and for theta_s = 0 at any alpha, both methods, every relaxed cable */
    {
        double worst = 0.0;
        const double zal[] = {0, 90, 180, 270};
        for (int il = 0; il < nl; il++)
            for (int ir = 0; ir < nr; ir++) {
                for (int ia = 0; ia < 4; ia++)
                    for (double th = -30; th <= 30; th += 5) {
                        crane_geom_pose p = pose(ls[il], rs[ir], zal[ia], th);
                        crane_geom_ext e;
                        for (int k = 0; k < 4; k++) {
                            CHECK(crane_geom_ext_a(&p, k, &e) == CRANE_OK, "ext_a");
                            worst = fmax(worst, e.max_abs);
                        }
                        CHECK(crane_geom_ext_b(&p, &e) == CRANE_OK, "ext_b");
                        worst = fmax(worst, e.max_abs);
                        CHECK(worst <= 1e-12, "alpha=%g l=%g r=%g theta=%g: |e| = %.3g", zal[ia],
                              ls[il], rs[ir], th, worst);
                    }
                for (int ia = 0; ia < nal; ia++) {
                    crane_geom_pose p = pose(ls[il], rs[ir], als[ia], 0.0);
                    crane_geom_ext e;
                    for (int k = 0; k < 4; k++) {
                        CHECK(crane_geom_ext_a(&p, k, &e) == CRANE_OK, "ext_a");
                        worst = fmax(worst, e.max_abs);
                    }
                    CHECK(crane_geom_ext_b(&p, &e) == CRANE_OK, "ext_b");
                    worst = fmax(worst, e.max_abs);
                }
            }
        CHECK(worst <= 1e-12, "zero-extension poses: largest |e| = %.3g m", worst);
        printf("7. zero-extension poses: largest |e| = %.3g m\n", worst);
    }

    /* 8. the extension grows with r and |theta_s| and falls with l (thesis
     *    ranges: 6 <= l <= 10, 0.5 <= r <= 2.5 (and 3), 1 <= alpha <= 89 deg,
     *    0 < |theta| <= 30 deg), for |e_a| (relaxed D) and delta_b */
    {
        const double mal[] = {10, 30, 45, 60, 80};
        for (int ia = 0; ia < 5; ia++)
            for (int sg = -1; sg <= 1; sg += 2)
                for (double th = 5; th <= 30; th += 5) {
                    double t = sg * th;
                    for (double r = 0.5; r < 3.0; r += 0.5) {
                        CHECK(fabs(e_a(10, r + 0.5, mal[ia], t, 3)) > fabs(e_a(10, r, mal[ia], t, 3)),
                              "|e_a| not growing with r at r=%g alpha=%g theta=%g", r, mal[ia], t);
                        CHECK(delta_b(10, r + 0.5, mal[ia], t) > delta_b(10, r, mal[ia], t),
                              "delta_b not growing with r at r=%g alpha=%g theta=%g", r, mal[ia], t);
                    }
                    CHECK(fabs(e_a(10, 2, mal[ia], t + sg * 2.5, 3)) > fabs(e_a(10, 2, mal[ia], t, 3)),
                          "|e_a| not growing with |theta| at alpha=%g theta=%g", mal[ia], t);
                    CHECK(delta_b(10, 2, mal[ia], t + sg * 2.5) > delta_b(10, 2, mal[ia], t),
                          "delta_b not growing with |theta| at alpha=%g theta=%g", mal[ia], t);
                    for (double l = 6; l < 10; l += 1) {
                        CHECK(fabs(e_a(l + 1, 2, mal[ia], t, 3)) < fabs(e_a(l, 2, mal[ia], t, 3)),
                              "|e_a| not falling with l at l=%g alpha=%g theta=%g", l, mal[ia], t);
                        CHECK(delta_b(l + 1, 2, mal[ia], t) < delta_b(l, 2, mal[ia], t),
                              "delta_b not falling with l at l=%g alpha=%g theta=%g", l, mal[ia], t);
                    }
                }
    }

    /* 9. method [b]'s averaged value never exceeds method [a]'s (any relaxed
     *    cable), its residual is a local minimum of sum e^2 (fixed-seed random
     *    small turns of the spreader about Q'' never lower it), and its
     *    gradient is at round-off */
    {
        srand(12345);
        double worst_ratio = 0.0, worst_grad = 0.0;
        int n = 0;
        for (int il = 1; il < nl; il++)
            for (int ir = 0; ir < nr; ir++)
                for (int ia = 0; ia < nal; ia++)
                    for (double th = -30; th <= 30; th += 6) {
                        crane_geom_pose p = pose(ls[il], rs[ir], als[ia], th);
                        crane_geom_ext b, a;
                        if (crane_geom_ext_b(&p, &b) != CRANE_OK) {
                            CHECK(0, "ext_b failed at l=%g r=%g alpha=%g theta=%g", ls[il], rs[ir],
                                  als[ia], th);
                            continue;
                        }
                        n++;
                        worst_grad = fmax(worst_grad, b.grad_norm);
                        for (int k = 0; k < 4; k++) {
                            CHECK(crane_geom_ext_a(&p, k, &a) == CRANE_OK, "ext_a");
                            CHECK(fabs(a.delta - fabs(a.e[k])) <= 1e-14, "method [a] delta");
                            /* certain for B, D (same centre as [b]); A, C: centre of the
                             * B-D construction, checked too (it holds over this grid) */
                            CHECK(b.delta <= fabs(a.e[k]) + 1e-14,
                                  "delta_b %.6g > |e_a| %.6g (relaxed %d) at l=%g r=%g alpha=%g th=%g",
                                  b.delta, fabs(a.e[k]), k, ls[il], rs[ir], als[ia], th);
                            if (fabs(a.e[k]) > 1e-9)
                                worst_ratio = fmax(worst_ratio, b.delta / fabs(a.e[k]));
                        }
                        /* perturbation: rotate the corners about Q'' by small random turns */
                        if (b.delta < 1e-9)
                            continue;
                        double S0 = b.delta * b.delta;
                        for (int t = 0; t < 6; t++) {
                            double w[3], mag = 0.0;
                            for (int k = 0; k < 3; k++) {
                                w[k] = rand() / (double)RAND_MAX - 0.5;
                                mag += w[k] * w[k];
                            }
                            mag = sqrt(mag);
                            double ang = 1e-4 * b.delta / R; /* moves corners by ~1e-4 delta */
                            double ux = w[0] / mag, uy = w[1] / mag, uz = w[2] / mag;
                            double c = cos(ang), s = sin(ang), C = 1 - c;
                            double M[3][3] = {{c + ux * ux * C, ux * uy * C - uz * s, ux * uz * C + uy * s},
                                              {uy * ux * C + uz * s, c + uy * uy * C, uy * uz * C - ux * s},
                                              {uz * ux * C - uy * s, uz * uy * C + ux * s, c + uz * uz * C}};
                            double S = 0.0;
                            for (int i = 0; i < 4; i++) {
                                double v[3], x[3], K[3];
                                for (int k = 0; k < 3; k++)
                                    v[k] = b.corner[i][k] - b.Q[k];
                                for (int k = 0; k < 3; k++)
                                    x[k] = b.Q[k] + M[k][0] * v[0] + M[k][1] * v[1] + M[k][2] * v[2];
                                trolley_corner(i, K);
                                double e = ls[il] - dist(K, x);
                                S += e * e;
                            }
                            /* a move of 1e-4 delta raises S by about 1e-8 S; round-off in S is
                             * about 4 |e| eps l */
                            CHECK(S >= S0 - 8.0 * b.delta * 2.2e-16 * ls[il],
                                  "not a minimum at l=%g r=%g alpha=%g theta=%g: S0=%.17g S=%.17g",
                                  ls[il], rs[ir], als[ia], th, S0, S);
                        }
                    }
        printf("9. %d poses: delta_b / |e_a| <= %.4f; largest |grad S| at the [b] result %.3g m^2/rad\n",
               n, worst_ratio, worst_grad);
    }

    /* 10. the four method [b] corners keep the shape and the centre */
    {
        crane_geom_pose p = pose(10, 3, 45, -23);
        crane_geom_ext b;
        CHECK(crane_geom_ext_b(&p, &b) == CRANE_OK, "ext_b");
        const double side[4] = {A_W, B_L, A_W, B_L};
        for (int i = 0; i < 4; i++) {
            CHECK(fabs(dist(b.corner[i], b.corner[(i + 1) % 4]) - side[i]) < 1e-12, "side %d", i);
            CHECK(fabs(dist(b.corner[i], b.Q) - R) < 1e-12, "half diagonal %d", i);
        }
    }

    /* 11. the chapter 4 worked example: r = 3 m, alpha = 45 deg, l = 10 m,
     *     theta_s = -23 deg: averaged extension 0.0034 m and 11.05 kN.
     *     delta_b rounds to 0.0034 m; the thesis's 11.05 kN implies its delta
     *     was 0.003393 m, the least-squares minimum here is 0.003371 m (its
     *     grid search can only find a value at or above the minimum), so the
     *     load is checked to 1% and the difference printed. */
    {
        crane_geom_pose p = pose(10, 3, 45, -23);
        crane_geom_ext b, a;
        CHECK(crane_geom_ext_b(&p, &b) == CRANE_OK, "ext_b");
        CHECK(crane_geom_ext_a(&p, CRANE_GEOM_DH, &a) == CRANE_OK, "ext_a");
        double F = crane_geom_cable_load(b.delta, 10.0);
        double EA = CRANE_GEOM_CABLE_E * M_PI * 0.024 * 0.024 / 4;
        printf("11. worked example: delta_b = %.6f m (RMS %.6f m), e = %+.6f %+.6f %+.6f %+.6f m,\n"
               "    F = %.1f N (thesis 0.0034 m, 11050 N: %+.2f%%); method [a] e_DH = %+.6f m\n",
               b.delta, b.rms, b.e[0], b.e[1], b.e[2], b.e[3], F, 100 * (F / 11050 - 1), a.e[3]);
        CHECK(fabs(b.delta - 0.0034) <= 0.00005, "delta_b = %.6f does not round to 0.0034", b.delta);
        CHECK(fabs(F - EA * b.delta / 10) < 1e-9, "F = EA e / l");
        CHECK(fabs(F / 11050 - 1) < 0.01, "F = %.1f N, thesis 11050 N", F);
        double Fth = crane_geom_cable_load(0.0034, 10.0);
        printf("    F(0.0034 m) = %.1f N; the thesis's delta from its 11.05 kN: %.6f m\n", Fth,
               11050 / (EA / 10));
        /* the other conventions, for the record (see the report) */
        printf("    same pose with theta_s = +23 deg (or a along X): delta_b = %.6f m\n",
               delta_b(10, 3, 45, 23));
    }

    /* 12. cable load: E = 72 GPa, d = 0.024 m */
    CHECK(fabs(crane_geom_cable_area() - M_PI * 0.024 * 0.024 / 4) < 1e-18, "area");
    CHECK(fabs(crane_geom_cable_load(0.001, 10.0) - 72e9 * M_PI * 0.024 * 0.024 / 4 * 0.001 / 10) < 1e-9,
          "load");

    /* 13. method [a]'s sensitivity to the relaxed cable (thesis 4.3.5: about
     *     2.6% at 10 deg, 7.8% at 28 deg for r = 3, l = 10, alpha = 45): printed;
     *     relaxing A or C uses the B-D construction, its centre differs */
    for (double th = 10; th <= 28; th += 18)
        for (int sg = -1; sg <= 1; sg += 2) {
            double lo = INFINITY, hi = 0, e4[4];
            for (int k = 0; k < 4; k++) {
                e4[k] = e_a(10, 3, 45, sg * th, k);
                lo = fmin(lo, fabs(e4[k]));
                hi = fmax(hi, fabs(e4[k]));
            }
            printf("13. theta = %+g deg: e_a relaxing AE, BF, CG, DH = %+.6f %+.6f %+.6f %+.6f m "
                   "(spread of |e_a| %.1f%%)\n",
                   sg * th, e4[0], e4[1], e4[2], e4[3], 100 * (hi - lo) / lo);
        }

    /* 14. rejected poses name the offending member */
    {
        const char *f = NULL;
        crane_geom_pose p = pose(3.7, 0, 0, 10);
        CHECK(crane_geom_check(&p, &f, NULL, 0) == CRANE_ERR_INPUT && f && !strcmp(f, "l"), "short l");
        p = pose(10, -1, 0, 10);
        CHECK(crane_geom_check(&p, &f, NULL, 0) == CRANE_ERR_INPUT && !strcmp(f, "r"), "r < 0");
        p = pose(10, 10, 0, 10);
        CHECK(crane_geom_check(&p, &f, NULL, 0) == CRANE_ERR_INPUT && !strcmp(f, "r"), "r >= l");
        p = pose(10, 1, 0, 91);
        CHECK(crane_geom_check(&p, &f, NULL, 0) == CRANE_ERR_INPUT && !strcmp(f, "theta_s"), "theta");
        p = pose(4, 3, 20, 10);
        CHECK(crane_geom_check(&p, &f, NULL, 0) == CRANE_ERR_INPUT && !strcmp(f, "r"), "large swing");
        p = pose(10, 1, 0, 90);
        CHECK(crane_geom_check(&p, &f, NULL, 0) == CRANE_OK && f == NULL, "valid pose");
        crane_geom_hoist h;
        p = pose(3.7, 0, 0, 10);
        CHECK(crane_geom_hoist_exact(&p, &h) == CRANE_ERR_INPUT, "hoist rejects");
        CHECK(isnan(crane_geom_q_r0(R, 3.7, M_PI / 2)), "closed form infeasible");
    }

    printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
