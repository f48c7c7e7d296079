/* rtg_cli.h: the front end's shared helpers (cli/ only). */
#ifndef RTG_CLI_H
#define RTG_CLI_H

#include <stdio.h>

/* Exit statuses of ../shared/interfaces.md */
enum { RTG_EXIT_OK = 0, RTG_EXIT_FAIL = 1, RTG_EXIT_USAGE = 2 };

/* One entry per command, each in cli/cmd_<name>.c. */
int cmd_simulate(int argc, char **argv);
int cmd_plan(int argc, char **argv);
int cmd_batch(int argc, char **argv);
int cmd_fuzzy(int argc, char **argv);
int cmd_tune(int argc, char **argv);
/* rtg tune's 3D branch (a case with [tune] moves3d; cmd_tune3d.c): takes c. */
struct crane_case;
int cmd_tune3d(struct crane_case *c, const char *case_path, const char *fis, const char *out_path,
               const char *json_path, long seed, int jobs);
int cmd_bench(int argc, char **argv);
int cmd_geomext(int argc, char **argv);
int cmd_fit(int argc, char **argv);
/* A case replaying a log: one stderr note per motor column (smoothing,
 * residual RMS, fitted peak speed and acceleration; cli/cmd_fit.c). */
struct crane_case;
void rtg_motion_note(const struct crane_case *c);

/* The one mapping of a module's result (0 OK, negative failures, positive
 * informative successes) to an exit status (cli/exit.c). */
typedef enum rtg_module { RTG_MOD_UTIL, RTG_MOD_CRANE, RTG_MOD_FUZZY, RTG_MOD_PLAN, RTG_MOD_TUNE } rtg_module;
int rtg_exit_status(rtg_module m, int result);

/* The usage line of a command (cli/main.c's table, the one place usage
 * texts are kept). */
const char *rtg_usage(const char *cmd);

/* Print "rtg: msg" to stderr; returns code. */
int rtg_fail(int code, const char *fmt, ...);


/* Options shared by the commands (cli/args.c). Each rtg_opt is a named
 * option taking one value (value != NULL) or a flag (flag != NULL); alias
 * is a second spelling ("-j" also accepts "-jN"). --set KEY=VALUE (or
 * --set=KEY=VALUE) is repeatable and collected in sets. At most max_pos
 * positional arguments. Returns RTG_EXIT_OK, or the exit status with the
 * message printed (nothing to free then); otherwise free with rtg_args_free. */
typedef struct rtg_opt {
    const char *name;
    const char *alias;
    const char **value;
    int *flag;
} rtg_opt;
typedef struct rtg_args {
    const char **sets;
    int nset;
    const char *pos[4];
    int npos;
} rtg_args;
int rtg_parse_args(const char *cmd, int argc, char **argv, const rtg_opt *opts, int max_pos, rtg_args *a);
void rtg_args_free(rtg_args *a);
/* "-j N": 1..256 threads; returns RTG_EXIT_OK or RTG_EXIT_USAGE (printed) */
int rtg_parse_jobs(const char *cmd, const char *s, int *jobs);
/* A case that failed to load or validate: print its "file:line: ..." and
 * return the exit status (1 out of memory, 2 bad input); 0 when it is fine. */
struct crane_case;
int rtg_case_failed(const struct crane_case *c);

/* Output files of a long run (cli/args.c): rtg_outputs_check opens and
 * drops each of the n paths (NULL ones skipped) before the run starts, so
 * a bad path costs nothing; returns 0 or RTG_EXIT_USAGE (printed).
 * rtg_output_write writes one through its temporary: write(ctx, f) returns
 * 0 or a message (the file is then not written, "cmd: what: message");
 * returns RTG_EXIT_OK or the exit status (printed). */
int rtg_outputs_check(const char *const *paths, int n);
typedef const char *(*rtg_write_fn)(void *ctx, FILE *f);
int rtg_output_write(const char *path, const char *cmd, const char *what, rtg_write_fn write, void *ctx);

#endif
