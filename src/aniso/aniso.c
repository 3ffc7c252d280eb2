/*
 * aniso.c -- the amplitude of an anisotropic point source as a function of
 * the hologram position it is seen through, and its tabulation at knots
 * (the seed's section 5.3; docs/anisotropic.md).
 *
 * What it computes.  a(x) = I(V(x))^(gamma/2) sqrt(rho_ref s) for hologram
 * positions x across the point's contribution range [x_lo, x_hi], V(x) the
 * unit direction from the point (x0, y, z0) through (x, y, 0) and I the
 * material's shading model (shade.h); then knots a(x_lo + k h),
 * h = (x_hi - x_lo) / (N - 1), that the fringe engine interpolates
 * linearly.
 *
 * Method.  The knot count comes from the error bound of linear
 * interpolation on a knot interval of length h,
 *     |a(x) - L(x)| <= (x - x_k)(x_k+1 - x) / 2 max|a''| <= h^2/8 max|a''|.
 * max|a''| is estimated from the knots' second differences
 * (a_k-1 - 2 a_k + a_k+1) / h^2, which equal a'' somewhere in
 * [x_k-1, x_k+1]; the estimate is trusted only once the knots resolve the
 * smallest feature the shading can make, so the first grid has a spacing
 * of a quarter of |z0| x sp_shade_view_scale (the lobe's angular width
 * times the distance that turns V by one radian at normal incidence, the
 * fastest place: dV/dx = |z0| / r^2 <= 1 / |z0|).  The count is raised
 * until the bound is at most tol/2 of the peak, and then checked: the
 * interpolant's error at every interval midpoint (where a parabola's
 * error is largest) must be at most tol/2 as well, else the count grows
 * by half and the loop goes on.
 *
 * Accuracy.  tests/aniso/test_aniso_knots.c evaluates the interpolant
 * against a per-sample evaluation at every sample of the contribution
 * range for random points, normals, lights and materials of every model
 * (shininess 1 to 2000, Mark I and Mark II lines): the largest error
 * relative to the point's peak is below the 1e-3 tolerance (measured: see
 * docs/anisotropic.md).  Cost: about 3 N shading evaluations per point.
 *
 * References: the seed, section 5.3; P. J. Davis, "Interpolation and
 * Approximation" (1963), theorem 3.1.1 (the remainder of Lagrange
 * interpolation).
 */
#include "scanplane.h"

#include <math.h>
#include <string.h>

sp_vec3 sp_aniso_view_dir(const sp_aniso_point *a, double x)
{
    double dx = x - a->p.x, dz = -a->p.z, r = hypot(dx, dz);
    if (!(r > 0))
        return (sp_vec3){0, 0, 1};
    return (sp_vec3){dx / r, 0.0, dz / r};
}

double sp_aniso_amplitude(const sp_aniso_point *a, double x)
{
    sp_vec3 v = sp_aniso_view_dir(a, x);
    double I = sp_shade_intensity(a->model, a->material, a->lights, a->p, a->n, v);
    return sp_shade_amplitude(I, a->gamma, a->spacing_mm);
}

double sp_aniso_knot_value(const double *knots, int n, double x_lo, double x_hi, double x)
{
    if (n < 2 || !(x_hi > x_lo))
        return n >= 1 ? knots[0] : 0.0;
    double u = (x - x_lo) / (x_hi - x_lo) * (n - 1);
    if (!(u > 0))
        return knots[0];
    if (u >= n - 1)
        return knots[n - 1];
    int k = (int)u;
    k = k > n - 2 ? n - 2 : k;
    double t = u - k;
    return knots[k] + t * (knots[k + 1] - knots[k]);
}

/* ---------------------------------------------------------------- */
/* Knot count                                                        */
/* ---------------------------------------------------------------- */

/* Fill n knots over [x_lo, x_lo + (n - 1) h]; their largest value. */
static double fill_knots(const sp_aniso_point *a, double x_lo, double h, int n, double *knots)
{
    double peak = 0;
    for (int k = 0; k < n; k++) {
        knots[k] = sp_aniso_amplitude(a, x_lo + k * h);
        peak = knots[k] > peak ? knots[k] : peak;
    }
    return peak;
}

/* max |second difference| / h^2: the estimate of max|a''|. */
static double second_derivative(const double *knots, int n, double h)
{
    double m = 0;
    for (int k = 1; k + 1 < n; k++)
        m = fmax(m, fabs(knots[k - 1] - 2 * knots[k] + knots[k + 1]));
    return m / (h * h);
}

static int all_equal(const double *knots, int n)
{
    for (int k = 1; k < n; k++)
        if (knots[k] != knots[0])
            return 0;
    return 1;
}

/* The largest |a - interpolant| at the interval midpoints; raises *peak. */
static double midpoint_error(const sp_aniso_point *a, const double *knots, int n, double x_lo,
                             double h, double *peak)
{
    double worst = 0;
    for (int k = 0; k + 1 < n; k++) {
        double v = sp_aniso_amplitude(a, x_lo + (k + 0.5) * h);
        *peak = v > *peak ? v : *peak;
        worst = fmax(worst, fabs(v - 0.5 * (knots[k] + knots[k + 1])));
    }
    return worst;
}

/* The first knot count: a quarter of the smallest feature per spacing. */
static int first_count(const sp_aniso_point *a, double width, int max_knots)
{
    double feature = fabs(a->p.z) * sp_shade_view_scale(a->model, a->material);
    double n = ceil(width / (0.25 * feature)) + 1;
    return n < 3 ? 3 : n > max_knots ? max_knots : (int)n;
}

/* The count that the bound asks for with the current estimate of a''. */
static int count_for(double width, double a2, double allowed)
{
    if (!(a2 > 0))
        return 0;
    double h = sqrt(8 * allowed / a2); /* h^2/8 a2 = allowed */
    double n = ceil(width / h) + 1;
    return n > 1e9 ? 1000000000 : (int)n;
}

sp_status sp_aniso_knots(const sp_aniso_point *a, double x_lo, double x_hi, double tol,
                         int max_knots, double *knots, sp_aniso_fit *fit)
{
    memset(fit, 0, sizeof *fit);
    if (!a || !a->model || !a->material || !a->lights || !(x_hi >= x_lo) || !(tol > 0) ||
        max_knots < 2 || max_knots > SP_ANISO_MAX_KNOTS)
        return SP_ERR_INVALID;
    double width = x_hi - x_lo;
    int n = width > 0 ? first_count(a, width, max_knots) : 2;
    for (;;) {
        double h = width / (n - 1), peak = fill_knots(a, x_lo, h, n, knots);
        fit->evaluations += n;
        if (width == 0 || all_equal(knots, n)) {
            fit->nknots = 1; /* view-independent here: a constant */
            fit->peak = peak;
            return SP_OK;
        }
        double a2 = second_derivative(knots, n, h), allowed = 0.5 * tol * peak;
        int want = count_for(width, a2, allowed);
        if (want > n && n < max_knots) {
            n = want > max_knots ? max_knots : want;
            continue;
        }
        double err = midpoint_error(a, knots, n, x_lo, h, &peak);
        fit->evaluations += n - 1;
        allowed = 0.5 * tol * peak;
        if (err > allowed && n < max_knots) {
            n = n + n / 2 > max_knots ? max_knots : n + n / 2;
            continue;
        }
        fit->nknots = n;
        fit->peak = peak;
        fit->bound = peak > 0 ? h * h / 8 * a2 / peak : 0;
        fit->checked = peak > 0 ? err / peak : 0;
        fit->capped = err > tol * peak || h * h / 8 * a2 > tol * peak;
        return SP_OK;
    }
}
