/* test_display.c -- display keys, presets, validation, YAML errors, and the
 * Nyquist interval against a numerical derivative of the fringe phase. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

TEST(defaults_are_mark1)
{
    sp_display d;
    sp_display_default(&d);
    CHECK(d.scanplanes == 64 && d.samples == 32768);
    CHECK_NEAR(d.pitch_mm, 0.001, 0);
    CHECK_NEAR(d.wavelength_nm, 632.8, 0);
    CHECK(sp_display_validate(&ctx, &d) == SP_OK);
    CHECK_NEAR(sp_display_sample_x(&d, 0), -0.5 * 32767 * 0.001, 1e-12);
    CHECK_NEAR(sp_display_sample_x(&d, 32767), 0.5 * 32767 * 0.001, 1e-12);
    CHECK(sp_display_scanplane_y(&d, 0) > 0); /* row 0 is the top line */
    CHECK_NEAR(sp_display_scanplane_y(&d, 0), -sp_display_scanplane_y(&d, 63), 1e-12);
}

TEST(set_keys_and_errors)
{
    sp_display d;
    sp_display_default(&d);
    CHECK(sp_display_set(&ctx, &d, "samples", "4096") == SP_OK && d.samples == 4096);
    CHECK(sp_display_set(&ctx, &d, "falloff", "none") == SP_OK &&
          d.falloff == SP_FALLOFF_NONE);
    CHECK(sp_display_set(&ctx, &d, "samples", "0") == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "samples") != NULL);
    CHECK(sp_display_set(&ctx, &d, "pitch_mm", "-1") == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "pitch_mm") != NULL);
    CHECK(sp_display_set(&ctx, &d, "wavelength", "500") == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "wavelength") != NULL);
    CHECK(sp_display_set(&ctx, &d, "reference_angle_deg", "95") == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "reference_angle_deg") != NULL);
    CHECK(sp_display_set(&ctx, &d, "intensity", "loud") == SP_ERR_INVALID);
    CHECK(sp_display_set(&ctx, &d, "preset", "mark2") == SP_OK);
    CHECK(d.scanplanes == 144 && d.samples == 262144);
}

TEST(yaml_file_and_errors)
{
    sp_display d;
    sp_display_default(&d);
    sp_test_write("disp_ok.yaml", "# comment\ndisplay:\n  samples: 1024\n"
                                  "  pitch_mm: 0.002\n  nyquist: single_sideband\n");
    CHECK(sp_display_load(&ctx, &d, "disp_ok.yaml") == SP_OK);
    CHECK(d.samples == 1024 && d.nyquist == SP_NYQUIST_SINGLE_SIDEBAND);
    CHECK_NEAR(d.pitch_mm, 0.002, 0);

    sp_test_write("disp_json.json", "{\"display\": {\"scanplanes\": 3, \"samples\": 10}}");
    CHECK(sp_display_load(&ctx, &d, "disp_json.json") == SP_OK && d.scanplanes == 3);

    sp_test_write("disp_badkey.yaml", "display:\n  samples: 10\n  colour: red\n");
    CHECK(sp_display_load(&ctx, &d, "disp_badkey.yaml") == SP_ERR_INVALID);
    CHECK_MSG(strstr(ctx.error, "disp_badkey.yaml:3:3") && strstr(ctx.error, "colour"),
              "%s", ctx.error);

    sp_test_write("disp_zero.yaml", "display:\n  samples: 0\n");
    CHECK(sp_display_load(&ctx, &d, "disp_zero.yaml") != SP_OK);
    CHECK_MSG(strstr(ctx.error, "samples") && strstr(ctx.error, ":2:"), "%s", ctx.error);

    sp_test_write("disp_syntax.yaml", "display:\n  samples: [1, 2\n");
    CHECK(sp_display_load(&ctx, &d, "disp_syntax.yaml") == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "disp_syntax.yaml:") != NULL, "%s", ctx.error);

    CHECK(sp_display_load(&ctx, &d, "no_such_file.yaml") == SP_ERR_IO);
    CHECK(strstr(ctx.error, "no_such_file.yaml") != NULL);
}

/* Phase of the fringe of a point, psi(x) = k r - k x sin(theta). */
static double phase(const sp_display *d, double x0, double z0, double x)
{
    double k = sp_display_k(d);
    double th = d->reference_angle_deg * M_PI / 180.0;
    return k * hypot(x - x0, z0) - k * x * sin(th);
}

static void check_bounds(const sp_display *d, double x0, double z0)
{
    double lo, hi;
    CHECK(sp_nyquist_interval(d, x0, z0, &lo, &hi));
    double fmax = 1.0 / (2.0 * d->pitch_mm);
    double h = 1e-7; /* mm: central difference step */
    double xs[2] = {lo, hi};
    for (int i = 0; i < 2; i++) {
        if (!isfinite(xs[i]))
            continue;
        double f = (phase(d, x0, z0, xs[i] + h) - phase(d, x0, z0, xs[i] - h)) /
                   (2 * h) / (2 * M_PI);
        double expect = (d->nyquist == SP_NYQUIST_SINGLE_SIDEBAND && i == 0) ? 0.0
                        : (i == 0 ? -fmax : fmax);
        CHECK_MSG(fabs(f - expect) < 1e-3 * fmax, "theta %g x0 %g z0 %g end %d: f %g want %g",
                  d->reference_angle_deg, x0, z0, i, f, expect);
    }
}

TEST(nyquist_bounds_match_numerical_derivative)
{
    sp_display d;
    sp_display_default(&d);
    double angles[] = {0, 5, -12, 30, -60};
    for (int n = 0; n < 2; n++) {
        d.nyquist = n ? SP_NYQUIST_SINGLE_SIDEBAND : SP_NYQUIST_SEED;
        for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++) {
            d.reference_angle_deg = angles[a];
            check_bounds(&d, 1.5, -20.0);
            check_bounds(&d, -3.0, -2.5);
        }
    }
    /* Steep reference: one bound runs off to infinity (grazing emission). */
    d.nyquist = SP_NYQUIST_SEED;
    d.reference_angle_deg = 80;
    double lo, hi;
    CHECK(sp_nyquist_interval(&d, 0, -10, &lo, &hi));
    CHECK(isinf(hi) && hi > 0 && isfinite(lo));
}

TEST(json_round_trip_is_exact)
{
    sp_display d, e;
    memset(&d, 0, sizeof d); /* padding too: the structs are compared whole */
    memset(&e, 0, sizeof e);
    sp_display_default(&d);
    d.pitch_mm = 150.0 / 262144.0; /* not a short decimal */
    d.reference_angle_deg = -9.0971;
    d.scanplane_spacing_mm = 25.6 / 192.0;
    d.falloff = SP_FALLOFF_INVERSE_SQRT_R;
    d.intensity = SP_INTENSITY_FULL;
    d.nyquist = SP_NYQUIST_SINGLE_SIDEBAND;
    d.reference_amplitude = 0.3;
    FILE *f = fopen("disp_rt.json", "wb");
    CHECK(f != NULL);
    if (!f)
        return;
    fputs("{\"display\": ", f);
    sp_display_write_json(&d, f, 4);
    fputs("}\n", f);
    fclose(f);
    sp_display_default(&e);
    CHECK(sp_display_load(&ctx, &e, "disp_rt.json") == SP_OK);
    CHECK(memcmp(&d, &e, sizeof d) == 0);
}

int main(void)
{
    sp_context_init(&ctx);
    RUN(defaults_are_mark1);
    RUN(set_keys_and_errors);
    RUN(yaml_file_and_errors);
    RUN(nyquist_bounds_match_numerical_derivative);
    RUN(json_round_trip_is_exact);
    return sp_test_summary();
}
