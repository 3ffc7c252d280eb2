/*
 * fringe_facet.c -- the fringe engine's facet path: adds every
 * SP_EMIT_FACET emitter of a line to the object sum U, over its sample runs
 * (the intersection of its two ends' Nyquist intervals, within the hologram
 * and its visible regions; fringe.c resolves them).  Points never come here,
 * so the point kernels pay nothing for facets.
 *
 * What is summed.  A facet is cut into pieces (sp_facet_piece_count: one
 * for facets of the documented regime) and each piece contributes, in the
 * centre form of src/facet/facet_field.c,
 *     O(x) = G(x) exp(i (k R(x) + phase_c)),  R(x) = |(x_c - x, z_c)|,
 *     G(x) = E0 R^alpha F(alpha'(x), beta(x))        (the complex envelope),
 * times the reference's exp(-i k x sin(theta)).
 *
 * Reference backend: exactly that, sample by sample, in double
 * (sp_facet_piece_envelope and libm).
 *
 * Fast backend.  The carrier exp(i (k R + phase_c - k x sin(theta))) is the
 * field of a point source at the piece's centre; G varies slowly.  Each run
 * is cut into blocks; per block, in double, at its centre sample:
 *   - the half phase psi(m) = (k R + phase_c - k x sin theta) / 2 as a
 *     degree-5 polynomial in the sample offset m (the square-root
 *     recurrence of fringe_fast.c's method: r(x_c + h) Taylor coefficients
 *     s_1..s_5), its constant term reduced modulo pi;
 *   - G at the 4 Chebyshev nodes of the block, made into a cubic in
 *     t = (m - m_mid) / m_half in [-1, 1].
 * Per sample, in float: psi by Horner, reduced to [-pi/2, pi/2], sin and cos
 * of the reduced half phase by the polynomials of fringe_fast.c
 * (src/fringe/fit_sincos.py), cos(2 psi) = 1 - 2 s^2, sin(2 psi) = 2 s c,
 * then the complex product with the cubic G.
 * Block length: at most 2H samples with H from the Lagrange bound of the
 * degree-5 phase, k C6 u^6 / |z|^5 <= 1e-6 rad (C6 = 1/16, H <= 128), and
 * at most DALPHA |z_c| / (k |L| pitch) samples, so that alpha' moves by at
 * most DALPHA = 1 rad across a block.  F is band-limited in alpha (its
 * "frequencies" u lie in [-1/2, 1/2]), so |d^4 F / d alpha^4| <= 1/16 and
 * the cubic's interpolation error is at most DALPHA^4 / (2^4 4! 2^3 2^4)
 * ~ 2e-5 of E0 g.  Measured against the reference (tests/fringe/
 * test_fringe_facet.c): relative RMS error per line below 2e-5.
 * The sample loop is built for x86-64-v4, -v3 and the baseline and picked
 * at run time (GCC target_clones); other compilers get the portable loop.
 *
 * References: docs/facet.md; the centre form, src/facet/facet_field.c; the
 * block polynomials, src/fringe/fringe_fast.c and docs/fringe.md.
 */
#include "fringe/fringe_internal.h"
#include "scanplane/facet.h"

#include <math.h>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=fast")
#endif

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SP_SANITIZE_BUILD)
#define FF_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define FF_CLONES
#endif

enum { H_MAX = 128 };
static const double PHASE_EPS = 1e-6; /* rad, phase truncation per block */
static const double C6_SQRT = 0.0625;
static const double DALPHA = 1.0;     /* rad of alpha' per block          */

/* The options the engine evaluates facets with (the defaults). */
static sp_facet_opts engine_opts(void)
{
    sp_facet_opts o;
    sp_facet_opts_default(&o);
    return o;
}

static double falloff_alpha(const fr_setup *s)
{
    return s->alpha;
}

/* ------------------------------------------------------------------ */
/* Reference                                                            */
/* ------------------------------------------------------------------ */

static void reference_run(const fr_setup *s, const sp_emitter *e, int npieces, int i0,
                          int n, fr_work *w)
{
    for (int q = 0; q < n; q++) {
        double x = fr_sample_x(s, i0 + q), re = 0, im = 0;
        for (int p = 0; p < npieces; p++) {
            sp_facet_piece pc;
            double gr, gi, R;
            sp_facet_piece_get(e, p, npieces, &pc);
            sp_facet_piece_envelope(&pc, s->k, falloff_alpha(s), SP_FACET_BETA_EXACT, x, &gr,
                                    &gi, &R);
            double ph = s->k * R + pc.phase - s->k * x * s->sin_theta;
            double c = cos(ph), sn = sin(ph);
            re += gr * c - gi * sn;
            im += gr * sn + gi * c;
        }
        w->dre[i0 + q] += re;
        if (s->full)
            w->dim[i0 + q] += im;
    }
}

void fr_accumulate_facets_reference(const fr_setup *s, const sp_line *line, fr_work *w)
{
    sp_facet_opts o = engine_opts();
    for (int j = 0; j < line->count; j++) {
        const sp_emitter *e = &line->pts[j];
        fr_runs it;
        int i0, n;
        if (e->kind != SP_EMIT_FACET || !fr_runs_begin_any(&it, s, e))
            continue;
        int np = sp_facet_piece_count(s->d, e, &o);
        while (fr_runs_next(&it, &i0, &n))
            reference_run(s, e, np, i0, n, w);
    }
}

/* ------------------------------------------------------------------ */
/* Fast: the sample loop                                                */
/* ------------------------------------------------------------------ */

/* One block's coefficients, as the float loop uses them. */
typedef struct ff_block {
    float c[6];       /* half phase psi(m) = sum c[n] m^n, c[0] reduced    */
    float gr[4], gi[4]; /* envelope G(t) = sum g[n] t^n, t = (m - tm) ti  */
    float tm, ti;
} ff_block;

#define ROUND_MAGIC 12582912.0f
#define INV_PI_F 0.318309886183790672f
#define PI_HI_F 3.140625f
#define PI_LO_F 9.67653589793116e-4f

FF_CLONES
static void block_loop(float *restrict re, float *restrict im, int n, int m0,
                       const ff_block *restrict q, int full)
{
    const float c0 = q->c[0], c1 = q->c[1], c2 = q->c[2], c3 = q->c[3], c4 = q->c[4],
                c5 = q->c[5];
    const float r0 = q->gr[0], r1 = q->gr[1], r2 = q->gr[2], r3 = q->gr[3];
    const float i0 = q->gi[0], i1 = q->gi[1], i2 = q->gi[2], i3 = q->gi[3];
    const float tm = q->tm, ti = q->ti;
    for (int i = 0; i < n; i++) {
        float m = (float)(m0 + i);
        float psi = c0 + m * (c1 + m * (c2 + m * (c3 + m * (c4 + m * c5))));
        float t = (psi * INV_PI_F + ROUND_MAGIC) - ROUND_MAGIC;
        float h = (psi - t * PI_HI_F) - t * PI_LO_F;
        float y = h * h;
        float s = h * (1.0f + y * (-1.666665795e-1f + y * (8.333050171e-3f +
                  y * (-1.980901741e-4f + y * 2.605107635e-6f))));
        float c = 9.999999530e-1f + y * (-4.999990478e-1f + y * (4.166357316e-2f +
                  y * (-1.385362954e-03f + y * 2.315241666e-05f)));
        float cr = 1.0f - 2.0f * s * s, ci = 2.0f * s * c;
        float u = (m - tm) * ti;
        float gr = r0 + u * (r1 + u * (r2 + u * r3));
        float gi = i0 + u * (i1 + u * (i2 + u * i3));
        re[i] += gr * cr - gi * ci;
        if (full)
            im[i] += gr * ci + gi * cr;
    }
}

/* ------------------------------------------------------------------ */
/* Fast: per-block coefficients (double)                                */
/* ------------------------------------------------------------------ */

#define PI_1 3.1415927410125732
#define PI_2 (-8.742277657347586e-08)
#define PI_3 (-3.4302489988857658e-15)
#define ROUND_MAGIC_D 6755399441055744.0

/* The degree-5 half phase of the carrier about sample x_c. */
static void phase_coefficients(const fr_setup *s, const sp_facet_piece *p, double x_c,
                               ff_block *b)
{
    double hk = 0.5 * s->k, st = s->sin_theta, pitch = s->pitch;
    double dx = x_c - p->xc, z2 = p->zc * p->zc, r2 = dx * dx + z2, r = sqrt(r2);
    double inv_2r = 0.5 / r;
    double s1 = dx / r, s2 = z2 / r2 * inv_2r;
    double s3 = -(2.0 * s1 * s2) * inv_2r;
    double s4 = -(2.0 * s1 * s3 + s2 * s2) * inv_2r;
    double s5 = -(2.0 * (s1 * s4 + s2 * s3)) * inv_2r;
    double ph = hk * r + 0.5 * p->phase - hk * x_c * st;
    double t = (ph * (1.0 / M_PI) + ROUND_MAGIC_D) - ROUND_MAGIC_D;
    double red = ((ph - t * PI_1) - t * PI_2) - t * PI_3;
    double pw = pitch;
    b->c[0] = (float)red;
    b->c[1] = (float)(hk * (s1 - st) * pw);
    pw *= pitch;
    b->c[2] = (float)(hk * s2 * pw);
    pw *= pitch;
    b->c[3] = (float)(hk * s3 * pw);
    pw *= pitch;
    b->c[4] = (float)(hk * s4 * pw);
    pw *= pitch;
    b->c[5] = (float)(hk * s5 * pw);
}

/* G on the block's offsets [mlo, mhi] (relative to sample x_c) as a cubic
 * in t = (m - tm) / half: Chebyshev interpolation at 4 nodes. */
static void envelope_coefficients(const fr_setup *s, const sp_facet_piece *p, double x_c,
                                  int mlo, int mhi, ff_block *b)
{
    double tm = 0.5 * (mlo + mhi), half = 0.5 * (mhi - mlo);
    double gr[4], gi[4];
    if (!(half > 0)) {
        double R;
        sp_facet_piece_envelope(p, s->k, falloff_alpha(s), SP_FACET_BETA_EXACT,
                                x_c + tm * s->pitch, &gr[0], &gi[0], &R);
        for (int n = 0; n < 4; n++) {
            b->gr[n] = n ? 0.0f : (float)gr[0];
            b->gi[n] = n ? 0.0f : (float)gi[0];
        }
        b->tm = (float)tm;
        b->ti = 0.0f;
        return;
    }
    /* nodes t_k = cos((2k + 1) pi / 8) */
    static const double T[4] = {0.92387953251128674, 0.38268343236508978,
                                -0.38268343236508978, -0.92387953251128674};
    for (int k = 0; k < 4; k++) {
        double R;
        sp_facet_piece_envelope(p, s->k, falloff_alpha(s), SP_FACET_BETA_EXACT,
                                x_c + (tm + half * T[k]) * s->pitch, &gr[k], &gi[k], &R);
    }
    double cr[4] = {0, 0, 0, 0}, ci[4] = {0, 0, 0, 0};
    for (int k = 0; k < 4; k++) {
        double t = T[k], tj[4] = {1.0, t, 2 * t * t - 1, 4 * t * t * t - 3 * t};
        for (int j = 0; j < 4; j++) {
            double wgt = (j ? 0.5 : 0.25) * tj[j];
            cr[j] += wgt * gr[k];
            ci[j] += wgt * gi[k];
        }
    }
    /* T0 = 1, T1 = t, T2 = 2t^2 - 1, T3 = 4t^3 - 3t -> powers of t */
    double mr[4] = {cr[0] - cr[2], cr[1] - 3 * cr[3], 2 * cr[2], 4 * cr[3]};
    double mi[4] = {ci[0] - ci[2], ci[1] - 3 * ci[3], 2 * ci[2], 4 * ci[3]};
    for (int n = 0; n < 4; n++) {
        b->gr[n] = (float)mr[n];
        b->gi[n] = (float)mi[n];
    }
    b->tm = (float)tm;
    b->ti = (float)(1.0 / half);
}

/* Samples per block for piece p: the phase bound and the envelope bound. */
static int block_width(const fr_setup *s, const sp_facet_piece *p)
{
    double az = fabs(p->zc);
    double u = pow(PHASE_EPS * az * az * az * az * az / (s->k * C6_SQRT), 1.0 / 6.0);
    double h = floor(u / s->pitch);
    int width = h < 1 ? 1 : h > H_MAX ? 2 * H_MAX : 2 * (int)h;
    double len = hypot(p->lx, p->lz);
    if (len > 0) {
        double wa = floor(DALPHA * az / (s->k * len * s->pitch));
        if (wa < width)
            width = wa < 1 ? 1 : (int)wa;
    }
    return width;
}

static void fast_run(const fr_setup *s, const sp_facet_piece *p, int width, int i0, int n,
                     fr_work *w)
{
    for (int b0 = 0; b0 < n;) {
        int len = n - b0 < width ? n - b0 : width;
        int centre = i0 + b0 + len / 2;
        double x_c = fr_sample_x(s, centre);
        int m0 = -(len / 2), m1 = m0 + len - 1;
        ff_block q;
        phase_coefficients(s, p, x_c, &q);
        envelope_coefficients(s, p, x_c, m0, m1, &q);
        int at = i0 + b0;
        block_loop(w->fre + at, s->full ? w->fim + at : NULL, len, m0, &q, s->full);
        b0 += len;
    }
}

void fr_accumulate_facets_fast(const fr_setup *s, const sp_line *line, fr_work *w)
{
    sp_facet_opts o = engine_opts();
    for (int j = 0; j < line->count; j++) {
        const sp_emitter *e = &line->pts[j];
        fr_runs it;
        int i0, n;
        if (e->kind != SP_EMIT_FACET || !fr_runs_begin_any(&it, s, e))
            continue;
        int np = sp_facet_piece_count(s->d, e, &o);
        for (int p = 0; p < np; p++) {
            sp_facet_piece pc;
            sp_facet_piece_get(e, p, np, &pc);
            int width = block_width(s, &pc);
            fr_runs_begin_any(&it, s, e);
            while (fr_runs_next(&it, &i0, &n))
                fast_run(s, &pc, width, i0, n, w);
        }
    }
}
