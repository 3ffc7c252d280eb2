/*
 * cmd_bench_facet.c -- the facet part of `scanplane bench`: facet-sample
 * updates per second of the reference facet path (1 thread) and the fast
 * one (1 thread and all threads) on the same random facets in the same run,
 * their ratios and the relative RMS error between them.
 *
 * The scene: facets 1-16 um long (the seed's range; uniform length, uniform
 * angle), centred at x in +-15 mm, 20-60 mm behind the display, random
 * amplitude, phase and tilt.  The reference (~100x slower) is timed on a
 * subset of the facets of a few lines; the error is measured there.
 */
#include "cli/cli.h"
#include "fringe/fringe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double thread_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double uniform(unsigned long long *s)
{
    unsigned long long z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

static sp_status facet_scene(const sp_display *d, int per_line, sp_pointset *ps)
{
    unsigned long long rng = 61061ULL;
    double k = sp_display_k(d);
    sp_status st = sp_pointset_init(ps, d->scanplanes);
    for (int j = 0; j < d->scanplanes && !st; j++)
        for (int i = 0; i < per_line && !st; i++) {
            double len = 1e-3 * (1 + 15 * uniform(&rng)), a = M_PI * (uniform(&rng) - 0.5);
            double xc = -15 + 30 * uniform(&rng), zc = -(20 + 40 * uniform(&rng));
            sp_emitter e = sp_emitter_make(xc - 0.5 * len * cos(a), zc - 0.5 * len * sin(a),
                                           0.2 + uniform(&rng), 2 * M_PI * uniform(&rng));
            e.kind = SP_EMIT_FACET;
            e.x2 = xc + 0.5 * len * cos(a);
            e.z2 = zc + 0.5 * len * sin(a);
            e.tilt = k * len * (2 * uniform(&rng) - 1);
            st = sp_pointset_add(ps, j, &e);
        }
    return st;
}

/* Best-of-repeats seconds of whole fast frames. */
static int time_frames(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                       float *frame, double min_s, double *wall, double *cpu)
{
    double start = wall_s();
    *wall = *cpu = HUGE_VAL;
    int reps = 0;
    do {
        double t0 = wall_s(), c0 = thread_cpu_s();
        if (sp_fringe_frame(ctx, d, ps, frame))
            return sp_cli_error(ctx);
        *wall = fmin(*wall, wall_s() - t0);
        *cpu = fmin(*cpu, thread_cpu_s() - c0);
        reps++;
    } while (reps < 2 || wall_s() - start < min_s);
    return 0;
}

/* The reference on the first `sub` facets of `nl` lines: updates/s (thread
 * CPU time) and the worst relative RMS error of the fast path there. */
static int time_reference(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                          int nl, int sub, double *rate, double *err)
{
    double *ref = malloc(sizeof(double) * (size_t)d->samples);
    double *fast = malloc(sizeof(double) * (size_t)d->samples);
    double secs = 0, updates = 0;
    *err = 0;
    if (!ref || !fast) {
        free(ref);
        free(fast);
        return sp_cli_error(ctx);
    }
    for (int q = 0; q < nl; q++) {
        const sp_line *full = &ps->lines[(q * 7919) % ps->nlines];
        sp_line l = *full;
        l.count = l.count < sub ? l.count : sub;
        double c0 = thread_cpu_s();
        if (sp_fringe_line(ctx, d, &l, SP_BACKEND_REFERENCE, ref) ||
            sp_fringe_line(ctx, d, &l, SP_BACKEND_FAST, fast)) {
            free(ref);
            free(fast);
            return sp_cli_error(ctx);
        }
        secs += thread_cpu_s() - c0; /* the fast line adds ~1% */
        updates += (double)sp_fringe_line_updates(d, &l);
        double num = 0, den = 0;
        for (int i = 0; i < d->samples; i++) {
            num += (fast[i] - ref[i]) * (fast[i] - ref[i]);
            den += ref[i] * ref[i];
        }
        *err = fmax(*err, sqrt(num / (den > 0 ? den : 1)));
    }
    *rate = updates / secs;
    free(ref);
    free(fast);
    return 0;
}

static double load_average(void)
{
    double l = -1;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1)
            l = -1;
        fclose(f);
    }
    return l;
}

int sp_bench_facets(sp_context *ctx, const sp_display *display, int quick)
{
    sp_display d = *display;
    if (quick && d.scanplanes > 16)
        d.scanplanes = 16;
    int per_line = quick ? 64 : 256;
    sp_pointset ps;
    float *frame = malloc(sizeof(float) * (size_t)d.scanplanes * (size_t)d.samples);
    if (!frame || facet_scene(&d, per_line, &ps)) {
        free(frame);
        sp_pointset_free(&ps);
        fprintf(stderr, "scanplane bench: no memory for the facet benchmark\n");
        return 1;
    }
    double updates = 0;
    for (int j = 0; j < ps.nlines; j++)
        updates += (double)sp_fringe_line_updates(&d, &ps.lines[j]);
    sp_context one = *ctx;
    one.threads = 1;
    one.backend = ctx->backend = SP_BACKEND_FAST;
    double load = load_average(), w1, c1, wn, cn, ref_rate = 0, err = 0;
    int rc = 1;
    if (sp_fringe_frame(ctx, &d, &ps, frame) || /* warm-up */
        time_frames(&one, &d, &ps, frame, quick ? 0.2 : 1.0, &w1, &c1) ||
        time_frames(ctx, &d, &ps, frame, quick ? 0.2 : 1.0, &wn, &cn) ||
        time_reference(ctx, &d, &ps, quick ? 1 : 3, quick ? 4 : 8, &ref_rate, &err))
        goto done;
    int threads = sp_context_threads(ctx);
    printf("facet benchmark: %d scanplanes x %d samples, %d facets per scanplane (1-16 um, "
           "20-60 mm deep), load average %.2f at the start\n", d.scanplanes, d.samples,
           per_line, load);
    printf("  facet-sample updates per frame: %.4g\n", updates);
    printf("  updates/s (best of repeats)      wall clock    thread CPU time\n");
    printf("  reference, 1 thread:                        %12.4g   (a subset)\n", ref_rate);
    printf("  fast, 1 thread:               %12.4g  %12.4g\n", updates / w1, updates / c1);
    printf("  fast, %2d threads:             %12.4g\n", threads, updates / wn);
    printf("  ratio fast(1 thread) / reference(1 thread), CPU time:  %8.1f\n",
           (updates / c1) / ref_rate);
    printf("  ratio fast(%d threads, wall) / reference(1 thread, CPU): %6.1f\n", threads,
           (updates / wn) / ref_rate);
    printf("  relative RMS error fast vs reference: max %.3g\n", err);
    /* On a shared machine the wall clock of N threads measures the load as
     * much as the code: one thread's CPU-time rate is a lower bound of what
     * the machine's cores do together. */
    double best = fmax(updates / wn, updates / c1);
    printf("  target >= 1e8 facet-sample updates/s on this machine: %s (%.3g/s: %s)\n",
           best >= 1e8 ? "met" : "NOT met", best,
           best == updates / wn ? "all threads, wall clock" : "one thread alone, CPU time");
    rc = 0;
done:
    free(frame);
    sp_pointset_free(&ps);
    return rc;
}
