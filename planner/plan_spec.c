/* plan_spec.c: the planning problem as a value: defaults, reading a case,
 * stack lists, the rigid-body lower bound.
 *
 * Rigid-body bound (closed form): a rest-to-rest double integrator over a
 * distance d with |x''| <= a, |x'| <= v needs
 *     t = 2 sqrt(d / a)      if d <= v^2 / a   (bang-bang, peak speed below v)
 *     t = d / v + v / a      otherwise          (bang-coast-bang)
 * T_rigid is the larger of the trolley's and the hoist's time; no swing.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan.h"
#include "plan_ipopt.h"

/* ---- [plan] ipopt: checked against Ipopt's registry at spec time ----- */

typedef struct ipopt_opt {
    const char *name;
    char type;             /* 'N', 'I', 'S' */
    double lo;             /* bounds of N and I options (+-1e300: none) */
    int lo_strict;
    double hi;
    int hi_strict;
    const char *settings;  /* valid settings of an S option, '|'-separated; "*": any */
} ipopt_opt;
static const ipopt_opt ipopt_opts[] = {
#include "ipopt_options.inc"
};
#define NIPOPT (sizeof ipopt_opts / sizeof ipopt_opts[0])

static int ipopt_cmp(const void *k, const void *e) { return strcmp(k, ((const ipopt_opt *)e)->name); }

static const ipopt_opt *ipopt_find(const char *name)
{
    return bsearch(name, ipopt_opts, NIPOPT, sizeof ipopt_opts[0], ipopt_cmp);
}

char plan_ipopt_type(const char *name)
{
    const ipopt_opt *o = ipopt_find(name);
    return o ? o->type : 0;
}

/* options a case may not set: they write or read files, or print where a
 * CSV may be going (Ipopt's console is standard output) */
static const char *const ipopt_refused[][2] = {
    {"output_file", "it makes Ipopt write a file"},
    {"file_print_level", "it belongs to output_file, which rtg refuses"},
    {"option_file_name", "it makes Ipopt read a file"},
    {"print_options_documentation", "it prints Ipopt's manual onto standard output"},
    {"print_level", "use [plan] print_level"},
    {NULL, NULL},
};

int plan_ipopt_check(const char *text, char *err, size_t errlen)
{
    size_t n = strlen(text);
    char *buf = rtg_malloc(n + 1);
    if (!buf) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    memcpy(buf, text, n + 1);
    int rc = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ", \t", &save); tok && !rc; tok = strtok_r(NULL, ", \t", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok || !eq[1]) {
            snprintf(err, errlen, "'%s': expected name=value (options separated by ',' or spaces)", tok);
            rc = -1;
            break;
        }
        *eq = '\0';
        const char *val = eq + 1;
        for (int i = 0; ipopt_refused[i][0]; i++)
            if (!strcmp(tok, ipopt_refused[i][0])) {
                snprintf(err, errlen, "option '%s' is not allowed: %s", tok, ipopt_refused[i][1]);
                rc = -1;
            }
        if (rc)
            break;
        const ipopt_opt *o = ipopt_find(tok);
        if (!o) {
            snprintf(err, errlen, "'%s' is not an option of Ipopt " "(see Ipopt's options reference)", tok);
            rc = -1;
            break;
        }
        if (o->type == 'S') {
            if (!strcmp(o->settings, "*"))
                continue;
            size_t vl = strlen(val);
            int found = 0;
            for (const char *p = o->settings; *p;) {
                const char *bar = strchr(p, '|');
                size_t len = bar ? (size_t)(bar - p) : strlen(p);
                if (len == vl && !strncmp(p, val, len))
                    found = 1;
                p += len + (bar ? 1 : 0);
            }
            if (!found) {
                char list[400];
                snprintf(list, sizeof list, "%s", o->settings);
                for (char *q = list; *q; q++)
                    if (*q == '|')
                        *q = ' ';
                snprintf(err, errlen, "option '%s': '%s' is not one of its settings (%s)", tok, val, list);
                rc = -1;
            }
            continue;
        }
        char *end;
        errno = 0;
        double v = o->type == 'N' ? strtod(val, &end) : (double)strtol(val, &end, 10);
        if (end == val || *end || errno == ERANGE || !isfinite(v) || (o->type == 'I' && fabs(v) > 2147483647.0)) {
            snprintf(err, errlen, "option '%s': expected %s, got '%s'", tok,
                     o->type == 'N' ? "a finite number" : "an integer", val);
            rc = -1;
            break;
        }
        int below = o->lo > -1e299 && (o->lo_strict ? !(v > o->lo) : !(v >= o->lo));
        int above = o->hi < 1e299 && (o->hi_strict ? !(v < o->hi) : !(v <= o->hi));
        if (below || above) {
            char range[160] = "";
            if (o->lo > -1e299)
                snprintf(range, sizeof range, "%s %.17g", o->lo_strict ? ">" : ">=", o->lo);
            if (o->hi < 1e299)
                snprintf(range + strlen(range), sizeof range - strlen(range), "%s%s %.17g", *range ? " and " : "",
                         o->hi_strict ? "<" : "<=", o->hi);
            snprintf(err, errlen, "option '%s': %s is out of its range (must be %s)", tok, val, range);
            rc = -1;
        }
    }
    rtg_free(buf);
    return rc;
}

const char *plan_result_to_string(plan_result r)
{
    switch (r) {
    case PLAN_OK: return "optimal";
    case PLAN_ERR_INPUT: return "bad input";
    case PLAN_ERR_INFEASIBLE: return "infeasible";
    case PLAN_ERR_SOLVER: return "solver failure";
    case PLAN_ERR_CHECK: return "verification failed";
    case PLAN_ERR_NOMEM: return "out of memory";
    }
    return "unknown result";
}

void plan_spec_default(plan_spec *s)
{
    memset(s, 0, sizeof *s);
    crane_params_default(&s->params);
    crane_limits_default(&s->limits);
    s->x0[CRANE_L] = 4.0;
    s->x_T1 = 0.0;
    s->l1 = 10.0;
    s->target = 0.0;
    s->landing_tolerance = 0.025;
    s->sway_tolerance = 0.001;
    s->x_v1 = s->y_v1 = s->theta_v1 = s->target_y = NAN;
    s->skew_tolerance = 0.1 * M_PI / 180.0;
    s->segments = 40;
    s->samples = 4;
    s->tol = 1e-5;
    s->constr_tol = 1e-6;
    s->max_iter = 500;
    s->retries = 1;
    s->integrator = PLAN_INTEGRATOR_RK4;
    s->rk4_step = 0.1;
    s->rtol = 1e-6;
    s->atol = 1e-8;
    s->check_rtol = 1e-11;
    s->check_atol = 1e-13;
    s->jerk_trolley = 0.0;
    s->jerk_hoist = 0.0;
    s->smooth = 1e-4;
    s->smooth_3d = 0.0;
    s->stack_margin = 0.3;
    s->stack_edge = 20.0;
    s->stack_strategy = PLAN_STACKS_SKYLINE;
    s->stack_mu_max = 1e-2;
    s->stack_mu_max_3d = 0.0;
    s->stack_hessian = PLAN_HESS_SR1;
    s->stack_linear_solver = PLAN_LS_MUMPS;
    s->plain_linear_solver = PLAN_LS_MUMPS;
    s->stack_plain_first = 1;
    s->stack_skyline_3d = 1;
    s->stack_warm = 1;
    s->spreader_half_width = 1.219;
    s->dt_out = 0.1;
    s->print_level = 0;
    s->full_state = 0;
    s->nstack = 0;
}

void plan_spec_set_move(plan_spec *s, double target, double d0, double cable_start, double cable_end)
{
    if (plan_is_3d(s) || s->x0[CRANE_THETA_V] != 0.0) {
        /* a 3D move: keep its gantry travel, yaw and Y target */
        plan_spec_set_move3d(s, target, s->target_y, d0, s->x0[CRANE_X_V] - plan_end_of(s, CRANE_X_V),
                             plan_end_of(s, CRANE_THETA_V), cable_start, cable_end);
        return;
    }
    /* gantry still, theta_v = 0: trolley global X = x_v + x_T; the trolley
     * starts at global X = target + d0 (crane_move: D_x = x_c - x_T0 = -d0) */
    double x_v = s->x0[CRANE_X_V];
    s->target = target;
    s->x0[CRANE_X_T] = target + d0 - x_v;
    s->x_T1 = target - x_v;
    s->x0[CRANE_L] = cable_start;
    s->l1 = cable_end;
}

void plan_spec_set_move3d(plan_spec *s, double target, double target_y, double d0, double gantry_d0,
                          double theta_v1, double cable_start, double cable_end)
{
    double xv0 = s->x0[CRANE_X_V], yv0 = s->x0[CRANE_Y_V], th0 = s->x0[CRANE_THETA_V];
    double xv1 = xv0 - gantry_d0;
    s->target = target;
    s->x0[CRANE_X_T] = (target + d0 - xv0) / cos(th0);
    s->x_T1 = (target - xv1) / cos(theta_v1);
    s->x0[CRANE_L] = cable_start;
    s->l1 = cable_end;
    s->x_v1 = xv1 != xv0 ? xv1 : NAN;
    s->theta_v1 = theta_v1 != th0 ? theta_v1 : NAN;
    double yv1 = isnan(target_y) ? yv0 : target_y - s->x_T1 * sin(theta_v1);
    s->y_v1 = yv1 != yv0 ? yv1 : NAN;
    s->target_y = isnan(target_y) ? yv0 + s->x_T1 * sin(theta_v1) : target_y;
}

double plan_end_of(const plan_spec *s, int q)
{
    switch (q) {
    case CRANE_X_T: return s->x_T1;
    case CRANE_L: return s->l1;
    case CRANE_X_V: return isnan(s->x_v1) ? s->x0[CRANE_X_V] : s->x_v1;
    case CRANE_Y_V: return isnan(s->y_v1) ? s->x0[CRANE_Y_V] : s->y_v1;
    case CRANE_THETA_V: return isnan(s->theta_v1) ? s->x0[CRANE_THETA_V] : s->theta_v1;
    default: return NAN;
    }
}

int plan_is_3d(const plan_spec *s)
{
    for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++)
        if (plan_end_of(s, q) != s->x0[q] || s->x0[CRANE_RATE(q)] != 0.0)
            return 1;
    return 0;
}

int plan_drives(const plan_spec *s, int q)
{
    if (q == CRANE_L)
        return 1;
    if (q == CRANE_X_T)
        return s->x_T1 != s->x0[CRANE_X_T] || s->x0[CRANE_RATE(CRANE_X_T)] != 0.0 || !plan_is_3d(s);
    if (q >= CRANE_X_V && q <= CRANE_THETA_V) /* moving there, or moving at the start (a re-plan) */
        return plan_end_of(s, q) != s->x0[q] || s->x0[CRANE_RATE(q)] != 0.0;
    return 0;
}

double plan_bcb_time(double d, double acc, double vel)
{
    d = fabs(d);
    if (d == 0.0)
        return 0.0;
    if (d <= vel * vel / acc)
        return 2.0 * sqrt(d / acc);
    return d / vel + vel / acc;
}

/* Minimum time of a double integrator from speed v0 to rest over the signed
 * distance d, |acceleration| <= acc, |speed| <= vel (|v0| <= vel assumed,
 * clamped otherwise): bang-coast-bang from a moving start. Moving away from
 * the target it first stops, overshooting it stops and comes back; else it
 * accelerates to the peak speed vp (or vel, then coasts) and brakes to rest.
 * v0 = 0 gives plan_bcb_time. */
double plan_min_time(double d, double v0, double acc, double vel)
{
    if (d < 0.0) {
        d = -d;
        v0 = -v0;
    }
    v0 = fmax(-vel, fmin(vel, v0));
    if (v0 == 0.0) /* rest to rest: exactly the bang-coast-bang time (bit for bit) */
        return plan_bcb_time(d, acc, vel);
    if (v0 < 0.0) /* stop first: -v0/acc, then rest to rest over the longer way */
        return -v0 / acc + plan_bcb_time(d + v0 * v0 / (2.0 * acc), acc, vel);
    double ds = v0 * v0 / (2.0 * acc); /* stopping distance */
    if (ds >= d)                       /* overshoot: stop, then come back */
        return v0 / acc + plan_bcb_time(ds - d, acc, vel);
    double vp = sqrt(acc * d + 0.5 * v0 * v0); /* peak of the triangle: (2 vp^2 - v0^2) / (2 acc) = d */
    if (vp <= vel)
        return (2.0 * vp - v0) / acc;
    return (vel - v0) / acc + vel / acc + (d - (2.0 * vel * vel - v0 * v0) / (2.0 * acc)) / vel;
}

double plan_rigid_time(const plan_spec *s)
{
    const double *x0 = s->x0;
    double tt = plan_min_time(s->x_T1 - x0[CRANE_X_T], x0[CRANE_RATE(CRANE_X_T)], s->limits.acc[CRANE_X_T],
                              s->limits.vel[CRANE_X_T]);
    double th = plan_min_time(s->l1 - x0[CRANE_L], x0[CRANE_RATE(CRANE_L)], s->limits.acc[CRANE_L],
                              s->limits.vel[CRANE_L]);
    double t = tt > th ? tt : th;
    for (int q = CRANE_X_V; q <= CRANE_THETA_V; q++)
        if (plan_drives(s, q)) {
            double tg = plan_min_time(plan_end_of(s, q) - x0[q], x0[CRANE_RATE(q)], s->limits.acc[q], s->limits.vel[q]);
            if (tg > t)
                t = tg;
        }
    return t;
}

static int add_stack_xy(plan_spec *s, double a, double b, double ya, double yb, double h, char *err, size_t errlen,
                        const char *where)
{
    if (!(yb > ya) || isnan(ya) || isnan(yb)) {
        snprintf(err, errlen, "%s: stack needs y_from < y_to (got %g %g)", where, ya, yb);
        return -1;
    }
    if (s->nstack >= PLAN_MAX_STACKS) {
        snprintf(err, errlen, "%s: more than %d stacks", where, PLAN_MAX_STACKS);
        return -1;
    }
    if (!(isfinite(a) && isfinite(b) && isfinite(h)) || !(b > a) || !(h >= 0.0)) {
        snprintf(err, errlen, "%s: stack needs x_from < x_to and height >= 0 (got %g %g %g)", where, a, b, h);
        return -1;
    }
    s->stacks[s->nstack].x_from = a;
    s->stacks[s->nstack].x_to = b;
    s->stacks[s->nstack].height = h;
    s->stacks[s->nstack].y_from = ya;
    s->stacks[s->nstack].y_to = yb;
    s->nstack++;
    return 0;
}

static int add_stack(plan_spec *s, double a, double b, double h, char *err, size_t errlen, const char *where)
{
    return add_stack_xy(s, a, b, -INFINITY, INFINITY, h, err, errlen, where);
}

plan_result plan_parse_stacks(const char *text, plan_spec *s, char *err, size_t errlen)
{
    const char *q = text;
    int k = 0;
    while (*q) {
        while (isspace((unsigned char)*q) || *q == ';')
            q++;
        if (!*q)
            break;
        double v[5];
        int nv = 0;
        while (*q && *q != ';') {
            char *end;
            errno = 0;
            double x = strtod(q, &end);
            if (end == q || errno || nv == 5) {
                snprintf(err, errlen,
                         "stack %d: expected 'x_from x_to height' or 'x_from x_to y_from y_to height' numbers near "
                         "'%.20s'",
                         k + 1, q);
                return PLAN_ERR_INPUT;
            }
            v[nv++] = x;
            q = end;
            while (*q == ' ' || *q == '\t' || *q == ':')
                q++;
        }
        if (nv != 3 && nv != 5) {
            snprintf(err, errlen, "stack %d: %d numbers; expected 3 (x_from x_to height) or 5 (x_from x_to y_from y_to height)",
                     k + 1, nv);
            return PLAN_ERR_INPUT;
        }
        if (*q && *q != ';') {
            snprintf(err, errlen, "stack %d: unexpected '%.20s' (stacks are separated by ';')", k + 1, q);
            return PLAN_ERR_INPUT;
        }
        char where[32];
        snprintf(where, sizeof where, "stack %d", k + 1);
        if (nv == 3 ? add_stack(s, v[0], v[1], v[2], err, errlen, where)
                    : add_stack_xy(s, v[0], v[1], v[2], v[3], v[4], err, errlen, where))
            return PLAN_ERR_INPUT;
        k++;
    }
    return PLAN_OK;
}

plan_result plan_read_stack_file(const char *path, plan_spec *s, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open stack file: %s", path, strerror(errno));
        return PLAN_ERR_INPUT;
    }
    rtg_input_note(path);
    char line[512];
    int lineno = 0;
    plan_result r = PLAN_OK;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *q = line;
        while (isspace((unsigned char)*q))
            q++;
        if (!*q || *q == '#')
            continue;
        if (isalpha((unsigned char)*q)) /* header */
            continue;
        double a, b, h, ya, yb;
        char tail[8];
        int nf = sscanf(q, "%lf , %lf , %lf , %lf , %lf %7s", &a, &b, &ya, &yb, &h, tail);
        if (nf != 5 && (nf != 3 || sscanf(q, "%lf , %lf , %lf %7s", &a, &b, &h, tail) != 3)) {
            snprintf(err, errlen, "%s:%d: expected x_from,x_to,height or x_from,x_to,y_from,y_to,height", path, lineno);
            r = PLAN_ERR_INPUT;
            break;
        }
        char where[600];
        snprintf(where, sizeof where, "%s:%d", path, lineno);
        if (nf == 5 ? add_stack_xy(s, a, b, ya, yb, h, err, errlen, where) : add_stack(s, a, b, h, err, errlen, where)) {
            r = PLAN_ERR_INPUT;
            break;
        }
    }
    fclose(f);
    return r;
}

/* ---- a block as a bay x row grid of tier counts (issue 17) ---------- */

#define BLOCK_MAX_ROWS 64
#define BLOCK_MAX_BAYS 512
#define BLOCK_MAX_TIERS 99

/* the smallest half extent of the load's footprint along X (axis 0) or Y
 * (axis 1) at any yaw psi: along X w |cos psi| + L |sin psi|, along Y
 * w |sin psi| + L |cos psi| (w the half width, L the half length; plan.c's
 * foot_hw_at, foot_hy_at), so min(w, L); without a container length the
 * footprint is w along X and the centre line (0) along Y */
static double foot_min_half(const plan_spec *s, int axis)
{
    double w = fmax(s->spreader_half_width, 0.5 * s->container_width);
    if (!(s->container_length > 0))
        return axis == 0 ? w : 0.0;
    return fmin(w, 0.5 * s->container_length);
}

/* two equal cells with a gap between them (m) are one stack exactly when
 * they touch or no footprint fits in the gap (an open footprint interval
 * that overlaps the merged one but neither cell lies inside the gap) */
static int merge_exact(double gap, double min_half) { return gap <= 0.0 || gap < 2.0 * min_half; }

typedef struct block_rect {
    int j0, j1, i0, i1, tiers;
} block_rect;

plan_result plan_read_block_file(const char *path, const plan_block *b, plan_spec *s, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open block file: %s", path, strerror(errno));
        return PLAN_ERR_INPUT;
    }
    rtg_input_note(path);
    int *t = rtg_malloc(sizeof(int) * BLOCK_MAX_ROWS * BLOCK_MAX_BAYS);
    block_rect *rc = rtg_malloc(sizeof(block_rect) * BLOCK_MAX_ROWS * BLOCK_MAX_BAYS);
    if (!t || !rc) {
        fclose(f);
        rtg_free(t);
        rtg_free(rc);
        snprintf(err, errlen, "out of memory");
        return PLAN_ERR_NOMEM;
    }
    char line[4096];
    int lineno = 0, nbays = 0, nrows = 0, blank = 0;
    plan_result r = PLAN_OK;
#define BAD(col, ...)                                                              \
    do {                                                                           \
        int o_ = snprintf(err, errlen, "%s:%d:%d: ", path, lineno, (int)(col));    \
        if (o_ >= 0 && (size_t)o_ < errlen)                                        \
            snprintf(err + o_, errlen - (size_t)o_, __VA_ARGS__);                  \
        r = PLAN_ERR_INPUT;                                                        \
        goto done;                                                                 \
    } while (0)
    for (;;) {
        int lr = rtg_read_line(f, line, sizeof line, &lineno);
        if (lr == RTG_LINE_EOF)
            break;
        if (lr == RTG_LINE_LONG)
            BAD(1, "line longer than %zu characters", sizeof line - 2);
        if (lr == RTG_LINE_NUL)
            BAD(1, "NUL byte in the line (not a text file?)");
        if (lr == RTG_LINE_ERROR)
            BAD(1, "read error");
        char *q = line;
        while (*q == ' ' || *q == '\t')
            q++;
        if (*q == '#')
            continue;
        if (!*q || *q == '\n' || *q == '\r') {
            if (!blank)
                blank = lineno;
            continue;
        }
        if (blank) {
            int l0 = lineno;
            lineno = blank;
            BAD(1, "blank line inside the grid (a bay without containers is a line of zeros; line %d is the next "
                   "bay)", l0);
        }
        if (nbays == BLOCK_MAX_BAYS)
            BAD(1, "more than %d bays", BLOCK_MAX_BAYS);
        int j = 0;
        char *p = line;
        for (;;) {
            while (*p == ' ' || *p == '\t')
                p++;
            char *cell = p;
            while (*p && *p != ',' && *p != '\n' && *p != '\r')
                p++;
            char *e = p;
            while (e > cell && (e[-1] == ' ' || e[-1] == '\t'))
                e--;
            int col = (int)(cell - line) + 1, last = *p != ',';
            if (j == BLOCK_MAX_ROWS)
                BAD(col, "bay %d: more than %d rows", nbays + 1, BLOCK_MAX_ROWS);
            if (nbays > 0 && j == nrows)
                BAD(col, "bay %d has more rows than bay 1 (%d): every line is one bay with a tier count per row", nbays + 1,
                    nrows);
            if (e == cell)
                BAD(col, "bay %d, row %d: empty cell (a tier count; 0 for no container)", nbays + 1, j + 1);
            long v = 0;
            int ok = 1;
            for (char *d = cell; d < e; d++)
                if (*d < '0' || *d > '9' || v > 1000000)
                    ok = 0;
                else
                    v = 10 * v + (*d - '0');
            if (!ok)
                BAD(col, "bay %d, row %d: '%.*s' is not a tier count (a whole number of containers, 0..%d)%s", nbays + 1,
                    j + 1, (int)(e - cell > 40 ? 40 : e - cell), cell, BLOCK_MAX_TIERS,
                    isalpha((unsigned char)*cell) ? "; the grid has no header row (comments start with '#')" : "");
            if (v > BLOCK_MAX_TIERS)
                BAD(col, "bay %d, row %d: %ld tiers, more than %d", nbays + 1, j + 1, v, BLOCK_MAX_TIERS);
            t[nbays * BLOCK_MAX_ROWS + j++] = (int)v;
            if (last)
                break;
            p++;
        }
        if (nbays == 0)
            nrows = j;
        else if (j < nrows)
            BAD((int)strcspn(line, "\r\n") + 1, "bay %d has %d rows where bay 1 has %d: every line is one bay with a "
                "tier count per row", nbays + 1, j, nrows);
        nbays++;
    }
    lineno = 0;
    if (nbays == 0) {
        snprintf(err, errlen, "%s: no bays (a line per bay, a comma-separated tier count per row)", path);
        r = PLAN_ERR_INPUT;
        goto done;
    }
#undef BAD
    {
        /* runs of equal cells along X in each bay, then equal runs of
         * consecutive bays: rc[0..nr) ordered by first bay, then row */
        const int mx = merge_exact(b->row_pitch - b->width, foot_min_half(s, 0));
        const int my = merge_exact(b->bay_pitch - b->length, foot_min_half(s, 1));
        int nr = 0;
        for (int i = 0; i < nbays && nr <= PLAN_MAX_STACKS; i++) {
            int first_new = nr;
            for (int j = 0; j < nrows;) {
                int v = t[i * BLOCK_MAX_ROWS + j], j1 = j;
                if (v == 0) {
                    j++;
                    continue;
                }
                while (mx && j1 + 1 < nrows && t[i * BLOCK_MAX_ROWS + j1 + 1] == v)
                    j1++;
                int k;
                for (k = 0; my && k < first_new; k++)
                    if (rc[k].i1 == i - 1 && rc[k].j0 == j && rc[k].j1 == j1 && rc[k].tiers == v)
                        break;
                if (my && k < first_new)
                    rc[k].i1 = i;
                else
                    rc[nr++] = (block_rect){j, j1, i, i, v};
                j = j1 + 1;
            }
        }
        if (s->nstack + nr > PLAN_MAX_STACKS) {
            if (nr > PLAN_MAX_STACKS)
                snprintf(err, errlen, "%s: the block makes more than %d stacks after merging equal neighbours (the "
                         "planner takes at most %d)", path, PLAN_MAX_STACKS, PLAN_MAX_STACKS);
            else
                snprintf(err, errlen, "%s: the block makes %d stacks after merging equal neighbours, %d with the case's "
                         "other stacks (the planner takes at most %d)", path, nr, s->nstack + nr, PLAN_MAX_STACKS);
            r = PLAN_ERR_INPUT;
            goto done;
        }
        /* edges and heights rounded to the nanometre: the same rectangles
         * typed into a stack file with up to 9 decimals read back as the
         * same doubles (the NLP is not convex: a plan over stacks can
         * change with their last bit) */
#define NM(v) (round((v) * 1e9) / 1e9)
        for (int k = 0; k < nr; k++) {
            plan_stack *st = &s->stacks[s->nstack++];
            st->x_from = NM(b->origin_x + rc[k].j0 * b->row_pitch - 0.5 * b->width);
            st->x_to = NM(b->origin_x + rc[k].j1 * b->row_pitch + 0.5 * b->width);
            st->y_from = NM(b->origin_y + rc[k].i0 * b->bay_pitch - 0.5 * b->length);
            st->y_to = NM(b->origin_y + rc[k].i1 * b->bay_pitch + 0.5 * b->length);
            st->height = NM(rc[k].tiers * b->tier);
        }
#undef NM
    }
done:
    fclose(f);
    rtg_free(t);
    rtg_free(rc);
    return r;
}

/* a [plan] key that names one of two choices, a (value va) or b (vb), def
 * when absent: the value, or -1 after the case's error "expected a or b" */
static int plan_choice(crane_case *c, const char *key, const char *def, const char *a, int va, const char *b, int vb)
{
    const char *v = NULL;
    if (crane_case_get_string(c, "plan", key, def, &v) != CRANE_OK)
        return -1;
    if (!strcmp(v, a))
        return va;
    if (!strcmp(v, b))
        return vb;
    crane_case_fail(c, "plan", key, "expected %s or %s, got '%s'", a, b, v);
    return -1;
}

#define GETD(key, field)                                                         \
    do {                                                                         \
        if (crane_case_get_double(c, "plan", key, s->field, &s->field) != CRANE_OK) \
            goto bad;                                                            \
    } while (0)
#define GETI(key, field)                                                         \
    do {                                                                         \
        if (crane_case_get_int(c, "plan", key, s->field, &s->field) != CRANE_OK)  \
            goto bad;                                                            \
    } while (0)

plan_result plan_spec_from_case(crane_case *c, plan_spec *s, char *err, size_t errlen)
{
    plan_spec_default(s);
    if (crane_case_status(c) != CRANE_OK) {
        snprintf(err, errlen, "%s", crane_case_error(c));
        return PLAN_ERR_INPUT;
    }
    s->params = *crane_case_params(c);
    s->limits = *crane_case_limits(c);
    memcpy(s->x0, crane_case_initial(c), sizeof s->x0);
    const crane_move *mv = crane_case_move(c);
    const crane_simopts *so = crane_case_sim(c);
    if (so && so->dt_out > 0)
        s->dt_out = so->dt_out;
    s->landing_tolerance = mv->landing_tolerance;
    s->sway_tolerance = mv->sway_tolerance;
    /* the move defines the start unless [initial] names it (as the model does) */
    double xT0 = s->x0[CRANE_X_T], l0 = s->x0[CRANE_L];
    plan_spec_set_move(s, mv->target, mv->d0, mv->cable_start, mv->cable_end);
    {
        /* a 3D move (issue 17): [move] gantry_d0, target_y, theta_v_end_deg (read by the model) */
        double gd0 = mv->gantry_d0, ty = mv->target_y, th1 = mv->theta_v_end;
        if (!isfinite(gd0)) {
            crane_case_fail(c, "move", "gantry_d0", "must be a finite distance in m");
            goto bad;
        }
        if (crane_case_given(c, "move", "target_y") && !isfinite(ty)) {
            crane_case_fail(c, "move", "target_y", "must be a finite position in m");
            goto bad;
        }
        if (isnan(th1))
            th1 = s->x0[CRANE_THETA_V];
        if (!(fabs(th1) < M_PI / 4)) {
            crane_case_fail(c, "move", "theta_v_end_deg", "must be within (-45, 45) deg");
            goto bad;
        }
        if (!(fabs(s->x0[CRANE_THETA_V]) < M_PI / 4)) {
            crane_case_fail(c, "initial", "theta_v_deg", "the planner needs a start yaw within (-45, 45) deg");
            goto bad;
        }
        if (!(mv->skew_tolerance < M_PI / 2)) {
            crane_case_fail(c, "move", "skew_tolerance_deg", "must be below 90 deg");
            goto bad;
        }
        s->skew_tolerance = mv->skew_tolerance;
        if (gd0 != 0.0 || !isnan(ty) || th1 != s->x0[CRANE_THETA_V] || s->x0[CRANE_THETA_V] != 0.0)
            plan_spec_set_move3d(s, mv->target, ty, mv->d0, gd0, th1, mv->cable_start, mv->cable_end);
    }
    if (crane_case_given(c, "initial", "x_T"))
        s->x0[CRANE_X_T] = xT0;
    if (crane_case_given(c, "initial", "l"))
        s->x0[CRANE_L] = l0;
    /* as the model does (model/case.c): a start within 1e-12 m of an end of
     * the trolley range (target + d0 - x_v in floating point) is set onto
     * it, so that a start the case accepts is one the planner accepts */
    {
        double *xt = &s->x0[CRANE_X_T];
        const crane_limits *L = &s->limits;
        if (*xt > L->trolley_max && *xt <= L->trolley_max + 1e-12) *xt = L->trolley_max;
        if (*xt < L->trolley_min && *xt >= L->trolley_min - 1e-12) *xt = L->trolley_min;
    }

    GETI("segments", segments);
    GETI("samples", samples);
    GETD("tol", tol);
    GETD("constr_tol", constr_tol);
    GETI("max_iter", max_iter);
    GETI("retries", retries);
    {
        int v;
        if ((v = plan_choice(c, "integrator", "rk4", "rk4", PLAN_INTEGRATOR_RK4, "cvodes", PLAN_INTEGRATOR_CVODES)) < 0)
            goto bad;
        s->integrator = (plan_integrator)v;
        if ((v = plan_choice(c, "stack_strategy", "skyline", "skyline", PLAN_STACKS_SKYLINE, "plain",
                             PLAN_STACKS_PLAIN)) < 0)
            goto bad;
        s->stack_strategy = (plan_stack_strategy)v;
        if ((v = plan_choice(c, "stack_hessian", s->stack_hessian == PLAN_HESS_EXACT ? "exact" : "sr1", "sr1",
                             PLAN_HESS_SR1, "exact", PLAN_HESS_EXACT)) < 0)
            goto bad;
        s->stack_hessian = v;
        if ((v = plan_choice(c, "stack_linear_solver", s->stack_linear_solver == PLAN_LS_LDL ? "ldl" : "mumps", "mumps",
                             PLAN_LS_MUMPS, "ldl", PLAN_LS_LDL)) < 0)
            goto bad;
        s->stack_linear_solver = v;
        if ((v = plan_choice(c, "plain_linear_solver", s->plain_linear_solver == PLAN_LS_LDL ? "ldl" : "mumps", "mumps",
                             PLAN_LS_MUMPS, "ldl", PLAN_LS_LDL)) < 0)
            goto bad;
        s->plain_linear_solver = v;
    }
    GETD("rk4_step", rk4_step);
    GETD("rtol", rtol);
    GETD("atol", atol);
    GETD("check_rtol", check_rtol);
    GETD("check_atol", check_atol);
    GETD("jerk_trolley", jerk_trolley);
    GETD("jerk_hoist", jerk_hoist);
    GETD("jerk_gantry", jerk_gantry);
    {
        double jy = s->jerk_yaw * 180.0 / M_PI;
        if (crane_case_get_double(c, "plan", "jerk_yaw_deg", jy, &jy) != CRANE_OK)
            goto bad;
        s->jerk_yaw = jy * M_PI / 180.0;
    }
    GETD("smooth", smooth);
    GETD("smooth_3d", smooth_3d);
    GETD("stack_margin", stack_margin);
    GETD("stack_edge", stack_edge);
    GETD("stack_mu_max", stack_mu_max);
    GETD("stack_mu_max_3d", stack_mu_max_3d);
    GETD("stack_aggregate", stack_aggregate);
    GETD("stack_smin", stack_smin);
    GETI("stack_plain_first", stack_plain_first);
    GETI("stack_skyline_3d", stack_skyline_3d);
    GETD("stack_edge_retry", stack_edge_retry);
    GETI("stack_warm", stack_warm);
    GETD("stack_second_mu_max", stack_second_mu_max);
    GETD("spreader_half_width", spreader_half_width);
    GETD("container_height", container_height);
    GETD("container_width", container_width);
    GETD("container_length", container_length);
    GETI("print_level", print_level);
    GETI("full_state", full_state);

    const char *io = NULL;
    if (crane_case_get_string(c, "plan", "ipopt", "", &io) != CRANE_OK)
        goto bad;
    if (strlen(io) >= sizeof s->ipopt) {
        crane_case_fail(c, "plan", "ipopt", "too long (at most %d characters)", (int)sizeof s->ipopt - 1);
        goto bad;
    }
    snprintf(s->ipopt, sizeof s->ipopt, "%s", io);
    {
        char e2[600];
        if (plan_ipopt_check(s->ipopt, e2, sizeof e2) != 0) {
            crane_case_fail(c, "plan", "ipopt", "%s", e2);
            goto bad;
        }
    }
    const char *st = NULL;
    if (crane_case_get_string(c, "plan", "stacks", NULL, &st) != CRANE_OK)
        goto bad;
    if (st && *st) {
        char e2[400];
        if (plan_parse_stacks(st, s, e2, sizeof e2) != PLAN_OK) {
            crane_case_fail(c, "plan", "stacks", "%s", e2);
            goto bad;
        }
    }
    const char *sf = NULL;
    if (crane_case_get_string(c, "plan", "stack_file", NULL, &sf) != CRANE_OK)
        goto bad;
    if (sf && *sf) {
        char e2[700], full[4096];
        /* a relative name: relative to the case file (issue 17), as a moves
         * file's stack files are to the moves file */
        const char *cp = crane_case_path(c), *slash = cp ? strrchr(cp, '/') : NULL;
        if (sf[0] != '/' && slash && snprintf(full, sizeof full, "%.*s/%s", (int)(slash - cp), cp, sf) < (int)sizeof full)
            sf = full;
        if (plan_read_stack_file(sf, s, e2, sizeof e2) != PLAN_OK) {
            crane_case_fail(c, "plan", "stack_file", "%s", e2);
            goto bad;
        }
    }
    {
        /* a block as a bay x row grid of tier counts (issue 17) */
        plan_block bk = {0.0, 0.0, NAN, NAN, 2.438, 6.058, 2.591};
        static const char *const bkeys[] = {"block_origin_x", "block_origin_y", "block_row_pitch", "block_bay_pitch",
                                            "block_container_width", "block_container_length", "block_tier_height"};
        double *bdst[] = {&bk.origin_x, &bk.origin_y, &bk.row_pitch, &bk.bay_pitch, &bk.width, &bk.length, &bk.tier};
        for (int i = 0; i < 7; i++)
            if (crane_case_get_double(c, "plan", bkeys[i], *bdst[i], bdst[i]) != CRANE_OK)
                goto bad;
        const char *bf = NULL;
        if (crane_case_get_string(c, "plan", "block_file", NULL, &bf) != CRANE_OK)
            goto bad;
        if (!bf || !*bf) {
            for (int i = 0; i < 7; i++)
                if (crane_case_given(c, "plan", bkeys[i])) {
                    crane_case_fail(c, "plan", bkeys[i], "only with [plan] block_file (the grid it places)");
                    goto bad;
                }
        } else {
#define BCHECK(cond, i, msg)                                    \
    do {                                                        \
        if (!(cond)) {                                          \
            crane_case_fail(c, "plan", bkeys[i], "%s", msg);    \
            goto bad;                                           \
        }                                                       \
    } while (0)
            BCHECK(isfinite(bk.origin_x), 0, "must be a finite position in m");
            BCHECK(isfinite(bk.origin_y), 1, "must be a finite position in m");
            BCHECK(!isnan(bk.row_pitch), 2, "block_file needs it: the rows' centre distance along X (the trolley's "
                                            "direction), m");
            BCHECK(!isnan(bk.bay_pitch), 3, "block_file needs it: the bays' centre distance along Y (the gantry's "
                                            "direction), m");
            BCHECK(bk.width > 0 && bk.width < 10, 4, "must be in (0, 10) m");
            BCHECK(bk.length > 0 && bk.length < 20, 5, "must be in (0, 20) m");
            BCHECK(bk.tier > 0 && bk.tier < 10, 6, "must be in (0, 10) m");
            BCHECK(bk.row_pitch >= bk.width && bk.row_pitch < 1e3, 2,
                   "must be at least block_container_width (neighbouring rows would overlap) and below 1000 m");
            BCHECK(bk.bay_pitch >= bk.length && bk.bay_pitch < 1e3, 3,
                   "must be at least block_container_length (neighbouring bays would overlap) and below 1000 m");
#undef BCHECK
            char e2[700], full[4096];
            const char *cp = crane_case_path(c), *slash = cp ? strrchr(cp, '/') : NULL;
            if (bf[0] != '/' && slash && snprintf(full, sizeof full, "%.*s/%s", (int)(slash - cp), cp, bf) < (int)sizeof full)
                bf = full;
            /* the footprint that decides the merging is the load's: its keys are read above */
            if (plan_read_block_file(bf, &bk, s, e2, sizeof e2) != PLAN_OK) {
                crane_case_fail(c, "plan", "block_file", "%s", e2);
                goto bad;
            }
        }
    }

#define CHECK(cond, key, msg)                                   \
    do {                                                        \
        if (!(cond)) {                                          \
            crane_case_fail(c, "plan", key, "%s", msg);         \
            goto bad;                                           \
        }                                                       \
    } while (0)
    CHECK(s->print_level >= 0 && s->print_level <= 12, "print_level", "must be in 0..12 (Ipopt's print_level)");
    CHECK(s->segments >= 2 && s->segments <= 2000, "segments", "must be in 2..2000");
    CHECK(s->samples >= 1 && s->samples <= 50, "samples", "must be in 1..50");
    CHECK(s->tol > 0 && s->tol < 1, "tol", "must be in (0, 1)");
    CHECK(s->constr_tol > 0 && s->constr_tol < 1, "constr_tol", "must be in (0, 1)");
    CHECK(s->max_iter >= 1, "max_iter", "must be >= 1");
    CHECK(s->retries == 0 || s->retries == 1, "retries", "must be 0 or 1");
    CHECK(s->rk4_step > 0 && s->rk4_step <= 1, "rk4_step", "must be in (0, 1] s");
    CHECK(s->rtol > 0 && s->atol > 0, "rtol", "integrator tolerances must be > 0");
    CHECK(s->check_rtol > 0 && s->check_atol > 0, "check_rtol", "integrator tolerances must be > 0");
    CHECK(s->jerk_trolley >= 0, "jerk_trolley", "must be >= 0 (0: no limit)");
    CHECK(s->jerk_hoist >= 0, "jerk_hoist", "must be >= 0 (0: no limit)");
    CHECK(s->jerk_gantry >= 0, "jerk_gantry", "must be >= 0 (0: no limit)");
    CHECK(s->jerk_yaw >= 0, "jerk_yaw_deg", "must be >= 0 (0: no limit)");
    CHECK(s->smooth >= 0, "smooth", "must be >= 0");
    CHECK(s->smooth_3d >= 0, "smooth_3d", "must be >= 0");
    CHECK(s->stack_margin >= 0, "stack_margin", "must be >= 0");
    CHECK(s->stack_edge > 0 && s->stack_edge <= 1e4, "stack_edge", "must be in (0, 1e4] 1/m");
    CHECK(s->stack_aggregate == 0 || (s->stack_aggregate >= 1 && s->stack_aggregate <= 1e6), "stack_aggregate",
          "must be 0 (off) or in [1, 1e6] 1/m");
    CHECK(s->stack_smin == 0 || (s->stack_smin >= 1 && s->stack_smin <= 1e6), "stack_smin",
          "must be 0 (off) or in [1, 1e6] 1/m");
    CHECK(s->stack_plain_first == 0 || s->stack_plain_first == 1, "stack_plain_first", "must be 0 or 1");
    CHECK(s->stack_skyline_3d == 0 || s->stack_skyline_3d == 1, "stack_skyline_3d", "must be 0 or 1");
    CHECK(s->stack_warm == 0 || s->stack_warm == 1, "stack_warm", "must be 0 or 1");
    CHECK(s->stack_second_mu_max == 0 || (s->stack_second_mu_max >= 1e-9 && s->stack_second_mu_max <= 1e5),
          "stack_second_mu_max", "must be 0 (off) or in [1e-9, 1e5]");
    CHECK(s->stack_edge_retry >= 0 && s->stack_edge_retry <= 1e4, "stack_edge_retry", "must be 0 (off) or in (0, 1e4] 1/m");
    CHECK(s->stack_mu_max == 0 || (s->stack_mu_max >= 1e-9 && s->stack_mu_max <= 1e5), "stack_mu_max",
          "must be 0 (Ipopt's own) or in [1e-9, 1e5]");
    CHECK(s->stack_mu_max_3d == 0 || (s->stack_mu_max_3d >= 1e-9 && s->stack_mu_max_3d <= 1e5), "stack_mu_max_3d",
          "must be 0 (Ipopt's own) or in [1e-9, 1e5]");
    CHECK(s->spreader_half_width >= 0, "spreader_half_width", "must be >= 0");
    CHECK(s->container_height >= 0 && s->container_height < 10, "container_height", "must be in [0, 10) m");
    CHECK(s->container_width >= 0 && s->container_width < 10, "container_width", "must be in [0, 10) m");
    CHECK(s->container_length >= 0 && s->container_length < 20, "container_length", "must be in [0, 20) m");
#undef CHECK
    return PLAN_OK;
bad:
    snprintf(err, errlen, "%s", crane_case_error(c));
    return PLAN_ERR_INPUT;
}
