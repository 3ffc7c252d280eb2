/*
 * load_file.c -- model files through Assimp, behind the guard
 * (sp_model_import, model_import.h: never call Assimp directly).
 *
 * Imported with aiProcess_JoinIdenticalVertices (shared vertices, so that
 * faces know their neighbours; it joins only vertices equal in every
 * attribute, so the mesh is then welded by position, weld.c, within
 * SP_WELD_RELATIVE of the model's size) and aiProcess_PreTransformVertices (node
 * transforms applied, one flat list of meshes), and deliberately without
 * aiProcess_Triangulate, so that a quad stays a quad.  Assimp's normals are
 * not used (its smoothing is wrong for PLY and OFF, assimp issue #4692):
 * sp_mesh_compute_normals recomputes them.  When every face of the file is
 * a triangle (STL, and many OBJ/PLY exports), coplanar neighbours are
 * merged back into convex polygons.
 */
#include "scene/model_import.h"
#include "scene/scene_internal.h"

#include <assimp/postprocess.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int dropped_small;  /* points and lines */
    int dropped_zero;   /* zero-area faces */
    int all_triangles;
} load_stats;

static sp_status append_mesh(sp_context *ctx, const char *path, const sp_import_mesh *am,
                             sp_mesh_builder *b, load_stats *st)
{
    int base = b->m.nverts;
    sp_status s = SP_OK;
    for (int v = 0; v < am->nverts && !s; v++)
        s = sp_mb_vertex(ctx, b, am->xyz[3 * v], am->xyz[3 * v + 1], am->xyz[3 * v + 2]);
    int idx[64];
    for (int f = 0; f < am->nfaces && !s; f++) {
        int n = am->face_count[f];
        const int *fi = am->index + am->face_start[f];
        if (n < 3) {
            st->dropped_small++;
            continue;
        }
        if (n != 3)
            st->all_triangles = 0;
        int *ix = n <= 64 ? idx : malloc((size_t)n * sizeof(int));
        if (!ix)
            return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
        for (int k = 0; k < n; k++)
            ix[k] = base + fi[k]; /* < nverts: checked by sp_model_import */
        s = sp_mb_polygon(ctx, b, ix, n);
        if (ix != idx)
            free(ix);
    }
    return s;
}

/* Remove zero-area polygons (dropped rather than failed on: scanned
 * models may carry a few). */
static void drop_zero_area(sp_mesh *m, load_stats *st)
{
    double d = sp_mesh_diagonal(m);
    int out = 0, o = 0;
    for (int p = 0; p < m->npolys; p++) {
        if (sp_mesh_polygon_area(m, p) <= 1e-12 * d * d) {
            st->dropped_zero++;
            continue;
        }
        int start = m->poly_start[p], n = m->poly_count[p];
        memmove(m->index + o, m->index + start, (size_t)n * sizeof(int));
        m->poly_start[out] = o;
        m->poly_count[out] = n;
        o += n;
        out++;
    }
    m->npolys = out;
}

/* Weld by position (weld.c): files split vertices at smoothing groups,
 * texture seams and (STL) at every corner. */
static sp_status weld_model(sp_context *ctx, sp_mesh *m, load_stats *st)
{
    int dropped = 0;
    sp_status s = sp_mesh_weld(ctx, m, SP_WELD_RELATIVE * sp_mesh_diagonal(m), NULL, &dropped);
    st->dropped_zero += dropped;
    return s;
}

sp_status sp_mesh_load_file(sp_context *ctx, const char *path, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    sp_import as;
    sp_status s = sp_model_import(ctx, path, aiProcess_JoinIdenticalVertices, &as);
    if (s)
        return sp_meshless_explain(ctx, path, s, 0); /* point clouds: a clear message */
    sp_mesh_builder b;
    sp_mb_init(&b);
    load_stats st = {0, 0, 1};
    for (int i = 0; i < as.nmeshes && !s; i++)
        s = append_mesh(ctx, path, &as.meshes[i], &b, &st);
    sp_import_free(&as);
    if (!s && b.m.npolys == 0)
        s = sp_meshless_explain(ctx, path, sp_fail(ctx, SP_ERR_INVALID, "%s: the model has no "
                                                   "polygons", path), st.dropped_small);
    if (!s)
        s = weld_model(ctx, &b.m, &st);
    if (!s)
        drop_zero_area(&b.m, &st);
    if (!s && b.m.npolys == 0)
        s = sp_fail(ctx, SP_ERR_INVALID, "%s: every polygon of the model is degenerate", path);
    if (!s)
        s = sp_mb_finish(ctx, &b, out);
    else
        sp_mb_free(&b);
    if (!s && st.all_triangles)
        s = sp_mesh_merge_coplanar(ctx, out, SP_WELD_RELATIVE * sp_mesh_diagonal(out));
    if (s) {
        sp_mesh_free(out);
        return s;
    }
    if (st.dropped_small || st.dropped_zero)
        sp_warn(ctx, "%s: dropped %d point/line primitives and %d zero-area faces",
                path, st.dropped_small, st.dropped_zero);
    return SP_OK;
}
