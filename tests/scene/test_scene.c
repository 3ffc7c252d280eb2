/* test_scene.c -- scene stage: transform order, normals against analytic
 * ones, coplanar merge, shapes' orientation and volume, animation, the
 * default scene, and located errors for bad scene files. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

static double dist3(sp_vec3 a, sp_vec3 b)
{
    return sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

static double angle_between(sp_vec3 a, sp_vec3 b)
{
    double d = a.x * b.x + a.y * b.y + a.z * b.z;
    double la = sqrt(a.x * a.x + a.y * a.y + a.z * a.z), lb = sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
    double c = d / (la * lb);
    return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}

/* Enclosed volume by the divergence theorem over a fan of each polygon:
 * V = sum (1/6) v0 . (v_i x v_{i+1}); positive when normals point out. */
static double mesh_volume(const sp_mesh *m)
{
    double v = 0;
    for (int p = 0; p < m->npolys; p++) {
        const int *ix = m->index + m->poly_start[p];
        sp_vec3 a = m->vert[ix[0]];
        for (int i = 1; i + 1 < m->poly_count[p]; i++) {
            sp_vec3 b = m->vert[ix[i]], c = m->vert[ix[i + 1]];
            v += (a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) +
                  a.z * (b.x * c.y - b.y * c.x)) / 6.0;
        }
    }
    return v;
}

TEST(transform_order)
{
    /* scale 2 then translate +1 x: (1,1,1) -> (2,2,2) -> (3,2,2);
     * translate then scale: (2,1,1) -> (4,2,2). */
    sp_xstep st[2] = {{SP_XS_SCALE, {2, 2, 2}, 0, 0}, {SP_XS_TRANSLATE, {1, 0, 0}, 0, 0}};
    sp_xform t;
    sp_xform_steps(st, 2, &t);
    sp_vec3 p = sp_xform_point(&t, (sp_vec3){1, 1, 1});
    CHECK(dist3(p, (sp_vec3){3, 2, 2}) < 1e-12);
    sp_xstep rs[2] = {st[1], st[0]};
    sp_xform_steps(rs, 2, &t);
    p = sp_xform_point(&t, (sp_vec3){1, 1, 1});
    CHECK(dist3(p, (sp_vec3){4, 2, 2}) < 1e-12);
    /* Right-hand rule: 90 deg about z takes +x to +y; about x takes +y to
     * +z; about y takes +z to +x. */
    sp_xstep rz = {SP_XS_ROTATE, {0, 0, 0}, 'z', 90};
    sp_xform_steps(&rz, 1, &t);
    CHECK(dist3(sp_xform_point(&t, (sp_vec3){1, 0, 0}), (sp_vec3){0, 1, 0}) < 1e-12);
    sp_xstep rx = {SP_XS_ROTATE, {0, 0, 0}, 'x', 90};
    sp_xform_steps(&rx, 1, &t);
    CHECK(dist3(sp_xform_point(&t, (sp_vec3){0, 1, 0}), (sp_vec3){0, 0, 1}) < 1e-12);
    sp_xstep ry = {SP_XS_ROTATE, {0, 0, 0}, 'y', 90};
    sp_xform_steps(&ry, 1, &t);
    CHECK(dist3(sp_xform_point(&t, (sp_vec3){0, 0, 1}), (sp_vec3){1, 0, 0}) < 1e-12);
    /* About a centre c: c stays, c + (1,0,0) goes to c + (0,1,0) for z. */
    sp_xstep rc = {SP_XS_ROTATE, {2, 3, -4}, 'z', 90};
    sp_xform_steps(&rc, 1, &t);
    CHECK(dist3(sp_xform_point(&t, (sp_vec3){2, 3, -4}), (sp_vec3){2, 3, -4}) < 1e-12);
    CHECK(dist3(sp_xform_point(&t, (sp_vec3){3, 3, -4}), (sp_vec3){2, 4, -4}) < 1e-12);
}

TEST(transform_order_in_file)
{
    sp_test_write("sc_order.yaml",
                  "display: {samples: 2048}\n"
                  "objects:\n"
                  "  - model: {shape: mesh, vertices: [[1,1,1],[2,1,1],[1,2,1]], faces: [[0,1,2]]}\n"
                  "    transform: [{scale: 2}, {translate: [1, 0, -10]}]\n"
                  "  - model: {shape: mesh, vertices: [[1,1,1],[2,1,1],[1,2,1]], faces: [[0,1,2]]}\n"
                  "    transform: [{translate: [1, 0, -10]}, {scale: [2, 3, 0.5]}]\n");
    sp_scene sc;
    CHECK_MSG(sp_scene_load(&ctx, "sc_order.yaml", &sc) == SP_OK, "%s", ctx.error);
    if (sc.nobjects != 2)
        return;
    CHECK(sc.display.samples == 2048);
    sp_mesh m;
    CHECK(sp_scene_object_mesh(&ctx, &sc, 0, 0, &m) == SP_OK);
    CHECK(dist3(m.vert[0], (sp_vec3){3, 2, -8}) < 1e-12);
    CHECK(dist3(m.vert[2], (sp_vec3){3, 4, -8}) < 1e-12);
    sp_mesh_free(&m);
    CHECK(sp_scene_object_mesh(&ctx, &sc, 1, 0, &m) == SP_OK);
    CHECK(dist3(m.vert[0], (sp_vec3){4, 3, -4.5}) < 1e-12);
    CHECK(dist3(m.vert[1], (sp_vec3){6, 3, -4.5}) < 1e-12);
    sp_mesh_free(&m);
    sp_scene_free(&sc);
}

/* Largest angle between a vertex normal and the analytic normal. */
static double sphere_normal_error(int segs, int rings)
{
    sp_mesh m;
    if (sp_mesh_sphere(&ctx, 3.0, segs, rings, &m))
        return 1e9;
    double worst = 0;
    for (int v = 0; v < m.nverts; v++)
        worst = fmax(worst, angle_between(m.vnormal[v], m.vert[v]));
    /* Polygon normals: along the centroid direction for these symmetric
     * trapezoids and triangles. */
    for (int p = 0; p < m.npolys; p++) {
        sp_vec3 c = {0, 0, 0};
        const int *ix = m.index + m.poly_start[p];
        for (int i = 0; i < m.poly_count[p]; i++) {
            c.x += m.vert[ix[i]].x;
            c.y += m.vert[ix[i]].y;
            c.z += m.vert[ix[i]].z;
        }
        if (angle_between(m.pnormal[p], c) > M_PI / 2)
            worst = 1e9; /* pointing inward */
    }
    sp_mesh_free(&m);
    return worst;
}

TEST(sphere_normals)
{
    double e8 = sphere_normal_error(8, 6), e16 = sphere_normal_error(16, 12),
           e32 = sphere_normal_error(32, 24), e64 = sphere_normal_error(64, 48);
    printf("  sphere vertex-normal error (rad): %.3g %.3g %.3g %.3g\n", e8, e16, e32, e64);
    CHECK(e8 < 0.25);
    CHECK(e16 < 0.6 * e8 && e32 < 0.6 * e16 && e64 < 0.6 * e32);
    CHECK(e64 < 2.0 / 64);
}

static double torus_normal_error(int segs, int sides)
{
    const double R = 8, a = 3;
    sp_mesh m;
    if (sp_mesh_torus(&ctx, R, a, segs, sides, &m))
        return 1e9;
    double worst = 0;
    for (int v = 0; v < m.nverts; v++) {
        sp_vec3 p = m.vert[v];
        /* Analytic: from the nearest point of the ring circle radius R in
         * the xz plane, (cos t cos phi, sin t, cos t sin phi). */
        double rho = sqrt(p.x * p.x + p.z * p.z);
        sp_vec3 c = {R * p.x / rho, 0, R * p.z / rho};
        sp_vec3 n = {p.x - c.x, p.y - c.y, p.z - c.z};
        worst = fmax(worst, angle_between(m.vnormal[v], n));
    }
    sp_mesh_free(&m);
    return worst;
}

TEST(torus_normals)
{
    double e1 = torus_normal_error(12, 8), e2 = torus_normal_error(24, 16),
           e3 = torus_normal_error(48, 32);
    printf("  torus vertex-normal error (rad): %.3g %.3g %.3g\n", e1, e2, e3);
    CHECK(e1 < 0.3);
    CHECK(e2 < 0.6 * e1 && e3 < 0.6 * e2);
    CHECK(e3 < 0.02);
}

TEST(shapes_closed_and_outward)
{
    sp_mesh m;
    CHECK(sp_mesh_box(&ctx, 2, 3, 4, &m) == SP_OK);
    CHECK(m.npolys == 6 && m.nverts == 8);
    for (int p = 0; p < m.npolys; p++)
        CHECK(m.poly_count[p] == 4);
    CHECK_NEAR(mesh_volume(&m), 24.0, 1e-12);
    sp_mesh_free(&m);

    /* Sphere volume -> 4/3 pi r^3 from below as the mesh refines. */
    CHECK(sp_mesh_sphere(&ctx, 2.0, 128, 64, &m) == SP_OK);
    double vs = 4.0 / 3.0 * M_PI * 8.0;
    CHECK(mesh_volume(&m) < vs && mesh_volume(&m) > 0.998 * vs);
    CHECK(m.npolys == 128 * 64);
    sp_mesh_free(&m);

    /* Torus volume 2 pi^2 R a^2. */
    CHECK(sp_mesh_torus(&ctx, 8, 3, 128, 64, &m) == SP_OK);
    double vt = 2 * M_PI * M_PI * 8 * 9;
    CHECK(fabs(mesh_volume(&m) - vt) < 0.003 * vt);
    sp_mesh_free(&m);

    /* Cylinder: side quads plus two n-gon caps (merged flat fans). */
    CHECK(sp_mesh_cylinder(&ctx, 2, 5, 20, 1, &m) == SP_OK);
    CHECK(m.npolys == 22);
    int ngons = 0;
    for (int p = 0; p < m.npolys; p++)
        ngons += m.poly_count[p] == 20;
    CHECK(ngons == 2);
    double vc = 20 * 0.5 * 4 * sin(2 * M_PI / 20) * 5; /* prism of a 20-gon */
    CHECK_NEAR(mesh_volume(&m), vc, 1e-9);
    sp_mesh_free(&m);

    /* Plate faces +z. */
    CHECK(sp_mesh_plate(&ctx, 6, 4, &m) == SP_OK);
    CHECK(m.npolys == 1 && m.pnormal[0].z > 0.999999);
    CHECK_NEAR(sp_mesh_polygon_area(&m, 0), 24.0, 1e-12);
    sp_mesh_free(&m);
}

TEST(coplanar_merge_triangulated_cube)
{
    /* A unit-2 cube as 12 triangles, split along different diagonals. */
    sp_test_write("sc_tricube.obj",
                  "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n"
                  "v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                  "f 1 4 3\nf 1 3 2\n"  /* z = -1 */
                  "f 5 6 7\nf 5 7 8\n"  /* z = +1 */
                  "f 1 2 6\nf 1 6 5\n"  /* y = -1 */
                  "f 4 8 7\nf 4 7 3\n"  /* y = +1 */
                  "f 1 5 8\nf 1 8 4\n"  /* x = -1 */
                  "f 2 3 7\nf 2 7 6\n"); /* x = +1 */
    sp_mesh m;
    CHECK_MSG(sp_mesh_load_file(&ctx, "sc_tricube.obj", &m) == SP_OK, "%s", ctx.error);
    CHECK(m.nverts == 8);
    CHECK(m.npolys == 6);
    for (int p = 0; p < m.npolys; p++) {
        CHECK(m.poly_count[p] == 4);
        CHECK_NEAR(sp_mesh_polygon_area(&m, p), 4.0, 1e-9);
        double ax = fabs(m.pnormal[p].x) + fabs(m.pnormal[p].y) + fabs(m.pnormal[p].z);
        CHECK_NEAR(ax, 1.0, 1e-9); /* axis-aligned unit normal */
    }
    CHECK_NEAR(mesh_volume(&m), 8.0, 1e-9);
    /* Vertex normals of a cube corner: (+-1, +-1, +-1)/sqrt 3. */
    for (int v = 0; v < m.nverts; v++)
        CHECK(angle_between(m.vnormal[v], m.vert[v]) < 1e-9);
    sp_mesh_free(&m);
    /* The same through STL (unshared vertices, welded on import): a 2 x 3
     * x 4 box written as 12 triangles comes back as 6 quads. */
    sp_mesh box;
    CHECK(sp_mesh_box(&ctx, 2, 3, 4, &box) == SP_OK);
    FILE *f = fopen("sc_box.stl", "wb");
    if (f) {
        fprintf(f, "solid box\n");
        for (int p = 0; p < box.npolys; p++) {
            const int *ix = box.index + box.poly_start[p];
            for (int t = 1; t <= 2; t++) {
                int tri[3] = {ix[0], ix[t], ix[t + 1]};
                fprintf(f, "facet normal 0 0 0\nouter loop\n");
                for (int k = 0; k < 3; k++)
                    fprintf(f, "vertex %.17g %.17g %.17g\n", box.vert[tri[k]].x,
                            box.vert[tri[k]].y, box.vert[tri[k]].z);
                fprintf(f, "endloop\nendfacet\n");
            }
        }
        fprintf(f, "endsolid box\n");
        fclose(f);
    }
    sp_mesh_free(&box);
    CHECK_MSG(sp_mesh_load_file(&ctx, "sc_box.stl", &m) == SP_OK, "%s", ctx.error);
    CHECK(m.nverts == 8 && m.npolys == 6);
    CHECK_NEAR(mesh_volume(&m), 24.0, 1e-9);
    sp_mesh_free(&m);
    /* A quad-faced OBJ keeps its quads (no triangulation). */
    sp_test_write("sc_quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    CHECK(sp_mesh_load_file(&ctx, "sc_quad.obj", &m) == SP_OK);
    CHECK(m.npolys == 1 && m.poly_count[0] == 4);
    sp_mesh_free(&m);
}

TEST(merge_leaves_curved_surfaces)
{
    sp_mesh m;
    CHECK(sp_mesh_sphere(&ctx, 1, 16, 8, &m) == SP_OK);
    int n = m.npolys;
    CHECK(sp_mesh_merge_coplanar(&ctx, &m, 1e-9) == SP_OK);
    CHECK(m.npolys == n);
    sp_mesh_free(&m);
    /* An L of three coplanar unit squares: the two that form a convex
     * rectangle may merge, but never all three (not convex). */
    double xyz[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0, 0, 2, 0, 1, 2, 0};
    int counts[3] = {4, 4, 4}, idx[12] = {0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 7, 6};
    CHECK(sp_mesh_from_arrays(&ctx, xyz, 8, counts, 3, idx, &m) == SP_OK);
    CHECK(sp_mesh_merge_coplanar(&ctx, &m, 1e-9) == SP_OK);
    CHECK(m.npolys == 3); /* collinear corners are refused: stays three */
    sp_mesh_free(&m);
}

TEST(animation_applies_increment_n_times)
{
    sp_test_write("sc_anim.yaml",
                  "animation: {frames: 10}\n"
                  "objects:\n"
                  "  - name: pin\n"
                  "    model: {shape: mesh, vertices: [[1,0,0],[2,0,0],[1,1,0]], faces: [[0,1,2]]}\n"
                  "    transform: [{translate: [0, 0, -20]}]\n"
                  "    animate:\n"
                  "      - rotate: {axis: y, deg: 7, about: [0, 0, -25]}\n"
                  "      - translate: [0, 0.5, 0]\n");
    sp_scene sc;
    CHECK_MSG(sp_scene_load(&ctx, "sc_anim.yaml", &sc) == SP_OK, "%s", ctx.error);
    if (sc.nobjects != 1)
        return;
    CHECK(sc.frames == 10 && !strcmp(sc.objects[0].name, "pin"));
    for (int f = 0; f < 10; f += 3) {
        sp_mesh m;
        CHECK(sp_scene_object_mesh(&ctx, &sc, 0, f, &m) == SP_OK);
        /* Hand iteration: point (1, 0, -20); per frame rotate 7 deg about
         * y through (0, 0, -25), then lift 0.5. */
        double x = 1, y = 0, z = -20;
        for (int k = 0; k < f; k++) {
            double a = 7 * M_PI / 180, dx = x, dz = z + 25;
            x = dx * cos(a) + dz * sin(a);
            z = -dx * sin(a) + dz * cos(a) - 25;
            y += 0.5;
        }
        CHECK_MSG(dist3(m.vert[0], (sp_vec3){x, y, z}) < 1e-10, "frame %d", f);
        sp_mesh_free(&m);
    }
    sp_mesh m;
    CHECK(sp_scene_object_mesh(&ctx, &sc, 0, 10, &m) == SP_ERR_RANGE);
    sp_scene_free(&sc);
}

TEST(default_scene_fits_display)
{
    sp_scene sc;
    CHECK(sp_scene_default(&ctx, &sc) == SP_OK);
    CHECK(sc.nobjects == 3 && sc.frames > 1);
    double xl, xh, ytop = sp_display_scanplane_y(&sc.display, 0);
    sp_display_extent(&sc.display, &xl, &xh);
    for (int f = 0; f < sc.frames; f++)
        for (int o = 0; o < sc.nobjects; o++) {
            sp_mesh m;
            CHECK(sp_scene_object_mesh(&ctx, &sc, o, f, &m) == SP_OK);
            CHECK(m.npolys == 6);
            for (int v = 0; v < m.nverts; v++) {
                CHECK(m.vert[v].x > xl && m.vert[v].x < xh);
                CHECK(fabs(m.vert[v].y) < ytop);
                CHECK(m.vert[v].z < -10 && m.vert[v].z > -60);
            }
            CHECK_NEAR(mesh_volume(&m), 512.0, 1e-9);
            sp_mesh_free(&m);
        }
    sp_scene_free(&sc);
    sp_scene_free(NULL);
}

TEST(mirror_keeps_outward_normals)
{
    sp_test_write("sc_mirror.yaml",
                  "objects:\n  - model: {shape: cube, size: 2}\n"
                  "    transform: [{scale: [-1, 1, 1]}, {translate: [3, 2, -30]}]\n");
    sp_scene sc;
    CHECK_MSG(sp_scene_load(&ctx, "sc_mirror.yaml", &sc) == SP_OK, "%s", ctx.error);
    sp_mesh m;
    CHECK(sp_scene_object_mesh(&ctx, &sc, 0, 0, &m) == SP_OK);
    CHECK_NEAR(mesh_volume(&m), 8.0, 1e-9);
    sp_mesh_free(&m);
    sp_scene_free(&sc);
}

TEST(examples_load)
{
    const char *names[] = {"tumbling_cubes.yaml", "champagne_glass.yaml", "torus.yaml",
                           "density_test.yaml", "bunny.yaml"};
    for (int i = 0; i < 5; i++) {
        char path[1024], rel[256];
        snprintf(rel, sizeof rel, "examples/%s", names[i]);
        sp_test_path(path, sizeof path, "SP_SOURCE_DIR", rel);
        sp_scene sc;
        sp_status s = sp_scene_load(&ctx, path, &sc);
        CHECK_MSG(s == SP_OK, "%s: %s", names[i], ctx.error);
        if (s)
            continue;
        CHECK(sc.nobjects >= 1);
        for (int o = 0; o < sc.nobjects; o++) {
            sp_mesh m;
            CHECK(sp_scene_object_mesh(&ctx, &sc, o, sc.frames - 1, &m) == SP_OK);
            for (int v = 0; v < m.nverts; v++)
                if (!(m.vert[v].z < 0)) {
                    CHECK_MSG(0, "%s: object %d vertex %d at z = %g", names[i], o, v,
                              m.vert[v].z);
                    break;
                }
            sp_mesh_free(&m);
        }
        sp_scene_free(&sc);
    }
}

TEST(tumbling_cubes_example_matches_default)
{
    char path[1024];
    sp_test_path(path, sizeof path, "SP_SOURCE_DIR", "examples/tumbling_cubes.yaml");
    sp_scene a, b;
    if (sp_scene_load(&ctx, path, &a) != SP_OK) {
        CHECK_MSG(0, "%s", ctx.error);
        return;
    }
    CHECK(sp_scene_default(&ctx, &b) == SP_OK);
    CHECK(a.nobjects == b.nobjects && a.frames == b.frames);
    for (int o = 0; o < a.nobjects && o < b.nobjects; o++) {
        sp_mesh ma, mb;
        CHECK(sp_scene_object_mesh(&ctx, &a, o, 5, &ma) == SP_OK);
        CHECK(sp_scene_object_mesh(&ctx, &b, o, 5, &mb) == SP_OK);
        double worst = 0;
        for (int v = 0; v < ma.nverts && v < mb.nverts; v++)
            worst = fmax(worst, dist3(ma.vert[v], mb.vert[v]));
        CHECK(worst < 1e-9);
        sp_mesh_free(&ma);
        sp_mesh_free(&mb);
    }
    sp_scene_free(&a);
    sp_scene_free(&b);
}

TEST(json_display_file_and_formats)
{
    /* JSON is YAML: the same keys parse. */
    sp_test_write("sc_disp_only.yaml", "display: {samples: 1024, pitch_mm: 0.002}\n");
    sp_test_write("sc_json.json",
                  "{\"display_file\": \"sc_disp_only.yaml\", \"animation\": {\"frames\": 2},\n"
                  " \"lights\": [{\"ambient\": 0.5}, {\"point\": {\"position\": [1, 2, 3]}}],\n"
                  " \"view\": {\"width\": 64, \"height\": 32, \"shading\": \"flat\"},\n"
                  " \"objects\": [{\"model\": {\"shape\": \"sphere\", \"radius\": 2},\n"
                  "               \"representation\": \"microfacet\",\n"
                  "               \"transform\": [{\"translate\": [0, 0, -20]}]}]}\n");
    sp_scene sc;
    CHECK_MSG(sp_scene_load(&ctx, "sc_json.json", &sc) == SP_OK, "%s", ctx.error);
    if (sc.nobjects == 1) {
        CHECK(sc.display.samples == 1024 && sc.frames == 2);
        CHECK(sc.nlights == 1 && sc.lights[0].kind == SP_LIGHT_POINT);
        CHECK_NEAR(sc.ambient, 0.5, 0);
        CHECK(sc.view.width == 64 && !sc.view.smooth);
        CHECK(sc.objects[0].representation == SP_REPR_MICROFACET);
        sp_scene_free(&sc);
    }
    /* OFF and PLY quads stay quads; normals are ours (outward). */
    sp_test_write("sc_cube.off",
                  "OFF\n8 6 0\n-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n1 1 1\n-1 1 1\n"
                  "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n");
    sp_mesh m;
    CHECK_MSG(sp_mesh_load_file(&ctx, "sc_cube.off", &m) == SP_OK, "%s", ctx.error);
    CHECK(m.npolys == 6);
    for (int p = 0; p < m.npolys; p++)
        CHECK(m.poly_count[p] == 4);
    CHECK_NEAR(mesh_volume(&m), 8.0, 1e-9);
    for (int v = 0; v < m.nverts; v++)
        CHECK(angle_between(m.vnormal[v], m.vert[v]) < 1e-9);
    sp_mesh_free(&m);
}

/* Load text as a scene; expect failure with `where` and `what` in the
 * message. */
static void expect_error(const char *file, const char *text, const char *where,
                         const char *what)
{
    sp_scene sc;
    sp_test_write(file, text);
    sp_status s = sp_scene_load(&ctx, file, &sc);
    CHECK_MSG(s != SP_OK, "%s loaded", file);
    CHECK_MSG(strstr(ctx.error, where) && strstr(ctx.error, what),
              "%s: expected '%s' and '%s' in: %s", file, where, what, ctx.error);
    if (s == SP_OK)
        sp_scene_free(&sc);
}

TEST(bad_inputs_are_located)
{
    expect_error("sc_syntax.yaml", "objects:\n  - model: {shape: cube\n", "sc_syntax.yaml:", "syntax");
    expect_error("sc_unknown.yaml", "objects:\n  - model: {shape: cube}\n    colour: red\n",
                 "sc_unknown.yaml:3:5", "colour");
    expect_error("sc_unknown2.yaml", "objects: []\nlight: []\n", "sc_unknown2.yaml:2:1", "light");
    expect_error("sc_unknown3.yaml", "objects:\n  - model: {shape: cube, radius: 2}\n",
                 "sc_unknown3.yaml:2:26", "radius");
    expect_error("sc_type.yaml", "objects:\n  - model: {shape: cube, size: big}\n",
                 "sc_type.yaml:2:32", "size");
    expect_error("sc_type2.yaml", "objects:\n  - model: {shape: cube}\n    transform: {scale: 2}\n",
                 "sc_type2.yaml:3:17", "list");
    expect_error("sc_missing.yaml", "objects:\n  - model: no_such_model.obj\n",
                 "sc_missing.yaml:2:12", "no_such_model.obj");
    expect_error("sc_degen.yaml",
                 "objects:\n  - model:\n      shape: mesh\n      vertices: [[0,0,0],[1,0,0],[2,0,0],[0,1,0]]\n"
                 "      faces: [[0,1,3], [0,1,2]]\n",
                 "sc_degen.yaml:5:25", "degenerate");
    /* a repeated vertex (zero-length edge) is degenerate even with area */
    expect_error("sc_repeat.yaml",
                 "objects:\n  - model:\n      shape: mesh\n      vertices: [[0,0,0],[1,0,0],[0,1,0]]\n"
                 "      faces: [[0,1,2], [0,1,1,2]]\n",
                 "sc_repeat.yaml:5:25", "degenerate");
    expect_error("sc_two.yaml",
                 "objects:\n  - model:\n      shape: mesh\n      vertices: [[0,0,0],[1,0,0],[2,0,0]]\n"
                 "      faces: [[0,1]]\n",
                 "sc_two.yaml:5:16", "at least 3");
    expect_error("sc_index.yaml",
                 "objects:\n  - model:\n      shape: mesh\n      vertices: [[0,0,0],[1,0,0],[0,1,0]]\n"
                 "      faces: [[0,1,7]]\n",
                 "sc_index.yaml:5:20", "vertex index");
    expect_error("sc_nan.yaml",
                 "objects:\n  - model:\n      shape: mesh\n      vertices: [[0,0,0],[1,.nan,0],[0,1,0]]\n"
                 "      faces: [[0,1,2]]\n",
                 "sc_nan.yaml:4:29", "finite");
    expect_error("sc_shape.yaml", "objects:\n  - model: {shape: dodecahedron}\n",
                 "sc_shape.yaml:2:20", "dodecahedron");
    expect_error("sc_axis.yaml",
                 "objects:\n  - model: {shape: cube}\n    transform:\n      - rotate: {axis: w, deg: 3}\n",
                 "sc_axis.yaml:4:24", "axis");
    expect_error("sc_disp.yaml", "display: {samples: 0}\nobjects: []\n", "sc_disp.yaml:", "samples");
    expect_error("sc_noobj.yaml", "view: {width: 10}\n", "sc_noobj.yaml", "objects");
    /* An infinite vertex inside a model file (Assimp reads 'nan' as a number) is named with the scene location. */
    sp_test_write("sc_nan.obj", "v 0 0 0\nv 1 1e400 0\nv 0 1 0\nf 1 2 3\n");
    expect_error("sc_nanobj.yaml", "objects:\n  - model: sc_nan.obj\n", "sc_nanobj.yaml:2:12",
                 "finite");
    expect_error("sc_empty.yaml", "", "sc_empty.yaml", "");
    expect_error("sc_list.yaml", "- 1\n- 2\n", "sc_list.yaml:1:3", "mapping");
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(transform_order);
    RUN(transform_order_in_file);
    RUN(sphere_normals);
    RUN(torus_normals);
    RUN(shapes_closed_and_outward);
    RUN(coplanar_merge_triangulated_cube);
    RUN(merge_leaves_curved_surfaces);
    RUN(animation_applies_increment_n_times);
    RUN(default_scene_fits_display);
    RUN(mirror_keeps_outward_normals);
    RUN(examples_load);
    RUN(tumbling_cubes_example_matches_default);
    RUN(json_display_file_and_formats);
    RUN(bad_inputs_are_located);
    return sp_test_summary();
}
