/* bench_impl.h: private structures of bench/ (not installed). */
#ifndef RTG_BENCH_IMPL_H
#define RTG_BENCH_IMPL_H

#include "bench.h"

struct bench {
    bench_result status;
    char err[2048];
    bench_opts o;
    tune_setup setup;        /* every flight's settings, read once from the case */
    char *thesis_fll;        /* NULL: the built-in thesis controller */
    char *tuned_path;        /* NULL: no tuned controller */
    fz_engine *thesis, *untuned, *tuned; /* prototypes, cloned per move */
    int nplants;
    fz_plant plants[BENCH_MAX_PLANTS];
    bench_row *rows;
    int nrows;
    int ishort, ilong;       /* the rows traced for the plots */
    int done;                /* moves finished (progress) */
};

#endif
