/*
 * png_par.c -- greyscale PNG from ready-made levels, compressed on several
 * threads: the fringe encoder's PNG (encode.c).  Same image as libpng
 * writes from the same levels (png.c reads both), built by hand so that
 * the deflate work can be shared:
 *   - each row gets PNG filter 1 (Sub: byte minus the byte one pixel to the
 *     left), the filter png.c has always used for fringes;
 *   - the filtered rows are cut into bands of BAND_BYTES (fixed, so the file
 *     is the same whatever the thread count), each band deflated on its own
 *     (raw deflate, level 1 -- fringes are noise-like and compress little --
 *     ended by a sync flush, the last by Z_FINISH), the bands concatenated:
 *     one valid zlib stream (a band never refers back into the previous
 *     one), with the zlib header and the Adler-32 of the whole data
 *     combined from the bands' (adler32_combine), as pigz does;
 *   - chunks: signature, IHDR, tEXt (one per key), IDAT (at most 1 MiB
 *     each), IEND, each with its CRC-32.
 * The file is written as the rows arrive (sp_png_stream_*, io_internal.h):
 * the rows of whole bands at a time, each lot deflated on the threads and
 * appended, so that a frame can be encoded band by band (render --stream,
 * encode_stream.c) into the bytes of the one-call writer
 * (sp_png_write_levels = open, all rows, close).
 * References: PNG (ISO/IEC 15948, W3C REC-PNG), RFC 1950 (zlib), RFC 1951
 * (deflate).
 */
#include "io/io_internal.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

enum { BAND_BYTES = 1 << 18, IDAT_MAX = 1 << 20 };

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* One chunk: length, type, data, CRC-32 of type and data. */
static int put_chunk(FILE *f, const char *type, const unsigned char *data, size_t n)
{
    unsigned char head[8], tail[4];
    put32(head, (uint32_t)n);
    memcpy(head + 4, type, 4);
    uLong crc = crc32(0L, head + 4, 4);
    if (n)
        crc = crc32(crc, data, (uInt)n);
    put32(tail, (uint32_t)crc);
    return fwrite(head, 1, 8, f) == 8 && (n == 0 || fwrite(data, 1, n, f) == n) &&
           fwrite(tail, 1, 4, f) == 4;
}

/* A band of filtered rows, deflated. */
typedef struct band {
    int r0, r1;           /* rows [r0, r1)                      */
    unsigned char *out;   /* compressed bytes                   */
    size_t nout;
    uLong adler;          /* Adler-32 of its filtered bytes     */
    size_t nin;
    int failed;
} band;

/* Filter rows [b->r0, b->r1) (filter Sub) and deflate them. */
static void deflate_band(band *b, const unsigned char *levels, size_t rowbytes, int bpp,
                         int last)
{
    size_t nin = (size_t)(b->r1 - b->r0) * (rowbytes + 1);
    unsigned char *in = malloc(nin);
    z_stream z;
    memset(&z, 0, sizeof z);
    uLong bound = deflateBound(&z, (uLong)nin) + 64;
    b->out = malloc(bound);
    if (!in || !b->out || deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
        b->failed = 1;
        free(in);
        return;
    }
    for (int r = b->r0; r < b->r1; r++) {
        const unsigned char *src = levels + (size_t)r * rowbytes;
        unsigned char *dst = in + (size_t)(r - b->r0) * (rowbytes + 1);
        dst[0] = 1; /* Sub */
        for (size_t i = 0; i < rowbytes; i++)
            dst[1 + i] = (unsigned char)(src[i] - (i >= (size_t)bpp ? src[i - bpp] : 0));
    }
    b->nin = nin;
    b->adler = adler32(adler32(0L, Z_NULL, 0), in, (uInt)nin);
    z.next_in = in;
    z.avail_in = (uInt)nin;
    z.next_out = b->out;
    z.avail_out = (uInt)bound;
    int rc = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
    b->failed = last ? rc != Z_STREAM_END : rc != Z_OK || z.avail_in != 0;
    b->nout = bound - z.avail_out;
    deflateEnd(&z);
    free(in);
}

/* Append n compressed bytes to the pending IDAT data, writing each full
 * chunk of IDAT_MAX bytes as it fills. */
static int idat_put(sp_png_stream *p, const unsigned char *data, size_t n)
{
    for (size_t at = 0; at < n;) {
        size_t take = n - at < IDAT_MAX - p->used ? n - at : IDAT_MAX - p->used;
        memcpy(p->idat + p->used, data + at, take);
        p->used += take;
        at += take;
        if (p->used == IDAT_MAX) {
            if (!put_chunk(p->a.f, "IDAT", p->idat, p->used))
                return 0;
            p->used = 0;
        }
    }
    return 1;
}

static int write_text(FILE *f, const char *key, const char *value)
{
    size_t kl = strlen(key), vl = strlen(value);
    unsigned char *t = malloc(kl + 1 + vl);
    if (!t)
        return 0;
    memcpy(t, key, kl);
    t[kl] = 0;
    memcpy(t + kl + 1, value, vl);
    int ok = put_chunk(f, "tEXt", t, kl + 1 + vl);
    free(t);
    return ok;
}

sp_status sp_png_stream_open(sp_context *ctx, sp_png_stream *p, const char *path, int rows,
                             int cols, int bits, const char *const *keys,
                             const char *const *values, int ntext, int threads)
{
    memset(p, 0, sizeof *p);
    if (rows < 1 || cols < 1 || cols > (1 << 24) || rows > (1 << 24) ||
        (bits != 8 && bits != 16))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: PNG size %d x %d, %d bits out of range",
                       path, rows, cols, bits);
    for (int i = 0; i < ntext; i++) {
        size_t kl = keys[i] ? strlen(keys[i]) : 0;
        if (kl < 1 || kl > 79 || !values[i])
            return sp_fail(ctx, SP_ERR_INVALID, "%s: PNG text key %d must be 1..79 chars",
                           path, i);
    }
    p->rows = rows;
    p->cols = cols;
    p->bits = bits;
    p->threads = threads > 0 ? threads : 1;
    p->rowbytes = (size_t)cols * (bits == 16 ? 2 : 1);
    p->per = sp_png_band_rows(cols, bits);
    p->adler = adler32(0L, Z_NULL, 0);
    if (!(p->idat = malloc(IDAT_MAX)))
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    sp_status s = sp_atomic_open(ctx, &p->a, path);
    if (s) {
        free(p->idat);
        p->idat = NULL;
        return s;
    }
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char ihdr[13];
    put32(ihdr, (uint32_t)cols);
    put32(ihdr + 4, (uint32_t)rows);
    ihdr[8] = (unsigned char)bits;
    ihdr[9] = 0;  /* greyscale */
    ihdr[10] = 0; /* deflate */
    ihdr[11] = 0; /* adaptive filtering (per-row filter bytes) */
    ihdr[12] = 0; /* no interlace */
    int ok = fwrite(sig, 1, 8, p->a.f) == 8 && put_chunk(p->a.f, "IHDR", ihdr, 13);
    for (int i = 0; i < ntext && ok; i++)
        ok = write_text(p->a.f, keys[i], values[i]);
    p->idat[p->used++] = 0x78; /* CMF: deflate, 32 KiB window */
    p->idat[p->used++] = 0x01; /* FLG: (0x78 * 256 + 0x01) % 31 == 0, fastest */
    p->ok = ok;
    if (!ok) {
        sp_atomic_close(ctx, &p->a, 0);
        free(p->idat);
        p->idat = NULL;
        return sp_fail(ctx, SP_ERR_IO, "%s: PNG write failed: %s", path, strerror(errno));
    }
    return SP_OK;
}

int sp_png_band_rows(int cols, int bits)
{
    size_t rowbytes = (size_t)cols * (bits == 16 ? 2 : 1);
    int per = (int)(BAND_BYTES / (rowbytes + 1));
    return per < 1 ? 1 : per;
}

sp_status sp_png_stream_rows(sp_context *ctx, sp_png_stream *p, const unsigned char *levels,
                             int nrows)
{
    const char *path = p->a.path;
    if (nrows < 1 || p->next + nrows > p->rows ||
        (nrows % p->per && p->next + nrows != p->rows))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "%s: PNG rows %d..%d: not whole bands of %d rows within %d rows", path,
                       p->next, p->next + nrows - 1, p->per, p->rows);
    int nb = (nrows + p->per - 1) / p->per;
    band *bands = calloc((size_t)nb, sizeof *bands);
    if (!bands)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    for (int b = 0; b < nb; b++) {
        bands[b].r0 = b * p->per;
        bands[b].r1 = b * p->per + p->per < nrows ? b * p->per + p->per : nrows;
    }
    int failed = 0, end = p->next + nrows == p->rows;
#pragma omp parallel for schedule(dynamic, 1) num_threads(p->threads) reduction(| : failed)
    for (int b = 0; b < nb; b++) {
        deflate_band(&bands[b], levels, p->rowbytes, p->bits / 8, end && b == nb - 1);
        failed |= bands[b].failed;
    }
    for (int b = 0; b < nb && !failed && p->ok; b++) {
        p->adler = adler32_combine(p->adler, bands[b].adler, (z_off_t)bands[b].nin);
        p->ok = idat_put(p, bands[b].out, bands[b].nout);
    }
    for (int b = 0; b < nb; b++)
        free(bands[b].out);
    free(bands);
    p->next += nrows;
    if (failed)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory compressing the PNG", path);
    if (!p->ok)
        return sp_fail(ctx, SP_ERR_IO, "%s: PNG write failed: %s", path, strerror(errno));
    return SP_OK;
}

sp_status sp_png_stream_close(sp_context *ctx, sp_png_stream *p, int commit)
{
    sp_status s = SP_OK;
    if (!p->idat)
        return SP_OK; /* never opened, or closed */
    if (commit && p->next != p->rows)
        s = sp_fail(ctx, SP_ERR_INVALID, "%s: PNG closed after %d of its %d rows", p->a.path,
                    p->next, p->rows);
    if (commit && !s) {
        unsigned char a[4];
        put32(a, (uint32_t)p->adler);
        p->ok = p->ok && idat_put(p, a, 4) && put_chunk(p->a.f, "IDAT", p->idat, p->used) &&
                put_chunk(p->a.f, "IEND", NULL, 0);
        if (!p->ok)
            s = sp_fail(ctx, SP_ERR_IO, "%s: PNG write failed: %s", p->a.path, strerror(errno));
    }
    if (commit && !s)
        s = sp_atomic_close(ctx, &p->a, 1);
    else
        sp_atomic_close(ctx, &p->a, 0);
    free(p->idat);
    p->idat = NULL;
    return s;
}

sp_status sp_png_write_levels(sp_context *ctx, const char *path, const unsigned char *levels,
                              int rows, int cols, int bits, const char *const *keys,
                              const char *const *values, int ntext, int threads)
{
    if (!levels)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: no PNG levels", path);
    sp_png_stream p;
    sp_status s = sp_png_stream_open(ctx, &p, path, rows, cols, bits, keys, values, ntext,
                                     threads);
    if (s)
        return s;
    s = sp_png_stream_rows(ctx, &p, levels, rows);
    sp_status c = sp_png_stream_close(ctx, &p, !s);
    return s ? s : c;
}
