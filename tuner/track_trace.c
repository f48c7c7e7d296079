/* trace one (D0, plant) flight: rtg trace CASE FLL PLANTS D0 NAME [--set K=V]... */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "rtg_util.h"
#include "tune.h"
typedef struct { const tune_ref *ref; double every, next; } tr_t;
static int smp(void *user, double t, const double *x, const double *u, const double *ps)
{
    tr_t *d = user;
    if (t + 1e-9 < d->next) return 0;
    d->next += d->every;
    double xT, vT, l, vl, rx, vrx, xs, zs;
    tune_ref_eval(d->ref, t, &xT, &vT, &l, &vl, &rx, &vrx, &xs, &zs);
    printf("%7.2f %9.4f %+8.1f %+7.4f %8.4f %+8.4f | %+8.1f %+8.1f | %+7.1f %+7.4f %+7.3f\n", t, x[CRANE_X_T], 1e3 * (x[CRANE_X_T] - xT),
           x[CRANE_RATE(CRANE_X_T)] - vT, x[CRANE_RATE(CRANE_X_T)], u[CRANE_X_T], 1e3 * (ps[0] - xs), 1e3 * (ps[2] - zs),
           1e3 * (x[CRANE_L] - l), x[CRANE_RATE(CRANE_L)] - vl, u[CRANE_L]);
    return 0;
}
int main(int argc, char **argv)
{
    rtg_malloc_tune();
    int nset = 0; const char *sets[32];
    for (int i = 6; i + 1 < argc; i += 2) sets[nset++] = argv[i + 1];
    crane_case *c = crane_case_load(argv[1], nset, sets);
    tune_setup s;
    if (!c || crane_case_status(c) || tune_setup_from_case(c, &s)) { fprintf(stderr, "%s\n", crane_case_error(c)); return 2; }
    fz_engine *e = fz_engine_load(argv[2]);
    static fz_plant pl[64]; char err[2048];
    int np = fz_plant_load(argv[3], pl, 64, err, sizeof err);
    double d0 = atof(argv[4]);
    int p = -1;
    for (int i = 0; i < np; i++) if (!strcmp(pl[i].name, argv[5])) p = i;
    if (p < 0) { fprintf(stderr, "no plant\n"); return 2; }
    tune_ref *ref;
    if (tune_setup_ref(&s, d0, NULL, &ref, err, sizeof err) != TUNE_OK) { fprintf(stderr, "%s\n", err); return 1; }
    tr_t d = {ref, getenv("EVERY") ? atof(getenv("EVERY")) : 0.5, 0.0};
    printf("      t       x_T  dxT_mm    dvT      v_T     u_T   |  dxs_mm   dzs_mm |  dl_mm    dvl    u_l\n");
    tune_fly_result r;
    tune_result rc = tune_fly(ref, e, &pl[p], &s.fly, smp, &d, &r, err, sizeof err);
    printf("rc %d eps %+.2f mm T/Topt %.4f T_ref %.3f T_opt %.3f v %.3f dev %.2f nreplan %d fail %d\n", rc, 1e3 * r.eps_m,
           r.T_land / r.T_opt, r.T_plan, r.T_opt, r.v_land_m_s, 1e3 * r.max_track_dev_m, r.nreplan, r.nreplan_fail);
    return 0;
}
