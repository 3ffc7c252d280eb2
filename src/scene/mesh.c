/*
 * mesh.c -- polygon meshes: building, copying, validation, normals and the
 * merge of coplanar neighbours.
 *
 * Polygon normal (Newell's method): N = sum_i (v_i - v_0) x (v_{i+1} - v_0)
 * over the polygon's fan; |N| = 2 * area and N points along the right-hand
 * normal of the vertex order (counter-clockwise seen from outside ->
 * outward).  Vertex normal: normalize(sum of the N of the polygons meeting
 * at the vertex), i.e. the area-weighted average of their unit normals.
 */
#include "scene/scene_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static sp_vec3 v_sub(sp_vec3 a, sp_vec3 b) { return (sp_vec3){a.x - b.x, a.y - b.y, a.z - b.z}; }
static sp_vec3 v_cross(sp_vec3 a, sp_vec3 b)
{
    return (sp_vec3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
static double v_dot(sp_vec3 a, sp_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static double v_len(sp_vec3 a) { return sqrt(v_dot(a, a)); }
static sp_vec3 v_unit(sp_vec3 a)
{
    double l = v_len(a);
    return l > 0 ? (sp_vec3){a.x / l, a.y / l, a.z / l} : (sp_vec3){0, 0, 0};
}

void sp_mesh_free(sp_mesh *m)
{
    if (!m)
        return;
    free(m->vert);
    free(m->vnormal);
    free(m->poly_start);
    free(m->poly_count);
    free(m->index);
    free(m->pnormal);
    memset(m, 0, sizeof *m);
}

/* ---------------------------------------------------------------- */
/* Builder                                                           */
/* ---------------------------------------------------------------- */

void sp_mb_init(sp_mesh_builder *b) { memset(b, 0, sizeof *b); }
void sp_mb_free(sp_mesh_builder *b)
{
    sp_mesh_free(&b->m);
    sp_mb_init(b);
}

/* Grow *p (elements of size sz) to hold at least need; doubling. */
static int grow(void **p, int *cap, int need, size_t sz)
{
    if (need <= *cap)
        return 1;
    if (need > INT32_MAX / 2)
        return 0;
    int nc = *cap ? *cap : 16;
    while (nc < need)
        nc *= 2;
    void *q = realloc(*p, (size_t)nc * sz);
    if (!q)
        return 0;
    *p = q;
    *cap = nc;
    return 1;
}

sp_status sp_mb_vertex(sp_context *ctx, sp_mesh_builder *b, double x,
                       double y, double z)
{
    if (!grow((void **)&b->m.vert, &b->vcap, b->m.nverts + 1, sizeof(sp_vec3)))
        return sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (vertices)");
    b->m.vert[b->m.nverts++] = (sp_vec3){x, y, z};
    return SP_OK;
}

sp_status sp_mb_polygon(sp_context *ctx, sp_mesh_builder *b, const int *idx,
                        int n)
{
    int ni = b->m.npolys ? b->m.poly_start[b->m.npolys - 1] +
                               b->m.poly_count[b->m.npolys - 1]
                         : 0;
    /* poly_start and poly_count always have the same capacity. */
    int pc = b->pcap;
    if (!grow((void **)&b->m.poly_start, &pc, b->m.npolys + 1, sizeof(int)) ||
        !grow((void **)&b->m.poly_count, &b->pcap, b->m.npolys + 1, sizeof(int)) ||
        !grow((void **)&b->m.index, &b->icap, ni + n, sizeof(int)))
        return sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (polygons)");
    memcpy(b->m.index + ni, idx, (size_t)n * sizeof(int));
    b->m.poly_start[b->m.npolys] = ni;
    b->m.poly_count[b->m.npolys] = n;
    b->m.npolys++;
    return SP_OK;
}

sp_status sp_mb_finish(sp_context *ctx, sp_mesh_builder *b, sp_mesh *out)
{
    sp_mesh *m = &b->m;
    free(m->vnormal);
    free(m->pnormal);
    m->vnormal = calloc((size_t)(m->nverts ? m->nverts : 1), sizeof(sp_vec3));
    m->pnormal = calloc((size_t)(m->npolys ? m->npolys : 1), sizeof(sp_vec3));
    if (!m->vnormal || !m->pnormal) {
        sp_mb_free(b);
        return sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (normals)");
    }
    sp_mesh_compute_normals(m);
    *out = *m;
    sp_mb_init(b);
    return SP_OK;
}

/* ---------------------------------------------------------------- */
/* Normals and areas                                                 */
/* ---------------------------------------------------------------- */

sp_vec3 sp_mesh_newell(const sp_mesh *m, int p)
{
    const int *ix = m->index + m->poly_start[p];
    int n = m->poly_count[p];
    sp_vec3 v0 = m->vert[ix[0]], s = {0, 0, 0};
    for (int i = 1; i + 1 < n; i++) {
        sp_vec3 c = v_cross(v_sub(m->vert[ix[i]], v0), v_sub(m->vert[ix[i + 1]], v0));
        s.x += c.x;
        s.y += c.y;
        s.z += c.z;
    }
    return s;
}

double sp_mesh_polygon_area(const sp_mesh *m, int p)
{
    return 0.5 * v_len(sp_mesh_newell(m, p));
}

void sp_mesh_compute_normals(sp_mesh *m)
{
    for (int v = 0; v < m->nverts; v++)
        m->vnormal[v] = (sp_vec3){0, 0, 0};
    for (int p = 0; p < m->npolys; p++) {
        sp_vec3 n = sp_mesh_newell(m, p); /* |n| = 2 area: the weight */
        m->pnormal[p] = v_unit(n);
        const int *ix = m->index + m->poly_start[p];
        for (int i = 0; i < m->poly_count[p]; i++) {
            sp_vec3 *a = &m->vnormal[ix[i]];
            a->x += n.x;
            a->y += n.y;
            a->z += n.z;
        }
    }
    for (int v = 0; v < m->nverts; v++)
        m->vnormal[v] = v_unit(m->vnormal[v]);
}

sp_status sp_mesh_copy(sp_context *ctx, const sp_mesh *m, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    int ni = m->npolys ? m->poly_start[m->npolys - 1] + m->poly_count[m->npolys - 1] : 0;
    size_t nv = (size_t)(m->nverts ? m->nverts : 1), np = (size_t)(m->npolys ? m->npolys : 1);
    out->vert = malloc(nv * sizeof(sp_vec3));
    out->vnormal = malloc(nv * sizeof(sp_vec3));
    out->poly_start = malloc(np * sizeof(int));
    out->poly_count = malloc(np * sizeof(int));
    out->pnormal = malloc(np * sizeof(sp_vec3));
    out->index = malloc((size_t)(ni ? ni : 1) * sizeof(int));
    if (!out->vert || !out->vnormal || !out->poly_start || !out->poly_count ||
        !out->pnormal || !out->index) {
        sp_mesh_free(out);
        return sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (copy)");
    }
    out->nverts = m->nverts;
    out->npolys = m->npolys;
    if (m->nverts) {
        memcpy(out->vert, m->vert, nv * sizeof(sp_vec3));
        memcpy(out->vnormal, m->vnormal, nv * sizeof(sp_vec3));
    }
    if (m->npolys) {
        memcpy(out->poly_start, m->poly_start, np * sizeof(int));
        memcpy(out->poly_count, m->poly_count, np * sizeof(int));
        memcpy(out->pnormal, m->pnormal, np * sizeof(sp_vec3));
    }
    if (ni)
        memcpy(out->index, m->index, (size_t)ni * sizeof(int));
    return SP_OK;
}

/* Smallest area a polygon may have: relative to the mesh's size, so that
 * a tiny but well-formed model is not rejected. */
static double area_floor(const double *xyz, int nverts)
{
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (int v = 0; v < nverts; v++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], xyz[3 * v + k]);
            hi[k] = fmax(hi[k], xyz[3 * v + k]);
        }
    double d2 = 0;
    for (int k = 0; nverts && k < 3; k++)
        d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    return 1e-12 * d2;
}

sp_status sp_mesh_from_arrays(sp_context *ctx, const double *xyz, int nverts,
                              const int *counts, int npolys, const int *index,
                              sp_mesh *out)
{
    int bad;
    return sp_mesh_from_arrays_at(ctx, xyz, nverts, counts, npolys, index, out, &bad);
}

sp_status sp_mesh_from_arrays_at(sp_context *ctx, const double *xyz, int nverts,
                                 const int *counts, int npolys, const int *index,
                                 sp_mesh *out, int *bad_face)
{
    memset(out, 0, sizeof *out);
    *bad_face = -1;
    for (int v = 0; v < nverts; v++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(xyz[3 * v + k]))
                return sp_fail(ctx, SP_ERR_INVALID,
                               "vertex %d has a non-finite coordinate", v);
    sp_mesh_builder b;
    sp_mb_init(&b);
    sp_status s = SP_OK;
    for (int v = 0; v < nverts && !s; v++)
        s = sp_mb_vertex(ctx, &b, xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
    double floor_area = area_floor(xyz, nverts);
    const int *ix = index;
    for (int p = 0; p < npolys && !s; ix += counts[p], p++) {
        if (counts[p] < 3) {
            s = sp_fail(ctx, SP_ERR_INVALID,
                        "face %d has %d vertices (a polygon needs at least 3)",
                        p, counts[p]);
            break;
        }
        for (int i = 0; i < counts[p]; i++)
            if (ix[i] < 0 || ix[i] >= nverts) {
                s = sp_fail(ctx, SP_ERR_INVALID,
                            "face %d: vertex index %d is outside [0, %d)", p,
                            ix[i], nverts);
                break;
            }
        for (int i = 0; i < counts[p] && !s; i++)
            if (ix[i] == ix[(i + 1) % counts[p]])
                s = sp_fail(ctx, SP_ERR_INVALID,
                            "face %d is degenerate (vertex %d repeated: a zero-length edge)",
                            p, ix[i]);
        if (!s)
            s = sp_mb_polygon(ctx, &b, ix, counts[p]);
        if (!s && sp_mesh_polygon_area(&b.m, p) <= floor_area)
            s = sp_fail(ctx, SP_ERR_INVALID,
                        "face %d is degenerate (zero area)", p);
        if (s)
            *bad_face = p;
    }
    if (s) {
        sp_mb_free(&b);
        return s;
    }
    return sp_mb_finish(ctx, &b, out);
}

double sp_mesh_diagonal(const sp_mesh *m)
{
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (int v = 0; v < m->nverts; v++) {
        double c[3] = {m->vert[v].x, m->vert[v].y, m->vert[v].z};
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], c[k]);
            hi[k] = fmax(hi[k], c[k]);
        }
    }
    double d2 = 0;
    for (int k = 0; m->nverts && k < 3; k++)
        d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    return sqrt(d2);
}

/* ---------------------------------------------------------------- */
/* Coplanar merge                                                    */
/* ---------------------------------------------------------------- */

/* Directed edge -> polygon, open addressing, insert-or-update only.
 * Stale entries are harmless: every lookup is checked against the polygon. */
typedef struct {
    uint64_t *key;
    int *val;
    size_t mask;
} edge_map;

static uint64_t edge_key(int a, int b) { return ((uint64_t)(uint32_t)a << 32) | (uint32_t)b; }
static size_t edge_hash(uint64_t k)
{
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return (size_t)k;
}

static int edge_map_init(edge_map *e, size_t nedges)
{
    size_t cap = 16;
    while (cap < 2 * nedges + 16)
        cap *= 2;
    e->key = malloc(cap * sizeof *e->key);
    e->val = malloc(cap * sizeof *e->val);
    e->mask = cap - 1;
    if (!e->key || !e->val)
        return 0;
    memset(e->key, 0xff, cap * sizeof *e->key); /* UINT64_MAX: empty */
    return 1;
}

static void edge_map_free(edge_map *e)
{
    free(e->key);
    free(e->val);
}

/* The map never holds more than the mesh's edge count (merges only reuse
 * existing directed edges), so it cannot fill up. */
static void edge_map_put(edge_map *e, int a, int b, int poly)
{
    uint64_t k = edge_key(a, b);
    size_t h = edge_hash(k) & e->mask;
    while (e->key[h] != UINT64_MAX && e->key[h] != k)
        h = (h + 1) & e->mask;
    e->key[h] = k;
    e->val[h] = poly;
}

static int edge_map_get(const edge_map *e, int a, int b)
{
    uint64_t k = edge_key(a, b);
    size_t h = edge_hash(k) & e->mask;
    while (e->key[h] != UINT64_MAX) {
        if (e->key[h] == k)
            return e->val[h];
        h = (h + 1) & e->mask;
    }
    return -1;
}

/* Working polygons: vertex lists that grow as neighbours are absorbed. */
typedef struct {
    int n, cap;
    int *v;
} wpoly;

static sp_vec3 wpoly_newell(const sp_vec3 *vert, const wpoly *w)
{
    sp_vec3 v0 = vert[w->v[0]], s = {0, 0, 0};
    for (int i = 1; i + 1 < w->n; i++) {
        sp_vec3 c = v_cross(v_sub(vert[w->v[i]], v0), v_sub(vert[w->v[i + 1]], v0));
        s.x += c.x;
        s.y += c.y;
        s.z += c.z;
    }
    return s;
}

/* Index i where w has the directed edge a -> b, or -1. */
static int wpoly_find_edge(const wpoly *w, int a, int b)
{
    for (int i = 0; i < w->n; i++)
        if (w->v[i] == a && w->v[(i + 1) % w->n] == b)
            return i;
    return -1;
}

static int coplanar(const sp_vec3 *vert, const wpoly *p, const wpoly *q,
                    double tol)
{
    sp_vec3 np = v_unit(wpoly_newell(vert, p)), nq = v_unit(wpoly_newell(vert, q));
    if (v_dot(np, nq) < 1.0 - 5e-7) /* about 1e-3 rad apart */
        return 0;
    sp_vec3 o = vert[p->v[0]];
    for (int i = 0; i < q->n; i++)
        if (fabs(v_dot(np, v_sub(vert[q->v[i]], o))) > tol)
            return 0;
    return 1;
}

/* Strictly convex (no collinear corners, so a triangulated grid gives back
 * its quads rather than one big polygon) with no repeated vertex. */
static int strictly_convex(const sp_vec3 *vert, const int *v, int n, sp_vec3 nrm)
{
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            if (v[i] == v[j])
                return 0;
    for (int i = 0; i < n; i++) {
        sp_vec3 e1 = v_sub(vert[v[(i + 1) % n]], vert[v[i]]);
        sp_vec3 e2 = v_sub(vert[v[(i + 2) % n]], vert[v[(i + 1) % n]]);
        if (v_dot(v_cross(e1, e2), nrm) <= 1e-6 * v_len(e1) * v_len(e2))
            return 0;
    }
    return 1;
}

/* Merge q into p across p's edge i (a -> b) = q's edge j (b -> a):
 * result b, p..., a, q-interior...  Returns 1 when merged. */
static int try_merge(const sp_vec3 *vert, wpoly *p, int i, wpoly *q, int j,
                     int *scratch)
{
    int n = 0;
    for (int k = 0; k < p->n; k++)
        scratch[n++] = p->v[(i + 1 + k) % p->n];
    for (int k = 0; k < q->n - 2; k++)
        scratch[n++] = q->v[(j + 2 + k) % q->n];
    if (!strictly_convex(vert, scratch, n, v_unit(wpoly_newell(vert, p))))
        return 0;
    if (n > p->cap) {
        int *nv = realloc(p->v, (size_t)n * 2 * sizeof(int));
        if (!nv)
            return 0;
        p->v = nv;
        p->cap = n * 2;
    }
    memcpy(p->v, scratch, (size_t)n * sizeof(int));
    p->n = n;
    q->n = 0; /* dead */
    return 1;
}

/* Absorb neighbours into polygon p until none merges.  Returns -1 on
 * allocation failure, else the number of merges. */
static int grow_polygon(const sp_vec3 *vert, wpoly *w, int p, edge_map *em,
                        double tol, int **scratch, int *scap)
{
    int merges = 0;
    for (int i = 0; i < w[p].n; i++) {
        int a = w[p].v[i], b = w[p].v[(i + 1) % w[p].n];
        int q = edge_map_get(em, b, a);
        if (q < 0 || q == p || w[q].n == 0)
            continue;
        int j = wpoly_find_edge(&w[q], b, a);
        if (j < 0 || !coplanar(vert, &w[p], &w[q], tol))
            continue;
        if (w[p].n + w[q].n > *scap) {
            int nc = 2 * (w[p].n + w[q].n);
            int *ns = realloc(*scratch, (size_t)nc * sizeof(int));
            if (!ns)
                return -1;
            *scratch = ns;
            *scap = nc;
        }
        if (!try_merge(vert, &w[p], i, &w[q], j, *scratch))
            continue;
        for (int k = 0; k < w[p].n; k++)
            edge_map_put(em, w[p].v[k], w[p].v[(k + 1) % w[p].n], p);
        merges++;
        i = -1; /* the edge list changed: scan it again */
    }
    return merges;
}

static sp_status rebuild_mesh(sp_context *ctx, sp_mesh *m, const wpoly *w,
                              int nw)
{
    int np = 0, ni = 0;
    for (int p = 0; p < nw; p++)
        if (w[p].n) {
            np++;
            ni += w[p].n;
        }
    int *start = malloc((size_t)(np ? np : 1) * sizeof(int));
    int *count = malloc((size_t)(np ? np : 1) * sizeof(int));
    int *index = malloc((size_t)(ni ? ni : 1) * sizeof(int));
    if (!start || !count || !index) {
        free(start);
        free(count);
        free(index);
        return sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (merge)");
    }
    int k = 0, o = 0;
    for (int p = 0; p < nw; p++) {
        if (!w[p].n)
            continue;
        start[k] = o;
        count[k] = w[p].n;
        memcpy(index + o, w[p].v, (size_t)w[p].n * sizeof(int));
        o += w[p].n;
        k++;
    }
    free(m->poly_start);
    free(m->poly_count);
    free(m->index);
    m->poly_start = start;
    m->poly_count = count;
    m->index = index;
    m->npolys = np;
    sp_mesh_compute_normals(m); /* pnormal keeps its (larger) allocation */
    return SP_OK;
}

sp_status sp_mesh_merge_coplanar(sp_context *ctx, sp_mesh *m, double tol_mm)
{
    int nw = m->npolys;
    wpoly *w = calloc((size_t)(nw ? nw : 1), sizeof *w);
    edge_map em = {0};
    int *scratch = NULL, scap = 0;
    sp_status s = SP_OK;
    if (!w || !edge_map_init(&em, (size_t)(m->npolys ? m->poly_start[nw - 1] + m->poly_count[nw - 1] : 0))) {
        s = sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (merge)");
        goto done;
    }
    for (int p = 0; p < nw; p++) {
        w[p].n = w[p].cap = m->poly_count[p];
        w[p].v = malloc((size_t)w[p].n * sizeof(int));
        if (!w[p].v) {
            s = sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (merge)");
            goto done;
        }
        memcpy(w[p].v, m->index + m->poly_start[p], (size_t)w[p].n * sizeof(int));
        for (int i = 0; i < w[p].n; i++)
            edge_map_put(&em, w[p].v[i], w[p].v[(i + 1) % w[p].n], p);
    }
    /* Passes until nothing merges: a grown polygon may now fit a
     * neighbour that an earlier polygon of the pass could not take. */
    for (int merged = 1; merged;) {
        merged = 0;
        for (int p = 0; p < nw; p++) {
            if (!w[p].n)
                continue;
            int k = grow_polygon(m->vert, w, p, &em, tol_mm, &scratch, &scap);
            if (k < 0) {
                s = sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (merge)");
                goto done;
            }
            merged += k;
        }
    }
    s = rebuild_mesh(ctx, m, w, nw);
done:
    for (int p = 0; w && p < nw; p++)
        free(w[p].v);
    free(w);
    free(scratch);
    edge_map_free(&em);
    return s;
}
