/*
 * test_facet_field.c -- the field of one facet: the integral F(a, b) in
 * every regime against composite Simpson integration done here; the closed
 * form against adaptive quadrature (sp_facet_field_quadrature, itself
 * checked against a brute-force Simpson sum) over the documented regime
 * (facets 1-100 um, 20-200 mm from the line); the point limit; the exact
 * beta against the seed's for a facet along the line of sight; long facets
 * cut into pieces; the seed form's options.
 */
#include "harness.h"
#include "scanplane.h"

#include <complex.h>

/* Composite Simpson of exp(i (a u + b u^2)) over [-1/2, 1/2]. */
static double complex simpson_F(double complex a, double b)
{
    int n = 2 * (int)ceil(2000 + 200 * cabs(a) + 200 * b);
    double h = 1.0 / n;
    double complex s = 0;
    for (int i = 0; i <= n; i++) {
        double u = -0.5 + i * h;
        double w = (i == 0 || i == n) ? 1 : (i & 1) ? 4 : 2;
        s += w * cexp(I * (a * u + b * u * u));
    }
    return s * h / 3.0;
}

static double complex F(double complex a, double b)
{
    double re, im;
    sp_facet_F(creal(a), cimag(a), b, &re, &im);
    return re + I * im;
}

TEST(F_every_regime_against_simpson)
{
    /* around the regime boundaries b = 0.1, |a| = 4, a = b, and far out */
    const double as[] = {0, 1e-9, 0.3, 3.999, 4.001, 7, 0.0999, 0.1001, 0.5, 2.4, 2.6,
                         30, -55, 250, 999, -1e3};
    const double bs[] = {0, 1e-12, 1e-6, 0.05, 0.0999, 0.1001, 0.3, 2.5, 7, 40};
    const double ims[] = {0, 0.004, -0.003};
    double worst = 0;
    for (size_t i = 0; i < sizeof as / sizeof as[0]; i++)
        for (size_t j = 0; j < sizeof bs / sizeof bs[0]; j++)
            for (size_t m = 0; m < 3; m++) {
                double complex a = as[i] + I * ims[m];
                double complex want = simpson_F(a, bs[j]), got = F(a, bs[j]);
                double e = cabs(got - want);
                worst = fmax(worst, e);
                CHECK_MSG(e < 1e-11, "F(%g%+gi, %g) = %.15g%+.15gi, Simpson %.15g%+.15gi",
                          creal(a), cimag(a), bs[j], creal(got), cimag(got), creal(want),
                          cimag(want));
            }
    printf("F: worst |closed - Simpson| = %.3g\n", worst);
}

TEST(F_limits_and_symmetry)
{
    CHECK_NEAR(creal(F(0, 0)), 1.0, 1e-15);
    CHECK_NEAR(cimag(F(0, 0)), 0.0, 1e-15);
    for (double a = 0.5; a < 200; a *= 1.7) {
        double complex f = F(a, 0);
        CHECK_NEAR(creal(f), sin(a / 2) / (a / 2), 1e-14);
        CHECK_NEAR(cimag(f), 0.0, 1e-14);
        double complex p = F(a, 1.3), q = F(-a, 1.3);
        CHECK_NEAR(creal(p), creal(q), 1e-14);
        CHECK_NEAR(cimag(p), cimag(q), 1e-14);
    }
    /* a pure chirp: F(0, b) = sqrt(pi / b) e^{i pi/4} C-type limit for
     * large b: |F| -> sqrt(pi / b) */
    CHECK_NEAR(cabs(F(0, 4e4)), sqrt(M_PI / 4e4), 2e-4 * sqrt(M_PI / 4e4) + 1e-4);
}

static sp_display mark1(void)
{
    sp_display d;
    sp_display_default(&d);
    return d;
}

static sp_emitter facet(double x1, double z1, double x2, double z2, double amp,
                        double phase, double tilt)
{
    sp_emitter e = sp_emitter_make(x1, z1, amp, phase);
    e.kind = SP_EMIT_FACET;
    e.x2 = x2;
    e.z2 = z2;
    e.tilt = tilt;
    return e;
}

static double complex field(const sp_display *d, const sp_emitter *e, double x,
                            const sp_facet_opts *o)
{
    double re, im;
    sp_facet_field(d, e, x, o, &re, &im);
    return re + I * im;
}

static double complex quad(const sp_display *d, const sp_emitter *e, double x)
{
    double re, im;
    sp_status st = sp_facet_field_quadrature(d, e, x, 1e-13, &re, &im);
    CHECK(st == SP_OK);
    return re + I * im;
}

TEST(quadrature_against_brute_force_simpson)
{
    sp_display d = mark1();
    double k = sp_display_k(&d);
    sp_emitter e = facet(1.0, -25.0, 1.06, -25.03, 1.7, 0.4, 3.0);
    for (double x = -12; x <= 12; x += 6) {
        int n = 200000;
        double complex s = 0;
        for (int i = 0; i <= n; i++) {
            double t = (double)i / n, w = (i == 0 || i == n) ? 1 : (i & 1) ? 4 : 2;
            double px = e.x + t * (e.x2 - e.x) - x, pz = e.z + t * (e.z2 - e.z);
            double r = sqrt(px * px + pz * pz);
            s += w * (1.0 / r) * cexp(I * (k * r + e.phase + e.tilt * t));
        }
        s *= e.amplitude / (3.0 * n);
        double complex q = quad(&d, &e, x);
        CHECK_MSG(cabs(q - s) < 1e-10 * cabs(s) + 1e-12, "x = %g: quad %.12g%+.12gi vs %.12g%+.12gi",
                  x, creal(q), cimag(q), creal(s), cimag(s));
    }
}

TEST(closed_form_against_quadrature_in_the_regime)
{
    sp_display d = mark1();
    double k = sp_display_k(&d);
    unsigned long long rng = 42;
    double worst_ratio = 0, worst = 0;
    for (int trial = 0; trial < 400; trial++) {
        double len = 1e-3 * pow(100.0, sp_test_rand(&rng));   /* 1-100 um, log */
        double dist = 20.0 * pow(10.0, sp_test_rand(&rng));   /* 20-200 mm     */
        double ang = 2 * M_PI * sp_test_rand(&rng);
        double xc = -16 + 32 * sp_test_rand(&rng);
        double tilt = k * len * (2 * sp_test_rand(&rng) - 1);
        double lx = len * cos(ang), lz = len * sin(ang);
        sp_emitter e = facet(xc - lx / 2, -dist - lz / 2, xc + lx / 2, -dist + lz / 2, 1.0,
                             6.28 * sp_test_rand(&rng), tilt);
        double x = -16 + 32 * sp_test_rand(&rng);
        double complex c = field(&d, &e, x, NULL), q = quad(&d, &e, x);
        double R = hypot(xc - x, dist);
        /* the expansion's phase bound k L^3 / (24 sqrt 3 R^2) times a few,
         * plus the fall-off's second-order term (L / R)^2 */
        double bound = 3.0 * k * pow(len, 3) / (24 * sqrt(3.0) * R * R) + pow(len / R, 2) +
                       4e-16 * k * R; /* + the rounding of the phase k R itself */
        double err = cabs(c - q) * R; /* relative to E0 g(R) */
        worst = fmax(worst, err);
        worst_ratio = fmax(worst_ratio, err / bound);
        CHECK_MSG(err <= bound, "L = %g um, R = %g mm: error %.3g > bound %.3g", len * 1e3, R,
                  err, bound);
    }
    printf("closed form vs quadrature: worst error %.3g of E0 g(R), worst error/bound %.3g\n",
           worst, worst_ratio);
}

TEST(point_limit)
{
    sp_display d = mark1();
    sp_emitter p = sp_emitter_make(2.0, -40.0, 1.3, 0.7);
    for (double len = 1e-4; len >= 1e-8; len /= 10) {
        sp_emitter e = facet(2.0, -40.0, 2.0 + 0.6 * len, -40.0 + 0.8 * len, 1.3, 0.7, 0.0);
        double worst = 0;
        for (double x = -16; x <= 16; x += 4) {
            double complex f = field(&d, &e, x, NULL), g = field(&d, &p, x, NULL);
            worst = fmax(worst, cabs(f - g) / cabs(g));
        }
        /* the difference is the phase k (L.q^) / 2 of the centre offset */
        CHECK_MSG(worst <= 0.6 * sp_display_k(&d) * len + 1e-12, "L = %g mm: %.3g", len, worst);
        if (len <= 1e-8)
            CHECK(worst < 1e-4);
    }
}

TEST(exact_beta_along_the_line_of_sight)
{
    sp_display d = mark1();
    /* a 100 um facet pointing at the sample x = 0, 20 mm away */
    sp_emitter e = facet(0.0, -20.0, 0.0, -20.1, 1.0, 0.0, 0.0);
    double complex q = quad(&d, &e, 0.0);
    sp_facet_opts exact, seedb;
    sp_facet_opts_default(&exact);
    seedb = exact;
    seedb.beta = SP_FACET_BETA_SEED;
    /* relative to the field (here the edge waves: |F| ~ 2 / (k L)) */
    double e_exact = cabs(field(&d, &e, 0.0, &exact) - q) / cabs(q);
    double e_seed = cabs(field(&d, &e, 0.0, &seedb) - q) / cabs(q);
    printf("along the line of sight: relative error %.3g with the exact beta, %.3g with "
           "the seed's\n", e_exact, e_seed);
    CHECK(e_exact < 1e-5);
    CHECK(e_seed > 0.02);
}

TEST(seed_form_agrees_where_its_assumptions_hold)
{
    sp_display d = mark1();
    sp_facet_opts o;
    sp_facet_opts_default(&o);
    o.form = SP_FACET_FORM_SEED;
    /* a 20 um facet across the line of sight, 50 mm away: the seed form
     * (libcerf, fast45, or 10 asymptotic terms) within ~k L^3/R^2 */
    sp_emitter e = facet(-0.01, -50.0, 0.01, -50.0, 1.0, 0.2, 1.5);
    double k = sp_display_k(&d), bound = k * 8e-6 / 2500.0 + 5e-6;
    for (double x = -15; x <= 15; x += 3) {
        double complex q = quad(&d, &e, x);
        double R = hypot(x, 50.0);
        o.erf = SP_FACET_ERF_LIBCERF;
        CHECK(cabs(field(&d, &e, x, &o) - q) * R < bound + 2 * 0.02 / R);
        o.erf = SP_FACET_ERF_FAST45;
        CHECK(cabs(field(&d, &e, x, &o) - q) * R < bound + 2 * 0.02 / R);
    }
    /* the asymptotic erf fails where an argument is small (|z| < 3): at the
     * specular point of a facet whose beta is small, e.g. x = 0 here */
    o.erf = SP_FACET_ERF_ASYMPTOTIC;
    o.asym_terms = 8;
    sp_emitter big = facet(-0.05, -20.0, 0.05, -20.0, 1.0, 0.0, 0.0);
    double complex q0 = quad(&d, &big, 0.0);
    CHECK(cabs(field(&d, &big, 0.0, &o) - q0) * 20.0 > 1e-2);
}

TEST(long_facets_are_cut_into_pieces)
{
    sp_display d = mark1();
    sp_facet_opts o, bare;
    sp_facet_opts_default(&o);
    bare = o;
    bare.split_tol = 0;
    /* 1 mm at 10 mm: far outside the regime */
    sp_emitter e = facet(-0.5, -10.0, 0.5, -10.2, 1.0, 0.0, 0.0);
    int n = sp_facet_piece_count(&d, &e, &o);
    CHECK(n >= 5);
    CHECK(sp_facet_piece_count(&d, &e, &bare) == 1);
    double we = 0, wb = 0;
    for (double x = -3; x <= 3; x += 0.25) {
        double complex q = quad(&d, &e, x);
        double g = 1.0 / hypot(x, 10.1); /* errors relative to E0 g(R) */
        we = fmax(we, cabs(field(&d, &e, x, &o) - q) / g);
        wb = fmax(wb, cabs(field(&d, &e, x, &bare) - q) / g);
    }
    printf("1 mm facet at 10 mm: %d pieces, error %.3g of E0 g (uncut %.3g)\n", n, we, wb);
    CHECK(we < 1e-3);
    CHECK(wb > 1e-2);
}

int main(void)
{
    RUN(F_every_regime_against_simpson);
    RUN(F_limits_and_symmetry);
    RUN(quadrature_against_brute_force_simpson);
    RUN(closed_form_against_quadrature_in_the_regime);
    RUN(point_limit);
    RUN(exact_beta_along_the_line_of_sight);
    RUN(seed_form_agrees_where_its_assumptions_hold);
    RUN(long_facets_are_cut_into_pieces);
    return sp_test_summary();
}
