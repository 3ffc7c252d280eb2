/*
 * aniso_emit.c -- a dense point of an anisotropic object -> one or two
 * emitters whose amplitude is tabulated at knots across their contribution
 * range (docs/anisotropic.md, "Emitters").
 *
 * A closed surface is seen only from outside: one emitter, the outward
 * normal, the dense stage's regions (its polygon-plane limit).  An open
 * surface is seen from both sides, and which side an eye sees changes where
 * the eye crosses the surface's plane: the amplitude jumps there (lit side
 * to unlit side), which no interpolant follows.  So each side becomes an
 * emitter of its own, with its own normal and, as visible regions, the
 * hologram positions from which that side is seen (sp_dense_plane_limit of
 * N and of -N): the two emitters share the point's position and phase, and
 * their regions do not overlap, so their sum is the point with the jump in
 * exactly the right place.
 */
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>

/* Samples in [lo, hi] plus one: more knots than that buy nothing. */
static int knot_cap(const sp_display *d, double lo, double hi)
{
    double n = floor((hi - lo) / d->pitch_mm) + 2;
    return n > SP_ANISO_MAX_KNOTS ? SP_ANISO_MAX_KNOTS : n < 2 ? 2 : (int)n;
}

static void count(sp_aniso_stats *st, const sp_aniso_fit *fit)
{
    if (!st)
        return;
    st->points++;
    st->constant += fit->nknots <= 1;
    st->knots += fit->nknots > 1 ? (size_t)fit->nknots : 0;
    st->capped += (size_t)fit->capped;
    st->worst = fmax(st->worst, fit->checked);
}

/* One emitter: e with normal a->n, the given regions, knotted amplitude. */
static sp_status emit_side(const sp_display *d, const sp_aniso_point *a, const sp_emitter *e,
                           int nregions, sp_extent *regions, sp_pointset *out, int j,
                           int *added, sp_aniso_stats *st)
{
    sp_emitter x = *e;
    x.nregions = nregions;
    x.regions = nregions > 0 ? regions : NULL;
    x.nx = a->n.x, x.ny = a->n.y, x.nz = a->n.z;
    x.amp.kind = SP_AMP_CONSTANT;
    double lo, hi, knots[SP_ANISO_MAX_KNOTS];
    sp_aniso_fit fit = {1, 0, 0, 0, 0, 0};
    if (!sp_emitter_range(d, &x, &lo, &hi)) {
        x.amplitude = sp_aniso_amplitude(a, x.x); /* contributes nowhere */
    } else {
        sp_status s = sp_aniso_knots(a, lo, hi, SP_ANISO_TOLERANCE, knot_cap(d, lo, hi), knots,
                                     &fit);
        if (s)
            return s;
        x.amplitude = fit.nknots > 1 ? fit.peak : knots[0];
        if (fit.nknots > 1) {
            x.amp.kind = SP_AMP_KNOTS;
            x.amp.nknots = fit.nknots;
            x.amp.knots = knots; /* copied into the line's arena */
        }
    }
    sp_status s = sp_pointset_add(out, j, &x);
    if (s)
        return s;
    count(st, &fit);
    (*added)++;
    return SP_OK;
}

/* regions = [side] within e's regions (all of it when nregions < 0);
 * returns their count (regions has room for e->nregions + 1). */
static int side_regions(const sp_emitter *e, sp_extent side, sp_extent *regions)
{
    if (e->nregions < 0) {
        regions[0] = side;
        return 1;
    }
    int n = 0;
    for (int i = 0; i < e->nregions; i++) {
        double lo = fmax(e->regions[i].start, side.start), hi = fmin(e->regions[i].end, side.end);
        if (hi > lo)
            regions[n++] = (sp_extent){lo, hi};
    }
    return n;
}

static sp_status emit_two_sided(const sp_display *d, const sp_aniso_point *a,
                                const sp_emitter *e, sp_pointset *out, int j, int *added,
                                sp_aniso_stats *st)
{
    double h0, h1;
    sp_display_extent(d, &h0, &h1);
    sp_extent lim[2];
    sp_vec3 n = a->n, back = {-n.x, -n.y, -n.z};
    int has[2] = {sp_dense_plane_limit(e->x, e->z, n.x, n.z, h0, h1, &lim[0]),
                  sp_dense_plane_limit(e->x, e->z, back.x, back.z, h0, h1, &lim[1])};
    if (!has[0] && !has[1]) { /* edge-on from every position: the side the centre sees */
        sp_aniso_point c = *a;
        c.n = sp_shade_facing(n, sp_shade_view_dir(a->p, (sp_vec3){0, 0, d->viewer_distance_mm}), 1);
        return emit_side(d, &c, e, e->nregions, e->regions, out, j, added, st);
    }
    size_t room = (size_t)(e->nregions > 0 ? e->nregions : 0) + 1;
    sp_extent *regions = malloc(room * sizeof *regions);
    if (!regions)
        return SP_ERR_NOMEM;
    sp_status s = SP_OK;
    for (int side = 0; side < 2 && !s; side++) {
        int nr = has[side] ? side_regions(e, lim[side], regions) : 0;
        if (nr == 0)
            continue;
        sp_aniso_point sa = *a;
        sa.n = side ? back : n;
        s = emit_side(d, &sa, e, nr, regions, out, j, added, st);
    }
    free(regions);
    return s;
}

sp_status sp_aniso_emit(const sp_display *d, const sp_aniso_point *a, int two_sided,
                        const sp_emitter *e, sp_pointset *out, int j, int *added,
                        sp_aniso_stats *stats)
{
    *added = 0;
    if (two_sided)
        return emit_two_sided(d, a, e, out, j, added, stats);
    return emit_side(d, a, e, e->nregions, e->regions, out, j, added, stats);
}
