/*
 * shade_internal.h -- the light loop shared by the shading models of
 * src/shade (not public).  Every model has phong's ambient and diffuse
 * terms and the same rule for lights behind the surface; only its
 * specular factor differs (shade_models.c lists the models).
 */
#ifndef SP_SHADE_INTERNAL_H
#define SP_SHADE_INTERNAL_H

#include "scanplane.h"

static inline double sp_shade_dot3(sp_vec3 a, sp_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

/* The specular factor S of one light in unit direction l (toward it),
 * given ndl = N.L > 0, for the unit view direction v. */
typedef double (*sp_specular_fn)(const sp_shade_model *self, const sp_material *m, sp_vec3 n,
                                 sp_vec3 l, double ndl, sp_vec3 v);

/* I = k_amb I_amb + sum_l I_l [k_diff N.L + k_spec S_l] over the lights
 * with N.L > 0 (the others are behind the side that is seen). */
sp_shade_terms sp_shade_eval_with(sp_specular_fn spec, const sp_shade_model *self,
                                  const sp_material *m, const sp_shade_lights *L, sp_vec3 p,
                                  sp_vec3 n, sp_vec3 v);

#endif
