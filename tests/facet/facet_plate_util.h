/*
 * facet_plate_util.h -- the rough-plate scene of the microfacet scene tests
 * (test_facet_scene.c, test_facet_scene_full.c) and its reflected lobe in
 * the viewer: energy in the eye against eye position.
 */
#ifndef SP_TEST_FACET_PLATE_UTIL_H
#define SP_TEST_FACET_PLATE_UTIL_H

#include "harness.h"
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>

static sp_context ctx_;

/* A 4 x 1.2 mm plate facing the viewer at z = -30 (3 scanplanes of 0.4 mm),
 * lit from 5 degrees to the right; the display: 3 lines of 16384 samples,
 * single sideband with a tilted reference so that the viewer keeps the
 * virtual image alone. */
static inline const char *plate_scene(char *buf, size_t n, const char *angle, double light_x)
{
    snprintf(buf, n,
             "display: {scanplanes: 3, samples: 16384, nyquist: single_sideband,\n"
             "          reference_angle_deg: -9.1, viewer_distance_mm: 600}\n"
             "lights:\n  - directional: {direction: [%.17g, 0, 1], intensity: 1}\n"
             "objects:\n"
             "  - model: {shape: plate, size: [4, 1.2]}\n"
             "    transform: [{translate: [0, 0, -30]}]\n"
             "    representation: microfacet\n"
             "    facets: {length: {uniform: [2, 12]}, angle: %s, seed: 7}\n",
             light_x, angle);
    return buf;
}

static inline sp_status load_text(const char *text, sp_scene *sc)
{
    sp_test_write("facet_scene.yaml", text);
    return sp_scene_load(&ctx_, "facet_scene.yaml", sc);
}

static inline sp_status facets_of(const char *angle, double light_x, sp_scene *sc,
                                   sp_pointset *ps)
{
    char buf[2048];
    sp_status st = load_text(plate_scene(buf, sizeof buf, angle, light_x), sc);
    if (st)
        return st;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    return sp_occlude_scene(&ctx_, sc, NULL, 0, &o, ps, NULL);
}

/* The energy an eye at x (600 mm) receives from the frame: the sum of its
 * image, focused on the plate. */
static inline double eye_energy(const sp_display *d, const float *frame, double x)
{
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = x;
    o.focus_mm = -30;
    o.columns = 200;
    o.x_min_mm = -6;
    o.x_max_mm = 6;
    sp_view_image im;
    double s = 0;
    if (sp_view_render(&ctx_, d, frame, &o, &im) == SP_OK)
        for (int i = 0; i < im.rows * im.cols; i++)
            s += im.data[i];
    sp_view_image_free(&im);
    return s;
}

/* Energy against eye x from -90 to 90 mm in n steps: the lobe.
 * Returns the frame (caller frees). */
static inline float *lobe(const char *angle, double *x, double *en, int n)
{
    sp_scene sc;
    sp_pointset ps;
    float *frame = NULL;
    CHECK(facets_of(angle, tan(5 * M_PI / 180), &sc, &ps) == SP_OK);
    frame = calloc((size_t)sc.display.scanplanes * sc.display.samples, sizeof *frame);
    CHECK(sp_fringe_frame(&ctx_, &sc.display, &ps, frame) == SP_OK);
    for (int i = 0; i < n; i++) {
        x[i] = -90 + 180.0 * i / (n - 1);
        en[i] = eye_energy(&sc.display, frame, x[i]);
    }
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
    return frame;
}

static inline double lobe_width(const double *x, const double *en, int n, double *centre)
{
    double s = 0, m = 0, v = 0;
    for (int i = 0; i < n; i++) {
        s += en[i];
        m += en[i] * x[i];
    }
    m /= s;
    for (int i = 0; i < n; i++)
        v += en[i] * (x[i] - m) * (x[i] - m);
    *centre = m;
    return sqrt(v / s);
}

#endif
