/* flight.c: the flight core, one closed loop for every controller (see
 * fuzzy.h, "The flight core"), and the plants it flies.
 *
 * Frames and units as model/crane.h: SI, radians, global X along the
 * trolley beam at theta_v = 0, z up from the container top (ch. 7).
 *
 * Plant, per control period T_c from t_k:
 *   drives    a_i = gain_i a_c,i through a first-order lag tau_i:
 *               a'(t) = (gain a_c - a) / tau,  over the period exactly
 *               a(t_k + T_c) = a_t + (a(t_k) - a_t) e^{-T_c/tau},
 *             and the period is integrated with the lag's mean
 *               a_t + (a(t_k) - a_t) (tau/T_c) (1 - e^{-T_c/tau})
 *             (the speed change over the period is then exact);
 *             gantry_gain and gantry_lag act on x_v, y_v and theta_v;
 *   model     the task's parameters with D_r, D_alpha, D_theta scaled,
 *             the payload added to m_s (I_s in proportion: a container's
 *             footprint is the spreader's), and the wind force
 *               F(t_k) = F (1 + G/|F| (1 - cos(2 pi t_k / P_g)) / 2)
 *             (F = (wind_force, wind_force_y), G = wind_gust, P_g =
 *             wind_gust_period; along +X when F = 0) held over the period,
 *             acting on the spreader as the generalised force
 *             (dp_s/dq_f)^T F (crane_params.F_s);
 *   camera    the spreader's x_s sampled at sense_rate (every period when
 *             0), each sample the true x_s at (sample time - sense_delay),
 *             linearly interpolated between period starts, plus Gaussian
 *             noise N(0, noise_sd^2) drawn once per sample (splitmix64 seeded
 *             by seed, Box-Muller), held until the next sample; with the
 *             sample its frame's time stamp (sense_stamp, on by default:
 *             industrial sway cameras stamp their frames on a clock
 *             synchronised with the controller's), the time the image was
 *             taken (sample time - sense_delay) plus sense_stamp_error (a
 *             clock off by that much); the delay itself is not told, only
 *             the stamp, so a stamp error is a wrong age;
 *   encoders  trolley position and speed exact; the cable length reads
 *             l + cable_offset, and the height the controller sees is
 *             z_s - cable_offset.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzzy.h"

/* ------------------------------------------------------------------ */
/* Task and options                                                    */
/* ------------------------------------------------------------------ */
void fz_task_from_case(const struct crane_case *c, fz_task *t)
{
    memset(t, 0, sizeof *t);
    const crane_move *mv = crane_case_move(c);
    t->params = *crane_case_params(c);
    t->limits = *crane_case_limits(c);
    memcpy(t->x0, crane_case_initial(c), sizeof t->x0);
    if (!crane_case_given(c, "initial", "x_T"))
        t->x0[CRANE_X_T] = mv->target + mv->d0 - t->x0[CRANE_X_V];
    if (!crane_case_given(c, "initial", "l"))
        t->x0[CRANE_L] = mv->cable_start;
    t->target = mv->target;
    t->landing_tolerance = mv->landing_tolerance;
    t->target_y = t->x0[CRANE_Y_V];
    t->target_theta = t->x0[CRANE_THETA_V];
}

void fz_task_set_d0(fz_task *t, double d0)
{
    t->x0[CRANE_X_T] = t->target + d0 - t->x0[CRANE_X_V];
}

void fz_fly_opts_default(fz_fly_opts *o)
{
    o->control_period = 0.01;
    o->t_max = 120.0;
    o->tgo_switch = 20.0 / 3.0;
    o->dt_out = 0.05;
    o->rk4 = 1; /* the thesis's RK4 per period (12x faster; agrees with CVODES to 0.01 mm) */
    o->rtol = 1e-8;
    o->atol = 1e-10;
}

fz_result fz_fly_opts_from_case(struct crane_case *c, fz_fly_opts *o)
{
    fz_fly_opts_default(o);
    o->rtol = crane_case_sim(c)->rtol;
    o->atol = crane_case_sim(c)->atol;
    if (crane_case_get_double(c, "fuzzy", "control_period", o->control_period, &o->control_period) ||
        crane_case_get_double(c, "fuzzy", "t_max", o->t_max, &o->t_max) ||
        crane_case_get_double(c, "fuzzy", "tgo_switch", o->tgo_switch, &o->tgo_switch) ||
        crane_case_get_double(c, "fuzzy", "dt_out", o->dt_out, &o->dt_out))
        return FZ_ERR_INPUT;
    const char *integ = NULL;
    if (crane_case_get_string(c, "fuzzy", "integrator", "rk4", &integ))
        return FZ_ERR_INPUT;
    if (!strcmp(integ, "rk4"))
        o->rk4 = 1;
    else if (!strcmp(integ, "cvodes"))
        o->rk4 = 0;
    else
        return crane_case_fail(c, "fuzzy", "integrator", "must be cvodes or rk4, got '%s'", integ), FZ_ERR_INPUT;
    if (!(o->control_period >= 1e-4 && o->control_period <= 1.0))
        return crane_case_fail(c, "fuzzy", "control_period", "must be in [1e-4, 1] s, got %g", o->control_period),
               FZ_ERR_INPUT;
    if (!(o->t_max > 0.0 && o->t_max <= 1e5))
        return crane_case_fail(c, "fuzzy", "t_max", "must be in (0, 1e5] s, got %g", o->t_max), FZ_ERR_INPUT;
    if (!(o->tgo_switch >= 0.0 && isfinite(o->tgo_switch)))
        return crane_case_fail(c, "fuzzy", "tgo_switch", "must be finite and >= 0, got %g", o->tgo_switch),
               FZ_ERR_INPUT;
    if (!(o->dt_out >= 0.0 && isfinite(o->dt_out)))
        return crane_case_fail(c, "fuzzy", "dt_out", "must be finite and >= 0, got %g", o->dt_out), FZ_ERR_INPUT;
    return FZ_OK;
}

/* ------------------------------------------------------------------ */
/* Plants                                                              */
/* ------------------------------------------------------------------ */
void fz_plant_nominal(fz_plant *p)
{
    memset(p, 0, sizeof *p);
    snprintf(p->name, sizeof p->name, "nominal");
    p->damping_r_scale = p->damping_alpha_scale = p->damping_theta_scale = 1.0;
    p->trolley_gain = p->hoist_gain = p->gantry_gain = 1.0;
    p->wind_gust_period = 8.0;
    p->sense_stamp = 1.0;
}

void fz_plant_params(const fz_plant *pl, const crane_params *model, crane_params *out)
{
    *out = *model;
    out->D_r *= pl->damping_r_scale;
    out->D_alpha *= pl->damping_alpha_scale;
    out->D_theta *= pl->damping_theta_scale;
    if (pl->payload_mass > 0.0) {
        double k = (model->m_s + pl->payload_mass) / model->m_s;
        out->m_s *= k;
        out->I_s *= k;
    }
}

/* one key: range [lo, hi] (inclusive), finite */
typedef struct plant_key {
    const char *key;
    size_t off;
    double lo, hi;
    const char *unit;
} plant_key;

#define PK(k, lo, hi, unit) {#k, offsetof(fz_plant, k), lo, hi, unit}
static const plant_key plant_keys[] = {
    PK(damping_r_scale, 0, 100, ""),  PK(damping_alpha_scale, 0, 100, ""), PK(damping_theta_scale, 0, 100, ""),
    PK(r_x, -5, 5, " m"),              PK(r_y, -5, 5, " m"),                 PK(v_r_x, -5, 5, " m/s"),
    PK(v_r_y, -5, 5, " m/s"),          PK(trolley_gain, 0.01, 10, ""),      PK(hoist_gain, 0.01, 10, ""),
    PK(gantry_gain, 0.01, 10, ""),     PK(trolley_lag, 0, 10, " s"),         PK(hoist_lag, 0, 10, " s"),
    PK(gantry_lag, 0, 10, " s"),       PK(noise_sd, 0, 1, " m"),             PK(sense_delay, 0, 5, " s"),
    PK(sense_rate, 0, 1e4, " Hz"),     PK(cable_offset, -5, 5, " m"),        PK(wind_force, -1e6, 1e6, " N"),
    PK(wind_force_y, -1e6, 1e6, " N"), PK(wind_gust, 0, 1e6, " N"),          PK(wind_gust_period, 0.01, 1e4, " s"),
    PK(payload_mass, 0, 1e6, " kg"),   PK(sense_stamp, 0, 1, ""),            PK(sense_stamp_error, -1, 1, " s"),
};
#undef PK

fz_result fz_plant_from_case(struct crane_case *c, fz_plant *p)
{
    fz_plant_nominal(p);
    for (size_t i = 0; i < sizeof plant_keys / sizeof plant_keys[0]; i++) {
        const plant_key *k = &plant_keys[i];
        double *v = (double *)((char *)p + k->off);
        if (crane_case_get_double(c, "plant", k->key, *v, v))
            return FZ_ERR_INPUT;
        if (!(*v >= k->lo && *v <= k->hi))
            return crane_case_fail(c, "plant", k->key, "must be in [%g, %g]%s, got %.15g", k->lo, k->hi, k->unit, *v),
                   FZ_ERR_INPUT;
    }
    if (p->sense_rate > 0.0 && p->sense_rate < 0.1)
        return crane_case_fail(c, "plant", "sense_rate", "must be 0 (every control period) or >= 0.1 Hz, got %.15g",
                               p->sense_rate),
               FZ_ERR_INPUT;
    if (p->sense_stamp != 0.0 && p->sense_stamp != 1.0)
        return crane_case_fail(c, "plant", "sense_stamp", "must be 0 or 1, got %.15g", p->sense_stamp), FZ_ERR_INPUT;
    int seed = 0;
    if (crane_case_get_int(c, "plant", "seed", 0, &seed))
        return FZ_ERR_INPUT;
    if (seed < 0)
        return crane_case_fail(c, "plant", "seed", "must be >= 0, got %d", seed), FZ_ERR_INPUT;
    p->seed = (unsigned long long)seed;
    const char *name = NULL;
    int any = 0; /* a perturbed plant without a name is "custom" */
    for (size_t i = 0; i < sizeof plant_keys / sizeof plant_keys[0]; i++)
        any |= crane_case_given(c, "plant", plant_keys[i].key);
    any |= crane_case_given(c, "plant", "seed");
    if (crane_case_get_string(c, "plant", "name", any ? "custom" : "nominal", &name))
        return FZ_ERR_INPUT;
    if (!*name || strlen(name) >= sizeof p->name || strpbrk(name, "\",\n\r\t"))
        return crane_case_fail(c, "plant", "name", "must be 1..%d characters without quotes, commas or tabs",
                               (int)sizeof p->name - 1),
               FZ_ERR_INPUT;
    snprintf(p->name, sizeof p->name, "%s", name);
    return FZ_OK;
}

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcmp(s + n - m, tail);
}

/* one plant file: only a [plant] section */
static int load_one(const char *path, fz_plant *out, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot read the plant file", path);
        return -1;
    }
    char line[1024];
    int ln = 0;
    while (fgets(line, sizeof line, f)) {
        ln++;
        const char *s = line;
        while (*s == ' ' || *s == '\t')
            s++;
        if (*s == '[' && strncmp(s, "[plant]", 7) != 0) {
            fclose(f);
            snprintf(err, errlen, "%s:%d: a plant file has only a [plant] section", path, ln);
            return -1;
        }
    }
    fclose(f);
    crane_case *c = crane_case_load(path, 0, NULL);
    if (!c) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = 0;
    if (crane_case_status(c) != CRANE_OK || fz_plant_from_case(c, out) != FZ_OK ||
        crane_case_check_unused(c) != CRANE_OK) {
        snprintf(err, errlen, "%s", crane_case_error(c));
        rc = -1;
    } else if (!crane_case_given(c, "plant", "name")) {
        const char *b = strrchr(path, '/');
        b = b ? b + 1 : path;
        snprintf(out->name, sizeof out->name, "%.*s", (int)(strlen(b) - 4), b);
    }
    crane_case_free(c);
    return rc;
}

int fz_plant_load(const char *path, fz_plant *out, int max, char *err, size_t errlen)
{
    if (ends_with(path, ".ini")) {
        if (max < 1) {
            snprintf(err, errlen, "%s: no room for a plant", path);
            return -1;
        }
        return load_one(path, out, err, errlen) ? -1 : 1;
    }
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot read the plant list", path);
        return -1;
    }
    const char *slash = strrchr(path, '/');
    int dirlen = slash ? (int)(slash - path) : 0;
    char line[1024];
    int n = 0, ln = 0, rc = 0;
    while (fgets(line, sizeof line, f)) {
        ln++;
        char *h = strchr(line, '#');
        if (h)
            *h = 0;
        char *s = line, *e = line + strlen(line);
        while (*s == ' ' || *s == '\t')
            s++;
        while (e > s && (e[-1] == '\n' || e[-1] == '\r' || e[-1] == ' ' || e[-1] == '\t'))
            *--e = 0;
        if (!*s)
            continue;
        if (!ends_with(s, ".ini")) {
            snprintf(err, errlen, "%s:%d: '%.200s' is not a plant file (*.ini)", path, ln, s);
            rc = -1;
            break;
        }
        if (n == max) {
            snprintf(err, errlen, "%s:%d: more than %d plants", path, ln, max);
            rc = -1;
            break;
        }
        char full[2048];
        if (*s == '/' || !slash)
            snprintf(full, sizeof full, "%s", s);
        else
            snprintf(full, sizeof full, "%.*s/%s", dirlen, path, s);
        char e2[1536];
        if (load_one(full, &out[n], e2, sizeof e2)) {
            snprintf(err, errlen, "%s:%d: %s", path, ln, e2);
            rc = -1;
            break;
        }
        n++;
    }
    fclose(f);
    if (rc == 0 && n == 0) {
        snprintf(err, errlen, "%s: no plants listed", path);
        rc = -1;
    }
    return rc ? -1 : n;
}

/* ------------------------------------------------------------------ */
/* The loop                                                            */
/* ------------------------------------------------------------------ */
void fz_saturate(const crane_limits *lim, const double v[CRANE_NU], double period, double u[CRANE_NU])
{
    for (int i = 0; i < CRANE_NU; i++) {
        if (u[i] == 0.0 && fabs(v[i]) <= lim->vel[i] && lim->acc[i] >= 0.0)
            continue; /* (an axis at rest: 0 is inside both bounds, u unchanged) */
        double a = lim->acc[i], lo = (-lim->vel[i] - v[i]) / period, hi = (lim->vel[i] - v[i]) / period;
        double x = u[i] < -a ? -a : u[i] > a ? a : u[i];
        u[i] = x < lo ? lo : x > hi ? hi : x;
    }
}

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double gauss(uint64_t *s)
{
    /* Box-Muller, one of the pair (deterministic, platform independent up to libm) */
    double u1 = ((double)(splitmix64(s) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    double u2 = ((double)(splitmix64(s) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

/* The camera: true x_s at every period start in a ring, samples taken from it. */
typedef struct camera {
    double *ring; /* [n] x_s at period k in ring[k % n] */
    long n;
    long last;    /* index of the current sample (-1: none yet) */
    double value; /* the held sample */
    double stamp; /* its frame's time stamp: the exposure's time (+ sense_stamp_error), s */
    uint64_t rng;
} camera;

static double camera_read(camera *cam, const fz_plant *pl, double sd, long k, double Tc, double xs_true)
{
    cam->ring[k % cam->n] = xs_true;
    long j = pl->sense_rate > 0.0 ? (long)floor((double)k * Tc * pl->sense_rate + 1e-9) : k;
    if (j != cam->last) {
        cam->last = j;
        double ts = pl->sense_rate > 0.0 ? (double)j / pl->sense_rate : (double)k * Tc;
        double kd = (ts - pl->sense_delay) / Tc; /* in periods */
        double v;
        if (kd <= 0.0) {
            v = cam->ring[0]; /* before the start: the start (k < n here, ring[0] still holds it) */
        } else {
            long k0 = (long)floor(kd);
            if (k0 > k)
                k0 = k;
            if (k0 < k - cam->n + 1)
                k0 = k - cam->n + 1; /* (cannot happen: the ring covers the delay) */
            long k1 = k0 < k ? k0 + 1 : k0;
            double w = kd - (double)k0;
            if (w > 1.0 || k1 == k0)
                w = 0.0;
            v = (1.0 - w) * cam->ring[k0 % cam->n] + w * cam->ring[k1 % cam->n];
        }
        if (sd > 0.0)
            v += sd * gauss(&cam->rng);
        cam->value = v;
        cam->stamp = ts - pl->sense_delay + pl->sense_stamp_error;
    }
    return cam->value;
}

static const int planar_act[3] = {CRANE_X_T, CRANE_L, CRANE_R_X};

fz_result fz_flight(const fz_task *task, fz_controller *ctl, const fz_plant *pl, const fz_fly_opts *o,
                    fz_fly_sample_fn fn, void *user, fz_fly_result *res, char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    res->max_track_dev_m = ctl->reference || ctl->reference3 ? 0.0 : NAN;
    res->T_plan = ctl->T_ref;
    res->T_opt = NAN;
    fz_plant nom;
    if (!pl) {
        fz_plant_nominal(&nom);
        pl = &nom;
    }
    fz_fly_opts od;
    if (!o) {
        fz_fly_opts_default(&od);
        o = &od;
    }
    const crane_limits *L = &task->limits;
    double Tc = o->control_period;
    if (!(Tc > 0.0)) {
        snprintf(err, errlen, "control period must be > 0, got %g", Tc);
        return FZ_ERR_INPUT;
    }
    crane_params P;
    fz_plant_params(pl, &task->params, &P);

    /* start: the task's state plus the plant's initial swing */
    double x[CRANE_NX], xn[CRANE_NX], ps[3], vs[3];
    memcpy(x, task->x0, sizeof x);
    x[CRANE_R_X] += pl->r_x;
    x[CRANE_R_Y] += pl->r_y;
    x[CRANE_RATE(CRANE_R_X)] += pl->v_r_x;
    x[CRANE_RATE(CRANE_R_Y)] += pl->v_r_y;
    if (!(x[CRANE_L] * x[CRANE_L] > x[CRANE_R_X] * x[CRANE_R_X] + x[CRANE_R_Y] * x[CRANE_R_Y])) {
        snprintf(err, errlen, "the initial swing (%g, %g) m is not smaller than the cable (%g m)", x[CRANE_R_X],
                 x[CRANE_R_Y], x[CRANE_L]);
        return FZ_ERR_INPUT;
    }
    crane_spreader(&P, x, ps, vs, NULL);
    if (!(ps[2] > 0.0)) {
        snprintf(err, errlen, "the spreader starts at or below the container top (z_s = %g m)", ps[2]);
        return FZ_ERR_INPUT;
    }
    /* The ch. 7 task is planar when nothing leaves the XZ plane: only x_T, l
     * and r_x move (6 states for CVODES, not 16). */
    int planar = !task->full && x[CRANE_R_Y] == 0.0 && x[CRANE_THETA_S] == 0.0 && x[CRANE_THETA_V] == 0.0 && pl->wind_force_y == 0.0;
    for (int i = 0; i < CRANE_NQ; i++)
        if (i != CRANE_X_T && i != CRANE_L && i != CRANE_R_X && x[CRANE_RATE(i)] != 0.0)
            planar = 0;

    fz_result rc = FZ_OK;
    crane_sim *sim = NULL;
    camera cam = {NULL, 1, -1, 0.0, 0.0, (uint64_t)pl->seed};
    cam.n = (long)ceil(pl->sense_delay / Tc) + 3;
    /* the Y and skew cameras: the same timing, their own noise streams */
    uint64_t sy = (uint64_t)pl->seed ^ 0xA5A5A5A55A5A5A5Aull, sth = (uint64_t)pl->seed ^ 0x3C3C3C3CC3C3C3C3ull;
    camera cam_y = {NULL, cam.n, -1, 0.0, 0.0, splitmix64(&sy)}, cam_th = {NULL, cam.n, -1, 0.0, 0.0, splitmix64(&sth)};
    cam.ring = rtg_malloc(sizeof(double) * (size_t)cam.n);
    cam_y.ring = rtg_malloc(sizeof(double) * (size_t)cam.n);
    cam_th.ring = rtg_malloc(sizeof(double) * (size_t)cam.n);
    if (!cam.ring || !cam_y.ring || !cam_th.ring) {
        rtg_free(cam.ring);
        rtg_free(cam_y.ring);
        rtg_free(cam_th.ring);
        snprintf(err, errlen, "out of memory");
        return FZ_ERR_NOMEM;
    }
    double sd_th = sqrt(2.0) * pl->noise_sd / P.b;
    if (ctl->reset && (rc = ctl->reset(ctl->self, task)) != FZ_OK) {
        snprintf(err, errlen, "the controller could not start");
        rtg_free(cam.ring);
        rtg_free(cam_y.ring);
        rtg_free(cam_th.ring);
        return rc;
    }
    const double gain[CRANE_NU] = {pl->gantry_gain, pl->gantry_gain, pl->gantry_gain, pl->trolley_gain, pl->hoist_gain};
    const double lag[CRANE_NU] = {pl->gantry_lag, pl->gantry_lag, pl->gantry_lag, pl->trolley_lag, pl->hoist_lag};
    double a_drv[CRANE_NU] = {0}; /* the drives' actual accelerations */
    double tmax = ctl->t_max < o->t_max ? ctl->t_max : o->t_max;
    long every = o->dt_out > 0.0 ? lround(o->dt_out / Tc) : 1;
    if (every < 1)
        every = 1;
    long nmax = (long)ceil(tmax / Tc - 1e-9);
    double Fn = hypot(pl->wind_force, pl->wind_force_y);
    res->min_l = res->max_l = x[CRANE_L];
    res->T_land = tmax;
    for (long k = 0; k < nmax; k++) {
        double t = (double)k * Tc;
        /* sense */
        fz_sense s;
        s.t = t;
        s.x_T = x[CRANE_X_T];
        s.v_T = x[CRANE_RATE(CRANE_X_T)];
        /* (theta_v = 0, the planar tasks: cos 1 and sin +-0 exactly, without libm) */
        const double th_v = x[CRANE_THETA_V], cth = th_v == 0.0 ? 1.0 : cos(th_v), sth_v = th_v == 0.0 ? th_v : sin(th_v);
        s.X_T = x[CRANE_X_V] + x[CRANE_X_T] * cth;
        s.l = x[CRANE_L] + pl->cable_offset;
        s.v_l = x[CRANE_RATE(CRANE_L)];
        s.x_s = camera_read(&cam, pl, pl->noise_sd, k, Tc, ps[0]);
        s.t_x_s = pl->sense_stamp > 0.0 ? cam.stamp : NAN;
        s.z_s = ps[2] - pl->cable_offset;
        s.target = task->target;
        s.period = Tc;
        s.x_v = x[CRANE_X_V];
        s.y_v = x[CRANE_Y_V];
        s.theta_v = x[CRANE_THETA_V];
        s.v_x_v = x[CRANE_RATE(CRANE_X_V)];
        s.v_y_v = x[CRANE_RATE(CRANE_Y_V)];
        s.v_theta_v = x[CRANE_RATE(CRANE_THETA_V)];
        s.Y_T = x[CRANE_Y_V] + x[CRANE_X_T] * sth_v;
        if (task->full) {
            s.y_s = camera_read(&cam_y, pl, pl->noise_sd, k, Tc, ps[1]);
            s.theta_s = camera_read(&cam_th, pl, sd_th, k, Tc, x[CRANE_THETA_S]);
        } else {
            /* a planar task: its controllers read neither, and the cameras across
             * the plane (their own noise streams) are not simulated */
            s.y_s = ps[1];
            s.theta_s = x[CRANE_THETA_S];
        }
        s.target_y = task->target_y;
        s.target_theta = task->target_theta;
        /* command */
        double u[CRANE_NU] = {0}, v[CRANE_NU];
        for (int i = 0; i < CRANE_NU; i++)
            v[i] = x[CRANE_RATE(i)];
        fz_result fr = ctl->step(ctl->self, &s, u, err, errlen);
        if (fr != FZ_OK) {
            rc = fr == FZ_ERR_NOMEM ? fr : FZ_ERR_MODEL;
            break;
        }
        fz_saturate(L, v, Tc, u);
        if (fabs(u[CRANE_X_T]) > res->max_abs_aT)
            res->max_abs_aT = fabs(u[CRANE_X_T]);
        if (fabs(u[CRANE_L]) > res->max_abs_al)
            res->max_abs_al = fabs(u[CRANE_L]);
        if (fn && k % every == 0 && fn(user, t, x, u, ps))
            break;
        /* the drives */
        double up[CRANE_NU];
        for (int i = 0; i < CRANE_NU; i++) {
            double at = gain[i] * u[i];
            if (lag[i] > 0.0) {
                double e = exp(-Tc / lag[i]);
                up[i] = at + (a_drv[i] - at) * (lag[i] / Tc) * (1.0 - e);
                a_drv[i] = at + (a_drv[i] - at) * e;
            } else {
                up[i] = a_drv[i] = at;
            }
        }
        /* the wind */
        if (Fn > 0.0 || pl->wind_gust > 0.0) {
            double gust = pl->wind_gust * 0.5 * (1.0 - cos(2.0 * M_PI * t / pl->wind_gust_period));
            if (Fn > 0.0) {
                P.F_s[0] = pl->wind_force * (1.0 + gust / Fn);
                P.F_s[1] = pl->wind_force_y * (1.0 + gust / Fn);
            } else {
                P.F_s[0] = gust;
                P.F_s[1] = 0.0;
            }
        }
        /* the plant over the period; touch-down redone by CVODES */
        double t_hit = Tc;
        int done = 0;
        if (o->rk4) {
            /* RK4 in place (its loads then not straight after a copy's stores), the period's start
             * kept in xn for CVODES (the same operations on the same values: the same bits) */
            memcpy(xn, x, sizeof xn);
            crane_rk4(&P, x, up, Tc, Tc);
            crane_spreader(&P, x, ps, vs, NULL);
            done = ps[2] > 0.0 && isfinite(ps[2]);
            if (!done)
                memcpy(x, xn, sizeof x);
        }
        if (!done) {
            if (!sim) {
                sim = crane_sim_create(&P, o->rtol, o->atol);
                if (!sim || (planar && crane_sim_set_active(sim, 3, planar_act) != CRANE_OK)) {
                    snprintf(err, errlen, "out of memory");
                    rc = FZ_ERR_NOMEM;
                    break;
                }
            }
            if (Fn > 0.0 || pl->wind_gust > 0.0) {
                /* the integrator keeps its copy of the parameters: a new force needs a new one */
                crane_sim_free(sim);
                sim = crane_sim_create(&P, o->rtol, o->atol);
                if (!sim || (planar && crane_sim_set_active(sim, 3, planar_act) != CRANE_OK)) {
                    snprintf(err, errlen, "out of memory");
                    rc = FZ_ERR_NOMEM;
                    break;
                }
            }
            double xs0[CRANE_NX];
            memcpy(xs0, x, sizeof xs0);
            crane_result cr = crane_sim_propagate(sim, xs0, up, NULL, Tc, 1, x, NULL, NULL, 0.0, &t_hit);
            if (cr != CRANE_OK) {
                snprintf(err, errlen, "t = %.2f s: crane model: %s", t, crane_sim_error(sim));
                rc = FZ_ERR_MODEL;
                break;
            }
        }
        res->nperiods = k + 1;
        if (!done)
            crane_spreader(&P, x, ps, vs, NULL); /* (RK4's state: ps, vs above) */
        double t1 = t + t_hit;
        if (ctl->reference3) {
            double pr[3];
            ctl->reference3(ctl->self, t1, pr);
            double dev = sqrt((ps[0] - pr[0]) * (ps[0] - pr[0]) + (ps[1] - pr[1]) * (ps[1] - pr[1]) +
                              (ps[2] - pr[2]) * (ps[2] - pr[2]));
            if (dev > res->max_track_dev_m || !isfinite(dev))
                res->max_track_dev_m = dev;
        } else if (ctl->reference) {
            double xr, zr;
            ctl->reference(ctl->self, t1, &xr, &zr);
            /* hypot (a libm call, faithfully rounded: within 2u = 2^-52 of the exact H) only where it
             * can raise the maximum M: with the larger |component| in [2^-400, 2^400] (no overflow; a
             * square of the smaller that underflows is negligible) s = a^2 + b^2 rounded is within 2u of
             * H^2, so hypot^2 <= s (1 + 7u) and M^2 >= RN(M M) / (1 + u): s (1 + 2^-48) rounded at most
             * RN(M M) means hypot <= M, which cannot raise it. RN(M M) 0 or subnormal (M < 2^-511), NaN:
             * evaluated; inf (M >= 2^512): hypot <= 2^401 < M, as evaluated. NaN, inf components:
             * evaluated */
            const double ex = ps[0] - xr, ez = ps[2] - zr, ax = fabs(ex), az = fabs(ez), em = ax > az ? ax : az;
            const double M = res->max_track_dev_m;
            if (!(em >= 0x1p-400 && em <= 0x1p400 && (ex * ex + ez * ez) * (1.0 + 0x1p-48) <= M * M)) {
                double dev = hypot(ex, ez);
                if (dev > res->max_track_dev_m || !isfinite(dev))
                    res->max_track_dev_m = dev;
            }
        }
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
            res->T_land = t1;
            res->eps_m = task->target - ps[0];
            res->v_land_m_s = -vs[2];
            res->u_land_m_s = vs[0];
            res->within = fabs(res->eps_m) <= task->landing_tolerance;
            res->eps_y_m = task->target_y - ps[1];
            res->skew_rad = x[CRANE_THETA_V] + x[CRANE_THETA_S] - task->target_theta;
            double skt = task->skew_tolerance > 0.0 ? task->skew_tolerance : 0.24 * M_PI / 180.0;
            res->within3 = res->within && fabs(res->eps_y_m) <= task->landing_tolerance && fabs(res->skew_rad) <= skt;
            if (fn)
                fn(user, t1, x, u, ps);
            break;
        }
        double r = x[CRANE_R_Y] == 0.0 ? fabs(x[CRANE_R_X]) : hypot(x[CRANE_R_X], x[CRANE_R_Y]); /* (hypot(a, 0) = |a|) */
        if (!isfinite(r) || r > 0.9 * x[CRANE_L]) {
            snprintf(err, errlen, "t = %.2f s: the swing diverged (r = %g m on a %g m cable)", t1, r, x[CRANE_L]);
            rc = FZ_ERR_MODEL;
            break;
        }
    }
    crane_sim_free(sim);
    rtg_free(cam.ring);
    rtg_free(cam_y.ring);
    rtg_free(cam_th.ring);
    return rc;
}
