/* rtg_cli.h: the front end's shared helpers (cli/ only). */
#ifndef RTG_CLI_H
#define RTG_CLI_H

/* Exit statuses of ../shared/interfaces.md */
enum { RTG_EXIT_OK = 0, RTG_EXIT_FAIL = 1, RTG_EXIT_USAGE = 2 };

/* One entry per command, each in cli/cmd_<name>.c. */
int cmd_simulate(int argc, char **argv);
int cmd_plan(int argc, char **argv);
int cmd_batch(int argc, char **argv);
int cmd_fuzzy(int argc, char **argv);
int cmd_tune(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_geomext(int argc, char **argv);

/* Print "rtg: msg" to stderr; returns code. */
int rtg_fail(int code, const char *fmt, ...);


#endif
