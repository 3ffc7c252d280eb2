/*
 * dense_plan.c -- the contours of every dense object of a frame, and the
 * exact point count that the cap (SP_DENSE_MAX_POINTS) is checked against
 * before any point is allocated.
 *
 * Only masks of faces with a horizontal normal component take part: a
 * horizontal face lying in a scanplane gives its boundary edges as masks
 * (they occlude), but they are the cross-sections of its neighbours too,
 * so populating them would double those points.  Masks shorter than the
 * node tolerance are left out too: their two ends are one node.
 */
#include "dense/dense_plan.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sp_dense_object sp_dense_object_of(const sp_scene *sc, int i, int poly_base,
                                   const sp_mesh *world)
{
    const sp_object *o = &sc->objects[i];
    sp_dense_object ob = {o->name,      i,           poly_base, world,
                          &o->model,    &o->surface, &o->material, &o->shading,
                          o->representation == SP_REPR_ANISOTROPIC};
    return ob;
}

sp_dense_env sp_dense_env_of(const sp_scene *sc)
{
    sp_dense_env env = {sp_shade_lights_of(sc), sc->random_seed};
    return env;
}

void sp_dense_plan_free(sp_dense_plan *plan)
{
    if (!plan)
        return;
    if (plan->lines)
        for (size_t k = 0; k < (size_t)plan->nobj * (size_t)plan->nlines; k++)
            dn_line_free(&plan->lines[k]);
    free(plan->lines);
    free(plan->objs);
    free(plan->count);
    free(plan->aniso);
    free(plan);
}

sp_aniso_stats sp_dense_plan_aniso(const sp_dense_plan *plan, int k)
{
    sp_aniso_stats none;
    memset(&none, 0, sizeof none);
    return plan && k >= 0 && k < plan->nobj ? plan->aniso[k] : none;
}

size_t sp_dense_plan_count(const sp_dense_plan *plan)
{
    size_t n = 0;
    for (int k = 0; plan && k < plan->nobj; k++)
        n += plan->count[k];
    return n;
}

/* The masks of ob that get points: not those of horizontal faces, nor
 * pieces shorter than the node tolerance (their neighbours' ends meet
 * across them). */
static int populated(const sp_dense_object *ob, const sp_mask *m)
{
    return m->object == ob->object && (m->nx != 0 || m->nz != 0) &&
           hypot(m->x1 - m->x0, m->z1 - m->z0) > DN_NODE_TOL_MM;
}

/* Contours of object ob in scanplane j; *points = their point count. */
static sp_status plan_line(const sp_dense_object *ob, const sp_mask_line *ml, dn_line *out,
                           size_t *points)
{
    memset(out, 0, sizeof *out);
    *points = 0;
    if (ml->count > 0 && !ml->edge)
        return SP_ERR_INVALID; /* masks made by hand, without their edges */
    int n = 0;
    for (int i = 0; i < ml->count; i++)
        n += populated(ob, &ml->v[i]);
    if (n == 0)
        return SP_OK;
    int *idx = malloc((size_t)n * sizeof *idx);
    if (!idx)
        return SP_ERR_NOMEM;
    n = 0;
    for (int i = 0; i < ml->count; i++)
        if (populated(ob, &ml->v[i]))
            idx[n++] = i;
    sp_status st = dn_chain(ml->v, ml->edge, idx, n, ob->model, out);
    free(idx);
    if (st)
        return st;
    double rho = ob->surface->density_per_mm;
    for (int c = 0; c < out->ncontours; c++) {
        dn_contour *ct = &out->contours[c];
        double np = floor(ct->length * rho + 0.5);
        if (np > 1e9)
            return SP_ERR_RANGE;
        ct->npoints = np < 1 ? 1 : (int)np;
        *points += (size_t)ct->npoints;
    }
    return SP_OK;
}

static sp_status check_objects(sp_context *ctx, const sp_dense_object *objs, int nobj)
{
    for (int k = 0; k < nobj; k++) {
        const sp_dense_object *ob = &objs[k];
        const sp_surface *s = ob->surface;
        if (!(s->density_per_mm > 0) || !(s->density_per_mm <= SP_DENSE_MAX_DENSITY) ||
            !(s->gamma > 0) || !(s->jitter_mm >= 0) ||
            !(s->jitter_mm <= (1 + 1e-12) / s->density_per_mm))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "object '%s': surface density_per_mm %g (needs (0, %g]), gamma %g "
                           "(> 0), jitter_mm %g (in [0, 1/density])",
                           ob->name ? ob->name : "?", s->density_per_mm, SP_DENSE_MAX_DENSITY,
                           s->gamma, s->jitter_mm);
        if (!ob->world || !ob->model || ob->world->nverts != ob->model->nverts ||
            ob->world->npolys != ob->model->npolys || !ob->world->pnormal ||
            !ob->world->vnormal)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "object '%s': the world and model meshes do not match",
                           ob->name ? ob->name : "?");
        sp_shade_model model;
        if (!ob->material || sp_shade_model_for(ctx, ob->shading, &model)) {
            char msg[SP_ERROR_MAX];
            snprintf(msg, sizeof msg, "%s", ob->material ? ctx->error : "no material");
            return sp_fail(ctx, SP_ERR_INVALID, "object '%s': %s", ob->name ? ob->name : "?",
                           msg);
        }
    }
    return SP_OK;
}

/* The cap: names the object with the most points. */
static sp_status check_cap(sp_context *ctx, const sp_dense_plan *plan)
{
    size_t total = sp_dense_plan_count(plan);
    if (total <= SP_DENSE_MAX_POINTS)
        return SP_OK;
    int worst = 0;
    for (int k = 1; k < plan->nobj; k++)
        if (plan->count[k] > plan->count[worst])
            worst = k;
    const char *name = plan->objs[worst].name;
    return sp_fail(ctx, SP_ERR_RANGE,
                   "object '%s': %zu dense points in this frame (%zu from this object), "
                   "more than the cap of %d (docs/dense.md): lower density_per_mm",
                   name ? name : "?", total, plan->count[worst], SP_DENSE_MAX_POINTS);
}

sp_status sp_dense_plan_make(sp_context *ctx, const sp_display *d, const sp_dense_object *objs,
                             int nobj, const sp_maskset *masks, sp_dense_plan **out)
{
    *out = NULL;
    sp_status st = check_objects(ctx, objs, nobj);
    if (st)
        return st;
    sp_dense_plan *plan = calloc(1, sizeof *plan);
    int nl = masks->nlines < d->scanplanes ? masks->nlines : d->scanplanes;
    if (plan) {
        plan->nobj = nobj;
        plan->nlines = nl;
        plan->masks = masks;
        plan->objs = malloc((size_t)(nobj > 0 ? nobj : 1) * sizeof *plan->objs);
        plan->count = calloc((size_t)(nobj > 0 ? nobj : 1), sizeof *plan->count);
        plan->aniso = calloc((size_t)(nobj > 0 ? nobj : 1), sizeof *plan->aniso);
        plan->lines = calloc((size_t)(nobj > 0 ? nobj : 1) * (size_t)(nl > 0 ? nl : 1),
                             sizeof *plan->lines);
    }
    *out = plan;
    if (!plan || !plan->objs || !plan->count || !plan->lines || !plan->aniso)
        return sp_fail(ctx, SP_ERR_NOMEM, "dense surfaces: out of memory");
    memcpy(plan->objs, objs, (size_t)nobj * sizeof *objs);
    int failed = 0;
    for (int k = 0; k < nobj; k++) {
        size_t total = 0;
#pragma omp parallel for schedule(dynamic, 4) num_threads(sp_context_threads(ctx)) reduction(+ : total) if (nl > 8)
        for (int j = 0; j < nl; j++) {
            size_t points = 0;
            sp_status s = plan_line(&objs[k], &masks->lines[j], &plan->lines[(size_t)k * nl + j],
                                    &points);
            if (s) {
#pragma omp atomic write
                failed = s;
            }
            total += points;
        }
        plan->count[k] = total;
        if (failed)
            break;
    }
    if (failed == SP_ERR_INVALID)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "dense surfaces: masks without their edges (use sp_slice_masks)");
    if (failed == SP_ERR_RANGE)
        return sp_fail(ctx, SP_ERR_RANGE,
                       "dense surfaces: a contour would hold more than 1e9 points");
    if (failed)
        return sp_fail(ctx, SP_ERR_NOMEM, "dense surfaces: out of memory");
    return check_cap(ctx, plan);
}
