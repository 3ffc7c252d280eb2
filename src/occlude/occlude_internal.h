/*
 * occlude_internal.h -- what the all-pairs loop (occlude.c) and the fast
 * hierarchical path (occlude_fast.c, occlude_tree.c) share, so that both
 * decide visibility by exactly the same rules:
 *   - the occlusion source of an emitter (a facet's centre);
 *   - the "occlusion input regions" contract: an emitter with
 *     nregions >= 0 brings its visibility before occlusion; its gaps (the
 *     hologram minus those regions) start its occluded list;
 *   - the drop / output rule of stages 6 and 7 (occ_finish).
 */
#ifndef SP_OCCLUDE_INTERNAL_H
#define SP_OCCLUDE_INTERNAL_H

#include "scanplane.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The point from which an emitter is projected: (x, z), or a facet's
 * centre ((x + x2)/2, (z + z2)/2). */
static inline void occ_source(const sp_emitter *e, double *px, double *pz)
{
    if (e->kind == SP_EMIT_FACET) {
        *px = 0.5 * (e->x + e->x2);
        *pz = 0.5 * (e->z + e->z2);
    } else {
        *px = e->x;
        *pz = e->z;
    }
}

/* The projection of Q from P onto the hologram line z = 0 (Q.z > P.z). */
static inline double occ_project(double px, double pz, double qx, double qz)
{
    return px + (qx - px) * (-pz) / (qz - pz);
}

/* sp_mask_shadow (the geometry of occlude.c's opening comment), inline so
 * that the all-pairs loop and the fast path run the same operations in the
 * same order and get the same bits.  len: the mask's length, exactly as
 * occ_shadow computes it (the fast path keeps it per mask). */
static inline int occ_shadow_len(double px, double pz, const sp_mask *m, double len,
                                 double h_lo, double h_hi, double eps, double *s0, double *s1)
{
    double ax = m->x0, az = m->z0, bx = m->x1, bz = m->z1;
    if (az <= pz && bz <= pz)
        return 0; /* case 1 first: the cheapest rejection */
    if (!(len > eps))
        return 0; /* degenerate */
    if (fabs((bx - ax) * (pz - az) - (bz - az) * (px - ax)) <= eps * len)
        return 0; /* collinear */
    if (az > 0 && bz > 0)
        return 0; /* wholly in front of the hologram plane */
    if (az > 0 || bz > 0) { /* clip at z = 0 */
        double t = az / (az - bz), cx = ax + t * (bx - ax);
        if (az > 0)
            ax = cx, az = 0;
        else
            bx = cx, bz = 0;
    }
    double lo, hi;
    if (az <= pz && bz <= pz) {
        return 0; /* case 1: behind the point */
    } else if (az > pz && bz > pz) { /* case 2: between point and hologram */
        lo = occ_project(px, pz, ax, az);
        hi = occ_project(px, pz, bx, bz);
        if (lo > hi) {
            double t = lo;
            lo = hi;
            hi = t;
        }
    } else { /* cases 3 and 4: one end in front (F), one at or behind (K) */
        double fx = az > pz ? ax : bx, fz = az > pz ? az : bz;
        double kx = az > pz ? bx : ax, kz = az > pz ? bz : az;
        double cx = kz == pz ? kx : fx + (fz - pz) / (fz - kz) * (kx - fx);
        double f = occ_project(px, pz, fx, fz);
        if (cx > px)
            lo = f, hi = HUGE_VAL;
        else if (cx < px)
            lo = -HUGE_VAL, hi = f;
        else
            return 0; /* through P: collinear after all */
    }
    if (lo < h_lo)
        lo = h_lo;
    if (hi > h_hi)
        hi = h_hi;
    if (!(hi > lo))
        return 0;
    *s0 = lo;
    *s1 = hi;
    return 1;
}

/* The length of a mask as occ_shadow uses it. */
static inline double occ_mask_len(const sp_mask *m)
{
    double ax = m->x0, az = m->z0, bx = m->x1, bz = m->z1;
    return sqrt((bx - ax) * (bx - ax) + (bz - az) * (bz - az));
}

static inline int occ_shadow(double px, double pz, const sp_mask *m, double h_lo,
                             double h_hi, double eps, double *s0, double *s1)
{
    if (m->z0 <= pz && m->z1 <= pz)
        return 0;
    return occ_shadow_len(px, pz, m, occ_mask_len(m), h_lo, h_hi, eps, s0, s1);
}

/* 1 when mask m belongs to one of e's own polygons (never occludes it). */
static inline int occ_own_mask(const sp_emitter *e, const sp_mask *m)
{
    return m->polygon >= 0 && (m->polygon == e->polygon[0] || m->polygon == e->polygon[1]);
}

/* Inserts into occ the parts of the hologram [h0, h1] outside e's input
 * regions (nothing when e->nregions < 0; all of it when 0).  The regions
 * need not be sorted.  scratch is a caller-owned list, overwritten. */
sp_status occ_insert_input_gaps(const sp_emitter *e, double h0, double h1, double tol,
                                sp_extent_list *occ, sp_extent_list *scratch);

/* The last extent of l starting at or before x (binary search); -1 if none. */
static inline int occ_last_starting_by(const sp_extent_list *l, double x)
{
    int a = 0, b = l->count;
    while (a < b) {
        int mid = (a + b) / 2;
        if (l->v[mid].start <= x)
            a = mid + 1;
        else
            b = mid;
    }
    return a - 1;
}

/* 1 when one extent of l holds [lo, hi] within tol. */
static inline int occ_covers(const sp_extent_list *l, double lo, double hi, double tol)
{
    int k = occ_last_starting_by(l, lo + tol);
    return k >= 0 && l->v[k].end >= hi - tol;
}

/* 1 when one extent of l holds [lo, hi] exactly (lo <= hi). */
static inline int occ_contains(const sp_extent_list *l, double lo, double hi)
{
    int k = occ_last_starting_by(l, lo);
    return k >= 0 && l->v[k].end >= hi;
}

/* Grows line j of out to hold at least n emitters (one allocation instead
 * of repeated doubling while the visible points are appended). */
sp_status occ_reserve_line(sp_pointset *out, int j, int n);

/* Counts of one line (summed into sp_occlude_stats after the run). */
typedef struct occ_counts {
    size_t dropped, out, tests, shadows, nodes, groups;
} occ_counts;

/* The fast path for all lines (occlude_fast.c): the same contract and the
 * same output as the all-pairs loop.  *out is already initialised with
 * enough lines; c[j] receives line j's counts. */
sp_status occ_lines_fast(sp_context *ctx, const sp_display *d, const sp_pointset *pts,
                         const sp_maskset *masks, const sp_occlude_opts *o,
                         sp_pointset *out, occ_counts *c, size_t *scratch_peak);

/* Grow the array `arr` (any object pointer, lvalue) to n elements with
 * realloc: 1 on success; on failure 0 and the array as it was, so that a
 * workspace with several arrays stays consistent until its capacity is
 * raised. */
#define OCC_GROW(arr, n) occ_grow_(&(arr), (size_t)(n), sizeof *(arr))
static inline int occ_grow_(void *parr, size_t n, size_t size)
{
    void *old, *p;
    memcpy(&old, parr, sizeof old);
    if (!(p = realloc(old, n * size)))
        return 0;
    memcpy(parr, &p, sizeof p);
    return 1;
}

/* The capacity for n elements, doubling from cap (or min0 when 0). */
static inline int occ_capacity(int cap, int min0, int n)
{
    int c = cap ? cap : min0;
    while (c < n)
        c *= 2;
    return c;
}

/* arr holds at least n elements (its capacity in cap, grown by doubling
 * from min0); 0 when out of memory, arr and cap unchanged. */
#define OCC_RESERVE(arr, cap, n, min0) occ_reserve_(&(arr), &(cap), (n), (min0), sizeof *(arr))
static inline int occ_reserve_(void *parr, int *cap, int n, int min0, size_t size)
{
    if (n <= *cap)
        return 1;
    int c = occ_capacity(*cap, min0, n);
    if (!occ_grow_(parr, (size_t)c, size))
        return 0;
    *cap = c;
    return 1;
}

#endif
