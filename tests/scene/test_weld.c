/* test_weld.c -- welding vertices by position (src/scene/weld.c): against
 * a brute-force evaluation of the same rule, the representative rule on a
 * chain, and files written here with one vertex per face corner (ASCII
 * STL, binary PLY) that must come back shared: a triangulated cube as 6
 * quads, a sphere with smooth (radial) vertex normals. */
#include "harness.h"
#include "scanplane.h"

#include <stdint.h>

static sp_context ctx;

/* The weld rule by brute force: vertex v joins the earliest kept vertex
 * within tol, else it is kept.  keep_of[v]: index among the kept ones. */
static int brute_weld(const sp_vec3 *p, int n, double tol, int *keep_of, sp_vec3 *kept)
{
    int nk = 0;
    int *orig = malloc((size_t)n * sizeof *orig);
    for (int v = 0; v < n; v++) {
        int found = -1;
        for (int k = 0; k < nk && found < 0; k++) {
            sp_vec3 q = p[orig[k]];
            double d2 = (p[v].x - q.x) * (p[v].x - q.x) + (p[v].y - q.y) * (p[v].y - q.y) +
                        (p[v].z - q.z) * (p[v].z - q.z);
            if (d2 <= tol * tol)
                found = k;
        }
        if (found < 0) {
            orig[nk] = v;
            kept[nk] = p[v];
            found = nk++;
        }
        keep_of[v] = found;
    }
    free(orig);
    return nk;
}

TEST(weld_matches_brute_force)
{
    unsigned long long seed = 11;
    enum { NC = 60, PER = 5, N = NC * PER };
    double xyz[3 * N];
    /* clusters of 5 points within 0.3 tol of a centre, centres at least
     * 0.4 tol apart on average but sometimes close: both outcomes occur */
    double tol = 1e-3;
    for (int c = 0; c < NC; c++) {
        double cx = sp_test_rand(&seed) * 0.02, cy = sp_test_rand(&seed) * 0.02,
               cz = sp_test_rand(&seed) * 0.02;
        for (int k = 0; k < PER; k++) {
            int v = c * PER + k;
            xyz[3 * v] = cx + (sp_test_rand(&seed) - 0.5) * 0.6 * tol;
            xyz[3 * v + 1] = cy + (sp_test_rand(&seed) - 0.5) * 0.6 * tol;
            xyz[3 * v + 2] = cz + (sp_test_rand(&seed) - 0.5) * 0.6 * tol;
        }
    }
    /* shuffle the vertex order */
    for (int v = N - 1; v > 0; v--) {
        int w = (int)(sp_test_rand(&seed) * (v + 1));
        for (int k = 0; k < 3; k++) {
            double t = xyz[3 * v + k];
            xyz[3 * v + k] = xyz[3 * w + k];
            xyz[3 * w + k] = t;
        }
    }
    /* one triangle per consecutive triple, only to carry indices */
    int counts[N / 3], index[N];
    for (int f = 0; f < N / 3; f++)
        counts[f] = 3;
    for (int i = 0; i < N; i++)
        index[i] = i;
    sp_mesh m;
    memset(&m, 0, sizeof m);
    m.nverts = N;
    m.vert = malloc(N * sizeof *m.vert);
    for (int v = 0; v < N; v++)
        m.vert[v] = (sp_vec3){xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]};
    m.npolys = N / 3;
    m.poly_start = malloc(sizeof counts);
    m.poly_count = malloc(sizeof counts);
    m.index = malloc(sizeof index);
    for (int f = 0; f < N / 3; f++) {
        m.poly_start[f] = 3 * f;
        m.poly_count[f] = 3;
    }
    memcpy(m.index, index, sizeof index);
    sp_vec3 *orig = malloc(N * sizeof *orig), kept[N];
    memcpy(orig, m.vert, N * sizeof *orig);
    int keep_of[N], welded = -1, dropped = -1;
    int nk = brute_weld(orig, N, tol, keep_of, kept);
    CHECK(sp_mesh_weld(&ctx, &m, tol, &welded, &dropped) == SP_OK);
    CHECK(nk < N && nk > NC / 2); /* the test really welds */
    CHECK_MSG(m.nverts == nk && welded == N - nk, "%d vertices, brute force %d", m.nverts, nk);
    for (int k = 0; k < nk && k < m.nverts; k++)
        CHECK(m.vert[k].x == kept[k].x && m.vert[k].y == kept[k].y && m.vert[k].z == kept[k].z);
    /* faces re-indexed: the surviving triangles are those whose three
     * corners stayed distinct, with the brute force's indices */
    int f_out = 0, bad = 0;
    for (int f = 0; f < N / 3; f++) {
        int a = keep_of[3 * f], b = keep_of[3 * f + 1], c = keep_of[3 * f + 2];
        if (a == b || b == c || a == c)
            continue;
        if (f_out >= m.npolys || m.index[m.poly_start[f_out]] != a ||
            m.index[m.poly_start[f_out] + 1] != b || m.index[m.poly_start[f_out] + 2] != c)
            bad++;
        f_out++;
    }
    CHECK(bad == 0 && f_out == m.npolys && dropped == N / 3 - f_out);
    free(orig);
    sp_mesh_free(&m);
}

TEST(chain_is_not_collapsed)
{
    /* 0, 0.6, 1.2, 1.8 (tol 1): the second joins the first, the third is
     * 1.2 from the first representative, so it starts a new one */
    double xyz[] = {0, 0, 0, 0.6, 0, 0, 1.2, 0, 0, 1.8, 0, 0, 0, 5, 0};
    int counts[] = {3}, index[] = {0, 2, 4};
    sp_mesh m;
    CHECK(sp_mesh_from_arrays(&ctx, xyz, 5, counts, 1, index, &m) == SP_OK);
    int welded;
    CHECK(sp_mesh_weld(&ctx, &m, 1.0, &welded, NULL) == SP_OK);
    CHECK(m.nverts == 3 && welded == 2);
    CHECK_NEAR(m.vert[1].x, 1.2, 0);
    sp_mesh_free(&m);
}

/* Triangles of a mesh with one vertex per corner (fan-split polygons). */
typedef struct {
    int n;
    sp_vec3 (*t)[3];
} tris;

static tris triangulate(const sp_mesh *m)
{
    tris t = {0, malloc((size_t)(m->npolys * 64 + 1) * sizeof *t.t)};
    for (int p = 0; p < m->npolys; p++) {
        const int *ix = m->index + m->poly_start[p];
        for (int i = 1; i + 1 < m->poly_count[p]; i++) {
            t.t[t.n][0] = m->vert[ix[0]];
            t.t[t.n][1] = m->vert[ix[i]];
            t.t[t.n][2] = m->vert[ix[i + 1]];
            t.n++;
        }
    }
    return t;
}

/* The unit normal of triangle i: STL and PLY exporters write it at every
 * corner, which is what keeps Assimp's JoinIdenticalVertices (equal in
 * every attribute) from sharing the corners. */
static sp_vec3 tri_normal(const tris *t, int i)
{
    sp_vec3 a = t->t[i][0], b = t->t[i][1], c = t->t[i][2];
    sp_vec3 u = {b.x - a.x, b.y - a.y, b.z - a.z}, v = {c.x - a.x, c.y - a.y, c.z - a.z};
    sp_vec3 n = {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
    double l = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    return (sp_vec3){n.x / l, n.y / l, n.z / l};
}

static void write_stl(const char *path, const tris *t)
{
    FILE *f = fopen(path, "w");
    fprintf(f, "solid test\n");
    for (int i = 0; i < t->n; i++) {
        sp_vec3 n = tri_normal(t, i);
        fprintf(f, " facet normal %.9g %.9g %.9g\n  outer loop\n", n.x, n.y, n.z);
        for (int k = 0; k < 3; k++)
            fprintf(f, "   vertex %.9g %.9g %.9g\n", t->t[i][k].x, t->t[i][k].y, t->t[i][k].z);
        fprintf(f, "  endloop\n endfacet\n");
    }
    fprintf(f, "endsolid test\n");
    fclose(f);
}

static void put_f32(FILE *f, double v)
{
    float x = (float)v;
    uint32_t u;
    memcpy(&u, &x, 4);
    unsigned char b[4] = {u & 255, (u >> 8) & 255, (u >> 16) & 255, u >> 24};
    fwrite(b, 1, 4, f);
}

/* Binary little-endian PLY, three vertices of its own per triangle. */
static void write_ply_unshared(const char *path, const tris *t)
{
    FILE *f = fopen(path, "wb");
    fprintf(f, "ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
               "property float x\nproperty float y\nproperty float z\n"
               "property float nx\nproperty float ny\nproperty float nz\n"
               "element face %d\nproperty list uchar int vertex_indices\nend_header\n",
            3 * t->n, t->n);
    for (int i = 0; i < t->n; i++)
        for (int k = 0; k < 3; k++) {
            sp_vec3 n = tri_normal(t, i);
            put_f32(f, t->t[i][k].x);
            put_f32(f, t->t[i][k].y);
            put_f32(f, t->t[i][k].z);
            put_f32(f, n.x);
            put_f32(f, n.y);
            put_f32(f, n.z);
        }
    for (int i = 0; i < t->n; i++) {
        unsigned char c = 3;
        fwrite(&c, 1, 1, f);
        for (int k = 0; k < 3; k++) {
            int32_t v = 3 * i + k;
            unsigned char b[4] = {v & 255, (v >> 8) & 255, (v >> 16) & 255, (v >> 24) & 255};
            fwrite(b, 1, 4, f);
        }
    }
    fclose(f);
}

static double worst_radial_error(const sp_mesh *m)
{
    double worst = 0;
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 p = m->vert[v], n = m->vnormal[v];
        double lp = sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
        double c = (p.x * n.x + p.y * n.y + p.z * n.z) / lp;
        worst = fmax(worst, acos(c > 1 ? 1 : c));
    }
    return worst;
}

TEST(unshared_files_come_back_shared)
{
    sp_mesh box, sphere, m;
    CHECK(sp_mesh_box(&ctx, 2, 3, 4, &box) == SP_OK);
    CHECK(sp_mesh_sphere(&ctx, 5, 32, 16, &sphere) == SP_OK);
    tris tb = triangulate(&box), ts = triangulate(&sphere);
    write_stl("weld_box.stl", &tb);
    write_ply_unshared("weld_box.ply", &tb);
    write_stl("weld_sphere.stl", &ts);
    write_ply_unshared("weld_sphere.ply", &ts);
    const char *boxes[] = {"weld_box.stl", "weld_box.ply"};
    for (int i = 0; i < 2; i++) {
        CHECK_MSG(sp_mesh_load_file(&ctx, boxes[i], &m) == SP_OK, "%s", ctx.error);
        CHECK_MSG(m.nverts == 8 && m.npolys == 6, "%s: %d vertices, %d polygons", boxes[i],
                  m.nverts, m.npolys);
        for (int p = 0; p < m.npolys; p++)
            CHECK(m.poly_count[p] == 4);
        sp_mesh_free(&m);
    }
    /* the sphere: vertices shared as in the built-in one (2 poles and 15
     * rings of 32), vertex normals radial as for it (0.033 rad worst at 32
     * segments, docs/scene.md); unshared, each corner would carry its
     * face's normal, about half a facet (0.1 rad) off */
    const char *spheres[] = {"weld_sphere.stl", "weld_sphere.ply"};
    for (int i = 0; i < 2; i++) {
        CHECK_MSG(sp_mesh_load_file(&ctx, spheres[i], &m) == SP_OK, "%s", ctx.error);
        CHECK_MSG(m.nverts == sphere.nverts, "%s: %d vertices, want %d", spheres[i], m.nverts,
                  sphere.nverts);
        double e = worst_radial_error(&m);
        CHECK_MSG(e < 0.05, "%s: worst vertex normal %.3f rad from radial", spheres[i], e);
        sp_mesh_free(&m);
    }
    free(tb.t);
    free(ts.t);
    sp_mesh_free(&box);
    sp_mesh_free(&sphere);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(weld_matches_brute_force);
    RUN(chain_is_not_collapsed);
    RUN(unshared_files_come_back_shared);
    return sp_test_summary();
}
