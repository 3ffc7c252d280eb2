/*
 * facet_stats.c -- the statistics of a facet distribution (the seed's
 * eqs. 6.9-6.16, 6.20-6.23, 6.28-6.36, C.3-C.29): with w = l cos(theta)
 * and h = l sin(theta),
 *     eta_w = E[w], eta_h = E[h], sigma_w^2 = E[w^2] - eta_w^2,
 *     sigma_h^2 = E[h^2] - eta_h^2,
 * analytic and by Monte Carlo.
 *
 * Analytic.  When length and angle are independent the four moments are
 * E[l] E[cos], E[l] E[sin], E[l^2] E[cos^2], E[l^2] E[sin^2], with
 *   lengths: uniform [a, b]: E[l] = (a + b)/2, E[l^2] = (a^2 + ab + b^2)/3;
 *     linear, c = rho - 1, W = b - a: E[l - a] = W (1/2 + c/3) / (1 + c/2),
 *     E[(l - a)^2] = W^2 (1/3 + c/4) / (1 + c/2);  discrete: exact sums;
 *   angles: uniform [p, q]: E[cos] = (sin q - sin p)/(q - p), E[sin] =
 *     (cos p - cos q)/(q - p), E[cos^2] = 1/2 + (sin 2q - sin 2p)/(4 (q - p));
 *     Gaussian truncated to +-a, a = pi/2 (completing the square in the
 *     exponent, C.3-C.8):
 *       integral_{-a}^{a} cos(n theta) phi_sigma = e^{-n^2 sigma^2/2}
 *                                   Re erf((a + i n sigma^2) / (sigma sqrt 2)),
 *       mass m = erf(a / (sigma sqrt 2)); divided by m when renormalised,
 *       not divided (the seed's density) otherwise;
 *     discrete: exact sums.
 * The length-dependent angle (eq. 6.26) gives, given l, E[cos] =
 * sin(t)/t, E[cos^2] = 1/2 + sin(2t)/(4t), E[sin^2] = 1/2 - sin(2t)/(4t)
 * with t = theta_m(l); these are summed over a discrete length, and
 * integrated over a continuous one by 48-point Gauss-Legendre (the
 * integrand is analytic on the interval: the rule is exact to rounding; the
 * closed form needs the sine integral Si, eq. 6.30).  beckmann5: exact sums
 * (eta_w = 1, sigma_w^2 = 0, sigma_h^2 = 1).
 *
 * Monte Carlo: f->samples facets from f->seed (stream 0), two passes over
 * the same stream: the means, then the central moments m2 and m4; standard
 * errors s / sqrt(N) for the means and sqrt((m4 - s^4 (N-3)/(N-1)) / N) for
 * the variances.  Draws that yield no facet count as w = h = 0.
 */
#include "scanplane/facet.h"
#include "facet/facet_internal.h"

#include <complex.h>
#include <math.h>
#include <string.h>

typedef struct moments {
    double w, h, w2, h2; /* E[w], E[h], E[w^2], E[h^2] */
} moments;

/* ------------------------------------------------------------------ */
/* Gauss-Legendre                                                       */
/* ------------------------------------------------------------------ */

enum { GL_N = 48 };

/* Nodes and weights on [-1, 1] by Newton's iteration on P_n. */
static void gauss_legendre(double *x, double *w)
{
    for (int i = 0; i < (GL_N + 1) / 2; i++) {
        double z = cos(M_PI * (i + 0.75) / (GL_N + 0.5)), dp = 1;
        for (int it = 0; it < 100; it++) {
            double p0 = 1, p1 = z;
            for (int k = 2; k <= GL_N; k++) {
                double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = GL_N * (z * p1 - p0) / (z * z - 1);
            double dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        x[i] = -z;
        x[GL_N - 1 - i] = z;
        w[i] = w[GL_N - 1 - i] = 2 / ((1 - z * z) * dp * dp);
    }
}

/* ------------------------------------------------------------------ */
/* Length and angle moments                                             */
/* ------------------------------------------------------------------ */

/* The density of a continuous length distribution at l. */
static double length_pdf(const sp_facet_dist *f, double l)
{
    double w = f->len_hi - f->len_lo;
    if (f->length == SP_FLEN_LINEAR) {
        double c = f->len_ratio - 1.0;
        return (1.0 + c * (l - f->len_lo) / w) / (w * (1.0 + 0.5 * c));
    }
    return 1.0 / w;
}

static void length_moments(const sp_facet_dist *f, double *l1, double *l2)
{
    double a = f->len_lo, b = f->len_hi, w = b - a;
    switch (f->length) {
    case SP_FLEN_DISCRETE:
        *l1 = *l2 = 0;
        for (int i = 0; i < f->len_pmf.n; i++) {
            double v = f->len_pmf.values[i], p = f->len_pmf.prob[i];
            *l1 += v * p;
            *l2 += v * v * p;
        }
        return;
    case SP_FLEN_LINEAR: {
        double c = f->len_ratio - 1.0;
        double ex = w * (0.5 + c / 3.0) / (1.0 + 0.5 * c);
        double ex2 = w * w * (1.0 / 3.0 + 0.25 * c) / (1.0 + 0.5 * c);
        *l1 = a + ex;
        *l2 = a * a + 2 * a * ex + ex2;
        return;
    }
    default:
        *l1 = 0.5 * (a + b);
        *l2 = (a * a + a * b + b * b) / 3.0;
        return;
    }
}

/* integral_{-a}^{a} cos(n theta) phi_sigma(theta) d theta, a = pi/2. */
static double gaussian_cos(double sigma, double n)
{
    double complex z = (M_PI / 2 + I * n * sigma * sigma) / (sigma * M_SQRT2);
    return exp(-0.5 * n * n * sigma * sigma) * creal(fc_erf(z));
}

/* E[cos], E[sin], E[cos^2], E[sin^2] of an angle independent of length. */
static void angle_moments(const sp_facet_dist *f, double *c, double *s, double *c2,
                          double *s2)
{
    switch (f->angle) {
    case SP_FANG_GAUSSIAN: {
        double sg = f->ang_sigma, m = erf(M_PI / (2.0 * M_SQRT2 * sg));
        double norm = f->ang_renormalise ? m : 1.0, i2 = gaussian_cos(sg, 2);
        *c = gaussian_cos(sg, 1) / norm;
        *s = 0;
        *c2 = 0.5 * (m + i2) / norm;
        *s2 = 0.5 * (m - i2) / norm;
        return;
    }
    case SP_FANG_DISCRETE:
        *c = *s = *c2 = *s2 = 0;
        for (int i = 0; i < f->ang_pmf.n; i++) {
            double v = f->ang_pmf.values[i], p = f->ang_pmf.prob[i];
            *c += cos(v) * p;
            *s += sin(v) * p;
            *c2 += cos(v) * cos(v) * p;
            *s2 += sin(v) * sin(v) * p;
        }
        return;
    default: {
        double p = f->ang_lo, q = f->ang_hi, d = q - p;
        if (!(d > 0)) { /* a single angle */
            *c = cos(p);
            *s = sin(p);
            *c2 = *c * *c;
            *s2 = *s * *s;
            return;
        }
        *c = (sin(q) - sin(p)) / d;
        *s = (cos(p) - cos(q)) / d;
        *c2 = 0.5 + (sin(2 * q) - sin(2 * p)) / (4 * d);
        *s2 = 0.5 - (sin(2 * q) - sin(2 * p)) / (4 * d);
        return;
    }
    }
}

/* The length-dependent angle's moments at length l, times l and l^2. */
static moments length_dep_at(const sp_facet_dist *f, double l)
{
    double t = fc_theta_max(f, l);
    double sinc = t > 1e-8 ? sin(t) / t : 1.0, s2c = t > 1e-8 ? sin(2 * t) / (4 * t) : 0.5;
    moments m = {l * sinc, 0.0, l * l * (0.5 + s2c), l * l * (0.5 - s2c)};
    return m;
}

static moments length_dep_moments(const sp_facet_dist *f)
{
    moments m = {0, 0, 0, 0};
    if (f->length == SP_FLEN_DISCRETE) {
        for (int i = 0; i < f->len_pmf.n; i++) {
            moments a = length_dep_at(f, f->len_pmf.values[i]);
            double p = f->len_pmf.prob[i];
            m.w += p * a.w;
            m.w2 += p * a.w2;
            m.h2 += p * a.h2;
        }
        return m;
    }
    double a = f->len_lo, b = f->len_hi;
    if (!(b > a))
        return length_dep_at(f, a);
    double x[GL_N], w[GL_N];
    gauss_legendre(x, w);
    for (int i = 0; i < GL_N; i++) {
        double l = 0.5 * (a + b) + 0.5 * (b - a) * x[i];
        double wt = 0.5 * (b - a) * w[i] * length_pdf(f, l);
        moments q = length_dep_at(f, l);
        m.w += wt * q.w;
        m.w2 += wt * q.w2;
        m.h2 += wt * q.h2;
    }
    return m;
}

static moments beckmann_moments(void)
{
    static const double P[5] = {1.0 / 16, 4.0 / 16, 6.0 / 16, 4.0 / 16, 1.0 / 16};
    moments m = {0, 0, 0, 0};
    /* l cos(atan(dh)) = 1 and l sin(atan(dh)) = dh exactly */
    for (int k = 0; k < 5; k++) {
        double dh = k - 2.0;
        m.w += P[k];
        m.h += P[k] * dh;
        m.w2 += P[k];
        m.h2 += P[k] * dh * dh;
    }
    return m;
}

static const char *analytic_method(const sp_facet_dist *f)
{
    if (f->angle == SP_FANG_BECKMANN5)
        return "exact sum";
    int dl = f->length == SP_FLEN_DISCRETE, da = f->angle == SP_FANG_DISCRETE;
    if (f->angle == SP_FANG_LENGTH_DEP)
        return dl ? "exact sum" : "numerical integration (48-point Gauss-Legendre)";
    if (dl && da)
        return "exact sum";
    if (dl || da)
        return "exact sum and closed form";
    return "closed form";
}

sp_status sp_facet_stats_analytic(sp_context *ctx, const sp_facet_dist *f,
                                  sp_facet_stats *out)
{
    sp_status st = sp_facet_dist_validate(ctx, f);
    if (st)
        return st;
    memset(out, 0, sizeof *out);
    moments m;
    if (f->angle == SP_FANG_BECKMANN5) {
        m = beckmann_moments();
    } else if (f->angle == SP_FANG_LENGTH_DEP) {
        m = length_dep_moments(f);
    } else {
        double l1, l2, c, s, c2, s2;
        length_moments(f, &l1, &l2);
        angle_moments(f, &c, &s, &c2, &s2);
        m = (moments){l1 * c, l1 * s, l2 * c2, l2 * s2};
    }
    out->mean_width.analytic = m.w;
    out->mean_height.analytic = m.h;
    out->var_width.analytic = m.w2 - m.w * m.w;
    out->var_height.analytic = m.h2 - m.h * m.h;
    out->method = analytic_method(f);
    return SP_OK;
}

/* ------------------------------------------------------------------ */
/* Monte Carlo                                                          */
/* ------------------------------------------------------------------ */

static void draw_wh(const sp_facet_dist *f, sp_facet_rng *r, double *w, double *h)
{
    double l, a;
    if (sp_facet_draw(f, r, &l, &a)) {
        *w = l * cos(a);
        *h = l * sin(a);
    } else {
        *w = *h = 0.0;
    }
}

static void fill_mean(sp_facet_stat *st, double mean, double m2, double n)
{
    st->sampled = mean;
    st->std_error = sqrt(m2 / (n - 1) / n);
}

static void fill_var(sp_facet_stat *st, double m2, double m4, double n)
{
    double var = m2 / (n - 1), c4 = m4 / n;
    double v = (c4 - var * var * (n - 3) / (n - 1)) / n;
    st->sampled = var;
    st->std_error = sqrt(v > 0 ? v : 0);
}

sp_status sp_facet_stats_compute(sp_context *ctx, const sp_facet_dist *f,
                                 sp_facet_stats *out)
{
    sp_status st = sp_facet_stats_analytic(ctx, f, out);
    if (st)
        return st;
    long long n = f->samples;
    sp_facet_rng r;
    double sw = 0, sh = 0;
    sp_facet_rng_seed(&r, f->seed, 0);
    for (long long i = 0; i < n; i++) {
        double w, h;
        draw_wh(f, &r, &w, &h);
        sw += w;
        sh += h;
        if ((i & 0xFFFFF) == 0)
            sp_progress(ctx, "facets", 0.5 * (double)i / n);
    }
    double mw = sw / n, mh = sh / n, w2 = 0, w4 = 0, h2 = 0, h4 = 0;
    sp_facet_rng_seed(&r, f->seed, 0);
    for (long long i = 0; i < n; i++) {
        double w, h;
        draw_wh(f, &r, &w, &h);
        double dw = w - mw, dh = h - mh;
        w2 += dw * dw;
        w4 += dw * dw * dw * dw;
        h2 += dh * dh;
        h4 += dh * dh * dh * dh;
        if ((i & 0xFFFFF) == 0)
            sp_progress(ctx, "facets", 0.5 + 0.5 * (double)i / n);
    }
    sp_progress(ctx, "facets", 1.0);
    fill_mean(&out->mean_width, mw, w2, (double)n);
    fill_mean(&out->mean_height, mh, h2, (double)n);
    fill_var(&out->var_width, w2, w4, (double)n);
    fill_var(&out->var_height, h2, h4, (double)n);
    out->samples = n;
    return SP_OK;
}
