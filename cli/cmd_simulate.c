/* rtg simulate CASE [--set KEY=VALUE]... [--out traj.csv] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "rtg_cli.h"

typedef struct sim_out {
    FILE *f;
} sim_out;

static int write_row(void *user, const crane_sample *smp)
{
    sim_out *o = user;
    crane_csv_row(o->f, smp);
    return 0;
}

/* [crane] model = cables: the same columns plus the four cable tensions */
static int write_cables_row(void *user, const crane_cables_sample *smp)
{
    sim_out *o = user;
    crane_cables_csv_row(o->f, smp);
    return 0;
}

int cmd_simulate(int argc, char **argv)
{
    const char *case_path = NULL, *out_path = NULL;
    const char **sets = calloc((size_t)argc, sizeof *sets);
    int nset = 0;
    if (!sets) return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--set") && i + 1 < argc) sets[nset++] = argv[++i];
        else if (!strncmp(argv[i], "--set=", 6)) sets[nset++] = argv[i] + 6;
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) out_path = argv[++i];
        else if (argv[i][0] == '-' && argv[i][1]) {
            free(sets);
            return rtg_fail(RTG_EXIT_USAGE, "simulate: unknown or incomplete option '%s' (see rtg help simulate)", argv[i]);
        } else if (!case_path) case_path = argv[i];
        else {
            free(sets);
            return rtg_fail(RTG_EXIT_USAGE, "simulate: unexpected argument '%s'", argv[i]);
        }
    }
    if (!case_path) {
        free(sets);
        return rtg_fail(RTG_EXIT_USAGE, "simulate: missing CASE (usage: rtg simulate CASE [--set KEY=VALUE]... [--out traj.csv])");
    }
    crane_case *c = crane_case_load(case_path, nset, sets);
    free(sets);
    if (!c) return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    if (!crane_case_status(c)) crane_case_check_unused(c);
    if (crane_case_status(c)) {
        int code = crane_case_status(c) == CRANE_ERR_NOMEM ? RTG_EXIT_FAIL : RTG_EXIT_USAGE;
        rtg_fail(code, "%s", crane_case_error(c));
        crane_case_free(c);
        return code;
    }
    const int cables = crane_case_params(c)->kind == CRANE_MODEL_CABLES;
    char err[1024] = "";
    crane_out out = {0};
    sim_out so = {stdout};
    if (out_path) {
        if (crane_out_open(&out, out_path, err, sizeof err)) {
            crane_case_free(c);
            return rtg_fail(RTG_EXIT_USAGE, "%s", err);
        }
        so.f = out.f;
    }
    crane_result rc;
    if (cables) {
        crane_cables_csv_header(so.f);
        rc = crane_cables_simulate_case(c, write_cables_row, &so, err, sizeof err, NULL);
    } else {
        crane_csv_header(so.f);
        rc = crane_simulate_case(c, write_row, &so, err, sizeof err);
    }
    crane_case_free(c);
    if (rc) {
        if (out_path) crane_out_abort(&out);
        return rtg_fail(rc == CRANE_ERR_INPUT ? RTG_EXIT_USAGE : RTG_EXIT_FAIL, "simulate %s: %s", case_path, err);
    }
    if (out_path && crane_out_commit(&out, err, sizeof err)) return rtg_fail(RTG_EXIT_FAIL, "%s", err);
    return RTG_EXIT_OK;
}
