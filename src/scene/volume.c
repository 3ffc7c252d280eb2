/*
 * volume.c -- the imaged volume (its definition is above sp_volume in
 * scene.h and in docs/scene.md) and the per-object report of
 * `scanplane info`, the volume check of `occlude` and `render`.
 *
 * The view-zone condition is exact for a point source: the ray from
 * P = (x, z), z < 0, through the hologram position h continues to
 * x_e = h + (h - x) D / |z| at the eye distance D, which is increasing in
 * h, so the h an eye range [e_lo, e_hi] can see P through form one
 * interval, solved in closed form; the Nyquist interval comes from
 * sp_nyquist_interval; the three intervals (with the window) intersect.
 */
#include "scene/scene_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* tan of the largest direction used: 82 degrees, as sp_view_zone. */
#define TAN_MAX 7.0

void sp_volume_make(const sp_display *d, double z_min, double z_max, double x_min,
                    double x_max, sp_volume *v)
{
    sp_display_extent(d, &v->window_lo, &v->window_hi);
    v->y_hi = 0.5 * d->scanplanes * d->scanplane_spacing_mm;
    v->y_lo = -v->y_hi;
    v->z_min = z_min;
    v->z_max = z_max > 0 ? 0 : z_max;
    v->x_min = x_min;
    v->x_max = x_max;
    v->eye_z = d->viewer_distance_mm;
    /* the band's directions, as tangents: the Nyquist interval of a point
     * at unit depth below the hologram centre is [tan lo, tan hi] */
    double t_lo, t_hi;
    if (!sp_nyquist_interval(d, 0.0, -1.0, &t_lo, &t_hi))
        t_lo = t_hi = 0;
    t_lo = fmax(-TAN_MAX, fmin(TAN_MAX, t_lo));
    t_hi = fmax(-TAN_MAX, fmin(TAN_MAX, t_hi));
    v->eye_lo = v->eye_z * t_lo;
    v->eye_hi = v->eye_z * t_hi;
}

/* Side of the window an interval's centre lies on. */
static sp_volume_where side(const sp_volume *v, double lo, double hi)
{
    return 0.5 * (lo + hi) < 0.5 * (v->window_lo + v->window_hi) ? SP_VOL_LEFT : SP_VOL_RIGHT;
}

sp_volume_where sp_volume_locate(const sp_display *d, const sp_volume *v, sp_vec3 p,
                                 double *h_lo, double *h_hi)
{
    if (!(p.z < v->z_max) || !(p.z < 0))
        return SP_VOL_FRONT;
    if (p.z < v->z_min)
        return SP_VOL_DEEP;
    if (!(p.y < v->y_hi))
        return SP_VOL_ABOVE;
    if (!(p.y > v->y_lo))
        return SP_VOL_BELOW;
    if (p.x < v->x_min)
        return SP_VOL_LEFT;
    if (p.x > v->x_max)
        return SP_VOL_RIGHT;
    double depth = -p.z, D = v->eye_z;
    double b_lo = (v->eye_lo * depth + p.x * D) / (depth + D); /* seen from the view zone */
    double b_hi = (v->eye_hi * depth + p.x * D) / (depth + D);
    double n_lo, n_hi;
    if (!sp_nyquist_interval(d, p.x, p.z, &n_lo, &n_hi))
        return side(v, b_lo, b_hi);
    double c_lo = fmax(n_lo, b_lo), c_hi = fmin(n_hi, b_hi);
    if (!(c_lo <= c_hi)) /* the directions it radiates reach no eye */
        return side(v, b_lo, b_hi);
    double lo = fmax(c_lo, v->window_lo), hi = fmin(c_hi, v->window_hi);
    if (!(lo <= hi))
        return side(v, c_lo, c_hi);
    if (h_lo)
        *h_lo = lo;
    if (h_hi)
        *h_hi = hi;
    return SP_VOL_INSIDE;
}

const char *sp_volume_where_text(sp_volume_where w)
{
    static const char *const text[] = {"inside",
                                       "in front of the hologram",
                                       "behind the depth range",
                                       "above every scanplane",
                                       "below every scanplane",
                                       "beside the window, to its left",
                                       "beside the window, to its right"};
    return w >= 0 && w < SP_VOL_NWHERE ? text[w] : "nowhere";
}

/* ---------------------------------------------------------------- */
/* Per-object report                                                 */
/* ---------------------------------------------------------------- */

#define MAX_EDGE_POINTS 2000000.0

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* The unique undirected edges of m as (lo << 32 | hi), sorted; *n. */
static uint64_t *unique_edges(const sp_mesh *m, size_t *n)
{
    size_t ne = 0;
    for (int p = 0; p < m->npolys; p++)
        ne += (size_t)m->poly_count[p];
    uint64_t *e = malloc((ne ? ne : 1) * sizeof *e);
    if (!e)
        return NULL;
    size_t k = 0;
    for (int p = 0; p < m->npolys; p++) {
        const int *ix = m->index + m->poly_start[p];
        for (int i = 0; i < m->poly_count[p]; i++) {
            uint32_t a = (uint32_t)ix[i], b = (uint32_t)ix[(i + 1) % m->poly_count[p]];
            e[k++] = a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a;
        }
    }
    qsort(e, k, sizeof *e, cmp_u64);
    size_t w = 0;
    for (size_t i = 0; i < k; i++)
        if (w == 0 || e[w - 1] != e[i])
            e[w++] = e[i];
    *n = w;
    return e;
}

static double dist(sp_vec3 a, sp_vec3 b)
{
    return sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

static void count_point(const sp_display *d, const sp_volume *v, sp_vec3 p, sp_object_report *r)
{
    r->where[sp_volume_locate(d, v, p, NULL, NULL)]++;
    r->points++;
}

/* Vertices once, then the interior points of every edge at <= step. */
static sp_status judge_points(sp_context *ctx, const sp_display *d, const sp_volume *v,
                              const sp_mesh *m, sp_object_report *r)
{
    for (int i = 0; i < m->nverts; i++)
        count_point(d, v, m->vert[i], r);
    if (m->npolys == 0)
        return SP_OK;
    size_t ne;
    uint64_t *e = unique_edges(m, &ne);
    if (!e)
        return sp_fail(ctx, SP_ERR_NOMEM, "out of memory (volume check)");
    double total = 0, step = d->scanplane_spacing_mm;
    for (size_t k = 0; k < ne; k++)
        total += dist(m->vert[e[k] >> 32], m->vert[e[k] & 0xffffffffu]);
    if (total / step > MAX_EDGE_POINTS)
        step = total / MAX_EDGE_POINTS;
    for (size_t k = 0; k < ne; k++) {
        sp_vec3 a = m->vert[e[k] >> 32], b = m->vert[e[k] & 0xffffffffu];
        double n = ceil(dist(a, b) / step);
        for (int i = 1; i < (int)n; i++) {
            double t = i / n;
            count_point(d, v, (sp_vec3){a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
                                        a.z + t * (b.z - a.z)}, r);
        }
    }
    free(e);
    return SP_OK;
}

/* Rows j whose cell [y_j - s/2, y_j + s/2] meets [lo, hi]. */
static void spanned_planes(const sp_display *d, double lo, double hi, int *first, int *last)
{
    *first = *last = -1;
    double s = d->scanplane_spacing_mm;
    for (int j = 0; j < d->scanplanes; j++) {
        double y = sp_display_scanplane_y(d, j);
        if (y - 0.5 * s < hi && y + 0.5 * s > lo) {
            if (*first < 0)
                *first = j;
            *last = j;
        }
    }
}

sp_status sp_scene_report(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                          int frame, const sp_volume *v, sp_object_report *out)
{
    for (int i = 0; i < sc->nobjects; i++) {
        sp_object_report *r = &out[i];
        memset(r, 0, sizeof *r);
        sp_mesh m;
        sp_status s = sp_scene_object_mesh(ctx, sc, i, frame, &m);
        if (s)
            return s;
        r->nverts = m.nverts;
        r->npolys = m.npolys;
        for (int p = 0; p < m.npolys; p++)
            r->polys_by_size[m.poly_count[p] == 3 ? 0 : m.poly_count[p] == 4 ? 1 : 2]++;
        sp_mesh_bounds(&m, &r->lo, &r->hi);
        spanned_planes(d, r->lo.y, r->hi.y, &r->plane_first, &r->plane_last);
        s = judge_points(ctx, d, v, &m, r);
        sp_mesh_free(&m);
        if (s)
            return s;
    }
    return SP_OK;
}
