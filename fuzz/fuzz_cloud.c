/*
 * fuzz_cloud.c -- point clouds (`representation: points`, issue 11) through
 * sp_pointcloud_load, the loader a scene object with `representation:
 * points` calls: our own PLY (ascii and both binary byte orders), XYZ and
 * OBJ readers, and, for any other extension, the guarded Assimp import
 * (the harness keeps one worker, fuzz_common.h).  The first byte picks the
 * extension (ply xyz obj off stl), the rest are the file's bytes.
 *
 * Besides a crash, leak, sanitizer report or hang, a finding is an
 * accepted cloud that breaks the loader's promises (src/scene/
 * scene_internal.h): at least one point, a mesh of vertices only (no
 * polygons), every coordinate finite, every amplitude factor in [0, 1];
 * or sp_pointcloud_probe (the point and face counts the messages about
 * files without polygons quote) disagreeing on the number of points.
 */
#include "fuzz_common.h"
#include "scene/scene_internal.h"

#include <math.h>

static void check_cloud(const char *path, const sp_mesh *m, const double *amp, int own)
{
    FZ_ASSERT(m->nverts > 0 && m->npolys == 0);
    for (int i = 0; i < m->nverts; i++) {
        FZ_ASSERT(isfinite(m->vert[i].x) && isfinite(m->vert[i].y) && isfinite(m->vert[i].z));
        FZ_ASSERT(!amp || (amp[i] >= 0 && amp[i] <= 1));
    }
    int points = 0, faces = 0;
    if (own && sp_pointcloud_probe(path, &points, &faces))
        FZ_ASSERT(points == m->nverts);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const EXT[] = {"ply", "xyz", "obj", "off", "stl"};
    enum { OWN = 3 }; /* the first OWN extensions are read by our own readers */
    if (size < 1)
        return 0;
    sp_context *ctx = fz_ctx();
    int e = data[0] % (int)(sizeof EXT / sizeof EXT[0]);
    char name[32];
    snprintf(name, sizeof name, "cloud.%s", EXT[e]);
    const char *path = fz_file(name, data + 1, size - 1);
    sp_mesh m;
    double *amp = NULL;
    if (sp_pointcloud_load(ctx, path, &m, &amp) == SP_OK) {
        check_cloud(path, &m, amp, e < OWN);
        sp_mesh_free(&m);
        free(amp);
    }
    remove(path);
    return 0;
}
