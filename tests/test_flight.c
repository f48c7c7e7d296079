/* test_flight.c: the flight core (fuzzy/flight.c) and its plants, each
 * against an independent closed form. Test controllers command constant
 * accelerations or hold still, so the plant alone is under test.
 *
 * usage: test_flight CH7.ini PLANTS_DIR
 *   F1 drive gain: a_c = 0.1 m/s^2 on the trolley for 2 s, gain 0.9: x_T'
 *      = 0.18 m/s and x_T - x_T0 = 0.18 m (1e-12, 1e-9);
 *   F2 drive lag tau = 0.3 s: x_T'(t) = g a (t - tau (1 - e^{-t/tau})) at
 *      every period end (1e-12: the period's mean acceleration is exact);
 *   F3 encoders: sensed l = l + cable_offset, z_s = z_s,true - offset (exact);
 *   F4 camera: at 10 Hz with a 0.1 s delay, the sensed x_s changes only at
 *      multiples of 0.1 s and equals the true x_s 0.1 s before its sample
 *      time (1e-12);
 *   F5 noise: over 20000 periods the sensed - true x_s has mean 0 (within
 *      4 sigma/sqrt(n)) and standard deviation noise_sd (within 3%);
 *   F6 wind: a steady force F on the hanging spreader, held still, damped:
 *      the swing settles at r_x = l sin(atan(F / (m g))) (1e-5 m), m the
 *      spreader's mass, and with a payload M, m + M (the same formula);
 *   F7 damping scales: a 0.05 m initial swing on l = 10 m held still for 8 s
 *      follows the linear damped pendulum r'' + s D_r r' + (g/l) r = 0 (1e-6
 *      m; s = 2, D_alpha scaled to the same value);
 *   F8 saturation: fz_saturate keeps |u| <= acc and |v + u T_c| <= vel;
 *   F9 the shipped plant files load: cases/plants/train.list 6 plants,
 *      robust.list 5, with the values of the tuner's earlier built-in lists;
 *      a plant file with another section and an out-of-range key are errors
 *      naming the file and line / key.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "crane.h"
#include "fuzzy.h"

#include "check.h"

/* ---- test controllers ---------------------------------------------------- */
typedef struct const_ctl {
    double a[CRANE_NU]; /* commanded accelerations */
    double t_off;       /* commands stop after this time, s */
    int n;              /* senses recorded */
    double t[30000], xs[30000], l[30000], zs[30000];
} const_ctl;

static fz_result cc_reset(void *self, const fz_task *task)
{
    (void)task;
    ((const_ctl *)self)->n = 0;
    return FZ_OK;
}

static fz_result cc_step(void *self, const fz_sense *s, double u[CRANE_NU], char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    const_ctl *c = self;
    if (c->n < 30000) {
        c->t[c->n] = s->t;
        c->xs[c->n] = s->x_s;
        c->l[c->n] = s->l;
        c->zs[c->n] = s->z_s;
        c->n++;
    }
    for (int i = 0; i < CRANE_NU; i++)
        u[i] = s->t < c->t_off - 1e-12 ? c->a[i] : 0.0;
    return FZ_OK;
}

/* the true state every period (sample fn with dt_out = 0) */
typedef struct trace {
    int n;
    double t[30000], x[30000][CRANE_NX], ps[30000][3];
} trace;

static int rec(void *user, double t, const double *x, const double *u, const double *p_s)
{
    (void)u;
    trace *tr = user;
    if (tr->n < 30000) {
        tr->t[tr->n] = t;
        memcpy(tr->x[tr->n], x, sizeof tr->x[0]);
        memcpy(tr->ps[tr->n], p_s, sizeof tr->ps[0]);
        tr->n++;
    }
    return 0;
}

static const_ctl cc;
static trace tr;

static fz_result fly_const(const fz_task *task, const fz_plant *pl, double t_max, fz_fly_result *r)
{
    fz_controller ctl = {&cc, cc_reset, cc_step, NULL, INFINITY, NAN, NULL};
    fz_fly_opts o;
    fz_fly_opts_default(&o);
    o.t_max = t_max;
    o.dt_out = 0.0;
    tr.n = 0;
    char err[512] = "";
    fz_result rc = fz_flight(task, &ctl, pl, &o, rec, &tr, r, err, sizeof err);
    CHECK(rc == FZ_OK, "flight: %s", err);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_flight CH7.ini PLANTS_DIR\n");
        return 2;
    }
    crane_case *c = crane_case_load(argv[1], 0, NULL);
    if (!c || crane_case_status(c)) {
        printf("FAIL case: %s\n", c ? crane_case_error(c) : "nomem");
        return 1;
    }
    fz_task task;
    fz_task_from_case(c, &task);
    crane_case_free(c);
    double Tc = 0.01;
    fz_fly_result r;

    /* F1 gain */
    fz_plant pl;
    fz_plant_nominal(&pl);
    pl.trolley_gain = 0.9;
    memset(&cc, 0, sizeof cc);
    cc.a[CRANE_X_T] = 0.1;
    cc.t_off = 2.0;
    double x0 = task.x0[CRANE_X_T];
    fly_const(&task, &pl, 3.0, &r);
    {
        int k = (int)lround(2.0 / Tc); /* state at t = 2 s */
        CHECK(fabs(tr.x[k][CRANE_RATE(CRANE_X_T)] - 0.18) < 1e-12, "F1 v_T(2) = %.15g, expected 0.18",
              tr.x[k][CRANE_RATE(CRANE_X_T)]);
        CHECK(fabs(tr.x[k][CRANE_X_T] - x0 - 0.18) < 1e-9, "F1 x_T(2) - x_T0 = %.15g, expected 0.18",
              tr.x[k][CRANE_X_T] - x0);
        printf("F1 gain 0.9: v_T(2 s) = %.12f m/s (0.18), x_T - x_T0 = %.12f m (0.18)\n",
               tr.x[k][CRANE_RATE(CRANE_X_T)], tr.x[k][CRANE_X_T] - x0);
    }

    /* F2 lag */
    fz_plant_nominal(&pl);
    pl.trolley_lag = 0.3;
    pl.trolley_gain = 1.1;
    cc.t_off = 10.0;
    fly_const(&task, &pl, 2.5, &r);
    {
        double worst = 0.0;
        for (int k = 1; k < tr.n; k++) {
            double t = tr.t[k], tau = 0.3, want = 1.1 * 0.1 * (t - tau * (1.0 - exp(-t / tau)));
            double e = fabs(tr.x[k][CRANE_RATE(CRANE_X_T)] - want);
            if (e > worst)
                worst = e;
        }
        CHECK(tr.n > 200 && worst < 1e-12, "F2 lag: worst speed error %g m/s over %d periods", worst, tr.n);
        printf("F2 lag 0.3 s, gain 1.1: worst |v_T - closed form| = %.3g m/s over %d periods\n", worst, tr.n);
    }

    /* F3 encoders */
    fz_plant_nominal(&pl);
    pl.cable_offset = 0.07;
    memset(cc.a, 0, sizeof cc.a);
    cc.a[CRANE_L] = 0.05;
    fly_const(&task, &pl, 1.0, &r);
    {
        double worst = 0.0;
        for (int k = 0; k < cc.n && k < tr.n; k++) {
            worst = fmax(worst, fabs(cc.l[k] - (tr.x[k][CRANE_L] + 0.07)));
            worst = fmax(worst, fabs(cc.zs[k] - (tr.ps[k][2] - 0.07)));
        }
        CHECK(cc.n > 50 && worst < 1e-12, "F3 cable offset: worst %g m", worst);
    }

    /* F4 camera: 10 Hz, 0.1 s delay, the trolley accelerating (x_s moves) */
    fz_plant_nominal(&pl);
    pl.sense_rate = 10.0;
    pl.sense_delay = 0.1;
    memset(cc.a, 0, sizeof cc.a);
    cc.a[CRANE_X_T] = 0.25;
    fly_const(&task, &pl, 3.0, &r);
    {
        double worst = 0.0;
        int changes_off_grid = 0;
        for (int k = 0; k < cc.n && k < tr.n; k++) {
            double t = cc.t[k], ts = floor(t * 10.0 + 1e-9) / 10.0, td = ts - 0.1;
            int kd = td <= 0.0 ? 0 : (int)lround(td / Tc);
            worst = fmax(worst, fabs(cc.xs[k] - tr.ps[kd][0]));
            if (k > 0 && cc.xs[k] != cc.xs[k - 1] && fabs(t * 10.0 - lround(t * 10.0)) > 1e-6)
                changes_off_grid++;
        }
        CHECK(worst < 1e-12 && changes_off_grid == 0, "F4 camera: worst %g m, %d changes between samples", worst,
              changes_off_grid);
        printf("F4 camera 10 Hz, 0.1 s delay: worst |x_s,sensed - x_s(t_sample - 0.1 s)| = %.3g m\n", worst);
    }

    /* F5 noise */
    fz_plant_nominal(&pl);
    pl.noise_sd = 0.004;
    pl.seed = 7;
    memset(cc.a, 0, sizeof cc.a);
    fly_const(&task, &pl, 200.0, &r);
    {
        double s1 = 0.0, s2 = 0.0;
        int n = 0;
        for (int k = 0; k < cc.n && k < tr.n; k++, n++) {
            double d = cc.xs[k] - tr.ps[k][0];
            s1 += d;
            s2 += d * d;
        }
        double mean = s1 / n, sd = sqrt(s2 / n - mean * mean);
        CHECK(n >= 19999 && fabs(mean) < 4.0 * 0.004 / sqrt(n) && fabs(sd / 0.004 - 1.0) < 0.03,
              "F5 noise: n %d, mean %g, sd %g (0.004)", n, mean, sd);
        printf("F5 noise 4 mm: %d samples, mean %.3g m, sd %.5f m\n", n, mean, sd);
    }

    /* F6 wind (and payload): hanging at l = 4 m, D_r = 0.5 1/s, held still 60 s */
    for (int pass = 0; pass < 2; pass++) {
        fz_plant_nominal(&pl);
        pl.wind_force = 2000.0;
        pl.payload_mass = pass ? 20000.0 : 0.0;
        memset(cc.a, 0, sizeof cc.a);
        fly_const(&task, &pl, 60.0, &r);
        double m = task.params.m_s + pl.payload_mass, l = task.x0[CRANE_L];
        double want = l * sin(atan(2000.0 / (m * task.params.g)));
        double got = tr.x[tr.n - 1][CRANE_R_X];
        CHECK(fabs(got - want) < 1e-5, "F6 wind 2 kN, payload %g kg: r_x = %.9f m, expected %.9f", pl.payload_mass,
              got, want);
        printf("F6 wind 2 kN, payload %5.0f kg: settled r_x = %.7f m, l sin(atan(F/(m g))) = %.7f m\n",
               pl.payload_mass, got, want);
    }

    /* F7 damping scale: free swing on l = 10 m */
    {
        fz_task t10 = task;
        t10.x0[CRANE_L] = 10.0;
        t10.params.z_T = 20.0; /* room below: no touch-down */
        fz_plant_nominal(&pl);
        pl.r_x = 0.05;
        pl.damping_r_scale = 2.0;
        /* D_alpha scaled to the same value: the radial/tangential split (and
         * its smoothing at r = 0, a matter of the model: tests of model/) out
         * of the way, so the plant's scaling alone is under test */
        pl.damping_alpha_scale = 2.0 * task.params.D_r / task.params.D_alpha;
        memset(cc.a, 0, sizeof cc.a);
        fly_const(&t10, &pl, 8.0, &r);
        double D = 2.0 * task.params.D_r, w0 = sqrt(task.params.g / 10.0), z = D / (2.0 * w0);
        double wd = w0 * sqrt(1.0 - z * z), worst = 0.0, tw = 0.0;
        for (int k = 0; k < tr.n; k++) {
            double t = tr.t[k];
            double want = 0.05 * exp(-z * w0 * t) * (cos(wd * t) + z / sqrt(1.0 - z * z) * sin(wd * t));
            if (fabs(tr.x[k][CRANE_R_X] - want) > worst) {
                worst = fabs(tr.x[k][CRANE_R_X] - want);
                tw = t;
            }
        }
        CHECK(worst < 1e-6, "F7 damping x2: worst |r_x - linear pendulum| %.3g m at t = %g s", worst, tw);
        printf("F7 damping x2: worst |r_x - linear damped pendulum| over %.0f s = %.3g m (at t = %.2f s)\n",
               tr.t[tr.n - 1], worst, tw);
    }

    /* F8 saturation */
    {
        crane_limits L = task.limits;
        double worst = 0.0;
        for (int k = 0; k < 2000; k++) {
            double v[CRANE_NU], u[CRANE_NU];
            for (int i = 0; i < CRANE_NU; i++) {
                v[i] = L.vel[i] * (2.0 * ((k * 37 + i * 11) % 101) / 100.0 - 1.0);
                u[i] = 3.0 * L.acc[i] * (2.0 * ((k * 53 + i * 7) % 97) / 96.0 - 1.0);
            }
            fz_saturate(&L, v, Tc, u);
            for (int i = 0; i < CRANE_NU; i++) {
                worst = fmax(worst, fabs(u[i]) - L.acc[i]);
                worst = fmax(worst, fabs(v[i] + u[i] * Tc) - L.vel[i]);
            }
        }
        CHECK(worst <= 1e-12, "F8 saturation exceeded a limit by %g", worst);
    }

    /* F9 plant files */
    {
        fz_plant p[16];
        char path[4096], err[2048];
        snprintf(path, sizeof path, "%s/train.list", argv[2]);
        int n = fz_plant_load(path, p, 16, err, sizeof err);
        CHECK(n == 7, "F9 train.list: %d plants (%s)", n, n < 0 ? err : "");
        if (n == 7) {
            CHECK(!strcmp(p[0].name, "nominal") && p[0].damping_r_scale == 1.0, "F9 train[0] %s", p[0].name);
            CHECK(p[1].damping_r_scale == 0.6 && p[2].damping_r_scale == 1.7, "F9 damping");
            CHECK(p[3].r_x == 0.05 && p[4].noise_sd == 0.0025, "F9 swing, noise");
            CHECK(p[5].hoist_gain == 0.97 && p[5].trolley_gain == 0.97, "F9 gains");
            CHECK(p[6].wind_force == -1500 && p[6].wind_gust == 300 && p[6].wind_gust_period == 6, "F9 wind");
        }
        snprintf(path, sizeof path, "%s/robust.list", argv[2]);
        n = fz_plant_load(path, p, 16, err, sizeof err);
        CHECK(n == 5, "F9 robust.list: %d plants (%s)", n, n < 0 ? err : "");
        if (n == 5)
            CHECK(p[0].damping_r_scale == 0.5 && p[1].damping_r_scale == 2.0 && p[2].r_x == 0.1 &&
                      p[3].noise_sd == 0.005 && p[3].seed == 12345 && p[4].hoist_gain == 0.95,
                  "F9 robust values");
        /* bad plant files */
        const char *bad1 = "/tmp/rtg_test_flight_bad1.ini", *bad2 = "/tmp/rtg_test_flight_bad2.ini";
        FILE *f = fopen(bad1, "w");
        fprintf(f, "[plant]\ntrolley_gain = 0.9\n[crane]\ndamping_r = 1\n");
        fclose(f);
        n = fz_plant_load(bad1, p, 16, err, sizeof err);
        CHECK(n < 0 && strstr(err, "bad1.ini:3:") && strstr(err, "only a [plant] section"), "F9 other section: %s", err);
        f = fopen(bad2, "w");
        fprintf(f, "[plant]\nhoist_lag = -1\n");
        fclose(f);
        n = fz_plant_load(bad2, p, 16, err, sizeof err);
        CHECK(n < 0 && strstr(err, "bad2.ini:2:") && strstr(err, "hoist_lag"), "F9 bad value: %s", err);
        remove(bad1);
        remove(bad2);
    }
    printf("test_flight: %d checks, %d failed\n", checks, failures);
    return failures != 0;
}
