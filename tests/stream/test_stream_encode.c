/*
 * test_stream_encode.c -- the band-by-band encoder (sp_encode_stream_*,
 * encode_stream.c: range gathered as the bands arrive, rows spilled, files
 * written from the spill band by band) writes the files of the whole-frame
 * encoder sp_encode_write byte for byte: .npy, .raw, .png at 8 and 16 bits
 * and every sidecar, with no clip and with clip percentiles (which need an
 * exact order statistic over the whole frame: small, large, near 50, on
 * frames with many ties and negative zeros), bands of 1 and 5 rows and
 * the whole frame at once, on 1 or 2 threads; on frames whose PNG deflate
 * bands hold one row and several rows.  Also: rows out of order, a finish
 * before the last row, a non-finite sample (the whole-frame message, the
 * same sample) are refused and leave no file; and the spill never stays
 * in the folder.
 */
#include "harness.h"
#include "scanplane.h"
#include "scanplane/stream.h"

#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static sp_context ctx;

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc(len > 0 ? (size_t)len : 1);
    *n = buf ? fread(buf, 1, (size_t)len, f) : 0;
    fclose(f);
    return buf;
}

static int same_file(const char *a, const char *b)
{
    size_t na = 0, nb = 0;
    char *x = slurp(a, &na), *y = slurp(b, &nb);
    int ok = x && y && na == nb && !memcmp(x, y, na);
    if (!ok)
        fprintf(stderr, "%s (%zu bytes) differs from %s (%zu bytes)\n", b, nb, a, na);
    free(x);
    free(y);
    return ok;
}

/* The number of entries of dir other than . and .. */
static int entries(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    if (d)
        closedir(d);
    return n;
}

static void clear_dir(const char *dir)
{
    DIR *d = opendir(dir);
    char p[4200];
    for (struct dirent *e; d && (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            remove(p);
        }
    if (d)
        closedir(d);
    mkdir(dir, 0755);
}

/* A fringe-like frame: a bipolar chirp per row, quantised to a coarse grid
 * on some rows (ties), exact zeros of both signs on others. */
static float *make_frame(const sp_display *d, int kind)
{
    size_t n = (size_t)d->scanplanes * (size_t)d->samples;
    float *f = malloc(n * sizeof *f);
    uint32_t r = 12345u;
    for (int j = 0; j < d->scanplanes; j++)
        for (int i = 0; i < d->samples; i++) {
            r = r * 1664525u + 1013904223u;
            double x = (double)i / d->samples;
            double v = 1.3 * cos(40.0 * x * x * (j + 1)) + 0.2 * ((r >> 8) / 16777216.0 - 0.5);
            if (kind == 1 && j % 3 == 0)
                v = floor(v * 4.0) / 4.0; /* many equal values */
            if (kind == 1 && j % 5 == 1 && i % 7 < 3)
                v = i % 2 ? 0.0 : -0.0;
            if (kind == 2)
                v = 0.75; /* flat: lo == hi */
            f[(size_t)j * d->samples + i] = (float)v;
        }
    return f;
}

static void paths_for(const char *dir, const char *stem, char buf[3][256], const char *pp[3])
{
    static const char *ext[3] = {"npy", "png", "raw"};
    for (int i = 0; i < 3; i++) {
        snprintf(buf[i], 256, "%s/%s.%s", dir, stem, ext[i]);
        pp[i] = buf[i];
    }
}

/* The frame through the stream in bands of `band` rows. */
static sp_status stream_frame(const sp_display *d, const float *fr, const sp_encode_opts *o,
                              const char *const *pp, int n, int band)
{
    sp_encode_stream *es = NULL;
    sp_status s = sp_encode_stream_open(&ctx, d, o, pp, n, &es);
    for (int j0 = 0; !s && j0 < d->scanplanes; j0 += band) {
        int k = d->scanplanes - j0 < band ? d->scanplanes - j0 : band;
        s = sp_encode_stream_put(es, j0, k, fr + (size_t)j0 * d->samples);
    }
    if (!s)
        s = sp_encode_stream_finish(es);
    sp_encode_stream_free(es);
    return s;
}

static void check_case(const sp_display *d, int kind, double clip, int bits)
{
    /* (rows per band, threads) */
    static const int runs[3][2] = {{1, 1}, {5, 1}, {1 << 20, 2}};
    float *fr = make_frame(d, kind);
    sp_encode_opts o;
    sp_encode_opts_default(&o);
    o.clip_percentile = clip;
    o.png_bits = bits;
    char wb[3][256], sb[3][256];
    const char *wp[3], *sp[3];
    clear_dir("stream_enc_whole");
    clear_dir("stream_enc_band");
    paths_for("stream_enc_whole", "f", wb, wp);
    paths_for("stream_enc_band", "f", sb, sp);
    ctx.threads = 2;
    CHECK_MSG(sp_encode_write(&ctx, d, fr, &o, wp, 3) == SP_OK, "%s", ctx.error);
    for (int r = 0; r < 3; r++) {
        int band = runs[r][0], th = runs[r][1];
        ctx.threads = th;
        sp_status s = stream_frame(d, fr, &o, sp, 3, band);
        CHECK_MSG(s == SP_OK, "%s", ctx.error);
        int same = 1;
        for (int i = 0; i < 3; i++)
            same &= same_file(wp[i], sp[i]);
        same &= same_file("stream_enc_whole/f.json", "stream_enc_band/f.json");
        CHECK_MSG(same, "%d x %d, frame kind %d, clip %g, %d-bit PNG, bands of %d, %d threads",
                  d->scanplanes, d->samples, kind, clip, bits, band, th);
        /* the files and the sidecar, no spill */
        CHECK(entries("stream_enc_band") == 4);
    }
    free(fr);
}

static sp_display display(int lines, int samples)
{
    sp_display d;
    sp_display_default(&d);
    d.scanplanes = lines;
    d.samples = samples;
    return d;
}

TEST(same_bytes_min_max)
{
    /* 4096 samples: 63 rows per 8-bit deflate band, 31 per 16-bit */
    sp_display d = display(70, 4096);
    check_case(&d, 0, 0, 8);
    check_case(&d, 1, 0, 16);
    check_case(&d, 2, 0, 8);
}

TEST(same_bytes_clip)
{
    sp_display d = display(70, 4096);
    check_case(&d, 0, 0.5, 8);
    check_case(&d, 1, 2.5, 16);
    check_case(&d, 1, 25, 8);
    check_case(&d, 1, 49.9, 8);
    check_case(&d, 2, 10, 16);
}

TEST(same_bytes_wide_rows)
{
    /* a deflate band of one row: 8 bits from 131072 samples, 16 from 65536 */
    sp_display d = display(9, 140000);
    check_case(&d, 1, 0, 8);
    sp_display e = display(9, 70000);
    check_case(&e, 0, 1, 16);
}

TEST(refusals_leave_nothing)
{
    sp_display d = display(10, 512);
    float *fr = make_frame(&d, 0);
    char sb[3][256];
    const char *sp[3];
    paths_for("stream_enc_band", "f", sb, sp);
    sp_encode_stream *es = NULL;
    ctx.threads = 2;

    /* rows out of order, then a finish before the last row */
    clear_dir("stream_enc_band");
    CHECK(sp_encode_stream_open(&ctx, &d, NULL, sp, 3, &es) == SP_OK);
    CHECK(sp_encode_stream_put(es, 0, 4, fr) == SP_OK);
    CHECK(sp_encode_stream_put(es, 5, 2, fr + 5 * 512) == SP_ERR_INVALID);
    CHECK(sp_encode_stream_put(es, 4, 7, fr + 4 * 512) == SP_ERR_INVALID); /* past the end */
    CHECK(sp_encode_stream_finish(es) == SP_ERR_INVALID);
    sp_encode_stream_free(es);
    CHECK(entries("stream_enc_band") == 0);

    /* a non-finite sample: the whole-frame encoder's message, the same sample */
    fr[7 * 512 + 33] = NAN;
    CHECK(sp_encode_write(&ctx, &d, fr, NULL, sp, 3) == SP_ERR_RANGE);
    char whole_msg[SP_ERROR_MAX];
    snprintf(whole_msg, sizeof whole_msg, "%s", ctx.error);
    CHECK(stream_frame(&d, fr, NULL, sp, 3, 3) == SP_ERR_RANGE);
    CHECK_MSG(!strcmp(whole_msg, ctx.error), "'%s' vs '%s'", whole_msg, ctx.error);
    CHECK(strstr(ctx.error, "sample 3617 ") != NULL);
    CHECK(entries("stream_enc_band") == 0);

    /* bad options and outputs are refused at open */
    const char *bad[1] = {"stream_enc_band/f.tiff"};
    CHECK(sp_encode_stream_open(&ctx, &d, NULL, bad, 1, &es) == SP_ERR_INVALID && !es);
    sp_encode_opts o;
    sp_encode_opts_default(&o);
    o.clip_percentile = 50;
    CHECK(sp_encode_stream_open(&ctx, &d, &o, sp, 3, &es) == SP_ERR_INVALID && !es);
    CHECK(entries("stream_enc_band") == 0);
    free(fr);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(same_bytes_min_max);
    RUN(same_bytes_clip);
    RUN(same_bytes_wide_rows);
    RUN(refusals_leave_nothing);
    return sp_test_summary();
}
