/* ipopt_clock.c: Ipopt's timing clock without a system call (issue 13).
 *
 * Ipopt 3.11 times every task of every iteration (TimedTask::Start/End,
 * whatever the options: the switch, timing_statistics, came in 3.12) and
 * reads the CPU clock with getrusage(RUSAGE_SELF) twice at each start and
 * end: 6242 calls in one cold plan of the ch. 7 move (D0 = 10 m), 2600 in a
 * warm one. On this machine a getrusage costs 2.3 us (a system call; the
 * wall clock, CLOCK_MONOTONIC, is read in the vDSO in 0.02-0.06 us), so the
 * clock took a third of a cold plan's 43 ms and of a warm plan's 19 ms.
 *
 * This definition of getrusage interposes the C library's for the program
 * (the executable's symbol comes first for libipopt's reference). On the
 * thread that is inside the planner's IpoptSolve with the fast clock on
 * (plan_ipopt_clock_fast, run_ipopt: only when the [plan] ipopt options name
 * no CPU-time limit or timing output, the only users of the clock) it
 * returns the monotonic wall clock as the user time and zero for everything
 * else; every other call, every other thread, goes to the kernel as before.
 * The plan's numerics do not depend on it (bit for bit); the "CPU secs"
 * Ipopt prints at [plan] print_level >= 3 are then wall seconds. */
#define _DEFAULT_SOURCE
#include <string.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include "plan_ipopt.h"

static _Thread_local int fast_clock;

void plan_ipopt_clock_fast(int on) { fast_clock = on; }

int getrusage(int who, struct rusage *usage)
{
    if (fast_clock && who == RUSAGE_SELF && usage) {
        struct timespec ts;
        if (clock_gettime(CLOCK_MONOTONIC, &ts) == 0) {
            memset(usage, 0, sizeof *usage);
            usage->ru_utime.tv_sec = ts.tv_sec;
            usage->ru_utime.tv_usec = ts.tv_nsec / 1000;
            return 0;
        }
    }
    return (int)syscall(SYS_getrusage, who, usage);
}
