/*
 * cmd_fringe.c -- `scanplane fringe POINTS.hiro -o OUT.{npy,png,raw}...
 * [--field FIELD.npy]`: a point file -> the hologram fringe of the display,
 * written in every format asked for, plus the sidecar <stem>.json; and/or
 * the object field before interference (complex64 .npy + its sidecar).
 * Under mpirun each process computes a block of scanplanes; rank 0 gathers
 * the rows and writes every file (docs/mpi.md).
 */
#include "cli/cli.h"
#include "cli/par/par.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAX_OUTPUTS 16

static const char HELP[] =
    "usage: scanplane fringe POINTS.hiro -o OUT.{npy,png,raw} [-o ...] [options]\n"
    "       scanplane fringe POINTS.hiro --field FIELD.npy [-o ...] [options]\n"
    "\n"
    "Computes the hologram fringe pattern of the points in a Hiroshified point file\n"
    "(seed Appendix A format, see docs) on the display, and writes it. The format of\n"
    "each output comes from its extension:\n"
    "  .npy   float32 array (scanplanes x samples), row 0 = top, un-normalised intensity\n"
    "  .png   greyscale image, intensity mapped to [0, 1] (global per frame)\n"
    "  .raw   the display's 8-bit stream: line-major, one byte per sample\n"
    "Next to each output, <stem>.json records the display and the byte mapping.\n"
    "With --field, also (or instead) the object field itself, before interference:\n"
    "  U(x) = sum over the points of a g(r) exp(i (k r + phi)), complex64 .npy\n"
    "  (scanplanes x samples), WITHOUT the reference wave's exp(-i k x sin(theta));\n"
    "  FIELD.json says exactly what it holds (docs/io.md \"Object field files\").\n"
    "\n"
    "options:\n"
    "  -o, --output FILE  output file (repeatable; at least one, or --field)\n"
    "  --field FIELD.npy  write the complex object field too (its own stem)\n"
    "  --clip P           map the [P, 100-P] percentiles to [0, 255] instead of\n"
    "                     [min, max] (png and raw; 0 <= P < 50, default 0)\n"
    "  --png-bits B       8 (default) or 16\n"
    "%s";

typedef struct {
    sp_cli_common common;
    const char *points;
    const char *outputs[MAX_OUTPUTS];
    int noutputs;
    const char *field; /* --field FIELD.npy, or NULL */
    sp_encode_opts enc;
} fringe_args;

static int parse_number(const char *verb, const char *opt, const char *v, double lo,
                        double hi, double *out)
{
    char *end;
    double x = strtod(v, &end);
    if (end == v || *end || !(x >= lo && x < hi))
        return sp_cli_usage(verb, "%s expects a number in [%g, %g), got '%s'", opt, lo, hi, v);
    *out = x;
    return 0;
}

/* The stem of a path: without its extension (the sidecar is <stem>.json). */
static size_t stem_len(const char *path)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    return dot && dot != base ? (size_t)(dot - path) : strlen(path);
}

/* --field must be .npy and have a stem (so a sidecar) of its own. */
static int check_field_path(const char *verb, const fringe_args *a)
{
    size_t n = strlen(a->field), st = stem_len(a->field);
    if (n < 5 || strcasecmp(a->field + n - 4, ".npy") || st != n - 4)
        return sp_cli_usage(verb, "--field '%s': the object field is written as .npy "
                            "(complex64) only, e.g. --field field.npy", a->field);
    for (int i = 0; i < a->noutputs; i++)
        if (stem_len(a->outputs[i]) == st && !strncmp(a->outputs[i], a->field, st))
            return sp_cli_usage(verb, "--field '%s' and -o '%s' share the stem '%.*s' (so "
                                "the sidecar %.*s.json): give the field its own name, e.g. "
                                "--field %.*s_field.npy", a->field, a->outputs[i], (int)st,
                                a->field, (int)st, a->field, (int)st, a->field);
    return 0;
}

/* Returns -1 to continue, else the exit status. */
static int parse_args(fringe_args *a, int argc, char **argv)
{
    const char *verb = argv[0];
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        int r = sp_cli_common_arg(&a->common, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r > 0)
            continue;
        if (sp_cli_is_help(s)) {
            printf(HELP, SP_CLI_COMMON_HELP);
            return 0;
        }
        int has_value = !strcmp(s, "-o") || !strcmp(s, "--output") || !strcmp(s, "--clip") ||
                        !strcmp(s, "--png-bits") || !strcmp(s, "--field");
        if (has_value && i + 1 >= argc)
            return sp_cli_usage(verb, "option %s needs a value", s);
        if (!strcmp(s, "-o") || !strcmp(s, "--output")) {
            if (a->noutputs >= MAX_OUTPUTS)
                return sp_cli_usage(verb, "at most %d outputs", MAX_OUTPUTS);
            a->outputs[a->noutputs++] = argv[++i];
        } else if (!strcmp(s, "--field")) {
            if (a->field)
                return sp_cli_usage(verb, "--field is given once (got '%s' and '%s')",
                                    a->field, argv[i + 1]);
            a->field = argv[++i];
        } else if (!strcmp(s, "--clip")) {
            if (parse_number(verb, s, argv[++i], 0, 50, &a->enc.clip_percentile))
                return 2;
        } else if (!strcmp(s, "--png-bits")) {
            const char *v = argv[++i];
            if (strcmp(v, "8") && strcmp(v, "16"))
                return sp_cli_usage(verb, "--png-bits expects 8 or 16, got '%s'", v);
            a->enc.png_bits = atoi(v);
        } else if (s[0] == '-' && s[1]) {
            return sp_cli_unknown_option(verb, s, HELP, SP_CLI_COMMON_HELP);
        } else if (a->points) {
            return sp_cli_usage(verb, "one point file only (got '%s' and '%s')", a->points, s);
        } else {
            a->points = s;
        }
    }
    if (!a->points)
        return sp_cli_usage(verb, "missing the point file");
    if (a->noutputs == 0 && !a->field)
        return sp_cli_usage(verb, "missing an output (-o OUT.npy, .png or .raw, or --field "
                            "FIELD.npy)");
    if (a->field && check_field_path(verb, a))
        return 2;
    return -1;
}

/* " (N MPI processes)" after a file's name in a distributed run. */
static const char *by_procs(void)
{
    static char buf[64];
    if (sp_par_size() == 1)
        return "";
    snprintf(buf, sizeof buf, " (%d MPI processes)", sp_par_size());
    return buf;
}

/*
 * The rows of ps on d, `per` floats per sample (1: the fringe, 2: the
 * field), computed by the processes in blocks of scanplanes (sp_par_share)
 * and gathered on rank 0: *out is the whole frame there (malloc'd), NULL
 * elsewhere.  0, or 1 on every process with the error in ctx.
 */
static int compute_rows(sp_context *ctx, const sp_display *d, const sp_pointset *ps, int per,
                        float **out)
{
    int procs = sp_par_size(), me = sp_par_rank(), j0, j1;
    size_t row = (size_t)per * (size_t)d->samples;
    size_t *counts = calloc((size_t)procs, sizeof *counts);
    for (int r = 0; counts && r < procs; r++) {
        sp_par_share(d->scanplanes, r, procs, &j0, &j1);
        counts[r] = (size_t)(j1 - j0) * row;
    }
    sp_par_share(d->scanplanes, me, procs, &j0, &j1);
    /* rank 0 computes its block (the first) in place in the whole frame */
    size_t n = sp_par_root() ? (size_t)d->scanplanes * row : (size_t)(j1 - j0) * row;
    float *buf = counts ? malloc((n ? n : 1) * sizeof *buf) : NULL;
    sp_status s = buf ? SP_OK : sp_fail(ctx, SP_ERR_NOMEM, "out of memory for a %d x %d %s",
                                        d->scanplanes, d->samples, per == 2 ? "complex field"
                                                                             : "frame");
    if (!s && j1 > j0)
        s = per == 2 ? sp_fringe_field_rows(ctx, d, ps, j0, j1 - j0, buf)
                     : sp_fringe_rows(ctx, d, ps, j0, j1 - j0, buf);
    if (sp_par_agree(ctx, s != SP_OK) ||
        sp_par_agree(ctx, sp_par_gather_floats(ctx, buf, counts, buf) != SP_OK)) {
        free(buf);
        free(counts);
        return 1;
    }
    free(counts);
    if (!sp_par_root()) {
        free(buf);
        buf = NULL;
    }
    *out = buf;
    return 0;
}

/* The object field of ps (lines that fit d) to path, complex64 + sidecar. */
static int write_field(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                       const char *path)
{
    float *field = NULL;
    if (compute_rows(ctx, d, ps, 2, &field))
        return sp_cli_error(ctx);
    if (!field) /* not rank 0 */
        return 0;
    sp_status s = sp_field_write(ctx, d, field, ctx->backend, path);
    free(field);
    if (s)
        return sp_cli_error(ctx);
    if (!ctx->quiet)
        fprintf(stderr, "wrote %s (complex object field)%s\n", path, by_procs());
    return 0;
}

/* The fringe of ps (lines that fit d) to every output. */
static int write_fringe(sp_context *ctx, const sp_display *d, const sp_pointset *ps,
                        const sp_encode_opts *enc, const char *const *outputs, int n)
{
    float *frame = NULL;
    if (compute_rows(ctx, d, ps, 1, &frame))
        return sp_cli_error(ctx);
    if (!frame) /* not rank 0 */
        return 0;
    sp_status s = sp_encode_write(ctx, d, frame, enc, outputs, n);
    free(frame);
    if (s)
        return sp_cli_error(ctx);
    if (!ctx->quiet)
        for (int i = 0; i < n; i++)
            fprintf(stderr, "wrote %s%s\n", outputs[i], by_procs());
    return 0;
}

/* Compute the frame of ps on d and write every output (and the field when
 * asked).  Lines of ps past the display must be empty (checked). */
static int compute_and_write(sp_context *ctx, const sp_display *d, const char *name,
                             const sp_pointset *ps, const sp_hiro_origin *origin,
                             const sp_encode_opts *enc, const char *const *outputs, int n,
                             const char *field)
{
    if (sp_cli_check_points(ctx, name, ps, origin, d))
        return sp_cli_error(ctx);
    if (sp_pointset_count(ps) == 0)
        sp_warn(ctx, "%s: no points: the fringe is blank", name);
    sp_pointset view = *ps; /* shallow: the lines that fit the display */
    if (view.nlines > d->scanplanes)
        view.nlines = d->scanplanes;
    /* the fringe files and the field: one result, all or nothing */
    if (sp_commit_begin(ctx))
        return sp_cli_error(ctx);
    int rc = n > 0 ? write_fringe(ctx, d, &view, enc, outputs, n) : 0;
    if (!rc && field)
        rc = write_field(ctx, d, &view, field);
    if (sp_commit_end(ctx, rc == 0) && rc == 0)
        rc = sp_cli_error(ctx);
    return rc;
}

static int fringe_main(int argc, char **argv)
{
    fringe_args a;
    memset(&a, 0, sizeof a);
    sp_cli_common_init(&a.common);
    sp_encode_opts_default(&a.enc);
    int r = parse_args(&a, argc, argv);
    if (r >= 0)
        return r;
    if (sp_cli_common_finish(&a.common))
        return 1;
    sp_context *ctx = &a.common.ctx;
    /* every output is checked before any work */
    if ((a.noutputs > 0 &&
         sp_encode_check(ctx, &a.common.display, &a.enc, a.outputs, a.noutputs)) ||
        (a.field && sp_output_check(ctx, a.field)))
        return sp_cli_error(ctx);
    sp_pointset ps;
    sp_hiro_origin origin;
    if (sp_hiro_read_origin(ctx, a.points, &ps, &origin))
        return sp_cli_error(ctx);
    r = compute_and_write(ctx, &a.common.display, a.points, &ps, &origin, &a.enc, a.outputs,
                          a.noutputs, a.field);
    sp_hiro_origin_free(&origin);
    sp_pointset_free(&ps);
    return r;
}

int sp_cmd_fringe(int argc, char **argv)
{
    sp_cli_common c0;
    sp_cli_common_init(&c0);
    if (sp_par_begin(&c0.ctx, &argc, &argv))
        return sp_cli_error(&c0.ctx);
    return sp_par_end(fringe_main(argc, argv));
}
