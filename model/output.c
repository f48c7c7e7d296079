/* output.c: the trajectory CSV and atomic output files.
 * Every result file is written under a temporary name beside its final
 * path and renamed into place only when complete, so an interrupted run
 * leaves the previous file or the complete new one, never a truncated one. */
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"

/* Temporary files of outputs being written, removed by the signal handler
 * so that an interrupted run leaves no litter beside the previous result. */
#define MAX_PENDING 32
static char *volatile pending[MAX_PENDING];

static void pending_add(char *tmp)
{
    for (int i = 0; i < MAX_PENDING; i++)
        if (!pending[i]) {
            pending[i] = tmp;
            return;
        }
}

static void pending_remove(const char *tmp)
{
    for (int i = 0; i < MAX_PENDING; i++)
        if (pending[i] == tmp) pending[i] = NULL;
}

static void on_signal(int sig)
{
    for (int i = 0; i < MAX_PENDING; i++)
        if (pending[i]) unlink(pending[i]); /* async-signal-safe */
    signal(sig, SIG_DFL);
    raise(sig);
}

void crane_out_cleanup_on_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

void crane_csv_header(FILE *f)
{
    fputs("t,x_v,y_v,theta_v,x_T,l,r_x,r_y,theta_s,x_s,y_s,z_s,v_x_T,a_x_T,v_l,a_l\n", f);
}

void crane_csv_row(FILE *f, const crane_sample *s)
{
    fprintf(f, "%.6f", s->t);
    for (int i = 0; i < CRANE_NQ; i++) fprintf(f, ",%.9g", s->x[i]);
    for (int i = 0; i < 3; i++) fprintf(f, ",%.9g", s->p_s[i]);
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g\n", s->x[CRANE_RATE(CRANE_X_T)], s->u[CRANE_X_T], s->x[CRANE_RATE(CRANE_L)],
            s->u[CRANE_L]);
}

crane_result crane_out_open(crane_out *o, const char *path, char *err, size_t errlen)
{
    memset(o, 0, sizeof *o);
    size_t n = strlen(path);
    o->path = crane_malloc(n + 1);
    o->tmp = crane_malloc(n + 32);
    if (!o->path || !o->tmp) {
        crane_free(o->path);
        crane_free(o->tmp);
        o->path = o->tmp = NULL;
        snprintf(err, errlen, "out of memory");
        return CRANE_ERR_NOMEM;
    }
    memcpy(o->path, path, n + 1);
    snprintf(o->tmp, n + 32, "%s.tmp.%ld", path, (long)getpid());
    o->f = fopen(o->tmp, "w");
    if (o->f) pending_add(o->tmp);
    if (!o->f) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        crane_free(o->path);
        crane_free(o->tmp);
        o->path = o->tmp = NULL;
        return CRANE_ERR_IO;
    }
    return CRANE_OK;
}

crane_result crane_out_commit(crane_out *o, char *err, size_t errlen)
{
    crane_result rc = CRANE_OK;
    pending_remove(o->tmp);
    int bad = ferror(o->f);
    if (fclose(o->f) || bad) {
        snprintf(err, errlen, "%s: write failed: %s", o->path, strerror(errno));
        remove(o->tmp);
        rc = CRANE_ERR_IO;
    } else if (rename(o->tmp, o->path)) {
        snprintf(err, errlen, "%s: cannot rename the finished file into place: %s", o->path, strerror(errno));
        remove(o->tmp);
        rc = CRANE_ERR_IO;
    }
    o->f = NULL;
    crane_free(o->path);
    crane_free(o->tmp);
    o->path = o->tmp = NULL;
    return rc;
}

void crane_out_abort(crane_out *o)
{
    if (o->tmp) pending_remove(o->tmp);
    if (o->f) {
        fclose(o->f);
        remove(o->tmp);
    }
    o->f = NULL;
    crane_free(o->path);
    crane_free(o->tmp);
    o->path = o->tmp = NULL;
}
