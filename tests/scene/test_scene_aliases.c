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

/* Other spellings of a built-in model (type:, the shape name as the key,
 * {file: ...}), of rotate (axis in capitals or as a unit vector, degrees,
 * angle) and of the per-frame increments (animation:) give the same meshes as the canonical spelling. */
static int placed_xmax(const char *text, int frame, double *xmax, double *zmax)
{
    sp_test_write("alias_scene.yaml", text);
    sp_scene sc;
    if (sp_scene_load(&ctx, "alias_scene.yaml", &sc) != SP_OK) {
        fprintf(stderr, "load failed: %s\n", ctx.error);
        return -1;
    }
    sp_mesh m;
    int np = -1;
    if (sp_scene_object_mesh(&ctx, &sc, 0, frame, &m) == SP_OK) {
        *xmax = *zmax = -HUGE_VAL;
        for (int v = 0; v < m.nverts; v++) {
            *xmax = fmax(*xmax, m.vert[v].x);
            *zmax = fmax(*zmax, m.vert[v].z);
        }
        np = m.npolys;
        sp_mesh_free(&m);
    }
    sp_scene_free(&sc);
    return np;
}

TEST(model_and_step_spellings)
{
    int p1, v1, p2, v2;
    double a = load_one("objects:\n  - model: {type: box, size: [2, 4, 6]}\n", &p1, &v1);
    double b = load_one("objects:\n  - model: {box: {size: [2, 4, 6]}}\n", &p2, &v2);
    CHECK(p1 == 6 && p2 == 6 && v1 == 8 && v2 == 8);
    CHECK_NEAR(a, 1.0, 1e-12);
    CHECK_NEAR(b, 1.0, 1e-12);
    a = load_one("objects:\n  - model: {torus: {major: 9, minor: 2}}\n", &p1, &v1);
    CHECK_NEAR(a, 11.0, 1e-9);
    a = load_one("objects:\n  - model: {cube: }\n", &p1, &v1);
    CHECK(p1 == 6);
    CHECK_NEAR(a, 5.0, 1e-12);
    sp_test_write("alias_quad.obj", "v 0 0 0\nv 3 0 0\nv 3 1 0\nv 0 1 0\nf 1 2 3 4\n");
    a = load_one("objects:\n  - model: {file: alias_quad.obj}\n", &p1, &v1);
    CHECK(p1 == 1 && v1 == 4);
    CHECK_NEAR(a, 3.0, 1e-12);
    /* rotate a 2 x 2 x 10 box (long in z) by +90 about y: z turns toward x,
     * so its far end (z = -5) goes to x = -5 and the near end to x = +5 */
    const char *forms[] = {"{axis: y, deg: 90}", "{axis: Y, deg: 90}",
                           "{axis: [0, 1, 0], degrees: 90}", "{axis: [0, -2, 0], angle: -90}"};
    for (int f = 0; f < 4; f++) {
        char text[512];
        snprintf(text, sizeof text,
                 "objects:\n  - model: {shape: box, size: [2, 2, 10]}\n"
                 "    transform: [{rotate: %s}, {translate: [0, 0, -20]}]\n", forms[f]);
        double x, z;
        CHECK_MSG(placed_xmax(text, 0, &x, &z) == 6, "form %d", f);
        CHECK_NEAR(x, 5.0, 1e-12);
        CHECK_NEAR(z, -19.0, 1e-12);
    }
    /* a shape without defaults given no parameters is an error located at it */
    sp_test_write("alias_bad.yaml", "objects:\n  - model: {revolve: }\n");
    sp_scene bad;
    CHECK(sp_scene_load(&ctx, "alias_bad.yaml", &bad) != SP_OK);
    CHECK_MSG(strstr(ctx.error, "alias_bad.yaml:2:") && strstr(ctx.error, "profile"), "%s",
              ctx.error);
    /* an axis vector off the coordinate axes, and two angle keys, are errors */
    double x, z;
    CHECK(placed_xmax("objects:\n  - model: cube\n    transform: [{rotate: {axis: [1, 1, 0], "
                      "deg: 3}}]\n", 0, &x, &z) < 0);
    CHECK_MSG(strstr(ctx.error, "alias_scene.yaml:3:") != NULL, "%s", ctx.error);
    CHECK(placed_xmax("objects:\n  - model: cube\n    transform: [{rotate: {axis: x, "
                      "deg: 3, angle: 3}}]\n", 0, &x, &z) < 0);
    /* animation: means the same as animate: */
    const char *anim[] = {"animate: [{translate: [1, 0, 0]}]", "animation: [{translate: [1, 0, 0]}]"};
    for (int f = 0; f < 2; f++) {
        char text[512];
        snprintf(text, sizeof text,
                 "animation: {frames: 4}\nobjects:\n  - model: {shape: cube, size: 2}\n"
                 "    transform: [{translate: [0, 0, -20]}]\n    %s\n", anim[f]);
        CHECK_MSG(placed_xmax(text, 3, &x, &z) == 6, "anim form %d", f);
        CHECK_NEAR(x, 4.0, 1e-12);
    }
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
    RUN(model_and_step_spellings);
    return sp_test_summary();
}
