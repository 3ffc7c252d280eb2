/*
 * fringe_knots.c -- the knotted amplitude (SP_AMP_KNOTS): a point's
 * amplitude tabulated at N >= 2 evenly spaced knots across its contribution
 * range [x_lo, x_hi] (knot 0 at x_lo, knot N-1 at x_hi, spacing
 * D = (x_hi - x_lo) / (N - 1)), interpolated between them.
 *
 * The interpolant is the uniform cubic Hermite spline whose slopes are
 * finite differences of the knots (Catmull-Rom), with second-order one-sided
 * differences at the two ends.  In knot units t = (x - x_lo) / D, piece i
 * (t in [i, i+1], i = 0 .. N-2) with u = t - i is
 *     S(u) = a_i h00(u) + M_i h10(u) + a_{i+1} h01(u) + M_{i+1} h11(u),
 *     h00 = 2u^3 - 3u^2 + 1, h10 = u^3 - 2u^2 + u, h01 = 3u^2 - 2u^3,
 *     h11 = u^3 - u^2,
 * with the slopes (times D)
 *     M_0 = (-3 a_0 + 4 a_1 - a_2) / 2,  M_k = (a_{k+1} - a_{k-1}) / 2,
 *     M_{N-1} = (3 a_{N-1} - 4 a_{N-2} + a_{N-3}) / 2,
 * and for N = 2 the straight line (M_0 = M_1 = a_1 - a_0).  It passes
 * through every knot, has a continuous first derivative (no kinks: a
 * kink in the amplitude is a broadband feature in the fringe), is local (a
 * piece depends on at most four knots) and reproduces quadratics exactly.
 *
 * Error bound, for knots sampled from a smooth amplitude f (a_k = f(x_k)):
 *     |f(x) - S(x)| <= D^3 / 12 max|f'''| + D^4 / 384 max|f''''|
 * everywhere, and D^3 / 24 max|f'''| + D^4 / 384 max|f''''| on the interior
 * pieces (not touching an end knot).  Proof: S = H + D (e_i h10 + e_{i+1}
 * h11), where H is the Hermite cubic with the exact slopes, whose error is
 * t^2 (1-t)^2 D^4 / 4! f''''(xi) <= D^4 / 384 max|f''''| (Burden & Faires,
 * Thm 3.9), and e_k = M_k / D - f'(x_k) is the slope error: the central
 * difference errs by D^2 / 6 f'''(xi), the one-sided one by D^2 / 3
 * f'''(xi) (both Peano kernels keep one sign); with |h10| + |h11| = u (1-u)
 * <= 1/4, the slope term is <= D / 4 max|e| <= D^3 / 12 max|f'''|.  The
 * maxima run over the knots' span of the piece (two pieces either side).
 * tests/fringe/test_fringe_knots.c checks the bound and that it is not
 * loose by more than an order of magnitude on a smooth profile.
 *
 * Evaluation: the reference backend evaluates S in double per sample
 * (fr_knots_eval); the fast backend fills a float amplitude per sample,
 * piece by piece, Horner in u (fr_knots_fill here for the baseline kernel;
 * the recurrence kernel builds the same loop per instruction set), and
 * multiplies it in, like a custom amplitude.
 *
 * References: Catmull and Rom, "A class of local interpolating splines"
 * (1974); Burden and Faires, "Numerical Analysis", sec. 3.4 (Hermite
 * error) and 4.1 (difference formulas and their errors).
 */
#include "fringe/fringe_knots.h"

#include <math.h>

double sp_amp_knots_eval(const double *knots, int nknots, double w)
{
    if (!knots || nknots < 2)
        return NAN;
    double t = w * (nknots - 1);
    int i = fr_knots_piece_of(t, nknots);
    double c[4];
    fr_knots_piece(knots, nknots, i, c);
    double u = t - i;
    return c[0] + u * (c[1] + u * (c[2] + u * c[3]));
}

double sp_amp_knots_error_bound(int nknots, double range_mm, double max_d3,
                                double max_d4)
{
    if (nknots < 2 || !(range_mm >= 0))
        return NAN;
    double d = range_mm / (nknots - 1);
    return d * d * d / 12.0 * fabs(max_d3) + d * d * d * d / 384.0 * fabs(max_d4);
}

double fr_knots_eval(const sp_emitter *e, double x_lo, double x_hi, double x)
{
    double w = x_hi > x_lo ? (x - x_lo) / (x_hi - x_lo) : 0.0;
    return sp_amp_knots_eval(e->amp.knots, e->amp.nknots, w);
}

void fr_knots_fill(const sp_emitter *e, const void *params, double x_lo, double x_hi,
                   double x_first, double dx, int n, float *out)
{
    fr_knots_fill_body(e->amp.knots, e->amp.nknots, x_lo, x_hi, x_first, dx, n, out);
}
