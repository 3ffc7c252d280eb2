/*
 * test_encode.c -- fringe encodings: the raw byte mapping against its
 * formula with the test's own min/max and sorted percentiles, PNG pixels
 * read back with libpng, the .npy bytes, the sidecar loaded by
 * sp_display_load, sp_fringe_read round trips, and failures that leave no
 * file behind.
 */
#include "harness.h"
#include "io/io_internal.h"
#include "scanplane.h"

#include <png.h>
#include <sys/stat.h>

enum { ROWS = 5, COLS = 301 };

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

static void small_display(sp_display *d)
{
    sp_display_default(d);
    d->scanplanes = ROWS;
    d->samples = COLS;
    d->pitch_mm = 0.0015;
    d->reference_angle_deg = 12.5;
}

/* An asymmetric frame: rows differ, a ramp plus a few outliers. */
static void make_frame(float *v)
{
    unsigned long long s = 99;
    for (int j = 0; j < ROWS; j++)
        for (int i = 0; i < COLS; i++)
            v[j * COLS + i] = (float)(j * 0.7 - 2 + (i % 17) * 0.1 + sp_test_rand(&s) * 0.05);
    v[3] = 40.0f;      /* outliers that clipping should cut */
    v[COLS + 5] = -35.0f;
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* numpy.percentile(v, q) (linear) from a fully sorted copy. */
static double sorted_percentile(const float *v, size_t n, double q)
{
    float *c = malloc(n * sizeof *c);
    memcpy(c, v, n * sizeof *c);
    qsort(c, n, sizeof *c, cmp_float);
    double pos = q / 100 * (double)(n - 1);
    size_t k = (size_t)pos;
    double r = k + 1 < n ? c[k] + (pos - (double)k) * ((double)c[k + 1] - c[k]) : c[k];
    free(c);
    return r;
}

static int byte_of(double v, double lo, double hi)
{
    double t = (v - lo) / (hi - lo);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return (int)floor(255 * t + 0.5);
}

static unsigned char *slurp(const char *path, long *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    *n = ftell(f);
    rewind(f);
    unsigned char *b = malloc((size_t)*n + 1);
    if (fread(b, 1, (size_t)*n, f) != (size_t)*n)
        *n = -1;
    fclose(f);
    return b;
}

static void check_raw(const char *path, const float *v, double lo, double hi)
{
    long n = 0;
    unsigned char *b = slurp(path, &n);
    CHECK(b && n == ROWS * COLS);
    int bad = 0;
    for (long i = 0; b && i < n && n == ROWS * COLS; i++)
        bad += b[i] != byte_of(v[i], lo, hi);
    CHECK_MSG(bad == 0, "%d bytes differ from the formula", bad);
    free(b);
}

TEST(range_and_percentile)
{
    sp_context ctx;
    sp_context_init(&ctx);
    float v[ROWS * COLS];
    make_frame(v);
    double lo, hi;
    CHECK(sp_encode_range(&ctx, v, ROWS * COLS, 0, &lo, &hi) == SP_OK);
    CHECK(lo == -35.0 && hi == 40.0);
    for (double p = 0.1; p < 50; p += 7.3) {
        CHECK(sp_encode_range(&ctx, v, ROWS * COLS, p, &lo, &hi) == SP_OK);
        CHECK_NEAR(lo, sorted_percentile(v, ROWS * COLS, p), 1e-6);
        CHECK_NEAR(hi, sorted_percentile(v, ROWS * COLS, 100 - p), 1e-6);
    }
    /* all-equal and tiny inputs */
    float c[7] = {2, 2, 2, 2, 2, 2, 2};
    CHECK(sp_encode_range(&ctx, c, 7, 10, &lo, &hi) == SP_OK && lo == 2 && hi == 2);
    CHECK(sp_encode_level(2, lo, hi, 255) == 0);
    CHECK(sp_encode_range(&ctx, c, 1, 25, &lo, &hi) == SP_OK && lo == 2);
    CHECK(sp_encode_range(&ctx, v, 10, 50, &lo, &hi) == SP_ERR_INVALID);
    CHECK(sp_encode_range(&ctx, v, 10, -1, &lo, &hi) == SP_ERR_INVALID);
    c[3] = NAN;
    CHECK(sp_encode_range(&ctx, c, 7, 0, &lo, &hi) == SP_ERR_RANGE);
}

TEST(write_all_formats)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    small_display(&d);
    float v[ROWS * COLS];
    make_frame(v);
    sp_encode_opts o;
    sp_encode_opts_default(&o);
    remove("io_enc.json");
    const char *paths[] = {"io_enc.npy", "io_enc.png", "io_enc.raw"};
    CHECK(sp_encode_write(&ctx, &d, v, &o, paths, 3) == SP_OK);
    check_raw("io_enc.raw", v, -35, 40);
    /* npy: read back exactly */
    float *back = NULL;
    int r, c;
    CHECK(sp_npy_read_f32(&ctx, "io_enc.npy", &back, &r, &c) == SP_OK);
    CHECK(r == ROWS && c == COLS);
    for (int i = 0; back && i < ROWS * COLS; i++)
        CHECK(back[i] == v[i]);
    free(back);
    /* png: libpng's simplified reader, pixels = the raw bytes */
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    CHECK(png_image_begin_read_from_file(&img, "io_enc.png"));
    img.format = PNG_FORMAT_GRAY;
    png_bytep px = malloc(PNG_IMAGE_SIZE(img));
    CHECK(png_image_finish_read(&img, NULL, px, 0, NULL));
    CHECK(img.width == COLS && img.height == ROWS);
    int bad = 0;
    for (int i = 0; i < ROWS * COLS; i++)
        bad += px[i] != byte_of(v[i], -35, 40);
    CHECK(bad == 0);
    free(px);
    png_image_free(&img);
    /* the sidecar is a display file */
    sp_display e;
    sp_display_default(&e);
    CHECK(sp_display_load(&ctx, &e, "io_enc.json") == SP_OK);
    CHECK(e.scanplanes == ROWS && e.samples == COLS && e.pitch_mm == 0.0015 &&
          e.reference_angle_deg == 12.5);
    long n;
    char *txt = (char *)slurp("io_enc.json", &n);
    txt[n] = '\0';
    CHECK(strstr(txt, "\"format\": \"scanplane-fringe\"") != NULL);
    CHECK(strstr(txt, "\"io_enc.raw\": {\"encoding\": \"raw8\", \"lo\": -35, \"hi\": 40}") != NULL);
    CHECK(strstr(txt, "\"io_enc.png\": {\"encoding\": \"png8\"") != NULL);
    CHECK(strstr(txt, "\"io_enc.npy\": {\"encoding\": \"npy\"") != NULL);
    free(txt);
}

TEST(clip_and_png16)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    small_display(&d);
    float v[ROWS * COLS];
    make_frame(v);
    sp_encode_opts o = {2.5, 16};
    const char *paths[] = {"io_clip.raw", "io_clip.png"};
    CHECK(sp_encode_write(&ctx, &d, v, &o, paths, 2) == SP_OK);
    double lo = sorted_percentile(v, ROWS * COLS, 2.5);
    double hi = sorted_percentile(v, ROWS * COLS, 97.5);
    check_raw("io_clip.raw", v, lo, hi);
    sp_png_image im;
    CHECK(sp_png_read_gray(&ctx, "io_clip.png", &im) == SP_OK && im.bits == 16);
    int bad = 0;
    for (int i = 0; im.pixels && i < ROWS * COLS; i++) {
        double t = (v[i] - lo) / (hi - lo);
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        bad += sp_png_pixel(&im, i / COLS, i % COLS) != (unsigned)floor(65535 * t + 0.5);
    }
    CHECK(bad == 0);
    sp_png_image_free(&im);
}

TEST(fringe_read_back)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    small_display(&d);
    float v[ROWS * COLS];
    make_frame(v);
    sp_encode_opts o = {1.0, 8};
    const char *paths[] = {"io_rb.npy", "io_rb.png", "io_rb.raw", "io_rb16.png"};
    CHECK(sp_encode_write(&ctx, &d, v, &o, paths, 3) == SP_OK);
    o.png_bits = 16;
    CHECK(sp_encode_write(&ctx, &d, v, &o, paths + 3, 1) == SP_OK);
    double lo = sorted_percentile(v, ROWS * COLS, 1), hi = sorted_percentile(v, ROWS * COLS, 99);
    for (int k = 0; k < 4; k++) {
        float *f = NULL;
        int r = 0, c = 0;
        sp_display e;
        CHECK_MSG(sp_fringe_read(&ctx, paths[k], &f, &r, &c, &e) == SP_OK, "%s: %s", paths[k],
                  ctx.error);
        CHECK(r == ROWS && c == COLS && e.pitch_mm == 0.0015 && e.reference_angle_deg == 12.5);
        double tol = k == 0 ? 0 : (hi - lo) / (k == 3 ? 65535 : 255) * 0.5 * 1.0001;
        int bad = 0;
        for (int i = 0; f && i < ROWS * COLS; i++) {
            double want = k == 0 ? v[i] : v[i] < lo ? lo : v[i] > hi ? hi : v[i];
            bad += fabs(f[i] - want) > tol + 1e-6 * fabs(want);
        }
        CHECK_MSG(bad == 0, "%s: %d samples off", paths[k], bad);
        free(f);
    }
    /* a PNG without its sidecar: the text chunks carry display and mapping */
    remove("io_rb16.json");
    float *f = NULL;
    int r, c;
    sp_display e;
    CHECK(sp_fringe_read(&ctx, "io_rb16.png", &f, &r, &c, &e) == SP_OK);
    CHECK(r == ROWS && c == COLS && e.pitch_mm == 0.0015 && e.reference_angle_deg == 12.5);
    CHECK(f && fabs(f[COLS + 5] - lo) < 1e-4 && fabs(f[3] - hi) < 1e-4);
    free(f);
    /* a raw without a sidecar cannot be read */
    rename("io_rb.json", "io_rb.json.bak");
    CHECK(sp_fringe_read(&ctx, "io_rb.raw", &f, &r, &c, &e) == SP_ERR_IO);
    CHECK(f == NULL && strstr(ctx.error, "sidecar") != NULL);
    rename("io_rb.json.bak", "io_rb.json");
    /* a truncated raw is an error naming the size */
    sp_test_write("io_rb.raw", "abc");
    CHECK(sp_fringe_read(&ctx, "io_rb.raw", &f, &r, &c, &e) == SP_ERR_PARSE);
    CHECK(f == NULL && strstr(ctx.error, "expected 5 x 301") != NULL);
}

TEST(failures_leave_nothing)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    small_display(&d);
    float v[ROWS * COLS];
    make_frame(v);
    const char *missing[] = {"io_no_dir/f.npy", "io_no_dir/f.raw", "io_no_dir/f.png"};
    for (int k = 0; k < 3; k++) {
        CHECK(sp_encode_write(&ctx, &d, v, NULL, missing + k, 1) == SP_ERR_IO);
        CHECK(!exists(missing[k]) && !exists("io_no_dir/f.json"));
    }
    /* unknown extension: refused before anything is written */
    remove("io_ext_first.npy");
    const char *mixed[] = {"io_ext_first.npy", "io_ext.tiff"};
    CHECK(sp_encode_write(&ctx, &d, v, NULL, mixed, 2) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "io_ext.tiff") != NULL && !exists("io_ext_first.npy"));
    /* a non-finite sample: nothing written */
    v[100] = INFINITY;
    const char *one[] = {"io_inf.npy"};
    remove("io_inf.npy");
    CHECK(sp_encode_write(&ctx, &d, v, NULL, one, 1) == SP_ERR_RANGE);
    CHECK(!exists("io_inf.npy") && !exists("io_inf.json"));
}


/* Separate writes with one stem: the sidecar keeps the other files while
 * the display is the same, and drops them when it changes. */
TEST(sidecar_merge)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    small_display(&d);
    float v[ROWS * COLS];
    make_frame(v);
    const char *npy[] = {"io_mg.npy"}, *png[] = {"io_mg.png"};
    remove("io_mg.json");
    CHECK(sp_encode_write(&ctx, &d, v, NULL, npy, 1) == SP_OK);
    CHECK(sp_encode_write(&ctx, &d, v, NULL, png, 1) == SP_OK);
    float *f = NULL;
    int r, c;
    sp_display e;
    CHECK(sp_fringe_read(&ctx, "io_mg.npy", &f, &r, &c, &e) == SP_OK);
    free(f);
    CHECK(sp_fringe_read(&ctx, "io_mg.png", &f, &r, &c, &e) == SP_OK);
    free(f);
    d.wavelength_nm = 532;
    CHECK(sp_encode_write(&ctx, &d, v, NULL, png, 1) == SP_OK);
    CHECK(sp_fringe_read(&ctx, "io_mg.npy", &f, &r, &c, &e) == SP_ERR_PARSE);
    CHECK(f == NULL && strstr(ctx.error, "no entry for 'io_mg.npy'") != NULL);
    CHECK(sp_fringe_read(&ctx, "io_mg.png", &f, &r, &c, &e) == SP_OK && e.wavelength_nm == 532);
    free(f);
}

int main(void)
{
    RUN(range_and_percentile);
    RUN(write_all_formats);
    RUN(clip_and_png16);
    RUN(fringe_read_back);
    RUN(failures_leave_nothing);
    RUN(sidecar_merge);
    return sp_test_summary();
}
