/*
 * scene_surface.c -- the per-object `surface:` keys of dense objects
 * (docs/dense.md) and the scene's point cap.
 *
 * The point cap.  A frame may hold at most SP_DENSE_MAX_POINTS dense
 * points.  The loader checks it before anything is allocated for points,
 * from an estimate that needs no slicing: a contour of length L gets
 * max(1, round(L density)) points, so an object has about density x (total
 * length of its faces' cross-sections with the scanplanes).  The length of
 * the cross-section of a planar face with a scanplane is at most the
 * distance between its two extreme edge crossings (exactly that for a
 * convex face; the pieces of a non-convex face are disjoint parts of one
 * line).  The occlusion stage counts each frame's points exactly, from its
 * contours, before it allocates any (src/dense/dense_emit.c).
 */
#include "core/yaml.h"
#include "scene/scene_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sp_surface_default(sp_surface *s)
{
    s->density_per_mm = 10.0;
    s->random_phase = 1;
    s->jitter_mm = 0.0;
    s->smooth_normals = 1;
    s->gamma = 1.0;
    s->backface_cull = 1;
    s->occlusion_plane = 0;
}

/* ---------------------------------------------------------------- */
/* surface:                                                          */
/* ---------------------------------------------------------------- */

static const char *const surface_keys[] = {"density_per_mm", "phase",  "jitter_mm",
                                           "normals",        "gamma",  "backface_cull",
                                           "occlusion",      NULL};

/* One of `choices` (NULL-terminated); its index in *out. */
static sp_status parse_choice(sp_context *ctx, const char *path, struct fy_node *n,
                              const char *key, const char *const *choices, int *out)
{
    char buf[64];
    sp_status s = sp_yaml_text(ctx, path, n, key, buf, sizeof buf);
    if (s)
        return s;
    for (int i = 0; choices[i]; i++)
        if (!strcmp(buf, choices[i])) {
            *out = i;
            return SP_OK;
        }
    return sp_yaml_unknown_value(ctx, path, n, key, buf, choices);
}

static sp_status parse_bool(sp_context *ctx, const char *path, struct fy_node *n,
                            const char *key, int *out)
{
    static const char *const yes[] = {"true", "yes", "on", NULL}, *const no[] = {"false", "no", "off", NULL};
    char buf[16];
    sp_status s = sp_yaml_text(ctx, path, n, key, buf, sizeof buf);
    if (s)
        return s;
    for (int i = 0; yes[i]; i++)
        if (!strcmp(buf, yes[i]) || !strcmp(buf, no[i])) {
            *out = !strcmp(buf, yes[i]);
            return SP_OK;
        }
    return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n, "'%s' must be true or false, not '%s'",
                        key, buf);
}

static struct fy_node *lookup(struct fy_node *map, const char *key)
{
    return sp_yaml_lookup(map, key);
}

static sp_status parse_numbers(sp_context *ctx, const char *path, struct fy_node *map,
                               sp_surface *sf)
{
    struct fy_node *n;
    sp_status s = SP_OK;
    if ((n = lookup(map, "density_per_mm"))) {
        if ((s = sp_yaml_double(ctx, path, n, "density_per_mm", &sf->density_per_mm)))
            return s;
        if (!(sf->density_per_mm > 0) || sf->density_per_mm > SP_DENSE_MAX_DENSITY)
            return sp_yaml_fail(ctx, SP_ERR_RANGE, path, n,
                                "'density_per_mm' must lie in (0, %g] points per mm, not %g",
                                SP_DENSE_MAX_DENSITY, sf->density_per_mm);
    }
    if ((n = lookup(map, "gamma"))) {
        if ((s = sp_yaml_double(ctx, path, n, "gamma", &sf->gamma)))
            return s;
        if (!(sf->gamma > 0) || sf->gamma > 10)
            return sp_yaml_fail(ctx, SP_ERR_RANGE, path, n,
                                "'gamma' must lie in (0, 10], not %g", sf->gamma);
    }
    if ((n = lookup(map, "jitter_mm"))) {
        if ((s = sp_yaml_double(ctx, path, n, "jitter_mm", &sf->jitter_mm)))
            return s;
        double spacing = 1.0 / sf->density_per_mm;
        if (!(sf->jitter_mm >= 0) || sf->jitter_mm > spacing * (1 + 1e-12))
            return sp_yaml_fail(ctx, SP_ERR_RANGE, path, n,
                                "'jitter_mm' must lie in [0, %g] (the point spacing "
                                "1/density_per_mm), not %g",
                                spacing, sf->jitter_mm);
    }
    return s;
}

sp_status sp_surface_parse(sp_context *ctx, const char *path, struct fy_node *map,
                           sp_surface *sf)
{
    static const char *const phases[] = {"random", "zero", NULL};
    static const char *const normals[] = {"flat", "smooth", NULL};
    static const char *const occlusion[] = {"exact", "plane", NULL};
    if (!map || !fy_node_is_mapping(map))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, map,
                            "'surface' must be a mapping (density_per_mm: 10, phase: random, ...)");
    sp_status s = sp_yaml_check_keys(ctx, path, map, "surface", surface_keys);
    if (!s)
        s = parse_numbers(ctx, path, map, sf);
    struct fy_node *n;
    int v = 0;
    if (!s && (n = lookup(map, "phase")) && !(s = parse_choice(ctx, path, n, "phase", phases, &v)))
        sf->random_phase = v == 0;
    if (!s && (n = lookup(map, "normals")) &&
        !(s = parse_choice(ctx, path, n, "normals", normals, &v)))
        sf->smooth_normals = v == 1;
    if (!s && (n = lookup(map, "occlusion")) &&
        !(s = parse_choice(ctx, path, n, "occlusion", occlusion, &v)))
        sf->occlusion_plane = v == 1;
    if (!s && (n = lookup(map, "backface_cull")))
        s = parse_bool(ctx, path, n, "backface_cull", &sf->backface_cull);
    return s;
}

/* ---------------------------------------------------------------- */
/* The point cap                                                     */
/* ---------------------------------------------------------------- */

/* Bound on the cross-section length of polygon p (world vertices w) with the
 * plane y: the largest distance between two of its edge crossings (exact
 * for a convex face; the pieces of a planar non-convex face are disjoint
 * parts of one line, so their total is no longer). */
static double chord_bound(const sp_mesh *m, const sp_vec3 *w, int p, double y)
{
    enum { MAXC = 64 };
    double cx[MAXC], cz[MAXC], far = 0;
    int c = m->poly_count[p], n = 0;
    const int *ix = m->index + m->poly_start[p];
    for (int k = 0; k < c; k++) {
        sp_vec3 a = w[ix[k]], b = w[ix[(k + 1) % c]];
        double sa = a.y - y, sb = b.y - y, x, z;
        if (sa == 0) {
            x = a.x, z = a.z;
        } else if ((sa < 0) != (sb < 0) && sb != 0) {
            double t = sa / (sa - sb);
            x = a.x + t * (b.x - a.x), z = a.z + t * (b.z - a.z);
        } else {
            continue;
        }
        if (n < MAXC) {
            cx[n] = x, cz[n] = z;
        } else { /* many crossings: twice the reach from the first bounds them */
            double r = hypot(x - cx[0], z - cz[0]);
            far = 2 * r > far ? 2 * r : far;
        }
        n++;
    }
    for (int i = 0; i < n && i < MAXC; i++)
        for (int k = i + 1; k < n && k < MAXC; k++) {
            double dist = hypot(cx[k] - cx[i], cz[k] - cz[i]);
            far = dist > far ? dist : far;
        }
    return far;
}

double sp_scene_dense_estimate(const sp_scene *sc, const sp_display *d, int obj, int frame)
{
    const sp_object *o = &sc->objects[obj];
    const sp_mesh *m = &o->model;
    if ((o->representation != SP_REPR_DENSE && o->representation != SP_REPR_ANISOTROPIC) ||
        m->nverts <= 0)
        return 0.0;
    sp_vec3 *w = malloc((size_t)m->nverts * sizeof *w);
    if (!w)
        return HUGE_VAL;
    sp_xform t;
    sp_scene_object_xform(sc, obj, frame, &t);
    for (int v = 0; v < m->nverts; v++)
        w[v] = sp_xform_point(&t, m->vert[v]);
    double s = d->scanplane_spacing_mm, c = 0.5 * (d->scanplanes - 1), length = 0;
    for (int p = 0; p < m->npolys; p++) {
        const int *ix = m->index + m->poly_start[p];
        double ylo = HUGE_VAL, yhi = -HUGE_VAL;
        for (int k = 0; k < m->poly_count[p]; k++) {
            ylo = fmin(ylo, w[ix[k]].y);
            yhi = fmax(yhi, w[ix[k]].y);
        }
        if (!(yhi > ylo))
            continue; /* horizontal faces give no dense points */
        /* y_j = (c - j) s in [ylo, yhi], widened by a plane each way */
        double jlo = floor(c - yhi / s) - 1, jhi = ceil(c - ylo / s) + 1;
        jlo = jlo < 0 ? 0 : jlo;
        jhi = jhi > d->scanplanes - 1 ? d->scanplanes - 1 : jhi;
        for (double j = jlo; j <= jhi; j++) {
            length += chord_bound(m, w, p, (c - j) * s);
        }
    }
    free(w);
    return o->surface.density_per_mm * length;
}

/* Frames checked at load: every frame while frames x polygons stays below
 * this; beyond it frame 0 only (the occlusion stage checks each frame
 * exactly before it allocates points). */
enum { CAP_CHECK_BUDGET = 20000000 };

sp_status sp_scene_check_dense_cap(sp_context *ctx, const sp_scene *sc,
                                   struct fy_node *const *where)
{
    double polys = 0;
    for (int i = 0; i < sc->nobjects; i++)
        if (sc->objects[i].representation == SP_REPR_DENSE ||
            sc->objects[i].representation == SP_REPR_ANISOTROPIC)
            polys += sc->objects[i].model.npolys;
    if (polys == 0)
        return SP_OK;
    int frames = polys * sc->frames <= CAP_CHECK_BUDGET ? sc->frames : 1;
    for (int f = 0; f < frames; f++) {
        double total = 0, most = -1;
        int worst = 0;
        for (int i = 0; i < sc->nobjects; i++) {
            double b = sp_scene_dense_estimate(sc, &sc->display, i, f);
            total += b;
            if (b > most)
                most = b, worst = i;
        }
        if (total > SP_DENSE_MAX_POINTS)
            return sp_yaml_fail(ctx, SP_ERR_RANGE, sc->path, where ? where[worst] : NULL,
                                "object '%s': frame %d would hold about %.3g dense points "
                                "(%.3g from this object), more than the cap of %d points per "
                                "frame (docs/dense.md): lower density_per_mm",
                                sc->objects[worst].name, f, total, most, SP_DENSE_MAX_POINTS);
    }
    return SP_OK;
}
