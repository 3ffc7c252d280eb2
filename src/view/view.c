/*
 * view.c -- numerical reconstruction of one HPO fringe frame as seen by an
 * eye: pupil of diameter D centred at (X_e, Z_e), lens imaging z = z_f.
 *
 * Per scanplane (lines are independent; the vertical is not holographic):
 *
 * 1. Illumination.  U0(x_i) = t_i R(x_i), R = A_R exp(+i k x sin theta).
 *    t = O R* + O* R (bipolar) gives A_R^2 O (virtual image) + O* R^2
 *    (twin); the full fringe adds (A_R^2 + |O|^2) R (zero order).  Nothing
 *    is removed unless virtual_only.
 *
 * 2. Exact angular spectrum to the pupil plane z = Z_e (2-D propagation in
 *    the scanplane; no paraxial step):
 *        U(p) = sum_m (1/M) A_m exp(i 2 pi (f_m p + sqrt(1/lambda^2 - f_m^2) Z_e)),
 *        A_m  = A_R sum_i t_i exp(-i 2 pi (m df) x_i),  f_m = sin(theta)/lambda + m df,
 *    with df = 1 / (M pitch), M >= 2 N (the line zero-padded to at least
 *    twice its length, more when pupil and margins are wide).  This is the
 *    sampled Rayleigh-Sommerfeld integral
 *    sum_i U0_i (i k Z / 2 rho) H1(k rho) pitch written in plane waves
 *    (Goodman, "Introduction to Fourier Optics", 3.10), evanescent waves
 *    (|f| >= 1/lambda) dropped.  Only the band of directions that can
 *    geometrically reach the pupil from the hologram, widened by 8 Fresnel
 *    zones sqrt(lambda Z_e) of landing position, is kept: other plane waves
 *    land outside the pupil, and with the padding the periodic copies of
 *    the line (period M pitch) send their band light at least about one line
 *    length away from the pupil.  The t spectrum is periodic (ideal samples):
 *    bins are taken modulo M, so aliased orders reach the eye when the geometry
 *    sends them there.
 *    The band is shifted to baseband and inverse-FFT'd (size Q) onto the
 *    pupil grid p_q = p_0 + q dp, dp = M pitch / Q.
 *
 * 3. The eye.  A thin lens focused on z_f maps the diverging wave of a point
 *    x_f of that plane to a retinal point, so the retinal amplitude is the
 *    projection of the pupil field on that wave:
 *        a(x_f) = sum_q dp U(p_q) exp(-i k |p_q - x_f|),
 *        |p - x_f| = sqrt((p - x_f)^2 + (Z_e - z_f)^2) exact,
 *    I = |a|^2 (a per-column constant phase is dropped).  The pupil is a
 *    uniform slit; the slowly varying 1/sqrt(r) and obliquity factors across
 *    it are left out (relative intensities).  The direct path (the
 *    reference backend) builds the kernel K[c][q] once per view; all pupil
 *    fields are computed first (parallel over lines), then the image
 *    (parallel over columns, each kernel row reused by every line while it
 *    is in cache).  The fast path (view_fast.c, the default) computes the
 *    same sums as an FFT convolution and shares the line spectra between
 *    the views of a sweep.
 *
 * Sampling.  The integrand U(p) exp(-i k r) holds frequencies
 * (s_field - s_kernel)/lambda, s = direction sines of the band and of the
 * focus-plane span seen from the pupil; a Riemann sum of a band-limited
 * integrand is exact (up to the pupil edge) when dp < 1 / F_max; we take
 * dp <= 1 / (2 F_max) and at least 32 samples across the pupil.
 */
#include "view/view_internal.h"

/* complex.h before fftw3.h makes fftw_complex the C99 double complex. */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

void sp_view_opts_default(sp_view_opts *o)
{
    memset(o, 0, sizeof *o);
    o->eye_x_mm = 0.0;
    o->eye_z_mm = 0.0;   /* display viewer distance */
    o->focus_mm = 0.0;   /* the hologram plane      */
    o->pupil_mm = 3.0;   /* a daylight human pupil  */
    o->virtual_only = SP_VIEW_AUTO;
}

void sp_view_image_free(sp_view_image *im)
{
    if (!im)
        return;
    free(im->data);
    memset(im, 0, sizeof *im);
}

/* Direction sine of a ray that advances dx while advancing dz. */
static double dir_sine(double dx, double dz) { return dx / hypot(dx, dz); }


static sp_status check_opts(sp_context *ctx, const sp_display *d, const sp_view_opts *o,
                            double ze)
{
    if (!isfinite(o->eye_x_mm) || !isfinite(o->focus_mm) || !isfinite(ze) || ze <= 0)
        return sp_fail(ctx, SP_ERR_INVALID, "view: eye position must be finite with z > 0");
    if (!(o->pupil_mm > 0) || !(o->pupil_mm <= 100.0))
        return sp_fail(ctx, SP_ERR_INVALID, "view: pupil %g mm must be in (0, 100]",
                       o->pupil_mm);
    if (!(o->focus_mm < ze - o->pupil_mm))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "view: focus z %g mm must lie in front of the eye (z < %g mm)",
                       o->focus_mm, ze - o->pupil_mm);
    if (o->columns < 0 || o->columns > SPV_MAX_COLUMNS)
        return sp_fail(ctx, SP_ERR_INVALID, "view: columns %d outside [0, %d]", o->columns,
                       SPV_MAX_COLUMNS);
    if (!isfinite(o->x_min_mm) || !isfinite(o->x_max_mm) || o->x_min_mm > o->x_max_mm ||
        !isfinite(o->x_max_mm - o->x_min_mm))
        return sp_fail(ctx, SP_ERR_INVALID, "view: span x_min %g > x_max %g", o->x_min_mm,
                       o->x_max_mm);
    return SP_OK;
}

/* Focus-plane span and column count (auto values documented in view.h). */
static void choose_columns(const sp_display *d, const sp_view_opts *o, spv_geom *g)
{
    double hlo, hhi;
    sp_display_extent(d, &hlo, &hhi);
    double mag = g->lprime / g->ze; /* projection from the pupil centre */
    double res = g->lambda * g->lprime / g->pupil;
    if (o->x_max_mm > o->x_min_mm) {
        g->xf_lo = o->x_min_mm;
        g->xf_hi = o->x_max_mm;
    } else {
        double blur = 0.5 * g->pupil * fabs(g->zf) / g->ze + 2.0 * res;
        g->xf_lo = g->xe + (hlo - g->xe) * mag - blur;
        g->xf_hi = g->xe + (hhi - g->xe) * mag + blur;
    }
    if (o->columns > 0) {
        g->cols = o->columns;
    } else {
        double c = ceil(3.0 * (g->xf_hi - g->xf_lo) / res);
        g->cols = c < 16 ? 16 : c > SPV_AUTO_COLUMNS ? SPV_AUTO_COLUMNS : (int)c;
    }
}

/* Whether n >= 1 has no prime factor above 5. */
static int is_smooth(long n)
{
    if (n < 1)
        return 0;
    while (n % 2 == 0)
        n /= 2;
    while (n % 3 == 0)
        n /= 3;
    while (n % 5 == 0)
        n /= 5;
    return n == 1;
}

/* Smallest n >= v (n >= 1) with no prime factor above 5 (FFTW is fast on
 * those; a length with a large prime factor was 5x slower). */
long spv_smooth(double v)
{
    long n = v < 1 ? 1 : (long)ceil(v);
    while (!is_smooth(n))
        n++;
    return n;
}

/* The same, even. */
int spv_smooth_even(double v)
{
    long n = 2 * (long)ceil(0.5 * v);
    while (!is_smooth(n))
        n += 2;
    return (int)n;
}

/* Plane-wave band reaching the pupil: padded length M and band bins. */
static sp_status choose_spectrum(sp_context *ctx, const sp_display *d, spv_geom *g)
{
    double hlo, hhi;
    sp_display_extent(d, &hlo, &hhi);
    double r = 0.5 * g->pupil, fres = 8.0 * sqrt(g->lambda * g->ze);
    g->s_lo = dir_sine(g->xe - r - fres - hhi, g->ze);
    g->s_hi = dir_sine(g->xe + r + fres - hlo, g->ze);
    /* padding: the period M pitch must exceed twice the line plus pupil
     * plus margins (at least 2 N), so that periodic copies stay clear */
    double need = 2.0 * (hhi - hlo + g->pupil + 2.0 * fres) / g->pitch;
    /* Beyond 2 N the padding grows as sqrt(Z): cap it (an eye thousands of
     * km away would ask for gigabytes, or overflow the int length). */
    if (need > 2.0 * g->N && need > SPV_MAX_PAD)
        return sp_fail(ctx, SP_ERR_RANGE,
                       "view: eye at z = %g mm is too far: the line would need a %.3g-sample "
                       "padded spectrum (at most %.3g)", g->ze, need, SPV_MAX_PAD);
    g->M = spv_smooth_even(fmax(need, 2.0 * g->N));
    g->df = 1.0 / (g->M * g->pitch);
    g->m_lo = (long)ceil((g->s_lo - g->sin_theta) / g->lambda / g->df);
    long m_hi = (long)floor((g->s_hi - g->sin_theta) / g->lambda / g->df);
    g->nb = m_hi >= g->m_lo ? (int)(m_hi - g->m_lo + 1) : 0;
    g->m_c = g->m_lo + g->nb / 2;
    g->f_c = g->sin_theta / g->lambda + g->m_c * g->df;
    return SP_OK;
}

/* Largest pupil step the integrand allows: 1 / (2 F_max), F_max the largest
 * difference of the band's and the focus-plane span's direction sines over
 * lambda; at least 32 samples across the pupil. */
static double pupil_step_limit(const spv_geom *g)
{
    double r = 0.5 * g->pupil;
    double sk_lo = dir_sine(g->xe - r - g->xf_hi, g->lprime);
    double sk_hi = dir_sine(g->xe + r - g->xf_lo, g->lprime);
    double f_max = fmax(fabs(g->s_hi - sk_lo), fabs(g->s_lo - sk_hi)) / g->lambda;
    return fmin(0.5 / f_max, g->pupil / 32.0);
}


/* The pupil FFT length Q >= qmin, as qk ql: ql a power of two, qk 2-3-5
 * smooth (so Q is too, for the direct path's full FFT).  The fast path
 * needs only the P ~ pupil / dp outputs of the pupil grid, and computes
 * them as qk FFTs of length ql plus qk P twiddled sums (view_fast.c): the
 * split minimises its cost, about 2 Q + qk P operations (measured with
 * contiguous rows, 2026-12-24: FFTW's time per point was nearly the same
 * for ql 256..1024 and 1.6 times more from 2048 on, out of the first-level
 * cache; a twiddled sum costs about half a point).  Q overshoots qmin by a
 * few percent at most, which only makes the pupil step finer than the
 * limit. */
static void pupil_length(const spv_geom *g, double qmin, int *qk, int *ql)
{
    double p_est = g->pupil * qmin / (g->M * g->pitch) + 1.0;
    double best = INFINITY;
    *qk = (int)fmin(spv_smooth(0.5 * qmin), 1 << 28); /* if none fits: refused later */
    *ql = 2;
    for (long l = 2; l <= 2.0 * qmin; l *= 2) {
        if (l < 0.25 * p_est && 2 * l <= qmin)
            continue;
        long k = spv_smooth(qmin / (double)l);
        double cost = (l >= 2048 ? 3.0 : 2.0) * (double)(k * l) + (double)k * p_est;
        if (k * l >= (1L << 28) || cost >= best)
            continue;
        best = cost;
        *qk = (int)k;
        *ql = (int)l;
    }
}

/* Pupil grid for a given FFT length q: step, samples, first sample. */
static sp_status set_pupil_grid(sp_context *ctx, spv_geom *g, int q)
{
    if (q >= (1 << 28))
        return sp_fail(ctx, SP_ERR_RANGE, "view: pupil sampling too fine (%g mm)",
                       g->M * g->pitch / q);
    g->Q = q;
    g->dp = g->M * g->pitch / q;
    g->P = (int)floor(g->pupil / g->dp) + 1;
    if (2 * g->P > g->Q)
        return sp_fail(ctx, SP_ERR_RANGE, "view: pupil %g mm too wide for the line",
                       g->pupil);
    g->p0 = g->xe - 0.5 * (g->P - 1) * g->dp;
    return SP_OK;
}

/* Auto span: widen it (by less than one pupil step per column) so that the
 * column spacing is a whole number m of pupil steps, which lets the fast
 * path evaluate the eye's sum as a convolution (view_fast.c).  An explicit
 * span keeps its columns; m is set only when its spacing happens to be a
 * whole number of steps. */
static void snap_columns(const sp_view_opts *o, spv_geom *g)
{
    double w = (g->xf_hi - g->xf_lo) / g->cols / g->dp;
    if (o->x_max_mm > o->x_min_mm) {
        double m = nearbyint(w);
        g->conv_m = m >= 1 && fabs(w - m) <= 1e-9 * m && m < 1e6 ? (int)m : 0;
        return;
    }
    double m = ceil(w * (1.0 - 1e-12));
    g->conv_m = m < 1 ? 1 : (int)m;
    double mid = 0.5 * (g->xf_lo + g->xf_hi), half = 0.5 * g->cols * g->conv_m * g->dp;
    g->xf_lo = mid - half;
    g->xf_hi = mid + half;
}

static sp_status choose_band(sp_context *ctx, const sp_display *d, const sp_view_opts *o,
                             spv_geom *g)
{
    sp_status s = choose_spectrum(ctx, d, g);
    if (s)
        return s;
    double period = g->M * g->pitch, lo = g->xf_lo, hi = g->xf_hi;
    double step = pupil_step_limit(g);
    /* Snapping widens the span a little, which can lower the step limit:
     * shorten the step to the limit of the widened span and snap again
     * (the widening shrinks with the step, so this settles at once). */
    for (int tries = 0; tries < 8; tries++) {
        /* a length just above qmin, not the next power of two: that could
         * halve the step for nothing, and the step sets every view's cost */
        double qmin = fmax(period / step, (double)g->nb);
        if (qmin >= (1 << 28))
            return sp_fail(ctx, SP_ERR_RANGE, "view: pupil sampling too fine (%g mm)", step);
        pupil_length(g, qmin, &g->qk, &g->ql);
        if ((s = set_pupil_grid(ctx, g, g->qk * g->ql)))
            return s;
        g->xf_lo = lo;
        g->xf_hi = hi;
        snap_columns(o, g);
        double limit = pupil_step_limit(g);
        if (g->dp <= limit * (1.0 + 1e-12))
            break;
        step = limit * (1.0 - 1e-9);
    }
    return SP_OK;
}

/* Whether the twin O* R^2 reaches the pupil (sp_view_image.twin_visible).
 * Its directions are the image's reflected about the reference, 2 sin theta
 * - s: for the seed band [sin theta - h, sin theta + h] (h = lambda / (2
 * pitch)) the same band, which the filter cannot split; for the single
 * sideband [sin theta - h, sin theta], removed by the filter. */
static int twin_reaches_eye(const sp_display *d, const spv_geom *g)
{
    if (d->nyquist != SP_NYQUIST_SINGLE_SIDEBAND)
        return 1;
    if (g->virtual_only)
        return 0;
    double hlo, hhi, r = 0.5 * g->pupil;
    sp_display_extent(d, &hlo, &hhi);
    double eye_lo = dir_sine(g->xe - r - hhi, g->ze), eye_hi = dir_sine(g->xe + r - hlo, g->ze);
    double h = g->lambda / (2.0 * g->pitch);
    return eye_lo < g->sin_theta && eye_hi > g->sin_theta - h;
}

sp_status spv_geom_init(sp_context *ctx, const sp_display *d, const sp_view_opts *o,
                        spv_geom *g)
{
    memset(g, 0, sizeof *g);
    if (sp_display_validate(ctx, d))
        return SP_ERR_INVALID;
    g->ze = o->eye_z_mm > 0 ? o->eye_z_mm : d->viewer_distance_mm;
    sp_status s = check_opts(ctx, d, o, g->ze);
    if (s)
        return s;
    g->N = d->samples;
    g->rows = d->scanplanes;
    g->pitch = d->pitch_mm;
    g->lambda = sp_display_lambda_mm(d);
    g->k = sp_display_k(d);
    g->sin_theta = sin(d->reference_angle_deg * M_PI / 180.0);
    g->a_ref = d->reference_amplitude;
    g->xe = o->eye_x_mm;
    g->zf = o->focus_mm;
    g->pupil = o->pupil_mm;
    g->lprime = g->ze - g->zf;
    g->virtual_only = o->virtual_only == SP_VIEW_AUTO
                          ? d->nyquist == SP_NYQUIST_SINGLE_SIDEBAND
                          : o->virtual_only != 0;
    g->twin_visible = twin_reaches_eye(d, g);
    g->x_first = sp_display_sample_x(d, 0);
    choose_columns(d, o, g);
    return choose_band(ctx, d, o, g);
}

/* ------------------------------------------------------------------ */
/* Plan: line-independent tables and FFT plans                          */
/* ------------------------------------------------------------------ */

/* Bin m of the zero-padded t spectrum (periodic in m with period M). */
double complex spv_t_bin(const fftw_complex *T, long M, long m)
{
    long i = m % M;
    if (i < 0)
        i += M;
    return i <= M / 2 ? T[i] : conj(T[M - i]);
}

/* 1 when band bin m (i = m mod M) survives the virtual-only filter: t frequency in
 * (f_guard, 1/(2 pitch)) of the principal band.  f_guard = SPV_GUARD_CYCLES
 * / (N pitch): the zero order is a plane wave cut by the line's aperture, a
 * sinc of width 1 / (N pitch) around f = 0 whose tails reach f > 0; the guard
 * removes all but about 1 / (pi^2 SPV_GUARD_CYCLES) of its energy. */
static int keep_bin(const spv_geom *g, long i, long guard)
{
    return !g->virtual_only || (i > guard && i < g->M / 2);
}

/* S_m: 1/M, the shift to sample 0, exact kz propagation (minus the
 * constant k Z_e), the pupil-start phase of the baseband FFT. */
/* The phases of S for the n bins m0, m0 + 1, ...: the shift to sample 0,
 * the exact kz propagation (minus the constant k Z_e; 0 for evanescent
 * bins, which are dropped), the pupil-start phase. */
SPV_CLONES static void band_phases(const spv_geom *g, double m0, int n, double *restrict ph)
{
    double inv_l2 = 1.0 / (g->lambda * g->lambda), f0 = g->sin_theta / g->lambda;
    double df = g->df, ze = g->ze, inv_l = 1.0 / g->lambda, xf = g->x_first, p0 = g->p0;
    double mc = (double)g->m_c;
    for (int k = 0; k < n; k++) {
        double m = m0 + k, f = f0 + m * df;
        double kz2 = inv_l2 - f * f, kz = sqrt(kz2 > 0 ? kz2 : 0.0);
        ph[k] = -2.0 * M_PI * (m * df) * xf + 2.0 * M_PI * ze * (kz - inv_l) +
                2.0 * M_PI * ((m - mc) * df) * p0;
    }
}

void spv_band_factors(const spv_geom *g, double complex *S)
{
    enum { CHUNK = 256 }; /* phases on the stack, then one vectorised cis */
    double inv_l2 = 1.0 / (g->lambda * g->lambda), ph[CHUNK];
    long guard = (long)ceil(SPV_GUARD_CYCLES * (double)g->M / g->N);
    long i = g->m_lo % g->M; /* m mod M, stepped with the bins */
    i = i < 0 ? i + g->M : i;
    for (int j0 = 0; j0 < g->nb; j0 += CHUNK) {
        int n = g->nb - j0 < CHUNK ? g->nb - j0 : CHUNK;
        band_phases(g, (double)(g->m_lo + j0), n, ph);
        spv_cis(ph, n, S + j0);
        for (int k = 0; k < n; k++, i = i + 1 == g->M ? 0 : i + 1) {
            double f = g->sin_theta / g->lambda + (double)(g->m_lo + j0 + k) * g->df;
            int keep = f * f < inv_l2 && keep_bin(g, i, guard); /* evanescent, filtered */
            S[j0 + k] = keep ? (g->a_ref / g->M) * S[j0 + k] : 0;
        }
    }
}

/* K[c][q] = dp exp(i (2 pi f_c (p_q - X_e) - k (r_cq - r_c0))): the band
 * carrier and the eye's spherical wave; constant phases per column dropped. */
static void fill_kernel(const spv_geom *g, double *kr, double *ki, int nthreads)
{
#pragma omp parallel for num_threads(nthreads) schedule(static)
    for (int c = 0; c < g->cols; c++) {
        double xc = spv_column_x(g, c), u0 = g->xe - xc;
        double r0 = hypot(u0, g->lprime);
        for (int q = 0; q < g->P; q++) {
            double p = g->p0 + q * g->dp, u = p - xc;
            double dr = (u - u0) * (u + u0) / (hypot(u, g->lprime) + r0);
            double ph = 2.0 * M_PI * g->f_c * (p - g->xe) - g->k * dr;
            kr[(size_t)c * g->P + q] = g->dp * cos(ph);
            ki[(size_t)c * g->P + q] = g->dp * sin(ph);
        }
    }
}

double spv_column_x(const spv_geom *g, int c)
{
    return g->xf_lo + (c + 0.5) * (g->xf_hi - g->xf_lo) / g->cols;
}

typedef struct spv_work {
    double *tin;       /* M reals                 */
    fftw_complex *T;   /* M/2 + 1                 */
    fftw_complex *G;   /* Q, in place             */
} spv_work;

struct spv_plan {
    spv_geom g;
    double complex *S; /* nb                      */
    double *kr, *ki;   /* cols x P, or NULL       */
    fftw_plan r2c, c2c;
    int nwork;
    spv_work *work;
};

static void work_free(spv_work *w)
{
    fftw_free(w->tin);
    fftw_free(w->T);
    fftw_free(w->G);
}

void spv_plan_destroy(spv_plan *p)
{
    if (!p)
        return;
    if (p->r2c)
        fftw_destroy_plan(p->r2c);
    if (p->c2c)
        fftw_destroy_plan(p->c2c);
    for (int i = 0; i < p->nwork; i++)
        work_free(&p->work[i]);
    free(p->work);
    free(p->S);
    free(p->kr);
    free(p->ki);
    free(p);
}

static int work_alloc(spv_work *w, const spv_geom *g)
{
    w->tin = fftw_malloc(sizeof(double) * (size_t)g->M);
    w->T = fftw_malloc(sizeof(fftw_complex) * (size_t)(g->M / 2 + 1));
    w->G = fftw_malloc(sizeof(fftw_complex) * (size_t)g->Q);
    return w->tin && w->T && w->G;
}

sp_status spv_plan_create(sp_context *ctx, const spv_geom *g, int nwork, int with_kernel,
                          spv_plan **out)
{
    *out = NULL;
    spv_plan *p = calloc(1, sizeof *p);
    if (!p)
        return sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory");
    p->g = *g;
    p->work = calloc((size_t)nwork, sizeof *p->work);
    p->S = malloc(sizeof *p->S * (size_t)(g->nb > 0 ? g->nb : 1));
    if (with_kernel && (double)g->cols * g->P > SPV_MAX_KERNEL) {
        spv_plan_destroy(p);
        return sp_fail(ctx, SP_ERR_RANGE,
                       "view: %d columns x %d pupil samples is too large a kernel; "
                       "ask for fewer columns or a smaller pupil", g->cols, g->P);
    }
    size_t nk = with_kernel ? (size_t)g->cols * g->P : 1;
    p->kr = malloc(sizeof(double) * nk);
    p->ki = malloc(sizeof(double) * nk);
    int ok = p->work && p->S && p->kr && p->ki;
    for (int i = 0; ok && i < nwork; i++, p->nwork++)
        ok = work_alloc(&p->work[i], g);
    if (ok) {
        /* FFTW's planner is not thread-safe: plans are made here, on the
         * calling thread, and executed with the new-array interface. */
        p->r2c = fftw_plan_dft_r2c_1d(g->M, p->work[0].tin, p->work[0].T, FFTW_ESTIMATE);
        p->c2c = fftw_plan_dft_1d(g->Q, p->work[0].G, p->work[0].G, FFTW_BACKWARD,
                                  FFTW_ESTIMATE);
        ok = p->r2c && p->c2c;
    }
    if (!ok) {
        spv_plan_destroy(p);
        return sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory (%d x %d kernel)",
                       g->cols, g->P);
    }
    spv_band_factors(g, p->S);
    if (with_kernel)
        fill_kernel(g, p->kr, p->ki, nwork);
    *out = p;
    return SP_OK;
}

const spv_geom *spv_plan_geom(const spv_plan *p) { return &p->g; }

/* The pupil field of one line into w->G[0..P-1], without the band carrier
 * exp(i 2 pi f_c p) and the constant exp(i k Z_e). */
static void line_pupil(const spv_plan *p, spv_work *w, const float *line)
{
    const spv_geom *g = &p->g;
    for (int i = 0; i < g->N; i++)
        w->tin[i] = line[i];
    memset(w->tin + g->N, 0, sizeof(double) * (size_t)(g->M - g->N));
    fftw_execute_dft_r2c(p->r2c, w->tin, w->T);
    memset(w->G, 0, sizeof(fftw_complex) * (size_t)g->Q);
    for (int j = 0; j < g->nb; j++) {
        long m = g->m_lo + j;
        double complex v = spv_t_bin(w->T, g->M, m) * p->S[j];
        long slot = (m - g->m_c) % g->Q;
        if (slot < 0)
            slot += g->Q;
        w->G[slot] = v;
    }
    fftw_execute_dft(p->c2c, w->G, w->G);
}

/* Phase 1, parallel over lines: the pupil field of every line into
 * ur/ui[j * P + q] (real and imaginary parts apart, for the simd loop). */
static void all_pupils(sp_context *ctx, spv_plan *p, const float *frame, double *ur,
                       double *ui)
{
    const spv_geom *g = &p->g;
    int done = 0;
#pragma omp parallel num_threads(p->nwork) shared(done)
    {
        spv_work *w = &p->work[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 1)
        for (int j = 0; j < g->rows; j++) {
            line_pupil(p, w, frame + (size_t)j * g->N);
            for (int q = 0; q < g->P; q++) {
                ur[(size_t)j * g->P + q] = creal(w->G[q]);
                ui[(size_t)j * g->P + q] = cimag(w->G[q]);
            }
            int n;
#pragma omp atomic capture
            n = ++done;
            if (omp_get_thread_num() == 0)
                sp_progress(ctx, "view", 0.5 * n / g->rows);
        }
    }
}

/* Phase 2, parallel over columns: I[j][c] = |sum_q K[c][q] U_j(q)|^2.  The
 * column's kernel row stays in cache while every line uses it (the kernel
 * is read from memory once per view, not once per line). */
static void all_columns(sp_context *ctx, const spv_plan *p, const double *ur,
                        const double *ui, float *img)
{
    const spv_geom *g = &p->g;
    const int P = g->P;
#pragma omp parallel for num_threads(p->nwork) schedule(dynamic, 8)
    for (int c = 0; c < g->cols; c++) {
        const double *kr = p->kr + (size_t)c * P, *ki = p->ki + (size_t)c * P;
        for (int j = 0; j < g->rows; j++) {
            const double *vr = ur + (size_t)j * P, *vi = ui + (size_t)j * P;
            double sr = 0, si = 0;
            /* simd: the sums may be reordered (a vectorised reduction) */
#pragma omp simd reduction(+ : sr, si)
            for (int q = 0; q < P; q++) {
                sr += kr[q] * vr[q] - ki[q] * vi[q];
                si += kr[q] * vi[q] + ki[q] * vr[q];
            }
            img[(size_t)j * g->cols + c] = (float)(sr * sr + si * si);
        }
        if (omp_get_thread_num() == 0 && c % 64 == 0)
            sp_progress(ctx, "view", 0.5 + 0.5 * c / g->cols);
    }
}

static sp_status render_lines(sp_context *ctx, spv_plan *p, const float *frame, float *img)
{
    const spv_geom *g = &p->g;
    size_t n = (size_t)g->rows * g->P;
    double *ur = malloc(sizeof(double) * n), *ui = malloc(sizeof(double) * n);
    if (!ur || !ui) {
        free(ur);
        free(ui);
        return sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory (%d x %d pupil fields)",
                       g->rows, g->P);
    }
    all_pupils(ctx, p, frame, ur, ui);
    all_columns(ctx, p, ur, ui, img);
    free(ur);
    free(ui);
    sp_progress(ctx, "view", 1.0);
    return SP_OK;
}

static void fill_image_record(const spv_geom *g, sp_view_image *out)
{
    out->rows = g->rows;
    out->cols = g->cols;
    out->x_min_mm = g->xf_lo;
    out->x_max_mm = g->xf_hi;
    out->focus_mm = g->zf;
    out->eye_x_mm = g->xe;
    out->eye_z_mm = g->ze;
    out->pupil_mm = g->pupil;
    out->virtual_only = g->virtual_only;
    out->twin_visible = g->twin_visible;
    out->pupil_samples = g->P;
    out->pupil_step_mm = g->dp;
    out->band_lo = g->s_lo;
    out->band_hi = g->s_hi;
}

/* A NaN or infinity in the fringe would spread through both FFTs to every
 * column of its line and give an image of NaNs: refuse it by name. */
static sp_status check_finite(sp_context *ctx, const float *v, int rows, int n)
{
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < n; i++)
            if (!isfinite(v[(size_t)j * n + i]))
                return sp_fail(ctx, SP_ERR_RANGE,
                               "view: fringe sample %d of scanplane %d is not finite (%g)",
                               i, j, (double)v[(size_t)j * n + i]);
    return SP_OK;
}

sp_status spv_render_direct(sp_context *ctx, const float *frame, const spv_geom *g,
                            float *img)
{
    int nt = sp_context_threads(ctx);
    if (nt > g->rows)
        nt = g->rows;
    spv_plan *p;
    sp_status s = spv_plan_create(ctx, g, nt < 1 ? 1 : nt, 1, &p);
    if (s)
        return s;
    s = render_lines(ctx, p, frame, img);
    spv_plan_destroy(p);
    return s;
}

sp_status spv_check_frame(sp_context *ctx, const float *frame, const spv_geom *g)
{
    if (!frame)
        return sp_fail(ctx, SP_ERR_INVALID, "view: no fringe frame");
    return check_finite(ctx, frame, g->rows, g->N);
}

void spv_image_record(const spv_geom *g, sp_view_image *out)
{
    fill_image_record(g, out);
}

sp_status sp_view_render(sp_context *ctx, const sp_display *d, const float *frame,
                         const sp_view_opts *o, sp_view_image *out)
{
    memset(out, 0, sizeof *out);
    if (!frame)
        return sp_fail(ctx, SP_ERR_INVALID, "view: no fringe frame");
    spv_geom g;
    sp_status s = spv_geom_init(ctx, d, o, &g);
    if (!s)
        s = check_finite(ctx, frame, g.rows, g.N);
    if (s)
        return s;
    out->data = malloc(sizeof(float) * (size_t)g.rows * g.cols);
    if (!out->data)
        return sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory");
    /* the fast path needs columns a whole number of pupil steps apart
     * (always so for an automatic span) */
    if (ctx->backend == SP_BACKEND_FAST && g.conv_m > 0)
        s = spv_render_fast(ctx, frame, &g, 1, &out->data);
    else
        s = spv_render_direct(ctx, frame, &g, out->data);
    fill_image_record(&g, out);
    return s;
}

sp_status sp_view_pupil_field(sp_context *ctx, const sp_display *d, const float *line,
                              const sp_view_opts *o, double *p0, double *dp, int *n,
                              double **field)
{
    *field = NULL;
    *n = 0;
    spv_geom g;
    sp_status s = spv_geom_init(ctx, d, o, &g);
    if (!s)
        s = line ? check_finite(ctx, line, 1, g.N)
                 : sp_fail(ctx, SP_ERR_INVALID, "view: no fringe line");
    if (s)
        return s;
    spv_plan *p;
    s = spv_plan_create(ctx, &g, 1, 0, &p);
    if (s)
        return s;
    double *f = malloc(sizeof(double) * 2 * (size_t)g.P);
    if (!f) {
        spv_plan_destroy(p);
        return sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory");
    }
    line_pupil(p, &p->work[0], line);
    for (int q = 0; q < g.P; q++) {
        double pq = g.p0 + q * g.dp;
        /* restore the carrier and the constant phase k Z_e */
        double complex v = p->work[0].G[q] *
                           cexp(I * (2.0 * M_PI * g.f_c * pq + g.k * g.ze));
        f[2 * q] = creal(v);
        f[2 * q + 1] = cimag(v);
    }
    spv_plan_destroy(p);
    *p0 = g.p0;
    *dp = g.dp;
    *n = g.P;
    *field = f;
    return SP_OK;
}
