/*
 * weld.c -- weld the vertices of a mesh by position.
 *
 * Model files often carry one vertex per face corner (STL always; PLY and
 * 3DS exports split vertices at smoothing groups and texture seams), so
 * faces do not know their neighbours: the coplanar merge cannot rejoin a
 * triangulated quad, and the area-weighted vertex normal of a corner is
 * just its own face's normal (faceted shading).  Welding makes every group
 * of vertices closer than a tolerance one vertex.
 *
 * Method: a uniform grid of cells of side tol, hashed.  Vertices are taken
 * in index order; each is compared with the representatives already stored
 * in its cell and the 26 around it (every point within tol of it lies in
 * those), joins the first representative within tol (Euclidean), or becomes
 * a representative itself.  Comparing with representatives only (not with
 * every welded vertex) keeps a chain of points each within tol of the next
 * from collapsing into one, and makes the result independent of hashing
 * order: it depends only on the vertex order.  O(n) expected time.
 *
 * Faces are then re-indexed; a corner equal to the one before it (an edge
 * welded to zero length) is removed, and a face left with fewer than three
 * corners, or with a corner repeated, is dropped (counted for the caller).
 */
#include "scene/scene_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int64_t *key;   /* packed cell coordinates, INT64_MIN: empty  */
    int *head;      /* first representative in the cell          */
    size_t mask;
} cell_map;

static uint64_t mix(uint64_t k)
{
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    k *= 0xc4ceb9fe1a85ec53ULL;
    k ^= k >> 33;
    return k;
}

/* 21 bits per axis after wrapping: distinct neighbouring cells never
 * collide, far cells that wrap onto the same key share a chain, which only
 * costs distance checks. */
static int64_t cell_key(int64_t ix, int64_t iy, int64_t iz)
{
    const int64_t m = (1 << 21) - 1;
    return ((ix & m) << 42) | ((iy & m) << 21) | (iz & m);
}

static int cell_map_init(cell_map *c, int n)
{
    size_t cap = 16;
    while (cap < 2 * (size_t)n + 16)
        cap *= 2;
    c->key = malloc(cap * sizeof *c->key);
    c->head = malloc(cap * sizeof *c->head);
    c->mask = cap - 1;
    if (!c->key || !c->head)
        return 0;
    for (size_t i = 0; i < cap; i++)
        c->key[i] = INT64_MIN;
    return 1;
}

/* The slot of key k (found or empty). */
static size_t cell_slot(const cell_map *c, int64_t k)
{
    size_t h = mix((uint64_t)k) & c->mask;
    while (c->key[h] != INT64_MIN && c->key[h] != k)
        h = (h + 1) & c->mask;
    return h;
}

/* Grid coordinate of x, clamped so that far-away coordinates stay
 * representable (they then share cells, which is only slower). */
static int64_t grid(double x, double inv)
{
    double g = floor(x * inv);
    if (g > 1e15)
        g = 1e15;
    if (g < -1e15)
        g = -1e15;
    return (int64_t)g;
}

static double dist2(sp_vec3 a, sp_vec3 b)
{
    double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return dx * dx + dy * dy + dz * dz;
}

/* The representative within tol of vertex v among the 27 cells around it,
 * or -1.  `next` chains the representatives of a cell. */
static int find_rep(const cell_map *c, const sp_vec3 *vert, const int *next, sp_vec3 p,
                    double inv, double tol2)
{
    int64_t gx = grid(p.x, inv), gy = grid(p.y, inv), gz = grid(p.z, inv);
    int best = -1;
    for (int dx = -1; dx <= 1; dx++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dz = -1; dz <= 1; dz++) {
                size_t h = cell_slot(c, cell_key(gx + dx, gy + dy, gz + dz));
                if (c->key[h] == INT64_MIN)
                    continue;
                for (int r = c->head[h]; r >= 0; r = next[r])
                    if (dist2(vert[r], p) <= tol2 && (best < 0 || r < best))
                        best = r; /* the earliest: independent of cell order */
            }
    return best;
}

/* rep[v]: the vertex v is welded to (itself when it represents). */
static sp_status cluster(sp_context *ctx, const sp_mesh *m, double tol, int *rep)
{
    cell_map c = {0};
    int *next = malloc((size_t)(m->nverts ? m->nverts : 1) * sizeof *next);
    if (!next || !cell_map_init(&c, m->nverts)) {
        free(next);
        free(c.key);
        free(c.head);
        return sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (vertex welding)");
    }
    double inv = 1.0 / tol, tol2 = tol * tol;
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 p = m->vert[v];
        int r = find_rep(&c, m->vert, next, p, inv, tol2);
        rep[v] = r >= 0 ? r : v;
        if (r >= 0)
            continue;
        size_t h = cell_slot(&c, cell_key(grid(p.x, inv), grid(p.y, inv), grid(p.z, inv)));
        if (c.key[h] == INT64_MIN) {
            c.key[h] = cell_key(grid(p.x, inv), grid(p.y, inv), grid(p.z, inv));
            c.head[h] = -1;
        }
        next[v] = c.head[h];
        c.head[h] = v;
    }
    free(next);
    free(c.key);
    free(c.head);
    return SP_OK;
}

/* Re-index the faces through newidx in place; drop the degenerate ones. */
static int reindex_faces(sp_mesh *m, const int *newidx)
{
    int out = 0, o = 0, dropped = 0;
    for (int p = 0; p < m->npolys; p++) {
        int start = m->poly_start[p], n = m->poly_count[p], k = 0;
        for (int i = 0; i < n; i++) {
            int v = newidx[m->index[start + i]];
            if (k == 0 || m->index[o + k - 1] != v)
                m->index[o + k++] = v; /* o + k <= start + i: in place is safe */
        }
        while (k > 1 && m->index[o + k - 1] == m->index[o])
            k--; /* the closing edge welded away */
        int repeated = 0;
        for (int i = 0; i < k && !repeated; i++)
            for (int j = i + 1; j < k && !repeated; j++)
                repeated = m->index[o + i] == m->index[o + j];
        if (k < 3 || repeated) {
            dropped++;
            continue;
        }
        m->poly_start[out] = o;
        m->poly_count[out] = k;
        o += k;
        out++;
    }
    m->npolys = out;
    return dropped;
}

sp_status sp_mesh_weld(sp_context *ctx, sp_mesh *m, double tol_mm, int *welded,
                       int *dropped)
{
    if (welded)
        *welded = 0;
    if (dropped)
        *dropped = 0;
    if (!(tol_mm > 0) || m->nverts == 0)
        return SP_OK;
    int *rep = malloc((size_t)m->nverts * sizeof *rep);
    int *newidx = malloc((size_t)m->nverts * sizeof *newidx);
    if (!rep || !newidx) {
        free(rep);
        free(newidx);
        return sp_fail(ctx, SP_ERR_NOMEM, "mesh: out of memory (vertex welding)");
    }
    sp_status s = cluster(ctx, m, tol_mm, rep);
    int nv = 0;
    for (int v = 0; !s && v < m->nverts; v++) {
        if (rep[v] == v) {
            m->vert[nv] = m->vert[v]; /* nv <= v: compacting in place */
            newidx[v] = nv++;
        } else {
            newidx[v] = newidx[rep[v]]; /* rep[v] < v, already numbered */
        }
    }
    if (!s) {
        if (welded)
            *welded = m->nverts - nv;
        m->nverts = nv;
        int d = reindex_faces(m, newidx);
        if (dropped)
            *dropped = d;
        if (m->vnormal && m->pnormal)
            sp_mesh_compute_normals(m);
    }
    free(rep);
    free(newidx);
    return s;
}
