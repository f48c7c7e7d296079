/* rtg tune: placeholder until its issue lands. */
#include "rtg_cli.h"

int cmd_tune(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return rtg_fail(RTG_EXIT_FAIL, "'tune' is not implemented yet");
}
