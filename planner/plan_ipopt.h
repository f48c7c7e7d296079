/* plan_ipopt.h: Ipopt's option registry as the planner knows it (private to
 * planner/; the table is planner/ipopt_options.inc, generated from the
 * installed Ipopt by planner/gen/ipopt_options.cpp). */
#ifndef RTG_PLAN_IPOPT_H
#define RTG_PLAN_IPOPT_H

#include <stddef.h>

/* 'N' (number), 'I' (integer) or 'S' (string) for an Ipopt option name; 0
 * for a name Ipopt does not have. */
char plan_ipopt_type(const char *name);
/* Check a [plan] ipopt list "name=value, ...": every token has '=', the
 * name is an Ipopt option that rtg lets a case set (not one that writes or
 * reads files, not print_level: that is [plan] print_level), the value has
 * the option's type, range and, for a string option, one of its settings.
 * 0, or -1 with the reason in err. */
int plan_ipopt_check(const char *text, char *err, size_t errlen);
/* Ipopt's CPU clock (getrusage) on this thread from the monotonic wall
 * clock (on != 0) or from the kernel (0, the default): ipopt_clock.c */
void plan_ipopt_clock_fast(int on);
/* MUMPS's save-file size bookkeeping skipped on this thread (on != 0) or
 * done (0, the default): mumps_save.c */
void plan_mumps_skip_save_size(int on);
/* 1: MA27's entry points on SuiteSparse's LDL are linked in (ma27_ldl.c;
 * Ipopt's linear_solver = ma27 uses them) */
int plan_ldl_linked(void);

#endif
