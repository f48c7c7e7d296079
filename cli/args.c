/* args.c: the command-line options every command shares. */
#include <stdlib.h>
#include <string.h>

#include "crane.h"
#include "rtg_cli.h"
#include "rtg_util.h"

int rtg_parse_args(const char *cmd, int argc, char **argv, const rtg_opt *opts, int max_pos, rtg_args *a)
{
    memset(a, 0, sizeof *a);
    a->sets = rtg_calloc((size_t)(argc > 0 ? argc : 1), sizeof *a->sets);
    if (!a->sets) return rtg_fail(RTG_EXIT_FAIL, "out of memory");
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (!strcmp(arg, "--set") && i + 1 < argc) {
            a->sets[a->nset++] = argv[++i];
            continue;
        }
        if (!strncmp(arg, "--set=", 6)) {
            a->sets[a->nset++] = arg + 6;
            continue;
        }
        const rtg_opt *o = opts;
        for (; o && o->name; o++) {
            if (!strcmp(arg, o->name) || (o->alias && !strcmp(arg, o->alias))) {
                if (o->flag) *o->flag = 1;
                else if (i + 1 < argc) *o->value = argv[++i];
                else break; /* incomplete */
                goto next;
            }
            /* -jN */
            if (o->value && o->alias && strlen(o->alias) == 2 && !strncmp(arg, o->alias, 2) && arg[2]) {
                *o->value = arg + 2;
                goto next;
            }
        }
        if (arg[0] == '-' && arg[1]) {
            rtg_args_free(a);
            return rtg_fail(RTG_EXIT_USAGE, "%s: unknown or incomplete option '%s' (see rtg help %s)", cmd, arg, cmd);
        }
        if (a->npos >= max_pos || a->npos >= (int)(sizeof a->pos / sizeof a->pos[0])) {
            rtg_args_free(a);
            return rtg_fail(RTG_EXIT_USAGE, "%s: unexpected argument '%s'", cmd, arg);
        }
        a->pos[a->npos++] = arg;
    next:;
    }
    return RTG_EXIT_OK;
}

void rtg_args_free(rtg_args *a)
{
    rtg_free(a->sets);
    a->sets = NULL;
    a->nset = 0;
}

int rtg_parse_jobs(const char *cmd, const char *s, int *jobs)
{
    char *end;
    long j = strtol(s, &end, 10);
    if (end == s || *end || j < 1 || j > 256)
        return rtg_fail(RTG_EXIT_USAGE, "%s: -j %s: expected a number of threads from 1 to 256", cmd, s);
    *jobs = (int)j;
    return RTG_EXIT_OK;
}

int rtg_case_failed(const crane_case *c)
{
    if (!crane_case_status(c)) return RTG_EXIT_OK;
    int code = rtg_exit_status(RTG_MOD_CRANE, crane_case_status(c));
    return rtg_fail(code, "%s", crane_case_error(c));
}

int rtg_outputs_check(const char *const *paths, int n)
{
    rtg_out o[4] = {{0}};
    char err[1024];
    int k = 0, code = RTG_EXIT_OK;
    for (; k < n && k < 4; k++)
        if (paths[k] && rtg_out_open(&o[k], paths[k], err, sizeof err)) {
            code = rtg_fail(RTG_EXIT_USAGE, "%s", err);
            break;
        }
    while (k-- > 0)
        if (paths[k])
            rtg_out_abort(&o[k]);
    return code;
}

int rtg_output_write(const char *path, const char *cmd, const char *what, rtg_write_fn write, void *ctx)
{
    rtg_out o = {0};
    char err[1024];
    if (rtg_out_open(&o, path, err, sizeof err))
        return rtg_fail(RTG_EXIT_USAGE, "%s", err);
    const char *msg = write(ctx, o.f);
    if (msg) {
        rtg_out_abort(&o);
        return rtg_fail(RTG_EXIT_FAIL, "%s: %s%s%s", cmd, what ? what : "", what ? ": " : "", msg);
    }
    if (rtg_out_commit(&o, err, sizeof err))
        return rtg_fail(RTG_EXIT_FAIL, "%s", err);
    return RTG_EXIT_OK;
}
