/* out.c: atomic output files. Every result file is written under a
 * temporary name beside its final path and renamed into place only when
 * complete, so an interrupted run leaves the previous file or the complete
 * new one, never a truncated one. The temporary names of outputs still
 * being written (files, and folders of plots through rtg_out_track) are
 * kept in one table that the signal handler empties. */
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rtg_util.h"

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

void rtg_out_cleanup_on_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

int rtg_out_open(rtg_out *o, const char *path, char *err, size_t errlen)
{
    memset(o, 0, sizeof *o);
    size_t n = strlen(path);
    o->path = rtg_malloc(n + 1);
    o->tmp = rtg_malloc(n + 32);
    if (!o->path || !o->tmp) {
        rtg_free(o->path);
        rtg_free(o->tmp);
        o->path = o->tmp = NULL;
        snprintf(err, errlen, "out of memory");
        return RTG_ERR_NOMEM;
    }
    memcpy(o->path, path, n + 1);
    snprintf(o->tmp, n + 32, "%s.tmp.%ld", path, (long)getpid());
    if (rtg_out_track(o->tmp) != RTG_OK) {
        snprintf(err, errlen, "%s: too many outputs open at once", path);
        rtg_free(o->path);
        rtg_free(o->tmp);
        o->path = o->tmp = NULL;
        return RTG_ERR_NOMEM;
    }
    o->f = fopen(o->tmp, "w");
    if (!o->f) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        rtg_out_forget(o->tmp);
        rtg_free(o->path);
        rtg_free(o->tmp);
        o->path = o->tmp = NULL;
        return RTG_ERR_IO;
    }
    return RTG_OK;
}

int rtg_out_commit(rtg_out *o, char *err, size_t errlen)
{
    int rc = RTG_OK;
    int bad = ferror(o->f);
    if (fclose(o->f) || bad) {
        snprintf(err, errlen, "%s: write failed: %s", o->path, strerror(errno));
        remove(o->tmp);
        rc = RTG_ERR_IO;
    } else if (rename(o->tmp, o->path)) {
        snprintf(err, errlen, "%s: cannot rename the finished file into place: %s", o->path, strerror(errno));
        remove(o->tmp);
        rc = RTG_ERR_IO;
    }
    rtg_out_forget(o->tmp);
    o->f = NULL;
    rtg_free(o->path);
    rtg_free(o->tmp);
    o->path = o->tmp = NULL;
    return rc;
}

void rtg_out_abort(rtg_out *o)
{
    if (o->f) {
        fclose(o->f);
        remove(o->tmp);
    }
    if (o->tmp)
        rtg_out_forget(o->tmp);
    o->f = NULL;
    rtg_free(o->path);
    rtg_free(o->tmp);
    o->path = o->tmp = NULL;
}
