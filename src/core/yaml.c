/*
 * yaml.c -- libfyaml helpers with located error messages, and the only
 * place where libfyaml parses a file: sp_yaml_load, behind the guard.
 */
#include "core/yaml.h"
#include "core/guard.h"
#include "core/suggest.h"
#include "core/textcheck.h"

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

/* ---- loading: checked bytes, a guarded probe, then the parse ----------

   libfyaml 0.7.12 crashes in its parser cleanup on some small inputs and
   loops forever on a '%' directive line holding a non-UTF-8 byte.  So a
   file is read whole and bounded (yaml_file_mb), its characters are held to
   what YAML allows (valid UTF-8, no NUL, no control characters: the known
   crashes and the loop need such bytes), and then it is parsed twice:
   first in the guarded worker (src/core/guard.h, limits yaml_cpu_s and
   yaml_memory_mb), which builds the document, walks every node with every
   accessor this code base uses and destroys it; only if that ended well is
   the same buffer parsed again here, with the same code and configuration
   (libfyaml is deterministic).  A parse error found by the worker comes
   back as its located message and the document is never built here. */

/* The first error libfyaml collected, as "path:line:col: message" (its
 * diagnostics count lines and columns from 1 already). */
static void parse_error_text(const char *path, struct fy_diag *diag, char *msg, size_t n)
{
    void *it = NULL;
    struct fy_diag_error *e = diag ? fy_diag_errors_iterate(diag, &it) : NULL;
    if (e)
        snprintf(msg, n, "%s:%d:%d: YAML syntax error: %s", path, e->line, e->column,
                 e->msg ? e->msg : "unknown");
    else
        snprintf(msg, n, "%s: YAML syntax error", path);
}

/* Parse text[0..len) (a malloc'd copy owned by the document from here on).
 * 0 and *doc, or -1 with the message in msg. */
static int parse_buffer(const char *path, char *text, size_t len, struct fy_document **doc,
                        char *msg, size_t n)
{
    struct fy_diag_cfg dcfg;
    fy_diag_cfg_default(&dcfg);
    dcfg.fp = NULL;
    dcfg.colorize = false;
    struct fy_diag *diag = fy_diag_create(&dcfg);
    if (!diag) {
        free(text);
        snprintf(msg, n, "%s: out of memory for the YAML parser", path);
        return -1;
    }
    fy_diag_set_collect_errors(diag, true);
    struct fy_parse_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.flags = FYPCF_QUIET | FYPCF_COLLECT_DIAG;
    cfg.diag = diag;
    cfg.userdata = text; /* the input, for sp_yaml_scalar's quoted scalars */
    /* the document takes the buffer (freed with it, or by the parser when
     * building fails) */
    *doc = fy_document_build_from_malloc_string(&cfg, text, len);
    int bad = !*doc || fy_diag_got_error(diag);
    if (bad) {
        parse_error_text(path, diag, msg, n);
        if (*doc)
            fy_document_destroy(*doc);
        *doc = NULL;
    }
    fy_diag_destroy(diag);
    return bad ? -1 : 0;
}

/* Every node through every accessor the loaders use (the probe's walk). */
static void touch_node(struct fy_node *n)
{
    if (!n)
        return;
    size_t len;
    (void)fy_node_get_style(n);
    (void)fy_node_get_tag(n, &len);
    (void)fy_node_get_anchor(n);
    int line, col;
    if (fy_node_is_scalar(n) || fy_node_is_alias(n)) {
        (void)fy_node_get_scalar(n, &len);
        (void)fy_node_get_scalar0(n);
        sp_yaml_where(n, &line, &col);
    } else if (fy_node_is_mapping(n)) {
        int count = fy_node_mapping_item_count(n);
        for (int i = 0; i < count; i++)
            (void)fy_node_mapping_get_by_index(n, i);
        void *it = NULL;
        struct fy_node_pair *p;
        while ((p = fy_node_mapping_iterate(n, &it))) {
            touch_node(fy_node_pair_key(p));
            touch_node(fy_node_pair_value(p));
        }
        sp_yaml_where(n, &line, &col);
    } else if (fy_node_is_sequence(n)) {
        int count = fy_node_sequence_item_count(n);
        for (int i = 0; i < count; i++)
            (void)fy_node_sequence_get_by_index(n, i);
        void *it = NULL;
        struct fy_node *v;
        while ((v = fy_node_sequence_iterate(n, &it)))
            touch_node(v);
        sp_yaml_where(n, &line, &col);
    }
}

/* The probe job: in = path NUL text. */
static int yaml_probe_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t ms)
{
    const char *path = in;
    size_t plen = strnlen(path, n);
    if (plen == n)
        return snprintf(msg, ms, "YAML probe: malformed request"), 1;
    size_t len = n - plen - 1;
    char *text = malloc(len + 1);
    if (!text)
        return snprintf(msg, ms, "%s: out of memory", path), 1;
    memcpy(text, path + plen + 1, len);
    text[len] = '\0';
    struct fy_document *doc;
    if (parse_buffer(path, text, len, &doc, msg, ms))
        return 1;
    touch_node(fy_document_root(doc));
    fy_document_destroy(doc);
    return 0;
}

/* What scanplane's files never need and the loaders do not handle: an
 * alias, a tag, a key that is not a plain value.  Refused, located. */
static sp_status check_simple(sp_context *ctx, const char *path, struct fy_node *n)
{
    if (!n)
        return SP_OK;
    size_t len = 0;
    if (fy_node_is_alias(n))
        return sp_yaml_fail(ctx, SP_ERR_UNSUPPORTED, path, n,
                            "YAML aliases (*name) are not supported in scanplane files");
    if (fy_node_get_tag(n, &len) && len)
        return sp_yaml_fail(ctx, SP_ERR_UNSUPPORTED, path, n,
                            "YAML tags (!name) are not supported in scanplane files");
    void *it = NULL;
    if (fy_node_is_mapping(n)) {
        struct fy_node_pair *p;
        while ((p = fy_node_mapping_iterate(n, &it))) {
            struct fy_node *k = fy_node_pair_key(p);
            if (k && !fy_node_is_scalar(k))
                return sp_yaml_fail(ctx, SP_ERR_PARSE, path, k,
                                    "a key must be a single word, not a list or a mapping");
            sp_status s = check_simple(ctx, path, k);
            if (!s)
                s = check_simple(ctx, path, fy_node_pair_value(p));
            if (s)
                return s;
        }
    } else if (fy_node_is_sequence(n)) {
        struct fy_node *v;
        while ((v = fy_node_sequence_iterate(n, &it))) {
            sp_status s = check_simple(ctx, path, v);
            if (s)
                return s;
        }
    }
    return SP_OK;
}

/* Only blanks and comments: nothing to parse. */
static int blank_text(const char *t, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (t[i] == '#') {
            while (i < n && t[i] != '\n')
                i++;
        } else if (t[i] != ' ' && t[i] != '\t' && t[i] != '\r' && t[i] != '\n') {
            return i == 0 && n >= 3 && !memcmp(t, "\xEF\xBB\xBF", 3) ? blank_text(t + 3, n - 3)
                                                                   : 0;
        }
    }
    return 1;
}

static sp_status probe(sp_context *ctx, const char *path, const char *text, size_t len)
{
    size_t plen = strlen(path);
    char *req = malloc(plen + 1 + len);
    if (!req)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    memcpy(req, path, plen + 1);
    memcpy(req + plen + 1, text, len);
    sp_guard_spec spec = {"the YAML parser (libfyaml)", path,
                          sp_limit(&ctx->limits, &ctx->limits.yaml_cpu_s),
                          sp_limit(&ctx->limits, &ctx->limits.yaml_memory_mb), "yaml_cpu_s",
                          "yaml_memory_mb", 0};
    sp_guard_buf out = {NULL, 0, 0, 4096};
    sp_status s = sp_guard_call(ctx, &spec, yaml_probe_job, req, plen + 1 + len, &out);
    sp_guard_buf_free(&out);
    free(req);
    return s;
}

sp_status sp_yaml_load(sp_context *ctx, const char *path, struct fy_document **doc)
{
    *doc = NULL;
    char *text;
    size_t len;
    double mb = sp_limit(&ctx->limits, &ctx->limits.yaml_file_mb);
    sp_status s = sp_read_file(ctx, path, (size_t)(mb * 1048576.0), "yaml_file_mb",
                               SP_TEXT_YAML, "YAML/JSON file", &text, &len);
    if (s)
        return s;
    if (blank_text(text, len)) {
        free(text);
        return sp_fail(ctx, SP_ERR_PARSE, "%s: the file is empty (%s)", path,
                       len ? "only blanks and comments" : "0 bytes");
    }
    if ((s = probe(ctx, path, text, len))) {
        free(text);
        return s;
    }
    char msg[SP_ERROR_MAX];
    if (parse_buffer(path, text, len, doc, msg, sizeof msg))
        return sp_fail(ctx, SP_ERR_PARSE, "%s", msg);
    if ((s = check_simple(ctx, path, fy_document_root(*doc)))) {
        fy_document_destroy(*doc);
        *doc = NULL;
    }
    return s;
}

/* Whether c is YAML white space (inside a line), or a line break. */
static int is_white(char c) { return c == ' ' || c == '\t'; }
static int is_break(char c) { return c == '\n' || c == '\r'; }

/* A text being built in a caller's buffer; full: it did not fit. */
typedef struct text_out {
    char *buf;
    size_t size, at;
    size_t raw_white; /* trailing white taken from the input as it stands */
    int full;
} text_out;

static void put(text_out *o, char c, int raw_white)
{
    if (o->at + 1 >= o->size) {
        o->full = 1;
        return;
    }
    o->buf[o->at++] = c;
    o->raw_white = raw_white ? o->raw_white + 1 : 0;
}

/* Code point u as UTF-8 (the parser has checked the escape). */
static void put_utf8(text_out *o, unsigned long u)
{
    if (u < 0x80) {
        put(o, (char)u, 0);
    } else if (u < 0x800) {
        put(o, (char)(0xC0 | u >> 6), 0);
        put(o, (char)(0x80 | (u & 0x3F)), 0);
    } else if (u < 0x10000) {
        put(o, (char)(0xE0 | u >> 12), 0);
        put(o, (char)(0x80 | ((u >> 6) & 0x3F)), 0);
        put(o, (char)(0x80 | (u & 0x3F)), 0);
    } else {
        put(o, (char)(0xF0 | u >> 18), 0);
        put(o, (char)(0x80 | ((u >> 12) & 0x3F)), 0);
        put(o, (char)(0x80 | ((u >> 6) & 0x3F)), 0);
        put(o, (char)(0x80 | (u & 0x3F)), 0);
    }
}

/* Past the line break at raw[i] and the empty lines after it (white only),
 * and the white that starts the next line; the count of empty lines. */
static size_t skip_breaks(const char *raw, size_t n, size_t *i)
{
    size_t empty = 0;
    for (;;) {
        *i += raw[*i] == '\r' && *i + 1 < n && raw[*i + 1] == '\n' ? 2 : 1;
        while (*i < n && is_white(raw[*i]))
            (*i)++;
        if (*i >= n || !is_break(raw[*i]))
            return empty;
        empty++;
    }
}

/* The escape after a backslash at raw[*i] (double quotes; YAML 1.2, 5.7);
 * *i moves past it. */
static void put_escape(text_out *o, const char *raw, size_t n, size_t *i)
{
    static const char ESC[] = {'0', 'a', 'b', 't', '\t', 'n', 'v',
                               'f', 'r', 'e', ' ', '"', '/', '\\'};
    static const char VAL[] = {'\0', '\a', '\b', '\t', '\t', '\n', '\v',
                               '\f', '\r', '\x1b', ' ', '"', '/', '\\'};
    char e = raw[(*i)++];
    for (size_t k = 0; k < sizeof ESC; k++)
        if (ESC[k] == e) {
            put(o, VAL[k], 0);
            return;
        }
    int digits = e == 'x' ? 2 : e == 'u' ? 4 : e == 'U' ? 8 : 0;
    unsigned long u = e == 'N' ? 0x85 : e == '_' ? 0xA0 : e == 'L' ? 0x2028 : 0x2029;
    if (digits) {
        u = 0;
        for (int d = 0; d < digits && *i < n; d++, (*i)++) {
            char h = raw[*i];
            u = 16 * u + (unsigned long)(h <= '9' ? h - '0' : (h | 0x20) - 'a' + 10);
        }
    }
    put_utf8(o, u);
}

/* The content of a quoted scalar, raw[0..n) between its quotes, as YAML
 * 1.2 reads it (7.3.1, 7.3.2, 6.5): in single quotes '' is a quote; in
 * double quotes a backslash starts an escape, and a backslash before a line
 * break joins the lines; an unescaped line break folds, with the white
 * space around it, to one space, or to k line feeds when k empty lines
 * follow it.  0, or -1 when it does not fit in size bytes. */
static int unquote(const char *raw, size_t n, int dq, char *buf, size_t size, size_t *len)
{
    text_out o = {buf, size, 0, 0, 0};
    for (size_t i = 0; i < n && !o.full;) {
        char c = raw[i];
        if (!dq && c == '\'' && i + 1 < n && raw[i + 1] == '\'') {
            put(&o, '\'', 0);
            i += 2;
        } else if (dq && c == '\\' && i + 1 < n && is_break(raw[i + 1])) {
            i++;
            size_t empty = skip_breaks(raw, n, &i); /* joined: no space */
            for (size_t k = 0; k < empty; k++)
                put(&o, '\n', 0);
        } else if (dq && c == '\\' && i + 1 < n) {
            i++;
            put_escape(&o, raw, n, &i);
        } else if (is_break(c)) {
            o.at -= o.raw_white; /* white before a break goes */
            o.raw_white = 0;
            size_t empty = skip_breaks(raw, n, &i);
            for (size_t k = 0; k < (empty ? empty : 1); k++)
                put(&o, empty ? '\n' : ' ', 0);
        } else {
            put(&o, c, is_white(c));
            i++;
        }
    }
    if (o.full || size == 0)
        return -1;
    buf[o.at] = '\0';
    *len = o.at;
    return 0;
}

/* Whether the quoted scalar raw[0..n) is one that libfyaml 0.7.12 leaks
 * memory formatting: a single-quoted one with '' escapes, or one of either
 * style that spans lines (found by fuzzing: runs of '' and mixes of CR, LF
 * and blanks; docs/robustness.md).  Those are read by unquote instead. */
static int read_here(const char *raw, size_t n, int dq)
{
    for (size_t i = 0; i < n; i++)
        if (is_break(raw[i]) || (!dq && raw[i] == '\'' && i + 1 < n && raw[i + 1] == '\''))
            return 1;
    return 0;
}

const char *sp_yaml_scalar(struct fy_node *n, char *buf, size_t size, size_t *len)
{
    *len = 0;
    if (!n || !fy_node_is_scalar(n))
        return NULL;
    struct fy_token *t = fy_node_get_scalar_token(n);
    const struct fy_parse_cfg *cfg = fy_document_get_cfg(fy_node_document(n));
    const char *input = cfg ? cfg->userdata : NULL;
    const struct fy_mark *a = t ? fy_token_start_mark(t) : NULL;
    const struct fy_mark *b = t ? fy_token_end_mark(t) : NULL;
    enum fy_node_style st = fy_node_get_style(n);
    int quoted = st == FYNS_SINGLE_QUOTED || st == FYNS_DOUBLE_QUOTED;
    if (quoted && input && a && b && b->input_pos >= a->input_pos) {
        const char *raw = input + a->input_pos;
        size_t rn = b->input_pos - a->input_pos;
        int dq = st == FYNS_DOUBLE_QUOTED;
        if (read_here(raw, rn, dq))
            return unquote(raw, rn, dq, buf, size, len) ? NULL : buf;
    }
    return fy_node_get_scalar(n, len);
}

struct fy_node *sp_yaml_lookup(struct fy_node *map, const char *key)
{
    if (!map || !fy_node_is_mapping(map))
        return NULL;
    size_t klen = strlen(key);
    void *it = NULL;
    struct fy_node_pair *p;
    while ((p = fy_node_mapping_iterate(map, &it))) {
        char buf[256];
        size_t len = 0;
        const char *t = sp_yaml_scalar(fy_node_pair_key(p), buf, sizeof buf, &len);
        if (t && len == klen && !memcmp(t, key, len))
            return fy_node_pair_value(p);
    }
    return NULL;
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
    const char *s = sp_yaml_scalar(n, buf, size, &len);
    if (!s || len + 1 > size)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'%s' value is too long", what);
    memmove(buf, s, len);
    buf[len] = '\0';
    return SP_OK;
}

sp_status sp_yaml_plain(sp_context *ctx, const char *path, struct fy_node *n,
                        const char *what, const char *type)
{
    if (!n || !fy_node_is_scalar(n))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n, "'%s' must be %s", what, type);
    enum fy_node_style st = fy_node_get_style(n);
    if (st == FYNS_PLAIN)
        return SP_OK;
    char buf[64];
    size_t len = 0;
    const char *t = sp_yaml_scalar(n, buf, sizeof buf, &len);
    return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                        "'%s' must be %s, not the %s \"%.*s%s\" (write it without quotes)",
                        what, type,
                        st == FYNS_SINGLE_QUOTED || st == FYNS_DOUBLE_QUOTED ? "quoted string"
                                                                             : "text block",
                        (int)(len < 40 ? len : 40), t ? t : "", len > 40 ? "..." : "");
}

sp_status sp_yaml_double(sp_context *ctx, const char *path, struct fy_node *n,
                         const char *what, double *out)
{
    char buf[128];
    sp_status s = sp_yaml_plain(ctx, path, n, what, "a number");
    if (!s)
        s = sp_yaml_text(ctx, path, n, what, buf, sizeof buf);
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
    sp_status s = sp_yaml_plain(ctx, path, n, what, "an integer");
    if (!s)
        s = sp_yaml_text(ctx, path, n, what, buf, sizeof buf);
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
    size_t len = 0;
    const char *s = sp_yaml_scalar(fy_node_pair_key(p), buf, size, &len);
    if (!s || len + 1 > size) {
        buf[0] = '\0';
        return buf;
    }
    memmove(buf, s, len);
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
