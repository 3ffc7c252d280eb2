/*
 * cmd_bench_occlude.c -- the occlusion part of `scanplane bench`: time of
 * the seven OccFilt stages and points / masks per scanplane, for
 *   - the tumbling cubes (sp_scene_default, frame 0),
 *   - the Stanford bunny in wireframe (glmark2-data's bunny.obj, scaled to
 *     20 mm and placed 40 mm behind the hologram; skipped if missing),
 *   - a procedural scene of 120 boxes (720 polygons, several thousand
 *     points: the size of the seed's Enterprise).
 * Stages 1-4 (slicing) are timed once; stages 5-7 (occlusion) with the
 * fast hierarchical path (occlude_fast.c) and with the plain all-pairs
 * loop, which must agree (same points, regions within 1e-9 mm);
 * the ratio of their times is printed.  A first untimed run warms the
 * thread pool.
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

int sp_bench_same_output(const sp_pointset *a, const sp_pointset *b, int stride)
{
    if (a->nlines != b->nlines)
        return 0;
    for (int j = 0; j < a->nlines; j += stride) {
        const sp_line *x = &a->lines[j], *y = &b->lines[j];
        if (x->count != y->count)
            return 0;
        for (int i = 0; i < x->count; i++) {
            const sp_emitter *e = &x->pts[i], *f = &y->pts[i];
            if (e->x != f->x || e->z != f->z || e->nregions != f->nregions)
                return 0;
            for (int r = 0; r < e->nregions; r++)
                if (fabs(e->regions[r].start - f->regions[r].start) > 1e-9 ||
                    fabs(e->regions[r].end - f->regions[r].end) > 1e-9)
                    return 0;
        }
    }
    return 1;
}

/* Best of `reps` runs of stages 5-7 (seconds); output of the last in *out. */
static sp_status timed_occlusion(sp_context *ctx, const sp_display *d, const sp_pointset *pts,
                                 const sp_maskset *ms, const sp_occlude_opts *o, int reps,
                                 sp_pointset *out, sp_occlude_stats *st, double *best)
{
    *best = HUGE_VAL;
    memset(out, 0, sizeof *out);
    for (int r = 0; r < reps; r++) {
        sp_pointset_free(out);
        memset(st, 0, sizeof *st);
        double t0 = now_s();
        sp_status s = sp_occlude_lines(ctx, d, pts, ms, o, out, st);
        double t = now_s() - t0;
        if (s)
            return s;
        if (t < *best)
            *best = t;
    }
    return SP_OK;
}

static int bench_one(sp_context *ctx, const char *name, const sp_display *d,
                     const sp_mesh *m, int n, int quick)
{
    sp_occlude_opts fast, plain;
    sp_occlude_opts_default(&fast);
    plain = fast;
    plain.accelerate = 0;
    sp_pointset pts, a, b;
    sp_maskset ms;
    sp_occlude_stats s0, sa, sb;
    memset(&s0, 0, sizeof s0);
    memset(&ms, 0, sizeof ms);
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    double ta = 0, tb = 0, t0 = now_s();
    int reps = quick ? 1 : 3, npolys = 0, rc = 1, failed = 1;
    for (int i = 0; i < n; i++)
        npolys += m[i].npolys;
    /* stages 1-4, timed once */
    if (sp_slice_points(ctx, d, m, n, &fast, &pts, &s0))
        return sp_cli_error(ctx);
    if (sp_occlude_cull(ctx, d, &fast, &pts, &s0) || sp_slice_masks(ctx, d, m, n, &fast, &ms))
        goto done;
    double tslice = now_s() - t0;
    size_t nm = 0;
    for (int j = 0; j < ms.nlines; j++)
        nm += (size_t)ms.lines[j].count;
    if (timed_occlusion(ctx, d, &pts, &ms, &fast, reps, &a, &sa, &ta) ||
        timed_occlusion(ctx, d, &pts, &ms, &plain, quick ? 1 : 2, &b, &sb, &tb))
        goto done;
    failed = 0;
    int agree = sp_bench_same_output(&a, &b, 1);
    double lines = d->scanplanes;
    printf("  %-16s %6d polygons  %7.1f points/scanplane (%7.1f visible)  %6.1f masks/scanplane"
           "  slicing (stages 1-4) %7.2f ms\n",
           name, npolys, sp_pointset_count(&pts) / lines, sa.points_out / lines, nm / lines,
           1e3 * tslice);
    printf("  %-16s occlusion (stages 5-7): fast %8.2f ms (%.3g point-mask tests)"
           "  all-pairs %8.2f ms (%.3g tests)  speed-up %.2fx  %s\n",
           "", 1e3 * ta, (double)sa.tests, 1e3 * tb, (double)sb.tests, tb / ta,
           agree ? "outputs agree" : "OUTPUTS DIFFER");
    rc = agree ? 0 : 1;
done:
    if (failed)
        rc = sp_cli_error(ctx);
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
    sp_pointset_free(&a);
    sp_pointset_free(&b);
    return rc;
}

/* Scale and place a mesh: bounding-box height -> h mm, centre -> c. */
static void place(sp_mesh *m, double h, sp_vec3 c)
{
    sp_vec3 lo = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 p = m->vert[v];
        lo.x = fmin(lo.x, p.x), lo.y = fmin(lo.y, p.y), lo.z = fmin(lo.z, p.z);
        hi.x = fmax(hi.x, p.x), hi.y = fmax(hi.y, p.y), hi.z = fmax(hi.z, p.z);
    }
    double s = hi.y > lo.y ? h / (hi.y - lo.y) : 1;
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 *p = &m->vert[v];
        p->x = c.x + s * (p->x - 0.5 * (lo.x + hi.x));
        p->y = c.y + s * (p->y - 0.5 * (lo.y + hi.y));
        p->z = c.z + s * (p->z - 0.5 * (lo.z + hi.z));
    }
}

static double lcg(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* Boxes at seeded random positions, sizes and orientations. */
static sp_status make_boxes(sp_context *ctx, int n, sp_mesh *m)
{
    unsigned long long s = 12345;
    for (int i = 0; i < n; i++) {
        double w = 1 + 2.5 * lcg(&s), h = 1 + 2.5 * lcg(&s), dp = 1 + 2.5 * lcg(&s);
        sp_status st = sp_mesh_box(ctx, w, h, dp, &m[i]);
        if (st)
            return st;
        double ay = 2 * M_PI * lcg(&s), ax = 2 * M_PI * lcg(&s);
        sp_vec3 c = {-13 + 26 * lcg(&s), -11 + 22 * lcg(&s), -25 - 40 * lcg(&s)};
        for (int v = 0; v < m[i].nverts; v++) {
            sp_vec3 p = m[i].vert[v];
            sp_vec3 a = {p.x, p.y * cos(ax) - p.z * sin(ax), p.y * sin(ax) + p.z * cos(ax)};
            sp_vec3 b = {a.x * cos(ay) + a.z * sin(ay), a.y, -a.x * sin(ay) + a.z * cos(ay)};
            m[i].vert[v] = (sp_vec3){c.x + b.x, c.y + b.y, c.z + b.z};
        }
    }
    return SP_OK;
}

int sp_bench_occlusion(sp_context *ctx, int quick, int large)
{
    sp_display d;
    sp_display_default(&d);
    int rc = 0;
    printf("\nocclusion (OccFilt, %d scanplanes, %d threads, %s timing):\n", d.scanplanes,
           sp_context_threads(ctx), quick ? "single-run" : "best-of-3");

    sp_scene sc;
    sp_pointset warm;
    sp_mesh cube;
    if (sp_mesh_box(ctx, 4, 4, 4, &cube))
        return sp_cli_error(ctx);
    place(&cube, 4, (sp_vec3){0, 0, -30});
    if (sp_occlude_meshes(ctx, &d, &cube, 1, NULL, &warm, NULL))
        return sp_cli_error(ctx);
    sp_pointset_free(&warm);
    sp_mesh_free(&cube);
    if (sp_scene_default(ctx, &sc))
        return sp_cli_error(ctx);
    sp_mesh *m = calloc((size_t)sc.nobjects, sizeof *m);
    sp_status st = m ? SP_OK : sp_fail(ctx, SP_ERR_NOMEM, "bench: out of memory");
    for (int i = 0; i < sc.nobjects && !st; i++)
        st = sp_scene_object_mesh(ctx, &sc, i, 0, &m[i]);
    if (!st)
        rc |= bench_one(ctx, "tumbling cubes", &sc.display, m, sc.nobjects, quick);
    for (int i = 0; m && i < sc.nobjects; i++)
        sp_mesh_free(&m[i]);
    free(m);
    sp_scene_free(&sc);
    if (st)
        return sp_cli_error(ctx);

    FILE *f = fopen(BUNNY_PATH, "rb");
    if (!f) {
        printf("  %-16s skipped: %s not found (package glmark2-data)\n", "bunny", BUNNY_PATH);
    } else {
        fclose(f);
        sp_mesh bunny;
        int q = ctx->quiet;
        ctx->quiet = 1; /* the loader's warnings about degenerate faces */
        st = sp_mesh_load_file(ctx, BUNNY_PATH, &bunny);
        ctx->quiet = q;
        if (st)
            return sp_cli_error(ctx);
        place(&bunny, 20.0, (sp_vec3){0, 0, -40});
        rc |= bench_one(ctx, "bunny wireframe", &d, &bunny, 1, quick);
        sp_mesh_free(&bunny);
    }

    int nb = 120;
    sp_mesh *boxes = calloc((size_t)nb, sizeof *boxes);
    if (!boxes)
        return sp_cli_error(ctx);
    st = make_boxes(ctx, nb, boxes);
    if (!st)
        rc |= bench_one(ctx, "120 boxes", &d, boxes, nb, quick);
    for (int i = 0; i < nb; i++)
        sp_mesh_free(&boxes[i]);
    free(boxes);
    if (st)
        return sp_cli_error(ctx);
    fflush(stdout);
    return rc | sp_bench_occlusion_dense(ctx, quick, large);
}
