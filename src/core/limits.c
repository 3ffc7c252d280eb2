/*
 * limits.c -- the limits on untrusted input (sp_limits) and their keys for
 * --limit KEY=VALUE.  Defaults and reasons: docs/robustness.md "Limits".
 */
#include "scanplane.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *key;
    size_t offset;
    double def;
    double max; /* so that every conversion (to rlim_t, size_t, ms) is exact */
    const char *what;
} limit_key;

static const limit_key KEYS[] = {
    {"model_cpu_s", offsetof(sp_limits, model_cpu_s), 30.0, 1e6,
     "CPU seconds to import one model file"},
    {"model_memory_mb", offsetof(sp_limits, model_memory_mb), 4096.0, 1e9,
     "MiB one model import may allocate"},
    {"yaml_cpu_s", offsetof(sp_limits, yaml_cpu_s), 10.0, 1e6,
     "CPU seconds to parse one YAML/JSON file"},
    {"yaml_memory_mb", offsetof(sp_limits, yaml_memory_mb), 1024.0, 1e9,
     "MiB one YAML/JSON parse may allocate"},
    {"yaml_file_mb", offsetof(sp_limits, yaml_file_mb), 64.0, 1e6,
     "largest YAML/JSON file, MiB"},
    {"point_line_mb", offsetof(sp_limits, point_line_mb), 64.0, 1e6,
     "longest point-file line, MiB"},
    {"point_count", offsetof(sp_limits, point_count), 2e7, 1e12,
     "most points in one point file"},
};
#define NKEYS (sizeof KEYS / sizeof KEYS[0])

void sp_limits_default(sp_limits *l)
{
    for (size_t i = 0; i < NKEYS; i++)
        *(double *)((char *)l + KEYS[i].offset) = KEYS[i].def;
}

double sp_limit(const sp_limits *l, const double *field)
{
    size_t off = (size_t)((const char *)field - (const char *)l);
    for (size_t i = 0; i < NKEYS; i++)
        if (KEYS[i].offset == off)
            return *field > 0 ? *field : KEYS[i].def;
    return *field;
}

/* Edit distance for "did you mean" (keys are short). */
static int distance(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    int d[64][64];
    for (int i = 0; i <= la; i++)
        d[i][0] = i;
    for (int j = 0; j <= lb; j++)
        d[0][j] = j;
    for (int i = 1; i <= la; i++)
        for (int j = 1; j <= lb; j++) {
            int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            int e = d[i - 1][j] + 1, f = d[i][j - 1] + 1;
            d[i][j] = c < e ? (c < f ? c : f) : (e < f ? e : f);
        }
    return d[la][lb];
}

sp_status sp_limits_set(sp_context *ctx, sp_limits *l, const char *key, const char *value)
{
    for (size_t i = 0; i < NKEYS; i++) {
        if (strcmp(KEYS[i].key, key))
            continue;
        char *end;
        errno = 0;
        double v = strtod(value, &end);
        if (end == value || *end || errno == ERANGE || !isfinite(v) || !(v > 0))
            return sp_fail(ctx, SP_ERR_INVALID, "limit %s (%s) must be a positive number, "
                           "not '%s'", key, KEYS[i].what, value);
        if (v > KEYS[i].max)
            return sp_fail(ctx, SP_ERR_INVALID, "limit %s (%s) must be at most %g, not '%s'",
                           key, KEYS[i].what, KEYS[i].max, value);
        *(double *)((char *)l + KEYS[i].offset) = v;
        return SP_OK;
    }
    size_t best = 0;
    for (size_t i = 1; i < NKEYS; i++)
        if (distance(key, KEYS[i].key) < distance(key, KEYS[best].key))
            best = i;
    if (distance(key, KEYS[best].key) <= 3)
        return sp_fail(ctx, SP_ERR_INVALID, "unknown limit '%s' (did you mean '%s'?)", key,
                       KEYS[best].key);
    return sp_fail(ctx, SP_ERR_INVALID,
                   "unknown limit '%s' (known: model_cpu_s, model_memory_mb, yaml_cpu_s, "
                   "yaml_memory_mb, yaml_file_mb, point_line_mb, point_count)", key);
}
