/*
 * fuzz_mesh.c -- model files through the guarded loader
 * (sp_mesh_load_file: our byte checks, Assimp in the worker, the answer
 * read back, welding, coplanar merge and normals here).  The first byte
 * picks the file's extension, the rest are its bytes.
 */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const EXT[] = {"obj", "ply", "off", "stl", "gltf",
                                      "dae", "3ds", "x",   "ac",  "ase"};
    if (size < 1)
        return 0;
    sp_context *ctx = fz_ctx();
    char name[32];
    snprintf(name, sizeof name, "model.%s", EXT[data[0] % (sizeof EXT / sizeof EXT[0])]);
    const char *path = fz_file(name, data + 1, size - 1);
    sp_mesh m;
    if (sp_mesh_load_file(ctx, path, &m) == SP_OK) {
        FZ_ASSERT(m.nverts > 0 && m.npolys > 0);
        for (int p = 0; p < m.npolys; p++)
            for (int k = 0; k < m.poly_count[p]; k++) {
                int v = m.index[m.poly_start[p] + k];
                FZ_ASSERT(v >= 0 && v < m.nverts);
            }
        sp_mesh_free(&m);
    }
    remove(path);
    return 0;
}
