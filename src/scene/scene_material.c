/*
 * scene_material.c -- a material's shading model (`model:`) and the
 * angular profile of the `table` model (`profile:`), docs/anisotropic.md:
 *
 *   material: {model: table, specular: 0.6,
 *              profile: [[0, 1], [5, 0.6], [10, 0.2], [20, 0]]}
 *
 * The names come from the shading stage's registry (sp_shade_model_names),
 * so a model added there is accepted here without a change.
 */
#include "scene/scene_material.h"

#include "core/suggest.h"

#include <string.h>

static sp_status parse_model_name(sp_context *ctx, const char *path, struct fy_node *n,
                                  sp_shading *m)
{
    char buf[64];
    sp_status s = sp_yaml_text(ctx, path, n, "model", buf, sizeof buf);
    if (s)
        return s;
    size_t len = strlen(buf);
    if (!sp_shade_model_find(buf) || len >= sizeof m->model)
        return sp_yaml_unknown_value(ctx, path, n, "shading model", buf,
                                     sp_shade_model_names());
    memcpy(m->model, buf, len + 1);
    return SP_OK;
}

/* One entry [deg, value] of the profile; i is 0-based. */
static sp_status parse_entry(sp_context *ctx, const char *path, struct fy_node *e, int i,
                             sp_shading *m)
{
    double *p = m->profile[i];
    sp_status s = sp_yaml_doubles(ctx, path, e, "profile entry [deg, relative amplitude]", 2, p);
    if (s)
        return s;
    if (!(p[0] >= 0 && p[0] <= 180))
        return sp_yaml_fail(ctx, SP_ERR_RANGE, path, e,
                            "profile entry %d: the angle must lie in [0, 180] degrees, not %g",
                            i + 1, p[0]);
    if (i > 0 && !(p[0] > m->profile[i - 1][0]))
        return sp_yaml_fail(ctx, SP_ERR_RANGE, path, e,
                            "profile entry %d: angles must increase strictly (%g after %g)",
                            i + 1, p[0], m->profile[i - 1][0]);
    if (!(p[1] >= 0))
        return sp_yaml_fail(ctx, SP_ERR_RANGE, path, e,
                            "profile entry %d: the relative amplitude must be >= 0, not %g",
                            i + 1, p[1]);
    return SP_OK;
}

static sp_status parse_profile(sp_context *ctx, const char *path, struct fy_node *n,
                               sp_shading *m)
{
    if (!fy_node_is_sequence(n))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'profile' must be a list of [deg, relative amplitude] pairs");
    int k = fy_node_sequence_item_count(n);
    if (k < 2 || k > SP_PROFILE_MAX)
        return sp_yaml_fail(ctx, SP_ERR_RANGE, path, n,
                            "'profile' needs 2 to %d entries [deg, relative amplitude], not %d",
                            SP_PROFILE_MAX, k);
    void *it = NULL;
    for (int i = 0; i < k; i++) {
        sp_status s = parse_entry(ctx, path, fy_node_sequence_iterate(n, &it), i, m);
        if (s)
            return s;
    }
    m->nprofile = k;
    return SP_OK;
}

sp_status sp_material_parse_model(sp_context *ctx, const char *path, struct fy_node *map,
                                  sp_shading *m)
{
    struct fy_node *mn = sp_yaml_lookup(map, "model"), *pn = sp_yaml_lookup(map, "profile");
    sp_status s = SP_OK;
    if (mn && (s = parse_model_name(ctx, path, mn, m)))
        return s;
    if (pn && (s = parse_profile(ctx, path, pn, m)))
        return s;
    int table = !strcmp(m->model, "table");
    if (table && m->nprofile < 2)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, mn ? mn : map,
                            "model 'table' needs 'profile: [[deg, relative amplitude], ...]' "
                            "(at least 2 entries; docs/anisotropic.md)");
    if (!table && pn) {
        int line, col;
        sp_yaml_where(pn, &line, &col);
        sp_warn(ctx, "%s:%d:%d: 'profile' is used only by 'model: table'; ignored for model '%s'",
                path, line, col, m->model[0] ? m->model : "phong");
    }
    return SP_OK;
}
