/*
 * dense_cull.c -- the two visibility shortcuts of the seed's dense surfaces
 * (section 5.2.3), both assuming closed models:
 *
 * Backface culling over the whole view zone (footnote 6).  A face is culled
 * when it faces away from the eye at both lateral extremes of the view
 * zone, E = (x_E, y, D), x_E = D tan(asin(s)) for the two ends s of the
 * display's Nyquist band, D = viewer_distance_mm.  HPO: a scanplane is seen
 * along horizontal rays, so the eye is taken at each vertex's own height
 * and the test is  n_x (x_E - q_x) + n_z (D - q_z) < 0  for every vertex q
 * (linear in q, so the vertices decide for the whole face) and both E.
 * Only a strictly negative value culls: a face seen edge-on, or front-on,
 * from either extreme is kept.
 *
 * The polygon-plane limit.  A point q on a face radiates only toward the
 * hologram positions h from which the face is front-facing,
 *     n_x (h - q_x) + n_z (0 - q_z) > 0,
 * a half-line that runs from one hologram edge to where the face's plane
 * meets the line z = 0 (the seed's initial RunExtent).  For a closed model
 * the rest is hidden by the object itself; the limit gives that for free
 * (`occlusion: plane`) and keeps points on an edge from leaking round it.
 */
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>

sp_status sp_dense_backfaces(const sp_display *d, const sp_mesh *m, unsigned char **culled)
{
    *culled = calloc((size_t)(m->npolys > 0 ? m->npolys : 1), 1);
    if (!*culled)
        return SP_ERR_NOMEM;
    double xe[2], dist = d->viewer_distance_mm;
    sp_shade_view_zone(d, &xe[0], &xe[1]);
    for (int p = 0; p < m->npolys; p++) {
        sp_vec3 n = sp_mesh_newell(m, p);
        double len = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
        if (!(len > 0))
            continue; /* degenerate: keep */
        double best = -HUGE_VAL, scale = 0;
        const int *ix = m->index + m->poly_start[p];
        for (int k = 0; k < m->poly_count[p]; k++) {
            sp_vec3 q = m->vert[ix[k]];
            for (int e = 0; e < 2; e++) {
                double v = (n.x * (xe[e] - q.x) + n.z * (dist - q.z)) / len;
                best = v > best ? v : best;
                scale = fmax(scale, fabs(xe[e] - q.x) + fabs(dist - q.z));
            }
        }
        /* "edge-on" up to rounding of the distances involved */
        (*culled)[p] = best < -1e-12 * scale;
    }
    return SP_OK;
}

int sp_dense_plane_limit(double qx, double qz, double nx, double nz, double h_lo, double h_hi,
                         sp_extent *out)
{
    /* nx (h - qx) - nz qz > 0 */
    double lo = h_lo, hi = h_hi;
    if (nx == 0) {
        if (!(-nz * qz > 0))
            return 0; /* the face's plane is parallel to the line, facing away */
    } else {
        double cut = qx + nz * qz / nx; /* where the plane meets z = 0 */
        if (nx > 0)
            lo = cut > lo ? cut : lo;
        else
            hi = cut < hi ? cut : hi;
    }
    if (!(hi > lo))
        return 0;
    out->start = lo;
    out->end = hi;
    return 1;
}
