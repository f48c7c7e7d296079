/* proc.c: the process pool of rtg (rtg_process_for): worker processes
 * forked from the caller, fed task indices and returning their results
 * through pipes. For work that cannot share a process: Ipopt's linear
 * solver MUMPS (Debian's sequential build) is not thread safe, so threads
 * would serialise on one lock; processes each have their own.
 *
 * Protocol: the parent writes a task (int index, or -1: stop) to a worker's
 * task pipe; the worker answers on its result pipe with (int index, size_t
 * length, length bytes). The parent keeps every worker busy (dynamic
 * scheduling, in the order of the caller's list), calls done() in the
 * parent for every result as it arrives, and stops the workers when the
 * list is exhausted. A worker that dies (a signal, a crash) has its task
 * reported to done() with len = (size_t)-1; the pool goes on with the
 * others. A worker exits when its task pipe closes, so none outlives a
 * parent that is killed. */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rtg_util.h"

#define PROC_MAX 256

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static int read_all(int fd, void *buf, size_t n)
{
    char *p = buf;
    while (n > 0) {
        ssize_t r = read(fd, p, n);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        if (r == 0)
            return -1; /* EOF */
        p += r;
        n -= (size_t)r;
    }
    return 0;
}

static void child_loop(int tfd, int rfd, int worker, size_t cap, rtg_proc_fn fn, void *user)
{
    void *buf = rtg_malloc(cap > 0 ? cap : 1);
    for (;;) {
        int i;
        if (read_all(tfd, &i, sizeof i) || i < 0)
            break;
        size_t len = buf ? fn(user, i, worker, buf, cap) : 0;
        if (len > cap)
            len = 0;
        if (write_all(rfd, &i, sizeof i) || write_all(rfd, &len, sizeof len) || write_all(rfd, buf, len))
            break;
    }
    rtg_free(buf);
}

typedef struct pw {
    pid_t pid;
    int tfd, rfd; /* parent's ends: task write, result read */
    int task;     /* running task, or -1 idle, -2 gone */
} pw;

int rtg_process_for(int n, const int *order, int nproc, size_t cap, rtg_proc_fn fn, rtg_proc_done done, void *user)
{
    if (n <= 0)
        return 0;
    if (nproc > n)
        nproc = n;
    if (nproc > PROC_MAX)
        nproc = PROC_MAX;
    void *buf = rtg_malloc(cap > 0 ? cap : 1);
    if (!buf)
        return -1;
    if (nproc <= 1) {
        for (int k = 0; k < n; k++) {
            int i = order ? order[k] : k;
            size_t len = fn(user, i, 0, buf, cap);
            done(user, i, buf, len > cap ? 0 : len);
        }
        rtg_free(buf);
        return 1;
    }
    pw w[PROC_MAX];
    int started = 0;
    /* a worker that dies must not kill the parent on its next write */
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_IGN;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGPIPE, &sa, &old);
    fflush(NULL); /* nothing buffered is written twice */
    for (int t = 0; t < nproc; t++) {
        int tp[2], rp[2];
        if (pipe(tp))
            break;
        if (pipe(rp)) {
            close(tp[0]);
            close(tp[1]);
            break;
        }
        pid_t pid = fork();
        if (pid < 0) {
            close(tp[0]); close(tp[1]); close(rp[0]); close(rp[1]);
            break;
        }
        if (pid == 0) {
            /* the worker: its own ends only (the earlier workers' parent
             * ends were inherited: close them, or a dead parent would not
             * be noticed) */
            for (int u = 0; u < started; u++) {
                close(w[u].tfd);
                close(w[u].rfd);
            }
            close(tp[1]);
            close(rp[0]);
            child_loop(tp[0], rp[1], t, cap, fn, user);
            _exit(0);
        }
        close(tp[0]);
        close(rp[1]);
        w[started].pid = pid;
        w[started].tfd = tp[1];
        w[started].rfd = rp[0];
        w[started].task = -1;
        started++;
    }
    int next = 0, ndone = 0;
    if (started == 0) {
        /* no process could be started: run here */
        for (; next < n; next++) {
            int i = order ? order[next] : next;
            size_t len = fn(user, i, 0, buf, cap);
            done(user, i, buf, len > cap ? 0 : len);
        }
        sigaction(SIGPIPE, &old, NULL);
        rtg_free(buf);
        return 1;
    }
    for (int t = 0; t < started; t++)
        if (next < n) {
            int i = order ? order[next] : next;
            if (write_all(w[t].tfd, &i, sizeof i) == 0) {
                w[t].task = i;
                next++;
            }
        }
    while (ndone < n) {
        struct pollfd pf[PROC_MAX];
        int map[PROC_MAX], np = 0;
        for (int t = 0; t < started; t++)
            if (w[t].task >= 0) {
                pf[np].fd = w[t].rfd;
                pf[np].events = POLLIN;
                pf[np].revents = 0;
                map[np++] = t;
            }
        if (np == 0) {
            /* every worker is gone: the rest here */
            for (; next < n; next++, ndone++) {
                int i = order ? order[next] : next;
                size_t len = fn(user, i, 0, buf, cap);
                done(user, i, buf, len > cap ? 0 : len);
            }
            break;
        }
        if (poll(pf, (nfds_t)np, -1) < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (int q = 0; q < np; q++) {
            if (!(pf[q].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            pw *x = &w[map[q]];
            int i;
            size_t len = 0;
            int ok = read_all(x->rfd, &i, sizeof i) == 0 && read_all(x->rfd, &len, sizeof len) == 0 && len <= cap &&
                     read_all(x->rfd, buf, len) == 0;
            if (!ok) {
                /* the worker died: its task fails, the worker is gone */
                done(user, x->task, NULL, (size_t)-1);
                ndone++;
                close(x->tfd);
                close(x->rfd);
                x->task = -2;
                continue;
            }
            done(user, i, buf, len);
            ndone++;
            x->task = -1;
            if (next < n) {
                int j = order ? order[next] : next;
                if (write_all(x->tfd, &j, sizeof j) == 0) {
                    x->task = j;
                    next++;
                }
            }
        }
    }
    for (int t = 0; t < started; t++) {
        if (w[t].task != -2) {
            int stop = -1;
            write_all(w[t].tfd, &stop, sizeof stop);
            close(w[t].tfd);
            close(w[t].rfd);
        }
        while (waitpid(w[t].pid, NULL, 0) < 0 && errno == EINTR)
            ;
    }
    sigaction(SIGPIPE, &old, NULL);
    rtg_free(buf);
    return started;
}
