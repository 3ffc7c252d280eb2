/* test_view_pruned.c -- the fast path's pruned pupil transform (qk DFTs
 * of length ql on the decimated band, then the twiddled sums for the P
 * pupil samples only) and its polyphase convolution, against the direct
 * path (view.c: the full length-Q FFT, the explicit eye kernel), for every
 * split Q = qk ql of one geometry: qk = 1 (the full FFT), the split the
 * geometry chose, and splits with ql < P (the pupil samples wrap around
 * the length-ql outputs).  The bands cover the spectrum's bin 0 (the
 * seed's two-sideband band), the bin M / 2 (an eye at the zone's edge)
 * and the wrap of the pupil FFT's slots.  The fast path works in single
 * precision per eye: the tolerance, 2e-6 of the image maximum, is 4 times
 * the largest difference measured (5e-7); an error of the split (a wrong
 * twiddle, a row read at the wrong offset) gives 0.1-1. */
#include "view_test_util.h"
#include "scanplane/view.h"
#include "view/view_internal.h"

static sp_context ctx;

static double max_rel_diff(const float *a, const float *b, size_t n)
{
    double m = 0, d = 0;
    for (size_t i = 0; i < n; i++) {
        m = fmax(m, fabs(b[i]));
        d = fmax(d, fabs(a[i] - b[i]));
    }
    return m > 0 ? d / m : d;
}

static float *point_frame(const sp_display *d, unsigned long long seed)
{
    float *f = calloc((size_t)d->scanplanes * d->samples, sizeof *f);
    for (int j = 0; f && j < d->scanplanes; j++) {
        vt_point p[5];
        for (int i = 0; i < 5; i++)
            p[i] = vt_pt(-12.0 + 24.0 * sp_test_rand(&seed), -20.0 - 70.0 * sp_test_rand(&seed),
                         0.3 + sp_test_rand(&seed));
        vt_fringe_line(d, p, 5, f + (size_t)j * d->samples);
    }
    return f;
}

/* Whether the band of g holds the spectrum bin `bin` (bins taken mod M). */
static int band_has(const spv_geom *g, long bin)
{
    for (int b = 0; b < g->nb; b++) {
        long i = (g->m_lo + b) % g->M;
        if ((i < 0 ? i + g->M : i) == bin)
            return 1;
    }
    return 0;
}

TEST(every_split_equals_the_direct_path)
{
    const char *presets[3] = {"mark1", "mark1-seed", "mark1"};
    const double eyes[3] = {20.0, 5.0, 0.0}; /* the third: at the zone's edge */
    int zero = 0, nyquist = 0, wrapped = 0, tried = 0;
    double worst = 0;
    for (int c = 0; c < 3; c++) {
        sp_display d;
        CHECK(sp_display_preset(&ctx, &d, presets[c]) == SP_OK);
        d.samples = 32768;
        d.scanplanes = 2;
        sp_view_opts o;
        sp_view_opts_default(&o);
        o.focus_mm = -40.0;
        o.eye_x_mm = eyes[c];
        if (c == 2) {
            double lo, hi;
            CHECK(sp_view_zone(&ctx, &d, 0.0, o.pupil_mm, &lo, &hi) == SP_OK);
            o.eye_x_mm = hi;
        }
        spv_geom g;
        CHECK(spv_geom_init(&ctx, &d, &o, &g) == SP_OK);
        CHECK(g.qk * g.ql == g.Q && g.conv_m >= 1);
        CHECK((g.ql & (g.ql - 1)) == 0);
        zero |= band_has(&g, 0);
        nyquist |= band_has(&g, g.M / 2);
        wrapped |= ((g.m_lo - g.m_c) % g.Q + g.Q) % g.Q + g.nb > g.Q;
        float *f = point_frame(&d, 7 + c);
        size_t n = (size_t)g.rows * g.cols;
        float *ref = malloc(sizeof *ref * n), *fast = malloc(sizeof *fast * n);
        CHECK(f && ref && fast && spv_render_direct(&ctx, f, &g, ref) == SP_OK);
        /* the chosen split, the full FFT, and smaller ql down to P / 6 */
        int splits[5] = {g.ql, g.Q, g.ql / 2, g.ql / 4, g.ql / 8};
        for (int s = 0; ref && fast && s < 5; s++) {
            int ql = splits[s];
            if (ql < 2 || g.Q % ql)
                continue;
            spv_geom h = g;
            h.ql = ql;
            h.qk = g.Q / ql;
            float *imgs[1] = {fast};
            CHECK(spv_render_fast(&ctx, f, &h, 1, imgs) == SP_OK);
            double e = max_rel_diff(fast, ref, n);
            CHECK_MSG(e < 2e-6, "%s eye %g: split %d x %d (P %d): %g", presets[c], o.eye_x_mm,
                      h.qk, h.ql, h.P, e);
            worst = fmax(worst, e);
            tried += ql < g.P;
        }
        free(f);
        free(ref);
        free(fast);
    }
    CHECK_MSG(zero && nyquist && wrapped, "bin 0 %d, M/2 %d, wrap %d", zero, nyquist, wrapped);
    CHECK(tried >= 3); /* splits whose pupil samples wrap around ql */
    printf("pruned pupil transform: worst relative difference %.3g\n", worst);
}

/* The split the geometry chooses: Q a multiple of a power of two, at
 * least the sampling's need (the direct path with the old 2-3-5 rule had
 * Q = 20250 for this view: the step may only get finer). */
TEST(chosen_length)
{
    sp_display d;
    CHECK(sp_display_preset(&ctx, &d, "mark1") == SP_OK);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.focus_mm = -36.0;
    spv_geom g;
    CHECK(spv_geom_init(&ctx, &d, &o, &g) == SP_OK);
    CHECK(g.Q >= 20250 && g.Q <= 20250 * 1.1);
    CHECK(g.ql >= 512 && g.ql <= 4096 && g.qk * g.ql == g.Q);
    printf("Mark I, 600 mm, focus -36: Q %d = %d x %d, P %d, step %.4g um\n", g.Q, g.qk,
           g.ql, g.P, 1e3 * g.dp);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(every_split_equals_the_direct_path);
    RUN(chosen_length);
    return sp_test_summary();
}
