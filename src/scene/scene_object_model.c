/*
 * scene_object_model.c -- the object keys about the model's conventions:
 * `up:` (which axis of the file is up) and `fit:` (a uniform scale to a
 * size and a move of the bounding-box centre), applied to the model in
 * that order, before the object's `transform:`.  docs/scene.md, "Models
 * that fit"; the geometry is in fit.c.
 */
#include "scene/scene_file_internal.h"

#include <math.h>
#include <string.h>

static struct fy_node *lookup(struct fy_node *map, const char *key)
{
    return sp_yaml_lookup(map, key);
}

static void record_source(struct fy_node *model, sp_object *o)
{
    char buf[240], text[256];
    size_t len = 0;
    const char *t;
    o->source[0] = '\0';
    if ((t = sp_yaml_scalar(model, text, sizeof text, &len))) {
        snprintf(o->source, sizeof o->source, "%.*s", (int)(len < 250 ? len : 250), t);
        return;
    }
    struct fy_node *sh = lookup(model, "shape");
    if ((t = sp_yaml_scalar(sh, text, sizeof text, &len))) {
        snprintf(buf, sizeof buf, "%.*s", (int)(len < 200 ? len : 200), t);
        snprintf(o->source, sizeof o->source, "shape %s", buf);
    }
}

static sp_status parse_up(sp_context *ctx, const char *path, struct fy_node *n,
                          sp_object *o)
{
    static const char *const axes[] = {"y", "-y", "z", "-z", "x", "-x", NULL};
    char buf[16];
    sp_status s = sp_yaml_text(ctx, path, n, "up", buf, sizeof buf);
    if (s)
        return s;
    for (int i = 0; axes[i]; i++)
        if (!strcmp(buf, axes[i])) {
            memcpy(o->up, axes[i], strlen(axes[i]) + 1); /* at most "-y" */
            return sp_mesh_up(ctx, &o->model, buf);
        }
    return sp_yaml_unknown_value(ctx, path, n, "up axis", buf, axes);
}

/* fit: {size_mm: S, center: [x, y, z]}, both optional (no scaling;
 * centre at the origin). */
static sp_status parse_fit(sp_context *ctx, const char *path, struct fy_node *n,
                           sp_object *o)
{
    static const char *const keys[] = {"size_mm", "center", NULL};
    if (!n || !fy_node_is_mapping(n))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n,
                            "'fit' must be a mapping ({size_mm: S, center: [x, y, z]})");
    sp_status s = sp_yaml_check_keys(ctx, path, n, "fit", keys);
    if (s)
        return s;
    double size = 0, c[3] = {0, 0, 0};
    struct fy_node *sn = lookup(n, "size_mm"), *cn = lookup(n, "center");
    if (sn && (s = sp_yaml_double(ctx, path, sn, "size_mm", &size)))
        return s;
    if (sn && !(size > 0))
        return sp_yaml_fail(ctx, SP_ERR_RANGE, path, sn, "'size_mm' must be positive, not %g",
                            size);
    if (cn && (s = sp_yaml_doubles(ctx, path, cn, "center", 3, c)))
        return s;
    s = sp_mesh_fit(ctx, &o->model, size, (sp_vec3){c[0], c[1], c[2]}, &o->fit_scale);
    if (s) {
        char msg[SP_ERROR_MAX];
        snprintf(msg, sizeof msg, "%s", ctx->error);
        return sp_yaml_fail(ctx, s, path, n, "%s", msg);
    }
    return SP_OK;
}

sp_status sp_scene_object_conventions(sp_context *ctx, const char *path,
                                      struct fy_node *object, sp_object *o)
{
    sp_status s;
    struct fy_node *v;
    record_source(lookup(object, "model"), o);
    snprintf(o->up, sizeof o->up, "y");
    o->fit_scale = 1.0;
    if ((v = lookup(object, "up")) && (s = parse_up(ctx, path, v, o)))
        return s;
    if ((v = lookup(object, "fit")) && (s = parse_fit(ctx, path, v, o)))
        return s;
    return SP_OK;
}

sp_status sp_scene_points_file(sp_context *ctx, const char *path, struct fy_node *model,
                               sp_object *o)
{
    char buf[1024], full[2048];
    sp_status s = sp_yaml_text(ctx, path, model, "model", buf, sizeof buf);
    if (s)
        return s;
    const char *slash = strrchr(path, '/');
    int dir = buf[0] == '/' || !slash ? 0 : (int)(slash - path + 1);
    snprintf(full, sizeof full, "%.*s%s", dir, path, buf);
    s = sp_pointcloud_load(ctx, full, &o->model, &o->point_amp);
    if (s) {
        char msg[SP_ERROR_MAX];
        snprintf(msg, sizeof msg, "%s", ctx->error);
        return sp_yaml_fail(ctx, s, path, model, "%s", msg);
    }
    return SP_OK;
}
