/*
 * test_cli_facet.c -- the facet verbs and files end to end through the
 * program: `scanplane fringe` renders a hand-written facet file exactly as
 * the library computes it; `scanplane facets` on every example facets file
 * (text and --json: exactly the four keys, sampled within 3 standard errors
 * of analytic, the seed's worked example's numbers); malformed facets files
 * give file:line:column errors with suggestions and exit status 1;
 * `scanplane render` of a microfacet scene writes its facets (with their
 * visible regions) into the frame's point file, and `scanplane fringe` on
 * that file gives the frame back.
 */
#include "harness.h"
#include "scanplane.h"

TEST(cli_fringe_renders_hand_written_facets)
{
    /* the same facets by file and by the library give the same frame */
    sp_test_write("io_facet_cli.hiro", "0 -0.5 -30 0.1 1 facet -0.45 -30.002 tilt 2.5\n"
                                       "1 0.7 -20 0 0.5 facet 0.71 -20.01\n");
    char args[512];
    snprintf(args, sizeof args,
             "fringe io_facet_cli.hiro -o io_facet_cli.npy --set scanplanes=1 --set samples=8192 "
             "--backend reference -q");
    CHECK(SP_TEST_RUN(args, "io_facet_cli.log") == 0);
    FILE *f = fopen("io_facet_cli.npy", "rb");
    CHECK(f != NULL);
    if (!f)
        return;
    char head[128];
    size_t hl = fread(head, 1, 10, f);
    int hlen = hl == 10 ? (unsigned char)head[8] | (unsigned char)head[9] << 8 : 0;
    fseek(f, 10 + hlen, SEEK_SET);
    static float got[8192];
    CHECK(fread(got, sizeof(float), 8192, f) == 8192);
    fclose(f);
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, "io_facet_cli.hiro", &ps) == SP_OK);
    sp_display d;
    sp_display_default(&d);
    d.scanplanes = 1;
    d.samples = 8192;
    double line[8192], worst = 0, peak = 0;
    CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, line) == SP_OK);
    for (int i = 0; i < 8192; i++) {
        worst = fmax(worst, fabs(got[i] - line[i]));
        peak = fmax(peak, fabs(line[i]));
    }
    CHECK(peak > 1e-3);
    CHECK_MSG(worst <= 1e-6 * peak, "worst %.3g of peak %.3g", worst, peak);
    sp_pointset_free(&ps);
}

/* The float32 samples of a .npy written by scanplane (n of them); NULL on
 * any mismatch.  Caller frees. */
static float *read_npy_floats(const char *path, size_t n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    unsigned char head[10];
    float *v = NULL;
    if (fread(head, 1, 10, f) == 10 && !fseek(f, 10 + (head[8] | head[9] << 8), SEEK_SET) &&
        (v = malloc(n * sizeof *v)) && fread(v, sizeof *v, n, f) != n) {
        free(v);
        v = NULL;
    }
    fclose(f);
    return v;
}

TEST(cli_render_writes_microfacets_into_the_point_file)
{
    sp_test_write("cli_mf_scene.yaml",
                  "display: {scanplanes: 3, samples: 8192, nyquist: single_sideband,\n"
                  "          reference_angle_deg: -9.1}\n"
                  "lights:\n  - directional: {direction: [0.1, 0.2, 1], intensity: 1}\n"
                  "objects:\n"
                  "  - model: {shape: plate, size: [2, 1.2]}\n"
                  "    transform: [{rotate: {axis: y, deg: 20}}, {translate: [0, 0, -20]}]\n"
                  "    representation: microfacet\n"
                  "    facets: {length: {uniform: [2, 12]}, angle: {gaussian_deg: 10}, seed: 3}\n"
                  "  - model: {shape: plate, size: [1, 2]}\n"
                  "    transform: [{translate: [0.3, 0, -15]}]\n");
    CHECK(SP_TEST_RUN("render cli_mf_scene.yaml -o cli_mf_out --formats npy --no-preview "
                      "--no-view --no-report -q", "cli_mf_render.log") == 0);
    CHECK(SP_TEST_RUN("fringe cli_mf_out/frame_0000.hiro --display cli_mf_out/frame_0000.json "
                      "-o cli_mf_rt.npy -q", "cli_mf_fringe.log") == 0);
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, "cli_mf_out/frame_0000.hiro", &ps) == SP_OK);
    int facets = 0, cut = 0, points = 0;
    for (int j = 0; j < ps.nlines; j++)
        for (int i = 0; i < ps.lines[j].count; i++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            facets += e->kind == SP_EMIT_FACET;
            points += e->kind == SP_EMIT_POINT;
            /* occluded by the plate in front, or cut to their front */
            cut += e->kind == SP_EMIT_FACET && e->nregions >= 1 &&
                   (e->nregions > 1 || e->regions[0].start > -4.096 + 1e-9 ||
                    e->regions[0].end < 4.096 - 1e-9);
        }
    CHECK(facets > 300 && points > 0 && cut > 0);
    sp_pointset_free(&ps);
    float *a = read_npy_floats("cli_mf_out/frame_0000.npy", 3 * 8192);
    float *b = read_npy_floats("cli_mf_rt.npy", 3 * 8192);
    CHECK(a && b);
    if (a && b) {
        double worst = 0, peak = 0;
        for (int i = 0; i < 3 * 8192; i++) {
            worst = fmax(worst, fabs(a[i] - b[i]));
            peak = fmax(peak, fabs(a[i]));
        }
        CHECK(peak > 0);
        CHECK_MSG(worst <= 1e-5 * peak, "worst %.3g of peak %.3g", worst, peak);
    }
    free(a);
    free(b);
}

/* The number after "KEY": {"FIELD": in a --json output; NAN if absent. */
static double json_get(const char *text, const char *key, const char *field)
{
    char pat[96];
    snprintf(pat, sizeof pat, "\"%s\": {", key);
    const char *p = strstr(text, pat);
    if (!p)
        return NAN;
    const char *end = strchr(p, '}');
    snprintf(pat, sizeof pat, "\"%s\": ", field);
    const char *q = strstr(p, pat);
    if (!q || (end && q > end))
        return NAN;
    return strtod(q + strlen(pat), NULL);
}

TEST(facets_verb_on_every_example)
{
    static const char *const files[] = {"uniform", "gaussian", "linear", "length_dependent",
                                        "beckmann5", "seed_6_3_2"};
    static const char *const keys[] = {"mean_width", "mean_height", "var_width", "var_height"};
    for (int i = 0; i < 6; i++) {
        char path[512], args[1024];
        sp_test_path(path, sizeof path, "SP_SOURCE_DIR", "examples/facets/");
        snprintf(args, sizeof args, "facets %s%s.yaml --json -q", path, files[i]);
        CHECK(SP_TEST_RUN(args, "cli_facets.json") == 0);
        char *out = sp_test_slurp("cli_facets.json");
        CHECK(out != NULL);
        if (!out)
            continue;
        int nkeys = 0;
        for (const char *p = out; (p = strstr(p, "\": {")); p++)
            nkeys++;
        CHECK_MSG(nkeys == 4, "%s: %d objects", files[i], nkeys);
        for (int k = 0; k < 4; k++) {
            double a = json_get(out, keys[k], "analytic"), s = json_get(out, keys[k], "sampled");
            double e = json_get(out, keys[k], "stderr");
            CHECK_MSG(isfinite(a) && isfinite(s) && isfinite(e), "%s %s", files[i], keys[k]);
            CHECK_MSG(fabs(s - a) <= 3 * e + 1e-12 * (1 + fabs(a)), "%s %s: %g vs %g (%g)",
                      files[i], keys[k], a, s, e);
        }
        if (!strcmp(files[i], "seed_6_3_2")) {
            CHECK_NEAR(json_get(out, "mean_width", "analytic"), 2.422, 5e-4);
            CHECK_NEAR(json_get(out, "var_height", "analytic"), 40.50, 5e-3);
        }
        free(out);
        snprintf(args, sizeof args, "facets %s%s.yaml -q --samples 1000 --seed 4", path,
                 files[i]);
        CHECK(SP_TEST_RUN(args, "cli_facets.txt") == 0);
        out = sp_test_slurp("cli_facets.txt");
        CHECK(out && strstr(out, "mean width") && strstr(out, "1000 facets sampled (seed 4)"));
        free(out);
    }
}

TEST(facets_file_errors)
{
    static const struct {
        const char *text, *want;
    } cases[] = {
        {"facets:\n  lenght: {uniform: [1, 16]}\n", "cli_bad.yaml:2:3: unknown key 'lenght'"},
        {"facets:\n  lenght: {uniform: [1, 16]}\n", "did you mean 'length'"},
        {"facets:\n  length: {uniform: [1, 16], linear: {range: [1, 2], ratio: 2}}\n",
         "not both 'uniform' and 'linear'"},
        {"facets:\n  length: {}\n", "'length' needs one of: uniform, linear, discrete"},
        {"facets:\n  length: {linear: {range: [1, 16]}}\n", "needs 'range: [lo, hi]' and 'ratio: R'"},
        {"facets:\n  angle: {gaussian_deg: 22.5, renormalise: maybe}\n",
         "'renormalise' must be true or false"},
        {"facets:\n  angle: {uniform_deg: [-90, 90], renormalise: true}\n",
         "'renormalise' goes with 'gaussian_deg' only"},
        {"facets:\n  angle: {discrete_deg: {values: [-10, 0, 10], weights: [1, 1, 2]}}\n",
         "value -10 deg has probability"},
        {"facets:\n  angle: {discrete_deg: {values: [-10, 10], weights: [1]}}\n",
         "2 values but 1 weights"},
        {"facets:\n  length: {uniform: [1, 2]}\n  angle: {beckmann5: true}\n",
         "remove 'length:'"},
        {"facets:\n  angle: {beckmann5: false}\n", "'beckmann5: false' chooses nothing"},
        {"facets:\n  length: {uniform: [0, 16]}\n", "0 < lo <= hi"},
        {"facets:\n  samples: 1\n", "'samples'"},
        {"length: {uniform: [1, 16]}\n", "unknown key 'length' in a facets file"},
        {"facets: 3\n", "'facets' must be a mapping"},
        {"facets:\n  angle: {gausian_deg: 20}\n", "did you mean 'gaussian_deg'"},
        {"facets:\n  length: {discrete: {values: [1, 2], weights: [1, -1]}}\n",
         "the weight of value 2 is -1"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sp_test_write("cli_bad.yaml", cases[i].text);
        CHECK(SP_TEST_RUN("facets cli_bad.yaml", "cli_bad.log") == 1);
        char *out = sp_test_slurp("cli_bad.log");
        CHECK_MSG(out && strstr(out, cases[i].want) && strstr(out, "cli_bad.yaml:"),
                  "case %zu: '%s' lacks '%s'", i, out ? out : "", cases[i].want);
        free(out);
    }
    CHECK(SP_TEST_RUN("facets", "cli_bad.log") == 2);
    CHECK(SP_TEST_RUN("facets a.yaml b.yaml", "cli_bad.log") == 2);
    CHECK(SP_TEST_RUN("facets cli_bad.yaml --samples 1", "cli_bad.log") == 2);
    CHECK(SP_TEST_RUN("facets no_such_file.yaml", "cli_bad.log") == 1);
    CHECK(SP_TEST_RUN("facets --help", "cli_bad.log") == 0);
}

int main(void)
{
    RUN(cli_fringe_renders_hand_written_facets);
    RUN(facets_verb_on_every_example);
    RUN(facets_file_errors);
    RUN(cli_render_writes_microfacets_into_the_point_file);
    return sp_test_summary();
}
