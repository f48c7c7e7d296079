/* test_fuzzy_engine.c: the engine on hand-computed cases.
 *
 * Numbered cases, each stating what it covers; the exact centroid is
 * checked against integrals worked by hand (1e-12), the discretised one
 * against the exact one (N = 100000, 1e-7), and the edge rules (nothing
 * fires, weights, lock-range, parameter validation) both ways.
 * Cases 14-21 cover fuzzylite's further syntax: each term type against
 * values worked by hand at chosen points, each hedge, the precedence of
 * and/or and parentheses, the curved-term exact centroid against a closed
 * form and an independent Simpson integral, their parameters, the writer,
 * the resolution limit. A degree is measured through the engine: rules
 * "if EXPR then y is HI" and "if u is any then y is LO" on two unit
 * Rectangles at [2, 3] and [0, 1] give the centroid (0.5 + 2.5 d) / (1 + d),
 * so d = (c - 0.5) / (2.5 - c) exactly (0 when EXPR's degree is below the
 * firing threshold 1e-6).
 */
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzzy.h"
#include "fz_impl.h" /* 21: the general centroid walk (no_grid); 22, 23: no_table, no_fast, the memos; 24: no_pair */

#include "check.h"
#define NEAR(a, b, tol, what) CHECK(fabs((a) - (b)) <= (tol), "%s: got %.15g, want %.15g", what, (a), (b))

/* one input x on [0, 1] with term A = Triangle 0 0.5 1 (mu(x) known), one
 * output y on [lo, hi] with the given term; rule "if x is A then y is T" */
/* a uniform in [0, 1) from a 64-bit LCG (Knuth's MMIX constants); advances *sd */
static double lcg_u(unsigned long long *sd)
{
    *sd = *sd * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*sd >> 11) / 9007199254740992.0;
}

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

/* the degree of antecedent expr; inputs a, b, c (values va vb vc) with the
 * given terms; conj / disj the block's operators */
static double degree3(const char *terms_a, const char *expr, double va, double vb, double vc, const char *conj,
                      const char *disj, const char *a_extra)
{
    char buf[4096];
    snprintf(buf, sizeof buf,
             "Engine: m\nInputVariable: a\n%s  range: -10 10\n%s"
             "InputVariable: b\n  range: -10 10\n  term: T Triangle 0 1 2\n"
             "InputVariable: c\n  range: -10 10\n  term: T Triangle 0 1 2\n"
             "InputVariable: u\n  range: 0 1\n  term: U Triangle 0 0.5 1\n"
             "OutputVariable: y\n  range: 0 3\n  default: -1\n  term: LO Rectangle 0 1\n  term: HI Rectangle 2 3\n"
             "RuleBlock: r\n  conjunction: %s\n  disjunction: %s\n  implication: Minimum\n"
             "  rule: if %s then y is HI\n  rule: if u is any then y is LO\n",
             a_extra, terms_a, conj, disj, expr);
    fz_engine *e = fz_engine_parse(buf, "degree");
    if (fz_engine_status(e) != FZ_OK) {
        CHECK(0, "degree: %s", fz_engine_error(e));
        fz_engine_free(e);
        return NAN;
    }
    double in[4] = {va, vb, vc, 0.5}, yv;
    fz_engine_process(e, in, &yv);
    fz_engine_free(e);
    return (yv - 0.5) / (2.5 - yv);
}

/* the membership of term spec ("Gaussian 5 2") at x */
static double mu_of(const char *spec, double x)
{
    char t[512];
    snprintf(t, sizeof t, "  term: T %s\n", spec);
    return degree3(t, "a is T", x, 0, 0, "Minimum", "Maximum", "");
}

static double tri(double x, double a, double b, double c)
{
    return x <= a || x >= c ? 0.0 : x < b ? (x - a) / (b - a) : (c - x) / (c - b);
}

/* independent memberships for case 18 (the formulas of fuzzylite's docs) */
static double ind_shape(int k, double x)
{
    switch (k) {
    case 0: return exp(-(x - 1.5) * (x - 1.5) / (2 * 0.4 * 0.4));                 /* Gaussian 1.5 0.4 */
    case 1: return 1.0 / (1.0 + pow(fabs((x - 2.5) / 0.5), 4.0));                /* Bell 2.5 0.5 2 */
    case 2: return 1.0 / (1.0 + exp(-8.0 * (x - 3.0)));                          /* Sigmoid 3 8 */
    case 3: return exp(-fabs(10.0 / 2.0 * (x - 1.0)));                           /* Spike 1 2 */
    case 4: return fabs(x - 2.0) <= 0.75 ? 0.5 * (1 + cos(M_PI * (x - 2.0) / 0.75)) : 0.0; /* Cosine 2 1.5 */
    default: return tri(x, 0.5, 1.0, 3.5);                                         /* Triangle */
    }
}

/* Simpson on [0, 4] with n panels of the max of clipped shapes, each
 * interval between kinks of a term split at its breakpoints */
static double ind_centroid(const double *d, int n)
{
    double h = 4.0 / n, A = 0.0, M = 0.0;
    for (int i = 0; i <= n; i++) {
        double x = i * h, y = 0.0;
        for (int k = 0; k < 6; k++) {
            double m = ind_shape(k, x);
            m = m < d[k] ? m : d[k];
            if (d[k] > 0 && m > y)
                y = m;
        }
        double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        A += w * y;
        M += w * x * y;
    }
    return M / A;
}

int main(int argc, char **argv)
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

    /* 14. every further term type at points worked by hand (fuzzylite's
     * formulas: src/term/ of fuzzylite 6.0) */
    {
        const double e05 = exp(-0.5), e2 = exp(-2.0);
        struct { const char *spec; double x, want; } mc[] = {
            {"Rectangle 1 3 0.8", 2, 0.8}, {"Rectangle 1 3 0.8", 0.5, 0}, {"Rectangle 1 3 0.8", 1, 0.8},
            {"Rectangle 1 3 0.8", 3, 0.8}, {"Rectangle 1 3 0.8", 3.5, 0},
            {"Rectangle 1 3 0.8", 1 - 5e-7, 0.8}, /* fuzzylite's 1e-6 tolerance */
            {"Rectangle -inf 3", -9, 1},
            {"Gaussian 5 2", 5, 1}, {"Gaussian 5 2", 7, e05}, {"Gaussian 5 2", 1, e2}, {"Gaussian 5 2 0.5", 3, 0.5 * e05},
            {"GaussianProduct 2 0.5 4 1", 3, 1}, {"GaussianProduct 2 0.5 4 1", 2, 1},
            {"GaussianProduct 2 0.5 4 1", 1.5, e05}, {"GaussianProduct 2 0.5 4 1", 6, e2},
            {"GaussianProduct 4 1 2 0.5", 3, exp(-2.5)}, /* means crossed: both factors */
            {"Bell 0 2 3", 0, 1}, {"Bell 0 2 3", 2, 0.5}, {"Bell 0 2 3", 4, 1.0 / 65}, {"Bell 0 2 3", -1, 64.0 / 65},
            {"Bell 0 2 3 0.6", -2, 0.3},
            {"Sigmoid 1 4", 1, 0.5}, {"Sigmoid 1 4", 1.5, 1 / (1 + exp(-2.0))}, {"Sigmoid 1 -4", 1.5, 1 / (1 + exp(2.0))},
            {"SShape 0 4", -1, 0}, {"SShape 0 4", 1, 0.125}, {"SShape 0 4", 2, 0.5}, {"SShape 0 4", 3, 0.875},
            {"SShape 0 4", 5, 1}, {"SShape 0 4 0.5", 3, 0.4375},
            {"ZShape 0 4", -1, 1}, {"ZShape 0 4", 1, 0.875}, {"ZShape 0 4", 3, 0.125}, {"ZShape 0 4", 4.5, 0},
            {"PiShape 0 2 4 8", 1, 0.5}, {"PiShape 0 2 4 8", 3, 1}, {"PiShape 0 2 4 8", 5, 0.875},
            {"PiShape 0 2 4 8", 7, 0.125}, {"PiShape 0 2 4 8", 9, 0}, {"PiShape 0 2 4 8", -1, 0},
            {"Cosine 2 4", 2, 1}, {"Cosine 2 4", 3, 0.5}, {"Cosine 2 4", 3.5, 0.5 * (1 - sqrt(0.5))},
            {"Cosine 2 4", 4.5, 0}, {"Cosine 2 4", 0, 0}, {"Cosine 2 4 0.4", 1, 0.2},
            {"Spike 1 5", 1, 1}, {"Spike 1 5", 1.5, exp(-1.0)}, {"Spike 1 5", 0, e2},
            {"Discrete 0 0 1 1 3 0.5", -1, 0}, {"Discrete 0 0 1 1 3 0.5", 0.5, 0.5}, {"Discrete 0 0 1 1 3 0.5", 2, 0.75},
            {"Discrete 0 0 1 1 3 0.5", 4, 0.5}, {"Discrete 0 0 1 1 3 0.5", 1, 1},
            {"Discrete 0 0.2 2 1 0.5", 1, 0.3}, {"Discrete 0 0.2 2 1 0.5", -3, 0.1},
            {"Discrete 0 0.4", 7, 0.4},
        };
        int n = (int)(sizeof mc / sizeof mc[0]);
        for (int i = 0; i < n; i++) {
            char what[128];
            snprintf(what, sizeof what, "14 %s at %g", mc[i].spec, mc[i].x);
            NEAR(mu_of(mc[i].spec, mc[i].x), mc[i].want, 1e-13, what);
        }
        printf("14 %d memberships checked\n", n);
    }
    /* 15. hedges on T = Triangle 0 1 2 at a = 0.2 (mu .2) and 0.8 (mu .8) */
    {
        const char *T = "  term: T Triangle 0 1 2\n";
        struct { const char *h; double x, want; } hc[] = {
            {"not", 0.2, 0.8}, {"very", 0.2, 0.04}, {"very", 0.8, 0.64}, {"somewhat", 0.2, sqrt(0.2)},
            {"seldom", 0.2, sqrt(0.1)}, {"seldom", 0.8, 1 - sqrt(0.1)}, {"extremely", 0.2, 0.08},
            {"extremely", 0.8, 0.92}, {"very not", 0.2, 0.64}, {"not very", 0.2, 0.96},
            {"somewhat very", 0.8, 0.8}, {"very very", 0.8, 0.4096}, {"any", 0.2, 1}, {"any", -5, 1},
            {"not any", 0.2, 0}, {"very any", 0.7, 1}, {"extremely seldom", 0.8, 1 - 2 * 0.1},
        };
        int n = (int)(sizeof hc / sizeof hc[0]);
        for (int i = 0; i < n; i++) {
            char expr[128], what[160];
            int any = strstr(hc[i].h, "any") != NULL;
            snprintf(expr, sizeof expr, "a is %s%s", hc[i].h, any ? "" : " T");
            snprintf(what, sizeof what, "15 '%s' at %g", expr, hc[i].x);
            NEAR(degree3(T, expr, hc[i].x, 0, 0, "Minimum", "Maximum", ""), hc[i].want, 1e-13, what);
        }
        /* a proposition on a disabled input is 0, hedges or not (fuzzylite) */
        NEAR(degree3(T, "a is not T", 0.2, 0, 0, "Minimum", "Maximum", "  enabled: false\n"), 0.0, 0,
             "15 disabled input: 'is not' is 0");
        NEAR(degree3(T, "a is any", 0.2, 0, 0, "Minimum", "Maximum", "  enabled: false\n"), 0.0, 0,
             "15 disabled input: 'is any' is 0");
        /* consequent hedges scale the degree passed on (fuzzylite's Consequent::modify) */
        const char *txt = "Engine: h\nInputVariable: a\n  range: 0 1\n  term: T Triangle 0 1 2\n"
                          "InputVariable: u\n  range: 0 1\n  term: U Triangle 0 0.5 1\n"
                          "OutputVariable: y\n  range: 0 3\n  term: LO Rectangle 0 1\n  term: HI Rectangle 2 3\n"
                          "RuleBlock: r\n  implication: Minimum\n  conjunction: Minimum\n"
                          "  rule: if a is T then y is very HI\n  rule: if u is any then y is LO\n";
        fz_engine *h = fz_engine_parse(txt, "case15");
        CHECK(fz_engine_status(h) == FZ_OK, "15 parse %s", fz_engine_error(h));
        double in[2] = {0.5, 0.5}, yv;
        fz_engine_process(h, in, &yv);
        NEAR((yv - 0.5) / (2.5 - yv), 0.25, 1e-13, "15 consequent 'very HI' at degree 0.5");
        fz_engine_free(h);
        printf("15 %d hedges checked\n", n + 3);
    }
    /* 16. and/or precedence and parentheses (fuzzylite: and binds tighter,
     * both from the left); a = .7, b = .2, c = .5 */
    {
        const char *T = "  term: T Triangle 0 1 2\n";
        struct { const char *expr, *conj, *disj; double want; } pc[] = {
            {"a is T or b is T and c is T", "Minimum", "Maximum", 0.7},
            {"(a is T or b is T) and c is T", "Minimum", "Maximum", 0.5},
            {"a is T and b is T or c is T", "Minimum", "Maximum", 0.5},
            {"a is T and (b is T or c is T)", "Minimum", "Maximum", 0.5},
            {"((a is T))", "Minimum", "Maximum", 0.7},
            {"a is T or b is T and c is T", "AlgebraicProduct", "AlgebraicSum", 0.7 + 0.1 - 0.07},
            {"(a is T or b is T) and c is T", "AlgebraicProduct", "AlgebraicSum", (0.7 + 0.2 - 0.14) * 0.5},
            {"c is T and (a is T or b is T) and b is T", "AlgebraicProduct", "AlgebraicSum", 0.5 * 0.76 * 0.2},
            {"(a is T)or(b is T)", "Minimum", "Maximum", 0.7},
            {"a is not T and (b is very T or c is T)", "Minimum", "Maximum", 0.3},
        };
        int n = (int)(sizeof pc / sizeof pc[0]);
        for (int i = 0; i < n; i++) {
            char what[200];
            snprintf(what, sizeof what, "16 '%s' (%s, %s)", pc[i].expr, pc[i].conj, pc[i].disj);
            NEAR(degree3(T, pc[i].expr, 0.7, 0.2, 0.5, pc[i].conj, pc[i].disj, ""), pc[i].want, 1e-13, what);
        }
        printf("16 %d expressions checked\n", n);
    }
    /* 17. the writer keeps the grouping: parentheses only where needed */
    {
        const char *txt = "Engine: w\nInputVariable: a\n  range: 0 2\n  term: T Triangle 0 1 2\n"
                          "InputVariable: b\n  range: 0 2\n  term: T Triangle 0 1 2\n"
                          "InputVariable: c\n  range: 0 2\n  term: T Discrete 0 0 1 1 2 0.5\n"
                          "OutputVariable: y\n  range: 0 3\n  term: LO Rectangle 0 1\n  term: G Gaussian 2 0.3\n"
                          "RuleBlock: r\n  implication: Minimum\n  conjunction: Minimum\n  disjunction: Maximum\n"
                          "  rule: if (a is T or b is very T) and c is T then y is G\n"
                          "  rule: if a is T or (b is T and c is T) then y is LO\n"
                          "  rule: if a is T and (b is T and c is not T) then y is somewhat LO\n";
        fz_engine *w = fz_engine_parse(txt, "case17");
        CHECK(fz_engine_status(w) == FZ_OK, "17 parse %s", fz_engine_error(w));
        char *buf = NULL;
        size_t len = 0;
        FILE *m = open_memstream(&buf, &len);
        fz_engine_write(w, m);
        fclose(m);
        CHECK(strstr(buf, "rule: if ( a is T or b is very T ) and c is T then y is G\n") != NULL, "17 rule 1: %s", buf);
        CHECK(strstr(buf, "rule: if a is T or b is T and c is T then y is LO\n") != NULL, "17 rule 2");
        CHECK(strstr(buf, "rule: if a is T and ( b is T and c is not T ) then y is somewhat LO\n") != NULL, "17 rule 3");
        CHECK(strstr(buf, "term: T Discrete 0 0 1 1 2 0.5\n") && strstr(buf, "term: G Gaussian 2 0.3\n"), "17 terms");
        fz_engine *w2 = fz_engine_parse(buf, "case17-written");
        CHECK(fz_engine_status(w2) == FZ_OK, "17 reread %s", fz_engine_error(w2));
        int same = 1;
        for (double a = 0; a <= 2; a += 0.25)
            for (double b = 0; b <= 2; b += 0.25)
                for (double c = 0; c <= 2; c += 0.25) {
                    double in[3] = {a, b, c}, y1, y2;
                    fz_engine_process(w, in, &y1);
                    fz_engine_process(w2, in, &y2);
                    same &= y1 == y2 || (isnan(y1) && isnan(y2));
                }
        CHECK(same, "17 written engine gives the same outputs");
        free(buf);
        fz_engine_free(w2);
        fz_engine_free(w);
    }
    /* 18. exact centroid with curved terms: a truncated normal (closed form)
     * and a max of clipped curved terms against Simpson on 4e6 panels */
    {
        const char *txt = "Engine: g\nInputVariable: x\n  range: 0 1\n  term: A Ramp 0 1\n"
                          "OutputVariable: y\n  range: 0 10\n  term: G Gaussian 3 1\n"
                          "RuleBlock: r\n  implication: Minimum\n  rule: if x is A then y is G\n";
        fz_engine *g = fz_engine_parse(txt, "case18");
        double x = 1.0, yv;
        fz_engine_process(g, &x, &yv);
        /* mean of N(3, 1) truncated to [0, 10]: 3 + (phi(-3) - phi(7)) / (Phi(7) - Phi(-3)) */
        double phi3 = exp(-4.5) / sqrt(2 * M_PI), phi7 = exp(-24.5) / sqrt(2 * M_PI);
        double want = 3.0 + (phi3 - phi7) / (0.5 * (erf(7 / sqrt(2.0)) - erf(-3 / sqrt(2.0))));
        NEAR(yv, want, 1e-12, "18 truncated normal mean");
        fz_engine_free(g);
        /* inputs set the clip degrees of six output terms */
        const char *txt2 = "Engine: c\nInputVariable: x0\n  range: 0 1\n  term: A Ramp 0 1\n"
                           "InputVariable: x1\n  range: 0 1\n  term: A Ramp 0 1\n"
                           "InputVariable: x2\n  range: 0 1\n  term: A Ramp 0 1\n"
                           "InputVariable: x3\n  range: 0 1\n  term: A Ramp 0 1\n"
                           "InputVariable: x4\n  range: 0 1\n  term: A Ramp 0 1\n"
                           "InputVariable: x5\n  range: 0 1\n  term: A Ramp 0 1\n"
                           "OutputVariable: y\n  range: 0 4\n  term: G Gaussian 1.5 0.4\n  term: B Bell 2.5 0.5 2\n"
                           "  term: S Sigmoid 3 8\n  term: P Spike 1 2\n  term: C Cosine 2 1.5\n"
                           "  term: T Triangle 0.5 1 3.5\n"
                           "RuleBlock: r\n  implication: Minimum\n"
                           "  rule: if x0 is A then y is G\n  rule: if x1 is A then y is B\n"
                           "  rule: if x2 is A then y is S\n  rule: if x3 is A then y is P\n"
                           "  rule: if x4 is A then y is C\n  rule: if x5 is A then y is T\n";
        g = fz_engine_parse(txt2, "case18b");
        CHECK(fz_engine_status(g) == FZ_OK, "18 parse %s", fz_engine_error(g));
        double sets[4][6] = {{0.7, 0.3, 0.9, 0.5, 0.2, 0.4}, {1, 1, 1, 1, 1, 1},
                             {0.05, 0.6, 0.01, 0.8, 0.95, 0.001}, {0.3, 0, 0, 0.3, 0, 0.3}};
        double worst = 0.0;
        for (int s = 0; s < 4; s++) {
            double ind = ind_centroid(sets[s], 4000000);
            fz_engine_process(g, sets[s], &yv);
            double d = fabs(yv - ind);
            if (d > worst)
                worst = d;
            char what[64];
            snprintf(what, sizeof what, "18 curved shape %d", s);
            NEAR(yv, ind, 4e-10, what);
        }
        printf("18 curved exact centroid vs Simpson: max difference %.3g of the range\n", worst / 4);
        fz_engine_free(g);
    }
    /* 19. parameters of the further terms: every finite parameter, Discrete's x */
    {
        const char *txt = "Engine: p\nInputVariable: x\n  range: 0 10\n  term: g Gaussian 5 1\n"
                          "  term: d Discrete 0 0 1 1 2 0 0.5\n  term: r Rectangle -inf 3\n"
                          "OutputVariable: y\n  range: 0 3\n  term: b Bell 1 0.5 2\n"
                          "RuleBlock: r\n  implication: Minimum\n  rule: if x is g then y is b\n";
        fz_engine *pe = fz_engine_parse(txt, "case19");
        CHECK(fz_engine_status(pe) == FZ_OK, "19 parse %s", fz_engine_error(pe));
        int np = fz_engine_nparams(pe);
        CHECK(np == 2 + 3 + 1 + 3, "19 nparams %d", np);
        double p[16], q[16];
        fz_engine_get_params(pe, p);
        CHECK(p[0] == 5 && p[1] == 1 && p[2] == 0 && p[3] == 1 && p[4] == 2 && p[5] == 3 && p[6] == 1, "19 values");
        char name[64];
        CHECK(!strcmp(fz_engine_param_name(pe, 4, name, sizeof name), "x.d.2"), "19 name %s", name);
        CHECK(!strcmp(fz_engine_param_name(pe, 5, name, sizeof name), "x.r.1"), "19 name %s", name);
        CHECK(fz_engine_param_line(pe, 4) == 5 && fz_engine_param_line(pe, 7) == 9, "19 lines %d %d",
              fz_engine_param_line(pe, 4), fz_engine_param_line(pe, 7));
        CHECK(!strcmp(fz_engine_source(pe), "case19"), "19 source");
        memcpy(q, p, sizeof q);
        q[1] = 0.0;
        CHECK(fz_engine_set_params(pe, q) == FZ_ERR_INPUT && strstr(fz_engine_error(pe), "standard deviation"),
              "19 sd 0 rejected: %s", fz_engine_error(pe));
        q[1] = 1.0;
        q[3] = 2.5; /* Discrete x: 0 2.5 2 */
        CHECK(fz_engine_set_params(pe, q) == FZ_ERR_INPUT && strstr(fz_engine_error(pe), "increase"),
              "19 Discrete order rejected: %s", fz_engine_error(pe));
        fz_engine_get_params(pe, q);
        CHECK(!memcmp(p, q, (size_t)np * sizeof *p), "19 unchanged after rejection");
        q[3] = 1.5;
        q[8] = 1.5; /* Bell slope */
        CHECK(fz_engine_set_params(pe, q) == FZ_OK, "19 valid set: %s", fz_engine_error(pe));
        fz_engine *c = fz_engine_clone(pe);
        CHECK(c != NULL, "19 clone");
        if (c) {
            double r[16];
            fz_engine_get_params(c, r);
            CHECK(fz_engine_nparams(c) == np && !memcmp(q, r, (size_t)np * sizeof *r), "19 clone keeps the params");
            CHECK(fz_engine_param_line(c, 4) == 5 && !strcmp(fz_engine_source(c), "case19"),
                  "19 clone keeps the lines and the source");
            fz_engine_free(c);
        }
        fz_engine_free(pe);
    }
    /* 20. the resolution limit */
    {
        fz_engine *r = one("Triangle 0 1 3", 0, 4, "Minimum", "");
        CHECK(fz_engine_set_resolution(r, -1, 1000000) == FZ_OK, "20 N = 10^6 accepted");
        CHECK(fz_engine_set_resolution(r, -1, 1000001) == FZ_ERR_INPUT, "20 N > 10^6 rejected");
        fz_engine_free(r);
        const char *txt = "Engine: t\nInputVariable: x\n  range: 0 1\n  term: A Ramp 0 1\n"
                          "OutputVariable: y\n  range: 0 3\n  defuzzifier: Centroid 1000000000\n"
                          "  term: T Triangle 0 1 2\nRuleBlock: b\n  implication: Minimum\n"
                          "  rule: if x is A then y is T\n";
        r = fz_engine_parse(txt, "case20");
        CHECK(fz_engine_status(r) == FZ_ERR_PARSE && strstr(fz_engine_error(r), "case20:7: ") &&
                  strstr(fz_engine_error(r), "largest resolution, 1000000"),
              "20 Centroid 10^9: %s", fz_engine_error(r));
        printf("20 %s\n", fz_engine_error(r));
        fz_engine_free(r);
    }
    /* 21. the exact centroid's grid (engine.c centroid_grid, taken when every
     * output term is a continuous Triangle/Trapezoid) against the general
     * walk over sorted breakpoints (no_grid): the thesis controller (min
     * implication, shoulders), the same with product implication, and its
     * parameters scaled by fz_engine_set_params (the grid rebuilt), at 20 000
     * pseudo-random inputs each: within 1e-12 of the output range */
    {
        const char *fll = fz_thesis_fll();
        char *prod = malloc(strlen(fll) * 2 + 1), *q = prod;
        for (const char *p = fll; *p;) {
            if (!strncmp(p, "implication: Minimum", 20)) {
                q += sprintf(q, "implication: AlgebraicProduct");
                p += 20;
            } else {
                *q++ = *p++;
            }
        }
        *q = 0;
        double worst = 0.0;
        for (int variant = 0; variant < 3; variant++) {
            fz_engine *g = fz_engine_parse(variant == 1 ? prod : fll, "case21");
            fz_engine *w = fz_engine_parse(variant == 1 ? prod : fll, "case21");
            CHECK(fz_engine_status(g) == FZ_OK && fz_engine_status(w) == FZ_OK, "21 parse");
            if (variant == 2) {
                /* every vertex scaled by 0.9 (the order kept): the grid follows */
                int np = fz_engine_nparams(g);
                double *pv = malloc(sizeof(double) * (size_t)np);
                fz_engine_get_params(g, pv);
                for (int k = 0; k < np; k++)
                    pv[k] *= 0.9;
                CHECK(fz_engine_set_params(g, pv) == FZ_OK && fz_engine_set_params(w, pv) == FZ_OK,
                      "21 set params: %s", fz_engine_error(g));
                free(pv);
            }
            w->no_grid = 1;
            CHECK(g->out[0].grid_ok && g->out[1].grid_ok, "21 the thesis outputs take the grid");
            unsigned long long sd = 99 + (unsigned long long)variant;
            for (int k = 0; k < 20000; k++) {
                double in[5], o1[2], o2[2];
                for (int i = 0; i < 5; i++) {
                    double u = lcg_u(&sd), lo, hi;
                    fz_engine_input_range(g, i, &lo, &hi);
                    in[i] = i == 4 ? (u < 0.5 ? 0.0 : 50.0 * u) : lo + (hi - lo) * u;
                }
                fz_engine_process(g, in, o1);
                fz_engine_process(w, in, o2);
                for (int j = 0; j < 2; j++) {
                    double lo, hi;
                    fz_engine_output_range(g, j, &lo, &hi);
                    double d = fabs(o1[j] - o2[j]) / (hi - lo);
                    if (d > worst || isnan(d)) worst = isnan(d) ? INFINITY : d;
                }
            }
            fz_engine_free(g);
            fz_engine_free(w);
        }
        free(prod);
        printf("21 grid centroid vs general walk, 60 000 inferences: %.3g of the range\n", worst);
        CHECK(worst <= 1e-12, "21 grid centroid off by %.3g of the range", worst);
    }
    /* 22. table blocks (engine.c table_blocks: every rule "A is a and B is b"
     * on the same two inputs, the table at least half full) against the walk
     * over the rule masks (no_table): a full 5x5 table with random weights,
     * one rule written B-first, a sparse block and a three-proposition block
     * beside it (both walked), min and product conjunction; 20 000 inputs
     * each, a quarter of them on a vertex: the same outputs bit for bit and
     * the same number of rules fired */
    for (int conj = 0; conj < 2; conj++) {
        static const char *const tn[5] = {"NB", "NS", "ZE", "PS", "PB"};
        static const double vx[5] = {-1.0, -0.4, 0.0, 0.3, 1.0};
        char txt[12000], *q = txt;
        q += sprintf(q, "Engine: case22\n");
        const char *iv[3] = {"a", "b", "c"};
        for (int i = 0; i < 3; i++) {
            q += sprintf(q, "InputVariable: %s\n  enabled: true\n  range: -1 1\n  lock-range: true\n", iv[i]);
            q += sprintf(q, "  term: NB Trapezoid -inf -inf -1.000 -0.400\n");
            for (int k = 1; k < 4; k++)
                q += sprintf(q, "  term: %s Triangle %.3f %.3f %.3f\n", tn[k], vx[k - 1], vx[k], vx[k + 1]);
            q += sprintf(q, "  term: PB Trapezoid 0.300 1.000 inf inf\n");
        }
        for (int o = 0; o < 2; o++) {
            q += sprintf(q, "OutputVariable: o%d\n  enabled: true\n  range: -1 1\n  lock-range: false\n", o);
            q += sprintf(q, "  aggregation: Maximum\n  defuzzifier: Centroid 100\n  default: 0\n");
            for (int k = 0; k < 5; k++)
                q += sprintf(q, "  term: %s Triangle %.3f %.3f %.3f\n", tn[k], vx[k] - 0.5, vx[k], vx[k] + 0.5);
        }
        unsigned long long sd = 7 + (unsigned long long)conj;
        q += sprintf(q, "RuleBlock: full\n  enabled: true\n  conjunction: %s\n  disjunction: Maximum\n"
                        "  implication: Minimum\n  activation: General\n", conj ? "AlgebraicProduct" : "Minimum");
        for (int ka = 0; ka < 5; ka++)
            for (int kb = 0; kb < 5; kb++) {
                double wgt = 0.2 + 0.8 * lcg_u(&sd);
                if (ka == 1 && kb == 3)
                    q += sprintf(q, "  rule: if b is %s and a is %s then o0 is %s with %.4f\n", tn[kb], tn[ka],
                                 tn[(ka + kb) % 5], wgt);
                else
                    q += sprintf(q, "  rule: if a is %s and b is %s then o0 is %s with %.4f\n", tn[ka], tn[kb],
                                 tn[(ka * 3 + kb) % 5], wgt);
            }
        q += sprintf(q, "RuleBlock: sparse\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n"
                        "  implication: Minimum\n  activation: General\n");
        for (int k = 0; k < 5; k++)
            q += sprintf(q, "  rule: if a is %s and c is %s then o1 is %s\n", tn[k], tn[4 - k], tn[k]);
        q += sprintf(q, "  rule: if a is ZE and b is ZE and c is PS then o1 is PB\n");
        fz_engine *t = fz_engine_parse(txt, "case22");
        fz_engine *w = fz_engine_parse(txt, "case22");
        CHECK(fz_engine_status(t) == FZ_OK && fz_engine_status(w) == FZ_OK, "22 parse: %s", fz_engine_error(t));
        w->no_table = 1;
        CHECK(fz_engine_finish(w) == 0, "22 finish");
        CHECK(t->blocks[0].table && !t->blocks[1].table && !w->blocks[0].table, "22 the full block is a table");
        int same = 1, nf_same = 1;
        for (int k = 0; k < 20000 && t->blocks[0].table; k++) {
            double in[3], o1[2], o2[2];
            for (int i = 0; i < 3; i++) {
                double u = lcg_u(&sd);
                in[i] = k % 4 == 0 ? vx[(int)(u * 5) % 5] : -1.1 + 2.2 * u;
            }
            fz_engine_process(t, in, o1);
            fz_engine_process(w, in, o2);
            for (int j = 0; j < 2; j++)
                if (memcmp(&o1[j], &o2[j], sizeof(double)))
                    same = 0;
            if (fz_engine_nfired(t) != fz_engine_nfired(w))
                nf_same = 0;
        }
        CHECK(same && nf_same, "22 conj %d: table and rule walk differ (outputs %d, nfired %d)", conj, same, nf_same);
        printf("22 table block vs rule walk, conjunction %s: %s\n", conj ? "product" : "min",
               same && nf_same ? "identical" : "DIFFER");
        fz_engine_free(t);
        fz_engine_free(w);
    }
    /* 23. fz_engine_process's memos (same input: same memberships; the same
     * terms 0: the same rule masks; inside a cell of the supports only its
     * terms evaluated; the same degrees: the same centroid) and the compiled
     * rules (fz_fast), against the same controller with its memos cleared
     * before every inference and no compiled rules (no_fast): the thesis
     * controller with min and with product conjunction, 20 000 inferences of
     * inputs that walk slowly (each held exactly for some steps, stepping
     * onto vertices and support ends, 2e-6 around them, and out of range):
     * the same outputs bit for bit and the same number of rules fired */
    for (int conj = 0; conj < 2; conj++) {
        const char *fll = fz_thesis_fll();
        char *txt = malloc(strlen(fll) * 2 + 1), *q = txt;
        for (const char *p = fll; *p;) {
            if (conj && !strncmp(p, "conjunction: Minimum", 20)) {
                q += sprintf(q, "conjunction: AlgebraicProduct");
                p += 20;
            } else {
                *q++ = *p++;
            }
        }
        *q = 0;
        fz_engine *m = fz_engine_parse(txt, "case23");
        fz_engine *w = fz_engine_parse(txt, "case23");
        CHECK(fz_engine_status(m) == FZ_OK && fz_engine_status(w) == FZ_OK, "23 parse: %s", fz_engine_error(m));
        w->no_fast = 1;
        CHECK(fz_engine_finish(w) == 0, "23 finish");
        int nin = fz_engine_ninputs(m), same = 1, nf_same = 1, hits = 0;
        double in[8] = {0};
        unsigned long long sd = 23 + (unsigned long long)conj;
        for (int k = 0; k < 20000; k++) {
            for (int i = 0; i < nin; i++) {
                double u = lcg_u(&sd), lo, hi;
                fz_engine_input_range(m, i, &lo, &hi);
                const fz_var *v = &m->in[i];
                if (u < 0.4) {
                    /* held exactly */
                } else if (u < 0.5) {
                    /* onto a vertex or a support end, or just beside one */
                    const fz_term *t = &v->terms[(int)(u * 1000) % v->nterms];
                    double c[6] = {t->p[0], t->p[1], t->p[2], t->s0, t->s1, t->p[(int)(u * 77) % t->np]};
                    double x = c[(int)(u * 10000) % 6];
                    in[i] = isfinite(x) ? x + ((int)(u * 3e5) % 3 - 1) * 2e-6 * ((int)(u * 7e5) % 2) : lo;
                } else if (u < 0.52) {
                    in[i] = lo - 1.0; /* out of range (lock-range clips) */
                } else {
                    in[i] += (u - 0.76) * 0.02 * (hi - lo); /* a small step */
                }
            }
            double o1[2], o2[2];
            fz_engine_process(m, in, o1);
            fz_engine_memo_clear(w);
            fz_engine_process(w, in, o2);
            for (int j = 0; j < 2; j++)
                if (memcmp(&o1[j], &o2[j], sizeof(double)))
                    same = 0;
            if (fz_engine_nfired(m) != fz_engine_nfired(w))
                nf_same = 0;
            for (int i = 0; i < nin; i++)
                hits += m->in[i].cell;
        }
        CHECK(same && nf_same, "23 conj %d: memos and compiled rules differ (outputs %d, nfired %d)", conj, same,
              nf_same);
        CHECK(hits > 0, "23 the cells were used");
        printf("23 memos and compiled rules vs none, conjunction %s: %s\n", conj ? "product" : "min",
               same && nf_same ? "identical" : "DIFFER");
        fz_engine_free(m);
        fz_engine_free(w);
        free(txt);
    }
    /* 24. the paths for at most two terms at a time (no_pair: off): the
     * centroid on a grid of at most two terms an interval (centroid_grid2)
     * and the table blocks' lists without the memberships below FZ_MACHEPS
     * (nz_min), against the general code with its memos cleared before every
     * inference: the tracking controller (argv[1], cases/tuned.fll: 5
     * Ruspini terms an input, 7 triangles an output, three 5x5 tables, min)
     * and the thesis controller, 40 000 inferences each of inputs that walk,
     * are held, sit on a vertex or within 3e-6 of one (fuzzylite's tolerance,
     * where three terms are not 0: the flight's inputs) and leave the range:
     * the same outputs bit for bit and the same number of rules fired */
    CHECK(argc > 1, "24 needs the path of cases/tuned.fll");
    for (int c = 0; c < 2 && argc > 1; c++) {
        fz_engine *m = c ? fz_engine_parse(fz_thesis_fll(), "case24") : fz_engine_load(argv[1]);
        fz_engine *w = c ? fz_engine_parse(fz_thesis_fll(), "case24") : fz_engine_load(argv[1]);
        CHECK(fz_engine_status(m) == FZ_OK && fz_engine_status(w) == FZ_OK, "24 load: %s", fz_engine_error(m));
        w->no_pair = 1;
        CHECK(fz_engine_finish(w) == 0, "24 finish");
        int nin = fz_engine_ninputs(m), nout = fz_engine_noutputs(m), same = 1, nf_same = 1, g2 = 0;
        for (int j = 0; j < nout; j++)
            g2 += m->out[j].grid2;
        if (!c)
            CHECK(g2 == nout && m->nz_min == FZ_MACHEPS && w->nz_min == -INFINITY,
                  "24 the tracking controller takes the paths (grid2 %d of %d, nz_min %g)", g2, nout, m->nz_min);
        double in[8] = {0};
        unsigned long long sd = 24 + (unsigned long long)c;
        static const double off[8] = {0.0, 1e-12, -1e-12, 5e-7, -9.9e-7, 1e-6, -2e-6, 3e-6};
        for (int k = 0; k < 40000; k++) {
            for (int i = 0; i < nin; i++) {
                double u = lcg_u(&sd), lo, hi;
                fz_engine_input_range(m, i, &lo, &hi);
                const fz_var *v = &m->in[i];
                if (u < 0.3) {
                    /* held exactly */
                } else if (u < 0.55) {
                    const fz_term *t = &v->terms[(int)(u * 1000) % v->nterms];
                    double x = t->p[(int)(u * 7777) % t->np];
                    in[i] = isfinite(x) ? x + off[(int)(u * 1e5) % 8] : off[(int)(u * 1e5) % 8];
                } else if (u < 0.57) {
                    in[i] = (int)(u * 1e4) % 2 ? lo - 1.0 : hi + 1.0; /* out of range (lock-range clips) */
                } else {
                    in[i] += (u - 0.785) * 0.02 * (hi - lo); /* a small step */
                }
            }
            double o1[4], o2[4];
            fz_engine_process(m, in, o1);
            fz_engine_memo_clear(w);
            fz_engine_process(w, in, o2);
            for (int j = 0; j < nout; j++)
                if (memcmp(&o1[j], &o2[j], sizeof(double)))
                    same = 0;
            if (fz_engine_nfired(m) != fz_engine_nfired(w))
                nf_same = 0;
        }
        CHECK(same && nf_same, "24 %s: the pair paths and the general code differ (outputs %d, nfired %d)",
              c ? "thesis" : "tracking", same, nf_same);
        printf("24 pair paths vs general, %s controller (grid2 %d of %d outputs): %s\n", c ? "thesis" : "tracking", g2,
               nout, same && nf_same ? "identical" : "DIFFER");
        fz_engine_free(m);
        fz_engine_free(w);
    }
    fz_engine_free(NULL);
    printf("%s (%d failures)\n", failures ? "FAILED" : "passed", failures);
    return failures ? 1 : 0;
}
