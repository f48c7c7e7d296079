/* fz_impl.h: the engine's private structures (fuzzy/ only). */
#ifndef RTG_FZ_IMPL_H
#define RTG_FZ_IMPL_H

#include "fuzzy.h"

/* fuzzylite's fuzzylite::macheps: tolerance of its comparisons */
#define FZ_MACHEPS 1e-6
#define FZ_ERRLEN 512

typedef enum fz_kind { FZ_TRIANGLE = 0, FZ_TRAPEZOID, FZ_RAMP } fz_kind;
/* t-norms / s-norms by FLL name */
typedef enum fz_op {
    FZ_OP_NONE = 0, FZ_OP_MINIMUM, FZ_OP_PRODUCT, FZ_OP_MAXIMUM, FZ_OP_SUM
} fz_op;

typedef struct fz_term {
    char *name;
    fz_kind kind;
    int np;          /* vertices: 3, 4 or 2 */
    double p[4];     /* vertices */
    double height;   /* 1 unless given */
    int has_height;  /* height written in the file */
} fz_term;

typedef struct fz_var {
    char *name;
    char *description;
    int line;            /* line of its definition in the FLL it was read from */
    int enabled;
    double min, max;     /* range */
    int lock_range;
    int nterms;
    fz_term *terms;
    /* outputs only */
    int resolution;      /* Centroid N */
    double def;          /* default: value when nothing fires */
    int lock_previous;
    double previous;     /* last finite value (lock-previous) */
    double *deg;         /* [nterms] largest firing degree of each term, this step */
    int fired;           /* some rule fired on this output this step */
    double *mu_in;       /* inputs only: [nterms] memberships, this step */
} fz_var;

typedef struct fz_prop {
    int var;    /* input (antecedent) or output (consequent) index */
    int term;
    int negate; /* "is not" */
} fz_prop;

typedef struct fz_rule {
    int nante;
    fz_prop *ante;
    fz_op op;       /* FZ_OP_MINIMUM-like "and" (conjunction) or "or" (disjunction) */
    int is_or;
    int ncons;
    fz_prop *cons;
    double weight;
    int has_weight;
    char *text;     /* as read (without "with w"), for writing */
} fz_rule;

typedef struct fz_block {
    char *name;
    char *description;
    int enabled;
    fz_op conj, disj, impl;
    int nrules;
    fz_rule *rules;
} fz_block;

struct fz_engine {
    char *name;
    char *description;
    int nin, nout, nblocks;
    fz_var *in;
    fz_var *out;
    fz_block *blocks;
    fz_centroid centroid;
    fz_result status;
    char err[FZ_ERRLEN];
    int nfired;
    /* exact-centroid scratch, sized at load */
    fz_op impl;       /* implication, the same in every rule block */
    double *xs;       /* breakpoints [6 nterms + 2] */
    int xs_cap;
    double *ya, *yb;  /* line ends per active term [nterms] */
};

/* engine.c */
double fz_term_mu(const fz_term *t, double x);
/* vertex order and shape of one term: "" if fine, else what is wrong */
const char *fz_term_check(const fz_term *t);
int fz_engine_finish(fz_engine *e);   /* allocate buffers, 0 or -1 (nomem) */
void fz_engine_destroy_parts(fz_engine *e);
char *fz_strdup(const char *s);

#endif
