/*
 * test_dense_population.c -- dense points along the cross-section contours:
 * count and even spacing measured along the contour (across a cube's edges
 * and corners), no doubled points on shared edges, points on a shared edge
 * carry both polygons, smooth normals against the analytic sphere normal,
 * shaded amplitudes against eq. 2.1 written out here, jitter, and phases
 * stable across frames and thread counts.  Contours and arc lengths come
 * from the brute-force sections of tests/occlude/occ_scenes.h.
 */
#include "dense/dense_util.h"

static void test_display(sp_display *d)
{
    sp_display_default(d); /* Mark I: 64 scanplanes 0.4 mm apart */
    d->nyquist = SP_NYQUIST_SEED;
    d->reference_angle_deg = 0;
}

/* For each scanplane crossing object obj: the points of that object, sorted
 * by arc length along the brute-force loop; checks they lie on it, their
 * count is max(1, round(L rho)) and consecutive ones (cyclically) are
 * L / N apart along the contour.  Returns the number of lines checked. */
static int check_spacing(const sp_scene *sc, const sp_display *d, int obj, double rho,
                         const char *label)
{
    sp_pointset ps;
    CHECK(du_populate(sc, d, 0, &ps) == SP_OK);
    sp_mesh *m = du_meshes(sc, 0);
    int lines = 0;
    double worst_gap = 0, worst_dist = 0;
    for (int j = 0; j < d->scanplanes; j++) {
        du_loop L;
        if (!du_section_loop(&m[obj], sp_display_scanplane_y(d, j), &L))
            continue;
        double arcs[4096];
        int n = 0;
        for (int i = 0; i < ps.lines[j].count && n < 4096; i++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            if (e->object != obj)
                continue;
            double dist;
            arcs[n++] = du_arc(&L, e->x, e->z, &dist);
            worst_dist = fmax(worst_dist, dist);
            CHECK_NEAR(e->y, sp_display_scanplane_y(d, j), 0);
        }
        double np = floor(L.length * rho + 0.5);
        int want = np < 1 ? 1 : (int)np;
        CHECK_MSG(n == want, "%s line %d: %d points, want %d (L %.6f)", label, j, n, want,
                  L.length);
        qsort(arcs, (size_t)n, sizeof *arcs, du_cmp_double);
        double spacing = L.length / want;
        for (int k = 0; k < n; k++) {
            double gap = k + 1 < n ? arcs[k + 1] - arcs[k] : arcs[0] + L.length - arcs[k];
            worst_gap = fmax(worst_gap, fabs(gap - spacing));
        }
        lines++;
    }
    CHECK_MSG(worst_dist < 1e-9, "%s: a point lies %.3g mm off the contour", label, worst_dist);
    CHECK_MSG(worst_gap < 1e-9, "%s: spacing along the contour off by %.3g mm", label, worst_gap);
    du_meshes_free(m, sc->nobjects);
    sp_pointset_free(&ps);
    return lines;
}

static const char *cube_yaml(char *buf, size_t n, const char *rot, double rho)
{
    snprintf(buf, n,
             "objects:\n"
             "  - name: cube\n"
             "    model: {shape: cube, size: 8}\n"
             "    transform: [%s{translate: [0.3, 0.1, -35]}]\n"
             "    representation: dense\n"
             "    surface: {density_per_mm: %.17g, normals: flat, backface_cull: false}\n",
             rot, rho);
    return buf;
}

TEST(even_spacing_across_edges)
{
    sp_display d;
    test_display(&d);
    const char *rots[] = {"", "{rotate: {axis: y, deg: 30}}, {rotate: {axis: x, deg: 20}}, ",
                          "{rotate: {axis: z, deg: 41}}, {rotate: {axis: y, deg: -17}}, "};
    const double rhos[] = {10, 7.3, 40, 1.25};
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 4; k++) {
            char yaml[1024], label[64];
            sp_scene sc;
            snprintf(label, sizeof label, "cube rot %d rho %g", r, rhos[k]);
            if (du_scene("dense_spacing", cube_yaml(yaml, sizeof yaml, rots[r], rhos[k]), &sc)) {
                CHECK(0);
                continue;
            }
            int lines = check_spacing(&sc, &d, 0, rhos[k], label);
            CHECK_MSG(lines >= 18, "%s: only %d lines checked", label, lines);
            sp_scene_free(&sc);
        }
}

/* A density that puts points exactly on two corners of the axis-aligned
 * cube's square cross-section (perimeter 32, N = 322: the corners at arc 8
 * and 24 are at (k + 1/2) L / N): each appears once, with both faces. */
TEST(shared_edges_once)
{
    sp_display d;
    test_display(&d);
    char yaml[1024];
    sp_scene sc;
    if (du_scene("dense_corner", cube_yaml(yaml, sizeof yaml, "", 322.0 / 32.0), &sc)) {
        CHECK(0);
        return;
    }
    sp_pointset ps;
    CHECK(du_populate(&sc, &d, 0, &ps) == SP_OK);
    int lines = 0, corners = 0, twin = 0, bad_ids = 0;
    double min_gap = HUGE_VAL;
    for (int j = 0; j < ps.nlines; j++) {
        const sp_line *l = &ps.lines[j];
        if (l->count == 0)
            continue;
        lines++;
        CHECK_MSG(l->count == 322, "line %d: %d points", j, l->count);
        for (int a = 0; a < l->count; a++) {
            const sp_emitter *e = &l->pts[a];
            double ex = fmin(fabs(e->x - (0.3 - 4)), fabs(e->x - (0.3 + 4)));
            double ez = fmin(fabs(e->z - (-35 - 4)), fabs(e->z - (-35 + 4)));
            int at_corner = ex < 1e-9 && ez < 1e-9;
            corners += at_corner;
            twin += e->polygon[1] >= 0;
            bad_ids += at_corner != (e->polygon[1] >= 0 && e->polygon[1] != e->polygon[0]);
            for (int b = a + 1; b < l->count; b++)
                min_gap = fmin(min_gap, hypot(e->x - l->pts[b].x, e->z - l->pts[b].z));
        }
    }
    CHECK_MSG(corners == 2 * lines, "%d corner points on %d lines (want 2 each)", corners, lines);
    CHECK(twin == corners);
    CHECK_MSG(bad_ids == 0, "%d points with wrong polygon ids", bad_ids);
    /* neighbours across a corner are closer in a straight line than along
     * the contour: (L/N)/sqrt 2 at the least; a doubled point would be 0 */
    CHECK_MSG(min_gap > 0.99 * (32.0 / 322) / sqrt(2.0), "closest two points %.3g mm", min_gap);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

/* Largest angle between the points' normals and the analytic sphere normal
 * (p - c)/|p - c|. */
static double sphere_normal_error(int segments, int rings, int smooth)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "objects:\n"
             "  - model: {shape: sphere, radius: 7, segments: %d, rings: %d}\n"
             "    transform: [{rotate: {axis: x, deg: 13}}, {translate: [0.5, 0.2, -40]}]\n"
             "    representation: dense\n"
             "    surface: {normals: %s, backface_cull: false}\n",
             segments, rings, smooth ? "smooth" : "flat");
    sp_scene sc;
    if (du_scene("dense_sphere", yaml, &sc))
        return HUGE_VAL;
    sp_display d;
    test_display(&d);
    sp_pointset ps;
    du_populate(&sc, &d, 0, &ps);
    double worst = 0;
    size_t n = 0;
    for (int j = 0; j < ps.nlines; j++)
        for (int i = 0; i < ps.lines[j].count; i++, n++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            double rx = e->x - 0.5, ry = e->y - 0.2, rz = e->z + 40, r = sqrt(rx * rx + ry * ry + rz * rz);
            double c = (e->nx * rx + e->ny * ry + e->nz * rz) / r;
            double len = sqrt(e->nx * e->nx + e->ny * e->ny + e->nz * e->nz);
            CHECK_NEAR(len, 1.0, 1e-12);
            worst = fmax(worst, acos(fmin(1.0, c / len)));
        }
    CHECK(n > 5000);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
    return worst;
}

TEST(smooth_normals_vs_sphere)
{
    double s16 = sphere_normal_error(16, 8, 1), s32 = sphere_normal_error(32, 16, 1);
    double s64 = sphere_normal_error(64, 32, 1), f32 = sphere_normal_error(32, 16, 0);
    printf("  sphere normal error (rad): smooth 16x8 %.4f, 32x16 %.4f, 64x32 %.4f; flat 32x16 %.4f\n",
           s16, s32, s64, f32);
    CHECK(s32 < 0.05);
    CHECK(s32 < 0.6 * s16 && s64 < 0.6 * s32); /* converges */
    CHECK(s32 < 0.5 * f32);                    /* and beats flat facets */
}

/* Flat normals are the polygon's normal; amplitudes are eq. 2.1 at the
 * view-zone centre, square-rooted and scaled by sqrt(10 spacing). */
TEST(flat_normals_and_shading)
{
    const char *yaml =
        "lights:\n"
        "  - ambient: 0.5\n"
        "  - directional: {direction: [-1, 1, 2], intensity: 0.8}\n"
        "  - point: {position: [20, 5, 30], intensity: 0.6}\n"
        "objects:\n"
        "  - model: {shape: cube, size: 8}\n"
        "    transform: [{rotate: {axis: y, deg: 25}}, {translate: [0, 0, -35]}]\n"
        "    material: {ambient: 0.3, diffuse: 0.6, specular: 0.5, shininess: 12}\n"
        "    representation: dense\n"
        "    surface: {normals: flat, density_per_mm: 20, gamma: 1.6}\n";
    sp_scene sc;
    if (du_scene("dense_shading", yaml, &sc)) {
        CHECK(0);
        return;
    }
    sp_display d;
    test_display(&d);
    sp_pointset ps;
    CHECK(du_populate(&sc, &d, 0, &ps) == SP_OK);
    double a = 25 * M_PI / 180, L1[3] = {-1 / sqrt(6.0), 1 / sqrt(6.0), 2 / sqrt(6.0)};
    double worst = 0, worst_n = 0;
    size_t n = 0;
    for (int j = 0; j < ps.nlines; j++) {
        double spacing = -1;
        for (int i = 0; i < ps.lines[j].count; i++) {
            const sp_emitter *e = &ps.lines[j].pts[i];
            if (e->polygon[1] >= 0)
                continue; /* corner points average two normals */
            /* the face normal: the rotated cube's side faces */
            double best = -2, N[3] = {0, 0, 0};
            double cand[4][3] = {{sin(a), 0, cos(a)}, {-sin(a), 0, -cos(a)}, {cos(a), 0, -sin(a)},
                                 {-cos(a), 0, sin(a)}};
            for (int c = 0; c < 4; c++) {
                double dt = cand[c][0] * e->nx + cand[c][2] * e->nz;
                if (dt > best)
                    best = dt, memcpy(N, cand[c], sizeof N);
            }
            worst_n = fmax(worst_n, fabs(N[0] - e->nx) + fabs(e->ny) + fabs(N[2] - e->nz));
            double P[3] = {e->x, e->y, e->z}, V[3] = {-P[0], -P[1], 600 - P[2]};
            double vl = sqrt(V[0] * V[0] + V[1] * V[1] + V[2] * V[2]);
            for (int k = 0; k < 3; k++)
                V[k] /= vl;
            double I = 0.3 * 0.5;
            double L2[3] = {20 - P[0], 5 - P[1], 30 - P[2]};
            double l2 = sqrt(L2[0] * L2[0] + L2[1] * L2[1] + L2[2] * L2[2]);
            for (int k = 0; k < 3; k++)
                L2[k] /= l2;
            const double *Ls[2] = {L1, L2};
            const double In[2] = {0.8, 0.6};
            for (int l = 0; l < 2; l++) {
                double nl = N[0] * Ls[l][0] + N[1] * Ls[l][1] + N[2] * Ls[l][2];
                if (nl <= 0)
                    continue;
                double R[3], rv = 0;
                for (int k = 0; k < 3; k++)
                    R[k] = 2 * nl * N[k] - Ls[l][k], rv += R[k] * V[k];
                I += In[l] * (0.6 * nl + (rv > 0 ? 0.5 * pow(rv, 12) : 0));
            }
            if (spacing < 0) { /* this line's spacing: its contour length / count */
                du_loop loop;
                sp_mesh *m = du_meshes(&sc, 0);
                if (du_section_loop(&m[0], e->y, &loop)) {
                    double np = floor(loop.length * 20 + 0.5);
                    spacing = loop.length / (np < 1 ? 1 : np);
                }
                du_meshes_free(m, 1);
            }
            double want = pow(I, 0.8) * sqrt(10 * spacing);
            worst = fmax(worst, fabs(e->amplitude - want) / want);
            n++;
        }
    }
    CHECK(n > 4000);
    CHECK_MSG(worst_n < 1e-12, "flat normal off by %.3g", worst_n);
    CHECK_MSG(worst < 1e-12, "amplitude off by %.3g (relative)", worst);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

/* A contour shorter than one spacing still gets its one point, whose
 * amplitude stands for the whole contour (sqrt(10 L)). */
TEST(tiny_contours)
{
    const char *yaml = "lights: [{ambient: 1}]\n"
                       "objects:\n"
                       "  - model: {shape: cube, size: 0.03}\n"
                       "    transform: [{translate: [0, 0.2, -30]}]\n"
                       "    material: {ambient: 1, diffuse: 0, specular: 0}\n"
                       "    representation: dense\n"
                       "    surface: {backface_cull: false}\n";
    sp_scene sc;
    if (du_scene("dense_tiny", yaml, &sc)) {
        CHECK(0);
        return;
    }
    sp_display d;
    test_display(&d);
    sp_pointset ps;
    CHECK(du_populate(&sc, &d, 0, &ps) == SP_OK);
    CHECK(sp_pointset_count(&ps) == 1);
    int j = (int)lround(0.5 * (d.scanplanes - 1) - 0.2 / d.scanplane_spacing_mm);
    CHECK(ps.lines[j].count == 1);
    if (ps.lines[j].count == 1)
        CHECK_NEAR(ps.lines[j].pts[0].amplitude, sqrt(10 * 0.12), 1e-12);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

/* Jitter moves each point along the contour by at most jitter/2. */
TEST(jitter)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "objects:\n"
             "  - model: {shape: cube, size: 8}\n"
             "    transform: [{translate: [0.3, 0.1, -35]}]\n"
             "    representation: dense\n"
             "    surface: {density_per_mm: 10, jitter_mm: 0.08, backface_cull: false}\n");
    sp_scene sc;
    if (du_scene("dense_jitter", yaml, &sc)) {
        CHECK(0);
        return;
    }
    sp_display d;
    test_display(&d);
    sp_pointset ps;
    CHECK(du_populate(&sc, &d, 0, &ps) == SP_OK);
    sp_mesh *m = du_meshes(&sc, 0);
    double worst = 0, sum = 0, sum2 = 0;
    int n = 0;
    for (int j = 0; j < ps.nlines; j++) {
        du_loop L;
        if (!du_section_loop(&m[0], sp_display_scanplane_y(&d, j), &L))
            continue;
        double arcs[512];
        int c = 0;
        for (int i = 0; i < ps.lines[j].count && c < 512; i++) {
            double dist;
            arcs[c++] = du_arc(&L, ps.lines[j].pts[i].x, ps.lines[j].pts[i].z, &dist);
        }
        CHECK(c == 320);
        /* the nominal points sit at (k + 1/2) L / N from a corner of the
         * square: the offset of each from its nearest nominal position */
        double sp = L.length / c;
        for (int i = 0; i < c; i++) {
            double u = arcs[i] / sp - 0.5, off = (u - floor(u + 0.5)) * sp;
            worst = fmax(worst, fabs(off));
            sum += off, sum2 += off * off, n++;
        }
    }
    CHECK(n > 5000);
    CHECK_MSG(worst <= 0.04 + 1e-9, "a point moved %.4f mm (jitter 0.08)", worst);
    /* uniform on [-0.04, 0.04]: mean 0, rms 0.08/sqrt 12 */
    CHECK_NEAR(sum / n, 0, 0.002);
    CHECK_NEAR(sqrt(sum2 / n), 0.08 / sqrt(12.0), 0.002);
    du_meshes_free(m, 1);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

static int same_points(const sp_line *a, const sp_line *b, int obj)
{
    int ia = 0, ib = 0;
    for (;;) {
        while (ia < a->count && a->pts[ia].object != obj)
            ia++;
        while (ib < b->count && b->pts[ib].object != obj)
            ib++;
        if (ia == a->count || ib == b->count)
            return ia == a->count && ib == b->count;
        const sp_emitter *e = &a->pts[ia++], *f = &b->pts[ib++];
        if (e->x != f->x || e->z != f->z || e->phase != f->phase || e->amplitude != f->amplitude ||
            e->nregions != f->nregions)
            return 0;
        for (int r = 0; r < e->nregions; r++)
            if (e->regions[r].start != f->regions[r].start || e->regions[r].end != f->regions[r].end)
                return 0;
    }
}

TEST(phases_stable)
{
    const char *yaml =
        "animation: {frames: 3}\n"
        "random_seed: 7\n"
        "objects:\n"
        "  - name: turning\n"
        "    model: {shape: sphere, radius: 3}\n"
        "    transform: [{translate: [8, 0, -30]}]\n"
        "    animate: [{rotate: {axis: y, deg: 10, about: [0, 0, -35]}}]\n"
        "    representation: dense\n"
        "  - name: still\n"
        "    model: {shape: torus, major: 5, minor: 2, segments: 24, sides: 12}\n"
        "    transform: [{rotate: {axis: x, deg: 70}}, {translate: [-6, 0, -40]}]\n"
        "    representation: dense\n"
        "  - name: sliding\n"
        "    model: {shape: cube, size: 5}\n"
        "    transform: [{rotate: {axis: y, deg: 30}}, {translate: [0, 8, -45]}]\n"
        "    animate: [{translate: [0.37, 0, -0.5]}]\n"
        "    representation: dense\n";
    sp_scene sc;
    if (du_scene("dense_phases", yaml, &sc)) {
        CHECK(0);
        return;
    }
    sp_display d;
    test_display(&d);
    sp_pointset f0, f1, f2, t2;
    CHECK(du_populate_t(&sc, &d, 0, 1, &f0) == SP_OK);
    CHECK(du_populate_t(&sc, &d, 1, 1, &f1) == SP_OK);
    CHECK(du_populate_t(&sc, &d, 2, 1, &f2) == SP_OK);
    CHECK(du_populate_t(&sc, &d, 2, 2, &t2) == SP_OK);
    int still = 1, threads = 1, turning_same = 1;
    for (int j = 0; j < d.scanplanes; j++) {
        still &= same_points(&f0.lines[j], &f1.lines[j], 1) && same_points(&f0.lines[j], &f2.lines[j], 1);
        for (int o = 0; o < 3; o++)
            threads &= same_points(&f2.lines[j], &t2.lines[j], o);
        turning_same &= same_points(&f0.lines[j], &f1.lines[j], 0);
    }
    CHECK_MSG(still, "the static torus changed between frames");
    CHECK_MSG(threads, "1 and 2 threads differ");
    CHECK_MSG(!turning_same, "the turning sphere did not change (the check cannot fail?)");
    /* the sliding cube keeps its points in model space, and their phases */
    size_t slid = 0, kept = 0;
    for (int j = 0; j < d.scanplanes; j++)
        for (int i = 0; i < f0.lines[j].count; i++) {
            const sp_emitter *e = &f0.lines[j].pts[i];
            if (e->object != 2)
                continue;
            slid++;
            for (int k = 0; k < f2.lines[j].count; k++) {
                const sp_emitter *f = &f2.lines[j].pts[k];
                if (f->object == 2 && fabs(f->x - e->x - 0.74) < 1e-9 &&
                    fabs(f->z - e->z + 1.0) < 1e-9) {
                    kept += f->phase == e->phase;
                    break;
                }
            }
        }
    CHECK(slid > 1000);
    CHECK_MSG(kept >= slid * 99 / 100, "sliding cube: %zu of %zu points kept their phase", kept,
              slid);
    /* the phases are uniform: chi-square over 8 bins (7 dof, 0.1% point 24.3) */
    size_t bins[8] = {0}, total = 0;
    for (int j = 0; j < f0.nlines; j++)
        for (int i = 0; i < f0.lines[j].count; i++, total++)
            bins[(int)(f0.lines[j].pts[i].phase / (2 * M_PI) * 8) & 7]++;
    double chi2 = 0;
    for (int b = 0; b < 8; b++)
        chi2 += pow(bins[b] - total / 8.0, 2) / (total / 8.0);
    CHECK_MSG(chi2 < 24.3, "phase histogram chi2 %.1f over %zu points", chi2, total);
    sp_pointset_free(&f0);
    sp_pointset_free(&f1);
    sp_pointset_free(&f2);
    sp_pointset_free(&t2);
    /* another seed gives other phases at the same places */
    sc.random_seed = 8;
    sp_pointset g;
    CHECK(du_populate(&sc, &d, 0, &g) == SP_OK);
    sc.random_seed = 7;
    sp_pointset h;
    CHECK(du_populate(&sc, &d, 0, &h) == SP_OK);
    size_t same = 0, all = 0;
    for (int j = 0; j < g.nlines; j++)
        for (int i = 0; i < g.lines[j].count && i < h.lines[j].count; i++, all++)
            same += g.lines[j].pts[i].phase == h.lines[j].pts[i].phase;
    CHECK(all > 1000 && same < all / 100);
    /* two more scanplanes at the same spacing: every line moves down one
     * index, the points at each height keep their phases (the key is where
     * a point is on the model, not its line or index) */
    sp_display d2 = d;
    d2.scanplanes = d.scanplanes + 2;
    sp_pointset k2;
    CHECK(du_populate(&sc, &d2, 0, &k2) == SP_OK);
    int moved = 1;
    for (int j = 0; j < d.scanplanes; j++)
        for (int o = 0; o < 3; o++)
            moved &= same_points(&h.lines[j], &k2.lines[j + 1], o);
    CHECK_MSG(moved, "points changed when the scanplanes were renumbered");
    sp_pointset_free(&k2);
    sp_pointset_free(&g);
    sp_pointset_free(&h);
    sp_scene_free(&sc);
}

TEST(zero_phase)
{
    char yaml[1024];
    sp_scene sc;
    snprintf(yaml, sizeof yaml, "%s", "objects:\n"
                                      "  - model: {shape: cube, size: 4}\n"
                                      "    transform: [{translate: [0, 0, -30]}]\n"
                                      "    representation: dense\n"
                                      "    surface: {phase: zero}\n");
    if (du_scene("dense_zero", yaml, &sc)) {
        CHECK(0);
        return;
    }
    sp_display d;
    test_display(&d);
    sp_pointset ps;
    CHECK(du_populate(&sc, &d, 0, &ps) == SP_OK);
    size_t n = sp_pointset_count(&ps), nonzero = 0;
    for (int j = 0; j < ps.nlines; j++)
        for (int i = 0; i < ps.lines[j].count; i++)
            nonzero += ps.lines[j].pts[i].phase != 0;
    CHECK(n > 100 && nonzero == 0);
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

/* A cube whose faces do not share vertices (24 vertex copies) chains into
 * the same contours as the ordinary cube: the same points, phases and
 * amplitudes (a mesh whose faces carry their own vertices, as many files
 * do); and one whose copies are off by 1e-8 mm (rounding) joins across
 * the gaps. */
TEST(unshared_vertices)
{
    static const int f[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    char yaml[8192], verts[4096] = "", faces[1024] = "";
    for (int pass = 0; pass < 2; pass++) {
        verts[0] = faces[0] = '\0';
        for (int p = 0; p < 6; p++) {
            char buf[256];
            snprintf(buf, sizeof buf, "%s[%d, %d, %d, %d]", p ? ", " : "", 4 * p, 4 * p + 1,
                     4 * p + 2, 4 * p + 3);
            strcat(faces, buf);
            for (int k = 0; k < 4; k++) {
                int i = f[p][k];
                double e = pass ? 1e-8 * ((p * 4 + k) % 3 - 1) : 0;
                snprintf(buf, sizeof buf, "%s[%.12g, %.12g, %.12g]", p || k ? ", " : "",
                         (i & 1 ? 4 : -4) + e, (i & 2 ? 4 : -4) - e, (i & 4 ? 4 : -4) + e);
                strcat(verts, buf);
            }
        }
        snprintf(yaml, sizeof yaml,
                 "objects:\n"
                 "  - model: {shape: mesh, vertices: [%s], faces: [%s]}\n"
                 "    transform: [{rotate: {axis: y, deg: 30}}, {translate: [0.3, 0.1, -35]}]\n"
                 "    representation: dense\n"
                 "    surface: {normals: flat, backface_cull: false, density_per_mm: 10.3}\n"
                 "  - model: {shape: cube, size: 8}\n"
                 "    transform: [{rotate: {axis: y, deg: 30}}, {translate: [0.3, 0.1, -35]}]\n"
                 "    representation: dense\n"
                 "    surface: {normals: flat, backface_cull: false, density_per_mm: 10.3}\n",
                 verts, faces);
        sp_scene sc;
        if (du_scene("dense_unshared", yaml, &sc)) {
            CHECK(0);
            return;
        }
        sp_display d;
        test_display(&d);
        sp_pointset ps;
        CHECK(du_populate(&sc, &d, 0, &ps) == SP_OK);
        size_t n0 = 0, n1 = 0, matched = 0;
        for (int j = 0; j < ps.nlines; j++) {
            const sp_line *l = &ps.lines[j];
            for (int a = 0; a < l->count; a++) {
                if (l->pts[a].object != 0)
                    continue;
                n0++;
                for (int b = 0; b < l->count; b++)
                    if (l->pts[b].object == 1 && fabs(l->pts[b].x - l->pts[a].x) < 1e-7 &&
                        fabs(l->pts[b].z - l->pts[a].z) < 1e-7) {
                        matched++;
                        break;
                    }
            }
            for (int b = 0; b < l->count; b++)
                n1 += l->pts[b].object == 1;
        }
        CHECK_MSG(n0 == n1 && n1 > 5000, "pass %d: %zu and %zu points", pass, n0, n1);
        CHECK_MSG(matched == n0, "pass %d: %zu of %zu points where the shared cube has them",
                  pass, matched, n0);
        sp_pointset_free(&ps);
        sp_scene_free(&sc);
    }
}

int main(void)
{
    RUN(even_spacing_across_edges);
    RUN(shared_edges_once);
    RUN(smooth_normals_vs_sphere);
    RUN(flat_normals_and_shading);
    RUN(tiny_contours);
    RUN(jitter);
    RUN(phases_stable);
    RUN(zero_phase);
    RUN(unshared_vertices);
    return sp_test_summary();
}
