/*
 * dense_plan.h -- the layout of sp_dense_plan (private to src/dense).
 */
#ifndef SP_DENSE_PLAN_H
#define SP_DENSE_PLAN_H

#include "dense/dense_internal.h"

struct sp_dense_plan {
    int nobj, nlines;
    sp_dense_object *objs;     /* copies of the callers' descriptions     */
    const sp_maskset *masks;   /* not owned: must outlive the plan        */
    dn_line *lines;            /* [k * nlines + j]: object k, scanplane j */
    size_t *count;             /* points of each object                   */
    sp_aniso_stats *aniso;     /* anisotropic objects: what sp_dense_emit
                                  made of each (written by it)            */
};

#endif
