/*
 * facet_dist.c -- distributions of facet length and angle (the seed's
 * section 6.3.2 and Appendix C) and the random facets drawn from them.
 *
 * Every facet consumes exactly two uniform deviates, u1 for its length and
 * u2 for its angle, so that a stream of facets is reproducible from the
 * seed whatever the distribution.  Sampling, by kind:
 *   length uniform [a, b]:      l = a + u1 (b - a);
 *   length linear [a, b], ratio rho = f(b)/f(a), c = rho - 1, W = b - a:
 *       F(l) = (y + c y^2 / 2) / (1 + c/2) with y = (l - a)/W, inverted as
 *       y = 2 u1 (1 + c/2) / (1 + sqrt(1 + c u1 (2 + c)))  (no cancellation);
 *   discrete (lengths or angles): the seed's partition method: the first
 *       value whose cumulative probability exceeds the deviate;
 *   angle uniform [lo, hi]:     theta = lo + u2 (hi - lo);
 *   angle Gaussian sigma, truncated to +-pi/2: theta = sigma sqrt(2)
 *       erfinv(m (2 u2 - 1)) with m = erf(pi / (2 sqrt(2) sigma)) when
 *       renormalised (the inverse CDF of the truncated normal); the whole
 *       normal (m = 1) when not, a draw beyond +-pi/2 then yielding no
 *       facet (the seed's unrescaled density, Appendix C.1);
 *   angle length-dependent:     theta = theta_m(l) (2 u2 - 1),
 *       theta_m(l) = pi/2 - pi (l - l-) / (3 (l+ - l-))  (eq. 6.25);
 *   beckmann5: k from u2 over the binomial weights C(4, k-1) / 16, then
 *       theta = atan(k - 3), l = sqrt(1 + (k - 3)^2)  (Appendix C.3).
 * The random generator is xoshiro256** (Blackman and Vigna, 2018) seeded
 * through splitmix64 from (seed, stream).
 * erfinv: Halley's iteration on erf (or on erfc near +-1, where 1 - |y| is
 * exact) from the series or the asymptotic first guess: 3-4 steps to full
 * precision (tests/facet/test_facet_dist.c checks erf(erfinv(y)) = y).
 */
#include "scanplane/facet.h"
#include "facet/facet_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------------ */
/* Random numbers                                                       */
/* ------------------------------------------------------------------ */

static unsigned long long splitmix64(unsigned long long *x)
{
    unsigned long long z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

void sp_facet_rng_seed(sp_facet_rng *r, unsigned long long seed, unsigned long long stream)
{
    unsigned long long x = seed ^ (stream * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
    x = splitmix64(&x) ^ seed;
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
}

static unsigned long long rotl(unsigned long long x, int k)
{
    return (x << k) | (x >> (64 - k));
}

double sp_facet_rng_uniform(sp_facet_rng *r)
{
    unsigned long long *s = r->s, out = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return (double)(out >> 11) * (1.0 / 9007199254740992.0);
}

/* ------------------------------------------------------------------ */
/* erfinv                                                               */
/* ------------------------------------------------------------------ */

double fc_erfinv(double y)
{
    if (!(y > -1.0))
        return -HUGE_VAL;
    if (!(y < 1.0))
        return HUGE_VAL;
    double t = fabs(y), x;
    const double two_over_sqrt_pi = 1.12837916709551257390;
    if (t < 0.9) {
        /* erfinv(t) = sqrt(pi)/2 (t + pi t^3 / 12 + 7 pi^2 t^5 / 480 + ...) */
        x = 0.88622692545275801365 * t * (1 + t * t * (M_PI / 12 + t * t * 7 * M_PI * M_PI / 480));
        for (int i = 0; i < 8; i++) {
            double f = erf(x) - t, fp = two_over_sqrt_pi * exp(-x * x);
            double step = f / (fp + f * x); /* Halley: f'' = -2 x f' */
            x -= step;
            if (fabs(step) <= 1e-16 * x)
                break;
        }
    } else {
        double q = 1.0 - t, w = -log(q); /* erfc(x) = q, exact */
        x = sqrt(w - 0.5 * log(M_PI * w));
        for (int i = 0; i < 12; i++) {
            double f = erfc(x) - q, fp = -two_over_sqrt_pi * exp(-x * x);
            if (fp == 0)
                break;
            double step = f / (fp + f * x);
            x -= step;
            if (fabs(step) <= 1e-16 * x)
                break;
        }
    }
    return y < 0 ? -x : x;
}

/* ------------------------------------------------------------------ */
/* Distributions                                                        */
/* ------------------------------------------------------------------ */

void sp_facet_dist_default(sp_facet_dist *f)
{
    memset(f, 0, sizeof *f);
    f->length = SP_FLEN_UNIFORM;
    f->len_lo = 1;
    f->len_hi = 16;
    f->len_ratio = 1;
    f->angle = SP_FANG_UNIFORM;
    f->ang_lo = -M_PI / 2;
    f->ang_hi = M_PI / 2;
    f->ang_sigma = M_PI / 8;
    f->ang_renormalise = 1;
    f->samples = 100000;
    f->seed = 1;
}

sp_status sp_facet_pmf_set(sp_context *ctx, sp_facet_pmf *p, const double *values,
                           const double *weights, int n, const char *what)
{
    if (n < 1 || n > SP_FACET_MAX_VALUES)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: %d values (1 to %d allowed)", what, n,
                       SP_FACET_MAX_VALUES);
    double total = 0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(values[i]) || !isfinite(weights[i]))
            return sp_fail(ctx, SP_ERR_INVALID, "%s: value %d is not finite", what, i + 1);
        if (weights[i] < 0)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "%s: the weight of value %g is %g (relative likelihoods must be "
                           ">= 0)", what, values[i], weights[i]);
        total += weights[i];
    }
    if (!(total > 0))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: every weight is 0", what);
    p->n = n;
    double cum = 0;
    for (int i = 0; i < n; i++) {
        p->values[i] = values[i];
        p->prob[i] = weights[i] / total;
        cum += p->prob[i];
        p->cum[i] = cum;
    }
    p->cum[n - 1] = 1.0; /* exactly: a deviate < 1 always finds a value */
    return SP_OK;
}

/* The range [l-, l+] of the lengths (for the length-dependent angle). */
void fc_length_range(const sp_facet_dist *f, double *lo, double *hi)
{
    if (f->length == SP_FLEN_DISCRETE) {
        *lo = HUGE_VAL;
        *hi = -HUGE_VAL;
        for (int i = 0; i < f->len_pmf.n; i++)
            if (f->len_pmf.prob[i] > 0) {
                *lo = fmin(*lo, f->len_pmf.values[i]);
                *hi = fmax(*hi, f->len_pmf.values[i]);
            }
    } else {
        *lo = f->len_lo;
        *hi = f->len_hi;
    }
}

double fc_theta_max(const sp_facet_dist *f, double l)
{
    double lo, hi;
    fc_length_range(f, &lo, &hi);
    if (!(hi > lo))
        return M_PI / 2;
    return M_PI / 2 - M_PI * (l - lo) / (3.0 * (hi - lo));
}

static sp_status check_angle_pmf(sp_context *ctx, const sp_facet_pmf *p)
{
    for (int i = 0; i < p->n; i++) {
        double v = p->values[i];
        if (fabs(v) > M_PI / 2 * (1 + 1e-12))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "angle discrete_deg: value %g deg is outside [-90, 90]",
                           v * 180 / M_PI);
        /* the probability of -v (all entries at -v together) must equal
         * that of v: the seed's symmetry (eq. 6.14), so the mean height is 0 */
        double pv = 0, pm = 0;
        for (int j = 0; j < p->n; j++) {
            if (fabs(p->values[j] - v) <= 1e-12)
                pv += p->prob[j];
            if (fabs(p->values[j] + v) <= 1e-12)
                pm += p->prob[j];
        }
        if (fabs(pv - pm) > 1e-9 * fmax(pv, pm))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "angle discrete_deg: value %g deg has probability %.6g but %g deg "
                           "has %.6g: the angle weights must be symmetric about 0 (eq. 6.14: "
                           "a facet as likely to point up as down)", v * 180 / M_PI, pv,
                           -v * 180 / M_PI, pm);
    }
    return SP_OK;
}

static sp_status check_lengths(sp_context *ctx, const sp_facet_dist *f)
{
    switch (f->length) {
    case SP_FLEN_UNIFORM:
    case SP_FLEN_LINEAR:
        if (!(f->len_lo > 0) || !(f->len_hi >= f->len_lo) || !isfinite(f->len_hi))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "length %s: the range [%g, %g] must satisfy 0 < lo <= hi",
                           f->length == SP_FLEN_LINEAR ? "linear" : "uniform", f->len_lo,
                           f->len_hi);
        if (f->length == SP_FLEN_LINEAR && (!(f->len_ratio > 0) || !isfinite(f->len_ratio)))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "length linear: ratio %g must be > 0 (the likelihood of the "
                           "largest facet over that of the smallest)", f->len_ratio);
        return SP_OK;
    case SP_FLEN_DISCRETE:
        if (f->len_pmf.n < 1)
            return sp_fail(ctx, SP_ERR_INVALID, "length discrete: no values");
        for (int i = 0; i < f->len_pmf.n; i++)
            if (!(f->len_pmf.values[i] > 0))
                return sp_fail(ctx, SP_ERR_INVALID,
                               "length discrete: value %g must be > 0", f->len_pmf.values[i]);
        return SP_OK;
    case SP_FLEN_NONE:
        if (f->angle != SP_FANG_BECKMANN5)
            return sp_fail(ctx, SP_ERR_INVALID, "the facets need a length distribution "
                                                "(only beckmann5 fixes the lengths)");
        return SP_OK;
    }
    return sp_fail(ctx, SP_ERR_INVALID, "unknown length distribution %d", (int)f->length);
}

sp_status sp_facet_dist_validate(sp_context *ctx, const sp_facet_dist *f)
{
    sp_status s = check_lengths(ctx, f);
    if (s)
        return s;
    switch (f->angle) {
    case SP_FANG_UNIFORM:
        if (!(f->ang_lo >= -M_PI / 2 * (1 + 1e-12)) || !(f->ang_hi <= M_PI / 2 * (1 + 1e-12)) ||
            !(f->ang_lo <= f->ang_hi))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "angle uniform_deg: [%g, %g] must satisfy -90 <= lo <= hi <= 90",
                           f->ang_lo * 180 / M_PI, f->ang_hi * 180 / M_PI);
        break;
    case SP_FANG_GAUSSIAN:
        if (!(f->ang_sigma > 0) || !(f->ang_sigma <= 2 * M_PI))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "angle gaussian_deg: %g must be in (0, 360]",
                           f->ang_sigma * 180 / M_PI);
        break;
    case SP_FANG_DISCRETE:
        if ((s = check_angle_pmf(ctx, &f->ang_pmf)))
            return s;
        break;
    case SP_FANG_LENGTH_DEP:
        break;
    case SP_FANG_BECKMANN5:
        if (f->length != SP_FLEN_NONE)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "angle beckmann5 fixes the lengths as well (sqrt(1 + (k-3)^2)): "
                           "give no 'length:'");
        break;
    default:
        return sp_fail(ctx, SP_ERR_INVALID, "unknown angle distribution %d", (int)f->angle);
    }
    if (f->samples < 2 || f->samples > 1000000000LL)
        return sp_fail(ctx, SP_ERR_INVALID, "samples: %lld is not in [2, 1e9]", f->samples);
    return SP_OK;
}

/* ------------------------------------------------------------------ */
/* Drawing                                                              */
/* ------------------------------------------------------------------ */

/* The seed's partition method: the first value whose cumulative bound
 * exceeds u (binary search; the same value as the seed's linear scan). */
static int partition_index(const sp_facet_pmf *p, double u)
{
    int lo = 0, hi = p->n - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (u < p->cum[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

static double draw_length(const sp_facet_dist *f, double u1)
{
    switch (f->length) {
    case SP_FLEN_LINEAR: {
        double c = f->len_ratio - 1.0, w = f->len_hi - f->len_lo;
        double y = 2.0 * u1 * (1.0 + 0.5 * c) / (1.0 + sqrt(1.0 + c * u1 * (2.0 + c)));
        return f->len_lo + w * y;
    }
    case SP_FLEN_DISCRETE:
        return f->len_pmf.values[partition_index(&f->len_pmf, u1)];
    default:
        return f->len_lo + u1 * (f->len_hi - f->len_lo);
    }
}

static const double BECKMANN_CUM[5] = {1.0 / 16, 5.0 / 16, 11.0 / 16, 15.0 / 16, 1.0};

int sp_facet_draw(const sp_facet_dist *f, sp_facet_rng *r, double *length, double *angle)
{
    double u1 = sp_facet_rng_uniform(r), u2 = sp_facet_rng_uniform(r);
    if (f->angle == SP_FANG_BECKMANN5) {
        int k = 0;
        while (k < 4 && !(u2 < BECKMANN_CUM[k]))
            k++;
        double dh = k - 2.0; /* (k + 1) - 3 with k 0-based */
        *angle = atan(dh);
        *length = sqrt(1.0 + dh * dh);
        return 1;
    }
    double l = draw_length(f, u1), a;
    switch (f->angle) {
    case SP_FANG_GAUSSIAN: {
        double m = f->ang_renormalise ? erf(M_PI / (2.0 * M_SQRT2 * f->ang_sigma)) : 1.0;
        a = f->ang_sigma * M_SQRT2 * fc_erfinv(m * (2.0 * u2 - 1.0));
        if (!(fabs(a) <= M_PI / 2)) {
            if (f->ang_renormalise) /* rounding at the very edge */
                a = a > 0 ? M_PI / 2 : -M_PI / 2;
            else
                return 0; /* the seed's unrescaled density: no facet */
        }
        break;
    }
    case SP_FANG_DISCRETE:
        a = f->ang_pmf.values[partition_index(&f->ang_pmf, u2)];
        break;
    case SP_FANG_LENGTH_DEP:
        a = fc_theta_max(f, l) * (2.0 * u2 - 1.0);
        break;
    default:
        a = f->ang_lo + u2 * (f->ang_hi - f->ang_lo);
        break;
    }
    *length = l;
    *angle = a;
    return 1;
}

/* ------------------------------------------------------------------ */
/* Description                                                          */
/* ------------------------------------------------------------------ */

void sp_facet_dist_describe(const sp_facet_dist *f, char *buf, size_t n)
{
    char len[160], ang[160];
    switch (f->length) {
    case SP_FLEN_UNIFORM:
        snprintf(len, sizeof len, "uniform on [%g, %g]", f->len_lo, f->len_hi);
        break;
    case SP_FLEN_LINEAR:
        snprintf(len, sizeof len, "linear on [%g, %g], f(%g)/f(%g) = %g", f->len_lo, f->len_hi,
                 f->len_hi, f->len_lo, f->len_ratio);
        break;
    case SP_FLEN_DISCRETE:
    {
        double lo, hi;
        fc_length_range(f, &lo, &hi);
        snprintf(len, sizeof len, "discrete, %d values in [%g, %g]", f->len_pmf.n, lo, hi);
    }
        break;
    default:
        snprintf(len, sizeof len, "fixed by the angle");
        break;
    }
    switch (f->angle) {
    case SP_FANG_UNIFORM:
        snprintf(ang, sizeof ang, "uniform on [%g, %g] deg", f->ang_lo * 180 / M_PI,
                 f->ang_hi * 180 / M_PI);
        break;
    case SP_FANG_GAUSSIAN:
        snprintf(ang, sizeof ang, "Gaussian, sigma %g deg, truncated to +-90 deg, %s",
                 f->ang_sigma * 180 / M_PI,
                 f->ang_renormalise ? "renormalised" : "not renormalised (the seed's)");
        break;
    case SP_FANG_DISCRETE:
        snprintf(ang, sizeof ang, "discrete, %d symmetric values", f->ang_pmf.n);
        break;
    case SP_FANG_LENGTH_DEP:
        snprintf(ang, sizeof ang, "uniform on +-theta_m(l), theta_m from 90 deg (shortest) to "
                                  "30 deg (longest)");
        break;
    default:
        snprintf(ang, sizeof ang, "Beckmann's five angles atan(k-3), lengths "
                                  "sqrt(1+(k-3)^2), binomial weights");
        break;
    }
    snprintf(buf, n, "length %s; angle %s", len, ang);
}
