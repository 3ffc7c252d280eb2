/*
 * fuzz_scene.c -- scene files (YAML/JSON, sp_scene_load): any bytes, with
 * model files beside the scene so that `model:` keys reach the guarded
 * model loader (the seeds name them: cube.obj, tri.ply, quad.off,
 * tet.stl, bad.ply -- a header without end_header -- and huge.off, whose
 * header claims 10^9 vertices).
 */
#include "fuzz_common.h"

static void models(void)
{
    static int done;
    if (done)
        return;
    static const char cube[] =
        "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\n"
        "v -1 1 1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    static const char tri[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 1\n"
                              "property list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    static const char quad[] = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
    static const char tet[] = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                              "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    static const char bad[] = "ply\nformat ascii 1.0\nelement vertex 4\n";
    static const char huge[] = "OFF\n1000000000 1 0\n0 0 0\n";
    fz_file("cube.obj", (const uint8_t *)cube, sizeof cube - 1);
    fz_file("tri.ply", (const uint8_t *)tri, sizeof tri - 1);
    fz_file("quad.off", (const uint8_t *)quad, sizeof quad - 1);
    fz_file("tet.stl", (const uint8_t *)tet, sizeof tet - 1);
    fz_file("bad.ply", (const uint8_t *)bad, sizeof bad - 1);
    fz_file("huge.off", (const uint8_t *)huge, sizeof huge - 1);
    done = 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sp_context *ctx = fz_ctx();
    models();
    const char *path = fz_file("scene.yaml", data, size);
    sp_scene sc;
    if (sp_scene_load(ctx, path, &sc) == SP_OK)
        sp_scene_free(&sc);
    return 0;
}
