/* libFuzzer target: the FLL reader. A controller that loads is also run
 * on a few inputs and written back; the written text must load again, with
 * the same parameters, and give the same outputs with both centroids (the
 * writer and reader agree: terms, hedges, parenthesised rules). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "fuzzy.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    memcpy(text, data, size);
    text[size] = '\0';
    fz_engine *e = fz_engine_parse(text, "fuzz.fll");
    if (e && fz_engine_status(e) == FZ_OK) {
        int ni = fz_engine_ninputs(e), no = fz_engine_noutputs(e);
        double in[64], out[64], out2[64];
        if (ni <= 64 && no <= 64) {
            char *buf = NULL;
            size_t len = 0;
            FILE *m = open_memstream(&buf, &len);
            fz_engine_write(e, m);
            fclose(m);
            fz_engine *e2 = fz_engine_parse(buf, "fuzz-written.fll");
            if (!e2 || fz_engine_status(e2) != FZ_OK) abort(); /* what we write must read back */
            int np = fz_engine_nparams(e);
            if (np != fz_engine_nparams(e2)) abort();
            double *p1 = malloc(sizeof(double) * (size_t)(np + 1)), *p2 = malloc(sizeof(double) * (size_t)(np + 1));
            fz_engine_get_params(e, p1);
            fz_engine_get_params(e2, p2);
            if (memcmp(p1, p2, sizeof(double) * (size_t)np)) abort();
            if (fz_engine_set_params(e2, p1) != FZ_OK) abort(); /* its own parameters are valid */
            free(p1);
            free(p2);
            for (int k = 0; k < 10; k++) {
                if (k == 5) { /* the discretised centroid, N kept small for speed */
                    fz_engine_set_centroid(e, FZ_CENTROID_DISCRETE);
                    fz_engine_set_centroid(e2, FZ_CENTROID_DISCRETE);
                    for (int j = 0; j < no; j++) {
                        int n = fz_engine_resolution(e, j) > 200 ? 200 : fz_engine_resolution(e, j);
                        fz_engine_set_resolution(e, j, n);
                        fz_engine_set_resolution(e2, j, n);
                    }
                }
                for (int i = 0; i < ni; i++) {
                    double lo, hi;
                    fz_engine_input_range(e, i, &lo, &hi);
                    in[i] = lo + (hi - lo) * ((k % 5) / 4.0 + 0.1 * i);
                }
                fz_result r1 = fz_engine_process(e, in, out), r2 = fz_engine_process(e2, in, out2);
                if (r1 != r2) abort();
                for (int j = 0; j < no; j++)
                    if (!(out[j] == out2[j] || (isnan(out[j]) && isnan(out2[j])))) abort();
            }
            fz_engine_free(e2);
            free(buf);
        }
    }
    fz_engine_free(e);
    free(text);
    return 0;
}
