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
#include "facet.h"

SP_BEGIN_DECLS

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
    double color[3];                   /* preview tint, linear RGB in
                                          [0, 1]; not used by holograms */
} sp_material;

/* Most entries of a `table` model's angular profile (docs/anisotropic.md). */
#define SP_PROFILE_MAX 1024

/*
 * Which shading model a material uses: the `model:` and `profile:` keys of
 * its mapping (shade.h: sp_shade_model_for; docs/anisotropic.md).  Kept
 * beside sp_material (whose coefficients every model uses) so that the
 * coefficients stay a small value type.
 */
typedef struct sp_shading {
    char model[24];                    /* by name: "phong" (eq. 2.1; "" is
                                          phong too, the default),
                                          "blinn_phong", "table"          */
    int nprofile;                      /* table: entries of profile (>= 2) */
    double profile[SP_PROFILE_MAX][2]; /* table: (angle between the viewing
                                          and the mirror direction, deg,
                                          strictly increasing in [0, 180];
                                          relative specular factor >= 0),
                                          interpolated linearly           */
} sp_shading;

/* Defaults: ambient 0.2, diffuse 0.7, specular 0.3, shininess 20, white. */
void sp_material_default(sp_material *m);

typedef enum sp_representation {
    SP_REPR_WIREFRAME = 0, /* points from polygon edges (OccFilt)      */
    SP_REPR_DENSE,         /* shaded points packed along face segments
                              (docs/dense.md)                          */
    SP_REPR_ANISOTROPIC,   /* dense points whose amplitude depends on
                              the hologram position they are seen
                              through: moving highlights (aniso.h,
                              docs/anisotropic.md)                     */
    SP_REPR_MICROFACET,    /* faces tiled with random facets, lit by
                              the lights (docs/facet.md)               */
    SP_REPR_POINTS         /* each vertex of the model a point source
                              (point clouds; docs/scene.md)            */
} sp_representation;

/*
 * How a dense (or anisotropic) object becomes points: the keys of its
 * `surface:` mapping (docs/dense.md).  Ignored for wireframe objects.
 */
typedef struct sp_surface {
    double density_per_mm; /* points per mm along the cross-section contour
                              (default 10; the seed's 5 with a vertical
                              diffuser)                                    */
    int random_phase;      /* 1 (default): phase from a hash of the point's
                              identity; 0: every phase 0 (`phase: zero`)    */
    double jitter_mm;      /* random offset along the contour, uniform in
                              [-jitter/2, +jitter/2] (default 0; at most the
                              spacing 1/density)                          */
    int smooth_normals;    /* 1 (default): Phong-interpolated vertex
                              normals; 0: polygon normals (`normals: flat`) */
    double gamma;          /* amplitude = I^(gamma/2) x normalisation
                              (default 1)                                  */
    int backface_cull;     /* 1 (default): the model is closed: faces turned
                              away from the whole view zone give no points
                              and each point radiates only where its face is
                              front-facing (the polygon-plane limit)        */
    int occlusion_plane;   /* 0 (default, `occlusion: exact`): occluded by
                              every mask; 1 (`plane`): culling and the
                              plane limit only                             */
} sp_surface;

/* The defaults above. */
void sp_surface_default(sp_surface *s);

/* Limits of dense objects (docs/dense.md): at most SP_DENSE_MAX_POINTS dense
 * points in one frame (about 1.8 GB of emitters), and densities up to
 * SP_DENSE_MAX_DENSITY points per mm (ten per Mark I sample). */
#define SP_DENSE_MAX_POINTS 10000000
#define SP_DENSE_MAX_DENSITY 10000.0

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
    double v[3];   /* scale factors, or translation (mm), or for rotate
                      the centre of rotation (mm, `about:`, default 0)   */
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
    sp_shading shading;     /* the material's `model:` (and `profile:`)  */
    sp_representation representation;
    sp_surface surface;     /* `surface:` keys (dense objects)           */
    /* What the scene file said about the model (docs/scene.md, "Models
     * that fit"); `up:` and `fit:` are already applied to `model`.        */
    char source[256];       /* the model as written: a file path as given,
                               or "shape NAME"                            */
    char up[4];             /* the model's up axis as given ("y" default) */
    double fit_scale;       /* the uniform scale `fit:` applied (1: none) */
    double *point_amp;      /* SP_REPR_POINTS: amplitude factor per vertex
                               of `model`, in [0, 1], from the file's
                               intensity or colour channel; NULL: 1 for
                               every point.  Owned (sp_scene_free).       */
    sp_facet_dist facets;   /* SP_REPR_MICROFACET: the facet distribution
                               of `facets:` (lengths in um; defaults when
                               the key is absent; docs/facet.md)          */
} sp_object;

/* Options of the preview render (scene key `view:`; see preview.h). */
typedef struct sp_scene_view {
    int width, height;      /* pixels (default 800 x 600)                  */
    int smooth;             /* 0 flat (polygon normal), 1 smooth (vertex
                               normals interpolated per pixel)             */
    int wireframe;          /* nonzero: overlay the polygon edges          */
    int volume;             /* nonzero: draw the hologram's usable volume  */
    double volume_depth_mm; /* depth of that volume box behind z = 0       */
    double zoom;            /* 1: the hologram fills ~80% of the image     */
} sp_scene_view;

/* Defaults: 800 x 600, smooth, no wireframe, volume drawn 60 mm deep,
 * zoom 1. */
void sp_scene_view_default(sp_scene_view *v);

typedef struct sp_scene {
    char path[1024];        /* the file it came from, "" if built in       */
    sp_display display;
    int nobjects;
    sp_object *objects;
    double ambient;         /* ambient light level                         */
    int nlights;
    sp_light *lights;
    int frames;             /* animation frame count, >= 1                 */
    sp_scene_view view;     /* preview options from `view:`                */
    unsigned long long random_seed; /* `random_seed:` (default 1): seeds the
                               random phases and jitter of dense points     */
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

/* The number of dense (or anisotropic) points object `obj` gives at `frame` on display d,
 * estimated without slicing: density x the total length of its faces'
 * cross-sections with the scanplanes (exact for convex faces; the count
 * differs by the rounding of each contour's count to an integer).  0 for
 * objects that are not dense; HUGE_VAL when out of memory.  The loader
 * refuses a scene whose frames would exceed SP_DENSE_MAX_POINTS by it. */
double sp_scene_dense_estimate(const sp_scene *sc, const sp_display *d, int obj, int frame);

/* The model-to-world transform of object `obj` at `frame`:
 * A^frame * P, with P the placement steps and A the animation steps, each
 * list composed in the order written (first step acts first). */
void sp_scene_object_xform(const sp_scene *sc, int obj, int frame,
                           sp_xform *out);

/* ------------------------------------------------------------------ */
/* The imaged volume (src/scene/volume.c; docs/scene.md, "The imaged   */
/* volume")                                                            */
/* ------------------------------------------------------------------ */

/*
 * The part of space a display images.  A point P = (x, y, z) is inside when
 *   1. it lies behind the hologram within the stated depth range:
 *      z_min <= z < z_max (z_max <= 0; the occlusion options' --z-min,
 *      --z-max; default all of z < 0);
 *   2. it lies on a scanplane: within half a spacing of one, i.e.
 *      -M s / 2 < y < M s / 2 (M scanplanes, spacing s): the points of an
 *      object go to the scanplane nearest to them;
 *   3. it is within the stated x range x_min <= x <= x_max (--x-min,
 *      --x-max; default unlimited);
 *   4. it is seen from the view zone through the hologram window: some
 *      hologram position h in the window [-W/2, W/2] both lies in P's
 *      Nyquist interval (the point can send light through h at a
 *      frequency the display shows) and sends that ray on to an eye in the
 *      view zone [e_lo, e_hi] at the viewer distance D: the ray from P
 *      through h reaches z = D at x = h + (h - x) D / |z|, so these h form
 *      [(e_lo |z| + x D) / (|z| + D), (e_hi |z| + x D) / (|z| + D)].  The
 *      view zone is where the display's Nyquist band, seen from the
 *      hologram centre, reaches at D (as sp_view_zone with a pupil of 0;
 *      directions within 82 degrees of the axis).
 * A point outside is placed by the first condition it fails, in the order
 * of the enum below.
 */
typedef enum sp_volume_where {
    SP_VOL_INSIDE = 0,
    SP_VOL_FRONT,    /* z >= z_max: in front of the hologram (or of the range) */
    SP_VOL_DEEP,     /* z < z_min: behind the stated depth range              */
    SP_VOL_ABOVE,    /* above every scanplane                                 */
    SP_VOL_BELOW,    /* below every scanplane                                 */
    SP_VOL_LEFT,     /* left of the window seen from the view zone (or x_min) */
    SP_VOL_RIGHT,    /* right of it (or x_max)                                */
    SP_VOL_NWHERE
} sp_volume_where;

typedef struct sp_volume {
    double window_lo, window_hi; /* hologram extent on z = 0, mm              */
    double y_lo, y_hi;           /* scanplane stack: -M s / 2, +M s / 2        */
    double z_min, z_max;         /* depth range, z_max <= 0                    */
    double x_min, x_max;         /* stated x range                             */
    double eye_lo, eye_hi;       /* view zone: eye x at the viewer distance    */
    double eye_z;                /* the viewer distance D                      */
} sp_volume;

/* The imaged volume of display d with the stated depth and x ranges (use
 * -HUGE_VAL, 0, -HUGE_VAL, HUGE_VAL for none).  z_max > 0 is taken as 0. */
void sp_volume_make(const sp_display *d, double z_min, double z_max, double x_min,
                    double x_max, sp_volume *v);
/* Where p is.  When h_lo/h_hi are not NULL and p is inside, they receive
 * the hologram positions through which the view zone sees it. */
sp_volume_where sp_volume_locate(const sp_display *d, const sp_volume *v, sp_vec3 p,
                                 double *h_lo, double *h_hi);
/* "inside", "in front of the hologram", "behind the depth range", "above
 * every scanplane", "below every scanplane", "beside the window, to its
 * left", "beside the window, to its right". */
const char *sp_volume_where_text(sp_volume_where w);

/* What `scanplane info` reports for one object at one frame. */
typedef struct sp_object_report {
    int nverts, npolys;
    int polys_by_size[3];  /* triangles, quads, larger polygons             */
    sp_vec3 lo, hi;        /* bounding box after placement (world, mm)      */
    int plane_first, plane_last; /* scanplane rows it spans (row 0 = top):
                              those whose cell y_j +- s/2 meets [lo.y,
                              hi.y]; -1 -1 for none                         */
    size_t points;         /* the points judged against the volume: a points
                              object's vertices; for polygons its vertices
                              and points along its edges at most one
                              scanplane spacing apart (capped at 2e6 a
                              model by widening the step), the points a
                              wireframe hologram is made of               */
    size_t where[SP_VOL_NWHERE]; /* how many of them are where: [0] inside */
} sp_object_report;

/* Reports of every object of sc at `frame` against v (out[sc->nobjects],
 * caller-allocated). */
sp_status sp_scene_report(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                          int frame, const sp_volume *v, sp_object_report *out);

/* ------------------------------------------------------------------ */
/* Transforms                                                          */
/* ------------------------------------------------------------------ */

void sp_xform_identity(sp_xform *t);
/* out = a * b (b acts first).  out may alias a or b. */
void sp_xform_mul(const sp_xform *a, const sp_xform *b, sp_xform *out);
/* The matrix of one step (rotation about v for SP_XS_ROTATE). */
void sp_xform_step(const sp_xstep *s, sp_xform *out);
/* Steps composed in order: steps[0] acts first. */
void sp_xform_steps(const sp_xstep *steps, int n, sp_xform *out);
sp_vec3 sp_xform_point(const sp_xform *t, sp_vec3 p);
/* Determinant of the linear 3x3 part (< 0: the transform mirrors). */
double sp_xform_det3(const sp_xform *t);

/* ------------------------------------------------------------------ */
/* Meshes: building, normals, files, built-in shapes                   */
/* All builders initialise *out (free with sp_mesh_free) and compute   */
/* normals.  Shapes are centred on the origin, axis of symmetry y.     */
/* ------------------------------------------------------------------ */

/* Axis-aligned bounding box of the vertices (lo = +inf, hi = -inf when
 * there are none). */
void sp_mesh_bounds(const sp_mesh *m, sp_vec3 *lo, sp_vec3 *hi);

/*
 * Model conventions (src/scene/fit.c).  sp_mesh_up: rotate a model whose
 * up axis is `up` ("y", "-y", "z", "-z", "x", "-x") so that it points
 * along +y, keeping a z-up model's front (-y) toward the viewer (+z):
 *   z: (x, y, z) -> (x, z, -y)    -z: (x, y, z) -> (x, -z, y)
 *   x: (x, y, z) -> (-y, x, z)    -x: (x, y, z) -> (y, -x, z)
 *  -y: (x, y, z) -> (-x, -y, z)    y: unchanged
 * Returns SP_ERR_INVALID for another string.
 * sp_mesh_fit: scale uniformly about the bounding-box centre so that the
 * largest extent becomes size_mm (size_mm <= 0: no scaling), then move
 * that centre to `center`; *scale (may be NULL) receives the factor.
 * SP_ERR_INVALID when scaling a model whose largest extent is 0.  Both
 * recompute the normals.
 */
sp_status sp_mesh_up(sp_context *ctx, sp_mesh *m, const char *up);
sp_status sp_mesh_fit(sp_context *ctx, sp_mesh *m, double size_mm, sp_vec3 center,
                      double *scale);

/* Polygon and vertex normals from the geometry (Newell; area-weighted). */
void sp_mesh_compute_normals(sp_mesh *m);
/* Newell vector of polygon p: the plane normal times twice the area
 * (outward for counter-clockwise vertices seen from outside), mm^2. */
sp_vec3 sp_mesh_newell(const sp_mesh *m, int p);
/* Polygon area (half the length of the Newell vector), mm^2. */
double sp_mesh_polygon_area(const sp_mesh *m, int p);
/* Deep copy; *out allocated by the call. */
sp_status sp_mesh_copy(sp_context *ctx, const sp_mesh *m, sp_mesh *out);
/* From flat arrays: nverts xyz triples; npolys polygons of counts[p]
 * indices each, taken in order from `index`.  Checks indices, finite
 * coordinates, no vertex repeated in succession (a zero-length edge) and
 * non-zero area (reporting polygon/vertex numbers). */
sp_status sp_mesh_from_arrays(sp_context *ctx, const double *xyz, int nverts,
                              const int *counts, int npolys, const int *index,
                              sp_mesh *out);
/*
 * Merge coplanar neighbouring polygons that share an edge (opposite
 * directions, so equal orientation) when the union is convex: the shared
 * edge disappears.  `tol_mm`: largest distance of a vertex from the other
 * polygon's plane; normals must agree within ~0.06 degrees.  Normals are
 * recomputed.
 */
sp_status sp_mesh_merge_coplanar(sp_context *ctx, sp_mesh *m, double tol_mm);

/*
 * Weld vertices closer than tol_mm (Euclidean) into one, in place: each
 * vertex joins the first earlier vertex kept within tol_mm, faces are
 * re-indexed, corners that became equal to their neighbour are removed and
 * faces left with fewer than 3 corners or a repeated corner are dropped.
 * Normals are recomputed when the mesh has them.  *welded (vertices
 * removed) and *dropped (faces removed) may be NULL.  tol_mm <= 0: nothing.
 */
sp_status sp_mesh_weld(sp_context *ctx, sp_mesh *m, double tol_mm, int *welded,
                       int *dropped);

/* Tolerance of the weld applied to model files: this fraction of the
 * model's bounding-box diagonal (docs/scene.md). */
#define SP_WELD_RELATIVE 1e-5

/* A model file through Assimp (OBJ, PLY, STL, OFF, 3DS, Collada, glTF...),
 * polygons kept; all meshes of the file joined, node transforms applied,
 * vertices welded by position (SP_WELD_RELATIVE).  If every face of the
 * file is a triangle, coplanar neighbours are merged.
 * Faces with fewer than 3 vertices (points, lines) and zero-area faces are
 * dropped with a warning. */
sp_status sp_mesh_load_file(sp_context *ctx, const char *path, sp_mesh *out);

sp_status sp_mesh_box(sp_context *ctx, double sx, double sy, double sz,
                      sp_mesh *out);
/* A single square-cornered plate w x h in the plane z = 0, facing +z. */
sp_status sp_mesh_plate(sp_context *ctx, double w, double h, sp_mesh *out);
/* UV sphere: `segments` around y (>= 3), `rings` from pole to pole (>= 2);
 * quads, with triangle fans at the poles. */
sp_status sp_mesh_sphere(sp_context *ctx, double radius, int segments,
                         int rings, sp_mesh *out);
/* Cylinder along y, height h centred on 0, with n-gon caps when caps. */
sp_status sp_mesh_cylinder(sp_context *ctx, double radius, double height,
                           int segments, int caps, sp_mesh *out);
/* Torus about y: ring radius `major`, tube radius `minor`; `segments`
 * around the ring, `sides` around the tube. */
sp_status sp_mesh_torus(sp_context *ctx, double major, double minor,
                        int segments, int sides, sp_mesh *out);
/*
 * Surface of revolution about y of the profile (r[i], y[i]), i < n, with
 * `segments` steps around.  The outside is on the right of the profile
 * walked in order in the (r, y) half plane (walking up at r > 0 faces +r).
 * Points with r == 0 lie on the axis (one shared vertex: triangles).
 */
sp_status sp_mesh_revolve(sp_context *ctx, const double *r, const double *y,
                          int n, int segments, sp_mesh *out);

SP_END_DECLS
#endif
