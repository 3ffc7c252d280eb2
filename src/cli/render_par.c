/*
 * render_par.c -- the report of a distributed `scanplane render`: every
 * process describes the frames it rendered; rank 0 gathers those frames
 * (sp_rr_pack / sp_rr_merge) and writes the one index.html (docs/mpi.md).
 */
#include "cli/par/par.h"
#include "cli/render_report.h"

#include <stdlib.h>

sp_status sp_rr_gather(sp_context *ctx, sp_render_report *r)
{
    if (sp_par_size() == 1)
        return SP_OK;
    char *mine = NULL, **bufs = NULL;
    size_t len = 0, *lens = NULL;
    /* a process that cannot pack still takes part (with no bytes), so
     * that the gather completes; rank 0 then finds the frames missing */
    sp_status st = sp_rr_pack(ctx, r, &mine, &len);
    sp_status g = sp_par_gather_bytes(ctx, mine, st ? 0 : len, &bufs, &lens);
    free(mine);
    if (st || g) {
        sp_par_free_bytes(bufs, lens);
        return st ? st : g;
    }
    for (int k = 1; bufs && k < sp_par_size() && !st; k++)
        st = sp_rr_merge(ctx, r, bufs[k], lens[k]);
    sp_par_free_bytes(bufs, lens);
    return st;
}
