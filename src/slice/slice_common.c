/*
 * slice_common.c -- scanplane index arithmetic, mesh checks and backface
 * culling, shared by the point and mask slicers.
 *
 * Scanplane j of M lies at y_j = ((M - 1)/2 - j) s (scanplane.h), so
 * y in [a, b] <=> j in [(M-1)/2 - b/s, (M-1)/2 - a/s].
 */
#include "slice/slice_internal.h"

#include <math.h>
#include <stdlib.h>

void sp_slice_plane_range(const sp_display *d, double y_lo, double y_hi,
                          double eps, int *j0, int *j1)
{
    int m = d->scanplanes;
    double s = d->scanplane_spacing_mm, c = 0.5 * (m - 1);
    double a = c - (y_hi + eps) / s, b = c - (y_lo - eps) / s;
    *j0 = 0;
    *j1 = -1;
    if (!(b >= 0) || !(a <= m - 1))
        return;
    int lo = a < 0 ? 0 : (int)ceil(a) - 1, hi = b > m - 1 ? m - 1 : (int)floor(b) + 1;
    if (lo < 0)
        lo = 0;
    if (hi > m - 1)
        hi = m - 1;
    /* The estimate may be one off either way: settle it on y_j itself. */
    while (lo <= hi && sp_display_scanplane_y(d, lo) > y_hi + eps)
        lo++;
    while (hi >= lo && sp_display_scanplane_y(d, hi) < y_lo - eps)
        hi--;
    *j0 = lo;
    *j1 = hi;
}

void sp_occlude_band(const sp_display *d, const sp_occlude_opts *o, int *j0, int *j1)
{
    *j0 = 0;
    *j1 = d->scanplanes - 1;
    if (!o || o->scanplane_count <= 0)
        return;
    long first = o->scanplane_first, last = first + (long)o->scanplane_count - 1;
    *j0 = first > 0 ? (int)(first < d->scanplanes ? first : d->scanplanes) : 0;
    *j1 = last < d->scanplanes - 1 ? (int)last : d->scanplanes - 1;
}

int sp_slice_nearest_plane(const sp_display *d, double y)
{
    double j = 0.5 * (d->scanplanes - 1) - y / d->scanplane_spacing_mm;
    if (!(j > -0.5 - 1e-12) || !(j < d->scanplanes - 0.5 + 1e-12))
        return -1;
    long r = lround(j);
    if (r < 0)
        r = 0;
    if (r > d->scanplanes - 1)
        r = d->scanplanes - 1;
    return (int)r;
}

sp_status sp_slice_check_mesh(sp_context *ctx, const sp_mesh *m, int mesh_index)
{
    if (m->npolys < 0 || m->nverts < 0 || (m->npolys && (!m->poly_start || !m->poly_count)))
        return sp_fail(ctx, SP_ERR_INVALID, "mesh %d: bad polygon arrays", mesh_index);
    for (int p = 0; p < m->npolys; p++) {
        if (m->poly_count[p] < 3 || m->poly_start[p] < 0)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "mesh %d: polygon %d has %d vertices (needs >= 3)",
                           mesh_index, p, m->poly_count[p]);
        for (int k = 0; k < m->poly_count[p]; k++) {
            int v = m->index[m->poly_start[p] + k];
            if (v < 0 || v >= m->nverts)
                return sp_fail(ctx, SP_ERR_INVALID,
                               "mesh %d: polygon %d: vertex index %d out of range 0..%d",
                               mesh_index, p, v, m->nverts - 1);
            sp_vec3 q = m->vert[v];
            if (!isfinite(q.x) || !isfinite(q.y) || !isfinite(q.z))
                return sp_fail(ctx, SP_ERR_INVALID,
                               "mesh %d: vertex %d is not finite", mesh_index, v);
        }
    }
    return SP_OK;
}

sp_status sp_slice_backfaces(const sp_display *d, const sp_mesh *m,
                             unsigned char **culled)
{
    *culled = calloc((size_t)(m->npolys > 0 ? m->npolys : 1), 1);
    if (!*culled)
        return SP_ERR_NOMEM;
    double h[2];
    sp_display_extent(d, &h[0], &h[1]);
    for (int p = 0; p < m->npolys; p++) {
        sp_vec3 n = sp_mesh_newell(m, p); /* only its sign matters */
        double len = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
        if (!(len > 0))
            continue; /* degenerate: keep */
        /* Max over vertices q and hologram ends h of n . (h - q), with the
         * ray horizontal (h at the vertex's own height): linear in both, so
         * the extremes suffice.  Faces seen only edge-on (max <= 0 up to
         * rounding, e.g. horizontal faces) are kept: conservative. */
        double best = -HUGE_VAL;
        const int *ix = m->index + m->poly_start[p];
        for (int k = 0; k < m->poly_count[p]; k++) {
            sp_vec3 q = m->vert[ix[k]];
            for (int e = 0; e < 2; e++) {
                double v = (n.x * (h[e] - q.x) - n.z * q.z) / len;
                if (v > best)
                    best = v;
            }
        }
        (*culled)[p] = best < -1e-9;
    }
    return SP_OK;
}
