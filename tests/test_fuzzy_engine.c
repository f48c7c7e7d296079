/* test_fuzzy_engine.c: the engine on hand-computed cases.
 *
 * Numbered cases, each stating what it covers; the exact centroid is
 * checked against integrals worked by hand (1e-12), the discretised one
 * against the exact one (N = 100000, 1e-7), and the edge rules (nothing
 * fires, weights, lock-range, parameter validation) both ways.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fuzzy.h"

#include "check.h"
#define NEAR(a, b, tol, what) CHECK(fabs((a) - (b)) <= (tol), "%s: got %.15g, want %.15g", what, (a), (b))

/* one input x on [0, 1] with term A = Triangle 0 0.5 1 (mu(x) known), one
 * output y on [lo, hi] with the given term; rule "if x is A then y is T" */
static fz_engine *one(const char *oterm, double lo, double hi, const char *impl, const char *extra)
{
    char buf[2048];
    snprintf(buf, sizeof buf,
             "Engine: t\nInputVariable: x\n  range: 0 1\n  term: A Triangle 0 0.5 1\n"
             "  term: B Triangle 0.5 1 1.5\n"
             "OutputVariable: y\n  range: %.17g %.17g\n  aggregation: Maximum\n  defuzzifier: Centroid 100000\n"
             "  default: -7\n  term: T %s\n  term: U Triangle 1 2 3\n%s"
             "RuleBlock: b\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: %s\n"
             "  rule: if x is A then y is T\n",
             lo, hi, oterm, extra, impl);
    fz_engine *e = fz_engine_parse(buf, "case");
    CHECK(fz_engine_status(e) == FZ_OK, "parse: %s", fz_engine_error(e));
    return e;
}

static double run(fz_engine *e, double x, fz_centroid c)
{
    double y;
    fz_engine_set_centroid(e, c);
    fz_engine_process(e, &x, &y);
    return y;
}

int main(void)
{
    /* 1. single triangle, fully activated: centroid (a + b + c)/3 */
    fz_engine *e = one("Triangle 0 1 3", 0, 4, "Minimum", "");
    NEAR(run(e, 0.5, FZ_CENTROID_EXACT), 4.0 / 3.0, 1e-12, "1 triangle exact");
    NEAR(run(e, 0.5, FZ_CENTROID_DISCRETE), 4.0 / 3.0, 1e-7, "1 triangle discrete");
    /* 2. clipped at 0.5 (x = 0.25): by hand, pieces [0,.5] rise, [.5,2] flat,
     * [2,3] fall: A = .125 + .75 + .25 = 1.125; M = .125*(1/3) + .75*1.25 +
     * .25*(2 + 1/3) = 1.5625 -> 1.38888... */
    {
        double A = 0.125 + 0.75 + 0.25, M = 0.125 / 3.0 + 0.75 * 1.25 + 0.25 * (2.0 + 1.0 / 3.0);
        NEAR(run(e, 0.25, FZ_CENTROID_EXACT), M / A, 1e-12, "2 clipped triangle exact");
        NEAR(run(e, 0.25, FZ_CENTROID_DISCRETE), M / A, 1e-7, "2 clipped triangle discrete");
    }
    /* 3. nothing fires (mu_A(1) = 0): the default */
    NEAR(run(e, 1.0, FZ_CENTROID_EXACT), -7.0, 0, "3 default when nothing fires");
    CHECK(fz_engine_nfired(e) == 0, "3 nfired %d", fz_engine_nfired(e));
    /* 4. a degree below fuzzylite's 1e-6 does not fire: x = 1e-7 gives 2e-7 */
    NEAR(run(e, 1e-7, FZ_CENTROID_EXACT), -7.0, 0, "4 degree 2e-7 does not fire");
    /* clipped at 2e-6 the shape is a thin plateau over [0, 3]: centroid ~1.5 */
    NEAR(run(e, 1e-6, FZ_CENTROID_EXACT), 1.5, 1e-5, "4 degree 2e-6 fires");
    /* 5. rule weight: 0 disables; 0.5 clips at 0.5 * mu */
    fz_engine_set_rule_weight(e, 0, 0.0);
    NEAR(run(e, 0.5, FZ_CENTROID_EXACT), -7.0, 0, "5 weight 0");
    fz_engine_set_rule_weight(e, 0, 0.5);
    {
        double A = 1.125, M = 0.125 / 3.0 + 0.75 * 1.25 + 0.25 * (2.0 + 1.0 / 3.0);
        NEAR(run(e, 0.5, FZ_CENTROID_EXACT), M / A, 1e-12, "5 weight 0.5 = clip at 0.5");
    }
    CHECK(fz_engine_set_rule_weight(e, 0, 1.5) == FZ_ERR_INPUT, "5 weight 1.5 rejected");
    fz_engine_free(e);

    /* 6. clipped trapezoid 0 2 4 8 at 0.5 on [0, 10], by hand:
     * [0,1] A .25 M .25*2/3; [1,6] A 2.5 M 2.5*3.5; [6,8] A .5 M .5*(6+2/3) */
    e = one("Trapezoid 0 2 4 8", 0, 10, "Minimum", "");
    {
        double A = 0.25 + 2.5 + 0.5, M = 0.25 * 2.0 / 3.0 + 2.5 * 3.5 + 0.5 * (6.0 + 2.0 / 3.0);
        NEAR(run(e, 0.25, FZ_CENTROID_EXACT), M / A, 1e-12, "6 clipped trapezoid exact");
        NEAR(run(e, 0.25, FZ_CENTROID_DISCRETE), M / A, 1e-6, "6 clipped trapezoid discrete");
        printf("6 clipped trapezoid: exact %.15g hand %.15g\n", run(e, 0.25, FZ_CENTROID_EXACT), M / A);
    }
    fz_engine_free(e);

    /* 7. product implication scales: centroid of a scaled triangle unchanged */
    e = one("Triangle 0 1 3", 0, 4, "AlgebraicProduct", "");
    NEAR(run(e, 0.15, FZ_CENTROID_EXACT), 4.0 / 3.0, 1e-12, "7 product implication");
    fz_engine_free(e);

    /* 8. Ramp 0 2 (shoulder) on [0, 4]: A = 1 + 2, M = 1*4/3 + 2*3 */
    e = one("Ramp 0 2", 0, 4, "Minimum", "");
    NEAR(run(e, 0.5, FZ_CENTROID_EXACT), (4.0 / 3.0 + 6.0) / 3.0, 1e-12, "8 ramp exact");
    fz_engine_free(e);
    /* 9. shoulder as fuzzylite writes it: Trapezoid -inf -inf 1 2 on [0, 3]:
     * A = 1 + .5, M = .5 + .5*(1 + 1/3) */
    e = one("Trapezoid -inf -inf 1 2", 0, 3, "Minimum", "");
    NEAR(run(e, 0.5, FZ_CENTROID_EXACT), (0.5 + 0.5 * (4.0 / 3.0)) / 1.5, 1e-12, "9 left shoulder exact");
    fz_engine_free(e);

    /* 10. two terms, max aggregation: T = Triangle 0 1 2 at 1, U = Triangle 1
     * 2 3 at 0.5 (rule on B at x = 0.75). By hand: [0,1] A .5 M 1/3;
     * [1,1.5] A .375 M .458333; [1.5,2.5] A .5 M 1; [2.5,3] A .125 M .125*8/3 */
    {
        char buf[1024];
        snprintf(buf, sizeof buf,
                 "Engine: t\nInputVariable: x\n  range: 0 1\n  term: A Triangle 0 0.5 1\n"
                 "  term: B Triangle 0.5 1 1.5\nOutputVariable: y\n  range: 0 3\n"
                 "  aggregation: Maximum\n  defuzzifier: Centroid 100000\n  default: nan\n"
                 "  term: T Triangle 0 1 2\n  term: U Triangle 1 2 3\nRuleBlock: b\n  conjunction: Minimum\n"
                 "  implication: Minimum\n  rule: if x is A then y is T with 1\n"
                 "  rule: if x is B then y is U\n");
        e = fz_engine_parse(buf, "case10");
        CHECK(fz_engine_status(e) == FZ_OK, "10 parse %s", fz_engine_error(e));
        double A = 0.5 + 0.375 + 0.5 + 0.125;
        double M = 1.0 / 3.0 + 0.5 * (1.0 * 3.5 + 0.5 * 4.0) / 6.0 + 1.0 + 0.125 * (2.5 + 0.5 / 3.0);
        NEAR(run(e, 0.5, FZ_CENTROID_EXACT), 1.0, 1e-12, "10a T alone (x = .5: A = 1, B = 0)");
        fz_engine_free(e);
        /* the two-term case with separate inputs */
        snprintf(buf, sizeof buf,
                 "Engine: t\nInputVariable: x\n  range: 0 1\n  term: A Ramp 0 1\n"
                 "InputVariable: z\n  range: 0 1\n  term: B Ramp 0 1\nOutputVariable: y\n  range: 0 3\n"
                 "  aggregation: Maximum\n  defuzzifier: Centroid 100000\n  default: nan\n"
                 "  term: T Triangle 0 1 2\n  term: U Triangle 1 2 3\nRuleBlock: b\n  conjunction: Minimum\n"
                 "  implication: Minimum\n  rule: if x is A then y is T\n  rule: if z is B then y is U\n");
        e = fz_engine_parse(buf, "case10b");
        CHECK(fz_engine_status(e) == FZ_OK, "10 parse %s", fz_engine_error(e));
        double in[2] = {1.0, 0.5}, y;
        fz_engine_set_centroid(e, FZ_CENTROID_EXACT);
        fz_engine_process(e, in, &y);
        NEAR(y, M / A, 1e-12, "10 two terms max-aggregated exact");
        fz_engine_set_centroid(e, FZ_CENTROID_DISCRETE);
        fz_engine_process(e, in, &y);
        NEAR(y, M / A, 1e-7, "10 two terms discrete");
        printf("10 two terms: hand %.15g\n", M / A);

        /* 11. parameters: count, read, reject out-of-order, unchanged */
        int np = fz_engine_nparams(e);
        CHECK(np == 2 + 2 + 3 + 3, "11 nparams %d", np);
        double p[16], q[16];
        fz_engine_get_params(e, p);
        CHECK(p[4] == 0 && p[5] == 1 && p[6] == 2, "11 params of T");
        char name[64];
        CHECK(!strcmp(fz_engine_param_name(e, 5, name, sizeof name), "y.T.1"), "11 name %s", name);
        memcpy(q, p, sizeof q);
        q[5] = 2.5; /* T = 0 2.5 2: out of order */
        CHECK(fz_engine_set_params(e, q) == FZ_ERR_INPUT, "11 out of order rejected");
        printf("11 error text: %s\n", fz_engine_error(e));
        fz_engine_get_params(e, q);
        CHECK(!memcmp(p, q, (size_t)np * sizeof *p), "11 unchanged after rejection");
        q[5] = 1.5; /* T = 0 1.5 2 */
        CHECK(fz_engine_set_params(e, q) == FZ_OK, "11 valid set");
        fz_engine_set_centroid(e, FZ_CENTROID_EXACT);
        in[0] = 1.0;
        in[1] = 0.0;
        fz_engine_process(e, in, &y);
        NEAR(y, 3.5 / 3.0, 1e-12, "11 new triangle centroid");
        /* 12. block switch: disabling the block -> default (nan) */
        fz_engine_set_block_enabled(e, 0, 0);
        CHECK(fz_engine_process(e, in, &y) == FZ_ERR_NAN && isnan(y), "12 disabled block gives default nan");
        fz_engine_free(e);
    }
    /* 13. lock-range on input and output */
    e = one("Triangle 0 1 3", 0, 4, "Minimum", "");
    {
        double x = 2.0, y; /* outside [0,1], no lock: nothing fires */
        fz_engine_process(e, &x, &y);
        NEAR(y, -7.0, 0, "13 no lock-range");
    }
    fz_engine_free(e);
    {
        const char *txt = "Engine: t\nInputVariable: x\n  range: 0 1\n  lock-range: true\n"
                          "  term: A Ramp 0 1\nOutputVariable: y\n  range: 0 3\n  lock-range: true\n"
                          "  default: 5\n  term: T Triangle 0 1 2\nRuleBlock: b\n  implication: Minimum\n"
                          "  rule: if x is A then y is T\n";
        e = fz_engine_parse(txt, "case13");
        CHECK(fz_engine_status(e) == FZ_OK, "13 parse %s", fz_engine_error(e));
        double x = 7.0, y;
        fz_engine_process(e, &x, &y); /* x bounded to 1: T fully on */
        NEAR(y, 1.0, 1e-12, "13 input lock-range");
        x = -1.0;
        fz_engine_process(e, &x, &y); /* nothing fires: default 5 bounded to 3 */
        NEAR(y, 3.0, 0, "13 output lock-range bounds the default");
        CHECK(fz_engine_resolution(e, 0) == 100, "13 default resolution 100");
        fz_engine_free(e);
    }
    fz_engine_free(NULL);
    printf("%s (%d failures)\n", failures ? "FAILED" : "passed", failures);
    return failures ? 1 : 0;
}
