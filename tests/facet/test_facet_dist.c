/*
 * test_facet_dist.c -- microfacet distributions: the analytic statistics
 * against independent numerical integration done here and against the
 * seed's printed values; analytic against Monte Carlo within 3 standard
 * errors for every kind of distribution; chi-square tests of the sampled
 * discrete mass functions (and of binned continuous densities); erfinv;
 * reproducibility and two deviates per facet; validation messages.
 */
#include "harness.h"
#include "scanplane.h"
#include "facet/facet_internal.h"

static sp_context ctx_;

static sp_facet_dist base(void)
{
    sp_facet_dist f;
    sp_facet_dist_default(&f);
    f.samples = 200000;
    f.seed = 12345;
    return f;
}

static sp_facet_dist seed_example(void)
{
    sp_facet_dist f = base();
    double l[9], lw[9], a[17], aw[17];
    for (int i = 0; i < 9; i++) {
        l[i] = pow(2.0, i / 2.0);
        lw[i] = 1;
    }
    for (int k = 0; k < 17; k++) {
        a[k] = M_PI * (k - 8) / 16.0;
        aw[k] = 1 + (k - 8) * (k - 8) / 16.0;
    }
    f.length = SP_FLEN_DISCRETE;
    f.angle = SP_FANG_DISCRETE;
    CHECK(sp_facet_pmf_set(&ctx_, &f.len_pmf, l, lw, 9, "l") == SP_OK);
    CHECK(sp_facet_pmf_set(&ctx_, &f.ang_pmf, a, aw, 17, "a") == SP_OK);
    return f;
}

/* Every kind of distribution the issue lists (and a few combinations). */
static int make_dist(int which, sp_facet_dist *f, const char **name)
{
    *f = base();
    switch (which) {
    case 0:
        *name = "uniform x uniform";
        return 1;
    case 1:
        *name = "uniform x gaussian 22.5, renormalised";
        f->angle = SP_FANG_GAUSSIAN;
        f->ang_sigma = M_PI / 8;
        return 1;
    case 2:
        *name = "uniform x gaussian 60, not renormalised";
        f->angle = SP_FANG_GAUSSIAN;
        f->ang_sigma = M_PI / 3;
        f->ang_renormalise = 0;
        return 1;
    case 3:
        *name = "uniform x gaussian 60, renormalised";
        f->angle = SP_FANG_GAUSSIAN;
        f->ang_sigma = M_PI / 3;
        return 1;
    case 4:
        *name = "linear ratio 4 x uniform";
        f->length = SP_FLEN_LINEAR;
        f->len_ratio = 4;
        return 1;
    case 5:
        *name = "linear ratio 0.25 x length-dependent";
        f->length = SP_FLEN_LINEAR;
        f->len_ratio = 0.25;
        f->angle = SP_FANG_LENGTH_DEP;
        return 1;
    case 6:
        *name = "uniform x length-dependent";
        f->angle = SP_FANG_LENGTH_DEP;
        return 1;
    case 7:
        *name = "the seed's discrete example";
        *f = seed_example();
        return 1;
    case 8:
        *name = "discrete lengths x length-dependent";
        *f = seed_example();
        f->angle = SP_FANG_LENGTH_DEP;
        return 1;
    case 9:
        *name = "discrete lengths x gaussian";
        *f = seed_example();
        f->angle = SP_FANG_GAUSSIAN;
        f->ang_sigma = 0.4;
        return 1;
    case 10:
        *name = "beckmann5";
        f->length = SP_FLEN_NONE;
        f->angle = SP_FANG_BECKMANN5;
        return 1;
    case 11:
        *name = "uniform [2, 3] x uniform [-20, 60] (asymmetric)";
        f->len_lo = 2;
        f->len_hi = 3;
        f->ang_lo = -M_PI / 9;
        f->ang_hi = M_PI / 3;
        return 1;
    }
    return 0;
}

TEST(erfinv_inverts_erf)
{
    double worst = 0;
    for (int i = -3000; i <= 3000; i++) {
        double x = i * 0.002, y = erf(x);
        if (fabs(y) >= 1)
            continue;
        /* the inverse is ill-conditioned near +-1: compare in y */
        worst = fmax(worst, fabs(erf(fc_erfinv(y)) - y) / fmax(1e-300, fmin(1 - fabs(y), 1)));
        /* y carries a rounding of ~1.1e-16, which moves x by that over erf' */
        if (fabs(x) < 4)
            CHECK_NEAR(fc_erfinv(y), x, 4e-16 / (1.1283791670955126 * exp(-x * x)) + 1e-14 * fabs(x));
    }
    CHECK_MSG(worst < 1e-12, "worst %.3g", worst);
    /* the extremes of a 53-bit deviate */
    double t = 1 - 0x1p-53;
    CHECK(fabs(erfc(fc_erfinv(t)) - 0x1p-53) < 1e-12 * 0x1p-53);
    CHECK(fc_erfinv(1.0) == HUGE_VAL && fc_erfinv(-1.0) == -HUGE_VAL);
}

/* Independent moments: midpoint integration over (l, theta) of the joint
 * density written out here from the seed's formulas. */
static double density_l(const sp_facet_dist *f, double l)
{
    double a = f->len_lo, b = f->len_hi;
    if (l < a || l > b)
        return 0;
    if (f->length == SP_FLEN_LINEAR) {
        double m = (f->len_ratio - 1) / (b - a); /* f = A (m (l - a) + 1) */
        return (m * (l - a) + 1) / ((b - a) + 0.5 * m * (b - a) * (b - a));
    }
    return 1 / (b - a);
}

static double density_theta(const sp_facet_dist *f, double l, double t)
{
    if (f->angle == SP_FANG_GAUSSIAN) {
        double s = f->ang_sigma, g = exp(-t * t / (2 * s * s)) / (s * sqrt(2 * M_PI));
        double mass = erf(M_PI / 2 / (s * sqrt(2.0)));
        return f->ang_renormalise ? g / mass : g;
    }
    if (f->angle == SP_FANG_LENGTH_DEP) {
        double lo = f->length == SP_FLEN_DISCRETE ? 1 : f->len_lo;
        double hi = f->length == SP_FLEN_DISCRETE ? 16 : f->len_hi;
        double tm = M_PI / 2 - M_PI * (l - lo) / (3 * (hi - lo));
        return fabs(t) <= tm ? 1 / (2 * tm) : 0;
    }
    return t >= f->ang_lo && t <= f->ang_hi ? 1 / (f->ang_hi - f->ang_lo) : 0;
}

static void brute_moments(const sp_facet_dist *f, double m[4])
{
    int nl = 400, nt = 4000;
    m[0] = m[1] = m[2] = m[3] = 0;
    int nlen = f->length == SP_FLEN_DISCRETE ? f->len_pmf.n : nl;
    for (int i = 0; i < nlen; i++) {
        double l, pl;
        if (f->length == SP_FLEN_DISCRETE) {
            l = f->len_pmf.values[i];
            pl = f->len_pmf.prob[i];
        } else {
            double dl = (f->len_hi - f->len_lo) / nl;
            l = f->len_lo + (i + 0.5) * dl;
            pl = density_l(f, l) * dl;
        }
        int nth = f->angle == SP_FANG_DISCRETE ? f->ang_pmf.n : nt;
        for (int k = 0; k < nth; k++) {
            double t, p;
            if (f->angle == SP_FANG_DISCRETE) {
                t = f->ang_pmf.values[k];
                p = f->ang_pmf.prob[k];
            } else {
                double dt = M_PI / nt;
                t = -M_PI / 2 + (k + 0.5) * dt;
                p = density_theta(f, l, t) * dt;
            }
            double w = l * cos(t), h = l * sin(t);
            m[0] += pl * p * w;
            m[1] += pl * p * h;
            m[2] += pl * p * w * w;
            m[3] += pl * p * h * h;
        }
    }
}

TEST(analytic_against_independent_integration)
{
    for (int which = 0; which < 12; which++) {
        sp_facet_dist f;
        const char *name;
        make_dist(which, &f, &name);
        if (f.angle == SP_FANG_BECKMANN5)
            continue;
        sp_facet_stats st;
        CHECK(sp_facet_stats_analytic(&ctx_, &f, &st) == SP_OK);
        double m[4];
        brute_moments(&f, m);
        double vw = m[2] - m[0] * m[0], vh = m[3] - m[1] * m[1];
        /* the midpoint rule on the uniform angle's jumps is good to ~1e-4 */
        double tol = 2e-3 * (1 + fabs(m[2]));
        CHECK_MSG(fabs(st.mean_width.analytic - m[0]) < tol, "%s: eta_w %.9g vs %.9g", name,
                  st.mean_width.analytic, m[0]);
        CHECK_MSG(fabs(st.mean_height.analytic - m[1]) < tol, "%s: eta_h %.9g vs %.9g", name,
                  st.mean_height.analytic, m[1]);
        CHECK_MSG(fabs(st.var_width.analytic - vw) < tol, "%s: var_w %.9g vs %.9g", name,
                  st.var_width.analytic, vw);
        CHECK_MSG(fabs(st.var_height.analytic - vh) < tol, "%s: var_h %.9g vs %.9g", name,
                  st.var_height.analytic, vh);
    }
}

TEST(the_seeds_printed_values)
{
    sp_facet_stats st;
    sp_facet_dist f = seed_example();
    CHECK(sp_facet_stats_analytic(&ctx_, &f, &st) == SP_OK);
    CHECK_NEAR(st.mean_height.analytic, 0.0, 1e-14);     /* eq. 6.41 */
    CHECK_NEAR(st.mean_width.analytic, 2.422, 5e-4);     /* eq. 6.42 */
    CHECK_NEAR(st.var_height.analytic, 40.50, 5e-3);     /* eq. 6.43 */
    /* Appendix C.1: sigma = pi/8 gives E[cos theta] = 0.925797 (C.7) */
    f = base();
    f.len_lo = f.len_hi = 1;
    f.angle = SP_FANG_GAUSSIAN;
    f.ang_sigma = M_PI / 8;
    f.ang_renormalise = 0;
    CHECK(sp_facet_stats_analytic(&ctx_, &f, &st) == SP_OK);
    CHECK_NEAR(st.mean_width.analytic, 0.925797, 5e-7);
    /* uniform x uniform: eta_w = (l+ + l-)/pi, sigma_h^2 = E[l^2]/2 (6.20-6.23) */
    f = base();
    CHECK(sp_facet_stats_analytic(&ctx_, &f, &st) == SP_OK);
    CHECK_NEAR(st.mean_width.analytic, 17.0 / M_PI, 1e-13);
    CHECK_NEAR(st.var_height.analytic, 45.5, 1e-12);
    /* beckmann5: eta_w = 1, sigma_w^2 = 0, sigma_h^2 = 1 (C.26-C.29) */
    f.length = SP_FLEN_NONE;
    f.angle = SP_FANG_BECKMANN5;
    CHECK(sp_facet_stats_analytic(&ctx_, &f, &st) == SP_OK);
    CHECK(st.mean_width.analytic == 1 && st.var_width.analytic == 0 &&
          st.var_height.analytic == 1 && st.mean_height.analytic == 0);
}

TEST(monte_carlo_within_three_standard_errors)
{
    for (int which = 0; which < 12; which++) {
        sp_facet_dist f;
        const char *name;
        make_dist(which, &f, &name);
        sp_facet_stats st;
        CHECK(sp_facet_stats_compute(&ctx_, &f, &st) == SP_OK);
        const sp_facet_stat *s[4] = {&st.mean_width, &st.mean_height, &st.var_width,
                                     &st.var_height};
        const char *k[4] = {"eta_w", "eta_h", "var_w", "var_h"};
        for (int i = 0; i < 4; i++)
            CHECK_MSG(fabs(s[i]->sampled - s[i]->analytic) <=
                          3 * s[i]->std_error + 1e-12 * (1 + fabs(s[i]->analytic)),
                      "%s: %s analytic %.8g sampled %.8g stderr %.3g", name, k[i],
                      s[i]->analytic, s[i]->sampled, s[i]->std_error);
        CHECK(st.samples == f.samples);
    }
}

/* The chi-square quantile at 0.999 (Wilson-Hilferty), k degrees of freedom. */
static double chi2_999(int k)
{
    double z = 3.0902, a = 2.0 / (9.0 * k);
    return k * pow(1 - a + z * sqrt(a), 3);
}

static double chi2(const double *count, const double *expect, int n)
{
    double c = 0;
    for (int i = 0; i < n; i++)
        if (expect[i] > 0)
            c += (count[i] - expect[i]) * (count[i] - expect[i]) / expect[i];
    return c;
}

TEST(chi_square_of_the_discrete_mass_functions)
{
    sp_facet_dist f = seed_example();
    enum { N = 400000 };
    double cl[9] = {0}, ca[17] = {0}, el[9], ea[17];
    sp_facet_rng r;
    sp_facet_rng_seed(&r, 77, 3);
    for (int n = 0; n < N; n++) {
        double l, a;
        CHECK(sp_facet_draw(&f, &r, &l, &a));
        for (int i = 0; i < 9; i++)
            cl[i] += l == f.len_pmf.values[i];
        for (int k = 0; k < 17; k++)
            ca[k] += a == f.ang_pmf.values[k];
    }
    for (int i = 0; i < 9; i++)
        el[i] = N * f.len_pmf.prob[i];
    for (int k = 0; k < 17; k++)
        ea[k] = N * f.ang_pmf.prob[k];
    double xl = chi2(cl, el, 9), xa = chi2(ca, ea, 17);
    printf("chi-square: lengths %.2f (8 dof, 0.999 at %.1f), angles %.2f (16 dof, %.1f)\n", xl,
           chi2_999(8), xa, chi2_999(16));
    CHECK(xl < chi2_999(8));
    CHECK(xa < chi2_999(16));
    /* the test can fail: the same counts against a wrong mass function */
    double wrong[17];
    for (int k = 0; k < 17; k++)
        wrong[k] = N / 17.0;
    CHECK(chi2(ca, wrong, 17) > 10 * chi2_999(16));

    /* beckmann5: the five (angle, length) pairs, binomial */
    f.length = SP_FLEN_NONE;
    f.angle = SP_FANG_BECKMANN5;
    double cb[5] = {0}, eb[5];
    static const double P[5] = {1, 4, 6, 4, 1};
    for (int n = 0; n < N; n++) {
        double l, a;
        sp_facet_draw(&f, &r, &l, &a);
        int k = (int)lround(tan(a)) + 2;
        CHECK(k >= 0 && k < 5 && fabs(l - sqrt(1.0 + (k - 2) * (k - 2))) < 1e-15);
        if (k >= 0 && k < 5)
            cb[k]++;
    }
    for (int k = 0; k < 5; k++)
        eb[k] = N * P[k] / 16;
    double xb = chi2(cb, eb, 5);
    printf("chi-square: beckmann5 %.2f (4 dof, %.1f)\n", xb, chi2_999(4));
    CHECK(xb < chi2_999(4));
}

TEST(chi_square_of_binned_continuous_densities)
{
    /* 20 bins of the length (linear) and angle (Gaussian, length-dependent)
     * against the integrated densities (midpoint sums of 200 per bin) */
    enum { N = 400000, B = 20 };
    for (int which = 0; which < 3; which++) {
        sp_facet_dist f = base();
        if (which == 0) {
            f.length = SP_FLEN_LINEAR;
            f.len_ratio = 3;
        } else if (which == 1) {
            f.angle = SP_FANG_GAUSSIAN;
            f.ang_sigma = 0.7;
        } else {
            f.angle = SP_FANG_LENGTH_DEP;
        }
        double count[B] = {0}, expect[B] = {0};
        sp_facet_rng r;
        sp_facet_rng_seed(&r, 5 + which, 0);
        for (int n = 0; n < N; n++) {
            double l, a;
            sp_facet_draw(&f, &r, &l, &a);
            double u = which == 0 ? (l - 1) / 15 : (a + M_PI / 2) / M_PI;
            int b = (int)(u * B);
            count[b < 0 ? 0 : b >= B ? B - 1 : b]++;
        }
        for (int b = 0; b < B; b++)
            for (int q = 0; q < 200; q++) {
                double u = (b + (q + 0.5) / 200) / B;
                if (which == 0) {
                    expect[b] += N * density_l(&f, 1 + 15 * u) * 15.0 / (B * 200);
                } else if (which == 1) {
                    expect[b] += N * density_theta(&f, 1, -M_PI / 2 + M_PI * u) * M_PI / (B * 200);
                } else { /* integrate the conditional over the uniform length */
                    double s = 0;
                    for (int j = 0; j < 300; j++)
                        s += density_theta(&f, 1 + 15 * (j + 0.5) / 300, -M_PI / 2 + M_PI * u) /
                             300;
                    expect[b] += N * s * M_PI / (B * 200);
                }
            }
        double x = chi2(count, expect, B);
        CHECK_MSG(x < chi2_999(B - 1), "case %d: chi-square %.2f > %.2f", which, x,
                  chi2_999(B - 1));
    }
}

TEST(draws_are_reproducible_and_take_two_deviates)
{
    sp_facet_dist f = base();
    f.angle = SP_FANG_GAUSSIAN;
    f.ang_renormalise = 0;
    f.ang_sigma = 1.2; /* many draws beyond +-90 deg: they still take two */
    sp_facet_rng a, b, c;
    sp_facet_rng_seed(&a, 9, 4);
    sp_facet_rng_seed(&b, 9, 4);
    sp_facet_rng_seed(&c, 9, 5);
    int none = 0, differ = 0;
    for (int i = 0; i < 1000; i++) {
        double l1, t1, l2, t2, l3, t3;
        int ok1 = sp_facet_draw(&f, &a, &l1, &t1);
        int ok2 = sp_facet_draw(&f, &b, &l2, &t2);
        int ok3 = sp_facet_draw(&f, &c, &l3, &t3);
        CHECK(ok1 == ok2);
        if (ok1 && ok2)
            CHECK(l1 == l2 && t1 == t2);
        none += !ok1;
        differ += ok1 && ok3 && l1 != l3;
        if (ok1)
            CHECK(fabs(t1) <= M_PI / 2);
    }
    CHECK(none > 100);   /* P(|theta| > 90 deg) = 19% at sigma 1.2 */
    CHECK(differ > 500); /* another stream, other facets */
    /* two deviates per facet: 1000 draws advanced the state by 2000 */
    sp_facet_rng d;
    sp_facet_rng_seed(&d, 9, 4);
    for (int i = 0; i < 2000; i++)
        sp_facet_rng_uniform(&d);
    CHECK(!memcmp(&d, &a, sizeof d));
}

TEST(validation_names_the_value)
{
    sp_facet_dist f = base();
    double a[3] = {-0.5, 0, 0.5}, w[3] = {1, 2, 0.5};
    f.angle = SP_FANG_DISCRETE;
    CHECK(sp_facet_pmf_set(&ctx_, &f.ang_pmf, a, w, 3, "angle discrete_deg") == SP_OK);
    CHECK(sp_facet_dist_validate(&ctx_, &f) == SP_ERR_INVALID);
    CHECK(strstr(ctx_.error, "-28.6479") != NULL && strstr(ctx_.error, "symmetric") != NULL);
    double a2[2] = {0.3, 0.2}, w2[2] = {1, 1};
    CHECK(sp_facet_pmf_set(&ctx_, &f.ang_pmf, a2, w2, 2, "angle discrete_deg") == SP_OK);
    CHECK(sp_facet_dist_validate(&ctx_, &f) == SP_ERR_INVALID); /* -0.3 missing */
    double w3[3] = {1, -1, 1};
    CHECK(sp_facet_pmf_set(&ctx_, &f.ang_pmf, a, w3, 3, "angle discrete_deg") == SP_ERR_INVALID);
    CHECK(strstr(ctx_.error, "weight of value 0 is -1") != NULL);
    f = base();
    f.angle = SP_FANG_BECKMANN5;
    CHECK(sp_facet_dist_validate(&ctx_, &f) == SP_ERR_INVALID);
    CHECK(strstr(ctx_.error, "no 'length:'") != NULL);
    f = base();
    f.len_lo = 0;
    CHECK(sp_facet_dist_validate(&ctx_, &f) == SP_ERR_INVALID);
    f = base();
    f.angle = SP_FANG_GAUSSIAN;
    f.ang_sigma = 0;
    CHECK(sp_facet_dist_validate(&ctx_, &f) == SP_ERR_INVALID);
    f = base();
    f.ang_hi = 2;
    CHECK(sp_facet_dist_validate(&ctx_, &f) == SP_ERR_INVALID);
    f = base();
    f.length = SP_FLEN_LINEAR;
    f.len_ratio = -1;
    CHECK(sp_facet_dist_validate(&ctx_, &f) == SP_ERR_INVALID);
}

int main(void)
{
    sp_context_init(&ctx_);
    RUN(erfinv_inverts_erf);
    RUN(analytic_against_independent_integration);
    RUN(the_seeds_printed_values);
    RUN(monte_carlo_within_three_standard_errors);
    RUN(chi_square_of_the_discrete_mass_functions);
    RUN(chi_square_of_binned_continuous_densities);
    RUN(draws_are_reproducible_and_take_two_deviates);
    RUN(validation_names_the_value);
    return sp_test_summary();
}
