/*
 * occlude_scene.c -- one frame of a scene -> visible emitters: world-space
 * meshes of every object (sp_scene_object_mesh), emitters from each object
 * by its representation, the masks of every object's faces, occlusion.
 * Kept apart from occlude.c so that code using only the mesh-level stages
 * does not need the scene library.
 *
 *   wireframe   points on the polygon edges (stage 1, sp_slice_points);
 *   dense       shaded points packed along the face cross-sections
 *               (sp_dense_plan_make / sp_dense_emit, docs/dense.md);
 *   points      each vertex on its nearest scanplane (point clouds,
 *               sp_occlude_cloud_points, occlude_cloud.c); no masks;
 *   anisotropic the same points as dense, with amplitudes that follow the
 *               eye (knots, sp_aniso_emit, docs/anisotropic.md);
 *   microfacet  facets tiling the face cross-sections, lit by the lights
 *               (sp_microfacet_emit, occlude_facet.c, docs/facet.md), cut
 *               to their front after occlusion (sp_microfacet_front).
 * Every object's faces occlude (stages 3-4, sp_slice_masks); the emitters
 * then go through stages 2 and 5-7 together, except those of dense objects
 * with `occlusion: plane`, which keep only their polygon-plane limit.
 */
#include "occlude/occlude_cloud.h"
#include "scanplane.h"
#include "occlude/occlude_facet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* What each object gives. */
typedef struct frame_parts {
    int n;
    unsigned char *edges;      /* [n] 1: the object gives edge points      */
    sp_dense_object *dense;    /* the dense objects                        */
    int ndense;
    int microfacet;            /* some object is a microfacet surface      */
} frame_parts;

/* The dispatch on representation.  A new representation adds a case here
 * and its emitters in occlude_frame. */
static sp_status sort_objects(sp_context *ctx, const sp_scene *sc, const sp_mesh *m,
                              frame_parts *fp)
{
    int n = sc->nobjects, base = 0;
    fp->n = n;
    fp->ndense = 0;
    fp->edges = calloc((size_t)(n > 0 ? n : 1), 1);
    fp->dense = malloc((size_t)(n > 0 ? n : 1) * sizeof *fp->dense);
    if (!fp->edges || !fp->dense)
        return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    for (int i = 0; i < n; base += m[i].npolys, i++) {
        switch (sc->objects[i].representation) {
        case SP_REPR_DENSE:
        case SP_REPR_ANISOTROPIC: /* dense points whose amplitude follows the eye */
            fp->dense[fp->ndense++] = sp_dense_object_of(sc, i, base, &m[i]);
            break;
        case SP_REPR_MICROFACET: /* facets, no edge points */
            fp->microfacet = 1;
            break;
        case SP_REPR_POINTS: /* its vertices, in occlude_frame; no polygons */
            break;
        case SP_REPR_WIREFRAME:
        default:
            fp->edges[i] = 1;
            break;
        }
    }
    return SP_OK;
}

/* Stage 1 for the objects that give edge points: one call over all meshes
 * (polygon ids and the merging of coincident points as for a wireframe
 * scene), then the points of other objects are dropped. */
static sp_status edge_points(sp_context *ctx, const sp_display *d, const sp_mesh *m,
                             const frame_parts *fp, const sp_occlude_opts *o, sp_pointset *pts,
                             sp_occlude_stats *stats)
{
    int any = 0;
    for (int i = 0; i < fp->n; i++)
        any |= fp->edges[i];
    if (!any) {
        sp_status st = sp_pointset_init(pts, d->scanplanes);
        return st ? sp_fail(ctx, st, "occlusion: out of memory") : SP_OK;
    }
    sp_status st = sp_slice_points(ctx, d, m, fp->n, o, pts, stats);
    if (st)
        return st;
    size_t kept = 0;
    for (int j = 0; j < pts->nlines; j++) {
        sp_line *l = &pts->lines[j];
        int w = 0;
        for (int i = 0; i < l->count; i++)
            if (l->pts[i].object >= 0 && l->pts[i].object < fp->n && fp->edges[l->pts[i].object])
                l->pts[w++] = l->pts[i];
        l->count = w;
        kept += (size_t)w;
    }
    stats->points_edges = kept;
    return SP_OK;
}

static sp_status dense_points(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                              const frame_parts *fp, const sp_maskset *ms, sp_pointset *pts,
                              sp_pointset *plane, sp_occlude_stats *stats)
{
    if (fp->ndense == 0)
        return SP_OK;
    sp_dense_plan *plan = NULL;
    sp_dense_env env = sp_dense_env_of(sc);
    sp_status st = sp_dense_plan_make(ctx, d, fp->dense, fp->ndense, ms, &plan);
    for (int k = 0; k < fp->ndense && !st; k++) {
        st = sp_dense_emit(ctx, d, plan, k, &env, pts, plane, &stats->points_dense);
        sp_aniso_stats as = sp_dense_plan_aniso(plan, k);
        stats->points_aniso += as.points;
        stats->aniso_knotted += as.points - as.constant;
        stats->aniso_knots += as.knots;
    }
    if (st == SP_ERR_RANGE || st == SP_ERR_INVALID) { /* say which scene */
        char msg[SP_ERROR_MAX];
        snprintf(msg, sizeof msg, "%s", ctx->error);
        st = sp_fail(ctx, st, "%s: %s", sc->path[0] ? sc->path : "scene", msg);
    }
    sp_dense_plan_free(plan);
    return st;
}

/* Append every emitter of src to dst (regions copied). */
static sp_status append_points(sp_context *ctx, sp_pointset *dst, const sp_pointset *src)
{
    for (int j = 0; j < src->nlines; j++)
        for (int i = 0; i < src->lines[j].count; i++)
            if (sp_pointset_add(dst, j, &src->lines[j].pts[i]))
                return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    return SP_OK;
}

static sp_status check_opts(sp_context *ctx, const sp_occlude_opts *o)
{
    if (!(o->z_max_mm <= 0) || !(o->merge_tol_mm >= 0) || !(o->geom_eps_mm >= 0))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "occlusion options: z_max_mm must be <= 0 and tolerances >= 0");
    if (!isfinite(o->amplitude))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "occlusion options: amplitude must be finite, not %g", o->amplitude);
    if (o->scanplane_first < 0 || o->scanplane_count < 0)
        return sp_fail(ctx, SP_ERR_INVALID, "occlusion options: the band of scanplanes "
                       "(first %d, count %d) must not be negative", o->scanplane_first,
                       o->scanplane_count);
    return SP_OK;
}

/* Lines outside the band (o->scanplane_first/count) emptied.  The slicers
 * honour the band themselves; this keeps a representation that does not
 * from giving points outside it. */
static void clip_to_band(const sp_display *d, const sp_occlude_opts *o, sp_pointset *ps)
{
    int b0, b1;
    sp_occlude_band(d, o, &b0, &b1);
    for (int j = 0; j < ps->nlines; j++)
        if (j < b0 || j > b1)
            ps->lines[j].count = 0;
}

static sp_status occlude_frame(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                               const sp_mesh *m, const sp_occlude_opts *o, sp_pointset *out,
                               sp_occlude_stats *stats)
{
    sp_occlude_stats local;
    memset(&local, 0, sizeof local);
    frame_parts fp;
    memset(&fp, 0, sizeof fp);
    sp_pointset pts, plane, seen;
    sp_maskset ms;
    memset(&pts, 0, sizeof pts);
    memset(&seen, 0, sizeof seen);
    memset(&ms, 0, sizeof ms);
    sp_status st = sp_pointset_init(&plane, d->scanplanes);
    if (st)
        return sp_fail(ctx, st, "occlusion: out of memory");
    if (!(st = check_opts(ctx, o)) && !(st = sort_objects(ctx, sc, m, &fp)) &&
        !(st = edge_points(ctx, d, m, &fp, o, &pts, &local)) &&
        !(st = sp_occlude_cloud_points(ctx, d, sc, m, fp.n, o, &pts, &local.points_cloud)) &&
        !(st = sp_slice_masks(ctx, d, m, fp.n, o, &ms)) &&
        !(st = dense_points(ctx, sc, d, &fp, &ms, &pts, &plane, &local)) &&
        !(st = fp.microfacet ? sp_microfacet_emit(ctx, d, sc, m, fp.n, &ms, &pts,
                                                  &local.points_facets) : SP_OK) &&
        (clip_to_band(d, o, &pts), clip_to_band(d, o, &plane), 1) &&
        !(st = sp_occlude_cull(ctx, d, o, &pts, &local)) &&
        !(st = sp_occlude_cull(ctx, d, o, &plane, &local))) {
        for (int j = 0; j < ms.nlines; j++)
            local.masks += (size_t)ms.lines[j].count;
        st = sp_occlude_lines(ctx, d, &pts, &ms, o, out, &local);
        if (!st && sp_pointset_count(&plane) > 0 &&
            !(st = sp_occlude_lines(ctx, d, &plane, NULL, o, &seen, &local)))
            st = append_points(ctx, out, &seen);
        if (!st && fp.microfacet && !(st = sp_microfacet_front(ctx, d, out)))
            local.points_out = sp_pointset_count(out);
        if (st)
            sp_pointset_free(out);
    }
    sp_pointset_free(&pts);
    sp_pointset_free(&plane);
    sp_pointset_free(&seen);
    sp_maskset_free(&ms);
    free(fp.edges);
    free(fp.dense);
    if (!st && stats)
        *stats = local;
    return st;
}

sp_status sp_occlude_scene(sp_context *ctx, const sp_scene *sc,
                           const sp_display *d, int frame,
                           const sp_occlude_opts *o, sp_pointset *out,
                           sp_occlude_stats *stats)
{
    memset(out, 0, sizeof *out);
    sp_occlude_opts def;
    if (!o) {
        sp_occlude_opts_default(&def);
        o = &def;
    }
    if (!d)
        d = &sc->display;
    if (frame < 0 || frame >= (sc->frames > 0 ? sc->frames : 1))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: frame %d out of range 0..%d",
                       sc->path[0] ? sc->path : "scene", frame, sc->frames - 1);
    int n = sc->nobjects;
    sp_mesh *m = calloc((size_t)(n > 0 ? n : 1), sizeof *m);
    if (!m)
        return sp_fail(ctx, SP_ERR_NOMEM, "occlusion: out of memory");
    sp_status st = SP_OK;
    for (int i = 0; i < n && !st; i++) {
        st = sp_scene_object_mesh(ctx, sc, i, frame, &m[i]);
        /* points at z >= 0 are culled (stage 2); what an object loses
         * outside the imaged volume is reported by sp_scene_report (the
         * CLI's volume check), not here */
    }
    if (!st)
        st = occlude_frame(ctx, sc, d, m, o, out, stats);
    for (int i = 0; i < n; i++)
        sp_mesh_free(&m[i]);
    free(m);
    return st;
}
