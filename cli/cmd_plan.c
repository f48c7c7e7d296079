/* rtg plan: placeholder until its issue lands. */
#include "rtg_cli.h"

int cmd_plan(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return rtg_fail(RTG_EXIT_FAIL, "'plan' is not implemented yet");
}
