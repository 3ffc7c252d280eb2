/*
 * dense_internal.h -- the contours of the dense stage (not public).
 *
 * A contour is a chain of masks of one object in one scanplane, each
 * traversed forward (end 0 -> end 1) or reversed, meeting end to end: a
 * closed loop (the cross-section of a closed surface) or an open chain (an
 * open surface's edge ends it, or a node where more than two masks meet).
 */
#ifndef SP_DENSE_INTERNAL_H
#define SP_DENSE_INTERNAL_H

#include "scanplane.h"

/* Mask ends closer than this (mm, in x and in z) are one node of a contour:
 * faces that share an edge give bit-identical ends, this only absorbs the
 * rounding of faces that do not share their vertices. */
#define DN_NODE_TOL_MM 1e-6

/* A sample closer than this (mm of contour length) to a node lies on it:
 * on the edge the two faces share. */
#define DN_SNAP_MM 1e-9

typedef struct dn_step {
    int mask;  /* index into the scanplane's mask line */
    int rev;   /* 1: traversed from end 1 to end 0 */
} dn_step;

typedef struct dn_contour {
    int first, count; /* steps[first .. first + count - 1] */
    int closed;
    double length;    /* mm */
    int npoints;      /* max(1, round(length x density)) */
} dn_contour;

/* The contours of one object in one scanplane. */
typedef struct dn_line {
    int ncontours, nsteps;
    dn_contour *contours;
    dn_step *steps;
} dn_line;

void dn_line_free(dn_line *l);

/*
 * Chain masks v[idx[0..n-1]] (one object, one scanplane; ve: their edges,
 * parallel to v) into contours.
 * Each closed loop starts at its node of smallest model-space position
 * (lexicographic x, y, z; model positions from the masks' edge parameters
 * and `model`) and runs with positive signed area in world (x, z); an open
 * chain starts at its end of smaller model position.  So the contours, and the points placed along
 * them, do not depend on the order of the masks, and an object that moves
 * without changing its cross-section keeps them in model space.
 * Returns SP_ERR_NOMEM on allocation failure.
 */
sp_status dn_chain(const sp_mask *v, const sp_mask_edge *ve, const int *idx, int n,
                   const sp_mesh *model, dn_line *out);

/* The model-space position of end e of the mask whose edges are me. */
sp_vec3 dn_model_end(const sp_mask_edge *me, int e, const sp_mesh *model);

/* The world point where step s begins / ends. */
void dn_step_start(const sp_mask *v, dn_step s, double *x, double *z);
void dn_step_end(const sp_mask *v, dn_step s, double *x, double *z);

/* Which end of the mask a step begins at. */
static inline int dn_start_end(dn_step s) { return s.rev ? 1 : 0; }

#endif
