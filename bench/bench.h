/* bench.h: the benchmark across the initial trolley distance D0 (public
 * header of bench/, prefix bench_; the module above the tuner).
 *
 * For each D0 of a case's move (thesis ch. 7 by default, cases/ch7.ini):
 * the rigid-body lower bound T_rigid, the time-optimal plan's T_opt, the
 * thesis controller's landing and the tuned tracking controller's landing
 * and largest deviation from its plan, all flown through the flight core
 * on the case's [plant]; and, over a list of plants (plant files, fuzzy.h),
 * the worst |eps| and the worst T_land / T_opt of the thesis, the untuned
 * and the tuned controller. The options of every flight are read once
 * from the case (tune_setup_from_case). Also the simulator's speed and the
 * gnuplot figures.
 *
 * Call order: bench_create -> bench_run -> bench_row / bench_plot ... ->
 * bench_free. Conventions as in every rtg module: 0 OK, negative failures,
 * the message kept on the handle (bench_error).
 */
#ifndef RTG_BENCH_H
#define RTG_BENCH_H

#include "crane.h"
#include "fuzzy.h"
#include "tune.h"

typedef enum bench_result {
    BENCH_OK = 0,
    BENCH_ERR_INPUT = -1, /* bad case, key, controller or plant file (exit 2) */
    BENCH_ERR_NOMEM = -2, /* out of memory (exit 1) */
    BENCH_ERR_PLOT = -3   /* the plots could not be drawn (exit 1; the table and CSV are complete) */
} bench_result;

#define BENCH_MAX_PLANTS 64

typedef struct bench_opts {
    const char *case_path;   /* the case (its [move] d0 is replaced by each D0) */
    int nset;
    const char *const *sets; /* --set overrides */
    const char *fis_tuned;   /* the tuned controller's FLL, or NULL: none */
    const char *plants;      /* plant file or list for the robustness columns, or NULL */
    int threads;             /* moves in parallel (>= 1) */
    int progress;            /* 0 none, 1 a line per move (stderr), 2 a terminal line */
} bench_opts;

/* A controller's flight of one move. */
typedef struct bench_flight {
    int run;                 /* flown (a failure to fly: see the row's err) */
    int landed, within;
    double T_land, eps, dev, v_land, u_land; /* s, m, m (tracking only), m/s, m/s */
    double T_ref;            /* the reference's T (tracking), s */
    double seconds;          /* wall time of the flight alone */
} bench_flight;

enum { BENCH_THESIS = 0, BENCH_UNTUNED = 1, BENCH_TUNED = 2, BENCH_NCTL = 3 };

/* A sampled trajectory, for the plots. */
typedef struct bench_trace {
    int n, cap;
    int oom;
    double *t, *xs, *zs, *vT, *vl;
} bench_trace;

typedef struct bench_row {
    double d0;
    int plan_ok;
    char plan_err[512];
    double T_rigid, T_opt, plan_s;
    bench_flight th, tu;            /* thesis and tuned controller on the case's plant */
    /* over the plant list, per controller (BENCH_THESIS, _UNTUNED, _TUNED; not flown: NaN) */
    double rob_eps[BENCH_NCTL];     /* worst |eps|, m */
    double rob_trel[BENCH_NCTL];    /* worst T_land / T_opt */
    int rob_miss[BENCH_NCTL];       /* flights that did not land within the tolerance */
    char err[1024];                 /* what went wrong on this row ("" when nothing) */
    bench_trace tr_plan, tr_th, tr_tu; /* traces (the shortest and longest D0, when plotting) */
    int want_traces;
} bench_row;

typedef struct bench bench;

/* Load and check the case, the controllers and the plants once, before any
 * work. NULL only when out of memory; check bench_status. */
bench *bench_create(const bench_opts *o);
void bench_free(bench *b);
bench_result bench_status(const bench *b);
const char *bench_error(const bench *b);
/* the settings read (for table notes and legends) */
const tune_setup *bench_setup(const bench *b);
int bench_nplants(const bench *b);
const fz_plant *bench_plant(const bench *b, int i);

/* Run the moves d0[0..n-1] on the option's threads; rows are owned by b
 * (bench_row). want_traces: record the shortest and the longest move for
 * the plots. Returns BENCH_OK (a move that fails is its row's business) or
 * a failure. *wall gets the wall time, *threads the workers that ran. */
bench_result bench_run(bench *b, const double *d0, int n, int want_traces, double *wall, int *threads);
const bench_row *bench_get_row(const bench *b, int i);
/* 1 when the row met every goal (planned; each controller flown landed within the tolerance). */
int bench_row_ok(const bench *b, const bench_row *r);

/* Simulation speed: thesis experiment 6 (cases_dir/exp6_all_motions.ini,
 * 50 s, rtol 1e-8, outputs every 0.5 s) with [sim] method = `method`
 * ("cvodes" or "erk") as a multiple of real time, median of 9 runs, into
 * *speed. BENCH_OK, or a failure (every run must complete) with the reason
 * in err and *speed NaN. */
bench_result bench_sim_speed(const char *cases_dir, const char *method, double *speed, char *err, size_t errlen);

/* Draw the PNG figures into dir with gnuplot: landing time and misalignment
 * against D0, the XZ paths and the speed profiles of the shortest and the
 * longest move, and with plants the worst |eps| and T_land/T_opt per D0.
 * Drawn in a temporary folder inside dir and renamed into place, signals
 * held meanwhile. BENCH_OK, BENCH_ERR_PLOT (gnuplot missing or failing,
 * message on b) or BENCH_ERR_NOMEM. files (may be NULL) gets a printable
 * list of the PNGs drawn. */
bench_result bench_plot(bench *b, const char *dir, char *files, size_t fileslen);

/* ---- the 3D table (issue 17) ---------------------------------------------
 * Every move of a moves file (the columns of `rtg batch`: d0, target_y,
 * gantry_d0, theta_v_end_deg, cable_start, cable_end, ...; plan_moves.h)
 * planned on the case's spec: T_rigid (the slowest driven axis alone,
 * bang-coast-bang at its limits, swing ignored), T_opt (the 3D time-optimal
 * plan, verified), T_seq (the axes one after another: the sum of every
 * driven axis's rigid time T_axis, a lower bound of any sequential move),
 * saved_pct = 100 (T_seq - T_opt) / T_seq, and the plan's residual sway
 * (amplitude over both directions), skew and misalignment; with a tracking
 * controller (bench3d_run_tuned) its flight of the plan on the case's
 * [plant] (tuner/track3d.c, tune_fly3d): T_land, the misalignment in X and
 * Y and the skew at touch-down, the 3D tracking deviation. */
typedef struct bench3d_row {
    char name[128];
    int lineno;                 /* of the moves file */
    int status, plan_ok;        /* plan_result of the solve; 1 when optimal */
    char err[512];
    double dist[CRANE_NU];      /* travel of each driven axis (m; rad for the yaw), 0 when still */
    double T_axis[CRANE_NU];    /* that axis's rigid time alone, s (0 when still) */
    double T_rigid, T_seq, T_opt, saved_pct; /* s, s, s, % */
    double sway, skew, mis;     /* m, rad, m (from the plan's verification re-flight) */
    double skew_wait;           /* s the plan waits for the damping of a skew nothing steers (0: none) */
    int iters;
    double plan_s;              /* wall time of the plan */
    /* the tracking controller's flight (bench3d_run_tuned; ctl_run 0: none) */
    int ctl_run, ctl_ok;        /* flown; the flight completed (landed or not) */
    int landed, within;         /* touched down; |eps_x|, |eps_y| <= landing tolerance and |skew| <= 0.24 deg */
    double T_land, eps_x, eps_y, skew_land, track_dev; /* s, m, m, rad, m */
    double fly_s;               /* wall time of the flight */
} bench3d_row;

/* 1 when the case (with the --set overrides) is a 3D move (plan_is_3d). */
int bench3d_case_is_3d(const char *case_path, int nset, const char *const *sets);
/* Plan every move of moves_path on the case, threads in parallel. BENCH_OK
 * with *rows (rtg_free them) and *n, or a failure with the reason in err
 * (bad case or moves file: BENCH_ERR_INPUT). A move that fails to plan is
 * its row's business. */
bench_result bench3d_run(const char *case_path, int nset, const char *const *sets, const char *moves_path,
                         int threads, bench3d_row **rows, int *n, double *wall, char *err, size_t errlen);
/* The same, every solved plan also flown by the tracking controller fll
 * (trolley and hoist; a tracking FLL, cases/tuned.fll) with fll_gantry for
 * the gantry and yaw channels (NULL: fll; cases/tuned3d.fll) on the case's
 * [plant] with its [tune] and [fuzzy] loop settings. A controller file that
 * does not load or is not a tracking controller: BENCH_ERR_INPUT. */
bench_result bench3d_run_tuned(const char *case_path, int nset, const char *const *sets, const char *moves_path,
                               const char *fll, const char *fll_gantry, int threads, bench3d_row **rows, int *n,
                               double *wall, char *err, size_t errlen);

#endif
