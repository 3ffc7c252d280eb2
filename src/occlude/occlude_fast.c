/*
 * occlude_fast.c -- exact occlusion that is not points x masks: the same
 * visible regions as the all-pairs loop (sp_occlude_point, occlude.c) for
 * every emitter, from a per-scanplane hierarchy of the masks queried once
 * per group of nearby points.  The seed (§5.2.3) abandoned exact occlusion
 * of dense points as O(n^2) and named an "adapted Z-buffer" as future work
 * (§7.3); this is a hierarchical, conservative-then-exact version of it.
 *
 * Geometry (as in occlude.c).  A point P = (px, pz), pz < 0, sees hologram
 * position h unless the segment P-(h, 0) crosses a mask of another polygon;
 * a mask A-B in front of P (both ends z > pz, z <= 0) shadows the interval
 * between proj(A) and proj(B), proj(Q) = px + (Q.x - px)(-pz)/(Q.z - pz).
 * The all-pairs answer is the union of all shadows, closed over gaps of at
 * most merge_tol (sp_extents_insert): call it U(P).  U(P) does not depend
 * on the order of insertion, so any procedure that inserts
 *   (a) the exact shadows (sp_mask_shadow) of a subset of the masks, and
 *   (b) intervals known to lie inside U(P),
 * and skips only masks whose shadow lies inside what it has inserted, ends
 * with exactly U(P): the same extent list, so the same drop decision and
 * the same visible regions, bit for bit.
 *
 * Structure (occlude_tree.c).  The masks of a scanplane are linked into
 * chains (masks sharing an end bit for bit, as the faces of a mesh do),
 * each chain gets a balanced tree in chain order, and the chains a median
 * split tree above them: 2M - 1 nodes for M masks, each with its bounding
 * box.
 *
 * Two facts make the hierarchy useful:
 *   1. Bound.  For a box of masks and a box of points, the union over both
 *      of proj is attained at corners (proj is monotone in each coordinate
 *      once the sign of Q.x - px is fixed), so two divisions bound the
 *      shadows of all masks of a node from all points of a group
 *      (shadow_bound; a box reaching behind a point gives a half-line or
 *      the whole line).
 *   2. Chains.  Consecutive masks of a chain share their end, so when all
 *      of them are in front of P their shadows [p_i, p_{i+1}] abut and
 *      their union is the interval between any two of its projected
 *      vertices.  The one exception is sp_mask_shadow's collinear rule: a
 *      mask whose line passes within geom_eps of P casts nothing.  Such a
 *      mask subtends at most eps len / g^2 radians from P when the node
 *      lies g in front of P, so all of a node's exceptions together cut at
 *      most B = 1.05 (eps L + 1e-13 n)(a_max^2 + D^2)/(a_min g^2) mm out of
 *      the union within the window (L its total length, n its masks, a the
 *      depth of the points, D the widest lateral offset to the window).
 *      With B <= merge_tol / 4 every interior cut is closed again by the
 *      merge, and the interval between the projections of the node's four
 *      representative vertices, shrunk by B and a rounding margin, lies in
 *      U(P) for every P of the group (aggregate()).
 *
 * Query, per group of up to GROUP_MAX points within GROUP_SIZE_MM (at most
 * GROUP_POLYS own polygons; consecutive in the input order when it is
 * coherent, as dense contours are, else in Morton order): a depth-first
 * walk from the root, nearer boxes first, keeps a list C of intervals
 * certain for every point of the group (the aggregates of fact 2, and the
 * points' common input gaps where some point has several regions) and a
 * list of candidate blocks.  A node is skipped when it lies wholly behind
 * every point, when its bound misses the group's window, or when its bound
 * lies inside C; a chain node of more than EMIT_K masks wholly in front of
 * the group that holds none of the group's own masks adds its aggregate to
 * C (none below one that did); a node of at most EMIT_K masks that survives
 * is a candidate block: all its masks go to the points, unwalked.  The
 * candidates, sorted by position, form runs of consecutive chain masks
 * (block_runs), cut into pieces that are case 2 of sp_mask_shadow for every
 * point of the group ("fast"), masks behind every point (dropped) and the
 * rest ("slow"; prepare_runs: one vectorised test over the tree's arrays of
 * mask ends).  A fast piece's vertices are a slice of the tree's chain
 * vertices, cut per group to those that can give the least or greatest
 * projection from some point of it (extreme_vertices).  The slow masks are
 * classified for all the group's points at once, in a grid of masks x
 * points (slow_grid: per cell the tests and projections of
 * occ_shadow_len, vectorised across the points), and their case-2 stretches
 * are formed there too (grid_stretches), leaving each point a bit mask of
 * the few masks where something happens.  A group with no candidate, no
 * certain interval and no wild mask shadows none of its points: each gets
 * its input regions within its span straight away.  Then each point starts
 * from C plus its own input gaps and adds, per fast piece, [min, max] of
 * the projections of its kept vertices (the union of its masks' shadows,
 * which abut at the shared ends, with the very values sp_mask_shadow
 * computes), and, per slow piece, its stretches and the exact shadows of
 * its masks of any other case (grid_shadows): the all-pairs loop
 * restricted to the masks that can change the answer.
 * The window of a point is the hull of its input regions within its span
 * (the span when it has none), widened by 2 merge_tol: outside the hull the
 * hologram is occluded for it already (its input gaps), beyond the span it
 * does not count, and a shadow beyond the widened window cannot reach
 * either through the merge.  The group's window is the hull of its points'.
 *
 * Cost per scanplane: O(M log M) to build; per group O(k log(M/EMIT_K))
 * nodes where k is the number of places where the occluders' union has an
 * edge (silhouettes, the group's own neighbourhood); per point O(c)
 * projections, c the group's candidate masks (about 70 on the benchmark's
 * bunny, against the M masks of the all-pairs loop), vectorised for the
 * fast pieces and the grid, but one merge per run or stretch.  Fully
 * hidden groups stop
 * as soon as C covers their spans, so the back halves of closed objects
 * cost O(log M) per group.  The worst case (every point behind a comb of M
 * gaps) is the output size, O(N M).  Memory: the tree (about 170 bytes per
 * mask), about 120 bytes per point of the line, per thread the grid (at
 * most GRID_MAX cells of 56 bytes, or one point's column) and the regions
 * of its points before they are copied into the output's per-line arena;
 * nothing is allocated per point.
 *
 * Measured (scanplane bench, docs/occlude.md): identical output to the
 * all-pairs loop on every benchmark scene; see the docs for the speed-ups.
 *
 * References: the seed, §5.2.3 and §7.3; N. Greene, M. Kass, G. Miller,
 * "Hierarchical Z-buffer visibility", SIGGRAPH 1993 (conservative
 * hierarchical culling against an occlusion structure).
 */
#include "core/nyquist.h"
#include "occlude/occlude_internal.h"
#include "occlude/occlude_tree.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Groups of at most GROUP_MAX points in a box of GROUP_SIZE_MM: with a
 * group's slow masks classified in one grid and its fast pieces cut to
 * their extreme vertices, both per group, larger groups pay: 128 points in
 * 1.4 mm against 96 in 0.7 mm, 10 % faster on three bunnies, 2 % on one,
 * alike at 10^6 points (24 Dec, second round). */
#ifndef GROUP_MAX
#define GROUP_MAX 128
#endif
#ifndef GROUP_POLYS
#define GROUP_POLYS 16 /* own polygons of a group at most */
#endif
/* A node of at most EMIT_K masks that the walk cannot skip hands all its
 * masks to the points as candidates instead of being walked further: near
 * the leaves a node costs the walk more than a few more candidate masks
 * cost the points (per point a case-2 mask is one projection, and fewer
 * still once a fast piece is cut to its extreme vertices).  12: with the
 * grid and the extreme vertices, 2-4 % faster than 8 on one and three
 * bunnies, alike at 10^6 points (before them, 8 was best: 12 and 16 were
 * 10 % slower at 10^6 points; 24 Dec). */
#ifndef EMIT_K
#define EMIT_K 12
#endif
#define COMP_MAX 32 /* components of a point's union kept unsorted */
/* The grid of a group's slow masks against its points (slow_grid) holds
 * at most this many cells (56 bytes each with the per-piece arrays: 460
 * KB), more points than that allows being taken in turns; but always one
 * point's column. */
#ifndef GRID_MAX
#define GRID_MAX 8192
#endif
/* Event bits per word of the grid (grid_stretches; fewer only in a test
 * build, so that pieces of a few masks take several words). */
#ifndef EV_BITS
#define EV_BITS 64
#endif
#define EV_WORDS(n) (((n) + EV_BITS - 1) / EV_BITS)
#ifndef COHERENT_POINTS
#define COHERENT_POINTS 8 /* input order kept when its groups average this many */
#endif
#ifndef GROUP_SIZE_MM
#define GROUP_SIZE_MM 1.4
#endif

/* A usable point of the line: its source, its visibility span, and the part
 * of the span its input regions can reach (their hull; the span when it has
 * none): outside that hull the hologram is occluded for it already. */
typedef struct occ_pt {
    double px, pz, lo, hi, a, b;
} occ_pt;

typedef struct pt_key {
    unsigned long long key;
    int i;
} pt_key;

typedef struct occ_grp {
    int first, count; /* keys[first .. first+count-1] */
} occ_grp;

/* Result of one point: cnt visible regions at rb[off] of thread buf's
 * buffer, or cnt -1 when dropped. */
typedef struct occ_res {
    int cnt, buf;
    size_t off;
} occ_res;

/* Per line: built once, then read by every group worker. */
typedef struct line_ws {
    occ_tree tree;
    occ_pt *pt;
    pt_key *keys, *keys2, *keys3; /* keys2: radix sort scratch; keys3: the
                                     input order while Morton's is tried */
    occ_res *res;
    int cap_pt;
    occ_grp *grp;
    int ngrp, nkeys, cap_grp;
    double bx0, bx1, bz0, bz1; /* bounding box of the usable points' sources */
} line_ws;

/* Candidate masks (one node's, consecutive in tree.mask) and their bound
 * for the group. */
typedef struct occ_cand {
    double s0, s1;
    int pos, cnt; /* masks tree.mask[pos .. pos+cnt-1] (one node's) */
} occ_cand;

/* A run of candidates: mask[pos .. pos+cnt-1], consecutive masks of one
 * chain (or one mask). */
typedef struct occ_run {
    int pos, cnt;
    int v0, nv; /* fast runs (prepare_runs): the nv vertices w->vx/vz[v0 ..
                   v0+nv-1] that can give the least or greatest projection
                   (extreme_vertices); v0 -1 for the others */
    int sl, ev, tp; /* the others ("slow"): their first row in the group's
                       grid, their first word of event bits, their index
                       among the slow pieces (grid_stretches) */
} occ_run;

/* Per thread: reusable scratch. */
typedef struct thread_ws {
    occ_run *run, *run2; /* the group's candidates as runs (make_runs), and
                            scratch for cutting them (prepare_runs)     */
    int nrun, cap_run, cap_run2;
    double *vx, *vz, *pj; /* vertices of the fast runs in chain order, and
                             their projections from the point at hand    */
    int nv, cap_v;
    int *stack, *cand, *own;
    /* flags of 8 bytes, like the doubles they are computed from: one
     * vector width for the whole loop, so that the short loops of a group
     * (tens of masks) run vectorised, not in a scalar remainder */
    long long *flag; /* per mask of a run: case 2 for the group (prepare_runs) */
    long long *keep; /* per vertex of a fast piece (extreme_vertices) */
    int cap_flag, cap_keep;
    /* The grid (slow_grid): the group's points as columns (sources and
     * polygons), its slow masks as rows (ns of them, in piece order), and
     * per mask and point its class (slow_kind bits) and the projections
     * of its ends, at [row * gnp + column]; grid 0 when not computed. */
    double *gpx, *gpz, *gpa, *gpb;
    long long *gq0, *gq1, *gkind; /* 8 bytes like the doubles: one vector
                                      width for the whole loop (grid_row) */
    /* per slow piece and point (grid_stretches): bit k of word k / EV_BITS set
     * when its mask k ends a case-2 stretch or needs occ_shadow_len; the
     * stretch still open at the piece's end; its own masks */
    unsigned long long *gev;
    double *gtl, *gth;
    long long *gown;
    int ns, nsw, nsp, gnp, cap_gp, cap_grid, cap_gev, cap_gtl;
    double apx[GROUP_MAX], apz[GROUP_MAX]; /* the group's sources (group_setup) */
    occ_cand *cb; /* candidates with their bounds, during the walk */
    sp_extent *sh; /* a point's shadows before they are merged */
    int cap_stack, cap_cand, cap_own, cap_cb, cap_sh, ncand, nown;
    sp_extent_list ug, occ, vis, tmp, gaps, common;
    sp_extent *rb; /* regions of this thread's points, this line */
    size_t rn, rcap;
    occ_counts c;
} thread_ws;

/* The group seen by the walk. */
typedef struct grp_ctx {
    double gx0, gz0, gx1, gz1; /* bounding box of the points' sources */
    double rx[4], rz[4];       /* a rectangle along the group holding
                                  them (padded), for tight leaf bounds  */
    double rz1;                /* its greatest z                       */
    double rcx, rcz, rux, ruz, rhu, rhv; /* the same rectangle as centre,
                                  unit axis u (v = u turned by +90 deg)
                                  and half-extents along u and v       */
    double w0, w1;             /* window on the hologram line         */
    const int *own;            /* sorted positions of own masks        */
    int nown;
    const double *px, *pz;     /* the points' sources, np of them      */
    int np;
    double tol, eps;
} grp_ctx;

static int grow_ints(int **p, int *cap, int n)
{
    if (n <= *cap)
        return 0;
    int c = *cap ? *cap : 64;
    while (c < n) {
        if (c > (1 << 28))
            return 1;
        c *= 2;
    }
    int *q = realloc(*p, (size_t)c * sizeof *q);
    if (!q)
        return 1;
    *p = q;
    *cap = c;
    return 0;
}

#define proj occ_project

/* The projection loop of the fast runs at the machine's vector width
 * (chosen at run time).  Division and the other operations are IEEE-exact
 * at every width and nothing here can be contracted into an FMA (a
 * division stands between the product and the sum; C11 mode compiles with
 * -ffp-contract=off anyway), so every clone gives the bits of
 * occ_project. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SP_SANITIZE_BUILD)
#define OCC_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define OCC_CLONES
#endif

/* The union's insertions are called from four places, a few times per
 * point: inlined, their calls' register saves go (6 % of the instructions
 * of a bunny frame). */
#if defined(__GNUC__)
#define OCC_HOT static inline __attribute__((always_inline))
#else
#define OCC_HOT static inline
#endif

/* pj[k] = occ_project(px, pz, vx[k], vz[k]) for k < n, by the same
 * operations in the same order. */
OCC_CLONES static void project_all(double px, double pz, const double *restrict vx,
                                   const double *restrict vz, double *restrict pj, int n)
{
    double npz = -pz;
    for (int k = 0; k < n; k++)
        pj[k] = px + (vx[k] - px) * npz / (vz[k] - pz);
}

/* fmin / fmax without the library call (no NaN reaches them). */
static inline double dmin(double a, double b) { return a < b ? a : b; }
static inline double dmax(double a, double b) { return a > b ? a : b; }

/* [*lo, *hi] = [min, max] of v[0..n-1] (n >= 1), in four independent
 * chains: a fast run's vertices are many, and one chain of dependent
 * comparisons would wait on each. */
static void min_max(const double *v, int n, double *lo, double *hi)
{
    double a[4] = {v[0], v[0], v[0], v[0]}, b[4] = {v[0], v[0], v[0], v[0]};
    int k = 1;
    for (; k + 4 <= n; k += 4)
        for (int r = 0; r < 4; r++)
            a[r] = dmin(a[r], v[k + r]), b[r] = dmax(b[r], v[k + r]);
    for (; k < n; k++)
        a[0] = dmin(a[0], v[k]), b[0] = dmax(b[0], v[k]);
    *lo = dmin(dmin(a[0], a[1]), dmin(a[2], a[3]));
    *hi = dmax(dmax(b[0], b[1]), dmax(b[2], b[3]));
}

/* Outward margin for bounds computed at other points than the masks' own
 * ends (float evaluation of proj is monotone only to a few ulps). */
static double pad(double v) { return 1e-10 + 1e-12 * fabs(v); }

/* ------------------------------------------------------------------ */
/* Points and groups                                                   */
/* ------------------------------------------------------------------ */

static unsigned long long spread(unsigned long long v)
{
    v &= 0xffffffffULL;
    v = (v | v << 16) & 0x0000ffff0000ffffULL;
    v = (v | v << 8) & 0x00ff00ff00ff00ffULL;
    v = (v | v << 4) & 0x0f0f0f0f0f0f0f0fULL;
    v = (v | v << 2) & 0x3333333333333333ULL;
    v = (v | v << 1) & 0x5555555555555555ULL;
    return v;
}

/* Sorts keys[0..n-1] by key (40 bits), stable: four passes of an 11-bit
 * counting sort through tmp. */
static void radix_keys(pt_key *keys, pt_key *tmp, int n)
{
    if (n < 128) { /* short lines: insertion sort (stable too) */
        for (int i = 1; i < n; i++) {
            pt_key x = keys[i];
            int k = i;
            for (; k > 0 && keys[k - 1].key > x.key; k--)
                keys[k] = keys[k - 1];
            keys[k] = x;
        }
        return;
    }
    for (int shift = 0; shift < 44; shift += 11) {
        int count[2049] = {0};
        for (int i = 0; i < n; i++)
            count[((keys[i].key >> shift) & 2047) + 1]++;
        for (int d = 0; d < 2048; d++)
            count[d + 1] += count[d];
        for (int i = 0; i < n; i++)
            tmp[count[(keys[i].key >> shift) & 2047]++] = keys[i];
        memcpy(keys, tmp, (size_t)n * sizeof *keys);
    }
}

static sp_status line_reserve(line_ws *L, int n)
{
    if (n <= L->cap_pt)
        return SP_OK;
    int c = L->cap_pt ? L->cap_pt : 256;
    while (c < n) {
        if (c > (1 << 29))
            return SP_ERR_NOMEM;
        c *= 2;
    }
    if (!(OCC_GROW(L->pt, c) && OCC_GROW(L->keys, c) && OCC_GROW(L->keys2, c) && OCC_GROW(L->keys3, c) &&
          OCC_GROW(L->res, c) && OCC_GROW(L->grp, c)))
        return SP_ERR_NOMEM;
    L->cap_pt = L->cap_grp = c;
    return SP_OK;
}

/* Spans of the line's points (dropped when empty, as in the all-pairs
 * loop), and the usable ones in L->keys in input order. */
static sp_status prepare_points(const sp_display *d, const sp_line *pts,
                                const sp_occlude_opts *o, line_ws *L, occ_counts *c)
{
    if (line_reserve(L, pts->count))
        return SP_ERR_NOMEM;
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, z0 = HUGE_VAL, z1 = -HUGE_VAL, h0, h1;
    sp_display_extent(d, &h0, &h1);
    sp_nyquist_band band = sp_nyquist_band_of(d); /* sp_emitter_range's, once */
    L->nkeys = 0;
    for (int i = 0; i < pts->count; i++) {
        const sp_emitter *e = &pts->pts[i];
        occ_pt *p = &L->pt[i];
        L->res[i] = (occ_res){-1, 0, 0};
        if (!sp_emitter_range_in(&band, h0, h1, e, &p->lo, &p->hi) || e->nregions == 0) {
            c->dropped++; /* nregions 0: visible nowhere before occlusion */
            continue;
        }
        if (!o->range_only)
            p->lo = h0, p->hi = h1;
        p->a = p->lo, p->b = p->hi;
        for (int r = 0; r < e->nregions; r++) { /* the hull of the input regions */
            p->a = r ? dmin(p->a, e->regions[r].start) : e->regions[r].start;
            p->b = r ? dmax(p->b, e->regions[r].end) : e->regions[r].end;
        }
        p->a = dmax(p->a, p->lo), p->b = dmin(p->b, p->hi);
        occ_source(e, &p->px, &p->pz);
        if (!(fabs(p->px) < 1e12 && fabs(p->pz) < 1e12)) { /* never grouped */
            L->res[i].cnt = -2;
            continue;
        }
        x0 = dmin(x0, p->px), x1 = dmax(x1, p->px);
        z0 = dmin(z0, p->pz), z1 = dmax(z1, p->pz);
        L->keys[L->nkeys++] = (pt_key){0, i};
    }
    L->bx0 = x0, L->bx1 = x1, L->bz0 = z0, L->bz1 = z1;
    return SP_OK;
}

/* The usable points (L->keys) in Morton order of their sources. */
static void morton_order(line_ws *L)
{
    double x0 = L->bx0, z0 = L->bz0;
    double ext = dmax(L->bx1 - x0, L->bz1 - z0);
    double s = ext > 0 ? 1048575.0 / ext : 0;
    for (int k = 0; k < L->nkeys; k++) {
        const occ_pt *p = &L->pt[L->keys[k].i];
        unsigned long long qx = (unsigned long long)((p->px - x0) * s);
        unsigned long long qz = (unsigned long long)((p->pz - z0) * s);
        L->keys[k].key = spread(qx) | spread(qz) << 1;
    }
    if (L->nkeys > 1)
        radix_keys(L->keys, L->keys2, L->nkeys);
}

static int add_poly(int *polys, int *n, int p)
{
    if (p < 0 || (*n > 0 && polys[*n - 1] == p)) /* along a face: the last one again */
        return 1;
    for (int k = 0; k < *n; k++)
        if (polys[k] == p)
            return 1;
    if (*n == GROUP_POLYS)
        return 0;
    polys[(*n)++] = p;
    return 1;
}

/* Greedy groups along the Morton order: at most GROUP_MAX points, a box of
 * at most GROUP_SIZE_MM, at most GROUP_POLYS own polygons. */
static void make_groups(const sp_line *pts, line_ws *L)
{
    L->ngrp = 0;
    int k = 0;
    while (k < L->nkeys) {
        int polys[GROUP_POLYS], np = 0, n = 0;
        double x0 = HUGE_VAL, x1 = -HUGE_VAL, z0 = HUGE_VAL, z1 = -HUGE_VAL;
        while (k + n < L->nkeys && n < GROUP_MAX) {
            int i = L->keys[k + n].i;
            const occ_pt *p = &L->pt[i];
            double a0 = dmin(x0, p->px), a1 = dmax(x1, p->px);
            double b0 = dmin(z0, p->pz), b1 = dmax(z1, p->pz);
            int save = np;
            if (n > 0 && (a1 - a0 > GROUP_SIZE_MM || b1 - b0 > GROUP_SIZE_MM))
                break;
            if (!add_poly(polys, &np, pts->pts[i].polygon[0]) ||
                !add_poly(polys, &np, pts->pts[i].polygon[1])) {
                np = save;
                if (n > 0)
                    break;
            }
            x0 = a0, x1 = a1, z0 = b0, z1 = b1;
            n++;
        }
        L->grp[L->ngrp++] = (occ_grp){k, n};
        k += n;
    }
}

/* ------------------------------------------------------------------ */
/* Group set-up                                                        */
/* ------------------------------------------------------------------ */

static int cmp_int(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    return (a > b) - (a < b);
}

/* Sorts c[0..n-1] ascending: insertion sort for the short lists of a group
 * (own masks, candidates), qsort beyond. */
static void sort_ints(int *c, int n)
{
    if (n > 128) {
        qsort(c, (size_t)n, sizeof *c, cmp_int);
        return;
    }
    for (int i = 1; i < n; i++) {
        int x = c[i], k = i;
        for (; k > 0 && c[k - 1] > x; k--)
            c[k] = c[k - 1];
        c[k] = x;
    }
}

/* out = a intersected with b (both sorted and disjoint). */
static sp_status intersect(const sp_extent_list *a, const sp_extent_list *b,
                           sp_extent_list *out)
{
    sp_extents_clear(out);
    int i = 0, j = 0;
    while (i < a->count && j < b->count) {
        double s = dmax(a->v[i].start, b->v[j].start), e = dmin(a->v[i].end, b->v[j].end);
        if (e >= s && sp_extents_insert(out, s, e, 0))
            return SP_ERR_NOMEM;
        if (a->v[i].end < b->v[j].end)
            i++;
        else
            j++;
    }
    return SP_OK;
}

/* A rectangle holding the group's sources, along the direction between its
 * extreme points (dense points on a face lie on a line: a thin one); ext:
 * the places in the group of its points of least and greatest x, then z. */
static void group_rectangle(const line_ws *L, const occ_grp *g, const int ext[4], grp_ctx *gc)
{
    int by_x = gc->gx1 - gc->gx0 >= gc->gz1 - gc->gz0;
    int a = by_x ? ext[0] : ext[2], b = by_x ? ext[1] : ext[3];
    const occ_pt *pa = &L->pt[L->keys[g->first + a].i], *pb = &L->pt[L->keys[g->first + b].i];
    double ux = pb->px - pa->px, uz = pb->pz - pa->pz, len = sqrt(ux * ux + uz * uz);
    if (!(len > 0))
        ux = 1, uz = 0, len = 1;
    ux /= len, uz /= len;
    double u0 = HUGE_VAL, u1 = -HUGE_VAL, v0 = HUGE_VAL, v1 = -HUGE_VAL;
    for (int k = 0; k < g->count; k++) {
        const occ_pt *p = &L->pt[L->keys[g->first + k].i];
        double dx = p->px - pa->px, dz = p->pz - pa->pz;
        double u = dx * ux + dz * uz, v = -dx * uz + dz * ux;
        u0 = dmin(u0, u), u1 = dmax(u1, u), v0 = dmin(v0, v), v1 = dmax(v1, v);
    }
    double m = 1e-9 + 1e-12 * (fabs(pa->px) + fabs(pa->pz)); /* rounding of u, v */
    u0 -= m, u1 += m, v0 -= m, v1 += m;
    double us[2] = {u0, u1}, vs[2] = {v0, v1};
    double uc = 0.5 * (u0 + u1), vc = 0.5 * (v0 + v1);
    gc->rcx = pa->px + uc * ux - vc * uz;
    gc->rcz = pa->pz + uc * uz + vc * ux;
    gc->rux = ux, gc->ruz = uz;
    gc->rhu = 0.5 * (u1 - u0), gc->rhv = 0.5 * (v1 - v0);
    gc->rz1 = -HUGE_VAL;
    for (int k = 0; k < 4; k++) {
        double u = us[k & 1], v = vs[k >> 1];
        gc->rx[k] = pa->px + u * ux - v * uz;
        gc->rz[k] = pa->pz + u * uz + v * ux;
        gc->rz1 = dmax(gc->rz1, gc->rz[k]);
    }
}

/* Box, window, own masks and common input gaps of group g; w->ug gets the
 * common gaps (certain for every point of the group), but only when some
 * point has several input regions: the gaps common to points of one
 * region each lie outside the group's window but for 2 merge_tol, and
 * every point inserts its own gaps anyway (eval_point), so there they
 * would only cost. */
static sp_status group_setup(const line_ws *L, const sp_line *pts, const occ_grp *g,
                             double h0, double h1, const sp_occlude_opts *o, thread_ws *w,
                             grp_ctx *gc)
{
    double tol = o->merge_tol_mm, lo = HUGE_VAL, hi = -HUGE_VAL;
    gc->gx0 = gc->gz0 = HUGE_VAL;
    gc->gx1 = gc->gz1 = -HUGE_VAL;
    gc->tol = tol;
    gc->eps = o->geom_eps_mm;
    int all_regions = 1, several = 0, polys[GROUP_POLYS], np = 0, ext[4] = {0, 0, 0, 0};
    for (int k = 0; k < g->count; k++) {
        int i = L->keys[g->first + k].i;
        const occ_pt *p = &L->pt[i];
        const sp_emitter *e = &pts->pts[i];
        ext[0] = p->px < gc->gx0 ? k : ext[0], ext[1] = p->px > gc->gx1 ? k : ext[1];
        ext[2] = p->pz < gc->gz0 ? k : ext[2], ext[3] = p->pz > gc->gz1 ? k : ext[3];
        gc->gx0 = dmin(gc->gx0, p->px), gc->gx1 = dmax(gc->gx1, p->px);
        gc->gz0 = dmin(gc->gz0, p->pz), gc->gz1 = dmax(gc->gz1, p->pz);
        w->apx[k] = p->px, w->apz[k] = p->pz;
        lo = dmin(lo, p->a), hi = dmax(hi, p->b);
        all_regions &= e->nregions >= 0;
        several |= e->nregions > 1;
        for (int s = 0; s < 2; s++) /* distinct: at most GROUP_POLYS */
            add_poly(polys, &np, e->polygon[s]);
    }
    gc->px = w->apx, gc->pz = w->apz, gc->np = g->count;
    gc->w0 = dmax(lo - 2 * tol, h0);
    gc->w1 = dmin(hi + 2 * tol, h1);
    group_rectangle(L, g, ext, gc);
    w->nown = 0;
    for (int k = 0; k < np; k++) {
        for (int pos = occ_tree_polygon(&L->tree, polys[k]); pos >= 0;
             pos = L->tree.ppnext[pos]) {
            if (grow_ints(&w->own, &w->cap_own, w->nown + 1))
                return SP_ERR_NOMEM;
            w->own[w->nown++] = pos;
        }
    }
    sort_ints(w->own, w->nown);
    gc->own = w->own;
    gc->nown = w->nown;
    sp_extents_clear(&w->ug);
    if (!all_regions || !several)
        return SP_OK;
    for (int k = 0; k < g->count; k++) { /* the gaps common to all points */
        const sp_emitter *e = &pts->pts[L->keys[g->first + k].i];
        sp_extents_clear(&w->gaps);
        if (occ_insert_input_gaps(e, h0, h1, tol, &w->gaps, &w->tmp))
            return SP_ERR_NOMEM;
        if (k == 0) {
            for (int r = 0; r < w->gaps.count; r++)
                if (sp_extents_insert(&w->ug, w->gaps.v[r].start, w->gaps.v[r].end, 0))
                    return SP_ERR_NOMEM;
        } else {
            if (intersect(&w->ug, &w->gaps, &w->common))
                return SP_ERR_NOMEM;
            sp_extent_list t = w->ug;
            w->ug = w->common;
            w->common = t;
        }
        if (w->ug.count == 0)
            break;
    }
    return SP_OK;
}

/* ------------------------------------------------------------------ */
/* The walk                                                            */
/* ------------------------------------------------------------------ */

/* For a leaf wholly in front of the group's rectangle: the hull of the
 * projections of its two ends from the rectangle's four corners (proj is
 * quasi-linear in P and in Q -- its level sets are lines through the other
 * point -- so over two convex sets its extremes are at their vertices). */
static void leaf_bound(const sp_mask *m, const grp_ctx *g, double *lo, double *hi)
{
    double p0[4], p1[4]; /* independent lanes: the compiler vectorises them */
    for (int k = 0; k < 4; k++) {
        p0[k] = proj(g->rx[k], g->rz[k], m->x0, m->z0);
        p1[k] = proj(g->rx[k], g->rz[k], m->x1, m->z1);
    }
    double a = dmin(dmin(p0[0], p0[1]), dmin(p0[2], p0[3]));
    double b = dmax(dmax(p0[0], p0[1]), dmax(p0[2], p0[3]));
    a = dmin(a, dmin(dmin(p1[0], p1[1]), dmin(p1[2], p1[3])));
    b = dmax(b, dmax(dmax(p1[0], p1[1]), dmax(p1[2], p1[3])));
    *lo = a - pad(a);
    *hi = b + pad(b);
}

/* Bound [*s0, *s1] of the shadows of every mask of node n from every point
 * of the group, within the window (fact 1).  0 when it misses the window. */
static int shadow_bound(const occ_tree *t, const occ_node *n, const grp_ctx *g, double *s0,
                        double *s1)
{
    double X0 = n->x0, X1 = n->x1, Z0 = n->z0, Z1 = n->z1 < 0 ? n->z1 : 0;
    double lo, hi;
    if (Z0 > g->gz1) { /* wholly in front of every point: case 2 for all */
        hi = X1 >= g->gx0 ? proj(g->gx0, g->gz1, X1, Z0) : proj(g->gx0, g->gz0, X1, Z1);
        lo = X0 <= g->gx1 ? proj(g->gx1, g->gz1, X0, Z0) : proj(g->gx1, g->gz0, X0, Z1);
        lo -= pad(lo);
        hi += pad(hi);
    } else if (X0 > g->gx1) { /* reaches behind the points, wholly right */
        lo = proj(g->gx1, g->gz0, X0, Z1);
        lo -= pad(lo);
        hi = HUGE_VAL;
    } else if (X1 < g->gx0) { /* ... wholly left */
        lo = -HUGE_VAL;
        hi = proj(g->gx0, g->gz0, X1, Z1);
        hi += pad(hi);
    } else {
        lo = -HUGE_VAL;
        hi = HUGE_VAL;
    }
    *s0 = dmax(lo, g->w0);
    *s1 = dmin(hi, g->w1);
    return *s0 <= *s1;
}

/* shadow_bound, tightened for a leaf wholly in front of the rectangle. */
static int leaf_shadow_bound(const occ_tree *t, const occ_node *n, const grp_ctx *g,
                             double *s0, double *s1)
{
    if (!(n->z0 > g->rz1 && n->z1 <= 0))
        return 1;
    double lo, hi;
    leaf_bound(&t->mask[n->lo], g, &lo, &hi);
    *s0 = dmax(lo, g->w0);
    *s1 = dmin(hi, g->w1);
    return *s0 <= *s1;
}

/* 1 when node n holds one of the group's own masks (sorted positions). */
static int holds_own(const occ_node *n, const grp_ctx *g)
{
    int a = 0, b = g->nown;
    while (a < b) {
        int mid = (a + b) / 2;
        if (g->own[mid] < n->lo)
            a = mid + 1;
        else
            b = mid;
    }
    return a < g->nown && g->own[a] < n->hi;
}

/* An interval inside U(P) for every point P of the group, from a chain node
 * wholly in front of the group holding none of its own masks (fact 2). */
static int aggregate(const occ_node *n, const grp_ctx *g, double *c0, double *c1)
{
    double gap = n->z0 - g->gz1, amin = -g->gz1, amax = -g->gz0;
    double dx = dmax(g->w1 - g->gx0, g->gx1 - g->w0);
    double b = 1.05 * (g->eps * n->ltot + 1e-13 * (n->hi - n->lo)) * (amax * amax + dx * dx) /
               (amin * gap * gap);
    if (!(b <= 0.25 * g->tol))
        return 0;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int r = 0; r < 4; r++) {
        double vx = n->rep[r][0], vz = n->rep[r][1];
        /* over the group: proj decreases with px, and increases with pz
         * when vx > px, decreases when vx < px */
        double sup = proj(g->gx0, vx >= g->gx0 ? g->gz1 : g->gz0, vx, vz);
        double inf = proj(g->gx1, vx >= g->gx1 ? g->gz0 : g->gz1, vx, vz);
        lo = dmin(lo, sup);
        hi = dmax(hi, inf);
    }
    lo = dmax(lo, g->w0);
    hi = dmin(hi, g->w1);
    *c0 = lo + b + pad(lo);
    *c1 = hi - b - pad(hi);
    return *c1 > *c0;
}

static int grow_cands(thread_ws *w, int n)
{
    if (n <= w->cap_cb)
        return 0;
    int c = w->cap_cb ? 2 * w->cap_cb : 64;
    while (c < n)
        c *= 2;
    occ_cand *p = realloc(w->cb, (size_t)c * sizeof *p);
    if (!p)
        return 1;
    w->cb = p;
    w->cap_cb = c;
    return 0;
}

static int cmp_cand(const void *pa, const void *pb)
{
    const occ_cand *a = pa, *b = pb;
    return (a->pos > b->pos) - (a->pos < b->pos);
}

/* Sorts the candidate blocks c[0..n-1] (disjoint ranges of positions) by
 * position: a group has a handful (insertion sort), rarely many. */
static void sort_cands(occ_cand *c, int n)
{
    if (n > 64) {
        qsort(c, (size_t)n, sizeof *c, cmp_cand);
        return;
    }
    for (int i = 1; i < n; i++) {
        occ_cand x = c[i];
        int k = i;
        for (; k > 0 && c[k - 1].pos > x.pos; k--)
            c[k] = c[k - 1];
        c[k] = x;
    }
}

/* w->cand (ascending positions) cut into w->run: maximal runs of
 * consecutive positions linked in one chain (tree.link). */
static sp_status make_runs(const occ_tree *t, thread_ws *w)
{
    int n = w->ncand, *c = w->cand;
    if (!OCC_RESERVE(w->run, w->cap_run, n, 64))
        return SP_ERR_NOMEM;
    w->nrun = 0;
    for (int i = 0; i < n;) {
        int k = i + 1;
        while (k < n && c[k] == c[k - 1] + 1 && t->link[c[k - 1]])
            k++;
        w->run[w->nrun++] = (occ_run){c[i], k - i, -1, 0, 0, 0, 0};
        i = k;
    }
    return SP_OK;
}

/* The candidate blocks w->cb[0..nb-1] (sorted, disjoint ranges of
 * positions) cut into w->run as make_runs cuts their masks, without
 * listing them one by one: within a block a run goes on to the end of its
 * chain (tree.runend), and it goes on into the next block when that starts
 * where it stops and the chain links them. */
static sp_status block_runs(const occ_tree *t, thread_ws *w, int nb)
{
    int n = 0;
    for (int q = 0; q < nb; q++)
        n += w->cb[q].cnt;
    if (!OCC_RESERVE(w->run, w->cap_run, n, 64))
        return SP_ERR_NOMEM;
    w->ncand = n;
    int nr = 0;
    for (int q = 0; q < nb; q++) {
        int p = w->cb[q].pos, e = p + w->cb[q].cnt;
        while (p < e) {
            int stop = t->runend[p] < e ? t->runend[p] : e;
            occ_run *last = nr > 0 ? &w->run[nr - 1] : NULL;
            if (last && last->pos + last->cnt == p && t->link[p - 1])
                last->cnt += stop - p;
            else
                w->run[nr++] = (occ_run){p, stop - p, -1, 0, 0, 0, 0};
            p = stop;
        }
    }
    w->nrun = nr;
    return SP_OK;
}

/* 1 when one of the group's own masks is at a position in [lo, hi). */
static int holds_own_range(const grp_ctx *g, int lo, int hi)
{
    int a = 0, b = g->nown;
    while (a < b) {
        int mid = (a + b) / 2;
        if (g->own[mid] < lo)
            a = mid + 1;
        else
            b = mid;
    }
    return a < g->nown && g->own[a] < hi;
}

/* flag[k] = 1 when mask pos + k is case 2 of occ_shadow_len for every
 * point of the group's rectangle: wholly in front of it, at z <= 0, long
 * enough, and its line passes nowhere near it.  The collinear test's cross
 * product c(P) is affine in P, so over the rectangle it lies within its
 * value at the centre plus or minus its gradient's components along the
 * axes times the half-extents; the margin covers the rounding of these
 * evaluations and of the per-point one (scale bounds the terms'
 * magnitudes).  flag[k] = 2 when both its ends are at or behind every
 * point (case 1 for all: no shadow), else 0.  Branch-free over the tree's
 * arrays of mask ends, so that it vectorises (a group tests some 50
 * candidate masks). */
OCC_CLONES static void case2_flags(const occ_tree *t, const grp_ctx *g, int pos, int n,
                                   long long *restrict flag)
{
    const double *restrict AX = t->ax + pos, *restrict AZ = t->az + pos;
    const double *restrict BX = t->bx + pos, *restrict BZ = t->bz + pos;
    const double *restrict LEN = t->len + pos;
    double rz1 = g->rz1, eps = g->eps, rcx = g->rcx, rcz = g->rcz, rux = g->rux, ruz = g->ruz;
    double rhu = g->rhu, rhv = g->rhv, r = g->rhu + g->rhv, gz0 = g->gz0;
    for (int k = 0; k < n; k++) {
        double ax = AX[k], az = AZ[k], bx = BX[k], bz = BZ[k], len = LEN[k];
        long long front = (az > rz1) & (bz > rz1) & (az <= 0) & (bz <= 0) & (len > eps);
        long long behind = (az <= gz0) & (bz <= gz0);
        double ex = bx - ax, ez = bz - az, dx = rcx - ax, dz = rcz - az;
        double c = ex * dz - ez * dx;
        double var = rhu * fabs(ex * ruz - ez * rux) + rhv * fabs(ex * rux + ez * ruz);
        double scale = fabs(ex) * (fabs(dz) + r) + fabs(ez) * (fabs(dx) + r);
        flag[k] = (front & (fabs(c) - var > 2 * eps * len + 1e-12 * scale)) | behind << 1;
    }
}

/* keep[k] = 0 when vertex k of a fast piece can give neither the least nor
 * the greatest projection from any point of the group: when for every
 * point P of it the projection of vertex k exceeds that of vertex (ax, az)
 * and falls short of that of (bx, bz), each by more than the rounding of
 * both.  For V, W strictly in front of P (every vertex of a fast piece is
 * in front of every point of the group),
 *     proj(V) - proj(W) = -pz c(P) / ((vz - pz)(wz - pz)),
 *     c(P) = (vx - px)(wz - pz) - (wx - px)(vz - pz),
 * and c is affine in P: over the group's rectangle (which holds its
 * points) it lies within its value at the centre plus or minus its
 * gradient's components along the axes times the half-extents (as in
 * case2_flags, with a margin for the rounding of these evaluations).
 * c >= need makes the difference exceed 2e-12 s, a thousand times the
 * rounding of two evaluations of occ_project (each within 1e-15 s, s
 * bounding |px| and |proj|), since -pz >= -gz1 and vz - pz, wz - pz <= -gz0
 * for the points (extreme_vertices).  Branch-free, so that it vectorises. */
OCC_CLONES static void extreme_flags(const grp_ctx *g, const double *restrict vx,
                                     const double *restrict vz, int n, double ax, double az,
                                     double bx, double bz, double need,
                                     long long *restrict keep)
{
    double cx = g->rcx, cz = g->rcz, ux = g->rux, uz = g->ruz, hu = g->rhu, hv = g->rhv;
    double dax = ax - cx, daz = az - cz, dbx = bx - cx, dbz = bz - cz;
    for (int k = 0; k < n; k++) {
        double dvx = vx[k] - cx, dvz = vz[k] - cz;
        /* c(P) for (V, A): V beyond A everywhere when c - var - err > need */
        double c1 = dvx * daz - dax * dvz, gx1 = dvz - daz, gz1 = dax - dvx;
        double var1 = hu * fabs(gx1 * ux + gz1 * uz) + hv * fabs(gz1 * ux - gx1 * uz);
        double m1 = c1 - var1 - 1e-12 * (fabs(dvx * daz) + fabs(dax * dvz) + var1);
        /* c(P) for (B, V): B beyond V everywhere */
        double c2 = dbx * dvz - dvx * dbz, gx2 = dbz - dvz, gz2 = dvx - dbx;
        double var2 = hu * fabs(gx2 * ux + gz2 * uz) + hv * fabs(gz2 * ux - gx2 * uz);
        double m2 = c2 - var2 - 1e-12 * (fabs(dbx * dvz) + fabs(dvx * dbz) + var2);
        keep[k] = !((m1 > need) & (m2 > need));
    }
}

/* Compacts the vertices vx/vz[0..n-1] of a fast piece (every one strictly
 * in front of every point of the group) to those that can give the least
 * or the greatest projection from some point of the group (extreme_flags,
 * against the vertices of least and greatest projection from the centre).
 * The least and greatest over the kept vertices are those over all, the
 * very same values, so a point's min_max takes a handful of projections
 * instead of the piece's every vertex; their order does not matter.  pj:
 * scratch of n doubles, keep of n bytes.  Returns how many are kept. */
static int extreme_vertices(const grp_ctx *g, double *restrict vx, double *restrict vz, int n,
                            double *restrict pj, long long *restrict keep)
{
    if (n <= 4 || !(g->gz1 < 0))
        return n;
    project_all(g->rcx, g->rcz, vx, vz, pj, n);
    int imin = 0, imax = 0;
    double xv = 0, zmin = HUGE_VAL; /* max |vx|, min vz */
    for (int k = 0; k < n; k++) {
        imin = pj[k] < pj[imin] ? k : imin, imax = pj[k] > pj[imax] ? k : imax;
        xv = dmax(xv, fabs(vx[k])), zmin = dmin(zmin, vz[k]);
    }
    /* Over the group's points (not its rectangle: a fast mask is in front
     * of every point, not always of the whole rectangle, case2_points):
     * |proj| <= |px| + |vx - px| (-pz) / (vz - pz), with |px| <= xr,
     * -pz <= -gz0 and vz - pz >= min vz - gz1 > 0. */
    if (!(zmin > g->gz1))
        return n;
    double xr = dmax(fabs(g->gx0), fabs(g->gx1)), gz0 = g->gz0;
    double s = xr + (xv + xr) * -gz0 / (zmin - g->gz1);
    double need = 2e-12 * s * gz0 * gz0 / -g->gz1;
    if (!(need < HUGE_VAL))
        return n;
    extreme_flags(g, vx, vz, n, vx[imin], vz[imin], vx[imax], vz[imax], need, keep);
    keep[imin] = keep[imax] = 1;
    int m = 0;
    for (int k = 0; k < n; k++) {
        vx[m] = vx[k], vz[m] = vz[k];
        m += keep[k];
    }
    return m;
}

/* 1 when some point of the group lies on the line of mask (ax, az)-(bx,
 * bz) by the collinear test of occ_shadow_len (the very expression). */
OCC_CLONES static long long lined_any(const double *restrict px, const double *restrict pz,
                                      int n, double ax, double az, double bx, double bz,
                                      double elen)
{
    long long any = 0;
    for (int i = 0; i < n; i++)
        any |= fabs((bx - ax) * (pz[i] - az) - (bz - az) * (px[i] - ax)) <= elen;
    return any;
}

/* A second chance for a mask that case2_flags could not show to be case 2
 * for the whole group's rectangle: most are the continuations of the
 * group's own contour, in front of it but in line with it, whose line
 * crosses the rectangle.  Tested against the points themselves, by the
 * tests of occ_shadow_len (wholly in front of the nearest point, at z <= 0,
 * long enough, collinear with none): 1 when it is case 2 for every point
 * (so fast: the decision is exact, not a bound), else 0.  The mask is no
 * point's own (the caller checks). */
static long long case2_points(const occ_tree *t, const grp_ctx *g, int pos)
{
    double ax = t->ax[pos], az = t->az[pos], bx = t->bx[pos], bz = t->bz[pos], len = t->len[pos];
    if (!(az > g->gz1 && bz > g->gz1 && az <= 0 && bz <= 0 && len > g->eps))
        return 0;
    return !lined_any(g->px, g->pz, g->np, ax, az, bx, bz, g->eps * len);
}

/* Cuts the runs into "fast" pieces, whose every mask is case 2 for every
 * point of the group and none of its own (per point: only the projections
 * of their vertices, copied in chain order from the tree's chain vertices
 * to w->vx/vz), and the rest. */
static sp_status prepare_runs(const occ_tree *t, const grp_ctx *g, thread_ws *w)
{
    int need = 0, longest = 0;
    for (int q = 0; q < w->nrun; q++)
        need += w->run[q].cnt, longest = w->run[q].cnt > longest ? w->run[q].cnt : longest;
    if (2 * need > w->cap_v) { /* three arrays of one capacity */
        int cap = occ_capacity(w->cap_v, 256, 2 * need);
        if (!(OCC_GROW(w->vx, cap) && OCC_GROW(w->vz, cap) && OCC_GROW(w->pj, cap)))
            return SP_ERR_NOMEM;
        w->cap_v = cap;
    }
    if (!OCC_RESERVE(w->run2, w->cap_run2, need, 64) ||
        !OCC_RESERVE(w->flag, w->cap_flag, longest, 64) ||
        !OCC_RESERVE(w->keep, w->cap_keep, longest + 1, 64))
        return SP_ERR_NOMEM;
    int n = 0;
    w->nv = w->ns = w->nsw = w->nsp = 0;
    long long *f = w->flag;
    for (int q = 0; q < w->nrun; q++) {
        const occ_run *r = &w->run[q];
        case2_flags(t, g, r->pos, r->cnt, f);
        int owns = holds_own_range(g, r->pos, r->pos + r->cnt);
        for (int k = 0; k < r->cnt; k++) {
            int pos = r->pos + k;
            if (f[k] == 1 && owns && holds_own_range(g, pos, pos + 1))
                f[k] = 0;
            else if (f[k] == 0 && !(owns && holds_own_range(g, pos, pos + 1)))
                f[k] = case2_points(t, g, pos);
        }
        for (int i = 0; i < r->cnt;) {
            int k = i + 1;
            while (k < r->cnt && f[k] == f[i])
                k++;
            occ_run piece = {r->pos + i, k - i, -1, 0, w->ns, w->nsw, w->nsp};
            if (f[i] == 2) { /* behind every point: no shadow (a gap in the run) */
                i = k;
                continue;
            }
            if (f[i]) { /* case 2 masks are chain masks: vfirst >= 0 */
                int v = t->vfirst[r->pos + i];
                memcpy(w->vx + w->nv, t->vx + v, (size_t)(k - i + 1) * sizeof *w->vx);
                memcpy(w->vz + w->nv, t->vz + v, (size_t)(k - i + 1) * sizeof *w->vz);
                piece.v0 = w->nv;
                piece.nv = extreme_vertices(g, w->vx + w->nv, w->vz + w->nv, k - i + 1, w->pj,
                                             w->keep);
                w->nv += piece.nv;
            } else {
                w->ns += piece.cnt, w->nsw += EV_WORDS(piece.cnt), w->nsp++;
            }
            w->run2[n++] = piece;
            i = k;
        }
    }
    occ_run *tmp = w->run;
    int cap = w->cap_run;
    w->run = w->run2, w->cap_run = w->cap_run2, w->nrun = n;
    w->run2 = tmp, w->cap_run2 = cap;
    return SP_OK;
}

/* The walk over the tree for one group: w->ug gains the certain intervals,
 * w->cand gets the candidate masks (positions in tree.mask). */
static sp_status walk(const occ_tree *t, const grp_ctx *g, thread_ws *w)
{
    w->ncand = w->nrun = w->nv = 0;
    if (t->root < 0)
        return SP_OK;
    int sp = 0;
    if (grow_ints(&w->stack, &w->cap_stack, 128))
        return SP_ERR_NOMEM;
    w->stack[sp++] = 2 * t->root; /* 2 id + 1: an ancestor's aggregate is in C */
    while (sp > 0) {
        int top = w->stack[--sp], agg = top & 1;
        const occ_node *n = &t->node[top >> 1];
        w->c.nodes++;
        if (!(n->z1 > g->gz0) || n->z0 > 0)
            continue; /* behind every point, or beyond the hologram plane */
        double s0, s1, c0, c1;
        int leaf = n->child[0] < 0;
        if (leaf && n->z0 > g->rz1 && n->z1 <= 0) { /* the tight bound alone */
            if (!leaf_shadow_bound(t, n, g, &s0, &s1) || occ_contains(&w->ug, s0, s1))
                continue;
        } else if (!shadow_bound(t, n, g, &s0, &s1) || occ_contains(&w->ug, s0, s1)) {
            continue;
        }
        /* below a node whose aggregate is in C, aggregates rarely add to it:
         * skipped (C only ever gets intervals certain for the group, so
         * this changes the work, never the result) */
        int small = n->hi - n->lo <= EMIT_K; /* no aggregate: over a group
                                               they are mostly empty */
        if (!agg && !small && n->chain && n->z0 > g->gz1 && !holds_own(n, g) &&
            aggregate(n, g, &c0, &c1)) {
            if (sp_extents_insert(&w->ug, c0, c1, g->tol))
                return SP_ERR_NOMEM;
            if (occ_contains(&w->ug, s0, s1))
                continue;
            agg = 1;
        }
        if (small) {
            if (grow_cands(w, w->ncand + 1))
                return SP_ERR_NOMEM;
            w->cb[w->ncand++] = (occ_cand){s0, s1, n->lo, n->hi - n->lo};
            continue;
        }
        if (grow_ints(&w->stack, &w->cap_stack, sp + 2))
            return SP_ERR_NOMEM;
        const occ_node *a = &t->node[n->child[0]], *b = &t->node[n->child[1]];
        int near = a->z1 >= b->z1 ? 0 : 1; /* nearer the hologram first */
        w->stack[sp++] = 2 * n->child[1 - near] + agg;
        w->stack[sp++] = 2 * n->child[near] + agg;
    }
    /* Candidates whose bound the later aggregates cover add nothing; the
     * rest, sorted by position, become the group's runs. */
    int k = 0;
    for (int q = 0; q < w->ncand; q++)
        if (!occ_contains(&w->ug, w->cb[q].s0, w->cb[q].s1))
            w->cb[k++] = w->cb[q];
    sort_cands(w->cb, k);
    sp_status st = block_runs(t, w, k);
    return st ? st : prepare_runs(t, g, w);
}

/* ------------------------------------------------------------------ */
/* Per point                                                           */
/* ------------------------------------------------------------------ */

static sp_status store_regions(thread_ws *w, const sp_extent_list *vis, occ_res *r, int buf)
{
    if (w->rn + (size_t)vis->count > w->rcap) {
        size_t c = w->rcap ? w->rcap : 1024;
        while (c < w->rn + (size_t)vis->count)
            c *= 2;
        sp_extent *p = realloc(w->rb, c * sizeof *p);
        if (!p)
            return SP_ERR_NOMEM;
        w->rb = p;
        w->rcap = c;
    }
    memcpy(w->rb + w->rn, vis->v, (size_t)vis->count * sizeof *vis->v);
    *r = (occ_res){vis->count, buf, w->rn};
    w->rn += (size_t)vis->count;
    return SP_OK;
}

/* Sorts v[0..n-1] by start: quicksort (median of three) down to runs of
 * 16, then one insertion pass (glibc's qsort costs several times more on
 * these short arrays). */
static void sort_starts(sp_extent *v, int n)
{
    while (n > 16) {
        double a = v[0].start, b = v[n / 2].start, c = v[n - 1].start;
        double piv = a < b ? (b < c ? b : a < c ? c : a) : (a < c ? a : b < c ? c : b);
        int i = 0, j = n - 1;
        while (i <= j) {
            while (v[i].start < piv)
                i++;
            while (v[j].start > piv)
                j--;
            if (i <= j) {
                sp_extent t = v[i];
                v[i++] = v[j];
                v[j--] = t;
            }
        }
        if (j + 1 < n - i) { /* recurse on the smaller part */
            sort_starts(v, j + 1);
            v += i, n -= i;
        } else {
            sort_starts(v + i, n - i);
            n = j + 1;
        }
    }
    for (int i = 1; i < n; i++) {
        sp_extent x = v[i];
        int k = i;
        for (; k > 0 && v[k - 1].start > x.start; k--)
            v[k] = v[k - 1];
        v[k] = x;
    }
}

/* w->occ = the union of w->sh[0..n-1], merged within tol: the same closure
 * sp_extents_insert builds, in one sort and one sweep. */
static sp_status merge_shadows(thread_ws *w, int n, double tol)
{
    sp_extent *v = w->sh;
    sort_starts(v, n);
    if (n > w->occ.cap) {
        sp_extent *q = realloc(w->occ.v, (size_t)n * sizeof *q);
        if (!q)
            return SP_ERR_NOMEM;
        w->occ.v = q;
        w->occ.cap = n;
    }
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (m > 0 && w->occ.v[m - 1].end >= v[i].start - tol) { /* touching */
            if (v[i].end > w->occ.v[m - 1].end)
                w->occ.v[m - 1].end = v[i].end;
        } else {
            w->occ.v[m++] = v[i];
        }
    }
    w->occ.count = m;
    return SP_OK;
}

OCC_HOT int push_shadow(thread_ws *w, int n, double s0, double s1)
{
    if (n == w->cap_sh) {
        int c = w->cap_sh ? 2 * w->cap_sh : 64;
        sp_extent *q = realloc(w->sh, (size_t)c * sizeof *q);
        if (!q)
            return -1;
        w->sh = q;
        w->cap_sh = c;
    }
    w->sh[n] = (sp_extent){s0, s1};
    return n + 1;
}

/* The union under construction: w->sh[0..merged-1] are disjoint components
 * (each new shadow merged by the predicate of sp_extents_insert), then,
 * past COMP_MAX of them, shadows appended unmerged for one sort at the
 * end.  Returns 1 when the new component covers [lo, hi] within tol (the
 * point is hidden whatever else is added), -1 when out of memory. */
typedef struct occ_union {
    int n, merged;
} occ_union;

OCC_HOT int union_add(thread_ws *w, occ_union *u, double s0, double s1, double lo, double hi,
                    double tol)
{
    if (u->merged < u->n || u->merged >= COMP_MAX) {
        w->c.shadows++;
        u->n = push_shadow(w, u->n, s0, s1);
        return u->n < 0 ? -1 : 0;
    }
    for (int k = 0; k < u->merged;) {
        const sp_extent *c = &w->sh[k];
        if (c->end >= s0 - tol && c->start <= s1 + tol) { /* touching: absorb */
            s0 = dmin(s0, c->start), s1 = dmax(s1, c->end);
            w->sh[k] = w->sh[--u->merged];
            k = 0;
        } else {
            k++;
        }
    }
    w->c.shadows++;
    u->n = u->merged = push_shadow(w, u->merged, s0, s1);
    if (u->n < 0)
        return -1;
    return s0 <= lo + tol && s1 >= hi - tol;
}

/* The gaps occ_insert_input_gaps inserts for an emitter with one input
 * region (the same values, by the same comparisons), in gap[]; their
 * number, or -1 when e has none or several regions. */
static int input_gaps_one(const sp_emitter *e, double h0, double h1, sp_extent gap[2])
{
    if (e->nregions != 1)
        return e->nregions < 0 ? 0 : -1;
    double s = e->regions[0].start, t = e->regions[0].end, x = h0;
    if (s > t) {
        double u = s;
        s = t;
        t = u;
    }
    int n = 0;
    if (!(x < h1))
        return 0;
    double a = s > h1 ? h1 : s;
    if (a > x)
        gap[n++] = (sp_extent){x, a};
    if (t > x)
        x = t;
    if (x < h1)
        gap[n++] = (sp_extent){x, h1};
    return n;
}

static sp_status finish_point(thread_ws *w, const occ_pt *p, double tol, occ_res *r, int buf);

/* Bits of a mask's class for one point, by the tests of the all-pairs loop
 * in their order: one of the point's own polygons (skipped); case 2 of
 * occ_shadow_len (its shadow is the interval between its projected ends);
 * case 1, both ends at or behind the point (no shadow); none set: any
 * other case (occ_shadow_len decides). */
enum { SK_OWN = 1, SK_CASE2 = 2, SK_NONE = 4 };

/* One row of the grid: the class bits of mask (ax, az)-(bx, bz) (length
 * len, polygon poly) for each of the group's np points (px, pz, polygons
 * q0, q1), and the projections of its ends, by the very operations of
 * occ_shadow_len and occ_project (lanes that are not case 2 never read
 * theirs: a division by zero there is harmless).  Branch-free across the
 * points, so that it vectorises. */
OCC_CLONES static void grid_row(const double *restrict px, const double *restrict pz,
                                const long long *restrict q0, const long long *restrict q1,
                                int np, const sp_mask *m, double len, double eps,
                                long long *restrict kind, double *restrict pa,
                                double *restrict pb)
{
    double ax = m->x0, az = m->z0, bx = m->x1, bz = m->z1;
    long long poly = m->polygon;
    for (int i = 0; i < np; i++) {
        double x = px[i], z = pz[i];
        long long own = (poly >= 0) & ((poly == q0[i]) | (poly == q1[i]));
        long long lined = fabs((bx - ax) * (z - az) - (bz - az) * (x - ax)) <= eps * len;
        long long c2 = (az > z) & (bz > z) & (az <= 0) & (bz <= 0) & (len > eps) & !lined;
        long long c1 = (az <= z) & (bz <= z);
        pa[i] = x + (ax - x) * (-z) / (az - z);
        pb[i] = x + (bx - x) * (-z) / (bz - z);
        kind[i] = own | c2 << 1 | c1 << 2;
    }
}

/* Room for np points and the slow pieces (w->ns masks, w->nsw words of
 * event bits, w->nsp pieces) in the grid. */
static sp_status grid_reserve(thread_ws *w, int np)
{
    int ns = w->ns;
    if (np > w->cap_gp) {
        int c = occ_capacity(w->cap_gp, 64, np);
        if (!(OCC_GROW(w->gpx, c) && OCC_GROW(w->gpz, c) && OCC_GROW(w->gq0, c) &&
              OCC_GROW(w->gq1, c)))
            return SP_ERR_NOMEM;
        w->cap_gp = c;
    }
    if ((long)ns * np > w->cap_grid) {
        if ((long)ns * np > INT_MAX / 2)
            return SP_ERR_NOMEM;
        int c = occ_capacity(w->cap_grid, 1024, ns * np);
        if (!(OCC_GROW(w->gpa, c) && OCC_GROW(w->gpb, c) && OCC_GROW(w->gkind, c)))
            return SP_ERR_NOMEM;
        w->cap_grid = c;
    }
    if ((long)w->nsw * np > w->cap_gev) { /* no more words or pieces than masks */
        if (!OCC_GROW(w->gev, w->cap_grid))
            return SP_ERR_NOMEM;
        w->cap_gev = w->cap_grid;
    }
    if ((long)w->nsp * np > w->cap_gtl) {
        if (!(OCC_GROW(w->gtl, w->cap_grid) && OCC_GROW(w->gth, w->cap_grid) &&
              OCC_GROW(w->gown, w->cap_grid)))
            return SP_ERR_NOMEM;
        w->cap_gtl = w->cap_grid;
    }
    return SP_OK;
}

/* Column k of the grid: point i of the line. */
static void grid_point(const line_ws *L, const sp_line *pts, int i, thread_ws *w, int k)
{
    w->gpx[k] = L->pt[i].px, w->gpz[k] = L->pt[i].pz;
    w->gq0[k] = pts->pts[i].polygon[0], w->gq1[k] = pts->pts[i].polygon[1];
}

/* The case-2 stretches of one slow piece (cnt rows of the grid, np points),
 * for all its points at once, the points as vector lanes: a stretch of
 * consecutive case-2 masks goes on through case-2 masks and ends at any
 * other (own, behind, any other case) and at the piece's end (the rules of
 * grid_shadows, which takes them from here).  Row k's projections are
 * replaced by
 * the stretch that its mask ends (empty, +inf -inf, when none), so that a
 * point then visits only its events: ev bit k (word k / EV_BITS) is set when
 * mask k ends a stretch or is of any other case (occ_shadow_len decides);
 * tlo/thi: the stretch still open after the last mask; own: the point's
 * own masks among them.  The stretches are the min and max of the very
 * projections, taken in the same order. */
OCC_CLONES static void grid_stretches(int np, int cnt, const long long *restrict kind,
                                      double *restrict pa, double *restrict pb,
                                      unsigned long long *restrict ev, double *restrict tlo,
                                      double *restrict thi, long long *restrict own)
{
    for (int i = 0; i < np; i++)
        tlo[i] = HUGE_VAL, thi[i] = -HUGE_VAL, own[i] = 0;
    memset(ev, 0, (size_t)EV_WORDS(cnt) * np * sizeof *ev);
    for (int k = 0; k < cnt; k++) {
        const long long *f = kind + (size_t)k * np;
        double *a = pa + (size_t)k * np, *b = pb + (size_t)k * np;
        unsigned long long *e = ev + (size_t)(k / EV_BITS) * np, bit = 1ULL << (k % EV_BITS);
        for (int i = 0; i < np; i++) {
            double lo = tlo[i], hi = thi[i], x = a[i], y = b[i];
            long long c2 = f[i] == SK_CASE2, ends = !c2 & (lo <= hi);
            a[i] = ends ? lo : HUGE_VAL;
            b[i] = ends ? hi : -HUGE_VAL;
            tlo[i] = c2 ? dmin(lo, dmin(x, y)) : HUGE_VAL;
            thi[i] = c2 ? dmax(hi, dmax(x, y)) : -HUGE_VAL;
            e[i] |= (ends | (f[i] == 0)) ? bit : 0;
            own[i] += f[i] & SK_OWN;
        }
    }
}

/* The grid of the np points in w->gpx.. (its columns): the slow masks (the
 * runs' pieces that are not fast, in order) against them, one vectorised
 * row per mask, instead of every point testing every mask in turn. */
static void slow_grid(const occ_tree *t, double eps, int np, thread_ws *w)
{
    w->gnp = np;
    for (int q = 0; q < w->nrun; q++) {
        const occ_run *r = &w->run[q];
        if (r->v0 >= 0)
            continue;
        for (int k = 0; k < r->cnt; k++) {
            size_t at = (size_t)(r->sl + k) * np;
            grid_row(w->gpx, w->gpz, w->gq0, w->gq1, np, &t->mask[r->pos + k],
                     t->len[r->pos + k], eps, w->gkind + at, w->gpa + at, w->gpb + at);
        }
        size_t at = (size_t)r->sl * np, tp = (size_t)r->tp * np;
        grid_stretches(np, r->cnt, w->gkind + at, w->gpa + at, w->gpb + at,
                       w->gev + (size_t)r->ev * np, w->gtl + tp, w->gth + tp, w->gown + tp);
    }
}

/* Adds the shadows of the slow piece r (masks mask[pos .. pos+cnt-1],
 * consecutive masks of one chain sharing their ends bit for bit) from point
 * p to the union, each by the rules of occ_shadow_len, from column col of
 * the grid (the classes and projections of the very tests and operations
 * of occ_shadow_len), except that the shadows of consecutive case-2 masks go
 * in as one interval: they abut at the projections of their shared ends, so
 * their union is [min, max] of those projections, clipped to [h0, h1] like
 * each of them.  *own counts p's own masks (skipped).  Returns 1 when p is
 * hidden, 0 when not (yet), -1 when out of memory. */
static int grid_shadows(const occ_tree *t, const occ_pt *p, const occ_run *r, int col,
                        double h0, double h1, double eps, double tol, thread_ws *w,
                        occ_union *u, int *own)
{
    double s0, s1;
    int hidden = 0, np = w->gnp;
    size_t tp = (size_t)r->tp * np + col;
    *own += (int)w->gown[tp];
    for (int wd = 0; wd * EV_BITS < r->cnt; wd++) {
        unsigned long long m = w->gev[(size_t)(r->ev + wd) * np + col];
        while (m) { /* the masks of its events, in order */
            int k = wd * EV_BITS + __builtin_ctzll(m);
            size_t at = (size_t)(r->sl + k) * np + col;
            m &= m - 1;
            double lo = w->gpa[at], hi = w->gpb[at];
            if (lo <= hi) { /* a case-2 stretch ends at mask k */
                s0 = lo < h0 ? h0 : lo;
                s1 = hi > h1 ? h1 : hi;
                if (s1 > s0 && (hidden = union_add(w, u, s0, s1, p->lo, p->hi, tol)))
                    return hidden;
            }
            if (w->gkind[at] == 0 && /* any other case */
                occ_shadow_len(p->px, p->pz, &t->mask[r->pos + k], t->len[r->pos + k], h0, h1,
                               eps, &s0, &s1) &&
                (hidden = union_add(w, u, s0, s1, p->lo, p->hi, tol)))
                return hidden;
        }
    }
    double lo = w->gtl[tp], hi = w->gth[tp];
    if (lo <= hi) { /* the stretch open at the end */
        s0 = lo < h0 ? h0 : lo;
        s1 = hi > h1 ? h1 : hi;
        if (s1 > s0)
            hidden = union_add(w, u, s0, s1, p->lo, p->hi, tol);
    }
    return hidden;
}

/* Stages 5-7 for one point from the group's certain list and candidate
 * runs (w->run: maximal runs of consecutive chain masks among the
 * candidates; a lone mask is a run of one). */
static sp_status eval_point(const occ_tree *t, const sp_emitter *e, const occ_pt *p, int col,
                            double h0, double h1, const sp_occlude_opts *o, thread_ws *w,
                            occ_res *r, int buf)
{
    double tol = o->merge_tol_mm, eps = o->geom_eps_mm, s0, s1;
    *r = (occ_res){-1, buf, 0};
    sp_extent gap[2];
    int ngap = input_gaps_one(e, h0, h1, gap);
    if (ngap >= 0 && w->nrun == 0 && w->ug.count == 0 && t->nmask == t->ntree) {
        /* nothing can shadow it (a group with no candidates and no certain
         * interval, no wild mask): its union is its input gaps, sorted
         * already; merged as at the end of the general path */
        int n = 0;
        for (int k = 0; k < ngap && n >= 0; k++)
            w->c.shadows++, n = push_shadow(w, n, gap[k].start, gap[k].end);
        if (n < 0 || merge_shadows(w, n, tol))
            return SP_ERR_NOMEM;
        return finish_point(w, p, tol, r, buf);
    }
    /* the union starts from C and the point's input gaps (the closure does
     * not depend on the order of insertion) */
    occ_union u = {0, 0};
    for (int k = 0; k < w->ug.count && u.n >= 0; k++)
        u.n = push_shadow(w, u.n, w->ug.v[k].start, w->ug.v[k].end);
    if (u.n < 0)
        return SP_ERR_NOMEM;
    u.merged = u.n;
    int hidden = 0;
    if (ngap < 0) { /* several input regions: the general rule */
        sp_extents_clear(&w->gaps);
        if (occ_insert_input_gaps(e, h0, h1, tol, &w->gaps, &w->tmp))
            return SP_ERR_NOMEM;
        for (int k = 0; k < w->gaps.count && !hidden; k++)
            hidden = union_add(w, &u, w->gaps.v[k].start, w->gaps.v[k].end, p->lo, p->hi, tol);
    } else {
        for (int k = 0; k < ngap && !hidden; k++)
            hidden = union_add(w, &u, gap[k].start, gap[k].end, p->lo, p->hi, tol);
    }
    if (hidden < 0)
        return SP_ERR_NOMEM;
    if (hidden) {
        w->c.dropped++;
        return SP_OK;
    }
    size_t tests = 0;
    int nwild = t->nmask - t->ntree; /* wild: tested for all */
    const double *pj = w->pj;
    project_all(p->px, p->pz, w->vx, w->vz, w->pj, w->nv);
    for (int q = 0; q < w->nrun + 1 && !hidden; q++) {
        int pos = q < w->nrun ? w->run[q].pos : t->ntree;
        int cnt = q < w->nrun ? w->run[q].cnt : nwild;
        tests += (size_t)cnt;
        if (q < w->nrun && w->run[q].v0 >= 0) { /* case 2 for the whole group */
            double lo, hi;
            min_max(pj + w->run[q].v0, w->run[q].nv, &lo, &hi);
            s0 = lo < h0 ? h0 : lo;
            s1 = hi > h1 ? h1 : hi;
            if (s1 > s0 && (hidden = union_add(w, &u, s0, s1, p->lo, p->hi, tol)) < 0)
                return SP_ERR_NOMEM;
            continue;
        }
        if (q < w->nrun) { /* consecutive masks of one chain */
            int own = 0;
            if ((hidden = grid_shadows(t, p, &w->run[q], col, h0, h1, eps, tol, w, &u, &own)) < 0)
                return SP_ERR_NOMEM;
            tests -= (size_t)own;
            continue;
        }
        for (int i = pos; i < pos + cnt && !hidden; i++) { /* wild: mask by mask */
            const sp_mask *m = &t->mask[i];
            if (occ_own_mask(e, m)) {
                tests--;
                continue;
            }
            if (occ_shadow_len(p->px, p->pz, m, t->len[i], h0, h1, eps, &s0, &s1) &&
                (hidden = union_add(w, &u, s0, s1, p->lo, p->hi, tol)) < 0)
                return SP_ERR_NOMEM;
        }
    }
    w->c.tests += tests;
    if (hidden) {
        w->c.dropped++;
        return SP_OK;
    }
    if (merge_shadows(w, u.n, tol))
        return SP_ERR_NOMEM;
    return finish_point(w, p, tol, r, buf);
}

/* Stages 6 and 7 for a point whose union of shadows is w->occ. */
static sp_status finish_point(thread_ws *w, const occ_pt *p, double tol, occ_res *r, int buf)
{
    if (occ_covers(&w->occ, p->lo, p->hi, tol)) {
        w->c.dropped++;
        return SP_OK;
    }
    if (sp_extents_complement(&w->occ, p->lo, p->hi, &w->vis))
        return SP_ERR_NOMEM;
    if (w->vis.count == 0) {
        w->c.dropped++;
        return SP_OK;
    }
    w->c.out++;
    return store_regions(w, &w->vis, r, buf);
}

/* A point that was never grouped (a huge coordinate): all masks. */
static sp_status eval_alone(const occ_tree *t, const sp_emitter *e, const occ_pt *p,
                            double h0, double h1, const sp_occlude_opts *o, thread_ws *w,
                            occ_res *r, int buf)
{
    w->ncand = 0;
    if (grow_ints(&w->cand, &w->cap_cand, t->ntree))
        return SP_ERR_NOMEM;
    for (int k = 0; k < t->ntree; k++)
        w->cand[w->ncand++] = k;
    if (make_runs(t, w))
        return SP_ERR_NOMEM;
    w->nv = w->ns = 0; /* no run is fast: no group */
    for (int q = 0; q < w->nrun; q++)
        w->run[q].sl = w->ns, w->run[q].ev = w->nsw, w->run[q].tp = w->nsp,
        w->ns += w->run[q].cnt, w->nsw += EV_WORDS(w->run[q].cnt), w->nsp++;
    if (grid_reserve(w, 1))
        return SP_ERR_NOMEM;
    w->gpx[0] = p->px, w->gpz[0] = p->pz, w->gq0[0] = e->polygon[0], w->gq1[0] = e->polygon[1];
    slow_grid(t, o->geom_eps_mm, 1, w);
    sp_extents_clear(&w->ug);
    return eval_point(t, e, p, 0, h0, h1, o, w, r, buf);
}

static sp_status process_groups(const sp_display *d, const sp_line *pts,
                                const sp_occlude_opts *o, line_ws *L, int g0, int g1,
                                thread_ws *w, int buf)
{
    double h0, h1;
    sp_display_extent(d, &h0, &h1);
    for (int gi = g0; gi < g1; gi++) {
        const occ_grp *g = &L->grp[gi];
        grp_ctx gc;
        sp_status st = group_setup(L, pts, g, h0, h1, o, w, &gc);
        if (!st)
            st = walk(&L->tree, &gc, w);
        /* the points in turns of at most GRID_MAX cells of the grid */
        int turn = w->ns == 0 ? g->count : w->ns < GRID_MAX ? GRID_MAX / w->ns : 1;
        turn = turn < g->count ? turn : g->count;
        if (!st)
            st = grid_reserve(w, turn);
        w->c.groups++;
        for (int k0 = 0; k0 < g->count && !st; k0 += turn) {
            int k1 = k0 + turn < g->count ? k0 + turn : g->count;
            for (int k = k0; k < k1; k++)
                grid_point(L, pts, L->keys[g->first + k].i, w, k - k0);
            slow_grid(&L->tree, o->geom_eps_mm, k1 - k0, w);
            for (int k = k0; k < k1 && !st; k++) {
                int i = L->keys[g->first + k].i;
                st = eval_point(&L->tree, &pts->pts[i], &L->pt[i], k - k0, h0, h1, o, w,
                                &L->res[i], buf);
            }
        }
        if (st)
            return st;
    }
    return SP_OK;
}

/* ------------------------------------------------------------------ */
/* Lines                                                               */
/* ------------------------------------------------------------------ */

static sp_status prepare_line(const sp_display *d, const sp_line *pts, const sp_mask_line *ml,
                              const sp_occlude_opts *o, line_ws *L, thread_ws *w, int buf)
{
    sp_status st = occ_tree_build(&L->tree, ml ? ml->v : NULL, ml ? ml->count : 0,
                                  o->geom_eps_mm);
    if (!st)
        st = prepare_points(d, pts, o, L, &w->c);
    if (st)
        return st;
    /* Groups along the input order when it is coherent (dense surfaces
     * come contour by contour, so neighbours follow each other: groups of
     * about GROUP_SIZE_MM), else along the Morton order (edge points are
     * sorted by x only) unless that makes more groups.  Any grouping gives
     * the same result; this saves the sort where it is not needed. */
    make_groups(pts, L);
    if (L->ngrp * (long)COHERENT_POINTS > L->nkeys) {
        int ngrp = L->ngrp;
        memcpy(L->keys3, L->keys, (size_t)L->nkeys * sizeof *L->keys);
        morton_order(L);
        make_groups(pts, L);
        if (L->ngrp > ngrp) { /* the input order was better after all */
            memcpy(L->keys, L->keys3, (size_t)L->nkeys * sizeof *L->keys);
            make_groups(pts, L);
        }
    }
    double h0, h1;
    sp_display_extent(d, &h0, &h1);
    for (int i = 0; i < pts->count && !st; i++)
        if (L->res[i].cnt == -2)
            st = eval_alone(&L->tree, &pts->pts[i], &L->pt[i], h0, h1, o, w, &L->res[i], buf);
    return st;
}

/* Line j of the output: the visible points in input order.  Their regions
 * (in the buffers of threads b0 .. b1-1) are copied into the line's arena
 * in one block per buffer, not one store per point; emitters with knots go
 * through sp_pointset_add, which copies their knots too. */
static sp_status write_line(const sp_line *pts, const line_ws *L, const thread_ws *ws, int b0,
                            int b1, sp_pointset *out, int j)
{
    int n = 0;
    for (int i = 0; i < pts->count; i++)
        n += L->res[i].cnt > 0;
    if (n == 0)
        return SP_OK;
    if (occ_reserve_line(out, j, n))
        return SP_ERR_NOMEM;
    sp_extent *small[16], **block = small;
    if (b1 - b0 > 16 && !(block = calloc((size_t)(b1 - b0), sizeof *block)))
        return SP_ERR_NOMEM;
    sp_status st = SP_OK;
    for (int b = b0; b < b1 && !st; b++) {
        block[b - b0] = NULL;
        if (ws[b].rn > 0 &&
            !(block[b - b0] = sp_pointset_store(out, j, ws[b].rb, ws[b].rn * sizeof(sp_extent))))
            st = SP_ERR_NOMEM;
    }
    sp_line *l = &out->lines[j];
    for (int i = 0; i < pts->count && !st;) {
        if (L->res[i].cnt <= 0) {
            i++;
            continue;
        }
        if (pts->pts[i].amp.kind == SP_AMP_KNOTS) {
            sp_emitter v = pts->pts[i];
            v.nregions = L->res[i].cnt;
            v.regions = block[L->res[i].buf - b0] + L->res[i].off;
            st = sp_pointset_add(out, j, &v) ? SP_ERR_NOMEM : SP_OK;
            i++;
            continue;
        }
        int k = i + 1; /* a run of visible emitters without knots: one copy */
        while (k < pts->count && L->res[k].cnt > 0 && pts->pts[k].amp.kind != SP_AMP_KNOTS)
            k++;
        sp_emitter *v = l->pts + l->count;
        memcpy(v, pts->pts + i, (size_t)(k - i) * sizeof *v);
        for (int q = i; q < k; q++, v++) {
            v->nregions = L->res[q].cnt;
            v->regions = block[L->res[q].buf - b0] + L->res[q].off;
        }
        l->count += k - i;
        i = k;
    }
    if (block != small)
        free(block);
    return st;
}

static void thread_ws_free(thread_ws *w)
{
    free(w->stack);
    free(w->cand);
    free(w->run);
    free(w->run2);
    free(w->vx);
    free(w->vz);
    free(w->pj);
    free(w->cb);
    free(w->sh);
    free(w->own);
    free(w->flag);
    free(w->keep);
    free(w->gpx);
    free(w->gpz);
    free(w->gpa);
    free(w->gpb);
    free(w->gq0);
    free(w->gq1);
    free(w->gkind);
    free(w->gev);
    free(w->gtl);
    free(w->gth);
    free(w->gown);
    free(w->rb);
    sp_extents_free(&w->ug);
    sp_extents_free(&w->occ);
    sp_extents_free(&w->vis);
    sp_extents_free(&w->tmp);
    sp_extents_free(&w->gaps);
    sp_extents_free(&w->common);
}

static size_t thread_ws_bytes(const thread_ws *w)
{
    size_t b = sizeof *w + (size_t)(w->cap_stack + w->cap_cand + w->cap_own) * sizeof(int) +
               (size_t)w->cap_cb * sizeof(occ_cand) + (size_t)w->cap_sh * sizeof(sp_extent) +
               (size_t)(w->cap_run + w->cap_run2) * sizeof(occ_run) +
               3 * (size_t)w->cap_v * sizeof(double) + (size_t)(w->cap_flag + w->cap_keep) * sizeof(long long) +
               (size_t)w->cap_gp * (2 * sizeof(double) + 2 * sizeof(long long)) +
               (size_t)w->cap_grid * (2 * sizeof(double) + sizeof(long long)) +
               (size_t)w->cap_gev * sizeof(unsigned long long) +
               (size_t)w->cap_gtl * (2 * sizeof(double) + sizeof(long long)) +
               w->rcap * sizeof(sp_extent);
    const sp_extent_list *l[6] = {&w->ug, &w->occ, &w->vis, &w->tmp, &w->gaps, &w->common};
    for (int k = 0; k < 6; k++)
        b += (size_t)l[k]->cap * sizeof(sp_extent);
    return b;
}

static void line_ws_free(line_ws *L)
{
    occ_tree_free(&L->tree);
    free(L->pt);
    free(L->keys);
    free(L->keys2);
    free(L->keys3);
    free(L->res);
    free(L->grp);
}

static size_t line_ws_bytes(const line_ws *L)
{
    return sizeof *L + occ_tree_bytes(&L->tree) +
           (size_t)L->cap_pt * (sizeof(occ_pt) + 3 * sizeof(pt_key) + sizeof(occ_res) + sizeof(occ_grp));
}

static void take_counts(thread_ws *w, occ_counts *c)
{
    c->dropped += w->c.dropped;
    c->out += w->c.out;
    c->tests += w->c.tests;
    c->shadows += w->c.shadows;
    c->nodes += w->c.nodes;
    c->groups += w->c.groups;
    memset(&w->c, 0, sizeof w->c);
}

/* One line by one thread. */
static sp_status one_line(const sp_display *d, const sp_line *pts, const sp_mask_line *ml,
                          const sp_occlude_opts *o, line_ws *L, thread_ws *ws, int t,
                          sp_pointset *out, int j, occ_counts *c)
{
    ws[t].rn = 0;
    sp_status st = prepare_line(d, pts, ml, o, L, &ws[t], t);
    if (!st)
        st = process_groups(d, pts, o, L, 0, L->ngrp, &ws[t], t);
    if (!st)
        st = write_line(pts, L, ws, t, t + 1, out, j);
    take_counts(&ws[t], c);
    return st;
}

sp_status occ_lines_fast(sp_context *ctx, const sp_display *d, const sp_pointset *pts,
                         const sp_maskset *masks, const sp_occlude_opts *o,
                         sp_pointset *out, occ_counts *c, size_t *scratch_peak)
{
    int nl = pts->nlines, nt = sp_context_threads(ctx);
    size_t npts = sp_pointset_count(pts);
    if (npts < 2048) /* waking the pool costs more than the work */
        nt = 1;
    line_ws *L = calloc((size_t)nt, sizeof *L);
    thread_ws *W = calloc((size_t)nt, sizeof *W);
    if (!L || !W) {
        free(L);
        free(W);
        return SP_ERR_NOMEM;
    }
    int failed = 0;
    if (nl >= 2 * nt || nt == 1) { /* parallel over lines */
        int done = 0;
#pragma omp parallel num_threads(nt)
        {
            int t = 0;
#ifdef _OPENMP
            t = omp_get_thread_num();
#endif
#pragma omp for schedule(dynamic, 1)
            for (int j = 0; j < nl; j++) {
                int bad;
#pragma omp atomic read
                bad = failed;
                if (bad)
                    continue;
                const sp_mask_line *ml = masks && j < masks->nlines ? &masks->lines[j] : NULL;
                if (one_line(d, &pts->lines[j], ml, o, &L[t], W, t, out, j, &c[j])) {
#pragma omp atomic write
                    failed = 1;
                }
                int now;
#pragma omp atomic capture
                now = ++done;
                if (t == 0) /* the callback is not thread-safe */
                    sp_progress(ctx, "occlude", (double)now / nl);
            }
        }
    } else { /* few lines: the groups of each line in parallel */
        for (int j = 0; j < nl && !failed; j++) {
            const sp_line *pl = &pts->lines[j];
            const sp_mask_line *ml = masks && j < masks->nlines ? &masks->lines[j] : NULL;
            for (int t = 0; t < nt; t++)
                W[t].rn = 0;
            if (prepare_line(d, pl, ml, o, &L[0], &W[0], 0)) {
                failed = 1;
                break;
            }
            int ng = L[0].ngrp;
#pragma omp parallel for schedule(dynamic, 16) num_threads(nt)
            for (int g = 0; g < ng; g++) {
                int t = 0, bad;
#ifdef _OPENMP
                t = omp_get_thread_num();
#endif
#pragma omp atomic read
                bad = failed;
                if (!bad && process_groups(d, pl, o, &L[0], g, g + 1, &W[t], t)) {
#pragma omp atomic write
                    failed = 1;
                }
            }
            if (!failed && write_line(pl, &L[0], W, 0, nt, out, j))
                failed = 1;
            for (int t = 0; t < nt; t++)
                take_counts(&W[t], &c[j]);
            sp_progress(ctx, "occlude", (double)(j + 1) / nl);
        }
    }
    size_t peak = 0;
    for (int t = 0; t < nt; t++) {
        peak += line_ws_bytes(&L[t]) + thread_ws_bytes(&W[t]);
        line_ws_free(&L[t]);
        thread_ws_free(&W[t]);
    }
    free(L);
    free(W);
    if (scratch_peak)
        *scratch_peak = peak;
    return failed ? SP_ERR_NOMEM : SP_OK;
}
