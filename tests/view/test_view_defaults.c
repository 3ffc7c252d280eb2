/* test_view_defaults.c -- clean reconstructions by default: with the default
 * display (single sideband, centred reference) and the default view options
 * every eye across the view zone sees the image alone (the virtual-image
 * filter is on, the twin never shows), while the seed's configuration
 * (preset mark1-seed) shows the twin and says so.  Fringes by the direct
 * sum of view_test_util.h. */
#include "view_test_util.h"

static sp_context ctx;

/* Point A is seen from every eye in the zone; the twin of point B (right,
 * shallow) leaves toward the left edge of the zone. */
static const double AX = 0.0, AZ = -60.0, BX = 8.0, BZ = -30.0;

static float *two_point_line(const sp_display *d)
{
    vt_point p[2] = {vt_pt(AX, AZ, 1.0), vt_pt(BX, BZ, 1.0)};
    float *t = calloc((size_t)d->samples, sizeof *t);
    if (t)
        vt_fringe_line(d, p, 2, t);
    return t;
}

static double energy(const sp_view_image *im)
{
    double e, m, sd;
    vt_moments(im, 0, -1e9, 1e9, &e, &m, &sd);
    return e;
}

static void one_line(sp_display *d, const char *preset)
{
    CHECK(sp_display_preset(&ctx, d, preset) == SP_OK);
    d->scanplanes = 1;
}

TEST(every_eye_in_the_zone_sees_the_image_alone)
{
    sp_display d;
    one_line(&d, "mark1");
    float *t = two_point_line(&d);
    double lo, hi;
    CHECK(sp_view_zone(&ctx, &d, 0, 3.0, &lo, &hi) == SP_OK);
    CHECK_NEAR(lo, -hi, 1e-9); /* the centred band: a symmetric zone */
    int twin_reached = 0;
    for (int k = 0; t && k < 5; k++) {
        sp_view_opts o;
        sp_view_opts_default(&o);
        o.eye_x_mm = lo + (hi - lo) * k / 4.0;
        o.focus_mm = AZ;
        sp_view_image clean, all;
        CHECK(sp_view_render(&ctx, &d, t, &o, &clean) == SP_OK);
        o.virtual_only = 0;
        CHECK(sp_view_render(&ctx, &d, t, &o, &all) == SP_OK);
        CHECK(clean.virtual_only == 1 && clean.twin_visible == 0);
        double res = sp_display_lambda_mm(&d) * (600.0 - AZ) / o.pupil_mm;
        double want = vt_project(AX, AZ, o.eye_x_mm, 600.0, AZ);
        double x = vt_peak_x(&clean, 0, want - 3.0, want + 3.0);
        CHECK_MSG(fabs(x - want) < 0.25 * res, "eye %g: point at %g, expected %g",
                  o.eye_x_mm, x, want);
        double ec = energy(&clean), ea = energy(&all);
        if (all.twin_visible) {
            /* the unfiltered light holds B's twin: the default removed it */
            twin_reached++;
            CHECK_MSG(ea > 1.05 * ec, "eye %g: unfiltered %g vs clean %g", o.eye_x_mm, ea,
                      ec);
        } else {
            /* nothing but the image to remove: the filter leaves it as it is */
            CHECK_MSG(fabs(ea / ec - 1) < 2e-3, "eye %g: unfiltered %g vs clean %g",
                      o.eye_x_mm, ea, ec);
        }
        sp_view_image_free(&clean);
        sp_view_image_free(&all);
    }
    CHECK(twin_reached >= 1); /* the left edge: the filter mattered there */
    free(t);
}

/* The twin of a point (CX, CZ) is a real image at (CX, -CZ) for theta = 0.
 * Focused there, the seed's configuration shows it (and flags it); the
 * default shows nothing there (the virtual image's blur lands at
 * CX (Z + CZ) / (Z - CZ), 1.45 mm away). */
TEST(seed_configuration_shows_the_twin)
{
    const double CX = 8.0, CZ = -60.0;
    double share[2];
    for (int cfg = 0; cfg < 2; cfg++) {
        sp_display d;
        one_line(&d, cfg ? "mark1-seed" : "mark1");
        vt_point p = vt_pt(CX, CZ, 1.0);
        float *t = calloc((size_t)d.samples, sizeof *t);
        if (t)
            vt_fringe_line(&d, &p, 1, t);
        sp_view_opts o;
        sp_view_opts_default(&o);
        o.focus_mm = -CZ;
        sp_view_image im;
        CHECK(t && sp_view_render(&ctx, &d, t, &o, &im) == SP_OK);
        CHECK(im.twin_visible == cfg && im.virtual_only == !cfg);
        double res = sp_display_lambda_mm(&d) * (600.0 + CZ) / o.pupil_mm, e, m, sd;
        vt_moments(&im, 0, CX - 3 * res, CX + 3 * res, &e, &m, &sd);
        share[cfg] = e / energy(&im);
        if (cfg) {
            double x = vt_peak_x(&im, 0, CX - 1.0, CX + 1.0);
            CHECK_MSG(fabs(x - CX) < 0.25 * res, "twin at %g, expected %g", x, CX);
        }
        sp_view_image_free(&im);
        free(t);
    }
    /* default: 2.2e-3, the diffraction tails of the blur (the same share
     * sits at the mirror position, 5.1 mm); seed: 0.53 */
    CHECK_MSG(share[1] > 0.3 && share[0] < 1e-2,
              "share of the light in the twin's spot: seed %g, default %g", share[1], share[0]);
}

static int has(const char *path, const char *text)
{
    char *s = sp_test_slurp(path);
    int r = s && strstr(s, text);
    if (!r)
        fprintf(stderr, "%s lacks '%s':\n%s\n", path, text, s ? s : "(unreadable)");
    free(s);
    return r;
}

/* `scanplane fringe` + `scanplane view` with their defaults: the sidecar
 * carries the display, the view filters by default and says nothing; with
 * the seed's preset it keeps everything and warns of the twin. */
TEST(cli_defaults_and_seed_preset)
{
    sp_test_write("vdef_pt.hiro", "0 0.5 -40 0 1\n");
    CHECK(SP_TEST_RUN("fringe vdef_pt.hiro -o vdef_clean.npy --set scanplanes=1", "vdef.log") == 0);
    CHECK(SP_TEST_RUN("fringe vdef_pt.hiro -o vdef_seed.npy --set preset=mark1-seed "
                      "--set scanplanes=1", "vdef.log") == 0);
    CHECK(SP_TEST_RUN("view vdef_clean.npy --focus -40 -o vdef_v1.npy", "vdef_v1.log") == 0);
    CHECK(has("vdef_v1.json", "\"virtual_only\": true") &&
          has("vdef_v1.json", "\"twin_visible\": false") &&
          has("vdef_v1.json", "\"nyquist\": \"single_sideband\""));
    char *log = sp_test_slurp("vdef_v1.log");
    CHECK_MSG(log && !strstr(log, "twin"), "%s", log ? log : "");
    free(log);
    CHECK(SP_TEST_RUN("view vdef_seed.npy --focus -40 -o vdef_v2.npy", "vdef_v2.log") == 0);
    CHECK(has("vdef_v2.json", "\"virtual_only\": false") &&
          has("vdef_v2.json", "\"twin_visible\": true"));
    CHECK(has("vdef_v2.log", "twin image") && has("vdef_v2.log", "nyquist: seed"));
    /* -q silences the note, not the record */
    CHECK(SP_TEST_RUN("view vdef_seed.npy -q --focus -40 -o vdef_v3.npy", "vdef_v3.log") == 0);
    log = sp_test_slurp("vdef_v3.log");
    CHECK(log && !strstr(log, "twin"));
    free(log);
    /* the clean fringe unfiltered, on request: the left edge sees its twin */
    CHECK(SP_TEST_RUN("view vdef_clean.npy --no-virtual-only --eye -90 -o vdef_v4.npy",
                      "vdef_v4.log") == 0);
    CHECK(has("vdef_v4.json", "\"virtual_only\": false") &&
          has("vdef_v4.json", "\"twin_visible\": true") && has("vdef_v4.log", "twin"));
    CHECK(SP_TEST_RUN("view vdef_clean.npy --no-virtual-only --eye 60 -o vdef_v5.npy",
                      "vdef_v5.log") == 0);
    CHECK(has("vdef_v5.json", "\"twin_visible\": false"));
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(every_eye_in_the_zone_sees_the_image_alone);
    RUN(seed_configuration_shows_the_twin);
    RUN(cli_defaults_and_seed_preset);
    return sp_test_summary();
}
