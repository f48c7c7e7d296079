/* tune3d.c: tuning the 3D tracking controller's gantry and yaw channels on
 * 3D moves (issue 17; tune.h, tune3d_*).
 *
 * The 3D controller (track3d.c) runs the 2D controller (a tracking FLL,
 * cases/tuned.fll) on the trolley and the hoist and a second engine of the
 * same structure on the gantry's X and Y and on the yaw, scaled by their
 * limits. This tunes the second engine's breakpoints, starting from the 2D
 * controller's (or from a previous run's), with the 2D controller held
 * fixed: so the 3D tuning takes the 2D FLL as its input and is redone after
 * the 2D one (cases/tune_3d.ini, `rtg tune cases/tune_3d.ini --fis
 * cases/tuned.fll --out cases/tuned3d.fll`).
 *
 * Training set: every move of the [tune] moves3d file (a moves CSV as rtg
 * batch's, planned on the case at its limits times [tune] plan_margin,
 * plan_margin_hoist and plan_margin_gantry: tune_ref_plan_margin3) flown on every training
 * plant ([tune] plants, the first training_plants of them). Only the
 * inputs and outputs the gantry and yaw channels use are tuned (ex, ev,
 * es, esd, dT, dS: the symmetric chain parameterisation of param.c).
 * Objective, the mean over the flights of
 *   w_eps (max(|eps_x|, |eps_y|) / 25 mm)^2 + w_skew (skew / 0.24 deg)^2
 *   + w_time (max(0, T_land / T_opt - 1) / 2 %)^2,
 * a flight that does not land or fails counting 1e4. Optimiser: NLopt
 * LN_COBYLA from the start, local_maxeval evaluations, initial step 0.5
 * in the logits; deterministic (the flights of an evaluation run on
 * threads engines, the sum taken in flight order, so the result does not
 * depend on the thread count).
 */
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan_moves.h"
#include "tune_impl.h"

#ifndef RTG_CASES_DIR
#define RTG_CASES_DIR "cases"
#endif

#define TUNE3D_MAX_MOVES 64
#define TUNE3D_FAIL 1e4

struct tune3d {
    tune_result status;
    char err[2048];
    tune_opts o;
    double w_skew;
    double mg;               /* [tune] plan_margin_gantry */
    char moves_path[4096];
    int nmoves;
    char names[TUNE3D_MAX_MOVES][128];
    plan_spec specs[TUNE3D_MAX_MOVES];
    tune_ref *refs[TUNE3D_MAX_MOVES];
    fz_engine *e2d;          /* trolley and hoist (fixed) */
    fz_engine *start, *best; /* gantry and yaw */
    tune_pmap *map;
    int nz, nsel, sel[256];
    double *z0, *zbest, *zfull;
    int nthreads;
    fz_engine **we, **wg;    /* per worker: the 2D engine, the candidate */
    tune_fly_result *res;    /* [nmoves * nplants] */
    int *rc;
    double J_start, J_best, eps_start, eps_best;
    long nevals;
    double eval_s;
    volatile sig_atomic_t *stop;
    nlopt_opt opt;
};

static tune_result fail3(tune3d *t, tune_result r, const char *fmt, const char *a)
{
    t->status = r;
    snprintf(t->err, sizeof t->err, fmt, a);
    return r;
}

tune_result tune3d_status(const tune3d *t) { return t->status; }
const char *tune3d_error(const tune3d *t) { return t->err; }
const fz_engine *tune3d_best(const tune3d *t) { return t->best; }
double tune3d_best_objective(const tune3d *t) { return t->J_best; }
double tune3d_start_objective(const tune3d *t) { return t->J_start; }
double tune3d_best_max_eps(const tune3d *t) { return t->eps_best; }
double tune3d_start_max_eps(const tune3d *t) { return t->eps_start; }
long tune3d_evaluations(const tune3d *t) { return t->nevals; }
double tune3d_seconds_per_eval(const tune3d *t) { return t->nevals ? t->eval_s / (double)t->nevals : NAN; }
int tune3d_nmoves(const tune3d *t) { return t->nmoves; }
int tune3d_nplants(const tune3d *t) { return t->o.nplants; }
void tune3d_set_stop_flag(tune3d *t, volatile sig_atomic_t *flag) { t->stop = flag; }
void tune3d_set_progress(tune3d *t, int on) { t->o.progress = on; }

void tune3d_opts_default(tune_opts *o)
{
    o->plan_margin_gantry = 1.0;
    o->w_skew = 1.0;
    o->moves3d[0] = '\0';
}

tune_result tune3d_opts_from_case(crane_case *c, tune_opts *o)
{
    const char *mv = NULL;
    if (tune3d_margin_from_case(c, &o->plan_margin_gantry) != TUNE_OK ||
        crane_case_get_double(c, "tune", "w_skew", o->w_skew, &o->w_skew) ||
        crane_case_get_string(c, "tune", "moves3d", o->moves3d, &mv))
        return TUNE_ERR_INPUT;
    if (!(o->w_skew >= 0.0))
        return crane_case_fail(c, "tune", "w_skew", "must be >= 0, got %g", o->w_skew), TUNE_ERR_INPUT;
    if (strlen(mv) >= sizeof o->moves3d)
        return crane_case_fail(c, "tune", "moves3d", "a path of at most %d characters", (int)sizeof o->moves3d - 1),
               TUNE_ERR_INPUT;
    if (mv != o->moves3d)
        snprintf(o->moves3d, sizeof o->moves3d, "%s", mv);
    return TUNE_OK;
}

tune_result tune3d_margin_from_case(crane_case *c, double *margin_gantry)
{
    *margin_gantry = 1.0;
    if (crane_case_get_double(c, "tune", "plan_margin_gantry", 1.0, margin_gantry))
        return TUNE_ERR_INPUT;
    if (!(*margin_gantry > 0.0 && *margin_gantry <= 1.0)) {
        crane_case_fail(c, "tune", "plan_margin_gantry", "must be in (0, 1], got %g", *margin_gantry);
        return TUNE_ERR_INPUT;
    }
    return TUNE_OK;
}

void tune3d_free(tune3d *t)
{
    if (!t)
        return;
    for (int i = 0; i < t->nmoves; i++)
        tune_ref_free(t->refs[i]);
    for (int w = 0; w < t->nthreads; w++) {
        if (t->we)
            fz_engine_free(t->we[w]);
        if (t->wg)
            fz_engine_free(t->wg[w]);
    }
    rtg_free(t->we);
    rtg_free(t->wg);
    fz_engine_free(t->e2d);
    fz_engine_free(t->start);
    fz_engine_free(t->best);
    tune_pmap_free(t->map);
    rtg_free(t->z0);
    rtg_free(t->zbest);
    rtg_free(t->zfull);
    rtg_free(t->res);
    rtg_free(t->rc);
    rtg_free(t);
}

/* the tuned variables: those the gantry and yaw channels read */
static int tuned_var(const char *name)
{
    static const char *const v[] = {"ex", "ev", "es", "esd", "dT", "dS"};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        size_t n = strlen(v[i]);
        if (!strncmp(name, v[i], n) && name[n] == '.')
            return 1;
    }
    return 0;
}

tune3d *tune3d_create(crane_case *c, const fz_engine *e2d, const fz_engine *start, int threads, long seed)
{
    tune3d *t = rtg_calloc(1, sizeof *t);
    if (!t)
        return NULL;
    tune_opts_default(&t->o);
    if (tune_opts_from_case(c, &t->o) != TUNE_OK) {
        fail3(t, TUNE_ERR_INPUT, "%s", crane_case_error(c));
        return t;
    }
    if (threads > 0)
        t->o.threads = threads;
    if (seed >= 0)
        t->o.seed = (unsigned)seed;
    t->w_skew = t->o.w_skew;
    t->mg = t->o.plan_margin_gantry;
    const char *mv = t->o.moves3d;
    if (!*mv) {
        crane_case_fail(c, "tune", "moves3d", "the 3D tuning needs a moves file (a moves CSV of 3D moves)");
        fail3(t, TUNE_ERR_INPUT, "%s", crane_case_error(c));
        return t;
    }
    const char *cp = crane_case_path(c), *slash = cp ? strrchr(cp, '/') : NULL;
    if (*mv == '/' || !slash)
        snprintf(t->moves_path, sizeof t->moves_path, "%s", mv);
    else
        snprintf(t->moves_path, sizeof t->moves_path, "%.*s/%s", (int)(slash - cp), cp, mv);
    plan_spec base;
    char err[1536];
    if (plan_spec_from_case(c, &base, err, sizeof err) != PLAN_OK) {
        fail3(t, TUNE_ERR_INPUT, "%s", err);
        return t;
    }
    plan_move *m = NULL;
    int nm = 0;
    plan_result pr = plan_read_moves(t->moves_path, &base, &m, &nm, err, sizeof err);
    if (pr != PLAN_OK) {
        fail3(t, pr == PLAN_ERR_NOMEM ? TUNE_ERR_NOMEM : TUNE_ERR_INPUT, "%s", err);
        return t;
    }
    if (nm > TUNE3D_MAX_MOVES) {
        rtg_free(m);
        snprintf(t->err, sizeof t->err, "%.1000s: more than %d moves", t->moves_path, TUNE3D_MAX_MOVES);
        t->status = TUNE_ERR_INPUT;
        return t;
    }
    t->nmoves = nm;
    for (int i = 0; i < nm; i++) {
        snprintf(t->names[i], sizeof t->names[i], "%s", m[i].name);
        t->specs[i] = m[i].spec;
    }
    rtg_free(m);
    char why[512];
    if (!tune_is_tracking(e2d, why, sizeof why) || (start && !tune_is_tracking(start, why, sizeof why))) {
        fail3(t, TUNE_ERR_INPUT, "not a tracking controller: %s", why);
        return t;
    }
    t->e2d = fz_engine_clone(e2d);
    t->start = fz_engine_clone(start ? start : e2d);
    t->best = t->start ? fz_engine_clone(t->start) : NULL;
    t->map = t->start ? tune_pmap_create(t->start, 1) : NULL;
    if (!t->e2d || !t->start || !t->best || !t->map) {
        fail3(t, TUNE_ERR_NOMEM, "%s", "out of memory");
        return t;
    }
    if (*tune_pmap_error(t->map)) {
        fail3(t, TUNE_ERR_INPUT, "the gantry controller's terms: %s", tune_pmap_error(t->map));
        return t;
    }
    t->nz = tune_pmap_count(t->map);
    for (int k = 0; k < t->nz && t->nsel < 256; k++) {
        char name[160];
        if (tuned_var(tune_pmap_name(t->map, k, name, sizeof name)))
            t->sel[t->nsel++] = k;
    }
    t->nthreads = t->o.threads < 1 ? 1 : t->o.threads;
    int nf = t->nmoves * t->o.nplants;
    t->z0 = rtg_calloc((size_t)t->nz + 1, sizeof(double));
    t->zbest = rtg_calloc((size_t)t->nz + 1, sizeof(double));
    t->zfull = rtg_calloc((size_t)t->nz + 1, sizeof(double));
    t->we = rtg_calloc((size_t)t->nthreads, sizeof *t->we);
    t->wg = rtg_calloc((size_t)t->nthreads, sizeof *t->wg);
    t->res = rtg_calloc((size_t)nf + 1, sizeof *t->res);
    t->rc = rtg_calloc((size_t)nf + 1, sizeof *t->rc);
    if (!t->z0 || !t->zbest || !t->zfull || !t->we || !t->wg || !t->res || !t->rc) {
        fail3(t, TUNE_ERR_NOMEM, "%s", "out of memory");
        return t;
    }
    for (int w = 0; w < t->nthreads; w++) {
        t->we[w] = fz_engine_clone(t->e2d);
        t->wg[w] = fz_engine_clone(t->start);
        if (!t->we[w] || !t->wg[w]) {
            fail3(t, TUNE_ERR_NOMEM, "%s", "out of memory");
            return t;
        }
    }
    tune_pmap_get(t->map, t->start, t->z0);
    memcpy(t->zbest, t->z0, sizeof(double) * (size_t)t->nz);
    t->J_start = t->J_best = t->eps_start = t->eps_best = NAN;
    return t;
}

tune_result tune3d_plan(tune3d *t)
{
    if (t->status < 0)
        return t->status;
    for (int i = 0; i < t->nmoves; i++) {
        char err[1536];
        tune_result q = tune_ref_plan_margin3(&t->specs[i], t->o.plan_margin, t->o.plan_margin_hoist, t->mg,
                                              &t->refs[i], err, sizeof err);
        if (q != TUNE_OK) {
            t->status = q;
            snprintf(t->err, sizeof t->err, "move %s: %s", t->names[i], err);
            return q;
        }
    }
    return TUNE_OK;
}

typedef struct fjob {
    tune3d *t;
    char err[512];
} fjob;

static void fly_task(void *user, int i, int worker)
{
    fjob *j = user;
    tune3d *t = j->t;
    int np = t->o.nplants, m = i / np, k = i % np;
    char err[512];
    t->rc[i] = tune_fly3d(t->refs[m], t->we[worker], t->wg[worker], &t->o.plants[k], &t->o.fly, NULL, NULL, &t->res[i],
                          err, sizeof err);
    if (t->rc[i] == TUNE_ERR_NOMEM || t->rc[i] == TUNE_ERR_INPUT)
        snprintf(j->err, sizeof j->err, "%s", err);
}

static double flight_J(const tune3d *t, const tune_fly_result *r, int rc)
{
    if (rc != TUNE_OK || !r->landed)
        return TUNE3D_FAIL;
    double e = fmax(fabs(r->eps_m), fabs(r->eps_y_m)) / 0.025, s = r->skew_rad / (0.24 * M_PI / 180.0);
    double tl = fmax(0.0, r->T_land / r->T_opt - 1.0) / 0.02;
    return t->o.w_eps * e * e + t->w_skew * s * s + t->o.w_time * tl * tl;
}

/* fly every training flight of the worker engines as they are: J, max |eps| */
static int eval_now(tune3d *t, double *J, double *max_eps)
{
    int nf = t->nmoves * t->o.nplants;
    fjob j = {t, ""};
    double t0 = rtg_now_s();
    rtg_parallel_for(nf, t->nthreads, fly_task, &j);
    t->eval_s += rtg_now_s() - t0;
    if (*j.err) {
        t->status = TUNE_ERR_MODEL;
        snprintf(t->err, sizeof t->err, "%s", j.err);
        for (int i = 0; i < nf; i++)
            if (t->rc[i] == TUNE_ERR_NOMEM)
                t->status = TUNE_ERR_NOMEM;
        return -1;
    }
    double s = 0.0, me = 0.0;
    for (int i = 0; i < nf; i++) {
        s += flight_J(t, &t->res[i], t->rc[i]);
        const tune_fly_result *r = &t->res[i];
        double e = t->rc[i] == TUNE_OK && r->landed ? fmax(fabs(r->eps_m), fabs(r->eps_y_m)) : HUGE_VAL;
        me = fmax(me, e);
    }
    *J = s / nf;
    *max_eps = me;
    return 0;
}

/* the gantry engine's breakpoints p (fz_engine_get_params order) into every worker */
static int set_workers(tune3d *t, const double *p)
{
    for (int w = 0; w < t->nthreads; w++)
        if (fz_engine_set_params(t->wg[w], p) != FZ_OK)
            return -1;
    return 0;
}

/* the candidate z (full logits) */
static int eval_z(tune3d *t, const double *z, double *J, double *max_eps)
{
    double *p = rtg_malloc(sizeof(double) * ((size_t)fz_engine_nparams(t->wg[0]) + 1));
    if (!p) {
        fail3(t, TUNE_ERR_NOMEM, "%s", "out of memory");
        return -1;
    }
    int ok = tune_pmap_set(t->map, t->wg[0], z) == FZ_OK;
    if (ok) {
        fz_engine_get_params(t->wg[0], p);
        ok = set_workers(t, p) == 0;
    }
    rtg_free(p);
    if (!ok) {
        *J = HUGE_VAL;
        *max_eps = HUGE_VAL;
        return 0;
    }
    return eval_now(t, J, max_eps);
}

static double f_obj3(unsigned n, const double *x, double *grad, void *data)
{
    (void)grad;
    tune3d *t = data;
    if (t->status < 0 || (t->stop && *t->stop)) {
        nlopt_force_stop(t->opt);
        return HUGE_VAL;
    }
    memcpy(t->zfull, t->z0, sizeof(double) * (size_t)t->nz);
    for (unsigned k = 0; k < n; k++)
        t->zfull[t->sel[k]] = x[k];
    double J, me;
    if (eval_z(t, t->zfull, &J, &me)) {
        nlopt_force_stop(t->opt);
        return HUGE_VAL;
    }
    t->nevals++;
    if (J < t->J_best) {
        t->J_best = J;
        t->eps_best = me;
        memcpy(t->zbest, t->zfull, sizeof(double) * (size_t)t->nz);
    }
    if (t->o.progress && t->nevals % 50 == 0)
        fprintf(stderr, "rtg tune (3D): %ld evaluations, J %.6g (start %.6g), max|eps| %.2f mm\n", t->nevals,
                t->J_best, t->J_start, 1e3 * t->eps_best);
    return J;
}

tune_result tune3d_objective(tune3d *t, const fz_engine *eg, double *J, double *max_eps)
{
    int np = fz_engine_nparams(eg);
    if (np != fz_engine_nparams(t->wg[0]))
        return fail3(t, TUNE_ERR_INPUT, "%s", "the gantry controller's structure differs from the tuned one");
    double *p = rtg_malloc(sizeof(double) * ((size_t)np + 1));
    if (!p)
        return fail3(t, TUNE_ERR_NOMEM, "%s", "out of memory");
    fz_engine_get_params(eg, p);
    int r = set_workers(t, p);
    rtg_free(p);
    if (r)
        return fail3(t, TUNE_ERR_INPUT, "%s", "the gantry controller's breakpoints do not fit");
    return eval_now(t, J, max_eps) ? t->status : TUNE_OK;
}

tune_result tune3d_run(tune3d *t)
{
    if (t->status < 0)
        return t->status;
    nlopt_srand(t->o.seed);
    double J, me;
    if (eval_z(t, t->z0, &J, &me))
        return t->status;
    t->J_start = t->J_best = J;
    t->eps_start = t->eps_best = me;
    int n = t->nsel;
    double lb[256], ub[256], x[256];
    for (int k = 0; k < n; k++) {
        lb[k] = -TUNE_Z_MAX;
        ub[k] = TUNE_Z_MAX;
        x[k] = t->z0[t->sel[k]];
    }
    t->opt = nlopt_create(NLOPT_LN_COBYLA, (unsigned)n);
    if (!t->opt)
        return fail3(t, TUNE_ERR_NOMEM, "%s", "out of memory (nlopt_create)");
    nlopt_set_lower_bounds(t->opt, lb);
    nlopt_set_upper_bounds(t->opt, ub);
    nlopt_set_min_objective(t->opt, f_obj3, t);
    nlopt_set_maxeval(t->opt, t->o.local_maxeval);
    nlopt_set_initial_step1(t->opt, 0.5);
    double fmin = 0.0;
    nlopt_result nr = nlopt_optimize(t->opt, x, &fmin);
    nlopt_destroy(t->opt);
    t->opt = NULL;
    if (t->status < 0)
        return t->status;
    if (tune_pmap_set(t->map, t->best, t->zbest) != FZ_OK)
        return fail3(t, TUNE_ERR_MODEL, "%s", "the best breakpoints do not fit the controller");
    if (t->stop && *t->stop)
        return TUNE_INTERRUPTED;
    if (nr < 0 && nr != NLOPT_FORCED_STOP && nr != NLOPT_ROUNDOFF_LIMITED) {
        snprintf(t->err, sizeof t->err, "NLopt LN_COBYLA failed (%d)", (int)nr);
        t->status = TUNE_ERR_NLOPT;
        return t->status;
    }
    return TUNE_OK;
}

tune_result tune3d_write_fll(tune3d *t, FILE *f)
{
    return fz_engine_write(t->best, f) == FZ_OK ? TUNE_OK : fail3(t, TUNE_ERR_IO, "%s", "the FLL could not be written");
}

int tune3d_fly_set(tune3d *t, const fz_engine *eg, tune_fly_result *res, const char **move, const char **plant, int max)
{
    double J, me;
    if (tune3d_objective(t, eg, &J, &me) != TUNE_OK)
        return -1;
    int nf = t->nmoves * t->o.nplants, n = nf < max ? nf : max;
    for (int i = 0; i < n; i++) {
        res[i] = t->res[i];
        if (move)
            move[i] = t->names[i / t->o.nplants];
        if (plant)
            plant[i] = t->o.plants[i % t->o.nplants].name;
    }
    return n;
}

/* a JSON number (null when not finite) */
static const char *jn(char *buf, double v)
{
    if (isfinite(v))
        snprintf(buf, 32, "%.10g", v);
    else
        snprintf(buf, 32, "null");
    return buf;
}

tune_result tune3d_write_report(tune3d *t, FILE *f)
{
    char b[6][32];
    int nf = t->nmoves * t->o.nplants;
    tune_fly_result *r = rtg_calloc((size_t)nf + 1, sizeof *r);
    const char **mv = rtg_calloc((size_t)nf + 1, sizeof *mv), **pl = rtg_calloc((size_t)nf + 1, sizeof *pl);
    if (!r || !mv || !pl) {
        rtg_free(r);
        rtg_free(mv);
        rtg_free(pl);
        return fail3(t, TUNE_ERR_NOMEM, "%s", "out of memory");
    }
    fprintf(f, "{\n  \"evaluations\": %ld,\n  \"J_start\": %s,\n  \"J_best\": %s,\n"
               "  \"max_eps_start_m\": %s,\n  \"max_eps_best_m\": %s,\n",
            t->nevals, jn(b[0], t->J_start), jn(b[1], t->J_best), jn(b[2], t->eps_start), jn(b[3], t->eps_best));
    for (int which = 0; which < 2; which++) {
        int n = tune3d_fly_set(t, which ? t->best : t->start, r, mv, pl, nf);
        if (n < 0) {
            rtg_free(r);
            rtg_free(mv);
            rtg_free(pl);
            return t->status;
        }
        fprintf(f, "  \"%s\": [\n", which ? "tuned" : "start");
        for (int i = 0; i < n; i++)
            fprintf(f,
                    "    {\"move\": \"%s\", \"plant\": \"%s\", \"landed\": %s, \"T_land\": %s, \"T_opt\": %s, "
                    "\"eps_x_m\": %s, \"eps_y_m\": %s, \"skew_deg\": %s, \"track_dev_m\": %s}%s\n",
                    mv[i], pl[i], r[i].landed ? "true" : "false", jn(b[0], r[i].T_land), jn(b[1], r[i].T_opt),
                    jn(b[2], r[i].eps_m), jn(b[3], r[i].eps_y_m), jn(b[4], r[i].skew_rad * 180.0 / M_PI),
                    jn(b[5], r[i].max_track_dev_m), i + 1 < n ? "," : "");
        fprintf(f, "  ]%s\n", which ? "" : ",");
    }
    fprintf(f, "}\n");
    rtg_free(r);
    rtg_free(mv);
    rtg_free(pl);
    return ferror(f) ? fail3(t, TUNE_ERR_IO, "%s", "the report could not be written") : TUNE_OK;
}
