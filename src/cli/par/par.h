/*
 * par.h -- the processes of a distributed run (`mpirun -np N scanplane
 * render|fringe ...`), behind one small interface so that the verbs carry
 * no MPI code: par_mpi.c implements it with MPI (built when CMake finds
 * MPI), par_serial.c as one process of one (built otherwise).  The library
 * knows nothing of MPI.  docs/mpi.md: who computes and who writes what.
 *
 * Every call is collective unless it says otherwise: every process of the
 * run makes it, in the same order.
 */
#ifndef SP_CLI_PAR_H
#define SP_CLI_PAR_H

#include "scanplane.h"

#include <stddef.h>

/* Join the run: MPI is started only when the program was launched by an
 * MPI launcher (its environment says so: OMPI_COMM_WORLD_SIZE, PMIX_RANK or
 * PMI_RANK), so that a plain `scanplane render` never touches MPI.  Processes
 * other than 0 get /dev/null as their standard output and error: their
 * messages (help, warnings) are rank 0's, and a failure of theirs reaches
 * rank 0 by sp_par_agree.  Not
 * collective when there is no MPI run.  0 on success. */
int sp_par_begin(sp_context *ctx, int *argc, char ***argv);
/* Leave the run (MPI_Finalize); status is this process's exit status. */
int sp_par_end(int status);

int sp_par_rank(void); /* 0 .. size-1; 0 without MPI */
int sp_par_size(void); /* 1 without MPI */
/* 1 on rank 0, the process that writes what belongs to the whole run. */
static inline int sp_par_root(void) { return sp_par_rank() == 0; }

/* Whether every process succeeded: `failed` is this one's status (0 ok).
 * Returns 0 when all are 0; else nonzero on every process, with ctx->error
 * set to the message of the lowest failing rank (prefixed "rank R: " when
 * R > 0), so that rank 0 can report it. */
int sp_par_agree(sp_context *ctx, int failed);

/* Lines [*j0, *j1) of `lines` that rank `rank` of `size` computes: a
 * contiguous block, the first lines % size ranks one line more; empty
 * (j0 == j1) when there are more ranks than lines.  Not collective. */
void sp_par_share(int lines, int rank, int size, int *j0, int *j1);

/* Rank 0 receives in `all` every rank's `mine` in rank order; rank r sends
 * counts[r] floats (the counts, known to every rank, sum to what `all`
 * holds; `all` is used on rank 0 only).  0, or an error in ctx. */
sp_status sp_par_gather_floats(sp_context *ctx, const float *mine, const size_t *counts,
                               float *all);
/* Rank 0 receives every rank's bytes: *bufs[r] (malloc'd, *lens[r] bytes)
 * for r = 1 .. size-1 (bufs[0] is NULL); other ranks get NULL.  Free with
 * sp_par_free_bytes. */
sp_status sp_par_gather_bytes(sp_context *ctx, const void *mine, size_t len, char ***bufs,
                              size_t **lens);
void sp_par_free_bytes(char **bufs, size_t *lens);

#endif
