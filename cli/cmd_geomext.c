/* rtg geomext: placeholder until its issue lands. */
#include "rtg_cli.h"

int cmd_geomext(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return rtg_fail(RTG_EXIT_FAIL, "'geomext' is not implemented yet");
}
