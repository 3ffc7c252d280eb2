/*
 * occlude_cloud.c -- point clouds in the occlusion pipeline.
 *
 * Each vertex of an object with `representation: points` becomes a point
 * source on the scanplane nearest to it: scanplane j = round((M - 1)/2 -
 * y / s) (the scanplane y_j closest to the vertex's y), at the vertex's x
 * and z, with emitter y = y_j.  A vertex more than half a spacing above
 * the top scanplane or below the bottom one lies on no scanplane and is
 * left out (the volume check, docs/scene.md, counts it as lost).
 * Amplitude: the occlusion options' amplitude times the object's amplitude
 * factor for the vertex (its file's intensity or colour channel,
 * pointcloud.c).  Phase: with random phase, uniform in [0, 2 pi) from a
 * hash of (seed, object, vertex index), so that a point keeps its phase
 * from frame to frame (no boiling speckle in an animation); else 0.
 *
 * The points then go through stages 2-7 with the edge points: culled the
 * same way (z range, x limits, empty contribution range) and occluded by
 * the masks of the polygon objects in their scanplane.  A points object has
 * no surface, so it gives no masks: it hides nothing, not even its own far
 * side (a cloud sampled from a closed surface shows its back through its
 * front, as the points say nothing about a surface between them).
 */
#include "occlude/occlude_cloud.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

static uint64_t splitmix(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

/* Phase of vertex v of object obj: uniform in [0, 2 pi). */
static double cloud_phase(const sp_occlude_opts *o, int obj, int v)
{
    if (!o->random_phase)
        return 0.0;
    uint64_t h = splitmix(splitmix(splitmix(o->seed) ^ (uint64_t)(uint32_t)obj) ^
                          (uint64_t)(uint32_t)v);
    return (double)(h >> 11) * (1.0 / 9007199254740992.0) * 2.0 * M_PI;
}

sp_status sp_occlude_cloud_points(sp_context *ctx, const sp_display *d, const sp_scene *sc,
                                  const sp_mesh *meshes, int n, const sp_occlude_opts *o,
                                  sp_pointset *pts, size_t *count)
{
    *count = 0;
    int M = d->scanplanes, b0, b1;
    double s = d->scanplane_spacing_mm;
    sp_occlude_band(d, o, &b0, &b1);
    for (int i = 0; i < n && i < sc->nobjects; i++) {
        const sp_object *ob = &sc->objects[i];
        if (ob->representation != SP_REPR_POINTS)
            continue;
        const sp_mesh *m = &meshes[i];
        for (int v = 0; v < m->nverts; v++) {
            sp_vec3 p = m->vert[v];
            double jf = 0.5 * (M - 1) - p.y / s;
            if (!(jf > -0.5 && jf < M - 0.5))
                continue; /* on no scanplane */
            int j = (int)lround(jf);
            j = j < 0 ? 0 : j >= M ? M - 1 : j;
            if (j < b0 || j > b1)
                continue; /* outside the band asked for */
            double a = o->amplitude * (ob->point_amp ? ob->point_amp[v] : 1.0);
            sp_emitter e = sp_emitter_make(p.x, p.z, a, cloud_phase(o, i, v));
            e.object = i;
            e.y = sp_display_scanplane_y(d, j);
            sp_status st = sp_pointset_add(pts, j, &e);
            if (st)
                return sp_fail(ctx, st, "occlusion: out of memory for the point clouds");
            (*count)++;
        }
    }
    return SP_OK;
}
