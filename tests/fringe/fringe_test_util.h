/*
 * fringe_test_util.h -- helpers shared by the fringe tests: a small display,
 * an independent Nyquist test written out from the seed's rule, and the
 * closed form of one point's fringe.  Nothing here calls the code under test.
 */
#ifndef SP_FRINGE_TEST_UTIL_H
#define SP_FRINGE_TEST_UTIL_H

#include <complex.h>
#include <math.h>

#include "scanplane.h"

/* A small Mark-I-like display (4096 samples at 1 um: x in [-2.048, 2.048]). */
static inline sp_display ft_display(int samples, double theta_deg)
{
    sp_display d;
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d.samples = samples;
    d.scanplanes = 4;
    d.reference_angle_deg = theta_deg;
    return d;
}

static inline double ft_x(const sp_display *d, int i)
{
    return (i - 0.5 * (d->samples - 1)) * d->pitch_mm;
}

/* The seed's rule, written directly: the local frequency
 * f = ((x - x0)/r - sin theta)/lambda must satisfy |f| <= 1/(2 pitch)
 * (or 0 <= f <= 1/(2 pitch) single-sideband). */
static inline int ft_inside_nyquist(const sp_display *d, double x0, double z0,
                                    double x)
{
    double lambda = d->wavelength_nm * 1e-6;
    double r = sqrt((x - x0) * (x - x0) + z0 * z0);
    double f = ((x - x0) / r - sin(d->reference_angle_deg * M_PI / 180.0)) / lambda;
    double fn = 1.0 / (2.0 * d->pitch_mm);
    if (d->nyquist == SP_NYQUIST_SINGLE_SIDEBAND)
        return f >= 0 && f <= fn;
    return fabs(f) <= fn;
}

static inline double ft_g(const sp_display *d, double r)
{
    return d->falloff == SP_FALLOFF_INVERSE_R        ? 1.0 / r
           : d->falloff == SP_FALLOFF_INVERSE_SQRT_R ? pow(r, -0.5)
                                                     : 1.0;
}

/* O R* / A_R of one point at x (no Nyquist test): a g(r) e^{i(kr+phi-kx sin)}. */
static inline double complex ft_u(const sp_display *d, double x0, double z0,
                                  double a, double phi, double x)
{
    double k = 2.0 * M_PI / (d->wavelength_nm * 1e-6);
    double r = sqrt((x - x0) * (x - x0) + z0 * z0);
    double st = sin(d->reference_angle_deg * M_PI / 180.0);
    return a * ft_g(d, r) * cexp(I * (k * r + phi - k * x * st));
}

/* Relative RMS difference ||a - b|| / ||b||  (0 when both vanish). */
static inline double ft_rel_rms(const double *a, const double *b, int n)
{
    double num = 0, den = 0;
    for (int i = 0; i < n; i++) {
        num += (a[i] - b[i]) * (a[i] - b[i]);
        den += b[i] * b[i];
    }
    return den > 0 ? sqrt(num / den) : sqrt(num);
}

#endif
