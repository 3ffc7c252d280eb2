/*
 * facet_yaml.c -- the `facets:` mapping of a facets file (`scanplane
 * facets FILE.yaml`) or of a scene object (`representation: microfacet`):
 *
 *   facets:
 *     length: {uniform: [lo, hi]}
 *           | {linear: {range: [lo, hi], ratio: R}}
 *           | {discrete: {values: [...], weights: [...]}}
 *     angle:  {uniform_deg: [lo, hi]}
 *           | {gaussian_deg: S, renormalise: true|false}
 *           | {discrete_deg: {values: [...], weights: [...]}}
 *           | {length_dependent: true}
 *           | {beckmann5: true}
 *     samples: N
 *     seed: S
 *
 * Every key is the one spelling of docs/facet.md; a near miss is an error
 * with a suggestion; every error carries file:line:column.
 */
#include "core/yaml.h"
#include "facet/facet_yaml.h"
#include "scanplane/facet.h"

#include <math.h>
#include <string.h>

static struct fy_node *lookup(struct fy_node *map, const char *key)
{
    return sp_yaml_lookup(map, key);
}

static sp_status need_mapping(sp_context *ctx, const char *path, struct fy_node *n,
                              const char *what)
{
    if (n && fy_node_is_mapping(n))
        return SP_OK;
    return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n, "'%s' must be a mapping", what);
}

/* Exactly one of `kinds` among the keys of map; *which = its index. */
static sp_status one_kind(sp_context *ctx, const char *path, struct fy_node *map,
                          const char *what, const char *const *kinds, int *which)
{
    *which = -1;
    for (int i = 0; kinds[i]; i++) {
        if (!lookup(map, kinds[i]))
            continue;
        if (*which >= 0)
            return sp_yaml_fail(ctx, SP_ERR_PARSE, path, lookup(map, kinds[i]),
                                "'%s' takes one of its kinds, not both '%s' and '%s'", what,
                                kinds[*which], kinds[i]);
        *which = i;
    }
    if (*which < 0) {
        char list[256] = "";
        for (int i = 0; kinds[i]; i++) {
            strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
            strncat(list, kinds[i], sizeof list - strlen(list) - 1);
        }
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, map, "'%s' needs one of: %s", what,
                            list);
    }
    return SP_OK;
}

static sp_status need_true(sp_context *ctx, const char *path, struct fy_node *n,
                           const char *key, int *out)
{
    char buf[16];
    sp_status s = sp_yaml_text(ctx, path, n, key, buf, sizeof buf);
    if (s)
        return s;
    if (!strcmp(buf, "true")) {
        *out = 1;
        return SP_OK;
    }
    if (!strcmp(buf, "false")) {
        *out = 0;
        return SP_OK;
    }
    return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n, "'%s' must be true or false, not '%s'",
                        key, buf);
}

/* {values: [...], weights: [...]} into a pmf; values scaled by `scale`. */
static sp_status parse_pmf(sp_context *ctx, const char *path, struct fy_node *n,
                           const char *what, double scale, sp_facet_pmf *p)
{
    static const char *const keys[] = {"values", "weights", NULL};
    sp_status s;
    if ((s = need_mapping(ctx, path, n, what)) ||
        (s = sp_yaml_check_keys(ctx, path, n, what, keys)))
        return s;
    struct fy_node *vn = lookup(n, "values"), *wn = lookup(n, "weights");
    if (!vn || !wn)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, n, "'%s' needs 'values' and 'weights'",
                            what);
    if (!fy_node_is_sequence(vn) || !fy_node_is_sequence(wn))
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, fy_node_is_sequence(vn) ? wn : vn,
                            "'%s': 'values' and 'weights' must be lists of numbers", what);
    int nv = fy_node_sequence_item_count(vn), nw = fy_node_sequence_item_count(wn);
    if (nv != nw)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, wn,
                            "'%s': %d values but %d weights", what, nv, nw);
    if (nv < 1 || nv > SP_FACET_MAX_VALUES)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, vn, "'%s': %d values (1 to %d allowed)",
                            what, nv, SP_FACET_MAX_VALUES);
    double v[SP_FACET_MAX_VALUES], w[SP_FACET_MAX_VALUES];
    if ((s = sp_yaml_doubles(ctx, path, vn, "values", nv, v)) ||
        (s = sp_yaml_doubles(ctx, path, wn, "weights", nw, w)))
        return s;
    for (int i = 0; i < nv; i++)
        v[i] *= scale;
    if ((s = sp_facet_pmf_set(ctx, p, v, w, nv, what))) {
        char msg[SP_ERROR_MAX];
        snprintf(msg, sizeof msg, "%s", ctx->error);
        return sp_yaml_fail(ctx, s, path, wn, "%s", msg);
    }
    return SP_OK;
}

static sp_status parse_length(sp_context *ctx, const char *path, struct fy_node *n,
                              sp_facet_dist *f)
{
    static const char *const kinds[] = {"uniform", "linear", "discrete", NULL};
    int which;
    sp_status s;
    if ((s = need_mapping(ctx, path, n, "length")) ||
        (s = sp_yaml_check_keys(ctx, path, n, "'length'", kinds)) ||
        (s = one_kind(ctx, path, n, "length", kinds, &which)))
        return s;
    struct fy_node *v = lookup(n, kinds[which]);
    if (which == 0) {
        double r[2];
        if ((s = sp_yaml_doubles(ctx, path, v, "uniform [lo, hi]", 2, r)))
            return s;
        f->length = SP_FLEN_UNIFORM;
        f->len_lo = r[0];
        f->len_hi = r[1];
        return SP_OK;
    }
    if (which == 1) {
        static const char *const keys[] = {"range", "ratio", NULL};
        double r[2];
        if ((s = need_mapping(ctx, path, v, "linear")) ||
            (s = sp_yaml_check_keys(ctx, path, v, "'linear'", keys)))
            return s;
        if (!lookup(v, "range") || !lookup(v, "ratio"))
            return sp_yaml_fail(ctx, SP_ERR_PARSE, path, v,
                                "'linear' needs 'range: [lo, hi]' and 'ratio: R'");
        if ((s = sp_yaml_doubles(ctx, path, lookup(v, "range"), "range [lo, hi]", 2, r)) ||
            (s = sp_yaml_double(ctx, path, lookup(v, "ratio"), "ratio", &f->len_ratio)))
            return s;
        f->length = SP_FLEN_LINEAR;
        f->len_lo = r[0];
        f->len_hi = r[1];
        return SP_OK;
    }
    f->length = SP_FLEN_DISCRETE;
    return parse_pmf(ctx, path, v, "length discrete", 1.0, &f->len_pmf);
}

static sp_status parse_angle(sp_context *ctx, const char *path, struct fy_node *n,
                             sp_facet_dist *f)
{
    static const char *const kinds[] = {"uniform_deg", "gaussian_deg", "discrete_deg",
                                        "length_dependent", "beckmann5", NULL};
    static const char *const keys[] = {"uniform_deg",      "gaussian_deg", "renormalise",
                                       "discrete_deg",     "length_dependent",
                                       "beckmann5",        NULL};
    int which, yes = 0;
    sp_status s;
    const double deg = M_PI / 180.0;
    if ((s = need_mapping(ctx, path, n, "angle")) ||
        (s = sp_yaml_check_keys(ctx, path, n, "'angle'", keys)) ||
        (s = one_kind(ctx, path, n, "angle", kinds, &which)))
        return s;
    struct fy_node *v = lookup(n, kinds[which]), *rn = lookup(n, "renormalise");
    if (rn && which != 1)
        return sp_yaml_fail(ctx, SP_ERR_PARSE, path, rn,
                            "'renormalise' goes with 'gaussian_deg' only");
    switch (which) {
    case 0: {
        double r[2];
        if ((s = sp_yaml_doubles(ctx, path, v, "uniform_deg [lo, hi]", 2, r)))
            return s;
        f->angle = SP_FANG_UNIFORM;
        f->ang_lo = r[0] * deg;
        f->ang_hi = r[1] * deg;
        return SP_OK;
    }
    case 1:
        if ((s = sp_yaml_double(ctx, path, v, "gaussian_deg", &f->ang_sigma)))
            return s;
        f->ang_sigma *= deg;
        f->angle = SP_FANG_GAUSSIAN;
        f->ang_renormalise = 1;
        return rn ? need_true(ctx, path, rn, "renormalise", &f->ang_renormalise) : SP_OK;
    case 2:
        f->angle = SP_FANG_DISCRETE;
        return parse_pmf(ctx, path, v, "angle discrete_deg", deg, &f->ang_pmf);
    default:
        if ((s = need_true(ctx, path, v, kinds[which], &yes)))
            return s;
        if (!yes)
            return sp_yaml_fail(ctx, SP_ERR_PARSE, path, v,
                                "'%s: false' chooses nothing: give another kind of angle "
                                "distribution instead", kinds[which]);
        f->angle = which == 3 ? SP_FANG_LENGTH_DEP : SP_FANG_BECKMANN5;
        return SP_OK;
    }
}

sp_status fc_dist_from_yaml(sp_context *ctx, const char *path, struct fy_node *map,
                            int in_scene, sp_facet_dist *f)
{
    static const char *const keys[] = {"length", "angle", "samples", "seed", NULL};
    sp_status s;
    sp_facet_dist_default(f);
    if ((s = need_mapping(ctx, path, map, "facets")) ||
        (s = sp_yaml_check_keys(ctx, path, map, "'facets'", keys)))
        return s;
    struct fy_node *ln = lookup(map, "length"), *an = lookup(map, "angle");
    if (ln && (s = parse_length(ctx, path, ln, f)))
        return s;
    if (an && (s = parse_angle(ctx, path, an, f)))
        return s;
    if (f->angle == SP_FANG_BECKMANN5) {
        if (ln)
            return sp_yaml_fail(ctx, SP_ERR_PARSE, path, ln,
                                "'beckmann5' fixes the lengths too (sqrt(1 + (k-3)^2)%s): "
                                "remove 'length:'", in_scene ? " um" : "");
        f->length = SP_FLEN_NONE;
    }
    long v;
    if (lookup(map, "samples")) {
        if ((s = sp_yaml_int(ctx, path, lookup(map, "samples"), "samples", 2, 1000000000L, &v)))
            return s;
        f->samples = v;
    }
    if (lookup(map, "seed")) {
        if ((s = sp_yaml_int(ctx, path, lookup(map, "seed"), "seed", 0, 9223372036854775807L,
                             &v)))
            return s;
        f->seed = (unsigned long long)v;
    }
    if ((s = sp_facet_dist_validate(ctx, f))) {
        char msg[SP_ERROR_MAX];
        snprintf(msg, sizeof msg, "%s", ctx->error);
        struct fy_node *at = !strncmp(msg, "angle", 5) && an    ? an
                             : !strncmp(msg, "length", 6) && ln ? ln
                                                                : map;
        return sp_yaml_fail(ctx, s, path, at, "%s", msg);
    }
    return SP_OK;
}

sp_status sp_facet_dist_load(sp_context *ctx, const char *path, sp_facet_dist *f)
{
    static const char *const top[] = {"facets", NULL};
    struct fy_document *doc = NULL;
    sp_facet_dist_default(f);
    sp_status s = sp_yaml_load(ctx, path, &doc);
    if (s)
        return s;
    struct fy_node *root = fy_document_root(doc);
    if (!root || !fy_node_is_mapping(root))
        s = sp_yaml_fail(ctx, SP_ERR_PARSE, path, root,
                         "a facets file holds a top-level 'facets:' mapping");
    else if (!(s = sp_yaml_check_keys(ctx, path, root, "a facets file", top))) {
        struct fy_node *fn = lookup(root, "facets");
        s = fn ? fc_dist_from_yaml(ctx, path, fn, 0, f)
               : sp_yaml_fail(ctx, SP_ERR_PARSE, path, root,
                              "a facets file holds a top-level 'facets:' mapping");
    }
    fy_document_destroy(doc);
    return s;
}
