/*
 * shade_models.c -- the shading models beside phong (shade.c), and the
 * registry a material's `model:` name is looked up in.
 *
 * What it computes.  For a surface point p with unit normal N, seen along
 * the unit direction V, lit by lights of intensity I_l in unit directions
 * L_l (toward the light), every model returns the three terms of
 *     I = k_amb I_amb + sum_l I_l [ k_diff max(0, N.L) + k_spec S_l ],
 * with no diffuse or specular light from a light behind the surface
 * (N.L <= 0), and a specular factor S_l of its own:
 *   blinn_phong  S = max(0, N.H)^n, H = (L + V) / |L + V|, the half vector
 *                (Blinn 1977): the highlight peaks where N bisects L and V,
 *                as phong's does where V = R, with a wider lobe for the
 *                same n (N.H = cos(alpha/2) near the peak, alpha the angle
 *                between V and R, so cos^n(alpha/2) ~ phong's cos^(n/4));
 *   table        S = P(alpha), alpha = acos(R.V) in degrees, R = 2 (N.L) N - L,
 *                P the material's profile interpolated linearly between its
 *                entries and held at its first and last values outside them.
 * Both are direct evaluations in double precision; tests/shade compares
 * them with the formulas written out independently (the half vector by
 * rotating L toward V by half their angle; the table by its own search),
 * and a table of cos^n reproduces phong to the table's interpolation error.
 *
 * The registry: sp_shade_model_find / sp_shade_model_of look a name up in
 * `models` below; a new model is a new sp_shade_model and one entry there.
 * Nothing else (the dense and anisotropic points, the fringe engine)
 * changes.
 *
 * References: J. F. Blinn, "Models of light reflection for computer
 * synthesized pictures", SIGGRAPH 1977; the seed, sections 2.3.2 and 5.3.
 */
#include "core/suggest.h"
#include "scanplane.h"
#include "shade/shade_internal.h"

#include <math.h>
#include <string.h>

/* ---------------------------------------------------------------- */
/* blinn_phong                                                       */
/* ---------------------------------------------------------------- */

static double blinn_specular(const sp_shade_model *self, const sp_material *m, sp_vec3 n,
                             sp_vec3 l, double ndl, sp_vec3 v)
{
    (void)self, (void)ndl;
    sp_vec3 h = {l.x + v.x, l.y + v.y, l.z + v.z};
    double len = sqrt(sp_shade_dot3(h, h));
    if (!(len > 1e-300))
        return 0.0; /* V opposite to L: no half vector, no highlight */
    double nh = sp_shade_dot3(n, h) / len;
    return nh > 0 ? pow(nh, m->shininess) : 0.0;
}

static sp_shade_terms blinn_eval(const sp_shade_model *self, const sp_material *m,
                                 const sp_shade_lights *L, sp_vec3 p, sp_vec3 n, sp_vec3 v)
{
    return sp_shade_eval_with(blinn_specular, self, m, L, p, n, v);
}

/* N.H turns by half as much as V: twice phong's angular width */
static double blinn_scale(const sp_shade_model *self, const sp_material *m)
{
    (void)self;
    return 2.0 / sqrt(m->shininess > 1 ? m->shininess : 1.0);
}

static const sp_shade_model blinn_model = {"blinn_phong", blinn_eval, NULL, blinn_scale};

const sp_shade_model *sp_shade_blinn_phong(void) { return &blinn_model; }

/* ---------------------------------------------------------------- */
/* table                                                             */
/* ---------------------------------------------------------------- */

/* The profile at angle a (degrees): linear between entries, held outside. */
static double profile_at(const sp_shading *sh, double a)
{
    int n = sh ? sh->nprofile : 0;
    if (n <= 0)
        return 0.0;
    const double(*p)[2] = sh->profile;
    if (n == 1 || a <= p[0][0])
        return p[0][1];
    if (a >= p[n - 1][0])
        return p[n - 1][1];
    int lo = 0, hi = n - 1; /* p[lo][0] <= a < p[hi][0] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (p[mid][0] <= a)
            lo = mid;
        else
            hi = mid;
    }
    double t = (a - p[lo][0]) / (p[hi][0] - p[lo][0]);
    return p[lo][1] + t * (p[hi][1] - p[lo][1]);
}

static double table_specular(const sp_shade_model *self, const sp_material *m, sp_vec3 n,
                             sp_vec3 l, double ndl, sp_vec3 v)
{
    (void)m;
    sp_vec3 r = {2 * ndl * n.x - l.x, 2 * ndl * n.y - l.y, 2 * ndl * n.z - l.z};
    double rv = sp_shade_dot3(r, v);
    rv = rv > 1 ? 1 : rv < -1 ? -1 : rv;
    return profile_at(self->params, acos(rv) * (180.0 / M_PI));
}

static sp_shade_terms table_eval(const sp_shade_model *self, const sp_material *m,
                                 const sp_shade_lights *L, sp_vec3 p, sp_vec3 n, sp_vec3 v)
{
    return sp_shade_eval_with(table_specular, self, m, L, p, n, v);
}

/* The smallest step of the profile: a peak spans at least two of them. */
static double table_scale(const sp_shade_model *self, const sp_material *m)
{
    (void)m;
    const sp_shading *sh = self->params;
    double step = 180.0;
    for (int i = 1; sh && i < sh->nprofile; i++)
        step = fmin(step, sh->profile[i][0] - sh->profile[i - 1][0]);
    step *= M_PI / 180.0;
    return step > 1e-6 ? step : 1e-6;
}

static const sp_shade_model table_model = {"table", table_eval, NULL, table_scale};

const sp_shade_model *sp_shade_table(void) { return &table_model; }

/* ---------------------------------------------------------------- */
/* The registry                                                      */
/* ---------------------------------------------------------------- */

static const sp_shade_model *registered(int i)
{
    switch (i) {
    case 0: return sp_shade_phong();
    case 1: return &blinn_model;
    case 2: return &table_model;
    default: return NULL;
    }
}

const char *const *sp_shade_model_names(void)
{
    static const char *const names[] = {"phong", "blinn_phong", "table", NULL};
    return names;
}

const sp_shade_model *sp_shade_model_find(const char *name)
{
    for (int i = 0; name && registered(i); i++)
        if (!strcmp(name, registered(i)->name))
            return registered(i);
    return NULL;
}

const sp_shade_model *sp_shade_model_of(const sp_material *m)
{
    (void)m;
    return sp_shade_phong();
}

double sp_shade_view_scale(const sp_shade_model *model, const sp_material *m)
{
    double s = model->view_scale ? model->view_scale(model, m) : 1.0;
    return s > 0 ? s : 1.0;
}

static sp_status check_profile(sp_context *ctx, const sp_shading *sh)
{
    if (sh->nprofile < 2 || sh->nprofile > SP_PROFILE_MAX)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "material: model 'table' needs a profile of 2 to %d entries "
                       "[deg, relative amplitude], not %d",
                       SP_PROFILE_MAX, sh->nprofile);
    for (int i = 0; i < sh->nprofile; i++) {
        double a = sh->profile[i][0], v = sh->profile[i][1];
        if (!(a >= 0 && a <= 180))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "material: profile entry %d: the angle must lie in [0, 180] "
                           "degrees, not %g", i + 1, a);
        if (i > 0 && !(a > sh->profile[i - 1][0]))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "material: profile entry %d: angles must increase strictly "
                           "(%g after %g)", i + 1, a, sh->profile[i - 1][0]);
        if (!(v >= 0) || !isfinite(v))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "material: profile entry %d: the value must be finite and "
                           ">= 0, not %g", i + 1, v);
    }
    return SP_OK;
}

sp_status sp_shade_model_for(sp_context *ctx, const sp_shading *sh, sp_shade_model *out)
{
    *out = *sp_shade_phong();
    if (!sh || !sh->model[0])
        return SP_OK;
    char name[sizeof sh->model + 1];
    memcpy(name, sh->model, sizeof sh->model);
    name[sizeof sh->model] = '\0';
    const sp_shade_model *found = sp_shade_model_find(name);
    if (!found) {
        char hint[160], list[160];
        sp_did_you_mean(name, sp_shade_model_names(), NULL, hint, sizeof hint);
        return sp_fail(ctx, SP_ERR_INVALID, "material: unknown shading model '%s'%s; one of: %s",
                       name, hint, sp_join_words(sp_shade_model_names(), list, sizeof list));
    }
    sp_status s = found == &table_model ? check_profile(ctx, sh) : SP_OK;
    if (s)
        return s;
    *out = *found;
    out->params = sh; /* the keys a model reads its parameters from */
    return SP_OK;
}
