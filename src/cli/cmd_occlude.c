/*
 * cmd_occlude.c -- `scanplane occlude`: scene -> point file with visible
 * regions (OccFilt, docs/occlude.md).  Argument parsing and reporting only;
 * the work is sp_occlude_scene.
 */
#include "cli/cli.h"
#include "cli/cli_volume.h"
#include "occlude/occlude_cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char HELP[] =
    "usage: scanplane occlude [SCENE] -o POINTS.hiro [options]\n"
    "\n"
    "Occlusion processing (the seed's OccFilt): wireframe objects become point\n"
    "sources on their polygon edges, dense ones shaded points packed along\n"
    "their faces (docs/dense.md), microfacet ones random facets tiling their\n"
    "faces, lit by the lights (docs/facet.md), one line per scanplane, each\n"
    "with the hologram regions through which it is visible.  With no SCENE\n"
    "the built-in tumbling cubes are used.\n"
    "\n"
    "  -o, --output FILE  point file to write (required)\n"
    SP_CLI_FRAMES_HELP("0")
    "                     with all or A-B, frame N goes to FILE_NNNN.hiro\n"
    "                     (FILE: the -o name without its extension)\n"
    OCC_CLI_OPTS_HELP
    "  --strict           write the seed's point-file format only\n"
    SP_CLI_ALLOW_EMPTY_HELP
    "%s";

int sp_cmd_occlude(int argc, char **argv)
{
    sp_cli_common c;
    sp_cli_common_init(&c);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    const char *scene = NULL, *out = NULL, *frames = "0";
    int strict = 0, allow_empty = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int r = sp_cli_common_arg(&c, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r)
            continue;
        r = sp_occ_cli_opts_arg(&o, argc, argv, &i);
        if (!r)
            r = sp_cli_frames_arg(&frames, argc, argv, &i);
        if (r < 0)
            return 2;
        if (r)
            continue;
        if (sp_cli_is_help(a)) {
            printf(HELP, SP_CLI_COMMON_HELP_NO_BACKEND);
            return 0;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (++i >= argc)
                return sp_cli_usage(argv[0], "%s needs a file name", a);
            out = argv[i];
        } else if (!strcmp(a, "--strict")) {
            strict = 1;
        } else if (!strcmp(a, "--allow-empty")) {
            allow_empty = 1;
        } else if (a[0] == '-' && a[1]) {
            return sp_cli_unknown_option(argv[0], a, HELP, SP_CLI_COMMON_HELP);
        } else if (!scene) {
            scene = a;
        } else {
            return sp_cli_usage(argv[0], "more than one scene ('%s', '%s')", scene, a);
        }
    }
    if (!out)
        return sp_cli_usage(argv[0], "an output file is needed (-o POINTS.hiro)");
    sp_context *ctx = &c.ctx;
    sp_scene sc;
    if (sp_output_check(ctx, out)) /* before any work */
        return sp_cli_error(ctx);
    if (sp_occ_cli_load_scene(ctx, scene, &sc))
        return sp_cli_error(ctx);
    sp_occ_cli_scene_phases(&o, argc, argv, &sc);
    c.display = sc.display;
    if (sp_cli_common_finish(&c)) {
        sp_scene_free(&sc);
        return 1;
    }
    int f0, f1, numbered, rc = 0;
    if (sp_cli_frames_resolve(argv[0], frames, scene, sc.frames, &f0, &f1, &numbered)) {
        sp_scene_free(&sc);
        return 2;
    }
    /* before anything is written: refuse frames that image nothing */
    if (sp_cli_volume_check(ctx, &sc, &c.display, &o, f0, f1, allow_empty)) {
        sp_scene_free(&sc);
        return 1;
    }
    for (int f = f0; f <= f1 && !rc; f++) {
        char path[4096];
        if (numbered)
            sp_cli_frame_path(path, sizeof path, out, f);
        else
            snprintf(path, sizeof path, "%s", out);
        sp_pointset ps;
        sp_occlude_stats st;
        memset(&st, 0, sizeof st);
        if (sp_occlude_scene(ctx, &sc, &c.display, f, &o, &ps, &st) ||
            sp_hiro_write(ctx, path, &ps, strict)) {
            rc = sp_cli_error(ctx);
        } else if (!ctx->quiet) {
            fprintf(stderr, "frame %d: ", f);
            sp_occ_cli_print_stats(stderr, &st, c.display.scanplanes);
            fprintf(stderr, " -> %s\n", path);
        }
        sp_pointset_free(&ps);
    }
    sp_scene_free(&sc);
    return rc;
}

/* ------------------------------------------------------------------ */
/* Helpers shared with cmd_render.c and cmd_bench_occlude.c            */
/* ------------------------------------------------------------------ */

int sp_occ_cli_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

static int parse_mm(const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || v != v)
        return -1;
    *out = v;
    return 0;
}

int sp_occ_cli_opts_arg(sp_occlude_opts *o, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--backface-cull")) {
        o->backface_cull = 1;
        return 1;
    }
    if (!strcmp(a, "--zero-phase")) {
        o->random_phase = 0;
        return 1;
    }
    if (!strcmp(a, "--range-only")) {
        o->range_only = 1;
        return 1;
    }
    if (!strcmp(a, "--all-pairs")) {
        o->accelerate = 0;
        return 1;
    }
    double *dst = !strcmp(a, "--z-min")       ? &o->z_min_mm
                  : !strcmp(a, "--z-max")     ? &o->z_max_mm
                  : !strcmp(a, "--x-min")     ? &o->x_min_mm
                  : !strcmp(a, "--x-max")     ? &o->x_max_mm
                  : !strcmp(a, "--amplitude") ? &o->amplitude
                                              : NULL;
    if (!dst && strcmp(a, "--seed"))
        return 0;
    if (*i + 1 >= argc) {
        sp_cli_usage(argv[0], "%s needs a value", a);
        return -1;
    }
    const char *v = argv[++*i];
    if (!dst) {
        char *end;
        unsigned long long s = strtoull(v, &end, 10);
        if (end == v || *end) {
            sp_cli_usage(argv[0], "--seed expects a non-negative integer, got '%s'", v);
            return -1;
        }
        o->seed = s;
        return 1;
    }
    if (parse_mm(v, dst)) {
        sp_cli_usage(argv[0], "%s expects a number, got '%s'", a, v);
        return -1;
    }
    if (dst == &o->amplitude && !isfinite(*dst)) {
        sp_cli_usage(argv[0], "--amplitude must be a finite number, got '%s'", v);
        return -1;
    }
    if (dst == &o->z_max_mm && *dst > 0) {
        sp_cli_usage(argv[0], "--z-max must be <= 0 (points in front of the hologram are not supported)");
        return -1;
    }
    return 1;
}

sp_status sp_occ_cli_load_scene(sp_context *ctx, const char *path, sp_scene *sc)
{
    return path ? sp_scene_load(ctx, path, sc) : sp_scene_default(ctx, sc);
}


void sp_occ_cli_print_stats(FILE *f, const sp_occlude_stats *st, int lines)
{
    if (st->points_cloud)
        fprintf(f, "%zu points from point clouds, ", st->points_cloud);
    fprintf(f, "%zu points from edges, ", st->points_edges);
    if (st->points_dense)
        fprintf(f, "%zu dense, ", st->points_dense);
    if (st->points_aniso) /* docs/anisotropic.md */
        fprintf(f, "%zu anisotropic (%zu with %.1f amplitude knots each), ", st->points_aniso,
                st->aniso_knotted,
                st->aniso_knotted ? (double)st->aniso_knots / st->aniso_knotted : 0.0);
    if (st->points_facets)
        fprintf(f, "%zu facets, ", st->points_facets);
    fprintf(f, "%zu culled, %zu fully occluded, %zu written; "
               "%zu masks (%.1f per scanplane)",
            st->points_culled, st->points_dropped, st->points_out,
            st->masks, lines > 0 ? (double)st->masks / lines : 0.0);
}
