/* test_fringe_knots.c -- knotted amplitudes (SP_AMP_KNOTS):
 *   - sp_amp_knots_eval against the interpolant written out in the test from
 *     its definition (Hermite basis, difference slopes), passing through the
 *     knots, reproducing quadratics, with a continuous slope;
 *   - the documented error bound D^3/12 |f'''| + D^4/384 |f''''| holds for a
 *     smooth amplitude sampled at knots, and is within 20x of the error;
 *   - the reference backend applies it across the contribution range (the
 *     amplitude read back from the fringe of one point);
 *   - fast (both formulations, every build) vs reference on knotted points;
 *   - the seed's three-line test at fringe level: the middle line's
 *     amplitude runs from its left neighbour's to its right neighbour's;
 *   - bad knots are refused. */
#include "harness.h"
#include "fringe/fringe.h"
#include "fringe/fringe_fast_internal.h" /* fr_pick_isa */
#include "fringe_test_util.h"

#include <stdlib.h>

static sp_context ctx;

/* The interpolant from its definition (docs/fringe.md), independently of
 * the library: Hermite basis functions and difference slopes. */
static double slope_def(const double *a, int n, int k)
{
    if (n == 2)
        return a[1] - a[0];
    if (k == 0)
        return (-3 * a[0] + 4 * a[1] - a[2]) / 2;
    if (k == n - 1)
        return (3 * a[n - 1] - 4 * a[n - 2] + a[n - 3]) / 2;
    return (a[k + 1] - a[k - 1]) / 2;
}

static double interp_def(const double *a, int n, double w)
{
    double t = w * (n - 1);
    int i = (int)floor(t);
    i = i < 0 ? 0 : i > n - 2 ? n - 2 : i;
    double u = t - i;
    double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
    double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
    return h00 * a[i] + h10 * slope_def(a, n, i) + h01 * a[i + 1] + h11 * slope_def(a, n, i + 1);
}

TEST(interpolant_matches_its_definition)
{
    unsigned long long rng = 3;
    double a[40], worst = 0;
    for (int n = 2; n <= 40; n += 1 + n / 8) {
        for (int k = 0; k < n; k++)
            a[k] = 2 * sp_test_rand(&rng) - 0.5;
        for (int q = 0; q <= 1000; q++) {
            double w = q / 1000.0;
            worst = fmax(worst, fabs(sp_amp_knots_eval(a, n, w) - interp_def(a, n, w)));
        }
        /* Through every knot. */
        for (int k = 0; k < n; k++)
            CHECK_NEAR(sp_amp_knots_eval(a, n, (double)k / (n - 1)), a[k], 1e-12);
        /* A continuous first derivative at the inner knots. */
        for (int k = 1; k < n - 1; k++) {
            double w = (double)k / (n - 1), h = 1e-7 / (n - 1);
            double left = (sp_amp_knots_eval(a, n, w) - sp_amp_knots_eval(a, n, w - h)) / h;
            double right = (sp_amp_knots_eval(a, n, w + h) - sp_amp_knots_eval(a, n, w)) / h;
            CHECK_NEAR(left, right, 1e-4 * (n - 1) * (1 + fabs(left)));
        }
    }
    CHECK_MSG(worst <= 1e-12, "worst difference from the definition %.3g", worst);
    /* Quadratics come out exactly, and 2 knots give the straight line. */
    for (int n = 3; n <= 9; n++) {
        for (int k = 0; k < n; k++) {
            double w = (double)k / (n - 1);
            a[k] = 0.3 - 1.7 * w + 2.2 * w * w;
        }
        for (int q = 0; q <= 200; q++) {
            double w = q / 200.0;
            CHECK_NEAR(sp_amp_knots_eval(a, n, w), 0.3 - 1.7 * w + 2.2 * w * w, 1e-12);
        }
    }
    const double line[2] = {0.4, 1.9};
    CHECK_NEAR(sp_amp_knots_eval(line, 2, 0.3), 0.4 + 1.5 * 0.3, 1e-15);
    CHECK(isnan(sp_amp_knots_eval(line, 1, 0.3)));
}

/* f(x) = 1 + 0.6 sin(kx + 0.3) on [0, L]: |f'''| <= 0.6 k^3, |f''''| <= 0.6 k^4. */
TEST(error_bound_holds_and_is_tight)
{
    const double L = 12.0, kx = 2 * M_PI / 5.0;
    double a[200];
    for (int n = 4; n <= 200; n = n * 3 / 2) {
        for (int k = 0; k < n; k++)
            a[k] = 1 + 0.6 * sin(kx * L * k / (n - 1) + 0.3);
        double worst = 0;
        for (int q = 0; q <= 20000; q++) {
            double w = q / 20000.0;
            worst = fmax(worst, fabs(sp_amp_knots_eval(a, n, w) - (1 + 0.6 * sin(kx * L * w + 0.3))));
        }
        double bound = sp_amp_knots_error_bound(n, L, 0.6 * pow(kx, 3), 0.6 * pow(kx, 4));
        CHECK_MSG(worst <= bound, "%d knots: error %.3g above the bound %.3g", n, worst, bound);
        if (n >= 9)
            CHECK_MSG(worst >= bound / 20, "%d knots: error %.3g, bound %.3g is loose", n,
                      worst, bound);
        printf("  %3d knots (spacing %.3f mm): max error %.3g, bound %.3g\n", n, L / (n - 1),
               worst, bound);
    }
}

/* The amplitude the reference backend applies, read back by dividing the
 * closed form of a unit point out of the fringe of one knotted point. */
TEST(reference_applies_knots_across_the_range)
{
    sp_display d = ft_display(4096, 5.0);
    const double x0 = -0.3, z0 = -2.5, phi = 0.7;
    const double knots[5] = {0.4, 1.3, 0.2, 0.9, 1.9};
    sp_emitter e = sp_emitter_make(x0, z0, 123.0 /* not used */, phi);
    e.amp.kind = SP_AMP_KNOTS;
    e.amp.nknots = 5;
    e.amp.knots = knots;
    double xlo, xhi;
    CHECK(sp_emitter_range(&d, &e, &xlo, &xhi));
    sp_line l = {1, 1, &e, NULL};
    double out[4096];
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_REFERENCE, out) == SP_OK);
    double worst = 0;
    int used = 0;
    for (int i = 0; i < d.samples; i++) {
        double x = ft_x(&d, i);
        double unit = 2 * creal(ft_u(&d, x0, z0, 1.0, phi, x));
        if (x < xlo || x > xhi || fabs(unit) < 0.3 * 2 / hypot(x - x0, z0))
            continue;
        double want = interp_def(knots, 5, (x - xlo) / (xhi - xlo));
        worst = fmax(worst, fabs(out[i] / unit - want));
        used++;
    }
    CHECK(used > 500);
    CHECK_MSG(worst <= 1e-9, "amplitude off by %.3g", worst);
}

/* Knotted, linear and constant points mixed, with regions: fast vs
 * reference for both formulations and every build. */
TEST(fast_matches_reference_on_knotted_points)
{
    unsigned long long rng = 99;
    double knots[30][17];
    for (int in = 0; in < 2; in++) {
        sp_display d = ft_display(5000, in ? 3.0 : -9.1);
        d.intensity = (sp_intensity)in;
        d.nyquist = in ? SP_NYQUIST_SEED : SP_NYQUIST_SINGLE_SIDEBAND;
        sp_pointset ps;
        sp_pointset_init(&ps, 1);
        double half = 0.5 * d.samples * d.pitch_mm;
        for (int p = 0; p < 30; p++) {
            sp_emitter e = sp_emitter_make((2.2 * sp_test_rand(&rng) - 1.1) * half,
                                           -(0.3 + 40 * pow(sp_test_rand(&rng), 2)), 1.0,
                                           6 * sp_test_rand(&rng));
            if (p % 3 != 2) {
                e.amp.kind = SP_AMP_KNOTS;
                e.amp.nknots = 2 + p % 16;
                for (int k = 0; k < e.amp.nknots; k++)
                    knots[p][k] = 0.2 + sp_test_rand(&rng);
                e.amp.knots = knots[p];
            } else {
                e.amp.kind = SP_AMP_LINEAR;
                e.amp.a_end = 0.1;
            }
            sp_extent reg = {-half + half * sp_test_rand(&rng), half * sp_test_rand(&rng)};
            if (p % 4 == 0) {
                e.nregions = 1;
                e.regions = &reg;
            }
            CHECK(sp_pointset_add(&ps, 0, &e) == SP_OK);
        }
        double *ref = malloc(sizeof(double) * d.samples), *fast = malloc(sizeof(double) * d.samples);
        CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, ref) == SP_OK);
        for (int k = 0; k < 2; k++)
            for (int isa = FR_ISA_BASE; isa <= FR_ISA_V4; isa++) {
                if (!fr_fast_isa_available(isa))
                    continue;
                int kernel = k ? FR_KERNEL_HORNER : FR_KERNEL_RECURRENCE;
                CHECK(fr_fringe_line_kernel(&ctx, &d, &ps.lines[0], isa, kernel, fast) ==
                      SP_OK);
                double e = ft_rel_rms(fast, ref, d.samples);
                CHECK_MSG(e <= (k ? 1e-4 : 1e-5), "%s %s intensity %d: relative RMS %.3g",
                          fr_fast_kernel_name(kernel), fr_fast_isa_name(isa), in, e);
                if (isa == fr_pick_isa(-1))
                    printf("  %s, intensity %d: relative RMS %.3g\n",
                           fr_fast_kernel_name(kernel), in, e);
            }
        free(ref);
        free(fast);
        sp_pointset_free(&ps);
    }
}

/* The seed's three-line test (section 5.3.2) at fringe level: three points
 * at one depth, the outer two of constant amplitude A_L and A_R, the middle
 * one knotted from A_L to A_R across its range: at the low-x end of its
 * range (seen from the left of the view zone) it has its left neighbour's
 * amplitude, at the high-x end its right neighbour's. */
TEST(seed_three_lines_at_fringe_level)
{
    sp_display d = ft_display(8192, 0.0);
    d.reference_amplitude = 1.0;
    d.nyquist = SP_NYQUIST_SEED;
    const double AL = 0.3, AR = 1.2, z = -6.0;
    const double knots[4] = {AL, AL + (AR - AL) / 3, AL + 2 * (AR - AL) / 3, AR};
    sp_emitter mid = sp_emitter_make(0.0, z, 1.0, 0.0);
    mid.amp.kind = SP_AMP_KNOTS;
    mid.amp.nknots = 4;
    mid.amp.knots = knots;
    double xlo, xhi;
    CHECK(sp_emitter_range(&d, &mid, &xlo, &xhi));
    sp_line l = {1, 1, &mid, NULL};
    double *out = malloc(sizeof(double) * d.samples);
    for (int b = 0; b < 2; b++) {
        CHECK(sp_fringe_line(&ctx, &d, &l, b ? SP_BACKEND_FAST : SP_BACKEND_REFERENCE, out) ==
              SP_OK);
        /* The amplitude within 10 um of each end: the fringe divided by a
         * unit point's closed form (where that is not near a zero). */
        double a_lo = 0, a_hi = 0;
        int n_lo = 0, n_hi = 0;
        for (int i = 0; i < d.samples; i++) {
            double x = ft_x(&d, i);
            double unit = 2 * creal(ft_u(&d, 0.0, z, 1.0, 0.0, x));
            if (fabs(unit) < 0.3 * 2 / hypot(x, z))
                continue;
            if (x >= xlo && x < xlo + 0.01) {
                a_lo += out[i] / unit;
                n_lo++;
            }
            if (x <= xhi && x > xhi - 0.01) {
                a_hi += out[i] / unit;
                n_hi++;
            }
        }
        CHECK(n_lo > 2 && n_hi > 2);
        a_lo /= n_lo > 0 ? n_lo : 1;
        a_hi /= n_hi > 0 ? n_hi : 1;
        CHECK_MSG(fabs(a_lo - AL) < 0.02 * AL && fabs(a_hi - AR) < 0.02 * AR,
                  "backend %d: amplitude %.4g at the left end (want %.4g), %.4g at the "
                  "right (want %.4g)", b, a_lo, AL, a_hi, AR);
    }
    free(out);
}

TEST(bad_knots_are_refused)
{
    sp_display d = ft_display(1024, 0.0);
    const double k[3] = {1, NAN, 2};
    sp_emitter e = sp_emitter_make(0, -5, 1, 0);
    e.amp.kind = SP_AMP_KNOTS;
    e.amp.nknots = 1;
    e.amp.knots = k;
    sp_line l = {1, 1, &e, NULL};
    double out[1024];
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_FAST, out) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "at least 2 knots"));
    e.amp.nknots = 3;
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_REFERENCE, out) == SP_ERR_RANGE);
    CHECK(strstr(ctx.error, "knot 1"));
    e.amp.knots = NULL;
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_FAST, out) == SP_ERR_INVALID);
}

int main(void)
{
    sp_context_init(&ctx);
    RUN(interpolant_matches_its_definition);
    RUN(error_bound_holds_and_is_tight);
    RUN(reference_applies_knots_across_the_range);
    RUN(fast_matches_reference_on_knotted_points);
    RUN(seed_three_lines_at_fringe_level);
    RUN(bad_knots_are_refused);
    return sp_test_summary();
}
