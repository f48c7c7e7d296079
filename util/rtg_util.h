/* rtg_util.h: the small utility layer under every module (public header of
 * util/, prefix rtg_): one allocator, one clock, one median, one
 * parallel-for, one atomic-output scheme, one JSON writer.
 *
 * Nothing here knows about cranes. Conventions as everywhere in rtg: a
 * function returning int returns RTG_OK (0) on success and a negative
 * RTG_ERR_* on failure, with the reason written into err (when given).
 * Objects passed in are only read during the call.
 */
#ifndef RTG_UTIL_H
#define RTG_UTIL_H

#include <stddef.h>
#include <stdio.h>

enum { RTG_OK = 0, RTG_ERR_NOMEM = -3, RTG_ERR_IO = -4 };

/* ------------------------------------------------------------------ */
/* Allocation (util/alloc.c)                                           */
/* ------------------------------------------------------------------ */
/* All allocation of rtg's own code goes through these: a build with
 * -DRTG_FAULT_INJECTION=ON fails the Nth one on request (RTG_FAIL_ALLOC=N,
 * and every later one; RTG_COUNT_ALLOC=1 prints the count at exit), so
 * tests can prove that every error path cleans up. Release with rtg_free
 * (NULL is fine). A size of 0 allocates 1 byte. */
void *rtg_malloc(size_t n);
void *rtg_calloc(size_t n, size_t size);
void *rtg_realloc(void *p, size_t n);
char *rtg_strdup(const char *s);
void rtg_free(void *p);
/* A named fault point for the solver-failure tests: in a fault-injection
 * build it is 1 when the environment variable RTG_FAIL_SOLVER names it
 * ("nlopt": the tuner hands NLopt an empty box, which NLopt itself
 * rejects); always 0 in a production build. */
int rtg_fault_point(const char *name);
/* For a program's main (the rtg front end, the benchmarks): glibc's malloc
 * keeps large blocks (to 64 MB) in the heap instead of mapping and
 * unmapping them, and returns free memory at the top only above 128 MB.
 * Ipopt's MUMPS allocates its workspace afresh at every solve; mapped
 * anew each time it costs a page fault a page (a warm-started plan:
 * 9,600 -> 2,500 page faults and 11% of the CPU over 60 moves). A no-op
 * where mallopt is not glibc's. */
void rtg_malloc_tune(void);

/* ------------------------------------------------------------------ */
/* Clock and statistics (util/util.c)                                  */
/* ------------------------------------------------------------------ */
/* Wall-clock time for timings, s (CLOCK_MONOTONIC). */
double rtg_now_s(void);
/* qsort comparator of doubles, ascending (NaN sorts as equal to all). */
int rtg_cmp_double(const void *a, const void *b);
/* Median of v[0..n-1] (sorts v in place): the middle value for odd n, the
 * mean of the two middle values for even n; NaN for n <= 0. */
double rtg_median(double *v, int n);

/* A hot function compiled twice, for AVX2 and for the baseline x86-64, the
 * one the CPU runs chosen once at load (GCC's target_clones, an ifunc):
 * the same IEEE operations in the same order either way (no FMA, no
 * contraction: -ffp-contract=off; vectorising does not reorder), so the
 * same bits; only the encoding (VEX, 3-operand) and the vector width
 * differ. The closed-loop flight with the controller step (tuner/track.c)
 * cloned takes 0.87 of the time on this machine's AMD EPYC (issue 13). Empty elsewhere
 * (other compilers, architectures, the sanitizer builds). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(RTG_NO_CLONES)
#define RTG_CLONES_AVX2 __attribute__((target_clones("avx2", "default")))
#else
#define RTG_CLONES_AVX2
#endif

/* ------------------------------------------------------------------ */
/* Parallel for (util/par.c)                                           */
/* ------------------------------------------------------------------ */
/* Stack of every worker thread, bytes: CVODES with sensitivities and Ipopt's
 * MUMPS keep large arrays on the stack (the 2 MB default of some C
 * libraries is not enough for a 40-segment plan). */
#define RTG_THREAD_STACK (8u << 20)
/* fn(user, i, worker) for i = 0..n-1, on nthreads workers (at most n; 1 or
 * less: in the calling thread, in order), each taking the next unclaimed i
 * (dynamic scheduling, so long and short items balance); worker is
 * 0..nthreads-1, for per-worker state. A worker that cannot be started is
 * made up for by the others (the calling thread works too, as worker 0).
 * Returns the number of workers that ran. */
typedef void (*rtg_task_fn)(void *user, int i, int worker);
int rtg_parallel_for(int n, int nthreads, rtg_task_fn fn, void *user);

/* ------------------------------------------------------------------ */
/* Process pool (util/proc.c)                                          */
/* ------------------------------------------------------------------ */
/* For work that cannot run in threads of one process (Ipopt's MUMPS is not
 * thread safe). fn(user, i, worker, out, cap) runs in one of nproc forked
 * worker processes (worker 0..nproc-1; each keeps its own state between
 * its tasks) and writes at most cap bytes of result into out, returning
 * their number; done(user, i, res, len) runs in the calling process for
 * every task as its result arrives (len = (size_t)-1, res NULL: the worker
 * died on it). Tasks are handed out in the order order[0..n-1] (NULL:
 * 0..n-1), each to the next idle worker. nproc <= 1: everything in the
 * calling process, in order, fn then done. Returns the number of worker
 * processes that ran (1 when in-process), or -1 when out of memory. */
typedef size_t (*rtg_proc_fn)(void *user, int i, int worker, void *out, size_t cap);
typedef void (*rtg_proc_done)(void *user, int i, const void *res, size_t len);
int rtg_process_for(int n, const int *order, int nproc, size_t cap, rtg_proc_fn fn, rtg_proc_done done, void *user);

/* The same across MPI ranks (util/mpi.c; cmake -DRTG_MPI=ON): rtg_mpi_init
 * initialises MPI when the process was started by mpirun and returns the
 * number of ranks (1 otherwise, and always without RTG_MPI); then, with more
 * than one rank, rtg_mpi_for on every rank: rank 0 hands the tasks (in the
 * order given) to ranks 1..N-1 and calls done() for each result as it
 * arrives, and returns N - 1; the other ranks run fn on the tasks they get
 * and return 0. -1: one rank only, or out of memory. rtg_mpi_finalize before
 * exit (every rank). */
int rtg_mpi_init(void);
void rtg_mpi_finalize(void);
int rtg_mpi_rank(void);
int rtg_mpi_size(void);
int rtg_mpi_for(int n, const int *order, size_t cap, rtg_proc_fn fn, rtg_proc_done done, void *user);

/* ------------------------------------------------------------------ */
/* Atomic outputs (util/out.c)                                         */
/* ------------------------------------------------------------------ */
/* An output never destroys what it replaces:
 *  - a regular file (or a new name) is written under a temporary name
 *    beside its final path and renamed into place only when complete
 *    (rtg_out_commit); symbolic links are followed first, so the link's
 *    target is replaced and the link stays. The temporary is the final name
 *    (its head, when longer than 255 bytes with the suffix) + ".tmp.PID"
 *    (+ ".K" when that is taken); the signal handler of
 *    rtg_out_cleanup_on_signals removes those still open, so an interrupted
 *    run leaves the previous result or none, never a truncated one (after
 *    SIGKILL, NAME.tmp.PID may stay: see the README);
 *  - anything else (/dev/null, /dev/stdout, a FIFO, any name under /dev/ or
 *    /proc/) is written in place, never renamed onto;
 *  - "-" is standard output (at most one output of a run).
 * Every write is checked: a stream error or a failed flush, fsync or close
 * is RTG_ERR_IO from rtg_out_commit, and the previous file stays.
 * rtg_out_open refuses (RTG_ERR_IO, message in err) a folder, a name that
 * is also an input of the run (rtg_input_note) or another output still
 * open: open every output before the job starts, so that a bad output path
 * costs nothing. */
enum { RTG_OUT_ATOMIC = 0, RTG_OUT_INPLACE = 1, RTG_OUT_STDOUT = 2 };
typedef struct rtg_out {
    FILE *f;     /* write here */
    char *path;  /* the name as given (owned) */
    char *real;  /* symbolic links followed (owned; NULL for "-") */
    char *tmp;   /* temporary name (owned; NULL unless RTG_OUT_ATOMIC) */
    int mode;    /* RTG_OUT_* */
} rtg_out;
int rtg_out_open(rtg_out *o, const char *path, char *err, size_t errlen);
/* Check every write, close, rename into place. RTG_OK or RTG_ERR_IO (the
 * temporary file is removed, the previous file stays). For "-": flushes
 * standard output (rtg_out_close_stdout closes it at the end). */
int rtg_out_commit(rtg_out *o, char *err, size_t errlen);
/* Drop the temporary file (the previous result, if any, stays). */
void rtg_out_abort(rtg_out *o);
/* Note an input file of this run (a regular file; others are ignored):
 * rtg_out_open refuses it as an output. The readers of case, motion, stack,
 * moves and FLL files call it. At most 64 are kept. */
void rtg_input_note(const char *path);
void rtg_input_forget_all(void);
/* Read one line of a text input into buf (cap bytes, the '\n' kept) and
 * count it in *lineno (start at 0). A UTF-8 byte-order mark before the
 * first line is skipped. RTG_LINE_OK; RTG_LINE_EOF at the end;
 * RTG_LINE_LONG for a line of cap - 1 bytes or more (the rest of it is
 * skipped); RTG_LINE_NUL for a line with a NUL byte (which a C string
 * would silently cut); RTG_LINE_ERROR for a read error. */
enum { RTG_LINE_OK = 1, RTG_LINE_EOF = 0, RTG_LINE_LONG = -1, RTG_LINE_NUL = -2, RTG_LINE_ERROR = -3 };
int rtg_read_line(FILE *f, char *buf, size_t cap, int *lineno);
/* The front end's last act: flush and close standard output, RTG_OK or
 * RTG_ERR_IO with "standard output: write failed: ..." in err (a full
 * disk, /dev/full, a closed pipe). */
int rtg_out_close_stdout(char *err, size_t errlen);
/* Register / forget a temporary path (file or empty folder) the signal
 * handler must remove: for outputs made another way (a folder of plots).
 * The string must live until rtg_out_forget. At most 64 at once; returns
 * RTG_OK or RTG_ERR_NOMEM when the table is full. */
int rtg_out_track(const char *tmp);
void rtg_out_forget(const char *tmp);
/* Install SIGINT/SIGTERM/SIGHUP handlers that remove the temporary files
 * of outputs still being written, then die of the signal as usual. The
 * front end calls it once; a command that wants to finish its work on a
 * signal (tune writes its best controller) installs its own afterwards and
 * calls rtg_out_cleanup_now from it. */
void rtg_out_cleanup_on_signals(void);
/* Install handler for SIGINT and SIGTERM (and SIGHUP when with_hup). */
void rtg_on_signals(void (*handler)(int), int with_hup);
/* Remove every tracked temporary now (async-signal-safe). */
void rtg_out_cleanup_now(void);

/* ------------------------------------------------------------------ */
/* JSON writer (util/json.c)                                           */
/* ------------------------------------------------------------------ */
/* A streaming writer of one JSON document, pretty-printed two spaces per
 * level. Keys and strings are escaped; a non-finite number is written as
 * null (JSON has no NaN or infinity). Inside an object every value takes a
 * key; inside an array key must be NULL. Nesting at most 16 deep. */
typedef struct rtg_json {
    FILE *f;
    int depth;
    int count[16]; /* values written at each level */
    char close[16]; /* '}' or ']' of each open level */
} rtg_json;
void rtg_json_init(rtg_json *j, FILE *f);
void rtg_json_object(rtg_json *j, const char *key);   /* open { */
void rtg_json_array(rtg_json *j, const char *key);    /* open [ */
void rtg_json_end(rtg_json *j);                       /* close the innermost; a newline after the last */
/* %.*g with prec significant digits (17 round-trips a double) */
void rtg_json_num(rtg_json *j, const char *key, double v, int prec);
/* fixed notation with dec decimals (times) */
void rtg_json_fixed(rtg_json *j, const char *key, double v, int dec);
void rtg_json_int(rtg_json *j, const char *key, long long v);
void rtg_json_bool(rtg_json *j, const char *key, int v);
void rtg_json_str(rtg_json *j, const char *key, const char *s); /* NULL: null */
void rtg_json_null(rtg_json *j, const char *key);

#endif
