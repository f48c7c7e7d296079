/* libFuzzer target: the batch moves CSV reader of `rtg batch`
 * (plan_read_moves, planner/plan_moves.c). */
#include <stdint.h>
#include <stdio.h>
#include <unistd.h>

#include "plan_moves.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[64];
    snprintf(path, sizeof path, "/tmp/fuzz_moves_%d.csv", (int)getpid());
    FILE *f = fopen(path, "wb");
    fwrite(data, 1, size, f);
    fclose(f);
    plan_spec base;
    plan_spec_default(&base);
    plan_move *mv = NULL;
    int n = 0;
    char err[1024];
    plan_read_moves(path, &base, &mv, &n, err, sizeof err);
    rtg_free(mv);
    rtg_input_forget_all();
    unlink(path);
    return 0;
}
