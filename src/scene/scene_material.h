/*
 * scene_material.h -- the shading-model keys of a material (`model:`,
 * `profile:`; scene_material.c, docs/anisotropic.md) into an sp_shading,
 * kept outside scene_file.c.
 */
#ifndef SP_SCENE_MATERIAL_H
#define SP_SCENE_MATERIAL_H

#include "core/yaml.h"

/*
 * The `model:` and `profile:` keys of the material mapping `map` into *sh
 * (left as it is for keys not given; the other keys are scene_file.c's).  model: one of the registered
 * shading models (sp_shade_model_names), a near miss suggested; profile: a
 * list of at least 2 and at most SP_PROFILE_MAX pairs [deg, value], angles
 * strictly increasing in [0, 180], values finite and >= 0.  `model: table`
 * needs a profile; a profile with another model is ignored with a warning.
 * Errors are located in `path`.
 */
sp_status sp_material_parse_model(sp_context *ctx, const char *path, struct fy_node *map,
                                  sp_shading *sh);

#endif
