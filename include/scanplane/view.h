/*
 * view.h -- fringe frame (float32, rows = scanplanes, row 0 = top) + its
 * display -> what an eye in the view zone sees: one image row per scanplane,
 * columns = points x_f (mm) across the plane z = focus_mm the eye focuses on,
 * values = retinal intensity (relative units, linear).
 *
 * Model (docs/view.md): each line is illuminated by the reference wave
 * R = A_R exp(+i k x sin theta), the light is propagated to the pupil plane
 * z = eye_z_mm by the exact angular spectrum (kz = sqrt(k^2 - kx^2), no
 * paraxial step), and the eye (pupil of diameter pupil_mm centred at
 * eye_x_mm, a lens imaging z = focus_mm onto the retina) forms
 *     I(x_f) = | sum over pupil p of U(p) exp(-i k |p - x_f|) dp |^2
 * with exact distances.  The twin image, the zero order and aliased light
 * are kept unless virtual_only is set.
 */
#ifndef SCANPLANE_VIEW_H
#define SCANPLANE_VIEW_H

#include "../scanplane.h"

SP_BEGIN_DECLS

typedef struct sp_view_opts {
    double eye_x_mm;   /* pupil centre x (default 0)                        */
    double eye_z_mm;   /* pupil plane z (> 0); <= 0: display viewer distance */
    double focus_mm;   /* z of the plane imaged on the retina (default 0, the
                          hologram plane; scene points have z < 0)           */
    double pupil_mm;   /* pupil diameter (default 3)                        */
    int columns;       /* image columns; 0: auto, 3 per resolution element
                          lambda (eye_z - focus) / pupil                     */
    double x_min_mm;   /* focus-plane span of the columns; x_min == x_max:  */
    double x_max_mm;   /* auto (the hologram as seen from the pupil centre,
                          widened by the defocus blur of its edges)          */
    int virtual_only;  /* 1: keep only fringe frequencies
                          16 / (samples pitch) < f < 1 / (2 pitch), i.e.
                          light diffracted to sin(alpha) > sin(theta): the
                          virtual-image term when the fringe obeys the
                          single-sideband Nyquist policy; the small guard
                          band removes the aperture-limited zero order
                          (docs/view.md).  0: keep all the light (twin,
                          zero order, aliases).  SP_VIEW_AUTO (the
                          default): 1 when the display is single-sideband
                          (the filter then leaves the image alone), 0 for
                          the seed's rule (where it cannot separate them) */
} sp_view_opts;

#define SP_VIEW_AUTO (-1)

/* eye (0, viewer distance), focus 0, pupil 3 mm, auto columns and span,
 * virtual_only SP_VIEW_AUTO. */
void sp_view_opts_default(sp_view_opts *o);

/* One eye image plus its scale. */
typedef struct sp_view_image {
    int rows, cols;      /* rows = scanplanes                               */
    float *data;         /* rows x cols intensity, row 0 = top scanplane;
                            malloc'd by the library, freed by
                            sp_view_image_free                              */
    double x_min_mm;     /* column c is centred at                          */
    double x_max_mm;     /*   x_min + (c + 0.5) (x_max - x_min) / cols      */
    double focus_mm, eye_x_mm, eye_z_mm, pupil_mm;
    int virtual_only;    /* the filter as applied (0 or 1; AUTO resolved)   */
    int pupil_samples;   /* sampling used (for the record)                  */
    double pupil_step_mm;
    double band_lo, band_hi; /* direction sines propagated to the pupil     */
    int twin_visible;    /* 1 when the twin image reaches this eye: always
                            for a seed-rule fringe (its twin shares the
                            image's band, filtered or not); for a
                            single-sideband one when unfiltered and the
                            twin's directions [sin theta - lambda/(2 pitch),
                            sin theta] meet those from the hologram to the
                            pupil                                           */
} sp_view_image;

/* Frees im->data and zeroes *im; accepts NULL or a zeroed struct. */
void sp_view_image_free(sp_view_image *im);

/*
 * Render one eye view of `frame` (d->scanplanes x d->samples floats, as
 * written by sp_fringe_frame) into *out (overwritten; the caller frees it
 * with sp_view_image_free, also after an error).  Parallel over lines with
 * ctx->threads threads; reports progress as stage "view".
 */
sp_status sp_view_render(sp_context *ctx, const sp_display *d,
                         const float *frame, const sp_view_opts *o,
                         sp_view_image *out);

/*
 * The field U(p) on the pupil for one line (d->samples floats): n samples at
 * p_q = *p0 + q * *dp, interleaved (re, im) in *field, malloc'd by the call
 * and freed by the caller.  Same normalisation as the Rayleigh-Sommerfeld
 * integral over the illuminated line (samples weighted by the pitch).
 * For tests and diagnostics.
 */
sp_status sp_view_pupil_field(sp_context *ctx, const sp_display *d,
                              const float *line, const sp_view_opts *o,
                              double *p0, double *dp, int *n, double **field);

/*
 * The view zone at distance eye_z (<= 0: viewer distance): the pupil
 * centres x for which the pupil lies inside the cone of directions the
 * display's Nyquist band can send light into (seen from the hologram
 * centre).  Returns SP_ERR_RANGE when the pupil does not fit.
 */
sp_status sp_view_zone(sp_context *ctx, const sp_display *d, double eye_z_mm,
                       double pupil_mm, double *x_lo, double *x_hi);

typedef enum sp_sweep_kind {
    SP_SWEEP_EYE = 0, /* eye_x from `from` to `to`                          */
    SP_SWEEP_FOCUS    /* focus_mm from `from` to `to`                       */
} sp_sweep_kind;

/*
 * n views (n >= 1) of one frame, the swept quantity evenly spaced over
 * [from, to] (n == 1: from).  All frames get the same column count (the
 * largest auto count when base->columns is 0) so they can be animated.
 * out[0..n-1] are overwritten; free each with sp_view_image_free, also
 * after an error.
 */
sp_status sp_view_sweep(sp_context *ctx, const sp_display *d,
                        const float *frame, const sp_view_opts *base,
                        sp_sweep_kind kind, double from, double to, int n,
                        sp_view_image *out);

/* ---------------------------------------------------------------- */
/* Output (view_write.c; needs the io stage)                         */
/* ---------------------------------------------------------------- */

/* Vertical repeat so that one row spans as much focus-plane height as
 * `repeat` columns span width: the scanplane spacing magnified by
 * (eye_z - focus) / eye_z, over the column spacing; in [1, 64]. */
int sp_view_row_repeat(const sp_display *d, const sp_view_image *im);

/*
 * Tone mapping of the 8-bit outputs: grey = (I / white)^(1/gamma), clipped
 * to [0, 1].  The default ("auto", docs/view.md "Tone"): white = the 99th
 * percentile of the intensities above 1/1000 of the largest (the lit
 * pixels: one bright speckle or glint does not darken the rest) and gamma
 * 2.2, so the object shows; a few percent of its brightest speckle clip.
 * The old linear mapping is white = the maximum, gamma 1.
 */
#define SP_VIEW_WHITE_AUTO (-1.0)     /* scale argument: the auto white    */
#define SP_VIEW_GAMMA_AUTO 2.2        /* gamma of the auto tone            */
#define SP_VIEW_WHITE_PERCENTILE 99.0 /* of the lit pixels                 */
#define SP_VIEW_LIT_FRACTION 1e-3     /* lit: above this share of the max   */

/* The auto white over n images (one scale for a whole sweep, so that
 * brightness compares); 0 for all-black images. */
double sp_view_auto_white(const sp_view_image *ims, int n);

/*
 * Write im to path by extension: .npy (float32 rows x cols, as computed) or
 * .png (8-bit, (intensity / scale)^(1/gamma), rows repeated by
 * sp_view_row_repeat); scale SP_VIEW_WHITE_AUTO (any negative value) means
 * sp_view_auto_white, 0 the image maximum (linear).  Both also write
 * the sidecar <stem>.json (scale, source, display; see docs/view.md).
 * Atomic: nothing that looks complete is left on failure.
 */
sp_status sp_view_write(sp_context *ctx, const sp_display *d,
                        const sp_view_image *im, const char *path,
                        double scale, double gamma, const char *source);

/*
 * An animated GIF (looping, NETSCAPE2.0) of n images of equal size, 8-bit
 * grey, one common scale (SP_VIEW_WHITE_AUTO: the auto white over all
 * frames; 0: the largest maximum) and gamma, each frame shown delay_cs
 * hundredths of a second.  Atomic.
 */
sp_status sp_view_write_gif(sp_context *ctx, const sp_display *d,
                            const sp_view_image *ims, int n, const char *path,
                            double scale, double gamma, int delay_cs);

SP_END_DECLS
#endif
