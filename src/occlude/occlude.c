/*
 * occlude.c -- stages 2, 5, 6 and 7 of OccFilt (seed Appendix A,
 * OccFiltClipBoundedPoints, OccFiltExecuteOcclusion,
 * OccFiltDiscardFullyOccludedPoints, OccFiltWriteHiroshifiedData).
 *
 * The shadow of a mask A-B seen from a point P = (px, pz), pz < 0, on the
 * hologram line z = 0 (central projection from P):
 *     proj(Q) = px + (Q.x - px) (0 - pz) / (Q.z - pz),   Q.z > pz.
 * The mask is first clipped to z <= 0 (beyond the hologram plane it cannot
 * stand between P and the line).  Then, in the seed's order:
 *   - own polygon (the point's polygon[0] or [1]): skipped (caller);
 *   - collinear (P within eps of the mask's line): rays along the line only,
 *     a set of measure zero: no shadow;
 *   1. both ends at or behind P's depth (z <= pz): no shadow;
 *   2. both ends in front (z > pz): [proj(A), proj(B)], sorted;
 *   3. one end in front (F), the other (K) at or behind pz, both on the same
 *      side of P: the part of the mask near P's depth line projects to
 *      infinity on that side, so the shadow is [proj(F), +inf) or
 *      (-inf, proj(F)], clipped to the hologram edge;
 *   4. skew (ends on opposite sides, one in front): split at z = pz at
 *      C = F + t (K - F), t = (F.z - pz)/(F.z - K.z); the part behind casts
 *      nothing and the near part F-C is case 3 on the side of C.x.
 * Cases 3 and 4 are one computation: the side is that of the crossing C.
 *
 * Each shadow, clipped to the hologram extent, is union-inserted into the
 * point's occluded list (sp_extents_insert, merge tolerance merge_tol_mm).
 * A point is dropped (stage 6) when one occluded extent covers its
 * visibility span to within merge_tol_mm; the others get the complement of
 * the occluded list within that span (stage 7).  The span is, as in the
 * seed, the whole hologram extent; with opts.range_only it is the point's
 * contribution range (Nyquist interval within the hologram), the only part
 * the fringe engine uses: points hidden there are dropped too, and the
 * fringe is the same.
 *
 * Acceleration (opts.accelerate): masks of a line are sorted by their
 * nearest depth (max z, clipped to 0), so the loop for a point stops at the
 * first mask wholly behind it; masks wholly outside the cone from the point
 * through its visibility span are skipped (their shadows miss it); and
 * the loop stops as soon as the point is fully occluded.  The plain
 * all-pairs loop is sp_occlude_point; both give the same output.
 */
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

void sp_occlude_opts_default(sp_occlude_opts *o)
{
    memset(o, 0, sizeof *o);
    o->backface_cull = 0;
    o->z_min_mm = -1e9;
    o->z_max_mm = 0.0;
    o->x_min_mm = -1e9;
    o->x_max_mm = 1e9;
    o->merge_tol_mm = 1e-6;
    o->geom_eps_mm = 1e-9;
    o->amplitude = 1.0;
    o->random_phase = 1;
    o->seed = 1;
    o->accelerate = 1;
}

/* ------------------------------------------------------------------ */
/* Stage 2: cull unusable points                                       */
/* ------------------------------------------------------------------ */

static int usable(const sp_display *d, const sp_occlude_opts *o, const sp_emitter *e)
{
    double lo, hi;
    if (!(e->z < o->z_max_mm) || !(e->z < 0) || e->z < o->z_min_mm)
        return 0;
    if (e->x < o->x_min_mm || e->x > o->x_max_mm)
        return 0;
    return sp_emitter_range(d, e, &lo, &hi);
}

sp_status sp_occlude_cull(sp_context *ctx, const sp_display *d,
                          const sp_occlude_opts *o, sp_pointset *ps,
                          sp_occlude_stats *stats)
{
    (void)ctx;
    size_t culled = 0;
    for (int j = 0; j < ps->nlines; j++) {
        sp_line *l = &ps->lines[j];
        int w = 0;
        for (int i = 0; i < l->count; i++) {
            if (usable(d, o, &l->pts[i]))
                l->pts[w++] = l->pts[i];
            else
                culled++; /* its regions stay in the line's arena */
        }
        l->count = w;
    }
    if (stats)
        stats->points_culled += culled;
    return SP_OK;
}

/* ------------------------------------------------------------------ */
/* Stage 5: the shadow of one mask                                      */
/* ------------------------------------------------------------------ */

static double project(double px, double pz, double qx, double qz)
{
    return px + (qx - px) * (-pz) / (qz - pz);
}

int sp_mask_shadow(double px, double pz, const sp_mask *m, double h_lo,
                   double h_hi, double eps, double *s0, double *s1)
{
    double ax = m->x0, az = m->z0, bx = m->x1, bz = m->z1;
    if (az <= pz && bz <= pz)
        return 0; /* case 1 first: the cheapest rejection */
    double len = sqrt((bx - ax) * (bx - ax) + (bz - az) * (bz - az));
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
        lo = project(px, pz, ax, az);
        hi = project(px, pz, bx, bz);
        if (lo > hi) {
            double t = lo;
            lo = hi;
            hi = t;
        }
    } else { /* cases 3 and 4: one end in front (F), one at or behind (K) */
        double fx = az > pz ? ax : bx, fz = az > pz ? az : bz;
        double kx = az > pz ? bx : ax, kz = az > pz ? bz : az;
        double cx = kz == pz ? kx : fx + (fz - pz) / (fz - kz) * (kx - fx);
        double f = project(px, pz, fx, fz);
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

static int own_mask(const sp_emitter *e, const sp_mask *m)
{
    return m->polygon >= 0 && (m->polygon == e->polygon[0] || m->polygon == e->polygon[1]);
}

sp_status sp_occlude_point(const sp_display *d, const sp_emitter *e,
                           const sp_mask *masks, int n,
                           const sp_occlude_opts *o, sp_extent_list *occluded)
{
    double h0, h1, s0, s1;
    sp_display_extent(d, &h0, &h1);
    sp_extents_clear(occluded);
    for (int k = 0; k < n; k++) {
        if (own_mask(e, &masks[k]))
            continue;
        if (sp_mask_shadow(e->x, e->z, &masks[k], h0, h1, o->geom_eps_mm, &s0, &s1) &&
            sp_extents_insert(occluded, s0, s1, o->merge_tol_mm))
            return SP_ERR_NOMEM;
    }
    return SP_OK;
}

/* ------------------------------------------------------------------ */
/* Stages 5-7 per scanplane                                            */
/* ------------------------------------------------------------------ */

/* 1 when one extent of l holds [lo, hi] within tol (binary search for the
 * last extent starting at or before lo + tol). */
static int covers(const sp_extent_list *l, double lo, double hi, double tol)
{
    int a = 0, b = l->count;
    while (a < b) {
        int mid = (a + b) / 2;
        if (l->v[mid].start <= lo + tol)
            a = mid + 1;
        else
            b = mid;
    }
    return a > 0 && l->v[a - 1].end >= hi - tol;
}

typedef struct sorted_mask {
    sp_mask m;
    double zmax; /* nearest depth of the mask, clipped to the hologram plane */
} sorted_mask;

static int cmp_zmax_desc(const void *pa, const void *pb)
{
    const sorted_mask *a = pa, *b = pb;
    return a->zmax > b->zmax ? -1 : a->zmax < b->zmax;
}

typedef struct line_counts {
    size_t dropped, out, tests, shadows;
} line_counts;

/* Occluded list of e against depth-sorted masks, stopping early. */
static sp_status occlude_sorted(const sp_display *d, const sp_emitter *e,
                                const sorted_mask *sm, int n, double lo,
                                double hi, const sp_occlude_opts *o,
                                sp_extent_list *occ, line_counts *c)
{
    double h0, h1, s0, s1;
    sp_display_extent(d, &h0, &h1);
    sp_extents_clear(occ);
    /* The cone from P through the ends of its visibility span: rays
     * d_lo = (lo - px, -pz), d_hi = (hi - px, -pz).  A mask with both ends
     * strictly left of the d_lo line or right of the d_hi line misses the
     * cone, so its shadow misses [lo, hi]: skipped (exact, no tolerance
     * needed: a mask touching a boundary ray is kept). */
    double lx = lo - e->x, hx = hi - e->x, dz = -e->z;
    for (int k = 0; k < n && sm[k].zmax > e->z; k++) {
        const sp_mask *m = &sm[k].m;
        double ux0 = m->x0 - e->x, uz0 = m->z0 - e->z, ux1 = m->x1 - e->x, uz1 = m->z1 - e->z;
        if ((lx * uz0 - dz * ux0 > 0 && lx * uz1 - dz * ux1 > 0) ||
            (hx * uz0 - dz * ux0 < 0 && hx * uz1 - dz * ux1 < 0))
            continue;
        c->tests++;
        if (own_mask(e, &sm[k].m) ||
            !sp_mask_shadow(e->x, e->z, &sm[k].m, h0, h1, o->geom_eps_mm, &s0, &s1))
            continue;
        c->shadows++;
        if (sp_extents_insert(occ, s0, s1, o->merge_tol_mm))
            return SP_ERR_NOMEM;
        if (covers(occ, lo, hi, o->merge_tol_mm))
            break; /* fully occluded: nothing more can change the verdict */
    }
    return SP_OK;
}

/* Input regions (the "occlusion input regions" contract: an emitter with
 * nregions >= 0 is visible before occlusion only there, e.g. a dense
 * point's polygon-plane limit).  The span narrows to their hull; 0 when
 * nothing of them lies in it. */
static int input_hull(const sp_emitter *e, double *lo, double *hi)
{
    if (e->nregions == 0)
        return 0;
    double a = e->regions[0].start, b = e->regions[e->nregions - 1].end;
    *lo = a > *lo ? a : *lo;
    *hi = b < *hi ? b : *hi;
    return *hi > *lo;
}

/* vis = vis intersected with e's input regions (tmp: scratch). */
static sp_status keep_input(const sp_emitter *e, sp_extent_list *vis, sp_extent_list *tmp)
{
    if (sp_extents_intersect(vis, e->regions, e->nregions, tmp))
        return SP_ERR_NOMEM;
    sp_extent_list t = *vis;
    *vis = *tmp;
    *tmp = t;
    return SP_OK;
}

static sp_status occlude_line(const sp_display *d, const sp_line *pts,
                              const sp_mask_line *ml, const sp_occlude_opts *o,
                              sp_pointset *out, int j, line_counts *c)
{
    sp_status st = SP_OK;
    sp_extent_list occ, vis, tmp;
    sp_extents_init(&occ);
    sp_extents_init(&vis);
    sp_extents_init(&tmp);
    int nm = ml ? ml->count : 0;
    sorted_mask *sm = NULL;
    if (o->accelerate && nm > 0) {
        sm = malloc((size_t)nm * sizeof *sm);
        if (!sm)
            return SP_ERR_NOMEM;
        for (int k = 0; k < nm; k++) {
            sm[k].m = ml->v[k];
            double z = fmax(ml->v[k].z0, ml->v[k].z1);
            sm[k].zmax = z > 0 ? 0 : z;
        }
        qsort(sm, (size_t)nm, sizeof *sm, cmp_zmax_desc);
    }
    for (int i = 0; i < pts->count && !st; i++) {
        const sp_emitter *e = &pts->pts[i];
        double lo, hi;
        if (!sp_emitter_range(d, e, &lo, &hi)) {
            c->dropped++;
            continue;
        }
        if (!o->range_only) /* the seed's span: the whole hologram */
            sp_display_extent(d, &lo, &hi);
        if (e->nregions >= 0 && !input_hull(e, &lo, &hi)) {
            c->dropped++; /* its input regions miss the span */
            continue;
        }
        if (sm) {
            st = occlude_sorted(d, e, sm, nm, lo, hi, o, &occ, c);
        } else {
            c->tests += (size_t)nm;
            st = sp_occlude_point(d, e, nm ? ml->v : NULL, nm, o, &occ);
        }
        if (st)
            break;
        if (covers(&occ, lo, hi, o->merge_tol_mm)) { /* stage 6 */
            c->dropped++;
            continue;
        }
        if ((st = sp_extents_complement(&occ, lo, hi, &vis)))
            break;
        if (e->nregions >= 0 && (st = keep_input(e, &vis, &tmp)))
            break;
        if (vis.count == 0) {
            c->dropped++;
            continue;
        }
        sp_emitter v = *e; /* stage 7 */
        v.nregions = vis.count;
        v.regions = vis.v;
        if ((st = sp_pointset_add(out, j, &v)))
            break;
        c->out++;
    }
    free(sm);
    sp_extents_free(&occ);
    sp_extents_free(&vis);
    sp_extents_free(&tmp);
    return st;
}

sp_status sp_occlude_lines(sp_context *ctx, const sp_display *d,
                           const sp_pointset *pts, const sp_maskset *masks,
                           const sp_occlude_opts *o, sp_pointset *out,
                           sp_occlude_stats *stats)
{
    int nl = pts->nlines;
    if (sp_pointset_init(out, nl > d->scanplanes ? nl : d->scanplanes))
        return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    line_counts *c = calloc((size_t)(nl > 0 ? nl : 1), sizeof *c);
    if (!c) {
        sp_pointset_free(out);
        return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    }
    /* Threads only pay off beyond ~1e5 point-mask pairs (a wake-up of the
     * pool costs more than the tumbling cubes' whole occlusion). */
    double work = 0;
    for (int j = 0; j < nl; j++)
        work += (double)pts->lines[j].count *
                (masks && j < masks->nlines ? masks->lines[j].count : 0);
    int failed = 0, done = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(sp_context_threads(ctx)) if (work > 1e5)
    for (int j = 0; j < nl; j++) {
        int bad;
#pragma omp atomic read
        bad = failed;
        if (bad)
            continue;
        const sp_mask_line *ml = masks && j < masks->nlines ? &masks->lines[j] : NULL;
        if (occlude_line(d, &pts->lines[j], ml, o, out, j, &c[j])) {
#pragma omp atomic write
            failed = 1;
        }
        int now;
#pragma omp atomic capture
        now = ++done;
#ifdef _OPENMP
        if (omp_get_thread_num() == 0) /* the callback is not thread-safe */
#endif
            sp_progress(ctx, "occlude", (double)now / nl);
    }
    if (!failed && stats) {
        for (int j = 0; j < nl; j++) {
            stats->points_dropped += c[j].dropped;
            stats->points_out += c[j].out;
            stats->tests += c[j].tests;
            stats->shadows += c[j].shadows;
        }
    }
    free(c);
    if (failed) {
        sp_pointset_free(out);
        return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    }
    return SP_OK;
}

sp_status sp_occlude_meshes(sp_context *ctx, const sp_display *d,
                            const sp_mesh *meshes, int nmeshes,
                            const sp_occlude_opts *o, sp_pointset *out,
                            sp_occlude_stats *stats)
{
    sp_occlude_opts def;
    memset(out, 0, sizeof *out);
    if (!o) {
        sp_occlude_opts_default(&def);
        o = &def;
    }
    if (!(o->z_max_mm <= 0) || !(o->merge_tol_mm >= 0) || !(o->geom_eps_mm >= 0))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "occlusion options: z_max_mm must be <= 0 and tolerances >= 0");
    if (!isfinite(o->amplitude))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "occlusion options: amplitude must be finite, not %g", o->amplitude);
    sp_occlude_stats local;
    memset(&local, 0, sizeof local);
    sp_pointset pts;
    sp_maskset ms;
    memset(&ms, 0, sizeof ms);
    sp_status st = sp_slice_points(ctx, d, meshes, nmeshes, o, &pts, &local);
    if (st)
        return st;
    if (!(st = sp_occlude_cull(ctx, d, o, &pts, &local)) &&
        !(st = sp_slice_masks(ctx, d, meshes, nmeshes, o, &ms))) {
        for (int j = 0; j < ms.nlines; j++)
            local.masks += (size_t)ms.lines[j].count;
        st = sp_occlude_lines(ctx, d, &pts, &ms, o, out, &local);
    }
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
    if (!st && stats)
        *stats = local;
    return st;
}
