/*
 * main.c -- `scanplane VERB ...`: dispatch to the verbs.
 */
#include "cli/cli.h"
#include "core/suggest.h"

#include <stdio.h>
#include <string.h>

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} verb;

static const verb VERBS[] = {
    {"render", sp_cmd_render, "scene -> points -> fringes -> images (the whole pipeline)"},
    {"fringe", sp_cmd_fringe, "point file -> hologram fringe (.npy, .png, .raw)"},
    {"occlude", sp_cmd_occlude, "scene -> point file with visible regions (OccFilt)"},
    {"preview", sp_cmd_preview, "scene -> 2-D preview image from the view-zone centre"},
    {"info", sp_cmd_info, "scene -> per object: size, scanplanes, inside the imaged volume?"},
    {"view", sp_cmd_view, "fringe -> what an eye in the view zone sees"},
    {"demo", sp_cmd_demo, "a built-in point scene computed end to end"},
    {"facets", sp_cmd_facets, "microfacet distribution -> its statistics (analytic, Monte Carlo)"},
    {"bench", sp_cmd_bench, "speed figures of the fringe and occlusion stages"},
};
#define NVERBS (sizeof VERBS / sizeof VERBS[0])

static void usage(FILE *f)
{
    fprintf(f, "usage: scanplane VERB [options]\n"
               "       scanplane help VERB     (or scanplane VERB --help)\n"
               "       scanplane --version\n\n"
               "Computes holograms for horizontal-parallax-only displays.\n\nverbs:\n");
    for (size_t i = 0; i < NVERBS; i++)
        fprintf(f, "  %-8s %s\n", VERBS[i].name, VERBS[i].summary);
    fprintf(f, "\n  -V, --version  print the version\n"
               "  -h, --help     this list\n\n"
               "The manual page scanplane(1) describes every verb and option.\n");
}

static const verb *find_verb(const char *name)
{
    for (size_t i = 0; i < NVERBS; i++)
        if (!strcmp(name, VERBS[i].name))
            return &VERBS[i];
    return NULL;
}

/* An unknown verb: the closest one, then the list. */
static int unknown_verb(const char *name)
{
    const char *names[NVERBS + 1];
    for (size_t i = 0; i < NVERBS; i++)
        names[i] = VERBS[i].name;
    names[NVERBS] = NULL;
    char hint[96];
    fprintf(stderr, "scanplane: unknown verb '%s'%s\n\n", name,
            sp_did_you_mean(name, names, NULL, hint, sizeof hint));
    usage(stderr);
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (sp_cli_is_help(argv[1])) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "help")) { /* scanplane help [VERB] */
        if (argc < 3) {
            usage(stdout);
            return 0;
        }
        const verb *v = find_verb(argv[2]);
        if (!v)
            return unknown_verb(argv[2]);
        char *help_argv[] = {argv[2], "--help", NULL};
        return v->run(2, help_argv);
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")) {
        /* the program is linked to the library it was built with */
        printf("scanplane %s\n", sp_version());
        return 0;
    }
    const verb *v = find_verb(argv[1]);
    return v ? v->run(argc - 1, argv + 1) : unknown_verb(argv[1]);
}
