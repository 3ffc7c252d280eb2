/*
 * occlude_cloud.h -- objects with `representation: points` in the
 * occlusion pipeline (occlude_cloud.c; docs/occlude.md, "Point clouds").
 */
#ifndef SP_OCCLUDE_CLOUD_H
#define SP_OCCLUDE_CLOUD_H

#include "scanplane.h"

/*
 * Stages 1-7 on one frame of a scene whose world meshes are meshes[0..n-1]
 * (mesh i = object i): the edges of the polygon objects give points and
 * their faces masks, as in sp_occlude_meshes, and every vertex of each
 * points object is one more emitter on its nearest scanplane, culled and
 * occluded like the edge points.  Points objects have no polygons, so they
 * occlude nothing.  With no points object this is sp_occlude_meshes.
 */
sp_status sp_occlude_meshes_clouds(sp_context *ctx, const sp_display *d, const sp_scene *sc,
                                   const sp_mesh *meshes, int n, const sp_occlude_opts *o,
                                   sp_pointset *out, sp_occlude_stats *stats);

/* Append the emitters of the points objects to pts (d->scanplanes lines);
 * *count: how many were added.  Exposed for tests. */
sp_status sp_occlude_cloud_points(sp_context *ctx, const sp_display *d, const sp_scene *sc,
                                  const sp_mesh *meshes, int n, const sp_occlude_opts *o,
                                  sp_pointset *pts, size_t *count);

#endif
