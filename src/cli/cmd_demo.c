/*
 * cmd_demo.c -- `scanplane demo [-o DIR]`: a built-in asymmetric point scene
 * (the letter "F", tilted in depth, plus three stray points at other
 * depths) computed end to end with no input file: the points are written
 * to DIR/points.hiro, read back from it, and their fringe is written as
 * DIR/fringe.{npy,png,raw} with the sidecar DIR/fringe.json.
 *
 * Geometry (scaled to the display so any size works): the F fills rows
 * [M/8, 7M/8) of the M scanplanes (row 0 = top); its stem is at x = -0.3 W,
 * its bars reach x = +0.3 W (top) and +0.1 W (middle), W = the hologram's
 * half width.  Depth z = -60 - 40 (x / W) mm: the right side lies deeper,
 * so a mirrored or depth-swapped reconstruction is visibly wrong.
 */
#include "cli/cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char HELP[] =
    "usage: scanplane demo [-o DIR] [options]\n"
    "\n"
    "Computes a built-in scene (the letter F made of points at several depths, plus\n"
    "three points at other depths) end to end, with no input file, and writes into\n"
    "DIR (default ./scanplane-demo):\n"
    "  points.hiro   the scene's points (Hiroshified point file)\n"
    "  fringe.npy    float32 fringe, scanplanes x samples\n"
    "  fringe.png    8-bit greyscale image of the fringe\n"
    "  fringe.raw    the display's 8-bit stream\n"
    "  fringe.json   sidecar: display parameters and byte mapping\n"
    "  view.png      what an eye at the view-zone centre sees, focused on the F\n"
    "                (numerical reconstruction; view.json records its scale)\n"
    "\n"
    "options:\n"
    "  -o, --output DIR   output folder (created if missing)\n"
    "%s";

/* Deterministic phases in [0, 2 pi): a diffuse look, same on every run. */
static double next_phase(unsigned *state)
{
    *state = *state * 1664525u + 1013904223u;
    return 2.0 * M_PI * (double)(*state >> 8) / 16777216.0;
}

static sp_status add_point(sp_pointset *ps, int row, double x, double w, unsigned *rng)
{
    double z = -60.0 - 40.0 * (x / w);
    sp_emitter e = sp_emitter_make(x, z, 1.0, next_phase(rng));
    return sp_pointset_add(ps, row, &e);
}

/* Points of a horizontal bar from x0 to x1 in one row. */
static sp_status add_bar(sp_pointset *ps, int row, double x0, double x1, int n, double w,
                         unsigned *rng)
{
    sp_status s = SP_OK;
    for (int k = 0; k < n && !s; k++)
        s = add_point(ps, row, x0 + (x1 - x0) * k / (n - 1), w, rng);
    return s;
}

static sp_status build_scene(const sp_display *d, sp_pointset *ps)
{
    int m = d->scanplanes;
    double lo, hi;
    sp_display_extent(d, &lo, &hi);
    double w = hi;
    unsigned rng = 2601u;
    sp_status s = sp_pointset_init(ps, m);
    int top = m / 8, height = m - 2 * top;
    if (height < 1) {
        top = 0;
        height = m;
    }
    int bar = height / 8 > 0 ? height / 8 : 1;
    int mid = top + (height * 42) / 100;
    for (int j = top; j < top + height && !s; j++) {
        s = add_point(ps, j, -0.3 * w, w, &rng); /* stem */
        if (!s && j < top + bar)
            s = add_bar(ps, j, -0.3 * w, 0.3 * w, 24, w, &rng);
        else if (!s && j >= mid && j < mid + bar)
            s = add_bar(ps, j, -0.3 * w, 0.1 * w, 16, w, &rng);
    }
    /* Strays at other depths: near the top right, in front; lower left, far. */
    if (!s) {
        sp_emitter e = sp_emitter_make(0.6 * w, -25.0, 2.0, 0.0);
        s = sp_pointset_add(ps, top > 0 ? top - 1 : 0, &e);
    }
    if (!s) {
        sp_emitter e = sp_emitter_make(-0.6 * w, -150.0, 3.0, 1.0);
        s = sp_pointset_add(ps, m - 1 - top / 2, &e);
    }
    if (!s) {
        sp_emitter e = sp_emitter_make(0.45 * w, -90.0, 1.5, 2.0);
        int row = mid + bar + (height - (mid + bar - top)) / 2;
        s = sp_pointset_add(ps, row < m ? row : m - 1, &e);
    }
    return s ? SP_ERR_NOMEM : SP_OK;
}

/* What an eye at the view-zone centre sees, focused at the F's mean depth
 * (z = -60 mm), the default tone (auto white, gamma 2.2) so that the fainter points show. */
static sp_status write_view(sp_context *ctx, const sp_display *d, const float *frame,
                            const char *path)
{
    sp_view_opts vo;
    sp_view_opts_default(&vo);
    vo.focus_mm = -60.0;
    sp_view_image im;
    sp_status s = sp_view_render(ctx, d, frame, &vo, &im);
    if (!s)
        s = sp_view_write(ctx, d, &im, path, SP_VIEW_WHITE_AUTO, SP_VIEW_GAMMA_AUTO, "demo");
    sp_view_image_free(&im);
    return s;
}

static int parse_args(sp_cli_common *c, int argc, char **argv, const char **dir)
{
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        int r = sp_cli_common_arg(c, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r > 0)
            continue;
        if (sp_cli_is_help(s)) {
            printf(HELP, SP_CLI_COMMON_HELP);
            return 0;
        }
        if (!strcmp(s, "-o") || !strcmp(s, "--output")) {
            if (i + 1 >= argc)
                return sp_cli_usage(argv[0], "option %s needs a value", s);
            *dir = argv[++i];
        } else {
            return sp_cli_usage(argv[0], "unexpected argument '%s'", s);
        }
    }
    return -1;
}

/* The scene's point file, written (into the open commit group) and read
 * back from the same bytes: the demo exercises the writer and the reader. */
static sp_status write_and_read_points(sp_context *ctx, const sp_display *d, const char *pts,
                                       sp_pointset *ps)
{
    memset(ps, 0, sizeof *ps);
    sp_pointset scene;
    sp_status s = build_scene(d, &scene);
    if (s)
        return sp_fail(ctx, s, "demo: out of memory building the scene");
    s = sp_hiro_write(ctx, pts, &scene, 0);
    char *text = NULL;
    size_t len = 0;
    FILE *m = s ? NULL : open_memstream(&text, &len);
    if (!s && !m)
        s = sp_fail(ctx, SP_ERR_NOMEM, "demo: out of memory");
    if (m) {
        s = sp_hiro_write_stream(ctx, m, pts, &scene, 0);
        fclose(m);
    }
    sp_pointset_free(&scene);
    FILE *in = s ? NULL : fmemopen(text, len, "rb");
    if (!s && !in)
        s = sp_fail(ctx, SP_ERR_NOMEM, "demo: out of memory");
    if (in) {
        s = sp_hiro_read_stream(ctx, in, pts, ps);
        fclose(in);
    }
    free(text);
    return s;
}

static int run_demo(sp_context *ctx, const sp_display *d, const char *dir)
{
    char pts[4096], npy[4096], png[4096], raw[4096], side[4096], view[4096];
    if (snprintf(pts, sizeof pts, "%s/points.hiro", dir) >= (int)sizeof pts - 8) {
        sp_fail(ctx, SP_ERR_INVALID, "%s: output folder name too long", dir);
        return sp_cli_error(ctx);
    }
    snprintf(npy, sizeof npy, "%s/fringe.npy", dir);
    snprintf(png, sizeof png, "%s/fringe.png", dir);
    snprintf(raw, sizeof raw, "%s/fringe.raw", dir);
    snprintf(side, sizeof side, "%s/fringe.json", dir);
    snprintf(view, sizeof view, "%s/view.png", dir);
    if (sp_cli_mkdirs(dir)) {
        sp_fail(ctx, SP_ERR_IO, "%s: cannot create the output folder", dir);
        return sp_cli_error(ctx);
    }
    /* the whole result appears together, or nothing */
    if (sp_commit_begin(ctx))
        return sp_cli_error(ctx);
    sp_pointset ps;
    sp_status s = write_and_read_points(ctx, d, pts, &ps);
    size_t count = (size_t)d->scanplanes * (size_t)d->samples;
    float *frame = s ? NULL : malloc(count * sizeof *frame);
    const char *outs[] = {npy, png, raw};
    sp_encode_opts o;
    sp_encode_opts_default(&o);
    if (!s && !frame)
        s = sp_fail(ctx, SP_ERR_NOMEM, "out of memory for a %d x %d frame", d->scanplanes,
                    d->samples);
    if (!s)
        s = sp_fringe_frame(ctx, d, &ps, frame);
    if (!s)
        s = sp_encode_write(ctx, d, frame, &o, outs, 3);
    int have_view = 0;
    if (!s && !sp_commit_begin(ctx)) {
        /* The fringe outputs are complete; a display the viewer cannot
         * handle (too large a view table, say) only loses the picture
         * (its own level of the group). */
        have_view = write_view(ctx, d, frame, view) == SP_OK;
        if (!have_view)
            sp_warn(ctx, "%s not written: %s", view, ctx->error);
        ctx->error[0] = '\0';
        sp_commit_end(ctx, have_view);
    }
    sp_status c = sp_commit_end(ctx, s == SP_OK);
    s = s ? s : c;
    free(frame);
    size_t npoints = s ? 0 : sp_pointset_count(&ps);
    if (ps.lines)
        sp_pointset_free(&ps);
    if (s)
        return sp_cli_error(ctx);
    printf("scanplane demo: %zu points on %d scanplanes x %d samples\n", npoints,
           d->scanplanes, d->samples);
    printf("wrote %s\nwrote %s\nwrote %s\nwrote %s\nwrote %s\n", pts, npy, png, raw, side);
    if (have_view)
        printf("wrote %s\nwrote %.*s.json\n", view, (int)(strlen(view) - 4), view);
    return 0;
}

int sp_cmd_demo(int argc, char **argv)
{
    sp_cli_common c;
    sp_cli_common_init(&c);
    const char *dir = "scanplane-demo";
    int r = parse_args(&c, argc, argv, &dir);
    if (r >= 0)
        return r;
    if (sp_cli_common_finish(&c))
        return 1;
    return run_demo(&c.ctx, &c.display, dir);
}
