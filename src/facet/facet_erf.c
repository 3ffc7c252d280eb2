/*
 * facet_erf.c -- the complex error function the facet field needs.
 *
 * erf(z) = (2 / sqrt(pi)) integral_0^z exp(-t^2) dt for complex z, through
 * libcerf (S. G. Johnson's Faddeeva-function algorithms, Debian libcerf;
 * relative error ~1e-13 or better everywhere): the reference every other
 * erf in this project is held to.
 *
 * The seed's asymptotic expansion (Appendix B, eq. B.10), from repeated
 * integration by parts of erfc(z) = (2/sqrt(pi)) integral_z^inf exp(-t^2) dt:
 *     erf(z) ~ 1 - exp(-z^2) / (z sqrt(pi)) sum_{n<N} (-1)^n (2n-1)!! / (2 z^2)^n
 * ((-1)!! = 1).  On the 45-degree line z = e^{i pi/4} r, z^2 = i r^2, so
 *     erf(e^{i pi/4} r) ~ 1 - exp(-i (r^2 + pi/4)) / (r sqrt(pi))
 *                             sum_{n<N} i^n (2n-1)!! / (2 r^2)^n :
 * the even terms are real and the odd ones imaginary, as the seed noted.
 * The series diverges for every r; its terms shrink while n < r^2 + 1/2, so
 * at |z| = r it can do no better than about its smallest term, ~exp(-r^2):
 * useless below |z| ~ 3 (table in docs/facet.md, checked by
 * tests/facet/test_facet_erf.c).  Its real and imaginary parts are the
 * asymptotic series of the Fresnel auxiliary functions, whose remainders are
 * bounded by the first neglected term (DLMF 7.12(ii)), so the error of N
 * terms is at most sqrt(2) |term N| / (r sqrt(pi)) (tested).
 *
 * References: DLMF 7.2, 7.12; the seed, Appendix B; libcerf (J. Wuttke,
 * after S. G. Johnson, "Faddeeva Package", MIT).
 */
#include "scanplane/facet.h"
#include "facet/facet_internal.h"

#include <cerf.h>
#include <math.h>

void sp_erf_complex(double re, double im, double *out_re, double *out_im)
{
    double complex w = cerf(re + I * im);
    *out_re = creal(w);
    *out_im = cimag(w);
}

double complex fc_erf(double complex z)
{
    return cerf(z);
}

double complex fc_erfcx(double complex z)
{
    return cerfcx(z);
}

/* sum_{n<N} i^n (2n-1)!! / (2 r^2)^n. */
static double complex asymptotic_sum(double r, int nterms)
{
    double inv = 1.0 / (2.0 * r * r), term = 1.0;
    double complex sum = 0.0, in = 1.0;
    for (int n = 0; n < nterms; n++) {
        sum += in * term;
        term *= (2.0 * n + 1.0) * inv; /* (2n+1)!! / (2 r^2)^(n+1) */
        in *= I;
    }
    return sum;
}

double complex fc_erf45_asymptotic(double r, int nterms)
{
    if (!(r > 0))
        return 0.0;
    double complex tail = cexp(-I * (r * r + 0.25 * M_PI)) / (r * sqrt(M_PI));
    return 1.0 - tail * asymptotic_sum(r, nterms < 1 ? 1 : nterms);
}

void sp_erf45_asymptotic(double r, int nterms, double *re, double *im)
{
    double complex w = fc_erf45_asymptotic(r, nterms);
    *re = creal(w);
    *im = cimag(w);
}
