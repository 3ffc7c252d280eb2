/*
 * occlude_cloud.h -- objects with `representation: points` in the
 * occlusion pipeline (occlude_cloud.c; docs/occlude.md, "Point clouds").
 */
#ifndef SP_OCCLUDE_CLOUD_H
#define SP_OCCLUDE_CLOUD_H

#include "scanplane.h"

/* Append the emitters of the points objects of sc (world meshes
 * meshes[0..n-1], mesh i = object i) to pts (d->scanplanes lines), between
 * stage 1 and stage 2 of sp_occlude_scene; *count: how many were added.
 * Points objects have no polygons, so they give no masks. */
sp_status sp_occlude_cloud_points(sp_context *ctx, const sp_display *d, const sp_scene *sc,
                                  const sp_mesh *meshes, int n, const sp_occlude_opts *o,
                                  sp_pointset *pts, size_t *count);

#endif
