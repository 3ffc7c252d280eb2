/*
 * fringe_knots.h -- the knotted amplitude's interpolant (fringe_knots.c has
 * the definition, its error bound and references), inline so that the fast
 * kernels build its fill loop for each instruction set.
 */
#ifndef SP_FRINGE_KNOTS_H
#define SP_FRINGE_KNOTS_H

#include "fringe/fringe_internal.h"

#include <math.h>

/* The piece holding knot coordinate t: floor(t) clamped to [0, n-2]. */
static inline int fr_knots_piece_of(double t, int n)
{
    if (!(t >= 1.0)) /* also NaN */
        return 0;
    if (t >= n - 2)
        return n - 2;
    return (int)t;
}

/* Slope (times the knot spacing) at knot k. */
static inline double fr_knots_slope(const double *a, int n, int k)
{
    if (n == 2)
        return a[1] - a[0];
    if (k == 0)
        return 0.5 * (-3.0 * a[0] + 4.0 * a[1] - a[2]);
    if (k == n - 1)
        return 0.5 * (3.0 * a[n - 1] - 4.0 * a[n - 2] + a[n - 3]);
    return 0.5 * (a[k + 1] - a[k - 1]);
}

/* Piece i as a cubic in u = t - i: S = c0 + c1 u + c2 u^2 + c3 u^3. */
static inline void fr_knots_piece(const double *a, int n, int i, double c[4])
{
    double m0 = fr_knots_slope(a, n, i), m1 = fr_knots_slope(a, n, i + 1);
    double d = a[i + 1] - a[i];
    c[0] = a[i];
    c[1] = m0;
    c[2] = 3.0 * d - 2.0 * m0 - m1;
    c[3] = -2.0 * d + m0 + m1;
}

/*
 * out[k] = S at x_first + k dx for k < n, for knots a[0..nk-1] spread over
 * [x_lo, x_hi]: piece by piece, Horner in u in float (u from the piece's
 * first sample by multiples of the step, so no error accumulates).
 */
static inline __attribute__((always_inline)) void
fr_knots_fill_body(const double *a, int nk, double x_lo, double x_hi, double x_first,
                   double dx, int n, float *restrict out)
{
    double span = (x_hi - x_lo) / (nk - 1);
    double t0 = span > 0 ? (x_first - x_lo) / span : 0.0, dt = span > 0 ? dx / span : 0.0;
    for (int k = 0; k < n;) {
        int i = fr_knots_piece_of(t0 + k * dt, nk);
        /* The samples of piece i: t < i + 1, all the rest for the last. */
        int end = n;
        if (i < nk - 2 && dt > 0) {
            double e = ceil((i + 1 - t0) / dt);
            end = e < k + 1 ? k + 1 : e < n ? (int)e : n;
        }
        double c[4];
        fr_knots_piece(a, nk, i, c);
        const float c0 = (float)c[0], c1 = (float)c[1], c2 = (float)c[2], c3 = (float)c[3];
        const float u0 = (float)(t0 + k * dt - i), du = (float)dt;
        float *restrict o = out + k;
        for (int j = 0; j < end - k; j++) {
            float u = u0 + (float)j * du;
            o[j] = c0 + u * (c1 + u * (c2 + u * c3));
        }
        k = end;
    }
}

/* The interpolant at x (double), as the reference backend uses it. */
double fr_knots_eval(const sp_emitter *e, double x_lo, double x_hi, double x);
/* The fast backend's per-sample fill (generic build), as sp_amp_fill_fn. */
void fr_knots_fill(const sp_emitter *e, const void *params, double x_lo, double x_hi,
                   double x_first, double dx, int n, float *out);

#endif
