/* rtg geomext: rotational hoist and geometrical extension of the four-cable
 * suspension for one pose (thesis ch. 3, 4; model/geom.c).
 *
 *   rtg geomext --theta-deg T --r R --l L --alpha-deg A [--width A --length B] [--json FILE]
 *
 * Prints one JSON object (keys of ../shared/interfaces.md plus a few more,
 * all SI, described in the help text of cli/main.c) to standard output, or
 * writes it atomically to FILE (a temporary file beside it, renamed when
 * complete). Exit status 0 done; 1 no configuration or solver failure;
 * 2 bad input, with the flag named. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "rtg_cli.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct flag {
    const char *name;
    double *dst;
    int required;
    int seen;
    const char *text; /* the value as given */
} flag;

static int parse_number(const char *name, const char *s, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
        return rtg_fail(RTG_EXIT_USAGE, "geomext: %s: '%s' is not a finite number", name, s);
    *out = v;
    return RTG_EXIT_OK;
}

static const char *flag_of_field(const char *field)
{
    if (!strcmp(field, "a"))
        return "--width";
    if (!strcmp(field, "b"))
        return "--length";
    if (!strcmp(field, "l"))
        return "--l";
    if (!strcmp(field, "r"))
        return "--r";
    if (!strcmp(field, "alpha"))
        return "--alpha-deg";
    return "--theta-deg";
}

/* four numbers, null where NaN (the JSON writer's rule for non-finite) */
static void json_four(rtg_json *j, const char *key, const double v[4])
{
    rtg_json_array(j, key);
    for (int i = 0; i < 4; i++)
        rtg_json_num(j, NULL, v[i], 15);
    rtg_json_end(j);
}

static void write_json(FILE *f, const crane_geom_pose *p, const crane_geom_hoist *h,
                       const crane_geom_ext a[4], const crane_geom_ext *b)
{
    double R = crane_geom_R(p->a, p->b);
    double cpsi = cos(h->psi);
    double q_quad = crane_geom_q_quadratic(R, p->l, p->theta_s);
    double e_relaxed[4], F[4];
    for (int i = 0; i < 4; i++) {
        e_relaxed[i] = a[i].e[i];
        F[i] = crane_geom_cable_load(b->e[i], p->l);
    }
    rtg_json j;
    rtg_json_init(&j, f);
    rtg_json_object(&j, NULL);
    rtg_json_num(&j, "theta_deg", p->theta_s * 180.0 / M_PI, 15);
    rtg_json_num(&j, "r", p->r, 15);
    rtg_json_num(&j, "l", p->l, 15);
    rtg_json_num(&j, "alpha_deg", p->alpha * 180.0 / M_PI, 15);
    rtg_json_num(&j, "width", p->a, 15);
    rtg_json_num(&j, "length", p->b, 15);
    rtg_json_num(&j, "R", R, 15);
    rtg_json_num(&j, "e_a", a[CRANE_GEOM_DH].e[CRANE_GEOM_DH], 15);
    json_four(&j, "e_a_relaxed", e_relaxed);
    rtg_json_num(&j, "delta_b", b->delta, 15);
    rtg_json_str(&j, "delta_b_definition", "sqrt(e_AE^2 + e_BF^2 + e_CG^2 + e_DH^2) of method [b] "
                                           "(thesis eqs 4.68-4.70); the RMS is delta_b / 2");
    json_four(&j, "extensions", b->e);
    rtg_json_num(&j, "rms_b", b->rms, 15);
    rtg_json_num(&j, "h_t", h->h_t, 15);
    rtg_json_num(&j, "h_rot_exact", h->h_r, 15);
    rtg_json_num(&j, "h_rot_quadratic", q_quad * cpsi, 15);
    rtg_json_num(&j, "q_exact", h->q, 15);
    rtg_json_num(&j, "q_quadratic", q_quad, 15);
    rtg_json_num(&j, "q_r0", crane_geom_q_r0(R, p->l, p->theta_s), 15);
    rtg_json_num(&j, "F_geom_N", crane_geom_cable_load(b->delta, p->l), 15);
    json_four(&j, "F_cables_N", F);
    rtg_json_num(&j, "E_Pa", (double)CRANE_GEOM_CABLE_E, 15);
    rtg_json_num(&j, "cable_diameter", (double)CRANE_GEOM_CABLE_D, 15);
    rtg_json_end(&j);
}

int cmd_geomext(int argc, char **argv)
{
    double theta_deg = 0.0, r = 0.0, l = 0.0, alpha_deg = 0.0, a = 1.765, b = 4.938;
    const char *json = NULL;
    flag flags[] = {
        {"--theta-deg", &theta_deg, 1, 0, ""}, {"--r", &r, 1, 0, ""},     {"--l", &l, 1, 0, ""},
        {"--alpha-deg", &alpha_deg, 1, 0, ""}, {"--width", &a, 0, 0, ""}, {"--length", &b, 0, 0, ""},
    };
    const size_t nflags = sizeof flags / sizeof flags[0];
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        const char *val = NULL;
        size_t len = strlen(arg);
        const char *eq = strchr(arg, '=');
        if (eq && !strncmp(arg, "--", 2)) {
            len = (size_t)(eq - arg);
            val = eq + 1;
        }
        if (len == 6 && !strncmp(arg, "--json", 6)) {
            if (!val) {
                if (i + 1 >= argc)
                    return rtg_fail(RTG_EXIT_USAGE, "geomext: --json needs a file name");
                val = argv[++i];
            }
            if (!*val)
                return rtg_fail(RTG_EXIT_USAGE, "geomext: --json needs a file name");
            json = val;
            continue;
        }
        flag *fl = NULL;
        for (size_t k = 0; k < nflags; k++)
            if (strlen(flags[k].name) == len && !strncmp(arg, flags[k].name, len))
                fl = &flags[k];
        if (!fl)
            return rtg_fail(RTG_EXIT_USAGE, "geomext: unknown argument '%s' (see rtg help geomext)",
                            arg);
        if (!val) {
            if (i + 1 >= argc)
                return rtg_fail(RTG_EXIT_USAGE, "geomext: %s needs a value", fl->name);
            val = argv[++i];
        }
        if (parse_number(fl->name, val, fl->dst) != RTG_EXIT_OK)
            return RTG_EXIT_USAGE;
        fl->seen = 1;
        fl->text = val;
    }
    for (size_t k = 0; k < nflags; k++)
        if (flags[k].required && !flags[k].seen)
            return rtg_fail(RTG_EXIT_USAGE, "geomext: %s is required (see rtg help geomext)",
                            flags[k].name);

    /* the geometry squares lengths: beyond 1e6 m (1e300 say) the squares
     * overflow or swallow the swing, and the construction would report
     * nonsense (a zero swing), so such lengths are refused here */
    for (size_t k = 1; k < nflags; k++)
        if (flags[k].dst != &alpha_deg && fabs(*flags[k].dst) > 1e6)
            return rtg_fail(RTG_EXIT_USAGE, "geomext: %s %s: at most 1e6 m (the geometry of a crane, in metres)",
                            flags[k].name, flags[k].text);

    /* the output (its temporary) before the computation: a bad path costs nothing */
    rtg_out out = {0};
    char err[1024];
    if (rtg_out_open(&out, json ? json : "-", err, sizeof err))
        return rtg_fail(RTG_EXIT_USAGE, "geomext: --json %s", err);

    crane_geom_pose p = {a, b, l, r, alpha_deg * M_PI / 180.0, theta_deg * M_PI / 180.0};
    const char *field = NULL;
    char why[256];
    int code = RTG_EXIT_OK;
    crane_geom_hoist h;
    crane_geom_ext ea[4], eb;
    crane_result rc;
    if (crane_geom_check(&p, &field, why, sizeof why) != CRANE_OK) {
        code = rtg_fail(RTG_EXIT_USAGE, "geomext: %s: %s", flag_of_field(field), why);
        goto fail;
    }
    if (crane_geom_hoist_exact(&p, &h) != CRANE_OK) {
        code = rtg_fail(RTG_EXIT_FAIL, "geomext: the rotational hoist construction failed");
        goto fail;
    }
    /* e_a (relaxing D-H) is required; the other relaxed cables are written
     * as null where no configuration exists (extreme poses) */
    for (int k = 0; k < 4; k++)
        if (crane_geom_ext_a(&p, k, &ea[k]) != CRANE_OK) {
            if (k == CRANE_GEOM_DH) {
                code = rtg_fail(RTG_EXIT_FAIL, "geomext: method [a]: no position with cable D-H relaxed and the "
                                               "other three of length l (pose too extreme)");
                goto fail;
            }
            ea[k].e[k] = NAN;
        }
    rc = crane_geom_ext_b(&p, &eb);
    if (rc != CRANE_OK) {
        code = rtg_fail(RTG_EXIT_FAIL, "geomext: method [b]: the least-squares orientation %s",
                        rc == CRANE_ERR_NOMEM ? "could not be set up (out of memory)" : "did not converge");
        goto fail;
    }
    write_json(out.f, &p, &h, ea, &eb);
    if (rtg_out_commit(&out, err, sizeof err))
        return rtg_fail(RTG_EXIT_FAIL, "geomext: --json %s", err);
    return RTG_EXIT_OK;
fail:
    rtg_out_abort(&out);
    return code;
}
