/* alloc.c: the one allocation wrapper of rtg.
 * Every allocation of the project's own code goes through rtg_malloc,
 * rtg_calloc, rtg_realloc and rtg_strdup, and is released by
 * rtg_free. A build configured with -DRTG_FAULT_INJECTION=ON reads two
 * environment variables at the first allocation:
 *   RTG_FAIL_ALLOC=N   the Nth allocation (1-based) and every later one fails
 *   RTG_COUNT_ALLOC=1  print "rtg-alloc-count: K" on stderr at exit
 * and a third for the solver-failure tests (rtg_fault_point):
 *   RTG_FAIL_SOLVER=NAME  the fault point NAME fires
 * so a test can walk N over every allocation of a command and check that
 * each failure ends cleanly. (Allocations inside SUNDIALS, GSL, Ipopt and
 * NLopt are theirs; their failures reach us as NULL handles and error
 * codes.) Not thread-safe in the fault-injection build's counting; the
 * production build adds nothing to malloc. */
#include <stdlib.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <string.h>

#include "rtg_util.h"

#ifdef RTG_FAULT_INJECTION
#include <stdio.h>
static long alloc_count = 0, alloc_fail_at = -1;
static int alloc_init = 0;

static void report(void)
{
    fprintf(stderr, "rtg-alloc-count: %ld\n", alloc_count);
}

static int should_fail(void)
{
    if (!alloc_init) {
        alloc_init = 1;
        const char *s = getenv("RTG_FAIL_ALLOC");
        if (s) alloc_fail_at = atol(s);
        const char *c = getenv("RTG_COUNT_ALLOC");
        if (c && *c == '1') atexit(report);
    }
    alloc_count++;
    return alloc_fail_at > 0 && alloc_count >= alloc_fail_at;
}
#else
#define should_fail() 0
#endif

void *rtg_malloc(size_t n)
{
    if (should_fail()) return NULL;
    return malloc(n ? n : 1);
}

void *rtg_calloc(size_t n, size_t size)
{
    if (should_fail()) return NULL;
    return calloc(n ? n : 1, size ? size : 1);
}

void *rtg_realloc(void *p, size_t n)
{
    if (should_fail()) return NULL;
    return realloc(p, n ? n : 1);
}

char *rtg_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = rtg_malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

void rtg_free(void *p)
{
    free(p);
}

int rtg_fault_point(const char *name)
{
#ifdef RTG_FAULT_INJECTION
    const char *s = getenv("RTG_FAIL_SOLVER");
    return s && !strcmp(s, name);
#else
    (void)name;
    return 0;
#endif
}

void rtg_malloc_tune(void)
{
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD)
    mallopt(M_MMAP_THRESHOLD, 64 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 128 * 1024 * 1024);
#endif
}
