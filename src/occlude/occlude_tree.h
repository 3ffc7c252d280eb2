/*
 * occlude_tree.h -- the per-scanplane mask hierarchy of the fast occlusion
 * path (occlude_tree.c builds it, occlude_fast.c queries it; the method is
 * in occlude_fast.c's opening comment and docs/occlude.md).
 *
 * The masks of one scanplane are linked into chains: two masks are
 * neighbours when they share an end bit for bit and no third mask ends
 * there (sp_slice_masks computes the crossings of a shared edge from the
 * edge's ends in a fixed order, so the masks of a closed mesh form closed
 * chains).  Each chain gets a balanced binary tree over its masks in chain
 * order; the chains (and the masks that cannot join one) are then joined
 * by a median split on their centres.  Every node covers a contiguous run
 * of tree.mask[], so "does node n hold one of these masks" is a range test.
 */
#ifndef SP_OCCLUDE_TREE_H
#define SP_OCCLUDE_TREE_H

#include "scanplane.h"

typedef struct occ_node {
    double x0, z0, x1, z1; /* bounding box of its masks, mm                */
    double ltot;           /* chain nodes: total length of its masks, mm    */
    double rep[4][2];      /* chain nodes: (x, z) of the first and last
                              vertex of its run and of its vertices of least
                              and greatest x                                 */
    int lo, hi;            /* its masks are tree.mask[lo .. hi-1]           */
    int child[2];          /* -1 -1 for a leaf (hi == lo + 1)               */
    int chain;             /* 1: its masks form one connected run of a chain
                              (consecutive masks share an end bit for bit),
                              each with both ends at z <= 0 and length >
                              geom_eps_mm                                    */
} occ_node;

typedef struct occ_poly_pos {
    int polygon, pos; /* hash slot: polygon (-1: empty), its first mask */
} occ_poly_pos;

typedef struct occ_tree {
    int nmask;        /* masks in mask[] (tree masks, then wild ones)        */
    int ntree;        /* mask[0 .. ntree-1] are in the tree                  */
    int nnode, root;  /* root -1 when the tree is empty                      */
    sp_mask *mask;    /* unmodified copies of the line's masks, tree order   */
    double *len;      /* their lengths (occ_mask_len)                         */
    unsigned char *link; /* link[pos] = 1: mask[pos + 1] follows mask[pos]
                            in one chain (they share an end bit for bit)     */
    occ_node *node;
    occ_poly_pos *pp; /* open-addressing table polygon -> first position,
                         npp slots (a power of two)                          */
    int *ppnext;      /* next position of the same polygon, -1 at the end    */
    int npp;
    /* By position, for the per-group tests of occlude_fast.c (contiguous
     * arrays that vectorise):                                               */
    double *ax, *az, *bx, *bz; /* the ends of mask[pos] (x0, z0, x1, z1)   */
    int *vfirst;      /* tree positions of a chain: index in vx/vz of the
                         vertex mask[pos] is entered by in chain order (its
                         exit vertex follows: masks pos .. pos+k-1 of one
                         chain have vertices vfirst[pos] .. vfirst[pos]+k);
                         -1 for a lone mask that is in no chain             */
    double *vx, *vz;  /* the chains' vertices, chain by chain               */
    int *runend;      /* tree positions: the end of the run of linked masks
                         holding pos (its chain's last position + 1; pos + 1
                         for a lone mask)                                    */
    int nvert;
    /* capacities and build scratch, reused from line to line */
    int cap_mask, cap_len, cap_link, cap_node, cap_pp, cap_ppnext, cap_scratch;
    int cap_soa, cap_vert;
    void *scratch;
} occ_tree;

/* Builds the hierarchy of masks[0..n-1] (reusing t's storage).  Masks with
 * a non-finite or huge coordinate (|c| > 1e12 mm) are "wild": kept out of
 * the tree, at mask[ntree .. nmask-1], and tested for every point. */
sp_status occ_tree_build(occ_tree *t, const sp_mask *masks, int n, double eps);

void occ_tree_free(occ_tree *t);

/* Bytes held by t (for the peak-memory figure). */
size_t occ_tree_bytes(const occ_tree *t);

/* The first position of polygon p's masks in mask[] (then ppnext[pos]
 * until -1, ascending), or -1 when it has none in this scanplane. */
int occ_tree_polygon(const occ_tree *t, int polygon);

#endif
