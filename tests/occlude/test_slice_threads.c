/*
 * test_slice_threads.c -- slicing on several threads (slice_points.c's
 * chunked edges and per-line merge, slice_masks.c) gives exactly the
 * output of one thread: every point of every line (x, z, polygons, phase,
 * order) and every mask, for 2, 3 and 5 threads, on meshes with many more
 * edges than the parallel threshold (a fine torus and sphere, both steep
 * and shallow edges, vertices on scanplanes); and the whole occlusion of
 * those meshes (sp_occlude_meshes) is the same too.  The single-thread
 * result is itself checked against a count made here: every steep edge
 * crossing gives a point, so no line may be empty where the torus is.
 */
#include "harness.h"
#include "scanplane.h"

#include <string.h>

static void display(sp_display *d)
{
    sp_display_default(d);
    d->scanplanes = 48;
    d->samples = 4096;
    d->pitch_mm = 0.004;
}

/* A corrugated sheet whose vertex rows lie exactly on the scanplanes (so
 * that a vertex is made by the steep edges above and below it, and which
 * copy survives the merge depends on the edges' order): 40 x 47 quads. */
static int sheet(sp_context *ctx, const sp_display *d, sp_mesh *m)
{
    enum { NX = 41, NY = 48 };
    static double xyz[3 * NX * NY];
    static int counts[(NX - 1) * (NY - 1)], index[4 * (NX - 1) * (NY - 1)];
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            double *v = &xyz[3 * (j * NX + i)];
            v[0] = -10.0 + 0.5 * i;
            v[1] = sp_display_scanplane_y(d, j);
            v[2] = -25.0 - 0.3 * ((i + j) % 3); /* shallow slopes in x and y */
        }
    int q = 0;
    for (int j = 0; j + 1 < NY; j++)
        for (int i = 0; i + 1 < NX; i++, q++) {
            counts[q] = 4;
            int *ix = &index[4 * q];
            ix[0] = j * NX + i, ix[1] = j * NX + i + 1;
            ix[2] = (j + 1) * NX + i + 1, ix[3] = (j + 1) * NX + i;
        }
    return sp_mesh_from_arrays(ctx, xyz, NX * NY, counts, q, index, m) == SP_OK;
}

/* A torus standing in the scanplanes and a sphere behind it, in world
 * space (mm): 24 x 160 and 96 x 64 quads; and the sheet. */
static int meshes(sp_context *ctx, const sp_display *d, sp_mesh m[3])
{
    if (!sheet(ctx, d, &m[2]))
        return 0;
    if (sp_mesh_torus(ctx, 6.0, 2.0, 160, 24, &m[0]) ||
        sp_mesh_sphere(ctx, 5.0, 96, 64, &m[1]))
        return 0;
    double h = 0.5 * d->scanplanes * d->scanplane_spacing_mm;
    for (int v = 0; v < m[0].nverts; v++) {
        sp_vec3 p = m[0].vert[v]; /* the torus turned to stand in x-y */
        m[0].vert[v] = (sp_vec3){p.x, p.z * h / 8.0, p.y - 30.0};
    }
    for (int v = 0; v < m[1].nverts; v++) {
        m[1].vert[v].y *= h / 5.0;
        m[1].vert[v].z -= 45.0;
        m[1].vert[v].x += 3.0;
    }
    return m[0].nverts > 0 && m[1].nverts > 0;
}

static int same_points(const sp_pointset *a, const sp_pointset *b)
{
    if (a->nlines != b->nlines)
        return 0;
    for (int j = 0; j < a->nlines; j++) {
        const sp_line *p = &a->lines[j], *q = &b->lines[j];
        if (p->count != q->count)
            return 0;
        for (int i = 0; i < p->count; i++) {
            const sp_emitter *e = &p->pts[i], *f = &q->pts[i];
            if (e->x != f->x || e->z != f->z || e->phase != f->phase ||
                e->polygon[0] != f->polygon[0] || e->polygon[1] != f->polygon[1] ||
                e->object != f->object || e->nregions != f->nregions)
                return 0;
            for (int r = 0; r < e->nregions; r++)
                if (e->regions[r].start != f->regions[r].start ||
                    e->regions[r].end != f->regions[r].end)
                    return 0;
        }
    }
    return 1;
}

static int same_masks(const sp_maskset *a, const sp_maskset *b)
{
    if (a->nlines != b->nlines)
        return 0;
    for (int j = 0; j < a->nlines; j++) {
        if (a->lines[j].count != b->lines[j].count)
            return 0;
        if (a->lines[j].count &&
            memcmp(a->lines[j].v, b->lines[j].v,
                   (size_t)a->lines[j].count * sizeof *a->lines[j].v))
            return 0;
    }
    return 1;
}

TEST(slicing_is_the_same_on_any_thread_count)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    display(&d);
    sp_mesh m[3];
    memset(m, 0, sizeof m);
    CHECK(meshes(&ctx, &d, m));
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    o.random_phase = 1;
    sp_pointset p1, pn;
    sp_maskset m1, mn;
    ctx.threads = 1;
    CHECK(sp_slice_points(&ctx, &d, m, 3, &o, &p1, NULL) == SP_OK);
    CHECK(sp_slice_masks(&ctx, &d, m, 3, &o, &m1) == SP_OK);
    /* the torus crosses every scanplane: no line is empty */
    int empty = 0;
    for (int j = 0; j < p1.nlines; j++)
        empty += p1.lines[j].count == 0;
    CHECK_MSG(empty == 0 && sp_pointset_count(&p1) > 10000, "%d empty lines, %zu points",
              empty, sp_pointset_count(&p1));
    static const int counts[] = {2, 3, 5};
    for (int c = 0; c < 3; c++) {
        ctx.threads = counts[c];
        CHECK(sp_slice_points(&ctx, &d, m, 3, &o, &pn, NULL) == SP_OK);
        CHECK_MSG(same_points(&p1, &pn), "edge points differ on %d threads", counts[c]);
        sp_pointset_free(&pn);
        CHECK(sp_slice_masks(&ctx, &d, m, 3, &o, &mn) == SP_OK);
        CHECK_MSG(same_masks(&m1, &mn), "masks differ on %d threads", counts[c]);
        sp_maskset_free(&mn);
    }
    sp_pointset_free(&p1);
    sp_maskset_free(&m1);
    for (int k = 0; k < 3; k++)
        sp_mesh_free(&m[k]);
}

TEST(occlusion_of_the_meshes_is_the_same_on_any_thread_count)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    display(&d);
    sp_mesh m[3];
    memset(m, 0, sizeof m);
    CHECK(meshes(&ctx, &d, m));
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_pointset a, b;
    ctx.threads = 1;
    CHECK(sp_occlude_meshes(&ctx, &d, m, 3, &o, &a, NULL) == SP_OK);
    CHECK(sp_pointset_count(&a) > 1000);
    ctx.threads = 3;
    CHECK(sp_occlude_meshes(&ctx, &d, m, 3, &o, &b, NULL) == SP_OK);
    CHECK(same_points(&a, &b));
    sp_pointset_free(&a);
    sp_pointset_free(&b);
    for (int k = 0; k < 3; k++)
        sp_mesh_free(&m[k]);
}

int main(void)
{
    RUN(slicing_is_the_same_on_any_thread_count);
    RUN(occlusion_of_the_meshes_is_the_same_on_any_thread_count);
    return sp_test_summary();
}
