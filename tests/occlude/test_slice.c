/*
 * test_slice.c -- stage 1 (points from edges) and stages 3-4 (obstructor
 * masks), against counts and positions worked out by hand from the
 * scanplane positions y_j = (7.5 - j) mm (16 scanplanes, 1 mm apart).
 */
#include "harness.h"
#include <time.h>
#include "occ_scenes.h"
#include "scanplane.h"

static sp_occlude_opts opts(void)
{
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    return o;
}

/* Scanplanes whose y lies in [a, b]: counted by brute force. */
static int planes_in(const sp_display *d, double a, double b)
{
    int n = 0;
    for (int j = 0; j < d->scanplanes; j++) {
        double y = sp_display_scanplane_y(d, j);
        n += y >= a - 1e-12 && y <= b + 1e-12;
    }
    return n;
}

TEST(steep_and_shallow_counts)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o = opts();
    /* Rectangle x in [-3, 4], y in [-2.2, 3.9] at z = -50: two vertical
     * edges (one point per scanplane crossed), two horizontal ones of
     * length 7 (DDA: ceil(7 / 1) = 7 points each, at the nearest plane). */
    sp_vec3 v[4] = {{-3, -2.2, -50}, {4, -2.2, -50}, {4, 3.9, -50}, {-3, 3.9, -50}};
    sp_mesh m;
    occ_poly(&m, v, 4);
    sp_pointset ps;
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &ps, NULL) == SP_OK);
    int steep = planes_in(&d, -2.2, 3.9);
    CHECK(steep == 6);
    CHECK(sp_pointset_count(&ps) == (size_t)(2 * steep + 2 * 7));
    int at_left = 0, at_right = 0, bottom = 0, top = 0;
    for (int j = 0; j < ps.nlines; j++)
        for (int i = 0; i < ps.lines[j].count; i++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            double y = sp_display_scanplane_y(&d, j);
            CHECK(e->polygon[0] == 0 && e->polygon[1] == -1);
            CHECK_NEAR(e->z, -50, 1e-12);
            at_left += fabs(e->x + 3) < 1e-12 && y > -2.2 && y < 3.9;
            at_right += fabs(e->x - 4) < 1e-12 && y > -2.2 && y < 3.9;
            bottom += fabs(y + 2.5) < 1e-12 && e->x > -3 && e->x < 4;
            top += fabs(y - 3.5) < 1e-12 && e->x > -3 && e->x < 4;
            CHECK(e->nregions == -1);
            CHECK(e->phase >= 0 && e->phase < 2 * M_PI);
        }
    CHECK(at_left == steep && at_right == steep);
    CHECK(bottom == 7 && top == 7);
    sp_pointset_free(&ps);
    occ_mesh_free(&m);

    /* Triangle A(0,-3) B(6,3) C(6,-3.3) in x-y at z = -40: A-B at exactly
     * 45 degrees (steep by the seed's rule: one point per crossing), B-C
     * vertical, C-A almost horizontal (DDA: ceil(L / s) points). */
    sp_vec3 t[3] = {{0, -3, -40}, {6, 3, -40}, {6, -3.3, -40}};
    occ_poly(&m, t, 3);
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &ps, NULL) == SP_OK);
    int ab = planes_in(&d, -3, 3);         /* 45 degrees: steep */
    int bc = planes_in(&d, -3.3, 3);       /* vertical */
    int ca = (int)ceil(hypot(6, 0.3) / 1); /* almost horizontal: DDA */
    /* shared end points on planes would merge; none of -3, 3, -3.3 is a
     * scanplane height (y_j = k + 0.5). */
    CHECK(sp_pointset_count(&ps) == (size_t)(ab + bc + ca));
    sp_pointset_free(&ps);
    occ_mesh_free(&m);
}

/* Axis-aligned box: 4 vertical edges, 8 horizontal; every point on two
 * polygons; shared edges sliced once even with per-face vertex copies. */
TEST(shared_edges_once)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o = opts();
    sp_mesh m;
    occ_box(&m, (sp_vec3){0.3, 0.2, -40}, (sp_vec3){2.6, 2.6, 2.6}, 0, 0, 0);
    sp_pointset ps;
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &ps, NULL) == SP_OK);
    size_t expect = (size_t)(4 * planes_in(&d, -2.4, 2.8) + 8 * (int)ceil(5.2));
    CHECK(expect == 68);
    CHECK(sp_pointset_count(&ps) == expect);
    for (int j = 0; j < ps.nlines; j++)
        for (int i = 0; i < ps.lines[j].count; i++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            CHECK(e->polygon[0] >= 0 && e->polygon[1] >= 0 && e->polygon[0] != e->polygon[1]);
            CHECK(e->object == 0);
        }
    sp_pointset_free(&ps);

    /* The same box with each face owning its own 4 vertex copies. */
    sp_mesh s;
    occ_mesh_alloc(&s, 24, 6, 24);
    for (int p = 0; p < 6; p++) {
        s.poly_start[p] = 4 * p;
        s.poly_count[p] = 4;
        for (int k = 0; k < 4; k++) {
            s.vert[4 * p + k] = m.vert[m.index[4 * p + k]];
            s.index[4 * p + k] = 4 * p + k;
        }
    }
    CHECK(sp_slice_points(&ctx, &d, &s, 1, &o, &ps, NULL) == SP_OK);
    CHECK(sp_pointset_count(&ps) == expect);
    sp_pointset_free(&ps);
    occ_mesh_free(&s);
    occ_mesh_free(&m);
}

/* Triangulated box with vertices on scanplanes: vertex points made by
 * several edges merge into one. */
TEST(vertices_on_planes_merge)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o = opts();
    sp_mesh q, m;
    occ_box(&q, (sp_vec3){0.25, 0, -40}, (sp_vec3){2.5, 2.5, 2.5}, 0, 0, 0);
    occ_mesh_alloc(&m, 8, 12, 36);
    memcpy(m.vert, q.vert, 8 * sizeof *m.vert);
    for (int p = 0; p < 6; p++) {
        const int *f = q.index + 4 * p;
        int tri[2][3] = {{f[0], f[1], f[2]}, {f[0], f[2], f[3]}};
        for (int h = 0; h < 2; h++) {
            m.poly_start[2 * p + h] = 3 * (2 * p + h);
            m.poly_count[2 * p + h] = 3;
            for (int k = 0; k < 3; k++)
                m.index[3 * (2 * p + h) + k] = tri[h][k];
        }
    }
    sp_pointset ps;
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &ps, NULL) == SP_OK);
    /* vertical edges: 6 planes each, including both corner vertices;
     * horizontal edges (length 5): 5 DDA points each; side diagonals
     * (45 degrees: steep) 6 planes minus the 2 corners already made;
     * top/bottom diagonals (length 5 sqrt 2): 8 DDA points each. */
    size_t expect = 4 * 6 + 8 * 5 + 4 * (6 - 2) + 2 * 8;
    CHECK_MSG(sp_pointset_count(&ps) == expect, "%zu points, expected %zu",
              sp_pointset_count(&ps), expect);
    sp_pointset_free(&ps);
    occ_mesh_free(&m);
    occ_mesh_free(&q);
}

TEST(outside_scanplanes_gives_nothing)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o = opts();
    sp_mesh m[2];
    occ_box(&m[0], (sp_vec3){0, 10, -40}, (sp_vec3){1, 1, 1}, 0.3, 0.2, 0); /* above 7.5 */
    occ_box(&m[1], (sp_vec3){0, -10, -40}, (sp_vec3){1, 1, 1}, 0.1, 0.2, 0); /* below */
    sp_pointset ps;
    sp_maskset ms;
    CHECK(sp_slice_points(&ctx, &d, m, 2, &o, &ps, NULL) == SP_OK);
    CHECK(sp_pointset_count(&ps) == 0);
    CHECK(sp_slice_masks(&ctx, &d, m, 2, &o, &ms) == SP_OK);
    size_t nm = 0;
    for (int j = 0; j < ms.nlines; j++)
        nm += (size_t)ms.lines[j].count;
    CHECK(nm == 0);
    sp_maskset_free(&ms);
    sp_pointset_free(&ps);
    occ_mesh_free(&m[0]);
    occ_mesh_free(&m[1]);
}

static double mask_len(const sp_mask *k) { return hypot(k->x1 - k->x0, k->z1 - k->z0); }

TEST(masks_of_a_box)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o = opts();
    sp_mesh m;
    occ_box(&m, (sp_vec3){0.3, 0, -40}, (sp_vec3){2.6, 2.3, 1.7}, 0, 0, 0);
    sp_maskset ms;
    CHECK(sp_slice_masks(&ctx, &d, &m, 1, &o, &ms) == SP_OK);
    CHECK(ms.nlines == 16);
    for (int j = 0; j < 16; j++) {
        double y = sp_display_scanplane_y(&d, j);
        const sp_mask_line *l = &ms.lines[j];
        if (fabs(y) > 2.3) {
            CHECK(l->count == 0);
            continue;
        }
        /* inside: the four side faces, a rectangle 5.2 x 3.4 */
        CHECK(l->count == 4);
        double per = 0;
        for (int k = 0; k < l->count; k++) {
            per += mask_len(&l->v[k]);
            int p = l->v[k].polygon;
            CHECK(p == 0 || p == 1 || p == 4 || p == 5); /* -x +x -z +z faces */
            if (p == 0)
                CHECK(fabs(l->v[k].x0 + 2.3) < 1e-12 && fabs(l->v[k].x1 + 2.3) < 1e-12 &&
                      fabs(l->v[k].nx + 1) < 1e-12);
            if (p == 5)
                CHECK(fabs(l->v[k].z0 + 38.3) < 1e-12 && fabs(l->v[k].nz - 1) < 1e-12);
        }
        CHECK_NEAR(per, 2 * (5.2 + 3.4), 1e-9);
    }
    sp_maskset_free(&ms);
    occ_mesh_free(&m);

    /* Top face in scanplane y = 2.5: its 4 edges plus the 4 side faces'
     * top edges (closed cross-sections), total length 2 x perimeter. */
    occ_box(&m, (sp_vec3){0.3, 0, -40}, (sp_vec3){2.6, 2.5, 1.7}, 0, 0, 0);
    CHECK(sp_slice_masks(&ctx, &d, &m, 1, &o, &ms) == SP_OK);
    int j_top = 5;
    CHECK_NEAR(sp_display_scanplane_y(&d, j_top), 2.5, 1e-15);
    CHECK(ms.lines[j_top].count == 8);
    double per = 0;
    for (int k = 0; k < ms.lines[j_top].count; k++)
        per += mask_len(&ms.lines[j_top].v[k]);
    CHECK_NEAR(per, 4 * (5.2 + 3.4), 1e-9);
    sp_maskset_free(&ms);
    occ_mesh_free(&m);
}

/* Non-convex face (an L shape in a vertical plane): two segments where the
 * plane cuts both arms. */
TEST(masks_of_a_nonconvex_face)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o = opts();
    /* U shape in the plane z = -30, x-y: arms x in [0,1] and [3,4] for
     * y in [1, 4], base y in [-2, 1] across x in [0, 4]. */
    sp_vec3 v[8] = {{0, -2, -30}, {4, -2, -30}, {4, 4, -30}, {3, 4, -30},
                    {3, 1, -30},  {1, 1, -30},  {1, 4, -30}, {0, 4, -30}};
    sp_mesh m;
    occ_poly(&m, v, 8);
    sp_maskset ms;
    CHECK(sp_slice_masks(&ctx, &d, &m, 1, &o, &ms) == SP_OK);
    for (int j = 0; j < 16; j++) {
        double y = sp_display_scanplane_y(&d, j);
        const sp_mask_line *l = &ms.lines[j];
        double len = 0;
        for (int k = 0; k < l->count; k++)
            len += mask_len(&l->v[k]);
        if (y > 1 && y < 4) {
            CHECK(l->count == 2);
            CHECK_NEAR(len, 2, 1e-12);
        } else if (y > -2 && y < 1) {
            CHECK(l->count == 1);
            CHECK_NEAR(len, 4, 1e-12);
        } else {
            CHECK(l->count == 0);
        }
    }
    sp_maskset_free(&ms);
    occ_mesh_free(&m);
}

TEST(backface_cull_drops_edges_of_two_back_faces)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o = opts();
    sp_mesh m;
    /* Rotated 45 degrees about y: the two back faces meet in the back
     * vertical edge, whose 6 points go; every other edge has a front face. */
    occ_box(&m, (sp_vec3){0.1, 0, -40}, (sp_vec3){2, 2.9, 2}, 0, M_PI / 4, 0);
    sp_pointset a, b;
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &a, NULL) == SP_OK);
    o.backface_cull = 1;
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &b, NULL) == SP_OK);
    CHECK(sp_pointset_count(&a) == sp_pointset_count(&b) + (size_t)planes_in(&d, -2.9, 2.9));
    /* none of the remaining points sits on the back edge (z most negative) */
    double zback = -40 - 2 * sqrt(2.0);
    for (int j = 0; j < b.nlines; j++)
        for (int i = 0; i < b.lines[j].count; i++)
            CHECK(fabs(b.lines[j].pts[i].z - zback) > 1e-9);
    sp_pointset_free(&a);
    sp_pointset_free(&b);
    occ_mesh_free(&m);
}

TEST(bad_mesh_is_an_error)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    sp_display d;
    occ_display(&d, 16, 1.0);
    sp_occlude_opts o = opts();
    sp_mesh m;
    occ_box(&m, (sp_vec3){0, 0, -40}, (sp_vec3){1, 1, 1}, 0, 0, 0);
    m.index[5] = 99;
    sp_pointset ps;
    sp_maskset ms;
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &ps, NULL) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "out of range") != NULL);
    CHECK(sp_slice_masks(&ctx, &d, &m, 1, &o, &ms) == SP_ERR_INVALID);
    occ_mesh_free(&m);
}

/* A long horizontal edge along z gives many points of one x in one line:
 * the duplicate merge must stay linear there (it was quadratic: ~2e9
 * comparisons here, seconds) and still merge only true duplicates. */
TEST(long_edge_along_z_is_fast)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    occ_display(&d, 2, 0.01); /* planes at y = +-0.005 */
    sp_occlude_opts o = opts();
    sp_vec3 v[4] = {{0, -0.005, -10}, {0, -0.005, -610}, {0.5, -0.005, -610}, {0.5, -0.005, -10}};
    sp_mesh m;
    occ_poly(&m, v, 4);
    sp_pointset ps;
    clock_t t0 = clock();
    CHECK(sp_slice_points(&ctx, &d, &m, 1, &o, &ps, NULL) == SP_OK);
    double cpu = (double)(clock() - t0) / CLOCKS_PER_SEC;
    /* the edges along z: ceil(600 / 0.01) points each, along x: 50 each;
     * every point on scanplane 1, none a duplicate */
    CHECK(ps.lines[1].count == 2 * 60000 + 2 * 50 && ps.lines[0].count == 0);
    CHECK_MSG(cpu < 1.0, "slicing took %.2f s of CPU", cpu);
    sp_pointset_free(&ps);
    occ_mesh_free(&m);
}

int main(void)
{
    RUN(steep_and_shallow_counts);
    RUN(shared_edges_once);
    RUN(vertices_on_planes_merge);
    RUN(outside_scanplanes_gives_nothing);
    RUN(masks_of_a_box);
    RUN(masks_of_a_nonconvex_face);
    RUN(backface_cull_drops_edges_of_two_back_faces);
    RUN(bad_mesh_is_an_error);
    RUN(long_edge_along_z_is_fast);
    return sp_test_summary();
}
