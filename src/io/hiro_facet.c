/*
 * hiro_facet.c -- facets in point files: the Hiroshified extension
 *     ... [facet X2 Z2 [tilt PSI]]
 * after a point's fields (its regions, if any), or on a line of its own
 * directly after the point line it extends.  The point line's x, z are the
 * facet's end 1, X2 Z2 (mm, Z2 < 0) its end 2, its amplitude the facet's
 * total amplitude E0, its phase the phase at end 1, PSI (rad, default 0)
 * the phase added linearly from end 1 to end 2 (docs/io.md, docs/facet.md).
 * Kept apart from hiro.c, which only dispatches here.
 */
#include "io/io_internal.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static sp_status fail_at(sp_context *ctx, const char *name, long line, int field,
                         const char *what, const char *reason, const char *tok)
{
    return sp_fail(ctx, SP_ERR_PARSE, "%s:%ld: field %d (%s): %s%s%.40s%s", name, line, field,
                   what, reason, tok ? " '" : "", tok ? tok : "", tok ? "'" : "");
}

static sp_status number_at(sp_context *ctx, const char *name, long line, char **tok,
                           int ntok, int field, const char *what, double *out)
{
    if (field > ntok)
        return fail_at(ctx, name, line, field, what, "missing", NULL);
    const char *t = tok[field - 1];
    char *end;
    errno = 0;
    double v = strtod(t, &end);
    if (end == t || *end)
        return fail_at(ctx, name, line, field, what, "not a number:", t);
    if (!isfinite(v))
        return fail_at(ctx, name, line, field, what, "not finite:", t);
    *out = v;
    return SP_OK;
}

sp_status sp_hiro_parse_facet(sp_context *ctx, const char *name, long line, char **tok,
                              int ntok, int first, sp_emitter *e)
{
    double x2 = 0.0, z2 = 0.0, tilt = 0.0;
    sp_status s;
    if (e->amp.kind != SP_AMP_CONSTANT)
        return fail_at(ctx, name, line, first, "facet",
                       "a facet takes a constant amplitude (its total E0): 'linear' and "
                       "'facet' cannot be combined", NULL);
    if ((s = number_at(ctx, name, line, tok, ntok, first + 1, "facet end x", &x2)) ||
        (s = number_at(ctx, name, line, tok, ntok, first + 2, "facet end z", &z2)))
        return s;
    if (!(z2 < 0))
        return fail_at(ctx, name, line, first + 2, "facet end z",
                       "must be < 0 (behind the hologram), got", tok[first + 1]);
    int next = first + 3;
    if (next <= ntok && !strcmp(tok[next - 1], "tilt")) {
        if ((s = number_at(ctx, name, line, tok, ntok, next + 1, "tilt", &tilt)))
            return s;
        next += 2;
    }
    if (next <= ntok)
        return fail_at(ctx, name, line, next, "facet",
                       "unexpected token after 'facet X2 Z2 [tilt PSI]':", tok[next - 1]);
    e->kind = SP_EMIT_FACET;
    e->x2 = x2;
    e->z2 = z2;
    e->tilt = tilt;
    return SP_OK;
}

const char *sp_hiro_facet_problem(const sp_emitter *e, int strict)
{
    if (e->kind == SP_EMIT_POINT)
        return NULL;
    if (e->kind != SP_EMIT_FACET)
        return "an unknown emitter kind cannot be written to a point file";
    if (strict)
        return "a facet needs the non-strict format (the 'facet' extension)";
    if (!isfinite(e->x2) || !isfinite(e->z2) || !isfinite(e->tilt))
        return "the facet's end 2 or tilt is not finite";
    if (!(e->z2 < 0))
        return "the facet's end 2 must have z < 0";
    if (e->amp.kind != SP_AMP_CONSTANT)
        return "a facet takes a constant amplitude";
    return NULL;
}

void sp_hiro_write_facet(FILE *f, const sp_emitter *e)
{
    if (e->kind != SP_EMIT_FACET)
        return;
    fprintf(f, " facet %.17g %.17g", e->x2, e->z2);
    if (e->tilt != 0)
        fprintf(f, " tilt %.17g", e->tilt);
}
