/*
 * facet_field.c -- the field of one facet on the hologram line, in closed
 * form (the seed's section 6.2, eqs. 6.3-6.6, derived again).
 *
 * What it computes.  A facet from P1 to P2 = P1 + L radiating uniformly,
 * total amplitude E0, phase phi, tilt psi, seen from X = (x, 0):
 *     E(x) = integral_0^1 E0 g(r(t)) exp(i (k r(t) + phi + psi t)) dt,
 *     r(t) = |P1 + t L - X|.
 *
 * The centre form (default).  With u = t - 1/2 in [-1/2, 1/2], q = the
 * vector from X to the centre, R = |q|, q^ = q / R:
 *     r(u) = R + u (L.q^) + u^2 (|L|^2 - (L.q^)^2) / (2R) + O(u^3)
 * (the exact second-order Taylor coefficient: the seed kept |L|^2 / 2R,
 * dropping the -(L.q^)^2 / 2R that the second term of sqrt(1 + eps) gives,
 * which is wrong for a facet along the line of sight), and the fall-off
 * g = r^alpha_f varies as R^alpha_f exp(alpha_f u (L.q^) / R) to first
 * order.  So
 *     E(x) = E0 R^alpha_f exp(i (k R + phi + psi/2)) F(a, b),
 *     a = k L.q^ + psi - i alpha_f (L.q^) / R,   b = k |L x q^|^2 / (2R) >= 0,
 *     F(a, b) = integral_{-1/2}^{1/2} exp(i (a u + b u^2)) du.
 * Completing the square (s = a / 2b, c = sqrt(-i b) = sqrt(b) e^{-i pi/4},
 * so that -(c v)^2 = i b v^2):
 *     F = exp(-i b s^2) sqrt(pi) / (2c) [erf(c (s + 1/2)) - erf(c (s - 1/2))]
 * (eq. 6.6 in this project's sign convention: the arguments lie on the
 * -45-degree line, the seed's on the +45).  F is even in a, so Re a >= 0 is
 * assumed.  Regimes, each exact to ~1e-13 (tests/facet/test_facet_field.c):
 *   - b < 0.1, |a| <= 4: the double Taylor series
 *         F = sum_{n,l} (i b)^n (-a^2)^l / (n! (2l)!) 2^{-2n-2l} / (2n+2l+1);
 *   - b < 0.1, |a| > 4: F = sum_n (i b)^n / n! M_2n(a), the moments
 *     M_m = integral u^m e^{i a u} du by upward recurrence (stable: the error
 *     grows by m / |a| per step, at most 12!/4^12 ~ 30 in all).  This is the
 *     beta -> 0 guard: its first term is the first-order, sinc-like limit
 *     M_0 = sin(a/2) / (a/2), where the erf formula would subtract two
 *     nearly equal numbers and carry a phase b s^2 = a^2 / 4b that grows
 *     without bound;
 *   - b >= 0.1, Re a > b (the stationary point u* = -a/2b outside the facet):
 *     both erf arguments have Re > 0 and erf(w) = 1 - exp(-w^2) erfcx(w):
 *         F = sqrt(pi) / (2c) e^{i b/4} [e^{-i a/2} erfcx(c (s - 1/2))
 *                                        - e^{+i a/2} erfcx(c (s + 1/2))],
 *     no cancellation and no large phase (the two edge waves of the facet);
 *   - b >= 0.1, Re a <= b: the erf difference above, whose arguments then
 *     have opposite signs (libcerf takes erf(-z) = -erf(z) in its stride):
 *     the magnitudes add.
 *
 * Accuracy of the expansion itself (the only approximation): the cubic term
 * of r(u) is R u^3 a (a^2 - b) / 2 with a = L.q / R^2, b = |L|^2 / R^2, at
 * most |u|^3 |L|^3 / (3 sqrt(3) R^2); with |u| <= 1/2 the phase error is at
 * most k |L|^3 / (24 sqrt(3) R^2), 6e-4 rad for a 100 um facet at 20 mm
 * (Mark I).  Longer facets (hand-written ones) are cut into n equal pieces
 * so that each stays below split_tol (0.01 rad) and below |L| / R = 0.05
 * (the fall-off's exponential form is then good to ~3e-4).  The measured
 * error against quadrature is mapped in docs/facet.md.
 *
 * The seed form (an option): eqs. 6.4-6.6 as the seed wrote them: expanded
 * about end 1 (p = P1 - X, t in [0, 1]), g(|p|) constant, the seed's or the
 * exact beta, F1 = integral_0^1 exp(i (a t + b t^2)) dt as the difference of
 * two erfs on the 45-degree line with the phase exp(-i a^2 / 4b) in front,
 * erf(-z) = -erf(z) where an argument leaves the first quadrant, and the
 * first-order limit (e^{ia} - 1) / (ia) below b = 1e-6.  Its error is
 * mapped beside the centre form's in docs/facet.md.
 *
 * References: the seed, section 6.2 and Appendix B; DLMF 7.2 (erf, erfcx),
 * 7.4 (symmetry); Abramowitz & Stegun 7.4.32 (the Fresnel-type integral).
 */
#include "scanplane/facet.h"
#include "facet/facet_internal.h"

#include <math.h>

static const double B_SERIES = 0.1;   /* below: series in b              */
static const double A_TAYLOR = 4.0;   /* below: Taylor series in a too   */
static const double SEED_B_GUARD = 1e-6;
static const double SPLIT_LR = 0.05;  /* largest |L| / R of a piece       */
static const double SQRT_PI = 1.77245385090551602730;

void sp_facet_opts_default(sp_facet_opts *o)
{
    o->form = SP_FACET_FORM_CENTRE;
    o->beta = SP_FACET_BETA_EXACT;
    o->erf = SP_FACET_ERF_LIBCERF;
    o->asym_terms = 8;
    o->split_tol = 0.01;
}

double fc_falloff_alpha(const sp_display *d)
{
    return d->falloff == SP_FALLOFF_INVERSE_R        ? -1.0
           : d->falloff == SP_FALLOFF_INVERSE_SQRT_R ? -0.5
                                                     : 0.0;
}

/* r^alpha for the three fall-offs. */
static double falloff(double alpha, double r)
{
    return alpha == -1.0 ? 1.0 / r : alpha == -0.5 ? 1.0 / sqrt(r) : 1.0;
}

/* ------------------------------------------------------------------ */
/* F(a, b) by regime                                                    */
/* ------------------------------------------------------------------ */

/* b < B_SERIES, |a| <= A_TAYLOR: the double Taylor series.  Terms in l fall
 * like (|a|/2)^2l / (2l)!, below 3e-17 at l = 13 for |a| = 4; terms in n
 * like (b/4)^n / n!, below 1e-17 at n = 7 for b = 0.1. */
static double complex F_double_series(double complex a, double b)
{
    double complex sum = 0.0, cn = 1.0, ma = -a * a * 0.25;
    for (int n = 0; n < 9; n++) {
        double complex dl = 1.0;
        for (int l = 0; l < 16; l++) {
            sum += cn * dl / (2.0 * n + 2.0 * l + 1.0);
            dl *= ma / ((2.0 * l + 1.0) * (2.0 * l + 2.0));
        }
        cn *= I * b * 0.25 / (n + 1.0);
        if (cabs(cn) < 1e-18)
            break;
    }
    return sum;
}

/* b < B_SERIES, |a| > A_TAYLOR: sum_n (ib)^n / n! M_2n(a) with the moments
 * M_m(a) = integral_{-1/2}^{1/2} u^m e^{iau} du by upward recurrence. */
static double complex F_moment_series(double complex a, double b)
{
    double complex ep = cexp(0.5 * I * a), em = cexp(-0.5 * I * a), inv = 1.0 / (I * a);
    double complex m = (ep - em) * inv, sum = m, cn = 1.0;
    double half = 1.0; /* (1/2)^j */
    for (int j = 1; j <= 16; j++) {
        half *= 0.5;
        double sgn = (j & 1) ? -1.0 : 1.0; /* (-1/2)^j = sgn half */
        m = (half * ep - sgn * half * em) * inv - (double)j * inv * m;
        if (j & 1)
            continue;
        int n = j / 2;
        cn *= I * b / n;
        sum += cn * m;
        /* |M_2n| <= 2^-2n e^{|Im a|/2} / (2n+1): stop on the bound, not on
         * a term that happens to be small. */
        if (cabs(cn) * half * exp(0.5 * fabs(cimag(a))) / (j + 1.0) < 1e-18)
            break;
    }
    return sum;
}

/* b >= B_SERIES, Re a > b: the edge-wave form with erfcx. */
static double complex F_outside(double complex a, double b)
{
    double sb = sqrt(b);
    double complex c = sb * (0.70710678118654752440 - 0.70710678118654752440 * I);
    double complex s = a / (2.0 * b);
    double complex wlo = c * (s - 0.5), whi = c * (s + 0.5);
    double complex edge = cexp(-0.5 * I * a) * fc_erfcx(wlo) - cexp(0.5 * I * a) * fc_erfcx(whi);
    return SQRT_PI / (2.0 * c) * cexp(0.25 * I * b) * edge;
}

/* b >= B_SERIES, Re a <= b: the stationary point is on the facet. */
static double complex F_inside(double complex a, double b)
{
    double sb = sqrt(b);
    double complex c = sb * (0.70710678118654752440 - 0.70710678118654752440 * I);
    double complex s = a / (2.0 * b);
    double complex diff = fc_erf(c * (s + 0.5)) - fc_erf(c * (s - 0.5));
    return cexp(-I * b * s * s) * SQRT_PI / (2.0 * c) * diff;
}

double complex fc_facet_F(double complex a, double b)
{
    if (creal(a) < 0)
        a = -a; /* F(-a, b) = F(a, b): substitute u -> -u */
    if (!(b >= B_SERIES))
        return cabs(a) <= A_TAYLOR ? F_double_series(a, b) : F_moment_series(a, b);
    return creal(a) > b ? F_outside(a, b) : F_inside(a, b);
}

void sp_facet_F(double a_re, double a_im, double b, double *re, double *im)
{
    double complex f = fc_facet_F(a_re + I * a_im, b < 0 ? 0.0 : b);
    *re = creal(f);
    *im = cimag(f);
}

/* ------------------------------------------------------------------ */
/* Pieces and the centre form                                           */
/* ------------------------------------------------------------------ */

int sp_facet_piece_count(const sp_display *d, const sp_emitter *e,
                         const sp_facet_opts *o)
{
    if (e->kind != SP_EMIT_FACET || !(o->split_tol > 0))
        return 1;
    double lx = e->x2 - e->x, lz = e->z2 - e->z, len = hypot(lx, lz);
    double rmin = fmin(fabs(e->z), fabs(e->z2));
    if (!(len > 0) || !(rmin > 0))
        return 1;
    double bound = sp_display_k(d) * len * len * len / (24.0 * sqrt(3.0) * rmin * rmin);
    double n = fmax(cbrt(bound / o->split_tol), len / (SPLIT_LR * rmin));
    n = ceil(n);
    return n <= 1 ? 1 : n > (1 << 20) ? (1 << 20) : (int)n;
}

void sp_facet_piece_get(const sp_emitter *e, int i, int n, sp_facet_piece *p)
{
    double lx = 0, lz = 0, tilt = 0;
    if (e->kind == SP_EMIT_FACET) {
        lx = e->x2 - e->x;
        lz = e->z2 - e->z;
        tilt = e->tilt;
    }
    double tc = (i + 0.5) / n;
    p->xc = e->x + tc * lx;
    p->zc = e->z + tc * lz;
    p->lx = lx / n;
    p->lz = lz / n;
    p->amplitude = e->amplitude / n;
    p->phase = e->phase + tilt * tc;
    p->tilt = tilt / n;
}

double complex fc_piece_envelope(const sp_facet_piece *p, double k, double alpha_f,
                                 sp_facet_beta beta, double x, double *R_out)
{
    double qx = p->xc - x, qz = p->zc, R = hypot(qx, qz);
    double lq = (p->lx * qx + p->lz * qz) / R;       /* L.q^            */
    double cross = (p->lx * qz - p->lz * qx) / R;    /* |L x q^|        */
    double b = beta == SP_FACET_BETA_SEED ? k * (p->lx * p->lx + p->lz * p->lz) / (2.0 * R)
                                          : k * cross * cross / (2.0 * R);
    double complex a = k * lq + p->tilt - I * alpha_f * lq / R;
    if (R_out)
        *R_out = R;
    return p->amplitude * falloff(alpha_f, R) * fc_facet_F(a, b);
}

void sp_facet_piece_envelope(const sp_facet_piece *p, double k, double alpha_f,
                             sp_facet_beta beta, double x, double *re, double *im,
                             double *R_out)
{
    double complex g = fc_piece_envelope(p, k, alpha_f, beta, x, R_out);
    *re = creal(g);
    *im = cimag(g);
}

static double complex centre_form(const sp_display *d, const sp_emitter *e, double x,
                                  const sp_facet_opts *o)
{
    double k = sp_display_k(d), af = fc_falloff_alpha(d);
    int n = sp_facet_piece_count(d, e, o);
    double complex sum = 0.0;
    for (int i = 0; i < n; i++) {
        sp_facet_piece p;
        double R;
        sp_facet_piece_get(e, i, n, &p);
        double complex g = fc_piece_envelope(&p, k, af, o->beta, x, &R);
        sum += g * cexp(I * (k * R + p.phase));
    }
    return sum;
}

/* ------------------------------------------------------------------ */
/* The seed form                                                        */
/* ------------------------------------------------------------------ */

/* erf(e^{-i pi/4} rho) for real rho: conj(erf(e^{i pi/4} |rho|)) sign(rho)
 * (erf(conj z) = conj erf(z), erf(-z) = -erf(z)). */
static double complex erf_m45(double rho, const sp_facet_opts *o)
{
    double r = fabs(rho);
    double complex w;
    if (o->erf == SP_FACET_ERF_ASYMPTOTIC)
        w = fc_erf45_asymptotic(r, o->asym_terms);
    else if (o->erf == SP_FACET_ERF_FAST45)
        w = fc_erf45_fast(r);
    else
        w = fc_erf(r * (0.70710678118654752440 + 0.70710678118654752440 * I));
    w = conj(w);
    return rho < 0 ? -w : w;
}

/* F1(a, b) = integral_0^1 exp(i (a t + b t^2)) dt as eq. 6.6 has it. */
static double complex seed_F1(double a, double b, const sp_facet_opts *o)
{
    if (!(b >= SEED_B_GUARD)) /* the first-order limit */
        return fabs(a) < 1e-8 ? 1.0 + 0.5 * I * a : (cexp(I * a) - 1.0) / (I * a);
    double sb = sqrt(b), s = a / (2.0 * b);
    double complex c = sb * (0.70710678118654752440 - 0.70710678118654752440 * I);
    double complex diff = erf_m45(sb * (s + 1.0), o) - erf_m45(sb * s, o);
    return cexp(-I * a * a / (4.0 * b)) * SQRT_PI / (2.0 * c) * diff;
}

static double complex seed_form(const sp_display *d, const sp_emitter *e, double x,
                                const sp_facet_opts *o)
{
    double k = sp_display_k(d);
    double lx = e->x2 - e->x, lz = e->z2 - e->z;
    double px = e->x - x, pz = e->z, P = hypot(px, pz);
    double lp = (lx * px + lz * pz) / P, cross = (lx * pz - lz * px) / P;
    double b = o->beta == SP_FACET_BETA_SEED ? k * (lx * lx + lz * lz) / (2.0 * P)
                                             : k * cross * cross / (2.0 * P);
    double a = k * lp + e->tilt;
    return e->amplitude * falloff(fc_falloff_alpha(d), P) * cexp(I * (k * P + e->phase)) *
           seed_F1(a, b, o);
}

void sp_facet_field(const sp_display *d, const sp_emitter *e, double x,
                    const sp_facet_opts *o, double *re, double *im)
{
    sp_facet_opts def;
    if (!o) {
        sp_facet_opts_default(&def);
        o = &def;
    }
    double complex f;
    if (e->kind != SP_EMIT_FACET) {
        double r = hypot(x - e->x, e->z);
        f = e->amplitude * falloff(fc_falloff_alpha(d), r) *
            cexp(I * (sp_display_k(d) * r + e->phase));
    } else if (o->form == SP_FACET_FORM_SEED) {
        f = seed_form(d, e, x, o);
    } else {
        f = centre_form(d, e, x, o);
    }
    *re = creal(f);
    *im = cimag(f);
}
