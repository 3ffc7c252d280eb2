/*
 * test_stream_rows.c -- sp_fringe_rows and sp_fringe_field_rows: any band of
 * rows (bands of 1, 3 and 7 lines over a 9-line display whose point set has
 * 7 lines, so the last rows are empty) equals those rows of the whole-frame
 * calls bit for bit, for both backends and 1 and 2 threads; lines outside
 * the band are not checked (a bad emitter there does not stop the band, and
 * is refused by the band that holds it); bands outside the display are
 * refused.  The distributed `fringe` (docs/mpi.md) relies on this.
 */
#include "harness.h"
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static sp_context ctx;

static sp_display small_display(void)
{
    sp_display d;
    sp_display_default(&d);
    d.samples = 2048;
    d.scanplanes = 9;
    return d;
}

/* Line j holds j + 1 points at x and depth growing with j: rows differ. */
static void scene(sp_pointset *ps, int lines)
{
    sp_pointset_init(ps, lines);
    for (int j = 0; j < lines; j++)
        for (int p = 0; p <= j; p++) {
            sp_emitter e = sp_emitter_make(-1.0 + 0.35 * p + 0.05 * j,
                                           -(20.0 + 0.7 * j + 0.2 * p), 1.0, 0.3 * p);
            sp_pointset_add(ps, j, &e);
        }
}

/* Every band of `band` lines against the whole frame; per = 1 fringe, 2 field. */
static void check_bands(const sp_display *d, const sp_pointset *ps, int per, int band)
{
    size_t row = (size_t)per * (size_t)d->samples, n = (size_t)d->scanplanes * row;
    float *whole = malloc(n * sizeof *whole), *part = malloc(n * sizeof *part);
    ctx.threads = 1;
    CHECK((per == 1 ? sp_fringe_frame(&ctx, d, ps, whole)
                    : sp_fringe_field_frame(&ctx, d, ps, whole)) == SP_OK);
    for (int th = 1; th <= 2; th++) {
        ctx.threads = th;
        memset(part, 0xff, n * sizeof *part);
        for (int j0 = 0; j0 < d->scanplanes; j0 += band) {
            int k = j0 + band <= d->scanplanes ? band : d->scanplanes - j0;
            sp_status s = per == 1 ? sp_fringe_rows(&ctx, d, ps, j0, k, part + j0 * row)
                                   : sp_fringe_field_rows(&ctx, d, ps, j0, k, part + j0 * row);
            CHECK_MSG(s == SP_OK, "band %d+%d: %s", j0, k, ctx.error);
        }
        CHECK_MSG(!memcmp(whole, part, n * sizeof *whole),
                  "per %d, bands of %d, %d threads: not the frame's rows", per, band, th);
    }
    /* the frame is not trivially equal: rows differ from each other */
    CHECK(memcmp(whole, whole + row, row * sizeof *whole) != 0);
    free(whole);
    free(part);
}

TEST(bands_are_the_frame)
{
    sp_display d = small_display();
    sp_pointset ps;
    scene(&ps, 7);
    for (int b = 0; b < 2; b++) {
        ctx.backend = b ? SP_BACKEND_REFERENCE : SP_BACKEND_FAST;
        for (int band = 1; band <= 7; band += 3) {
            check_bands(&d, &ps, 1, band);
            check_bands(&d, &ps, 2, band);
        }
    }
    sp_pointset_free(&ps);
}

TEST(only_the_band_is_checked)
{
    sp_display d = small_display();
    sp_pointset ps;
    scene(&ps, 7);
    sp_emitter bad = sp_emitter_make(0.0, 5.0, 1.0, 0.0); /* z >= 0: refused */
    sp_pointset_add(&ps, 5, &bad);
    float *rows = malloc(2 * 3 * (size_t)d.samples * sizeof *rows);
    ctx.backend = SP_BACKEND_FAST;
    ctx.threads = 2;
    CHECK(sp_fringe_rows(&ctx, &d, &ps, 0, 3, rows) == SP_OK);
    CHECK(sp_fringe_field_rows(&ctx, &d, &ps, 1, 3, rows) == SP_OK);
    CHECK(sp_fringe_rows(&ctx, &d, &ps, 4, 3, rows) != SP_OK && strstr(ctx.error, "5"));
    CHECK(sp_fringe_field_rows(&ctx, &d, &ps, 5, 1, rows) != SP_OK);
    sp_pointset_free(&ps);
    free(rows);
}

TEST(bands_outside_refused)
{
    sp_display d = small_display();
    sp_pointset ps;
    scene(&ps, 3);
    float *rows = malloc(2 * (size_t)d.scanplanes * (size_t)d.samples * sizeof *rows);
    CHECK(sp_fringe_rows(&ctx, &d, &ps, -1, 2, rows) == SP_ERR_INVALID);
    CHECK(sp_fringe_rows(&ctx, &d, &ps, 8, 2, rows) == SP_ERR_INVALID &&
          strstr(ctx.error, "rows 8..9"));
    CHECK(sp_fringe_rows(&ctx, &d, &ps, 0, 0, rows) == SP_ERR_INVALID);
    CHECK(sp_fringe_field_rows(&ctx, &d, &ps, 9, 1, rows) == SP_ERR_INVALID);
    CHECK(sp_fringe_rows(&ctx, NULL, &ps, 0, 1, rows) == SP_ERR_INVALID);
    sp_pointset_free(&ps);
    free(rows);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(bands_are_the_frame);
    RUN(only_the_band_is_checked);
    RUN(bands_outside_refused);
    return sp_test_summary();
}
