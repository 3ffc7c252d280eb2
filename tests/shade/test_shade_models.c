/*
 * test_shade_models.c -- the shading models beside phong against their
 * formulas written out here independently: blinn_phong with the half
 * vector found by turning L toward V by half their angle (Rodrigues), table
 * with the mirror direction by Rodrigues and its own search of the
 * profile; a table equal to phong's lobe reproduces phong to its
 * interpolation bound; the registry and binding (sp_shade_model_for) with
 * their errors; the scene keys `model:` and `profile:` (located errors,
 * suggestions for near misses).
 */
#include "harness.h"
#include "scanplane.h"

static sp_vec3 v3(double x, double y, double z) { return (sp_vec3){x, y, z}; }
static double dot(sp_vec3 a, sp_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static sp_vec3 cross(sp_vec3 a, sp_vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static sp_vec3 unit(sp_vec3 a)
{
    double n = sqrt(dot(a, a));
    return v3(a.x / n, a.y / n, a.z / n);
}

static sp_vec3 rand_unit(unsigned long long *s)
{
    for (;;) {
        sp_vec3 v = v3(2 * sp_test_rand(s) - 1, 2 * sp_test_rand(s) - 1, 2 * sp_test_rand(s) - 1);
        double n = sqrt(dot(v, v));
        if (n > 0.1 && n < 1)
            return v3(v.x / n, v.y / n, v.z / n);
    }
}

/* Rodrigues: v turned by angle t about unit axis k. */
static sp_vec3 rotate(sp_vec3 v, sp_vec3 k, double t)
{
    sp_vec3 c = cross(k, v);
    double kv = dot(k, v), ct = cos(t), st = sin(t);
    return v3(v.x * ct + c.x * st + k.x * kv * (1 - ct), v.y * ct + c.y * st + k.y * kv * (1 - ct),
              v.z * ct + c.z * st + k.z * kv * (1 - ct));
}

static sp_vec3 toward(const sp_light *l, sp_vec3 p)
{
    return l->kind == SP_LIGHT_POINT ? unit(v3(l->v.x - p.x, l->v.y - p.y, l->v.z - p.z)) : l->v;
}

static double angle(sp_vec3 a, sp_vec3 b)
{
    double c = dot(a, b);
    return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}

/* The specular factor of one light, written independently. */
typedef double (*spec_fn)(const sp_material *m, const sp_shading *sh, sp_vec3 n, sp_vec3 L,
                          sp_vec3 v);

static double blinn_direct(const sp_material *m, const sp_shading *sh, sp_vec3 n, sp_vec3 L,
                           sp_vec3 v)
{
    (void)sh;
    double t = angle(L, v); /* H: L turned toward V by t/2 */
    sp_vec3 k = cross(L, v);
    if (sqrt(dot(k, k)) < 1e-9)
        return t < 1 ? pow(fmax(0, dot(n, L)), m->shininess) : 0;
    sp_vec3 h = rotate(L, unit(k), t / 2);
    double a = angle(n, h);
    return a < M_PI / 2 ? pow(cos(a), m->shininess) : 0;
}

static double table_direct(const sp_material *m, const sp_shading *sh, sp_vec3 n, sp_vec3 L,
                           sp_vec3 v)
{
    (void)m;
    sp_vec3 R = rotate(L, n, M_PI); /* L mirrored about N */
    double a = angle(R, v) * 180 / M_PI;
    int k = sh->nprofile;
    if (a <= sh->profile[0][0])
        return sh->profile[0][1];
    for (int i = 1; i < k; i++)
        if (a <= sh->profile[i][0]) {
            double a0 = sh->profile[i - 1][0], a1 = sh->profile[i][0];
            return sh->profile[i - 1][1] + (a - a0) / (a1 - a0) *
                                               (sh->profile[i][1] - sh->profile[i - 1][1]);
        }
    return sh->profile[k - 1][1];
}

static double intensity_direct(spec_fn spec, const sp_material *m, const sp_shading *sh,
                               double amb, const sp_light *ls, int nl, sp_vec3 p, sp_vec3 n,
                               sp_vec3 v)
{
    double I = m->ambient * amb;
    for (int i = 0; i < nl; i++) {
        sp_vec3 L = toward(&ls[i], p);
        double ti = angle(n, L);
        if (ti >= M_PI / 2)
            continue;
        I += ls[i].intensity * (m->diffuse * cos(ti) + m->specular * spec(m, sh, n, L, v));
    }
    return I;
}

static void random_lights(unsigned long long *s, int t, sp_light *ls, int nl)
{
    for (int i = 0; i < nl; i++) {
        ls[i].kind = (t + i) % 2 ? SP_LIGHT_POINT : SP_LIGHT_DIRECTIONAL;
        ls[i].intensity = 2 * sp_test_rand(s);
        ls[i].v = ls[i].kind == SP_LIGHT_POINT
                      ? v3(80 * sp_test_rand(s) - 40, 80 * sp_test_rand(s) - 40,
                           80 * sp_test_rand(s) - 20)
                      : rand_unit(s);
    }
}

/* Worst relative difference of model (named) vs direct over random cases. */
static double compare(const char *name, spec_fn spec, sp_shading *sh, unsigned long long seed)
{
    sp_context ctx;
    sp_context_init(&ctx);
    snprintf(sh->model, sizeof sh->model, "%s", name);
    sp_shade_model model;
    CHECK(sp_shade_model_for(&ctx, sh, &model) == SP_OK);
    CHECK(!strcmp(model.name, name));
    unsigned long long s = seed;
    double worst = 0;
    for (int t = 0; t < 3000; t++) {
        sp_material m = {sp_test_rand(&s), sp_test_rand(&s), sp_test_rand(&s),
                         1 + 80 * sp_test_rand(&s), {1, 1, 1}};
        sp_light ls[3];
        int nl = 1 + t % 3;
        random_lights(&s, t, ls, nl);
        sp_vec3 p = v3(10 * sp_test_rand(&s) - 5, 10 * sp_test_rand(&s) - 5, -30);
        sp_vec3 n = rand_unit(&s), v = rand_unit(&s);
        if (t % 5 == 0) { /* near the highlight, where the lobe is steep */
            sp_vec3 L = toward(&ls[0], p);
            if (dot(n, L) > 0)
                v = unit(rotate(rotate(L, n, M_PI), unit(rand_unit(&s)), 0.05 * sp_test_rand(&s)));
        }
        sp_shade_lights L = {0.7, nl, ls};
        double got = sp_shade_intensity(&model, &m, &L, p, n, v);
        double want = intensity_direct(spec, &m, sh, 0.7, ls, nl, p, n, v);
        sp_shade_terms tm = model.eval(&model, &m, &L, p, n, v);
        CHECK(tm.ambient == m.ambient * 0.7);
        worst = fmax(worst, fabs(got - want) / (1 + fabs(want)));
    }
    return worst;
}

TEST(blinn_phong_vs_direct)
{
    sp_shading sh;
    memset(&sh, 0, sizeof sh);
    double worst = compare("blinn_phong", blinn_direct, &sh, 99);
    CHECK_MSG(worst < 1e-9, "worst %.3g", worst);
    /* hand case: light along the normal, eye at 60 degrees: N.H = cos 30 */
    sp_material m = {0, 0, 1, 8, {1, 1, 1}};
    sp_light l = {SP_LIGHT_DIRECTIONAL, {0, 0, 1}, 1};
    sp_shade_lights L = {0, 1, &l};
    double I = sp_shade_intensity(sp_shade_blinn_phong(), &m, &L, v3(0, 0, -10), v3(0, 0, 1),
                                  v3(sin(M_PI / 3), 0, cos(M_PI / 3)));
    CHECK_NEAR(I, pow(cos(M_PI / 6), 8), 1e-14);
}

TEST(table_vs_direct)
{
    sp_shading sh;
    memset(&sh, 0, sizeof sh);
    unsigned long long s = 5;
    /* an irregular profile: random steps, random values, starting above 0 */
    double a = 2 * sp_test_rand(&s);
    for (sh.nprofile = 0; a <= 180 && sh.nprofile < 60; sh.nprofile++) {
        sh.profile[sh.nprofile][0] = a;
        sh.profile[sh.nprofile][1] = sp_test_rand(&s);
        a += 0.5 + 6 * sp_test_rand(&s);
    }
    double worst = compare("table", table_direct, &sh, 123);
    CHECK_MSG(worst < 1e-9, "worst %.3g", worst);
    /* held at the ends */
    sp_shading two;
    memset(&two, 0, sizeof two);
    snprintf(two.model, sizeof two.model, "table");
    two.nprofile = 2;
    two.profile[0][0] = 10, two.profile[0][1] = 0.5;
    two.profile[1][0] = 20, two.profile[1][1] = 0.25;
    sp_shade_model model;
    sp_context ctx;
    sp_context_init(&ctx);
    CHECK(sp_shade_model_for(&ctx, &two, &model) == SP_OK);
    sp_material m = {0, 0, 1, 1, {1, 1, 1}};
    sp_light l = {SP_LIGHT_DIRECTIONAL, {0, 0, 1}, 1};
    sp_shade_lights L = {0, 1, &l};
    sp_vec3 p = v3(0, 0, -10), n = v3(0, 0, 1);
    double deg = M_PI / 180;
    CHECK_NEAR(sp_shade_intensity(&model, &m, &L, p, n, v3(0, 0, 1)), 0.5, 1e-15);
    CHECK_NEAR(sp_shade_intensity(&model, &m, &L, p, n, v3(sin(15 * deg), 0, cos(15 * deg))),
               0.375, 1e-12);
    CHECK_NEAR(sp_shade_intensity(&model, &m, &L, p, n, v3(sin(80 * deg), 0, cos(80 * deg))),
               0.25, 1e-15);
}

/* cos^n tabulated every `step` degrees reproduces phong to within the
 * linear-interpolation bound step^2/8 max|P''|, P = cos^n. */
TEST(table_equal_to_phong_is_phong)
{
    const double shininess[] = {1, 5, 20, 80}, steps[] = {1.0, 0.5, 0.25};
    sp_shading sh;
    memset(&sh, 0, sizeof sh);
    snprintf(sh.model, sizeof sh.model, "table");
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 3; b++) {
            double n = shininess[a], st = steps[b];
            sh.nprofile = 0;
            for (double d = 0; d <= 180 + 1e-9; d += st, sh.nprofile++) {
                sh.profile[sh.nprofile][0] = d;
                sh.profile[sh.nprofile][1] = d < 90 ? pow(cos(d * M_PI / 180), n) : 0;
            }
            sp_shade_model model;
            sp_context ctx;
            sp_context_init(&ctx);
            CHECK(sp_shade_model_for(&ctx, &sh, &model) == SP_OK);
            unsigned long long s = 77;
            double p2 = 0; /* max |P''| on [0, 90) degrees, P = cos^n */
            for (double t = 0; t < M_PI / 2; t += 1e-4)
                p2 = fmax(p2, fabs(n * (n - 1) * pow(cos(t), n - 2) * pow(sin(t), 2) -
                                   n * pow(cos(t), n)));
            double worst = 0, h = st * M_PI / 180, bound = h * h / 8 * p2;
            for (int t = 0; t < 3000; t++) {
                sp_material m = {0.3, 0.5, 1.0, n, {1, 1, 1}};
                sp_light ls[2];
                random_lights(&s, t, ls, 2);
                sp_shade_lights L = {1, 2, ls};
                sp_vec3 p = v3(0, 0, -20), nn = rand_unit(&s), v = rand_unit(&s);
                double e = fabs(sp_shade_intensity(&model, &m, &L, p, nn, v) -
                                sp_shade_intensity(sp_shade_phong(), &m, &L, p, nn, v));
                worst = fmax(worst, e / (ls[0].intensity + ls[1].intensity));
            }
            CHECK_MSG(worst <= bound, "n %g, step %g: %.3g > bound %.3g", n, st, worst, bound);
            CHECK_MSG(worst > 0 || n == 1, "n %g step %g: no difference at all", n, st);
        }
}

TEST(registry_and_binding)
{
    const char *const *names = sp_shade_model_names();
    CHECK(!strcmp(names[0], "phong") && !strcmp(names[1], "blinn_phong") &&
          !strcmp(names[2], "table") && names[3] == NULL);
    CHECK(sp_shade_model_find("blinn_phong") == sp_shade_blinn_phong());
    CHECK(sp_shade_model_find("table") == sp_shade_table());
    CHECK(sp_shade_model_find("blinn-phong") == NULL);
    sp_context ctx;
    sp_context_init(&ctx);
    sp_shade_model m;
    CHECK(sp_shade_model_for(&ctx, NULL, &m) == SP_OK && m.eval == sp_shade_phong()->eval);
    sp_shading sh;
    memset(&sh, 0, sizeof sh);
    CHECK(sp_shade_model_for(&ctx, &sh, &m) == SP_OK && !strcmp(m.name, "phong"));
    snprintf(sh.model, sizeof sh.model, "blinn-phong");
    CHECK(sp_shade_model_for(&ctx, &sh, &m) == SP_ERR_INVALID);
    CHECK_MSG(strstr(ctx.error, "did you mean 'blinn_phong'?"), "%s", ctx.error);
    snprintf(sh.model, sizeof sh.model, "tabel");
    CHECK(sp_shade_model_for(&ctx, &sh, &m) == SP_ERR_INVALID);
    CHECK_MSG(strstr(ctx.error, "did you mean 'table'?"), "%s", ctx.error);
    snprintf(sh.model, sizeof sh.model, "table");
    CHECK(sp_shade_model_for(&ctx, &sh, &m) == SP_ERR_INVALID); /* no profile */
    CHECK(strstr(ctx.error, "profile") != NULL);
    sh.nprofile = 2;
    sh.profile[0][0] = 0, sh.profile[0][1] = 1, sh.profile[1][0] = 0, sh.profile[1][1] = 0;
    CHECK(sp_shade_model_for(&ctx, &sh, &m) == SP_ERR_INVALID); /* not increasing */
    sh.profile[1][0] = 200;
    CHECK(sp_shade_model_for(&ctx, &sh, &m) == SP_ERR_INVALID); /* past 180 */
    sh.profile[1][0] = 30, sh.profile[1][1] = NAN;
    CHECK(sp_shade_model_for(&ctx, &sh, &m) == SP_ERR_INVALID);
    sh.profile[1][1] = 0;
    CHECK(sp_shade_model_for(&ctx, &sh, &m) == SP_OK && m.params == &sh);
    /* angular scales: phong 1/sqrt(n), blinn twice that, table its step */
    sp_material mat = {0, 0, 1, 100, {1, 1, 1}};
    CHECK_NEAR(sp_shade_view_scale(sp_shade_phong(), &mat), 0.1, 1e-15);
    CHECK_NEAR(sp_shade_view_scale(sp_shade_blinn_phong(), &mat), 0.2, 1e-15);
    CHECK_NEAR(sp_shade_view_scale(&m, &mat), 30 * M_PI / 180, 1e-15);
}

/* ---------------------------------------------------------------- */
/* Scene keys                                                        */
/* ---------------------------------------------------------------- */

static sp_context sctx;

static int load(const char *text, sp_scene *sc)
{
    sp_test_write("models_scene.yaml", text);
    sctx.quiet = 1;
    return sp_scene_load(&sctx, "models_scene.yaml", sc) == SP_OK;
}

static void expect_error(const char *material, const char *where, const char *want)
{
    char text[2048];
    snprintf(text, sizeof text, "objects:\n  - model: {shape: cube, size: 4}\n    material: %s\n",
             material);
    sp_scene sc;
    int ok = load(text, &sc);
    CHECK_MSG(!ok, "accepted: %s", material);
    if (ok) {
        sp_scene_free(&sc);
        return;
    }
    char loc[64];
    snprintf(loc, sizeof loc, "models_scene.yaml:%s:", where);
    CHECK_MSG(strstr(sctx.error, loc) != NULL, "want %s in: %s", loc, sctx.error);
    CHECK_MSG(strstr(sctx.error, want) != NULL, "want \"%s\" in: %s", want, sctx.error);
}

TEST(scene_keys)
{
    sp_scene sc;
    CHECK(load("objects:\n  - model: {shape: cube, size: 4}\n"
               "    material: {model: blinn_phong, shininess: 60}\n",
               &sc));
    if (sc.nobjects == 1) {
        CHECK(!strcmp(sc.objects[0].shading.model, "blinn_phong"));
        CHECK(sc.objects[0].material.shininess == 60);
        sp_scene_free(&sc);
    }
    CHECK(load("objects:\n  - model: {shape: cube, size: 4}\n"
               "    material: {model: table, profile: [[0, 1], [10, 0.5], [40, 0]]}\n",
               &sc));
    if (sc.nobjects == 1) {
        const sp_shading *sh = &sc.objects[0].shading;
        CHECK(!strcmp(sh->model, "table") && sh->nprofile == 3);
        CHECK(sh->profile[1][0] == 10 && sh->profile[1][1] == 0.5 && sh->profile[2][0] == 40);
        sp_scene_free(&sc);
    }
    CHECK(load("objects:\n  - model: {shape: cube, size: 4}\n", &sc)); /* default: phong */
    if (sc.nobjects == 1) {
        sp_shade_model m;
        CHECK(sp_shade_model_for(&sctx, &sc.objects[0].shading, &m) == SP_OK);
        CHECK(!strcmp(m.name, "phong"));
        sp_scene_free(&sc);
    }
    /* a profile with another model: a warning, not an error */
    CHECK(load("objects:\n  - model: {shape: cube, size: 4}\n"
               "    material: {model: phong, profile: [[0, 1], [10, 0]]}\n",
               &sc));
    if (sc.nobjects == 1)
        sp_scene_free(&sc);
    expect_error("{model: blin_phong}", "3:23", "did you mean 'blinn_phong'?");
    expect_error("{model: Phong}", "3:23", "did you mean 'phong'?");
    expect_error("{model: tabel, profile: [[0, 1], [5, 0]]}", "3:23", "did you mean 'table'?");
    expect_error("{modle: phong}", "3:16", "did you mean 'model'?");
    expect_error("{model: table, profle: [[0, 1], [5, 0]]}", "3:30", "did you mean 'profile'?");
    expect_error("{model: table}", "3:23", "needs 'profile");
    expect_error("{model: table, profile: [[0, 1]]}", "3:41", "2 to 1024 entries");
    expect_error("{model: table, profile: [[0, 1], [0, 0.5]]}", "3:49", "increase strictly");
    expect_error("{model: table, profile: [[0, 1], [190, 0.5]]}", "3:49", "[0, 180]");
    expect_error("{model: table, profile: [[0, 1], [10, -1]]}", "3:49", ">= 0");
    expect_error("{model: table, profile: [[0, 1], [10]]}", "3:49", "list of 2 numbers");
    expect_error("{model: table, profile: 3}", "3:39", "must be a list");
    expect_error("{model: [phong]}", "3:24", "model");
}

int main(void)
{
    RUN(blinn_phong_vs_direct);
    RUN(table_vs_direct);
    RUN(table_equal_to_phong_is_phong);
    RUN(registry_and_binding);
    RUN(scene_keys);
    return sp_test_summary();
}
