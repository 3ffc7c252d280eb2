/*
 * test_aniso_view.c -- anisotropic points as an eye sees them (the
 * numerical reconstruction viewer, sp_view_render):
 *   - the seed's three-line test (§5.3.2): three vertical lines at one
 *     depth, the outer two constant (A_L, A_R), the middle one knotted from
 *     A_L at the low-x end of its contribution range to A_R at the high-x
 *     end.  From the left end of the view zone the middle line is as bright
 *     as its left neighbour, from the right end as its right neighbour
 *     (within 10 %), and it neither moves nor changes depth as the eye moves
 *     (its image on the focus plane stays put to a fraction of a resolution
 *     element; a depth error dz would move it by dz / (eye z - z) per mm of
 *     eye travel);
 *   - a mirror-like anisotropic plate lit by a point light: the brightest
 *     spot of each eye's image sits where the mirror law puts it, within a
 *     few resolution elements, and moves with the eye; the same plate as
 *     dense points keeps its highlight where the view-zone centre sees it.
 */
#include "aniso/aniso_util.h"

static sp_context ctx;

enum { EYE_Z = 600 };

/* Mark I optics on a short line (16384 samples of 1 um), single sideband
 * with the reference tilted so that the band is centred on the normal:
 * the viewer keeps the virtual image alone. */
static sp_display test_display(int scanplanes)
{
    sp_display d;
    sp_display_preset(&ctx, &d, "mark1");
    d.samples = 16384;
    d.scanplanes = scanplanes;
    d.pitch_mm = 0.001;
    d.nyquist = SP_NYQUIST_SINGLE_SIDEBAND;
    d.reference_angle_deg = -9.1;
    d.viewer_distance_mm = EYE_Z;
    return d;
}

static sp_status view_at(const sp_display *d, const float *frame, double eye_x, double focus,
                         double x0, double x1, int cols, sp_view_image *im)
{
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = eye_x;
    o.eye_z_mm = EYE_Z;
    o.focus_mm = focus;
    o.columns = cols;
    o.x_min_mm = x0;
    o.x_max_mm = x1;
    return sp_view_render(&ctx, d, frame, &o, im);
}

static double column_x(const sp_view_image *im, int c)
{
    return im->x_min_mm + (c + 0.5) * (im->x_max_mm - im->x_min_mm) / im->cols;
}

/* The image summed over its rows, per column (caller frees). */
static double *column_sums(const sp_view_image *im)
{
    double *s = calloc((size_t)im->cols, sizeof *s);
    for (int r = 0; r < im->rows; r++)
        for (int c = 0; c < im->cols; c++)
            s[c] += im->data[(size_t)r * im->cols + c];
    return s;
}

/* Energy and centroid of the image within |x - xc| <= half. */
static void line_energy(const sp_view_image *im, double xc, double half, double *energy,
                        double *centroid)
{
    double *s = column_sums(im), e = 0, m = 0;
    for (int c = 0; c < im->cols; c++) {
        double x = column_x(im, c);
        if (fabs(x - xc) <= half) {
            e += s[c];
            m += s[c] * x;
        }
    }
    free(s);
    *energy = e;
    *centroid = e > 0 ? m / e : NAN;
}

/* ------------------------------------------------------------------ */
/* The three-line test                                                 */

enum { NEYES = 5 };

static const double LINE_Z = -20, LINE_DX = 3, A_LEFT = 0.5, A_RIGHT = 1.0;

/* One point per scanplane on each of the three lines; the middle one
 * carries `nknots` knots rising linearly from A_LEFT to A_RIGHT (falling
 * when `reversed`). */
static void three_lines(const sp_display *d, sp_pointset *ps, int nknots, int reversed)
{
    sp_pointset_init(ps, d->scanplanes);
    double knots[16];
    for (int k = 0; k < nknots; k++) {
        double t = (double)k / (nknots - 1);
        knots[k] = A_LEFT + (A_RIGHT - A_LEFT) * (reversed ? 1 - t : t);
    }
    for (int j = 0; j < d->scanplanes; j++) {
        sp_emitter left = sp_emitter_make(-LINE_DX, LINE_Z, A_LEFT, 0.3);
        sp_emitter mid = sp_emitter_make(0, LINE_Z, A_LEFT, 1.1);
        sp_emitter right = sp_emitter_make(LINE_DX, LINE_Z, A_RIGHT, 2.0);
        mid.amp.kind = SP_AMP_KNOTS;
        mid.amp.nknots = nknots;
        mid.amp.knots = knots; /* copied into the line's arena */
        CHECK(sp_pointset_add(ps, j, &left) == SP_OK);
        CHECK(sp_pointset_add(ps, j, &mid) == SP_OK);
        CHECK(sp_pointset_add(ps, j, &right) == SP_OK);
    }
}

/* Energy and centroid of each line for an eye at ex. */
static void three_line_view(const sp_display *d, const float *frame, double ex, double res,
                            double en[3], double cx[3])
{
    sp_view_image im;
    CHECK(view_at(d, frame, ex, LINE_Z, -5, 5, 1000, &im) == SP_OK);
    for (int l = 0; l < 3; l++)
        line_energy(&im, (l - 1) * LINE_DX, 4 * res, &en[l], &cx[l]);
    sp_view_image_free(&im);
}

/* The energies of the three lines averaged over NEND eyes 1 mm apart from
 * one end of the view zone inward (dir = +1 from the left end, -1 from the
 * right): the edge of a point's contribution range diffracts, and its
 * ripple, about +-6 % of a line's brightness with a period of 1-2 mm of eye
 * travel at the ends of the zone, would otherwise decide the comparison. */
enum { NEND = 5 };
static void zone_end(const sp_display *d, const float *frame, double end, int dir, double res,
                     double mean[3])
{
    mean[0] = mean[1] = mean[2] = 0;
    for (int i = 0; i < NEND; i++) {
        double en[3], cx[3];
        three_line_view(d, frame, end + dir * (double)i, res, en, cx);
        for (int l = 0; l < 3; l++)
            mean[l] += en[l] / NEND;
    }
}

TEST(three_lines_seed_5_3_2)
{
    sp_display d = test_display(2);
    sp_pointset ps;
    three_lines(&d, &ps, 5, 0);
    float *frame = calloc((size_t)d.scanplanes * d.samples, sizeof *frame);
    CHECK(sp_fringe_frame(&ctx, &d, &ps, frame) == SP_OK);
    double lo, hi;
    CHECK(sp_view_zone(&ctx, &d, EYE_Z, 3.0, &lo, &hi) == SP_OK);
    double res = sp_display_lambda_mm(&d) * (EYE_Z - LINE_Z) / 3.0; /* resolution element */
    /* brightness: the left neighbour's from the left end, the right's from the right */
    double left[3], right[3];
    zone_end(&d, frame, lo, +1, res, left);
    zone_end(&d, frame, hi, -1, res, right);
    printf("  left end (eyes %.1f..%.1f mm): M/L %.3f, M/R %.3f; right end: M/L %.3f, M/R %.3f\n",
           lo, lo + NEND - 1, left[1] / left[0], left[1] / left[2], right[1] / right[0],
           right[1] / right[2]);
    CHECK_MSG(fabs(left[1] / left[0] - 1) <= 0.10, "left end: M/L = %.3f", left[1] / left[0]);
    CHECK_MSG(fabs(right[1] / right[2] - 1) <= 0.10, "right end: M/R = %.3f", right[1] / right[2]);
    /* the outer lines differ 4x, so the other comparisons must fail */
    CHECK(left[1] / left[2] < 0.4 && right[1] / right[0] > 2.5);
    /* in between: it brightens steadily; position: it stays at x = 0 and
     * keeps its place between its neighbours, for every eye */
    double en[NEYES][3], cx[NEYES][3], eye[NEYES], spread = 0;
    for (int i = 0; i < NEYES; i++) {
        eye[i] = lo + (hi - lo) * i / (NEYES - 1);
        three_line_view(&d, frame, eye[i], res, en[i], cx[i]);
        printf("  eye %7.2f mm: M/L %.3f  M/R %.3f;  L, M, R at %+.4f %+.4f %+.4f mm\n", eye[i],
               en[i][1] / en[i][0], en[i][1] / en[i][2], cx[i][0], cx[i][1], cx[i][2]);
        if (i > 0)
            CHECK(en[i][1] / en[i][2] > en[i - 1][1] / en[i - 1][2]);
        CHECK_MSG(fabs(cx[i][1]) <= 0.25 * res, "eye %g: middle line at %g mm", eye[i], cx[i][1]);
        spread = fmax(spread, fabs(cx[i][1] - 0.5 * (cx[i][0] + cx[i][2])));
    }
    CHECK_MSG(spread <= 0.25 * res, "middle line off its neighbours' midpoint by %g mm", spread);
    /* depth: a point at z' seen on the plane z moves by
     * (z - z') / (EYE_Z - z') per mm of eye travel; from the ends' shift */
    double travel = eye[NEYES - 1] - eye[0];
    double dz = (cx[NEYES - 1][1] - cx[0][1]) / travel * (EYE_Z - LINE_Z);
    double dz_ref = (cx[NEYES - 1][0] - cx[0][0]) / travel * (EYE_Z - LINE_Z);
    printf("  resolution element %.3f mm; apparent depth of the middle line %+.3f mm off, "
           "of the left one %+.3f\n",
           res, dz, dz_ref);
    CHECK_MSG(fabs(dz) <= 0.5 && fabs(dz - dz_ref) <= 0.5, "middle line's depth off by %g mm", dz);
    free(frame);
    sp_pointset_free(&ps);
}

/* The test fails when the knots are backwards (A_R at the low-x end). */
TEST(three_lines_reversed_knots_fail_the_criterion)
{
    sp_display d = test_display(1);
    sp_pointset ps;
    three_lines(&d, &ps, 2, 1);
    float *frame = calloc((size_t)d.samples, sizeof *frame);
    CHECK(sp_fringe_frame(&ctx, &d, &ps, frame) == SP_OK);
    double lo, hi, e[3];
    CHECK(sp_view_zone(&ctx, &d, EYE_Z, 3.0, &lo, &hi) == SP_OK);
    zone_end(&d, frame, lo, +1, sp_display_lambda_mm(&d) * (EYE_Z - LINE_Z) / 3.0, e);
    CHECK_MSG(e[1] / e[0] > 2, "reversed: M/L = %.3f from the left end", e[1] / e[0]);
    free(frame);
    sp_pointset_free(&ps);
}

/* ------------------------------------------------------------------ */
/* The mirror-like plate                                               */

static const double PLATE_Z = -30, LIGHT_X = 2, LIGHT_Z = 0;

static const char *plate_yaml =
    "display: {preset: mark1, scanplanes: 3, samples: 32768, pitch_mm: 0.001,\n"
    "          nyquist: single_sideband, reference_angle_deg: -9.1,\n"
    "          viewer_distance_mm: 600}\n"
    "lights:\n"
    "  - point: {position: [2, 0, 0], intensity: 1}\n"
    "objects:\n"
    "  - model: {shape: plate, size: [14, 1.2]}\n"
    "    transform: [{translate: [0, 0, -30]}]\n"
    "    material: {ambient: 0, diffuse: 0.02, specular: 1, shininess: 3000}\n"
    "    representation: %s\n";

/* Where the mirror law puts the highlight for an eye at (ex, EYE_Z): the
 * ray from the eye to the light's mirror image (LIGHT_X, 2 PLATE_Z -
 * LIGHT_Z) crosses the plate there. */
static double mirror_x(double ex)
{
    double mz = 2 * PLATE_Z - LIGHT_Z;
    return ex + (LIGHT_X - ex) * (EYE_Z - PLATE_Z) / (EYE_Z - mz);
}

/* The brightest spot: the row sums smoothed over +-w mm, their maximum. */
static double brightest_x(const sp_view_image *im, double w)
{
    double *s = column_sums(im), best = -1, bx = NAN, dx = (im->x_max_mm - im->x_min_mm) / im->cols;
    int h = (int)(w / dx);
    for (int c = h; c < im->cols - h; c++) {
        double t = 0;
        for (int k = -h; k <= h; k++)
            t += s[c + k];
        if (t > best) {
            best = t;
            bx = column_x(im, c);
        }
    }
    free(s);
    return bx;
}

/* The brightest spot of the plate of `representation` for NEYES eyes
 * across the view zone, and the mirror law's positions; the frame's stats. */
static void plate_highlights(const char *representation, double *got, double *want,
                             double *res_out)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml, plate_yaml, representation);
    sp_scene sc;
    CHECK(du_scene("aniso_plate", yaml, &sc) == 0);
    sp_pointset ps;
    sp_occlude_stats st;
    CHECK(sp_occlude_scene(&ctx, &sc, NULL, 0, NULL, &ps, &st) == SP_OK);
    printf("  %zu anisotropic points, %zu knotted, %.1f knots each\n", st.points_aniso,
           st.aniso_knotted, st.aniso_knotted ? (double)st.aniso_knots / st.aniso_knotted : 0.0);
    if (!strcmp(representation, "anisotropic"))
        CHECK(st.points_aniso > 300 && st.aniso_knotted > st.points_aniso / 2);
    const sp_display *d = &sc.display;
    float *frame = calloc((size_t)d->scanplanes * d->samples, sizeof *frame);
    CHECK(sp_fringe_frame(&ctx, d, &ps, frame) == SP_OK);
    double lo, hi;
    CHECK(sp_view_zone(&ctx, d, EYE_Z, 3.0, &lo, &hi) == SP_OK);
    double res = sp_display_lambda_mm(d) * (EYE_Z - PLATE_Z) / 3.0;
    *res_out = res;
    for (int i = 0; i < NEYES; i++) {
        double ex = lo + (hi - lo) * i / (NEYES - 1);
        sp_view_image im;
        CHECK(view_at(d, frame, ex, PLATE_Z, -7, 7, 1400, &im) == SP_OK);
        got[i] = brightest_x(&im, 2 * res);
        want[i] = mirror_x(ex);
        sp_view_image_free(&im);
        printf("  %s, eye %7.2f mm: brightest spot at %+.3f mm, mirror law %+.3f (%.2f elements)\n",
               representation, ex, got[i], want[i], (got[i] - want[i]) / res);
    }
    free(frame);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

TEST(mirror_plate_highlight_follows_the_eye)
{
    double got[NEYES], want[NEYES], res;
    plate_highlights("anisotropic", got, want, &res);
    for (int i = 0; i < NEYES; i++) {
        CHECK_MSG(fabs(got[i] - want[i]) <= 3 * res, "eye %d: highlight at %g, mirror law %g", i,
                  got[i], want[i]);
        if (i > 0)
            CHECK(got[i] > got[i - 1]); /* moves with the eye, in its direction */
    }
    CHECK_MSG(got[NEYES - 1] - got[0] > 20 * res, "the highlight moved only %g mm",
              got[NEYES - 1] - got[0]);
}

/* A dense plate's highlight is painted on (the seed's §5.2.6): shaded for
 * the view-zone centre, it stays where that eye sees it, so the same
 * criterion fails for the other eyes. */
TEST(dense_plate_highlight_stays_put)
{
    double got[NEYES], want[NEYES], res;
    plate_highlights("dense", got, want, &res);
    CHECK_MSG(fabs(got[NEYES / 2] - want[NEYES / 2]) <= 3 * res, "centre eye: %g vs %g",
              got[NEYES / 2], want[NEYES / 2]);
    CHECK_MSG(got[NEYES - 1] - got[0] < 5 * res, "a dense highlight moved %g mm",
              got[NEYES - 1] - got[0]);
    CHECK(fabs(got[0] - want[0]) > 10 * res && fabs(got[NEYES - 1] - want[NEYES - 1]) > 10 * res);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(three_lines_seed_5_3_2);
    RUN(three_lines_reversed_knots_fail_the_criterion);
    RUN(mirror_plate_highlight_follows_the_eye);
    RUN(dense_plate_highlight_stays_put);
    return sp_test_summary();
}
