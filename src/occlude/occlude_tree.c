/*
 * occlude_tree.c -- builds the per-scanplane mask hierarchy of the fast
 * occlusion path (occlude_tree.h; the method is in occlude_fast.c).
 *
 * 1. Chains.  A mask is a chain candidate when both ends are at z <= 0 and
 *    its length, computed exactly as sp_mask_shadow computes it, exceeds
 *    geom_eps_mm (so sp_mask_shadow never skips it as degenerate or clips
 *    it at the hologram plane).  The 2n ends of the candidates go into a hash
 *    table keyed by their exact (x, z) (slots of one int each, so that the
 *    probes stay in L1); exactly two equal ends of two different masks at
 *    one point link them.  Chains are walked from every free end, in mask order, then the
 *    remaining closed loops: the order is fixed by the input, not by the
 *    thread count.  The stored masks are not reoriented (sp_mask_shadow's
 *    rounding depends on the order of the ends); the chain order is kept in
 *    the node representatives only.
 * 2. Tree.  Each chain (and each mask that is in no chain) is an item; items
 *    are split recursively at the median of their bounding-box centres along
 *    the longer axis; an item's chain becomes a balanced binary tree over its
 *    masks in chain order.  Leaves hold one mask; n masks give 2n - 1 nodes.
 * 3. Arrays by position for the per-group work of occlude_fast.c: the ends
 *    and lengths of the masks (contiguous, so that the group-wide case-2 test
 *    vectorises), the end of each run of linked masks (runs are cut from
 *    candidate blocks without listing their masks), and each chain's
 *    vertices in chain order (a fast piece's vertices are a slice of them).
 * Cost O(n log n) per scanplane, memory O(n).
 */
#include "occlude/occlude_internal.h"
#include "occlude/occlude_tree.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct seq_rec {
    int mask, flip; /* flip: the chain runs from end 1 to end 0 of the mask */
} seq_rec;

typedef struct item {
    int start, count; /* seq[start .. start+count-1]                        */
    int chain;        /* 1: a chain (of >= 1 masks); 0: a lone non-chain mask */
    double cx, cz;    /* centre of its bounding box                          */
} item;

typedef struct build_scratch {
    int *slot;      /* 4 cap: the table of mask ends keyed by their exact
                       (x, z): the first end met there (2 mask + end), or
                       -1; all -1 between builds.  Ints, not the ends' data:
                       8 KB at 512 masks, so that the probes stay in L1   */
    int *used;      /* 2 cap: the slots a build filled (to scan and empty) */
    int *count;     /* 2 cap, per first end: the ends at its point         */
    int *second;    /* 2 cap, per first end: the second end there          */
    double *len;    /* cap: the input masks' lengths (occ_mask_len)         */
    int *nb;      /* 2 per mask: neighbouring mask at end 0 / 1, or -1     */
    int *nbend;   /* the neighbour's end that meets it                      */
    char *kind;   /* 0 wild, 1 chain candidate, 2 other                     */
    seq_rec *seq;
    item *items;
    int cap;
} build_scratch;

static void scratch_free(build_scratch *s)
{
    if (!s)
        return;
    free(s->slot);
    free(s->used);
    free(s->count);
    free(s->second);
    free(s->len);
    free(s->nb);
    free(s->nbend);
    free(s->kind);
    free(s->seq);
    free(s->items);
    free(s);
}

void occ_tree_free(occ_tree *t)
{
    if (!t)
        return;
    free(t->mask);
    free(t->len);
    free(t->link);
    free(t->node);
    free(t->pp);
    free(t->ppnext);
    free(t->ax);
    free(t->az);
    free(t->bx);
    free(t->bz);
    free(t->vfirst);
    free(t->runend);
    free(t->vx);
    free(t->vz);
    scratch_free(t->scratch);
    memset(t, 0, sizeof *t);
}

size_t occ_tree_bytes(const occ_tree *t)
{
    size_t b = (size_t)t->cap_mask * sizeof(sp_mask) + (size_t)t->cap_len * sizeof(double) +
               (size_t)t->cap_link +
               (size_t)t->cap_node * sizeof(occ_node) +
               (size_t)t->cap_pp * sizeof(occ_poly_pos) + (size_t)t->cap_ppnext * sizeof(int) +
               (size_t)t->cap_soa * (4 * sizeof(double) + 2 * sizeof(int)) +
               (size_t)t->cap_vert * 2 * sizeof(double);
    if (t->scratch)
        b += (size_t)t->cap_scratch * (4 * sizeof(int) + 10 * sizeof(int) + sizeof(double) + 1 +
                                       sizeof(seq_rec) + sizeof(item));
    return b;
}

static int grow(void **p, int *cap, int n, size_t elem)
{
    if (n <= *cap)
        return 0;
    int c = *cap ? *cap : 64;
    while (c < n) {
        if (c > (1 << 28))
            return 1;
        c *= 2;
    }
    void *q = realloc(*p, (size_t)c * elem);
    if (!q)
        return 1;
    *p = q;
    *cap = c;
    return 0;
}

static sp_status reserve(occ_tree *t, int n)
{
    if (!t->scratch) {
        t->scratch = calloc(1, sizeof(build_scratch));
        if (!t->scratch)
            return SP_ERR_NOMEM;
    }
    build_scratch *s = t->scratch;
    int need = n > 0 ? n : 1;
    if (need > s->cap) {
        int c = s->cap ? s->cap : 64;
        while (c < need) {
            if (c > (1 << 27))
                return SP_ERR_NOMEM;
            c *= 2;
        }
        if (!(OCC_GROW(s->slot, 4 * (size_t)c) && OCC_GROW(s->used, 2 * (size_t)c) &&
              OCC_GROW(s->count, 2 * (size_t)c) && OCC_GROW(s->second, 2 * (size_t)c) &&
              OCC_GROW(s->len, c) &&
              OCC_GROW(s->nb, 2 * (size_t)c) &&
              OCC_GROW(s->nbend, 2 * (size_t)c) && OCC_GROW(s->kind, c) &&
              OCC_GROW(s->seq, c) && OCC_GROW(s->items, c)))
            return SP_ERR_NOMEM;
        for (size_t h = 0; h < 4 * (size_t)c; h++) /* kept empty from here on */
            s->slot[h] = -1;
        s->cap = c;
        t->cap_scratch = c;
    }
    if (grow((void **)&t->mask, &t->cap_mask, need, sizeof *t->mask) ||
        grow((void **)&t->len, &t->cap_len, need, sizeof *t->len) ||
        grow((void **)&t->link, &t->cap_link, need, sizeof *t->link) ||
        grow((void **)&t->node, &t->cap_node, 2 * need, sizeof *t->node) ||
        grow((void **)&t->pp, &t->cap_pp, 2 * need, sizeof *t->pp) ||
        grow((void **)&t->ppnext, &t->cap_ppnext, need, sizeof *t->ppnext))
        return SP_ERR_NOMEM;
    if (need > t->cap_soa) {
        if (!(OCC_GROW(t->ax, need) && OCC_GROW(t->az, need) && OCC_GROW(t->bx, need) &&
              OCC_GROW(t->bz, need) && OCC_GROW(t->vfirst, need) &&
              OCC_GROW(t->runend, need)))
            return SP_ERR_NOMEM;
        t->cap_soa = need;
    }
    if (2 * need > t->cap_vert) { /* at most one vertex more than masks per chain */
        if (!(OCC_GROW(t->vx, 2 * need) && OCC_GROW(t->vz, 2 * need)))
            return SP_ERR_NOMEM;
        t->cap_vert = 2 * need;
    }
    return SP_OK;
}

/* fmin / fmax without the library call: no NaN reaches the tree (a mask
 * with a non-finite coordinate is wild, kept out of it). */
static inline double tmin(double a, double b) { return a < b ? a : b; }
static inline double tmax(double a, double b) { return a > b ? a : b; }

/* The length as sp_mask_shadow computes it (same operations, same order). */
static double mask_len(const sp_mask *m) { return occ_mask_len(m); }

static int wild(const sp_mask *m)
{
    const double big = 1e12;
    return !(fabs(m->x0) <= big && fabs(m->z0) <= big && fabs(m->x1) <= big &&
             fabs(m->z1) <= big);
}

static unsigned long long mix(unsigned long long h)
{
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ULL;
    return h ^ (h >> 33);
}

/* Slot of the point (x, z) in a table of 2^bits slots: multiplicative
 * hashing of the coordinates' bit patterns, the top bits of the product
 * (they depend on every bit of the input, also for coordinates whose low
 * mantissa bits are zero). */
static unsigned long long hash_xz(double x, double z, int bits)
{
    unsigned long long a, b;
    x += 0.0, z += 0.0; /* -0 and +0 compare equal: hash them alike */
    memcpy(&a, &x, sizeof a);
    memcpy(&b, &z, sizeof b);
    return ((a ^ (b * 0xc2b2ae3d27d4eb4fULL)) * 0x9e3779b97f4a7c15ULL) >> (64 - bits);
}

static double end_x(const sp_mask *m, int e) { return e & 1 ? m[e >> 1].x1 : m[e >> 1].x0; }
static double end_z(const sp_mask *m, int e) { return e & 1 ? m[e >> 1].z1 : m[e >> 1].z0; }

/* Records end e (2 mask + end) of the masks m in the table (2^bits slots);
 * returns the slot when e is the first end at its point, else -1. */
static long long put_end(build_scratch *s, const sp_mask *m, int bits, int e)
{
    double x = end_x(m, e), z = end_z(m, e);
    unsigned long long size_mask = (1ULL << bits) - 1, h = hash_xz(x, z, bits);
    int f;
    while ((f = s->slot[h]) >= 0 && !(end_x(m, f) == x && end_z(m, f) == z))
        h = (h + 1) & size_mask;
    if (f < 0) {
        s->slot[h] = e;
        s->count[e] = 1;
        return (long long)h;
    }
    if (s->count[f]++ == 1)
        s->second[f] = e;
    return -1;
}

/* Links the ends of chain candidates that meet exactly two at a point
 * (a hash table keyed by the exact coordinates: O(n); only the slots
 * filled are scanned, then emptied again for the next build). */
static void link_ends(build_scratch *s, const sp_mask *m, int n)
{
    int bits = 1;
    while ((1ULL << bits) < 4 * (unsigned long long)n)
        bits++;
    int nused = 0;
    for (int i = 0; i < n; i++) {
        s->nb[2 * i] = s->nb[2 * i + 1] = -1;
        if (s->kind[i] != 1)
            continue;
        long long h0 = put_end(s, m, bits, 2 * i);
        long long h1 = put_end(s, m, bits, 2 * i + 1);
        if (h0 >= 0)
            s->used[nused++] = (int)h0;
        if (h1 >= 0)
            s->used[nused++] = (int)h1;
    }
    for (int u = 0; u < nused; u++) {
        int *sl = &s->slot[s->used[u]], f = *sl, g = s->second[f];
        *sl = -1;
        if (s->count[f] != 2 || f >> 1 == g >> 1)
            continue; /* not exactly two, or both ends of one mask */
        s->nb[f] = g >> 1, s->nbend[f] = g & 1;
        s->nb[g] = f >> 1, s->nbend[g] = f & 1;
    }
}

/* Appends the chain through mask i entered at end e_in to seq; returns its
 * length.  kind 1 -> 3 marks a mask as used. */
static int walk(build_scratch *s, int i, int e_in, int at)
{
    int n = 0;
    while (i >= 0 && s->kind[i] == 1) {
        s->kind[i] = 3;
        s->seq[at + n++] = (seq_rec){i, e_in == 1};
        int e_out = 1 - e_in;
        int next = s->nb[2 * i + e_out];
        e_in = next >= 0 ? s->nbend[2 * i + e_out] : 0;
        i = next;
    }
    return n;
}

static void item_centre(const sp_mask *m, const seq_rec *q, int count, item *it)
{
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, z0 = HUGE_VAL, z1 = -HUGE_VAL;
    for (int k = 0; k < count; k++) {
        const sp_mask *a = &m[q[k].mask];
        x0 = tmin(x0, tmin(a->x0, a->x1)), x1 = tmax(x1, tmax(a->x0, a->x1));
        z0 = tmin(z0, tmin(a->z0, a->z1)), z1 = tmax(z1, tmax(a->z0, a->z1));
    }
    it->cx = 0.5 * (x0 + x1);
    it->cz = 0.5 * (z0 + z1);
}

/* Chains and lone masks as items; returns the number of items. */
static int make_items(build_scratch *s, const sp_mask *m, int n)
{
    int ni = 0, at = 0;
    for (int pass = 0; pass < 2; pass++) /* open chains first, then loops */
        for (int i = 0; i < n; i++) {
            if (s->kind[i] != 1)
                continue;
            int e_in;
            if (s->nb[2 * i] < 0)
                e_in = 0;
            else if (s->nb[2 * i + 1] < 0)
                e_in = 1;
            else if (pass == 1)
                e_in = 0;
            else
                continue;
            int len = walk(s, i, e_in, at);
            s->items[ni++] = (item){at, len, 1, 0, 0};
            at += len;
        }
    for (int i = 0; i < n; i++)
        if (s->kind[i] == 2) {
            s->seq[at] = (seq_rec){i, 0};
            s->items[ni++] = (item){at++, 1, 0, 0, 0};
        }
    for (int k = 0; k < ni; k++)
        item_centre(m, s->seq + s->items[k].start, s->items[k].count, &s->items[k]);
    return ni;
}

static void box_union(occ_node *n, const occ_node *a, const occ_node *b)
{
    n->x0 = tmin(a->x0, b->x0), n->x1 = tmax(a->x1, b->x1);
    n->z0 = tmin(a->z0, b->z0), n->z1 = tmax(a->z1, b->z1);
}

static int new_leaf(occ_tree *t, const sp_mask *src, const build_scratch *s, seq_rec q,
                    int chain)
{
    int pos = t->ntree++, id = t->nnode++;
    const sp_mask *m = &src[q.mask];
    t->mask[pos] = *m;
    t->len[pos] = s->len[q.mask];
    occ_node *n = &t->node[id];
    memset(n, 0, sizeof *n);
    n->x0 = tmin(m->x0, m->x1), n->x1 = tmax(m->x0, m->x1);
    n->z0 = tmin(m->z0, m->z1), n->z1 = tmax(m->z0, m->z1);
    n->lo = pos, n->hi = pos + 1;
    n->child[0] = n->child[1] = -1;
    n->chain = chain;
    if (chain) {
        double ax = q.flip ? m->x1 : m->x0, az = q.flip ? m->z1 : m->z0;
        double bx = q.flip ? m->x0 : m->x1, bz = q.flip ? m->z0 : m->z1;
        n->ltot = s->len[q.mask];
        n->rep[0][0] = ax, n->rep[0][1] = az;
        n->rep[1][0] = bx, n->rep[1][1] = bz;
        int a_left = ax <= bx;
        n->rep[2][0] = a_left ? ax : bx, n->rep[2][1] = a_left ? az : bz;
        n->rep[3][0] = a_left ? bx : ax, n->rep[3][1] = a_left ? bz : az;
    }
    return id;
}

static int new_inner(occ_tree *t, int a, int b, int chain)
{
    int id = t->nnode++;
    occ_node *n = &t->node[id];
    const occ_node *l = &t->node[a], *r = &t->node[b];
    memset(n, 0, sizeof *n);
    box_union(n, l, r);
    n->lo = l->lo, n->hi = r->hi;
    n->child[0] = a, n->child[1] = b;
    n->chain = chain;
    if (chain) {
        n->ltot = l->ltot + r->ltot;
        memcpy(n->rep[0], l->rep[0], sizeof n->rep[0]);
        memcpy(n->rep[1], r->rep[1], sizeof n->rep[1]);
        const double *mn = l->rep[2][0] <= r->rep[2][0] ? l->rep[2] : r->rep[2];
        const double *mx = l->rep[3][0] >= r->rep[3][0] ? l->rep[3] : r->rep[3];
        n->rep[2][0] = mn[0], n->rep[2][1] = mn[1];
        n->rep[3][0] = mx[0], n->rep[3][1] = mx[1];
    }
    return id;
}

/* A balanced tree over seq[a .. b-1] of one chain (leaves in chain order). */
static int build_chain(occ_tree *t, const sp_mask *src, const build_scratch *s, int a, int b,
                       int chain)
{
    if (b - a == 1)
        return new_leaf(t, src, s, s->seq[a], chain);
    int mid = a + (b - a) / 2;
    int l = build_chain(t, src, s, a, mid, chain);
    int r = build_chain(t, src, s, mid, b, chain);
    return new_inner(t, l, r, chain);
}

static int cmp_cx(const void *pa, const void *pb)
{
    const item *a = pa, *b = pb;
    if (a->cx != b->cx)
        return a->cx < b->cx ? -1 : 1;
    return a->start - b->start;
}

static int cmp_cz(const void *pa, const void *pb)
{
    const item *a = pa, *b = pb;
    if (a->cz != b->cz)
        return a->cz < b->cz ? -1 : 1;
    return a->start - b->start;
}

/* The positions first .. ntree-1 just built from seq (one item): their SoA
 * ends, and for a chain its vertices in chain order (each shared end once,
 * the very coordinates of the masks' ends). */
static void chain_vertices(occ_tree *t, const sp_mask *src, const seq_rec *seq, int first,
                           int chain)
{
    for (int pos = first; pos < t->ntree; pos++) {
        const sp_mask *m = &t->mask[pos];
        t->ax[pos] = m->x0, t->az[pos] = m->z0, t->bx[pos] = m->x1, t->bz[pos] = m->z1;
        t->vfirst[pos] = -1;
        t->runend[pos] = chain ? t->ntree : pos + 1;
    }
    if (!chain)
        return;
    for (int pos = first; pos < t->ntree; pos++) {
        seq_rec q = seq[pos - first];
        const sp_mask *m = &src[q.mask];
        if (pos == first) { /* the entry vertex of the chain */
            t->vx[t->nvert] = q.flip ? m->x1 : m->x0;
            t->vz[t->nvert++] = q.flip ? m->z1 : m->z0;
        }
        t->vfirst[pos] = t->nvert - 1;
        t->vx[t->nvert] = q.flip ? m->x0 : m->x1;
        t->vz[t->nvert++] = q.flip ? m->z0 : m->z1;
    }
}

/* Median split of items[a .. b-1]; depth is O(log n) since each split
 * halves the items and a chain's own tree is balanced. */
static int build_items(occ_tree *t, const sp_mask *src, const build_scratch *s, item *it,
                       int a, int b)
{
    if (b - a == 1) {
        int first = t->ntree, id = build_chain(t, src, s, it[a].start,
                                               it[a].start + it[a].count, it[a].chain);
        for (int pos = first; pos < t->ntree; pos++) /* chain order: consecutive */
            t->link[pos] = it[a].chain && pos + 1 < t->ntree;
        chain_vertices(t, src, s->seq + it[a].start, first, it[a].chain);
        return id;
    }
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, z0 = HUGE_VAL, z1 = -HUGE_VAL;
    for (int k = a; k < b; k++) {
        x0 = tmin(x0, it[k].cx), x1 = tmax(x1, it[k].cx);
        z0 = tmin(z0, it[k].cz), z1 = tmax(z1, it[k].cz);
    }
    qsort(it + a, (size_t)(b - a), sizeof *it, x1 - x0 >= z1 - z0 ? cmp_cx : cmp_cz);
    int mid = a + (b - a) / 2;
    int l = build_items(t, src, s, it, a, mid);
    int r = build_items(t, src, s, it, mid, b);
    return new_inner(t, l, r, 0);
}

static unsigned long long poly_slot(const occ_tree *t, int polygon)
{
    unsigned long long h = mix((unsigned long long)polygon + 1) & (unsigned long long)(t->npp - 1);
    while (t->pp[h].polygon >= 0 && t->pp[h].polygon != polygon)
        h = (h + 1) & (unsigned long long)(t->npp - 1);
    return h;
}

/* polygon -> its masks' positions, ascending (pushed front, last first). */
static void index_polygons(occ_tree *t)
{
    t->npp = 1;
    while (t->npp < 2 * t->nmask)
        t->npp *= 2;
    for (int h = 0; h < t->npp; h++)
        t->pp[h].polygon = -1;
    for (int p = t->nmask - 1; p >= 0; p--) {
        int poly = t->mask[p].polygon;
        t->ppnext[p] = -1;
        if (poly < 0)
            continue;
        occ_poly_pos *sl = &t->pp[poly_slot(t, poly)];
        t->ppnext[p] = sl->polygon == poly ? sl->pos : -1;
        sl->polygon = poly;
        sl->pos = p;
    }
}

sp_status occ_tree_build(occ_tree *t, const sp_mask *masks, int n, double eps)
{
    t->nmask = t->ntree = t->nnode = t->npp = t->nvert = 0;
    t->root = -1;
    if (n <= 0)
        return SP_OK;
    if (reserve(t, n))
        return SP_ERR_NOMEM;
    build_scratch *s = t->scratch;
    int nwild = 0;
    for (int i = 0; i < n; i++) { /* each length computed once */
        const sp_mask *m = &masks[i];
        s->len[i] = mask_len(m);
        if (wild(m))
            s->kind[i] = 0, nwild++;
        else if (m->z0 <= 0 && m->z1 <= 0 && s->len[i] > eps)
            s->kind[i] = 1;
        else
            s->kind[i] = 2;
    }
    link_ends(s, masks, n);
    int ni = make_items(s, masks, n);
    if (ni > 0)
        t->root = build_items(t, masks, s, s->items, 0, ni);
    t->nmask = t->ntree;
    for (int i = 0; i < n; i++) /* wild masks after the tree's */
        if (s->kind[i] == 0)
            t->link[t->nmask] = 0, t->len[t->nmask] = s->len[i], t->mask[t->nmask++] = masks[i];
    index_polygons(t);
    (void)nwild;
    return SP_OK;
}

int occ_tree_polygon(const occ_tree *t, int polygon)
{
    if (t->npp == 0 || polygon < 0)
        return -1;
    const occ_poly_pos *sl = &t->pp[poly_slot(t, polygon)];
    return sl->polygon == polygon ? sl->pos : -1;
}
