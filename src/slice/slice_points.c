/*
 * slice_points.c -- stage 1 of OccFilt (seed Appendix A,
 * OccFiltSceneDissect): polygon edges -> point sources per scanplane.
 *
 * An edge P-Q (ordered so that P.y <= Q.y) with rise dy and horizontal run
 * h = |(dx, dz)| is "steep" when dy >= h (within 45 degrees of vertical):
 * it gets one point where it crosses each scanplane y_j in [P.y, Q.y]:
 *     t = (y_j - P.y) / dy,   point = P + t (Q - P).
 * A shallower edge would be too sparse that way, so a DDA steps along it at
 * the spacing a vertical edge gets, s = scanplane_spacing: n = ceil(L / s)
 * points at t = (i + 1/2) / n, each assigned to the scanplane nearest its y
 * (its x and z are kept as they are: the seed's choice).  Edges whose y range
 * misses [y_bottom, y_top] give nothing.
 *
 * Shared edges: vertices are first identified by exact position (meshes
 * loaded from files often repeat a vertex per face), edges keyed by their
 * two vertex ids; an edge met in two polygons is sliced once and its points
 * record both polygons.  Steep edges meeting at a vertex that lies on a
 * scanplane each produce that vertex; such duplicates (within geom_eps) are
 * merged per scanplane.
 */
#include "scanplane.h"
#include "slice/slice_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct edge_rec {
    int a, b;     /* canonical vertex ids, a < b */
    int poly[2];  /* scene-global parent polygons, -1 if none */
    int src;      /* the (local) polygon it was read from            */
} edge_rec;

static int cmp_edge(const void *pa, const void *pb)
{
    const edge_rec *x = pa, *y = pb;
    if (x->a != y->a)
        return x->a < y->a ? -1 : 1;
    if (x->b != y->b)
        return x->b < y->b ? -1 : 1;
    return 0;
}

/* cmp_edge, ties broken by the polygon read from: a total order, so every
 * sort (serial or parallel) gives the order of a stable sort of the edges
 * as read, in which the first polygons of a shared edge are its first two
 * readers. */
static int cmp_edge_read(const void *pa, const void *pb)
{
    const edge_rec *x = pa, *y = pb;
    int c = cmp_edge(pa, pb);
    return c ? c : (x->src > y->src) - (x->src < y->src);
}

typedef struct vkey {
    sp_vec3 p;
    int id;
} vkey;

static int cmp_vkey(const void *pa, const void *pb)
{
    const vkey *x = pa, *y = pb;
    if (x->p.x != y->p.x)
        return x->p.x < y->p.x ? -1 : 1;
    if (x->p.y != y->p.y)
        return x->p.y < y->p.y ? -1 : 1;
    if (x->p.z != y->p.z)
        return x->p.z < y->p.z ? -1 : 1;
    return x->id < y->id ? -1 : x->id > y->id;
}

/* canon[v] = smallest vertex id at the same exact position. */
/*
 * qsort of n elements under a total order cmp, on up to `threads` threads:
 * parts sorted at the same time, then merged (a total order makes the
 * result the one sorted order, whatever the split).  Returns SP_ERR_NOMEM
 * when the merge buffer cannot be had.
 */
enum { SORT_PARTS_MAX = 8, SORT_PARALLEL_MIN = 20000 };

static sp_status sort_total(void *base, size_t n, size_t size,
                            int (*cmp)(const void *, const void *), int threads)
{
    int parts = threads < SORT_PARTS_MAX ? threads : SORT_PARTS_MAX;
    if (parts < 2 || n < SORT_PARALLEL_MIN) {
        qsort(base, n, size, cmp);
        return SP_OK;
    }
    char *b = base, *out = malloc(n * size);
    if (!out)
        return SP_ERR_NOMEM;
    size_t at[SORT_PARTS_MAX + 1];
    for (int k = 0; k <= parts; k++)
        at[k] = n * (size_t)k / (size_t)parts;
#pragma omp parallel for schedule(static, 1) num_threads(parts)
    for (int k = 0; k < parts; k++)
        qsort(b + at[k] * size, at[k + 1] - at[k], size, cmp);
    size_t head[SORT_PARTS_MAX];
    for (int k = 0; k < parts; k++)
        head[k] = at[k];
    for (size_t i = 0; i < n; i++) { /* the smallest head, lowest part on ties */
        int best = -1;
        for (int k = 0; k < parts; k++)
            if (head[k] < at[k + 1] &&
                (best < 0 || cmp(b + head[k] * size, b + head[best] * size) < 0))
                best = k;
        memcpy(out + i * size, b + head[best] * size, size);
        head[best]++;
    }
    memcpy(b, out, n * size);
    free(out);
    return SP_OK;
}

static sp_status canonical_vertices(const sp_mesh *m, int **canon_out, int threads)
{
    int n = m->nverts;
    int *canon = malloc((size_t)(n > 0 ? n : 1) * sizeof *canon);
    vkey *k = malloc((size_t)(n > 0 ? n : 1) * sizeof *k);
    if (!canon || !k) {
        free(canon);
        free(k);
        return SP_ERR_NOMEM;
    }
    for (int v = 0; v < n; v++)
        k[v] = (vkey){m->vert[v], v};
    if (sort_total(k, (size_t)n, sizeof *k, cmp_vkey, threads)) {
        free(canon);
        free(k);
        return SP_ERR_NOMEM;
    }
    for (int i = 0; i < n; i++) {
        int same = i > 0 && k[i].p.x == k[i - 1].p.x && k[i].p.y == k[i - 1].p.y &&
                   k[i].p.z == k[i - 1].p.z;
        canon[k[i].id] = same ? canon[k[i - 1].id] : k[i].id;
    }
    free(k);
    *canon_out = canon;
    return SP_OK;
}

/* The unique edges of mesh m with their parent polygons; culled[p] != 0
 * marks polygons (local ids) that give no points. */
static sp_status unique_edges(const sp_mesh *m, int poly_base,
                              const unsigned char *culled, edge_rec **out,
                              int *nout, int threads)
{
    int *canon = NULL;
    sp_status st = canonical_vertices(m, &canon, threads);
    if (st)
        return st;
    size_t total = 0;
    for (int p = 0; p < m->npolys; p++)
        total += (size_t)m->poly_count[p];
    edge_rec *e = malloc((total ? total : 1) * sizeof *e);
    if (!e) {
        free(canon);
        return SP_ERR_NOMEM;
    }
    int n = 0;
    for (int p = 0; p < m->npolys; p++) {
        int c = m->poly_count[p];
        const int *ix = m->index + m->poly_start[p];
        for (int k = 0; k < c; k++) {
            int a = canon[ix[k]], b = canon[ix[(k + 1) % c]];
            if (a == b)
                continue;
            e[n].a = a < b ? a : b;
            e[n].b = a < b ? b : a;
            e[n].poly[0] = culled && culled[p] ? -2 - p : poly_base + p;
            e[n].poly[1] = -1;
            e[n].src = p;
            n++;
        }
    }
    free(canon);
    if (sort_total(e, (size_t)n, sizeof *e, cmp_edge_read, threads)) {
        free(e);
        return SP_ERR_NOMEM;
    }
    /* Merge runs of the same edge: keep the first two polygons. */
    int w = 0;
    for (int i = 0; i < n;) {
        int j = i + 1;
        edge_rec r = e[i];
        for (; j < n && !cmp_edge(&e[i], &e[j]); j++)
            if (r.poly[1] == -1)
                r.poly[1] = e[j].poly[0];
        e[w++] = r;
        i = j;
    }
    /* Culled polygons were marked -2 - p: an edge whose polygons are all
     * culled gives no points; a culled parent still counts as "own". */
    int w2 = 0;
    for (int i = 0; i < w; i++) {
        int live = e[i].poly[0] >= 0 || e[i].poly[1] >= 0;
        for (int s = 0; s < 2; s++)
            if (e[i].poly[s] <= -2)
                e[i].poly[s] = poly_base + (-2 - e[i].poly[s]);
        if (live)
            e[w2++] = e[i];
    }
    *out = e;
    *nout = w2;
    return SP_OK;
}

/* A splitmix64 hash: the phase of point `index` of scanplane j. */
static double point_phase(const sp_occlude_opts *o, int j, int index)
{
    if (!o->random_phase)
        return 0.0;
    unsigned long long z = o->seed * 0x9E3779B97F4A7C15ULL + (unsigned long long)j * 0xBF58476D1CE4E5B9ULL +
                           (unsigned long long)index * 0x94D049BB133111EBULL + 0x632BE59BD9B4E5ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0) * 2.0 * M_PI;
}

static sp_status add_point(sp_pointset *ps, int j, sp_vec3 p, const int poly[2],
                           int object, const sp_occlude_opts *o)
{
    sp_emitter e = sp_emitter_make(p.x, p.z, o->amplitude, 0.0);
    e.polygon[0] = poly[0];
    e.polygon[1] = poly[1];
    e.object = object;
    return sp_pointset_add(ps, j, &e);
}

static sp_vec3 lerp3(sp_vec3 p, sp_vec3 q, double t)
{
    return (sp_vec3){p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), p.z + t * (q.z - p.z)};
}

/* One point per scanplane crossed (steep edges). */
static sp_status slice_steep(const sp_display *d, sp_vec3 p, sp_vec3 q,
                             const int poly[2], int object,
                             const sp_occlude_opts *o, sp_pointset *ps)
{
    int j0, j1, b0, b1;
    sp_slice_plane_range(d, p.y, q.y, o->geom_eps_mm, &j0, &j1);
    sp_occlude_band(d, o, &b0, &b1);
    j0 = j0 > b0 ? j0 : b0;
    j1 = j1 < b1 ? j1 : b1;
    double dy = q.y - p.y;
    for (int j = j0; j <= j1; j++) {
        double y = sp_display_scanplane_y(d, j);
        sp_vec3 x;
        if (fabs(y - p.y) <= o->geom_eps_mm)
            x = p; /* exact at a vertex, so duplicates merge exactly */
        else if (fabs(y - q.y) <= o->geom_eps_mm)
            x = q;
        else
            x = lerp3(p, q, (y - p.y) / dy);
        sp_status st = add_point(ps, j, x, poly, object, o);
        if (st)
            return st;
    }
    return SP_OK;
}

/* DDA at the vertical point spacing (shallow edges). */
static sp_status slice_shallow(const sp_display *d, sp_vec3 p, sp_vec3 q,
                               const int poly[2], int object,
                               const sp_occlude_opts *o, sp_pointset *ps)
{
    double s = d->scanplane_spacing_mm;
    double len = sqrt((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) +
                      (q.z - p.z) * (q.z - p.z));
    double nd = ceil(len / s);
    if (nd > 1e8)
        return SP_ERR_RANGE;
    int n = nd < 1 ? 1 : (int)nd, b0, b1;
    sp_occlude_band(d, o, &b0, &b1);
    for (int i = 0; i < n; i++) {
        sp_vec3 x = lerp3(p, q, (i + 0.5) / n);
        int j = sp_slice_nearest_plane(d, x.y);
        if (j < b0 || j > b1)
            continue; /* on no scanplane, or outside the band */
        sp_status st = add_point(ps, j, x, poly, object, o);
        if (st)
            return st;
    }
    return SP_OK;
}

/* 0 when an edge from height y_lo to y_hi gives no point to the band of
 * o: a point goes to a scanplane within half a spacing of its y (steep
 * edges: exactly at it), so edges further than that from the band's lines
 * are skipped before any point is made (a margin keeps rounding safe). */
static int edge_meets_band(const sp_display *d, const sp_occlude_opts *o, double y_lo,
                           double y_hi)
{
    int b0, b1;
    sp_occlude_band(d, o, &b0, &b1);
    if (b0 > b1)
        return 0;
    if (b0 == 0 && b1 == d->scanplanes - 1)
        return 1;
    double reach = 0.51 * d->scanplane_spacing_mm + o->geom_eps_mm;
    return y_hi >= sp_display_scanplane_y(d, b1) - reach &&
           y_lo <= sp_display_scanplane_y(d, b0) + reach;
}

static sp_status slice_edge(const sp_display *d, const sp_mesh *m,
                            const edge_rec *e, int object,
                            const sp_occlude_opts *o, sp_pointset *ps)
{
    sp_vec3 p = m->vert[e->a], q = m->vert[e->b];
    if (p.y > q.y) {
        sp_vec3 t = p;
        p = q;
        q = t;
    }
    double top = sp_display_scanplane_y(d, 0), bot = sp_display_scanplane_y(d, d->scanplanes - 1);
    if (q.y < bot - o->geom_eps_mm || p.y > top + o->geom_eps_mm)
        return SP_OK; /* wholly above or below the scanplanes */
    if (!edge_meets_band(d, o, p.y, q.y))
        return SP_OK;
    double h = hypot(q.x - p.x, q.z - p.z);
    if (q.y - p.y >= h && q.y - p.y > 0)
        return slice_steep(d, p, q, e->poly, object, o, ps);
    return slice_shallow(d, p, q, e->poly, object, o, ps);
}

/* Edges are sliced in this many chunks whatever the thread count, so that
 * the work divides the same way on any machine (the output would not
 * differ anyway: see slice_edges). */
enum { SLICE_CHUNKS = 64, SLICE_PARALLEL_MIN = 2048 };

/* The points of chunk c's edges appended to out, line by line. */
static sp_status append_chunk(sp_pointset *out, const sp_pointset *part, int j)
{
    const sp_line *l = &part->lines[j];
    for (int i = 0; i < l->count; i++) {
        sp_status st = sp_pointset_add(out, j, &l->pts[i]);
        if (st)
            return st;
    }
    return SP_OK;
}

/*
 * Slice edges e[0..ne-1] of mesh m (object `object`) into out.  On several
 * threads the edges are cut into SLICE_CHUNKS runs, each sliced into its
 * own point set, and every line then takes its runs' points in run order:
 * exactly the order (and so, after the per-line sort, the output) of the
 * serial loop over the edges.  The first error in edge order is returned.
 */
static sp_status slice_edges(sp_context *ctx, const sp_display *d, const sp_mesh *m,
                             const edge_rec *e, int ne, int object,
                             const sp_occlude_opts *o, sp_pointset *out)
{
    int nt = sp_context_threads(ctx);
    sp_status st = SP_OK;
    if (nt <= 1 || ne < SLICE_PARALLEL_MIN) {
        for (int k = 0; k < ne && !st; k++)
            st = slice_edge(d, m, &e[k], object, o, out);
        return st;
    }
    sp_pointset *part = calloc(SLICE_CHUNKS, sizeof *part);
    sp_status *cst = calloc(SLICE_CHUNKS, sizeof *cst);
    if (!part || !cst) {
        free(part);
        free(cst);
        return SP_ERR_NOMEM;
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (int c = 0; c < SLICE_CHUNKS; c++) {
        int k0 = (int)((long long)ne * c / SLICE_CHUNKS);
        int k1 = (int)((long long)ne * (c + 1) / SLICE_CHUNKS);
        sp_status s = sp_pointset_init(&part[c], d->scanplanes);
        for (int k = k0; k < k1 && !s; k++)
            s = slice_edge(d, m, &e[k], object, o, &part[c]);
        cst[c] = s;
    }
    for (int c = 0; c < SLICE_CHUNKS && !st; c++)
        st = cst[c];
    if (!st) {
        int bad = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) reduction(| : bad)
        for (int j = 0; j < d->scanplanes; j++)
            for (int c = 0; c < SLICE_CHUNKS && !bad; c++)
                bad |= append_chunk(out, &part[c], j) != SP_OK;
        st = bad ? SP_ERR_NOMEM : SP_OK;
    }
    for (int c = 0; c < SLICE_CHUNKS; c++)
        sp_pointset_free(&part[c]);
    free(part);
    free(cst);
    return st;
}

static int cmp_emitter_xz(const void *pa, const void *pb)
{
    const sp_emitter *x = pa, *y = pb;
    if (x->x != y->x)
        return x->x < y->x ? -1 : 1;
    if (x->z != y->z)
        return x->z < y->z ? -1 : 1;
    return 0;
}

/* Sort a line by x and merge points within eps of each other (vertices on
 * a scanplane produced by several edges). */
static void dedupe_line(sp_line *l, double eps)
{
    if (l->count < 2)
        return;
    qsort(l->pts, (size_t)l->count, sizeof *l->pts, cmp_emitter_xz);
    /* The kept points are sorted by (x, z).  Among kept points with exactly
     * the x of point i (the run [rs, w)), the nearest in z is the last one,
     * so one comparison covers the run: an edge along z (a receding
     * horizontal edge gives many points of one x) stays linear instead of
     * quadratic.  Kept points of other x within eps are scanned as before. */
    int w = 0, rs = 0;
    for (int i = 0; i < l->count; i++) {
        const sp_emitter *e = &l->pts[i];
        if (w > 0 && l->pts[w - 1].x != e->x)
            rs = w; /* e starts a new run of x */
        int dup = w > rs && fabs(e->z - l->pts[w - 1].z) <= eps;
        for (int k = rs - 1; !dup && k >= 0 && e->x - l->pts[k].x <= eps; k--)
            dup = fabs(e->z - l->pts[k].z) <= eps;
        if (!dup)
            l->pts[w++] = l->pts[i];
    }
    l->count = w;
}

sp_status sp_slice_points(sp_context *ctx, const sp_display *d,
                          const sp_mesh *meshes, int nmeshes,
                          const sp_occlude_opts *o, sp_pointset *out,
                          sp_occlude_stats *stats)
{
    sp_status st = sp_pointset_init(out, d->scanplanes);
    if (st)
        return sp_fail(ctx, st, "slice: out of memory");
    int base = 0, reported = 0;
    for (int i = 0; i < nmeshes && !st; i++) {
        const sp_mesh *m = &meshes[i];
        if ((st = sp_slice_check_mesh(ctx, m, i))) {
            reported = 1;
            break;
        }
        unsigned char *culled = NULL;
        if (o->backface_cull && (st = sp_slice_backfaces(d, m, &culled)))
            break;
        edge_rec *e = NULL;
        int ne = 0;
        st = unique_edges(m, base, culled, &e, &ne, sp_context_threads(ctx));
        free(culled);
        if (!st)
            st = slice_edges(ctx, d, m, e, ne, i, o, out);
        free(e);
        base += m->npolys;
    }
    if (st) {
        sp_pointset_free(out);
        if (!reported)
            sp_fail(ctx, st, "slice: %s while slicing edges",
                    st == SP_ERR_RANGE ? "an edge is too long for the scanplane spacing"
                                       : sp_strerror(st));
        return st;
    }
    size_t n = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(sp_context_threads(ctx)) \
    reduction(+ : n) if (out->nlines > 1)
    for (int j = 0; j < out->nlines; j++) {
        sp_line *l = &out->lines[j];
        dedupe_line(l, o->geom_eps_mm);
        for (int k = 0; k < l->count; k++)
            l->pts[k].phase = point_phase(o, j, k);
        n += (size_t)l->count;
    }
    if (stats)
        stats->points_edges = n;
    return SP_OK;
}
