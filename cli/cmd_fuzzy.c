/* rtg fuzzy: placeholder until its issue lands. */
#include "rtg_cli.h"

int cmd_fuzzy(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return rtg_fail(RTG_EXIT_FAIL, "'fuzzy' is not implemented yet");
}
