/* rtg simulate CASE [--set KEY=VALUE]... [--out traj.csv] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "rtg_cli.h"

typedef struct sim_out {
    FILE *f;
} sim_out;

/* a failed write (full disk) stops the run: its end would be lost anyway */
static int write_row(void *user, const crane_sample *smp)
{
    sim_out *o = user;
    crane_csv_row(o->f, smp);
    return ferror(o->f) != 0;
}

/* [crane] model = cables: the same columns plus the four cable tensions */
static int write_cables_row(void *user, const crane_cables_sample *smp)
{
    sim_out *o = user;
    crane_cables_csv_row(o->f, smp);
    return ferror(o->f) != 0;
}

int cmd_simulate(int argc, char **argv)
{
    const char *out_path = NULL;
    const rtg_opt opts[] = {{"--out", NULL, &out_path, NULL}, {NULL, NULL, NULL, NULL}};
    rtg_args a;
    int rc0 = rtg_parse_args("simulate", argc, argv, opts, 1, &a);
    if (rc0) return rc0;
    if (a.npos < 1) {
        rtg_args_free(&a);
        return rtg_fail(RTG_EXIT_USAGE, "simulate: missing CASE (usage: %s)", rtg_usage("simulate"));
    }
    const char *case_path = a.pos[0];
    crane_case *c = crane_case_load(case_path, a.nset, a.sets);
    rtg_args_free(&a);
    if (!c) return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    if (!crane_case_status(c)) crane_case_check_unused(c);
    int bad = rtg_case_failed(c);
    if (bad) {
        crane_case_free(c);
        return bad;
    }
    rtg_motion_note(c);
    const int cables = crane_case_params(c)->kind == CRANE_MODEL_CABLES;
    char err[1024] = "";
    rtg_out out = {0};
    /* the CSV: --out FILE, or standard output ("-" or no --out) */
    if (rtg_out_open(&out, out_path ? out_path : "-", err, sizeof err)) {
        crane_case_free(c);
        return rtg_fail(RTG_EXIT_USAGE, "simulate: --out %s", err);
    }
    sim_out so = {out.f};
    crane_result rc;
    if (cables) {
        crane_cables_csv_header(so.f);
        rc = crane_cables_simulate_case(c, write_cables_row, &so, err, sizeof err, NULL);
    } else {
        crane_csv_header(so.f);
        rc = crane_simulate_case(c, write_row, &so, err, sizeof err);
    }
    crane_case_free(c);
    if (ferror(so.f)) { /* the write failed (and stopped the run) */
        rtg_out_commit(&out, err, sizeof err);
        return rtg_fail(RTG_EXIT_FAIL, "simulate: %s", err);
    }
    if (rc) {
        rtg_out_abort(&out);
        return rtg_fail(rc == CRANE_ERR_INPUT ? RTG_EXIT_USAGE : RTG_EXIT_FAIL, "simulate %s: %s", case_path, err);
    }
    if (rtg_out_commit(&out, err, sizeof err)) return rtg_fail(RTG_EXIT_FAIL, "simulate: %s", err);
    return RTG_EXIT_OK;
}
