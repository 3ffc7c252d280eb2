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

/* The occlusion part of `scanplane bench` (cmd_bench_occlude.c). */
int sp_bench_occlusion(sp_context *ctx, int quick);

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

/* Print "scanplane: <ctx->error>" to stderr and return 1. */
int sp_cli_error(const sp_context *ctx);

/* A usage error: prints "scanplane VERB: msg" and a hint, returns 2. */
int sp_cli_usage(const char *verb, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* 1 when s is -h or --help. */
int sp_cli_is_help(const char *s);

/* Create a directory and its parents (mkdir -p); 0 on success. */
int sp_cli_mkdirs(const char *path);

#endif
