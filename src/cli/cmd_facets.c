/*
 * cmd_facets.c -- `scanplane facets FILE.yaml [--json]`: the statistics of a
 * microfacet distribution (mean width and height and their variances,
 * the seed's eqs. 6.10-6.16), analytic beside Monte Carlo with standard
 * errors.  All the work is in src/facet/facet_stats.c.
 */
#include "cli/cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char HELP[] =
    "usage: scanplane facets FILE.yaml [--json] [--samples N] [--seed S]\n"
    "\n"
    "Reads the microfacet distribution of a facets file (docs/facet.md):\n"
    "  facets:\n"
    "    length: {uniform: [1, 16]}  # | {linear: {range: [1, 16], ratio: 4}}\n"
    "                                # | {discrete: {values: [..], weights: [..]}}\n"
    "    angle: {uniform_deg: [-90, 90]}  # | {gaussian_deg: 22.5, renormalise: false}\n"
    "                                # | {discrete_deg: {values: [..], weights: [..]}}\n"
    "                                # | {length_dependent: true} | {beckmann5: true}\n"
    "    samples: 100000\n"
    "    seed: 1\n"
    "and prints the mean width eta_w, mean height eta_h and their variances\n"
    "sigma_w^2, sigma_h^2 (in the file's length unit and its square), analytic\n"
    "(closed form, exact sum, or numerical integration where there is no closed\n"
    "form) beside Monte-Carlo estimates from `samples` facets with their standard\n"
    "errors.\n"
    "\n"
    "  --json        one JSON object: {\"mean_width\": {\"analytic\": x, \"sampled\": y,\n"
    "                \"stderr\": s}, \"mean_height\": ..., \"var_width\": ...,\n"
    "                \"var_height\": ...}\n"
    "  --samples N   override the file's samples (2 .. 1e9)\n"
    "  --seed S      override the file's seed\n"
    "  -q, --quiet   no progress line\n";

typedef struct {
    sp_cli_common common;
    const char *file;
    int json;
    long long samples; /* 0: the file's */
    long long seed;    /* -1: the file's */
} facets_args;

static int parse_count(const char *opt, const char *v, long long lo, long long hi,
                       long long *out)
{
    char *end;
    long long x = strtoll(v, &end, 10);
    if (end == v || *end || x < lo || x > hi)
        return sp_cli_usage("facets", "%s expects an integer in [%lld, %lld], got '%s'", opt, lo,
                            hi, v);
    *out = x;
    return 0;
}

/* Returns -1 to go on, else the exit status. */
static int parse_args(facets_args *a, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (sp_cli_is_help(s)) {
            printf("%s", HELP);
            return 0;
        }
        int r = sp_cli_common_arg(&a->common, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r > 0)
            continue;
        if (!strcmp(s, "--json")) {
            a->json = 1;
        } else if (!strcmp(s, "--samples") || !strcmp(s, "--seed")) {
            if (i + 1 >= argc)
                return sp_cli_usage("facets", "option %s needs a value", s);
            if (!strcmp(s, "--samples") ? parse_count(s, argv[++i], 2, 1000000000LL, &a->samples)
                                        : parse_count(s, argv[++i], 0, 9223372036854775807LL,
                                                      &a->seed))
                return 2;
        } else if (s[0] == '-' && s[1]) {
            return sp_cli_unknown_option("facets", s, HELP, NULL);
        } else if (a->file) {
            return sp_cli_usage("facets", "one facets file, not '%s' too", s);
        } else {
            a->file = s;
        }
    }
    if (!a->file)
        return sp_cli_usage("facets", "a facets file is needed (scanplane facets FILE.yaml)");
    return -1;
}

static void json_stat(const char *key, const sp_facet_stat *s, int last)
{
    printf("  \"%s\": {\"analytic\": %.17g, \"sampled\": %.17g, \"stderr\": %.17g}%s\n", key,
           s->analytic, s->sampled, s->std_error, last ? "" : ",");
}

static void text_stat(const char *name, const sp_facet_stat *s)
{
    /* a statistic the distribution fixes (beckmann5's width) has a zero
     * standard error up to rounding: no z then */
    double scale = fabs(s->analytic) > 1 ? fabs(s->analytic) : 1;
    if (s->std_error > 1e-12 * scale)
        printf("  %-22s %15.8g %15.8g %12.3g %8.2f\n", name, s->analytic, s->sampled,
               s->std_error, (s->sampled - s->analytic) / s->std_error);
    else
        printf("  %-22s %15.8g %15.8g %12.3g %8s\n", name, s->analytic, s->sampled,
               s->std_error, "-");
}

int sp_cmd_facets(int argc, char **argv)
{
    facets_args a;
    memset(&a, 0, sizeof a);
    a.seed = -1;
    sp_cli_common_init(&a.common);
    int rc = parse_args(&a, argc, argv);
    if (rc >= 0)
        return rc;
    sp_context *ctx = &a.common.ctx;
    sp_facet_dist f;
    if (sp_facet_dist_load(ctx, a.file, &f))
        return sp_cli_error(ctx);
    if (a.samples)
        f.samples = a.samples;
    if (a.seed >= 0)
        f.seed = (unsigned long long)a.seed;
    sp_facet_stats st;
    if (sp_facet_stats_compute(ctx, &f, &st))
        return sp_cli_error(ctx);
    if (a.json) {
        printf("{\n");
        json_stat("mean_width", &st.mean_width, 0);
        json_stat("mean_height", &st.mean_height, 0);
        json_stat("var_width", &st.var_width, 0);
        json_stat("var_height", &st.var_height, 1);
        printf("}\n");
        return 0;
    }
    char desc[512];
    sp_facet_dist_describe(&f, desc, sizeof desc);
    printf("facets: %s\n  %s\n  %lld facets sampled (seed %llu); analytic values by %s\n"
           "  (lengths in the file's unit, variances in its square)\n\n", a.file, desc,
           st.samples, f.seed, st.method);
    printf("  %-22s %15s %15s %12s %8s\n", "", "analytic", "sampled", "std. error", "z");
    text_stat("mean width  eta_w", &st.mean_width);
    text_stat("mean height eta_h", &st.mean_height);
    text_stat("var width   sigma_w^2", &st.var_width);
    text_stat("var height  sigma_h^2", &st.var_height);
    printf("\n  z = (sampled - analytic) / std. error\n");
    return 0;
}
