/*
 * nyquist.h -- the display's Nyquist band of direction sines, computed once,
 * for callers that need the contribution ranges of many points (the fast
 * occlusion path: one band per call instead of one sine per point).
 *
 * sp_nyquist_interval and sp_emitter_range (scanplane.h) are these functions
 * with the band computed on the spot: the same operations in the same order,
 * so both give the same bits.
 */
#ifndef SP_CORE_NYQUIST_H
#define SP_CORE_NYQUIST_H

#include "scanplane.h"

#include <math.h>

/* Direction sines s = (x - x0)/r in [s_lo, s_hi] obey the display's Nyquist
 * policy (scanplane.h, sp_nyquist_interval); ok = 0 when the band is empty. */
typedef struct sp_nyquist_band {
    double s_lo, s_hi;
    double q_lo, q_hi; /* sqrt(1 - s^2) at each end (the same for every point) */
    int ok;
} sp_nyquist_band;

sp_nyquist_band sp_nyquist_band_of(const sp_display *d);

/* x on the line at which the direction from (x0, z0) has sine s; q =
 * sqrt(1 - s^2), the same for every point, so computed once per band. */
static inline double sp_x_at_sine(double x0, double z0, double s, double q)
{
    if (s <= -1.0)
        return -HUGE_VAL;
    if (s >= 1.0)
        return HUGE_VAL;
    return x0 + fabs(z0) * s / q;
}

/* sp_nyquist_interval with the band given (inline: called per point). */
static inline int sp_nyquist_interval_in(const sp_nyquist_band *b, double x0, double z0,
                                         double *x_lo, double *x_hi)
{
    if (!b->ok)
        return 0;
    *x_lo = sp_x_at_sine(x0, z0, b->s_lo, b->q_lo);
    *x_hi = sp_x_at_sine(x0, z0, b->s_hi, b->q_hi);
    return 1;
}

/* sp_emitter_range with the band given (h0, h1: sp_display_extent).  A
 * facet contributes only where the local fringe frequency of every part of
 * it is inside the band: a point (x0, z0) of it has the interval
 * [x0 + |z0| T_lo, x0 + |z0| T_hi] with T = s / sqrt(1 - s^2) at the band's
 * ends; along the facet x0 and |z0| are linear in the parameter t (z < 0
 * all along), so both ends of the interval are linear in t and the
 * intersection over t in [0, 1] is the intersection of the two ends'
 * intervals (docs/facet.md). */
static inline int sp_emitter_range_in(const sp_nyquist_band *band, double h0, double h1,
                                      const sp_emitter *e, double *x_lo, double *x_hi)
{
    double a, b;
    if (!(e->z < 0) || !sp_nyquist_interval_in(band, e->x, e->z, &a, &b))
        return 0;
    if (e->kind == SP_EMIT_FACET) {
        double a2, b2;
        if (!(e->z2 < 0) || !sp_nyquist_interval_in(band, e->x2, e->z2, &a2, &b2))
            return 0;
        a = a2 > a ? a2 : a;
        b = b2 < b ? b2 : b;
    }
    *x_lo = a > h0 ? a : h0;
    *x_hi = b < h1 ? b : h1;
    return *x_hi > *x_lo;
}

#endif
