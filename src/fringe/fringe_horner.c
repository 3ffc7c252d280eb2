/*
 * fringe_horner.c -- the fast backend's baseline kernel ("horner", the
 * fast backend's only kernel until the phase recurrence of fringe_fast.c
 * replaced it): the same object sum as fringe_ref.c,
 *     U(x_i) += a(x_i) r^alpha exp(i (k r + phi - k x_i sin(theta))),
 * evaluated with a block-polynomial phase and single-precision trigonometry.
 * It stays (1) as the named baseline that `scanplane bench` times beside the
 * recurrence in the same process and the tests hold to the reference, and
 * (2) for points so close to the hologram (|z| below ~0.2 mm) that the
 * recurrence's blocks would be shorter than two vector steps.
 *
 * Method (why it is accurate).  The phase k r reaches ~1e6 rad, so it cannot
 * be formed in float.  Each visible run of an emitter is cut into blocks of
 * at most 2H samples around a centre sample c (x_c, offset m = i - c, |m| <= H;
 * 2H = 256 at most, a multiple of the vector width; H = 0 means single
 * samples).  At the centre, in double:
 *   - the Taylor series of r(x_c + h) = sqrt(r_c^2 + 2 dx_c h + h^2) comes
 *     from the square-root recurrence
 *         s_0 = r_c,  s_n = (p_n - sum_{i=1}^{n-1} s_i s_{n-i}) / (2 s_0),
 *         p_1 = 2 dx_c, p_2 = 1, p_n = 0 otherwise;
 *   - the half phase psi(m) = (k r + phi - k x sin(theta)) / 2 becomes a
 *     degree-5 polynomial in m, whose constant term is reduced modulo pi in
 *     double (the only place the large phase exists);
 *   - the fall-off r^alpha becomes a degree-3 polynomial by J.C.P. Miller's
 *     power recurrence  f_n = sum_{i=1}^n ((alpha+1) i - n) s_i f_{n-i} /
 *     (n s_0), times the linear amplitude when there is one.
 * Truncation bound: by Lagrange, |error of the degree-5 phase| <=
 * k C_6 u^6 / |z|^5 for |h| <= u, where C_6 = sup_t |[h^6] sqrt((t+h)^2+1)|
 * = 1/16 (attained at t = 0; computed numerically over t in [-10, 10], the
 * coefficients of larger |t| are smaller).  H is chosen per emitter so that
 * this is <= PHASE_EPS = 1e-6 rad (fr_emit_init, fringe_fast.c), and at most
 * FR_H_MAX = 128 so that the float half phase stays below ~(pi/2)(H_MAX + 1) ~ 203 rad, where one float ulp is
 * 1.5e-5 rad: that rounding, not the truncation, dominates the error (a few
 * 1e-6 relative RMS; H_MAX = 64 halves it and costs ~25% speed, 256 doubles
 * it).  The fall-off polynomial's relative error is ~(u/r)^4 < 1e-6.
 *
 * Per sample, in float: psi by Horner, psi reduced to h in [-pi/2, pi/2] by
 * a rounded multiple of pi (Cody-Waite split 3.140625 + 9.6765e-4, exact
 * for |multiple| < 2^8), s = sin(h) by an odd polynomial to h^9 interpolated
 * at Chebyshev nodes in h^2 (relative error 4.3e-9, below float rounding;
 * generator: src/fringe/fit_sincos.py), then
 *     cos(2 psi) = 1 - 2 s^2,   sin(2 psi) = 2 s cos(h)
 * which hold whatever multiple of pi was removed (the signs cancel), so no
 * quadrant bookkeeping is needed.  cos(h) is the even polynomial to h^8
 * from the same generator (error 4.7e-8).  Measured against the reference: relative RMS error per
 * line at most 6.8e-6 (when it was the only kernel) on the random scenes of tests/fringe/test_fringe_fast.c
 * (docs/fringe.md), inside the 1e-4 requirement.
 *
 * Vector width is chosen at run time: the sample loop and the coefficient
 * loop are plain auto-vectorisable loops compiled three times with GCC target
 * attributes (x86-64-v4 = AVX-512, x86-64-v3 = AVX2+FMA, baseline SSE2) and
 * picked from a table by __builtin_cpu_supports on the running CPU (a test
 * can force each one); never -march=native.  Elsewhere the baseline C build
 * runs alone.
 * Floating-point contraction into FMA is enabled for this file only: it only
 * removes roundings (every formula above is written so that fused or unfused
 * evaluation both meet the bounds), and no reassociation is allowed.
 *
 * References: the sum and its Nyquist restriction, scanplane.h and the seed
 * (chapter 3); power-series square root and powers (Miller's formula),
 * Knuth, TAOCP vol. 2, sec. 4.7; Cody-Waite reduction, Muller, "Elementary
 * Functions", ch. 11.
 */
#include "fringe/fringe.h"
#include "fringe/fringe_fast_internal.h"
#include "fringe/fringe_knots.h"

#include <math.h>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=fast")
#endif

/* Coefficients of one block, as the float loop uses them. */
typedef struct fr_coef {
    float c[6]; /* half phase psi(m) = sum c[n] m^n, c[0] in [-pi/2, pi/2] */
    float a[4]; /* amplitude a(m) g(r(m)) = sum a[n] m^n                  */
} fr_coef;

/* ------------------------------------------------------------------ */
/* The sample loop                                                      */
/* ------------------------------------------------------------------ */

#define ROUND_MAGIC 12582912.0f /* 1.5 * 2^23: x + M - M rounds to integer */
#define INV_PI_F 0.318309886183790672f
#define PI_HI_F 3.140625f               /* 8 significant bits          */
#define PI_LO_F 9.67653589793116e-4f    /* pi - PI_HI_F                */

static inline __attribute__((always_inline)) void
block_loop(float *restrict re, float *restrict im, const float *restrict amp,
           int n, int m0, const fr_coef *restrict q, int full, int custom)
{
    const float c0 = q->c[0], c1 = q->c[1], c2 = q->c[2], c3 = q->c[3],
                c4 = q->c[4], c5 = q->c[5];
    const float a0 = q->a[0], a1 = q->a[1], a2 = q->a[2], a3 = q->a[3];
    for (int i = 0; i < n; i++) {
        float m = (float)(m0 + i);
        float psi = c0 + m * (c1 + m * (c2 + m * (c3 + m * (c4 + m * c5))));
        float t = (psi * INV_PI_F + ROUND_MAGIC) - ROUND_MAGIC;
        float h = (psi - t * PI_HI_F) - t * PI_LO_F;
        float y = h * h;
        float s = h * (1.0f + y * (-1.666665795e-1f + y * (8.333050171e-3f +
                  y * (-1.980901741e-4f + y * 2.605107635e-6f))));
        float a = a0 + m * (a1 + m * (a2 + m * a3));
        if (custom)
            a *= amp[i];
        re[i] += a * (1.0f - 2.0f * s * s);
        if (full) {
            float c = 9.999999530e-1f + y * (-4.999990478e-1f + y * (4.166357316e-2f +
                      y * (-1.385362954e-03f + y * 2.315241666e-05f)));
            im[i] += a * (2.0f * s * c);
        }
    }
}

/* ------------------------------------------------------------------ */
/* Block coefficients (double, vectorised over the blocks of a chunk)   */
/* ------------------------------------------------------------------ */

enum { CHUNK = 32 }; /* blocks whose coefficients are computed together */

/* Coefficients of CHUNK blocks, structure of arrays for the loops. */
typedef struct fr_chunk {
    float c[6][CHUNK];
    float a[4][CHUNK];
} fr_chunk;

/* Cody-Waite split of pi in float-sized parts: t * PI_1 and t * PI_2 are
 * exact in double for |t| < 2^29 (half phases up to ~1.6e9 rad). */
#define PI_1 3.1415927410125732
#define PI_2 (-8.742277657347586e-08)
#define PI_3 (-3.4302489988857658e-15)
#define ROUND_MAGIC_D 6755399441055744.0 /* 1.5 * 2^52 */

/*
 * Coefficients of nb blocks centred at xc[b] (mm), see the file comment.
 * Branch-free so that it vectorises across blocks.
 */
static inline __attribute__((always_inline)) void
chunk_body(const fr_emit *restrict em, int nb, const double *restrict xc,
           fr_chunk *restrict q)
{
    const double x0 = em->x0, z2 = em->z2, hk = em->hk, st = em->st;
    const double ap1 = em->alpha + 1.0;
    for (int b = 0; b < nb; b++) {
        double dx = xc[b] - x0, r2 = dx * dx + z2, r = sqrt(r2);
        double inv_r = 1.0 / r, inv_2r = 0.5 * inv_r;
        /* Taylor coefficients of r(x_c + h) (square-root recurrence). */
        double s1 = dx * inv_r;
        double s2 = z2 / r2 * inv_2r; /* = (1 - s1^2) / 2r without cancellation */
        double s3 = -(2.0 * s1 * s2) * inv_2r;
        double s4 = -(2.0 * s1 * s3 + s2 * s2) * inv_2r;
        double s5 = -(2.0 * (s1 * s4 + s2 * s3)) * inv_2r;
        /* Half phase at the centre, reduced modulo pi (the only large number). */
        double ph = hk * r + em->half_phi - hk * xc[b] * st;
        double t = (ph * (1.0 / M_PI) + ROUND_MAGIC_D) - ROUND_MAGIC_D;
        double red = ((ph - t * PI_1) - t * PI_2) - t * PI_3;
        q->c[0][b] = (float)red;
        q->c[1][b] = (float)(hk * (s1 - st) * em->pw[1]);
        q->c[2][b] = (float)(hk * s2 * em->pw[2]);
        q->c[3][b] = (float)(hk * s3 * em->pw[3]);
        q->c[4][b] = (float)(hk * s4 * em->pw[4]);
        q->c[5][b] = (float)(hk * s5 * em->pw[5]);
        /* Fall-off r^alpha by Miller's power recurrence
         * f_n = sum_{i=1}^n ((alpha+1) i - n) s_i f_{n-i} / (n r). */
        double f0 = em->w_r * inv_r + em->w_sqrt * sqrt(inv_r) + em->w_one;
        double f1 = (ap1 - 1.0) * s1 * f0 * inv_r;
        double f2 = ((ap1 - 2.0) * s1 * f1 + (2.0 * ap1 - 2.0) * s2 * f0) * inv_r * 0.5;
        double f3 = ((ap1 - 3.0) * s1 * f2 + (2.0 * ap1 - 3.0) * s2 * f1 +
                     (3.0 * ap1 - 3.0) * s3 * f0) * inv_r * (1.0 / 3.0);
        /* Times the amplitude a_c + a_1 m. */
        double ac = em->amp0 + em->slope * (xc[b] - em->x_lo), a1 = em->slope * em->pw[1];
        double F1 = f1 * em->pw[1], F2 = f2 * em->pw[2], F3 = f3 * em->pw[3];
        q->a[0][b] = (float)(ac * f0);
        q->a[1][b] = (float)(ac * F1 + a1 * f0);
        q->a[2][b] = (float)(ac * F2 + a1 * F1);
        q->a[3][b] = (float)(ac * F3 + a1 * F2);
    }
}

/* ------------------------------------------------------------------ */
/* One build of the loops per instruction set, picked at run time       */
/* ------------------------------------------------------------------ */

typedef struct fr_kernels {
    void (*bipolar)(float *restrict, int, int, const fr_coef *restrict);
    void (*full)(float *restrict, float *restrict, int, int, const fr_coef *restrict);
    void (*bipolar_amp)(float *restrict, const float *restrict, int, int,
                        const fr_coef *restrict);
    void (*full_amp)(float *restrict, float *restrict, const float *restrict, int,
                     int, const fr_coef *restrict);
    void (*coefficients)(const fr_emit *restrict, int, const double *restrict,
                         fr_chunk *restrict);
} fr_kernels;

#define FR_DEFINE_KERNELS(sfx, ATTR)                                           \
    ATTR static void bipolar_##sfx(float *restrict re, int n, int m0,          \
                                   const fr_coef *restrict q)                  \
    {                                                                          \
        block_loop(re, NULL, NULL, n, m0, q, 0, 0);                            \
    }                                                                          \
    ATTR static void full_##sfx(float *restrict re, float *restrict im, int n, \
                                int m0, const fr_coef *restrict q)             \
    {                                                                          \
        block_loop(re, im, NULL, n, m0, q, 1, 0);                              \
    }                                                                          \
    ATTR static void bipolar_amp_##sfx(float *restrict re,                     \
                                       const float *restrict amp, int n,       \
                                       int m0, const fr_coef *restrict q)      \
    {                                                                          \
        block_loop(re, NULL, amp, n, m0, q, 0, 1);                             \
    }                                                                          \
    ATTR static void full_amp_##sfx(float *restrict re, float *restrict im,    \
                                    const float *restrict amp, int n, int m0,  \
                                    const fr_coef *restrict q)                 \
    {                                                                          \
        block_loop(re, im, amp, n, m0, q, 1, 1);                               \
    }                                                                          \
    ATTR static void coefficients_##sfx(const fr_emit *restrict em, int nb,    \
                                        const double *restrict xc,             \
                                        fr_chunk *restrict q)                  \
    {                                                                          \
        chunk_body(em, nb, xc, q);                                             \
    }                                                                          \
    static const fr_kernels kernels_##sfx = {bipolar_##sfx, full_##sfx,        \
                                             bipolar_amp_##sfx, full_amp_##sfx, \
                                             coefficients_##sfx};

/* The baseline build: SSE2 on x86-64, plain C elsewhere. */
FR_DEFINE_KERNELS(base, )
#if FR_X86_DISPATCH
FR_DEFINE_KERNELS(v3, __attribute__((target("arch=x86-64-v3"))))
FR_DEFINE_KERNELS(v4, __attribute__((target("arch=x86-64-v4"))))
#endif

static const fr_kernels *kernels_for(int isa)
{
#if FR_X86_DISPATCH
    if (isa == FR_ISA_V4)
        return &kernels_v4;
    if (isa == FR_ISA_V3)
        return &kernels_v3;
#endif
    (void)isa;
    return &kernels_base;
}

/* ------------------------------------------------------------------ */
/* Runs and blocks                                                      */
/* ------------------------------------------------------------------ */

static void run_block(const fr_setup *s, const fr_kernels *kt, const fr_chunk *q,
                      int b, float *re, float *im, const float *amp, int len, int m0,
                      int custom)
{
    fr_coef c;
    for (int n = 0; n < 6; n++)
        c.c[n] = q->c[n][b];
    for (int n = 0; n < 4; n++)
        c.a[n] = q->a[n][b];
    if (custom && s->full)
        kt->full_amp(re, im, amp, len, m0, &c);
    else if (custom)
        kt->bipolar_amp(re, amp, len, m0, &c);
    else if (s->full)
        kt->full(re, im, len, m0, &c);
    else
        kt->bipolar(re, len, m0, &c);
}

void fr_horner_run(const fr_setup *s, int isa, const fr_emit *em, int i0, int n,
                   fr_work *w)
{
    const fr_kernels *kt = kernels_for(isa);
    const sp_emitter *e = em->e;
    /* Knots are filled per sample and multiplied in like a custom amplitude
     * (fr_emit_init makes the block amplitude 1 for both). */
    int knots = e->amp.kind == SP_AMP_KNOTS;
    int custom = e->amp.kind == SP_AMP_CUSTOM || knots;
    /* Even widths (256 at most) keep the vector loop free of remainders;
     * offsets m = -len/2 .. len - 1 - len/2 stay within +-H. */
    int width = em->half > 0 ? 2 * em->half : 1;
    if (custom)
        (knots ? fr_knots_fill : e->amp.fill)(e, e->amp.params, em->x_lo, em->x_hi,
                                              fr_sample_x(s, i0), s->pitch, n, w->amp);
    fr_chunk q;
    double xc[CHUNK];
    int start[CHUNK], len[CHUNK];
    for (int b0 = 0; b0 < n;) {
        int nb = 0;
        for (; nb < CHUNK && b0 < n; nb++) {
            len[nb] = n - b0 < width ? n - b0 : width;
            start[nb] = b0;
            xc[nb] = fr_sample_x(s, i0 + b0 + len[nb] / 2);
            b0 += len[nb];
        }
        kt->coefficients(em, nb, xc, &q);
        for (int b = 0; b < nb; b++) {
            int at = i0 + start[b];
            run_block(s, kt, &q, b, w->fre + at, s->full ? w->fim + at : NULL,
                      custom ? w->amp + start[b] : NULL, len[b],
                      -(len[b] / 2), custom);
        }
    }
}

