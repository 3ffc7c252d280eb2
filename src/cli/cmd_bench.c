/*
 * cmd_bench.c -- `scanplane bench`: point-sample updates per second of the
 * reference backend (1 thread) and the fast backend (1 thread and all
 * threads) on the same random scene in the same run, their ratios, and the
 * per-line relative RMS error between them; then the facet, occlusion and
 * view (cmd_bench_view.c) benchmarks.
 *
 * The scene: random points at depths 5-60 mm behind a Mark I line set
 * (64 x 32768 samples at 1 um unless --display/--set say otherwise), x in
 * +-20 mm, random amplitude and phase.  The reference is timed on a subset
 * of lines (it is ~100x slower); the error is measured on those lines.
 */
#include "cli/cli.h"
#include "cli/bench_util.h"
#include "fringe/fringe.h"
#include "fringe/fringe_internal.h" /* per-build timing */

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char BENCH_HELP[] =
    "usage: scanplane bench [--quick] [--threads N] [options]\n"
    "\n"
    "Times the fringe engine on a random scene (points at depths 5-60 mm behind\n"
    "the display, default MIT Mark I: 64 x 32768 samples) and prints point-sample\n"
    "updates per second for the reference backend (1 thread) and the fast backend\n"
    "(1 thread and N threads), their ratios and the per-line relative RMS error\n"
    "between fast and reference; every stage (fringe, encodings, slicing, dense\n"
    "points, occlusion, views) with 1 and 2 threads and their ratio, with the\n"
    "machine's load (docs/threads.md); then the same for facets (facet-sample updates\n"
    "per second, docs/facet.md), the occlusion benchmark, a Mark I frame of the\n"
    "shaded dense bunny end to end against its wireframe (docs/dense.md), the\n"
    "anisotropic points of a shiny sphere against the same points with constant\n"
    "amplitudes (docs/anisotropic.md) and the view benchmark (one eye view and\n"
    "the 7-eye sweep of `render`, fast and reference paths).\n"
    "\n"
    "  --quick            a smaller scene and shorter timings (~1 s)\n"
    "  --points N         points per scanplane (default 256, quick 64)\n"
    "  --occlusion-large  also time the all-pairs occlusion loop on the whole\n"
    "                     10^6-point dense scene (tens of seconds; by default on a\n"
    "                     sample of its scanplanes)\n"
    "  (--backend is ignored: both backends are timed)\n"
    "%s";

typedef struct bench_opts {
    int quick;
    int points; /* per scanplane */
    int occ_large; /* --occlusion-large */
} bench_opts;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* CPU time of the calling thread: on a shared machine it does not count
 * the time other processes hold the core (single-threaded runs only). */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Best (minimum) wall and CPU seconds over repeats. */
typedef struct bench_time {
    double wall, cpu;
} bench_time;

static void keep_best(bench_time *best, double wall, double cpu)
{
    if (wall < best->wall)
        best->wall = wall;
    if (cpu < best->cpu)
        best->cpu = cpu;
}

/* Deterministic uniform numbers in [0, 1) (splitmix64). */
static double bench_rand(unsigned long long *s)
{
    unsigned long long z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

static sp_status make_scene(const sp_display *d, int points, sp_pointset *ps)
{
    unsigned long long rng = 20261214ULL;
    sp_status st = sp_pointset_init(ps, d->scanplanes);
    for (int j = 0; j < d->scanplanes && !st; j++)
        for (int p = 0; p < points && !st; p++) {
            double x = -20.0 + 40.0 * bench_rand(&rng);
            double z = -(5.0 + 55.0 * bench_rand(&rng));
            sp_emitter e = sp_emitter_make(x, z, 0.2 + bench_rand(&rng),
                                           2.0 * M_PI * bench_rand(&rng));
            st = sp_pointset_add(ps, j, &e);
        }
    return st;
}

/* Fast frame: the best of at least 3 repeats, repeating until min_s
 * seconds have passed (the machine may be shared: the minimum is the least
 * disturbed run, for the reference too). */
static int time_fast(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                     float *frame, double min_s, bench_time *per_frame)
{
    int reps = 0;
    double start = now_s();
    bench_time best = {HUGE_VAL, HUGE_VAL};
    do {
        double t0 = now_s(), c0 = cpu_s();
        if (sp_fringe_frame(ctx, d, ps, frame))
            return sp_cli_error(ctx);
        keep_best(&best, now_s() - t0, cpu_s() - c0);
        reps++;
    } while (reps < 3 || now_s() - start < min_s);
    *per_frame = best;
    return 0;
}

static double line_rel_rms(const double *ref, const float *fast, int n)
{
    double num = 0, den = 0;
    for (int i = 0; i < n; i++) {
        double e = fast[i] - ref[i];
        num += e * e;
        den += ref[i] * ref[i];
    }
    return den > 0 ? sqrt(num / den) : sqrt(num);
}

/* Reference on `nref` evenly spaced lines (each the best of 2 runs);
 * returns seconds and the error of the matching rows of the fast frame. */
static int time_reference(sp_context *ctx, const sp_display *d,
                          const sp_pointset *ps, const float *frame, int nref,
                          bench_time *secs, size_t *updates, double *err_max,
                          double *err_mean)
{
    double *line = malloc(sizeof(double) * (size_t)d->samples);
    if (!line)
        return sp_cli_error(ctx);
    secs->wall = secs->cpu = 0;
    *updates = 0;
    *err_max = *err_mean = 0;
    for (int q = 0; q < nref; q++) {
        int j = (int)((q + 0.5) * d->scanplanes / nref);
        bench_time best = {HUGE_VAL, HUGE_VAL};
        for (int rep = 0; rep < 2; rep++) {
            double t0 = now_s(), c0 = cpu_s();
            if (sp_fringe_line(ctx, d, &ps->lines[j], SP_BACKEND_REFERENCE, line)) {
                free(line);
                return sp_cli_error(ctx);
            }
            keep_best(&best, now_s() - t0, cpu_s() - c0);
        }
        secs->wall += best.wall;
        secs->cpu += best.cpu;
        *updates += sp_fringe_line_updates(d, &ps->lines[j]);
        double e = line_rel_rms(line, frame + (size_t)j * (size_t)d->samples, d->samples);
        *err_mean += e / nref;
        if (e > *err_max)
            *err_max = e;
        sp_progress(ctx, "bench ref", (q + 1.0) / nref);
    }
    free(line);
    return 0;
}

static int parse_args(sp_cli_common *c, bench_opts *o, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        int r = sp_cli_common_arg(c, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r > 0)
            continue;
        if (!strcmp(argv[i], "--quick")) {
            o->quick = 1;
        } else if (!strcmp(argv[i], "--occlusion-large")) {
            o->occ_large = 1;
        } else if (!strcmp(argv[i], "--points") && i + 1 < argc) {
            char *end;
            long v = strtol(argv[++i], &end, 10);
            if (*end || v < 1 || v > 100000)
                return sp_cli_usage("bench", "--points: '%s' is not in [1, 100000]",
                                    argv[i]);
            o->points = (int)v;
        } else {
            return sp_cli_usage("bench", "unknown argument '%s'", argv[i]);
        }
    }
    if (!o->points)
        o->points = o->quick ? 64 : 256;
    return sp_cli_common_finish(c) ? 1 : 0;
}

typedef struct bench_result {
    double fu, ru; /* updates per fast frame, over the reference lines */
    bench_time t_ref, t_fast_1, t_fast_n;
    double emax, emean;
    int nref, threads;
} bench_result;

static void print_results(const sp_display *d, const bench_opts *o,
                          const bench_result *r)
{
    char load[96];
    sp_bench_load(load, sizeof load);
    printf("fringe benchmark: %d scanplanes x %d samples, %d points per scanplane "
           "(depth 5-60 mm)\n", d->scanplanes, d->samples, o->points);
    printf("  machine load average:           %s, %d cores\n", load,
           sp_context_threads(&(sp_context){.threads = 0}));
    printf("  point-sample updates per frame: %.4g\n", r->fu);
    printf("  fast backend ISA:               %s\n", sp_fringe_fast_isa());
    printf("  threads used (fast, N threads): %d\n", r->threads);
    if (!(r->fu > 0) || !(r->ru > 0)) {
        printf("  no point of the scene reaches the hologram: nothing to time\n");
        return;
    }
    double ref_w = r->ru / r->t_ref.wall, ref_c = r->ru / r->t_ref.cpu;
    double f1_w = r->fu / r->t_fast_1.wall, f1_c = r->fu / r->t_fast_1.cpu;
    double fn_w = r->fu / r->t_fast_n.wall;
    printf("  updates/s (best of repeats)      wall clock    thread CPU time\n");
    printf("  reference, 1 thread:          %12.4g  %12.4g   (%d lines)\n", ref_w,
           ref_c, r->nref);
    printf("  fast, 1 thread:               %12.4g  %12.4g\n", f1_w, f1_c);
    printf("  fast, %2d threads:             %12.4g\n", r->threads, fn_w);
    printf("  ratio fast(1 thread) / reference(1 thread):   %7.1f  %12.1f\n",
           f1_w / ref_w, f1_c / ref_c);
    printf("  ratio fast(%d threads) / reference(1 thread):  %7.1f   (wall clock)\n",
           r->threads, fn_w / ref_w);
    printf("  per-line relative RMS error fast vs reference: max %.3g, mean %.3g "
           "(%d lines)\n", r->emax, r->emean, r->nref);
}

static int run_fringe_bench(sp_cli_common *c, const bench_opts *o)
{
    const sp_display *d = &c->display;
    sp_pointset ps;
    int rc = 1;
    if (make_scene(d, o->points, &ps)) {
        sp_pointset_free(&ps);
        return sp_cli_error(&c->ctx);
    }
    size_t frame_updates = 0;
    for (int j = 0; j < ps.nlines; j++)
        frame_updates += sp_fringe_line_updates(d, &ps.lines[j]);
    float *frame = malloc(sizeof(float) * (size_t)d->scanplanes * (size_t)d->samples);
    if (!frame) {
        sp_pointset_free(&ps);
        fprintf(stderr, "scanplane bench: no memory for the frame\n");
        return 1;
    }
    int threads = sp_context_threads(&c->ctx), nref = o->quick ? 2 : 4;
    double min_s = o->quick ? 0.2 : 1.0, emax = 0, emean = 0;
    bench_time t_fast_n = {1, 1}, t_fast_1 = {1, 1}, t_ref = {1, 1};
    size_t ref_updates = 0;
    sp_context one = c->ctx;
    one.threads = 1;
    one.backend = SP_BACKEND_FAST;
    c->ctx.backend = SP_BACKEND_FAST;
    if (nref > d->scanplanes)
        nref = d->scanplanes;
    /* One untimed frame first: page faults of the frame, thread start-up. */
    if (sp_fringe_frame(&c->ctx, d, &ps, frame)) {
        sp_cli_error(&c->ctx);
        goto done;
    }
    if (time_fast(&one, d, &ps, frame, min_s / 2, &t_fast_1) ||
        time_fast(&c->ctx, d, &ps, frame, min_s, &t_fast_n) ||
        time_reference(&c->ctx, d, &ps, frame, nref, &t_ref, &ref_updates, &emax,
                       &emean))
        goto done;
    bench_result res = {(double)frame_updates, (double)ref_updates, t_ref, t_fast_1,
                        t_fast_n, emax, emean, nref, threads};
    print_results(d, o, &res);
    if (sp_bench_kernels(&c->ctx, d, &ps, frame, (double)frame_updates, o->quick) ||
        sp_bench_knots(&c->ctx, d, &ps, frame, o->quick) ||
        sp_bench_cores(&c->ctx, d, &ps, frame, o->quick))
        goto done;
    if (!o->quick)
        sp_bench_kernel_builds(&c->ctx, d, &ps, d->scanplanes < 8 ? d->scanplanes : 8);
    rc = 0;
done:
    free(frame);
    sp_pointset_free(&ps);
    return rc;
}

int sp_cmd_bench(int argc, char **argv)
{
    sp_cli_common c;
    bench_opts o = {0, 0, 0};
    sp_cli_common_init(&c);
    for (int i = 1; i < argc; i++)
        if (sp_cli_is_help(argv[i])) {
            printf(BENCH_HELP, SP_CLI_COMMON_HELP_NO_BACKEND);
            return 0;
        }
    int rc = parse_args(&c, &o, argc, argv);
    if (rc)
        return rc;
    sp_bench_passive_wait(); /* per-thread CPU clocks must not count spinning */
    if (run_fringe_bench(&c, &o))
        return 1;
    fflush(stdout);
    if (sp_bench_facets(&c.ctx, &c.display, o.quick))
        return 1;
    fflush(stdout);
    if (sp_bench_occlusion(&c.ctx, o.quick, o.occ_large)) {
        fprintf(stderr, "scanplane bench: occlusion benchmark failed%s%s\n",
                c.ctx.error[0] ? ": " : "", c.ctx.error);
        return 1;
    }
    fflush(stdout);
    if (sp_bench_dense(&c.ctx, o.quick) || sp_bench_aniso(&c.ctx, o.quick))
        return 1;
    fflush(stdout);
    return sp_bench_view(&c.ctx, &c.display, o.quick) ? 1 : 0;
}
