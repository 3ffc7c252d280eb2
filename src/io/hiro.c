/*
 * hiro.c -- point files in the seed's "Hiroshified" text format (seed
 * Appendix A, OccFiltWriteHiroshifiedData), with backward-compatible
 * extensions.  See docs/io.md "Point files" for the full specification.
 *
 * One point per line, whitespace separated:
 *   ordinal x_mm z_mm phase_rad amplitude n [start_mm end_mm]*n [linear a_end]
 * Scanplanes follow in order; a point whose ordinal is 0 starts the next
 * scanplane (the first point of the file is in scanplane 0).  Extensions: '#'
 * comments, blank lines, the directive `scanplane J`, a five-field line
 * (visible everywhere, nregions = -1), `linear a_end` (SP_AMP_LINEAR),
 * `knots n a0 ... a(n-1)` (SP_AMP_KNOTS, hiro_knots.c) and
 * `facet x2 z2 [tilt psi]` (SP_EMIT_FACET, hiro_facet.c) at the end of the
 * point line (a facet also on the line after it).
 */
#include "scanplane.h"
#include "core/suggest.h"
#include "io/io_internal.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Largest scanplane index a file may name: keeps a hostile directive from
 * allocating gigabytes of empty lines. */
#define HIRO_MAX_SCANPLANE 1000000
/* Most regions one point may have (2^21 > 10^6), and so most tokens one
 * line may hold: with point_line_mb these bound one line's memory. */
#define HIRO_MAX_REGIONS (1 << 21)
#define HIRO_MAX_TOKENS (2 * HIRO_MAX_REGIONS + 16)
/* Strict writes of "visible everywhere": one region wider than any display. */
#define HIRO_STRICT_WHOLE_MM 1e9

static const char *const FIELD_NAMES[] = {"", "ordinal", "x", "z", "phase", "amplitude",
                                          "regions"};

typedef struct {
    sp_context *ctx;
    const char *name;
    long line;
    char **tok;
    int ntok, cap;
    char what[64];
    long points, max_points;   /* points placed, and the limit point_count */
    sp_hiro_origin *origin;    /* NULL, or where each point's line is kept */
    double *knots;             /* scratch for a point's knots (hiro_knots.c) */
    long knots_cap;
} hiro_reader;

/* The name of field k (1-based) of a point line with nreg regions (-1:
 * not known yet; -2: the line has no region count). */
static const char *field_name(hiro_reader *r, int k, int nreg)
{
    if (nreg == -2 && k >= 6)
        return "amplitude function"; /* five-field point + 'linear A' */
    if (k <= 6)
        return FIELD_NAMES[k];
    int rel = k - 7;
    if (nreg >= 0 && rel < 2 * nreg) {
        snprintf(r->what, sizeof r->what, "region %d %s", rel / 2 + 1,
                 rel % 2 ? "end" : "start");
        return r->what;
    }
    return "amplitude function";
}

static sp_status field_fail(hiro_reader *r, int k, int nreg, const char *fmt, const char *tok)
{
    char reason[512];
    snprintf(reason, sizeof reason, fmt, tok);
    return sp_fail(r->ctx, SP_ERR_PARSE, "%s:%ld: field %d (%s): %s", r->name, r->line, k,
                   field_name(r, k, nreg), reason);
}

/* Quote a token for a message, shortened so messages stay readable. */
static const char *quoted(const char *tok, char *buf, size_t n)
{
    /* at most 40 bytes of the token; a byte outside printable ASCII is
     * written \xHH, so that the message itself is clean text */
    size_t o = 0, k = 0;
    buf[o++] = '\'';
    for (; tok[k] && k < 40 && o + 8 < n; k++) {
        unsigned char c = (unsigned char)tok[k];
        if (c >= 0x20 && c < 0x7f)
            buf[o++] = (char)c;
        else
            o += (size_t)snprintf(buf + o, n - o, "\\x%02X", c);
    }
    snprintf(buf + o, n - o, "%s'", tok[k] ? "..." : "");
    return buf;
}

static sp_status parse_num(hiro_reader *r, int k, int nreg, double *out)
{
    char q[64];
    const char *t = r->tok[k - 1];
    char *end;
    errno = 0;
    double v = strtod(t, &end);
    if (end == t || *end)
        return field_fail(r, k, nreg, "%s is not a number", quoted(t, q, sizeof q));
    if (!isfinite(v))
        return field_fail(r, k, nreg, "%s is not finite", quoted(t, q, sizeof q));
    *out = v;
    return SP_OK;
}

static sp_status parse_int(hiro_reader *r, int k, long lo, long hi, long *out)
{
    char q[64];
    const char *t = r->tok[k - 1];
    char *end;
    errno = 0;
    long v = strtol(t, &end, 10);
    if (end == t || *end)
        return field_fail(r, k, -1, "%s is not an integer", quoted(t, q, sizeof q));
    if (errno || v < lo || v > hi) {
        char reason[160];
        snprintf(reason, sizeof reason, "%%s out of range [%ld, %ld]", lo, hi);
        return field_fail(r, k, -1, reason, quoted(t, q, sizeof q));
    }
    *out = v;
    return SP_OK;
}

/* Split buf in place at whitespace, stopping at '#'. */
static sp_status tokenize(hiro_reader *r, char *buf)
{
    r->ntok = 0;
    char *p = buf;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' || *p == '\v' || *p == '\f')
            p++;
        if (!*p || *p == '#')
            return SP_OK;
        if (r->ntok >= HIRO_MAX_TOKENS)
            return sp_fail(r->ctx, SP_ERR_PARSE, "%s:%ld: more than %d fields on one line "
                           "(a point has at most %d regions)", r->name, r->line,
                           HIRO_MAX_TOKENS, HIRO_MAX_REGIONS);
        if (r->ntok == r->cap) {
            int cap = r->cap ? 2 * r->cap : 32;
            char **t = cap > 0 && cap < INT_MAX / 2 ? realloc(r->tok, (size_t)cap * sizeof *t)
                                                    : NULL;
            if (!t)
                return sp_fail(r->ctx, SP_ERR_NOMEM, "%s:%ld: out of memory", r->name, r->line);
            r->tok = t;
            r->cap = cap;
        }
        r->tok[r->ntok++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n' && *p != '\v' &&
               *p != '\f' && *p != '#')
            p++;
        if (*p == '#') {
            *p = '\0';
            return SP_OK;
        }
        if (*p)
            *p++ = '\0';
    }
}

/* Regions: fields 7.. as (start, end) pairs, each start <= end, each start
 * strictly after the previous end. */
static sp_status parse_regions(hiro_reader *r, int n, sp_extent *v)
{
    for (int i = 0; i < n; i++) {
        int k = 7 + 2 * i;
        sp_status s = parse_num(r, k, n, &v[i].start);
        if (!s)
            s = parse_num(r, k + 1, n, &v[i].end);
        if (s)
            return s;
        char q[64];
        if (v[i].end < v[i].start)
            return field_fail(r, k + 1, n, "end %s is before the region's start",
                              quoted(r->tok[k], q, sizeof q));
        if (i > 0 && v[i].start <= v[i - 1].end)
            return field_fail(r, k, n,
                              "start %s overlaps or touches the previous region (regions "
                              "must be in increasing order, disjoint)",
                              quoted(r->tok[k - 1], q, sizeof q));
    }
    return SP_OK;
}

/* The words that may follow a point's numbers, for "did you mean". */
static const char *const TAIL_WORDS[] = {"linear", "knots", "facet", NULL};

/* Fields after the regions: nothing, `linear a_end`, `knots n a0 ...` or
 * `facet x2 z2 [tilt psi]`. */
static sp_status parse_tail(hiro_reader *r, int first, int nreg, sp_emitter *e)
{
    char q[64];
    if (first > r->ntok)
        return SP_OK;
    if (!strcmp(r->tok[first - 1], "facet"))
        return sp_hiro_parse_facet(r->ctx, r->name, r->line, r->tok, r->ntok, first, e);
    if (!strcmp(r->tok[first - 1], "knots"))
        return sp_hiro_parse_knots(r->ctx, r->name, r->line, r->tok, r->ntok, first, e,
                                   &r->knots, &r->knots_cap);
    if (strcmp(r->tok[first - 1], "linear")) {
        char why[256], hint[96];
        sp_did_you_mean(r->tok[first - 1], TAIL_WORDS, NULL, hint, sizeof hint);
        snprintf(why, sizeof why, "unexpected %%s%s (after the regions only 'linear A_END', "
                 "'knots N A0 ...' or 'facet X2 Z2 [tilt PSI]' may follow)", hint);
        return field_fail(r, first, nreg, why, quoted(r->tok[first - 1], q, sizeof q));
    }
    if (first + 1 > r->ntok)
        return field_fail(r, first, nreg, "%s needs the amplitude at the high-x end",
                          "'linear'");
    sp_status s = parse_num(r, first + 1, nreg, &e->amp.a_end);
    if (s)
        return s;
    if (first + 2 <= r->ntok && !strcmp(r->tok[first + 1], "facet"))
        return field_fail(r, first + 2, nreg, "%s: a facet takes a constant amplitude "
                          "('linear' and 'facet' cannot be combined)", "'facet'");
    if (first + 2 <= r->ntok)
        return field_fail(r, first + 2, nreg, "extra token %s",
                          quoted(r->tok[first + 1], q, sizeof q));
    e->amp.kind = SP_AMP_LINEAR;
    return SP_OK;
}

/* A point line into *e; *ordinal set.  *regions is a scratch array grown
 * as needed (owned by the caller). */
static sp_status parse_point(hiro_reader *r, sp_emitter *e, long *ordinal, sp_extent **regions,
                             long *regcap)
{
    if (r->ntok < 5) {
        static const char *const need[] = {"", "x", "z", "phase", "amplitude"};
        return sp_fail(r->ctx, SP_ERR_PARSE,
                       "%s:%ld: field %d (%s): missing (a point needs ordinal x z phase "
                       "amplitude [n start end ...])", r->name, r->line, r->ntok + 1,
                       need[r->ntok]);
    }
    double v[4];
    sp_status s = parse_int(r, 1, 0, INT_MAX, ordinal);
    for (int k = 2; !s && k <= 5; k++)
        s = parse_num(r, k, -1, &v[k - 2]);
    if (s)
        return s;
    *e = sp_emitter_make(v[0], v[1], v[3], v[2]);
    if (!(e->z < 0))
        return field_fail(r, 3, -1,
                          "z must be < 0: points in front of the hologram are not supported "
                          "(got %s)", r->tok[2]);
    if (r->ntok == 5)
        return SP_OK; /* no region count: visible over the whole line */
    if (!strcmp(r->tok[5], "linear") || !strcmp(r->tok[5], "facet") ||
        !strcmp(r->tok[5], "knots"))
        return parse_tail(r, 6, -2, e); /* no count, but an amplitude function or facet */
    long n;
    if ((s = parse_int(r, 6, 0, HIRO_MAX_REGIONS, &n))) {
        if (r->tok[5][0] == '-')
            return field_fail(r, 6, -1, "region count %s is negative", r->tok[5]);
        if (sp_suggest(r->tok[5], TAIL_WORDS, NULL)) {
            char q[64], why[256], hint[96];
            sp_did_you_mean(r->tok[5], TAIL_WORDS, NULL, hint, sizeof hint);
            snprintf(why, sizeof why, "%%s is neither a region count nor 'linear A_END', "
                     "'knots N A0 ...' or 'facet X2 Z2 [tilt PSI]'%s", hint);
            return field_fail(r, 6, -1, why, quoted(r->tok[5], q, sizeof q));
        }
        return s;
    }
    if (r->ntok - 6 < 2 * n) {
        char reason[200];
        snprintf(reason, sizeof reason,
                 "%ld regions need %ld numbers after the count, the line has %d", n, 2 * n,
                 r->ntok - 6);
        return field_fail(r, 6, -1, "%s", reason);
    }
    if (n > *regcap) {
        sp_extent *g = realloc(*regions, (size_t)n * sizeof *g);
        if (!g)
            return sp_fail(r->ctx, SP_ERR_NOMEM, "%s:%ld: out of memory", r->name, r->line);
        *regions = g;
        *regcap = n;
    }
    if ((s = parse_regions(r, (int)n, *regions)))
        return s;
    e->nregions = (int)n;
    e->regions = n ? *regions : NULL;
    return parse_tail(r, 7 + 2 * (int)n, (int)n, e);
}

/* `scanplane J`: returns 1 when the line is a directive (J in *j). */
static int is_directive(const hiro_reader *r)
{
    return r->ntok >= 1 && !strcmp(r->tok[0], "scanplane");
}

static sp_status parse_directive(hiro_reader *r, long current, long *j)
{
    char q[64];
    if (r->ntok != 2)
        return sp_fail(r->ctx, SP_ERR_PARSE, "%s:%ld: field %d (scanplane index): %s", r->name,
                       r->line, r->ntok < 2 ? 2 : 3,
                       r->ntok < 2 ? "missing (expected 'scanplane J')" : "extra token");
    char *end;
    errno = 0;
    long v = strtol(r->tok[1], &end, 10);
    if (end == r->tok[1] || *end || errno || v < 0 || v > HIRO_MAX_SCANPLANE)
        return sp_fail(r->ctx, SP_ERR_PARSE,
                       "%s:%ld: field 2 (scanplane index): %s is not an integer in [0, %d]",
                       r->name, r->line, quoted(r->tok[1], q, sizeof q), HIRO_MAX_SCANPLANE);
    if (v <= current)
        return sp_fail(r->ctx, SP_ERR_PARSE,
                       "%s:%ld: field 2 (scanplane index): scanplane %ld does not come after "
                       "the current scanplane %ld (directives must increase)",
                       r->name, r->line, v, current);
    *j = v;
    return SP_OK;
}

/* ---- where each point came from --------------------------------------- */

void sp_hiro_origin_free(sp_hiro_origin *o)
{
    if (!o)
        return;
    for (int j = 0; j < o->nlines; j++)
        free(o->line[j]);
    free(o->line);
    free(o->count);
    free(o->cap);
    memset(o, 0, sizeof *o);
}

static int origin_add(sp_hiro_origin *o, int j, long line)
{
    if (j >= o->nlines) {
        int n = j + 1 > 2 * o->nlines ? j + 1 : 2 * o->nlines;
        long **l = realloc(o->line, (size_t)n * sizeof *l);
        if (l)
            o->line = l;
        int *c = l ? realloc(o->count, (size_t)n * sizeof *c) : NULL;
        if (c)
            o->count = c;
        int *k = c ? realloc(o->cap, (size_t)n * sizeof *k) : NULL;
        if (!k)
            return -1;
        o->cap = k;
        for (int i = o->nlines; i < n; i++) {
            o->line[i] = NULL;
            o->count[i] = o->cap[i] = 0;
        }
        o->nlines = n;
    }
    if (o->count[j] == o->cap[j]) {
        int cap = o->cap[j] ? 2 * o->cap[j] : 16;
        long *l = cap > 0 ? realloc(o->line[j], (size_t)cap * sizeof *l) : NULL;
        if (!l)
            return -1;
        o->line[j] = l;
        o->cap[j] = cap;
    }
    o->line[j][o->count[j]++] = line;
    return 0;
}

long sp_hiro_origin_line(const sp_hiro_origin *o, int j, int i)
{
    if (!o || j < 0 || j >= o->nlines || i < 0 || i >= o->count[j])
        return 0;
    return o->line[j][i];
}

/* Place one parsed point: the scanplane bookkeeping of the format. */
static sp_status place_point(hiro_reader *r, sp_pointset *ps, long *current, int *pinned,
                             long ordinal, const sp_emitter *e)
{
    if (*current < 0)
        *current = 0; /* the file's first point starts scanplane 0 */
    else if (ordinal == 0 && !*pinned)
        ++*current;
    *pinned = 0;
    if (*current > HIRO_MAX_SCANPLANE)
        return sp_fail(r->ctx, SP_ERR_PARSE, "%s:%ld: field 1 (ordinal): more than %d "
                       "scanplanes", r->name, r->line, HIRO_MAX_SCANPLANE + 1);
    if (++r->points > r->max_points)
        return sp_fail(r->ctx, SP_ERR_RANGE, "%s:%ld: more than %ld points (the limit "
                       "point_count; raise it with --limit point_count=N)", r->name, r->line,
                       r->max_points);
    if (sp_pointset_add(ps, (int)*current, e) ||
        (r->origin && origin_add(r->origin, (int)*current, r->line)))
        return sp_fail(r->ctx, SP_ERR_NOMEM, "%s:%ld: out of memory", r->name, r->line);
    return SP_OK;
}

/* A failure of the line reader, located. */
static sp_status lines_fail(sp_context *ctx, const char *name, const sp_lines *lr)
{
    switch (lr->why) {
    case SP_LINES_TOO_LONG:
        return sp_fail(ctx, SP_ERR_RANGE, "%s:%ld: line longer than %g MiB (the limit "
                       "point_line_mb; raise it with --limit point_line_mb=MIB)", name,
                       lr->number, (double)lr->max / 1048576.0);
    case SP_LINES_NUL:
        return sp_fail(ctx, SP_ERR_PARSE, "%s:%ld: NUL byte in the line (not a text file?)",
                       name, lr->number);
    case SP_LINES_READ_ERROR:
        return sp_fail(ctx, SP_ERR_IO, "%s:%ld: read error: %s", name, lr->number,
                       strerror(lr->err));
    default:
        return sp_fail(ctx, SP_ERR_NOMEM, "%s:%ld: out of memory", name, lr->number);
    }
}

static sp_status read_points(sp_context *ctx, FILE *f, const char *name, sp_pointset *ps,
                             sp_hiro_origin *origin)
{
    sp_pointset_init(ps, 0);
    if (origin)
        memset(origin, 0, sizeof *origin);
    hiro_reader r = {ctx, name ? name : "(stream)", 0, NULL, 0, 0, "", 0, 0, origin, NULL, 0};
    r.max_points = (long)sp_limit(&ctx->limits, &ctx->limits.point_count);
    sp_lines lr;
    sp_lines_init(&lr, f, (size_t)(sp_limit(&ctx->limits, &ctx->limits.point_line_mb) *
                                   1048576.0));
    sp_extent *regions = NULL;
    long regcap = 0, current = -1;
    int pinned = 0, last_point = 0; /* last_point: the previous line placed a point */
    sp_status s = SP_OK;
    int got;
    while (!s && (got = sp_lines_next(&lr)) > 0) {
        r.line = lr.number;
        char *buf = lr.line;
        size_t len = lr.len;
        /* A UTF-8 byte-order mark (editors on some systems write one) is
         * not part of the first field. */
        char *text = buf;
        if (r.line == 1 && len >= 3 && !memcmp(buf, "\xEF\xBB\xBF", 3))
            text += 3;
        if ((s = tokenize(&r, text)) || r.ntok == 0)
            continue;
        if (!strcmp(r.tok[0], "facet")) { /* `facet X2 Z2 [tilt PSI]` extends the point above */
            sp_line *l = last_point ? &ps->lines[current] : NULL;
            sp_emitter *e = l && l->count > 0 ? &l->pts[l->count - 1] : NULL;
            if (!e || e->kind != SP_EMIT_POINT)
                s = sp_fail(ctx, SP_ERR_PARSE,
                            "%s:%ld: field 1 (facet): a 'facet X2 Z2 [tilt PSI]' line must "
                            "follow the point line it extends (only blank and comment lines "
                            "between)%s", r.name, r.line,
                            e ? " (that point is already a facet)" : "");
            else
                s = sp_hiro_parse_facet(ctx, r.name, r.line, r.tok, r.ntok, 1, e);
            last_point = 0;
            continue;
        }
        last_point = 0;
        if (is_directive(&r)) {
            long j = 0;
            if (!(s = parse_directive(&r, current, &j))) {
                current = j;
                pinned = 1;
                if (sp_pointset_reserve_lines(ps, (int)j + 1))
                    s = sp_fail(ctx, SP_ERR_NOMEM, "%s:%ld: out of memory", r.name, r.line);
            }
            continue;
        }
        sp_emitter e;
        long ordinal;
        if (!(s = parse_point(&r, &e, &ordinal, &regions, &regcap)))
            s = place_point(&r, ps, &current, &pinned, ordinal, &e);
        last_point = !s;
    }
    if (!s && got < 0)
        s = lines_fail(ctx, r.name, &lr);
    if (!s && lr.number == 0)
        s = sp_fail(ctx, SP_ERR_PARSE, "%s: the file is empty (0 bytes): not a point file",
                    r.name);
    sp_lines_free(&lr);
    free(regions);
    free(r.tok);
    free(r.knots);
    if (s) {
        sp_pointset_free(ps);
        sp_hiro_origin_free(origin);
    }
    return s;
}

sp_status sp_hiro_read_stream(sp_context *ctx, FILE *f, const char *name, sp_pointset *ps)
{
    return read_points(ctx, f, name, ps, NULL);
}

sp_status sp_hiro_read_origin(sp_context *ctx, const char *path, sp_pointset *ps,
                              sp_hiro_origin *origin)
{
    sp_pointset_init(ps, 0);
    if (origin)
        memset(origin, 0, sizeof *origin);
    FILE *f = fopen(path, "rb");
    if (!f)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    sp_status s = read_points(ctx, f, path, ps, origin);
    fclose(f);
    return s;
}

sp_status sp_hiro_read(sp_context *ctx, const char *path, sp_pointset *ps)
{
    return sp_hiro_read_origin(ctx, path, ps, NULL);
}

/* ---- writing ------------------------------------------------------------ */

/* Can e be written (and read back identically)? */
static sp_status check_emitter(sp_context *ctx, const char *name, int j, int i,
                               const sp_emitter *e, int strict)
{
    const char *why = NULL;
    if (!isfinite(e->x) || !isfinite(e->z) || !isfinite(e->phase) || !isfinite(e->amplitude))
        why = "a coordinate, phase or amplitude is not finite";
    else if (!(e->z < 0))
        why = "z must be < 0";
    else if (e->amp.kind == SP_AMP_CUSTOM)
        why = "a custom amplitude function cannot be written to a point file";
    else if (e->amp.kind == SP_AMP_LINEAR && strict)
        why = "a linear amplitude function needs the non-strict format";
    else if (e->amp.kind == SP_AMP_LINEAR && !isfinite(e->amp.a_end))
        why = "the linear amplitude's end value is not finite";
    else if (e->nregions < -1 || (e->nregions > 0 && !e->regions))
        why = "bad region count";
    else if (!(why = sp_hiro_knots_problem(e, strict)))
        why = sp_hiro_facet_problem(e, strict);
    for (int k = 0; !why && k < e->nregions; k++) {
        const sp_extent *g = &e->regions[k];
        if (!isfinite(g->start) || !isfinite(g->end) || g->end < g->start ||
            (k > 0 && g->start <= e->regions[k - 1].end))
            why = "its regions are not finite, sorted and disjoint";
    }
    if (why)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: scanplane %d point %d: %s", name, j, i, why);
    return SP_OK;
}

static sp_status check_pointset(sp_context *ctx, const char *name, const sp_pointset *ps,
                                int strict)
{
    int seen_empty = -1;
    for (int j = 0; j < ps->nlines; j++) {
        const sp_line *l = &ps->lines[j];
        if (l->count == 0 && seen_empty < 0)
            seen_empty = j;
        if (l->count > 0 && seen_empty >= 0 && strict)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "%s: the strict (seed) format cannot skip the empty scanplane %d "
                           "before scanplane %d: write the non-strict format", name,
                           seen_empty, j);
        for (int i = 0; i < l->count; i++) {
            sp_status s = check_emitter(ctx, name, j, i, &l->pts[i], strict);
            if (s)
                return s;
        }
    }
    return SP_OK;
}

static void write_point(FILE *f, int ordinal, const sp_emitter *e, int strict)
{
    fprintf(f, "%d %.17g %.17g %.17g %.17g", ordinal, e->x, e->z, e->phase, e->amplitude);
    if (e->nregions < 0 && strict)
        fprintf(f, " 1 %.17g %.17g", -HIRO_STRICT_WHOLE_MM, HIRO_STRICT_WHOLE_MM);
    else if (e->nregions >= 0)
        fprintf(f, " %d", e->nregions);
    for (int k = 0; k < e->nregions; k++)
        fprintf(f, " %.17g %.17g", e->regions[k].start, e->regions[k].end);
    if (e->amp.kind == SP_AMP_LINEAR)
        fprintf(f, " linear %.17g", e->amp.a_end);
    sp_hiro_write_knots(f, e);
    sp_hiro_write_facet(f, e);
    fputc('\n', f);
}

static const char HIRO_HEAD[] =
    "# scanplane point file (Hiroshified, seed Appendix A, with extensions)\n"
    "# ordinal x_mm z_mm phase_rad amplitude [n start_mm end_mm ...] "
    "[linear a_end | knots n a0 ... | facet x2_mm z2_mm [tilt rad]]\n";

/* Lines j0..j1 of ps; *last: the scanplane the reader is in (-1 at the
 * start), moved to the last line written. */
static void put_lines(FILE *f, const sp_pointset *ps, int j0, int j1, int strict, int *last)
{
    for (int j = j0; j <= j1 && j < ps->nlines; j++) {
        const sp_line *l = &ps->lines[j];
        if (l->count == 0)
            continue;
        /* The reader moves one scanplane per ordinal 0; name any other jump. */
        if (j != *last + 1)
            fprintf(f, "scanplane %d\n", j);
        for (int i = 0; i < l->count; i++)
            write_point(f, i, &l->pts[i], strict);
        *last = j;
    }
}

/* Trailing empty scanplanes keep the line count (non-strict only). */
static void put_tail(FILE *f, int last, int nlines)
{
    if (nlines - 1 > last)
        fprintf(f, "scanplane %d\n", nlines - 1);
}

static sp_status flushed(sp_context *ctx, FILE *f, const char *name)
{
    if (fflush(f) || ferror(f))
        return sp_fail(ctx, SP_ERR_IO, "%s: write failed: %s", name, strerror(errno));
    return SP_OK;
}

sp_status sp_hiro_write_stream(sp_context *ctx, FILE *f, const char *name,
                               const sp_pointset *ps, int strict)
{
    name = name ? name : "(stream)";
    sp_status s = check_pointset(ctx, name, ps, strict);
    if (s)
        return s;
    if (!strict)
        fputs(HIRO_HEAD, f);
    int last = -1; /* the scanplane the reader would be in */
    put_lines(f, ps, 0, ps->nlines - 1, strict, &last);
    if (!strict)
        put_tail(f, last, ps->nlines);
    return flushed(ctx, f, name);
}

sp_status sp_hiro_put_head(sp_context *ctx, FILE *f, const char *name)
{
    fputs(HIRO_HEAD, f);
    return flushed(ctx, f, name);
}

sp_status sp_hiro_put_lines(sp_context *ctx, FILE *f, const char *name, const sp_pointset *ps,
                            int j0, int j1, int *at)
{
    sp_status s = check_pointset(ctx, name, ps, 0);
    if (s)
        return s;
    put_lines(f, ps, j0 < 0 ? 0 : j0, j1, 0, at);
    return flushed(ctx, f, name);
}

sp_status sp_hiro_put_tail(sp_context *ctx, FILE *f, const char *name, int at, int nlines)
{
    put_tail(f, at, nlines);
    return flushed(ctx, f, name);
}

sp_status sp_hiro_write(sp_context *ctx, const char *path, const sp_pointset *ps, int strict)
{
    sp_status s = check_pointset(ctx, path, ps, strict);
    if (s)
        return s;
    sp_atomic_file a;
    if ((s = sp_atomic_open(ctx, &a, path)))
        return s;
    s = sp_hiro_write_stream(ctx, a.f, path, ps, strict);
    sp_status c = sp_atomic_close(ctx, &a, s == SP_OK);
    return s ? s : c;
}

sp_status sp_hiro_check_display(sp_context *ctx, const char *name, const sp_pointset *ps,
                                const sp_display *d)
{
    for (int j = ps->nlines - 1; j >= d->scanplanes; j--)
        if (ps->lines[j].count > 0)
            return sp_fail(ctx, SP_ERR_RANGE,
                           "%s: scanplane %d has %d point(s), but the display has only %d "
                           "scanplanes (0..%d): use a larger display (--set scanplanes=%d)",
                           name, j, ps->lines[j].count, d->scanplanes, d->scanplanes - 1,
                           j + 1);
    return SP_OK;
}
