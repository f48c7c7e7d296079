/* rtg batch MOVES.csv [CASE] [--set KEY=VALUE]... [-j N] [--cold] [--out summary.csv]
 *
 * MOVES.csv: the moves, one a row (planner/plan_moves.h reads it: a header
 * naming the columns, RFC 4180 quoting, every row as many fields).
 * The moves are planned in parallel by N worker processes (default: all
 * cores; util's rtg_process_for: Ipopt's MUMPS is not thread safe, so
 * threads would serialise on its lock).
 *
 * Warm starts that do not depend on the schedule (issue 13: every move's
 * status and T the same whatever -j and the order of the rows): the moves
 * are sorted by their content alone (stacks, gantry end, target, start,
 * cables, then the whole spec), identical moves are planned once, and the
 * distinct moves over the same stacks are linked into chains of neighbours
 * (make_chains: greedy nearest neighbours within WARM_DIST, at most
 * chain_max(n) moves, a length that depends only on the number of rows). A
 * chain is one task: a worker plans its moves in order, each warm-started
 * from the nearest move of the chain already solved (within WARM_DIST), the
 * first one cold; a warm solve is capped (GUARD_ITERS, plan_chain) and past
 * the cap the move is planned from its own cold start. A move's plan is
 * then a function of the moves file's content, the same bits at any -j, in
 * any row order and under mpirun. Chains over stacks (the slow moves) are
 * handed out first; [plan] stack_warm = 0: the moves over stacks each from
 * its own cold start (still chained). --cold: every move from its own cold start (one move a
 * chain), the reference the warm starts are checked against
 * (tests/batch_cold.sh).
 *
 * On a terminal, stderr shows one progress line with the rate and an ETA;
 * otherwise a line per finished move. The summary CSV (standard output
 * without --out) has one row per move in input order:
 *   name,status,T,T_rigid,residual_sway_m,misalignment_m,residual_skew_deg,iterations,solve_s,message
 * A failed move is reported in its row and does not stop the batch; the exit
 * status is then 1. Bad input (the moves file, the case) is exit 2.
 * Built with RTG_MPI and started by mpirun -n N: rank 0 hands the chains out
 * to ranks 1..N-1 (one at a time, in the same order) and writes the summary;
 * -j is then not used (util/mpi.c). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"
#include "plan.h"
#include "plan_moves.h"
#include "rtg_cli.h"

/* One move. Its spec is the base spec with the row's move (start, target,
 * cables, stacks) kept compactly, so that the batch's memory grows by a few
 * hundred bytes a move, not by a spec (1.6 kB) and a message buffer (1 kB):
 * full is a copy of the whole spec only for a row that differs from the base
 * elsewhere (none does today: planner/plan_moves.c sets only these). */
typedef struct move_row {
    char name[128];
    int lineno;
    double x_T0, l0, x_T1, l1, target;
    int nstack;
    plan_stack *stacks;   /* nstack of them (rtg_malloc), NULL when none */
    plan_spec *full;      /* NULL: base + the fields above */
    /* results */
    plan_result r;
    double T, T_rigid, sway, mis, skew, solve_s;
    int iters;
    char *msg;            /* NULL: no message (rtg_malloc) */
    int next_dup;         /* the next row identical to this one (planned once), -1: none */
} move_row;

typedef struct batch {
    move_row *rows;
    int n;
    plan_spec base;
    /* parent: progress */
    int done, failed, tty, jobs;
    double t0, last_print;
    /* the ETA: per class (0 plain, 1 over stacks: handed out first and
     * ~50 times slower) the rows left, the rows done and their solve time
     * (jobs: the workers) */
    int left[2], ndone[2];
    double spent[2];
    /* the chains: chain c plans the rows order[chain[c]] .. order[chain[c + 1] - 1]
     * (order: the sorted distinct moves) */
    int *order, *chain, nchain;
    int cold;             /* --cold: every move from its own cold start (no warm starts) */
} batch;

/* the spec of row m */
static void row_spec(const batch *b, const move_row *m, plan_spec *s)
{
    if (m->full) {
        *s = *m->full;
        return;
    }
    *s = b->base;
    s->x0[CRANE_X_T] = m->x_T0;
    s->x0[CRANE_L] = m->l0;
    s->x_T1 = m->x_T1;
    s->l1 = m->l1;
    s->target = m->target;
    s->nstack = m->nstack;
    if (m->nstack)
        memcpy(s->stacks, m->stacks, sizeof(plan_stack) * (size_t)m->nstack);
}

/* the stacks of row m */
static const plan_stack *row_stacks(const move_row *m, int *n)
{
    if (m->full) {
        *n = m->full->nstack;
        return m->full->stacks;
    }
    *n = m->nstack;
    return m->stacks;
}

static void free_rows(batch *b)
{
    for (int i = 0; b->rows && i < b->n; i++) {
        rtg_free(b->rows[i].stacks);
        rtg_free(b->rows[i].full);
        rtg_free(b->rows[i].msg);
    }
    rtg_free(b->rows);
    b->rows = NULL;
}

/* what a worker sends back per move */
typedef struct move_result {
    plan_result r;
    double T, T_rigid, sway, mis, skew, solve_s;
    int iters;
    char msg[1024];
} move_result;

#define WARM_DIST 3.0    /* m: the largest move distance warm-started from */
#define CHAIN_MAX 64     /* moves in a chain at most */

/* the longest chain for a batch of n rows: short chains for small batches
 * (enough of them to keep every core busy), CHAIN_MAX for large ones; a
 * function of n only, never of -j */
static int chain_max(int n)
{
    int k = n / 16;
    return k < 2 ? 2 : k > CHAIN_MAX ? CHAIN_MAX : k;
}

/* distance between two moves (m): start, target and cable lengths, and
 * (3D moves, issue 17) the gantry's start and end in X and Y and its yaw
 * (as the displacement it makes at the end of the beam: the trolley's
 * half range times the angle); moves over different stacks are never
 * neighbours */
static double move_dist(const plan_spec *a, const plan_spec *b)
{
    if (a->nstack != b->nstack || memcmp(a->stacks, b->stacks, sizeof(plan_stack) * (size_t)a->nstack))
        return INFINITY;
    double d = fabs(a->x0[CRANE_X_T] - b->x0[CRANE_X_T]) + fabs(a->x_T1 - b->x_T1) + fabs(a->x0[CRANE_L] - b->x0[CRANE_L]) +
               fabs(a->l1 - b->l1);
    double lever = 0.5 * (a->limits.trolley_max - a->limits.trolley_min);
    for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++) {
        double w = q == CRANE_THETA_V ? lever : 1.0;
        d += w * (fabs(a->x0[q] - b->x0[q]) + fabs(plan_end_of(a, q) - plan_end_of(b, q)));
    }
    return d;
}

/* The guard of a warm start: it may end at another, worse, local point
 * after many iterations (y00028 of the 1000-move yard: 91 iterations, 0.12 %
 * above its cold T), and a warm start that stalls costs more than a cold
 * one. So a warm-started solve of a plain move gets at most as many
 * iterations as the fewest a cold solve of the chain took so far (at least
 * GUARD_ITERS; a cold solve always comes first) and no retries;
 * past that the move is planned from its own cold start (with its retries),
 * and its iterations and solve time are then both solves'. GUARD_ITERS was
 * 20: every plain move of the 10 000-move yard that took 40 iterations or
 * more (181 of them, 24 900 iterations) was such a warm solve stopped at
 * its cap and then its cold plan (the same T), the sway-limited moves'
 * cold plans taking 100-750 iterations (D0 = 5.7 m landing on four tiers,
 * l = 7.14 m); from the neighbour most of them converge in 20-55 (y04142:
 * 516 -> 30, y02670: 765 -> 26). At 60 the 9254 plain moves took 69 287
 * iterations (76 567 at 20; 336 moves 40 more, a warm solve that failed at
 * 60 instead of 20), 5 moves' T moved by more than 1e-5: 3 below their
 * cold plan's (by up to 9.4e-5), y03973 and y06044 above it (4.5e-5,
 * 1.2e-5); the 931 plain moves of the 1000-move yard: 10 843 against
 * 11 579, y00184, y00462 1.0e-5 above their cold T (none before). Uncapped
 * (500), that yard took 13 011 (y00599: 464 iterations, 1.3e-4 above its
 * cold T). Moves over
 * stacks take a few hundred iterations, warm or cold, and far more varied
 * (a cap from the chain's fewest cold iterations cost two of the 69 of the
 * 1000-move yard 61 and 111 iterations more): warm with the planner's own
 * retries, as before. */
#define GUARD_ITERS 60

/* in a worker: plan chain c, each move warm-started from the nearest one
 * of the chain solved before it; out: one move_result per move */
static size_t plan_chain(void *user, int c, int worker, void *out, size_t cap)
{
    (void)worker;
    batch *b = user;
    const int first = b->chain[c], n = b->chain[c + 1] - first;
    move_result *res = out;
    if (cap < sizeof *res * (size_t)n)
        return 0;
    memset(res, 0, sizeof *res * (size_t)n);
    plan *solved[CHAIN_MAX] = {0};
    int cold_iters = -1; /* the fewest iterations a cold solve of the chain took, -1: none yet */
    for (int k = 0; k < n; k++) {
        move_row *m = &b->rows[b->order[first + k]];
        move_result *rk = &res[k];
        plan_spec spec;
        row_spec(b, m, &spec);
        plan *p = plan_create(&spec);
        if (!p) {
            rk->r = PLAN_ERR_NOMEM;
            snprintf(rk->msg, sizeof rk->msg, "out of memory");
            continue;
        }
        rk->r = plan_status(p);
        int extra_iters = 0, warm_st = 0; /* warm_st: warm over stacks (uncapped) */
        double extra_s = 0;
        if (rk->r == PLAN_OPTIMAL) {
            int best = -1;
            double bd = WARM_DIST;
            for (int h = 0; h < k && !b->cold; h++) {
                if (!solved[h])
                    continue;
                double d = move_dist(&spec, plan_get_spec(solved[h]));
                if (d <= bd) {
                    bd = d;
                    best = h;
                }
            }
            if (best >= 0 && spec.nstack > 0 && !spec.stack_warm) {
                /* [plan] stack_warm = 0 (cases/yard/yard.ini): over stacks
                 * every move from its own cold start, its plan then the
                 * same as alone; in the 10 000-move yard on ldl
                 * (stack_linear_solver) the warm chains took 16 % more
                 * iterations than cold starts, and a neighbour's start
                 * led some moves to a far longer local optimum (y01050
                 * +42.6 %; README, "The linear solver over stacks") */
                best = -1;
            } else if (best >= 0 && spec.nstack > 0) {
                /* over stacks (a few hundred iterations, cold or warm, and
                 * far more varied): warm with the planner's own retries */
                warm_st = plan_set_guess(p, solved[best]) == PLAN_OPTIMAL;
                best = -1;
            } else if (best >= 0) {
                /* warm, capped (the guard above) */
                plan_spec sw = spec;
                int cap_it = cold_iters > GUARD_ITERS ? cold_iters : GUARD_ITERS;
                sw.max_iter = cap_it < spec.max_iter ? cap_it : spec.max_iter;
                sw.retries = 0;
                plan *w = plan_create(&sw);
                if (!w) {
                    plan_free(p);
                    rk->r = PLAN_ERR_NOMEM;
                    snprintf(rk->msg, sizeof rk->msg, "out of memory");
                    continue;
                }
                if (plan_status(w) == PLAN_OPTIMAL && plan_set_guess(w, solved[best]) == PLAN_OPTIMAL &&
                    plan_solve(w) == PLAN_OPTIMAL) {
                    plan_free(p);
                    p = w;
                } else {
                    extra_iters = plan_get_iterations(w);
                    extra_s = plan_get_solve_seconds(w);
                    plan_free(w);
                    best = -1;
                }
            }
            if (best < 0) {
                rk->r = plan_solve(p);
                if (!warm_st && rk->r == PLAN_OPTIMAL && (cold_iters < 0 || plan_get_iterations(p) < cold_iters))
                    cold_iters = plan_get_iterations(p);
            }
            if (spec.nstack > 0 && spec.stack_second_mu_max > 0 && !plan_is_3d(&spec)) {
                /* [plan] stack_second_mu_max: a second start of a planar
                 * move over stacks, from its own cold guess with this cap
                 * of the barrier parameter; the lower T is the plan (the
                 * first on a tie, or when the second fails), a function of
                 * the move and its chain alone */
                plan_spec s2 = spec;
                s2.stack_mu_max = spec.stack_second_mu_max;
                plan *q = plan_create(&s2);
                if (q && plan_status(q) == PLAN_OPTIMAL)
                    plan_solve(q);
                if (q && plan_status(q) == PLAN_OPTIMAL &&
                    (plan_status(p) != PLAN_OPTIMAL || plan_get_T(q) < plan_get_T(p))) {
                    plan *t = p;
                    p = q;
                    q = t;
                }
                if (q) { /* the other solve's iterations and time count too */
                    extra_iters += plan_get_iterations(q);
                    extra_s += plan_get_solve_seconds(q);
                }
                plan_free(q);
            }
            rk->r = plan_status(p);
        }
        rk->T = plan_get_T(p);
        rk->T_rigid = plan_get_T_rigid(p);
        rk->sway = plan_get_residual_sway(p);
        rk->mis = plan_get_misalignment(p);
        rk->skew = plan_get_residual_skew(p);
        rk->iters = plan_get_iterations(p) + extra_iters;
        rk->solve_s = plan_get_solve_seconds(p) + extra_s;
        snprintf(rk->msg, sizeof rk->msg, "%s", rk->r == PLAN_OPTIMAL ? "" : plan_error(p));
        if (rk->r == PLAN_OPTIMAL)
            solved[k] = p;
        else
            plan_free(p);
    }
    for (int k = 0; k < n; k++)
        plan_free(solved[k]);
    return sizeof *res * (size_t)n;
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
static void move_done(batch *b, int i, const move_result *res, const char *lost)
{
    move_row *m = &b->rows[i];
    const char *msg;
    if (!res) {
        m->r = PLAN_ERR_SOLVER;
        m->T = m->T_rigid = m->sway = m->mis = m->skew = m->solve_s = NAN;
        msg = lost;
    } else {
        m->r = res->r;
        m->T = res->T;
        m->T_rigid = res->T_rigid;
        m->sway = res->sway;
        m->mis = res->mis;
        m->skew = res->skew;
        m->iters = res->iters;
        m->solve_s = res->solve_s;
        msg = res->msg;
    }
    if (*msg) {
        size_t ml = strnlen(msg, sizeof ((move_result *)0)->msg - 1);
        m->msg = rtg_malloc(ml + 1);
        if (m->msg) {
            memcpy(m->msg, msg, ml);
            m->msg[ml] = 0;
        } else {
            m->r = PLAN_ERR_NOMEM; /* (the batch then stops: no summary) */
        }
    }
    b->done++;
    if (m->r != PLAN_OPTIMAL)
        b->failed++;
    {
        int n_st, k;
        row_stacks(m, &n_st);
        k = n_st > 0;
        b->left[k]--;
        b->ndone[k]++;
        if (isfinite(m->solve_s))
            b->spent[k] += m->solve_s;
    }
    double now = rtg_now_s(), el = now - b->t0;
    if (b->tty) {
        if (now - b->last_print < 0.2 && b->done < b->n)
            return;
        b->last_print = now;
        char e1[32], e2[32];
        double rate = el > 0 ? b->done / el : 0;
        fmt_dur(e1, sizeof e1, el);
        /* the time left from each class's mean solve time so far (a class
         * not yet started is not counted: the ETA is then a lower bound) */
        double eta = 0;
        int unknown = 0;
        for (int k = 0; k < 2; k++) {
            if (b->left[k] > 0 && b->ndone[k] == 0)
                unknown = 1;
            else if (b->left[k] > 0)
                eta += b->left[k] * b->spent[k] / b->ndone[k];
        }
        /* the elapsed time per solve second so far (the workers' share of
         * the machine, the work outside the solves) */
        double spent = b->spent[0] + b->spent[1];
        eta *= spent > 0 ? el / spent : 1.0 / (b->jobs > 0 ? b->jobs : 1);
        fmt_dur(e2, sizeof e2, eta);
        fprintf(stderr, "\rbatch: %d/%d moves, %d failed, %.1f moves/s, %s elapsed, ETA %s%s   ", b->done, b->n,
                b->failed, rate, e1, unknown ? ">= " : "", e2);
        if (b->done == b->n)
            fputc('\n', stderr);
    } else if (m->r == PLAN_OPTIMAL) {
        fprintf(stderr, "batch: [%d/%d] %s: optimal, T = %.3f s (T_rigid %.3f s), %.2f s\n", b->done, b->n, m->name,
                m->T, m->T_rigid, m->solve_s);
    } else {
        fprintf(stderr, "batch: [%d/%d] %s: FAILED (%s): %s\n", b->done, b->n, m->name, plan_result_to_string(m->r),
                m->msg ? m->msg : "");
    }
    fflush(stderr);
}

/* in the parent: a chain's results, to its moves and their duplicates */
static void chain_done(void *user, int c, const void *resv, size_t len)
{
    batch *b = user;
    const int first = b->chain[c], n = b->chain[c + 1] - first;
    const move_result *res = len == sizeof(move_result) * (size_t)n ? resv : NULL;
    const char *lost = len == (size_t)-1 ? "the worker process planning this move (its chain of warm starts) died"
                                         : "out of memory in the worker process";
    for (int k = 0; k < n; k++)
        for (int i = b->order[first + k]; i >= 0; i = b->rows[i].next_dup)
            move_done(b, i, res ? &res[k] : NULL, lost);
}

/* the content order of the moves: similar moves next to each other (qsort
 * takes no context: the batch being sorted) */
static const batch *sort_batch;
static double stack_key(const move_row *m)
{
    int n;
    const plan_stack *st = row_stacks(m, &n);
    double k = n * 1e6;
    for (int j = 0; j < n; j++) {
        k += st[j].x_from * 7 + st[j].x_to * 3 + st[j].height;
        /* a stack bounded in Y (issue 17); -inf..inf (the whole gantry
         * travel) adds nothing, so planar stacks keep their key */
        if (isfinite(st[j].y_from))
            k += st[j].y_from * 5;
        if (isfinite(st[j].y_to))
            k += st[j].y_to * 2;
    }
    return k;
}
/* a 3D move's gantry end (issue 17): x_v, y_v, theta_v at the end (a
 * planar move's are its start's, the same for every row, so planar batches
 * keep their order) */
static double gantry_key(const batch *bs, const move_row *m, int q)
{
    return plan_end_of(m->full ? m->full : &bs->base, q);
}
static int cmp_rows(const void *pa, const void *pb)
{
    const batch *bs = sort_batch;
    const move_row *a = &bs->rows[*(const int *)pa], *b = &bs->rows[*(const int *)pb];
    double ka[8] = {stack_key(a), gantry_key(bs, a, CRANE_Y_V), gantry_key(bs, a, CRANE_X_V),
                    gantry_key(bs, a, CRANE_THETA_V), a->full ? a->full->x_T1 : a->x_T1,
                    a->full ? a->full->x0[CRANE_X_T] : a->x_T0, a->full ? a->full->l1 : a->l1,
                    a->full ? a->full->x0[CRANE_L] : a->l0};
    double kb[8] = {stack_key(b), gantry_key(bs, b, CRANE_Y_V), gantry_key(bs, b, CRANE_X_V),
                    gantry_key(bs, b, CRANE_THETA_V), b->full ? b->full->x_T1 : b->x_T1,
                    b->full ? b->full->x0[CRANE_X_T] : b->x_T0, b->full ? b->full->l1 : b->l1,
                    b->full ? b->full->x0[CRANE_L] : b->l0};
    for (int k = 0; k < 8; k++)
        if (ka[k] != kb[k])
            return ka[k] < kb[k] ? -1 : 1;
    /* then the whole spec (the keys may tie for different stacks): the
     * order is one of the content, whatever the rows' order; 0 only for
     * identical moves */
    plan_spec sa, sb;
    row_spec(bs, a, &sa);
    row_spec(bs, b, &sb);
    return memcmp(&sa, &sb, sizeof sa);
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
    b->base = *base;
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
    b->n = n;
    for (int i = 0; i < n; i++) {
        move_row *m = &b->rows[i];
        const plan_spec *sp = &mv[i].spec;
        snprintf(m->name, sizeof m->name, "%s", mv[i].name);
        m->lineno = mv[i].lineno;
        m->x_T0 = sp->x0[CRANE_X_T];
        m->l0 = sp->x0[CRANE_L];
        m->x_T1 = sp->x_T1;
        m->l1 = sp->l1;
        m->target = sp->target;
        m->nstack = sp->nstack;
        int ok = 1;
        if (sp->nstack) {
            m->stacks = rtg_malloc(sizeof(plan_stack) * (size_t)sp->nstack);
            ok = m->stacks != NULL;
            if (ok) memcpy(m->stacks, sp->stacks, sizeof(plan_stack) * (size_t)sp->nstack);
        }
        if (ok) {
            /* the compact form must give the row's spec back, byte for byte */
            plan_spec re;
            row_spec(b, m, &re);
            if (memcmp(&re, sp, sizeof re)) {
                rtg_free(m->stacks);
                m->stacks = NULL;
                m->nstack = 0;
                m->full = rtg_malloc(sizeof *m->full);
                ok = m->full != NULL;
                if (ok) *m->full = *sp;
            }
        }
        if (!ok) {
            rtg_free(mv);
            return rtg_fail(RTG_EXIT_FAIL, "out of memory");
        }
    }
    rtg_free(mv);
    return 0;
}

/* the quantities move_dist weighs, of one move (a row of NFEAT) */
#define NFEAT 10
static void move_feat(const plan_spec *s, double *f)
{
    double lever = 0.5 * (s->limits.trolley_max - s->limits.trolley_min);
    f[0] = s->x0[CRANE_X_T];
    f[1] = s->x_T1;
    f[2] = s->x0[CRANE_L];
    f[3] = s->l1;
    for (int q = CRANE_X_V, j = 4; q <= CRANE_THETA_V; q++, j += 2) {
        double w = q == CRANE_THETA_V ? lever : 1.0;
        f[j] = w * s->x0[q];
        f[j + 1] = w * plan_end_of(s, q);
    }
}

/* sort the rows by content, link identical ones (planned once) and cut the
 * distinct moves into chains (see the top): within each run of moves over
 * the same stacks (sorted order), a chain starts at the first move not yet
 * chained and goes on to the nearest move not yet chained within WARM_DIST
 * of its last one (ties: the first in sorted order), at most chain_max(n)
 * moves. A function of the moves' content alone. 0 or -1 (out of memory) */
static int make_chains(batch *b)
{
    int *sorted = rtg_malloc(sizeof(int) * (size_t)b->n);
    int *dist = rtg_malloc(sizeof(int) * (size_t)b->n);       /* the distinct moves, sorted */
    int *run = rtg_malloc(sizeof(int) * ((size_t)b->n + 1));  /* run r: dist[run[r] .. run[r + 1] - 1] */
    double *feat = rtg_malloc(sizeof(double) * NFEAT * (size_t)b->n);
    char *used = rtg_calloc((size_t)b->n, 1);
    b->order = rtg_malloc(sizeof(int) * (size_t)b->n);
    b->chain = rtg_malloc(sizeof(int) * ((size_t)b->n + 1));
    if (!sorted || !dist || !run || !feat || !used || !b->order || !b->chain) {
        rtg_free(sorted);
        rtg_free(dist);
        rtg_free(run);
        rtg_free(feat);
        rtg_free(used);
        return -1;
    }
    for (int i = 0; i < b->n; i++) {
        sorted[i] = i;
        b->rows[i].next_dup = -1;
    }
    sort_batch = b;
    qsort(sorted, (size_t)b->n, sizeof *sorted, cmp_rows);
    const int lmax = b->cold ? 1 : chain_max(b->n);
    int nd = 0, nrun = 0, last_dup = -1;
    plan_spec prev, cur;
    for (int k = 0; k < b->n; k++) {
        int i = sorted[k];
        row_spec(b, &b->rows[i], &cur);
        if (nd > 0 && !memcmp(&cur, &prev, sizeof cur)) {
            /* the same move as the one before: planned once */
            b->rows[last_dup].next_dup = i;
            last_dup = i;
            continue;
        }
        if (nd == 0 || !isfinite(move_dist(&cur, &prev)))
            run[nrun++] = nd;
        move_feat(&cur, feat + NFEAT * (size_t)nd);
        dist[nd++] = i;
        last_dup = i;
        prev = cur;
    }
    run[nrun] = nd;
    int no = 0;
    b->nchain = 0;
    for (int r = 0; r < nrun; r++) {
        for (int head = run[r]; head < run[r + 1]; head++) {
            if (used[head])
                continue;
            b->chain[b->nchain++] = no;
            int last = head, len = 1;
            used[head] = 1;
            b->order[no++] = dist[head];
            while (len < lmax) {
                const double *fl = feat + NFEAT * (size_t)last;
                int best = -1;
                double bd = WARM_DIST;
                for (int j = head + 1; j < run[r + 1]; j++) {
                    if (used[j])
                        continue;
                    const double *fj = feat + NFEAT * (size_t)j;
                    double d = 0;
                    for (int q = 0; q < NFEAT && d <= bd; q++)
                        d += fabs(fl[q] - fj[q]);
                    if (d < bd || (d == bd && best < 0)) {
                        bd = d;
                        best = j;
                    }
                }
                if (best < 0)
                    break;
                used[best] = 1;
                b->order[no++] = dist[best];
                last = best;
                len++;
            }
        }
    }
    b->chain[b->nchain] = no;
    rtg_free(sorted);
    rtg_free(dist);
    rtg_free(run);
    rtg_free(feat);
    rtg_free(used);
    return 0;
}

static int batch_main(int argc, char **argv);

/* Under mpirun (an RTG_MPI build) every rank runs the batch: each reads the
 * moves and the case (the same, so an input error stops every rank alike,
 * reported by rank 0 only), rank 0 hands the moves out and writes the
 * summary, the others plan (util/mpi.c). */
int cmd_batch(int argc, char **argv)
{
    int size = rtg_mpi_init();
    if (size > 1 && rtg_mpi_rank() != 0 && !freopen("/dev/null", "w", stderr))
        return RTG_EXIT_FAIL;
    int rc = batch_main(argc, argv);
    rtg_mpi_finalize();
    return rc;
}

static int batch_main(int argc, char **argv)
{
    const int mpi_size = rtg_mpi_size(), worker_rank = mpi_size > 1 && rtg_mpi_rank() != 0;
    const char *out_path = NULL, *jobs_s = NULL;
    int jobs = 0, cold = 0;
    const rtg_opt opts[] = {{"--out", NULL, &out_path, NULL},
                            {"--jobs", "-j", &jobs_s, NULL},
                            {"--cold", NULL, NULL, &cold},
                            {NULL, NULL, NULL, NULL}};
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
    b.cold = cold;
    int rc = read_moves(moves_path, &base, &b);
    if (rc) {
        free_rows(&b);
        return rc;
    }
    /* the summary's file (its temporary) before any move is planned: a bad
     * path costs nothing */
    rtg_out o = {0};
    if (!worker_rank && rtg_out_open(&o, out_path ? out_path : "-", err, sizeof err)) {
        free_rows(&b);
        return rtg_fail(RTG_EXIT_USAGE, "batch: --out %s", err);
    }
    if (jobs <= 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN);
        jobs = nc > 0 ? (int)nc : 1;
    }
    int ran = make_chains(&b);
    if (ran == 0) {
        if (jobs > b.nchain) jobs = b.nchain;
        int *handout = rtg_malloc(sizeof(int) * (size_t)b.nchain);
        if (handout) {
            /* chains over stacks first (their moves take seconds), each
             * class in a fixed pseudo-random order (the sorted order would
             * hand out the short moves first and bias the ETA); the results
             * do not depend on it */
            int k = 0;
            unsigned long long rng = 88172645463325252ULL;
            for (int pass = 0; pass < 2; pass++) {
                int k0 = k;
                for (int ci = 0; ci < b.nchain; ci++) {
                    int n_st;
                    row_stacks(&b.rows[b.order[b.chain[ci]]], &n_st);
                    if ((n_st > 0) == (pass == 0)) handout[k++] = ci;
                }
                for (int j = k - 1; j > k0; j--) {
                    rng ^= rng << 13;
                    rng ^= rng >> 7;
                    rng ^= rng << 17;
                    int r = k0 + (int)(rng % (unsigned long long)(j - k0 + 1)), tmp = handout[j];
                    handout[j] = handout[r];
                    handout[r] = tmp;
                }
            }
            b.tty = isatty(2);
            b.jobs = mpi_size > 1 ? mpi_size - 1 : jobs;
            for (int i = 0; i < b.n; i++) {
                int n_st;
                row_stacks(&b.rows[i], &n_st);
                b.left[n_st > 0]++;
            }
            b.t0 = rtg_now_s();
            const size_t cap = sizeof(move_result) * CHAIN_MAX;
            ran = mpi_size > 1 ? rtg_mpi_for(b.nchain, handout, cap, plan_chain, chain_done, &b)
                               : rtg_process_for(b.nchain, handout, jobs, cap, plan_chain, chain_done, &b);
            rtg_free(handout);
        } else {
            ran = -1;
        }
    }
    rtg_free(b.order);
    rtg_free(b.chain);
    if (worker_rank) {
        /* a planning rank: its moves' results went to rank 0 */
        free_rows(&b);
        return ran < 0 ? RTG_EXIT_FAIL : RTG_EXIT_OK;
    }
    if (ran < 0) {
        rtg_out_abort(&o);
        free_rows(&b);
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }
    /* out of memory is no result of a move: the summary would be a list
     * of the machine's trouble, so none is written (the previous one stays) */
    for (int i = 0; i < b.n; i++)
        if (b.rows[i].r == PLAN_ERR_NOMEM) {
            rtg_out_abort(&o);
            int code = rtg_fail(RTG_EXIT_FAIL, "batch: out of memory planning move %s: no summary written%s",
                                b.rows[i].name, out_path ? " (the previous file, if any, is kept)" : "");
            free_rows(&b);
            return code;
        }
    FILE *f = o.f;
    fprintf(f, "name,status,T,T_rigid,residual_sway_m,misalignment_m,residual_skew_deg,iterations,solve_s,message\n");
    int failed = 0;
    for (int i = 0; i < b.n; i++) {
        move_row *m = &b.rows[i];
        csv_text(f, m->name);
        fprintf(f, ",%s", m->r == PLAN_OPTIMAL ? "optimal" : plan_result_to_string(m->r));
        csv_num(f, m->T);
        csv_num(f, m->T_rigid);
        csv_num(f, m->sway);
        csv_num(f, m->mis);
        csv_num(f, m->skew * 180.0 / M_PI);
        fprintf(f, ",%d", m->iters);
        csv_num(f, m->solve_s);
        fputc(',', f);
        csv_text(f, m->msg ? m->msg : "");
        fputc('\n', f);
        if (m->r != PLAN_OPTIMAL) failed++;
    }
    free_rows(&b);
    if (rtg_out_commit(&o, err, sizeof err)) return rtg_fail(RTG_EXIT_FAIL, "batch: --out %s", err);
    if (failed) return rtg_fail(RTG_EXIT_FAIL, "batch: %d of %d moves failed (see their rows)", failed, b.n);
    return RTG_EXIT_OK;
}
