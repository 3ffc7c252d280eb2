/*
 * view_cis.c -- exp(i phi) for arrays of phases, for the views' tables.
 *
 * A view of the fast path fills about 20 000 table entries with
 * exp(i phi) per eye (band factors, the eye's kernel, carrier and
 * twiddles): one libm sincos each took 10 % of a sweep's time.  This loop
 * computes the same values in a form the compiler vectorises (no calls, no
 * branches), built for x86-64-v4, -v3 and the baseline and picked at run
 * time.
 *
 * Method.  phi = k pi/2 + r with k = nearest integer to phi 2/pi and
 * |r| <= pi/4 (a hair more from rounding), r by Cody-Waite reduction with
 * pi/2 in three parts: P1 (pi/2 to 32 bits) and P2 (the next 21 bits of the
 * double M_PI_2) have so few bits that k P1 and k P2 are exact for
 * |k| < 2^21, and P3 = cos(M_PI_2), which is pi/2 - M_PI_2 to double
 * precision.  sin r and cos r by their Taylor series to r^15 and r^16
 * (truncation below 5e-17 at pi/4), Horner's rule; the quadrant k mod 4
 * swaps and negates them.  Phases with |phi| >= CIS_REDUCE_MAX (beyond the
 * exact reduction) and non-finite ones go to libm's sin and cos.
 * Measured against libm (tests/view/test_view_cis.c): absolute error at
 * most 1.6e-16 at every |phi| up to 2.5e6 (the reduction is exact there).
 */
#include "view/view_internal.h"

#include <math.h>

#define CIS_REDUCE_MAX 3.0e6 /* |k| < 2^21: k P1 and k P2 exact */

/* x + pi/2 k - (k P1 + k P2 + k P3): the parts of pi/2 (see above). */
typedef struct cis_consts {
    double p1, p2, p3;
} cis_consts;

static cis_consts cis_parts(void)
{
    cis_consts c;
    c.p1 = ldexp(floor(ldexp(M_PI_2, 31)), -31); /* 32 significant bits */
    c.p2 = M_PI_2 - c.p1;                        /* exact: 21 bits       */
    c.p3 = cos(M_PI_2);                          /* pi/2 - M_PI_2         */
    return c;
}

/* sin r and cos r for |r| <= pi/4 + a little: Taylor to r^15 / r^16. */
static inline void sincos_reduced(double r, double *s, double *c)
{
    double z = r * r;
    double ps = 1.0 / 1307674368000.0;
    ps = ps * z - 1.0 / 6227020800.0;
    ps = ps * z + 1.0 / 39916800.0;
    ps = ps * z - 1.0 / 362880.0;
    ps = ps * z + 1.0 / 5040.0;
    ps = ps * z - 1.0 / 120.0;
    ps = ps * z + 1.0 / 6.0;
    *s = r - r * z * ps;
    double pc = 1.0 / 20922789888000.0;
    pc = pc * z - 1.0 / 87178291200.0;
    pc = pc * z + 1.0 / 479001600.0;
    pc = pc * z - 1.0 / 3628800.0;
    pc = pc * z + 1.0 / 40320.0;
    pc = pc * z - 1.0 / 720.0;
    pc = pc * z + 1.0 / 24.0;
    pc = pc * z - 0.5;
    *c = 1.0 + z * pc;
}

SPV_CLONES static void cis_reduced(const double *restrict phi, int n, cis_consts k3,
                                   double *restrict out)
{
    for (int i = 0; i < n; i++) {
        double x = phi[i], kf = nearbyint(x * M_2_PI);
        double r = ((x - kf * k3.p1) - kf * k3.p2) - kf * k3.p3;
        int q = (int)kf & 3; /* two's complement: k mod 4 also for k < 0 */
        double s, c;
        sincos_reduced(r, &s, &c);
        double sx = q & 1 ? c : s, cx = q & 1 ? s : c;
        out[2 * i] = (q == 1 || q == 2) ? -cx : cx;
        out[2 * i + 1] = q & 2 ? -sx : sx;
    }
}

void spv_cis(const double *phi, int n, double complex *out)
{
    double *o = (double *)out;
    int big = 0;
    for (int i = 0; i < n && !big; i++)
        big = !(fabs(phi[i]) < CIS_REDUCE_MAX);
    if (!big) {
        cis_reduced(phi, n, cis_parts(), o);
        return;
    }
    for (int i = 0; i < n; i++) { /* far phases (or NaN): libm */
        o[2 * i] = cos(phi[i]);
        o[2 * i + 1] = sin(phi[i]);
    }
}
