/*
 * dense.h -- dense surfaces (the seed's chapter 5.1-5.2): the obstructor
 * masks of an object in each scanplane (its cross-section), chained into
 * contours -> point sources packed evenly along them, each with its 3-D
 * position, parent polygon(s), unit normal, a phase that depends only on
 * where the point is on the model, the shaded amplitude (shade.h), and, for
 * closed models, the polygon-plane limit as its initial visible regions.
 *
 * Owner: engineer "dense".  Code: src/dense/.  Documentation:
 * docs/dense.md.  sp_occlude_scene calls sp_dense_emit for every object with
 * `representation: dense`; its emitters then go through occlusion with the
 * wireframe points (occlusion: exact) or past it (occlusion: plane).
 *
 * Frame and units of scanplane.h.  Polygon ids are scene-global (object i's
 * polygon p is poly_base_i + p, as in occlude.h).
 */
#ifndef SCANPLANE_DENSE_H
#define SCANPLANE_DENSE_H

#include "../scanplane.h"
#include "occlude.h"
#include "scene.h"
#include "shade.h"
#include "aniso.h"

SP_BEGIN_DECLS

/* One dense object in one frame: what population needs to know of it. */
typedef struct sp_dense_object {
    const char *name;           /* for messages                              */
    int object;                 /* index in the scene (the phase key)        */
    int poly_base;              /* scene-global id of its polygon 0          */
    const sp_mesh *world;       /* its world-space mesh in this frame, normals
                                   computed (sp_scene_object_mesh)           */
    const sp_mesh *model;       /* its model-space mesh (same vertices and
                                   polygons): phases are keyed on model
                                   positions                                 */
    const sp_surface *surface;  /* `surface:` keys                           */
    const sp_material *material;
    const sp_shading *shading;  /* its model: and profile: (NULL: phong)     */
    int anisotropic;            /* 1: `representation: anisotropic`: the
                                   amplitude follows the eye (aniso.h,
                                   sp_aniso_emit) instead of being shaded
                                   once for the view-zone centre            */
} sp_dense_object;

/* What the scene around it gives: lights, seed, the shading eye. */
typedef struct sp_dense_env {
    sp_shade_lights lights;
    unsigned long long seed;    /* the scene's random_seed                   */
} sp_dense_env;

/* The object i of frame `frame` of sc as a dense object (world mesh given;
 * the other fields point into sc). */
sp_dense_object sp_dense_object_of(const sp_scene *sc, int i, int poly_base,
                                   const sp_mesh *world);
sp_dense_env sp_dense_env_of(const sp_scene *sc);

/* Contours of every dense object of a frame, built once from the masks:
 * the exact point count is known before any point is allocated. */
typedef struct sp_dense_plan sp_dense_plan;

/*
 * Chain each object's masks (from sp_slice_masks over the frame's meshes,
 * all objects) into contours, per scanplane, and count the points they will
 * get.  objs[0..nobj-1] are the dense objects.  *plan is allocated by the
 * call (free with sp_dense_plan_free, also after an error).  Fails with
 * SP_ERR_RANGE, naming the object with most points, when the frame would
 * hold more than SP_DENSE_MAX_POINTS dense points.
 */
sp_status sp_dense_plan_make(sp_context *ctx, const sp_display *d, const sp_dense_object *objs,
                             int nobj, const sp_maskset *masks, sp_dense_plan **plan);
void sp_dense_plan_free(sp_dense_plan *plan);
/* Points the plan will give (all objects, before culling). */
size_t sp_dense_plan_count(const sp_dense_plan *plan);
/* What sp_dense_emit made of anisotropic object k (zeros before, or for a
 * dense object). */
sp_aniso_stats sp_dense_plan_aniso(const sp_dense_plan *plan, int k);

/*
 * The emitters of object k of the plan (0 <= k < nobj), appended to line j
 * of *exact (to be occluded by every mask) or, for `occlusion: plane`, of
 * *plane (no mask occlusion).  Both point sets must have at least
 * d->scanplanes lines.  Each emitter has:
 *   x, z, y      the point (y = its scanplane's y);
 *   polygon[2]   its parent polygon, both polygons when it lies on an edge
 *                shared by two faces (within 1e-9 mm), else polygon[1] = -1;
 *   object       the object index;
 *   nx, ny, nz   the outward unit normal (flat: the polygon's; smooth: Phong);
 *   phase        0, or uniform in [0, 2 pi) from a hash of (seed, object,
 *                polygon, model-space position) (docs/dense.md);
 *   amplitude    sp_shade_amplitude of the intensity seen from the view-zone
 *                centre (0, 0, viewer_distance_mm), constant;
 *   regions      with backface_cull: the polygon-plane limit clipped to the
 *                hologram (points it leaves empty are not emitted); without:
 *                nregions = -1 (the whole line).
 * Faces turned away from both ends of the view zone give no points (with
 * backface_cull).  *emitted (may be NULL) is increased by the count.
 * Parallel over scanplanes; the output does not depend on the thread count.
 */
sp_status sp_dense_emit(sp_context *ctx, const sp_display *d, const sp_dense_plan *plan, int k,
                        const sp_dense_env *env, sp_pointset *exact, sp_pointset *plane,
                        size_t *emitted);

/*
 * Backface culling over the whole view zone (seed section 5.2.3, footnote
 * 6): (*culled)[p] = 1 when polygon p of the world mesh m faces away from
 * both lateral extremes E of the view zone (sp_shade_view_zone), i.e.
 * n . (E - q) < 0 for every vertex q, the eye at the vertex's own height
 * (E = (x_E, q.y, viewer_distance_mm): HPO rays are horizontal).  A face
 * seen edge-on or front-on from either extreme is kept.  Assumes closed
 * models.  *culled is malloc'd (npolys bytes), freed by the caller.
 */
sp_status sp_dense_backfaces(const sp_display *d, const sp_mesh *m, unsigned char **culled);

/*
 * The polygon-plane limit of a point q = (qx, qz) on a face whose normal has
 * the x-z part (nx, nz): the hologram positions h where the face is
 * front-facing, {h : nx (h - qx) + nz (0 - qz) > 0}, within [h_lo, h_hi]:
 * from one hologram edge to where the face's plane meets the hologram line
 * (the seed's initial RunExtent, section 5.2.3).  Returns 1 and the interval
 * when it is not empty, else 0.
 */
int sp_dense_plane_limit(double qx, double qz, double nx, double nz, double h_lo, double h_hi,
                         sp_extent *out);

SP_END_DECLS
#endif
