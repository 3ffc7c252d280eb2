/*
 * cmd_preview.c -- `scanplane preview [SCENE] -o preview.png`: the scene
 * rendered from the view-zone centre, with the hologram's usable volume.
 */
#include "cli/cli.h"

#include <stdlib.h>
#include <string.h>

static const char HELP[] =
    "usage: scanplane preview [SCENE] [-o preview.png] [options]\n"
    "\n"
    "Render SCENE (a YAML/JSON scene file; the built-in tumbling cubes when\n"
    "omitted) from the centre of the view zone (x = 0, y = 0, z = viewer\n"
    "distance) looking toward -z, with the scene's materials and lights, and\n"
    "the hologram's usable volume drawn as a green frame: the hologram at\n"
    "z = 0 and the same rectangle --volume-depth mm behind it.  Surfaces\n"
    "above or below the scanplanes (not imaged) are drawn dim red.\n"
    "Options given here override the scene's view: mapping.\n"
    "\n"
    "  -o, --output FILE  output PNG (default preview.png)\n"
    SP_CLI_FRAMES_HELP("0")
    "                     with all or A-B, frame N goes to OUT_NNNN.png\n"
    "                     (OUT: the -o name without .png)\n"
    "  --width W          image width in pixels (scene view or 800)\n"
    "  --height H         image height in pixels (scene view or 600)\n"
    "  --shading S        flat (polygon normals) or smooth (vertex normals)\n"
    "  --wireframe        overlay the polygon edges\n"
    "  --no-wireframe     do not overlay edges\n"
    "  --no-volume        do not draw the usable volume\n"
    "  --volume-depth MM  depth of the volume frame (default 60)\n"
    "  --zoom Z           magnification (1: hologram fills 80%% of the image)\n"
    "%s";

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (!*s || *end || v < lo || v > hi)
        return 0;
    *out = (int)v;
    return 1;
}

static int parse_pos(const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (!*s || *end || !(v > 0) || v > 1e6)
        return 0;
    *out = v;
    return 1;
}

typedef struct {
    const char *scene, *output;
    const char *frames; /* --frames / --frame */
    /* overrides of the scene's view; -1 / 0 when not given */
    int width, height, smooth, wireframe, volume;
    double depth, zoom;
} preview_args;

/* Parse one verb option at argv[*i]; 1 consumed, 0 unknown, 2 usage error. */
static int parse_opt(preview_args *a, int argc, char **argv, int *i)
{
    const char *o = argv[*i];
    int has = *i + 1 < argc;
    const char *val = has ? argv[*i + 1] : "";
    if (!strcmp(o, "--wireframe") || !strcmp(o, "--no-wireframe")) {
        a->wireframe = !strcmp(o, "--wireframe");
        return 1;
    }
    if (!strcmp(o, "--no-volume")) {
        a->volume = 0;
        return 1;
    }
    int takes = !strcmp(o, "-o") || !strcmp(o, "--output") || !strcmp(o, "--width") || !strcmp(o, "--height") || !strcmp(o, "--shading") ||
                !strcmp(o, "--volume-depth") || !strcmp(o, "--zoom");
    if (!takes)
        return 0;
    if (!has) {
        sp_cli_usage(argv[0], "option %s needs a value", o);
        return 2;
    }
    ++*i;
    int ok = 1;
    if (!strcmp(o, "-o") || !strcmp(o, "--output"))
        a->output = val;
    else if (!strcmp(o, "--width"))
        ok = parse_int(val, 1, 16384, &a->width);
    else if (!strcmp(o, "--height"))
        ok = parse_int(val, 1, 16384, &a->height);
    else if (!strcmp(o, "--shading")) {
        ok = !strcmp(val, "flat") || !strcmp(val, "smooth");
        a->smooth = !strcmp(val, "smooth");
    } else if (!strcmp(o, "--volume-depth"))
        ok = parse_pos(val, &a->depth);
    else
        ok = parse_pos(val, &a->zoom);
    if (!ok) {
        sp_cli_usage(argv[0], "bad value '%s' for %s", val, o);
        return 2;
    }
    return 1;
}

static void apply_overrides(const preview_args *a, sp_scene_view *v)
{
    if (a->width > 0)
        v->width = a->width;
    if (a->height > 0)
        v->height = a->height;
    if (a->smooth >= 0)
        v->smooth = a->smooth;
    if (a->wireframe >= 0)
        v->wireframe = a->wireframe;
    if (a->volume >= 0)
        v->volume = a->volume;
    if (a->depth > 0)
        v->volume_depth_mm = a->depth;
    if (a->zoom > 0)
        v->zoom = a->zoom;
}

int sp_cmd_preview(int argc, char **argv)
{
    sp_cli_common c;
    sp_cli_common_init(&c);
    preview_args a = {NULL, "preview.png", "0", -1, -1, -1, -1, -1, -1, -1};
    for (int i = 1; i < argc; i++) {
        if (sp_cli_is_help(argv[i])) {
            printf(HELP, SP_CLI_COMMON_HELP_DISPLAY);
            return 0;
        }
        int r = sp_cli_common_arg(&c, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r)
            continue;
        r = sp_cli_frames_arg(&a.frames, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r)
            continue;
        r = parse_opt(&a, argc, argv, &i);
        if (r == 2)
            return 2;
        if (r)
            continue;
        if (argv[i][0] == '-' || a.scene)
            return sp_cli_usage(argv[0], "unexpected argument '%s'", argv[i]);
        a.scene = argv[i];
    }
    const char *dot = strrchr(a.output, '.'), *slash = strrchr(a.output, '/');
    if (!dot || (slash && dot < slash) || strlen(dot) != 4 || (dot[1] | 32) != 'p' ||
        (dot[2] | 32) != 'n' || (dot[3] | 32) != 'g')
        return sp_cli_usage(argv[0], "output '%s' must end in .png (a PNG is written)",
                            a.output);
    sp_context *ctx = &c.ctx;
    sp_scene sc;
    if (sp_output_check(ctx, a.output)) /* before any work */
        return sp_cli_error(ctx);
    sp_status s = a.scene ? sp_scene_load(ctx, a.scene, &sc) : sp_scene_default(ctx, &sc);
    if (s)
        return sp_cli_error(ctx);
    c.display = sc.display; /* --display / --set apply over the scene's */
    if (sp_cli_common_finish(&c)) {
        sp_scene_free(&sc);
        return 1;
    }
    sc.display = c.display;
    int f0, f1, numbered;
    if (sp_cli_frames_resolve(argv[0], a.frames, a.scene, sc.frames, &f0, &f1, &numbered)) {
        sp_scene_free(&sc);
        return 2;
    }
    sp_scene_view v = sc.view;
    apply_overrides(&a, &v);
    for (int f = f0; f <= f1 && !s; f++) {
        char path[4096];
        if (numbered)
            sp_cli_frame_path(path, sizeof path, a.output, f);
        else
            snprintf(path, sizeof path, "%s", a.output);
        s = sp_preview_write_png(ctx, &sc, &v, f, path);
        if (!s && !ctx->quiet)
            fprintf(stderr, "scanplane preview: wrote %s (%d x %d, frame %d)\n", path, v.width,
                    v.height, f);
    }
    sp_scene_free(&sc);
    return s ? sp_cli_error(ctx) : 0;
}
