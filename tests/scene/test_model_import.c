/*
 * test_model_import.c -- model files through the guard (sp_model_import):
 * the arrays that come back through the worker equal the file's contents,
 * and the hostile files of issue 13 (and their relatives) end in located
 * errors within seconds instead of a crash, a hang or gigabytes.
 */
#include "harness.h"
#include "scanplane.h"
#include "scene/model_import.h"

#include <assimp/postprocess.h>
#include <sys/stat.h>
#include <time.h>

static sp_context ctx;

static const char *tmp(char *buf, const char *name)
{
    snprintf(buf, 512, "model_import_%s", name);
    return buf;
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Import bytes written to a file named `name`; returns the status, the
 * message in ctx.error. */
static sp_status import_bytes(const char *name, const char *bytes, size_t n, sp_import *out)
{
    char path[512];
    FILE *f = fopen(tmp(path, name), "wb");
    if (f) {
        fwrite(bytes, 1, n, f);
        fclose(f);
    }
    double t0 = now();
    sp_status s = sp_model_import(&ctx, path, 0, out);
    CHECK_MSG(now() - t0 < 10, "%s took %g s", name, now() - t0);
    remove(path);
    return s;
}

/* An asymmetric box (2 x 3 x 5, offset): one quad per face. */
static const char CUBE_OBJ[] =
    "# box\n"
    "v 1 1 1\nv 3 1 1\nv 3 4 1\nv 1 4 1\nv 1 1 6\nv 3 1 6\nv 3 4 6\nv 1 4 6\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

TEST(arrays_come_back_intact)
{
    sp_import m;
    sp_status s = import_bytes("cube.obj", CUBE_OBJ, sizeof CUBE_OBJ - 1, &m);
    CHECK_MSG(s == SP_OK, "%s", ctx.error);
    if (s)
        return;
    CHECK(m.nmeshes == 1);
    const sp_import_mesh *e = &m.meshes[0];
    CHECK(e->nverts >= 8 && e->nfaces == 6 && e->nindices == 24);
    /* every face is a quad whose corners are the file's vertices, in the
     * file's order (Assimp may duplicate vertices per face) */
    static const double V[8][3] = {{1, 1, 1}, {3, 1, 1}, {3, 4, 1}, {1, 4, 1},
                                   {1, 1, 6}, {3, 1, 6}, {3, 4, 6}, {1, 4, 6}};
    static const int F[6][4] = {{1, 4, 3, 2}, {5, 6, 7, 8}, {1, 2, 6, 5},
                                {2, 3, 7, 6}, {3, 4, 8, 7}, {4, 1, 5, 8}};
    for (int f = 0; f < e->nfaces && f < 6; f++) {
        CHECK(e->face_count[f] == 4);
        for (int k = 0; k < 4; k++) {
            int vi = e->index[e->face_start[f] + k];
            CHECK(vi >= 0 && vi < e->nverts);
            const double *want = V[F[f][k] - 1];
            for (int c = 0; c < 3; c++)
                CHECK_NEAR(e->xyz[3 * vi + c], want[c], 0);
        }
    }
    CHECK(e->primitive_types == 8); /* polygons, not triangulated */
    sp_import_free(&m);
    sp_import_free(&m); /* twice: harmless */
}

TEST(load_file_goes_through_the_guard)
{
    /* the bunny from glmark2-data, as the rest of the code base loads it */
    sp_mesh mesh;
    sp_status s = sp_mesh_load_file(&ctx, "/usr/share/glmark2/models/bunny.obj", &mesh);
    CHECK_MSG(s == SP_OK, "%s", ctx.error);
    if (!s) {
        CHECK(mesh.nverts > 1000 && mesh.npolys > 1000);
        sp_mesh_free(&mesh);
    }
}

/* The hostile files of issue 13, each a located error. */
TEST(issue_13_models)
{
    sp_import m;
    static const char off[] = "OFF\n4 1 0\n0 0 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 1";
    CHECK(import_bytes("crash.off", off, sizeof off - 1, &m) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "crash.off:7: OFF face 1 has 0 vertices"), "%s", ctx.error);

    static const char ply[] = "ply\nformat ascii 1.0\nelement vertex 4\n";
    CHECK(import_bytes("hang.ply", ply, sizeof ply - 1, &m) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "hang.ply:3: the PLY header has no 'end_header'"), "%s",
              ctx.error);

    static const char big[] = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
                              "property float x\nproperty float y\nproperty float z\n"
                              "element face 1\nproperty list uchar int vertex_indices\n"
                              "end_header\n";
    CHECK(import_bytes("huge.ply", big, sizeof big - 1, &m) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "1000000000 'vertex' elements (at least 12000000000 bytes"),
              "%s", ctx.error);

    static const char bigoff[] = "OFF\n1000000000 1000000000 0\n0 0 0\n3 0 0 0\n";
    CHECK(import_bytes("huge.off", bigoff, sizeof bigoff - 1, &m) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "huge.off:2: the OFF header says 1000000000 vertices"), "%s",
              ctx.error);
    sp_import_free(&m);
}

TEST(bytes_checked_before_assimp)
{
    sp_import m;
    CHECK(import_bytes("empty.obj", "", 0, &m) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "empty.obj: the model file is empty"), "%s", ctx.error);

    static const char nul[] = "v 0 0 0\nv 1 0 0\nv 0 1\0 0\nf 1 2 3\n";
    CHECK(import_bytes("nul.obj", nul, sizeof nul - 1, &m) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "nul.obj:3:6: NUL byte"), "%s", ctx.error);

    /* glTF is JSON: UTF-8 by its specification */
    static const char gltf[] = "{\"asset\": {\"version\": \"2.0\", \"generator\": \"\xC3\x28\"}}";
    CHECK(import_bytes("bad.gltf", gltf, sizeof gltf - 1, &m) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "bad.gltf:1:44: byte 0x28 breaks a UTF-8 sequence"), "%s",
              ctx.error);

    /* Latin-1 in an OBJ comment is legal legacy text */
    static const char latin1[] = "# caf\xE9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    CHECK_MSG(import_bytes("latin1.obj", latin1, sizeof latin1 - 1, &m) == SP_OK, "%s",
              ctx.error);
    sp_import_free(&m);

    static const char badply[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty flaot x\n"
                                 "end_header\n";
    CHECK(import_bytes("type.ply", badply, sizeof badply - 1, &m) == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "type.ply:4: unknown or missing PLY property type 'flaot'"),
              "%s", ctx.error);

    CHECK(sp_model_import(&ctx, ".", 0, &m) == SP_ERR_IO);
    CHECK_MSG(strstr(ctx.error, ".: not a regular file"), "%s", ctx.error);
    CHECK(sp_model_import(&ctx, "no/such/model.obj", 0, &m) == SP_ERR_IO);
}

TEST(meshless_file)
{
    sp_import m;
    static const char pts[] = "v 0 0 0\nv 1 0 0\n"; /* vertices, no faces */
    sp_status s = import_bytes("points.obj", pts, sizeof pts - 1, &m);
    CHECK(s != SP_OK);
    CHECK_MSG(strstr(ctx.error, "points.obj: "), "%s", ctx.error);
    sp_import_free(&m);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(arrays_come_back_intact);
    RUN(load_file_goes_through_the_guard);
    RUN(issue_13_models);
    RUN(bytes_checked_before_assimp);
    RUN(meshless_file);
    return sp_test_summary();
}
