/*
 * point_check.c -- the fringe stage's checks of a point file's points, run
 * before any computing so that each error names the file and the line of
 * the point at fault (issue 13: "errors found at the fringe stage name the
 * point file's line").
 *
 * The checks are the fringe engine's own (sp_fringe_check_line, on a line
 * holding the one point), the display's line count, and one the engine
 * can only make after summing: that the point's own peak intensity fits a
 * float.  The peak of a point of amplitude a at depth z is at most
 * A = |a| g(|z|) (r >= |z| and g falls with r), so the bipolar term is at
 * most 2 A_R A and the full intensity at most A^2 + A_R^2 + 2 A_R A.
 */
#include "cli/cli.h"
#include "fringe/fringe.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The largest amplitude an emitter reaches anywhere on the line. */
static double peak_amplitude(const sp_emitter *e)
{
    double a = fabs(e->amplitude);
    if (e->amp.kind == SP_AMP_LINEAR)
        a = fmax(a, fabs(e->amp.a_end));
    if (e->amp.kind == SP_AMP_KNOTS) {
        a = 0;
        for (int k = 0; k < e->amp.nknots; k++)
            a = fmax(a, fabs(e->amp.knots[k]));
    }
    return a;
}

static double falloff_at(const sp_display *d, double r)
{
    return d->falloff == SP_FALLOFF_INVERSE_R        ? 1.0 / r
           : d->falloff == SP_FALLOFF_INVERSE_SQRT_R ? 1.0 / sqrt(r)
                                                     : 1.0;
}

/* Re-issue ctx->error as "name:line: point in scanplane j: <why>", where
 * <why> is the engine's message without its "emitter 0" prefix. */
static sp_status locate(sp_context *ctx, sp_status s, const char *name, long line, int j)
{
    char msg[SP_ERROR_MAX];
    const char *why = ctx->error;
    if (!strncmp(why, "emitter 0", 9))
        why += 9;
    snprintf(msg, sizeof msg, "%s", why[0] == ':' ? why + 2 : why);
    return sp_fail(ctx, s, "%s:%ld: the point (scanplane %d)%s%s", name, line, j,
                   why[0] == ':' ? ": " : "", msg);
}

sp_status sp_cli_check_points(sp_context *ctx, const char *name, const sp_pointset *ps,
                              const sp_hiro_origin *o, const sp_display *d)
{
    for (int j = d->scanplanes; j < ps->nlines; j++)
        if (ps->lines[j].count > 0)
            return sp_fail(ctx, SP_ERR_RANGE,
                           "%s:%ld: a point in scanplane %d, but the display has only %d "
                           "scanplanes (0..%d): use a larger display (--set scanplanes=%d)",
                           name, sp_hiro_origin_line(o, j, 0), j, d->scanplanes,
                           d->scanplanes - 1, ps->nlines);
    double ar = d->reference_amplitude;
    for (int j = 0; j < ps->nlines && j < d->scanplanes; j++) {
        const sp_line *l = &ps->lines[j];
        for (int i = 0; i < l->count; i++) {
            const sp_emitter *e = &l->pts[i];
            sp_line one = {1, 1, (sp_emitter *)e, NULL};
            sp_status s = sp_fringe_check_line(ctx, d, &one, -1);
            if (s)
                return locate(ctx, s, name, sp_hiro_origin_line(o, j, i), j);
            double a = peak_amplitude(e) * falloff_at(d, fabs(e->z));
            double peak = d->intensity == SP_INTENSITY_FULL ? a * a + ar * ar + 2 * ar * a
                                                            : 2 * ar * a;
            if (!(peak <= FLT_MAX))
                return sp_fail(ctx, SP_ERR_RANGE,
                               "%s:%ld: the point (scanplane %d): amplitude %g at z = %g mm "
                               "gives intensities up to %g, past the float range of the "
                               "fringe: lower the amplitude", name,
                               sp_hiro_origin_line(o, j, i), j, peak_amplitude(e), e->z, peak);
        }
    }
    return SP_OK;
}
