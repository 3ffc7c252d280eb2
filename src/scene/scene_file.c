/*
 * scene_file.c -- the scene file (YAML, or JSON which YAML includes):
 * display, objects (model, transform, material, representation, animate),
 * lights, view and animation.  Every error names file:line:column of the
 * node at fault; unknown keys are errors.  Key reference: docs/scene.md.
 */
#include "core/suggest.h"
#include "core/yaml.h"
#include "scene/scene_file_internal.h"
#include "scene/scene_internal.h"
#include "scene/scene_material.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* What every parse function needs: the context and the file's name. */
typedef struct {
    sp_context *ctx;
    const char *path;
} pctx;

#define KEYBUF 128

/* Re-issue the message already in ctx->error located at node n. */
static sp_status relocate(const pctx *pc, struct fy_node *n, sp_status s)
{
    char msg[SP_ERROR_MAX];
    snprintf(msg, sizeof msg, "%s", pc->ctx->error);
    return sp_yaml_fail(pc->ctx, s, pc->path, n, "%s", msg);
}

static sp_status need_mapping(const pctx *pc, struct fy_node *n, const char *what)
{
    if (!n || !fy_node_is_mapping(n))
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, n,
                            "'%s' must be a mapping (key: value pairs)", what);
    return SP_OK;
}

static sp_status need_sequence(const pctx *pc, struct fy_node *n, const char *what)
{
    if (!n || !fy_node_is_sequence(n))
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, n,
                            "'%s' must be a list", what);
    return SP_OK;
}

/* Every key of map must be one of `allowed` (NULL-terminated); an unknown
 * one is an error that suggests the nearest (core/suggest.h). */
static sp_status check_keys(const pctx *pc, struct fy_node *map, const char *what,
                            const char *const *allowed)
{
    return sp_yaml_check_keys(pc->ctx, pc->path, map, what, allowed);
}

static struct fy_node *lookup(struct fy_node *map, const char *key)
{
    return map ? sp_yaml_lookup(map, key) : NULL;
}

/* Optional number: keeps *out when the key is absent. */
static sp_status opt_double(const pctx *pc, struct fy_node *map, const char *key,
                            double *out)
{
    struct fy_node *n = lookup(map, key);
    return n ? sp_yaml_double(pc->ctx, pc->path, n, key, out) : SP_OK;
}

static sp_status opt_int(const pctx *pc, struct fy_node *map, const char *key,
                         long lo, long hi, int *out)
{
    struct fy_node *n = lookup(map, key);
    long v;
    if (!n)
        return SP_OK;
    sp_status s = sp_yaml_int(pc->ctx, pc->path, n, key, lo, hi, &v);
    if (!s)
        *out = (int)v;
    return s;
}

static sp_status opt_bool(const pctx *pc, struct fy_node *map, const char *key,
                          int *out)
{
    struct fy_node *n = lookup(map, key);
    char buf[16];
    if (!n)
        return SP_OK;
    sp_status s = sp_yaml_plain(pc->ctx, pc->path, n, key, "true or false");
    if (!s)
        s = sp_yaml_text(pc->ctx, pc->path, n, key, buf, sizeof buf);
    if (s)
        return s;
    if (!strcmp(buf, "true") || !strcmp(buf, "yes") || !strcmp(buf, "on"))
        *out = 1;
    else if (!strcmp(buf, "false") || !strcmp(buf, "no") || !strcmp(buf, "off"))
        *out = 0;
    else
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, n,
                            "'%s' must be true or false, not '%s'", key, buf);
    return SP_OK;
}

/* A number or a list of three: scale factors, box sizes. */
static sp_status one_or_three(const pctx *pc, struct fy_node *n, const char *what,
                              double v[3])
{
    if (n && fy_node_is_scalar(n)) {
        sp_status s = sp_yaml_double(pc->ctx, pc->path, n, what, &v[0]);
        v[1] = v[2] = v[0];
        return s;
    }
    return sp_yaml_doubles(pc->ctx, pc->path, n, what, 3, v);
}

static sp_status positive(const pctx *pc, struct fy_node *map, const char *key,
                          double v)
{
    if (v > 0)
        return SP_OK;
    return sp_yaml_fail(pc->ctx, SP_ERR_RANGE, pc->path, lookup(map, key) ? lookup(map, key) : map,
                        "'%s' must be positive, not %g", key, v);
}

/* ---------------------------------------------------------------- */
/* Models                                                            */
/* ---------------------------------------------------------------- */

static sp_status parse_inline_mesh(const pctx *pc, struct fy_node *map, sp_mesh *out)
{
    struct fy_node *vn = lookup(map, "vertices"), *fn = lookup(map, "faces");
    sp_status s;
    if (!vn || !fn)
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, map,
                            "shape 'mesh' needs 'vertices' and 'faces'");
    if ((s = need_sequence(pc, vn, "vertices")) || (s = need_sequence(pc, fn, "faces")))
        return s;
    int nv = fy_node_sequence_item_count(vn), nf = fy_node_sequence_item_count(fn);
    if (nf == 0 || nv == 0) /* located at the mapping: an empty list has no mark */
        return sp_yaml_fail(pc->ctx, SP_ERR_INVALID, pc->path, map,
                            "shape 'mesh' has no %s", nv == 0 ? "vertices" : "faces");
    double *xyz = malloc((size_t)(nv ? nv : 1) * 3 * sizeof(double));
    int *counts = malloc((size_t)(nf ? nf : 1) * sizeof(int));
    int *index = NULL, nidx = 0, cap = 0;
    if (!xyz || !counts) {
        s = sp_fail(pc->ctx, SP_ERR_NOMEM, "out of memory");
        goto done;
    }
    void *it = NULL;
    for (int v = 0; v < nv && !s; v++)
        s = sp_yaml_doubles(pc->ctx, pc->path, fy_node_sequence_iterate(vn, &it),
                            "vertex [x, y, z]", 3, xyz + 3 * v);
    it = NULL;
    for (int f = 0; f < nf && !s; f++) {
        struct fy_node *face = fy_node_sequence_iterate(fn, &it);
        if ((s = need_sequence(pc, face, "face (a list of vertex indices)")))
            break;
        int n = fy_node_sequence_item_count(face);
        if (n < 3) {
            s = sp_yaml_fail(pc->ctx, SP_ERR_INVALID, pc->path, face,
                             "degenerate face: %d vertices (a polygon needs at least 3)", n);
            break;
        }
        if (nidx + n > cap) {
            cap = 2 * (nidx + n);
            int *ni = realloc(index, (size_t)cap * sizeof(int));
            if (!ni) {
                s = sp_fail(pc->ctx, SP_ERR_NOMEM, "out of memory");
                break;
            }
            index = ni;
        }
        void *it2 = NULL;
        for (int k = 0; k < n && !s; k++) {
            struct fy_node *in = fy_node_sequence_iterate(face, &it2);
            long ix;
            s = sp_yaml_int(pc->ctx, pc->path, in, "vertex index", 0, nv - 1L, &ix);
            index[nidx + k] = (int)ix;
        }
        counts[f] = n;
        nidx += n;
    }
    if (!s) {
        int bad;
        s = sp_mesh_from_arrays_at(pc->ctx, xyz, nv, counts, nf, index, out, &bad);
        if (s)
            s = relocate(pc, bad >= 0 ? fy_node_sequence_get_by_index(fn, bad) : vn, s);
    }
done:
    free(xyz);
    free(counts);
    free(index);
    return s;
}

static sp_status parse_profile(const pctx *pc, struct fy_node *n, double **r,
                               double **y, int *count)
{
    sp_status s = need_sequence(pc, n, "profile (a list of [r, y] points)");
    if (s)
        return s;
    int np = fy_node_sequence_item_count(n);
    *count = np;
    *r = malloc((size_t)(np ? np : 1) * 2 * sizeof(double));
    if (!*r)
        return sp_fail(pc->ctx, SP_ERR_NOMEM, "out of memory");
    *y = *r + np;
    void *it = NULL;
    for (int i = 0; i < np && !s; i++) {
        double ry[2];
        s = sp_yaml_doubles(pc->ctx, pc->path, fy_node_sequence_iterate(n, &it),
                            "profile point [r, y]", 2, ry);
        (*r)[i] = ry[0];
        (*y)[i] = ry[1];
    }
    return s;
}

typedef struct {
    double size[3], radius, height, major, minor;
    int segments, rings, sides, caps;
} shape_params;

static sp_status read_shape_params(const pctx *pc, struct fy_node *map,
                                   const char *shape, shape_params *sp)
{
    sp_status s = SP_OK;
    struct fy_node *sz = lookup(map, "size");
    if (sz && (!strcmp(shape, "cube") || !strcmp(shape, "square"))) {
        s = sp_yaml_double(pc->ctx, pc->path, sz, "size", &sp->size[0]);
        sp->size[1] = sp->size[2] = sp->size[0];
    } else if (sz && !strcmp(shape, "plate") && fy_node_is_sequence(sz)) {
        s = sp_yaml_doubles(pc->ctx, pc->path, sz, "size [w, h]", 2, sp->size);
    } else if (sz) {
        s = one_or_three(pc, sz, "size", sp->size);
    }
    if (!s && sz)
        for (int k = 0; k < 3 && !s; k++)
            if (!(sp->size[k] > 0))
                s = sp_yaml_fail(pc->ctx, SP_ERR_RANGE, pc->path, sz,
                                 "'size' must be positive");
    if (!s) s = opt_double(pc, map, "radius", &sp->radius);
    if (!s) s = opt_double(pc, map, "height", &sp->height);
    if (!s) s = opt_double(pc, map, "major", &sp->major);
    if (!s) s = opt_double(pc, map, "minor", &sp->minor);
    if (!s) s = opt_int(pc, map, "segments", 3, 100000, &sp->segments);
    if (!s) s = opt_int(pc, map, "rings", 2, 100000, &sp->rings);
    if (!s) s = opt_int(pc, map, "sides", 3, 100000, &sp->sides);
    if (!s) s = opt_bool(pc, map, "caps", &sp->caps);
    if (!s) s = positive(pc, map, "radius", sp->radius);
    if (!s) s = positive(pc, map, "height", sp->height);
    if (!s) s = positive(pc, map, "major", sp->major);
    if (!s) s = positive(pc, map, "minor", sp->minor);
    return s;
}

/* The built-in shapes, as `shape:` names them (docs/scene.md). */
static const char *const SHAPES[] = {"cube", "box",    "square", "plate", "sphere",
                                     "cylinder", "torus", "revolve", "mesh", NULL};

static int is_shape_name(const char *shape)
{
    for (int i = 0; SHAPES[i]; i++)
        if (!strcmp(shape, SHAPES[i]))
            return 1;
    return 0;
}

static sp_status build_shape(const pctx *pc, struct fy_node *map, struct fy_node *shape_node,
                             const char *shape, sp_mesh *out)
{
    static const char *const k_cube[] = {"shape", "size", NULL};
    static const char *const k_sphere[] = {"shape", "radius", "segments", "rings", NULL};
    static const char *const k_cyl[] = {"shape", "radius", "height", "segments", "caps", NULL};
    static const char *const k_torus[] = {"shape", "major", "minor", "segments", "sides", NULL};
    static const char *const k_rev[] = {"shape", "profile", "segments", NULL};
    static const char *const k_mesh[] = {"shape", "vertices", "faces", NULL};
    shape_params sp = {{10, 10, 10}, 5, 10, 8, 3, 32, 16, 16, 1};
    sp_context *ctx = pc->ctx;
    sp_status s;
    const char *const *keys = !strcmp(shape, "sphere")     ? k_sphere
                              : !strcmp(shape, "cylinder") ? k_cyl
                              : !strcmp(shape, "torus")    ? k_torus
                              : !strcmp(shape, "revolve")  ? k_rev
                              : !strcmp(shape, "mesh")     ? k_mesh
                              : !strcmp(shape, "cube") || !strcmp(shape, "box") ||
                                      !strcmp(shape, "square") || !strcmp(shape, "plate")
                                  ? k_cube
                                  : NULL;
    if (!keys)
        return sp_yaml_unknown_value(ctx, pc->path, shape_node, "shape", shape, SHAPES);
    if (map && (s = check_keys(pc, map, "the model", keys)))
        return s;
    if (!strcmp(shape, "mesh"))
        return parse_inline_mesh(pc, map, out);
    if (!strcmp(shape, "square") || !strcmp(shape, "plate"))
        sp.size[0] = sp.size[1] = 6.0; /* the seed's density-test squares */
    if ((s = read_shape_params(pc, map, shape, &sp)))
        return s;
    if (!strcmp(shape, "cube") || !strcmp(shape, "box"))
        s = sp_mesh_box(ctx, sp.size[0], sp.size[1], sp.size[2], out);
    else if (!strcmp(shape, "square") || !strcmp(shape, "plate"))
        s = sp_mesh_plate(ctx, sp.size[0], sp.size[1], out);
    else if (!strcmp(shape, "sphere"))
        s = sp_mesh_sphere(ctx, sp.radius, sp.segments, sp.rings, out);
    else if (!strcmp(shape, "cylinder"))
        s = sp_mesh_cylinder(ctx, sp.radius, sp.height, sp.segments, sp.caps, out);
    else if (!strcmp(shape, "torus"))
        s = sp_mesh_torus(ctx, sp.major, sp.minor, sp.segments, sp.sides, out);
    else {
        struct fy_node *pn = lookup(map, "profile");
        double *r = NULL, *y = NULL;
        int np = 0;
        if (!pn)
            return sp_yaml_fail(ctx, SP_ERR_PARSE, pc->path, map,
                                "shape 'revolve' needs a 'profile: [[r, y], ...]'");
        s = parse_profile(pc, pn, &r, &y, &np);
        if (!s && (s = sp_mesh_revolve(ctx, r, y, np, sp.segments, out)))
            s = relocate(pc, pn, s);
        free(r);
        return s;
    }
    return s ? relocate(pc, map, s) : SP_OK;
}

/* The directory part of path with a trailing '/', or "" . */
static void dir_of(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path + 1) : 0;
    if (n >= size)
        n = 0;
    memcpy(dir, path, n);
    dir[n] = '\0';
}

/* `model: NAME` that names no file: the error, with the spelling of a
 * built-in shape when NAME is (close to) one. */
static sp_status missing_model_file(const pctx *pc, struct fy_node *n, const char *name,
                                    sp_status s)
{
    const char *shape = is_shape_name(name) ? name : sp_suggest(name, SHAPES, NULL);
    if (!shape)
        return relocate(pc, n, s);
    char msg[SP_ERROR_MAX];
    snprintf(msg, sizeof msg, "%s", pc->ctx->error);
    return sp_yaml_fail(pc->ctx, s, pc->path, n,
                        "%s (did you mean the built-in shape: 'model: {shape: %s}'?)", msg,
                        shape);
}

static sp_status parse_model_file(const pctx *pc, struct fy_node *n, sp_mesh *out)
{
    char buf[1024], full[2048], dir[1024];
    sp_status s = sp_yaml_text(pc->ctx, pc->path, n, "model", buf, sizeof buf);
    if (s)
        return s;
    dir_of(pc->path, dir, sizeof dir);
    snprintf(full, sizeof full, "%s%s", buf[0] == '/' ? "" : dir, buf);
    s = sp_mesh_load_file(pc->ctx, full, out);
    if (s == SP_ERR_IO && !strchr(buf, '/') && !strchr(buf, '.'))
        return missing_model_file(pc, n, buf, s);
    return s ? relocate(pc, n, s) : SP_OK;
}

/* A model mapping without `shape:`: say which spelling was meant. */
static sp_status model_without_shape(const pctx *pc, struct fy_node *n)
{
    static const char *const just_shape[] = {"shape", NULL};
    if (fy_node_mapping_item_count(n) >= 1) {
        char key[128];
        struct fy_node_pair *p = fy_node_mapping_get_by_index(n, 0);
        struct fy_node *k = fy_node_pair_key(p);
        sp_yaml_key(p, key, sizeof key);
        if (is_shape_name(key)) /* `{torus: {major: 8}}` */
            return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, k,
                                "unknown key '%s' in a model (did you mean "
                                "'{shape: %s, ...}', the parameters beside 'shape'?)",
                                key, key);
        if (!strcmp(key, "file") || !strcmp(key, "path")) /* `{file: bunny.obj}` */
            return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, k,
                                "unknown key '%s' in a model (did you mean "
                                "'model: FILE', the path itself?)", key);
        void *it = NULL;
        while ((p = fy_node_mapping_iterate(n, &it))) { /* `type: torus` */
            sp_yaml_key(p, key, sizeof key);
            if (sp_suggest(key, just_shape, NULL))
                return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, fy_node_pair_key(p),
                                    "unknown key '%s' in a model (did you mean 'shape'?)",
                                    key);
        }
    }
    char list[256];
    return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, n,
                        "a built-in model needs 'shape:' (%s), or give a file path",
                        sp_join_words(SHAPES, list, sizeof list));
}

/* `model:` is a file path (relative to the scene file) or a mapping
 * {shape: NAME, parameters...}. */
static sp_status parse_model(const pctx *pc, struct fy_node *n, sp_mesh *out)
{
    char buf[64];
    sp_status s;
    if (n && fy_node_is_scalar(n))
        return parse_model_file(pc, n, out);
    if ((s = need_mapping(pc, n, "model (a file path or {shape: ...})")))
        return s;
    struct fy_node *sh = lookup(n, "shape");
    if (!sh)
        return model_without_shape(pc, n);
    if ((s = sp_yaml_text(pc->ctx, pc->path, sh, "shape", buf, sizeof buf)))
        return s;
    return build_shape(pc, n, sh, buf, out);
}

/* ---------------------------------------------------------------- */
/* Transforms                                                        */
/* ---------------------------------------------------------------- */

/* The rotation axis: x, y or z. */
static sp_status parse_axis(const pctx *pc, struct fy_node *an, char *axis)
{
    static const char *const axes[] = {"x", "y", "z", NULL};
    char buf[32];
    sp_status s;
    if (an && fy_node_is_sequence(an))
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, an,
                            "'axis' must be x, y or z, not a vector (for [0, -1, 0] "
                            "write 'axis: y' and negate 'deg')");
    if ((s = sp_yaml_text(pc->ctx, pc->path, an, "axis", buf, sizeof buf)))
        return s;
    if (strcmp(buf, "x") && strcmp(buf, "y") && strcmp(buf, "z"))
        return sp_yaml_unknown_value(pc->ctx, pc->path, an, "axis", buf, axes);
    *axis = buf[0];
    return SP_OK;
}

static sp_status parse_rotate(const pctx *pc, struct fy_node *n, sp_xstep *st)
{
    static const char *const keys[] = {"axis", "deg", "about", NULL};
    sp_status s;
    if ((s = need_mapping(pc, n, "rotate ({axis: x|y|z, deg: D, about: [x, y, z]})")) ||
        (s = check_keys(pc, n, "rotate", keys)))
        return s;
    struct fy_node *an = lookup(n, "axis"), *dn = lookup(n, "deg"), *cn = lookup(n, "about");
    if (!an || !dn)
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, n,
                            "rotate needs 'axis' and 'deg'");
    if ((s = parse_axis(pc, an, &st->axis)))
        return s;
    st->kind = SP_XS_ROTATE;
    if ((s = sp_yaml_double(pc->ctx, pc->path, dn, "deg", &st->deg)))
        return s;
    return cn ? sp_yaml_doubles(pc->ctx, pc->path, cn, "about", 3, st->v) : SP_OK;
}

static sp_status parse_step(const pctx *pc, struct fy_node *item, sp_xstep *st)
{
    sp_status s = need_mapping(pc, item, "transform step (- scale/rotate/translate: ...)");
    if (s)
        return s;
    if (fy_node_mapping_item_count(item) != 1)
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, item,
                            "each transform step holds exactly one of scale, rotate, translate");
    struct fy_node_pair *p = fy_node_mapping_get_by_index(item, 0);
    struct fy_node *v = fy_node_pair_value(p);
    char key[KEYBUF];
    sp_yaml_key(p, key, sizeof key);
    memset(st, 0, sizeof *st);
    if (!strcmp(key, "scale")) {
        st->kind = SP_XS_SCALE;
        if ((s = one_or_three(pc, v, "scale", st->v)))
            return s;
        if (st->v[0] == 0 || st->v[1] == 0 || st->v[2] == 0)
            return sp_yaml_fail(pc->ctx, SP_ERR_RANGE, pc->path, v,
                                "'scale' factors must be non-zero");
        return SP_OK;
    }
    if (!strcmp(key, "translate")) {
        st->kind = SP_XS_TRANSLATE;
        return sp_yaml_doubles(pc->ctx, pc->path, v, "translate", 3, st->v);
    }
    if (!strcmp(key, "rotate"))
        return parse_rotate(pc, v, st);
    static const char *const steps[] = {"scale", "rotate", "translate", NULL};
    return sp_yaml_unknown_value(pc->ctx, pc->path, fy_node_pair_key(p), "transform step", key,
                                 steps);
}

static sp_status parse_steps(const pctx *pc, struct fy_node *n, const char *what,
                             sp_xstep **steps, int *count)
{
    sp_status s = need_sequence(pc, n, what);
    if (s)
        return s;
    int k = fy_node_sequence_item_count(n);
    *steps = calloc((size_t)(k ? k : 1), sizeof **steps);
    if (!*steps)
        return sp_fail(pc->ctx, SP_ERR_NOMEM, "out of memory");
    *count = k;
    void *it = NULL;
    for (int i = 0; i < k && !s; i++)
        s = parse_step(pc, fy_node_sequence_iterate(n, &it), &(*steps)[i]);
    return s;
}

/* ---------------------------------------------------------------- */
/* Objects                                                           */
/* ---------------------------------------------------------------- */

static sp_status parse_material(const pctx *pc, struct fy_node *n, sp_material *m)
{
    static const char *const keys[] = {"ambient", "diffuse", "specular", "shininess",
                                       "color",   "model",   "profile",  NULL};
    sp_status s;
    if ((s = need_mapping(pc, n, "material")) || (s = check_keys(pc, n, "material", keys)))
        return s;
    const char *names[4] = {"ambient", "diffuse", "specular", "shininess"};
    double *vals[4] = {&m->ambient, &m->diffuse, &m->specular, &m->shininess};
    for (int i = 0; i < 4 && !s; i++) {
        s = opt_double(pc, n, names[i], vals[i]);
        if (!s && *vals[i] < 0)
            s = sp_yaml_fail(pc->ctx, SP_ERR_RANGE, pc->path, lookup(n, names[i]),
                             "'%s' must be >= 0", names[i]);
    }
    struct fy_node *c = lookup(n, "color");
    if (!s && c && !(s = sp_yaml_doubles(pc->ctx, pc->path, c, "color [r, g, b]", 3, m->color)))
        for (int k = 0; k < 3 && !s; k++)
            if (m->color[k] < 0 || m->color[k] > 1)
                s = sp_yaml_fail(pc->ctx, SP_ERR_RANGE, pc->path, c,
                                 "'color' components must lie in [0, 1]");
    return s;
}

static sp_status parse_representation(const pctx *pc, struct fy_node *n,
                                      sp_representation *r)
{
    /* in the order of sp_representation */
    static const char *const names[] = {"wireframe", "dense", "anisotropic", "microfacet",
                                        "points", NULL};
    char buf[32];
    sp_status s = sp_yaml_text(pc->ctx, pc->path, n, "representation", buf, sizeof buf);
    if (s)
        return s;
    for (int i = 0; names[i]; i++)
        if (!strcmp(buf, names[i])) {
            *r = (sp_representation)i;
            return SP_OK;
        }
    return sp_yaml_unknown_value(pc->ctx, pc->path, n, "representation", buf, names);
}

static sp_status parse_object(const pctx *pc, struct fy_node *n, int index, sp_object *o)
{
    static const char *const keys[] = {"name", "model", "transform", "material",
                                       "representation", "animate", "surface", "facets",
                                       SP_OBJECT_MODEL_KEYS, NULL};
    sp_status s;
    snprintf(o->name, sizeof o->name, "object%d", index);
    sp_material_default(&o->material);
    sp_surface_default(&o->surface);
    o->representation = SP_REPR_WIREFRAME;
    if ((s = need_mapping(pc, n, "object")) || (s = check_keys(pc, n, "an object", keys)))
        return s;
    struct fy_node *v;
    if ((v = lookup(n, "name")) &&
        (s = sp_yaml_text(pc->ctx, pc->path, v, "name", o->name, sizeof o->name)))
        return s;
    if ((v = lookup(n, "representation")) &&
        (s = parse_representation(pc, v, &o->representation)))
        return s;
    if (!(v = lookup(n, "model")))
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, n, "an object needs 'model:'");
    if (o->representation == SP_REPR_POINTS && fy_node_is_scalar(v))
        s = sp_scene_points_file(pc->ctx, pc->path, v, o); /* a point cloud */
    else if (!(s = parse_model(pc, v, &o->model)) && o->representation == SP_REPR_POINTS)
        o->model.npolys = 0; /* a shape as points: its vertices */
    if (s || (s = sp_scene_object_conventions(pc->ctx, pc->path, n, o))) /* up:, fit: */
        return s;
    if ((v = lookup(n, "transform")) &&
        (s = parse_steps(pc, v, "transform", &o->steps, &o->nsteps)))
        return s;
    if ((v = lookup(n, "animate")) && (s = parse_steps(pc, v, "animate", &o->anim, &o->nanim)))
        return s;
    if ((v = lookup(n, "material")) &&
        ((s = parse_material(pc, v, &o->material)) || /* model: and profile: */
         (s = sp_material_parse_model(pc->ctx, pc->path, v, &o->shading))))
        return s;
    if ((v = lookup(n, "surface"))) { /* dense objects: docs/dense.md */
        if ((s = sp_surface_parse(pc->ctx, pc->path, v, &o->surface)))
            return s;
        if (o->representation == SP_REPR_WIREFRAME || o->representation == SP_REPR_MICROFACET ||
            o->representation == SP_REPR_POINTS)
            sp_warn(pc->ctx, "%s: object '%s': 'surface' applies to dense objects only; "
                             "ignored for this one", pc->path, o->name);
    }
    return sp_scene_object_facets(pc->ctx, pc->path, n, o); /* facets: (facet_yaml.c) */
}

static sp_status parse_objects(const pctx *pc, struct fy_node *n, sp_scene *sc)
{
    sp_status s = need_sequence(pc, n, "objects");
    if (s)
        return s;
    int k = fy_node_sequence_item_count(n);
    sc->objects = calloc((size_t)(k ? k : 1), sizeof *sc->objects);
    if (!sc->objects)
        return sp_fail(pc->ctx, SP_ERR_NOMEM, "out of memory");
    /* where the point cap's error points for each object: its density */
    struct fy_node **where = calloc((size_t)(k ? k : 1), sizeof *where);
    if (!where)
        return sp_fail(pc->ctx, SP_ERR_NOMEM, "out of memory");
    void *it = NULL;
    for (int i = 0; i < k && !s; i++) {
        sc->nobjects = i + 1; /* so that sp_scene_free releases a partial one */
        struct fy_node *on = fy_node_sequence_iterate(n, &it), *sf = lookup(on, "surface");
        s = parse_object(pc, on, i, &sc->objects[i]);
        where[i] = sf && lookup(sf, "density_per_mm") ? lookup(sf, "density_per_mm") : sf ? sf : on;
        sp_progress(pc->ctx, "scene", (double)(i + 1) / k);
    }
    if (!s)
        s = sp_scene_check_dense_cap(pc->ctx, sc, where);
    free(where);
    return s;
}

/* ---------------------------------------------------------------- */
/* Lights, view, animation                                           */
/* ---------------------------------------------------------------- */

static sp_status set_ambient(const pctx *pc, struct fy_node *v, sp_scene *sc)
{
    sp_status s = sp_yaml_double(pc->ctx, pc->path, v, "ambient", &sc->ambient);
    if (!s && sc->ambient < 0)
        s = sp_yaml_fail(pc->ctx, SP_ERR_RANGE, pc->path, v, "'ambient' must be >= 0");
    return s;
}

/* A point or directional light from the mapping v (position or direction,
 * intensity). */
static sp_status add_light(const pctx *pc, struct fy_node *v, int point, sp_scene *sc)
{
    static const char *const kpoint[] = {"position", "intensity", NULL};
    static const char *const kdir[] = {"direction", "intensity", NULL};
    const char *key = point ? "point" : "directional";
    const char *vec_key = point ? "position" : "direction";
    sp_status s;
    if ((s = need_mapping(pc, v, point ? "point (a light: {position: [x, y, z], intensity: I})"
                                       : "directional (a light: {direction: [x, y, z], "
                                         "intensity: I})")) ||
        (s = check_keys(pc, v, point ? "a point light" : "a directional light",
                        point ? kpoint : kdir)))
        return s;
    sp_light *nl = realloc(sc->lights, (size_t)(sc->nlights + 1) * sizeof *nl);
    if (!nl)
        return sp_fail(pc->ctx, SP_ERR_NOMEM, "out of memory");
    sc->lights = nl;
    sp_light *l = &sc->lights[sc->nlights++];
    l->kind = point ? SP_LIGHT_POINT : SP_LIGHT_DIRECTIONAL;
    l->intensity = 1.0;
    struct fy_node *vec = lookup(v, vec_key);
    if (!vec)
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, v, "a %s light needs '%s'",
                            key, vec_key);
    double xyz[3];
    if ((s = sp_yaml_doubles(pc->ctx, pc->path, vec, vec_key, 3, xyz)) ||
        (s = opt_double(pc, v, "intensity", &l->intensity)))
        return s;
    double len = sqrt(xyz[0] * xyz[0] + xyz[1] * xyz[1] + xyz[2] * xyz[2]);
    if (!point) {
        if (!(len > 0))
            return sp_yaml_fail(pc->ctx, SP_ERR_RANGE, pc->path, vec,
                                "'direction' must not be zero");
        xyz[0] /= len, xyz[1] /= len, xyz[2] /= len;
    }
    l->v = (sp_vec3){xyz[0], xyz[1], xyz[2]};
    if (l->intensity < 0)
        return sp_yaml_fail(pc->ctx, SP_ERR_RANGE, pc->path, lookup(v, "intensity"),
                            "'intensity' must be >= 0");
    return SP_OK;
}

/* One list item: exactly one of `ambient: L`, `point: {...}`,
 * `directional: {...}`. */
static sp_status parse_light(const pctx *pc, struct fy_node *item, sp_scene *sc)
{
    static const char *const kinds[] = {"ambient", "point", "directional", NULL};
    sp_status s = need_mapping(pc, item, "light (- ambient: L, - point: {...}, - directional: {...})");
    if (s)
        return s;
    if ((s = check_keys(pc, item, "a light", kinds)))
        return s;
    if (fy_node_mapping_item_count(item) != 1)
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, item,
                            "each light holds exactly one of ambient, point, directional "
                            "(one list item per light)");
    struct fy_node_pair *p = fy_node_mapping_get_by_index(item, 0);
    struct fy_node *v = fy_node_pair_value(p);
    char key[32];
    sp_yaml_key(p, key, sizeof key);
    if (!strcmp(key, "ambient"))
        return set_ambient(pc, v, sc);
    return add_light(pc, v, !strcmp(key, "point"), sc);
}

/* `lights:` is a list of lights. */
static sp_status parse_lights(const pctx *pc, struct fy_node *n, sp_scene *sc)
{
    sp_status s = need_sequence(pc, n, "lights (- ambient: L, - point: {...}, - directional: {...})");
    if (s)
        return s;
    /* Given lights replace the defaults entirely. */
    free(sc->lights);
    sc->lights = NULL;
    sc->nlights = 0;
    sc->ambient = 0.0;
    void *it = NULL;
    struct fy_node *item;
    while (!s && (item = fy_node_sequence_iterate(n, &it)))
        s = parse_light(pc, item, sc);
    return s;
}

static sp_status parse_view(const pctx *pc, struct fy_node *n, sp_scene_view *v)
{
    static const char *const keys[] = {"width", "height", "shading", "wireframe", "volume",
                                       "volume_depth_mm", "zoom", NULL};
    sp_status s;
    if ((s = need_mapping(pc, n, "view")) || (s = check_keys(pc, n, "view", keys)) ||
        (s = opt_int(pc, n, "width", 1, 16384, &v->width)) ||
        (s = opt_int(pc, n, "height", 1, 16384, &v->height)) ||
        (s = opt_bool(pc, n, "wireframe", &v->wireframe)) ||
        (s = opt_bool(pc, n, "volume", &v->volume)) ||
        (s = opt_double(pc, n, "volume_depth_mm", &v->volume_depth_mm)) ||
        (s = opt_double(pc, n, "zoom", &v->zoom)))
        return s;
    if ((s = positive(pc, n, "volume_depth_mm", v->volume_depth_mm)) ||
        (s = positive(pc, n, "zoom", v->zoom)))
        return s;
    struct fy_node *sh = lookup(n, "shading");
    char buf[16];
    if (sh) {
        if ((s = sp_yaml_text(pc->ctx, pc->path, sh, "shading", buf, sizeof buf)))
            return s;
        static const char *const modes[] = {"flat", "smooth", NULL};
        if (strcmp(buf, "flat") && strcmp(buf, "smooth"))
            return sp_yaml_unknown_value(pc->ctx, pc->path, sh, "shading", buf, modes);
        v->smooth = !strcmp(buf, "smooth");
    }
    return SP_OK;
}

static sp_status parse_animation(const pctx *pc, struct fy_node *n, sp_scene *sc)
{
    static const char *const keys[] = {"frames", NULL};
    sp_status s;
    if ((s = need_mapping(pc, n, "animation")) || (s = check_keys(pc, n, "animation", keys)))
        return s;
    return opt_int(pc, n, "frames", 1, 100000, &sc->frames);
}

static sp_status parse_display_file(const pctx *pc, struct fy_node *n, sp_scene *sc)
{
    char buf[1024], dir[1024], full[2048];
    sp_status s = sp_yaml_text(pc->ctx, pc->path, n, "display_file", buf, sizeof buf);
    if (s)
        return s;
    dir_of(pc->path, dir, sizeof dir);
    snprintf(full, sizeof full, "%s%s", buf[0] == '/' ? "" : dir, buf);
    s = sp_display_load(pc->ctx, &sc->display, full);
    return s ? relocate(pc, n, s) : SP_OK;
}

/* ---------------------------------------------------------------- */
/* The file                                                          */
/* ---------------------------------------------------------------- */

void sp_material_default(sp_material *m)
{
    m->ambient = 0.2;
    m->diffuse = 0.7;
    m->specular = 0.3;
    m->shininess = 20.0;
    m->color[0] = m->color[1] = m->color[2] = 1.0;
}

void sp_scene_view_default(sp_scene_view *v)
{
    v->width = 800;
    v->height = 600;
    v->smooth = 1;
    v->wireframe = 0;
    v->volume = 1;
    v->volume_depth_mm = 60.0;
    v->zoom = 1.0;
}

/* Defaults shared by files and the built-in scene: Mark I display, one
 * frame, ambient level 1 plus a light from the upper left front. */
sp_status sp_scene_init_defaults(sp_context *ctx, sp_scene *sc)
{
    memset(sc, 0, sizeof *sc);
    sp_display_default(&sc->display);
    sp_scene_view_default(&sc->view);
    sc->frames = 1;
    sc->random_seed = 1;
    sc->ambient = 1.0; /* I_amb of eq. 2.1; materials scale it by k_amb */
    sc->lights = malloc(sizeof *sc->lights);
    if (!sc->lights)
        return sp_fail(ctx, SP_ERR_NOMEM, "out of memory");
    double l = sqrt(1.0 + 1.0 + 4.0);
    sc->lights[0] = (sp_light){SP_LIGHT_DIRECTIONAL, {-1.0 / l, 1.0 / l, 2.0 / l}, 0.8};
    sc->nlights = 1;
    return SP_OK;
}

static sp_status parse_root(const pctx *pc, struct fy_node *root, sp_scene *sc)
{
    static const char *const keys[] = {"display", "display_file", "objects", "lights",
                                       "view", "animation", "random_seed", NULL};
    sp_status s;
    if ((s = need_mapping(pc, root, "the scene file's top level")) ||
        (s = check_keys(pc, root, "the scene", keys)))
        return s;
    struct fy_node *d = lookup(root, "display"), *df = lookup(root, "display_file"), *v;
    if (d && df)
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, df,
                            "give 'display' or 'display_file', not both");
    if (df && (s = parse_display_file(pc, df, sc)))
        return s;
    if (d && (s = sp_display_from_yaml(pc->ctx, &sc->display, d, pc->path)))
        return s;
    if ((s = sp_display_validate(pc->ctx, &sc->display)))
        return relocate(pc, d ? d : df ? df : root, s);
    if ((v = lookup(root, "lights")) && (s = parse_lights(pc, v, sc)))
        return s;
    if ((v = lookup(root, "view")) && (s = parse_view(pc, v, &sc->view)))
        return s;
    if ((v = lookup(root, "animation")) && (s = parse_animation(pc, v, sc)))
        return s;
    long seed;
    if ((v = lookup(root, "random_seed"))) {
        if ((s = sp_yaml_int(pc->ctx, pc->path, v, "random_seed", 0, 9007199254740992L, &seed)))
            return s;
        sc->random_seed = (unsigned long long)seed;
    }
    if (!(v = lookup(root, "objects")))
        return sp_yaml_fail(pc->ctx, SP_ERR_PARSE, pc->path, root,
                            "the scene has no 'objects:' list");
    return parse_objects(pc, v, sc);
}

sp_status sp_scene_load(sp_context *ctx, const char *path, sp_scene *sc)
{
    sp_status s = sp_scene_init_defaults(ctx, sc);
    if (s)
        return s;
    snprintf(sc->path, sizeof sc->path, "%s", path);
    struct fy_document *doc;
    if ((s = sp_yaml_load(ctx, path, &doc))) {
        sp_scene_free(sc);
        return s;
    }
    pctx pc = {ctx, path};
    s = parse_root(&pc, fy_document_root(doc), sc);
    fy_document_destroy(doc);
    if (s)
        sp_scene_free(sc);
    return s;
}
