/*
 * scene.c -- scenes in memory: the built-in tumbling cubes, freeing, and
 * world-space meshes per animation frame.
 *
 * World mesh of an object at frame f: M = A^f P applied to the model,
 * P the placement steps and A the per-frame animation steps (each list
 * composed "first step acts first").  A transform that mirrors (negative
 * determinant) reverses every polygon's vertex order so that the normal
 * (right-hand rule) still points outward.
 */
#include "scene/scene_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sp_scene_free(sp_scene *sc)
{
    if (!sc)
        return;
    for (int i = 0; sc->objects && i < sc->nobjects; i++) {
        sp_mesh_free(&sc->objects[i].model);
        free(sc->objects[i].steps);
        free(sc->objects[i].anim);
        free(sc->objects[i].point_amp);
    }
    free(sc->objects);
    free(sc->lights);
    memset(sc, 0, sizeof *sc);
}

void sp_scene_object_xform(const sp_scene *sc, int obj, int frame, sp_xform *out)
{
    const sp_object *o = &sc->objects[obj];
    sp_xform a;
    sp_xform_steps(o->steps, o->nsteps, out);
    sp_xform_steps(o->anim, o->nanim, &a);
    for (int f = 0; f < frame; f++)
        sp_xform_mul(&a, out, out);
}

sp_status sp_scene_object_mesh(sp_context *ctx, const sp_scene *sc, int obj,
                               int frame, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    if (obj < 0 || obj >= sc->nobjects)
        return sp_fail(ctx, SP_ERR_INVALID, "object %d does not exist (the scene has %d)",
                       obj, sc->nobjects);
    if (frame < 0 || frame >= sc->frames)
        return sp_fail(ctx, SP_ERR_RANGE, "frame %d is outside [0, %d)", frame, sc->frames);
    sp_status s = sp_mesh_copy(ctx, &sc->objects[obj].model, out);
    if (s)
        return s;
    sp_xform t;
    sp_scene_object_xform(sc, obj, frame, &t);
    for (int v = 0; v < out->nverts; v++) {
        sp_vec3 p = sp_xform_point(&t, out->vert[v]);
        if (!isfinite(p.x) || !isfinite(p.y) || !isfinite(p.z)) {
            sp_mesh_free(out);
            return sp_fail(ctx, SP_ERR_RANGE,
                           "%s: object '%s' frame %d: vertex %d leaves the finite range",
                           sc->path[0] ? sc->path : "scene", sc->objects[obj].name, frame, v);
        }
        out->vert[v] = p;
    }
    if (sp_xform_det3(&t) < 0)
        for (int p = 0; p < out->npolys; p++) {
            int *ix = out->index + out->poly_start[p], n = out->poly_count[p];
            for (int i = 0, j = n - 1; i < j; i++, j--) {
                int tmp = ix[i];
                ix[i] = ix[j];
                ix[j] = tmp;
            }
        }
    sp_mesh_compute_normals(out);
    return SP_OK;
}

/*
 * The seed's "Tumbling Cubes" (section 4.3): three 8 mm cubes in mutual
 * occultation, turning together 5 degrees a frame about a vertical axis
 * through their common centre (0, 0, -36 mm), 12 frames.  The group stays
 * inside the Mark I image (32.8 x 25.6 mm) at 21..51 mm behind the
 * hologram in every frame.  examples/tumbling_cubes.yaml is the same scene.
 */
sp_status sp_scene_default(sp_context *ctx, sp_scene *sc)
{
    static const double pos[3][3] = {{-5.0, -2.5, -30.0}, {0.5, 2.0, -37.0}, {6.0, -1.0, -43.0}};
    static const double tilt[3][2] = {{25.0, 30.0}, {-20.0, 50.0}, {35.0, -15.0}};
    static const double grey[3][3] = {{1.0, 0.55, 0.45}, {0.5, 0.9, 0.5}, {0.5, 0.65, 1.0}};
    sp_status s = sp_scene_init_defaults(ctx, sc);
    if (s)
        return s;
    sc->frames = 12;
    sc->view.smooth = 0; /* flat faces with their edges, as in the example */
    sc->view.wireframe = 1;
    sc->objects = calloc(3, sizeof *sc->objects);
    if (!sc->objects) {
        sp_scene_free(sc);
        return sp_fail(ctx, SP_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < 3 && !s; i++) {
        sp_object *o = &sc->objects[i];
        sc->nobjects = i + 1;
        snprintf(o->name, sizeof o->name, "cube%d", i + 1);
        sp_material_default(&o->material);
        memcpy(o->material.color, grey[i], sizeof grey[i]);
        o->representation = SP_REPR_WIREFRAME;
        sp_surface_default(&o->surface);
        o->surface.smooth_normals = 0; /* a cube's faces are flat */
        snprintf(o->source, sizeof o->source, "shape cube");
        snprintf(o->up, sizeof o->up, "y");
        o->fit_scale = 1.0;
        o->steps = calloc(3, sizeof *o->steps);
        o->anim = calloc(1, sizeof *o->anim);
        if (!o->steps || !o->anim) {
            s = sp_fail(ctx, SP_ERR_NOMEM, "out of memory");
            break;
        }
        o->nsteps = 3;
        o->steps[0] = (sp_xstep){SP_XS_ROTATE, {0, 0, 0}, 'x', tilt[i][0]};
        o->steps[1] = (sp_xstep){SP_XS_ROTATE, {0, 0, 0}, 'y', tilt[i][1]};
        o->steps[2] = (sp_xstep){SP_XS_TRANSLATE, {pos[i][0], pos[i][1], pos[i][2]}, 0, 0};
        o->nanim = 1;
        o->anim[0] = (sp_xstep){SP_XS_ROTATE, {0.0, 0.0, -36.0}, 'y', 5.0};
        s = sp_mesh_box(ctx, 8.0, 8.0, 8.0, &o->model);
    }
    if (s)
        sp_scene_free(sc);
    return s;
}
