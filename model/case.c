/* case.c: case files (INI) with --set overrides and strict validation.
 *
 * Format (../shared/interfaces.md): "[section]" headers, "key = value"
 * lines, comments on lines starting with ';' or '#'. Every entry keeps its
 * file and line so that every error can name them.
 *
 * Why not inih: Debian's libinih is built without INI_HANDLER_LINENO, so its
 * handler never learns the line of an entry, and "file:line: what is wrong"
 * is the contract of this tool. The grammar is small enough to read here.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "case_impl.h"

/* Every section a case may have and every key of it, in one place: a case
 * is checked against this table whichever command runs, so a typo in a
 * section the command does not read (`simulate --set plan.typo=3`) is an
 * error too. The model reads the first six sections; the planner [plan],
 * the flight core [fuzzy] and [plant], the tuner [tune] (through
 * crane_case_get_*): a key added there must be added here. */
static const char *const keys_crane[] = {"width", "length", "mass", "inertia", "damping_r", "damping_alpha",
                                         "damping_theta", "trolley_height", "g", "cable_EA", "cable_damping",
                                         "hoist_model", "model", NULL};
static const char *const keys_limits[] = {"gantry_acc", "gantry_vel", "yaw_acc_deg", "yaw_vel_deg", "trolley_acc",
                                          "trolley_vel", "hoist_acc", "hoist_vel", "cable_min", "cable_max",
                                          "trolley_min", "trolley_max", NULL};
static const char *const keys_initial[] = {"x_v", "y_v", "theta_v_deg", "x_T", "l", "r_x", "r_y", "theta_s_deg",
                                           "v_x_v", "v_y_v", "v_theta_v_deg", "v_x_T", "v_l", "v_r_x", "v_r_y",
                                           "v_theta_s_deg", NULL};
static const char *const keys_inputs[] = {"x_v", "y_v", "theta_v_deg", "x_T", "l", "file", "spline_dt",
                                          "noise_x_v", "noise_y_v", "noise_theta_v_deg", "noise_x_T", "noise_l",
                                          "noise_x_s", "noise_y_s", "noise_z_s", "noise_theta_s_deg", "clip",
                                          "file_from", "cable_offset", NULL};
static const char *const keys_move[] = {"target", "d0", "cable_start", "cable_end", "landing_tolerance",
                                        "sway_tolerance", "gantry_d0", "target_y", "theta_v_end_deg",
                                        "skew_tolerance_deg", NULL};
static const char *const keys_sim[] = {"t_end", "dt_out", "rtol", "atol", "method", "dt_rk4", "max_steps", "h_min",
                                       "max_output_bytes", NULL};
static const char *const keys_plan[] = {"segments", "samples", "tol", "constr_tol", "max_iter", "rtol", "atol",
                                        "check_rtol", "check_atol", "jerk_trolley", "jerk_hoist", "jerk_gantry",
                                        "jerk_yaw_deg", "smooth",
                                        "stack_margin", "spreader_half_width", "print_level", "full_state",
                                        "ipopt", "stacks", "stack_file", "integrator", "rk4_step", "retries",
                                        "stack_edge", "container_height", "container_width", "smooth_3d",
                                        "container_length", "block_file", "block_origin_x", "block_origin_y",
                                        "block_row_pitch", "block_bay_pitch", "block_container_width",
                                        "block_container_length", "block_tier_height", "stack_strategy", "stack_mu_max", "stack_mu_max_3d",
                                         "stack_hessian", "stack_aggregate", "stack_smin",
                                         "stack_plain_first", "stack_skyline_3d", "stack_edge_retry",
                                         "stack_linear_solver", "plain_linear_solver", "stack_warm",
                                         "stack_second_mu_max", NULL};
static const char *const keys_fuzzy[] = {"control_period", "t_max", "tgo_switch", "dt_out", "integrator", NULL};
static const char *const keys_tune[] = {"d0", "validation", "seed", "threads", "symmetric", "training_plants",
                                        "global_maxeval", "global_population", "local_maxeval", "w_dev", "w_eps",
                                        "w_time", "plan_margin", "plan_margin_hoist", "plants", "robust_plants",
                                        "select_plants", "obs_bandwidth", "obs_disturbance", "obs_slow_bandwidth", "obs_slow_noise", "obs_slow_early", "gain_time", "damp_adapt",
                                        "damp_cancel", "camera_delay_max",
                                        "camera_delay_ratio", "replan", "replan_stop", "moves3d", "w_skew",
                                        "plan_margin_gantry", "camera_delay", "touchdown_speed",
                                        "touchdown_margin", "replan_deficit", "replan_margin",
                                        "replan_gap", "starts", "replan_wind", "replan_damping",
                                        "replan_damping_grid", "replan_gain", "replan_gain_margin", "camera_stamp",
                                        "damp_bank_disturbance", "damp_bank_wind", "damp_bank_wind_ratio", "damp_bank_wind_edge", "damp_bank_wind_drive", "damp_bank_low_ratio", "damp_bank_calm", "damp_bank_wind_low", "replan_damping_late", "replan_behind", "replan_behind_margin", "replan_behind_damping", "replan_behind_keep", "replan_behind_lag", "replan_damping_lag", "replan_damping_lag_ratio", "touchdown_lead", "touchdown_lead_late", "replan_wind_eq", "damp_bank_rate", "replan_cable",
                                        "replan_damping_iso", "replan_end_late", "wind_offset_lead", "touchdown_lead_calm", "damp_bank_start",
                                        "replan_damping_nominal", "damp_bank_high_ratio", "replan_damping_margin_gantry", "cable_bank_ratio",
                                        "drive_lag_max", "replan_arrive", "replan_hoist_fit", "touchdown_lead_damped", "replan_brake", "replan_wind_eq_late", "replan_hoist_curve",
                                        "replan_damping_hoist", "replan_start_clamp", "replan_hoist_lag", "replan_wind_eq_min",
                                        NULL};
/* [plant]: the crane a controller flies (fuzzy/flight.c, fz_plant_from_case) */
static const char *const keys_plant[] = {"name", "damping_r_scale", "damping_alpha_scale", "damping_theta_scale",
                                         "r_x", "r_y", "v_r_x", "v_r_y", "trolley_gain", "hoist_gain", "gantry_gain",
                                         "trolley_lag", "hoist_lag", "gantry_lag", "noise_sd", "sense_delay",
                                         "sense_rate", "seed", "cable_offset", "wind_force", "wind_force_y",
                                         "wind_gust", "wind_gust_period", "payload_mass", "sense_stamp",
                                         "sense_stamp_error", NULL};
static const char *const keys_none[] = {NULL};
static const struct {
    const char *name;
    const char *const *keys;
} sections[] = {
    {"crane", keys_crane}, {"limits", keys_limits}, {"initial", keys_initial}, {"inputs", keys_inputs},
    {"move", keys_move},   {"sim", keys_sim},       {"plan", keys_plan},       {"fuzzy", keys_fuzzy},
    {"tune", keys_tune},   {"bench", keys_none},    {"plant", keys_plant},
};
#define NSECTIONS (int)(sizeof sections / sizeof sections[0])

static int section_index(const char *s)
{
    for (int i = 0; i < NSECTIONS; i++)
        if (!strcmp(sections[i].name, s)) return i;
    return -1;
}

static int key_known(int sec, const char *key)
{
    for (const char *const *k = sections[sec].keys; *k; k++)
        if (!strcmp(*k, key)) return 1;
    return 0;
}

static void known_keys(int sec, char *buf, size_t len)
{
    buf[0] = '\0';
    for (const char *const *k = sections[sec].keys; *k; k++) {
        size_t n = strlen(buf);
        snprintf(buf + n, len - n, "%s%s", n ? " " : "", *k);
    }
    if (!buf[0]) snprintf(buf, len, "none: the section is reserved");
}

/* A number as printed in messages: the shortest %g that reads back as the
 * same double (%g alone shows 3.9999999999 as 4). */
typedef struct numstr {
    char s[32];
} numstr;
static numstr N(double v)
{
    numstr r;
    for (int p = 6; p <= 17; p++) {
        snprintf(r.s, sizeof r.s, "%.*g", p, v);
        if (strtod(r.s, NULL) == v) break;
    }
    return r;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s)) s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
    return s;
}

/* the message, with control bytes of values (ESC, CR, ...) shown as \xNN */
static crane_result set_error(crane_case *c, const char *fmt, ...)
{
    char msg[sizeof c->err];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    size_t o = 0;
    for (const unsigned char *p = (const unsigned char *)msg; *p && o + 5 < sizeof c->err; p++) {
        if (*p < 0x20 || *p == 0x7f) o += (size_t)snprintf(c->err + o, sizeof c->err - o, "\\x%02x", *p);
        else c->err[o++] = (char)*p;
    }
    c->err[o] = '\0';
    c->status = CRANE_ERR_INPUT;
    return CRANE_ERR_INPUT;
}

static crane_result entry_error(crane_case *c, const case_entry *e, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (e->line > 0)
        return set_error(c, "%s:%d: [%s] %s: %s", e->file, e->line, e->section, e->key, msg);
    return set_error(c, "--set %s.%s: %s", e->section, e->key, msg);
}

static int section_known(const char *s) { return section_index(s) >= 0; }

/* ---- lookup: a hash of section.key over the entries ------------------- */

static unsigned hash_key(const char *section, const char *key)
{
    unsigned h = 2166136261u; /* FNV-1a */
    for (const char *p = section; *p; p++) h = (h ^ (unsigned char)*p) * 16777619u;
    h = (h ^ '.') * 16777619u;
    for (const char *p = key; *p; p++) h = (h ^ (unsigned char)*p) * 16777619u;
    return h;
}

/* slot of section.key: the one holding it, or the empty one where it goes */
static int hash_slot(const crane_case *c, const char *section, const char *key)
{
    unsigned mask = (unsigned)c->htcap - 1, i = hash_key(section, key) & mask;
    while (c->ht[i] >= 0) {
        const case_entry *e = &c->e[c->ht[i]];
        if (!strcmp(e->section, section) && !strcmp(e->key, key)) break;
        i = (i + 1) & mask;
    }
    return (int)i;
}

static int hash_grow(crane_case *c)
{
    int cap = c->htcap ? 2 * c->htcap : 64;
    int *ht = rtg_malloc((size_t)cap * sizeof *ht);
    if (!ht) return -1;
    for (int i = 0; i < cap; i++) ht[i] = -1;
    rtg_free(c->ht);
    c->ht = ht;
    c->htcap = cap;
    for (int i = 0; i < c->n; i++) /* the last entry of each key holds the slot */
        c->ht[hash_slot(c, c->e[i].section, c->e[i].key)] = i;
    return 0;
}

static case_entry *find_entry(crane_case *c, const char *section, const char *key)
{
    /* the last one wins: --set entries come after the file's */
    if (!c->htcap) return NULL;
    int i = c->ht[hash_slot(c, section, key)];
    return i >= 0 ? &c->e[i] : NULL;
}

/* mark every entry of section.key used (the file's and the --set ones):
 * the last one is the value read */
static void mark_used(crane_case *c, const char *section, const char *key)
{
    for (case_entry *e = find_entry(c, section, key); e; e = e->prev >= 0 ? &c->e[e->prev] : NULL) e->used = 1;
}

static crane_result add_entry(crane_case *c, const char *file, int line, const char *section,
                              const char *key, const char *value)
{
    int sec = section_index(section);
    if (sec < 0) {
        if (line > 0)
            return set_error(c, "%s:%d: unknown section [%s]", file, line, section);
        return set_error(c, "--set %s.%s: unknown section [%s]", section, key, section);
    }
    if (!key_known(sec, key)) {
        char known[1200];
        known_keys(sec, known, sizeof known);
        if (line > 0)
            return set_error(c, "%s:%d: [%s] %s: unknown key (known: %s)", file, line, section, key, known);
        return set_error(c, "--set %s.%s: unknown key (known: %s)", section, key, known);
    }
    if (line > 0) {
        case_entry *dup = find_entry(c, section, key);
        if (dup && dup->line > 0)
            return set_error(c, "%s:%d: [%s] %s given twice (first on line %d)", file, line, section,
                             key, dup->line);
    }
    if (2 * (c->n + 1) > c->htcap && hash_grow(c)) {
        c->status = CRANE_ERR_NOMEM;
        snprintf(c->err, sizeof c->err, "out of memory");
        return CRANE_ERR_NOMEM;
    }
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 32;
        case_entry *ne = rtg_realloc(c->e, (size_t)cap * sizeof *ne);
        if (!ne) { c->status = CRANE_ERR_NOMEM; snprintf(c->err, sizeof c->err, "out of memory"); return CRANE_ERR_NOMEM; }
        c->e = ne;
        c->cap = cap;
    }
    case_entry *e = &c->e[c->n];
    memset(e, 0, sizeof *e);
    e->file = file;
    e->line = line;
    snprintf(e->section, sizeof e->section, "%s", section);
    snprintf(e->key, sizeof e->key, "%s", key);
    e->value = rtg_strdup(value);
    if (!e->value) { c->status = CRANE_ERR_NOMEM; snprintf(c->err, sizeof c->err, "out of memory"); return CRANE_ERR_NOMEM; }
    int slot = hash_slot(c, e->section, e->key);
    e->prev = c->ht[slot];
    c->ht[slot] = c->n;
    c->n++;
    return CRANE_OK;
}

static crane_result parse_file(crane_case *c, const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        c->status = CRANE_ERR_IO;
        snprintf(c->err, sizeof c->err, "%s: cannot open: %s", path, strerror(errno));
        return CRANE_ERR_IO;
    }
    rtg_input_note(path);
    char buf[4096];
    char section[64] = "";
    int line = 0;
    crane_result rc = CRANE_OK;
    for (;;) {
        int lr = rtg_read_line(f, buf, sizeof buf, &line);
        if (lr == RTG_LINE_EOF || lr == RTG_LINE_ERROR) break;
        if (lr == RTG_LINE_LONG) {
            rc = set_error(c, "%s:%d: line longer than %zu characters", path, line, sizeof buf - 2);
            break;
        }
        if (lr == RTG_LINE_NUL) {
            rc = set_error(c, "%s:%d: NUL byte in the line (a value would be cut there)", path, line);
            break;
        }
        char *s = trim(buf);
        if (!*s || *s == ';' || *s == '#')
            continue;
        if (*s == '[') {
            char *end = strchr(s, ']');
            if (!end || trim(end + 1)[0] != '\0') {
                rc = set_error(c, "%s:%d: malformed section header '%s'", path, line, s);
                break;
            }
            *end = '\0';
            char *name = trim(s + 1);
            if (!section_known(name)) {
                rc = set_error(c, "%s:%d: unknown section [%s]", path, line, name);
                break;
            }
            snprintf(section, sizeof section, "%s", name);
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq) {
            rc = set_error(c, "%s:%d: expected 'key = value', got '%s'", path, line, s);
            break;
        }
        *eq = '\0';
        char *key = trim(s), *val = trim(eq + 1);
        /* inline comment: " ;" or " #" */
        for (char *p = val; *p; p++)
            if ((*p == ';' || *p == '#') && p > val && isspace((unsigned char)p[-1])) {
                *p = '\0';
                val = trim(val);
                break;
            }
        if (!*section) {
            rc = set_error(c, "%s:%d: key '%s' before any [section]", path, line, key);
            break;
        }
        if (!*key || strlen(key) >= sizeof c->e[0].key) {
            rc = set_error(c, "%s:%d: bad key '%s'", path, line, key);
            break;
        }
        rc = add_entry(c, path, line, section, key, val);
        if (rc) break;
    }
    if (!rc && ferror(f)) {
        c->status = CRANE_ERR_IO;
        snprintf(c->err, sizeof c->err, "%s: read error", path);
        rc = CRANE_ERR_IO;
    }
    fclose(f);
    return rc;
}

static crane_result parse_set(crane_case *c, const char *set)
{
    const char *eq = strchr(set, '=');
    const char *dot = strchr(set, '.');
    if (!eq || !dot || dot > eq)
        return set_error(c, "--set '%s': expected section.key=value", set);
    char section[64], key[64];
    size_t ns = (size_t)(dot - set), nk = (size_t)(eq - dot - 1);
    if (ns == 0 || ns >= sizeof section || nk == 0 || nk >= sizeof key)
        return set_error(c, "--set '%s': expected section.key=value", set);
    memcpy(section, set, ns);
    section[ns] = '\0';
    memcpy(key, dot + 1, nk);
    key[nk] = '\0';
    char *val = rtg_strdup(eq + 1);
    if (!val) return CRANE_ERR_NOMEM;
    crane_result rc = add_entry(c, "--set", 0, trim(section), trim(key), trim(val));
    rtg_free(val);
    return rc;
}

/* Of two keys that together make a value wrong (t_end / dt_out), the one
 * to name: one given by --set, else the first given, else the first. */
static const char *blame(crane_case *c, const char *section, const char *k1, const char *k2)
{
    const case_entry *e1 = find_entry(c, section, k1), *e2 = find_entry(c, section, k2);
    if (e2 && e2->line == 0 && !(e1 && e1->line == 0)) return k2;
    if (e1 || !e2) return k1;
    return k2;
}

/* ---- typed values ---------------------------------------------------- */

static int parse_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    /* ERANGE on underflow (1e-310) still gives the nearest double: keep it */
    if (end == s || (errno == ERANGE && fabs(v) >= 1.0)) return 1;
    while (isspace((unsigned char)*end)) end++;
    if (*end || !isfinite(v)) return 1;
    *out = v;
    return 0;
}

static crane_result entry_number(crane_case *c, case_entry *e, double *out)
{
    e->used = 1;
    if (parse_number(e->value, out))
        return entry_error(c, e, "expected a finite number, got '%s'", e->value);
    return CRANE_OK;
}

crane_result crane_case_get_double(crane_case *c, const char *section, const char *key, double def,
                                   double *out)
{
    case_touch(c, section);
    case_entry *e = find_entry(c, section, key);
    if (!e) { *out = def; return CRANE_OK; }
    mark_used(c, section, key);
    return entry_number(c, e, out);
}

crane_result crane_case_get_int(crane_case *c, const char *section, const char *key, int def, int *out)
{
    case_touch(c, section);
    case_entry *e = find_entry(c, section, key);
    if (!e) { *out = def; return CRANE_OK; }
    mark_used(c, section, key);
    char *end;
    errno = 0;
    long v = strtol(e->value, &end, 10);
    while (isspace((unsigned char)*end)) end++;
    if (end == e->value || *end || errno || v < -1000000000L || v > 1000000000L)
        return entry_error(c, e, "expected an integer, got '%s'", e->value);
    *out = (int)v;
    return CRANE_OK;
}

crane_result crane_case_get_string(crane_case *c, const char *section, const char *key, const char *def,
                                   const char **out)
{
    case_touch(c, section);
    case_entry *e = find_entry(c, section, key);
    if (!e) { *out = def; return CRANE_OK; }
    mark_used(c, section, key);
    *out = e->value;
    return CRANE_OK;
}

int crane_case_given(const crane_case *c, const char *section, const char *key)
{
    return find_entry((crane_case *)c, section, key) != NULL;
}

crane_result crane_case_fail(crane_case *c, const char *section, const char *key, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    case_entry *e = find_entry(c, section, key);
    if (e) return entry_error(c, e, "%s", msg);
    if (c->path)
        return set_error(c, "%s: [%s] %s: %s", c->path, section, key, msg);
    return set_error(c, "[%s] %s: %s", section, key, msg);
}

crane_result crane_case_check_output(crane_case *c, const char *section, const char *key, double rows, int columns)
{
    double bytes = rows * columns * 16.0;
    if (!(bytes <= c->sim.max_output_bytes))
        return crane_case_fail(c, section, key,
                               "%s output rows of %d columns, up to %.3g bytes, more than [sim] max_output_bytes = %s: "
                               "raise %s or [sim] max_output_bytes", N(rows).s, columns, bytes,
                               N(c->sim.max_output_bytes).s, key);
    return CRANE_OK;
}

void case_touch(crane_case *c, const char *section)
{
    for (int i = 0; i < c->ntouched; i++)
        if (!strcmp(c->touched[i], section)) return;
    if (c->ntouched < (int)(sizeof c->touched / sizeof c->touched[0]))
        snprintf(c->touched[c->ntouched++], sizeof c->touched[0], "%s", section);
}

crane_result crane_case_check_unused(crane_case *c)
{
    if (c->status) return c->status;
    for (int i = 0; i < c->n; i++) {
        case_entry *e = &c->e[i];
        if (e->used) continue;
        int touched = 0;
        for (int k = 0; k < c->ntouched; k++)
            if (!strcmp(c->touched[k], e->section)) touched = 1;
        if (touched)
            return entry_error(c, e, "unknown key");
    }
    return CRANE_OK;
}

/* ---- the model's sections -------------------------------------------- */

typedef struct keyspec {
    const char *key;
    double *dst;
    double scale;  /* multiply the value (deg -> rad) */
    int check;     /* KEY_* */
} keyspec;
enum { KEY_ANY = 0, KEY_POS, KEY_NONNEG };

static crane_result read_keys(crane_case *c, const char *section, const keyspec *ks)
{
    case_touch(c, section);
    for (int i = 0; i < c->n; i++) {
        case_entry *e = &c->e[i];
        if (strcmp(e->section, section) || e->used) continue;
        const keyspec *k = ks;
        while (k->key && strcmp(k->key, e->key)) k++;
        if (!k->key) {
            char known[1200] = "";
            for (const keyspec *q = ks; q->key; q++) {
                strncat(known, q->key, sizeof known - strlen(known) - 2);
                if (q[1].key) strncat(known, " ", sizeof known - strlen(known) - 1);
            }
            return entry_error(c, e, "unknown key (known: %s)", known);
        }
        /* later entries (from --set) override earlier ones: read the last */
        case_entry *last = find_entry(c, section, e->key);
        mark_used(c, section, e->key);
        double v;
        if (entry_number(c, last, &v)) return CRANE_ERR_INPUT;
        if (k->check == KEY_POS && !(v > 0.0))
            return entry_error(c, last, "must be positive, got %s", N(v).s);
        if (k->check == KEY_NONNEG && !(v >= 0.0))
            return entry_error(c, last, "must not be negative, got %s", N(v).s);
        *k->dst = v * k->scale;
    }
    return CRANE_OK;
}

static crane_result parse_profile(crane_case *c, case_entry *e, double scale, crane_profile *pr)
{
    e->used = 1;
    const char *s = e->value;
    int cap = 8, n = 0;
    double *acc = rtg_malloc((size_t)cap * sizeof *acc), *dur = rtg_malloc((size_t)cap * sizeof *dur);
    if (!acc || !dur) { rtg_free(acc); rtg_free(dur); return CRANE_ERR_NOMEM; }
    int piece = 1;
    while (*s) {
        while (isspace((unsigned char)*s)) s++;
        if (!*s) break;
        char *end;
        double a = strtod(s, &end);
        if (end == s || !isfinite(a)) {
            rtg_free(acc); rtg_free(dur);
            return entry_error(c, e, "piece %d: expected 'VALUE for SECONDS', got '%s'", piece, s);
        }
        s = end;
        while (isspace((unsigned char)*s)) s++;
        if (strncmp(s, "for", 3) || !isspace((unsigned char)s[3])) {
            rtg_free(acc); rtg_free(dur);
            return entry_error(c, e, "piece %d: expected 'for' after %s", piece, N(a).s);
        }
        s += 3;
        double d = strtod(s, &end);
        if (end == s || !isfinite(d) || !(d > 0.0)) {
            rtg_free(acc); rtg_free(dur);
            return entry_error(c, e, "piece %d: duration must be a positive number of seconds", piece);
        }
        s = end;
        while (isspace((unsigned char)*s)) s++;
        if (*s == ',') s++;
        else if (*s) {
            rtg_free(acc); rtg_free(dur);
            return entry_error(c, e, "piece %d: expected ',' between pieces, got '%s'", piece, s);
        }
        if (n == cap) {
            cap *= 2;
            double *na = rtg_realloc(acc, (size_t)cap * sizeof *na);
            if (!na) { rtg_free(acc); rtg_free(dur); return CRANE_ERR_NOMEM; }
            acc = na;
            double *nd = rtg_realloc(dur, (size_t)cap * sizeof *nd);
            if (!nd) { rtg_free(acc); rtg_free(dur); return CRANE_ERR_NOMEM; }
            dur = nd;
        }
        acc[n] = a * scale;
        dur[n] = d;
        n++;
        piece++;
    }
    rtg_free(pr->acc);
    rtg_free(pr->dur);
    pr->acc = acc;
    pr->dur = dur;
    pr->n = n;
    return CRANE_OK;
}

static const char *const coord_key[CRANE_NU] = {"x_v", "y_v", "theta_v_deg", "x_T", "l"};
static const char *const coord_what[CRANE_NU] = {"gantry X", "gantry Y", "gantry yaw", "trolley", "hoist"};

/* Check a piecewise-constant acceleration profile against the limits:
 * |acc|, |velocity| (piecewise linear: its extremes are at the switches),
 * and the position range (piecewise quadratic: extremes at switches or
 * where the velocity crosses zero), up to t_end. */
static crane_result check_profile(crane_case *c, case_entry *e, int i)
{
    const crane_profile *pr = &c->inputs[i];
    const crane_limits *L = &c->limits;
    double deg = (i == CRANE_THETA_V) ? 180.0 / M_PI : 1.0;
    double x = c->x0[i], v = c->x0[CRANE_RATE(i)], t = 0.0;
    double lo = -INFINITY, hi = INFINITY;
    if (i == CRANE_X_T) { lo = L->trolley_min; hi = L->trolley_max; }
    if (i == CRANE_L) { lo = L->cable_min; hi = L->cable_max; }
    const double tol = 1e-9;
    for (int k = 0; k <= pr->n; k++) {
        double a = k < pr->n ? pr->acc[k] : 0.0;
        double d = k < pr->n ? pr->dur[k] : c->sim.t_end - t;
        if (d <= 0.0) break;
        if (fabs(a) > L->acc[i] * (1.0 + tol))
            return entry_error(c, e, "piece %d: %s acceleration %s exceeds the limit %s", k + 1, coord_what[i],
                               N(a * deg).s, N(L->acc[i] * deg).s);
        double v1 = v + a * d;
        if (fabs(v1) > L->vel[i] * (1.0 + tol) + 1e-12)
            return entry_error(c, e, "%s speed reaches %s at t = %.6g s, above the limit %s", coord_what[i],
                               N(fabs(v1) * deg).s, t + d, N(L->vel[i] * deg).s);
        double xs[3] = {x, x + v * d + 0.5 * a * d * d, x};
        int nx = 2;
        if (a != 0.0) {
            double tz = -v / a;
            if (tz > 0.0 && tz < d) xs[nx++] = x + v * tz + 0.5 * a * tz * tz;
        }
        for (int j = 0; j < nx; j++)
            if (xs[j] < lo - 1e-9 || xs[j] > hi + 1e-9)
                return entry_error(c, e, "%s position %s leaves its range [%s, %s] before t = %.6g s",
                                   coord_what[i], N(xs[j]).s, N(lo).s, N(hi).s, t + d);
        x = xs[1];
        v = v1;
        t += d;
    }
    return CRANE_OK;
}

/* [inputs] keys of crane logs (model/motion.c, rtg fit): 1 if e is one
 * (an error is then on the case), 0 otherwise */
static int log_key(crane_case *c, case_entry *e)
{
    static const char *const noise_keys[CRANE_NU + 4] = {"noise_x_v", "noise_y_v", "noise_theta_v_deg", "noise_x_T",
                                                         "noise_l", "noise_x_s", "noise_y_s", "noise_z_s",
                                                         "noise_theta_s_deg"};
    double v;
    for (int k = 0; k < CRANE_NU + 4; k++)
        if (!strcmp(e->key, noise_keys[k])) {
            if (entry_number(c, e, &v)) return 1;
            if (!(v > 0.0)) { entry_error(c, e, "must be positive, got %g", v); return 1; }
            c->noise[k] = v * (strstr(e->key, "_deg") ? M_PI / 180.0 : 1.0);
            return 1;
        }
    if (!strcmp(e->key, "clip")) {
        e->used = 1;
        if (!strcmp(e->value, "true") || !strcmp(e->value, "1")) c->clip = 1;
        else if (!strcmp(e->value, "false") || !strcmp(e->value, "0")) c->clip = 0;
        else entry_error(c, e, "expected true or false, got '%s'", e->value);
        return 1;
    }
    if (!strcmp(e->key, "file_from")) {
        if (entry_number(c, e, &v)) return 1;
        c->file_from = v;
        return 1;
    }
    if (!strcmp(e->key, "cable_offset")) {
        if (entry_number(c, e, &v)) return 1;
        c->cable_offset = v;
        return 1;
    }
    return 0;
}

static crane_result read_inputs(crane_case *c)
{
    case_touch(c, "inputs");
    for (int i = 0; i < c->n; i++) {
        case_entry *e = &c->e[i];
        if (strcmp(e->section, "inputs")) continue;
        int k;
        for (k = 0; k < CRANE_NU; k++)
            if (!strcmp(e->key, coord_key[k])) break;
        case_entry *last = find_entry(c, "inputs", e->key);
        if (k < CRANE_NU) {
            e->used = 1;
            if (last != e) continue;
            crane_result rc = parse_profile(c, e, k == CRANE_THETA_V ? M_PI / 180.0 : 1.0, &c->inputs[k]);
            if (rc) return rc;
            c->input_entry[k] = e;
        } else if (!strcmp(e->key, "file")) {
            e->used = 1;
            if (last != e) continue;
            c->motion_entry = e;
        } else if (!strcmp(e->key, "spline_dt")) {
            double v;
            if (entry_number(c, e, &v)) return CRANE_ERR_INPUT;
            if (!(v > 0.0)) return entry_error(c, e, "must be positive, got %s", N(v).s);
            c->spline_dt = v;
        } else if (log_key(c, e)) {
            if (c->status) return CRANE_ERR_INPUT;
        } else {
            return entry_error(c, e, "unknown key (known: x_v y_v theta_v_deg x_T l file spline_dt noise_x_v noise_y_v "
                                     "noise_theta_v_deg noise_x_T noise_l noise_x_s noise_y_s noise_z_s "
                                     "noise_theta_s_deg clip file_from cable_offset)");
        }
    }
    return CRANE_OK;
}

static crane_result read_model_sections(crane_case *c)
{
    crane_params *p = &c->params;
    crane_limits *L = &c->limits;
    const double D = M_PI / 180.0;
    /* crane */
    case_touch(c, "crane");
    case_entry *hm = find_entry(c, "crane", "hoist_model");
    if (hm) {
        mark_used(c, "crane", "hoist_model");
        if (!strcmp(hm->value, "none")) p->hoist = CRANE_HOIST_NONE;
        else if (!strcmp(hm->value, "quadratic")) p->hoist = CRANE_HOIST_QUADRATIC;
        else if (!strcmp(hm->value, "exact")) p->hoist = CRANE_HOIST_EXACT;
        else return entry_error(c, hm, "expected none, quadratic or exact, got '%s'", hm->value);
    }
    case_entry *km = find_entry(c, "crane", "model");
    if (km) {
        mark_used(c, "crane", "model");
        if (!strcmp(km->value, "mcm")) p->kind = CRANE_MODEL_MCM;
        else if (!strcmp(km->value, "cables")) p->kind = CRANE_MODEL_CABLES;
        else return entry_error(c, km, "expected mcm or cables, got '%s'", km->value);
    }
    const keyspec crane_keys[] = {
        {"width", &p->a, 1, KEY_POS}, {"length", &p->b, 1, KEY_POS}, {"mass", &p->m_s, 1, KEY_POS},
        {"inertia", &p->I_s, 1, KEY_POS}, {"damping_r", &p->D_r, 1, KEY_NONNEG},
        {"damping_alpha", &p->D_alpha, 1, KEY_NONNEG}, {"damping_theta", &p->D_theta, 1, KEY_NONNEG},
        {"trolley_height", &p->z_T, 1, KEY_ANY}, {"g", &p->g, 1, KEY_POS},
        {"cable_EA", &p->EA, 1, KEY_POS}, {"cable_damping", &p->cable_damping, 1, KEY_NONNEG},
        {"hoist_model", NULL, 1, 0}, {"model", NULL, 1, 0}, {NULL, NULL, 0, 0}};
    if (read_keys(c, "crane", crane_keys)) return CRANE_ERR_INPUT;
    /* limits */
    const keyspec lim_keys[] = {
        {"gantry_acc", &L->acc[CRANE_X_V], 1, KEY_POS}, {"gantry_vel", &L->vel[CRANE_X_V], 1, KEY_POS},
        {"yaw_acc_deg", &L->acc[CRANE_THETA_V], D, KEY_POS}, {"yaw_vel_deg", &L->vel[CRANE_THETA_V], D, KEY_POS},
        {"trolley_acc", &L->acc[CRANE_X_T], 1, KEY_POS}, {"trolley_vel", &L->vel[CRANE_X_T], 1, KEY_POS},
        {"hoist_acc", &L->acc[CRANE_L], 1, KEY_POS}, {"hoist_vel", &L->vel[CRANE_L], 1, KEY_POS},
        {"cable_min", &L->cable_min, 1, KEY_POS}, {"cable_max", &L->cable_max, 1, KEY_POS},
        {"trolley_min", &L->trolley_min, 1, KEY_ANY}, {"trolley_max", &L->trolley_max, 1, KEY_ANY},
        {NULL, NULL, 0, 0}};
    if (read_keys(c, "limits", lim_keys)) return CRANE_ERR_INPUT;
    L->acc[CRANE_Y_V] = L->acc[CRANE_X_V];
    L->vel[CRANE_Y_V] = L->vel[CRANE_X_V];
    if (!(L->cable_min < L->cable_max))
        return crane_case_fail(c, "limits", crane_case_given(c, "limits", "cable_max") ? "cable_max" : "cable_min",
                               "cable_max %s must exceed cable_min %s", N(L->cable_max).s, N(L->cable_min).s);
    if (!(L->trolley_min < L->trolley_max))
        return crane_case_fail(c, "limits", crane_case_given(c, "limits", "trolley_max") ? "trolley_max" : "trolley_min",
                               "trolley_max %s must exceed trolley_min %s", N(L->trolley_max).s, N(L->trolley_min).s);
    /* sim */
    crane_simopts *so = &c->sim;
    const keyspec sim_keys[] = {{"t_end", &so->t_end, 1, KEY_POS}, {"dt_out", &so->dt_out, 1, KEY_POS},
                                {"rtol", &so->rtol, 1, KEY_POS},   {"atol", &so->atol, 1, KEY_POS},
                                {"dt_rk4", &so->dt_rk4, 1, KEY_POS}, {"max_steps", &so->max_steps, 1, KEY_POS},
                                {"h_min", &so->h_min, 1, KEY_NONNEG},
                                {"max_output_bytes", &so->max_output_bytes, 1, KEY_ANY},
                                {"method", NULL, 1, 0},
                                {NULL, NULL, 0, 0}};
    case_entry *me = find_entry(c, "sim", "method");
    if (me) {
        mark_used(c, "sim", "method");
        if (!strcmp(me->value, "cvodes")) so->method = CRANE_METHOD_CVODES;
        else if (!strcmp(me->value, "rk4")) so->method = CRANE_METHOD_RK4;
        else if (!strcmp(me->value, "erk")) so->method = CRANE_METHOD_ERK;
        else return entry_error(c, me, "expected cvodes, erk or rk4, got '%s'", me->value);
    }
    if (read_keys(c, "sim", sim_keys)) return CRANE_ERR_INPUT;
    if (so->max_steps != floor(so->max_steps) || so->max_steps > 1e9)
        return crane_case_fail(c, "sim", "max_steps", "expected a whole number of steps up to 1e9, got %s", N(so->max_steps).s);
    if (so->rtol >= 0.1) return crane_case_fail(c, "sim", "rtol", "rtol %s is too loose (must be below 0.1)", N(so->rtol).s);
    /* the trajectory CSV's size, estimated before anything runs: rows times
     * the widest row (16 or 20 columns of up to 16 characters) */
    if (!(so->max_output_bytes >= 1.0))
        return crane_case_fail(c, "sim", "max_output_bytes", "must be at least 1, got %s", N(so->max_output_bytes).s);
    {
        double rows = floor(so->t_end / so->dt_out) + 1.0;
        double bytes = rows * (p->kind == CRANE_MODEL_CABLES ? 20 : 16) * 16.0;
        if (bytes > so->max_output_bytes)
            return crane_case_fail(c, "sim", blame(c, "sim", "dt_out", "t_end"),
                                   "%s output rows (t_end / dt_out + 1), up to %.3g bytes of trajectory, more than "
                                   "[sim] max_output_bytes = %s: raise dt_out, shorten t_end or raise max_output_bytes",
                                   N(rows).s, bytes, N(so->max_output_bytes).s);
    }
    if (so->method == CRANE_METHOD_RK4 && so->t_end / so->dt_rk4 > 1e12)
        return crane_case_fail(c, "sim", blame(c, "sim", "dt_rk4", "t_end"),
                               "t_end / dt_rk4 = %s RK4 steps is more than 10^12: raise dt_rk4 or shorten t_end",
                               N(so->t_end / so->dt_rk4).s);
    /* move (before initial: the ch. 7 task derives the start from it) */
    crane_move *mv = &c->move;
    const keyspec move_keys[] = {
        {"target", &mv->target, 1, KEY_ANY}, {"d0", &mv->d0, 1, KEY_ANY},
        {"cable_start", &mv->cable_start, 1, KEY_POS}, {"cable_end", &mv->cable_end, 1, KEY_POS},
        {"landing_tolerance", &mv->landing_tolerance, 1, KEY_POS},
        {"sway_tolerance", &mv->sway_tolerance, 1, KEY_POS},
        {"gantry_d0", &mv->gantry_d0, 1, KEY_ANY}, {"target_y", &mv->target_y, 1, KEY_ANY},
        {"theta_v_end_deg", &mv->theta_v_end, D, KEY_ANY}, {"skew_tolerance_deg", &mv->skew_tolerance, D, KEY_POS},
        {NULL, NULL, 0, 0}};
    if (read_keys(c, "move", move_keys)) return CRANE_ERR_INPUT;
    /* initial */
    double *x = c->x0;
    const keyspec init_keys[] = {
        {"x_v", &x[CRANE_X_V], 1, KEY_ANY}, {"y_v", &x[CRANE_Y_V], 1, KEY_ANY},
        {"theta_v_deg", &x[CRANE_THETA_V], D, KEY_ANY}, {"x_T", &x[CRANE_X_T], 1, KEY_ANY},
        {"l", &x[CRANE_L], 1, KEY_POS}, {"r_x", &x[CRANE_R_X], 1, KEY_ANY}, {"r_y", &x[CRANE_R_Y], 1, KEY_ANY},
        {"theta_s_deg", &x[CRANE_THETA_S], D, KEY_ANY},
        {"v_x_v", &x[CRANE_RATE(CRANE_X_V)], 1, KEY_ANY}, {"v_y_v", &x[CRANE_RATE(CRANE_Y_V)], 1, KEY_ANY},
        {"v_theta_v_deg", &x[CRANE_RATE(CRANE_THETA_V)], D, KEY_ANY},
        {"v_x_T", &x[CRANE_RATE(CRANE_X_T)], 1, KEY_ANY}, {"v_l", &x[CRANE_RATE(CRANE_L)], 1, KEY_ANY},
        {"v_r_x", &x[CRANE_RATE(CRANE_R_X)], 1, KEY_ANY}, {"v_r_y", &x[CRANE_RATE(CRANE_R_Y)], 1, KEY_ANY},
        {"v_theta_s_deg", &x[CRANE_RATE(CRANE_THETA_S)], D, KEY_ANY}, {NULL, NULL, 0, 0}};
    /* A case with a [move] d0 starts there: the trolley at global
     * X = target + d0 and the cable at cable_start. The thesis (ch. 7) puts
     * the container at the origin and the vehicle centre at x_v = 8 m, so a
     * trolley inside its range starts on the +X side (D_x = x_c - x_T0 =
     * -d0). Explicit [initial] keys win. */
    if (crane_case_given(c, "move", "d0") && !crane_case_given(c, "initial", "x_T")) {
        double xv = x[CRANE_X_V];
        case_entry *ev = find_entry(c, "initial", "x_v");
        if (ev && parse_number(ev->value, &xv)) return entry_number(c, ev, &xv);
        x[CRANE_X_T] = mv->target + mv->d0 - xv;
    }
    if (crane_case_given(c, "move", "cable_start") && !crane_case_given(c, "initial", "l"))
        x[CRANE_L] = mv->cable_start;
    if (read_keys(c, "initial", init_keys)) return CRANE_ERR_INPUT;
    /* The trolley start from d0 is target + d0 - x_v in floating point:
     * d0 = 17.1 on the ch. 7 crane gives 9.100000000000001 for the range
     * end 9.1. A start within 1e-12 m of an end of the range is accepted
     * (also from [initial] x_T) and set onto it, so the model and the
     * planner (plan_spec_from_case does the same) see one start. */
    if (x[CRANE_X_T] > L->trolley_max && x[CRANE_X_T] <= L->trolley_max + 1e-12) x[CRANE_X_T] = L->trolley_max;
    if (x[CRANE_X_T] < L->trolley_min && x[CRANE_X_T] >= L->trolley_min - 1e-12) x[CRANE_X_T] = L->trolley_min;
    /* state checks; the cable length comes from [initial] l, else from
     * [move] cable_start: blame the key the user wrote */
    const int l_from_move = !crane_case_given(c, "initial", "l") && crane_case_given(c, "move", "cable_start");
    const char *lsec = l_from_move ? "move" : "initial", *lkey = l_from_move ? "cable_start" : "l";
    double l = x[CRANE_L], r2 = x[CRANE_R_X] * x[CRANE_R_X] + x[CRANE_R_Y] * x[CRANE_R_Y];
    if (!(r2 < 0.99 * l * l)) {
        const char *rkey = crane_case_given(c, "initial", "r_x") ? "r_x" : crane_case_given(c, "initial", "r_y") ? "r_y" : NULL;
        return crane_case_fail(c, rkey ? "initial" : lsec, rkey ? rkey : lkey,
                               "swing radius %s m must be well below the cable length %s m", N(sqrt(r2)).s, N(l).s);
    }
    double R = crane_params_R(p);
    if (p->hoist != CRANE_HOIST_NONE && !(l > sqrt(2.0) * R))
        return crane_case_fail(c, lsec, lkey,
                               "cable length %s m must exceed sqrt(2) R = %.4g m for the rotating spreader "
                               "(hoist_model %s); use hoist_model = none for shorter cables",
                               N(l).s, sqrt(2.0) * R, p->hoist == CRANE_HOIST_EXACT ? "exact" : "quadratic");
    if (p->hoist == CRANE_HOIST_NONE &&
        (x[CRANE_THETA_S] != 0.0 || x[CRANE_RATE(CRANE_THETA_S)] != 0.0))
        return crane_case_fail(c, "initial", "theta_s_deg",
                               "the single-cable model (hoist_model = none) has no spreader rotation");
    if (l < L->cable_min - 1e-12 || l > L->cable_max + 1e-12)
        return crane_case_fail(c, lsec, lkey, "cable length %s m outside [cable_min, cable_max] = [%s, %s]",
                               N(l).s, N(L->cable_min).s, N(L->cable_max).s);
    if (x[CRANE_X_T] < L->trolley_min || x[CRANE_X_T] > L->trolley_max)
        return crane_case_fail(c, crane_case_given(c, "initial", "x_T") ? "initial" : "move",
                               crane_case_given(c, "initial", "x_T") ? "x_T" : "d0",
                               "trolley start x_T = %s m (vehicle frame) outside [trolley_min, trolley_max] = [%s, %s]",
                               N(x[CRANE_X_T]).s, N(L->trolley_min).s, N(L->trolley_max).s);
    /* inputs */
    if (read_inputs(c)) return CRANE_ERR_INPUT;
    for (int i = 0; i < CRANE_NU; i++)
        if (c->input_entry[i] && check_profile(c, c->input_entry[i], i)) return CRANE_ERR_INPUT;
    if (c->motion_entry && case_load_motion(c)) return c->status ? c->status : CRANE_ERR_INPUT;
    return CRANE_OK;
}

static void case_defaults(crane_case *c)
{
    /* the thesis data (model.md; ch. 6): spreader fully hoisted at rest */
    crane_params_default(&c->params);
    crane_limits_default(&c->limits);
    memset(c->x0, 0, sizeof c->x0);
    c->x0[CRANE_L] = 4.0;
    /* ch. 7 transfer move: container at the origin, lowered from 4 to 10 m */
    c->move.target = 0.0;
    c->move.d0 = 10.0;
    c->move.cable_start = 4.0;
    c->move.cable_end = 10.0;
    c->move.landing_tolerance = 0.025;
    c->move.sway_tolerance = 0.001;
    c->move.gantry_d0 = 0.0;
    c->move.target_y = NAN;
    c->move.theta_v_end = NAN;
    c->move.skew_tolerance = 0.1 * M_PI / 180.0;
    c->sim.t_end = 50.0;
    c->sim.dt_out = 0.05;
    c->sim.rtol = 1e-8;
    c->sim.atol = 1e-10;
    c->sim.method = CRANE_METHOD_CVODES;
    c->sim.dt_rk4 = 0.01;
    c->sim.max_steps = 200000;
    c->sim.max_output_bytes = 4e9;
    c->spline_dt = 0.5;
    c->file_from = NAN;
}

crane_case *crane_case_load(const char *path, int nset, const char *const *sets)
{
    crane_case *c = rtg_calloc(1, sizeof *c);
    if (!c) return NULL;
    case_defaults(c);
    if (path) {
        c->path = rtg_strdup(path);
        if (!c->path) { rtg_free(c); return NULL; }
        if (parse_file(c, c->path)) return c;
    }
    for (int i = 0; i < nset; i++)
        if (parse_set(c, sets[i])) return c;
    read_model_sections(c);
    return c;
}

crane_result crane_case_status(const crane_case *c) { return c->status; }
const char *crane_case_error(const crane_case *c) { return c->err; }
const char *crane_case_path(const crane_case *c) { return c->path; }
const crane_params *crane_case_params(const crane_case *c) { return &c->params; }
const crane_limits *crane_case_limits(const crane_case *c) { return &c->limits; }
const double *crane_case_initial(const crane_case *c) { return c->x0; }
const crane_profile *crane_case_inputs(const crane_case *c) { return c->inputs; }
int crane_case_has_motion_file(const crane_case *c) { return c->motion != NULL; }
const crane_move *crane_case_move(const crane_case *c) { return &c->move; }
const crane_simopts *crane_case_sim(const crane_case *c) { return &c->sim; }

void crane_case_free(crane_case *c)
{
    if (!c) return;
    for (int i = 0; i < c->n; i++) rtg_free(c->e[i].value);
    rtg_free(c->e);
    rtg_free(c->ht);
    for (int i = 0; i < CRANE_NU; i++) {
        rtg_free(c->inputs[i].acc);
        rtg_free(c->inputs[i].dur);
    }
    case_free_motion(c);
    rtg_free(c->path);
    rtg_free(c);
}

/* ---- input profiles, shared by the integrators ------------------------ */

double case_profile_at(const crane_profile *pr, double t)
{
    double t0 = 0.0;
    for (int k = 0; k < pr->n; k++) {
        if (t < t0 + pr->dur[k]) return pr->acc[k];
        t0 += pr->dur[k];
    }
    return 0.0;
}

int case_switch_times(const crane_case *c, double **out)
{
    int nsw = 0;
    for (int i = 0; i < CRANE_NU; i++) nsw += c->inputs[i].n;
    double *sw = rtg_malloc((size_t)(nsw + 2 + CRANE_NU) * sizeof *sw);
    if (!sw) return -1;
    int m = 0;
    double msw[1 + CRANE_NU];
    int nm = case_motion_switches(c, msw);
    for (int k = 0; k < nm; k++)
        if (msw[k] > 0 && msw[k] < c->sim.t_end) sw[m++] = msw[k];
    for (int i = 0; i < CRANE_NU; i++) {
        double t0 = 0.0;
        for (int k = 0; k < c->inputs[i].n; k++) {
            t0 += c->inputs[i].dur[k];
            if (t0 < c->sim.t_end) sw[m++] = t0;
        }
    }
    sw[m++] = c->sim.t_end;
    qsort(sw, (size_t)m, sizeof *sw, rtg_cmp_double);
    *out = sw;
    return m;
}
