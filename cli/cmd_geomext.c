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
#include <sys/stat.h>
#include <unistd.h>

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

/* JSON array of four numbers, null for NaN */
static void json_array(FILE *f, const char *key, const double v[4], int last)
{
    fprintf(f, "  \"%s\": [", key);
    for (int i = 0; i < 4; i++) {
        if (isnan(v[i]))
            fprintf(f, "null");
        else
            fprintf(f, "%.15g", v[i]);
        fprintf(f, "%s", i < 3 ? ", " : "");
    }
    fprintf(f, "]%s\n", last ? "" : ",");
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
    fprintf(f, "{\n");
    fprintf(f, "  \"theta_deg\": %.15g,\n  \"r\": %.15g,\n  \"l\": %.15g,\n  \"alpha_deg\": %.15g,\n",
            p->theta_s * 180.0 / M_PI, p->r, p->l, p->alpha * 180.0 / M_PI);
    fprintf(f, "  \"width\": %.15g,\n  \"length\": %.15g,\n  \"R\": %.15g,\n", p->a, p->b, R);
    fprintf(f, "  \"e_a\": %.15g,\n", a[CRANE_GEOM_DH].e[CRANE_GEOM_DH]);
    json_array(f, "e_a_relaxed", e_relaxed, 0);
    fprintf(f, "  \"delta_b\": %.15g,\n", b->delta);
    fprintf(f, "  \"delta_b_definition\": \"sqrt(e_AE^2 + e_BF^2 + e_CG^2 + e_DH^2) of method [b] "
               "(thesis eqs 4.68-4.70); the RMS is delta_b / 2\",\n");
    json_array(f, "extensions", b->e, 0);
    fprintf(f, "  \"rms_b\": %.15g,\n", b->rms);
    fprintf(f, "  \"h_t\": %.15g,\n", h->h_t);
    fprintf(f, "  \"h_rot_exact\": %.15g,\n", h->h_r);
    fprintf(f, "  \"h_rot_quadratic\": %.15g,\n", q_quad * cpsi);
    fprintf(f, "  \"q_exact\": %.15g,\n", h->q);
    fprintf(f, "  \"q_quadratic\": %.15g,\n", q_quad);
    fprintf(f, "  \"q_r0\": %.15g,\n", crane_geom_q_r0(R, p->l, p->theta_s));
    fprintf(f, "  \"F_geom_N\": %.15g,\n", crane_geom_cable_load(b->delta, p->l));
    json_array(f, "F_cables_N", F, 0);
    fprintf(f, "  \"E_Pa\": %.15g,\n  \"cable_diameter\": %.15g\n}\n", (double)CRANE_GEOM_CABLE_E,
            (double)CRANE_GEOM_CABLE_D);
}

/* write into a temporary file beside path, rename when complete */
static int write_atomic(const char *path, const crane_geom_pose *p, const crane_geom_hoist *h,
                        const crane_geom_ext a[4], const crane_geom_ext *b)
{
    size_t n = strlen(path);
    char *tmp = rtg_malloc(n + 16);
    if (!tmp)
        return rtg_fail(RTG_EXIT_FAIL, "geomext: out of memory");
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".tmp.XXXXXX", 12);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int rc = rtg_fail(RTG_EXIT_USAGE, "geomext: --json: cannot create a file beside '%s': %s",
                          path, strerror(errno));
        rtg_free(tmp);
        return rc;
    }
    mode_t mask = umask(0); /* mkstemp makes 0600: give the file the usual mode */
    umask(mask);
    (void)fchmod(fd, (mode_t)(0666 & ~mask));
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        unlink(tmp);
        rtg_free(tmp);
        return rtg_fail(RTG_EXIT_USAGE, "geomext: --json: cannot write '%s'", path);
    }
    write_json(f, p, h, a, b);
    int bad = ferror(f);
    bad |= fflush(f) != 0;
    bad |= fsync(fileno(f)) != 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        int rc = rtg_fail(RTG_EXIT_USAGE, "geomext: --json: cannot write '%s': %s", path,
                          strerror(errno));
        unlink(tmp);
        rtg_free(tmp);
        return rc;
    }
    rtg_free(tmp);
    return RTG_EXIT_OK;
}

int cmd_geomext(int argc, char **argv)
{
    double theta_deg = 0.0, r = 0.0, l = 0.0, alpha_deg = 0.0, a = 1.765, b = 4.938;
    const char *json = NULL;
    flag flags[] = {
        {"--theta-deg", &theta_deg, 1, 0}, {"--r", &r, 1, 0},         {"--l", &l, 1, 0},
        {"--alpha-deg", &alpha_deg, 1, 0}, {"--width", &a, 0, 0},     {"--length", &b, 0, 0},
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
    }
    for (size_t k = 0; k < nflags; k++)
        if (flags[k].required && !flags[k].seen)
            return rtg_fail(RTG_EXIT_USAGE, "geomext: %s is required (see rtg help geomext)",
                            flags[k].name);

    crane_geom_pose p = {a, b, l, r, alpha_deg * M_PI / 180.0, theta_deg * M_PI / 180.0};
    const char *field = NULL;
    char why[256];
    if (crane_geom_check(&p, &field, why, sizeof why) != CRANE_OK)
        return rtg_fail(RTG_EXIT_USAGE, "geomext: %s: %s", flag_of_field(field), why);

    crane_geom_hoist h;
    crane_geom_ext ea[4], eb;
    if (crane_geom_hoist_exact(&p, &h) != CRANE_OK)
        return rtg_fail(RTG_EXIT_FAIL, "geomext: the rotational hoist construction failed");
    /* e_a (relaxing D-H) is required; the other relaxed cables are written
     * as null where no configuration exists (extreme poses) */
    for (int k = 0; k < 4; k++)
        if (crane_geom_ext_a(&p, k, &ea[k]) != CRANE_OK) {
            if (k == CRANE_GEOM_DH)
                return rtg_fail(RTG_EXIT_FAIL,
                                "geomext: method [a]: no position with cable D-H relaxed and the "
                                "other three of length l (pose too extreme)");
            ea[k].e[k] = NAN;
        }
    crane_result rc = crane_geom_ext_b(&p, &eb);
    if (rc != CRANE_OK)
        return rtg_fail(RTG_EXIT_FAIL, "geomext: method [b]: the least-squares orientation %s",
                        rc == CRANE_ERR_NOMEM ? "could not be set up (out of memory)"
                                              : "did not converge");
    if (!json) {
        write_json(stdout, &p, &h, ea, &eb);
        if (fflush(stdout) != 0 || ferror(stdout))
            return rtg_fail(RTG_EXIT_FAIL, "geomext: cannot write to standard output");
        return RTG_EXIT_OK;
    }
    return write_atomic(json, &p, &h, ea, &eb);
}
