/* rtg fuzzy CASE [--fis controller.fll] [--set ...] [--out traj.csv] [--json summary.json]
 *
 * Fly the case's [move] (thesis ch. 7) with a fuzzy controller on the
 * case's [plant] (absent: the model itself), through the flight core: the
 * shipped thesis controller (cases/thesis.fll, compiled in) unless --fis
 * names another FLL file. A thesis-style controller (outputs aT, al) flies
 * by feedback; a tracking controller (tuner/tune.h: outputs dT dS dl, e.g.
 * cases/tuned.fll) flies the move's plan, made at the tuner's authority
 * margins ([tune] plan_margin, plan_margin_hoist), and the JSON then also
 * reports max_track_dev_m, T_plan (the reference's T) and T_opt (the move's
 * time optimum). Exit 0 when the spreader lands within [move]
 * landing_tolerance, 1 when it does not (or does not land), 2 for bad input
 * (case, key, FLL: "file:line: what is wrong"). The summary JSON goes to
 * --json, or to standard output. */
#include <math.h>
#include <stdio.h>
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

static void write_json(FILE *f, const fz_fly_result *r, const char *fis, const char *plant, double d0, int tracking,
                       int d3)
{
    rtg_json j;
    rtg_json_init(&j, f);
    rtg_json_object(&j, NULL);
    if (tracking) {
        rtg_json_num(&j, "max_track_dev_m", r->max_track_dev_m, 9);
        rtg_json_fixed(&j, "T_plan", r->T_plan, 6);
        rtg_json_fixed(&j, "T_opt", r->T_opt, 6);
    }
    rtg_json_bool(&j, "landed", r->landed);
    rtg_json_bool(&j, "within_tolerance", r->within);
    rtg_json_fixed(&j, "T_land", r->T_land, 6);
    rtg_json_num(&j, "eps_m", r->landed ? r->eps_m : NAN, 9);
    rtg_json_num(&j, "v_land_m_s", r->landed ? r->v_land_m_s : NAN, 9);
    rtg_json_num(&j, "u_land_m_s", r->landed ? r->u_land_m_s : NAN, 9);
    if (d3) { /* a 3D move (issue 17): the 3D controller's landing across the beam and skew */
        rtg_json_num(&j, "eps_y_m", r->landed ? r->eps_y_m : NAN, 9);
        rtg_json_num(&j, "skew_land_deg", r->landed ? r->skew_rad * 180.0 / M_PI : NAN, 9);
        rtg_json_bool(&j, "within_3d", r->within3);
    }
    rtg_json_num(&j, "d0", d0, 9);
    rtg_json_str(&j, "controller", fis);
    rtg_json_str(&j, "plant", plant);
    rtg_json_num(&j, "max_abs_aT", r->max_abs_aT, 9);
    rtg_json_num(&j, "max_abs_vT", r->max_abs_vT, 9);
    rtg_json_num(&j, "max_abs_al", r->max_abs_al, 9);
    rtg_json_num(&j, "max_abs_vl", r->max_abs_vl, 9);
    rtg_json_num(&j, "min_l", r->min_l, 9);
    rtg_json_num(&j, "max_l", r->max_l, 9);
    rtg_json_end(&j);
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
    tune_setup setup;
    if (!crane_case_status(c) && tune_setup_from_case(c, &setup) == TUNE_OK) {
        const fz_fly_opts *fo = &setup.fly.fly;
        double rows = fo->t_max / (fo->dt_out > 0.0 ? fo->dt_out : fo->control_period) + 2.0;
        if (out_path)
            crane_case_check_output(c, "fuzzy", "dt_out", rows, 16);
        if (!crane_case_status(c))
            crane_case_check_unused(c);
        if (!crane_case_status(c) && setup.spec.print_level > 0 && (!json_path || !strcmp(json_path, "-")))
            crane_case_fail(c, "plan", "print_level",
                            "%d would mix Ipopt's log into the JSON summary on standard output: give --json FILE or 0",
                            setup.spec.print_level);
    }
    int bad = rtg_case_failed(c);
    double d0 = crane_case_move(c)->d0;
    crane_case_free(c);
    if (bad)
        return bad;
    fz_engine *e = fis ? fz_engine_load(fis) : fz_engine_parse(fz_thesis_fll(), "cases/thesis.fll (built in)");
    if (!e || fz_engine_status(e) != FZ_OK) {
        int code = e ? rtg_exit_status(RTG_MOD_FUZZY, fz_engine_status(e)) : RTG_EXIT_FAIL;
        rtg_fail(code, "%s", e ? fz_engine_error(e) : "out of memory");
        fz_engine_free(e);
        return code;
    }
    int tracking = tune_is_tracking(e, NULL, 0);
    if (!tracking && plan_is_3d(&setup.spec)) {
        /* the thesis's controller knows the trolley and the hoist only */
        fz_engine_free(e);
        return rtg_fail(RTG_EXIT_USAGE,
                        "fuzzy %s: the move drives the gantry or its yaw ([move] gantry_d0, target_y, "
                        "theta_v_end_deg), and the thesis controller flies trolley and hoist only: give "
                        "--fis cases/tuned_noreplan.fll (the tracking controller flies 3D moves)",
                        case_path);
    }
    char err[1024] = "";
    rtg_out out = {0}, js = {0};
    if (out_path && rtg_out_open(&out, out_path, err, sizeof err)) {
        fz_engine_free(e);
        return rtg_fail(RTG_EXIT_USAGE, "%s", err);
    }
    if (json_path && rtg_out_open(&js, json_path, err, sizeof err)) {
        if (out_path)
            rtg_out_abort(&out);
        fz_engine_free(e);
        return rtg_fail(RTG_EXIT_USAGE, "%s", err);
    }
    if (out_path)
        crane_csv_header(out.f);
    fz_fly_result r;
    tune_result rc = tune_fly_move(&setup, NAN, e, NULL, NULL, out_path ? write_row : NULL, out_path ? out.f : NULL,
                                   &r, NULL, err, sizeof err);
    fz_engine_free(e);
    if (rc != TUNE_OK) {
        if (out_path)
            rtg_out_abort(&out);
        if (json_path)
            rtg_out_abort(&js);
        return rtg_fail(rtg_exit_status(RTG_MOD_TUNE, rc), "fuzzy %s: %s", case_path, err);
    }
    const char *fisname = fis ? fis : "thesis (built in)";
    int d3 = tracking && plan_is_3d(&setup.spec);
    write_json(json_path ? js.f : stdout, &r, fisname, setup.plant.name, d0, tracking, d3);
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
                        1e3 * r.eps_m, 1e3 * setup.task.landing_tolerance);
    if (d3 && !r.within3)
        return rtg_fail(RTG_EXIT_FAIL, "fuzzy %s: landed %.1f mm off the container across the beam, skew %.3f deg "
                                       "(tolerances %.1f mm, 0.24 deg)",
                        case_path, 1e3 * r.eps_y_m, r.skew_rad * 180.0 / M_PI, 1e3 * setup.task.landing_tolerance);
    return RTG_EXIT_OK;
}
