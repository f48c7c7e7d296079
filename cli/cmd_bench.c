/* rtg bench: placeholder until its issue lands. */
#include "rtg_cli.h"

int cmd_bench(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return rtg_fail(RTG_EXIT_FAIL, "'bench' is not implemented yet");
}
