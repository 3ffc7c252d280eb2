/*
 * test_fringe_facet.c -- facets in the fringe engine: the reference backend
 * against the facet integral by quadrature with the Nyquist rule written
 * out for every part of the facet; the fast path against the reference on
 * random lines (facets and points mixed, every fall-off, both intensities,
 * both Nyquist policies, tilted references, visible regions); the facet's
 * contribution range against brute force; a tiny facet is its point;
 * validation; the update count.
 */
#include "harness.h"
#include "fringe/fringe.h"
#include "fringe_test_util.h"
#include "scanplane.h"

static sp_emitter facet(double x1, double z1, double x2, double z2, double amp,
                        double phase, double tilt)
{
    sp_emitter e = sp_emitter_make(x1, z1, amp, phase);
    e.kind = SP_EMIT_FACET;
    e.x2 = x2;
    e.z2 = z2;
    e.tilt = tilt;
    return e;
}

/* 1 when x is inside the Nyquist band of every part of the facet (41
 * points along it) and inside the hologram. */
static int inside_all(const sp_display *d, const sp_emitter *e, double x)
{
    double h = 0.5 * d->samples * d->pitch_mm;
    if (x < -h || x > h)
        return 0;
    for (int i = 0; i <= 40; i++) {
        double t = i / 40.0;
        if (!ft_inside_nyquist(d, e->x + t * (e->x2 - e->x), e->z + t * (e->z2 - e->z), x))
            return 0;
    }
    return 1;
}

TEST(range_is_the_intersection_of_the_ends)
{
    unsigned long long rng = 7;
    for (int trial = 0; trial < 200; trial++) {
        sp_display d = ft_display(4096, trial % 3 == 0 ? 0 : trial % 3 == 1 ? 7.5 : -12);
        d.nyquist = trial & 4 ? SP_NYQUIST_SINGLE_SIDEBAND : SP_NYQUIST_SEED;
        double x1 = -3 + 6 * sp_test_rand(&rng), z1 = -(1 + 20 * sp_test_rand(&rng));
        double ang = 2 * M_PI * sp_test_rand(&rng), len = 2 * sp_test_rand(&rng);
        double z2 = z1 + len * sin(ang);
        if (!(z2 < -0.05))
            continue;
        sp_emitter e = facet(x1, z1, x1 + len * cos(ang), z2, 1, 0, 0);
        double lo, hi;
        int ok = sp_emitter_range(&d, &e, &lo, &hi);
        for (int i = 0; i < d.samples; i += 7) {
            double x = ft_x(&d, i);
            int in = ok && x >= lo && x <= hi;
            /* away from the ends (where rounding decides) both must agree */
            if (ok && (fabs(x - lo) < 1e-9 || fabs(x - hi) < 1e-9))
                continue;
            CHECK_MSG(in == inside_all(&d, &e, x), "trial %d, x = %g: range [%g, %g] (%d)",
                      trial, x, lo, hi, ok);
        }
    }
}

TEST(reference_against_quadrature_and_the_nyquist_rule)
{
    sp_display d = ft_display(4096, 5.0);
    d.intensity = SP_INTENSITY_FULL;
    sp_line line = {0};
    sp_emitter f = facet(-0.30, -12.0, -0.26, -12.02, 1.5, 0.4, 2.0);
    line.count = line.cap = 1;
    line.pts = &f;
    sp_context ctx;
    sp_context_init(&ctx);
    double *out = malloc(sizeof(double) * d.samples);
    CHECK(sp_fringe_line(&ctx, &d, &line, SP_BACKEND_REFERENCE, out) == SP_OK);
    double k = sp_display_k(&d), st = sin(5.0 * M_PI / 180), worst = 0;
    int inside = 0;
    for (int i = 0; i < d.samples; i += 3) {
        double x = ft_x(&d, i), want = 1.0; /* |R|^2 alone outside */
        if (inside_all(&d, &f, x)) {
            double re, im;
            sp_facet_field_quadrature(&d, &f, x, 1e-12, &re, &im);
            double complex u = (re + I * im) * cexp(-I * k * x * st);
            want = creal(u) * creal(u) + cimag(u) * cimag(u) + 1 + 2 * creal(u);
            inside++;
        }
        worst = fmax(worst, fabs(out[i] - want));
    }
    CHECK(inside > 100);
    /* the closed form's own error: ~k L^3 / (24 sqrt 3 R^2) = 1.5e-4 rad of
     * |u| <= E0 g = 0.125 */
    CHECK_MSG(worst < 1e-5, "worst %.3g", worst);
    free(out);
}

/* A random line: facets of 1-100 um at 5-100 mm, some points, regions. */
static void random_line(unsigned long long *rng, const sp_display *d, sp_line *line,
                        sp_emitter *pts, sp_extent *regs, int n)
{
    double k = sp_display_k(d);
    for (int i = 0; i < n; i++) {
        double x = -3 + 6 * sp_test_rand(rng), z = -(5 + 95 * sp_test_rand(rng));
        double amp = 0.2 + sp_test_rand(rng), ph = 6.28 * sp_test_rand(rng);
        if (i % 5 == 4) {
            pts[i] = sp_emitter_make(x, z, amp, ph);
        } else {
            double len = 1e-3 * pow(100.0, sp_test_rand(rng)), a = 6.28 * sp_test_rand(rng);
            pts[i] = facet(x, z, x + len * cos(a), z + len * sin(a), amp, ph,
                           k * len * (2 * sp_test_rand(rng) - 1));
        }
        if (i % 3 == 1) {
            double c = -2 + 4 * sp_test_rand(rng);
            regs[2 * i] = (sp_extent){c - 1.0, c - 0.2};
            regs[2 * i + 1] = (sp_extent){c + 0.1, c + 1.3};
            pts[i].nregions = 2;
            pts[i].regions = &regs[2 * i];
        }
    }
    line->count = line->cap = n;
    line->pts = pts;
}

static double rel_rms(const double *a, const double *b, int n)
{
    double num = 0, den = 0;
    for (int i = 0; i < n; i++) {
        num += (a[i] - b[i]) * (a[i] - b[i]);
        den += b[i] * b[i];
    }
    return sqrt(num / (den > 0 ? den : 1));
}

TEST(fast_against_reference)
{
    unsigned long long rng = 99;
    sp_context ctx;
    sp_context_init(&ctx);
    double worst = 0;
    for (int trial = 0; trial < 24; trial++) {
        sp_display d = ft_display(4096, trial % 3 == 0 ? 0 : trial % 3 == 1 ? 12 : -7.5);
        d.falloff = (sp_falloff)(trial % 3);
        d.intensity = trial & 1 ? SP_INTENSITY_FULL : SP_INTENSITY_BIPOLAR;
        d.nyquist = trial & 2 ? SP_NYQUIST_SINGLE_SIDEBAND : SP_NYQUIST_SEED;
        sp_emitter pts[30];
        sp_extent regs[60];
        sp_line line;
        random_line(&rng, &d, &line, pts, regs, 30);
        double *ref = malloc(sizeof(double) * d.samples), *fast = malloc(sizeof(double) * d.samples);
        CHECK(sp_fringe_line(&ctx, &d, &line, SP_BACKEND_REFERENCE, ref) == SP_OK);
        CHECK(sp_fringe_line(&ctx, &d, &line, SP_BACKEND_FAST, fast) == SP_OK);
        double e = rel_rms(fast, ref, d.samples);
        worst = fmax(worst, e);
        CHECK_MSG(e < 1e-4, "trial %d: relative RMS %.3g", trial, e);
        free(ref);
        free(fast);
    }
    printf("facets, fast vs reference: worst relative RMS per line %.3g\n", worst);
}

TEST(fast_against_reference_close_and_long)
{
    /* facets 50 um from the hologram, and a 2 mm facet (cut into pieces) */
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d = ft_display(4096, 3.0);
    d.intensity = SP_INTENSITY_FULL;
    sp_emitter pts[3] = {facet(0.1, -0.05, 0.11, -0.052, 1, 0, 0),
                         facet(-1.0, -8.0, 1.0, -8.3, 0.5, 1, 40),
                         facet(0.7, -0.5, 0.69, -0.5, 1, 2, 0)};
    sp_line line = {3, 3, pts, NULL};
    double *ref = malloc(sizeof(double) * d.samples), *fast = malloc(sizeof(double) * d.samples);
    CHECK(sp_fringe_line(&ctx, &d, &line, SP_BACKEND_REFERENCE, ref) == SP_OK);
    CHECK(sp_fringe_line(&ctx, &d, &line, SP_BACKEND_FAST, fast) == SP_OK);
    double e = rel_rms(fast, ref, d.samples);
    CHECK_MSG(e < 1e-4, "relative RMS %.3g", e);
    free(ref);
    free(fast);
}

TEST(tiny_facet_is_its_point)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d = ft_display(4096, 4.0);
    sp_emitter p = sp_emitter_make(0.3, -15.0, 1.0, 0.25);
    sp_emitter f = facet(0.3 - 1e-9, -15.0 + 1e-9, 0.3 + 1e-9, -15.0 - 1e-9, 1.0, 0.25, 0.0);
    sp_line lp = {1, 1, &p, NULL}, lf = {1, 1, &f, NULL};
    for (int b = 0; b < 2; b++) {
        double *a = malloc(sizeof(double) * d.samples), *c = malloc(sizeof(double) * d.samples);
        CHECK(sp_fringe_line(&ctx, &d, &lp, (sp_backend)b, a) == SP_OK);
        CHECK(sp_fringe_line(&ctx, &d, &lf, (sp_backend)b, c) == SP_OK);
        double e = rel_rms(c, a, d.samples);
        CHECK_MSG(e < (b ? 1e-9 : 2e-5), "backend %d: %.3g", b, e);
        free(a);
        free(c);
    }
}

TEST(validation_and_updates)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d = ft_display(1024, 0);
    double out[1024];
    sp_emitter f = facet(0, -10, 0.01, 0.5, 1, 0, 0);
    sp_line l = {1, 1, &f, NULL};
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_FAST, out) == SP_ERR_RANGE);
    CHECK(strstr(ctx.error, "end 2") != NULL);
    f = facet(0, -10, 0.01, -10, 1, 0, NAN);
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_FAST, out) == SP_ERR_RANGE);
    f = facet(0, -10, 0.01, -10, 1, 0, 0);
    f.amp.kind = SP_AMP_LINEAR;
    f.amp.a_end = 2;
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_REFERENCE, out) == SP_ERR_UNSUPPORTED);
    f.amp.kind = SP_AMP_CONSTANT;
    f.kind = (sp_emitter_kind)7;
    CHECK(sp_fringe_line(&ctx, &d, &l, SP_BACKEND_REFERENCE, out) == SP_ERR_INVALID);
    /* the update count: the samples of the range */
    f = facet(0, -10, 0.01, -10, 1, 0, 0);
    double lo, hi;
    CHECK(sp_emitter_range(&d, &f, &lo, &hi));
    size_t n = 0;
    for (int i = 0; i < d.samples; i++)
        n += ft_x(&d, i) >= lo && ft_x(&d, i) <= hi;
    CHECK(sp_fringe_line_updates(&d, &l) == n);
}

int main(void)
{
    RUN(range_is_the_intersection_of_the_ends);
    RUN(reference_against_quadrature_and_the_nyquist_rule);
    RUN(fast_against_reference);
    RUN(fast_against_reference_close_and_long);
    RUN(tiny_facet_is_its_point);
    RUN(validation_and_updates);
    return sp_test_summary();
}
