/* cmd_view.c -- `scanplane view`: simulated eye views of a fringe file
 * (one view, an eye sweep across the view zone, or a focus sweep). */
#include "cli/cli.h"
#include "core/suggest.h"

#include <stdlib.h>
#include <string.h>

static const char HELP[] =
    "usage: scanplane view FRINGE [options]\n"
    "\n"
    "Simulate what an eye sees when the fringe file FRINGE (.npy, .png or .raw with\n"
    "its sidecar, as written by `scanplane fringe`) is lit by its reference wave:\n"
    "exact angular-spectrum propagation of each line to the pupil, a lens focused\n"
    "on the plane z = FOCUS, one image row per scanplane.  A single-sideband\n"
    "fringe (the default display, preset mark1) is shown filtered to the virtual\n"
    "image alone; a fringe made with the seed's rule (nyquist: seed, e.g. preset\n"
    "mark1-seed) shows its twin image too, and the view says so.\n"
    "\n"
    "  -o PATH            output, by extension (repeatable; default view.png):\n"
    "                     .npy  float32 intensity, rows = scanplanes, columns =\n"
    "                           points across the focus plane\n"
    "                     .png  8-bit (see --tone), rows repeated so the\n"
    "                           aspect matches the display\n"
    "                     each also writes <stem>.json (x_min_mm, x_max_mm,\n"
    "                     focus_mm, eye_x_mm, eye_z_mm, pupil_mm, ...)\n"
    "  --eye X[,Z]        pupil centre in mm (default 0, viewer_distance_mm)\n"
    "  --focus Z          depth the eye focuses on, mm (default 0: the hologram\n"
    "                     plane; scene points lie at z < 0)\n"
    "  --pupil D          pupil diameter, mm (default 3)\n"
    "  --columns N        image columns (default: 3 per diffraction-limited\n"
    "                     element lambda (Z - focus) / D, at most 8192)\n"
    "  --span X0,X1       focus-plane span of the columns, mm (default: the\n"
    "                     hologram as seen from the pupil centre)\n"
    "  --virtual-only     keep only fringe frequencies f > 16 cycles per line\n"
    "                     (light diffracted to sin a > sin theta): the virtual\n"
    "                     image alone when the fringe used nyquist:\n"
    "                     single_sideband (no twin, no zero order); the default\n"
    "                     for such fringes (their sidecar records the display)\n"
    "  --no-virtual-only  keep all the light: twin, zero order, aliases (the\n"
    "                     default for nyquist: seed fringes, which the filter\n"
    "                     cannot separate)\n"
    "  --sweep N          N eyes evenly across the view zone (pupil inside it)\n"
    "  --focus-sweep Z0:Z1:N  N focus depths from Z0 to Z1\n"
    "                     sweeps write <stem>.gif (looping) and <stem>_NNNN.png\n"
    "                     frames (+ .json), stem from the first -o (default\n"
    "                     view); each -o FILE.npy adds FILE_NNNN.npy frames\n"
    "  --delay CS         GIF frame time, 1/100 s (default 8)\n"
    "  --tone auto|linear PNG/GIF grey = (I / white)^(1/gamma):\n"
    "                     auto (default): white = the 99th percentile of the lit\n"
    "                       pixels (those above max/1000), gamma 2.2: shows the\n"
    "                       object; its brightest speckle clips\n"
    "                     linear: white = the maximum, gamma 1 (the .npy always\n"
    "                       holds the linear intensities)\n"
    "  --gamma G          override the tone's gamma\n"
    "  --backend B        fast (default: line spectra shared by the views of a\n"
    "                     sweep, the eye's sum as an FFT convolution) or reference\n"
    "                     (the direct sums, one view at a time); same images\n"
    "%s";

typedef struct view_args {
    const char *fringe;
    const char *out[8];
    int nout;
    sp_view_opts o;
    int sweep;               /* eye sweep frames, 0: none  */
    double fz0, fz1;         /* focus sweep                */
    int fn;
    int delay;
    double gamma;            /* 0: the tone's own          */
    int linear;              /* --tone linear              */
} view_args;

static int parse_double(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && *end == '\0';
}

static int parse_pair(const char *s, char sep, double *a, double *b, int *have_b)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", s);
    char *p = strchr(buf, sep);
    *have_b = p != NULL;
    if (p)
        *p++ = '\0';
    return parse_double(buf, a) && (!p || parse_double(p, b));
}

static int parse_focus_sweep(const char *s, view_args *v)
{
    char buf[256], *a, *b;
    snprintf(buf, sizeof buf, "%s", s);
    if (!(a = strchr(buf, ':')) || !(b = strchr(a + 1, ':')))
        return 0;
    *a++ = '\0';
    *b++ = '\0';
    char *end;
    long n = strtol(b, &end, 10);
    v->fn = (int)n;
    return parse_double(buf, &v->fz0) && parse_double(a, &v->fz1) && !*end && n >= 1 &&
           n <= 10000;
}

/* One option at argv[*i]: 1 consumed, 0 unknown, -1 usage error. */
static int view_arg(view_args *v, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--virtual-only") || !strcmp(a, "--no-virtual-only")) {
        v->o.virtual_only = a[2] != 'n';
        return 1;
    }
    static const char *valued[] = {"-o", "--eye", "--focus", "--pupil", "--columns",
                                   "--span", "--sweep", "--focus-sweep", "--delay", "--gamma",
                                   "--tone"};
    int k = -1;
    for (int j = 0; j < (int)(sizeof valued / sizeof *valued); j++)
        if (!strcmp(a, valued[j]))
            k = j;
    if (k < 0)
        return 0;
    if (*i + 1 >= argc)
        return sp_cli_usage("view", "option %s needs a value", a), -1;
    const char *s = argv[++*i];
    double x, y;
    int hb, ok = 1;
    switch (k) {
    case 0:
        if (v->nout >= 8)
            return sp_cli_usage("view", "at most 8 -o outputs"), -1;
        v->out[v->nout++] = s;
        break;
    case 1:
        ok = parse_pair(s, ',', &x, &y, &hb);
        v->o.eye_x_mm = x;
        /* the library reads eye_z <= 0 as "the viewer distance": an eye
         * asked for at or behind the hologram must not silently move there */
        if (ok && hb && !(y > 0))
            return sp_cli_usage("view", "--eye %s: the eye's Z must be > 0 mm (in front "
                                "of the hologram)", s), -1;
        if (ok && hb)
            v->o.eye_z_mm = y;
        break;
    case 2: ok = parse_double(s, &v->o.focus_mm); break;
    case 3: ok = parse_double(s, &v->o.pupil_mm); break;
    case 4: ok = parse_double(s, &x) && x >= 1 && x <= 65536; v->o.columns = (int)x; break;
    case 5:
        ok = parse_pair(s, ',', &v->o.x_min_mm, &v->o.x_max_mm, &hb) && hb &&
             v->o.x_max_mm > v->o.x_min_mm;
        break;
    case 6: ok = parse_double(s, &x) && x >= 1 && x <= 10000; v->sweep = (int)x; break;
    case 7: ok = parse_focus_sweep(s, v); break;
    case 8: ok = parse_double(s, &x) && x >= 1 && x <= 65535; v->delay = (int)x; break;
    case 9: ok = parse_double(s, &v->gamma) && v->gamma > 0; break;
    default:
        if (strcmp(s, "auto") && strcmp(s, "linear")) {
            static const char *const tones[] = {"auto", "linear", NULL};
            char hint[160];
            sp_did_you_mean(s, tones, NULL, hint, sizeof hint);
            return sp_cli_usage("view", "--tone: unknown tone '%s'%s (auto, linear)", s,
                                hint), -1;
        }
        v->linear = s[0] == 'l';
        break;
    }
    if (!ok)
        return sp_cli_usage("view", "bad value '%s' for %s", s, a), -1;
    return 1;
}

static int parse_args(sp_cli_common *c, view_args *v, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (sp_cli_is_help(argv[i])) {
            printf(HELP, SP_CLI_COMMON_HELP_NO_BACKEND);
            return 0;
        }
        int r = sp_cli_common_arg(c, argc, argv, &i);
        if (r == 0)
            r = view_arg(v, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r > 0)
            continue;
        if (argv[i][0] == '-' && argv[i][1])
            return sp_cli_unknown_option("view", argv[i], HELP, SP_CLI_COMMON_HELP);
        if (v->fringe)
            return sp_cli_usage("view", "one fringe file only ('%s' and '%s')", v->fringe,
                                argv[i]);
        v->fringe = argv[i];
    }
    if (!v->fringe)
        return sp_cli_usage("view", "missing the FRINGE file");
    if (v->sweep && v->fn)
        return sp_cli_usage("view", "--sweep and --focus-sweep exclude each other");
    for (int k = 0; k < v->nout; k++) {
        const char *dot = strrchr(v->out[k], '.');
        int sweep = v->sweep || v->fn;
        if (!dot || (strcmp(dot, ".npy") && strcmp(dot, ".png") &&
                     (!sweep || strcmp(dot, ".gif"))))
            return sp_cli_usage("view", "output '%s' must end in .npy or .png%s", v->out[k],
                                sweep ? " (or .gif for a sweep)" : "");
    }
    return -1; /* go on */
}

/* "<stem>" of the first -o (extension dropped), "view" by default. */
static void output_stem(const view_args *v, char *stem, size_t n)
{
    snprintf(stem, n, "%s", v->nout ? v->out[0] : "view");
    char *dot = strrchr(stem, '.'), *slash = strrchr(stem, '/');
    if (dot && (!slash || dot > slash))
        *dot = '\0';
}

/* "Where a twin is present, the viewer says so": once per run. */
static void note_twin(const sp_cli_common *c, const view_args *v, const sp_view_image *ims,
                      int n)
{
    int twin = 0;
    for (int i = 0; i < n; i++)
        twin |= ims[i].twin_visible;
    if (!twin || (v->o.virtual_only == 1 && c->display.nyquist != SP_NYQUIST_SINGLE_SIDEBAND))
        return; /* none, or the --virtual-only warning has said it */
    if (c->display.nyquist != SP_NYQUIST_SINGLE_SIDEBAND)
        sp_warn(&c->ctx, "view: %s was computed with nyquist: seed (both sidebands): its twin "
                "image overlaps the virtual image and shows as a ghost of every edge, focused "
                "in front of the hologram; the default display (preset mark1: single_sideband, "
                "centred reference) computes fringes whose views show the image alone",
                v->fringe);
    else
        sp_warn(&c->ctx, "view: --no-virtual-only: the twin image reaches %s",
                n > 1 ? "some of these eyes" : "this eye");
}

static int run_single(sp_cli_common *c, view_args *v, const float *frame)
{
    sp_view_image im;
    sp_context *ctx = &c->ctx;
    if (sp_view_render(ctx, &c->display, frame, &v->o, &im)) {
        sp_view_image_free(&im);
        return sp_cli_error(ctx);
    }
    note_twin(c, v, &im, 1);
    if (!v->nout)
        v->out[v->nout++] = "view.png";
    int rc = 0;
    for (int k = 0; !rc && k < v->nout; k++) {
        if (sp_view_write(ctx, &c->display, &im, v->out[k], v->linear ? 0 : SP_VIEW_WHITE_AUTO,
                          v->gamma, v->fringe))
            rc = sp_cli_error(ctx);
        else if (!ctx->quiet)
            fprintf(stderr, "wrote %s\n", v->out[k]);
    }
    sp_view_image_free(&im);
    return rc;
}

static int run_sweep(sp_cli_common *c, view_args *v, const float *frame)
{
    sp_context *ctx = &c->ctx;
    int n = v->sweep ? v->sweep : v->fn;
    double from = v->fz0, to = v->fz1;
    sp_sweep_kind kind = v->sweep ? SP_SWEEP_EYE : SP_SWEEP_FOCUS;
    if (kind == SP_SWEEP_EYE &&
        sp_view_zone(ctx, &c->display, v->o.eye_z_mm, v->o.pupil_mm, &from, &to))
        return sp_cli_error(ctx);
    if (kind == SP_SWEEP_EYE && n == 1) /* one eye "across" the zone: its centre */
        from = to = 0.5 * (from + to);
    sp_view_image *ims = calloc((size_t)n, sizeof *ims);
    if (!ims)
        return fprintf(stderr, "scanplane: out of memory\n"), 1;
    int rc = 0;
    if (sp_view_sweep(ctx, &c->display, frame, &v->o, kind, from, to, n, ims))
        rc = sp_cli_error(ctx);
    else
        note_twin(c, v, ims, n);
    char stem[4000], path[4096], base[4100];
    output_stem(v, stem, sizeof stem);
    double scale = 0; /* one scale for all frames, so brightness compares */
    if (!rc && !v->linear)
        scale = sp_view_auto_white(ims, n);
    for (int i = 0; !rc && v->linear && i < n; i++)
        for (size_t q = 0; q < (size_t)ims[i].rows * ims[i].cols; q++)
            scale = ims[i].data[q] > scale ? ims[i].data[q] : scale;
    for (int i = 0; !rc && i < n; i++) {
        snprintf(base, sizeof base, "%s.png", stem);
        sp_cli_frame_path(path, sizeof path, base, i);
        if (sp_view_write(ctx, &c->display, &ims[i], path, scale, v->gamma, v->fringe))
            rc = sp_cli_error(ctx);
    }
    /* An -o FILE.npy asks for the intensities too: <its stem>_NNNN.npy. */
    for (int k = 0; !rc && k < v->nout; k++) {
        const char *dot = strrchr(v->out[k], '.');
        if (!dot || strcmp(dot, ".npy"))
            continue;
        for (int i = 0; !rc && i < n; i++) {
            sp_cli_frame_path(path, sizeof path, v->out[k], i);
            if (sp_view_write(ctx, &c->display, &ims[i], path, scale, v->gamma, v->fringe))
                rc = sp_cli_error(ctx);
        }
    }
    snprintf(path, sizeof path, "%s.gif", stem);
    if (!rc && sp_view_write_gif(ctx, &c->display, ims, n, path, scale, v->gamma, v->delay))
        rc = sp_cli_error(ctx);
    if (!rc && !ctx->quiet)
        fprintf(stderr, "wrote %s and %d frames %s_NNNN.png\n", path, n, stem);
    for (int i = 0; i < n; i++)
        sp_view_image_free(&ims[i]);
    free(ims);
    return rc;
}

/* The outputs, before any work: each -o (and its sidecar), and for a
 * sweep its GIF and first frame, are files in folders that take them. */
static int check_outputs(sp_context *ctx, const view_args *v)
{
    char stem[4000], path[4096];
    output_stem(v, stem, sizeof stem);
    for (int k = 0; k < v->nout; k++) {
        const char *dot = strrchr(v->out[k], '.');
        snprintf(path, sizeof path, "%.*s.json", (int)(dot ? dot - v->out[k] : 0), v->out[k]);
        if (sp_output_check(ctx, v->out[k]) || sp_output_check(ctx, path))
            return -1;
    }
    if (!v->nout && sp_output_check(ctx, "view.png"))
        return -1;
    if (v->sweep || v->fn) {
        snprintf(path, sizeof path, "%s.gif", stem);
        if (sp_output_check(ctx, path))
            return -1;
        snprintf(path, sizeof path, "%s_000.png", stem);
        if (sp_output_check(ctx, path))
            return -1;
    }
    return 0;
}

int sp_cmd_view(int argc, char **argv)
{
    sp_cli_common c;
    sp_cli_common_init(&c);
    view_args v;
    memset(&v, 0, sizeof v);
    sp_view_opts_default(&v.o);
    v.delay = 8;
    int r = parse_args(&c, &v, argc, argv);
    if (r >= 0)
        return r;
    if (!(v.gamma > 0))
        v.gamma = v.linear ? 1.0 : SP_VIEW_GAMMA_AUTO;
    if (check_outputs(&c.ctx, &v))
        return sp_cli_error(&c.ctx);
    float *frame = NULL;
    int rows, cols;
    if (sp_fringe_read(&c.ctx, v.fringe, &frame, &rows, &cols, &c.display))
        return sp_cli_error(&c.ctx);
    /* --display / --set override what the fringe file recorded */
    if (sp_cli_common_finish(&c)) {
        free(frame);
        return 1;
    }
    if (rows != c.display.scanplanes || cols != c.display.samples) {
        fprintf(stderr,
                "scanplane: %s: frame is %d x %d but the display says %d scanplanes x %d "
                "samples\n",
                v.fringe, rows, cols, c.display.scanplanes, c.display.samples);
        free(frame);
        return 1;
    }
    if (v.o.virtual_only == 1 && c.display.nyquist != SP_NYQUIST_SINGLE_SIDEBAND)
        sp_warn(&c.ctx, "view: --virtual-only on a fringe made with nyquist: seed: the twin "
                        "shares the virtual image's band, and eyes at sin a < sin theta "
                        "see nothing");
    /* every image, sidecar and sweep frame appears together, or none */
    if (sp_commit_begin(&c.ctx)) {
        free(frame);
        return sp_cli_error(&c.ctx);
    }
    r = v.sweep || v.fn ? run_sweep(&c, &v, frame) : run_single(&c, &v, frame);
    if (sp_commit_end(&c.ctx, r == 0) && r == 0)
        r = sp_cli_error(&c.ctx);
    free(frame);
    return r;
}
