/*
 * view_fast.c -- the fast path of the eye views: several views of one frame
 * (a sweep of eyes or of focus depths, or a single view) computed together.
 *
 * What it computes: the direct sums of view.c (same geometry, same
 * samples), I_j(x_c) = | sum_q K(c, q) G_j(q) |^2 with
 *     K(c, q) = dp exp(i (2 pi f_c (p_q - X_e) - k (r_cq - r_c0))),
 *     r_cq = sqrt((p_q - x_c)^2 + (Z_e - z_f)^2),
 * G_j the baseband pupil field of line j.  Four things change:
 *
 * 1. Sharing.  The zero-padded spectrum of a line (the r2c FFT of M >= 2 N
 *    samples, the largest single cost of a view) depends only on the line
 *    and on M, which depends only on the eye's distance and pupil: it is
 *    computed once per line for all the views.  Views with the same pupil
 *    (a focus sweep) also share the band selection and the pupil FFT.
 *
 * 2. The pupil field, pruned.  Of the length-Q inverse DFT that carries
 *    the band to the pupil grid (period M pitch, 92 mm for Mark I) only the
 *    P samples across the pupil (3 mm) are used.  With Q = qk ql (ql a
 *    power of two, spv_geom) and the input index n = qk n1 + r:
 *        G_q = sum_{r < qk} e^{i 2 pi r q / Q} Y_r[q mod ql],
 *        Y_r[o] = sum_{n1 < ql} g[qk n1 + r] e^{i 2 pi n1 o / ql},
 *    qk FFTs of length ql on the decimated band and qk P twiddled sums:
 *    the first step of Cooley-Tukey with the second step evaluated at the
 *    outputs used only.  Exact (a reordering of the same sum); for Mark I
 *    20 x 1024 points plus 20 x 667 sums instead of one FFT of 20250.
 *    The band product writes the decimated rows itself (band_seg: each run
 *    of the band cut by rows, the band factors stored in that order), so
 *    the qk DFTs run on contiguous rows, 1.3-2 times faster in FFTW than on
 *    the strided band.
 *
 * 3. The eye's sum as a convolution.  The per-column phase r_c0 does not
 *    change |.|^2; without it K depends on x_c - p_q only:
 *        a_c = sum_q W_q h(x_c - p_q),  W_q = dp exp(i 2 pi f_c (p_q - X_e)) G_q,
 *        h(s) = exp(-i k (sqrt(s^2 + L^2) - L)),  L = Z_e - z_f.
 *    The columns are m pupil steps apart (spv_geom.conv_m: the automatic
 *    span is widened, by less than a step per column, to make it so), so
 *    with q = m q1 + r the sum splits into m polyphase convolutions,
 *        a_c = sum_{r < m} sum_{q1} W_{m q1 + r} g_r[c - q1],
 *        g_r[u] = h_{m u + P - 1 - r},  h_t = h(x_0 - p_{P-1} + t dp),
 *    t in [0, L_h), L_h = (C - 1) m + P, each a circular convolution of
 *    length Fp >= C - 1 + ceil(P / m) (fold_length): the m transforms of
 *    the components of W (W's samples m q1 + r as row r of an m x Fp
 *    array, one FFTW plan for the m rows), times the kernel's, H_r =
 *    FFT(g_r) / Fp (per view), summed over r, and one inverse FFT of
 *    length Fp gives the C columns.  A circular convolution of that length
 *    equals the linear one on the outputs used (their lags u lie in
 *    [C - Fp, C) without overlap): nothing is approximated.
 *
 * 4. Single precision per eye.  The line's spectrum (the shared r2c) and
 *    every table (band factors, twiddles, carrier, the kernel and its FFT)
 *    are computed in double; the per-eye, per-line work (band products,
 *    pupil transform, twiddled sums, convolution, inverse) runs in float
 *    (fftw3f): half the memory traffic and twice the SIMD width.  Its
 *    rounding, about 1e-7 relative per operation growing as log2 of the
 *    FFT lengths, is measured against the direct double-precision sums:
 *    largest difference 5e-7 of the image maximum over the tests'
 *    views and sweeps (tests/view/test_view_fast.c, every split of the
 *    pupil transform in tests/view/test_view_pruned.c; tolerance 2e-6),
 *    6e-7 in `bench`; relative rms 2-3.5e-7 on the demo's 7-eye sweep,
 *    whose PNGs differ in 18 of 3.2 million pixels, by one grey level.
 *    That is 1000 times below the pupil sampling's own error (3e-4 rms,
 *    docs/view.md); the .npy images are float32 already.
 *
 * Plans are taken from the process's cache (view_plans.c): planning even
 * with FFTW_ESTIMATE cost as much as a view's per-eye work.
 *
 * Tables (band factors, kernel, carrier, twiddles: ~20 000 values of
 * exp(i phi) per view) use spv_cis, a vectorised sincos (view_cis.c).
 *
 * Cost per line, Mark I at 600 mm (M = 92160, Q = 20480 = 20 x 1024,
 * P = 667, 793 columns, m = 10, Fp = 1024): one r2c of M shared (double),
 * then per view the band's nb ~ 11000 products, 20 FFTs of 1024 and 13340
 * twiddled products, 10 FFTs of 1024, 10240 products and one FFT of
 * 1024, instead of the direct path's cols x P kernel (529k sincos per
 * view) and 529k complex multiply-adds per line.  Figures: `scanplane
 * bench`, docs/view.md.
 *
 * References: the angular spectrum and the imaging model in view.c;
 * Cooley-Tukey and its pruning, polyphase decomposition, e.g. Oppenheim &
 * Schafer, "Discrete-Time Signal Processing", 9.3-9.5 and 4.7.
 */
#include "view/view_internal.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* The per-line loops (band products, twiddled sums, the convolution's
 * products) and the kernel's phases are SPV_CLONES (view_internal.h). */


/* The convolution length Fp >= n: the next power of two unless it is
 * more than 1.5 times the next 2-3-5 smooth length (FFTW took 7.4 us for
 * 10 single-precision DFTs of 1024 points, 12.2 us for 864). */
static int fold_length(double n)
{
    int smooth = (int)spv_smooth(n);
    long p2 = 1;
    while (p2 < smooth)
        p2 *= 2;
    return p2 <= 1.5 * smooth ? (int)p2 : smooth;
}

/* A plan from the process's cache (view_plans.c), to release. */
typedef struct fast_plan {
    spv_plan_kind kind;
    void *plan;
    int owned;
} fast_plan;

/* A run of band bins b0 .. b0 + n - 1 whose spectrum values are
 * T[t0 + dir (b - b0)] (conjugated when dir < 0: bins m mod M above M/2)
 * and whose pupil FFT slots slot0 + (b - b0) do not wrap. */
typedef struct band_run {
    int b0, n, dir;
    long t0, slot0;
} band_run;

#define MAX_RUNS 8 /* nb <= Q < M: the band meets each of 0, M/2, M at most
                      once and the slots wrap at most once                 */

/* The part of a run that falls in one row of the decimated pupil input:
 * slots qk (col0 + j) + row, j < n, whose spectrum values are
 * T[t0 + tstep j] (conjugated when conj) and whose band factors are
 * Sd[s0 + j]. */
typedef struct band_seg {
    int row, col0, n, conj, s0;
    long t0, tstep;
} band_seg;

/* One view. */
typedef struct fast_view {
    const spv_geom *g;
    int pupil;              /* index of the pupil group whose field it uses */
    int F, Fp;              /* convolution length F = m Fp, fold length Fp  */
    float complex *H;       /* m rows of Fp: FFT_Fp(g_r) / Fp, the polyphase
                               components of the eye's kernel               */
    fftwf_plan fwd, inv;    /* m strided forward DFTs of Fp; inverse of Fp  */
    float *img;
} fast_view;

/* Views that share one pupil field (same eye, band and pupil grid). */
typedef struct fast_pupil {
    const spv_geom *g;      /* the first view of the group                 */
    float complex *Sd;      /* nb band factors, in segment order           */
    band_seg *seg;          /* the band cut by runs and decimated rows     */
    int nseg;
    float complex *carrier; /* P: dp exp(i 2 pi f_c (p_q - X_e))           */
    float complex *tw;      /* qk x P: exp(i 2 pi r q / Q), shared by the groups
                               of one (Q, qk, P); owned when tw_owner       */
    int tw_owner;
    fftwf_plan many;        /* qk DFTs of length ql, rows in and out        */
} fast_pupil;

typedef struct fast_job {
    int n, npupil, nplan;
    fast_view *v;
    fast_pupil *pu;
    fast_plan *plans;       /* every plan taken, to release               */
    fftw_plan r2c;
    const spv_geom *g0;     /* common M, N, rows                           */
    int Qmax, Fmax, Fpmax, Pmax;
} fast_job;

/* Per-thread buffers: the line and its spectrum in double, the per-view
 * work in float.  Inputs of the out-of-place FFTs keep their zeros: a
 * pupil group writes its band slots into gin and clears them after its
 * FFT (one buffer that stays in cache, not one per group), and xin is
 * cleared only when its layout changes. */
typedef struct fast_work {
    double *tin;            /* M (zero past N)                             */
    fftw_complex *T;        /* M/2 + 1                                     */
    fftwf_complex *gin;     /* Qmax: zero but for the band being transformed */
    fftwf_complex *gout;    /* Qmax                                        */
    fftwf_complex *W;       /* npupil x Pmax: the pupil fields of the line */
    fftwf_complex *xin;     /* Fmax: m rows of Fp, zero past W's components */
    fftwf_complex *xout;    /* Fmax                                        */
    fftwf_complex *Y;       /* Fpmax                                       */
    int xm, xfp, xp;        /* the layout of xin last written (m, Fp, P)   */
} fast_work;

/* a b for finite values, without C99's NaN-recovery branch.  The result is
 * built through its two-float layout (C11 6.2.5p13) rather than CMPLXF,
 * which glibc's complex.h does not define for clang. */
static inline float complex cmulf(float complex a, float complex b)
{
    float ar = crealf(a), ai = cimagf(a), br = crealf(b), bi = cimagf(b);
    float complex r;
    float *parts = (float *)&r;
    parts[0] = ar * br - ai * bi;
    parts[1] = ar * bi + ai * br;
    return r;
}

static int same_pupil(const spv_geom *a, const spv_geom *b)
{
    return a->xe == b->xe && a->ze == b->ze && a->pupil == b->pupil && a->Q == b->Q &&
           a->qk == b->qk && a->P == b->P && a->p0 == b->p0 && a->m_lo == b->m_lo &&
           a->nb == b->nb && a->m_c == b->m_c && a->virtual_only == b->virtual_only;
}

static void *plan_for(fast_job *j, spv_plan_kind kind, int n, int howmany)
{
    fast_plan *p = &j->plans[j->nplan];
    p->kind = kind;
    if ((p->plan = spv_fft_plan(kind, n, howmany, &p->owned)))
        j->nplan++;
    return p->plan;
}

/* The polyphase components of the eye's kernel, transformed:
 *     g_r[u] = h_{m u + P - 1 - r},  h_t = h(s0 + t dp) for 0 <= t < L_h
 * (0 elsewhere), u in [C - Fp, C) stored at u mod Fp, and
 * H_r = FFT_Fp(g_r) / Fp, computed in double (setup only, with the double
 * forward plan of length Fp on buf -> out) and kept in float. */
/* ph[k] = -k (sqrt(s^2 + L^2) - L), written without cancellation, at
 * s = s0 + t dp, t = m u + off, u = k for k < C and k - Fp above (the
 * circular layout of g_r). */
SPV_CLONES static void kernel_phases(double *restrict ph, int Fp, int C, int m, long off,
                                      double s0, double dp, double kk, double L)
{
    double a = s0 + (double)off * dp, b = (double)m * dp; /* s = a + b u */
    for (int k = 0; k < Fp; k++) {
        double u = k < C ? (double)k : (double)k - Fp;
        double s = a + b * u;
        ph[k] = -kk * s * s / (sqrt(s * s + L * L) + L);
    }
}

static void fill_conv_kernel(const spv_geom *g, fast_view *v, fftw_complex *buf,
                             fftw_complex *out, fftw_plan row_fwd)
{
    int m = g->conv_m, C = g->cols, Lh = (C - 1) * m + g->P;
    double x0 = g->xf_lo + 0.5 * (g->xf_hi - g->xf_lo) / C;
    double s0 = x0 - (g->p0 + (g->P - 1) * g->dp);
    double *ph = (double *)out; /* the phases, until the FFT overwrites them */
    for (int r = 0; r < m; r++) {
        kernel_phases(ph, v->Fp, C, m, g->P - 1 - r, s0, g->dp, g->k, g->lprime);
        spv_cis(ph, v->Fp, buf);
        double inv = 1.0 / v->Fp;
        for (int k = 0; k < v->Fp; k++) {
            long u = k < C ? k : k - (long)v->Fp;
            long t = m * u + g->P - 1 - r;
            buf[k] = t >= 0 && t < Lh ? buf[k] * inv : 0;
        }
        fftw_execute_dft(row_fwd, buf, out);
        for (int k = 0; k < v->Fp; k++)
            v->H[(size_t)r * v->Fp + k] = (float complex)out[k];
    }
}

static void job_free(fast_job *j)
{
    for (int i = 0; i < j->nplan; i++)
        spv_fft_release(j->plans[i].kind, j->plans[i].plan, j->plans[i].owned);
    for (int i = 0; j->v && i < j->n; i++)
        fftwf_free(j->v[i].H);
    for (int i = 0; j->pu && i < j->npupil; i++) {
        free(j->pu[i].Sd);
        free(j->pu[i].seg);
        free(j->pu[i].carrier);
        if (j->pu[i].tw_owner)
            free(j->pu[i].tw);
    }
    free(j->v);
    free(j->pu);
    free(j->plans);
}

/* Spectrum index of bin i = m mod M, and whether it is the conjugate half. */
static long band_t_index(const spv_geom *g, long i, int *conj)
{
    *conj = i > g->M / 2; /* bin 0 and M/2 are never conjugated */
    return *conj ? g->M - i : i;
}

/* Cut the band into runs of contiguous spectrum indices and slots. */
static int band_runs(const spv_geom *g, band_run *run)
{
    long slot = (g->m_lo - g->m_c) % g->Q;
    slot = slot < 0 ? slot + g->Q : slot;
    long i = g->m_lo % g->M; /* m mod M, stepped with the bins (no division) */
    i = i < 0 ? i + g->M : i;
    int nrun = 0;
    for (int b = 0; b < g->nb;
         b++, slot = slot + 1 == g->Q ? 0 : slot + 1, i = i + 1 == g->M ? 0 : i + 1) {
        int conj;
        long t = band_t_index(g, i, &conj);
        band_run *r = nrun ? &run[nrun - 1] : NULL;
        if (r && slot != 0 && r->dir == (conj ? -1 : 1) &&
            t == r->t0 + (long)r->dir * r->n) {
            r->n++;
            continue;
        }
        if (nrun == MAX_RUNS)
            return -1;
        run[nrun++] = (band_run){b, 1, conj ? -1 : 1, t, slot};
    }
    return nrun;
}

/* exp(i 2 pi r q / Q) for r < qk, q < P: the twiddles of the pruned
 * pupil transform (angles reduced exactly: r q mod Q in integers). */
static float complex *pupil_twiddles(const spv_geom *g)
{
    float complex *tw = malloc(sizeof *tw * (size_t)g->qk * (size_t)g->P);
    double *a = malloc(sizeof *a * (size_t)g->P);
    double complex *c = malloc(sizeof *c * (size_t)g->P);
    for (int r = 0; tw && a && c && r < g->qk; r++) {
        for (long q = 0, rq = 0; q < g->P; q++) { /* rq = r q mod Q (r < Q) */
            a[q] = (2.0 * M_PI / g->Q) * (double)rq;
            rq = rq + r >= g->Q ? rq + r - g->Q : rq + r;
        }
        spv_cis(a, g->P, c);
        for (int q = 0; q < g->P; q++)
            tw[(size_t)r * g->P + q] = (float complex)c[q];
    }
    if (!a || !c) {
        free(tw);
        tw = NULL;
    }
    free(a);
    free(c);
    return tw;
}

/* Cut each run into its rows of the decimated input (slot s = qk n1 + r
 * goes to row r, column n1) and lay the band factors S out in the same
 * order, so that the per-line product reads them contiguously and writes
 * contiguous rows for the row DFTs.  At most MAX_RUNS qk segments. */
static int band_segments(const spv_geom *g, const band_run *run, int nrun,
                         const double complex *S, fast_pupil *pu)
{
    pu->seg = malloc(sizeof *pu->seg * (size_t)nrun * (size_t)g->qk);
    if (!pu->seg)
        return 0;
    int ns = 0, s0 = 0;
    for (int row = 0; row < g->qk; row++)
        for (int k = 0; k < nrun; k++) {
            const band_run *r = &run[k];
            int i0 = (int)(((row - r->slot0) % g->qk + g->qk) % g->qk);
            if (i0 >= r->n)
                continue;
            band_seg *sg = &pu->seg[ns++];
            sg->row = row;
            sg->n = (r->n - 1 - i0) / g->qk + 1;
            sg->col0 = (int)((r->slot0 + i0) / g->qk);
            sg->conj = r->dir < 0;
            sg->t0 = r->t0 + (long)r->dir * i0;
            sg->tstep = (long)r->dir * g->qk;
            sg->s0 = s0;
            for (int i = 0; i < sg->n; i++)
                pu->Sd[s0 + i] = (float complex)S[r->b0 + i0 + (long)g->qk * i];
            s0 += sg->n;
        }
    pu->nseg = ns;
    return 1;
}

/* carrier[q] = dp exp(i 2 pi f_c (p_q - X_e)) for the P pupil samples. */
static int pupil_carrier(const spv_geom *g, float complex *carrier)
{
    double *a = malloc(sizeof *a * (size_t)g->P);
    double complex *c = malloc(sizeof *c * (size_t)g->P);
    int ok = a && c;
    for (int q = 0; ok && q < g->P; q++)
        a[q] = 2.0 * M_PI * g->f_c * (g->p0 + q * g->dp - g->xe);
    if (ok)
        spv_cis(a, g->P, c);
    for (int q = 0; ok && q < g->P; q++)
        carrier[q] = (float complex)(g->dp * c[q]);
    free(a);
    free(c);
    return ok;
}

static int setup_pupil(fast_job *j, fast_pupil *pu, const spv_geom *g)
{
    pu->g = g;
    size_t nb = (size_t)(g->nb > 0 ? g->nb : 1);
    double complex *S = malloc(sizeof *S * nb);
    band_run run[MAX_RUNS];
    int nrun = band_runs(g, run);
    pu->Sd = malloc(sizeof *pu->Sd * nb);
    pu->carrier = malloc(sizeof *pu->carrier * (size_t)g->P);
    int ok = S && pu->Sd && pu->carrier && nrun >= 0;
    if (ok) {
        spv_band_factors(g, S);
        ok = band_segments(g, run, nrun, S, pu);
        ok = ok && pupil_carrier(g, pu->carrier);
        for (fast_pupil *o = j->pu; o < pu && !pu->tw; o++)
            if (o->g->Q == g->Q && o->g->qk == g->qk && o->g->P == g->P)
                pu->tw = o->tw;
        if (!pu->tw)
            pu->tw_owner = (pu->tw = pupil_twiddles(g)) != NULL;
        ok = ok && pu->tw != NULL;
    }
    free(S);
    return ok;
}

/* The convolution's plans and kernel of each view; buffers for the
 * kernel's double-precision transform. */
static int setup_convolutions(fast_job *j)
{
    fftw_complex *buf = fftw_malloc(sizeof(fftw_complex) * (size_t)j->Fpmax);
    fftw_complex *out = fftw_malloc(sizeof(fftw_complex) * (size_t)j->Fpmax);
    int ok = buf && out;
    for (int i = 0; ok && i < j->n; i++) {
        fast_view *v = &j->v[i];
        v->H = fftwf_malloc(sizeof(fftwf_complex) * (size_t)v->F);
        v->fwd = v->H ? plan_for(j, SPV_PLANF_ROWS_FORWARD, v->Fp, v->g->conv_m) : NULL;
        v->inv = v->fwd ? plan_for(j, SPV_PLANF_BACKWARD_INPLACE, v->Fp, 1) : NULL;
        fftw_plan row = v->inv ? plan_for(j, SPV_PLAN_FORWARD, v->Fp, 1) : NULL;
        if ((ok = row != NULL))
            fill_conv_kernel(v->g, v, buf, out, row);
    }
    fftw_free(buf);
    fftw_free(out);
    return ok;
}

/* Groups, lengths, plans and kernels; on the calling thread. */
static sp_status job_setup(sp_context *ctx, fast_job *j, const spv_geom *geoms, int n,
                           float **imgs)
{
    memset(j, 0, sizeof *j);
    j->n = n;
    j->g0 = &geoms[0];
    j->v = calloc((size_t)n, sizeof *j->v);
    j->pu = calloc((size_t)n, sizeof *j->pu);
    j->plans = calloc((size_t)(4 * n + 1), sizeof *j->plans); /* 4 per view; r2c */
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
            ok = setup_pupil(j, &j->pu[v->pupil], g);
        }
        v->Fp = fold_length(g->cols - 1 + ceil((double)g->P / g->conv_m));
        v->F = g->conv_m * v->Fp;
        j->Qmax = g->Q > j->Qmax ? g->Q : j->Qmax;
        j->Fmax = v->F > j->Fmax ? v->F : j->Fmax;
        j->Fpmax = v->Fp > j->Fpmax ? v->Fp : j->Fpmax;
        j->Pmax = g->P > j->Pmax ? g->P : j->Pmax;
    }
    for (int i = 0; ok && i < j->npupil; i++) {
        const spv_geom *g = j->pu[i].g;
        ok = (j->pu[i].many = plan_for(j, SPV_PLANF_ROWS_BACKWARD, g->ql, g->qk)) != NULL;
    }
    ok = ok && setup_convolutions(j);
    if (ok)
        ok = (j->r2c = plan_for(j, SPV_PLAN_R2C, j->g0->M, 1)) != NULL;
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
    fftwf_free(w->gin);
    fftwf_free(w->gout);
    fftwf_free(w->W);
    fftwf_free(w->xin);
    fftwf_free(w->xout);
    fftwf_free(w->Y);
}

static int work_alloc(fast_work *w, const fast_job *j)
{
    size_t M = (size_t)j->g0->M, ng = (size_t)j->Qmax, c = sizeof(fftwf_complex);
    w->tin = fftw_malloc(sizeof(double) * M);
    w->T = fftw_malloc(sizeof(fftw_complex) * (M / 2 + 1));
    w->gin = fftwf_malloc(c * ng);
    w->gout = fftwf_malloc(c * ng);
    w->W = fftwf_malloc(c * (size_t)j->npupil * (size_t)j->Pmax);
    w->xin = fftwf_malloc(c * (size_t)j->Fmax);
    w->xout = fftwf_malloc(c * (size_t)j->Fmax);
    w->Y = fftwf_malloc(c * (size_t)j->Fpmax);
    if (!(w->tin && w->T && w->gin && w->gout && w->W && w->xin && w->xout && w->Y))
        return 0;
    memset(w->tin, 0, sizeof(double) * M);
    memset(w->gin, 0, c * ng);
    memset(w->xin, 0, c * (size_t)j->Fmax);
    w->xm = w->xfp = w->xp = 0;
    return 1;
}

/* One segment of the band: the double spectrum rounded to float, times
 * its factors, into a contiguous part of a row of gin. */
SPV_CLONES static void segment_product(const double *restrict t, long tstep, int conj,
                                        const float *restrict s, float *restrict out, int n)
{
    float sign = conj ? -1.0f : 1.0f; /* the mirrored half, conjugated */
    for (int i = 0; i < n; i++) {
        float tr = (float)t[2 * tstep * i], ti = sign * (float)t[2 * tstep * i + 1];
        out[2 * i] = tr * s[2 * i] - ti * s[2 * i + 1];
        out[2 * i + 1] = tr * s[2 * i + 1] + ti * s[2 * i];
    }
}

/* The band of group pu times its factors into its slots of gin (qk rows
 * of ql: the decimated input of the row DFTs); zeros instead when clear. */
static void band_into_slots(const fast_pupil *pu, const fftw_complex *T, fftwf_complex *gin,
                            int clear)
{
    int ql = pu->g->ql;
    for (int k = 0; k < pu->nseg; k++) {
        const band_seg *sg = &pu->seg[k];
        float *out = (float *)(gin + (size_t)sg->row * ql + sg->col0);
        if (clear)
            memset(out, 0, sizeof(float) * 2 * (size_t)sg->n);
        else
            segment_product((const double *)(T + sg->t0), sg->tstep, sg->conj,
                            (const float *)(pu->Sd + sg->s0), out, sg->n);
    }
}

/* W += tw_r Y_r over the pupil samples q (Y_r periodic with period ql). */
SPV_CLONES static void add_twiddled(const float *restrict tw, const float *restrict y, int ql,
                                     int P, float *restrict W)
{
    for (int q0 = 0; q0 < P; q0 += ql) {
        int n = P - q0 < ql ? P - q0 : ql;
        const float *a = tw + 2 * q0;
        float *o = W + 2 * q0;
#pragma omp simd
        for (int q = 0; q < n; q++) {
            float yr = y[2 * q], yi = y[2 * q + 1], ar = a[2 * q], ai = a[2 * q + 1];
            o[2 * q] += yr * ar - yi * ai;
            o[2 * q + 1] += yr * ai + yi * ar;
        }
    }
}

/* The pupil field of group pu for the line whose spectrum is w->T, times
 * the carrier and dp: W_q of the convolution.  Only the P pupil samples of
 * the length-Q inverse DFT are needed: with Q = qk ql and the input index
 * n = qk n1 + r,
 *     G_q = sum_{r < qk} e^{i 2 pi r q / Q} Y_r[q mod ql],
 *     Y_r[o] = sum_{n1 < ql} g[qk n1 + r] e^{i 2 pi n1 o / ql}
 * (decimation in time, Cooley-Tukey's first step, with the second step's
 * qk-point DFTs evaluated only at the P outputs used). */
static void pupil_field(const fast_pupil *pu, fast_work *w, fftwf_complex *gin,
                        fftwf_complex *W)
{
    const spv_geom *g = pu->g;
    band_into_slots(pu, w->T, gin, 0);
    fftwf_execute_dft(pu->many, gin, w->gout);
    band_into_slots(pu, NULL, gin, 1);
    float *acc = (float *)W;
    memset(acc, 0, sizeof(float) * 2 * (size_t)g->P);
    for (int r = 0; r < g->qk; r++)
        add_twiddled((const float *)(pu->tw + (size_t)r * g->P),
                     (const float *)(w->gout + (size_t)r * g->ql), g->ql, g->P, acc);
    for (int q = 0; q < g->P; q++)
        W[q] = cmulf(W[q], pu->carrier[q]);
}

/* Y_k = sum_r X_r[k] H_r[k], X_r = FFT_Fp of the r-th polyphase component
 * of W (stride m), H_r the kernel's: contiguous inner loops. */
SPV_CLONES static void conv_products(const float *restrict x, const float *restrict h, int m,
                                      int Fp, float *restrict y)
{
    memset(y, 0, sizeof(float) * 2 * (size_t)Fp);
    for (int l = 0; l < m; l++) {
        const float *xl = x + 2 * (size_t)l * Fp, *hl = h + 2 * (size_t)l * Fp;
        for (int k = 0; k < Fp; k++) {
            float xr = xl[2 * k], xi = xl[2 * k + 1], hr = hl[2 * k], hi = hl[2 * k + 1];
            y[2 * k] += xr * hr - xi * hi;
            y[2 * k + 1] += xr * hi + xi * hr;
        }
    }
}

/* One view of one line: the m transforms of W's polyphase components,
 * the kernel's products summed over r, inverse, |.|^2 into row j. */
static void view_row(const fast_view *v, fast_work *w, const fftwf_complex *W, int j)
{
    const spv_geom *g = v->g;
    int m = g->conv_m;
    if (w->xm != m || w->xfp != v->Fp || w->xp != g->P) { /* another layout */
        memset(w->xin, 0, sizeof(fftwf_complex) * (size_t)(w->xm * w->xfp));
        w->xm = m;
        w->xfp = v->Fp;
        w->xp = g->P;
    }
    for (int r = 0; r < m; r++) { /* row r: W_r[q1] = W[m q1 + r] */
        fftwf_complex *row = w->xin + (size_t)r * v->Fp;
        for (int q1 = 0; m * q1 + r < g->P; q1++)
            row[q1] = W[m * q1 + r];
    }
    fftwf_execute_dft(v->fwd, w->xin, w->xout);
    conv_products((const float *)w->xout, (const float *)v->H, m, v->Fp, (float *)w->Y);
    fftwf_execute_dft(v->inv, w->Y, w->Y);
    float *row = v->img + (size_t)j * g->cols;
    for (int c = 0; c < g->cols; c++) {
        float re = crealf(w->Y[c]), im = cimagf(w->Y[c]);
        row[c] = re * re + im * im;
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
