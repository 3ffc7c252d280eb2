/*
 * encode.h -- fringe frames (float32, rows = scanplanes, row 0 = top) ->
 * files: the display's 8-bit stream (.raw), PNG (8 or 16 bit) and .npy
 * float32; each records the display parameters that made it.  And back:
 * any of those files -> a frame plus its display, for the viewer.
 *
 * Every writer is atomic: it writes an unnamed temporary file and names it
 * <path> only when complete, so a failed or killed run never leaves a file
 * that looks finished (sp_atomic_open below).
 */
#ifndef SCANPLANE_ENCODE_H
#define SCANPLANE_ENCODE_H

#include "../scanplane.h"

SP_BEGIN_DECLS

/* Options of the quantised encodings (raw and png). */
typedef struct sp_encode_opts {
    double clip_percentile; /* 0: map [min, max] of the frame; p > 0: map the
                               [p, 100 - p] percentiles, clipping outside    */
    int png_bits;           /* 8 or 16                                        */
} sp_encode_opts;

void sp_encode_opts_default(sp_encode_opts *o);

/*
 * Write `frame` (d->scanplanes x d->samples) to each of paths[0..n-1], the
 * format chosen by extension (.npy, .png, .raw), plus the sidecar
 * <stem>.json (stem = path without its extension) holding the display and
 * the encoding of each file written with that stem (see README "Fringe
 * files").  All or nothing: the data files and sidecars appear together or
 * not at all (one commit group, inside the caller's when one is open).
 */
sp_status sp_encode_write(sp_context *ctx, const sp_display *d,
                          const float *frame, const sp_encode_opts *o,
                          const char *const *paths, int n);

/*
 * Every check sp_encode_write makes before writing, without the frame: known
 * extensions, writable folders, no output (or its sidecar) that is a
 * folder, the options, and the PNG size limit (SP_PNG_MAX_SIDE columns and
 * rows).  Call it before computing the frame, so that a bad output is
 * refused before any work.
 */
#define SP_PNG_MAX_SIDE (1 << 24)
/* One output path, before any work: a file name (not a folder, not too
 * long) in a folder that exists and takes files. */
sp_status sp_output_check(sp_context *ctx, const char *path);
sp_status sp_encode_check(sp_context *ctx, const sp_display *d, const sp_encode_opts *o,
                          const char *const *paths, int n);

/*
 * Write an object field frame from sp_fringe_field_frame (d->scanplanes x
 * d->samples complex values, field[2 (j samples + i)] = Re, + 1 = Im) to
 * `path`, which must end in .npy: a complex64 array (scanplanes, samples),
 * row 0 = top scanplane, plus the sidecar <stem>.json
 *   {"format": "scanplane-field", "version": 1, "quantity": ..., "dtype":
 *    "complex64", "shape": [rows, cols], ..., "display": {...}}
 * stating exactly what it holds (docs/io.md "Object field files").  `backend`
 * is recorded.  All-or-nothing, atomically.
 */
sp_status sp_field_write(sp_context *ctx, const sp_display *d, const float *field,
                         sp_backend backend, const char *path);

/*
 * Read a fringe file written by sp_encode_write: .npy (float32 as stored),
 * .png or .raw (bytes mapped back to intensity through the recorded
 * mapping).  The display comes from the sidecar (or the PNG's text chunks).
 * *frame is malloc'd (rows x cols floats), freed by the caller.
 */
sp_status sp_fringe_read(sp_context *ctx, const char *path, float **frame,
                         int *rows, int *cols, sp_display *d);

/*
 * The intensity interval [*lo, *hi] that the quantised encodings map onto
 * levels 0..2^bits-1, global per frame: the frame's min and max, or with
 * clip_percentile p > 0 its p-th and (100-p)-th percentiles (linear
 * interpolation between order statistics, as numpy.percentile's default).
 * Fails on a non-finite sample or p outside [0, 50).
 */
sp_status sp_encode_range(sp_context *ctx, const float *frame, size_t n,
                          double clip_percentile, double *lo, double *hi);
/* The level of intensity v: floor(maxv * clamp((v - lo)/(hi - lo), 0, 1)
 * + 0.5) (round half up); 0 when hi <= lo.  maxv = 255 or 65535. */
unsigned sp_encode_level(double v, double lo, double hi, unsigned maxv);
/* The intensity a level decodes to: lo + level / maxv * (hi - lo). */
double sp_decode_level(unsigned level, double lo, double hi, unsigned maxv);

/*
 * Point files against a display: SP_ERR_RANGE when a point lies in a
 * scanplane >= d->scanplanes (the message names `name`, the scanplane and
 * the display's line count).  Empty lines beyond the display are fine.
 */
sp_status sp_hiro_check_display(sp_context *ctx, const char *name,
                                const sp_pointset *ps, const sp_display *d);

/* Low-level writers, shared with the other stages (view, preview).      */

/* A float32 C-order 2-D .npy array (rows x cols), atomically. */
sp_status sp_npy_write_f32(sp_context *ctx, const char *path,
                           const float *data, int rows, int cols);
/* A complex64 C-order 2-D .npy array (dtype '<c8'): data[2 (r cols + c)]
 * = real part, data[2 (r cols + c) + 1] = imaginary part, atomically. */
sp_status sp_npy_write_c64(sp_context *ctx, const char *path,
                           const float *data, int rows, int cols);
/* Read a 2-D float32 (or float64, converted) .npy; *data malloc'd. */
sp_status sp_npy_read_f32(sp_context *ctx, const char *path, float **data,
                          int *rows, int *cols);

/* A greyscale PNG (8 or 16 bit) from values already in [0, 1] (clamped),
 * row 0 at the top, with optional tEXt chunks (keys[i] = values[i]). */
sp_status sp_png_write_gray(sp_context *ctx, const char *path,
                            const float *data, int rows, int cols, int bits,
                            const char *const *keys, const char *const *values,
                            int ntext);
/* An 8-bit RGB PNG, rgb[3 * (row * cols + col)], row 0 at the top. */
sp_status sp_png_write_rgb(sp_context *ctx, const char *path,
                           const unsigned char *rgb, int rows, int cols);

/*
 * Atomic file writing (docs/robustness.md "Outputs"): open an unnamed
 * temporary file in path's folder (O_TMPFILE; where the file system has
 * none, "<path>.tmp.<pid>.XXXXXX"), so that a killed run leaves nothing...
 */
typedef struct sp_atomic_file {
    FILE *f;
    char tmp[4096];  /* the temporary's name, "" while it has none */
    char path[4096];
    int fd;          /* f's descriptor                             */
    int unnamed;     /* 1 while the file has no name (O_TMPFILE)   */
} sp_atomic_file;
sp_status sp_atomic_open(sp_context *ctx, sp_atomic_file *a, const char *path);
/* ...then (commit != 0) fflush + fsync, name it and rename it over path,
 * fsync the folder; or (commit == 0) drop it.  Inside a commit group
 * (below) a committed file is only handed to the group. */
sp_status sp_atomic_close(sp_context *ctx, sp_atomic_file *a, int commit);

/*
 * Commit groups: every file committed through the atomic writer between
 * sp_commit_begin(ctx) and sp_commit_end(ctx, ok) appears at the end, all
 * together, when ok and nothing in the group failed; otherwise none
 * appears.  Groups nest: only the outermost end publishes, and an inner
 * end with ok == 0 drops only the files of that inner level (an optional
 * part, like a picture that could not be made, fails alone; a caller that
 * passes the failure on ends its own level with ok == 0).  Use one for
 * every result made of several files (a fringe and its sidecar, a
 * frame's outputs, a sweep).  Typical use:
 *     sp_commit_begin(ctx);
 *     s = write_a(...); if (!s) s = write_b(...);
 *     sp_status c = sp_commit_end(ctx, s == SP_OK);
 *     return s ? s : c;
 */
sp_status sp_commit_begin(sp_context *ctx);
sp_status sp_commit_end(sp_context *ctx, int ok);

SP_END_DECLS
#endif
