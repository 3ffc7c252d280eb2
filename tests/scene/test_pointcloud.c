/* test_pointcloud.c -- point clouds as objects (`representation: points`,
 * src/scene/pointcloud.c): the PLY (ascii, both binary byte orders), XYZ
 * and OBJ readers against the values written, the amplitude mapping
 * against its formula evaluated here, the readers' located errors, the
 * message for point clouds loaded as meshes, and the preview's dots. */
#include "harness.h"
#include "scanplane.h"
#include "scene/scene_internal.h"

#include <stdint.h>

static sp_context ctx;

static int load_points(const char *model, sp_scene *sc)
{
    char text[512];
    snprintf(text, sizeof text, "objects:\n  - model: %s\n    representation: points\n", model);
    sp_test_write("pc_scene.yaml", text);
    int ok = sp_scene_load(&ctx, "pc_scene.yaml", sc) == SP_OK;
    if (!ok)
        fprintf(stderr, "%s\n", ctx.error);
    return ok;
}

/* The mapping, written again from docs/scene.md: sRGB decode, Rec. 709
 * luminance, square root. */
static double srgb_lin(double c) { return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4); }
static double amp_of_rgb(double r, double g, double b)
{
    return sqrt(0.2126 * srgb_lin(r) + 0.7152 * srgb_lin(g) + 0.0722 * srgb_lin(b));
}

static const double PTS[4][3] = {{1, 2, -3}, {-4.5, 0.25, 6}, {0, 0, 0}, {7, -8, 9.5}};
static const double INT[4] = {2, 8, 0, 4};
static const int RGB[4][3] = {{255, 0, 0}, {0, 255, 0}, {10, 20, 30}, {128, 128, 128}};

static void check_positions(const sp_scene *sc, const char *what)
{
    const sp_mesh *m = &sc->objects[0].model;
    CHECK_MSG(m->nverts == 4 && m->npolys == 0, "%s: %d points %d polygons", what, m->nverts,
              m->npolys);
    for (int i = 0; i < 4 && i < m->nverts; i++) {
        CHECK_NEAR(m->vert[i].x, PTS[i][0], 1e-6);
        CHECK_NEAR(m->vert[i].y, PTS[i][1], 1e-6);
        CHECK_NEAR(m->vert[i].z, PTS[i][2], 1e-6);
    }
}

TEST(ply_ascii_intensity)
{
    FILE *f = fopen("pc_int.ply", "w");
    fprintf(f, "ply\nformat ascii 1.0\ncomment made here\nelement vertex 4\nproperty float x\n"
               "property float y\nproperty float z\nproperty uchar intensity\n"
               "property float nx\nend_header\n");
    for (int i = 0; i < 4; i++)
        fprintf(f, "%g %g %g %g 0.5\n", PTS[i][0], PTS[i][1], PTS[i][2], INT[i]);
    fclose(f);
    sp_scene sc;
    if (!load_points("pc_int.ply", &sc)) {
        CHECK(0);
        return;
    }
    check_positions(&sc, "ascii ply");
    const double *a = sc.objects[0].point_amp;
    CHECK(a != NULL);
    for (int i = 0; a && i < 4; i++)
        CHECK_NEAR(a[i], sqrt(INT[i] / 8.0), 1e-12); /* I / max, amplitude sqrt(I) */
    CHECK(sc.objects[0].representation == SP_REPR_POINTS);
    sp_scene_free(&sc);
}

static void put(FILE *f, const void *v, int n, int big)
{
    const unsigned char *b = v; /* host little endian (x86, arm64 Linux) */
    for (int i = 0; i < n; i++)
        fputc(b[big ? n - 1 - i : i], f);
}

static void write_binary_ply(const char *path, int big)
{
    FILE *f = fopen(path, "wb");
    /* an element before the vertices (skipped), a list property in the
     * vertices, then faces after them (ignored) */
    fprintf(f, "ply\nformat binary_%s_endian 1.0\nelement camera 1\nproperty double fov\n"
               "property list uchar short tags\nelement vertex 4\nproperty double x\n"
               "property float y\nproperty float z\nproperty list uchar int junk\n"
               "property uchar red\nproperty uchar green\nproperty uchar blue\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n",
            big ? "big" : "little");
    double fov = 45;
    put(f, &fov, 8, big);
    unsigned char two = 2;
    int16_t tags[2] = {7, -7};
    put(f, &two, 1, big);
    put(f, &tags[0], 2, big);
    put(f, &tags[1], 2, big);
    for (int i = 0; i < 4; i++) {
        double x = PTS[i][0];
        float y = (float)PTS[i][1], z = (float)PTS[i][2];
        put(f, &x, 8, big);
        put(f, &y, 4, big);
        put(f, &z, 4, big);
        unsigned char cnt = (unsigned char)i;
        put(f, &cnt, 1, big);
        for (int k = 0; k < i; k++) {
            int32_t j = 1000 + k;
            put(f, &j, 4, big);
        }
        for (int k = 0; k < 3; k++) {
            unsigned char c = (unsigned char)RGB[i][k];
            put(f, &c, 1, big);
        }
    }
    unsigned char three = 3;
    int32_t idx[3] = {0, 1, 2};
    put(f, &three, 1, big);
    for (int k = 0; k < 3; k++)
        put(f, &idx[k], 4, big);
    fclose(f);
}

TEST(ply_binary_colour)
{
    const char *files[] = {"pc_le.ply", "pc_be.ply"};
    for (int big = 0; big < 2; big++) {
        write_binary_ply(files[big], big);
        sp_scene sc;
        if (!load_points(files[big], &sc)) {
            CHECK(0);
            continue;
        }
        check_positions(&sc, files[big]);
        const double *a = sc.objects[0].point_amp;
        CHECK(a != NULL);
        for (int i = 0; a && i < 4; i++)
            CHECK_NEAR(a[i], amp_of_rgb(RGB[i][0] / 255.0, RGB[i][1] / 255.0, RGB[i][2] / 255.0),
                       1e-12);
        sp_scene_free(&sc);
    }
}

TEST(xyz_and_obj)
{
    /* XYZ: commas and blanks, comments, x y z i */
    FILE *f = fopen("pc.xyz", "w");
    fprintf(f, "# a cloud\n");
    for (int i = 0; i < 4; i++)
        fprintf(f, "%g,%g  %g\t%g // point %d\n", PTS[i][0], PTS[i][1], PTS[i][2], INT[i], i);
    fprintf(f, "\n");
    fclose(f);
    sp_scene sc;
    if (load_points("pc.xyz", &sc)) {
        check_positions(&sc, "xyz");
        for (int i = 0; sc.objects[0].point_amp && i < 4; i++)
            CHECK_NEAR(sc.objects[0].point_amp[i], sqrt(INT[i] / 8.0), 1e-12);
        CHECK(sc.objects[0].point_amp != NULL);
        sp_scene_free(&sc);
    } else {
        CHECK(0);
    }
    /* XYZ: x y z only: no amplitude channel */
    f = fopen("pc3.xyz", "w");
    for (int i = 0; i < 4; i++)
        fprintf(f, "%g %g %g\n", PTS[i][0], PTS[i][1], PTS[i][2]);
    fclose(f);
    if (load_points("pc3.xyz", &sc)) {
        check_positions(&sc, "xyz3");
        CHECK(sc.objects[0].point_amp == NULL);
        sp_scene_free(&sc);
    }
    /* OBJ with vertex colours in [0, 1]; faces and normals are ignored */
    f = fopen("pc.obj", "w");
    fprintf(f, "# obj\nvn 0 0 1\n");
    for (int i = 0; i < 4; i++)
        fprintf(f, "v %g %g %g %g %g %g\n", PTS[i][0], PTS[i][1], PTS[i][2], RGB[i][0] / 255.0,
                RGB[i][1] / 255.0, RGB[i][2] / 255.0);
    fprintf(f, "f 1 2 3\n");
    fclose(f);
    if (load_points("pc.obj", &sc)) {
        check_positions(&sc, "obj");
        for (int i = 0; sc.objects[0].point_amp && i < 4; i++)
            CHECK_NEAR(sc.objects[0].point_amp[i],
                       amp_of_rgb(RGB[i][0] / 255.0, RGB[i][1] / 255.0, RGB[i][2] / 255.0), 1e-6);
        sp_scene_free(&sc);
    } else {
        CHECK(0);
    }
    /* a built-in shape as points: its vertices */
    if (load_points("{shape: box, size: [2, 4, 6]}", &sc)) {
        CHECK(sc.objects[0].model.nverts == 8 && sc.objects[0].model.npolys == 0);
        sp_scene_free(&sc);
    }
}

static void expect_error(const char *file, const char *content, const char *want)
{
    sp_test_write(file, content);
    sp_scene sc;
    int ok = load_points(file, &sc);
    CHECK_MSG(!ok, "%s accepted", file);
    if (ok)
        sp_scene_free(&sc);
    else
        CHECK_MSG(strstr(ctx.error, "pc_scene.yaml:2:") && strstr(ctx.error, want),
                  "want \"%s\" in: %s", want, ctx.error);
}

TEST(reader_errors)
{
    expect_error("bad1.xyz", "1 2 3\n4 5 x\n", "bad1.xyz:2: 'x' is not a finite number");
    expect_error("bad2.xyz", "1 2 3\n4 5 6 7\n", "bad2.xyz:2: 4 values, but the first point had 3");
    expect_error("bad3.xyz", "1 2\n", "bad3.xyz:1: 2 values");
    expect_error("bad4.xyz", "# nothing\n", "has no points");
    expect_error("bad5.obj", "v 1 2\n", "bad5.obj:1: a vertex is");
    expect_error("bad6.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n1 2 3\n4 5          \n",
                 "bad6.ply:9: the file ends inside the vertex element");
    expect_error("bad7.ply", "ply\nformat ascii 1.0\nelement vertex 1000000\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n1 2 3\n",
                 "claims 1000000 records");
    expect_error("bad8.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                             "end_header\n1\n", "no x, y, z");
    expect_error("bad9.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
                 "no end_header");
    expect_error("bad10.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quux x\n"
                              "end_header\n", "bad10.ply:4: unknown PLY property type");
    expect_error("bad11.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                              "property float y\nproperty float z\nproperty float intensity\n"
                              "end_header\n1 2 3 -1\n4 5 6 1\n", "negative intensity");
    /* binary: a list whose count runs past the end of the file */
    {
        const char head[] = "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
                            "property float x\nproperty float y\nproperty float z\n"
                            "property list uchar int extra\nend_header\n";
        unsigned char body[13] = {0};
        body[12] = 5; /* five ints announced, none there */
        FILE *f = fopen("bad12.ply", "wb");
        fwrite(head, 1, sizeof head - 1, f);
        fwrite(body, 1, sizeof body, f);
        fclose(f);
        sp_scene sc;
        CHECK(!load_points("bad12.ply", &sc));
        size_t at = sizeof head - 1 + 13;
        char want[96];
        snprintf(want, sizeof want, "bad12.ply: byte %zu: the file ends inside the vertex", at);
        CHECK_MSG(strstr(ctx.error, want), "want \"%s\" in: %s", want, ctx.error);
    }
    expect_error("missing.xyz", "", "has no points");
    sp_scene none;
    CHECK(!load_points("no_such_cloud.xyz", &none));
    CHECK(strstr(ctx.error, "cannot open") != NULL);
}

/* A point cloud loaded as a mesh (without representation: points) says
 * what it is and how to load it, instead of Assimp's words. */
TEST(cloud_as_mesh_is_explained)
{
    sp_test_write("cloud_only.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\n"
                                    "0 0 0\n1 0 0\n0 1 0\n");
    sp_test_write("cloud_only.xyz", "0 0 0\n1 0 0\n");
    const char *files[] = {"cloud_only.ply", "cloud_only.xyz"};
    const int counts[] = {3, 2};
    for (int i = 0; i < 2; i++) {
        char text[256], want[64];
        snprintf(text, sizeof text, "objects:\n  - model: %s\n", files[i]);
        sp_test_write("pc_mesh.yaml", text);
        sp_scene sc;
        CHECK(sp_scene_load(&ctx, "pc_mesh.yaml", &sc) != SP_OK);
        snprintf(want, sizeof want, "a point cloud (%d points, no faces)", counts[i]);
        CHECK_MSG(strstr(ctx.error, want) && strstr(ctx.error, "'representation: points'") &&
                      strstr(ctx.error, "pc_mesh.yaml:2:"), "%s", ctx.error);
    }
}

TEST(preview_draws_the_points)
{
    sp_test_write("pc_prev.xyz", "-5 3 -30\n6 -4 -20\n");
    sp_test_write("pc_prev.yaml", "objects:\n  - model: pc_prev.xyz\n    representation: points\n"
                                  "view: {width: 400, height: 300, volume: false}\n");
    sp_scene sc;
    if (sp_scene_load(&ctx, "pc_prev.yaml", &sc) != SP_OK) {
        CHECK_MSG(0, "%s", ctx.error);
        return;
    }
    int W = 400, H = 300;
    unsigned char *rgb = malloc((size_t)W * H * 3);
    int *obj = malloc((size_t)W * H * sizeof *obj);
    float *depth = malloc((size_t)W * H * sizeof *depth);
    CHECK(sp_preview_render(&ctx, &sc, NULL, 0, rgb, obj, depth) == SP_OK);
    sp_preview_camera cam;
    sp_preview_camera_make(&sc.display, &sc.view, &cam);
    int hits = 0, total = 0;
    for (int i = 0; i < W * H; i++)
        total += obj[i] == 0;
    for (int k = 0; k < 2; k++) {
        sp_vec3 p = sc.objects[0].model.vert[k];
        double u, v;
        CHECK(sp_preview_project(&cam, p, &u, &v));
        int idx = (int)v * W + (int)u;
        hits += obj[idx] == 0;
        CHECK_NEAR(depth[idx], cam.eye_z - p.z, 1e-3);
    }
    CHECK(hits == 2);
    CHECK_MSG(total == 18, "%d pixels of the cloud (two 3 x 3 dots)", total);
    free(rgb);
    free(obj);
    free(depth);
    sp_scene_free(&sc);
}

/* Random damage to valid files (flipped bytes, cut ends, repeated
 * spans): every load ends in success or a located error, never a crash
 * (the CI runs this under AddressSanitizer). */
static char *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    char *b = malloc(1 << 16);
    *n = f ? fread(b, 1, 1 << 16, f) : 0;
    if (f)
        fclose(f);
    return b;
}

TEST(readers_survive_damage)
{
    write_binary_ply("dmg_src.ply", 0);
    const char *src[] = {"dmg_src.ply", "pc_int.ply", "pc.xyz", "pc.obj"};
    const char *ext[] = {"ply", "ply", "xyz", "obj"};
    unsigned long long seed = 99;
    int loaded = 0, refused = 0;
    for (int f = 0; f < 4; f++) {
        size_t n;
        char *orig = read_all(src[f], &n);
        char *buf = malloc(2 * n + 64);
        for (int trial = 0; trial < 300; trial++) {
            size_t m = n;
            memcpy(buf, orig, n);
            int kind = (int)(sp_test_rand(&seed) * 3);
            if (kind == 0) /* flip a few bytes */
                for (int k = 0; k < 1 + trial % 5; k++)
                    buf[(size_t)(sp_test_rand(&seed) * n)] = (char)(sp_test_rand(&seed) * 256);
            else if (kind == 1) /* cut */
                m = (size_t)(sp_test_rand(&seed) * n);
            else { /* repeat a span */
                size_t a = (size_t)(sp_test_rand(&seed) * n), len = (size_t)(sp_test_rand(&seed) * 32);
                if (a + len > n)
                    len = n - a;
                memmove(buf + a + len, buf + a, n - a);
                m = n + len;
            }
            char path[64];
            snprintf(path, sizeof path, "dmg.%s", ext[f]);
            FILE *o = fopen(path, "wb");
            fwrite(buf, 1, m, o);
            fclose(o);
            sp_mesh mesh;
            double *amp;
            if (sp_pointcloud_load(&ctx, path, &mesh, &amp) == SP_OK) {
                loaded++;
                CHECK(mesh.nverts > 0 && mesh.npolys == 0);
                for (int v = 0; amp && v < mesh.nverts; v++)
                    CHECK(amp[v] >= 0 && amp[v] <= 1);
                sp_mesh_free(&mesh);
                free(amp);
            } else {
                refused++;
                CHECK(strstr(ctx.error, "dmg.") != NULL); /* names the file */
            }
        }
        free(buf);
        free(orig);
    }
    CHECK(loaded > 0 && refused > 0);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(ply_ascii_intensity);
    RUN(ply_binary_colour);
    RUN(xyz_and_obj);
    RUN(reader_errors);
    RUN(cloud_as_mesh_is_explained);
    RUN(preview_draws_the_points);
    RUN(readers_survive_damage);
    return sp_test_summary();
}
