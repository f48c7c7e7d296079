/* test_fuzzy_fll.c: our engine against Debian's fuzzylite 6.0.
 *
 * usage: test_fuzzy_fll THESIS.fll FUZZYLITE_EXE WORKDIR [FLL...]
 *
 * For three controllers (the shipped thesis controller; a copy with every
 * breakpoint randomly perturbed and random rule weights, Minimum operators;
 * the same with AlgebraicProduct conjunction and implication), all with
 * `Centroid 10000`:
 *   1. export with fz_engine_write, read back, parameters identical;
 *   2. fuzzylite evaluates the exported FLL on NPTS inputs (fixed seed; a
 *      tenth of the coordinates snapped to term vertices);
 *   3. assert |ours - fuzzylite| <= 1e-7 * (output range) for our
 *      discretised centroid (same N), and <= 1e-6 * range (TOL_EXACT: the
 *      discretisation error of fuzzylite's N = 10000) for our exact
 *      centroid; report the exact - discretised difference (asserted
 *      below 1e-6 of the range too).
 * Then each further FLL (tests/data/fll/good/: every term type, hedge and
 * rule form; a MATLAB .fis converted by fuzzylite; the thesis controller
 * with parenthesised rules), and each also with AlgebraicProduct/Sum
 * operators, the same way on a grid of inputs (each input over its range
 * and 5% beyond, grid points on the term parameters included) plus the
 * random points; a file whose own N is below 10000 (crane_matlab: MATLAB's
 * 100) is checked at its N (discretised centroid only) and at N = 10000.
 * The exact centroid's difference from fuzzylite's midpoint sum is the
 * latter's discretisation error (1e-8 to 1e-7 of the range here; the jumps
 * of a Rectangle on an output would make it dx / 2, so all_terms.fll puts
 * them on the cells' boundaries).
 * Before that (without fuzzylite): thesis_parens.fll gives the thesis
 * controller's outputs bit for bit on the grid (min distributes over max).
 * Exit 77 (ctest SKIP) if the fuzzylite program is absent.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"
#include "fuzzy.h"

#define NPTS 1500
#define TOL 1e-7       /* our discretised centroid against fuzzylite's (same N) */
#define TOL_EXACT 1e-6 /* our exact centroid against fuzzylite's N = 10000 midpoint sum: its
                        * discretisation error, not ours (e.g. a term clipped at degree 2e-6
                        * has edges 1e-6 wide, far below the cell, and moves the sum by 1e-7
                        * of the range; a perturbed Triangle's steep edge likewise); the exact
                        * centroid's own accuracy is checked in test_fuzzy_engine.c */

static int grid_mode; /* the points: a grid (then random) instead of random */

static unsigned long long rng = 88172645463325252ULL;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

#include "check.h"

static char *replace_all(const char *s, const char *from, const char *to)
{
    size_t nf = strlen(from), nt = strlen(to), cnt = 0;
    for (const char *p = strstr(s, from); p; p = strstr(p + nf, from))
        cnt++;
    char *out = malloc(strlen(s) + cnt * (nt > nf ? nt - nf : 0) + 1), *o = out;
    const char *p = s;
    for (const char *q = strstr(p, from); q; q = strstr(p, from)) {
        memcpy(o, p, (size_t)(q - p));
        o += q - p;
        memcpy(o, to, nt);
        o += nt;
        p = q + nf;
    }
    strcpy(o, p);
    return out;
}

/* Perturb every breakpoint by up to 10% of its variable's range, then sort
 * within each term so the order holds; rule weights uniform in [0.3, 1]. */
static void perturb(fz_engine *e)
{
    int np = fz_engine_nparams(e);
    double *p = malloc((size_t)np * sizeof *p);
    fz_engine_get_params(e, p);
    char name[128];
    int k = 0;
    while (k < np) {
        /* group of one term: same "var.term." prefix */
        fz_engine_param_name(e, k, name, sizeof name);
        char *dot = strrchr(name, '.');
        size_t pl = (size_t)(dot - name);
        int k1 = k + 1;
        char other[128];
        while (k1 < np && !strncmp(fz_engine_param_name(e, k1, other, sizeof other), name, pl) &&
               other[pl] == '.' && !strchr(other + pl + 1, '.'))
            k1++;
        double lo, hi, span = 1.0;
        int vi = -1;
        char var[128];
        memcpy(var, name, pl);
        var[pl] = '\0';
        *strchr(var, '.') = '\0';
        if ((vi = fz_engine_input_index(e, var)) >= 0)
            fz_engine_input_range(e, vi, &lo, &hi), span = hi - lo;
        else if ((vi = fz_engine_output_index(e, var)) >= 0)
            fz_engine_output_range(e, vi, &lo, &hi), span = hi - lo;
        for (int q = k; q < k1; q++)
            p[q] += (urand() - 0.5) * 0.2 * span * 0.25;
        qsort(p + k, (size_t)(k1 - k), sizeof *p, rtg_cmp_double);
        k = k1;
    }
    fz_result r = fz_engine_set_params(e, p);
    CHECK(r == FZ_OK, "set_params on perturbed: %s", fz_engine_error(e));
    for (int i = 0; i < fz_engine_nrules(e); i++)
        fz_engine_set_rule_weight(e, i, 0.3 + 0.7 * urand());
    free(p);
}

/* vertices of input i's terms, to snap some coordinates onto them */
static void input_point(fz_engine *e, double *x, const double *const *verts, const int *nverts)
{
    for (int i = 0; i < fz_engine_ninputs(e); i++) {
        double lo, hi;
        fz_engine_input_range(e, i, &lo, &hi);
        if (urand() < 0.1 && nverts[i] > 0)
            x[i] = verts[i][(int)(urand() * nverts[i]) % nverts[i]];
        else
            x[i] = lo - 0.05 * (hi - lo) + 1.1 * (hi - lo) * urand();
    }
}

/* check_exact: assert the exact centroid too (0 when the file's own N is too
 * coarse for the exact centroid to agree with fuzzylite's midpoint sum) */
static int run_one_x(const char *label, fz_engine *e, const char *fzl, const char *dir, int check_exact)
{
    char fll[1024], in[1024], out[1024], cmd[4096];
    snprintf(fll, sizeof fll, "%s/%s.fll", dir, label);
    snprintf(in, sizeof in, "%s/%s_in.fld", dir, label);
    snprintf(out, sizeof out, "%s/%s_out.fld", dir, label);
    FILE *f = fopen(fll, "w");
    if (!f || fz_engine_write(e, f) != FZ_OK) {
        printf("cannot write %s\n", fll);
        return 1;
    }
    fclose(f);
    /* 1. round trip */
    fz_engine *back = fz_engine_load(fll);
    CHECK(fz_engine_status(back) == FZ_OK, "reload %s: %s", fll, fz_engine_error(back));
    if (fz_engine_status(back) != FZ_OK)
        return 1;
    int np = fz_engine_nparams(e);
    double *p0 = malloc((size_t)np * sizeof *p0 + 1), *p1 = malloc((size_t)np * sizeof *p1 + 1);
    fz_engine_get_params(e, p0);
    fz_engine_get_params(back, p1);
    CHECK(fz_engine_nparams(back) == np && !memcmp(p0, p1, (size_t)np * sizeof *p0),
          "%s: parameters differ after write/read", label);
    for (int r = 0; r < fz_engine_nrules(e); r++)
        CHECK(fz_engine_rule_weight(e, r) == fz_engine_rule_weight(back, r), "%s: weight of rule %d", label, r);
    free(p0);
    free(p1);
    fz_engine_free(back);

    /* 2. inputs */
    int ni = fz_engine_ninputs(e), no = fz_engine_noutputs(e);
    double *verts[16];
    int nverts[16];
    if (ni > 16 || no > 8) {
        printf("%s: too many variables for this test\n", label);
        return 1;
    }
    {
        /* the parameters of each input in order; names start with the var */
        int n = fz_engine_nparams(e);
        double *p = malloc((size_t)n * sizeof *p + 1);
        fz_engine_get_params(e, p);
        char name[128];
        for (int i = 0; i < ni; i++) {
            verts[i] = malloc((size_t)n * sizeof(double) + 1);
            nverts[i] = 0;
            size_t l = strlen(fz_engine_input_name(e, i));
            for (int k = 0; k < n; k++) {
                fz_engine_param_name(e, k, name, sizeof name);
                if (!strncmp(name, fz_engine_input_name(e, i), l) && name[l] == '.')
                    verts[i][nverts[i]++] = p[k];
            }
        }
        free(p);
    }
    double *X = malloc((size_t)NPTS * (size_t)ni * sizeof *X);
    int ngrid = 0, per = 1;
    if (grid_mode) {
        while (ni > 0 && pow(per + 1, ni) <= NPTS * 0.8)
            per++;
        ngrid = (int)pow(per, ni);
    }
    f = fopen(in, "w");
    for (int s = 0; s < NPTS; s++) {
        if (s < ngrid) {
            /* grid over [lo - 5%, hi + 5%]; every third coordinate snapped to a parameter */
            int idx = s;
            for (int i = 0; i < ni; i++) {
                double lo, hi;
                fz_engine_input_range(e, i, &lo, &hi);
                int g = idx % per;
                idx /= per;
                double x = lo - 0.05 * (hi - lo) + 1.1 * (hi - lo) * g / (per - 1);
                if (g % 3 == 1 && nverts[i] > 0)
                    x = verts[i][(g / 3) % nverts[i]];
                X[s * ni + i] = x;
            }
        } else {
            input_point(e, X + s * ni, (const double *const *)verts, nverts);
        }
        for (int i = 0; i < ni; i++)
            fprintf(f, "%s%.17g", i ? " " : "", X[s * ni + i]);
        fputc('\n', f);
    }
    fclose(f);
    for (int i = 0; i < ni; i++)
        free(verts[i]);
    snprintf(cmd, sizeof cmd, "'%s' -i '%s' -of fld -d '%s' -o '%s' -decimals 15 > /dev/null 2>&1", fzl, fll,
             in, out);
    int rc = system(cmd);
    CHECK(rc == 0, "%s: fuzzylite failed (%d): %s", label, rc, cmd);
    if (rc != 0)
        return 1;

    /* 3. compare */
    f = fopen(out, "r");
    char line[4096];
    if (!f || !fgets(line, sizeof line, f)) { /* header */
        printf("cannot read %s\n", out);
        return 1;
    }
    double maxd_disc[8] = {0}, maxd_exact[8] = {0}, maxd_ed[8] = {0};
    double yd[8], ye[8], yf[8];
    int n = 0;
    while (fgets(line, sizeof line, f) && n < NPTS) {
        char *q = line, *end;
        for (int i = 0; i < ni; i++)
            strtod(q, &end), q = end;
        for (int j = 0; j < no; j++)
            yf[j] = strtod(q, &end), q = end;
        const double *x = X + n * ni;
        fz_engine_set_centroid(e, FZ_CENTROID_DISCRETE);
        fz_engine_process(e, x, yd);
        fz_engine_set_centroid(e, FZ_CENTROID_EXACT);
        fz_engine_process(e, x, ye);
        for (int j = 0; j < no; j++) {
            double lo, hi;
            fz_engine_output_range(e, j, &lo, &hi);
            double R = hi - lo;
            if (isnan(yf[j]) || isnan(yd[j]) || isnan(ye[j])) {
                CHECK(isnan(yf[j]) && isnan(yd[j]) && isnan(ye[j]), "%s: point %d output %d: NaN mismatch", label,
                      n, j);
                continue;
            }
            double dd = fabs(yd[j] - yf[j]) / R, de = fabs(ye[j] - yf[j]) / R, ed = fabs(ye[j] - yd[j]) / R;
            if (dd > maxd_disc[j])
                maxd_disc[j] = dd;
            if (de > maxd_exact[j])
                maxd_exact[j] = de;
            if (ed > maxd_ed[j])
                maxd_ed[j] = ed;
            if (dd > TOL || de > TOL_EXACT)
                printf("  %s point %d out %d: fuzzylite %.12g discrete %.12g exact %.12g\n", label, n, j, yf[j], yd[j],
                       ye[j]);
        }
        n++;
    }
    fclose(f);
    free(X);
    CHECK(n == NPTS, "%s: fuzzylite wrote %d of %d rows", label, n, NPTS);
    for (int j = 0; j < no; j++) {
        printf("%-10s %-4s N=%d  max|discrete-fuzzylite|/range %.3g  max|exact-fuzzylite|/range %.3g  "
               "max|exact-discrete|/range %.3g\n",
               label, fz_engine_output_name(e, j), fz_engine_resolution(e, j), maxd_disc[j], maxd_exact[j], maxd_ed[j]);
        CHECK(maxd_disc[j] <= TOL, "%s: discretised centroid differs from fuzzylite", label);
        if (check_exact) {
            CHECK(maxd_exact[j] <= TOL_EXACT, "%s: exact centroid differs from fuzzylite", label);
            CHECK(maxd_ed[j] <= TOL_EXACT, "%s: exact and discretised centroids differ", label);
        }
    }
    return 0;
}

static int run_one(const char *label, fz_engine *e, const char *fzl, const char *dir)
{
    return run_one_x(label, e, fzl, dir, 1);
}

/* a further file: at its own N (the exact centroid asserted only if N >=
 * 10000), then, if coarser, at N = 10000 */
static void run_file(const char *label, fz_engine *x, const char *fzl, const char *dir)
{
    int coarse = 0;
    for (int j = 0; j < fz_engine_noutputs(x); j++)
        if (fz_engine_resolution(x, j) < 10000)
            coarse = 1;
    run_one_x(label, x, fzl, dir, !coarse);
    if (coarse) {
        char l2[300];
        snprintf(l2, sizeof l2, "%s_N10000", label);
        fz_engine_set_resolution(x, -1, 10000);
        run_one(l2, x, fzl, dir);
    }
}

/* thesis_parens.fll (rules merged with parentheses and 'or') against the
 * thesis controller: identical outputs on a grid, both centroids */
static void same_as_thesis(fz_engine *th, const char *path)
{
    fz_engine *pe = fz_engine_load(path);
    CHECK(fz_engine_status(pe) == FZ_OK, "%s: %s", path, fz_engine_error(pe));
    if (fz_engine_status(pe) != FZ_OK) {
        fz_engine_free(pe);
        return;
    }
    CHECK(fz_engine_nrules(pe) < fz_engine_nrules(th), "thesis_parens has fewer rules (%d)", fz_engine_nrules(pe));
    int ni = fz_engine_ninputs(th), bad = 0, npts = 0;
    double in[8], y0[4], y1[4];
    for (int c = 0; c < 2; c++) {
        fz_engine_set_centroid(th, c ? FZ_CENTROID_DISCRETE : FZ_CENTROID_EXACT);
        fz_engine_set_centroid(pe, c ? FZ_CENTROID_DISCRETE : FZ_CENTROID_EXACT);
        for (int s = 0; s < 3000; s++) {
            for (int i = 0; i < ni; i++) {
                double lo, hi;
                fz_engine_input_range(th, i, &lo, &hi);
                in[i] = lo + (hi - lo) * urand();
            }
            /* Dx within the gates half of the time, tgo below 20/3 s */
            if (s % 2)
                in[0] = -6.5 + 13 * urand();
            if (s % 3)
                in[4] = 8 * urand();
            fz_engine_process(th, in, y0);
            fz_engine_process(pe, in, y1);
            for (int j = 0; j < fz_engine_noutputs(th); j++)
                if (memcmp(&y0[j], &y1[j], sizeof y0[j]))
                    bad++;
            npts++;
        }
    }
    printf("thesis_parens: %d points, %d outputs differ from thesis.fll\n", npts, bad);
    CHECK(bad == 0, "thesis_parens differs from the thesis controller at %d outputs", bad);
    fz_engine_set_centroid(th, FZ_CENTROID_EXACT);
    fz_engine_free(pe);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: %s THESIS.fll FUZZYLITE_EXE WORKDIR [FLL...]\n", argv[0]);
        return 2;
    }
    fz_engine *e = fz_engine_load(argv[1]);
    if (fz_engine_status(e) != FZ_OK) {
        printf("FAIL: %s\n", fz_engine_error(e));
        return 1;
    }
    unsigned long long rng0 = rng; /* the random controllers below as before */
    for (int a = 4; a < argc; a++)
        if (strstr(argv[a], "thesis_parens"))
            same_as_thesis(e, argv[a]);
    rng = rng0;
    if (!*argv[2] || access(argv[2], X_OK) != 0 || strstr(argv[2], "NOTFOUND")) {
        printf("fuzzylite program not found (%s): skipped\n", argv[2]);
        fz_engine_free(e);
        return failures ? 1 : 77;
    }
    run_one("thesis", e, argv[2], argv[3]);

    fz_engine *pm = fz_engine_clone(e);
    perturb(pm);
    run_one("perturbed", pm, argv[2], argv[3]);

    /* the same perturbed controller with AlgebraicProduct operators */
    char path[1024];
    snprintf(path, sizeof path, "%s/perturbed.fll", argv[3]);
    char *txt = slurp(path);
    char *t1 = replace_all(txt, "conjunction: Minimum", "conjunction: AlgebraicProduct");
    char *t2 = replace_all(t1, "implication: Minimum", "implication: AlgebraicProduct");
    fz_engine *pp = fz_engine_parse(t2, "product");
    CHECK(fz_engine_status(pp) == FZ_OK, "product engine: %s", fz_engine_error(pp));
    if (fz_engine_status(pp) == FZ_OK)
        run_one("product", pp, argv[2], argv[3]);
    free(txt);
    free(t1);
    free(t2);
    fz_engine_free(pp);
    fz_engine_free(pm);
    fz_engine_free(e);

    /* the further FLL files, on a grid, as written and with product operators */
    grid_mode = 1;
    for (int a = 4; a < argc; a++) {
        char label[256];
        const char *base = strrchr(argv[a], '/') ? strrchr(argv[a], '/') + 1 : argv[a];
        snprintf(label, sizeof label, "%.*s", (int)strcspn(base, "."), base);
        fz_engine *x = fz_engine_load(argv[a]);
        CHECK(fz_engine_status(x) == FZ_OK, "%s: %s", argv[a], fz_engine_error(x));
        if (fz_engine_status(x) == FZ_OK)
            run_file(label, x, argv[2], argv[3]);
        fz_engine_free(x);
        char *ft = slurp(argv[a]);
        char *u1 = replace_all(ft, "conjunction: Minimum", "conjunction: AlgebraicProduct");
        char *u2 = replace_all(u1, "disjunction: Maximum", "disjunction: AlgebraicSum");
        char *u3 = replace_all(u2, "implication: Minimum", "implication: AlgebraicProduct");
        strncat(label, "_product", sizeof label - strlen(label) - 1);
        x = fz_engine_parse(u3, label);
        CHECK(fz_engine_status(x) == FZ_OK, "%s: %s", label, fz_engine_error(x));
        if (fz_engine_status(x) == FZ_OK)
            run_file(label, x, argv[2], argv[3]);
        fz_engine_free(x);
        free(ft);
        free(u1);
        free(u2);
        free(u3);
    }
    printf("%s (%d failures)\n", failures ? "FAILED" : "passed", failures);
    return failures ? 1 : 0;
}
