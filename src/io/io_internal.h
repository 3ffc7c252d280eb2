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

#endif
