/*
 * encode_stream.c -- the fringe files of a frame written band by band
 * (sp_encode_stream_*, include/scanplane/stream.h; `render --stream`,
 * docs/mpi.md "Streaming"), so that encoding holds a band of rows, never
 * the frame.  The files are those of sp_encode_write (encode.c) byte for
 * byte, for every encoder, bit depth and clip percentile.
 *
 * What it computes: the .npy needs only its header before its rows; the
 * byte mapping of .raw and .png needs the frame's [lo, hi] first: the
 * minimum and maximum, or with clip percentile p the p-th and (100-p)-th
 * percentiles.  So:
 *   pass 1 (sp_encode_stream_put, as the bands are computed): each band's
 *     minimum, maximum and first non-finite sample, folded into the frame's
 *     (the same comparisons as sp_encode_range); with p > 0 also the
 *     histogram of the top 16 bits of the samples' order-preserving keys;
 *     and the band's rows go to the spill, an unnamed temporary file beside
 *     the first output, written with pwrite (the page cache holds them, not
 *     the process);
 *   with p > 0, pass 2 over the spill: the top-16 histogram has located the
 *     bucket of each order statistic the percentiles need (ranks k, k + 1
 *     for each of the two), and a histogram of the low 16 bits inside those
 *     buckets gives the statistics exactly: sp_encode_range's radix
 *     selection, whose histograms are sums over samples and so the same
 *     summed band by band; then its interpolation, the same expression;
 *   last pass over the spill, band by band (pread into one band buffer):
 *     the .npy rows, the levels (sp_enc_levels, one computation for .raw and
 *     8-bit .png alike) to the .raw, and to the .png through the row-wise
 *     writer of png_par.c, whose bytes do not depend on how the rows are
 *     lotted as long as each lot is whole deflate bands (the band read is
 *     rounded up to them).
 * Why exact: every value the files hold comes from the same float rows by
 * the same functions as in sp_encode_write; only the order in which
 * associative integer sums (histograms) and min/max are taken changes.
 * tests/stream/test_stream_encode.c holds the files equal byte for byte.
 * All or nothing: the files and sidecars are one commit group, written
 * only after every row has arrived; a failure drops them all.
 */
#define _DEFAULT_SOURCE /* pread, pwrite, mkstemp */
#include "io/io_internal.h"
#include "scanplane/stream.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct sp_encode_stream {
    sp_context *ctx;
    sp_display d;
    sp_encode_opts o;
    int n;              /* outputs                                        */
    char **paths;
    int fd;             /* the spill: d.scanplanes rows of d.samples floats */
    int next;           /* rows received                                  */
    float mn, mx;       /* of the rows received                           */
    size_t *top;        /* p > 0: histogram of the keys' top 16 bits      */
    size_t *scratch;    /* a histogram's room                             */
};

static size_t row_floats(const sp_encode_stream *es)
{
    return (size_t)es->d.samples;
}

void sp_encode_stream_free(sp_encode_stream *es)
{
    if (!es)
        return;
    if (es->fd >= 0)
        close(es->fd);
    for (int i = 0; i < es->n; i++)
        free(es->paths[i]);
    free(es->paths);
    free(es->top);
    free(es->scratch);
    free(es);
}

/* An unnamed temporary file beside `path` (its stem + ".spill.XXXXXX",
 * removed from the folder at once). */
static sp_status spill_open(sp_context *ctx, const char *path, int *fd)
{
    char tmp[4200];
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    int stem = dot && (!slash || dot > slash) ? (int)(dot - path) : (int)strlen(path);
    snprintf(tmp, sizeof tmp, "%.*s.spill.XXXXXX", stem, path);
    *fd = mkstemp(tmp);
    if (*fd < 0)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot create a temporary file: %s", tmp,
                       strerror(errno));
    unlink(tmp);
    return SP_OK;
}

sp_status sp_encode_stream_open(sp_context *ctx, const sp_display *d, const sp_encode_opts *o,
                                const char *const *paths, int n, sp_encode_stream **out)
{
    *out = NULL;
    sp_encode_opts def;
    sp_encode_opts_default(&def);
    if (!o)
        o = &def;
    sp_status s = sp_encode_check(ctx, d, o, paths, n);
    if (s)
        return s;
    sp_encode_stream *es = calloc(1, sizeof *es);
    if (!es)
        return sp_fail(ctx, SP_ERR_NOMEM, "encode: out of memory");
    es->fd = -1;
    es->ctx = ctx;
    es->d = *d;
    es->o = *o;
    es->paths = calloc((size_t)n, sizeof *es->paths);
    int nomem = !es->paths;
    for (int i = 0; !nomem && i < n; i++, es->n++)
        nomem = !(es->paths[i] = strdup(paths[i]));
    if (!nomem && o->clip_percentile > 0) {
        es->top = calloc(SP_ENC_RADIX, sizeof *es->top);
        es->scratch = malloc(SP_ENC_RADIX * sizeof *es->scratch);
        nomem = !es->top || !es->scratch;
    }
    s = nomem ? sp_fail(ctx, SP_ERR_NOMEM, "encode: out of memory") : SP_OK;
    if (!s)
        s = spill_open(ctx, paths[0], &es->fd);
    if (s) {
        sp_encode_stream_free(es);
        return s;
    }
    *out = es;
    return SP_OK;
}

static sp_status add_histogram(sp_encode_stream *es, const float *v, size_t count, int shift,
                               uint32_t top, size_t *into)
{
    if (sp_enc_histogram(v, count, shift, top, es->scratch, sp_context_threads(es->ctx)))
        return sp_fail(es->ctx, SP_ERR_NOMEM, "encode: out of memory for percentiles");
    for (int b = 0; b < SP_ENC_RADIX; b++)
        into[b] += es->scratch[b];
    return SP_OK;
}

static sp_status spill_io(sp_encode_stream *es, int write, int j0, int nrows, float *rows)
{
    size_t bytes = (size_t)nrows * row_floats(es) * sizeof *rows;
    off_t at = (off_t)((size_t)j0 * row_floats(es) * sizeof *rows);
    char *p = (char *)rows;
    while (bytes > 0) {
        ssize_t k = write ? pwrite(es->fd, p, bytes, at) : pread(es->fd, p, bytes, at);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return sp_fail(es->ctx, SP_ERR_IO, "%s: the frame's temporary file: %s failed: %s",
                           es->paths[0], write ? "write" : "read",
                           k < 0 ? strerror(errno) : "end of file");
        p += k;
        at += k;
        bytes -= (size_t)k;
    }
    return SP_OK;
}

sp_status sp_encode_stream_put(sp_encode_stream *es, int j0, int nrows, const float *rows)
{
    if (j0 != es->next || nrows < 1 || j0 + nrows > es->d.scanplanes || !rows)
        return sp_fail(es->ctx, SP_ERR_INVALID,
                       "encode: rows %d..%d given, but row %d of %d is the next expected", j0,
                       j0 + nrows - 1, es->next, es->d.scanplanes);
    size_t count = (size_t)nrows * row_floats(es);
    float mn, mx;
    size_t bad = sp_enc_scan_range(rows, count, sp_context_threads(es->ctx), &mn, &mx);
    if (bad < count)
        return sp_fail(es->ctx, SP_ERR_RANGE, "encode: sample %zu of the frame is not finite",
                       (size_t)j0 * row_floats(es) + bad);
    if (j0 == 0) {
        es->mn = mn;
        es->mx = mx;
    } else {
        es->mn = mn < es->mn ? mn : es->mn;
        es->mx = mx > es->mx ? mx : es->mx;
    }
    sp_status s = es->top ? add_histogram(es, rows, count, 16, 0, es->top) : SP_OK;
    if (!s)
        s = spill_io(es, 1, j0, nrows, (float *)rows);
    if (!s)
        es->next += nrows;
    return s;
}

/* The rows of one read of the spill: about a fringe band, rounded up to
 * whole deflate bands of the PNG writer (`per` rows). */
static int read_rows(const sp_encode_stream *es, int per)
{
    int band = sp_stream_band_lines(&es->d);
    band = (band + per - 1) / per * per;
    return band < es->d.scanplanes ? band : es->d.scanplanes;
}

/* ---- the clip percentiles: pass 2 ---------------------------------- */

/* The order statistics the percentile q needs: ranks k (and k + 1 when
 * *frac > 0), numpy's "linear" rule as in encode.c's percentile(). */
static int percentile_ranks(size_t n, double q, size_t rank[2], double *frac)
{
    double pos = q / 100.0 * (double)(n - 1);
    size_t k = (size_t)floor(pos);
    if (k >= n - 1)
        k = n - 1;
    *frac = pos - (double)k;
    rank[0] = k;
    rank[1] = k + 1;
    return *frac <= 0 || k + 1 >= n ? 1 : 2;
}

static sp_status clip_range(sp_encode_stream *es, float *buf, double *lo, double *hi)
{
    size_t n = (size_t)es->d.scanplanes * row_floats(es), rank[4], in[4];
    double frac[2];
    int used[2];
    used[0] = percentile_ranks(n, es->o.clip_percentile, rank, &frac[0]);
    used[1] = percentile_ranks(n, 100.0 - es->o.clip_percentile, rank + 2, &frac[1]);
    uint32_t top[4];
    for (int r = 0; r < 4; r++) {
        in[r] = rank[r] < n ? rank[r] : n - 1; /* unused ranks stay in range */
        top[r] = sp_enc_find_bucket(es->top, &in[r]);
    }
    size_t *low = calloc(4 * (size_t)SP_ENC_RADIX, sizeof *low);
    if (!low)
        return sp_fail(es->ctx, SP_ERR_NOMEM, "encode: out of memory for percentiles");
    int rows = read_rows(es, 1);
    sp_status s = SP_OK;
    for (int j0 = 0; !s && j0 < es->d.scanplanes; j0 += rows) {
        int k = es->d.scanplanes - j0 < rows ? es->d.scanplanes - j0 : rows;
        s = spill_io(es, 0, j0, k, buf);
        for (int r = 0; r < 4 && !s; r++) {
            int again = 0; /* a bucket already counted for an earlier rank */
            for (int q = 0; q < r; q++)
                again |= top[q] == top[r];
            if (!again)
                s = add_histogram(es, buf, (size_t)k * row_floats(es), 0, top[r],
                                  low + (size_t)r * SP_ENC_RADIX);
        }
    }
    double v[4];
    for (int r = 0; r < 4 && !s; r++) {
        int first = r; /* the rank whose histogram holds this bucket */
        for (int q = r - 1; q >= 0; q--)
            first = top[q] == top[r] ? q : first;
        uint32_t b = sp_enc_find_bucket(low + (size_t)first * SP_ENC_RADIX, &in[r]);
        v[r] = sp_enc_key_value(top[r] << 16 | b);
    }
    free(low);
    if (s)
        return s;
    *lo = used[0] == 1 ? v[0] : v[0] + frac[0] * (v[1] - v[0]);
    *hi = used[1] == 1 ? v[2] : v[2] + frac[1] * (v[3] - v[2]);
    return SP_OK;
}

/* ---- the files: last pass ------------------------------------------- */

typedef struct writers {
    sp_atomic_file *file; /* .npy and .raw                      */
    sp_png_stream *png;   /* .png                               */
    sp_enc_text text;
    int opened;           /* outputs 0 .. opened-1 are open     */
} writers;

static sp_status open_writer(sp_encode_stream *es, writers *w, int i)
{
    sp_context *ctx = es->ctx;
    const char *path = es->paths[i];
    int threads = sp_context_threads(ctx);
    if (sp_enc_kind_of(path) == SP_ENC_PNG)
        return sp_png_stream_open(ctx, &w->png[i], path, es->d.scanplanes, es->d.samples,
                                  es->o.png_bits, w->text.keys, w->text.values, w->text.n,
                                  threads);
    sp_status s = sp_atomic_open(ctx, &w->file[i], path);
    if (!s && sp_enc_kind_of(path) == SP_ENC_NPY &&
        !sp_npy_put_header(w->file[i].f, "<f4", es->d.scanplanes, es->d.samples)) {
        sp_atomic_close(ctx, &w->file[i], 0);
        s = sp_fail(ctx, SP_ERR_IO, "%s: write failed: %s", path, strerror(errno));
    }
    return s;
}

/* Close output i: named when commit, else dropped. */
static sp_status close_writer(sp_encode_stream *es, writers *w, int i, int commit)
{
    if (sp_enc_kind_of(es->paths[i]) == SP_ENC_PNG)
        return sp_png_stream_close(es->ctx, &w->png[i], commit);
    return sp_atomic_close(es->ctx, &w->file[i], commit);
}

/* Rows j0 .. j0 + k - 1 (in buf) to every output; levels8/16 room for
 * their levels, made once per bit depth. */
static sp_status write_rows(sp_encode_stream *es, writers *w, const float *buf, int k,
                            double lo, double hi, unsigned char *levels8,
                            unsigned char *levels16)
{
    size_t count = (size_t)k * row_floats(es);
    int threads = sp_context_threads(es->ctx), have8 = 0, have16 = 0;
    sp_status s = SP_OK;
    for (int i = 0; i < es->n && !s; i++) {
        sp_enc_kind kind = sp_enc_kind_of(es->paths[i]);
        int bits = kind == SP_ENC_PNG ? es->o.png_bits : 8;
        if (kind == SP_ENC_NPY) {
            if (!sp_npy_put_values(w->file[i].f, buf, count))
                s = sp_fail(es->ctx, SP_ERR_IO, "%s: write failed: %s", es->paths[i],
                            strerror(errno));
            continue;
        }
        unsigned char *lv = bits == 16 ? levels16 : levels8;
        int *have = bits == 16 ? &have16 : &have8;
        if (!*have)
            sp_enc_levels(buf, count, lo, hi, bits, threads, lv);
        *have = 1;
        if (kind == SP_ENC_PNG)
            s = sp_png_stream_rows(es->ctx, &w->png[i], lv, k);
        else if (fwrite(lv, 1, count, w->file[i].f) != count)
            s = sp_fail(es->ctx, SP_ERR_IO, "%s: write failed: %s", es->paths[i],
                        strerror(errno));
    }
    return s;
}

static sp_status write_files(sp_encode_stream *es, float *buf, int rows, double lo, double hi)
{
    sp_context *ctx = es->ctx;
    writers w;
    memset(&w, 0, sizeof w);
    size_t count = (size_t)rows * row_floats(es);
    w.file = calloc((size_t)es->n, sizeof *w.file);
    w.png = calloc((size_t)es->n, sizeof *w.png);
    unsigned char *levels8 = malloc(count), *levels16 = malloc(2 * count);
    sp_status s = SP_OK;
    if (!w.file || !w.png || !levels8 || !levels16)
        s = sp_fail(ctx, SP_ERR_NOMEM, "encode: out of memory");
    if (!s)
        sp_enc_png_text(&es->d, lo, hi, es->o.png_bits, &w.text);
    for (; !s && w.opened < es->n; w.opened++)
        s = open_writer(es, &w, w.opened);
    for (int j0 = 0; !s && j0 < es->d.scanplanes; j0 += rows) {
        int k = es->d.scanplanes - j0 < rows ? es->d.scanplanes - j0 : rows;
        sp_progress(ctx, "encode", (double)j0 / es->d.scanplanes);
        s = spill_io(es, 0, j0, k, buf);
        if (!s)
            s = write_rows(es, &w, buf, k, lo, hi, levels8, levels16);
    }
    for (int i = 0; i < w.opened; i++) {
        sp_status c = close_writer(es, &w, i, !s);
        s = s ? s : c;
    }
    free(levels8);
    free(levels16);
    free(w.file);
    free(w.png);
    return s;
}

sp_status sp_encode_stream_finish(sp_encode_stream *es)
{
    sp_context *ctx = es->ctx;
    if (es->next != es->d.scanplanes)
        return sp_fail(ctx, SP_ERR_INVALID, "encode: %d of the frame's %d rows given",
                       es->next, es->d.scanplanes);
    int per = 1;
    for (int i = 0; i < es->n; i++)
        if (sp_enc_kind_of(es->paths[i]) == SP_ENC_PNG)
            per = sp_png_band_rows(es->d.samples, es->o.png_bits);
    int rows = read_rows(es, per);
    float *buf = malloc((size_t)rows * row_floats(es) * sizeof *buf);
    if (!buf)
        return sp_fail(ctx, SP_ERR_NOMEM, "encode: out of memory for %d rows", rows);
    double lo = es->mn, hi = es->mx;
    sp_status s = es->top ? clip_range(es, buf, &lo, &hi) : SP_OK;
    /* the data files and their sidecars: all of them, or none */
    if (!s && !(s = sp_commit_begin(ctx))) {
        s = write_files(es, buf, rows, lo, hi);
        if (!s)
            s = sp_enc_sidecars(ctx, &es->d, (const char *const *)es->paths, es->n,
                                es->o.png_bits, lo, hi);
        sp_status c = sp_commit_end(ctx, s == SP_OK);
        s = s ? s : c;
    }
    free(buf);
    if (!s)
        sp_progress(ctx, "encode", 1.0);
    return s;
}
