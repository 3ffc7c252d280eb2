/* test_models_real.c -- model files as users have them, from Debian's
 * glmark2-data (/usr/share/glmark2/models) and assimp-testmodels
 * (/usr/share/assimp/models; scripts/install-deps.sh installs both).
 * Skipped (exit 77) when neither is installed; a part whose package is
 * missing says so and is skipped. */
#include "harness.h"
#include "scanplane.h"

#include <unistd.h>

static sp_context ctx;
static const char *GLMARK = "/usr/share/glmark2/models";
static const char *ASSIMP = "/usr/share/assimp/models";
static int have_glmark, have_assimp;

static const char *model(char *buf, size_t n, const char *dir, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
    return buf;
}

TEST(cube_3ds_is_six_quads)
{
    if (!have_glmark) {
        printf("  skip: %s missing (glmark2-data)\n", GLMARK);
        return;
    }
    char p[512];
    sp_mesh m;
    CHECK_MSG(sp_mesh_load_file(&ctx, model(p, sizeof p, GLMARK, "cube.3ds"), &m) == SP_OK,
              "%s", ctx.error);
    CHECK_MSG(m.nverts == 8 && m.npolys == 6, "%d vertices, %d polygons", m.nverts, m.npolys);
    for (int q = 0; q < m.npolys; q++) {
        CHECK(m.poly_count[q] == 4);
        /* each face of the 2 mm cube has area 4 and an axis normal */
        CHECK_NEAR(sp_mesh_polygon_area(&m, q), 4.0, 1e-5);
        sp_vec3 n = m.pnormal[q];
        CHECK_NEAR(fabs(n.x) + fabs(n.y) + fabs(n.z), 1.0, 1e-5);
    }
    sp_mesh_free(&m);
}

/* Wuson (assimp's test model) as PLY with one vertex per corner, STL, OFF
 * and OBJ: welded, all four have the same vertices and polygons. */
TEST(one_model_in_four_formats)
{
    if (!have_assimp) {
        printf("  skip: %s missing (assimp-testmodels)\n", ASSIMP);
        return;
    }
    const char *files[] = {"PLY/Wuson.ply", "STL/Wuson.stl", "OFF/Wuson.off", "OBJ/WusonOBJ.obj"};
    int nv[4] = {0}, np[4] = {0};
    for (int i = 0; i < 4; i++) {
        char p[512];
        sp_mesh m;
        CHECK_MSG(sp_mesh_load_file(&ctx, model(p, sizeof p, ASSIMP, files[i]), &m) == SP_OK,
                  "%s", ctx.error);
        nv[i] = m.nverts;
        np[i] = m.npolys;
        /* shared: a closed triangle mesh has about half as many vertices
         * as triangles (Euler); one vertex per corner would be 3x */
        CHECK_MSG(m.nverts < m.npolys, "%s: %d vertices, %d polygons", files[i], m.nverts,
                  m.npolys);
        sp_mesh_free(&m);
    }
    for (int i = 1; i < 4; i++)
        CHECK_MSG(nv[i] == nv[0] && np[i] == np[0], "%s: %d/%d vs %d/%d", files[i], nv[i],
                  np[i], nv[0], np[0]);
}

/* An STL (one vertex per corner in the file) shades smoothly: every
 * vertex normal is the average of several faces, so neighbouring faces'
 * normals differ from it by less than they differ from each other. */
TEST(stl_shades_smoothly)
{
    if (!have_assimp) {
        printf("  skip: %s missing (assimp-testmodels)\n", ASSIMP);
        return;
    }
    char p[512];
    sp_mesh m;
    CHECK_MSG(sp_mesh_load_file(&ctx, model(p, sizeof p, ASSIMP, "STL/sphereWithHole.stl"), &m) ==
                  SP_OK, "%s", ctx.error);
    int *valence = calloc((size_t)m.nverts, sizeof *valence);
    for (int q = 0; q < m.npolys; q++)
        for (int i = 0; i < m.poly_count[q]; i++)
            valence[m.index[m.poly_start[q] + i]]++;
    int shared = 0;
    for (int v = 0; v < m.nverts; v++)
        shared += valence[v] >= 3;
    CHECK_MSG(shared > m.nverts * 9 / 10, "%d of %d vertices meet 3 or more faces", shared,
              m.nverts);
    /* the vertex normal differs from the face normal at that corner
     * (unwelded they would be equal) */
    double mean = 0;
    int corners = 0;
    for (int q = 0; q < m.npolys; q++)
        for (int i = 0; i < m.poly_count[q]; i++) {
            sp_vec3 a = m.vnormal[m.index[m.poly_start[q] + i]], b = m.pnormal[q];
            double c = a.x * b.x + a.y * b.y + a.z * b.z;
            mean += acos(c > 1 ? 1 : c);
            corners++;
        }
    mean /= corners;
    CHECK_MSG(mean > 0.02, "mean corner angle %.4f rad", mean);
    free(valence);
    sp_mesh_free(&m);
}

/* Load `name` with `up: UP` and return the extents and the area-weighted
 * height of its faces, as a fraction of the y extent (0 bottom, 1 top). */
static int load_up(const char *name, const char *up, sp_vec3 *ext, double *rel_height)
{
    char text[512];
    snprintf(text, sizeof text, "objects:\n  - model: %s/%s\n    up: '%s'\n", GLMARK, name, up);
    sp_test_write("real_up.yaml", text);
    sp_scene sc;
    if (sp_scene_load(&ctx, "real_up.yaml", &sc) != SP_OK) {
        fprintf(stderr, "%s\n", ctx.error);
        return 0;
    }
    const sp_mesh *m = &sc.objects[0].model;
    sp_vec3 lo, hi;
    sp_mesh_bounds(m, &lo, &hi);
    *ext = (sp_vec3){hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
    double sum = 0, area = 0;
    for (int p = 0; p < m->npolys; p++) {
        double a = sp_mesh_polygon_area(m, p), y = 0;
        for (int k = 0; k < m->poly_count[p]; k++)
            y += m->vert[m->index[m->poly_start[p] + k]].y;
        sum += a * y / m->poly_count[p];
        area += a;
    }
    *rel_height = (sum / area - lo.y) / (hi.y - lo.y);
    sp_scene_free(&sc);
    return 1;
}

/* glmark2's horse and cat were modelled y-up; Assimp's 3DS reader turns
 * 3DS files from the format's z-up convention to y-up, which lays them on
 * their backs (their height along -z, the thinnest extent along y).
 * `up: -z` stands them up: the height is vertical and the cat, lying on
 * its belly, has most of its surface in its lower half (a regression
 * check on real data, seen in the preview; docs/scene.md). */
TEST(horse_and_cat_stand_up)
{
    if (!have_glmark) {
        printf("  skip: %s missing (glmark2-data)\n", GLMARK);
        return;
    }
    const char *names[] = {"horse.3ds", "cat.3ds"};
    for (int i = 0; i < 2; i++) {
        sp_vec3 e0, e1, e2;
        double h0, h1, h2;
        if (!load_up(names[i], "y", &e0, &h0) || !load_up(names[i], "-z", &e1, &h1) ||
            !load_up(names[i], "z", &e2, &h2)) {
            CHECK_MSG(0, "%s did not load", names[i]);
            continue;
        }
        CHECK_MSG(e0.y < e0.x && e0.y < e0.z, "%s: y extent %g is not the thinnest (lying)",
                  names[i], e0.y);
        CHECK_NEAR(e1.y, e0.z, 1e-9); /* the height is now vertical */
        CHECK_NEAR(e1.z, e0.y, 1e-9);
        CHECK_NEAR(e1.x, e0.x, 1e-9);
        CHECK_NEAR(h1 + h2, 1.0, 1e-9); /* z and -z: upside down of each other */
        if (i == 1)
            CHECK_MSG(h1 < 0.45, "cat upright: surface height %.3f of its y extent", h1);
    }
}

/* The examples that use these packages load, and every object of theirs
 * lies wholly inside the imaged volume. */
TEST(examples_inside_the_volume)
{
    if (!have_glmark) {
        printf("  skip: %s missing (glmark2-data)\n", GLMARK);
        return;
    }
    const char *names[] = {"horse_and_cat.yaml", "bunny_points.yaml"};
    for (int i = 0; i < 2; i++) {
        char rel[256], path[1024];
        snprintf(rel, sizeof rel, "examples/%s", names[i]);
        sp_test_path(path, sizeof path, "SP_SOURCE_DIR", rel);
        sp_scene sc;
        if (sp_scene_load(&ctx, path, &sc) != SP_OK) {
            CHECK_MSG(0, "%s: %s", names[i], ctx.error);
            continue;
        }
        sp_volume v;
        sp_volume_make(&sc.display, -HUGE_VAL, 0, -HUGE_VAL, HUGE_VAL, &v);
        sp_object_report r[4];
        CHECK(sc.nobjects <= 4 && sp_scene_report(&ctx, &sc, &sc.display, 0, &v, r) == SP_OK);
        for (int o = 0; o < sc.nobjects && o < 4; o++)
            CHECK_MSG(r[o].points > 0 && r[o].where[SP_VOL_INSIDE] == r[o].points,
                      "%s: object %d: %zu of %zu inside", names[i], o, r[o].where[SP_VOL_INSIDE],
                      r[o].points);
        sp_scene_free(&sc);
    }
}

/* assimp-testmodels' point clouds: as meshes they say what they are (not
 * Assimp's "Validation failed: Mesh contains no faces"); as
 * `representation: points` they load with their colours. */
TEST(real_point_clouds)
{
    if (!have_assimp) {
        printf("  skip: %s missing (assimp-testmodels)\n", ASSIMP);
        return;
    }
    const char *files[] = {"PLY/points.ply", "OBJ/point_cloud.obj", "OBJ/testpoints.obj"};
    const int counts[] = {4, 3, 8};
    for (int i = 0; i < 3; i++) {
        char text[512], want[64];
        snprintf(text, sizeof text, "objects:\n  - model: %s/%s\n", ASSIMP, files[i]);
        sp_test_write("real_pc.yaml", text);
        sp_scene sc;
        CHECK(sp_scene_load(&ctx, "real_pc.yaml", &sc) != SP_OK);
        snprintf(want, sizeof want, "a point cloud (%d points, no faces)", counts[i]);
        CHECK_MSG(strstr(ctx.error, want) && strstr(ctx.error, "representation: points") &&
                      !strstr(ctx.error, "Validation"), "%s", ctx.error);
        snprintf(text, sizeof text, "objects:\n  - model: %s/%s\n    representation: points\n",
                 ASSIMP, files[i]);
        sp_test_write("real_pc.yaml", text);
        if (sp_scene_load(&ctx, "real_pc.yaml", &sc) != SP_OK) {
            CHECK_MSG(0, "%s", ctx.error);
            continue;
        }
        CHECK(sc.objects[0].model.nverts == counts[i]);
        if (i == 0) { /* white, magenta, yellow, cyan: luminance sqrt'd */
            const double *a = sc.objects[0].point_amp;
            CHECK(a != NULL);
            if (a) {
                CHECK_NEAR(a[0], 1.0, 1e-12);
                CHECK_NEAR(a[1], sqrt(0.2126 + 0.0722), 1e-12);
                CHECK_NEAR(a[2], sqrt(0.2126 + 0.7152), 1e-12);
                CHECK_NEAR(a[3], sqrt(0.7152 + 0.0722), 1e-12);
            }
        }
        sp_scene_free(&sc);
    }
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    have_glmark = access(GLMARK, R_OK) == 0;
    have_assimp = access(ASSIMP, R_OK) == 0;
    if (!have_glmark && !have_assimp) {
        printf("skip: neither %s (glmark2-data) nor %s (assimp-testmodels)\n", GLMARK, ASSIMP);
        return 77;
    }
    RUN(cube_3ds_is_six_quads);
    RUN(one_model_in_four_formats);
    RUN(stl_shades_smoothly);
    RUN(horse_and_cat_stand_up);
    RUN(examples_inside_the_volume);
    RUN(real_point_clouds);
    return sp_test_summary();
}
