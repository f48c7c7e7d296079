/* rtg bench [CASE] [--d0 LIST] [--fis tuned.fll] [--plants FILE] [--out bench.csv] [--plot DIR] [-j N] [--set ...]
 * rtg bench --moves3d MOVES [CASE] [--fis tuned.fll] [--fis-gantry tuned3d.fll] [--no-tuned] [--out b.csv] [-j N]
 *
 * The front end of the benchmark module (bench/bench.h): options, the
 * aligned table, the performance section, the bench CSV of
 * ../shared/interfaces.md (plus touch-down speeds, timings and, with
 * --plants, the robustness columns) and the plots. Exit 1 when a plan
 * fails, a controller does not land within the landing tolerance on the
 * case's plant (the table says which) or the plots cannot be drawn, 2 for
 * bad input. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "bench.h"
#include "rtg_cli.h"

#ifndef RTG_CASES_DIR
#define RTG_CASES_DIR "cases"
#endif

#define BENCH_MAX_MOVES 10000

static void fmt(char *buf, size_t n, double v, const char *f)
{
    if (isfinite(v))
        snprintf(buf, n, f, v);
    else if (isinf(v))
        snprintf(buf, n, "miss");
    else
        snprintf(buf, n, "-");
}

static int write_csv(const bench *b, int n, FILE *f)
{
    int rob = bench_nplants(b) > 0;
    fprintf(f, "d0,T_rigid,T_opt,T_thesis,eps_thesis,T_tuned,eps_tuned,track_dev_tuned,"
               "v_land_thesis,u_land_thesis,v_land_tuned,u_land_tuned,T_ref_tuned,plan_s,thesis_s,tuned_s");
    if (rob)
        fprintf(f, ",worst_eps_thesis,worst_trel_thesis,worst_eps_untuned,worst_trel_untuned,worst_eps_tuned,"
                   "worst_trel_tuned,misses_thesis,misses_untuned,misses_tuned");
    fputc('\n', f);
    for (int i = 0; i < n; i++) {
        const bench_row *r = bench_get_row(b, i);
        const bench_flight *th = &r->th, *tu = &r->tu;
        double v[16] = {r->d0, r->T_rigid, r->T_opt, th->landed ? th->T_land : NAN, th->landed ? th->eps : NAN,
                        tu->landed ? tu->T_land : NAN, tu->landed ? tu->eps : NAN, tu->run ? tu->dev : NAN,
                        th->landed ? th->v_land : NAN, th->landed ? th->u_land : NAN, tu->landed ? tu->v_land : NAN,
                        tu->landed ? tu->u_land : NAN, tu->T_ref, r->plan_s, th->seconds, tu->seconds};
        for (int k = 0; k < 16; k++)
            fprintf(f, k ? ",%.10g" : "%.10g", v[k]);
        if (rob) {
            for (int k = 0; k < BENCH_NCTL; k++)
                fprintf(f, ",%.10g,%.10g", r->rob_eps[k], r->rob_trel[k]);
            for (int k = 0; k < BENCH_NCTL; k++)
                fprintf(f, ",%d", r->rob_miss[k]);
        }
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}


/* The 3D table (issue 17): moves file, case, CSV; exit 1 when a plan fails. */
static const char *const axis3d[CRANE_NU] = {"dx_v", "dy_v", "dtheta_v_deg", "dx_T", "dl"};

static int write_csv3d(const bench3d_row *rows, int n, FILE *f)
{
    fprintf(f, "name,status");
    for (int q = 0; q < CRANE_NU; q++)
        fprintf(f, ",%s", axis3d[q]);
    fprintf(f, ",T_rigid,T_seq,T_opt,saved_pct,residual_sway_m,residual_skew_deg,misalignment_m,skew_wait_s,"
               "iterations,plan_s,message");
    int ctl = n > 0 && rows[0].ctl_run;
    if (ctl)
        fprintf(f, ",T_land_tuned,T_land_over_T_opt,eps_x_tuned_m,eps_y_tuned_m,skew_land_tuned_deg,track_dev_tuned_m,"
                   "within_tuned,fly_s");
    fputc('\n', f);
    for (int i = 0; i < n; i++) {
        const bench3d_row *r = &rows[i];
        fprintf(f, "\"%s\",%s", r->name, r->plan_ok ? "optimal" : plan_result_to_string((plan_result)r->status));
        for (int q = 0; q < CRANE_NU; q++)
            fprintf(f, ",%.10g", q == CRANE_THETA_V ? r->dist[q] * 180.0 / M_PI : r->dist[q]);
        double v[8] = {r->T_rigid, r->T_seq, r->T_opt, r->saved_pct, r->sway, r->skew * 180.0 / M_PI, r->mis,
                       r->skew_wait};
        for (int k = 0; k < 8; k++)
            fprintf(f, ",%.10g", v[k]);
        fprintf(f, ",%d,%.6g,\"", r->iters, r->plan_s);
        for (const char *c = r->err; *c; c++)
            fputs(*c == '"' ? "\"\"" : (char[2]){*c, 0}, f);
        fputs("\"", f);
        if (ctl) {
            double w[6] = {r->landed ? r->T_land : NAN, r->landed ? r->T_land / r->T_opt : NAN, r->eps_x, r->eps_y,
                           r->skew_land * 180.0 / M_PI, r->track_dev};
            for (int k = 0; k < 6; k++)
                fprintf(f, ",%.10g", w[k]);
            fprintf(f, ",%d,%.6g", r->within, r->fly_s);
        }
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}

static int cmd_bench3d(const char *case_path, const char *moves, int nset, const char *const *sets,
                       const char *out_path, int jobs, const char *fis, const char *fis_gantry)
{
    char err[2048] = "";
    rtg_out o = {0};
    if (out_path && rtg_out_open(&o, out_path, err, sizeof err))
        return rtg_fail(RTG_EXIT_USAGE, "bench: %s", err);
    bench3d_row *rows = NULL;
    int n = 0;
    double wall = 0;
    bench_result br = fis ? bench3d_run_tuned(case_path, nset, sets, moves, fis, fis_gantry, jobs, &rows, &n, &wall,
                                              err, sizeof err)
                          : bench3d_run(case_path, nset, sets, moves, jobs, &rows, &n, &wall, err, sizeof err);
    if (br != BENCH_OK) {
        if (out_path)
            rtg_out_abort(&o);
        return rtg_fail(br == BENCH_ERR_INPUT ? RTG_EXIT_USAGE : RTG_EXIT_FAIL, "bench: %s", err);
    }
    int failed = 0, waited = 0, missed = 0;
    double *tp = rtg_malloc((size_t)n * sizeof *tp);
    if (!tp) {
        rtg_free(rows);
        if (out_path)
            rtg_out_abort(&o);
        return rtg_fail(RTG_EXIT_FAIL, "bench: out of memory (nothing written)");
    }
    printf("rtg bench (3D): %s, moves %s\n", case_path, moves);
    if (fis)
        printf("tracking controller: %s (trolley, hoist), %s (gantry, yaw)\n", fis, fis_gantry ? fis_gantry : fis);
    printf("\n%-16s %7s %7s %7s %7s %7s | %8s %8s %8s %7s | %9s %9s %8s", "move", "dx_v", "dy_v", "dth_v", "dx_T",
           "dl", "T_rigid", "T_opt", "T_seq", "saved", "sway", "skew", "wait");
    if (fis)
        printf(" | %8s %6s %7s %7s %7s", "T_land", "/T_opt", "eps_x", "eps_y", "skew");
    printf("\n%-16s %7s %7s %7s %7s %7s | %8s %8s %8s %7s | %9s %9s %8s", "", "[m]", "[m]", "[deg]", "[m]", "[m]",
           "[s]", "[s]", "[s]", "[%]", "[mm]", "[deg]", "[s]");
    if (fis)
        printf(" | %8s %6s %7s %7s %7s", "[s]", "", "[mm]", "[mm]", "[deg]");
    printf("\n");
    for (int i = 0; i < n; i++) {
        const bench3d_row *r = &rows[i];
        char a[6][32];
        fmt(a[0], 32, r->T_opt, "%.3f");
        fmt(a[1], 32, r->saved_pct, "%.1f");
        fmt(a[2], 32, 1e3 * r->sway, "%.4f");
        fmt(a[3], 32, r->skew * 180.0 / M_PI, "%.4f");
        fmt(a[4], 32, r->skew_wait, "%.2f");
        printf("%-16s %7.2f %7.2f %7.2f %7.2f %7.2f | %8.3f %8s %8.3f %7s | %9s %9s %8s", r->name,
               r->dist[CRANE_X_V], r->dist[CRANE_Y_V], r->dist[CRANE_THETA_V] * 180.0 / M_PI, r->dist[CRANE_X_T],
               r->dist[CRANE_L], r->T_rigid, r->plan_ok ? a[0] : "-", r->T_seq, a[1], a[2], a[3],
               r->skew_wait > 0 ? a[4] : "-");
        if (fis) {
            char c[5][32];
            fmt(c[0], 32, r->landed ? r->T_land : NAN, "%.3f");
            fmt(c[1], 32, r->landed ? r->T_land / r->T_opt : NAN, "%.4f");
            fmt(c[2], 32, 1e3 * r->eps_x, "%+.2f");
            fmt(c[3], 32, 1e3 * r->eps_y, "%+.2f");
            fmt(c[4], 32, r->skew_land * 180.0 / M_PI, "%+.4f");
            printf(" | %8s %6s %7s %7s %7s", c[0], c[1], c[2], c[3], c[4]);
            if (r->plan_ok && !r->ctl_ok) {
                printf("  %s", r->err);
                missed = 1;
            } else if (r->plan_ok && !r->within) {
                printf("  %s", r->landed ? "missed" : "did not land");
                missed = 1;
            }
        }
        if (!r->plan_ok) {
            printf("  plan failed: %s", r->err);
            failed = 1;
        }
        if (r->skew_wait > 0)
            waited = 1;
        printf("\n");
        tp[i] = r->plan_s;
    }
    printf("\nT_rigid: the slowest driven axis alone (gantry X, Y, yaw, trolley, hoist), bang-coast-bang at its\n"
           "limits, swing ignored (a lower bound). T_opt: the 3D time-optimal plan, verified (sway-, skew-free at\n"
           "touch-down). T_seq: the axes one after another, the sum of every driven axis's rigid time (a lower\n"
           "bound of any sequential move, so 'saved' = (T_seq - T_opt) / T_seq is a lower bound of the time\n"
           "saved). sway: residual amplitude over both directions; skew: residual spreader yaw amplitude.\n");
    if (fis)
        printf("T_land, eps_x, eps_y, skew: the tracking controller's flight of the plan on the case's [plant]\n"
               "(tuner/track3d.c): touch-down time, x_c - x_s, y_c - y_s and theta_v + theta_s - theta_v,end at\n"
               "touch-down; 'missed': beyond move.landing_tolerance or 0.24 deg.\n");
    else
        printf("No controller columns (--no-tuned).\n");
    if (waited)
        printf("wait: the plan holds at the end for the damping of a skew no driven axis steers (rtg plan's note).\n");
    printf("\nperformance (%d move%s, wall %.2f s): plan time per move, median %.3f s\n", n, n == 1 ? "" : "s", wall,
           rtg_median(tp, n));
    rtg_free(tp);
    int code = failed || missed ? RTG_EXIT_FAIL : RTG_EXIT_OK;
    if (out_path) {
        write_csv3d(rows, n, o.f);
        if (rtg_out_commit(&o, err, sizeof err))
            code = rtg_fail(RTG_EXIT_FAIL, "bench: %s", err);
    }
    if (failed)
        fprintf(stderr, "rtg bench: some 3D moves did not plan (see the table)\n");
    if (missed)
        fprintf(stderr, "rtg bench: the tracking controller did not land every 3D move within the tolerances\n");
    rtg_free(rows);
    return code;
}

int cmd_bench(int argc, char **argv)
{
    const char *out_path = NULL, *plot_dir = NULL, *fis = NULL, *d0s = NULL, *jobs_s = NULL,
               *plants = NULL, *moves3d = NULL, *fis_gantry = NULL;
    int jobs = (int)sysconf(_SC_NPROCESSORS_ONLN), no_tuned = 0;
    const rtg_opt opts[] = {{"--out", NULL, &out_path, NULL},  {"--plot", NULL, &plot_dir, NULL},
                            {"--fis", NULL, &fis, NULL},       {"--no-tuned", NULL, NULL, &no_tuned},
                            {"--d0", NULL, &d0s, NULL},        {"--jobs", "-j", &jobs_s, NULL},
                            {"--plants", NULL, &plants, NULL}, {"--moves3d", NULL, &moves3d, NULL},
                            {"--fis-gantry", NULL, &fis_gantry, NULL}, {NULL, NULL, NULL, NULL}};
    rtg_args args;
    int rc0 = rtg_parse_args("bench", argc, argv, opts, 1, &args);
    if (rc0)
        return rc0;
    if (jobs_s && rtg_parse_jobs("bench", jobs_s, &jobs)) {
        rtg_args_free(&args);
        return RTG_EXIT_USAGE;
    }
    char default_case[4096], default_fis[4096], err[1024] = "";
    snprintf(default_case, sizeof default_case, "%s/ch7.ini", RTG_CASES_DIR);
    snprintf(default_fis, sizeof default_fis, "%s/tuned.fll", RTG_CASES_DIR);
    const char *case_path = args.npos ? args.pos[0] : default_case;
    /* the 3D table: --moves3d FILE (default case cases/plan_3d.ini), or a 3D
     * case (default moves cases/moves3d.csv) */
    if (moves3d || (args.npos && bench3d_case_is_3d(case_path, args.nset, (const char *const *)args.sets))) {
        char default3d[4096], moves3d_default[4096];
        snprintf(default3d, sizeof default3d, "%s/plan_3d.ini", RTG_CASES_DIR);
        snprintf(moves3d_default, sizeof moves3d_default, "%s/moves3d.csv", RTG_CASES_DIR);
        char default_fis3d[4096];
        snprintf(default_fis3d, sizeof default_fis3d, "%s/tuned3d.fll", RTG_CASES_DIR);
        /* the trolley and hoist of 3D moves: the 2D controller tuned without the damping re-plan
         * (cases/tuned_noreplan.fll; README, issue 17: the re-plan-trained cases/tuned.fll misses
         * 7 of the 777 plant checks in 3D against 1) */
        snprintf(default_fis, sizeof default_fis, "%s/tuned_noreplan.fll", RTG_CASES_DIR);
        if (!fis && !no_tuned && access(default_fis, R_OK) == 0)
            fis = default_fis;
        if (fis && !fis_gantry && !no_tuned && access(default_fis3d, R_OK) == 0)
            fis_gantry = default_fis3d;
        int code;
        if (d0s || plants || plot_dir || (no_tuned && (fis || fis_gantry)))
            code = rtg_fail(RTG_EXIT_USAGE, "bench: %s with the 3D table",
                            d0s ? "--d0 is not used (the moves file gives the moves)"
                                : plants ? "--plants is not used" : plot_dir ? "--plot is not drawn"
                                : "--no-tuned contradicts --fis/--fis-gantry");
        else if (fis_gantry && !fis)
            code = rtg_fail(RTG_EXIT_USAGE, "bench: --fis-gantry needs the trolley's controller (--fis)");
        else
            code = cmd_bench3d(args.npos ? case_path : default3d, moves3d ? moves3d : moves3d_default, args.nset,
                               (const char *const *)args.sets, out_path, jobs, no_tuned ? NULL : fis,
                               no_tuned ? NULL : fis_gantry);
        rtg_args_free(&args);
        return code;
    }
    if (!d0s)
        d0s = "2,4,6,8,10,12,14,16";
    if (!fis && !no_tuned && access(default_fis, R_OK) == 0)
        fis = default_fis;
    double *d0 = rtg_malloc(sizeof(double) * BENCH_MAX_MOVES);
    int n = d0 ? tune_parse_list(d0s, d0, BENCH_MAX_MOVES, err, sizeof err) : -1;
    if (n < 1) {
        rtg_free(d0);
        rtg_args_free(&args);
        return d0 ? rtg_fail(RTG_EXIT_USAGE, "bench: --d0: %s", err) : rtg_fail(RTG_EXIT_FAIL, "out of memory");
    }
    bench_opts bo = {case_path, args.nset, args.sets, fis, plants, jobs, isatty(2) ? 2 : 1};
    bench *b = bench_create(&bo);
    rtg_args_free(&args);
    if (!b || bench_status(b) != BENCH_OK) {
        int code = b && bench_status(b) == BENCH_ERR_INPUT ? RTG_EXIT_USAGE : RTG_EXIT_FAIL;
        rtg_fail(code, "bench: %s", b ? bench_error(b) : "out of memory");
        bench_free(b);
        rtg_free(d0);
        return code;
    }
    if (bench_setup(b)->spec.print_level > 0) {
        rtg_fail(RTG_EXIT_USAGE, "bench: [plan] print_level = %d would mix Ipopt's log into the table: give 0",
                 bench_setup(b)->spec.print_level);
        bench_free(b);
        rtg_free(d0);
        return RTG_EXIT_USAGE;
    }
    /* the CSV is opened (checked, made distinct from the inputs) before the work */
    rtg_out o = {0};
    if (out_path && rtg_out_open(&o, out_path, err, sizeof err)) {
        rtg_fail(RTG_EXIT_USAGE, "bench: %s", err);
        bench_free(b);
        rtg_free(d0);
        return RTG_EXIT_USAGE;
    }
    double wall = 0.0;
    int nth = 1;
    if (bench_run(b, d0, n, plot_dir != NULL, &wall, &nth) != BENCH_OK) {
        if (out_path)
            rtg_out_abort(&o);
        rtg_fail(RTG_EXIT_FAIL, "bench: %s", bench_error(b));
        bench_free(b);
        rtg_free(d0);
        return RTG_EXIT_FAIL;
    }
    const tune_setup *su = bench_setup(b);
    int np = bench_nplants(b);

    /* table */
    int failed = 0;
    printf("rtg bench: %s, D0 = %s m%s%s, plant %s\n\n", case_path, d0s, fis ? ", tuned controller " : "",
           fis ? fis : "", su->plant.name);
    printf("%6s %9s %9s | %9s %9s %8s | %9s %9s %9s %8s", "D0", "T_rigid", "T_opt", "T_thesis", "eps_th", "v_th",
           "T_tuned", "eps_tu", "dev_tu", "v_tu");
    if (np)
        printf(" | %8s %8s %8s %8s %8s %8s", "weps_th", "wrel_th", "weps_un", "wrel_un", "weps_tu", "wrel_tu");
    printf("\n%6s %9s %9s | %9s %9s %8s | %9s %9s %9s %8s", "[m]", "[s]", "[s]", "[s]", "[mm]", "[m/s]", "[s]",
           "[mm]", "[mm]", "[m/s]");
    if (np)
        printf(" | %8s %8s %8s %8s %8s %8s", "[mm]", "[1]", "[mm]", "[1]", "[mm]", "[1]");
    printf("\n");
    for (int i = 0; i < n; i++) {
        const bench_row *r = bench_get_row(b, i);
        char a[9][32];
        fmt(a[0], 32, r->T_rigid, "%.3f");
        fmt(a[1], 32, r->T_opt, "%.3f");
        fmt(a[2], 32, r->th.landed ? r->th.T_land : NAN, "%.3f");
        fmt(a[3], 32, r->th.landed ? 1e3 * r->th.eps : NAN, "%+.2f");
        fmt(a[4], 32, r->th.landed ? r->th.v_land : NAN, "%.3f");
        fmt(a[5], 32, r->tu.landed ? r->tu.T_land : NAN, "%.3f");
        fmt(a[6], 32, r->tu.landed ? 1e3 * r->tu.eps : NAN, "%+.2f");
        fmt(a[7], 32, r->tu.run ? 1e3 * r->tu.dev : NAN, "%.2f");
        fmt(a[8], 32, r->tu.landed ? r->tu.v_land : NAN, "%.3f");
        printf("%6g %9s %9s | %9s %9s %8s | %9s %9s %9s %8s", r->d0, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7],
               a[8]);
        if (np) {
            printf(" |");
            for (int k = 0; k < BENCH_NCTL; k++) {
                char e1[32], e2[32];
                fmt(e1, 32, 1e3 * r->rob_eps[k], "%.2f");
                fmt(e2, 32, r->rob_trel[k], "%.3f");
                printf(" %8s %8s", e1, e2);
            }
        }
        if (!r->plan_ok)
            printf("  plan failed: %s", r->plan_err);
        if (!r->th.within)
            printf("  thesis: %s", r->th.landed ? "outside the tolerance" : "did not land");
        if (fis && !r->tu.within)
            printf("  tuned: %s", r->tu.run ? (r->tu.landed ? "outside the tolerance" : "did not land") : "not run");
        if (r->err[0])
            printf("  (%s)", r->err);
        printf("\n");
        if (!bench_row_ok(b, r))
            failed = 1;
    }
    printf("\nT_rigid: trolley and hoist each bang-coast-bang at their limits, swing ignored (a lower bound).\n"
           "T_opt: time-optimal plan, sway-free at touch-down. eps = x_c - x_s at touch-down; v: vertical\n"
           "touch-down speed. The tuned controller flies ");
    if (su->plan_margin >= 1.0 && su->plan_margin_hoist >= 1.0)
        printf("the time-optimal plan");
    else
        printf("a plan made at [tune] plan_margin = %g of the trolley limits\n(and plan_margin_hoist = %g of the "
               "hoist's; its T is T_ref_tuned in the CSV)",
               su->plan_margin, su->plan_margin_hoist);
    printf("; dev_tu: the largest distance between\nits spreader and that plan's.\n");
    if (np) {
        printf("Robustness over %d plants (%s): worst |eps| (weps) and worst T_land / T_opt (wrel) of the thesis,\n"
               "the untuned (un) and the tuned (tu) controller; 'miss': a flight did not land.\n",
               np, plants);
    }

    /* performance */
    double *tp = rtg_malloc((size_t)n * sizeof *tp), *tt = rtg_malloc((size_t)n * sizeof *tt),
           *tu = rtg_malloc((size_t)n * sizeof *tu);
    int code = failed ? RTG_EXIT_FAIL : RTG_EXIT_OK;
    if (!tp || !tt || !tu) {
        rtg_free(tp);
        rtg_free(tt);
        rtg_free(tu);
        if (out_path)
            rtg_out_abort(&o);
        code = rtg_fail(RTG_EXIT_FAIL, "bench: out of memory (nothing written)");
        goto done;
    }
    int ntu = 0;
    for (int i = 0; i < n; i++) {
        const bench_row *r = bench_get_row(b, i);
        tp[i] = r->plan_s;
        tt[i] = r->th.seconds;
        if (r->tu.run)
            tu[ntu++] = r->tu.seconds;
    }
    double speed = NAN, speed_erk = NAN;
    if (bench_sim_speed(RTG_CASES_DIR, "cvodes", &speed, err, sizeof err) != BENCH_OK ||
        bench_sim_speed(RTG_CASES_DIR, "erk", &speed_erk, err, sizeof err) != BENCH_OK) {
        if (out_path)
            rtg_out_abort(&o);
        rtg_free(tp);
        rtg_free(tt);
        rtg_free(tu);
        code = rtg_fail(RTG_EXIT_FAIL, "bench: the simulator's speed could not be measured (nothing written): %s", err);
        goto done;
    }
    printf("\nperformance (medians over the moves, %d thread%s, wall %.2f s):\n", nth, nth == 1 ? "" : "s", wall);
    printf("  simulation, thesis experiment 6 (50 s, rtol 1e-8): CVODES %.0f x, [sim] method = erk %.0f x real time\n",
           speed, speed_erk);
    printf("  plan time per move:                 %.3f s\n", rtg_median(tp, n));
    printf("  closed loop, thesis controller:     %.2f ms\n", 1e3 * rtg_median(tt, n));
    if (ntu)
        printf("  closed loop, tuned controller:      %.2f ms\n", 1e3 * rtg_median(tu, ntu));
    rtg_free(tp);
    rtg_free(tt);
    rtg_free(tu);
    /* CSV */
    if (out_path) {
        write_csv(b, n, o.f);
        if (rtg_out_commit(&o, err, sizeof err))
            code = rtg_fail(RTG_EXIT_FAIL, "bench: %s", err);
    }
    if (plot_dir) {
        char files[4400];
        bench_result pr = bench_plot(b, plot_dir, files, sizeof files);
        if (pr != BENCH_OK)
            code = rtg_fail(RTG_EXIT_FAIL, "bench: %s (the table%s are complete)", bench_error(b),
                            out_path ? " and the CSV" : "");
        else
            printf("\nplots: %s\n", files);
    }
    if (failed)
        fprintf(stderr, "rtg bench: some moves did not reach their goal (see the table)\n");
done:
    bench_free(b);
    rtg_free(d0);
    return code;
}
