/*
 * fuzz_npy.c -- fringe files in .npy form (sp_fringe_read -> the .npy
 * reader, src/io/npy.c): any bytes; what it accepts must have the shape
 * its header and size promise, and write and read back bit for bit.
 */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sp_context *ctx = fz_ctx();
    const char *path = fz_file("fringe.npy", data, size);
    float *frame = NULL;
    int rows = 0, cols = 0;
    sp_display d;
    if (sp_fringe_read(ctx, path, &frame, &rows, &cols, &d) != SP_OK)
        return 0;
    FZ_ASSERT(rows >= 1 && cols >= 1 && (size_t)rows * (size_t)cols * 4 <= 2 * size);
    char back[512];
    snprintf(back, sizeof back, "%s/back.npy", fz_dir());
    FZ_ASSERT(sp_npy_write_f32(ctx, back, frame, rows, cols) == SP_OK);
    float *again = NULL;
    int r2, c2;
    FZ_ASSERT(sp_npy_read_f32(ctx, back, &again, &r2, &c2) == SP_OK);
    FZ_ASSERT(r2 == rows && c2 == cols);
    FZ_ASSERT(!memcmp(frame, again, (size_t)rows * (size_t)cols * sizeof *frame));
    free(again);
    free(frame);
    return 0;
}
