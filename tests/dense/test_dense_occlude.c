/*
 * test_dense_occlude.c -- exact occlusion of dense points against a brute
 * force that shares no code with src/slice, src/occlude or src/dense: for
 * every dense point (as populated, before occlusion) and sampled hologram
 * positions h, it is visible through h when h is inside its polygon-plane
 * limit (front-facing, tested here from the polygon normals) and the
 * segment from the point to h meets no cross-section of any face but its
 * own (tests/occlude/occ_scenes.h).  Scenes: two interlocking tori, a
 * sphere in front of a plate, dense next to wireframe.  The depth-sorted
 * and the plain all-pairs loops must give identical output, there and on
 * the sparse bunny before a plate of `scanplane bench --quick`.
 */
#include "dense/dense_util.h"

static void small_display(sp_display *d)
{
    sp_display_default(d);
    d->nyquist = SP_NYQUIST_SEED;
    d->reference_angle_deg = 0;
    d->scanplanes = 24;
    d->scanplane_spacing_mm = 0.7;
}

/* The output point at (x, z) in line l (or NULL). */
static const sp_emitter *find(const sp_line *l, double x, double z, int *hint)
{
    for (int k = 0; k < l->count; k++) {
        int i = (*hint + k) % l->count;
        if (l->pts[i].x == x && l->pts[i].z == z) {
            *hint = i + 1;
            return &l->pts[i];
        }
    }
    return NULL;
}

static int front_facing(const sp_mesh *m, int nmesh, int poly, double qx, double qz, double h)
{
    int base = 0;
    for (int i = 0; i < nmesh; base += m[i].npolys, i++)
        if (poly < base + m[i].npolys) {
            sp_vec3 n = m[i].pnormal[poly - base];
            return n.x * (h - qx) + n.z * (0 - qz) > 0;
        }
    return 0;
}

typedef struct judged {
    long samples, bad, visible, points, dropped_visible, blocked;
} judged;

static judged compare(const sp_scene *sc, const sp_display *d, const char *label)
{
    judged J = {0, 0, 0, 0, 0, 0};
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset in, out;
    CHECK(du_populate(sc, d, 0, &in) == SP_OK);
    CHECK(sp_occlude_scene(&ctx, sc, d, 0, NULL, &out, NULL) == SP_OK);
    sp_mesh *m = du_meshes(sc, 0);
    occ_seg *sec = malloc(8192 * sizeof *sec);
    double h0, h1;
    sp_display_extent(d, &h0, &h1);
    unsigned long long s = 31;
    for (int j = 0; j < d->scanplanes; j++) {
        int ns = occ_sections(m, sc->nobjects, sp_display_scanplane_y(d, j), sec, 8192);
        int hint = 0;
        for (int i = 0; i < in.lines[j].count; i++) {
            const sp_emitter *e = &in.lines[j].pts[i];
            if (e->object < 0 || sc->objects[e->object].representation != SP_REPR_DENSE)
                continue;
            const sp_emitter *o = find(&out.lines[j], e->x, e->z, &hint);
            J.points++;
            for (int k = 0; k < 12; k++) {
                double h = h0 + (h1 - h0) * sp_test_rand(&s), dist = HUGE_VAL;
                int faces = front_facing(m, sc->nobjects, e->polygon[0], e->x, e->z, h);
                if (e->polygon[1] >= 0) /* the regions say convex or reflex: sample away
                                           from corners' ambiguity by requiring both */
                    faces = faces == front_facing(m, sc->nobjects, e->polygon[1], e->x, e->z, h)
                                ? faces
                                : -1;
                if (faces < 0)
                    continue;
                int want = faces && !occ_blocked(sec, ns, e->x, e->z, h, e->polygon[0],
                                                 e->polygon[1]);
                int got = o ? occ_in_regions(o, h, &dist) : 0;
                J.samples++;
                J.visible += want;
                J.blocked += faces && !want; /* front-facing, hidden by another face */
                if (got != want && dist > 1e-5) {
                    if (J.bad < 5)
                        fprintf(stderr, "%s: line %d point (%.6f, %.6f) h %.6f: got %d want %d\n",
                                label, j, e->x, e->z, h, got, want);
                    J.bad++;
                    J.dropped_visible += !o;
                }
            }
        }
    }
    free(sec);
    du_meshes_free(m, sc->nobjects);
    sp_pointset_free(&in);
    sp_pointset_free(&out);
    printf("  %s: %ld points, %ld samples (%ld visible, %ld front-facing but hidden), %ld "
           "disagree\n",
           label, J.points, J.samples, J.visible, J.blocked, J.bad);
    return J;
}

static const char *tori =
    "objects:\n"
    "  - name: upright\n"
    "    model: {shape: torus, major: 5, minor: 1.4, segments: 32, sides: 12}\n"
    "    transform: [{rotate: {axis: x, deg: 90}}, {rotate: {axis: y, deg: 35}},\n"
    "                {translate: [-2.5, 0, -40]}]\n"
    "    representation: dense\n"
    "  - name: flat\n"
    "    model: {shape: torus, major: 5, minor: 1.4, segments: 32, sides: 12}\n"
    "    transform: [{rotate: {axis: x, deg: 15}}, {rotate: {axis: y, deg: 35}},\n"
    "                {translate: [2.5, 0, -40]}]\n"
    "    representation: dense\n";

static const char *sphere_plate =
    "objects:\n"
    "  - name: plate\n"
    "    model: {shape: plate, size: [20, 14]}\n"
    "    transform: [{rotate: {axis: y, deg: -10}}, {translate: [0, 0, -50]}]\n"
    "    representation: dense\n"
    "  - name: ball\n"
    "    model: {shape: sphere, radius: 4, segments: 24, rings: 12}\n"
    "    transform: [{translate: [1.5, 0.5, -36]}]\n"
    "    representation: dense\n"
    "  - name: wire\n"
    "    model: {shape: cube, size: 3}\n"
    "    transform: [{rotate: {axis: y, deg: 20}}, {translate: [-5, -2, -30]}]\n";

TEST(interlocking_tori)
{
    sp_scene sc;
    if (du_scene("dense_tori", tori, &sc)) {
        CHECK(0);
        return;
    }
    sp_display d;
    small_display(&d);
    judged J = compare(&sc, &d, "tori");
    CHECK(J.points > 2500 && J.samples > 30000);
    CHECK(J.visible > J.samples / 10 && J.blocked > J.samples / 20);
    CHECK_MSG(J.bad == 0, "%ld disagreements (%ld points wrongly dropped)", J.bad,
              J.dropped_visible);
    sp_scene_free(&sc);
}

TEST(sphere_in_front_of_plate)
{
    sp_scene sc;
    if (du_scene("dense_plate", sphere_plate, &sc)) {
        CHECK(0);
        return;
    }
    sp_display d;
    small_display(&d);
    judged J = compare(&sc, &d, "sphere and plate");
    CHECK(J.points > 2500 && J.samples > 30000 && J.blocked > J.samples / 20);
    CHECK_MSG(J.bad == 0, "%ld disagreements", J.bad);
    /* the plate (a single quad, open) is two-sided only with backface_cull
     * off; here it is a closed-model face seen from the front */
    sp_scene_free(&sc);
}

static int same_output(const sp_pointset *a, const sp_pointset *b)
{
    if (a->nlines != b->nlines)
        return 0;
    for (int j = 0; j < a->nlines; j++) {
        if (a->lines[j].count != b->lines[j].count)
            return 0;
        for (int i = 0; i < a->lines[j].count; i++) {
            const sp_emitter *e = &a->lines[j].pts[i], *f = &b->lines[j].pts[i];
            if (e->x != f->x || e->z != f->z || e->amplitude != f->amplitude ||
                e->phase != f->phase || e->nregions != f->nregions)
                return 0;
            for (int r = 0; r < e->nregions; r++)
                if (fabs(e->regions[r].start - f->regions[r].start) > 1e-9 ||
                    fabs(e->regions[r].end - f->regions[r].end) > 1e-9)
                    return 0;
        }
    }
    return 1;
}

/* The fast path and the plain all-pairs loop on frame 0 of sc: identical
 * output, the same dense points (more than min_dense), fewer tests. */
static void fast_matches_plain(const sp_scene *sc, const sp_display *d, const char *label,
                               size_t min_dense)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    sp_occlude_opts fast, plain;
    sp_occlude_opts_default(&fast);
    plain = fast;
    plain.accelerate = 0;
    sp_pointset a, b;
    sp_occlude_stats sa, sb;
    CHECK(sp_occlude_scene(&ctx, sc, d, 0, &fast, &a, &sa) == SP_OK);
    CHECK(sp_occlude_scene(&ctx, sc, d, 0, &plain, &b, &sb) == SP_OK);
    CHECK_MSG(same_output(&a, &b), "%s: fast and all-pairs differ", label);
    CHECK(sa.points_dense > min_dense && sa.points_dense == sb.points_dense);
    CHECK(sa.tests < sb.tests); /* the fast loop really skipped work */
    printf("  %s: %zu dense points, %zu visible\n", label, sa.points_dense, sa.points_out);
    sp_pointset_free(&a);
    sp_pointset_free(&b);
}

TEST(fast_equals_all_pairs)
{
    const char *scenes[] = {tori, sphere_plate};
    for (int k = 0; k < 2; k++) {
        sp_scene sc;
        if (du_scene("dense_pairs", scenes[k], &sc)) {
            CHECK(0);
            continue;
        }
        sp_display d;
        small_display(&d);
        char label[32];
        snprintf(label, sizeof label, "scene %d", k);
        fast_matches_plain(&sc, &d, label, 2500);
        sp_scene_free(&sc);
    }
}

/* The scene of `scanplane bench --quick`'s dense occlusion: the bunny
 * before a plate, sparse (3.3 points/mm, and 1.5 and 7 around it), on a
 * Mark I display.  A fine
 * mesh seen from sparse points makes groups whose fast masks lie in front
 * of every point but not of the group's whole rectangle (masks admitted by
 * case2_points in occlude_fast.c): a bound taken over the rectangle instead
 * of the points once dropped vertices there that could be a point's
 * extreme.  Skipped without glmark2-data's bunny.obj. */
static const char *bunny_plate =
    "display: {preset: mark1}\n"
    "objects:\n"
    "  - name: bunny\n"
    "    model: /usr/share/glmark2/models/bunny.obj\n"
    "    transform: [{scale: 10}, {rotate: {axis: y, deg: 20}}, {translate: [0, 0, -35]}]\n"
    "    representation: dense\n"
    "    surface: {density_per_mm: %g}\n"
    "  - name: plate\n"
    "    model: {shape: box, size: [30, 24, 2]}\n"
    "    transform: [{translate: [0, 0, -55]}]\n"
    "    representation: dense\n"
    "    surface: {density_per_mm: %g}\n";

TEST(sparse_bunny_fast_equals_all_pairs)
{
    FILE *probe = fopen("/usr/share/glmark2/models/bunny.obj", "rb");
    if (!probe) {
        printf("  skipped: no /usr/share/glmark2/models/bunny.obj (glmark2-data)\n");
        return;
    }
    fclose(probe);
    const double density[] = {1.5, 3.3, 7};
    for (int k = 0; k < 3; k++) {
        char yaml[1024];
        snprintf(yaml, sizeof yaml, bunny_plate, density[k], density[k]);
        sp_scene sc;
        if (du_scene("dense_bunny_plate", yaml, &sc)) {
            CHECK(0);
            return;
        }
        char label[64];
        snprintf(label, sizeof label, "bunny + plate at %g points/mm", density[k]);
        fast_matches_plain(&sc, &sc.display, label, 2000);
        sp_scene_free(&sc);
    }
}

/* A wireframe object in a dense scene keeps its edge points, occluded by
 * the dense objects' faces, and occludes them. */
TEST(mixed_with_wireframe)
{
    sp_scene sc;
    if (du_scene("dense_mixed", sphere_plate, &sc)) {
        CHECK(0);
        return;
    }
    sp_display d;
    small_display(&d);
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset out;
    sp_occlude_stats st;
    CHECK(sp_occlude_scene(&ctx, &sc, &d, 0, NULL, &out, &st) == SP_OK);
    size_t wire = 0, dense = 0;
    for (int j = 0; j < out.nlines; j++)
        for (int i = 0; i < out.lines[j].count; i++) {
            const sp_emitter *e = &out.lines[j].pts[i];
            if (e->object == 2) {
                wire++;
                CHECK(e->amplitude == 1.0 && e->nx == 0 && e->ny == 0 && e->nz == 0);
            } else {
                dense++;
                CHECK(e->amplitude > 0 &&
                      fabs(e->nx * e->nx + e->ny * e->ny + e->nz * e->nz - 1) < 1e-12);
            }
        }
    CHECK(st.points_edges > 50 && wire > 20 && dense > 3000);
    CHECK(st.points_out == wire + dense);
    sp_pointset_free(&out);
    sp_scene_free(&sc);
}

int main(void)
{
    RUN(interlocking_tori);
    RUN(sphere_in_front_of_plate);
    RUN(fast_equals_all_pairs);
    RUN(sparse_bunny_fast_equals_all_pairs);
    RUN(mixed_with_wireframe);
    return sp_test_summary();
}
