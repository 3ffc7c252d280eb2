/*
 * dense_util.h -- helpers of the dense-surface tests: scenes from YAML text,
 * the dense points of a frame before occlusion, contour arc lengths
 * computed independently of src/dense (from the brute-force sections of
 * tests/occlude/occ_scenes.h, chained here by matching ends).
 */
#ifndef DENSE_UTIL_H
#define DENSE_UTIL_H

#include "harness.h"
#include "occlude/occ_scenes.h"
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Write yaml to SP_BINARY_DIR/<name>.yaml and load it; 0 on success. */
static inline int du_scene(const char *name, const char *yaml, sp_scene *sc)
{
    char path[1024], rel[256];
    snprintf(rel, sizeof rel, "%s.yaml", name);
    sp_test_path(path, sizeof path, "SP_BINARY_DIR", rel);
    sp_test_write(path, yaml);
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    sp_status s = sp_scene_load(&ctx, path, sc);
    if (s)
        fprintf(stderr, "du_scene(%s): %s\n", name, ctx.error);
    return s ? -1 : 0;
}

/* World meshes of frame f of every object (n = sc->nobjects). */
static inline sp_mesh *du_meshes(const sp_scene *sc, int f)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_mesh *m = calloc((size_t)sc->nobjects, sizeof *m);
    for (int i = 0; i < sc->nobjects; i++)
        sp_scene_object_mesh(&ctx, sc, i, f, &m[i]);
    return m;
}

static inline void du_meshes_free(sp_mesh *m, int n)
{
    for (int i = 0; i < n; i++)
        sp_mesh_free(&m[i]);
    free(m);
}

/* The dense points of frame f of sc before occlusion (exact and plane
 * objects alike), with `threads` threads; *out initialised here. */
static inline sp_status du_populate_t(const sp_scene *sc, const sp_display *d, int f,
                                      int threads, sp_pointset *out)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.threads = threads;
    sp_mesh *m = du_meshes(sc, f);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_maskset ms;
    sp_status st = sp_slice_masks(&ctx, d, m, sc->nobjects, &o, &ms);
    sp_dense_object obj[16];
    int nd = 0, base = 0;
    for (int i = 0; i < sc->nobjects; base += m[i].npolys, i++)
        if (sc->objects[i].representation == SP_REPR_DENSE && nd < 16)
            obj[nd++] = sp_dense_object_of(sc, i, base, &m[i]);
    sp_dense_plan *plan = NULL;
    sp_pointset_init(out, d->scanplanes);
    sp_dense_env env = sp_dense_env_of(sc);
    if (!st)
        st = sp_dense_plan_make(&ctx, d, obj, nd, &ms, &plan);
    for (int k = 0; k < nd && !st; k++)
        st = sp_dense_emit(&ctx, d, plan, k, &env, out, out, NULL);
    if (st)
        fprintf(stderr, "du_populate: %s\n", ctx.error);
    sp_dense_plan_free(plan);
    sp_maskset_free(&ms);
    du_meshes_free(m, sc->nobjects);
    return st;
}

static inline sp_status du_populate(const sp_scene *sc, const sp_display *d, int f,
                                    sp_pointset *out)
{
    return du_populate_t(sc, d, f, 1, out);
}

/* A closed cross-section polygon, chained from brute-force sections. */
typedef struct du_loop {
    int n;
    double x[256], z[256]; /* vertices in order; edge i runs to i + 1 mod n */
    double length;
} du_loop;

/* Chain the sections of one object (meshes[obj] alone) at height y into
 * one loop; 0 when they do not form a single closed loop. */
static inline int du_section_loop(const sp_mesh *mesh, double y, du_loop *L)
{
    occ_seg s[256];
    int ns = occ_sections(mesh, 1, y, s, 256), used[256] = {0};
    if (ns < 3 || ns > 255)
        return 0;
    L->n = 0;
    L->x[0] = s[0].ax, L->z[0] = s[0].az;
    double cx = s[0].bx, cz = s[0].bz;
    used[0] = 1;
    L->n = 1;
    for (int step = 1; step < ns; step++) {
        int best = -1, flip = 0;
        double bd = 1e-6;
        for (int k = 0; k < ns; k++) {
            if (used[k])
                continue;
            double da = hypot(s[k].ax - cx, s[k].az - cz), db = hypot(s[k].bx - cx, s[k].bz - cz);
            if (da < bd)
                bd = da, best = k, flip = 0;
            if (db < bd)
                bd = db, best = k, flip = 1;
        }
        if (best < 0)
            return 0;
        used[best] = 1;
        L->x[L->n] = cx, L->z[L->n] = cz, L->n++;
        cx = flip ? s[best].ax : s[best].bx;
        cz = flip ? s[best].az : s[best].bz;
    }
    if (hypot(cx - L->x[0], cz - L->z[0]) > 1e-6)
        return 0;
    L->length = 0;
    for (int i = 0; i < L->n; i++)
        L->length += hypot(L->x[(i + 1) % L->n] - L->x[i], L->z[(i + 1) % L->n] - L->z[i]);
    return 1;
}

/* Arc length of point (x, z) along the loop from vertex 0; *dist = its
 * distance from the loop. */
static inline double du_arc(const du_loop *L, double x, double z, double *dist)
{
    double best = HUGE_VAL, arc = 0, at = 0;
    for (int i = 0; i < L->n; i++) {
        double ax = L->x[i], az = L->z[i], bx = L->x[(i + 1) % L->n], bz = L->z[(i + 1) % L->n];
        double len = hypot(bx - ax, bz - az);
        double t = ((x - ax) * (bx - ax) + (z - az) * (bz - az)) / (len * len);
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        double d = hypot(ax + t * (bx - ax) - x, az + t * (bz - az) - z);
        if (d < best)
            best = d, at = arc + t * len;
        arc += len;
    }
    *dist = best;
    return at;
}

static inline int du_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

#endif
