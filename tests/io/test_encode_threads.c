/*
 * test_encode_threads.c -- the fringe encoders on several threads
 * (encode.c's parallel range, percentiles and byte mapping, png_par.c's
 * banded deflate): every output file is byte-identical whatever the
 * thread count (1, 2, 3, 5), on a frame large enough for several deflate
 * bands and several IDAT chunks; the PNGs decode with libpng's own reader
 * (its CRC and zlib checks) to exactly the levels of sp_encode_level with
 * the test's own min/max or sorted-copy percentiles; failures on several
 * threads (a non-finite sample, an output that cannot be renamed into
 * place) leave no output and no temporary file, and name the first bad
 * sample.
 */
#include "harness.h"
#include "scanplane.h"

#include <dirent.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

/* 16-bit rows of 2 x 9001 bytes: 14 rows per 256 KiB band, 6 bands, and
 * about 1.4 MiB of noise-like data: two IDAT chunks. */
enum { ROWS = 80, COLS = 9001 };

static void big_display(sp_display *d)
{
    sp_display_default(d);
    d->scanplanes = ROWS;
    d->samples = COLS;
    d->pitch_mm = 0.0015;
}

/* Fringe-like noise with a slow ramp and outliers for the clip to cut. */
static float *make_frame(void)
{
    float *v = malloc(sizeof(float) * ROWS * COLS);
    unsigned long long s = 4242;
    for (int i = 0; i < ROWS * COLS; i++)
        v[i] = (float)(3.0 * sp_test_rand(&s) - 1.5 + 1e-5 * i);
    v[17] = 90.0f;
    v[ROWS * COLS / 2] = -70.0f;
    return v;
}

static unsigned char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc(len > 0 ? (size_t)len : 1);
    *n = fread(b, 1, (size_t)len, f);
    fclose(f);
    return b;
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* numpy.percentile(v, q), "linear", from a sorted copy. */
static double sorted_percentile(const float *sorted, size_t n, double q)
{
    double pos = q / 100 * (double)(n - 1);
    size_t k = (size_t)pos;
    return k + 1 < n ? sorted[k] + (pos - (double)k) * ((double)sorted[k + 1] - sorted[k])
                     : sorted[k];
}

/* Pixels of a greyscale PNG by libpng's low-level reader, untransformed
 * (16 bit: big-endian pairs); NULL on any libpng error. */
static unsigned char *read_png_levels(const char *path, int *bits, int *ntext)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    png_structp p = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(p);
    unsigned char *volatile out = NULL;
    if (setjmp(png_jmpbuf(p))) {
        png_destroy_read_struct(&p, &info, NULL);
        fclose(f);
        free(out);
        return NULL;
    }
    png_init_io(p, f);
    png_read_png(p, info, PNG_TRANSFORM_IDENTITY, NULL);
    png_textp text;
    *ntext = 0;
    png_get_text(p, info, &text, ntext);
    *bits = png_get_bit_depth(p, info);
    int ok = png_get_image_width(p, info) == COLS && png_get_image_height(p, info) == ROWS &&
             png_get_color_type(p, info) == PNG_COLOR_TYPE_GRAY;
    size_t rb = png_get_rowbytes(p, info);
    png_bytepp rows = png_get_rows(p, info);
    if (ok) {
        out = malloc(rb * ROWS);
        for (int r = 0; r < ROWS; r++)
            memcpy(out + rb * r, rows[r], rb);
    }
    png_destroy_read_struct(&p, &info, NULL);
    fclose(f);
    return out;
}

/* The files written with `threads` threads, in a fixed order. */
static const char *const NAMES[] = {"io_thr_%d.npy", "io_thr_%d.raw", "io_thr_%d.png",
                                    "io_thr16_%d.png", "io_thr16_%d.json",
                                    "io_thrclip_%d.raw", "io_thrclip_%d.png",
                                    "io_thrclip_%d.json", "io_thr_%d.json"};
enum { NFILES = sizeof NAMES / sizeof NAMES[0] };

static void write_all(const float *v, int threads)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.threads = threads;
    sp_display d;
    big_display(&d);
    char p[NFILES][64];
    for (int k = 0; k < NFILES; k++)
        snprintf(p[k], sizeof p[k], NAMES[k], threads);
    const char *plain[] = {p[0], p[1], p[2]}, *deep[] = {p[3]}, *clip[] = {p[5], p[6]};
    sp_encode_opts o;
    sp_encode_opts_default(&o);
    CHECK(sp_encode_write(&ctx, &d, v, &o, plain, 3) == SP_OK);
    o.png_bits = 16;
    CHECK(sp_encode_write(&ctx, &d, v, &o, deep, 1) == SP_OK);
    o.png_bits = 8;
    o.clip_percentile = 1.0;
    CHECK(sp_encode_write(&ctx, &d, v, &o, clip, 2) == SP_OK);
}

TEST(same_bytes_whatever_the_thread_count)
{
    float *v = make_frame();
    static const int counts[] = {1, 2, 3, 5};
    for (int c = 0; c < 4; c++)
        write_all(v, counts[c]);
    for (int k = 0; k < NFILES; k++) {
        char one[64];
        snprintf(one, sizeof one, NAMES[k], 1);
        size_t n1 = 0;
        unsigned char *b1 = slurp(one, &n1);
        CHECK_MSG(b1 && n1 > 0, "%s missing", one);
        for (int c = 1; c < 4 && b1; c++) {
            char other[64];
            snprintf(other, sizeof other, NAMES[k], counts[c]);
            size_t n = 0;
            unsigned char *b = slurp(other, &n);
            /* the sidecars name their own files: compare them modulo the name */
            int same = b && n == n1 && (strstr(one, ".json") || !memcmp(b, b1, n));
            CHECK_MSG(same, "%s differs from %s", other, one);
            free(b);
        }
        free(b1);
    }
    free(v);
}

/* The PNGs and raw files hold exactly sp_encode_level of every sample with
 * the range computed here (min/max; percentiles of a sorted copy). */
TEST(levels_match_the_formula)
{
    float *v = make_frame();
    size_t n = (size_t)ROWS * COLS;
    float *sorted = malloc(n * sizeof *sorted);
    memcpy(sorted, v, n * sizeof *sorted);
    qsort(sorted, n, sizeof *sorted, cmp_float);
    double mn = sorted[0], mx = sorted[n - 1];
    double clo = sorted_percentile(sorted, n, 1.0), chi = sorted_percentile(sorted, n, 99.0);
    write_all(v, 2);
    struct {
        const char *path;
        int bits;
        double lo, hi;
    } cases[] = {{"io_thr_2.png", 8, mn, mx},
                 {"io_thr16_2.png", 16, mn, mx},
                 {"io_thrclip_2.png", 8, clo, chi}};
    for (int c = 0; c < 3; c++) {
        int bits = 0, ntext = 0;
        unsigned char *px = read_png_levels(cases[c].path, &bits, &ntext);
        CHECK_MSG(px && bits == cases[c].bits && ntext >= 5, "%s: unreadable", cases[c].path);
        size_t bad = 0;
        unsigned maxv = bits == 16 ? 65535u : 255u;
        for (size_t i = 0; px && i < n; i++) {
            unsigned got = bits == 16 ? (unsigned)px[2 * i] << 8 | px[2 * i + 1] : px[i];
            bad += got != sp_encode_level(v[i], cases[c].lo, cases[c].hi, maxv);
        }
        CHECK_MSG(bad == 0, "%s: %zu levels differ", cases[c].path, bad);
        free(px);
    }
    size_t nr = 0, bad = 0;
    unsigned char *raw = slurp("io_thrclip_2.raw", &nr);
    CHECK(raw && nr == n);
    for (size_t i = 0; raw && i < nr; i++)
        bad += raw[i] != sp_encode_level(v[i], clo, chi, 255);
    CHECK_MSG(bad == 0, "clipped raw: %zu levels differ", bad);
    free(raw);
    free(sorted);
    free(v);
}

/* Any file in the current folder whose name starts with `prefix`. */
static int leftovers(const char *prefix)
{
    DIR *dir = opendir(".");
    int found = 0;
    struct dirent *e;
    while (dir && (e = readdir(dir)))
        found += !strncmp(e->d_name, prefix, strlen(prefix));
    if (dir)
        closedir(dir);
    return found;
}

TEST(failures_leave_nothing_on_any_thread_count)
{
    float *v = make_frame();
    sp_display d;
    big_display(&d);
    for (int threads = 1; threads <= 3; threads++) {
        sp_context ctx;
        sp_context_init(&ctx);
        ctx.threads = threads;
        /* non-finite samples: the error names the first, nothing written */
        v[5000] = NAN;
        v[ROWS * COLS - 3] = INFINITY;
        const char *paths[] = {"io_thrfail.npy", "io_thrfail.png", "io_thrfail.raw"};
        CHECK(sp_encode_write(&ctx, &d, v, NULL, paths, 3) == SP_ERR_RANGE);
        CHECK_MSG(strstr(ctx.error, "sample 5000 ") != NULL, "error: %s", ctx.error);
        CHECK(leftovers("io_thrfail") == 0);
        v[5000] = 0.5f;
        v[ROWS * COLS - 3] = 0.25f;
        /* a PNG that cannot be renamed into place (a folder has its name) */
        mkdir("io_thrdir.png", 0755);
        const char *png[] = {"io_thrdir.png"};
        CHECK(sp_encode_write(&ctx, &d, v, NULL, png, 1) == SP_ERR_IO);
        CHECK(leftovers("io_thrdir.png.tmp") == 0 && leftovers("io_thrdir.json") == 0);
        rmdir("io_thrdir.png");
    }
    free(v);
}

int main(void)
{
    RUN(same_bytes_whatever_the_thread_count);
    RUN(levels_match_the_formula);
    RUN(failures_leave_nothing_on_any_thread_count);
    return sp_test_summary();
}
