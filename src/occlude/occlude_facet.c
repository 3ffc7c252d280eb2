/*
 * occlude_facet.c -- microfacet objects (representation: microfacet) in
 * the occlusion stage: every face ∩ scanplane segment (an obstructor mask
 * of the object) is tiled with random facets (sp_facet_tile_segment), each
 * facet is lit by the scene's lights, and the facets are occluded like
 * points, from their centres, by every mask (docs/facet.md, "Microfacet
 * surfaces in scenes").
 *
 * Geometry, in the scanplane (x-z plane at y = y_j): the mask runs from A
 * to B, tangent t^ = (B - A) / |B - A|; its outward normal n^ is the
 * perpendicular of t^ on the side of the polygon normal's x-z part (masks
 * of faces lying in the scanplane, whose normal has no x-z part, are not
 * tiled).  A tile (w0, h0) -> (w1, h1) of the segment's local frame is the
 * facet P = A + w t^ + h n^; its angle theta = atan2(dh, dw) turns its 2-D
 * normal to n_f = -sin(theta) t^ + cos(theta) n^, and its 3-D normal keeps
 * the polygon normal's y part: N_f = (q n_f.x, N.y, q n_f.z), q = |N_xz|.
 *
 * Light (each light a separate, coherent wave; ambient light has neither
 * direction nor phase and is not used): the incident phase at a point P of
 * the scanplane, P3 = (P.x, y_j, P.z), is
 *     directional (l^ toward the light):  phi(P) = -k l^.P3   (a plane
 *                                          wave travelling along -l^),
 *     point light at S:                    phi(P) = k |P3 - S|;
 * the facet gets phase phi(P1) (reduced mod 2 pi) at end 1, tilt
 * phi(P2) - phi(P1), and total amplitude
 *     E0 = k_spec I max(0, N_f . l^) l_um,
 * the material's specular coefficient times the light's intensity times the
 * facet's projected length in micrometres (the share of the beam it
 * intercepts); l^ for a point light is the direction from the facet's
 * centre.  A facet the light does not reach from its front gives nothing.
 * With these phases the stationary direction of every facet's radiation is
 * the mirror reflection of the incident wave about the facet (its alpha
 * vanishes there): a smooth surface reflects like a mirror, roughness
 * spreads the reflection.
 *
 * Occlusion: the facets join the other objects' points in sp_occlude_lines
 * (own polygon skipped, every mask shadowing), then each facet's visible
 * regions are cut to its front half-line {x : n_f . ((x, 0) - c) > 0}: a
 * facet reflects only to its front.  A facet left without a region is
 * dropped.  Random streams are keyed on (object, polygon, scanplane), so
 * the surface does not change with the thread count or with other objects.
 */
#include "scanplane.h"
#include "occlude/occlude_facet.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* At most this many facets in one frame (~150 bytes each). */
#define MAX_FACETS 10000000L

typedef struct mf_light {
    int point;      /* 1: point light at p; 0: directional toward dir */
    sp_vec3 p, dir; /* dir unit                                       */
    double intensity;
} mf_light;

typedef struct mf_env {
    const sp_display *d;
    const sp_scene *sc;
    const sp_mesh *meshes;
    int nmeshes;
    const int *base;        /* first global polygon id of each mesh      */
    mf_light *lights;
    int nlights;
    double k;
} mf_env;

static double wrap_phase(double p)
{
    double t = fmod(p, 2 * M_PI);
    return t < 0 ? t + 2 * M_PI : t;
}

static double incident_phase(const mf_env *env, const mf_light *l, double x, double y, double z)
{
    if (l->point)
        return env->k * sqrt((x - l->p.x) * (x - l->p.x) + (y - l->p.y) * (y - l->p.y) +
                             (z - l->p.z) * (z - l->p.z));
    return -env->k * (l->dir.x * x + l->dir.y * y + l->dir.z * z);
}

static unsigned long long stream_of(int object, int polygon, int j)
{
    return ((unsigned long long)(unsigned)object << 42) ^
           ((unsigned long long)(unsigned)polygon << 20) ^ (unsigned long long)(unsigned)j;
}

/* The facet emitters of one tile, one per light that reaches its front. */
static sp_status emit_tile(const mf_env *env, int j, const sp_mask *m, const sp_facet_tile *q,
                           double ax, double az, double tx, double tz, double nx, double nz,
                           sp_vec3 N, sp_pointset *out)
{
    double y = sp_display_scanplane_y(env->d, j);
    double x1 = ax + q->w0 * tx + q->h0 * nx, z1 = az + q->w0 * tz + q->h0 * nz;
    double x2 = ax + q->w1 * tx + q->h1 * nx, z2 = az + q->w1 * tz + q->h1 * nz;
    double len = hypot(x2 - x1, z2 - z1);
    if (!(len > 0) || !(z1 < 0) || !(z2 < 0))
        return SP_OK; /* a zero-length cut, or in front of the hologram */
    double th = atan2(q->h1 - q->h0, q->w1 - q->w0), s = sin(th), c = cos(th);
    double fx = -s * tx + c * nx, fz = -s * tz + c * nz; /* 2-D facet normal */
    double qn = hypot(N.x, N.z);
    sp_vec3 Nf = {qn * fx, N.y, qn * fz};
    double cx = 0.5 * (x1 + x2), cz = 0.5 * (z1 + z2);
    const sp_object *obj = &env->sc->objects[m->object];
    for (int li = 0; li < env->nlights; li++) {
        const mf_light *l = &env->lights[li];
        sp_vec3 dir = l->dir;
        if (l->point) {
            sp_vec3 v = {l->p.x - cx, l->p.y - y, l->p.z - cz};
            double r = sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
            if (!(r > 0))
                continue;
            dir = (sp_vec3){v.x / r, v.y / r, v.z / r};
        }
        double cosi = Nf.x * dir.x + Nf.y * dir.y + Nf.z * dir.z;
        double amp = obj->material.specular * l->intensity * cosi * len * 1e3;
        if (!(cosi > 0) || !(amp > 0))
            continue;
        double p1 = incident_phase(env, l, x1, y, z1), p2 = incident_phase(env, l, x2, y, z2);
        sp_emitter e = sp_emitter_make(x1, z1, amp, wrap_phase(p1));
        e.kind = SP_EMIT_FACET;
        e.x2 = x2;
        e.z2 = z2;
        e.tilt = p2 - p1;
        e.polygon[0] = m->polygon;
        e.object = m->object;
        e.y = y;
        e.nx = Nf.x;
        e.ny = Nf.y;
        e.nz = Nf.z;
        sp_status st = sp_pointset_add(out, j, &e);
        if (st)
            return st;
    }
    return SP_OK;
}

/* Tile one mask of a microfacet object and emit its facets. */
static sp_status tile_mask(const mf_env *env, sp_context *lctx, int j, const sp_mask *m,
                           sp_facet_tiling *t, sp_pointset *out)
{
    if (m->nx == 0 && m->nz == 0)
        return SP_OK; /* a face lying in the scanplane: seen edge-on */
    double dx = m->x1 - m->x0, dz = m->z1 - m->z0, w = hypot(dx, dz);
    if (!(w > 0))
        return SP_OK;
    double tx = dx / w, tz = dz / w, nx = -tz, nz = tx;
    if (nx * m->nx + nz * m->nz < 0) {
        nx = -nx;
        nz = -nz;
    }
    const sp_object *obj = &env->sc->objects[m->object];
    sp_facet_rng r;
    sp_facet_rng_seed(&r, obj->facets.seed, stream_of(m->object, m->polygon, j));
    sp_status st = sp_facet_tile_segment(lctx, &obj->facets, 1e-3, w, &r, MAX_FACETS, t);
    if (st) {
        char why[SP_ERROR_MAX];
        snprintf(why, sizeof why, "%s", lctx->error);
        return sp_fail(lctx, st,
                       "object '%s', polygon %d (a %g mm cross-section; facet lengths "
                       "are in um): %s",
                       obj->name, m->polygon - env->base[m->object], w, why);
    }
    const sp_mesh *mesh = &env->meshes[m->object];
    sp_vec3 N = mesh->pnormal[m->polygon - env->base[m->object]];
    for (int i = 0; i < t->count && !st; i++)
        st = emit_tile(env, j, m, &t->v[i], m->x0, m->z0, tx, tz, nx, nz, N, out);
    return st;
}

static int gather_lights(const sp_scene *sc, mf_light **out)
{
    *out = calloc((size_t)(sc->nlights > 0 ? sc->nlights : 1), sizeof **out);
    if (!*out)
        return -1;
    int n = 0;
    for (int i = 0; i < sc->nlights; i++) {
        const sp_light *l = &sc->lights[i];
        if (!(l->intensity > 0))
            continue;
        mf_light *m = &(*out)[n];
        m->point = l->kind == SP_LIGHT_POINT;
        m->p = l->v;
        m->intensity = l->intensity;
        double r = sqrt(l->v.x * l->v.x + l->v.y * l->v.y + l->v.z * l->v.z);
        if (!m->point) {
            if (!(r > 0))
                continue;
            m->dir = (sp_vec3){l->v.x / r, l->v.y / r, l->v.z / r};
        }
        n++;
    }
    return n;
}

/* Refuse, before tiling, a frame whose microfacet masks would need more
 * than MAX_FACETS facets: the expected count of a mask is its width over
 * the distribution's mean facet width eta_w (analytic).  Saves building
 * (and holding) millions of facets only to reject them. */
static sp_status check_facet_count(sp_context *ctx, const sp_scene *sc, int nmeshes,
                                   const sp_maskset *masks)
{
    double *expect = calloc((size_t)(nmeshes > 0 ? nmeshes : 1), sizeof *expect);
    double *eta = calloc((size_t)(nmeshes > 0 ? nmeshes : 1), sizeof *eta);
    sp_status st = SP_OK;
    if (!expect || !eta)
        st = sp_fail(ctx, SP_ERR_NOMEM, "microfacets: out of memory");
    for (int i = 0; i < nmeshes && !st; i++) {
        sp_facet_stats fs;
        if (sc->objects[i].representation != SP_REPR_MICROFACET)
            continue;
        if ((st = sp_facet_stats_analytic(ctx, &sc->objects[i].facets, &fs)))
            break;
        eta[i] = fs.mean_width.analytic * 1e-3; /* um -> mm */
    }
    for (int j = 0; j < masks->nlines && !st; j++)
        for (int k = 0; k < masks->lines[j].count; k++) {
            const sp_mask *m = &masks->lines[j].v[k];
            if (m->object >= 0 && m->object < nmeshes && eta[m->object] > 0 &&
                (m->nx != 0 || m->nz != 0)) /* as tile_mask: edge-on faces untiled */
                expect[m->object] += hypot(m->x1 - m->x0, m->z1 - m->z0) / eta[m->object];
        }
    double total = 0;
    for (int i = 0; i < nmeshes && !st; i++)
        total += expect[i];
    for (int i = 0; i < nmeshes && !st; i++)
        if (total > (double)MAX_FACETS && expect[i] > 0.5 * total)
            st = sp_fail(ctx, SP_ERR_RANGE,
                         "microfacets: object '%s' would need about %.3g facets in this frame "
                         "(mean facet width %.3g um; at most %ld facets a frame): use longer "
                         "facets (facets: length, in um) or a smaller object",
                         sc->objects[i].name, expect[i], eta[i] * 1e3, MAX_FACETS);
    if (!st && total > (double)MAX_FACETS)
        st = sp_fail(ctx, SP_ERR_RANGE,
                     "microfacets: the microfacet objects would need about %.3g facets in this "
                     "frame (at most %ld): use longer facets (facets: length, in um)",
                     total, MAX_FACETS);
    free(expect);
    free(eta);
    return st;
}

sp_status sp_microfacet_emit(sp_context *ctx, const sp_display *d, const sp_scene *sc,
                             const sp_mesh *meshes, int nmeshes, const sp_maskset *masks,
                             sp_pointset *out, size_t *count)
{
    mf_env env = {d, sc, meshes, nmeshes, NULL, NULL, 0, sp_display_k(d)};
    sp_status pre = check_facet_count(ctx, sc, nmeshes, masks);
    if (pre)
        return pre;
    int *base = calloc((size_t)(nmeshes > 0 ? nmeshes : 1), sizeof *base);
    if (!base)
        return sp_fail(ctx, SP_ERR_NOMEM, "microfacets: out of memory");
    for (int i = 1; i < nmeshes; i++)
        base[i] = base[i - 1] + meshes[i - 1].npolys;
    env.base = base;
    env.nlights = gather_lights(sc, &env.lights);
    if (env.nlights < 0) {
        free(base);
        return sp_fail(ctx, SP_ERR_NOMEM, "microfacets: out of memory");
    }
    if (sp_pointset_reserve_lines(out, masks->nlines)) {
        free(base);
        free(env.lights);
        return sp_fail(ctx, SP_ERR_NOMEM, "microfacets: out of memory");
    }
    sp_status first = SP_OK;
    char msg[SP_ERROR_MAX] = "";
    int first_line = masks->nlines, nlines = masks->nlines;
#pragma omp parallel num_threads(sp_context_threads(ctx))
    {
        sp_context lctx = *ctx; /* errors stay per thread, copied out after */
        sp_facet_tiling t = {0, 0, NULL};
#pragma omp for schedule(dynamic, 1)
        for (int j = 0; j < nlines; j++) {
            const sp_mask_line *ml = &masks->lines[j];
            sp_status st = SP_OK;
            for (int k = 0; k < ml->count && !st; k++)
                if (ml->v[k].object >= 0 && ml->v[k].object < nmeshes &&
                    sc->objects[ml->v[k].object].representation == SP_REPR_MICROFACET)
                    st = tile_mask(&env, &lctx, j, &ml->v[k], &t, out);
            if (st) {
#pragma omp critical
                if (j < first_line) {
                    first_line = j;
                    first = st;
                    snprintf(msg, sizeof msg, "%s", st == SP_ERR_NOMEM ? "out of memory"
                                                                       : lctx.error);
                }
            }
        }
        sp_facet_tiling_free(&t);
    }
    free(base);
    free(env.lights);
    size_t n = 0;
    for (int j = 0; j < out->nlines; j++)
        for (int i = 0; i < out->lines[j].count; i++)
            n += out->lines[j].pts[i].kind == SP_EMIT_FACET;
    if (count)
        *count = n;
    if (first)
        return sp_fail(ctx, first, "microfacets: scanplane %d: %s", first_line, msg);
    if (n > (size_t)MAX_FACETS)
        return sp_fail(ctx, SP_ERR_RANGE,
                       "microfacets: %zu facets in one frame (at most %ld): use longer facets "
                       "(facets: length) or a smaller object", n, MAX_FACETS);
    return SP_OK;
}

/* [lo, hi] of the hologram in front of facet e (n_f . ((x, 0) - c) > 0);
 * 0 when none. */
static int front_span(const sp_display *d, const sp_emitter *e, double *lo, double *hi)
{
    double h0, h1, cx = 0.5 * (e->x + e->x2), cz = 0.5 * (e->z + e->z2);
    double fx = e->nx, fz = e->nz; /* the x-z part of N_f is along n_f */
    sp_display_extent(d, &h0, &h1);
    *lo = h0;
    *hi = h1;
    /* fx (x - cx) - fz cz > 0 */
    if (fx > 0)
        *lo = fmax(h0, cx + fz * cz / fx);
    else if (fx < 0)
        *hi = fmin(h1, cx + fz * cz / fx);
    else if (!(-fz * cz > 0))
        return 0;
    return *hi > *lo;
}

sp_status sp_microfacet_front(sp_context *ctx, const sp_display *d, sp_pointset *ps)
{
    sp_extent *buf = NULL;
    int cap = 0;
    for (int j = 0; j < ps->nlines; j++) {
        sp_line *l = &ps->lines[j];
        int w = 0;
        for (int i = 0; i < l->count; i++) {
            sp_emitter *e = &l->pts[i];
            double lo, hi;
            if (e->kind != SP_EMIT_FACET) {
                l->pts[w++] = *e;
                continue;
            }
            if (!front_span(d, e, &lo, &hi))
                continue;
            int nr = e->nregions < 0 ? 1 : e->nregions, n = 0;
            if (nr > cap) {
                sp_extent *g = realloc(buf, (size_t)nr * sizeof *g);
                if (!g) {
                    free(buf);
                    return sp_fail(ctx, SP_ERR_NOMEM, "microfacets: out of memory");
                }
                buf = g;
                cap = nr;
            }
            for (int r = 0; r < nr; r++) {
                double a = e->nregions < 0 ? lo : fmax(lo, e->regions[r].start);
                double b = e->nregions < 0 ? hi : fmin(hi, e->regions[r].end);
                if (a <= b)
                    buf[n++] = (sp_extent){a, b};
            }
            if (n == 0)
                continue;
            /* the cut regions are a prefix-free subset of the old ones: the
             * arena copy is reused in place when they fit */
            if (e->nregions >= n) {
                memcpy(e->regions, buf, (size_t)n * sizeof *buf);
            } else {
                e->regions = sp_pointset_store(ps, j, buf, (size_t)n * sizeof *buf);
                if (!e->regions) {
                    free(buf);
                    return sp_fail(ctx, SP_ERR_NOMEM, "microfacets: out of memory");
                }
            }
            e->nregions = n;
            l->pts[w++] = *e;
        }
        l->count = w;
    }
    free(buf);
    return SP_OK;
}
