/*
 * fuzz_display.c -- display files (YAML/JSON, sp_display_load): any bytes
 * through the whole guarded path (byte checks, the probe parse in the
 * worker, the parse here, the display keys); what it accepts must write
 * as JSON and read back to the same display.
 */
#include "fuzz_common.h"
#include "core/yaml.h"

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

/* d written as JSON and read back to the same display.  The text is our
 * own, so it is parsed here directly (libfyaml, then the display keys and
 * the validation sp_display_load applies) rather than through a file, the
 * byte checks and the guarded worker again: those are what the fuzzed
 * input has just been through. */
static int reads_back(sp_context *ctx, const sp_display *d)
{
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    FZ_ASSERT(m);
    fputs("{\"display\": ", m);
    sp_display_write_json(d, m, 2);
    fputs("}\n", m);
    fclose(m);
    struct fy_document *doc = fy_document_build_from_string(NULL, text, len);
    FZ_ASSERT(doc);
    struct fy_node *map = sp_yaml_lookup(fy_document_root(doc), "display");
    sp_display e;
    sp_display_default(&e);
    int ok = map && sp_display_from_yaml(ctx, &e, map, "back.json") == SP_OK &&
             sp_display_validate(ctx, &e) == SP_OK && same_display(d, &e);
    fy_document_destroy(doc);
    free(text);
    return ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sp_context *ctx = fz_ctx();
    const char *path = fz_file("display.yaml", data, size);
    sp_display d;
    sp_display_default(&d);
    if (sp_display_load(ctx, &d, path) != SP_OK)
        return 0;
    FZ_ASSERT(reads_back(ctx, &d));
    return 0;
}
