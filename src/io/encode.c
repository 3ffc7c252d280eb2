/*
 * encode.c -- fringe frames to files and back.
 *
 * A frame is d->scanplanes x d->samples floats, frame[j * samples + i] =
 * intensity of sample i (x_i = (i - (N-1)/2) pitch) of scanplane j (row 0 =
 * the top line), un-normalised (bipolar: may be negative).
 *   .npy  float32, shape (scanplanes, samples), C order, the values as is.
 *   .raw  the display's 8-bit stream: line-major, one byte per sample,
 *         byte = floor(255 clamp((I - lo)/(hi - lo), 0, 1) + 0.5).
 *   .png  greyscale, 8 or 16 bit, the same mapping with 255 -> 65535.
 * lo/hi are global per frame (sp_encode_range).  Each call writes the
 * sidecar <stem>.json, loadable by sp_display_load:
 *   {"format": "scanplane-fringe", "version": 1, "display": {...},
 *    "files": {"<basename>": {"encoding": "npy"|"png8"|"png16"|"raw8",
 *                             "lo": L, "hi": H}}}
 * and each PNG carries the same facts in tEXt chunks (scanplane:encoding,
 * scanplane:lo, scanplane:hi, scanplane:display:<key>).
 */
#include "core/yaml.h"
#include "io/io_internal.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

void sp_encode_opts_default(sp_encode_opts *o)
{
    o->clip_percentile = 0.0;
    o->png_bits = 8;
}

/* ---- the byte mapping ------------------------------------------------- */

unsigned sp_encode_level(double v, double lo, double hi, unsigned maxv)
{
    if (!(hi > lo))
        return 0;
    double t = (v - lo) / (hi - lo);
    t = t > 0 ? (t < 1 ? t : 1) : 0;
    return (unsigned)floor(maxv * t + 0.5);
}

double sp_decode_level(unsigned level, double lo, double hi, unsigned maxv)
{
    if (!(hi > lo))
        return lo;
    return lo + (double)level / maxv * (hi - lo);
}

/*
 * Order statistics by radix selection on the floats' order-preserving
 * 32-bit keys (exact, so the same values the quickselect of earlier
 * versions returned, and the same whatever the thread count): a histogram
 * of the top 16 bits of every key finds the bucket holding rank k, a
 * second histogram of the low 16 bits inside it the key itself.  Each pass
 * is split over the threads (a histogram each, summed).
 */
uint32_t sp_enc_sort_key(float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return u & 0x80000000u ? ~u : u | 0x80000000u;
}

float sp_enc_key_value(uint32_t k)
{
    uint32_t u = k & 0x80000000u ? k & 0x7fffffffu : ~k;
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}


/* hist[b] += number of keys with (key >> shift) & 0xffff == b, among those
 * whose top 16 bits equal `top` (shift 0) or all (shift 16). */
int sp_enc_histogram(const float *v, size_t n, int shift, uint32_t top, size_t *hist,
                     int threads)
{
    int nomem = 0;
    memset(hist, 0, SP_ENC_RADIX * sizeof *hist);
#pragma omp parallel num_threads(threads)
    {
        size_t *h = calloc(SP_ENC_RADIX, sizeof *h);
        if (!h) {
#pragma omp atomic write
            nomem = 1;
        }
#pragma omp for schedule(static)
        for (size_t i = 0; i < n; i++) {
            uint32_t k = sp_enc_sort_key(v[i]);
            if (h && (shift || k >> 16 == top))
                h[(k >> shift) & 0xffffu]++;
        }
#pragma omp critical
        if (h)
            for (int b = 0; b < SP_ENC_RADIX; b++)
                hist[b] += h[b];
        free(h);
    }
    return nomem ? -1 : 0;
}

/* The bucket holding rank *k (0-based) of hist; *k becomes the rank in it. */
uint32_t sp_enc_find_bucket(const size_t *hist, size_t *k)
{
    uint32_t b = 0;
    while (b < SP_ENC_RADIX - 1 && *k >= hist[b])
        *k -= hist[b++];
    return b;
}

/* The k-th smallest of v[0..n-1] (0-based, k < n). */
static int kth(const float *v, size_t n, size_t k, size_t *hist, int threads, double *out)
{
    if (sp_enc_histogram(v, n, 16, 0, hist, threads))
        return -1;
    uint32_t top = sp_enc_find_bucket(hist, &k);
    if (sp_enc_histogram(v, n, 0, top, hist, threads))
        return -1;
    uint32_t low = sp_enc_find_bucket(hist, &k);
    *out = sp_enc_key_value(top << 16 | low);
    return 0;
}

/* The q-th percentile (0..100) of v, numpy's "linear" rule. */
static int percentile(const float *v, size_t n, double q, size_t *hist, int threads,
                      double *out)
{
    double pos = q / 100.0 * (double)(n - 1);
    size_t k = (size_t)floor(pos);
    if (k >= n - 1)
        k = n - 1;
    double a, b, frac = pos - (double)k;
    if (kth(v, n, k, hist, threads, &a))
        return -1;
    if (frac <= 0 || k + 1 >= n) {
        *out = a;
        return 0;
    }
    if (kth(v, n, k + 1, hist, threads, &b))
        return -1;
    *out = a + frac * (b - a);
    return 0;
}

size_t sp_enc_scan_range(const float *v, size_t count, int threads, float *mnp, float *mxp)
{
    float mn = v[0], mx = v[0];
    size_t bad = count; /* the first non-finite sample, count when none */
#pragma omp parallel for num_threads(threads) schedule(static) reduction(min : mn, bad) \
    reduction(max : mx)
    for (size_t i = 0; i < count; i++) {
        float x = v[i];
        if (!isfinite(x))
            bad = i < bad ? i : bad;
        mn = x < mn ? x : mn;
        mx = x > mx ? x : mx;
    }
    *mnp = mn;
    *mxp = mx;
    return bad;
}

sp_status sp_encode_range(sp_context *ctx, const float *frame, size_t n,
                          double clip_percentile, double *lo, double *hi)
{
    if (!frame || n == 0)
        return sp_fail(ctx, SP_ERR_INVALID, "encode: empty frame");
    if (!(clip_percentile >= 0 && clip_percentile < 50))
        return sp_fail(ctx, SP_ERR_INVALID, "clip percentile must be in [0, 50), got %g",
                       clip_percentile);
    int threads = sp_context_threads(ctx);
    float mn, mx;
    size_t bad = sp_enc_scan_range(frame, n, threads, &mn, &mx);
    if (bad < n)
        return sp_fail(ctx, SP_ERR_RANGE, "encode: sample %zu of the frame is not finite", bad);
    if (clip_percentile == 0) {
        *lo = mn;
        *hi = mx;
        return SP_OK;
    }
    size_t *hist = malloc(SP_ENC_RADIX * sizeof *hist);
    int failed = !hist || percentile(frame, n, clip_percentile, hist, threads, lo) ||
                 percentile(frame, n, 100.0 - clip_percentile, hist, threads, hi);
    free(hist);
    if (failed)
        return sp_fail(ctx, SP_ERR_NOMEM, "encode: out of memory for percentiles");
    return SP_OK;
}

/*
 * The levels of every sample, as sp_encode_level (the same arithmetic, so
 * the same levels), on the context's threads: out[i] for 8 bits, the
 * big-endian pair out[2i], out[2i+1] for 16 (the PNG byte order).
 */
void sp_enc_levels(const float *frame, size_t n, double lo, double hi, int bits, int threads,
                   unsigned char *out)
{
    const double maxv = bits == 16 ? 65535.0 : 255.0, span = hi - lo;
    const int flat = !(hi > lo);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (size_t i = 0; i < n; i++) {
        double t = flat ? 0.0 : (frame[i] - lo) / span;
        t = t > 0 ? (t < 1 ? t : 1) : 0;
        unsigned q = flat ? 0u : (unsigned)(maxv * t + 0.5); /* >= 0: truncation = floor */
        if (bits == 16) {
            out[2 * i] = (unsigned char)(q >> 8);
            out[2 * i + 1] = (unsigned char)(q & 0xff);
        } else {
            out[i] = (unsigned char)q;
        }
    }
}

/* ---- paths ------------------------------------------------------------ */


static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* Pointer to the extension's dot in path, or NULL. */
static const char *ext_dot(const char *path)
{
    const char *b = base_name(path);
    const char *dot = strrchr(b, '.');
    return dot && dot != b ? dot : NULL;
}

sp_enc_kind sp_enc_kind_of(const char *path)
{
    const char *e = ext_dot(path);
    if (!e)
        return SP_ENC_NONE;
    if (!strcasecmp(e, ".npy"))
        return SP_ENC_NPY;
    if (!strcasecmp(e, ".png"))
        return SP_ENC_PNG;
    if (!strcasecmp(e, ".raw"))
        return SP_ENC_RAW;
    return SP_ENC_NONE;
}

static int sidecar_path(const char *path, char *out, size_t n)
{
    const char *e = ext_dot(path);
    size_t stem = e ? (size_t)(e - path) : strlen(path);
    return snprintf(out, n, "%.*s.json", (int)stem, path) < (int)n ? 0 : -1;
}

static const char *enc_name(sp_enc_kind k, int bits)
{
    return k == SP_ENC_NPY ? "npy" : k == SP_ENC_RAW ? "raw8" : bits == 16 ? "png16" : "png8";
}

/* ---- writers ---------------------------------------------------------- */

static sp_status write_raw(sp_context *ctx, const char *path, const float *frame, size_t n,
                           double lo, double hi)
{
    unsigned char *levels = malloc(n);
    if (!levels)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    sp_enc_levels(frame, n, lo, hi, 8, sp_context_threads(ctx), levels);
    sp_atomic_file a;
    sp_status s = sp_atomic_open(ctx, &a, path);
    if (!s && fwrite(levels, 1, n, a.f) != n) {
        sp_atomic_close(ctx, &a, 0);
        s = sp_fail(ctx, SP_ERR_IO, "%s: write failed: %s", path, strerror(errno));
    } else if (!s) {
        s = sp_atomic_close(ctx, &a, 1);
    }
    free(levels);
    return s;
}

/* The display as (key, value) text pairs, taken from its JSON form so the
 * key names stay those of sp_display_write_json. */
typedef struct {
    int n;
    char keys[24][48];
    char values[24][64];
} kv_list;

static void display_pairs(const sp_display *d, kv_list *kv)
{
    char *buf = NULL;
    size_t len = 0;
    kv->n = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m)
        return;
    sp_display_write_json(d, m, 0);
    fclose(m);
    char *save = NULL;
    for (char *line = strtok_r(buf, "\n", &save); line && kv->n < 24;
         line = strtok_r(NULL, "\n", &save)) {
        char *k0 = strchr(line, '"'), *k1 = k0 ? strchr(k0 + 1, '"') : NULL;
        char *colon = k1 ? strchr(k1, ':') : NULL;
        if (!colon)
            continue;
        char *v = colon + 1;
        while (*v == ' ' || *v == '"')
            v++;
        size_t vl = strlen(v);
        while (vl && (v[vl - 1] == ',' || v[vl - 1] == '"' || v[vl - 1] == ' '))
            vl--;
        snprintf(kv->keys[kv->n], sizeof kv->keys[0], "%.*s", (int)(k1 - k0 - 1), k0 + 1);
        snprintf(kv->values[kv->n], sizeof kv->values[0], "%.*s", (int)vl, v);
        kv->n++;
    }
    free(buf);
}

void sp_enc_png_text(const sp_display *d, double lo, double hi, int bits, sp_enc_text *t)
{
    kv_list kv;
    display_pairs(d, &kv);
    enum { FIXED = 5 };
    snprintf(t->lo, sizeof t->lo, "%.17g", lo);
    snprintf(t->hi, sizeof t->hi, "%.17g", hi);
    t->keys[0] = "Software", t->values[0] = "scanplane";
    t->keys[1] = "scanplane:format", t->values[1] = "scanplane-fringe 1";
    t->keys[2] = "scanplane:encoding", t->values[2] = enc_name(SP_ENC_PNG, bits);
    t->keys[3] = "scanplane:lo", t->values[3] = t->lo;
    t->keys[4] = "scanplane:hi", t->values[4] = t->hi;
    for (int i = 0; i < kv.n; i++) {
        snprintf(t->key_buf[i], sizeof t->key_buf[i], "scanplane:display:%s", kv.keys[i]);
        snprintf(t->value_buf[i], sizeof t->value_buf[i], "%s", kv.values[i]);
        t->keys[FIXED + i] = t->key_buf[i];
        t->values[FIXED + i] = t->value_buf[i];
    }
    t->n = FIXED + kv.n;
}

static sp_status write_png(sp_context *ctx, const sp_display *d, const char *path,
                           const float *frame, size_t n, double lo, double hi, int bits)
{
    unsigned char *levels = malloc(n * (size_t)(bits / 8));
    sp_enc_text *t = malloc(sizeof *t);
    if (!levels || !t) {
        free(levels);
        free(t);
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    }
    int threads = sp_context_threads(ctx);
    sp_enc_levels(frame, n, lo, hi, bits, threads, levels);
    sp_enc_png_text(d, lo, hi, bits, t);
    sp_status s = sp_png_write_levels(ctx, path, levels, d->scanplanes, d->samples, bits,
                                      t->keys, t->values, t->n, threads);
    free(levels);
    free(t);
    return s;
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

static int displays_equal(const sp_display *a, const sp_display *b)
{
    return a->scanplanes == b->scanplanes && a->samples == b->samples &&
           a->pitch_mm == b->pitch_mm && a->wavelength_nm == b->wavelength_nm &&
           a->reference_angle_deg == b->reference_angle_deg &&
           a->scanplane_spacing_mm == b->scanplane_spacing_mm &&
           a->viewer_distance_mm == b->viewer_distance_mm && a->falloff == b->falloff &&
           a->intensity == b->intensity && a->reference_amplitude == b->reference_amplitude &&
           a->nyquist == b->nyquist;
}

/* 1 when basename `name` is one of the paths written now under `side`. */
static int written_now(const char *side, const char *name, const char *const *paths, int n)
{
    for (int i = 0; i < n; i++) {
        char other[4096];
        if (!sidecar_path(paths[i], other, sizeof other) && !strcmp(other, side) &&
            !strcmp(base_name(paths[i]), name))
            return 1;
    }
    return 0;
}

/* Entries of an existing sidecar `side` for files not written now, kept
 * when that sidecar describes the same display and the file still exists
 * (so writing out.png after out.npy keeps out.npy readable).  Writes them
 * to f after a comma when *first is 0; anything unreadable is dropped. */
static void keep_old_entries(FILE *f, const sp_display *d, const char *side,
                             const char *const *paths, int n, int *first)
{
    sp_context scratch; /* failures here are not errors of this write */
    sp_context_init(&scratch);
    sp_display old;
    sp_display_default(&old);
    FILE *probe = fopen(side, "rb");
    if (!probe)
        return;
    fclose(probe);
    struct fy_document *doc = NULL;
    if (sp_display_load(&scratch, &old, side) || !displays_equal(&old, d) ||
        sp_yaml_load(&scratch, side, &doc))
        return;
    struct fy_node *root = fy_document_root(doc);
    struct fy_node *files = root && fy_node_is_mapping(root)
                                ? sp_yaml_lookup(root, "files")
                                : NULL;
    void *it = NULL;
    struct fy_node_pair *p;
    while (files && fy_node_is_mapping(files) && (p = fy_node_mapping_iterate(files, &it))) {
        char name[1024], enc[16], dir[4096], full[4096];
        struct fy_node *v = fy_node_pair_value(p);
        double lo, hi;
        sp_yaml_key(p, name, sizeof name);
        if (!name[0] || strchr(name, '/') || written_now(side, name, paths, n) || !v ||
            !fy_node_is_mapping(v) ||
            sp_yaml_text(&scratch, side, sp_yaml_lookup(v, "encoding"),
                         "encoding", enc, sizeof enc) ||
            sp_yaml_double(&scratch, side, sp_yaml_lookup(v, "lo"), "lo",
                           &lo) ||
            sp_yaml_double(&scratch, side, sp_yaml_lookup(v, "hi"), "hi",
                           &hi))
            continue;
        snprintf(dir, sizeof dir, "%.*s", (int)(base_name(side) - side), side);
        if (snprintf(full, sizeof full, "%s%s", dir, name) >= (int)sizeof full ||
            !(probe = fopen(full, "rb")))
            continue;
        fclose(probe);
        fprintf(f, "%s\n    ", *first ? "" : ",");
        json_string(f, name);
        fprintf(f, ": {\"encoding\": ");
        json_string(f, enc);
        fprintf(f, ", \"lo\": %.17g, \"hi\": %.17g}", lo, hi);
        *first = 0;
    }
    fy_document_destroy(doc);
}

/* The sidecar of every path in paths[] whose sidecar is `side`. */
static sp_status write_sidecar(sp_context *ctx, const sp_display *d, const char *side,
                               const char *const *paths, int n, int bits, double lo,
                               double hi)
{
    sp_atomic_file a;
    sp_status s = sp_atomic_open(ctx, &a, side);
    if (s)
        return s;
    FILE *f = a.f;
    fprintf(f, "{\n  \"format\": \"scanplane-fringe\",\n  \"version\": 1,\n  \"display\": ");
    sp_display_write_json(d, f, 4);
    fprintf(f, ",\n  \"files\": {");
    int first = 1;
    for (int i = 0; i < n; i++) {
        char other[4096];
        if (sidecar_path(paths[i], other, sizeof other) || strcmp(other, side))
            continue;
        /* the same file named twice (-o a.npy -o a.npy): one entry, since a
         * duplicate key makes the sidecar unreadable */
        int dup = 0;
        for (int k = 0; k < i && !dup; k++)
            dup = !sidecar_path(paths[k], other, sizeof other) && !strcmp(other, side) &&
                  !strcmp(base_name(paths[k]), base_name(paths[i]));
        if (dup)
            continue;
        fprintf(f, "%s\n    ", first ? "" : ",");
        json_string(f, base_name(paths[i]));
        fprintf(f, ": {\"encoding\": \"%s\", \"lo\": %.17g, \"hi\": %.17g}",
                enc_name(sp_enc_kind_of(paths[i]), bits), lo, hi);
        first = 0;
    }
    keep_old_entries(f, d, side, paths, n, &first);
    fprintf(f, "\n  }\n}\n");
    return sp_atomic_close(ctx, &a, 1);
}

sp_status sp_enc_sidecars(sp_context *ctx, const sp_display *d, const char *const *paths,
                          int n, int bits, double lo, double hi)
{
    /* One sidecar per distinct stem, written once. */
    sp_status s = SP_OK;
    for (int i = 0; i < n && !s; i++) {
        char side[4096], prev[4096];
        int seen = 0;
        sidecar_path(paths[i], side, sizeof side);
        for (int k = 0; k < i && !seen; k++)
            seen = !sidecar_path(paths[k], prev, sizeof prev) && !strcmp(prev, side);
        if (!seen)
            s = write_sidecar(ctx, d, side, paths, n, bits, lo, hi);
    }
    return s;
}

static sp_status check_outputs(sp_context *ctx, const char *const *paths, int n)
{
    if (n < 1 || !paths)
        return sp_fail(ctx, SP_ERR_INVALID, "encode: no output path");
    for (int i = 0; i < n; i++) {
        char side[4096];
        if (!paths[i] || sp_enc_kind_of(paths[i]) == SP_ENC_NONE)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "%s: unknown output format (use .npy, .png or .raw)",
                           paths[i] ? paths[i] : "(null)");
        if (sidecar_path(paths[i], side, sizeof side))
            return sp_fail(ctx, SP_ERR_INVALID, "%s: path too long", paths[i]);
        /* Every folder must take files before the first is written. */
        sp_status s = sp_output_check(ctx, paths[i]);
        if (!s)
            s = sp_output_check(ctx, side);
        if (s)
            return s;
    }
    return SP_OK;
}

sp_status sp_output_check(sp_context *ctx, const char *path)
{
    if (!path || !*path)
        return sp_fail(ctx, SP_ERR_INVALID, "empty output path");
    if (strlen(path) + 32 >= 4096)
        return sp_fail(ctx, SP_ERR_INVALID, "%.64s...: output path too long", path);
    const char *b = base_name(path);
    if (!*b || !strcmp(b, ".") || !strcmp(b, ".."))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: not a file name", path);
    char dir[4096];
    size_t dl = (size_t)(b - path);
    snprintf(dir, sizeof dir, "%.*s", (int)dl, path);
    struct stat st;
    if (stat(dl ? dir : ".", &st) != 0 || !S_ISDIR(st.st_mode))
        return sp_fail(ctx, SP_ERR_IO, "%s: the folder '%s' does not exist", path,
                       dl ? dir : ".");
    if (access(dl ? dir : ".", W_OK | X_OK) != 0)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot write into the folder '%s': %s", path,
                       dl ? dir : ".", strerror(errno));
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return sp_fail(ctx, SP_ERR_IO, "%s: is a folder, not a file name", path);
    return SP_OK;
}

sp_status sp_encode_check(sp_context *ctx, const sp_display *d, const sp_encode_opts *o,
                          const char *const *paths, int n)
{
    sp_encode_opts def;
    sp_encode_opts_default(&def);
    if (!o)
        o = &def;
    sp_status s = check_outputs(ctx, paths, n);
    if (s)
        return s;
    if (o->png_bits != 8 && o->png_bits != 16)
        return sp_fail(ctx, SP_ERR_INVALID, "PNG bits must be 8 or 16, got %d", o->png_bits);
    if (!(o->clip_percentile >= 0 && o->clip_percentile < 50))
        return sp_fail(ctx, SP_ERR_INVALID, "clip percentile must be in [0, 50), got %g",
                       o->clip_percentile);
    if (!d || d->scanplanes < 1 || d->samples < 1)
        return sp_fail(ctx, SP_ERR_INVALID, "encode: display has no samples");
    for (int i = 0; i < n; i++)
        if (sp_enc_kind_of(paths[i]) == SP_ENC_PNG &&
            (d->samples > SP_PNG_MAX_SIDE || d->scanplanes > SP_PNG_MAX_SIDE))
            return sp_fail(ctx, SP_ERR_RANGE,
                           "%s: a PNG holds at most %d columns and rows, but the display has "
                           "%d samples x %d scanplanes: write .npy or .raw instead",
                           paths[i], SP_PNG_MAX_SIDE, d->samples, d->scanplanes);
    return SP_OK;
}

sp_status sp_encode_write(sp_context *ctx, const sp_display *d, const float *frame,
                          const sp_encode_opts *o, const char *const *paths, int n)
{
    sp_encode_opts def;
    sp_encode_opts_default(&def);
    if (!o)
        o = &def;
    sp_status s = sp_encode_check(ctx, d, o, paths, n);
    if (s)
        return s;
    size_t count = (size_t)d->scanplanes * (size_t)d->samples;
    double lo, hi;
    if ((s = sp_encode_range(ctx, frame, count, o->clip_percentile, &lo, &hi)))
        return s;
    /* the data files and their sidecars: all of them, or none */
    if ((s = sp_commit_begin(ctx)))
        return s;
    for (int i = 0; i < n && !s; i++) {
        sp_progress(ctx, "encode", (double)i / n);
        switch (sp_enc_kind_of(paths[i])) {
        case SP_ENC_NPY:
            s = sp_npy_write_f32(ctx, paths[i], frame, d->scanplanes, d->samples);
            break;
        case SP_ENC_PNG:
            s = write_png(ctx, d, paths[i], frame, count, lo, hi, o->png_bits);
            break;
        default:
            s = write_raw(ctx, paths[i], frame, count, lo, hi);
            break;
        }
    }
    if (!s)
        s = sp_enc_sidecars(ctx, d, paths, n, o->png_bits, lo, hi);
    sp_status c = sp_commit_end(ctx, s == SP_OK);
    if (!s && !c)
        sp_progress(ctx, "encode", 1.0);
    return s ? s : c;
}

/* ---- reading back ----------------------------------------------------- */

typedef struct {
    int have;          /* a sidecar entry for this file was found */
    int have_display;  /* the display came from a sidecar (with or without entry) */
    char encoding[16];
    double lo, hi;
} file_info;

/* Look `path` up in its sidecar (if the sidecar exists): display into *d,
 * mapping into *fi.  A missing sidecar is not an error (fi->have = 0). */
static sp_status read_sidecar(sp_context *ctx, const char *path, sp_display *d,
                              file_info *fi)
{
    char side[4096];
    memset(fi, 0, sizeof *fi);
    if (sidecar_path(path, side, sizeof side))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: path too long", path);
    FILE *probe = fopen(side, "rb");
    if (!probe)
        return SP_OK;
    fclose(probe);
    struct fy_document *doc = NULL;
    sp_status s = sp_yaml_load(ctx, side, &doc);
    if (s)
        return s;
    struct fy_node *root = fy_document_root(doc);
    struct fy_node *fmt = root && fy_node_is_mapping(root)
                              ? sp_yaml_lookup(root, "format")
                              : NULL;
    /* the format's text, NUL-terminated and cut to 63 bytes (longer than
     * any format name: it stays a mismatch); NULL when not a scalar */
    char fbuf[64], ftmp[64];
    size_t flen = 0;
    const char *ft = sp_yaml_scalar(fmt, ftmp, sizeof ftmp, &flen);
    const char *fs = fmt && fy_node_is_scalar(fmt) ? fbuf : NULL;
    snprintf(fbuf, sizeof fbuf, "%.*s", ft ? (int)(flen < 63 ? flen : 63) : 0, ft ? ft : "");
    struct fy_node *files = root && fy_node_is_mapping(root)
                                ? sp_yaml_lookup(root, "files")
                                : NULL;
    struct fy_node *entry = files && fy_node_is_mapping(files)
                                ? sp_yaml_lookup(files, base_name(path))
                                : NULL;
    if (!fs || strcmp(fs, "scanplane-fringe"))
        s = sp_fail(ctx, SP_ERR_PARSE, "%s: not a scanplane fringe sidecar (no \"format\": "
                    "\"scanplane-fringe\")", side);
    else if (!entry || !fy_node_is_mapping(entry))
        s = sp_fail(ctx, SP_ERR_PARSE, "%s: no entry for '%s' under \"files\"", side,
                    base_name(path));
    if (s && !fs && sp_enc_kind_of(path) != SP_ENC_RAW) {
        /* Not a fringe sidecar but perhaps a plain display file beside the
         * fringe (a .npy needs no mapping, a PNG has its text chunks): it
         * gives the display.  A fringe sidecar without an entry for this file
         * stays an error: it describes other files, maybe another display. */
        char why[SP_ERROR_MAX];
        snprintf(why, sizeof why, "%s", ctx->error);
        fy_document_destroy(doc);
        if (sp_display_load(ctx, d, side))
            return sp_fail(ctx, SP_ERR_PARSE, "%s (and not a display file either)", why);
        sp_warn(ctx, "%s; using its display", why);
        ctx->error[0] = '\0';
        fi->have_display = 1;
        return SP_OK;
    }
    struct fy_node *enc = s ? NULL : sp_yaml_lookup(entry, "encoding");
    if (!s)
        s = sp_yaml_text(ctx, side, enc, "encoding", fi->encoding, sizeof fi->encoding);
    if (!s)
        s = sp_yaml_double(ctx, side, sp_yaml_lookup(entry, "lo"), "lo",
                           &fi->lo);
    if (!s)
        s = sp_yaml_double(ctx, side, sp_yaml_lookup(entry, "hi"), "hi",
                           &fi->hi);
    fy_document_destroy(doc);
    if (!s)
        s = sp_display_load(ctx, d, side);
    fi->have = fi->have_display = !s;
    return s;
}

static sp_status check_shape(sp_context *ctx, const char *path, const sp_display *d, int rows,
                             int cols)
{
    if (rows != d->scanplanes || cols != d->samples)
        return sp_fail(ctx, SP_ERR_PARSE,
                       "%s: %d x %d samples, but its display says %d scanplanes x %d samples",
                       path, rows, cols, d->scanplanes, d->samples);
    return SP_OK;
}

/* Mapping and display from the PNG's own text chunks. */
static sp_status png_text_info(sp_context *ctx, const char *path, const sp_png_image *im,
                               sp_display *d, file_info *fi)
{
    int have_lo = 0, have_hi = 0;
    for (int t = 0; t < im->ntext; t++) {
        const char *k = im->keys[t], *v = im->values[t];
        if (!strcmp(k, "scanplane:lo"))
            have_lo = sp_parse_double(v, &fi->lo);
        else if (!strcmp(k, "scanplane:hi"))
            have_hi = sp_parse_double(v, &fi->hi);
        else if (!strcmp(k, "scanplane:encoding"))
            snprintf(fi->encoding, sizeof fi->encoding, "%s", v);
        else if (!strncmp(k, "scanplane:display:", 18) &&
                 sp_display_set(ctx, d, k + 18, v)) {
            char msg[SP_ERROR_MAX];
            snprintf(msg, sizeof msg, "%s", ctx->error);
            return sp_fail(ctx, SP_ERR_PARSE, "%s: PNG text %s: %s", path, k, msg);
        }
    }
    if (!have_lo || !have_hi)
        return sp_fail(ctx, SP_ERR_PARSE,
                       "%s: no sidecar and no scanplane:lo/hi text chunks: cannot map grey "
                       "levels back to intensity", path);
    fi->have = 1;
    return SP_OK;
}

static sp_status read_png_frame(sp_context *ctx, const char *path, sp_display *d,
                                file_info *fi, float **frame, int *rows, int *cols)
{
    sp_png_image im;
    sp_status s = sp_png_read_gray(ctx, path, &im);
    if (!s && !fi->have)
        s = png_text_info(ctx, path, &im, d, fi);
    if (!s && strcmp(fi->encoding, im.bits == 16 ? "png16" : "png8"))
        s = sp_fail(ctx, SP_ERR_PARSE, "%s: a %d-bit PNG, but its record says encoding '%s'",
                    path, im.bits, fi->encoding);
    if (!s)
        s = check_shape(ctx, path, d, im.rows, im.cols);
    size_t n = s ? 0 : (size_t)im.rows * (size_t)im.cols;
    if (!s && !(*frame = malloc(n * sizeof **frame)))
        s = sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    unsigned maxv = im.bits == 16 ? 65535u : 255u;
    for (size_t i = 0; !s && i < n; i++)
        (*frame)[i] = (float)sp_decode_level(sp_png_pixel(&im, (int)(i / (size_t)im.cols),
                                                          (int)(i % (size_t)im.cols)),
                                             fi->lo, fi->hi, maxv);
    if (!s) {
        *rows = im.rows;
        *cols = im.cols;
    }
    sp_png_image_free(&im);
    return s;
}

static sp_status read_raw_frame(sp_context *ctx, const char *path, const sp_display *d,
                                const file_info *fi, float **frame)
{
    if (!fi->have)
        return sp_fail(ctx, SP_ERR_IO,
                       "%s: a .raw file needs its sidecar (same stem, .json) for its size and "
                       "mapping", path);
    if (strcmp(fi->encoding, "raw8"))
        return sp_fail(ctx, SP_ERR_PARSE, "%s: sidecar says encoding '%s', expected raw8", path,
                       fi->encoding);
    size_t n = (size_t)d->scanplanes * (size_t)d->samples;
    FILE *f = fopen(path, "rb");
    if (!f)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    unsigned char *b = malloc(n + 1);
    *frame = malloc(n * sizeof **frame);
    size_t got = b ? fread(b, 1, n + 1, f) : 0;
    fclose(f);
    sp_status s = SP_OK;
    if (!b || !*frame)
        s = sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    else if (got != n)
        s = sp_fail(ctx, SP_ERR_PARSE, "%s: %s bytes, expected %d x %d = %zu", path,
                    got > n ? "more than" : "fewer", d->scanplanes, d->samples, n);
    for (size_t i = 0; !s && i < n; i++)
        (*frame)[i] = (float)sp_decode_level(b[i], fi->lo, fi->hi, 255);
    free(b);
    return s;
}

/* A fringe is an intensity: finite everywhere (the fringe stage refuses to
 * write anything else); a NaN in a .npy is damage, named by file. */
static sp_status check_finite_frame(sp_context *ctx, const char *path, const float *v,
                                    int rows, int cols)
{
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < cols; i++)
            if (!isfinite(v[(size_t)j * cols + i]))
                return sp_fail(ctx, SP_ERR_PARSE,
                               "%s: sample %d of scanplane %d is not finite (%g): not a "
                               "fringe (a fringe holds finite intensities)",
                               path, i, j, (double)v[(size_t)j * cols + i]);
    return SP_OK;
}

sp_status sp_fringe_read(sp_context *ctx, const char *path, float **frame, int *rows,
                         int *cols, sp_display *d)
{
    *frame = NULL;
    sp_display_default(d);
    sp_enc_kind k = sp_enc_kind_of(path);
    if (k == SP_ENC_NONE)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "%s: unknown fringe file format (use .npy, .png or .raw)", path);
    file_info fi;
    sp_status s = read_sidecar(ctx, path, d, &fi);
    if (s)
        return s;
    if (k == SP_ENC_NPY) {
        if (fi.have && strcmp(fi.encoding, "npy"))
            return sp_fail(ctx, SP_ERR_PARSE, "%s: sidecar says encoding '%s', expected npy",
                           path, fi.encoding);
        s = sp_npy_read_f32(ctx, path, frame, rows, cols);
        if (!s && !fi.have_display) {
            /* No record: the default display, sized to the array. */
            sp_warn(ctx, "%s: no sidecar, assuming the default display", path);
            d->scanplanes = *rows;
            d->samples = *cols;
        }
        if (!s)
            s = check_shape(ctx, path, d, *rows, *cols);
        if (!s)
            s = check_finite_frame(ctx, path, *frame, *rows, *cols);
    } else if (k == SP_ENC_PNG) {
        s = read_png_frame(ctx, path, d, &fi, frame, rows, cols);
    } else {
        s = read_raw_frame(ctx, path, d, &fi, frame);
        *rows = d->scanplanes;
        *cols = d->samples;
    }
    if (s) {
        free(*frame);
        *frame = NULL;
    }
    return s;
}
