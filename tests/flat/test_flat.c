/* test_flat.c -- the flat handle interface (scanplane/flat.h) that the
 * Python package calls: fringes of point rows against the closed-form
 * direct sum, visible regions and linear amplitudes honoured, point files
 * and occlusion copied out exactly, a viewed point reconstructing where it
 * was put, fringe files read back, and every kind of bad input refused with
 * a message. */
#include "harness.h"
#include "scanplane.h"

#include <math.h>

/* A small display every test sets explicitly (COMMON.md: do not rely on
 * defaults that other work packages change). */
static sp_flat *small_handle(int scanplanes, int samples)
{
    sp_flat *h = sp_flat_new();
    char buf[32];
    snprintf(buf, sizeof buf, "%d", scanplanes);
    CHECK(sp_flat_display_set(h, "scanplanes", buf) == SP_OK);
    snprintf(buf, sizeof buf, "%d", samples);
    CHECK(sp_flat_display_set(h, "samples", buf) == SP_OK);
    CHECK(sp_flat_display_set(h, "pitch_mm", "0.001") == SP_OK);
    CHECK(sp_flat_display_set(h, "wavelength_nm", "632.8") == SP_OK);
    CHECK(sp_flat_display_set(h, "reference_angle_deg", "4") == SP_OK);
    CHECK(sp_flat_display_set(h, "nyquist", "seed") == SP_OK);
    CHECK(sp_flat_display_set(h, "intensity", "bipolar") == SP_OK);
    CHECK(sp_flat_display_set(h, "falloff", "inverse_r") == SP_OK);
    CHECK(sp_flat_display_set(h, "reference_amplitude", "1") == SP_OK);
    CHECK(sp_flat_option(h, "backend", "reference") == SP_OK);
    return h;
}

/* The closed form of one point at sample x (README conventions), or 0
 * outside [lo, hi]: 2 A_R a(x) / r cos(k r + phi - k x sin theta). */
static double point_term(double x, double x0, double z0, double phase, double a0, double a1,
                         double lo, double hi)
{
    const double lambda = 632.8e-6, k = 2 * M_PI / lambda, st = sin(4.0 * M_PI / 180.0);
    if (x < lo || x > hi)
        return 0.0;
    double a = isnan(a1) ? a0 : a0 + (a1 - a0) * (x - lo) / (hi - lo);
    double r = hypot(x - x0, z0);
    return 2.0 * a / r * cos(k * r + phase - k * x * st);
}

/* The Nyquist interval of the README ("seed" policy), clipped to the line
 * [-N pitch / 2, N pitch / 2]: s in [sin t - l/2p, sin t + l/2p],
 * x = x0 + |z0| s / sqrt(1 - s^2). */
static void point_range(int samples, double x0, double z0, double *lo, double *hi)
{
    double st = sin(4.0 * M_PI / 180.0), half = 632.8e-6 / (2 * 0.001);
    double s0 = st - half, s1 = st + half, edge = 0.5 * samples * 0.001;
    *lo = fmax(x0 + fabs(z0) * s0 / sqrt(1 - s0 * s0), -edge);
    *hi = fmin(x0 + fabs(z0) * s1 / sqrt(1 - s1 * s1), edge);
}

/* Largest |frame - direct sum| over samples not within 1e-9 mm of a range
 * or region end (where the two may round to different sides). */
TEST(fringe_matches_direct_sum)
{
    const int S = 4096, L = 3;
    sp_flat *h = small_handle(L, S);
    /* rows: scanplane, x, z, phase, amplitude */
    const double pts[4][5] = {{0, 0.2, -8.0, 0.3, 1.0},
                              {0, -0.7, -15.0, 2.0, 0.5},
                              {2, 0.4, -6.0, 1.0, 0.8},
                              {2, -0.1, -11.0, 0.0, 1.2}};
    const int nreg[4] = {-1, 0, 2, 1};
    const double regions[3][2] = {{-1.5, -0.5}, {0.1, 0.9}, {-0.6, 1.1}};
    const double a_end[4] = {NAN, NAN, NAN, 0.2};
    CHECK(sp_flat_points_set(h, &pts[0][0], 4, nreg, &regions[0][0], 3, a_end) == SP_OK);
    float *frame = calloc((size_t)S * L, sizeof *frame);
    CHECK(sp_flat_fringe(h, frame, (long)S * L) == SP_OK);
    double worst = 0, peak = 0;
    int r = 0;
    double want_all[3][4096] = {{0}};
    for (int p = 0; p < 4; p++) {
        double lo, hi;
        point_range(S, pts[p][1], pts[p][2], &lo, &hi);
        int j = (int)pts[p][0];
        for (int i = 0; i < S; i++) {
            double x = (i - 0.5 * (S - 1)) * 0.001, v = 0;
            if (nreg[p] < 0)
                v = point_term(x, pts[p][1], pts[p][2], pts[p][3], pts[p][4], a_end[p], lo, hi);
            for (int k = 0; k < nreg[p]; k++)
                if (x >= regions[r + k][0] && x <= regions[r + k][1])
                    v = point_term(x, pts[p][1], pts[p][2], pts[p][3], pts[p][4], a_end[p],
                                   lo, hi);
            want_all[j][i] += v;
        }
        r += nreg[p] > 0 ? nreg[p] : 0;
    }
    for (int j = 0; j < L; j++)
        for (int i = 0; i < S; i++) {
            double x = (i - 0.5 * (S - 1)) * 0.001;
            int near_end = 0;
            for (int k = 0; k < 3; k++)
                near_end |= fabs(x - regions[k][0]) < 1e-9 || fabs(x - regions[k][1]) < 1e-9;
            if (near_end)
                continue;
            double d = fabs(frame[(size_t)j * S + i] - want_all[j][i]);
            worst = d > worst ? d : worst;
            peak = fabs(want_all[j][i]) > peak ? fabs(want_all[j][i]) : peak;
        }
    CHECK(peak > 0.1);
    /* float32 output: a few ulp of the largest value */
    CHECK_MSG(worst < 1e-6 * peak + 1e-7, "worst %g, peak %g", worst, peak);
    /* the middle line is empty, the point with no regions adds nothing */
    for (int i = 0; i < S; i++)
        CHECK(frame[(size_t)S + i] == 0.0f);
    free(frame);
    sp_flat_free(h);
}

TEST(points_round_trip_and_file)
{
    sp_flat *h = small_handle(4, 1024);
    const char *path = "test_flat_points.hiro";
    sp_test_write(path, "# two lines\n"
                        "0 -1.5 -20.0 0.0 1.0 1 -0.4 0.2\n"
                        "1  0.5 -35.0 1.2 0.8\n"
                        "scanplane 3\n"
                        "0  2.0 -10.0 0.3 1.0 0\n"
                        "1  0.0 -10.0 0.0 1.0 2 -0.5 -0.1 0.1 0.3 linear 0.25\n");
    CHECK(sp_flat_points_read(h, path) == SP_OK);
    long n = -1, m = -1;
    CHECK(sp_flat_points_count(h, &n, &m) == SP_OK);
    CHECK(n == 4 && m == 3);
    double pts[4][5], regs[3][2], aend[4];
    int nreg[4];
    CHECK(sp_flat_points_get(h, &pts[0][0], nreg, &regs[0][0], aend) == SP_OK);
    const double want[4][5] = {{0, -1.5, -20.0, 0.0, 1.0},
                               {0, 0.5, -35.0, 1.2, 0.8},
                               {3, 2.0, -10.0, 0.3, 1.0},
                               {3, 0.0, -10.0, 0.0, 1.0}};
    for (int p = 0; p < 4; p++)
        for (int c = 0; c < 5; c++)
            CHECK_NEAR(pts[p][c], want[p][c], 0);
    CHECK(nreg[0] == 1 && nreg[1] == -1 && nreg[2] == 0 && nreg[3] == 2);
    CHECK_NEAR(regs[0][0], -0.4, 0);
    CHECK_NEAR(regs[2][1], 0.3, 0);
    CHECK(isnan(aend[0]) && isnan(aend[2]));
    CHECK_NEAR(aend[3], 0.25, 0);
    /* set what came out, get it again: the same arrays */
    CHECK(sp_flat_points_set(h, &pts[0][0], 4, nreg, &regs[0][0], 3, aend) == SP_OK);
    double pts2[4][5], regs2[3][2], aend2[4];
    int nreg2[4];
    CHECK(sp_flat_points_get(h, &pts2[0][0], nreg2, &regs2[0][0], aend2) == SP_OK);
    CHECK(!memcmp(pts, pts2, sizeof pts) && !memcmp(nreg, nreg2, sizeof nreg) &&
          !memcmp(regs, regs2, sizeof regs));
    CHECK(aend2[3] == 0.25 && isnan(aend2[1]));
    remove(path);
    sp_flat_free(h);
}

TEST(bad_input_is_refused_with_a_message)
{
    sp_flat *h = small_handle(2, 512);
    double p[5] = {0.5, 0, -10, 0, 1};
    CHECK(sp_flat_points_set(h, p, 1, NULL, NULL, 0, NULL) == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "scanplane 0.5") != NULL);
    p[0] = 0;
    p[2] = NAN;
    CHECK(sp_flat_points_set(h, p, 1, NULL, NULL, 0, NULL) == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "column 2") != NULL);
    p[2] = -10;
    int nreg = 2;
    double regs[4] = {0.0, 0.2, 0.1, 0.3};
    CHECK(sp_flat_points_set(h, p, 1, &nreg, regs, 2, NULL) == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "overlap") != NULL);
    CHECK(sp_flat_points_set(h, p, 1, &nreg, regs, 1, NULL) == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "only 1 left") != NULL);
    nreg = 1;
    CHECK(sp_flat_points_set(h, p, 1, &nreg, regs, 2, NULL) == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "add up to 1") != NULL);
    /* a valid set, then a scanplane the display lacks */
    p[0] = 5;
    CHECK(sp_flat_points_set(h, p, 1, NULL, NULL, 0, NULL) == SP_OK);
    float frame[2 * 512];
    CHECK(sp_flat_fringe(h, frame, 2 * 512) == SP_ERR_RANGE);
    CHECK(strstr(sp_flat_error(h), "scanplane 5") != NULL);
    CHECK(sp_flat_fringe(h, frame, 100) == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "needs 2 x 512") != NULL);
    /* points in front of the hologram: the fringe engine's error */
    p[0] = 0;
    p[2] = 1.0;
    CHECK(sp_flat_points_set(h, p, 1, NULL, NULL, 0, NULL) == SP_OK);
    CHECK(sp_flat_fringe(h, frame, 2 * 512) != SP_OK);
    CHECK(sp_flat_error(h)[0] != '\0');
    /* keys and options: did you mean */
    CHECK(sp_flat_display_set(h, "sampels", "8") == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "did you mean 'samples'") != NULL);
    CHECK(sp_flat_option(h, "thread", "2") == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "did you mean 'threads'") != NULL);
    CHECK(sp_flat_option(h, "threads", "-1") == SP_ERR_INVALID);
    CHECK(sp_flat_option(h, "threads", "0") == SP_OK);
    CHECK(sp_flat_occlude_option(h, "backface_cul", "1") == SP_ERR_INVALID);
    CHECK(strstr(sp_flat_error(h), "did you mean 'backface_cull'") != NULL);
    CHECK(sp_flat_view_option(h, "focus_mm", "abc") == SP_ERR_INVALID);
    CHECK(sp_flat_view_option(h, "virtual_only", "2") == SP_ERR_INVALID);
    /* a failed display key leaves the display as it was */
    CHECK(sp_flat_display_set(h, "samples", "-3") != SP_OK);
    int rows = 0, cols = 0;
    CHECK(sp_flat_display_shape(h, &rows, &cols) == SP_OK && rows == 2 && cols == 512);
    CHECK(sp_flat_points_read(h, "no/such/file.hiro") == SP_ERR_IO);
    CHECK(strstr(sp_flat_error(h), "no/such/file.hiro") != NULL);
    CHECK(sp_flat_occlude(h, 0) == SP_ERR_INVALID);
    CHECK(sp_flat_view_get(h, frame, 1, NULL, NULL, NULL) == SP_ERR_INVALID);
    CHECK(sp_flat_fringe_get(h, frame, 1) == SP_ERR_INVALID);
    /* NULL handles and pointers */
    CHECK(sp_flat_display_set(NULL, "samples", "8") == SP_ERR_INVALID);
    CHECK(!strcmp(sp_flat_error(NULL), "no handle"));
    CHECK(sp_flat_points_set(h, NULL, 1, NULL, NULL, 0, NULL) == SP_ERR_INVALID);
    sp_flat_free(NULL);
    sp_flat_free(h);
}

/* The built-in scene through the handle = sp_occlude_scene called directly
 * with the same display and options, point for point. */
TEST(occlusion_copies_out_exactly)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_flat *h = sp_flat_new();
    int frames = 0;
    CHECK(sp_flat_scene_load(h, NULL, &frames) == SP_OK);
    CHECK(frames >= 1);
    CHECK(sp_flat_display_set(h, "scanplanes", "16") == SP_OK);
    CHECK(sp_flat_display_set(h, "samples", "4096") == SP_OK);
    CHECK(sp_flat_occlude_option(h, "seed", "7") == SP_OK);
    CHECK(sp_flat_occlude(h, 1) == SP_OK);
    long n = 0, m = 0;
    CHECK(sp_flat_points_count(h, &n, &m) == SP_OK);
    CHECK(n > 10 && m >= n);
    double *pts = malloc((size_t)n * 5 * sizeof *pts), *regs = malloc((size_t)m * 2 * sizeof *regs);
    int *nreg = malloc((size_t)n * sizeof *nreg);
    CHECK(sp_flat_points_get(h, pts, nreg, regs, NULL) == SP_OK);

    sp_scene sc;
    CHECK(sp_scene_default(&ctx, &sc) == SP_OK);
    sp_display d = sc.display;
    d.scanplanes = 16;
    d.samples = 4096;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    o.seed = 7;
    sp_pointset ps;
    CHECK(sp_occlude_scene(&ctx, &sc, &d, 1, &o, &ps, NULL) == SP_OK);
    CHECK((long)sp_pointset_count(&ps) == n);
    long row = 0, r = 0, mismatches = 0;
    for (int j = 0; j < ps.nlines && row < n; j++)
        for (int i = 0; i < ps.lines[j].count && row < n; i++, row++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            const double *p = pts + 5 * row;
            mismatches += p[0] != j || p[1] != e->x || p[2] != e->z || p[3] != e->phase ||
                          p[4] != e->amplitude || nreg[row] != e->nregions;
            for (int k = 0; k < e->nregions && r < m; k++, r++)
                mismatches += regs[2 * r] != e->regions[k].start ||
                              regs[2 * r + 1] != e->regions[k].end;
        }
    CHECK(mismatches == 0 && row == n && r == m);
    /* the display came from the scene: its JSON names the keys set here */
    const char *json = sp_flat_display_json(h);
    CHECK(json && strstr(json, "\"samples\": 4096") && strstr(json, "\"scanplanes\": 16"));
    CHECK(sp_flat_occlude(h, frames) == SP_ERR_INVALID);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
    free(pts);
    free(regs);
    free(nreg);
    sp_flat_free(h);
}

/* A point reconstructs where it was put: the view focused on its depth has
 * its brightest column at the point's x, within a resolution element
 * lambda (eye_z - focus) / pupil. */
TEST(view_images_a_point_where_it_is)
{
    const int S = 8192;
    sp_flat *h = small_handle(1, S);
    const double x0 = 0.6, z0 = -20.0;
    double p[5] = {0, x0, z0, 0.0, 1.0};
    CHECK(sp_flat_points_set(h, p, 1, NULL, NULL, 0, NULL) == SP_OK);
    float *frame = malloc((size_t)S * sizeof *frame);
    CHECK(sp_flat_fringe(h, frame, S) == SP_OK);
    const double eye_z = 300.0, pupil = 3.0, eye_x = 300.0 * tan(4.0 * M_PI / 180.0);
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g", eye_x);
    CHECK(sp_flat_view_option(h, "eye_x_mm", buf) == SP_OK);
    CHECK(sp_flat_view_option(h, "eye_z_mm", "300") == SP_OK);
    CHECK(sp_flat_view_option(h, "pupil_mm", "3") == SP_OK);
    CHECK(sp_flat_view_option(h, "focus_mm", "-20") == SP_OK);
    int rows = 0, cols = 0;
    CHECK(sp_flat_view(h, frame, 1, S, &rows, &cols) == SP_OK);
    CHECK(rows == 1 && cols > 16);
    float *im = malloc((size_t)cols * sizeof *im);
    double xmin = 0, xmax = 0, eye[4] = {0};
    CHECK(sp_flat_view_get(h, im, cols, &xmin, &xmax, eye) == SP_OK);
    int best = 0;
    for (int c = 1; c < cols; c++)
        best = im[c] > im[best] ? c : best;
    double xbest = xmin + (best + 0.5) * (xmax - xmin) / cols;
    double res = 632.8e-6 * (eye_z - z0) / pupil;
    CHECK_MSG(fabs(xbest - x0) < res, "peak at %g mm, point at %g mm (resolution %g)", xbest,
              x0, res);
    CHECK_NEAR(eye[1], 300.0, 0);
    CHECK_NEAR(eye[2], -20.0, 0);
    CHECK(sp_flat_view(h, frame, 2, S / 2, &rows, &cols) == SP_ERR_INVALID);
    free(im);
    free(frame);
    sp_flat_free(h);
}

/* A fringe written by sp_encode_write reads back through the handle with
 * its display. */
TEST(fringe_file_reads_back)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    sp_display_default(&d);
    d.scanplanes = 3;
    d.samples = 256;
    d.reference_angle_deg = 2.5;
    float frame[3 * 256];
    for (int i = 0; i < 3 * 256; i++)
        frame[i] = (float)sin(0.37 * i);
    const char *paths[] = {"test_flat_fringe.npy"};
    CHECK(sp_encode_write(&ctx, &d, frame, NULL, paths, 1) == SP_OK);
    sp_flat *h = sp_flat_new();
    int rows = 0, cols = 0;
    CHECK(sp_flat_fringe_read(h, paths[0], &rows, &cols) == SP_OK);
    CHECK(rows == 3 && cols == 256);
    float back[3 * 256];
    CHECK(sp_flat_fringe_get(h, back, 3 * 256) == SP_OK);
    CHECK(!memcmp(frame, back, sizeof frame));
    const char *json = sp_flat_display_json(h);
    CHECK(json && strstr(json, "\"reference_angle_deg\": 2.5"));
    remove("test_flat_fringe.npy");
    remove("test_flat_fringe.json");
    sp_flat_free(h);
}

TEST(version)
{
    char want[32];
    snprintf(want, sizeof want, "%d.%d.%d", SP_VERSION_MAJOR, SP_VERSION_MINOR,
             SP_VERSION_PATCH);
    CHECK(!strcmp(sp_version(), SP_VERSION_STRING));
    CHECK(!strcmp(want, SP_VERSION_STRING));
}

int main(void)
{
    RUN(fringe_matches_direct_sum);
    RUN(points_round_trip_and_file);
    RUN(bad_input_is_refused_with_a_message);
    RUN(occlusion_copies_out_exactly);
    RUN(view_images_a_point_where_it_is);
    RUN(fringe_file_reads_back);
    RUN(version);
    return sp_test_summary();
}
