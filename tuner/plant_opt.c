/* plant_opt.c: the time optimum of a move on the plant itself (issue 16).
 *
 * T_opt, the base of every landing-time figure, is the move's optimum on the
 * MODEL. Where a plant cannot physically follow that trajectory (three times
 * the swing damping, a weak drive at its limit, a steady wind), no
 * controller lands by T_opt; the honest yardstick for such a plant is the
 * move planned on the plant: tune_plant_T_opt plans the reference's move at
 * its true limits with what the model can say of the plant:
 *   - damping and payload as the plant's (fz_plant_params);
 *   - each drive's acceleration limit times its gain (the loop saturates the
 *     command at the limit, the drive gives gain times the command; the speed
 *     limit stays: the loop caps the measured speed);
 *   - the initial swing and its rate added to the start state.
 * Not described, so not in it: drive lags, noise, the camera's delay and
 * rate, the cable sensor's offset (all information, not capacity: the plant
 * itself moves as the model's there), and the wind: the planner's end state
 * (at rest, r_x = 0, the trolley over the target) is no equilibrium under a
 * steady force, so a plan with the force in the model is not the plant's
 * optimum (wind_2kN_against at 12 m: that plan takes 1.067 T_opt, the tuned
 * controller lands at 1.011; combined_strong's -2 kN has no such plan at
 * all). T_plant is the time optimum of the plant without its wind.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tune_impl.h"

tune_result tune_plant_T_opt(const tune_ref *ref, const fz_plant *pl, double *T, char *err, size_t errlen)
{
    *T = NAN;
    plan_spec s = ref->spec;
    s.limits = ref->act;
    s.print_level = 0;
    fz_plant_params(pl, &ref->spec.params, &s.params);
    const double gain[CRANE_NU] = {pl->gantry_gain, pl->gantry_gain, pl->gantry_gain, pl->trolley_gain,
                                   pl->hoist_gain};
    for (int i = 0; i < CRANE_NU; i++)
        s.limits.acc[i] *= gain[i];
    s.x0[CRANE_R_X] += pl->r_x;
    s.x0[CRANE_R_Y] += pl->r_y;
    s.x0[CRANE_RATE(CRANE_R_X)] += pl->v_r_x;
    s.x0[CRANE_RATE(CRANE_R_Y)] += pl->v_r_y;
    plan *p = NULL;
    char why[1024];
    tune_result q = tune_solve_plan(&s, &p, why, sizeof why);
    if (q != TUNE_OK) {
        snprintf(err, errlen, "plant %s, D0 = %g m: %s", pl->name, ref->d0, why);
        return q;
    }
    *T = plan_get_T(p);
    plan_free(p);
    return TUNE_OK;
}
