/* bench3d.c: the 3D table of rtg bench (bench.h, bench3d_*): every move of
 * a moves file (the columns of `rtg batch`, planner/plan_moves.h) planned
 * on the case, against the rigid-body bound of its slowest axis (T_rigid)
 * and the axes moved one after another (T_seq: the sum of every driven
 * axis's rigid bang-coast-bang time at its own limits, swing ignored; a
 * lower bound of any sequential move, so the time saved is a lower bound
 * too). Moves run in parallel (rtg_parallel_for; each plan its own handle,
 * Ipopt serialised by the planner), the rows do not depend on the thread
 * count. No tracking controller flies 3D plans yet: no controller column. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bench.h"
#include "plan.h"
#include "plan_moves.h"
#include "rtg_util.h"

typedef struct b3 {
    plan_move *mv;
    bench3d_row *rows;
} b3;

static void task(void *user, int i, int worker)
{
    (void)worker;
    b3 *w = user;
    const plan_spec *s = &w->mv[i].spec;
    bench3d_row *r = &w->rows[i];
    memset(r, 0, sizeof *r);
    snprintf(r->name, sizeof r->name, "%s", w->mv[i].name);
    r->lineno = w->mv[i].lineno;
    r->T_opt = r->sway = r->skew = r->mis = NAN;
    r->T_rigid = plan_rigid_time(s);
    r->T_seq = 0.0;
    for (int q = 0; q < CRANE_NU; q++) {
        r->dist[q] = plan_drives(s, q) ? plan_end_of(s, q) - s->x0[q] : 0.0;
        r->T_axis[q] = plan_drives(s, q) ? plan_bcb_time(r->dist[q], s->limits.acc[q], s->limits.vel[q]) : 0.0;
        r->T_seq += r->T_axis[q];
    }
    double t0 = rtg_now_s();
    plan *p = plan_create(s);
    plan_result pr = p ? plan_status(p) : PLAN_ERR_NOMEM;
    if (pr == PLAN_OK)
        pr = plan_solve(p);
    r->plan_s = rtg_now_s() - t0;
    r->status = pr;
    if (p) {
        r->T_opt = plan_get_T(p);
        r->sway = plan_get_residual_sway(p);
        r->skew = plan_get_residual_skew(p);
        r->mis = plan_get_misalignment(p);
        r->iters = plan_get_iterations(p);
        r->skew_wait = plan_get_skew_wait(p);
    }
    r->plan_ok = pr == PLAN_OK;
    if (!r->plan_ok)
        snprintf(r->err, sizeof r->err, "%s", p ? plan_error(p) : "out of memory");
    r->saved_pct = r->plan_ok ? 100.0 * (r->T_seq - r->T_opt) / r->T_seq : NAN;
    plan_free(p);
}

static bench_result load_base(const char *case_path, int nset, const char *const *sets, plan_spec *base,
                              int check_unused, char *err, size_t errlen)
{
    crane_case *c = crane_case_load(case_path, nset, sets);
    if (!c) {
        snprintf(err, errlen, "out of memory");
        return BENCH_ERR_NOMEM;
    }
    char e2[1024] = "";
    if (crane_case_status(c) == CRANE_OK && plan_spec_from_case(c, base, e2, sizeof e2) == PLAN_OK && check_unused)
        crane_case_check_unused(c);
    bench_result r = BENCH_OK;
    if (crane_case_status(c) != CRANE_OK) {
        snprintf(err, errlen, "%s", crane_case_error(c));
        r = crane_case_status(c) == CRANE_ERR_NOMEM ? BENCH_ERR_NOMEM : BENCH_ERR_INPUT;
    } else if (crane_case_params(c)->kind != CRANE_MODEL_MCM) {
        snprintf(err, errlen, "%s: the planner needs [crane] model = mcm", case_path);
        r = BENCH_ERR_INPUT;
    } else if (base->print_level > 0) {
        snprintf(err, errlen, "[plan] print_level = %d would mix Ipopt's log into the table: give 0",
                 base->print_level);
        r = BENCH_ERR_INPUT;
    }
    crane_case_free(c);
    return r;
}

int bench3d_case_is_3d(const char *case_path, int nset, const char *const *sets)
{
    plan_spec s;
    char err[1024];
    if (load_base(case_path, nset, sets, &s, 0, err, sizeof err) != BENCH_OK)
        return 0;
    return plan_is_3d(&s);
}

bench_result bench3d_run(const char *case_path, int nset, const char *const *sets, const char *moves_path,
                         int threads, bench3d_row **rows, int *n, double *wall, char *err, size_t errlen)
{
    *rows = NULL;
    *n = 0;
    plan_spec base;
    bench_result r = load_base(case_path, nset, sets, &base, 1, err, errlen);
    if (r != BENCH_OK)
        return r;
    plan_move *mv = NULL;
    int nm = 0;
    plan_result pr = plan_read_moves(moves_path, &base, &mv, &nm, err, errlen);
    if (pr != PLAN_OK)
        return pr == PLAN_ERR_NOMEM ? BENCH_ERR_NOMEM : BENCH_ERR_INPUT;
    b3 w = {mv, rtg_calloc((size_t)nm, sizeof(bench3d_row))};
    if (!w.rows) {
        rtg_free(mv);
        snprintf(err, errlen, "out of memory");
        return BENCH_ERR_NOMEM;
    }
    double t0 = rtg_now_s();
    rtg_parallel_for(nm, threads < 1 ? 1 : threads, task, &w);
    if (wall)
        *wall = rtg_now_s() - t0;
    rtg_free(mv);
    /* out of memory in a move: the whole run fails (nothing half-written) */
    for (int i = 0; i < nm; i++)
        if (w.rows[i].status == PLAN_ERR_NOMEM || strstr(w.rows[i].err, "out of memory")) {
            snprintf(err, errlen, "move %s (line %d): out of memory", w.rows[i].name, w.rows[i].lineno);
            rtg_free(w.rows);
            return BENCH_ERR_NOMEM;
        }
    *rows = w.rows;
    *n = nm;
    return BENCH_OK;
}
