/*
 * fringe/fringe.h -- the fringe stage: emitters of each scanplane -> one line
 * of hologram samples (bipolar interference term or full intensity).
 *
 * The two main entry points, sp_fringe_line() and sp_fringe_frame(), are
 * declared in scanplane.h; this header adds the stage's helpers.
 * Owner: fringe.
 */
#ifndef SP_FRINGE_FRINGE_H
#define SP_FRINGE_FRINGE_H

#include "scanplane.h"

/*
 * The number of point-sample updates (emitter, sample) pairs that computing
 * `line` on display d performs: the sum over emitters of the samples in
 * their contribution range intersected with their visible regions.  Emitters
 * that would be rejected (z >= 0, non-finite) count 0.  The benchmark's unit.
 */
size_t sp_fringe_line_updates(const sp_display *d, const sp_line *line);

/*
 * Check the emitters of one line as sp_fringe_line does: z < 0, finite
 * fields, k (|x| + |z|) <= 1e9 rad (within ~100 m at 633 nm), visible
 * regions finite, sorted and disjoint (touching allowed), an amplitude
 * function where SP_AMP_CUSTOM.  `row` is the scanplane index used in the
 * message (-1: none).  SP_ERR_RANGE for unusable values, SP_ERR_INVALID for a
 * malformed emitter.
 */
sp_status sp_fringe_check_line(sp_context *ctx, const sp_display *d,
                               const sp_line *line, int row);

/* The instruction set the fast backend's sample loop runs with on this CPU
 * (chosen at run time), e.g. "x86-64-v4 (AVX-512)".  A static string. */
const char *sp_fringe_fast_isa(void);

#endif
