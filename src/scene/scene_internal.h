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

/* --- scene_surface.c ------------------------------------------------ */
struct fy_node;

/* The `surface:` mapping of an object into *sf (which holds the defaults);
 * errors located in `path`, unknown keys with a suggestion. */
sp_status sp_surface_parse(sp_context *ctx, const char *path, struct fy_node *map,
                           sp_surface *sf);

/* The point cap (SP_DENSE_MAX_POINTS) over the frames of sc, with the error
 * located at where[i] for object i (where may be NULL). */
sp_status sp_scene_check_dense_cap(sp_context *ctx, const sp_scene *sc,
                                   struct fy_node *const *where);

#endif
