/* plan_moves.h: the moves CSV of `rtg batch` (planner/plan_moves.c).
 *
 * A header row naming the columns, one move a row. Columns (any order; all
 * but name optional, an empty cell or a missing column takes the base
 * spec's value):
 *   name          the move's name (required)
 *   d0            trolley start: global X = target + d0, m
 *   start         trolley start, global X, m (instead of d0)
 *   target        container centre x_c, global X, m
 *   cable_start   cable_end   m
 *   gantry_d0     gantry X travel, m (x_v at the start minus at the end)
 *   target_y      container centre, global Y, m
 *   theta_v_end_deg  gantry yaw at the end, deg (3D moves, issue 17: as
 *                 the [move] keys, plan_spec_set_move3d)
 *   stacks        stack profile: a file x_from,x_to,height (a name ending in
 *                 .csv, relative to the moves file) or an inline list
 *                 "x_from x_to height; ..."; replaces the base's stacks
 * CSV as RFC 4180: fields separated by ',', a field may be quoted ("a, b",
 * "" for a quote inside), lines may end in CRLF, a UTF-8 byte-order mark is
 * skipped, lines starting with '#' and blank lines are ignored. Every row
 * has as many fields as the header (so a decimal comma, "1,5", is an
 * error, never d0 = 1 with the 5 dropped); numbers use a decimal point.
 */
#ifndef RTG_PLAN_MOVES_H
#define RTG_PLAN_MOVES_H

#include "plan.h"

typedef struct plan_move {
    char name[128];
    int lineno;      /* line of the moves file */
    plan_spec spec;  /* the base spec with the row's move */
} plan_move;

/* Read a moves file. PLAN_OK with *moves (rtg_free them) and *n >= 1;
 * PLAN_ERR_INPUT with "file:line: what is wrong" in err, or PLAN_ERR_NOMEM
 * (nothing to free then). */
plan_result plan_read_moves(const char *path, const plan_spec *base, plan_move **moves, int *n, char *err,
                            size_t errlen);

#endif
