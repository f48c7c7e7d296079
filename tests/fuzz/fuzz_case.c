/* libFuzzer target: the case-file parser with --set overrides.
 * Input: an INI file; after a line "--set" each further line is one
 * "--set section.key=value" argument. The case is loaded, validated and,
 * when valid, simulated for a short time (so the validated values are
 * also run through the model, with sim.max_steps capped). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"

static int count(void *u, const crane_sample *s)
{
    (void)s;
    return ++*(int *)u > 50;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[64];
    snprintf(path, sizeof path, "/tmp/fuzz_case_%d.ini", (int)getpid());
    char *buf = malloc(size + 1);
    memcpy(buf, data, size);
    buf[size] = '\0';
    const char *sets[17];
    int nset = 0;
    char *mark = strstr(buf, "\n--set\n");
    size_t filelen = size;
    if (mark) {
        filelen = (size_t)(mark - buf) + 1;
        char *p = mark + 7;
        while (*p && nset < 16) {
            sets[nset++] = p;
            char *nl = strchr(p, '\n');
            if (!nl) break;
            *nl = '\0';
            p = nl + 1;
        }
    }
    FILE *f = fopen(path, "wb");
    fwrite(buf, 1, filelen, f);
    fclose(f);
    crane_case *c = crane_case_load(path, nset, sets);
    if (c && !crane_case_status(c) && !crane_case_check_unused(c)) {
        /* keep runs short: the fuzzer is after the parser, not long
         * simulations. A valid case is loaded once more with at most 2000
         * CVODES steps between two outputs (one near the edge of the model's
         * domain otherwise grinds for seconds); the first load above keeps
         * the input's own max_steps for the parser's checks. */
        const crane_simopts *so = crane_case_sim(c);
        if (so->t_end <= 5.0 && so->dt_out >= 0.05 && so->rtol >= 1e-8 && so->method == CRANE_METHOD_CVODES) {
            sets[nset] = "sim.max_steps=2000";
            crane_case *cb = crane_case_load(path, nset + 1, sets);
            if (cb && !crane_case_status(cb)) {
                int n = 0;
                char err[256];
                crane_simulate_case(cb, count, &n, err, sizeof err);
            }
            crane_case_free(cb);
        }
    }
    crane_case_free(c);
    rtg_input_forget_all(); /* the run's input table: one run per input here */
    free(buf);
    unlink(path);
    return 0;
}
