/*
 * cmd_bench_dense.c -- the dense-surface part of `scanplane bench`: one Mark I
 * frame of the shaded dense bunny (examples/bunny_dense.yaml: glmark2-data's
 * bunny.obj scaled to 20 mm, 35 mm behind the hologram, 10 points/mm, smooth
 * normals) end to end -- points (slicing, contours, population, shading,
 * culling), occlusion, fringe -- against the same frame of the same bunny as
 * a wireframe, in this process.  Also the stages on their own and the
 * occlusion of the dense points by the depth-sorted and the all-pairs loops
 * (same output checked).  Wall-clock seconds, best of repeats, all threads.
 */
#include "cli/bench_util.h"
#include "cli/cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BUNNY_PATH "/usr/share/glmark2/models/bunny.obj"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The scene of examples/bunny_dense.yaml, built here (no file needed). */
sp_status sp_bench_one_object(sp_context *ctx, sp_scene *sc, const char *name,
                              sp_object **out)
{
    sp_status st = sp_scene_default(ctx, sc); /* defaults: Mark I, lights */
    if (st)
        return st;
    for (int i = 0; i < sc->nobjects; i++) {
        sp_mesh_free(&sc->objects[i].model);
        free(sc->objects[i].steps);
        free(sc->objects[i].anim);
    }
    memset(sc->objects, 0, sizeof *sc->objects);
    sc->nobjects = 1;
    sc->frames = 1;
    sp_object *o = &sc->objects[0];
    snprintf(o->name, sizeof o->name, "%s", name);
    snprintf(o->up, sizeof o->up, "y");
    o->fit_scale = 1;
    sp_material_default(&o->material);
    sp_surface_default(&o->surface);
    *out = o;
    return SP_OK;
}

sp_status sp_bench_bunny_scene(sp_context *ctx, sp_representation r, sp_scene *sc)
{
    sp_object *o;
    sp_status st = sp_bench_one_object(ctx, sc, "bunny", &o);
    if (st)
        return st;
    sc->ambient = 0.5;
    sc->lights[0].intensity = 0.9;
    snprintf(o->source, sizeof o->source, "%s", BUNNY_PATH);
    o->material.diffuse = 0.75;
    o->material.specular = 0.2;
    o->material.shininess = 15;
    o->representation = r;
    o->steps = calloc(3, sizeof *o->steps);
    if (!o->steps)
        return sp_fail(ctx, SP_ERR_NOMEM, "bench: out of memory");
    o->nsteps = 3;
    o->steps[0] = (sp_xstep){SP_XS_SCALE, {10, 10, 10}, 0, 0};
    o->steps[1] = (sp_xstep){SP_XS_ROTATE, {0, 0, 0}, 'y', 20};
    o->steps[2] = (sp_xstep){SP_XS_TRANSLATE, {0, 0, -35}, 0, 0};
    int q = ctx->quiet;
    ctx->quiet = 1; /* the loader's warnings about degenerate faces */
    st = sp_mesh_load_file(ctx, BUNNY_PATH, &o->model);
    ctx->quiet = q;
    return st;
}

typedef struct frame_time {
    double points, fringe; /* best seconds of sp_occlude_scene, sp_fringe_frame */
    size_t dense, edges, out;
} frame_time;

/* Best of reps: the frame's points (sp_occlude_scene) and its fringe. */
static sp_status time_frame(sp_context *ctx, const sp_scene *sc, const sp_occlude_opts *o,
                            float *fr, int reps, frame_time *t)
{
    t->points = t->fringe = HUGE_VAL;
    for (int r = 0; r < reps; r++) {
        sp_pointset ps;
        sp_occlude_stats st;
        double t0 = now_s();
        sp_status s = sp_occlude_scene(ctx, sc, NULL, 0, o, &ps, &st);
        double t1 = now_s();
        if (!s)
            s = sp_fringe_frame(ctx, &sc->display, &ps, fr);
        double t2 = now_s();
        sp_pointset_free(&ps);
        if (s)
            return s;
        t->points = fmin(t->points, t1 - t0);
        t->fringe = fmin(t->fringe, t2 - t1);
        t->dense = st.points_dense, t->edges = st.points_edges, t->out = st.points_out;
    }
    return SP_OK;
}

/* The stages of the dense frame on their own: population (masks,
 * contours, points, shading, culling) and occlusion by both loops. */
static sp_status time_stages(sp_context *ctx, const sp_scene *sc, int reps, double *t_pop,
                             double *t_sorted, double *t_pairs, int *agree)
{
    const sp_display *d = &sc->display;
    sp_mesh m;
    sp_status st = sp_scene_object_mesh(ctx, sc, 0, 0, &m);
    if (st)
        return st;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_pointset pts, a, b;
    memset(&pts, 0, sizeof pts), memset(&a, 0, sizeof a), memset(&b, 0, sizeof b);
    *t_pop = *t_sorted = *t_pairs = HUGE_VAL;
    sp_dense_env env = sp_dense_env_of(sc);
    for (int r = 0; r < reps && !st; r++) {
        sp_maskset ms;
        sp_dense_plan *plan = NULL;
        sp_pointset_free(&pts);
        double t0 = now_s();
        sp_dense_object ob = sp_dense_object_of(sc, 0, 0, &m);
        if (!(st = sp_slice_masks(ctx, d, &m, 1, &o, &ms)) &&
            !(st = sp_pointset_init(&pts, d->scanplanes)) &&
            !(st = sp_dense_plan_make(ctx, d, &ob, 1, &ms, &plan)) &&
            !(st = sp_dense_emit(ctx, d, plan, 0, &env, &pts, &pts, NULL)))
            st = sp_occlude_cull(ctx, d, &o, &pts, NULL);
        *t_pop = fmin(*t_pop, now_s() - t0);
        sp_dense_plan_free(plan);
        for (int pass = 0; pass < 2 && !st; pass++) {
            o.accelerate = pass == 0;
            sp_pointset *out = pass == 0 ? &a : &b;
            sp_pointset_free(out);
            double t1 = now_s();
            st = sp_occlude_lines(ctx, d, &pts, &ms, &o, out, NULL);
            double dt = now_s() - t1;
            if (pass == 0)
                *t_sorted = fmin(*t_sorted, dt);
            else
                *t_pairs = fmin(*t_pairs, dt);
        }
        o.accelerate = 1;
        sp_maskset_free(&ms);
    }
    *agree = !st && sp_pointset_count(&a) == sp_pointset_count(&b);
    for (int j = 0; *agree && j < a.nlines; j++)
        for (int i = 0; *agree && i < a.lines[j].count; i++) {
            const sp_emitter *e = &a.lines[j].pts[i], *f = &b.lines[j].pts[i];
            *agree = e->x == f->x && e->z == f->z && e->nregions == f->nregions;
            for (int k = 0; *agree && k < e->nregions; k++)
                *agree = fabs(e->regions[k].start - f->regions[k].start) <= 1e-9 &&
                         fabs(e->regions[k].end - f->regions[k].end) <= 1e-9;
        }
    sp_pointset_free(&pts);
    sp_pointset_free(&a);
    sp_pointset_free(&b);
    sp_mesh_free(&m);
    return st;
}

int sp_bench_dense(sp_context *ctx, int quick)
{
    FILE *f = fopen(BUNNY_PATH, "rb");
    printf("\ndense surfaces (the shaded bunny of examples/bunny_dense.yaml, one 64-line Mark I frame, "
           "%d threads, %s):\n", sp_context_threads(ctx), quick ? "single run" : "best of 3");
    if (!f) {
        printf("  skipped: %s not found (package glmark2-data)\n", BUNNY_PATH);
        return 0;
    }
    fclose(f);
    sp_scene dense, wire;
    memset(&wire, 0, sizeof wire);
    if (sp_bench_bunny_scene(ctx, SP_REPR_DENSE, &dense) || sp_bench_bunny_scene(ctx, SP_REPR_WIREFRAME, &wire)) {
        sp_scene_free(&dense);
        sp_scene_free(&wire);
        return sp_cli_error(ctx);
    }
    const sp_display *d = &dense.display;
    float *fr = malloc(sizeof(float) * (size_t)d->scanplanes * d->samples);
    int reps = quick ? 1 : 3, rc = 1, agree = 0;
    frame_time td, tw;
    double t_pop, t_sorted, t_pairs;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    if (fr && !time_frame(ctx, &dense, &o, fr, 1, &td) && /* warm-up */
        !time_frame(ctx, &dense, &o, fr, reps, &td) && !time_frame(ctx, &wire, &o, fr, reps, &tw) &&
        !time_stages(ctx, &dense, reps, &t_pop, &t_sorted, &t_pairs, &agree)) {
        double ed = td.points + td.fringe, ew = tw.points + tw.fringe;
        printf("  dense:     %7zu points populated, %7zu written; points + occlusion %8.1f ms, "
               "fringe %8.1f ms, end to end %8.1f ms\n",
               td.dense, td.out, 1e3 * td.points, 1e3 * td.fringe, 1e3 * ed);
        printf("  wireframe: %7zu edge points,      %7zu written; points + occlusion %8.1f ms, "
               "fringe %8.1f ms, end to end %8.1f ms\n",
               tw.edges, tw.out, 1e3 * tw.points, 1e3 * tw.fringe, 1e3 * ew);
        printf("  ratio dense / wireframe, end to end: %.2f\n", ed / ew);
        printf("  dense stages: population (masks, contours, points, shading, culling) %.1f ms; "
               "occlusion depth-sorted %.1f ms, all-pairs %.1f ms (ratio %.2f, %s)\n",
               1e3 * t_pop, 1e3 * t_sorted, 1e3 * t_pairs, t_pairs / t_sorted,
               agree ? "outputs agree" : "OUTPUTS DIFFER");
        rc = agree ? 0 : 1;
    } else {
        rc = sp_cli_error(ctx);
    }
    free(fr);
    sp_scene_free(&dense);
    sp_scene_free(&wire);
    return rc;
}
