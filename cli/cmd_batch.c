/* rtg batch MOVES.csv [CASE] [--set KEY=VALUE]... [-j N] [--out summary.csv]
 *
 * MOVES.csv: a header row naming the columns, one move a row. Columns (any
 * order; all but name optional, an empty cell or a missing column takes the
 * case's value):
 *   name          the move's name (required)
 *   d0            trolley start: global X = target + d0, m
 *   start         trolley start, global X, m (instead of d0)
 *   target        container centre x_c, global X, m
 *   cable_start   cable_end   m
 *   stacks        stack profile: a file x_from,x_to,height (a name ending in
 *                 .csv, relative to MOVES.csv) or an inline list
 *                 "x_from x_to height; ..."; replaces the case's stacks
 * The moves are planned in parallel by N threads (default: all cores), each
 * with its own planner (own integrator and Ipopt problem). A line per
 * finished move goes to stderr; the summary CSV (standard output without
 * --out) has one row per move in input order:
 *   name,status,T,T_rigid,residual_sway_m,misalignment_m,iterations,solve_s,message
 * A failed move is reported in its row and does not stop the batch; the exit
 * status is then 1. Bad input (the moves file, the case) is exit 2. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"
#include "plan.h"
#include "rtg_cli.h"

typedef struct move_row {
    char name[128];
    plan_spec spec;
    int lineno;
    /* results */
    plan_result r;
    double T, T_rigid, sway, mis, solve_s;
    int iters;
    char msg[1024];
} move_row;

typedef struct batch {
    move_row *rows;
    int n, next, done;
    pthread_mutex_t mu;
} batch;

enum { COL_NAME, COL_D0, COL_START, COL_TARGET, COL_CS, COL_CE, COL_STACKS, NCOL };
static const char *col_names[NCOL] = {"name", "d0", "start", "target", "cable_start", "cable_end", "stacks"};

static char *trim(char *s)
{
    while (isspace((unsigned char)*s)) s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) e--;
    *e = 0;
    if (e - s >= 2 && s[0] == '"' && e[-1] == '"') {
        e[-1] = 0;
        s++;
    }
    return s;
}

/* split a CSV line in place (no embedded commas in quotes); returns count */
static int split(char *line, char **f, int maxf)
{
    int n = 0;
    char *q = line;
    while (n < maxf) {
        f[n++] = q;
        char *c = strchr(q, ',');
        if (!c) break;
        *c = 0;
        q = c + 1;
    }
    for (int i = 0; i < n; i++) f[i] = trim(f[i]);
    return n;
}

static int parse_num(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && !*end && !errno && isfinite(*v);
}

static void *worker(void *arg)
{
    batch *b = arg;
    for (;;) {
        pthread_mutex_lock(&b->mu);
        int i = b->next < b->n ? b->next++ : -1;
        pthread_mutex_unlock(&b->mu);
        if (i < 0) break;
        move_row *m = &b->rows[i];
        plan *p = plan_create(&m->spec);
        if (!p) {
            m->r = PLAN_ERR_NOMEM;
            snprintf(m->msg, sizeof m->msg, "out of memory");
        } else {
            m->r = plan_status(p);
            if (m->r == PLAN_OPTIMAL) m->r = plan_solve(p);
            m->T = plan_get_T(p);
            m->T_rigid = plan_get_T_rigid(p);
            m->sway = plan_get_residual_sway(p);
            m->mis = plan_get_misalignment(p);
            m->iters = plan_get_iterations(p);
            m->solve_s = plan_get_solve_seconds(p);
            snprintf(m->msg, sizeof m->msg, "%s", m->r == PLAN_OPTIMAL ? "" : plan_error(p));
            plan_free(p);
        }
        pthread_mutex_lock(&b->mu);
        b->done++;
        if (m->r == PLAN_OPTIMAL)
            fprintf(stderr, "batch: [%d/%d] %s: optimal, T = %.3f s (T_rigid %.3f s), %.2f s\n", b->done, b->n,
                    m->name, m->T, m->T_rigid, m->solve_s);
        else
            fprintf(stderr, "batch: [%d/%d] %s: FAILED (%s): %s\n", b->done, b->n, m->name,
                    plan_result_to_string(m->r), m->msg);
        fflush(stderr);
        pthread_mutex_unlock(&b->mu);
    }
    return NULL;
}

static void csv_text(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s == '\n' ? ' ' : *s, f);
    }
    fputc('"', f);
}

static void csv_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, ",%.10g", v);
    else fputs(",", f);
}

/* read the moves file; returns 0 or an exit status with the message printed */
static int read_moves(const char *path, const plan_spec *base, batch *b)
{
    FILE *f = fopen(path, "r");
    if (!f) return rtg_fail(RTG_EXIT_USAGE, "%s: cannot open: %s", path, strerror(errno));
    char dir[1024] = ".";
    const char *sl = strrchr(path, '/');
    if (sl) snprintf(dir, sizeof dir, "%.*s", (int)(sl - path), path);
    char line[4096];
    int col[NCOL], lineno = 0, have_header = 0, cap = 0, rc = 0;
    for (int k = 0; k < NCOL; k++) col[k] = -1;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *q = trim(line);
        if (!*q || *q == '#') continue;
        char *fl[64];
        int nf = split(q, fl, 64);
        if (!have_header) {
            for (int i = 0; i < nf; i++) {
                int k;
                for (k = 0; k < NCOL; k++)
                    if (!strcmp(fl[i], col_names[k])) break;
                if (k == NCOL) {
                    rc = rtg_fail(RTG_EXIT_USAGE, "%s:%d: unknown column '%s' (known: name, d0, start, target, "
                                                  "cable_start, cable_end, stacks)", path, lineno, fl[i]);
                    goto out;
                }
                if (col[k] >= 0) {
                    rc = rtg_fail(RTG_EXIT_USAGE, "%s:%d: column '%s' given twice", path, lineno, fl[i]);
                    goto out;
                }
                col[k] = i;
            }
            if (col[COL_NAME] < 0) {
                rc = rtg_fail(RTG_EXIT_USAGE, "%s:%d: the header needs a 'name' column", path, lineno);
                goto out;
            }
            if (col[COL_D0] >= 0 && col[COL_START] >= 0) {
                rc = rtg_fail(RTG_EXIT_USAGE, "%s:%d: give d0 or start, not both", path, lineno);
                goto out;
            }
            have_header = 1;
            continue;
        }
        if (b->n == cap) {
            cap = cap ? 2 * cap : 32;
            move_row *nr = rtg_realloc(b->rows, (size_t)cap * sizeof *nr);
            if (!nr) {
                rc = rtg_fail(RTG_EXIT_FAIL, "out of memory");
                goto out;
            }
            b->rows = nr;
        }
        move_row *m = &b->rows[b->n];
        memset(m, 0, sizeof *m);
        m->lineno = lineno;
        m->spec = *base;
        const char *cell[NCOL];
        for (int k = 0; k < NCOL; k++) cell[k] = (col[k] >= 0 && col[k] < nf) ? fl[col[k]] : "";
        if (!*cell[COL_NAME]) {
            rc = rtg_fail(RTG_EXIT_USAGE, "%s:%d: empty name", path, lineno);
            goto out;
        }
        snprintf(m->name, sizeof m->name, "%s", cell[COL_NAME]);
        /* the base move */
        plan_spec *s = &m->spec;
        double x_v = s->x0[CRANE_X_V];
        double target = s->target, d0 = s->x0[CRANE_X_T] + x_v - s->target, cs = s->x0[CRANE_L], ce = s->l1;
        double *dst[NCOL] = {NULL, &d0, NULL, &target, &cs, &ce, NULL};
        double start = NAN;
        dst[COL_START] = &start;
        for (int k = COL_D0; k <= COL_CE; k++)
            if (*cell[k] && !parse_num(cell[k], dst[k])) {
                rc = rtg_fail(RTG_EXIT_USAGE, "%s:%d: %s: expected a number, got '%s'", path, lineno, col_names[k],
                              cell[k]);
                goto out;
            }
        for (int k = COL_CS; k <= COL_CE; k++)
            if (*cell[k] && !(*dst[k] > 0.0)) {
                rc = rtg_fail(RTG_EXIT_USAGE, "%s:%d: %s: a cable length must be positive, got %s m", path, lineno,
                              col_names[k], cell[k]);
                goto out;
            }
        if (isfinite(start)) d0 = start - target;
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
            if (pr != PLAN_OPTIMAL) {
                rc = rtg_fail(RTG_EXIT_USAGE, "%s:%d: stacks: %s", path, lineno, e2);
                goto out;
            }
        }
        b->n++;
    }
    if (!have_header) rc = rtg_fail(RTG_EXIT_USAGE, "%s: no header row", path);
    else if (b->n == 0) rc = rtg_fail(RTG_EXIT_USAGE, "%s: no moves", path);
out:
    fclose(f);
    return rc;
}

int cmd_batch(int argc, char **argv)
{
    const char *out_path = NULL, *jobs_s = NULL;
    int jobs = 0;
    const rtg_opt opts[] = {{"--out", NULL, &out_path, NULL}, {"--jobs", "-j", &jobs_s, NULL}, {NULL, NULL, NULL, NULL}};
    rtg_args a;
    int rc0 = rtg_parse_args("batch", argc, argv, opts, 2, &a);
    if (rc0) return rc0;
    if (jobs_s && rtg_parse_jobs("batch", jobs_s, &jobs)) {
        rtg_args_free(&a);
        return RTG_EXIT_USAGE;
    }
    if (a.npos < 1) {
        rtg_args_free(&a);
        return rtg_fail(RTG_EXIT_USAGE, "batch: missing MOVES.csv (usage: %s)", rtg_usage("batch"));
    }
    const char *moves_path = a.pos[0], *case_path = a.npos > 1 ? a.pos[1] : NULL;
    crane_case *c = crane_case_load(case_path, a.nset, a.sets);
    rtg_args_free(&a);
    if (!c) return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    plan_spec base;
    char err[1024] = "";
    if (crane_case_status(c) == CRANE_OK && plan_spec_from_case(c, &base, err, sizeof err) == PLAN_OK)
        crane_case_check_unused(c);
    int bad = rtg_case_failed(c);
    if (bad) {
        crane_case_free(c);
        return bad;
    }
    crane_case_free(c);

    batch b;
    memset(&b, 0, sizeof b);
    int rc = read_moves(moves_path, &base, &b);
    if (rc) {
        rtg_free(b.rows);
        return rc;
    }
    if (jobs <= 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN);
        jobs = nc > 0 ? (int)nc : 1;
    }
    if (jobs > b.n) jobs = b.n;
    pthread_mutex_init(&b.mu, NULL);
    pthread_t *th = rtg_calloc((size_t)jobs, sizeof *th);
    if (!th) {
        rtg_free(b.rows);
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }
    int started = 0;
    for (int t = 0; t < jobs; t++) {
        /* 8 MB stacks: CVODES and Ipopt (MUMPS) use the stack freely */
        pthread_attr_t at;
        pthread_attr_init(&at);
        pthread_attr_setstacksize(&at, 8u << 20);
        if (pthread_create(&th[t], &at, worker, &b) == 0) started++;
        pthread_attr_destroy(&at);
    }
    if (!started) worker(&b);
    for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
    rtg_free(th);
    pthread_mutex_destroy(&b.mu);

    rtg_out o = {0};
    FILE *f = stdout;
    if (out_path) {
        if (rtg_out_open(&o, out_path, err, sizeof err)) {
            rtg_free(b.rows);
            return rtg_fail(RTG_EXIT_USAGE, "%s", err);
        }
        f = o.f;
    }
    fprintf(f, "name,status,T,T_rigid,residual_sway_m,misalignment_m,iterations,solve_s,message\n");
    int failed = 0;
    for (int i = 0; i < b.n; i++) {
        move_row *m = &b.rows[i];
        csv_text(f, m->name);
        fprintf(f, ",%s", m->r == PLAN_OPTIMAL ? "optimal" : plan_result_to_string(m->r));
        csv_num(f, m->T);
        csv_num(f, m->T_rigid);
        csv_num(f, m->sway);
        csv_num(f, m->mis);
        fprintf(f, ",%d", m->iters);
        csv_num(f, m->solve_s);
        fputc(',', f);
        csv_text(f, m->msg);
        fputc('\n', f);
        if (m->r != PLAN_OPTIMAL) failed++;
    }
    rtg_free(b.rows);
    if (out_path && rtg_out_commit(&o, err, sizeof err)) return rtg_fail(RTG_EXIT_FAIL, "%s", err);
    if (failed) return rtg_fail(RTG_EXIT_FAIL, "batch: %d of %d moves failed (see their rows)", failed, b.n);
    return RTG_EXIT_OK;
}
