/*
 * test_hiro_hostile.c -- point files as an attacker writes them: streams
 * that never end a line (/dev/zero), lines past the cap, more points than
 * the limit, read errors, empty files, and the generous end of the range
 * (one point with 10^6 regions reads, within the default line cap).  Also
 * the origin table that lets the fringe stage name a point's line.
 */
#include "harness.h"
#include "scanplane.h"

#include <time.h>

static sp_context ctx;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

#define HAS(text) CHECK_MSG(strstr(ctx.error, text), "got: %s", ctx.error)

TEST(dev_zero_is_an_error_at_once)
{
    sp_pointset ps;
    double t0 = now();
    CHECK(sp_hiro_read(&ctx, "/dev/zero", &ps) == SP_ERR_PARSE);
    HAS("/dev/zero:1: NUL byte");
    CHECK(now() - t0 < 5);
    sp_pointset_free(&ps);
}

TEST(read_error_is_not_end_of_file)
{
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, ".", &ps) == SP_ERR_IO); /* a folder: read() fails */
    HAS(".:1: read error: Is a directory");
    sp_pointset_free(&ps);
}

TEST(empty_file)
{
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, sp_test_write("hh_empty.hiro", ""), &ps) == SP_ERR_PARSE);
    HAS("hh_empty.hiro: the file is empty (0 bytes)");
    /* comments only: a legal file with no points (what an empty point set
     * writes), not an error */
    CHECK(sp_hiro_read(&ctx, sp_test_write("hh_comment.hiro", "# nothing\n"), &ps) == SP_OK);
    CHECK(sp_pointset_count(&ps) == 0);
    sp_pointset_free(&ps);
}

TEST(line_and_point_limits)
{
    /* a 3000-byte line without a newline against a 0.002 MiB cap */
    char big[3001];
    memset(big, '7', 3000);
    big[3000] = '\0';
    sp_test_write("hh_long.hiro", big);
    sp_pointset ps;
    CHECK(sp_limits_set(&ctx, &ctx.limits, "point_line_mb", "0.002") == SP_OK);
    CHECK(sp_hiro_read(&ctx, "hh_long.hiro", &ps) == SP_ERR_RANGE);
    HAS("hh_long.hiro:1: line longer than");
    HAS("point_line_mb");
    sp_limits_default(&ctx.limits);

    FILE *f = fopen("hh_many.hiro", "w");
    for (int i = 0; i < 50; i++)
        fprintf(f, "%d 0 -10 0 1\n", i);
    fclose(f);
    CHECK(sp_limits_set(&ctx, &ctx.limits, "point_count", "40") == SP_OK);
    CHECK(sp_hiro_read(&ctx, "hh_many.hiro", &ps) == SP_ERR_RANGE);
    HAS("hh_many.hiro:41: more than 40 points");
    sp_limits_default(&ctx.limits);
    CHECK(sp_hiro_read(&ctx, "hh_many.hiro", &ps) == SP_OK && sp_pointset_count(&ps) == 50);
    sp_pointset_free(&ps);
}

TEST(a_million_regions_fit)
{
    /* one point with 10^6 regions [k, k + 0.5] mm, written as %.17g would
     * write them (the worst case is ~48 bytes a region: here ~18) */
    FILE *f = fopen("hh_regions.hiro", "w");
    fprintf(f, "0 0 -10 0 1 1000000");
    for (int k = 0; k < 1000000; k++)
        fprintf(f, " %.17g %.17g", k * 1e-3, k * 1e-3 + 4e-4);
    fprintf(f, "\n");
    fclose(f);
    sp_pointset ps;
    sp_status s = sp_hiro_read(&ctx, "hh_regions.hiro", &ps);
    CHECK_MSG(s == SP_OK, "%s", ctx.error);
    if (!s) {
        CHECK(ps.nlines == 1 && ps.lines[0].count == 1);
        const sp_emitter *e = &ps.lines[0].pts[0];
        CHECK(e->nregions == 1000000);
        CHECK_NEAR(e->regions[999999].start, 999.999, 1e-12);
        sp_pointset_free(&ps);
    }
    remove("hh_regions.hiro");
    /* more regions than a point may have: refused before they are read */
    f = fopen("hh_toomany.hiro", "w");
    fprintf(f, "0 0 -10 0 1 3000000 0 1\n");
    fclose(f);
    CHECK(sp_hiro_read(&ctx, "hh_toomany.hiro", &ps) == SP_ERR_PARSE);
    HAS("hh_toomany.hiro:1: field 6");
}

TEST(origin_names_each_points_line)
{
    sp_test_write("hh_origin.hiro", "# header\n0 0 -10 0 1\n\n1 1 -10 0 1\nscanplane 3\n"
                                    "0 2 -10 0 1\n0 3 -10 0 1 1 -1 1\n");
    sp_pointset ps;
    sp_hiro_origin o;
    CHECK(sp_hiro_read_origin(&ctx, "hh_origin.hiro", &ps, &o) == SP_OK);
    CHECK(sp_hiro_origin_line(&o, 0, 0) == 2);
    CHECK(sp_hiro_origin_line(&o, 0, 1) == 4);
    CHECK(sp_hiro_origin_line(&o, 3, 0) == 6);
    CHECK(sp_hiro_origin_line(&o, 4, 0) == 7);
    CHECK(sp_hiro_origin_line(&o, 4, 1) == 0); /* no such point */
    CHECK(sp_hiro_origin_line(&o, 1, 0) == 0);
    sp_hiro_origin_free(&o);
    sp_hiro_origin_free(&o);
    sp_pointset_free(&ps);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(dev_zero_is_an_error_at_once);
    RUN(read_error_is_not_end_of_file);
    RUN(empty_file);
    RUN(line_and_point_limits);
    RUN(a_million_regions_fit);
    RUN(origin_names_each_points_line);
    return sp_test_summary();
}
