/* test_view_optics.c -- eye views of direct-sum fringes against geometric
 * optics: focus position, defocus blur, parallax, occlusion by visible
 * regions, linear amplitude across the view zone, mirror symmetry. */
#include "view_test_util.h"

static sp_context ctx;

static void small_display(sp_display *d, int samples, int lines)
{
    sp_display_default(d);
    d->nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d->reference_angle_deg = 0.0;
    d->samples = samples;
    d->scanplanes = lines;
}

/* Render a frame whose line 0 holds pts (the other lines empty). */
static int view_of(const sp_display *d, const vt_point *pts, int n, const sp_view_opts *o,
                   sp_view_image *im)
{
    const vt_point *lines[8] = {pts};
    int counts[8] = {n};
    float *f = vt_frame(d, lines, counts);
    sp_status s = f ? sp_view_render(&ctx, d, f, o, im) : SP_ERR_NOMEM;
    free(f);
    if (s)
        fprintf(stderr, "render: %s\n", ctx.error);
    return s == SP_OK;
}

/* Focused on the point: the peak sits at x0 within a fraction of the
 * diffraction-limited element lambda (Z - z0) / D; the empty line is dark. */
TEST(focus_on_point)
{
    sp_display d;
    small_display(&d, 8192, 2);
    vt_point p = vt_pt(1.3, -40.0, 1.0);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = 30.0;
    o.pupil_mm = 6.0;
    o.focus_mm = p.z;
    sp_view_image im;
    CHECK(view_of(&d, &p, 1, &o, &im));
    if (!im.data)
        return;
    double res = sp_display_lambda_mm(&d) * (600.0 - p.z) / o.pupil_mm;
    double x = vt_peak_x(&im, 0, -100, 100);
    CHECK_MSG(fabs(x - p.x) < 0.25 * res, "peak %g, point %g, element %g", x, p.x, res);
    /* the spot is diffraction limited: centroid width of order one element */
    double e, m, sd;
    vt_moments(&im, 0, p.x - 2 * res, p.x + 2 * res, &e, &m, &sd);
    CHECK_MSG(sd < 0.5 * res, "focused spot sd %g, element %g", sd, res);
    CHECK(vt_row_max(&im, 1) == 0.0);
    sp_view_image_free(&im);
}

/* Defocused: a blur of width W = D |zf - z0| / (Z - z0) centred on the
 * projection of the point from the pupil centre (rect profile: sd = W/sqrt 12). */
TEST(defocus_blur_width)
{
    sp_display d;
    small_display(&d, 8192, 1);
    vt_point p = vt_pt(1.3, -40.0, 1.0);
    const double zfs[2] = {-140.0, 40.0};
    for (int t = 0; t < 2; t++) {
        sp_view_opts o;
        sp_view_opts_default(&o);
        o.eye_x_mm = 30.0;
        o.pupil_mm = 6.0;
        o.focus_mm = zfs[t];
        sp_view_image im;
        CHECK(view_of(&d, &p, 1, &o, &im));
        if (!im.data)
            continue;
        double w = o.pupil_mm * fabs(o.focus_mm - p.z) / (600.0 - p.z);
        double xc = vt_project(p.x, p.z, o.eye_x_mm, 600.0, o.focus_mm);
        double e, m, sd;
        vt_moments(&im, 0, xc - w, xc + w, &e, &m, &sd);
        double wm = sqrt(12.0) * sd;
        CHECK_MSG(fabs(wm - w) < 0.2 * w, "focus %g: blur %g, geometric %g", o.focus_mm, wm, w);
        CHECK_MSG(fabs(m - xc) < 0.1 * w, "focus %g: centre %g, geometric %g", o.focus_mm, m,
                  xc);
        sp_view_image_free(&im);
    }
}

/* Two points at different depths: moving the eye moves their images on the
 * focus plane as the rays through the pupil centre predict. */
TEST(parallax_two_depths)
{
    sp_display d;
    small_display(&d, 16384, 1);
    /* placed so that neither twin image overlaps a spot measured */
    vt_point pts[2] = {vt_pt(2.0, -20.0, 1.0), vt_pt(0.5, -120.0, 1.0)};
    const double eyes[2] = {-20.0, 20.0};
    double sep[2] = {0, 0}, sep_pred[2] = {0, 0};
    for (int t = 0; t < 2; t++) {
        sp_view_opts o;
        sp_view_opts_default(&o);
        o.eye_x_mm = eyes[t];
        o.focus_mm = -120.0;
        sp_view_image im;
        CHECK(view_of(&d, pts, 2, &o, &im));
        if (!im.data)
            continue;
        double xa = vt_project(pts[0].x, pts[0].z, o.eye_x_mm, 600.0, o.focus_mm);
        double xb = vt_project(pts[1].x, pts[1].z, o.eye_x_mm, 600.0, o.focus_mm);
        double wa = o.pupil_mm * 100.0 / 620.0; /* A's blur */
        double e, ma, mb, sd;
        vt_moments(&im, 0, xa - wa, xa + wa, &e, &ma, &sd);
        mb = vt_peak_x(&im, 0, xb - 0.3, xb + 0.3);
        double res = sp_display_lambda_mm(&d) * 720.0 / o.pupil_mm;
        CHECK_MSG(fabs(mb - xb) < 0.5 * res, "eye %g: far point at %g, expected %g", eyes[t], mb,
                  xb);
        CHECK_MSG(fabs(ma - xa) < 0.1 * wa, "eye %g: near point at %g, expected %g", eyes[t], ma,
                  xa);
        sep[t] = ma - mb;
        sep_pred[t] = xa - xb;
        sp_view_image_free(&im);
    }
    double shift = sep[1] - sep[0], pred = sep_pred[1] - sep_pred[0];
    CHECK_MSG(fabs(shift - pred) < 0.05 * fabs(pred) && fabs(pred) > 5.0,
              "relative shift %g, parallax predicts %g", shift, pred);
}

/* A point visible only from the left part of the line: an eye on the right,
 * looking through x > 0, does not see it; an eye on the left does.  A
 * control point visible everywhere is seen by both. */
TEST(occluded_point_absent)
{
    sp_display d;
    small_display(&d, 16384, 1);
    double hlo, hhi;
    sp_display_extent(&d, &hlo, &hhi);
    vt_point pts[2] = {vt_pt(0.5, -50.0, 1.0), vt_pt(-2.0, -30.0, 0.7)};
    pts[0].vis_lo = hlo;
    pts[0].vis_hi = -1.0;
    double peak[2], ctrl[2];
    const double eyes[2] = {40.0, -40.0};
    for (int t = 0; t < 2; t++) {
        sp_view_opts o;
        sp_view_opts_default(&o);
        o.eye_x_mm = eyes[t];
        o.focus_mm = -50.0;
        sp_view_image im;
        CHECK(view_of(&d, pts, 2, &o, &im));
        if (!im.data)
            return;
        /* where the eye would look through the line at the point */
        double xh = vt_project(pts[0].x, pts[0].z, o.eye_x_mm, 600.0, 0.0);
        CHECK(t == 0 ? xh > 2.0 : xh < -2.0);
        int c = vt_argmax(&im, 0, pts[0].x - 0.3, pts[0].x + 0.3);
        peak[t] = c >= 0 ? im.data[c] : -1;
        double xc = vt_project(pts[1].x, pts[1].z, o.eye_x_mm, 600.0, o.focus_mm);
        double e, m, sd;
        vt_moments(&im, 0, xc - 0.3, xc + 0.3, &e, &m, &sd);
        ctrl[t] = e;
        sp_view_image_free(&im);
    }
    CHECK_MSG(peak[0] < 1e-3 * peak[1], "hidden %g, visible %g", peak[0], peak[1]);
    CHECK_MSG(ctrl[0] > 0 && fabs(ctrl[0] / ctrl[1] - 1) < 0.1, "control %g %g", ctrl[0],
              ctrl[1]);
}

/* SP_AMP_LINEAR-style amplitude a(x) from a_lo to a_hi across the point's
 * contribution range: eyes near the two ends of the view zone see energies
 * in the ratio of a(x_h)^2 at the spots they look through (symmetric
 * geometry, so the 1/r falloff is the same for both). */
TEST(linear_amplitude_extremes)
{
    sp_display d;
    small_display(&d, 8192, 1);
    double hlo, hhi;
    sp_display_extent(&d, &hlo, &hhi);
    vt_point p = vt_pt(0.0, -30.0, 1.0);
    p.a_end = 0.4;
    double en[2], amp[2];
    for (int t = 0; t < 2; t++) {
        double xh = t == 0 ? hlo + 0.5 : hhi - 0.5; /* near the ends */
        sp_view_opts o;
        sp_view_opts_default(&o);
        o.eye_x_mm = xh * (600.0 - p.z) / (-p.z);
        o.focus_mm = p.z;
        sp_view_image im;
        CHECK(view_of(&d, &p, 1, &o, &im));
        if (!im.data)
            return;
        double lo, hi;
        sp_nyquist_interval(&d, p.x, p.z, &lo, &hi);
        lo = fmax(lo, hlo);
        hi = fmin(hi, hhi);
        amp[t] = p.a + (p.a_end - p.a) * (xh - lo) / (hi - lo);
        double res = sp_display_lambda_mm(&d) * (600.0 - p.z) / o.pupil_mm, m, sd;
        vt_moments(&im, 0, p.x - 4 * res, p.x + 4 * res, &en[t], &m, &sd);
        sp_view_image_free(&im);
    }
    double want = (amp[0] * amp[0]) / (amp[1] * amp[1]), got = en[0] / en[1];
    CHECK_MSG(fabs(got / want - 1) < 0.1, "energy ratio %g, amplitudes^2 %g", got, want);
}

/* Mirroring the scene and the eye in x mirrors the view (reference angle 0)
 * and keeps its energy; the scene is asymmetric, so a flip bug fails. */
TEST(mirror_symmetry)
{
    sp_display d;
    small_display(&d, 8192, 2);
    vt_point a[3] = {vt_pt(-1.2, -25.0, 1.0), vt_pt(0.7, -60.0, 0.5), vt_pt(2.0, -10.0, 0.8)};
    vt_point b[3];
    for (int i = 0; i < 3; i++) {
        b[i] = a[i];
        b[i].x = -a[i].x;
    }
    const vt_point *la[2] = {a, a + 1}, *lb[2] = {b, b + 1};
    int na[2] = {1, 2};
    float *fa = vt_frame(&d, la, na), *fb = vt_frame(&d, lb, na);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = 12.0;
    o.focus_mm = -30.0;
    sp_view_image ia, ib;
    CHECK(sp_view_render(&ctx, &d, fa, &o, &ia) == SP_OK);
    o.eye_x_mm = -12.0;
    CHECK(sp_view_render(&ctx, &d, fb, &o, &ib) == SP_OK);
    CHECK(ia.cols == ib.cols && ia.rows == ib.rows);
    CHECK_NEAR(ia.x_min_mm, -ib.x_max_mm, 1e-9);
    double ea = 0, eb = 0, maxdiff = 0, peak = 0, asym = 0;
    for (int j = 0; j < ia.rows && ia.cols == ib.cols; j++)
        for (int c = 0; c < ia.cols; c++) {
            double va = ia.data[j * ia.cols + c], vb = ib.data[j * ib.cols + ia.cols - 1 - c];
            ea += va;
            eb += ib.data[j * ib.cols + c];
            maxdiff = fmax(maxdiff, fabs(va - vb));
            asym = fmax(asym, fabs(va - ia.data[j * ia.cols + ia.cols - 1 - c]));
            peak = fmax(peak, va);
        }
    CHECK_MSG(maxdiff < 1e-4 * peak, "mirror mismatch %g of peak %g", maxdiff, peak);
    CHECK_MSG(asym > 0.1 * peak, "the view itself must not be symmetric (%g)", asym);
    CHECK_NEAR(ea / eb, 1.0, 1e-5);
    sp_view_image_free(&ia);
    sp_view_image_free(&ib);
    free(fa);
    free(fb);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(focus_on_point);
    RUN(defocus_blur_width);
    RUN(parallax_two_depths);
    RUN(occluded_point_absent);
    RUN(linear_amplitude_extremes);
    RUN(mirror_symmetry);
    return sp_test_summary();
}
