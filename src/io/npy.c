/*
 * npy.c -- NumPy .npy arrays (format 1.0 written; 1.0, 2.0, 3.0 read).
 *
 * Layout (numpy.lib.format): the magic "\x93NUMPY", a major and a minor
 * version byte, the header length (uint16 little-endian for 1.0, uint32 for
 * 2.0/3.0), then an ASCII Python dict literal
 *     {'descr': '<f4', 'fortran_order': False, 'shape': (rows, cols), }
 * padded with spaces and ended by '\n' so that the data starts at a
 * multiple of 64 bytes, then rows*cols little-endian values in C order
 * ('<c8', complex64, written for object fields: each value is two float32,
 * real then imaginary part).
 * Reading is strict: dtype '<f4' or '<f8', fortran_order False, a 2-D
 * shape, and a file size that matches the header exactly.
 */
#include "io/io_internal.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static int host_is_little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

static void swap_bytes(unsigned char *p, size_t width, size_t n)
{
    for (size_t k = 0; k < n; k++, p += width)
        for (size_t i = 0; i < width / 2; i++) {
            unsigned char t = p[i];
            p[i] = p[width - 1 - i];
            p[width - 1 - i] = t;
        }
}

int sp_npy_put_values(FILE *f, const float *data, size_t total)
{
    const size_t chunk = 4096;
    float buf[4096];
    int swap = !host_is_little_endian();
    for (size_t at = 0; at < total; at += chunk) {
        size_t n = total - at < chunk ? total - at : chunk;
        memcpy(buf, data + at, n * sizeof *buf);
        if (swap)
            swap_bytes((unsigned char *)buf, 4, n);
        if (fwrite(buf, sizeof *buf, n, f) != n)
            return 0;
    }
    return 1;
}

int sp_npy_put_header(FILE *f, const char *descr, int rows, int cols)
{
    char dict[160];
    int n = snprintf(dict, sizeof dict,
                     "{'descr': '%s', 'fortran_order': False, 'shape': (%d, %d), }", descr,
                     rows, cols);
    /* 10 bytes of preamble + dict + padding + '\n' = a multiple of 64. */
    int total = 10 + n + 1;
    int pad = (64 - total % 64) % 64;
    int hlen = n + pad + 1;
    unsigned char pre[10] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0,
                             (unsigned char)(hlen & 0xff), (unsigned char)(hlen >> 8)};
    int ok = fwrite(pre, 1, 10, f) == 10 && fwrite(dict, 1, (size_t)n, f) == (size_t)n;
    for (int i = 0; ok && i < pad; i++)
        ok = fputc(' ', f) != EOF;
    return ok && fputc('\n', f) != EOF;
}

/* A rows x cols array of `descr` ('<f4': one float per element, '<c8':
 * two, real then imaginary) from `per` floats per element. */
static sp_status write_npy(sp_context *ctx, const char *path, const char *descr, int per,
                           const float *data, int rows, int cols)
{
    if (rows < 1 || cols < 1 || !data)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: npy needs rows, cols >= 1 (got %d x %d)",
                       path, rows, cols);
    sp_atomic_file a;
    sp_status s = sp_atomic_open(ctx, &a, path);
    if (s)
        return s;
    int ok = sp_npy_put_header(a.f, descr, rows, cols) &&
             sp_npy_put_values(a.f, data, (size_t)rows * (size_t)per * (size_t)cols);
    if (!ok) {
        sp_atomic_close(ctx, &a, 0);
        return sp_fail(ctx, SP_ERR_IO, "%s: write failed: %s", path, strerror(errno));
    }
    return sp_atomic_close(ctx, &a, 1);
}

sp_status sp_npy_write_f32(sp_context *ctx, const char *path, const float *data,
                           int rows, int cols)
{
    return write_npy(ctx, path, "<f4", 1, data, rows, cols);
}

sp_status sp_npy_write_c64(sp_context *ctx, const char *path, const float *data,
                           int rows, int cols)
{
    return write_npy(ctx, path, "<c8", 2, data, rows, cols);
}

/* ---- header parsing: a tiny reader for the dict literal ---------------- */

typedef struct {
    const char *p, *end;
} cursor;

static void skip_ws(cursor *c)
{
    while (c->p < c->end && isspace((unsigned char)*c->p))
        c->p++;
}

static int accept(cursor *c, char ch)
{
    skip_ws(c);
    if (c->p < c->end && *c->p == ch) {
        c->p++;
        return 1;
    }
    return 0;
}

/* A quoted string ('...' or "...") into out (size n); 1 on success. */
static int read_string(cursor *c, char *out, size_t n)
{
    skip_ws(c);
    if (c->p >= c->end || (*c->p != '\'' && *c->p != '"'))
        return 0;
    char q = *c->p++;
    size_t k = 0;
    while (c->p < c->end && *c->p != q) {
        if (k + 1 >= n)
            return 0;
        out[k++] = *c->p++;
    }
    if (c->p >= c->end)
        return 0;
    c->p++;
    out[k] = '\0';
    return 1;
}

static int read_word(cursor *c, const char *w)
{
    skip_ws(c);
    size_t n = strlen(w);
    if ((size_t)(c->end - c->p) >= n && !memcmp(c->p, w, n)) {
        c->p += n;
        return 1;
    }
    return 0;
}

/* A shape tuple "(a, b)" or "(a, b,)"; returns the number of dims (<= 4). */
static int read_shape(cursor *c, long long dims[4])
{
    if (!accept(c, '('))
        return -1;
    int nd = 0;
    for (;;) {
        if (accept(c, ')'))
            return nd;
        skip_ws(c);
        if (c->p >= c->end || !isdigit((unsigned char)*c->p) || nd >= 4)
            return -1;
        long long v = 0;
        while (c->p < c->end && isdigit((unsigned char)*c->p)) {
            if (v > (LLONG_MAX - 9) / 10)
                return -1;
            v = 10 * v + (*c->p++ - '0');
        }
        dims[nd++] = v;
        if (!accept(c, ',') && !(skip_ws(c), c->p < c->end && *c->p == ')'))
            return -1;
    }
}

typedef struct {
    char descr[16];
    int fortran, have_descr, have_fortran, ndim;
    long long dims[4];
} npy_header;

static sp_status parse_dict(sp_context *ctx, const char *path, const char *text,
                            size_t len, npy_header *h)
{
    cursor c = {text, text + len};
    memset(h, 0, sizeof *h);
    h->ndim = -1;
    if (!accept(&c, '{'))
        return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: expected '{'", path);
    while (!accept(&c, '}')) {
        char key[32];
        if (!read_string(&c, key, sizeof key) || !accept(&c, ':'))
            return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: expected 'key':", path);
        if (!strcmp(key, "descr")) {
            if (!read_string(&c, h->descr, sizeof h->descr))
                return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: bad descr", path);
            h->have_descr = 1;
        } else if (!strcmp(key, "fortran_order")) {
            if (read_word(&c, "False"))
                h->fortran = 0;
            else if (read_word(&c, "True"))
                h->fortran = 1;
            else
                return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: bad fortran_order", path);
            h->have_fortran = 1;
        } else if (!strcmp(key, "shape")) {
            h->ndim = read_shape(&c, h->dims);
            if (h->ndim < 0)
                return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: bad shape", path);
        } else {
            return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: unknown key '%s'", path, key);
        }
        if (!accept(&c, ',')) {
            if (!accept(&c, '}'))
                return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: expected ',' or '}'", path);
            break;
        }
    }
    skip_ws(&c);
    if (c.p != c.end)
        return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: trailing bytes after '}'", path);
    if (!h->have_descr || !h->have_fortran || h->ndim < 0)
        return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header: missing descr, fortran_order or shape",
                       path);
    if (strcmp(h->descr, "<f4") && strcmp(h->descr, "<f8"))
        return sp_fail(ctx, SP_ERR_UNSUPPORTED,
                       "%s: npy dtype '%s' not supported (need '<f4' or '<f8')", path, h->descr);
    if (h->fortran)
        return sp_fail(ctx, SP_ERR_UNSUPPORTED, "%s: npy fortran_order True not supported", path);
    if (h->ndim != 2)
        return sp_fail(ctx, SP_ERR_UNSUPPORTED, "%s: npy array has %d dimensions, need 2",
                       path, h->ndim);
    if (h->dims[0] < 1 || h->dims[1] < 1 || h->dims[0] > INT_MAX || h->dims[1] > INT_MAX ||
        h->dims[0] * h->dims[1] > (long long)(SIZE_MAX / 16))
        return sp_fail(ctx, SP_ERR_RANGE, "%s: npy shape (%lld, %lld) out of range", path,
                       h->dims[0], h->dims[1]);
    return SP_OK;
}

static sp_status read_preamble(sp_context *ctx, FILE *f, const char *path, char **dict,
                               size_t *dlen, long *data_at)
{
    unsigned char pre[12];
    size_t got = fread(pre, 1, 8, f);
    if (got == 0 && !ferror(f))
        return sp_fail(ctx, SP_ERR_PARSE, "%s: the file is empty (0 bytes): not a .npy file",
                       path);
    if (got != 8 || memcmp(pre, "\x93NUMPY", 6))
        return sp_fail(ctx, SP_ERR_PARSE, "%s: not a .npy file (bad magic)", path);
    size_t hlen;
    long at;
    if (pre[6] == 1) {
        if (fread(pre + 8, 1, 2, f) != 2)
            return sp_fail(ctx, SP_ERR_PARSE, "%s: truncated npy header", path);
        hlen = (size_t)pre[8] | (size_t)pre[9] << 8;
        at = 10;
    } else if (pre[6] == 2 || pre[6] == 3) {
        if (fread(pre + 8, 1, 4, f) != 4)
            return sp_fail(ctx, SP_ERR_PARSE, "%s: truncated npy header", path);
        hlen = (size_t)pre[8] | (size_t)pre[9] << 8 | (size_t)pre[10] << 16 |
               (size_t)pre[11] << 24;
        at = 12;
    } else {
        return sp_fail(ctx, SP_ERR_UNSUPPORTED, "%s: npy version %d.%d not supported", path,
                       pre[6], pre[7]);
    }
    if (hlen > (1u << 20))
        return sp_fail(ctx, SP_ERR_PARSE, "%s: npy header length %zu too large", path, hlen);
    char *text = malloc(hlen + 1);
    if (!text)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    if (fread(text, 1, hlen, f) != hlen) {
        free(text);
        return sp_fail(ctx, SP_ERR_PARSE, "%s: truncated npy header", path);
    }
    text[hlen] = '\0';
    if (memchr(text, '\0', hlen)) {
        free(text);
        return sp_fail(ctx, SP_ERR_PARSE, "%s: NUL byte in npy header", path);
    }
    *dict = text;
    *dlen = hlen;
    *data_at = at + (long)hlen;
    return SP_OK;
}

static sp_status read_values(sp_context *ctx, FILE *f, const char *path, int is_f8,
                             size_t count, float *out)
{
    size_t width = is_f8 ? 8 : 4;
    unsigned char buf[8 * 1024];
    size_t per = sizeof buf / width;
    int swap = !host_is_little_endian();
    for (size_t at = 0; at < count; at += per) {
        size_t n = count - at < per ? count - at : per;
        if (fread(buf, width, n, f) != n)
            return sp_fail(ctx, SP_ERR_PARSE, "%s: truncated npy data", path);
        if (swap)
            swap_bytes(buf, width, n);
        for (size_t i = 0; i < n; i++) {
            if (is_f8) {
                double v;
                memcpy(&v, buf + 8 * i, 8);
                out[at + i] = (float)v;
            } else {
                memcpy(&out[at + i], buf + 4 * i, 4);
            }
        }
    }
    return SP_OK;
}

sp_status sp_npy_read_f32(sp_context *ctx, const char *path, float **data, int *rows,
                          int *cols)
{
    *data = NULL;
    FILE *f = fopen(path, "rb");
    if (!f)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    char *dict = NULL;
    size_t dlen = 0;
    long data_at = 0;
    npy_header h;
    float *out = NULL;
    sp_status s = read_preamble(ctx, f, path, &dict, &dlen, &data_at);
    if (!s)
        s = parse_dict(ctx, path, dict, dlen, &h);
    if (!s) {
        size_t count = (size_t)h.dims[0] * (size_t)h.dims[1];
        size_t width = h.descr[2] == '8' ? 8 : 4;
        long size = -1;
        if (fseek(f, 0, SEEK_END) == 0)
            size = ftell(f);
        if (size < 0 || (unsigned long long)size != (unsigned long long)data_at + count * width)
            s = sp_fail(ctx, SP_ERR_PARSE,
                        "%s: npy file size %ld does not match shape (%lld, %lld) of %s", path,
                        size, h.dims[0], h.dims[1], h.descr);
        else if (fseek(f, data_at, SEEK_SET) != 0)
            s = sp_fail(ctx, SP_ERR_IO, "%s: seek failed", path);
        else if (!(out = malloc(count * sizeof *out)))
            s = sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory for %zu values", path, count);
        else
            s = read_values(ctx, f, path, width == 8, count, out);
    }
    free(dict);
    fclose(f);
    if (s) {
        free(out);
        return s;
    }
    *data = out;
    *rows = (int)h.dims[0];
    *cols = (int)h.dims[1];
    return SP_OK;
}
