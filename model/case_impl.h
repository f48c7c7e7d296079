/* case_impl.h: the case object (private to model/). */
#ifndef RTG_CASE_IMPL_H
#define RTG_CASE_IMPL_H

#include "crane.h"

typedef struct case_entry {
    const char *file; /* path of the case file, or "--set" */
    int line;         /* 1-based line in file, 0 for --set */
    char section[64];
    char key[64];
    char *value;
    int used;         /* read by some module */
    int prev;         /* index of the previous entry with this section.key, -1 */
} case_entry;

/* Measured motor positions replayed through a least-squares cubic B-spline
 * (GSL), one per motored coordinate present in the CSV. */
typedef struct case_motion case_motion;

struct crane_case {
    crane_result status;
    char err[2048];
    char *path;
    case_entry *e;
    int n, cap;
    int *ht;      /* hash of section.key -> index of its last entry (-1: empty) */
    int htcap;    /* a power of 2, more than twice n */
    char touched[16][64]; /* sections some module has read */
    int ntouched;

    crane_params params;
    crane_limits limits;
    double x0[CRANE_NX];
    crane_profile inputs[CRANE_NU];
    case_entry *input_entry[CRANE_NU];
    case_entry *motion_entry;
    double spline_dt;      /* knot spacing of the smoothing spline, s */
    case_motion *motion;
    crane_move move;
    crane_simopts sim;
    /* crane logs ([inputs] of motion files; rtg fit) */
    double noise[CRANE_NU + 4]; /* stated noise of each log column (motors, then x_s y_s z_s theta_s), 0: none */
    int clip;                   /* [inputs] clip: smooth more to keep the fitted motion within the limits */
    double file_from;           /* [inputs] file_from: log time of t = 0 (NaN: the first sample) */
    double cable_offset;        /* [inputs] cable_offset: log's l minus the true cable length, m */
};
#define CASE_NMEAS 4 /* measured spreader columns of a log: x_s y_s z_s theta_s */

void case_touch(crane_case *c, const char *section);
crane_result case_load_motion(crane_case *c);
void case_free_motion(crane_case *c);
/* Spline inputs at time t: for each motored coordinate with a spline,
 * have[i] = 1 and pos/vel/acc filled. Returns the time range in t0/t1. */
int case_motion_eval(const crane_case *c, double t, int have[CRANE_NU], double pos[CRANE_NU],
                     double vel[CRANE_NU], double acc[CRANE_NU]);
void case_motion_range(const crane_case *c, double *t0, double *t1);
/* times where the replayed motion switches (the log's end, the end of each
 * motor's braking) into sw (room for 1 + CRANE_NU); returns the count */
int case_motion_switches(const crane_case *c, double *sw);
/* the log of the motion file, simulation time: n rows, t[n], cols[k][n] for
 * k < CRANE_NU + CASE_NMEAS (NULL where the log has no such column). 0 if
 * the case has no motion file. */
/* the spline's breakpoints (the same for every column; simulation time)
 * into *out (rtg_free it); returns the count, 0 without a log, -1 out of memory */
int case_motion_breaks(const crane_case *c, double **out);
/* log time of the simulation's t = 0 */
double case_log_t0(const crane_case *c);
int case_log(const crane_case *c, size_t *n, const double **t, const double *const **cols);
/* acceleration of a piecewise profile on the piece that contains t (pieces
 * are [start, start + dur)), 0 after the last */
double case_profile_at(const crane_profile *pr, double t);
/* every input switch before sim.t_end, then t_end, sorted, into *out
 * (rtg_free it); returns the count, or -1 when out of memory */
int case_switch_times(const crane_case *c, double **out);

#endif
