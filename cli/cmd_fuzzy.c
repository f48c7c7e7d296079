/* rtg fuzzy CASE [--fis controller.fll] [--set ...] [--out traj.csv] [--json summary.json]
 *
 * Fly the case's [move] (thesis ch. 7) with a fuzzy controller: the shipped
 * thesis controller (cases/thesis.fll, compiled in) unless --fis names
 * another compatible FLL file. Exit 0 when the spreader lands within
 * [move] landing_tolerance, 1 when it does not (or does not land), 2 for bad
 * input (case, key, FLL: "file:line: what is wrong"). The summary JSON goes
 * to --json, or to standard output.
 * A tracking controller (tuner/tune.h: outputs dT dS dl, e.g. cases/tuned.fll)
 * is given the planner's time-optimal move (the case's [move] and [plan])
 * as its reference and flown by the tuner's tracking loop. The reference is
 * planned with the tuner's authority margin ([tune] plan_margin, default
 * 0.9, and plan_margin_hoist, default 1: the limits the tuner planned its
 * references with); the JSON then also reports max_track_dev_m, T_plan (the
 * reference's T, the landing time's base) and T_opt (the true time optimum
 * of the move, planned at the full limits). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "fuzzy.h"
#include "plan.h"
#include "rtg_cli.h"
#include "tune.h"

static int write_row(void *user, double t, const double *x, const double *u, const double *p_s)
{
    crane_sample smp;
    smp.t = t;
    memcpy(smp.x, x, sizeof smp.x);
    memcpy(smp.u, u, sizeof smp.u);
    memcpy(smp.p_s, p_s, sizeof smp.p_s);
    crane_csv_row(user, &smp);
    return 0;
}

static void write_json(FILE *f, const fz_fly_result *r, const char *fis, double d0, const tune_fly_result *tr)
{
    if (tr)
        fprintf(f, "{\n  \"max_track_dev_m\": %.9g,\n  \"T_plan\": %.6f,\n  \"T_opt\": %.6f,", tr->max_track_dev_m,
                tr->T_plan, tr->T_opt);
    fprintf(f,
            "%s\n  \"landed\": %s,\n  \"within_tolerance\": %s,\n  \"T_land\": %.6f,\n  \"eps_m\": %.9g,\n"
            "  \"v_land_m_s\": %.9g,\n  \"u_land_m_s\": %.9g,\n  \"d0\": %.9g,\n  \"controller\": \"%s\",\n"
            "  \"max_abs_aT\": %.9g,\n  \"max_abs_vT\": %.9g,\n  \"max_abs_al\": %.9g,\n  \"max_abs_vl\": %.9g,\n"
            "  \"min_l\": %.9g,\n  \"max_l\": %.9g\n}\n",
            tr ? "" : "{", r->landed ? "true" : "false", r->within ? "true" : "false", r->T_land, r->eps_m, r->v_land_m_s,
            r->u_land_m_s, d0, fis, r->max_abs_aT, r->max_abs_vT, r->max_abs_al, r->max_abs_vl, r->min_l, r->max_l);
}

int cmd_fuzzy(int argc, char **argv)
{
    const char *fis = NULL, *out_path = NULL, *json_path = NULL;
    const rtg_opt optv[] = {{"--fis", NULL, &fis, NULL}, {"--out", NULL, &out_path, NULL},
                            {"--json", NULL, &json_path, NULL}, {NULL, NULL, NULL, NULL}};
    rtg_args a;
    int rc0 = rtg_parse_args("fuzzy", argc, argv, optv, 1, &a);
    if (rc0)
        return rc0;
    if (a.npos < 1) {
        rtg_args_free(&a);
        return rtg_fail(RTG_EXIT_USAGE, "fuzzy: missing CASE (usage: %s)", rtg_usage("fuzzy"));
    }
    const char *case_path = a.pos[0];
    crane_case *c = crane_case_load(case_path, a.nset, a.sets);
    rtg_args_free(&a);
    if (!c)
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    fz_fly_opts opts;
    fz_engine *e = NULL;
    int tracking = 0;
    plan_spec pspec;
    tune_opts topt;
    tune_opts_default(&topt);
    char err[1024] = "";
    if (!crane_case_status(c) && !fz_fly_opts_from_case(c, &opts)) {
        /* a tracking controller flies the planned move: the planner reads [plan] */
        if (fis && (e = fz_engine_load(fis)) && fz_engine_status(e) == FZ_OK && tune_is_tracking(e, NULL, 0)) {
            tracking = 1;
            if (plan_spec_from_case(c, &pspec, err, sizeof err) != PLAN_OK && !crane_case_status(c))
                crane_case_fail(c, "plan", "segments", "%s", err);
            /* the tuner's [tune] options (checked; plan_margin and plan_margin_hoist used) */
            if (!crane_case_status(c))
                tune_opts_from_case(c, &topt);
        }
        if (!crane_case_status(c))
            crane_case_check_unused(c);
    }
    int bad = rtg_case_failed(c);
    if (bad) {
        fz_engine_free(e);
        crane_case_free(c);
        return bad;
    }
    if (!e)
        e = fis ? fz_engine_load(fis) : fz_engine_parse(fz_thesis_fll(), "cases/thesis.fll (built in)");
    if (!e || fz_engine_status(e) != FZ_OK) {
        int code = !e || fz_engine_status(e) == FZ_ERR_NOMEM ? RTG_EXIT_FAIL : RTG_EXIT_USAGE;
        rtg_fail(code, "%s", e ? fz_engine_error(e) : "out of memory");
        fz_engine_free(e);
        crane_case_free(c);
        return code;
    }
    rtg_out out = {0}, js = {0};
    if (out_path && rtg_out_open(&out, out_path, err, sizeof err)) {
        fz_engine_free(e);
        crane_case_free(c);
        return rtg_fail(RTG_EXIT_USAGE, "%s", err);
    }
    if (json_path && rtg_out_open(&js, json_path, err, sizeof err)) {
        if (out_path)
            rtg_out_abort(&out);
        fz_engine_free(e);
        crane_case_free(c);
        return rtg_fail(RTG_EXIT_USAGE, "%s", err);
    }
    if (out_path)
        crane_csv_header(out.f);
    fz_fly_result r;
    tune_fly_result tr;
    fz_result rc;
    if (tracking) {
        /* plan the reference, fly it with the tracking loop (tuner/track.c) */
        tune_fly_opts to;
        tune_fly_opts_default(&to);
        to.control_period = opts.control_period;
        tune_ref *ref = NULL;
        tune_result q = tune_ref_plan_margin(&pspec, topt.plan_margin, topt.plan_margin_hoist, &ref, err, sizeof err);
        if (q == TUNE_OK && isnan(tune_ref_T_true(ref))) {
            tune_ref *opt = NULL; /* the true time optimum, for the report */
            q = tune_ref_plan(&pspec, &opt, err, sizeof err);
            if (q == TUNE_OK)
                tune_ref_set_T_true(ref, tune_ref_T(opt));
            tune_ref_free(opt);
        }
        if (q == TUNE_OK)
            q = tune_fly(ref, e, NULL, &to, out_path ? write_row : NULL, out_path ? out.f : NULL, &tr, err, sizeof err);
        tune_ref_free(ref);
        rc = q == TUNE_OK ? FZ_OK : q == TUNE_ERR_INPUT ? FZ_ERR_INPUT : q == TUNE_ERR_NOMEM ? FZ_ERR_NOMEM : FZ_ERR_MODEL;
        memset(&r, 0, sizeof r);
        r.landed = tr.landed;
        r.within = tr.within;
        r.T_land = tr.T_land;
        r.eps_m = tr.eps_m;
        r.v_land_m_s = tr.v_land_m_s;
        r.u_land_m_s = tr.u_land_m_s;
        r.max_abs_aT = tr.max_abs_aT;
        r.max_abs_vT = tr.max_abs_vT;
        r.max_abs_al = tr.max_abs_al;
        r.max_abs_vl = tr.max_abs_vl;
        r.min_l = tr.min_l;
        r.max_l = tr.max_l;
        r.nperiods = tr.nperiods;
    } else {
        rc = fz_fly(c, e, &opts, out_path ? write_row : NULL, out_path ? out.f : NULL, &r, err, sizeof err);
    }
    double d0 = crane_case_move(c)->d0, tol = crane_case_move(c)->landing_tolerance;
    fz_engine_free(e);
    crane_case_free(c);
    if (rc != FZ_OK) {
        if (out_path)
            rtg_out_abort(&out);
        if (json_path)
            rtg_out_abort(&js);
        return rtg_fail(rc == FZ_ERR_INPUT ? RTG_EXIT_USAGE : RTG_EXIT_FAIL, "fuzzy %s: %s", case_path, err);
    }
    const char *fisname = fis ? fis : "thesis (built in)";
    if (json_path)
        write_json(js.f, &r, fisname, d0, tracking ? &tr : NULL);
    else
        write_json(stdout, &r, fisname, d0, tracking ? &tr : NULL);
    if (out_path && rtg_out_commit(&out, err, sizeof err)) {
        if (json_path)
            rtg_out_abort(&js);
        return rtg_fail(RTG_EXIT_FAIL, "%s", err);
    }
    if (json_path && rtg_out_commit(&js, err, sizeof err))
        return rtg_fail(RTG_EXIT_FAIL, "%s", err);
    if (!r.landed)
        return rtg_fail(RTG_EXIT_FAIL, "fuzzy %s: the spreader did not land within t_max", case_path);
    if (!r.within)
        return rtg_fail(RTG_EXIT_FAIL, "fuzzy %s: landed %.1f mm off the container (tolerance %.1f mm)", case_path,
                        1e3 * r.eps_m, 1e3 * tol);
    return RTG_EXIT_OK;
}
