/*
 * shapes.c -- built-in polygon models, centred on the origin, in mm.
 *
 * Box and plate: quads.  Sphere, cylinder, torus and the general surface
 * of revolution share one generator: the profile (r_i, y_i) swept about y,
 *     P(i, phi) = (r_i cos phi, y_i, r_i sin phi),  phi_j = 2 pi j / S.
 * The quad [P(i,j), P(i+1,j), P(i+1,j+1), P(i,j+1)] has the Newell normal
 * dP/di x dP/dphi, which points to the right of the profile walked in
 * order in the (r, y) half plane (walking up at r > 0 faces +r): the
 * outside.  Profile points with r = 0 become one vertex on the axis and
 * their quads triangles, except a flat end disc, which is one n-gon (a
 * cylinder's caps).
 */
#include "scene/scene_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SP_MAX_SEGMENTS 100000
#define SP_MAX_GRID 4000000 /* profile points x segments: ~0.5 GB at most */

static sp_status check_size(sp_context *ctx, const char *what, double v)
{
    if (!(v > 0) || !isfinite(v))
        return sp_fail(ctx, SP_ERR_INVALID, "%s must be a positive length (mm), not %g",
                       what, v);
    return SP_OK;
}

static sp_status check_count(sp_context *ctx, const char *what, int n, int lo)
{
    if (n < lo || n > SP_MAX_SEGMENTS)
        return sp_fail(ctx, SP_ERR_INVALID, "%s must lie in [%d, %d], not %d",
                       what, lo, SP_MAX_SEGMENTS, n);
    return SP_OK;
}

sp_status sp_mesh_box(sp_context *ctx, double sx, double sy, double sz,
                      sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    sp_status s;
    if ((s = check_size(ctx, "box size x", sx)) || (s = check_size(ctx, "box size y", sy)) ||
        (s = check_size(ctx, "box size z", sz)))
        return s;
    double h[3] = {0.5 * sx, 0.5 * sy, 0.5 * sz};
    sp_mesh_builder b;
    sp_mb_init(&b);
    /* Corner c = bit0: +x, bit1: +y, bit2: +z. */
    for (int c = 0; c < 8 && !s; c++)
        s = sp_mb_vertex(ctx, &b, c & 1 ? h[0] : -h[0], c & 2 ? h[1] : -h[1],
                         c & 4 ? h[2] : -h[2]);
    /* Face with normal sign * e_a: corners in (u, v) = (a+1, a+2) order
     * (-,-) (+,-) (+,+) (-,+) turn about u x v = e_a; reversed for -e_a. */
    for (int a = 0; a < 3 && !s; a++)
        for (int sign = -1; sign <= 1 && !s; sign += 2) {
            int u = (a + 1) % 3, v = (a + 2) % 3, q[4];
            static const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
            for (int k = 0; k < 4; k++) {
                int kk = sign > 0 ? k : 3 - k;
                q[k] = (sign > 0 ? 1 << a : 0) | (du[kk] << u) | (dv[kk] << v);
            }
            s = sp_mb_polygon(ctx, &b, q, 4);
        }
    if (s) {
        sp_mb_free(&b);
        return s;
    }
    return sp_mb_finish(ctx, &b, out);
}

sp_status sp_mesh_plate(sp_context *ctx, double w, double h, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    sp_status s;
    if ((s = check_size(ctx, "plate width", w)) || (s = check_size(ctx, "plate height", h)))
        return s;
    double xyz[12] = {-0.5 * w, -0.5 * h, 0, 0.5 * w, -0.5 * h, 0,
                      0.5 * w,  0.5 * h,  0, -0.5 * w, 0.5 * h, 0};
    int count = 4, idx[4] = {0, 1, 2, 3};
    return sp_mesh_from_arrays(ctx, xyz, 4, &count, 1, idx, out);
}

/* Vertex index of profile point i at step j (axis points have one). */
static int grid_vertex(const int *first, const double *r, int i, int j, int segs)
{
    return r[i] == 0.0 ? first[i] : first[i] + j % segs;
}

/* Append ring `i` as one polygon (a flat cap), j ascending or not. */
static sp_status cap_polygon(sp_context *ctx, sp_mesh_builder *b, int first, int segs,
                             int ascending)
{
    int *q = malloc((size_t)segs * sizeof(int));
    if (!q)
        return sp_fail(ctx, SP_ERR_NOMEM, "revolve: out of memory");
    for (int j = 0; j < segs; j++)
        q[j] = first + (ascending ? j : segs - 1 - j);
    sp_status s = sp_mb_polygon(ctx, b, q, segs);
    free(q);
    return s;
}

/*
 * Sweep the profile; closed != 0 joins its last point to its first.  An
 * open profile that ends on the axis with a horizontal last segment ends
 * in a flat disc: that becomes one n-gon (no vertex at its centre), with
 * the orientation the triangle fan would have had.
 */
static sp_status revolve_grid(sp_context *ctx, const double *r, const double *y,
                              int n, int closed, int segs, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    if ((double)n * segs > SP_MAX_GRID)
        return sp_fail(ctx, SP_ERR_RANGE,
                       "%d profile points x %d segments exceeds %d vertices", n, segs,
                       SP_MAX_GRID);
    int cap0 = !closed && r[0] == 0.0 && y[1] == y[0];
    int cap1 = !closed && r[n - 1] == 0.0 && y[n - 2] == y[n - 1];
    int *first = malloc((size_t)n * sizeof(int));
    if (!first)
        return sp_fail(ctx, SP_ERR_NOMEM, "revolve: out of memory");
    sp_mesh_builder b;
    sp_mb_init(&b);
    sp_status s = SP_OK;
    for (int i = 0; i < n && !s; i++) {
        first[i] = b.m.nverts;
        if ((i == 0 && cap0) || (i == n - 1 && cap1))
            continue;
        int count = r[i] == 0.0 ? 1 : segs;
        for (int j = 0; j < count && !s; j++) {
            double phi = 2.0 * M_PI * j / segs;
            s = sp_mb_vertex(ctx, &b, r[i] * cos(phi), y[i], r[i] * sin(phi));
        }
    }
    int nseg = closed ? n : n - 1;
    for (int i = 0; i < nseg && !s; i++) {
        int i1 = (i + 1) % n;
        if ((i == 0 && cap0) || (i == n - 2 && cap1))
            continue;
        if (r[i] == 0.0 && r[i1] == 0.0)
            continue; /* along the axis: no surface */
        for (int j = 0; j < segs && !s; j++) {
            int q[4] = {grid_vertex(first, r, i, j, segs), grid_vertex(first, r, i1, j, segs),
                        grid_vertex(first, r, i1, j + 1, segs),
                        grid_vertex(first, r, i, j + 1, segs)};
            int t[4], k = 0;
            for (int m = 0; m < 4; m++)
                if (m == 0 || q[m] != t[k - 1])
                    t[k++] = q[m];
            if (k > 1 && t[k - 1] == t[0])
                k--;
            s = sp_mb_polygon(ctx, &b, t, k);
        }
    }
    if (!s && cap0)
        s = cap_polygon(ctx, &b, first[1], segs, 1);
    if (!s && cap1)
        s = cap_polygon(ctx, &b, first[n - 2], segs, 0);
    free(first);
    if (s) {
        sp_mb_free(&b);
        return s;
    }
    return sp_mb_finish(ctx, &b, out);
}

sp_status sp_mesh_revolve(sp_context *ctx, const double *r, const double *y,
                          int n, int segments, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    sp_status s = check_count(ctx, "revolve segments", segments, 3);
    if (s)
        return s;
    if (n < 2)
        return sp_fail(ctx, SP_ERR_INVALID, "revolve profile needs at least 2 points, not %d", n);
    for (int i = 0; i < n; i++) {
        if (!isfinite(r[i]) || !isfinite(y[i]) || r[i] < 0)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "revolve profile point %d: r must be >= 0 and both finite", i);
        if (i > 0 && r[i] == r[i - 1] && y[i] == y[i - 1])
            return sp_fail(ctx, SP_ERR_INVALID,
                           "revolve profile point %d repeats point %d (degenerate)", i, i - 1);
        if (i > 0 && r[i] == 0.0 && r[i - 1] == 0.0)
            return sp_fail(ctx, SP_ERR_INVALID,
                           "revolve profile points %d and %d both lie on the axis", i - 1, i);
    }
    return revolve_grid(ctx, r, y, n, 0, segments, out);
}

sp_status sp_mesh_sphere(sp_context *ctx, double radius, int segments,
                         int rings, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    sp_status s;
    if ((s = check_size(ctx, "sphere radius", radius)) ||
        (s = check_count(ctx, "sphere segments", segments, 3)) ||
        (s = check_count(ctx, "sphere rings", rings, 2)))
        return s;
    double *r = malloc((size_t)(rings + 1) * 2 * sizeof(double));
    if (!r)
        return sp_fail(ctx, SP_ERR_NOMEM, "sphere: out of memory");
    double *y = r + rings + 1;
    /* From the south pole up (theta from pi to 0), so the outside is +r. */
    for (int k = 0; k <= rings; k++) {
        double th = M_PI * (rings - k) / rings;
        r[k] = (k == 0 || k == rings) ? 0.0 : radius * sin(th);
        y[k] = radius * cos(th);
    }
    s = revolve_grid(ctx, r, y, rings + 1, 0, segments, out);
    free(r);
    return s;
}

sp_status sp_mesh_cylinder(sp_context *ctx, double radius, double height,
                           int segments, int caps, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    sp_status s;
    if ((s = check_size(ctx, "cylinder radius", radius)) ||
        (s = check_size(ctx, "cylinder height", height)) ||
        (s = check_count(ctx, "cylinder segments", segments, 3)))
        return s;
    double h = 0.5 * height;
    double r4[4] = {0, radius, radius, 0}, y4[4] = {-h, -h, h, h};
    if (caps)
        return revolve_grid(ctx, r4, y4, 4, 0, segments, out);
    return revolve_grid(ctx, r4 + 1, y4 + 1, 2, 0, segments, out);
}

sp_status sp_mesh_torus(sp_context *ctx, double major, double minor,
                        int segments, int sides, sp_mesh *out)
{
    memset(out, 0, sizeof *out);
    sp_status s;
    if ((s = check_size(ctx, "torus major radius", major)) ||
        (s = check_size(ctx, "torus minor radius", minor)) ||
        (s = check_count(ctx, "torus segments", segments, 3)) ||
        (s = check_count(ctx, "torus sides", sides, 3)))
        return s;
    if (minor >= major)
        return sp_fail(ctx, SP_ERR_INVALID,
                       "torus minor radius %g must be smaller than the major %g", minor, major);
    double *r = malloc((size_t)sides * 2 * sizeof(double));
    if (!r)
        return sp_fail(ctx, SP_ERR_NOMEM, "torus: out of memory");
    double *y = r + sides;
    /* The tube's circle walked counter-clockwise in (r, y): outside right. */
    for (int k = 0; k < sides; k++) {
        double t = 2.0 * M_PI * k / sides;
        r[k] = major + minor * cos(t);
        y[k] = minor * sin(t);
    }
    s = revolve_grid(ctx, r, y, sides, 1, segments, out);
    free(r);
    return s;
}
