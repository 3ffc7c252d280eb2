/*
 * png.c -- PNG files through libpng: greyscale 8/16 bit from values in
 * [0, 1], RGB 8 bit, and a greyscale reader (with the tEXt chunks) for
 * sp_fringe_read.  Row 0 is the top of the image.  Grey value
 * v in [0, 1] is stored as floor(v * (2^bits - 1) + 0.5); values outside [0, 1]
 * are clamped and NaN is stored as 0.
 *
 * libpng reports errors by longjmp: every object a longjmp could leak is
 * allocated before setjmp and freed after it.
 */
#include "io/io_internal.h"

#include <errno.h>
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

static void png_error_fn(png_structp png, png_const_charp msg)
{
    char *buf = png_get_error_ptr(png);
    snprintf(buf, 256, "%s", msg);
    png_longjmp(png, 1);
}

static void png_warning_fn(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

typedef struct {
    int rows, cols, bits, channels;
    const float *gray;         /* channels == 1 */
    const unsigned char *rgb;  /* channels == 3 */
    const char *const *keys, *const *values;
    int ntext;
} png_job;

static void fill_row(const png_job *j, int r, unsigned char *row)
{
    size_t c0 = (size_t)r * (size_t)j->cols;
    if (j->channels == 3) {
        memcpy(row, j->rgb + 3 * c0, 3 * (size_t)j->cols);
        return;
    }
    double maxv = j->bits == 16 ? 65535.0 : 255.0;
    for (int c = 0; c < j->cols; c++) {
        double v = j->gray[c0 + (size_t)c];
        v = v > 0 ? (v < 1 ? v : 1) : 0; /* NaN fails v > 0: stored as 0 */
        unsigned q = (unsigned)floor(v * maxv + 0.5); /* round half up */
        if (j->bits == 16) {
            row[2 * c] = (unsigned char)(q >> 8); /* PNG is big-endian */
            row[2 * c + 1] = (unsigned char)(q & 0xff);
        } else {
            row[c] = (unsigned char)q;
        }
    }
}

/* Encode into an open stream; returns 0 or -1 with msg set. */
static int png_encode(FILE *f, const png_job *j, unsigned char *row, png_text *text,
                      char *msg)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, msg, png_error_fn,
                                              png_warning_fn);
    if (!png) {
        snprintf(msg, 256, "cannot create PNG writer");
        return -1;
    }
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        if (!info)
            snprintf(msg, 256, "cannot create PNG info");
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_init_io(png, f);
    /* libpng's default width limit is 10^6; ours is SP_PNG_MAX_SIDE */
    png_set_user_limits(png, SP_PNG_MAX_SIDE, SP_PNG_MAX_SIDE);
    /* Fringes are noise-like and compress little: favour speed. */
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_IHDR(png, info, (png_uint_32)j->cols, (png_uint_32)j->rows, j->bits,
                 j->channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    for (int i = 0; i < j->ntext; i++) {
        text[i].compression = PNG_TEXT_COMPRESSION_NONE;
        text[i].key = (png_charp)j->keys[i];
        text[i].text = (png_charp)j->values[i];
        text[i].text_length = strlen(j->values[i]);
    }
    if (j->ntext > 0)
        png_set_text(png, info, text, j->ntext);
    png_write_info(png, info);
    for (int r = 0; r < j->rows; r++) {
        fill_row(j, r, row);
        png_write_row(png, row);
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return 0;
}

static sp_status png_write_job(sp_context *ctx, const char *path, const png_job *j)
{
    if (j->rows < 1 || j->cols < 1 || j->cols > SP_PNG_MAX_SIDE || j->rows > SP_PNG_MAX_SIDE)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: PNG size %d x %d out of range", path,
                       j->rows, j->cols);
    if (j->ntext < 0 || (j->ntext > 0 && (!j->keys || !j->values)))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: bad PNG text list", path);
    for (int i = 0; i < j->ntext; i++) {
        size_t kl = j->keys[i] ? strlen(j->keys[i]) : 0;
        if (kl < 1 || kl > 79 || !j->values[i])
            return sp_fail(ctx, SP_ERR_INVALID, "%s: PNG text key %d must be 1..79 chars",
                           path, i);
    }
    size_t rowbytes = (size_t)j->cols * (size_t)j->channels * (j->bits == 16 ? 2 : 1);
    unsigned char *row = malloc(rowbytes);
    png_text *text = calloc((size_t)(j->ntext > 0 ? j->ntext : 1), sizeof *text);
    char msg[256] = "";
    sp_atomic_file a;
    sp_status s = SP_OK;
    if (!row || !text)
        s = sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    else if (!(s = sp_atomic_open(ctx, &a, path))) {
        if (png_encode(a.f, j, row, text, msg)) {
            sp_atomic_close(ctx, &a, 0);
            s = sp_fail(ctx, SP_ERR_IO, "%s: PNG write failed: %s", path, msg);
        } else {
            s = sp_atomic_close(ctx, &a, 1);
        }
    }
    free(row);
    free(text);
    return s;
}

sp_status sp_png_write_gray(sp_context *ctx, const char *path, const float *data, int rows,
                            int cols, int bits, const char *const *keys,
                            const char *const *values, int ntext)
{
    if (bits != 8 && bits != 16)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: PNG bits must be 8 or 16, got %d", path, bits);
    if (!data)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: no image data", path);
    png_job j = {rows, cols, bits, 1, data, NULL, keys, values, ntext};
    return png_write_job(ctx, path, &j);
}

sp_status sp_png_write_rgb(sp_context *ctx, const char *path, const unsigned char *rgb,
                           int rows, int cols)
{
    if (!rgb)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: no image data", path);
    png_job j = {rows, cols, 8, 3, NULL, rgb, NULL, NULL, 0};
    return png_write_job(ctx, path, &j);
}

/* ---- reading ----------------------------------------------------------- */

void sp_png_image_free(sp_png_image *im)
{
    if (!im)
        return;
    free(im->pixels);
    for (int i = 0; i < im->ntext; i++) {
        free(im->keys[i]);
        free(im->values[i]);
    }
    free(im->keys);
    free(im->values);
    memset(im, 0, sizeof *im);
}

static int copy_text(png_structp png, png_infop info, sp_png_image *im)
{
    png_textp text = NULL;
    int n = 0;
    png_get_text(png, info, &text, &n);
    if (n <= 0)
        return 0;
    im->keys = calloc((size_t)n, sizeof *im->keys);
    im->values = calloc((size_t)n, sizeof *im->values);
    if (!im->keys || !im->values)
        return -1;
    for (int i = 0; i < n; i++) {
        im->keys[i] = strdup(text[i].key ? text[i].key : "");
        im->values[i] = strdup(text[i].text ? text[i].text : "");
        im->ntext = i + 1;
        if (!im->keys[i] || !im->values[i])
            return -1;
    }
    return 0;
}

/* The decode proper; im->pixels is allocated inside, freed by the caller
 * on failure too (it is reachable through im after a longjmp). */
static int png_decode(FILE *f, sp_png_image *im, unsigned char ***rowsp, char *msg)
{
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, msg, png_error_fn,
                                             png_warning_fn);
    if (!png) {
        snprintf(msg, 256, "cannot create PNG reader");
        return -1;
    }
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        if (!info)
            snprintf(msg, 256, "cannot create PNG info");
        png_destroy_read_struct(&png, &info, NULL);
        return -1;
    }
    png_init_io(png, f);
    png_set_user_limits(png, SP_PNG_MAX_SIDE, SP_PNG_MAX_SIDE);
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    int bits = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
    if (type != PNG_COLOR_TYPE_GRAY || (bits != 8 && bits != 16) ||
        png_get_interlace_type(png, info) != PNG_INTERLACE_NONE) {
        snprintf(msg, 256, "not an 8- or 16-bit non-interlaced greyscale PNG");
        png_destroy_read_struct(&png, &info, NULL);
        return -1;
    }
    if ((unsigned long long)w * h > (1ull << 31)) {
        snprintf(msg, 256, "image too large (%u x %u)", (unsigned)w, (unsigned)h);
        png_destroy_read_struct(&png, &info, NULL);
        return -1;
    }
    im->rows = (int)h;
    im->cols = (int)w;
    im->bits = bits;
    size_t rowbytes = (size_t)w * (bits == 16 ? 2 : 1);
    im->pixels = malloc(rowbytes * h);
    *rowsp = malloc(sizeof(unsigned char *) * h);
    if (!im->pixels || !*rowsp)
        png_error(png, "out of memory");
    for (png_uint_32 r = 0; r < h; r++)
        (*rowsp)[r] = im->pixels + rowbytes * r;
    png_read_image(png, *rowsp);
    png_read_end(png, info);
    if (copy_text(png, info, im))
        png_error(png, "out of memory");
    png_destroy_read_struct(&png, &info, NULL);
    return 0;
}

sp_status sp_png_read_gray(sp_context *ctx, const char *path, sp_png_image *im)
{
    memset(im, 0, sizeof *im);
    FILE *f = fopen(path, "rb");
    if (!f)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    unsigned char sig[8];
    if (fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8)) {
        fclose(f);
        return sp_fail(ctx, SP_ERR_PARSE, "%s: not a PNG file", path);
    }
    rewind(f);
    char msg[256] = "";
    unsigned char **rows = NULL;
    int bad = png_decode(f, im, &rows, msg);
    free(rows);
    fclose(f);
    if (bad) {
        sp_png_image_free(im);
        return sp_fail(ctx, SP_ERR_PARSE,
                       "%s: PNG read failed: %s (the file is cut short or damaged)", path, msg);
    }
    return SP_OK;
}

unsigned sp_png_pixel(const sp_png_image *im, int r, int c)
{
    size_t i = (size_t)r * (size_t)im->cols + (size_t)c;
    if (im->bits == 16)
        return (unsigned)im->pixels[2 * i] << 8 | im->pixels[2 * i + 1];
    return im->pixels[i];
}
