/* test_geom_report: how far the r = 0 closed form of the rotational hoist,
 * q0 = l - sqrt(l^2 - 4 R^2 sin^2(theta_s/2)) (used by the dynamics' `exact`
 * hoist model), and the thesis's quadratic (eq 3.21) are from the general
 * exact construction over the physical range of r, alpha, theta_s, l.
 *
 * Grid: l = 3.75..10 m (step 0.25), r = 0..3 m (0.25), alpha = 0..355 deg
 * (5), theta_s = -90..90 deg (2.5); poses crane_geom_check rejects (swing
 * above 45 deg on short cables) are counted and skipped. a = 1.765 m,
 * b = 4.938 m.
 *
 * It prints the largest differences, with the pose, over the whole grid and
 * over sub-ranges, and asserts only what is certain: q >= 0; q = q0 at
 * theta_s = 0 and +-90 deg (both 0 and l - sqrt(l^2 - 2R^2)); q does not
 * decrease as |theta_s| grows on either side (the spreader rises as it
 * turns, up to the 90 deg value). */
#include <math.h>
#include <stdio.h>

#include "crane.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define DEG (M_PI / 180.0)

typedef struct worst {
    double d, rel;
    double l, r, al, th, q, q0;
} worst;

static void note(worst *w, double d, double q, double q0, double l, double r, double al, double th)
{
    if (fabs(d) > fabs(w->d)) {
        w->d = d;
        w->l = l;
        w->r = r;
        w->al = al;
        w->th = th;
        w->q = q;
        w->q0 = q0;
    }
    if (q0 > 1e-9)
        w->rel = fmax(w->rel, fabs(d) / q0);
}

static void show(const char *what, const worst *w)
{
    printf("  %-44s max |diff| = %.4g m (%.2f%% of q0 at worst; max relative %.2f%%)\n"
           "  %-44s   at l = %g m, r = %g m, alpha = %g deg, theta_s = %g deg: q = %.6f, other = %.6f\n",
           what, fabs(w->d), w->q0 > 0 ? 100 * fabs(w->d) / w->q0 : 0.0, 100 * w->rel, "", w->l, w->r,
           w->al, w->th, w->q, w->q0);
}

int main(void)
{
    const double a = 1.765, b = 4.938, R = crane_geom_R(a, b);
    int nfail = 0, npose = 0, nskip = 0;
    worst all = {0}, op = {0}, small_r = {0}, quad_op = {0}, quad_all = {0};
    for (double l = 3.75; l <= 10.0 + 1e-9; l += 0.25)
        for (double r = 0.0; r <= 3.0 + 1e-9; r += 0.25)
            for (double al = 0.0; al < 360.0; al += 5.0) {
                double qprev_pos = 0.0, qprev_neg = 0.0;
                for (double th = 0.0; th <= 90.0 + 1e-9; th += 2.5)
                    for (int sg = 1; sg >= -1; sg -= 2) {
                        if (th == 0.0 && sg < 0)
                            continue;
                        crane_geom_pose p = {a, b, l, r, al * DEG, sg * th * DEG};
                        crane_geom_hoist h;
                        if (crane_geom_check(&p, NULL, NULL, 0) != CRANE_OK) {
                            nskip++;
                            continue;
                        }
                        if (crane_geom_hoist_exact(&p, &h) != CRANE_OK) {
                            printf("FAIL: hoist failed at l=%g r=%g alpha=%g theta=%g\n", l, r, al, sg * th);
                            nfail++;
                            continue;
                        }
                        npose++;
                        double q0 = crane_geom_q_r0(R, l, p.theta_s);
                        double qq = crane_geom_q_quadratic(R, l, p.theta_s);
                        double d = h.q - q0;
                        if (!(h.q >= 0.0)) {
                            printf("FAIL: q = %g < 0\n", h.q);
                            nfail++;
                        }
                        if ((th == 0.0 || th == 90.0) && !(fabs(d) <= 1e-12)) {
                            printf("FAIL: q - q0 = %g at theta = %g (l=%g r=%g alpha=%g)\n", d, sg * th, l, r, al);
                            nfail++;
                        }
                        double *prev = sg > 0 ? &qprev_pos : &qprev_neg;
                        if (th > 0.0 && !(h.q >= *prev - 1e-12)) {
                            printf("FAIL: q falls from %.15g to %.15g at theta = %g (l=%g r=%g alpha=%g)\n",
                                   *prev, h.q, sg * th, l, r, al);
                            nfail++;
                        }
                        *prev = h.q;
                        if (th == 0.0)
                            qprev_neg = h.q;
                        note(&all, d, h.q, q0, l, r, al, sg * th);
                        note(&quad_all, h.q - qq, h.q, qq, l, r, al, sg * th);
                        if (th <= 20.0 && l >= 4.0 && r <= 1.0) {
                            note(&op, d, h.q, q0, l, r, al, sg * th);
                            note(&quad_op, h.q - qq, h.q, qq, l, r, al, sg * th);
                        }
                        if (r <= 0.5)
                            note(&small_r, d, h.q, q0, l, r, al, sg * th);
                    }
            }
    printf("rotational hoist |Q'Q''|: general exact construction q against the r = 0 closed form q0\n");
    printf("  %d poses (%d skipped: swing too large for the construction)\n", npose, nskip);
    show("whole grid (r <= 3 m, |theta| <= 90 deg):", &all);
    show("r <= 0.5 m:", &small_r);
    show("operating (r <= 1 m, |theta| <= 20 deg, l >= 4):", &op);
    printf("the exact construction q against the thesis's quadratic (eq 3.21):\n");
    show("whole grid:", &quad_all);
    show("operating (r <= 1 m, |theta| <= 20 deg, l >= 4):", &quad_op);
    printf("%s\n", nfail ? "FAILED" : "ok");
    return nfail ? 1 : 0;
}
