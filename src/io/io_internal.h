/*
 * io_internal.h -- helpers shared by the files of src/io (not public).
 */
#ifndef SP_IO_INTERNAL_H
#define SP_IO_INTERNAL_H

#include "scanplane.h"

#include <stdint.h>
#include <stdio.h>

/* ---- the fringe encoders' parts (encode.c), shared with the band-by-band
 * encoder (encode_stream.c) so that both write the same bytes ---- */
typedef enum { SP_ENC_NONE, SP_ENC_NPY, SP_ENC_PNG, SP_ENC_RAW } sp_enc_kind;
/* The format of path by its extension (.npy .png .raw, any case). */
sp_enc_kind sp_enc_kind_of(const char *path);
/* The levels of n samples (sp_encode_level's arithmetic): out[i] for 8
 * bits, the big-endian pair out[2i], out[2i+1] for 16; on `threads`. */
void sp_enc_levels(const float *frame, size_t n, double lo, double hi, int bits, int threads,
                   unsigned char *out);
/* Order statistics by radix selection (sp_encode_range): the floats'
 * order-preserving 32-bit keys and back; hist[b] = the number of keys of
 * v[0..n-1] with (key >> shift) & 0xffff == b, among those whose top 16 bits
 * are `top` (shift 0) or all (shift 16), hist cleared first (-1: no
 * memory); the bucket holding rank *k, *k becoming the rank inside it. */
enum { SP_ENC_RADIX = 1 << 16 };
uint32_t sp_enc_sort_key(float v);
float sp_enc_key_value(uint32_t key);
int sp_enc_histogram(const float *v, size_t n, int shift, uint32_t top, size_t *hist,
                     int threads);
uint32_t sp_enc_find_bucket(const size_t *hist, size_t *k);
/* Minimum, maximum and the first non-finite sample (count when none) of
 * v[0..count-1], count >= 1 (sp_encode_range and the streamed encoder). */
size_t sp_enc_scan_range(const float *v, size_t count, int threads, float *mnp, float *mxp);
/* The tEXt chunks of a fringe PNG (keys[i] = values[i], n of them). */
typedef struct sp_enc_text {
    int n;
    const char *keys[32], *values[32];
    char key_buf[24][80], value_buf[24][64], lo[40], hi[40];
} sp_enc_text;
void sp_enc_png_text(const sp_display *d, double lo, double hi, int bits, sp_enc_text *t);
/* The sidecars of paths[0..n-1] (one per stem) for the mapping [lo, hi]. */
sp_status sp_enc_sidecars(sp_context *ctx, const sp_display *d, const char *const *paths,
                          int n, int bits, double lo, double hi);
/* .npy pieces (npy.c): the 1.0 header of a rows x cols array of descr, and
 * n float32 values, little-endian; 1 on success, 0 on a write error. */
int sp_npy_put_header(FILE *f, const char *descr, int rows, int cols);
int sp_npy_put_values(FILE *f, const float *data, size_t n);

/* A decoded greyscale PNG: pixels row-major, row 0 at the top, 1 byte per
 * pixel (bits 8) or 2 big-endian bytes (bits 16); its tEXt chunks. */
typedef struct sp_png_image {
    int rows, cols, bits;
    unsigned char *pixels;
    int ntext;
    char **keys, **values;
} sp_png_image;

/* Read an 8/16-bit greyscale PNG; *im owned by the caller
 * (sp_png_image_free, also safe after a failure). */
sp_status sp_png_read_gray(sp_context *ctx, const char *path, sp_png_image *im);
void sp_png_image_free(sp_png_image *im);
/* The grey level (0..2^bits-1) at (r, c). */
unsigned sp_png_pixel(const sp_png_image *im, int r, int c);

/* Bounded line reading (lineread.c): sp_lines_next gives the next line
 * (with its '\n', NUL-terminated, in r->line, r->len bytes, line number
 * r->number) and returns 1, 0 at the end of the stream, or -1 with r->why
 * (r->number is then the line at fault):
 * a line longer than max_line bytes, a NUL byte (line r->number), a read
 * error (errno in r->err) or no memory.  Never more than max_line bytes
 * are held, whatever the stream. */
#define SP_LINES_CHUNK 65536
typedef enum { SP_LINES_TOO_LONG = 1, SP_LINES_NUL, SP_LINES_READ_ERROR,
               SP_LINES_NOMEM } sp_lines_why;
typedef struct sp_lines {
    FILE *f;
    size_t max;
    char *line;
    size_t len, cap;
    long number;
    unsigned char *buf;
    size_t at, end;
    sp_lines_why why;
    int err;
} sp_lines;
void sp_lines_init(sp_lines *r, FILE *f, size_t max_line);
int sp_lines_next(sp_lines *r);
void sp_lines_free(sp_lines *r);

/* Facets in point files (hiro_facet.c).  Parse `facet X2 Z2 [tilt PSI]`
 * starting at token `first` (1-based) of a line of ntok tokens into *e
 * (which becomes SP_EMIT_FACET); errors "name:line: field N (what): ...". */
sp_status sp_hiro_parse_facet(sp_context *ctx, const char *name, long line, char **tok,
                              int ntok, int first, sp_emitter *e);
/* Why e cannot be written (NULL when it can, or is a point). */
const char *sp_hiro_facet_problem(const sp_emitter *e, int strict);
/* Append " facet X2 Z2 [tilt PSI]" for a facet; nothing for a point. */
void sp_hiro_write_facet(FILE *f, const sp_emitter *e);

/* A greyscale PNG from levels already quantised (png_par.c): rows x cols
 * bytes (bits 8) or big-endian byte pairs (bits 16), row 0 at the top, with
 * tEXt chunks keys[i] = values[i]; filtered and deflated on `threads`
 * threads (the file does not depend on their number), atomically. */
sp_status sp_png_write_levels(sp_context *ctx, const char *path, const unsigned char *levels,
                              int rows, int cols, int bits, const char *const *keys,
                              const char *const *values, int ntext, int threads);

/* The same PNG written as its rows arrive: open (signature, header, text),
 * then rows in lots of whole deflate bands (nrows a multiple of
 * sp_png_band_rows(cols, bits), or the lot that ends the image), then close
 * (commit != 0: the end of the image, the file named atomically; 0: the
 * file dropped).  The bytes are those of sp_png_write_levels, whatever the
 * lots.  Close after any failure of open's successors, too. */
typedef struct sp_png_stream {
    sp_atomic_file a;
    int rows, cols, bits, threads;
    int per;            /* rows of one deflate band            */
    int next;           /* the next row expected               */
    size_t rowbytes;
    unsigned char *idat; /* the IDAT chunk being filled         */
    size_t used;
    unsigned long adler; /* Adler-32 of the filtered rows so far */
    int ok;              /* no write failed                      */
} sp_png_stream;
sp_status sp_png_stream_open(sp_context *ctx, sp_png_stream *p, const char *path, int rows,
                             int cols, int bits, const char *const *keys,
                             const char *const *values, int ntext, int threads);
int sp_png_band_rows(int cols, int bits);
sp_status sp_png_stream_rows(sp_context *ctx, sp_png_stream *p, const unsigned char *levels,
                             int nrows);
sp_status sp_png_stream_close(sp_context *ctx, sp_png_stream *p, int commit);

/* Knotted amplitudes in point files (hiro_knots.c).  Parse `knots N a0 ...`
 * starting at token `first` (1-based) into *e (SP_AMP_KNOTS, knots in
 * *scratch, grown as needed and owned by the caller, to be copied by
 * sp_pointset_add); errors "name:line: field N (what): ...". */
sp_status sp_hiro_parse_knots(sp_context *ctx, const char *name, long line, char **tok,
                              int ntok, int first, sp_emitter *e, double **scratch,
                              long *cap);
/* Why e's knots cannot be written (NULL when they can, or e has none). */
const char *sp_hiro_knots_problem(const sp_emitter *e, int strict);
/* Append " knots N a0 ... aN-1" for a knotted amplitude; nothing else. */
void sp_hiro_write_knots(FILE *f, const sp_emitter *e);

#endif
