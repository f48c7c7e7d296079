/* test_fuzzy_fly.c: the thesis controller (cases/thesis.fll, built in) in
 * closed loop on the ch. 7 task (cases/ch7.ini: z_T = 10 m, x_v = 8 m,
 * l 4 -> 10 m, D_r = 0.5 1/s, control period 0.01 s).
 *
 * usage: test_fuzzy_fly CH7.ini
 * Asserts, and prints the table D0, T_land, eps:
 *   - D0 = 2, 4, 6, 8, 10 m: lands with |eps| <= 25 mm (thesis: <= 8 mm);
 *   - D0 = 12, 14, 16 m: lands (and within tolerance, reported);
 *   - D0 = 1 m: reported, not asserted (the thesis's controller fails < 2 m);
 *   - every run: |x_T''| <= 0.25, |x_T'| <= 0.87, |l''| <= 0.1,
 *     |l'| <= 0.452 (+1e-9), 4 <= l <= 10 + 1e-3 (touch-down overrun);
 *   - determinism: D0 = 10 twice, bit-identical results.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "crane.h"
#include "fuzzy.h"

#include "check.h"

static int fly_with(const char *ini, double d0, const char *integ, fz_engine *e, fz_fly_result *r)
{
    char set[64], set2[64];
    snprintf(set, sizeof set, "move.d0=%.17g", d0);
    snprintf(set2, sizeof set2, "fuzzy.integrator=%s", integ);
    const char *sets[2] = {set, set2};
    crane_case *c = crane_case_load(ini, 2, sets);
    fz_fly_opts o;
    if (crane_case_status(c) || fz_fly_opts_from_case(c, &o) || crane_case_check_unused(c)) {
        printf("FAIL case: %s\n", crane_case_error(c));
        crane_case_free(c);
        failures++;
        return -1;
    }
    char err[512] = "";
    fz_task task;
    fz_task_from_case(c, &task);
    fz_result rc = fz_fly(&task, e, NULL, &o, NULL, NULL, r, err, sizeof err);
    CHECK(rc == FZ_OK, "D0 = %g: %s", d0, err);
    const crane_limits *L = crane_case_limits(c);
    CHECK(r->max_abs_aT <= L->acc[CRANE_X_T] + 1e-12, "D0 = %g: |aT| %g", d0, r->max_abs_aT);
    CHECK(r->max_abs_vT <= L->vel[CRANE_X_T] + 1e-9, "D0 = %g: |vT| %g", d0, r->max_abs_vT);
    CHECK(r->max_abs_al <= L->acc[CRANE_L] + 1e-12, "D0 = %g: |al| %g", d0, r->max_abs_al);
    CHECK(r->max_abs_vl <= L->vel[CRANE_L] + 1e-9, "D0 = %g: |vl| %g", d0, r->max_abs_vl);
    CHECK(r->min_l >= L->cable_min - 1e-9 && r->max_l <= L->cable_max + 1e-3, "D0 = %g: l in [%g, %g]", d0,
          r->min_l, r->max_l);
    crane_case_free(c);
    return rc == FZ_OK ? 0 : -1;
}

static int fly(const char *ini, double d0, fz_engine *e, fz_fly_result *r)
{
    return fly_with(ini, d0, "cvodes", e, r);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s CH7.ini\n", argv[0]);
        return 2;
    }
    fz_engine *e = fz_engine_parse(fz_thesis_fll(), "thesis.fll");
    if (fz_engine_status(e) != FZ_OK) {
        printf("FAIL: %s\n", fz_engine_error(e));
        return 1;
    }
    static const double d0s[] = {1, 2, 4, 6, 8, 10, 12, 14, 16};
    printf("%6s %9s %11s %11s %11s  %s\n", "D0_m", "T_land_s", "eps_mm", "v_land_m_s", "u_land_m_s", "verdict");
    for (size_t i = 0; i < sizeof d0s / sizeof d0s[0]; i++) {
        fz_fly_result r;
        if (fly(argv[1], d0s[i], e, &r))
            continue;
        const char *verdict = !r.landed ? "did not land" : r.within ? "within 25 mm" : "outside 25 mm";
        printf("%6.1f %9.3f %11.3f %11.4f %11.5f  %s%s\n", d0s[i], r.T_land, 1e3 * r.eps_m, r.v_land_m_s,
               r.u_land_m_s, verdict, d0s[i] < 2 ? " (reported, not asserted)" : "");
        if (d0s[i] >= 2 && d0s[i] <= 10)
            CHECK(r.landed && fabs(r.eps_m) <= 0.025, "D0 = %g: eps %g m", d0s[i], r.eps_m);
        if (d0s[i] > 10)
            CHECK(r.landed, "D0 = %g: did not land", d0s[i]);
        /* a crash landing would show here: the vertical speed is bounded by
         * the hoist limit, the horizontal one by a sane 0.1 m/s */
        if (d0s[i] >= 2)
            CHECK(r.v_land_m_s > 0 && r.v_land_m_s < 0.452 && fabs(r.u_land_m_s) < 0.1,
                  "D0 = %g: touch-down speeds %g, %g", d0s[i], r.v_land_m_s, r.u_land_m_s);
    }
    fz_fly_result a, b;
    fly(argv[1], 10, e, &a);
    fly(argv[1], 10, e, &b);
    CHECK(a.T_land == b.T_land && a.eps_m == b.eps_m && a.v_land_m_s == b.v_land_m_s && a.nperiods == b.nperiods,
          "determinism: %.17g/%.17g vs %.17g/%.17g", a.T_land, a.eps_m, b.T_land, b.eps_m);
    printf("determinism: D0 = 10 twice: T_land %.17g, eps %.17g (identical: %s)\n", a.T_land, a.eps_m,
           a.T_land == b.T_land && a.eps_m == b.eps_m ? "yes" : "no");
    /* the fast integrator (RK4 per period, CVODES for the touch-down
     * period) against CVODES: same landing to 0.1 mm and 1 ms */
    for (int d = 2; d <= 16; d += 2) {
        fz_fly_result rc, rk;
        if (fly(argv[1], d, e, &rc) || fly_with(argv[1], d, "rk4", e, &rk))
            continue;
        printf("D0 = %2d: cvodes eps %.4f mm T %.4f s | rk4 eps %.4f mm T %.4f s\n", d, 1e3 * rc.eps_m, rc.T_land,
               1e3 * rk.eps_m, rk.T_land);
        CHECK(rk.landed && fabs(rk.eps_m - rc.eps_m) < 1e-4 && fabs(rk.T_land - rc.T_land) < 1e-3,
              "D0 = %d: rk4 and cvodes disagree", d);
    }
    fz_engine_free(e);
    printf("%s (%d failures)\n", failures ? "FAILED" : "passed", failures);
    return failures ? 1 : 0;
}
