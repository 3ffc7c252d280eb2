/*
 * facet_tile.c -- tiling a segment with facets chained end to end (the
 * seed's section 6.3.1).
 *
 * In the segment's local frame (w along it from end A, h along its outward
 * normal) the chain starts at (0, 0); each facet, a length l and angle
 * theta from the distribution (sp_facet_draw), goes from the chain's end
 * (w, h) to (w + l cos(theta), h + l sin(theta)) (the unit conversion
 * `unit` applied to l), until the chain reaches w = width.  How the chain
 * meets the far end (the seed could not guarantee it would, footnote to
 * 6.3.1):
 *   1. the facet that crosses w = width is cut there (it keeps its angle,
 *      loses the part beyond), so the widths of all facets but the last are
 *      the drawn ones and the chain ends at (width, h_end);
 *   2. the height h_end the random walk has drifted to is removed by the
 *      shear h -> h - h_end w / width of every facet end: the chain ends at
 *      exactly (width, 0) (and still starts at (0, 0)); each facet's height
 *      changes by -h_end (its width) / width, i.e. every facet turns by the
 *      small angle of the drift's average slope, which shrinks like
 *      sigma_h / (eta_w sqrt(N)) for N facets.
 * A draw that yields no facet (a non-renormalised Gaussian beyond +-90 deg)
 * places nothing.  Widths are >= 0 (angles within +-90 deg), so the chain
 * only moves forward; a distribution whose facets never advance (mean width
 * 0) is refused.
 */
#include "scanplane/facet.h"
#include "facet/facet_internal.h"

#include <math.h>
#include <stdlib.h>

void sp_facet_tiling_free(sp_facet_tiling *t)
{
    if (!t)
        return;
    free(t->v);
    t->v = NULL;
    t->count = t->cap = 0;
}

static int push(sp_facet_tiling *t, double w0, double h0, double w1, double h1)
{
    if (t->count == t->cap) {
        int cap = t->cap ? 2 * t->cap : 64;
        if (cap > (1 << 28))
            return -1;
        sp_facet_tile *v = realloc(t->v, (size_t)cap * sizeof *v);
        if (!v)
            return -1;
        t->v = v;
        t->cap = cap;
    }
    t->v[t->count++] = (sp_facet_tile){w0, h0, w1, h1};
    return 0;
}

sp_status sp_facet_tile_segment(sp_context *ctx, const sp_facet_dist *f, double unit,
                                double width, sp_facet_rng *r, long max_facets,
                                sp_facet_tiling *t)
{
    t->count = 0;
    if (!(width > 0) || !isfinite(width) || !(unit > 0))
        return sp_fail(ctx, SP_ERR_INVALID, "facet tiling: width %g and unit %g must be > 0",
                       width, unit);
    double w = 0, h = 0;
    long draws = 0, max_draws = 64 * max_facets + 1024;
    while (w < width) {
        double l, a;
        if (++draws > max_draws || t->count >= max_facets)
            return sp_fail(ctx, SP_ERR_RANGE,
                           "facet tiling: a segment %g long needs more than %ld facets (or the "
                           "facets hardly advance: mean width too small)", width, max_facets);
        if (!sp_facet_draw(f, r, &l, &a))
            continue;
        double dw = unit * l * cos(a), dh = unit * l * sin(a);
        if (dw < 0)
            dw = 0; /* cos(+-pi/2) rounds to ~6e-17 either way */
        double w1 = w + dw, h1 = h + dh;
        if (w1 >= width) { /* the last facet: cut at w = width */
            double s = dw > 0 ? (width - w) / dw : 0.0;
            w1 = width;
            h1 = h + s * dh;
        }
        if (push(t, w, h, w1, h1))
            return sp_fail(ctx, SP_ERR_NOMEM, "facet tiling: out of memory");
        w = w1;
        h = h1;
    }
    /* remove the drift: the chain ends exactly at (width, 0) */
    double h_end = h;
    for (int i = 0; i < t->count; i++) {
        sp_facet_tile *q = &t->v[i];
        q->h0 -= h_end * q->w0 / width;
        q->h1 -= h_end * q->w1 / width;
    }
    t->v[0].w0 = 0;
    t->v[0].h0 = 0;
    t->v[t->count - 1].w1 = width;
    t->v[t->count - 1].h1 = 0;
    return SP_OK;
}
