/* track_trace.c: one tracking flight over time (a diagnosis, not a test).
 * usage: rtg_track_trace CASE FLL PLANTS D0 PLANT [--set KEY=VALUE]...
 * Flies the case's move from D0 with the tracking controller FLL on the plant named PLANT of the
 * plant file PLANTS (as rtg_track_family flies one row) and prints every RTG_TRACE_EVERY s (0.5)
 * of the flight: t, the trolley's x_T, its error x_T - x_T,ref from the first reference (mm; a
 * move toward -X: positive is behind), its speed error and speed, the trolley command
 * after saturation, the spreader's errors in X and height (mm), the cable's error (mm), the hoist's
 * speed error and command; then the flight's result as rtg_track_family's row (and the re-plans).
 * The errors are from the reference the flight started with (a re-planned flight's later references
 * are not shown). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtg_util.h"
#include "tune.h"

typedef struct trace {
    const tune_ref *ref;
    double every, next;
} trace;

static int trace_sample(void *user, double t, const double *x, const double *u, const double *ps)
{
    trace *d = user;
    if (t + 1e-9 < d->next)
        return 0;
    d->next += d->every;
    double xT, vT, l, vl, xs, zs;
    tune_ref_eval(d->ref, t, &xT, &vT, &l, &vl, NULL, NULL, &xs, &zs);
    printf("%7.2f %9.4f %+8.1f %+8.4f %8.4f %+8.4f | %+8.1f %+8.1f | %+7.1f %+8.4f %+7.3f\n", t, x[CRANE_X_T],
           1e3 * (x[CRANE_X_T] - xT), x[CRANE_RATE(CRANE_X_T)] - vT, x[CRANE_RATE(CRANE_X_T)], u[CRANE_X_T],
           1e3 * (ps[0] - xs), 1e3 * (ps[2] - zs), 1e3 * (x[CRANE_L] - l), x[CRANE_RATE(CRANE_L)] - vl, u[CRANE_L]);
    return 0;
}

int main(int argc, char **argv)
{
    rtg_malloc_tune(); /* (as rtg's main) */
    const char *sets[32];
    int nset = 0;
    if (argc < 6) {
        fprintf(stderr, "usage: rtg_track_trace CASE FLL PLANTS D0 PLANT [--set KEY=VALUE]...\n");
        return 2;
    }
    for (int i = 6; i < argc; i++) {
        if (!strcmp(argv[i], "--set") && i + 1 < argc && nset < 32) {
            sets[nset++] = argv[++i];
        } else {
            fprintf(stderr, "rtg_track_trace: unexpected argument %s\n", argv[i]);
            return 2;
        }
    }
    crane_case *c = crane_case_load(argv[1], nset, sets);
    tune_setup s;
    if (!c || crane_case_status(c) || tune_setup_from_case(c, &s) || crane_case_check_unused(c)) {
        fprintf(stderr, "%s\n", c ? crane_case_error(c) : "out of memory");
        return 2;
    }
    fz_engine *e = fz_engine_load(argv[2]);
    if (!e || fz_engine_status(e)) {
        fprintf(stderr, "%s: %s\n", argv[2], e ? fz_engine_error(e) : "out of memory");
        return 2;
    }
    static fz_plant pl[64];
    char err[2048];
    int np = fz_plant_load(argv[3], pl, 64, err, sizeof err);
    if (np < 0) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    char *end;
    double d0 = strtod(argv[4], &end);
    if (end == argv[4] || *end) {
        fprintf(stderr, "rtg_track_trace: D0 %s: not a number\n", argv[4]);
        return 2;
    }
    int p = -1;
    for (int i = 0; i < np; i++)
        if (!strcmp(pl[i].name, argv[5]))
            p = i;
    if (p < 0) {
        fprintf(stderr, "%s: no plant named %s\n", argv[3], argv[5]);
        return 2;
    }
    tune_ref *ref;
    if (tune_setup_ref(&s, d0, NULL, &ref, err, sizeof err) != TUNE_OK) {
        fprintf(stderr, "D0 = %g: %s\n", d0, err);
        return 1;
    }
    const char *ev = getenv("RTG_TRACE_EVERY");
    trace d = {ref, ev && atof(ev) > 0.0 ? atof(ev) : 0.5, 0.0};
    printf("%7s %9s %8s %8s %8s %8s | %8s %8s | %7s %8s %7s\n", "t", "x_T", "dxT_mm", "dvT", "v_T", "u_T", "dxs_mm",
           "dzs_mm", "dl_mm", "dvl", "u_l");
    tune_fly_result r;
    tune_result rc = tune_fly(ref, e, &pl[p], &s.fly, trace_sample, &d, &r, err, sizeof err);
    if (rc != TUNE_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    printf("%s at %g m: eps %+.2f mm, T_land/T_opt %.4f, v_land %.3f m/s, dev %.2f mm, T_ref %.3f s, T_opt %.3f s, "
           "landed %d, re-plans %d (failed %d)\n",
           pl[p].name, d0, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s, 1e3 * r.max_track_dev_m, r.T_plan, r.T_opt,
           r.landed, r.nreplan, r.nreplan_fail);
    tune_ref_free(ref);
    fz_engine_free(e);
    crane_case_free(c);
    return 0;
}
