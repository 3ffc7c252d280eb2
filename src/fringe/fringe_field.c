/*
 * fringe_field.c -- the object field before interference, for other
 * holography tools:
 *     U(x_i) = sum_e a_e(x_i) g(r) exp(+i (k r + phi_e)),   r = |(x_i - x_e, z_e)|,
 * the field of the points at the hologram's samples (time dependence
 * exp(-i w t), as everywhere in scanplane), each point summed over the same
 * samples as the fringe (its contribution range -- the display's Nyquist
 * interval, which depends on the reference angle -- intersected with its
 * visible regions), facets included.
 *
 * Method: the backends accumulate the engine's sum with the reference folded
 * in, V(x_i) = U(x_i) exp(-i k x_i sin(theta)) (fringe_internal.h), in
 * complex form (as for intensity = full); this file multiplies each sample
 * by exp(+i k x_i sin(theta)) in double (libm sin/cos of the exact phase
 * k x_i sin(theta), ~1e6 rad at most: error ~1e-10 rad), so U is exact to
 * the backend's accuracy (reference: double; fast: relative RMS ~1e-6, the
 * same bounds as the fringe).  Then the bipolar fringe is
 * 2 A_R Re(U exp(-i k x sin(theta))), tested.
 */
#include "fringe/fringe.h"
#include "fringe/fringe_internal.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

static sp_status check_inputs(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                              const void *out)
{
    sp_status st = sp_display_validate(ctx, d);
    if (st)
        return st;
    if (!ps || !out || ps->nlines < 0 || (ps->nlines > 0 && !ps->lines))
        return sp_fail(ctx, SP_ERR_INVALID, "field: NULL or malformed point set / output");
    if (ps->nlines > d->scanplanes)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "field: the point set has %d scanplanes but the display only %d "
                       "(scanplanes key)", ps->nlines, d->scanplanes);
    for (int j = 0; j < ps->nlines; j++)
        if ((st = sp_fringe_check_line(ctx, d, &ps->lines[j], j)))
            return st;
    return SP_OK;
}

/* U at sample i from w's complex accumulators: V exp(+i k x_i sin(theta)). */
static void field_at(const fr_setup *s, const fr_work *w, sp_backend backend, int i,
                     double *re, double *im)
{
    double vr = backend == SP_BACKEND_REFERENCE ? w->dre[i] : w->fre[i];
    double vi = backend == SP_BACKEND_REFERENCE ? w->dim[i] : w->fim[i];
    if (s->sin_theta == 0.0) {
        *re = vr;
        *im = vi;
        return;
    }
    double ph = s->k * fr_sample_x(s, i) * s->sin_theta, c = cos(ph), sn = sin(ph);
    *re = vr * c - vi * sn;
    *im = vr * sn + vi * c;
}

static sp_status not_finite(sp_context *ctx, int row, int i)
{
    char where[48] = "";
    if (row >= 0)
        snprintf(where, sizeof where, "scanplane %d, ", row);
    return sp_fail(ctx, SP_ERR_RANGE,
                   "field: %ssample %d: the field is not finite: an amplitude too large or "
                   "a point too close to the hologram (z near 0)", where, i);
}

sp_status sp_fringe_field_line(sp_context *ctx, const sp_display *d, const sp_line *line,
                               sp_backend backend, double *re, double *im)
{
    if (!line || !re || !im)
        return sp_fail(ctx, SP_ERR_INVALID, "field: NULL line or output");
    sp_pointset one = {1, (sp_line *)line};
    sp_status st = check_inputs(ctx, d, &one, re);
    if (st)
        return st;
    fr_setup s;
    fr_work w;
    fr_setup_init(&s, d);
    s.full = 1; /* the imaginary part too */
    if (fr_work_init(&w, d->samples, backend, 1, 1, NULL))
        return sp_fail(ctx, SP_ERR_NOMEM, "field: no memory for a %d-sample line",
                       d->samples);
    fr_accumulate_line(&s, line, backend, &w);
    for (int i = 0; i < d->samples; i++)
        field_at(&s, &w, backend, i, &re[i], &im[i]);
    fr_work_free(&w);
    for (int i = 0; i < d->samples; i++)
        if (!isfinite(re[i]) || !isfinite(im[i]))
            return not_finite(ctx, -1, i);
    return SP_OK;
}

/* Rows j0 .. j0 + nrows - 1 of the field into field[2 ((j - j0) samples
 * + i) + 0/1]; only their lines are checked (the whole frame: 0,
 * d->scanplanes). */
static sp_status field_rows(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                            int j0, int nrows, float *field)
{
    sp_status st = sp_display_validate(ctx, d);
    if (st)
        return st;
    if (j0 < 0 || nrows < 1 || j0 > d->scanplanes - nrows)
        return sp_fail(ctx, SP_ERR_INVALID, "field: rows %d..%d are not rows of the "
                       "display's %d scanplanes", j0, j0 + nrows - 1, d->scanplanes);
    sp_pointset band = {0, NULL};
    if (ps && ps->nlines > j0 && ps->lines) {
        band.nlines = ps->nlines - j0 < nrows ? ps->nlines - j0 : nrows;
        band.lines = ps->lines + j0;
    }
    if (!ps || ps->nlines > d->scanplanes)
        return check_inputs(ctx, d, ps, field);
    if ((st = check_inputs(ctx, d, &band, field)))
        return st;
    ps = &band; /* line j of the band is row j0 + j */
    fr_setup s;
    fr_setup_init(&s, d);
    s.full = 1;
    int rows = nrows, nthreads = sp_context_threads(ctx), nomem = 0, done = 0;
    if (nthreads > rows)
        nthreads = rows;
    sp_backend backend = ctx->backend;
    static const sp_line empty = {0, 0, NULL, NULL};
    sp_progress(ctx, "field", 0.0);
#pragma omp parallel num_threads(nthreads) shared(nomem, done)
    {
        fr_work w;
        int ok = fr_work_init(&w, d->samples, backend, 1, 1, NULL) == SP_OK;
        if (!ok) {
#pragma omp atomic write
            nomem = 1;
        }
#pragma omp for schedule(dynamic, 1)
        for (int j = 0; j < rows; j++) {
            if (ok) {
                fr_accumulate_line(&s, j < ps->nlines ? &ps->lines[j] : &empty, backend, &w);
                float *row = field + 2 * (size_t)j * (size_t)d->samples;
                for (int i = 0; i < d->samples; i++) {
                    double re, im;
                    field_at(&s, &w, backend, i, &re, &im);
                    row[2 * i] = (float)re;
                    row[2 * i + 1] = (float)im;
                }
            }
            int now;
#pragma omp atomic capture
            now = ++done;
            if (omp_get_thread_num() == 0)
                sp_progress(ctx, "field", (double)now / rows);
        }
        fr_work_free(&w);
    }
    if (nomem)
        return sp_fail(ctx, SP_ERR_NOMEM, "field: no memory for per-thread line scratch "
                       "(%d samples)", d->samples);
    for (int j = 0; j < rows; j++) {
        const float *row = field + 2 * (size_t)j * (size_t)d->samples;
        for (int i = 0; i < 2 * d->samples; i++)
            if (!isfinite(row[i]))
                return not_finite(ctx, j0 + j, i / 2);
    }
    sp_progress(ctx, "field", 1.0);
    return SP_OK;
}

sp_status sp_fringe_field_frame(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                                float *field)
{
    if (!d)
        return sp_fail(ctx, SP_ERR_INVALID, "field: no display");
    return field_rows(ctx, d, ps, 0, d->scanplanes, field);
}

sp_status sp_fringe_field_rows(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                               int j0, int nrows, float *field)
{
    if (!d)
        return sp_fail(ctx, SP_ERR_INVALID, "field: no display");
    return field_rows(ctx, d, ps, j0, nrows, field);
}
