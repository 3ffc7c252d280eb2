/*
 * slice_masks.c -- stages 3 and 4 of OccFilt (seed Appendix A,
 * OccFiltPreProcess and OccFiltExtractObstructors): faces -> obstructor
 * masks, the segments where each face cuts each scanplane.
 *
 * Stage 3: each object's bounding box gives the range of scanplanes it
 * crosses; objects are sorted by the scanplane where they start, so each
 * scanplane visits only the objects that cross it (and, inside an object,
 * only the polygons whose own y range holds the scanplane).
 *
 * Stage 4, one polygon at height y, with s_k = y_k - y (|s_k| <= eps snaps
 * to 0, the vertex lies on the scanplane):
 *   - all s_k = 0: the face lies in the scanplane; its boundary edges are
 *     the masks (for a point outside the face they cast the face's shadow);
 *   - convex face: the cross-section {q in face : q.y = y} is the closed
 *     segment between the extreme points of {vertices with s = 0} and
 *     {edge crossings with s_a s_b < 0};
 *   - non-convex face: crossings with the usual half-open rule (s = 0 counts
 *     as above), sorted along the line and paired.
 * A crossing is computed with the edge's ends in a fixed order so that two
 * faces sharing an edge get bit-identical mask ends (their shadows abut).
 */
#include "scanplane.h"
#include "slice/slice_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct poly_info {
    int j0, j1;   /* scanplane range */
    int convex;
    double nx, nz;
} poly_info;

typedef struct obj_info {
    int mesh, j0, j1, base;
    poly_info *poly;
} obj_info;

void sp_maskset_free(sp_maskset *m)
{
    if (!m)
        return;
    for (int j = 0; j < m->nlines; j++) {
        free(m->lines[j].v);
        free(m->lines[j].edge);
    }
    free(m->lines);
    memset(m, 0, sizeof *m);
}

static sp_status push_mask(sp_mask_line *l, const sp_mask *mk, const sp_mask_edge *me)
{
    if (l->count == l->cap) {
        int cap = l->cap ? 2 * l->cap : 16;
        if (cap > (1 << 29))
            return SP_ERR_NOMEM;
        sp_mask *v = realloc(l->v, (size_t)cap * sizeof *v);
        if (!v)
            return SP_ERR_NOMEM;
        l->v = v;
        sp_mask_edge *e = realloc(l->edge, (size_t)cap * sizeof *e);
        if (!e)
            return SP_ERR_NOMEM;
        l->edge = e;
        l->cap = cap;
    }
    l->edge[l->count] = *me;
    l->v[l->count++] = *mk;
    return SP_OK;
}

/* Convex (in its own plane, normal n) when every turn has the same sign. */
static int poly_convex(const sp_mesh *m, int p, sp_vec3 n)
{
    int c = m->poly_count[p];
    if (c == 3)
        return 1;
    const int *ix = m->index + m->poly_start[p];
    double scale = fabs(n.x) + fabs(n.y) + fabs(n.z);
    for (int k = 0; k < c; k++) {
        sp_vec3 a = m->vert[ix[k]], b = m->vert[ix[(k + 1) % c]], e = m->vert[ix[(k + 2) % c]];
        sp_vec3 u = {b.x - a.x, b.y - a.y, b.z - a.z}, v = {e.x - b.x, e.y - b.y, e.z - b.z};
        double t = n.x * (u.y * v.z - u.z * v.y) + n.y * (u.z * v.x - u.x * v.z) +
                   n.z * (u.x * v.y - u.y * v.x);
        if (t < -1e-12 * scale * (fabs(u.x) + fabs(u.y) + fabs(u.z)) *
                    (fabs(v.x) + fabs(v.y) + fabs(v.z)))
            return 0;
    }
    return 1;
}

/* A point of the cut: where it is, its sort key, and the mesh edge it lies
 * on (va -> vb at parameter t; va == vb for a vertex). */
typedef struct xz {
    double x, z, key;
    int va, vb;
    double t;
} xz;

/* The point where edge a-b (vertex indices ia, ib) crosses height y, ends
 * taken in a fixed order so that both faces of a shared edge get the same
 * bits. */
static xz crossing(const sp_mesh *m, int ia, int ib, double y)
{
    sp_vec3 a = m->vert[ia], b = m->vert[ib];
    if (a.y > b.y || (a.y == b.y && (a.x > b.x || (a.x == b.x && a.z > b.z)))) {
        sp_vec3 t = a;
        a = b;
        b = t;
        int ti = ia;
        ia = ib;
        ib = ti;
    }
    double t = (y - a.y) / (b.y - a.y);
    return (xz){a.x + t * (b.x - a.x), a.z + t * (b.z - a.z), 0, ia, ib, t};
}

static xz at_vertex(const sp_mesh *m, int v)
{
    return (xz){m->vert[v].x, m->vert[v].z, 0, v, v, 0.0};
}

/* The mask between cut points p and q, and the edges they lie on. */
static void set_ends(sp_mask *mk, sp_mask_edge *me, const xz *p, const xz *q)
{
    mk->x0 = p->x, mk->z0 = p->z, mk->x1 = q->x, mk->z1 = q->z;
    me->v[0][0] = p->va, me->v[0][1] = p->vb, me->t[0] = p->t;
    me->v[1][0] = q->va, me->v[1][1] = q->vb, me->t[1] = q->t;
}

static int cmp_key(const void *pa, const void *pb)
{
    const xz *a = pa, *b = pb;
    return a->key < b->key ? -1 : a->key > b->key;
}

/* Masks of polygon p of m in the scanplane at height y. */
static sp_status polygon_masks(const sp_mesh *m, int p, const poly_info *pi,
                               int id, int object, double y, double eps,
                               sp_mask_line *out)
{
    int c = m->poly_count[p];
    const int *ix = m->index + m->poly_start[p];
    enum { MAXV = 64 };
    xz stackbuf[MAXV];
    xz *pt = c <= MAXV ? stackbuf : malloc((size_t)c * sizeof *pt);
    if (!pt)
        return SP_ERR_NOMEM;
    sp_mask mk = {0, 0, 0, 0, id, object, pi->nx, pi->nz};
    sp_mask_edge me;
    sp_status st = SP_OK;
    int on = 0, n = 0;
    for (int k = 0; k < c; k++)
        on += fabs(m->vert[ix[k]].y - y) <= eps;
    if (on == c) { /* the face lies in the scanplane */
        for (int k = 0; k < c && !st; k++) {
            xz a = at_vertex(m, ix[k]), b = at_vertex(m, ix[(k + 1) % c]);
            set_ends(&mk, &me, &a, &b);
            st = push_mask(out, &mk, &me);
        }
        goto done;
    }
    for (int k = 0; k < c; k++) {
        sp_vec3 a = m->vert[ix[k]], b = m->vert[ix[(k + 1) % c]];
        double sa = a.y - y, sb = b.y - y;
        int za = fabs(sa) <= eps, zb = fabs(sb) <= eps;
        int ia = ix[k], ib = ix[(k + 1) % c];
        if (pi->convex) {
            if (za)
                pt[n++] = at_vertex(m, ia);
            else if (!zb && (sa < 0) != (sb < 0))
                pt[n++] = crossing(m, ia, ib, y);
        } else {
            int ua = za || sa > 0, ub = zb || sb > 0; /* s = 0 counts as above */
            if (ua != ub) {
                if (za)
                    pt[n++] = at_vertex(m, ia);
                else if (zb)
                    pt[n++] = at_vertex(m, ib);
                else
                    pt[n++] = crossing(m, ia, ib, y);
            }
        }
    }
    if (n < 2)
        goto done;
    /* Order along the cut line: by x, or by z when the line runs along z. */
    double xl = pt[0].x, xh = pt[0].x, zl = pt[0].z, zh = pt[0].z;
    for (int k = 1; k < n; k++) {
        xl = fmin(xl, pt[k].x), xh = fmax(xh, pt[k].x);
        zl = fmin(zl, pt[k].z), zh = fmax(zh, pt[k].z);
    }
    int by_x = xh - xl >= zh - zl;
    for (int k = 0; k < n; k++)
        pt[k].key = by_x ? pt[k].x : pt[k].z;
    qsort(pt, (size_t)n, sizeof *pt, cmp_key);
    if (pi->convex) {
        set_ends(&mk, &me, &pt[0], &pt[n - 1]);
        if (fabs(mk.x1 - mk.x0) + fabs(mk.z1 - mk.z0) > eps)
            st = push_mask(out, &mk, &me);
    } else {
        for (int k = 0; k + 1 < n && !st; k += 2) {
            set_ends(&mk, &me, &pt[k], &pt[k + 1]);
            if (fabs(mk.x1 - mk.x0) + fabs(mk.z1 - mk.z0) > eps)
                st = push_mask(out, &mk, &me);
        }
    }
done:
    if (pt != stackbuf)
        free(pt);
    return st;
}

static int cmp_obj(const void *pa, const void *pb)
{
    const obj_info *a = pa, *b = pb;
    if (a->j0 != b->j0)
        return a->j0 < b->j0 ? -1 : 1;
    return a->mesh < b->mesh ? -1 : a->mesh > b->mesh;
}

/* Stage 3: per-object and per-polygon scanplane ranges, objects sorted by
 * the scanplane where they start (top first). */
static sp_status build_ranges(const sp_display *d, const sp_mesh *meshes,
                              int nmeshes, double eps, obj_info *obj, int threads)
{
    int base = 0;
    for (int i = 0; i < nmeshes; i++) {
        const sp_mesh *m = &meshes[i];
        obj[i] = (obj_info){i, 0, -1, base, NULL};
        base += m->npolys;
        if (m->npolys <= 0)
            continue;
        obj[i].poly = malloc((size_t)m->npolys * sizeof *obj[i].poly);
        if (!obj[i].poly)
            return SP_ERR_NOMEM;
        double ylo = HUGE_VAL, yhi = -HUGE_VAL; /* min and max are exact: any split */
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : ylo) \
    reduction(max : yhi) if (m->npolys > 2000)
        for (int p = 0; p < m->npolys; p++) {
            const int *ix = m->index + m->poly_start[p];
            double pl = HUGE_VAL, ph = -HUGE_VAL;
            for (int k = 0; k < m->poly_count[p]; k++) {
                pl = fmin(pl, m->vert[ix[k]].y);
                ph = fmax(ph, m->vert[ix[k]].y);
            }
            poly_info *pi = &obj[i].poly[p];
            sp_slice_plane_range(d, pl, ph, eps, &pi->j0, &pi->j1);
            sp_vec3 n = sp_mesh_newell(m, p);
            double h = hypot(n.x, n.z);
            pi->nx = h > 0 ? n.x / h : 0;
            pi->nz = h > 0 ? n.z / h : 0;
            pi->convex = poly_convex(m, p, n);
            ylo = fmin(ylo, pl);
            yhi = fmax(yhi, ph);
        }
        sp_slice_plane_range(d, ylo, yhi, eps, &obj[i].j0, &obj[i].j1);
    }
    qsort(obj, (size_t)nmeshes, sizeof *obj, cmp_obj);
    return SP_OK;
}

static sp_status masks_of_plane(const sp_display *d, const sp_mesh *meshes,
                                const obj_info *obj, int nobj, int j,
                                double eps, sp_mask_line *out)
{
    double y = sp_display_scanplane_y(d, j);
    for (int o = 0; o < nobj; o++) {
        if (obj[o].j0 > j)
            break; /* sorted by start: no later object has begun yet */
        if (obj[o].j1 < j)
            continue; /* wholly above this scanplane: inactive */
        const sp_mesh *m = &meshes[obj[o].mesh];
        for (int p = 0; p < m->npolys; p++) {
            const poly_info *pi = &obj[o].poly[p];
            if (j < pi->j0 || j > pi->j1)
                continue;
            sp_status st = polygon_masks(m, p, pi, obj[o].base + p, obj[o].mesh, y, eps, out);
            if (st)
                return st;
        }
    }
    return SP_OK;
}

sp_status sp_slice_masks(sp_context *ctx, const sp_display *d,
                         const sp_mesh *meshes, int nmeshes,
                         const sp_occlude_opts *o, sp_maskset *out)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < nmeshes; i++) {
        sp_status st = sp_slice_check_mesh(ctx, &meshes[i], i);
        if (st)
            return st;
    }
    out->lines = calloc((size_t)(d->scanplanes > 0 ? d->scanplanes : 1), sizeof *out->lines);
    obj_info *obj = calloc((size_t)(nmeshes > 0 ? nmeshes : 1), sizeof *obj);
    if (!out->lines || !obj) {
        free(obj);
        sp_maskset_free(out);
        return sp_fail(ctx, SP_ERR_NOMEM, "masks: out of memory");
    }
    out->nlines = d->scanplanes;
    sp_status st = build_ranges(d, meshes, nmeshes, o->geom_eps_mm, obj, sp_context_threads(ctx));
    int failed = st != SP_OK;
    size_t npolys = 0;
    for (int i = 0; i < nmeshes; i++)
        npolys += (size_t)meshes[i].npolys;
    int b0, b1; /* the band of scanplanes asked for (all by default) */
    sp_occlude_band(d, o, &b0, &b1);
    if (!failed) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(sp_context_threads(ctx)) if (npolys > 2000)
        for (int j = b0; j <= b1; j++) {
            int bad;
#pragma omp atomic read
            bad = failed;
            if (bad)
                continue;
            if (masks_of_plane(d, meshes, obj, nmeshes, j, o->geom_eps_mm, &out->lines[j])) {
#pragma omp atomic write
                failed = 1;
            }
        }
    }
    for (int i = 0; i < nmeshes; i++)
        free(obj[i].poly);
    free(obj);
    if (failed) {
        sp_maskset_free(out);
        return sp_fail(ctx, SP_ERR_NOMEM, "masks: out of memory");
    }
    return SP_OK;
}
