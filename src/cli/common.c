/*
 * common.c -- options shared by the computing verbs, progress on stderr.
 */
#include "cli/cli.h"
#include "core/suggest.h"

#include <errno.h>
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define HELP_DISPLAY                                                                \
    "  --display FILE     display configuration (YAML/JSON with a display: mapping)\n" \
    "  --set KEY=VALUE    override one display key (repeatable), e.g.\n"              \
    "                     --set samples=8192 --set preset=mark2\n"
#define HELP_THREADS "  --threads N        worker threads, 0 = all cores (default 0)\n"
#define HELP_BACKEND "  --backend B        fringe backend: fast (default) or reference\n"
#define HELP_TAIL                                                                   \
    "  --limit KEY=VALUE  a limit on untrusted input (repeatable): model_cpu_s,\n"      \
    "                     model_memory_mb, yaml_cpu_s, yaml_memory_mb, yaml_file_mb,\n" \
    "                     point_line_mb, point_count (docs/robustness.md)\n"         \
    "  -q, --quiet        no progress line, no warnings\n"                             \
    "  -h, --help         this help\n"

const char SP_CLI_COMMON_HELP[] = HELP_DISPLAY HELP_THREADS HELP_BACKEND HELP_TAIL;
const char SP_CLI_COMMON_HELP_NO_BACKEND[] = HELP_DISPLAY HELP_THREADS HELP_TAIL;
const char SP_CLI_COMMON_HELP_DISPLAY[] = HELP_DISPLAY HELP_TAIL;

/* A single progress line, rewritten in place, at most ~10 times a second,
 * and erased when its stage is done. */
typedef struct {
    double last;
    char label[64]; /* e.g. "frame 2 of 12", before the stage; "" for none */
} progress_state;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void progress_stderr(void *user, const char *stage, double f)
{
    progress_state *p = user;
    double t = now_s();
    if (f < 1.0 && t - p->last < 0.1)
        return;
    p->last = t;
    if (f >= 1.0) /* done: clear the line, so the next stage or message starts clean */
        fprintf(stderr, "\r%-79s\r", "");
    else
        fprintf(stderr, "\r%s%s%-12s %5.1f%%", p->label, p->label[0] ? ": " : "", stage,
                100.0 * (f < 0 ? 0 : f));
    fflush(stderr);
}

static progress_state g_progress_state; /* owned by the CLI process only */

void sp_cli_progress_label(const char *label)
{
    snprintf(g_progress_state.label, sizeof g_progress_state.label, "%s", label ? label : "");
}

void sp_cli_common_init(sp_cli_common *c)
{
    memset(c, 0, sizeof *c);
    sp_context_init(&c->ctx);
    sp_display_default(&c->display);
    if (isatty(fileno(stderr))) {
        c->ctx.progress = progress_stderr;
        c->ctx.progress_user = &g_progress_state;
    }
}

int sp_cli_is_help(const char *s) { return !strcmp(s, "-h") || !strcmp(s, "--help"); }

int sp_cli_usage(const char *verb, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "scanplane %s: ", verb);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n(see 'scanplane %s --help')\n", verb);
    va_end(ap);
    return 2;
}

/* The long options named in a help text: every "--word" token, once. */
static int help_options(const char *help, char names[][40], int n, int cap)
{
    for (const char *p = help ? strstr(help, "--") : NULL; p && n < cap;
         p = strstr(p + 2, "--")) {
        if (p > help && (isalnum((unsigned char)p[-1]) || p[-1] == '-'))
            continue;
        int len = 2;
        while (len < 39 && (isalnum((unsigned char)p[len]) || p[len] == '-'))
            len++;
        if (len == 2)
            continue;
        char word[40];
        memcpy(word, p, (size_t)len);
        word[len] = '\0';
        int seen = 0;
        for (int k = 0; k < n && !seen; k++)
            seen = !strcmp(names[k], word);
        if (!seen)
            memcpy(names[n++], word, (size_t)len + 1);
    }
    return n;
}

int sp_cli_unknown_option(const char *verb, const char *arg, const char *help,
                          const char *common_help)
{
    static char names[256][40];
    const char *known[257];
    int n = help_options(help, names, 0, 256);
    n = help_options(common_help, names, n, 256);
    for (int k = 0; k < n; k++)
        known[k] = names[k];
    known[n] = NULL;
    char hint[128];
    return sp_cli_usage(verb, "unknown option '%s'%s", arg,
                        sp_did_you_mean(arg, known, NULL, hint, sizeof hint));
}

int sp_cli_error(const sp_context *ctx)
{
    fprintf(stderr, "scanplane: %s\n", ctx->error[0] ? ctx->error : "failed");
    return 1;
}

static int need_value(int argc, char **argv, int i)
{
    if (i + 1 >= argc) {
        sp_cli_usage(argv[0], "option %s needs a value", argv[i]);
        return 0;
    }
    return 1;
}

int sp_cli_common_arg(sp_cli_common *c, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
        c->ctx.quiet = 1;
        return 1;
    }
    if (strcmp(a, "--display") && strcmp(a, "--set") && strcmp(a, "--threads") &&
        strcmp(a, "--backend") && strcmp(a, "--limit"))
        return 0;
    if (!need_value(argc, argv, *i))
        return -1;
    const char *v = argv[++*i];
    if (!strcmp(a, "--display")) {
        c->display_file = v;
    } else if (!strcmp(a, "--limit")) {
        char key[64];
        const char *eq = strchr(v, '=');
        size_t n = eq ? (size_t)(eq - v) : 0;
        if (!eq || n >= sizeof key) {
            sp_cli_usage(argv[0], "--limit expects KEY=VALUE, got '%s'", v);
            return -1;
        }
        memcpy(key, v, n);
        key[n] = '\0';
        if (sp_limits_set(&c->ctx, &c->ctx.limits, key, eq + 1)) {
            sp_cli_usage(argv[0], "--limit: %s", c->ctx.error);
            return -1;
        }
    } else if (!strcmp(a, "--set")) {
        if (!strchr(v, '=') || c->nsets >= 64) {
            sp_cli_usage(argv[0], "--set expects KEY=VALUE, got '%s'", v);
            return -1;
        }
        c->sets[c->nsets++] = v;
    } else if (!strcmp(a, "--threads")) {
        char *end;
        long n = strtol(v, &end, 10);
        if (end == v || *end || n < 0 || n > 1024) {
            sp_cli_usage(argv[0], "--threads expects 0 (all cores) to 1024, got '%s'", v);
            return -1;
        }
        c->ctx.threads = (int)n;
    } else {
        if (!strcmp(v, "fast"))
            c->ctx.backend = SP_BACKEND_FAST;
        else if (!strcmp(v, "reference"))
            c->ctx.backend = SP_BACKEND_REFERENCE;
        else {
            sp_cli_usage(argv[0], "--backend expects fast or reference, got '%s'", v);
            return -1;
        }
    }
    return 1;
}

int sp_cli_common_finish(sp_cli_common *c)
{
    sp_context *ctx = &c->ctx;
    if (c->display_file && sp_display_load(ctx, &c->display, c->display_file))
        return sp_cli_error(ctx);
    /* Two passes: --set preset=P first, then the other keys, so a preset
     * never undoes a key set beside it (as in a file, where the preset is
     * applied before the other keys whatever their order). */
    for (int k = 0; k < 2 * c->nsets; k++) {
        char key[128];
        const char *kv = c->sets[k % c->nsets];
        const char *eq = strchr(kv, '=');
        size_t n = (size_t)(eq - kv);
        if (n >= sizeof key)
            n = sizeof key - 1;
        memcpy(key, kv, n);
        key[n] = '\0';
        if ((k < c->nsets) != !strcmp(key, "preset"))
            continue;
        if (sp_display_set(ctx, &c->display, key, eq + 1)) {
            char msg[SP_ERROR_MAX];
            snprintf(msg, sizeof msg, "%s", ctx->error);
            sp_fail(ctx, SP_ERR_INVALID, "--set %s", msg);
            return sp_cli_error(ctx);
        }
    }
    if (sp_display_validate(ctx, &c->display))
        return sp_cli_error(ctx);
    return 0;
}

int sp_cli_mkdirs(const char *path)
{
    char buf[4096];
    size_t n = strlen(path);
    if (n == 0 || n >= sizeof buf)
        return -1;
    memcpy(buf, path, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0777) && errno != EEXIST)
                return -1;
            buf[i] = c;
        }
    }
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode) ? 0 : -1;
}
