/*
 * view_plans.c -- the FFTW plans of the views, made once per process.
 *
 * A view needs a handful of transform lengths (the padded line, the pruned
 * pupil transform, the eye's convolution and its fold), and the views of
 * one display and eye distance need the same ones, frame after frame.
 * Planning them (even FFTW_ESTIMATE: twiddle tables, the r2c of 92160
 * points took 6-10 ms) cost as much as the per-eye work of a view, so the
 * plans are kept: the first SPV_PLAN_CACHE distinct plans stay for the
 * life of the process (never destroyed, so a plan handed out is valid
 * however long its user keeps it); beyond that a plan is made for the
 * caller alone, who destroys it (spv_fftw_release).
 *
 * Plans are made on scratch arrays from fftw_malloc (fftwf_malloc for the
 * single-precision ones) and executed with FFTW's new-array interface on
 * buffers from the same allocator, whole (same alignment).
 * FFTW's planner is not thread-safe: planning happens under one mutex
 * (the views' own calls; other FFTW users in the process must not plan at
 * the same time, as before).  A named OpenMP critical section would export
 * its lock symbol from the shared library.
 */
#include "view/view_internal.h"

#include <pthread.h>
#include <stdlib.h>

#define SPV_PLAN_CACHE 64

typedef struct cached_plan {
    spv_plan_kind kind;
    int n, howmany;
    void *plan; /* fftw_plan or fftwf_plan, by kind */
} cached_plan;

static cached_plan cache[SPV_PLAN_CACHE];
static int ncached;
static pthread_mutex_t planner = PTHREAD_MUTEX_INITIALIZER;

static int is_float(spv_plan_kind kind) { return kind >= SPV_PLANF_ROWS_BACKWARD; }

static fftw_plan make_double(spv_plan_kind kind, int n, fftw_complex *a, fftw_complex *b)
{
    if (kind == SPV_PLAN_R2C) /* real n -> n/2 + 1 complex, out of place */
        return fftw_plan_dft_r2c_1d(n, (double *)a, b, FFTW_ESTIMATE);
    return fftw_plan_dft_1d(n, a, b, FFTW_FORWARD, FFTW_ESTIMATE); /* SPV_PLAN_FORWARD */
}

static fftwf_plan make_float(spv_plan_kind kind, int n, int howmany, fftwf_complex *a,
                             fftwf_complex *b)
{
    if (kind == SPV_PLANF_BACKWARD_INPLACE)
        return fftwf_plan_dft_1d(n, a, a, FFTW_BACKWARD, FFTW_ESTIMATE);
    /* rows of n in and out: the pupil transform's decimated band is laid
     * out in rows by the band product itself (view_fast.c), and FFTW's
     * contiguous row DFTs were 1.3-2 times faster than strided ones */
    int sign = kind == SPV_PLANF_ROWS_FORWARD ? FFTW_FORWARD : FFTW_BACKWARD;
    return fftwf_plan_many_dft(1, &n, howmany, a, NULL, 1, n, b, NULL, 1, n, sign,
                               FFTW_ESTIMATE);
}

static void *make_plan(spv_plan_kind kind, int n, int howmany)
{
    size_t len = (size_t)n * (size_t)(howmany > 1 ? howmany : 1) + 1;
    void *p = NULL;
    if (is_float(kind)) {
        fftwf_complex *a = fftwf_malloc(sizeof(fftwf_complex) * len);
        fftwf_complex *b = fftwf_malloc(sizeof(fftwf_complex) * len);
        if (a && b)
            p = make_float(kind, n, howmany, a, b);
        fftwf_free(a);
        fftwf_free(b);
    } else {
        fftw_complex *a = fftw_malloc(sizeof(fftw_complex) * len);
        fftw_complex *b = fftw_malloc(sizeof(fftw_complex) * len);
        if (a && b)
            p = make_double(kind, n, a, b);
        fftw_free(a);
        fftw_free(b);
    }
    return p;
}

void *spv_fft_plan(spv_plan_kind kind, int n, int howmany, int *owned)
{
    void *p = NULL;
    *owned = 0;
    pthread_mutex_lock(&planner);
    for (int i = 0; i < ncached && !p; i++)
        if (cache[i].kind == kind && cache[i].n == n && cache[i].howmany == howmany)
            p = cache[i].plan;
    if (!p && (p = make_plan(kind, n, howmany))) {
        if (ncached < SPV_PLAN_CACHE)
            cache[ncached++] = (cached_plan){kind, n, howmany, p};
        else
            *owned = 1;
    }
    pthread_mutex_unlock(&planner);
    return p;
}

void spv_fft_release(spv_plan_kind kind, void *plan, int owned)
{
    if (!plan || !owned)
        return;
    pthread_mutex_lock(&planner);
    if (is_float(kind))
        fftwf_destroy_plan(plan);
    else
        fftw_destroy_plan(plan);
    pthread_mutex_unlock(&planner);
}
