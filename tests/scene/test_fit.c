/* test_fit.c -- the object keys `up:` and `fit:` (docs/scene.md, "Models
 * that fit"): where known points of an asymmetric model go, the size and
 * centre `fit:` gives, the order up -> fit -> transform, and the errors. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

static int load(const char *text, sp_scene *sc)
{
    sp_test_write("fit_scene.yaml", text);
    int ok = sp_scene_load(&ctx, "fit_scene.yaml", sc) == SP_OK;
    if (!ok)
        fprintf(stderr, "%s\n", ctx.error);
    return ok;
}

/* An asymmetric tetrahedron: vertex 1 on +x, 2 on +y, 3 on +z (lengths
 * 1, 2, 3), so each rotation of `up:` is told apart. */
static const char *TETRA =
    "{shape: mesh, vertices: [[0, 0, 0], [1, 0, 0], [0, 2, 0], [0, 0, 3]],"
    " faces: [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]}";

static void check_up(const char *up, sp_vec3 want1, sp_vec3 want2, sp_vec3 want3)
{
    char text[512];
    snprintf(text, sizeof text, "objects:\n  - model: %s\n    up: '%s'\n", TETRA, up);
    sp_scene sc;
    if (!load(text, &sc)) {
        CHECK_MSG(0, "up %s did not load", up);
        return;
    }
    const sp_mesh *m = &sc.objects[0].model;
    sp_vec3 w[3] = {want1, want2, want3};
    for (int k = 0; k < 3; k++) {
        sp_vec3 p = m->vert[k + 1];
        CHECK_MSG(fabs(p.x - w[k].x) + fabs(p.y - w[k].y) + fabs(p.z - w[k].z) < 1e-12,
                  "up %s: vertex %d at (%g %g %g), want (%g %g %g)", up, k + 1, p.x, p.y, p.z,
                  w[k].x, w[k].y, w[k].z);
    }
    CHECK(!strcmp(sc.objects[0].up, up));
    /* a proper rotation: the faces still face outward (volume > 0) */
    double vol = 0;
    for (int f = 0; f < m->npolys; f++) {
        const int *ix = m->index + m->poly_start[f];
        sp_vec3 a = m->vert[ix[0]], b = m->vert[ix[1]], c = m->vert[ix[2]];
        vol += (a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) +
                a.z * (b.x * c.y - b.y * c.x)) / 6.0;
    }
    CHECK_MSG(fabs(vol - 1.0) < 1e-12, "up %s: volume %g", up, vol);
    sp_scene_free(&sc);
}

TEST(up_axes)
{
    /* the file's up axis goes to +y; for z-up files the front (-y) turns
     * toward the viewer (+z) */
    check_up("y", (sp_vec3){1, 0, 0}, (sp_vec3){0, 2, 0}, (sp_vec3){0, 0, 3});
    check_up("z", (sp_vec3){1, 0, 0}, (sp_vec3){0, 0, -2}, (sp_vec3){0, 3, 0});
    check_up("-z", (sp_vec3){1, 0, 0}, (sp_vec3){0, 0, 2}, (sp_vec3){0, -3, 0});
    check_up("x", (sp_vec3){0, 1, 0}, (sp_vec3){-2, 0, 0}, (sp_vec3){0, 0, 3});
    check_up("-x", (sp_vec3){0, -1, 0}, (sp_vec3){2, 0, 0}, (sp_vec3){0, 0, 3});
    check_up("-y", (sp_vec3){-1, 0, 0}, (sp_vec3){0, -2, 0}, (sp_vec3){0, 0, 3});
}

static void bounds_of(const sp_mesh *m, sp_vec3 *lo, sp_vec3 *hi)
{
    sp_mesh_bounds(m, lo, hi);
}

TEST(fit_size_and_center_then_transform)
{
    /* a 2 x 4 x 6 box, z up: extents (2, 6, 4); fit to 12 mm: scale 2,
     * extents (4, 12, 8), centred on (1, 2, 3); then the transform moves it */
    sp_scene sc;
    CHECK(load("objects:\n  - model: {shape: box, size: [2, 4, 6]}\n    up: z\n"
               "    fit: {size_mm: 12, center: [1, 2, 3]}\n"
               "    transform: [{translate: [0, 0, -40]}]\n", &sc));
    if (sc.nobjects != 1)
        return;
    sp_vec3 lo, hi;
    bounds_of(&sc.objects[0].model, &lo, &hi);
    CHECK_NEAR(hi.x - lo.x, 4, 1e-12);
    CHECK_NEAR(hi.y - lo.y, 12, 1e-12);
    CHECK_NEAR(hi.z - lo.z, 8, 1e-12);
    CHECK_NEAR(0.5 * (lo.x + hi.x), 1, 1e-12);
    CHECK_NEAR(0.5 * (lo.y + hi.y), 2, 1e-12);
    CHECK_NEAR(0.5 * (lo.z + hi.z), 3, 1e-12);
    CHECK_NEAR(sc.objects[0].fit_scale, 2, 1e-12);
    sp_mesh w;
    CHECK(sp_scene_object_mesh(&ctx, &sc, 0, 0, &w) == SP_OK);
    bounds_of(&w, &lo, &hi);
    CHECK_NEAR(0.5 * (lo.z + hi.z), 3 - 40, 1e-12); /* fit first, then transform */
    CHECK_NEAR(hi.y - lo.y, 12, 1e-12);
    sp_mesh_free(&w);
    sp_scene_free(&sc);
    /* without size_mm only the centre moves; without center it goes to 0 */
    CHECK(load("objects:\n  - model: {shape: box, size: [2, 4, 6]}\n"
               "    transform: [{translate: [5, 5, 5]}]\n    fit: {center: [0, 0, -20]}\n",
               &sc));
    bounds_of(&sc.objects[0].model, &lo, &hi);
    CHECK_NEAR(hi.z - lo.z, 6, 1e-12);
    CHECK_NEAR(0.5 * (lo.z + hi.z), -20, 1e-12);
    sp_scene_free(&sc);
    CHECK(load("objects:\n  - model: {shape: sphere, radius: 3}\n    fit: {size_mm: 9}\n", &sc));
    bounds_of(&sc.objects[0].model, &lo, &hi);
    CHECK_NEAR(fmax(hi.x - lo.x, fmax(hi.y - lo.y, hi.z - lo.z)), 9, 1e-12);
    CHECK_NEAR(0.5 * (lo.y + hi.y), 0, 1e-12);
    /* normals follow: still unit and outward */
    const sp_mesh *m = &sc.objects[0].model;
    double worst = 0;
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 p = m->vert[v], n = m->vnormal[v];
        double l = sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
        worst = fmax(worst, fabs((p.x * n.x + p.y * n.y + p.z * n.z) / l - 1));
    }
    CHECK(worst < 0.01);
    sp_scene_free(&sc);
}

static void expect_error(const char *text, const char *where, const char *want)
{
    sp_scene sc;
    sp_test_write("fit_scene.yaml", text);
    int ok = sp_scene_load(&ctx, "fit_scene.yaml", &sc) == SP_OK;
    CHECK_MSG(!ok, "accepted: %s", text);
    if (ok) {
        sp_scene_free(&sc);
        return;
    }
    char loc[64];
    snprintf(loc, sizeof loc, "fit_scene.yaml:%s:", where);
    CHECK_MSG(strstr(ctx.error, loc) && strstr(ctx.error, want), "want %s ... %s in: %s", loc,
              want, ctx.error);
}

TEST(errors)
{
    const char *o = "objects:\n  - model: {shape: cube}\n";
    char t[256];
    snprintf(t, sizeof t, "%s    fit: {size: 20}\n", o);
    expect_error(t, "3:11", "did you mean 'size_mm'?");
    snprintf(t, sizeof t, "%s    fit: {centre: [0, 0, 0]}\n", o);
    expect_error(t, "3:11", "did you mean 'center'?");
    snprintf(t, sizeof t, "%s    fit: {size_mm: -2}\n", o);
    expect_error(t, "3:20", "must be positive");
    snprintf(t, sizeof t, "%s    fit: {center: [0, 0]}\n", o);
    expect_error(t, "3:20", "list of 3 numbers");
    snprintf(t, sizeof t, "%s    fit: 20\n", o);
    expect_error(t, "3:10", "must be a mapping");
    snprintf(t, sizeof t, "%s    up: Z\n", o);
    expect_error(t, "3:9", "did you mean 'z'?");
    snprintf(t, sizeof t, "%s    up: '+z'\n", o);
    expect_error(t, "3:10", "did you mean 'z'?"); /* inside the quotes */
    snprintf(t, sizeof t, "%s    up: w\n", o);
    expect_error(t, "3:9", "unknown up axis 'w'");
    snprintf(t, sizeof t, "%s    up_axis: z\n", o);
    expect_error(t, "3:5", "did you mean 'up'?");
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(up_axes);
    RUN(fit_size_and_center_then_transform);
    RUN(errors);
    return sp_test_summary();
}
