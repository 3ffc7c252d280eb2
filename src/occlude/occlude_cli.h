/*
 * occlude_cli.h -- helpers shared by the occlusion verbs of the CLI
 * (occlude, render, bench); implemented in src/cli/cmd_occlude.c and linked
 * into the scanplane program only, not into the library.
 */
#ifndef SP_OCCLUDE_CLI_H
#define SP_OCCLUDE_CLI_H

#include "scanplane.h"

#include <stdio.h>

#define OCC_CLI_OPTS_HELP                                                        \
    "  --backface-cull    drop the edges of polygons whose front is seen from no\n" \
    "                     point of the hologram (off by default, as in the seed)\n" \
    "  --seed N           seed of the random point phases (default: the scene's\n"  \
    "                     random_seed, 1 if it has none)\n"                        \
    "  --zero-phase       every point phase 0 instead of random (dense surfaces\n" \
    "                     too: phase: zero)\n"                                     \
    "  --amplitude A      amplitude of every edge point (default 1)\n"             \
    "  --z-min MM, --z-max MM, --x-min MM, --x-max MM\n"                           \
    "                     cull points outside these limits (defaults: none;\n"     \
    "                     z-max <= 0, points at z >= 0 are always culled)\n"       \
    "  --all-pairs        the reference all-pairs occlusion loop (every point\n"   \
    "                     against every mask; same result, slower)\n"            \
    "  --range-only       judge visibility over each point's Nyquist range only,\n"  \
    "                     not the whole hologram (fewer points, same fringe)\n"

/* Consume one occlusion option at argv[*i]: 1 consumed, 0 not one, -1 usage
 * error (printed). */
int sp_occ_cli_opts_arg(sp_occlude_opts *o, int argc, char **argv, int *i);

/* Parse an integer in [lo, hi]; 0 on success. */
int sp_occ_cli_int(const char *s, int lo, int hi, int *out);

/* Load SCENE, or the built-in tumbling cubes when path is NULL. */
sp_status sp_occ_cli_load_scene(sp_context *ctx, const char *path, sp_scene *sc);

/* The phase options against the scene (dense_cli.c): --seed N replaces the
 * scene's random_seed, which otherwise seeds the edge points too;
 * --zero-phase sets every dense object's phase to zero. */
void sp_occ_cli_scene_phases(sp_occlude_opts *o, int argc, char **argv, sp_scene *sc);

/* One line of counts (no newline). */
void sp_occ_cli_print_stats(FILE *f, const sp_occlude_stats *st, int lines);

#endif
