/* bench.c: the benchmark across D0 (bench.h): per move the rigid-body
 * bound, the time-optimal plan, the thesis and the tuned controller on the
 * case's plant, and the three controllers (thesis, untuned, tuned) over a
 * plant list; the simulator's speed. Moves run in parallel
 * (rtg_parallel_for); each flight clones its controller (an engine's
 * inference buffers are its own), so the rows do not depend on the thread
 * count. */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_impl.h"
#include "plan.h"

static bench_result fail(bench *b, bench_result r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(b->err, sizeof b->err, fmt, ap);
    va_end(ap);
    return b->status = r;
}

bench_result bench_status(const bench *b) { return b->status; }
const char *bench_error(const bench *b) { return b->err; }
const tune_setup *bench_setup(const bench *b) { return &b->setup; }
int bench_nplants(const bench *b) { return b->nplants; }
const fz_plant *bench_plant(const bench *b, int i) { return &b->plants[i]; }
const bench_row *bench_get_row(const bench *b, int i) { return &b->rows[i]; }

/* ---- traces ------------------------------------------------------------ */
static void trace_add(bench_trace *tr, double t, const double *x, const double *p_s)
{
    if (tr->oom)
        return;
    if (tr->n == tr->cap) {
        int cap = tr->cap ? 2 * tr->cap : 1024;
        double **arr[5] = {&tr->t, &tr->xs, &tr->zs, &tr->vT, &tr->vl};
        for (int k = 0; k < 5; k++) {
            double *na = rtg_realloc(*arr[k], (size_t)cap * sizeof(double));
            if (!na) {
                tr->oom = 1;
                return;
            }
            *arr[k] = na;
        }
        tr->cap = cap;
    }
    tr->t[tr->n] = t;
    tr->xs[tr->n] = p_s[0];
    tr->zs[tr->n] = p_s[2];
    tr->vT[tr->n] = x[CRANE_RATE(CRANE_X_T)];
    tr->vl[tr->n] = x[CRANE_RATE(CRANE_L)];
    tr->n++;
}

static void trace_free(bench_trace *tr)
{
    rtg_free(tr->t);
    rtg_free(tr->xs);
    rtg_free(tr->zs);
    rtg_free(tr->vT);
    rtg_free(tr->vl);
    memset(tr, 0, sizeof *tr);
}

static int plan_sample(void *user, const crane_sample *s)
{
    trace_add(user, s->t, s->x, s->p_s);
    return 0;
}

static int fly_sample(void *user, double t, const double *x, const double *u, const double *p_s)
{
    (void)u;
    trace_add(user, t, x, p_s);
    return 0;
}

/* ---- set-up ------------------------------------------------------------- */
void bench_free(bench *b)
{
    if (!b)
        return;
    fz_engine_free(b->thesis);
    fz_engine_free(b->untuned);
    fz_engine_free(b->tuned);
    rtg_free(b->tuned_path);
    if (b->rows)
        for (int i = 0; i < b->nrows; i++) {
            trace_free(&b->rows[i].tr_plan);
            trace_free(&b->rows[i].tr_th);
            trace_free(&b->rows[i].tr_tu);
        }
    rtg_free(b->rows);
    rtg_free(b);
}

bench *bench_create(const bench_opts *o)
{
    bench *b = rtg_calloc(1, sizeof *b);
    if (!b)
        return NULL;
    b->o = *o;
    if (o->threads < 1)
        b->o.threads = 1;
    crane_case *c = crane_case_load(o->case_path, o->nset, (const char *const *)o->sets);
    if (!c) {
        fail(b, BENCH_ERR_NOMEM, "out of memory");
        return b;
    }
    if (crane_case_status(c) == CRANE_OK && tune_setup_from_case(c, &b->setup) == TUNE_OK)
        crane_case_check_unused(c);
    if (crane_case_status(c) != CRANE_OK) {
        fail(b, crane_case_status(c) == CRANE_ERR_NOMEM ? BENCH_ERR_NOMEM : BENCH_ERR_INPUT, "%s",
             crane_case_error(c));
        crane_case_free(c);
        return b;
    }
    crane_case_free(c);
    b->thesis = fz_engine_parse(fz_thesis_fll(), "cases/thesis.fll (built in)");
    b->untuned = tune_controller_default(&b->setup.spec.limits);
    if (!b->thesis || !b->untuned) {
        fail(b, BENCH_ERR_NOMEM, "out of memory");
        return b;
    }
    if (o->fis_tuned) {
        b->tuned = fz_engine_load(o->fis_tuned);
        b->tuned_path = rtg_strdup(o->fis_tuned);
        if (!b->tuned || !b->tuned_path) {
            fail(b, BENCH_ERR_NOMEM, "out of memory");
            return b;
        }
        if (fz_engine_status(b->tuned) != FZ_OK) {
            fail(b, fz_engine_status(b->tuned) == FZ_ERR_NOMEM ? BENCH_ERR_NOMEM : BENCH_ERR_INPUT, "%s",
                 fz_engine_error(b->tuned));
            return b;
        }
        char why[512];
        if (!tune_is_tracking(b->tuned, why, sizeof why)) {
            fail(b, BENCH_ERR_INPUT, "%s: %s", o->fis_tuned, why);
            return b;
        }
        b->o.fis_tuned = b->tuned_path;
    }
    if (o->plants) {
        char e2[1536];
        b->nplants = fz_plant_load(o->plants, b->plants, BENCH_MAX_PLANTS, e2, sizeof e2);
        if (b->nplants < 0) {
            b->nplants = 0;
            fail(b, BENCH_ERR_INPUT, "--plants: %s", e2);
            return b;
        }
    }
    b->o.plants = NULL; /* (the caller's string need not outlive create) */
    b->o.case_path = NULL;
    b->o.sets = NULL;
    b->o.nset = 0;
    return b;
}

/* ---- one move ----------------------------------------------------------- */
/* ref: the tracking controllers' reference (NULL: a thesis-style controller) */
static void fly_one(bench *b, bench_row *r, bench_flight *f, fz_engine *proto, const fz_plant *pl, tune_ref *ref,
                    bench_trace *tr, const char *who)
{
    char err[1024] = "";
    memset(f, 0, sizeof *f);
    f->T_land = f->eps = f->dev = f->v_land = f->u_land = f->T_ref = f->seconds = NAN;
    fz_engine *e = fz_engine_clone(proto);
    if (!e) {
        snprintf(r->err, sizeof r->err, "%s: out of memory", who);
        return;
    }
    tune_fly_result fr;
    double t0 = rtg_now_s();
    tune_result rc = ref ? tune_fly(ref, e, pl ? pl : &b->setup.plant, &b->setup.fly, tr ? fly_sample : NULL, tr, &fr,
                                    err, sizeof err)
                         : tune_fly_move(&b->setup, r->d0, e, pl, NULL, tr ? fly_sample : NULL, tr, &fr, NULL, err,
                                         sizeof err);
    f->seconds = rtg_now_s() - t0; /* the flight alone, not the reference's planning */
    fz_engine_free(e);
    if (rc != TUNE_OK) {
        if (!r->err[0])
            snprintf(r->err, sizeof r->err, "%s: %s", who, err);
        return;
    }
    f->run = 1;
    f->landed = fr.landed;
    f->within = fr.within;
    f->T_land = fr.T_land;
    f->eps = fr.eps_m;
    f->dev = fr.max_track_dev_m;
    f->v_land = fr.v_land_m_s;
    f->u_land = fr.u_land_m_s;
    f->T_ref = fr.T_plan;
}

static void run_row(bench *b, bench_row *r)
{
    r->T_rigid = r->T_opt = r->plan_s = NAN;
    r->th.T_land = r->th.eps = r->th.dev = r->th.T_ref = r->th.seconds = NAN;
    r->tu = r->th;
    for (int k = 0; k < BENCH_NCTL; k++)
        r->rob_eps[k] = r->rob_trel[k] = NAN;
    plan_spec spec = b->setup.spec;
    plan_spec_set_move(&spec, spec.target, r->d0, spec.x0[CRANE_L], spec.l1);
    double t0 = rtg_now_s();
    plan *p = plan_create(&spec);
    plan_result pr = p ? plan_status(p) : PLAN_ERR_NOMEM;
    if (pr == PLAN_OK)
        pr = plan_solve(p);
    r->plan_s = rtg_now_s() - t0;
    r->T_rigid = plan_rigid_time(&spec);
    if (pr == PLAN_OK) {
        r->plan_ok = 1;
        r->T_opt = plan_get_T(p);
        if (r->want_traces)
            plan_trajectory(p, plan_sample, &r->tr_plan);
    } else {
        snprintf(r->plan_err, sizeof r->plan_err, "%s", p ? plan_error(p) : "out of memory");
    }
    /* the tracking controllers' reference: planned once for the row (at the
     * tuner's plan margins, as rtg fuzzy does) */
    tune_ref *ref = NULL;
    if (r->plan_ok && (b->tuned || b->nplants > 0)) {
        char err[1024];
        if (tune_setup_ref(&b->setup, r->d0, p, &ref, err, sizeof err) != TUNE_OK)
            snprintf(r->err, sizeof r->err, "tracking reference: %.900s", err);
    }
    fly_one(b, r, &r->th, b->thesis, NULL, NULL, r->want_traces ? &r->tr_th : NULL, "thesis controller");
    if (b->tuned && ref)
        fly_one(b, r, &r->tu, b->tuned, NULL, ref, r->want_traces ? &r->tr_tu : NULL, "tuned controller");
    /* robustness: every controller on every plant */
    fz_engine *ctl[BENCH_NCTL] = {b->thesis, b->untuned, b->tuned};
    static const char *const who[BENCH_NCTL] = {"thesis controller", "untuned controller", "tuned controller"};
    for (int k = 0; k < BENCH_NCTL && b->nplants > 0; k++) {
        if (!ctl[k] || (k != BENCH_THESIS && !ref))
            continue;
        double we = 0.0, wt = 0.0;
        for (int i = 0; i < b->nplants; i++) {
            bench_flight f;
            char label[160];
            snprintf(label, sizeof label, "%s on plant %s", who[k], b->plants[i].name);
            fly_one(b, r, &f, ctl[k], &b->plants[i], k == BENCH_THESIS ? NULL : ref, NULL, label);
            if (!f.run || !f.landed) {
                we = wt = INFINITY;
                r->rob_miss[k]++;
                continue;
            }
            if (!f.within)
                r->rob_miss[k]++;
            if (fabs(f.eps) > we)
                we = fabs(f.eps);
            if (r->plan_ok && f.T_land / r->T_opt > wt)
                wt = f.T_land / r->T_opt;
        }
        r->rob_eps[k] = we;
        r->rob_trel[k] = r->plan_ok ? wt : NAN;
    }
    tune_ref_free(ref);
    plan_free(p);
}

int bench_row_ok(const bench *b, const bench_row *r)
{
    if (!r->plan_ok || !r->th.within || (b->tuned && !r->tu.within))
        return 0;
    return 1;
}

static pthread_mutex_t progress_lock = PTHREAD_MUTEX_INITIALIZER;

static void row_task(void *user, int i, int worker)
{
    (void)worker;
    bench *b = user;
    bench_row *r = &b->rows[i];
    run_row(b, r);
    pthread_mutex_lock(&progress_lock);
    b->done++;
    if (b->o.progress == 2)
        fprintf(stderr, "\rbench: %d/%d moves done", b->done, b->nrows);
    else if (b->o.progress == 1) {
        char tu[48] = "";
        if (r->tu.run)
            snprintf(tu, sizeof tu, ", tuned %.3f s", r->tu.T_land);
        fprintf(stderr, "bench: D0 = %g m done (%d/%d): T_opt %.3f s, thesis %.3f s%s\n", r->d0, b->done, b->nrows,
                r->T_opt, r->th.T_land, tu);
    }
    pthread_mutex_unlock(&progress_lock);
}

bench_result bench_run(bench *b, const double *d0, int n, int want_traces, double *wall, int *threads)
{
    if (b->status < 0)
        return b->status;
    if (n < 1)
        return fail(b, BENCH_ERR_INPUT, "bench: no moves");
    b->rows = rtg_calloc((size_t)n, sizeof *b->rows);
    if (!b->rows)
        return fail(b, BENCH_ERR_NOMEM, "out of memory");
    b->nrows = n;
    b->ishort = b->ilong = 0;
    for (int i = 0; i < n; i++) {
        b->rows[i].d0 = d0[i];
        if (d0[i] < d0[b->ishort])
            b->ishort = i;
        if (d0[i] > d0[b->ilong])
            b->ilong = i;
    }
    if (want_traces)
        b->rows[b->ishort].want_traces = b->rows[b->ilong].want_traces = 1;
    double t0 = rtg_now_s();
    int nth = rtg_parallel_for(n, b->o.threads, row_task, b);
    if (wall)
        *wall = rtg_now_s() - t0;
    if (threads)
        *threads = nth;
    if (b->o.progress == 2)
        fputc('\n', stderr);
    return BENCH_OK;
}

/* ---- simulator speed ---------------------------------------------------- */
static int count_sample(void *u, const crane_sample *s)
{
    (void)s;
    ++*(long *)u;
    return 0;
}

bench_result bench_sim_speed(const char *cases_dir, const char *method, double *speed, char *err, size_t errlen)
{
    *speed = NAN;
    char path[4096], meth[64];
    snprintf(path, sizeof path, "%s/exp6_all_motions.ini", cases_dir);
    snprintf(meth, sizeof meth, "sim.method=%s", method);
    const char *sets[] = {"sim.dt_out=0.5", meth};
    crane_case *c = crane_case_load(path, 2, sets);
    if (!c || crane_case_status(c)) {
        snprintf(err, errlen, "%s", c ? crane_case_error(c) : "out of memory");
        bench_result r = !c || crane_case_status(c) == CRANE_ERR_NOMEM ? BENCH_ERR_NOMEM : BENCH_ERR_INPUT;
        crane_case_free(c);
        return r;
    }
    double t[9];
    for (int i = 0; i < 9; i++) {
        long n = 0;
        double t0 = rtg_now_s();
        crane_result cr = crane_simulate_case(c, count_sample, &n, err, errlen);
        t[i] = rtg_now_s() - t0;
        if (cr != CRANE_OK) {
            crane_case_free(c);
            return cr == CRANE_ERR_NOMEM ? BENCH_ERR_NOMEM : BENCH_ERR_INPUT;
        }
    }
    double tend = crane_case_sim(c)->t_end;
    crane_case_free(c);
    *speed = tend / rtg_median(t, 9);
    return BENCH_OK;
}
