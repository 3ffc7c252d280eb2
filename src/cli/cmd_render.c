/*
 * cmd_render.c -- `scanplane render`: the whole pipeline per frame,
 * scene -> slice -> occlude -> fringe -> encode, plus the point file, the
 * preview image and a numerically reconstructed view sweep (GIF).
 * With no scene it renders the built-in tumbling cubes (the README's first
 * command).  Argument parsing, file naming and progress only.
 * Under mpirun the frames are dealt out to the processes (frame f0 + k to
 * rank k mod N), each writes its frames' files, rank 0 the report
 * (docs/mpi.md).
 */
#include "cli/cli.h"
#include "cli/cli_volume.h"
#include "cli/par/par.h"
#include "cli/render_report.h"
#include "occlude/occlude_cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char HELP[] =
    "usage: scanplane render [SCENE] -o OUTDIR [options]\n"
    "\n"
    "Render holograms: for each frame, slice the scene into scanplanes, run the\n"
    "occlusion filter, compute the fringe pattern and encode it.  With no SCENE\n"
    "the built-in tumbling cubes (12 frames) are rendered.  Per frame N writes\n"
    "  OUTDIR/frame_NNNN.npy .png .raw + .json  fringe pattern and its sidecar\n"
    "  OUTDIR/frame_NNNN.hiro                   the visible points (point file)\n"
    "  OUTDIR/preview_NNNN.png                  ordinary 2-D preview\n"
    "  OUTDIR/view_NNNN.gif                     simulated eye views across the\n"
    "                                           view zone (numerical reconstruction)\n"
    "  OUTDIR/view_eyeKK_NNNN.png (+ .json)     each of those views\n"
    "  OUTDIR/view_NNNN.png (+ .json)           the view from the zone centre\n"
    "and for the run OUTDIR/index.html, a report to open in a browser: per frame\n"
    "the preview beside the reconstruction, the eye sweep with a slider, and the\n"
    "display and the stage timings.\n"
    "\n"
    "  -o, --output DIR   output directory (created if needed; required)\n"
    SP_CLI_FRAMES_HELP("all")
    "  --formats LIST     fringe formats, comma separated (default npy,png,raw)\n"
    "  --clip P           map the [P, 100-P] percentiles of each frame to the byte\n"
    "                     levels instead of [min, max] (png and raw; 0 <= P < 50,\n"
    "                     default 0)\n"
    "  --png-bits B       8 (default) or 16\n"
    "  --no-preview       skip the preview images\n"
    "  --no-view          skip the view sweeps\n"
    "  --view-count N     eye positions in each view sweep (default 7)\n"
    "  --no-report        no index.html\n"
    "  --stream           compute and write each frame band by band (a few\n"
    "                     scanplanes at a time): the points and fringe rows of a\n"
    "                     band in memory, not the frame's; no eye views\n"
    SP_CLI_ALLOW_EMPTY_HELP
    OCC_CLI_OPTS_HELP
    "%s";

typedef struct render_args {
    const char *scene, *outdir, *frames, *formats;
    int preview, view, view_count;
    int nth, count; /* this frame is the nth of count rendered (1-based) */
    int report;
    sp_render_report *rep; /* the HTML report, or NULL */
    int allow_empty; /* --allow-empty: write frames that image nothing */
    int stream;      /* --stream: band by band (render_stream.c), no views */
    int shared;      /* fewer frames than processes: each frame shared (render_share.c) */
    sp_encode_opts enc; /* --clip, --png-bits */
} render_args;

/* Mean depth of the visible points: where the view sweep focuses. */
static double mean_depth(const sp_pointset *ps)
{
    double s = 0;
    size_t n = 0;
    for (int j = 0; j < ps->nlines; j++)
        for (int i = 0; i < ps->lines[j].count; i++, n++)
            s += ps->lines[j].pts[i].z;
    return n ? s / (double)n : 0.0;
}

/* The fringe files of one frame; with fr == NULL only the checks that
 * writing them would make (run before any work). */
static sp_status write_fringes(sp_context *ctx, const sp_display *d, const float *fr,
                               const char *stem, const char *formats, const sp_encode_opts *eo)
{
    if (strlen(stem) > 4096)
        return sp_fail(ctx, SP_ERR_INVALID, "%.64s...: output path too long", stem);
    char list[256], paths[8][4200];
    const char *pp[8];
    int n = 0;
    snprintf(list, sizeof list, "%s", formats);
    for (char *tok = strtok(list, ","); tok && n < 8; tok = strtok(NULL, ",")) {
        if (strcmp(tok, "npy") && strcmp(tok, "png") && strcmp(tok, "raw"))
            return sp_fail(ctx, SP_ERR_INVALID, "--formats: unknown format '%s' (npy, png, raw)", tok);
        snprintf(paths[n], sizeof paths[n], "%s.%s", stem, tok);
        pp[n] = paths[n];
        n++;
    }
    if (n == 0)
        return SP_OK;
    return fr ? sp_encode_write(ctx, d, fr, eo, pp, n) : sp_encode_check(ctx, d, eo, pp, n);
}

/* Time since *t0 into the report's stage (if any); *t0 moves on. */
static void stage_done(const render_args *ra, sp_rr_stage st, double *t0)
{
    double t = sp_rr_now();
    if (ra->rep)
        sp_rr_stage_time(ra->rep, st, t - *t0);
    *t0 = t;
}

/* The occlusion statistics line, for the log and the report. */
static void report_stats(const render_args *ra, const sp_occlude_stats *st, int scanplanes)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = ra->rep ? open_memstream(&buf, &len) : NULL;
    if (!m)
        return;
    sp_occ_cli_print_stats(m, st, scanplanes);
    fclose(m);
    sp_rr_stats(ra->rep, buf);
    free(buf);
}

/* One frame: all outputs, or an error naming what failed. */
static sp_status render_frame(sp_context *ctx, sp_scene *sc, const sp_display *d,
                              const sp_occlude_opts *o, const render_args *ra, int f,
                              float *fr)
{
    char stem[4096], path[4200], base[4096];
    snprintf(base, sizeof base, "%s/frame", ra->outdir);
    sp_cli_frame_path(stem, sizeof stem, base, f);
    sp_pointset ps;
    sp_occlude_stats st;
    memset(&st, 0, sizeof st);
    double t0 = sp_rr_now();
    /* a frame's files appear together or not at all */
    sp_status s = sp_commit_begin(ctx);
    if (s)
        return s;
    int root = !ra->shared || sp_par_root(); /* this process writes the frame's files */
    double depth = 0;
    size_t npoints = 0;
    memset(&ps, 0, sizeof ps);
    s = ra->rep && root ? sp_rr_frame(ctx, ra->rep, f) : SP_OK;
    if (!s && ra->shared) {
        s = sp_render_share_frame(ctx, sc, d, o, f, stem, ra->stream ? ra->formats : NULL,
                                  &ra->enc, fr, &st, &depth, &npoints);
        stage_done(ra, SP_RR_FRINGE, &t0);
        if (!root) { /* the rest is rank 0's */
            sp_status c = sp_commit_end(ctx, s == SP_OK);
            return s ? s : c;
        }
    } else if (!s && ra->stream) {
        s = sp_render_stream_frame(ctx, sc, d, o, f, stem, ra->formats, &ra->enc, &st);
        stage_done(ra, SP_RR_FRINGE, &t0);
    } else if (!s) {
        s = sp_occlude_scene(ctx, sc, d, f, o, &ps, &st);
        depth = mean_depth(&ps);
        npoints = sp_pointset_count(&ps);
        stage_done(ra, SP_RR_OCCLUDE, &t0);
        if (!s) {
            snprintf(path, sizeof path, "%s.hiro", stem);
            s = sp_hiro_write(ctx, path, &ps, 0);
            stage_done(ra, SP_RR_POINTS, &t0);
        }
        if (!s) {
            s = sp_fringe_frame(ctx, d, &ps, fr);
            stage_done(ra, SP_RR_FRINGE, &t0);
        }
    }
    if (!s && !ra->stream) {
        s = write_fringes(ctx, d, fr, stem, ra->formats, &ra->enc);
        stage_done(ra, SP_RR_ENCODE, &t0);
    }
    if (!s && ra->preview) {
        snprintf(base, sizeof base, "%s/preview.png", ra->outdir);
        sp_cli_frame_path(path, sizeof path, base, f);
        s = sp_preview_write_png(ctx, sc, NULL, f, path);
        if (!s && ra->rep)
            sp_rr_preview(ra->rep, path);
        stage_done(ra, SP_RR_PREVIEW, &t0);
    }
    if (!s && ra->rep && ra->view && ra->stream) {
        sp_rr_no_views(ra->rep, "--stream: the eye views need the whole frame (scanplane "
                       "view FRAME.npy makes them)");
    } else if (!s && ra->view && npoints > 0) {
        s = sp_render_views(ctx, d, fr, depth, ra->view_count, ra->outdir, f, ra->rep);
        stage_done(ra, SP_RR_VIEWS, &t0);
    } else if (!s && ra->rep && ra->view) {
        sp_rr_no_views(ra->rep, "no visible points in this frame");
    }
    sp_status c = sp_commit_end(ctx, s == SP_OK);
    s = s ? s : c;
    if (!s)
        report_stats(ra, &st, d->scanplanes);
    if (!s && !ctx->quiet) {
        fprintf(stderr, "frame %d of %d (frame_%04d): ", ra->nth, ra->count, f);
        sp_occ_cli_print_stats(stderr, &st, d->scanplanes);
        fputc('\n', stderr);
    }
    sp_pointset_free(&ps);
    return s;
}

static int parse_args(int argc, char **argv, sp_cli_common *c, sp_occlude_opts *o,
                      render_args *ra)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int r = sp_cli_common_arg(c, argc, argv, &i);
        if (!r)
            r = sp_occ_cli_opts_arg(o, argc, argv, &i);
        if (!r)
            r = sp_cli_frames_arg(&ra->frames, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r)
            continue;
        if (sp_cli_is_help(a)) {
            printf(HELP, SP_CLI_COMMON_HELP);
            return -1;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output") || !strcmp(a, "--formats") ||
                   !strcmp(a, "--view-count")) {
            if (++i >= argc)
                return sp_cli_usage(argv[0], "%s needs a value", a);
            if (a[1] == 'o' || !strcmp(a, "--output"))
                ra->outdir = argv[i];
            else if (!strcmp(a, "--formats"))
                ra->formats = argv[i];
            else if (sp_occ_cli_int(argv[i], 1, 99, &ra->view_count))
                return sp_cli_usage(argv[0], "--view-count expects 1..99");
        } else if (!strcmp(a, "--no-preview")) {
            ra->preview = 0;
        } else if (!strcmp(a, "--no-view")) {
            ra->view = 0;
        } else if (!strcmp(a, "--no-report")) {
            ra->report = 0;
        } else if (!strcmp(a, "--allow-empty")) {
            ra->allow_empty = 1;
        } else if (!strcmp(a, "--clip") || !strcmp(a, "--png-bits")) {
            const char *v = ++i < argc ? argv[i] : NULL;
            char *end = NULL;
            double x = v ? strtod(v, &end) : 0;
            if (!v)
                return sp_cli_usage(argv[0], "%s needs a value", a);
            if (a[2] == 'c' && (end == v || *end || !(x >= 0 && x < 50)))
                return sp_cli_usage(argv[0], "--clip expects a number in [0, 50), got '%s'", v);
            if (a[2] == 'p' && strcmp(v, "8") && strcmp(v, "16"))
                return sp_cli_usage(argv[0], "--png-bits expects 8 or 16, got '%s'", v);
            if (a[2] == 'c')
                ra->enc.clip_percentile = x;
            else
                ra->enc.png_bits = atoi(v);
        } else if (!strcmp(a, "--stream")) {
            ra->stream = 1;
        } else if (a[0] == '-' && a[1]) {
            return sp_cli_unknown_option(argv[0], a, HELP, SP_CLI_COMMON_HELP);
        } else if (!ra->scene) {
            ra->scene = a;
        } else {
            return sp_cli_usage(argv[0], "more than one scene ('%s', '%s')", ra->scene, a);
        }
    }
    if (!ra->outdir)
        return sp_cli_usage(argv[0], "an output directory is needed (-o OUTDIR)");
    /* Check --formats now, before any folder or file is made. */
    char list[256];
    if (strlen(ra->formats) >= sizeof list)
        return sp_cli_usage(argv[0], "--formats: list too long (npy, png, raw)");
    snprintf(list, sizeof list, "%s", ra->formats);
    for (char *tok = strtok(list, ","); tok; tok = strtok(NULL, ","))
        if (strcmp(tok, "npy") && strcmp(tok, "png") && strcmp(tok, "raw"))
            return sp_cli_usage(argv[0], "--formats: unknown format '%s' (npy, png, raw)", tok);
    return 0;
}

/* The report of this run; a stale index.html of an earlier run in the same
 * directory is removed first, so that a failed run leaves no report. */
static sp_status start_report(sp_context *ctx, render_args *ra, const sp_display *d)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/index.html", ra->outdir);
    if (sp_par_root())
        remove(path);
    if (!ra->report)
        return SP_OK;
    return sp_rr_create(ctx, &ra->rep, ra->outdir, ra->scene, d, ra->view ? ra->view_count : 0);
}

static int render_main(int argc, char **argv)
{
    sp_cli_common c;
    sp_cli_common_init(&c);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    render_args ra = {NULL, NULL, "all", "npy,png,raw", 1, 1, 7, 0, 0, 1, NULL, 0, 0, 0, {0, 8}};
    sp_encode_opts_default(&ra.enc);
    int r = parse_args(argc, argv, &c, &o, &ra);
    if (r)
        return r < 0 ? 0 : r;
    sp_context *ctx = &c.ctx;
    sp_scene sc;
    if (sp_occ_cli_load_scene(ctx, ra.scene, &sc))
        return sp_cli_error(ctx);
    sp_occ_cli_scene_phases(&o, argc, argv, &sc);
    c.display = sc.display;
    int f0, f1, numbered, rc = 0;
    if (sp_cli_common_finish(&c)) {
        sp_scene_free(&sc);
        return 1;
    }
    sc.display = c.display; /* the preview sees the same display */
    if (sp_cli_frames_resolve(argv[0], ra.frames, ra.scene, sc.frames, &f0, &f1, &numbered)) {
        sp_scene_free(&sc);
        return 2;
    }
    /* before anything is written: refuse frames that image nothing */
    if (sp_cli_volume_check(ctx, &sc, &c.display, &o, f0, f1, ra.allow_empty)) {
        sp_scene_free(&sc);
        return 1;
    }
    if (sp_cli_mkdirs(ra.outdir)) {
        sp_fail(ctx, SP_ERR_IO, "%s: cannot create the output directory", ra.outdir);
        sp_scene_free(&sc);
        return sp_cli_error(ctx);
    }
    const sp_display *d = &c.display;
    char stem0[4096], base0[4096];
    snprintf(base0, sizeof base0, "%s/frame", ra.outdir);
    sp_cli_frame_path(stem0, sizeof stem0, base0, f0);
    if (write_fringes(ctx, d, NULL, stem0, ra.formats, &ra.enc)) { /* outputs checked before work */
        sp_scene_free(&sc);
        return sp_cli_error(ctx);
    }
    if (ra.view && !ra.stream && d->nyquist != SP_NYQUIST_SINGLE_SIDEBAND)
        sp_warn(ctx, "render: the display uses nyquist: seed (both sidebands): the twin image "
                "overlaps the virtual image in every view; the default display (preset mark1) "
                "gives the image alone");
    /* --stream holds no frame: its rows go to a spill file (render_stream.c) */
    float *fr = ra.stream ? NULL : malloc((size_t)d->scanplanes * (size_t)d->samples * sizeof *fr);
    if (!fr && !ra.stream)
        sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory for a %d x %d frame", d->scanplanes,
                d->samples);
    /* every process is ready, or none goes on */
    if (sp_par_agree(ctx, (!fr && !ra.stream) || start_report(ctx, &ra, d))) {
        sp_rr_free(ra.rep);
        free(fr);
        sp_scene_free(&sc);
        return sp_cli_error(ctx);
    }
    ra.count = f1 - f0 + 1;
    int procs = sp_par_size(), me = sp_par_rank();
    /* round k: rank r renders frame f0 + k procs + r; after each round all
     * know whether every frame so far succeeded.  With fewer frames than
     * processes every process works on every frame: round k is frame f0 + k */
    ra.shared = procs > 1 && ra.count < procs;
    int step = ra.shared ? 1 : procs, mine = ra.shared ? 0 : me;
    for (int k = 0; k * step < ra.count && !rc; k++) {
        int f = f0 + k * step + mine, failed = 0;
        if (f <= f1) {
            char label[64];
            ra.nth = f - f0 + 1;
            snprintf(label, sizeof label, "frame %d of %d", ra.nth, ra.count);
            sp_cli_progress_label(label);
            sp_progress(ctx, "render", (double)(f - f0) / (f1 - f0 + 1));
            failed = render_frame(ctx, &sc, d, &o, &ra, f, fr) != SP_OK;
        }
        if (sp_par_agree(ctx, failed))
            rc = sp_cli_error(ctx);
    }
    sp_cli_progress_label(NULL);
    if (!rc && ra.rep && sp_par_agree(ctx, sp_rr_gather(ctx, ra.rep) != SP_OK))
        rc = sp_cli_error(ctx);
    if (!rc && ra.rep && sp_par_root() && sp_rr_write(ctx, ra.rep))
        rc = sp_cli_error(ctx);
    sp_rr_free(ra.rep);
    if (!rc) {
        sp_progress(ctx, "render", 1.0);
        if (!ctx->quiet)
            fprintf(stderr, "rendered frames %d..%d into %s%s%s\n", f0, f1, ra.outdir,
                    ra.outdir[0] && ra.outdir[strlen(ra.outdir) - 1] == '/' ? "" : "/",
                    ra.shared  ? " (scanplanes shared by the MPI processes)"
                    : procs > 1 ? " (frames shared by the MPI processes)"
                                : "");
    }
    free(fr);
    sp_scene_free(&sc);
    return rc;
}

int sp_cmd_render(int argc, char **argv)
{
    sp_cli_common c0;
    sp_cli_common_init(&c0);
    if (sp_par_begin(&c0.ctx, &argc, &argv))
        return sp_cli_error(&c0.ctx);
    return sp_par_end(render_main(argc, argv));
}
