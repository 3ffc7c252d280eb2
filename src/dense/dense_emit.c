/*
 * dense_emit.c -- contours -> shaded dense point sources (seed sections
 * 5.2.1-5.2.3 and 5.3.3).
 *
 * Population.  A contour of length L gets N = max(1, round(L density))
 * points at arc lengths s_k = (k + 1/2) L / N from its canonical start
 * (dense_contour.c), k = 0..N-1: an even spacing L/N measured along the
 * whole cross-section, across polygon boundaries, so a face boundary is
 * never populated twice (the seed's doubled points, section 5.2.6).  A
 * point within DN_SNAP_MM of a node lies on the edge two faces share: it
 * is emitted once, with both polygon ids.  With jitter_mm > 0 each point
 * moves along the contour by (u - 1/2) jitter_mm, u uniform in [0, 1).
 *
 * Normals.  Flat: the polygon's unit normal (the average of the two at a
 * shared edge).  Smooth (Phong, seed section 5.3.3): the unit vertex
 * normals are interpolated along each cut edge to the mask's ends (at the
 * edge parameters the masks carry), then linearly along the mask by the
 * point's fraction of its length, and the result renormalised.
 *
 * Phase.  Not the point's index in its line, which changes whenever the
 * point count does, but a hash of what the point is: (scene seed, object
 * index, model polygon, the point's model-space position quantised to
 * 2^-24 model units), finalised by splitmix64 (Steele, Lea & Flood, "Fast
 * splittable pseudorandom number generators", OOPSLA 2014).  A static
 * object gives the same points with the same phases in every frame and for
 * every thread count.  Random phase is the default because points in phase
 * at high density form a coherent array whose lobe pattern wipes across
 * the view (section 5.1.1; docs/dense.md).
 *
 * Shading and amplitude: shade.h, from the view-zone centre
 * (0, 0, viewer_distance_mm); for anisotropic objects per hologram
 * position instead (sp_aniso_emit, src/aniso/).  Culling and the plane
 * limit: dense_cull.c.
 */
#include "dense/dense_plan.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- */
/* The phase hash                                                    */
/* ---------------------------------------------------------------- */

static uint64_t mix64(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static uint64_t quantise(double v)
{
    double q = v * 16777216.0; /* 2^24 per model unit */
    q = q > 9e15 ? 9e15 : q < -9e15 ? -9e15 : q;
    return (uint64_t)(int64_t)llround(q);
}

static uint64_t point_key(unsigned long long seed, int object, int polygon, sp_vec3 m)
{
    uint64_t h = mix64(seed);
    h = mix64(h ^ (uint64_t)(uint32_t)object);
    h = mix64(h ^ (uint64_t)(uint32_t)polygon);
    h = mix64(h ^ quantise(m.x));
    h = mix64(h ^ quantise(m.y));
    return mix64(h ^ quantise(m.z));
}

/* Uniform in [0, 1) from the key, one stream per salt. */
static double key_uniform(uint64_t key, uint64_t salt)
{
    return (double)(mix64(key ^ salt) >> 11) * (1.0 / 9007199254740992.0);
}

enum { SALT_PHASE = 0x70686173ULL, SALT_JITTER = 0x6a697474ULL };

/* ---------------------------------------------------------------- */
/* Samples along a contour                                           */
/* ---------------------------------------------------------------- */

typedef struct emit_env {
    const sp_display *d;
    const sp_dense_object *ob;
    const sp_dense_env *env;
    const sp_mask *v;              /* the scanplane's masks             */
    const sp_mask_edge *ve;        /* and their edges                   */
    const unsigned char *culled;   /* local polygon flags, or NULL      */
    const sp_shade_model *model;   /* bound to the object's shading keys */
    double y, h0, h1;
    sp_vec3 eye;
    sp_aniso_stats *aniso;         /* anisotropic objects: this line's     */
} emit_env;

/* A point on a contour: on one mask, or on the node between two. */
typedef struct sample {
    double x, z;
    int nmask;          /* 1, or 2 at a node                             */
    int mask[2];        /* [0] before the node (or the only one), [1] after */
    double tax, taz;    /* at a node: unit direction back along mask[0]  */
    double tbx, tbz;    /*            unit direction on along mask[1]    */
    sp_vec3 normal;     /* unit, outward                                  */
    sp_vec3 model;      /* model-space position                           */
} sample;

static sp_vec3 lerp3(sp_vec3 a, sp_vec3 b, double t)
{
    return (sp_vec3){a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

static sp_vec3 unit3(sp_vec3 a)
{
    double len = sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    return len > 0 ? (sp_vec3){a.x / len, a.y / len, a.z / len} : a;
}

static int local_poly(const emit_env *ee, const sp_mask *m)
{
    return m->polygon - ee->ob->poly_base;
}

/* The (unnormalised) Phong normal of mask mi at fraction w from end 0. */
static sp_vec3 phong(const emit_env *ee, int mi, double w)
{
    const sp_vec3 *vn = ee->ob->world->vnormal;
    const sp_mask_edge *me = &ee->ve[mi];
    sp_vec3 n0 = lerp3(vn[me->v[0][0]], vn[me->v[0][1]], me->t[0]);
    sp_vec3 n1 = lerp3(vn[me->v[1][0]], vn[me->v[1][1]], me->t[1]);
    return lerp3(n0, n1, w);
}

static sp_vec3 mask_normal(const emit_env *ee, int mi, double w)
{
    if (ee->ob->surface->smooth_normals)
        return phong(ee, mi, w);
    return ee->ob->world->pnormal[local_poly(ee, &ee->v[mi])];
}

/* Sample on mask m at fraction w from its end 0. */
static void on_mask(const emit_env *ee, int mi, double w, sample *s)
{
    const sp_mask *m = &ee->v[mi];
    s->x = m->x0 + w * (m->x1 - m->x0);
    s->z = m->z0 + w * (m->z1 - m->z0);
    s->nmask = 1;
    s->mask[0] = s->mask[1] = mi;
    s->normal = unit3(mask_normal(ee, mi, w));
    s->model = lerp3(dn_model_end(&ee->ve[mi], 0, ee->ob->model),
                     dn_model_end(&ee->ve[mi], 1, ee->ob->model), w);
}

/* Sample on the node where step a ends and step b begins. */
static void on_node(const emit_env *ee, dn_step a, dn_step b, sample *s)
{
    int ea = 1 - dn_start_end(a), eb = dn_start_end(b);
    dn_step_end(ee->v, a, &s->x, &s->z);
    s->nmask = 2;
    s->mask[0] = a.mask;
    s->mask[1] = b.mask;
    double ax, az, bx, bz;
    dn_step_start(ee->v, a, &ax, &az);
    dn_step_end(ee->v, b, &bx, &bz);
    double la = hypot(ax - s->x, az - s->z), lb = hypot(bx - s->x, bz - s->z);
    s->tax = la > 0 ? (ax - s->x) / la : 0, s->taz = la > 0 ? (az - s->z) / la : 0;
    s->tbx = lb > 0 ? (bx - s->x) / lb : 0, s->tbz = lb > 0 ? (bz - s->z) / lb : 0;
    sp_vec3 na = unit3(mask_normal(ee, a.mask, ea)), nb = unit3(mask_normal(ee, b.mask, eb));
    s->normal = unit3((sp_vec3){na.x + nb.x, na.y + nb.y, na.z + nb.z});
    s->model = dn_model_end(&ee->ve[a.mask], ea, ee->ob->model);
}

/* The sample at arc length t along the contour (cum: start of each step,
 * cum[count] = length). */
static void locate(const emit_env *ee, const dn_step *st, const dn_contour *ct,
                   const double *cum, double t, sample *s)
{
    int lo = 0, hi = ct->count - 1;
    while (lo < hi) { /* last step starting at or before t */
        int mid = (lo + hi + 1) / 2;
        if (cum[mid] <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    int i = lo, n = ct->count;
    double len = cum[i + 1] - cum[i], d = t - cum[i];
    if (d <= DN_SNAP_MM && (i > 0 || ct->closed)) {
        on_node(ee, st[(i + n - 1) % n], st[i], s);
        return;
    }
    if (len - d <= DN_SNAP_MM && (i < n - 1 || ct->closed)) {
        on_node(ee, st[i], st[(i + 1) % n], s);
        return;
    }
    double u = len > 0 ? d / len : 0;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    on_mask(ee, st[i].mask, st[i].rev ? 1 - u : u, s);
}

/* ---------------------------------------------------------------- */
/* From a sample to an emitter                                       */
/* ---------------------------------------------------------------- */

/* The plane limit of a sample: 0, 1 or 2 intervals in r. */
static int sample_regions(const emit_env *ee, const sample *s, sp_extent r[2])
{
    const sp_mask *a = &ee->v[s->mask[0]], *b = &ee->v[s->mask[1]];
    sp_extent ra, rb;
    int ha = sp_dense_plane_limit(s->x, s->z, a->nx, a->nz, ee->h0, ee->h1, &ra);
    if (s->nmask == 1) {
        r[0] = ra;
        return ha;
    }
    int hb = sp_dense_plane_limit(s->x, s->z, b->nx, b->nz, ee->h0, ee->h1, &rb);
    double bend = a->nx * s->tbx + a->nz * s->tbz; /* < 0: b turns behind a: convex */
    if (fabs(bend) <= 1e-12) { /* the two faces' planes agree here */
        r[0] = ra;
        return ha;
    }
    if (bend > 0) { /* a concave (reflex) corner: seen where both faces are */
        if (!ha || !hb)
            return 0;
        r[0] = (sp_extent){fmax(ra.start, rb.start), fmin(ra.end, rb.end)};
        return r[0].end > r[0].start;
    }
    if (!ha || !hb) { /* a convex corner: seen where either face is */
        r[0] = ha ? ra : rb;
        return ha || hb;
    }
    if (rb.start < ra.start) {
        sp_extent t = ra;
        ra = rb;
        rb = t;
    }
    if (rb.start <= ra.end) {
        r[0] = (sp_extent){ra.start, fmax(ra.end, rb.end)};
        return 1;
    }
    r[0] = ra;
    r[1] = rb;
    return 2;
}

static int sample_culled(const emit_env *ee, const sample *s)
{
    if (!ee->culled)
        return 0;
    return ee->culled[local_poly(ee, &ee->v[s->mask[0]])] &&
           ee->culled[local_poly(ee, &ee->v[s->mask[1]])];
}

static double sample_amplitude(const emit_env *ee, const sample *s, double spacing)
{
    const sp_surface *sf = ee->ob->surface;
    sp_vec3 p = {s->x, ee->y, s->z};
    sp_vec3 v = sp_shade_view_dir(p, ee->eye);
    sp_vec3 n = sp_shade_facing(s->normal, v, !sf->backface_cull);
    double I = sp_shade_intensity(ee->model, ee->ob->material, &ee->env->lights, p, n, v);
    return sp_shade_amplitude(I, sf->gamma, spacing);
}

/* The emitters of an anisotropic object's point (docs/anisotropic.md). */
static sp_status aniso_sample(const emit_env *ee, const sample *s, const sp_emitter *e,
                              double spacing, sp_pointset *out, int j, int *added)
{
    const sp_surface *sf = ee->ob->surface;
    sp_aniso_point a = {{s->x, ee->y, s->z}, s->normal,        ee->model, ee->ob->material,
                        &ee->env->lights,    sf->gamma,        spacing};
    return sp_aniso_emit(ee->d, &a, !sf->backface_cull, e, out, j, added, ee->aniso);
}

/* One emitter from sample s (two for an open anisotropic surface seen from
 * both sides); *added = how many were emitted. */
static sp_status emit_sample(const emit_env *ee, const sample *s, double phase, double spacing,
                             sp_pointset *out, int j, int *added)
{
    *added = 0;
    if (sample_culled(ee, s))
        return SP_OK;
    sp_extent r[2];
    int nr = -1;
    if (ee->ob->surface->backface_cull && (nr = sample_regions(ee, s, r)) == 0)
        return SP_OK; /* its faces are front-facing from no hologram position */
    const sp_mask *a = &ee->v[s->mask[0]], *b = &ee->v[s->mask[1]];
    sp_emitter e = sp_emitter_make(s->x, s->z, sample_amplitude(ee, s, spacing), phase);
    e.y = ee->y;
    e.object = ee->ob->object;
    e.polygon[0] = a->polygon;
    e.polygon[1] = s->nmask == 2 && b->polygon != a->polygon ? b->polygon : -1;
    e.nx = s->normal.x, e.ny = s->normal.y, e.nz = s->normal.z;
    e.nregions = nr;
    e.regions = nr > 0 ? r : NULL;
    if (ee->ob->anisotropic)
        return aniso_sample(ee, s, &e, spacing, out, j, added);
    *added = 1;
    return sp_pointset_add(out, j, &e);
}

static uint64_t sample_key(const emit_env *ee, const sample *s)
{
    int pa = local_poly(ee, &ee->v[s->mask[0]]), pb = local_poly(ee, &ee->v[s->mask[1]]);
    return point_key(ee->env->seed, ee->ob->object, pa < pb ? pa : pb, s->model);
}

/* The points of one contour. */
static sp_status emit_contour(const emit_env *ee, const dn_step *st, const dn_contour *ct,
                              double *cum, sp_pointset *out, int j, size_t *emitted)
{
    cum[0] = 0;
    for (int i = 0; i < ct->count; i++) {
        const sp_mask *m = &ee->v[st[i].mask];
        cum[i + 1] = cum[i] + hypot(m->x1 - m->x0, m->z1 - m->z0);
    }
    double L = cum[ct->count], spacing = L / ct->npoints;
    const sp_surface *sf = ee->ob->surface;
    for (int k = 0; k < ct->npoints; k++) {
        sample s;
        double t = (k + 0.5) * spacing;
        locate(ee, st, ct, cum, t, &s);
        uint64_t key = sample_key(ee, &s);
        if (sf->jitter_mm > 0) { /* moved along the contour; keeps its key */
            t += (key_uniform(key, SALT_JITTER) - 0.5) * sf->jitter_mm;
            if (ct->closed)
                t = t < 0 ? t + L : t >= L ? t - L : t;
            else
                t = t < 0 ? 0 : t > L ? L : t;
            locate(ee, st, ct, cum, t, &s);
        }
        double phase = sf->random_phase ? 2 * M_PI * key_uniform(key, SALT_PHASE) : 0.0;
        int added = 0;
        sp_status e = emit_sample(ee, &s, phase, spacing, out, j, &added);
        if (e)
            return e;
        *emitted += (size_t)added;
    }
    return SP_OK;
}

static sp_status emit_line(const emit_env *base, const dn_line *l, int j, sp_pointset *out,
                           size_t *emitted)
{
    emit_env ee = *base;
    ee.y = sp_display_scanplane_y(base->d, j);
    int longest = 0;
    for (int c = 0; c < l->ncontours; c++)
        longest = l->contours[c].count > longest ? l->contours[c].count : longest;
    double *cum = malloc((size_t)(longest + 1) * sizeof *cum);
    if (!cum)
        return SP_ERR_NOMEM;
    sp_status st = SP_OK;
    for (int c = 0; c < l->ncontours && !st; c++)
        st = emit_contour(&ee, l->steps + l->contours[c].first, &l->contours[c], cum, out, j,
                          emitted);
    free(cum);
    return st;
}

/* Add one line's anisotropic statistics to the object's; 1 when its knots
 * now exceed their budget. */
static int aniso_merge(sp_aniso_stats *all, const sp_aniso_stats *st)
{
    int over;
#pragma omp critical
    {
        all->points += st->points;
        all->constant += st->constant;
        all->knots += st->knots;
        all->capped += st->capped;
        all->worst = fmax(all->worst, st->worst);
        over = (double)all->knots > SP_ANISO_MAX_OBJECT_KNOTS;
    }
    return over;
}

sp_status sp_dense_emit(sp_context *ctx, const sp_display *d, const sp_dense_plan *plan, int k,
                        const sp_dense_env *env, sp_pointset *exact, sp_pointset *plane,
                        size_t *emitted)
{
    if (k < 0 || k >= plan->nobj)
        return sp_fail(ctx, SP_ERR_INVALID, "dense surfaces: object %d is not in the plan", k);
    const sp_dense_object *ob = &plan->objs[k];
    sp_pointset *out = ob->surface->occlusion_plane ? plane : exact;
    if (out->nlines < plan->nlines)
        return sp_fail(ctx, SP_ERR_INVALID, "dense surfaces: the point set has too few lines");
    unsigned char *culled = NULL;
    if (ob->surface->backface_cull && sp_dense_backfaces(d, ob->world, &culled))
        return sp_fail(ctx, SP_ERR_NOMEM, "dense surfaces: out of memory");
    emit_env ee;
    memset(&ee, 0, sizeof ee);
    ee.d = d, ee.ob = ob, ee.env = env, ee.culled = culled;
    sp_shade_model model; /* checked by sp_dense_plan_make */
    if (sp_shade_model_for(ctx, ob->shading, &model)) {
        free(culled);
        return SP_ERR_INVALID;
    }
    ee.model = &model;
    ee.eye = (sp_vec3){0, 0, d->viewer_distance_mm};
    sp_display_extent(d, &ee.h0, &ee.h1);
    int nl = plan->nlines;
    sp_status failed = SP_OK;
    size_t total = 0;
    sp_aniso_stats all;
    memset(&all, 0, sizeof all);
#pragma omp parallel for schedule(dynamic, 2) num_threads(sp_context_threads(ctx)) reduction(+ : total) if (plan->count[k] > 2000 || (ob->anisotropic && plan->count[k] > 500))
    for (int j = 0; j < nl; j++) {
        emit_env line = ee;
        sp_aniso_stats st;
        memset(&st, 0, sizeof st);
        line.v = plan->masks->lines[j].v;
        line.ve = plan->masks->lines[j].edge;
        line.aniso = &st;
        size_t n = 0;
        sp_status s = emit_line(&line, &plan->lines[(size_t)k * nl + j], j, out, &n);
        total += n;
        if (ob->anisotropic && aniso_merge(&all, &st) && !s)
            s = SP_ERR_RANGE; /* the object's knots passed their budget */
        if (s) {
#pragma omp atomic write
            failed = s;
        }
    }
    free(culled);
    plan->aniso[k] = all;
    if (failed == SP_ERR_RANGE)
        return sp_fail(ctx, SP_ERR_RANGE,
                       "object '%s': its anisotropic points need more than %.0f amplitude knots "
                       "in this frame (%.0f MiB; docs/anisotropic.md): lower density_per_mm or "
                       "shininess",
                       ob->name ? ob->name : "?", SP_ANISO_MAX_OBJECT_KNOTS,
                       SP_ANISO_MAX_OBJECT_KNOTS * 8 / 1048576.0);
    if (failed)
        return sp_fail(ctx, SP_ERR_NOMEM, "dense surfaces: out of memory");
    if (all.capped > 0)
        sp_warn(ctx, "object '%s': %zu anisotropic points needed more than %d amplitude knots; "
                     "their amplitude may differ from the shading by more than %g",
                ob->name ? ob->name : "?", all.capped, SP_ANISO_MAX_KNOTS, SP_ANISO_TOLERANCE);
    if (emitted)
        *emitted += total;
    return SP_OK;
}
