/* test_view_sideband.c -- twin image and the virtual-only filter on a
 * single-sideband fringe, and a point at the Mark I line length (32768
 * samples) reconstructed where it was put. */
#include "view_test_util.h"

static sp_context ctx;

static double row_energy(const sp_view_image *im)
{
    double e, m, sd;
    vt_moments(im, 0, -1e9, 1e9, &e, &m, &sd);
    return e;
}

/* Single sideband, theta = 0: the virtual light of a point leaves to
 * sin(a) > 0 (eyes on the right), its twin (a real image at (x0, -z0)) to
 * sin(a) < 0.  The left eye sees the twin, focused at -z0 where geometric
 * optics puts it, unless virtual_only; the right eye's view is unchanged by
 * the filter. */
TEST(twin_and_virtual_only)
{
    sp_display d;
    sp_display_default(&d);
    d.samples = 8192;
    d.scanplanes = 1;
    d.nyquist = SP_NYQUIST_SINGLE_SIDEBAND;
    d.reference_angle_deg = 0.0; /* untilted: the band is sin(a) in [0, lambda/2p] */
    vt_point p = vt_pt(-0.5, -40.0, 1.0);
    float *t = calloc((size_t)d.samples, sizeof *t);
    vt_fringe_line(&d, &p, 1, t);
    sp_view_opts o;
    sp_view_opts_default(&o);
    sp_view_image im[4];
    /* left eye focused on the twin, with and without the filter */
    o.virtual_only = 0; /* not the default for a single-sideband fringe */
    o.eye_x_mm = -30.0;
    o.focus_mm = -p.z;
    CHECK(sp_view_render(&ctx, &d, t, &o, &im[0]) == SP_OK);
    o.virtual_only = 1;
    CHECK(sp_view_render(&ctx, &d, t, &o, &im[1]) == SP_OK);
    /* right eye focused on the point */
    o.eye_x_mm = 30.0;
    o.focus_mm = p.z;
    o.virtual_only = 0;
    CHECK(sp_view_render(&ctx, &d, t, &o, &im[2]) == SP_OK);
    o.virtual_only = 1;
    CHECK(sp_view_render(&ctx, &d, t, &o, &im[3]) == SP_OK);
    double res = sp_display_lambda_mm(&d) * 640.0 / o.pupil_mm;
    double twin_x = vt_peak_x(&im[0], 0, -100, 100);
    CHECK_MSG(fabs(twin_x - p.x) < 0.5 * res * 560.0 / 640.0, "twin at %g, expected %g",
              twin_x, p.x);
    double e0 = row_energy(&im[0]), e1 = row_energy(&im[1]);
    double e2 = row_energy(&im[2]), e3 = row_energy(&im[3]);
    CHECK_MSG(e0 > 0.1 * e2, "twin energy %g vs virtual %g", e0, e2);
    CHECK_MSG(e1 < 1e-4 * e0, "virtual-only left eye %g (twin %g)", e1, e0);
    CHECK_MSG(fabs(e3 / e2 - 1) < 2e-2, "virtual-only right eye %g vs %g", e3, e2);
    double x = vt_peak_x(&im[3], 0, -100, 100);
    CHECK_MSG(fabs(x - p.x) < 0.25 * res, "virtual point at %g, expected %g", x, p.x);
    CHECK(im[1].virtual_only == 1 && im[0].virtual_only == 0);
    for (int i = 0; i < 4; i++)
        sp_view_image_free(&im[i]);
    free(t);
}

/* Mark I line (32768 samples at 1 um): a point reconstructs at x0 when
 * focused at z0, seen off axis (the view zone spans about +-18 degrees). */
TEST(mark1_line_length)
{
    sp_display d;
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d.reference_angle_deg = 0.0;
    d.scanplanes = 3;
    vt_point p = vt_pt(-3.7, -80.0, 1.0);
    const vt_point *lines[3] = {NULL, &p, NULL};
    int n[3] = {0, 1, 0};
    float *f = vt_frame(&d, lines, n);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = 120.0; /* about 11 degrees off axis */
    o.focus_mm = p.z;
    sp_view_image im;
    CHECK(sp_view_render(&ctx, &d, f, &o, &im) == SP_OK);
    if (im.data) {
        double res = sp_display_lambda_mm(&d) * 680.0 / o.pupil_mm;
        double x = vt_peak_x(&im, 1, -100, 100);
        CHECK_MSG(fabs(x - p.x) < 0.25 * res, "peak %g, point %g, element %g", x, p.x, res);
        CHECK(vt_row_max(&im, 0) == 0 && vt_row_max(&im, 2) == 0);
        CHECK(vt_row_max(&im, 1) > 0);
        CHECK(im.x_min_mm < p.x && im.x_max_mm > p.x);
    }
    sp_view_image_free(&im);
    free(f);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(twin_and_virtual_only);
    RUN(mark1_line_length);
    return sp_test_summary();
}
