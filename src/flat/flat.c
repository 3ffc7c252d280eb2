/*
 * flat.c -- the flat handle interface (include/scanplane/flat.h) over the
 * library's stages, for foreign-function callers (python/scanplane).
 * Every call resolves to the same library function the CLI uses
 * (sp_display_set, sp_hiro_read, sp_occlude_scene, sp_fringe_frame,
 * sp_fringe_read, sp_view_render); this file only converts between the
 * flat arrays and the library's structs and checks what comes in.
 */
#include "scanplane/flat.h"

#include "core/suggest.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

struct sp_flat {
    sp_context ctx;
    sp_display display;
    sp_occlude_opts occ;
    sp_view_opts view;
    sp_scene scene;
    int have_scene;
    sp_pointset points;
    float *frame;           /* from sp_flat_fringe_read */
    int frame_rows, frame_cols;
    sp_view_image image;
    char *json;             /* sp_flat_display_json     */
};

/* Largest scanplane index a point row may name (scanplanes in [1, 65536]). */
#define FLAT_MAX_SCANPLANE 65535

sp_flat *sp_flat_new(void)
{
    sp_flat *h = calloc(1, sizeof *h);
    if (!h)
        return NULL;
    sp_context_init(&h->ctx);
    h->ctx.threads = 0;
    sp_display_default(&h->display);
    sp_flat_options_reset(h);
    if (sp_pointset_init(&h->points, 0)) {
        free(h);
        return NULL;
    }
    return h;
}

void sp_flat_free(sp_flat *h)
{
    if (!h)
        return;
    if (h->have_scene)
        sp_scene_free(&h->scene);
    sp_pointset_free(&h->points);
    free(h->frame);
    sp_view_image_free(&h->image);
    free(h->json);
    free(h);
}

const char *sp_flat_error(const sp_flat *h) { return h ? h->ctx.error : "no handle"; }

/* Every call starts with a clean message and a handle check. */
#define FLAT_BEGIN(h)                                                          \
    do {                                                                       \
        if (!(h))                                                              \
            return SP_ERR_INVALID;                                             \
        (h)->ctx.error[0] = '\0';                                              \
    } while (0)

static sp_status need(sp_flat *h, const void *p, const char *what)
{
    return p ? SP_OK : sp_fail(&h->ctx, SP_ERR_INVALID, "%s: NULL pointer", what);
}

/* ------------------------------------------------------------------ */
/* Display                                                             */
/* ------------------------------------------------------------------ */

int sp_flat_display_reset(sp_flat *h)
{
    FLAT_BEGIN(h);
    sp_display_default(&h->display);
    return SP_OK;
}

int sp_flat_display_set(sp_flat *h, const char *key, const char *value)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, key, "display key");
    if (!s)
        s = need(h, value, "display value");
    if (s)
        return s;
    sp_display d = h->display; /* unchanged on failure */
    if ((s = sp_display_set(&h->ctx, &d, key, value)))
        return s;
    h->display = d;
    return SP_OK;
}

int sp_flat_display_load(sp_flat *h, const char *path)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, path, "display file");
    if (s)
        return s;
    sp_display d = h->display;
    if ((s = sp_display_load(&h->ctx, &d, path)))
        return s;
    h->display = d;
    return SP_OK;
}

int sp_flat_display_shape(sp_flat *h, int *scanplanes, int *samples)
{
    FLAT_BEGIN(h);
    sp_status s = sp_display_validate(&h->ctx, &h->display);
    if (s)
        return s;
    if (scanplanes)
        *scanplanes = h->display.scanplanes;
    if (samples)
        *samples = h->display.samples;
    return SP_OK;
}

const char *sp_flat_display_json(sp_flat *h)
{
    if (!h)
        return NULL;
    h->ctx.error[0] = '\0';
    free(h->json);
    h->json = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&h->json, &n);
    if (!f) {
        sp_fail(&h->ctx, SP_ERR_NOMEM, "display json: out of memory");
        return NULL;
    }
    sp_display_write_json(&h->display, f, 2);
    if (fclose(f)) {
        free(h->json);
        h->json = NULL;
        sp_fail(&h->ctx, SP_ERR_NOMEM, "display json: out of memory");
    }
    return h->json;
}

/* ------------------------------------------------------------------ */
/* Options by name                                                     */
/* ------------------------------------------------------------------ */

typedef enum { OPT_BOOL, OPT_INT, OPT_DOUBLE, OPT_SEED } opt_kind;

typedef struct {
    const char *key;
    opt_kind kind;
    size_t offset;
} opt_field;

static const opt_field OCC_FIELDS[] = {
    {"backface_cull", OPT_BOOL, offsetof(sp_occlude_opts, backface_cull)},
    {"z_min_mm", OPT_DOUBLE, offsetof(sp_occlude_opts, z_min_mm)},
    {"z_max_mm", OPT_DOUBLE, offsetof(sp_occlude_opts, z_max_mm)},
    {"x_min_mm", OPT_DOUBLE, offsetof(sp_occlude_opts, x_min_mm)},
    {"x_max_mm", OPT_DOUBLE, offsetof(sp_occlude_opts, x_max_mm)},
    {"merge_tol_mm", OPT_DOUBLE, offsetof(sp_occlude_opts, merge_tol_mm)},
    {"range_only", OPT_BOOL, offsetof(sp_occlude_opts, range_only)},
    {"geom_eps_mm", OPT_DOUBLE, offsetof(sp_occlude_opts, geom_eps_mm)},
    {"amplitude", OPT_DOUBLE, offsetof(sp_occlude_opts, amplitude)},
    {"random_phase", OPT_BOOL, offsetof(sp_occlude_opts, random_phase)},
    {"seed", OPT_SEED, offsetof(sp_occlude_opts, seed)},
    {"accelerate", OPT_BOOL, offsetof(sp_occlude_opts, accelerate)},
    {NULL, OPT_BOOL, 0}};

static const opt_field VIEW_FIELDS[] = {
    {"eye_x_mm", OPT_DOUBLE, offsetof(sp_view_opts, eye_x_mm)},
    {"eye_z_mm", OPT_DOUBLE, offsetof(sp_view_opts, eye_z_mm)},
    {"focus_mm", OPT_DOUBLE, offsetof(sp_view_opts, focus_mm)},
    {"pupil_mm", OPT_DOUBLE, offsetof(sp_view_opts, pupil_mm)},
    {"columns", OPT_INT, offsetof(sp_view_opts, columns)},
    {"x_min_mm", OPT_DOUBLE, offsetof(sp_view_opts, x_min_mm)},
    {"x_max_mm", OPT_DOUBLE, offsetof(sp_view_opts, x_max_mm)},
    {"virtual_only", OPT_BOOL, offsetof(sp_view_opts, virtual_only)},
    {NULL, OPT_BOOL, 0}};

/* A whole number in [lo, hi] from the whole of s. */
static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

static sp_status set_field(sp_context *ctx, const char *what, const opt_field *f,
                           void *base, const char *value)
{
    char *end;
    long v;
    void *p = (char *)base + f->offset;
    switch (f->kind) {
    case OPT_BOOL:
        if (!parse_long(value, 0, 1, &v))
            return sp_fail(ctx, SP_ERR_INVALID, "%s %s: expected 0 or 1, got '%s'", what,
                           f->key, value);
        *(int *)p = (int)v;
        return SP_OK;
    case OPT_INT:
        if (!parse_long(value, 0, 65536, &v))
            return sp_fail(ctx, SP_ERR_INVALID, "%s %s: expected a whole number in "
                           "[0, 65536], got '%s'", what, f->key, value);
        *(int *)p = (int)v;
        return SP_OK;
    case OPT_SEED: {
        unsigned long long u = strtoull(value, &end, 10);
        if (end == value || *end || value[0] == '-')
            return sp_fail(ctx, SP_ERR_INVALID, "%s %s: expected a whole number >= 0, "
                           "got '%s'", what, f->key, value);
        *(unsigned long long *)p = u;
        return SP_OK;
    }
    case OPT_DOUBLE: {
        double d = strtod(value, &end);
        if (end == value || *end || !isfinite(d))
            return sp_fail(ctx, SP_ERR_INVALID, "%s %s: expected a finite number, got "
                           "'%s'", what, f->key, value);
        *(double *)p = d;
        return SP_OK;
    }
    }
    return sp_fail(ctx, SP_ERR_INTERNAL, "%s %s: unknown option kind", what, f->key);
}

static sp_status set_named(sp_context *ctx, const char *what, const opt_field *fields,
                           void *base, const char *key, const char *value)
{
    const char *names[32];
    int n = 0;
    for (const opt_field *f = fields; f->key; f++) {
        if (!strcmp(f->key, key))
            return set_field(ctx, what, f, base, value);
        if (n < 31)
            names[n++] = f->key;
    }
    names[n] = NULL;
    char hint[128], list[512];
    return sp_fail(ctx, SP_ERR_INVALID, "unknown %s option '%s'%s (known: %s)", what, key,
                   sp_did_you_mean(key, names, NULL, hint, sizeof hint),
                   sp_join_words(names, list, sizeof list));
}

int sp_flat_option(sp_flat *h, const char *key, const char *value)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, key, "option");
    if (!s)
        s = need(h, value, "option value");
    if (s)
        return s;
    long v;
    if (!strcmp(key, "threads")) {
        if (!parse_long(value, 0, 1024, &v))
            return sp_fail(&h->ctx, SP_ERR_INVALID, "threads: expected 0 (all cores) to "
                           "1024, got '%s'", value);
        h->ctx.threads = (int)v;
    } else if (!strcmp(key, "quiet")) {
        if (!parse_long(value, 0, 1, &v))
            return sp_fail(&h->ctx, SP_ERR_INVALID, "quiet: expected 0 or 1, got '%s'",
                           value);
        h->ctx.quiet = (int)v;
    } else if (!strcmp(key, "backend")) {
        if (!strcmp(value, "fast"))
            h->ctx.backend = SP_BACKEND_FAST;
        else if (!strcmp(value, "reference"))
            h->ctx.backend = SP_BACKEND_REFERENCE;
        else {
            static const char *const backends[] = {"fast", "reference", NULL};
            char hint[96];
            return sp_fail(&h->ctx, SP_ERR_INVALID, "backend: '%s' is not fast or "
                           "reference%s", value,
                           sp_did_you_mean(value, backends, NULL, hint, sizeof hint));
        }
    } else {
        static const char *const keys[] = {"threads", "backend", "quiet", NULL};
        char hint[96];
        return sp_fail(&h->ctx, SP_ERR_INVALID, "unknown option '%s'%s (known: threads, "
                       "backend, quiet)", key,
                       sp_did_you_mean(key, keys, NULL, hint, sizeof hint));
    }
    return SP_OK;
}

int sp_flat_occlude_option(sp_flat *h, const char *key, const char *value)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, key, "occlusion option");
    if (!s)
        s = need(h, value, "occlusion option value");
    return s ? s : set_named(&h->ctx, "occlusion", OCC_FIELDS, &h->occ, key, value);
}

int sp_flat_view_option(sp_flat *h, const char *key, const char *value)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, key, "view option");
    if (!s)
        s = need(h, value, "view option value");
    return s ? s : set_named(&h->ctx, "view", VIEW_FIELDS, &h->view, key, value);
}

void sp_flat_options_reset(sp_flat *h)
{
    if (!h)
        return;
    sp_occlude_opts_default(&h->occ);
    sp_view_opts_default(&h->view);
}

/* ------------------------------------------------------------------ */
/* Points                                                              */
/* ------------------------------------------------------------------ */

/* Replace the handle's point set by *ps (taken over). */
static void take_points(sp_flat *h, sp_pointset *ps)
{
    sp_pointset_free(&h->points);
    h->points = *ps;
    memset(ps, 0, sizeof *ps);
}

int sp_flat_points_read(sp_flat *h, const char *path)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, path, "point file");
    if (s)
        return s;
    sp_pointset ps;
    if ((s = sp_hiro_read(&h->ctx, path, &ps)))
        return s;
    take_points(h, &ps);
    return SP_OK;
}

int sp_flat_scene_load(sp_flat *h, const char *path, int *frames)
{
    FLAT_BEGIN(h);
    sp_scene sc;
    sp_status s = path && path[0] ? sp_scene_load(&h->ctx, path, &sc)
                                  : sp_scene_default(&h->ctx, &sc);
    if (s)
        return s;
    if (h->have_scene)
        sp_scene_free(&h->scene);
    h->scene = sc;
    h->have_scene = 1;
    h->display = sc.display;
    if (frames)
        *frames = sc.frames;
    return SP_OK;
}

int sp_flat_occlude(sp_flat *h, int frame)
{
    FLAT_BEGIN(h);
    if (!h->have_scene)
        return sp_fail(&h->ctx, SP_ERR_INVALID, "occlude: no scene loaded "
                       "(sp_flat_scene_load first)");
    sp_status s = sp_display_validate(&h->ctx, &h->display);
    if (s)
        return s;
    sp_pointset ps;
    if ((s = sp_occlude_scene(&h->ctx, &h->scene, &h->display, frame, &h->occ, &ps, NULL)))
        return s;
    take_points(h, &ps);
    return SP_OK;
}

int sp_flat_points_count(sp_flat *h, long *npoints, long *nregions)
{
    FLAT_BEGIN(h);
    long np = 0, nr = 0;
    for (int j = 0; j < h->points.nlines; j++) {
        const sp_line *l = &h->points.lines[j];
        np += l->count;
        for (int i = 0; i < l->count; i++)
            nr += l->pts[i].nregions > 0 ? l->pts[i].nregions : 0;
    }
    if (npoints)
        *npoints = np;
    if (nregions)
        *nregions = nr;
    return SP_OK;
}

/* 0 when e fits the flat arrays, else the failure naming it. */
static sp_status check_representable(sp_context *ctx, const sp_emitter *e, int j, int i)
{
    if (e->kind != SP_EMIT_POINT)
        return sp_fail(ctx, SP_ERR_UNSUPPORTED, "scanplane %d, point %d: a facet cannot "
                       "be given as a point row", j, i);
    if (e->amp.kind == SP_AMP_KNOTS || e->amp.kind == SP_AMP_CUSTOM)
        return sp_fail(ctx, SP_ERR_UNSUPPORTED, "scanplane %d, point %d: %s amplitudes "
                       "cannot be given as point rows (constant and linear only)", j, i,
                       e->amp.kind == SP_AMP_KNOTS ? "knot" : "custom");
    return SP_OK;
}

int sp_flat_points_get(sp_flat *h, double *points, int *nreg, double *regions,
                       double *a_end)
{
    FLAT_BEGIN(h);
    long np = 0;
    sp_flat_points_count(h, &np, NULL);
    sp_status s = np ? need(h, points, "points array") : SP_OK;
    if (s)
        return s;
    for (int j = 0; j < h->points.nlines; j++)
        for (int i = 0; i < h->points.lines[j].count; i++)
            if ((s = check_representable(&h->ctx, &h->points.lines[j].pts[i], j, i)))
                return s;
    long row = 0, r = 0;
    for (int j = 0; j < h->points.nlines; j++) {
        const sp_line *l = &h->points.lines[j];
        for (int i = 0; i < l->count; i++, row++) {
            const sp_emitter *e = &l->pts[i];
            double *p = points + 5 * row;
            p[0] = j;
            p[1] = e->x;
            p[2] = e->z;
            p[3] = e->phase;
            p[4] = e->amplitude;
            if (nreg)
                nreg[row] = e->nregions;
            if (a_end)
                a_end[row] = e->amp.kind == SP_AMP_LINEAR ? e->amp.a_end : NAN;
            for (int k = 0; k < e->nregions; k++, r++)
                if (regions) {
                    regions[2 * r] = e->regions[k].start;
                    regions[2 * r + 1] = e->regions[k].end;
                }
        }
    }
    return SP_OK;
}

/* Check one point row and its region count; the scanplane in *j. */
static sp_status check_row(sp_context *ctx, long row, const double *p, const int *nreg,
                           const double *a_end, int *j)
{
    for (int c = 0; c < 5; c++)
        if (!isfinite(p[c]))
            return sp_fail(ctx, SP_ERR_INVALID, "point row %ld: column %d is not a finite "
                           "number", row, c);
    if (p[0] != floor(p[0]) || p[0] < 0 || p[0] > FLAT_MAX_SCANPLANE)
        return sp_fail(ctx, SP_ERR_INVALID, "point row %ld: scanplane %g is not a whole "
                       "number in [0, %d]", row, p[0], FLAT_MAX_SCANPLANE);
    if (nreg && nreg[row] < -1)
        return sp_fail(ctx, SP_ERR_INVALID, "point row %ld: region count %d (expected -1: "
                       "whole line, 0: nowhere, or a count)", row, nreg[row]);
    if (a_end && !isnan(a_end[row]) && !isfinite(a_end[row]))
        return sp_fail(ctx, SP_ERR_INVALID, "point row %ld: end amplitude is infinite", row);
    *j = (int)p[0];
    return SP_OK;
}

/* Regions of one row: finite, start <= end, sorted and disjoint (as
 * sp_emitter requires); an infinite end is clipped to a line far longer
 * than any hologram, so that (-inf, inf) means the whole line too. */
static sp_status row_regions(sp_context *ctx, long row, const double *src, int n,
                             sp_extent *out)
{
    for (int k = 0; k < n; k++) {
        double a = src[2 * k], b = src[2 * k + 1];
        if (isnan(a) || isnan(b) || !(a <= b))
            return sp_fail(ctx, SP_ERR_INVALID, "point row %ld: region %d [%g, %g] is not "
                           "an interval with start <= end", row, k, a, b);
        out[k].start = fmax(a, -1e12);
        out[k].end = fmin(b, 1e12);
        if (k > 0 && !(out[k].start >= out[k - 1].end))
            return sp_fail(ctx, SP_ERR_INVALID, "point row %ld: regions %d and %d overlap "
                           "or are out of order", row, k - 1, k);
    }
    return SP_OK;
}

static sp_status build_points(sp_context *ctx, const double *points, long npoints,
                              const int *nreg, const double *regions, long nregions,
                              const double *a_end, sp_pointset *ps)
{
    sp_extent *buf = NULL;
    int bufn = 0;
    long r = 0;
    sp_status s = SP_OK;
    for (long row = 0; row < npoints && !s; row++) {
        const double *p = points + 5 * row;
        int j = 0;
        if ((s = check_row(ctx, row, p, nreg, a_end, &j)))
            break;
        sp_emitter e = sp_emitter_make(p[1], p[2], p[4], p[3]);
        if (a_end && !isnan(a_end[row])) {
            e.amp.kind = SP_AMP_LINEAR;
            e.amp.a_end = a_end[row];
        }
        int n = nreg ? nreg[row] : -1;
        if (n > 0) {
            if (n > nregions - r) {
                s = sp_fail(ctx, SP_ERR_INVALID, "point row %ld: %d regions, but only %ld "
                            "left in the regions array", row, n, nregions - r);
                break;
            }
            if (n > bufn) {
                sp_extent *nb = realloc(buf, (size_t)n * sizeof *nb);
                if (!nb) {
                    s = sp_fail(ctx, SP_ERR_NOMEM, "point row %ld: out of memory", row);
                    break;
                }
                buf = nb;
                bufn = n;
            }
            if ((s = row_regions(ctx, row, regions + 2 * r, n, buf)))
                break;
            r += n;
        }
        e.nregions = n;
        e.regions = n > 0 ? buf : NULL;
        if (j >= ps->nlines && (s = sp_pointset_reserve_lines(ps, j + 1)))
            s = sp_fail(ctx, s, "point row %ld: out of memory", row);
        else if ((s = sp_pointset_add(ps, j, &e)))
            s = sp_fail(ctx, s, "point row %ld: out of memory", row);
    }
    if (!s && nreg && r != nregions)
        s = sp_fail(ctx, SP_ERR_INVALID, "the region counts add up to %ld, but %ld regions "
                    "were given", r, nregions);
    free(buf);
    return s;
}

int sp_flat_points_set(sp_flat *h, const double *points, long npoints, const int *nreg,
                       const double *regions, long nregions, const double *a_end)
{
    FLAT_BEGIN(h);
    if (npoints < 0 || nregions < 0)
        return sp_fail(&h->ctx, SP_ERR_INVALID, "points: negative count");
    sp_status s = npoints ? need(h, points, "points array") : SP_OK;
    if (!s && nreg && nregions)
        s = need(h, regions, "regions array");
    if (s)
        return s;
    sp_pointset ps;
    if (sp_pointset_init(&ps, 0))
        return sp_fail(&h->ctx, SP_ERR_NOMEM, "points: out of memory");
    if ((s = build_points(&h->ctx, points, npoints, nreg, regions, nregions, a_end, &ps))) {
        sp_pointset_free(&ps);
        return s;
    }
    take_points(h, &ps);
    return SP_OK;
}

/* ------------------------------------------------------------------ */
/* Fringes and views                                                   */
/* ------------------------------------------------------------------ */

/* n must be the display's frame size. */
static sp_status check_frame_size(sp_flat *h, const char *what, long rows, long cols)
{
    sp_status s = sp_display_validate(&h->ctx, &h->display);
    if (s)
        return s;
    if (rows != h->display.scanplanes || cols != h->display.samples)
        return sp_fail(&h->ctx, SP_ERR_INVALID, "%s: %ld x %ld values, but the display has "
                       "%d scanplanes x %d samples", what, rows, cols,
                       h->display.scanplanes, h->display.samples);
    return SP_OK;
}

int sp_flat_fringe(sp_flat *h, float *frame, long n)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, frame, "frame array");
    if (s)
        return s;
    if ((s = sp_display_validate(&h->ctx, &h->display)))
        return s;
    long want = (long)h->display.scanplanes * h->display.samples;
    if (n != want)
        return sp_fail(&h->ctx, SP_ERR_INVALID, "frame array: %ld floats, but the display "
                       "needs %d x %d = %ld", n, h->display.scanplanes, h->display.samples,
                       want);
    if ((s = sp_hiro_check_display(&h->ctx, "points", &h->points, &h->display)))
        return s;
    /* sp_fringe_frame takes no more lines than the display has; empty
     * lines past it were allowed by the check above. */
    sp_pointset ps = h->points;
    if (ps.nlines > h->display.scanplanes)
        ps.nlines = h->display.scanplanes;
    return sp_fringe_frame(&h->ctx, &h->display, &ps, frame);
}

int sp_flat_fringe_read(sp_flat *h, const char *path, int *rows, int *cols)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, path, "fringe file");
    if (s)
        return s;
    float *frame = NULL;
    int r = 0, c = 0;
    sp_display d = h->display;
    if ((s = sp_fringe_read(&h->ctx, path, &frame, &r, &c, &d))) {
        free(frame);
        return s;
    }
    free(h->frame);
    h->frame = frame;
    h->frame_rows = r;
    h->frame_cols = c;
    h->display = d;
    if (rows)
        *rows = r;
    if (cols)
        *cols = c;
    return SP_OK;
}

int sp_flat_fringe_get(sp_flat *h, float *frame, long n)
{
    FLAT_BEGIN(h);
    if (!h->frame)
        return sp_fail(&h->ctx, SP_ERR_INVALID, "no fringe read (sp_flat_fringe_read "
                       "first)");
    long want = (long)h->frame_rows * h->frame_cols;
    sp_status s = need(h, frame, "frame array");
    if (s)
        return s;
    if (n != want)
        return sp_fail(&h->ctx, SP_ERR_INVALID, "frame array: %ld floats, the fringe has "
                       "%ld", n, want);
    memcpy(frame, h->frame, (size_t)want * sizeof *frame);
    return SP_OK;
}

int sp_flat_view(sp_flat *h, const float *frame, int rows, int cols, int *out_rows,
                 int *out_cols)
{
    FLAT_BEGIN(h);
    sp_status s = need(h, frame, "frame array");
    if (!s)
        s = check_frame_size(h, "view: frame", rows, cols);
    if (s)
        return s;
    sp_view_image im;
    if ((s = sp_view_render(&h->ctx, &h->display, frame, &h->view, &im))) {
        sp_view_image_free(&im);
        return s;
    }
    sp_view_image_free(&h->image);
    h->image = im;
    if (out_rows)
        *out_rows = im.rows;
    if (out_cols)
        *out_cols = im.cols;
    return SP_OK;
}

int sp_flat_view_get(sp_flat *h, float *image, long n, double *x_min_mm, double *x_max_mm,
                     double *eye)
{
    FLAT_BEGIN(h);
    if (!h->image.data)
        return sp_fail(&h->ctx, SP_ERR_INVALID, "no view computed (sp_flat_view first)");
    long want = (long)h->image.rows * h->image.cols;
    sp_status s = need(h, image, "image array");
    if (s)
        return s;
    if (n != want)
        return sp_fail(&h->ctx, SP_ERR_INVALID, "image array: %ld floats, the view has "
                       "%d x %d", n, h->image.rows, h->image.cols);
    memcpy(image, h->image.data, (size_t)want * sizeof *image);
    if (x_min_mm)
        *x_min_mm = h->image.x_min_mm;
    if (x_max_mm)
        *x_max_mm = h->image.x_max_mm;
    if (eye) {
        eye[0] = h->image.eye_x_mm;
        eye[1] = h->image.eye_z_mm;
        eye[2] = h->image.focus_mm;
        eye[3] = h->image.pupil_mm;
    }
    return SP_OK;
}
