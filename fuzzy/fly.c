/* fly.c: the thesis's fuzzy controller in closed loop with the crane model
 * (thesis ch. 7, 7.1.1-7.1.3; ../shared/model.md "The thesis controller").
 *
 * Task (2D, XZ plane): gantry still; container top centre at the origin;
 * trolley at height z_T above it; the spreader starts at rest under the
 * trolley at l = cable_start, the trolley at global X = target + d0 (the
 * model's convention, D_x = x_c - x_T0 = -d0). Every control period T_c
 * (0.01 s, the thesis's step) the controller reads
 *     Dx = x_c - x_T (global),  vT = x_T',  D = z_s,  vl = l',
 *     tgo = |Dx| / |vT|  (latched to 0 once below tgo_switch = 20/3 s, the
 *                         rules modifier's lowering condition, eq 7.16)
 * and returns the accelerations aT = x_T'', al = l''. They are saturated to
 * the acceleration limits and to (+-v_max - v)/T_c, so the speed limits hold
 * at the next period, and held constant over the period
 * (crane_sim_propagate restarts CVODES at each period: a known input
 * switch; or, with integrator = rk4, one classical RK4 step per period,
 * the touch-down period redone by CVODES). Touch-down is the model's root function z_s = 0 inside a
 * period; there eps = x_c - x_s, the vertical speed -z_s' and the horizontal
 * speed x_s' (the container is still) are reported. The hoist is not
 * stopped at cable_max: with z_T = cable_max the spreader touches down at
 * l = sqrt(z_T^2 + r^2) >= cable_max, an overrun of r^2/(2 l) (micrometres),
 * which the result reports (max_l).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "fuzzy.h"

void fz_fly_opts_default(fz_fly_opts *o)
{
    o->control_period = 0.01;
    o->t_max = 120.0;
    o->tgo_switch = 20.0 / 3.0;
    o->dt_out = 0.05;
    o->rk4 = 1; /* the thesis's RK4 per period (12x faster; agrees with CVODES to 0.01 mm) */
}

int fz_fly_opts_from_case(struct crane_case *c, fz_fly_opts *o)
{
    fz_fly_opts_default(o);
    if (crane_case_get_double(c, "fuzzy", "control_period", o->control_period, &o->control_period) ||
        crane_case_get_double(c, "fuzzy", "t_max", o->t_max, &o->t_max) ||
        crane_case_get_double(c, "fuzzy", "tgo_switch", o->tgo_switch, &o->tgo_switch) ||
        crane_case_get_double(c, "fuzzy", "dt_out", o->dt_out, &o->dt_out))
        return -1;
    const char *integ = NULL;
    if (crane_case_get_string(c, "fuzzy", "integrator", "rk4", &integ))
        return -1;
    if (!strcmp(integ, "rk4"))
        o->rk4 = 1;
    else if (!strcmp(integ, "cvodes"))
        o->rk4 = 0;
    else
        return crane_case_fail(c, "fuzzy", "integrator", "must be cvodes or rk4, got '%s'", integ), -1;
    if (!(o->control_period >= 1e-4 && o->control_period <= 1.0))
        return crane_case_fail(c, "fuzzy", "control_period", "must be in [1e-4, 1] s, got %g", o->control_period), -1;
    if (!(o->t_max > 0.0 && o->t_max <= 1e5))
        return crane_case_fail(c, "fuzzy", "t_max", "must be in (0, 1e5] s, got %g", o->t_max), -1;
    if (!(o->tgo_switch >= 0.0 && isfinite(o->tgo_switch)))
        return crane_case_fail(c, "fuzzy", "tgo_switch", "must be finite and >= 0, got %g", o->tgo_switch), -1;
    if (!(o->dt_out >= 0.0 && isfinite(o->dt_out)))
        return crane_case_fail(c, "fuzzy", "dt_out", "must be finite and >= 0, got %g", o->dt_out), -1;
    return 0;
}

enum { IN_DX, IN_VT, IN_D, IN_VL, IN_TGO, IN_N };
static const char *const in_names[IN_N] = {"Dx", "vT", "D", "vl", "tgo"};

static double clampd(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

fz_result fz_fly(const struct crane_case *c, fz_engine *e, const fz_fly_opts *o, fz_fly_sample_fn fn,
                 void *user, fz_fly_result *res, char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    const crane_params *p = crane_case_params(c);
    const crane_limits *L = crane_case_limits(c);
    const crane_move *mv = crane_case_move(c);
    const crane_simopts *so = crane_case_sim(c);
    double Tc = o->control_period;

    /* wire the controller's variables */
    int ni = fz_engine_ninputs(e), map[64];
    if (ni > 64) {
        snprintf(err, errlen, "controller has %d inputs (at most 64)", ni);
        return FZ_ERR_INPUT;
    }
    for (int i = 0; i < ni; i++) {
        map[i] = -1;
        for (int k = 0; k < IN_N; k++)
            if (!strcmp(fz_engine_input_name(e, i), in_names[k]))
                map[i] = k;
        if (map[i] < 0) {
            snprintf(err, errlen, "controller input '%s' is not one of Dx vT D vl tgo", fz_engine_input_name(e, i));
            return FZ_ERR_INPUT;
        }
    }
    int jT = fz_engine_output_index(e, "aT"), jl = fz_engine_output_index(e, "al");
    int no = fz_engine_noutputs(e);
    if (jT < 0 || jl < 0 || no > 64) {
        snprintf(err, errlen, "controller needs outputs 'aT' (trolley) and 'al' (lowering)");
        return FZ_ERR_INPUT;
    }

    /* start state: the case's initial state, the trolley and cable placed by [move] */
    double x[CRANE_NX], xn[CRANE_NX];
    memcpy(x, crane_case_initial(c), sizeof x);
    if (!crane_case_given(c, "initial", "x_T"))
        x[CRANE_X_T] = mv->target + mv->d0 - x[CRANE_X_V];
    if (!crane_case_given(c, "initial", "l"))
        x[CRANE_L] = mv->cable_start;

    crane_sim *sim = crane_sim_create(p, so->rtol, so->atol);
    if (!sim) {
        snprintf(err, errlen, "out of memory");
        return FZ_ERR_NOMEM;
    }
    /* The ch. 7 task is planar: with the gantry still and no out-of-plane
     * swing or rotation, only x_T, l and r_x move (6 states, not 16). */
    if (x[CRANE_R_Y] == 0.0 && x[CRANE_THETA_S] == 0.0 && x[CRANE_THETA_V] == 0.0) {
        int planar = 1;
        for (int i = 0; i < CRANE_NQ; i++)
            if (i != CRANE_X_T && i != CRANE_L && i != CRANE_R_X && x[CRANE_RATE(i)] != 0.0) planar = 0;
        const int act[3] = {CRANE_X_T, CRANE_L, CRANE_R_X};
        if (planar && crane_sim_set_active(sim, 3, act) != CRANE_OK) {
            crane_sim_free(sim);
            snprintf(err, errlen, "out of memory");
            return FZ_ERR_NOMEM;
        }
    }
    fz_engine_reset(e);
    double in[64], out[64], u[CRANE_NU] = {0}, ps[3], vs[3];
    int latched = 0;
    long every = o->dt_out > 0.0 ? lround(o->dt_out / Tc) : 1;
    if (every < 1)
        every = 1;
    long nmax = (long)ceil(o->t_max / Tc - 1e-9);
    fz_result rc = FZ_OK;
    res->min_l = res->max_l = x[CRANE_L];
    res->T_land = o->t_max;
    crane_spreader(p, x, ps, vs, NULL);
    if (!(ps[2] > 0.0)) {
        crane_sim_free(sim);
        snprintf(err, errlen, "the spreader starts at or below the container top (z_s = %g m)", ps[2]);
        return FZ_ERR_INPUT;
    }
    for (long k = 0; k < nmax; k++) {
        double t = (double)k * Tc;
        double xT = x[CRANE_X_V] + x[CRANE_X_T] * cos(x[CRANE_THETA_V]);
        double vT = x[CRANE_RATE(CRANE_X_T)], vl = x[CRANE_RATE(CRANE_L)];
        double Dx = mv->target - xT;
        double tgo = fabs(vT) > 1e-12 ? fabs(Dx) / fabs(vT) : (fabs(Dx) > 1e-12 ? INFINITY : 0.0);
        if (!latched && tgo < o->tgo_switch)
            latched = 1;
        if (latched)
            tgo = 0.0;
        double v[IN_N] = {Dx, vT, ps[2], vl, isinf(tgo) ? 1e300 : tgo};
        for (int i = 0; i < ni; i++)
            in[i] = v[map[i]];
        fz_result fr = fz_engine_process(e, in, out);
        if (fr != FZ_OK) {
            snprintf(err, errlen, "t = %.2f s: controller: %s", t, fz_engine_error(e));
            rc = fr;
            break;
        }
        double aT = clampd(out[jT], -L->acc[CRANE_X_T], L->acc[CRANE_X_T]);
        aT = clampd(aT, (-L->vel[CRANE_X_T] - vT) / Tc, (L->vel[CRANE_X_T] - vT) / Tc);
        double al = clampd(out[jl], -L->acc[CRANE_L], L->acc[CRANE_L]);
        al = clampd(al, (-L->vel[CRANE_L] - vl) / Tc, (L->vel[CRANE_L] - vl) / Tc);
        u[CRANE_X_T] = aT;
        u[CRANE_L] = al;
        if (fabs(aT) > res->max_abs_aT)
            res->max_abs_aT = fabs(aT);
        if (fabs(al) > res->max_abs_al)
            res->max_abs_al = fabs(al);
        if (fn && k % every == 0 && fn(user, t, x, u, ps))
            break;
        double t_hit = Tc;
        crane_result cr = CRANE_OK;
        int done = 0;
        if (o->rk4) {
            memcpy(xn, x, sizeof xn);
            crane_rk4(p, xn, u, Tc, Tc);
            crane_spreader(p, xn, ps, NULL, NULL);
            done = ps[2] > 0.0; /* else: touch-down inside, redo by CVODES */
        }
        if (!done)
            cr = crane_sim_propagate(sim, x, u, NULL, Tc, 1, xn, NULL, NULL, 0.0, &t_hit);
        if (cr != CRANE_OK) {
            snprintf(err, errlen, "t = %.2f s: crane model: %s", t, crane_sim_error(sim));
            rc = FZ_ERR_MODEL;
            break;
        }
        memcpy(x, xn, sizeof x);
        res->nperiods = k + 1;
        crane_spreader(p, x, ps, vs, NULL);
        double vTn = fabs(x[CRANE_RATE(CRANE_X_T)]), vln = fabs(x[CRANE_RATE(CRANE_L)]);
        if (vTn > res->max_abs_vT)
            res->max_abs_vT = vTn;
        if (vln > res->max_abs_vl)
            res->max_abs_vl = vln;
        if (x[CRANE_L] > res->max_l)
            res->max_l = x[CRANE_L];
        if (x[CRANE_L] < res->min_l)
            res->min_l = x[CRANE_L];
        if (t_hit < Tc || ps[2] <= 0.0) {
            res->landed = 1;
            res->T_land = t + t_hit;
            res->eps_m = mv->target - ps[0];
            res->v_land_m_s = -vs[2];
            res->u_land_m_s = vs[0];
            res->within = fabs(res->eps_m) <= mv->landing_tolerance;
            if (fn)
                fn(user, res->T_land, x, u, ps);
            break;
        }
    }
    crane_sim_free(sim);
    return rc;
}
