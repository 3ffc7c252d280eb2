/*
 * scene.h -- scene description: scene file (YAML/JSON) -> objects with
 * world-space polygon meshes for a given animation frame, materials, lights.
 *
 * Units: millimetres; the frame of scanplane.h (x right, y up, z toward the
 * viewer, hologram in z = 0, scene behind it at z < 0).
 * Polygons keep the model's own faces (a cube has 6 quads); vertex order is
 * counter-clockwise seen from outside, so the polygon normal
 * (right-hand rule) points outward.
 */
#ifndef SCANPLANE_SCENE_H
#define SCANPLANE_SCENE_H

#include "../scanplane.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sp_vec3 {
    double x, y, z;
} sp_vec3;

/*
 * A polygon mesh.  Polygon p has poly_count[p] vertices whose indices are
 * index[poly_start[p] .. poly_start[p] + poly_count[p] - 1] into vert.
 * pnormal[p]: unit polygon normal from its plane (Newell's method).
 * vnormal[v]: unit area-weighted average of the normals of the polygons
 * meeting at v.  All arrays owned by the mesh.
 */
typedef struct sp_mesh {
    int nverts;
    sp_vec3 *vert;
    sp_vec3 *vnormal;
    int npolys;
    int *poly_start;
    int *poly_count;
    int *index;
    sp_vec3 *pnormal;
} sp_mesh;

void sp_mesh_free(sp_mesh *m);

typedef struct sp_material {
    double ambient, diffuse, specular; /* coefficients (seed eq. 2.1)  */
    double shininess;                  /* specular exponent             */
} sp_material;

typedef enum sp_representation {
    SP_REPR_WIREFRAME = 0, /* points from polygon edges (OccFilt)     */
    SP_REPR_DENSE,         /* later: dense points along face segments */
    SP_REPR_ANISOTROPIC,   /* later                                   */
    SP_REPR_MICROFACET     /* later                                   */
} sp_representation;

typedef enum sp_light_kind {
    SP_LIGHT_POINT = 0,
    SP_LIGHT_DIRECTIONAL
} sp_light_kind;

typedef struct sp_light {
    sp_light_kind kind;
    sp_vec3 v;        /* position (point) or direction toward the light */
    double intensity;
} sp_light;

/* A 4x4 affine transform acting on column vectors: p' = m * p. */
typedef struct sp_xform {
    double m[4][4];
} sp_xform;

/* One step of a transform list, applied in the order written. */
typedef enum sp_xstep_kind { SP_XS_SCALE, SP_XS_ROTATE, SP_XS_TRANSLATE } sp_xstep_kind;
typedef struct sp_xstep {
    sp_xstep_kind kind;
    double v[3];   /* scale factors, or translation (mm)                 */
    char axis;     /* 'x' | 'y' | 'z' for rotate                         */
    double deg;    /* rotate angle, degrees (right-hand rule about axis) */
} sp_xstep;

typedef struct sp_object {
    char name[64];
    sp_mesh model;          /* model space, as loaded or built           */
    int nsteps;
    sp_xstep *steps;        /* placement, applied in order               */
    int nanim;
    sp_xstep *anim;         /* per-frame increments, applied after the
                               placement, frame times each               */
    sp_material material;
    sp_representation representation;
} sp_object;

typedef struct sp_scene {
    char path[1024];        /* the file it came from, "" if built in       */
    sp_display display;
    int nobjects;
    sp_object *objects;
    double ambient;         /* ambient light level                         */
    int nlights;
    sp_light *lights;
    int frames;             /* animation frame count, >= 1                 */
} sp_scene;

/* Parse a scene file (YAML or JSON).  *sc is initialised by the call; free
 * with sp_scene_free.  Errors carry file:line:column and the reason. */
sp_status sp_scene_load(sp_context *ctx, const char *path, sp_scene *sc);

/* The built-in default: the seed's tumbling cubes (animated). */
sp_status sp_scene_default(sp_context *ctx, sp_scene *sc);

void sp_scene_free(sp_scene *sc);

/* World-space mesh of object `obj` at animation frame `frame` (0-based):
 * placement then frame x animation increments; normals recomputed.
 * *out is allocated by the call; free with sp_mesh_free. */
sp_status sp_scene_object_mesh(sp_context *ctx, const sp_scene *sc, int obj,
                               int frame, sp_mesh *out);

#ifdef __cplusplus
}
#endif
#endif
