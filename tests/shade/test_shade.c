/*
 * test_shade.c -- the illumination model against eq. 2.1 written out here
 * independently (angles through acos/cos, the mirror direction by rotating
 * L about N), hand-computed cases, the two-sided rule, and the amplitude's
 * density normalisation.
 */
#include "harness.h"
#include "scanplane.h"

static sp_vec3 v3(double x, double y, double z) { return (sp_vec3){x, y, z}; }

static sp_vec3 rand_unit(unsigned long long *s)
{
    for (;;) {
        sp_vec3 v = v3(2 * sp_test_rand(s) - 1, 2 * sp_test_rand(s) - 1, 2 * sp_test_rand(s) - 1);
        double n = sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
        if (n > 0.1 && n < 1)
            return v3(v.x / n, v.y / n, v.z / n);
    }
}

/* Eq. 2.1 by angles: diffuse cos(theta_i) with theta_i = angle(N, L); the
 * mirror direction R is L turned by 180 degrees about N (Rodrigues), the
 * specular term cos(angle(R, V))^n; no light from behind. */
static double direct_eq21(const sp_material *m, double amb, const sp_light *ls, int nl,
                          sp_vec3 p, sp_vec3 n, sp_vec3 v)
{
    double I = m->ambient * amb;
    for (int i = 0; i < nl; i++) {
        sp_vec3 L = ls[i].v;
        if (ls[i].kind == SP_LIGHT_POINT) {
            L = v3(L.x - p.x, L.y - p.y, L.z - p.z);
            double len = sqrt(L.x * L.x + L.y * L.y + L.z * L.z);
            L = v3(L.x / len, L.y / len, L.z / len);
        }
        double c = n.x * L.x + n.y * L.y + n.z * L.z;
        double theta = acos(c > 1 ? 1 : c < -1 ? -1 : c);
        if (theta >= M_PI / 2)
            continue;
        I += ls[i].intensity * m->diffuse * cos(theta);
        /* Rodrigues, angle pi: R = -L + 2 (N.L) N  (cos pi = -1, sin pi = 0) */
        sp_vec3 k = n;
        double kl = k.x * L.x + k.y * L.y + k.z * L.z;
        sp_vec3 R = v3(-L.x + 2 * kl * k.x, -L.y + 2 * kl * k.y, -L.z + 2 * kl * k.z);
        double cr = R.x * v.x + R.y * v.y + R.z * v.z;
        double phi = acos(cr > 1 ? 1 : cr < -1 ? -1 : cr);
        if (phi < M_PI / 2)
            I += ls[i].intensity * m->specular * pow(cos(phi), m->shininess);
    }
    return I;
}

TEST(phong_vs_direct)
{
    unsigned long long s = 2024;
    double worst = 0;
    for (int t = 0; t < 2000; t++) {
        sp_material m = {sp_test_rand(&s), sp_test_rand(&s), sp_test_rand(&s),
                         1 + 60 * sp_test_rand(&s), {1, 1, 1}};
        sp_light ls[3];
        int nl = 1 + t % 3;
        for (int i = 0; i < nl; i++) {
            ls[i].kind = (t + i) % 2 ? SP_LIGHT_POINT : SP_LIGHT_DIRECTIONAL;
            ls[i].intensity = 2 * sp_test_rand(&s);
            ls[i].v = ls[i].kind == SP_LIGHT_POINT
                          ? v3(80 * sp_test_rand(&s) - 40, 80 * sp_test_rand(&s) - 40,
                               80 * sp_test_rand(&s) - 20)
                          : rand_unit(&s);
        }
        sp_vec3 p = v3(10 * sp_test_rand(&s) - 5, 10 * sp_test_rand(&s) - 5, -30);
        sp_vec3 n = rand_unit(&s), v = rand_unit(&s);
        sp_shade_lights L = {0.7, nl, ls};
        double got = sp_shade_intensity(sp_shade_phong(), &m, &L, p, n, v);
        double want = direct_eq21(&m, 0.7, ls, nl, p, n, v);
        double e = fabs(got - want) / (1 + fabs(want));
        worst = e > worst ? e : worst;
    }
    CHECK_MSG(worst < 1e-9, "worst relative difference %.3g", worst);
}

TEST(hand_cases)
{
    sp_material m = {0.2, 0.7, 0.3, 20, {1, 1, 1}};
    sp_light head = {SP_LIGHT_DIRECTIONAL, {0, 0, 1}, 0.8};
    sp_shade_lights L = {1.0, 1, &head};
    sp_vec3 p = v3(0, 0, -30), n = v3(0, 0, 1), v = v3(0, 0, 1);
    /* light, normal and eye aligned: 0.2 + 0.8 (0.7 + 0.3) */
    CHECK_NEAR(sp_shade_intensity(sp_shade_phong(), &m, &L, p, n, v), 1.0, 1e-15);
    sp_shade_terms t = sp_shade_phong()->eval(sp_shade_phong(), &m, &L, p, n, v);
    CHECK_NEAR(t.ambient, 0.2, 1e-15);
    CHECK_NEAR(t.diffuse, 0.56, 1e-15);
    CHECK_NEAR(t.specular, 0.24, 1e-15);
    /* light at 60 degrees in x-z, eye on the mirror direction */
    head.v = v3(sin(M_PI / 3), 0, cos(M_PI / 3));
    v = v3(-sin(M_PI / 3), 0, cos(M_PI / 3));
    CHECK_NEAR(sp_shade_intensity(sp_shade_phong(), &m, &L, p, n, v), 0.2 + 0.8 * (0.35 + 0.3),
               1e-14);
    /* the light behind the surface: ambient only, also no highlight */
    head.v = v3(0, 0, -1);
    CHECK_NEAR(sp_shade_intensity(sp_shade_phong(), &m, &L, p, n, v3(0, 0, -1)), 0.2, 1e-15);
    /* a point light 10 mm straight in front: no fall-off with distance */
    sp_light pt = {SP_LIGHT_POINT, {0, 0, -20}, 0.5};
    sp_shade_lights P = {0.0, 1, &pt};
    CHECK_NEAR(sp_shade_intensity(sp_shade_phong(), &m, &P, p, n, v3(0, 0, 1)), 0.5, 1e-15);
}

TEST(two_sided)
{
    sp_vec3 n = v3(0, 0, -1), v = v3(0, 0.6, 0.8);
    sp_vec3 f = sp_shade_facing(n, v, 1);
    CHECK(f.z == 1 && f.x == 0 && f.y == 0);
    f = sp_shade_facing(n, v, 0); /* closed: kept as it is */
    CHECK(f.z == -1);
    f = sp_shade_facing(v3(0, 0, 1), v, 1); /* already facing the eye */
    CHECK(f.z == 1);
    sp_vec3 d = sp_shade_view_dir(v3(0, 0, -30), v3(0, 0, 600));
    CHECK_NEAR(d.z, 1, 1e-15);
    d = sp_shade_view_dir(v3(3, 4, 0), v3(0, 0, 0));
    CHECK_NEAR(d.x, -0.6, 1e-15);
    CHECK_NEAR(d.y, -0.8, 1e-15);
}

TEST(amplitude_normalisation)
{
    /* gamma 1 at the reference density: the square root of I */
    CHECK_NEAR(sp_shade_amplitude(0.49, 1, 1.0 / SP_SHADE_REFERENCE_DENSITY), 0.7, 1e-15);
    CHECK_NEAR(sp_shade_amplitude(0.49, 2, 0.1), 0.49, 1e-15);
    CHECK_NEAR(sp_shade_amplitude(0.25, 0.5, 0.1), pow(0.25, 0.25), 1e-15);
    CHECK(sp_shade_amplitude(0, 1, 0.1) == 0 && sp_shade_amplitude(-1, 1, 0.1) == 0);
    /* (points per mm) x a^2 is the same at every density */
    double ref = 10 * pow(sp_shade_amplitude(0.6, 1, 0.1), 2);
    for (double rho = 1.25; rho <= 320; rho *= 2) {
        double a = sp_shade_amplitude(0.6, 1, 1 / rho);
        CHECK_NEAR(rho * a * a, ref, 1e-12);
    }
}

TEST(models_and_zone)
{
    CHECK(sp_shade_model_find("phong") == sp_shade_phong());
    CHECK(sp_shade_model_find("phongg") == NULL && sp_shade_model_find(NULL) == NULL);
    sp_material m = {0.2, 0.7, 0.3, 20, {1, 1, 1}};
    CHECK(sp_shade_model_of(&m) == sp_shade_phong());
    sp_display d;
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED;
    d.reference_angle_deg = 0;
    double lo, hi, s = 632.8e-6 / (2 * 0.001);
    sp_shade_view_zone(&d, &lo, &hi);
    CHECK_NEAR(hi, 600 * s / sqrt(1 - s * s), 1e-9);
    CHECK_NEAR(lo, -hi, 1e-9);
    d.nyquist = SP_NYQUIST_SINGLE_SIDEBAND;
    d.reference_angle_deg = -9.1;
    sp_shade_view_zone(&d, &lo, &hi);
    double st = sin(-9.1 * M_PI / 180);
    CHECK_NEAR(lo, 600 * tan(asin(st)), 1e-9);
    CHECK_NEAR(hi, 600 * tan(asin(st + s)), 1e-9);
}

int main(void)
{
    RUN(phong_vs_direct);
    RUN(hand_cases);
    RUN(two_sided);
    RUN(amplitude_normalisation);
    RUN(models_and_zone);
    return sp_test_summary();
}
