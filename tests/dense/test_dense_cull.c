/*
 * test_dense_cull.c -- backface culling over the whole view zone (a face is
 * culled only when it faces away from both lateral extremes) against an
 * angle computation written here; the polygon-plane limit against sampled
 * hologram positions, at flat faces, convex edges (union of the two faces'
 * half-lines) and a reflex edge (their intersection); `occlusion: plane`
 * keeps exactly the plane limit.
 */
#include "dense/dense_util.h"

static void seed_display(sp_display *d)
{
    sp_display_default(d);
    d->nyquist = SP_NYQUIST_SEED;
    d->reference_angle_deg = 0;
}

/* A vertical square quad centred on (0, 0, -30) whose normal is (sin a,
 * 0, cos a): a vertical face, so n . (E - q) is the same at every vertex. */
static void vertical_quad(sp_context *ctx, double a, sp_mesh *m)
{
    double tx = cos(a), tz = -sin(a); /* along the face, normal x tangent = +y */
    double xyz[12] = {-2 * tx, -2, -30 - 2 * tz, 2 * tx, -2, -30 + 2 * tz,
                      2 * tx,  2,  -30 + 2 * tz, -2 * tx, 2, -30 - 2 * tz};
    int counts[1] = {4}, index[4] = {0, 1, 2, 3};
    CHECK(sp_mesh_from_arrays(ctx, xyz, 4, counts, 1, index, m) == SP_OK);
}

TEST(two_extreme_rule)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    seed_display(&d);
    double xl, xr;
    sp_shade_view_zone(&d, &xl, &xr);
    double D = d.viewer_distance_mm;
    /* angles (from +z, toward +x) of the directions from q to the two
     * extremes; a normal 90 degrees from one of them is edge-on from it */
    double dl = atan2(xl, D + 30), dr = atan2(xr, D + 30), span = dr - dl;
    struct {
        double a;
        int culled;
        const char *what;
    } cases[] = {
        {0, 0, "facing the viewer"},
        {dl + M_PI / 2, 0, "edge-on from the left extreme, front-facing from the right"},
        {dr - M_PI / 2, 0, "edge-on from the right extreme, front-facing from the left"},
        {dl + M_PI / 2 + 0.05, 0, "away from the left, toward the right"},
        {dr - M_PI / 2 - 0.05, 0, "away from the right, toward the left"},
        {M_PI, 1, "facing away"},
        {dl + M_PI / 2 + span + 0.01, 1, "away from both, just"},
        {dr - M_PI / 2 - span - 0.01, 1, "away from both, just (other side)"},
        {dl + M_PI / 2 + span - 0.01, 0, "toward the right extreme, just"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        sp_mesh m;
        vertical_quad(&ctx, cases[c].a, &m);
        unsigned char *culled = NULL;
        CHECK(sp_dense_backfaces(&d, &m, &culled) == SP_OK);
        /* independent: the face is seen from an extreme when the angle
         * between its normal and the direction to it is at most 90 deg */
        int seen = 0;
        for (int e = 0; e < 2; e++) {
            double dir = atan2(e ? xr : xl, D + 30), diff = remainder(cases[c].a - dir, 2 * M_PI);
            seen |= fabs(diff) <= M_PI / 2 + 1e-12;
        }
        CHECK_MSG(culled[0] == cases[c].culled, "%s: culled %d, want %d", cases[c].what, culled[0],
                  cases[c].culled);
        CHECK_MSG(seen == !cases[c].culled, "%s: the independent angle test disagrees",
                  cases[c].what);
        free(culled);
        sp_mesh_free(&m);
    }
    /* compared with culling by the hologram ends (OccFilt's rule), the view
     * zone keeps more: a face turned 100 degrees is kept here */
    sp_mesh m;
    vertical_quad(&ctx, 100 * M_PI / 180, &m);
    unsigned char *culled = NULL;
    CHECK(sp_dense_backfaces(&d, &m, &culled) == SP_OK && culled[0] == 0);
    free(culled);
    sp_mesh_free(&m);
}

/* n . (h - q) > 0 on the line z = 0, sampled, against the interval. */
TEST(plane_limit_geometry)
{
    unsigned long long s = 5;
    long bad = 0, judged = 0;
    for (int t = 0; t < 2000; t++) {
        double qx = -10 + 20 * sp_test_rand(&s), qz = -5 - 60 * sp_test_rand(&s);
        double a = 2 * M_PI * sp_test_rand(&s), nx = sin(a), nz = cos(a);
        if (t % 50 == 0)
            nx = 0, nz = t % 100 ? 1 : -1; /* faces parallel to the hologram */
        sp_extent r;
        int has = sp_dense_plane_limit(qx, qz, nx, nz, -16.384, 16.384, &r);
        for (int k = 0; k < 64; k++) {
            double h = -16.384 + 32.768 * (k + 0.5) / 64;
            double v = nx * (h - qx) + nz * (0 - qz);
            if (fabs(v) < 1e-9)
                continue;
            int in = has && h >= r.start && h <= r.end;
            bad += in != (v > 0);
            judged++;
        }
        if (has) /* the cut is where the plane meets z = 0, or a hologram edge */
            CHECK(r.start == -16.384 || fabs(nx * (r.start - qx) - nz * qz) < 1e-9);
    }
    CHECK(judged > 100000);
    CHECK_MSG(bad == 0, "%ld of %ld samples disagree", bad, judged);
}

/* Regions of emitted points against the half-lines of their faces: a
 * point on one face has that face's, a point on a convex edge the union,
 * on a reflex edge the intersection. */
static void check_regions(const sp_scene *sc, const sp_display *d, int expect_reflex,
                          const char *label)
{
    sp_pointset ps;
    CHECK(du_populate(sc, d, 0, &ps) == SP_OK);
    sp_mesh *m = du_meshes(sc, 0);
    long bad = 0, judged = 0, edges = 0, reflex = 0;
    unsigned long long s = 11;
    for (int j = 0; j < ps.nlines; j++)
        for (int i = 0; i < ps.lines[j].count; i++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            int np = e->polygon[1] >= 0 ? 2 : 1;
            double n[2][2];
            for (int k = 0; k < np; k++) {
                sp_vec3 pn = m[0].pnormal[e->polygon[k]];
                double h = hypot(pn.x, pn.z);
                n[k][0] = pn.x / h, n[k][1] = pn.z / h;
            }
            /* convex when the second face's far side lies behind the first
             * face's plane: test with the polygons' centroids */
            int convex = 1;
            if (np == 2) {
                edges++;
                const int *ix = m[0].index + m[0].poly_start[e->polygon[1]];
                double cx = 0, cz = 0;
                for (int k = 0; k < m[0].poly_count[e->polygon[1]]; k++)
                    cx += m[0].vert[ix[k]].x, cz += m[0].vert[ix[k]].z;
                cx /= m[0].poly_count[e->polygon[1]], cz /= m[0].poly_count[e->polygon[1]];
                convex = n[0][0] * (cx - e->x) + n[0][1] * (cz - e->z) < 0;
                reflex += !convex;
            }
            for (int k = 0; k < 24; k++) {
                double h = -16.384 + 32.768 * sp_test_rand(&s), dist;
                double v0 = n[0][0] * (h - e->x) - n[0][1] * e->z;
                double v1 = np == 2 ? n[1][0] * (h - e->x) - n[1][1] * e->z : v0;
                if (fabs(v0) < 1e-7 || fabs(v1) < 1e-7)
                    continue;
                int want = np == 1 ? v0 > 0 : convex ? (v0 > 0 || v1 > 0) : (v0 > 0 && v1 > 0);
                bad += occ_in_regions(e, h, &dist) != want;
                judged++;
            }
        }
    CHECK_MSG(judged > 10000, "%s: %ld samples", label, judged);
    CHECK_MSG(bad == 0, "%s: %ld of %ld samples disagree", label, bad, judged);
    CHECK_MSG(edges > 0, "%s: no point on a shared edge", label);
    CHECK_MSG((reflex > 0) == expect_reflex, "%s: %ld points on reflex edges", label, reflex);
    du_meshes_free(m, sc->nobjects);
    sp_pointset_free(&ps);
}

TEST(plane_limit_of_points)
{
    sp_display d;
    seed_display(&d);
    sp_scene sc;
    /* the cube: N = 322 puts points on two corners (test_dense_population) */
    const char *cube = "objects:\n"
                       "  - model: {shape: cube, size: 8}\n"
                       "    transform: [{rotate: {axis: y, deg: 35}}, {translate: [2, 0, -30]}]\n"
                       "    representation: dense\n"
                       "    surface: {density_per_mm: 10.0625}\n";
    if (!du_scene("dense_cull_cube", cube, &sc)) {
        check_regions(&sc, &d, 0, "cube");
        sp_scene_free(&sc);
    }
    /* an L-shaped prism: the cross-section (0,0) (6,0) (6,3) (3,3) (3,6)
     * (0,6), perimeter 24, starts at (0,0) and runs that way round (the
     * canonical start and direction), so with N = 241 the reflex corner at
     * arc 12 gets a point */
    const char *prism =
        "objects:\n"
        "  - model:\n"
        "      shape: mesh\n"
        "      vertices: [[0,-4,0],[6,-4,0],[6,-4,3],[3,-4,3],[3,-4,6],[0,-4,6],\n"
        "                 [0,4,0],[6,4,0],[6,4,3],[3,4,3],[3,4,6],[0,4,6]]\n"
        "      faces: [[6,7,1,0],[7,8,2,1],[8,9,3,2],[9,10,4,3],[10,11,5,4],[11,6,0,5],\n"
        "              [3,4,5,0],[1,2,3,0],[9,8,7,6],[11,10,9,6]]\n"
        "    transform: [{translate: [-3, 0.1, -40]}]\n"
        "    representation: dense\n"
        "    surface: {density_per_mm: 10.041666666666666}\n";
    if (!du_scene("dense_cull_prism", prism, &sc)) {
        check_regions(&sc, &d, 1, "L prism");
        sp_scene_free(&sc);
    }
}

/* occlusion: plane leaves the plane limit as it is; exact occlusion only
 * removes more. */
TEST(plane_mode)
{
    const char *fmt = "objects:\n"
                      "  - model: {shape: torus, major: 6, minor: 2}\n"
                      "    transform: [{rotate: {axis: x, deg: 90}}, {rotate: {axis: y, deg: 75}},\n"
                      "                {translate: [0, 0, -35]}]\n"
                      "    representation: dense\n"
                      "    surface: {occlusion: %s}\n";
    char yaml[512];
    sp_scene sp, se;
    snprintf(yaml, sizeof yaml, fmt, "plane");
    if (du_scene("dense_plane", yaml, &sp)) {
        CHECK(0);
        return;
    }
    snprintf(yaml, sizeof yaml, fmt, "exact");
    if (du_scene("dense_exact", yaml, &se)) {
        CHECK(0);
        return;
    }
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    seed_display(&d);
    sp_pointset in, outp, oute;
    CHECK(du_populate(&sp, &d, 0, &in) == SP_OK);
    CHECK(sp_occlude_scene(&ctx, &sp, &d, 0, NULL, &outp, NULL) == SP_OK);
    CHECK(sp_occlude_scene(&ctx, &se, &d, 0, NULL, &oute, NULL) == SP_OK);
    int same = 1;
    for (int j = 0; j < d.scanplanes; j++) {
        const sp_line *a = &in.lines[j], *b = &outp.lines[j];
        int k = 0;
        for (int i = 0; i < a->count; i++) {
            if (sp_emitter_range(&d, &a->pts[i], &(double){0}, &(double){0}) == 0)
                continue;
            if (k >= b->count || b->pts[k].x != a->pts[i].x ||
                b->pts[k].nregions != a->pts[i].nregions) {
                same = 0;
                break;
            }
            for (int r = 0; r < a->pts[i].nregions; r++)
                same &= b->pts[k].regions[r].start == a->pts[i].regions[r].start &&
                        b->pts[k].regions[r].end == a->pts[i].regions[r].end;
            k++;
        }
        same &= k == b->count;
    }
    CHECK_MSG(same, "occlusion: plane changed the plane limit");
    double lp = 0, le = 0;
    for (int j = 0; j < d.scanplanes; j++) {
        for (int i = 0; i < outp.lines[j].count; i++)
            for (int r = 0; r < outp.lines[j].pts[i].nregions; r++)
                lp += outp.lines[j].pts[i].regions[r].end - outp.lines[j].pts[i].regions[r].start;
        for (int i = 0; i < oute.lines[j].count; i++)
            for (int r = 0; r < oute.lines[j].pts[i].nregions; r++)
                le += oute.lines[j].pts[i].regions[r].end - oute.lines[j].pts[i].regions[r].start;
    }
    CHECK_MSG(le < 0.95 * lp, "exact occlusion hid little of a torus (%.1f vs %.1f mm)", le, lp);
    sp_pointset_free(&in);
    sp_pointset_free(&outp);
    sp_pointset_free(&oute);
    sp_scene_free(&sp);
    sp_scene_free(&se);
}

int main(void)
{
    RUN(two_extreme_rule);
    RUN(plane_limit_geometry);
    RUN(plane_limit_of_points);
    RUN(plane_mode);
    return sp_test_summary();
}
