/*
 * dense_cli.c -- how the occlusion verbs' phase options meet a scene's
 * dense surfaces (docs/dense.md): one seed and one phase switch for every
 * point of the scene.
 */
#include "cli/cli.h"
#include "occlude/occlude_cli.h"

#include <string.h>

void sp_occ_cli_scene_phases(sp_occlude_opts *o, int argc, char **argv, sp_scene *sc)
{
    int seed_given = 0, zero = 0;
    for (int i = 1; i < argc; i++) {
        seed_given |= !strcmp(argv[i], "--seed");
        zero |= !strcmp(argv[i], "--zero-phase");
    }
    if (seed_given)
        sc->random_seed = o->seed;
    else
        o->seed = sc->random_seed;
    for (int i = 0; zero && i < sc->nobjects; i++)
        sc->objects[i].surface.random_phase = 0;
}
