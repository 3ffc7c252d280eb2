/*
 * cmd_bench_kernel.c -- the fast backend's formulations side by side in
 * `scanplane bench`: the phase recurrence (the default kernel) against the
 * block-polynomial kernel it replaced (the named baseline "horner"), both
 * on the benchmark's scene in the same process, one thread, whole frames,
 * alternating so that a change of machine load hits both alike, timed
 * with the thread's CPU time (best of the repeats).  Each is reported as
 * point-sample updates per second and as a fraction of this core's peak,
 * measured now with the same build (fringe_peak.c):
 *   - of the FMA peak: updates/s x flops per update / (2 x FMA lane-ops/s),
 *     the flops counted from each kernel's sample loop (docs/fringe.md);
 *   - of the vector-issue peak: updates/s x vector operations per update /
 *     mixed lane-ops/s (the recurrence trades FMAs for integer and
 *     addition work that runs on the other pipes, so its flop fraction
 *     understates how busy it keeps the core).
 * Also the machine's load (/proc/loadavg) and, per instruction-set build,
 * both kernels and their ratio.
 */
#include "cli/cli.h"
#include "cli/bench_util.h"
#include "fringe/fringe.h"
#include "fringe/fringe_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Vector operations and flops per point-sample update of each kernel's
 * sample loop (bipolar; full intensity adds the sine; custom amplitudes
 * add one multiply).  Counted in the AVX-512 loops (docs/fringe.md). */
typedef struct kernel_cost {
    double ops, flops;
} kernel_cost;

static kernel_cost cost_of(int kernel, const sp_display *d)
{
    int full = d->intensity == SP_INTENSITY_FULL;
    if (kernel == FR_KERNEL_HORNER)
        return full ? (kernel_cost){31, 50} : (kernel_cost){24, 38};
    return full ? (kernel_cost){25, 30} : (kernel_cost){18, 17};
}

void sp_bench_load(char *buf, size_t n)
{
    FILE *f = fopen("/proc/loadavg", "r");
    double a = -1, b = -1, c = -1;
    if (f) {
        if (fscanf(f, "%lf %lf %lf", &a, &b, &c) != 3)
            a = -1;
        fclose(f);
    }
    if (a < 0)
        snprintf(buf, n, "unknown (no /proc/loadavg)");
    else
        snprintf(buf, n, "%.2f %.2f %.2f (1, 5, 15 min)", a, b, c);
}

/* Best thread-CPU seconds of one frame with each kernel, alternating. */
static int time_kernels(sp_context *one, const sp_display *d, const sp_pointset *ps,
                        float *frame, int reps, double best[2])
{
    const int kernels[2] = {FR_KERNEL_HORNER, FR_KERNEL_RECURRENCE};
    best[0] = best[1] = HUGE_VAL;
    for (int r = 0; r < reps; r++)
        for (int k = 0; k < 2; k++) {
            double c0 = sp_bench_cpu_s();
            if (fr_fringe_frame_kernel(one, d, ps, kernels[k], frame))
                return sp_cli_error(one);
            double t = sp_bench_cpu_s() - c0;
            best[k] = t < best[k] ? t : best[k];
        }
    return 0;
}

static void print_kernel_row(const char *name, double rate, kernel_cost c,
                             const fr_peak *pk)
{
    printf("    %-18s %11.4g %10.0f %9.2f %11.0f %9.2f\n", name, rate, c.flops,
           rate * c.flops / (2.0 * pk->fma_lanes), c.ops, rate * c.ops / pk->mixed_lanes);
}

int sp_bench_kernels(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                     float *frame, double updates, int quick)
{
    sp_context one = *ctx;
    one.threads = 1;
    one.backend = SP_BACKEND_FAST;
    one.progress = NULL;
    double best[2];
    if (time_kernels(&one, d, ps, frame, quick ? 3 : 6, best))
        return 1;
    fr_peak pk;
    fr_fast_peak(-1, quick, &pk);
    double rate_h = updates / best[0], rate_r = updates / best[1];
    printf("  fast kernels, 1 thread, whole frames, thread CPU time (best of %d, "
           "alternating):\n", quick ? 3 : 6);
    printf("    %-18s %11s %10s %9s %11s %9s\n", "kernel", "updates/s", "flops/upd",
           "of FMA pk", "vec ops/upd", "of issue");
    print_kernel_row("horner (baseline)", rate_h, cost_of(FR_KERNEL_HORNER, d), &pk);
    print_kernel_row("recurrence", rate_r, cost_of(FR_KERNEL_RECURRENCE, d), &pk);
    printf("    recurrence / horner: %.2fx updates per core (issue 12 asks >= 1.5x)\n",
           rate_r / rate_h);
    printf("    peak of one core, %s build, measured now: %.4g FMA lane-ops/s "
           "(%.4g GFLOP/s), %.4g mixed vector lane-ops/s\n",
           sp_fringe_fast_isa(), pk.fma_lanes, 2e-9 * pk.fma_lanes, pk.mixed_lanes);
    return 0;
}

void sp_bench_kernel_builds(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                            int nl)
{
    double *line = malloc(sizeof(double) * (size_t)d->samples);
    if (!line)
        return;
    const int kernels[2] = {FR_KERNEL_HORNER, FR_KERNEL_RECURRENCE};
    printf("  fast, 1 thread, by instruction-set build (%d lines, thread CPU time), "
           "updates/s:\n", nl);
    printf("    %-24s %12s %12s %8s\n", "build", "horner", "recurrence", "ratio");
    for (int isa = FR_ISA_V4; isa >= FR_ISA_BASE; isa--) {
        if (!fr_fast_isa_available(isa)) {
            printf("    %-24s not supported by this CPU\n", fr_fast_isa_name(isa));
            continue;
        }
        double secs[2] = {0, 0};
        size_t updates = 0;
        for (int q = 0; q < nl; q++) {
            int j = (int)((q + 0.5) * d->scanplanes / nl);
            double best[2] = {HUGE_VAL, HUGE_VAL};
            for (int rep = 0; rep < 2; rep++)
                for (int k = 0; k < 2; k++) {
                    double c0 = sp_bench_cpu_s();
                    if (fr_fringe_line_kernel(ctx, d, &ps->lines[j], isa, kernels[k], line))
                        break;
                    double t = sp_bench_cpu_s() - c0;
                    best[k] = t < best[k] ? t : best[k];
                }
            secs[0] += best[0];
            secs[1] += best[1];
            updates += sp_fringe_line_updates(d, &ps->lines[j]);
        }
        printf("    %-24s %12.4g %12.4g %7.2fx\n", fr_fast_isa_name(isa),
               updates / secs[0], updates / secs[1], secs[0] / secs[1]);
    }
    free(line);
}

/* The scene again with every point's amplitude as 16 knots (a smooth bump
 * across its range, the kind a view-dependent shading would give). */
static sp_status knotted_copy(const sp_pointset *ps, sp_pointset *out)
{
    enum { NK = 16 };
    double knots[NK];
    sp_status st = sp_pointset_init(out, ps->nlines);
    for (int j = 0; j < ps->nlines && !st; j++)
        for (int i = 0; i < ps->lines[j].count && !st; i++) {
            sp_emitter e = ps->lines[j].pts[i];
            for (int k = 0; k < NK; k++)
                knots[k] = e.amplitude * (0.6 + 0.4 * sin(M_PI * k / (NK - 1.0)));
            e.amp.kind = SP_AMP_KNOTS;
            e.amp.nknots = NK;
            e.amp.knots = knots;
            st = sp_pointset_add(out, j, &e);
        }
    return st;
}

int sp_bench_knots(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                   float *frame, int quick)
{
    sp_pointset pk;
    if (knotted_copy(ps, &pk)) {
        sp_pointset_free(&pk);
        fprintf(stderr, "scanplane bench: no memory for the knotted scene\n");
        return 1;
    }
    sp_context one = *ctx;
    one.threads = 1;
    one.backend = SP_BACKEND_FAST;
    one.progress = NULL;
    const sp_pointset *scenes[2] = {ps, &pk};
    double best[2] = {HUGE_VAL, HUGE_VAL};
    int reps = quick ? 3 : 5, rc = 0;
    for (int r = 0; r < reps && !rc; r++)
        for (int k = 0; k < 2 && !rc; k++) {
            double c0 = sp_bench_cpu_s();
            if (fr_fringe_frame_kernel(&one, d, scenes[k], FR_KERNEL_RECURRENCE, frame))
                rc = sp_cli_error(&one);
            double t = sp_bench_cpu_s() - c0;
            best[k] = t < best[k] ? t : best[k];
        }
    if (!rc)
        printf("  knotted amplitudes (SP_AMP_KNOTS, 16 knots a point), recurrence, 1 thread: "
               "%.2f of the constant-amplitude rate (issue 9 asks >= 0.5)\n",
               best[0] / best[1]);
    sp_pointset_free(&pk);
    return rc;
}
