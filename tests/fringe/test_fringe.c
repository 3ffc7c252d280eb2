/* test_fringe.c -- the fringe of single points and small scenes against
 * closed forms written out in the test (fringe_test_util.h): one point, the
 * Nyquist bounds at fringe level, visible-region clipping, linearity, full
 * intensity against |O + R|^2 in complex arithmetic, the linear amplitude
 * function, and the three fall-offs.  Both backends are checked. */
#include "harness.h"
#include "fringe/fringe.h"
#include "fringe_test_util.h"

#include <stdlib.h>

static sp_context ctx;

static const sp_backend BACKENDS[2] = {SP_BACKEND_REFERENCE, SP_BACKEND_FAST};
/* Absolute tolerance relative to the peak 2 A_R a g: the reference is exact
 * to rounding, the fast backend to its float phase (~1e-5 rad). */
static const double TOL[2] = {1e-9, 2e-4};

static sp_line one_point_line(sp_emitter *e)
{
    sp_line l = {1, 1, e, NULL};
    return l;
}

/* Max |out - 2 A_R Re(u)| over samples, u = the closed form inside the
 * seed's Nyquist rule, 0 outside; also counts samples inside. */
static double max_err_one_point(const sp_display *d, const sp_emitter *e,
                                const double *out, int *inside)
{
    double worst = 0;
    *inside = 0;
    for (int i = 0; i < d->samples; i++) {
        double x = ft_x(d, i), want = 0;
        if (ft_inside_nyquist(d, e->x, e->z, x)) {
            want = 2 * d->reference_amplitude *
                   creal(ft_u(d, e->x, e->z, e->amplitude, e->phase, x));
            (*inside)++;
        }
        double err = fabs(out[i] - want);
        if (err > worst)
            worst = err;
    }
    return worst;
}

TEST(one_point_closed_form)
{
    sp_display d = ft_display(4096, 6.0);
    d.reference_amplitude = 0.7;
    /* Off-centre and shallow: both Nyquist bounds fall inside the line. */
    sp_emitter e = sp_emitter_make(0.37, -2.2, 1.3, 0.4);
    sp_line l = one_point_line(&e);
    double *out = malloc(sizeof(double) * d.samples);
    double peak = 2 * 0.7 * 1.3 / 2.2;
    for (int b = 0; b < 2; b++) {
        CHECK(sp_fringe_line(&ctx, &d, &l, BACKENDS[b], out) == SP_OK);
        int inside;
        double err = max_err_one_point(&d, &e, out, &inside);
        CHECK_MSG(err <= TOL[b] * peak, "backend %d: max error %.3g", b, err);
        CHECK(inside > 1000 && inside < d.samples - 100);
    }
    free(out);
}

/* Nothing outside the analytic bounds; the samples just inside are the
 * closed form (so nonzero); the local frequency there, from a numerical
 * derivative of the phase, is the Nyquist limit. */
TEST(nyquist_bounds_at_fringe_level)
{
    const double thetas[2] = {0.0, 11.0};
    for (int ny = 0; ny < 2; ny++)
        for (int th = 0; th < 2; th++) {
            sp_display d = ft_display(4096, thetas[th]);
            d.nyquist = (sp_nyquist)ny;
            double x0 = -0.21, z0 = -1.9;
            sp_emitter e = sp_emitter_make(x0, z0, 1.0, 0.0);
            sp_line l = one_point_line(&e);
            double out[4096];
            CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_REFERENCE, out) == SP_OK);
            int first = -1, last = -1;
            for (int i = 0; i < d.samples; i++)
                if (out[i] != 0.0) {
                    if (first < 0)
                        first = i;
                    last = i;
                }
            CHECK(first > 0 && last < d.samples - 1);
            if (first <= 0 || last >= d.samples - 1)
                continue;
            /* The contribution is contiguous and obeys the rule sample by sample. */
            for (int i = 0; i < d.samples; i++) {
                int in = ft_inside_nyquist(&d, x0, z0, ft_x(&d, i));
                if (!in)
                    CHECK_MSG(out[i] == 0.0, "sample %d written outside the bounds", i);
                else
                    CHECK_MSG(i >= first && i <= last, "sample %d inside but empty", i);
            }
            CHECK(!ft_inside_nyquist(&d, x0, z0, ft_x(&d, first - 1)));
            CHECK(!ft_inside_nyquist(&d, x0, z0, ft_x(&d, last + 1)));
            /* Local frequency between the last sample out and the first in. */
            double k = 2 * M_PI / (d.wavelength_nm * 1e-6), st = sin(thetas[th] * M_PI / 180);
            double fn = 1.0 / (2 * d.pitch_mm), hh = 1e-7;
            for (int side = 0; side < 2; side++) {
                double xb = side ? 0.5 * (ft_x(&d, last) + ft_x(&d, last + 1))
                                 : 0.5 * (ft_x(&d, first) + ft_x(&d, first - 1));
                double rp = hypot(xb + hh - x0, z0), rm = hypot(xb - hh - x0, z0);
                double dphi = (k * (rp - rm) - k * 2 * hh * st) / (2 * hh);
                double f = dphi / (2 * M_PI);
                double want = side ? fn : (ny == SP_NYQUIST_SINGLE_SIDEBAND ? 0.0 : -fn);
                /* Half a sample from the bound: f changes by f' p / 2. */
                double slope = z0 * z0 / pow(hypot(xb - x0, z0), 3) / (d.wavelength_nm * 1e-6);
                CHECK_MSG(fabs(f - want) <= 0.5 * slope * d.pitch_mm + 1e-3 * fn,
                          "nyquist %d theta %g side %d: f = %.6g, limit %.6g", ny,
                          thetas[th], side, f, want);
            }
        }
}

TEST(visible_region_clipping)
{
    sp_display d = ft_display(4096, 0.0);
    double x0 = 0.3, z0 = -2.0, xl, xh;
    CHECK(sp_nyquist_interval(&d, x0, z0, &xl, &xh));
    /* Two regions: one inside the range, one straddling its upper bound. */
    sp_extent reg[2] = {{-0.4, -0.1}, {0.8, 1.9}};
    sp_emitter e = sp_emitter_make(x0, z0, 1.0, 1.1);
    e.nregions = 2;
    e.regions = reg;
    sp_line l = one_point_line(&e);
    double out[4096];
    for (int b = 0; b < 2; b++) {
        CHECK(sp_fringe_line(&ctx, &d, &l, BACKENDS[b], out) == SP_OK);
        double worst = 0;
        int wrote_outside = 0, inside = 0;
        for (int i = 0; i < d.samples; i++) {
            double x = ft_x(&d, i);
            int vis = ft_inside_nyquist(&d, x0, z0, x) &&
                      ((x >= -0.4 && x <= -0.1) || (x >= 0.8 && x <= 1.9));
            double want = vis ? 2 * creal(ft_u(&d, x0, z0, 1.0, 1.1, x)) : 0.0;
            if (!vis && out[i] != 0.0)
                wrote_outside++;
            inside += vis;
            worst = fmax(worst, fabs(out[i] - want));
        }
        CHECK(wrote_outside == 0);
        CHECK(inside > 300);
        CHECK_MSG(worst <= TOL[b] * 1.0, "backend %d: max error %.3g", b, worst);
    }
    /* Zero regions: nothing at all. */
    e.nregions = 0;
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_FAST, out) == SP_OK);
    int any = 0;
    for (int i = 0; i < d.samples; i++)
        any |= out[i] != 0.0;
    CHECK(!any);
}

/* fringe(A ∪ B) = fringe(A) + fringe(B), bipolar, with an asymmetric scene. */
TEST(linearity)
{
    sp_display d = ft_display(4096, 4.0);
    const double A[3][4] = {{-1.1, -3.0, 1.0, 0.2}, {0.4, -7.5, 0.5, 1.0}, {1.6, -1.2, 0.8, 2.5}};
    const double B[2][4] = {{-0.2, -15.0, 1.2, -0.4}, {0.9, -0.9, 0.3, 0.9}};
    sp_pointset pa, pb, pab;
    sp_pointset_init(&pa, 1);
    sp_pointset_init(&pb, 1);
    sp_pointset_init(&pab, 1);
    for (int p = 0; p < 3; p++) {
        sp_emitter e = sp_emitter_make(A[p][0], A[p][1], A[p][2], A[p][3]);
        sp_pointset_add(&pa, 0, &e);
        sp_pointset_add(&pab, 0, &e);
    }
    for (int p = 0; p < 2; p++) {
        sp_emitter e = sp_emitter_make(B[p][0], B[p][1], B[p][2], B[p][3]);
        e.amp.kind = SP_AMP_LINEAR;
        e.amp.a_end = 0.1;
        sp_pointset_add(&pb, 0, &e);
        sp_pointset_add(&pab, 0, &e);
    }
    double *fa = malloc(sizeof(double) * 3 * d.samples), *fb = fa + d.samples,
           *fab = fb + d.samples;
    for (int b = 0; b < 2; b++) {
        CHECK(sp_fringe_line(&ctx, &d, &pa.lines[0], BACKENDS[b], fa) == SP_OK);
        CHECK(sp_fringe_line(&ctx, &d, &pb.lines[0], BACKENDS[b], fb) == SP_OK);
        CHECK(sp_fringe_line(&ctx, &d, &pab.lines[0], BACKENDS[b], fab) == SP_OK);
        double worst = 0, peak = 0;
        for (int i = 0; i < d.samples; i++) {
            worst = fmax(worst, fabs(fab[i] - fa[i] - fb[i]));
            peak = fmax(peak, fabs(fab[i]));
        }
        CHECK_MSG(worst <= (b ? 1e-6 : 1e-12) * peak, "backend %d: %.3g", b, worst);
        CHECK(peak > 0.5);
    }
    free(fa);
    sp_pointset_free(&pa);
    sp_pointset_free(&pb);
    sp_pointset_free(&pab);
}

/* intensity = full is |O + R|^2, O = sum of the point fields (each inside
 * its Nyquist interval), R = A_R exp(i k x sin theta). */
TEST(full_intensity_is_object_plus_reference_squared)
{
    sp_display d = ft_display(4096, -9.0);
    d.intensity = SP_INTENSITY_FULL;
    d.reference_amplitude = 1.7;
    const double P[3][4] = {{-0.8, -2.0, 0.9, 0.0}, {0.5, -4.0, 1.4, 1.3}, {1.2, -0.6, 0.2, -2.0}};
    sp_pointset ps;
    sp_pointset_init(&ps, 1);
    for (int p = 0; p < 3; p++) {
        sp_emitter e = sp_emitter_make(P[p][0], P[p][1], P[p][2], P[p][3]);
        sp_pointset_add(&ps, 0, &e);
    }
    double k = 2 * M_PI / (d.wavelength_nm * 1e-6), st = sin(-9.0 * M_PI / 180);
    double out[4096];
    for (int b = 0; b < 2; b++) {
        CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], BACKENDS[b], out) == SP_OK);
        double worst = 0;
        for (int i = 0; i < d.samples; i++) {
            double x = ft_x(&d, i), r;
            double complex O = 0, R = 1.7 * cexp(I * k * x * st);
            for (int p = 0; p < 3; p++)
                if (ft_inside_nyquist(&d, P[p][0], P[p][1], x)) {
                    r = hypot(x - P[p][0], P[p][1]);
                    O += P[p][2] / r * cexp(I * (k * r + P[p][3]));
                }
            double want = creal((O + R) * conj(O + R));
            worst = fmax(worst, fabs(out[i] - want) / (1.0 + fabs(want)));
        }
        CHECK_MSG(worst <= (b ? 1e-4 : 1e-10), "backend %d: %.3g", b, worst);
    }
    sp_pointset_free(&ps);
}

/* The linear amplitude function: divide the closed form of a unit point out
 * of the fringe and read the amplitude; it must be a0 at the low bound of the
 * contribution range, a_end at the high bound, and linear in between. */
TEST(linear_amplitude_interpolation)
{
    sp_display d = ft_display(4096, 5.0);
    d.falloff = SP_FALLOFF_INVERSE_R;
    double x0 = -0.3, z0 = -2.5, a0 = 0.4, a1 = 1.9;
    /* Contribution range from the seed's rule, solved here independently:
     * (x - x0)/r = s  <=>  x = x0 + |z0| s / sqrt(1 - s^2). */
    double st = sin(5.0 * M_PI / 180), half = d.wavelength_nm * 1e-6 / (2 * d.pitch_mm);
    double sl = st - half, sh = st + half;
    double xlo = x0 + fabs(z0) * sl / sqrt(1 - sl * sl);
    double xhi = x0 + fabs(z0) * sh / sqrt(1 - sh * sh);
    CHECK(xlo > -2.0 && xhi < 2.0);
    sp_emitter e = sp_emitter_make(x0, z0, a0, 0.7);
    e.amp.kind = SP_AMP_LINEAR;
    e.amp.a_end = a1;
    sp_line l = one_point_line(&e);
    double out[4096];
    for (int b = 0; b < 2; b++) {
        CHECK(sp_fringe_line(&ctx, &d, &l, BACKENDS[b], out) == SP_OK);
        double worst = 0, first_amp = NAN, last_amp = NAN, xf = 0, xl = 0;
        for (int i = 0; i < d.samples; i++) {
            double x = ft_x(&d, i);
            double unit = 2 * creal(ft_u(&d, x0, z0, 1.0, 0.7, x));
            if (x < xlo || x > xhi || fabs(unit) < 0.3 * 2 / hypot(x - x0, z0))
                continue;
            double amp = out[i] / unit;
            double want = a0 + (a1 - a0) * (x - xlo) / (xhi - xlo);
            worst = fmax(worst, fabs(amp - want));
            if (isnan(first_amp)) {
                first_amp = amp;
                xf = x;
            }
            last_amp = amp;
            xl = x;
        }
        CHECK_MSG(worst <= (b ? 1e-3 : 1e-9), "backend %d: %.3g", b, worst);
        /* Near the ends the amplitude is a0 and a_end (within the slope times
         * the distance to the end, a few samples). */
        double slope = (a1 - a0) / (xhi - xlo);
        CHECK_NEAR(first_amp, a0, fabs(slope) * (xf - xlo) + 1e-3);
        CHECK_NEAR(last_amp, a1, fabs(slope) * (xhi - xl) + 1e-3);
        CHECK(xf - xlo < 0.01 && xhi - xl < 0.01);
    }
}

/* A custom amplitude function that ramps 0 -> 1 across the contribution
 * range it is handed, squared: checks that fill receives the range and the
 * run's first x and pitch, over runs split by visible regions. */
static void ramp2_fill(const sp_emitter *e, const void *params, double x_lo,
                       double x_hi, double x_first, double dx, int n, float *out)
{
    double scale = *(const double *)params;
    for (int i = 0; i < n; i++) {
        double w = (x_first + i * dx - x_lo) / (x_hi - x_lo);
        out[i] = (float)(scale * w * w);
    }
}

TEST(custom_amplitude_function)
{
    sp_display d = ft_display(4096, -3.0);
    double x0 = 0.45, z0 = -2.8, scale = 1.5;
    double st = sin(-3.0 * M_PI / 180), half = d.wavelength_nm * 1e-6 / (2 * d.pitch_mm);
    double sl = st - half, sh = st + half;
    double xlo = x0 + fabs(z0) * sl / sqrt(1 - sl * sl);
    double xhi = x0 + fabs(z0) * sh / sqrt(1 - sh * sh);
    sp_extent reg[2] = {{-1.0, 0.2}, {0.5, 3.0}};
    sp_emitter e = sp_emitter_make(x0, z0, 99.0 /* unused */, 0.2);
    e.amp.kind = SP_AMP_CUSTOM;
    e.amp.fill = ramp2_fill;
    e.amp.params = &scale;
    e.nregions = 2;
    e.regions = reg;
    sp_line l = one_point_line(&e);
    double out[4096];
    for (int b = 0; b < 2; b++) {
        CHECK(sp_fringe_line(&ctx, &d, &l, BACKENDS[b], out) == SP_OK);
        double worst = 0;
        for (int i = 0; i < d.samples; i++) {
            double x = ft_x(&d, i), want = 0;
            int vis = x >= xlo && x <= xhi && ((x >= -1.0 && x <= 0.2) || x >= 0.5);
            if (vis) {
                double w = (x - xlo) / (xhi - xlo);
                want = 2 * creal(ft_u(&d, x0, z0, scale * w * w, 0.2, x));
            }
            worst = fmax(worst, fabs(out[i] - want));
        }
        CHECK_MSG(worst <= TOL[b] * 2 * scale / fabs(z0) + (b ? 0 : 1e-7),
                  "backend %d: %.3g", b, worst);
    }
}

TEST(falloff_variants)
{
    for (int fo = 0; fo < 3; fo++) {
        sp_display d = ft_display(4096, 2.0);
        d.falloff = (sp_falloff)fo;
        sp_emitter e = sp_emitter_make(0.6, -3.3, 1.1, -0.5);
        sp_line l = one_point_line(&e);
        double out[4096];
        for (int b = 0; b < 2; b++) {
            CHECK(sp_fringe_line(&ctx, &d, &l, BACKENDS[b], out) == SP_OK);
            int inside;
            double err = max_err_one_point(&d, &e, out, &inside);
            double peak = 2 * 1.1 * ft_g(&d, 3.3);
            CHECK_MSG(err <= TOL[b] * peak, "falloff %d backend %d: %.3g", fo, b, err);
        }
    }
}

int main(void)
{
    sp_context_init(&ctx);
    RUN(one_point_closed_form);
    RUN(nyquist_bounds_at_fringe_level);
    RUN(visible_region_clipping);
    RUN(linearity);
    RUN(full_intensity_is_object_plus_reference_squared);
    RUN(linear_amplitude_interpolation);
    RUN(custom_amplitude_function);
    RUN(falloff_variants);
    return sp_test_summary();
}
