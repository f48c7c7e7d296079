/* rtg tune CASE3D [--fis tuned.fll] [--out tuned3d.fll] [--json report.json] [--seed N] [-j N] [--set ...]
 *
 * The 3D branch of rtg tune (issue 17, tuner/tune3d.c): a case whose [tune]
 * gives moves3d tunes the 3D tracking controller's gantry and yaw engine
 * on those moves and the training plants, with the 2D controller (--fis,
 * default cases/tuned_noreplan.fll, as rtg bench --moves3d) fixed on the trolley and the hoist, starting
 * from its breakpoints. Writes the tuned gantry/yaw engine as FLL (--out)
 * and a JSON report (--json), atomically; SIGINT/SIGTERM stop at the next
 * evaluation with the best so far written. Exit 0: written and every
 * training flight of the tuned controller landed within the landing
 * tolerance in X and Y and 0.24 deg; 1: a failure or a miss (files still
 * written); 2: bad input. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"
#include "fuzzy.h"
#include "rtg_cli.h"
#include "tune.h"

#ifndef RTG_CASES_DIR
#define RTG_CASES_DIR "cases"
#endif

static volatile sig_atomic_t stop3 = 0;

static void on_stop3(int sig)
{
    (void)sig;
    stop3 = 1;
}

static int exit3(tune_result r) { return rtg_exit_status(RTG_MOD_TUNE, r); }

/* the outputs (cli/args.c's rtg_output_write) */
static const char *write_fll3(void *t, FILE *f)
{
    return tune3d_write_fll(t, f) == TUNE_OK ? NULL : tune3d_error(t);
}
static const char *write_report3(void *t, FILE *f)
{
    return tune3d_write_report(t, f) == TUNE_OK ? NULL : tune3d_error(t);
}

int cmd_tune3d(crane_case *c, const char *case_path, const char *fis, const char *out_path, const char *json_path,
               long seed, int jobs)
{
    char default_fis[4096];
    snprintf(default_fis, sizeof default_fis, "%s/tuned_noreplan.fll", RTG_CASES_DIR); /* as rtg bench --moves3d */
    if (!fis)
        fis = default_fis;
    fz_engine *e2d = fz_engine_load(fis);
    if (!e2d || fz_engine_status(e2d) != FZ_OK) {
        int code = e2d ? rtg_exit_status(RTG_MOD_FUZZY, fz_engine_status(e2d)) : RTG_EXIT_FAIL;
        rtg_fail(code, "%s", e2d ? fz_engine_error(e2d) : "out of memory");
        fz_engine_free(e2d);
        crane_case_free(c);
        return code;
    }
    tune3d *t = tune3d_create(c, e2d, NULL, jobs, seed);
    fz_engine_free(e2d);
    if (!t) {
        crane_case_free(c);
        return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }
    if (tune3d_status(t) >= 0)
        crane_case_check_unused(c);
    int bad = rtg_case_failed(c);
    crane_case_free(c);
    if (bad) {
        tune3d_free(t);
        return bad;
    }
    if (tune3d_status(t) < 0) {
        int code = exit3(tune3d_status(t));
        rtg_fail(code, "tune %s: %s", case_path, tune3d_error(t));
        tune3d_free(t);
        return code;
    }
    {
        const char *outs[] = {out_path, json_path};
        int bad_out = rtg_outputs_check(outs, 2);
        if (bad_out) {
            tune3d_free(t);
            return bad_out;
        }
    }
    rtg_on_signals(on_stop3, 0);
    tune3d_set_stop_flag(t, &stop3);
    tune3d_set_progress(t, 1);
    fprintf(stderr, "rtg tune (3D): planning %d moves; %d flights an evaluation (gantry and yaw engine; trolley and "
                    "hoist: %s)\n",
            tune3d_nmoves(t), tune3d_nmoves(t) * tune3d_nplants(t), fis);
    double t0 = rtg_now_s();
    tune_result r = tune3d_plan(t);
    if (r == TUNE_OK)
        r = tune3d_run(t);
    if (r < 0) {
        int code = exit3(r);
        rtg_fail(code, "tune %s: %s", case_path, tune3d_error(t));
        tune3d_free(t);
        return code;
    }
    int code = rtg_output_write(out_path, "tune", NULL, write_fll3, t);
    if (code == RTG_EXIT_OK && json_path)
        code = rtg_output_write(json_path, "tune", "report", write_report3, t);
    fprintf(stderr,
            "rtg tune (3D): %s: J %.6g -> %.6g, training max|eps| %.2f -> %.2f mm after %ld evaluations (%.1f ms "
            "each), %.1f s; wrote %s%s%s\n",
            tune_result_to_string(r), tune3d_start_objective(t), tune3d_best_objective(t),
            1e3 * tune3d_start_max_eps(t), 1e3 * tune3d_best_max_eps(t), tune3d_evaluations(t),
            1e3 * tune3d_seconds_per_eval(t), rtg_now_s() - t0, out_path, json_path ? " and " : "",
            json_path ? json_path : "");
    if (code == RTG_EXIT_OK) {
        int nf = tune3d_nmoves(t) * tune3d_nplants(t), miss = 0;
        tune_fly_result *res = rtg_calloc((size_t)nf + 1, sizeof *res);
        const char **mv = rtg_calloc((size_t)nf + 1, sizeof *mv), **pl = rtg_calloc((size_t)nf + 1, sizeof *pl);
        int n = res && mv && pl ? tune3d_fly_set(t, tune3d_best(t), res, mv, pl, nf) : -1;
        if (n < 0)
            code = rtg_fail(RTG_EXIT_FAIL, "tune: checking the tuned controller: %s",
                            res && mv && pl ? tune3d_error(t) : "out of memory");
        for (int i = 0; i < n; i++)
            if (!res[i].within3) {
                if (miss++ < 8)
                    fprintf(stderr, "rtg tune (3D): %s on %s: eps (%+.1f, %+.1f) mm, skew %+.3f deg%s\n", mv[i], pl[i],
                            1e3 * res[i].eps_m, 1e3 * res[i].eps_y_m, res[i].skew_rad * 180.0 / M_PI,
                            res[i].landed ? "" : " (did not land)");
            }
        if (miss)
            code = rtg_fail(RTG_EXIT_FAIL,
                            "tune: the tuned 3D controller misses the landing tolerance in %d of %d training flights "
                            "(controller and report written all the same)",
                            miss, n);
        rtg_free(res);
        rtg_free(mv);
        rtg_free(pl);
    }
    tune3d_free(t);
    return code;
}
