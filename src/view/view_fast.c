/*
 * view_fast.c -- the fast path of the eye views: several views of one frame
 * (a sweep of eyes or of focus depths, or a single view) computed together.
 *
 * What it computes: exactly the direct sums of view.c (same geometry, same
 * samples), I_j(x_c) = | sum_q K(c, q) G_j(q) |^2 with
 *     K(c, q) = dp exp(i (2 pi f_c (p_q - X_e) - k (r_cq - r_c0))),
 *     r_cq = sqrt((p_q - x_c)^2 + (Z_e - z_f)^2),
 * G_j the baseband pupil field of line j.  Two things change:
 *
 * 1. Sharing.  The zero-padded spectrum of a line (the r2c FFT of M >= 2 N
 *    samples, the largest single cost of a view) depends only on the line
 *    and on M, which depends only on the eye's distance and pupil: it is
 *    computed once per line for all the views.  Views with the same pupil
 *    (a focus sweep) also share the band selection and the pupil FFT.
 *
 * 2. The eye's sum as a convolution.  The per-column phase r_c0 does not
 *    change |.|^2; without it K depends on x_c - p_q only:
 *        a_c = sum_q W_q h(x_c - p_q),  W_q = dp exp(i 2 pi f_c (p_q - X_e)) G_q,
 *        h(s) = exp(-i k (sqrt(s^2 + L^2) - L)),  L = Z_e - z_f.
 *    The columns are m pupil steps apart (spv_geom.conv_m: the automatic
 *    span is widened, by less than a step per column, to make it so), so
 *    with t = c m + P - 1 - q the sum is a linear convolution of W (P
 *    samples) with h_t = h(x_0 - p_{P-1} + t dp), t < L_h = (C - 1) m + P,
 *    read at every m-th output.  It is evaluated by FFT: length F = m F'
 *    >= L_h (F' >= C, 2-3-5 smooth), X = FFT_F(W), Z_k = X_k H_k with
 *    H = FFT_F(h) e^{i 2 pi k (P - 1) / F} / F, and the outputs t = P - 1 +
 *    c m are the inverse DFT of length F' of the folded spectrum
 *    Y_k' = sum_l Z_{k' + l F'} (decimation in frequency: e^{i 2 pi (k' +
 *    l F') c m / F} = e^{i 2 pi k' c / F'}).  A circular convolution of
 *    length F >= L_h equals the linear one on the outputs used (their lags
 *    t - q lie in [0, L_h)), so nothing is approximated: the results equal
 *    the direct sum to rounding (measured: largest difference 6e-11 of the
 *    image maximum, most of it the float rounding of the images;
 *    tests/view/test_view_fast.c).
 *
 * Cost per line, Mark I at 600 mm (M = 92160, Q = 32768, P ~ 1070, 793
 * columns, m ~ 17): one r2c of M shared, then per view a pupil FFT of Q
 * and a convolution FFT of F ~ 17k plus one of F' ~ 1k, instead of the
 * direct path's cols x P kernel (845k sincos per view) and 845k complex
 * multiply-adds per line.  Figures: `scanplane bench`, docs/view.md.
 *
 * References: the angular spectrum and the imaging model in view.c;
 * decimation in frequency, e.g. Oppenheim & Schafer, "Discrete-Time Signal
 * Processing", 9.3.
 */
#include "view/view_internal.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* Smallest n >= v (n >= 1) with no prime factor above 5. */
static int smooth_int(double v)
{
    for (long n = v < 1 ? 1 : (long)ceil(v);; n++) {
        long r = n;
        while (r % 2 == 0)
            r /= 2;
        while (r % 3 == 0)
            r /= 3;
        while (r % 5 == 0)
            r /= 5;
        if (r == 1)
            return (int)n;
    }
}

/* An FFTW plan of one kind and length, shared by the views that need it. */
typedef struct fast_plan {
    int kind; /* 0: backward out of place (pupil), 1: forward out of place
                 (convolution), 2: backward in place (fold)                */
    int n;
    fftw_plan plan;
} fast_plan;

/* One view. */
typedef struct fast_view {
    const spv_geom *g;
    int pupil;              /* index of the pupil group whose field it uses */
    int F, Fp;              /* convolution length F = m Fp, fold length Fp  */
    double complex *H;      /* F: FFT(h) e^{i 2 pi k (P - 1) / F} / F        */
    fftw_plan fwd, inv;
    float *img;
} fast_view;

/* Views that share one pupil field (same eye, band and pupil grid). */
typedef struct fast_pupil {
    const spv_geom *g;      /* the first view of the group                 */
    double complex *S;      /* nb band factors                             */
    long *bin;              /* nb: index into the r2c spectrum, negative for
                               the conjugate of bin -bin (m mod M > M/2)    */
    double complex *carrier;/* P: dp exp(i 2 pi f_c (p_q - X_e))           */
    long slot0;             /* pupil FFT slot of band bin 0 ((m_lo - m_c) mod Q) */
    fftw_plan c2c;
} fast_pupil;

typedef struct fast_job {
    int n, npupil, nplan, nwork;
    fast_view *v;
    fast_pupil *pu;
    fast_plan *plans;
    fftw_plan r2c;
    const spv_geom *g0;     /* common M, N, rows                           */
    int Qmax, Fmax, Fpmax, Pmax;
} fast_job;

/* Per-thread buffers.  Inputs of the out-of-place FFTs keep their zeros:
 * a pupil group writes its band slots into gin and clears them after its
 * FFT (one buffer that stays in cache, not one per group), and xin is
 * cleared only past the pupil length last written. */
typedef struct fast_work {
    double *tin;            /* M (zero past N)                             */
    fftw_complex *T;        /* M/2 + 1                                     */
    fftw_complex *gin;      /* Qmax: zero but for the band being transformed */
    fftw_complex *gout;     /* Qmax                                        */
    fftw_complex *W;        /* npupil x Pmax: the pupil fields of the line */
    fftw_complex *xin;      /* Fmax (zero past xlen)                       */
    fftw_complex *xout;     /* Fmax                                        */
    fftw_complex *Y;        /* Fpmax                                       */
    int xlen;
} fast_work;

/* a b for finite values, without C99's NaN-recovery branch.  The result is
 * built through its two-double layout (C11 6.2.5p13) rather than CMPLX,
 * which glibc's complex.h does not define for clang. */
static inline double complex cmul(double complex a, double complex b)
{
    double ar = creal(a), ai = cimag(a), br = creal(b), bi = cimag(b);
    double complex r;
    double *parts = (double *)&r;
    parts[0] = ar * br - ai * bi;
    parts[1] = ar * bi + ai * br;
    return r;
}

static int same_pupil(const spv_geom *a, const spv_geom *b)
{
    return a->xe == b->xe && a->ze == b->ze && a->pupil == b->pupil && a->Q == b->Q &&
           a->P == b->P && a->p0 == b->p0 && a->m_lo == b->m_lo && a->nb == b->nb &&
           a->m_c == b->m_c && a->virtual_only == b->virtual_only;
}

static fftw_plan plan_for(fast_job *j, int kind, int n, fftw_complex *in, fftw_complex *out)
{
    for (int i = 0; i < j->nplan; i++)
        if (j->plans[i].kind == kind && j->plans[i].n == n)
            return j->plans[i].plan;
    fftw_plan p = fftw_plan_dft_1d(n, in, kind == 2 ? in : out,
                                   kind == 1 ? FFTW_FORWARD : FFTW_BACKWARD, FFTW_ESTIMATE);
    if (p) {
        j->plans[j->nplan].kind = kind;
        j->plans[j->nplan].n = n;
        j->plans[j->nplan++].plan = p;
    }
    return p;
}

/* h on the convolution grid, transformed, with the fold's output shift. */
static int fill_conv_kernel(const spv_geom *g, fast_view *v, fftw_complex *buf,
                            fftw_complex *buf2)
{
    int m = g->conv_m, L = (g->cols - 1) * m + g->P;
    double x0 = g->xf_lo + 0.5 * (g->xf_hi - g->xf_lo) / g->cols;
    double s0 = x0 - (g->p0 + (g->P - 1) * g->dp);
    for (int t = 0; t < v->F; t++) {
        double s = s0 + t * g->dp;
        /* k (sqrt(s^2 + L^2) - L) written without cancellation */
        double ph = -g->k * s * s / (hypot(s, g->lprime) + g->lprime);
        buf[t] = t < L ? cexp(I * ph) : 0;
    }
    fftw_execute_dft(v->fwd, buf, buf2);
    for (int k = 0; k < v->F; k++) {
        double ph = 2.0 * M_PI * (double)k * (g->P - 1) / v->F;
        v->H[k] = buf2[k] * cexp(I * ph) / v->F;
    }
    return 1;
}

static void job_free(fast_job *j)
{
    for (int i = 0; i < j->nplan; i++)
        fftw_destroy_plan(j->plans[i].plan);
    if (j->r2c)
        fftw_destroy_plan(j->r2c);
    for (int i = 0; j->v && i < j->n; i++)
        fftw_free(j->v[i].H);
    for (int i = 0; j->pu && i < j->npupil; i++) {
        free(j->pu[i].S);
        free(j->pu[i].bin);
        free(j->pu[i].carrier);
    }
    free(j->v);
    free(j->pu);
    free(j->plans);
}

static int setup_pupil(fast_pupil *pu, const spv_geom *g)
{
    pu->g = g;
    size_t nb = (size_t)(g->nb > 0 ? g->nb : 1);
    pu->S = malloc(sizeof *pu->S * nb);
    pu->bin = malloc(sizeof *pu->bin * nb);
    pu->carrier = malloc(sizeof *pu->carrier * (size_t)g->P);
    if (!pu->S || !pu->bin || !pu->carrier)
        return 0;
    spv_band_factors(g, pu->S);
    for (int b = 0; b < g->nb; b++) {
        long i = (g->m_lo + b) % g->M;
        i = i < 0 ? i + g->M : i;
        pu->bin[b] = i <= g->M / 2 ? i : -(g->M - i); /* bin 0 is never conjugated */
    }
    pu->slot0 = (g->m_lo - g->m_c) % g->Q;
    if (pu->slot0 < 0)
        pu->slot0 += g->Q;
    for (int q = 0; q < g->P; q++) {
        double p = g->p0 + q * g->dp;
        pu->carrier[q] = g->dp * cexp(I * 2.0 * M_PI * g->f_c * (p - g->xe));
    }
    return 1;
}

/* Groups, lengths, plans and kernels; on the calling thread (FFTW's
 * planner is not thread-safe). */
static sp_status job_setup(sp_context *ctx, fast_job *j, const spv_geom *geoms, int n,
                           float **imgs)
{
    memset(j, 0, sizeof *j);
    j->n = n;
    j->g0 = &geoms[0];
    j->v = calloc((size_t)n, sizeof *j->v);
    j->pu = calloc((size_t)n, sizeof *j->pu);
    j->plans = calloc((size_t)(3 * n + 1), sizeof *j->plans);
    fftw_complex *buf = NULL;
    int ok = j->v && j->pu && j->plans;
    for (int i = 0; ok && i < n; i++) {
        const spv_geom *g = &geoms[i];
        fast_view *v = &j->v[i];
        v->g = g;
        v->img = imgs[i];
        v->pupil = -1;
        for (int k = 0; k < j->npupil && v->pupil < 0; k++)
            if (same_pupil(j->pu[k].g, g))
                v->pupil = k;
        if (v->pupil < 0) {
            v->pupil = j->npupil++;
            ok = setup_pupil(&j->pu[v->pupil], g);
        }
        v->Fp = smooth_int(g->cols - 1 + ceil((double)g->P / g->conv_m));
        v->F = g->conv_m * v->Fp;
        j->Qmax = g->Q > j->Qmax ? g->Q : j->Qmax;
        j->Fmax = v->F > j->Fmax ? v->F : j->Fmax;
        j->Fpmax = v->Fp > j->Fpmax ? v->Fp : j->Fpmax;
        j->Pmax = g->P > j->Pmax ? g->P : j->Pmax;
    }
    size_t nbuf = (size_t)(j->Fmax > j->Qmax ? j->Fmax : j->Qmax);
    fftw_complex *buf2 = NULL;
    if (ok)
        ok = (buf = fftw_malloc(sizeof(fftw_complex) * nbuf)) &&
             (buf2 = fftw_malloc(sizeof(fftw_complex) * nbuf));
    for (int i = 0; ok && i < j->npupil; i++)
        ok = (j->pu[i].c2c = plan_for(j, 0, j->pu[i].g->Q, buf, buf2)) != NULL;
    for (int i = 0; ok && i < n; i++) {
        fast_view *v = &j->v[i];
        v->H = fftw_malloc(sizeof(fftw_complex) * (size_t)v->F);
        v->fwd = v->H ? plan_for(j, 1, v->F, buf, buf2) : NULL;
        v->inv = v->fwd ? plan_for(j, 2, v->Fp, buf, buf) : NULL;
        ok = v->inv && fill_conv_kernel(v->g, v, buf, buf2);
    }
    fftw_free(buf2);
    if (ok) {
        double *rin = fftw_malloc(sizeof(double) * (size_t)j->g0->M);
        fftw_complex *rout = fftw_malloc(sizeof(fftw_complex) * (size_t)(j->g0->M / 2 + 1));
        ok = rin && rout;
        if (ok)
            ok = (j->r2c = fftw_plan_dft_r2c_1d(j->g0->M, rin, rout, FFTW_ESTIMATE)) != NULL;
        fftw_free(rin);
        fftw_free(rout);
    }
    fftw_free(buf);
    if (!ok) {
        job_free(j);
        return sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory (fast path, %d views)", n);
    }
    return SP_OK;
}

static void work_free(fast_work *w)
{
    fftw_free(w->tin);
    fftw_free(w->T);
    fftw_free(w->gin);
    fftw_free(w->gout);
    fftw_free(w->W);
    fftw_free(w->xin);
    fftw_free(w->xout);
    fftw_free(w->Y);
}

static int work_alloc(fast_work *w, const fast_job *j)
{
    size_t M = (size_t)j->g0->M, ng = (size_t)j->Qmax;
    w->tin = fftw_malloc(sizeof(double) * M);
    w->T = fftw_malloc(sizeof(fftw_complex) * (M / 2 + 1));
    w->gin = fftw_malloc(sizeof(fftw_complex) * ng);
    w->gout = fftw_malloc(sizeof(fftw_complex) * (size_t)j->Qmax);
    w->W = fftw_malloc(sizeof(fftw_complex) * (size_t)j->npupil * j->Pmax);
    w->xin = fftw_malloc(sizeof(fftw_complex) * (size_t)j->Fmax);
    w->xout = fftw_malloc(sizeof(fftw_complex) * (size_t)j->Fmax);
    w->Y = fftw_malloc(sizeof(fftw_complex) * (size_t)j->Fpmax);
    if (!(w->tin && w->T && w->gin && w->gout && w->W && w->xin && w->xout && w->Y))
        return 0;
    memset(w->tin, 0, sizeof(double) * M);
    memset(w->gin, 0, sizeof(fftw_complex) * ng);
    memset(w->xin, 0, sizeof(fftw_complex) * (size_t)j->Fmax);
    w->xlen = 0;
    return 1;
}

/* The pupil field of group pu for the line whose spectrum is w->T, times
 * the carrier and dp: W_q of the convolution.  The band goes into nb slots
 * of gin from slot0 on (modulo Q) and is cleared again after the FFT. */
static void pupil_field(const fast_pupil *pu, fast_work *w, fftw_complex *gin,
                        fftw_complex *W)
{
    const spv_geom *g = pu->g;
    long slot = pu->slot0;
    for (int b = 0; b < g->nb; b++) {
        long i = pu->bin[b];
        double complex t = i >= 0 ? w->T[i] : conj(w->T[-i]);
        gin[slot] = cmul(t, pu->S[b]);
        if (++slot == g->Q)
            slot = 0;
    }
    fftw_execute_dft(pu->c2c, gin, w->gout);
    slot = pu->slot0;
    for (int b = 0; b < g->nb; b++) {
        gin[slot] = 0;
        if (++slot == g->Q)
            slot = 0;
    }
    for (int q = 0; q < g->P; q++)
        W[q] = cmul(w->gout[q], pu->carrier[q]);
}

/* One view of one line: convolution, fold, inverse, |.|^2 into row j. */
static void view_row(const fast_view *v, fast_work *w, const fftw_complex *W, int j)
{
    const spv_geom *g = v->g;
    memcpy(w->xin, W, sizeof(fftw_complex) * (size_t)g->P);
    if (w->xlen > g->P)
        memset(w->xin + g->P, 0, sizeof(fftw_complex) * (size_t)(w->xlen - g->P));
    w->xlen = g->P;
    fftw_execute_dft(v->fwd, w->xin, w->xout);
    /* fold: Y_k = sum_l X_{k + l F'} H_{k + l F'}, contiguous inner loops */
    const double *x = (const double *)w->xout, *h = (const double *)v->H;
    double *y = (double *)w->Y;
    memset(y, 0, sizeof(double) * 2 * (size_t)v->Fp);
    for (int l = 0; l < g->conv_m; l++) {
        const double *xl = x + 2 * (size_t)l * v->Fp, *hl = h + 2 * (size_t)l * v->Fp;
#pragma omp simd
        for (int k = 0; k < v->Fp; k++) {
            double xr = xl[2 * k], xi = xl[2 * k + 1], hr = hl[2 * k], hi = hl[2 * k + 1];
            y[2 * k] += xr * hr - xi * hi;
            y[2 * k + 1] += xr * hi + xi * hr;
        }
    }
    fftw_execute_dft(v->inv, w->Y, w->Y);
    float *row = v->img + (size_t)j * g->cols;
    for (int c = 0; c < g->cols; c++) {
        double re = creal(w->Y[c]), im = cimag(w->Y[c]);
        row[c] = (float)(re * re + im * im);
    }
}

static void line_views(const fast_job *j, fast_work *w, const float *line, int row)
{
    const spv_geom *g0 = j->g0;
    for (int i = 0; i < g0->N; i++)
        w->tin[i] = line[i];
    fftw_execute_dft_r2c(j->r2c, w->tin, w->T);
    for (int k = 0; k < j->npupil; k++)
        pupil_field(&j->pu[k], w, w->gin, w->W + (size_t)k * j->Pmax);
    for (int i = 0; i < j->n; i++)
        view_row(&j->v[i], w, w->W + (size_t)j->v[i].pupil * j->Pmax, row);
}

sp_status spv_render_fast(sp_context *ctx, const float *frame, const spv_geom *geoms, int n,
                          float **imgs)
{
    for (int i = 0; i < n; i++)
        if (geoms[i].conv_m < 1 || geoms[i].M != geoms[0].M || geoms[i].N != geoms[0].N ||
            geoms[i].rows != geoms[0].rows)
            return sp_fail(ctx, SP_ERR_INTERNAL, "view: fast path given unlike views");
    fast_job j;
    sp_status s = job_setup(ctx, &j, geoms, n, imgs);
    if (s)
        return s;
    int nt = sp_context_threads(ctx), rows = geoms[0].rows;
    nt = nt > rows ? rows : nt < 1 ? 1 : nt;
    fast_work *w = calloc((size_t)nt, sizeof *w);
    int ok = w != NULL;
    for (int t = 0; ok && t < nt; t++)
        ok = work_alloc(&w[t], &j);
    if (ok) {
        int done = 0;
#pragma omp parallel num_threads(nt) shared(done)
        {
            fast_work *mine = &w[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 1)
            for (int r = 0; r < rows; r++) {
                line_views(&j, mine, frame + (size_t)r * geoms[0].N, r);
                int d;
#pragma omp atomic capture
                d = ++done;
                if (omp_get_thread_num() == 0)
                    sp_progress(ctx, "view", (double)d / rows);
            }
        }
    }
    for (int t = 0; w && t < nt; t++)
        work_free(&w[t]);
    free(w);
    job_free(&j);
    if (!ok)
        return sp_fail(ctx, SP_ERR_NOMEM, "view: out of memory (fast path buffers)");
    sp_progress(ctx, "view", 1.0);
    return SP_OK;
}
