/* exit.c: the one mapping from module results to exit statuses
 * (../shared/interfaces.md: 0 done, 1 the goal not reached or a failure of
 * the machine (solver, memory), 2 bad input: a file, key, value or option). */
#include "crane.h"
#include "fuzzy.h"
#include "plan.h"
#include "rtg_cli.h"
#include "tune.h"

int rtg_exit_status(rtg_module m, int result)
{
    if (result >= 0)
        return RTG_EXIT_OK;
    switch (m) {
    case RTG_MOD_UTIL: return result == RTG_ERR_IO ? RTG_EXIT_USAGE : RTG_EXIT_FAIL;
    case RTG_MOD_CRANE: return result == CRANE_ERR_INPUT || result == CRANE_ERR_IO ? RTG_EXIT_USAGE : RTG_EXIT_FAIL;
    case RTG_MOD_FUZZY:
        return result == FZ_ERR_PARSE || result == FZ_ERR_INPUT || result == FZ_ERR_IO ? RTG_EXIT_USAGE : RTG_EXIT_FAIL;
    case RTG_MOD_PLAN: return result == PLAN_ERR_INPUT ? RTG_EXIT_USAGE : RTG_EXIT_FAIL;
    case RTG_MOD_TUNE:
        return result == TUNE_ERR_INPUT || result == TUNE_ERR_IO ? RTG_EXIT_USAGE : RTG_EXIT_FAIL;
    }
    return RTG_EXIT_FAIL;
}
