/* mpi.c: rtg batch across machines (cmake -DRTG_MPI=ON, Debian's OpenMPI).
 *
 * Under mpirun with N > 1 ranks, rank 0 hands out task indices in the
 * caller's order to ranks 1..N-1 one at a time (dynamic scheduling, as the
 * process pool: a move over stacks takes 10-50 times a plain one), receives
 * each result (int index + the result's bytes) and calls done() for it; the
 * other ranks run fn on each task they get until told to stop (index -1).
 * Rank 0 plans nothing itself: mpirun -n N gives N - 1 planners. A rank that
 * dies ends the job (MPI's default error handler), unlike a worker process
 * of -j, whose move is reported failed. Without RTG_MPI, or outside mpirun,
 * there is one rank and the process pool does the work. */
#include <stdlib.h>
#include <string.h>

#include "rtg_util.h"

#ifdef RTG_MPI
#include <mpi.h>

static int mpi_on, mpi_rank, mpi_size = 1;

/* started by mpirun (OpenMPI, or a PMI launcher): only then is MPI initialised,
 * so a plain `rtg batch` of an MPI build starts as fast as any other */
static int under_mpirun(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

int rtg_mpi_init(void)
{
    if (mpi_on || !under_mpirun())
        return mpi_size;
    if (MPI_Init(NULL, NULL) != MPI_SUCCESS)
        return 1;
    mpi_on = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi_size);
    return mpi_size;
}

void rtg_mpi_finalize(void)
{
    if (mpi_on)
        MPI_Finalize();
    mpi_on = 0;
}

int rtg_mpi_rank(void) { return mpi_rank; }
int rtg_mpi_size(void) { return mpi_size; }

enum { TAG_TASK = 1, TAG_RESULT = 2 };

int rtg_mpi_for(int n, const int *order, size_t cap, rtg_proc_fn fn, rtg_proc_done done, void *user)
{
    if (mpi_size < 2 || cap > (size_t)1 << 30)
        return -1;
    char *buf = rtg_malloc(sizeof(int) + (cap > 0 ? cap : 1));
    if (!buf)
        return -1; /* (every rank has the same memory trouble, or rank 0 reports it) */
    int stop = -1;
    if (mpi_rank != 0) {
        for (;;) {
            int i;
            MPI_Recv(&i, 1, MPI_INT, 0, TAG_TASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (i < 0)
                break;
            size_t len = fn(user, i, mpi_rank, buf + sizeof(int), cap);
            if (len > cap)
                len = 0;
            memcpy(buf, &i, sizeof i);
            MPI_Send(buf, (int)(sizeof(int) + len), MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
        }
        rtg_free(buf);
        return 0;
    }
    int next = 0, ndone = 0, nw = mpi_size - 1;
    for (int r = 1; r <= nw; r++) {
        if (next < n) {
            int i = order ? order[next] : next;
            MPI_Send(&i, 1, MPI_INT, r, TAG_TASK, MPI_COMM_WORLD);
            next++;
        } else {
            MPI_Send(&stop, 1, MPI_INT, r, TAG_TASK, MPI_COMM_WORLD);
        }
    }
    while (ndone < n) {
        MPI_Status st;
        int count = 0, i;
        MPI_Recv(buf, (int)(sizeof(int) + cap), MPI_BYTE, MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &st);
        MPI_Get_count(&st, MPI_BYTE, &count);
        memcpy(&i, buf, sizeof i);
        done(user, i, buf + sizeof(int), count >= (int)sizeof(int) ? (size_t)count - sizeof(int) : 0);
        ndone++;
        if (next < n) {
            int j = order ? order[next] : next;
            MPI_Send(&j, 1, MPI_INT, st.MPI_SOURCE, TAG_TASK, MPI_COMM_WORLD);
            next++;
        } else {
            MPI_Send(&stop, 1, MPI_INT, st.MPI_SOURCE, TAG_TASK, MPI_COMM_WORLD);
        }
    }
    rtg_free(buf);
    return nw;
}

#else

int rtg_mpi_init(void) { return 1; }
void rtg_mpi_finalize(void) {}
int rtg_mpi_rank(void) { return 0; }
int rtg_mpi_size(void) { return 1; }
int rtg_mpi_for(int n, const int *order, size_t cap, rtg_proc_fn fn, rtg_proc_done done, void *user)
{
    (void)n;
    (void)order;
    (void)cap;
    (void)fn;
    (void)done;
    (void)user;
    return -1;
}

#endif
