/*
 * view_test_util.h -- helpers of the view tests: fringes by a direct
 * double-precision sum written here (independent of the fringe stage), and
 * measurements of spots in an eye image.
 *
 * Fringe (scanplane.h conventions): over each point's contribution range
 * (Nyquist interval clipped to the hologram) intersected with its visible
 * interval [vis_lo, vis_hi],
 *     t(x) = 2 A_R a(x) g(r) cos(k r + phi - k x sin(theta)),
 * a(x) linear from a at the range start to a_end at its end.  Bipolar only.
 */
#ifndef SP_VIEW_TEST_UTIL_H
#define SP_VIEW_TEST_UTIL_H

#include "harness.h"
#include "scanplane.h"

typedef struct vt_point {
    double x, z, a, a_end; /* a_end < 0: constant amplitude a      */
    double vis_lo, vis_hi; /* visible interval; lo >= hi: all line  */
    int unclipped;         /* 1: no Nyquist limit (aliases)         */
} vt_point;

static inline vt_point vt_pt(double x, double z, double a)
{
    vt_point p = {x, z, a, -1.0, 0.0, 0.0, 0};
    return p;
}

static inline double vt_falloff(const sp_display *d, double r)
{
    return d->falloff == SP_FALLOFF_INVERSE_R        ? 1.0 / r
           : d->falloff == SP_FALLOFF_INVERSE_SQRT_R ? 1.0 / sqrt(r)
                                                     : 1.0;
}

/* Add the direct-sum fringe of n points to line[0..samples-1]. */
static inline void vt_fringe_line(const sp_display *d, const vt_point *p, int n, float *line)
{
    double k = sp_display_k(d), st = sin(d->reference_angle_deg * M_PI / 180.0);
    double hlo, hhi;
    sp_display_extent(d, &hlo, &hhi);
    for (int e = 0; e < n; e++) {
        double lo, hi;
        sp_nyquist_interval(d, p[e].x, p[e].z, &lo, &hi);
        if (p[e].unclipped) {
            lo = hlo;
            hi = hhi;
        }
        lo = lo < hlo ? hlo : lo;
        hi = hi > hhi ? hhi : hi;
        double vlo = lo, vhi = hi;
        if (p[e].vis_lo < p[e].vis_hi) {
            vlo = vlo < p[e].vis_lo ? p[e].vis_lo : vlo;
            vhi = vhi > p[e].vis_hi ? p[e].vis_hi : vhi;
        }
        for (int i = 0; i < d->samples; i++) {
            double x = sp_display_sample_x(d, i);
            if (x < vlo || x > vhi)
                continue;
            double a = p[e].a;
            if (p[e].a_end >= 0 && hi > lo)
                a += (p[e].a_end - p[e].a) * (x - lo) / (hi - lo);
            double r = hypot(x - p[e].x, p[e].z);
            double t = 2.0 * d->reference_amplitude * a * vt_falloff(d, r) *
                       cos(k * r - k * x * st);
            line[i] += (float)t;
        }
    }
}

/* The full fringe |O + R|^2 of the points (constant amplitudes). */
static inline void vt_full_line(const sp_display *d, const vt_point *p, int n, float *line)
{
    double k = sp_display_k(d), st = sin(d->reference_angle_deg * M_PI / 180.0);
    double ar = d->reference_amplitude;
    for (int i = 0; i < d->samples; i++) {
        double x = sp_display_sample_x(d, i), ore = 0, oim = 0;
        for (int e = 0; e < n; e++) {
            double lo, hi;
            sp_nyquist_interval(d, p[e].x, p[e].z, &lo, &hi);
            if (x < lo || x > hi)
                continue;
            double r = hypot(x - p[e].x, p[e].z), g = p[e].a * vt_falloff(d, r);
            ore += g * cos(k * r);
            oim += g * sin(k * r);
        }
        double rre = ar * cos(k * x * st), rim = ar * sin(k * x * st);
        line[i] = (float)((ore + rre) * (ore + rre) + (oim + rim) * (oim + rim));
    }
}

/* A frame of d->scanplanes lines, line j holding pts[j] (npts[j] points). */
static inline float *vt_frame(const sp_display *d, const vt_point *const *pts, const int *npts)
{
    size_t n = (size_t)d->scanplanes * d->samples;
    float *f = calloc(n, sizeof *f);
    for (int j = 0; f && j < d->scanplanes; j++)
        if (pts[j])
            vt_fringe_line(d, pts[j], npts[j], f + (size_t)j * d->samples);
    return f;
}

static inline double vt_col_x(const sp_view_image *im, double c)
{
    return im->x_min_mm + (c + 0.5) * (im->x_max_mm - im->x_min_mm) / im->cols;
}

/* Column of the largest value of row j whose x lies in [xa, xb]. */
static inline int vt_argmax(const sp_view_image *im, int j, double xa, double xb)
{
    int best = -1;
    for (int c = 0; c < im->cols; c++) {
        double x = vt_col_x(im, c);
        if (x < xa || x > xb)
            continue;
        if (best < 0 || im->data[(size_t)j * im->cols + c] > im->data[(size_t)j * im->cols + best])
            best = c;
    }
    return best;
}

/* Peak x of row j in [xa, xb], refined by a parabola through 3 samples. */
static inline double vt_peak_x(const sp_view_image *im, int j, double xa, double xb)
{
    int c = vt_argmax(im, j, xa, xb);
    if (c <= 0 || c >= im->cols - 1)
        return c < 0 ? NAN : vt_col_x(im, c);
    const float *r = im->data + (size_t)j * im->cols;
    double ym = r[c - 1], y0 = r[c], yp = r[c + 1], den = ym - 2 * y0 + yp;
    double off = den != 0 ? 0.5 * (ym - yp) / den : 0.0;
    return vt_col_x(im, c + off);
}

/* Energy, centroid and standard deviation of row j over [xa, xb]. */
static inline void vt_moments(const sp_view_image *im, int j, double xa, double xb, double *e,
                              double *mean, double *sd)
{
    double s0 = 0, s1 = 0, s2 = 0;
    for (int c = 0; c < im->cols; c++) {
        double x = vt_col_x(im, c);
        if (x < xa || x > xb)
            continue;
        double v = im->data[(size_t)j * im->cols + c];
        s0 += v;
        s1 += v * x;
        s2 += v * x * x;
    }
    double dx = (im->x_max_mm - im->x_min_mm) / im->cols;
    *e = s0 * dx;
    *mean = s0 > 0 ? s1 / s0 : NAN;
    *sd = s0 > 0 ? sqrt(fmax(0.0, s2 / s0 - (s1 / s0) * (s1 / s0))) : NAN;
}

static inline double vt_row_max(const sp_view_image *im, int j)
{
    double m = 0;
    for (int c = 0; c < im->cols; c++)
        m = fmax(m, im->data[(size_t)j * im->cols + c]);
    return m;
}

/* Where a point (xp, zp) appears on the focus plane zf seen from the pupil
 * centre (xe, ze): the ray through the point, continued to zf. */
static inline double vt_project(double xp, double zp, double xe, double ze, double zf)
{
    return xe + (xp - xe) * (ze - zf) / (ze - zp);
}

#endif
