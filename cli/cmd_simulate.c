/* rtg simulate: placeholder until the model lands. */
#include "rtg_cli.h"

int cmd_simulate(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return rtg_fail(RTG_EXIT_FAIL, "'simulate' is not implemented yet");
}
