/*
 * render_views.c -- the view stage of `scanplane render`: per frame the
 * numerical reconstruction seen by `count` eyes evenly across the view zone
 * (one pass of the fast sweep), written as an animated GIF, one PNG per eye
 * and the reconstruction from the zone centre, all in one tone (the default
 * auto white over the whole sweep, so brightness compares between eyes),
 * and handed to the HTML report.
 */
#include "cli/cli.h"
#include "cli/render_report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The eye nearest the zone centre (the middle one for an odd count). */
static int centre_eye(const sp_view_image *ims, int n, double mid)
{
    int best = 0;
    for (int i = 1; i < n; i++)
        if (fabs(ims[i].eye_x_mm - mid) < fabs(ims[best].eye_x_mm - mid))
            best = i;
    return best;
}

static void free_names(char **names, int n)
{
    for (int i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
}

static char *frame_name(const char *outdir, const char *base, int frame)
{
    char b[4200], *p = malloc(4300);
    snprintf(b, sizeof b, "%s/%s", outdir, base);
    if (p)
        sp_cli_frame_path(p, 4300, b, frame);
    return p;
}

sp_status sp_render_views(sp_context *ctx, const sp_display *d, const float *fr, double focus,
                          int count, const char *outdir, int frame, sp_render_report *r)
{
    sp_view_opts vo;
    sp_view_opts_default(&vo);
    vo.focus_mm = focus;
    double lo, hi;
    char *gif = frame_name(outdir, "view.gif", frame);
    char *centre = frame_name(outdir, "view.png", frame);
    if (!gif || !centre) {
        free(gif);
        free(centre);
        return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory");
    }
    if (sp_view_zone(ctx, d, 0.0, vo.pupil_mm, &lo, &hi)) {
        /* a display whose view zone is narrower than the pupil: the
         * fringes are still good, only the views are impossible */
        sp_warn(ctx, "%s not written: %s", gif, ctx->error);
        if (r)
            sp_rr_no_views(r, ctx->error);
        ctx->error[0] = '\0';
        free(gif);
        free(centre);
        return SP_OK;
    }
    if (count == 1)
        lo = hi = 0.5 * (lo + hi);
    sp_view_image *ims = calloc((size_t)count, sizeof *ims);
    char **names = calloc((size_t)count, sizeof *names);
    sp_status s = ims && names ? SP_OK : sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory");
    for (int i = 0; !s && i < count; i++) {
        char base[64];
        snprintf(base, sizeof base, "view_eye%02d.png", i);
        if (!(names[i] = frame_name(outdir, base, frame)))
            s = sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory");
    }
    if (!s)
        s = sp_view_sweep(ctx, d, fr, &vo, SP_SWEEP_EYE, lo, hi, count, ims);
    /* one white for the whole sweep, so that brightness compares */
    double white = s ? 0 : sp_view_auto_white(ims, count);
    if (!(white > 0))
        white = 1.0; /* an all-black sweep: any white keeps it black */
    if (!s)
        s = sp_view_write_gif(ctx, d, ims, count, gif, white, SP_VIEW_GAMMA_AUTO, 25);
    for (int i = 0; !s && i < count; i++)
        s = sp_view_write(ctx, d, &ims[i], names[i], white, SP_VIEW_GAMMA_AUTO, "render");
    int c = s ? 0 : centre_eye(ims, count, 0.5 * (lo + hi));
    if (!s)
        s = sp_view_write(ctx, d, &ims[c], centre, white, SP_VIEW_GAMMA_AUTO, "render");
    if (!s && r)
        s = sp_rr_views(ctx, r, ims, count, names, c, centre, gif, white, SP_VIEW_GAMMA_AUTO);
    for (int i = 0; ims && i < count; i++)
        sp_view_image_free(&ims[i]);
    free(ims);
    free_names(names, count);
    free(gif);
    free(centre);
    return s;
}
