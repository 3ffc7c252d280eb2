/* test_occlude_cloud.c -- point clouds through the occlusion stage
 * (src/occlude/occlude_cloud.c): each vertex on its nearest scanplane with
 * its amplitude, its visible regions against the shadow of an occluding
 * plate computed here in closed form, phases kept from frame to frame,
 * and a cloud that hides nothing. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

enum { NPTS = 200 };
static double P[NPTS][4]; /* x y z intensity */

/* A cloud in a 20 x 40 x 10 mm box around z = -30: some points above and
 * below the 25.6 mm Mark I stack. */
static void make_cloud(const char *path)
{
    unsigned long long seed = 5;
    FILE *f = fopen(path, "w");
    for (int i = 0; i < NPTS; i++) {
        P[i][0] = (sp_test_rand(&seed) - 0.5) * 20;
        P[i][1] = (sp_test_rand(&seed) - 0.5) * 40;
        P[i][2] = -30 + (sp_test_rand(&seed) - 0.5) * 10;
        P[i][3] = 1 + (i % 7);
        fprintf(f, "%.17g %.17g %.17g %.17g\n", P[i][0], P[i][1], P[i][2], P[i][3]);
    }
    fclose(f);
}

/* The scene: the cloud behind a 6 mm wide plate at z = -15 spanning every
 * scanplane, Mark I with the seed's rule (the plate's shadow is then the
 * whole story: visible regions are the hologram minus the shadow). */
static int load(const char *extra, sp_scene *sc)
{
    char text[1024];
    snprintf(text, sizeof text,
             "display: {preset: mark1-seed}\n%s"
             "objects:\n  - name: cloud\n    model: occ_cloud.xyz\n    representation: points\n"
             "%s  - name: plate\n    model: {shape: plate, size: [6, 40]}\n"
             "    transform: [{translate: [0, 0, -15]}]\n",
             extra ? "animation: {frames: 2}\n" : "", extra ? extra : "");
    sp_test_write("occ_cloud.yaml", text);
    int ok = sp_scene_load(&ctx, "occ_cloud.yaml", sc) == SP_OK;
    if (!ok)
        fprintf(stderr, "%s\n", ctx.error);
    return ok;
}

/* Shadow of the segment x in [-3, 3] at z = -15 seen from (px, pz) on the
 * line z = 0: the projections of its two ends. */
static void shadow(double px, double pz, double *s0, double *s1)
{
    double a = px + (-3 - px) * (-pz) / (-15 - pz), b = px + (3 - px) * (-pz) / (-15 - pz);
    *s0 = fmin(a, b);
    *s1 = fmax(a, b);
}

TEST(cloud_points_are_placed_and_occluded)
{
    make_cloud("occ_cloud.xyz");
    sp_scene sc;
    if (!load(NULL, &sc)) {
        CHECK(0);
        return;
    }
    const sp_display *d = &sc.display;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    o.amplitude = 0.5;
    sp_pointset ps;
    sp_occlude_stats st;
    CHECK(sp_occlude_scene(&ctx, &sc, NULL, 0, &o, &ps, &st) == SP_OK);
    double half = 0.5 * d->scanplanes * d->scanplane_spacing_mm, lo, hi;
    sp_display_extent(d, &lo, &hi);
    int in_stack = 0;
    for (int i = 0; i < NPTS; i++)
        in_stack += fabs(P[i][1]) < half;
    CHECK_MSG(st.points_cloud == (size_t)in_stack && in_stack > 50 && in_stack < NPTS,
              "%zu cloud points, %d in the stack", st.points_cloud, in_stack);
    int found = 0, bad_amp = 0, bad_regions = 0;
    for (int i = 0; i < NPTS; i++) {
        if (!(fabs(P[i][1]) < half))
            continue;
        /* the nearest scanplane, from the convention y_j = ((M-1)/2 - j) s */
        int j = (int)floor(((d->scanplanes - 1) / 2.0 - P[i][1] / d->scanplane_spacing_mm) + 0.5);
        const sp_line *l = &ps.lines[j];
        for (int k = 0; k < l->count; k++) {
            const sp_emitter *e = &l->pts[k];
            if (e->object != 0 || e->x != P[i][0] || e->z != P[i][2])
                continue;
            found++;
            bad_amp += fabs(e->amplitude - 0.5 * sqrt(P[i][3] / 7.0)) > 1e-12;
            CHECK_NEAR(e->y, sp_display_scanplane_y(d, j), 1e-12);
            double s0, s1;
            shadow(e->x, e->z, &s0, &s1);
            /* visible = [lo, hi] minus [s0, s1], the shadow inside the hologram */
            int want = (s0 > lo) + (s1 < hi);
            int ok = e->nregions == want;
            if (ok && s0 > lo)
                ok = fabs(e->regions[0].start - lo) < 1e-9 && fabs(e->regions[0].end - s0) < 1e-9;
            if (ok && s1 < hi)
                ok = fabs(e->regions[want - 1].start - s1) < 1e-9 &&
                     fabs(e->regions[want - 1].end - hi) < 1e-9;
            bad_regions += !ok;
        }
    }
    CHECK_MSG(found == in_stack, "%d of %d cloud points found on their scanplane", found,
              in_stack);
    CHECK(bad_amp == 0);
    CHECK_MSG(bad_regions == 0, "%d points with regions other than the closed form", bad_regions);
    /* the whole pipeline takes it: fringe and point file */
    float *fr = malloc((size_t)d->scanplanes * d->samples * sizeof *fr);
    CHECK(sp_fringe_frame(&ctx, d, &ps, fr) == SP_OK);
    double energy = 0;
    for (size_t i = 0; i < (size_t)d->scanplanes * d->samples; i += 97)
        energy += fr[i] * fr[i];
    CHECK(energy > 0);
    free(fr);
    CHECK(sp_hiro_write(&ctx, "occ_cloud.hiro", &ps, 0) == SP_OK);
    sp_pointset back;
    CHECK(sp_hiro_read(&ctx, "occ_cloud.hiro", &back) == SP_OK);
    CHECK(sp_pointset_count(&back) == sp_pointset_count(&ps));
    sp_pointset_free(&back);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

TEST(phases_stay_from_frame_to_frame)
{
    make_cloud("occ_cloud.xyz");
    sp_scene sc;
    if (!load("    animate: [{translate: [0.5, 0, 0]}]\n", &sc)) {
        CHECK(0);
        return;
    }
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_pointset f0, f1;
    CHECK(sp_occlude_scene(&ctx, &sc, NULL, 0, &o, &f0, NULL) == SP_OK);
    CHECK(sp_occlude_scene(&ctx, &sc, NULL, 1, &o, &f1, NULL) == SP_OK);
    int matched = 0, same = 0, distinct = 0;
    double first = -1;
    for (int j = 0; j < f0.nlines; j++)
        for (int a = 0; a < f0.lines[j].count; a++) {
            const sp_emitter *e = &f0.lines[j].pts[a];
            if (e->object != 0)
                continue;
            if (first < 0)
                first = e->phase;
            distinct += e->phase != first;
            for (int b = 0; b < f1.lines[j].count; b++) {
                const sp_emitter *g = &f1.lines[j].pts[b];
                if (g->object == 0 && fabs(g->x - (e->x + 0.5)) < 1e-12 && g->z == e->z) {
                    matched++;
                    same += g->phase == e->phase;
                }
            }
        }
    CHECK(matched > 50 && same == matched);
    CHECK(distinct > 0); /* random, not all equal */
    sp_pointset_free(&f0);
    sp_pointset_free(&f1);
    sp_scene_free(&sc);
}

/* A cloud in front of a cube hides none of the cube's points: the cube's
 * emitters are the same with and without it. */
TEST(cloud_hides_nothing)
{
    sp_test_write("occ_front.xyz", "0 0 -12\n1 1 -12\n-1 -1 -12\n0.5 -0.5 -12\n");
    const char *with = "display: {preset: mark1-seed}\nobjects:\n"
                       "  - {model: {shape: cube, size: 8}, transform: [{translate: [0, 0, -30]}]}\n"
                       "  - {model: occ_front.xyz, representation: points}\n";
    const char *without = "display: {preset: mark1-seed}\nobjects:\n"
                          "  - {model: {shape: cube, size: 8}, transform: [{translate: [0, 0, -30]}]}\n";
    sp_pointset ps[2];
    for (int k = 0; k < 2; k++) {
        sp_test_write("occ_front.yaml", k ? without : with);
        sp_scene sc;
        CHECK(sp_scene_load(&ctx, "occ_front.yaml", &sc) == SP_OK);
        CHECK(sp_occlude_scene(&ctx, &sc, NULL, 0, NULL, &ps[k], NULL) == SP_OK);
        sp_scene_free(&sc);
    }
    int cube0 = 0, cube1 = 0, differ = 0;
    for (int j = 0; j < ps[0].nlines; j++) {
        int b = 0;
        for (int a = 0; a < ps[0].lines[j].count; a++) {
            const sp_emitter *e = &ps[0].lines[j].pts[a];
            if (e->object != 0)
                continue;
            cube0++;
            const sp_emitter *g = b < ps[1].lines[j].count ? &ps[1].lines[j].pts[b++] : NULL;
            if (!g || g->x != e->x || g->z != e->z || g->nregions != e->nregions)
                differ++;
        }
        cube1 += ps[1].lines[j].count;
    }
    CHECK(cube0 == cube1 && cube0 > 0 && differ == 0);
    sp_pointset_free(&ps[0]);
    sp_pointset_free(&ps[1]);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(cloud_points_are_placed_and_occluded);
    RUN(phases_stay_from_frame_to_frame);
    RUN(cloud_hides_nothing);
    return sp_test_summary();
}
