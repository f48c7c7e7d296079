/* motion.c: measured motor positions from a CSV, replayed through a
 * least-squares cubic B-spline (GSL gsl_bspline + gsl_multifit_linear).
 *
 * CSV: a header row naming the columns, "t" (s) and any of x_v y_v theta_v
 * x_T l (m, rad); one row per sample, times strictly increasing. The knots
 * are uniform with spacing [inputs] spline_dt (0.5 s by default): fewer
 * coefficients than samples, so the fit smooths measurement noise. The
 * spline's second derivative drives the motored coordinate; its value and
 * slope at the first sample give the initial position and rate. Time is
 * shifted so that the first sample is t = 0.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_bspline.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit.h>

#include "case_impl.h"

struct case_motion {
    double t0, t1;                      /* range after the shift, s */
    gsl_bspline_workspace *bw[CRANE_NU]; /* NULL where the CSV has no column */
    gsl_vector *coef[CRANE_NU];
    gsl_matrix *dB;
};

static const char *const motion_cols[CRANE_NU] = {"x_v", "y_v", "theta_v", "x_T", "l"};

static crane_result fail(crane_case *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
#include <stdarg.h>
static crane_result fail(crane_case *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err, sizeof c->err, fmt, ap);
    va_end(ap);
    c->status = CRANE_ERR_INPUT;
    return CRANE_ERR_INPUT;
}

static char *resolve(const crane_case *c, const char *name)
{
    size_t dn = 0;
    if (name[0] != '/' && c->motion_entry->line > 0 && c->path) {
        const char *slash = strrchr(c->path, '/');
        if (slash) dn = (size_t)(slash - c->path) + 1;
    }
    char *p = rtg_malloc(dn + strlen(name) + 1);
    if (!p) return NULL;
    memcpy(p, c->path ? c->path : "", dn);
    strcpy(p + dn, name);
    return p;
}

void case_free_motion(crane_case *c)
{
    case_motion *m = c->motion;
    if (!m) return;
    for (int i = 0; i < CRANE_NU; i++) {
        if (m->bw[i]) gsl_bspline_free(m->bw[i]);
        if (m->coef[i]) gsl_vector_free(m->coef[i]);
    }
    if (m->dB) gsl_matrix_free(m->dB);
    rtg_free(m);
    c->motion = NULL;
}

crane_result case_load_motion(crane_case *c)
{
    case_entry *e = c->motion_entry;
    char *path = resolve(c, e->value);
    if (!path) return CRANE_ERR_NOMEM;
    FILE *f = fopen(path, "r");
    if (!f) {
        crane_result r = fail(c, "%s:%d: [inputs] file: cannot open '%s': %s", e->file, e->line, path,
                              strerror(errno));
        rtg_free(path);
        return r;
    }
    crane_result rc = CRANE_OK;
    int col_of[16], ncol = 0, tcol = -1;
    double *data = NULL;
    size_t nrow = 0, cap = 0;
    char line[4096];
    int lineno = 0;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    rtg_input_note(path);
    /* lines through rtg_read_line: a byte-order mark skipped, a NUL byte or
     * an over-long line an error */
#define MOTION_LINE(lr)                                                                                      \
    ((lr) == RTG_LINE_LONG  ? fail(c, "%s:%d: line longer than %zu characters", path, lineno, sizeof line - 2) \
     : (lr) == RTG_LINE_NUL ? fail(c, "%s:%d: NUL byte in the line (not a text file?)", path, lineno)          \
                            : CRANE_OK)
    int lr = rtg_read_line(f, line, sizeof line, &lineno);
    if (lr <= RTG_LINE_EOF) {
        rc = lr == RTG_LINE_EOF || lr == RTG_LINE_ERROR ? fail(c, "%s:1: empty motion file", path) : MOTION_LINE(lr);
        goto out;
    }
    for (char *tok = strtok(line, ",\r\n"); tok; tok = strtok(NULL, ",\r\n")) {
        while (*tok == ' ') tok++;
        char *end = tok + strlen(tok);
        while (end > tok && end[-1] == ' ') *--end = '\0';
        if (ncol == 16) { rc = fail(c, "%s:1: too many columns", path); goto out; }
        int k = -2;
        if (!strcmp(tok, "t")) { k = -1; tcol = ncol; }
        for (int i = 0; i < CRANE_NU; i++)
            if (!strcmp(tok, motion_cols[i])) k = i;
        if (k == -2) {
            rc = fail(c, "%s:1: unknown column '%s' (known: t x_v y_v theta_v x_T l)", path, tok);
            goto out;
        }
        for (int j = 0; j < ncol; j++)
            if (col_of[j] == k) { rc = fail(c, "%s:1: column '%s' given twice", path, tok); goto out; }
        col_of[ncol++] = k;
    }
    if (tcol < 0 || ncol < 2) { rc = fail(c, "%s:1: need a 't' column and at least one motor column", path); goto out; }
    while ((lr = rtg_read_line(f, line, sizeof line, &lineno)) != RTG_LINE_EOF && lr != RTG_LINE_ERROR) {
        if (lr != RTG_LINE_OK) { rc = MOTION_LINE(lr); goto out; }
        char *s = line;
        while (*s == ' ' || *s == '\t') s++;
        if (*s == '\n' || *s == '\r' || *s == '\0' || *s == '#') continue;
        if (nrow == cap) {
            cap = cap ? 2 * cap : 256;
            double *nd = rtg_realloc(data, cap * (size_t)ncol * sizeof *nd);
            if (!nd) { rc = CRANE_ERR_NOMEM; goto out; }
            data = nd;
        }
        double *row = data + nrow * (size_t)ncol;
        for (int j = 0; j < ncol; j++) {
            char *end;
            errno = 0;
            double v = strtod(s, &end);
            if (end == s || errno == ERANGE || !isfinite(v)) {
                rc = fail(c, "%s:%d: column %d: expected a finite number", path, lineno, j + 1);
                goto out;
            }
            row[j] = v;
            s = end;
            while (*s == ' ' || *s == '\t') s++;
            if (j < ncol - 1) {
                if (*s != ',') { rc = fail(c, "%s:%d: expected %d columns", path, lineno, ncol); goto out; }
                s++;
            }
        }
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') s++;
        if (*s) { rc = fail(c, "%s:%d: expected %d columns", path, lineno, ncol); goto out; }
        if (nrow > 0 && !(row[tcol] > data[(nrow - 1) * (size_t)ncol + tcol])) {
            rc = fail(c, "%s:%d: time %g is not after the previous time %g", path, lineno, row[tcol],
                      data[(nrow - 1) * (size_t)ncol + tcol]);
            goto out;
        }
        nrow++;
    }
    if (lr == RTG_LINE_ERROR) { rc = fail(c, "%s: read error", path); goto out; }
    if (nrow < 8) { rc = fail(c, "%s: need at least 8 samples, got %zu", path, nrow); goto out; }
    case_motion *m = rtg_calloc(1, sizeof *m);
    if (!m) { rc = CRANE_ERR_NOMEM; goto out; }
    c->motion = m;
    double tfirst = data[tcol], tlast = data[(nrow - 1) * (size_t)ncol + tcol];
    m->t0 = 0.0;
    m->t1 = tlast - tfirst;
    /* knots every spline_dt, but no more than the samples can fix (nbreak + 2
     * coefficients <= nrow); clamped in floating point first, since a long
     * log over a tiny spline_dt does not fit a size_t */
    double nb = ceil(m->t1 / c->spline_dt) + 1.0;
    size_t nbreak = nb < (double)nrow ? (size_t)nb : nrow;
    if (nbreak < 2) nbreak = 2;
    if (nbreak > 2 && nbreak + 2 > nrow) nbreak = nrow > 4 ? nrow - 2 : 2;
    m->dB = gsl_matrix_alloc(nbreak + 2, 3);
    gsl_vector *B = gsl_vector_alloc(nbreak + 2);
    gsl_matrix *X = gsl_matrix_alloc(nrow, nbreak + 2);
    gsl_vector *y = gsl_vector_alloc(nrow);
    gsl_matrix *cov = gsl_matrix_alloc(nbreak + 2, nbreak + 2);
    gsl_multifit_linear_workspace *mw = gsl_multifit_linear_alloc(nrow, nbreak + 2);
    if (!m->dB || !B || !X || !y || !cov || !mw) rc = CRANE_ERR_NOMEM;
    for (int j = 0; j < ncol && !rc; j++) {
        int k = col_of[j];
        if (k < 0) continue;
        m->bw[k] = gsl_bspline_alloc(4, nbreak);
        m->coef[k] = gsl_vector_alloc(nbreak + 2);
        if (!m->bw[k] || !m->coef[k]) { rc = CRANE_ERR_NOMEM; break; }
        gsl_bspline_knots_uniform(m->t0, m->t1, m->bw[k]);
        for (size_t r = 0; r < nrow; r++) {
            gsl_bspline_eval(data[r * (size_t)ncol + tcol] - tfirst, B, m->bw[k]);
            for (size_t q = 0; q < nbreak + 2; q++) gsl_matrix_set(X, r, q, gsl_vector_get(B, q));
            gsl_vector_set(y, r, data[r * (size_t)ncol + j]);
        }
        double chisq;
        if (gsl_multifit_linear(X, y, m->coef[k], cov, &chisq, mw)) {
            rc = fail(c, "%s: the spline fit of column '%s' failed", path, motion_cols[k]);
            break;
        }
    }
    gsl_vector_free(B);
    gsl_matrix_free(X);
    gsl_vector_free(y);
    gsl_matrix_free(cov);
    gsl_multifit_linear_free(mw);
    if (!rc) {
        int have[CRANE_NU];
        double pos[CRANE_NU], vel[CRANE_NU], acc[CRANE_NU];
        case_motion_eval(c, 0.0, have, pos, vel, acc);
        for (int i = 0; i < CRANE_NU; i++)
            if (have[i]) {
                c->x0[i] = pos[i];
                c->x0[CRANE_RATE(i)] = vel[i];
            }
    }
out:
    gsl_set_error_handler(old);
    if (rc == CRANE_ERR_NOMEM) { c->status = rc; snprintf(c->err, sizeof c->err, "out of memory"); }
    rtg_free(data);
    fclose(f);
    rtg_free(path);
    return rc;
}

int case_motion_eval(const crane_case *c, double t, int have[CRANE_NU], double pos[CRANE_NU],
                     double vel[CRANE_NU], double acc[CRANE_NU])
{
    case_motion *m = c->motion;
    for (int i = 0; i < CRANE_NU; i++) {
        have[i] = m && m->bw[i];
        if (!have[i]) continue;
        double tt = t < m->t0 ? m->t0 : t > m->t1 ? m->t1 : t;
        gsl_bspline_deriv_eval(tt, 2, m->dB, m->bw[i]);
        double p = 0, v = 0, a = 0;
        for (size_t q = 0; q < m->coef[i]->size; q++) {
            double cq = gsl_vector_get(m->coef[i], q);
            p += cq * gsl_matrix_get(m->dB, q, 0);
            v += cq * gsl_matrix_get(m->dB, q, 1);
            a += cq * gsl_matrix_get(m->dB, q, 2);
        }
        if (t > m->t1) { p += v * (t - m->t1); a = 0.0; }
        pos[i] = p;
        vel[i] = v;
        acc[i] = (t > m->t1 || t < m->t0) ? 0.0 : a;
    }
    return 0;
}

void case_motion_range(const crane_case *c, double *t0, double *t1)
{
    *t0 = c->motion ? c->motion->t0 : 0.0;
    *t1 = c->motion ? c->motion->t1 : 0.0;
}
