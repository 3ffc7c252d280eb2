/*
 * dense_contour.c -- an object's obstructor masks in one scanplane ->
 * contours (chains of masks meeting end to end).
 *
 * Method: the 2n mask ends are sorted by (x, z) and equal ones are one
 * node: faces that share an edge give bit-identical crossing points
 * (src/slice/slice_masks.c computes a crossing with the edge's ends in a
 * fixed order), so on a manifold mesh each node of the cross-section joins
 * exactly two masks.  Ends left alone are joined to another lone end within
 * DN_NODE_TOL_MM in x and z (faces that do not share vertices).  Chains are
 * traced from every node that does not (open ends, branch points), then
 * the remaining masks form closed loops.
 *
 * Canonical form, so that points do not depend on the order in which the
 * masks were produced and stay put in model space when the object moves
 * without changing its cross-section (e.g. slides sideways): a loop starts
 * at the node of lexicographically smallest model-space position and runs
 * with positive signed area  sum (x_i z_{i+1} - x_{i+1} z_i) > 0 in world
 * (x, z); an open chain starts at the end of smaller model position.
 */
#include "dense/dense_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void dn_line_free(dn_line *l)
{
    if (!l)
        return;
    free(l->contours);
    free(l->steps);
    memset(l, 0, sizeof *l);
}

sp_vec3 dn_model_end(const sp_mask_edge *me, int e, const sp_mesh *model)
{
    sp_vec3 a = model->vert[me->v[e][0]], b = model->vert[me->v[e][1]];
    double t = me->t[e];
    return (sp_vec3){a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

void dn_step_start(const sp_mask *v, dn_step s, double *x, double *z)
{
    const sp_mask *m = &v[s.mask];
    *x = s.rev ? m->x1 : m->x0;
    *z = s.rev ? m->z1 : m->z0;
}

void dn_step_end(const sp_mask *v, dn_step s, double *x, double *z)
{
    const sp_mask *m = &v[s.mask];
    *x = s.rev ? m->x0 : m->x1;
    *z = s.rev ? m->z0 : m->z1;
}

/* Lexicographic order of model positions on a grid of 2^-24 model units,
 * so that rounding (one node's y computed from different edges) does not
 * decide between nodes that differ in x or z. */
static int vec_less(sp_vec3 a, sp_vec3 b)
{
    const double q = 16777216.0;
    double ax = nearbyint(a.x * q), bx = nearbyint(b.x * q);
    if (ax != bx)
        return ax < bx;
    double ay = nearbyint(a.y * q), by = nearbyint(b.y * q);
    if (ay != by)
        return ay < by;
    return nearbyint(a.z * q) < nearbyint(b.z * q);
}

typedef struct end_rec {
    double x, z;
    int id; /* 2 * (slot in idx) + end */
} end_rec;

static int cmp_end(const void *pa, const void *pb)
{
    const end_rec *a = pa, *b = pb;
    if (a->x != b->x)
        return a->x < b->x ? -1 : 1;
    if (a->z != b->z)
        return a->z < b->z ? -1 : 1;
    return a->id - b->id;
}

/* Working state of one chaining. */
typedef struct chainer {
    const sp_mask *v;
    const sp_mask_edge *ve;
    const int *idx;
    int n, nnodes;
    int *node_of;   /* [2n] end id -> node                         */
    int *deg;       /* [nnodes]                                     */
    int *inc_start; /* [nnodes + 1] CSR offsets into inc            */
    int *inc;       /* [2n] end ids incident to each node           */
    unsigned char *used; /* [n] slot already in a contour          */
} chainer;

/* Nodes.  Ends sorted by (x, z): faces that share an edge give bit-identical
 * ends, so equal neighbours in that order are one node (linear).  The ends
 * left alone (open boundaries, or faces whose shared ends differ by
 * rounding) are then joined to another lone end within the tolerance in x
 * and z, looking back along x among the lone ones only. */
static sp_status make_nodes(chainer *c)
{
    int ne = 2 * c->n;
    end_rec *e = malloc((size_t)ne * sizeof *e);
    int *lone = malloc((size_t)ne * sizeof *lone);
    if (!e || !lone) {
        free(e);
        free(lone);
        return SP_ERR_NOMEM;
    }
    for (int s = 0; s < c->n; s++) {
        const sp_mask *m = &c->v[c->idx[s]];
        e[2 * s] = (end_rec){m->x0, m->z0, 2 * s};
        e[2 * s + 1] = (end_rec){m->x1, m->z1, 2 * s + 1};
    }
    qsort(e, (size_t)ne, sizeof *e, cmp_end);
    c->nnodes = 0;
    int nlone = 0;
    for (int i = 0; i < ne;) {
        int k = i + 1;
        while (k < ne && e[k].x == e[i].x && e[k].z == e[i].z)
            k++;
        for (int q = i; q < k; q++)
            c->node_of[e[q].id] = c->nnodes;
        if (k == i + 1)
            lone[nlone++] = i; /* index into e, in x order */
        c->nnodes++;
        i = k;
    }
    for (int a = 0; a < nlone; a++) {
        const end_rec *ea = &e[lone[a]];
        for (int b = a - 1; b >= 0 && ea->x - e[lone[b]].x <= DN_NODE_TOL_MM; b--)
            if (fabs(ea->z - e[lone[b]].z) <= DN_NODE_TOL_MM) {
                c->node_of[ea->id] = c->node_of[e[lone[b]].id];
                break;
            }
    }
    free(lone);
    free(e);
    return SP_OK;
}

static sp_status make_incidence(chainer *c)
{
    int ne = 2 * c->n;
    c->deg = calloc((size_t)c->nnodes + 1, sizeof *c->deg);
    c->inc_start = calloc((size_t)c->nnodes + 2, sizeof *c->inc_start);
    c->inc = malloc((size_t)ne * sizeof *c->inc);
    if (!c->deg || !c->inc_start || !c->inc)
        return SP_ERR_NOMEM;
    for (int id = 0; id < ne; id++)
        c->deg[c->node_of[id]]++;
    for (int k = 0; k < c->nnodes; k++)
        c->inc_start[k + 1] = c->inc_start[k] + c->deg[k];
    int *fill = calloc((size_t)c->nnodes + 1, sizeof *fill);
    if (!fill)
        return SP_ERR_NOMEM;
    for (int id = 0; id < ne; id++) {
        int k = c->node_of[id];
        c->inc[c->inc_start[k] + fill[k]++] = id;
    }
    free(fill);
    return SP_OK;
}

/* Trace from `node` along slot s entered at end e; appends steps to out. */
static void trace(chainer *c, int node, int s, int e, dn_line *out, dn_contour *ct)
{
    int start = node;
    ct->first = out->nsteps;
    ct->count = 0;
    ct->closed = 0;
    for (;;) {
        c->used[s] = 1;
        out->steps[out->nsteps++] = (dn_step){c->idx[s], e};
        ct->count++;
        node = c->node_of[2 * s + (1 - e)];
        if (node == start && c->deg[node] == 2) {
            ct->closed = 1;
            return;
        }
        if (c->deg[node] != 2)
            return;
        int next = -1;
        for (int q = c->inc_start[node]; q < c->inc_start[node + 1]; q++)
            if (!c->used[c->inc[q] >> 1])
                next = c->inc[q];
        if (next < 0)
            return;
        s = next >> 1;
        e = next & 1;
    }
}

/* Reverse steps [first, first + count). */
static void reverse_steps(dn_step *st, int count)
{
    for (int i = 0, j = count - 1; i < j; i++, j--) {
        dn_step t = st[i];
        st[i] = st[j];
        st[j] = t;
    }
    for (int i = 0; i < count; i++)
        st[i].rev = !st[i].rev;
}

static void rotate_steps(dn_step *st, int count, int k)
{
    /* three reversals: [k..] [..k) */
    for (int pass = 0; pass < 3; pass++) {
        int a = pass == 0 ? 0 : pass == 1 ? k : 0, b = pass == 0 ? k : pass == 1 ? count : count;
        for (int i = a, j = b - 1; i < j; i++, j--) {
            dn_step t = st[i];
            st[i] = st[j];
            st[j] = t;
        }
    }
}

static sp_vec3 step_start_model(const chainer *c, dn_step s, const sp_mesh *model)
{
    return dn_model_end(&c->ve[s.mask], dn_start_end(s), model);
}

/* A loop: start at the smallest model-space node, positive area. */
static void canonical_loop(const chainer *c, dn_step *st, int count, const sp_mesh *model)
{
    double area = 0;
    for (int i = 0; i < count; i++) {
        double x0, z0, x1, z1;
        dn_step_start(c->v, st[i], &x0, &z0);
        dn_step_end(c->v, st[i], &x1, &z1);
        area += x0 * z1 - x1 * z0;
    }
    if (area < 0)
        reverse_steps(st, count);
    int best = 0;
    sp_vec3 bp = step_start_model(c, st[0], model);
    for (int i = 1; i < count; i++) {
        sp_vec3 p = step_start_model(c, st[i], model);
        if (vec_less(p, bp))
            bp = p, best = i;
    }
    rotate_steps(st, count, best);
}

static void canonical_open(const chainer *c, dn_step *st, int count, const sp_mesh *model)
{
    dn_step last = st[count - 1];
    sp_vec3 a = step_start_model(c, st[0], model);
    sp_vec3 b = dn_model_end(&c->ve[last.mask], 1 - dn_start_end(last), model);
    if (vec_less(b, a))
        reverse_steps(st, count);
}

static double step_length(const sp_mask *m) { return hypot(m->x1 - m->x0, m->z1 - m->z0); }

static void chainer_free(chainer *c)
{
    free(c->node_of);
    free(c->deg);
    free(c->inc_start);
    free(c->inc);
    free(c->used);
}

sp_status dn_chain(const sp_mask *v, const sp_mask_edge *ve, const int *idx, int n,
                   const sp_mesh *model, dn_line *out)
{
    memset(out, 0, sizeof *out);
    if (n <= 0)
        return SP_OK;
    chainer c;
    memset(&c, 0, sizeof c);
    c.v = v, c.ve = ve, c.idx = idx, c.n = n;
    c.node_of = malloc((size_t)2 * n * sizeof *c.node_of);
    c.used = calloc((size_t)n, 1);
    out->steps = malloc((size_t)n * sizeof *out->steps);
    out->contours = malloc((size_t)n * sizeof *out->contours);
    sp_status st = c.node_of && c.used && out->steps && out->contours ? make_nodes(&c)
                                                                       : SP_ERR_NOMEM;
    if (!st)
        st = make_incidence(&c);
    if (st) {
        chainer_free(&c);
        dn_line_free(out);
        return st;
    }
    /* open chains from every node that is not a plain pass-through */
    for (int node = 0; node < c.nnodes; node++) {
        if (c.deg[node] == 2)
            continue;
        for (int q = c.inc_start[node]; q < c.inc_start[node + 1]; q++) {
            int id = c.inc[q];
            if (c.used[id >> 1])
                continue;
            dn_contour *ct = &out->contours[out->ncontours++];
            trace(&c, node, id >> 1, id & 1, out, ct);
        }
    }
    for (int s = 0; s < n; s++) /* the rest: closed loops */
        if (!c.used[s]) {
            dn_contour *ct = &out->contours[out->ncontours++];
            trace(&c, c.node_of[2 * s], s, 0, out, ct);
        }
    for (int k = 0; k < out->ncontours; k++) {
        dn_contour *ct = &out->contours[k];
        dn_step *stp = out->steps + ct->first;
        if (ct->closed)
            canonical_loop(&c, stp, ct->count, model);
        else
            canonical_open(&c, stp, ct->count, model);
        ct->length = 0;
        for (int i = 0; i < ct->count; i++)
            ct->length += step_length(&v[stp[i].mask]);
    }
    chainer_free(&c);
    return SP_OK;
}
