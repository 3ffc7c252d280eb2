/*
 * cmd_info.c -- `scanplane info SCENE`: per object its polygons, bounding
 * box after placement, the scanplanes it spans and whether it lies inside
 * the imaged volume (sp_scene_report; docs/scene.md, "scanplane info").
 * Argument parsing and printing only.
 */
#include "cli/cli.h"
#include "cli/cli_volume.h"
#include "occlude/occlude_cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char HELP[] =
    "usage: scanplane info [SCENE] [--frame N] [--json] [options]\n"
    "\n"
    "What the scene holds and what of it the hologram images.  Per object: its\n"
    "polygons (or points), its bounding box after placement, the scanplanes it\n"
    "spans and whether it lies inside the imaged volume: the hologram window seen\n"
    "from the view zone, the scanplane stack and the depth range (docs/scene.md,\n"
    "\"The imaged volume\").  With no SCENE the built-in tumbling cubes.\n"
    "\n"
    "  --frame N          animation frame (default 0)\n"
    "  --json             one JSON object instead of text\n"
    "  --z-min MM, --z-max MM, --x-min MM, --x-max MM\n"
    "                     the depth and x ranges, as for occlude and render\n"
    "                     (defaults: all of z < 0, any x)\n"
    "%s";

typedef struct {
    const char *scene;
    int frame, json;
    double z_min, z_max, x_min, x_max;
} info_args;

static int parse_number(const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || v != v)
        return -1;
    *out = v;
    return 0;
}

static int parse_args(int argc, char **argv, sp_cli_common *c, info_args *a)
{
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        int r = sp_cli_common_arg(c, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r)
            continue;
        double *dst = !strcmp(o, "--z-min")   ? &a->z_min
                      : !strcmp(o, "--z-max") ? &a->z_max
                      : !strcmp(o, "--x-min") ? &a->x_min
                      : !strcmp(o, "--x-max") ? &a->x_max
                                              : NULL;
        if (sp_cli_is_help(o)) {
            printf(HELP, SP_CLI_COMMON_HELP_DISPLAY);
            return -1;
        } else if (dst) {
            if (++i >= argc || parse_number(argv[i], dst))
                return sp_cli_usage(argv[0], "%s expects a number in mm", o);
            if (dst == &a->z_max && *dst > 0)
                return sp_cli_usage(argv[0], "--z-max must be <= 0 (the scene lies behind "
                                             "the hologram)");
        } else if (!strcmp(o, "--frame")) {
            if (++i >= argc || sp_occ_cli_int(argv[i], 0, 1 << 30, &a->frame))
                return sp_cli_usage(argv[0], "--frame expects a frame number >= 0");
        } else if (!strcmp(o, "--json")) {
            a->json = 1;
        } else if (o[0] == '-' && o[1]) {
            return sp_cli_unknown_option(argv[0], o, HELP, SP_CLI_COMMON_HELP);
        } else if (!a->scene) {
            a->scene = o;
        } else {
            return sp_cli_usage(argv[0], "more than one scene ('%s', '%s')", a->scene, o);
        }
    }
    return 0;
}

static const char *repr_name(sp_representation r)
{
    static const char *const names[] = {"wireframe", "dense", "anisotropic", "microfacet",
                                        "points"};
    return (int)r >= 0 && (int)r < 5 ? names[r] : "other";
}

static const char *status_of(const sp_object_report *r)
{
    if (r->points && r->where[SP_VOL_INSIDE] == r->points)
        return "inside";
    return r->where[SP_VOL_INSIDE] ? "partly" : "outside";
}

/* ---------------------------------------------------------------- */
/* Text                                                              */
/* ---------------------------------------------------------------- */

static void print_range(const char *what, double lo, double hi)
{
    if (isfinite(lo) && isfinite(hi))
        printf("%s %g..%g mm", what, lo, hi);
    else if (isfinite(hi))
        printf("%s < %g mm", what, hi);
    else if (isfinite(lo))
        printf("%s >= %g mm", what, lo);
    else
        printf("%s any", what);
}

static void text_volume(const sp_display *d, const sp_volume *v)
{
    printf("display     %d scanplanes %g mm apart (y %g..%g mm), window x %g..%g mm,\n"
           "            view zone x %.1f..%.1f mm at %g mm; ",
           d->scanplanes, d->scanplane_spacing_mm, v->y_lo, v->y_hi, v->window_lo,
           v->window_hi, v->eye_lo, v->eye_hi, v->eye_z);
    print_range("depth: z", v->z_min, v->z_max);
    if (isfinite(v->x_min) || isfinite(v->x_max)) {
        printf("; ");
        print_range("x", v->x_min, v->x_max);
    }
    printf("\n");
}

static void text_object(const sp_object *o, const sp_object_report *r, const sp_volume *v,
                        int nplanes)
{
    printf("\nobject '%s'  %s, %s", o->name, o->source[0] ? o->source : "(built in)",
           repr_name(o->representation));
    if (strcmp(o->up, "y") && o->up[0])
        printf(", up %s", o->up);
    if (o->fit_scale != 1.0)
        printf(", fit scale %g", o->fit_scale);
    printf("\n");
    if (o->representation == SP_REPR_POINTS)
        printf("  points      %d\n", r->nverts);
    else
        printf("  polygons    %d (%d triangles, %d quads, %d larger), %d vertices\n", r->npolys,
               r->polys_by_size[0], r->polys_by_size[1], r->polys_by_size[2], r->nverts);
    printf("  bounds      x %.2f..%.2f  y %.2f..%.2f  z %.2f..%.2f mm  (%.2f x %.2f x %.2f mm)\n",
           r->lo.x, r->hi.x, r->lo.y, r->hi.y, r->lo.z, r->hi.z, r->hi.x - r->lo.x,
           r->hi.y - r->lo.y, r->hi.z - r->lo.z);
    if (r->plane_first < 0)
        printf("  scanplanes  none (%s)\n", r->lo.y >= v->y_hi ? "above the stack" : "below the stack");
    else
        printf("  scanplanes  %d..%d (%d of %d; row 0 is the top)\n", r->plane_first,
               r->plane_last, r->plane_last - r->plane_first + 1, nplanes);
    const char *st = status_of(r);
    char where[768];
    if (!strcmp(st, "inside")) {
        printf("  imaged      inside: all %zu points\n", r->points);
    } else if (!strcmp(st, "partly")) {
        sp_cli_volume_shares(r, where, sizeof where);
        printf("  imaged      partly: %.1f%% of %zu points inside; lost: %s\n",
               100.0 * (double)r->where[SP_VOL_INSIDE] / (double)r->points, r->points, where);
    } else {
        sp_cli_volume_describe(r, v, where, sizeof where);
        printf("  imaged      outside: %s\n", r->points ? where : "no points");
    }
}

/* ---------------------------------------------------------------- */
/* JSON                                                              */
/* ---------------------------------------------------------------- */

static void json_string(const char *s)
{
    putchar('"');
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            printf("\\%c", *p);
        else if (*p < 0x20)
            printf("\\u%04x", *p);
        else
            putchar(*p);
    }
    putchar('"');
}

static void json_number(double x)
{
    if (isfinite(x))
        printf("%.17g", x);
    else
        printf("null");
}

static void json_pair(const char *key, double lo, double hi)
{
    printf("\"%s\": [", key);
    json_number(lo);
    printf(", ");
    json_number(hi);
    printf("]");
}

static void json_volume(const sp_volume *v)
{
    printf("  \"volume\": {");
    json_pair("window_x_mm", v->window_lo, v->window_hi);
    printf(", ");
    json_pair("scanplanes_y_mm", v->y_lo, v->y_hi);
    printf(", ");
    json_pair("depth_z_mm", v->z_min, v->z_max);
    printf(", ");
    json_pair("x_range_mm", v->x_min, v->x_max);
    printf(", ");
    json_pair("view_zone_x_mm", v->eye_lo, v->eye_hi);
    printf(", \"viewer_distance_mm\": ");
    json_number(v->eye_z);
    printf("},\n");
}

static void json_object(const sp_object *o, const sp_object_report *r, int last)
{
    static const char *const keys[] = {"inside", "front", "deep", "above", "below", "left", "right"};
    printf("    {\"name\": ");
    json_string(o->name);
    printf(", \"model\": ");
    json_string(o->source);
    printf(", \"representation\": \"%s\", \"up\": \"%s\", \"fit_scale\": ", repr_name(o->representation),
           o->up[0] ? o->up : "y");
    json_number(o->fit_scale);
    printf(",\n     \"polygons\": %d, \"triangles\": %d, \"quads\": %d, \"larger\": %d, "
           "\"vertices\": %d,\n     \"bounds_mm\": {\"min\": [",
           r->npolys, r->polys_by_size[0], r->polys_by_size[1], r->polys_by_size[2], r->nverts);
    json_number(r->lo.x), printf(", "), json_number(r->lo.y), printf(", "), json_number(r->lo.z);
    printf("], \"max\": [");
    json_number(r->hi.x), printf(", "), json_number(r->hi.y), printf(", "), json_number(r->hi.z);
    printf("]},\n     \"scanplanes\": ");
    if (r->plane_first < 0)
        printf("null");
    else
        printf("{\"first\": %d, \"last\": %d, \"count\": %d}", r->plane_first, r->plane_last,
               r->plane_last - r->plane_first + 1);
    printf(",\n     \"imaged\": \"%s\", \"points\": %zu, \"where\": {", status_of(r), r->points);
    for (int w = 0; w < SP_VOL_NWHERE; w++)
        printf("%s\"%s\": %zu", w ? ", " : "", keys[w], r->where[w]);
    printf("}}%s\n", last ? "" : ",");
}

int sp_cmd_info(int argc, char **argv)
{
    sp_cli_common c;
    sp_cli_common_init(&c);
    info_args a = {NULL, 0, 0, -HUGE_VAL, 0.0, -HUGE_VAL, HUGE_VAL};
    int r = parse_args(argc, argv, &c, &a);
    if (r)
        return r < 0 ? 0 : r;
    sp_context *ctx = &c.ctx;
    sp_scene sc;
    if (sp_occ_cli_load_scene(ctx, a.scene, &sc))
        return sp_cli_error(ctx);
    c.display = sc.display;
    if (sp_cli_common_finish(&c)) {
        sp_scene_free(&sc);
        return 1;
    }
    if (a.frame >= sc.frames) {
        sp_fail(ctx, SP_ERR_INVALID, "%s: --frame %d, but the scene has %d frame%s (0..%d)",
                a.scene ? a.scene : "default scene", a.frame, sc.frames,
                sc.frames == 1 ? "" : "s", sc.frames - 1);
        sp_scene_free(&sc);
        return sp_cli_error(ctx);
    }
    sp_volume v;
    sp_volume_make(&c.display, a.z_min, a.z_max, a.x_min, a.x_max, &v);
    sp_object_report *rep = calloc((size_t)(sc.nobjects ? sc.nobjects : 1), sizeof *rep);
    if (!rep || sp_scene_report(ctx, &sc, &c.display, a.frame, &v, rep)) {
        if (!rep)
            sp_fail(ctx, SP_ERR_NOMEM, "out of memory");
        free(rep);
        sp_scene_free(&sc);
        return sp_cli_error(ctx);
    }
    const char *name = a.scene ? a.scene : "(built-in tumbling cubes)";
    if (a.json) {
        printf("{\n  \"scene\": ");
        json_string(name);
        printf(", \"frame\": %d, \"frames\": %d,\n", a.frame, sc.frames);
        json_volume(&v);
        printf("  \"objects\": [\n");
        for (int i = 0; i < sc.nobjects; i++)
            json_object(&sc.objects[i], &rep[i], i + 1 == sc.nobjects);
        printf("  ]\n}\n");
    } else {
        printf("scene       %s: %d object%s, frame %d of %d\n", name, sc.nobjects,
               sc.nobjects == 1 ? "" : "s", a.frame, sc.frames);
        text_volume(&c.display, &v);
        for (int i = 0; i < sc.nobjects; i++)
            text_object(&sc.objects[i], &rep[i], &v, c.display.scanplanes);
    }
    free(rep);
    sp_scene_free(&sc);
    return 0;
}
