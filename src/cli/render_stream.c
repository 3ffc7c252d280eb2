/*
 * render_stream.c -- `scanplane render --stream`: a frame band by band
 * (sp_stream_band_lines scanplanes at a time), from slicing to the encoded
 * files, so that memory holds one band's points and rows, not the frame or
 * the scene's points (the seed's "temporally local" design, section 5.2.6;
 * docs/mpi.md "Streaming").  Per band: occlusion of its scanplanes alone
 * (sp_occlude_opts.scanplane_first / count), its lines of the point file,
 * its fringe rows (sp_fringe_rows) into the frame's spill, a mapped
 * temporary file; the .npy, .png and .raw are written at the end from the
 * spill (sp_encode_write: the whole frame's byte mapping).  Every file has
 * the bytes of the whole-frame render.
 */
#define _DEFAULT_SOURCE /* madvise */
#include "cli/cli.h"
#include "cli/render_report.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

/* Sums, but a peak stays a peak. */
static void add_stats(sp_occlude_stats *t, const sp_occlude_stats *b)
{
    size_t peak = t->scratch_bytes > b->scratch_bytes ? t->scratch_bytes : b->scratch_bytes;
    t->points_edges += b->points_edges;
    t->points_culled += b->points_culled;
    t->points_dropped += b->points_dropped;
    t->points_out += b->points_out;
    t->points_dense += b->points_dense;
    t->points_facets += b->points_facets;
    t->masks += b->masks;
    t->tests += b->tests;
    t->shadows += b->shadows;
    t->nodes += b->nodes;
    t->groups += b->groups;
    t->points_cloud += b->points_cloud;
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

/* The frame's rows on disk: an unnamed temporary file beside the frame's
 * files, mapped.  Written band by band (each band's pages released to the
 * kernel once written: the page cache, not the process, holds them), read
 * back by the encoders. */
typedef struct spill {
    float *rows;
    size_t bytes;
} spill;

static sp_status spill_open(sp_context *ctx, spill *sp, const char *stem, size_t bytes)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.spill.XXXXXX", stem);
    memset(sp, 0, sizeof *sp);
    int fd = mkstemp(tmp);
    if (fd < 0)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot create a temporary file: %s", tmp,
                       strerror(errno));
    unlink(tmp);
    if (ftruncate(fd, (off_t)bytes)) {
        close(fd);
        return sp_fail(ctx, SP_ERR_IO, "%s: no room for the frame's %zu bytes: %s", tmp,
                       bytes, strerror(errno));
    }
    void *m = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    close(fd);
    if (m == MAP_FAILED)
        return sp_fail(ctx, SP_ERR_NOMEM, "cannot map the frame's temporary file: %s",
                       strerror(errno));
    sp->rows = m;
    sp->bytes = bytes;
    return SP_OK;
}

/* Written pages go to the page cache; the process keeps none of them. */
static void spill_release(float *rows, size_t bytes)
{
    long page = sysconf(_SC_PAGESIZE);
    uintptr_t a = (uintptr_t)rows, lo = a & ~(uintptr_t)(page - 1);
    msync((void *)lo, bytes + (a - lo), MS_ASYNC);
    madvise((void *)lo, bytes + (a - lo), MADV_DONTNEED);
}

static void spill_close(spill *sp)
{
    if (sp->rows)
        munmap(sp->rows, sp->bytes);
    sp->rows = NULL;
}

typedef struct band_run {
    sp_context *ctx;
    const sp_scene *sc;
    const sp_display *d;
    const sp_occlude_opts *o;
    int frame;
    FILE *hiro;
    const char *hiro_name;
    float *frame_rows; /* the spill, mapped: d->scanplanes rows */
    int at;            /* the point file's reader position (sp_hiro_put_lines) */
} band_run;

/* Lines j0 .. j0 + k - 1: points, point-file lines, fringe rows; the band's
 * pages of the spill are handed back to the kernel once written. */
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
    add_stats(st, &bst);
    s = sp_hiro_put_lines(b->ctx, b->hiro, b->hiro_name, &ps, j0, j0 + k - 1, &b->at);
    float *rows = b->frame_rows + (size_t)j0 * (size_t)b->d->samples;
    if (!s)
        s = sp_fringe_rows(b->ctx, b->d, &ps, j0, k, rows);
    sp_pointset_free(&ps);
    if (!s)
        spill_release(rows, (size_t)k * (size_t)b->d->samples * sizeof *rows);
    return s;
}

sp_status sp_render_stream_frame(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                                 const sp_occlude_opts *o, int frame, const char *stem,
                                 const char *formats, sp_occlude_stats *st)
{
    char paths[8][4200], hiro[4200];
    const char *pp[8];
    int n = fringe_paths(stem, formats, paths);
    for (int i = 0; i < n; i++)
        pp[i] = paths[i];
    snprintf(hiro, sizeof hiro, "%s.hiro", stem);
    int band = sp_stream_band_lines(d);
    size_t bytes = (size_t)d->scanplanes * (size_t)d->samples * sizeof(float);
    band_run b = {ctx, sc, d, o, frame, NULL, hiro, NULL, -1};
    spill sp;
    sp_status s = spill_open(ctx, &sp, stem, bytes);
    if (s)
        return s;
    b.frame_rows = sp.rows;
    sp_atomic_file hf;
    if ((s = sp_atomic_open(ctx, &hf, hiro))) {
        spill_close(&sp);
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
    if (!s)
        s = sp_hiro_put_tail(ctx, hf.f, hiro, b.at, d->scanplanes);
    sp_status h = sp_atomic_close(ctx, &hf, !s);
    s = s ? s : h;
    /* the encoders read the frame back from the spill's pages */
    if (!s && n > 0)
        s = sp_encode_write(ctx, d, b.frame_rows, NULL, pp, n);
    spill_close(&sp);
    return s;
}
