/*
 * scene_object_facets.c -- an object's `facets:` mapping (representation
 * microfacet): the facet distribution its faces are tiled with, the keys of
 * a facets file (docs/facet.md) with lengths in micrometres.
 */
#include "facet/facet_yaml.h"
#include "scene/scene_file_internal.h"

sp_status sp_scene_object_facets(sp_context *ctx, const char *path,
                                 struct fy_node *object, sp_object *o)
{
    struct fy_node *n = sp_yaml_lookup(object, "facets");
    sp_facet_dist_default(&o->facets);
    if (!n)
        return SP_OK;
    if (o->representation != SP_REPR_MICROFACET)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'facets' describes a microfacet surface: it needs "
                            "'representation: microfacet'");
    return fc_dist_from_yaml(ctx, path, n, 1, &o->facets);
}
