/*
 * par_serial.c -- par.h without MPI: one process of one.  Built when CMake
 * finds no MPI; `scanplane render` and `fringe` then run as they always did.
 */
#include "cli/par/par.h"

#include <string.h>

int sp_par_begin(sp_context *ctx, int *argc, char ***argv) { return 0; }
int sp_par_end(int status) { return status; }
int sp_par_rank(void) { return 0; }
int sp_par_size(void) { return 1; }
int sp_par_agree(sp_context *ctx, int failed) { return failed; }

sp_status sp_par_gather_floats(sp_context *ctx, const float *mine, const size_t *counts,
                               float *all)
{
    if (all != mine)
        memcpy(all, mine, counts[0] * sizeof *all);
    return SP_OK;
}

sp_status sp_par_gather_bytes(sp_context *ctx, const void *mine, size_t len, char ***bufs,
                              size_t **lens)
{
    *bufs = NULL;
    *lens = NULL;
    return SP_OK;
}
