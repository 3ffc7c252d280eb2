/*
 * test_facet_erf.c -- the complex error function of the facet stage:
 * libcerf against values computed independently (mpmath, 40 digits,
 * tests/facet/gen_erf_refs.py; stored here), the seed's asymptotic
 * expansion on the 45-degree line (its error table: bounded by the first
 * neglected term, poor below |z| ~ 3, good above), and the fast 45-degree
 * approximation against libcerf on a dense grid.
 */
#include "harness.h"
#include "scanplane.h"

#include <complex.h>

/* {Re z, Im z, Re erf z, Im erf z} */
static const double REFS[][4] = {
    {0.5, 0, 0.52049987781304652, 0},
    {-1.25, 0, -0.92290012825645829, 0},
    {1, 1, 1.3161512816979477, 0.19045346923783468},
    {-2, 0.5, -1.0035022433130363, 0.0047409030312943364},
    {3, -3, 0.86782649757545116, 0.012152181790312256},
    {0.29999999999999999, -4, 865230.15857056819, 804043.16978946642},
    {10, 0.10000000000000001, 1, 1.8263848109546438e-45},
    {-5, -5, -0.93037960374309514, -0.038936190895121382},
    {0.001, 0.001, 0.0011283799193478393, 0.0011283784148422831},
    {6, 6.5, 32.772540760200535, -9.1080636612559864},
    {0.02, -0.69999999999999996, 0.036827709185087161, -0.93976734659599537},
    {-0.90000000000000002, 2.2000000000000002, 3.790260050412618, -13.24449534245454},
    {4.5, 0.25, 1.0000000001397369, 1.5543661500001142e-10},
    {0.070710678118654752, 0.070710678118654752, 0.080053617819968156, 0.079521698578871106},
    {0.070710678118654752, -0.070710678118654752, 0.080053617819968156, -0.079521698578871106},
    {0.35355339059327379, 0.35355339059327379, 0.42955316425016765, 0.36335902658984159},
    {0.35355339059327379, -0.35355339059327379, 0.42955316425016765, -0.36335902658984159},
    {0.70710678118654757, 0.70710678118654757, 0.96926421194421597, 0.47414763664099424},
    {0.70710678118654757, -0.70710678118654757, 0.96926421194421597, -0.47414763664099424},
    {1.4142135623730951, 1.4142135623730951, 1.0103117120254894, -0.27392575946353986},
    {1.4142135623730951, -1.4142135623730951, 1.0103117120254894, 0.27392575946353986},
    {2.1213203435596424, 2.1213203435596424, 1.1780175780881446, -0.056409615960234465},
    {2.1213203435596424, -2.1213203435596424, 1.1780175780881446, 0.056409615960234465},
    {3.5355339059327378, 3.5355339059327378, 0.90909694037462607, 0.066662844328953946},
    {3.5355339059327378, -3.5355339059327378, 0.90909694037462607, -0.066662844328953946},
    {5.6568542494923806, 5.6568542494923806, 1.0258231628960894, 0.065614342106600457},
    {5.6568542494923806, -5.6568542494923806, 1.0258231628960894, -0.065614342106600457},
    {14.142135623730951, 14.142135623730951, 0.99353910452753691, -0.027459521636957737},
    {14.142135623730951, -14.142135623730951, 0.99353910452753691, 0.027459521636957737},
};

TEST(libcerf_matches_independent_values)
{
    for (size_t i = 0; i < sizeof REFS / sizeof REFS[0]; i++) {
        double re, im;
        sp_erf_complex(REFS[i][0], REFS[i][1], &re, &im);
        double err = cabs((re + I * im) - (REFS[i][2] + I * REFS[i][3]));
        double mag = cabs(REFS[i][2] + I * REFS[i][3]);
        CHECK_MSG(err <= 1e-12 * fmax(mag, 1e-3), "erf(%g%+gi) = %.17g%+.17gi, want %.17g%+.17gi",
                  REFS[i][0], REFS[i][1], re, im, REFS[i][2], REFS[i][3]);
    }
}

TEST(odd_and_conjugate_symmetry)
{
    double z[][2] = {{0.3, 0.8}, {2.5, -1.5}, {4, 4}, {0.01, 7}};
    for (size_t i = 0; i < 4; i++) {
        double a, b, c, d, e, f;
        sp_erf_complex(z[i][0], z[i][1], &a, &b);
        sp_erf_complex(-z[i][0], -z[i][1], &c, &d);
        sp_erf_complex(z[i][0], -z[i][1], &e, &f);
        CHECK_NEAR(a, -c, 1e-14 * fmax(1, fabs(a)));
        CHECK_NEAR(b, -d, 1e-14 * fmax(1, fabs(b)));
        CHECK_NEAR(a, e, 1e-14 * fmax(1, fabs(a)));
        CHECK_NEAR(b, -f, 1e-14 * fmax(1, fabs(b)));
    }
}

static double err_asym(double r, int n)
{
    double re, im, cr, ci;
    sp_erf45_asymptotic(r, n, &re, &im);
    sp_erf_complex(r * M_SQRT1_2, r * M_SQRT1_2, &cr, &ci);
    return cabs((re + I * im) - (cr + I * ci));
}

/* |term N| / (r sqrt(pi)) with term N = (2N-1)!! / (2 r^2)^N. */
static double first_neglected(double r, int n)
{
    double t = 1.0;
    for (int k = 0; k < n; k++)
        t *= (2.0 * k + 1.0) / (2.0 * r * r);
    return t / (r * sqrt(M_PI));
}

TEST(asymptotic_error_is_bounded_by_the_first_neglected_term)
{
    static const double R[] = {0.5, 1, 1.5, 2, 3, 4, 5, 6, 8, 10, 20};
    static const int N[] = {1, 2, 3, 4, 6, 8, 10, 12, 16, 20};
    for (size_t i = 0; i < sizeof R / sizeof R[0]; i++)
        for (size_t j = 0; j < sizeof N / sizeof N[0]; j++) {
            double e = err_asym(R[i], N[j]), b = first_neglected(R[i], N[j]);
            /* real and imaginary parts each within their first neglected
             * term (DLMF 7.12(ii)): the modulus within sqrt(2) of it (plus
             * the rounding of the two evaluations, ~1e-15) */
            CHECK_MSG(e <= M_SQRT2 * b * (1 + 1e-9) + 5e-15, "r = %g, N = %d: error %.3g > bound %.3g",
                      R[i], N[j], e, M_SQRT2 * b);
        }
}

TEST(asymptotic_is_poor_below_three_and_good_above)
{
    /* The best any number of terms can do at r: the smallest error over N. */
    double best[4] = {1, 1, 1, 1};
    const double r[4] = {1, 2, 4, 6};
    for (int k = 0; k < 4; k++)
        for (int n = 1; n <= 60; n++)
            best[k] = fmin(best[k], err_asym(r[k], n));
    CHECK_MSG(best[0] > 5e-2, "r = 1: best %.3g", best[0]);
    CHECK_MSG(best[1] > 1e-3 && best[1] < 1e-1, "r = 2: best %.3g", best[1]);
    CHECK_MSG(best[2] < 1e-7, "r = 4: best %.3g", best[2]);
    CHECK_MSG(best[3] < 1e-14, "r = 6: best %.3g", best[3]);
    /* more terms help at large r, hurt at small r */
    CHECK(err_asym(8, 12) < err_asym(8, 4));
    CHECK(err_asym(1.2, 8) > err_asym(1.2, 2));
}

TEST(fast45_matches_libcerf_on_a_dense_grid)
{
    double worst = 0, at = 0;
    for (int i = 0; i <= 400000; i++) {
        double r = i * 1e-4, re, im, cr, ci;
        sp_erf45_fast(r, &re, &im);
        sp_erf_complex(r * M_SQRT1_2, r * M_SQRT1_2, &cr, &ci);
        double e = cabs((re + I * im) - (cr + I * ci));
        if (e > worst) {
            worst = e;
            at = r;
        }
    }
    printf("fast45: worst absolute error %.3g at r = %g\n", worst, at);
    CHECK_MSG(worst < 3e-12, "worst %.3g at r = %g", worst, at);
    /* where the table ends and the asymptotic series takes over, and far
     * out (beyond r ~ 1e4 libcerf's own input z = r (1 + i) / sqrt 2 is
     * rounded enough to move the phase r^2 by ~r^2 1e-16: not comparable) */
    double far[] = {5.999999, 6.0, 6.000001, 50, 1e3};
    for (int i = 0; i < 5; i++) {
        double re, im, cr, ci;
        sp_erf45_fast(far[i], &re, &im);
        sp_erf_complex(far[i] * M_SQRT1_2, far[i] * M_SQRT1_2, &cr, &ci);
        CHECK_NEAR(re, cr, 1e-11);
        CHECK_NEAR(im, ci, 1e-11);
    }
}

int main(void)
{
    RUN(libcerf_matches_independent_values);
    RUN(odd_and_conjugate_symmetry);
    RUN(asymptotic_error_is_bounded_by_the_first_neglected_term);
    RUN(asymptotic_is_poor_below_three_and_good_above);
    RUN(fast45_matches_libcerf_on_a_dense_grid);
    return sp_test_summary();
}
