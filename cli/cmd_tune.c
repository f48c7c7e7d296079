/* rtg tune CASE [--d0 LIST] [--out tuned.fll] [--json report.json] [--seed N] [-j N]
 *              [--fis start.fll] [--starts-out PREFIX] [--set KEY=VALUE]...
 *
 * Tune the tracking controller (tuner/tune.h) on the case's crane and move:
 * plan the training moves (--d0, default [tune] d0 or 3,5,7,9,12,15) and
 * the validation moves ([tune] validation), run NLopt GN_ISRES then
 * LN_COBYLA over the membership breakpoints, write the tuned controller as
 * FLL (--out, default tuned.fll) and the JSON report (--json). --fis resumes
 * from a controller (a previous run's FLL); -j runs the flights of an
 * evaluation on N threads; --seed makes the run repeatable. Progress goes
 * to stderr (a line updated in place on a terminal, one line per 100
 * evaluations otherwise). SIGINT/SIGTERM stop the run at the next
 * evaluation; the best controller so far and its report are still written
 * (atomically). --starts-out PREFIX writes every start's controller of a
 * multi-start ([tune] starts) as PREFIX0.fll, PREFIX1.fll, ... (the kept
 * one is --out's, byte for byte). Exit: 0 the controller (and report) were written, also
 * after an interruption, and the tuned controller meets the requirements
 * (tune_check: validation moves tracked within 25 mm, landed within 25 mm
 * and 2% of the reference plan's T; every robustness plant landed within
 * 25 mm; the training constraint max |eps| <= 25 mm); 1 the run failed
 * (planning, model, NLopt) or the tuned controller misses a requirement
 * (then the controller and report are still written, and stderr lists the
 * misses); 2 bad input. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"
#include "fuzzy.h"
#include "rtg_cli.h"
#include "tune.h"

static volatile sig_atomic_t stop_flag = 0;

static void on_stop(int sig)
{
    (void)sig;
    stop_flag = 1;
}

static int exit_of(tune_result r) { return rtg_exit_status(RTG_MOD_TUNE, r); }

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

/* the outputs (cli/args.c's rtg_output_write) */
static const char *write_fll(void *t, FILE *f)
{
    return tune_write_fll(t, f) == TUNE_OK ? NULL : tune_error(t);
}
typedef struct start_out {
    tune *t;
    int k;
} start_out;
static const char *write_start_fll(void *ctx, FILE *f)
{
    start_out *so = ctx;
    return tune_write_start_fll(so->t, so->k, f) == TUNE_OK ? NULL : tune_error(so->t);
}
static const char *write_report(void *t, FILE *f)
{
    return tune_write_report(t, f) == TUNE_OK ? NULL : tune_error(t);
}

int cmd_tune(int argc, char **argv)
{
    static const char default_out[] = "tuned.fll";
    const char *out_path = default_out, *json_path = NULL, *fis = NULL, *d0_list = NULL;
    const char *seed_s = NULL, *jobs_s = NULL, *starts_out = NULL;
    const rtg_opt opts[] = {{"--d0", NULL, &d0_list, NULL},   {"--out", NULL, &out_path, NULL},
                            {"--json", NULL, &json_path, NULL}, {"--seed", NULL, &seed_s, NULL},
                            {"--jobs", "-j", &jobs_s, NULL},    {"--fis", NULL, &fis, NULL},
                            {"--starts-out", NULL, &starts_out, NULL}, {NULL, NULL, NULL, NULL}};
    rtg_args a;
    int rc0 = rtg_parse_args("tune", argc, argv, opts, 1, &a);
    if (rc0)
        return rc0;
    if (a.npos < 1) {
        rtg_args_free(&a);
        return rtg_fail(RTG_EXIT_USAGE, "tune: missing CASE (usage: %s)", rtg_usage("tune"));
    }
    const char *case_path = a.pos[0];
    tune_opts o;
    tune_opts_default(&o);
    char err[1024] = "";
    int seed = 0, jobs = 0;
    if (seed_s && parse_int(seed_s, 0, 2147483647, &seed)) {
        rtg_args_free(&a);
        return rtg_fail(RTG_EXIT_USAGE, "tune: --seed needs an integer >= 0, got '%s'", seed_s);
    }
    if (jobs_s && rtg_parse_jobs("tune", jobs_s, &jobs)) {
        rtg_args_free(&a);
        return RTG_EXIT_USAGE;
    }
    crane_case *c = crane_case_load(case_path, a.nset, a.sets);
    rtg_args_free(&a);
    if (!c)
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    /* issue 17: a case with 3D training moves tunes the 3D controller's gantry and yaw engine */
    if (!crane_case_status(c) && crane_case_given(c, "tune", "moves3d")) {
        if (d0_list) {
            crane_case_free(c);
            return rtg_fail(RTG_EXIT_USAGE, "tune: --d0 is not used with [tune] moves3d (the moves file gives the moves)");
        }
        return cmd_tune3d(c, case_path, fis, out_path == default_out ? "tuned3d.fll" : out_path, json_path,
                          seed_s ? seed : -1, jobs_s ? jobs : 0);
    }
    if (!crane_case_status(c))
        tune_opts_from_case(c, &o);
    if (!crane_case_status(c) && d0_list) {
        o.nd0 = tune_parse_list(d0_list, o.d0, TUNE_MAX_MOVES, err, sizeof err);
        if (o.nd0 < 0) {
            crane_case_free(c);
            return rtg_fail(RTG_EXIT_USAGE, "tune: --d0: %s", err);
        }
    }
    if (seed_s)
        o.seed = (unsigned)seed;
    if (jobs_s)
        o.threads = jobs;
    o.progress = isatty(2) ? 2 : 1;
    fz_engine *start = NULL;
    if (!crane_case_status(c) && fis) {
        start = fz_engine_load(fis);
        if (!start || fz_engine_status(start) != FZ_OK) {
            int code = start ? rtg_exit_status(RTG_MOD_FUZZY, fz_engine_status(start)) : RTG_EXIT_FAIL;
            rtg_fail(code, "%s", start ? fz_engine_error(start) : "out of memory");
            fz_engine_free(start);
            crane_case_free(c);
            return code;
        }
    }
    tune *t = NULL;
    if (!crane_case_status(c)) {
        t = tune_create(c, &o, start); /* reads [plan] through the planner */
        if (!t) {
            fz_engine_free(start);
            crane_case_free(c);
            return rtg_fail(RTG_EXIT_FAIL, "out of memory");
        }
        if (tune_status(t) >= 0)
            crane_case_check_unused(c);
        const plan_spec *ps = tune_status(t) >= 0 ? tune_spec(t) : NULL;
        if (ps && ps->print_level > 0 && !crane_case_status(c))
            crane_case_fail(c, "plan", "print_level",
                            "%d would mix Ipopt's log into rtg tune's progress on standard output: give 0",
                            ps->print_level);
    }
    fz_engine_free(start);
    int bad = rtg_case_failed(c);
    if (bad) {
        tune_free(t);
        crane_case_free(c);
        return bad;
    }
    crane_case_free(c);
    if (tune_status(t) < 0) {
        int code = exit_of(tune_status(t));
        rtg_fail(code, "tune %s: %s", case_path, tune_error(t));
        tune_free(t);
        return code;
    }
    /* the outputs must be writable (and distinct, and no input) before a long run starts */
    {
        const char *outs[] = {out_path, json_path};
        int bad_out = rtg_outputs_check(outs, 2);
        if (bad_out) {
            tune_free(t);
            return bad_out;
        }
    }

    rtg_on_signals(on_stop, 0); /* SIGHUP keeps the cleanup of the temporary files */
    tune_set_stop_flag(t, &stop_flag);

    fprintf(stderr, "rtg tune: planning %d training and %d validation moves\n", o.nd0, o.nval);
    tune_result r = tune_plan(t);
    if (r == TUNE_OK)
        r = tune_run(t);
    if (r < 0) {
        int code = exit_of(r);
        rtg_fail(code, "tune %s: %s", case_path, tune_error(t));
        tune_free(t);
        return code;
    }
    /* write: signals now only end the process after the files are complete */
    int code = rtg_output_write(out_path, "tune", NULL, write_fll, t);
    if (code == RTG_EXIT_OK && json_path)
        code = rtg_output_write(json_path, "tune", "report", write_report, t);
    for (int k = 0; code == RTG_EXIT_OK && starts_out && k < tune_starts_run(t); k++) {
        char path[4096];
        snprintf(path, sizeof path, "%s%d.fll", starts_out, k);
        start_out so = {t, k};
        code = rtg_output_write(path, "tune", "start controller", write_start_fll, &so);
    }
    fprintf(stderr,
            "rtg tune: %s: J %.6g -> %.6g, training max|eps| %.2f -> %.2f mm after %ld evaluations (%.1f ms each); "
            "wrote %s%s%s\n",
            tune_result_to_string(r), tune_start_objective(t), tune_best_objective(t), 1e3 * tune_start_max_eps(t),
            1e3 * tune_best_max_eps(t), tune_evaluations(t),
            1e3 * tune_seconds_per_eval(t), out_path, json_path ? " and " : "", json_path ? json_path : "");
    if (code == RTG_EXIT_OK) {
        /* the goal: the requirements of the validation and robustness flights */
        tune_check_result cr;
        if (tune_check(t, tune_best(t), &cr))
            code = rtg_fail(RTG_EXIT_FAIL, "tune: checking the tuned controller: %s", tune_error(t));
        else if (!cr.met)
            code = rtg_fail(RTG_EXIT_FAIL,
                            "tune: the tuned controller misses %d validation, %d robustness and %d training "
                            "requirement(s) (controller and report written all the same): %s",
                            cr.val_fail, cr.rob_fail, cr.train_fail, cr.msg);
    }
    tune_free(t);
    return code;
}
