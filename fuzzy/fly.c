/* fly.c: the thesis's fuzzy controller as a back end of the flight core
 * (thesis ch. 7, 7.1.1-7.1.3; ../shared/model.md "The thesis controller").
 *
 * Task (2D, XZ plane): gantry still; container top centre at the origin;
 * trolley at height z_T above it; the spreader starts at rest under the
 * trolley at l = cable_start, the trolley at global X = target + d0 (the
 * model's convention, D_x = x_c - x_T0 = -d0). Every control period T_c
 * (0.01 s, the thesis's step) the controller reads
 *     Dx = x_c - X_T (global),  vT = x_T',  D = z_s,  vl = l',
 *     tgo = |Dx| / |vT|  (latched to 0 once below tgo_switch = 20/3 s, the
 *                         rules modifier's lowering condition, eq 7.16)
 * from the sensed state (fz_sense) and returns the accelerations aT = x_T'',
 * al = l''. Saturation, the plant, the integration and the touch-down are
 * the flight core's (flight.c).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fuzzy.h"

enum { IN_DX, IN_VT, IN_D, IN_VL, IN_TGO, IN_N };
static const char *const in_names[IN_N] = {"Dx", "vT", "D", "vl", "tgo"};
#define THESIS_MAX_VARS 64

typedef struct thesis_ctl {
    fz_engine *e;
    const fz_fly_opts *o;
    int ni, map[THESIS_MAX_VARS];
    int jT, jl;
    int latched;
    double in[THESIS_MAX_VARS], out[THESIS_MAX_VARS];
} thesis_ctl;

int fz_is_thesis_compatible(const fz_engine *e, char *err, size_t errlen)
{
    int ni = fz_engine_ninputs(e), no = fz_engine_noutputs(e);
    if (ni > THESIS_MAX_VARS || no > THESIS_MAX_VARS) {
        if (err)
            snprintf(err, errlen, "controller has %d inputs and %d outputs (at most %d each)", ni, no, THESIS_MAX_VARS);
        return 0;
    }
    for (int i = 0; i < ni; i++) {
        int found = 0;
        for (int k = 0; k < IN_N; k++)
            if (!strcmp(fz_engine_input_name(e, i), in_names[k]))
                found = 1;
        if (!found) {
            if (err)
                snprintf(err, errlen, "controller input '%s' is not one of Dx vT D vl tgo", fz_engine_input_name(e, i));
            return 0;
        }
    }
    if (fz_engine_output_index(e, "aT") < 0 || fz_engine_output_index(e, "al") < 0) {
        if (err)
            snprintf(err, errlen, "controller needs outputs 'aT' (trolley) and 'al' (lowering)");
        return 0;
    }
    return 1;
}

static fz_result thesis_reset(void *self, const fz_task *task)
{
    (void)task;
    thesis_ctl *c = self;
    c->latched = 0;
    fz_engine_reset(c->e);
    return FZ_OK;
}

static fz_result thesis_step(void *self, const fz_sense *s, double u[CRANE_NU], char *err, size_t errlen)
{
    thesis_ctl *c = self;
    double Dx = s->target - s->X_T, vT = s->v_T;
    double tgo = fabs(vT) > 1e-12 ? fabs(Dx) / fabs(vT) : (fabs(Dx) > 1e-12 ? INFINITY : 0.0);
    if (!c->latched && tgo < c->o->tgo_switch)
        c->latched = 1;
    if (c->latched)
        tgo = 0.0;
    double v[IN_N] = {Dx, vT, s->z_s, s->v_l, isinf(tgo) ? 1e300 : tgo};
    for (int i = 0; i < c->ni; i++)
        c->in[i] = v[c->map[i]];
    fz_result fr = fz_engine_process(c->e, c->in, c->out);
    if (fr != FZ_OK) {
        snprintf(err, errlen, "t = %.2f s: controller: %s", s->t, fz_engine_error(c->e));
        return fr;
    }
    u[CRANE_X_T] = c->out[c->jT];
    u[CRANE_L] = c->out[c->jl];
    return FZ_OK;
}

fz_result fz_fly(const fz_task *task, fz_engine *e, const fz_plant *pl, const fz_fly_opts *o, fz_fly_sample_fn fn,
                 void *user, fz_fly_result *res, char *err, size_t errlen)
{
    fz_fly_opts od;
    if (!o) {
        fz_fly_opts_default(&od);
        o = &od;
    }
    if (!fz_is_thesis_compatible(e, err, errlen)) {
        memset(res, 0, sizeof *res);
        return FZ_ERR_INPUT;
    }
    thesis_ctl c;
    memset(&c, 0, sizeof c);
    c.e = e;
    c.o = o;
    c.ni = fz_engine_ninputs(e);
    for (int i = 0; i < c.ni; i++)
        for (int k = 0; k < IN_N; k++)
            if (!strcmp(fz_engine_input_name(e, i), in_names[k]))
                c.map[i] = k;
    c.jT = fz_engine_output_index(e, "aT");
    c.jl = fz_engine_output_index(e, "al");
    fz_controller ctl = {&c, thesis_reset, thesis_step, NULL, INFINITY, NAN, NULL};
    return fz_flight(task, &ctl, pl, o, fn, user, res, err, errlen);
}
