/*
 * io_internal.h -- helpers shared by the files of src/io (not public).
 */
#ifndef SP_IO_INTERNAL_H
#define SP_IO_INTERNAL_H

#include "scanplane.h"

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
