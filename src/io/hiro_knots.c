/*
 * hiro_knots.c -- knotted amplitudes in point files: the Hiroshified
 * extension
 *     ... [knots N a_0 ... a_{N-1}]
 * after a point's fields (its regions, if any): the point's amplitude
 * tabulated at N >= 2 evenly spaced knots across its contribution range
 * (knot 0 at the low-x end, knot N-1 at the high-x end), interpolated by
 * the fringe engine (SP_AMP_KNOTS, docs/fringe.md "Knotted amplitudes").
 * The amplitude field of the line is kept (and written back) but not used.
 * Not part of the seed's format: the strict writer refuses it.  Kept apart
 * from hiro.c, which only dispatches here (docs/io.md).
 */
#include "io/io_internal.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Most knots one point may have: far more than any amplitude needs. */
#define HIRO_MAX_KNOTS (1 << 20)

static sp_status fail_at(sp_context *ctx, const char *name, long line, int field,
                         const char *what, const char *reason, const char *tok)
{
    return sp_fail(ctx, SP_ERR_PARSE, "%s:%ld: field %d (%s): %s%s%.40s%s", name, line, field,
                   what, reason, tok ? " '" : "", tok ? tok : "", tok ? "'" : "");
}

sp_status sp_hiro_parse_knots(sp_context *ctx, const char *name, long line, char **tok,
                              int ntok, int first, sp_emitter *e, double **scratch,
                              long *cap)
{
    if (first + 1 > ntok)
        return fail_at(ctx, name, line, first + 1, "knot count",
                       "missing ('knots N a0 ... aN-1' needs the number of knots)", NULL);
    const char *t = tok[first];
    char *end;
    errno = 0;
    long n = strtol(t, &end, 10);
    if (end == t || *end || errno || n < 2 || n > HIRO_MAX_KNOTS) {
        char reason[96];
        snprintf(reason, sizeof reason, "must be an integer in [2, %d], got", HIRO_MAX_KNOTS);
        return fail_at(ctx, name, line, first + 1, "knot count", reason, t);
    }
    int have = ntok - (first + 1);
    if (have < n) {
        char reason[128], what[40];
        snprintf(reason, sizeof reason, "missing: %ld knots need %ld values after the count, "
                 "the line has %d", n, n, have);
        snprintf(what, sizeof what, "knot %d", have);
        return fail_at(ctx, name, line, first + 2 + have, what, reason, NULL);
    }
    if (n > *cap) {
        double *g = realloc(*scratch, (size_t)n * sizeof *g);
        if (!g)
            return sp_fail(ctx, SP_ERR_NOMEM, "%s:%ld: out of memory", name, line);
        *scratch = g;
        *cap = n;
    }
    for (long k = 0; k < n; k++) {
        int field = first + 2 + (int)k;
        char what[40];
        snprintf(what, sizeof what, "knot %ld", k);
        const char *v = tok[field - 1];
        errno = 0;
        double a = strtod(v, &end);
        if (end == v || *end)
            return fail_at(ctx, name, line, field, what, "not a number:", v);
        if (!isfinite(a))
            return fail_at(ctx, name, line, field, what, "not finite:", v);
        (*scratch)[k] = a;
    }
    int next = first + 2 + (int)n;
    if (next <= ntok && !strcmp(tok[next - 1], "facet"))
        return fail_at(ctx, name, line, next, "facet",
                       "a facet takes a constant amplitude ('knots' and 'facet' cannot be "
                       "combined)", NULL);
    if (next <= ntok)
        return fail_at(ctx, name, line, next, "amplitude function",
                       "extra token after the knots:", tok[next - 1]);
    e->amp.kind = SP_AMP_KNOTS;
    e->amp.nknots = (int)n;
    e->amp.knots = *scratch;
    return SP_OK;
}

const char *sp_hiro_knots_problem(const sp_emitter *e, int strict)
{
    if (e->amp.kind != SP_AMP_KNOTS)
        return NULL;
    if (strict)
        return "a knotted amplitude ('knots N ...') needs the non-strict format";
    if (e->kind != SP_EMIT_POINT)
        return "a facet takes a constant amplitude, not knots";
    if (e->amp.nknots < 2 || e->amp.nknots > HIRO_MAX_KNOTS || !e->amp.knots)
        return "a knotted amplitude needs 2 to 2^20 knots";
    for (int k = 0; k < e->amp.nknots; k++)
        if (!isfinite(e->amp.knots[k]))
            return "a knot of its amplitude is not finite";
    return NULL;
}

void sp_hiro_write_knots(FILE *f, const sp_emitter *e)
{
    if (e->amp.kind != SP_AMP_KNOTS)
        return;
    fprintf(f, " knots %d", e->amp.nknots);
    for (int k = 0; k < e->amp.nknots; k++)
        fprintf(f, " %.17g", e->amp.knots[k]);
}
