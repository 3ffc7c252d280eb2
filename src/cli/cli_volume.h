/*
 * cli_volume.h -- the imaged-volume check of `occlude` and `render`
 * (cli_volume.c) and the descriptions `info` prints: honest refusals of
 * scenes that would image nothing (docs/scene.md, "The imaged volume").
 */
#ifndef SP_CLI_VOLUME_H
#define SP_CLI_VOLUME_H

#include "scanplane.h"

#include <stdio.h>

#define SP_CLI_ALLOW_EMPTY_HELP                                                  \
    "  --allow-empty      write the hologram even when every object lies outside\n" \
    "                     the imaged volume (otherwise an error, exit 1)\n"

/* The volume of display d with the depth and x ranges of the occlusion
 * options. */
void sp_cli_volume(const sp_display *d, const sp_occlude_opts *o, sp_volume *v);

/*
 * Judge frames f0..f1 of sc before anything is written.  An object partly
 * outside gets a warning naming it and the share of its points lost (the
 * largest over the frames, and that frame).  A frame in which no object
 * has a point inside is an error naming each object and where it is
 * against the window, stack and depth range: printed, returns 1; with
 * allow_empty it is a warning and the call returns 0.  Returns 1 also when
 * the check itself fails (message printed).
 */
int sp_cli_volume_check(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                        const sp_occlude_opts *o, int f0, int f1, int allow_empty);

/* Where the outside points of one object are: "left of the window 60%,
 * above every scanplane 40%" (shares of r->points). */
void sp_cli_volume_shares(const sp_object_report *r, char *buf, size_t n);

/* One object's place against the volume, for the error: the failed
 * conditions with the object's extent and the limit it fails. */
void sp_cli_volume_describe(const sp_object_report *r, const sp_volume *v, char *buf,
                            size_t n);

#endif
