/*
 * stream.h -- a frame band by band: the fringe of a band of consecutive
 * scanplanes (rows j0 .. j0 + nrows - 1) instead of the whole frame, so that
 * a frame can be computed in pieces: by several processes (`mpirun`,
 * docs/mpi.md) or one band after another.  With occlusion by bands
 * (sp_occlude_opts.scanplane_first / scanplane_count, occlude.h) the band
 * needs the points of its own lines only.
 *
 * Every line is computed as in the whole frame, so the rows are those of
 * the whole-frame calls, bit for bit, whatever the band and the thread
 * count (tests/stream/test_stream_rows.c).
 *
 * Owner: engineer "mpi".  The library knows nothing of MPI: the
 * distribution over processes is in the program (src/cli/par/).
 */
#ifndef SCANPLANE_STREAM_H
#define SCANPLANE_STREAM_H

#include "../scanplane.h"

#include <stdio.h>

SP_BEGIN_DECLS

/*
 * Rows j0 .. j0 + nrows - 1 of sp_fringe_frame (the same values, bit for
 * bit) into rows[(j - j0) * samples + i]; lines j >= ps->nlines are empty;
 * lines outside the band are neither read nor checked.  Parallel over the
 * band's lines with ctx->threads threads.  nrows >= 1 and the band within
 * the display's scanplanes, else SP_ERR_INVALID.
 */
sp_status sp_fringe_rows(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                         int j0, int nrows, float *rows);
/* The same for sp_fringe_field_frame: 2 floats (Re, Im) per sample. */
sp_status sp_fringe_field_rows(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                               int j0, int nrows, float *field);

/* The scanplanes of one band for display d: about 2^21 samples (8 MB of
 * float rows), at most 16 lines, at least 1 (Mark I: 8 of 64 lines, Mark
 * II: 8 of 144). */
int sp_stream_band_lines(const sp_display *d);

/* ---------------------------------------------------------------- */
/* Point files band by band (the bytes of sp_hiro_write, non-strict)  */
/* ---------------------------------------------------------------- */

/* The header comment; then lines j0..j1 of ps (each band in turn, *at: the
 * scanplane the reader is in, -1 before the first band); then the tail of a
 * frame of nlines lines.  The bytes of sp_hiro_write(ps, strict 0). */
sp_status sp_hiro_put_head(sp_context *ctx, FILE *f, const char *name);
sp_status sp_hiro_put_lines(sp_context *ctx, FILE *f, const char *name, const sp_pointset *ps,
                            int j0, int j1, int *at);
sp_status sp_hiro_put_tail(sp_context *ctx, FILE *f, const char *name, int at, int nlines);

/* ---------------------------------------------------------------- */
/* Fringe files band by band (the bytes of sp_encode_write)           */
/* ---------------------------------------------------------------- */

/*
 * The files of sp_encode_write(ctx, d, frame, o, paths, n), written from
 * the frame's rows as they are computed, band after band, so that the
 * frame is never held: open (every check of sp_encode_check; a temporary
 * file beside paths[0] that will hold the rows, removed from its folder at
 * once), put each band of rows in order (rows j0 .. j0 + nrows - 1, j0 =
 * the rows put so far: the range of the byte mapping is gathered, the rows
 * go to the temporary file), finish after the last row (the files and
 * sidecars, all or none, one commit group inside the caller's), free
 * (always; before finish it writes nothing).  Memory: one band of rows and
 * its levels (and with clip_percentile > 0 a few 512 KiB histograms),
 * whatever the frame's size.  The files are those of sp_encode_write byte
 * for byte (tests/stream/test_stream_encode.c).
 */
typedef struct sp_encode_stream sp_encode_stream;
sp_status sp_encode_stream_open(sp_context *ctx, const sp_display *d, const sp_encode_opts *o,
                                const char *const *paths, int n, sp_encode_stream **es);
sp_status sp_encode_stream_put(sp_encode_stream *es, int j0, int nrows, const float *rows);
sp_status sp_encode_stream_finish(sp_encode_stream *es);
void sp_encode_stream_free(sp_encode_stream *es);

SP_END_DECLS
#endif
