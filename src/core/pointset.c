/*
 * pointset.c -- emitters grouped by scanplane.  The variable-length parts of
 * each emitter (visible regions, amplitude knots) are copied into an arena
 * owned by its line: a chain of blocks of at least ARENA_BLOCK bytes, bump
 * allocated, freed all at once with the point set.  Nothing is freed one
 * emitter at a time, so a million points cost a few hundred allocations,
 * and pointers into the arena stay valid while the line grows.
 */
#include "scanplane.h"
#include "core/nyquist.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sp_status sp_pointset_init(sp_pointset *ps, int nlines)
{
    memset(ps, 0, sizeof *ps);
    if (nlines < 0)
        return SP_ERR_INVALID;
    return sp_pointset_reserve_lines(ps, nlines);
}

sp_status sp_pointset_reserve_lines(sp_pointset *ps, int nlines)
{
    if (nlines <= ps->nlines)
        return SP_OK;
    sp_line *l = realloc(ps->lines, (size_t)nlines * sizeof *l);
    if (!l)
        return SP_ERR_NOMEM;
    memset(l + ps->nlines, 0, (size_t)(nlines - ps->nlines) * sizeof *l);
    ps->lines = l;
    ps->nlines = nlines;
    return SP_OK;
}

struct sp_arena_block {
    sp_arena_block *next;
    size_t used, size; /* bytes of data[] */
    _Alignas(8) unsigned char data[];
};

enum { ARENA_BLOCK = 64 * 1024 };

static void arena_free(sp_arena_block *b)
{
    while (b) {
        sp_arena_block *next = b->next;
        free(b);
        b = next;
    }
}

/* n bytes, 8-byte aligned, from the line's arena (a new block when the
 * current one is full). */
static void *arena_alloc(sp_line *l, size_t n)
{
    n = (n + 7) & ~(size_t)7;
    sp_arena_block *b = l->arena;
    if (!b || b->size - b->used < n) {
        size_t size = n > ARENA_BLOCK ? n : ARENA_BLOCK;
        if (size > ((size_t)1 << 40))
            return NULL;
        sp_arena_block *nb = malloc(sizeof *nb + size);
        if (!nb)
            return NULL;
        nb->used = 0;
        nb->size = size;
        nb->next = b;
        l->arena = b = nb;
    }
    void *p = b->data + b->used;
    b->used += n;
    return p;
}

void *sp_pointset_store(sp_pointset *ps, int j, const void *src, size_t n)
{
    if (j < 0 || j >= ps->nlines)
        return NULL;
    void *p = arena_alloc(&ps->lines[j], n ? n : 1);
    if (p && n)
        memcpy(p, src, n);
    return p;
}

void sp_pointset_free(sp_pointset *ps)
{
    if (!ps)
        return;
    for (int j = 0; j < ps->nlines; j++) {
        sp_line *l = &ps->lines[j];
        arena_free(l->arena);
        free(l->pts);
    }
    free(ps->lines);
    memset(ps, 0, sizeof *ps);
}

sp_status sp_pointset_add(sp_pointset *ps, int j, const sp_emitter *e)
{
    if (j < 0)
        return SP_ERR_INVALID;
    if (j >= ps->nlines && sp_pointset_reserve_lines(ps, j + 1))
        return SP_ERR_NOMEM;
    sp_line *l = &ps->lines[j];
    if (l->count == l->cap) {
        int cap = l->cap ? 2 * l->cap : 16;
        if (cap > (1 << 29))
            return SP_ERR_NOMEM;
        sp_emitter *p = realloc(l->pts, (size_t)cap * sizeof *p);
        if (!p)
            return SP_ERR_NOMEM;
        l->pts = p;
        l->cap = cap;
    }
    sp_emitter copy = *e;
    copy.regions = NULL;
    if (e->nregions > 0) {
        copy.regions = sp_pointset_store(ps, j, e->regions,
                                         (size_t)e->nregions * sizeof *copy.regions);
        if (!copy.regions)
            return SP_ERR_NOMEM;
    }
    if (e->amp.kind == SP_AMP_KNOTS) {
        if (e->amp.nknots < 2 || !e->amp.knots)
            return SP_ERR_INVALID;
        copy.amp.knots = sp_pointset_store(ps, j, e->amp.knots,
                                           (size_t)e->amp.nknots * sizeof *e->amp.knots);
        if (!copy.amp.knots)
            return SP_ERR_NOMEM;
    }
    l->pts[l->count++] = copy;
    return SP_OK;
}

sp_emitter sp_emitter_make(double x, double z, double amplitude, double phase)
{
    sp_emitter e;
    memset(&e, 0, sizeof e);
    e.x = x;
    e.z = z;
    e.amplitude = amplitude;
    e.phase = phase;
    e.amp.kind = SP_AMP_CONSTANT;
    e.nregions = -1;
    e.polygon[0] = e.polygon[1] = -1;
    e.object = -1;
    return e;
}

size_t sp_pointset_count(const sp_pointset *ps)
{
    size_t n = 0;
    for (int j = 0; j < ps->nlines; j++)
        n += (size_t)ps->lines[j].count;
    return n;
}

/* sp_emitter_range_in (core/nyquist.h, with the facet rule) with the band
 * computed on the spot. */
int sp_emitter_range(const sp_display *d, const sp_emitter *e, double *x_lo,
                     double *x_hi)
{
    sp_nyquist_band band = sp_nyquist_band_of(d);
    double h0, h1;
    sp_display_extent(d, &h0, &h1);
    return sp_emitter_range_in(&band, h0, h1, e, x_lo, x_hi);
}
