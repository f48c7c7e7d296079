/* fz_impl.h: the engine's private structures (fuzzy/ only). */
#ifndef RTG_FZ_IMPL_H
#define RTG_FZ_IMPL_H

#include "fuzzy.h"

/* fuzzylite's fuzzylite::macheps: tolerance of its comparisons */
#define FZ_MACHEPS 1e-6
#define FZ_ERRLEN 512

/* term types, fuzzylite 6.0's formulas (engine.c); FZ_KIND_N counts them */
typedef enum fz_kind {
    FZ_TRIANGLE = 0, FZ_TRAPEZOID, FZ_RAMP, FZ_RECTANGLE, FZ_GAUSSIAN, FZ_GAUSSPROD, FZ_BELL,
    FZ_SIGMOID, FZ_SSHAPE, FZ_ZSHAPE, FZ_PISHAPE, FZ_COSINE, FZ_SPIKE, FZ_DISCRETE, FZ_KIND_N
} fz_kind;
/* FLL name and fixed parameter count of each kind (Discrete: 0, its pairs in xy) */
extern const char *const fz_kind_name[FZ_KIND_N];
extern const int fz_kind_np[FZ_KIND_N];
/* piecewise linear in x (Triangle, Trapezoid, Ramp, Rectangle, Discrete) */
int fz_kind_linear(fz_kind k);

/* hedges, fuzzylite 6.0's */
typedef enum fz_hedge { FZ_H_NOT = 0, FZ_H_VERY, FZ_H_SOMEWHAT, FZ_H_SELDOM, FZ_H_EXTREMELY, FZ_H_ANY } fz_hedge;
#define FZ_MAXHEDGE 8
/* the largest Centroid N (see fll.c) */
#define FZ_MAX_RESOLUTION 1000000
/* t-norms / s-norms by FLL name */
typedef enum fz_op {
    FZ_OP_NONE = 0, FZ_OP_MINIMUM, FZ_OP_PRODUCT, FZ_OP_MAXIMUM, FZ_OP_SUM
} fz_op;

typedef struct fz_term {
    char *name;
    fz_kind kind;
    int np;          /* fixed parameters (fz_kind_np) */
    double p[4];     /* vertices / shape parameters in FLL order */
    double height;   /* 1 unless given */
    int has_height;  /* height written in the file */
    int line;        /* line of the term in the FLL it was read from (0: unknown) */
    int nxy;         /* Discrete: number of (x, y) pairs in xy[2 nxy], x increasing */
    double *xy;
    double s0, s1;   /* inputs (engine.c term_support): the membership is 0 for x < s0 or x > s1 */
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
    /* outputs: the exact centroid's grid (engine.c grid_build; in deg's
     * allocation), valid when every term is a continuous Triangle/Trapezoid
     * and nterms <= FZ_GRID_MAXT: the sorted distinct vertices gx[0..ng) in
     * the range (its ends included); on interval g, the terms that are not 0
     * there, gk[goff[g]..goff[g+1]), with their values gy0, gy1 at its ends */
    int grid_ok, ng;
    int grid2;           /* (grid_build) at most two terms an interval, gfirst and glast non-decreasing */
    double *gx, *gy0, *gy1;
    int *goff, *gk;
    int *gfirst, *glast; /* [nterms]: the first and last interval where term k is not 0 (none: ng, -1) */
    /* fz_engine_process's memos (engine.c memo_clear: at load and whenever
     * the engine changes). Inputs: memo = 1 when mu_in, the engine's list of
     * terms not 0 and its zmask row were computed for the (clipped) input
     * x_memo; zok = 1 when that row is the OR of the rule masks of exactly
     * the terms in zpat (bit k: term k has membership 0; nterms <= 64).
     * Outputs: cmemo = 1 when cval is the centroid of the degrees cdeg
     * [nterms] (in deg's allocation) computed the way ckey says. */
    int memo, zok, cmemo, ckey;
    double x_memo, cval;
    unsigned long long zpat;
    double *cdeg;
    /* inputs: the cell of x_memo (cell = 1): on (c_lo, c_hi) no term's
     * support (s0, s1) begins or ends, so the terms in support are the same
     * nsup, listed in the engine's sup from its nzoff (in order); the others
     * are 0 (their bits: c_pat) */
    int cell, nsup;
    double c_lo, c_hi;
    unsigned long long c_pat;
} fz_var;
#define FZ_GRID_MAXT 32

typedef struct fz_prop {
    int var;    /* input (antecedent) or output (consequent) index */
    int term;   /* -1: "is any" (antecedent only) */
    int nhedge; /* hedges as written ("is very not T": very, not), applied last first */
    unsigned char hedge[FZ_MAXHEDGE];
} fz_prop;

/* antecedent node, in postfix order: a proposition or an operator on the
 * two nodes before it (left: its left operand's index, right = index - 1) */
enum { FZ_N_PROP = 0, FZ_N_AND, FZ_N_OR };
typedef struct fz_node {
    int kind;
    int left;   /* operators: index of the left operand's root */
    fz_prop prop;
} fz_node;

typedef struct fz_rule {
    int nante;      /* nodes of the antecedent, postfix; the root is the last */
    fz_node *ante;
    int chain;      /* FZ_N_AND / FZ_N_OR: the antecedent is p0 op p1 op p2 ... grouped
                     * from the left (postfix p0 p1 op p2 op ...), one operator; else 0 */
    int ncons;
    fz_prop *cons;
    double weight;
    int has_weight;
    char *text;     /* as read (without "with w"), for writing */
    int simple;     /* (fz_engine_finish) one proposition or an and-chain, no hedges, no "any" */
} fz_rule;

typedef struct fz_block {
    char *name;
    char *description;
    int enabled;
    fz_op conj, disj, impl;
    int nrules;
    fz_rule *rules;
    /* (fz_engine_finish) a table block: every rule "if A is a and B is b then
     * O is o" (simple, two propositions on the same two inputs ga, gb, one
     * consequent without hedges), each (a, b) at most once: gtab[a * ntb + b]
     * is its rule (-1: none), in the engine's table allocation */
    int table, ga, gb, ntb;
    int *gtab;
    struct fz_tcell *gcell; /* [the same cells]: gtab's rule compiled (ru NULL: none) */
} fz_block;

/* A table block's cell (table_blocks): its rule (the weight read at each
 * inference), its consequent's output and degree slot (deg[term]) */
typedef struct fz_tcell {
    const fz_rule *ru;
    fz_var *ov;
    double *dg;
} fz_tcell;

/* A simple rule outside a table block compiled for fz_engine_process
 * (fz_engine_finish): its n <= FZ_FAST_MAXP memberships in the antecedent's
 * order (pointers into the inputs' mu_in), its one consequent without
 * hedges (out[ov].deg[term]); n = 0: the rule is evaluated as written. */
#define FZ_FAST_MAXP 4
typedef struct fz_fast {
    const double *mu[FZ_FAST_MAXP];
    int n;
    int term;
    fz_var *ov;
    const fz_rule *ru; /* (its weight) */
} fz_fast;

struct fz_engine {
    char *name;
    char *source;     /* the name it was read under (file path), for messages */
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
    double *stack;    /* rule evaluation [max antecedent nodes] */
    int stack_cap;
    /* Rule skipping (fz_engine_finish; in the stack's allocation): a rule whose
     * antecedent is one proposition or an and-chain without hedges and "any"
     * (fz_rule.simple) has degree 0 when a term it names has membership 0;
     * such rules are not evaluated. nw 64-bit words a mask, rules numbered
     * across the blocks. */
    int nw;
    unsigned long long *use;     /* [sum of input terms][nw]: simple rules naming input term (i, k) */
    unsigned long long *live;    /* [nw] scratch */
    int *act;                    /* [max output terms] scratch: active output terms */
    int *nzk;                    /* [sum of input terms] scratch: each input's terms not 0 (and >= nz_min), from nzoff[i] */
    int *nzoff, *nnz;            /* [nin] */
    double nz_min;               /* (table_blocks) the least membership in those lists: -inf, or FZ_MACHEPS */
    int *sup;                    /* [sum of input terms]: each input's terms in support at x_memo, from nzoff[i] */
    int *tables;                 /* the table blocks' gtab (one allocation) */
    fz_tcell *tcells;            /* the table blocks' gcell (one allocation) */
    fz_fast *fast;               /* [rules, numbered across the blocks] */
    int masked;                  /* some simple rule outside a table block (use[] is not all 0) */
    unsigned long long *zmask;   /* [nin][nw]: per input the OR of use over its terms with membership 0 */
    int no_grid;                 /* 1: the exact centroid never takes the grid (tests compare the two) */
    int no_table;                /* 1 (then fz_engine_finish again): no table blocks (tests compare the two) */
    int no_fast;                 /* 1 (then fz_engine_finish again): no compiled rules (tests compare the two) */
    int no_pair;                 /* 1: no paths for at most two terms at a time (centroid_grid2; tests compare) */
};

/* engine.c */
double fz_term_mu(const fz_term *t, double x);
double fz_hedge_apply(int h, double x);
extern const char *const fz_hedge_name[6];
/* vertex order and shape of one term: "" if fine, else what is wrong */
const char *fz_term_check(const fz_term *t);
int fz_engine_finish(fz_engine *e);   /* allocate buffers, 0 or -1 (nomem) */
/* forget fz_engine_process's memos (fz_var; fz_engine_reset does too) */
void fz_engine_memo_clear(fz_engine *e);
void fz_engine_destroy_parts(fz_engine *e);
char *fz_strdup(const char *s);

#endif
