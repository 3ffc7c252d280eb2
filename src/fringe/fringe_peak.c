/*
 * fringe_peak.c -- what one core can do at most, measured in the running
 * process, for the benchmark's "fraction of peak" (cmd_bench_kernel.c):
 *   - the FMA peak: independent chains of a = a * m + c over W-lane arrays
 *     (8 chains, enough to hide the FMA latency), in FMA lane-operations
 *     per second (2 flops each; the baseline SSE2 build has no FMA and
 *     issues a multiply and an add instead);
 *   - the vector-issue peak: an even mix of independent FMAs, float
 *     additions and integer additions (8 chains of each, 4 where only 16
 *     vector registers exist), in vector lane
 *     operations per second -- the most the recurrence kernel's mix of
 *     integer, addition and FMA work could reach.
 * Each build (AVX-512, AVX2+FMA, SSE2) is compiled from the same C with
 * GCC target attributes, like the kernels, and timed with the calling
 * thread's CPU time, so other processes on the machine do not count.
 */
#include "fringe/fringe_fast_internal.h"

#include <omp.h>
#include <pthread.h>
#include <stdint.h>
#include <time.h>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=fast")
#endif

enum { PK_W = 16, PK_CHAINS = 8, PK_MIX = 8 };

static double thread_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* n rounds of PK_CHAINS independent FMA chains of W lanes; returns a sum so
 * that nothing is optimised away. */
static inline __attribute__((always_inline)) float fma_chains(long n, float m, float c,
                                                             const int W)
{
    float a[PK_CHAINS][PK_W];
    for (int k = 0; k < PK_CHAINS; k++)
        for (int l = 0; l < W; l++)
            a[k][l] = (float)(k + l) * 1e-3f;
    for (long i = 0; i < n; i++)
        for (int k = 0; k < PK_CHAINS; k++)
            for (int l = 0; l < W; l++)
                a[k][l] = a[k][l] * m + c;
    float s = 0;
    for (int k = 0; k < PK_CHAINS; k++)
        for (int l = 0; l < W; l++)
            s += a[k][l];
    return s;
}

/* n rounds of K <= PK_MIX chains each of FMAs, float additions and integer
 * additions (K: as many as the registers hold, to hide the latencies). */
static inline __attribute__((always_inline)) float mixed_chains(long n, float m, float c,
                                                               const int W, const int K)
{
    float f[PK_MIX][PK_W], g[PK_MIX][PK_W];
    uint32_t u[PK_MIX][PK_W];
    for (int k = 0; k < K; k++)
        for (int l = 0; l < W; l++) {
            f[k][l] = g[k][l] = (float)(k + l) * 1e-3f;
            u[k][l] = (uint32_t)(k * 31 + l);
        }
    for (long i = 0; i < n; i++)
        for (int k = 0; k < K; k++)
            for (int l = 0; l < W; l++) {
                f[k][l] = f[k][l] * m + c;
                g[k][l] = g[k][l] + c;
                u[k][l] += 0x9e3779b9u;
            }
    float s = 0;
    for (int k = 0; k < K; k++)
        for (int l = 0; l < W; l++)
            s += f[k][l] + g[k][l] + (float)(u[k][l] >> 20);
    return s;
}

typedef struct pk_fns {
    int W, K;
    float (*fma)(long, float, float);
    float (*mixed)(long, float, float);
} pk_fns;

#define PK_DEFINE(sfx, ATTR, W, K)                                             \
    ATTR static float pk_fma_##sfx(long n, float m, float c)                   \
    {                                                                          \
        return fma_chains(n, m, c, W);                                         \
    }                                                                          \
    ATTR static float pk_mixed_##sfx(long n, float m, float c)                 \
    {                                                                          \
        return mixed_chains(n, m, c, W, K);                                    \
    }                                                                          \
    static const pk_fns pk_##sfx = {W, K, pk_fma_##sfx, pk_mixed_##sfx};

/* 16 vector registers (SSE2, AVX2) hold 4 chains of each kind, 32 (AVX-512)
 * hold 8. */
PK_DEFINE(base, , 8, 4)
#if FR_X86_DISPATCH
PK_DEFINE(v3, __attribute__((target("arch=x86-64-v3"))), 8, 4)
PK_DEFINE(v4, __attribute__((target("arch=x86-64-v4"))), 16, 8)
#endif

static const pk_fns *pk_for(int isa)
{
#if FR_X86_DISPATCH
    if (isa == FR_ISA_V4)
        return &pk_v4;
    if (isa == FR_ISA_V3)
        return &pk_v3;
#endif
    (void)isa;
    return &pk_base;
}

/* Lane operations per second of f: the best of `reps` runs of n rounds,
 * each doing ops_per_round lane operations. */
static double best_rate(float (*f)(long, float, float), long n, double ops_per_round,
                        int reps, volatile float *sink)
{
    double best = 0;
    for (int r = 0; r < reps; r++) {
        double t0 = thread_cpu_s();
        *sink += f(n, 0.999999f, 1e-7f);
        double dt = thread_cpu_s() - t0;
        if (dt > 0 && n * ops_per_round / dt > best)
            best = n * ops_per_round / dt;
    }
    return best;
}

void fr_fast_peak(int isa, int quick, fr_peak *out)
{
    const pk_fns *p = pk_for(fr_pick_isa(isa));
    volatile float sink = 0;
    long n = quick ? 200000 : 2000000;
    out->lanes = p->W;
    out->fma_lanes = best_rate(p->fma, n, (double)PK_CHAINS * p->W, 5, &sink);
    out->mixed_lanes = best_rate(p->mixed, n, 3.0 * p->K * p->W, 5, &sink);
}

int fr_pool_clocks(int nt, clockid_t *ids)
{
    int bad = 0;
#pragma omp parallel num_threads(nt) reduction(| : bad)
    {
        bad |= pthread_getcpuclockid(pthread_self(), &ids[omp_get_thread_num()]) != 0;
    }
    return bad ? -1 : 0;
}
