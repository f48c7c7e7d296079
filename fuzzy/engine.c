/* engine.c: Mamdani inference and centroid defuzzification.
 *
 * Membership functions follow fuzzylite 6.0 term by term, including its
 * tolerant comparisons (|a - b| < 1e-6 counts as equal), so that the
 * discretised centroid reproduces fuzzylite's numbers. The exact centroid
 * integrates the aggregated shape
 *     mu(x) = max_k I(T_k(x), d_k),   I = min (clip) or product (scale),
 * over the output range. mu is piecewise linear: on each interval between
 * consecutive breakpoints (term vertices, and the points where a sloped edge
 * meets its clip level d_k) every I(T_k, d_k) is linear, and the maximum of
 * lines is their upper envelope, found by walking the crossings. For a
 * linear piece y(x) on [x0, x1]
 *     int y dx   = (x1 - x0) (y0 + y1) / 2
 *     int x y dx = (x1 - x0) (y0 (2 x0 + x1) + y1 (x0 + 2 x1)) / 6,
 * and the centroid is the ratio of the sums. Everything the inference needs
 * is allocated at load (fz_engine_finish); fz_engine_process allocates
 * nothing. It remembers, between inferences, what depends only on an input
 * (its memberships, the rule masks of its terms that are 0, the terms in
 * support around it) and each output's last centroid with its degrees
 * (fz_var's memos, cleared whenever the engine changes): a closed loop's
 * inputs move little from one period to the next. The memos and the
 * compiled rules (fz_fast) give the results of the plain evaluation bit for
 * bit (tests/test_fuzzy_engine.c 23).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fz_impl.h"
#include "crane.h"

const char *fz_result_to_string(fz_result r)
{
    switch (r) {
    case FZ_OK: return "ok";
    case FZ_ERR_PARSE: return "malformed FLL";
    case FZ_ERR_INPUT: return "bad input";
    case FZ_ERR_NOMEM: return "out of memory";
    case FZ_ERR_IO: return "i/o error";
    case FZ_ERR_MODEL: return "crane model failure";
    case FZ_ERR_NAN: return "output is NaN";
    }
    return "unknown result";
}

char *fz_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = rtg_malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* fuzzylite's Op::isEq / isLt / isLE / isGt */
static int eq(double a, double b) { return a == b || fabs(a - b) < FZ_MACHEPS; }
static int lt(double a, double b) { return !eq(a, b) && a < b; }
static int le(double a, double b) { return eq(a, b) || a < b; }
static int gt(double a, double b) { return !eq(a, b) && a > b; }
static int ge(double a, double b) { return eq(a, b) || a > b; }

const char *const fz_kind_name[FZ_KIND_N] = {
    "Triangle", "Trapezoid", "Ramp", "Rectangle", "Gaussian", "GaussianProduct", "Bell",
    "Sigmoid", "SShape", "ZShape", "PiShape", "Cosine", "Spike", "Discrete"};
const int fz_kind_np[FZ_KIND_N] = {3, 4, 2, 2, 2, 4, 3, 2, 2, 2, 4, 2, 2, 0};

int fz_kind_linear(fz_kind k)
{
    return k == FZ_TRIANGLE || k == FZ_TRAPEZOID || k == FZ_RAMP || k == FZ_RECTANGLE || k == FZ_DISCRETE;
}

const char *const fz_hedge_name[6] = {"not", "very", "somewhat", "seldom", "extremely", "any"};

/* fuzzylite 6.0's hedges (src/hedge/) */
double fz_hedge_apply(int h, double x)
{
    switch (h) {
    case FZ_H_NOT: return 1.0 - x;
    case FZ_H_VERY: return x * x;
    case FZ_H_SOMEWHAT: return sqrt(x);
    case FZ_H_SELDOM: return le(x, 0.5) ? sqrt(0.5 * x) : (1.0 - sqrt(0.5 * (1.0 - x)));
    case FZ_H_EXTREMELY: return le(x, 0.5) ? 2.0 * x * x : (1.0 - 2.0 * (1.0 - x) * (1.0 - x));
    case FZ_H_ANY: return 1.0;
    }
    return x;
}

/* Discrete: fuzzylite's lower_bound search and Op::scale, on sorted x */
static double discrete_mu(const fz_term *t, double x, int tolerant)
{
    const double *xy = t->xy;
    int n = t->nxy;
    if (tolerant ? le(x, xy[0]) : x <= xy[0])
        return t->height * xy[1];
    if (tolerant ? ge(x, xy[2 * (n - 1)]) : x >= xy[2 * (n - 1)])
        return t->height * xy[2 * (n - 1) + 1];
    int lo = 0, hi = n - 1; /* first index with x_i >= x, in (0, n-1] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (xy[2 * mid] < x)
            lo = mid;
        else
            hi = mid;
    }
    if (tolerant && eq(x, xy[2 * hi]))
        return t->height * xy[2 * hi + 1];
    double x0 = xy[2 * lo], y0 = xy[2 * lo + 1], x1 = xy[2 * hi], y1 = xy[2 * hi + 1];
    return t->height * ((y1 - y0) / (x1 - x0) * (x - x0) + y0);
}

/* SShape / ZShape / PiShape halves, fuzzylite's expressions */
static double s_half(double x, double a, double b, int tolerant)
{
    if (tolerant ? le(x, a) : x <= a)
        return 0.0;
    if (tolerant ? le(x, 0.5 * (a + b)) : x <= 0.5 * (a + b))
        return 2.0 * pow((x - a) / (b - a), 2);
    if (tolerant ? lt(x, b) : x < b)
        return 1.0 - 2.0 * pow((x - b) / (b - a), 2);
    return 1.0;
}

static double z_half(double x, double a, double b, int tolerant)
{
    if (tolerant ? le(x, a) : x <= a)
        return 1.0;
    if (tolerant ? le(x, 0.5 * (a + b)) : x <= 0.5 * (a + b))
        return 1.0 - 2.0 * pow((x - a) / (b - a), 2);
    if (tolerant ? lt(x, b) : x < b)
        return 2.0 * pow((x - b) / (b - a), 2);
    return 0.0;
}

/* The terms beyond Triangle, Trapezoid and Ramp, as fuzzylite 6.0 computes
 * them (src/term/); tolerant: its 1e-6 comparisons, else exact ones. */
static double term_mu_more(const fz_term *t, double x, int tolerant)
{
    const double *p = t->p, h = t->height;
    switch (t->kind) {
    case FZ_RECTANGLE:
        if (tolerant ? (ge(x, p[0]) && le(x, p[1])) : (x >= p[0] && x <= p[1]))
            return h * 1.0;
        return h * 0.0;
    case FZ_GAUSSIAN:
        return h * exp((-(x - p[0]) * (x - p[0])) / (2.0 * p[1] * p[1]));
    case FZ_GAUSSPROD: {
        double a = 1.0, b = 1.0;
        if (tolerant ? lt(x, p[0]) : x < p[0])
            a = exp((-(x - p[0]) * (x - p[0])) / (2.0 * p[1] * p[1]));
        if (tolerant ? gt(x, p[2]) : x > p[2])
            b = exp((-(x - p[2]) * (x - p[2])) / (2.0 * p[3] * p[3]));
        return h * a * b;
    }
    case FZ_BELL:
        return h * (1.0 / (1.0 + pow(fabs((x - p[0]) / p[1]), 2.0 * p[2])));
    case FZ_SIGMOID:
        return h * 1.0 / (1.0 + exp(-p[1] * (x - p[0])));
    case FZ_SSHAPE:
        return h * s_half(x, p[0], p[1], tolerant);
    case FZ_ZSHAPE:
        return h * z_half(x, p[0], p[1], tolerant);
    case FZ_PISHAPE:
        return h * s_half(x, p[0], p[1], tolerant) * z_half(x, p[2], p[3], tolerant);
    case FZ_COSINE: {
        if (tolerant ? (lt(x, p[0] - 0.5 * p[1]) || gt(x, p[0] + 0.5 * p[1]))
                     : (x < p[0] - 0.5 * p[1] || x > p[0] + 0.5 * p[1]))
            return h * 0.0;
        const double pi = 4.0 * atan(1.0);
        return h * (0.5 * (1.0 + cos(2.0 / p[1] * pi * (x - p[0]))));
    }
    case FZ_SPIKE:
        return h * exp(-fabs(10.0 / p[1] * (x - p[0])));
    case FZ_DISCRETE:
        return discrete_mu(t, x, tolerant);
    default:
        return 0.0;
    }
}

#if defined(__GNUC__)
#define FZ_INLINE inline __attribute__((always_inline))
#else
#define FZ_INLINE inline
#endif
static FZ_INLINE double term_mu_tol(const fz_term *t, double x);

double fz_term_mu(const fz_term *t, double x) { return term_mu_tol(t, x); }

/* term_mu_tol's Triangle (x not NaN: the same value for NaN unless p[2] is inf) */
static FZ_INLINE double tri_mu(const fz_term *t, double x)
{
    const double *p = t->p, h = t->height;
    if (p[0] - x >= FZ_MACHEPS || x - p[2] >= FZ_MACHEPS)
        return 0.0;
    const double d1 = x - p[1];
    if (fabs(d1) < FZ_MACHEPS)
        return h;
    if (d1 < 0.0)
        return p[0] == -INFINITY ? h : h * (x - p[0]) / (p[1] - p[0]);
    return p[2] == INFINITY ? h : h * (p[2] - x) / (p[2] - p[1]);
}

/* fz_term_mu, inlined where the engine evaluates its inputs */
static FZ_INLINE double term_mu_tol(const fz_term *t, double x)
{
    const double *p = t->p, h = t->height;
    if (isnan(x))
        return NAN;
    /* The tolerant comparisons, each as one subtraction against FZ_MACHEPS
     * (fabs(a - b) is the exact |b - a|; the breakpoints are ordered,
     * fz_term_check; +-inf vertices give +-inf differences):
     *   lt(x, p) <=> p - x >= eps,  gt(x, p) <=> x - p >= eps,
     *   eq(x, p) <=> |x - p| < eps, le(x, p) <=> x - p < eps. */
    switch (t->kind) {
    case FZ_TRIANGLE:
        return tri_mu(t, x);
    case FZ_TRAPEZOID:
        if (p[0] - x >= FZ_MACHEPS || x - p[3] >= FZ_MACHEPS)
            return 0.0;
        if (p[1] - x >= FZ_MACHEPS) {
            if (p[0] == -INFINITY)
                return h;
            double v = (x - p[0]) / (p[1] - p[0]);
            return h * (v < 1.0 ? v : 1.0);
        }
        if (x - p[2] < FZ_MACHEPS)
            return h;
        if (p[3] - x >= FZ_MACHEPS)
            return p[3] == INFINITY ? h : h * (p[3] - x) / (p[3] - p[2]);
        return p[3] == INFINITY ? h : 0.0;
    case FZ_RAMP:
        if (eq(p[0], p[1]))
            return 0.0;
        if (lt(p[0], p[1])) {
            if (le(x, p[0]))
                return 0.0;
            if (ge(x, p[1]))
                return h;
            return h * (x - p[0]) / (p[1] - p[0]);
        }
        if (ge(x, p[0]))
            return 0.0;
        if (le(x, p[1]))
            return h;
        return h * (p[0] - x) / (p[0] - p[1]);
    default:
        return term_mu_more(t, x, 1);
    }
}

/* The ideal (tolerance-free) membership, for the exact integral: for the
 * piecewise-linear kinds linear between consecutive vertices, so it may be
 * sampled inside an interval. */
static double term_mu_ideal(const fz_term *t, double x)
{
    const double *p = t->p, h = t->height;
    switch (t->kind) {
    case FZ_TRIANGLE:
        if (x < p[0] || x > p[2])
            return 0.0;
        if (x < p[1])
            return p[0] == -INFINITY ? h : h * (x - p[0]) / (p[1] - p[0]);
        if (x > p[1])
            return p[2] == INFINITY ? h : h * (p[2] - x) / (p[2] - p[1]);
        return h;
    case FZ_TRAPEZOID:
        if (x < p[0] || x > p[3])
            return 0.0;
        if (x < p[1])
            return p[0] == -INFINITY ? h : h * (x - p[0]) / (p[1] - p[0]);
        if (x <= p[2])
            return h;
        return p[3] == INFINITY ? h : h * (p[3] - x) / (p[3] - p[2]);
    case FZ_RAMP:
        if (p[0] == p[1])
            return 0.0;
        if (p[0] < p[1])
            return x <= p[0] ? 0.0 : x >= p[1] ? h : h * (x - p[0]) / (p[1] - p[0]);
        return x >= p[0] ? 0.0 : x <= p[1] ? h : h * (p[0] - x) / (p[0] - p[1]);
    default:
        return term_mu_more(t, x, 0);
    }
}

static void sort_doubles(double *a, int n);

static double tnorm(fz_op op, double a, double b)
{
    if (op == FZ_OP_PRODUCT)
        return a * b;
    return a < b ? a : b; /* Minimum (and the default for "none") */
}

static double snorm(fz_op op, double a, double b)
{
    if (op == FZ_OP_SUM)
        return a + b - a * b;
    return a > b ? a : b;
}

/* ------------------------------------------------------------------ */
/* Buffers                                                             */
/* ------------------------------------------------------------------ */
/* The exact centroid's grid of output v (fz_var; at load and whenever the
 * parameters change): when every term is a Triangle or Trapezoid whose
 * finite vertices strictly increase, each term is continuous and linear
 * between consecutive grid points, so its line on an interval is given by
 * its values at the ends. Otherwise (or with more than FZ_GRID_MAXT terms)
 * grid_ok = 0 and centroid_exact takes its general path. */
/* Where input term t is surely 0: more than twice fuzzylite's tolerance
 * (FZ_MACHEPS) outside a Triangle's or Trapezoid's ends (fz_term_mu is then
 * 0: its comparisons are outside the tolerance); nowhere for other kinds. */
static void term_support(fz_term *t)
{
    int pl = t->kind == FZ_TRIANGLE ? 2 : t->kind == FZ_TRAPEZOID ? 3 : -1;
    t->s0 = pl > 0 ? t->p[0] - 2.0 * FZ_MACHEPS : -INFINITY;
    t->s1 = pl > 0 ? t->p[pl] + 2.0 * FZ_MACHEPS : INFINITY;
    if (isnan(t->s0) || isnan(t->s1)) {
        t->s0 = -INFINITY;
        t->s1 = INFINITY;
    }
}

static void grid_build(fz_var *v)
{
    v->grid_ok = 0;
    v->grid2 = 0;
    v->ng = 0;
    if (v->nterms > FZ_GRID_MAXT || !(v->max > v->min))
        return;
    double *gx = v->gx;
    int ng = 0;
    gx[ng++] = v->min;
    gx[ng++] = v->max;
    for (int k = 0; k < v->nterms; k++) {
        const fz_term *t = &v->terms[k];
        int np = t->kind == FZ_TRIANGLE ? 3 : t->kind == FZ_TRAPEZOID ? 4 : 0;
        if (!np)
            return;
        double last = -INFINITY;
        for (int q = 0; q < np; q++) {
            double p = t->p[q];
            if (!isfinite(p))
                continue;
            if (!(p > last))
                return; /* a vertical edge (or a point): not continuous */
            last = p;
            if (p > v->min && p < v->max)
                gx[ng++] = p;
        }
    }
    sort_doubles(gx, ng);
    int m = 1;
    for (int i = 1; i < ng; i++)
        if (gx[i] > gx[m - 1])
            gx[m++] = gx[i];
    ng = m;
    int ne = 0;
    for (int k = 0; k < v->nterms; k++) {
        v->gfirst[k] = ng;
        v->glast[k] = -1;
    }
    for (int g = 0; g + 1 < ng; g++) {
        v->goff[g] = ne;
        for (int k = 0; k < v->nterms; k++) {
            double y0 = term_mu_ideal(&v->terms[k], gx[g]), y1 = term_mu_ideal(&v->terms[k], gx[g + 1]);
            if (y0 == 0.0 && y1 == 0.0)
                continue;
            if (g < v->gfirst[k])
                v->gfirst[k] = g;
            v->glast[k] = g;
            v->gk[ne] = k;
            v->gy0[ne] = y0;
            v->gy1[ne] = y1;
            ne++;
        }
    }
    v->goff[ng - 1] = ne;
    v->ng = ng;
    v->grid_ok = 1;
    /* grid2: at most two terms an interval and gfirst, glast non-decreasing in
     * k (a Ruspini partition's shape): centroid_grid2 */
    int g2 = 1;
    for (int g = 0; g + 1 < ng && g2; g++)
        g2 = v->goff[g + 1] - v->goff[g] <= 2;
    for (int k = 0; k < v->nterms && g2; k++)
        g2 = v->glast[k] >= v->gfirst[k] && (k == 0 || (v->gfirst[k] >= v->gfirst[k - 1] && v->glast[k] >= v->glast[k - 1]));
    v->grid2 = g2;
}

/* Which rule blocks are tables (fz_block.table): their rules are found from
 * the two inputs' terms that are not 0 instead of by the rule masks (when
 * the rules fill at least half the table). A rule
 * there is "A is a and B is b" (either order: min and product commute) with
 * one consequent without hedges; the block's degrees per output term are
 * the largest over its rules in any order, so the table gives the same
 * results as the walk over the rules. Returns 0, or -1 out of memory. */
static int table_rule(const fz_rule *ru, int *va, int *ta, int *vb, int *tb)
{
    if (ru->nante != 3 || ru->chain != FZ_N_AND || ru->ncons != 1 || ru->cons[0].nhedge)
        return 0;
    const fz_node *n = ru->ante;
    if (n[0].kind != FZ_N_PROP || n[1].kind != FZ_N_PROP || n[0].prop.nhedge || n[1].prop.nhedge ||
        n[0].prop.term < 0 || n[1].prop.term < 0)
        return 0;
    *va = n[0].prop.var, *ta = n[0].prop.term, *vb = n[1].prop.var, *tb = n[1].prop.term;
    return *va != *vb;
}

static int table_blocks(fz_engine *e)
{
    size_t need = 0;
    for (int b = 0; b < e->nblocks; b++) {
        fz_block *bl = &e->blocks[b];
        bl->table = 0;
        bl->gtab = NULL;
        bl->gcell = NULL;
        int va = 0, ta = 0, vb = 0, tb = 0, ok = bl->nrules > 0 && !e->no_table;
        for (int r = 0; r < bl->nrules && ok; r++) {
            ok = table_rule(&bl->rules[r], &va, &ta, &vb, &tb);
            if (ok && r == 0) {
                bl->ga = va;
                bl->gb = vb;
            }
            ok = ok && ((va == bl->ga && vb == bl->gb) || (va == bl->gb && vb == bl->ga));
        }
        /* dense tables only: a sparse one would visit more empty cells than rules */
        if (ok && 2 * bl->nrules >= e->in[bl->ga].nterms * e->in[bl->gb].nterms) {
            bl->table = 1;
            bl->ntb = e->in[bl->gb].nterms;
            need += (size_t)e->in[bl->ga].nterms * (size_t)bl->ntb;
        }
    }
    /* nz_min: a table cell fires (d >= FZ_MACHEPS) only when both its
     * memberships are >= FZ_MACHEPS when every table block takes the minimum
     * and its weights are in [0, 1] (min(ma, mb) w <= ma, or <= 0): the lists
     * of the terms not 0 then keep only those (the others' cells never fire) */
    e->nz_min = need && !e->no_pair ? FZ_MACHEPS : -INFINITY;
    for (int b = 0; b < e->nblocks; b++) {
        const fz_block *bl = &e->blocks[b];
        if (!bl->table)
            continue;
        if (bl->conj == FZ_OP_PRODUCT)
            e->nz_min = -INFINITY;
        for (int r = 0; r < bl->nrules; r++)
            if (!(bl->rules[r].weight >= 0.0 && bl->rules[r].weight <= 1.0))
                e->nz_min = -INFINITY;
    }
    rtg_free(e->tables);
    e->tables = NULL;
    rtg_free(e->tcells);
    e->tcells = NULL;
    if (!need)
        return 0;
    e->tables = rtg_malloc(need * sizeof(int));
    e->tcells = rtg_calloc(need, sizeof(fz_tcell));
    if (!e->tables || !e->tcells)
        return -1;
    int *t = e->tables;
    fz_tcell *tc = e->tcells;
    for (int b = 0; b < e->nblocks; b++) {
        fz_block *bl = &e->blocks[b];
        if (!bl->table)
            continue;
        size_t n = (size_t)e->in[bl->ga].nterms * (size_t)bl->ntb;
        bl->gtab = t;
        bl->gcell = tc;
        t += n;
        tc += n;
        for (size_t q = 0; q < n; q++)
            bl->gtab[q] = -1;
        for (int r = 0; r < bl->nrules; r++) {
            int va = 0, ta = 0, vb = 0, tb = 0;
            table_rule(&bl->rules[r], &va, &ta, &vb, &tb);
            int a = va == bl->ga ? ta : tb, c = va == bl->ga ? tb : ta;
            size_t q = (size_t)a * bl->ntb + c;
            int *cell = &bl->gtab[q];
            if (*cell >= 0) {
                bl->table = 0; /* (a, b) twice: the walk over the rules */
                break;
            }
            *cell = r;
            const fz_rule *ru = &bl->rules[r];
            bl->gcell[q].ru = ru;
            bl->gcell[q].ov = &e->out[ru->cons[0].var];
            bl->gcell[q].dg = &e->out[ru->cons[0].var].deg[ru->cons[0].term];
        }
    }
    return 0;
}

/* Forget fz_engine_process's memos (fz_var): after anything that changes
 * what an input or a set of degrees maps to (terms, rules, masks, modes). */
void fz_engine_memo_clear(fz_engine *e)
{
    for (int i = 0; i < e->nin; i++)
        e->in[i].memo = e->in[i].zok = e->in[i].cell = 0;
    for (int j = 0; j < e->nout; j++)
        e->out[j].cmemo = 0;
}

int fz_engine_finish(fz_engine *e)
{
    int maxb = 2;
    for (int i = 0; i < e->nin; i++) {
        for (int k = 0; k < e->in[i].nterms; k++)
            term_support(&e->in[i].terms[k]);
        rtg_free(e->in[i].mu_in);
        e->in[i].mu_in = rtg_calloc((size_t)e->in[i].nterms + 1, sizeof(double));
        if (!e->in[i].mu_in)
            return -1;
    }
    for (int j = 0; j < e->nout; j++) {
        fz_var *v = &e->out[j];
        rtg_free(v->deg);
        /* deg, then the centroid grid (grid_build): ng <= 4 nterms + 2 points,
         * at most nterms entries an interval */
        size_t nt = (size_t)v->nterms, ngm = v->nterms <= FZ_GRID_MAXT ? 4 * nt + 2 : 0, ne = ngm * nt;
        v->deg = rtg_calloc(nt + 1 + nt + ngm + 2 * ne + (ngm + 1 + ne + 1) / 2 + 1 + nt, sizeof(double));
        if (!v->deg)
            return -1;
        v->cdeg = v->deg + nt + 1;
        v->gx = v->cdeg + nt;
        v->gy0 = v->gx + ngm;
        v->gy1 = v->gy0 + ne;
        v->goff = (int *)(void *)(v->gy1 + ne);
        v->gk = v->goff + ngm + 1;
        v->gfirst = v->gk + ne;
        v->glast = v->gfirst + nt;
        grid_build(v);
        v->previous = NAN;
        /* breakpoints: range ends; per term its parameters and two clip
         * points (Discrete: each x and one clip point per segment) */
        int nb = 2;
        for (int k = 0; k < v->nterms; k++)
            nb += v->terms[k].np + 2 + 2 * v->terms[k].nxy + 6;
        if (nb > maxb)
            maxb = nb;
    }
    rtg_free(e->xs);
    e->xs = rtg_malloc((size_t)maxb * sizeof(double));
    if (!e->xs)
        return -1;
    e->xs_cap = maxb;
    int maxt = 1;
    for (int j = 0; j < e->nout; j++)
        if (e->out[j].nterms > maxt)
            maxt = e->out[j].nterms;
    rtg_free(e->ya);
    rtg_free(e->yb);
    e->ya = rtg_malloc((size_t)maxt * sizeof(double));
    e->yb = rtg_malloc((size_t)maxt * sizeof(double));
    if (!e->ya || !e->yb)
        return -1;
    int maxn = 1;
    for (int b = 0; b < e->nblocks; b++)
        for (int r = 0; r < e->blocks[b].nrules; r++)
            if (e->blocks[b].rules[r].nante > maxn)
                maxn = e->blocks[b].rules[r].nante;
    /* one allocation: the stack, the rule masks, the active-term list */
    int nrules = fz_engine_nrules(e), nterms_in = 0;
    for (int i = 0; i < e->nin; i++)
        nterms_in += e->in[i].nterms;
    int nw = (nrules + 63) / 64;
    if (nw < 1)
        nw = 1;
    size_t nmask = (size_t)nw * ((size_t)nterms_in + 1 + (size_t)e->nin);
    rtg_free(e->stack);
    e->stack = rtg_malloc((size_t)maxn * sizeof(double) + nmask * sizeof(unsigned long long) +
                          ((size_t)maxt + 2 * (size_t)nterms_in + 2 * (size_t)e->nin + 1) * sizeof(int));
    if (!e->stack)
        return -1;
    e->stack_cap = maxn;
    e->nw = nw;
    e->use = (unsigned long long *)(void *)(e->stack + maxn);
    e->live = e->use + (size_t)nw * nterms_in;
    e->zmask = e->live + nw;
    e->act = (int *)(void *)(e->zmask + (size_t)nw * e->nin);
    e->nzk = e->act + maxt;
    e->nzoff = e->nzk + nterms_in;
    e->nnz = e->nzoff + e->nin;
    e->sup = e->nnz + e->nin;
    for (int i = 0, off = 0; i < e->nin; off += e->in[i].nterms, i++)
        e->nzoff[i] = off;
    if (table_blocks(e))
        return -1;
    memset(e->use, 0, nmask * sizeof(unsigned long long));
    e->masked = 0;
    int g = 0;
    for (int b = 0; b < e->nblocks; b++)
        for (int r = 0; r < e->blocks[b].nrules; r++, g++) {
            fz_rule *ru = &e->blocks[b].rules[r];
            int simple = ru->nante == 1 || ru->chain == FZ_N_AND;
            for (int a = 0; a < ru->nante && simple; a++) {
                const fz_node *nd = &ru->ante[a];
                if (nd->kind == FZ_N_PROP && (nd->prop.nhedge || nd->prop.term < 0))
                    simple = 0;
            }
            ru->simple = simple;
            if (!simple || e->blocks[b].table)
                continue; /* (a table block finds its rules by the terms that are not 0) */
            e->masked = 1;
            unsigned long long bit = 1ull << (g % 64);
            for (int a = 0; a < ru->nante; a++) {
                const fz_node *nd = &ru->ante[a];
                if (nd->kind != FZ_N_PROP)
                    continue;
                int off = 0;
                for (int i = 0; i < nd->prop.var; i++)
                    off += e->in[i].nterms;
                e->use[(size_t)(off + nd->prop.term) * nw + g / 64] |= bit;
            }
        }
    /* the compiled simple rules (fz_fast) */
    rtg_free(e->fast);
    e->fast = rtg_calloc((size_t)(nrules > 0 ? nrules : 1), sizeof(fz_fast));
    if (!e->fast)
        return -1;
    g = 0;
    for (int b = 0; b < e->nblocks; b++)
        for (int r = 0; r < e->blocks[b].nrules; r++, g++) {
            const fz_rule *ru = &e->blocks[b].rules[r];
            fz_fast *f = &e->fast[g];
            if (e->no_fast || !ru->simple || e->blocks[b].table || ru->ncons != 1 || ru->cons[0].nhedge ||
                ru->nante > 2 * FZ_FAST_MAXP - 1)
                continue;
            for (int a = 0; a < ru->nante; a = a ? a + 2 : 1)
                f->mu[f->n++] = &e->in[ru->ante[a].prop.var].mu_in[ru->ante[a].prop.term];
            f->term = ru->cons[0].term;
            f->ov = &e->out[ru->cons[0].var];
            f->ru = ru;
        }
    fz_engine_memo_clear(e);
    return 0;
}

static void free_var(fz_var *v)
{
    for (int k = 0; k < v->nterms; k++) {
        rtg_free(v->terms[k].name);
        rtg_free(v->terms[k].xy);
    }
    rtg_free(v->terms);
    rtg_free(v->name);
    rtg_free(v->description);
    rtg_free(v->deg);
    rtg_free(v->mu_in);
}

void fz_engine_destroy_parts(fz_engine *e)
{
    for (int i = 0; i < e->nin; i++)
        free_var(&e->in[i]);
    for (int j = 0; j < e->nout; j++)
        free_var(&e->out[j]);
    for (int b = 0; b < e->nblocks; b++) {
        fz_block *bl = &e->blocks[b];
        for (int r = 0; r < bl->nrules; r++) {
            rtg_free(bl->rules[r].ante);
            rtg_free(bl->rules[r].cons);
            rtg_free(bl->rules[r].text);
        }
        rtg_free(bl->rules);
        rtg_free(bl->name);
        rtg_free(bl->description);
    }
    rtg_free(e->in);
    rtg_free(e->out);
    rtg_free(e->blocks);
    rtg_free(e->name);
    rtg_free(e->description);
    rtg_free(e->xs);
    rtg_free(e->ya);
    rtg_free(e->yb);
    rtg_free(e->stack);
    rtg_free(e->tables);
    rtg_free(e->tcells);
    rtg_free(e->fast);
    rtg_free(e->source);
}

void fz_engine_free(fz_engine *e)
{
    if (!e)
        return;
    fz_engine_destroy_parts(e);
    rtg_free(e);
}

/* ------------------------------------------------------------------ */
/* Accessors                                                           */
/* ------------------------------------------------------------------ */
fz_result fz_engine_status(const fz_engine *e) { return e ? e->status : FZ_ERR_NOMEM; }
const char *fz_engine_error(const fz_engine *e) { return e ? e->err : "out of memory"; }
const char *fz_engine_name(const fz_engine *e) { return e->name ? e->name : ""; }
int fz_engine_ninputs(const fz_engine *e) { return e->nin; }
int fz_engine_noutputs(const fz_engine *e) { return e->nout; }
const char *fz_engine_input_name(const fz_engine *e, int i) { return e->in[i].name; }
const char *fz_engine_output_name(const fz_engine *e, int j) { return e->out[j].name; }

int fz_engine_input_index(const fz_engine *e, const char *name)
{
    for (int i = 0; i < e->nin; i++)
        if (!strcmp(e->in[i].name, name))
            return i;
    return -1;
}

int fz_engine_output_index(const fz_engine *e, const char *name)
{
    for (int j = 0; j < e->nout; j++)
        if (!strcmp(e->out[j].name, name))
            return j;
    return -1;
}

void fz_engine_input_range(const fz_engine *e, int i, double *min, double *max)
{
    *min = e->in[i].min;
    *max = e->in[i].max;
}

void fz_engine_output_range(const fz_engine *e, int j, double *min, double *max)
{
    *min = e->out[j].min;
    *max = e->out[j].max;
}

void fz_engine_set_centroid(fz_engine *e, fz_centroid mode)
{
    e->centroid = mode;
    fz_engine_memo_clear(e);
}

static fz_result fail(fz_engine *e, fz_result r, const char *msg)
{
    snprintf(e->err, sizeof e->err, "%s", msg);
    return r;
}

fz_result fz_engine_set_resolution(fz_engine *e, int j, int n)
{
    if (n < 1 || n > FZ_MAX_RESOLUTION || j < -1 || j >= e->nout)
        return fail(e, FZ_ERR_INPUT, "fz_engine_set_resolution: need 1 <= N <= 1000000 and a valid output");
    for (int k = 0; k < e->nout; k++)
        if (j < 0 || j == k)
            e->out[k].resolution = n;
    fz_engine_memo_clear(e);
    return FZ_OK;
}

int fz_engine_resolution(const fz_engine *e, int j) { return e->out[j].resolution; }

void fz_engine_reset(fz_engine *e)
{
    for (int j = 0; j < e->nout; j++)
        e->out[j].previous = NAN;
    fz_engine_memo_clear(e);
}

int fz_engine_nfired(const fz_engine *e) { return e->nfired; }
int fz_engine_nblocks(const fz_engine *e) { return e->nblocks; }
const char *fz_engine_block_name(const fz_engine *e, int b) { return e->blocks[b].name; }

int fz_engine_block_index(const fz_engine *e, const char *name)
{
    for (int b = 0; b < e->nblocks; b++)
        if (!strcmp(e->blocks[b].name, name))
            return b;
    return -1;
}

fz_result fz_engine_set_block_enabled(fz_engine *e, int b, int enabled)
{
    if (b < 0 || b >= e->nblocks)
        return fail(e, FZ_ERR_INPUT, "fz_engine_set_block_enabled: no such rule block");
    e->blocks[b].enabled = enabled != 0;
    fz_engine_memo_clear(e);
    return FZ_OK;
}

int fz_engine_nrules(const fz_engine *e)
{
    int n = 0;
    for (int b = 0; b < e->nblocks; b++)
        n += e->blocks[b].nrules;
    return n;
}

static fz_rule *rule_at(const fz_engine *e, int r)
{
    for (int b = 0; b < e->nblocks && r >= 0; b++) {
        if (r < e->blocks[b].nrules)
            return &e->blocks[b].rules[r];
        r -= e->blocks[b].nrules;
    }
    return NULL;
}

double fz_engine_rule_weight(const fz_engine *e, int r)
{
    fz_rule *ru = rule_at(e, r);
    return ru ? ru->weight : NAN;
}

fz_result fz_engine_set_rule_weight(fz_engine *e, int r, double w)
{
    fz_rule *ru = rule_at(e, r);
    if (!ru || !(w >= 0.0 && w <= 1.0))
        return fail(e, FZ_ERR_INPUT, "fz_engine_set_rule_weight: need a valid rule and 0 <= w <= 1");
    ru->weight = w;
    ru->has_weight = 1;
    fz_engine_memo_clear(e);
    return FZ_OK;
}

/* ------------------------------------------------------------------ */
/* Parameters                                                          */
/* ------------------------------------------------------------------ */
/* The parameters of a term: its fixed parameters p[0..np), then (Discrete)
 * the x of each pair; those that are finite are tunable. Slot k of term t. */
static int term_nslots(const fz_term *t) { return t->np + (t->kind == FZ_DISCRETE ? t->nxy : 0); }

static double *term_slot(fz_term *t, int k) { return k < t->np ? &t->p[k] : &t->xy[2 * (k - t->np)]; }

typedef struct param_ref { fz_var *v; int term; int k; } param_ref;

/* Walks every tunable parameter in order; fills out for index want; returns the count. */
static int param_walk(const fz_engine *e, int want, param_ref *out)
{
    int n = 0;
    for (int side = 0; side < 2; side++) {
        int nv = side ? e->nout : e->nin;
        fz_var *vars = side ? e->out : e->in;
        for (int i = 0; i < nv; i++)
            for (int t = 0; t < vars[i].nterms; t++) {
                fz_term *tm = &vars[i].terms[t];
                for (int k = 0; k < term_nslots(tm); k++) {
                    if (!isfinite(*term_slot(tm, k)))
                        continue;
                    if (n == want && out) {
                        out->v = &vars[i];
                        out->term = t;
                        out->k = k;
                    }
                    n++;
                }
            }
    }
    return n;
}

int fz_engine_nparams(const fz_engine *e) { return param_walk(e, -1, NULL); }

void fz_engine_get_params(const fz_engine *e, double *p)
{
    int n = 0;
    for (int side = 0; side < 2; side++) {
        int nv = side ? e->nout : e->nin;
        const fz_var *vars = side ? e->out : e->in;
        for (int i = 0; i < nv; i++)
            for (int t = 0; t < vars[i].nterms; t++) {
                fz_term *tm = &vars[i].terms[t];
                for (int k = 0; k < term_nslots(tm); k++)
                    if (isfinite(*term_slot(tm, k)))
                        p[n++] = *term_slot(tm, k);
            }
    }
}

const char *fz_engine_param_name(const fz_engine *e, int k, char *buf, size_t len)
{
    param_ref r = {0};
    if (k < 0 || k >= param_walk(e, k, &r)) {
        snprintf(buf, len, "?");
        return buf;
    }
    snprintf(buf, len, "%s.%s.%d", r.v->name, r.v->terms[r.term].name, r.k);
    return buf;
}

int fz_engine_param_line(const fz_engine *e, int k)
{
    param_ref r = {0};
    if (k < 0 || k >= param_walk(e, k, &r))
        return 0;
    return r.v->terms[r.term].line;
}

const char *fz_engine_source(const fz_engine *e) { return e && e->source ? e->source : ""; }

static int all_finite(const double *p, int n)
{
    for (int k = 0; k < n; k++)
        if (!isfinite(p[k]))
            return 0;
    return 1;
}

const char *fz_term_check(const fz_term *t)
{
    const double *p = t->p;
    for (int k = 0; k < t->np; k++)
        if (isnan(p[k]))
            return "parameter is NaN";
    if (!(t->height >= 0.0 && t->height <= 1.0))
        return "height must be in [0, 1]";
    switch (t->kind) {
    case FZ_RAMP:
        if (!all_finite(p, 2))
            return "Ramp start and end must be finite";
        return p[0] == p[1] ? "Ramp start equals end" : "";
    case FZ_TRIANGLE:
    case FZ_TRAPEZOID:
        for (int k = 0; k + 1 < t->np; k++)
            if (p[k] > p[k + 1])
                return "breakpoints out of order";
        if (t->kind == FZ_TRIANGLE && (p[1] == -INFINITY || p[1] == INFINITY))
            return "Triangle peak must be finite";
        if (t->kind == FZ_TRAPEZOID) {
            /* fuzzylite 6.0 handles a = -inf only with b = -inf (and d = inf with c = inf) */
            if ((p[0] == -INFINITY) != (p[1] == -INFINITY) || (p[2] == INFINITY) != (p[3] == INFINITY))
                return "a shoulder needs both vertices infinite (-inf -inf c d or a b inf inf)";
            if (p[1] == INFINITY || p[2] == -INFINITY)
                return "Trapezoid plateau must be finite";
        }
        return "";
    case FZ_RECTANGLE:
        /* -inf / inf ends give shoulders (fuzzylite's comparisons hold for them) */
        if (p[0] > p[1])
            return "Rectangle start must be <= end";
        if (p[0] == INFINITY || p[1] == -INFINITY)
            return "Rectangle is empty";
        return "";
    default:
        break;
    }
    if (t->kind != FZ_DISCRETE && !all_finite(p, t->np))
        return "parameters must be finite";
    switch (t->kind) {
    case FZ_GAUSSIAN:
        return p[1] > 0.0 ? "" : "Gaussian standard deviation must be > 0";
    case FZ_GAUSSPROD:
        return p[1] > 0.0 && p[3] > 0.0 ? "" : "GaussianProduct standard deviations must be > 0";
    case FZ_BELL:
        return p[1] > 0.0 ? "" : "Bell width must be > 0";
    case FZ_SIGMOID:
        return "";
    case FZ_SSHAPE:
    case FZ_ZSHAPE:
        return p[0] < p[1] ? "" : "start must be < end";
    case FZ_PISHAPE:
        if (!(p[0] < p[1] && p[1] <= p[2] && p[2] < p[3]))
            return "PiShape needs bottomLeft < topLeft <= topRight < bottomRight";
        return "";
    case FZ_COSINE:
    case FZ_SPIKE:
        return p[1] > 0.0 ? "" : "width must be > 0";
    case FZ_DISCRETE:
        if (t->nxy < 1)
            return "Discrete needs at least one x y pair";
        for (int i = 0; i < t->nxy; i++) {
            if (!isfinite(t->xy[2 * i]) || !isfinite(t->xy[2 * i + 1]))
                return "Discrete values must be finite";
            if (!(t->xy[2 * i + 1] >= 0.0 && t->xy[2 * i + 1] <= 1.0))
                return "Discrete membership values must be in [0, 1]";
            if (i && !(t->xy[2 * i] > t->xy[2 * i - 2]))
                return "Discrete x values must increase";
        }
        return "";
    default:
        return "";
    }
}

fz_result fz_engine_set_params(fz_engine *e, const double *p)
{
    int n = fz_engine_nparams(e);
    for (int k = 0; k < n; k++)
        if (!isfinite(p[k]))
            return fail(e, FZ_ERR_INPUT, "fz_engine_set_params: parameter is not finite");
    /* check every term with the new values first, then commit */
    int idx = 0;
    for (int side = 0; side < 2; side++) {
        int nv = side ? e->nout : e->nin;
        fz_var *vars = side ? e->out : e->in;
        for (int i = 0; i < nv; i++)
            for (int t = 0; t < vars[i].nterms; t++) {
                fz_term tmp = vars[i].terms[t];
                double *xy = NULL;
                if (tmp.kind == FZ_DISCRETE) {
                    xy = rtg_malloc((size_t)tmp.nxy * 2 * sizeof *xy);
                    if (!xy)
                        return fail(e, FZ_ERR_NOMEM, "fz_engine_set_params: out of memory");
                    memcpy(xy, tmp.xy, (size_t)tmp.nxy * 2 * sizeof *xy);
                    tmp.xy = xy;
                }
                for (int k = 0; k < term_nslots(&tmp); k++)
                    if (isfinite(*term_slot(&tmp, k)))
                        *term_slot(&tmp, k) = p[idx++];
                const char *why = fz_term_check(&tmp);
                rtg_free(xy);
                if (*why) {
                    /* the term's place in the FLL it came from, when known */
                    char where[300] = "";
                    if (e->source && tmp.line > 0)
                        snprintf(where, sizeof where, " (term of %s:%d)", e->source, tmp.line);
                    snprintf(e->err, sizeof e->err, "fz_engine_set_params: %s.%s%s: %s", vars[i].name, tmp.name,
                             where, why);
                    return FZ_ERR_INPUT;
                }
            }
    }
    idx = 0;
    for (int side = 0; side < 2; side++) {
        int nv = side ? e->nout : e->nin;
        fz_var *vars = side ? e->out : e->in;
        for (int i = 0; i < nv; i++)
            for (int t = 0; t < vars[i].nterms; t++) {
                fz_term *tm = &vars[i].terms[t];
                for (int k = 0; k < term_nslots(tm); k++)
                    if (isfinite(*term_slot(tm, k)))
                        *term_slot(tm, k) = p[idx++];
            }
    }
    for (int j = 0; j < e->nout; j++)
        grid_build(&e->out[j]);
    for (int i = 0; i < e->nin; i++)
        for (int k = 0; k < e->in[i].nterms; k++)
            term_support(&e->in[i].terms[k]);
    fz_engine_memo_clear(e);
    return FZ_OK;
}

/* ------------------------------------------------------------------ */
/* Defuzzification                                                     */
/* ------------------------------------------------------------------ */
static double agg_mu(const fz_var *v, fz_op impl, double x)
{
    double mu = 0.0;
    for (int k = 0; k < v->nterms; k++) {
        if (v->deg[k] <= 0.0)
            continue;
        double m = tnorm(impl, fz_term_mu(&v->terms[k], x), v->deg[k]);
        if (m > mu)
            mu = m;
    }
    return mu;
}

/* fuzzylite's Centroid: midpoint rule with N samples */
static double centroid_discrete(const fz_var *v, fz_op impl)
{
    int n = v->resolution;
    double dx = (v->max - v->min) / n, area = 0.0, xc = 0.0;
    for (int i = 0; i < n; i++) {
        double x = v->min + (i + 0.5) * dx;
        double y = agg_mu(v, impl, x);
        xc += y * x;
        area += y;
    }
    return xc / area;
}

static void sort_doubles(double *a, int n)
{
    for (int i = 1; i < n; i++) {
        double t = a[i];
        int j = i - 1;
        while (j >= 0 && a[j] > t) {
            a[j + 1] = a[j];
            j--;
        }
        a[j + 1] = t;
    }
}

static void add_piece(double x0, double y0, double x1, double y1, double *A, double *M)
{
    double w = x1 - x0;
    *A += w * (y0 + y1) * 0.5;
    *M += w * (y0 * (2.0 * x0 + x1) + y1 * (x0 + 2.0 * x1)) / 6.0;
}

/* Points where active term t clipped at degree d (0 < d < height) meets its
 * clip level T(x) = d, appended to xs (those strictly inside (lo, hi)). */
static int clip_points(const fz_term *t, double d, double lo, double hi, double *xs, int n)
{
    const double *p = t->p;
    double f = d / t->height, c[2] = {NAN, NAN};
    int nc = 2;
    switch (t->kind) {
    case FZ_TRIANGLE:
        c[0] = p[0] + f * (p[1] - p[0]);
        c[1] = p[2] - f * (p[2] - p[1]);
        break;
    case FZ_TRAPEZOID:
        c[0] = p[0] + f * (p[1] - p[0]);
        c[1] = p[3] - f * (p[3] - p[2]);
        break;
    case FZ_RAMP:
        c[0] = p[0] + f * (p[1] - p[0]);
        break;
    case FZ_RECTANGLE:
        break;
    case FZ_GAUSSIAN: {
        double r = p[1] * sqrt(-2.0 * log(f));
        c[0] = p[0] - r;
        c[1] = p[0] + r;
        break;
    }
    case FZ_GAUSSPROD:
        c[0] = p[0] - p[1] * sqrt(-2.0 * log(f));
        c[1] = p[2] + p[3] * sqrt(-2.0 * log(f));
        break;
    case FZ_BELL:
        if (p[2] != 0.0) {
            double r = p[1] * pow(1.0 / f - 1.0, 1.0 / (2.0 * p[2]));
            c[0] = p[0] - r;
            c[1] = p[0] + r;
        }
        break;
    case FZ_SIGMOID:
        if (p[1] != 0.0)
            c[0] = p[0] - log(1.0 / f - 1.0) / p[1];
        break;
    case FZ_SSHAPE:
    case FZ_ZSHAPE: {
        double g = t->kind == FZ_SSHAPE ? f : 1.0 - f; /* S(x) = g */
        c[0] = g <= 0.5 ? p[0] + (p[1] - p[0]) * sqrt(0.5 * g) : p[1] - (p[1] - p[0]) * sqrt(0.5 * (1.0 - g));
        break;
    }
    case FZ_PISHAPE:
        c[0] = f <= 0.5 ? p[0] + (p[1] - p[0]) * sqrt(0.5 * f) : p[1] - (p[1] - p[0]) * sqrt(0.5 * (1.0 - f));
        c[1] = f <= 0.5 ? p[3] - (p[3] - p[2]) * sqrt(0.5 * f) : p[2] + (p[3] - p[2]) * sqrt(0.5 * (1.0 - f));
        break;
    case FZ_COSINE: {
        double r = p[1] / (8.0 * atan(1.0)) * acos(2.0 * f - 1.0);
        c[0] = p[0] - r;
        c[1] = p[0] + r;
        break;
    }
    case FZ_SPIKE: {
        double r = -p[1] / 10.0 * log(f);
        c[0] = p[0] - r;
        c[1] = p[0] + r;
        break;
    }
    case FZ_DISCRETE:
        nc = 0;
        for (int i = 0; i + 1 < t->nxy; i++) {
            double x0 = t->xy[2 * i], y0 = t->xy[2 * i + 1], x1 = t->xy[2 * i + 2], y1 = t->xy[2 * i + 3];
            if ((y0 - f) * (y1 - f) < 0.0) {
                double x = x0 + (f - y0) / (y1 - y0) * (x1 - x0);
                if (x > lo && x < hi)
                    xs[n++] = x;
            }
        }
        break;
    default:
        break;
    }
    for (int q = 0; q < nc; q++)
        if (c[q] > lo && c[q] < hi)
            xs[n++] = c[q];
    return n;
}

/* Points at the length scale of curved term t (its centre plus and minus a
 * few widths, the joins of S/Z/Pi's quadratics), appended to xs when inside
 * (lo, hi): so that no feature of the shape is narrower than the interval
 * the quadrature starts on, which it could miss (at most 6 points). */
static int scale_points(const fz_term *t, double lo, double hi, double *xs, int n)
{
    const double *p = t->p;
    double c[6];
    int nc = 0;
    switch (t->kind) {
    case FZ_GAUSSIAN:
    case FZ_SPIKE:
    case FZ_SIGMOID:
    case FZ_BELL:
    case FZ_COSINE: {
        double s = t->kind == FZ_GAUSSIAN ? p[1]
                   : t->kind == FZ_SPIKE  ? 0.1 * p[1]
                   : t->kind == FZ_SIGMOID ? (p[1] != 0.0 ? 1.0 / fabs(p[1]) : 0.0)
                   : t->kind == FZ_BELL    ? p[1]
                                           : 0.25 * p[1];
        double f[3] = {1.0, 0.5, t->kind == FZ_COSINE ? 2.0 : 4.0};
        for (int i = 0; i < 3 && s > 0.0; i++) {
            c[nc++] = p[0] - f[i] * s;
            c[nc++] = p[0] + f[i] * s;
        }
        break;
    }
    case FZ_GAUSSPROD:
        c[nc++] = p[0] - p[1];
        c[nc++] = p[0] - 4.0 * p[1];
        c[nc++] = p[2] + p[3];
        c[nc++] = p[2] + 4.0 * p[3];
        break;
    case FZ_SSHAPE:
    case FZ_ZSHAPE:
        c[nc++] = 0.5 * (p[0] + p[1]);
        break;
    case FZ_PISHAPE:
        c[nc++] = 0.5 * (p[0] + p[1]);
        c[nc++] = 0.5 * (p[2] + p[3]);
        break;
    default:
        break;
    }
    for (int q = 0; q < nc; q++)
        if (c[q] > lo && c[q] < hi)
            xs[n++] = c[q];
    return n;
}

/* Gauss-Kronrod 7-15 nodes (abscissae in [0, 1) of the half interval) and weights */
static const double gk_x[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                               0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                               0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                               0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double gk_wk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double gk_wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

typedef struct gk_ctx {
    const fz_var *v;
    fz_op impl;
    double mid;        /* moments about the range centre */
    double tol_a;      /* accepted error of the area per unit length */
    double tol_m;      /* ... of the moment */
    double A, M;
    int budget;        /* panels left (GK_BUDGET per centroid) */
} gk_ctx;

/* the most Gauss-Kronrod panels one centroid evaluates: beyond, every
 * remaining panel is accepted as it is (a bound on the time, reached only by
 * degenerate shapes, e.g. two terms equal to rounding over a long stretch) */
#define GK_BUDGET 5000

/* one activated term k (-1: the zero function) at x */
static double act_mu(const gk_ctx *g, int k, double x)
{
    return k < 0 ? 0.0 : tnorm(g->impl, term_mu_ideal(&g->v->terms[k], x), g->v->deg[k]);
}

/* the aggregated shape at x and the term that gives it (-1 if all are 0) */
static double agg_arg(const gk_ctx *g, double x, int *arg)
{
    double mu = 0.0;
    *arg = -1;
    for (int k = 0; k < g->v->nterms; k++) {
        if (g->v->deg[k] <= 0.0)
            continue;
        double m = act_mu(g, k, x);
        if (m > mu) {
            mu = m;
            *arg = k;
        }
    }
    return mu;
}

/* K15 and G7 of f and (x - mid) f on [a, b]; *cross: a point between two
 * samples (ends included, taken 1e-9 of the width inside) where the term
 * that is the maximum changes, found by bisection on their difference, or
 * NAN if one term is the maximum at all 17 samples */
static void gk15(const gk_ctx *g, double a, double b, double *KA, double *KM, double *GA, double *GM,
                 double *cross)
{
    double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double ka = 0.0, km = 0.0, ga = 0.0, gm = 0.0;
    double xs[17];
    int arg[17];
    xs[0] = a + 1e-9 * (b - a);
    xs[16] = b - 1e-9 * (b - a);
    for (int i = 0; i < 8; i++) {
        int n = i == 7 ? 1 : 2;
        for (int s = 0; s < n; s++) {
            double x = s ? c + h * gk_x[i] : c - h * gk_x[i];
            int slot = s ? 15 - i : 1 + i; /* samples in increasing x */
            double y = agg_arg(g, x, &arg[slot]), ym = (x - g->mid) * y;
            xs[slot] = x;
            ka += gk_wk[i] * y;
            km += gk_wk[i] * ym;
            if (i % 2 == 1) {
                ga += gk_wg[i / 2] * y;
                gm += gk_wg[i / 2] * ym;
            }
        }
    }
    agg_arg(g, xs[0], &arg[0]);
    agg_arg(g, xs[16], &arg[16]);
    *KA = ka * h;
    *KM = km * h;
    *GA = ga * h;
    *GM = gm * h;
    *cross = NAN;
    for (int q = 0; q < 16; q++) {
        if (arg[q] == arg[q + 1])
            continue;
        /* d(x) = f_i - f_j: >= 0 at xs[q] (i the maximum there), <= 0 at xs[q + 1] */
        int ti = arg[q], tj = arg[q + 1];
        double fj = act_mu(g, tj, xs[q + 1]), fi = act_mu(g, ti, xs[q + 1]);
        if (fj - fi <= 1e-13 * fj)
            continue; /* equal to rounding: no kink to resolve */
        double l = xs[q], r = xs[q + 1];
        for (int it = 0; it < 100 && r - l > 1e-15 * (b - a); it++) {
            double m = 0.5 * (l + r);
            if (act_mu(g, ti, m) - act_mu(g, tj, m) >= 0.0)
                l = m;
            else
                r = m;
        }
        *cross = 0.5 * (l + r);
        return;
    }
}

static void gk_adapt(gk_ctx *g, double a, double b, int depth)
{
    double KA, KM, GA, GM, cross;
    gk15(g, a, b, &KA, &KM, &GA, &GM, &cross);
    double w = b - a;
    g->budget--;
    int fine = fabs(KA - GA) <= g->tol_a * w || fabs(KA - GA) <= 1e-14 * fabs(KA);
    fine = fine && (fabs(KM - GM) <= g->tol_m * w || fabs(KM - GM) <= 1e-14 * fabs(KM));
    if (depth >= 40 || g->budget <= 0 || (isnan(cross) && fine) || !(w > 0.0)) {
        g->A += KA;
        g->M += KM;
        return;
    }
    /* split where the maximum changes term, else in the middle */
    double m = !isnan(cross) && cross > a + 1e-6 * w && cross < b - 1e-6 * w ? cross : 0.5 * (a + b);
    gk_adapt(g, a, m, depth + 1);
    gk_adapt(g, m, b, depth + 1);
}

/* Centroid of a shape with curved terms, by adaptive Gauss-Kronrod 7-15
 * between the breakpoints xs[0..n) (sorted: term parameters, clip points,
 * points a few widths from each curved term's centre). An interval is
 * accepted when one term is the maximum at all its samples and |K15 - G7|
 * of the area is below 1e-11 A0 / (hi - lo) per unit length (A0 a first
 * estimate of the area; the moment about the range centre likewise, scaled
 * by (hi - lo) / 2): the centroid's error is then about 1e-11 of the range.
 * Otherwise it is split where the maximum changes term (the crossing, by
 * bisection), or in the middle; at most 40 levels and GK_BUDGET panels. */
static double centroid_adaptive(const fz_var *v, fz_op impl, const double *xs, int n)
{
    gk_ctx g = {v, impl, 0.5 * (v->min + v->max), 0.0, 0.0, 0.0, 0.0, GK_BUDGET};
    double R = v->max - v->min, A0 = 0.0;
    for (int s = 0; s + 1 < n; s++) {
        double KA, KM, GA, GM, cross;
        if (xs[s + 1] > xs[s]) {
            gk15(&g, xs[s], xs[s + 1], &KA, &KM, &GA, &GM, &cross);
            A0 += fabs(KA);
        }
    }
    if (!(A0 > 0.0))
        A0 = 1e-300;
    g.tol_a = 1e-11 * A0 / R;
    g.tol_m = g.tol_a * 0.5 * R;
    for (int s = 0; s + 1 < n; s++)
        if (xs[s + 1] > xs[s])
            gk_adapt(&g, xs[s], xs[s + 1], 0);
    return g.mid + g.M / g.A;
}

/* Area and moment of the upper envelope of m lines y_k(t) = ya[k] + (yb[k] -
 * ya[k]) t over t in [0, 1] mapped onto [x0, x0 + w], added to *A, *M. */
/* envelope of two lines (a0 -> b0, a1 -> b1): one above the other, or they cross once inside */
static inline void envelope2(double a0, double a1, double b0, double b1, double x0, double w, double *A, double *M)
{
    double da = a0 - a1, db = b0 - b1;
    if (da >= 0.0 && db >= 0.0) {
        add_piece(x0, a0, x0 + w, b0, A, M);
    } else if (da <= 0.0 && db <= 0.0) {
        add_piece(x0, a1, x0 + w, b1, A, M);
    } else {
        double tc = da / (da - db), xc = x0 + w * tc, yc = a0 + (b0 - a0) * tc;
        if (da > 0.0) {
            add_piece(x0, a0, xc, yc, A, M);
            add_piece(xc, yc, x0 + w, b1, A, M);
        } else {
            add_piece(x0, a1, xc, yc, A, M);
            add_piece(xc, yc, x0 + w, b0, A, M);
        }
    }
}

static void envelope(const double *ya, const double *yb, int m, double x0, double w, double *A, double *M)
{
    if (m == 1) {
        add_piece(x0, ya[0], x0 + w, yb[0], A, M);
        return;
    }
    if (m == 2) {
        envelope2(ya[0], ya[1], yb[0], yb[1], x0, w, A, M);
        return;
    }
    double t = 0.0;
    int cur = 0;
    for (int k = 1; k < m; k++) {
        double sk = yb[k] - ya[k], sc = yb[cur] - ya[cur];
        if (ya[k] > ya[cur] || (ya[k] == ya[cur] && sk > sc))
            cur = k;
    }
    while (t < 1.0) {
        double sc = yb[cur] - ya[cur], tn = 1.0;
        int nxt = -1;
        for (int k = 0; k < m; k++) {
            double sk = yb[k] - ya[k];
            if (k == cur || sk <= sc)
                continue;
            double tc = (ya[cur] - ya[k]) / (sk - sc); /* crossing */
            if (tc > t && tc < tn) {
                tn = tc;
                nxt = k;
            }
        }
        double y0 = ya[cur] + sc * t, y1 = ya[cur] + sc * tn;
        add_piece(x0 + w * t, y0, x0 + w * tn, y1, A, M);
        t = tn;
        if (nxt < 0)
            break;
        cur = nxt;
    }
}

/* The exact centroid on the grid (grid_build): on each interval the active
 * terms' lines come from the grid; with the min implication each is clipped
 * at its degree, which splits the interval where a line meets its clip
 * level; on every piece the activated lines are lines and their upper
 * envelope is integrated exactly. No sorting and no membership evaluation
 * per inference; the same integral as the general walk (to rounding: tests
 * fuzzy_engine 19). */
static double centroid_grid(fz_engine *e, const fz_var *v, fz_op impl)
{
    double A = 0.0, M = 0.0, *ya = e->ya, *yb = e->yb;
    const int clip = impl != FZ_OP_PRODUCT;
    /* only the intervals where an active term is not 0 (the others add nothing) */
    /* (the loops' invariants in locals: the same operations, in the same order) */
    const double *deg = v->deg, *gy0 = v->gy0, *gy1 = v->gy1, *gx = v->gx;
    const int *goff = v->goff, *gk = v->gk, nterms = v->nterms, ng = v->ng;
    int g_lo = ng, g_hi = -1;
    for (int k = 0; k < nterms; k++)
        if (deg[k] > 0.0) {
            if (v->gfirst[k] < g_lo)
                g_lo = v->gfirst[k];
            if (v->glast[k] > g_hi)
                g_hi = v->glast[k];
        }
    if (g_hi > ng - 2)
        g_hi = ng - 2;
    for (int g = g_lo; g <= g_hi; g++) {
        double y0[FZ_GRID_MAXT], y1[FZ_GRID_MAXT], d[FZ_GRID_MAXT], ts[FZ_GRID_MAXT + 2];
        int m = 0, nt = 0;
        for (int q = goff[g], q1 = goff[g + 1]; q < q1; q++) {
            double dk = deg[gk[q]];
            if (dk <= 0.0)
                continue;
            y0[m] = gy0[q];
            y1[m] = gy1[q];
            d[m] = dk;
            if (clip && (y0[m] - dk) * (y1[m] - dk) < 0.0)
                ts[nt++] = (dk - y0[m]) / (y1[m] - y0[m]); /* where the line meets its clip level */
            m++;
        }
        if (!m)
            continue;
        const double x0 = gx[g], w = gx[g + 1] - x0;
        if (m == 1 && clip) {
            /* one clipped line: at most two pieces */
            if (nt) {
                double tc = ts[0], xc = x0 + w * tc;
                add_piece(x0, y0[0] < d[0] ? y0[0] : d[0], xc, d[0], &A, &M);
                add_piece(xc, d[0], x0 + w, y1[0] < d[0] ? y1[0] : d[0], &A, &M);
            } else {
                add_piece(x0, y0[0] < d[0] ? y0[0] : d[0], x0 + w, y1[0] < d[0] ? y1[0] : d[0], &A, &M);
            }
            continue;
        }
        if (m == 2 && clip) {
            /* two clipped lines (the common case): envelope's pieces inline */
            if (nt == 2 && ts[0] > ts[1]) {
                double tt = ts[0];
                ts[0] = ts[1];
                ts[1] = tt;
            }
            const double sl0 = y1[0] - y0[0], sl1 = y1[1] - y0[1];
            double ta = 0.0;
            for (int p = 0; p <= nt; p++) {
                double tb = p < nt ? ts[p] : 1.0;
                if (!(tb > ta))
                    continue;
                double va0 = y0[0] + sl0 * ta, vb0 = y0[0] + sl0 * tb;
                double va1 = y0[1] + sl1 * ta, vb1 = y0[1] + sl1 * tb;
                envelope2(va0 < d[0] ? va0 : d[0], va1 < d[1] ? va1 : d[1], vb0 < d[0] ? vb0 : d[0],
                          vb1 < d[1] ? vb1 : d[1], x0 + w * ta, w * (tb - ta), &A, &M);
                ta = tb;
            }
            continue;
        }
        if (!clip) {
            for (int k = 0; k < m; k++) {
                ya[k] = y0[k] * d[k];
                yb[k] = y1[k] * d[k];
            }
            {
                double a = A, mm = M; /* (A and M stay in registers) */
                envelope(ya, yb, m, x0, w, &a, &mm);
                A = a;
                M = mm;
            }
            continue;
        }
        /* pieces [0, t_1, ..., 1] of the interval */
        sort_doubles(ts, nt);
        double ta = 0.0;
        for (int p = 0; p <= nt; p++) {
            double tb = p < nt ? ts[p] : 1.0;
            if (!(tb > ta))
                continue;
            for (int k = 0; k < m; k++) {
                double sl = y1[k] - y0[k], va = y0[k] + sl * ta, vb = y0[k] + sl * tb;
                ya[k] = va < d[k] ? va : d[k];
                yb[k] = vb < d[k] ? vb : d[k];
            }
            {
                double a = A, mm = M; /* (A and M stay in registers) */
                envelope(ya, yb, m, x0 + w * ta, w * (tb - ta), &a, &mm);
                A = a;
                M = mm;
            }
            ta = tb;
        }
    }
    return M / A;
}

/* centroid_grid with the min implication on a grid2 (grid_build: at most two
 * terms an interval, gfirst and glast non-decreasing): the same pieces with
 * the same operations in the same order, the two entries of an interval read
 * without centroid_grid's gather loop and the range of intervals from the
 * first and the last active term (tests fuzzy_engine 24 against it). */
static double centroid_grid2(const fz_var *v)
{
    double A = 0.0, M = 0.0;
    const double *deg = v->deg, *gy0 = v->gy0, *gy1 = v->gy1, *gx = v->gx;
    const int *goff = v->goff, *gk = v->gk, nterms = v->nterms;
    int k_lo = 0, k_hi = nterms - 1;
    while (k_lo < nterms && !(deg[k_lo] > 0.0))
        k_lo++;
    if (k_lo == nterms)
        return M / A;
    while (!(deg[k_hi] > 0.0))
        k_hi--;
    int g_lo = v->gfirst[k_lo], g_hi = v->glast[k_hi];
    if (g_hi > v->ng - 2)
        g_hi = v->ng - 2;
    for (int g = g_lo; g <= g_hi; g++) {
        const int q = goff[g], n = goff[g + 1] - q;
        if (!n)
            continue;
        int a = -1, b = -1;
        if (!(deg[gk[q]] <= 0.0))
            a = q;
        if (n == 2 && !(deg[gk[q + 1]] <= 0.0)) {
            if (a < 0)
                a = q + 1;
            else
                b = q + 1;
        }
        if (a < 0)
            continue;
        const double x0 = gx[g], w = gx[g + 1] - x0;
        const double ya = gy0[a], yb = gy1[a], da = deg[gk[a]];
        if (b < 0) {
            /* one clipped line: at most two pieces */
            if ((ya - da) * (yb - da) < 0.0) {
                double tc = (da - ya) / (yb - ya), xc = x0 + w * tc;
                add_piece(x0, ya < da ? ya : da, xc, da, &A, &M);
                add_piece(xc, da, x0 + w, yb < da ? yb : da, &A, &M);
            } else {
                add_piece(x0, ya < da ? ya : da, x0 + w, yb < da ? yb : da, &A, &M);
            }
            continue;
        }
        /* two clipped lines: centroid_grid's m == 2 */
        const double za = gy0[b], zb = gy1[b], db = deg[gk[b]];
        double ts[2];
        int nt = 0;
        if ((ya - da) * (yb - da) < 0.0)
            ts[nt++] = (da - ya) / (yb - ya);
        if ((za - db) * (zb - db) < 0.0)
            ts[nt++] = (db - za) / (zb - za);
        if (nt == 2 && ts[0] > ts[1]) {
            double tt = ts[0];
            ts[0] = ts[1];
            ts[1] = tt;
        }
        const double sl0 = yb - ya, sl1 = zb - za;
        double ta = 0.0;
        for (int p = 0; p <= nt; p++) {
            double tb = p < nt ? ts[p] : 1.0;
            if (!(tb > ta))
                continue;
            double va0 = ya + sl0 * ta, vb0 = ya + sl0 * tb;
            double va1 = za + sl1 * ta, vb1 = za + sl1 * tb;
            envelope2(va0 < da ? va0 : da, va1 < db ? va1 : db, vb0 < da ? vb0 : da, vb1 < db ? vb1 : db,
                      x0 + w * ta, w * (tb - ta), &A, &M);
            ta = tb;
        }
    }
    return M / A;
}

static double centroid_exact(fz_engine *e, const fz_var *v, fz_op impl)
{
    if (v->grid2 && impl != FZ_OP_PRODUCT && !e->no_grid && !e->no_pair)
        return centroid_grid2(v);
    if (v->grid_ok && !e->no_grid)
        return centroid_grid(e, v, impl);
    double *xs = e->xs;
    int n = 0, linear = 1;
    double lo = v->min, hi = v->max;
    xs[n++] = lo;
    xs[n++] = hi;
    for (int k = 0; k < v->nterms; k++) {
        double d = v->deg[k];
        if (d <= 0.0)
            continue;
        const fz_term *t = &v->terms[k];
        const double *p = t->p;
        if (!fz_kind_linear(t->kind)) {
            linear = 0;
            n = scale_points(t, lo, hi, xs, n);
        }
        for (int q = 0; q < t->np; q++)
            if (p[q] > lo && p[q] < hi)
                xs[n++] = p[q];
        for (int q = 0; t->kind == FZ_DISCRETE && q < t->nxy; q++)
            if (t->xy[2 * q] > lo && t->xy[2 * q] < hi)
                xs[n++] = t->xy[2 * q];
        if (impl != FZ_OP_PRODUCT && d < t->height && t->height > 0.0)
            n = clip_points(t, d, lo, hi, xs, n);
    }
    sort_doubles(xs, n);
    if (!linear)
        return centroid_adaptive(v, impl, xs, n);
    int *act = e->act, na = 0; /* the active terms, in order, with their supports */
    double sup0[64], sup1[64];
    for (int k = 0; k < v->nterms; k++)
        if (v->deg[k] > 0.0) {
            const fz_term *t = &v->terms[k];
            int cut = na < 64 && (t->kind == FZ_TRIANGLE || t->kind == FZ_TRAPEZOID);
            if (na < 64) {
                /* outside (p_0, p_last) a Triangle or Trapezoid is 0 (its shoulders' ends are infinite) */
                sup0[na] = cut ? t->p[0] : -INFINITY;
                sup1[na] = cut ? t->p[t->kind == FZ_TRIANGLE ? 2 : 3] : INFINITY;
            }
            act[na++] = k;
        }
    double A = 0.0, M = 0.0;
    for (int s = 0; s + 1 < n; s++) {
        double x0 = xs[s], x1 = xs[s + 1], w = x1 - x0;
        if (!(w > 0.0))
            continue;
        /* each shape is linear on (x0, x1): sample at the quarter points
         * (away from any jump at the ends) and extrapolate to the ends */
        double q0 = x0 + 0.25 * w, q1 = x1 - 0.25 * w;
        double *ya = e->ya, *yb = e->yb; /* values at x0+, x1- */
        int m = 0;
        for (int ia = 0; ia < na; ia++) {
            const int k = act[ia];
            if (ia < 64 && (q1 < sup0[ia] || q0 > sup1[ia]))
                continue; /* 0 at both quarter points */
            double f0 = tnorm(impl, term_mu_ideal(&v->terms[k], q0), v->deg[k]);
            double f1 = tnorm(impl, term_mu_ideal(&v->terms[k], q1), v->deg[k]);
            if (f0 == 0.0 && f1 == 0.0)
                continue;
            double sl = 2.0 * (f1 - f0); /* per unit t: (f1 - f0) / 0.5 */
            ya[m] = f0 - 0.25 * sl;
            yb[m] = f1 + 0.25 * sl;
            m++;
        }
        if (m == 0)
            continue;
        envelope(ya, yb, m, x0, w, &A, &M);
    }
    return M / A;
}

/* ------------------------------------------------------------------ */
/* Inference                                                           */
/* ------------------------------------------------------------------ */
/* fuzzylite's Antecedent::activationDegree on a proposition */
static double prop_degree(const fz_engine *e, const fz_prop *pr)
{
    const fz_var *v = &e->in[pr->var];
    if (!v->enabled)
        return 0.0;
    int h = pr->nhedge - 1;
    double mu;
    if (h >= 0 && pr->hedge[h] == FZ_H_ANY) {
        mu = 1.0; /* "is [hedges] any": the hedges before any, applied to 1 */
        h--;
    } else {
        mu = v->mu_in[pr->term];
    }
    for (; h >= 0; h--)
        mu = fz_hedge_apply(pr->hedge[h], mu);
    return mu;
}

/* weight * antecedent degree, the antecedent evaluated in postfix order */
static double rule_degree(fz_engine *e, const fz_block *bl, const fz_rule *ru)
{
    const fz_node *nd0 = ru->ante;
#define PROP_MU(nd) ((nd)->prop.nhedge ? prop_degree(e, &(nd)->prop) : e->in[(nd)->prop.var].mu_in[(nd)->prop.term])
    if (ru->chain == FZ_N_AND || ru->chain == FZ_N_OR) {
        double d = PROP_MU(nd0);
        for (int a = 1; a < ru->nante; a += 2) {
            double m = PROP_MU(nd0 + a);
            d = ru->chain == FZ_N_AND ? tnorm(bl->conj, d, m) : snorm(bl->disj, d, m);
        }
        return ru->weight * d;
    }
    double *st = e->stack;
    int top = 0;
    for (int a = 0; a < ru->nante; a++) {
        const fz_node *nd = &ru->ante[a];
        if (nd->kind == FZ_N_PROP) {
            /* no hedges: the membership (0 for a disabled input) */
            st[top++] = PROP_MU(nd);
        } else {
            double r = st[--top], l = st[top - 1];
            st[top - 1] = nd->kind == FZ_N_AND ? tnorm(bl->conj, l, r) : snorm(bl->disj, l, r);
        }
    }
    return ru->weight * st[0];
#undef PROP_MU
}

/* a[0..n) and b[0..n) the same bit for bit (memcmp, inline) */
static inline int same_bits(const double *a, const double *b, int n)
{
    for (int i = 0; i < n; i++) {
        unsigned long long ua, ub;
        memcpy(&ua, &a[i], sizeof ua);
        memcpy(&ub, &b[i], sizeof ub);
        if (ua != ub)
            return 0;
    }
    return 1;
}

fz_result fz_engine_process(fz_engine *e, const double *in, double *out)
{
    int bad = 0;
    /* the memberships, and the rules that can fire: a simple rule
     * (fz_engine_finish: an and-chain of memberships) that names a term whose
     * membership is 0 has degree 0 (min or product with 0) and is not
     * evaluated: live = the complement of the OR of those terms' rule masks */
    const int nw = e->nw;
    unsigned long long *live = e->live;
    for (int w = 0; w < nw; w++)
        live[w] = 0; /* (the dead rules first) */
    for (int i = 0, off = 0; i < e->nin; off += e->in[i].nterms, i++) {
        fz_var *v = &e->in[i];
        double x = in[i];
        if (isnan(x))
            bad = 1;
        if (v->lock_range)
            x = x < v->min ? v->min : x > v->max ? v->max : x;
        const int masked = e->masked; /* table blocks' lists, other blocks' masks */
        unsigned long long *zm = e->zmask + (size_t)i * nw;
        if (!v->memo || !same_bits(&x, &v->x_memo, 1)) {
            /* the memberships (the same input bit for bit: the memo's) */
            int *nz = e->nzk + off, n = 0, *sp = e->sup + off;
            const int list = e->tables != NULL;
            const double nz_min = e->nz_min; /* (table_blocks: -inf, or FZ_MACHEPS) */
            unsigned long long pat = 0;
            if (v->cell && x > v->c_lo && x < v->c_hi) {
                /* in the memo's cell: only its terms in support change (the others stay 0) */
                pat = v->c_pat;
                /* (x is not NaN here; the loop's invariants in locals) */
                const int ns = v->nsup;
                const fz_term *terms = v->terms;
                double *mu_in = v->mu_in;
                for (int q = 0; q < ns; q++) {
                    const int k = sp[q];
                    const fz_term *t = &terms[k];
                    double mu = t->kind == FZ_TRIANGLE ? tri_mu(t, x) : term_mu_tol(t, x);
                    mu_in[k] = mu;
                    if (mu == 0.0)
                        pat |= 1ull << k;
                    else if (list && !(mu < nz_min))
                        nz[n++] = k;
                }
            } else {
                double lo = -INFINITY, hi = INFINITY;
                int ns = 0, ok = v->enabled && v->nterms <= 64 && !isnan(x);
                unsigned long long outside = 0;
                for (int k = 0; k < v->nterms; k++) {
                    const fz_term *t = &v->terms[k];
                    const int in_sup = v->enabled && !(x < t->s0 || x > t->s1);
                    double mu = in_sup ? term_mu_tol(t, x) : 0.0;
                    v->mu_in[k] = mu;
                    if (mu == 0.0)
                        pat |= k < 64 ? 1ull << k : 0;
                    else if (list && !(mu < nz_min))
                        nz[n++] = k;
                    if (in_sup)
                        sp[ns++] = k;
                    else
                        outside |= k < 64 ? 1ull << k : 0;
                    /* the cell: the nearest support ends on either side */
                    if (t->s0 < x)
                        lo = t->s0 > lo ? t->s0 : lo;
                    else if (t->s0 > x)
                        hi = t->s0 < hi ? t->s0 : hi;
                    else
                        ok = 0;
                    if (t->s1 < x)
                        lo = t->s1 > lo ? t->s1 : lo;
                    else if (t->s1 > x)
                        hi = t->s1 < hi ? t->s1 : hi;
                    else
                        ok = 0;
                }
                v->cell = ok;
                v->nsup = ns;
                v->c_lo = lo;
                v->c_hi = hi;
                v->c_pat = outside;
            }
            e->nnz[i] = n;
            if (masked && !(v->zok && pat == v->zpat)) {
                /* the OR of the masks of the terms that are 0 (another set than the memo's) */
                for (int w = 0; w < nw; w++)
                    zm[w] = 0;
                for (int k = 0; k < v->nterms; k++)
                    if (v->mu_in[k] == 0.0) {
                        const unsigned long long *u = e->use + (size_t)(off + k) * nw;
                        for (int w = 0; w < nw; w++)
                            zm[w] |= u[w];
                    }
                v->zpat = pat;
                v->zok = v->nterms <= 64;
            }
            v->x_memo = x;
            v->memo = !isnan(x);
        }
        if (masked) {
            live[0] |= zm[0]; /* (nw >= 1; two words cover 128 rules) */
            for (int w = 1; w < nw; w++)
                live[w] |= zm[w];
        }
    }
    for (int w = 0; w < nw; w++)
        live[w] = ~live[w];
    if (bad) {
        for (int j = 0; j < e->nout; j++)
            out[j] = NAN;
        snprintf(e->err, sizeof e->err, "fz_engine_process: an input is NaN");
        return FZ_ERR_INPUT;
    }
    for (int j = 0; j < e->nout; j++) {
        fz_var *v = &e->out[j];
        v->fired = 0;
        for (int k = 0; k < v->nterms; k++)
            v->deg[k] = 0.0;
    }
    e->nfired = 0;
    fz_op impl = e->impl;
    int g0 = 0; /* number of the block's first rule */
    for (int b = 0; b < e->nblocks; g0 += e->blocks[b].nrules, b++) {
        const fz_block *bl = &e->blocks[b];
        if (!bl->enabled)
            continue;
        if (bl->table) {
            /* the rules of the terms not 0 of its two inputs (table_blocks) */
            const fz_var *va = &e->in[bl->ga], *vb = &e->in[bl->gb];
            const int *za = e->nzk + e->nzoff[bl->ga], *zb = e->nzk + e->nzoff[bl->gb];
            /* (the loop's invariants in locals: the same operations, in the same order) */
            const int na = e->nnz[bl->ga], nb = e->nnz[bl->gb], ntb = bl->ntb, tprod = bl->conj == FZ_OP_PRODUCT;
            const fz_tcell *gcell = bl->gcell;
            const double *mua = va->mu_in, *mub = vb->mu_in;
            int nfired = 0;
            for (int ia = 0; ia < na; ia++) {
                const double ma = mua[za[ia]];
                const fz_tcell *row = gcell + (size_t)za[ia] * ntb;
                for (int ib = 0; ib < nb; ib++) {
                    const int kb = zb[ib];
                    const fz_tcell *cl = &row[kb];
                    if (!cl->ru)
                        continue;
                    const double mb = mub[kb];
                    double d = tprod ? ma * mb : (ma < mb ? ma : mb);
                    d *= cl->ru->weight;
                    if (!(d >= FZ_MACHEPS))
                        continue;
                    nfired++;
                    fz_var *v = cl->ov;
                    if (!v->enabled)
                        continue;
                    v->fired = 1;
                    double *dg = cl->dg;
                    if (d > *dg)
                        *dg = d;
                }
            }
            e->nfired += nfired;
            continue;
        }
        /* the block's live rules in order: the set bits of live in [g0, g0 + nrules) */
        const int g1 = g0 + bl->nrules, prod = bl->conj == FZ_OP_PRODUCT;
        for (int w = g0 / 64; w * 64 < g1; w++) {
            unsigned long long bits = live[w];
            if (w == g0 / 64 && g0 % 64)
                bits &= ~0ull << (g0 % 64);
            while (bits) {
                int g = w * 64 + __builtin_ctzll(bits);
                bits &= bits - 1;
                if (g >= g1)
                    break;
                const fz_fast *f = &e->fast[g];
                if (f->n) {
                    /* the compiled rule: the same operations in the same order as below */
                    double d = *f->mu[0];
                    for (int a = 1; a < f->n; a++) {
                        const double m = *f->mu[a];
                        d = prod ? d * m : (d < m ? d : m);
                    }
                    d *= f->ru->weight;
                    if (!(d >= FZ_MACHEPS))
                        continue;
                    e->nfired++;
                    fz_var *v = f->ov;
                    if (!v->enabled)
                        continue;
                    v->fired = 1;
                    if (d > v->deg[f->term])
                        v->deg[f->term] = d;
                    continue;
                }
                const fz_rule *ru = &bl->rules[g - g0];
                double d;
                if (ru->simple) {
                    /* the memberships of an and-chain without hedges (rule_degree's first case) */
                    const fz_node *nd = ru->ante;
                    d = e->in[nd->prop.var].mu_in[nd->prop.term];
                    for (int a = 1; a < ru->nante; a += 2) {
                        double m = e->in[nd[a].prop.var].mu_in[nd[a].prop.term];
                        d = bl->conj == FZ_OP_PRODUCT ? d * m : (d < m ? d : m);
                    }
                    d *= ru->weight;
                } else {
                    d = rule_degree(e, bl, ru);
                }
                if (!(d >= FZ_MACHEPS)) /* fuzzylite: Op::isGt(d, 0) */
                    continue;
                e->nfired++;
                for (int c = 0; c < ru->ncons; c++) {
                    const fz_prop *pr = &ru->cons[c];
                    fz_var *v = &e->out[pr->var];
                    if (!v->enabled)
                        continue;
                    /* fuzzylite's Consequent::modify: the hedges of a conclusion
                     * change the degree passed on to the later ones too */
                    for (int h = pr->nhedge - 1; h >= 0; h--)
                        d = fz_hedge_apply(pr->hedge[h], d);
                    v->fired = 1;
                    if (d > v->deg[pr->term])
                        v->deg[pr->term] = d;
                }
            }
        }
    }
    fz_result res = FZ_OK;
    for (int j = 0; j < e->nout; j++) {
        fz_var *v = &e->out[j];
        double y;
        if (v->fired) {
            /* one implication per engine (checked at load); the same degrees
             * bit for bit as the memo's: its centroid */
            const int key = 2 * (int)e->centroid + (e->no_grid != 0);
            if (v->cmemo && v->ckey == key && same_bits(v->deg, v->cdeg, v->nterms)) {
                y = v->cval;
            } else {
                y = e->centroid == FZ_CENTROID_DISCRETE ? centroid_discrete(v, impl) : centroid_exact(e, v, impl);
                memcpy(v->cdeg, v->deg, (size_t)v->nterms * sizeof(double));
                v->cval = y;
                v->ckey = key;
                v->cmemo = 1;
            }
        } else if (v->lock_previous && !isnan(v->previous)) {
            y = v->previous;
        } else {
            y = v->def;
        }
        if (v->lock_range && !isnan(y))
            y = y < v->min ? v->min : y > v->max ? v->max : y;
        if (isfinite(y))
            v->previous = y;
        if (isnan(y))
            res = FZ_ERR_NAN;
        out[j] = y;
    }
    if (res != FZ_OK)
        snprintf(e->err, sizeof e->err, "fz_engine_process: an output is NaN");
    return res;
}
