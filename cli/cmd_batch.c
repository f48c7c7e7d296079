/* rtg batch: placeholder until its issue lands. */
#include "rtg_cli.h"

int cmd_batch(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return rtg_fail(RTG_EXIT_FAIL, "'batch' is not implemented yet");
}
