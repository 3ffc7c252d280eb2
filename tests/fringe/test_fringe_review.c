/* test_fringe_review.c -- review fix: an intensity that overflows (absurd
 * amplitude, a point a hair's breadth behind a sample) is an error naming
 * the scanplane and sample, never an inf/NaN frame handed on as a success. */
#include "harness.h"
#include "scanplane.h"

static sp_display small_display(void)
{
    sp_display d;
    sp_display_default(&d);
    d.samples = 1001; /* odd: sample 500 sits at x = 0 */
    d.scanplanes = 3;
    return d;
}

TEST(overflow_is_an_error)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d = small_display();
    static float frame[3 * 1001];
    static double line[1001];
    for (int be = 0; be < 2; be++) {
        sp_backend backend = be ? SP_BACKEND_REFERENCE : SP_BACKEND_FAST;
        ctx.backend = backend;
        /* a point 1e-300 mm behind sample 500: 1/r overflows even double */
        sp_pointset ps;
        CHECK(sp_pointset_init(&ps, 3) == SP_OK);
        sp_emitter e = sp_emitter_make(0.0, -1e-300, 1.0, 0.0);
        CHECK(sp_pointset_add(&ps, 2, &e) == SP_OK);
        CHECK(sp_fringe_frame(&ctx, &d, &ps, frame) == SP_ERR_RANGE);
        CHECK_MSG(strstr(ctx.error, "scanplane 2, sample 500") != NULL, "%s", ctx.error);
        CHECK(sp_fringe_line(&ctx, &d, &ps.lines[2], backend, line) == SP_ERR_RANGE);
        CHECK_MSG(strstr(ctx.error, "sample 500") != NULL, "%s", ctx.error);
        sp_pointset_free(&ps);
        /* an amplitude beyond the float range of the frame */
        CHECK(sp_pointset_init(&ps, 3) == SP_OK);
        e = sp_emitter_make(0.3, -20.0, 1e300, 0.0);
        CHECK(sp_pointset_add(&ps, 1, &e) == SP_OK);
        CHECK(sp_fringe_frame(&ctx, &d, &ps, frame) == SP_ERR_RANGE);
        CHECK_MSG(strstr(ctx.error, "scanplane 1,") != NULL, "%s", ctx.error);
        sp_pointset_free(&ps);
        /* large but representable: still fine */
        CHECK(sp_pointset_init(&ps, 3) == SP_OK);
        e = sp_emitter_make(0.3, -20.0, 1e30, 0.0);
        CHECK(sp_pointset_add(&ps, 1, &e) == SP_OK);
        CHECK(sp_fringe_frame(&ctx, &d, &ps, frame) == SP_OK);
        sp_pointset_free(&ps);
    }
}

int main(void)
{
    RUN(overflow_is_an_error);
    return sp_test_summary();
}
