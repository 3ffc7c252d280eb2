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

/* Direction sines s = (x - x0)/r in [s_lo, s_hi] obey the display's Nyquist
 * policy (scanplane.h, sp_nyquist_interval); ok = 0 when the band is empty. */
typedef struct sp_nyquist_band {
    double s_lo, s_hi;
    double q_lo, q_hi; /* sqrt(1 - s^2) at each end (the same for every point) */
    int ok;
} sp_nyquist_band;

sp_nyquist_band sp_nyquist_band_of(const sp_display *d);

/* sp_nyquist_interval with the band given. */
int sp_nyquist_interval_in(const sp_nyquist_band *b, double x0, double z0, double *x_lo,
                           double *x_hi);

/* sp_emitter_range with the band given (h0, h1: sp_display_extent). */
int sp_emitter_range_in(const sp_nyquist_band *b, double h0, double h1, const sp_emitter *e,
                        double *x_lo, double *x_hi);

#endif
