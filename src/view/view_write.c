/*
 * view_write.c -- eye images to files: .npy (float32 intensity as
 * computed), .png (8-bit, normalised, rows repeated for the aspect), the
 * sidecar <stem>.json with the scale of the columns, and animated GIFs
 * (giflib 5, grey palette, NETSCAPE2.0 loop, per-frame delay).  All through
 * the atomic writer of the io stage.  The default tone (auto white: the 99th
 * percentile of the lit pixels, gamma 2.2) is chosen here (docs/view.md).
 */
#include "view/view_internal.h"

#include <gif_lib.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

int sp_view_row_repeat(const sp_display *d, const sp_view_image *im)
{
    if (!im->cols || !(im->x_max_mm > im->x_min_mm) || !(im->eye_z_mm > 0))
        return 1;
    /* perspective from the eye: heights on the line y_j seen on the focus
     * plane are magnified like widths, by (Z - z_f) / Z */
    double row_mm = d->scanplane_spacing_mm * (im->eye_z_mm - im->focus_mm) / im->eye_z_mm;
    double col_mm = (im->x_max_mm - im->x_min_mm) / im->cols;
    long r = lround(row_mm / col_mm);
    return r < 1 ? 1 : r > 64 ? 64 : (int)r;
}

static double image_max(const sp_view_image *im)
{
    double m = 0;
    for (size_t i = 0; i < (size_t)im->rows * im->cols; i++)
        m = fmax(m, im->data[i]);
    return m;
}

/* Index of the SP_VIEW_WHITE_PERCENTILE-th percentile among n sorted values. */
static double floor_percentile(size_t n)
{
    double k = floor(SP_VIEW_WHITE_PERCENTILE / 100.0 * (double)(n ? n - 1 : 0));
    return k < 0 ? 0 : k;
}

/* The k-th smallest of v[0..n-1] (0-based), reordering v: Wirth's
 * quickselect (N. Wirth, "Algorithms + Data Structures = Programs", 1976),
 * O(n) on average; signed indices, since j runs to -1. */
static float select_kth(float *v, long n, long k)
{
    long l = 0, m = n - 1;
    while (l < m) {
        float x = v[k];
        long i = l, j = m;
        do {
            while (v[i] < x)
                i++;
            while (x < v[j])
                j--;
            if (i <= j) {
                float t = v[i];
                v[i++] = v[j];
                v[j--] = t;
            }
        } while (i <= j);
        if (j < k)
            l = i;
        if (k < i)
            m = j;
    }
    return v[k];
}

double sp_view_auto_white(const sp_view_image *ims, int n)
{
    double m = 0;
    size_t total = 0;
    for (int i = 0; i < n; i++) {
        m = fmax(m, image_max(&ims[i]));
        total += (size_t)ims[i].rows * ims[i].cols;
    }
    if (!(m > 0))
        return 0.0;
    float *lit = malloc(sizeof(float) * (total ? total : 1));
    if (!lit)
        return m; /* out of memory: the linear white, still a valid picture */
    size_t nl = 0;
    double floor = m * SP_VIEW_LIT_FRACTION;
    for (int i = 0; i < n; i++)
        for (size_t q = 0; q < (size_t)ims[i].rows * ims[i].cols; q++)
            if (ims[i].data[q] > floor)
                lit[nl++] = ims[i].data[q];
    double w = nl ? select_kth(lit, (long)nl, (long)floor_percentile(nl)) : m;
    free(lit);
    return w > 0 ? w : m;
}

/* Grey level in [0, 1]: (I / scale)^(1/gamma), clamped. */
static float tone(float v, double scale, double gamma)
{
    double u = scale > 0 ? v / scale : 0.0;
    u = u <= 0 ? 0.0 : u >= 1 ? 1.0 : pow(u, 1.0 / gamma);
    return (float)u;
}

/* "<stem>.json" for path "<stem>.<ext>". */
static void sidecar_path(const char *path, char *out, size_t n)
{
    snprintf(out, n, "%s", path);
    char *dot = strrchr(out, '.'), *slash = strrchr(out, '/');
    if (dot && (!slash || dot > slash))
        *dot = '\0';
    size_t len = strlen(out);
    snprintf(out + len, n - len, ".json");
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; s && *s; s++) {
        if (*s == '"' || *s == '\\')
            fputc('\\', f);
        if ((unsigned char)*s >= 0x20)
            fputc(*s, f);
    }
    fputc('"', f);
}

static sp_status write_sidecar(sp_context *ctx, const sp_display *d, const sp_view_image *im,
                               const char *path, double scale, double gamma,
                               const char *source)
{
    char jp[4096];
    sidecar_path(path, jp, sizeof jp);
    sp_atomic_file a;
    sp_status s = sp_atomic_open(ctx, &a, jp);
    if (s)
        return s;
    FILE *f = a.f;
    fprintf(f, "{\n  \"kind\": \"scanplane view\",\n  \"source\": ");
    json_string(f, source ? source : "");
    fprintf(f, ",\n  \"rows\": %d,\n  \"columns\": %d,\n", im->rows, im->cols);
    fprintf(f, "  \"x_min_mm\": %.17g,\n  \"x_max_mm\": %.17g,\n", im->x_min_mm,
            im->x_max_mm);
    fprintf(f, "  \"column_x\": \"x_min_mm + (c + 0.5) (x_max_mm - x_min_mm) / columns\",\n");
    fprintf(f, "  \"focus_mm\": %.17g,\n  \"eye_x_mm\": %.17g,\n  \"eye_z_mm\": %.17g,\n",
            im->focus_mm, im->eye_x_mm, im->eye_z_mm);
    fprintf(f, "  \"pupil_mm\": %.17g,\n  \"virtual_only\": %s,\n", im->pupil_mm,
            im->virtual_only ? "true" : "false");
    fprintf(f, "  \"twin_visible\": %s,\n", im->twin_visible ? "true" : "false");
    fprintf(f, "  \"wavelength_nm\": %.17g,\n", d->wavelength_nm);
    fprintf(f, "  \"pupil_samples\": %d,\n  \"pupil_step_mm\": %.17g,\n", im->pupil_samples,
            im->pupil_step_mm);
    fprintf(f, "  \"band_sin_lo\": %.17g,\n  \"band_sin_hi\": %.17g,\n", im->band_lo,
            im->band_hi);
    fprintf(f, "  \"png_scale\": %.17g,\n  \"png_gamma\": %.17g,\n  \"png_row_repeat\": %d,\n",
            scale, gamma, sp_view_row_repeat(d, im));
    fprintf(f, "  \"display\": ");
    sp_display_write_json(d, f, 4);
    fprintf(f, "\n}\n");
    return sp_atomic_close(ctx, &a, 1);
}

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && !strcmp(path + n - e, ext);
}

static sp_status write_png(sp_context *ctx, const sp_display *d, const sp_view_image *im,
                           const char *path, double scale, double gamma)
{
    int rep = sp_view_row_repeat(d, im);
    size_t n = (size_t)im->rows * rep * im->cols;
    float *g = malloc(sizeof(float) * (n ? n : 1));
    if (!g)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    for (int j = 0; j < im->rows; j++) {
        float *row = g + (size_t)j * rep * im->cols;
        for (int c = 0; c < im->cols; c++)
            row[c] = tone(im->data[(size_t)j * im->cols + c], scale, gamma);
        for (int r = 1; r < rep; r++) /* the tone once per line, not per repeat */
            memcpy(row + (size_t)r * im->cols, row, sizeof(float) * (size_t)im->cols);
    }
    char v[4][64];
    snprintf(v[0], sizeof v[0], "%.9g", im->x_min_mm);
    snprintf(v[1], sizeof v[1], "%.9g", im->x_max_mm);
    snprintf(v[2], sizeof v[2], "%.9g", im->focus_mm);
    snprintf(v[3], sizeof v[3], "%d", rep);
    const char *keys[4] = {"x_min_mm", "x_max_mm", "focus_mm", "row_repeat"};
    const char *vals[4] = {v[0], v[1], v[2], v[3]};
    sp_status s = sp_png_write_gray(ctx, path, g, im->rows * rep, im->cols, 8, keys, vals, 4);
    free(g);
    return s;
}

sp_status sp_view_write(sp_context *ctx, const sp_display *d, const sp_view_image *im,
                        const char *path, double scale, double gamma, const char *source)
{
    if (!im || !im->data || im->rows < 1 || im->cols < 1)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: empty view image", path ? path : "?");
    if (!(gamma > 0))
        gamma = 1.0;
    if (scale < 0)
        scale = sp_view_auto_white(im, 1);
    if (!(scale > 0))
        scale = image_max(im);
    sp_status s;
    if (has_ext(path, ".npy"))
        s = sp_npy_write_f32(ctx, path, im->data, im->rows, im->cols);
    else if (has_ext(path, ".png"))
        s = write_png(ctx, d, im, path, scale, gamma);
    else
        return sp_fail(ctx, SP_ERR_INVALID, "%s: view output must end in .npy or .png", path);
    return s ? s : write_sidecar(ctx, d, im, path, scale, gamma, source);
}

/* ------------------------------------------------------------------ */
/* Animated GIF                                                         */
/* ------------------------------------------------------------------ */

static int gif_out(GifFileType *gif, const GifByteType *buf, int n)
{
    FILE *f = gif->UserData;
    return (int)fwrite(buf, 1, (size_t)n, f);
}

/* Header, grey palette and the NETSCAPE2.0 application block (loop for ever). */
static int gif_header(GifFileType *gif, int w, int h)
{
    ColorMapObject *map = GifMakeMapObject(256, NULL);
    if (!map)
        return GIF_ERROR;
    for (int i = 0; i < 256; i++)
        map->Colors[i].Red = map->Colors[i].Green = map->Colors[i].Blue = (GifByteType)i;
    EGifSetGifVersion(gif, true);
    int rc = EGifPutScreenDesc(gif, w, h, 8, 0, map);
    GifFreeMapObject(map); /* the screen descriptor keeps its own copy */
    static const GifByteType app[11] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
    static const GifByteType loop[3] = {1, 0, 0}; /* sub-block 1, count 0 = for ever */
    if (rc == GIF_OK)
        rc = EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE);
    if (rc == GIF_OK)
        rc = EGifPutExtensionBlock(gif, 11, app);
    if (rc == GIF_OK)
        rc = EGifPutExtensionBlock(gif, 3, loop);
    if (rc == GIF_OK)
        rc = EGifPutExtensionTrailer(gif);
    return rc;
}

static int gif_frame(GifFileType *gif, const sp_display *d, const sp_view_image *im, int rep,
                     double scale, double gamma, int delay_cs, GifByteType *line)
{
    GifByteType gce[4] = {0, (GifByteType)(delay_cs & 0xff), (GifByteType)(delay_cs >> 8), 0};
    int rc = EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, gce);
    if (rc == GIF_OK)
        rc = EGifPutImageDesc(gif, 0, 0, im->cols, im->rows * rep, false, NULL);
    for (int j = 0; rc == GIF_OK && j < im->rows; j++) {
        for (int c = 0; c < im->cols; c++)
            line[c] = (GifByteType)lrint(255.0 * tone(im->data[(size_t)j * im->cols + c], scale,
                                                      gamma));
        for (int r = 0; rc == GIF_OK && r < rep; r++)
            rc = EGifPutLine(gif, line, im->cols);
    }
    return rc;
}

static sp_status check_frames(sp_context *ctx, const sp_view_image *ims, int n,
                              const char *path)
{
    if (n < 1 || !ims)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: no frames", path);
    for (int i = 0; i < n; i++)
        if (!ims[i].data || ims[i].rows != ims[0].rows || ims[i].cols != ims[0].cols)
            return sp_fail(ctx, SP_ERR_INVALID, "%s: frame %d is empty or of another size",
                           path, i);
    return SP_OK;
}

sp_status sp_view_write_gif(sp_context *ctx, const sp_display *d, const sp_view_image *ims,
                            int n, const char *path, double scale, double gamma, int delay_cs)
{
    sp_status s = check_frames(ctx, ims, n, path);
    if (s)
        return s;
    int rep = sp_view_row_repeat(d, &ims[0]);
    if ((long)ims[0].rows * rep > 65535 || ims[0].cols > 65535)
        return sp_fail(ctx, SP_ERR_RANGE, "%s: image too large for GIF", path);
    if (!(gamma > 0))
        gamma = 1.0;
    if (scale < 0)
        scale = sp_view_auto_white(ims, n);
    if (!(scale > 0))
        for (int i = 0; i < n; i++)
            scale = fmax(scale, image_max(&ims[i]));
    delay_cs = delay_cs < 1 ? 1 : delay_cs > 65535 ? 65535 : delay_cs;
    GifByteType *line = malloc((size_t)ims[0].cols);
    if (!line)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    sp_atomic_file a;
    if ((s = sp_atomic_open(ctx, &a, path))) {
        free(line);
        return s;
    }
    int err = 0;
    GifFileType *gif = EGifOpen(a.f, gif_out, &err);
    int rc = gif ? gif_header(gif, ims[0].cols, ims[0].rows * rep) : GIF_ERROR;
    for (int i = 0; rc == GIF_OK && i < n; i++)
        rc = gif_frame(gif, d, &ims[i], rep, scale, gamma, delay_cs, line);
    if (gif && EGifCloseFile(gif, &err) != GIF_OK)
        rc = GIF_ERROR;
    free(line);
    if (rc != GIF_OK) {
        sp_atomic_close(ctx, &a, 0);
        return sp_fail(ctx, SP_ERR_IO, "%s: GIF write failed: %s", path, GifErrorString(err));
    }
    return sp_atomic_close(ctx, &a, 1);
}
