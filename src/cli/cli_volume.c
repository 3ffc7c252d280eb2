/*
 * cli_volume.c -- the imaged-volume check before `occlude` and `render`
 * write anything, and the words for where an object is (cli_volume.h).
 */
#include "cli/cli_volume.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* The occlusion options' "no limit" is +-1e9 mm: unlimited. */
static double unlimited(double x)
{
    return x <= -1e8 ? -HUGE_VAL : x >= 1e8 ? HUGE_VAL : x;
}

void sp_cli_volume(const sp_display *d, const sp_occlude_opts *o, sp_volume *v)
{
    sp_volume_make(d, unlimited(o->z_min_mm), o->z_max_mm, unlimited(o->x_min_mm),
                   unlimited(o->x_max_mm), v);
}

/* Append a formatted piece to buf (truncating at n). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void append(char *buf, size_t n, const char *fmt, ...)
{
    size_t used = strlen(buf);
    if (used + 1 >= n)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + used, n - used, fmt, ap);
    va_end(ap);
}

void sp_cli_volume_shares(const sp_object_report *r, char *buf, size_t n)
{
    buf[0] = '\0';
    for (int w = 1; w < SP_VOL_NWHERE; w++) {
        if (!r->where[w])
            continue;
        size_t used = strlen(buf);
        snprintf(buf + used, n - used, "%s%s %.1f%%", used ? ", " : "",
                 sp_volume_where_text((sp_volume_where)w),
                 100.0 * (double)r->where[w] / (double)r->points);
    }
}

void sp_cli_volume_describe(const sp_object_report *r, const sp_volume *v, char *buf, size_t n)
{
    sp_cli_volume_shares(r, buf, n);
    if (r->where[SP_VOL_FRONT]) {
        if (v->z_max < 0)
            append(buf, n, "; its z reaches %.1f mm, the depth range ends at z = %.1f mm",
                   r->hi.z, v->z_max);
        else
            append(buf, n, "; its z reaches %.1f mm, the scene must lie at z < 0", r->hi.z);
    }
    if (r->where[SP_VOL_DEEP])
        append(buf, n, "; its z goes to %.1f mm, the depth range starts at %.1f mm", r->lo.z,
               v->z_min);
    if (r->where[SP_VOL_ABOVE] || r->where[SP_VOL_BELOW]) {
        append(buf, n, "; its y spans %.1f..%.1f mm, the scanplanes %.1f..%.1f mm", r->lo.y,
               r->hi.y, v->y_lo, v->y_hi);
    }
    if (r->where[SP_VOL_LEFT] || r->where[SP_VOL_RIGHT]) {
        append(buf, n, "; its x spans %.1f..%.1f mm, the window %.1f..%.1f mm seen from the "
               "view zone x %.0f..%.0f mm at %.0f mm", r->lo.x, r->hi.x, v->window_lo,
               v->window_hi, v->eye_lo, v->eye_hi, v->eye_z);
        if (isfinite(v->x_min) || isfinite(v->x_max))
            append(buf, n, ", the x range %g..%g mm", v->x_min, v->x_max);
    }
}

/* The error for an empty frame: every object, where it is. */
static void print_empty_frame(const sp_scene *sc, const sp_object_report *rep, const sp_volume *v,
                              int frame, int allow_empty)
{
    const char *name = sc->path[0] ? sc->path : "the default scene";
    fprintf(stderr, "scanplane: %s%s: frame %d images nothing: %s outside the imaged volume "
                    "(docs/scene.md, \"The imaged volume\"):\n",
            allow_empty ? "warning: " : "", name, frame,
            sc->nobjects == 1 ? "its object lies" : "every object lies");
    for (int i = 0; i < sc->nobjects; i++) {
        char where[768];
        if (rep[i].points == 0)
            snprintf(where, sizeof where, "no points");
        else
            sp_cli_volume_describe(&rep[i], v, where, sizeof where);
        fprintf(stderr, "  object '%s': %s\n", sc->objects[i].name, where);
    }
    if (sc->nobjects == 0)
        fprintf(stderr, "  (the scene has no objects)\n");
    fprintf(stderr, allow_empty ? "  writing it anyway (--allow-empty)\n"
                                : "  nothing was written; --allow-empty writes the empty "
                                  "hologram anyway\n");
}

int sp_cli_volume_check(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                        const sp_occlude_opts *o, int f0, int f1, int allow_empty)
{
    sp_volume v;
    sp_cli_volume(d, o, &v);
    int n = sc->nobjects;
    sp_object_report *rep = calloc((size_t)(n ? n : 1), sizeof *rep);
    double *worst = calloc((size_t)(n ? n : 1), sizeof *worst); /* share lost */
    int *worst_frame = calloc((size_t)(n ? n : 1), sizeof *worst_frame);
    sp_object_report *worst_rep = calloc((size_t)(n ? n : 1), sizeof *worst_rep);
    int rc = 0;
    if (!rep || !worst || !worst_frame || !worst_rep) {
        fprintf(stderr, "scanplane: out of memory (volume check)\n");
        rc = 1;
    }
    for (int f = f0; f <= f1 && !rc; f++) {
        if (sp_scene_report(ctx, sc, d, f, &v, rep)) {
            fprintf(stderr, "scanplane: %s\n", ctx->error);
            rc = 1;
            break;
        }
        size_t inside = 0;
        for (int i = 0; i < n; i++)
            inside += rep[i].where[SP_VOL_INSIDE];
        for (int i = 0; i < n && inside; i++) { /* an empty frame is reported whole */
            double lost = rep[i].points
                              ? 1.0 - (double)rep[i].where[SP_VOL_INSIDE] / (double)rep[i].points
                              : 0.0;
            if (lost > worst[i]) {
                worst[i] = lost;
                worst_frame[i] = f;
                worst_rep[i] = rep[i];
            }
        }
        if (inside == 0) {
            if (!allow_empty || !ctx->quiet)
                print_empty_frame(sc, rep, &v, f, allow_empty);
            if (!allow_empty)
                rc = 1;
        }
    }
    for (int i = 0; i < n && !rc && !ctx->quiet; i++) {
        if (!(worst[i] > 0))
            continue;
        char shares[512];
        sp_cli_volume_shares(&worst_rep[i], shares, sizeof shares);
        char when[32] = "";
        if (f1 > f0)
            snprintf(when, sizeof when, " in frame %d", worst_frame[i]);
        fprintf(stderr, "scanplane: warning: object '%s'%s: %.1f%% of its %zu points lie "
                        "outside the imaged volume and are lost (%s)\n",
                sc->objects[i].name, when, 100.0 * worst[i], worst_rep[i].points, shares);
    }
    free(rep);
    free(worst);
    free(worst_frame);
    free(worst_rep);
    return rc;
}
