/* test_display_presets.c -- the clean default display (single sideband with
 * the reference tilted to centre the band) and the seed's configuration one
 * preset away, for every preset; the centred reference following pitch and
 * wavelength. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

/* The centred tilt written out: the single-sideband band of direction sines
 * [sin t, sin t + lambda / (2 pitch)] has its middle at 0. */
static double centred_deg(double lambda_nm, double pitch_mm)
{
    return -asin(lambda_nm * 1e-6 / (4.0 * pitch_mm)) * 180.0 / M_PI;
}

/* Middle of the display's direction-sine band, from its Nyquist interval:
 * the sines seen from a point at depth 1 mm to the interval's ends. */
static double band_middle(const sp_display *d)
{
    double lo, hi;
    CHECK(sp_nyquist_interval(d, 0.0, -1.0, &lo, &hi));
    return 0.5 * (lo / hypot(lo, 1.0) + hi / hypot(hi, 1.0));
}

static int same_display(const sp_display *a, const sp_display *b)
{
    return a->scanplanes == b->scanplanes && a->samples == b->samples &&
           a->pitch_mm == b->pitch_mm && a->wavelength_nm == b->wavelength_nm &&
           a->reference_angle_deg == b->reference_angle_deg &&
           a->scanplane_spacing_mm == b->scanplane_spacing_mm &&
           a->viewer_distance_mm == b->viewer_distance_mm && a->falloff == b->falloff &&
           a->intensity == b->intensity && a->reference_amplitude == b->reference_amplitude &&
           a->nyquist == b->nyquist;
}

TEST(default_is_clean_mark1)
{
    sp_display d, p;
    sp_display_default(&d);
    CHECK(d.nyquist == SP_NYQUIST_SINGLE_SIDEBAND);
    CHECK_NEAR(d.reference_angle_deg, centred_deg(632.8, 0.001), 1e-12);
    CHECK_NEAR(d.reference_angle_deg, -9.10243, 1e-5);
    CHECK_NEAR(band_middle(&d), 0.0, 1e-12);
    CHECK(sp_display_preset(&ctx, &p, "mark1") == SP_OK);
    CHECK(same_display(&d, &p));
}

TEST(every_preset_has_a_clean_and_a_seed_form)
{
    const char *names[3] = {"mark1", "mark1-192", "mark2"};
    const int lines[3] = {64, 192, 144};
    for (int i = 0; i < 3; i++) {
        sp_display c, s;
        char seed[32];
        snprintf(seed, sizeof seed, "%s-seed", names[i]);
        CHECK(sp_display_preset(&ctx, &c, names[i]) == SP_OK);
        CHECK(sp_display_preset(&ctx, &s, seed) == SP_OK);
        CHECK(c.scanplanes == lines[i] && s.scanplanes == lines[i]);
        CHECK(c.samples == s.samples && c.pitch_mm == s.pitch_mm &&
              c.scanplane_spacing_mm == s.scanplane_spacing_mm);
        CHECK(c.nyquist == SP_NYQUIST_SINGLE_SIDEBAND && s.nyquist == SP_NYQUIST_SEED);
        CHECK_NEAR(c.reference_angle_deg, centred_deg(c.wavelength_nm, c.pitch_mm), 1e-12);
        CHECK_NEAR(band_middle(&c), 0.0, 1e-12);
        CHECK(s.reference_angle_deg == 0.0);
        CHECK(sp_display_validate(&ctx, &c) == SP_OK && sp_display_validate(&ctx, &s) == SP_OK);
    }
    /* mark2: 0.572 um pitch, 16.05 degrees */
    sp_display m;
    CHECK(sp_display_preset(&ctx, &m, "mark2") == SP_OK);
    CHECK_NEAR(m.reference_angle_deg, -16.0499, 1e-4);
    /* the seed's own configuration: what the seed computed */
    sp_display s;
    CHECK(sp_display_preset(&ctx, &s, "mark1-seed") == SP_OK);
    CHECK(s.scanplanes == 64 && s.samples == 32768 && s.pitch_mm == 0.001 &&
          s.wavelength_nm == 632.8 && s.falloff == SP_FALLOFF_INVERSE_R &&
          s.intensity == SP_INTENSITY_BIPOLAR);
}

TEST(unknown_presets_list_the_known_ones)
{
    sp_display d;
    sp_display_default(&d);
    const char *bad[4] = {"mark3", "mark1_seed", "seed", "mark1-seed-seed"};
    for (int i = 0; i < 4; i++) {
        CHECK(sp_display_preset(&ctx, &d, bad[i]) == SP_ERR_INVALID);
        CHECK_MSG(strstr(ctx.error, bad[i]) && strstr(ctx.error, "mark1-seed"), "%s",
                  ctx.error);
    }
    CHECK(sp_display_preset(&ctx, &d, "mark1_seed") == SP_ERR_INVALID);
    CHECK_MSG(strstr(ctx.error, "did you mean 'mark1-seed'"), "%s", ctx.error);
    CHECK(sp_display_preset(&ctx, &d, "mark-2") == SP_ERR_INVALID);
    CHECK_MSG(strstr(ctx.error, "did you mean 'mark2'"), "%s", ctx.error);
    sp_display e;
    sp_display_default(&e);
    CHECK(same_display(&d, &e)); /* a refused preset changes nothing */
}

TEST(centred_reference_follows_pitch_and_wavelength)
{
    sp_display d;
    sp_display_default(&d);
    CHECK(sp_display_set(&ctx, &d, "wavelength_nm", "532") == SP_OK);
    CHECK_NEAR(d.reference_angle_deg, centred_deg(532, 0.001), 1e-12);
    CHECK(sp_display_set(&ctx, &d, "pitch_mm", "0.0005") == SP_OK);
    CHECK_NEAR(d.reference_angle_deg, centred_deg(532, 0.0005), 1e-12);
    CHECK_NEAR(band_middle(&d), 0.0, 1e-12);
    /* an explicit angle is kept, whatever follows */
    CHECK(sp_display_set(&ctx, &d, "reference_angle_deg", "-5") == SP_OK);
    CHECK(sp_display_set(&ctx, &d, "wavelength_nm", "632.8") == SP_OK);
    CHECK(d.reference_angle_deg == -5.0);
    /* the seed's zero reference stays zero */
    CHECK(sp_display_preset(&ctx, &d, "mark1-seed") == SP_OK);
    CHECK(sp_display_set(&ctx, &d, "wavelength_nm", "532") == SP_OK);
    CHECK(d.reference_angle_deg == 0.0);
    /* in a file, order of keys as written; the preset first */
    sp_test_write("disp_centred.yaml",
                  "display:\n  wavelength_nm: 532\n  preset: mark1\n  samples: 1024\n");
    sp_display_default(&d);
    CHECK(sp_display_load(&ctx, &d, "disp_centred.yaml") == SP_OK);
    CHECK_NEAR(d.reference_angle_deg, centred_deg(532, 0.001), 1e-12);
    sp_test_write("disp_seedfile.yaml", "display:\n  preset: mark1-seed\n");
    CHECK(sp_display_load(&ctx, &d, "disp_seedfile.yaml") == SP_OK);
    CHECK(d.nyquist == SP_NYQUIST_SEED && d.reference_angle_deg == 0.0);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(default_is_clean_mark1);
    RUN(every_preset_has_a_clean_and_a_seed_form);
    RUN(unknown_presets_list_the_known_ones);
    RUN(centred_reference_follows_pitch_and_wavelength);
    return sp_test_summary();
}
