/* rtg batch MOVES.csv [CASE] [--set KEY=VALUE]... [-j N] [--out summary.csv]
 *
 * MOVES.csv: the moves, one a row (planner/plan_moves.h reads it).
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
#include "plan_moves.h"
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

/* read the moves file (planner/plan_moves.c); returns 0 or an exit status
 * with the message printed */
static int read_moves(const char *path, const plan_spec *base, batch *b)
{
    char err[1024];
    plan_move *mv = NULL;
    int n = 0;
    plan_result r = plan_read_moves(path, base, &mv, &n, err, sizeof err);
    if (r != PLAN_OK) return rtg_fail(r == PLAN_ERR_NOMEM ? RTG_EXIT_FAIL : RTG_EXIT_USAGE, "%s", err);
    b->rows = rtg_calloc((size_t)n, sizeof *b->rows);
    if (!b->rows) {
        rtg_free(mv);
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }
    for (int i = 0; i < n; i++) {
        snprintf(b->rows[i].name, sizeof b->rows[i].name, "%s", mv[i].name);
        b->rows[i].spec = mv[i].spec;
        b->rows[i].lineno = mv[i].lineno;
    }
    b->n = n;
    rtg_free(mv);
    return 0;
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
    if (!bad && base.print_level > 0 && (!out_path || !strcmp(out_path, "-"))) {
        crane_case_fail(c, "plan", "print_level",
                        "%d would mix Ipopt's log (printed on standard output) into the summary CSV going there: "
                        "give --out FILE or print_level = 0", base.print_level);
        bad = rtg_case_failed(c);
    }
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
    /* the summary's file (its temporary) before any move is planned: a bad
     * path costs nothing */
    rtg_out o = {0};
    if (rtg_out_open(&o, out_path ? out_path : "-", err, sizeof err)) {
        rtg_free(b.rows);
        return rtg_fail(RTG_EXIT_USAGE, "batch: --out %s", err);
    }
    if (jobs <= 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN);
        jobs = nc > 0 ? (int)nc : 1;
    }
    if (jobs > b.n) jobs = b.n;
    pthread_mutex_init(&b.mu, NULL);
    pthread_t *th = rtg_calloc((size_t)jobs, sizeof *th);
    if (!th) {
        rtg_out_abort(&o);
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

    /* out of memory is no result of a move: the summary would be a list
     * of the machine's trouble, so none is written (the previous one stays) */
    for (int i = 0; i < b.n; i++)
        if (b.rows[i].r == PLAN_ERR_NOMEM) {
            rtg_out_abort(&o);
            int code = rtg_fail(RTG_EXIT_FAIL, "batch: out of memory planning move %s: no summary written%s",
                                b.rows[i].name, out_path ? " (the previous file, if any, is kept)" : "");
            rtg_free(b.rows);
            return code;
        }
    FILE *f = o.f;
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
    if (rtg_out_commit(&o, err, sizeof err)) return rtg_fail(RTG_EXIT_FAIL, "batch: --out %s", err);
    if (failed) return rtg_fail(RTG_EXIT_FAIL, "batch: %d of %d moves failed (see their rows)", failed, b.n);
    return RTG_EXIT_OK;
}
