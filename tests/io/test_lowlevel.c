/*
 * test_lowlevel.c -- the shared low-level writers: atomic files, .npy and
 * PNG.  Checked by independent parses: the npy bytes are decoded here by
 * hand, PNGs are read back with libpng's simplified API.
 */
#include "harness.h"
#include "io/io_internal.h"
#include "scanplane.h"

#include <dirent.h>
#include <png.h>
#include <stdint.h>
#include <sys/stat.h>
#include <unistd.h>

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Number of entries in dir whose name contains needle. */
static int count_named(const char *dir, const char *needle)
{
    DIR *d = opendir(dir);
    int n = 0;
    if (!d)
        return -1;
    struct dirent *e;
    while ((e = readdir(d)))
        n += strstr(e->d_name, needle) != NULL;
    closedir(d);
    return n;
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
    if (b && fread(b, 1, (size_t)*n, f) != (size_t)*n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

TEST(atomic_commit_and_abort)
{
    sp_context ctx;
    sp_context_init(&ctx);
    mkdir("io_atomic", 0777);
    remove("io_atomic/a.txt");
    sp_atomic_file a;
    CHECK(sp_atomic_open(&ctx, &a, "io_atomic/a.txt") == SP_OK);
    fputs("hello", a.f);
    CHECK(file_size("io_atomic/a.txt") == -1); /* not visible before commit */
    CHECK(sp_atomic_close(&ctx, &a, 1) == SP_OK);
    CHECK(file_size("io_atomic/a.txt") == 5);
    /* abort: the old file stays as it was, no temp left */
    CHECK(sp_atomic_open(&ctx, &a, "io_atomic/a.txt") == SP_OK);
    fputs("longer text", a.f);
    CHECK(sp_atomic_close(&ctx, &a, 0) == SP_OK);
    CHECK(file_size("io_atomic/a.txt") == 5);
    CHECK(count_named("io_atomic", ".tmp.") == 0);
}

TEST(atomic_missing_directory_leaves_nothing)
{
    sp_context ctx;
    sp_context_init(&ctx);
    float v[6] = {1, 2, 3, 4, 5, 6};
    CHECK(sp_npy_write_f32(&ctx, "no_such_dir_io/x.npy", v, 2, 3) == SP_ERR_IO);
    CHECK(strstr(ctx.error, "no_such_dir_io/x.npy") != NULL);
    CHECK(file_size("no_such_dir_io/x.npy") == -1);
    CHECK(sp_png_write_gray(&ctx, "no_such_dir_io/x.png", v, 2, 3, 8, NULL, NULL, 0) ==
          SP_ERR_IO);
    CHECK(file_size("no_such_dir_io/x.png") == -1);
    /* bad arguments fail before anything is created */
    mkdir("io_atomic", 0777);
    CHECK(sp_png_write_gray(&ctx, "io_atomic/bits.png", v, 2, 3, 12, NULL, NULL, 0) ==
          SP_ERR_INVALID);
    CHECK(file_size("io_atomic/bits.png") == -1);
    CHECK(count_named("io_atomic", ".tmp.") == 0);
}

/* Independent decode: magic, version 1.0, header dict text, 64-byte
 * alignment, then the little-endian floats. */
TEST(npy_bytes)
{
    sp_context ctx;
    sp_context_init(&ctx);
    const int R = 3, C = 5;
    float v[15];
    for (int i = 0; i < R * C; i++)
        v[i] = (float)(i * 1.5 - 7.25) * (i == 7 ? 1e-30f : 1.0f);
    CHECK(sp_npy_write_f32(&ctx, "io_l.npy", v, R, C) == SP_OK);
    long n = 0;
    unsigned char *b = slurp("io_l.npy", &n);
    CHECK(b != NULL);
    if (!b)
        return;
    CHECK(!memcmp(b, "\x93NUMPY\x01\x00", 8));
    int hlen = b[8] | b[9] << 8;
    CHECK((10 + hlen) % 64 == 0);
    CHECK(b[10 + hlen - 1] == '\n');
    const char *want = "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 5), }";
    CHECK(!memcmp(b + 10, want, strlen(want)));
    CHECK(n == 10 + hlen + 4 * R * C);
    for (int i = 0; i < R * C && n == 10 + hlen + 4 * R * C; i++) {
        const unsigned char *p = b + 10 + hlen + 4 * i;
        uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
                     (uint32_t)p[3] << 24;
        float f;
        memcpy(&f, &u, 4);
        CHECK(f == v[i]);
    }
    free(b);
    float *back = NULL;
    int r = 0, c = 0;
    CHECK(sp_npy_read_f32(&ctx, "io_l.npy", &back, &r, &c) == SP_OK);
    CHECK(r == R && c == C);
    for (int i = 0; back && i < R * C; i++)
        CHECK(back[i] == v[i]);
    free(back);
}

/* Write a hand-made npy (header text given) with `nval` values of width w. */
static void write_npy_text(const char *path, const char *dict, int major, int w, int nval)
{
    FILE *f = fopen(path, "wb");
    size_t dl = strlen(dict);
    int pre = major == 1 ? 10 : 12;
    size_t hlen = dl + 1 + (64 - (pre + dl + 1) % 64) % 64;
    unsigned char m[12] = {0x93, 'N', 'U', 'M', 'P', 'Y', (unsigned char)major, 0};
    m[8] = (unsigned char)(hlen & 0xff);
    m[9] = (unsigned char)(hlen >> 8);
    m[10] = m[11] = 0;
    fwrite(m, 1, (size_t)pre, f);
    fwrite(dict, 1, dl, f);
    for (size_t i = dl; i + 1 < hlen; i++)
        fputc(' ', f);
    fputc('\n', f);
    for (int i = 0; i < nval; i++) {
        if (w == 8) {
            double d = 0.25 * i - 1;
            fwrite(&d, 8, 1, f);
        } else {
            float s = 0.5f * (float)i;
            fwrite(&s, 4, 1, f);
        }
    }
    fclose(f);
}

TEST(npy_read_strict)
{
    sp_context ctx;
    sp_context_init(&ctx);
    float *d = NULL;
    int r, c;
    /* float64, version 2.0, keys in another order: accepted and converted */
    write_npy_text("io_f8.npy", "{'shape': (2, 3), 'fortran_order': False, 'descr': '<f8'}",
                   2, 8, 6);
    CHECK(sp_npy_read_f32(&ctx, "io_f8.npy", &d, &r, &c) == SP_OK);
    CHECK(r == 2 && c == 3);
    for (int i = 0; d && i < 6; i++)
        CHECK(d[i] == (float)(0.25 * i - 1));
    free(d);
    struct {
        const char *dict;
        int w, n;
        const char *msg;
    } bad[] = {
        {"{'descr': '>f4', 'fortran_order': False, 'shape': (2, 3), }", 4, 6, "dtype"},
        {"{'descr': '<i4', 'fortran_order': False, 'shape': (2, 3), }", 4, 6, "dtype"},
        {"{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }", 4, 6, "fortran"},
        {"{'descr': '<f4', 'fortran_order': False, 'shape': (6,), }", 4, 6, "dimensions"},
        {"{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), }", 4, 6, "dimensions"},
        {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 4, 5, "size"},
        {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 4, 7, "size"},
        {"{'descr': '<f4', 'shape': (2, 3), }", 4, 6, "missing"},
        {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3)", 4, 6, "header"},
        {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, x), }", 4, 6, "shape"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        write_npy_text("io_bad.npy", bad[k].dict, 1, bad[k].w, bad[k].n);
        d = NULL;
        sp_status s = sp_npy_read_f32(&ctx, "io_bad.npy", &d, &r, &c);
        CHECK_MSG(s != SP_OK && d == NULL, "case %zu accepted", k);
        CHECK_MSG(strstr(ctx.error, bad[k].msg) != NULL, "case %zu: '%s' lacks '%s'", k,
                  ctx.error, bad[k].msg);
        free(d);
    }
    sp_test_write("io_bad.npy", "\x93NUMPX");
    CHECK(sp_npy_read_f32(&ctx, "io_bad.npy", &d, &r, &c) == SP_ERR_PARSE);
    CHECK(sp_npy_read_f32(&ctx, "io_missing.npy", &d, &r, &c) == SP_ERR_IO);
}

static png_bytep read_png_simple(const char *path, png_uint_32 fmt, png_image *img)
{
    memset(img, 0, sizeof *img);
    img->version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(img, path))
        return NULL;
    img->format = fmt;
    png_bytep buf = malloc(PNG_IMAGE_SIZE(*img));
    if (buf && !png_image_finish_read(img, NULL, buf, 0, NULL)) {
        free(buf);
        return NULL;
    }
    return buf;
}

TEST(png_gray_8_16_and_rgb)
{
    sp_context ctx;
    sp_context_init(&ctx);
    enum { R = 4, C = 7 };
    float v[R * C];
    for (int i = 0; i < R * C; i++)
        v[i] = (float)(i % 9) / 8.0f * 1.2f - 0.1f; /* some clamped below/above */
    v[3] = NAN;
    const char *keys[] = {"scanplane:test", "Software"};
    const char *vals[] = {"value one", "scanplane"};
    for (int bits = 8; bits <= 16; bits += 8) {
        CHECK(sp_png_write_gray(&ctx, "io_g.png", v, R, C, bits, keys, vals, 2) == SP_OK);
        sp_png_image im;
        CHECK(sp_png_read_gray(&ctx, "io_g.png", &im) == SP_OK);
        CHECK(im.rows == R && im.cols == C && im.bits == bits);
        double maxv = bits == 16 ? 65535 : 255;
        for (int i = 0; im.pixels && i < R * C; i++) {
            double x = isnan(v[i]) ? 0 : v[i] < 0 ? 0 : v[i] > 1 ? 1 : v[i];
            CHECK(sp_png_pixel(&im, i / C, i % C) == (unsigned)floor(x * maxv + 0.5));
        }
        int found = 0;
        for (int t = 0; t < im.ntext; t++)
            found += !strcmp(im.keys[t], "scanplane:test") && !strcmp(im.values[t], "value one");
        CHECK(found == 1);
        sp_png_image_free(&im);
        /* and with libpng's own simplified reader, 8-bit grey */
        if (bits == 8) {
            png_image img;
            png_bytep px = read_png_simple("io_g.png", PNG_FORMAT_GRAY, &img);
            CHECK(px != NULL && img.width == C && img.height == R);
            for (int i = 0; px && i < R * C; i++) {
                double x = isnan(v[i]) ? 0 : v[i] < 0 ? 0 : v[i] > 1 ? 1 : v[i];
                CHECK(px[i] == (png_byte)floor(x * 255 + 0.5));
            }
            free(px);
            png_image_free(&img);
        }
    }
    unsigned char rgb[R * C * 3];
    for (int i = 0; i < R * C * 3; i++)
        rgb[i] = (unsigned char)(i * 37 + 11);
    CHECK(sp_png_write_rgb(&ctx, "io_rgb.png", rgb, R, C) == SP_OK);
    png_image img;
    png_bytep px = read_png_simple("io_rgb.png", PNG_FORMAT_RGB, &img);
    CHECK(px != NULL && img.width == C && img.height == R);
    for (int i = 0; px && i < R * C * 3; i++)
        CHECK(px[i] == rgb[i]);
    free(px);
    png_image_free(&img);
    /* a non-PNG is refused cleanly */
    sp_png_image im;
    sp_test_write("io_notpng.png", "not a png at all");
    CHECK(sp_png_read_gray(&ctx, "io_notpng.png", &im) == SP_ERR_PARSE);
    sp_png_image_free(&im);
}


/* Truncations and byte flips of valid files: the readers fail cleanly
 * (or succeed on a flip that keeps the file valid), never crash. */
TEST(readers_survive_damage)
{
    sp_context ctx;
    sp_context_init(&ctx);
    float v[64 * 9];
    for (int i = 0; i < 64 * 9; i++)
        v[i] = (float)((i * 7919) % 101) / 100.0f;
    CHECK(sp_npy_write_f32(&ctx, "io_dmg.npy", v, 9, 64) == SP_OK);
    CHECK(sp_png_write_gray(&ctx, "io_dmg.png", v, 9, 64, 16, NULL, NULL, 0) == SP_OK);
    const char *src[] = {"io_dmg.npy", "io_dmg.png"};
    unsigned long long seed = 4242;
    for (int k = 0; k < 2; k++) {
        long n = 0;
        unsigned char *b = slurp(src[k], &n);
        CHECK(b != NULL);
        for (int it = 0; b && it < 300; it++) {
            long m = it < 150 ? (long)(sp_test_rand(&seed) * n) : n;
            unsigned char *c = malloc((size_t)n);
            memcpy(c, b, (size_t)n);
            if (it >= 150)
                for (int f = 0; f < 4; f++)
                    c[(long)(sp_test_rand(&seed) * n)] ^= (unsigned char)(1 + it % 255);
            FILE *f = fopen("io_dmg.bin", "wb");
            fwrite(c, 1, (size_t)m, f);
            fclose(f);
            free(c);
            sp_status s;
            if (k == 0) {
                float *d = NULL;
                int r, cc;
                s = sp_npy_read_f32(&ctx, "io_dmg.bin", &d, &r, &cc);
                CHECK(s == SP_OK ? d != NULL && r * cc == 9 * 64 : d == NULL);
                free(d);
            } else {
                sp_png_image im;
                s = sp_png_read_gray(&ctx, "io_dmg.bin", &im);
                CHECK(s == SP_OK ? im.pixels != NULL : im.pixels == NULL);
                sp_png_image_free(&im);
            }
            CHECK(s == SP_OK || s == SP_ERR_PARSE || s == SP_ERR_UNSUPPORTED ||
                  s == SP_ERR_RANGE);
            CHECK(s != SP_OK || m == n);
        }
        free(b);
    }
}

int main(void)
{
    RUN(atomic_commit_and_abort);
    RUN(atomic_missing_directory_leaves_nothing);
    RUN(npy_bytes);
    RUN(npy_read_strict);
    RUN(png_gray_8_16_and_rgb);
    RUN(readers_survive_damage);
    return sp_test_summary();
}
