/*
 * field.c -- object field files: the complex field of the points at the
 * hologram samples, before interference (sp_fringe_field_frame), for other
 * holography tools.
 *   FILE.npy   complex64 ('<c8'), shape (scanplanes, samples), C order:
 *              element [j, i] = U(x_i) of scanplane j, x_i = (i - (N-1)/2)
 *              pitch, row 0 = the top scanplane.
 *   FILE.json  the sidecar saying exactly what that is (below), with the
 *              display that made it.
 * U(x_i) = sum over points of a g(r) exp(+i (k r + phi)), r = |(x_i - x, z)|
 * in mm, k = 2 pi / lambda in rad/mm, time dependence exp(-i w t); each
 * point over the same samples as the fringe; no reference wave.  So the
 * bipolar fringe is 2 A_R Re(U exp(-i k x sin(theta))) and the full
 * intensity |U|^2 + A_R^2 + 2 A_R Re(U exp(-i k x sin(theta))).
 */
#include "io/io_internal.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* <stem>.json for path (which ends in .npy). */
static int field_sidecar(const char *path, char *out, size_t n)
{
    size_t len = strlen(path);
    return snprintf(out, n, "%.*s.json", (int)(len - 4), path) < (int)n ? 0 : -1;
}

static sp_status write_sidecar(sp_context *ctx, const sp_display *d, sp_backend backend,
                               const char *path, const char *side)
{
    sp_atomic_file a;
    sp_status s = sp_atomic_open(ctx, &a, side);
    if (s)
        return s;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    FILE *f = a.f;
    fprintf(f, "{\n  \"format\": \"scanplane-field\",\n  \"version\": 1,\n");
    fprintf(f, "  \"file\": \"");
    for (const char *c = base; *c; c++)
        if (*c == '"' || *c == '\\')
            fprintf(f, "\\%c", *c);
        else if ((unsigned char)*c < 0x20)
            fprintf(f, "\\u%04x", (unsigned char)*c);
        else
            fputc(*c, f);
    fprintf(f, "\",\n");
    fprintf(f, "  \"quantity\": \"object field before interference: U(x_i) = sum over the "
               "points of a g(r) exp(+i (k r + phi)), no reference wave\",\n");
    fprintf(f, "  \"dtype\": \"complex64\",\n  \"shape\": [%d, %d],\n", d->scanplanes,
            d->samples);
    fprintf(f, "  \"axes\": [\"scanplane j: row 0 = top, y_j = ((M-1)/2 - j) "
               "scanplane_spacing_mm\", \"sample i: x_i = (i - (N-1)/2) pitch_mm\"],\n");
    fprintf(f, "  \"units\": \"amplitude times g(r), r in mm; k = 2 pi / lambda in "
               "rad/mm\",\n");
    fprintf(f, "  \"time_dependence\": \"exp(-i omega t)\",\n");
    fprintf(f, "  \"summed_over\": \"each point's contribution range (its Nyquist interval "
               "for the display, clipped to the hologram) intersected with its visible "
               "regions, as for the fringe\",\n");
    fprintf(f, "  \"fringe_from_field\": \"bipolar = 2 A_R Re(U exp(-i k x sin(theta))); "
               "full = |U|^2 + A_R^2 + 2 A_R Re(U exp(-i k x sin(theta)))\",\n");
    fprintf(f, "  \"backend\": \"%s\",\n",
            backend == SP_BACKEND_REFERENCE ? "reference" : "fast");
    fprintf(f, "  \"display\": ");
    sp_display_write_json(d, f, 4);
    fprintf(f, "\n}\n");
    return sp_atomic_close(ctx, &a, 1);
}

sp_status sp_field_write(sp_context *ctx, const sp_display *d, const float *field,
                         sp_backend backend, const char *path)
{
    size_t len = path ? strlen(path) : 0;
    if (!field || len < 5 || strcasecmp(path + len - 4, ".npy"))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: an object field is written as .npy "
                       "(complex64) only", path ? path : "(null)");
    char side[4096];
    if (field_sidecar(path, side, sizeof side))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: path too long", path);
    /* no field without its sidecar: one commit group (docs/robustness.md) */
    sp_status s = sp_commit_begin(ctx);
    if (s)
        return s;
    s = sp_npy_write_c64(ctx, path, field, d->scanplanes, d->samples);
    if (!s)
        s = write_sidecar(ctx, d, backend, path, side);
    sp_status c = sp_commit_end(ctx, s == SP_OK);
    return s ? s : c;
}
