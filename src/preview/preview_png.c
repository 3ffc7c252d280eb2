/*
 * preview_png.c -- the preview written as an 8-bit RGB PNG (atomic writer
 * of the io stage).  Kept apart from raster.c so that the rasteriser links
 * without the io stage.
 */
#include "scanplane.h"

#include <stdlib.h>

sp_status sp_preview_write_png(sp_context *ctx, const sp_scene *sc,
                               const sp_scene_view *v, int frame,
                               const char *path)
{
    if (!v)
        v = &sc->view;
    if (v->width < 1 || v->height < 1 || v->width > 16384 || v->height > 16384)
        return sp_fail(ctx, SP_ERR_INVALID, "preview: image size %d x %d outside 1..16384",
                       v->width, v->height);
    unsigned char *rgb = malloc((size_t)v->width * (size_t)v->height * 3);
    if (!rgb)
        return sp_fail(ctx, SP_ERR_NOMEM, "preview: out of memory for %d x %d", v->width,
                       v->height);
    sp_status s = sp_preview_render(ctx, sc, v, frame, rgb, NULL, NULL);
    if (!s)
        s = sp_png_write_rgb(ctx, path, rgb, v->height, v->width);
    free(rgb);
    return s;
}
