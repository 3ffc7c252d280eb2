/* test_view_fast.c -- the fast path of the views (view_fast.c: shared line
 * spectra, the pruned pupil transform and the eye's sum as an FFT
 * convolution, single precision per eye) against the direct sums of
 * the reference backend (view.c), for single views, eye sweeps and focus
 * sweeps, filtered and not, bipolar and full fringes; the fall-back for an
 * explicit span; the snapped automatic span still covers the hologram. */
#include "view_test_util.h"
#include "scanplane/view.h"

static sp_context fast, ref;

/* The fast path's per-eye work is single precision (view_fast.c): its
 * images differ from the direct double-precision sums by at most 5e-7 of
 * the image maximum in these cases (5e-7 in test_view_pruned.c). */
#define FAST_TOL 2e-6

/* Largest |a - b| over the largest |b|, and equal sizes and spans. */
static double rel_diff(const sp_view_image *a, const sp_view_image *b)
{
    if (!a->data || !b->data || a->rows != b->rows || a->cols != b->cols ||
        a->x_min_mm != b->x_min_mm || a->x_max_mm != b->x_max_mm ||
        a->pupil_samples != b->pupil_samples)
        return INFINITY;
    double m = 0, d = 0;
    for (size_t i = 0; i < (size_t)a->rows * a->cols; i++) {
        m = fmax(m, fabs(b->data[i]));
        d = fmax(d, fabs(a->data[i] - b->data[i]));
    }
    return m > 0 ? d / m : d;
}

/* Random points (random phases) on each of `lines` lines. */
static float *random_frame(const sp_display *d, unsigned long long seed, int full)
{
    size_t n = (size_t)d->scanplanes * d->samples;
    float *f = calloc(n, sizeof *f);
    for (int j = 0; f && j < d->scanplanes; j++) {
        vt_point p[6];
        for (int i = 0; i < 6; i++) {
            p[i] = vt_pt(-6.0 + 12.0 * sp_test_rand(&seed), -15.0 - 80.0 * sp_test_rand(&seed),
                         0.2 + sp_test_rand(&seed));
        }
        if (full)
            vt_full_line(d, p, 6, f + (size_t)j * d->samples);
        else
            vt_fringe_line(d, p, 6, f + (size_t)j * d->samples);
    }
    return f;
}

static void small_display(sp_display *d, const char *preset, int samples, int lines)
{
    CHECK(sp_display_preset(&fast, d, preset) == SP_OK);
    d->samples = samples;
    d->scanplanes = lines;
}

TEST(single_views_equal_the_direct_sums)
{
    const char *presets[2] = {"mark1", "mark1-seed"};
    const double eyes[4] = {0.0, -40.0, 61.7, 85.0}, focus[4] = {-40.0, 0.0, -95.0, 30.0};
    const double pupils[4] = {3.0, 2.0, 5.0, 3.0};
    double worst = 0;
    int fast_used = 0;
    for (int pr = 0; pr < 2; pr++)
        for (int full = 0; full < 2; full++) {
            sp_display d;
            small_display(&d, presets[pr], 6000, 2);
            if (full)
                d.intensity = SP_INTENSITY_FULL;
            float *f = random_frame(&d, 17 + pr * 2 + full, full);
            for (int k = 0; f && k < 4; k++) {
                sp_view_opts o;
                sp_view_opts_default(&o);
                o.eye_x_mm = eyes[k];
                o.eye_z_mm = k == 3 ? 420.0 : 0.0;
                o.focus_mm = focus[k];
                o.pupil_mm = pupils[k];
                o.virtual_only = k == 1 ? 0 : SP_VIEW_AUTO;
                sp_view_image a, b;
                CHECK(sp_view_render(&fast, &d, f, &o, &a) == SP_OK);
                CHECK(sp_view_render(&ref, &d, f, &o, &b) == SP_OK);
                double e = rel_diff(&a, &b);
                CHECK_MSG(e < FAST_TOL, "%s full %d eye %g focus %g: %g", presets[pr], full,
                          eyes[k], focus[k], e);
                worst = fmax(worst, e);
                fast_used++;
                sp_view_image_free(&a);
                sp_view_image_free(&b);
            }
            free(f);
        }
    CHECK(fast_used == 16);
    printf("single views: worst relative difference %.3g\n", worst);
}

/* A sweep of 7 eyes across the zone at the Mark I line length, one pass,
 * against 7 direct views; a focus sweep (all views share one pupil). */
TEST(sweeps_equal_the_per_eye_views)
{
    sp_display d;
    small_display(&d, "mark1", 32768, 3);
    float *f = random_frame(&d, 99, 0);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.focus_mm = -36.0;
    double lo, hi;
    CHECK(sp_view_zone(&fast, &d, 0, o.pupil_mm, &lo, &hi) == SP_OK);
    sp_view_image a[7], b[7];
    CHECK(sp_view_sweep(&fast, &d, f, &o, SP_SWEEP_EYE, lo, hi, 7, a) == SP_OK);
    CHECK(sp_view_sweep(&ref, &d, f, &o, SP_SWEEP_EYE, lo, hi, 7, b) == SP_OK);
    double worst = 0;
    for (int i = 0; i < 7; i++) {
        double e = rel_diff(&a[i], &b[i]);
        CHECK_MSG(e < FAST_TOL, "eye %d at %g: %g", i, a[i].eye_x_mm, e);
        CHECK(a[i].cols == a[0].cols);
        worst = fmax(worst, e);
        /* each sweep frame equals the same eye rendered alone */
        sp_view_opts one = o;
        one.eye_x_mm = a[i].eye_x_mm;
        one.columns = a[0].cols;
        sp_view_image c;
        CHECK(sp_view_render(&ref, &d, f, &one, &c) == SP_OK);
        CHECK(rel_diff(&a[i], &c) < FAST_TOL);
        sp_view_image_free(&c);
    }
    printf("eye sweep: worst relative difference %.3g\n", worst);
    for (int i = 0; i < 7; i++) {
        sp_view_image_free(&a[i]);
        sp_view_image_free(&b[i]);
    }
    CHECK(sp_view_sweep(&fast, &d, f, &o, SP_SWEEP_FOCUS, -80.0, 20.0, 5, a) == SP_OK);
    CHECK(sp_view_sweep(&ref, &d, f, &o, SP_SWEEP_FOCUS, -80.0, 20.0, 5, b) == SP_OK);
    for (int i = 0; i < 5; i++) {
        CHECK_MSG(rel_diff(&a[i], &b[i]) < FAST_TOL, "focus %g: %g", a[i].focus_mm,
                  rel_diff(&a[i], &b[i]));
        sp_view_image_free(&a[i]);
        sp_view_image_free(&b[i]);
    }
    free(f);
}

/* An explicit span: columns a whole number of pupil steps apart take the
 * fast path, others the direct one; both equal the reference. */
TEST(explicit_spans)
{
    sp_display d;
    small_display(&d, "mark1", 4096, 2);
    float *f = random_frame(&d, 5, 0);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.focus_mm = -30;
    sp_view_image a, b;
    o.columns = 200;
    o.x_min_mm = -2.0;
    /* The step depends on the span: look for a span of m steps per column
     * that gives back the same step (m = 1 does here). */
    double dp = 0;
    int found = 0;
    for (int m = 1; m <= 6 && !found; m++) {
        o.x_max_mm = 3.0;
        for (int it = 0; it < 6 && !found; it++) {
            CHECK(sp_view_render(&fast, &d, f, &o, &a) == SP_OK);
            found = it > 0 && a.pupil_step_mm == dp;
            dp = a.pupil_step_mm;
            sp_view_image_free(&a);
            if (!found)
                o.x_max_mm = -2.0 + o.columns * m * dp;
        }
    }
    CHECK(found);
    CHECK(sp_view_render(&fast, &d, f, &o, &a) == SP_OK);
    CHECK(sp_view_render(&ref, &d, f, &o, &b) == SP_OK);
    CHECK(a.pupil_step_mm == dp && a.x_min_mm == -2.0);
    CHECK(rel_diff(&a, &b) < FAST_TOL);
    sp_view_image_free(&a);
    sp_view_image_free(&b);
    o.x_max_mm = 3.1234; /* not a whole number of steps: the direct path */
    CHECK(sp_view_render(&fast, &d, f, &o, &a) == SP_OK);
    CHECK(sp_view_render(&ref, &d, f, &o, &b) == SP_OK);
    CHECK(a.x_max_mm == 3.1234 && rel_diff(&a, &b) == 0);
    sp_view_image_free(&a);
    sp_view_image_free(&b);
    free(f);
}

/* The automatic span is widened to a whole number of steps per column, by
 * less than one step per column, and still holds the hologram's image. */
TEST(snapped_span_covers_the_hologram)
{
    sp_display d;
    small_display(&d, "mark1", 32768, 1);
    float *f = calloc((size_t)d.samples, sizeof *f);
    const double eyes[3] = {-90, 0, 37}, focus[3] = {0, -50, 25};
    for (int k = 0; f && k < 3; k++) {
        sp_view_opts o;
        sp_view_opts_default(&o);
        o.eye_x_mm = eyes[k];
        o.focus_mm = focus[k];
        sp_view_image a;
        CHECK(sp_view_render(&fast, &d, f, &o, &a) == SP_OK);
        double step = (a.x_max_mm - a.x_min_mm) / a.cols / a.pupil_step_mm;
        CHECK_MSG(fabs(step - nearbyint(step)) < 1e-6, "%g steps per column", step);
        double hlo, hhi, mag = (600.0 - focus[k]) / 600.0;
        sp_display_extent(&d, &hlo, &hhi);
        CHECK(a.x_min_mm <= eyes[k] + (hlo - eyes[k]) * mag);
        CHECK(a.x_max_mm >= eyes[k] + (hhi - eyes[k]) * mag);
        double w = (hhi - hlo) * mag + 2.0 * (0.5 * o.pupil_mm * fabs(focus[k]) / 600.0 +
                                              2.0 * 632.8e-6 * (600.0 - focus[k]) / 3.0);
        CHECK((a.x_max_mm - a.x_min_mm) - w <= a.cols * a.pupil_step_mm + 1e-9);
        sp_view_image_free(&a);
    }
    free(f);
}

int main(void)
{
    sp_context_init(&fast);
    sp_context_init(&ref);
    fast.quiet = ref.quiet = 1;
    fast.backend = SP_BACKEND_FAST;
    ref.backend = SP_BACKEND_REFERENCE;
    RUN(single_views_equal_the_direct_sums);
    RUN(sweeps_equal_the_per_eye_views);
    RUN(explicit_spans);
    RUN(snapped_span_covers_the_hologram);
    return sp_test_summary();
}
