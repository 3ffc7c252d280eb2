/*
 * cmd_bench_view.c -- the view part of `scanplane bench`: one eye view and
 * the 7-eye sweep that `render` makes per frame, with the fast path (line
 * spectra shared across the eyes, the eye's sum as an FFT convolution) and
 * with the reference (direct) path, on one thread, in this process:
 *   - the cost of a sweep of 7 in single views (fast sweep / fast view),
 *   - the same against the direct single view and against the direct
 *     per-eye sweep (the gain of the sharing),
 *   - the largest difference between the fast and the direct images.
 * Times are thread CPU seconds, best of repeats (one view and the sweep
 * alternating: 7 pairs, 3 with --quick), so that other processes on a
 * shared machine count less; the ratios are what to read.
 */
#include "cli/cli.h"
#include "scanplane/view.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* A frame with a few points per line (the view's cost does not depend on
 * what the fringe holds, only on the display and the eye). */
static float *bench_frame(sp_context *ctx, const sp_display *d)
{
    sp_pointset ps;
    if (sp_pointset_init(&ps, d->scanplanes))
        return NULL;
    for (int j = 0; j < d->scanplanes; j++)
        for (int i = 0; i < 8; i++) {
            sp_emitter e = sp_emitter_make(-10.0 + 2.7 * i, -20.0 - 4.0 * ((i * 5 + j) % 9),
                                           1.0, 0.37 * (i + j));
            if (sp_pointset_add(&ps, j, &e))
                break;
        }
    float *f = malloc(sizeof(float) * (size_t)d->scanplanes * d->samples);
    if (f && sp_fringe_frame(ctx, d, &ps, f)) {
        free(f);
        f = NULL;
    }
    sp_pointset_free(&ps);
    return f;
}

typedef struct view_run {
    sp_context *ctx;
    const sp_display *d;
    const float *frame;
    sp_view_opts o;
    double lo, hi;
    int n; /* 1: a single view at the zone centre; else a sweep */
    sp_view_image ims[7];
} view_run;

static void run_free(view_run *r)
{
    for (int i = 0; i < 7; i++)
        sp_view_image_free(&r->ims[i]);
}

/* One run of r with backend b; *best is lowered to its CPU seconds.  The
 * images are kept until the next run. */
static int run_once(view_run *r, sp_backend b, double *best)
{
    sp_backend keep = r->ctx->backend;
    r->ctx->backend = b;
    run_free(r);
    double t = cpu_s();
    int rc;
    if (r->n == 1) {
        sp_view_opts o = r->o;
        o.eye_x_mm = 0.5 * (r->lo + r->hi);
        rc = sp_view_render(r->ctx, r->d, r->frame, &o, &r->ims[0]) != SP_OK;
    } else {
        rc = sp_view_sweep(r->ctx, r->d, r->frame, &r->o, SP_SWEEP_EYE, r->lo, r->hi, r->n,
                           r->ims) != SP_OK;
    }
    t = cpu_s() - t;
    *best = t < *best ? t : *best;
    r->ctx->backend = keep;
    return rc;
}

/* Best CPU seconds of `reps` runs of a and of b, alternating a and b so
 * that a slow spell of a shared machine weighs on both alike (the ratio
 * of the two is the figure). */
static int time_pair(view_run *a, view_run *b, sp_backend be, int reps, double *ta,
                     double *tb)
{
    *ta = *tb = INFINITY;
    int rc = 0;
    for (int k = 0; !rc && k < reps; k++)
        rc = run_once(a, be, ta) || run_once(b, be, tb);
    return rc;
}

static double max_rel_diff(const view_run *a, const view_run *b)
{
    double m = 0, d = 0;
    for (int i = 0; i < a->n; i++)
        for (size_t q = 0; q < (size_t)a->ims[i].rows * a->ims[i].cols; q++) {
            m = fmax(m, b->ims[i].data[q]);
            d = fmax(d, fabs(a->ims[i].data[q] - b->ims[i].data[q]));
        }
    return m > 0 ? d / m : d;
}

int sp_bench_view(sp_context *ctx0, const sp_display *d0, int quick)
{
    sp_context ctx = *ctx0;
    ctx.threads = 1;
    ctx.progress = NULL;
    sp_display d = *d0;
    if (quick && d.scanplanes > 8)
        d.scanplanes = 8; /* the ratios do not depend on the line count */
    float *frame = bench_frame(&ctx, &d);
    if (!frame)
        return sp_cli_error(&ctx);
    view_run one_f;
    memset(&one_f, 0, sizeof one_f);
    one_f.ctx = &ctx;
    one_f.d = &d;
    one_f.frame = frame;
    one_f.n = 1;
    sp_view_opts_default(&one_f.o);
    one_f.o.focus_mm = -36.0;
    int rc = sp_view_zone(&ctx, &d, 0.0, one_f.o.pupil_mm, &one_f.lo, &one_f.hi) != SP_OK;
    view_run one_r = one_f, sw_f = one_f, sw_r = one_f;
    sw_f.n = sw_r.n = 7;
    int reps = quick ? 3 : 7;
    double t1f = 0, t1r = INFINITY, t7f = 0, t7r = INFINITY;
    rc = rc || time_pair(&one_f, &sw_f, SP_BACKEND_FAST, reps, &t1f, &t7f);
    for (int k = 0; !rc && k < (quick ? 1 : 2); k++)
        rc = run_once(&one_r, SP_BACKEND_REFERENCE, &t1r) ||
             run_once(&sw_r, SP_BACKEND_REFERENCE, &t7r);
    if (rc) {
        sp_cli_error(&ctx);
    } else {
        const sp_view_image *im = &one_f.ims[0];
        printf("view benchmark: %d scanplanes x %d samples, eye at %g mm, focus %g mm, "
               "pupil %g mm: %d columns, %d pupil samples (thread CPU time, 1 thread, "
               "best of %d alternating runs)\n", d.scanplanes, d.samples, im->eye_z_mm,
               im->focus_mm, im->pupil_mm, im->cols, im->pupil_samples, reps);
        printf("  one view:   fast %8.1f ms   reference (direct) %8.1f ms   ratio %5.2f\n",
               1e3 * t1f, 1e3 * t1r, t1r / t1f);
        printf("  7-eye sweep: fast %7.1f ms   reference (per eye)  %7.1f ms   ratio %5.2f\n",
               1e3 * t7f, 1e3 * t7r, t7r / t7f);
        printf("  sweep of 7 / one view, fast path:                 %5.2f views\n",
               t7f / t1f);
        printf("  sweep of 7 (fast) / one view (reference):         %5.2f views\n",
               t7f / t1r);
        printf("  fast vs reference, largest difference / image max: view %.2g, "
               "sweep %.2g\n", max_rel_diff(&one_f, &one_r), max_rel_diff(&sw_f, &sw_r));
    }
    run_free(&one_f);
    run_free(&one_r);
    run_free(&sw_f);
    run_free(&sw_r);
    free(frame);
    return rc;
}
