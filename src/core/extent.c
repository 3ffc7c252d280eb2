/*
 * extent.c -- run-extent lists: sorted, pairwise-disjoint intervals on the
 * hologram line (mm).  Insertion is a union that keeps the list minimal; it
 * covers the seed's four cases (Appendix A, OccFiltExecuteOcclusion):
 *   1. disjoint from all:        inserted in sorted position;
 *   2. straddles some:           the contained ones are replaced by it;
 *   3. links two or more:        the outermost are joined, the rest dropped;
 *   4. overlaps at one end:      that neighbour is extended, the rest dropped.
 * All four are one operation here: find the first and last existing extents
 * that touch [start, end] (within tol), replace that run with their hull.
 */
#include "scanplane.h"

#include <stdlib.h>
#include <string.h>

void sp_extents_init(sp_extent_list *l) { memset(l, 0, sizeof *l); }

void sp_extents_free(sp_extent_list *l)
{
    if (!l)
        return;
    free(l->v);
    memset(l, 0, sizeof *l);
}

void sp_extents_clear(sp_extent_list *l) { l->count = 0; }

static sp_status reserve(sp_extent_list *l, int n)
{
    if (n <= l->cap)
        return SP_OK;
    int cap = l->cap ? l->cap : 4;
    while (cap < n) {
        if (cap > (1 << 28))
            return SP_ERR_NOMEM;
        cap *= 2;
    }
    sp_extent *v = realloc(l->v, (size_t)cap * sizeof *v);
    if (!v)
        return SP_ERR_NOMEM;
    l->v = v;
    l->cap = cap;
    return SP_OK;
}

/* Index of the first extent whose end >= x (binary search). */
static int first_ending_at_or_after(const sp_extent_list *l, double x)
{
    int lo = 0, hi = l->count;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (l->v[mid].end < x)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

sp_status sp_extents_insert(sp_extent_list *l, double start, double end,
                            double tol)
{
    if (start > end) {
        double t = start;
        start = end;
        end = t;
    }
    /* Extents [a, b] touching [start, end]: b >= start - tol, a <= end + tol. */
    int i = first_ending_at_or_after(l, start - tol);
    int j = i;
    while (j < l->count && l->v[j].start <= end + tol)
        j++;
    if (j > i) { /* cases 2-4: merge the run i..j-1 with the new extent */
        if (l->v[i].start < start)
            start = l->v[i].start;
        if (l->v[j - 1].end > end)
            end = l->v[j - 1].end;
        l->v[i].start = start;
        l->v[i].end = end;
        memmove(&l->v[i + 1], &l->v[j], (size_t)(l->count - j) * sizeof *l->v);
        l->count -= j - i - 1;
        return SP_OK;
    }
    if (reserve(l, l->count + 1)) /* case 1: disjoint */
        return SP_ERR_NOMEM;
    memmove(&l->v[i + 1], &l->v[i], (size_t)(l->count - i) * sizeof *l->v);
    l->v[i].start = start;
    l->v[i].end = end;
    l->count++;
    return SP_OK;
}

sp_status sp_extents_complement(const sp_extent_list *l, double lo, double hi,
                                sp_extent_list *out)
{
    sp_extents_clear(out);
    double x = lo;
    for (int i = 0; i < l->count && x < hi; i++) {
        const sp_extent *e = &l->v[i];
        if (e->end <= x)
            continue;
        if (e->start > x) {
            double b = e->start < hi ? e->start : hi;
            if (reserve(out, out->count + 1))
                return SP_ERR_NOMEM;
            out->v[out->count++] = (sp_extent){x, b};
        }
        if (e->end > x)
            x = e->end;
    }
    if (x < hi) {
        if (reserve(out, out->count + 1))
            return SP_ERR_NOMEM;
        out->v[out->count++] = (sp_extent){x, hi};
    }
    return SP_OK;
}

sp_status sp_extents_intersect(const sp_extent_list *l, const sp_extent *r, int n,
                               sp_extent_list *out)
{
    sp_extents_clear(out);
    int i = 0, k = 0; /* merge-walk of two sorted lists */
    while (i < l->count && k < n) {
        double a = l->v[i].start > r[k].start ? l->v[i].start : r[k].start;
        double b = l->v[i].end < r[k].end ? l->v[i].end : r[k].end;
        if (b > a) {
            if (reserve(out, out->count + 1))
                return SP_ERR_NOMEM;
            out->v[out->count++] = (sp_extent){a, b};
        }
        if (l->v[i].end < r[k].end)
            i++;
        else
            k++;
    }
    return SP_OK;
}

int sp_extents_covers(const sp_extent_list *l, double lo, double hi, double tol)
{
    for (int i = 0; i < l->count; i++)
        if (l->v[i].start <= lo + tol && l->v[i].end >= hi - tol)
            return 1;
    return 0;
}
