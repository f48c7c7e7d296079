/* plan_moves.c: the moves CSV of `rtg batch` (format: plan_moves.h). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan_moves.h"

enum { COL_NAME, COL_D0, COL_START, COL_TARGET, COL_CS, COL_CE, COL_GD0, COL_TY, COL_TH1, COL_STACKS, NCOL };
static const char *const col_names[NCOL] = {"name",      "d0",        "start",     "target",          "cable_start",
                                            "cable_end", "gantry_d0", "target_y",  "theta_v_end_deg", "stacks"};
#define MAX_FIELDS 64

typedef struct reader {
    const char *path;
    int lineno;
    char *err;
    size_t errlen;
} reader;

static plan_result bad(reader *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static plan_result bad(reader *r, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (r->lineno > 0)
        snprintf(r->err, r->errlen, "%s:%d: %s", r->path, r->lineno, msg);
    else
        snprintf(r->err, r->errlen, "%s: %s", r->path, msg);
    return PLAN_ERR_INPUT;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    char *e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n')) e--;
    *e = '\0';
    return s;
}

/* Split a CSV line in place into at most MAX_FIELDS fields (quoted fields
 * unquoted, "" -> "). Returns the count, or -1 with the error set. */
static int split(reader *r, char *line, char **f)
{
    int n = 0;
    char *p = line;
    for (;;) {
        while (*p == ' ' || *p == '\t') p++;
        if (n == MAX_FIELDS) {
            bad(r, "more than %d fields", MAX_FIELDS);
            return -1;
        }
        if (*p == '"') {
            char *w = ++p;
            f[n++] = w;
            for (;;) {
                if (!*p || *p == '\n' || *p == '\r') {
                    bad(r, "field %d: a quoted field is not closed (a quoted field must end on its line)", n);
                    return -1;
                }
                if (*p == '"') {
                    if (p[1] == '"') {
                        *w++ = '"';
                        p += 2;
                        continue;
                    }
                    p++;
                    break;
                }
                *w++ = *p++;
            }
            *w = '\0';
            while (*p == ' ' || *p == '\t') p++;
            if (*p == ',') {
                p++;
                continue;
            }
            if (*p && *p != '\n' && *p != '\r') {
                bad(r, "field %d: text after the closing quote", n);
                return -1;
            }
            return n;
        }
        char *start = p;
        while (*p && *p != ',' && *p != '\n') {
            if (*p == '"') {
                bad(r, "field %d: a quote inside an unquoted field (quote the whole field: \"...\", "
                       "with \"\" for a quote)", n + 1);
                return -1;
            }
            p++;
        }
        int last = *p != ',';
        *p = '\0';
        f[n++] = trim(start);
        if (last)
            return n;
        p++;
    }
}

static int parse_num(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && !*end && !(errno == ERANGE && fabs(*v) > 1.0) && isfinite(*v);
}

plan_result plan_read_moves(const char *path, const plan_spec *base, plan_move **moves, int *nmoves, char *err,
                            size_t errlen)
{
    *moves = NULL;
    *nmoves = 0;
    reader r = {path, 0, err, errlen};
    FILE *f = fopen(path, "r");
    if (!f) return bad(&r, "cannot open: %s", strerror(errno));
    rtg_input_note(path);
    char dir[1024] = ".";
    const char *sl = strrchr(path, '/');
    if (sl) snprintf(dir, sizeof dir, "%.*s", (int)(sl - path), path);
    char line[4096];
    int col[NCOL], nheader = 0, have_header = 0, cap = 0, n = 0;
    plan_move *mv = NULL;
    plan_result rc = PLAN_OK;
    for (int k = 0; k < NCOL; k++) col[k] = -1;
    for (;;) {
        int lr = rtg_read_line(f, line, sizeof line, &r.lineno);
        if (lr == RTG_LINE_EOF) break;
        if (lr == RTG_LINE_LONG) { rc = bad(&r, "line longer than %zu characters", sizeof line - 2); goto out; }
        if (lr == RTG_LINE_NUL) { rc = bad(&r, "NUL byte in the line (not a text file?)"); goto out; }
        if (lr == RTG_LINE_ERROR) { r.lineno = 0; rc = bad(&r, "read error"); goto out; }
        char *q = trim(line);
        if (!*q || *q == '#') continue;
        char *fl[MAX_FIELDS];
        int nf = split(&r, q, fl);
        if (nf < 0) { rc = PLAN_ERR_INPUT; goto out; }
        if (!have_header) {
            for (int i = 0; i < nf; i++) {
                int k;
                for (k = 0; k < NCOL; k++)
                    if (!strcmp(fl[i], col_names[k])) break;
                if (k == NCOL) {
                    rc = bad(&r,
                             "unknown column '%s' (known: name, d0, start, target, cable_start, cable_end, gantry_d0, "
                             "target_y, theta_v_end_deg, stacks)",
                             fl[i]);
                    goto out;
                }
                if (col[k] >= 0) { rc = bad(&r, "column '%s' given twice", fl[i]); goto out; }
                col[k] = i;
            }
            if (col[COL_NAME] < 0) { rc = bad(&r, "the header needs a 'name' column"); goto out; }
            if (col[COL_D0] >= 0 && col[COL_START] >= 0) { rc = bad(&r, "give d0 or start, not both"); goto out; }
            nheader = nf;
            have_header = 1;
            continue;
        }
        if (nf != nheader) {
            rc = bad(&r, "%d fields where the header has %d%s", nf, nheader,
                     nf > nheader ? " (a decimal comma? numbers take a point, e.g. 1.5; a text with a comma "
                                    "takes quotes)" : "");
            goto out;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 32;
            plan_move *nm = rtg_realloc(mv, (size_t)cap * sizeof *nm);
            if (!nm) { snprintf(err, errlen, "out of memory"); rc = PLAN_ERR_NOMEM; goto out; }
            mv = nm;
        }
        plan_move *m = &mv[n];
        memset(m, 0, sizeof *m);
        m->lineno = r.lineno;
        m->spec = *base;
        const char *cell[NCOL];
        for (int k = 0; k < NCOL; k++) cell[k] = col[k] >= 0 ? fl[col[k]] : "";
        if (!*cell[COL_NAME]) { rc = bad(&r, "empty name"); goto out; }
        if (strlen(cell[COL_NAME]) >= sizeof m->name) {
            rc = bad(&r, "name: longer than %zu characters", sizeof m->name - 1);
            goto out;
        }
        snprintf(m->name, sizeof m->name, "%s", cell[COL_NAME]);
        /* the base move */
        plan_spec *s = &m->spec;
        double x_v = s->x0[CRANE_X_V], th0 = s->x0[CRANE_THETA_V];
        double target = s->target, d0 = s->x0[CRANE_X_T] * cos(th0) + x_v - s->target, cs = s->x0[CRANE_L], ce = s->l1;
        double start = NAN;
        /* 3D (issue 17): the base's gantry travel, Y target and end yaw */
        double gd0 = x_v - plan_end_of(s, CRANE_X_V), ty = s->target_y, th1 = plan_end_of(s, CRANE_THETA_V) * 180.0 / M_PI;
        double *dst[NCOL] = {NULL, &d0, &start, &target, &cs, &ce, &gd0, &ty, &th1, NULL};
        for (int k = COL_D0; k <= COL_TH1; k++)
            if (*cell[k] && !parse_num(cell[k], dst[k])) {
                rc = bad(&r, "%s: expected a number, got '%s'%s", col_names[k], cell[k],
                         strchr(cell[k], ',') ? " (a decimal comma? numbers take a point)" : "");
                goto out;
            }
        for (int k = COL_CS; k <= COL_CE; k++)
            if (*cell[k] && !(*dst[k] > 0.0)) {
                rc = bad(&r, "%s: a cable length must be positive, got %s m", col_names[k], cell[k]);
                goto out;
            }
        if (isfinite(start)) d0 = start - target;
        if (*cell[COL_TH1] && !(fabs(th1) < 45.0)) {
            rc = bad(&r, "theta_v_end_deg: must be within (-45, 45) deg, got %s", cell[COL_TH1]);
            goto out;
        }
        if (*cell[COL_GD0] || *cell[COL_TY] || *cell[COL_TH1] || plan_is_3d(s) || th0 != 0.0)
            plan_spec_set_move3d(s, target, ty, d0, gd0, *cell[COL_TH1] ? th1 * M_PI / 180.0 : plan_end_of(s, CRANE_THETA_V),
                                 cs, ce);
        else
            plan_spec_set_move(s, target, d0, cs, ce);
        if (*cell[COL_STACKS]) {
            char e2[1024];
            s->nstack = 0;
            size_t len = strlen(cell[COL_STACKS]);
            plan_result pr;
            if (len > 4 && !strcmp(cell[COL_STACKS] + len - 4, ".csv")) {
                char sp[2048];
                if (cell[COL_STACKS][0] == '/') snprintf(sp, sizeof sp, "%s", cell[COL_STACKS]);
                else snprintf(sp, sizeof sp, "%s/%s", dir, cell[COL_STACKS]);
                pr = plan_read_stack_file(sp, s, e2, sizeof e2);
            } else {
                pr = plan_parse_stacks(cell[COL_STACKS], s, e2, sizeof e2);
            }
            if (pr != PLAN_OK) { rc = bad(&r, "stacks: %s", e2); goto out; }
        }
        n++;
    }
    r.lineno = 0;
    if (!have_header) rc = bad(&r, "no header row");
    else if (n == 0) rc = bad(&r, "no moves");
out:
    fclose(f);
    if (rc != PLAN_OK) {
        rtg_free(mv);
        return rc;
    }
    *moves = mv;
    *nmoves = n;
    return PLAN_OK;
}
