/*
 * yaml.c -- libfyaml helpers with located error messages.
 */
#include "core/yaml.h"
#include "core/suggest.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

int sp_parse_double(const char *s, double *out)
{
    char *end;
    if (!s || !*s)
        return 0;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

int sp_parse_long(const char *s, long *out)
{
    char *end;
    if (!s || !*s)
        return 0;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        return 0;
    *out = v;
    return 1;
}

/* The first error libfyaml collected, as "path:line:col: message". */
static sp_status report_parse_error(sp_context *ctx, const char *path,
                                    struct fy_diag *diag)
{
    void *it = NULL;
    struct fy_diag_error *e = diag ? fy_diag_errors_iterate(diag, &it) : NULL;
    if (e)
        return sp_fail(ctx, SP_ERR_PARSE, "%s:%d:%d: YAML syntax error: %s",
                       path, e->line + 1, e->column + 1,
                       e->msg ? e->msg : "unknown");
    return sp_fail(ctx, SP_ERR_PARSE, "%s: YAML syntax error", path);
}

sp_status sp_yaml_load(sp_context *ctx, const char *path,
                       struct fy_document **doc)
{
    *doc = NULL;
    FILE *probe = fopen(path, "rb");
    if (!probe)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot open: %s", path,
                       strerror(errno));
    fclose(probe);

    struct fy_diag_cfg dcfg;
    fy_diag_cfg_default(&dcfg);
    dcfg.fp = NULL;
    dcfg.colorize = false;
    struct fy_diag *diag = fy_diag_create(&dcfg);
    if (diag)
        fy_diag_set_collect_errors(diag, true);

    struct fy_parse_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.flags = FYPCF_QUIET | FYPCF_COLLECT_DIAG;
    cfg.diag = diag;
    *doc = fy_document_build_from_file(&cfg, path);
    sp_status s = SP_OK;
    if (!*doc || fy_diag_got_error(diag)) {
        s = report_parse_error(ctx, path, diag);
        if (*doc)
            fy_document_destroy(*doc);
        *doc = NULL;
    }
    fy_diag_destroy(diag);
    return s;
}

void sp_yaml_where(struct fy_node *n, int *line, int *col)
{
    *line = 0;
    *col = 0;
    while (n) {
        if (fy_node_is_scalar(n) || fy_node_is_alias(n)) {
            struct fy_token *t = fy_node_get_scalar_token(n);
            const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
            if (m) {
                *line = m->line + 1;
                *col = m->column + 1;
            }
            return;
        }
        void *it = NULL;
        if (fy_node_is_mapping(n)) {
            struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
            n = p ? fy_node_pair_key(p) : NULL;
        } else if (fy_node_is_sequence(n)) {
            n = fy_node_sequence_iterate(n, &it);
        } else {
            return;
        }
    }
}

sp_status sp_yaml_fail(sp_context *ctx, sp_status s, const char *path,
                       struct fy_node *n, const char *fmt, ...)
{
    char msg[SP_ERROR_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    int line, col;
    sp_yaml_where(n, &line, &col);
    if (line > 0)
        return sp_fail(ctx, s, "%s:%d:%d: %s", path, line, col, msg);
    return sp_fail(ctx, s, "%s: %s", path, msg);
}

sp_status sp_yaml_text(sp_context *ctx, const char *path, struct fy_node *n,
                       const char *what, char *buf, size_t size)
{
    if (!n || !fy_node_is_scalar(n))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'%s' must be a single value", what);
    size_t len = 0;
    const char *s = fy_node_get_scalar(n, &len);
    if (!s || len + 1 > size)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'%s' value is too long", what);
    memcpy(buf, s, len);
    buf[len] = '\0';
    return SP_OK;
}

sp_status sp_yaml_double(sp_context *ctx, const char *path, struct fy_node *n,
                         const char *what, double *out)
{
    char buf[128];
    sp_status s = sp_yaml_text(ctx, path, n, what, buf, sizeof buf);
    if (s)
        return s;
    if (!sp_parse_double(buf, out))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'%s' must be a finite number, not '%s'", what, buf);
    return SP_OK;
}

sp_status sp_yaml_int(sp_context *ctx, const char *path, struct fy_node *n,
                      const char *what, long lo, long hi, long *out)
{
    char buf[128];
    sp_status s = sp_yaml_text(ctx, path, n, what, buf, sizeof buf);
    if (s)
        return s;
    if (!sp_parse_long(buf, out))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'%s' must be an integer, not '%s'", what, buf);
    if (*out < lo || *out > hi)
        return sp_yaml_fail(ctx, SP_ERR_RANGE, path, n,
                            "'%s' must lie in [%ld, %ld], not %ld", what, lo,
                            hi, *out);
    return SP_OK;
}

sp_status sp_yaml_doubles(sp_context *ctx, const char *path, struct fy_node *n,
                          const char *what, int count, double *out)
{
    if (!n || !fy_node_is_sequence(n) || fy_node_sequence_item_count(n) != count)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'%s' must be a list of %d numbers", what, count);
    void *it = NULL;
    for (int i = 0; i < count; i++) {
        struct fy_node *v = fy_node_sequence_iterate(n, &it);
        sp_status s = sp_yaml_double(ctx, path, v, what, &out[i]);
        if (s)
            return s;
    }
    return SP_OK;
}

const char *sp_yaml_key(struct fy_node_pair *p, char *buf, size_t size)
{
    struct fy_node *k = fy_node_pair_key(p);
    size_t len = 0;
    const char *s = (k && fy_node_is_scalar(k)) ? fy_node_get_scalar(k, &len) : NULL;
    if (!s || len + 1 > size) {
        buf[0] = '\0';
        return buf;
    }
    memcpy(buf, s, len);
    buf[len] = '\0';
    return buf;
}

/* "did you mean 'x'?; " or "" for the message's parenthesis. */
static void hint_of(const char *word, const char *const *allowed, char *buf, size_t size)
{
    const char *s = sp_suggest(word, allowed, NULL);
    if (s)
        snprintf(buf, size, "did you mean '%s'?; ", s);
    else
        buf[0] = '\0';
}

sp_status sp_yaml_check_keys(sp_context *ctx, const char *path,
                             struct fy_node *map, const char *what,
                             const char *const *allowed)
{
    void *it = NULL;
    struct fy_node_pair *p;
    char key[128], hint[192], list[640];
    while (map && (p = fy_node_mapping_iterate(map, &it))) {
        struct fy_node *k = fy_node_pair_key(p);
        if (!k || !fy_node_is_scalar(k))
            return sp_yaml_fail(ctx, SP_ERR_PARSE, path, k ? k : map,
                                "a key in %s is not a plain name", what);
        sp_yaml_key(p, key, sizeof key);
        int ok = 0;
        for (int i = 0; allowed[i] && !ok; i++)
            ok = !strcmp(key, allowed[i]);
        if (ok)
            continue;
        hint_of(key, allowed, hint, sizeof hint);
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, k,
                            "unknown key '%s' in %s (%sexpected one of: %s)", key, what,
                            hint, sp_join_words(allowed, list, sizeof list));
    }
    return SP_OK;
}

sp_status sp_yaml_unknown_value(sp_context *ctx, const char *path,
                                struct fy_node *n, const char *what,
                                const char *value, const char *const *allowed)
{
    char hint[192], list[640];
    hint_of(value, allowed, hint, sizeof hint);
    return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n, "unknown %s '%s' (%sone of: %s)", what,
                        value, hint, sp_join_words(allowed, list, sizeof list));
}
