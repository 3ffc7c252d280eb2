/*
 * test_dense_cli.c -- dense objects through the command line and the scene
 * file: the point file of `scanplane occlude` holds the library's shaded
 * amplitudes, `render` writes every output of a dense frame, --seed and
 * --zero-phase reach dense points, and every bad `surface:` value (unknown
 * keys with a suggestion, densities out of range, the point cap) is an
 * error located at file:line:column that leaves no output behind.
 */
#include "dense/dense_util.h"

#include <sys/stat.h>

static char dir[1024];

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

static const char *scene_text =
    "display: {scanplanes: 12, samples: 8192, scanplane_spacing_mm: 0.5}\n"
    "random_seed: 5\n"
    "lights:\n"
    "  - ambient: 0.6\n"
    "  - directional: {direction: [-1, 1, 2], intensity: 0.8}\n"
    "objects:\n"
    "  - name: ball\n"
    "    model: {shape: sphere, radius: 2.5}\n"
    "    transform: [{translate: [0, 0, -25]}]\n"
    "    representation: dense\n"
    "    surface: {density_per_mm: 12, gamma: 1.2}\n"
    "  - name: frame\n"
    "    model: {shape: cube, size: 3}\n"
    "    transform: [{translate: [-2.5, 0, -32]}]\n";

static void scene_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s.yaml", dir, name);
}

TEST(point_file_holds_amplitudes)
{
    char sp[2048], out[2048], args[8192], log[2048];
    scene_path(sp, sizeof sp, "cli_dense");
    sp_test_write(sp, scene_text);
    snprintf(out, sizeof out, "%s/dense.hiro", dir);
    snprintf(log, sizeof log, "%s/dense.log", dir);
    remove(out);
    snprintf(args, sizeof args, "occlude %s -o %s", sp, out);
    CHECK(SP_TEST_RUN(args, log) == 0);
    char *text = sp_test_slurp(log);
    CHECK(text && strstr(text, " dense, "));
    free(text);
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    sp_scene sc;
    sp_pointset file, lib;
    CHECK(sp_scene_load(&ctx, sp, &sc) == SP_OK);
    CHECK(sp_hiro_read(&ctx, out, &file) == SP_OK);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    o.seed = 5;
    CHECK(sp_occlude_scene(&ctx, &sc, NULL, 0, &o, &lib, NULL) == SP_OK);
    size_t n = sp_pointset_count(&lib), same = 0, shaded = 0;
    CHECK(n > 500 && sp_pointset_count(&file) == n);
    for (int j = 0; j < lib.nlines && j < file.nlines; j++)
        for (int i = 0; i < lib.lines[j].count && i < file.lines[j].count; i++) {
            const sp_emitter *a = &lib.lines[j].pts[i], *b = &file.lines[j].pts[i];
            same += a->x == b->x && a->z == b->z && a->amplitude == b->amplitude &&
                    a->phase == b->phase && a->nregions == b->nregions;
            shaded += a->object == 0 && a->amplitude != 1.0;
        }
    CHECK_MSG(same == n, "%zu of %zu points differ", n - same, n);
    CHECK(shaded > 400);
    sp_pointset_free(&file);
    sp_pointset_free(&lib);
    sp_scene_free(&sc);
}

TEST(seed_and_zero_phase)
{
    char sp[2048], a[2048], b[2048], args[8192], log[2048];
    scene_path(sp, sizeof sp, "cli_dense");
    sp_test_write(sp, scene_text);
    snprintf(a, sizeof a, "%s/seed5.hiro", dir);
    snprintf(b, sizeof b, "%s/seed6.hiro", dir);
    snprintf(log, sizeof log, "%s/seed.log", dir);
    snprintf(args, sizeof args, "occlude %s -o %s --seed 5 -q", sp, a);
    CHECK(SP_TEST_RUN(args, log) == 0);
    snprintf(args, sizeof args, "occlude %s -o %s --seed 6 -q", sp, b);
    CHECK(SP_TEST_RUN(args, log) == 0);
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset p5, p6, pz, pd;
    CHECK(sp_hiro_read(&ctx, a, &p5) == SP_OK && sp_hiro_read(&ctx, b, &p6) == SP_OK);
    snprintf(args, sizeof args, "occlude %s -o %s -q", sp, b); /* the scene's seed: 5 */
    CHECK(SP_TEST_RUN(args, log) == 0);
    CHECK(sp_hiro_read(&ctx, b, &pd) == SP_OK);
    snprintf(args, sizeof args, "occlude %s -o %s --zero-phase -q", sp, b);
    CHECK(SP_TEST_RUN(args, log) == 0);
    CHECK(sp_hiro_read(&ctx, b, &pz) == SP_OK);
    size_t n = 0, diff56 = 0, diff5d = 0, nonzero = 0;
    for (int j = 0; j < p5.nlines; j++)
        for (int i = 0; i < p5.lines[j].count; i++, n++) {
            diff56 += p5.lines[j].pts[i].phase != p6.lines[j].pts[i].phase;
            diff5d += p5.lines[j].pts[i].phase != pd.lines[j].pts[i].phase;
            nonzero += pz.lines[j].pts[i].phase != 0;
        }
    CHECK(n > 500);
    CHECK_MSG(diff56 > n * 9 / 10, "--seed 6 changed %zu of %zu phases", diff56, n);
    CHECK_MSG(diff5d == 0, "the scene's random_seed 5 and --seed 5 differ (%zu)", diff5d);
    CHECK_MSG(nonzero == 0, "--zero-phase left %zu phases", nonzero);
    sp_pointset_free(&p5);
    sp_pointset_free(&p6);
    sp_pointset_free(&pd);
    sp_pointset_free(&pz);
}

TEST(render_dense)
{
    char sp[2048], od[2048], args[8192], log[2048], p[4096];
    scene_path(sp, sizeof sp, "cli_dense");
    sp_test_write(sp, scene_text);
    snprintf(od, sizeof od, "%s/render", dir);
    snprintf(log, sizeof log, "%s/render.log", dir);
    snprintf(args, sizeof args, "render %s -o %s --formats npy --view-count 2 -q", sp, od);
    CHECK(SP_TEST_RUN(args, log) == 0);
    const char *files[] = {"frame_0000.npy", "frame_0000.hiro", "preview_0000.png",
                           "view_0000.gif"};
    for (int k = 0; k < 4; k++) {
        snprintf(p, sizeof p, "%s/%s", od, files[k]);
        CHECK_MSG(exists(p), "render did not write %s", files[k]);
    }
}

/* One bad scene: exit 1, a message holding every `want` piece, no file. */
static void bad_scene(const char *name, const char *surface_line, const char *want1,
                      const char *want2)
{
    char sp[2048], out[2048], args[8192], log[2048], yaml[4096];
    scene_path(sp, sizeof sp, name);
    snprintf(yaml, sizeof yaml,
             "objects:\n"
             "  - name: thing\n"
             "    model: {shape: cube, size: 30}\n"
             "    transform: [{translate: [0, 0, -40]}]\n"
             "    representation: dense\n"
             "%s",
             surface_line);
    sp_test_write(sp, yaml);
    snprintf(out, sizeof out, "%s/%s.hiro", dir, name);
    snprintf(log, sizeof log, "%s/%s.log", dir, name);
    remove(out);
    snprintf(args, sizeof args, "occlude %s -o %s", sp, out);
    CHECK_MSG(SP_TEST_RUN(args, log) == 1, "%s: exit status", name);
    CHECK_MSG(!exists(out), "%s: an output file was left", name);
    char *text = sp_test_slurp(log);
    CHECK_MSG(text && strstr(text, want1), "%s: message lacks '%s': %s", name, want1,
              text ? text : "");
    CHECK_MSG(text && (!want2 || strstr(text, want2)), "%s: message lacks '%s': %s", name,
              want2 ? want2 : "", text ? text : "");
    free(text);
}

TEST(bad_surfaces)
{
    bad_scene("bad_key", "    surface: {densty_per_mm: 5}\n", "bad_key.yaml:6:15:",
              "did you mean 'density_per_mm'?");
    bad_scene("bad_key2", "    surface: {normal: flat}\n", "bad_key2.yaml:6:15:",
              "did you mean 'normals'?");
    bad_scene("bad_zero", "    surface: {density_per_mm: 0}\n", "bad_zero.yaml:6:31:",
              "'density_per_mm' must lie in (0,");
    bad_scene("bad_neg", "    surface: {density_per_mm: -3}\n", "bad_neg.yaml:6:31:", "-3");
    bad_scene("bad_huge", "    surface: {density_per_mm: 1e7}\n", "bad_huge.yaml:6:31:",
              "must lie in");
    bad_scene("bad_phase", "    surface: {phase: rnadom}\n", "bad_phase.yaml:6:22:",
              "did you mean 'random'?");
    bad_scene("bad_normals", "    surface: {normals: smoth}\n", "bad_normals.yaml:6:24:",
              "did you mean 'smooth'?");
    bad_scene("bad_occl", "    surface: {occlusion: exat}\n", "bad_occl.yaml:6:26:",
              "did you mean 'exact'?");
    bad_scene("bad_jitter", "    surface: {jitter_mm: 0.5}\n", "bad_jitter.yaml:6:26:",
              "'jitter_mm' must lie in [0, 0.1]");
    bad_scene("bad_gamma", "    surface: {gamma: 0}\n", "bad_gamma.yaml:6:22:", "'gamma'");
    bad_scene("bad_cull", "    surface: {backface_cull: maybe}\n", "bad_cull.yaml:6:30:",
              "true or false");
    bad_scene("bad_shape", "    surface: [density_per_mm, 5]\n", "bad_shape.yaml:6:", "mapping");
    /* 30 mm cube, 64 scanplanes, 120 mm of contour each: 3.8e7 points */
    bad_scene("bad_cap", "    surface: {density_per_mm: 5000}\n", "bad_cap.yaml:6:31:",
              "more than the cap of 10000000");
    bad_scene("bad_seed", "random_seed: -1\n", "bad_seed.yaml:6:14:", "'random_seed'");
    bad_scene("bad_top", "random_sed: 3\n", "bad_top.yaml:6:1:", "did you mean 'random_seed'?");
}

/* The library's own check of the cap, for scenes that skip the loader. */
TEST(cap_in_library)
{
    sp_scene sc;
    const char *yaml = "objects:\n"
                       "  - model: {shape: cube, size: 30}\n"
                       "    transform: [{translate: [0, 0, -40]}]\n"
                       "    representation: dense\n";
    if (du_scene("dense_cap_lib", yaml, &sc)) {
        CHECK(0);
        return;
    }
    double est = sp_scene_dense_estimate(&sc, &sc.display, 0, 0);
    CHECK_NEAR(est, 10 * 120 * 64, 1e-6 * est); /* every scanplane cuts the square */
    sc.objects[0].surface.density_per_mm = 5000;
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset out;
    CHECK(sp_occlude_scene(&ctx, &sc, NULL, 0, NULL, &out, NULL) == SP_ERR_RANGE);
    CHECK(strstr(ctx.error, "cap") != NULL);
    CHECK(sp_pointset_count(&out) == 0);
    sc.objects[0].surface.density_per_mm = 0;
    CHECK(sp_occlude_scene(&ctx, &sc, NULL, 0, NULL, &out, NULL) == SP_ERR_INVALID);
    sp_scene_free(&sc);
}

int main(void)
{
    sp_test_path(dir, sizeof dir, "SP_BINARY_DIR", "test_dense_cli.d");
    mkdir(dir, 0755);
    RUN(point_file_holds_amplitudes);
    RUN(seed_and_zero_phase);
    RUN(render_dense);
    RUN(bad_surfaces);
    RUN(cap_in_library);
    return sp_test_summary();
}
