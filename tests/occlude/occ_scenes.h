/*
 * occ_scenes.h -- hand-built meshes for the occlusion tests (independent of
 * the scene loader), and a brute-force visibility oracle that shares no
 * code with src/slice or src/occlude.
 */
#ifndef OCC_SCENES_H
#define OCC_SCENES_H

#include "harness.h"
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static inline void occ_mesh_free(sp_mesh *m)
{
    free(m->vert);
    free(m->vnormal);
    free(m->poly_start);
    free(m->poly_count);
    free(m->index);
    free(m->pnormal);
    memset(m, 0, sizeof *m);
}

static inline void occ_mesh_alloc(sp_mesh *m, int nv, int np, int ni)
{
    memset(m, 0, sizeof *m);
    m->nverts = nv;
    m->npolys = np;
    m->vert = calloc((size_t)nv, sizeof *m->vert);
    m->poly_start = calloc((size_t)np, sizeof(int));
    m->poly_count = calloc((size_t)np, sizeof(int));
    m->index = calloc((size_t)ni, sizeof(int));
}

/* Rotation about x by ax, then y by ay, then z by az (radians). */
static inline sp_vec3 occ_rot(sp_vec3 v, double ax, double ay, double az)
{
    sp_vec3 a = {v.x, v.y * cos(ax) - v.z * sin(ax), v.y * sin(ax) + v.z * cos(ax)};
    sp_vec3 b = {a.x * cos(ay) + a.z * sin(ay), a.y, -a.x * sin(ay) + a.z * cos(ay)};
    sp_vec3 c = {b.x * cos(az) - b.y * sin(az), b.x * sin(az) + b.y * cos(az), b.z};
    return c;
}

/* A box: centre c, half sizes h, rotated; 6 quads CCW seen from outside.
 * Vertex i has corner bits x = i & 1, y = i & 2, z = i & 4. */
static inline void occ_box(sp_mesh *m, sp_vec3 c, sp_vec3 h, double ax, double ay,
                           double az)
{
    static const int f[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    occ_mesh_alloc(m, 8, 6, 24);
    for (int i = 0; i < 8; i++) {
        sp_vec3 v = {(i & 1) ? h.x : -h.x, (i & 2) ? h.y : -h.y, (i & 4) ? h.z : -h.z};
        v = occ_rot(v, ax, ay, az);
        m->vert[i] = (sp_vec3){c.x + v.x, c.y + v.y, c.z + v.z};
    }
    for (int p = 0; p < 6; p++) {
        m->poly_start[p] = 4 * p;
        m->poly_count[p] = 4;
        for (int k = 0; k < 4; k++)
            m->index[4 * p + k] = f[p][k];
    }
}

/* A single polygon from n points. */
static inline void occ_poly(sp_mesh *m, const sp_vec3 *v, int n)
{
    occ_mesh_alloc(m, n, 1, n);
    for (int i = 0; i < n; i++) {
        m->vert[i] = v[i];
        m->index[i] = i;
    }
    m->poly_count[0] = n;
}

/* A display for the tests: Mark I optics, fewer scanplanes. */
static inline void occ_display(sp_display *d, int scanplanes, double spacing)
{
    sp_display_default(d);
    d->scanplanes = scanplanes;
    d->scanplane_spacing_mm = spacing;
}

/* The seed's tumbling cubes, rebuilt by hand: three cubes in mutual
 * occultation about a common centre, at animation angle t. */
static inline void occ_tumbling(sp_mesh m[3], double t)
{
    sp_vec3 c0 = {0, 0, -60};
    sp_vec3 off[3] = {{-5, 2, 3}, {4, -1, -2}, {1, 5, -7}};
    for (int i = 0; i < 3; i++) {
        sp_vec3 o = occ_rot(off[i], 0.3 * t, t, 0.1);
        sp_vec3 c = {c0.x + o.x, c0.y + o.y, c0.z + o.z};
        occ_box(&m[i], c, (sp_vec3){3.5, 3.5, 3.5}, 0.4 + t, 0.7 * t + 0.2 * i, 0.3);
    }
}

/* --- brute force ---------------------------------------------------- */

typedef struct occ_seg {
    double ax, az, bx, bz;
    int poly;
} occ_seg;

/* Cross-sections of every face of meshes with the plane y, written
 * independently of src/slice: the closed set {q in face : q.y = y} of a
 * convex face is the segment between its extreme points, found here by
 * projecting every vertex-on-plane and every edge crossing onto the cut
 * direction (n x y-hat); a face in the plane contributes its edges. */
static inline int occ_sections(const sp_mesh *meshes, int n, double y, occ_seg *out,
                               int cap)
{
    int count = 0, base = 0;
    for (int i = 0; i < n; i++) {
        const sp_mesh *m = &meshes[i];
        for (int p = 0; p < m->npolys; p++) {
            int c = m->poly_count[p];
            const int *ix = m->index + m->poly_start[p];
            double best_lo = HUGE_VAL, best_hi = -HUGE_VAL;
            double lo_x = 0, lo_z = 0, hi_x = 0, hi_z = 0;
            int on = 0;
            /* plane normal by cross product of two edges from vertex 0 */
            sp_vec3 a0 = m->vert[ix[0]], a1 = m->vert[ix[1]], a2 = m->vert[ix[2]];
            sp_vec3 u = {a1.x - a0.x, a1.y - a0.y, a1.z - a0.z};
            sp_vec3 w = {a2.x - a0.x, a2.y - a0.y, a2.z - a0.z};
            sp_vec3 nn = {u.y * w.z - u.z * w.y, u.z * w.x - u.x * w.z, u.x * w.y - u.y * w.x};
            double dx = nn.z, dz = -nn.x; /* n x (0,1,0) = (-nz, 0, nx): any sign */
            for (int k = 0; k < c; k++)
                on += fabs(m->vert[ix[k]].y - y) < 1e-9;
            if (on == c) {
                for (int k = 0; k < c && count < cap; k++) {
                    sp_vec3 a = m->vert[ix[k]], b = m->vert[ix[(k + 1) % c]];
                    out[count++] = (occ_seg){a.x, a.z, b.x, b.z, base + p};
                }
                continue;
            }
            for (int k = 0; k < c; k++) {
                sp_vec3 a = m->vert[ix[k]], b = m->vert[ix[(k + 1) % c]];
                double px[2], pz[2];
                int np = 0;
                if (fabs(a.y - y) < 1e-9) {
                    px[np] = a.x, pz[np] = a.z, np++;
                } else if ((a.y - y) * (b.y - y) < 0 && fabs(b.y - y) >= 1e-9) {
                    double t = (y - a.y) / (b.y - a.y);
                    px[np] = a.x + t * (b.x - a.x), pz[np] = a.z + t * (b.z - a.z), np++;
                }
                for (int q = 0; q < np; q++) {
                    double key = px[q] * dx + pz[q] * dz;
                    if (key < best_lo)
                        best_lo = key, lo_x = px[q], lo_z = pz[q];
                    if (key > best_hi)
                        best_hi = key, hi_x = px[q], hi_z = pz[q];
                }
            }
            if (best_hi > best_lo && count < cap)
                out[count++] = (occ_seg){lo_x, lo_z, hi_x, hi_z, base + p};
        }
        base += m->npolys;
    }
    return count;
}

static inline double occ_orient(double ax, double az, double bx, double bz, double cx,
                                double cz)
{
    return (bx - ax) * (cz - az) - (bz - az) * (cx - ax);
}

/* 1 when the segment from (px, pz) to (x, 0) meets a section that is not
 * one of the point's own polygons. */
static inline int occ_blocked(const occ_seg *s, int n, double px, double pz, double x,
                              int own0, int own1)
{
    for (int k = 0; k < n; k++) {
        if (s[k].poly == own0 || s[k].poly == own1)
            continue;
        double o1 = occ_orient(px, pz, x, 0, s[k].ax, s[k].az);
        double o2 = occ_orient(px, pz, x, 0, s[k].bx, s[k].bz);
        double o3 = occ_orient(s[k].ax, s[k].az, s[k].bx, s[k].bz, px, pz);
        double o4 = occ_orient(s[k].ax, s[k].az, s[k].bx, s[k].bz, x, 0);
        double len = hypot(s[k].bx - s[k].ax, s[k].bz - s[k].az);
        if (fabs(o3) <= 1e-9 * len)
            continue; /* the point on the section's line (within 1e-9 mm):
                         grazing rays only */
        if (o1 * o2 <= 0 && o3 * o4 <= 0)
            return 1;
    }
    return 0;
}

/* --- comparing outputs ----------------------------------------------- */

/* 1 when x lies in one of e's visible regions; *dist = distance from x to
 * the nearest region end (HUGE_VAL when there is none). */
static inline int occ_in_regions(const sp_emitter *e, double x, double *dist)
{
    int in = 0;
    *dist = HUGE_VAL;
    for (int r = 0; r < e->nregions; r++) {
        if (x >= e->regions[r].start && x <= e->regions[r].end)
            in = 1;
        *dist = fmin(*dist, fmin(fabs(x - e->regions[r].start), fabs(x - e->regions[r].end)));
    }
    return in;
}

/* The same edge point (position and parent polygons). */
static inline int occ_same_point(const sp_emitter *a, const sp_emitter *b)
{
    return a->x == b->x && a->z == b->z && a->polygon[0] == b->polygon[0] &&
           a->polygon[1] == b->polygon[1];
}

#endif
