/* test_view_exact.c -- the pupil field of the view stage (band-limited
 * angular spectrum + FFT) against the exact 2-D Rayleigh-Sommerfeld sum
 *     U(p, Z) = sum_i U0(x_i) (i k Z / (2 rho)) H1(k rho) pitch,
 *     H1 = J1 + i Y1 (Hankel, outgoing for exp(-i w t)),
 *     rho = |(p - x_i, Z)|,  U0 = t R,  R = A_R exp(i k x sin theta),
 * with libm's Bessel functions (no paraxial step, no FFT); plus input
 * errors. */
#include "view_test_util.h"

static sp_context ctx;

/* Exact field at (p, Z) of line t illuminated by R. */
static void rs_field(const sp_display *d, const float *t, double p, double z, double *re,
                     double *im)
{
    double k = sp_display_k(d), st = sin(d->reference_angle_deg * M_PI / 180.0);
    double sr = 0, si = 0;
    for (int i = 0; i < d->samples; i++) {
        if (t[i] == 0)
            continue;
        double x = sp_display_sample_x(d, i), rho = hypot(p - x, z);
        double j1v = j1(k * rho), y1v = y1(k * rho);
        /* (i k z / 2 rho)(J1 + i Y1) = (k z / 2 rho)(-Y1 + i J1) */
        double gr = -0.5 * k * z / rho * y1v, gi = 0.5 * k * z / rho * j1v;
        double ph = k * x * st, ur = d->reference_amplitude * t[i] * cos(ph),
               ui = d->reference_amplitude * t[i] * sin(ph);
        sr += (ur * gr - ui * gi) * d->pitch_mm;
        si += (ur * gi + ui * gr) * d->pitch_mm;
    }
    *re = sr;
    *im = si;
}

/* A point fringe plus a DC offset (a zero order), tilted reference: the eye
 * sits in the zero-order beam and sees the point too. */
TEST(pupil_field_matches_rayleigh_sommerfeld)
{
    sp_display d;
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d.samples = 4096;
    d.scanplanes = 1;
    d.reference_angle_deg = 3.0;
    d.reference_amplitude = 0.8;
    float *t = calloc((size_t)d.samples, sizeof *t);
    vt_point p = vt_pt(1.0, -5.0, 0.05);
    vt_fringe_line(&d, &p, 1, t);
    for (int i = 0; i < d.samples; i++)
        t[i] += 0.02f;
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_z_mm = 40.0;
    o.eye_x_mm = 40.0 * tan(3.0 * M_PI / 180.0);
    o.pupil_mm = 1.0;
    double p0, dp, *f = NULL;
    int n = 0;
    CHECK(sp_view_pupil_field(&ctx, &d, t, &o, &p0, &dp, &n, &f) == SP_OK);
    CHECK(n > 32);
    double err2 = 0, ref2 = 0;
    for (int q = 0; q < n; q += 7) {
        double re, im;
        rs_field(&d, t, p0 + q * dp, o.eye_z_mm, &re, &im);
        err2 += (f[2 * q] - re) * (f[2 * q] - re) + (f[2 * q + 1] - im) * (f[2 * q + 1] - im);
        ref2 += re * re + im * im;
    }
    double rel = sqrt(err2 / ref2);
    CHECK_MSG(rel < 3e-3, "relative rms error %g over %d pupil samples", rel, n);
    CHECK(ref2 > 0);
    free(f);
    free(t);
}

TEST(bad_input_is_an_error)
{
    sp_display d;
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d.reference_angle_deg = 0.0;
    d.samples = 1024;
    d.scanplanes = 1;
    float t[1024] = {0};
    sp_view_opts o;
    sp_view_image im;
    sp_view_opts_default(&o);
    o.pupil_mm = -1;
    CHECK(sp_view_render(&ctx, &d, t, &o, &im) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "pupil") != NULL);
    CHECK(im.data == NULL);
    sp_view_opts_default(&o);
    o.focus_mm = 700.0; /* behind the eye */
    CHECK(sp_view_render(&ctx, &d, t, &o, &im) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "focus") != NULL);
    sp_view_opts_default(&o);
    o.eye_x_mm = NAN;
    CHECK(sp_view_render(&ctx, &d, t, &o, &im) == SP_ERR_INVALID);
    sp_view_opts_default(&o);
    CHECK(sp_view_render(&ctx, &d, NULL, &o, &im) == SP_ERR_INVALID);
    d.samples = 0;
    CHECK(sp_view_render(&ctx, &d, t, &o, &im) == SP_ERR_INVALID);
    sp_view_image_free(&im);
    sp_view_image_free(NULL);
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d.reference_angle_deg = 0.0;
    double lo, hi;
    CHECK(sp_view_zone(&ctx, &d, 0, 3.0, &lo, &hi) == SP_OK);
    CHECK_NEAR(hi, 600.0 * tan(asin(0.6328e-3 / 2e-3)) - 1.5, 1e-9);
    CHECK_NEAR(lo, -hi, 1e-9);
    CHECK(sp_view_zone(&ctx, &d, 0, 1000.0, &lo, &hi) == SP_ERR_RANGE);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(pupil_field_matches_rayleigh_sommerfeld);
    RUN(bad_input_is_an_error);
    return sp_test_summary();
}
