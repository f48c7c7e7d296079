/* par.c: the one parallel-for of rtg (batch plans, bench moves, tuner
 * flights, planner benchmark). Workers claim indices from a shared counter
 * (dynamic scheduling) and run with RTG_THREAD_STACK of stack each. */
#include <pthread.h>

#include "rtg_util.h"

typedef struct par_job {
    int n;
    int next;
    pthread_mutex_t mu;
    rtg_task_fn fn;
    void *user;
} par_job;

typedef struct par_worker {
    par_job *job;
    int id;
} par_worker;

static void *par_run(void *arg)
{
    par_worker *w = arg;
    par_job *J = w->job;
    for (;;) {
        pthread_mutex_lock(&J->mu);
        int i = J->next < J->n ? J->next++ : -1;
        pthread_mutex_unlock(&J->mu);
        if (i < 0)
            break;
        J->fn(J->user, i, w->id);
    }
    return NULL;
}

#define PAR_MAX 256

int rtg_parallel_for(int n, int nthreads, rtg_task_fn fn, void *user)
{
    if (n <= 0)
        return 0;
    if (nthreads > n)
        nthreads = n;
    if (nthreads > PAR_MAX)
        nthreads = PAR_MAX;
    if (nthreads <= 1) {
        for (int i = 0; i < n; i++)
            fn(user, i, 0);
        return 1;
    }
    par_job J = {n, 0, PTHREAD_MUTEX_INITIALIZER, fn, user};
    par_worker w[PAR_MAX];
    pthread_t th[PAR_MAX];
    int started[PAR_MAX] = {0};
    pthread_attr_t at;
    int have_attr = pthread_attr_init(&at) == 0;
    if (have_attr)
        pthread_attr_setstacksize(&at, RTG_THREAD_STACK);
    int ran = 1;
    for (int t = 1; t < nthreads; t++) {
        w[t].job = &J;
        w[t].id = t;
        if (pthread_create(&th[t], have_attr ? &at : NULL, par_run, &w[t]) == 0) {
            started[t] = 1;
            ran++;
        }
    }
    if (have_attr)
        pthread_attr_destroy(&at);
    w[0].job = &J;
    w[0].id = 0;
    par_run(&w[0]); /* the calling thread is worker 0 */
    for (int t = 1; t < nthreads; t++)
        if (started[t])
            pthread_join(th[t], NULL);
    pthread_mutex_destroy(&J.mu);
    return ran;
}
