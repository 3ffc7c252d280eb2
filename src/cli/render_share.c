/*
 * render_share.c -- one frame of `mpirun -np N scanplane render` shared by
 * every process, used when the render has fewer frames than processes
 * (docs/mpi.md "A frame shared by the processes"), so that no process
 * idles.  The frame's scanplanes are cut into bands of B consecutive lines
 * (B = ceil(S / N), one round; with --stream at most a streaming band,
 * sp_stream_band_lines, so several rounds); in round k rank r computes band
 * k N + r: occlusion of those lines alone (sp_occlude_opts.scanplane_first /
 * count: the points of a line do not depend on the band), its lines of the
 * point file as text, the z of its points, its statistics and its fringe
 * rows (sp_fringe_rows).  Rank 0 gathers the round (rows by MPI_Gatherv,
 * the rest as bytes) and, in band order, writes the point file, folds the
 * statistics and the mean depth, and puts the rows into the frame (or,
 * with --stream, into the band-by-band encoder).  Rank 0 then goes on as
 * for a frame of its own (encoders, preview, views, report).
 *
 * Why the bytes are those of one process: every line is computed as in the
 * whole frame; the point-file text of a band depends on the previous band
 * only through whether its first line follows the previous written line
 * (a `scanplane J` line otherwise), which rank 0 decides; the mean depth
 * is summed point by point in the frame's order; the statistics are sums
 * over lines.  tests/mpi/compare.sh holds it.
 */
#include "cli/cli.h"
#include "cli/par/par.h"
#include "cli/render_report.h"
#include "scanplane/stream.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* What one band tells rank 0 besides its rows; then ntext bytes of point
 * file text and nz doubles (the points' z in line order). */
typedef struct band_meta {
    int j0, nrows;
    int first, last; /* the band's first and last non-empty line, -1: none */
    sp_occlude_stats st;
    size_t ntext, nz;
} band_meta;

/* A band computed by this process: meta + text + z in one buffer. */
typedef struct band_out {
    char *bytes;
    size_t len;
} band_out;

static sp_status band_points(sp_context *ctx, const sp_pointset *ps, band_meta *m,
                             const char *name, band_out *out)
{
    char *text = NULL;
    size_t ntext = 0;
    FILE *f = open_memstream(&text, &ntext);
    if (!f)
        return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory");
    int at = m->j0 - 1; /* as if the previous line had points: rank 0 fixes it */
    sp_status s = sp_hiro_put_lines(ctx, f, name, ps, m->j0, m->j0 + m->nrows - 1, &at);
    fclose(f);
    m->first = m->last = -1;
    m->nz = 0;
    for (int j = m->j0; j < m->j0 + m->nrows && j < ps->nlines; j++)
        if (ps->lines[j].count > 0) {
            m->first = m->first < 0 ? j : m->first;
            m->last = j;
            m->nz += (size_t)ps->lines[j].count;
        }
    m->ntext = ntext;
    out->len = sizeof *m + ntext + m->nz * sizeof(double);
    out->bytes = s ? NULL : malloc(out->len);
    if (!s && !out->bytes)
        s = sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory");
    if (!s) {
        memcpy(out->bytes, m, sizeof *m);
        memcpy(out->bytes + sizeof *m, text, ntext);
        double *z = (double *)malloc(m->nz ? m->nz * sizeof *z : 1);
        size_t k = 0;
        for (int j = m->j0; z && j < m->j0 + m->nrows && j < ps->nlines; j++)
            for (int i = 0; i < ps->lines[j].count; i++)
                z[k++] = ps->lines[j].pts[i].z;
        if (z)
            memcpy(out->bytes + sizeof *m + ntext, z, m->nz * sizeof *z);
        else
            s = sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory");
        free(z);
    }
    free(text);
    return s;
}

/* This process's band of the round: points, text, rows. */
static sp_status one_band(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                          const sp_occlude_opts *o, int frame, const char *name, int j0,
                          int nrows, float *rows, band_out *out)
{
    band_meta m;
    memset(&m, 0, sizeof m);
    m.j0 = j0;
    m.nrows = nrows;
    m.first = m.last = -1;
    out->bytes = NULL;
    out->len = 0;
    if (nrows <= 0) { /* no band for this process in this round */
        out->len = sizeof m;
        out->bytes = malloc(sizeof m);
        if (!out->bytes)
            return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory");
        memcpy(out->bytes, &m, sizeof m);
        return SP_OK;
    }
    sp_occlude_opts ob = *o;
    ob.scanplane_first = j0;
    ob.scanplane_count = nrows;
    sp_pointset ps;
    sp_status s = sp_occlude_scene(ctx, sc, d, frame, &ob, &ps, &m.st);
    if (s)
        return s;
    s = band_points(ctx, &ps, &m, name, out);
    if (!s)
        s = sp_fringe_rows(ctx, d, &ps, j0, nrows, rows);
    sp_pointset_free(&ps);
    return s;
}

/* Rank 0's side of the frame. */
typedef struct frame_sink {
    sp_atomic_file hiro;
    const char *hiro_name;
    int at;               /* the point file reader's scanplane           */
    sp_encode_stream *es; /* --stream: the fringe files; else rows to fr */
    double depth_sum;
    size_t points;
} frame_sink;

/* Band `m` (its text and z follow it in `bytes`) and its rows, in order. */
static sp_status sink_band(sp_context *ctx, frame_sink *k, const char *bytes,
                           const float *rows, sp_occlude_stats *st)
{
    band_meta m;
    memcpy(&m, bytes, sizeof m);
    if (m.nrows <= 0)
        return SP_OK;
    sp_cli_add_stats(st, &m.st);
    FILE *f = k->hiro.f;
    if (m.first == m.j0 && k->at != m.j0 - 1)
        fprintf(f, "scanplane %d\n", m.j0);
    if (m.ntext && fwrite(bytes + sizeof m, 1, m.ntext, f) != m.ntext)
        return sp_fail(ctx, SP_ERR_IO, "%s: write failed", k->hiro_name);
    k->at = m.last >= 0 ? m.last : k->at;
    const char *zp = bytes + sizeof m + m.ntext;
    for (size_t i = 0; i < m.nz; i++) {
        double z;
        memcpy(&z, zp + i * sizeof z, sizeof z);
        k->depth_sum += z; /* the frame's order: mean_depth's sum */
    }
    k->points += m.nz;
    return k->es ? sp_encode_stream_put(k->es, m.j0, m.nrows, rows) : SP_OK;
}

/* Rows per band: one round of N blocks, or with --stream bands of at most
 * a streaming band. */
static int band_rows(const sp_display *d, int procs, int stream)
{
    int b = (d->scanplanes + procs - 1) / procs;
    int s = sp_stream_band_lines(d);
    return stream && s < b ? s : b;
}

/* Every rank: the round's bands to rank 0 and rank 0's verdict on them. */
static sp_status round_gather(sp_context *ctx, const sp_display *d, frame_sink *k, int j0,
                              int band, const band_out *mine, const float *rows, float *all,
                              sp_occlude_stats *st)
{
    int procs = sp_par_size();
    size_t *counts = calloc((size_t)procs, sizeof *counts);
    if (!counts)
        return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory");
    for (int r = 0; r < procs; r++) {
        int a = j0 + r * band, n = d->scanplanes - a < band ? d->scanplanes - a : band;
        counts[r] = n > 0 ? (size_t)n * (size_t)d->samples : 0;
    }
    sp_status s = sp_par_gather_floats(ctx, rows, counts, all);
    char **bufs = NULL;
    size_t *lens = NULL;
    if (!s)
        s = sp_par_gather_bytes(ctx, mine->bytes, mine->len, &bufs, &lens);
    if (!s && sp_par_root()) {
        const float *at = all;
        for (int r = 0; r < procs && !s; r++) {
            const char *b = r == 0 ? mine->bytes : bufs ? bufs[r] : NULL;
            if (!b || (r > 0 && lens[r] < sizeof(band_meta)))
                s = sp_fail(ctx, SP_ERR_INTERNAL, "render: rank %d sent no band", r);
            else
                s = sink_band(ctx, k, b, at, st);
            at += counts[r];
        }
    }
    sp_par_free_bytes(bufs, lens);
    free(counts);
    /* rank 0's writing failed: every process stops here */
    if (sp_par_agree(ctx, s != SP_OK))
        return s ? s : SP_ERR_IO;
    return SP_OK;
}

/* Rank 0 opens the point file (and with formats the band-by-band encoder). */
static sp_status sink_open(sp_context *ctx, const sp_display *d, frame_sink *k,
                           const char *stem, const char *formats, const sp_encode_opts *eo)
{
    char paths[8][4200];
    const char *pp[8];
    int n = 0;
    if (formats) {
        char list[256];
        snprintf(list, sizeof list, "%s", formats);
        for (char *tok = strtok(list, ","); tok && n < 8; tok = strtok(NULL, ",")) {
            snprintf(paths[n], sizeof paths[n], "%s.%s", stem, tok);
            pp[n] = paths[n];
            n++;
        }
    }
    sp_status s = n > 0 ? sp_encode_stream_open(ctx, d, eo, pp, n, &k->es) : SP_OK;
    if (!s)
        s = sp_atomic_open(ctx, &k->hiro, k->hiro_name);
    if (!s && (s = sp_hiro_put_head(ctx, k->hiro.f, k->hiro_name)))
        sp_atomic_close(ctx, &k->hiro, 0);
    if (s) {
        sp_encode_stream_free(k->es);
        k->es = NULL;
    }
    return s;
}

sp_status sp_render_share_frame(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                                const sp_occlude_opts *o, int frame, const char *stem,
                                const char *formats, const sp_encode_opts *eo, float *fr,
                                sp_occlude_stats *st, double *depth, size_t *points)
{
    int procs = sp_par_size(), me = sp_par_rank(), root = sp_par_root();
    int band = band_rows(d, procs, formats != NULL);
    char hiro[4200];
    snprintf(hiro, sizeof hiro, "%s.hiro", stem);
    frame_sink k;
    memset(&k, 0, sizeof k);
    k.hiro_name = hiro;
    k.at = -1;
    memset(st, 0, sizeof *st);
    size_t row = (size_t)d->samples, round_rows = (size_t)band * (size_t)procs;
    float *rows = malloc((size_t)band * row * sizeof *rows);
    /* rank 0 receives a round: into the frame, or (--stream) a round buffer */
    float *round = root && formats ? malloc(round_rows * row * sizeof *round) : NULL;
    sp_status s = !rows || (root && formats && !round)
                      ? sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory for a band")
                      : SP_OK;
    if (!s && root)
        s = sink_open(ctx, d, &k, stem, formats, eo);
    int opened = root && !s;
    if (sp_par_agree(ctx, s != SP_OK))
        s = s ? s : SP_ERR_IO;
    for (int j0 = 0; !s && j0 < d->scanplanes; j0 += (int)round_rows) {
        int a = j0 + me * band, n = d->scanplanes - a < band ? d->scanplanes - a : band;
        band_out mine;
        sp_progress(ctx, "band", (double)j0 / d->scanplanes);
        s = one_band(ctx, sc, d, o, frame, hiro, a, n, rows, &mine);
        if (sp_par_agree(ctx, s != SP_OK))
            s = s ? s : SP_ERR_IO; /* another process failed: its message is in ctx */
        float *all = root ? (formats ? round : fr + (size_t)j0 * row) : NULL;
        if (!s)
            s = round_gather(ctx, d, &k, j0, band, &mine, rows, all, st);
        free(mine.bytes);
    }
    free(rows);
    free(round);
    if (opened) {
        if (!s)
            s = sp_hiro_put_tail(ctx, k.hiro.f, hiro, k.at, d->scanplanes);
        sp_status h = sp_atomic_close(ctx, &k.hiro, !s);
        s = s ? s : h;
        if (!s && k.es)
            s = sp_encode_stream_finish(k.es);
        sp_encode_stream_free(k.es);
    }
    *depth = k.points ? k.depth_sum / (double)k.points : 0.0;
    *points = k.points;
    return s;
}
