/*
 * test_facet_scene.c -- microfacet surfaces in scenes, end to end (scene
 * file -> occlusion with facets -> fringe -> the viewer):
 *   - `facets:` keys parse into the object (lengths in um), errors located;
 *   - every face ∩ scanplane segment is tiled: the facets of a plate cover
 *     its width in every scanplane it crosses, and lie near its plane;
 *   - each facet's phase and tilt are the incident wave's at its ends, for
 *     a directional and for a point light, and its amplitude the specular
 *     coefficient times the cosine of incidence times its length in um;
 *   - facets too small for the frame are refused before tiling, naming the
 *     object;
 *   - a smooth plate (zero angle spread) lit obliquely sends its light
 *     toward the mirror direction only (energy in the eye against eye
 *     position, sp_view_render);
 *   - (the rough plate's lobe widening: test_facet_scene_full.c);
 *   - a microfacet object still occludes: a wireframe square behind it is
 *     shadowed where the plate covers it.
 */
#include "facet_plate_util.h"

TEST(facets_key_parses_and_errors_are_located)
{
    sp_scene sc;
    char buf[2048];
    CHECK(load_text(plate_scene(buf, sizeof buf, "{gaussian_deg: 3}", 0.1), &sc) == SP_OK);
    CHECK(sc.nobjects == 1 && sc.objects[0].representation == SP_REPR_MICROFACET);
    CHECK(sc.objects[0].facets.length == SP_FLEN_UNIFORM && sc.objects[0].facets.len_lo == 2 &&
          sc.objects[0].facets.len_hi == 12 && sc.objects[0].facets.angle == SP_FANG_GAUSSIAN &&
          fabs(sc.objects[0].facets.ang_sigma - 3 * M_PI / 180) < 1e-15 &&
          sc.objects[0].facets.seed == 7);
    sp_scene_free(&sc);
    CHECK(load_text("objects:\n  - model: {shape: cube}\n    facets: {angle: {beckmann5: true}}\n", &sc) ==
          SP_ERR_PARSE);
    CHECK(strstr(ctx_.error, "facet_scene.yaml:3:14") && strstr(ctx_.error, "microfacet"));
    CHECK(load_text("objects:\n  - model: {shape: cube}\n    representation: microfacet\n"
                    "    facets: {angle: {gaussian: 3}}\n", &sc) == SP_ERR_PARSE);
    CHECK(strstr(ctx_.error, "facet_scene.yaml:4:") && strstr(ctx_.error, "gaussian_deg"));
    CHECK(load_text("objects:\n  - model: {shape: cube}\n    representation: microfacet\n"
                    "    facet: {angle: {beckmann5: true}}\n", &sc) == SP_ERR_PARSE);
    CHECK(strstr(ctx_.error, "did you mean 'facets'"));
    /* no facets: the defaults (uniform 1-16 um, uniform +-90 deg) */
    CHECK(load_text("objects:\n  - model: {shape: cube}\n    representation: microfacet\n", &sc) == SP_OK);
    CHECK(sc.objects[0].facets.len_hi == 16 && sc.objects[0].facets.angle == SP_FANG_UNIFORM);
    sp_scene_free(&sc);
}

TEST(every_segment_is_tiled_and_lit)
{
    sp_scene sc;
    sp_pointset ps;
    CHECK(facets_of("{gaussian_deg: 3}", 0.1, &sc, &ps) == SP_OK);
    double k = sp_display_k(&sc.display);
    double lx = 0.1 / sqrt(1.01), lz = 1 / sqrt(1.01);
    for (int j = 0; j < 3; j++) {
        const sp_line *l = &ps.lines[j];
        CHECK(l->count > 500);
        double covered = 0, zdev = 0;
        for (int i = 0; i < l->count; i++) {
            const sp_emitter *e = &l->pts[i];
            CHECK(e->kind == SP_EMIT_FACET && e->object == 0 && e->polygon[0] == 0);
            covered += fabs(e->x2 - e->x);
            zdev = fmax(zdev, fmax(fabs(e->z + 30), fabs(e->z2 + 30)));
            /* the incident plane wave's phase: -k l.P, tilt the difference */
            double p1 = -k * (lx * e->x + lz * e->z), p2 = -k * (lx * e->x2 + lz * e->z2);
            double dp = fmod(e->phase - p1, 2 * M_PI);
            dp = dp > M_PI ? dp - 2 * M_PI : dp < -M_PI ? dp + 2 * M_PI : dp;
            CHECK_NEAR(dp, 0, 1e-6);
            CHECK_NEAR(e->tilt, p2 - p1, 1e-9 * fabs(p2 - p1) + 1e-9);
            CHECK(e->amplitude > 0);
            CHECK(e->nregions >= 1);
        }
        CHECK_NEAR(covered, 4.0, 1e-9); /* the tiling spans the plate exactly */
        CHECK(zdev < 0.05);             /* roughness of a few um, not mm */
    }
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

TEST(point_light_phase_tilt_and_amplitude)
{
    /* a point light at S: phase k |P1 - S| (mod 2 pi) at end 1, tilt
     * k (|P2 - S| - |P1 - S|), amplitude k_s I cos(incidence at the centre)
     * l_um, the facet normal recomputed here from its ends (the plate faces
     * +z, so the facet's normal is the perpendicular on the +z side) */
    const double S[3] = {3, 0.3, 20};
    char buf[2048];
    snprintf(buf, sizeof buf,
             "display: {scanplanes: 3, samples: 16384}\n"
             "lights:\n  - point: {position: [%g, %g, %g], intensity: 0.8}\n"
             "objects:\n"
             "  - model: {shape: plate, size: [4, 1.2]}\n"
             "    transform: [{translate: [0, 0, -30]}]\n"
             "    material: {specular: 0.6}\n"
             "    representation: microfacet\n"
             "    facets: {length: {uniform: [2, 12]}, angle: {gaussian_deg: 20}, seed: 5}\n",
             S[0], S[1], S[2]);
    sp_scene sc;
    sp_pointset ps;
    CHECK(load_text(buf, &sc) == SP_OK);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    CHECK(sp_occlude_scene(&ctx_, &sc, NULL, 0, &o, &ps, NULL) == SP_OK);
    double k = sp_display_k(&sc.display), worst_amp = 0;
    int n = 0;
    for (int j = 0; j < ps.nlines; j++)
        for (int i = 0; i < ps.lines[j].count; i++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            double y = e->y;
            double r1 = sqrt(pow(e->x - S[0], 2) + pow(y - S[1], 2) + pow(e->z - S[2], 2));
            double r2 = sqrt(pow(e->x2 - S[0], 2) + pow(y - S[1], 2) + pow(e->z2 - S[2], 2));
            double dp = remainder(e->phase - k * r1, 2 * M_PI);
            CHECK_NEAR(dp, 0, 1e-6);
            CHECK_NEAR(e->tilt, k * (r2 - r1), 1e-7 * k * fabs(r2 - r1) + 1e-6);
            double len = hypot(e->x2 - e->x, e->z2 - e->z);
            double fx = -(e->z2 - e->z) / len, fz = (e->x2 - e->x) / len;
            if (fz < 0) {
                fx = -fx;
                fz = -fz;
            }
            double cx = 0.5 * (e->x + e->x2), cz = 0.5 * (e->z + e->z2);
            double vx = S[0] - cx, vy = S[1] - y, vz = S[2] - cz;
            double v = sqrt(vx * vx + vy * vy + vz * vz);
            double cosi = (fx * vx + fz * vz) / v;
            CHECK(cosi > 0);
            double want = 0.6 * 0.8 * cosi * len * 1e3;
            worst_amp = fmax(worst_amp, fabs(e->amplitude - want) / want);
            n++;
        }
    printf("point light: %d facets, worst amplitude error %.2g\n", n, worst_amp);
    CHECK(n > 1000);
    CHECK(worst_amp < 1e-9);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

TEST(too_small_facets_are_refused_before_tiling)
{
    sp_scene sc;
    sp_pointset ps;
    CHECK(load_text("display: {scanplanes: 3, samples: 16384}\n"
                    "objects:\n"
                    "  - name: dust\n"
                    "    model: {shape: plate, size: [4, 1.2]}\n"
                    "    transform: [{translate: [0, 0, -30]}]\n"
                    "    representation: microfacet\n"
                    "    facets: {length: {uniform: [0.0001, 0.0002]}}\n",
                    &sc) == SP_OK);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    CHECK(sp_occlude_scene(&ctx_, &sc, NULL, 0, &o, &ps, NULL) == SP_ERR_RANGE);
    CHECK(strstr(ctx_.error, "'dust'") && strstr(ctx_.error, "longer facets"));
    sp_scene_free(&sc);
}

enum { NEYE = 37 }; /* eyes every 5 mm from -90 to 90 */

TEST(smooth_plate_sends_light_toward_the_mirror_direction_only)
{
    double x[NEYE], en[NEYE];
    free(lobe("{uniform_deg: [0, 0]}", x, en, NEYE));
    /* the mirror: from the plate (0, -30) at -5 degrees to z = 600 */
    double mirror = -630 * tan(5 * M_PI / 180), peak = 0, far = 0;
    int at = 0;
    for (int i = 0; i < NEYE; i++)
        if (en[i] > peak) {
            peak = en[i];
            at = i;
        }
    for (int i = 0; i < NEYE; i++)
        if (fabs(x[i] - mirror) > 8)
            far = fmax(far, en[i]);
    double c, w = lobe_width(x, en, NEYE, &c);
    printf("smooth plate: peak at eye x = %.1f mm (mirror %.1f), lobe centre %.2f, rms width "
           "%.2f mm, largest energy > 8 mm away %.3g of the peak\n",
           x[at], mirror, c, w, far / peak);
    CHECK(peak > 0);
    CHECK(fabs(x[at] - mirror) <= 3.0);
    CHECK(fabs(c - mirror) < 2.0);
    CHECK(far < 1e-3 * peak);
    CHECK(w < 3.0);
}

TEST(microfacet_objects_occlude_like_any_other)
{
    /* a wireframe square behind the plate: its visible points and regions
     * are the same whether the plate is a wireframe or a microfacet object
     * (same masks); the microfacet plate gives facets, not edge points */
    const char *fmt = "display: {scanplanes: 3, samples: 16384}\n"
                      "objects:\n"
                      "  - model: {shape: plate, size: [4, 1.2]}\n"
                      "    transform: [{translate: [0.5, 0, -30]}]\n"
                      "    representation: %s\n"
                      "  - model: {shape: plate, size: [6, 1.2]}\n"
                      "    transform: [{translate: [-1, 0, -50]}]\n";
    char buf[1024];
    sp_pointset ps[2];
    for (int m = 0; m < 2; m++) {
        sp_scene sc;
        snprintf(buf, sizeof buf, fmt, m ? "microfacet" : "wireframe");
        CHECK(load_text(buf, &sc) == SP_OK);
        sp_occlude_opts o;
        sp_occlude_opts_default(&o);
        CHECK(sp_occlude_scene(&ctx_, &sc, NULL, 0, &o, &ps[m], NULL) == SP_OK);
        sp_scene_free(&sc);
    }
    int behind[2] = {0, 0}, facets = 0, shadowed = 0;
    for (int j = 0; j < 3; j++) {
        const sp_line *a = &ps[0].lines[j], *b = &ps[1].lines[j];
        int ia = 0;
        for (int i = 0; i < b->count; i++) {
            const sp_emitter *e = &b->pts[i];
            if (e->object == 0) {
                CHECK(e->kind == SP_EMIT_FACET);
                facets++;
                continue;
            }
            behind[1]++;
            while (ia < a->count && a->pts[ia].object == 0)
                ia++;
            CHECK(ia < a->count);
            if (ia >= a->count)
                break;
            const sp_emitter *w = &a->pts[ia++];
            CHECK(w->x == e->x && w->z == e->z && w->nregions == e->nregions);
            for (int r = 0; r < e->nregions && r < w->nregions; r++)
                CHECK(w->regions[r].start == e->regions[r].start &&
                      w->regions[r].end == e->regions[r].end);
            shadowed += e->nregions > 1;
        }
        for (int i = 0; i < a->count; i++)
            behind[0] += a->pts[i].object == 1;
    }
    CHECK(behind[0] == behind[1] && behind[0] > 0);
    CHECK(facets > 1000);
    CHECK(shadowed > 0); /* the plate does cut some of their regions */
    sp_pointset_free(&ps[0]);
    sp_pointset_free(&ps[1]);
}

TEST(examples_load)
{
    static const char *const names[] = {"rough_plates.yaml", "rough_sphere.yaml",
                                        "bunny_microfacet.yaml"};
    for (int i = 0; i < 3; i++) {
        char path[1024], rel[256];
        snprintf(rel, sizeof rel, "examples/%s", names[i]);
        sp_test_path(path, sizeof path, "SP_SOURCE_DIR", rel);
        FILE *probe = i == 2 ? fopen("/usr/share/glmark2/models/bunny.obj", "rb") : NULL;
        if (probe)
            fclose(probe);
        else if (i == 2)
            continue; /* glmark2-data not installed */
        sp_scene sc;
        sp_status st = sp_scene_load(&ctx_, path, &sc);
        CHECK_MSG(st == SP_OK, "%s: %s", names[i], ctx_.error);
        if (st)
            continue;
        for (int o = 0; o < sc.nobjects; o++)
            CHECK(sc.objects[o].representation == SP_REPR_MICROFACET);
        sp_scene_free(&sc);
    }
}

int main(void)
{
    sp_context_init(&ctx_);
    ctx_.quiet = 1;
    RUN(facets_key_parses_and_errors_are_located);
    RUN(every_segment_is_tiled_and_lit);
    RUN(point_light_phase_tilt_and_amplitude);
    RUN(too_small_facets_are_refused_before_tiling);
    RUN(smooth_plate_sends_light_toward_the_mirror_direction_only);
    RUN(microfacet_objects_occlude_like_any_other);
    RUN(examples_load);
    return sp_test_summary();
}
