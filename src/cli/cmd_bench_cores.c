/*
 * cmd_bench_cores.c -- "both cores" in `scanplane bench` for the fringe and
 * encoding stages: each stage run with 1 thread and with 2, its wall-clock
 * times and their ratio, and, because on a machine shared with other work
 * the wall clock measures the load as much as the code, the ratio two free
 * cores would give: the 1-thread CPU time over the CPU time of the busier
 * of the 2 threads (each OpenMP pool thread's own CPU clock, read before
 * and after the stage; checked against the process's CPU time).  The load
 * average is printed at the start and at the end.
 *
 * Stages: the fringe frame (fast backend) of the benchmark scene, and its
 * encodings as `scanplane fringe` writes them -- .npy, .raw, 8- and 16-bit
 * .png, and the raw file with the 1% clip (the percentile selection) --
 * into a temporary folder that is removed afterwards.
 */
#include "cli/bench_util.h"
#include "cli/cli.h"
#include "fringe/fringe_internal.h" /* fr_pool_clocks */
#include "scanplane/view.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { MAX_POOL = 2 };

typedef struct stage_time {
    double wall1, wall2; /* best wall-clock seconds, 1 and 2 threads     */
    double cpu1;         /* CPU seconds of the 1-thread run (best)        */
    double busiest2;     /* CPU seconds of the busier thread, 2 threads   */
    int cpu_ok;          /* the pool clocks accounted for the process's   */
} stage_time;

typedef int (*stage_fn)(sp_context *ctx, void *arg);

static double clock_s(clockid_t id)
{
    struct timespec ts;
    if (clock_gettime(id, &ts))
        return NAN;
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Run f reps times with nt threads: best wall time, and the CPU time of the
 * busiest pool thread in that run. */
static int run_stage(sp_context *ctx, int nt, int reps, stage_fn f, void *arg, double *wall,
                     double *busiest, int *cpu_ok)
{
    clockid_t ids[MAX_POOL];
    int have = nt <= MAX_POOL && fr_pool_clocks(nt, ids) == 0;
    *wall = HUGE_VAL;
    *busiest = HUGE_VAL;
    *cpu_ok = have;
    ctx->threads = nt;
    for (int r = 0; r < reps; r++) {
        double c0[MAX_POOL], p0 = clock_s(CLOCK_PROCESS_CPUTIME_ID), w0 = sp_bench_now_s();
        for (int t = 0; have && t < nt; t++)
            c0[t] = clock_s(ids[t]);
        if (f(ctx, arg))
            return 1;
        double w = sp_bench_now_s() - w0, p = clock_s(CLOCK_PROCESS_CPUTIME_ID) - p0;
        double most = 0, sum = 0;
        for (int t = 0; have && t < nt; t++) {
            double dt = clock_s(ids[t]) - c0[t];
            most = dt > most ? dt : most;
            sum += dt;
        }
        /* The pool's clocks must account for (nearly) all the process used. */
        if (have && !(sum >= 0.9 * p))
            *cpu_ok = 0;
        if (w < *wall)
            *wall = w;
        if (have && most < *busiest)
            *busiest = most;
    }
    return 0;
}

/* 1 and 2 threads alternately, reps times each (so that a change of load
 * hits both), the best of each. */
static int time_stage(sp_context *ctx, int reps, stage_fn f, void *arg, stage_time *st)
{
    st->wall1 = st->wall2 = st->cpu1 = st->busiest2 = HUGE_VAL;
    st->cpu_ok = 1;
    for (int r = 0; r < reps; r++) {
        double w, busy;
        int ok;
        if (run_stage(ctx, 1, 1, f, arg, &w, &busy, &ok))
            return 1;
        st->wall1 = w < st->wall1 ? w : st->wall1;
        st->cpu1 = busy < st->cpu1 ? busy : st->cpu1;
        st->cpu_ok &= ok;
        if (run_stage(ctx, 2, 1, f, arg, &w, &busy, &ok))
            return 1;
        st->wall2 = w < st->wall2 ? w : st->wall2;
        st->busiest2 = busy < st->busiest2 ? busy : st->busiest2;
        st->cpu_ok &= ok;
    }
    return 0;
}

/*
 * OpenMP threads that wait at a barrier spin by default, and spinning is CPU
 * time: the per-thread clocks would count the other thread's wait for a
 * core as work.  The benchmark therefore runs with OMP_WAIT_POLICY=PASSIVE
 * (waiting threads sleep), which libgomp reads when it starts: if it is not
 * set, set it and run this same command line again.  Returns only when it
 * did not re-run (already set, or the re-run failed).
 */
void sp_bench_passive_wait(void)
{
    if (getenv("OMP_WAIT_POLICY") || setenv("OMP_WAIT_POLICY", "PASSIVE", 1))
        return;
    FILE *f = fopen("/proc/self/cmdline", "rb");
    if (!f)
        return;
    static char buf[65536];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    char *argv[256];
    int argc = 0;
    for (size_t at = 0; at < n && argc < 255; at += strlen(buf + at) + 1)
        argv[argc++] = buf + at;
    argv[argc] = NULL;
    if (argc > 0 && n < sizeof buf - 1) {
        fflush(stdout);
        execv("/proc/self/exe", argv);
    }
}

/* ---- the stages ---------------------------------------------------------- */

typedef struct bench_io {
    const sp_display *d;
    const sp_pointset *ps;
    float *frame;
    char path[4200];
    sp_encode_opts enc;
} bench_io;

static int stage_fringe(sp_context *ctx, void *arg)
{
    bench_io *b = arg;
    ctx->backend = SP_BACKEND_FAST;
    return sp_fringe_frame(ctx, b->d, b->ps, b->frame) ? sp_cli_error(ctx) : 0;
}

static int stage_encode(sp_context *ctx, void *arg)
{
    bench_io *b = arg;
    const char *paths[1] = {b->path};
    return sp_encode_write(ctx, b->d, b->frame, &b->enc, paths, 1) ? sp_cli_error(ctx) : 0;
}

static void print_row(const char *name, const stage_time *t, const char *reason)
{
    double wr = t->wall1 / t->wall2, cr = t->cpu_ok ? t->cpu1 / t->busiest2 : NAN;
    printf("    %-22s %8.1f %8.1f %6.2fx", name, 1e3 * t->wall1, 1e3 * t->wall2, wr);
    if (t->cpu_ok)
        printf(" %8.1f %8.1f %6.2fx", 1e3 * t->cpu1, 1e3 * t->busiest2, cr);
    else
        printf(" %8s %8s %7s", "n/a", "n/a", "n/a");
    if (reason && !(cr >= 1.7))
        printf("   %s", reason);
    printf("\n");
}

/* ---- the scene stages (the dense bunny of `bench`'s dense part) ------- */

typedef struct bench_scene {
    sp_scene sc;
    sp_mesh m;
    sp_occlude_opts o;
    sp_maskset ms;          /* the bunny's masks (kept for occlusion)        */
    sp_dense_plan *plan;    /* kept for the points                          */
    sp_pointset edges, pts; /* inputs of the occlusion rows                  */
    sp_pointset out;        /* each stage's output, freed before the next   */
    const sp_display *vd;   /* the view rows: the benchmark's frame          */
    const float *frame;
    sp_view_opts vo;
    double zone_lo, zone_hi;
    sp_view_image ims[7];
} bench_scene;

static int stage_slice_points(sp_context *ctx, void *arg)
{
    bench_scene *b = arg;
    sp_pointset_free(&b->out);
    return sp_slice_points(ctx, &b->sc.display, &b->m, 1, &b->o, &b->out, NULL)
               ? sp_cli_error(ctx) : 0;
}

static int stage_slice_masks(sp_context *ctx, void *arg)
{
    bench_scene *b = arg;
    sp_maskset ms;
    if (sp_slice_masks(ctx, &b->sc.display, &b->m, 1, &b->o, &ms))
        return sp_cli_error(ctx);
    sp_maskset_free(&ms);
    return 0;
}

static int stage_dense_plan(sp_context *ctx, void *arg)
{
    bench_scene *b = arg;
    sp_dense_object ob = sp_dense_object_of(&b->sc, 0, 0, &b->m);
    sp_dense_plan *plan = NULL;
    sp_status s = sp_dense_plan_make(ctx, &b->sc.display, &ob, 1, &b->ms, &plan);
    sp_dense_plan_free(plan);
    return s ? sp_cli_error(ctx) : 0;
}

static int stage_dense_emit(sp_context *ctx, void *arg)
{
    bench_scene *b = arg;
    sp_dense_env env = sp_dense_env_of(&b->sc);
    sp_pointset_free(&b->out);
    if (sp_pointset_init(&b->out, b->sc.display.scanplanes) ||
        sp_dense_emit(ctx, &b->sc.display, b->plan, 0, &env, &b->out, &b->out, NULL))
        return sp_cli_error(ctx);
    return 0;
}

static int occlude_into(sp_context *ctx, bench_scene *b, const sp_pointset *in)
{
    sp_pointset_free(&b->out);
    return sp_occlude_lines(ctx, &b->sc.display, in, &b->ms, &b->o, &b->out, NULL)
               ? sp_cli_error(ctx) : 0;
}

static int stage_occlude_dense(sp_context *ctx, void *arg)
{
    bench_scene *b = arg;
    return occlude_into(ctx, b, &b->pts);
}

static int stage_occlude_edges(sp_context *ctx, void *arg)
{
    bench_scene *b = arg;
    return occlude_into(ctx, b, &b->edges);
}

static void free_views(bench_scene *b)
{
    for (int i = 0; i < 7; i++)
        sp_view_image_free(&b->ims[i]);
}

static int stage_view_one(sp_context *ctx, void *arg)
{
    bench_scene *b = arg;
    sp_view_opts o = b->vo;
    o.eye_x_mm = 0.5 * (b->zone_lo + b->zone_hi);
    free_views(b);
    ctx->backend = SP_BACKEND_FAST;
    return sp_view_render(ctx, b->vd, b->frame, &o, &b->ims[0]) ? sp_cli_error(ctx) : 0;
}

static int stage_view_sweep(sp_context *ctx, void *arg)
{
    bench_scene *b = arg;
    free_views(b);
    ctx->backend = SP_BACKEND_FAST;
    return sp_view_sweep(ctx, b->vd, b->frame, &b->vo, SP_SWEEP_EYE, b->zone_lo, b->zone_hi, 7,
                         b->ims)
               ? sp_cli_error(ctx) : 0;
}

/* The inputs every scene row needs, made once (1 thread is enough). */
static int scene_setup(sp_context *ctx, bench_scene *b)
{
    sp_occlude_opts_default(&b->o);
    sp_dense_env env;
    if (sp_bench_bunny_scene(ctx, SP_REPR_DENSE, &b->sc) ||
        sp_scene_object_mesh(ctx, &b->sc, 0, 0, &b->m) ||
        sp_slice_points(ctx, &b->sc.display, &b->m, 1, &b->o, &b->edges, NULL) ||
        sp_slice_masks(ctx, &b->sc.display, &b->m, 1, &b->o, &b->ms))
        return sp_cli_error(ctx);
    sp_dense_object ob = sp_dense_object_of(&b->sc, 0, 0, &b->m);
    env = sp_dense_env_of(&b->sc);
    if (sp_dense_plan_make(ctx, &b->sc.display, &ob, 1, &b->ms, &b->plan) ||
        sp_pointset_init(&b->pts, b->sc.display.scanplanes) ||
        sp_dense_emit(ctx, &b->sc.display, b->plan, 0, &env, &b->pts, &b->pts, NULL) ||
        sp_occlude_cull(ctx, &b->sc.display, &b->o, &b->pts, NULL))
        return sp_cli_error(ctx);
    sp_view_opts_default(&b->vo);
    b->vo.focus_mm = -36.0;
    return sp_view_zone(ctx, b->vd, 0.0, b->vo.pupil_mm, &b->zone_lo, &b->zone_hi)
               ? sp_cli_error(ctx) : 0;
}

static void scene_free(bench_scene *b)
{
    free_views(b);
    sp_pointset_free(&b->out);
    sp_pointset_free(&b->pts);
    sp_pointset_free(&b->edges);
    sp_dense_plan_free(b->plan);
    sp_maskset_free(&b->ms);
    sp_mesh_free(&b->m);
    sp_scene_free(&b->sc);
}

/* Slicing, dense population and shading, occlusion (the bunny, one Mark I
 * frame) and the views of the benchmark's frame, one row each. */
static int scene_rows(sp_context *ctx, int reps, const sp_display *d, const float *frame)
{
    FILE *f = fopen(SP_BENCH_BUNNY_PATH, "rb");
    if (!f) {
        printf("    (scene stages skipped: %s not found, package glmark2-data)\n",
               SP_BENCH_BUNNY_PATH);
        return 0;
    }
    fclose(f);
    bench_scene b;
    memset(&b, 0, sizeof b);
    b.vd = d;
    b.frame = frame;
    static const struct {
        const char *name;
        stage_fn fn;
        const char *reason;
    } rows[] = {
        {"slice: edge points", stage_slice_points,
         "reason: the edges are sorted in parts on both threads but merged in one pass, "
         "and shared edges are joined serially; the point lists grow by page faults, "
         "which the kernel serves one at a time"},
        {"slice: masks", stage_slice_masks,
         "reason: lines of uneven cost (the faces a scanplane crosses), one at a time "
         "to the free thread"},
        {"dense: plan", stage_dense_plan,
         "reason: a few ms over 64 lines of uneven cost (dynamic chunks of 4)"},
        {"dense: points+shading", stage_dense_emit,
         "reason: the view-zone backface test of the whole mesh runs first, serially; "
         "~10k points in a few ms, lines of uneven cost"},
        {"occlusion: dense pts", stage_occlude_dense,
         "reason: lines of uneven cost (most points in the bunny's widest lines)"},
        {"occlusion: edge pts", stage_occlude_edges,
         "reason: lines of uneven cost (most points in the bunny's widest lines)"},
        {"view: one eye", stage_view_one,
         "reason: the FFT plans are made serially (FFTW planning is not thread-safe) "
         "before the lines are shared"},
        {"view: 7-eye sweep", stage_view_sweep,
         "reason: the FFT plans and the 7 convolution kernels are made serially before "
         "the lines are shared"},
    };
    int rc = scene_setup(ctx, &b);
    for (size_t k = 0; k < sizeof rows / sizeof rows[0] && !rc; k++) {
        stage_time t;
        if (!(rc = time_stage(ctx, reps, rows[k].fn, &b, &t)))
            print_row(rows[k].name, &t, rows[k].reason);
        fflush(stdout);
    }
    scene_free(&b);
    return rc;
}

int sp_bench_cores(sp_context *ctx, const sp_display *d, const sp_pointset *ps, float *frame,
                   int quick)
{
    char load0[96], load1[96], dir[] = "/tmp/scanplane-bench-XXXXXX";
    sp_bench_load(load0, sizeof load0);
    if (!mkdtemp(dir)) {
        fprintf(stderr, "scanplane bench: cannot make a temporary folder\n");
        return 1;
    }
    sp_context c = *ctx;
    c.progress = NULL;
    c.quiet = 1;
    bench_io b = {d, ps, frame, "", {0, 8}};
    sp_encode_opts_default(&b.enc);
    int reps = quick ? 3 : 6, rc = 0;
    static const struct {
        const char *name, *file;
        int bits;
        double clip;
        const char *reason;
    } enc[] = {
        {"encode .npy", "f.npy", 8, 0,
         "reason: writes the frame as it is, one fwrite (I/O and page cache, nothing to "
         "compute)"},
        {"encode .raw", "f.raw", 8, 0,
         "reason: the byte mapping runs on both threads; the fwrite and the sidecar "
         "(which re-reads the old one) are serial"},
        {"encode .png (8 bit)", "f.png", 8, 0,
         "reason: the bands are filtered and deflated on both threads; the chunks and "
         "the sidecar are written serially"},
        {"encode .png (16 bit)", "g.png", 16, 0,
         "reason: the bands are filtered and deflated on both threads; the chunks and "
         "the sidecar are written serially"},
        {"encode .raw, --clip 1", "h.raw", 8, 1,
         "reason: the histogram passes run on both threads; merging the per-thread "
         "histograms (65536 buckets) and the fwrite are serial"},
    };
    printf("  both cores: each stage with 1 and 2 threads (best of %d), machine load "
           "average %s at the start\n", reps, load0);
    printf("    %-22s %8s %8s %7s %8s %8s %7s\n", "", "wall ms", "", "", "CPU ms", "busier",
           "free");
    printf("    %-22s %8s %8s %7s %8s %8s %7s\n", "stage", "1 thr", "2 thr", "ratio", "1 thr",
           "of 2 thr", "cores");
    stage_time t;
    if ((rc = time_stage(&c, reps, stage_fringe, &b, &t)))
        goto done;
    print_row("fringe (fast)", &t,
              "reason: lines of uneven cost, one at a time to the free thread: the last "
              "ones can leave a thread idle (small scenes)");
    for (size_t k = 0; k < sizeof enc / sizeof enc[0] && !rc; k++) {
        snprintf(b.path, sizeof b.path, "%s/%s", dir, enc[k].file);
        b.enc.png_bits = enc[k].bits;
        b.enc.clip_percentile = enc[k].clip;
        if (!(rc = time_stage(&c, reps, stage_encode, &b, &t)))
            print_row(enc[k].name, &t, enc[k].reason);
    }
    if (!rc)
        rc = scene_rows(&c, reps, d, frame);
    sp_bench_load(load1, sizeof load1);
    printf("    (wall ratio: of wall-clock times, which on a loaded machine measures the load "
           "too;\n     free cores: 1-thread CPU time / CPU time of the busier of the 2 threads "
           "(waiting\n     threads sleep: OMP_WAIT_POLICY=PASSIVE), what two idle cores would "
           "give;\n     load average at the end %s)\n", load1);
done:;
    static const char *const files[] = {"f.npy", "f.raw", "f.png", "g.png", "h.raw",
                                        "f.json", "g.json", "h.json"};
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
        char p[4200];
        snprintf(p, sizeof p, "%s/%s", dir, files[k]);
        remove(p);
    }
    rmdir(dir);
    return rc;
}
