/*
 * fringe_fast.c -- the fast backend: the same object sum as fringe_ref.c,
 *     U(x_i) += a(x_i) r^alpha exp(i (k r + phi - k x_i sin(theta))),
 * evaluated by a phase recurrence in 32-bit integers ("recurrence", the
 * default kernel) after block polynomials in double.  The previous kernel,
 * which evaluated the block polynomials by Horner per sample, stays as the
 * named baseline "horner" (fringe_horner.c): the benchmark times it in the
 * same process, the tests hold it to the reference, and the recurrence
 * hands it the points it cannot take (|z| below ~0.4 mm, see "Limits").
 *
 * Method.  Phases are in turns (1 turn = 2 pi rad).  Each visible run of an
 * emitter is cut into blocks of L <= 2H samples (H: below) around a centre
 * sample c (offset m = i - c, |m| <= H).  At the centre, in double:
 *   - the Taylor series of r(x_c + h) = sqrt(r_c^2 + 2 dx_c h + h^2) comes
 *     from the square-root recurrence
 *         s_0 = r_c,  s_n = (p_n - sum_{i=1}^{n-1} s_i s_{n-i}) / (2 s_0),
 *         p_1 = 2 dx_c, p_2 = 1, p_n = 0 otherwise;
 *   - the phase Phi(m) = (k r + phi - k x sin(theta)) / (2 pi) becomes a
 *     degree-5 polynomial in m whose constant term is reduced modulo 1 (the
 *     only place the ~1e5-turn phase exists);
 *   - the fall-off r^alpha becomes a degree-3 polynomial by J.C.P. Miller's
 *     power recurrence  f_n = sum_{i=1}^n ((alpha+1) i - n) s_i f_{n-i} /
 *     (n s_0), times the linear amplitude when there is one (truncated to
 *     degree 3 again);
 *   - both polynomials are re-expanded about the block's first sample and
 *     turned into forward differences with the lane stride W (below):
 *         D_n = Delta_W^n Phi(0) = sum_k b_k W^k n! S(k, n)
 *     (b_k: coefficients about the first sample; S: Stirling numbers of the
 *     second kind), and likewise A_n for the amplitude.
 * A block is W lanes (W = 16 for AVX-512, 8 otherwise) by J = L / W steps
 * (J <= J_MAX = 32; the blocks lie on the grid of multiples of W samples,
 * so that every step is one aligned vector): lane l, step j is sample
 * l + W j of the block.  Each lane's start comes from Newton's formula with
 * a fractional shift,
 *         D_n(l) = sum_{m=0}^{5-n} D_{n+m} binom(l/W, m),
 * in double, rounded to 32-bit integers in units of 2^-32 turn (levels 0-2)
 * or of 2^-(32+s) turn (levels 3-5, s <= 24 chosen per chunk of blocks so
 * that level 3 cannot overflow).  Levels 0-2 live modulo 2^32, i.e. modulo
 * one turn: every level of a forward-difference table may be reduced modulo
 * 1, because the sum that rebuilds the phase, Phi(l + W j) = sum_n
 * binom(j, n) D_n(l), has integer weights.  Then every step, per lane, in
 * integers:
 *     P_0 += P_1;  P_1 += P_2;  P_2 += round(P_3 / 2^s);
 *     P_3 += P_4;  P_4 += P_5
 * (all exact but the rounding shift), and in float: w = P_0 2^-32 in
 * [-1/2, 1/2) (turns), y = w^2, cos(2 pi w) = C(y), sin(2 pi w) = w S(y)
 * (degree 5 in y, interpolated at Chebyshev nodes; generator
 * src/fringe/fit_sincos.py), with the amplitude by the same recurrence in
 * float (A_0 += A_1; A_1 += A_2; A_2 += A_3).  No reduction, no Horner in
 * the phase, no quadrant logic.  Per sample, bipolar: 5 integer additions
 * and 1 shift, 1 conversion, 2 multiplications, 5 FMAs (cos), 3 float
 * additions and 1 FMA into the line: 18 vector operations, 17 flops, 8 of
 * them on the FMA pipes -- against the baseline's 22 operations, 38 flops,
 * 20 on the FMA pipes -- and the integer and addition work runs on the
 * other pipes beside the FMAs.
 *
 * Why it is accurate: the error of one emitter's term at one sample, as a
 * phase error (rad) or an amplitude error relative to a g(r) (a: the
 * emitter's largest amplitude), is at most the sum of
 *   (1) truncation of the degree-5 phase: by Lagrange, <= k C_6 u^6 / |z|^5
 *       for |h| <= u, C_6 = sup_t |[h^6] sqrt((t+h)^2+1)| = 1/16 (attained at
 *       t = 0; computed numerically over t in [-20, 20], larger |t| give
 *       smaller coefficients).  H is chosen per emitter so that this is
 *       <= PHASE_EPS = 1e-6 rad, with H <= RC_H_MAX = 256;
 *   (2) rounding: the integer levels of a lane's start (<= 1/2 unit each)
 *       and the rounding shift (<= 1/2 unit of level 2 per step).  After j
 *       steps these add up to at most
 *         (1/2) [1 + j + binom(j,2)] + (1/2) binom(j,3)
 *           + (1/2) [binom(j,3) + binom(j,4) + binom(j,5)] / 2^s
 *       units; the last term is kept <= R_MAX = 256 (a chunk whose s is too
 *       small is planned again with fewer steps), so with j <= 31 the sum is
 *       <= 248.5 + 2247.5 + 256 = 2752 units = 6.4e-7 turn = 4.0e-6 rad
 *       (worst case: every rounding the same way; its RMS is ~5e-7 rad);
 *   (3) the double-precision block coefficients and lane starts: < 1e-9 rad;
 *   (4) converting the 32-bit phase to float (24 bits): <= 64 units =
 *       9.4e-8 rad;
 *   (5) the float polynomials: C within 8.0e-7 of cos(2 pi w) on [-1/2, 1/2]
 *       and w S within 2.0e-7 of sin(2 pi w); evaluated in float, within
 *       1.4e-6 and 7.5e-7 (measured on a 4e5-point grid);
 *   (6) the amplitude: the cubic fall-off's Taylor remainder, <= (3/8)
 *       (u/|z|)^4 + ... <= 1.0e-6 for u <= AMP_U |z| = 0.04 |z| (the
 *       half-width rule enforces it too; exact for falloff none), and its
 *       float recurrence, <= 31 * 2^-24 + (a smaller term) <= 2.2e-6;
 * in all <= 4.0e-6 + 1.1e-6 (phase) + 1.4e-6 (cos) + 3.2e-6 (amplitude) =
 * 9.7e-6 < 1e-5 of a g(r) per emitter and sample, worst case, which
 * tests/fringe/test_fringe_kernel.c checks sample by sample.  The line sum
 * is accumulated in float, as before.  Measured against the reference:
 * relative RMS error per line about 1e-6 (docs/fringe.md, "Accuracy"),
 * against the baseline's ~6e-6; the requirement is 1e-4.
 *
 * Limits.  A block needs J >= J_MIN = 2 steps (2W samples) within the
 * bounds (1) and (6), i.e. H >= W: points with smaller H (|z| below ~0.4 mm
 * for W = 16, ~0.2 mm for W = 8) go to the baseline kernel, which handles
 * any H (H = 0: single samples, exact).  Lanes of the first and last step
 * of a run that lie outside it are masked by a zero amplitude (the line
 * buffers carry FR_PAD floats of padding and start 64-byte aligned).  The
 * integer levels use uint32_t arithmetic (defined modulo 2^32) and read P_0
 * and P_3 as int32_t, the conversion and arithmetic shift that GCC and
 * clang define as two's complement.
 *
 * Vector width is chosen at run time: the loops are plain auto-vectorisable
 * C over W-lane arrays, compiled three times with GCC target attributes
 * (x86-64-v4 = AVX-512 with W = 16, x86-64-v3 = AVX2+FMA and baseline SSE2
 * with W = 8) and picked by __builtin_cpu_supports on the running CPU (a
 * test can force each one); never -march=native.  Elsewhere (clang, other
 * CPUs) the baseline C build runs alone.  Floating-point contraction into
 * FMA is enabled for this file only: it only removes roundings; no
 * reassociation is allowed (the rounding to integers relies on it).
 *
 * References: the sum and its Nyquist restriction, scanplane.h and the seed
 * (chapter 3); power-series square root and powers (Miller's formula),
 * Knuth, TAOCP vol. 2, sec. 4.7; forward differences, Newton's formula and
 * Stirling numbers, Graham, Knuth and Patashnik, "Concrete Mathematics",
 * ch. 6; incremental evaluation of polynomials by forward differences (the
 * "phase accumulator" of direct digital synthesis), Knuth, TAOCP vol. 2,
 * sec. 4.6.4.
 */
#include "fringe/fringe.h"
#include "fringe/fringe_fast_internal.h"
#include "fringe/fringe_knots.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=fast")
#endif

static const double PHASE_EPS = 1e-6; /* rad, truncation bound per block */
static const double C6_SQRT = 0.0625; /* sup |[h^6] sqrt((t+h)^2 + 1)|   */
static const double AMP_U = 0.04;     /* block half width / |z| bound     */

enum {
    J_MAX = 32,  /* steps per block: bounds the rounding error (2)      */
    J_MIN = 2,   /* fewer steps: the baseline kernel is cheaper         */
    R_MAX = 256, /* units: the most rounding error levels 3-5 may add  */
    CHUNK = 32,  /* blocks whose coefficients are computed together     */
    W_MAX = 16   /* widest lane count                                   */
};

/* ------------------------------------------------------------------ */
/* Per-emitter constants, the instruction sets                          */
/* ------------------------------------------------------------------ */

/* The largest H with k C_6 (H pitch)^6 / |z|^5 <= PHASE_EPS, at most cap
 * (0 when not even H = 1 qualifies). */
static int block_half_width(const fr_setup *s, double z, int cap)
{
    double az = fabs(z);
    double u = pow(PHASE_EPS * az * az * az * az * az / (s->k * C6_SQRT), 1.0 / 6.0);
    double h = floor(u / s->pitch);
    /* h < 1: a point within a few um of the hologram, where even one sample
     * off-centre breaks the bound; blocks of one sample (m = 0) are exact. */
    return h < 1 ? 0 : h > cap ? cap : (int)h;
}

void fr_emit_init(const fr_setup *s, const fr_runs *it, fr_emit *em)
{
    const sp_emitter *e = it->e;
    em->e = e;
    em->x_lo = it->x_lo;
    em->x_hi = it->x_hi;
    em->x0 = e->x;
    em->z2 = e->z * e->z;
    em->st = s->sin_theta;
    em->hk = 0.5 * s->k;
    em->half_phi = 0.5 * e->phase;
    em->il = s->k / (2.0 * M_PI);
    em->phi_turns = e->phase / (2.0 * M_PI);
    em->pw[0] = 1.0;
    for (int n = 1; n < 6; n++)
        em->pw[n] = em->pw[n - 1] * s->pitch;
    em->alpha = s->alpha;
    em->w_r = s->alpha == -1.0;
    em->w_sqrt = s->alpha == -0.5;
    em->w_one = s->alpha == 0.0;
    /* Custom and knotted amplitudes are multiplied in per sample. */
    em->amp0 = e->amp.kind == SP_AMP_CUSTOM || e->amp.kind == SP_AMP_KNOTS ? 1.0
                                                                          : e->amplitude;
    em->slope = e->amp.kind == SP_AMP_LINEAR && it->x_hi > it->x_lo
                    ? (e->amp.a_end - e->amplitude) / (it->x_hi - it->x_lo)
                    : 0.0;
    em->half = block_half_width(s, e->z, FR_H_MAX);
    /* The recurrence also keeps the cubic fall-off within ~1e-6 relative:
     * its Taylor remainder is <= (3/8) (u/|z|)^4 + ... for u <= AMP_U |z|. */
    int h_amp = (int)floor(AMP_U * fabs(e->z) / s->pitch);
    int h_rc = block_half_width(s, e->z, RC_H_MAX);
    em->half_rc = h_rc < h_amp ? h_rc : h_amp;
}

static const char *const ISA_NAMES[3] = {
#if FR_X86_DISPATCH
    "x86-64 baseline (SSE2)",
#else
    "portable C",
#endif
    "x86-64-v3 (AVX2+FMA)", "x86-64-v4 (AVX-512)"};

int fr_fast_isa_available(int isa)
{
#if FR_X86_DISPATCH
    __builtin_cpu_init();
    if (isa == FR_ISA_V4)
        return __builtin_cpu_supports("x86-64-v4");
    if (isa == FR_ISA_V3)
        return __builtin_cpu_supports("x86-64-v3");
#endif
    return isa == FR_ISA_BASE;
}

int fr_pick_isa(int forced)
{
    if (forced >= FR_ISA_BASE && forced <= FR_ISA_V4 && fr_fast_isa_available(forced))
        return forced;
    return fr_fast_isa_available(FR_ISA_V4)   ? FR_ISA_V4
           : fr_fast_isa_available(FR_ISA_V3) ? FR_ISA_V3
                                              : FR_ISA_BASE;
}

const char *fr_fast_isa_name(int isa)
{
    return isa >= FR_ISA_BASE && isa <= FR_ISA_V4 ? ISA_NAMES[isa] : "unknown";
}

const char *sp_fringe_fast_isa(void)
{
#if FR_X86_DISPATCH
    return ISA_NAMES[fr_pick_isa(-1)];
#else
    return "portable C (no run-time dispatch on this platform)";
#endif
}

const char *fr_fast_kernel_name(int kernel)
{
    return kernel == FR_KERNEL_HORNER ? "horner (baseline)" : "recurrence";
}

/* ------------------------------------------------------------------ */
/* Constants of the recurrence                                          */
/* ------------------------------------------------------------------ */

#define UNITS 4294967296.0              /* 2^32 units per turn            */
#define ROUND_MAGIC_D 6755399441055744.0 /* 1.5 * 2^52                    */

/* binom(l / W, m) for lanes l < 16, m <= 5: Newton's coefficients of a
 * fractional shift by l / W strides (constant expressions). */
#define NB1(x) (x)
#define NB2(x) (NB1(x) * ((x) - 1.0) / 2.0)
#define NB3(x) (NB2(x) * ((x) - 2.0) / 3.0)
#define NB4(x) (NB3(x) * ((x) - 3.0) / 4.0)
#define NB5(x) (NB4(x) * ((x) - 4.0) / 5.0)
#define LANES16(F, W)                                                           \
    {F(0.0 / W), F(1.0 / W), F(2.0 / W), F(3.0 / W), F(4.0 / W), F(5.0 / W),    \
     F(6.0 / W), F(7.0 / W), F(8.0 / W), F(9.0 / W), F(10.0 / W), F(11.0 / W),  \
     F(12.0 / W), F(13.0 / W), F(14.0 / W), F(15.0 / W)}
#define NEWTON_TABLE(W)                                                         \
    {LANES16(NB1, W), LANES16(NB2, W), LANES16(NB3, W), LANES16(NB4, W),        \
     LANES16(NB5, W)}
static const double NEWTON_8[5][W_MAX] = NEWTON_TABLE(8.0);
static const float NEWTON_8F[3][W_MAX] = {LANES16(NB1, 8.0), LANES16(NB2, 8.0),
                                          LANES16(NB3, 8.0)};
#if FR_X86_DISPATCH
static const double NEWTON_16[5][W_MAX] = NEWTON_TABLE(16.0);
static const float NEWTON_16F[3][W_MAX] = {LANES16(NB1, 16.0), LANES16(NB2, 16.0),
                                           LANES16(NB3, 16.0)};
#endif

/* cos(2 pi w) = COS_P(y), sin(2 pi w) = w SIN_P(y), y = w^2, |w| <= 1/2:
 * degree 5 in y, interpolated at Chebyshev nodes (fit_sincos.py: within
 * 8.0e-7 and 3.9e-7 / |w| of the functions). */
#define COS_P(y)                                                                \
    (9.999991998e-01f + (y) * (-1.973897818e+01f + (y) * (6.492858784e+01f +    \
     (y) * (-8.527084363e+01f + (y) * (5.878694076e+01f + (y) * -2.106542941e+01f)))))
#define SIN_P(y)                                                                \
    (6.283184912e+00f + (y) * (-4.134158830e+01f + (y) * (8.159991362e+01f +    \
     (y) * (-7.661414030e+01f + (y) * (4.134136539e+01f + (y) * -1.246881862e+01f)))))

/* round(v) modulo 2^32, for |v| < 2^51: adding 1.5 * 2^52 leaves the
 * rounded integer in the low bits of the double (round-to-nearest mode). */
static inline __attribute__((always_inline)) uint32_t wrap32(double v)
{
    double t = v + ROUND_MAGIC_D;
    uint64_t u;
    memcpy(&u, &t, sizeof u);
    return (uint32_t)u;
}

/* The coefficients of a chunk's blocks: lane-0 forward differences. */
typedef struct rc_chunk {
    double d[6][CHUNK]; /* phase, units of 2^-32 turn                      */
    double g[4][CHUNK]; /* amplitude (times fall-off)                      */
    int shift;          /* levels 3-5 are held in units of 2^-(32+shift)   */
} rc_chunk;

/*
 * Block coefficients of nb blocks: centre x xc[b] (mm), first sample at
 * offset ms[b] from it; lane stride W.  Branch-free so that it vectorises
 * across blocks.
 */
static inline __attribute__((always_inline)) void
rc_coefficients(const fr_emit *restrict em, int nb, const double *restrict xc,
                const double *restrict ms, double W, rc_chunk *restrict q)
{
    const double x0 = em->x0, z2 = em->z2, il = em->il, st = em->st;
    const double ap1 = em->alpha + 1.0;
    const double W2 = W * W, W3 = W2 * W, W4 = W3 * W, W5 = W4 * W;
    for (int b = 0; b < nb; b++) {
        double dx = xc[b] - x0, r2 = dx * dx + z2, r = sqrt(r2);
        double inv_r = 1.0 / r, inv_2r = 0.5 * inv_r;
        /* Taylor coefficients of r(x_c + h) (square-root recurrence). */
        double s1 = dx * inv_r;
        double s2 = z2 / r2 * inv_2r; /* = (1 - s1^2) / 2r without cancellation */
        double s3 = -(2.0 * s1 * s2) * inv_2r;
        double s4 = -(2.0 * s1 * s3 + s2 * s2) * inv_2r;
        double s5 = -(2.0 * (s1 * s4 + s2 * s3)) * inv_2r;
        /* Phase at the centre (turns), reduced modulo 1. */
        double ph = il * r + em->phi_turns - il * xc[b] * st;
        double c0 = ph - ((ph + ROUND_MAGIC_D) - ROUND_MAGIC_D);
        double c1 = il * (s1 - st) * em->pw[1];
        double c2 = il * s2 * em->pw[2];
        double c3 = il * s3 * em->pw[3];
        double c4 = il * s4 * em->pw[4];
        double c5 = il * s5 * em->pw[5];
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
        double g0 = ac * f0, g1 = ac * F1 + a1 * f0, g2 = ac * F2 + a1 * F1,
               g3 = ac * F3 + a1 * F2;
        /* About the first sample (m = t + t0): b_k = sum_i binom(i, k) c_i t0^(i-k). */
        const double t = ms[b];
        double b0 = c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * c5))));
        double b1 = c1 + t * (2.0 * c2 + t * (3.0 * c3 + t * (4.0 * c4 + t * 5.0 * c5)));
        double b2 = c2 + t * (3.0 * c3 + t * (6.0 * c4 + t * 10.0 * c5));
        double b3 = c3 + t * (4.0 * c4 + t * 10.0 * c5);
        double b4 = c4 + t * 5.0 * c5;
        double h0 = g0 + t * (g1 + t * (g2 + t * g3));
        double h1 = g1 + t * (2.0 * g2 + t * 3.0 * g3);
        double h2 = g2 + t * 3.0 * g3;
        /* Forward differences with step W: Delta^n t^k at 0 = W^k n! S(k, n). */
        q->d[0][b] = UNITS * b0;
        q->d[1][b] = UNITS * (W * b1 + W2 * b2 + W3 * b3 + W4 * b4 + W5 * c5);
        q->d[2][b] = UNITS * (2.0 * W2 * b2 + 6.0 * W3 * b3 + 14.0 * W4 * b4 +
                              30.0 * W5 * c5);
        q->d[3][b] = UNITS * (6.0 * W3 * b3 + 36.0 * W4 * b4 + 150.0 * W5 * c5);
        q->d[4][b] = UNITS * (24.0 * W4 * b4 + 240.0 * W5 * c5);
        q->d[5][b] = UNITS * (120.0 * W5 * c5);
        q->g[0][b] = h0;
        q->g[1][b] = W * h1 + W2 * h2 + W3 * g3;
        q->g[2][b] = 2.0 * W2 * h2 + 6.0 * W3 * g3;
        q->g[3][b] = 6.0 * W3 * g3;
    }
}

/* One step of a block: W samples, and every lane's recurrences advanced;
 * mask (when `masked`): 1 for the lanes to add, 0 for those past the run. */
static inline __attribute__((always_inline)) void
rc_step(float *restrict re, float *restrict im, const float *restrict amp,
        const float *restrict mask, const int W, uint32_t *restrict p0,
        uint32_t *restrict p1, uint32_t *restrict p2, uint32_t *restrict p3,
        uint32_t *restrict p4, const uint32_t *restrict p5, float *restrict a0,
        float *restrict a1, float *restrict a2, const float *restrict a3,
        const int shift, const int full, const int custom, const int masked)
{
    for (int l = 0; l < W; l++) {
        float w = (float)(int32_t)p0[l] * 0x1p-32f;
        float y = w * w;
        float a = a0[l];
        if (custom)
            a *= amp[l];
        if (masked)
            a *= mask[l];
        re[l] += a * COS_P(y);
        if (full)
            im[l] += a * (w * SIN_P(y));
        p0[l] += p1[l];
        p1[l] += p2[l];
        p2[l] += (uint32_t)((int32_t)p3[l] >> shift);
        p3[l] += p4[l];
        p4[l] += p5[l];
        a0[l] += a1[l];
        a1[l] += a2[l];
        a2[l] += a3[l];
    }
}

/* LANE_MASK[W_MAX - k + l] = (l < k), HEAD_MASK[W_MAX - k + l] = (l >= k). */
static const float LANE_MASK[2 * W_MAX] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
static const float HEAD_MASK[2 * W_MAX] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                           1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};

/*
 * One block of J steps from re (im, amp) on, its lanes started from *st;
 * lanes < head of the first step and lanes >= rem of the last lie outside
 * the run and add nothing.  The lane starts come from block b of q.
 */
/*
 * The scale of levels 3-5 for a chunk: the largest shift <= 24 with
 * |P_3| 2^shift <= 2^30 over every lane and step of its blocks (at most J
 * steps), so that the signed level never overflows.  0 (plain modular
 * arithmetic) is always safe.
 */
static inline __attribute__((always_inline)) int rc_shift(const rc_chunk *restrict q,
                                                          int nb, int J)
{
    double big = 0;
    const double cj = 0.5 * J * (J - 1.0);
    for (int b = 0; b < nb; b++) {
        double d4 = fabs(q->d[4][b]), d5 = fabs(q->d[5][b]);
        double bound = fabs(q->d[3][b]) + (J + 1.0) * (d4 + d5) + (cj + 1.0) * d5;
        big = bound > big ? bound : big;
    }
    if (!(big > 0))
        return 24;
    int e;
    frexp(1073741824.0 / big, &e);
    return e - 1 < 0 ? 0 : e - 1 > 24 ? 24 : e - 1;
}

/* The phase error (units) that rounding levels 3-5 to 2^-(32+shift) can
 * cause within J steps: (1/2) sum_{n=3}^{5} binom(J-1, n) / 2^shift. */
static double rc_top_rounding(int J, int shift)
{
    double j = J - 1.0;
    double b3 = j * (j - 1) * (j - 2) / 6.0, b4 = b3 * (j - 3) / 4.0, b5 = b4 * (j - 4) / 5.0;
    b3 = b3 > 0 ? b3 : 0;
    b4 = b4 > 0 ? b4 : 0;
    b5 = b5 > 0 ? b5 : 0;
    return 0.5 * (b3 + b4 + b5) / ldexp(1.0, shift);
}

/* The lane starts of one block (rc_anchor's output, rc_body's input). */
typedef struct rc_lanes {
    uint32_t p[6][W_MAX]; /* phase levels, units of 2^-32 turn, mod 2^32 */
    float a[4][W_MAX];    /* amplitude levels                           */
} rc_lanes;

/* Each lane's start, D_n(l) = sum_m D_{n+m} binom(l/W, m), for block b of q
 * (nt, nf: Newton's coefficients for this W, double and float). */
static inline __attribute__((always_inline)) void
rc_anchor(const rc_chunk *restrict q, int b, const int W,
          const double (*restrict nt)[W_MAX], const float (*restrict nf)[W_MAX],
          rc_lanes *restrict out)
{
    const double D0 = q->d[0][b], D1 = q->d[1][b], D2 = q->d[2][b],
                 D3 = q->d[3][b], D4 = q->d[4][b], D5 = q->d[5][b];
    /* Levels 3-5 in units of 2^-(32+shift), level 3 biased by half a unit
     * of level 2 so that the shift in rc_step rounds to nearest. */
    const double S = ldexp(1.0, q->shift);
    const double D3s = S * D3, D4s = S * D4, D5s = S * D5;
    const uint32_t bias = q->shift ? (uint32_t)1 << (q->shift - 1) : 0;
    const float G0 = (float)q->g[0][b], G1 = (float)q->g[1][b],
                G2 = (float)q->g[2][b], G3 = (float)q->g[3][b];
    for (int l = 0; l < W; l++) {
        const double n1 = nt[0][l], n2 = nt[1][l], n3 = nt[2][l], n4 = nt[3][l],
                     n5 = nt[4][l];
        out->p[0][l] = wrap32(D0 + n1 * D1 + n2 * D2 + n3 * D3 + n4 * D4 + n5 * D5);
        out->p[1][l] = wrap32(D1 + n1 * D2 + n2 * D3 + n3 * D4 + n4 * D5);
        out->p[2][l] = wrap32(D2 + n1 * D3 + n2 * D4 + n3 * D5);
        out->p[3][l] = wrap32(D3s + n1 * D4s + n2 * D5s) + bias;
        out->p[4][l] = wrap32(D4s + n1 * D5s);
        out->p[5][l] = wrap32(D5s);
        const float m1 = nf[0][l], m2 = nf[1][l], m3 = nf[2][l];
        out->a[0][l] = G0 + m1 * G1 + m2 * G2 + m3 * G3;
        out->a[1][l] = G1 + m1 * G2 + m2 * G3;
        out->a[2][l] = G2 + m1 * G3;
        out->a[3][l] = G3;
    }
}

static inline __attribute__((always_inline)) void
rc_body(float *restrict re, float *restrict im, const float *restrict amp, int J,
        int head, int rem, const rc_lanes *restrict st, int shift, const int W,
        const int full, const int custom)
{
    uint32_t p0[W_MAX], p1[W_MAX], p2[W_MAX], p3[W_MAX], p4[W_MAX], p5[W_MAX];
    float a0[W_MAX], a1[W_MAX], a2[W_MAX], a3[W_MAX];
    for (int l = 0; l < W; l++) {
        p0[l] = st->p[0][l];
        p1[l] = st->p[1][l];
        p2[l] = st->p[2][l];
        p3[l] = st->p[3][l];
        p4[l] = st->p[4][l];
        p5[l] = st->p[5][l];
        a0[l] = st->a[0][l];
        a1[l] = st->a[1][l];
        a2[l] = st->a[2][l];
        a3[l] = st->a[3][l];
    }
    /* First-step and last-step masks; one step alone gets both. */
    float k0[W_MAX], k1[W_MAX];
    int rem0 = J == 1 ? rem : W;
    for (int l = 0; l < W; l++) {
        k0[l] = HEAD_MASK[W_MAX - head + l] * LANE_MASK[W_MAX - rem0 + l];
        k1[l] = LANE_MASK[W_MAX - rem + l];
    }
#define RC_STEP(j, MASK, MASKED)                                                \
    rc_step(re + (j) * W, full ? im + (j) * W : NULL, custom ? amp + (j) * W : NULL, \
            MASK, W, p0, p1, p2, p3, p4, p5, a0, a1, a2, a3, shift, full, custom, MASKED)
    RC_STEP(0, k0, 1);
    for (int j = 1; j < J - 1; j++)
        RC_STEP(j, NULL, 0);
    if (J > 1)
        RC_STEP(J - 1, k1, 1);
#undef RC_STEP
}

/*
 * One visible run [i0, i0 + n) of an emitter.  Its steps lie on the grid of
 * multiples of W samples (aligned in the line buffers): blocks of at most
 * jmax steps from A = i0 rounded down to the grid; amp (custom) holds the
 * amplitude of sample i at amp[i - A].  Coefficients are computed CHUNK
 * blocks at a time (vectorised across blocks).
 */
static inline __attribute__((always_inline)) void
rc_run(const fr_setup *s, const fr_emit *em, int i0, int n, int jmax, fr_work *w,
       const int W, const double (*nt)[W_MAX], const float (*nf)[W_MAX],
       const int full, const int custom)
{
    const int A = i0 - i0 % W, i1 = i0 + n;
    rc_chunk q;
    rc_lanes st[CHUNK];
    double xc[CHUNK], ms[CHUNK];
    int gs[CHUNK], steps[CHUNK];
    for (int g = A; g < i1;) {
        int nb, jm = jmax, next;
        for (;;) { /* plan a chunk; fewer steps if levels 3-5 round too coarsely */
            next = g;
            for (nb = 0; nb < CHUNK && next < i1; nb++) {
                int J = (i1 - next + W - 1) / W;
                steps[nb] = J < jm ? J : jm;
                gs[nb] = next;
                /* Centred on the block's full extent: |m| <= J W / 2 <= H. */
                xc[nb] = fr_sample_x(s, next + steps[nb] * W / 2);
                ms[nb] = -(double)(steps[nb] * W / 2);
                next += steps[nb] * W;
            }
            rc_coefficients(em, nb, xc, ms, (double)W, &q);
            q.shift = rc_shift(&q, nb, jm);
            if (jm <= J_MIN || rc_top_rounding(jm, q.shift) <= R_MAX)
                break;
            jm /= 2;
        }
        g = next;
        for (int b = 0; b < nb; b++)
            rc_anchor(&q, b, W, nt, nf, &st[b]);
        for (int b = 0; b < nb; b++) {
            int at = gs[b], J = steps[b];
            int head = at < i0 ? i0 - at : 0;
            int last = at + (J - 1) * W, rem = i1 - last < W ? i1 - last : W;
            rc_body(w->fre + at, full ? w->fim + at : NULL,
                    custom ? w->amp + (at - A) : NULL, J, head, rem, &st[b], q.shift, W,
                    full, custom);
        }
    }
}

typedef void (*rc_run_fn)(const fr_setup *, const fr_emit *, int, int, int, fr_work *);

typedef struct rc_kernels {
    int W;
    rc_run_fn run[2][2]; /* [full][custom] */
    sp_amp_fill_fn fill; /* knotted and linear amplitudes per sample     */
} rc_kernels;

/*
 * The per-sample amplitude of knotted (the interpolant, fringe_knots.h) and
 * linear emitters: the recurrence multiplies it in like a custom amplitude
 * (exactly, rather than folding it into the block's fall-off cubic).
 */
static inline __attribute__((always_inline)) void
rc_fill_body(const sp_emitter *e, double x_lo, double x_hi, double x_first, double dx,
             int n, float *restrict out)
{
    if (e->amp.kind == SP_AMP_KNOTS) {
        fr_knots_fill_body(e->amp.knots, e->amp.nknots, x_lo, x_hi, x_first, dx, n, out);
        return;
    }
    double a0 = fr_linear_amplitude(e, x_lo, x_hi, x_first);
    double da = fr_linear_amplitude(e, x_lo, x_hi, x_first + dx) - a0;
    for (int k = 0; k < n; k++)
        out[k] = (float)(a0 + k * da);
}

#define RC_DEFINE_RUN(sfx, ATTR, W, NT, NF, FULL, CUSTOM)                       \
    ATTR static void rc_run_##sfx##_##FULL##CUSTOM(const fr_setup *s,          \
                                                   const fr_emit *em, int i0,  \
                                                   int n, int jmax, fr_work *w) \
    {                                                                          \
        rc_run(s, em, i0, n, jmax, w, W, NT, NF, FULL, CUSTOM);                \
    }
#define RC_DEFINE_KERNELS(sfx, ATTR, W, NT, NF)                                 \
    RC_DEFINE_RUN(sfx, ATTR, W, NT, NF, 0, 0)                                   \
    RC_DEFINE_RUN(sfx, ATTR, W, NT, NF, 0, 1)                                   \
    RC_DEFINE_RUN(sfx, ATTR, W, NT, NF, 1, 0)                                   \
    RC_DEFINE_RUN(sfx, ATTR, W, NT, NF, 1, 1)                                   \
    ATTR static void rc_fill_##sfx(const sp_emitter *e, const void *params,     \
                                   double x_lo, double x_hi, double x_first,    \
                                   double dx, int n, float *out)                \
    {                                                                          \
        rc_fill_body(e, x_lo, x_hi, x_first, dx, n, out);                      \
    }                                                                          \
    static const rc_kernels rc_kernels_##sfx = {                               \
        W,                                                                     \
        {{rc_run_##sfx##_00, rc_run_##sfx##_01},                                \
         {rc_run_##sfx##_10, rc_run_##sfx##_11}},                               \
        rc_fill_##sfx};

/* The baseline build: SSE2 on x86-64, plain C elsewhere. */
RC_DEFINE_KERNELS(base, , 8, NEWTON_8, NEWTON_8F)
#if FR_X86_DISPATCH
RC_DEFINE_KERNELS(v3, __attribute__((target("arch=x86-64-v3"))), 8, NEWTON_8, NEWTON_8F)
RC_DEFINE_KERNELS(v4, __attribute__((target("arch=x86-64-v4,prefer-vector-width=512"))), 16, NEWTON_16,
                  NEWTON_16F)
#endif

static const rc_kernels *rc_kernels_for(int isa)
{
#if FR_X86_DISPATCH
    if (isa == FR_ISA_V4)
        return &rc_kernels_v4;
    if (isa == FR_ISA_V3)
        return &rc_kernels_v3;
#endif
    (void)isa;
    return &rc_kernels_base;
}

/* ------------------------------------------------------------------ */
/* The backend                                                          */
/* ------------------------------------------------------------------ */

/* Steps per block the truncation bound allows (0: use the baseline). */
static int rc_steps(const fr_emit *em, int W)
{
    int j = 2 * em->half_rc / W;
    return j < J_MIN ? 0 : j > J_MAX ? J_MAX : j;
}

static void recurrence_run(const fr_setup *s, const rc_kernels *kt, const fr_emit *em,
                           int jmax, int i0, int n, fr_work *w)
{
    const sp_emitter *e = em->e;
    sp_amp_kind kind = e->amp.kind;
    int custom = kind == SP_AMP_CUSTOM || kind == SP_AMP_KNOTS || kind == SP_AMP_LINEAR;
    fr_emit unit = *em;
    if (custom) {
        /* Sample i at amp[i - A], A = i0 rounded down to the W grid (rc_run);
         * the masked lanes before and after the run read zeros. */
        int head = i0 % kt->W;
        for (int i = 0; i < head; i++)
            w->amp[i] = 0.0f;
        (kind == SP_AMP_CUSTOM ? e->amp.fill : kt->fill)(e, e->amp.params, em->x_lo,
                                                         em->x_hi, fr_sample_x(s, i0),
                                                         s->pitch, n, w->amp + head);
        for (int i = head + n; i < head + n + kt->W; i++)
            w->amp[i] = 0.0f;
        unit.amp0 = 1.0; /* the block polynomial is the fall-off alone */
        unit.slope = 0.0;
    }
    kt->run[s->full != 0][custom](s, &unit, i0, n, jmax, w);
}

void fr_accumulate_fast(const fr_setup *s, const sp_line *line, fr_work *w)
{
    int isa = fr_pick_isa(s->fast_isa);
    const rc_kernels *kt = rc_kernels_for(isa);
    for (int j = 0; j < line->count; j++) {
        fr_emit em;
        fr_runs it;
        int i0, n;
        if (!fr_runs_begin(&it, s, &line->pts[j]))
            continue;
        fr_emit_init(s, &it, &em);
        int jmax = s->fast_kernel == FR_KERNEL_HORNER ? 0 : rc_steps(&em, kt->W);
        while (fr_runs_next(&it, &i0, &n)) {
            if (jmax)
                recurrence_run(s, kt, &em, jmax, i0, n, w);
            else
                fr_horner_run(s, isa, &em, i0, n, w);
        }
    }
}
