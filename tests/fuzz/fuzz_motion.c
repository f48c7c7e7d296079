/* libFuzzer target: the measured-motion CSV reader and its spline fit. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char csv[64], ini[64];
    snprintf(csv, sizeof csv, "/tmp/fuzz_motion_%d.csv", (int)getpid());
    snprintf(ini, sizeof ini, "/tmp/fuzz_motion_%d.ini", (int)getpid());
    FILE *f = fopen(csv, "wb");
    fwrite(data, 1, size, f);
    fclose(f);
    f = fopen(ini, "w");
    fprintf(f, "[inputs]\nfile = %s\n", csv);
    fclose(f);
    crane_case *c = crane_case_load(ini, 0, NULL);
    crane_case_free(c);
    rtg_input_forget_all(); /* the run's input table: one run per input here */
    unlink(csv);
    unlink(ini);
    return 0;
}
