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
 * The moves are planned in parallel by N worker processes (default: all
 * cores; util's rtg_process_for: Ipopt's MUMPS is not thread safe, so
 * threads would serialise on its lock), in an order that puts similar moves
 * next to each other (stacks, target, start, cables); each worker
 * warm-starts a move from the nearest move it has already solved (within
 * WARM_DIST, same stacks), and the planner falls back to a cold start when
 * that fails. On a terminal, stderr shows one progress line with the rate
 * and an ETA; otherwise a line per finished move. The summary CSV (standard
 * output without --out) has one row per move in input order:
 *   name,status,T,T_rigid,residual_sway_m,misalignment_m,iterations,solve_s,message
 * A failed move is reported in its row and does not stop the batch; the exit
 * status is then 1. Bad input (the moves file, the case) is exit 2. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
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
    int n;
    /* parent: progress */
    int done, failed, tty;
    double t0, last_print;
    /* worker process: the plans it has solved (warm starts) */
    plan **hist;
    int *hist_row;
    int nhist, next_hist;
} batch;

/* what a worker sends back per move */
typedef struct move_result {
    plan_result r;
    double T, T_rigid, sway, mis, solve_s;
    int iters;
    char msg[1024];
} move_result;

#define WARM_HIST 32     /* solved plans a worker keeps for warm starts */
#define WARM_DIST 3.0    /* m: the largest move distance warm-started from */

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

/* distance between two moves (m): start, target and cable lengths; moves
 * over different stacks are never neighbours */
static double move_dist(const plan_spec *a, const plan_spec *b)
{
    if (a->nstack != b->nstack || memcmp(a->stacks, b->stacks, sizeof(plan_stack) * (size_t)a->nstack))
        return INFINITY;
    return fabs(a->x0[CRANE_X_T] - b->x0[CRANE_X_T]) + fabs(a->x_T1 - b->x_T1) + fabs(a->x0[CRANE_L] - b->x0[CRANE_L]) +
           fabs(a->l1 - b->l1);
}

/* in a worker: plan move i, warm-started from its nearest solved move */
static size_t plan_move(void *user, int i, int worker, void *out, size_t cap)
{
    (void)worker;
    batch *b = user;
    move_row *m = &b->rows[i];
    move_result *res = out;
    if (cap < sizeof *res)
        return 0;
    memset(res, 0, sizeof *res);
    if (!b->hist) {
        b->hist = rtg_calloc(WARM_HIST, sizeof *b->hist);
        b->hist_row = rtg_calloc(WARM_HIST, sizeof *b->hist_row);
    }
    plan *p = plan_create(&m->spec);
    if (!p) {
        res->r = PLAN_ERR_NOMEM;
        snprintf(res->msg, sizeof res->msg, "out of memory");
        return sizeof *res;
    }
    res->r = plan_status(p);
    if (res->r == PLAN_OPTIMAL) {
        int best = -1;
        double bd = WARM_DIST;
        for (int h = 0; h < b->nhist && b->hist; h++) {
            double d = move_dist(&m->spec, plan_get_spec(b->hist[h]));
            if (d <= bd) {
                bd = d;
                best = h;
            }
        }
        if (best >= 0)
            plan_set_guess(p, b->hist[best]);
        res->r = plan_solve(p);
    }
    res->T = plan_get_T(p);
    res->T_rigid = plan_get_T_rigid(p);
    res->sway = plan_get_residual_sway(p);
    res->mis = plan_get_misalignment(p);
    res->iters = plan_get_iterations(p);
    res->solve_s = plan_get_solve_seconds(p);
    snprintf(res->msg, sizeof res->msg, "%s", res->r == PLAN_OPTIMAL ? "" : plan_error(p));
    if (res->r == PLAN_OPTIMAL && b->hist && b->hist_row) {
        /* keep it (ring of WARM_HIST) */
        int h = b->nhist < WARM_HIST ? b->nhist++ : b->next_hist;
        if (h == b->next_hist && b->nhist == WARM_HIST && b->hist[h])
            plan_free(b->hist[h]);
        b->hist[h] = p;
        b->hist_row[h] = i;
        b->next_hist = (h + 1) % WARM_HIST;
    } else {
        plan_free(p);
    }
    return sizeof *res;
}

static void fmt_dur(char *buf, size_t n, double s)
{
    if (!(s >= 0) || s > 1e7)
        snprintf(buf, n, "?");
    else if (s >= 3600)
        snprintf(buf, n, "%dh%02dm", (int)(s / 3600), (int)(fmod(s, 3600) / 60));
    else if (s >= 60)
        snprintf(buf, n, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
    else
        snprintf(buf, n, "%.0fs", s);
}

/* in the parent: store a move's result, report progress */
static void move_done(void *user, int i, const void *resv, size_t len)
{
    batch *b = user;
    move_row *m = &b->rows[i];
    const move_result *res = resv;
    if (!res || len != sizeof *res) {
        m->r = PLAN_ERR_SOLVER;
        m->T = m->T_rigid = m->sway = m->mis = m->solve_s = NAN;
        snprintf(m->msg, sizeof m->msg, "%s", len == (size_t)-1 ? "the worker process planning this move died"
                                                                : "out of memory in the worker process");
    } else {
        m->r = res->r;
        m->T = res->T;
        m->T_rigid = res->T_rigid;
        m->sway = res->sway;
        m->mis = res->mis;
        m->iters = res->iters;
        m->solve_s = res->solve_s;
        snprintf(m->msg, sizeof m->msg, "%s", res->msg);
    }
    b->done++;
    if (m->r != PLAN_OPTIMAL)
        b->failed++;
    double now = rtg_now_s(), el = now - b->t0;
    if (b->tty) {
        if (now - b->last_print < 0.2 && b->done < b->n)
            return;
        b->last_print = now;
        char e1[32], e2[32];
        double rate = el > 0 ? b->done / el : 0;
        fmt_dur(e1, sizeof e1, el);
        fmt_dur(e2, sizeof e2, rate > 0 ? (b->n - b->done) / rate : -1);
        fprintf(stderr, "\rbatch: %d/%d moves, %d failed, %.1f moves/s, %s elapsed, ETA %s   ", b->done, b->n,
                b->failed, rate, e1, e2);
        if (b->done == b->n)
            fputc('\n', stderr);
    } else if (m->r == PLAN_OPTIMAL) {
        fprintf(stderr, "batch: [%d/%d] %s: optimal, T = %.3f s (T_rigid %.3f s), %.2f s\n", b->done, b->n, m->name,
                m->T, m->T_rigid, m->solve_s);
    } else {
        fprintf(stderr, "batch: [%d/%d] %s: FAILED (%s): %s\n", b->done, b->n, m->name, plan_result_to_string(m->r),
                m->msg);
    }
    fflush(stderr);
}

/* the order the moves are handed out: similar moves next to each other */
static const move_row *sort_rows;
static double stack_key(const plan_spec *s)
{
    double k = s->nstack * 1e6;
    for (int j = 0; j < s->nstack; j++)
        k += s->stacks[j].x_from * 7 + s->stacks[j].x_to * 3 + s->stacks[j].height;
    return k;
}
static int cmp_rows(const void *pa, const void *pb)
{
    const plan_spec *a = &sort_rows[*(const int *)pa].spec, *b = &sort_rows[*(const int *)pb].spec;
    double ka[5] = {stack_key(a), a->x_T1, a->x0[CRANE_X_T], a->x0[CRANE_L], a->l1};
    double kb[5] = {stack_key(b), b->x_T1, b->x0[CRANE_X_T], b->x0[CRANE_L], b->l1};
    for (int k = 0; k < 5; k++)
        if (ka[k] != kb[k])
            return ka[k] < kb[k] ? -1 : 1;
    return 0;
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
    int *order = rtg_malloc(sizeof(int) * (size_t)b.n);
    if (!order) {
        rtg_free(b.rows);
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }
    for (int i = 0; i < b.n; i++) order[i] = i;
    sort_rows = b.rows;
    qsort(order, (size_t)b.n, sizeof *order, cmp_rows);
    b.tty = isatty(2);
    b.t0 = rtg_now_s();
    int ran = rtg_process_for(b.n, order, jobs, sizeof(move_result), plan_move, move_done, &b);
    rtg_free(order);
    /* the in-process path (-j 1) kept its warm-start plans here */
    for (int h = 0; h < b.nhist && b.hist; h++) plan_free(b.hist[h]);
    rtg_free(b.hist);
    rtg_free(b.hist_row);
    b.hist = NULL;
    if (ran < 0) {
        rtg_free(b.rows);
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }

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
