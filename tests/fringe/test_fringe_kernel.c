/* test_fringe_kernel.c -- the fast backend's two formulations, the phase
 * recurrence (default) and the block-polynomial baseline ("horner"), each
 * with every instruction-set build this CPU runs, held to the reference:
 *   - the recurrence's documented error bound per sample (fringe_fast.c:
 *     <= 1e-5 of the emitter's a g(r)) on single emitters from 0.45 mm to
 *     0.4 m deep, all fall-offs, several reference angles, constant and
 *     linear amplitudes -- a bound on the worst sample, not an average;
 *   - relative RMS <= 1e-4 on random lines (custom amplitudes, regions);
 *   - runs that start and end at every offset of the vector grid, with the
 *     same support as the reference (the masked lanes add nothing);
 *   - the hand-over: points too shallow for the recurrence are computed by
 *     the baseline (bit-identical), deeper ones are not. */
#include "harness.h"
#include "fringe/fringe.h"
#include "fringe/fringe_internal.h"
#include "fringe_test_util.h"

#include <stdlib.h>

static sp_context ctx;

static const int KERNELS[2] = {FR_KERNEL_RECURRENCE, FR_KERNEL_HORNER};

/* Worst |fast - ref| / (2 A_R a_max g(r)) over the samples of a one-emitter
 * line, where the emitter contributes. */
static double worst_sample_error(const sp_display *d, const sp_emitter *e,
                                 const double *fast, const double *ref)
{
    double worst = 0, amax = fmax(fabs(e->amplitude),
                                  e->amp.kind == SP_AMP_LINEAR ? fabs(e->amp.a_end) : 0);
    for (int i = 0; i < d->samples; i++) {
        double x = ft_x(d, i), r = hypot(x - e->x, e->z);
        double scale = 2 * d->reference_amplitude * amax * ft_g(d, r);
        double err = fabs(fast[i] - ref[i]) / scale;
        worst = err > worst ? err : worst;
    }
    return worst;
}

TEST(recurrence_meets_its_per_sample_bound)
{
    const double depths[] = {0.45, 0.8, 2.0, 5.0, 11.0, 30.0, 100.0, 400.0};
    const double thetas[] = {0.0, 12.0, -9.1};
    double *ref = malloc(sizeof(double) * 32768), *fast = malloc(sizeof(double) * 32768);
    double worst = 0;
    int cases = 0;
    for (int isa = FR_ISA_BASE; isa <= FR_ISA_V4; isa++) {
        if (!fr_fast_isa_available(isa))
            continue;
        for (int zi = 0; zi < 8; zi++)
            for (int th = 0; th < 3; th++)
                for (int fo = 0; fo < 3; fo++) {
                    sp_display d;
                    sp_display_default(&d);
                    d.samples = depths[zi] > 50 ? 32768 : 8192;
                    d.reference_angle_deg = thetas[th];
                    d.falloff = (sp_falloff)fo;
                    d.reference_amplitude = 0.7;
                    sp_emitter e = sp_emitter_make(0.37 - 0.11 * zi, -depths[zi],
                                                   0.8, 0.3 + zi);
                    if ((zi + th + fo) % 2) {
                        e.amp.kind = SP_AMP_LINEAR;
                        e.amp.a_end = 0.25;
                    }
                    sp_line line = {1, 1, &e, NULL};
                    CHECK(sp_fringe_line(&ctx, &d, &line, SP_BACKEND_REFERENCE, ref) == SP_OK);
                    CHECK(fr_fringe_line_kernel(&ctx, &d, &line, isa, FR_KERNEL_RECURRENCE,
                                                fast) == SP_OK);
                    double err = worst_sample_error(&d, &e, fast, ref);
                    CHECK_MSG(err <= 1e-5, "%s z = %g theta %g falloff %d: worst sample "
                              "error %.3g of a g", fr_fast_isa_name(isa), depths[zi],
                              thetas[th], fo, err);
                    worst = err > worst ? err : worst;
                    cases++;
                }
    }
    printf("  recurrence, worst sample error over %d single-emitter lines: %.3g of a g "
           "(bound 1e-5)\n", cases, worst);
    free(ref);
    free(fast);
}

/* A custom amplitude: 1 + 0.5 sin(3 x). */
static void wavy_fill(const sp_emitter *e, const void *params, double x_lo,
                      double x_hi, double x_first, double dx, int n, float *out)
{
    for (int i = 0; i < n; i++)
        out[i] = (float)(1.0 + 0.5 * sin(3.0 * (x_first + i * dx)));
}

static void random_line(unsigned long long *rng, const sp_display *d, int npts,
                        sp_pointset *ps)
{
    double half = 0.5 * d->samples * d->pitch_mm;
    for (int p = 0; p < npts; p++) {
        double z = -(0.3 + 80.0 * pow(sp_test_rand(rng), 2));
        double x = (2.2 * sp_test_rand(rng) - 1.1) * half;
        sp_emitter e = sp_emitter_make(x, z, 0.2 + sp_test_rand(rng),
                                       2 * M_PI * sp_test_rand(rng));
        double kind = sp_test_rand(rng);
        if (kind < 0.25) {
            e.amp.kind = SP_AMP_LINEAR;
            e.amp.a_end = 2.0 * sp_test_rand(rng);
        } else if (kind < 0.45) {
            e.amp.kind = SP_AMP_CUSTOM;
            e.amp.fill = wavy_fill;
        }
        sp_extent reg[2];
        if (sp_test_rand(rng) < 0.4) {
            double a = -half + 2 * half * sp_test_rand(rng);
            double b = a + half * sp_test_rand(rng);
            reg[0] = (sp_extent){a, b};
            reg[1] = (sp_extent){b + 0.01, b + 0.01 + half * sp_test_rand(rng)};
            e.nregions = 2;
            e.regions = reg;
        }
        CHECK(sp_pointset_add(ps, 0, &e) == SP_OK);
    }
}

TEST(both_kernels_every_build_match_reference)
{
    unsigned long long rng = 0x5eedULL;
    double worst[2][3] = {{0}};
    for (int in = 0; in < 2; in++)
        for (int fo = 0; fo < 3; fo++)
            for (int ny = 0; ny < 2; ny++) {
                sp_display d = ft_display(6000, ny ? -9.1 : 4.0);
                d.intensity = (sp_intensity)in;
                d.falloff = (sp_falloff)fo;
                d.nyquist = (sp_nyquist)ny;
                sp_pointset ps;
                sp_pointset_init(&ps, 1);
                random_line(&rng, &d, 40, &ps);
                double *ref = malloc(sizeof(double) * d.samples);
                double *fast = malloc(sizeof(double) * d.samples);
                CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, ref) ==
                      SP_OK);
                for (int k = 0; k < 2; k++)
                    for (int isa = FR_ISA_BASE; isa <= FR_ISA_V4; isa++) {
                        if (!fr_fast_isa_available(isa)) {
                            CHECK(fr_fringe_line_kernel(&ctx, &d, &ps.lines[0], isa,
                                                        KERNELS[k], fast) ==
                                  SP_ERR_UNSUPPORTED);
                            continue;
                        }
                        CHECK(fr_fringe_line_kernel(&ctx, &d, &ps.lines[0], isa,
                                                    KERNELS[k], fast) == SP_OK);
                        double e = ft_rel_rms(fast, ref, d.samples);
                        CHECK_MSG(e <= 1e-4, "%s %s intensity %d falloff %d: relative "
                                  "RMS %.3g", fr_fast_kernel_name(KERNELS[k]),
                                  fr_fast_isa_name(isa), in, fo, e);
                        worst[k][isa] = e > worst[k][isa] ? e : worst[k][isa];
                    }
                free(ref);
                free(fast);
                sp_pointset_free(&ps);
            }
    for (int k = 0; k < 2; k++)
        for (int isa = FR_ISA_BASE; isa <= FR_ISA_V4; isa++)
            if (fr_fast_isa_available(isa))
                printf("  %-18s %-24s worst relative RMS %.3g\n",
                       fr_fast_kernel_name(KERNELS[k]), fr_fast_isa_name(isa),
                       worst[k][isa]);
}

/* Visible regions starting and ending at every sample offset modulo 16 (the
 * widest vector grid) and of every short length: the head and tail masks. */
TEST(runs_at_every_grid_offset)
{
    sp_display d = ft_display(2048, 2.0);
    d.intensity = SP_INTENSITY_FULL;
    sp_pointset ps;
    sp_pointset_init(&ps, 1);
    for (int p = 0; p < 48; p++) {
        int i0 = 100 + 37 * p, len = 1 + (p * 7) % 45;
        sp_extent reg = {ft_x(&d, i0) - 0.25 * d.pitch_mm,
                         ft_x(&d, i0 + len - 1) + 0.25 * d.pitch_mm};
        sp_emitter e = sp_emitter_make(ft_x(&d, i0), -(4.0 + p), 1.0, 0.2 * p);
        e.nregions = 1;
        e.regions = &reg;
        CHECK(sp_pointset_add(&ps, 0, &e) == SP_OK);
    }
    double ref[2048], fast[2048];
    CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, ref) == SP_OK);
    for (int isa = FR_ISA_BASE; isa <= FR_ISA_V4; isa++) {
        if (!fr_fast_isa_available(isa))
            continue;
        CHECK(fr_fringe_line_kernel(&ctx, &d, &ps.lines[0], isa, FR_KERNEL_RECURRENCE,
                                    fast) == SP_OK);
        double e = ft_rel_rms(fast, ref, d.samples);
        CHECK_MSG(e <= 1e-5, "%s: relative RMS %.3g", fr_fast_isa_name(isa), e);
        int same_support = 1;
        double A2 = d.reference_amplitude * d.reference_amplitude;
        for (int i = 0; i < d.samples; i++)
            same_support &= (ref[i] == A2) == (fast[i] == A2);
        CHECK_MSG(same_support, "%s: samples outside the runs changed",
                  fr_fast_isa_name(isa));
    }
    sp_pointset_free(&ps);
}

/* Points shallower than the recurrence's shortest block go to the baseline
 * (bit-identical output); deep ones do not (the outputs differ). */
TEST(shallow_points_go_to_the_baseline)
{
    sp_display d = ft_display(4096, 0.0);
    double rec[4096], hor[4096];
    for (int deep = 0; deep < 2; deep++) {
        sp_pointset ps;
        sp_pointset_init(&ps, 1);
        for (int p = 0; p < 6; p++) {
            double z = deep ? -(3.0 + p) : -(0.01 + 0.025 * p);
            sp_emitter e = sp_emitter_make(-1.5 + 0.6 * p, z, 1.0, p);
            CHECK(sp_pointset_add(&ps, 0, &e) == SP_OK);
        }
        for (int isa = FR_ISA_BASE; isa <= FR_ISA_V4; isa++) {
            if (!fr_fast_isa_available(isa))
                continue;
            CHECK(fr_fringe_line_kernel(&ctx, &d, &ps.lines[0], isa, FR_KERNEL_RECURRENCE,
                                        rec) == SP_OK);
            CHECK(fr_fringe_line_kernel(&ctx, &d, &ps.lines[0], isa, FR_KERNEL_HORNER,
                                        hor) == SP_OK);
            int same = !memcmp(rec, hor, sizeof rec);
            CHECK_MSG(same == !deep, "%s, %s points: recurrence and baseline outputs are "
                      "%s", fr_fast_isa_name(isa), deep ? "deep" : "shallow",
                      same ? "identical" : "different");
        }
        sp_pointset_free(&ps);
    }
}

int main(void)
{
    sp_context_init(&ctx);
    RUN(recurrence_meets_its_per_sample_bound);
    RUN(both_kernels_every_build_match_reference);
    RUN(runs_at_every_grid_offset);
    RUN(shallow_points_go_to_the_baseline);
    return sp_test_summary();
}
