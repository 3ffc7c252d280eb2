/*
 * occlude_facet.h -- microfacet objects in the occlusion stage
 * (occlude_facet.c; docs/facet.md).  Internal.
 */
#ifndef SP_OCCLUDE_FACET_H
#define SP_OCCLUDE_FACET_H

#include "scanplane.h"

/*
 * The facets of every microfacet object's masks (sc->objects[mask.object]),
 * tiled with the object's distribution and lit by the scene's lights,
 * appended to line j of *out for the masks of scanplane j.  meshes are the
 * frame's world-space meshes (object i = mesh i).  *count: facets added.
 */
sp_status sp_microfacet_emit(sp_context *ctx, const sp_display *d, const sp_scene *sc,
                             const sp_mesh *meshes, int nmeshes, const sp_maskset *masks,
                             sp_pointset *out, size_t *count);

/* Cut every facet's visible regions to the hologram in front of it (its
 * 3-D normal's x-z part); facets left without a region are removed. */
sp_status sp_microfacet_front(sp_context *ctx, const sp_display *d, sp_pointset *ps);

#endif
