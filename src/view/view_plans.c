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
 * Plans are made on scratch arrays from fftw_malloc and executed with
 * FFTW's new-array interface on fftw_malloc'd buffers (same alignment).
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
    fftw_plan plan;
} cached_plan;

static cached_plan cache[SPV_PLAN_CACHE];
static int ncached;
static pthread_mutex_t planner = PTHREAD_MUTEX_INITIALIZER;

static fftw_plan make_plan(spv_plan_kind kind, int n, int howmany)
{
    size_t len = (size_t)n * (size_t)(howmany > 1 ? howmany : 1);
    fftw_complex *a = fftw_malloc(sizeof(fftw_complex) * (len + 1));
    fftw_complex *b = fftw_malloc(sizeof(fftw_complex) * (len + 1));
    fftw_plan p = NULL;
    if (a && b) {
        switch (kind) {
        case SPV_PLAN_R2C: /* real n -> n/2 + 1 complex, out of place */
            p = fftw_plan_dft_r2c_1d(n, (double *)a, b, FFTW_ESTIMATE);
            break;
        case SPV_PLAN_STRIDED_BACKWARD:
        case SPV_PLAN_STRIDED_FORWARD: /* howmany DFTs of length n on the
                                          decimated input, rows of n out */
            p = fftw_plan_many_dft(1, &n, howmany, a, NULL, howmany, 1, b, NULL, 1, n,
                                   kind == SPV_PLAN_STRIDED_FORWARD ? FFTW_FORWARD
                                                                    : FFTW_BACKWARD,
                                   FFTW_ESTIMATE);
            break;
        case SPV_PLAN_FORWARD: /* out of place */
            p = fftw_plan_dft_1d(n, a, b, FFTW_FORWARD, FFTW_ESTIMATE);
            break;
        case SPV_PLAN_BACKWARD_INPLACE:
            p = fftw_plan_dft_1d(n, a, a, FFTW_BACKWARD, FFTW_ESTIMATE);
            break;
        }
    }
    fftw_free(a);
    fftw_free(b);
    return p;
}

fftw_plan spv_fftw_plan(spv_plan_kind kind, int n, int howmany, int *owned)
{
    fftw_plan p = NULL;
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

void spv_fftw_release(fftw_plan p, int owned)
{
    if (!p || !owned)
        return;
    pthread_mutex_lock(&planner);
    fftw_destroy_plan(p);
    pthread_mutex_unlock(&planner);
}
