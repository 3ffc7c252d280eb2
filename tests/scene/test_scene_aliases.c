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

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(bare_shape_name_is_the_default_shape);
    RUN(radius_spellings_agree);
    RUN(long_shape_names);
    return sp_test_summary();
}
