/*
 * shade.h -- illumination: a surface point (3-D position, unit normal), its
 * material, the scene's lights and a viewing direction -> reflected
 * intensity (relative units), and intensity -> point amplitude.
 *
 * Owner: engineer "dense" (docs/dense.md, "Shading").  The model is a small
 * pluggable interface: a model is a function evaluated for ONE point,
 * normal, material, light set and view direction, so that view-independent
 * shading (dense points: the view-zone centre) and view-dependent shading
 * (anisotropic points, aniso.h: the direction from the point through each
 * hologram position) call the same code.  A new model needs only a new
 * sp_shade_model; nothing else changes.
 *
 * Frame and units of scanplane.h (x right, y up, z toward the viewer, mm).
 * Directions are unit vectors: L toward the light, V toward the eye, N the
 * outward surface normal.
 */
#ifndef SCANPLANE_SHADE_H
#define SCANPLANE_SHADE_H

#include "../scanplane.h"
#include "scene.h"

SP_BEGIN_DECLS

/* What lights a surface: I_amb and the scene's point and directional
 * lights (not owned). */
typedef struct sp_shade_lights {
    double ambient;           /* I_amb of eq. 2.1                            */
    int nlights;
    const sp_light *lights;   /* directional: v is the unit direction toward
                                 the light; point: v is its position (mm),
                                 no fall-off with distance                   */
} sp_shade_lights;

/* The lights of a scene (points into sc, which must outlive the result). */
sp_shade_lights sp_shade_lights_of(const sp_scene *sc);

/* The three terms of an evaluation; the intensity is their sum.  Ambient
 * and diffuse do not depend on the view direction, specular does. */
typedef struct sp_shade_terms {
    double ambient, diffuse, specular;
} sp_shade_terms;

typedef struct sp_shade_model sp_shade_model;

/*
 * A model's evaluation at surface point p with unit normal n, seen along
 * the unit direction v (from p toward the eye), material m, lights L.  It
 * must treat n as given (the caller has already chosen the side of the
 * surface, see sp_shade_facing) and be a pure function of its arguments:
 * it is called from worker threads.
 */
typedef sp_shade_terms (*sp_shade_eval_fn)(const sp_shade_model *self, const sp_material *m,
                                           const sp_shade_lights *L, sp_vec3 p, sp_vec3 n,
                                           sp_vec3 v);

/*
 * The angular scale (radians) of a model's dependence on the view
 * direction for material m: how far V must turn for the specular term to
 * change appreciably (about one standard deviation of its lobe; for a
 * tabulated profile the smallest step between its angles).  Anisotropic
 * points (aniso.h) resolve it before they trust their knot spacing.  Must be
 * > 0; a model without view dependence returns HUGE_VAL.
 */
typedef double (*sp_shade_scale_fn)(const sp_shade_model *self, const sp_material *m);

struct sp_shade_model {
    const char *name;       /* as written in a scene file ("phong")         */
    sp_shade_eval_fn eval;
    const void *params;     /* model-specific parameters, not owned: the
                               material's sp_shading once bound
                               (sp_shade_model_for; table reads its profile
                               there), NULL for the bare models             */
    sp_shade_scale_fn view_scale; /* NULL: 1 radian                         */
};

/*
 * The seed's eq. 2.1 (section 2.3.2, "phong"):
 *   I = k_amb I_amb + sum_l I_l [ k_diff max(0, N.L) + k_spec max(0, R.V)^n ]
 * with R = 2 (N.L) N - L the mirror direction of L; a light behind the
 * surface (N.L <= 0) adds neither term.  k_amb, k_diff, k_spec, n are the
 * material's ambient, diffuse, specular, shininess.
 */
const sp_shade_model *sp_shade_phong(void);

/*
 * Blinn's variant ("blinn_phong"): the specular term uses the half vector
 * H = (L + V) / |L + V| instead of the mirror direction,
 *   I_l k_spec max(0, N.H)^n,
 * otherwise as phong (ambient, diffuse, no light from behind).  Its lobe
 * is wider than phong's for the same n (about phong's with n/4 near the
 * mirror direction).  J. F. Blinn, "Models of light reflection for computer
 * synthesized pictures", SIGGRAPH 1977.
 */
const sp_shade_model *sp_shade_blinn_phong(void);

/*
 * A tabulated lobe ("table"): the specular term is I_l k_spec P(alpha),
 * alpha the angle (degrees) between V and the mirror direction R of L, P
 * the profile of the sp_shading in the model's params (sp_shade_model_for
 * binds it) interpolated linearly in alpha and held at its end values
 * outside the tabulated angles; no light from behind.  A profile
 * P(alpha) = cos(alpha)^n for alpha < 90, 0 beyond, reproduces phong (to
 * the interpolation error of the table).  The unbound model returned here
 * (params NULL) has no specular term.
 */
const sp_shade_model *sp_shade_table(void);

/* phong: the model of a material's coefficients alone.  A scene object's
 * model is sp_shade_model_for(its shading). */
const sp_shade_model *sp_shade_model_of(const sp_material *m);

/* A registered model by name, NULL when unknown ("phong", "blinn_phong",
 * "table"; the table one unbound). */
const sp_shade_model *sp_shade_model_find(const char *name);

/* The registered models' names, NULL-terminated ("phong", "blinn_phong",
 * "table"); a new model is one entry in src/shade/shade_models.c. */
const char *const *sp_shade_model_names(void);

/*
 * The model a material's shading keys ask for (sh NULL or sh->model "":
 * phong), bound to them: *out is the registered model with params = sh
 * (which must outlive *out; NULL for phong without keys).  SP_ERR_INVALID naming the fault when it
 * cannot be shaded: an unknown model (with the right spelling suggested),
 * or a table whose profile has fewer than 2 or more than SP_PROFILE_MAX
 * entries, angles not strictly increasing in [0, 180], or values that are
 * negative or not finite.
 */
sp_status sp_shade_model_for(sp_context *ctx, const sp_shading *sh, sp_shade_model *out);

/* The model's angular scale for m (its view_scale; 1 radian without). */
double sp_shade_view_scale(const sp_shade_model *model, const sp_material *m);

/* The intensity: the sum of the model's terms. */
double sp_shade_intensity(const sp_shade_model *model, const sp_material *m,
                          const sp_shade_lights *L, sp_vec3 p, sp_vec3 n, sp_vec3 v);

/* Unit direction from p toward the eye at e (0 0 0 when they coincide). */
sp_vec3 sp_shade_view_dir(sp_vec3 p, sp_vec3 e);

/*
 * The side of the surface that is lit and seen.  A closed surface
 * (two_sided = 0) is only ever seen from outside: n is returned as it is.
 * An open one (two_sided = 1) is seen from either side: n is turned toward
 * the eye (-n when n.v < 0), as in the preview.
 */
sp_vec3 sp_shade_facing(sp_vec3 n, sp_vec3 v, int two_sided);

/* The density at which a dense point's amplitude is I^(gamma/2) exactly
 * (the default density_per_mm). */
#define SP_SHADE_REFERENCE_DENSITY 10.0

/*
 * The amplitude of a point that stands for `spacing_mm` of surface along
 * its contour, shaded to intensity I:
 *     a = max(I, 0)^(gamma/2) * sqrt(SP_SHADE_REFERENCE_DENSITY * spacing_mm).
 * With random phases the intensities of the points that fall in one
 * resolution element of the eye add, so the brightness of a surface goes
 * as (points per mm) x a^2 = I^gamma x SP_SHADE_REFERENCE_DENSITY: the same
 * at every density (docs/dense.md, "Normalisation").
 */
double sp_shade_amplitude(double intensity, double gamma, double spacing_mm);

/*
 * The lateral extremes of the view zone, x (mm) at the viewer distance
 * (the display's viewer_distance_mm): the display's Nyquist band of
 * direction sines [s_lo, s_hi] seen from the hologram centre,
 * x = D tan(asin(s)), |s| clamped to 0.99 (as sp_view_zone, without the
 * pupil).  Backface culling tests a face against both.
 */
void sp_shade_view_zone(const sp_display *d, double *x_lo, double *x_hi);

SP_END_DECLS
#endif
