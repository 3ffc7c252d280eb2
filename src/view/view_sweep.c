/*
 * view_sweep.c -- the view zone and sweeps of eye position or focus depth.
 *
 * Sweeps: with the fast backend all frames are computed in one pass over
 * the lines, sharing each line's spectrum (view_fast.c); with the reference
 * backend one by one, by the direct path.
 *
 * View zone: the display's Nyquist band of direction sines [s_lo, s_hi]
 * (s = sin(theta) + lambda f, |f| <= 1/(2 pitch), or 0 <= f for the
 * single-sideband policy) seen from the hologram centre lands at
 * x = Z tan(asin(s)) on the plane z = Z; pupil centres are kept half a pupil
 * inside those edges.
 */
#include "view/view_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sp_status sp_view_zone(sp_context *ctx, const sp_display *d, double eye_z_mm,
                       double pupil_mm, double *x_lo, double *x_hi)
{
    if (sp_display_validate(ctx, d))
        return SP_ERR_INVALID;
    double z = eye_z_mm > 0 ? eye_z_mm : d->viewer_distance_mm;
    double st = sin(d->reference_angle_deg * M_PI / 180.0);
    double half = sp_display_lambda_mm(d) / (2.0 * d->pitch_mm);
    double s_lo = d->nyquist == SP_NYQUIST_SINGLE_SIDEBAND ? st : st - half;
    double s_hi = st + half;
    s_lo = s_lo < -0.99 ? -0.99 : s_lo; /* keep tan finite: 82 degrees */
    s_hi = s_hi > 0.99 ? 0.99 : s_hi;
    *x_lo = z * tan(asin(s_lo)) + 0.5 * pupil_mm;
    *x_hi = z * tan(asin(s_hi)) - 0.5 * pupil_mm;
    if (!(*x_hi >= *x_lo))
        return sp_fail(ctx, SP_ERR_RANGE, "view: a %g mm pupil does not fit the view zone",
                       pupil_mm);
    return SP_OK;
}

static void sweep_opts(const sp_view_opts *base, sp_sweep_kind kind, double from, double to,
                       int n, int i, sp_view_opts *o)
{
    *o = *base;
    double v = n > 1 ? from + (to - from) * i / (n - 1) : from;
    if (kind == SP_SWEEP_EYE)
        o->eye_x_mm = v;
    else
        o->focus_mm = v;
}

/* The largest auto column count over the sweep, so frames match in size. */
static sp_status sweep_columns(sp_context *ctx, const sp_display *d, const sp_view_opts *base,
                               sp_sweep_kind kind, double from, double to, int n, int *cols)
{
    *cols = base->columns;
    if (base->columns > 0)
        return SP_OK;
    for (int i = 0; i < n; i++) {
        sp_view_opts o;
        spv_geom g;
        sweep_opts(base, kind, from, to, n, i, &o);
        sp_status s = spv_geom_init(ctx, d, &o, &g);
        if (s)
            return s;
        if (g.cols > *cols)
            *cols = g.cols;
    }
    return SP_OK;
}

/* Reference backend, or views the fast path cannot take: one at a time. */
static sp_status sweep_one_by_one(sp_context *ctx, const sp_display *d, const float *frame,
                                  const sp_view_opts *base, sp_sweep_kind kind, double from,
                                  double to, int n, int cols, sp_view_image *out)
{
    sp_status s = SP_OK;
    for (int i = 0; !s && i < n; i++) {
        sp_view_opts o;
        sweep_opts(base, kind, from, to, n, i, &o);
        o.columns = cols;
        sp_context sub = *ctx; /* frames report their own progress quietly */
        sub.progress = NULL;
        s = sp_view_render(&sub, d, frame, &o, &out[i]);
        if (s)
            memcpy(ctx->error, sub.error, sizeof ctx->error);
        sp_progress(ctx, "view sweep", (double)(i + 1) / n);
    }
    return s;
}

/* Fast backend: the geometries of all frames, then one pass over the lines
 * for all of them (view_fast.c); a frame the fast path cannot take (an
 * explicit span whose columns are not a whole number of pupil steps apart)
 * is computed on its own by the direct path. */
static sp_status sweep_shared(sp_context *ctx, const sp_display *d, const float *frame,
                              const sp_view_opts *base, sp_sweep_kind kind, double from,
                              double to, int n, int cols, sp_view_image *out)
{
    spv_geom *g = malloc(sizeof *g * (size_t)n);
    float **imgs = malloc(sizeof *imgs * (size_t)n);
    if (!g || !imgs) {
        free(g);
        free(imgs);
        return sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory (sweep of %d)", n);
    }
    sp_status s = SP_OK;
    int nfast = 0;
    for (int i = 0; !s && i < n; i++) {
        sp_view_opts o;
        sweep_opts(base, kind, from, to, n, i, &o);
        o.columns = cols;
        spv_geom gi;
        s = spv_geom_init(ctx, d, &o, &gi);
        if (!s && i == 0)
            s = spv_check_frame(ctx, frame, &gi);
        if (!s && !(out[i].data = malloc(sizeof(float) * (size_t)gi.rows * gi.cols)))
            s = sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory");
        if (s)
            break;
        spv_image_record(&gi, &out[i]);
        if (gi.conv_m > 0 && (nfast == 0 || gi.M == g[0].M)) {
            g[nfast] = gi;
            imgs[nfast++] = out[i].data;
        } else {
            sp_context sub = *ctx;
            sub.progress = NULL;
            s = spv_render_direct(&sub, frame, &gi, out[i].data);
            if (s)
                memcpy(ctx->error, sub.error, sizeof ctx->error);
        }
    }
    if (!s && nfast > 0)
        s = spv_render_fast(ctx, frame, g, nfast, imgs);
    free(g);
    free(imgs);
    return s;
}

sp_status sp_view_sweep(sp_context *ctx, const sp_display *d, const float *frame,
                        const sp_view_opts *base, sp_sweep_kind kind, double from, double to,
                        int n, sp_view_image *out)
{
    if (n < 1 || n > 10000)
        return sp_fail(ctx, SP_ERR_INVALID, "view: sweep of %d frames (1..10000)", n);
    for (int i = 0; i < n; i++)
        memset(&out[i], 0, sizeof out[i]);
    if (kind != SP_SWEEP_EYE && kind != SP_SWEEP_FOCUS)
        return sp_fail(ctx, SP_ERR_INVALID, "view: unknown sweep kind");
    if (!frame)
        return sp_fail(ctx, SP_ERR_INVALID, "view: no fringe frame");
    int cols;
    sp_status s = sweep_columns(ctx, d, base, kind, from, to, n, &cols);
    if (s)
        return s;
    if (ctx->backend == SP_BACKEND_REFERENCE)
        return sweep_one_by_one(ctx, d, frame, base, kind, from, to, n, cols, out);
    return sweep_shared(ctx, d, frame, base, kind, from, to, n, cols, out);
}
