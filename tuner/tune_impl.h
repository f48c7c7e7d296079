/* tune_impl.h: private structures of tuner/ (not installed). */
#ifndef RTG_TUNE_IMPL_H
#define RTG_TUNE_IMPL_H

#include "tune.h"

/* Hoist creep after the plan's T (track.c): the plan ends at rest exactly on
 * the container top, a tangency the closed loop may just miss; the hoist
 * reference therefore goes on lowering at TUNE_CREEP_SPEED, reached at
 * TUNE_CREEP_ACC, until touch-down. */
#define TUNE_CREEP_SPEED 0.15 /* m/s */
#define TUNE_CREEP_ACC 0.1    /* m/s^2 */

struct tune_ref {
    plan_spec spec;     /* the plan's problem: crane, limits (the reference's, maybe reduced by a
                           plan margin), start state, target */
    crane_limits act;   /* the actuators' true limits: the loop saturates to these */
    double T_true;      /* time-optimal T at the true limits, s (NaN: not planned) */
    double T;           /* plan's final time, s */
    double d0;          /* trolley start - target, m */
    int nseg;           /* segments of equal duration tau */
    double tau;
    double *aT, *al;    /* [nseg] accelerations of trolley and hoist */
    double *xT, *vT, *l, *vl; /* [nseg + 1] states at the segment starts (closed form) */
    int ns;             /* dense samples of the swing */
    double *ts, *rx, *vrx; /* [ns] times (increasing), r_x, r_x' */
    double xs_T, zs_T;  /* planned spreader at T (held afterwards), global */
    int have_end;       /* xs_T, zs_T known */
};

/* The six tracking inputs and three outputs, by name. */
enum { TUNE_IN_EX, TUNE_IN_EV, TUNE_IN_ES, TUNE_IN_ESD, TUNE_IN_EL, TUNE_IN_EVL, TUNE_IN_N };
enum { TUNE_OUT_DT, TUNE_OUT_DS, TUNE_OUT_DL, TUNE_OUT_N };
extern const char *const tune_in_names[TUNE_IN_N];
extern const char *const tune_out_names[TUNE_OUT_N];

/* One engine parameter (fz_engine_get_params order) = peak `peak` of
 * variable `var`, or a constant (peak < 0: the range end `value`). */
typedef struct tune_pref {
    int var, peak;
    double value;
} tune_pref;

typedef struct tune_pvar {
    char name[128];
    double lo, hi;
    int K;           /* terms (peaks) */
    int z0;          /* first logit of this variable in z */
    int nz;          /* its free logits */
} tune_pvar;

struct tune_pmap {
    int symmetric;
    int nvar;
    tune_pvar *vars;
    int np;            /* engine parameters */
    tune_pref *refs;   /* [np] */
    int nz;
    double *peaks;     /* scratch [sum K] (not thread safe: tune_pmap_set uses a local buffer) */
    int npeaks;
    int *peak0;        /* [nvar] first peak of each variable in a flat peak array */
    char err[1024];
};

#endif
