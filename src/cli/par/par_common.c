/*
 * par_common.c -- the parts of par.h that are the same with and without
 * MPI: how lines are shared out, freeing gathered bytes.
 */
#include "cli/par/par.h"

#include <stdlib.h>

void sp_par_share(int lines, int rank, int size, int *j0, int *j1)
{
    int base = lines / size, extra = lines % size;
    *j0 = rank * base + (rank < extra ? rank : extra);
    *j1 = *j0 + base + (rank < extra);
}

void sp_par_free_bytes(char **bufs, size_t *lens)
{
    for (int r = 0; bufs && r < sp_par_size(); r++)
        free(bufs[r]);
    free(bufs);
    free(lens);
}
