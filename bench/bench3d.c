/* bench3d.c: the 3D table of rtg bench (bench.h, bench3d_*): every move of
 * a moves file (the columns of `rtg batch`, planner/plan_moves.h) planned
 * on the case, against the rigid-body bound of its slowest axis (T_rigid)
 * and the axes moved one after another (T_seq: the sum of every driven
 * axis's rigid bang-coast-bang time at its own limits, swing ignored; a
 * lower bound of any sequential move, so the time saved is a lower bound
 * too). Moves run in parallel (rtg_parallel_for; each plan its own handle,
 * Ipopt serialised by the planner), the rows do not depend on the thread
 * count. bench3d_run_tuned also flies every solved plan with the tracking
 * controller (tune_fly3d; engines cloned per move) on the case's [plant]. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bench.h"
#include "plan.h"
#include "plan_moves.h"
#include "rtg_util.h"
#include "tune.h"

typedef struct b3 {
    plan_move *mv;
    bench3d_row *rows;
    const fz_engine *e, *eg; /* NULL: no controller */
    const tune_setup *su;
    double mg;               /* [tune] plan_margin_gantry */
} b3;

static void fly(const b3 *w, plan *p, bench3d_row *r)
{
    r->ctl_run = 1;
    r->T_land = r->eps_x = r->eps_y = r->skew_land = r->track_dev = NAN;
    double t0 = rtg_now_s();
    fz_engine *e = fz_engine_clone(w->e), *eg = w->eg ? fz_engine_clone(w->eg) : NULL;
    tune_ref *ref = NULL;
    char err[400];
    int margins = w->su->plan_margin < 1.0 || w->su->plan_margin_hoist < 1.0 || w->mg < 1.0;
    tune_result q = !e || (w->eg && !eg) ? TUNE_ERR_NOMEM
                    : margins ? tune_ref_plan_margin3(plan_get_spec(p), w->su->plan_margin, w->su->plan_margin_hoist,
                                                      w->mg, &ref, err, sizeof err)
                              : tune_ref_create(p, &ref, err, sizeof err);
    tune_fly_result fr;
    if (q == TUNE_OK)
        q = tune_fly3d(ref, e, eg, &w->su->plant, &w->su->fly, NULL, NULL, &fr, err, sizeof err);
    if (q == TUNE_OK) {
        r->ctl_ok = 1;
        r->landed = fr.landed;
        r->within = fr.within3;
        r->T_land = fr.T_land; /* against the true time optimum r->T_opt */
        if (fr.landed) {
            r->eps_x = fr.eps_m;
            r->eps_y = fr.eps_y_m;
            r->skew_land = fr.skew_rad;
        }
        r->track_dev = fr.max_track_dev_m;
    } else {
        snprintf(r->err, sizeof r->err, "controller: %s", q == TUNE_ERR_NOMEM ? "out of memory" : err);
    }
    r->fly_s = rtg_now_s() - t0;
    tune_ref_free(ref);
    fz_engine_free(e);
    fz_engine_free(eg);
}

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
    if (r->plan_ok && w->e)
        fly(w, p, r);
    plan_free(p);
}

static bench_result load_base(const char *case_path, int nset, const char *const *sets, plan_spec *base,
                              tune_setup *su, double *mg, int check_unused, char *err, size_t errlen)
{
    crane_case *c = crane_case_load(case_path, nset, sets);
    if (!c) {
        snprintf(err, errlen, "out of memory");
        return BENCH_ERR_NOMEM;
    }
    char e2[1024] = "";
    if (su) {
        /* the flights' settings too: [plant], [tune], [fuzzy] (tune_setup_from_case reads the plan's spec) */
        if (crane_case_status(c) == CRANE_OK && tune_setup_from_case(c, su) == TUNE_OK &&
            tune3d_margin_from_case(c, mg) == TUNE_OK) {
            *base = su->spec;
            if (check_unused)
                crane_case_check_unused(c);
        }
    } else if (crane_case_status(c) == CRANE_OK && plan_spec_from_case(c, base, e2, sizeof e2) == PLAN_OK &&
               check_unused) {
        crane_case_check_unused(c);
    }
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
    if (load_base(case_path, nset, sets, &s, NULL, NULL, 0, err, sizeof err) != BENCH_OK)
        return 0;
    return plan_is_3d(&s);
}

static fz_engine *load_fll(const char *path, char *err, size_t errlen)
{
    fz_engine *e = fz_engine_load(path);
    char why[512];
    if (!e || fz_engine_status(e) != FZ_OK) {
        snprintf(err, errlen, "%s", e ? fz_engine_error(e) : "out of memory");
    } else if (!tune_is_tracking(e, why, sizeof why)) {
        snprintf(err, errlen, "%s: %s", path, why);
    } else {
        return e;
    }
    fz_engine_free(e);
    return NULL;
}

static bench_result run3d(const char *case_path, int nset, const char *const *sets, const char *moves_path,
                          const char *fll, const char *fll_gantry, int threads, bench3d_row **rows, int *n,
                          double *wall, char *err, size_t errlen)
{
    *rows = NULL;
    *n = 0;
    plan_spec base;
    tune_setup su;
    double mg = 1.0;
    bench_result r = load_base(case_path, nset, sets, &base, fll ? &su : NULL, &mg, 1, err, errlen);
    if (r != BENCH_OK)
        return r;
    fz_engine *e = NULL, *eg = NULL;
    if (fll && (!(e = load_fll(fll, err, errlen)) || (fll_gantry && !(eg = load_fll(fll_gantry, err, errlen))))) {
        fz_engine_free(e);
        return BENCH_ERR_INPUT;
    }
    plan_move *mv = NULL;
    int nm = 0;
    plan_result pr = plan_read_moves(moves_path, &base, &mv, &nm, err, errlen);
    if (pr != PLAN_OK) {
        fz_engine_free(e);
        fz_engine_free(eg);
        return pr == PLAN_ERR_NOMEM ? BENCH_ERR_NOMEM : BENCH_ERR_INPUT;
    }
    b3 w = {mv, rtg_calloc((size_t)nm, sizeof(bench3d_row)), e, eg, fll ? &su : NULL, mg};
    if (!w.rows) {
        fz_engine_free(e);
        fz_engine_free(eg);
        rtg_free(mv);
        snprintf(err, errlen, "out of memory");
        return BENCH_ERR_NOMEM;
    }
    double t0 = rtg_now_s();
    rtg_parallel_for(nm, threads < 1 ? 1 : threads, task, &w);
    if (wall)
        *wall = rtg_now_s() - t0;
    rtg_free(mv);
    fz_engine_free(e);
    fz_engine_free(eg);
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

bench_result bench3d_run(const char *case_path, int nset, const char *const *sets, const char *moves_path,
                         int threads, bench3d_row **rows, int *n, double *wall, char *err, size_t errlen)
{
    return run3d(case_path, nset, sets, moves_path, NULL, NULL, threads, rows, n, wall, err, errlen);
}

bench_result bench3d_run_tuned(const char *case_path, int nset, const char *const *sets, const char *moves_path,
                               const char *fll, const char *fll_gantry, int threads, bench3d_row **rows, int *n,
                               double *wall, char *err, size_t errlen)
{
    return run3d(case_path, nset, sets, moves_path, fll, fll_gantry, threads, rows, n, wall, err, errlen);
}
