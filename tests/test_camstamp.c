/* test_camstamp.c: the camera's frame time stamps in the 2D tracking loop (issue 16).
 *
 *   test_camstamp CASE FLL
 *     S1 the plant's stamp: on a 10 Hz camera 0.1 s late every new sample's stamp is its
 *        sample time less the delay (plus sense_stamp_error), its age 0.1 s (0.07 s with a
 *        +0.03 s error); the nominal camera's stamp is the period's time; sense_stamp 0: NAN
 *     S2 camera_stamp on (cases/ch7.ini's default) with the shipped controller FLL: the slow
 *        camera (10 Hz, 0.1 s) lands within 25 mm and 1.05 T_opt at D0 = 3 and 12 m (the
 *        delay not modelled: 13.4 / 72.5 mm), and flies as the same plant with a prompt
 *        camera (10 Hz, no delay): |eps| and the deviation within 1 mm of its; a 7 Hz camera
 *        0.1 s late (frames off the control periods: ages 0.1..0.11 s) within 1 mm at 12 m
 *     S3 the same bits with camera_stamp on and off where no sample is late: nominal D0 2, 7,
 *        12, 16 m, the 2 kN gusty wind (with and against the move) at 3 and 12 m, 10 mm noise
 *     S4 a camera that does not stamp (sense_stamp 0): the loop falls back to camera_delay
 *        (known: the stamp's flight to the bit, the same age) and to no delay (the flight
 *        with camera_stamp off)
 *     S5 a stamp 2 ms off (sense_stamp_error 0.002, -0.002; a PTP-synchronised camera is off
 *        by microseconds): the slow camera at 12 m within the measured 0.86 mm (eps) and
 *        6.13 mm (deviation) + 5% (the shipped controller: a stamp error is a wrong age;
 *        +5 / +10 ms, the age read short: 11 / 26 mm)
 *     S6 a camera without stamps (camera_stamp off), the delay searched as cases/ch7.ini does
 *        (camera_delay_max 0.1 s, camera_delay_ratio 0.1): the slow camera within 25 mm at 3
 *        and 12 m; the 2 kN gusty wind (D0 3..16 m), a 10 Hz camera without delay and the
 *        nominal plant the same bits as without the search
 * Exit 0 pass, 1 fail, 2 usage.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tune.h"

#include "check.h"

/* ------------------------------------------------------------------ */
/* S1: the stamps a controller sees */
typedef struct stamp_ctl {
    double last, delay, err;
    int n, bad, nan;
    double age_min, age_max;
} stamp_ctl;

static fz_result sc_reset(void *self, const fz_task *task)
{
    (void)task;
    stamp_ctl *c = self;
    c->last = NAN;
    c->n = c->bad = c->nan = 0;
    c->age_min = INFINITY;
    c->age_max = -INFINITY;
    return FZ_OK;
}

static fz_result sc_step(void *self, const fz_sense *s, double u[CRANE_NU], char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    stamp_ctl *c = self;
    u[CRANE_X_T] = s->t < 2.0 ? 0.3 : s->t < 4.0 ? -0.3 : 0.0; /* a swing to sample */
    if (isnan(s->t_x_s)) {
        c->nan++;
        return FZ_OK;
    }
    if (s->t_x_s != c->last) {
        c->last = s->t_x_s;
        c->n++;
        double age = s->t - s->t_x_s;
        if (s->t > c->delay + 1e-9) { /* (the first samples show the start, stamped before it) */
            if (age < c->age_min) c->age_min = age;
            if (age > c->age_max) c->age_max = age;
        }
    }
    return FZ_OK;
}

static void stamps(const fz_task *task, const fz_plant *pl, stamp_ctl *sc)
{
    fz_controller ctl = {sc, sc_reset, sc_step, NULL, 6.0, NAN, NULL};
    fz_fly_result res;
    char err[256];
    sc->delay = pl->sense_delay;
    fz_result r = fz_flight(task, &ctl, pl, NULL, NULL, NULL, &res, err, sizeof err);
    CHECK(r == FZ_OK, "stamp flight: %s", err);
}

static void t_plant_stamps(const tune_setup *st)
{
    fz_plant nom, cam, cam_e, cam_off;
    fz_plant_nominal(&nom);
    cam = nom;
    cam.sense_rate = 10.0;
    cam.sense_delay = 0.1;
    cam_e = cam;
    cam_e.sense_stamp_error = 0.03;
    cam_off = cam;
    cam_off.sense_stamp = 0.0;
    stamp_ctl sc;
    printf("S1 the camera's frame stamps (6 s flights, 0.01 s periods)\n");
    stamps(&st->task, &nom, &sc);
    printf("  nominal: %d stamps, ages %.3g..%.3g s\n", sc.n, sc.age_min, sc.age_max);
    CHECK(sc.n == 600 && sc.age_min == 0.0 && sc.age_max == 0.0 && sc.nan == 0,
          "nominal camera: %d stamps (600), ages %.17g..%.17g (0)", sc.n, sc.age_min, sc.age_max);
    stamps(&st->task, &cam, &sc);
    printf("  10 Hz, 0.1 s: %d stamps, ages %.6f..%.6f s\n", sc.n, sc.age_min, sc.age_max);
    CHECK(sc.n == 60 && fabs(sc.age_min - 0.1) < 1e-9 && fabs(sc.age_max - 0.1) < 1e-9,
          "10 Hz 0.1 s camera: %d stamps (60), ages %.9f..%.9f (0.1 at arrival)", sc.n, sc.age_min, sc.age_max);
    stamps(&st->task, &cam_e, &sc);
    CHECK(sc.n == 60 && fabs(sc.age_min - 0.07) < 1e-9 && fabs(sc.age_max - 0.07) < 1e-9,
          "stamp error +0.03 s: ages %.9f..%.9f (0.07)", sc.age_min, sc.age_max);
    stamps(&st->task, &cam_off, &sc);
    CHECK(sc.n == 0 && sc.nan == 600, "sense_stamp 0: %d stamps (0), %d NAN (600)", sc.n, sc.nan);
}

/* ------------------------------------------------------------------ */
static int fly(const tune_setup *st, const tune_fly_opts *fo, double d0, fz_engine *e, const fz_plant *pl,
               tune_fly_result *r)
{
    tune_setup s = *st;
    s.fly = *fo;
    char err[512];
    tune_result q = tune_fly_move(&s, d0, e, pl, NULL, NULL, NULL, r, NULL, err, sizeof err);
    CHECK(q == TUNE_OK && r->landed, "D0 %g plant %s: %s (landed %d)", d0, pl->name, q == TUNE_OK ? "" : err,
          r->landed);
    return q == TUNE_OK && r->landed;
}

static int same(const tune_fly_result *a, const tune_fly_result *b)
{
    return a->T_land == b->T_land && a->eps_m == b->eps_m && a->max_track_dev_m == b->max_track_dev_m &&
           a->v_land_m_s == b->v_land_m_s;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: test_camstamp CASE FLL\n");
        return 2;
    }
    crane_case *c = crane_case_load(argv[1], 0, NULL);
    tune_setup st;
    if (!c || crane_case_status(c) || tune_setup_from_case(c, &st) != TUNE_OK) {
        fprintf(stderr, "%s\n", c ? crane_case_error(c) : "nomem");
        return 2;
    }
    fz_engine *e = fz_engine_load(argv[2]);
    if (!e || fz_engine_status(e) != FZ_OK) {
        fprintf(stderr, "%s: %s\n", argv[2], e ? fz_engine_error(e) : "nomem");
        return 2;
    }
    t_plant_stamps(&st);

    tune_fly_opts on = st.fly, off = st.fly;
    on.camera_stamp = 1.0;
    off.camera_stamp = 0.0;
    CHECK(st.fly.camera_stamp == 1.0, "%s: camera_stamp %g (1 expected: the default)", argv[1], st.fly.camera_stamp);
    fz_plant nom, cam, prompt, wind, against, noise;
    fz_plant_nominal(&nom);
    cam = prompt = wind = against = noise = nom;
    snprintf(cam.name, sizeof cam.name, "camera_slow");
    cam.sense_rate = 10.0;
    cam.sense_delay = 0.1;
    prompt = cam;
    snprintf(prompt.name, sizeof prompt.name, "camera_10Hz");
    prompt.sense_delay = 0.0;
    snprintf(wind.name, sizeof wind.name, "wind_2kN");
    wind.wind_force = 2000.0;
    wind.wind_gust = 500.0;
    against = wind;
    snprintf(against.name, sizeof against.name, "wind_2kN_against");
    against.wind_force = -2000.0;
    against.wind_gust = 0.0; /* (as the family's) */
    snprintf(noise.name, sizeof noise.name, "noise_10mm");
    noise.noise_sd = 0.01;
    noise.seed = 7;
    tune_fly_result r, r0, rp;

    printf("S2 the slow camera (10 Hz, 0.1 s) with camera_stamp, controller %s\n", argv[2]);
    for (int d = 3; d <= 12; d += 9)
        if (fly(&st, &on, d, e, &cam, &r) && fly(&st, &off, d, e, &cam, &r0) && fly(&st, &on, d, e, &prompt, &rp)) {
            printf("  D0 %2d m: eps %+.2f mm, dev %.2f mm, T_land / T_opt %.4f (stamps off: eps %+.2f mm; a prompt "
                   "10 Hz camera: eps %+.2f mm, dev %.2f mm)\n",
                   d, 1e3 * r.eps_m, 1e3 * r.max_track_dev_m, r.T_land / r.T_opt, 1e3 * r0.eps_m, 1e3 * rp.eps_m,
                   1e3 * rp.max_track_dev_m);
            CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
                  "camera_slow D0 %d: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f", d, 1e3 * r.eps_m,
                  r.T_land / r.T_opt, r.v_land_m_s);
            CHECK(fabs(r.eps_m - rp.eps_m) <= 1e-3 && fabs(r.max_track_dev_m - rp.max_track_dev_m) <= 1e-3,
                  "camera_slow D0 %d: eps %.3f / dev %.3f mm against the prompt camera's %.3f / %.3f", d,
                  1e3 * r.eps_m, 1e3 * r.max_track_dev_m, 1e3 * rp.eps_m, 1e3 * rp.max_track_dev_m);
        }

    /* frames off the control periods (7 Hz, 0.1 s): each sample waits up to a period more to be read,
     * an age a constant camera_delay does not know (measured 19.1 mm at 12 m), the stamp does (0.00) */
    fz_plant c7 = cam;
    snprintf(c7.name, sizeof c7.name, "camera_7Hz");
    c7.sense_rate = 7.0;
    tune_fly_opts kd = off;
    kd.camera_delay = 0.1;
    if (fly(&st, &on, 12.0, e, &c7, &r) && fly(&st, &kd, 12.0, e, &c7, &r0)) {
        printf("  7 Hz, 0.1 s, D0 12 m: stamped eps %+.2f mm, dev %.2f mm; camera_delay 0.1: eps %+.2f mm\n",
               1e3 * r.eps_m, 1e3 * r.max_track_dev_m, 1e3 * r0.eps_m);
        CHECK(fabs(r.eps_m) <= 1e-3 && r.max_track_dev_m <= 1e-3, "7 Hz camera stamped: eps %.3f mm, dev %.3f mm (<= 1)",
              1e3 * r.eps_m, 1e3 * r.max_track_dev_m);
    }

    printf("S3 no late sample: the same bits with camera_stamp on and off\n");
    static const double d0s[] = {2, 7, 12, 16};
    for (int i = 0; i < 4; i++)
        if (fly(&st, &on, d0s[i], e, &nom, &r) && fly(&st, &off, d0s[i], e, &nom, &r0))
            CHECK(same(&r, &r0), "nominal D0 %g: eps %.17g / %.17g", d0s[i], r.eps_m, r0.eps_m);
    const fz_plant *pls[3] = {&wind, &against, &noise};
    for (int k = 0; k < 3; k++)
        for (int d = 3; d <= 12; d += 9)
            if (fly(&st, &on, d, e, pls[k], &r) && fly(&st, &off, d, e, pls[k], &r0)) {
                printf("  %s D0 %2d m: eps %+.2f mm\n", pls[k]->name, d, 1e3 * r.eps_m);
                CHECK(same(&r, &r0), "%s D0 %d: eps %.17g / %.17g", pls[k]->name, d, r.eps_m, r0.eps_m);
            }

    printf("S4 a camera without stamps: camera_delay, else none\n");
    fz_plant cam_ns = cam;
    cam_ns.sense_stamp = 0.0;
    tune_fly_opts known = on;
    known.camera_delay = 0.1;
    if (fly(&st, &on, 12.0, e, &cam, &r) && fly(&st, &known, 12.0, e, &cam_ns, &r0))
        CHECK(same(&r, &r0), "no stamps, camera_delay 0.1: eps %.17g against the stamps' %.17g", r0.eps_m, r.eps_m);
    if (fly(&st, &on, 12.0, e, &cam_ns, &r) && fly(&st, &off, 12.0, e, &cam, &r0))
        CHECK(same(&r, &r0), "no stamps, no camera_delay: eps %.17g against stamps off %.17g", r.eps_m, r0.eps_m);

    printf("S5 stamps 2 ms off (sense_stamp_error; a PTP-synchronised camera: microseconds), slow camera, D0 12 m\n");
    for (int k = -1; k <= 1; k += 2) {
        fz_plant ce = cam;
        ce.sense_stamp_error = 0.002 * k;
        if (fly(&st, &on, 12.0, e, &ce, &r)) {
            printf("  error %+.3f s: eps %+.2f mm, dev %.2f mm\n", ce.sense_stamp_error, 1e3 * r.eps_m,
                   1e3 * r.max_track_dev_m);
            /* measured (shipped FLL) -0.86 / -0.17 mm, dev 2.10 / 6.13 mm: the worst + 5% */
            CHECK(fabs(r.eps_m) <= 0.90e-3 && r.max_track_dev_m <= 6.44e-3,
                  "stamp error %+.3f s: eps %.2f mm (<= 0.90), dev %.2f mm (<= 6.44)", ce.sense_stamp_error,
                  1e3 * r.eps_m, 1e3 * r.max_track_dev_m);
        }
    }
    printf("S6 cameras without stamps: the delay searched (ch7.ini's camera_delay_max %g s, ratio %g)\n",
           st.fly.camera_delay_max, st.fly.camera_delay_ratio);
    tune_fly_opts srch = off, none = off;
    none.camera_delay_max = 0.0;
    CHECK(srch.camera_delay_max == 0.1 && srch.camera_delay_ratio == 0.1, "%s: camera_delay_max %g, ratio %g (0.1, 0.1)",
          argv[1], srch.camera_delay_max, srch.camera_delay_ratio);
    for (int d = 3; d <= 12; d += 9)
        if (fly(&st, &srch, d, e, &cam, &r)) {
            printf("  camera_slow D0 %2d m: eps %+.2f mm, dev %.2f mm\n", d, 1e3 * r.eps_m, 1e3 * r.max_track_dev_m);
            CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt, "searched, camera_slow D0 %d: eps %.2f mm", d,
                  1e3 * r.eps_m);
        }
    /* the 2 kN gusty wind: the stricter ratio (0.1; 0.3 took a 0.1 s delay at 12 m, t = 3.2 s, while the
     * disturbance estimate was still rising) leaves it as without the search, the 10 Hz camera without a
     * delay, the nominal plant too */
    static const double dw[] = {3, 9, 12, 14, 16};
    fz_plant r10 = prompt;
    for (int i = 0; i < 5; i++)
        for (int k = 0; k < 3; k++) {
            const fz_plant *pk = k == 0 ? &wind : k == 1 ? &r10 : &nom;
            if (fly(&st, &srch, dw[i], e, pk, &r) && fly(&st, &none, dw[i], e, pk, &r0))
                CHECK(same(&r, &r0), "searched, %s D0 %g: eps %.17g against %.17g without the search", pk->name,
                      dw[i], r.eps_m, r0.eps_m);
        }
    printf("%d checks, %d failed\n", checks, failures);
    fz_engine_free(e);
    crane_case_free(c);
    return failures != 0;
}
