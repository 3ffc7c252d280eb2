/*
 * test_facet_tile.c -- tiling a segment with facets chained end to end:
 * the tiling starts at (0, 0) and ends exactly at (width, 0); facets are
 * chained; all but the last keep their drawn widths (replayed from the same
 * stream); the drift is removed by the documented shear; a smooth
 * distribution gives a flat tiling; the count follows width / eta_w; a
 * distribution that never advances is refused.
 */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx_;

static sp_facet_dist dist(void)
{
    sp_facet_dist f;
    sp_facet_dist_default(&f);
    return f;
}

TEST(ends_exactly_at_the_segment_end)
{
    sp_facet_dist f = dist();
    sp_facet_tiling t = {0};
    for (int s = 0; s < 50; s++) {
        sp_facet_rng r;
        sp_facet_rng_seed(&r, 3, (unsigned long long)s);
        double width = 0.05 + 0.3 * s; /* mm, lengths in um */
        CHECK(sp_facet_tile_segment(&ctx_, &f, 1e-3, width, &r, 1000000, &t) == SP_OK);
        CHECK(t.count >= 1);
        CHECK(t.v[0].w0 == 0 && t.v[0].h0 == 0);
        CHECK(t.v[t.count - 1].w1 == width && t.v[t.count - 1].h1 == 0);
        for (int i = 1; i < t.count; i++)
            CHECK(t.v[i].w0 == t.v[i - 1].w1 && t.v[i].h0 == t.v[i - 1].h1);
        for (int i = 0; i < t.count; i++)
            CHECK(t.v[i].w1 >= t.v[i].w0);
    }
    sp_facet_tiling_free(&t);
}

TEST(drawn_widths_kept_and_drift_sheared_away)
{
    sp_facet_dist f = dist();
    f.angle = SP_FANG_GAUSSIAN;
    f.ang_sigma = 0.5;
    sp_facet_tiling t = {0};
    sp_facet_rng r, replay;
    sp_facet_rng_seed(&r, 8, 1);
    replay = r;
    double width = 2.0;
    CHECK(sp_facet_tile_segment(&ctx_, &f, 1e-3, width, &r, 1000000, &t) == SP_OK);
    /* replay the draws: the unsheared chain */
    double w = 0, h = 0, hs[100000], ws[100000];
    int n = 0;
    while (w < width && n < 100000) {
        double l, a;
        sp_facet_draw(&f, &replay, &l, &a);
        double dw = 1e-3 * l * cos(a), dh = 1e-3 * l * sin(a);
        if (w + dw >= width) {
            dh *= (width - w) / dw;
            dw = width - w;
        }
        w += dw;
        h += dh;
        ws[n] = w;
        hs[n++] = h;
    }
    CHECK(n == t.count);
    double h_end = h;
    for (int i = 0; i < t.count - 1 && i < n; i++) {
        CHECK_NEAR(t.v[i].w1, ws[i], 1e-12);
        CHECK_NEAR(t.v[i].h1, hs[i] - h_end * ws[i] / width, 1e-12);
    }
    /* about width / eta_w facets */
    sp_facet_stats st;
    CHECK(sp_facet_stats_analytic(&ctx_, &f, &st) == SP_OK);
    double expect = width / (1e-3 * st.mean_width.analytic);
    CHECK_MSG(fabs(t.count - expect) < 5 * sqrt(expect), "%d facets, expected ~%.0f", t.count,
              expect);
    sp_facet_tiling_free(&t);
}

TEST(smooth_distribution_is_flat)
{
    sp_facet_dist f = dist();
    f.ang_lo = f.ang_hi = 0;
    sp_facet_tiling t = {0};
    sp_facet_rng r;
    sp_facet_rng_seed(&r, 1, 1);
    CHECK(sp_facet_tile_segment(&ctx_, &f, 1e-3, 1.0, &r, 100000, &t) == SP_OK);
    for (int i = 0; i < t.count; i++)
        CHECK(t.v[i].h0 == 0 && t.v[i].h1 == 0);
    sp_facet_tiling_free(&t);
}

TEST(never_advancing_is_refused)
{
    sp_facet_dist f = dist();
    double a[2] = {-M_PI / 2, M_PI / 2}, w[2] = {1, 1};
    f.angle = SP_FANG_DISCRETE;
    CHECK(sp_facet_pmf_set(&ctx_, &f.ang_pmf, a, w, 2, "a") == SP_OK);
    sp_facet_tiling t = {0};
    sp_facet_rng r;
    sp_facet_rng_seed(&r, 1, 1);
    CHECK(sp_facet_tile_segment(&ctx_, &f, 1e-3, 1.0, &r, 10000, &t) == SP_ERR_RANGE);
    CHECK(strstr(ctx_.error, "10000 facets") != NULL);
    CHECK(sp_facet_tile_segment(&ctx_, &f, 1e-3, -1.0, &r, 10000, &t) == SP_ERR_INVALID);
    sp_facet_tiling_free(&t);
}

int main(void)
{
    sp_context_init(&ctx_);
    RUN(ends_exactly_at_the_segment_end);
    RUN(drawn_widths_kept_and_drift_sheared_away);
    RUN(smooth_distribution_is_flat);
    RUN(never_advancing_is_refused);
    return sp_test_summary();
}
