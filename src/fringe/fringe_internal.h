/*
 * fringe_internal.h -- the small interface between the fringe driver
 * (fringe.c) and its two backends (fringe_ref.c, fringe_fast.c).
 *
 * The driver validates emitters, resolves each emitter's sample runs
 * (contribution range intersected with its visible regions) and composes the
 * intensity; a backend only accumulates the complex object sum
 *     U(x_i) = sum_e a_e(x_i) g(r) exp(i (k r + phi - k x_i sin(theta)))
 * over those runs, into double (reference) or float (fast) accumulators.
 */
#ifndef SP_FRINGE_INTERNAL_H
#define SP_FRINGE_INTERNAL_H

#include "scanplane.h"

#include <time.h>

/* Display constants every backend needs, computed once per call. */
typedef struct fr_setup {
    int samples;
    double pitch;      /* mm                                         */
    double k;          /* 2 pi / lambda, rad/mm                      */
    double sin_theta;  /* reference wave direction                   */
    double alpha;      /* g(r) = r^alpha: -1, -1/2 or 0              */
    int full;          /* nonzero: the imaginary part is needed too  */
    int fast_isa;      /* fast backend build: -1 = widest the CPU runs,
                          else an FR_ISA_* (tests force each one)     */
    int fast_kernel;   /* FR_KERNEL_*: the fast backend's formulation   */
    const sp_display *d;
} fr_setup;

void fr_setup_init(fr_setup *s, const sp_display *d);

/* x of sample i, as sp_display_sample_x (kept inline for the hot paths). */
static inline double fr_sample_x(const fr_setup *s, int i)
{
    return (i - 0.5 * (s->samples - 1)) * s->pitch;
}

/*
 * The visible sample runs of one emitter: the samples x_i with
 * lo <= x_i <= hi for some [lo, hi] = (contribution range) ∩ (a visible
 * region).  Usage: fr_runs_begin(...); while (fr_runs_next(&it, &i0, &n)) ...
 * Runs come out in increasing x, disjoint; n >= 1.
 */
typedef struct fr_runs {
    const fr_setup *s;
    const sp_emitter *e;
    double x_lo, x_hi; /* contribution range (mm); empty when x_hi < x_lo */
    int next_region;   /* index into e->regions, or 0/1 for "whole line" */
    int last;          /* last sample index handed out, -1 at first  */
} fr_runs;

/* Returns 0 when the emitter contributes nothing at all.  fr_runs_begin is
 * for the point backends: it also returns 0 for facets, which
 * fringe_facet.c sums (through fr_runs_begin_any, any kind). */
int fr_runs_begin(fr_runs *it, const fr_setup *s, const sp_emitter *e);
int fr_runs_begin_any(fr_runs *it, const fr_setup *s, const sp_emitter *e);
int fr_runs_next(fr_runs *it, int *i0, int *n);

/* Linear amplitude at x (SP_AMP_LINEAR): e->amplitude at x_lo, a_end at x_hi. */
double fr_linear_amplitude(const sp_emitter *e, double x_lo, double x_hi,
                           double x);

/* The fast backend's line buffers (fre, fim, amp) start on a 64-byte line
 * (FR_ALIGN floats) and carry FR_PAD floats past the last sample: the
 * recurrence kernel's masked lanes touch them. */
enum { FR_ALIGN = 16, FR_PAD = 32 };

/*
 * Per-thread scratch for one line.  Only what the backend, intensity mode
 * and amplitude kinds need is allocated (untouched pages cost page faults):
 * reference: dre (unless the caller lends its own double line), dim when
 * full; fast: fre, fim when full; amp when some emitter has a custom
 * amplitude.  The others stay NULL.  fr_work_init allocates, fr_work_free
 * frees what it allocated (and accepts a zeroed struct).
 */
typedef struct fr_work {
    int samples;
    double *dre, *dim; /* reference accumulators (double)  */
    float *fre, *fim;  /* fast accumulators (float)        */
    float *amp;        /* custom amplitude run buffer      */
    int own_dre;       /* dre was allocated here           */
} fr_work;

/* lend_dre: a caller's double line used as dre (reference only), or NULL. */
sp_status fr_work_init(fr_work *w, int samples, sp_backend backend, int full,
                       int custom, double *lend_dre);
void fr_work_free(fr_work *w);

/*
 * Backends: add every emitter of `line` into the accumulators of w
 * (re always; im when s->full), which the caller has zeroed.  Emitters are
 * already validated.  Thread-safe on separate work structs.
 */
void fr_accumulate_reference(const fr_setup *s, const sp_line *line,
                             fr_work *w);
void fr_accumulate_fast(const fr_setup *s, const sp_line *line, fr_work *w);

/* The facet path (fringe_facet.c): adds every SP_EMIT_FACET emitter of the
 * line, after the point backend, into the same accumulators. */
void fr_accumulate_facets_reference(const fr_setup *s, const sp_line *line,
                                    fr_work *w);
void fr_accumulate_facets_fast(const fr_setup *s, const sp_line *line,
                               fr_work *w);

/* Zero w's accumulators and add every emitter of `line` (points and facets)
 * with the chosen backend (fringe.c). */
void fr_accumulate_line(const fr_setup *s, const sp_line *line, sp_backend backend,
                        fr_work *w);

/* The fast backend's builds (fringe_fast.c). */
enum { FR_ISA_BASE = 0, FR_ISA_V3 = 1, FR_ISA_V4 = 2 };
int fr_fast_isa_available(int isa);    /* 1 when this CPU runs it       */
const char *fr_fast_isa_name(int isa); /* static string                 */

/* The fast backend's formulations: the phase recurrence (default,
 * fringe_fast.c) and the previous block-polynomial kernel kept as the named
 * baseline (fringe_horner.c). */
enum { FR_KERNEL_RECURRENCE = 0, FR_KERNEL_HORNER = 1 };
const char *fr_fast_kernel_name(int kernel); /* static string           */

/* One core's peak with build `isa`, measured now (fringe_peak.c): FMA
 * lane-operations per second (2 flops each) and mixed vector lane-
 * operations per second (FMAs, float and integer additions); lanes: the
 * kernel's lane count W.  quick: ~10x shorter timing loops. */
typedef struct fr_peak {
    double fma_lanes, mixed_lanes;
    int lanes;
} fr_peak;
void fr_fast_peak(int isa, int quick, fr_peak *out);

/* The CPU-time clocks of the OpenMP pool's threads 0..nt-1 (0: the caller),
 * for the benchmark's per-thread timing; -1 when one cannot be had. */
int fr_pool_clocks(int nt, clockid_t *ids);

/* sp_fringe_line with the fast backend forced to build `isa` (for tests and
 * the benchmark); SP_ERR_UNSUPPORTED when this CPU does not run it. */
sp_status fr_fringe_line_isa(sp_context *ctx, const sp_display *d,
                             const sp_line *line, int isa, double *out);
/* The same with the formulation forced too (kernel: FR_KERNEL_*). */
sp_status fr_fringe_line_kernel(sp_context *ctx, const sp_display *d,
                                const sp_line *line, int isa, int kernel,
                                double *out);
/* sp_fringe_frame with the fast backend's formulation forced (the
 * benchmark's "before"); ctx->backend must be SP_BACKEND_FAST. */
sp_status fr_fringe_frame_kernel(sp_context *ctx, const sp_display *d,
                                 const sp_pointset *ps, int kernel, float *frame);

#endif
