/*
 * fuzz_scene.c -- scene files (YAML/JSON, sp_scene_load): any bytes, with
 * model files beside the scene so that `model:` keys reach the guarded
 * model loader (the seeds name them: cube.obj, tri.ply, quad.off,
 * tet.stl, bad.ply -- a header without end_header -- and huge.off, whose
 * header claims 10^9 vertices, and two point clouds for `representation:
 * points`: cloud.xyz, cloud.ply).
 *
 * The good models' meshes are loaded once, through the guarded loader, and
 * handed out as copies after that (the link wraps sp_mesh_load_file,
 * cmake/fuzz.cmake): their files never change, so the mesh is the same
 * each time, and Assimp's OBJ importer alone costs about 100 ms a load
 * under ASan (it allocates and fills a 16 MiB read buffer per file), which
 * made `model: cube.obj` most of this harness's time.  Every other path
 * (the malformed models, missing files, any other name) goes to the loader
 * as before; the mesh harness fuzzes the loader itself.
 */
#include "fuzz_common.h"
#include "scanplane/scene.h"

sp_status __real_sp_mesh_load_file(sp_context *ctx, const char *path, sp_mesh *out);
sp_status __wrap_sp_mesh_load_file(sp_context *ctx, const char *path, sp_mesh *out);

static int copy_mesh(const sp_mesh *a, sp_mesh *b)
{
    size_t nidx = 0;
    for (int p = 0; p < a->npolys; p++)
        if ((size_t)a->poly_start[p] + (size_t)a->poly_count[p] > nidx)
            nidx = (size_t)a->poly_start[p] + (size_t)a->poly_count[p];
    memset(b, 0, sizeof *b);
    size_t nv = a->nverts > 0 ? (size_t)a->nverts : 1, np = a->npolys > 0 ? (size_t)a->npolys : 1;
    b->vert = malloc(nv * sizeof *b->vert);
    b->vnormal = malloc(nv * sizeof *b->vnormal);
    b->pnormal = malloc(np * sizeof *b->pnormal);
    b->poly_start = malloc(np * sizeof(int));
    b->poly_count = malloc(np * sizeof(int));
    b->index = malloc((nidx ? nidx : 1) * sizeof(int));
    if (!b->vert || !b->vnormal || !b->pnormal || !b->poly_start || !b->poly_count || !b->index) {
        sp_mesh_free(b);
        return 0;
    }
    b->nverts = a->nverts;
    b->npolys = a->npolys;
    memcpy(b->vert, a->vert, (size_t)a->nverts * sizeof *b->vert);
    memcpy(b->vnormal, a->vnormal, (size_t)a->nverts * sizeof *b->vnormal);
    memcpy(b->pnormal, a->pnormal, (size_t)a->npolys * sizeof *b->pnormal);
    memcpy(b->poly_start, a->poly_start, (size_t)a->npolys * sizeof(int));
    memcpy(b->poly_count, a->poly_count, (size_t)a->npolys * sizeof(int));
    memcpy(b->index, a->index, nidx * sizeof(int));
    return 1;
}

/* The good models, loaded once each (NULL name: the end). */
static struct {
    const char *name;
    int loaded;
    sp_mesh mesh;
} cache[] = {{"cube.obj", 0, {0}}, {"tri.ply", 0, {0}}, {"quad.off", 0, {0}},
             {"tet.stl", 0, {0}}, {NULL, 0, {0}}};

sp_status __wrap_sp_mesh_load_file(sp_context *ctx, const char *path, sp_mesh *out)
{
    size_t dlen = strlen(fz_dir());
    for (int i = 0; cache[i].name; i++) {
        if (strncmp(path, fz_dir(), dlen) || path[dlen] != '/' ||
            strcmp(path + dlen + 1, cache[i].name))
            continue;
        if (!cache[i].loaded) {
            FZ_ASSERT(__real_sp_mesh_load_file(ctx, path, &cache[i].mesh) == SP_OK);
            cache[i].loaded = 1;
        }
        if (!copy_mesh(&cache[i].mesh, out))
            return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
        return SP_OK;
    }
    return __real_sp_mesh_load_file(ctx, path, out);
}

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
    static const char xyz[] = "0 0 -40 1\n1 0 -40 0.5\n0 1 -41 0.25\n";
    static const char cloud_ply[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                    "property float y\nproperty float z\nproperty uchar red\n"
                                    "property uchar green\nproperty uchar blue\nend_header\n"
                                    "0 0 -40 255 0 0\n1 0 -40 0 255 0\n0 1 -41 0 0 255\n";
    fz_file("cube.obj", (const uint8_t *)cube, sizeof cube - 1);
    fz_file("tri.ply", (const uint8_t *)tri, sizeof tri - 1);
    fz_file("quad.off", (const uint8_t *)quad, sizeof quad - 1);
    fz_file("tet.stl", (const uint8_t *)tet, sizeof tet - 1);
    fz_file("bad.ply", (const uint8_t *)bad, sizeof bad - 1);
    fz_file("huge.off", (const uint8_t *)huge, sizeof huge - 1);
    fz_file("cloud.xyz", (const uint8_t *)xyz, sizeof xyz - 1);
    fz_file("cloud.ply", (const uint8_t *)cloud_ply, sizeof cloud_ply - 1);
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
