/*
 * bench_util.h -- clocks and the fringe/encoding parts of `scanplane bench`
 * (cmd_bench.c calls them; cmd_bench_kernel.c, cmd_bench_cores.c).
 */
#ifndef SP_CLI_BENCH_UTIL_H
#define SP_CLI_BENCH_UTIL_H

#include "scanplane.h"

#include <time.h>

/* Wall-clock seconds (monotonic). */
static inline double sp_bench_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* CPU seconds of the calling thread: time other processes hold the core
 * does not count (single-threaded runs only). */
static inline double sp_bench_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The machine's load average as text ("0.52 0.40 0.33 (1, 5, 15 min)"). */
void sp_bench_load(char *buf, size_t n);

/* The kernels side by side on the benchmark scene (frames, 1 thread) with
 * their fraction of peak; `updates`: point-sample updates per frame. */
int sp_bench_kernels(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                     float *frame, double updates, int quick);
/* The recurrence on the scene with knotted amplitudes, as a fraction of
 * its constant-amplitude rate. */
int sp_bench_knots(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                   float *frame, int quick);
/* Re-run the command with OMP_WAIT_POLICY=PASSIVE unless it is set (so
 * that waiting threads do not count CPU time; cmd_bench_cores.c). */
void sp_bench_passive_wait(void);
/* The fringe and encoding stages with 1 and 2 threads: wall-clock ratio and
 * the ratio two free cores would give (cmd_bench_cores.c). */
int sp_bench_cores(sp_context *ctx, const sp_display *d, const sp_pointset *ps, float *frame,
                   int quick);
/* Resets sc to the default scene with one empty object named name (no
 * model, no transform, default material and surface), returned in out. */
sp_status sp_bench_one_object(sp_context *ctx, sp_scene *sc, const char *name,
                              sp_object **out);
/* The shaded bunny of examples/bunny_dense.yaml (glmark2-data's bunny.obj)
 * as representation r, built in memory (cmd_bench_dense.c). */
sp_status sp_bench_bunny_scene(sp_context *ctx, sp_representation r, sp_scene *sc);
#define SP_BENCH_BUNNY_PATH "/usr/share/glmark2/models/bunny.obj"
/* 1 when a and b hold the same points with the same regions (to 1e-9 mm)
 * on every stride-th line (cmd_bench_occlude.c). */
int sp_bench_same_output(const sp_pointset *a, const sp_pointset *b, int stride);
/* Both kernels per instruction-set build on nl lines. */
void sp_bench_kernel_builds(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                            int nl);

#endif
