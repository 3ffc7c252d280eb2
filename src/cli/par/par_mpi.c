/*
 * par_mpi.c -- par.h with MPI (OpenMPI): MPI_COMM_WORLD, started only under
 * an MPI launcher.  Built instead of par_serial.c when CMake finds MPI.
 */
#include "cli/par/par.h"

#include <fcntl.h>
#include <limits.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static int g_mpi, g_rank, g_size = 1;

/* Bytes are sent in pieces of 1 MiB (an MPI count is an int). */
#define PIECE ((size_t)1 << 20)

/* Started by mpirun / a PMI launcher? */
static int launched(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK");
}

/* Wait for a request without spinning: OpenMPI's blocking calls poll
 * with a busy loop, so a process that waits (for rank 0 to encode a shared
 * frame, for the slowest rank of a round) would take a core from the
 * processes still working, on a machine with as many cores as processes or
 * fewer.  Test, then sleep 50 us growing to 2 ms between tests: under 2 ms
 * late, and the waiting costs no CPU.  Only for waits on other processes'
 * work: a transfer of data progresses only while MPI is called, so the
 * gathers first meet (a barrier waited for so) and then move their data
 * with the blocking calls, every process ready. */
static int wait_idle(MPI_Request *req)
{
    long ns = 50000;
    for (;;) {
        int done = 0;
        int rc = MPI_Test(req, &done, MPI_STATUS_IGNORE);
        if (rc != MPI_SUCCESS || done)
            return rc;
        struct timespec t = {0, ns};
        nanosleep(&t, NULL);
        ns = ns < 2000000 ? ns * 2 : ns;
    }
}

/* Every process has come here (collective), waited for without spinning. */
static void meet(void)
{
    MPI_Request req;
    if (MPI_Ibarrier(MPI_COMM_WORLD, &req) == MPI_SUCCESS)
        wait_idle(&req);
}

int sp_par_begin(sp_context *ctx, int *argc, char ***argv)
{
    if (g_mpi || !launched())
        return 0;
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        sp_fail(ctx, SP_ERR_INTERNAL, "MPI could not be started (MPI_Init)");
        return 1;
    }
    g_mpi = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    if (g_rank > 0) {
        int fd = open("/dev/null", O_WRONLY);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        ctx->quiet = 1;
        ctx->progress = NULL;
    }
    return 0;
}

int sp_par_end(int status)
{
    if (g_mpi) {
        /* the exit status of every rank is the worst one's, so that mpirun
         * reports the failure whichever rank saw it */
        int worst = status;
        MPI_Request req;
        if (MPI_Iallreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &req) ==
            MPI_SUCCESS)
            wait_idle(&req);
        MPI_Finalize();
        g_mpi = 0;
        return worst;
    }
    return status;
}

int sp_par_rank(void) { return g_rank; }
int sp_par_size(void) { return g_size; }

int sp_par_agree(sp_context *ctx, int failed)
{
    if (!g_mpi)
        return failed;
    int me = failed ? g_rank : INT_MAX, first = INT_MAX;
    MPI_Request req;
    if (MPI_Iallreduce(&me, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &req) != MPI_SUCCESS ||
        wait_idle(&req) != MPI_SUCCESS)
        first = g_rank; /* MPI's default handler aborts the run before this */
    if (first == INT_MAX)
        return 0;
    char msg[sizeof ctx->error];
    snprintf(msg, sizeof msg, "%s", ctx->error);
    MPI_Bcast(msg, (int)sizeof msg, MPI_CHAR, first, MPI_COMM_WORLD);
    if (first > 0)
        snprintf(ctx->error, sizeof ctx->error, "rank %d: %.*s", first,
                 (int)sizeof ctx->error - 24, msg);
    else
        snprintf(ctx->error, sizeof ctx->error, "%s", msg);
    return 1;
}

/* counts and displacements in floats for MPI_Gatherv; MPI counts are int. */
sp_status sp_par_gather_floats(sp_context *ctx, const float *mine, const size_t *counts,
                               float *all)
{
    if (!g_mpi) {
        if (all != mine)
            memcpy(all, mine, counts[0] * sizeof *all);
        return SP_OK;
    }
    int *n = malloc(sizeof *n * (size_t)g_size), *at = malloc(sizeof *at * (size_t)g_size);
    int bad = !n || !at;
    size_t sum = 0;
    for (int r = 0; !bad && r < g_size; r++) {
        bad = counts[r] > INT_MAX || sum > INT_MAX;
        n[r] = (int)counts[r];
        at[r] = (int)sum;
        sum += counts[r];
    }
    /* the same verdict on every rank: counts are the same everywhere */
    if (bad) {
        free(n);
        free(at);
        return sp_fail(ctx, SP_ERR_NOMEM, "MPI: a frame of more than %d floats cannot be "
                       "gathered (or out of memory)", INT_MAX);
    }
    /* rank 0's own share may already lie in place (mine == all) */
    const void *send = g_rank == 0 && mine == all ? MPI_IN_PLACE : (const void *)mine;
    meet();
    int rc = MPI_Gatherv(send, n[g_rank], MPI_FLOAT, all, n, at, MPI_FLOAT, 0, MPI_COMM_WORLD);
    free(n);
    free(at);
    return rc == MPI_SUCCESS ? SP_OK : sp_fail(ctx, SP_ERR_INTERNAL, "MPI_Gatherv failed");
}

sp_status sp_par_gather_bytes(sp_context *ctx, const void *mine, size_t len, char ***bufs,
                              size_t **lens)
{
    *bufs = NULL;
    *lens = NULL;
    if (!g_mpi || g_size == 1)
        return SP_OK;
    unsigned long long mylen = len, *all = NULL;
    if (g_rank == 0 && !(all = calloc((size_t)g_size, sizeof *all)))
        return sp_fail(ctx, SP_ERR_NOMEM, "out of memory");
    meet();
    MPI_Gather(&mylen, 1, MPI_UNSIGNED_LONG_LONG, all, 1, MPI_UNSIGNED_LONG_LONG, 0,
               MPI_COMM_WORLD);
    if (g_rank > 0) {
        const char *p = mine;
        for (size_t off = 0; off < len; off += PIECE)
            MPI_Send(p + off, (int)(len - off < PIECE ? len - off : PIECE), MPI_BYTE, 0, 7,
                     MPI_COMM_WORLD);
        return SP_OK;
    }
    char **b = calloc((size_t)g_size, sizeof *b);
    size_t *l = calloc((size_t)g_size, sizeof *l);
    sp_status st = b && l ? SP_OK : sp_fail(ctx, SP_ERR_NOMEM, "out of memory");
    static char sink[PIECE];
    for (int r = 1; r < g_size; r++) {
        size_t n = (size_t)all[r];
        char *dst = st ? NULL : malloc(n + 1);
        if (!st && !dst)
            st = sp_fail(ctx, SP_ERR_NOMEM, "out of memory (%zu bytes from rank %d)", n, r);
        /* every piece is received, into the sink when there is no room, so
         * that no sender is left waiting */
        for (size_t off = 0; off < n; off += PIECE)
            MPI_Recv(dst ? dst + off : sink, (int)(n - off < PIECE ? n - off : PIECE), MPI_BYTE,
                     r, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (b && l) {
            b[r] = dst;
            l[r] = n;
        } else {
            free(dst);
        }
    }
    free(all);
    if (st) {
        sp_par_free_bytes(b, l);
        return st;
    }
    *bufs = b;
    *lens = l;
    return SP_OK;
}
