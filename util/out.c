/* out.c: output files that never destroy what they replace.
 *
 * A regular file (or a name that does not exist yet) is written under a
 * temporary name beside its final path and renamed into place only when
 * complete, so an interrupted run leaves the previous file or the complete
 * new one, never a truncated one. Symbolic links are followed first: the
 * temporary goes beside the link's target and the target is replaced, the
 * link stays. Anything that is not a regular file (a character device such
 * as /dev/null or /dev/stdout, a FIFO, a socket), and every name under
 * /dev/ or /proc/, is written in place: renaming onto a device would
 * replace the device with a regular file. "-" is standard output.
 *
 * The temporary name is the final name (cut to fit the 255-byte limit of a
 * file name) + ".tmp." + the process id (+ "." + a counter when taken):
 * what a SIGKILL leaves behind, see the README. The temporary names of
 * outputs still being written (files, and folders of plots through
 * rtg_out_track) are kept in one table that the signal handler empties.
 *
 * The same module keeps the run's inputs (rtg_input_note) and its open
 * outputs, so that an output that is also an input, or two outputs that
 * are one file, are refused before anything runs. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rtg_util.h"

#ifndef NAME_MAX
#define NAME_MAX 255
#endif

#define MAX_PENDING 64
static const char *volatile pending[MAX_PENDING];

int rtg_out_track(const char *tmp)
{
    for (int i = 0; i < MAX_PENDING; i++)
        if (!pending[i]) {
            pending[i] = tmp;
            return RTG_OK;
        }
    return RTG_ERR_NOMEM;
}

void rtg_out_forget(const char *tmp)
{
    for (int i = 0; i < MAX_PENDING; i++)
        if (pending[i] == tmp)
            pending[i] = NULL;
}

void rtg_out_cleanup_now(void)
{
    /* unlink, then rmdir for a (plot) folder: both async-signal-safe */
    for (int i = 0; i < MAX_PENDING; i++)
        if (pending[i] && unlink(pending[i]) != 0)
            rmdir(pending[i]);
}

static void on_signal(int sig)
{
    rtg_out_cleanup_now();
    signal(sig, SIG_DFL);
    raise(sig);
}

void rtg_on_signals(void (*handler)(int), int with_hup)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (with_hup)
        sigaction(SIGHUP, &sa, NULL);
}

void rtg_out_cleanup_on_signals(void)
{
    rtg_on_signals(on_signal, 1);
}

/* ---- the run's inputs and open outputs ------------------------------- */

#define MAX_FILES 64
typedef struct file_id {
    dev_t dev;
    ino_t ino;
    char name[200]; /* for messages (cut) */
} file_id;
static file_id inputs[MAX_FILES];
static int ninputs;
/* open atomic outputs: the folder (dev, ino) and the final name in it */
typedef struct out_id {
    const char *tmp; /* the temporary name: the entry's key; NULL when free */
    dev_t dev;
    ino_t ino;
    char base[NAME_MAX + 1];
    char name[200]; /* the path as given, for messages (cut) */
} out_id;
static out_id outs[MAX_FILES];
static int stdout_taken; /* an output open on standard output ("-") */
static int stdout_reported; /* a failed write to it was reported already */

void rtg_input_note(const char *path)
{
    struct stat st;
    if (!path || stat(path, &st) != 0 || !S_ISREG(st.st_mode))
        return;
    for (int i = 0; i < ninputs; i++)
        if (inputs[i].dev == st.st_dev && inputs[i].ino == st.st_ino)
            return;
    if (ninputs == MAX_FILES)
        return; /* a run with more inputs than that is not checked beyond them */
    inputs[ninputs].dev = st.st_dev;
    inputs[ninputs].ino = st.st_ino;
    snprintf(inputs[ninputs].name, sizeof inputs[ninputs].name, "%s", path);
    ninputs++;
}

void rtg_input_forget_all(void) { ninputs = 0; }

/* ---- opening ---------------------------------------------------------- */

/* Follow symbolic links (also a dangling one: its target is created).
 * Returns an rtg_malloc'ed path, or NULL with errno set. */
static char *resolve_links(const char *path)
{
    char *cur = rtg_strdup(path);
    for (int hop = 0; cur; hop++) {
        struct stat st;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
            return cur;
        if (hop == 40) {
            rtg_free(cur);
            errno = ELOOP;
            return NULL;
        }
        char buf[PATH_MAX];
        ssize_t n = readlink(cur, buf, sizeof buf - 1);
        if (n < 0) {
            int e = errno;
            rtg_free(cur);
            errno = e;
            return NULL;
        }
        buf[n] = '\0';
        size_t dn = 0;
        const char *sl = strrchr(cur, '/');
        if (buf[0] != '/' && sl)
            dn = (size_t)(sl - cur) + 1;
        char *next = rtg_malloc(dn + (size_t)n + 1);
        if (next) {
            memcpy(next, cur, dn);
            memcpy(next + dn, buf, (size_t)n + 1);
        }
        rtg_free(cur);
        cur = next;
    }
    errno = ENOMEM;
    return NULL;
}

static int under_dev_or_proc(const char *p)
{
    return !strncmp(p, "/dev/", 5) || !strncmp(p, "/proc/", 6);
}

static void out_release(rtg_out *o)
{
    for (int i = 0; o->tmp && i < MAX_FILES; i++)
        if (outs[i].tmp == o->tmp)
            outs[i].tmp = NULL;
    if (o->mode == RTG_OUT_STDOUT)
        stdout_taken = 0;
    if (o->tmp)
        rtg_out_forget(o->tmp);
    rtg_free(o->path);
    rtg_free(o->real);
    rtg_free(o->tmp);
    o->path = o->real = o->tmp = NULL;
    o->f = NULL;
}

static int open_fail(rtg_out *o, int rc)
{
    out_release(o);
    return rc;
}

int rtg_out_open(rtg_out *o, const char *path, char *err, size_t errlen)
{
    memset(o, 0, sizeof *o);
    if (!path || !*path) {
        snprintf(err, errlen, "'': not a file name ('-' is standard output)");
        return RTG_ERR_IO;
    }
    o->path = rtg_strdup(path);
    if (!o->path) {
        snprintf(err, errlen, "out of memory");
        return RTG_ERR_NOMEM;
    }
    if (!strcmp(path, "-")) {
        if (stdout_taken) {
            snprintf(err, errlen, "-: standard output is already the destination of another output of this run");
            return open_fail(o, RTG_ERR_IO);
        }
        stdout_taken = 1;
        o->mode = RTG_OUT_STDOUT;
        o->f = stdout;
        return RTG_OK;
    }
    o->real = resolve_links(path);
    if (!o->real) {
        int e = errno;
        snprintf(err, errlen, "%s: cannot follow the link: %s", path, strerror(e));
        return open_fail(o, e == ENOMEM ? RTG_ERR_NOMEM : RTG_ERR_IO);
    }
    struct stat st;
    int exists = stat(o->real, &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: is a folder, not a file", path);
        return open_fail(o, RTG_ERR_IO);
    }
    if (exists && S_ISREG(st.st_mode))
        for (int i = 0; i < ninputs; i++)
            if (inputs[i].dev == st.st_dev && inputs[i].ino == st.st_ino) {
                snprintf(err, errlen, "%s: is also an input of this run (%s): write the output elsewhere", path,
                         inputs[i].name);
                return open_fail(o, RTG_ERR_IO);
            }
    if ((exists && !S_ISREG(st.st_mode)) || under_dev_or_proc(path) || under_dev_or_proc(o->real)) {
        /* a device, FIFO or socket: written in place, never renamed onto */
        o->mode = RTG_OUT_INPLACE;
        o->f = fopen(o->real, "w");
        if (!o->f) {
            snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
            return open_fail(o, RTG_ERR_IO);
        }
        return RTG_OK;
    }
    /* a regular file, or a new one: the temporary goes beside it */
    o->mode = RTG_OUT_ATOMIC;
    const char *sl = strrchr(o->real, '/');
    size_t dn = sl ? (size_t)(sl - o->real) + 1 : 0;
    const char *base = o->real + dn;
    if (!*base) {
        snprintf(err, errlen, "%s: names a folder, not a file", path);
        return open_fail(o, RTG_ERR_IO);
    }
    if (strlen(base) > NAME_MAX) {
        snprintf(err, errlen, "%.200s...: a file name can have at most %d bytes", path, NAME_MAX);
        return open_fail(o, RTG_ERR_IO);
    }
    char *dir = rtg_malloc(dn + 2);
    if (!dir) {
        rtg_free(dir);
        snprintf(err, errlen, "out of memory");
        return open_fail(o, RTG_ERR_NOMEM);
    }
    if (dn) {
        memcpy(dir, o->real, dn);
        dir[dn] = '\0';
    } else {
        strcpy(dir, ".");
    }
    struct stat ds;
    int dir_ok = stat(dir, &ds) == 0;
    int dir_errno = errno;
    rtg_free(dir);
    if (!dir_ok) {
        snprintf(err, errlen, "%s: cannot create the file there: %s", path, strerror(dir_errno));
        return open_fail(o, RTG_ERR_IO);
    }
    /* two outputs of this run that are one file */
    for (int i = 0; i < MAX_FILES; i++)
        if (outs[i].tmp && outs[i].dev == ds.st_dev && outs[i].ino == ds.st_ino && !strcmp(outs[i].base, base)) {
            snprintf(err, errlen, "%s: is also another output of this run (%s)", path, outs[i].name);
            return open_fail(o, RTG_ERR_IO);
        }
    size_t tcap = dn + NAME_MAX + 1;
    o->tmp = rtg_malloc(tcap);
    if (!o->tmp) {
        snprintf(err, errlen, "out of memory");
        return open_fail(o, RTG_ERR_NOMEM);
    }
    int fd = -1;
    for (int k = 0; k < 100 && fd < 0; k++) {
        char suffix[48];
        if (k == 0)
            snprintf(suffix, sizeof suffix, ".tmp.%ld", (long)getpid());
        else
            snprintf(suffix, sizeof suffix, ".tmp.%ld.%d", (long)getpid(), k);
        size_t bn = strlen(base), sn = strlen(suffix);
        if (bn + sn > NAME_MAX)
            bn = NAME_MAX - sn; /* a long name: its head, then the suffix */
        memcpy(o->tmp, o->real, dn);
        memcpy(o->tmp + dn, base, bn);
        memcpy(o->tmp + dn + bn, suffix, sn + 1);
        fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        rtg_free(o->tmp);
        o->tmp = NULL;
        return open_fail(o, RTG_ERR_IO);
    }
    if (rtg_out_track(o->tmp) != RTG_OK) {
        close(fd);
        unlink(o->tmp);
        snprintf(err, errlen, "%s: too many outputs open at once", path);
        rtg_free(o->tmp);
        o->tmp = NULL;
        return open_fail(o, RTG_ERR_NOMEM);
    }
    if (exists)
        (void)fchmod(fd, st.st_mode & 07777); /* the replacement keeps the file's mode */
    o->f = fdopen(fd, "w");
    if (!o->f) {
        int e = errno;
        close(fd);
        unlink(o->tmp);
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(e));
        return open_fail(o, RTG_ERR_IO);
    }
    for (int i = 0; i < MAX_FILES; i++)
        if (!outs[i].tmp) {
            outs[i].tmp = o->tmp;
            outs[i].dev = ds.st_dev;
            outs[i].ino = ds.st_ino;
            snprintf(outs[i].base, sizeof outs[i].base, "%s", base);
            snprintf(outs[i].name, sizeof outs[i].name, "%s", path);
            break;
        }
    return RTG_OK;
}

int rtg_out_commit(rtg_out *o, char *err, size_t errlen)
{
    int rc = RTG_OK;
    if (!o->f) {
        snprintf(err, errlen, "%s: not open", o->path ? o->path : "output");
        out_release(o);
        return RTG_ERR_IO;
    }
    int bad = ferror(o->f);
    errno = 0;
    if (o->mode == RTG_OUT_STDOUT) {
        if (fflush(stdout) != 0 || bad) {
            snprintf(err, errlen, "standard output: write failed: %s", errno ? strerror(errno) : "I/O error");
            stdout_reported = 1;
            rc = RTG_ERR_IO;
        }
    } else if (o->mode == RTG_OUT_INPLACE) {
        if (fclose(o->f) != 0 || bad) {
            snprintf(err, errlen, "%s: write failed: %s", o->path, errno ? strerror(errno) : "I/O error");
            rc = RTG_ERR_IO;
        }
    } else {
        int e = 0;
        if (fflush(o->f) != 0 || bad)
            e = errno ? errno : EIO;
        else if (fsync(fileno(o->f)) != 0 && errno != EINVAL && errno != EROFS)
            e = errno;
        if (fclose(o->f) != 0 && !e)
            e = errno ? errno : EIO;
        if (e) {
            snprintf(err, errlen, "%s: write failed: %s (the previous file, if any, is kept)", o->path, strerror(e));
            unlink(o->tmp);
            rc = RTG_ERR_IO;
        } else if (rename(o->tmp, o->real) != 0) {
            snprintf(err, errlen, "%s: cannot rename the finished file into place: %s", o->path, strerror(errno));
            unlink(o->tmp);
            rc = RTG_ERR_IO;
        }
    }
    out_release(o);
    return rc;
}

void rtg_out_abort(rtg_out *o)
{
    if (o->f) {
        if (o->mode == RTG_OUT_ATOMIC) {
            fclose(o->f);
            unlink(o->tmp);
        } else if (o->mode == RTG_OUT_INPLACE) {
            fclose(o->f);
        } else {
            fflush(stdout);
        }
    }
    out_release(o);
}

int rtg_out_close_stdout(char *err, size_t errlen)
{
    int bad = ferror(stdout);
    errno = 0;
    int e = 0;
    if (fflush(stdout) != 0 || bad)
        e = errno ? errno : EIO;
    if (fclose(stdout) != 0 && !e)
        e = errno ? errno : EIO;
    if (e && !stdout_reported) {
        snprintf(err, errlen, "standard output: write failed: %s", strerror(e));
        return RTG_ERR_IO;
    }
    return RTG_OK;
}

/* ---- reading text inputs ---------------------------------------------- */

int rtg_read_line(FILE *f, char *buf, size_t cap, int *lineno)
{
    size_t n = 0;
    int c, nul = 0;
    while ((c = getc(f)) != EOF) {
        if (n + 1 >= cap) {
            /* too long: the rest of the line is dropped */
            while (c != EOF && c != '\n')
                c = getc(f);
            buf[n] = '\0';
            (*lineno)++;
            return RTG_LINE_LONG;
        }
        if (c == '\0')
            nul = 1;
        buf[n++] = (char)c;
        if (c == '\n')
            break;
    }
    buf[n] = '\0';
    if (n == 0)
        return ferror(f) ? RTG_LINE_ERROR : RTG_LINE_EOF;
    (*lineno)++;
    if (nul)
        return RTG_LINE_NUL;
    /* a UTF-8 byte-order mark (spreadsheet exports) before the first line */
    if (*lineno == 1 && n >= 3 && (unsigned char)buf[0] == 0xef && (unsigned char)buf[1] == 0xbb &&
        (unsigned char)buf[2] == 0xbf)
        memmove(buf, buf + 3, n - 2);
    return RTG_LINE_OK;
}
