/*
 * view_internal.h -- geometry and plan shared by the files of src/view
 * (not public).  See view.c for the method and its sampling.
 */
#ifndef SP_VIEW_INTERNAL_H
#define SP_VIEW_INTERNAL_H

#include "scanplane.h"

/* complex.h before fftw3.h makes fftw_complex the C99 double complex. */
#include <complex.h>
#include <fftw3.h>

/* Loops built for x86-64-v4, -v3 and the baseline, picked at run time (GCC
 * target_clones; other compilers and the sanitiser build: the baseline).
 * The v3/v4 clones may use fused multiply-adds (GCC's vectoriser forms
 * them from complex-multiply patterns even under C11's -ffp-contract=off),
 * so a view's last bits depend on the machine, well within the float
 * rounding the tests allow; on one machine they are the same every run. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SP_SANITIZE_BUILD)
#define SPV_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SPV_CLONES
#endif

#define SPV_MAX_COLUMNS 65536 /* explicit --columns limit                */
#define SPV_AUTO_COLUMNS 8192 /* cap of the automatic column count       */
#define SPV_MAX_KERNEL 1.5e8  /* columns x pupil samples (16 bytes each)   */
#define SPV_GUARD_CYCLES 16.0 /* virtual-only guard band: cycles per line */
#define SPV_MAX_PAD 33554432.0 /* padded line length beyond 2 N (2^25)    */

/* Everything a view needs that does not depend on the line. */
typedef struct spv_geom {
    int N, rows;          /* samples per line, lines                         */
    double pitch, lambda, k, sin_theta, a_ref, x_first; /* mm, rad/mm       */
    double xe, ze, zf, pupil, lprime; /* eye, focus; lprime = ze - zf (mm)  */
    int virtual_only;     /* resolved: 0 or 1                                */
    int twin_visible;     /* see sp_view_image                               */
    double xf_lo, xf_hi;  /* focus-plane span of the columns (mm)            */
    int cols;
    double s_lo, s_hi;    /* band of direction sines propagated              */
    int M;                /* padded FFT length (>= 2 N, even)                 */
    double df;            /* spectral bin (cycles/mm)                        */
    long m_lo, m_c;       /* first and centre band bin (t frequency m df)    */
    int nb;               /* band bins                                       */
    double f_c;           /* carrier of the centre bin (U frequency)         */
    int Q;                /* pupil FFT length, Q = qk ql                     */
    int qk, ql;           /* the fast path's pruned pupil transform: qk DFTs of
                             length ql (a power of two) on the decimated band */
    double dp, p0;        /* pupil step and first pupil sample (mm)          */
    int P;                /* pupil samples                                   */
    int conv_m;           /* column spacing = conv_m pupil steps exactly (the
                             fast path's convolution); 0: not a whole number */
} spv_geom;

sp_status spv_geom_init(sp_context *ctx, const sp_display *d, const sp_view_opts *o,
                        spv_geom *g);
double spv_column_x(const spv_geom *g, int c);

/* Smallest n >= v (n >= 1), and smallest even n >= v, with no prime factor
 * above 5 (fast FFT lengths). */
long spv_smooth(double v);
int spv_smooth_even(double v);

typedef struct spv_plan spv_plan;
/* nwork per-thread work buffers; with_kernel: the cols x P eye kernel. */
sp_status spv_plan_create(sp_context *ctx, const spv_geom *g, int nwork, int with_kernel,
                          spv_plan **out);
void spv_plan_destroy(spv_plan *p);
const spv_geom *spv_plan_geom(const spv_plan *p);

/* FFTW plans kept for the process (view_plans.c): an fftw_plan for the
 * double kinds, an fftwf_plan for the float (SPV_PLANF_) ones; *owned:
 * the caller must spv_fft_release it (only when the cache is full). */
typedef enum spv_plan_kind {
    SPV_PLAN_R2C,               /* double: real n -> n/2 + 1, out of place  */
    SPV_PLAN_FORWARD,           /* double: length n, out of place           */
    SPV_PLANF_ROWS_BACKWARD,    /* float: howmany backward DFTs of length n,
                                   rows of n in and out, out of place       */
    SPV_PLANF_ROWS_FORWARD,     /* float: howmany forward DFTs of length n,
                                   rows of n in and out, out of place       */
    SPV_PLANF_BACKWARD_INPLACE  /* float: length n                          */
} spv_plan_kind;
void *spv_fft_plan(spv_plan_kind kind, int n, int howmany, int *owned);
void spv_fft_release(spv_plan_kind kind, void *plan, int owned);

/* out[i] = exp(i phi[i]) for i < n (view_cis.c: a vectorised sincos, within
 * about 1e-15 of libm's; libm's own beyond |phi| = 3e6). */
void spv_cis(const double *phi, int n, double complex *out);

/* Spectral helpers shared with the fast path. */
/* Bin m of the zero-padded line spectrum T (r2c, length M), periodic in m. */
double complex spv_t_bin(const fftw_complex *T, long M, long m);
/* S_m for the g->nb band bins: 1/M, the shift to sample 0, the exact kz
 * propagation to the pupil plane, the pupil-start phase, the virtual-only
 * filter (0 for bins it removes). */
void spv_band_factors(const spv_geom *g, double complex *S);

/* The fast path (view_fast.c): the views of n geometries of one frame
 * (all with the same M and conv_m > 0), sharing each line's spectrum and,
 * between views with the same pupil, its pupil field; imgs[i] receives
 * rows x cols intensities.  Equal to the direct sums of view.c up to
 * rounding (tests/view/test_view_fast.c). */
sp_status spv_render_fast(sp_context *ctx, const float *frame, const spv_geom *geoms, int n,
                          float **imgs);
/* A NULL or non-finite frame is an error naming scanplane and sample. */
sp_status spv_check_frame(sp_context *ctx, const float *frame, const spv_geom *g);
/* Fill out's record fields (not its data) from g. */
void spv_image_record(const spv_geom *g, sp_view_image *out);
/* The direct path (view.c): one view by the explicit eye kernel. */
sp_status spv_render_direct(sp_context *ctx, const float *frame, const spv_geom *g,
                            float *img);

#endif
