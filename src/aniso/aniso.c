/*
 * aniso.c -- the amplitude of an anisotropic point source as a function of
 * the hologram position it is seen through, and its tabulation at knots
 * (the seed's section 5.3; docs/anisotropic.md).
 *
 * What it computes.  a(x) = I(V(x))^(gamma/2) sqrt(rho_ref s) for hologram
 * positions x across the point's contribution range [x_lo, x_hi], V(x) the
 * unit direction from the point (x0, y, z0) through (x, y, 0) and I the
 * material's shading model (shade.h); then knots a(x_lo + k D),
 * D = (x_hi - x_lo) / (N - 1), that the fringe engine interpolates with
 * its C1 cubic spline (docs/fringe.md, "Knotted amplitudes").
 *
 * Method.  The knot count comes from that interpolant's error bound,
 *     |a(x) - S(x)| <= D^3 / 12 max|a'''| + D^4 / 384 max|a''''|.
 * The derivatives are estimated from the knots' third and fourth
 * differences (each divided by D^3 or D^4 equals the derivative somewhere
 * in its span); the estimate is trusted only once the knots resolve the
 * smallest feature the shading can make, so the first grid has a spacing
 * of a quarter of |z0| x sp_shade_view_scale (the lobe's angular width
 * times the distance that turns V by one radian at normal incidence, the
 * fastest place: dV/dx = |z0| / r^2 <= 1 / |z0|).  The count is raised
 * until each term of the bound is at most tol/4 of the peak, and then
 * checked: the interpolant's error at every interval midpoint, evaluated,
 * must be at most tol/2 as well, else the count grows by half and the loop
 * goes on.
 *
 * Accuracy.  tests/aniso/test_aniso_knots.c evaluates the interpolant
 * against a per-sample evaluation at every sample of the contribution
 * range for random points, normals, lights and materials of every model
 * (shininess 1 to 2000, Mark I and Mark II lines): the largest error
 * relative to the point's peak is 5.4e-4, below the 1e-3 tolerance
 * (docs/anisotropic.md).  Cost: about 2 N shading evaluations per point.
 *
 * References: the seed, section 5.3; Burden and Faires, "Numerical
 * Analysis", sec. 3.4 (the Hermite remainder) and 4.1 (difference
 * formulas); the engine's bound is proved in src/fringe/fringe_knots.c.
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

/* The engine's interpolant (docs/fringe.md, "Knotted amplitudes"), at the
 * fraction of the range where x lies. */
double sp_aniso_knot_value(const double *knots, int n, double x_lo, double x_hi, double x)
{
    if (n < 2 || !(x_hi > x_lo))
        return n >= 1 ? knots[0] : 0.0;
    return sp_amp_knots_eval(knots, n, (x - x_lo) / (x_hi - x_lo));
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

/* max |third difference| / h^3 and max |fourth difference| / h^4: the
 * estimates of max|a'''| and max|a''''| (each difference equals the
 * derivative somewhere in its span). */
static void derivatives(const double *f, int n, double h, double *d3, double *d4)
{
    double m3 = 0, m4 = 0;
    for (int k = 0; k + 3 < n; k++)
        m3 = fmax(m3, fabs(f[k + 3] - 3 * f[k + 2] + 3 * f[k + 1] - f[k]));
    for (int k = 0; k + 4 < n; k++)
        m4 = fmax(m4, fabs(f[k + 4] - 4 * f[k + 3] + 6 * f[k + 2] - 4 * f[k + 1] + f[k]));
    *d3 = m3 / (h * h * h);
    *d4 = m4 / (h * h * h * h);
}

/* The interpolant's error bound (docs/fringe.md) at knot spacing h. */
static double error_bound(double h, double d3, double d4)
{
    return h * h * h / 12.0 * d3 + h * h * h * h / 384.0 * d4;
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
                             double x_hi, double h, double *peak)
{
    double worst = 0;
    for (int k = 0; k + 1 < n; k++) {
        double x = x_lo + (k + 0.5) * h, v = sp_aniso_amplitude(a, x);
        *peak = v > *peak ? v : *peak;
        worst = fmax(worst, fabs(v - sp_aniso_knot_value(knots, n, x_lo, x_hi, x)));
    }
    return worst;
}

/* The first knot count: a quarter of the smallest feature per spacing, at
 * least 5 (the fourth difference needs them). */
static int first_count(const sp_aniso_point *a, double width, int max_knots)
{
    double feature = fabs(a->p.z) * sp_shade_view_scale(a->model, a->material);
    double n = ceil(width / (0.25 * feature)) + 1;
    n = n < 5 ? 5 : n;
    return n > max_knots ? max_knots : (int)n;
}

/* The count whose spacing keeps each term of the bound within half of
 * `allowed`, with the current estimates of a''' and a''''. */
static int count_for(double width, double d3, double d4, double allowed)
{
    double h = HUGE_VAL;
    if (d3 > 0)
        h = fmin(h, cbrt(6.0 * allowed / d3));         /* h^3/12 d3 = allowed/2  */
    if (d4 > 0)
        h = fmin(h, pow(192.0 * allowed / d4, 0.25)); /* h^4/384 d4 = allowed/2 */
    if (!(h < HUGE_VAL))
        return 0;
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
        double d3, d4, allowed = 0.5 * tol * peak;
        derivatives(knots, n, h, &d3, &d4);
        int want = count_for(width, d3, d4, allowed);
        if (want > n && n < max_knots) {
            n = want > max_knots ? max_knots : want;
            continue;
        }
        double err = midpoint_error(a, knots, n, x_lo, x_hi, h, &peak);
        fit->evaluations += n - 1;
        allowed = 0.5 * tol * peak;
        if (err > allowed && n < max_knots) {
            n = n + n / 2 > max_knots ? max_knots : n + n / 2;
            continue;
        }
        double bound = error_bound(h, d3, d4);
        fit->nknots = n;
        fit->peak = peak;
        fit->bound = peak > 0 ? bound / peak : 0;
        fit->checked = peak > 0 ? err / peak : 0;
        fit->capped = err > tol * peak || bound > tol * peak;
        return SP_OK;
    }
}
