/*
 * test_facet_sphere.c -- a rough sphere (representation: microfacet, a
 * curved surface of many faces, lit by a light with a vertical component)
 * seen by eyes across the view zone: its highlight sits where the facets'
 * reflection of the light reaches the eye, and moves across the sphere as
 * the eye moves, by the amount that reflection predicts.
 *
 * Prediction, independent of the facet code: in the scanplane (x-z plane)
 * of the sphere's equator, a surface point of outward normal angle th
 * (normal (sin th, cos th), tangent t = (cos th, -sin th)) lit by the plane
 * wave of unit direction l (toward the light) reflects toward the unit
 * in-plane direction u where the phase along the surface is stationary:
 * d/ds [-k l.P(s) - k u.P(s)] = 0, i.e. u.t = -l.t (the tangential
 * component of the wave vector is kept; |l_xz| < 1 because the light has a
 * y part).  With u toward the eye at (X, 600) from the point,
 * sin(e - th) = -(l_x cos th - l_z sin th), e = atan((X - x) / (600 - z)),
 * solved for th by bisection.  The highlight's image (focused at the
 * point's depth) is centred at x = R sin th.  The facets' roughness (6 deg)
 * widens the highlight but keeps its centroid near the smooth prediction;
 * the faces (48 around) quantise it by ~1 mm, so the test asks for 0.2 mm
 * per eye and for the highlight's travel across the zone to match the
 * prediction's to 15%.  (Focusing the view on the sphere's centre instead
 * of its surface shifts the image by parallax the other way: the test would
 * fail.)
 */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx_;

static const double R = 8, ZC = -45, LX = 0.35, LY = 0.5, LZ = 1;

static sp_status sphere_frame(sp_scene *sc, float **frame)
{
    char text[2048];
    snprintf(text, sizeof text,
             "display: {scanplanes: 3, samples: 32768, nyquist: single_sideband,\n"
             "          reference_angle_deg: -9.1, viewer_distance_mm: 600}\n"
             "lights:\n  - directional: {direction: [%g, %g, %g], intensity: 1}\n"
             "objects:\n"
             "  - model: {shape: sphere, radius: %g, segments: 48, rings: 24}\n"
             "    transform: [{translate: [0, 0.2, %g]}]\n"
             "    representation: microfacet\n"
             "    facets: {length: {uniform: [1, 16]}, angle: {gaussian_deg: 6}, seed: 1}\n",
             LX, LY, LZ, R, ZC);
    sp_test_write("facet_sphere.yaml", text);
    sp_status st = sp_scene_load(&ctx_, "facet_sphere.yaml", sc);
    if (st)
        return st;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_pointset ps;
    if ((st = sp_occlude_scene(&ctx_, sc, NULL, 0, &o, &ps, NULL)))
        return st;
    *frame = calloc((size_t)sc->display.scanplanes * sc->display.samples, sizeof **frame);
    st = *frame ? sp_fringe_frame(&ctx_, &sc->display, &ps, *frame) : SP_ERR_NOMEM;
    sp_pointset_free(&ps);
    return st;
}

/* The smooth sphere's highlight normal angle for an eye at x = X. */
static double highlight_angle(double X)
{
    double n = sqrt(LX * LX + LY * LY + LZ * LZ), lx = LX / n, lz = LZ / n;
    double lo = -M_PI / 2, hi = M_PI / 2;
    for (int it = 0; it < 100; it++) {
        double th = 0.5 * (lo + hi), x = R * sin(th), z = ZC + R * cos(th);
        double e = atan((X - x) / (600 - z));
        /* f increases with th: sin(e - th) decreases, the right side grows */
        double f = -(lx * cos(th) - lz * sin(th)) - sin(e - th);
        if (f > 0)
            hi = th;
        else
            lo = th;
    }
    return 0.5 * (lo + hi);
}

/* The highlight's centroid in x, seen from X, focused at depth zf. */
static double centroid(const sp_display *d, const float *frame, double X, double zf)
{
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = X;
    o.focus_mm = zf;
    o.columns = 600;
    o.x_min_mm = -12;
    o.x_max_mm = 12;
    sp_view_image im;
    double s = 0, m = 0;
    if (sp_view_render(&ctx_, d, frame, &o, &im) != SP_OK)
        return NAN;
    for (int r = 0; r < im.rows; r++)
        for (int c = 0; c < im.cols; c++) {
            double x = im.x_min_mm + (c + 0.5) * (im.x_max_mm - im.x_min_mm) / im.cols;
            s += im.data[r * im.cols + c];
            m += im.data[r * im.cols + c] * x;
        }
    sp_view_image_free(&im);
    return s > 0 ? m / s : NAN;
}

TEST(rough_sphere_highlight_follows_the_reflection)
{
    sp_scene sc;
    float *frame = NULL;
    CHECK(sphere_frame(&sc, &frame) == SP_OK);
    if (!frame)
        return;
    static const double eyes[] = {-90, -45, 0, 45, 90};
    double got[5], want[5];
    for (int i = 0; i < 5; i++) {
        double th = highlight_angle(eyes[i]);
        want[i] = R * sin(th);
        got[i] = centroid(&sc.display, frame, eyes[i], ZC + R * cos(th));
        printf("eye x %5.1f mm: highlight centroid %.3f mm, predicted %.3f mm (normal %.2f deg)\n",
               eyes[i], got[i], want[i], th * 180 / M_PI);
        CHECK(fabs(got[i] - want[i]) < 0.2);
    }
    double travel = got[4] - got[0], expect = want[4] - want[0];
    printf("travel across the zone %.3f mm, predicted %.3f mm\n", travel, expect);
    CHECK(fabs(travel - expect) < 0.15 * expect);
    for (int i = 1; i < 5; i++)
        CHECK(got[i] > got[i - 1]);
    free(frame);
    sp_scene_free(&sc);
}

int main(void)
{
    sp_context_init(&ctx_);
    ctx_.quiet = 1;
    RUN(rough_sphere_highlight_follows_the_reflection);
    return sp_test_summary();
}
