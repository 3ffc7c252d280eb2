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

/*
 * A point cloud (pointcloud.c): the points of a PLY, XYZ or OBJ file (our
 * own readers) or of any other model file (the guarded Assimp import) as
 * a mesh of vertices without polygons, and *amp (malloc'd, nverts values
 * in [0, 1], or NULL when the file has no intensity or colour channel)
 * the amplitude factor of each point.  docs/scene.md, "Point clouds".
 */
sp_status sp_pointcloud_load(sp_context *ctx, const char *path, sp_mesh *out, double **amp);

/* What a PLY, OBJ or XYZ file holds (points, faces), for messages about
 * files without polygons.  Returns 0 when it cannot tell. */
int sp_pointcloud_probe(const char *path, int *points, int *faces);

/* The error for a model file that brings no polygons (status s, message in
 * ctx->error; `primitives`: point and line primitives it had): a clear
 * message for point clouds and meshless or orphan-mesh files, pointing to
 * `representation: points'; other errors are returned unchanged. */
sp_status sp_meshless_explain(sp_context *ctx, const char *path, sp_status s, int primitives);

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
