/* test_fringe_fast.c -- the fast backend held to the reference: relative RMS
 * error per line <= 1e-4 on random scenes (points whose Nyquist bounds fall
 * inside the hologram, points at its edges, shallow and deep points), for
 * every fall-off, both intensity modes, both Nyquist policies, several
 * reference angles, constant / linear / custom amplitudes and random visible
 * regions.  Also one line checked against the direct complex sum in the test. */
#include "harness.h"
#include "fringe/fringe.h"
#include "fringe/fringe_internal.h"
#include "fringe_test_util.h"

#include <stdlib.h>

static sp_context ctx;

/* A custom amplitude: 1 + 0.5 sin(3 x) (x in mm); reads params = scale. */
static void wavy_fill(const sp_emitter *e, const void *params, double x_lo,
                      double x_hi, double x_first, double dx, int n, float *out)
{
    double scale = *(const double *)params;
    for (int i = 0; i < n; i++)
        out[i] = (float)(scale * (1.0 + 0.5 * sin(3.0 * (x_first + i * dx))));
}

static const double WAVY_SCALE = 0.8;

/* A random emitter: depth between -0.5 and -60 mm, some with linear or
 * custom amplitude and random visible regions (extents in the hologram). */
static void random_line(unsigned long long *rng, const sp_display *d, int npts,
                        sp_pointset *ps, int j)
{
    double half = 0.5 * d->samples * d->pitch_mm;
    for (int p = 0; p < npts; p++) {
        double u = sp_test_rand(rng);
        double z = u < 0.15 ? -(0.5 + 2.0 * sp_test_rand(rng))
                            : -(1.0 + 59.0 * sp_test_rand(rng));
        double x = (2.4 * sp_test_rand(rng) - 1.2) * half; /* some off the edges */
        sp_emitter e = sp_emitter_make(x, z, 0.2 + sp_test_rand(rng),
                                       2 * M_PI * sp_test_rand(rng));
        double kind = sp_test_rand(rng);
        if (kind < 0.3) {
            e.amp.kind = SP_AMP_LINEAR;
            e.amp.a_end = 2.0 * sp_test_rand(rng);
        } else if (kind < 0.45) {
            e.amp.kind = SP_AMP_CUSTOM;
            e.amp.fill = wavy_fill;
            e.amp.params = &WAVY_SCALE;
        }
        sp_extent reg[3];
        if (sp_test_rand(rng) < 0.4) {
            double a = -half + 2 * half * sp_test_rand(rng);
            double b = a + half * sp_test_rand(rng);
            double c = b + 0.3 * half * sp_test_rand(rng);
            reg[0] = (sp_extent){a, b};
            reg[1] = (sp_extent){c, c + half * sp_test_rand(rng)};
            e.nregions = 2;
            e.regions = reg;
        } else if (sp_test_rand(rng) < 0.05) {
            e.nregions = 0;
        }
        CHECK(sp_pointset_add(ps, j, &e) == SP_OK);
    }
}

TEST(fast_matches_reference_on_random_scenes)
{
    unsigned long long rng = 0x9e3779b97f4a7c15ULL;
    const double thetas[] = {0.0, 12.0, -7.5};
    double worst = 0;
    int lines = 0;
    for (int fo = 0; fo < 3; fo++)
        for (int in = 0; in < 2; in++)
            for (int ny = 0; ny < 2; ny++)
                for (int th = 0; th < 3; th++) {
                    sp_display d = ft_display(4096, thetas[th]);
                    d.falloff = (sp_falloff)fo;
                    d.intensity = (sp_intensity)in;
                    d.nyquist = (sp_nyquist)ny;
                    d.reference_amplitude = 0.9;
                    sp_pointset ps;
                    sp_pointset_init(&ps, 1);
                    random_line(&rng, &d, 40, &ps, 0);
                    double *ref = malloc(sizeof(double) * d.samples);
                    double *fast = malloc(sizeof(double) * d.samples);
                    CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE,
                                         ref) == SP_OK);
                    CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_FAST,
                                         fast) == SP_OK);
                    double e = ft_rel_rms(fast, ref, d.samples);
                    CHECK_MSG(e <= 1e-4, "falloff %d intensity %d nyquist %d theta %g: "
                              "relative RMS %.3g", fo, in, ny, thetas[th], e);
                    if (e > worst)
                        worst = e;
                    lines++;
                    free(ref);
                    free(fast);
                    sp_pointset_free(&ps);
                }
    printf("  worst relative RMS error over %d lines: %.3g\n", lines, worst);
}

/* The real Mark I line (32768 samples at 1 um), points 5-60 mm deep over
 * +-20 mm as in `scanplane bench`: runs of up to ~30000 samples. */
TEST(fast_matches_reference_on_mark1_lines)
{
    unsigned long long rng = 77;
    for (int in = 0; in < 2; in++) {
        sp_display d;
        sp_display_default(&d);
        d.intensity = (sp_intensity)in;
        sp_pointset ps;
        sp_pointset_init(&ps, 1);
        for (int p = 0; p < 48; p++) {
            sp_emitter e = sp_emitter_make(-20 + 40 * sp_test_rand(&rng),
                                           -(5 + 55 * sp_test_rand(&rng)),
                                           0.2 + sp_test_rand(&rng),
                                           2 * M_PI * sp_test_rand(&rng));
            CHECK(sp_pointset_add(&ps, 0, &e) == SP_OK);
        }
        double *ref = malloc(sizeof(double) * d.samples);
        double *fast = malloc(sizeof(double) * d.samples);
        CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, ref) == SP_OK);
        CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_FAST, fast) == SP_OK);
        double e = ft_rel_rms(fast, ref, d.samples);
        CHECK_MSG(e <= 1e-4, "intensity %d: relative RMS %.3g", in, e);
        printf("  Mark I line, intensity %d: relative RMS %.3g\n", in, e);
        free(ref);
        free(fast);
        sp_pointset_free(&ps);
    }
}

/* Points whose Nyquist bound sits exactly on or next to a sample. */
TEST(fast_matches_reference_at_bounds)
{
    sp_display d = ft_display(2048, 3.0);
    sp_pointset ps;
    sp_pointset_init(&ps, 1);
    double xl, xh;
    for (int p = 0; p < 12; p++) {
        double z = -(0.7 + 0.9 * p);
        CHECK(sp_nyquist_interval(&d, 0.0, z, &xl, &xh));
        /* Shift the point so that its lower bound lands on sample 300 + p,
         * give or take a few ulps. */
        double x0 = ft_x(&d, 300 + 37 * p) - xl + (p % 3 - 1) * 1e-13;
        sp_emitter e = sp_emitter_make(x0, z, 1.0 + 0.1 * p, 0.3 * p);
        CHECK(sp_pointset_add(&ps, 0, &e) == SP_OK);
    }
    /* Points a few um to 0.1 mm behind the hologram: short blocks. */
    for (int p = 0; p < 8; p++) {
        double z = -0.002 * pow(1.7, p);
        sp_emitter e = sp_emitter_make(-0.8 + 0.2 * p, z, 0.05, 0.1 * p);
        CHECK(sp_pointset_add(&ps, 0, &e) == SP_OK);
    }
    double ref[2048], fast[2048];
    CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, ref) == SP_OK);
    CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_FAST, fast) == SP_OK);
    double e = ft_rel_rms(fast, ref, d.samples);
    CHECK_MSG(e <= 1e-4, "relative RMS %.3g", e);
    /* Both backends use the same sample runs: zero exactly where the other is. */
    int same_support = 1;
    for (int i = 0; i < d.samples; i++)
        same_support &= (ref[i] == 0.0) == (fast[i] == 0.0);
    CHECK(same_support);
    sp_pointset_free(&ps);
}

/* The fast line against a direct complex sum written in the test. */
TEST(fast_matches_direct_sum)
{
    sp_display d = ft_display(4096, 8.0);
    d.intensity = SP_INTENSITY_FULL;
    d.reference_amplitude = 0.6;
    const double pts[4][4] = {{-0.4, -2.5, 1.0, 0.1},
                              {0.9, -11.0, 0.7, 2.0},
                              {1.7, -0.8, 0.3, -1.0},
                              {-2.5, -40.0, 1.4, 0.5}};
    sp_pointset ps;
    sp_pointset_init(&ps, 1);
    for (int p = 0; p < 4; p++) {
        sp_emitter e = sp_emitter_make(pts[p][0], pts[p][1], pts[p][2], pts[p][3]);
        CHECK(sp_pointset_add(&ps, 0, &e) == SP_OK);
    }
    double *fast = malloc(sizeof(double) * d.samples);
    double *direct = malloc(sizeof(double) * d.samples);
    CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_FAST, fast) == SP_OK);
    for (int i = 0; i < d.samples; i++) {
        double x = ft_x(&d, i);
        double complex o = 0;
        for (int p = 0; p < 4; p++)
            if (ft_inside_nyquist(&d, pts[p][0], pts[p][1], x))
                o += ft_u(&d, pts[p][0], pts[p][1], pts[p][2], pts[p][3], x);
        /* |O + R|^2 with O R* = A_R U (U = o here), R = A_R e^{i k x sin}. */
        double st = sin(d.reference_angle_deg * M_PI / 180.0);
        double k = 2 * M_PI / (d.wavelength_nm * 1e-6);
        double complex R = d.reference_amplitude * cexp(I * k * x * st);
        double complex O = o * cexp(I * k * x * st);
        direct[i] = creal((O + R) * conj(O + R));
    }
    double e = ft_rel_rms(fast, direct, d.samples);
    CHECK_MSG(e <= 1e-4, "relative RMS %.3g", e);
    free(fast);
    free(direct);
    sp_pointset_free(&ps);
}

/* Every build of the fast loops this CPU runs (AVX-512, AVX2+FMA, SSE2)
 * against the reference on a random full-intensity line with all amplitude
 * kinds; the baseline build runs on every x86-64, so it is always checked. */
TEST(every_instruction_set_build_matches_reference)
{
    unsigned long long rng = 12345;
    int checked = 0;
    for (int fo = 0; fo < 3; fo++)
        for (int in = 0; in < 2; in++) {
            sp_display d = ft_display(4096, 6.0);
            d.falloff = (sp_falloff)fo;
            d.intensity = (sp_intensity)in;
            sp_pointset ps;
            sp_pointset_init(&ps, 1);
            random_line(&rng, &d, 30, &ps, 0);
            double *ref = malloc(sizeof(double) * d.samples);
            double *fast = malloc(sizeof(double) * d.samples);
            CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, ref) ==
                  SP_OK);
            for (int isa = FR_ISA_BASE; isa <= FR_ISA_V4; isa++) {
                if (!fr_fast_isa_available(isa)) {
                    CHECK(fr_fringe_line_isa(&ctx, &d, &ps.lines[0], isa, fast) ==
                          SP_ERR_UNSUPPORTED);
                    continue;
                }
                CHECK(fr_fringe_line_isa(&ctx, &d, &ps.lines[0], isa, fast) == SP_OK);
                double e = ft_rel_rms(fast, ref, d.samples);
                CHECK_MSG(e <= 1e-4, "%s falloff %d intensity %d: relative RMS %.3g",
                          fr_fast_isa_name(isa), fo, in, e);
                checked += isa == FR_ISA_BASE;
            }
            free(ref);
            free(fast);
            sp_pointset_free(&ps);
        }
    CHECK(checked == 6);
    for (int isa = FR_ISA_BASE; isa <= FR_ISA_V4; isa++)
        printf("  %s: %s\n", fr_fast_isa_name(isa),
               fr_fast_isa_available(isa) ? "checked" : "not on this CPU");
}

int main(void)
{
    sp_context_init(&ctx);
    printf("  fast backend ISA: %s\n", sp_fringe_fast_isa());
    RUN(fast_matches_reference_on_random_scenes);
    RUN(fast_matches_reference_on_mark1_lines);
    RUN(fast_matches_reference_at_bounds);
    RUN(fast_matches_direct_sum);
    RUN(every_instruction_set_build_matches_reference);
    return sp_test_summary();
}
