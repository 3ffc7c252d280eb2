/*
 * test_stream_occlude.c -- a frame's visible points computed band by band
 * (sp_occlude_opts.scanplane_first / scanplane_count) are the points of the
 * whole frame, exactly: every field of every emitter and every region
 * bit for bit, and the statistics add up to the whole frame's.  Scenes:
 * the tumbling cubes (wireframe), the example scenes of the other
 * representations (dense bunny, point-cloud bunny) when glmark2-data's
 * bunny is installed, on a small display so that the test is quick.
 * Bands of 1, 5 and 7 lines (uneven, so that band edges fall everywhere),
 * and 1 and 2 threads.
 */
#include "harness.h"
#include "scanplane.h"

#include <string.h>

/* 1 when the two emitters are identical (every field, regions bit for
 * bit). */
static int same_emitter(const sp_emitter *a, const sp_emitter *b)
{
    if (memcmp(&a->x, &b->x, sizeof a->x) || memcmp(&a->z, &b->z, sizeof a->z) ||
        memcmp(&a->amplitude, &b->amplitude, sizeof a->amplitude) ||
        memcmp(&a->phase, &b->phase, sizeof a->phase) || a->amp.kind != b->amp.kind ||
        a->nregions != b->nregions || a->polygon[0] != b->polygon[0] ||
        a->polygon[1] != b->polygon[1] || a->object != b->object || a->kind != b->kind ||
        a->nx != b->nx || a->ny != b->ny || a->nz != b->nz || a->y != b->y)
        return 0;
    if (a->amp.kind == SP_AMP_LINEAR && a->amp.a_end != b->amp.a_end)
        return 0;
    if (a->amp.kind == SP_AMP_KNOTS &&
        (a->amp.nknots != b->amp.nknots ||
         memcmp(a->amp.knots, b->amp.knots, sizeof(double) * (size_t)a->amp.nknots)))
        return 0;
    return a->nregions <= 0 ||
           !memcmp(a->regions, b->regions, sizeof(sp_extent) * (size_t)a->nregions);
}

/* The frame band by band against the whole frame. */
static void check_bands(const char *what, const sp_scene *sc, const sp_display *d, int band,
                        int threads)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    ctx.threads = threads;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_pointset whole;
    sp_occlude_stats sw;
    sp_status s = sp_occlude_scene(&ctx, sc, d, 0, &o, &whole, &sw);
    CHECK_MSG(s == SP_OK, "%s: %s", what, ctx.error);
    if (s)
        return;
    CHECK_MSG(sp_pointset_count(&whole) > 0, "%s: the frame shows nothing", what);
    size_t culled = 0, dropped = 0, out = 0, edges = 0, dense = 0, cloud = 0, masks = 0;
    int same = 1, bands = 0;
    for (int j0 = 0; j0 < d->scanplanes && same; j0 += band, bands++) {
        sp_occlude_opts ob = o;
        ob.scanplane_first = j0;
        ob.scanplane_count = band;
        sp_pointset part;
        sp_occlude_stats sb;
        s = sp_occlude_scene(&ctx, sc, d, 0, &ob, &part, &sb);
        CHECK_MSG(s == SP_OK, "%s: band at %d: %s", what, j0, ctx.error);
        if (s)
            break;
        for (int j = 0; j < d->scanplanes && same; j++) {
            int inside = j >= j0 && j < j0 + band;
            const sp_line *a = &part.lines[j], *w = &whole.lines[j];
            if (!inside) {
                CHECK_MSG(a->count == 0, "%s: band %d..%d has points on line %d", what, j0,
                          j0 + band - 1, j);
                same = a->count == 0;
                continue;
            }
            CHECK_MSG(a->count == w->count, "%s: line %d: %d points in the band, %d in the "
                      "frame (band %d, %d threads)", what, j, a->count, w->count, band, threads);
            same = a->count == w->count;
            for (int i = 0; same && i < a->count; i++) {
                same = same_emitter(&a->pts[i], &w->pts[i]);
                CHECK_MSG(same, "%s: line %d point %d differs (band %d, %d threads)", what, j,
                          i, band, threads);
            }
        }
        culled += sb.points_culled, dropped += sb.points_dropped, out += sb.points_out;
        edges += sb.points_edges, dense += sb.points_dense, cloud += sb.points_cloud;
        masks += sb.masks;
        sp_pointset_free(&part);
    }
    if (same) {
        CHECK_MSG(out == sw.points_out && culled == sw.points_culled &&
                      dropped == sw.points_dropped && edges == sw.points_edges &&
                      dense == sw.points_dense && cloud == sw.points_cloud && masks == sw.masks,
                  "%s: band statistics do not add up to the frame's", what);
        printf("  %s: %zu points, %d bands of %d lines, %d threads: identical\n", what,
               sp_pointset_count(&whole), bands, band, threads);
    }
    sp_pointset_free(&whole);
}

/* A small display: fast, and lines enough for uneven bands. */
static void small_display(sp_display *d, int lines)
{
    sp_display_default(d);
    d->scanplanes = lines;
    d->samples = 4096;
    d->scanplane_spacing_mm = 25.6 / lines;
    d->reference_angle_deg = sp_display_centred_reference_deg(d);
}

TEST(cubes)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_scene sc;
    CHECK(sp_scene_default(&ctx, &sc) == SP_OK);
    sp_display d;
    small_display(&d, 23);
    int bands[] = {1, 5, 7};
    for (int b = 0; b < 3; b++)
        check_bands("tumbling cubes", &sc, &d, bands[b], b == 1 ? 2 : 1);
    sp_scene_free(&sc);
}

/* An example scene file, or a skip note when its model is not installed. */
static void example(const char *file, int lines)
{
    char path[4096];
    sp_test_path(path, sizeof path, "SP_SOURCE_DIR", file);
    FILE *f = fopen("/usr/share/glmark2/models/bunny.obj", "rb");
    if (!f) {
        printf("  %s: skipped (glmark2-data is not installed)\n", file);
        return;
    }
    fclose(f);
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    sp_scene sc;
    sp_status s = sp_scene_load(&ctx, path, &sc);
    CHECK_MSG(s == SP_OK, "%s: %s", file, ctx.error);
    if (s)
        return;
    sp_display d;
    small_display(&d, lines);
    d.samples = sc.display.samples < 8192 ? sc.display.samples : 8192;
    check_bands(file, &sc, &d, 5, 2);
    check_bands(file, &sc, &d, 7, 1);
    sp_scene_free(&sc);
}

TEST(examples)
{
    example("examples/bunny_dense.yaml", 24);
    example("examples/bunny_points.yaml", 24);
    example("examples/bunny.yaml", 17);
}

/* Bands past the display or of no lines hold nothing; a negative band is
 * refused by name. */
TEST(edges)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    sp_scene sc;
    CHECK(sp_scene_default(&ctx, &sc) == SP_OK);
    sp_display d;
    small_display(&d, 16);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    o.scanplane_first = 16;
    o.scanplane_count = 4;
    sp_pointset ps;
    CHECK(sp_occlude_scene(&ctx, &sc, &d, 0, &o, &ps, NULL) == SP_OK);
    CHECK(sp_pointset_count(&ps) == 0 && ps.nlines == 16);
    sp_pointset_free(&ps);
    int j0, j1;
    sp_occlude_band(&d, &o, &j0, &j1);
    CHECK(j0 > j1);
    o.scanplane_first = 14;
    sp_occlude_band(&d, &o, &j0, &j1);
    CHECK(j0 == 14 && j1 == 15);
    o.scanplane_first = -1;
    CHECK(sp_occlude_scene(&ctx, &sc, &d, 0, &o, &ps, NULL) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "band of scanplanes") != NULL);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

int main(void)
{
    RUN(cubes);
    RUN(examples);
    RUN(edges);
    return sp_test_summary();
}
