/*
 * test_occlude.c -- stages 2 and 5-7 against a brute-force oracle: for each
 * point and many hologram samples x, the segment from the point to (x, 0)
 * is intersected with every face's cross-section in that scanplane
 * (occ_scenes.h, computed without src/slice).  The run extents must agree
 * everywhere except within CMP_TOL of an extent's end.
 */
#include "harness.h"
#include "occ_scenes.h"
#include "scanplane.h"

#define CMP_TOL 1e-5 /* mm: samples this close to a region end are not judged */
#define MAXSEG 4096

static sp_occlude_opts opts(void)
{
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    return o;
}

typedef struct check_counts {
    long judged, mismatches, points, dropped, visible;
} check_counts;

/* Slice, add random free points, occlude; compare with the oracle. */
/* range_only 0: visibility is judged, and compared, over the whole hologram
 * (the seed's rule); 1: over each point's contribution range. */
static check_counts check_scene(const sp_mesh *m, int n, const sp_display *d,
                                unsigned long long seed, int accelerate, int range_only,
                                const char *label)
{
    check_counts cc = {0, 0, 0, 0, 0};
    sp_context ctx;
    sp_context_init(&ctx);
    sp_occlude_opts o = opts();
    o.accelerate = accelerate;
    o.range_only = range_only;
    sp_pointset pts, out;
    sp_maskset ms;
    CHECK(sp_slice_points(&ctx, d, m, n, &o, &pts, NULL) == SP_OK);
    CHECK(sp_occlude_cull(&ctx, d, &o, &pts, NULL) == SP_OK);
    for (int j = 0; j < d->scanplanes; j++)
        for (int k = 0; k < 12; k++) {
            double x = -9 + 18 * sp_test_rand(&seed), z = -72 + 47 * sp_test_rand(&seed);
            sp_emitter e = sp_emitter_make(x, z, 1, 0);
            CHECK(sp_pointset_add(&pts, j, &e) == SP_OK);
        }
    CHECK(sp_slice_masks(&ctx, d, m, n, &o, &ms) == SP_OK);
    CHECK(sp_occlude_lines(&ctx, d, &pts, &ms, &o, &out, NULL) == SP_OK);
    static occ_seg seg[MAXSEG];
    for (int j = 0; j < d->scanplanes; j++) {
        int ns = occ_sections(m, n, sp_display_scanplane_y(d, j), seg, MAXSEG);
        const sp_line *in = &pts.lines[j], *ol = &out.lines[j];
        int oi = 0;
        for (int i = 0; i < in->count; i++) {
            const sp_emitter *e = &in->pts[i];
            const sp_emitter *v = oi < ol->count && occ_same_point(e, &ol->pts[oi]) ? &ol->pts[oi++] : NULL;
            double lo, hi;
            cc.points++;
            if (!sp_emitter_range(d, e, &lo, &hi))
                continue;
            if (!range_only)
                sp_display_extent(d, &lo, &hi);
            for (int r = 0; v && r < v->nregions; r++) /* within the span, sorted */
                CHECK(v->regions[r].start >= lo && v->regions[r].end <= hi &&
                      v->regions[r].start < v->regions[r].end &&
                      (r == 0 || v->regions[r].start > v->regions[r - 1].end));
            cc.dropped += v == NULL;
            cc.visible += v != NULL;
            for (int s = 0; s < 64; s++) {
                double x = lo + (hi - lo) * sp_test_rand(&seed), dist = HUGE_VAL;
                int lib = v ? occ_in_regions(v, x, &dist) : 0;
                if (dist < CMP_TOL)
                    continue;
                int bf = !occ_blocked(seg, ns, e->x, e->z, x, e->polygon[0], e->polygon[1]);
                cc.judged++;
                if (lib != bf) {
                    if (cc.mismatches < 5)
                        fprintf(stderr, "%s: line %d point (%.9g, %.9g) polys %d %d x %.9g: lib %d brute %d\n",
                                label, j, e->x, e->z, e->polygon[0], e->polygon[1], x, lib, bf);
                    cc.mismatches++;
                }
            }
        }
        CHECK(oi == ol->count); /* every output point came from the input, in order */
    }
    sp_pointset_free(&pts);
    sp_pointset_free(&out);
    sp_maskset_free(&ms);
    return cc;
}

static void run_scene(const sp_mesh *m, int n, const char *label, unsigned long long seed)
{
    sp_display d;
    occ_display(&d, 24, 0.5);
    for (int mode = 0; mode < 4; mode++) {
        int acc = mode & 1, range_only = mode >> 1;
        check_counts c = check_scene(m, n, &d, seed, acc, range_only, label);
        CHECK_MSG(c.mismatches == 0, "%s (accelerate %d, range_only %d): %ld of %ld samples disagree",
                  label, acc, range_only, c.mismatches, c.judged);
        CHECK(c.judged > 1000);
        if (acc)
            printf("  %-10s %s %5ld points, %4ld visible, %4ld dropped, %7ld samples judged\n",
                   label, range_only ? "range   " : "hologram", c.points, c.visible, c.dropped,
                   c.judged);
    }
}

TEST(brute_force_touching)
{
    sp_mesh m[2];
    occ_box(&m[0], (sp_vec3){-2, 0, -40}, (sp_vec3){2, 3, 2}, 0, 0, 0);
    occ_box(&m[1], (sp_vec3){2, 0.7, -41}, (sp_vec3){2, 2.6, 2.5}, 0, 0, 0); /* shares x = 0 */
    run_scene(m, 2, "touching", 11);
    occ_mesh_free(&m[0]);
    occ_mesh_free(&m[1]);
}

TEST(brute_force_nested)
{
    sp_mesh m[4];
    occ_box(&m[0], (sp_vec3){-3, 0, -50}, (sp_vec3){3, 4, 3}, 0.2, 0.3, 0);
    occ_box(&m[1], (sp_vec3){-3, 0.2, -50}, (sp_vec3){1, 1.5, 1}, 0.5, 0.1, 0.2); /* inside m0 */
    /* an open box (no front face) with a small box inside, seen through it */
    occ_box(&m[2], (sp_vec3){4, 0, -45}, (sp_vec3){2.5, 3, 3}, 0, -0.2, 0);
    m[2].npolys = 5; /* drop the +z face: face 5 is last */
    occ_box(&m[3], (sp_vec3){4, 0.3, -45.5}, (sp_vec3){0.8, 1, 0.8}, 0.3, 0.6, 0);
    run_scene(m, 4, "nested", 12);
    for (int i = 0; i < 4; i++)
        occ_mesh_free(&m[i]);
}

TEST(brute_force_coplanar_and_edge_on)
{
    sp_mesh m[5];
    sp_vec3 q0[4] = {{-6, -4, -35}, {1, -4, -35}, {1, 3, -35}, {-6, 3, -35}};
    sp_vec3 q1[4] = {{-2, -2, -35}, {5, -2, -35}, {5, 5, -35}, {-2, 5, -35}}; /* coplanar, overlapping */
    sp_vec3 q2[4] = {{1.5, -5, -30}, {1.5, -5, -55}, {1.5, 5, -55}, {1.5, 5, -30}}; /* edge-on: plane x = 1.5 */
    sp_vec3 q3[3] = {{-4, -5, -48}, {6, -4, -52}, {0, 5, -46}}; /* a tilted triangle behind */
    occ_poly(&m[0], q0, 4);
    occ_poly(&m[1], q1, 4);
    occ_poly(&m[2], q2, 4);
    occ_poly(&m[3], q3, 3);
    occ_box(&m[4], (sp_vec3){-1, 0, -60}, (sp_vec3){4, 3, 2}, 0.1, 0.5, 0.05);
    run_scene(m, 5, "coplanar", 13);
    for (int i = 0; i < 5; i++)
        occ_mesh_free(&m[i]);
}

TEST(brute_force_tumbling_cubes)
{
    double ts[3] = {0.0, 0.7, 1.9};
    for (int k = 0; k < 3; k++) {
        sp_mesh m[3];
        occ_tumbling(m, ts[k]);
        run_scene(m, 3, "tumbling", 20 + (unsigned long long)k);
        for (int i = 0; i < 3; i++)
            occ_mesh_free(&m[i]);
    }
}

/* Each case of sp_mask_shadow against the oracle on random masks. */
TEST(shadow_cases_random)
{
    sp_display d;
    occ_display(&d, 8, 1);
    double h0, h1;
    sp_display_extent(&d, &h0, &h1);
    unsigned long long s = 99;
    long bad = 0, judged = 0, cases[4] = {0, 0, 0, 0};
    for (int t = 0; t < 3000; t++) {
        double px = -10 + 20 * sp_test_rand(&s), pz = -60 + 40 * sp_test_rand(&s);
        sp_mask mk = {-20 + 40 * sp_test_rand(&s), -80 + 85 * sp_test_rand(&s),
                      -20 + 40 * sp_test_rand(&s), -80 + 85 * sp_test_rand(&s), 0, 0, 0, 0};
        double s0 = 0, s1 = 0;
        int has = sp_mask_shadow(px, pz, &mk, h0, h1, 1e-9, &s0, &s1);
        int front = (mk.z0 > pz) + (mk.z1 > pz);
        int same_side = (mk.x0 > px) == (mk.x1 > px);
        cases[front == 0 ? 0 : front == 2 ? 1 : same_side ? 2 : 3]++;
        occ_seg sg = {mk.x0, mk.z0, mk.x1, mk.z1, 7};
        for (int k = 0; k < 100; k++) {
            double x = h0 + (h1 - h0) * sp_test_rand(&s);
            if (has && (fabs(x - s0) < CMP_TOL || fabs(x - s1) < CMP_TOL))
                continue;
            int lib = has && x >= s0 && x <= s1;
            judged++;
            bad += lib != occ_blocked(&sg, 1, px, pz, x, -1, -1);
        }
    }
    CHECK_MSG(bad == 0, "%ld of %ld samples disagree", bad, judged);
    for (int c = 0; c < 4; c++)
        CHECK(cases[c] > 100); /* every case exercised */
    /* a mask crossing the hologram plane, and one wholly in front of it */
    sp_mask a = {-1, -5, 1, 5, 0, 0, 0, 0}, b = {-1, 1, 1, 2, 0, 0, 0, 0};
    double s0, s1;
    CHECK(sp_mask_shadow(0.5, -10, &a, h0, h1, 1e-9, &s0, &s1) == 1);
    /* the part z <= 0 runs from (-1, -5) to (0, 0): shadow between their
     * projections from (0.5, -10): 0.5 - 1.5 * 10/5 = -2.5 and 0 */
    CHECK_NEAR(s0, -2.5, 1e-12);
    CHECK_NEAR(s1, 0.0, 1e-12);
    CHECK(sp_mask_shadow(0.5, -10, &b, h0, h1, 1e-9, &s0, &s1) == 0);
    /* collinear: the point on the mask's line */
    sp_mask c = {0, -5, 2, -3, 0, 0, 0, 0};
    CHECK(sp_mask_shadow(-1, -6, &c, h0, h1, 1e-9, &s0, &s1) == 0);
}

TEST(point_in_or_behind_closed_box_is_dropped)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 8, 1);
    sp_occlude_opts o = opts();
    sp_mesh m[2];
    occ_box(&m[0], (sp_vec3){0.5, 0, -40}, (sp_vec3){3, 3, 3}, 0.2, 0.4, 0.1);
    /* a wide wall right in front of the hologram hides everything behind */
    occ_box(&m[1], (sp_vec3){0, 0, -8}, (sp_vec3){40, 6, 0.5}, 0, 0, 0);
    sp_pointset pts, out;
    sp_maskset ms;
    CHECK(sp_pointset_init(&pts, d.scanplanes) == SP_OK);
    sp_emitter inside = sp_emitter_make(0.7, -40.3, 1, 0);
    sp_emitter behind = sp_emitter_make(-3, -70, 1, 0);
    CHECK(sp_pointset_add(&pts, 3, &inside) == SP_OK);
    CHECK(sp_pointset_add(&pts, 4, &behind) == SP_OK);
    CHECK(sp_slice_masks(&ctx, &d, m, 1, &o, &ms) == SP_OK);
    CHECK(sp_occlude_lines(&ctx, &d, &pts, &ms, &o, &out, NULL) == SP_OK);
    CHECK(out.lines[3].count == 0); /* inside the box */
    CHECK(out.lines[4].count == 1); /* not behind the box */
    sp_pointset_free(&out);
    sp_maskset_free(&ms);
    CHECK(sp_slice_masks(&ctx, &d, m, 2, &o, &ms) == SP_OK);
    sp_occlude_stats st;
    memset(&st, 0, sizeof st);
    CHECK(sp_occlude_lines(&ctx, &d, &pts, &ms, &o, &out, &st) == SP_OK);
    CHECK(sp_pointset_count(&out) == 0); /* the wall hides the other one */
    CHECK(st.points_dropped == 2);
    sp_pointset_free(&out);
    sp_maskset_free(&ms);
    sp_pointset_free(&pts);
    occ_mesh_free(&m[0]);
    occ_mesh_free(&m[1]);
}

/* Mirror x -> -x: every visible point maps to a visible point whose regions
 * are the mirror image. */
TEST(mirror_symmetry)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 24, 0.5);
    sp_occlude_opts o = opts();
    sp_mesh m[3], r[3];
    occ_tumbling(m, 0.9);
    occ_tumbling(r, 0.9);
    for (int i = 0; i < 3; i++)
        for (int v = 0; v < r[i].nverts; v++)
            r[i].vert[v].x = -r[i].vert[v].x;
    sp_pointset a, b;
    CHECK(sp_occlude_meshes(&ctx, &d, m, 3, &o, &a, NULL) == SP_OK);
    CHECK(sp_occlude_meshes(&ctx, &d, r, 3, &o, &b, NULL) == SP_OK);
    CHECK(sp_pointset_count(&a) == sp_pointset_count(&b));
    CHECK(sp_pointset_count(&a) > 50);
    long bad = 0;
    for (int j = 0; j < a.nlines; j++) {
        const sp_line *la = &a.lines[j], *lb = &b.lines[j];
        for (int i = 0; i < la->count; i++) {
            const sp_emitter *e = &la->pts[i], *f = NULL;
            for (int k = 0; k < lb->count && !f; k++)
                if (fabs(lb->pts[k].x + e->x) < 1e-9 && fabs(lb->pts[k].z - e->z) < 1e-9)
                    f = &lb->pts[k];
            if (!f || f->nregions != e->nregions) {
                bad++;
                continue;
            }
            for (int q = 0; q < e->nregions; q++) {
                const sp_extent *x = &e->regions[q], *y = &f->regions[e->nregions - 1 - q];
                bad += fabs(x->start + y->end) > 1e-6 || fabs(x->end + y->start) > 1e-6;
            }
        }
    }
    CHECK_MSG(bad == 0, "%ld points without a mirror image", bad);
    sp_pointset_free(&a);
    sp_pointset_free(&b);
    for (int i = 0; i < 3; i++) {
        occ_mesh_free(&m[i]);
        occ_mesh_free(&r[i]);
    }
}

/* Own polygons never hide an edge point: a lone tilted quad's points are
 * visible over the whole hologram. */
TEST(own_polygons_do_not_hide)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 24, 0.5);
    sp_occlude_opts o = opts();
    sp_vec3 q[4] = {{-4, -4, -30}, {5, -3, -50}, {4, 4, -45}, {-3, 3, -28}};
    sp_mesh m;
    occ_poly(&m, q, 4);
    sp_pointset pts, out;
    sp_occlude_stats st;
    memset(&st, 0, sizeof st);
    CHECK(sp_occlude_meshes(&ctx, &d, &m, 1, &o, &out, &st) == SP_OK);
    CHECK(st.points_dropped == 0 && st.points_out == st.points_edges - st.points_culled);
    for (int j = 0; j < out.nlines; j++)
        for (int i = 0; i < out.lines[j].count; i++) {
            const sp_emitter *e = &out.lines[j].pts[i];
            double lo, hi;
            CHECK(sp_emitter_range(&d, e, &lo, &hi));
            sp_display_extent(&d, &lo, &hi); /* visible over the whole hologram */
            CHECK(e->nregions == 1 && e->regions[0].start == lo && e->regions[0].end == hi);
        }
    /* the same points with no polygon ids are shadowed by the quad at
     * least somewhere (the test above can fail) */
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &pts, NULL) == SP_OK);
    sp_maskset ms;
    CHECK(sp_slice_masks(&ctx, &d, &m, 1, &o, &ms) == SP_OK);
    long shadowed = 0;
    sp_extent_list occ;
    sp_extents_init(&occ);
    for (int j = 0; j < pts.nlines; j++)
        for (int i = 0; i < pts.lines[j].count; i++) {
            sp_emitter e = pts.lines[j].pts[i];
            e.polygon[0] = e.polygon[1] = -1;
            CHECK(sp_occlude_point(&d, &e, ms.lines[j].v, ms.lines[j].count, &o, &occ) == SP_OK);
            shadowed += occ.count > 0;
        }
    CHECK(shadowed > 0);
    sp_extents_free(&occ);
    sp_maskset_free(&ms);
    sp_pointset_free(&pts);
    sp_pointset_free(&out);
    occ_mesh_free(&m);
}

TEST(cull_limits_and_threads)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 24, 0.5);
    sp_occlude_opts o = opts();
    /* 80 boxes: enough point-mask pairs (> 1e5) for the threaded path */
    enum { NB = 80 };
    sp_mesh m[NB];
    unsigned long long seed = 77;
    for (int i = 0; i < NB; i++) {
        sp_vec3 c = {-12 + 24 * sp_test_rand(&seed), -5 + 10 * sp_test_rand(&seed),
                     -25 - 45 * sp_test_rand(&seed)};
        sp_vec3 h = {0.4 + sp_test_rand(&seed), 0.4 + sp_test_rand(&seed), 0.4 + sp_test_rand(&seed)};
        occ_box(&m[i], c, h, 6 * sp_test_rand(&seed), 6 * sp_test_rand(&seed), 0);
    }
    sp_pointset a, b;
    sp_occlude_stats sa, sb;
    memset(&sa, 0, sizeof sa);
    ctx.threads = 1;
    CHECK(sp_occlude_meshes(&ctx, &d, m, NB, &o, &a, &sa) == SP_OK);
    CHECK((double)sa.points_edges * (double)sa.masks / d.scanplanes > 1e5);
    ctx.threads = 2;
    CHECK(sp_occlude_meshes(&ctx, &d, m, NB, &o, &b, &sb) == SP_OK);
    CHECK(sp_pointset_count(&a) == sp_pointset_count(&b));
    int same = 1;
    for (int j = 0; j < a.nlines && same; j++)
        for (int i = 0; i < a.lines[j].count && same; i++)
            same = a.lines[j].pts[i].x == b.lines[j].pts[i].x &&
                   a.lines[j].pts[i].regions[0].end == b.lines[j].pts[i].regions[0].end &&
                   a.lines[j].pts[i].phase == b.lines[j].pts[i].phase &&
                   a.lines[j].pts[i].nregions == b.lines[j].pts[i].nregions;
    CHECK(same);
    CHECK(sa.points_edges == sa.points_culled + sa.points_dropped + sa.points_out);
    sp_pointset_free(&b);
    /* z limits: everything nearer than z = -60 goes */
    o.z_max_mm = -60;
    CHECK(sp_occlude_meshes(&ctx, &d, m, NB, &o, &b, &sb) == SP_OK);
    CHECK(sb.points_culled > sa.points_culled);
    for (int j = 0; j < b.nlines; j++)
        for (int i = 0; i < b.lines[j].count; i++)
            CHECK(b.lines[j].pts[i].z < -60);
    sp_pointset_free(&b);
    o.z_max_mm = 1; /* real images: refused */
    ctx.quiet = 1;
    CHECK(sp_occlude_meshes(&ctx, &d, m, NB, &o, &b, NULL) == SP_ERR_INVALID);
    sp_pointset_free(&b);
    o.z_max_mm = 0;
    o.amplitude = INFINITY; /* would only fail when the point file is written */
    CHECK(sp_occlude_meshes(&ctx, &d, m, NB, &o, &b, NULL) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "amplitude") != NULL);
    sp_pointset_free(&b);
    sp_pointset_free(&a);
    for (int i = 0; i < NB; i++)
        occ_mesh_free(&m[i]);
}

/* The documented tolerances: shadows merge across gaps < merge_tol_mm and
 * not across larger ones; a point within geom_eps_mm of a mask's line casts
 * no shadow from it, a point 1e-4 mm off does. */
TEST(tolerances)
{
    sp_display d;
    occ_display(&d, 8, 1);
    sp_occlude_opts o = opts();
    sp_extent_list occ;
    sp_extents_init(&occ);
    sp_emitter e = sp_emitter_make(0, -20, 1, 0);
    /* from (0, -20) a mask at z = -10 projects with factor 2 */
    for (int k = 0; k < 2; k++) {
        double delta = k == 0 ? 0.25e-6 : 1e-6; /* gaps 0.5e-6 and 2e-6 mm */
        sp_mask m[2] = {{-1, -10, 0, -10, 1, 0, 0, 0}, {delta, -10, 1, -10, 2, 0, 0, 0}};
        CHECK(sp_occlude_point(&d, &e, m, 2, &o, &occ) == SP_OK);
        CHECK(occ.count == (k == 0 ? 1 : 2));
        CHECK_NEAR(occ.v[0].start, -2, 1e-12);
        CHECK_NEAR(occ.v[occ.count - 1].end, 2, 1e-12);
    }
    /* the line through (1, -10) and (2, -5) passes through (0, -15) */
    sp_mask c = {1, -10, 2, -5, 3, 0, 0, 0};
    double h0, h1, s0, s1;
    sp_display_extent(&d, &h0, &h1);
    double off_in = 0.4e-9 * sqrt(26.0), off_out = 1e-4; /* x offsets: distance x / sqrt(26) * 5 */
    CHECK(sp_mask_shadow(0 + off_in / 5, -15, &c, h0, h1, o.geom_eps_mm, &s0, &s1) == 0);
    CHECK(sp_mask_shadow(0 + off_out, -15, &c, h0, h1, o.geom_eps_mm, &s0, &s1) == 1);
    sp_extents_free(&occ);
}

int main(void)
{
    RUN(tolerances);
    RUN(shadow_cases_random);
    RUN(brute_force_touching);
    RUN(brute_force_nested);
    RUN(brute_force_coplanar_and_edge_on);
    RUN(brute_force_tumbling_cubes);
    RUN(point_in_or_behind_closed_box_is_dropped);
    RUN(mirror_symmetry);
    RUN(own_polygons_do_not_hide);
    RUN(cull_limits_and_threads);
    return sp_test_summary();
}
