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
 * Input regions (the "occlusion input regions" contract): an emitter with
 * nregions >= 0 arrives with its visibility before occlusion (e.g. the
 * polygon-plane limit of a dense surface point); the hologram outside those
 * regions is inserted into its occluded list first, so the output is its
 * input regions minus the shadows, by the same drop and merge rules.
 * nregions -1 means the whole line.  A facet (SP_EMIT_FACET) is projected
 * from its centre ((x + x2)/2, (z + z2)/2).
 *
 * This file is the plain all-pairs loop (opts.accelerate = 0,
 * sp_occlude_point): every point against every mask of its scanplane.  The
 * default (accelerate = 1) is the hierarchical exact path of
 * occlude_fast.c, which gives the same output without visiting every mask.
 */
#include "occlude/occlude_internal.h"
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
    double lo, hi, x, z;
    occ_source(e, &x, &z);
    if (!(z < o->z_max_mm) || !(z < 0) || z < o->z_min_mm)
        return 0;
    if (x < o->x_min_mm || x > o->x_max_mm)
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

int sp_mask_shadow(double px, double pz, const sp_mask *m, double h_lo,
                   double h_hi, double eps, double *s0, double *s1)
{
    return occ_shadow(px, pz, m, h_lo, h_hi, eps, s0, s1);
}

sp_status occ_insert_input_gaps(const sp_emitter *e, double h0, double h1, double tol,
                                sp_extent_list *occ, sp_extent_list *scratch)
{
    if (e->nregions < 0)
        return SP_OK;
    sp_extents_clear(scratch);
    for (int r = 0; r < e->nregions; r++)
        if (sp_extents_insert(scratch, e->regions[r].start, e->regions[r].end, 0))
            return SP_ERR_NOMEM;
    double x = h0; /* the gaps between the regions, within [h0, h1] */
    for (int r = 0; r <= scratch->count && x < h1; r++) {
        double a = r < scratch->count ? scratch->v[r].start : h1;
        if (a > h1)
            a = h1;
        if (a > x && sp_extents_insert(occ, x, a, tol))
            return SP_ERR_NOMEM;
        if (r < scratch->count && scratch->v[r].end > x)
            x = scratch->v[r].end;
    }
    return SP_OK;
}

sp_status sp_occlude_point(const sp_display *d, const sp_emitter *e,
                           const sp_mask *masks, int n,
                           const sp_occlude_opts *o, sp_extent_list *occluded)
{
    double h0, h1, s0, s1, px, pz;
    sp_display_extent(d, &h0, &h1);
    occ_source(e, &px, &pz);
    sp_extents_clear(occluded);
    for (int k = 0; k < n; k++) {
        if (occ_own_mask(e, &masks[k]))
            continue;
        if (occ_shadow(px, pz, &masks[k], h0, h1, o->geom_eps_mm, &s0, &s1) &&
            sp_extents_insert(occluded, s0, s1, o->merge_tol_mm))
            return SP_ERR_NOMEM;
    }
    if (e->nregions >= 0) {
        sp_extent_list gaps;
        sp_extents_init(&gaps);
        sp_status st = occ_insert_input_gaps(e, h0, h1, o->merge_tol_mm, occluded, &gaps);
        sp_extents_free(&gaps);
        return st;
    }
    return SP_OK;
}

/* ------------------------------------------------------------------ */
/* Stages 5-7 per scanplane                                            */
/* ------------------------------------------------------------------ */

sp_status occ_reserve_line(sp_pointset *out, int j, int n)
{
    sp_line *l = &out->lines[j];
    if (n <= l->cap)
        return SP_OK;
    sp_emitter *p = realloc(l->pts, (size_t)n * sizeof *p);
    if (!p)
        return SP_ERR_NOMEM;
    l->pts = p;
    l->cap = n;
    return SP_OK;
}

/* The all-pairs loop over one line. */
static sp_status occlude_line(const sp_display *d, const sp_line *pts,
                              const sp_mask_line *ml, const sp_occlude_opts *o,
                              sp_pointset *out, int j, occ_counts *c)
{
    sp_status st = SP_OK;
    sp_extent_list occ, vis;
    sp_extents_init(&occ);
    sp_extents_init(&vis);
    int nm = ml ? ml->count : 0;
    if (pts->count > 0 && occ_reserve_line(out, j, pts->count))
        st = SP_ERR_NOMEM;
    for (int i = 0; i < pts->count && !st; i++) {
        const sp_emitter *e = &pts->pts[i];
        double lo, hi;
        if (!sp_emitter_range(d, e, &lo, &hi)) {
            c->dropped++;
            continue;
        }
        if (!o->range_only) /* the seed's span: the whole hologram */
            sp_display_extent(d, &lo, &hi);
        c->tests += (size_t)nm;
        if ((st = sp_occlude_point(d, e, nm ? ml->v : NULL, nm, o, &occ)))
            break;
        if (occ_covers(&occ, lo, hi, o->merge_tol_mm)) { /* stage 6 */
            c->dropped++;
            continue;
        }
        if ((st = sp_extents_complement(&occ, lo, hi, &vis)))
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
    sp_extents_free(&occ);
    sp_extents_free(&vis);
    return st;
}

/* All lines with the all-pairs loop, in parallel over lines. */
static sp_status all_pairs_lines(sp_context *ctx, const sp_display *d, const sp_pointset *pts,
                                 const sp_maskset *masks, const sp_occlude_opts *o,
                                 sp_pointset *out, occ_counts *c)
{
    int nl = pts->nlines;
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
    return failed ? SP_ERR_NOMEM : SP_OK;
}

sp_status sp_occlude_lines(sp_context *ctx, const sp_display *d,
                           const sp_pointset *pts, const sp_maskset *masks,
                           const sp_occlude_opts *o, sp_pointset *out,
                           sp_occlude_stats *stats)
{
    int nl = pts->nlines;
    if (sp_pointset_init(out, nl > d->scanplanes ? nl : d->scanplanes))
        return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    occ_counts *c = calloc((size_t)(nl > 0 ? nl : 1), sizeof *c);
    if (!c) {
        sp_pointset_free(out);
        return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    }
    size_t scratch = 0;
    sp_status st = o->accelerate ? occ_lines_fast(ctx, d, pts, masks, o, out, c, &scratch)
                                 : all_pairs_lines(ctx, d, pts, masks, o, out, c);
    if (!st && stats) {
        for (int j = 0; j < nl; j++) {
            stats->points_dropped += c[j].dropped;
            stats->points_out += c[j].out;
            stats->tests += c[j].tests;
            stats->shadows += c[j].shadows;
            stats->nodes += c[j].nodes;
            stats->groups += c[j].groups;
        }
        if (scratch > stats->scratch_bytes)
            stats->scratch_bytes = scratch;
    }
    free(c);
    if (st) {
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
