/*
 * fuzz_common.h -- what the libFuzzer harnesses share (docs/robustness.md
 * "Fuzzing"): one quiet context with a kept guarded worker and small
 * limits (so that a hostile input costs the fuzzer seconds, not minutes),
 * and a private scratch folder for the files the readers take by path.
 *
 * A harness passes when the reader returns, whatever it returns; a crash,
 * a sanitizer report, a leak, a hang past -timeout or an assertion of a
 * round-trip property is a finding.
 */
#ifndef SP_FUZZ_COMMON_H
#define SP_FUZZ_COMMON_H

#include "scanplane.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static inline sp_context *fz_ctx(void)
{
    static sp_context ctx;
    static int ready;
    if (!ready) {
        sp_context_init(&ctx);
        ctx.quiet = 1;
        ctx.threads = 1;
        sp_limits_set(&ctx, &ctx.limits, "model_cpu_s", "2");
        sp_limits_set(&ctx, &ctx.limits, "model_memory_mb", "512");
        sp_limits_set(&ctx, &ctx.limits, "yaml_cpu_s", "2");
        sp_limits_set(&ctx, &ctx.limits, "yaml_memory_mb", "256");
        sp_limits_set(&ctx, &ctx.limits, "yaml_file_mb", "1");
        sp_limits_set(&ctx, &ctx.limits, "point_line_mb", "1");
        sp_limits_set(&ctx, &ctx.limits, "point_count", "100000");
        if (sp_guard_keep(&ctx) != SP_OK)
            abort();
        ready = 1;
    }
    ctx.error[0] = '\0';
    return &ctx;
}

/* A scratch folder of this process, created once. */
static inline const char *fz_dir(void)
{
    static char dir[256];
    if (!dir[0]) {
        /* memory-backed where there is one: writing (and the atomic
         * writer's fsync) on a disk would dominate each run */
        const char *t = getenv("SP_FUZZ_TMP");
        if (!t || !*t)
            t = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        snprintf(dir, sizeof dir, "%s/scanplane-fuzz-XXXXXX", t);
        if (!mkdtemp(dir))
            abort();
    }
    return dir;
}

/* Write bytes to <scratch>/<name>; the path in a static buffer. */
static inline const char *fz_file(const char *name, const uint8_t *data, size_t size)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", fz_dir(), name);
    FILE *f = fopen(path, "wb");
    if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f))
        abort();
    return path;
}

#define FZ_ASSERT(c)                                                              \
    do {                                                                          \
        if (!(c)) {                                                               \
            fprintf(stderr, "fuzz property failed: %s (%s:%d)\n", #c, __FILE__,    \
                    __LINE__);                                                    \
            abort();                                                              \
        }                                                                         \
    } while (0)

#endif
