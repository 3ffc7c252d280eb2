/*
 * scene_file_internal.h -- parts of the scene-file parser kept outside
 * scene_file.c: the object keys about the model's conventions (`up:`,
 * `fit:`; scene_object_model.c) and point-cloud models (pointcloud.c).
 * Each takes the object's mapping node and fills the sp_object.
 */
#ifndef SP_SCENE_FILE_INTERNAL_H
#define SP_SCENE_FILE_INTERNAL_H

#include "core/yaml.h"
#include "scene/scene_internal.h"

/* The object keys this file adds to those scene_file.c checks. */
#define SP_OBJECT_MODEL_KEYS "up", "fit"

/*
 * After `model:` is loaded into o->model: record o->source from the model
 * node, then apply the object's `up:` (default y) and `fit:` (none) to the
 * model, in that order (docs/scene.md).  Errors are located in `path`.
 */
sp_status sp_scene_object_conventions(sp_context *ctx, const char *path,
                                      struct fy_node *object, sp_object *o);

/*
 * The object's `facets:` (scene_object_facets.c): into o->facets (defaults
 * when absent); an error when given to an object whose representation is
 * not microfacet.  Called after `representation:` is read.
 */
sp_status sp_scene_object_facets(sp_context *ctx, const char *path,
                                 struct fy_node *object, sp_object *o);

/*
 * `model: FILE` of an object with `representation: points`: the file's
 * points into o->model (vertices only) and their amplitude factors into
 * o->point_amp (pointcloud.c).  FILE is relative to the scene file.
 */
sp_status sp_scene_points_file(sp_context *ctx, const char *path, struct fy_node *model,
                               sp_object *o);

#endif
