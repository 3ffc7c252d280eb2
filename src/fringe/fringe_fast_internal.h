/*
 * fringe_fast_internal.h -- what the fast backend's two kernels share:
 * the per-emitter constants, the block half-width rule, the instruction-set
 * choice, and the entry of the baseline kernel.
 *
 *   fringe_fast.c    the driver of the fast backend and its default kernel,
 *                    the phase recurrence ("recurrence");
 *   fringe_horner.c  the previous kernel, block polynomials evaluated by
 *                    Horner per sample ("horner"), kept as the named baseline
 *                    the benchmark and the tests compare against, and used
 *                    for points too close to the hologram for the recurrence.
 */
#ifndef SP_FRINGE_FAST_INTERNAL_H
#define SP_FRINGE_FAST_INTERNAL_H

#include "fringe/fringe_internal.h"

/* Run-time dispatch between instruction sets where GCC can build for them;
 * elsewhere (clang, other CPUs) the baseline C build runs alone. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define FR_X86_DISPATCH 1
#else
#define FR_X86_DISPATCH 0
#endif

/* Longest block of the baseline kernel: 2 * FR_H_MAX samples (offsets
 * |m| <= FR_H_MAX); of the recurrence: 2 * RC_H_MAX. */
enum { FR_H_MAX = 128, RC_H_MAX = 256 };

/* Per-emitter constants of both kernels' coefficient loops. */
typedef struct fr_emit {
    const sp_emitter *e;
    double x_lo, x_hi;  /* contribution range (mm)                    */
    double x0, z2;      /* position, z^2                               */
    double st;          /* sin(theta)                                  */
    double hk;          /* k / 2 (horner: half phase, rad)             */
    double half_phi;    /* phi / 2                                     */
    double il;          /* 1 / lambda = k / (2 pi) (recurrence: turns) */
    double phi_turns;   /* phi / (2 pi)                                */
    double pw[6];       /* pitch^n                                     */
    double alpha;       /* fall-off exponent                           */
    double w_r, w_sqrt, w_one; /* r^alpha at a block centre = w_r / r +
                           w_sqrt / sqrt(r) + w_one (one of them is 1),
                           so the coefficient loops have no branch      */
    double amp0, slope; /* amplitude = amp0 + slope (x - x_lo):
                           constant (a, 0), linear, custom (1, 0)      */
    int half;           /* H: the block half width (samples) that keeps
                           the degree-5 phase within PHASE_EPS, at most
                           FR_H_MAX (baseline kernel)                   */
    int half_rc;        /* the same, at most RC_H_MAX (recurrence)      */
} fr_emit;

void fr_emit_init(const fr_setup *s, const fr_runs *it, fr_emit *em);

/* The build to run: `forced` when this CPU runs it, else the widest. */
int fr_pick_isa(int forced);

/* The baseline kernel over one visible run [i0, i0 + n) of an emitter,
 * accumulating into w (fringe_horner.c). */
void fr_horner_run(const fr_setup *s, int isa, const fr_emit *em, int i0, int n,
                   fr_work *w);

#endif
