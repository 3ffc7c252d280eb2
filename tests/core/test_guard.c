/*
 * test_guard.c -- the guarded worker (src/core/guard.c): answers come back
 * intact, and a crash, a CPU loop, runaway memory, a blocked job and a
 * job's own error each become the right error, in a fresh worker per call
 * and in a kept one (which must survive its worker's death).
 */
#include "core/guard.h"
#include "harness.h"

#include <signal.h>
#include <stdint.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static int echo_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t ms)
{
    /* the bytes reversed, so that a copy of the request cannot pass */
    const unsigned char *c = in;
    for (size_t i = 0; i < n; i++)
        if (sp_guard_buf_put(out, &c[n - 1 - i], 1))
            return snprintf(msg, ms, "out of memory"), 1;
    return 0;
}

static int big_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t ms)
{
    /* 3 MB of a known pattern: more than the socket buffers hold */
    for (uint32_t i = 0; i < 750000; i++)
        if (sp_guard_buf_put(out, &i, sizeof i))
            return snprintf(msg, ms, "out of memory"), 1;
    return 0;
}

static int crash_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t ms)
{
    raise(SIGSEGV);
    return 0;
}

static int spin_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t ms)
{
    volatile unsigned long x = 0;
    for (;;)
        x++;
    return 0;
}

static int block_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t ms)
{
    for (;;)
        pause();
    return 0;
}

static int hog_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t ms)
{
    /* touch 1 MiB blocks until something stops us */
    for (int i = 0; i < 100000; i++) {
        char *p = malloc(1 << 20);
        if (!p)
            return snprintf(msg, ms, "malloc failed"), 1;
        memset(p, i, 1 << 20);
    }
    return snprintf(msg, ms, "allocated 100 GB?"), 1;
}

static int fail_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t ms)
{
    snprintf(msg, ms, "thing.yaml:3:7: a located error");
    return 1;
}

static sp_guard_spec spec(double cpu, double mem, double wall)
{
    sp_guard_spec s = {"the test library", "thing.yaml", cpu, mem, "yaml_cpu_s",
                       "yaml_memory_mb", wall};
    return s;
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void answers(sp_context *ctx)
{
    sp_guard_spec sp = spec(5, 256, 0);
    sp_guard_buf out = {0};
    const char in[] = "abcdef";
    CHECK(sp_guard_call(ctx, &sp, echo_job, in, 6, &out) == SP_OK);
    CHECK(out.len == 6 && !memcmp(out.data, "fedcba", 6));
    CHECK(sp_guard_call(ctx, &sp, big_job, NULL, 0, &out) == SP_OK);
    int ok = out.len == 3000000;
    for (uint32_t i = 0; ok && i < 750000; i++) {
        uint32_t v;
        memcpy(&v, out.data + 4 * i, 4);
        ok = v == i;
    }
    CHECK_MSG(ok, "big answer: %zu bytes", out.len);
    /* a cap on the answer is a memory error, not a truncated answer */
    out.max = 1000;
    CHECK(sp_guard_call(ctx, &sp, big_job, NULL, 0, &out) == SP_ERR_NOMEM);
    out.max = 0;
    sp_guard_buf_free(&out);
}

static void failures(sp_context *ctx)
{
    sp_guard_buf out = {0};
    sp_guard_spec sp = spec(5, 256, 0);
    CHECK(sp_guard_call(ctx, &sp, fail_job, NULL, 0, &out) == SP_ERR_PARSE);
    CHECK_MSG(!strcmp(ctx->error, "thing.yaml:3:7: a located error"), "%s", ctx->error);

    CHECK(sp_guard_call(ctx, &sp, crash_job, NULL, 0, &out) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx->error, "thing.yaml: the test library crashed on this file"),
              "%s", ctx->error);
    /* the worker dies of the signal itself, also in sanitizer builds (whose
     * handlers would report, symbolize and exit 1 first) */
    CHECK_MSG(strstr(ctx->error, "(signal 11"), "%s", ctx->error);

    sp_guard_spec cpu = spec(0.5, 256, 120); /* a wall limit that a loaded machine cannot hit first */
    double t0 = now();
    CHECK(sp_guard_call(ctx, &cpu, spin_job, NULL, 0, &out) == SP_ERR_RANGE);
    CHECK_MSG(strstr(ctx->error, "more than 0.5 s of CPU time") &&
              strstr(ctx->error, "yaml_cpu_s"), "%s", ctx->error);
    CHECK_MSG(now() - t0 < 60, "CPU limit took %g s", now() - t0);

    sp_guard_spec wall = spec(5, 256, 0.5);
    t0 = now();
    CHECK(sp_guard_call(ctx, &wall, block_job, NULL, 0, &out) == SP_ERR_RANGE);
    CHECK_MSG(strstr(ctx->error, "wall-clock"), "%s", ctx->error);
    CHECK_MSG(now() - t0 < 60, "wall limit took %g s", now() - t0);

    sp_guard_spec mem = spec(60, 64, 120);
    CHECK(sp_guard_call(ctx, &mem, hog_job, NULL, 0, &out) == SP_ERR_NOMEM);
    CHECK_MSG(strstr(ctx->error, "more than 64 MiB") && strstr(ctx->error, "yaml_memory_mb"),
              "%s", ctx->error);
    sp_guard_buf_free(&out);
}

/* Limits are checked where they are set: a value no conversion could hold
 * (RLIMIT_CPU, the wall-clock poll, byte counts) is refused by name. */
TEST(limit_values)
{
    sp_context c;
    sp_context_init(&c);
    c.quiet = 1;
    CHECK(sp_limits_set(&c, &c.limits, "model_cpu_s", "120") == SP_OK);
    CHECK(sp_limit(&c.limits, &c.limits.model_cpu_s) == 120);
    CHECK(sp_limits_set(&c, &c.limits, "model_cpu_s", "1e30") == SP_ERR_INVALID);
    CHECK_MSG(strstr(c.error, "model_cpu_s") && strstr(c.error, "at most 1e+06"), "%s",
              c.error);
    CHECK(sp_limit(&c.limits, &c.limits.model_cpu_s) == 120); /* unchanged */
    CHECK(sp_limits_set(&c, &c.limits, "point_count", "1e13") == SP_ERR_INVALID);
    CHECK(sp_limits_set(&c, &c.limits, "yaml_memory_mb", "0") == SP_ERR_INVALID);
    CHECK(sp_limits_set(&c, &c.limits, "yaml_cpu_s", "nan") == SP_ERR_INVALID);
    CHECK(sp_limits_set(&c, &c.limits, "model_cpus", "3") == SP_ERR_INVALID);
    CHECK_MSG(strstr(c.error, "did you mean 'model_cpu_s'"), "%s", c.error);
}

TEST(fresh_worker_per_call)
{
    sp_context ctx;
    sp_context_init(&ctx);
    answers(&ctx);
    failures(&ctx);
}

TEST(kept_worker_survives_its_deaths)
{
    sp_context ctx;
    sp_context_init(&ctx);
    CHECK(sp_guard_keep(&ctx) == SP_OK);
    answers(&ctx);
    failures(&ctx); /* each failure ends the worker: the next call starts one */
    answers(&ctx);
    sp_guard_buf out = {0};
    sp_guard_spec sp = spec(5, 256, 0);
    for (int i = 0; i < 200; i++) /* one worker, many calls */
        CHECK(sp_guard_call(&ctx, &sp, echo_job, "xy", 2, &out) == SP_OK && out.len == 2);
    sp_guard_buf_free(&out);
    sp_guard_release(&ctx);
    sp_guard_release(&ctx); /* twice: harmless */
}

int main(void)
{
    RUN(limit_values);
    RUN(fresh_worker_per_call);
    RUN(kept_worker_survives_its_deaths);
    return sp_test_summary();
}
