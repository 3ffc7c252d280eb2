/*
 * cli.h -- the scanplane program: one verb per stage.  The CLI only parses
 * arguments and reports progress; all work is in the library.
 */
#ifndef SP_CLI_H
#define SP_CLI_H

#include "scanplane.h"

/* Each verb: argv[0] is the verb name.  Returns the process exit status
 * (0 success, 1 failure, 2 usage error). */
int sp_cmd_fringe(int argc, char **argv);
int sp_cmd_demo(int argc, char **argv);
int sp_cmd_bench(int argc, char **argv);
int sp_cmd_preview(int argc, char **argv);
int sp_cmd_occlude(int argc, char **argv);
int sp_cmd_render(int argc, char **argv);
int sp_cmd_view(int argc, char **argv);
int sp_cmd_info(int argc, char **argv);
int sp_cmd_facets(int argc, char **argv);

/* The occlusion part of `scanplane bench` (cmd_bench_occlude.c); large:
 * the all-pairs loop on the whole 10^6-point dense scene too. */
int sp_bench_occlusion(sp_context *ctx, int quick, int large);
/* Its dense part (cmd_bench_occlude_dense.c): fast vs all-pairs at 10^5
 * and 10^6 dense points (quick: 10^4 and 10^5). */
int sp_bench_occlusion_dense(sp_context *ctx, int quick, int large);

/* The dense-surface part: a frame of the shaded dense bunny end to end
 * (cmd_bench_dense.c). */
int sp_bench_dense(sp_context *ctx, int quick);
/* Anisotropic points against constant amplitudes (cmd_bench_aniso.c). */
int sp_bench_aniso(sp_context *ctx, int quick);
/* The facet part of `scanplane bench` (cmd_bench_facet.c). */
int sp_bench_facets(sp_context *ctx, const sp_display *d, int quick);
/* The view part of `scanplane bench` (cmd_bench_view.c): 0 on success. */
int sp_bench_view(sp_context *ctx, const sp_display *d, int quick);

/* Options shared by the computing verbs. */
typedef struct sp_cli_common {
    sp_context ctx;
    sp_display display;
    const char *display_file; /* --display FILE, or NULL            */
    int nsets;
    const char *sets[64];     /* --set K=V, applied after the file   */
} sp_cli_common;

/* Initialise: default display, context with progress to stderr when it is
 * a terminal. */
void sp_cli_common_init(sp_cli_common *c);

/*
 * Try to consume a common option at argv[*i] (--display F, --set K=V,
 * --threads N, --backend reference|fast, --quiet, -q).  Returns 1 when
 * consumed (advancing *i past its value), 0 when not a common option, -1 on a
 * usage error (message printed).
 */
int sp_cli_common_arg(sp_cli_common *c, int argc, char **argv, int *i);

/* Apply --display then --set options over c->display (which may already
 * hold a scene's display), then validate.  Prints the error; 0 on success. */
int sp_cli_common_finish(sp_cli_common *c);

/* Help text for the common options, for each verb's --help: all of them
 * (verbs that compute fringes), all but --backend (verbs that use threads
 * but no fringe backend), and only --display, --set, -q, -h (preview).  The
 * options left out of a verb's help are still accepted, and have no effect. */
extern const char SP_CLI_COMMON_HELP[];
extern const char SP_CLI_COMMON_HELP_NO_BACKEND[];
extern const char SP_CLI_COMMON_HELP_DISPLAY[];

/* A label shown before the stage on the progress line ("frame 2 of 12");
 * NULL or "" for none. */
void sp_cli_progress_label(const char *label);

/* Print "scanplane: <ctx->error>" to stderr and return 1. */
int sp_cli_error(const sp_context *ctx);

/* A usage error: prints "scanplane VERB: msg" and a hint, returns 2. */
int sp_cli_usage(const char *verb, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* An unknown option: a usage error (returns 2) that suggests the nearest
 * long option named in the verb's help text or the common help (either may
 * be NULL), e.g. "unknown option '--backface-culling' (did you mean
 * '--backface-cull'?)". */
int sp_cli_unknown_option(const char *verb, const char *arg, const char *help,
                          const char *common_help);

/* 1 when s is -h or --help. */
int sp_cli_is_help(const char *s);

/* ---- Frames (frames.c): one selection and one naming scheme ---------- */

/* Help lines for --frames / --frame (each verb adds its default). */
#define SP_CLI_FRAMES_HELP(dflt)                                                  \
    "  --frames SPEC      frames: all, N or A-B (0-based, inclusive; default " dflt ")\n" \
    "  --frame N          one frame (the same as --frames N)\n"

/* Consume --frames SPEC or --frame N at argv[*i] into *spec (checked, not
 * yet against a scene): 1 consumed, 0 not one, -1 usage error (printed;
 * --all-frames is answered with '--frames all'). */
int sp_cli_frames_arg(const char **spec, int argc, char **argv, int *i);

/* The frames [*f0, *f1] that spec selects in a scene of nframes frames;
 * *numbered = 1 when the spec is a range ("all", "A-B"), whose files carry
 * the frame number even when it selects one frame.  0 on success, else the
 * usage error is printed (naming `scene`, NULL: the default scene) and 2
 * returned. */
int sp_cli_frames_resolve(const char *verb, const char *spec, const char *scene,
                          int nframes, int *f0, int *f1, int *numbered);

/* The file of frame (or sweep view) `index`: "dir/x.png", 7 ->
 * "dir/x_0007.png"; "dir/x", 7 -> "dir/x_0007". */
void sp_cli_frame_path(char *buf, size_t n, const char *base, int index);

/* The fringe stage's checks of the points read from point file `name`
 * (point_check.c): each error names name:line (from o). */
sp_status sp_cli_check_points(sp_context *ctx, const char *name, const sp_pointset *ps,
                              const sp_hiro_origin *o, const sp_display *d);

/* Create a directory and its parents (mkdir -p); 0 on success. */
int sp_cli_mkdirs(const char *path);

#endif
