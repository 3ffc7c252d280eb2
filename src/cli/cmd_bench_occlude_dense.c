/*
 * cmd_bench_occlude_dense.c -- the dense-occlusion part of `scanplane bench`
 * (issue 8's targets): exact occlusion (stages 5-7, sp_occlude_lines) of
 * dense points, the fast hierarchical path (occlude_fast.c) against the
 * all-pairs loop, in this process, on one Mark I frame of
 *   the shaded dense bunny (glmark2-data's bunny.obj, 20 mm, 35 mm behind
 *   the hologram; a UV sphere when the file is missing) in front of a dense
 *   30 x 24 x 2 mm plate 55 mm behind the hologram
 * (self-occlusion and object-on-object), at two densities calibrated so
 * that about 10^5 and 10^6 points enter occlusion (after population,
 * view-zone culling, the polygon-plane limit and stage 2).
 *
 * At 10^5 points both loops run on the whole frame and their outputs are
 * compared (same points, regions within 1e-9 mm).  At 10^6 points the fast
 * path runs on the whole frame; the all-pairs loop (points x masks: tens of
 * seconds) runs on every 8th scanplane and its output is compared with the
 * fast path's on those lines, and the fast path is timed on the same lines
 * for the ratio (`--occlusion-large`: the all-pairs loop on the whole frame).
 * The two loops are timed in turns (time_in_turns): this VM's speed drifts
 * by up to 1.5x within seconds, and blocks of repeats of one loop then of
 * the other gave ratios that swung by 20 % from run to run.
 * Memory: the fast path's peak scratch (sp_occlude_stats.scratch_bytes),
 * the output point set (emitters + regions, in per-line arenas) and the
 * process's peak resident set.
 */
#include "cli/bench_util.h"
#include "cli/cli.h"

#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#define BUNNY_PATH "/usr/share/glmark2/models/bunny.obj"
#define SAMPLE_STRIDE 8 /* all-pairs on every 8th scanplane at 10^6 points */

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Best wall-clock and best CPU seconds (all threads) of a timed part: on a
 * shared machine the CPU time is the steadier of the two.  cold_cpu: the
 * first repetition, run after the allocator returned its free memory to
 * the kernel (malloc_trim), so that the output lands on fresh pages. */
typedef struct bench_time {
    double wall, cpu, cold_cpu;
} bench_time;

/* One object of a benchmark scene: a bunny (a sphere without the file)
 * or the plate, at (x, 0, z), turned by deg about y. */
typedef struct placed {
    int plate;
    double x, z, deg;
} placed;

typedef struct dense_layout {
    const char *name;
    int n;
    placed obj[4];
} dense_layout;

/* The two scenes: one bunny, and three overlapping bunnies at staggered
 * depths (three times the masks per scanplane), each before a plate. */
static const dense_layout LAYOUTS[2] = {
    {"bunny + plate", 2, {{0, 0, -35, 20}, {1, 0, -55, 0}}},
    {"3 bunnies + plate", 4, {{0, -7, -30, 20}, {0, 1, -42, 70}, {0, 8, -54, -30}, {1, 0, -68, 0}}},
};

static int have_bunny(void)
{
    FILE *f = fopen(BUNNY_PATH, "rb");
    if (f)
        fclose(f);
    return f != NULL;
}

/* The bunny, or without the file a 20 mm sphere of about as many masks per
 * scanplane. */
static sp_status load_bunny(sp_context *ctx, int is_bunny, sp_mesh *m)
{
    if (!is_bunny)
        return sp_mesh_sphere(ctx, 10, 400, 64, m);
    int q = ctx->quiet;
    ctx->quiet = 1; /* the loader's warnings about degenerate faces */
    sp_status st = sp_mesh_load_file(ctx, BUNNY_PATH, m);
    ctx->quiet = q;
    return st;
}

/* Layout lay as dense objects of the built-in scene's display, lights and
 * materials, at `density` points/mm (bunnies 20 mm tall, the plate
 * 30 x 24 x 2 mm). */
static sp_status dense_scene(sp_context *ctx, const dense_layout *lay, double density,
                             int *is_bunny, sp_scene *sc)
{
    sp_status st = sp_scene_default(ctx, sc);
    if (st)
        return st;
    *is_bunny = have_bunny();
    for (int i = 0; i < sc->nobjects; i++) { /* keep names, materials */
        sp_mesh_free(&sc->objects[i].model);
        free(sc->objects[i].anim);
        sc->objects[i].anim = NULL, sc->objects[i].nanim = 0;
        if (i >= lay->n)
            free(sc->objects[i].steps);
    }
    int had = sc->nobjects < lay->n ? sc->nobjects : lay->n;
    sc->nobjects = had, sc->frames = 1;
    sp_object *objs = realloc(sc->objects, (size_t)lay->n * sizeof *objs);
    if (!objs) {
        sp_scene_free(sc);
        return sp_fail(ctx, SP_ERR_NOMEM, "bench: out of memory");
    }
    sc->objects = objs;
    for (int i = had; i < lay->n; i++) { /* like the built-in ones */
        objs[i] = objs[0];
        memset(&objs[i].model, 0, sizeof objs[i].model);
        objs[i].steps = calloc(3, sizeof *objs[i].steps);
        sc->nobjects = i + 1;
        if (!objs[i].steps)
            st = sp_fail(ctx, SP_ERR_NOMEM, "bench: out of memory");
    }
    for (int i = 0; i < lay->n && !st; i++) {
        sp_object *o = &objs[i];
        const placed *p = &lay->obj[i];
        o->representation = SP_REPR_DENSE;
        sp_surface_default(&o->surface);
        o->surface.density_per_mm = density;
        o->nsteps = 3;
        double k = p->plate || !*is_bunny ? 1 : 10; /* bunny.obj is 2 units tall */
        o->steps[0] = (sp_xstep){SP_XS_SCALE, {k, k, k}, 0, 0};
        o->steps[1] = (sp_xstep){SP_XS_ROTATE, {0, 0, 0}, 'y', p->deg};
        o->steps[2] = (sp_xstep){SP_XS_TRANSLATE, {p->x, 0, p->z}, 0, 0};
        snprintf(o->name, sizeof o->name, "%s%d", p->plate ? "plate" : "bunny", i);
        st = p->plate ? sp_mesh_box(ctx, 30, 24, 2, &o->model)
                      : load_bunny(ctx, *is_bunny, &o->model);
    }
    if (st)
        sp_scene_free(sc);
    return st;
}

/* The frame's occlusion input: populated, culled dense points and the masks
 * of both objects. */
static sp_status dense_input(sp_context *ctx, const sp_scene *sc, sp_pointset *pts,
                             sp_maskset *ms)
{
    const sp_display *d = &sc->display;
    int n = sc->nobjects;
    sp_mesh *world = calloc((size_t)n, sizeof *world);
    sp_dense_object *ob = calloc((size_t)n, sizeof *ob);
    sp_dense_plan *plan = NULL;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    memset(pts, 0, sizeof *pts), memset(ms, 0, sizeof *ms);
    sp_status st = world && ob ? SP_OK : sp_fail(ctx, SP_ERR_NOMEM, "bench: out of memory");
    for (int i = 0, base = 0; i < n && !st; i++) {
        st = sp_scene_object_mesh(ctx, sc, i, 0, &world[i]);
        ob[i] = sp_dense_object_of(sc, i, base, &world[i]);
        base += world[i].npolys;
    }
    sp_dense_env env = sp_dense_env_of(sc);
    if (!st && !(st = sp_slice_masks(ctx, d, world, n, &o, ms)) &&
        !(st = sp_pointset_init(pts, d->scanplanes)) &&
        !(st = sp_dense_plan_make(ctx, d, ob, n, ms, &plan)))
        for (int k = 0; k < n && !st; k++)
            st = sp_dense_emit(ctx, d, plan, k, &env, pts, pts, NULL);
    if (!st)
        st = sp_occlude_cull(ctx, d, &o, pts, NULL);
    sp_dense_plan_free(plan);
    for (int i = 0; world && i < n; i++)
        sp_mesh_free(&world[i]);
    free(world);
    free(ob);
    return st;
}

/* Every stride-th line of src (the others empty), regions copied. */
static sp_status sample_lines(const sp_pointset *src, int stride, sp_pointset *out)
{
    sp_status st = sp_pointset_init(out, src->nlines);
    for (int j = 0; j < src->nlines && !st; j += stride)
        for (int i = 0; i < src->lines[j].count && !st; i++)
            st = sp_pointset_add(out, j, &src->lines[j].pts[i]);
    return st;
}

/* Bytes of a point set's emitters and regions. */
static size_t pointset_bytes(const sp_pointset *p)
{
    size_t n = 0;
    for (int j = 0; j < p->nlines; j++) {
        n += (size_t)p->lines[j].cap * sizeof(sp_emitter);
        for (int i = 0; i < p->lines[j].count; i++)
            if (p->lines[j].pts[i].nregions > 0)
                n += (size_t)p->lines[j].pts[i].nregions * sizeof(sp_extent);
    }
    return n;
}

/* One run of sp_occlude_lines (fast or all-pairs) into *out (freed first),
 * its stats in *sto, folded into *t: best wall and CPU seconds, or with
 * cold the CPU seconds of a run after the allocator returned its free
 * memory to the kernel (malloc_trim), so that the output lands on fresh
 * pages.  The other runs have the allocator warm: memory freed by one (the
 * previous output) is reused by the next, as in consecutive frames of a
 * render.  On this VM a first touch of a fresh 4 KiB page costs 7-14 us,
 * which for the ~17 MB output of 10^5 points is ~40 ms, paid alike by both
 * loops (docs/occlude.md "Dense occlusion"). */
static sp_status occlusion_run(sp_context *ctx, const sp_display *d, const sp_pointset *pts,
                               const sp_maskset *ms, int fast, int cold, sp_pointset *out,
                               sp_occlude_stats *sto, bench_time *t)
{
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    o.accelerate = fast;
    sp_pointset_free(out);
    memset(sto, 0, sizeof *sto);
    if (cold)
        malloc_trim(0);
    double t0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    sp_status st = sp_occlude_lines(ctx, d, pts, ms, &o, out, sto);
    double w = clock_s(CLOCK_MONOTONIC) - t0, c = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (st)
        return st;
    if (cold) {
        t->cold_cpu = c;
    } else {
        t->wall = fmin(t->wall, w);
        t->cpu = fmin(t->cpu, c);
    }
    return SP_OK;
}

/* The fast path (on fpts) and the all-pairs loop (on ppts) timed in turns:
 * one cold run each, then `rounds` times fast_reps fast runs and one
 * all-pairs run (seconds each), so that a slow spell of the machine (this
 * VM's speed varies 1.5x from one second to the next) weighs on both; best
 * of each.  Outputs and stats of the last runs in *fout, *pout, *fs, *ps. */
static sp_status time_in_turns(sp_context *ctx, const sp_display *d, const sp_pointset *fpts,
                               const sp_pointset *ppts, const sp_maskset *ms, int rounds,
                               int fast_reps, sp_pointset *fout, sp_pointset *pout,
                               sp_occlude_stats *fs, sp_occlude_stats *ps, bench_time *tf,
                               bench_time *tp)
{
    *tf = *tp = (bench_time){HUGE_VAL, HUGE_VAL, 0};
    sp_status st = occlusion_run(ctx, d, fpts, ms, 1, 1, fout, fs, tf);
    if (!st)
        st = occlusion_run(ctx, d, ppts, ms, 0, 1, pout, ps, tp);
    for (int r = 0; r < rounds && !st; r++) {
        for (int k = 0; k < fast_reps && !st; k++)
            st = occlusion_run(ctx, d, fpts, ms, 1, 0, fout, fs, tf);
        if (!st)
            st = occlusion_run(ctx, d, ppts, ms, 0, 0, pout, ps, tp);
    }
    return st;
}

/* Points entering occlusion at `density`, and the masks. */
static sp_status count_at(sp_context *ctx, const dense_layout *lay, double density,
                          size_t *npts)
{
    sp_scene sc;
    sp_pointset pts;
    sp_maskset ms;
    int bunny;
    sp_status st = dense_scene(ctx, lay, density, &bunny, &sc);
    if (st)
        return st;
    st = dense_input(ctx, &sc, &pts, &ms);
    *npts = sp_pointset_count(&pts);
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
    sp_scene_free(&sc);
    return st;
}

/* One row: layout lay at `density`; all-pairs on every stride-th line
 * (stride 1: the whole frame). */
static int bench_dense_row(sp_context *ctx, const dense_layout *lay, double density, int stride,
                           int rounds)
{
    sp_scene sc;
    sp_pointset pts, fast, pairs, sub, fsub;
    sp_maskset ms;
    sp_occlude_stats sf, sp, ss;
    int bunny, rc = 1;
    memset(&fast, 0, sizeof fast), memset(&pairs, 0, sizeof pairs);
    memset(&sub, 0, sizeof sub), memset(&fsub, 0, sizeof fsub);
    if (dense_scene(ctx, lay, density, &bunny, &sc))
        return sp_cli_error(ctx);
    const sp_display *d = &sc.display;
    bench_time t_fast = {HUGE_VAL, HUGE_VAL, 0}, t_pairs = {0, 0, 0}, t_fsub = {0, 0, 0};
    sp_status st = dense_input(ctx, &sc, &pts, &ms);
    if (stride == 1) { /* the whole frame, in turns */
        if (!st)
            st = time_in_turns(ctx, d, &pts, &pts, &ms, rounds, 3, &fast, &pairs, &sf, &sp,
                               &t_fast, &t_pairs);
    } else { /* the whole frame fast; the sampled lines in turns */
        for (int r = -1; r < rounds && !st; r++)
            st = occlusion_run(ctx, d, &pts, &ms, 1, r < 0, &fast, &sf, &t_fast);
        if (!st && !(st = sample_lines(&pts, stride, &sub)))
            st = time_in_turns(ctx, d, &sub, &sub, &ms, rounds, 3, &fsub, &pairs, &ss, &sp,
                               &t_fsub, &t_pairs);
    }
    if (st) {
        rc = sp_cli_error(ctx);
    } else {
        size_t nm = 0;
        for (int j = 0; j < ms.nlines; j++)
            nm += (size_t)ms.lines[j].count;
        int agree = sp_bench_same_output(&fast, &pairs, stride);
        bench_time f = stride > 1 ? t_fsub : t_fast;
        printf("  %s%s, %5.1f points/mm: %8zu points in, %8zu visible, %.0f masks/scanplane\n",
               lay->name, bunny ? "" : " (spheres: no bunny.obj)", density,
               sp_pointset_count(&pts), sf.points_out, (double)nm / d->scanplanes);
        printf("    fast      %8.1f ms wall, %8.1f ms cpu (%.3g point-mask tests); scratch peak "
               "%.1f MB, output %.1f MB (emitters + regions, per-line arenas)\n",
               1e3 * t_fast.wall, 1e3 * t_fast.cpu, (double)sf.tests, sf.scratch_bytes / 1e6,
               pointset_bytes(&fast) / 1e6);
        if (stride > 1)
            printf("    every %dth scanplane (%zu points): fast %.1f ms wall, %.1f ms cpu\n", stride,
                   sp_pointset_count(&sub), 1e3 * f.wall, 1e3 * f.cpu);
        printf("    all-pairs %8.1f ms wall, %8.1f ms cpu (%.3g tests)%s\n", 1e3 * t_pairs.wall,
               1e3 * t_pairs.cpu, (double)sp.tests, stride > 1 ? " on the same scanplanes" : "");
        printf("    speed-up %.1fx wall, %.1fx cpu; %s\n", t_pairs.wall / f.wall,
               t_pairs.cpu / f.cpu, agree ? "outputs identical" : "OUTPUTS DIFFER");
        printf("    cold (output on fresh pages): fast %.1f ms cpu, all-pairs %.1f ms cpu: %.1fx\n",
               1e3 * f.cold_cpu, 1e3 * t_pairs.cold_cpu, t_pairs.cold_cpu / f.cold_cpu);
        rc = agree ? 0 : 1;
    }
    sp_pointset_free(&pts), sp_pointset_free(&fast), sp_pointset_free(&pairs);
    sp_pointset_free(&sub), sp_pointset_free(&fsub);
    sp_maskset_free(&ms);
    sp_scene_free(&sc);
    return rc;
}

int sp_bench_occlusion_dense(sp_context *ctx, int quick, int large)
{
    /* (layout, points entering occlusion); quick: a tenth of the points */
    static const struct { int layout; double points; } rows[3] = {{0, 1e5}, {1, 1e5}, {0, 1e6}};
    int rounds = quick ? 1 : 5;
    printf("\ndense occlusion (stages 5-7 of one Mark I frame, fast vs all-pairs, %d threads, in "
           "turns: best of %d round%s of 3 fast runs and one all-pairs run, allocator warm, after "
           "one cold run each):\n",
           sp_context_threads(ctx), rounds, rounds > 1 ? "s" : "");
    /* Freed output memory stays with the allocator between repetitions
     * (occlusion_run), restored to glibc's defaults at the end. */
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    int rc = 0;
    for (int k = 0; k < 3 && !(rc & 2); k++) {
        const dense_layout *lay = &LAYOUTS[rows[k].layout];
        size_t n10;
        if (count_at(ctx, lay, 10, &n10)) {
            rc |= 2 | sp_cli_error(ctx);
            continue;
        }
        if (!n10) {
            printf("  %s: no dense points at 10 points/mm\n", lay->name);
            rc |= 3;
            continue;
        }
        /* the count is proportional to the density (even spacing) */
        double density = 10.0 * (quick ? rows[k].points / 10 : rows[k].points) / (double)n10;
        int stride = rows[k].points > 5e5 && !large ? SAMPLE_STRIDE : 1;
        rc |= bench_dense_row(ctx, lay, density, stride, rounds);
        fflush(stdout);
    }
    mallopt(M_MMAP_THRESHOLD, 128 << 10);
    mallopt(M_TRIM_THRESHOLD, 128 << 10);
    malloc_trim(0);
    struct rusage ru;
    if (!getrusage(RUSAGE_SELF, &ru))
        printf("  process peak resident set so far: %.0f MB\n", ru.ru_maxrss / 1024.0);
    return rc ? 1 : 0;
}
