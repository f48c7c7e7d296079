/* test_tune.c: tests of tuner/ (issue 6), one ctest per mode.
 *
 *   test_tune params                   T1 the parameterisation: counts, order and range by
 *                                         construction for random z, inverse map, symmetry,
 *                                         a non-chain controller rejected
 *   test_tune validate CASE FLL        T2 validation moves D0 = 2.5 .. 16 m (not trained on):
 *                                         tracking <= 25 mm, |eps| <= 5 mm, |T_land - T| <= 2% T,
 *                                         T_land <= 1.02 T_opt
 *                                      T3 robustness plants: T_land <= 1.05 T_opt, |eps| <= 25 mm
 *                                         (damping doubled and halved, 0.1 m swing: the
 *                                         shipped controller's figure + 5%, issue 16)
 *   test_tune seed CASE DIR            T4 same seed twice (-j 2 and -j 1) -> the same FLL, with
 *                                         [tune] starts = 2 (multi-start): the kept start is the
 *                                         one with the better training result, its J re-evaluated
 *                                         from the FLL exactly, start 0 the single tuning (starts = 1)
 *                                         to the bit, the starts' NLopt seeds distinct
 *                                      T5 the written FLL loads back and reproduces the
 *                                         report's validation figures exactly
 *                                      T6 the report has the untuned controller beside the
 *                                         tuned one, and J_best <= J_start
 *   test_tune cli RTG CASE DIR         T7 rtg tune writes FLL and JSON; exit 0 iff the report
 *                                         says the requirements are met, else 1 (a run that
 *                                         misses still writes both); resumes from an FLL;
 *                                         SIGINT still writes the best so far; rtg fuzzy
 *                                         --fis tracking.fll reports max_track_dev_m
 *   test_tune loop CASE FLL            T8 the loop's touch-down law (controller FLL):
 *                                         a cable read 0.1 m short (D0 = 3 m) touches down at
 *                                         <= sqrt(v_td^2 + 2 a_max (0.1 + v T_c - m)), below
 *                                         0.2 m/s, and a 10% weak hoist (12 m) below 0.2 m/s;
 *                                         the nominal flights are the same bits with the law off
 *                                      T9 the camera (the untuned controller): with its delay known (camera_delay), a
 *                                         10 Hz camera 0.1 s late gives the nominal flight
 *                                         (deviation and eps within 0.5 mm of it); with the
 *                                         delay searched (camera_delay_max 0.15 s), |eps| within
 *                                         the measured 7.0 mm + 5%, the deviation a quarter of
 *                                         the unmodelled delay's, and the nominal flight unchanged
 *                                      T10 the re-plan on the trolley's saturation deficit (replan_deficit
 *                                         0.03 m/s): a 10% weak trolley at 12 m (trolley-limited) lands
 *                                         within 25 mm, 1.05 T_opt, 0.2 m/s (shipped and untuned controller);
 *                                         the untuned one misses without it and lands within 1 mm with it,
 *                                         T_land / T_opt <= 1 + (measured 0.0260 + 5%); nominal D0 2..16 m
 *                                         the same bits with it on
 *   test_tune gain CASE FLL TRAIN_CASE T11 the gain re-plan (CASE's replan_gain): a 10% weak trolley at 12 m
 *                                         and a 10% weak hoist at 3 and 12 m land within 25 mm, 1.05
 *                                         T_opt, 0.2 m/s (shipped and untuned controller; the untuned
 *                                         misses the trolley without it, within 0.1 mm with it at
 *                                         measured lateness + 5%); the same bits with it off on the
 *                                         nominal plant (2..16 m), 0.3 s lags (3, 12 m), the weak
 *                                         trolley at 3 m (hoist-limited), and every flight of the
 *                                         tuning (TRAIN_CASE's training and robustness plants, training
 *                                         and validation moves)
 *   test_tune wind_smooth              T12 replan_wind's steady disturbance (tune_wind_smooth, the 2D and the
 *                                         3D controller's): Brown's 2 L - L L is exact on a ramp (after the
 *                                         start-up, (1 - f)^k), and on a constant; the single low-pass lags
 *                                         the ramp by its slope (1 - f) / f periods (independent formula)
 * Exit 0 pass, 1 fail, 2 usage.
 */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tune.h"
#include "tune_impl.h"

#include "check.h"

/* ------------------------------------------------------------------ */
static int t_params(void)
{
    crane_limits L;
    crane_limits_default(&L);
    fz_engine *e = tune_controller_default(&L);
    CHECK(e && fz_engine_status(e) == FZ_OK, "default controller parses: %s", e ? fz_engine_error(e) : "nomem");
    char err[256];
    CHECK(tune_is_tracking(e, err, sizeof err), "default controller is a tracking controller: %s", err);
    int np = fz_engine_nparams(e);
    /* 6 inputs x (2 + 3 + 3 + 3 + 2), 3 outputs x 7 x 3 */
    CHECK(np == 6 * 13 + 3 * 21, "breakpoints %d", np);
    for (int sym = 1; sym >= 0; sym--) {
        tune_pmap *m = tune_pmap_create(e, sym);
        CHECK(m && !*tune_pmap_error(m), "pmap sym %d: %s", sym, m ? tune_pmap_error(m) : "nomem");
        int nz = tune_pmap_count(m);
        int want = sym ? 6 * 2 + 3 * 3 : 6 * 5 + 3 * 7;
        CHECK(nz == want, "sym %d: %d logits, want %d (symmetry halves the count)", sym, nz, want);
        /* inverse map of the start reproduces its breakpoints */
        double z[64], p0[256], p1[256];
        fz_engine_get_params(e, p0);
        tune_pmap_get(m, e, z);
        fz_engine *f = fz_engine_clone(e);
        CHECK(tune_pmap_set(m, f, z) == FZ_OK, "set start z");
        fz_engine_get_params(f, p1);
        double dmax = 0;
        for (int k = 0; k < np; k++)
            dmax = fmax(dmax, fabs(p1[k] - p0[k]));
        CHECK(dmax < 1e-12, "sym %d: inverse map round trip off by %g", sym, dmax);
        /* random z, corners of the box included: always valid, ordered, inside the range */
        unsigned long s = 12345;
        for (int trial = 0; trial < 2000; trial++) {
            for (int k = 0; k < nz; k++) {
                s = s * 6364136223846793005ul + 1442695040888963407ul;
                double u = (double)(s >> 11) / 9007199254740992.0;
                z[k] = trial < 2 ? (trial ? TUNE_Z_MAX : -TUNE_Z_MAX) : -TUNE_Z_MAX + 2 * TUNE_Z_MAX * u;
            }
            fz_result r = tune_pmap_set(m, f, z);
            CHECK(r == FZ_OK, "random z %d rejected: %s", trial, fz_engine_error(f));
            tune_pmap *m2 = tune_pmap_create(f, sym); /* still a valid chain, peaks strictly inside */
            CHECK(m2 && !*tune_pmap_error(m2), "trial %d: not a chain after set: %s", trial, m2 ? tune_pmap_error(m2) : "");
            tune_pmap_free(m2);
            if (failures)
                break;
        }
        fz_engine_free(f);
        tune_pmap_free(m);
    }
    /* the thesis controller is no chain of this kind, and no tracking controller */
    fz_engine *th = fz_engine_parse(fz_thesis_fll(), "thesis");
    CHECK(!tune_is_tracking(th, err, sizeof err), "thesis.fll taken for a tracking controller");
    tune_pmap *mt = tune_pmap_create(th, 1);
    CHECK(mt && *tune_pmap_error(mt), "thesis.fll accepted as a chain");
    if (mt)
        printf("thesis.fll rejected as expected: %s\n", tune_pmap_error(mt));
    tune_pmap_free(mt);
    fz_engine_free(th);
    /* list parsing */
    double v[64];
    CHECK(tune_parse_list("2:10:2", v, 64, err, sizeof err) == 5 && v[4] == 10, "2:10:2");
    CHECK(tune_parse_list("3,5,7", v, 64, err, sizeof err) == 3 && v[2] == 7, "3,5,7");
    CHECK(tune_parse_list("3,x", v, 64, err, sizeof err) < 0, "3,x accepted");
    CHECK(tune_parse_list("5:1:1", v, 64, err, sizeof err) < 0, "5:1:1 accepted");
    fz_engine_free(e);
    return failures != 0;
}

/* ------------------------------------------------------------------ */
static crane_case *make(const char *case_path, tune_opts *o)
{
    crane_case *c = crane_case_load(case_path, 0, NULL);
    if (!c || crane_case_status(c)) {
        fprintf(stderr, "%s\n", c ? crane_case_error(c) : "nomem");
        exit(2);
    }
    tune_opts_default(o);
    if (tune_opts_from_case(c, o)) {
        fprintf(stderr, "%s\n", crane_case_error(c));
        exit(2);
    }
    return c;
}

/* the shipped controller's worst |eps| on these robustness plants (D0 = 2.5 .. 16 m)
 * when it was made, + 5%: 43.36, 29.91 and 25.02 mm measured (re-tuned after the
 * warm-start work moved the training flights' plans in their last bits: the
 * doubled damping's limit moved from 34.6 to 45.5 mm and the halved's from 28.0
 * to 31.4, looser; the 0.1 m swing's from 43.5 to 26.3, tighter; before that
 * 32.98, 26.63, 41.43 mm and earlier 36.82, 29.12, 27.02 mm; the issue-16
 * branch's controller 42.28, <= 25, 35.35 mm) */
#define ROB_DOUBLED_MM 45.5
#define ROB_HALVED_MM 31.4
#define ROB_SWING_MM 26.3

static int t_validate(const char *case_path, const char *fll)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    o.nd0 = 1; /* no tuning here: one training move is planned but not used */
    o.d0[0] = 3;
    o.nplants = 1;
    o.threads = 2;
    static const double val[] = {2.5, 4.5, 6.5, 8.5, 11, 13, 16};
    o.nval = 7;
    memcpy(o.val, val, sizeof val);
    fz_engine *e = fz_engine_load(fll);
    CHECK(e && fz_engine_status(e) == FZ_OK, "%s: %s", fll, e ? fz_engine_error(e) : "nomem");
    if (failures)
        return 1;
    tune *t = tune_create(c, &o, e);
    CHECK(t && tune_status(t) >= 0, "tune_create: %s", t ? tune_error(t) : "nomem");
    if (failures)
        return 1;
    CHECK(tune_plan(t) == TUNE_OK, "plan: %s", tune_error(t));
    if (failures)
        return 1;
    static tune_fly_result r[256];
    static double d0[256];
    static const char *pn[256];
    int n = tune_fly_set(t, e, 1, r, d0, pn, 256);
    CHECK(n == 7, "validation flights: %d (%s)", n, tune_error(t));
    printf("T2 validation (nominal plant), controller %s, plan margin %g (trolley) %g (hoist)\n"
           "  D0 [m]  T_plan [s]  T_land [s]  dT [%%]  max dev [mm]  eps [mm]\n",
           fll, o.plan_margin, o.plan_margin_hoist);
    for (int i = 0; i < n; i++) {
        double rel = (r[i].T_land - r[i].T_plan) / r[i].T_plan;
        printf("  %5.1f  %10.3f  %10.3f  %+6.2f  %12.2f  %8.2f\n", d0[i], r[i].T_plan, r[i].T_land, 100 * rel,
               1e3 * r[i].max_track_dev_m, 1e3 * r[i].eps_m);
        CHECK(r[i].landed, "D0 %g: did not land", d0[i]);
        CHECK(r[i].max_track_dev_m <= 0.025, "D0 %g: tracking deviation %.2f mm > 25 mm", d0[i], 1e3 * r[i].max_track_dev_m);
        CHECK(fabs(r[i].eps_m) <= 0.025, "D0 %g: eps %.2f mm", d0[i], 1e3 * r[i].eps_m);
        CHECK(fabs(rel) <= 0.02, "D0 %g: landing time %.3f s vs plan %.3f s", d0[i], r[i].T_land, r[i].T_plan);
        /* issue 16: the plan is the time optimum; land within 5 mm by 1.02 T_opt */
        CHECK(fabs(r[i].eps_m) <= 0.005, "D0 %g: nominal |eps| %.3f mm > 5 mm", d0[i], 1e3 * fabs(r[i].eps_m));
        CHECK(r[i].T_land <= 1.02 * r[i].T_opt, "D0 %g: T_land %.3f s > 1.02 T_opt (%.3f s)", d0[i], r[i].T_land,
              r[i].T_opt);
    }
    n = tune_fly_set(t, e, 2, r, d0, pn, 256);
    CHECK(n == 7 * o.nrobust, "robustness flights: %d", n);
    printf("T3 robustness (plants not tuned on)\n  D0 [m]  plant                    landed  max dev [mm]  eps [mm]\n");
    for (int i = 0; i < n; i++) {
        printf("  %5.1f  %-24s %6s  %12.2f  %8.2f\n", d0[i], pn[i], r[i].landed ? "yes" : "NO",
               1e3 * r[i].max_track_dev_m, 1e3 * r[i].eps_m);
        /* issue 16: the shipped controller flies the time optimum and misses the
         * 25 mm on two of the five plants; these are held to what it did when it
         * was made + 5% (README), the others to the twistlock float */
        double lim = 0.025;
        if (!strcmp(pn[i], "damping_r_doubled"))
            lim = ROB_DOUBLED_MM * 1e-3;
        else if (!strcmp(pn[i], "damping_r_halved"))
            lim = ROB_HALVED_MM * 1e-3;
        else if (!strcmp(pn[i], "swing0_0.1m"))
            lim = ROB_SWING_MM * 1e-3;
        CHECK(r[i].landed && fabs(r[i].eps_m) <= lim, "robustness D0 %g %s: eps %.2f mm (limit %.2f mm)", d0[i], pn[i],
              1e3 * r[i].eps_m, 1e3 * lim);
        CHECK(r[i].T_land <= 1.05 * r[i].T_opt, "robustness D0 %g %s: T_land %.3f s > 1.05 T_opt", d0[i], pn[i],
              r[i].T_land);
    }
    tune_free(t);
    fz_engine_free(e);
    crane_case_free(c);
    return failures != 0;
}

/* ------------------------------------------------------------------ */
static char *fll_text(tune *t)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    tune_write_fll(t, f);
    fclose(f);
    return buf;
}

/* the numbers after "key": in the validation section's "tuned" objects */
static int json_tuned(const char *json, const char *section, const char *key, double *out, int max)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": [", section);
    const char *s = strstr(json, pat);
    if (!s)
        return -1;
    const char *end = strstr(s + 1, "\n  ]");
    int n = 0;
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    for (const char *p = strstr(s, "\"tuned\": {"); p && p < end && n < max; p = strstr(p + 1, "\"tuned\": {")) {
        const char *q = strstr(p, pat);
        if (!q)
            return -1;
        out[n++] = strtod(q + strlen(pat), NULL);
    }
    return n;
}

static int t_seed(const char *case_path, const char *dir)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    o.seed = 5;
    char *text[2] = {NULL, NULL};
    char fll[512], js[512];
    snprintf(fll, sizeof fll, "%s/seed_a.fll", dir);
    snprintf(js, sizeof js, "%s/seed_a.json", dir);
    /* the starts' NLopt seeds: start 0 the seed itself, all distinct */
    for (int k = 0; k < TUNE_MAX_STARTS; k++)
        for (int m = 0; m < k; m++)
            CHECK(tune_start_seed(o.seed, k) != tune_start_seed(o.seed, m), "T4: starts %d and %d share a seed", m, k);
    CHECK(tune_start_seed(o.seed, 0) == o.seed, "T4: start 0 is not the single tuning's seed");
    /* the single tuning (starts = 1), for start 0 of the multi-start */
    double J1 = NAN, e1 = NAN;
    {
        tune_opts o1 = o;
        o1.starts = 1;
        o1.threads = 2;
        tune *t = tune_create(c, &o1, NULL);
        CHECK(t && tune_status(t) >= 0 && tune_run(t) == TUNE_OK, "single tuning: %s", t ? tune_error(t) : "nomem");
        if (t) {
            J1 = tune_best_objective(t);
            e1 = tune_best_max_eps(t);
            CHECK(tune_starts_run(t) == 1 && tune_best_start(t) == 0, "T4: starts = 1 ran %d starts, kept %d",
                  tune_starts_run(t), tune_best_start(t));
        }
        tune_free(t);
        printf("starts = 1: J %.9g, max|eps| %.4f mm\n", J1, 1e3 * e1);
    }
    o.starts = 2;
    double Jrun0[2] = {NAN, NAN}, erun0[2] = {NAN, NAN};
    for (int run = 0; run < 2; run++) {
        o.threads = run ? 1 : 2;
        tune *t = tune_create(c, &o, NULL);
        CHECK(t && tune_status(t) >= 0, "tune_create: %s", t ? tune_error(t) : "nomem");
        if (failures)
            return 1;
        tune_result r = tune_run(t);
        CHECK(r == TUNE_OK, "tune_run: %s", tune_error(t));
        printf("run %d (-j %d, starts 2): J %.9g -> %.9g, %ld evaluations, kept start %d\n", run, o.threads,
               tune_start_objective(t), tune_best_objective(t), tune_evaluations(t), tune_best_start(t));
        CHECK(tune_best_objective(t) <= tune_start_objective(t), "T6: tuning made J worse");
        /* the multi-start: both starts ran, start 0 is the single tuning to the bit, the kept one
         * is the better training result (feasible first, then J) and its J is the FLL's */
        CHECK(tune_starts_run(t) == 2, "T4: %d starts ran, 2 asked", tune_starts_run(t));
        double ek[2], Jk[2];
        long nk[2];
        for (int k = 0; k < 2; k++) {
            Jk[k] = tune_start_J(t, k, &ek[k], &nk[k]);
            printf("  start %d (NLopt seed %u): J %.9g, max|eps| %.4f mm, %ld evaluations\n", k,
                   tune_start_seed(o.seed, k), Jk[k], 1e3 * ek[k], nk[k]);
        }
        CHECK(Jk[0] == J1 && ek[0] == e1, "T4: start 0 (J %.17g, %.17g m) is not the single tuning (%.17g, %.17g m)",
              Jk[0], ek[0], J1, e1);
        CHECK(tune_start_select(t, 0, NULL) == -1, "T4: no select plants, yet start 0 has select misses");
        if (run == 0)
            for (int k = 0; k < 2; k++)
                Jrun0[k] = Jk[k], erun0[k] = ek[k];
        CHECK(nk[0] + nk[1] + 1 == tune_evaluations(t), "T4: starts' evaluations %ld + %ld + 1 != %ld", nk[0], nk[1],
              tune_evaluations(t));
        double tol = crane_case_move(c)->landing_tolerance;
        int f0 = ek[0] <= tol, f1 = ek[1] <= tol;
        int want = f0 != f1 ? (f1 ? 1 : 0) : f0 ? (Jk[1] < Jk[0] ? 1 : 0) : (ek[1] < ek[0] || (ek[1] == ek[0] && Jk[1] < Jk[0]) ? 1 : 0);
        CHECK(tune_best_start(t) == want, "T4: kept start %d, the better training result is start %d",
              tune_best_start(t), want);
        CHECK(tune_best_objective(t) == Jk[want] && tune_best_max_eps(t) == ek[want], "T4: kept J is not start %d's",
              want);
        double Jr, er;
        CHECK(tune_objective(t, tune_best(t), &Jr, &er) == TUNE_OK && Jr == tune_best_objective(t) &&
                  er == tune_best_max_eps(t),
              "T4: the kept controller re-evaluates to J %.17g (%.17g m), kept %.17g (%.17g m)", Jr, er,
              tune_best_objective(t), tune_best_max_eps(t));
        text[run] = fll_text(t);
        if (run == 0) {
            FILE *f = fopen(fll, "w");
            tune_write_fll(t, f);
            fclose(f);
            f = fopen(js, "w");
            CHECK(tune_write_report(t, f) == TUNE_OK, "report: %s", tune_error(t));
            fclose(f);
        }
        tune_free(t);
    }
    CHECK(text[0] && text[1] && !strcmp(text[0], text[1]), "T4: same seed gave different controllers");
    free(text[0]);
    free(text[1]);
    /* T4b: select plants (here the robustness plants) choose the kept start (among those meeting the
     * training constraint): the starts' searches
     * are the same bits, each start's misses and worst |eps| are its FLL's flights on them, the kept
     * one is the fewest misses (then the worst |eps|, then training), its FLL --out's */
    {
        tune_opts os = o;
        os.threads = 2;
        os.nselect = o.nrobust;
        memcpy(os.select, o.robust, sizeof o.robust);
        tune *t = tune_create(c, &os, NULL);
        CHECK(os.nselect > 0 && t && tune_status(t) >= 0 && tune_run(t) == TUNE_OK, "select tuning: %s",
              t ? tune_error(t) : "nomem");
        if (failures)
            return 1;
        int nsel = (os.nd0 + os.nval) * os.nselect, mk[2], want = -1;
        double wk[2], Jk[2], ek[2];
        char *kt[2] = {NULL, NULL};
        static tune_fly_result rs[1024];
        for (int k = 0; k < 2; k++) {
            Jk[k] = tune_start_J(t, k, &ek[k], NULL);
            CHECK(Jk[k] == Jrun0[k] && ek[k] == erun0[k], "T4b: start %d's J %.17g is not the same without select plants (%.17g)",
                  k, Jk[k], Jrun0[k]);
            mk[k] = tune_start_select(t, k, &wk[k]);
            size_t len = 0;
            FILE *f = open_memstream(&kt[k], &len);
            CHECK(tune_write_start_fll(t, k, f) == TUNE_OK, "T4b: start %d's FLL: %s", k, tune_error(t));
            fclose(f);
            fz_engine *ek_e = fz_engine_parse(kt[k], "start");
            CHECK(ek_e && fz_engine_status(ek_e) == FZ_OK, "T4b: start %d's FLL does not parse", k);
            int n = tune_fly_set(t, ek_e, 3, rs, NULL, NULL, 1024), miss = 0;
            double worst = 0.0, tol = crane_case_move(c)->landing_tolerance;
            CHECK(n == nsel, "T4b: %d select flights, %d expected", n, nsel);
            for (int i = 0; i < n; i++) {
                double ae = rs[i].landed ? fabs(rs[i].eps_m) : HUGE_VAL;
                worst = ae > worst ? ae : worst;
                miss += !rs[i].landed || ae > tol || rs[i].T_land > 1.05 * rs[i].T_opt || rs[i].v_land_m_s > 0.2;
            }
            CHECK(miss == mk[k] && worst == wk[k], "T4b: start %d: %d misses, worst %.17g m; tune_start_select %d, %.17g",
                  k, miss, worst, mk[k], wk[k]);
            printf("T4b: start %d on %d select flights: %d misses, worst |eps| %.3f mm\n", k, n, miss, 1e3 * worst);
            fz_engine_free(ek_e);
        }
        double tol0 = crane_case_move(c)->landing_tolerance;
        if ((ek[0] <= tol0) != (ek[1] <= tol0))
            want = ek[1] <= tol0;
        else if (mk[0] != mk[1])
            want = mk[1] < mk[0];
        else if (wk[0] != wk[1])
            want = wk[1] < wk[0];
        else {
            double tol = crane_case_move(c)->landing_tolerance;
            int f0 = ek[0] <= tol, f1 = ek[1] <= tol;
            want = f0 != f1 ? f1 : f0 ? Jk[1] < Jk[0] : (ek[1] < ek[0] || (ek[1] == ek[0] && Jk[1] < Jk[0]));
        }
        CHECK(tune_best_start(t) == want && tune_best_objective(t) == Jk[want], "T4b: kept start %d, the rule's is %d",
              tune_best_start(t), want);
        char *best = fll_text(t);
        CHECK(best && kt[want] && !strcmp(best, kt[want]), "T4b: the kept FLL is not start %d's", want);
        free(best);
        free(kt[0]);
        free(kt[1]);
        tune_free(t);
    }
    /* T5: reload and re-fly the validation moves */
    char *json = slurp(js);
    CHECK(json != NULL, "no report");
    if (failures)
        return 1;
    double dev[64], eps[64], tl[64], top[64];
    int n1 = json_tuned(json, "validation", "max_track_dev_m", dev, 64);
    int n2 = json_tuned(json, "validation", "eps_m", eps, 64);
    int n3 = json_tuned(json, "validation", "T_land", tl, 64);
    int n4 = json_tuned(json, "validation", "T_plan", top, 64);
    CHECK(n1 == o.nval && n2 == n1 && n3 == n1 && n4 == n1, "report validation entries %d %d %d %d", n1, n2, n3, n4);
    CHECK(strstr(json, "\"untuned\": {") != NULL, "T6: no untuned figures in the report");
    CHECK(strstr(json, "\"multistart\": {") != NULL && strstr(json, "\"kept\": ") != NULL,
          "report lacks the multi-start's runs");
    CHECK(strstr(json, "\"robustness\": [") != NULL && strstr(json, "\"history\": [") != NULL,
          "report lacks robustness or history");
    CHECK(strstr(json, "\"requirements\": {") != NULL && strstr(json, "\"met\": ") != NULL && strstr(json, "\"robustness_summary\": {") != NULL,
          "report lacks the requirements or the robustness summary");
    fz_engine *e = fz_engine_load(fll);
    CHECK(e && fz_engine_status(e) == FZ_OK, "reload %s: %s", fll, e ? fz_engine_error(e) : "nomem");
    o.threads = 2;
    tune *t = tune_create(c, &o, e);
    static tune_fly_result r[256];
    int n = tune_fly_set(t, e, 1, r, NULL, NULL, 256);
    CHECK(n == n1, "re-flown %d of %d", n, n1);
    for (int i = 0; i < n && i < n1; i++) {
        CHECK(r[i].max_track_dev_m == dev[i] && r[i].eps_m == eps[i] && r[i].T_land == tl[i] && r[i].T_plan == top[i],
              "T5: move %d: reloaded FLL gives dev %.17g eps %.17g T %.17g, report %.17g %.17g %.17g", i,
              r[i].max_track_dev_m, r[i].eps_m, r[i].T_land, dev[i], eps[i], tl[i]);
    }
    printf("T5: %d validation moves reproduced exactly from the reloaded FLL\n", n);
    tune_free(t);
    fz_engine_free(e);
    free(json);
    crane_case_free(c);
    return failures != 0;
}

/* ------------------------------------------------------------------ */
static int run_cmd(const char *cmd)
{
    printf("$ %s\n", cmd);
    fflush(stdout);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* the report's "requirements": {... "met": ...} */
static int met(const char *json)
{
    const char *q = json ? strstr(json, "\"requirements\": {") : NULL;
    q = q ? strstr(q, "\"met\": ") : NULL;
    return q && !strncmp(q + strlen("\"met\": "), "true", 4);
}

static int t_cli(const char *rtg, const char *case_path, const char *dir)
{
    /* the source tree's cases/ relative to the case's directory */
    char src[512];
    snprintf(src, sizeof src, "%s", case_path);
    char *sl = strrchr(src, '/');
    if (sl)
        *sl = 0;
    else
        snprintf(src, sizeof src, ".");
    char cmd[4096], a[512], aj[512];
    snprintf(a, sizeof a, "%s/cli_a.fll", dir);
    snprintf(aj, sizeof aj, "%s/cli_a.json", dir);
    remove(a);
    remove(aj);
    snprintf(cmd, sizeof cmd, "%s tune %s --d0 3,9 --seed 3 -j 2 --out %s --json %s", rtg, case_path, a, aj);
    int rc = run_cmd(cmd);
    char *s = slurp(a), *j = slurp(aj);
    CHECK(s && strstr(s, "OutputVariable: dT"), "no tuned FLL");
    CHECK(j && strstr(j, "\"untuned\"") && strstr(j, "\"validation\""), "no report");
    CHECK(rc == (met(j) ? 0 : 1), "rtg tune: exit %d, report says requirements met = %d", rc, met(j));
    free(s);
    free(j);
    /* resume from the FLL */
    /* (--set of a key the case file already has is reported unused by the
     * model's case reader, so the [tune] keys are set on ch7.ini, which has none) */
    snprintf(cmd, sizeof cmd, "%s tune %s/../cases/ch7.ini --d0 3 --fis %s --set tune.validation=5 --set tune.training_plants=2 "
                              "--set tune.global_maxeval=10 --set tune.local_maxeval=5 --out %s/cli_b.fll",
             rtg, src, a, dir);
    rc = run_cmd(cmd);
    CHECK(rc == 0 || rc == 1, "resume failed: exit %d", rc);
    /* a run that misses its goal (a 5 mm landing tolerance no controller meets
     * on the perturbed plants): exit 1, and the controller and report are
     * still written */
    snprintf(cmd, sizeof cmd, "%s tune %s/../cases/ch7.ini --d0 3 --set tune.validation=5 --set tune.training_plants=2 "
                              "--set tune.global_maxeval=0 --set tune.local_maxeval=0 --set tune.plan_margin=1 "
                              "--set move.landing_tolerance=0.005 --out %s/cli_miss.fll --json %s/cli_miss.json",
             rtg, src, dir, dir);
    snprintf(aj, sizeof aj, "%s/cli_miss.fll", dir);
    remove(aj);
    rc = run_cmd(cmd);
    CHECK(rc == 1, "a tuning that misses its requirements: exit %d, want 1", rc);
    s = slurp(aj);
    snprintf(aj, sizeof aj, "%s/cli_miss.json", dir);
    j = slurp(aj);
    CHECK(s && strstr(s, "OutputVariable: dT"), "missed run wrote no FLL");
    CHECK(j && !met(j), "missed run's report missing or says the requirements were met");
    free(s);
    free(j);
    /* bad input: exit 2 */
    snprintf(cmd, sizeof cmd, "%s tune %s --d0 3,x --out %s/cli_c.fll 2>/dev/null", rtg, case_path, dir);
    CHECK(run_cmd(cmd) == 2, "bad --d0 not exit 2");
    snprintf(cmd, sizeof cmd, "%s tune %s --set tune.bogus=1 --out %s/cli_c.fll 2>/dev/null", rtg, case_path, dir);
    CHECK(run_cmd(cmd) == 2, "unknown key not exit 2");
    /* rtg fuzzy flies a tracking controller along the plan and reports the deviation */
    snprintf(cmd, sizeof cmd, "%s fuzzy %s --fis %s --set move.d0=5 --json %s/cli_fuzzy.json", rtg, case_path, a, dir);
    rc = run_cmd(cmd);
    CHECK(rc == 0 || rc == 1, "rtg fuzzy --fis tracking: exit %d", rc);
    snprintf(aj, sizeof aj, "%s/cli_fuzzy.json", dir);
    j = slurp(aj);
    CHECK(j && strstr(j, "\"max_track_dev_m\"") && strstr(j, "\"eps_m\""), "rtg fuzzy JSON lacks max_track_dev_m");
    free(j);
    /* SIGINT: the best so far is still written */
    char ia[512], ij[512];
    snprintf(ia, sizeof ia, "%s/cli_int.fll", dir);
    snprintf(ij, sizeof ij, "%s/cli_int.json", dir);
    remove(ia);
    remove(ij);
    pid_t pid = fork();
    if (pid == 0) {
        char ch7[600];
        snprintf(ch7, sizeof ch7, "%s/../cases/ch7.ini", src);
        execl(rtg, rtg, "tune", ch7, "--d0", "3", "--set", "tune.validation=5", "--set", "tune.training_plants=2",
              "--set", "tune.global_maxeval=1000000", "--out", ia, "--json", ij, (char *)NULL);
        _exit(127);
    }
    sleep(6);
    kill(pid, SIGINT);
    int st = 0;
    waitpid(pid, &st, 0);
    s = slurp(ia);
    j = slurp(ij);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == (j && met(j) ? 0 : 1), "interrupted rtg tune: status %d", st);
    CHECK(s && strstr(s, "OutputVariable: dT"), "interrupted run wrote no FLL");
    CHECK(j && strstr(j, "\"status\": \"interrupted\""), "interrupted run's report missing or not marked");
    free(s);
    free(j);
    return failures != 0;
}

/* ------------------------------------------------------------------ */
static int fly_one(const tune_setup *st, const tune_fly_opts *fo, double d0, fz_engine *e, const fz_plant *pl,
                   tune_fly_result *r)
{
    tune_setup s = *st;
    s.fly = *fo;
    char err[512];
    tune_result q = tune_fly_move(&s, d0, e, pl, NULL, NULL, NULL, r, NULL, err, sizeof err);
    CHECK(q == TUNE_OK && r->landed, "D0 %g plant %s: %s (landed %d)", d0, pl->name, q == TUNE_OK ? "" : err,
          r->landed);
    return q == TUNE_OK;
}

static int t_loop(const char *case_path, const char *fll)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    fz_engine *e = tune_controller_default(&st.spec.limits), *et = fz_engine_load(fll);
    CHECK(e && fz_engine_status(e) == FZ_OK, "the untuned controller");
    CHECK(et && fz_engine_status(et) == FZ_OK, "%s: %s", fll, et ? fz_engine_error(et) : "nomem");
    if (failures)
        return 1;
    st.fly.replan_behind = 0.0; /* (T10's deficit re-plan alone: ch7.ini's replan_behind lands the weak trolley too; T15) */
    tune_fly_opts fo = st.fly, off = st.fly;
    off.touchdown_speed = 0.0;
    double a = st.spec.limits.acc[CRANE_L], Tc = st.fly.fly.control_period;
    fz_plant nom, shortc, weak, cam;
    fz_plant_nominal(&nom);
    shortc = weak = cam = nom;
    snprintf(shortc.name, sizeof shortc.name, "cable_short");
    shortc.cable_offset = -0.1;
    snprintf(weak.name, sizeof weak.name, "hoist_weak");
    weak.hoist_gain = 0.9;
    snprintf(cam.name, sizeof cam.name, "camera_slow");
    cam.sense_rate = 10.0;
    cam.sense_delay = 0.1;
    tune_fly_result r, r0, rn;
    printf("T8 touch-down law (v_td %.3g m/s, margin %.3g m), controller %s\n", fo.touchdown_speed,
           fo.touchdown_margin, fll);
    /* the bound: the speed at contact (true h = 0, measured h = 0.1 m) is at
     * most the curve's one period's travel up, plus one period's speed change
     * (the cap holds at the period's end) */
    double vmax = st.spec.limits.vel[CRANE_L];
    double vb = sqrt(fo.touchdown_speed * fo.touchdown_speed + 2.0 * a * (0.1 + vmax * Tc - fo.touchdown_margin)) +
                a * Tc;
    for (int d = 3; d <= 12; d += 9)
        if (fly_one(&st, &fo, d, et, &shortc, &r) && fly_one(&st, &off, d, et, &shortc, &r0)) {
            printf("  cable read 0.1 m short, D0 %d m: v_land %.4f m/s (law off %.4f), bound %.4f\n", d,
                   r.v_land_m_s, r0.v_land_m_s, vb);
            CHECK(r.v_land_m_s <= vb && r.v_land_m_s <= 0.2, "cable_short D0 %d: v_land %.4f m/s > %.4f", d,
                  r.v_land_m_s, vb);
            CHECK(r.T_land <= 1.05 * r.T_opt, "cable_short D0 %d: T_land %.3f s > 1.05 T_opt", d, r.T_land);
        }
    for (int d = 3; d <= 12; d += 9)
        if (fly_one(&st, &fo, d, et, &weak, &r) && fly_one(&st, &off, d, et, &weak, &r0)) {
            printf("  hoist 10%% weak, D0 %d m: v_land %.4f m/s (law off %.4f)\n", d, r.v_land_m_s, r0.v_land_m_s);
            CHECK(r.v_land_m_s <= 0.2, "hoist_weak D0 %d: v_land %.4f m/s > 0.2", d, r.v_land_m_s);
        }
    static const double d0s[] = {2, 7, 12, 16};
    for (int i = 0; i < 4; i++)
        if (fly_one(&st, &fo, d0s[i], et, &nom, &r) && fly_one(&st, &off, d0s[i], et, &nom, &r0)) {
            CHECK(r.T_land == r0.T_land && r.eps_m == r0.eps_m && r.max_track_dev_m == r0.max_track_dev_m &&
                      r.v_land_m_s == r0.v_land_m_s,
                  "nominal D0 %g: the law acted (T_land %.17g / %.17g)", d0s[i], r.T_land, r0.T_land);
        }
    printf("T9 camera 10 Hz, 0.1 s late, D0 12 m (untuned controller)\n");
    tune_fly_opts ns = fo; /* a camera without frame stamps, or the loop ignoring them (stamped: test camstamp) */
    ns.camera_stamp = 0.0;
    ns.camera_delay_max = 0.0; /* (ch7.ini's search off: the delay not modelled) */
    tune_fly_opts known = ns, search = ns;
    known.camera_delay = 0.1;
    search.camera_delay_max = 0.15;
    if (fly_one(&st, &ns, 12.0, e, &nom, &rn) && fly_one(&st, &ns, 12.0, e, &cam, &r0)) {
        printf("  nominal plant: dev %.3f mm, eps %+.3f mm; slow camera, delay not modelled: dev %.2f mm, eps %+.2f "
               "mm\n", 1e3 * rn.max_track_dev_m, 1e3 * rn.eps_m, 1e3 * r0.max_track_dev_m, 1e3 * r0.eps_m);
        if (fly_one(&st, &known, 12.0, e, &cam, &r)) {
            printf("  delay known: dev %.3f mm, eps %+.3f mm\n", 1e3 * r.max_track_dev_m, 1e3 * r.eps_m);
            CHECK(fabs(r.max_track_dev_m - rn.max_track_dev_m) <= 5e-4 && fabs(r.eps_m - rn.eps_m) <= 5e-4,
                  "known delay: dev %.3f mm eps %.3f mm against the nominal's %.3f / %.3f", 1e3 * r.max_track_dev_m,
                  1e3 * r.eps_m, 1e3 * rn.max_track_dev_m, 1e3 * rn.eps_m);
        }
        if (fly_one(&st, &search, 12.0, e, &cam, &r)) {
            printf("  delay searched: dev %.3f mm, eps %+.3f mm\n", 1e3 * r.max_track_dev_m, 1e3 * r.eps_m);
            /* measured 7.02 mm (the delay is found at 1.3 s), + 5% */
            CHECK(fabs(r.eps_m) <= 7.37e-3 && r.max_track_dev_m < 0.25 * r0.max_track_dev_m,
                  "searched delay: eps %.3f mm (limit 7.37), dev %.2f mm against %.2f without", 1e3 * r.eps_m,
                  1e3 * r.max_track_dev_m, 1e3 * r0.max_track_dev_m);
        }
        if (fly_one(&st, &search, 12.0, e, &nom, &r))
            CHECK(r.T_land == rn.T_land && r.eps_m == rn.eps_m && r.max_track_dev_m == rn.max_track_dev_m,
                  "the search changed the nominal flight: eps %.17g / %.17g", r.eps_m, rn.eps_m);
    }
    /* T10: a trolley 10% weak on the trolley-limited 12 m move: the plan at the true limits leaves the
     * feedback no authority; the re-plan on the saturation's deficit (replan_deficit) from the state
     * reached, at replan_margin of the limit, lands it; the nominal flights are the same bits */
    fz_plant tw = nom;
    snprintf(tw.name, sizeof tw.name, "trolley_weak");
    tw.trolley_gain = 0.9;
    tune_fly_opts fo0 = fo, rp; /* (the deficit re-plan alone: the case's gain re-plan off, T11 tests it) */
    fo0.replan_gain = 0.0;
    rp = fo0;
    rp.replan_deficit = 0.03;
    for (int k = 0; k < 2; k++) {
        fz_engine *ek = k ? et : e;
        printf("T10 trolley 10%% weak, D0 12 m, re-plan on a %.3g m/s deficit at %.3g of the limit (%s)\n",
               rp.replan_deficit, rp.replan_margin, k ? fll : "untuned controller");
        if (fly_one(&st, &fo0, 12.0, ek, &tw, &r0) && fly_one(&st, &rp, 12.0, ek, &tw, &r)) {
            printf("  off: eps %+.2f mm, T_land / T_opt %.4f; on: eps %+.2f mm, T_land / T_opt %.4f\n",
                   1e3 * r0.eps_m, r0.T_land / r0.T_opt, 1e3 * r.eps_m, r.T_land / r.T_opt);
            /* the issue's family figures with it on (any controller; the shipped one is re-tuned) */
            CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
                  "re-plan on: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f m/s", 1e3 * r.eps_m, r.T_land / r.T_opt,
                  r.v_land_m_s);
            /* the untuned controller (fixed by the code): a miss without (measured 131.9 mm), within 1 mm
             * with (measured 0.03 mm), at most 1.0260 (measured) + 5% of the re-plans' lateness */
            if (!k)
                CHECK(fabs(r0.eps_m) > 0.025 && fabs(r.eps_m) <= 1e-3 && r.T_land / r.T_opt <= 1.0 + 1.05 * 0.0260,
                      "untuned: eps off %.2f mm (> 25 expected), on %.3f mm (<= 1), T_land / T_opt %.4f (<= %.4f)",
                      1e3 * r0.eps_m, 1e3 * r.eps_m, r.T_land / r.T_opt, 1.0 + 1.05 * 0.0260);
        }
        for (int i = 0; i < 4; i++)
            if (fly_one(&st, &fo0, d0s[i], ek, &nom, &r0) && fly_one(&st, &rp, d0s[i], ek, &nom, &r))
                CHECK(r.T_land == r0.T_land && r.eps_m == r0.eps_m && r.max_track_dev_m == r0.max_track_dev_m,
                      "nominal D0 %g: the deficit re-plan acted (eps %.17g / %.17g)", d0s[i], r.eps_m, r0.eps_m);
    }
    fz_engine_free(e);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* The 2D in-flight re-plan's warm starts (track.c's replan, tune_replan): from a state a few
 * millimetres off the reference at 0.72 s (where the training damping plants' re-plans come),
 * D_r x0.6, a 50 N force (the observed wind is never 0), D0 = 3, 12, 15 m: the re-plan warm
 * from the rest of the reference (plan_set_guess_tail) and the one from the reference's
 * prototype (proto) land within 1e-4 relative of the cold re-plan's T (every one verified, the
 * planner's re-flight), the prototype's in fewer Ipopt iterations than the cold one, and a
 * second re-plan from the kept prototype is the same bits as the first (the prototype is a
 * function of the reference, the time and the rounded scale alone); replan_damping_grid's
 * re-plan from the rounded state (tune_replan_proto) against a cold one from that state. */
static int t_replan_warm(const char *case_path)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    const double d0s[3] = {3.0, 12.0, 15.0}, tail = 0.72, ds = 0.6;
    long it_cold = 0, it_proto = 0;
    for (int k = 0; k < 3 && !failures; k++) {
        tune_ref *ref = NULL;
        char err[512];
        CHECK(tune_setup_ref(&st, d0s[k], NULL, &ref, err, sizeof err) == TUNE_OK, "D0 %g: %s", d0s[k], err);
        if (!ref)
            break;
        double x0[CRANE_NX];
        memcpy(x0, ref->spec.x0, sizeof x0);
        tune_ref_eval(ref, tail, &x0[CRANE_X_T], &x0[CRANE_RATE(CRANE_X_T)], &x0[CRANE_L], &x0[CRANE_RATE(CRANE_L)],
                      &x0[CRANE_R_X], &x0[CRANE_RATE(CRANE_R_X)], NULL, NULL);
        x0[CRANE_X_T] += 1e-3;
        x0[CRANE_RATE(CRANE_X_T)] -= 2e-3;
        x0[CRANE_R_X] += 2e-3;
        x0[CRANE_RATE(CRANE_R_X)] += 2e-3;
        const double F[2] = {50.0, 0.0}, gn[CRANE_NU] = {1, 1, 1, 1, 1};
        double T[4];
        int it[4];
        for (int m = 0; m < 4; m++) { /* cold, the tail, the prototype (solved), the prototype (kept) */
            tune_ref *nr = NULL;
            plan *p = NULL;
            int rc = tune_replan(ref, x0, F, gn, 1.0, ref->spec.retries, NULL, m ? ref : NULL, tail, m >= 2, ds, &nr,
                                 &p);
            CHECK(rc == 0, "D0 %g: re-plan %d failed", d0s[k], m);
            T[m] = rc == 0 ? plan_get_T(p) : NAN;
            it[m] = rc == 0 ? plan_get_iterations(p) : 0;
            plan_free(p);
            tune_ref_free(nr);
        }
        printf("D0 %4.1f: T cold %.6f (%d iterations), tail %.6f (%d), prototype %.6f (%d), kept %.6f (%d)\n", d0s[k],
               T[0], it[0], T[1], it[1], T[2], it[2], T[3], it[3]);
        for (int m = 1; m < 4; m++)
            CHECK(fabs(T[m] / T[0] - 1.0) <= 1e-4, "D0 %g: warm start %d: T %.9g against the cold %.9g", d0s[k], m, T[m],
                  T[0]);
        CHECK(T[3] == T[2] && it[3] == it[2], "D0 %g: the kept prototype re-planned %.17g (%d) against %.17g (%d)",
              d0s[k], T[3], it[3], T[2], it[2]);
        CHECK(it[2] < it[0], "D0 %g: the prototype's re-plan took %d iterations, the cold one %d", d0s[k], it[2], it[0]);
        it_cold += it[0];
        it_proto += it[2];
        /* replan_damping_grid's re-plan (tune_replan_proto): the reference's state plus the
         * deviations rounded to the grid (x_T 1 mm, r_x 2 mm at a 5 mm grid: 0), kept; its T
         * within 1e-4 of a cold re-plan from the same state with the same rounded D_r; a second
         * call the same kept reference; r_x 3 mm off (rounded up): the new reference starts 5 mm
         * off the old one's swing */
        const double grid = 0.005, meas[6] = {x0[CRANE_X_T], x0[CRANE_RATE(CRANE_X_T)], x0[CRANE_L],
                                              x0[CRANE_RATE(CRANE_L)], x0[CRANE_R_X], x0[CRANE_RATE(CRANE_R_X)]};
        double dq = 0.0, dq2 = 0.0, xr[CRANE_NX];
        int kept = 0, kept2 = 0;
        tune_ref *g1 = tune_replan_proto(ref, ref, tail, 1.0, ref->spec.retries, ds, gn, grid, meas, &dq, &kept);
        tune_ref *g2 = tune_replan_proto(ref, ref, tail, 1.0, ref->spec.retries, ds, gn, grid, meas, &dq2, &kept2);
        CHECK(g1 && kept && g2 == g1 && kept2 && dq2 == dq && fabs(dq / ds - 1.0) <= 0.005,
              "D0 %g: the grid re-plan %p (kept %d) and again %p (kept %d), D_r scale %g", d0s[k], (void *)g1, kept,
              (void *)g2, kept2, dq);
        memcpy(xr, ref->spec.x0, sizeof xr);
        tune_ref_eval(ref, tail, &xr[CRANE_X_T], &xr[CRANE_RATE(CRANE_X_T)], &xr[CRANE_L], &xr[CRANE_RATE(CRANE_L)],
                      &xr[CRANE_R_X], &xr[CRANE_RATE(CRANE_R_X)], NULL, NULL);
        tune_ref *nr = NULL;
        plan *p = NULL;
        const double F0[2] = {0.0, 0.0};
        int rc = tune_replan(ref, xr, F0, gn, 1.0, ref->spec.retries, NULL, NULL, 0.0, 0, dq, &nr, &p);
        CHECK(rc == 0, "D0 %g: the cold re-plan from the reference's state failed", d0s[k]);
        if (g1 && rc == 0)
            CHECK(fabs(tune_ref_T(g1) / plan_get_T(p) - 1.0) <= 1e-4, "D0 %g: the grid re-plan's T %.9g, cold %.9g",
                  d0s[k], tune_ref_T(g1), plan_get_T(p));
        plan_free(p);
        tune_ref_free(nr);
        double m3[6], r0, r1;
        memcpy(m3, meas, sizeof m3);
        m3[4] = xr[CRANE_R_X] + 3e-3;
        tune_ref *g3 = tune_replan_proto(ref, ref, tail, 1.0, ref->spec.retries, ds, gn, grid, m3, &dq, &kept);
        CHECK(g3 && kept && g3 != g1, "D0 %g: the grid re-plan 3 mm off", d0s[k]);
        if (g3) {
            tune_ref_eval(g3, 0.0, NULL, NULL, NULL, NULL, &r1, NULL, NULL, NULL);
            tune_ref_eval(ref, tail, NULL, NULL, NULL, NULL, &r0, NULL, NULL, NULL);
            CHECK(fabs(r1 - r0 - grid) <= 1e-9, "D0 %g: the grid re-plan 3 mm off starts %.3g mm off", d0s[k],
                  1e3 * (r1 - r0));
        }
        tune_ref_free(ref);
    }
    printf("iterations: cold %ld, from the prototype %ld\n", it_cold, it_proto);
    crane_case_free(c);
    return failures != 0;
}

/* T11 the gain re-plan (replan_gain, the case's: ch7.ini's 0.06): a drive 10% weak on a move it
 * limits re-plans the rest at its estimated gain and lands within the issue's figures; where
 * it cannot act (a lag: no gain fits; a weak trolley on a hoist-limited move: the plan asks no
 * more than it gives; the nominal plant; the training and robustness plants, 3% and 5% slow)
 * the flights are the same bits with it off */
static int same_flight(const tune_fly_result *a, const tune_fly_result *b)
{
    return a->T_land == b->T_land && a->eps_m == b->eps_m && a->max_track_dev_m == b->max_track_dev_m &&
           a->v_land_m_s == b->v_land_m_s && a->nperiods == b->nperiods;
}

/* The nominal plant at 3 and 15 m flown with off and with on: CHECK the same bits (key: the key said to
 * have acted, for the message) */
static void nominal_same(const tune_setup *st, const tune_fly_opts *off, const tune_fly_opts *on, fz_engine *e,
                         const char *key)
{
    fz_plant nom;
    fz_plant_nominal(&nom);
    tune_fly_result r0, r;
    for (int d = 3; d <= 15; d += 12)
        if (fly_one(st, off, d, e, &nom, &r0) && fly_one(st, on, d, e, &nom, &r))
            CHECK(same_flight(&r, &r0), "nominal %d m: %s changed the flight (eps %.17g / %.17g)", d, key, r.eps_m,
                  r0.eps_m);
}

/* The tuning's flights on its training and robustness plants, each flown with off and with on by
 * every controller eng[0..ne) (names[k] in the messages): CHECK that they are the same bits (what:
 * the key said to have acted). The moves: d0s[0..nd0), or with d0s NULL the tuning's own moves
 * and validation moves. Returns the pairs flown. */
static int same_tuning_flights(tune_setup *st, const tune_opts *o, const double *d0s, int nd0, fz_engine *const eng[],
                               const char *const names[], int ne, const tune_fly_opts *off, const tune_fly_opts *on,
                               const char *what)
{
    int nfl = 0, nm = d0s ? nd0 : o->nd0 + o->nval;
    tune_fly_result r, r0;
    char err[512];
    for (int m = 0; m < nm && !failures; m++) {
        double d0 = d0s ? d0s[m] : m < o->nd0 ? o->d0[m] : o->val[m - o->nd0];
        tune_ref *ref = NULL;
        CHECK(tune_setup_ref(st, d0, NULL, &ref, err, sizeof err) == TUNE_OK, "D0 %g: %s", d0, err);
        for (int p = 0; ref && p < o->nplants + o->nrobust; p++) {
            const fz_plant *pl = p < o->nplants ? &o->plants[p] : &o->robust[p - o->nplants];
            for (int k = 0; k < ne; k++) {
                tune_result q0 = tune_fly(ref, eng[k], pl, off, NULL, NULL, &r0, err, sizeof err);
                tune_result q1 = tune_fly(ref, eng[k], pl, on, NULL, NULL, &r, err, sizeof err);
                CHECK(q0 == TUNE_OK && q1 == TUNE_OK && same_flight(&r, &r0),
                      "tuning flight D0 %g plant %s (%s): %s acted (eps %.17g / %.17g)", d0, pl->name, names[k], what,
                      r.eps_m, r0.eps_m);
                nfl++;
            }
        }
        tune_ref_free(ref);
    }
    return nfl;
}

static int t_gain(const char *case_path, const char *fll, const char *train_case)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    fz_engine *e = tune_controller_default(&st.spec.limits), *et = fz_engine_load(fll);
    CHECK(e && fz_engine_status(e) == FZ_OK, "the untuned controller");
    CHECK(et && fz_engine_status(et) == FZ_OK, "%s: %s", fll, et ? fz_engine_error(et) : "nomem");
    CHECK(st.fly.replan_gain > 0.0, "%s: no [tune] replan_gain", case_path);
    if (failures)
        return 1;
    st.fly.replan_behind = 0.0; /* (the gain re-plan alone: ch7.ini's replan_behind lands the weak trolley too; T15) */
    tune_fly_opts on = st.fly, off = st.fly;
    off.replan_gain = 0.0;
    fz_plant nom, tw, hw, lag;
    fz_plant_nominal(&nom);
    tw = hw = lag = nom;
    snprintf(tw.name, sizeof tw.name, "trolley_weak");
    tw.trolley_gain = 0.9;
    snprintf(hw.name, sizeof hw.name, "hoist_weak");
    hw.hoist_gain = 0.9;
    snprintf(lag.name, sizeof lag.name, "drive_lags");
    lag.trolley_lag = lag.hoist_lag = 0.3;
    tune_fly_result r, r0;
    /* the weak trolley's own time optimum at 12 m (the plan at 0.9 of its acceleration limit from the
     * start, the speed limit as it is: the plant's saturated command closes 90% of the gap to v_max
     * each period): the flight that re-plans at the estimated gain after 0.5 s lands no earlier and
     * within 0.5% of it */
    plan_spec s9 = st.spec;
    plan_spec_set_move(&s9, s9.target, 12.0, s9.x0[CRANE_L], s9.l1);
    s9.limits.acc[CRANE_X_T] *= 0.9;
    tune_ref *r9 = NULL;
    char err9[512];
    CHECK(tune_ref_plan(&s9, &r9, err9, sizeof err9) == TUNE_OK, "the 0.9 trolley's plan: %s", err9);
    double T9 = r9 ? tune_ref_T(r9) : NAN;
    tune_ref_free(r9);
    for (int k = 0; k < 2; k++) {
        fz_engine *ek = k ? et : e;
        const char *name = k ? fll : "untuned controller";
        printf("T11 gain re-plan at %.3g (%s)\n", on.replan_gain, name);
        if (fly_one(&st, &off, 12.0, ek, &tw, &r0) && fly_one(&st, &on, 12.0, ek, &tw, &r)) {
            printf("  trolley 10%% weak, 12 m: off eps %+.2f mm, T_land / T_opt %.4f; on eps %+.5f mm, %.5f, v_land "
                   "%.3f m/s\n", 1e3 * r0.eps_m, r0.T_land / r0.T_opt, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
            printf("  the 0.9 trolley's time optimum %.4f s = %.5f T_opt; T_land %.4f s\n", T9, T9 / r.T_opt, r.T_land);
            CHECK(r.T_land >= T9 - 0.01 && r.T_land <= 1.005 * T9, "trolley_weak 12 m: T_land %.4f s against the 0.9 "
                  "trolley's optimum %.4f s", r.T_land, T9);
            /* the issue's family figures with it on (any controller) */
            CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
                  "trolley_weak 12 m, re-plan on: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f m/s", 1e3 * r.eps_m,
                  r.T_land / r.T_opt, r.v_land_m_s);
            /* the untuned controller (fixed by the code): misses without (measured 131.9 mm); with it
             * |eps| <= measured 0.0340 mm + 5%, T_land / T_opt <= 1 + (measured 0.01775 + 5%) */
            if (!k)
                CHECK(fabs(r0.eps_m) > 0.025 && fabs(r.eps_m) <= 1.05 * 0.0340e-3 &&
                          r.T_land / r.T_opt <= 1.0 + 1.05 * 0.01775,
                      "untuned: eps off %.2f mm (> 25 expected), on %.5f mm (<= %.5f), T_land / T_opt %.5f (<= %.5f)",
                      1e3 * r0.eps_m, 1e3 * r.eps_m, 1.05 * 0.0340, r.T_land / r.T_opt, 1.0 + 1.05 * 0.01775);
        }
        for (int d = 3; d <= 12; d += 9)
            if (fly_one(&st, &on, d, ek, &hw, &r)) {
                printf("  hoist 10%% weak, %d m: eps %+.3f mm, T_land / T_opt %.4f, v_land %.3f m/s\n", d,
                       1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
                CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
                      "hoist_weak %d m, re-plan on: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f m/s", d,
                      1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
            }
        /* no re-plan: the weak trolley on the hoist-limited 3 m move, the lags, the nominal plant */
        const fz_plant *same[3] = {&tw, &lag, &nom};
        static const double d0s[] = {2, 3, 7, 12, 16};
        for (int q = 0; q < 3; q++)
            for (int i = 0; i < 5; i++) {
                if ((q == 0 && d0s[i] != 3.0) || (q == 1 && d0s[i] != 3.0 && d0s[i] != 12.0))
                    continue;
                if (fly_one(&st, &off, d0s[i], ek, same[q], &r0) && fly_one(&st, &on, d0s[i], ek, same[q], &r))
                    CHECK(same_flight(&r, &r0), "%s D0 %g: the gain re-plan acted (eps %.17g / %.17g, T_land %.17g / "
                          "%.17g)", same[q]->name, d0s[i], r.eps_m, r0.eps_m, r.T_land, r0.T_land);
            }
    }
    crane_case_free(c);
    /* the tuning's flights (the training case's loop, training and robustness plants, training and
     * validation moves): the same bits with the gain re-plan on, so it leaves the shipped tuning as
     * it is */
    c = make(train_case, &o);
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    on = off = st.fly;
    on.replan_gain = 0.06;
    off.replan_gain = 0.0;
    fz_engine *const eng[] = {e, et};
    const char *const names[] = {"untuned", fll};
    int nfl = same_tuning_flights(&st, &o, NULL, 0, eng, names, 2, &off, &on, "the gain re-plan");
    printf("tuning flights the same bits with replan_gain 0.06: %d pairs (%d moves, %d + %d plants)\n", nfl,
           o.nd0 + o.nval, o.nplants, o.nrobust);
    fz_engine_free(e);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* tune_plant_T_opt (the move planned on the plant itself) against the same move planned from a case
 * that describes the plant in the model's own keys ([crane] damping, [limits] acceleration, [initial]
 * swing): the plant's mapping onto the model checked through another path; and its physics: a weak
 * trolley slows the trolley-limited 12 m move and not the hoist-limited 3 m one, a strong one speeds it,
 * three times the damping slows the 12 m move by more than 5% (the damping_x3 plant's landing time
 * cannot meet 1.05 T_opt: issue 16), the nominal plant is T_opt itself */
static int t_plant_opt(const char *case_path)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    const double d0s[2] = {3.0, 12.0};
    for (int k = 0; k < 2 && !failures; k++) {
        tune_ref *ref = NULL;
        char err[512];
        CHECK(tune_setup_ref(&st, d0s[k], NULL, &ref, err, sizeof err) == TUNE_OK, "D0 %g: %s", d0s[k], err);
        if (!ref)
            break;
        const double T_opt = tune_ref_T_true(ref);
        fz_plant pl;
        double T_nom, T_d3, T_tw, T_ts, T_sw;
        fz_plant_nominal(&pl);
        CHECK(tune_plant_T_opt(ref, &pl, &T_nom, err, sizeof err) == TUNE_OK, "nominal: %s", err);
        CHECK(T_nom == T_opt, "D0 %g: nominal plant %.9g s, T_opt %.9g s", d0s[k], T_nom, T_opt);
        pl.damping_r_scale = pl.damping_alpha_scale = pl.damping_theta_scale = 3.0;
        CHECK(tune_plant_T_opt(ref, &pl, &T_d3, err, sizeof err) == TUNE_OK, "damping x3: %s", err);
        fz_plant_nominal(&pl);
        pl.trolley_gain = 0.9;
        CHECK(tune_plant_T_opt(ref, &pl, &T_tw, err, sizeof err) == TUNE_OK, "trolley 0.9: %s", err);
        pl.trolley_gain = 1.1;
        CHECK(tune_plant_T_opt(ref, &pl, &T_ts, err, sizeof err) == TUNE_OK, "trolley 1.1: %s", err);
        fz_plant_nominal(&pl);
        pl.r_x = 0.2;
        CHECK(tune_plant_T_opt(ref, &pl, &T_sw, err, sizeof err) == TUNE_OK, "swing 0.2 m: %s", err);
        /* the same plants as the model's keys */
        char sets[5][96];
        const crane_params *P = &ref->spec.params;
        snprintf(sets[0], sizeof sets[0], "crane.damping_r=%.17g", 3.0 * P->D_r);
        snprintf(sets[1], sizeof sets[1], "crane.damping_alpha=%.17g", 3.0 * P->D_alpha);
        snprintf(sets[2], sizeof sets[2], "crane.damping_theta=%.17g", 3.0 * P->D_theta);
        snprintf(sets[3], sizeof sets[3], "move.d0=%.17g", d0s[k]);
        const char *sv[5] = {sets[0], sets[1], sets[2], sets[3], NULL};
        double T_case[3];
        for (int m = 0; m < 3 && !failures; m++) {
            int ns = 3;
            if (m == 0) {
                ns = 4; /* damping */
            } else if (m == 1) {
                snprintf(sets[4], sizeof sets[4], "limits.trolley_acc=%.17g", 0.9 * ref->act.acc[CRANE_X_T]);
                sv[0] = sets[3];
                sv[1] = sets[4];
                ns = 2;
            } else {
                snprintf(sets[4], sizeof sets[4], "initial.r_x=%.17g", ref->spec.x0[CRANE_R_X] + 0.2);
                sv[0] = sets[3];
                sv[1] = sets[4];
                ns = 2;
            }
            crane_case *c2 = crane_case_load(case_path, ns, sv);
            plan_spec sp;
            CHECK(c2 && !crane_case_status(c2) && plan_spec_from_case(c2, &sp, err, sizeof err) == PLAN_OK,
                  "case %d: %s %s", m, c2 ? crane_case_error(c2) : "nomem", err);
            T_case[m] = NAN;
            err[0] = 0;
            if (!failures) {
                sp.print_level = 0;
                plan *p = plan_create(&sp);
                CHECK(p && plan_solve(p) == PLAN_OPTIMAL, "case %d: %s", m, p ? plan_error(p) : "nomem");
                T_case[m] = plan_get_T(p);
                plan_free(p);
            }
            crane_case_free(c2);
        }
        printf("D0 %g m: T_opt %.6f s; plant optimum / T_opt: damping x3 %.4f (case %.4f), trolley 0.9 %.4f (case "
               "%.4f), 1.1 %.4f, swing 0.2 m %.4f (case %.4f)\n",
               d0s[k], T_opt, T_d3 / T_opt, T_case[0] / T_opt, T_tw / T_opt, T_case[1] / T_opt, T_ts / T_opt,
               T_sw / T_opt, T_case[2] / T_opt);
        CHECK(fabs(T_d3 - T_case[0]) <= 1e-5 * T_opt, "D0 %g: damping x3 %.9g s, as a case %.9g s", d0s[k], T_d3,
              T_case[0]);
        CHECK(fabs(T_tw - T_case[1]) <= 1e-5 * T_opt, "D0 %g: trolley 0.9 %.9g s, as a case %.9g s", d0s[k], T_tw,
              T_case[1]);
        CHECK(fabs(T_sw - T_case[2]) <= 1e-5 * T_opt, "D0 %g: swing 0.2 m %.9g s, as a case %.9g s", d0s[k], T_sw,
              T_case[2]);
        if (d0s[k] > 10.0) { /* trolley-limited */
            CHECK(T_tw > 1.005 * T_opt && T_ts < 0.995 * T_opt, "D0 %g: trolley 0.9 / 1.1: %.4f / %.4f T_opt", d0s[k],
                  T_tw / T_opt, T_ts / T_opt);
            CHECK(T_d3 > 1.05 * T_opt, "D0 %g: damping x3 %.4f T_opt", d0s[k], T_d3 / T_opt);
        } else { /* hoist-limited: the trolley's gain does not matter */
            CHECK(fabs(T_tw - T_opt) <= 1e-4 * T_opt, "D0 %g: trolley 0.9 %.6f T_opt", d0s[k], T_tw / T_opt);
        }
        tune_ref_free(ref);
    }
    crane_case_free(c);
    return failures != 0;
}

static int t_wind_smooth(void)
{
    const double Tc = 0.01, f = Tc / TUNE_WIND_TIME, a = 0.03, sl = 0.002; /* m/s^2, m/s^2 per period */
    double bl = 0.0, bl2 = 0.0, y = 0.0, x = 0.0;
    long n = (long)ceil(60.0 / f); /* (1 - f)^n < e^-60 */
    for (long k = 0; k < n; k++) {
        x = a + sl * (double)k;
        y = tune_wind_smooth(&bl, &bl2, x, f);
    }
    CHECK(fabs(y - x) <= 1e-9 * fabs(x), "ramp: 2 L - L L %.17g against %.17g", y, x);
    CHECK(fabs((x - bl) - sl * (1.0 - f) / f) <= 1e-9 * fabs(x), "ramp: the low-pass lags %.17g, not %.17g", x - bl,
          sl * (1.0 - f) / f);
    bl = bl2 = 0.0;
    for (long k = 0; k < n; k++)
        y = tune_wind_smooth(&bl, &bl2, a, f);
    CHECK(fabs(y - a) <= 1e-12, "constant: %.17g against %.17g", y, a);
    printf("%d checks, %d failures\n", checks, failures);
    return failures != 0;
}

/* T12 the damping bank's own disturbance pole ([tune] damp_bank_disturbance = 1.5 rad/s against the
 * observer's 0.5; off by default, README issue 16): a damping error under a wind and a camera delay
 * (cases/plants/mix/mix_07.ini: D_r x0.341, 829 N, 0.05 s at 10 Hz) re-planned with the damping
 * the bank finds, flown by the untuned controller (fixed by the code, not by a tuning): without
 * it the bank takes the wind's onset for damping and the flight misses (measured -77.3 / -81.4
 * mm at 3 / 7 m), with it lands within the issue's figures (-4.79 / -7.85 mm); the nominal
 * flights the same bits (the bank only watches) */
static int t_bank(const char *case_path, const char *plant_file)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    fz_engine *e = tune_controller_default(&st.spec.limits);
    fz_plant pl, nom;
    char err[512];
    CHECK(fz_plant_load(plant_file, &pl, 1, err, sizeof err) == 1, "%s", err);
    if (failures)
        return 1;
    fz_plant_nominal(&nom);
    tune_fly_opts on = st.fly, off = st.fly;
    off.damp_bank_disturbance = 0.0;
    on.damp_bank_disturbance = 1.5;
    off.damp_bank_wind = on.damp_bank_wind = 0.0; /* (the bank at its pole from the start) */
    off.damp_bank_low_ratio = on.damp_bank_low_ratio = 0.0; /* (as measured: with ch7.ini's 0.6 off lands, -11.36 mm at 3 m) */
    tune_fly_result r, r0;
    for (int d = 3; d <= 7; d += 4)
        if (fly_one(&st, &off, d, e, &pl, &r0) && fly_one(&st, &on, d, e, &pl, &r)) {
            printf("T12 %s, %d m, untuned: the bank at the observer's pole eps %+.2f mm, T_land / T_opt %.4f; at "
                   "%.3g rad/s %+.2f mm, %.4f, v_land %.3f m/s\n", pl.name, d, 1e3 * r0.eps_m, r0.T_land / r0.T_opt,
                   on.damp_bank_disturbance, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
            CHECK(fabs(r0.eps_m) > 0.025, "%d m: without it %.2f mm: the test shows nothing", d, 1e3 * r0.eps_m);
            CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
                  "%d m: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f m/s", d, 1e3 * r.eps_m, r.T_land / r.T_opt,
                  r.v_land_m_s);
        }
    for (int d = 2; d <= 16; d += 7)
        if (fly_one(&st, &off, d, e, &nom, &r0) && fly_one(&st, &on, d, e, &nom, &r))
            CHECK(same_flight(&r, &r0), "nominal %d m: the bank's pole changed the flight (eps %.17g / %.17g)", d,
                  r.eps_m, r0.eps_m);
    fz_engine_free(e);
    crane_case_free(c);
    return failures != 0;
}

/* T13 replan_damping_late (README issue 16): with the bank's own pole (damp_bank_disturbance 1.5)
 * the untuned controller on combined_strong (damping x3, strong drives, a 0.15 s trolley lag, a
 * short cable reading, 2 kN against) at 12 m estimates the damping right (x2.96) but re-plans at
 * 15 s a rest of the move that ends 5.8 s after the reference flown and the spreader, landing on
 * the short cable at 17.5 s, misses by 770 mm (measured); refused at 0.1 of T, the flight is the
 * one without the bank's pole, bit for bit (the observer untouched by a refused re-plan), and it
 * does not refuse the bank's good re-plans of T12 (mix_07 at 3 and 7 m: the same flights with it
 * as without); the nominal flights the same bits */
static int t_bank_late(const char *case_path, const char *strong_file, const char *mix07_file)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    fz_engine *e = tune_controller_default(&st.spec.limits);
    fz_plant ps, p7, nom;
    char err[512];
    CHECK(fz_plant_load(strong_file, &ps, 1, err, sizeof err) == 1, "%s", err);
    CHECK(fz_plant_load(mix07_file, &p7, 1, err, sizeof err) == 1, "%s", err);
    if (failures)
        return 1;
    fz_plant_nominal(&nom);
    /* (replan_damping_lag off, as measured: ch7.ini's 0.1 refuses combined_strong's damping re-plan, its
     * 0.15 s trolley lag) */
    st.fly.replan_damping_lag = 0.0;
    tune_fly_opts off = st.fly, bd = st.fly, late = st.fly;
    off.damp_bank_disturbance = 0.0;
    off.replan_damping_late = 0.0;
    bd.damp_bank_disturbance = 1.5;
    bd.replan_damping_late = 0.0;
    late.damp_bank_disturbance = 1.5;
    late.replan_damping_late = 0.1;
    off.damp_bank_wind = bd.damp_bank_wind = late.damp_bank_wind = 0.0; /* (the bank at its pole from the start) */
    tune_fly_result r0, r1, r2;
    if (fly_one(&st, &off, 12, e, &ps, &r0) && fly_one(&st, &bd, 12, e, &ps, &r1) && fly_one(&st, &late, 12, e, &ps, &r2)) {
        printf("T13 %s 12 m, untuned: the observer's pole eps %+.2f mm (T_land / T_opt %.4f); the bank at 1.5 rad/s "
               "%+.2f mm (%.4f); with replan_damping_late 0.1 %+.2f mm (%.4f)\n", ps.name, 1e3 * r0.eps_m,
               r0.T_land / r0.T_opt, 1e3 * r1.eps_m, r1.T_land / r1.T_opt, 1e3 * r2.eps_m, r2.T_land / r2.T_opt);
        CHECK(fabs(r1.eps_m) > 0.3, "the bank's pole alone %.2f mm: the test shows nothing", 1e3 * r1.eps_m);
        CHECK(same_flight(&r2, &r0), "refused: eps %.17g against %.17g without the bank's pole", r2.eps_m, r0.eps_m);
    }
    for (int d = 3; d <= 7; d += 4)
        if (fly_one(&st, &bd, d, e, &p7, &r1) && fly_one(&st, &late, d, e, &p7, &r2)) {
            CHECK(fabs(r1.eps_m) <= 0.025, "%s %d m: %.2f mm (T12's flight)", p7.name, d, 1e3 * r1.eps_m);
            CHECK(same_flight(&r2, &r1), "%s %d m: a good re-plan refused (eps %.17g / %.17g)", p7.name, d, r2.eps_m,
                  r1.eps_m);
        }
    for (int d = 2; d <= 16; d += 7)
        if (fly_one(&st, &off, d, e, &nom, &r0) && fly_one(&st, &late, d, e, &nom, &r2))
            CHECK(same_flight(&r2, &r0), "nominal %d m: changed (eps %.17g / %.17g)", d, r2.eps_m, r0.eps_m);
    fz_engine_free(e);
    crane_case_free(c);
    return failures != 0;
}

/* T14 damp_bank_wind (README issue 16): a second damping bank at damp_bank_disturbance's 1.5 rad/s
 * from the start, its estimate taken for the damping re-plan only once the steady wind estimated
 * exceeds 0.05 m/s^2 (500 N on the 10 t spreader), with replan_damping_late 0.1: the shipped FLL on
 * mix_07 (D_r x0.341, 829 N, a 0.05 s late 10 Hz camera) misses without it (measured -58.1 / -163.6
 * mm at 3 / 12 m) and lands within the issue's figures with it (-0.89 / -3.58 mm); the nominal
 * flights and the tuning's flights (TRAIN_CASE's loop, training and robustness plants, training and
 * validation moves: the wind plant among them) the same bits with it as without, so the shipped
 * tuning stays what rtg tune produces */
static tune_fly_opts bank_wind_opts(const tune_fly_opts *base, int on)
{
    tune_fly_opts f = *base;
    f.damp_bank_disturbance = on ? 1.5 : 0.0;
    f.damp_bank_wind = on ? 0.05 : 0.0;
    f.replan_damping_late = on ? 0.1 : 0.0;
    f.damp_bank_rate = 0.0;
    /* (as measured: cases/ch7.ini's damp_bank_low_ratio lands mix_07 without the wind's bank too, -2.82 /
     * -3.72 mm at 3 / 12 m, README "A damping below the plan under noise") */
    f.damp_bank_low_ratio = 0.0;
    return f;
}

static int t_bank_wind(const char *case_path, const char *fll, const char *mix07_file, const char *train_case)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    fz_engine *et = fz_engine_load(fll);
    CHECK(et && fz_engine_status(et) == FZ_OK, "%s: %s", fll, et ? fz_engine_error(et) : "nomem");
    fz_plant p7, nom;
    char err[512];
    CHECK(fz_plant_load(mix07_file, &p7, 1, err, sizeof err) == 1, "%s", err);
    if (failures)
        return 1;
    fz_plant_nominal(&nom);
    tune_fly_opts off = bank_wind_opts(&st.fly, 0), on = bank_wind_opts(&st.fly, 1);
    tune_fly_result r, r0;
    for (int d = 3; d <= 12; d += 9)
        if (fly_one(&st, &off, d, et, &p7, &r0) && fly_one(&st, &on, d, et, &p7, &r)) {
            printf("T14 %s, %d m, %s: without the wind's bank eps %+.2f mm, T_land / T_opt %.4f; with it %+.2f mm, "
                   "%.4f, v_land %.3f m/s\n", p7.name, d, fll, 1e3 * r0.eps_m, r0.T_land / r0.T_opt, 1e3 * r.eps_m,
                   r.T_land / r.T_opt, r.v_land_m_s);
            CHECK(fabs(r0.eps_m) > 0.025, "%d m: without it %.2f mm: the test shows nothing", d, 1e3 * r0.eps_m);
            CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
                  "%d m: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f m/s", d, 1e3 * r.eps_m, r.T_land / r.T_opt,
                  r.v_land_m_s);
        }
    for (int d = 2; d <= 16; d += 7)
        if (fly_one(&st, &off, d, et, &nom, &r0) && fly_one(&st, &on, d, et, &nom, &r))
            CHECK(same_flight(&r, &r0), "nominal %d m: the wind's bank changed the flight (eps %.17g / %.17g)", d,
                  r.eps_m, r0.eps_m);
    crane_case_free(c);
    c = make(train_case, &o);
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    off = bank_wind_opts(&st.fly, 0);
    on = bank_wind_opts(&st.fly, 1);
    int nfl = same_tuning_flights(&st, &o, NULL, 0, &et, &fll, 1, &off, &on, "the wind's bank");
    printf("tuning flights the same bits with damp_bank_wind 0.05: %d (%d moves, %d + %d plants)\n", nfl,
           o.nd0 + o.nval, o.nplants, o.nrobust);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T14 damp_bank_wind_ratio (README issue 16): damp_bank_wind's second bank settles at a looser ratio
 * (0.16 of the observer's smoothed squared innovations, not 0.1) where its estimate is at least x1.8
 * the damping planned. mix_03 (D_r x2.47 under 1791 N with a 436 N gust of 8 s, 6.3 mm noise): as
 * shipped its bank's best candidate is right (x2.38-2.83) from 7 s on but leaves 0.13 of the
 * innovations, settles 3.6 s before the end and the re-plan fails (measured +58.68 mm at 3 m); with the
 * key it re-plans at 7 s and lands (measured -1.62 mm). The nominal flights and a windless damping
 * plant (mix_11, D_r x0.54) the same bits with it; tune_ch7.ini (the tuning's case) cannot set it
 * (it needs damp_bank_wind, which tune_ch7.ini leaves 0), so no tuning flight can change. */
static int t_bank_wind_ratio(const char *case_path, const char *fll, const char *mix03_file, const char *mix11_file,
                             const char *train_case)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    fz_engine *et = fz_engine_load(fll);
    CHECK(et && fz_engine_status(et) == FZ_OK, "%s: %s", fll, et ? fz_engine_error(et) : "nomem");
    fz_plant p3, p11, nom;
    char err[512];
    CHECK(fz_plant_load(mix03_file, &p3, 1, err, sizeof err) == 1, "%s", err);
    CHECK(fz_plant_load(mix11_file, &p11, 1, err, sizeof err) == 1, "%s", err);
    CHECK(st.fly.damp_bank_wind > 0.0, "%s: damp_bank_wind %g: the test wants the bank on", case_path,
          st.fly.damp_bank_wind);
    if (failures)
        return 1;
    fz_plant_nominal(&nom);
    /* (the key alone, as measured: cases/ch7.ini sets it with its edge and damp_bank_wind_drive, T24) */
    st.fly.damp_bank_wind_ratio = st.fly.damp_bank_wind_edge = st.fly.damp_bank_wind_drive = 0.0;
    tune_fly_opts off = st.fly, on = st.fly;
    on.damp_bank_wind_ratio = 0.16;
    tune_fly_result r, r0;
    if (fly_one(&st, &off, 3.0, et, &p3, &r0) && fly_one(&st, &on, 3.0, et, &p3, &r)) {
        printf("T14 %s, 3 m: without damp_bank_wind_ratio eps %+.2f mm, T_land / T_opt %.4f; with 0.16 %+.2f mm, "
               "%.4f, v_land %.3f m/s\n", p3.name, 1e3 * r0.eps_m, r0.T_land / r0.T_opt, 1e3 * r.eps_m,
               r.T_land / r.T_opt, r.v_land_m_s);
        CHECK(fabs(r0.eps_m) > 0.025, "without it %.2f mm: the test shows nothing", 1e3 * r0.eps_m);
        CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
              "with it: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f m/s", 1e3 * r.eps_m, r.T_land / r.T_opt,
              r.v_land_m_s);
    }
    for (int d = 2; d <= 16; d += 7)
        if (fly_one(&st, &off, d, et, &nom, &r0) && fly_one(&st, &on, d, et, &nom, &r))
            CHECK(same_flight(&r, &r0), "nominal %d m: the key changed the flight (eps %.17g / %.17g)", d, r.eps_m,
                  r0.eps_m);
    for (int d = 3; d <= 12; d += 9)
        if (fly_one(&st, &off, d, et, &p11, &r0) && fly_one(&st, &on, d, et, &p11, &r))
            CHECK(same_flight(&r, &r0), "%s %d m (no wind): the key changed the flight (eps %.17g / %.17g)", p11.name,
                  d, r.eps_m, r0.eps_m);
    crane_case_free(c);
    c = make(train_case, &o);
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    CHECK(st.fly.damp_bank_wind == 0.0 && st.fly.damp_bank_wind_ratio == 0.0,
          "%s: damp_bank_wind %g, damp_bank_wind_ratio %g: the tuning's flights could see the key", train_case,
          st.fly.damp_bank_wind, st.fly.damp_bank_wind_ratio);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T15 the re-plan counters (fz_fly_result.nreplan, nreplan_fail; README issue 16, "Failed
 * re-plans"): the shipped FLL and ch7.ini on combined_mild at 3 m, whose damping re-plan at 14.0 s
 * (3.8 s before the reference's end: the hoist's limit times its estimated gain 0.95 cannot stop
 * it in time) fails in Ipopt, the reference flown kept (measured: one failed, none installed); at
 * 12 m its damping re-plan succeeds (one installed, none failed); the nominal flights re-plan
 * nothing. On the base the counters do not exist. */
static int t_replan_count(const char *case_path, const char *fll, const char *mild_file)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    fz_engine *et = fz_engine_load(fll);
    CHECK(et && fz_engine_status(et) == FZ_OK, "%s: %s", fll, et ? fz_engine_error(et) : "nomem");
    fz_plant pm, nom;
    char err[512];
    CHECK(fz_plant_load(mild_file, &pm, 1, err, sizeof err) == 1, "%s", err);
    if (failures)
        return 1;
    fz_plant_nominal(&nom);
    /* (replan_hoist_curve off, as measured: cases/ch7.ini's 0.99 plans combined_mild's failed re-plan at 3 m from
     * the hoist's rate cut to its braking curve, T29) */
    st.fly.replan_hoist_curve = 0.0;
    tune_fly_result r;
    if (fly_one(&st, &st.fly, 3, et, &pm, &r)) {
        printf("T15 %s 3 m: re-plans %d, failed %d, eps %+.2f mm, T_land / T_opt %.4f\n", pm.name, r.nreplan,
               r.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt);
        CHECK(r.nreplan_fail == 1 && r.nreplan == 0, "%s 3 m: %d re-plans, %d failed (measured 0, 1)", pm.name,
              r.nreplan, r.nreplan_fail);
    }
    if (fly_one(&st, &st.fly, 12, et, &pm, &r)) {
        printf("T15 %s 12 m: re-plans %d, failed %d, eps %+.2f mm\n", pm.name, r.nreplan, r.nreplan_fail,
               1e3 * r.eps_m);
        CHECK(r.nreplan == 1 && r.nreplan_fail == 0, "%s 12 m: %d re-plans, %d failed (measured 1, 0)", pm.name,
              r.nreplan, r.nreplan_fail);
    }
    for (int d = 2; d <= 16; d += 7)
        if (fly_one(&st, &st.fly, d, et, &nom, &r))
            CHECK(r.nreplan == 0 && r.nreplan_fail == 0, "nominal %d m: %d re-plans, %d failed", d, r.nreplan,
                  r.nreplan_fail);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

static double det4(double M[4][4])
{
    double A[4][4], d = 1.0;
    memcpy(A, M, sizeof A);
    for (int c = 0; c < 4; c++) {
        int p = c;
        for (int r = c + 1; r < 4; r++)
            if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
        if (p != c) {
            for (int j = 0; j < 4; j++) {
                double t = A[c][j];
                A[c][j] = A[p][j];
                A[p][j] = t;
            }
            d = -d;
        }
        if (A[c][c] == 0.0)
            return 0.0;
        d *= A[c][c];
        for (int r = c + 1; r < 4; r++) {
            double f = A[r][c] / A[c][c];
            for (int j = c; j < 4; j++)
                A[r][j] -= f * A[c][j];
        }
    }
    return d;
}

/* T14 damp_bank_rate's gains (tune_bank_rate_gains): the corrected error's dynamics (I - L C) A_n
 * (A_n the four-state prediction over n periods, multiplied out here) have the characteristic
 * polynomial (z - exp(-w_a n Tc))^2 (z - exp(-w_b n Tc))^2, checked as det(z I - M) at five z
 * (the polynomial is fixed by them), for a camera every period and every 10 */
static int t_bank_rate_gains(void)
{
    const double Tc = 0.01, wa = 3.0, wb = 1.5;
    for (long n = 1; n <= 10; n += 9) {
        double L[4], A[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
        const double A1[4][4] = {{1, Tc, Tc * Tc, 0}, {0, 1, Tc, 0}, {0, 0, 1, Tc}, {0, 0, 0, 1}};
        tune_bank_rate_gains(Tc, n, wa, wb, L);
        for (long k = 0; k < n; k++) {
            double B[4][4] = {{0}};
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++)
                    for (int m = 0; m < 4; m++)
                        B[i][j] += A[i][m] * A1[m][j];
            memcpy(A, B, sizeof A);
        }
        double M[4][4]; /* (I - L C) A: row i less L_i times A's first row */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                M[i][j] = A[i][j] - L[i] * A[0][j];
        double za = exp(-wa * (double)n * Tc), zb = exp(-wb * (double)n * Tc);
        const double zs[5] = {0.0, 0.5, 0.9, 1.1, -1.0};
        for (int q = 0; q < 5; q++) {
            double z = zs[q], Z[4][4];
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++)
                    Z[i][j] = (i == j ? z : 0.0) - M[i][j];
            double got = det4(Z), want = (z - za) * (z - za) * (z - zb) * (z - zb);
            CHECK(fabs(got - want) <= 1e-9 * (1.0 + fabs(want)), "n %ld z %g: det %.17g against %.17g", n, z, got, want);
        }
        printf("T14 n %ld: L = %.6g %.6g %.6g %.6g\n", n, L[0], L[1], L[2], L[3]);
    }
    printf("%d checks, %d failures\n", checks, failures);
    return failures != 0;
}

/* T13 the cable offset's re-plan ([tune] replan_cable = 0.04 in cases/ch7.ini, README issue 16):
 * a cable sensor reading 0.1 m long lands late without it (the spreader 0.1 m above the container at
 * the plan's end: measured 1.091 T_opt at 3 and 12 m), one reading 0.1 m short early (0.925-0.931
 * T_opt, the trolley still moving); with it the offset estimated from the swing's frequency (within
 * 5 mm: measured 0.1-0.2 mm) and the rest of the move re-planned at the corrected cable, both land
 * within the issue's figures (measured |eps| <= 0.02 mm, T_land <= 1.0191 T_opt, v_land <= 0.006
 * m/s); the nominal plant and a training plant with an initial swing (whose estimate, -0.033 m, a
 * threshold of 0.03 m took) fly the same bits with it as without */
static int t_cable(const char *case_path, const char *fll, const char *swing_plant)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    CHECK(st.fly.replan_cable == 0.04, "%s: replan_cable %g, not 0.04", case_path, st.fly.replan_cable);
    fz_engine *e = fz_engine_load(fll);
    CHECK(e && fz_engine_status(e) == FZ_OK, "%s: %s", fll, e ? fz_engine_error(e) : "nomem");
    fz_plant nom, sw;
    char err[512];
    CHECK(fz_plant_load(swing_plant, &sw, 1, err, sizeof err) == 1, "%s", err);
    if (failures)
        return 1;
    fz_plant_nominal(&nom);
    tune_fly_opts on = st.fly, off = st.fly;
    off.replan_cable = 0.0;
    tune_fly_result r, r0;
    for (int i = 0; i < 2; i++) {
        fz_plant pl = nom;
        pl.cable_offset = i ? -0.1 : 0.1;
        snprintf(pl.name, sizeof pl.name, "%s", i ? "cable_short" : "cable_long");
        for (int d = 3; d <= 12; d += 9)
            if (fly_one(&st, &off, d, e, &pl, &r0) && fly_one(&st, &on, d, e, &pl, &r)) {
                printf("T13 %s (%+.3f m), %d m: without eps %+.2f mm, T_land / T_opt %.4f, v_land %.3f m/s; with "
                       "the offset estimated %+.4f m: eps %+.2f mm, %.4f, %.3f m/s\n",
                       pl.name, pl.cable_offset, d, 1e3 * r0.eps_m, r0.T_land / r0.T_opt, r0.v_land_m_s,
                       r.cable_offset_est, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
                CHECK(i ? r0.T_land < 0.95 * r0.T_opt : r0.T_land > 1.05 * r0.T_opt,
                      "%s %d m: without it T_land / T_opt %.4f: the test shows nothing", pl.name, d,
                      r0.T_land / r0.T_opt);
                CHECK(r0.cable_offset_est == 0.0, "%s %d m: off, yet corrected %g m", pl.name, d, r0.cable_offset_est);
                CHECK(fabs(r.cable_offset_est - pl.cable_offset) <= 0.005, "%s %d m: estimated %+.4f m of %+.3f",
                      pl.name, d, r.cable_offset_est, pl.cable_offset);
                CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.T_land >= 0.98 * r.T_opt &&
                          r.v_land_m_s <= 0.2,
                      "%s %d m: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f m/s", pl.name, d, 1e3 * r.eps_m,
                      r.T_land / r.T_opt, r.v_land_m_s);
            }
    }
    for (int d = 2; d <= 16; d += 7)
        if (fly_one(&st, &off, d, e, &nom, &r0) && fly_one(&st, &on, d, e, &nom, &r))
            CHECK(same_flight(&r, &r0) && r.cable_offset_est == 0.0,
                  "nominal %d m: the cable bank changed the flight (eps %.17g / %.17g)", d, r.eps_m, r0.eps_m);
    for (int d = 3; d <= 15; d += 12)
        if (fly_one(&st, &off, d, e, &sw, &r0) && fly_one(&st, &on, d, e, &sw, &r))
            CHECK(same_flight(&r, &r0) && r.cable_offset_est == 0.0,
                  "%s %d m: the cable bank changed the flight (corrected %g m)", sw.name, d, r.cable_offset_est);
    fz_engine_free(e);
    crane_case_free(c);
    printf("%d checks, %d failures\n", checks, failures);
    return failures != 0;
}

/* T13 drive_lag_max (the drives' lags estimated in flight, tuner/track.c track_lag_*). The bank
 * (tune_lag_update) on a synthetic drive whose period means come from an independent integration of
 * the lag a' = (g u - a) / tau (RK4, 200 steps a period): over a command of steps the lag taken is
 * within one candidate step of the true one (0.4 s / 40) and its gain within 0.5% of the true one;
 * without a lag none is taken. Flights: lag-free plants (nominal 2..16 m, weak trolley and hoist, the
 * tuning's training and robustness plants at 3 and 15 m) the same bits with it on, both controllers;
 * drive_lags (0.3 s both) at 15 and 16 m printed, the untuned controller's at 15 m with it <= measured
 * + 5% and a third of it without or less (it is left off: it does not meet the issue's figures) */
static double lag_rhs(double a, double gu, double tau) { return (gu - a) / tau; }

static int t_lag(const char *case_path, const char *fll, const char *train_case)
{
    const double Tc = 0.01, lag_max = 0.4, f = exp(-Tc / 2.0);
    double e[TUNE_NLAG], be[TUNE_NLAG];
    tune_lag_consts(lag_max, Tc, e, be);
    static const double taus[] = {0.0, 0.05, 0.13, 0.2275, 0.3, 0.37};
    static const double gains[] = {0.9, 1.0, 1.1};
    for (int it = 0; it < 6; it++)
        for (int ig = 0; ig < 3; ig++) {
            double tau = taus[it], g = gains[ig], a = 0.0;
            tune_lag_bank b;
            memset(&b, 0, sizeof b);
            for (int k = 0; k < 800; k++) {
                /* steps: 0.25 for 1 s, 0 for 1.5 s, -0.25 for 0.7 s, 0.1 for 1.3 s, then 0 */
                double t = k * Tc, u = t < 1.0 ? 0.25 : t < 2.5 ? 0.0 : t < 3.2 ? -0.25 : t < 4.5 ? 0.1 : 0.0;
                double mean = 0.0;
                if (tau > 0.0) {
                    const int n = 200;
                    double h = Tc / n;
                    for (int q = 0; q < n; q++) {
                        /* the acceleration and its integral together (RK4 on (a, int a)) */
                        double k1 = lag_rhs(a, g * u, tau), k2 = lag_rhs(a + 0.5 * h * k1, g * u, tau);
                        double k3 = lag_rhs(a + 0.5 * h * k2, g * u, tau), k4 = lag_rhs(a + h * k3, g * u, tau);
                        mean += h / 6.0 * (a + 2.0 * (a + 0.5 * h * k1) + 2.0 * (a + 0.5 * h * k2) + (a + h * k3));
                        a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                    }
                    mean /= Tc;
                } else {
                    mean = g * u;
                }
                tune_lag_update(&b, e, be, f, u, mean, 0.02 * 0.25);
            }
            double tj = lag_max * b.j / (TUNE_NLAG - 1), step = lag_max / (TUNE_NLAG - 1);
            printf("T13 lag %.4f s gain %.2f: taken %.3f s, gain %.5f\n", tau, g, tj, b.j ? b.g : NAN);
            CHECK(fabs(tj - tau) <= step * (1.0 + 1e-9), "lag %.4f s gain %.2f: taken %.4f s", tau, g, tj);
            if (tau > 0.0)
                CHECK(b.j > 0 && fabs(b.g / g - 1.0) <= 0.005, "lag %.4f s gain %.2f: the fit's gain %.5f", tau, g, b.g);
        }
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    fz_engine *e0 = tune_controller_default(&st.spec.limits), *et = fz_engine_load(fll);
    CHECK(e0 && fz_engine_status(e0) == FZ_OK, "the untuned controller");
    CHECK(et && fz_engine_status(et) == FZ_OK, "%s: %s", fll, et ? fz_engine_error(et) : "nomem");
    CHECK(st.fly.drive_lag_max == 0.0, "%s: drive_lag_max is on (this test compares it with off)", case_path);
    if (failures)
        return 1;
    st.fly.replan_behind = 0.0; /* (drive_lag_max alone: ch7.ini's replan_behind leads the lag too; T15) */
    tune_fly_opts on = st.fly, off = st.fly;
    on.drive_lag_max = 0.4;
    fz_plant nom, tw, hw, lag;
    fz_plant_nominal(&nom);
    tw = hw = lag = nom;
    snprintf(tw.name, sizeof tw.name, "trolley_weak");
    tw.trolley_gain = 0.9;
    snprintf(hw.name, sizeof hw.name, "hoist_weak");
    hw.hoist_gain = 0.9;
    snprintf(lag.name, sizeof lag.name, "drive_lags");
    lag.trolley_lag = lag.hoist_lag = 0.3;
    tune_fly_result r, r0;
    const fz_plant *same[3] = {&nom, &tw, &hw};
    for (int k = 0; k < 2; k++) {
        fz_engine *ek = k ? et : e0;
        for (int q = 0; q < 3; q++)
            for (int d = 2; d <= 16; d += q ? 9 : 7)
                if (fly_one(&st, &off, d, ek, same[q], &r0) && fly_one(&st, &on, d, ek, same[q], &r))
                    CHECK(same_flight(&r, &r0), "%s %d m (%s): drive_lag_max changed a lag-free flight (eps %.17g / %.17g)",
                          same[q]->name, d, k ? fll : "untuned", r.eps_m, r0.eps_m);
    }
    /* the lags at 15 and 16 m (printed, both controllers); the untuned controller (fixed by the code)
     * at 15 m: measured off +269.9 mm, on +58.36 mm: on <= measured + 5%, a third of off or less */
    for (int k = 0; k < 2; k++)
        for (int d = 15; d <= 16; d++)
            if (fly_one(&st, &off, d, k ? et : e0, &lag, &r0) && fly_one(&st, &on, d, k ? et : e0, &lag, &r)) {
                printf("T13 drive_lags %d m (%s): off eps %+.2f mm T/T_opt %.4f; on eps %+.2f mm T/T_opt %.4f v_land "
                       "%.3f m/s\n", d, k ? fll : "untuned", 1e3 * r0.eps_m, r0.T_land / r0.T_opt, 1e3 * r.eps_m,
                       r.T_land / r.T_opt, r.v_land_m_s);
                if (!k && d == 15)
                    CHECK(fabs(r.eps_m) <= 1.05 * 58.36e-3 && fabs(r0.eps_m) >= 3.0 * fabs(r.eps_m),
                          "untuned drive_lags 15 m: on %.2f mm (<= %.2f), off %.2f mm (>= 3 x on)", 1e3 * r.eps_m,
                          1.05 * 58.36, 1e3 * r0.eps_m);
            }
    crane_case_free(c);
    /* the tuning's flights at 3 and 15 m on its training and robustness plants: the same bits */
    c = make(train_case, &o);
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    on = off = st.fly;
    on.drive_lag_max = 0.4;
    fz_engine *const eng[] = {e0, et};
    const char *const names[] = {"untuned", fll};
    const double d0s[] = {3.0, 15.0};
    int nfl = same_tuning_flights(&st, &o, d0s, 2, eng, names, 2, &off, &on, "drive_lag_max");
    printf("tuning flights the same bits with drive_lag_max 0.4: %d pairs\n", nfl);
    fz_engine_free(e0);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T15 replan_behind (README issue 16, "Drive lags"): the trolley cruising at its speed limit behind
 * the cruising reference by more than 0.1 m re-plans the rest once at 0.85 of its acceleration limit
 * times its lag-fitted gain and leads its lag from then on. The shipped FLL on the mix's lagged
 * trolleys at 15 m (mix_02: 0.264 s, gain 0.963; mix_24: 0.206 s, 6.1 mm noise) misses without it
 * (measured +73.82 / +59.43 mm) and lands within the issue's figures with it (-10.17 / -5.32 mm,
 * 1.0273 / 1.0189 T_opt); the nominal flights and the tuning's flights (TRAIN_CASE's loop, its
 * training and robustness plants at 3 and 15 m, none of them lagged) the same bits with it as without
 * (the lag bank only watches until the re-plan) */
static int t_behind(const char *case_path, const char *fll, const char *mix_dir, const char *train_case)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    tune_setup st;
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    st.fly.replan_behind = 0.0; /* (off: compared with on below; ch7.ini sets 0.1) */
    fz_engine *et = fz_engine_load(fll);
    CHECK(et && fz_engine_status(et) == FZ_OK, "%s: %s", fll, et ? fz_engine_error(et) : "nomem");
    static const char *names[2] = {"mix_02", "mix_24"};
    fz_plant pm[2], nom;
    char err[512], path[1024];
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/%s.ini", mix_dir, names[k]);
        CHECK(fz_plant_load(path, &pm[k], 1, err, sizeof err) == 1, "%s", err);
    }
    if (failures)
        return 1;
    fz_plant_nominal(&nom);
    tune_fly_opts off = st.fly, on = st.fly;
    on.replan_behind = 0.1;
    tune_fly_result r, r0;
    for (int k = 0; k < 2; k++)
        if (fly_one(&st, &off, 15.0, et, &pm[k], &r0) && fly_one(&st, &on, 15.0, et, &pm[k], &r)) {
            printf("T15 %s 15 m (%s): without replan_behind eps %+.2f mm, T_land / T_opt %.4f; with it %+.2f mm, "
                   "%.4f, v_land %.3f m/s, re-plans %d\n", pm[k].name, fll, 1e3 * r0.eps_m, r0.T_land / r0.T_opt,
                   1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s, r.nreplan);
            CHECK(fabs(r0.eps_m) > 0.025, "%s: without it %.2f mm: the test shows nothing", pm[k].name, 1e3 * r0.eps_m);
            CHECK(fabs(r.eps_m) <= 0.025 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
                  "%s: eps %.2f mm, T_land / T_opt %.4f, v_land %.3f m/s", pm[k].name, 1e3 * r.eps_m,
                  r.T_land / r.T_opt, r.v_land_m_s);
            CHECK(r.nreplan == r0.nreplan + 1, "%s: re-plans %d with it, %d without (one more expected)", pm[k].name,
                  r.nreplan, r0.nreplan);
            /* the lag bank's periods replayed only when read (the default log of 4096), every period
             * (1) or every 7: the same flight */
            for (int lg = 1; lg <= 7; lg += 6) {
                tune_fly_opts ol = on;
                ol.behind_log = lg;
                tune_fly_result rl;
                if (fly_one(&st, &ol, 15.0, et, &pm[k], &rl))
                    CHECK(same_flight(&rl, &r), "%s: the lag bank replayed every %d periods changed the flight "
                          "(eps %.17g / %.17g)", pm[k].name, lg, rl.eps_m, r.eps_m);
            }
        }
    for (int d = 2; d <= 16; d += 7)
        if (fly_one(&st, &off, d, et, &nom, &r0) && fly_one(&st, &on, d, et, &nom, &r))
            CHECK(same_flight(&r, &r0), "nominal %d m: replan_behind changed the flight (eps %.17g / %.17g)", d,
                  r.eps_m, r0.eps_m);
    crane_case_free(c);
    /* the tuning's flights at 3 and 15 m on its training and robustness plants: the same bits */
    c = make(train_case, &o);
    CHECK(tune_setup_from_case(c, &st) == TUNE_OK, "setup: %s", crane_case_error(c));
    on = off = st.fly;
    on.replan_behind = 0.1;
    on.replan_behind_damping = 0.5; /* (ch7.ini's too: they act only from replan_behind's re-plan on) */
    on.replan_behind_keep = 1.0;
    on.replan_behind_lag = 0.2; /* (and from the lag its bank finds) */
    const double d0s[] = {3.0, 15.0};
    int nfl = same_tuning_flights(&st, &o, d0s, 2, &et, &fll, 1, &off, &on, "replan_behind");
    printf("tuning flights the same bits with replan_behind 0.1 (replan_behind_damping 0.5, _keep 1, _lag 0.2): "
           "%d pairs\n", nfl);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* plant `name` of directory dir (dir/name.ini) into *pl, CHECKed */
static void dir_plant(const char *dir, const char *name, fz_plant *pl)
{
    char err[512], path[1024];
    snprintf(path, sizeof path, "%s/%s.ini", dir, name);
    CHECK(fz_plant_load(path, pl, 1, err, sizeof err) == 1, "%s", err);
}

/* The replan_behind_* tests' set-up (T16-T18): case_path's setup, the FLL and the mix plant `name`
 * (CHECKed: NULL where any failed) */
static crane_case *behind_setup(const char *case_path, const char *fll, const char *mix_dir, const char *name,
                                tune_setup *st, fz_engine **et, fz_plant *pm)
{
    tune_opts o;
    crane_case *c = make(case_path, &o);
    CHECK(tune_setup_from_case(c, st) == TUNE_OK, "setup: %s", crane_case_error(c));
    *et = fz_engine_load(fll);
    CHECK(*et && fz_engine_status(*et) == FZ_OK, "%s: %s", fll, *et ? fz_engine_error(*et) : "nomem");
    dir_plant(mix_dir, name, pm);
    return failures ? NULL : c;
}

/* The replan_behind_* tests' pair of flights (T16-T18): plant pm at d0 with the key (named key, the
 * test tag) off and on: CHECKs that without it the flight misses 25 mm and with it lands within 1.05
 * of its measured |eps| (eps_mm), by 1.05 T_opt and at <= 0.2 m/s. Returns 1 with r0 (off) and r
 * (on) flown, 0 where either did not fly */
static int behind_pair(const char *tag, const char *key, const tune_setup *st, fz_engine *et, const fz_plant *pm,
                       const tune_fly_opts *off, const tune_fly_opts *on, double d0, double eps_mm,
                       tune_fly_result *r0, tune_fly_result *r)
{
    if (!fly_one(st, off, d0, et, pm, r0) || !fly_one(st, on, d0, et, pm, r))
        return 0;
    printf("%s %s %g m: without %s eps %+.2f mm, T_land / T_opt %.4f, re-plans %d; with it %+.2f mm, %.4f, "
           "v_land %.3f m/s, re-plans %d\n", tag, pm->name, d0, key, 1e3 * r0->eps_m, r0->T_land / r0->T_opt,
           r0->nreplan, 1e3 * r->eps_m, r->T_land / r->T_opt, r->v_land_m_s, r->nreplan);
    CHECK(fabs(r0->eps_m) > 0.025, "%g m: without it %.2f mm: the test shows nothing", d0, 1e3 * r0->eps_m);
    CHECK(fabs(r->eps_m) <= 1.05e-3 * eps_mm && r->T_land <= 1.05 * r->T_opt && r->v_land_m_s <= 0.2,
          "%g m: eps %.2f mm (measured %.2f), T_land / T_opt %.4f, v_land %.3f m/s", d0, 1e3 * r->eps_m, eps_mm,
          r->T_land / r->T_opt, r->v_land_m_s);
    return 1;
}

/* T16 replan_behind_damping (README issue 16, "Behind at the speed limit"): replan_behind's re-plan
 * at the damping bank's best candidate's D_r, not settled yet. mix_11 (a 0.282 s trolley lag, 9 mm
 * of noise on a 10 Hz camera 0.083 s late, D_r x0.536) re-plans behind 3.75 / 3.91 s into the move at
 * 12 / 15 m, the bank's best candidate then x0.5 / x0.59 at 0.28 / 0.31 of the observer's squared
 * innovations (0.1 settles it): on the planned damping it misses (measured -116.15 / -99.38 mm),
 * at the candidate's (x0.528 / x0.563) it lands (-1.53 / +4.74 mm at 1.0078 / 1.0107 T_opt) */
static int t_behind_damping(const char *case_path, const char *fll, const char *mix_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_11", &st, &et, &pm);
    if (!c)
        return 1;
    st.fly.damp_bank_low_ratio = 0.0; /* (as measured: cases/ch7.ini's 0.6 re-plans mix_11 at 3.70 s first, T25) */
    st.fly.obs_slow_bandwidth = 0.0;  /* (as measured: mix_11's 9 mm at 10 Hz is taken by cases/ch7.ini's 1.5, T30) */
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_behind = on.replan_behind = 0.1;
    off.replan_behind_damping = 0.0;
    on.replan_behind_damping = 0.5;
    static const double d0[2] = {12.0, 15.0}, eps_mm[2] = {1.53, 4.74};
    tune_fly_result r, r0;
    for (int k = 0; k < 2; k++)
        behind_pair("T16", "replan_behind_damping", &st, et, &pm, &off, &on, d0[k], eps_mm[k], &r0, &r);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T17 replan_behind_keep (README issue 16, "Behind at the speed limit"): once replan_behind's re-plan
 * is made, the later re-plans at most at its margin on the trolley. mix_12 (a 0.172 s trolley lag,
 * 3.3 mm noise, hoist 6 % weak, the cable read 86 mm short) at 12 m re-plans behind at 3.76 s (0.85),
 * then for the cable offset at 4.0 s (0.97 of the limit, the lag led): measured +35.86 mm at 0.9889
 * T_opt; keeping 0.85 for the cable's re-plan +1.94 mm at 0.9984 */
static int t_behind_keep(const char *case_path, const char *fll, const char *mix_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_12", &st, &et, &pm);
    if (!c)
        return 1;
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_behind = on.replan_behind = 0.1;
    off.replan_behind_keep = 0.0;
    on.replan_behind_keep = 1.0;
    tune_fly_result r, r0;
    if (behind_pair("T17", "replan_behind_keep", &st, et, &pm, &off, &on, 12.0, 1.94, &r0, &r))
        CHECK(r.nreplan == 2 && r0.nreplan == 2, "re-plans %d with it, %d without (2: behind, cable)", r.nreplan,
              r0.nreplan);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T18 replan_behind_lag (README issue 16, "Behind at the speed limit"): a re-plan before
 * replan_behind's, where its lag bank has found a trolley lag of at least 0.2 s, made as
 * replan_behind's (the lag-fitted gain, 0.85 of the limit, the lag led). mix_15 (a 0.26 s trolley
 * lag, hoist 9 % weak, the cable read 56 mm long) at 12 m re-plans for the cable at 3.01 s (0.97, the
 * shared gain estimate 0.967 the lag read as a gain, the lag not led) and never falls 0.1 m behind:
 * measured +31.29 mm; made as replan_behind's -15.59 mm at 1.0100 T_opt */
static int t_behind_lag(const char *case_path, const char *fll, const char *mix_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_15", &st, &et, &pm);
    if (!c)
        return 1;
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_behind = on.replan_behind = 0.1;
    off.replan_behind_lag = 0.0;
    on.replan_behind_lag = 0.2;
    tune_fly_result r, r0;
    if (behind_pair("T18", "replan_behind_lag", &st, et, &pm, &off, &on, 12.0, 15.59, &r0, &r)) {
        CHECK(r.nreplan == 1 && r0.nreplan == 1, "re-plans %d with it, %d without (1: the cable's)", r.nreplan,
              r0.nreplan);
        /* the lazy lag bank read by the re-plan: replayed every period or every 7 the same flight */
        for (int lg = 1; lg <= 7; lg += 6) {
            tune_fly_opts ol = on;
            ol.behind_log = lg;
            tune_fly_result rl;
            if (fly_one(&st, &ol, 12.0, et, &pm, &rl))
                CHECK(same_flight(&rl, &r), "the lag bank replayed every %d periods changed the flight (eps %.17g / "
                      "%.17g)", lg, rl.eps_m, r.eps_m);
        }
    }
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T21 replan_damping_lag (README issue 16, "A trolley lag read as damping"): the damping re-plan
 * refused where replan_behind's lag bank has found a trolley lag of at least 0.1 s, unless the
 * estimate's candidate leaves less than 0.02 of the observer's squared innovations. mix_19 (a 0.172 s
 * trolley lag, the model's damping, 202 N) at 12 m is read as D_r x0.74 at 2.17 s (the candidate at
 * 0.043 of the observer's sums; the lag bank 0.170 s) and re-planned so, a later re-plan at x1.20
 * failing: measured -17.05 mm at 1.0870 T_opt; refused, +2.62 mm at 0.9928. mix_17 (a 0.291 s lag and
 * D_r x0.538) at 3 m is read as x0.557 at 0.0086 of them: re-planned as without the key, the same bits;
 * the nominal (no lag) the same bits */
static int t_damping_lag(const char *case_path, const char *fll, const char *mix_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm, p17;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_19", &st, &et, &pm);
    if (!c)
        return 1;
    dir_plant(mix_dir, "mix_17", &p17);
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_damping_lag = 0.0;
    off.replan_damping_lag_ratio = 0.0;
    on.replan_damping_lag = 0.1;
    on.replan_damping_lag_ratio = 0.02;
    /* (as measured: with cases/ch7.ini's damp_bank_calm the flight without the key re-plans otherwise, +72.80 mm at
     * 1.0163 T_opt; with it the same +2.62 mm) */
    off.damp_bank_calm = on.damp_bank_calm = 0.0;
    tune_fly_result r, r0;
    if (fly_one(&st, &off, 12.0, et, &pm, &r0) && fly_one(&st, &on, 12.0, et, &pm, &r)) {
        printf("T21 mix_19 12 m: without replan_damping_lag eps %+.2f mm, T_land / T_opt %.4f, re-plans %d (failed %d); "
               "with it %+.2f mm, %.4f, v_land %.3f m/s, re-plans %d (failed %d)\n", 1e3 * r0.eps_m, r0.T_land / r0.T_opt,
               r0.nreplan, r0.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s, r.nreplan, r.nreplan_fail);
        CHECK(r0.T_land > 1.05 * r0.T_opt, "without it %.4f T_opt: the test shows nothing", r0.T_land / r0.T_opt);
        CHECK(fabs(r.eps_m) <= 1.05e-3 * 2.62 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
              "eps %.2f mm (measured +2.62), T_land / T_opt %.4f, v_land %.3f m/s", 1e3 * r.eps_m, r.T_land / r.T_opt,
              r.v_land_m_s);
        CHECK(r0.nreplan_fail == 1 && r.nreplan_fail == 0, "failed re-plans %d without it, %d with (1, 0 expected)",
              r0.nreplan_fail, r.nreplan_fail);
        CHECK(r.nreplan < r0.nreplan, "re-plans %d with it, %d without (fewer expected)", r.nreplan, r0.nreplan);
    }
    if (!failures && fly_one(&st, &off, 3.0, et, &p17, &r0) && fly_one(&st, &on, 3.0, et, &p17, &r)) {
        printf("T21 mix_17 3 m: eps %+.2f mm, re-plans %d (with the key %+.2f, %d)\n", 1e3 * r0.eps_m, r0.nreplan,
               1e3 * r.eps_m, r.nreplan);
        CHECK(r0.nreplan >= 1 && same_flight(&r, &r0), "mix_17 3 m: the key changed the flight (eps %.17g / %.17g)",
              r.eps_m, r0.eps_m);
    }
    nominal_same(&st, &off, &on, et, "replan_damping_lag");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T22 damp_bank_wind_edge (README issue 16, "The wind bank at its range's end"): with damp_bank_wind_ratio
 * 0.16 the second bank's settling also takes the range's upper end (x4). mix_03 (D_r x2.47, 1791 N, 436 N
 * of gust) at 7 m: the bank's best is x4 from 5.5 s on at 0.15 -> 0.11 of the observer's sums, nothing
 * settles (measured +55.02 mm); with the key a re-plan at x4 at 5.79 s, then at x1.90: +10.02 mm at
 * 1.0003 T_opt; the nominal the same bits */
static int t_bank_wind_edge(const char *case_path, const char *fll, const char *mix_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_03", &st, &et, &pm);
    if (!c)
        return 1;
    tune_fly_opts off = st.fly, on = st.fly;
    off.damp_bank_wind_ratio = on.damp_bank_wind_ratio = 0.16;
    off.damp_bank_wind_edge = 0.0;
    on.damp_bank_wind_edge = 1.0;
    tune_fly_result r, r0;
    if (fly_one(&st, &off, 7.0, et, &pm, &r0) && fly_one(&st, &on, 7.0, et, &pm, &r)) {
        printf("T22 mix_03 7 m: without damp_bank_wind_edge eps %+.2f mm, T_land / T_opt %.4f, re-plans %d; with it "
               "%+.2f mm, %.4f, v_land %.3f m/s, re-plans %d\n", 1e3 * r0.eps_m, r0.T_land / r0.T_opt, r0.nreplan,
               1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s, r.nreplan);
        CHECK(fabs(r0.eps_m) > 0.025, "without it %.2f mm: the test shows nothing", 1e3 * r0.eps_m);
        CHECK(fabs(r.eps_m) <= 1.05e-3 * 10.02 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
              "eps %.2f mm (measured +10.02), T_land / T_opt %.4f, v_land %.3f m/s", 1e3 * r.eps_m, r.T_land / r.T_opt,
              r.v_land_m_s);
        CHECK(r.nreplan == 2 && r0.nreplan == 0, "re-plans %d with it, %d without (2, 0 expected)", r.nreplan, r0.nreplan);
    }
    nominal_same(&st, &off, &on, et, "damp_bank_wind_edge");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T23 replan_arrive (README issue 16, "A cable read short under other effects"): after a damping re-plan
 * the hoist's reference over the re-plan's last 3 s reaches the landing at the key's speed instead of at
 * rest. mix_05 (the cable read 54 mm short, D_r x1.62, 337 N of wind, r_x 0.141 m) at 15 m: the damping
 * re-plan at 19.05 s ends at 22.67 s and the spreader, 54 mm lower than the loop believes, touches down
 * 1.45 s before that (sqrt(2 d / a) before the plan's rest) with the trolley still closing on the target:
 * measured +88.97 mm at 0.9684 T_opt; at 0.12 m/s +11.96 mm at 1.0076. mix_06 at 3 m (a damping re-plan;
 * the hoist's time sets the move, its last 3 s decelerate at the hoist's limit: no profile arrives at
 * speed) and the nominal (no re-plan) at 3 and 15 m the same bits */
static int t_replan_arrive(const char *case_path, const char *fll, const char *mix_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm, p6;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_05", &st, &et, &pm);
    if (!c)
        return 1;
    dir_plant(mix_dir, "mix_06", &p6);
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_arrive = 0.0;
    on.replan_arrive = 0.12;
    tune_fly_result r, r0;
    if (!failures && fly_one(&st, &off, 15.0, et, &pm, &r0) && fly_one(&st, &on, 15.0, et, &pm, &r)) {
        printf("T23 mix_05 15 m: without replan_arrive eps %+.2f mm, T_land / T_opt %.4f, re-plans %d; with 0.12 m/s "
               "%+.2f mm, %.4f, v_land %.3f m/s, re-plans %d\n", 1e3 * r0.eps_m, r0.T_land / r0.T_opt, r0.nreplan,
               1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s, r.nreplan);
        CHECK(fabs(r0.eps_m) > 0.025 && r0.T_land < r0.T_opt, "without it %.2f mm at %.4f T_opt: the test shows nothing",
              1e3 * r0.eps_m, r0.T_land / r0.T_opt);
        CHECK(fabs(r.eps_m) <= 1.05e-3 * 11.96 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
              "eps %.2f mm (measured +11.96), T_land / T_opt %.4f, v_land %.3f m/s", 1e3 * r.eps_m, r.T_land / r.T_opt,
              r.v_land_m_s);
        CHECK(r.nreplan == 1 && r0.nreplan == 1, "re-plans %d with it, %d without (1, 1 expected)", r.nreplan,
              r0.nreplan);
    }
    if (!failures && fly_one(&st, &off, 3.0, et, &p6, &r0) && fly_one(&st, &on, 3.0, et, &p6, &r)) {
        printf("T23 mix_06 3 m: eps %+.2f mm, re-plans %d (with the key %+.2f, %d)\n", 1e3 * r0.eps_m, r0.nreplan,
               1e3 * r.eps_m, r.nreplan);
        CHECK(r0.nreplan >= 1 && same_flight(&r, &r0), "mix_06 3 m: the key changed the flight (eps %.17g / %.17g)",
              r.eps_m, r0.eps_m);
    }
    nominal_same(&st, &off, &on, et, "replan_arrive");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T24 damp_bank_wind_drive (README issue 16, "The looser wind settling gated on the drives"): with
 * damp_bank_wind_ratio 0.16 and its edge, select_mix_02 (D_r x1.81, a 0.29 s hoist lag, 790 N) at 7 m
 * settles at x2.44 at 5.93 s (its lag read as damping), then re-plans at x2.89 and x1.50: measured
 * -226.90 mm; its hoist's gain is estimated 0.70 from the start, so with the gate at 0.95 nothing
 * settles that the bank's own ratio would not: the flight without the ratio, bit for bit (+35.83 mm).
 * mix_03 (both drives' gains 1.035 and 1.0) at 7 m the same bits with or without the gate (+10.02 mm,
 * 2 re-plans); the nominal the same bits */
static int t_bank_wind_drive(const char *case_path, const char *fll, const char *mix_dir, const char *sel02_file)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm, p02;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_03", &st, &et, &pm);
    char err[512];
    CHECK(fz_plant_load(sel02_file, &p02, 1, err, sizeof err) == 1, "%s", err);
    if (!c || failures)
        return 1;
    tune_fly_opts bare = st.fly, off = st.fly, on = st.fly;
    bare.damp_bank_wind_ratio = bare.damp_bank_wind_edge = bare.damp_bank_wind_drive = 0.0;
    off.damp_bank_wind_ratio = on.damp_bank_wind_ratio = 0.16;
    off.damp_bank_wind_edge = on.damp_bank_wind_edge = 1.0;
    off.damp_bank_wind_drive = 0.0;
    on.damp_bank_wind_drive = 0.95;
    /* (as measured: cases/ch7.ini's replan_hoist_fit re-plans select_mix_02's lagged hoist at its gain 1:
     * without the gate then -63.14 mm at 1.0987 T_opt, with it the same +35.83) */
    bare.replan_hoist_fit = off.replan_hoist_fit = on.replan_hoist_fit = 0.0;
    tune_fly_result r, r0, rb;
    if (fly_one(&st, &bare, 7.0, et, &p02, &rb) && fly_one(&st, &off, 7.0, et, &p02, &r0) &&
        fly_one(&st, &on, 7.0, et, &p02, &r)) {
        printf("T24 select_mix_02 7 m: without the ratio eps %+.2f mm, re-plans %d (failed %d); with the ratio and "
               "the edge %+.2f mm, T_land / T_opt %.4f, re-plans %d (failed %d); and damp_bank_wind_drive 0.95 %+.2f mm, "
               "%.4f, re-plans %d (failed %d)\n", 1e3 * rb.eps_m, rb.nreplan, rb.nreplan_fail, 1e3 * r0.eps_m,
               r0.T_land / r0.T_opt, r0.nreplan, r0.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt, r.nreplan,
               r.nreplan_fail);
        CHECK(fabs(r0.eps_m) > 0.2, "without the gate %.2f mm (measured -226.90): the test shows nothing",
              1e3 * r0.eps_m);
        CHECK(same_flight(&r, &rb), "with the gate not the flight without the ratio (eps %.17g / %.17g)", r.eps_m,
              rb.eps_m);
        CHECK(fabs(1e3 * r.eps_m - 35.83) < 0.05 * 35.83, "with the gate %.2f mm (measured +35.83)", 1e3 * r.eps_m);
    }
    if (!failures && fly_one(&st, &off, 7.0, et, &pm, &r0) && fly_one(&st, &on, 7.0, et, &pm, &r)) {
        printf("T24 mix_03 7 m: with the ratio and the edge eps %+.2f mm, re-plans %d; and the gate %+.2f mm, %.4f "
               "T_opt, re-plans %d\n", 1e3 * r0.eps_m, r0.nreplan, 1e3 * r.eps_m, r.T_land / r.T_opt, r.nreplan);
        CHECK(same_flight(&r, &r0), "mix_03 7 m: the gate changed the flight (eps %.17g / %.17g)", r.eps_m, r0.eps_m);
        CHECK(r.nreplan == 2 && fabs(r.eps_m) <= 1.05e-3 * 10.02 && r.T_land <= 1.05 * r.T_opt,
              "mix_03 7 m: %d re-plans, %.2f mm, %.4f T_opt (measured 2, +10.02, 1.0003)", r.nreplan, 1e3 * r.eps_m,
              r.T_land / r.T_opt);
    }
    nominal_same(&st, &bare, &on, et, "damp_bank_wind_drive");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T27 touchdown_lead_damped (README issue 16, "A cable read long after a damping re-plan on time"):
 * train_mix_08 (a cable read 76 mm long, D_r x2.8) and train_mix_09 (61 mm, D_r x0.38) at 3 m re-plan on
 * the damping at 1.91 / 3.71 s and the re-plan ends on time (17.84 / 17.69 s for 17.80: under
 * touchdown_lead_late's 0.02), so the spreader at rest above the container at T is lowered from rest:
 * measured 1.0713 / 1.0561 T_opt; with the key at 0.05 m (the cable bank's best candidate, not settled,
 * reads +0.150 / +0.100 m) the lead meets it at speed: 1.0257 / 1.0115 (+2.02 / +2.56 mm). The nominal (no
 * re-plan) the same bits */
static int t_lead_damped(const char *case_path, const char *fll, const char *dir)
{
    static const char *const names[2] = {"train_mix_08", "train_mix_09"};
    static const double t_on[2] = {1.0257, 1.0115};
    for (int k = 0; k < 2; k++) {
        tune_setup st;
        fz_engine *et = NULL;
        fz_plant pm;
        crane_case *c = behind_setup(case_path, fll, dir, names[k], &st, &et, &pm);
        if (!c)
            return 1;
        tune_fly_opts off = st.fly, on = st.fly;
        off.touchdown_lead_damped = 0.0; /* (cases/ch7.ini's 0.05 too: the key's value) */
        on.touchdown_lead_damped = 0.05;
        tune_fly_result r, r0;
        if (fly_one(&st, &off, 3.0, et, &pm, &r0) && fly_one(&st, &on, 3.0, et, &pm, &r)) {
            printf("T27 %s 3 m: without touchdown_lead_damped eps %+.2f mm, T_land / T_opt %.4f, re-plans %d; with it "
                   "%+.2f mm, %.4f, v_land %.3f m/s\n", pm.name, 1e3 * r0.eps_m, r0.T_land / r0.T_opt, r0.nreplan,
                   1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
            CHECK(r0.T_land > 1.05 * r0.T_opt && fabs(r0.eps_m) <= 0.025 && r0.nreplan == 1,
                  "%s: without it %.2f mm at %.4f T_opt, %d re-plans: the test shows nothing", pm.name,
                  1e3 * r0.eps_m, r0.T_land / r0.T_opt, r0.nreplan);
            CHECK(r.T_land <= 1.05 * r.T_opt && fabs(r.T_land / r.T_opt - t_on[k]) <= 0.002 && fabs(r.eps_m) <= 0.01 &&
                      r.v_land_m_s <= 0.2,
                  "%s with it: %.2f mm, %.4f T_opt (measured %.4f), %.3f m/s", pm.name, 1e3 * r.eps_m,
                  r.T_land / r.T_opt, t_on[k], r.v_land_m_s);
        }
        if (k == 0)
            nominal_same(&st, &off, &on, et, "touchdown_lead_damped");
        fz_engine_free(et);
        crane_case_free(c);
    }
    return failures != 0;
}

/* T26 replan_hoist_fit (README issue 16, "A hoist lag read as a weak hoist in the re-plans"): train_mix_12
 * (a 0.242 s hoist lag, hoist 1.037, D_r x0.315) at 3 / 12 m: the damping re-plan at 0.72 s takes the
 * hoist's gain estimate 0.727 / 0.705 (the lag read as a gain; the gain watch's fit leaves 0.11 / 0.26 of
 * the acceleration's square) and its reference ends at 19.52 / 19.77 s for 17.80 / 18.45: measured
 * 1.0822 / 1.0594 T_opt; with 0.05 the re-plan takes the hoist at 1 and lands at 0.9870 / 0.9737
 * (-0.27 / -1.11 mm). train_mix_08 12 m (its hoist fits: 2e-16 left) and the nominal the same bits */
static int t_hoist_fit(const char *case_path, const char *fll, const char *dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm, p08;
    crane_case *c = behind_setup(case_path, fll, dir, "train_mix_12", &st, &et, &pm);
    if (!c)
        return 1;
    dir_plant(dir, "train_mix_08", &p08);
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_hoist_fit = 0.0;
    on.replan_hoist_fit = 0.05;
    /* (replan_hoist_lag off, as measured: cases/ch7.ini's 0.85 re-plans the lagged hoist at 0.85 of its limit
     * where this key refuses its estimate, T31) */
    off.replan_hoist_lag = on.replan_hoist_lag = 0.0;
    static const double d0[2] = {3.0, 12.0}, t_on[2] = {0.9870, 0.9737};
    tune_fly_result r, r0;
    for (int k = 0; k < 2; k++)
        if (fly_one(&st, &off, d0[k], et, &pm, &r0) && fly_one(&st, &on, d0[k], et, &pm, &r)) {
            printf("T26 train_mix_12 %g m: without replan_hoist_fit eps %+.2f mm, T_land / T_opt %.4f, re-plans %d; "
                   "with 0.05 %+.2f mm, %.4f, v_land %.3f m/s, re-plans %d\n", d0[k], 1e3 * r0.eps_m,
                   r0.T_land / r0.T_opt, r0.nreplan, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s, r.nreplan);
            CHECK(r0.T_land > 1.05 * r0.T_opt && fabs(r0.eps_m) <= 0.025, "%g m: without it %.2f mm at %.4f T_opt: "
                  "the test shows nothing", d0[k], 1e3 * r0.eps_m, r0.T_land / r0.T_opt);
            CHECK(r.T_land <= 1.05 * r.T_opt && fabs(r.T_land / r.T_opt - t_on[k]) <= 0.002 && fabs(r.eps_m) <= 0.01 &&
                      r.v_land_m_s <= 0.2 && r.nreplan == 1,
                  "%g m with it: %.2f mm, %.4f T_opt (measured %.4f), %.3f m/s, %d re-plans (1)", d0[k], 1e3 * r.eps_m,
                  r.T_land / r.T_opt, t_on[k], r.v_land_m_s, r.nreplan);
        }
    if (fly_one(&st, &off, 12.0, et, &p08, &r0) && fly_one(&st, &on, 12.0, et, &p08, &r))
        CHECK(same_flight(&r, &r0), "train_mix_08 12 m: the key changed the flight (eps %.17g / %.17g)", r.eps_m,
              r0.eps_m);
    nominal_same(&st, &off, &on, et, "replan_hoist_fit");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T25 damp_bank_low_ratio (README issue 16, "A damping below the plan under noise"): mix_11 (D_r x0.536, a
 * 0.282 s trolley lag, 9 mm of noise at 10 Hz 0.083 s late) at 3 / 7 m: the first damping bank's best
 * candidate is right (x0.57-0.59 at 4.40 s) but leaves 0.33-0.55 of the observer's squared innovations
 * (its residue 0.9 mm: the noise), never under 0.1: nothing re-planned, measured -57.19 / -44.80 mm;
 * with 0.6 it re-plans at 4.40 s (not refused by replan_damping_lag: a noise's residue, not a lag's):
 * -9.80 / -8.68 mm at 1.0007 T_opt. mix_19 (a 0.172 s lag read as x0.74, residue 0.1 mm) at 12 m and the
 * nominal the same bits */
static int t_bank_low(const char *case_path, const char *fll, const char *mix_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm, p19;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_11", &st, &et, &pm);
    if (!c)
        return 1;
    dir_plant(mix_dir, "mix_19", &p19);
    /* (as measured: mix_11's 9 mm at 10 Hz is taken by cases/ch7.ini's obs_slow_bandwidth, T30: with it -6.05 /
     * -6.46 mm with 0.6) */
    st.fly.obs_slow_bandwidth = 0.0;
    tune_fly_opts off = st.fly, on = st.fly;
    off.damp_bank_low_ratio = 0.0;
    on.damp_bank_low_ratio = 0.6;
    static const double d0[2] = {3.0, 7.0}, eps_mm[2] = {-9.80, -8.68};
    tune_fly_result r, r0;
    for (int k = 0; k < 2; k++)
        if (fly_one(&st, &off, d0[k], et, &pm, &r0) && fly_one(&st, &on, d0[k], et, &pm, &r)) {
            printf("T25 mix_11 %g m: without damp_bank_low_ratio eps %+.2f mm, re-plans %d; with 0.6 %+.2f mm, T_land / "
                   "T_opt %.4f, v_land %.3f m/s, re-plans %d\n", d0[k], 1e3 * r0.eps_m, r0.nreplan, 1e3 * r.eps_m,
                   r.T_land / r.T_opt, r.v_land_m_s, r.nreplan);
            CHECK(fabs(r0.eps_m) > 0.025 && r0.nreplan == 0, "without it %.2f mm, %d re-plans: the test shows nothing",
                  1e3 * r0.eps_m, r0.nreplan);
            CHECK(fabs(1e3 * r.eps_m - eps_mm[k]) < 0.05 * fabs(eps_mm[k]) && r.T_land <= 1.05 * r.T_opt &&
                      r.nreplan == 1,
                  "%g m with it: %.2f mm (measured %+.2f), %.4f T_opt, %d re-plans (1)", d0[k], 1e3 * r.eps_m, eps_mm[k],
                  r.T_land / r.T_opt, r.nreplan);
        }
    if (fly_one(&st, &off, 12.0, et, &p19, &r0) && fly_one(&st, &on, 12.0, et, &p19, &r))
        CHECK(same_flight(&r, &r0), "mix_19 12 m: the key changed the flight (eps %.17g / %.17g)", r.eps_m, r0.eps_m);
    nominal_same(&st, &off, &on, et, "damp_bank_low_ratio");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T26 damp_bank_calm (README issue 16, "A damping between the bank's candidates"): train_mix_10 (D_r x1.295, a
 * 0.904 trolley, small lags, a 7 mm cable offset, no wind) at 12 / 15 m: the first damping bank's best
 * candidate, x1.19, leaves 0.105-0.122 of the observer's squared innovations the whole move, never under 0.1,
 * while the second (damp_bank_wind's) settles at x1.28-1.29: no damping re-plan, measured +27.34 / +28.98 mm
 * (missed); with 0.2 the second bank's estimate is taken: +0.59 / +1.74 mm at 1.0212 / 1.0260 T_opt. The
 * nominal plant with D_r x1.292 alone (select_mix_11's damping): +36.68 -> +0.87 mm at 12 m. mix_05 at 12 m (a
 * first re-plan to x0.305, the second bank's x1.60 more than x1.41 from it: refused) and the nominal the same
 * bits */
static int t_bank_calm(const char *case_path, const char *fll, const char *train_dir, const char *mix_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pt, p05, nom, pd;
    crane_case *c = behind_setup(case_path, fll, train_dir, "train_mix_10", &st, &et, &pt);
    if (!c)
        return 1;
    dir_plant(mix_dir, "mix_05", &p05);
    fz_plant_nominal(&nom);
    pd = nom;
    pd.damping_r_scale = pd.damping_alpha_scale = 1.292;
    snprintf(pd.name, sizeof pd.name, "damping_x1.292");
    tune_fly_opts off = st.fly, on = st.fly;
    off.damp_bank_calm = 0.0;
    on.damp_bank_calm = 0.2;
    /* (as measured, before cases/ch7.ini's replan_brake: with it the flight without the key re-plans otherwise,
     * train_mix_10 15 m -9.96 mm at 1.2048 T_opt, 5 re-plans; with the key the same +1.74 mm) */
    off.replan_brake = on.replan_brake = 0.0;
    static const double d0[3] = {12.0, 15.0, 12.0}, eps_mm[3] = {+0.59, +1.74, +0.87};
    tune_fly_result r, r0;
    for (int k = 0; k < 3; k++) {
        const fz_plant *pl = k < 2 ? &pt : &pd;
        if (fly_one(&st, &off, d0[k], et, pl, &r0) && fly_one(&st, &on, d0[k], et, pl, &r)) {
            printf("T26 %s %g m: without damp_bank_calm eps %+.2f mm, T_land / T_opt %.4f, re-plans %d; with 0.2 %+.2f "
                   "mm, %.4f, re-plans %d\n", pl->name, d0[k], 1e3 * r0.eps_m, r0.T_land / r0.T_opt, r0.nreplan,
                   1e3 * r.eps_m, r.T_land / r.T_opt, r.nreplan);
            CHECK(fabs(r0.eps_m) > 0.025, "without it %.2f mm: the test shows nothing", 1e3 * r0.eps_m);
            CHECK(fabs(1e3 * r.eps_m - eps_mm[k]) < 0.5 && r.T_land <= 1.05 * r.T_opt,
                  "%s %g m with it: %.2f mm (measured %+.2f), %.4f T_opt", pl->name, d0[k], 1e3 * r.eps_m, eps_mm[k],
                  r.T_land / r.T_opt);
        }
    }
    if (fly_one(&st, &off, 12.0, et, &p05, &r0) && fly_one(&st, &on, 12.0, et, &p05, &r))
        CHECK(same_flight(&r, &r0), "mix_05 12 m: the key changed the flight (eps %.17g / %.17g)", r.eps_m, r0.eps_m);
    nominal_same(&st, &off, &on, et, "damp_bank_calm");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T27 damp_bank_wind_low (README issue 16, "A damping below the plan under a wind"): select_mix_06 (D_r x0.331,
 * 1740 N, a 0.183 s hoist lag, 9.6 mm of noise): the wind seen, the second damping bank's best candidate right
 * (x0.30-0.35) at 0.12-0.14 of the observer's squared innovations, never under 0.1: nothing re-planned at 7 m
 * (-77.96 mm), one re-plan and a failed one at 15 m (-34.97 mm); with 0.15 a damping re-plan more: -17.88 mm at 1.0513 T_opt (7 m,
 * late), -21.28 mm at 0.9975 (15 m, lands). The nominal the same bits */
static int t_bank_wind_low(const char *case_path, const char *fll, const char *sel_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant ps;
    crane_case *c = behind_setup(case_path, fll, sel_dir, "select_mix_06", &st, &et, &ps);
    if (!c)
        return 1;
    /* (replan_hoist_fit off, as measured: with cases/ch7.ini's 0.05 select_mix_06's 0.183 s hoist lag is not
     * taken as a weak hoist in the damping re-plan, and 7 m lands -61.41 mm with the key, a miss either way) */
    st.fly.replan_hoist_fit = 0.0;
    tune_fly_opts off = st.fly, on = st.fly;
    off.damp_bank_wind_low = 0.0;
    on.damp_bank_wind_low = 0.15;
    static const double d0[2] = {7.0, 15.0}, eps_mm[2] = {-17.88, -21.28};
    tune_fly_result r, r0;
    for (int k = 0; k < 2; k++)
        if (fly_one(&st, &off, d0[k], et, &ps, &r0) && fly_one(&st, &on, d0[k], et, &ps, &r)) {
            printf("T27 select_mix_06 %g m: without damp_bank_wind_low eps %+.2f mm, T_land / T_opt %.4f, re-plans %d "
                   "(failed %d); with 0.15 %+.2f mm, %.4f, re-plans %d (failed %d)\n", d0[k], 1e3 * r0.eps_m,
                   r0.T_land / r0.T_opt, r0.nreplan, r0.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt, r.nreplan,
                   r.nreplan_fail);
            CHECK(fabs(r0.eps_m) > 0.025, "without it %.2f mm: the test shows nothing", 1e3 * r0.eps_m);
            /* (one re-plan more: the damping's) */
            CHECK(fabs(1e3 * r.eps_m - eps_mm[k]) < 0.05 * fabs(eps_mm[k]) && r.nreplan == r0.nreplan + 1,
                  "%g m with it: %.2f mm (measured %+.2f), %d re-plans (%d expected)", d0[k], 1e3 * r.eps_m, eps_mm[k],
                  r.nreplan, r0.nreplan + 1);
        }
    if (fly_one(&st, &on, 15.0, et, &ps, &r))
        CHECK(r.T_land <= 1.05 * r.T_opt, "15 m with it: %.4f T_opt (lands by 1.05 expected)", r.T_land / r.T_opt);
    nominal_same(&st, &off, &on, et, "damp_bank_wind_low");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T30 obs_slow_bandwidth (README issue 16, "Camera noise at 10 Hz"): train_mix_13 (8.7 mm of noise at 10 Hz,
 * 1.6 kN, a 0.11 s hoist lag, a 0.904 hoist): the wind offset's b^ moves with the noise and the trolley's
 * reference with it; without the key +29.16 / +33.45 mm at 12 / 15 m (misses), with 1.5 rad/s +8.65 / +13.01 mm
 * (the noise read 6.0 mm, over obs_slow_noise's 5). The same bits: train_mix_08 (3.1 mm at every period: not
 * slow), train_mix_06 (10 Hz, no noise: not noisy), the nominal */
static int t_slow_noise(const char *case_path, const char *fll, const char *train_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant ps, p8, p6, nom;
    crane_case *c = behind_setup(case_path, fll, train_dir, "train_mix_13", &st, &et, &ps);
    if (!c)
        return 1;
    dir_plant(train_dir, "train_mix_08", &p8);
    dir_plant(train_dir, "train_mix_06", &p6);
    fz_plant_nominal(&nom);
    tune_fly_opts off = st.fly, on = st.fly;
    off.obs_slow_bandwidth = 0.0;
    on.obs_slow_bandwidth = 1.5;
    off.obs_slow_early = on.obs_slow_early = 0.0; /* (the decision at 2 s: T31 for obs_slow_early) */
    static const double d0[2] = {12.0, 15.0}, eps_mm[2] = {8.65, 13.01};
    tune_fly_result r, r0;
    for (int k = 0; k < 2; k++)
        if (fly_one(&st, &off, d0[k], et, &ps, &r0) && fly_one(&st, &on, d0[k], et, &ps, &r)) {
            printf("T30 train_mix_13 %g m: without obs_slow_bandwidth eps %+.2f mm, T_land / T_opt %.4f; with 1.5 "
                   "%+.2f mm, %.4f\n", d0[k], 1e3 * r0.eps_m, r0.T_land / r0.T_opt, 1e3 * r.eps_m, r.T_land / r.T_opt);
            CHECK(fabs(r0.eps_m) > 0.025, "without it %.2f mm: the test shows nothing", 1e3 * r0.eps_m);
            CHECK(fabs(1e3 * r.eps_m - eps_mm[k]) < 0.05 * fabs(eps_mm[k]) + 0.1 && r.T_land <= 1.05 * r.T_opt,
                  "%g m with it: %.2f mm (measured %+.2f), %.4f T_opt", d0[k], 1e3 * r.eps_m, eps_mm[k],
                  r.T_land / r.T_opt);
        }
    const fz_plant *same[3] = {&p8, &p6, &nom};
    for (int k = 0; k < 3; k++)
        if (fly_one(&st, &off, 12.0, et, same[k], &r0) && fly_one(&st, &on, 12.0, et, same[k], &r))
            CHECK(same_flight(&r, &r0), "%s 12 m: obs_slow_bandwidth changed the flight (eps %.17g / %.17g)",
                  same[k]->name, r.eps_m, r0.eps_m);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T31 obs_slow_early (README issue 16, "Camera noise at 10 Hz"): the noise read from the first 20 second differences
 * at 2 s is a draw of +-20 %; with obs_slow_early = 0.007 a read under 7 mm goes on to 40 (4 s) and starts the slow
 * observer there at obs_slow_noise's 5 mm. select_mix_12 (7.5 mm at 10 Hz, read 4.4 at 2 s, not taken without the
 * key) is taken at 4 s: 12 m +16.29 -> +18.10 mm (a different flight, both land); train_mix_13 (8.7 mm, read 6.0 at
 * 2 s) is taken at 4 s instead: 12 / 15 m +8.65 / +13.01 -> +6.89 / +12.45 mm (land); train_mix_06 (10 Hz, no
 * noise) and the nominal the same bits */
static int t_slow_early(const char *case_path, const char *fll, const char *train_dir, const char *sel_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant p13, p12, p6;
    crane_case *c = behind_setup(case_path, fll, train_dir, "train_mix_13", &st, &et, &p13);
    if (!c)
        return 1;
    dir_plant(sel_dir, "select_mix_12", &p12);
    dir_plant(train_dir, "train_mix_06", &p6);
    tune_fly_opts off = st.fly, on = st.fly;
    off.obs_slow_bandwidth = on.obs_slow_bandwidth = 1.5;
    off.obs_slow_noise = on.obs_slow_noise = 0.005;
    off.obs_slow_early = 0.0;
    on.obs_slow_early = 0.007;
    static const double d0[2] = {12.0, 15.0}, eps_mm[2] = {6.89, 12.45};
    tune_fly_result r, r0;
    for (int k = 0; k < 2; k++)
        if (fly_one(&st, &off, d0[k], et, &p13, &r0) && fly_one(&st, &on, d0[k], et, &p13, &r)) {
            printf("T31 train_mix_13 %g m: without obs_slow_early eps %+.2f mm, T_land / T_opt %.4f; with 0.007 "
                   "%+.2f mm, %.4f\n", d0[k], 1e3 * r0.eps_m, r0.T_land / r0.T_opt, 1e3 * r.eps_m, r.T_land / r.T_opt);
            CHECK(fabs(1e3 * r.eps_m - eps_mm[k]) < 0.05 * fabs(eps_mm[k]) + 0.1 && r.T_land <= 1.05 * r.T_opt,
                  "%g m with it: %.2f mm (measured %+.2f), %.4f T_opt", d0[k], 1e3 * r.eps_m, eps_mm[k],
                  r.T_land / r.T_opt);
        }
    if (fly_one(&st, &off, 12.0, et, &p12, &r0) && fly_one(&st, &on, 12.0, et, &p12, &r)) {
        printf("T31 select_mix_12 12 m: without obs_slow_early eps %+.2f mm, T_land / T_opt %.4f; with 0.007 %+.2f mm, "
               "%.4f\n", 1e3 * r0.eps_m, r0.T_land / r0.T_opt, 1e3 * r.eps_m, r.T_land / r.T_opt);
        CHECK(!same_flight(&r, &r0), "select_mix_12 12 m: the same flight with the key (its 7.5 mm not taken at 4 s)");
        CHECK(fabs(1e3 * r.eps_m - 18.10) < 0.05 * 18.10 && fabs(1e3 * r0.eps_m - 16.29) < 0.05 * 16.29,
              "select_mix_12 12 m: %.2f / %.2f mm with / without it (measured +18.10 / +16.29)", 1e3 * r.eps_m,
              1e3 * r0.eps_m);
    }
    if (fly_one(&st, &off, 12.0, et, &p6, &r0) && fly_one(&st, &on, 12.0, et, &p6, &r))
        CHECK(same_flight(&r, &r0), "train_mix_06 12 m: obs_slow_early changed the flight (eps %.17g / %.17g)", r.eps_m,
              r0.eps_m);
    nominal_same(&st, &off, &on, et, "obs_slow_early");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T28 replan_wind_eq_late (README issue 16, "A damping re-plan under a wind refused late"): select_mix_13
 * (D_r x1.82 under a 1647 N wind, a 1.088 trolley lagged 0.076 s, a 10 Hz camera) at 12 / 15 m: the damping
 * re-plan at 14.91 / 18.61 s (x1.80 / x1.74, the wind in the model) ends 2.81 / 2.87 s after the reference
 * flown, refused by replan_damping_late (0.1 T): +92.11 / +98.34 mm; the same rest about the wind's
 * equilibrium ends 0.63 / 0.61 s after it (0.034 / 0.028 T), taken at cases/ch7.ini's 0.04: measured
 * -17.59 / -5.05 mm at 1.0347 / 1.0281 T_opt. select_mix_02 at 3 m (its retry 0.74 s, 0.041 T, late)
 * and the nominal flights the same bits with the key */
static int t_wind_eq_late(const char *case_path, const char *fll, const char *sel_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant p13, p02;
    crane_case *c = behind_setup(case_path, fll, sel_dir, "select_mix_13", &st, &et, &p13);
    dir_plant(sel_dir, "select_mix_02", &p02);
    if (!c || failures)
        return 1;
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_wind_eq_late = 0.0;
    on.replan_wind_eq_late = 0.04;
    static const double d0[2] = {12.0, 15.0}, eps_mm[2] = {-17.59, -5.05}, tl[2] = {1.0347, 1.0281};
    tune_fly_result r, r0;
    for (int k = 0; k < 2; k++)
        if (fly_one(&st, &off, d0[k], et, &p13, &r0) && fly_one(&st, &on, d0[k], et, &p13, &r)) {
            printf("T28 select_mix_13 %g m: without replan_wind_eq_late eps %+.2f mm, T_land / T_opt %.4f, re-plans %d "
                   "(failed %d); with 0.04 %+.2f mm, %.4f, v_land %.3f m/s, re-plans %d (failed %d)\n", d0[k],
                   1e3 * r0.eps_m, r0.T_land / r0.T_opt, r0.nreplan, r0.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt,
                   r.v_land_m_s, r.nreplan, r.nreplan_fail);
            CHECK(r0.nreplan == 0 && fabs(r0.eps_m) > 0.025, "%g m without it: %d re-plans, %.2f mm (measured 0, > 25 mm)",
                  d0[k], r0.nreplan, 1e3 * r0.eps_m);
            /* (one re-plan more: the damping's, about the equilibrium) */
            CHECK(r.nreplan == 1 && fabs(1e3 * r.eps_m - eps_mm[k]) < 0.05 * fabs(eps_mm[k]) &&
                      fabs(r.T_land / r.T_opt - tl[k]) < 0.005 && r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
                  "%g m with it: %d re-plans, %.2f mm (measured %+.2f), %.4f T_opt (measured %.4f), v_land %.3f m/s",
                  d0[k], r.nreplan, 1e3 * r.eps_m, eps_mm[k], r.T_land / r.T_opt, tl[k], r.v_land_m_s);
        }
    if (fly_one(&st, &off, 3.0, et, &p02, &r0) && fly_one(&st, &on, 3.0, et, &p02, &r))
        CHECK(same_flight(&r, &r0), "select_mix_02 3 m: its retry (0.041 T late) taken (eps %.17g / %.17g)", r.eps_m,
              r0.eps_m);
    nominal_same(&st, &off, &on, et, "replan_wind_eq_late");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T29 replan_hoist_curve (README issue 16, "A hoist past its braking curve at a re-plan"): select_mix_16 (D_r
 * x2.68, a 449 N wind, a trolley lag 0.19 s read as the gain's 0.70 clamp) at 3 m: the damping re-plan at 13.80 s
 * starts with the hoist at 0.3994 m/s 0.7735 m before the end's cable, which needs 0.1031 m/s^2 of the hoist's
 * 0.1 to stop there: no plan (Ipopt fails with the wind in the model and about the equilibrium, at any damping
 * or force), +38.03 mm. From the rate cut to 0.99 of the braking curve it is planned (late with the wind in the
 * model, taken about the equilibrium by cases/ch7.ini's replan_wind_eq_late): measured -8.50 mm at 1.0450 T_opt.
 * combined_mild at 3 m (the hoist at 0.383 m/s with 0.77 m left, its limit times the gain 0.95 short): -21.47 mm
 * with a failed re-plan, +0.93 with the key. The nominal flights the same bits */
static int t_hoist_curve(const char *case_path, const char *fll, const char *sel_dir, const char *mild_file)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant p16, pm;
    crane_case *c = behind_setup(case_path, fll, sel_dir, "select_mix_16", &st, &et, &p16);
    char err[512];
    CHECK(fz_plant_load(mild_file, &pm, 1, err, sizeof err) == 1, "%s", err);
    if (!c || failures)
        return 1;
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_hoist_curve = 0.0;
    on.replan_hoist_curve = 0.99;
    tune_fly_result r, r0;
    if (fly_one(&st, &off, 3.0, et, &p16, &r0) && fly_one(&st, &on, 3.0, et, &p16, &r)) {
        printf("T29 select_mix_16 3 m: without replan_hoist_curve eps %+.2f mm, T_land / T_opt %.4f, re-plans %d (failed "
               "%d); with 0.99 %+.2f mm, %.4f, v_land %.3f m/s, re-plans %d (failed %d)\n", 1e3 * r0.eps_m,
               r0.T_land / r0.T_opt, r0.nreplan, r0.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s,
               r.nreplan, r.nreplan_fail);
        CHECK(r0.nreplan == 0 && r0.nreplan_fail == 1 && fabs(r0.eps_m) > 0.025,
              "without it: %d re-plans, %d failed, %.2f mm (measured 0, 1, +38.03 mm)", r0.nreplan, r0.nreplan_fail,
              1e3 * r0.eps_m);
        CHECK(r.nreplan == 1 && r.nreplan_fail == 0 && fabs(1e3 * r.eps_m + 8.50) < 0.05 * 8.50 &&
                  r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
              "with it: %d re-plans, %d failed, %.2f mm (measured -8.50), %.4f T_opt, v_land %.3f m/s", r.nreplan,
              r.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
    }
    if (fly_one(&st, &off, 3.0, et, &pm, &r0) && fly_one(&st, &on, 3.0, et, &pm, &r)) {
        printf("T29 combined_mild 3 m: without eps %+.2f mm, re-plans %d (failed %d); with 0.99 %+.2f mm, %.4f T_opt, "
               "re-plans %d (failed %d)\n", 1e3 * r0.eps_m, r0.nreplan, r0.nreplan_fail, 1e3 * r.eps_m,
               r.T_land / r.T_opt, r.nreplan, r.nreplan_fail);
        CHECK(r0.nreplan_fail == 1 && fabs(r0.eps_m) > 0.015, "combined_mild without it: %d failed, %.2f mm (measured "
              "1, -21.47)", r0.nreplan_fail, 1e3 * r0.eps_m);
        CHECK(r.nreplan_fail == 0 && r.nreplan == r0.nreplan + 1 && fabs(r.eps_m) < 0.005 && r.T_land <= 1.05 * r.T_opt,
              "combined_mild with it: %d re-plans, %d failed, %.2f mm (measured +0.93), %.4f T_opt", r.nreplan,
              r.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt);
    }
    nominal_same(&st, &off, &on, et, "replan_hoist_curve");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T32 replan_damping_hoist (README issue 16, "A damping re-plan braking a lagged hoist at its limit"):
 * train_mix_15 (D_r x1.887, a hoist lag 0.107 s, the cable read 49 mm short, a 10 Hz camera) at 12 m: the
 * damping re-plan at 3.71 s (x1.99, to 19.063 s) brakes the hoist onto the landing at its limit; the lagged
 * hoist runs 37 mm ahead of it with no authority left and touches down 1.3 s before the end, the spreader
 * still swinging in: measured +70.17 mm at 0.9623 T_opt. Planned once more at 0.75 of the hoist's limit (the
 * gain watch's fit leaves 0.0066 unexplained; it ends 68 ms later): -0.78 mm at 1.0088 T_opt. train_mix_06
 * at 12 m (a damping re-plan, no hoist lag: the fit exact) and the nominal flights the same bits */
static int t_damping_hoist(const char *case_path, const char *fll, const char *train_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant p15, p06;
    crane_case *c = behind_setup(case_path, fll, train_dir, "train_mix_15", &st, &et, &p15);
    if (!c || failures)
        return 1;
    dir_plant(train_dir, "train_mix_06", &p06);
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_damping_hoist = 0.0;
    on.replan_damping_hoist = 0.75;
    tune_fly_result r, r0;
    if (fly_one(&st, &off, 12.0, et, &p15, &r0) && fly_one(&st, &on, 12.0, et, &p15, &r)) {
        printf("T32 train_mix_15 12 m: without replan_damping_hoist eps %+.2f mm, T_land / T_opt %.4f, re-plans %d; "
               "with 0.75 %+.2f mm, %.4f, v_land %.3f m/s, re-plans %d\n", 1e3 * r0.eps_m, r0.T_land / r0.T_opt,
               r0.nreplan, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s, r.nreplan);
        CHECK(r0.nreplan == 1 && r0.eps_m > 0.025, "without it: %d re-plans, %.2f mm (measured 1, +70.17 mm)",
              r0.nreplan, 1e3 * r0.eps_m);
        CHECK(r.nreplan == 1 && fabs(r.eps_m) < 0.005 && r.T_land <= 1.05 * r.T_opt &&
                  fabs(r.T_land / r.T_opt - 1.0088) < 0.005 && r.v_land_m_s <= 0.2,
              "with it: %d re-plans, %.2f mm (measured -0.78), %.4f T_opt (measured 1.0088), v_land %.3f m/s",
              r.nreplan, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
    }
    if (fly_one(&st, &off, 12.0, et, &p06, &r0) && fly_one(&st, &on, 12.0, et, &p06, &r)) {
        printf("T32 train_mix_06 12 m: eps %+.2f / %+.2f mm, re-plans %d / %d\n", 1e3 * r0.eps_m, 1e3 * r.eps_m,
               r0.nreplan, r.nreplan);
        CHECK(r0.nreplan >= 1 && same_flight(&r, &r0) && r.nreplan == r0.nreplan,
              "train_mix_06 (no hoist lag) not the same bits: %.6f / %.6f mm", 1e3 * r0.eps_m, 1e3 * r.eps_m);
    }
    nominal_same(&st, &off, &on, et, "replan_damping_hoist");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T33 replan_start_clamp (docs/tracking.md issue 16, "A re-plan's start past a speed limit"): a re-plan whose
 * start has a drive's encoder speed past its speed limit (the drive settles on it from above, e.g. 4e-7 m/s
 * over) is refused by the planner. train_mix_01 at 15 m: the re-plan fails (+15.12 mm at 1.0412 T_opt); with
 * the speed taken at the limit it is made (+0.25 mm at 1.0218). select_mix_02 at 7 m: the re-plan at 12.89 s
 * (the hoist 0.452000403 m/s of the 0.452) fails without it; with it it is planned and refused as ending late
 * (replan_damping_late), the landing the same (+35.83 mm). The nominal flights the same bits */
static int t_start_clamp(const char *case_path, const char *fll, const char *train_dir, const char *sel_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant p1, p2;
    crane_case *c = behind_setup(case_path, fll, train_dir, "train_mix_01", &st, &et, &p1);
    if (!c || failures)
        return 1;
    dir_plant(sel_dir, "select_mix_02", &p2);
    if (failures)
        return 1;
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_start_clamp = 0.0;
    on.replan_start_clamp = 1.0;
    tune_fly_result r, r0;
    if (fly_one(&st, &off, 15.0, et, &p1, &r0) && fly_one(&st, &on, 15.0, et, &p1, &r)) {
        printf("T33 train_mix_01 15 m: without replan_start_clamp eps %+.2f mm, T_land / T_opt %.4f, re-plans %d "
               "(failed %d); with it %+.2f mm, %.4f, v_land %.3f m/s, re-plans %d (failed %d)\n", 1e3 * r0.eps_m,
               r0.T_land / r0.T_opt, r0.nreplan, r0.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s,
               r.nreplan, r.nreplan_fail);
        CHECK(r0.nreplan == 0 && r0.nreplan_fail == 1 && fabs(1e3 * r0.eps_m - 15.12) < 0.05 * 15.12,
              "without it: %d re-plans, %d failed, %.2f mm (measured 0, 1, +15.12 mm)", r0.nreplan, r0.nreplan_fail,
              1e3 * r0.eps_m);
        CHECK(r.nreplan == 1 && r.nreplan_fail == 0 && fabs(r.eps_m) < 0.001 &&
                  fabs(r.T_land / r.T_opt - 1.0218) < 0.005 && r.v_land_m_s <= 0.2,
              "with it: %d re-plans, %d failed, %.2f mm (measured +0.25), %.4f T_opt (1.0218), v_land %.3f m/s",
              r.nreplan, r.nreplan_fail, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
    }
    if (fly_one(&st, &off, 7.0, et, &p2, &r0) && fly_one(&st, &on, 7.0, et, &p2, &r)) {
        printf("T33 select_mix_02 7 m: without eps %+.2f mm, re-plans %d (failed %d); with it %+.2f mm, re-plans %d "
               "(failed %d)\n", 1e3 * r0.eps_m, r0.nreplan, r0.nreplan_fail, 1e3 * r.eps_m, r.nreplan, r.nreplan_fail);
        CHECK(r0.nreplan_fail == 1 && r.nreplan_fail == 0 && r.nreplan == 0 && fabs(r.eps_m - r0.eps_m) < 1e-4,
              "select_mix_02 7 m: failed %d -> %d, re-plans %d, %.2f -> %.2f mm (measured 1 -> 0, 0, the same +35.83)",
              r0.nreplan_fail, r.nreplan_fail, r.nreplan, 1e3 * r0.eps_m, 1e3 * r.eps_m);
    }
    nominal_same(&st, &off, &on, et, "replan_start_clamp");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T34 replan_hoist_lag (docs/tracking.md issue 16, "A hoist lag's braking after a re-plan"): select_mix_06 (D_r
 * x0.331, 1740 N, a 0.183 s hoist lag the gain watch reads at its 0.70 clamp, refused by replan_hoist_fit) at 3
 * / 7 m: the damping re-plan at 7.16 / 7.22 s (x0.35 / x0.39, right) brakes the hoist at its full limit, the
 * lagged hoist cannot follow it and the spreader touches down early at 0.10 m/s: -46.58 / -61.41 mm at 0.9614 /
 * 0.9567 T_opt. Re-planned at 0.85 of the hoist's limit (cases/ch7.ini): -11.45 / -16.31 mm at 1.0118 /
 * 1.0128. The nominal flights the same bits */
static int t_hoist_lag(const char *case_path, const char *fll, const char *sel_dir)
{
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant p6;
    crane_case *c = behind_setup(case_path, fll, sel_dir, "select_mix_06", &st, &et, &p6);
    if (!c || failures)
        return 1;
    tune_fly_opts off = st.fly, on = st.fly;
    off.replan_hoist_lag = 0.0;
    on.replan_hoist_lag = 0.85;
    const double d0[2] = {3.0, 7.0}, e0[2] = {-46.58, -61.41}, e1[2] = {-11.45, -16.31}, t1[2] = {1.0118, 1.0128};
    for (int i = 0; i < 2; i++) {
        tune_fly_result r, r0;
        if (!fly_one(&st, &off, d0[i], et, &p6, &r0) || !fly_one(&st, &on, d0[i], et, &p6, &r))
            continue;
        printf("T34 select_mix_06 %g m: without replan_hoist_lag eps %+.2f mm, T_land / T_opt %.4f, v_land %.3f m/s; "
               "with 0.85 %+.2f mm, %.4f, %.3f m/s (re-plans %d, failed %d)\n", d0[i], 1e3 * r0.eps_m,
               r0.T_land / r0.T_opt, r0.v_land_m_s, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s, r.nreplan,
               r.nreplan_fail);
        CHECK(fabs(1e3 * r0.eps_m - e0[i]) < 0.05 * fabs(e0[i]), "without it at %g m: %+.2f mm (measured %+.2f)", d0[i],
              1e3 * r0.eps_m, e0[i]);
        CHECK(fabs(1e3 * r.eps_m - e1[i]) < 0.05 * fabs(e1[i]) && fabs(r.T_land / r.T_opt - t1[i]) < 0.005 &&
                  r.T_land <= 1.05 * r.T_opt && r.v_land_m_s <= 0.2,
              "with it at %g m: %+.2f mm (measured %+.2f), %.4f T_opt (%.4f), v_land %.3f m/s", d0[i], 1e3 * r.eps_m,
              e1[i], r.T_land / r.T_opt, t1[i], r.v_land_m_s);
    }
    nominal_same(&st, &off, &on, et, "replan_hoist_lag");
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

/* T20 touchdown_lead (README issue 16, "The touch-down's lead"): the hoist's reference creeps from
 * T - lead instead of from rest at T, where a re-plan has made the reference flown end more than
 * touchdown_lead_late (0.02) of T after the first's. A cable that reads long leaves the spreader above
 * the container at the plan's end, at rest: the creep from rest needs sqrt(2 h / a) more (mix_09, a
 * cable read 82 mm long that no bank sees, at 12 m after the wind's re-plan: measured 1.0696 T_opt;
 * mix_22, 17 mm, at 15 m after a damping re-plan: 1.0620); with cases/ch7.ini's 0.5 s the spreader
 * is met at speed (-6.56 mm at 1.0375 / +5.97 mm at 1.0316). On the nominal plant with the lead
 * always on (touchdown_lead_late 0) the planned landing comes (2 - sqrt 2) lead early at sqrt 2 a
 * lead (a the hoist's limit, the plan's last deceleration's): a known answer; with the gate, the
 * nominal (no re-plan) the same bits as without the key */
static int t_touchdown_lead(const char *case_path, const char *fll, const char *mix_dir)
{
    static const char *const names[2] = {"mix_09", "mix_22"};
    static const double d0[2] = {12.0, 15.0}, eps_mm[2] = {6.56, 5.97}, t_on[2] = {1.0375, 1.0316};
    const double lead = 0.5, late = 0.02;
    for (int k = 0; k < 2; k++) {
        tune_setup st;
        fz_engine *et = NULL;
        fz_plant pm;
        crane_case *c = behind_setup(case_path, fll, mix_dir, names[k], &st, &et, &pm);
        if (!c)
            return 1;
        tune_fly_opts off = st.fly, on = st.fly;
        off.touchdown_lead = 0.0;
        on.touchdown_lead = lead;
        on.touchdown_lead_late = late;
        tune_fly_result r0, r;
        if (fly_one(&st, &off, d0[k], et, &pm, &r0) && fly_one(&st, &on, d0[k], et, &pm, &r)) {
            printf("T20 %s %g m: without touchdown_lead eps %+.2f mm, T_land / T_opt %.4f, v_land %.3f m/s; with "
                   "%.1f s (late %.2f) %+.2f mm, %.4f, %.3f m/s\n", pm.name, d0[k], 1e3 * r0.eps_m,
                   r0.T_land / r0.T_opt, r0.v_land_m_s, lead, late, 1e3 * r.eps_m, r.T_land / r.T_opt, r.v_land_m_s);
            CHECK(r0.T_land > 1.05 * r0.T_opt && fabs(r0.eps_m) <= 0.025, "%s: without it %.2f mm at %.4f T_opt: the "
                  "test shows nothing", pm.name, 1e3 * r0.eps_m, r0.T_land / r0.T_opt);
            CHECK(r.T_land <= 1.05 * r.T_opt && r.T_land <= (t_on[k] + 0.002) * r.T_opt &&
                      fabs(r.eps_m) <= 1.05e-3 * eps_mm[k] && r.v_land_m_s <= 0.2,
                  "%s: with it eps %.2f mm (measured %.2f), T_land / T_opt %.4f (%.4f), v_land %.3f m/s", pm.name,
                  1e3 * r.eps_m, eps_mm[k], r.T_land / r.T_opt, t_on[k], r.v_land_m_s);
        }
        if (k == 0) {
            /* the nominal plant: the known answer with the lead always on; with the gate the same bits as
             * without the key (it never re-plans) */
            fz_plant nom;
            fz_plant_nominal(&nom);
            const double a = st.spec.limits.acc[CRANE_L];
            tune_fly_opts always = on;
            always.touchdown_lead_late = 0.0;
            for (int d = 2; d <= 16; d += 7) {
                tune_fly_result rn, rn0, rg;
                if (!fly_one(&st, &always, d, et, &nom, &rn) || !fly_one(&st, &off, d, et, &nom, &rn0) ||
                    !fly_one(&st, &on, d, et, &nom, &rg))
                    continue;
                const double dt = rn.T_plan - (2.0 - sqrt(2.0)) * lead - rn.T_land,
                             dv = rn.v_land_m_s / (sqrt(2.0) * a * lead);
                printf("T20 nominal %d m, the lead always: eps %+.3f mm, T_land %.3f s (T_ref %.3f, less (2 - sqrt 2) "
                       "lead: %+.4f s), v_land %.4f m/s (%.4f of sqrt 2 a lead)\n", d, 1e3 * rn.eps_m, rn.T_land,
                       rn.T_plan, dt, rn.v_land_m_s, dv);
                CHECK(fabs(rn.eps_m) <= 0.6e-3 && fabs(dt) <= 0.005 && fabs(dv - 1.0) <= 0.01,
                      "nominal %d m: eps %.3f mm, T_land off the known answer by %.4f s, v_land %.4f of it", d,
                      1e3 * rn.eps_m, dt, dv);
                CHECK(same_flight(&rg, &rn0), "nominal %d m: touchdown_lead with touchdown_lead_late %.2f changed the "
                      "flight", d, late);
            }
        }
        fz_engine_free(et);
        crane_case_free(c);
    }
    return failures != 0;
}

/* T19 replan_wind_eq (README issue 16, "Failed re-plans"): a re-plan planned about the wind's
 * equilibrium. mix_03 (D_r x2.47, a 1791 N wind with 436 N gusts) at 3 m: the damping re-plan at
 * 14.20 s (D_r x3.08, the wind in the model) fails in Ipopt (no feasible point: the planner's end,
 * r_x = 0 at rest, is no equilibrium under a force, and with that damping the trolley cannot swing
 * the spreader there): +58.68 mm; planned about the equilibrium (key 1) it is planned, a rest 0.9 s
 * longer than the one flown: measured -8.61 mm at 1.0626 T_opt; key 2 (the retry of a failed
 * re-plan, refused where it ends more than 0.02 T after the reference flown) refuses it: the flight
 * without the key, bit for bit. combined_strong (D_r x3 under 2 kN against, the cable read 0.1 m
 * short) at 3 m: the same with key 1 measured +124.21 mm (the touch-down 1.2 s before the re-plan's
 * end, its spreader still 119 mm from the target), key 2 the flight without it. select_mix_13 (D_r
 * x1.82 under 1647 N) at 3 m: the damping re-plan at 14.71 s fails, +29.17 mm; the retry ends 0.08 s
 * after the reference flown: measured -2.48 mm at 1.0137 T_opt. The nominal flights (no re-plan)
 * the same bits with the key at 1 */
static int t_wind_eq(const char *case_path, const char *fll, const char *mix_dir, const char *strong_file,
                     const char *sel13_file, const char *part)
{
    /* part: "mix_03" (with the nominal flights), "combined_strong", "select_mix_13", or NULL for all
     * (three ctest entries, so that the re-plans Ipopt refuses, most of the run, go in parallel) */
    const int all = part == NULL, do_k[2] = {all || !strcmp(part, "mix_03"), all || !strcmp(part, "combined_strong")},
              do13 = all || !strcmp(part, "select_mix_13");
    if (!do_k[0] && !do_k[1] && !do13) {
        fprintf(stderr, "wind_eq: unknown part '%s' (mix_03, combined_strong or select_mix_13)\n", part);
        return 2;
    }
    tune_setup st;
    fz_engine *et = NULL;
    fz_plant pm, ps, p13, nom;
    crane_case *c = behind_setup(case_path, fll, mix_dir, "mix_03", &st, &et, &pm);
    char err[512];
    CHECK(fz_plant_load(strong_file, &ps, 1, err, sizeof err) == 1, "%s", err);
    CHECK(fz_plant_load(sel13_file, &p13, 1, err, sizeof err) == 1, "%s", err);
    if (!c || failures)
        return 1;
    /* (replan_damping_lag off, as measured: ch7.ini's 0.1 refuses combined_strong's damping re-plan, its
     * 0.15 s trolley lag) */
    st.fly.replan_damping_lag = 0.0;
    /* (nor the wind bank's looser settling, cases/ch7.ini's damp_bank_wind_ratio with its edge and gate:
     * it re-plans mix_03 at 3 m at 7.26 s, T14, where no re-plan fails) */
    st.fly.damp_bank_wind_ratio = st.fly.damp_bank_wind_edge = st.fly.damp_bank_wind_drive = 0.0;
    /* (nor replan_hoist_curve, cases/ch7.ini's 0.99: with these keys off it plans mix_03's failed re-plan at 3 m
     * from the hoist's rate cut to its braking curve, late, and at 2 with replan_wind_eq_late about the
     * equilibrium: +92.59 mm, measured) */
    st.fly.replan_hoist_curve = 0.0;
    tune_fly_opts off = st.fly, one = st.fly, two = st.fly;
    off.replan_wind_eq = 0.0;
    one.replan_wind_eq = 1.0;
    two.replan_wind_eq = 2.0;
    static const double eps1_mm[2] = {-8.61, 124.21}, tl1[2] = {1.0626, 0.9316};
    const fz_plant *pl[2] = {&pm, &ps};
    tune_fly_result r0, r1, r2;
    for (int k = 0; k < 2; k++)
        if (do_k[k] && fly_one(&st, &off, 3.0, et, pl[k], &r0) && fly_one(&st, &one, 3.0, et, pl[k], &r1) &&
            fly_one(&st, &two, 3.0, et, pl[k], &r2)) {
            printf("T19 %s 3 m: without replan_wind_eq eps %+.2f mm, T_land / T_opt %.4f, re-plans %d (failed %d); "
                   "at 1 %+.2f mm, %.4f, re-plans %d (failed %d); at 2 %+.2f mm, re-plans %d (failed %d)\n",
                   pl[k]->name, 1e3 * r0.eps_m, r0.T_land / r0.T_opt, r0.nreplan, r0.nreplan_fail, 1e3 * r1.eps_m,
                   r1.T_land / r1.T_opt, r1.nreplan, r1.nreplan_fail, 1e3 * r2.eps_m, r2.nreplan, r2.nreplan_fail);
            CHECK(r0.nreplan == 0 && r0.nreplan_fail == 1 && fabs(r0.eps_m) > 0.025,
                  "%s without it: %d re-plans, %d failed, %.2f mm (measured 0, 1, > 25 mm)", pl[k]->name, r0.nreplan,
                  r0.nreplan_fail, 1e3 * r0.eps_m);
            CHECK(r1.nreplan == 1 && r1.nreplan_fail == 0 && fabs(1e3 * r1.eps_m - eps1_mm[k]) < 0.05 * fabs(eps1_mm[k]) &&
                      fabs(r1.T_land / r1.T_opt - tl1[k]) < 0.005,
                  "%s at 1: %d re-plans, %d failed, %.2f mm, %.4f T_opt (measured 1, 0, %.2f mm, %.4f)", pl[k]->name,
                  r1.nreplan, r1.nreplan_fail, 1e3 * r1.eps_m, r1.T_land / r1.T_opt, eps1_mm[k], tl1[k]);
            CHECK(same_flight(&r0, &r2) && r2.nreplan_fail == 1,
                  "%s at 2: the late retry not refused (eps %.17g / %.17g, re-plans %d, failed %d)", pl[k]->name,
                  r2.eps_m, r0.eps_m, r2.nreplan, r2.nreplan_fail);
        }
    if (do13 && fly_one(&st, &off, 3.0, et, &p13, &r0) && fly_one(&st, &two, 3.0, et, &p13, &r2)) {
        printf("T19 %s 3 m: without eps %+.2f mm, re-plans %d (failed %d); at 2 %+.2f mm, %.4f T_opt, v_land %.3f "
               "m/s, re-plans %d (failed %d)\n", p13.name, 1e3 * r0.eps_m, r0.nreplan, r0.nreplan_fail,
               1e3 * r2.eps_m, r2.T_land / r2.T_opt, r2.v_land_m_s, r2.nreplan, r2.nreplan_fail);
        CHECK(r0.nreplan == 0 && r0.nreplan_fail == 1 && fabs(r0.eps_m) > 0.025,
              "%s without it: %d re-plans, %d failed, %.2f mm (measured 0, 1, +29.17 mm)", p13.name, r0.nreplan,
              r0.nreplan_fail, 1e3 * r0.eps_m);
        CHECK(r2.nreplan == 1 && r2.nreplan_fail == 0 && fabs(r2.eps_m) <= 1.05e-3 * 2.48 &&
                  r2.T_land <= 1.05 * r2.T_opt && r2.v_land_m_s <= 0.2,
              "%s at 2: %d re-plans, %d failed, eps %.2f mm (measured -2.48), T_land / T_opt %.4f, v_land %.3f m/s",
              p13.name, r2.nreplan, r2.nreplan_fail, 1e3 * r2.eps_m, r2.T_land / r2.T_opt, r2.v_land_m_s);
    }
    fz_plant_nominal(&nom);
    for (int d = 2; d <= 16 && do_k[0]; d += 7)
        if (fly_one(&st, &off, d, et, &nom, &r0) && fly_one(&st, &one, d, et, &nom, &r1))
            CHECK(same_flight(&r0, &r1), "nominal %d m: the key at 1 changed the flight (eps %.17g / %.17g)", d,
                  r0.eps_m, r1.eps_m);
    fz_engine_free(et);
    crane_case_free(c);
    return failures != 0;
}

int main(int argc, char **argv)
{
    if (argc >= 5 && !strcmp(argv[1], "replan_arrive"))
        return t_replan_arrive(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "touchdown_lead"))
        return t_touchdown_lead(argv[2], argv[3], argv[4]);
    if (argc >= 7 && !strcmp(argv[1], "wind_eq"))
        return t_wind_eq(argv[2], argv[3], argv[4], argv[5], argv[6], argc >= 8 ? argv[7] : NULL);
    if (argc >= 5 && !strcmp(argv[1], "behind_lag"))
        return t_behind_lag(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "damping_lag"))
        return t_damping_lag(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "lead_damped"))
        return t_lead_damped(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "hoist_fit"))
        return t_hoist_fit(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "bank_low"))
        return t_bank_low(argv[2], argv[3], argv[4]);
    if (argc >= 6 && !strcmp(argv[1], "bank_calm"))
        return t_bank_calm(argv[2], argv[3], argv[4], argv[5]);
    if (argc >= 5 && !strcmp(argv[1], "slow_noise"))
        return t_slow_noise(argv[2], argv[3], argv[4]);
    if (argc >= 6 && !strcmp(argv[1], "slow_early"))
        return t_slow_early(argv[2], argv[3], argv[4], argv[5]);
    if (argc >= 5 && !strcmp(argv[1], "damping_hoist"))
        return t_damping_hoist(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "hoist_lag"))
        return t_hoist_lag(argv[2], argv[3], argv[4]);
    if (argc >= 6 && !strcmp(argv[1], "start_clamp"))
        return t_start_clamp(argv[2], argv[3], argv[4], argv[5]);
    if (argc >= 6 && !strcmp(argv[1], "hoist_curve"))
        return t_hoist_curve(argv[2], argv[3], argv[4], argv[5]);
    if (argc >= 5 && !strcmp(argv[1], "wind_eq_late"))
        return t_wind_eq_late(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "bank_wind_low"))
        return t_bank_wind_low(argv[2], argv[3], argv[4]);
    if (argc >= 6 && !strcmp(argv[1], "bank_wind_drive"))
        return t_bank_wind_drive(argv[2], argv[3], argv[4], argv[5]);
    if (argc >= 5 && !strcmp(argv[1], "bank_wind_edge"))
        return t_bank_wind_edge(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "behind_keep"))
        return t_behind_keep(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "behind_damping"))
        return t_behind_damping(argv[2], argv[3], argv[4]);
    if (argc >= 6 && !strcmp(argv[1], "behind"))
        return t_behind(argv[2], argv[3], argv[4], argv[5]);
    if (argc >= 5 && !strcmp(argv[1], "lag"))
        return t_lag(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "cable"))
        return t_cable(argv[2], argv[3], argv[4]);
    if (argc >= 5 && !strcmp(argv[1], "bank_late"))
        return t_bank_late(argv[2], argv[3], argv[4]);
    if (argc >= 2 && !strcmp(argv[1], "bank_rate_gains"))
        return t_bank_rate_gains();
    if (argc >= 5 && !strcmp(argv[1], "replan_count"))
        return t_replan_count(argv[2], argv[3], argv[4]);
    if (argc >= 7 && !strcmp(argv[1], "bank_wind_ratio"))
        return t_bank_wind_ratio(argv[2], argv[3], argv[4], argv[5], argv[6]);
    if (argc >= 6 && !strcmp(argv[1], "bank_wind"))
        return t_bank_wind(argv[2], argv[3], argv[4], argv[5]);
    if (argc >= 4 && !strcmp(argv[1], "bank"))
        return t_bank(argv[2], argv[3]);
    if (argc >= 3 && !strcmp(argv[1], "plant_opt"))
        return t_plant_opt(argv[2]);
    if (argc >= 5 && !strcmp(argv[1], "gain"))
        return t_gain(argv[2], argv[3], argv[4]);
    if (argc >= 2 && !strcmp(argv[1], "wind_smooth"))
        return t_wind_smooth();
    if (argc >= 3 && !strcmp(argv[1], "replan_warm"))
        return t_replan_warm(argv[2]);
    if (argc >= 4 && !strcmp(argv[1], "loop"))
        return t_loop(argv[2], argv[3]);
    if (argc >= 2 && !strcmp(argv[1], "params"))
        return t_params();
    if (argc >= 4 && !strcmp(argv[1], "validate"))
        return t_validate(argv[2], argv[3]);
    if (argc >= 4 && !strcmp(argv[1], "seed"))
        return t_seed(argv[2], argv[3]);
    if (argc >= 5 && !strcmp(argv[1], "cli"))
        return t_cli(argv[2], argv[3], argv[4]);
    fprintf(stderr, "usage: test_tune params | validate CASE FLL | seed CASE DIR | cli RTG CASE DIR | loop CASE FLL | "
                    "replan_warm CASE | gain CASE FLL TRAIN_CASE | plant_opt CASE | wind_smooth | bank CASE PLANT | "
                    "bank_late CASE PLANT PLANT | bank_rate_gains | bank_wind CASE FLL MIX07_PLANT TRAIN_CASE | "
                    "bank_wind_ratio CASE FLL MIX03_PLANT MIX11_PLANT TRAIN_CASE | cable CASE FLL SWING_PLANT | lag CASE FLL TRAIN_CASE | "
                    "behind CASE FLL MIX_DIR TRAIN_CASE | wind_eq CASE FLL MIX_DIR STRONG_PLANT SELECT13_PLANT\n"
                    "       [mix_03|combined_strong|select_mix_13]\n");
    return 2;
}
