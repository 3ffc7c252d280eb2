/* test_view_cis.c -- spv_cis (view_cis.c: exp(i phi) by Cody-Waite
 * reduction and Taylor polynomials, vectorised) against libm's cos and sin
 * over the ranges the views' tables use: small angles, the quadrant
 * boundaries k pi/2 (where the reduction picks the neighbour and the sign
 * swaps), negative phases, phases up to the reduction's limit 3e6 (the kz
 * phase of a far eye) and beyond it (libm's path), and a NaN.  A wrong
 * Taylor coefficient gives 1e-9 or more, a wrong quadrant 1. */
#include "harness.h"
#include "view/view_internal.h"

#include <complex.h>

static unsigned long long seed = 7;

/* The largest |exp(i phi) - (cos phi + i sin phi)| over n phases drawn by
 * gen (libm's cos and sin are exact to an ulp for every double phi). */
static double worst_error(double (*gen)(int), int n)
{
    double *phi = malloc(sizeof *phi * (size_t)n);
    double complex *out = malloc(sizeof *out * (size_t)n);
    for (int i = 0; i < n; i++)
        phi[i] = gen(i);
    spv_cis(phi, n, out);
    double worst = 0;
    for (int i = 0; i < n; i++) {
        double e = cabs(out[i] - (cos(phi[i]) + I * sin(phi[i])));
        worst = fmax(worst, e);
    }
    free(phi);
    free(out);
    return worst;
}

static double small(int i) { (void)i; return -100.0 + 200.0 * sp_test_rand(&seed); }
static double boundaries(int i)
{
    double k = (double)(i / 4 - 5000), off[4] = {-1e-13, 0.0, 1e-13, M_PI / 4};
    return k * M_PI_2 + off[i % 4];
}
static double large(int i)
{
    double u = sp_test_rand(&seed);
    return (i % 2 ? -1.0 : 1.0) * pow(10.0, 2.0 + 4.4 * u); /* up to 2.5e6 */
}
static double beyond(int i) { return 3.0e6 + 1e4 * i + sp_test_rand(&seed); }

TEST(small_phases)
{
    double e = worst_error(small, 100000);
    printf("|phi| <= 100: worst error %.3g\n", e);
    CHECK(e < 1e-15);
}

TEST(quadrant_boundaries)
{
    double e = worst_error(boundaries, 40000);
    printf("k pi/2 +- 1e-13, k pi/2 + pi/4, |k| <= 5000: worst error %.3g\n", e);
    CHECK(e < 1e-15);
}

/* Up to 2.5e6 rad the reduction stays exact: the error does not grow. */
TEST(large_phases)
{
    double e = worst_error(large, 100000);
    printf("100 <= |phi| <= 2.5e6: worst error %.3g\n", e);
    CHECK(e < 1e-15);
}

TEST(beyond_the_reduction_and_nan)
{
    CHECK(worst_error(beyond, 1000) < 1e-15);
    double phi[3] = {0.5, NAN, 1.0};
    double complex out[3];
    spv_cis(phi, 3, out);
    CHECK(isnan(creal(out[1])));
    CHECK_NEAR(creal(out[0]), cos(0.5), 1e-16);
    CHECK_NEAR(cimag(out[2]), sin(1.0), 1e-16);
}

int main(void)
{
    RUN(small_phases);
    RUN(quadrant_boundaries);
    RUN(large_phases);
    RUN(beyond_the_reduction_and_nan);
    return sp_test_summary();
}
