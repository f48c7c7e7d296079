/* track_family.c: a tracking controller flown over a plant file, per plant
 * and move (a benchmark that prints figures, not a test).
 * usage: rtg_track_family CASE FLL PLANTS [D0LIST] [-j N] [--dep] [--set KEY=VALUE]...
 * Prints one line per (D0, plant): eps (mm), T_land / T_opt, vertical
 * touch-down speed (m/s), the largest tracking deviation (mm, from the
 * reference flown: a re-planned flight's from its latest), with --dep the
 * largest departure from the reference the flight started with (dep_mm:
 * the plan at the case's plan margin, the time optimum at 1; the spreader
 * sampled every [fuzzy] dt_out and at touch-down), the flown reference's T /
 * T_opt, the plant's own time optimum / T_opt (T_pl: the move planned on the
 * plant, tune_plant_T_opt: what no controller of that plant can beat), and a
 * summary: the worst |eps|, T_land / T_opt and touch-down speed, and the
 * flights that miss |eps| <= 25 mm, T_land <= 1.05 T_opt or v <= 0.2 m/s; a
 * miss on T_land alone that lands within 1.05 of the plant's own optimum is
 * marked "MISS (plant)": the plant cannot physically follow the model's
 * optimum. A flight one of whose in-flight re-plans failed in Ipopt (the
 * reference flown kept: fz_fly_result.nreplan_fail) is marked "(re-plans
 * failed: N)", and a last line counts those flights and their misses. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtg_util.h"
#include "tune.h"

typedef struct job {
    const tune_setup *s;
    tune_ref **refs;
    fz_engine **eng;
    const fz_plant *pl;
    int np;
    tune_fly_result *res;
    tune_result *rc;
    double *T_pl; /* the plant's own time optimum, s (NaN: not planned) */
    char (*err)[512];
    double *dep; /* --dep: the departures (NULL: not asked) */
} job;

typedef struct dep_acc {
    const tune_ref *ref;
    double max;
} dep_acc;

/* the spreader's distance from the plan the flight started with, the largest so far */
static int dep_sample(void *user, double t, const double *x, const double *u, const double *p_s)
{
    (void)x;
    (void)u;
    dep_acc *d = user;
    double xs, zs;
    tune_ref_eval(d->ref, t, NULL, NULL, NULL, NULL, NULL, NULL, &xs, &zs);
    double e = hypot(p_s[0] - xs, p_s[2] - zs);
    if (e > d->max)
        d->max = e;
    return 0;
}

static void fly_one(void *user, int i, int slot)
{
    job *j = user;
    int m = i / j->np, p = i % j->np;
    dep_acc d = {j->refs[m], 0.0};
    j->rc[i] = tune_fly(j->refs[m], j->eng[slot], &j->pl[p], &j->s->fly, j->dep ? dep_sample : NULL, &d, &j->res[i],
                        j->err[i], sizeof j->err[i]);
    if (j->dep)
        j->dep[i] = d.max;
    char e2[512];
    if (tune_plant_T_opt(j->refs[m], &j->pl[p], &j->T_pl[i], e2, sizeof e2) != TUNE_OK) {
        j->T_pl[i] = NAN;
        fprintf(stderr, "rtg_track_family: %s\n", e2);
    }
}

int main(int argc, char **argv)
{
    rtg_malloc_tune(); /* (as rtg's main) */
    const char *pos[4] = {0};
    int npos = 0, nth = 2, nset = 0, want_dep = 0;
    const char *sets[32];
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-j") && i + 1 < argc)
            nth = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--dep"))
            want_dep = 1;
        else if (!strcmp(argv[i], "--set") && i + 1 < argc && nset < 32)
            sets[nset++] = argv[++i];
        else if (npos < 4)
            pos[npos++] = argv[i];
    }
    if (npos < 3) {
        fprintf(stderr, "usage: rtg_track_family CASE FLL PLANTS [D0LIST] [-j N] [--dep] [--set KEY=VALUE]...\n");
        return 2;
    }
    crane_case *c = crane_case_load(pos[0], nset, sets);
    tune_setup s;
    if (!c || crane_case_status(c) || tune_setup_from_case(c, &s) || crane_case_check_unused(c)) {
        fprintf(stderr, "%s\n", c ? crane_case_error(c) : "out of memory");
        return 2;
    }
    fz_engine *e = fz_engine_load(pos[1]);
    if (!e || fz_engine_status(e)) {
        fprintf(stderr, "%s: %s\n", pos[1], e ? fz_engine_error(e) : "out of memory");
        return 2;
    }
    static fz_plant pl[64];
    char err[2048];
    int np = fz_plant_load(pos[2], pl, 64, err, sizeof err);
    if (np < 0) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    double d0[64];
    int nd = tune_parse_list(npos > 3 ? pos[3] : "3,12", d0, 64, err, sizeof err);
    if (nd < 0) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    tune_ref *refs[64];
    for (int m = 0; m < nd; m++)
        if (tune_setup_ref(&s, d0[m], NULL, &refs[m], err, sizeof err) != TUNE_OK) {
            fprintf(stderr, "D0 = %g: %s\n", d0[m], err);
            return 1;
        }
    if (nth < 1)
        nth = 1;
    fz_engine *eng[16];
    for (int k = 0; k < nth && k < 16; k++)
        eng[k] = fz_engine_clone(e);
    int n = nd * np;
    tune_fly_result *res = rtg_calloc((size_t)n, sizeof *res);
    tune_result *rc = rtg_calloc((size_t)n, sizeof *rc);
    char(*errs)[512] = rtg_calloc((size_t)n, sizeof *errs);
    double *dep = want_dep ? rtg_calloc((size_t)n, sizeof *dep) : NULL;
    double *T_pl = rtg_calloc((size_t)n, sizeof *T_pl);
    job j = {&s, refs, eng, pl, np, res, rc, T_pl, errs, dep};
    rtg_parallel_for(n, nth < 16 ? nth : 16, fly_one, &j);
    double weps = 0, wrel = 0, wv = 0;
    int miss = 0, miss_plant = 0, nfail_fl = 0, nfail_miss = 0;
    printf("%6s %-20s %9s %8s %7s %8s %8s %8s%s\n", "D0", "plant", "eps_mm", "T/Topt", "v_land", "dev_mm", "T_ref/To",
           "T_pl/To", dep ? "   dep_mm" : "");
    for (int m = 0; m < nd; m++)
        for (int p = 0; p < np; p++) {
            int i = m * np + p;
            tune_fly_result *r = &res[i];
            if (rc[i] != TUNE_OK || !r->landed) {
                printf("%6g %-20s  FAILED %s\n", d0[m], pl[p].name, rc[i] != TUNE_OK ? errs[i] : "did not land");
                miss++;
                continue;
            }
            double rel = r->T_land / r->T_opt;
            char dcol[32] = "";
            if (dep)
                snprintf(dcol, sizeof dcol, " %8.2f", 1e3 * dep[i]);
            int bad = fabs(r->eps_m) > 0.025 || rel > 1.05 || r->v_land_m_s > 0.2;
            /* missed on the landing time alone, within 1.05 of the plant's own optimum */
            int plant = bad && fabs(r->eps_m) <= 0.025 && r->v_land_m_s <= 0.2 && r->T_land <= 1.05 * T_pl[i];
            char fcol[48] = "";
            if (r->nreplan_fail)
                snprintf(fcol, sizeof fcol, "  (re-plans failed: %d)", r->nreplan_fail);
            printf("%6g %-20s %+9.2f %8.4f %7.3f %8.2f %8.4f %8.4f%s%s%s\n", d0[m], pl[p].name, 1e3 * r->eps_m, rel,
                   r->v_land_m_s, 1e3 * r->max_track_dev_m, r->T_plan / r->T_opt, T_pl[i] / r->T_opt, dcol,
                   plant ? "  MISS (plant)" : bad ? "  MISS" : "", fcol);
            nfail_fl += r->nreplan_fail > 0;
            nfail_miss += r->nreplan_fail > 0 && bad;
            miss_plant += plant;
            weps = fmax(weps, fabs(r->eps_m));
            wrel = fmax(wrel, rel);
            wv = fmax(wv, r->v_land_m_s);
            miss += fabs(r->eps_m) > 0.025 || rel > 1.05 || r->v_land_m_s > 0.2;
        }
    printf("worst |eps| %.2f mm, worst T_land/T_opt %.4f, worst v_land %.3f m/s, misses %d of %d"
           " (%d of them within 1.05 of the plant's own optimum)\n",
           1e3 * weps, wrel, wv, miss, n, miss_plant);
    printf("flights with a failed re-plan (the reference flown kept): %d of %d, %d of them missing\n", nfail_fl, n,
           nfail_miss);
    for (int m = 0; m < nd; m++)
        tune_ref_free(refs[m]);
    for (int k = 0; k < nth && k < 16; k++)
        fz_engine_free(eng[k]);
    fz_engine_free(e);
    rtg_free(res);
    rtg_free(dep);
    rtg_free(rc);
    rtg_free(errs);
    rtg_free(T_pl);
    crane_case_free(c);
    return 0;
}
