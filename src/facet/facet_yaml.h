/*
 * facet_yaml.h -- the `facets:` mapping parser, shared by the facets file
 * (facet_yaml.c) and scene objects (src/scene/scene_file.c).  Internal.
 */
#ifndef SP_FACET_YAML_H
#define SP_FACET_YAML_H

#include "scanplane.h"
#include <libfyaml.h>

/* Parse a `facets:` mapping node into *f (defaults first, then validated).
 * in_scene: lengths are micrometres (only for messages).  Errors carry
 * path:line:column. */
sp_status fc_dist_from_yaml(sp_context *ctx, const char *path, struct fy_node *map,
                            int in_scene, sp_facet_dist *f);

#endif
