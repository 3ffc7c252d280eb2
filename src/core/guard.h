/*
 * guard.h -- untrusted input through third-party parsers, in a child
 * process under CPU-time and memory limits (docs/robustness.md).
 *
 * Assimp and libfyaml can crash, loop forever or allocate without bound on
 * hostile files, and neither can be stopped from inside the process.  So a
 * call that hands untrusted bytes to them runs as a *job* in a forked
 * worker process: the job's result comes back through a socket as plain
 * bytes (never pointers), and a crash, a hang or runaway memory in the
 * worker becomes an ordinary sp_status with a message naming the file.
 *
 *   parent                                worker (fork of the parent)
 *   sp_guard_call(job, in) --request-->   RLIMIT_CPU = used + cpu_s
 *     poll: wall clock, worker RSS         RLIMIT_AS  = size + memory
 *   <--response (rc, bytes, message)--     job(in, out, msg)
 *
 * By default every call forks a fresh worker and ends it (about a
 * millisecond); sp_guard_keep() keeps one worker for the context instead
 * (fuzzers, many files).  The job runs in a copy of the caller's address
 * space, so it may use any function of the program; it must not rely on
 * anything it changes surviving the call.
 *
 * The rule for the rest of the code base: every call into Assimp or
 * libfyaml on bytes from a file goes through a job here (today:
 * sp_model_import in src/scene/model_import.c and sp_yaml_load in
 * src/core/yaml.c).
 */
#ifndef SP_CORE_GUARD_H
#define SP_CORE_GUARD_H

#include "scanplane.h"

/* A growable byte buffer for a job's result; `max` (0: none) caps it. */
typedef struct sp_guard_buf {
    unsigned char *data;
    size_t len, cap, max;
} sp_guard_buf;

/* Append n bytes; 0 on success, -1 when out of memory or past max. */
int sp_guard_buf_put(sp_guard_buf *b, const void *p, size_t n);
void sp_guard_buf_free(sp_guard_buf *b);

/* A job: reads in[0..n), appends its result to *out.  Returns 0, or
 * nonzero with a complete user-facing message (naming the file, and the
 * line where it can) in msg[0..msg_size).  Runs in the worker process. */
typedef int (*sp_guard_job)(const void *in, size_t n, sp_guard_buf *out, char *msg,
                            size_t msg_size);

/* What the job's limits are called in messages and settings. */
typedef struct sp_guard_spec {
    const char *library;  /* "the model importer (Assimp)", for messages  */
    const char *path;     /* the input file, for messages                */
    double cpu_s;         /* CPU seconds for this call (> 0)             */
    double memory_mb;     /* MiB the worker may add to its size (> 0)    */
    const char *cpu_key;  /* the sp_limits key that sets cpu_s           */
    const char *mem_key;  /* the sp_limits key that sets memory_mb       */
    double wall_s;        /* wall-clock limit; <= 0: 4 cpu_s + 10 s (a
                             worker blocked without using CPU)           */
} sp_guard_spec;

/*
 * Run job(in, n) in the guarded worker.  On success *out holds the job's
 * result (out->max, when set, caps it; *out owned by the caller, free with
 * sp_guard_buf_free, also after a failure).  Failures:
 *   the job's own error    its message verbatim, SP_ERR_PARSE
 *   crash / signal         "PATH: LIBRARY crashed on this file (...)", SP_ERR_PARSE
 *   CPU or wall limit      names the limit and its key, SP_ERR_RANGE
 *   memory limit           names the limit and its key, SP_ERR_NOMEM
 *   no worker (fork)       SP_ERR_IO
 */
sp_status sp_guard_call(sp_context *ctx, const sp_guard_spec *spec, sp_guard_job job,
                        const void *in, size_t n, sp_guard_buf *out);

#endif
