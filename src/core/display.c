/*
 * display.c -- the display model: configuration keys, presets, validation,
 * geometry and the Nyquist (anti-aliasing) interval of a point.
 *
 * Presets (figures and sources in README "Display presets"):
 *   mark1      MIT Mark I, 64 lines x 32768 samples at 1 um, 632.8 nm HeNe.
 *   mark1-192  Mark I rebuilt with 192 lines, same line length.
 *   mark2      MIT Mark II, 144 lines x 262144 samples, ~150 mm wide image
 *              (pitch 150 mm / 262144 = 0.572 um), 75 mm tall.
 * Each computes clean fringes: the single-sideband Nyquist band with the
 * reference tilted to centre it on the hologram normal, so that the virtual
 * image and its twin leave the hologram on opposite sides and every eye in
 * the view zone can be shown the image alone.  `<preset>-seed` is the same
 * geometry with the seed's fringe rule (both sidebands, reference at 0
 * degrees: the twin overlaps the image), i.e. what the seed computed.
 */
#include "core/nyquist.h"
#include "core/suggest.h"
#include "core/yaml.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stddef.h>

/* The seed's Mark I geometry and fringe rule (preset mark1-seed). */
static void mark1_seed(sp_display *d)
{
    d->scanplanes = 64;
    d->samples = 32768;
    d->pitch_mm = 0.001;
    d->wavelength_nm = 632.8;
    d->reference_angle_deg = 0.0;
    d->scanplane_spacing_mm = 0.4;  /* 64 lines over a ~25 mm tall image */
    d->viewer_distance_mm = 600.0;
    d->falloff = SP_FALLOFF_INVERSE_R;
    d->intensity = SP_INTENSITY_BIPOLAR;
    d->reference_amplitude = 1.0;
    d->nyquist = SP_NYQUIST_SEED;
}

double sp_display_centred_reference_deg(const sp_display *d)
{
    /* single-sideband band s in [sin theta, sin theta + lambda / (2 pitch)]
     * centred on s = 0: sin theta = -lambda / (4 pitch) */
    double s = sp_display_lambda_mm(d) / (4.0 * d->pitch_mm);
    return s < 1.0 ? -asin(s) * 180.0 / M_PI : 0.0;
}

/* Clean fringes: single sideband, band centred on the hologram normal. */
static void single_sideband_centred(sp_display *d)
{
    d->nyquist = SP_NYQUIST_SINGLE_SIDEBAND;
    d->reference_angle_deg = sp_display_centred_reference_deg(d);
}

void sp_display_default(sp_display *d)
{
    mark1_seed(d);
    single_sideband_centred(d);
}

/* Geometry of a preset base name; 0 when unknown. */
static int preset_geometry(sp_display *d, const char *base)
{
    mark1_seed(d);
    if (!strcmp(base, "mark1"))
        return 1;
    if (!strcmp(base, "mark1-192")) {
        d->scanplanes = 192;
        d->scanplane_spacing_mm = 25.6 / 192.0;
        return 1;
    }
    if (!strcmp(base, "mark2")) {
        d->scanplanes = 144;
        d->samples = 262144;
        d->pitch_mm = 150.0 / 262144.0;
        d->scanplane_spacing_mm = 75.0 / 144.0;
        return 1;
    }
    return 0;
}

#define PRESET_LIST "mark1, mark1-192, mark2, mark1-seed, mark1-192-seed, mark2-seed"

sp_status sp_display_preset(sp_context *ctx, sp_display *d, const char *name)
{
    char base[64];
    size_t n = strlen(name);
    int seed = n > 5 && !strcmp(name + n - 5, "-seed");
    snprintf(base, sizeof base, "%.*s", (int)(seed ? n - 5 : n), name);
    sp_display tmp;
    if (n >= sizeof base || !preset_geometry(&tmp, base)) {
        static const char *const known[] = {"mark1", "mark1-192", "mark2", "mark1-seed",
                                            "mark1-192-seed", "mark2-seed", NULL};
        char hint[160];
        sp_did_you_mean(name, known, NULL, hint, sizeof hint);
        return sp_fail(ctx, SP_ERR_INVALID,
                       "preset: unknown display preset '%s'%s (" PRESET_LIST ")", name, hint);
    }
    if (!seed)
        single_sideband_centred(&tmp);
    *d = tmp;
    return SP_OK;
}

typedef enum { K_INT, K_POS, K_ANGLE, K_NONNEG, K_FALLOFF, K_INTENSITY,
               K_NYQUIST } key_kind;

typedef struct {
    const char *key;
    key_kind kind;
    size_t offset;
} display_key;

#define OFF(f) offsetof(sp_display, f)
static const display_key KEYS[] = {
    {"scanplanes", K_INT, OFF(scanplanes)},
    {"samples", K_INT, OFF(samples)},
    {"pitch_mm", K_POS, OFF(pitch_mm)},
    {"wavelength_nm", K_POS, OFF(wavelength_nm)},
    {"reference_angle_deg", K_ANGLE, OFF(reference_angle_deg)},
    {"scanplane_spacing_mm", K_POS, OFF(scanplane_spacing_mm)},
    {"viewer_distance_mm", K_POS, OFF(viewer_distance_mm)},
    {"falloff", K_FALLOFF, OFF(falloff)},
    {"intensity", K_INTENSITY, OFF(intensity)},
    {"reference_amplitude", K_NONNEG, OFF(reference_amplitude)},
    {"nyquist", K_NYQUIST, OFF(nyquist)},
};
#undef OFF
#define NKEYS (sizeof KEYS / sizeof KEYS[0])

/* Largest line count, line length and frame the library accepts: a frame
 * of float32 must stay addressable and allocatable (4 GiB). */
#define SP_MAX_SCANPLANES 65536L
#define SP_MAX_SAMPLES (1L << 26)
#define SP_MAX_FRAME (1L << 30)

static int pick(const char *v, const char *const *names, int n)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(v, names[i]))
            return i;
    return -1;
}

static const char *const FALLOFFS[] = {"inverse_r", "inverse_sqrt_r", "none"};
static const char *const INTENSITIES[] = {"bipolar", "full"};
static const char *const NYQUISTS[] = {"seed", "single_sideband"};

static sp_status set_enum(sp_context *ctx, int *field, const char *key,
                          const char *value, const char *const *names, int n)
{
    int i = pick(value, names, n);
    if (i < 0) {
        char list[128] = "";
        for (int j = 0; j < n; j++) {
            strcat(list, names[j]);
            if (j + 1 < n)
                strcat(list, ", ");
        }
        const char *known[8];
        for (int j = 0; j < n && j < 7; j++)
            known[j] = names[j];
        known[n < 7 ? n : 7] = NULL;
        char hint[96];
        return sp_fail(ctx, SP_ERR_INVALID, "%s: unknown value '%s'%s (one of: %s)",
                       key, value, sp_did_you_mean(value, known, NULL, hint, sizeof hint), list);
    }
    *field = i;
    return SP_OK;
}

static sp_status set_number(sp_context *ctx, void *field, const display_key *k,
                            const char *value)
{
    if (k->kind == K_INT) {
        long v;
        long hi = strcmp(k->key, "samples") ? SP_MAX_SCANPLANES : SP_MAX_SAMPLES;
        if (!sp_parse_long(value, &v))
            return sp_fail(ctx, SP_ERR_INVALID, "%s: '%s' is not an integer",
                           k->key, value);
        if (v < 1 || v > hi)
            return sp_fail(ctx, SP_ERR_INVALID, "%s: %ld is outside [1, %ld]",
                           k->key, v, hi);
        *(int *)field = (int)v;
        return SP_OK;
    }
    double v;
    if (!sp_parse_double(value, &v))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: '%s' is not a finite number",
                       k->key, value);
    if (k->kind == K_POS && !(v > 0))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: must be positive, not %g",
                       k->key, v);
    if (k->kind == K_NONNEG && !(v >= 0))
        return sp_fail(ctx, SP_ERR_INVALID, "%s: must not be negative (%g)",
                       k->key, v);
    if (k->kind == K_ANGLE && !(fabs(v) < 90.0))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "%s: %g leaves no usable frequency band (|angle| must be < 90)",
                       k->key, v);
    *(double *)field = v;
    return SP_OK;
}

/* 1 when the reference angle is the centred one for the current pitch and
 * wavelength (as the presets set it). */
static int reference_is_centred(const sp_display *d)
{
    double c = sp_display_centred_reference_deg(d);
    return c != 0.0 && fabs(d->reference_angle_deg - c) <= 1e-12 * fabs(c);
}

static sp_status set_key(sp_context *ctx, sp_display *d, const char *key,
                         const char *value);

sp_status sp_display_set(sp_context *ctx, sp_display *d, const char *key,
                         const char *value)
{
    if (!strcmp(key, "preset"))
        return sp_display_preset(ctx, d, value);
    /* A centred reference follows pitch and wavelength, so that e.g.
     * `preset: mark1` + `wavelength_nm: 532` stays centred; an explicit
     * reference_angle_deg (any other value) is kept. */
    int follow = (!strcmp(key, "pitch_mm") || !strcmp(key, "wavelength_nm")) &&
                 reference_is_centred(d);
    sp_status s = set_key(ctx, d, key, value);
    if (!s && follow)
        d->reference_angle_deg = sp_display_centred_reference_deg(d);
    return s;
}

static sp_status set_key(sp_context *ctx, sp_display *d, const char *key,
                         const char *value)
{
    for (size_t i = 0; i < NKEYS; i++) {
        const display_key *k = &KEYS[i];
        if (strcmp(k->key, key))
            continue;
        void *field = (char *)d + k->offset;
        switch (k->kind) {
        case K_FALLOFF:
            return set_enum(ctx, field, key, value, FALLOFFS, 3);
        case K_INTENSITY:
            return set_enum(ctx, field, key, value, INTENSITIES, 2);
        case K_NYQUIST:
            return set_enum(ctx, field, key, value, NYQUISTS, 2);
        default:
            return set_number(ctx, field, k, value);
        }
    }
    const char *names[NKEYS + 2];
    for (size_t i = 0; i < NKEYS; i++)
        names[i] = KEYS[i].key;
    names[NKEYS] = "preset";
    names[NKEYS + 1] = NULL;
    char hint[96];
    return sp_fail(ctx, SP_ERR_INVALID,
                   "%s: unknown display key%s (known: scanplanes, samples, pitch_mm, "
                   "wavelength_nm, reference_angle_deg, scanplane_spacing_mm, "
                   "viewer_distance_mm, falloff, intensity, reference_amplitude, "
                   "nyquist, preset)",
                   key, sp_did_you_mean(key, names, NULL, hint, sizeof hint));
}

/* The band of s = sin(direction from the point to the sample), s in
 * [s_lo, s_hi], where the fringe frequency f = (s - sin theta)/lambda obeys
 * the Nyquist policy. */
static void nyquist_band(const sp_display *d, double *s_lo, double *s_hi)
{
    double st = sin(d->reference_angle_deg * M_PI / 180.0);
    double half = sp_display_lambda_mm(d) / (2.0 * d->pitch_mm); /* lambda f_N */
    *s_lo = d->nyquist == SP_NYQUIST_SINGLE_SIDEBAND ? st : st - half;
    *s_hi = st + half;
    if (*s_lo < -1.0)
        *s_lo = -1.0;
    if (*s_hi > 1.0)
        *s_hi = 1.0;
}

sp_status sp_display_validate(sp_context *ctx, const sp_display *d)
{
    if (d->scanplanes < 1 || d->scanplanes > SP_MAX_SCANPLANES)
        return sp_fail(ctx, SP_ERR_INVALID, "scanplanes: %d is outside [1, %ld]",
                       d->scanplanes, SP_MAX_SCANPLANES);
    if (d->samples < 1 || d->samples > SP_MAX_SAMPLES)
        return sp_fail(ctx, SP_ERR_INVALID, "samples: %d is outside [1, %ld]",
                       d->samples, SP_MAX_SAMPLES);
    if ((long)d->scanplanes * d->samples > SP_MAX_FRAME)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "scanplanes x samples: %ld samples per frame exceeds %ld",
                       (long)d->scanplanes * d->samples, SP_MAX_FRAME);
    const struct { const char *k; double v; } pos[] = {
        {"pitch_mm", d->pitch_mm},
        {"wavelength_nm", d->wavelength_nm},
        {"scanplane_spacing_mm", d->scanplane_spacing_mm},
        {"viewer_distance_mm", d->viewer_distance_mm}};
    for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
        if (!(pos[i].v > 0) || !isfinite(pos[i].v))
            return sp_fail(ctx, SP_ERR_INVALID, "%s: must be positive, not %g",
                           pos[i].k, pos[i].v);
    if (!(d->reference_amplitude >= 0) || !isfinite(d->reference_amplitude))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "reference_amplitude: must not be negative (%g)",
                       d->reference_amplitude);
    if (!(fabs(d->reference_angle_deg) < 90.0))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "reference_angle_deg: %g leaves no usable frequency band",
                       d->reference_angle_deg);
    double s_lo, s_hi;
    nyquist_band(d, &s_lo, &s_hi);
    if (!(s_hi - s_lo > 1e-9))
        return sp_fail(ctx, SP_ERR_INVALID,
                       "reference_angle_deg: %g leaves no usable frequency band "
                       "at pitch_mm %g and wavelength_nm %g",
                       d->reference_angle_deg, d->pitch_mm, d->wavelength_nm);
    if ((unsigned)d->falloff > SP_FALLOFF_NONE)
        return sp_fail(ctx, SP_ERR_INVALID, "falloff: unknown value");
    if ((unsigned)d->intensity > SP_INTENSITY_FULL)
        return sp_fail(ctx, SP_ERR_INVALID, "intensity: unknown value");
    if ((unsigned)d->nyquist > SP_NYQUIST_SINGLE_SIDEBAND)
        return sp_fail(ctx, SP_ERR_INVALID, "nyquist: unknown value");
    return SP_OK;
}

/* The key named `key`, or NULL. */
static const display_key *find_key(const char *key)
{
    for (size_t i = 0; i < NKEYS; i++)
        if (!strcmp(KEYS[i].key, key))
            return &KEYS[i];
    return NULL;
}

sp_status sp_display_from_yaml(sp_context *ctx, sp_display *d,
                               struct fy_node *map, const char *path)
{
    if (!map || !fy_node_is_mapping(map))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, map,
                            "'display' must be a mapping of display keys");
    /* A preset is applied first, whatever its position, so that the other
     * keys of the same mapping override it. */
    struct fy_node *preset = sp_yaml_lookup(map, "preset");
    char val[256], key[128];
    if (preset) {
        sp_status s = sp_yaml_text(ctx, path, preset, "preset", val, sizeof val);
        if (!s && (s = sp_display_preset(ctx, d, val)))
            return sp_yaml_fail(ctx, s, path, preset, "%s", ctx->error);
        if (s)
            return s;
    }
    void *it = NULL;
    struct fy_node_pair *p;
    while ((p = fy_node_mapping_iterate(map, &it))) {
        sp_yaml_key(p, key, sizeof key);
        if (!strcmp(key, "preset"))
            continue;
        struct fy_node *v = fy_node_pair_value(p);
        const display_key *k = find_key(key);
        /* numbers must be plain (the numeric kinds come first in key_kind) */
        sp_status s = k && k->kind <= K_NONNEG
                          ? sp_yaml_plain(ctx, path, v, key,
                                          k->kind == K_INT ? "an integer" : "a number")
                          : SP_OK;
        if (!s)
            s = sp_yaml_text(ctx, path, v, key, val, sizeof val);
        if (s)
            return s;
        s = sp_display_set(ctx, d, key, val);
        if (s) {
            char msg[SP_ERROR_MAX];
            snprintf(msg, sizeof msg, "%s", ctx->error);
            return sp_yaml_fail(ctx, s, path, fy_node_pair_key(p), "display %s", msg);
        }
    }
    return SP_OK;
}

sp_status sp_display_load(sp_context *ctx, sp_display *d, const char *path)
{
    struct fy_document *doc;
    sp_status s = sp_yaml_load(ctx, path, &doc);
    if (s)
        return s;
    struct fy_node *root = fy_document_root(doc);
    struct fy_node *map = root && fy_node_is_mapping(root)
                              ? sp_yaml_lookup(root, "display")
                              : NULL;
    /* A bare mapping of display keys is accepted as well. */
    if (!map)
        map = root;
    if (!map)
        s = sp_fail(ctx, SP_ERR_PARSE, "%s: empty file, expected a 'display:' mapping",
                    path);
    else
        s = sp_display_from_yaml(ctx, d, map, path);
    if (!s && (s = sp_display_validate(ctx, d))) {
        char msg[SP_ERROR_MAX];
        snprintf(msg, sizeof msg, "%s", ctx->error);
        s = sp_fail(ctx, s, "%s: display %s", path, msg);
    }
    fy_document_destroy(doc);
    return s;
}

/* Shortest of %.15g / %.17g that reads back to exactly v. */
static void put_number(FILE *f, double v)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.15g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, sizeof buf, "%.17g", v);
    fputs(buf, f);
}

void sp_display_write_json(const sp_display *d, FILE *f, int indent)
{
    const char *pad = "                ";
    int n = indent < 16 ? indent : 16;
    const struct { const char *k; double v; } nums[] = {
        {"pitch_mm", d->pitch_mm},
        {"wavelength_nm", d->wavelength_nm},
        {"reference_angle_deg", d->reference_angle_deg},
        {"scanplane_spacing_mm", d->scanplane_spacing_mm},
        {"viewer_distance_mm", d->viewer_distance_mm},
        {"reference_amplitude", d->reference_amplitude}};
    fprintf(f, "{\n");
    fprintf(f, "%.*s\"scanplanes\": %d,\n", n, pad, d->scanplanes);
    fprintf(f, "%.*s\"samples\": %d,\n", n, pad, d->samples);
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++) {
        fprintf(f, "%.*s\"%s\": ", n, pad, nums[i].k);
        put_number(f, nums[i].v);
        fputs(",\n", f);
    }
    fprintf(f, "%.*s\"falloff\": \"%s\",\n", n, pad, FALLOFFS[d->falloff]);
    fprintf(f, "%.*s\"intensity\": \"%s\",\n", n, pad, INTENSITIES[d->intensity]);
    fprintf(f, "%.*s\"nyquist\": \"%s\"\n", n, pad, NYQUISTS[d->nyquist]);
    fprintf(f, "%.*s}", n > 2 ? n - 2 : 0, pad);
}

double sp_display_lambda_mm(const sp_display *d) { return d->wavelength_nm * 1e-6; }

double sp_display_k(const sp_display *d) { return 2.0 * M_PI / sp_display_lambda_mm(d); }

double sp_display_sample_x(const sp_display *d, int i)
{
    return (i - 0.5 * (d->samples - 1)) * d->pitch_mm;
}

double sp_display_scanplane_y(const sp_display *d, int j)
{
    return (0.5 * (d->scanplanes - 1) - j) * d->scanplane_spacing_mm;
}

void sp_display_extent(const sp_display *d, double *x_lo, double *x_hi)
{
    *x_hi = 0.5 * d->samples * d->pitch_mm;
    *x_lo = -*x_hi;
}


sp_nyquist_band sp_nyquist_band_of(const sp_display *d)
{
    sp_nyquist_band b;
    nyquist_band(d, &b.s_lo, &b.s_hi);
    b.q_lo = sqrt(1.0 - b.s_lo * b.s_lo);
    b.q_hi = sqrt(1.0 - b.s_hi * b.s_hi);
    b.ok = b.s_hi > b.s_lo;
    return b;
}


int sp_nyquist_interval(const sp_display *d, double x0, double z0,
                        double *x_lo, double *x_hi)
{
    sp_nyquist_band b = sp_nyquist_band_of(d);
    return sp_nyquist_interval_in(&b, x0, z0, x_lo, x_hi);
}
