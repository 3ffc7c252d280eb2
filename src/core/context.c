/*
 * context.c -- status strings, the context struct, errors and progress.
 */
#include "scanplane.h"

#include <stdarg.h>
#include <string.h>
#include <unistd.h>

const char *sp_strerror(sp_status s)
{
    switch (s) {
    case SP_OK: return "success";
    case SP_ERR_NOMEM: return "out of memory";
    case SP_ERR_IO: return "input/output error";
    case SP_ERR_PARSE: return "malformed input";
    case SP_ERR_INVALID: return "invalid value";
    case SP_ERR_RANGE: return "value out of range";
    case SP_ERR_UNSUPPORTED: return "unsupported";
    case SP_ERR_INTERNAL: return "internal error";
    }
    return "unknown status";
}

void sp_context_init(sp_context *ctx)
{
    memset(ctx, 0, sizeof *ctx);
    ctx->backend = SP_BACKEND_FAST;
    sp_limits_default(&ctx->limits);
}

sp_status sp_fail(sp_context *ctx, sp_status s, const char *fmt, ...)
{
    if (ctx) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(ctx->error, sizeof ctx->error, fmt, ap);
        va_end(ap);
    }
    return s;
}

void sp_warn(const sp_context *ctx, const char *fmt, ...)
{
    if (ctx && ctx->quiet)
        return;
    va_list ap;
    va_start(ap, fmt);
    fputs("scanplane: warning: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

void sp_progress(const sp_context *ctx, const char *stage, double fraction)
{
    if (ctx && ctx->progress && !ctx->quiet)
        ctx->progress(ctx->progress_user, stage, fraction);
}

int sp_context_threads(const sp_context *ctx)
{
    if (ctx && ctx->threads > 0)
        return ctx->threads;
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

const char *sp_version(void) { return SP_VERSION_STRING; }
