/* tune.c: NLopt tuning of the tracking controller's breakpoints (issue 6).
 *
 * Reference moves and the authority margin. A time-optimal plan is
 * bang-bang: on the long moves (trolley-limited, D0 >= ~12 m) it ends with
 * the trolley braking at its full acceleration limit, so a feedback that
 * must correct what the model did not predict has no authority left
 * exactly when the spreader is being placed. Until issue 16 the references
 * were therefore planned at plan_margin 0.9 of the trolley's limits (the
 * loop saturating at the true ones), which cost up to 9% of landing time
 * on the trolley-limited moves. Since issue 16 the default is the time
 * optimum itself (plan_margin 1): the loop's observer estimates what the
 * model lacks (the drives' real accelerations from the encoders, their
 * gains, a steady force such as wind: track.c) so that the corrections
 * only have to correct what is left; a plant that cannot follow the time
 * optimum (a weak drive at its limit) lands late or off by what it lacks
 * (README, issue 16). plan_margin < 1 is still accepted.
 *
 * Objective. A training flight f is a planned move D0 (default 3, 5, 7, 9,
 * 12, 15 m) flown on a training plant (cases/plants/train.list: nominal,
 * D_r x0.6 and x1.7, swing 0.05 m, noise 2.5 mm, hoist and trolley 3%
 * slow, a 1.5 kN wind against the move: none of them a robustness plant of
 * the report or of the family). Measured and not kept (issue 16): adding
 * drive lags of 0.15 s and a 20 Hz camera 0.05 s late (moves 3, 7, 12,
 * 15 m) gave a controller that missed the halved and doubled damping by
 * up to 75 mm; adding a 1.2 kN wind along the move (which a trolley braking
 * at its limit cannot lean into on the long moves) left ISRES and COBYLA at
 * J = 76 with 53 mm on the training set.
 * On the nominal plant the plan's
 * feed-forward alone flies the plan (the model is the planner's), so the
 * corrections are only exercised by a plant that differs from the model:
 * tuning on nominal moves alone would be tuning nothing. The damping range
 * is wide (x0.6 .. x1.7) because a narrower one (x0.7 .. x1.4) gave a
 * controller that missed by up to 66 mm on the robustness plants x0.5 and
 * x2. Its score
 *     s_f = w_dev (dev_f / 25 mm)^2 + w_eps (eps_f / 25 mm)^2
 *         + w_time ((T_land,f - T_f) / (0.02 T_f))^2
 * normalises each figure by its tolerance (25 mm tracking, 25 mm twistlock
 * float, 2% of the plan's time), so 1 means "at the tolerance"; squares
 * make a figure well inside its tolerance cost little and one outside cost
 * much. dev_f counts only its excess over an initial swing (a deviation at
 * t = 0 that no controller avoids); the time term counts only on plants
 * whose drives do as commanded (a hoist slower than commanded cannot brake
 * as planned and lands early whatever the controller does). A flight that
 * does not land scores 1e4. Over the flights
 *     J = mean_f s_f + max_f s_f
 * (the mean for overall accuracy, the max because the requirement holds
 * per move). Constraint: c = max_f |eps_f| / tolerance - 1 <= 0.
 *
 * Algorithms (derivative-free: the loop is not smooth in the breakpoints:
 * saturations, the touch-down period, min/max inference):
 *   global: GN_ISRES (improved stochastic ranking evolution strategy): a
 *     population method that takes nonlinear inequality constraints
 *     directly (stochastic ranking of objective and violation), needs only
 *     box bounds, is seeded by nlopt_srand and starts from the given point.
 *   local:  LN_COBYLA from the global best: linear models of objective and
 *     constraint in a trust region, takes the constraint directly too, and
 *     makes progress from a few evaluations per step in 20-odd dimensions.
 * Parallelism: the flights of one evaluation run on `threads` threads, each
 * with its own engine clone (the engine's buffers) and its own simulator;
 * results land in a per-flight slot and are reduced in flight order, so J
 * does not depend on the thread count or scheduling. With nlopt_srand(seed)
 * and a seeded training noise the whole run is repeatable.
 */
#include <math.h>
#include <nlopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tune_impl.h"

/* ------------------------------------------------------------------ */
/* Options                                                             */
/* ------------------------------------------------------------------ */
#ifndef RTG_CASES_DIR
#define RTG_CASES_DIR "cases"
#endif

/* A plant file named by the case: relative to the case's folder, else to
 * the shipped cases folder (for the defaults). */
static tune_result load_plants(crane_case *c, const char *key, const char *def, fz_plant *out, int *n, int load)
{
    const char *name = NULL;
    if (crane_case_get_string(c, "tune", key, def, &name))
        return TUNE_ERR_INPUT;
    if (!load)
        return TUNE_OK;
    char path[4096];
    const char *cp = crane_case_path(c), *slash = cp ? strrchr(cp, '/') : NULL;
    if (name[0] == '/' || !cp)
        snprintf(path, sizeof path, "%s", name);
    else if (slash)
        snprintf(path, sizeof path, "%.*s/%s", (int)(slash - cp), cp, name);
    else
        snprintf(path, sizeof path, "%s", name);
    FILE *f = fopen(path, "r");
    if (f)
        fclose(f);
    else if (!crane_case_given(c, "tune", key))
        snprintf(path, sizeof path, "%s/%s", RTG_CASES_DIR, name);
    char err[2048];
    int k = fz_plant_load(path, out, TUNE_MAX_PLANTS, err, sizeof err);
    if (k < 0)
        return crane_case_fail(c, "tune", key, "%s", err), TUNE_ERR_INPUT;
    *n = k;
    return TUNE_OK;
}

void tune_opts_default(tune_opts *o)
{
    memset(o, 0, sizeof *o);
    static const double d0[] = {3, 5, 7, 9, 12, 15}, val[] = {2.5, 4.5, 6.5, 8.5, 11, 13, 16};
    o->nd0 = 6;
    memcpy(o->d0, d0, sizeof d0);
    o->nval = 7;
    memcpy(o->val, val, sizeof val);
    /* the plants: nominal only until tune_opts_from_case reads the plant
     * files ([tune] plants, robust_plants; default the shipped
     * cases/plants/train.list and robust.list) */
    o->nplants = 1;
    fz_plant_nominal(&o->plants[0]);
    o->nrobust = 0;
    o->nselect = 0;
    o->seed = 1;
    o->threads = 1;
    o->symmetric = 1;
    o->global_maxeval = 2400;
    o->global_population = 0;
    o->local_maxeval = 1200;
    o->starts = 1;
    o->w_dev = o->w_eps = o->w_time = 1.0;
    o->dev_scale = 0.025;
    o->eps_scale = 0.025;
    o->time_frac = 0.02;
    o->plan_margin = 1.0;
    o->plan_margin_hoist = 1.0;
    tune3d_opts_default(o); /* the 3D keys (tune3d.c) */
    o->progress = 0;
    o->read_plants = 1;
    tune_fly_opts_default(&o->fly);
}

int tune_parse_list(const char *text, double *out, int max, char *err, size_t errlen)
{
    char *end;
    const char *s = text;
    if (strchr(text, ':')) {
        double a = strtod(s, &end);
        if (end == s || *end != ':')
            goto bad;
        s = end + 1;
        double b = strtod(s, &end);
        if (end == s || *end != ':')
            goto bad;
        s = end + 1;
        double h = strtod(s, &end);
        if (end == s || *end)
            goto bad;
        if (!(h > 0) || !(b >= a) || !isfinite(a) || !isfinite(b)) {
            snprintf(err, errlen, "list '%s': from:to:step needs step > 0 and to >= from", text);
            return -1;
        }
        int n = 0;
        for (int k = 0;; k++) {
            double v = a + k * h;
            if (v > b + 1e-9 * fabs(h))
                break;
            if (n == max) {
                snprintf(err, errlen, "list '%s': more than %d values", text, max);
                return -1;
            }
            out[n++] = v;
        }
        return n;
    }
    int n = 0;
    for (;;) {
        double v = strtod(s, &end);
        if (end == s || !isfinite(v))
            goto bad;
        if (n == max) {
            snprintf(err, errlen, "list '%s': more than %d values", text, max);
            return -1;
        }
        out[n++] = v;
        while (*end == ' ')
            end++;
        if (!*end)
            return n;
        if (*end != ',')
            goto bad;
        s = end + 1;
    }
bad:
    snprintf(err, errlen, "list '%s': expected numbers like 3,5,7 or 2:10:2", text);
    return -1;
}

tune_result tune_opts_from_case(crane_case *c, tune_opts *o)
{
    const char *s = NULL;
    char err[256];
    if (crane_case_get_string(c, "tune", "d0", NULL, &s))
        return TUNE_ERR_INPUT;
    if (s && (o->nd0 = tune_parse_list(s, o->d0, TUNE_MAX_MOVES, err, sizeof err)) < 0)
        return crane_case_fail(c, "tune", "d0", "%s", err), TUNE_ERR_INPUT;
    if (crane_case_get_string(c, "tune", "validation", NULL, &s))
        return TUNE_ERR_INPUT;
    if (s && (o->nval = tune_parse_list(s, o->val, TUNE_MAX_MOVES, err, sizeof err)) < 0)
        return crane_case_fail(c, "tune", "validation", "%s", err), TUNE_ERR_INPUT;
    if (load_plants(c, "plants", "plants/train.list", o->plants, &o->nplants, o->read_plants) != TUNE_OK ||
        load_plants(c, "robust_plants", "plants/robust.list", o->robust, &o->nrobust, o->read_plants) != TUNE_OK)
        return TUNE_ERR_INPUT;
    /* the multi-start's selection plants: none unless given */
    o->nselect = 0;
    if (crane_case_given(c, "tune", "select_plants") &&
        load_plants(c, "select_plants", "", o->select, &o->nselect, o->read_plants) != TUNE_OK)
        return TUNE_ERR_INPUT;
    int seed = (int)o->seed, sym = o->symmetric, nplants = o->nplants;
    if (crane_case_get_int(c, "tune", "seed", seed, &seed) ||
        crane_case_get_int(c, "tune", "threads", o->threads, &o->threads) ||
        crane_case_get_int(c, "tune", "symmetric", sym, &sym) ||
        crane_case_get_int(c, "tune", "training_plants", nplants, &nplants) ||
        crane_case_get_int(c, "tune", "global_maxeval", o->global_maxeval, &o->global_maxeval) ||
        crane_case_get_int(c, "tune", "global_population", o->global_population, &o->global_population) ||
        crane_case_get_int(c, "tune", "local_maxeval", o->local_maxeval, &o->local_maxeval) ||
        crane_case_get_int(c, "tune", "starts", o->starts, &o->starts) ||
        crane_case_get_double(c, "tune", "w_dev", o->w_dev, &o->w_dev) ||
        crane_case_get_double(c, "tune", "w_eps", o->w_eps, &o->w_eps) ||
        crane_case_get_double(c, "tune", "w_time", o->w_time, &o->w_time) ||
        crane_case_get_double(c, "tune", "plan_margin", o->plan_margin, &o->plan_margin) ||
        crane_case_get_double(c, "tune", "plan_margin_hoist", o->plan_margin_hoist, &o->plan_margin_hoist) ||
        crane_case_get_double(c, "tune", "obs_bandwidth", o->fly.obs_bandwidth, &o->fly.obs_bandwidth) ||
        crane_case_get_double(c, "tune", "obs_disturbance", o->fly.obs_disturbance, &o->fly.obs_disturbance) ||
        crane_case_get_double(c, "tune", "obs_slow_bandwidth", o->fly.obs_slow_bandwidth, &o->fly.obs_slow_bandwidth) ||
        crane_case_get_double(c, "tune", "obs_slow_noise", o->fly.obs_slow_noise, &o->fly.obs_slow_noise) ||
        crane_case_get_double(c, "tune", "obs_slow_early", o->fly.obs_slow_early, &o->fly.obs_slow_early) ||
        crane_case_get_double(c, "tune", "gain_time", o->fly.gain_time, &o->fly.gain_time) ||
        crane_case_get_double(c, "tune", "damp_adapt", o->fly.damp_adapt, &o->fly.damp_adapt) ||
        crane_case_get_double(c, "tune", "damp_cancel", o->fly.damp_cancel, &o->fly.damp_cancel) ||
        crane_case_get_double(c, "tune", "camera_delay_max", o->fly.camera_delay_max, &o->fly.camera_delay_max) ||
        crane_case_get_double(c, "tune", "camera_delay_ratio", o->fly.camera_delay_ratio, &o->fly.camera_delay_ratio) ||
        crane_case_get_double(c, "tune", "camera_delay", o->fly.camera_delay, &o->fly.camera_delay) ||
        crane_case_get_double(c, "tune", "camera_stamp", o->fly.camera_stamp, &o->fly.camera_stamp) ||
        crane_case_get_double(c, "tune", "touchdown_speed", o->fly.touchdown_speed, &o->fly.touchdown_speed) ||
        crane_case_get_double(c, "tune", "touchdown_margin", o->fly.touchdown_margin, &o->fly.touchdown_margin) ||
        crane_case_get_double(c, "tune", "replan", o->fly.replan, &o->fly.replan) ||
        crane_case_get_double(c, "tune", "replan_stop", o->fly.replan_stop, &o->fly.replan_stop) ||
        crane_case_get_double(c, "tune", "replan_deficit", o->fly.replan_deficit, &o->fly.replan_deficit) ||
        crane_case_get_double(c, "tune", "replan_brake", o->fly.replan_brake, &o->fly.replan_brake) ||
        crane_case_get_double(c, "tune", "replan_margin", o->fly.replan_margin, &o->fly.replan_margin) ||
        crane_case_get_double(c, "tune", "replan_gap", o->fly.replan_gap, &o->fly.replan_gap) ||
        crane_case_get_double(c, "tune", "replan_wind", o->fly.replan_wind, &o->fly.replan_wind) ||
        crane_case_get_double(c, "tune", "replan_damping", o->fly.replan_damping, &o->fly.replan_damping) ||
        crane_case_get_double(c, "tune", "replan_damping_grid", o->fly.replan_damping_grid,
                              &o->fly.replan_damping_grid) ||
        crane_case_get_double(c, "tune", "replan_gain", o->fly.replan_gain, &o->fly.replan_gain) ||
        crane_case_get_double(c, "tune", "replan_gain_margin", o->fly.replan_gain_margin,
                              &o->fly.replan_gain_margin) ||
        crane_case_get_double(c, "tune", "damp_bank_disturbance", o->fly.damp_bank_disturbance,
                              &o->fly.damp_bank_disturbance) ||
        crane_case_get_double(c, "tune", "damp_bank_wind", o->fly.damp_bank_wind, &o->fly.damp_bank_wind) ||
        crane_case_get_double(c, "tune", "damp_bank_wind_ratio", o->fly.damp_bank_wind_ratio,
                              &o->fly.damp_bank_wind_ratio) ||
        crane_case_get_double(c, "tune", "damp_bank_wind_edge", o->fly.damp_bank_wind_edge,
                              &o->fly.damp_bank_wind_edge) ||
        crane_case_get_double(c, "tune", "damp_bank_wind_drive", o->fly.damp_bank_wind_drive,
                              &o->fly.damp_bank_wind_drive) ||
        crane_case_get_double(c, "tune", "damp_bank_low_ratio", o->fly.damp_bank_low_ratio,
                              &o->fly.damp_bank_low_ratio) ||
        crane_case_get_double(c, "tune", "damp_bank_calm", o->fly.damp_bank_calm, &o->fly.damp_bank_calm) ||
        crane_case_get_double(c, "tune", "damp_bank_wind_low", o->fly.damp_bank_wind_low, &o->fly.damp_bank_wind_low) ||
        crane_case_get_double(c, "tune", "replan_damping_late", o->fly.replan_damping_late,
                              &o->fly.replan_damping_late) ||
        crane_case_get_double(c, "tune", "replan_behind", o->fly.replan_behind, &o->fly.replan_behind) ||
        crane_case_get_double(c, "tune", "replan_behind_margin", o->fly.replan_behind_margin,
                              &o->fly.replan_behind_margin) ||
        crane_case_get_double(c, "tune", "replan_behind_damping", o->fly.replan_behind_damping,
                              &o->fly.replan_behind_damping) ||
        crane_case_get_double(c, "tune", "replan_behind_keep", o->fly.replan_behind_keep,
                              &o->fly.replan_behind_keep) ||
        crane_case_get_double(c, "tune", "replan_behind_lag", o->fly.replan_behind_lag, &o->fly.replan_behind_lag) ||
        crane_case_get_double(c, "tune", "replan_damping_lag", o->fly.replan_damping_lag, &o->fly.replan_damping_lag) ||
        crane_case_get_double(c, "tune", "replan_damping_lag_ratio", o->fly.replan_damping_lag_ratio,
                              &o->fly.replan_damping_lag_ratio) ||
        crane_case_get_double(c, "tune", "touchdown_lead", o->fly.touchdown_lead, &o->fly.touchdown_lead) ||
        crane_case_get_double(c, "tune", "replan_hoist_fit", o->fly.replan_hoist_fit, &o->fly.replan_hoist_fit) ||
        crane_case_get_double(c, "tune", "touchdown_lead_damped", o->fly.touchdown_lead_damped,
                              &o->fly.touchdown_lead_damped) ||
        crane_case_get_double(c, "tune", "replan_arrive", o->fly.replan_arrive, &o->fly.replan_arrive) ||
        crane_case_get_double(c, "tune", "touchdown_lead_late", o->fly.touchdown_lead_late,
                              &o->fly.touchdown_lead_late) ||
        crane_case_get_double(c, "tune", "replan_wind_eq", o->fly.replan_wind_eq, &o->fly.replan_wind_eq) ||
        crane_case_get_double(c, "tune", "replan_wind_eq_late", o->fly.replan_wind_eq_late,
                              &o->fly.replan_wind_eq_late) ||
        crane_case_get_double(c, "tune", "replan_wind_eq_min", o->fly.replan_wind_eq_min,
                              &o->fly.replan_wind_eq_min) ||
        crane_case_get_double(c, "tune", "replan_hoist_curve", o->fly.replan_hoist_curve,
                              &o->fly.replan_hoist_curve) ||
        crane_case_get_double(c, "tune", "replan_damping_hoist", o->fly.replan_damping_hoist,
                              &o->fly.replan_damping_hoist) ||
        crane_case_get_double(c, "tune", "replan_start_clamp", o->fly.replan_start_clamp,
                              &o->fly.replan_start_clamp) ||
        crane_case_get_double(c, "tune", "replan_hoist_lag", o->fly.replan_hoist_lag, &o->fly.replan_hoist_lag) ||
        crane_case_get_double(c, "tune", "damp_bank_rate", o->fly.damp_bank_rate, &o->fly.damp_bank_rate) ||
        crane_case_get_double(c, "tune", "replan_damping_iso", o->fly.replan_damping_iso,
                              &o->fly.replan_damping_iso) ||
        crane_case_get_double(c, "tune", "replan_end_late", o->fly.replan_end_late, &o->fly.replan_end_late) ||
        crane_case_get_double(c, "tune", "wind_offset_lead", o->fly.wind_offset_lead, &o->fly.wind_offset_lead) ||
        crane_case_get_double(c, "tune", "touchdown_lead_calm", o->fly.touchdown_lead_calm,
                              &o->fly.touchdown_lead_calm) ||
        crane_case_get_double(c, "tune", "damp_bank_start", o->fly.damp_bank_start, &o->fly.damp_bank_start) ||
        crane_case_get_double(c, "tune", "replan_damping_nominal", o->fly.replan_damping_nominal,
                              &o->fly.replan_damping_nominal) ||
        crane_case_get_double(c, "tune", "damp_bank_high_ratio", o->fly.damp_bank_high_ratio,
                              &o->fly.damp_bank_high_ratio) ||
        crane_case_get_double(c, "tune", "replan_damping_margin_gantry", o->fly.replan_damping_margin_gantry,
                              &o->fly.replan_damping_margin_gantry) ||
        crane_case_get_double(c, "tune", "cable_bank_ratio", o->fly.cable_bank_ratio, &o->fly.cable_bank_ratio) ||
        crane_case_get_double(c, "tune", "replan_cable", o->fly.replan_cable, &o->fly.replan_cable) ||
        crane_case_get_double(c, "tune", "drive_lag_max", o->fly.drive_lag_max, &o->fly.drive_lag_max) ||
        tune3d_opts_from_case(c, o) != TUNE_OK || fz_fly_opts_from_case(c, &o->fly.fly) != FZ_OK)
        return TUNE_ERR_INPUT;
    if (seed < 0)
        return crane_case_fail(c, "tune", "seed", "must be >= 0, got %d", seed), TUNE_ERR_INPUT;
    o->seed = (unsigned)seed;
    if (sym != 0 && sym != 1)
        return crane_case_fail(c, "tune", "symmetric", "must be 0 or 1, got %d", sym), TUNE_ERR_INPUT;
    o->symmetric = sym;
    if (o->read_plants && (nplants < 1 || nplants > o->nplants))
        return crane_case_fail(c, "tune", "training_plants", "must be 1..%d (the first N of the list), got %d",
                               o->nplants, nplants), TUNE_ERR_INPUT;
    if (o->read_plants)
        o->nplants = nplants;
    if (o->threads < 1 || o->threads > 256)
        return crane_case_fail(c, "tune", "threads", "must be 1..256, got %d", o->threads), TUNE_ERR_INPUT;
    if (o->global_maxeval < 0 || o->local_maxeval < 0)
        return crane_case_fail(c, "tune", "global_maxeval", "evaluation budgets must be >= 0"), TUNE_ERR_INPUT;
    if (o->starts < 1 || o->starts > TUNE_MAX_STARTS)
        return crane_case_fail(c, "tune", "starts", "must be 1..%d, got %d", TUNE_MAX_STARTS, o->starts),
               TUNE_ERR_INPUT;
    if (o->global_population < 0)
        return crane_case_fail(c, "tune", "global_population", "must be >= 0, got %d", o->global_population), TUNE_ERR_INPUT;
    if (!(o->w_dev >= 0 && o->w_eps >= 0 && o->w_time >= 0 && o->w_dev + o->w_eps + o->w_time > 0))
        return crane_case_fail(c, "tune", "w_dev", "weights must be >= 0, not all 0"), TUNE_ERR_INPUT;
    if (!(o->plan_margin > 0.0 && o->plan_margin <= 1.0))
        return crane_case_fail(c, "tune", "plan_margin", "must be in (0, 1], got %g", o->plan_margin), TUNE_ERR_INPUT;
    if (!(o->plan_margin_hoist > 0.0 && o->plan_margin_hoist <= 1.0))
        return crane_case_fail(c, "tune", "plan_margin_hoist", "must be in (0, 1], got %g", o->plan_margin_hoist), TUNE_ERR_INPUT;
    if (!(o->fly.obs_bandwidth > 0.0 && o->fly.obs_bandwidth <= 50.0))
        return crane_case_fail(c, "tune", "obs_bandwidth", "must be in (0, 50] rad/s, got %g", o->fly.obs_bandwidth),
               TUNE_ERR_INPUT;
    if (!(o->fly.obs_disturbance >= 0.0 && o->fly.obs_disturbance < o->fly.obs_bandwidth))
        return crane_case_fail(c, "tune", "obs_disturbance", "must be in [0, obs_bandwidth) rad/s, got %g",
                               o->fly.obs_disturbance), TUNE_ERR_INPUT;
    if (!(o->fly.obs_slow_bandwidth == 0.0 ||
          (o->fly.obs_slow_bandwidth > o->fly.obs_disturbance && o->fly.obs_slow_bandwidth < o->fly.obs_bandwidth)))
        return crane_case_fail(c, "tune", "obs_slow_bandwidth",
                               "must be 0 (off) or in (obs_disturbance, obs_bandwidth) = (%g, %g) rad/s, got %g",
                               o->fly.obs_disturbance, o->fly.obs_bandwidth, o->fly.obs_slow_bandwidth), TUNE_ERR_INPUT;
    if (!(o->fly.obs_slow_noise >= 0.0 && o->fly.obs_slow_noise <= 0.1))
        return crane_case_fail(c, "tune", "obs_slow_noise", "must be in [0, 0.1] m, got %g", o->fly.obs_slow_noise),
               TUNE_ERR_INPUT;
    if (!(o->fly.obs_slow_early == 0.0 ||
          (o->fly.obs_slow_early >= o->fly.obs_slow_noise && o->fly.obs_slow_early <= 0.1)))
        return crane_case_fail(c, "tune", "obs_slow_early",
                               "must be 0 (off) or in [obs_slow_noise, 0.1] = [%g, 0.1] m, got %g", o->fly.obs_slow_noise,
                               o->fly.obs_slow_early), TUNE_ERR_INPUT;
    if (!(o->fly.gain_time >= 0.0 && o->fly.gain_time <= 1e3))
        return crane_case_fail(c, "tune", "gain_time", "must be in [0, 1000] s, got %g", o->fly.gain_time),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_adapt >= 0.0 && o->fly.damp_adapt <= 1e3))
        return crane_case_fail(c, "tune", "damp_adapt", "must be in [0, 1000] 1/s, got %g", o->fly.damp_adapt),
               TUNE_ERR_INPUT;
    if (!(o->fly.camera_delay_max >= 0.0 && o->fly.camera_delay_max <= 0.3))
        return crane_case_fail(c, "tune", "camera_delay_max", "must be in [0, 0.3] s, got %g", o->fly.camera_delay_max),
               TUNE_ERR_INPUT;
    if (!(o->fly.camera_delay >= 0.0 && o->fly.camera_delay <= 0.3))
        return crane_case_fail(c, "tune", "camera_delay", "must be in [0, 0.3] s, got %g", o->fly.camera_delay),
               TUNE_ERR_INPUT;
    if (!(o->fly.camera_stamp == 0.0 || o->fly.camera_stamp == 1.0))
        return crane_case_fail(c, "tune", "camera_stamp", "must be 0 or 1, got %g", o->fly.camera_stamp),
               TUNE_ERR_INPUT;
    if (!(o->fly.touchdown_speed == 0.0 || (o->fly.touchdown_speed >= 0.01 && o->fly.touchdown_speed <= 10.0)))
        return crane_case_fail(c, "tune", "touchdown_speed", "must be 0 (off) or in [0.01, 10] m/s, got %g",
                               o->fly.touchdown_speed), TUNE_ERR_INPUT;
    if (!(o->fly.touchdown_margin >= 0.0 && o->fly.touchdown_margin <= 5.0))
        return crane_case_fail(c, "tune", "touchdown_margin", "must be in [0, 5] m, got %g", o->fly.touchdown_margin),
               TUNE_ERR_INPUT;
    if (!(o->fly.camera_delay_ratio > 0.0 && o->fly.camera_delay_ratio <= 1.0))
        return crane_case_fail(c, "tune", "camera_delay_ratio", "must be in (0, 1], got %g", o->fly.camera_delay_ratio),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan == 0.0 || (o->fly.replan >= 0.1 && o->fly.replan <= 1e3)))
        return crane_case_fail(c, "tune", "replan", "must be 0 (never) or in [0.1, 1000] s, got %g", o->fly.replan),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_stop >= 0.0 && o->fly.replan_stop <= 1e3))
        return crane_case_fail(c, "tune", "replan_stop", "must be in [0, 1000] s, got %g", o->fly.replan_stop),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_deficit >= 0.0 && o->fly.replan_deficit <= 100.0))
        return crane_case_fail(c, "tune", "replan_deficit", "must be 0 (never) or in (0, 100] m/s, got %g",
                               o->fly.replan_deficit), TUNE_ERR_INPUT;
    if (!(o->fly.replan_brake >= 0.0 && o->fly.replan_brake <= 100.0))
        return crane_case_fail(c, "tune", "replan_brake", "must be 0 (never) or in (0, 100] m/s, got %g",
                               o->fly.replan_brake), TUNE_ERR_INPUT;
    if (!(o->fly.replan_margin >= 0.5 && o->fly.replan_margin <= 1.0))
        return crane_case_fail(c, "tune", "replan_margin", "must be in [0.5, 1], got %g", o->fly.replan_margin),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_gap >= 0.0 && o->fly.replan_gap <= 1e3))
        return crane_case_fail(c, "tune", "replan_gap", "must be in [0, 1000] s, got %g", o->fly.replan_gap),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_wind >= 0.0 && o->fly.replan_wind <= 10.0))
        return crane_case_fail(c, "tune", "replan_wind", "must be 0 (never) or in (0, 10] m/s^2, got %g",
                               o->fly.replan_wind), TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping_grid >= 0.0 && o->fly.replan_damping_grid <= 10.0))
        return crane_case_fail(c, "tune", "replan_damping_grid", "must be 0 (the measured state) or in (0, 10] m, got %g",
                               o->fly.replan_damping_grid), TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_disturbance >= 0.0 && o->fly.damp_bank_disturbance <= 20.0))
        return crane_case_fail(c, "tune", "damp_bank_disturbance",
                               "must be 0 (the observer's pole) or in (0, 20] rad/s, got %g", o->fly.damp_bank_disturbance),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_wind >= 0.0 && o->fly.damp_bank_wind <= 10.0))
        return crane_case_fail(c, "tune", "damp_bank_wind", "must be 0 (from the start) or in (0, 10] m/s^2, got %g",
                               o->fly.damp_bank_wind),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_wind > 0.0 && !(o->fly.damp_bank_disturbance > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_wind", "needs damp_bank_disturbance > 0 (its bank's pole)"),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_wind > 0.0 && o->fly.damp_bank_rate > 0.0)
        return crane_case_fail(c, "tune", "damp_bank_wind", "not with damp_bank_rate (its bank has no rate state)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_wind_ratio == 0.0 ||
          (o->fly.damp_bank_wind_ratio > TUNE_DAMP_RATIO && o->fly.damp_bank_wind_ratio < 1.0)))
        return crane_case_fail(c, "tune", "damp_bank_wind_ratio", "must be 0 (off) or in (%g, 1), got %g",
                               TUNE_DAMP_RATIO, o->fly.damp_bank_wind_ratio),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_wind_edge == 0.0 || o->fly.damp_bank_wind_edge == 1.0))
        return crane_case_fail(c, "tune", "damp_bank_wind_edge", "must be 0 (off) or 1, got %g",
                               o->fly.damp_bank_wind_edge),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_wind_edge > 0.0 && !(o->fly.damp_bank_wind_ratio > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_wind_edge", "needs damp_bank_wind_ratio > 0 (the settling it widens)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_low_ratio == 0.0 ||
          (o->fly.damp_bank_low_ratio > TUNE_DAMP_RATIO && o->fly.damp_bank_low_ratio < 1.0)))
        return crane_case_fail(c, "tune", "damp_bank_low_ratio", "must be 0 (off) or in (%g, 1), got %g",
                               TUNE_DAMP_RATIO, o->fly.damp_bank_low_ratio),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_low_ratio > 0.0 && !(o->fly.replan_damping > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_low_ratio", "needs replan_damping > 0 (the bank it loosens)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_wind_low == 0.0 ||
          (o->fly.damp_bank_wind_low > TUNE_DAMP_RATIO && o->fly.damp_bank_wind_low < 1.0)))
        return crane_case_fail(c, "tune", "damp_bank_wind_low", "must be 0 (off) or in (%g, 1), got %g",
                               TUNE_DAMP_RATIO, o->fly.damp_bank_wind_low),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_calm == 0.0 || (o->fly.damp_bank_calm > TUNE_DAMP_RATIO && o->fly.damp_bank_calm < 1.0)))
        return crane_case_fail(c, "tune", "damp_bank_calm", "must be 0 (off) or in (%g, 1), got %g", TUNE_DAMP_RATIO,
                               o->fly.damp_bank_calm),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_wind_drive >= 0.0 && o->fly.damp_bank_wind_drive <= 1.0))
        return crane_case_fail(c, "tune", "damp_bank_wind_drive", "must be 0 (off) or in (0, 1] (a drive gain), got %g",
                               o->fly.damp_bank_wind_drive),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_wind_drive > 0.0 && !(o->fly.damp_bank_wind_ratio > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_wind_drive", "needs damp_bank_wind_ratio > 0 (the settling it gates)"),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_wind_drive > 0.0 && o->fly.replan_gain == 0.0) /* (a bad replan_gain: its own error) */
        return crane_case_fail(c, "tune", "damp_bank_wind_drive", "needs replan_gain > 0 (the gains it reads)"),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_wind_ratio > 0.0 && !(o->fly.damp_bank_wind > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_wind_ratio", "needs damp_bank_wind > 0 (the bank it loosens)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_rate == 0.0 || o->fly.damp_bank_rate == 1.0))
        return crane_case_fail(c, "tune", "damp_bank_rate", "must be 0 (off) or 1 (on), got %g", o->fly.damp_bank_rate),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_behind >= 0.0 && o->fly.replan_behind <= 10.0))
        return crane_case_fail(c, "tune", "replan_behind", "must be 0 (off) or in (0, 10] m, got %g",
                               o->fly.replan_behind),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_behind_margin > 0.0 && o->fly.replan_behind_margin <= 1.0))
        return crane_case_fail(c, "tune", "replan_behind_margin", "must be in (0, 1], got %g",
                               o->fly.replan_behind_margin),
               TUNE_ERR_INPUT;
    if (!(o->fly.touchdown_lead_late >= 0.0 && o->fly.touchdown_lead_late <= 0.5))
        return crane_case_fail(c, "tune", "touchdown_lead_late", "must be 0 (always) or in (0, 0.5], got %g",
                               o->fly.touchdown_lead_late),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_arrive == 0.0 || (o->fly.replan_arrive >= 0.01 && o->fly.replan_arrive <= 0.2)))
        return crane_case_fail(c, "tune", "replan_arrive", "must be 0 (off) or in [0.01, 0.2] m/s, got %g",
                               o->fly.replan_arrive),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_hoist_fit >= 0.0 && o->fly.replan_hoist_fit < 1.0))
        return crane_case_fail(c, "tune", "replan_hoist_fit", "must be 0 (off) or in (0, 1), got %g",
                               o->fly.replan_hoist_fit),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_hoist_lag == 0.0 || (o->fly.replan_hoist_lag >= 0.5 && o->fly.replan_hoist_lag < 1.0)))
        return crane_case_fail(c, "tune", "replan_hoist_lag", "must be 0 (off) or in [0.5, 1), got %g",
                               o->fly.replan_hoist_lag),
               TUNE_ERR_INPUT;
    if (o->fly.replan_hoist_lag > 0.0 && !(o->fly.replan_hoist_fit > 0.0))
        return crane_case_fail(c, "tune", "replan_hoist_lag", "needs replan_hoist_fit > 0 (the fit that refuses the gain)"),
               TUNE_ERR_INPUT;
    if (o->fly.replan_hoist_fit > 0.0 && o->fly.replan_gain == 0.0) /* (a bad replan_gain: its own error) */
        return crane_case_fail(c, "tune", "replan_hoist_fit", "needs replan_gain > 0 (the gain watch's fit it reads)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.touchdown_lead_damped >= 0.0 && o->fly.touchdown_lead_damped <= 0.15))
        return crane_case_fail(c, "tune", "touchdown_lead_damped", "must be 0 (off) or in (0, 0.15] m, got %g",
                               o->fly.touchdown_lead_damped),
               TUNE_ERR_INPUT;
    if (o->fly.touchdown_lead_damped > 0.0 && !(o->fly.replan_cable > 0.0))
        return crane_case_fail(c, "tune", "touchdown_lead_damped", "needs replan_cable > 0 (the cable bank it reads)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.touchdown_lead >= 0.0 && o->fly.touchdown_lead <= 2.0))
        return crane_case_fail(c, "tune", "touchdown_lead", "must be 0 (off) or in (0, 2] s, got %g",
                               o->fly.touchdown_lead),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_behind_lag >= 0.0 && o->fly.replan_behind_lag <= 0.4))
        return crane_case_fail(c, "tune", "replan_behind_lag", "must be 0 (off) or in (0, 0.4] s, got %g",
                               o->fly.replan_behind_lag),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping_lag >= 0.0 && o->fly.replan_damping_lag <= 0.4))
        return crane_case_fail(c, "tune", "replan_damping_lag", "must be 0 (off) or in (0, 0.4] s, got %g",
                               o->fly.replan_damping_lag),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping_lag_ratio >= 0.0 && o->fly.replan_damping_lag_ratio < 0.1))
        return crane_case_fail(c, "tune", "replan_damping_lag_ratio", "must be 0 (off) or in (0, 0.1), got %g",
                               o->fly.replan_damping_lag_ratio),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_wind_eq == 0.0 || o->fly.replan_wind_eq == 1.0 || o->fly.replan_wind_eq == 2.0))
        return crane_case_fail(c, "tune", "replan_wind_eq", "must be 0 (off), 1 (on) or 2 (a failed re-plan's retry), got %g",
                               o->fly.replan_wind_eq),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_wind_eq_late >= 0.0 && o->fly.replan_wind_eq_late <= 0.2))
        return crane_case_fail(c, "tune", "replan_wind_eq_late", "must be 0 (off) or in (0, 0.2], got %g",
                               o->fly.replan_wind_eq_late),
               TUNE_ERR_INPUT;
    if (o->fly.replan_wind_eq_late > 0.0 && !(o->fly.replan_wind_eq == 2.0 && o->fly.replan_damping_late > 0.0))
        return crane_case_fail(c, "tune", "replan_wind_eq_late",
                               "needs replan_wind_eq = 2 and replan_damping_late > 0 (the refusal it retries)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_wind_eq_min >= 0.0 && o->fly.replan_wind_eq_min <= 1.0))
        return crane_case_fail(c, "tune", "replan_wind_eq_min", "must be 0 (off) or in (0, 1] m/s^2, got %g",
                               o->fly.replan_wind_eq_min),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_hoist_curve >= 0.0 && o->fly.replan_hoist_curve <= 1.0))
        return crane_case_fail(c, "tune", "replan_hoist_curve", "must be 0 (off) or in (0, 1], got %g",
                               o->fly.replan_hoist_curve),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping_hoist >= 0.0 && o->fly.replan_damping_hoist <= 1.0))
        return crane_case_fail(c, "tune", "replan_damping_hoist", "must be 0 (off) or in (0, 1], got %g",
                               o->fly.replan_damping_hoist),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_start_clamp == 0.0 || o->fly.replan_start_clamp == 1.0))
        return crane_case_fail(c, "tune", "replan_start_clamp", "must be 0 (off) or 1 (on), got %g",
                               o->fly.replan_start_clamp),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_behind_keep == 0.0 || o->fly.replan_behind_keep == 1.0))
        return crane_case_fail(c, "tune", "replan_behind_keep", "must be 0 (off) or 1 (on), got %g",
                               o->fly.replan_behind_keep),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_behind_damping >= 0.0 && o->fly.replan_behind_damping < 1.0))
        return crane_case_fail(c, "tune", "replan_behind_damping", "must be 0 (off) or in (0, 1), got %g",
                               o->fly.replan_behind_damping),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping_late >= 0.0 && o->fly.replan_damping_late <= 10.0))
        return crane_case_fail(c, "tune", "replan_damping_late", "must be 0 (none refused) or in (0, 10], got %g",
                               o->fly.replan_damping_late),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping_iso >= 0.0 && o->fly.replan_damping_iso <= 1.0))
        return crane_case_fail(c, "tune", "replan_damping_iso", "must be 0 (off) or in (0, 1] (a ratio), got %g",
                               o->fly.replan_damping_iso),
               TUNE_ERR_INPUT;
    if (o->fly.replan_damping_iso > 0.0 && !(o->fly.replan_damping > 0.0))
        return crane_case_fail(c, "tune", "replan_damping_iso", "needs replan_damping > 0"), TUNE_ERR_INPUT;
    if (!(o->fly.replan_end_late >= 0.0 && o->fly.replan_end_late <= 1.0))
        return crane_case_fail(c, "tune", "replan_end_late", "must be 0 (none refused) or in (0, 1], got %g",
                               o->fly.replan_end_late),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_cable >= 0.0 && o->fly.replan_cable <= 0.1))
        return crane_case_fail(c, "tune", "replan_cable", "must be 0 (never) or in (0, 0.1] m, got %g",
                               o->fly.replan_cable), TUNE_ERR_INPUT;
    if (!(o->fly.wind_offset_lead >= 0.0 && o->fly.wind_offset_lead <= 5.0))
        return crane_case_fail(c, "tune", "wind_offset_lead", "must be 0 (off) or in (0, 5] s, got %g",
                               o->fly.wind_offset_lead), TUNE_ERR_INPUT;
    if (!(o->fly.touchdown_lead_calm == 0.0 || o->fly.touchdown_lead_calm == 1.0))
        return crane_case_fail(c, "tune", "touchdown_lead_calm", "must be 0 (off) or 1 (on), got %g",
                               o->fly.touchdown_lead_calm), TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_start == 0.0 || o->fly.damp_bank_start == 1.0))
        return crane_case_fail(c, "tune", "damp_bank_start", "must be 0 (off) or 1 (on), got %g",
                               o->fly.damp_bank_start), TUNE_ERR_INPUT;
    if (!(o->fly.damp_bank_high_ratio == 0.0 ||
          (o->fly.damp_bank_high_ratio > TUNE_DAMP_RATIO && o->fly.damp_bank_high_ratio < 1.0)))
        return crane_case_fail(c, "tune", "damp_bank_high_ratio", "must be 0 (off) or in (%g, 1), got %g",
                               TUNE_DAMP_RATIO, o->fly.damp_bank_high_ratio),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_high_ratio > 0.0 && !(o->fly.replan_damping > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_high_ratio", "needs replan_damping > 0 (the bank it loosens)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.cable_bank_ratio == 0.0 || (o->fly.cable_bank_ratio > TUNE_CABLE_RATIO && o->fly.cable_bank_ratio < 1.0)))
        return crane_case_fail(c, "tune", "cable_bank_ratio", "must be 0 (off) or in (%g, 1), got %g", TUNE_CABLE_RATIO,
                               o->fly.cable_bank_ratio),
               TUNE_ERR_INPUT;
    if (o->fly.cable_bank_ratio > 0.0 && !(o->fly.replan_cable > 0.0))
        return crane_case_fail(c, "tune", "cable_bank_ratio", "needs replan_cable > 0 (the bank it loosens)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping_margin_gantry >= 0.0 && o->fly.replan_damping_margin_gantry < 1.0))
        return crane_case_fail(c, "tune", "replan_damping_margin_gantry", "must be 0 (off) or in (0, 1), got %g",
                               o->fly.replan_damping_margin_gantry),
               TUNE_ERR_INPUT;
    if (o->fly.replan_damping_margin_gantry > 0.0 && !(o->fly.replan_damping > 0.0))
        return crane_case_fail(c, "tune", "replan_damping_margin_gantry",
                               "needs replan_damping > 0 (the re-plan it limits)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping_nominal == 0.0 || o->fly.replan_damping_nominal == 1.0))
        return crane_case_fail(c, "tune", "replan_damping_nominal", "must be 0 (off) or 1 (on), got %g",
                               o->fly.replan_damping_nominal), TUNE_ERR_INPUT;
    if (o->fly.replan_damping_nominal > 0.0 && !(o->fly.replan_end_late > 0.0))
        return crane_case_fail(c, "tune", "replan_damping_nominal", "needs replan_end_late > 0 (the refusal it retries)"),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_start > 0.0 && !(o->fly.replan_damping > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_start", "needs replan_damping > 0 (the banks it starts)"),
               TUNE_ERR_INPUT;
    if (!(o->fly.replan_gain >= 0.0 && o->fly.replan_gain <= 0.5))
        return crane_case_fail(c, "tune", "replan_gain", "must be 0 (never) or in (0, 0.5] (a gain's change), got %g",
                               o->fly.replan_gain), TUNE_ERR_INPUT;
    if (!(o->fly.drive_lag_max >= 0.0 && o->fly.drive_lag_max <= 1.0))
        return crane_case_fail(c, "tune", "drive_lag_max", "must be 0 (off) or in (0, 1] s, got %g",
                               o->fly.drive_lag_max), TUNE_ERR_INPUT;
    if (!(o->fly.replan_gain_margin >= 0.5 && o->fly.replan_gain_margin <= 1.0))
        return crane_case_fail(c, "tune", "replan_gain_margin", "must be in [0.5, 1], got %g",
                               o->fly.replan_gain_margin), TUNE_ERR_INPUT;
    if (!(o->fly.replan_damping >= 0.0 && o->fly.replan_damping <= 10.0))
        return crane_case_fail(c, "tune", "replan_damping", "must be 0 (never) or in (0, 10] (a fraction of D_r), got %g",
                               o->fly.replan_damping), TUNE_ERR_INPUT;
    if (!(o->fly.damp_cancel >= 0.0 && o->fly.damp_cancel <= 2.0))
        return crane_case_fail(c, "tune", "damp_cancel", "must be in [0, 2], got %g", o->fly.damp_cancel),
               TUNE_ERR_INPUT;
    /* (last: the keys it needs report their own errors first) */
    if (o->fly.damp_bank_calm > 0.0 && !(o->fly.damp_bank_wind > 0.0 && o->fly.replan_damping > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_calm", "needs damp_bank_wind > 0 and replan_damping > 0 (the banks it reads)"),
               TUNE_ERR_INPUT;
    if (o->fly.damp_bank_wind_low > 0.0 && !(o->fly.damp_bank_wind > 0.0 && o->fly.replan_damping > 0.0))
        return crane_case_fail(c, "tune", "damp_bank_wind_low", "needs damp_bank_wind > 0 and replan_damping > 0 (the bank it loosens)"),
               TUNE_ERR_INPUT;
    if (o->fly.replan_brake > 0.0 && !(o->fly.replan_gain > 0.0))
        return crane_case_fail(c, "tune", "replan_brake", "needs replan_gain > 0 (the gain watch's fit it reads)"),
               TUNE_ERR_INPUT;
    if (o->fly.replan_brake > 0.0 && o->fly.replan_deficit > 0.0)
        return crane_case_fail(c, "tune", "replan_brake", "not with replan_deficit > 0 (its narrower form: give one of them 0)"),
               TUNE_ERR_INPUT;
    return TUNE_OK;
}

/* ------------------------------------------------------------------ */
/* The handle                                                          */
/* ------------------------------------------------------------------ */
typedef struct flight {
    int ref;          /* index into refs */
    fz_plant plant;
} flight;

typedef struct hist {
    long eval;
    int start;        /* the multi-start's k */
    int stage;        /* 0 start, 1 global, 2 local */
    double J, max_eps;
} hist;

struct tune {
    tune_result status;
    char err[1024];
    tune_opts o;
    char case_path[512];
    plan_spec base;
    double target, cable_start, cable_end, tol;
    fz_engine *start;        /* starting controller */
    fz_engine *best;         /* best so far (same structure) */
    tune_pmap *pm;
    int nz;
    double *z_start, *z_best, *z_last;
    double J_start, eps_start, J_best, eps_best, J_last, eps_last;
    int have_last, best_feasible;
    int nrefs;               /* training refs [0, nd0), validation [nd0, nd0 + nval) */
    tune_ref **refs;
    int nflights;
    flight *flights;         /* training flights */
    tune_fly_result *fres;   /* [max flights] scratch */
    int nslots;
    fz_engine **slot;        /* per thread */
    long nevals;
    double eval_seconds;
    double t0, elapsed;
    int stage;
    nlopt_opt opt;           /* the running optimiser */
    volatile sig_atomic_t *stop;
    int nhist, caphist;
    hist *hist;
    double last_print;
    tune_result run_status;
    int cur_start, nstarts_run, best_start; /* multi-start: the running one, how many ran, the one kept */
    double start_J[TUNE_MAX_STARTS], start_eps[TUNE_MAX_STARTS];
    long start_evals[TUNE_MAX_STARTS];
    double *z_starts;        /* [starts][nz]: every start's best z */
    int start_sel_miss[TUNE_MAX_STARTS]; /* select_plants: misses, worst |eps| (m) per start */
    double start_sel_eps[TUNE_MAX_STARTS];
};

static tune_result fail(tune *t, tune_result r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(t->err, sizeof t->err, fmt, ap);
    va_end(ap);
    return r;
}

const char *tune_error(const tune *t) { return t->err; }
tune_result tune_status(const tune *t) { return t->status; }
const plan_spec *tune_spec(const tune *t) { return &t->base; }
void tune_set_stop_flag(tune *t, volatile sig_atomic_t *flag) { t->stop = flag; }
const fz_engine *tune_best(const tune *t) { return t->best; }
double tune_best_objective(const tune *t) { return t->J_best; }
double tune_best_max_eps(const tune *t) { return t->eps_best; }
double tune_start_max_eps(const tune *t) { return t->eps_start; }
double tune_start_objective(const tune *t) { return t->J_start; }
long tune_evaluations(const tune *t) { return t->nevals; }
double tune_seconds_per_eval(const tune *t) { return t->nevals ? t->eval_seconds / (double)t->nevals : NAN; }

void tune_free(tune *t)
{
    if (!t)
        return;
    fz_engine_free(t->start);
    fz_engine_free(t->best);
    tune_pmap_free(t->pm);
    rtg_free(t->z_start);
    rtg_free(t->z_best);
    rtg_free(t->z_last);
    rtg_free(t->z_starts);
    if (t->refs)
        for (int i = 0; i < t->nrefs; i++)
            tune_ref_free(t->refs[i]);
    rtg_free(t->refs);
    rtg_free(t->flights);
    rtg_free(t->fres);
    if (t->slot)
        for (int i = 0; i < t->nslots; i++)
            fz_engine_free(t->slot[i]);
    rtg_free(t->slot);
    rtg_free(t->hist);
    rtg_free(t);
}

static unsigned long long mix(unsigned long long a, unsigned long long b)
{
    unsigned long long z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

tune *tune_create(crane_case *c, const tune_opts *o, const fz_engine *start)
{
    tune *t = rtg_calloc(1, sizeof *t);
    if (!t)
        return NULL;
    t->status = TUNE_OK;
    t->o = *o;
    t->J_start = t->J_best = t->eps_start = t->eps_best = NAN;
    t->best_start = -1;
    for (int k = 0; k < TUNE_MAX_STARTS; k++) {
        t->start_J[k] = t->start_eps[k] = t->start_sel_eps[k] = NAN;
        t->start_evals[k] = -1;
        t->start_sel_miss[k] = -1;
    }
    snprintf(t->case_path, sizeof t->case_path, "%s", crane_case_path(c) ? crane_case_path(c) : "");
    if (o->nd0 < 1 || o->nd0 > TUNE_MAX_MOVES || o->nval < 0 || o->nval > TUNE_MAX_MOVES || o->nplants < 1 ||
        o->nplants > TUNE_MAX_PLANTS || o->nrobust < 0 || o->nrobust > TUNE_MAX_PLANTS || o->nselect < 0 ||
        o->nselect > TUNE_MAX_PLANTS || o->threads < 1 ||
        o->starts < 1 || o->starts > TUNE_MAX_STARTS) {
        t->status = fail(t, TUNE_ERR_INPUT, "tune: bad option counts (moves, plants, threads, starts)");
        return t;
    }
    char err[512];
    if (plan_spec_from_case(c, &t->base, err, sizeof err) != PLAN_OK) {
        t->status = fail(t, TUNE_ERR_INPUT, "%s", err);
        return t;
    }
    t->base.dt_out = 0.01;
    const crane_move *mv = crane_case_move(c);
    t->target = mv->target;
    t->cable_start = mv->cable_start;
    t->cable_end = mv->cable_end;
    t->tol = mv->landing_tolerance;
    t->start = start ? fz_engine_clone(start) : tune_controller_default(&t->base.limits);
    if (!t->start) {
        t->status = fail(t, TUNE_ERR_NOMEM, "out of memory");
        return t;
    }
    if (fz_engine_status(t->start) != FZ_OK) {
        t->status = fail(t, TUNE_ERR_INPUT, "%s", fz_engine_error(t->start));
        return t;
    }
    if (!tune_is_tracking(t->start, err, sizeof err)) {
        t->status = fail(t, TUNE_ERR_INPUT, "start controller: %s", err);
        return t;
    }
    t->best = fz_engine_clone(t->start);
    t->pm = tune_pmap_create(t->start, o->symmetric);
    if (!t->best || !t->pm) {
        t->status = fail(t, TUNE_ERR_NOMEM, "out of memory");
        return t;
    }
    if (*tune_pmap_error(t->pm)) {
        t->status = fail(t, TUNE_ERR_INPUT, "start controller: %s", tune_pmap_error(t->pm));
        return t;
    }
    t->nz = tune_pmap_count(t->pm);
    size_t nzb = sizeof(double) * (size_t)(t->nz ? t->nz : 1);
    t->z_start = rtg_malloc(nzb);
    t->z_best = rtg_malloc(nzb);
    t->z_last = rtg_malloc(nzb);
    t->z_starts = rtg_malloc(nzb * (size_t)o->starts);
    t->nrefs = o->nd0 + o->nval;
    t->refs = rtg_calloc((size_t)t->nrefs, sizeof *t->refs);
    t->nflights = o->nd0 * o->nplants;
    t->flights = rtg_calloc((size_t)t->nflights, sizeof *t->flights);
    int maxf = t->nflights;
    if (o->nval * (o->nrobust + 1) > maxf)
        maxf = o->nval * (o->nrobust + 1);
    t->fres = rtg_calloc((size_t)maxf, sizeof *t->fres);
    t->nslots = o->threads;
    t->slot = rtg_calloc((size_t)t->nslots, sizeof *t->slot);
    if (!t->z_start || !t->z_best || !t->z_last || !t->z_starts || !t->refs || !t->flights || !t->fres || !t->slot) {
        t->status = fail(t, TUNE_ERR_NOMEM, "out of memory");
        return t;
    }
    for (int i = 0; i < t->nslots; i++)
        if (!(t->slot[i] = fz_engine_clone(t->start))) {
            t->status = fail(t, TUNE_ERR_NOMEM, "out of memory");
            return t;
        }
    tune_pmap_get(t->pm, t->start, t->z_start);
    memcpy(t->z_best, t->z_start, nzb);
    /* the start engine itself is kept as written (the report's "untuned");
     * the tuned structure starts from its z */
    for (int m = 0; m < o->nd0; m++)
        for (int p = 0; p < o->nplants; p++) {
            flight *f = &t->flights[m * o->nplants + p];
            f->ref = m;
            f->plant = o->plants[p];
            if (f->plant.noise_sd > 0.0)
                f->plant.seed = mix(o->seed, (unsigned long long)(m * o->nplants + p));
        }
    return t;
}

/* ------------------------------------------------------------------ */
/* Parallel work                                                       */
/* ------------------------------------------------------------------ */
typedef struct job {
    tune *t;
    int n;                       /* items */
    /* flights */
    const flight *fl;            /* [n] */
    tune_ref *const *refs;       /* per item (flights: refs[fl[i].ref]) */
    tune_fly_result *res;
    tune_result *rc;
    /* planning (fl == NULL; plan_mode 1: the references, 2: their true optima) */
    int plan_mode;
    const double *d0;
    tune_ref **out;
    char (*err)[512];
} job;

static void work_item(void *user, int i, int slot)
{
    job *j = user;
    if (j->plan_mode) {
        plan_spec s = j->t->base;
        plan_spec_set_move(&s, j->t->target, j->d0[i], j->t->cable_start, j->t->cable_end);
        if (j->plan_mode == 1) {
            j->rc[i] = tune_ref_plan_margin(&s, j->t->o.plan_margin, j->t->o.plan_margin_hoist, &j->out[i], j->err[i],
                                            sizeof j->err[i]);
        } else { /* 2: the true time optimum of reference out[i] */
            tune_ref *opt = NULL;
            j->rc[i] = tune_ref_plan(&s, &opt, j->err[i], sizeof j->err[i]);
            if (j->rc[i] == TUNE_OK)
                tune_ref_set_T_true(j->out[i], tune_ref_T(opt));
            tune_ref_free(opt);
        }
    } else {
        const flight *f = &j->fl[i];
        j->rc[i] = tune_fly(j->refs[f->ref], j->t->slot[slot], &f->plant, &j->t->o.fly, NULL, NULL, &j->res[i],
                            j->err[i], sizeof j->err[i]);
    }
}

/* the items of j on the handle's threads, each worker with its own engine slot */
static void run_job(tune *t, job *j)
{
    rtg_parallel_for(j->n, t->nslots, work_item, j);
}

tune_result tune_plan(tune *t)
{
    if (t->status < 0)
        return t->status;
    int n = t->nrefs;
    double *d0 = rtg_malloc(sizeof(double) * (size_t)n);
    tune_result *rc = rtg_calloc((size_t)n, sizeof *rc);
    char(*errs)[512] = rtg_calloc((size_t)n, sizeof *errs);
    if (!d0 || !rc || !errs) {
        rtg_free(d0);
        rtg_free(rc);
        rtg_free(errs);
        return t->status = fail(t, TUNE_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < t->o.nd0; i++)
        d0[i] = t->o.d0[i];
    for (int i = 0; i < t->o.nval; i++)
        d0[t->o.nd0 + i] = t->o.val[i];
    job j = {0};
    j.t = t;
    j.n = n;
    j.plan_mode = 1;
    j.d0 = d0;
    j.out = t->refs;
    j.rc = rc;
    j.err = errs;
    run_job(t, &j);
    tune_result r = TUNE_OK;
    for (int i = 0; i < n; i++)
        if (rc[i] != TUNE_OK) {
            r = fail(t, rc[i], "%s", errs[i]);
            break;
        }
    rtg_free(d0);
    rtg_free(rc);
    rtg_free(errs);
    if (r != TUNE_OK)
        t->status = r;
    return r;
}

tune_result tune_plan_true(tune *t)
{
    if (t->status < 0)
        return t->status;
    if (!t->refs[0] && tune_plan(t) != TUNE_OK)
        return t->status;
    int n = 0;
    double *d0 = rtg_malloc(sizeof(double) * (size_t)t->nrefs);
    tune_ref **which = rtg_malloc(sizeof *which * (size_t)t->nrefs);
    tune_result *rc = rtg_calloc((size_t)t->nrefs, sizeof *rc);
    char(*errs)[512] = rtg_calloc((size_t)t->nrefs, sizeof *errs);
    if (!d0 || !which || !rc || !errs) {
        rtg_free(d0);
        rtg_free(which);
        rtg_free(rc);
        rtg_free(errs);
        return fail(t, TUNE_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < t->nrefs; i++)
        if (isnan(tune_ref_T_true(t->refs[i]))) {
            d0[n] = i < t->o.nd0 ? t->o.d0[i] : t->o.val[i - t->o.nd0];
            which[n++] = t->refs[i];
        }
    tune_result r = TUNE_OK;
    if (n > 0) {
        job j = {0};
        j.t = t;
        j.n = n;
        j.plan_mode = 2;
        j.d0 = d0;
        j.out = which;
        j.rc = rc;
        j.err = errs;
        run_job(t, &j);
        for (int i = 0; i < n; i++)
            if (rc[i] != TUNE_OK) {
                r = fail(t, rc[i], "true time optimum: %s", errs[i]);
                break;
            }
    }
    rtg_free(d0);
    rtg_free(which);
    rtg_free(rc);
    rtg_free(errs);
    return r;
}

/* ------------------------------------------------------------------ */
/* Objective                                                           */
/* ------------------------------------------------------------------ */
static double score(const tune *t, const tune_fly_result *r, tune_result rc, const fz_plant *pl, double *abseps)
{
    if (rc != TUNE_OK || !r->landed || !isfinite(r->eps_m)) {
        *abseps = 1.0;
        return 1e4;
    }
    *abseps = fabs(r->eps_m);
    /* an initial swing is a deviation at t = 0 no controller can avoid: only
     * the excess over it counts */
    double dev = fmax(r->max_track_dev_m - hypot(pl->r_x, pl->r_y), 0.0);
    double a = dev / t->o.dev_scale, b = r->eps_m / t->o.eps_scale;
    double c = (r->T_land - r->T_plan) / (t->o.time_frac * r->T_plan);
    /* the landing time only counts on plants whose hoist does what it is told:
     * a hoist slower than commanded cannot brake as planned and lands early
     * whatever the controller does */
    double wt = pl->hoist_gain == 1.0 && pl->trolley_gain == 1.0 ? t->o.w_time : 0.0;
    return t->o.w_dev * a * a + t->o.w_eps * b * b + wt * c * c;
}

/* Fly the training flights with the slot engines (already set). */
static tune_result eval_slots(tune *t, double *J, double *maxeps)
{
    tune_result *rc = rtg_calloc((size_t)t->nflights, sizeof *rc);
    char(*errs)[512] = rtg_calloc((size_t)t->nflights, sizeof *errs);
    if (!rc || !errs) {
        rtg_free(rc);
        rtg_free(errs);
        return fail(t, TUNE_ERR_NOMEM, "out of memory");
    }
    tune_ref **refs = t->refs;
    job j = {0};
    j.t = t;
    j.n = t->nflights;
    j.fl = t->flights;
    j.refs = refs;
    j.res = t->fres;
    j.rc = rc;
    j.err = errs;
    run_job(t, &j);
    double sum = 0.0, mx = 0.0, me = 0.0;
    tune_result out = TUNE_OK;
    for (int i = 0; i < t->nflights; i++) {
        if (rc[i] == TUNE_ERR_NOMEM || rc[i] == TUNE_ERR_INPUT) {
            out = fail(t, rc[i], "%s", errs[i]);
            break;
        }
        double ae, s = score(t, &t->fres[i], rc[i], &t->flights[i].plant, &ae);
        sum += s;
        if (s > mx) mx = s;
        if (ae > me) me = ae;
    }
    rtg_free(rc);
    rtg_free(errs);
    *J = sum / t->nflights + mx;
    *maxeps = me;
    return out;
}

static void set_slots(tune *t, const double *z)
{
    for (int i = 0; i < t->nslots; i++)
        tune_pmap_set(t->pm, t->slot[i], z);
}

tune_result tune_objective(tune *t, const fz_engine *e, double *J, double *max_eps)
{
    if (t->status < 0)
        return t->status;
    if (!t->refs[0] && tune_plan(t) != TUNE_OK)
        return t->status;
    /* copy e's breakpoints into the slots (same structure required) */
    int np = fz_engine_nparams(e);
    if (np != fz_engine_nparams(t->slot[0]))
        return fail(t, TUNE_ERR_INPUT, "tune_objective: controller of another structure");
    double *p = rtg_malloc(sizeof(double) * (size_t)(np ? np : 1));
    if (!p)
        return fail(t, TUNE_ERR_NOMEM, "out of memory");
    fz_engine_get_params(e, p);
    for (int i = 0; i < t->nslots; i++)
        fz_engine_set_params(t->slot[i], p);
    rtg_free(p);
    return eval_slots(t, J, max_eps);
}

static int better(const tune *t, double J, double me, double Jb, double meb)
{
    int f = me <= t->tol, fb = meb <= t->tol;
    if (isnan(Jb))
        return 1;
    if (f != fb)
        return f;
    return f ? J < Jb : me < meb || (me == meb && J < Jb);
}

static void add_hist(tune *t, double J, double me)
{
    if (t->nhist == t->caphist) {
        int cap = t->caphist ? 2 * t->caphist : 256;
        hist *h = rtg_realloc(t->hist, sizeof *h * (size_t)cap);
        if (!h)
            return;
        t->hist = h;
        t->caphist = cap;
    }
    t->hist[t->nhist++] = (hist){t->nevals, t->cur_start, t->stage, J, me};
}

static void progress(tune *t, int force)
{
    if (!t->o.progress)
        return;
    double el = rtg_now_s() - t->t0;
    static const char *const st[3] = {"start", "global GN_ISRES", "local LN_COBYLA"};
    if (!force && (t->o.progress == 2 ? el - t->last_print < 0.25 : t->nevals % 100 != 0))
        return;
    /* a multi-start names the start: "start 2/3 " on the terminal, "start 2/3: " in a log */
    char who[48] = "";
    if (t->o.starts > 1)
        snprintf(who, sizeof who, t->o.progress == 2 ? "start %d/%d " : "start %d/%d: ", t->cur_start + 1,
                 t->o.starts);
    if (t->o.progress == 2) {
        fprintf(stderr, "\rrtg tune: %s%-16s eval %6ld  best J %.6g  max|eps| %.2f mm  %.1f s   ", who, st[t->stage],
                t->nevals, t->J_best, 1e3 * t->eps_best, el);
        if (force)
            fputc('\n', stderr);
    } else {
        fprintf(stderr, "rtg tune: %s%s: %ld evaluations, best J %.6g, max|eps| %.2f mm, %.1f s\n", who, st[t->stage],
                t->nevals, t->J_best, 1e3 * t->eps_best, el);
    }
    t->last_print = el;
    fflush(stderr);
}

/* one evaluation at z (cached: NLopt asks for f and c at the same point) */
static int evaluate(tune *t, const double *z)
{
    if (t->have_last && !memcmp(z, t->z_last, sizeof(double) * (size_t)t->nz))
        return 0;
    double t1 = rtg_now_s();
    set_slots(t, z);
    double J, me;
    tune_result r = eval_slots(t, &J, &me);
    t->eval_seconds += rtg_now_s() - t1;
    if (r != TUNE_OK) {
        t->run_status = r;
        return -1;
    }
    t->nevals++;
    memcpy(t->z_last, z, sizeof(double) * (size_t)t->nz);
    t->have_last = 1;
    t->J_last = J;
    t->eps_last = me;
    if (better(t, J, me, t->J_best, t->eps_best)) {
        t->J_best = J;
        t->eps_best = me;
        memcpy(t->z_best, z, sizeof(double) * (size_t)t->nz);
        add_hist(t, J, me);
        progress(t, 0);
    } else {
        progress(t, 0);
    }
    return 0;
}

/* evaluate at z for NLopt; on a stop request or a failure stop NLopt */
static int nlopt_eval(tune *t, const double *z)
{
    if ((t->stop && *t->stop) || evaluate(t, z) < 0) {
        if (t->stop && *t->stop)
            t->run_status = TUNE_INTERRUPTED;
        nlopt_force_stop(t->opt);
        return -1;
    }
    return 0;
}

static double f_obj(unsigned n, const double *z, double *grad, void *data)
{
    (void)n;
    (void)grad;
    tune *t = data;
    return nlopt_eval(t, z) ? HUGE_VAL : t->J_last;
}

static double f_con(unsigned n, const double *z, double *grad, void *data)
{
    (void)n;
    (void)grad;
    tune *t = data;
    return nlopt_eval(t, z) ? HUGE_VAL : t->eps_last / t->tol - 1.0;
}

static tune_result stage(tune *t, nlopt_algorithm alg, int maxeval, int st)
{
    if (maxeval <= 0 || t->nz == 0)
        return TUNE_OK;
    nlopt_opt opt = nlopt_create(alg, (unsigned)t->nz);
    if (!opt)
        return fail(t, TUNE_ERR_NOMEM, "out of memory (nlopt_create)");
    t->opt = opt;
    t->stage = st;
    double *lb = rtg_malloc(sizeof(double) * (size_t)t->nz), *ub = rtg_malloc(sizeof(double) * (size_t)t->nz);
    double *x = rtg_malloc(sizeof(double) * (size_t)t->nz);
    if (!lb || !ub || !x) {
        rtg_free(lb);
        rtg_free(ub);
        rtg_free(x);
        nlopt_destroy(opt);
        return fail(t, TUNE_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < t->nz; i++) {
        lb[i] = -TUNE_Z_MAX;
        ub[i] = TUNE_Z_MAX;
        x[i] = t->z_best[i];
    }
    if (rtg_fault_point("nlopt"))
        lb[0] = ub[0] + 1.0; /* test builds: an empty box, which NLopt rejects */
    nlopt_set_lower_bounds(opt, lb);
    nlopt_set_upper_bounds(opt, ub);
    nlopt_set_min_objective(opt, f_obj, t);
    nlopt_add_inequality_constraint(opt, f_con, t, 1e-6);
    nlopt_set_maxeval(opt, maxeval);
    if (alg == NLOPT_GN_ISRES)
        nlopt_set_population(opt, (unsigned)(t->o.global_population > 0 ? t->o.global_population : 4 * (t->nz + 1)));
    else {
        nlopt_set_initial_step1(opt, 0.5);
        nlopt_set_xtol_rel(opt, 1e-4);
    }
    double f = 0.0;
    t->run_status = TUNE_OK;
    long ev0 = t->nevals;
    nlopt_result nr = nlopt_optimize(opt, x, &f);
    char said[256] = "";
    if (nr < 0 && nlopt_get_errmsg(opt))
        snprintf(said, sizeof said, "; NLopt said: %s", nlopt_get_errmsg(opt));
    nlopt_destroy(opt);
    t->opt = NULL;
    rtg_free(lb);
    rtg_free(ub);
    rtg_free(x);
    progress(t, 1);
    if (t->run_status != TUNE_OK)
        return t->run_status;
    if (nr < 0 && nr != NLOPT_FORCED_STOP && nr != NLOPT_ROUNDOFF_LIMITED)
        return fail(t, TUNE_ERR_NLOPT,
                    "NLopt failed: %s in the %s stage (%s) after %ld of its %d evaluations (%ld in all; best so far "
                    "J = %.6g, worst landing error %.4g mm)%s; try: another --seed, a different [tune] %s, or "
                    "start from another controller (--fis)",
                    nlopt_result_to_string(nr), st == 1 ? "global" : "local", nlopt_algorithm_name(alg),
                    t->nevals - ev0, maxeval, t->nevals, t->J_best, 1e3 * t->eps_best, said,
                    st == 1 ? "global_population or global_maxeval" : "local_maxeval");
    return TUNE_OK;
}

unsigned tune_start_seed(unsigned seed, int k)
{
    if (k <= 0)
        return seed;
    return (unsigned)(mix(seed, 0x5eedull + (unsigned long long)k) & 0x7fffffffull);
}

int tune_starts_run(const tune *t) { return t->nstarts_run; }
int tune_best_start(const tune *t) { return t->best_start; }
double tune_start_J(const tune *t, int k, double *max_eps, long *evals)
{
    int ok = k >= 0 && k < t->nstarts_run;
    if (max_eps)
        *max_eps = ok ? t->start_eps[k] : NAN;
    if (evals)
        *evals = ok ? t->start_evals[k] : -1;
    return ok ? t->start_J[k] : NAN;
}

/* select_plants (tune_start_select): fly every start's controller on the
 * select plants at all moves, count its misses and its worst |eps|; returns
 * the start to keep, or -1 (message on t). */
static int select_start(tune *t)
{
    const tune_opts *o = &t->o;
    int n = (o->nd0 + o->nval) * o->nselect;
    size_t nz = (size_t)(t->nz ? t->nz : 1);
    tune_fly_result *res = rtg_calloc((size_t)n, sizeof *res);
    fz_engine *e = fz_engine_clone(t->best);
    int ks = -1;
    if (!res || !e) {
        fail(t, TUNE_ERR_NOMEM, "out of memory");
        goto out;
    }
    for (int k = 0; k < t->nstarts_run; k++) {
        if (tune_pmap_set(t->pm, e, t->z_starts + (size_t)k * nz) != FZ_OK) {
            fail(t, TUNE_ERR_MODEL, "select_plants: start %d's controller: %s", k, fz_engine_error(e));
            goto out;
        }
        if (tune_fly_set(t, e, 3, res, NULL, NULL, n) != n)
            goto out;
        int miss = 0;
        double worst = 0.0;
        for (int i = 0; i < n; i++) {
            const tune_fly_result *q = &res[i];
            double ae = q->landed && isfinite(q->eps_m) ? fabs(q->eps_m) : HUGE_VAL;
            miss += !q->landed || ae > t->tol || !(q->T_land <= 1.05 * q->T_opt) || !(q->v_land_m_s <= 0.2);
            if (ae > worst)
                worst = ae;
        }
        t->start_sel_miss[k] = miss;
        t->start_sel_eps[k] = worst;
        /* a start that meets the training constraint first (rtg tune's training requirement) */
        int f = t->start_eps[k] <= t->tol, fs = ks >= 0 && t->start_eps[ks] <= t->tol;
        if (ks < 0 || f > fs || (f == fs && miss < t->start_sel_miss[ks]) ||
            (f == fs && miss == t->start_sel_miss[ks] &&
             (worst < t->start_sel_eps[ks] ||
              (worst == t->start_sel_eps[ks] &&
               better(t, t->start_J[k], t->start_eps[k], t->start_J[ks], t->start_eps[ks])))))
            ks = k;
        if (t->o.progress) {
            fprintf(stderr, "rtg tune: start %d/%d on the %d select plants: %d of %d flights miss, worst |eps| %.2f mm\n",
                    k + 1, t->o.starts, o->nselect, miss, n, 1e3 * worst);
            fflush(stderr);
        }
    }
out:
    fz_engine_free(e);
    rtg_free(res);
    return ks;
}

int tune_start_select(const tune *t, int k, double *worst_eps)
{
    int ok = k >= 0 && k < t->nstarts_run;
    if (worst_eps)
        *worst_eps = ok ? t->start_sel_eps[k] : NAN;
    return ok ? t->start_sel_miss[k] : -1;
}

tune_result tune_write_start_fll(tune *t, int k, FILE *f)
{
    if (k < 0 || k >= t->nstarts_run)
        return fail(t, TUNE_ERR_INPUT, "start %d not run", k);
    fz_engine *e = fz_engine_clone(t->best);
    if (!e)
        return fail(t, TUNE_ERR_NOMEM, "out of memory");
    tune_result r = TUNE_OK;
    if (tune_pmap_set(t->pm, e, t->z_starts + (size_t)k * (size_t)(t->nz ? t->nz : 1)) != FZ_OK ||
        fz_engine_write(e, f) != FZ_OK)
        r = fail(t, TUNE_ERR_IO, "%s", fz_engine_error(e));
    fz_engine_free(e);
    return r;
}

/* Multi-start: start k runs both stages from the start controller with
 * NLopt seeded by tune_start_seed(seed, k); the training flights (and their
 * noise, seeded by seed) are the same for every start, so their objectives
 * compare, and the start with the better training result (better(): feasible
 * first, then J) is kept; a tie keeps the earlier start. Nothing else
 * (validation, robustness, the family) enters the choice. Each start is as
 * repeatable as the single tuning, so the result does not depend on -j. */
tune_result tune_run(tune *t)
{
    if (t->status < 0)
        return t->status;
    t->t0 = rtg_now_s();
    t->last_print = -1.0;
    if (!t->refs[0] && tune_plan(t) != TUNE_OK)
        return t->status;
    size_t nzb = sizeof(double) * (size_t)(t->nz ? t->nz : 1);
    double *zk = rtg_malloc(nzb);
    if (!zk)
        return t->status = fail(t, TUNE_ERR_NOMEM, "out of memory");
    nlopt_srand(t->o.seed);
    /* the start: evaluated first (and the starting point of both stages' search) */
    t->stage = 0;
    t->cur_start = 0;
    t->nstarts_run = 0;
    t->best_start = -1;
    t->J_best = t->eps_best = NAN;
    t->have_last = 0;
    if (evaluate(t, t->z_start) < 0) {
        rtg_free(zk);
        return t->status = t->run_status;
    }
    t->J_start = t->J_last;
    t->eps_start = t->eps_last;
    tune_result r = TUNE_OK;
    double Jk = NAN, ek = NAN; /* the best start so far (zk) */
    for (int k = 0; k < t->o.starts; k++) {
        t->cur_start = k;
        long ev0 = t->nevals;
        if (k > 0) { /* a fresh search from the start controller */
            nlopt_srand(tune_start_seed(t->o.seed, k));
            t->J_best = t->J_start;
            t->eps_best = t->eps_start;
            memcpy(t->z_best, t->z_start, nzb);
        }
        if (!(t->stop && *t->stop))
            r = stage(t, NLOPT_GN_ISRES, t->o.global_maxeval, 1);
        else
            r = TUNE_INTERRUPTED;
        if (r == TUNE_OK)
            r = stage(t, NLOPT_LN_COBYLA, t->o.local_maxeval, 2);
        if (r < 0)
            break;
        t->start_J[k] = t->J_best;
        t->start_eps[k] = t->eps_best;
        t->start_evals[k] = t->nevals - ev0;
        memcpy(t->z_starts + (size_t)k * (nzb / sizeof(double)), t->z_best, nzb);
        t->nstarts_run = k + 1;
        if (t->best_start < 0 || better(t, t->J_best, t->eps_best, Jk, ek)) {
            t->best_start = k;
            Jk = t->J_best;
            ek = t->eps_best;
            memcpy(zk, t->z_best, nzb);
        }
        if (t->o.progress && t->o.starts > 1) {
            fprintf(stderr, "rtg tune: start %d/%d (NLopt seed %u): J %.6g, training max|eps| %.2f mm%s\n", k + 1,
                    t->o.starts, tune_start_seed(t->o.seed, k), t->J_best, 1e3 * t->eps_best,
                    t->best_start == k ? " (best so far)" : "");
            fflush(stderr);
        }
        if (r != TUNE_OK)
            break;
    }
    /* select plants: the kept start is the one that misses fewest of their flights */
    if (r == TUNE_OK && t->o.nselect > 0 && t->nstarts_run > 0) {
        int ks = select_start(t);
        if (ks < 0) {
            rtg_free(zk);
            return t->status = TUNE_ERR_MODEL;
        }
        t->best_start = ks;
        Jk = t->start_J[ks];
        ek = t->start_eps[ks];
        memcpy(zk, t->z_starts + (size_t)ks * (nzb / sizeof(double)), nzb);
    }
    if (t->best_start >= 0) { /* the kept start's controller */
        t->J_best = Jk;
        t->eps_best = ek;
        memcpy(t->z_best, zk, nzb);
    }
    rtg_free(zk);
    t->elapsed = rtg_now_s() - t->t0;
    if (r == TUNE_INTERRUPTED) /* also when the stop came before a stage started (the report's status) */
        t->run_status = TUNE_INTERRUPTED;
    /* the best so far into t->best, whatever happened */
    tune_pmap_set(t->pm, t->best, t->z_best);
    if (r < 0)
        t->status = r;
    return r;
}

/* ------------------------------------------------------------------ */
/* Reports                                                             */
/* ------------------------------------------------------------------ */
int tune_fly_set(tune *t, const fz_engine *e, int which, tune_fly_result *res, double *d0, const char **pname, int max)
{
    if (t->status < 0)
        return -1;
    if (!t->refs[0] && tune_plan(t) != TUNE_OK)
        return -1;
    int n = 0;
    const tune_opts *o = &t->o;
    n = which == 0 ? t->nflights : which == 1 ? o->nval : which == 2 ? o->nval * o->nrobust
                                                       : (o->nd0 + o->nval) * o->nselect;
    if (n > max || n == 0)
        return n == 0 ? 0 : (fail(t, TUNE_ERR_INPUT, "tune_fly_set: %d flights, room for %d", n, max), -1);
    flight *fl = rtg_calloc((size_t)n, sizeof *fl);
    tune_result *rc = rtg_calloc((size_t)n, sizeof *rc);
    char(*errs)[512] = rtg_calloc((size_t)n, sizeof *errs);
    int np = fz_engine_nparams(e);
    double *p = rtg_malloc(sizeof(double) * (size_t)(np ? np : 1));
    if (!fl || !rc || !errs || !p) {
        rtg_free(fl);
        rtg_free(rc);
        rtg_free(errs);
        rtg_free(p);
        fail(t, TUNE_ERR_NOMEM, "out of memory");
        return -1;
    }
    if (which == 0)
        memcpy(fl, t->flights, sizeof *fl * (size_t)n);
    else if (which == 3)
        for (int i = 0; i < n; i++) {
            fl[i].ref = i / o->nselect;
            fl[i].plant = o->select[i % o->nselect];
        }
    else
        for (int i = 0; i < n; i++) {
            fl[i].ref = o->nd0 + (which == 1 ? i : i / o->nrobust);
            if (which == 1)
                fz_plant_nominal(&fl[i].plant);
            else
                fl[i].plant = o->robust[i % o->nrobust];
        }
    /* slot engines: clones of e (fresh; e may have another structure) */
    fz_engine **save = t->slot;
    fz_engine **tmp = rtg_calloc((size_t)t->nslots, sizeof *tmp);
    int ok = tmp != NULL;
    for (int i = 0; ok && i < t->nslots; i++)
        ok = (tmp[i] = fz_engine_clone(e)) != NULL;
    if (ok) {
        t->slot = tmp;
        job j = {0};
        j.t = t;
        j.n = n;
        j.fl = fl;
        j.refs = t->refs;
        j.res = res;
        j.rc = rc;
        j.err = errs;
        run_job(t, &j);
        t->slot = save;
        for (int i = 0; i < n; i++) {
            if (d0)
                d0[i] = tune_ref_d0(t->refs[fl[i].ref]);
            if (pname)
                pname[i] = which == 0 ? o->plants[i % o->nplants].name
                         : which == 1 ? "nominal"
                         : which == 2 ? o->robust[i % o->nrobust].name
                                      : o->select[i % o->nselect].name;
            if (rc[i] != TUNE_OK && rc[i] != TUNE_ERR_MODEL) {
                fail(t, rc[i], "%s", errs[i]);
                ok = 0;
            }
        }
    } else {
        fail(t, TUNE_ERR_NOMEM, "out of memory");
    }
    if (tmp)
        for (int i = 0; i < t->nslots; i++)
            fz_engine_free(tmp[i]);
    rtg_free(tmp);
    rtg_free(fl);
    rtg_free(rc);
    rtg_free(errs);
    rtg_free(p);
    return ok ? n : -1;
}


/* Does controller e meet the requirements (issue 6)? Validation flights
 * (nominal plant): landed, tracking deviation <= track tolerance, |eps| <=
 * landing tolerance, |T_land - T_plan| <= time_frac T_plan; robustness
 * flights: landed with |eps| <= landing tolerance; training flights: the
 * optimiser's constraint max |eps| <= landing tolerance. */
int tune_check(tune *t, const fz_engine *e, tune_check_result *cr)
{
    memset(cr, 0, sizeof *cr);
    const tune_opts *o = &t->o;
    int maxn = t->nflights;
    if (o->nval * o->nrobust > maxn) maxn = o->nval * o->nrobust;
    if (o->nval > maxn) maxn = o->nval;
    if (maxn < 1) maxn = 1;
    tune_fly_result *r = rtg_calloc((size_t)maxn, sizeof *r);
    double *d0 = rtg_calloc((size_t)maxn, sizeof *d0);
    const char **pn = rtg_calloc((size_t)maxn, sizeof *pn);
    if (!r || !d0 || !pn) {
        rtg_free(r);
        rtg_free(d0);
        rtg_free(pn);
        fail(t, TUNE_ERR_NOMEM, "out of memory");
        return -1;
    }
    size_t len = 0;
#define NOTE(...)                                                                                                      \
    do {                                                                                                               \
        if (len < sizeof cr->msg - 1) {                                                                                \
            int k_ = snprintf(cr->msg + len, sizeof cr->msg - len, __VA_ARGS__);                                      \
            if (k_ > 0) len += (size_t)k_;                                                                             \
            if (len > sizeof cr->msg - 1) len = sizeof cr->msg - 1;                                                    \
        }                                                                                                              \
    } while (0)
    int rc = 0;
    for (int w = 0; w < 3 && rc == 0; w++) {
        int n = tune_fly_set(t, e, w, r, d0, pn, maxn);
        if (n < 0) {
            rc = -1;
            break;
        }
        for (int i = 0; i < n; i++) {
            double ae = r[i].landed && isfinite(r[i].eps_m) ? fabs(r[i].eps_m) : HUGE_VAL;
            double trel = fabs(r[i].T_land - r[i].T_plan) / r[i].T_plan;
            if (w == 0) {
                if (ae > cr->train_max_eps) cr->train_max_eps = ae;
                if (ae > t->tol) {
                    cr->train_fail++;
                    NOTE("; training D0 %g m %s: |eps| %.2f mm > %g mm", d0[i], pn[i], 1e3 * ae, 1e3 * t->tol);
                }
            } else if (w == 1) {
                if (ae > cr->val_max_eps) cr->val_max_eps = ae;
                if (r[i].max_track_dev_m > cr->val_max_dev) cr->val_max_dev = r[i].max_track_dev_m;
                if (trel > cr->val_max_trel) cr->val_max_trel = trel;
                if (!r[i].landed || ae > t->tol || !(r[i].max_track_dev_m <= o->dev_scale) || trel > o->time_frac) {
                    cr->val_fail++;
                    NOTE("; validation D0 %g m: %s, tracking %.2f mm, |eps| %.2f mm, T_land %.3f s vs plan %.3f s", d0[i],
                         r[i].landed ? "landed" : "did not land", 1e3 * r[i].max_track_dev_m, 1e3 * ae, r[i].T_land,
                         r[i].T_plan);
                }
            } else {
                if (ae > cr->rob_max_eps) cr->rob_max_eps = ae;
                if (ae > t->tol) {
                    cr->rob_fail++;
                    NOTE("; robustness D0 %g m %s: %s |eps| %.2f mm > %g mm", d0[i], pn[i],
                         r[i].landed ? "" : "did not land,", 1e3 * ae, 1e3 * t->tol);
                }
            }
        }
    }
#undef NOTE
    cr->met = rc == 0 && !cr->val_fail && !cr->rob_fail && !cr->train_fail;
    if (len > 2)
        memmove(cr->msg, cr->msg + 2, len - 1); /* drop the leading "; " */
    rtg_free(r);
    rtg_free(d0);
    rtg_free(pn);
    return rc;
}

/* per-plant summary of one set: worst |eps|, largest tracking deviation,
 * largest |T_land / T_plan - 1| and T_land / T_opt - 1 */
static void json_summary(rtg_json *j, const tune_fly_result *r, const char **pn, int n)
{
    for (int i = 0; i < n; i++) {
        int seen = 0;
        for (int k = 0; k < i; k++)
            if (!strcmp(pn[k], pn[i]))
                seen = 1;
        if (seen)
            continue;
        double me = 0, md = 0, mt = 0, mto = -HUGE_VAL;
        int nland = 0, cnt = 0;
        for (int k = i; k < n; k++) {
            if (strcmp(pn[k], pn[i]))
                continue;
            cnt++;
            nland += r[k].landed;
            double ae = r[k].landed ? fabs(r[k].eps_m) : HUGE_VAL;
            if (ae > me) me = ae;
            if (r[k].max_track_dev_m > md) md = r[k].max_track_dev_m;
            double tr = fabs(r[k].T_land / r[k].T_plan - 1.0), to = r[k].T_land / r[k].T_opt - 1.0;
            if (tr > mt) mt = tr;
            if (to > mto) mto = to;
        }
        rtg_json_object(j, NULL);
        rtg_json_str(j, "plant", pn[i]);
        rtg_json_int(j, "flights", cnt);
        rtg_json_int(j, "landed", nland);
        rtg_json_num(j, "max_abs_eps_m", me, 17);
        rtg_json_num(j, "max_track_dev_m", md, 17);
        rtg_json_num(j, "max_abs_T_rel_err", mt, 17);
        rtg_json_num(j, "max_T_rel_opt", mto, 17);
        rtg_json_end(j);
    }
}

tune_result tune_write_fll(tune *t, FILE *f)
{
    if (fz_engine_write(t->best, f) != FZ_OK)
        return fail(t, TUNE_ERR_IO, "%s", fz_engine_error(t->best));
    return TUNE_OK;
}

static void json_flight(rtg_json *j, const char *key, const tune_fly_result *r)
{
    rtg_json_object(j, key);
    rtg_json_bool(j, "landed", r->landed);
    rtg_json_bool(j, "within", r->within);
    rtg_json_num(j, "max_track_dev_m", r->max_track_dev_m, 17);
    rtg_json_num(j, "eps_m", r->eps_m, 17);
    rtg_json_num(j, "T_land", r->T_land, 17);
    rtg_json_num(j, "T_plan", r->T_plan, 17);
    rtg_json_num(j, "T_rel_err", (r->T_land - r->T_plan) / r->T_plan, 17);
    rtg_json_num(j, "T_opt", r->T_opt, 17);
    rtg_json_num(j, "T_rel_opt", (r->T_land - r->T_opt) / r->T_opt, 17);
    rtg_json_num(j, "T_plan_over_opt", r->T_plan / r->T_opt - 1.0, 17);
    rtg_json_num(j, "v_land_m_s", r->v_land_m_s, 17);
    rtg_json_end(j);
}

tune_result tune_write_report(tune *t, FILE *f)
{
    const tune_opts *o = &t->o;
    int maxn = t->nflights;
    if (o->nval * o->nrobust > maxn) maxn = o->nval * o->nrobust;
    if (o->nval > maxn) maxn = o->nval;
    if (maxn < 1) maxn = 1;
    tune_fly_result *a = rtg_calloc((size_t)maxn, sizeof *a), *b = rtg_calloc((size_t)maxn, sizeof *b);
    double *d0 = rtg_calloc((size_t)maxn, sizeof *d0);
    const char **pn = rtg_calloc((size_t)maxn, sizeof *pn);
    if (!a || !b || !d0 || !pn) {
        rtg_free(a);
        rtg_free(b);
        rtg_free(d0);
        rtg_free(pn);
        return fail(t, TUNE_ERR_NOMEM, "out of memory");
    }
    /* the true time optima of the moves (for T_opt; nothing when the margins are 1) */
    if (tune_plan_true(t) != TUNE_OK)
        fprintf(stderr, "rtg tune: %s (T_opt reported as null)\n", t->err);
    tune_check_result ct, cu;
    if (tune_check(t, t->best, &ct) || tune_check(t, t->start, &cu)) {
        rtg_free(a);
        rtg_free(b);
        rtg_free(d0);
        rtg_free(pn);
        return t->status < 0 ? t->status : TUNE_ERR_MODEL;
    }
    rtg_json j;
    rtg_json_init(&j, f);
    rtg_json_object(&j, NULL);
    rtg_json_str(&j, "case", t->case_path);
    rtg_json_str(&j, "status", t->run_status == TUNE_INTERRUPTED ? "interrupted" : "success");
    rtg_json_int(&j, "seed", o->seed);
    rtg_json_int(&j, "threads", o->threads);
    rtg_json_bool(&j, "symmetric", o->symmetric);
    rtg_json_num(&j, "plan_margin", o->plan_margin, 17);
    rtg_json_num(&j, "plan_margin_hoist", o->plan_margin_hoist, 17);
    rtg_json_object(&j, "requirements");
    rtg_json_bool(&j, "met", ct.met);
    rtg_json_bool(&j, "untuned_met", cu.met);
    rtg_json_int(&j, "validation_failures", ct.val_fail);
    rtg_json_int(&j, "robustness_failures", ct.rob_fail);
    rtg_json_int(&j, "training_failures", ct.train_fail);
    rtg_json_object(&j, "tolerances");
    rtg_json_num(&j, "track_m", o->dev_scale, 17);
    rtg_json_num(&j, "eps_m", t->tol, 17);
    rtg_json_num(&j, "T_rel", o->time_frac, 17);
    rtg_json_end(&j);
    rtg_json_str(&j, "failures", ct.msg);
    rtg_json_end(&j);
    rtg_json_int(&j, "nparams", t->nz);
    rtg_json_int(&j, "nbreakpoints", fz_engine_nparams(t->best));
    rtg_json_object(&j, "algorithms");
    rtg_json_str(&j, "global", "GN_ISRES");
    rtg_json_int(&j, "global_maxeval", o->global_maxeval);
    rtg_json_int(&j, "global_population", o->global_population > 0 ? o->global_population : 4 * (t->nz + 1));
    rtg_json_str(&j, "local", "LN_COBYLA");
    rtg_json_int(&j, "local_maxeval", o->local_maxeval);
    rtg_json_int(&j, "starts", o->starts);
    rtg_json_end(&j);
    /* the multi-start: every start's training result, the one kept */
    rtg_json_object(&j, "multistart");
    rtg_json_int(&j, "starts", o->starts);
    rtg_json_int(&j, "kept", t->best_start);
    rtg_json_str(&j, "selection", o->nselect > 0 ? "the training constraint met first, then the fewest misses on "
                                                    "the select plants, their worst |eps|, the training objective"
                                                  : "the best training objective (feasible max|eps| first, then J)");
    rtg_json_int(&j, "select_plants", o->nselect);
    rtg_json_array(&j, "runs");
    for (int k = 0; k < t->nstarts_run; k++) {
        rtg_json_object(&j, NULL);
        rtg_json_int(&j, "start", k);
        rtg_json_int(&j, "nlopt_seed", (long)tune_start_seed(o->seed, k));
        rtg_json_num(&j, "J", t->start_J[k], 17);
        rtg_json_num(&j, "max_eps_m", t->start_eps[k], 17);
        rtg_json_int(&j, "evaluations", t->start_evals[k]);
        if (o->nselect > 0) {
            rtg_json_int(&j, "select_misses", t->start_sel_miss[k]);
            rtg_json_num(&j, "select_max_eps_m", t->start_sel_eps[k], 17);
        }
        rtg_json_end(&j);
    }
    rtg_json_end(&j);
    rtg_json_end(&j);
    char def[512];
    snprintf(def, sizeof def,
             "J = mean_f s_f + max_f s_f, s_f = w_dev (dev/%g m)^2 + w_eps (eps/%g m)^2 + w_time ((T_land - "
             "T_plan)/(%g T_plan))^2 (T_plan: the reference plan's T; dev: excess over the initial swing; time: "
             "plants with true drives only); constraint max|eps| <= %g m",
             o->dev_scale, o->eps_scale, o->time_frac, t->tol);
    rtg_json_object(&j, "objective");
    rtg_json_str(&j, "definition", def);
    rtg_json_num(&j, "w_dev", o->w_dev, 17);
    rtg_json_num(&j, "w_eps", o->w_eps, 17);
    rtg_json_num(&j, "w_time", o->w_time, 17);
    rtg_json_num(&j, "start", t->J_start, 17);
    rtg_json_num(&j, "start_max_eps_m", t->eps_start, 17);
    rtg_json_num(&j, "best", t->J_best, 17);
    rtg_json_num(&j, "best_max_eps_m", t->eps_best, 17);
    rtg_json_int(&j, "evaluations", t->nevals);
    rtg_json_num(&j, "seconds_per_evaluation", tune_seconds_per_eval(t), 17);
    rtg_json_num(&j, "elapsed_s", t->elapsed, 17);
    rtg_json_end(&j);
    rtg_json_array(&j, "training_moves");
    for (int i = 0; i < o->nd0; i++)
        rtg_json_num(&j, NULL, o->d0[i], 17);
    rtg_json_end(&j);
    rtg_json_array(&j, "validation_moves");
    for (int i = 0; i < o->nval; i++)
        rtg_json_num(&j, NULL, o->val[i], 17);
    rtg_json_end(&j);
    rtg_json_array(&j, "training_plants");
    for (int i = 0; i < o->nplants; i++)
        rtg_json_str(&j, NULL, o->plants[i].name);
    rtg_json_end(&j);
    rtg_json_array(&j, "robustness_plants");
    for (int i = 0; i < o->nrobust; i++)
        rtg_json_str(&j, NULL, o->robust[i].name);
    rtg_json_end(&j);
    rtg_json_array(&j, "history");
    static const char *const st[3] = {"start", "global", "local"};
    for (int i = 0; i < t->nhist; i++) {
        rtg_json_object(&j, NULL);
        rtg_json_int(&j, "evaluation", t->hist[i].eval);
        rtg_json_int(&j, "start", t->hist[i].start);
        rtg_json_str(&j, "stage", st[t->hist[i].stage]);
        rtg_json_num(&j, "J", t->hist[i].J, 17);
        rtg_json_num(&j, "max_eps_m", t->hist[i].max_eps, 17);
        rtg_json_end(&j);
    }
    rtg_json_end(&j);
    static const char *const sect[3] = {"training", "validation", "robustness"};
    tune_result out = TUNE_OK;
    for (int w = 0; w < 3; w++) {
        int n = tune_fly_set(t, t->best, w, a, d0, pn, maxn);
        int m = n >= 0 ? tune_fly_set(t, t->start, w, b, NULL, NULL, maxn) : -1;
        if (n < 0 || m != n) {
            out = t->status < 0 ? t->status : TUNE_ERR_MODEL;
            break;
        }
        rtg_json_array(&j, sect[w]);
        for (int i = 0; i < n; i++) {
            rtg_json_object(&j, NULL);
            rtg_json_num(&j, "d0", d0[i], 17);
            rtg_json_str(&j, "plant", pn[i]);
            json_flight(&j, "tuned", &a[i]);
            json_flight(&j, "untuned", &b[i]);
            rtg_json_end(&j);
        }
        rtg_json_end(&j);
        char key[64];
        snprintf(key, sizeof key, "%s_summary", sect[w]);
        rtg_json_object(&j, key);
        rtg_json_array(&j, "tuned");
        json_summary(&j, a, pn, n);
        rtg_json_end(&j);
        rtg_json_array(&j, "untuned");
        json_summary(&j, b, pn, n);
        rtg_json_end(&j);
        rtg_json_end(&j);
    }
    while (j.depth > 0)
        rtg_json_end(&j);
    rtg_free(a);
    rtg_free(b);
    rtg_free(d0);
    rtg_free(pn);
    if (out == TUNE_OK && ferror(f))
        out = fail(t, TUNE_ERR_IO, "write error");
    return out;
}
