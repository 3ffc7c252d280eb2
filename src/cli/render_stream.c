/*
 * render_stream.c -- `scanplane render --stream`: a frame band by band
 * (sp_stream_band_lines scanplanes at a time), from slicing to the encoded
 * files, so that memory holds one band's points and rows, not the frame or
 * the scene's points (the seed's "temporally local" design, section 5.2.6;
 * docs/mpi.md "Streaming").  Per band: occlusion of its scanplanes alone
 * (sp_occlude_opts.scanplane_first / count), its lines of the point file,
 * its fringe rows (sp_fringe_rows) into one band buffer, handed to the
 * band-by-band encoder (sp_encode_stream_put: the range of the byte
 * mapping gathered, the rows spilled to a temporary file); after the last
 * band the .npy, .png and .raw are written from the spill band by band
 * (sp_encode_stream_finish).  Every file has the bytes of the whole-frame
 * render.
 */
#include "cli/cli.h"
#include "cli/render_report.h"
#include "scanplane/stream.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The statistics of several bands: every field of sp_occlude_stats is a
 * count over lines (summed) but scratch_bytes, a peak (the larger kept);
 * taken field by field as size_t, so that a field added later is summed
 * too. */
_Static_assert(sizeof(sp_occlude_stats) % sizeof(size_t) == 0,
               "sp_occlude_stats holds size_t counts only");
void sp_cli_add_stats(sp_occlude_stats *t, const sp_occlude_stats *b)
{
    enum { N = sizeof(sp_occlude_stats) / sizeof(size_t) };
    size_t tv[N], bv[N];
    size_t peak = t->scratch_bytes > b->scratch_bytes ? t->scratch_bytes : b->scratch_bytes;
    memcpy(tv, t, sizeof tv);
    memcpy(bv, b, sizeof bv);
    for (int i = 0; i < N; i++)
        tv[i] += bv[i];
    memcpy(t, tv, sizeof tv);
    t->scratch_bytes = peak;
}

/* The fringe files of `formats` (checked by the caller) for stem. */
static int fringe_paths(const char *stem, const char *formats, char paths[][4200])
{
    char list[256];
    int n = 0;
    snprintf(list, sizeof list, "%s", formats);
    for (char *tok = strtok(list, ","); tok && n < 8; tok = strtok(NULL, ","))
        snprintf(paths[n++], 4200, "%s.%s", stem, tok);
    return n;
}

typedef struct band_run {
    sp_context *ctx;
    const sp_scene *sc;
    const sp_display *d;
    const sp_occlude_opts *o;
    int frame;
    FILE *hiro;
    const char *hiro_name;
    float *rows;          /* one band's fringe rows                         */
    sp_encode_stream *es; /* the fringe files, band by band (NULL: none)    */
    int at;               /* the point file's reader position (sp_hiro_put_lines) */
} band_run;

/* Lines j0 .. j0 + k - 1: points, point-file lines, fringe rows, handed to
 * the encoder (which keeps their range and spills them). */
static sp_status one_band(band_run *b, int j0, int k, sp_occlude_stats *st)
{
    sp_occlude_opts ob = *b->o;
    ob.scanplane_first = j0;
    ob.scanplane_count = k;
    sp_pointset ps;
    sp_occlude_stats bst;
    memset(&bst, 0, sizeof bst);
    sp_status s = sp_occlude_scene(b->ctx, b->sc, b->d, b->frame, &ob, &ps, &bst);
    if (s)
        return s;
    sp_cli_add_stats(st, &bst);
    s = sp_hiro_put_lines(b->ctx, b->hiro, b->hiro_name, &ps, j0, j0 + k - 1, &b->at);
    if (!s)
        s = sp_fringe_rows(b->ctx, b->d, &ps, j0, k, b->rows);
    sp_pointset_free(&ps);
    if (!s && b->es)
        s = sp_encode_stream_put(b->es, j0, k, b->rows);
    return s;
}

sp_status sp_render_stream_frame(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                                 const sp_occlude_opts *o, int frame, const char *stem,
                                 const char *formats, const sp_encode_opts *eo,
                                 sp_occlude_stats *st)
{
    char paths[8][4200], hiro[4200];
    const char *pp[8];
    int n = fringe_paths(stem, formats, paths);
    for (int i = 0; i < n; i++)
        pp[i] = paths[i];
    snprintf(hiro, sizeof hiro, "%s.hiro", stem);
    int band = sp_stream_band_lines(d);
    band_run b = {ctx, sc, d, o, frame, NULL, hiro, NULL, NULL, -1};
    sp_status s = SP_OK;
    if (!(b.rows = malloc((size_t)band * (size_t)d->samples * sizeof *b.rows)))
        return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory for a band of %d lines", band);
    if (n > 0)
        s = sp_encode_stream_open(ctx, d, eo, pp, n, &b.es);
    sp_atomic_file hf;
    if (!s)
        s = sp_atomic_open(ctx, &hf, hiro);
    if (s) {
        sp_encode_stream_free(b.es);
        free(b.rows);
        return s;
    }
    b.hiro = hf.f;
    s = sp_hiro_put_head(ctx, hf.f, hiro);
    memset(st, 0, sizeof *st);
    for (int j0 = 0; !s && j0 < d->scanplanes; j0 += band) {
        int k = d->scanplanes - j0 < band ? d->scanplanes - j0 : band;
        sp_progress(ctx, "band", (double)j0 / d->scanplanes);
        s = one_band(&b, j0, k, st);
    }
    free(b.rows);
    if (!s)
        s = sp_hiro_put_tail(ctx, hf.f, hiro, b.at, d->scanplanes);
    sp_status h = sp_atomic_close(ctx, &hf, !s);
    s = s ? s : h;
    /* the files from the spill, band by band: the whole frame's byte mapping */
    if (!s && b.es)
        s = sp_encode_stream_finish(b.es);
    sp_encode_stream_free(b.es);
    return s;
}
