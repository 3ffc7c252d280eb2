/*
 * occlude_scene.c -- OccFilt on one frame of a scene: world-space meshes of
 * every object (sp_scene_object_mesh) -> sp_occlude_meshes.  Kept apart
 * from occlude.c so that code using only the mesh-level stages does not
 * need the scene library.
 */
#include "scanplane.h"
#include "occlude/occlude_facet.h"

#include <stdlib.h>
#include <string.h>

sp_status sp_occlude_scene(sp_context *ctx, const sp_scene *sc,
                           const sp_display *d, int frame,
                           const sp_occlude_opts *o, sp_pointset *out,
                           sp_occlude_stats *stats)
{
    memset(out, 0, sizeof *out);
    if (!d)
        d = &sc->display;
    if (frame < 0 || frame >= (sc->frames > 0 ? sc->frames : 1))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: frame %d out of range 0..%d",
                       sc->path[0] ? sc->path : "scene", frame, sc->frames - 1);
    int n = sc->nobjects;
    sp_mesh *m = calloc((size_t)(n > 0 ? n : 1), sizeof *m);
    if (!m)
        return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    sp_status st = SP_OK;
    for (int i = 0; i < n && !st; i++) {
        st = sp_scene_object_mesh(ctx, sc, i, frame, &m[i]);
        /* README: objects reaching z >= 0 get a warning; their points
         * there are culled (stage 2) */
        for (int v = 0; !st && v < m[i].nverts; v++)
            if (m[i].vert[v].z >= 0) {
                sp_warn(ctx, "object '%s' reaches z >= 0 (in front of the hologram) in "
                             "frame %d: its points there are culled",
                        sc->objects[i].name, frame);
                break;
            }
    }
    if (!st && sp_scene_has_microfacets(sc)) /* facets: occlude_facet.c */
        st = sp_occlude_meshes_microfacet(ctx, d, sc, m, n, o, out, stats);
    else if (!st)
        st = sp_occlude_meshes(ctx, d, m, n, o, out, stats);
    for (int i = 0; i < n; i++)
        sp_mesh_free(&m[i]);
    free(m);
    return st;
}
