/*
 * main.c -- `scanplane VERB ...`: dispatch to the verbs.
 */
#include "cli/cli.h"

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
    {"bench", sp_cmd_bench, "speed figures of the fringe and occlusion stages"},
};
#define NVERBS (sizeof VERBS / sizeof VERBS[0])

static void usage(FILE *f)
{
    fprintf(f, "usage: scanplane VERB [options]   (scanplane VERB --help for each)\n\n"
               "Computes holograms for horizontal-parallax-only displays.\n\nverbs:\n");
    for (size_t i = 0; i < NVERBS; i++)
        fprintf(f, "  %-8s %s\n", VERBS[i].name, VERBS[i].summary);
    fprintf(f, "\n  --version  print the version\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (sp_cli_is_help(argv[1]) || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("scanplane 0.1.0\n");
        return 0;
    }
    for (size_t i = 0; i < NVERBS; i++)
        if (!strcmp(argv[1], VERBS[i].name))
            return VERBS[i].run(argc - 1, argv + 1);
    fprintf(stderr, "scanplane: unknown verb '%s'\n\n", argv[1]);
    usage(stderr);
    return 2;
}
