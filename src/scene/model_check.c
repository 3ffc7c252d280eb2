/*
 * model_check.c -- what a model file must satisfy before Assimp sees it
 * (sp_model_precheck, model_import.h; docs/robustness.md "Models").
 *
 * Cheap checks that turn the known ways of hurting Assimp into located
 * errors, before the guarded import (which stays the defence against the
 * unknown ones):
 *   - a regular, non-empty file;
 *   - text formats (OBJ, OFF, ASCII PLY and STL, Collada, glTF JSON, text
 *     .x, ...): no NUL byte; valid UTF-8 where the format's specification
 *     says UTF-8 (glTF, the XML formats); UTF-16 files (with a byte-order
 *     mark) are left to Assimp, which converts them;
 *   - PLY: a complete header (an `end_header` line within the first MiB:
 *     without it Assimp 5.2 reads forever), known property types, and
 *     element counts whose smallest possible encoding fits in the bytes
 *     after the header (a 170-byte header claiming 10^9 vertices made
 *     Assimp allocate past 10 GB);
 *   - OFF: vertex and face counts against the file size likewise (a vertex
 *     line takes at least 6 bytes, "x y z\n"; a face at least 4, "1 i\n").
 */
#include "core/textcheck.h"
#include "scene/model_import.h"

#include <ctype.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#define HEAD_MAX (1u << 20) /* the part of the file the header checks read */
#define PLY_MAX_ELEMENTS 1024
#define PLY_MAX_PROPERTIES 4096
#define COUNT_MAX 0xFFFFFFFFull /* Assimp counts are 32-bit */

typedef enum { FMT_OTHER, FMT_PLY, FMT_OFF, FMT_TEXT } model_format;

static const char *ext_of(const char *path)
{
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    return dot && (!slash || dot > slash) ? dot + 1 : "";
}

/* Text formats by extension (the binary ones have signatures of their own
 * and are left to the guarded import).  Returns the text checks: formats
 * whose specification says UTF-8 (JSON glTF, the XML ones) must be valid
 * UTF-8; the legacy formats (OBJ, OFF, PLY, STL, X, ASE...) only must have
 * no NUL byte, since real files carry Latin-1 names and comments that
 * Assimp reads as opaque bytes. */
static int text_checks(const char *e)
{
    static const char *const UTF8[] = {"gltf", "dae", "x3d", "amf", "xml", "irr", "irrmesh",
                                       "ogex", NULL};
    static const char *const LEGACY[] = {"obj", "off", "ply", "stl", "x", "ase", "ac",
                                         "nff", "smd", "md5mesh", "md5anim", NULL};
    for (int i = 0; UTF8[i]; i++)
        if (!strcasecmp(e, UTF8[i]))
            return SP_TEXT_NO_NUL | SP_TEXT_UTF8;
    for (int i = 0; LEGACY[i]; i++)
        if (!strcasecmp(e, LEGACY[i]))
            return SP_TEXT_NO_NUL;
    return 0;
}

/* A UTF-16 byte-order mark: Assimp converts such files to UTF-8 itself. */
static int utf16_bom(const char *head, size_t n)
{
    return n >= 2 && (((unsigned char)head[0] == 0xFF && (unsigned char)head[1] == 0xFE) ||
                      ((unsigned char)head[0] == 0xFE && (unsigned char)head[1] == 0xFF));
}

/* [ST][C][N][4][n]OFF: the OFF header keyword and its variants. */
static int off_keyword(const char *t, size_t n)
{
    size_t i = 0;
    if (n >= 2 && t[0] == 'S' && t[1] == 'T')
        i = 2;
    while (i < n && strchr("CN4n", t[i]))
        i++;
    return n - i == 3 && !memcmp(t + i, "OFF", 3);
}

static model_format detect(const char *head, size_t n, const char *path, uint64_t size)
{
    const char *e = ext_of(path);
    /* Assimp's PLY importer takes a .ply file whose first three bytes are
     * "ply" in any case, whatever follows on that line (a first line of
     * "ply" and garbage without end_header kept it busy for minutes), and
     * a file of any name beginning with the line "ply" */
    int magic = n >= 3 && !strncasecmp(head, "ply", 3);
    if (magic && (!strcasecmp(e, "ply") || (n >= 4 && (head[3] == '\n' || head[3] == '\r'))))
        return FMT_PLY;
    size_t i = 0, j;
    while (i < n && isspace((unsigned char)head[i]))
        i++;
    for (j = i; j < n && !isspace((unsigned char)head[j]); j++)
        ;
    if (utf16_bom(head, n))
        return FMT_OTHER;
    if (off_keyword(head + i, j - i) || !strcasecmp(e, "off"))
        return FMT_OFF;
    if (!strcasecmp(e, "stl")) {
        /* binary STL: 80-byte header, u32 count, 50 bytes per triangle */
        uint32_t count = 0;
        if (n >= 84)
            memcpy(&count, head + 80, 4);
        if (n >= 84 && 84ull + 50ull * count == size)
            return FMT_OTHER;
        return n >= 5 && !memcmp(head, "solid", 5) ? FMT_TEXT : FMT_OTHER;
    }
    if (!strcasecmp(e, "x"))
        return n >= 16 && !memcmp(head + 8, "txt ", 4) ? FMT_TEXT : FMT_OTHER;
    return text_checks(e) && !utf16_bom(head, n) ? FMT_TEXT : FMT_OTHER;
}

/* Feed the file from the start through the text check. */
static sp_status scan_text(sp_context *ctx, const char *path, FILE *f, int flags)
{
    sp_text_check tc;
    sp_text_check_init(&tc, flags);
    unsigned char buf[65536];
    rewind(f);
    for (;;) {
        errno = 0;
        size_t got = fread(buf, 1, sizeof buf, f);
        if (sp_text_check_feed(&tc, buf, got))
            return sp_text_check_fail(ctx, &tc, path, "text model file");
        if (got < sizeof buf) {
            if (ferror(f))
                return sp_fail(ctx, SP_ERR_IO, "%s: read error: %s", path,
                               strerror(errno ? errno : EIO));
            break;
        }
    }
    if (sp_text_check_end(&tc))
        return sp_text_check_fail(ctx, &tc, path, "text model file");
    return SP_OK;
}

/* ---- PLY -------------------------------------------------------------- */

/* Bytes of a PLY scalar type, 0 if unknown. */
static int ply_type_size(const char *t)
{
    static const struct { const char *name; int size; } T[] = {
        {"char", 1},  {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},
        {"ushort", 2}, {"int16", 2}, {"uint16", 2}, {"int", 4},     {"uint", 4},
        {"int32", 4}, {"uint32", 4}, {"float", 4},  {"float32", 4}, {"double", 8},
        {"float64", 8}};
    for (size_t i = 0; i < sizeof T / sizeof T[0]; i++)
        if (!strcmp(t, T[i].name))
            return T[i].size;
    return 0;
}

typedef struct {
    const char *path;
    sp_context *ctx;
    int line;
    int ascii;
    int nelem;
    char name[PLY_MAX_ELEMENTS][32];
    uint64_t count[PLY_MAX_ELEMENTS];
    uint64_t min_bytes[PLY_MAX_ELEMENTS]; /* smallest encoding of one element */
    int nprops;
} ply_header;

static sp_status ply_fail(ply_header *h, const char *fmt, const char *arg)
{
    char why[256];
    snprintf(why, sizeof why, fmt, arg);
    return sp_fail(h->ctx, SP_ERR_PARSE, "%s:%d: %s", h->path, h->line, why);
}

/* One header line, split into at most 6 words. */
static sp_status ply_line(ply_header *h, char **w, int nw, int *done)
{
    if (!strcmp(w[0], "end_header")) {
        *done = 1;
        return SP_OK;
    }
    if (!strcmp(w[0], "format")) {
        if (nw < 2)
            return ply_fail(h, "%s", "PLY 'format' needs ascii or binary_*_endian");
        h->ascii = !strcmp(w[1], "ascii");
        if (!h->ascii && strcmp(w[1], "binary_little_endian") &&
            strcmp(w[1], "binary_big_endian"))
            return ply_fail(h, "unknown PLY format '%s'", w[1]);
        return SP_OK;
    }
    if (!strcmp(w[0], "element")) {
        char *end;
        if (nw < 3 || !isdigit((unsigned char)w[2][0]))
            return ply_fail(h, "%s", "PLY 'element' needs a name and a count");
        errno = 0;
        unsigned long long c = strtoull(w[2], &end, 10);
        if (*end || errno || c > COUNT_MAX)
            return ply_fail(h, "PLY element count '%.40s' is not a count below 2^32", w[2]);
        if (h->nelem >= PLY_MAX_ELEMENTS)
            return ply_fail(h, "%s", "more than 1024 PLY elements");
        snprintf(h->name[h->nelem], sizeof h->name[0], "%s", w[1]);
        h->count[h->nelem] = c;
        h->min_bytes[h->nelem] = 0;
        h->nelem++;
        return SP_OK;
    }
    if (!strcmp(w[0], "property")) {
        if (h->nelem == 0)
            return ply_fail(h, "%s", "PLY 'property' before any 'element'");
        if (++h->nprops > PLY_MAX_PROPERTIES)
            return ply_fail(h, "%s", "more than 4096 PLY properties");
        int list = nw >= 2 && !strcmp(w[1], "list");
        const char *type = list ? (nw >= 3 ? w[2] : "") : (nw >= 2 ? w[1] : "");
        int size = ply_type_size(type);
        if (!size || (list && (nw < 5 || !ply_type_size(w[3]))))
            return ply_fail(h, "unknown or missing PLY property type '%.40s'",
                            list && size ? (nw >= 4 ? w[3] : "") : type);
        /* ascii: a number and a separator; binary: the value, or a list's count */
        h->min_bytes[h->nelem - 1] += h->ascii ? 2u : (unsigned)size;
        return SP_OK;
    }
    return SP_OK; /* comment, obj_info, and what Assimp skips */
}

static sp_status ply_header_parse(ply_header *h, const char *head, size_t n, size_t *body_at)
{
    size_t at = 0;
    int done = 0;
    while (!done) {
        const char *nl = memchr(head + at, '\n', n - at);
        if (!nl)
            return ply_fail(h, "%s", "the PLY header has no 'end_header' line (in the first "
                            "MiB of the file): the file is cut short or not PLY");
        h->line++;
        char line[512];
        size_t len = (size_t)(nl - head - at);
        snprintf(line, sizeof line, "%.*s", (int)(len < sizeof line ? len : sizeof line - 1),
                 head + at);
        at += len + 1;
        char *w[6], *save = NULL;
        int nw = 0;
        for (char *t = strtok_r(line, " \t\r", &save); t && nw < 6;
             t = strtok_r(NULL, " \t\r", &save))
            w[nw++] = t;
        if (h->line == 1 || nw == 0)
            continue; /* "ply" */
        sp_status s = ply_line(h, w, nw, &done);
        if (s)
            return s;
    }
    *body_at = at;
    return SP_OK;
}

static sp_status check_ply(sp_context *ctx, const char *path, FILE *f, const char *head,
                           size_t n, uint64_t size)
{
    ply_header *h = calloc(1, sizeof *h);
    if (!h)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    h->path = path;
    h->ctx = ctx;
    size_t body_at = 0;
    sp_text_check tc;
    sp_status s = ply_header_parse(h, head, n, &body_at);
    if (!s) {
        /* the header itself must be clean text */
        sp_text_check_init(&tc, SP_TEXT_NO_NUL);
        if (sp_text_check_feed(&tc, (const unsigned char *)head, body_at))
            s = sp_text_check_fail(ctx, &tc, path, "PLY header");
    }
    uint64_t body = size - body_at, need = 0;
    for (int e = 0; !s && e < h->nelem; e++) {
        /* elements without properties take no bytes, so no size can bound
         * their count: Assimp 5.2.5 then spends minutes on 10^9 of them */
        if (h->count[e] > 0 && h->min_bytes[e] == 0) {
            char why[300];
            snprintf(why, sizeof why,
                     "the PLY header declares %llu '%s' elements but no property for them "
                     "(a misspelt 'property' line?)",
                     (unsigned long long)h->count[e], h->name[e]);
            s = sp_fail(ctx, SP_ERR_PARSE, "%s: %s", path, why);
            break;
        }
        uint64_t m = h->count[e] * h->min_bytes[e]; /* < 2^32 * 2^15 */
        need += m;
        if (need > body + (h->ascii ? 1 : 0)) {
            char why[400];
            snprintf(why, sizeof why,
                     "the PLY header says %llu '%s' elements (at least %llu bytes in all), but "
                     "only %llu bytes follow the header: the counts are wrong or the file is "
                     "cut short", (unsigned long long)h->count[e], h->name[e],
                     (unsigned long long)need, (unsigned long long)body);
            s = sp_fail(ctx, SP_ERR_PARSE, "%s: %s", path, why);
        }
    }
    int ascii = h->ascii;
    free(h);
    if (!s && ascii)
        s = scan_text(ctx, path, f, SP_TEXT_NO_NUL);
    return s;
}

/* ---- OFF -------------------------------------------------------------- */

/* Next whitespace-separated token at or after *at (skipping # comments);
 * its start, or NULL at the end of the head. */
static const char *next_token(const char *head, size_t n, size_t *at, size_t *len, int *line)
{
    size_t i = *at;
    for (;;) {
        while (i < n && isspace((unsigned char)head[i]))
            *line += head[i++] == '\n';
        if (i < n && head[i] == '#') {
            while (i < n && head[i] != '\n')
                i++;
            continue;
        }
        break;
    }
    if (i >= n)
        return NULL;
    size_t j = i;
    while (j < n && !isspace((unsigned char)head[j]))
        j++;
    *at = j;
    *len = j - i;
    return head + i;
}

/* The face lines: after the header line (header_line), skip nv vertex
 * lines, then each of nf face lines starts with its index count k >= 1
 * followed by k indices below nv (Assimp drops a k = 0 face but keeps its
 * slot, which later crashes its post-processing). */
static sp_status check_off_faces(sp_context *ctx, const char *path, FILE *f, int header_line,
                                 unsigned long long nv, unsigned long long nf)
{
    rewind(f);
    static _Thread_local char line[65536];
    unsigned long long seen = 0;
    int ln = 0;
    while (seen < nv + nf && fgets(line, sizeof line, f)) {
        ln++;
        char *p = line;
        while (isspace((unsigned char)*p))
            p++;
        if (ln <= header_line || !*p || *p == '#')
            continue;
        if (seen++ < nv)
            continue;
        char *end;
        long k = strtol(p, &end, 10);
        if (end == p)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: OFF face %llu: expected its vertex count",
                           path, ln, seen - nv);
        if (k < 1)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: OFF face %llu has %ld vertices (at least "
                           "1 is needed)", path, ln, seen - nv, k);
        for (long i = 0; i < k; i++) {
            p = end;
            unsigned long long v = strtoull(p, &end, 10);
            if (end == p)
                return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: OFF face %llu lists %ld vertices but "
                               "gives only %ld indices", path, ln, seen - nv, k, i);
            if (v >= nv)
                return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: OFF face %llu: vertex index %llu, "
                               "but there are %llu vertices", path, ln, seen - nv, v, nv);
        }
        if (!strchr(line, '\n') && !feof(f))
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: OFF face line longer than %zu bytes", path,
                           ln, sizeof line - 1);
    }
    return SP_OK;
}

static sp_status check_off(sp_context *ctx, const char *path, FILE *f, const char *head,
                           size_t n, uint64_t size)
{
    size_t at = 0, len = 0;
    int line = 1;
    const char *t = next_token(head, n, &at, &len, &line);
    int dimension = t && len >= 4 && t[len - 4] == 'n' && off_keyword(t, len);
    if (t && off_keyword(t, len))
        t = next_token(head, n, &at, &len, &line);
    if (dimension && t)
        t = next_token(head, n, &at, &len, &line);
    unsigned long long c[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
        char num[32];
        if (!t || len >= sizeof num || !isdigit((unsigned char)t[0]))
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: the OFF header needs the vertex and face "
                           "counts", path, line);
        snprintf(num, sizeof num, "%.*s", (int)len, t);
        char *end;
        errno = 0;
        c[k] = strtoull(num, &end, 10);
        if (*end || errno || c[k] > COUNT_MAX)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: OFF %s count '%s' is not a count below "
                           "2^32", path, line, k ? "face" : "vertex", num);
        if (k == 0)
            t = next_token(head, n, &at, &len, &line);
    }
    uint64_t body = size - at, need = 6 * c[0] + 4 * c[1];
    if (need > body + 1)
        return sp_fail(ctx, SP_ERR_PARSE,
                       "%s:%d: the OFF header says %llu vertices and %llu faces (at least %llu "
                       "bytes), but only %llu bytes follow: the counts are wrong or the file is "
                       "cut short", path, line, c[0], c[1], (unsigned long long)need,
                       (unsigned long long)body);
    sp_status s = scan_text(ctx, path, f, SP_TEXT_NO_NUL);
    return s ? s : check_off_faces(ctx, path, f, line, c[0], c[1]);
}

/* ---- entry ------------------------------------------------------------ */

sp_status sp_model_precheck(sp_context *ctx, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot open model file: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) || !S_ISREG(st.st_mode)) {
        fclose(f);
        return sp_fail(ctx, SP_ERR_IO, "%s: not a regular file (a model must be a file)", path);
    }
    uint64_t size = (uint64_t)st.st_size;
    if (size == 0) {
        fclose(f);
        return sp_fail(ctx, SP_ERR_PARSE, "%s: the model file is empty", path);
    }
    size_t want = size < HEAD_MAX ? (size_t)size : HEAD_MAX;
    char *head = malloc(want + 1);
    if (!head) {
        fclose(f);
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    }
    errno = 0;
    size_t n = fread(head, 1, want, f);
    sp_status s = SP_OK;
    if (n < want)
        s = sp_fail(ctx, SP_ERR_IO, "%s: read error: %s", path,
                    ferror(f) && errno ? strerror(errno) : "the file shrank while being read");
    head[n] = '\0';
    switch (s ? FMT_OTHER : detect(head, n, path, size)) {
    case FMT_PLY: s = check_ply(ctx, path, f, head, n, size); break;
    case FMT_OFF: s = check_off(ctx, path, f, head, n, size); break;
    case FMT_TEXT: s = scan_text(ctx, path, f, text_checks(ext_of(path)) | SP_TEXT_NO_NUL); break;
    default: break;
    }
    free(head);
    fclose(f);
    return s;
}
