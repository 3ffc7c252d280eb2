/*
 * fuzz_display.c -- display files (YAML/JSON, sp_display_load): any bytes
 * through the whole guarded path (byte checks, the probe parse in the
 * worker, the parse here, the display keys); what it accepts must write
 * as JSON and load back to the same display.
 */
#include "fuzz_common.h"

static int same_display(const sp_display *a, const sp_display *b)
{
    return a->scanplanes == b->scanplanes && a->samples == b->samples &&
           a->pitch_mm == b->pitch_mm && a->wavelength_nm == b->wavelength_nm &&
           a->reference_angle_deg == b->reference_angle_deg &&
           a->scanplane_spacing_mm == b->scanplane_spacing_mm &&
           a->viewer_distance_mm == b->viewer_distance_mm && a->falloff == b->falloff &&
           a->intensity == b->intensity && a->reference_amplitude == b->reference_amplitude &&
           a->nyquist == b->nyquist;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sp_context *ctx = fz_ctx();
    const char *path = fz_file("display.yaml", data, size);
    sp_display d;
    sp_display_default(&d);
    if (sp_display_load(ctx, &d, path) != SP_OK)
        return 0;
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    FZ_ASSERT(m);
    fputs("{\"display\": ", m);
    sp_display_write_json(&d, m, 2);
    fputs("}\n", m);
    fclose(m);
    const char *back = fz_file("back.json", (const uint8_t *)text, len);
    free(text);
    sp_display e;
    sp_display_default(&e);
    FZ_ASSERT(sp_display_load(ctx, &e, back) == SP_OK);
    FZ_ASSERT(same_display(&d, &e));
    return 0;
}
