/*
 * cmd_bench_aniso.c -- the anisotropic-point part of `scanplane bench`
 * (issue 9: the fast backend must keep >= 50 % of its constant-amplitude
 * rate on anisotropic points).  The shiny sphere of
 * examples/anisotropic/sphere.yaml (radius 8 mm, 35 mm behind the hologram,
 * phong specular 2 shininess 30, a point light and a fill light) on one
 * Mark I frame: its anisotropic points (knotted amplitudes, visible
 * regions from occlusion) are summed by the fast backend, then the same
 * points with their knots replaced by a constant amplitude (the peak), in
 * this process, and the ratio of the two rates is printed.  CPU seconds of
 * one thread (other processes on the core do not count), best of repeats.
 */
#include "cli/bench_util.h"
#include "cli/cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The scene of examples/anisotropic/sphere.yaml, built here. */
static sp_status sphere_scene(sp_context *ctx, sp_scene *sc)
{
    sp_object *o;
    sp_status st = sp_bench_one_object(ctx, sc, "sphere", &o);
    if (st)
        return st;
    sc->ambient = 0.25;
    sp_light *l = realloc(sc->lights, 2 * sizeof *l);
    if (!l)
        return sp_fail(ctx, SP_ERR_NOMEM, "bench: out of memory");
    sc->lights = l;
    sc->nlights = 2;
    l[0] = (sp_light){SP_LIGHT_POINT, {-60, 45, 60}, 0.9};
    l[1] = (sp_light){SP_LIGHT_DIRECTIONAL, {1, 0.2, 0.6}, 0.2};
    o->material.ambient = 0.1;
    o->material.diffuse = 0.3;
    o->material.specular = 2;
    o->material.shininess = 30;
    o->representation = SP_REPR_ANISOTROPIC;
    o->steps = calloc(1, sizeof *o->steps);
    if (!o->steps)
        return sp_fail(ctx, SP_ERR_NOMEM, "bench: out of memory");
    o->nsteps = 1;
    o->steps[0] = (sp_xstep){SP_XS_TRANSLATE, {0, 0, -35}, 0, 0};
    return sp_mesh_sphere(ctx, 8, 48, 24, &o->model);
}

/* The same points with a constant amplitude (their peak) instead of knots. */
static sp_status constant_copy(const sp_pointset *ps, sp_pointset *out)
{
    sp_status st = sp_pointset_init(out, ps->nlines);
    for (int j = 0; j < ps->nlines && !st; j++)
        for (int i = 0; i < ps->lines[j].count && !st; i++) {
            sp_emitter e = ps->lines[j].pts[i];
            e.amp.kind = SP_AMP_CONSTANT;
            e.amp.nknots = 0;
            e.amp.knots = NULL;
            st = sp_pointset_add(out, j, &e);
        }
    return st;
}

static void count_knots(const sp_pointset *ps, size_t *points, size_t *knotted, size_t *knots)
{
    *points = *knotted = *knots = 0;
    for (int j = 0; j < ps->nlines; j++)
        for (int i = 0; i < ps->lines[j].count; i++) {
            const sp_emitter *e = &ps->lines[j].pts[i];
            ++*points;
            if (e->amp.kind == SP_AMP_KNOTS)
                ++*knotted, *knots += (size_t)e->amp.nknots;
        }
}

/* Best CPU seconds of a fast-backend frame of each point set, alternated. */
static sp_status time_pair(sp_context *ctx, const sp_display *d, const sp_pointset *sets[2],
                           float *frame, int reps, double best[2])
{
    sp_context one = *ctx;
    one.threads = 1;
    one.backend = SP_BACKEND_FAST;
    one.progress = NULL;
    best[0] = best[1] = HUGE_VAL;
    for (int r = 0; r < reps; r++)
        for (int k = 0; k < 2; k++) {
            double c0 = sp_bench_cpu_s();
            sp_status st = sp_fringe_frame(&one, d, sets[k], frame);
            double t = sp_bench_cpu_s() - c0;
            if (st) {
                *ctx = one;
                return st;
            }
            best[k] = t < best[k] ? t : best[k];
        }
    return SP_OK;
}

int sp_bench_aniso(sp_context *ctx, int quick)
{
    printf("\nanisotropic points (the shiny sphere of examples/anisotropic/sphere.yaml, one 64-line "
           "Mark I frame, fast backend, 1 thread, %s):\n",
           quick ? "best of 2" : "best of 4");
    sp_scene sc;
    sp_pointset aniso, flat;
    memset(&sc, 0, sizeof sc), memset(&aniso, 0, sizeof aniso), memset(&flat, 0, sizeof flat);
    float *frame = NULL;
    int rc = 1;
    if (sphere_scene(ctx, &sc) || sp_occlude_scene(ctx, &sc, NULL, 0, NULL, &aniso, NULL) ||
        constant_copy(&aniso, &flat)) {
        rc = sp_cli_error(ctx);
        goto done;
    }
    const sp_display *d = &sc.display;
    frame = malloc(sizeof(float) * (size_t)d->scanplanes * d->samples);
    const sp_pointset *sets[2] = {&flat, &aniso};
    double best[2];
    if (!frame || time_pair(ctx, d, sets, frame, quick ? 2 : 4, best)) {
        rc = frame ? sp_cli_error(ctx) : 1;
        goto done;
    }
    size_t points, knotted, knots;
    count_knots(&aniso, &points, &knotted, &knots);
    printf("  %zu points, %zu knotted (%.1f knots each); constant amplitude %.1f ms, "
           "anisotropic %.1f ms\n",
           points, knotted, knotted ? (double)knots / knotted : 0.0, 1e3 * best[0],
           1e3 * best[1]);
    printf("  anisotropic rate: %.2f of the constant-amplitude rate (issue 9 asks >= 0.5)\n",
           best[0] / best[1]);
    rc = 0;
done:
    free(frame);
    sp_pointset_free(&aniso);
    sp_pointset_free(&flat);
    sp_scene_free(&sc);
    return rc;
}
