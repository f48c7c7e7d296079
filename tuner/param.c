/* param.c: the tracking controller's membership breakpoints as free,
 * box-bounded variables for NLopt (see tune.h, "Parameterisation").
 *
 * Each variable's terms are a chain (strong fuzzy partition) over peaks
 * p_0 < ... < p_{K-1} in (lo, hi), so every breakpoint of every term is one
 * of the peaks or a range end. The K + 1 gaps g_j between lo, the peaks and
 * hi are (hi - lo) softmax(z) with z_0 = 0 fixed, so any z in the box gives
 * ordered peaks strictly inside the range, and every ordered set of peaks
 * has a z (the map is a bijection onto the open simplex; the box only caps
 * the ratio of two gaps at exp(2 TUNE_Z_MAX)). Symmetric: the upper half
 * 0 < p_{m+1} < ... < p_{K-1} < hi is the softmax of m + 1 gaps, the lower
 * half its mirror. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tune_impl.h"

void tune_pmap_free(tune_pmap *m)
{
    if (!m)
        return;
    rtg_free(m->vars);
    rtg_free(m->refs);
    rtg_free(m->peaks);
    rtg_free(m->peak0);
    rtg_free(m);
}

const char *tune_pmap_error(const tune_pmap *m) { return m->err; }

/* "file:line: " of engine parameter k (the FLL's term line), for messages */
static void where(const fz_engine *e, int k, char *buf, size_t len)
{
    const char *src = fz_engine_source(e);
    int line = fz_engine_param_line(e, k);
    if (src && *src && line > 0)
        snprintf(buf, len, "%s:%d: ", src, line);
    else if (src && *src)
        snprintf(buf, len, "%s: ", src);
    else
        buf[0] = 0;
}
int tune_pmap_count(const tune_pmap *m) { return m->nz; }

/* split "var.term.k" */
static int split_name(const char *s, char *var, size_t nv, char *term, size_t nt, int *k)
{
    const char *a = strchr(s, '.'), *b = strrchr(s, '.');
    if (!a || a == b || (size_t)(a - s) >= nv || (size_t)(b - a - 1) >= nt)
        return 0;
    memcpy(var, s, (size_t)(a - s));
    var[a - s] = 0;
    memcpy(term, a + 1, (size_t)(b - a - 1));
    term[b - a - 1] = 0;
    *k = atoi(b + 1);
    return 1;
}

tune_pmap *tune_pmap_create(const fz_engine *e, int symmetric)
{
    tune_pmap *m = rtg_calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->symmetric = symmetric;
    int np = fz_engine_nparams(e);
    int nvmax = fz_engine_ninputs(e) + fz_engine_noutputs(e);
    double *val = rtg_malloc(sizeof(double) * (size_t)(np ? np : 1));
    m->refs = rtg_calloc((size_t)(np ? np : 1), sizeof *m->refs);
    m->vars = rtg_calloc((size_t)(nvmax ? nvmax : 1), sizeof *m->vars);
    m->peak0 = rtg_calloc((size_t)(nvmax ? nvmax : 1), sizeof *m->peak0);
    m->peaks = rtg_calloc((size_t)(np ? np : 1), sizeof *m->peaks);
    if (!val || !m->refs || !m->vars || !m->peak0 || !m->peaks) {
        rtg_free(val);
        tune_pmap_free(m);
        return NULL;
    }
    m->np = np;
    fz_engine_get_params(e, val);
    char name[256], var[128], term[128], prevterm[128] = "", at[600] = "";
    int k = 0;
    /* pass 1: variables and their terms (each term a run of parameters) */
    int p = 0;
    while (p < np) {
        fz_engine_param_name(e, p, name, sizeof name);
        int vx;
        if (!split_name(name, var, sizeof var, term, sizeof term, &vx)) {
            snprintf(m->err, sizeof m->err, "parameter '%s': unexpected name", name);
            goto out;
        }
        tune_pvar *V = &m->vars[m->nvar];
        snprintf(V->name, sizeof V->name, "%s", var);
        int ii = fz_engine_input_index(e, var), oo = fz_engine_output_index(e, var);
        int is_out = p >= 0 && ii < 0;
        if (ii >= 0)
            fz_engine_input_range(e, ii, &V->lo, &V->hi);
        else if (oo >= 0)
            fz_engine_output_range(e, oo, &V->lo, &V->hi);
        /* collect the terms of this variable */
        int q = p, nterm = 0;
        int first[64], cnt[64], vtx0[64];
        prevterm[0] = 0;
        while (q < np) {
            char v2[128], t2[128];
            fz_engine_param_name(e, q, name, sizeof name);
            split_name(name, v2, sizeof v2, t2, sizeof t2, &k);
            if (strcmp(v2, var))
                break;
            if (nterm == 0 || strcmp(t2, prevterm)) {
                if (nterm == 64) {
                    snprintf(m->err, sizeof m->err, "variable '%s': more than 64 terms", var);
                    goto out;
                }
                first[nterm] = q;
                cnt[nterm] = 0;
                vtx0[nterm] = k;
                nterm++;
                snprintf(prevterm, sizeof prevterm, "%s", t2);
            }
            cnt[nterm - 1]++;
            q++;
        }
        int K = nterm;
        V->K = K;
        m->peak0[m->nvar] = m->npeaks;
        if (K < 2) {
            snprintf(m->err, sizeof m->err, "variable '%s': needs at least 2 terms in a chain", var);
            goto out;
        }
        /* expected shape of each term, as peak indices (-1: lo, -2: hi) */
        for (int t = 0; t < K; t++) {
            int exp_[3], ne = 0;
            if (t == 0 && cnt[t] == 2 && vtx0[t] == 2 && !is_out) {
                exp_[0] = 0; exp_[1] = 1; ne = 2;              /* Trapezoid -inf -inf p0 p1 */
            } else if (t == K - 1 && cnt[t] == 2 && vtx0[t] == 0 && !is_out) {
                exp_[0] = K - 2; exp_[1] = K - 1; ne = 2;      /* Trapezoid p_{K-2} p_{K-1} inf inf */
            } else if (cnt[t] == 3 && vtx0[t] == 0) {
                exp_[0] = t - 1; exp_[1] = t; exp_[2] = t + 1; ne = 3;
                if (t == 0) exp_[0] = -1;
                if (t == K - 1) exp_[2] = -2;
            } else {
                fz_engine_param_name(e, first[t], name, sizeof name);
                where(e, first[t], at, sizeof at);
                snprintf(m->err, sizeof m->err, "%s%s: not a chain term (Triangle between its neighbours' peaks; shoulders on inputs, "
                         "Triangles to the range ends on outputs)", at, name);
                goto out;
            }
            for (int j = 0; j < ne; j++) {
                tune_pref *R = &m->refs[first[t] + j];
                R->var = m->nvar;
                R->peak = exp_[j] >= 0 ? m->npeaks + exp_[j] : -1;
                R->value = exp_[j] == -1 ? V->lo : exp_[j] == -2 ? V->hi : 0.0;
            }
        }
        /* peak values: the term's own peak (middle vertex, or the shoulder's plateau end) */
        double tol = 1e-9 * (V->hi - V->lo);
        for (int j = 0; j < K; j++)
            m->peaks[m->npeaks + j] = NAN;
        for (int r = p; r < q; r++) {
            tune_pref *R = &m->refs[r];
            if (R->peak < 0) {
                if (fabs(val[r] - R->value) > tol) {
                    fz_engine_param_name(e, r, name, sizeof name);
                    where(e, r, at, sizeof at);
                    snprintf(m->err, sizeof m->err, "%s%s = %.17g: an output's outer foot must be the range end %.17g",
                             at, name, val[r], R->value);
                    goto out;
                }
                continue;
            }
            double *pk = &m->peaks[R->peak];
            if (isnan(*pk))
                *pk = val[r];
            else if (fabs(*pk - val[r]) > tol) {
                fz_engine_param_name(e, r, name, sizeof name);
                where(e, r, at, sizeof at);
                snprintf(m->err, sizeof m->err, "%s%s = %.17g: not shared with its neighbour (%.17g): not a chain",
                         at, name, val[r], *pk);
                goto out;
            }
        }
        for (int j = 0; j < K; j++) {
            double a = j ? m->peaks[m->npeaks + j - 1] : V->lo, b = m->peaks[m->npeaks + j];
            if (!(b > a) || (j == K - 1 && !(V->hi > b))) {
                snprintf(m->err, sizeof m->err, "variable '%s': peaks not strictly inside the range and ordered", var);
                goto out;
            }
        }
        if (symmetric) {
            if (K % 2 == 0 || fabs(V->lo + V->hi) > tol) {
                snprintf(m->err, sizeof m->err, "variable '%s': symmetric tuning needs an odd term count and a "
                                                "range symmetric about 0", var);
                goto out;
            }
            int mid = K / 2;
            for (int j = 0; j <= mid; j++)
                if (fabs(m->peaks[m->npeaks + mid + j] + m->peaks[m->npeaks + mid - j]) > tol) {
                    snprintf(m->err, sizeof m->err, "variable '%s': terms not symmetric about ZE "
                                                    "(tune with symmetric = 0)", var);
                    goto out;
                }
            V->nz = mid;
        } else {
            V->nz = K;
        }
        V->z0 = m->nz;
        m->nz += V->nz;
        m->npeaks += K;
        m->nvar++;
        p = q;
    }
out:
    rtg_free(val);
    return m;
}

static void peaks_of(const tune_pmap *m, int v, const double *z, double *pk)
{
    const tune_pvar *V = &m->vars[v];
    const double *zz = z + V->z0;
    int ng = V->nz + 1;
    double w[130], s = 0.0, zmax = 0.0;
    for (int j = 1; j < ng; j++)
        if (zz[j - 1] > zmax) zmax = zz[j - 1];
    for (int j = 0; j < ng; j++) {
        double zj = j ? zz[j - 1] : 0.0;
        if (zj > TUNE_Z_MAX) zj = TUNE_Z_MAX;
        if (zj < -TUNE_Z_MAX) zj = -TUNE_Z_MAX;
        w[j] = exp(zj - zmax);
        s += w[j];
    }
    if (m->symmetric) {
        int mid = V->K / 2;
        double c = 0.0;
        pk[mid] = 0.0;
        for (int i = 1; i <= mid; i++) {
            c += w[i - 1];
            pk[mid + i] = V->hi * (c / s);
            pk[mid - i] = -pk[mid + i];
        }
    } else {
        double c = 0.0;
        for (int k = 0; k < V->K; k++) {
            c += w[k];
            pk[k] = V->lo + (V->hi - V->lo) * (c / s);
        }
    }
}

fz_result tune_pmap_set(const tune_pmap *m, fz_engine *e, const double *z)
{
    double pk[1024], prm[4096];
    if (m->npeaks > 1024 || m->np > 4096)
        return FZ_ERR_INPUT;
    for (int v = 0; v < m->nvar; v++)
        peaks_of(m, v, z, pk + m->peak0[v]);
    for (int r = 0; r < m->np; r++)
        prm[r] = m->refs[r].peak >= 0 ? pk[m->refs[r].peak] : m->refs[r].value;
    return fz_engine_set_params(e, prm);
}

void tune_pmap_get(const tune_pmap *m, const fz_engine *e, double *z)
{
    double val[4096], pk[1024];
    if (m->np > 4096 || m->npeaks > 1024)
        return;
    fz_engine_get_params(e, val);
    for (int r = 0; r < m->np; r++)
        if (m->refs[r].peak >= 0)
            pk[m->refs[r].peak] = val[r];
    for (int v = 0; v < m->nvar; v++) {
        const tune_pvar *V = &m->vars[v];
        const double *p = pk + m->peak0[v];
        double g[130];
        int ng = V->nz + 1;
        if (m->symmetric) {
            int mid = V->K / 2;
            for (int j = 0; j < ng; j++)
                g[j] = (j < mid ? p[mid + j + 1] : V->hi) - p[mid + j];
        } else {
            for (int j = 0; j < ng; j++)
                g[j] = (j < V->K ? p[j] : V->hi) - (j ? p[j - 1] : V->lo);
        }
        for (int j = 1; j < ng; j++) {
            double zj = log(g[j] / g[0]);
            z[V->z0 + j - 1] = zj > TUNE_Z_MAX ? TUNE_Z_MAX : zj < -TUNE_Z_MAX ? -TUNE_Z_MAX : zj;
        }
    }
}

const char *tune_pmap_name(const tune_pmap *m, int k, char *buf, size_t len)
{
    for (int v = 0; v < m->nvar; v++)
        if (k >= m->vars[v].z0 && k < m->vars[v].z0 + m->vars[v].nz) {
            snprintf(buf, len, "%s.gap%d", m->vars[v].name, k - m->vars[v].z0 + 1);
            return buf;
        }
    snprintf(buf, len, "?");
    return buf;
}
