/* test_scene_aliases.c -- the other spellings a scene file may use for a
 * built-in model: a bare shape name, major_radius/minor_radius, and the
 * long shape names.  Checked against the canonical spelling's mesh. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

/* Load a one-object scene and return its model's polygon and vertex counts
 * and the largest |x| of its vertices (-1 on failure). */
static double load_one(const char *text, int *npolys, int *nverts)
{
    sp_test_write("alias_scene.yaml", text);
    sp_scene sc;
    *npolys = *nverts = -1;
    if (sp_scene_load(&ctx, "alias_scene.yaml", &sc) != SP_OK) {
        fprintf(stderr, "load failed: %s\n", ctx.error);
        return -1;
    }
    const sp_mesh *m = &sc.objects[0].model;
    double xmax = 0;
    for (int v = 0; v < m->nverts; v++)
        xmax = fmax(xmax, fabs(m->vert[v].x));
    *npolys = m->npolys;
    *nverts = m->nverts;
    sp_scene_free(&sc);
    return xmax;
}

TEST(bare_shape_name_is_the_default_shape)
{
    int p1, v1, p2, v2;
    double a = load_one("objects:\n  - model: torus\n", &p1, &v1);
    double b = load_one("objects:\n  - model: {shape: torus}\n", &p2, &v2);
    CHECK(a > 0 && p1 == p2 && v1 == v2);
    CHECK_NEAR(a, b, 0);
    a = load_one("objects:\n  - model: cube\n", &p1, &v1);
    CHECK(p1 == 6 && v1 == 8);
    CHECK_NEAR(a, 5.0, 1e-12); /* default cube size 10 */
}

TEST(radius_spellings_agree)
{
    int p1, v1, p2, v2;
    double a = load_one("objects:\n  - model: {shape: torus, major_radius: 9, "
                        "minor_radius: 2}\n", &p1, &v1);
    double b = load_one("objects:\n  - model: {shape: torus, major: 9, minor: 2}\n",
                        &p2, &v2);
    CHECK(p1 == p2 && v1 == v2);
    CHECK_NEAR(a, 11.0, 1e-9); /* outer radius major + minor */
    CHECK_NEAR(a, b, 0);
}

TEST(long_shape_names)
{
    int p1, v1;
    double a = load_one("objects:\n  - model: {shape: square_plate, size: 6}\n", &p1, &v1);
    CHECK(p1 == 1 && v1 == 4);
    CHECK_NEAR(a, 3.0, 1e-12);
    a = load_one("objects:\n  - model: {shape: surface_of_revolution, "
                 "profile: [[0, 0], [2, 0], [2, 3], [0, 3]], segments: 8}\n", &p1, &v1);
    CHECK(a > 0 && p1 > 8);
    /* a name that is neither a shape nor a file is still an error naming it */
    sp_test_write("alias_bad.yaml", "objects:\n  - model: toroid\n");
    sp_scene sc;
    CHECK(sp_scene_load(&ctx, "alias_bad.yaml", &sc) != SP_OK);
    CHECK_MSG(strstr(ctx.error, "alias_bad.yaml:2:") && strstr(ctx.error, "toroid"), "%s",
              ctx.error);
}

/* The three spellings of the same lights give the same scene lights. */
static int load_lights(const char *lights, sp_scene *sc)
{
    char text[1024];
    snprintf(text, sizeof text, "objects:\n  - model: cube\n%s", lights);
    sp_test_write("alias_lights.yaml", text);
    int ok = sp_scene_load(&ctx, "alias_lights.yaml", sc) == SP_OK;
    if (!ok)
        fprintf(stderr, "%s\n", ctx.error);
    return ok;
}

TEST(light_spellings_agree)
{
    const char *forms[] = {
        "lights:\n  - ambient: 0.3\n  - point: {position: [1, 2, 3], intensity: 0.5}\n"
        "  - directional: {direction: [0, 0, 2], intensity: 0.7}\n",
        "lights:\n  - {type: ambient, intensity: 0.3}\n"
        "  - {type: point, position: [1, 2, 3], intensity: 0.5}\n"
        "  - {type: directional, direction: [0, 0, 2], intensity: 0.7}\n",
        "lights:\n  ambient: 0.3\n  point: [{position: [1, 2, 3], intensity: 0.5}]\n"
        "  directional: {direction: [0, 0, 2], intensity: 0.7}\n"};
    for (int f = 0; f < 3; f++) {
        sp_scene sc;
        CHECK_MSG(load_lights(forms[f], &sc), "form %d", f);
        if (sc.nlights != 2) {
            CHECK_MSG(0, "form %d: %d lights", f, sc.nlights);
            sp_scene_free(&sc);
            continue;
        }
        CHECK_NEAR(sc.ambient, 0.3, 0);
        CHECK(sc.lights[0].kind == SP_LIGHT_POINT && sc.lights[1].kind == SP_LIGHT_DIRECTIONAL);
        CHECK_NEAR(sc.lights[0].v.z, 3.0, 0);
        CHECK_NEAR(sc.lights[0].intensity, 0.5, 0);
        CHECK_NEAR(sc.lights[1].v.z, 1.0, 1e-15); /* normalised direction */
        CHECK_NEAR(sc.lights[1].intensity, 0.7, 0);
        sp_scene_free(&sc);
    }
    sp_scene sc;
    CHECK(!load_lights("lights:\n  - {type: spot, position: [0, 0, 1]}\n", &sc));
    CHECK_MSG(strstr(ctx.error, "alias_lights.yaml:4:") && strstr(ctx.error, "spot"), "%s",
              ctx.error);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(bare_shape_name_is_the_default_shape);
    RUN(radius_spellings_agree);
    RUN(long_shape_names);
    RUN(light_spellings_agree);
    return sp_test_summary();
}
