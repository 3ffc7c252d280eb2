/*
 * scene_internal.h -- private helpers of the scene stage: a growable mesh
 * builder used by the shape generators and the file loader.
 */
#ifndef SP_SCENE_INTERNAL_H
#define SP_SCENE_INTERNAL_H

#include "scanplane.h"

typedef struct sp_mesh_builder {
    sp_mesh m;            /* vert, poly_start, poly_count, index grow here */
    int vcap, pcap, icap;
} sp_mesh_builder;

void sp_mb_init(sp_mesh_builder *b);
void sp_mb_free(sp_mesh_builder *b);
/* Append a vertex; its index is the previous nverts. */
sp_status sp_mb_vertex(sp_context *ctx, sp_mesh_builder *b, double x,
                       double y, double z);
/* Append a polygon of n vertex indices (not checked here). */
sp_status sp_mb_polygon(sp_context *ctx, sp_mesh_builder *b, const int *idx,
                        int n);
/* Move the mesh out (normals allocated and computed); b is emptied. */
sp_status sp_mb_finish(sp_context *ctx, sp_mesh_builder *b, sp_mesh *out);

/* sp_mesh_from_arrays that also says which face was bad (-1: none or a
 * vertex problem). */
sp_status sp_mesh_from_arrays_at(sp_context *ctx, const double *xyz, int nverts,
                                 const int *counts, int npolys, const int *index,
                                 sp_mesh *out, int *bad_face);

/* Diagonal of the mesh's bounding box (mm), 0 for an empty mesh. */
double sp_mesh_diagonal(const sp_mesh *m);

/* Mark I display, one frame, default view, ambient level 1 and one
 * directional light; *sc zeroed first. */
sp_status sp_scene_init_defaults(sp_context *ctx, sp_scene *sc);

#endif
