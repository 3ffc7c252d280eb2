/*
 * fit.c -- model conventions applied when a scene is loaded: the model's
 * up axis (`up:`) and a fit to a size and centre (`fit:`), both before the
 * object's `transform:` (scene.h has the formulas; docs/scene.md the keys).
 */
#include "scene/scene_internal.h"

#include <math.h>
#include <string.h>

void sp_mesh_bounds(const sp_mesh *m, sp_vec3 *lo, sp_vec3 *hi)
{
    *lo = (sp_vec3){HUGE_VAL, HUGE_VAL, HUGE_VAL};
    *hi = (sp_vec3){-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 p = m->vert[v];
        lo->x = fmin(lo->x, p.x), hi->x = fmax(hi->x, p.x);
        lo->y = fmin(lo->y, p.y), hi->y = fmax(hi->y, p.y);
        lo->z = fmin(lo->z, p.z), hi->z = fmax(hi->z, p.z);
    }
}

/* Normals follow the vertices when the mesh has them (point clouds built
 * without normals have none). */
static void renormal(sp_mesh *m)
{
    if (m->vnormal && m->pnormal)
        sp_mesh_compute_normals(m);
}

sp_status sp_mesh_up(sp_context *ctx, sp_mesh *m, const char *up)
{
    /* The image of (x, y, z): each output coordinate is sign * input[axis]
     * (proper rotations: determinant +1, so faces keep their orientation). */
    static const struct {
        const char *name;
        int axis[3];
        double sign[3];
    } table[] = {
        {"y", {0, 1, 2}, {1, 1, 1}},   {"-y", {0, 1, 2}, {-1, -1, 1}},
        {"z", {0, 2, 1}, {1, 1, -1}},  {"-z", {0, 2, 1}, {1, -1, 1}},
        {"x", {1, 0, 2}, {-1, 1, 1}},  {"-x", {1, 0, 2}, {1, -1, 1}},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        if (strcmp(up, table[i].name))
            continue;
        for (int v = 0; v < m->nverts; v++) {
            double in[3] = {m->vert[v].x, m->vert[v].y, m->vert[v].z}, out[3];
            for (int k = 0; k < 3; k++)
                out[k] = table[i].sign[k] * in[table[i].axis[k]];
            m->vert[v] = (sp_vec3){out[0], out[1], out[2]};
        }
        renormal(m);
        return SP_OK;
    }
    return sp_fail(ctx, SP_ERR_INVALID, "up: '%s' is not one of y, -y, z, -z, x, -x", up);
}

sp_status sp_mesh_fit(sp_context *ctx, sp_mesh *m, double size_mm, sp_vec3 center,
                      double *scale)
{
    sp_vec3 lo, hi;
    sp_mesh_bounds(m, &lo, &hi);
    if (m->nverts == 0)
        return sp_fail(ctx, SP_ERR_INVALID, "fit: the model has no vertices");
    double extent = fmax(hi.x - lo.x, fmax(hi.y - lo.y, hi.z - lo.z));
    double f = 1.0;
    if (size_mm > 0) {
        if (!(extent > 0))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "fit: the model has no extent (all vertices at one point), "
                           "so no scale makes it %g mm", size_mm);
        f = size_mm / extent;
    }
    sp_vec3 c = {0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y), 0.5 * (lo.z + hi.z)};
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 p = m->vert[v];
        sp_vec3 q = {center.x + f * (p.x - c.x), center.y + f * (p.y - c.y),
                     center.z + f * (p.z - c.z)};
        if (!isfinite(q.x) || !isfinite(q.y) || !isfinite(q.z))
            return sp_fail(ctx, SP_ERR_RANGE, "fit: vertex %d leaves the finite range", v);
        m->vert[v] = q;
    }
    renormal(m);
    if (scale)
        *scale = f;
    return SP_OK;
}
