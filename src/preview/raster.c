/*
 * raster.c -- the preview: a z-buffer rasteriser with perspective from the
 * view-zone centre, flat or smooth per-pixel shading (seed eq. 2.1), an
 * optional polygon-edge overlay and the hologram's usable volume drawn as
 * a frame.  Camera, fill rule and shading are specified in preview.h.
 *
 * Attributes (world position, normal) are interpolated perspective-
 * correctly: a / w and 1 / w are linear in screen space.  Polygons are
 * clipped to w >= NEAR_MM in front of the eye, then fanned into triangles
 * (model polygons are convex).
 */
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NEAR_MM 1.0
#define MAX_CLIP 256 /* vertices of a clipped polygon handled in one go */

static const float BACKGROUND[3] = {0.06f, 0.06f, 0.08f};
static const float EDGE_COLOR[3] = {1.0f, 0.9f, 0.45f};
static const float VOLUME_COLOR[3] = {0.25f, 0.85f, 0.35f};

typedef struct {
    sp_vec3 p, n; /* world position and normal */
} cvert;

typedef struct {
    double u, v, iw; /* pixel coordinates and 1 / w            */
    sp_vec3 pw, nw;  /* position and normal times 1 / w        */
} svert;

typedef struct {
    sp_preview_camera cam;
    const sp_scene *sc;
    float *color;       /* 3 floats per pixel */
    float *zbuf;        /* view depth w, mm   */
    int *object;        /* may be NULL        */
    double slab_half;   /* scanplane slab: |y| <= slab_half is imaged */
    /* per polygon being drawn */
    const sp_material *mat;
    sp_shade_model model; /* the object's shading model (shade.h)      */
    int obj, smooth;
    sp_vec3 flat_n;
} raster;

static sp_vec3 v3(double x, double y, double z) { return (sp_vec3){x, y, z}; }
static sp_vec3 add(sp_vec3 a, sp_vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static sp_vec3 sub(sp_vec3 a, sp_vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static sp_vec3 mul(sp_vec3 a, double s) { return v3(a.x * s, a.y * s, a.z * s); }
static double dot(sp_vec3 a, sp_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static sp_vec3 unit(sp_vec3 a)
{
    double l = sqrt(dot(a, a));
    return l > 0 ? mul(a, 1.0 / l) : a;
}

void sp_preview_camera_make(const sp_display *d, const sp_scene_view *v,
                            sp_preview_camera *cam)
{
    double wh = d->samples * d->pitch_mm, hh = d->scanplanes * d->scanplane_spacing_mm;
    cam->width = v->width;
    cam->height = v->height;
    cam->eye_z = d->viewer_distance_mm;
    cam->focal_px = v->zoom * cam->eye_z * fmin(v->width / (1.25 * wh), v->height / (1.25 * hh));
}

int sp_preview_project(const sp_preview_camera *cam, sp_vec3 p, double *u, double *v)
{
    double w = cam->eye_z - p.z;
    if (!(w > 0))
        return 0;
    *u = 0.5 * cam->width + cam->focal_px * p.x / w;
    *v = 0.5 * cam->height - cam->focal_px * p.y / w;
    return 1;
}

/* ---------------------------------------------------------------- */
/* Shading: seed eq. 2.1                                             */
/* ---------------------------------------------------------------- */

static void shade(const raster *r, sp_vec3 p, sp_vec3 n, float out[3])
{
    const sp_scene *sc = r->sc;
    const sp_material *m = r->mat;
    sp_vec3 view = unit(sub(v3(0, 0, r->cam.eye_z), p));
    if (dot(n, view) < 0)
        n = mul(n, -1.0); /* two-sided: back faces are lit as seen */
    /* the object's model (eq. 2.1 for phong), as the hologram's points */
    sp_shade_lights lights = sp_shade_lights_of(sc);
    sp_shade_terms t = r->model.eval(&r->model, m, &lights, p, n, view);
    double body = t.ambient + t.diffuse, specular = t.specular;
    int outside = fabs(p.y) > r->slab_half;
    for (int k = 0; k < 3; k++) {
        double c = body * m->color[k] + specular;
        if (outside) /* not imaged by any scanplane: dim and redden */
            c = 0.35 * c + (k == 0 ? 0.2 : 0.0);
        out[k] = (float)(c < 0 ? 0 : c > 1 ? 1 : c);
    }
}

/* ---------------------------------------------------------------- */
/* Triangles                                                         */
/* ---------------------------------------------------------------- */

/* Edge function: > 0 when q is on the interior side of a -> b for a
 * triangle of positive area. */
static double edge_fn(double au, double av, double bu, double bv, double qu, double qv)
{
    return (bu - au) * (qv - av) - (bv - av) * (qu - au);
}

/* Tie rule for a pixel centre exactly on edge a -> b: of the two triangles
 * that share an edge (traversed in opposite directions), exactly one
 * takes it. */
static int owns_edge(const svert *a, const svert *b)
{
    double du = b->u - a->u, dv = b->v - a->v;
    return dv > 0 || (dv == 0 && du < 0);
}

static void shade_pixel(raster *r, int idx, double b0, double b1, double b2,
                        const svert *a, const svert *b, const svert *c)
{
    double iw = b0 * a->iw + b1 * b->iw + b2 * c->iw;
    if (!(iw > 0))
        return;
    double w = 1.0 / iw;
    if (!(w < r->zbuf[idx]))
        return;
    r->zbuf[idx] = (float)w;
    if (r->object)
        r->object[idx] = r->obj;
    sp_vec3 p = mul(add(add(mul(a->pw, b0), mul(b->pw, b1)), mul(c->pw, b2)), w);
    sp_vec3 n = r->smooth ? unit(add(add(mul(a->nw, b0), mul(b->nw, b1)), mul(c->nw, b2)))
                          : r->flat_n;
    shade(r, p, n, r->color + 3 * (size_t)idx);
}

static void draw_triangle(raster *r, const svert *a, const svert *b, const svert *c)
{
    double area = edge_fn(a->u, a->v, b->u, b->v, c->u, c->v);
    if (!(fabs(area) > 0) || !isfinite(area))
        return;
    if (area < 0) { /* orient counter-clockwise in pixel coordinates */
        const svert *t = b;
        b = c;
        c = t;
        area = -area;
    }
    double umin = fmin(a->u, fmin(b->u, c->u)), umax = fmax(a->u, fmax(b->u, c->u));
    double vmin = fmin(a->v, fmin(b->v, c->v)), vmax = fmax(a->v, fmax(b->v, c->v));
    /* Pixels whose centre i + 0.5 can lie inside [umin, umax]. */
    int i0 = (int)fmax(0.0, ceil(umin - 0.5)), i1 = (int)fmin(r->cam.width - 1.0, floor(umax - 0.5));
    int j0 = (int)fmax(0.0, ceil(vmin - 0.5)), j1 = (int)fmin(r->cam.height - 1.0, floor(vmax - 0.5));
    int own_bc = owns_edge(b, c), own_ca = owns_edge(c, a), own_ab = owns_edge(a, b);
    double inv = 1.0 / area;
    for (int j = j0; j <= j1; j++) {
        double qv = j + 0.5;
        for (int i = i0; i <= i1; i++) {
            double qu = i + 0.5;
            double e0 = edge_fn(b->u, b->v, c->u, c->v, qu, qv); /* weight of a */
            double e1 = edge_fn(c->u, c->v, a->u, a->v, qu, qv); /* weight of b */
            double e2 = edge_fn(a->u, a->v, b->u, b->v, qu, qv); /* weight of c */
            if (e0 < 0 || e1 < 0 || e2 < 0)
                continue;
            if ((e0 == 0 && !own_bc) || (e1 == 0 && !own_ca) || (e2 == 0 && !own_ab))
                continue;
            shade_pixel(r, j * r->cam.width + i, e0 * inv, e1 * inv, e2 * inv, a, b, c);
        }
    }
}

/* Clip a polygon to w >= NEAR_MM (Sutherland-Hodgman, one plane). */
static int clip_near(const raster *r, const cvert *in, int n, cvert *out)
{
    int m = 0;
    for (int i = 0; i < n && m < MAX_CLIP - 1; i++) {
        const cvert *a = &in[i], *b = &in[(i + 1) % n];
        double wa = r->cam.eye_z - a->p.z - NEAR_MM, wb = r->cam.eye_z - b->p.z - NEAR_MM;
        if (wa >= 0)
            out[m++] = *a;
        if ((wa >= 0) != (wb >= 0)) {
            double t = wa / (wa - wb);
            out[m].p = add(a->p, mul(sub(b->p, a->p), t));
            out[m].n = add(a->n, mul(sub(b->n, a->n), t));
            m++;
        }
    }
    return m;
}

static void to_screen(const raster *r, const cvert *c, svert *s)
{
    double w = r->cam.eye_z - c->p.z;
    s->iw = 1.0 / w;
    s->u = 0.5 * r->cam.width + r->cam.focal_px * c->p.x * s->iw;
    s->v = 0.5 * r->cam.height - r->cam.focal_px * c->p.y * s->iw;
    s->pw = mul(c->p, s->iw);
    s->nw = mul(c->n, s->iw);
}

static void draw_polygon(raster *r, const sp_mesh *m, int p)
{
    cvert in[MAX_CLIP], clipped[MAX_CLIP];
    svert sv[MAX_CLIP];
    const int *ix = m->index + m->poly_start[p];
    int n = m->poly_count[p] < MAX_CLIP / 2 ? m->poly_count[p] : MAX_CLIP / 2;
    for (int i = 0; i < n; i++) {
        in[i].p = m->vert[ix[i]];
        in[i].n = m->vnormal[ix[i]];
    }
    int k = clip_near(r, in, n, clipped);
    for (int i = 0; i < k; i++)
        to_screen(r, &clipped[i], &sv[i]);
    r->flat_n = m->pnormal[p];
    for (int i = 1; i + 1 < k; i++)
        draw_triangle(r, &sv[0], &sv[i], &sv[i + 1]);
}

/* ---------------------------------------------------------------- */
/* Lines (edges, the volume frame), depth-tested, not depth-writing  */
/* ---------------------------------------------------------------- */

/* Liang-Barsky: narrow [*t0, *t1] so that lo <= p + t d <= hi. */
static int clip_1d(double p, double d, double lo, double hi, double *t0, double *t1)
{
    if (d == 0)
        return p >= lo && p <= hi;
    double ta = (lo - p) / d, tb = (hi - p) / d;
    if (ta > tb) {
        double t = ta;
        ta = tb;
        tb = t;
    }
    *t0 = fmax(*t0, ta);
    *t1 = fmin(*t1, tb);
    return *t0 <= *t1;
}

static void draw_line(raster *r, sp_vec3 a, sp_vec3 b, const float rgb[3])
{
    double wa = r->cam.eye_z - a.z - NEAR_MM, wb = r->cam.eye_z - b.z - NEAR_MM;
    if (wa < 0 && wb < 0)
        return;
    if (wa < 0)
        a = add(a, mul(sub(b, a), wa / (wa - wb)));
    else if (wb < 0)
        b = add(a, mul(sub(b, a), wa / (wa - wb)));
    cvert ca = {a, {0, 0, 0}}, cb = {b, {0, 0, 0}};
    svert sa, sb;
    to_screen(r, &ca, &sa);
    to_screen(r, &cb, &sb);
    double du = sb.u - sa.u, dv = sb.v - sa.v, t0 = 0, t1 = 1;
    if (!clip_1d(sa.u, du, 0, r->cam.width - 1e-9, &t0, &t1) ||
        !clip_1d(sa.v, dv, 0, r->cam.height - 1e-9, &t0, &t1))
        return;
    int steps = (int)ceil(fmax(fabs(du), fabs(dv)) * (t1 - t0)) + 1;
    for (int k = 0; k <= steps; k++) {
        double t = t0 + (t1 - t0) * k / steps;
        int i = (int)floor(sa.u + du * t), j = (int)floor(sa.v + dv * t);
        if (i < 0 || j < 0 || i >= r->cam.width || j >= r->cam.height)
            continue;
        double w = 1.0 / (sa.iw + (sb.iw - sa.iw) * t);
        int idx = j * r->cam.width + i;
        /* A little in front of the surface the edge lies on. */
        if (w > r->zbuf[idx] + 0.3 + 1e-4 * w)
            continue;
        memcpy(r->color + 3 * (size_t)idx, rgb, 3 * sizeof(float));
    }
}

static void draw_edges(raster *r, const sp_mesh *m)
{
    for (int p = 0; p < m->npolys; p++) {
        const int *ix = m->index + m->poly_start[p];
        int n = m->poly_count[p];
        for (int i = 0; i < n; i++)
            draw_line(r, m->vert[ix[i]], m->vert[ix[(i + 1) % n]], EDGE_COLOR);
    }
}

static void draw_volume(raster *r, const sp_display *d, double depth)
{
    double xl, xh, yh = r->slab_half;
    sp_display_extent(d, &xl, &xh);
    sp_vec3 c[8];
    for (int k = 0; k < 8; k++)
        c[k] = v3(k & 1 ? xh : xl, k & 2 ? yh : -yh, k & 4 ? -depth : 0.0);
    static const int e[12][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}, {4, 5}, {5, 7},
                                 {7, 6}, {6, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (int k = 0; k < 12; k++)
        draw_line(r, c[e[k][0]], c[e[k][1]], VOLUME_COLOR);
}

/* ---------------------------------------------------------------- */
/* Point sources (representation: points)                            */
/* ---------------------------------------------------------------- */

/* Each vertex a depth-tested dot of 3 x 3 pixels (1 pixel below a
 * 400-pixel-wide image), in the material colour times its intensity (the
 * amplitude factor squared: a point has no surface to light), dimmed and
 * reddened outside the scanplane slab as surfaces are. */
static void draw_points(raster *r, const sp_mesh *m, const double *amp)
{
    int half = r->cam.width >= 400 ? 1 : 0;
    for (int v = 0; v < m->nverts; v++) {
        double u, w, pu, pv;
        sp_vec3 p = m->vert[v];
        if (!sp_preview_project(&r->cam, p, &pu, &pv))
            continue;
        w = r->cam.eye_z - p.z;
        double a = amp ? amp[v] : 1.0;
        int outside = fabs(p.y) > r->slab_half;
        int cu = (int)floor(pu), cv = (int)floor(pv);
        for (int dv = -half; dv <= half; dv++)
            for (int du = -half; du <= half; du++) {
                int x = cu + du, y = cv + dv;
                if (x < 0 || y < 0 || x >= r->cam.width || y >= r->cam.height)
                    continue;
                size_t idx = (size_t)y * (size_t)r->cam.width + (size_t)x;
                if (!(w < r->zbuf[idx]))
                    continue;
                r->zbuf[idx] = (float)w;
                if (r->object)
                    r->object[idx] = r->obj;
                for (int k = 0; k < 3; k++) {
                    u = (0.15 + 0.85 * a * a) * r->mat->color[k];
                    if (outside)
                        u = 0.35 * u + (k == 0 ? 0.2 : 0.0);
                    r->color[3 * idx + (size_t)k] = (float)(u < 0 ? 0 : u > 1 ? 1 : u);
                }
            }
    }
}

/* ---------------------------------------------------------------- */
/* The frame                                                         */
/* ---------------------------------------------------------------- */

static sp_status check_view(sp_context *ctx, const sp_scene_view *v)
{
    if (v->width < 1 || v->height < 1 || v->width > 16384 || v->height > 16384)
        return sp_fail(ctx, SP_ERR_INVALID, "preview: image size %d x %d outside 1..16384",
                       v->width, v->height);
    if (!(v->zoom > 0) || !(v->volume_depth_mm > 0))
        return sp_fail(ctx, SP_ERR_INVALID, "preview: zoom and volume depth must be positive");
    return SP_OK;
}

/* Parts at z >= 0 are in front of the hologram: no stage images them. */
static void warn_in_front(const sp_context *ctx, const sp_object *o, const sp_mesh *m, int frame)
{
    for (int v = 0; v < m->nverts; v++)
        if (m->vert[v].z >= 0) {
            sp_warn(ctx, "object '%s' reaches z >= 0 (in front of the hologram) in frame %d: "
                         "that part will not be imaged", o->name, frame);
            return;
        }
}

static void to_bytes(const float *color, size_t npix, unsigned char *rgb)
{
    for (size_t i = 0; i < 3 * npix; i++)
        rgb[i] = (unsigned char)lrintf(255.0f * color[i]);
}

sp_status sp_preview_render(sp_context *ctx, const sp_scene *sc,
                            const sp_scene_view *v, int frame,
                            unsigned char *rgb, int *object, float *depth)
{
    if (!v)
        v = &sc->view;
    sp_status s = check_view(ctx, v);
    if (s)
        return s;
    if (frame < 0 || frame >= sc->frames)
        return sp_fail(ctx, SP_ERR_RANGE, "preview: frame %d is outside [0, %d)", frame,
                       sc->frames);
    raster r;
    memset(&r, 0, sizeof r);
    sp_preview_camera_make(&sc->display, v, &r.cam);
    r.sc = sc;
    r.slab_half = 0.5 * sc->display.scanplanes * sc->display.scanplane_spacing_mm;
    r.smooth = v->smooth;
    r.object = object;
    size_t npix = (size_t)v->width * (size_t)v->height;
    r.color = malloc(3 * npix * sizeof(float));
    r.zbuf = depth ? depth : malloc(npix * sizeof(float));
    sp_mesh *meshes = calloc((size_t)(sc->nobjects ? sc->nobjects : 1), sizeof *meshes);
    if (!r.color || !r.zbuf || !meshes) {
        s = sp_fail(ctx, SP_ERR_NOMEM, "preview: out of memory for %d x %d", v->width,
                    v->height);
        goto done;
    }
    for (size_t i = 0; i < npix; i++) {
        memcpy(r.color + 3 * i, BACKGROUND, sizeof BACKGROUND);
        r.zbuf[i] = INFINITY;
        if (object)
            object[i] = -1;
    }
    for (int o = 0; o < sc->nobjects && !s; o++) {
        s = sp_scene_object_mesh(ctx, sc, o, frame, &meshes[o]);
        warn_in_front(ctx, &sc->objects[o], &meshes[o], frame);
        r.mat = &sc->objects[o].material;
        if (!s)
            s = sp_shade_model_for(ctx, &sc->objects[o].shading, &r.model);
        r.obj = o;
        for (int p = 0; !s && p < meshes[o].npolys; p++)
            draw_polygon(&r, &meshes[o], p);
        if (!s && sc->objects[o].representation == SP_REPR_POINTS)
            draw_points(&r, &meshes[o], sc->objects[o].point_amp);
        sp_progress(ctx, "preview", (o + 1.0) / (sc->nobjects + 1.0));
    }
    for (int o = 0; o < sc->nobjects && !s && v->wireframe; o++)
        draw_edges(&r, &meshes[o]);
    if (!s && v->volume)
        draw_volume(&r, &sc->display, v->volume_depth_mm);
    if (!s) {
        to_bytes(r.color, npix, rgb);
        sp_progress(ctx, "preview", 1.0);
    }
done:
    for (int o = 0; meshes && o < sc->nobjects; o++)
        sp_mesh_free(&meshes[o]);
    free(meshes);
    free(r.color);
    if (r.zbuf != depth)
        free(r.zbuf);
    return s;
}
