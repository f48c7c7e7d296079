/* libFuzzer target: the batch moves CSV reader of `rtg batch` (the reader
 * is static in cli/cmd_batch.c, so the file is compiled in here). */
#include <stdint.h>
#include <unistd.h>

#include "../../cli/cmd_batch.c"

int rtg_fail(int code, const char *fmt, ...)
{
    (void)fmt;
    return code;
}

const char *rtg_usage(const char *cmd)
{
    (void)cmd;
    return "";
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[64];
    snprintf(path, sizeof path, "/tmp/fuzz_moves_%d.csv", (int)getpid());
    FILE *f = fopen(path, "wb");
    fwrite(data, 1, size, f);
    fclose(f);
    plan_spec base;
    plan_spec_default(&base);
    batch b;
    memset(&b, 0, sizeof b);
    read_moves(path, &base, &b);
    rtg_free(b.rows);
    unlink(path);
    return 0;
}
