/*
 * test_occlude_full.c -- full tier: OccFilt on the 69,666-triangle Stanford
 * bunny (examples/bunny.yaml, model from Debian's glmark2-data) against the
 * brute-force oracle of occ_scenes.h on a spread of scanplanes: for sampled
 * points and hologram samples, the segment from the point to (x, 0) meets
 * a face's cross-section exactly when the run extents say "hidden", except
 * within CMP_TOL of an extent's end.  Dropped points must be hidden from
 * every sample judged.
 */
#include "harness.h"
#include "occ_scenes.h"
#include "scanplane.h"

#define CMP_TOL 1e-5 /* mm */
#define MAXSEG 8192

TEST(bunny_matches_brute_force)
{
    char path[4096];
    FILE *probe = fopen("/usr/share/glmark2/models/bunny.obj", "rb");
    if (!probe) {
        printf("  skip: /usr/share/glmark2/models/bunny.obj missing (glmark2-data)\n");
        return;
    }
    fclose(probe);
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    sp_scene sc;
    sp_mesh m;
    CHECK(sp_scene_load(&ctx, sp_test_path(path, sizeof path, "SP_SOURCE_DIR",
                                           "examples/bunny.yaml"), &sc) == SP_OK);
    CHECK(sp_scene_object_mesh(&ctx, &sc, 0, 0, &m) == SP_OK);
    const sp_display *d = &sc.display;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_pointset pts, out;
    sp_maskset ms;
    CHECK(sp_slice_points(&ctx, d, &m, 1, &o, &pts, NULL) == SP_OK);
    CHECK(sp_occlude_cull(&ctx, d, &o, &pts, NULL) == SP_OK);
    CHECK(sp_slice_masks(&ctx, d, &m, 1, &o, &ms) == SP_OK);
    CHECK(sp_occlude_lines(&ctx, d, &pts, &ms, &o, &out, NULL) == SP_OK);
    static occ_seg seg[MAXSEG];
    unsigned long long seed = 69666;
    long judged = 0, mismatches = 0, visible = 0, dropped = 0;
    double h0, h1;
    sp_display_extent(d, &h0, &h1);
    for (int j = 4; j < d->scanplanes; j += 10) {
        int ns = occ_sections(&m, 1, sp_display_scanplane_y(d, j), seg, MAXSEG);
        CHECK(ns < MAXSEG);
        const sp_line *in = &pts.lines[j], *ol = &out.lines[j];
        int oi = 0;
        for (int i = 0; i < in->count; i++) {
            const sp_emitter *e = &in->pts[i];
            const sp_emitter *v =
                oi < ol->count && occ_same_point(e, &ol->pts[oi]) ? &ol->pts[oi++] : NULL;
            if (i % 4)
                continue; /* a quarter of the points keeps the tier short */
            visible += v != NULL;
            dropped += v == NULL;
            for (int s = 0; s < 32; s++) {
                double x = h0 + (h1 - h0) * sp_test_rand(&seed), dist = HUGE_VAL;
                int lib = v ? occ_in_regions(v, x, &dist) : 0;
                if (dist < CMP_TOL)
                    continue;
                int bf = !occ_blocked(seg, ns, e->x, e->z, x, e->polygon[0], e->polygon[1]);
                judged++;
                if (lib != bf && mismatches++ < 5)
                    fprintf(stderr, "line %d point (%.9g, %.9g) x %.9g: lib %d brute %d\n", j,
                            e->x, e->z, x, lib, bf);
            }
        }
        CHECK(oi == ol->count);
    }
    printf("  bunny: %ld points judged visible, %ld dropped, %ld samples, %ld disagree\n",
           visible, dropped, judged, mismatches);
    CHECK(judged > 10000 && visible > 100 && dropped > 100);
    CHECK_MSG(mismatches == 0, "%ld of %ld samples disagree", mismatches, judged);
    sp_pointset_free(&pts);
    sp_pointset_free(&out);
    sp_maskset_free(&ms);
    sp_mesh_free(&m);
    sp_scene_free(&sc);
}

int main(void)
{
    RUN(bunny_matches_brute_force);
    return sp_test_summary();
}
