/* rtg plan CASE [--set KEY=VALUE]... [--out plan.csv] [--json summary.json] [--case-out replay.ini]
 *
 * Plans the case's [move] (planner/plan.h) and writes the trajectory CSV
 * (standard output without --out), the JSON summary and the replay case.
 * Exit 0: optimal plan, verified; 1: infeasible move, solver failure or
 * failed verification (the reason on stderr; a --json summary still records
 * the failure, no CSV or replay case is written); 2: bad input. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "plan.h"
#include "rtg_cli.h"

static int exit_code(plan_result r)
{
    if (r == PLAN_OPTIMAL) return RTG_EXIT_OK;
    return r == PLAN_ERR_INPUT ? RTG_EXIT_USAGE : RTG_EXIT_FAIL;
}

int cmd_plan(int argc, char **argv)
{
    const char *out_path = NULL, *json_path = NULL, *case_out = NULL;
    const rtg_opt opts[] = {{"--out", NULL, &out_path, NULL}, {"--json", NULL, &json_path, NULL},
                            {"--case-out", NULL, &case_out, NULL}, {NULL, NULL, NULL, NULL}};
    rtg_args a;
    int rc0 = rtg_parse_args("plan", argc, argv, opts, 1, &a);
    if (rc0) return rc0;
    if (a.npos < 1) {
        rtg_args_free(&a);
        return rtg_fail(RTG_EXIT_USAGE, "plan: missing CASE (usage: %s)", rtg_usage("plan"));
    }
    const char *case_path = a.pos[0];
    crane_case *c = crane_case_load(case_path, a.nset, a.sets);
    rtg_args_free(&a);
    if (!c) return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    plan_spec spec;
    char err[1024] = "";
    if (crane_case_status(c) == CRANE_OK && plan_spec_from_case(c, &spec, err, sizeof err) == PLAN_OK)
        crane_case_check_unused(c);
    int bad = rtg_case_failed(c);
    if (bad) {
        crane_case_free(c);
        return bad;
    }
    if (crane_case_params(c)->kind != CRANE_MODEL_MCM) {
        crane_case_free(c);
        return rtg_fail(RTG_EXIT_USAGE, "%s: the planner needs [crane] model = mcm", case_path);
    }
    const int csv_on_stdout = !out_path || !strcmp(out_path, "-");
    if (spec.print_level > 0 && (csv_on_stdout || (json_path && !strcmp(json_path, "-")) ||
                                 (case_out && !strcmp(case_out, "-")))) {
        crane_case_fail(c, "plan", "print_level",
                        "%d would mix Ipopt's log (printed on standard output) into the output going there: "
                        "give --out FILE (and no '-' output) or print_level = 0", spec.print_level);
        bad = rtg_case_failed(c);
        crane_case_free(c);
        return bad;
    }
    crane_case_free(c);

    /* every output is opened (its temporary made) before the job: a bad
     * path costs nothing; the summary is always written (it records a
     * failure too), the plan and the replay case only when optimal */
    rtg_out oj = {0}, oc = {0}, ov = {0};
    if (json_path && rtg_out_open(&oj, json_path, err, sizeof err))
        return rtg_fail(RTG_EXIT_USAGE, "plan: --json %s", err);
    if (case_out && rtg_out_open(&oc, case_out, err, sizeof err)) {
        if (json_path) rtg_out_abort(&oj);
        return rtg_fail(RTG_EXIT_USAGE, "plan: --case-out %s", err);
    }
    if (rtg_out_open(&ov, out_path ? out_path : "-", err, sizeof err)) {
        if (json_path) rtg_out_abort(&oj);
        if (case_out) rtg_out_abort(&oc);
        return rtg_fail(RTG_EXIT_USAGE, "plan: --out %s", err);
    }

    plan *p = plan_create(&spec);
    if (!p) {
        if (json_path) rtg_out_abort(&oj);
        if (case_out) rtg_out_abort(&oc);
        rtg_out_abort(&ov);
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }
    plan_result r = plan_status(p);
    if (r == PLAN_OPTIMAL) r = plan_solve(p);
    int code = exit_code(r);
    if (r == PLAN_OPTIMAL)
        fprintf(stderr, "rtg plan: optimal: T = %.4f s (T_rigid = %.4f s), residual sway %.2g m, misalignment %.2g m, "
                        "%d iterations, %.3f s\n",
                plan_get_T(p), plan_get_T_rigid(p), plan_get_residual_sway(p), plan_get_misalignment(p),
                plan_get_iterations(p), plan_get_solve_seconds(p));
    char note[512];
    if (r == PLAN_OPTIMAL && plan_skew_note(p, note, sizeof note))
        fprintf(stderr, "rtg plan: note: %s\n", note);
    if (r != PLAN_OPTIMAL)
        rtg_fail(code, "plan %s: %s", case_path, plan_error(p));

    if (json_path) {
        plan_write_json(p, oj.f, NULL);
        if (rtg_out_commit(&oj, err, sizeof err)) code = rtg_fail(RTG_EXIT_FAIL, "plan: --json %s", err);
    }
    if (case_out) {
        if (r == PLAN_OPTIMAL) {
            plan_write_case(p, oc.f);
            if (rtg_out_commit(&oc, err, sizeof err)) code = rtg_fail(RTG_EXIT_FAIL, "plan: --case-out %s", err);
        } else {
            rtg_out_abort(&oc);
        }
    }
    if (r == PLAN_OPTIMAL) {
        plan_result w = plan_write_csv(p, ov.f);
        if (w != PLAN_OPTIMAL) {
            rtg_out_abort(&ov);
            code = rtg_fail(RTG_EXIT_FAIL, "plan: %s", plan_error(p));
        } else if (rtg_out_commit(&ov, err, sizeof err)) {
            code = rtg_fail(RTG_EXIT_FAIL, "plan: --out %s", err);
        }
    } else {
        rtg_out_abort(&ov);
    }
    plan_free(p);
    return code;
}
