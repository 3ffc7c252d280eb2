/* test_io_review.c -- review fixes of the io stage: the same output named
 * twice gives one sidecar entry (a duplicate JSON key made the sidecar, and
 * so the fringe, unreadable); a plain display file beside a .npy gives its
 * display, while a fringe sidecar without an entry for the file stays an
 * error; an output into a missing folder fails before any file is written. */
#include "harness.h"
#include "scanplane.h"

#include <stdio.h>
#include <string.h>

enum { ROWS = 3, COLS = 101 };

static void small_display(sp_display *d)
{
    sp_display_default(d);
    d->scanplanes = ROWS;
    d->samples = COLS;
}

static int count_of(const char *text, const char *needle)
{
    int n = 0;
    for (const char *p = text; (p = strstr(p, needle)); p += strlen(needle))
        n++;
    return n;
}

TEST(duplicate_output_one_entry)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    sp_display d;
    small_display(&d);
    static float v[ROWS * COLS];
    for (int i = 0; i < ROWS * COLS; i++)
        v[i] = (float)((i % 13) * 0.1 - 0.5);
    const char *paths[3] = {"io_rv_dup.npy", "io_rv_dup.npy", "io_rv_dup.raw"};
    remove("io_rv_dup.json");
    CHECK(sp_encode_write(&ctx, &d, v, NULL, paths, 3) == SP_OK);
    FILE *f = fopen("io_rv_dup.json", "rb");
    char text[8192] = "";
    CHECK(f != NULL);
    if (f) {
        size_t got = fread(text, 1, sizeof text - 1, f);
        text[got] = '\0';
        fclose(f);
    }
    CHECK_MSG(count_of(text, "\"io_rv_dup.npy\"") == 1, "%s", text);
    CHECK(count_of(text, "\"io_rv_dup.raw\"") == 1);
    float *back = NULL;
    int r = 0, c = 0;
    sp_display e;
    CHECK_MSG(sp_fringe_read(&ctx, "io_rv_dup.npy", &back, &r, &c, &e) == SP_OK, "%s",
              ctx.error);
    CHECK(back && r == ROWS && c == COLS && back[7] == v[7]);
    free(back);
    back = NULL;
    CHECK(sp_fringe_read(&ctx, "io_rv_dup.raw", &back, &r, &c, &e) == SP_OK);
    free(back);
}

TEST(plain_display_beside_npy)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    static float v[ROWS * COLS];
    for (int i = 0; i < ROWS * COLS; i++)
        v[i] = (float)(i % 7);
    CHECK(sp_npy_write_f32(&ctx, "io_rv_plain.npy", v, ROWS, COLS) == SP_OK);
    FILE *f = fopen("io_rv_plain.json", "wb");
    CHECK(f != NULL);
    if (f) {
        fprintf(f, "{\"display\": {\"scanplanes\": %d, \"samples\": %d, "
                   "\"wavelength_nm\": 532, \"pitch_mm\": 0.002}}\n", ROWS, COLS);
        fclose(f);
    }
    float *back = NULL;
    int r = 0, c = 0;
    sp_display e;
    CHECK_MSG(sp_fringe_read(&ctx, "io_rv_plain.npy", &back, &r, &c, &e) == SP_OK, "%s",
              ctx.error);
    CHECK(e.wavelength_nm == 532 && e.pitch_mm == 0.002 && e.samples == COLS);
    CHECK(back && back[8] == v[8]);
    free(back);
    back = NULL;
    /* a display file of another size is a shape error, not a silent resize */
    f = fopen("io_rv_plain.json", "wb");
    if (f) {
        fprintf(f, "{\"display\": {\"scanplanes\": %d, \"samples\": %d}}\n", ROWS, COLS + 1);
        fclose(f);
    }
    CHECK(sp_fringe_read(&ctx, "io_rv_plain.npy", &back, &r, &c, &e) == SP_ERR_PARSE);
    CHECK(back == NULL);
    /* a JSON that is neither a fringe sidecar nor a display file: an error */
    f = fopen("io_rv_plain.json", "wb");
    if (f) {
        fprintf(f, "{\"colour\": \"blue\"}\n");
        fclose(f);
    }
    CHECK(sp_fringe_read(&ctx, "io_rv_plain.npy", &back, &r, &c, &e) != SP_OK);
    CHECK(back == NULL);
    /* a raw file still needs a real sidecar entry for its mapping */
    FILE *raw = fopen("io_rv_plain.raw", "wb");
    if (raw) {
        for (int i = 0; i < ROWS * COLS; i++)
            fputc(i & 0xff, raw);
        fclose(raw);
    }
    f = fopen("io_rv_plain.json", "wb");
    if (f) {
        fprintf(f, "{\"display\": {\"scanplanes\": %d, \"samples\": %d}}\n", ROWS, COLS);
        fclose(f);
    }
    CHECK(sp_fringe_read(&ctx, "io_rv_plain.raw", &back, &r, &c, &e) != SP_OK);
    CHECK(back == NULL);
}

/* An output into a missing folder fails before anything is written: the
 * other outputs of the call do not appear without their sidecar. */
TEST(unwritable_folder_writes_nothing)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    small_display(&d);
    static float v[ROWS * COLS];
    const char *paths[2] = {"io_rv_first.npy", "io_rv_no_such_dir/x.png"};
    remove("io_rv_first.npy");
    remove("io_rv_first.json");
    CHECK(sp_encode_write(&ctx, &d, v, NULL, paths, 2) == SP_ERR_IO);
    CHECK_MSG(strstr(ctx.error, "io_rv_no_such_dir/x.png") != NULL, "%s", ctx.error);
    FILE *f = fopen("io_rv_first.npy", "rb");
    CHECK(f == NULL);
    if (f)
        fclose(f);
    f = fopen("io_rv_first.json", "rb");
    CHECK(f == NULL);
    if (f)
        fclose(f);
    const char *ok[1] = {"io_rv_first.npy"};
    CHECK(sp_encode_write(&ctx, &d, v, NULL, ok, 1) == SP_OK);
}

/* A byte-order mark at the start of a point file is skipped; anywhere else
 * it is still an error naming line and field. */
TEST(byte_order_mark)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    sp_test_write("bom.hiro", "\xEF\xBB\xBF" "0 1.5 -10 0.25 2\n1 -1 -20 0 1 0\n");
    CHECK(sp_hiro_read(&ctx, "bom.hiro", &ps) == SP_OK);
    CHECK(ps.nlines == 1 && ps.lines[0].count == 2);
    if (ps.nlines == 1 && ps.lines[0].count == 2) {
        CHECK_NEAR(ps.lines[0].pts[0].x, 1.5, 0);
        CHECK(ps.lines[0].pts[0].nregions == -1 && ps.lines[0].pts[1].nregions == 0);
    }
    sp_pointset_free(&ps);
    sp_test_write("bom2.hiro", "0 1.5 -10 0.25 2\n\xEF\xBB\xBF" "1 -1 -20 0 1 0\n");
    CHECK(sp_hiro_read(&ctx, "bom2.hiro", &ps) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "bom2.hiro:2: field 1") != NULL, "%s", ctx.error);
    sp_pointset_free(&ps);
}

int main(void)
{
    RUN(duplicate_output_one_entry);
    RUN(plain_display_beside_npy);
    RUN(unwritable_folder_writes_nothing);
    RUN(byte_order_mark);
    return sp_test_summary();
}
