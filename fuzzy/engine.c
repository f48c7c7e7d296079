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
 * nothing.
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

double fz_term_mu(const fz_term *t, double x)
{
    const double *p = t->p, h = t->height;
    if (isnan(x))
        return NAN;
    switch (t->kind) {
    case FZ_TRIANGLE:
        if (lt(x, p[0]) || gt(x, p[2]))
            return 0.0;
        if (eq(x, p[1]))
            return h;
        if (lt(x, p[1]))
            return p[0] == -INFINITY ? h : h * (x - p[0]) / (p[1] - p[0]);
        return p[2] == INFINITY ? h : h * (p[2] - x) / (p[2] - p[1]);
    case FZ_TRAPEZOID:
        if (lt(x, p[0]) || gt(x, p[3]))
            return 0.0;
        if (lt(x, p[1])) {
            if (p[0] == -INFINITY)
                return h;
            double v = (x - p[0]) / (p[1] - p[0]);
            return h * (v < 1.0 ? v : 1.0);
        }
        if (le(x, p[2]))
            return h;
        if (lt(x, p[3]))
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
    }
    return 0.0;
}

/* The ideal (tolerance-free) membership, for the exact integral: linear
 * between consecutive vertices, so it may be sampled inside an interval. */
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
    }
    return 0.0;
}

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
int fz_engine_finish(fz_engine *e)
{
    int maxb = 2;
    for (int i = 0; i < e->nin; i++) {
        rtg_free(e->in[i].mu_in);
        e->in[i].mu_in = rtg_calloc((size_t)e->in[i].nterms + 1, sizeof(double));
        if (!e->in[i].mu_in)
            return -1;
    }
    for (int j = 0; j < e->nout; j++) {
        fz_var *v = &e->out[j];
        rtg_free(v->deg);
        v->deg = rtg_calloc((size_t)v->nterms + 1, sizeof(double));
        if (!v->deg)
            return -1;
        v->previous = NAN;
        if (6 * v->nterms + 2 > maxb)
            maxb = 6 * v->nterms + 2;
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
    return 0;
}

static void free_var(fz_var *v)
{
    for (int k = 0; k < v->nterms; k++)
        rtg_free(v->terms[k].name);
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

void fz_engine_set_centroid(fz_engine *e, fz_centroid mode) { e->centroid = mode; }

static fz_result fail(fz_engine *e, fz_result r, const char *msg)
{
    snprintf(e->err, sizeof e->err, "%s", msg);
    return r;
}

fz_result fz_engine_set_resolution(fz_engine *e, int j, int n)
{
    if (n < 1 || j < -1 || j >= e->nout)
        return fail(e, FZ_ERR_INPUT, "fz_engine_set_resolution: need N >= 1 and a valid output");
    for (int k = 0; k < e->nout; k++)
        if (j < 0 || j == k)
            e->out[k].resolution = n;
    return FZ_OK;
}

int fz_engine_resolution(const fz_engine *e, int j) { return e->out[j].resolution; }

void fz_engine_reset(fz_engine *e)
{
    for (int j = 0; j < e->nout; j++)
        e->out[j].previous = NAN;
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
    return FZ_OK;
}

/* ------------------------------------------------------------------ */
/* Parameters                                                          */
/* ------------------------------------------------------------------ */
/* Calls fn for every finite vertex in order; returns the count. */
typedef struct param_ref { fz_var *v; int term; int k; } param_ref;

static int param_walk(const fz_engine *e, int want, param_ref *out)
{
    int n = 0;
    for (int side = 0; side < 2; side++) {
        int nv = side ? e->nout : e->nin;
        fz_var *vars = side ? e->out : e->in;
        for (int i = 0; i < nv; i++)
            for (int t = 0; t < vars[i].nterms; t++)
                for (int k = 0; k < vars[i].terms[t].np; k++) {
                    if (!isfinite(vars[i].terms[t].p[k]))
                        continue;
                    if (n == want && out) {
                        out->v = &vars[i];
                        out->term = t;
                        out->k = k;
                    }
                    n++;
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
            for (int t = 0; t < vars[i].nterms; t++)
                for (int k = 0; k < vars[i].terms[t].np; k++)
                    if (isfinite(vars[i].terms[t].p[k]))
                        p[n++] = vars[i].terms[t].p[k];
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

const char *fz_term_check(const fz_term *t)
{
    for (int k = 0; k < t->np; k++)
        if (isnan(t->p[k]))
            return "vertex is NaN";
    if (t->kind == FZ_RAMP)
        return t->p[0] == t->p[1] ? "Ramp start equals end" : "";
    for (int k = 0; k + 1 < t->np; k++)
        if (t->p[k] > t->p[k + 1])
            return "breakpoints out of order";
    if (t->kind == FZ_TRIANGLE && (t->p[1] == -INFINITY || t->p[1] == INFINITY))
        return "Triangle peak must be finite";
    if (t->kind == FZ_TRAPEZOID) {
        /* fuzzylite 6.0 handles a = -inf only with b = -inf (and d = inf with c = inf) */
        if ((t->p[0] == -INFINITY) != (t->p[1] == -INFINITY) ||
            (t->p[2] == INFINITY) != (t->p[3] == INFINITY))
            return "a shoulder needs both vertices infinite (-inf -inf c d or a b inf inf)";
        if (t->p[1] == INFINITY || t->p[2] == -INFINITY)
            return "Trapezoid plateau must be finite";
    }
    if (!(t->height >= 0.0 && t->height <= 1.0))
        return "height must be in [0, 1]";
    return "";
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
                for (int k = 0; k < tmp.np; k++)
                    if (isfinite(tmp.p[k]))
                        tmp.p[k] = p[idx++];
                const char *why = fz_term_check(&tmp);
                if (*why) {
                    snprintf(e->err, sizeof e->err, "fz_engine_set_params: %s.%s: %s", vars[i].name,
                             tmp.name, why);
                    return FZ_ERR_INPUT;
                }
            }
    }
    idx = 0;
    for (int side = 0; side < 2; side++) {
        int nv = side ? e->nout : e->nin;
        fz_var *vars = side ? e->out : e->in;
        for (int i = 0; i < nv; i++)
            for (int t = 0; t < vars[i].nterms; t++)
                for (int k = 0; k < vars[i].terms[t].np; k++)
                    if (isfinite(vars[i].terms[t].p[k]))
                        vars[i].terms[t].p[k] = p[idx++];
    }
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

static double centroid_exact(fz_engine *e, const fz_var *v, fz_op impl)
{
    double *xs = e->xs;
    int n = 0;
    double lo = v->min, hi = v->max;
    xs[n++] = lo;
    xs[n++] = hi;
    for (int k = 0; k < v->nterms; k++) {
        double d = v->deg[k];
        if (d <= 0.0)
            continue;
        const fz_term *t = &v->terms[k];
        const double *p = t->p;
        for (int q = 0; q < t->np; q++)
            if (p[q] > lo && p[q] < hi)
                xs[n++] = p[q];
        if (impl != FZ_OP_PRODUCT && d < t->height && t->height > 0.0) {
            /* clip points on the rising and falling edges: T(x) = d */
            double f = d / t->height, a, b;
            if (t->kind == FZ_TRIANGLE) {
                a = p[0] + f * (p[1] - p[0]);
                b = p[2] - f * (p[2] - p[1]);
            } else if (t->kind == FZ_TRAPEZOID) {
                a = p[0] + f * (p[1] - p[0]);
                b = p[3] - f * (p[3] - p[2]);
            } else {
                a = p[0] + f * (p[1] - p[0]);
                b = a;
            }
            if (a > lo && a < hi)
                xs[n++] = a;
            if (b > lo && b < hi)
                xs[n++] = b;
        }
    }
    sort_doubles(xs, n);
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
        for (int k = 0; k < v->nterms; k++) {
            if (v->deg[k] <= 0.0)
                continue;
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
        /* upper envelope of the lines y_k(t) = ya + (yb - ya) t, t in [0, 1] */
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
            add_piece(x0 + w * t, y0, x0 + w * tn, y1, &A, &M);
            t = tn;
            if (nxt < 0)
                break;
            cur = nxt;
        }
    }
    return M / A;
}

/* ------------------------------------------------------------------ */
/* Inference                                                           */
/* ------------------------------------------------------------------ */
fz_result fz_engine_process(fz_engine *e, const double *in, double *out)
{
    int bad = 0;
    for (int i = 0; i < e->nin; i++) {
        fz_var *v = &e->in[i];
        double x = in[i];
        if (isnan(x))
            bad = 1;
        if (v->lock_range)
            x = x < v->min ? v->min : x > v->max ? v->max : x;
        for (int k = 0; k < v->nterms; k++)
            v->mu_in[k] = v->enabled ? fz_term_mu(&v->terms[k], x) : 0.0;
    }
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
    for (int b = 0; b < e->nblocks; b++) {
        const fz_block *bl = &e->blocks[b];
        if (!bl->enabled)
            continue;
        for (int r = 0; r < bl->nrules; r++) {
            const fz_rule *ru = &bl->rules[r];
            double d = 0.0;
            for (int a = 0; a < ru->nante; a++) {
                const fz_prop *pr = &ru->ante[a];
                double mu = e->in[pr->var].mu_in[pr->term];
                if (pr->negate)
                    mu = 1.0 - mu;
                if (a == 0)
                    d = mu;
                else
                    d = ru->is_or ? snorm(bl->disj, d, mu) : tnorm(bl->conj, d, mu);
            }
            d *= ru->weight;
            if (!(d >= FZ_MACHEPS)) /* fuzzylite: Op::isGt(d, 0) */
                continue;
            e->nfired++;
            for (int c = 0; c < ru->ncons; c++) {
                fz_var *v = &e->out[ru->cons[c].var];
                if (!v->enabled)
                    continue;
                v->fired = 1;
                if (d > v->deg[ru->cons[c].term])
                    v->deg[ru->cons[c].term] = d;
            }
        }
    }
    fz_result res = FZ_OK;
    for (int j = 0; j < e->nout; j++) {
        fz_var *v = &e->out[j];
        double y;
        if (v->fired) {
            /* one implication per engine (checked at load) */
            y = e->centroid == FZ_CENTROID_DISCRETE ? centroid_discrete(v, impl)
                                                     : centroid_exact(e, v, impl);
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
