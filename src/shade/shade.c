/*
 * shade.c -- the illumination models (seed section 2.3.2, eq. 2.1) and the
 * intensity-to-amplitude rule of dense points (seed section 5.2.4).
 *
 * What it computes.  For a surface point p with unit normal N, seen along
 * the unit direction V, lit by an ambient level I_amb and lights l of
 * intensity I_l in unit directions L_l (a directional light's own
 * direction, or toward a point light's position, without fall-off):
 *     I = k_amb I_amb + sum_l I_l [ k_diff max(0, N.L) + k_spec max(0, R.V)^n ],
 *     R = 2 (N.L) N - L   (L mirrored about N).
 * A light behind the surface (N.L <= 0) contributes neither diffuse nor
 * specular light (it cannot reach the side that is seen).  This is also
 * the preview's formula (src/preview/raster.c), so holograms and previews
 * are shaded alike; the seed's OCR garbles the equation, which is the
 * standard Phong model it describes in words.
 *
 * Accuracy: a direct evaluation in double precision; tests/shade compares
 * it with the formula written out independently (agreement to 1e-12).
 *
 * Amplitude (section 5.2.4): the fringe engine needs amplitudes, the
 * shading gives intensities, so a = I^(gamma/2) (the square root for
 * gamma 1; gamma is the seed's psychovisual exponent), times the density
 * normalisation sqrt(rho_ref s) explained in shade.h and docs/dense.md.
 *
 * References: B. T. Phong, "Illumination for computer generated pictures",
 * CACM 18(6), 1975; the seed, sections 2.3.2, 5.2.2 and 5.2.4.
 */
#include "scanplane.h"
#include "shade/shade_internal.h"

#include <math.h>
#include <string.h>


static sp_vec3 unit3(sp_vec3 a)
{
    double len = sqrt(sp_shade_dot3(a, a));
    if (!(len > 0))
        return (sp_vec3){0, 0, 0};
    return (sp_vec3){a.x / len, a.y / len, a.z / len};
}

sp_shade_lights sp_shade_lights_of(const sp_scene *sc)
{
    sp_shade_lights L = {sc->ambient, sc->nlights, sc->lights};
    return L;
}

/* The unit direction toward light l from p. */
static sp_vec3 light_dir(const sp_light *l, sp_vec3 p)
{
    if (l->kind == SP_LIGHT_POINT)
        return unit3((sp_vec3){l->v.x - p.x, l->v.y - p.y, l->v.z - p.z});
    return l->v; /* directional: already a unit vector toward the light */
}

sp_shade_terms sp_shade_eval_with(sp_specular_fn spec, const sp_shade_model *self,
                                  const sp_material *m, const sp_shade_lights *L, sp_vec3 p,
                                  sp_vec3 n, sp_vec3 v)
{
    sp_shade_terms t = {m->ambient * L->ambient, 0.0, 0.0};
    for (int i = 0; i < L->nlights; i++) {
        const sp_light *l = &L->lights[i];
        sp_vec3 dir = light_dir(l, p);
        double ndl = sp_shade_dot3(n, dir);
        if (!(ndl > 0))
            continue; /* the light is behind the side that is seen */
        t.diffuse += l->intensity * m->diffuse * ndl;
        if (m->specular > 0)
            t.specular += l->intensity * m->specular * spec(self, m, n, dir, ndl, v);
    }
    return t;
}

/* Phong's S = max(0, R.V)^n, R = 2 (N.L) N - L the mirror direction. */
static double phong_specular(const sp_shade_model *self, const sp_material *m, sp_vec3 n,
                             sp_vec3 l, double ndl, sp_vec3 v)
{
    (void)self;
    sp_vec3 r = {2 * ndl * n.x - l.x, 2 * ndl * n.y - l.y, 2 * ndl * n.z - l.z};
    double rv = sp_shade_dot3(r, v);
    return rv > 0 ? pow(rv, m->shininess) : 0.0;
}

static sp_shade_terms phong_eval(const sp_shade_model *self, const sp_material *m,
                                 const sp_shade_lights *L, sp_vec3 p, sp_vec3 n, sp_vec3 v)
{
    return sp_shade_eval_with(phong_specular, self, m, L, p, n, v);
}

/* cos(alpha)^n ~ exp(-n alpha^2 / 2): a lobe of width 1/sqrt(n) */
static double phong_scale(const sp_shade_model *self, const sp_material *m)
{
    (void)self;
    return 1.0 / sqrt(m->shininess > 1 ? m->shininess : 1.0);
}

static const sp_shade_model phong_model = {"phong", phong_eval, NULL, phong_scale};

const sp_shade_model *sp_shade_phong(void) { return &phong_model; }

/* sp_shade_model_of, sp_shade_model_find and the other models:
 * shade_models.c */

double sp_shade_intensity(const sp_shade_model *model, const sp_material *m,
                          const sp_shade_lights *L, sp_vec3 p, sp_vec3 n, sp_vec3 v)
{
    sp_shade_terms t = model->eval(model, m, L, p, n, v);
    return t.ambient + t.diffuse + t.specular;
}

sp_vec3 sp_shade_view_dir(sp_vec3 p, sp_vec3 e)
{
    return unit3((sp_vec3){e.x - p.x, e.y - p.y, e.z - p.z});
}

sp_vec3 sp_shade_facing(sp_vec3 n, sp_vec3 v, int two_sided)
{
    if (two_sided && sp_shade_dot3(n, v) < 0)
        return (sp_vec3){-n.x, -n.y, -n.z};
    return n;
}

double sp_shade_amplitude(double intensity, double gamma, double spacing_mm)
{
    if (!(intensity > 0) || !(spacing_mm > 0))
        return 0.0;
    return pow(intensity, 0.5 * gamma) * sqrt(SP_SHADE_REFERENCE_DENSITY * spacing_mm);
}

void sp_shade_view_zone(const sp_display *d, double *x_lo, double *x_hi)
{
    double st = sin(d->reference_angle_deg * M_PI / 180.0);
    double half = sp_display_lambda_mm(d) / (2.0 * d->pitch_mm);
    double s_lo = d->nyquist == SP_NYQUIST_SINGLE_SIDEBAND ? st : st - half, s_hi = st + half;
    s_lo = s_lo < -0.99 ? -0.99 : s_lo > 0.99 ? 0.99 : s_lo;
    s_hi = s_hi > 0.99 ? 0.99 : s_hi < -0.99 ? -0.99 : s_hi;
    *x_lo = d->viewer_distance_mm * tan(asin(s_lo));
    *x_hi = d->viewer_distance_mm * tan(asin(s_hi));
}
