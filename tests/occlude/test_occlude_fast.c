/*
 * test_occlude_fast.c -- the exact fast occlusion path (occlude_fast.c)
 * against the all-pairs loop and against the brute-force oracle of
 * occ_scenes.h, on dense surfaces:
 *   - dense-like points: every obstructor mask sampled at an even density,
 *     each point carrying its mask's polygon (what dense surfaces feed the
 *     occlusion), plus the wireframe edge points and free points;
 *   - two interlocking tori and a sphere in front of a plate vs brute force;
 *   - random scenes: fast == all-pairs bit for bit, both visibility rules,
 *     1 and 2 threads, and a two-scanplane display (parallel within a line);
 *   - the "occlusion input regions" contract (nregions >= 0: visibility
 *     before occlusion), unsorted and empty inputs included;
 *   - facets are projected from their centre;
 *   - points that are never grouped (a huge depth) among grouped ones.
 * CMake also builds these tests against occlude_fast.c with a grid of 16
 * cells and 3 event bits per word (occlude/test_occlude_fast_turns), so
 * that points are taken in turns and slow pieces span several words.
 */
#include "harness.h"
#include "occ_scenes.h"
#include "scanplane.h"

#define CMP_TOL 1e-5 /* mm: samples this close to a region end are not judged */
#define MAXSEG 16384

static void xform(sp_mesh *m, double ax, double ay, sp_vec3 t)
{
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 p = occ_rot(m->vert[v], ax, ay, 0);
        m->vert[v] = (sp_vec3){p.x + t.x, p.y + t.y, p.z + t.z};
    }
}

/* Points sampled along every mask at `dens` per mm (jittered, each with its
 * mask's polygon and object), then the wireframe edge points, then `nfree`
 * free points per line (no polygon). */
static void dense_points(sp_context *ctx, const sp_display *d, const sp_mesh *m, int n,
                         const sp_maskset *ms, double dens, int nfree,
                         unsigned long long *seed, sp_pointset *pts)
{
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    CHECK(sp_slice_points(ctx, d, m, n, &o, pts, NULL) == SP_OK);
    for (int j = 0; j < ms->nlines; j++) {
        for (int k = 0; k < ms->lines[j].count; k++) {
            const sp_mask *mk = &ms->lines[j].v[k];
            double len = hypot(mk->x1 - mk->x0, mk->z1 - mk->z0);
            int np = (int)ceil(len * dens);
            for (int i = 0; i < np; i++) {
                double t = (i + 0.25 + 0.5 * sp_test_rand(seed)) / np;
                sp_emitter e = sp_emitter_make(mk->x0 + t * (mk->x1 - mk->x0),
                                               mk->z0 + t * (mk->z1 - mk->z0), 1, 0);
                e.polygon[0] = mk->polygon;
                e.object = mk->object;
                CHECK(sp_pointset_add(pts, j, &e) == SP_OK);
            }
        }
        for (int k = 0; k < nfree; k++) {
            sp_emitter e = sp_emitter_make(-12 + 24 * sp_test_rand(seed),
                                           -75 + 55 * sp_test_rand(seed), 1, 0);
            CHECK(sp_pointset_add(pts, j, &e) == SP_OK);
        }
    }
    CHECK(sp_occlude_cull(ctx, d, &o, pts, NULL) == SP_OK);
}

/* Number of output points that differ (position, fields or regions, bit
 * for bit) between a and b. */
static long differ(const sp_pointset *a, const sp_pointset *b, const char *label)
{
    long bad = 0;
    CHECK(a->nlines == b->nlines);
    for (int j = 0; j < a->nlines && j < b->nlines; j++) {
        const sp_line *x = &a->lines[j], *y = &b->lines[j];
        if (x->count != y->count) {
            if (bad++ < 3)
                fprintf(stderr, "%s: line %d: %d vs %d points\n", label, j, x->count, y->count);
            continue;
        }
        for (int i = 0; i < x->count; i++) {
            const sp_emitter *e = &x->pts[i], *f = &y->pts[i];
            int same = e->x == f->x && e->z == f->z && e->nregions == f->nregions &&
                       e->polygon[0] == f->polygon[0] && e->phase == f->phase &&
                       e->kind == f->kind;
            for (int r = 0; same && r < e->nregions; r++)
                same = e->regions[r].start == f->regions[r].start &&
                       e->regions[r].end == f->regions[r].end;
            if (!same && bad++ < 3)
                fprintf(stderr, "%s: line %d point %d (%.9g, %.9g): %d vs %d regions\n", label,
                        j, i, e->x, e->z, e->nregions, f->nregions);
        }
    }
    return bad;
}

/* Fast (1 and 2 threads) and all-pairs on the same input, with the
 * tolerances of *tolerances (NULL: the defaults): identical. */
static void fast_equals_all_pairs_tol(const sp_display *d, const sp_pointset *pts,
                                      const sp_maskset *ms, int range_only,
                                      const sp_occlude_opts *tolerances, const char *label,
                                      sp_pointset *fast_out)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    if (tolerances) {
        o.merge_tol_mm = tolerances->merge_tol_mm;
        o.geom_eps_mm = tolerances->geom_eps_mm;
    }
    o.range_only = range_only;
    sp_pointset ref, two;
    sp_occlude_stats sf, sr;
    memset(&sf, 0, sizeof sf);
    memset(&sr, 0, sizeof sr);
    ctx.threads = 1;
    CHECK(sp_occlude_lines(&ctx, d, pts, ms, &o, fast_out, &sf) == SP_OK);
    ctx.threads = 2;
    CHECK(sp_occlude_lines(&ctx, d, pts, ms, &o, &two, NULL) == SP_OK);
    o.accelerate = 0;
    CHECK(sp_occlude_lines(&ctx, d, pts, ms, &o, &ref, &sr) == SP_OK);
    long bad = differ(fast_out, &ref, label), bad2 = differ(fast_out, &two, label);
    CHECK_MSG(bad == 0, "%s (range_only %d): %ld points differ from the all-pairs loop", label,
              range_only, bad);
    CHECK_MSG(bad2 == 0, "%s: %ld points differ between 1 and 2 threads", label, bad2);
    CHECK(sf.points_out == sr.points_out && sf.points_dropped == sr.points_dropped);
    CHECK(sf.tests < sr.tests); /* the fast path does examine fewer pairs */
    printf("  %-22s %s %6zu points: %6zu visible, %6zu hidden; pairs tested %.3g vs %.3g\n",
           label, range_only ? "range   " : "hologram", sp_pointset_count(pts), sf.points_out,
           sf.points_dropped, (double)sf.tests, (double)sr.tests);
    sp_pointset_free(&ref);
    sp_pointset_free(&two);
}

static void fast_equals_all_pairs(const sp_display *d, const sp_pointset *pts,
                                  const sp_maskset *ms, int range_only, const char *label,
                                  sp_pointset *fast_out)
{
    fast_equals_all_pairs_tol(d, pts, ms, range_only, NULL, label, fast_out);
}

/* Brute force: for each input point and samples x of its span, "x is in
 * an output region" == "x is in its input regions (if any) and the segment
 * to (x, 0) meets no other polygon's cross-section". */
static long brute_force(const sp_mesh *m, int n, const sp_display *d, const sp_pointset *pts,
                        const sp_pointset *out, int samples, unsigned long long *seed,
                        long *judged)
{
    static occ_seg seg[MAXSEG];
    long bad = 0;
    for (int j = 0; j < d->scanplanes; j++) {
        int ns = occ_sections(m, n, sp_display_scanplane_y(d, j), seg, MAXSEG);
        CHECK(ns < MAXSEG);
        const sp_line *in = &pts->lines[j], *ol = &out->lines[j];
        int oi = 0;
        for (int i = 0; i < in->count; i++) {
            const sp_emitter *e = &in->pts[i];
            const sp_emitter *v =
                oi < ol->count && occ_same_point(e, &ol->pts[oi]) ? &ol->pts[oi++] : NULL;
            double lo, hi;
            if (!sp_emitter_range(d, e, &lo, &hi))
                continue;
            sp_display_extent(d, &lo, &hi);
            for (int s = 0; s < samples; s++) {
                double x = lo + (hi - lo) * sp_test_rand(seed), dist = HUGE_VAL, din;
                int lib = v ? occ_in_regions(v, x, &dist) : 0;
                int allowed = e->nregions < 0 || occ_in_regions(e, x, &din);
                if (e->nregions > 0)
                    dist = fmin(dist, din);
                if (dist < CMP_TOL)
                    continue;
                int bf = allowed &&
                         !occ_blocked(seg, ns, e->x, e->z, x, e->polygon[0], e->polygon[1]);
                (*judged)++;
                if (lib != bf && bad++ < 3)
                    fprintf(stderr, "line %d point (%.9g, %.9g) poly %d x %.9g: lib %d brute %d\n",
                            j, e->x, e->z, e->polygon[0], x, lib, bf);
            }
        }
        CHECK(oi == ol->count);
    }
    return bad;
}

static void check_dense_scene(const sp_mesh *m, int n, double dens, const char *label,
                              unsigned long long seed)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_maskset ms;
    sp_pointset pts, out;
    CHECK(sp_slice_masks(&ctx, &d, m, n, &o, &ms) == SP_OK);
    dense_points(&ctx, &d, m, n, &ms, dens, 8, &seed, &pts);
    fast_equals_all_pairs(&d, &pts, &ms, 0, label, &out);
    long judged = 0, bad = brute_force(m, n, &d, &pts, &out, 24, &seed, &judged);
    CHECK_MSG(bad == 0, "%s: %ld of %ld samples disagree with brute force", label, bad, judged);
    CHECK(judged > 50000);
    sp_pointset_free(&out);
    fast_equals_all_pairs(&d, &pts, &ms, 1, label, &out);
    sp_pointset_free(&out);
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
}

TEST(interlocking_tori)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_mesh m[2];
    CHECK(sp_mesh_torus(&ctx, 5, 1.5, 48, 16, &m[0]) == SP_OK);
    CHECK(sp_mesh_torus(&ctx, 5, 1.5, 48, 16, &m[1]) == SP_OK);
    xform(&m[0], 0.3, 0.25, (sp_vec3){-2.5, 0.5, -40});
    xform(&m[1], M_PI / 2 + 0.3, 0.25, (sp_vec3){2.5, 0.5, -40}); /* through the first */
    check_dense_scene(m, 2, 6, "interlocking tori", 31);
    sp_mesh_free(&m[0]);
    sp_mesh_free(&m[1]);
}

TEST(sphere_before_plate)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_mesh m[2];
    CHECK(sp_mesh_sphere(&ctx, 4, 32, 16, &m[0]) == SP_OK);
    CHECK(sp_mesh_plate(&ctx, 26, 20, &m[1]) == SP_OK);
    xform(&m[0], 0.2, 0.4, (sp_vec3){-1.5, 1, -32});
    xform(&m[1], 0, 0.35, (sp_vec3){1, 0, -52});
    check_dense_scene(m, 2, 8, "sphere before plate", 32);
    sp_mesh_free(&m[0]);
    sp_mesh_free(&m[1]);
}

/* Points so far behind the hologram (z = -2e12 mm) that they are never
 * grouped: each is tested against every mask of its line, the chains of a
 * fine sphere as runs of more than 64 masks, with itself as the grid's only
 * column, next to the grouped dense points of the same lines. */
TEST(far_points_and_long_chains)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_mesh m[2];
    CHECK(sp_mesh_sphere(&ctx, 6, 160, 16, &m[0]) == SP_OK);
    CHECK(sp_mesh_plate(&ctx, 26, 20, &m[1]) == SP_OK);
    xform(&m[0], 0.1, 0.3, (sp_vec3){0.5, 0.5, -30});
    xform(&m[1], 0, 0.2, (sp_vec3){0, 0, -48});
    sp_display d;
    occ_display(&d, 8, 1.0);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_maskset ms;
    sp_pointset pts, out;
    unsigned long long seed = 77;
    CHECK(sp_slice_masks(&ctx, &d, m, 2, &o, &ms) == SP_OK);
    int longest = 0;
    for (int j = 0; j < ms.nlines; j++)
        longest = ms.lines[j].count > longest ? ms.lines[j].count : longest;
    CHECK(longest > 2 * 64); /* the sphere's cross-sections: chains of > 64 masks */
    dense_points(&ctx, &d, m, 2, &ms, 4, 4, &seed, &pts);
    for (int j = 0; j < d.scanplanes; j++)
        for (int k = 0; k < 3; k++) {
            sp_emitter e = sp_emitter_make(-1 + k, -2e12, 1, 0);
            CHECK(sp_pointset_add(&pts, j, &e) == SP_OK);
        }
    fast_equals_all_pairs(&d, &pts, &ms, 0, "far points", &out);
    sp_pointset_free(&out);
    fast_equals_all_pairs(&d, &pts, &ms, 1, "far points", &out);
    sp_pointset_free(&out);
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
    sp_mesh_free(&m[0]);
    sp_mesh_free(&m[1]);
}

/* A random scene: boxes, spheres, tori and plates at random places. */
static int random_scene(sp_context *ctx, unsigned long long *s, sp_mesh *m)
{
    int n = 3 + (int)(4 * sp_test_rand(s));
    for (int i = 0; i < n; i++) {
        double kind = sp_test_rand(s), a = 1 + 3 * sp_test_rand(s);
        sp_status st;
        if (kind < 0.3)
            st = sp_mesh_box(ctx, a, 1 + 3 * sp_test_rand(s), 1 + 3 * sp_test_rand(s), &m[i]);
        else if (kind < 0.55)
            st = sp_mesh_sphere(ctx, a, 12 + (int)(20 * sp_test_rand(s)), 8, &m[i]);
        else if (kind < 0.8)
            st = sp_mesh_torus(ctx, a + 1, 0.3 + 0.5 * sp_test_rand(s) * a, 24, 10, &m[i]);
        else
            st = sp_mesh_plate(ctx, 2 * a + 2, 2 * a, &m[i]);
        CHECK(st == SP_OK);
        xform(&m[i], 6 * sp_test_rand(s), 6 * sp_test_rand(s),
              (sp_vec3){-10 + 20 * sp_test_rand(s), -6 + 12 * sp_test_rand(s),
                        -25 - 40 * sp_test_rand(s)});
    }
    return n;
}

TEST(random_scenes_fast_equals_all_pairs)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 12, 1.0);
    unsigned long long s = 4242;
    for (int k = 0; k < 12; k++) {
        sp_mesh m[8];
        int n = random_scene(&ctx, &s, m);
        sp_occlude_opts o;
        sp_occlude_opts_default(&o);
        sp_maskset ms;
        sp_pointset pts, out;
        CHECK(sp_slice_masks(&ctx, &d, m, n, &o, &ms) == SP_OK);
        dense_points(&ctx, &d, m, n, &ms, 3 + 4 * sp_test_rand(&s), 6, &s, &pts);
        char label[64];
        snprintf(label, sizeof label, "random scene %d", k);
        fast_equals_all_pairs(&d, &pts, &ms, k & 1, label, &out);
        sp_pointset_free(&out);
        sp_pointset_free(&pts);
        sp_maskset_free(&ms);
        for (int i = 0; i < n; i++)
            sp_mesh_free(&m[i]);
    }
}

/* The tolerances are honoured exactly: a coarse geom_eps (many masks
 * "collinear" with a point and skipped, which breaks up the shadow of a
 * chain), a coarse merge tolerance, and none at all. */
TEST(unusual_tolerances)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 12, 1.0);
    unsigned long long s = 777;
    double eps[4] = {0.05, 1e-9, 0, 0.002}, tol[4] = {1e-6, 0.01, 0, 0};
    for (int k = 0; k < 8; k++) {
        sp_mesh m[8];
        int n = random_scene(&ctx, &s, m);
        sp_occlude_opts o;
        sp_occlude_opts_default(&o);
        o.geom_eps_mm = eps[k % 4];
        o.merge_tol_mm = tol[k % 4];
        sp_maskset ms;
        sp_pointset pts, out;
        CHECK(sp_slice_masks(&ctx, &d, m, n, &o, &ms) == SP_OK);
        dense_points(&ctx, &d, m, n, &ms, 4, 6, &s, &pts);
        char label[64];
        snprintf(label, sizeof label, "eps %g tol %g", o.geom_eps_mm, o.merge_tol_mm);
        fast_equals_all_pairs_tol(&d, &pts, &ms, k >= 4, &o, label, &out);
        sp_pointset_free(&out);
        sp_pointset_free(&pts);
        sp_maskset_free(&ms);
        for (int i = 0; i < n; i++)
            sp_mesh_free(&m[i]);
    }
}

/* Two scanplanes with many points: the groups of one line run in parallel. */
TEST(few_lines_parallel_within_line)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 2, 1.0);
    sp_mesh m[2];
    CHECK(sp_mesh_torus(&ctx, 6, 2, 96, 24, &m[0]) == SP_OK);
    CHECK(sp_mesh_sphere(&ctx, 3, 48, 24, &m[1]) == SP_OK);
    xform(&m[0], 0.4, 0.2, (sp_vec3){0, 0.2, -45});
    xform(&m[1], 0, 0, (sp_vec3){2, 0.3, -30});
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_maskset ms;
    sp_pointset pts, out;
    unsigned long long s = 7;
    CHECK(sp_slice_masks(&ctx, &d, m, 2, &o, &ms) == SP_OK);
    dense_points(&ctx, &d, m, 2, &ms, 40, 50, &s, &pts);
    CHECK(sp_pointset_count(&pts) > 4096); /* enough for the threaded path */
    fast_equals_all_pairs(&d, &pts, &ms, 0, "two scanplanes", &out);
    sp_pointset_free(&out);
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
    sp_mesh_free(&m[0]);
    sp_mesh_free(&m[1]);
}

/* Input regions (visibility before occlusion) are honoured by both paths:
 * random regions per point, unsorted ones, empty ones (nregions 0). */
TEST(input_regions)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    double h0, h1;
    sp_display_extent(&d, &h0, &h1);
    sp_mesh m[2];
    CHECK(sp_mesh_torus(&ctx, 5, 1.5, 48, 16, &m[0]) == SP_OK);
    CHECK(sp_mesh_box(&ctx, 6, 5, 3, &m[1]) == SP_OK);
    xform(&m[0], 0.5, 0.2, (sp_vec3){-2, 0.5, -36});
    xform(&m[1], 0.2, 0.7, (sp_vec3){3, -1, -48});
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_maskset ms;
    sp_pointset raw, pts, out;
    unsigned long long s = 99;
    CHECK(sp_slice_masks(&ctx, &d, m, 2, &o, &ms) == SP_OK);
    dense_points(&ctx, &d, m, 2, &ms, 5, 6, &s, &raw);
    CHECK(sp_pointset_init(&pts, raw.nlines) == SP_OK);
    long empty = 0;
    for (int j = 0; j < raw.nlines; j++)
        for (int i = 0; i < raw.lines[j].count; i++) {
            sp_emitter e = raw.lines[j].pts[i];
            sp_extent r[3];
            int kind = (int)(5 * sp_test_rand(&s));
            if (kind == 0) { /* the whole line, as before */
                e.nregions = -1;
            } else if (kind == 1) { /* visible nowhere */
                e.nregions = 0;
                empty++;
            } else { /* 1-3 random intervals, in random order */
                e.nregions = kind - 1;
                for (int k = 0; k < e.nregions; k++) {
                    double a = h0 - 2 + (h1 - h0 + 4) * sp_test_rand(&s);
                    double b = a + (h1 - h0) * 0.4 * sp_test_rand(&s);
                    r[k] = (sp_extent){a, b};
                }
                if (e.nregions == 3 && r[0].start < r[2].start) { /* unsorted */
                    sp_extent t = r[0];
                    r[0] = r[2];
                    r[2] = t;
                }
                /* regions must be disjoint for the brute force's "in" test
                 * to mean the same as the library's union: merge overlaps */
                sp_extent_list l;
                sp_extents_init(&l);
                for (int k = 0; k < e.nregions; k++)
                    CHECK(sp_extents_insert(&l, r[k].start, r[k].end, 0) == SP_OK);
                if (l.count < e.nregions) {
                    e.nregions = l.count;
                    for (int k = 0; k < l.count; k++)
                        r[k] = l.v[k];
                }
                sp_extents_free(&l);
            }
            e.regions = e.nregions > 0 ? r : NULL;
            CHECK(sp_pointset_add(&pts, j, &e) == SP_OK);
        }
    fast_equals_all_pairs(&d, &pts, &ms, 0, "input regions", &out);
    long judged = 0, bad = brute_force(m, 2, &d, &pts, &out, 24, &s, &judged);
    CHECK_MSG(bad == 0, "%ld of %ld samples disagree with brute force", bad, judged);
    CHECK(judged > 20000 && empty > 100);
    /* every output region lies inside the point's input regions */
    long outside = 0, kept_empty = 0;
    for (int j = 0; j < out.nlines; j++) {
        const sp_line *in = &pts.lines[j], *ol = &out.lines[j];
        int oi = 0;
        for (int i = 0; i < in->count && oi < ol->count; i++) {
            const sp_emitter *e = &in->pts[i];
            if (!occ_same_point(e, &ol->pts[oi]))
                continue;
            const sp_emitter *v = &ol->pts[oi++];
            kept_empty += e->nregions == 0;
            for (int r = 0; e->nregions > 0 && r < v->nregions; r++) {
                int inside = 0;
                for (int q = 0; q < e->nregions; q++)
                    inside |= v->regions[r].start >= e->regions[q].start - 1e-12 &&
                              v->regions[r].end <= e->regions[q].end + 1e-12;
                outside += !inside;
            }
        }
    }
    CHECK(outside == 0 && kept_empty == 0);
    sp_pointset_free(&out);
    fast_equals_all_pairs(&d, &pts, &ms, 1, "input regions", &out);
    sp_pointset_free(&out);
    sp_pointset_free(&raw);
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
    sp_mesh_free(&m[0]);
    sp_mesh_free(&m[1]);
}

/* A facet is occluded as seen from its centre ((x + x2)/2, (z + z2)/2). */
TEST(facets_from_centre)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 4, 1.0);
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    /* one mask in front; a facet from (-3, -40) to (1, -40): centre (-1, -40) */
    sp_maskset ms;
    ms.nlines = 4;
    ms.lines = calloc(4, sizeof *ms.lines);
    sp_mask mk = {-1.5, -30, 0.5, -30, 5, 1, 0, 1};
    for (int j = 0; j < 4; j++) {
        ms.lines[j].v = malloc(sizeof mk);
        ms.lines[j].v[0] = mk;
        ms.lines[j].count = ms.lines[j].cap = 1;
    }
    sp_pointset pts;
    CHECK(sp_pointset_init(&pts, 4) == SP_OK);
    sp_emitter f = sp_emitter_make(-3, -40, 1, 0);
    f.kind = SP_EMIT_FACET;
    f.x2 = 1, f.z2 = -40;
    sp_emitter c = sp_emitter_make(-1, -40, 1, 0), e1 = sp_emitter_make(-3, -40, 1, 0);
    CHECK(sp_pointset_add(&pts, 0, &f) == SP_OK);
    CHECK(sp_pointset_add(&pts, 1, &c) == SP_OK);
    CHECK(sp_pointset_add(&pts, 2, &e1) == SP_OK);
    for (int acc = 0; acc < 2; acc++) {
        o.accelerate = acc;
        sp_pointset out;
        CHECK(sp_occlude_lines(&ctx, &d, &pts, &ms, &o, &out, NULL) == SP_OK);
        const sp_line *lf = &out.lines[0], *lc = &out.lines[1], *le = &out.lines[2];
        CHECK(lf->count == 1 && lc->count == 1 && le->count == 1);
        if (lf->count == 1 && lc->count == 1 && le->count == 1) {
            CHECK(lf->pts[0].kind == SP_EMIT_FACET && lf->pts[0].x2 == 1);
            CHECK(lf->pts[0].nregions == lc->pts[0].nregions && lc->pts[0].nregions == 2);
            for (int r = 0; r < lf->pts[0].nregions && r < lc->pts[0].nregions; r++) {
                CHECK(lf->pts[0].regions[r].start == lc->pts[0].regions[r].start);
                CHECK(lf->pts[0].regions[r].end == lc->pts[0].regions[r].end);
            }
            /* the shadow from (-1, -40) through the mask ends: x = -1 + 4(x_m + 1) */
            CHECK_NEAR(lc->pts[0].regions[0].end, -3, 1e-12);
            CHECK_NEAR(lc->pts[0].regions[1].start, 5, 1e-12);
            /* from end 1 the shadow differs: the test can fail */
            CHECK(le->pts[0].regions[0].end != lc->pts[0].regions[0].end);
        }
        sp_pointset_free(&out);
    }
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
}

/* Every field of a visible emitter reaches the output of both paths
 * unchanged (amplitude, phase, normal, y, object, knots), knots copied into
 * the output's own arena; the regions of each output point are its own. */
static int same_fields(const sp_emitter *e, const sp_emitter *f)
{
    int same = e->x == f->x && e->z == f->z && e->amplitude == f->amplitude &&
               e->phase == f->phase && e->object == f->object && e->y == f->y &&
               e->nx == f->nx && e->ny == f->ny && e->nz == f->nz &&
               e->polygon[0] == f->polygon[0] && e->polygon[1] == f->polygon[1] &&
               e->amp.kind == f->amp.kind && e->nregions == f->nregions;
    if (same && e->amp.kind == SP_AMP_KNOTS)
        same = e->amp.nknots == f->amp.nknots &&
               !memcmp(e->amp.knots, f->amp.knots, sizeof(double) * (size_t)e->amp.nknots);
    for (int r = 0; same && r < e->nregions; r++)
        same = e->regions[r].start == f->regions[r].start && e->regions[r].end == f->regions[r].end;
    return same;
}

static void check_fields_kept(int scanplanes, const char *label)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, scanplanes, 1.0);
    sp_mesh m[2];
    CHECK(sp_mesh_sphere(&ctx, 4, 32, 16, &m[0]) == SP_OK);
    CHECK(sp_mesh_plate(&ctx, 26, 20, &m[1]) == SP_OK);
    xform(&m[0], 0.2, 0.4, (sp_vec3){-1.5, 0.1, -32});
    xform(&m[1], 0, 0.35, (sp_vec3){1, 0, -52});
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_maskset ms;
    sp_pointset pts, fast, two, ref;
    unsigned long long s = 11;
    CHECK(sp_slice_masks(&ctx, &d, m, 2, &o, &ms) == SP_OK);
    dense_points(&ctx, &d, m, 2, &ms, scanplanes < 8 ? 120 : 8, 20, &s, &pts);
    double *knots = malloc(3 * sizeof *knots); /* freed before the outputs are read */
    knots[0] = 0.25, knots[1] = 1, knots[2] = 0.5;
    long nknot = 0;
    for (int j = 0; j < pts.nlines; j++)
        for (int i = 0; i < pts.lines[j].count; i++) {
            sp_emitter *e = &pts.lines[j].pts[i];
            e->amplitude = 0.5 + sp_test_rand(&s);
            e->phase = 6 * sp_test_rand(&s);
            e->y = 0.01 * j, e->nx = 0.6, e->ny = 0, e->nz = 0.8;
            if (i % 5 == 0) { /* knotted: the copy in the input's arena */
                e->amp.kind = SP_AMP_KNOTS;
                e->amp.nknots = 3;
                e->amp.knots = sp_pointset_store(&pts, j, knots, sizeof(double) * 3);
                nknot++;
            }
        }
    CHECK(nknot > 0);
    free(knots);
    ctx.threads = 1;
    CHECK(sp_occlude_lines(&ctx, &d, &pts, &ms, &o, &fast, NULL) == SP_OK);
    ctx.threads = 2;
    CHECK(sp_occlude_lines(&ctx, &d, &pts, &ms, &o, &two, NULL) == SP_OK);
    o.accelerate = 0;
    CHECK(sp_occlude_lines(&ctx, &d, &pts, &ms, &o, &ref, NULL) == SP_OK);
    sp_pointset_free(&pts); /* the outputs must own their knots and regions */
    long bad = 0, knotted = 0, n = 0;
    for (int j = 0; j < ref.nlines; j++) {
        CHECK(fast.lines[j].count == ref.lines[j].count && two.lines[j].count == ref.lines[j].count);
        for (int i = 0; i < ref.lines[j].count && i < fast.lines[j].count &&
                        i < two.lines[j].count; i++) {
            const sp_emitter *f = &fast.lines[j].pts[i], *t = &two.lines[j].pts[i];
            bad += !same_fields(f, &ref.lines[j].pts[i]) || !same_fields(t, &ref.lines[j].pts[i]);
            knotted += f->amp.kind == SP_AMP_KNOTS;
            n++;
        }
    }
    CHECK_MSG(bad == 0, "%s: %ld of %ld output emitters differ from the all-pairs loop's", label,
              bad, n);
    CHECK(knotted > 0 && n > 1000);
    printf("  %-22s %ld emitters (%ld knotted) identical in every field\n", label, n, knotted);
    sp_pointset_free(&fast);
    sp_pointset_free(&two);
    sp_pointset_free(&ref);
    sp_maskset_free(&ms);
    sp_mesh_free(&m[0]);
    sp_mesh_free(&m[1]);
}

TEST(fields_and_knots_kept)
{
    check_fields_kept(64, "per line");
    check_fields_kept(2, "within a line");
}

/* A point of a line with its sort key: object, then the angle about the
 * object's centre in that line (contour order for the convex sections). */
typedef struct keyed_pt {
    int object;
    double angle;
    sp_emitter e;
} keyed_pt;

static int cmp_keyed(const void *pa, const void *pb)
{
    const keyed_pt *a = pa, *b = pb;
    if (a->object != b->object)
        return a->object < b->object ? -1 : 1;
    if (a->angle != b->angle) /* then along x: a flat section has two angles */
        return a->angle < b->angle ? -1 : 1;
    return (a->e.x > b->e.x) - (a->e.x < b->e.x);
}

/* Each line's points reordered along the objects' sections, free points
 * (no polygon) last: the order dense population gives (contour by
 * contour), so that the fast path groups them in input order. */
static void contour_order(sp_pointset *pts, int nobj)
{
    for (int j = 0; j < pts->nlines; j++) {
        sp_line *l = &pts->lines[j];
        keyed_pt *k = malloc((size_t)(l->count > 0 ? l->count : 1) * sizeof *k);
        double cx[8] = {0}, cz[8] = {0}, cn[8] = {0};
        CHECK(k != NULL && nobj <= 8);
        if (!k || nobj > 8)
            return;
        for (int i = 0; i < l->count; i++) {
            int o = l->pts[i].polygon[0] >= 0 ? l->pts[i].object : -1;
            if (o >= 0 && o < nobj)
                cx[o] += l->pts[i].x, cz[o] += l->pts[i].z, cn[o]++;
        }
        for (int i = 0; i < l->count; i++) {
            const sp_emitter *e = &l->pts[i];
            int o = e->polygon[0] >= 0 && e->object >= 0 && e->object < nobj ? e->object : nobj;
            double a = o < nobj ? atan2(e->z - cz[o] / cn[o], e->x - cx[o] / cn[o]) : i;
            k[i] = (keyed_pt){o, a, *e};
        }
        qsort(k, (size_t)l->count, sizeof *k, cmp_keyed);
        for (int i = 0; i < l->count; i++)
            l->pts[i] = k[i].e;
        free(k);
    }
}

/* Finely tessellated overlapping objects (hundreds of masks per scanplane,
 * many per mm of contour): the walk hands whole small nodes to the points
 * as candidate blocks (EMIT_K in occlude_fast.c), which then hold the
 * points' own masks, chain ends and masks that are not case 2 for every
 * point.  Some lines are cut to one point or none.  In input order (dense
 * points come contour by contour: grouped along it) and shuffled (grouped
 * along the Morton order).  Fast == all-pairs. */
TEST(fine_meshes_candidate_blocks)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_mesh m[4];
    CHECK(sp_mesh_sphere(&ctx, 5, 240, 24, &m[0]) == SP_OK);
    CHECK(sp_mesh_sphere(&ctx, 4, 200, 24, &m[1]) == SP_OK);
    CHECK(sp_mesh_torus(&ctx, 5, 1.2, 220, 12, &m[2]) == SP_OK);
    CHECK(sp_mesh_plate(&ctx, 28, 20, &m[3]) == SP_OK);
    xform(&m[0], 0.1, 0.3, (sp_vec3){-3, 0.5, -30});
    xform(&m[1], 0.2, 0.7, (sp_vec3){1.5, -0.5, -36}); /* overlaps the first in depth */
    xform(&m[2], 1.2, 0.4, (sp_vec3){4, 0.3, -44});
    xform(&m[3], 0, -0.3, (sp_vec3){0, 0, -58});
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_maskset ms;
    sp_pointset pts, out;
    unsigned long long s = 9090;
    CHECK(sp_slice_masks(&ctx, &d, m, 4, &o, &ms) == SP_OK);
    size_t nm = 0;
    for (int j = 0; j < ms.nlines; j++)
        nm += (size_t)ms.lines[j].count;
    CHECK(nm > 250 * 16); /* hundreds of masks per scanplane */
    dense_points(&ctx, &d, m, 4, &ms, 50, 8, &s, &pts);
    contour_order(&pts, 4);
    for (int j = 0; j < pts.nlines; j++) /* a single point, or none */
        if (j % 5 == 1 && pts.lines[j].count > 1)
            pts.lines[j].count = 1;
        else if (j % 5 == 3)
            pts.lines[j].count = 0;
    fast_equals_all_pairs(&d, &pts, &ms, 0, "fine meshes", &out);
    sp_pointset_free(&out);
    fast_equals_all_pairs(&d, &pts, &ms, 1, "fine meshes", &out);
    sp_pointset_free(&out);
    /* shuffled: the input order is no longer coherent, and the points are
     * grouped along the Morton order instead (occlude_fast.c) */
    for (int j = 0; j < pts.nlines; j++)
        for (int i = pts.lines[j].count - 1; i > 0; i--) {
            int k = (int)((i + 1) * sp_test_rand(&s));
            k = k > i ? i : k;
            sp_emitter t = pts.lines[j].pts[i];
            pts.lines[j].pts[i] = pts.lines[j].pts[k];
            pts.lines[j].pts[k] = t;
        }
    fast_equals_all_pairs(&d, &pts, &ms, 0, "fine meshes shuffled", &out);
    sp_pointset_free(&out);
    sp_pointset_free(&pts);
    sp_maskset_free(&ms);
    for (int i = 0; i < 4; i++)
        sp_mesh_free(&m[i]);
}

int main(void)
{
    RUN(fields_and_knots_kept);
    RUN(facets_from_centre);
    RUN(input_regions);
    RUN(interlocking_tori);
    RUN(sphere_before_plate);
    RUN(far_points_and_long_chains);
    RUN(random_scenes_fast_equals_all_pairs);
    RUN(unusual_tolerances);
    RUN(few_lines_parallel_within_line);
    RUN(fine_meshes_candidate_blocks);
    return sp_test_summary();
}
