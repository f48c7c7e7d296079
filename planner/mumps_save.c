/* mumps_save.c: MUMPS without its save-file size bookkeeping (issue 13).
 *
 * MUMPS 5.5 (Debian's libdmumps_seq) computes, at the end of every call
 * of its driver and at the start of every solve phase, the size the files
 * of its save/restore feature (JOB = 7, 8) would take
 * (DMUMPS_COMPUTE_MEMORY_SAVE: a walk over the whole instance that matches
 * every component's name as a string). The driver only stores the sizes in
 * KEEP8(55:58), RINFO(7:8), RINFOG(17:18), which Ipopt never reads, and
 * the solve phase does not use them at all; rtg never saves a MUMPS
 * instance. The walk was 5.6 % of the instructions of a batch of plain
 * yard moves (callgrind, gen_yard.py rows at -j 1: 15152 calls, 180 000
 * instructions each, for 207 Ipopt solves), a fixed cost of every
 * factorisation and every solve of the KKT system.
 *
 * This definition interposes the library's (the call is through its PLT,
 * like getrusage's in ipopt_clock.c): on the thread inside the planner's
 * IpoptSolve with the switch on (plan_mumps_skip_save_size, run_ipopt) it
 * returns sizes of 0 at once; otherwise, and on every other thread, it
 * calls the library's own (dlsym RTLD_NEXT). The factorisation and the
 * solves do not depend on it: the plans are the same bits. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdint.h>
#include <string.h>

#include "plan_ipopt.h"

static _Thread_local int skip_size;

void plan_mumps_skip_save_size(int on) { skip_size = on; }

typedef void (*mem_save_fn)(void *id, int64_t *file_size, int64_t *struc_size);

/* SUBROUTINE DMUMPS_COMPUTE_MEMORY_SAVE(id, FILE_SIZE, STRUC_SIZE) of
 * module DMUMPS_SAVE_RESTORE (gfortran's name; arguments by reference,
 * the sizes INTEGER(8)) */
static mem_save_fn real; /* the library's */
static pthread_once_t real_once = PTHREAD_ONCE_INIT;
static void find_real(void)
{
    void *f = dlsym(RTLD_NEXT, "__dmumps_save_restore_MOD_dmumps_compute_memory_save");
    memcpy(&real, &f, sizeof real); /* (ISO C has no cast from void * to a function pointer) */
}

void __dmumps_save_restore_MOD_dmumps_compute_memory_save(void *id, int64_t *file_size, int64_t *struc_size);
void __dmumps_save_restore_MOD_dmumps_compute_memory_save(void *id, int64_t *file_size, int64_t *struc_size)
{
    if (skip_size) {
        *file_size = 0;
        *struc_size = 0;
        return;
    }
    pthread_once(&real_once, find_real);
    if (real) {
        real(id, file_size, struc_size);
    } else {
        *file_size = 0;
        *struc_size = 0;
    }
}
