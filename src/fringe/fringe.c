/*
 * fringe.c -- the fringe driver: validation, sample runs, intensity, and the
 * parallel frame loop.  The backends only accumulate the object sum
 *     U(x_i) = sum_e a_e(x_i) g(r) exp(i (k r + phi - k x_i sin(theta))),
 *     r = sqrt((x_i - x_e)^2 + z_e^2),  g = r^alpha (alpha = -1, -1/2, 0),
 * over each emitter's runs (Nyquist interval ∩ hologram ∩ visible regions;
 * sample i is inside [lo, hi] when lo <= x_i <= hi).  The intensity is then
 *     bipolar: I = 2 A_R Re(U)                    (= sum of 2 Re(O R*))
 *     full:    I = |U|^2 + A_R^2 + 2 A_R Re(U)    (= |O + R|^2, since
 *              O R* = A_R U and |O| = |U| for a plane reference wave).
 * Reference: scanplane.h conventions; seed chapter 3 (the point-source sum
 * restricted to the anti-aliasing interval).
 */
#include "fringe/fringe.h"
#include "fringe/fringe_internal.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

void fr_setup_init(fr_setup *s, const sp_display *d)
{
    s->samples = d->samples;
    s->pitch = d->pitch_mm;
    s->k = sp_display_k(d);
    s->sin_theta = sin(d->reference_angle_deg * M_PI / 180.0);
    s->alpha = d->falloff == SP_FALLOFF_INVERSE_R        ? -1.0
               : d->falloff == SP_FALLOFF_INVERSE_SQRT_R ? -0.5
                                                         : 0.0;
    s->full = d->intensity == SP_INTENSITY_FULL;
    s->fast_isa = -1;
    s->fast_kernel = FR_KERNEL_RECURRENCE;
    s->d = d;
}

/* ------------------------------------------------------------------ */
/* Sample runs                                                          */
/* ------------------------------------------------------------------ */

/* Smallest i in [0, N] with x_i >= a (N when none). */
static int first_sample_at_or_after(const fr_setup *s, double a)
{
    double c = 0.5 * (s->samples - 1), f = a / s->pitch + c;
    int i = f <= 0 ? 0 : f >= s->samples ? s->samples : (int)ceil(f);
    while (i > 0 && fr_sample_x(s, i - 1) >= a)
        i--;
    while (i < s->samples && fr_sample_x(s, i) < a)
        i++;
    return i;
}

/* Largest i in [-1, N-1] with x_i <= b (-1 when none). */
static int last_sample_at_or_before(const fr_setup *s, double b)
{
    double c = 0.5 * (s->samples - 1), f = b / s->pitch + c;
    int i = f < 0 ? -1 : f >= s->samples - 1 ? s->samples - 1 : (int)floor(f);
    while (i < s->samples - 1 && fr_sample_x(s, i + 1) <= b)
        i++;
    while (i >= 0 && fr_sample_x(s, i) > b)
        i--;
    return i;
}

int fr_runs_begin(fr_runs *it, const fr_setup *s, const sp_emitter *e)
{
    if (e->kind != SP_EMIT_POINT) { /* facets: fringe_facet.c */
        it->x_lo = 1.0;
        it->x_hi = 0.0;
        return 0;
    }
    return fr_runs_begin_any(it, s, e);
}

int fr_runs_begin_any(fr_runs *it, const fr_setup *s, const sp_emitter *e)
{
    it->s = s;
    it->e = e;
    it->next_region = 0;
    it->last = -1;
    it->x_lo = 1.0;
    it->x_hi = 0.0;
    if (e->nregions == 0 || !sp_emitter_range(s->d, e, &it->x_lo, &it->x_hi)) {
        it->x_lo = 1.0;
        it->x_hi = 0.0;
        return 0;
    }
    return 1;
}

/* The sample interval of [a, b] ∩ [x_lo, x_hi]; 0 when it holds no sample. */
static int interval_run(const fr_runs *it, double a, double b, int *i0, int *n)
{
    if (a < it->x_lo)
        a = it->x_lo;
    if (b > it->x_hi)
        b = it->x_hi;
    if (!(a <= b))
        return 0;
    int first = first_sample_at_or_after(it->s, a);
    int last = last_sample_at_or_before(it->s, b);
    if (last < first)
        return 0;
    *i0 = first;
    *n = last - first + 1;
    return 1;
}

int fr_runs_next(fr_runs *it, int *i0, int *n)
{
    const sp_emitter *e = it->e;
    if (!(it->x_hi >= it->x_lo))
        return 0;
    if (e->nregions < 0) {
        if (it->next_region++ > 0)
            return 0;
        return interval_run(it, it->x_lo, it->x_hi, i0, n);
    }
    while (it->next_region < e->nregions) {
        const sp_extent *r = &e->regions[it->next_region++];
        if (!interval_run(it, r->start, r->end, i0, n))
            continue;
        /* Touching regions may share their end sample: count it once. */
        if (*i0 <= it->last) {
            *n -= it->last + 1 - *i0;
            *i0 = it->last + 1;
        }
        if (*n <= 0)
            continue;
        it->last = *i0 + *n - 1;
        return 1;
    }
    return 0;
}

double fr_linear_amplitude(const sp_emitter *e, double x_lo, double x_hi,
                           double x)
{
    double w = x_hi > x_lo ? (x - x_lo) / (x_hi - x_lo) : 0.0;
    return e->amplitude + (e->amp.a_end - e->amplitude) * w;
}

/* ------------------------------------------------------------------ */
/* Scratch                                                              */
/* ------------------------------------------------------------------ */

static int alloc_into(void **p, size_t bytes)
{
    *p = malloc(bytes);
    return *p != NULL;
}

/* The fast backend's buffers start on a 64-byte line (FR_ALIGN floats), so
 * that its W-lane steps, laid on a grid of multiples of W samples, never
 * split a cache line. */
static int alloc_aligned_into(void **p, size_t bytes)
{
    size_t line = FR_ALIGN * sizeof(float);
    *p = aligned_alloc(line, (bytes + line - 1) / line * line);
    return *p != NULL;
}

sp_status fr_work_init(fr_work *w, int samples, sp_backend backend, int full,
                       int custom, double *lend_dre)
{
    memset(w, 0, sizeof *w);
    size_t n = samples > 0 ? (size_t)samples : 1;
    size_t nf = n + FR_PAD; /* fast buffers: see FR_PAD */
    int ok = 1;
    w->samples = samples;
    if (backend == SP_BACKEND_REFERENCE) {
        w->dre = lend_dre;
        if (!lend_dre) {
            ok &= alloc_into((void **)&w->dre, n * sizeof *w->dre);
            w->own_dre = 1;
        }
        if (full)
            ok &= alloc_into((void **)&w->dim, n * sizeof *w->dim);
    } else {
        ok &= alloc_aligned_into((void **)&w->fre, nf * sizeof *w->fre);
        if (full)
            ok &= alloc_aligned_into((void **)&w->fim, nf * sizeof *w->fim);
    }
    if (custom)
        ok &= alloc_aligned_into((void **)&w->amp, nf * sizeof *w->amp);
    if (!ok) {
        fr_work_free(w);
        return SP_ERR_NOMEM;
    }
    return SP_OK;
}

void fr_work_free(fr_work *w)
{
    if (!w)
        return;
    if (w->own_dre)
        free(w->dre);
    free(w->dim);
    free(w->fre);
    free(w->fim);
    free(w->amp);
    memset(w, 0, sizeof *w);
}

/* 1 when some emitter of the lines needs a per-sample amplitude buffer:
 * a custom function, knots, or a linear amplitude (the recurrence kernel
 * fills those per sample). */
static int any_custom(const sp_line *lines, int nlines)
{
    for (int j = 0; j < nlines; j++)
        for (int i = 0; i < lines[j].count; i++) {
            sp_amp_kind k = lines[j].pts[i].amp.kind;
            if (k == SP_AMP_CUSTOM || k == SP_AMP_KNOTS || k == SP_AMP_LINEAR)
                return 1;
        }
    return 0;
}

/* ------------------------------------------------------------------ */
/* Validation                                                           */
/* ------------------------------------------------------------------ */

static int all_finite(const sp_emitter *e)
{
    return isfinite(e->x) && isfinite(e->z) && isfinite(e->amplitude) &&
           isfinite(e->phase) &&
           (e->amp.kind != SP_AMP_LINEAR || isfinite(e->amp.a_end)) &&
           (e->kind != SP_EMIT_FACET ||
            (isfinite(e->x2) && isfinite(e->z2) && isfinite(e->tilt)));
}

static sp_status check_regions(sp_context *ctx, const sp_emitter *e,
                               const char *where, int idx)
{
    if (e->nregions < -1)
        return sp_fail(ctx, SP_ERR_INVALID, "%semitter %d: nregions = %d (must be >= -1)",
                       where, idx, e->nregions);
    if (e->nregions > 0 && !e->regions)
        return sp_fail(ctx, SP_ERR_INVALID, "%semitter %d: %d regions but no region array",
                       where, idx, e->nregions);
    for (int r = 0; r < e->nregions; r++) {
        const sp_extent *v = &e->regions[r];
        if (!isfinite(v->start) || !isfinite(v->end) || v->start > v->end)
            return sp_fail(ctx, SP_ERR_RANGE,
                           "%semitter %d: visible region %d [%g, %g] mm is not a finite "
                           "interval with start <= end", where, idx, r, v->start, v->end);
        if (r > 0 && v->start < e->regions[r - 1].end)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "%semitter %d: visible regions %d and %d overlap or are not "
                           "sorted by x", where, idx, r - 1, r);
    }
    return SP_OK;
}

/* The phase k r must stay well inside double precision and the fast
 * backend's exact reduction (|t| < 2^29 multiples of pi): k (|x| + |z|)
 * <= 1e9 rad, i.e. points within ~100 m of the hologram at 633 nm. */
static const double MAX_PHASE = 1e9;

static int phase_ok(double k, const sp_emitter *e)
{
    return k * (fabs(e->x) + fabs(e->z)) <= MAX_PHASE &&
           (e->kind != SP_EMIT_FACET || k * (fabs(e->x2) + fabs(e->z2)) <= MAX_PHASE);
}

/* A facet's own checks (docs/facet.md): end 2 behind the hologram, a
 * constant amplitude, a known kind. */
static sp_status check_kind(sp_context *ctx, const sp_emitter *e, const char *where, int i)
{
    if (e->kind == SP_EMIT_POINT)
        return SP_OK;
    if (e->kind != SP_EMIT_FACET)
        return sp_fail(ctx, SP_ERR_INVALID, "%semitter %d: unknown emitter kind %d", where,
                       i, (int)e->kind);
    if (!(e->z2 < 0))
        return sp_fail(ctx, SP_ERR_RANGE,
                       "%semitter %d: facet end 2 at (x, z) = (%g, %g) mm is not behind the "
                       "hologram (z must be < 0)", where, i, e->x2, e->z2);
    if (e->amp.kind != SP_AMP_CONSTANT)
        return sp_fail(ctx, SP_ERR_UNSUPPORTED,
                       "%semitter %d: a facet takes a constant amplitude (its total E0), not "
                       "an amplitude function", where, i);
    return SP_OK;
}

/* Knots (SP_AMP_KNOTS): at least two, finite. */
static sp_status check_knots(sp_context *ctx, const sp_emitter *e, const char *where, int i)
{
    if (e->amp.nknots < 2 || !e->amp.knots)
        return sp_fail(ctx, SP_ERR_INVALID, "%semitter %d: a knotted amplitude needs at least "
                       "2 knots (has %d%s)", where, i, e->amp.nknots,
                       e->amp.knots ? "" : ", no knot array");
    for (int k = 0; k < e->amp.nknots; k++)
        if (!isfinite(e->amp.knots[k]))
            return sp_fail(ctx, SP_ERR_RANGE, "%semitter %d: knot %d of the amplitude is not "
                           "finite (%g)", where, i, k, e->amp.knots[k]);
    return SP_OK;
}

sp_status sp_fringe_check_line(sp_context *ctx, const sp_display *d,
                               const sp_line *line, int row)
{
    double k = sp_display_k(d);
    char where[48] = "";
    if (row >= 0)
        snprintf(where, sizeof where, "scanplane %d, ", row);
    if (line->count < 0 || (line->count > 0 && !line->pts))
        return sp_fail(ctx, SP_ERR_INVALID, "%sline: malformed emitter list", where);
    for (int i = 0; i < line->count; i++) {
        const sp_emitter *e = &line->pts[i];
        if (!all_finite(e))
            return sp_fail(ctx, SP_ERR_RANGE,
                           "%semitter %d: non-finite position, amplitude, phase, facet end or tilt "
                           "(x = %g, z = %g, a = %g, phase = %g)",
                           where, i, e->x, e->z, e->amplitude, e->phase);
        if (!(e->z < 0))
            return sp_fail(ctx, SP_ERR_RANGE,
                           "%semitter %d at x = %g mm: z = %g mm is not behind the "
                           "hologram (z must be < 0; real-image points are not supported)",
                           where, i, e->x, e->z);
        if (!phase_ok(k, e))
            return sp_fail(ctx, SP_ERR_RANGE,
                           "%semitter %d at (x, z) = (%g, %g) mm: too far from the "
                           "hologram (k (|x| + |z|) > %g rad cannot be computed "
                           "accurately)", where, i, e->x, e->z, MAX_PHASE);
        sp_status sk = check_kind(ctx, e, where, i);
        if (sk)
            return sk;
        if (e->amp.kind == SP_AMP_CUSTOM && !e->amp.fill)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "%semitter %d: custom amplitude without a fill function", where, i);
        if (e->amp.kind == SP_AMP_KNOTS) {
            sp_status sk2 = check_knots(ctx, e, where, i);
            if (sk2)
                return sk2;
        }
        if (e->amp.kind != SP_AMP_CONSTANT && e->amp.kind != SP_AMP_LINEAR &&
            e->amp.kind != SP_AMP_CUSTOM && e->amp.kind != SP_AMP_KNOTS)
            return sp_fail(ctx, SP_ERR_INVALID, "%semitter %d: unknown amplitude kind %d",
                           where, i, (int)e->amp.kind);
        sp_status st = check_regions(ctx, e, where, i);
        if (st)
            return st;
    }
    return SP_OK;
}

size_t sp_fringe_line_updates(const sp_display *d, const sp_line *line)
{
    fr_setup s;
    fr_setup_init(&s, d);
    size_t total = 0;
    for (int i = 0; i < line->count; i++) {
        const sp_emitter *e = &line->pts[i];
        fr_runs it;
        int i0, n;
        if (!all_finite(e) || !(e->z < 0) || !phase_ok(s.k, e) ||
            !fr_runs_begin_any(&it, &s, e))
            continue;
        while (fr_runs_next(&it, &i0, &n))
            total += (size_t)n;
    }
    return total;
}

/* ------------------------------------------------------------------ */
/* One line                                                             */
/* ------------------------------------------------------------------ */

/* Accumulate U for `line` with the chosen backend into w's accumulators
 * (zeroed first). */
void fr_accumulate_line(const fr_setup *s, const sp_line *line,
                            sp_backend backend, fr_work *w)
{
    size_t n = (size_t)s->samples;
    if (backend == SP_BACKEND_REFERENCE) {
        memset(w->dre, 0, n * sizeof *w->dre);
        if (s->full)
            memset(w->dim, 0, n * sizeof *w->dim);
        fr_accumulate_reference(s, line, w);
        fr_accumulate_facets_reference(s, line, w);
    } else {
        memset(w->fre, 0, (n + FR_PAD) * sizeof *w->fre);
        if (s->full)
            memset(w->fim, 0, (n + FR_PAD) * sizeof *w->fim);
        fr_accumulate_fast(s, line, w);
        fr_accumulate_facets_fast(s, line, w);
    }
}

/* I from U (see the file comment). */
static double intensity(const sp_display *d, double re, double im)
{
    double ar = d->reference_amplitude;
    if (d->intensity == SP_INTENSITY_FULL)
        return re * re + im * im + ar * ar + 2.0 * ar * re;
    return 2.0 * ar * re;
}

/* Sample i of U from whichever accumulators the backend filled. */
static void u_at(const fr_setup *s, const fr_work *w, sp_backend backend,
                 size_t i, double *re, double *im)
{
    if (backend == SP_BACKEND_REFERENCE) {
        *re = w->dre[i];
        *im = s->full ? w->dim[i] : 0.0;
    } else {
        *re = w->fre[i];
        *im = s->full ? w->fim[i] : 0.0;
    }
}

/* An overflow (absurd amplitudes, or a point so close to the hologram that
 * g(r) at a sample exceeds the float range) must not reach the outputs as
 * inf or NaN: name the first such sample.  row < 0: a single line. */
static sp_status overflow_error(sp_context *ctx, int row, size_t i, double v)
{
    char where[48] = "";
    if (row >= 0)
        snprintf(where, sizeof where, "scanplane %d, ", row);
    return sp_fail(ctx, SP_ERR_RANGE,
                   "fringe: %ssample %zu: the intensity is not finite (%g): an amplitude "
                   "too large or a point too close to the hologram (z near 0)",
                   where, i, v);
}

static sp_status line_impl(sp_context *ctx, const sp_display *d,
                           const sp_line *line, sp_backend backend, int isa,
                           int kernel, double *out)
{
    sp_status st = sp_display_validate(ctx, d);
    if (st)
        return st;
    if (!line || !out)
        return sp_fail(ctx, SP_ERR_INVALID, "fringe: NULL line or output");
    if ((st = sp_fringe_check_line(ctx, d, line, -1)))
        return st;
    fr_setup s;
    fr_work w;
    fr_setup_init(&s, d);
    s.fast_isa = isa;
    s.fast_kernel = kernel;
    /* The reference accumulates Re U straight into out. */
    if (fr_work_init(&w, d->samples, backend, s.full, any_custom(line, 1), out))
        return sp_fail(ctx, SP_ERR_NOMEM, "fringe: no memory for a %d-sample line",
                       d->samples);
    fr_accumulate_line(&s, line, backend, &w);
    for (size_t i = 0; i < (size_t)d->samples; i++) {
        double re, im;
        u_at(&s, &w, backend, i, &re, &im);
        out[i] = intensity(d, re, im);
    }
    fr_work_free(&w);
    for (size_t i = 0; i < (size_t)d->samples; i++)
        if (!isfinite(out[i]))
            return overflow_error(ctx, -1, i, out[i]);
    return SP_OK;
}

sp_status sp_fringe_line(sp_context *ctx, const sp_display *d,
                         const sp_line *line, sp_backend backend, double *out)
{
    return line_impl(ctx, d, line, backend, -1, FR_KERNEL_RECURRENCE, out);
}

sp_status fr_fringe_line_isa(sp_context *ctx, const sp_display *d,
                             const sp_line *line, int isa, double *out)
{
    if (!fr_fast_isa_available(isa))
        return sp_fail(ctx, SP_ERR_UNSUPPORTED, "fringe: this CPU does not run %s",
                       fr_fast_isa_name(isa));
    return line_impl(ctx, d, line, SP_BACKEND_FAST, isa, FR_KERNEL_RECURRENCE, out);
}

sp_status fr_fringe_line_kernel(sp_context *ctx, const sp_display *d,
                                const sp_line *line, int isa, int kernel,
                                double *out)
{
    if (!fr_fast_isa_available(isa))
        return sp_fail(ctx, SP_ERR_UNSUPPORTED, "fringe: this CPU does not run %s",
                       fr_fast_isa_name(isa));
    return line_impl(ctx, d, line, SP_BACKEND_FAST, isa, kernel, out);
}

/* ------------------------------------------------------------------ */
/* The frame                                                            */
/* ------------------------------------------------------------------ */

/* Rows j0 .. j0 + nrows - 1 of the frame (the band; the whole frame is
 * 0, d->scanplanes): their lines are checked, the others not read. */
static sp_status check_frame(sp_context *ctx, const sp_display *d,
                             const sp_pointset *ps, int j0, int nrows, const float *frame)
{
    sp_status st = sp_display_validate(ctx, d);
    if (st)
        return st;
    if (!ps || !frame || ps->nlines < 0 || (ps->nlines > 0 && !ps->lines))
        return sp_fail(ctx, SP_ERR_INVALID, "fringe: NULL or malformed point set / frame");
    if (ps->nlines > d->scanplanes)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "fringe: the point set has %d scanplanes but the display only %d "
                       "(scanplanes key)", ps->nlines, d->scanplanes);
    if (j0 < 0 || nrows < 1 || j0 > d->scanplanes - nrows)
        return sp_fail(ctx, SP_ERR_INVALID, "fringe: rows %d..%d are not rows of the "
                       "display's %d scanplanes", j0, j0 + nrows - 1, d->scanplanes);
    for (int j = j0; j < ps->nlines && j < j0 + nrows; j++)
        if ((st = sp_fringe_check_line(ctx, d, &ps->lines[j], j)))
            return st;
    return SP_OK;
}

/* Row j of the frame from its line (an empty line when j >= ps->nlines). */
static void frame_row(const fr_setup *s, const sp_pointset *ps, int j,
                      sp_backend backend, fr_work *w, float *row)
{
    static const sp_line empty = {0, 0, NULL, NULL};
    const sp_line *line = j < ps->nlines ? &ps->lines[j] : &empty;
    fr_accumulate_line(s, line, backend, w);
    for (size_t i = 0; i < (size_t)s->samples; i++) {
        double re, im;
        u_at(s, w, backend, i, &re, &im);
        row[i] = (float)intensity(s->d, re, im);
    }
}

/* Rows j0 .. j0 + nrows - 1 into frame[(j - j0) samples + i]. */
static sp_status frame_impl(sp_context *ctx, const sp_display *d,
                            const sp_pointset *ps, int kernel, int j0, int nrows,
                            float *frame)
{
    sp_status st = check_frame(ctx, d, ps, j0, nrows, frame);
    if (st)
        return st;
    fr_setup s;
    fr_setup_init(&s, d);
    s.fast_kernel = kernel;
    int rows = nrows, nthreads = sp_context_threads(ctx);
    if (nthreads > rows)
        nthreads = rows;
    sp_backend backend = ctx->backend;
    int custom = any_custom(ps->lines, ps->nlines), nomem = 0, done = 0;
    sp_progress(ctx, "fringe", 0.0);
#pragma omp parallel num_threads(nthreads) shared(nomem, done)
    {
        fr_work w;
        int ok = fr_work_init(&w, d->samples, backend, s.full, custom, NULL) == SP_OK;
        if (!ok) {
#pragma omp atomic write
            nomem = 1;
        }
#pragma omp for schedule(dynamic, 1)
        for (int j = 0; j < rows; j++) {
            if (ok)
                frame_row(&s, ps, j0 + j, backend, &w, frame + (size_t)j * (size_t)d->samples);
            int now;
#pragma omp atomic capture
            now = ++done;
            if (omp_get_thread_num() == 0)
                sp_progress(ctx, "fringe", (double)now / rows);
        }
        fr_work_free(&w);
    }
    if (nomem)
        return sp_fail(ctx, SP_ERR_NOMEM, "fringe: no memory for per-thread line scratch "
                       "(%d samples)", d->samples);
    for (int j = 0; j < rows; j++) {
        const float *row = frame + (size_t)j * (size_t)d->samples;
        for (size_t i = 0; i < (size_t)d->samples; i++)
            if (!isfinite(row[i]))
                return overflow_error(ctx, j0 + j, i, row[i]);
    }
    sp_progress(ctx, "fringe", 1.0);
    return SP_OK;
}

sp_status sp_fringe_frame(sp_context *ctx, const sp_display *d,
                          const sp_pointset *ps, float *frame)
{
    return frame_impl(ctx, d, ps, FR_KERNEL_RECURRENCE, 0, d ? d->scanplanes : 0, frame);
}

sp_status sp_fringe_rows(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                         int j0, int nrows, float *rows)
{
    if (!d)
        return sp_fail(ctx, SP_ERR_INVALID, "fringe: no display");
    return frame_impl(ctx, d, ps, FR_KERNEL_RECURRENCE, j0, nrows, rows);
}

sp_status fr_fringe_frame_kernel(sp_context *ctx, const sp_display *d,
                                 const sp_pointset *ps, int kernel, float *frame)
{
    return frame_impl(ctx, d, ps, kernel, 0, d ? d->scanplanes : 0, frame);
}

int sp_stream_band_lines(const sp_display *d)
{
    /* about 2^21 samples: 8 MB of float rows, a few MB more for the
     * fringe's per-thread work; 1..16 lines */
    if (!d || d->samples < 1)
        return 1;
    long lines = (1L << 21) / d->samples;
    return lines < 1 ? 1 : lines > 16 ? 16 : (int)lines;
}
