/*
 * pointcloud.c -- point clouds as models (`representation: points`): the
 * vertices of a file, with an amplitude factor per point from the file's
 * intensity or colour channel (docs/scene.md, "Point clouds").
 *
 * Readers of our own for the formats point clouds come in, since Assimp
 * reads no XYZ, drops PLY properties it does not know (`intensity`) and
 * refuses meshes without faces:
 *   PLY  ascii, binary_little_endian, binary_big_endian; the `vertex`
 *        element's x, y, z and, where present, `intensity` (or
 *        `scalar_intensity`) and `red`, `green`, `blue`; other elements and
 *        properties (faces, normals) are skipped;
 *   XYZ  one point per line, "x y z", "x y z i", "x y z r g b" or
 *        "x y z i r g b" (the same count on every line), separated by
 *        spaces, tabs or commas; '#' and '//' start comments;
 *   OBJ  its `v x y z [w]` and `v x y z r g b` (vertex colour) lines; all
 *        other lines are ignored.
 * Any other format goes through the guarded Assimp import (model_import.h)
 * and gives the vertices of all its meshes, with their first colour set.
 *
 * Amplitude factor (an optical amplitude, the square root of an intensity,
 * as for shaded surfaces: a = I^(1/2)):
 *   intensity channel: I = i / max(i) over the cloud (values must be >= 0);
 *   colour channel (when there is no intensity): each of R, G, B scaled to
 *     [0, 1] (8-bit and 16-bit integers by 255 and 65535, floating values
 *     as they are unless one exceeds 1, then by 255 or the largest), taken
 *     as sRGB and decoded to linear light, I = 0.2126 R + 0.7152 G +
 *     0.0722 B (Rec. 709 luminance);
 *   neither: NULL (every point 1).
 * Every reader bounds what it allocates by the file's size and the
 * `point_count` limit, and reports file:line (text) or the byte offset
 * (binary) of what is wrong.
 */
#include "scene/model_import.h"
#include "scene/scene_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* What a reader collects: xyz, and optional intensity or colour. */
typedef struct {
    int n, cap;
    double *xyz;       /* 3 n                                        */
    double *chan;      /* n intensities or 3 n colours, or NULL      */
    int nchan;         /* 0, 1 (intensity) or 3 (R, G, B)            */
    double chan_scale; /* full scale of an integer colour type, or 0 */
} cloud;

static void cloud_free(cloud *c)
{
    free(c->xyz);
    free(c->chan);
    memset(c, 0, sizeof *c);
}

/* Room for `need` points (need <= the limit already checked). */
static int cloud_reserve(cloud *c, int need)
{
    if (need <= c->cap)
        return 1;
    int cap = c->cap ? c->cap : 1024;
    while (cap < need)
        cap = cap > INT32_MAX / 2 ? need : 2 * cap;
    double *x = realloc(c->xyz, (size_t)cap * 3 * sizeof *x);
    if (!x)
        return 0;
    c->xyz = x;
    if (c->nchan) {
        double *ch = realloc(c->chan, (size_t)cap * (size_t)c->nchan * sizeof *ch);
        if (!ch)
            return 0;
        c->chan = ch;
    }
    c->cap = cap;
    return 1;
}

static long max_points(const sp_context *ctx)
{
    double lim = sp_limit(&ctx->limits, &ctx->limits.point_count);
    return lim > INT32_MAX - 1 ? INT32_MAX - 1 : (long)lim;
}

static const char *ext_of(const char *path)
{
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    return dot && (!slash || dot > slash) ? dot + 1 : "";
}

/* The whole file in memory (NUL-terminated), bounded by the limits: a
 * point takes at least 6 bytes as text ("0 0 0\n") and 12 as binary. */
static sp_status slurp(sp_context *ctx, const char *path, char **buf, size_t *len)
{
    *buf = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot open model file: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) || !S_ISREG(st.st_mode)) {
        fclose(f);
        return sp_fail(ctx, SP_ERR_IO, "%s: not a regular file", path);
    }
    double most = 64.0 * (double)max_points(ctx) + 65536.0;
    if ((double)st.st_size > most) {
        fclose(f);
        return sp_fail(ctx, SP_ERR_RANGE,
                       "%s: %.0f bytes is more than a point cloud within the point_count "
                       "limit (%ld points) can take", path, (double)st.st_size, max_points(ctx));
    }
    *buf = malloc((size_t)st.st_size + 1);
    if (!*buf) {
        fclose(f);
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    }
    *len = fread(*buf, 1, (size_t)st.st_size, f);
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(*buf);
        *buf = NULL;
        return sp_fail(ctx, SP_ERR_IO, "%s: read error", path);
    }
    (*buf)[*len] = '\0';
    return SP_OK;
}

/* ---------------------------------------------------------------- */
/* Text helpers                                                      */
/* ---------------------------------------------------------------- */

/* Split line [p, end) into at most max numbers; separators: blanks and
 * commas.  Returns the count, or -1 (with *bad the offending token) when
 * a token is not a finite number. */
static int numbers(const char *p, const char *end, double *out, int max, const char **bad)
{
    int n = 0;
    while (p < end) {
        while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r'))
            p++;
        if (p >= end)
            break;
        char tok[64];
        size_t k = 0;
        const char *start = p;
        while (p < end && !(*p == ' ' || *p == '\t' || *p == ',' || *p == '\r')) {
            if (k + 1 < sizeof tok)
                tok[k++] = *p;
            p++;
        }
        tok[k] = '\0';
        char *e;
        errno = 0;
        double v = strtod(tok, &e);
        if (e == tok || *e || !isfinite(v) || (size_t)(p - start) >= sizeof tok) {
            *bad = start;
            return -1;
        }
        if (n >= max)
            return max + 1;
        out[n++] = v;
    }
    return n;
}

static sp_status add_point(sp_context *ctx, const char *path, cloud *c, const double *xyz,
                           const double *ch)
{
    if (c->n >= max_points(ctx))
        return sp_fail(ctx, SP_ERR_RANGE, "%s: more than %ld points (the point_count limit)",
                       path, max_points(ctx));
    if (!cloud_reserve(c, c->n + 1))
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    memcpy(c->xyz + 3 * (size_t)c->n, xyz, 3 * sizeof *xyz);
    if (c->nchan)
        memcpy(c->chan + (size_t)c->nchan * (size_t)c->n, ch, (size_t)c->nchan * sizeof *ch);
    c->n++;
    return SP_OK;
}

/* ---------------------------------------------------------------- */
/* XYZ                                                               */
/* ---------------------------------------------------------------- */

/* Text must not hold a NUL byte: the token readers would stop at it and
 * read "1 0\0 5" as "1 0".  The error names the line. */
static sp_status text_nul_check(sp_context *ctx, const char *path, const char *buf,
                                size_t from, size_t len, long first_line)
{
    const char *nul = memchr(buf + from, '\0', len - from);
    if (!nul)
        return SP_OK;
    long line = first_line;
    for (const char *q = buf + from; q < nul; q++)
        line += *q == '\n';
    return sp_fail(ctx, SP_ERR_PARSE, "%s:%ld: NUL byte in a text file (not a text file?)",
                   path, line);
}

static sp_status read_xyz(sp_context *ctx, const char *path, const char *buf, size_t len,
                          cloud *c)
{
    if (text_nul_check(ctx, path, buf, 0, len, 1))
        return SP_ERR_PARSE;
    int columns = -1, line = 0;
    const char *p = buf, *end = buf + len;
    while (p < end) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        if (!eol)
            eol = end;
        line++;
        const char *cut = p;
        while (cut < eol && *cut != '#' && !(*cut == '/' && cut + 1 < eol && cut[1] == '/'))
            cut++;
        double v[8];
        const char *bad = NULL;
        int n = numbers(p, cut, v, 7, &bad);
        if (n < 0)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: '%.*s' is not a finite number", path,
                           line, (int)strcspn(bad, " \t,\r\n"), bad);
        if (n > 0) {
            if (n != 3 && n != 4 && n != 6 && n != 7)
                return sp_fail(ctx, SP_ERR_PARSE,
                               "%s:%d: %d values; an XYZ point is x y z, x y z i, x y z r g b "
                               "or x y z i r g b", path, line, n);
            if (columns < 0) {
                columns = n;
                c->nchan = n == 3 ? 0 : n == 6 ? 3 : 1; /* intensity first where given */
            } else if (n != columns) {
                return sp_fail(ctx, SP_ERR_PARSE,
                               "%s:%d: %d values, but the first point had %d", path, line, n,
                               columns);
            }
            sp_status s = add_point(ctx, path, c, v, v + 3);
            if (s)
                return s;
        }
        p = eol + 1;
    }
    return SP_OK;
}

/* ---------------------------------------------------------------- */
/* OBJ                                                               */
/* ---------------------------------------------------------------- */

static sp_status read_obj(sp_context *ctx, const char *path, const char *buf, size_t len,
                          cloud *c)
{
    if (text_nul_check(ctx, path, buf, 0, len, 1))
        return SP_ERR_PARSE;
    int line = 0, columns = -1;
    const char *p = buf, *end = buf + len;
    while (p < end) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        if (!eol)
            eol = end;
        line++;
        const char *q = p;
        while (q < eol && (*q == ' ' || *q == '\t'))
            q++;
        if (eol - q >= 2 && q[0] == 'v' && (q[1] == ' ' || q[1] == '\t')) {
            double v[8];
            const char *bad = NULL;
            const char *cut = memchr(q, '#', (size_t)(eol - q));
            int n = numbers(q + 2, cut ? cut : eol, v, 7, &bad);
            if (n < 0)
                return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: '%.*s' is not a finite number", path,
                               line, (int)strcspn(bad, " \t,\r\n"), bad);
            if (n != 3 && n != 4 && n != 6)
                return sp_fail(ctx, SP_ERR_PARSE,
                               "%s:%d: a vertex is 'v x y z', 'v x y z w' or 'v x y z r g b', "
                               "not %d values", path, line, n);
            if (n == 4) { /* homogeneous w */
                if (!(v[3] != 0))
                    return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: vertex weight w is 0", path, line);
                v[0] /= v[3], v[1] /= v[3], v[2] /= v[3];
            }
            int has_color = n == 6;
            if (columns < 0) {
                columns = has_color;
                c->nchan = has_color ? 3 : 0;
            } else if (columns != has_color) {
                return sp_fail(ctx, SP_ERR_PARSE,
                               "%s:%d: vertex %s a colour, unlike the first vertex", path, line,
                               has_color ? "has" : "lacks");
            }
            sp_status s = add_point(ctx, path, c, v, v + 3);
            if (s)
                return s;
        }
        p = eol + 1;
    }
    return SP_OK;
}

/* ---------------------------------------------------------------- */
/* PLY                                                               */
/* ---------------------------------------------------------------- */

typedef enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 } ply_type;

static ply_type ply_type_of(const char *t)
{
    static const struct {
        const char *name;
        ply_type t;
    } names[] = {{"char", T_I8},    {"int8", T_I8},    {"uchar", T_U8},   {"uint8", T_U8},
                 {"short", T_I16},  {"int16", T_I16},  {"ushort", T_U16}, {"uint16", T_U16},
                 {"int", T_I32},    {"int32", T_I32},  {"uint", T_U32},   {"uint32", T_U32},
                 {"float", T_F32},  {"float32", T_F32}, {"double", T_F64}, {"float64", T_F64}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (!strcmp(t, names[i].name))
            return names[i].t;
    return T_NONE;
}

static int ply_size(ply_type t)
{
    static const int sz[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
    return sz[t];
}

/* Full scale of an integer colour type (0: a floating type). */
static double ply_full_scale(ply_type t)
{
    switch (t) {
    case T_U8: case T_I8: return 255.0;
    case T_U16: case T_I16: return 65535.0;
    case T_U32: case T_I32: return 4294967295.0;
    default: return 0.0;
    }
}

#define PLY_MAX_PROPS 256
#define PLY_MAX_ELEMENTS 64

typedef struct {
    char name[32];
    ply_type type, count_type; /* count_type != T_NONE: a list */
} ply_prop;

typedef struct {
    char name[32];
    long count;
    int nprops;
    ply_prop props[PLY_MAX_PROPS];
} ply_element;

typedef struct {
    int format; /* 0 ascii, 1 little endian, 2 big endian */
    int nelem;
    ply_element elem[PLY_MAX_ELEMENTS];
    size_t body; /* offset of the first byte after end_header's line */
    int body_line;
} ply_header;

/* One header line's words (at most 8). */
static int words(char *line, char **w, int max)
{
    int n = 0;
    for (char *t = strtok(line, " \t\r"); t && n < max; t = strtok(NULL, " \t\r"))
        w[n++] = t;
    return n;
}

static sp_status ply_header_line(sp_context *ctx, const char *path, int line, char **w, int n,
                                 ply_header *h)
{
    if (!strcmp(w[0], "format")) {
        if (n < 2 || (strcmp(w[1], "ascii") && strcmp(w[1], "binary_little_endian") &&
                      strcmp(w[1], "binary_big_endian")))
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: unknown PLY format '%s'", path, line,
                           n < 2 ? "" : w[1]);
        h->format = !strcmp(w[1], "ascii") ? 0 : !strcmp(w[1], "binary_little_endian") ? 1 : 2;
        return SP_OK;
    }
    if (!strcmp(w[0], "element")) {
        char *e;
        long cnt = n == 3 ? strtol(w[2], &e, 10) : -1;
        if (n != 3 || *e || cnt < 0)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: 'element NAME COUNT' expected", path, line);
        if (h->nelem >= PLY_MAX_ELEMENTS)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: more than %d elements", path, line,
                           PLY_MAX_ELEMENTS);
        ply_element *el = &h->elem[h->nelem++];
        snprintf(el->name, sizeof el->name, "%s", w[1]);
        el->count = cnt;
        el->nprops = 0;
        return SP_OK;
    }
    if (!strcmp(w[0], "property")) {
        if (h->nelem == 0)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: a property before any element", path, line);
        ply_element *el = &h->elem[h->nelem - 1];
        if (el->nprops >= PLY_MAX_PROPS)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: more than %d properties", path, line,
                           PLY_MAX_PROPS);
        ply_prop *pr = &el->props[el->nprops];
        int list = n == 5 && !strcmp(w[1], "list");
        if (!(list || n == 3))
            return sp_fail(ctx, SP_ERR_PARSE,
                           "%s:%d: 'property TYPE NAME' or 'property list CTYPE TYPE NAME' "
                           "expected", path, line);
        pr->count_type = list ? ply_type_of(w[2]) : T_NONE;
        pr->type = ply_type_of(w[list ? 3 : 1]);
        if (pr->type == T_NONE || (list && (pr->count_type == T_NONE ||
                                            pr->count_type == T_F32 || pr->count_type == T_F64)))
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: unknown PLY property type", path, line);
        snprintf(pr->name, sizeof pr->name, "%s", w[list ? 4 : 2]);
        el->nprops++;
        return SP_OK;
    }
    if (!strcmp(w[0], "comment") || !strcmp(w[0], "obj_info"))
        return SP_OK;
    return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: unknown PLY header line '%s'", path, line, w[0]);
}

static sp_status ply_read_header(sp_context *ctx, const char *path, const char *buf,
                                 size_t len, ply_header *h)
{
    memset(h, 0, sizeof *h);
    h->format = -1;
    if (len < 4 || memcmp(buf, "ply", 3) || (buf[3] != '\n' && buf[3] != '\r'))
        return sp_fail(ctx, SP_ERR_PARSE, "%s:1: not a PLY file (no 'ply' line)", path);
    size_t p = 0;
    for (int line = 1;; line++) {
        const char *eol = memchr(buf + p, '\n', len - p);
        if (!eol)
            return sp_fail(ctx, SP_ERR_PARSE, "%s: the PLY header has no end_header", path);
        size_t n = (size_t)(eol - (buf + p));
        char text[512];
        if (n >= sizeof text)
            return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: header line too long", path, line);
        memcpy(text, buf + p, n);
        text[n] = '\0';
        p += n + 1;
        char *w[8];
        int nw = words(text, w, 8);
        if (line == 1 || nw == 0)
            continue;
        if (!strcmp(w[0], "end_header")) {
            h->body = p;
            h->body_line = line + 1;
            break;
        }
        sp_status s = ply_header_line(ctx, path, line, w, nw, h);
        if (s)
            return s;
    }
    if (h->format < 0)
        return sp_fail(ctx, SP_ERR_PARSE, "%s: the PLY header has no format line", path);
    return SP_OK;
}

/* Where the vertex element's properties go: index into xyz (0..2), the
 * intensity (3), colours (4..6), or -1. */
static int ply_slot(const char *name)
{
    static const char *const names[] = {"x", "y", "z", "intensity", "red", "green", "blue"};
    for (int i = 0; i < 7; i++)
        if (!strcasecmp(name, names[i]))
            return i;
    if (!strcasecmp(name, "scalar_intensity"))
        return 3;
    return -1;
}

/* Binary reading with bounds: *pos advances; 0 when past the end. */
typedef struct {
    const unsigned char *b;
    size_t len, pos;
    int big;
} bin_reader;

static int bin_value(bin_reader *r, ply_type t, double *out)
{
    int sz = ply_size(t);
    if (r->pos + (size_t)sz > r->len)
        return 0;
    unsigned char v[8];
    for (int i = 0; i < sz; i++)
        v[i] = r->b[r->pos + (size_t)(r->big ? sz - 1 - i : i)]; /* to little endian */
    r->pos += (size_t)sz;
    uint64_t u = 0;
    for (int i = sz - 1; i >= 0; i--)
        u = (u << 8) | v[i];
    switch (t) {
    case T_I8: *out = (int8_t)u; break;
    case T_U8: *out = (uint8_t)u; break;
    case T_I16: *out = (int16_t)u; break;
    case T_U16: *out = (uint16_t)u; break;
    case T_I32: *out = (int32_t)u; break;
    case T_U32: *out = (uint32_t)u; break;
    case T_F32: {
        uint32_t w = (uint32_t)u;
        float f;
        memcpy(&f, &w, 4);
        *out = f;
        break;
    }
    default: {
        double d;
        memcpy(&d, &u, 8);
        *out = d;
    }
    }
    return 1;
}

/* Text reading: the next number of the body (skipping blanks and line
 * ends, counting lines); 0 at the end or for a bad token (*bad set). */
typedef struct {
    const char *p, *end;
    int line;      /* line of the reading position            */
    int last_line; /* line of the last token read: for errors */
    int bad;
} txt_reader;

static int txt_value(txt_reader *r, double *out)
{
    while (r->p < r->end && isspace((unsigned char)*r->p)) {
        if (*r->p == '\n')
            r->line++;
        r->p++;
    }
    if (r->p >= r->end)
        return 0;
    r->last_line = r->line;
    char tok[64];
    size_t k = 0;
    while (r->p < r->end && !isspace((unsigned char)*r->p)) {
        if (k + 1 < sizeof tok)
            tok[k++] = *r->p;
        else
            r->bad = 1;
        r->p++;
    }
    tok[k] = '\0';
    char *e;
    double v = strtod(tok, &e);
    if (e == tok || *e || !isfinite(v))
        r->bad = 1;
    *out = v;
    return !r->bad;
}

/* One value of property pr (lists: all their items, the values dropped). */
static int ply_value(const ply_header *h, bin_reader *br, txt_reader *tr, ply_type t,
                     double *out)
{
    return h->format == 0 ? txt_value(tr, out) : bin_value(br, t, out);
}

static int ply_skip_list(const ply_header *h, bin_reader *br, txt_reader *tr, const ply_prop *pr)
{
    double cnt, v;
    if (!ply_value(h, br, tr, pr->count_type, &cnt) || cnt < 0 || cnt > 1e7)
        return 0;
    for (long i = 0; i < (long)cnt; i++)
        if (!ply_value(h, br, tr, pr->type, &v))
            return 0;
    return 1;
}

static sp_status ply_fail_at(sp_context *ctx, const char *path, const ply_header *h,
                             const bin_reader *br, const txt_reader *tr, const char *what)
{
    if (h->format == 0)
        return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: %s", path, tr->last_line, what);
    return sp_fail(ctx, SP_ERR_PARSE, "%s: byte %zu: %s", path, br->pos, what);
}

static sp_status ply_vertices(sp_context *ctx, const char *path, const ply_element *el,
                              const ply_header *h, bin_reader *br, txt_reader *tr, cloud *c)
{
    int slot[PLY_MAX_PROPS], have[7] = {0};
    for (int k = 0; k < el->nprops; k++) {
        slot[k] = el->props[k].count_type == T_NONE ? ply_slot(el->props[k].name) : -1;
        if (slot[k] >= 0)
            have[slot[k]] = 1;
    }
    if (!have[0] || !have[1] || !have[2])
        return sp_fail(ctx, SP_ERR_PARSE, "%s: the PLY vertex element has no x, y, z", path);
    c->nchan = have[3] ? 1 : (have[4] && have[5] && have[6]) ? 3 : 0;
    for (int k = 0; k < el->nprops; k++)
        if (c->nchan == 3 && slot[k] == 4)
            c->chan_scale = ply_full_scale(el->props[k].type);
    if (!cloud_reserve(c, (int)el->count))
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    for (long i = 0; i < el->count; i++) {
        double v[7] = {0}, x;
        for (int k = 0; k < el->nprops; k++) {
            const ply_prop *pr = &el->props[k];
            int ok = pr->count_type != T_NONE ? ply_skip_list(h, br, tr, pr)
                                              : ply_value(h, br, tr, pr->type, &x);
            if (!ok)
                return ply_fail_at(ctx, path, h, br, tr,
                                   tr->bad ? "not a finite number"
                                           : "the file ends inside the vertex element");
            if (slot[k] >= 0)
                v[slot[k]] = x;
        }
        if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
            return ply_fail_at(ctx, path, h, br, tr, "a vertex has a non-finite coordinate");
        /* binary floats can hold NaN and infinities (text ones are refused
         * as they are read): they would become NaN amplitudes */
        if (!isfinite(v[3]) || !isfinite(v[4]) || !isfinite(v[5]) || !isfinite(v[6]))
            return ply_fail_at(ctx, path, h, br, tr,
                               "a vertex has a non-finite intensity or colour");
        sp_status s = add_point(ctx, path, c, v, c->nchan == 1 ? v + 3 : v + 4);
        if (s)
            return s;
    }
    return SP_OK;
}

static sp_status ply_skip_element(sp_context *ctx, const char *path, const ply_element *el,
                                  const ply_header *h, bin_reader *br, txt_reader *tr)
{
    double x;
    if (el->nprops == 0)
        return SP_OK; /* records of no bytes: a huge count must not loop (fuzz_mesh) */
    for (long i = 0; i < el->count; i++)
        for (int k = 0; k < el->nprops; k++) {
            const ply_prop *pr = &el->props[k];
            int ok = pr->count_type != T_NONE ? ply_skip_list(h, br, tr, pr)
                                              : ply_value(h, br, tr, pr->type, &x);
            if (!ok)
                return ply_fail_at(ctx, path, h, br, tr, "the file ends inside an element");
        }
    return SP_OK;
}

/* Smallest bytes one record of el can take (lists: their count only). */
static size_t ply_min_record(const ply_element *el, int ascii)
{
    size_t n = 0;
    for (int k = 0; k < el->nprops; k++)
        n += ascii ? 2 : (size_t)ply_size(el->props[k].count_type != T_NONE
                                              ? el->props[k].count_type
                                              : el->props[k].type);
    return n;
}

static sp_status read_ply(sp_context *ctx, const char *path, const char *buf, size_t len,
                          cloud *c, long *faces)
{
    ply_header h;
    sp_status s = ply_read_header(ctx, path, buf, len, &h);
    if (s)
        return s;
    if (h.format == 0 && text_nul_check(ctx, path, buf, h.body, len, h.body_line))
        return SP_ERR_PARSE;
    bin_reader br = {(const unsigned char *)buf, len, h.body, h.format == 2};
    txt_reader tr = {buf + h.body, buf + len, h.body_line, h.body_line, 0};
    *faces = 0;
    int seen_vertex = 0;
    size_t left = len - h.body;
    for (int e = 0; e < h.nelem; e++) {
        const ply_element *el = &h.elem[e];
        size_t rec = ply_min_record(el, h.format == 0);
        if (rec && (double)el->count * (double)rec > (double)left)
            return sp_fail(ctx, SP_ERR_PARSE,
                           "%s: element '%s' claims %ld records, more than the %zu bytes "
                           "after the header can hold", path, el->name, el->count, left);
        if (!strcmp(el->name, "face"))
            *faces = el->count;
        if (!strcmp(el->name, "vertex") && !seen_vertex) {
            if (el->count > max_points(ctx))
                return sp_fail(ctx, SP_ERR_RANGE,
                               "%s: %ld vertices, more than the point_count limit (%ld)", path,
                               el->count, max_points(ctx));
            seen_vertex = 1;
            if ((s = ply_vertices(ctx, path, el, &h, &br, &tr, c)))
                return s;
            continue;
        }
        if (seen_vertex)
            continue; /* nothing after the vertices is needed */
        if ((s = ply_skip_element(ctx, path, el, &h, &br, &tr)))
            return s;
    }
    if (!seen_vertex)
        return sp_fail(ctx, SP_ERR_PARSE, "%s: the PLY file has no vertex element", path);
    return SP_OK;
}

/* ---------------------------------------------------------------- */
/* Other formats, through the guarded Assimp import                  */
/* ---------------------------------------------------------------- */

static sp_status read_assimp(sp_context *ctx, const char *path, cloud *c)
{
    sp_import im;
    sp_status s = sp_model_import(ctx, path, 0, &im);
    if (s)
        return s;
    int colors = im.nmeshes > 0;
    for (int i = 0; i < im.nmeshes; i++)
        colors = colors && im.meshes[i].colors;
    c->nchan = colors ? 3 : 0;
    for (int i = 0; i < im.nmeshes && !s; i++)
        for (int v = 0; v < im.meshes[i].nverts && !s; v++) {
            double xyz[3], rgb[3] = {0, 0, 0};
            for (int k = 0; k < 3; k++) {
                xyz[k] = im.meshes[i].xyz[3 * v + k];
                if (colors)
                    rgb[k] = im.meshes[i].colors[4 * v + k];
            }
            s = add_point(ctx, path, c, xyz, rgb);
        }
    sp_import_free(&im);
    return s;
}

/* ---------------------------------------------------------------- */
/* Amplitudes                                                        */
/* ---------------------------------------------------------------- */

/* sRGB-encoded value in [0, 1] -> linear light (IEC 61966-2-1). */
static double srgb_to_linear(double c)
{
    c = c < 0 ? 0 : c > 1 ? 1 : c;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static sp_status amplitudes(sp_context *ctx, const char *path, const cloud *c, double **amp)
{
    *amp = NULL;
    if (!c->nchan || c->n == 0)
        return SP_OK;
    double top = 0;
    for (size_t i = 0; i < (size_t)c->n * (size_t)c->nchan; i++) {
        if (c->nchan == 1 && c->chan[i] < 0)
            return sp_fail(ctx, SP_ERR_INVALID, "%s: point %zu has a negative intensity (%g)",
                           path, i, c->chan[i]);
        top = fmax(top, c->chan[i]);
    }
    if (!(top > 0) && c->nchan == 1)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: every point has intensity 0", path);
    double scale = c->nchan == 1 ? top : c->chan_scale > 0 ? c->chan_scale
                                       : top <= 1 ? 1.0 : top <= 255 ? 255.0 : top;
    *amp = malloc((size_t)c->n * sizeof **amp);
    if (!*amp)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    for (int i = 0; i < c->n; i++) {
        double intensity;
        if (c->nchan == 1) {
            intensity = c->chan[i] / scale;
        } else {
            const double *rgb = c->chan + 3 * (size_t)i;
            intensity = 0.2126 * srgb_to_linear(rgb[0] / scale) +
                        0.7152 * srgb_to_linear(rgb[1] / scale) +
                        0.0722 * srgb_to_linear(rgb[2] / scale);
        }
        (*amp)[i] = sqrt(intensity);
    }
    return SP_OK;
}

/* The cloud as a mesh of vertices only (no polygons, no normals). */
static sp_status to_mesh(sp_context *ctx, const char *path, const cloud *c, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    out->vert = malloc((size_t)(c->n ? c->n : 1) * sizeof *out->vert);
    out->vnormal = calloc((size_t)(c->n ? c->n : 1), sizeof *out->vnormal); /* none: 0 0 0 */
    out->pnormal = calloc(1, sizeof *out->pnormal);
    out->poly_start = malloc(sizeof(int));
    out->poly_count = malloc(sizeof(int));
    out->index = malloc(sizeof(int));
    if (!out->vert || !out->vnormal || !out->pnormal || !out->poly_start || !out->poly_count ||
        !out->index) {
        sp_mesh_free(out);
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    }
    for (int i = 0; i < c->n; i++)
        out->vert[i] = (sp_vec3){c->xyz[3 * i], c->xyz[3 * i + 1], c->xyz[3 * i + 2]};
    out->nverts = c->n;
    return SP_OK;
}

sp_status sp_pointcloud_load(sp_context *ctx, const char *path, sp_mesh *out, double **amp)
{
    memset(out, 0, sizeof *out);
    *amp = NULL;
    const char *e = ext_of(path);
    int own = !strcasecmp(e, "ply") || !strcasecmp(e, "xyz") || !strcasecmp(e, "obj");
    cloud c;
    memset(&c, 0, sizeof c);
    sp_status s;
    if (own) {
        char *buf;
        size_t len;
        long faces = 0;
        if ((s = slurp(ctx, path, &buf, &len)))
            return s;
        s = !strcasecmp(e, "ply") ? read_ply(ctx, path, buf, len, &c, &faces)
            : !strcasecmp(e, "xyz") ? read_xyz(ctx, path, buf, len, &c)
                                    : read_obj(ctx, path, buf, len, &c);
        free(buf);
    } else {
        s = read_assimp(ctx, path, &c);
    }
    if (!s && c.n == 0)
        s = sp_fail(ctx, SP_ERR_INVALID, "%s: the file has no points", path);
    if (!s)
        s = amplitudes(ctx, path, &c, amp);
    if (!s)
        s = to_mesh(ctx, path, &c, out);
    cloud_free(&c);
    if (s) {
        free(*amp);
        *amp = NULL;
    }
    return s;
}

int sp_pointcloud_probe(const char *path, int *points, int *faces)
{
    sp_context q;
    sp_context_init(&q);
    q.quiet = 1;
    const char *e = ext_of(path);
    if (strcasecmp(e, "ply") && strcasecmp(e, "xyz") && strcasecmp(e, "obj"))
        return 0;
    char *buf;
    size_t len;
    if (slurp(&q, path, &buf, &len))
        return 0;
    cloud c;
    memset(&c, 0, sizeof c);
    long nf = 0;
    sp_status s = !strcasecmp(e, "ply") ? read_ply(&q, path, buf, len, &c, &nf)
                  : !strcasecmp(e, "xyz") ? read_xyz(&q, path, buf, len, &c)
                                          : read_obj(&q, path, buf, len, &c);
    if (!strcasecmp(e, "obj") && !s) {
        /* faces of an OBJ: lines starting with 'f' */
        for (const char *p = buf; p < buf + len; p++)
            if ((p == buf || p[-1] == '\n') && p[0] == 'f' && (p[1] == ' ' || p[1] == '\t'))
                nf++;
    }
    free(buf);
    *points = c.n;
    *faces = nf > INT32_MAX ? INT32_MAX : (int)nf;
    cloud_free(&c);
    return s == SP_OK;
}

/* ---------------------------------------------------------------- */
/* Files without polygons, loaded as meshes                          */
/* ---------------------------------------------------------------- */

sp_status sp_meshless_explain(sp_context *ctx, const char *path, sp_status s, int primitives)
{
    int points = 0, faces = 0;
    const char *hint = "to use its vertices as point sources, give the object "
                       "'representation: points'";
    if (sp_pointcloud_probe(path, &points, &faces) && points > 0 && faces == 0)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "%s: a point cloud (%d points, no faces): it has no polygons to draw; %s",
                       path, points, hint);
    if (primitives > 0)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "%s: the model has no polygons, only %d point and line primitives; %s",
                       path, primitives, hint);
    /* Assimp's words for a file whose meshes have no faces or are not
     * referenced by its scene graph ("orphan" meshes) */
    if (strstr(ctx->error, "contains no faces") || strstr(ctx->error, "orphaned") ||
        strstr(ctx->error, "has no polygons"))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "%s: the file has no polygons to draw (its meshes hold no faces, or "
                       "are not placed in its scene: orphan meshes); %s", path, hint);
    return s;
}
