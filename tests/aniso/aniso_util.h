/*
 * aniso_util.h -- helpers of the anisotropic-point tests: random shading
 * cases (point, normal, lights, material of each model) and scenes from
 * YAML text.
 */
#ifndef ANISO_UTIL_H
#define ANISO_UTIL_H

#include "dense/dense_util.h" /* du_scene: scenes from YAML text */
#include "harness.h"
#include "scanplane.h"

static inline sp_vec3 v3(double x, double y, double z) { return (sp_vec3){x, y, z}; }

static inline sp_vec3 unit(sp_vec3 a)
{
    double n = sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    return v3(a.x / n, a.y / n, a.z / n);
}

/* A random normal turned toward the hologram side (n.z > 0.05). */
static inline sp_vec3 rand_normal(unsigned long long *s)
{
    for (;;) {
        sp_vec3 v = v3(2 * sp_test_rand(s) - 1, 2 * sp_test_rand(s) - 1, sp_test_rand(s));
        double n = sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
        if (n > 0.1 && n < 1 && v.z / n > 0.05)
            return unit(v);
    }
}

typedef struct scene_case {
    sp_material m;
    sp_shading sh;
    sp_shade_model model;
    sp_light lights[3];
    sp_shade_lights L;
    sp_aniso_point a;
} scene_case;

/* A lobe tabulated at a random step: exp(-(alpha / w)^2), w in [2, 30] deg. */
static inline void random_profile(unsigned long long *s, sp_shading *sh)
{
    double w = 2 + 28 * sp_test_rand(s), step = 0.25 + 2 * sp_test_rand(s);
    int n = 0;
    for (double a = 0; a <= 180 && n < SP_PROFILE_MAX; a += step, n++) {
        sh->profile[n][0] = a;
        sh->profile[n][1] = exp(-(a / w) * (a / w));
    }
    sh->nprofile = n;
}

static inline void random_case(unsigned long long *s, int t, scene_case *c)
{
    static const char *const models[] = {"phong", "blinn_phong", "table"};
    memset(c, 0, sizeof *c);
    c->m = (sp_material){0.3 * sp_test_rand(s), sp_test_rand(s), 0.2 + 0.8 * sp_test_rand(s),
                         exp(log(2000.0) * sp_test_rand(s)), {1, 1, 1}};
    snprintf(c->sh.model, sizeof c->sh.model, "%s", models[t % 3]);
    if (t % 3 == 2)
        random_profile(s, &c->sh);
    sp_context ctx;
    sp_context_init(&ctx);
    if (sp_shade_model_for(&ctx, &c->sh, &c->model))
        fprintf(stderr, "model: %s\n", ctx.error);
    int nl = 1 + t % 3;
    for (int i = 0; i < nl; i++) {
        c->lights[i].kind = (t / 3 + i) % 2 ? SP_LIGHT_POINT : SP_LIGHT_DIRECTIONAL;
        c->lights[i].intensity = 0.2 + sp_test_rand(s);
        c->lights[i].v = c->lights[i].kind == SP_LIGHT_POINT
                             ? v3(200 * sp_test_rand(s) - 100, 100 * sp_test_rand(s) - 50,
                                  150 * sp_test_rand(s) - 50)
                             : rand_normal(s);
    }
    c->L = (sp_shade_lights){0.5 * sp_test_rand(s), nl, c->lights};
    c->a.p = v3(30 * sp_test_rand(s) - 15, 20 * sp_test_rand(s) - 10, -2 - 78 * sp_test_rand(s));
    c->a.n = rand_normal(s);
    if (t % 4 != 3) { /* light 0 mirrored into a view direction within +-15 degrees */
        double phi = (30 * sp_test_rand(s) - 15) * M_PI / 180, tilt = 0.1 * sp_test_rand(s);
        sp_vec3 v = unit(v3(sin(phi), tilt, cos(phi))), n = c->a.n;
        double nv = n.x * v.x + n.y * v.y + n.z * v.z;
        if (nv > 0.05) {
            c->lights[0].kind = SP_LIGHT_DIRECTIONAL;
            c->lights[0].v = v3(2 * nv * n.x - v.x, 2 * nv * n.y - v.y, 2 * nv * n.z - v.z);
        }
    }
    c->a.model = &c->model;
    c->a.material = &c->m;
    c->a.lights = &c->L;
    c->a.gamma = 0.5 + 1.7 * sp_test_rand(s);
    c->a.spacing_mm = 0.05 + 0.2 * sp_test_rand(s);
}

#endif
