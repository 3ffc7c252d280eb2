/*
 * test_aniso_knots.c -- the knots of anisotropic points against a
 * per-sample evaluation of the shading: for random points, normals, lights
 * and materials of every shading model, on Mark I (single sideband) and
 * Mark II (the seed's rule) lines, the knots' linear interpolant differs
 * from the shading evaluated at every hologram sample of the point's
 * contribution range by at most SP_ANISO_TOLERANCE (1e-3) of the point's
 * peak amplitude.  Also: V(x) is the direction from the point through x,
 * the amplitude is sp_shade_amplitude of the model's intensity, constant
 * amplitudes give one value, the knot count stays moderate, and the
 * emitters of closed and open surfaces (one; one per side seen, with
 * complementary regions).
 */
#include "aniso/aniso_util.h"

/* Largest |interpolant - per-sample| over the samples of [lo, hi], relative
 * to the largest per-sample amplitude there. */
static double sample_error(const sp_display *d, const sp_aniso_point *a, const double *knots,
                           int n, double lo, double hi)
{
    double worst = 0, peak = 0;
    for (int i = 0; i < d->samples; i++) {
        double x = sp_display_sample_x(d, i);
        if (x < lo || x > hi)
            continue;
        double want = sp_aniso_amplitude(a, x);
        double got = n > 1 ? sp_aniso_knot_value(knots, n, lo, hi, x) : knots[0];
        worst = fmax(worst, fabs(got - want));
        peak = fmax(peak, want);
    }
    return peak > 0 ? worst / peak : worst;
}

static void knots_on(const char *preset, int cases, unsigned long long seed, double *worst_out,
                     double *mean_knots)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    sp_display_preset(&ctx, &d, preset);
    unsigned long long s = seed;
    static double knots[SP_ANISO_MAX_KNOTS];
    double worst = 0, total = 0, by_model[3] = {0, 0, 0};
    int capped = 0;
    for (int t = 0; t < cases; t++) {
        scene_case c;
        random_case(&s, t, &c);
        sp_emitter e = sp_emitter_make(c.a.p.x, c.a.p.z, 1, 0);
        double lo, hi;
        if (!sp_emitter_range(&d, &e, &lo, &hi))
            continue;
        sp_aniso_fit fit;
        CHECK(sp_aniso_knots(&c.a, lo, hi, SP_ANISO_TOLERANCE, SP_ANISO_MAX_KNOTS, knots, &fit) ==
              SP_OK);
        double err = sample_error(&d, &c.a, knots, fit.nknots, lo, hi);
        CHECK_MSG(err <= SP_ANISO_TOLERANCE,
                  "%s case %d (%s, shininess %g, z %g): error %.3g with %d knots", preset, t,
                  c.sh.model, c.m.shininess, c.a.p.z, err, fit.nknots);
        worst = fmax(worst, err);
        total += fit.nknots;
        by_model[t % 3] += fit.nknots;
        capped += fit.capped;
    }
    CHECK(capped == 0);
    printf("  %s: mean knots phong %.1f, blinn_phong %.1f, table %.1f\n", preset,
           3 * by_model[0] / cases, 3 * by_model[1] / cases, 3 * by_model[2] / cases);
    *worst_out = worst;
    *mean_knots = total / cases;
}

TEST(knots_vs_per_sample_mark1)
{
    double worst, mean;
    knots_on("mark1", 300, 7, &worst, &mean);
    printf("  mark1: worst relative error %.3g, mean %.1f knots\n", worst, mean);
    CHECK(mean < 400);
}

TEST(knots_vs_per_sample_mark2_seed)
{
    double worst, mean;
    knots_on("mark2-seed", 60, 11, &worst, &mean);
    printf("  mark2-seed: worst relative error %.3g, mean %.1f knots\n", worst, mean);
    CHECK(mean < 1500);
}

/* V(x) and a(x) written out: a point at (1, 2, -20), eye ray through x. */
TEST(view_direction_and_amplitude)
{
    sp_material m = {0.1, 0.6, 0.8, 30, {1, 1, 1}};
    sp_light l = {SP_LIGHT_POINT, {10, 5, 40}, 0.9};
    sp_shade_lights L = {1.0, 1, &l};
    sp_aniso_point a = {v3(1, 2, -20), unit(v3(0.2, 0.1, 1)), sp_shade_phong(), &m, &L, 1.3, 0.1};
    for (double x = -6; x <= 6; x += 0.5) {
        sp_vec3 v = sp_aniso_view_dir(&a, x);
        double r = hypot(x - 1, 20);
        CHECK_NEAR(v.x, (x - 1) / r, 1e-15);
        CHECK(v.y == 0);
        CHECK_NEAR(v.z, 20 / r, 1e-15);
        /* eq. 2.1 written here */
        sp_vec3 Ld = unit(v3(10 - 1, 5 - 2, 40 + 20)), n = a.n;
        double ndl = n.x * Ld.x + n.y * Ld.y + n.z * Ld.z;
        sp_vec3 R = v3(2 * ndl * n.x - Ld.x, 2 * ndl * n.y - Ld.y, 2 * ndl * n.z - Ld.z);
        double rv = R.x * v.x + R.y * v.y + R.z * v.z;
        double I = 0.1 + 0.9 * (0.6 * ndl + (rv > 0 ? 0.8 * pow(rv, 30) : 0));
        CHECK_NEAR(sp_aniso_amplitude(&a, x), pow(I, 0.65) * sqrt(10 * 0.1), 1e-13);
    }
}

TEST(constant_and_interpolant)
{
    /* no specular light: the amplitude does not depend on x */
    sp_material m = {0.2, 0.7, 0.0, 20, {1, 1, 1}};
    sp_light l = {SP_LIGHT_DIRECTIONAL, {0, 0, 1}, 1};
    sp_shade_lights L = {1.0, 1, &l};
    sp_aniso_point a = {v3(0, 0, -30), v3(0, 0, 1), sp_shade_phong(), &m, &L, 1, 0.1};
    double knots[SP_ANISO_MAX_KNOTS];
    sp_aniso_fit fit;
    CHECK(sp_aniso_knots(&a, -4, 5, 1e-3, 64, knots, &fit) == SP_OK);
    CHECK(fit.nknots == 1);
    CHECK_NEAR(knots[0], sqrt(0.9), 1e-15);
    /* the interpolant (the engine's C1 cubic, docs/fringe.md): through the
     * knots, exact for quadratics, a straight line for two knots, a
     * continuous slope at the knots */
    const double k[5] = {1, 3, 2, 6, 4};
    for (int i = 0; i < 5; i++)
        CHECK_NEAR(sp_aniso_knot_value(k, 5, 0, 2, 0.5 * i), k[i], 1e-14);
    double q[7];
    for (int i = 0; i < 7; i++) {
        double x = -1 + 0.5 * i;
        q[i] = 1 + 2 * x - 0.3 * x * x;
    }
    for (double x = -1; x <= 2; x += 0.0371)
        CHECK_NEAR(sp_aniso_knot_value(q, 7, -1, 2, x), 1 + 2 * x - 0.3 * x * x, 1e-13);
    const double two[2] = {1, 4};
    CHECK_NEAR(sp_aniso_knot_value(two, 2, 0, 3, 1), 2, 1e-15);
    for (int i = 1; i < 4; i++) {
        double x = 0.5 * i, e = 1e-7;
        double left = (sp_aniso_knot_value(k, 5, 0, 2, x) - sp_aniso_knot_value(k, 5, 0, 2, x - e)) / e;
        double right = (sp_aniso_knot_value(k, 5, 0, 2, x + e) - sp_aniso_knot_value(k, 5, 0, 2, x)) / e;
        CHECK_NEAR(left, right, 1e-5);
    }
    /* malformed calls */
    CHECK(sp_aniso_knots(&a, 5, -4, 1e-3, 64, knots, &fit) == SP_ERR_INVALID);
    CHECK(sp_aniso_knots(&a, -4, 5, 1e-3, 1, knots, &fit) == SP_ERR_INVALID);
    CHECK(sp_aniso_knots(&a, -4, 5, 1e-3, SP_ANISO_MAX_KNOTS + 1, knots, &fit) ==
          SP_ERR_INVALID);
    a.model = NULL;
    CHECK(sp_aniso_knots(&a, -4, 5, 1e-3, 64, knots, &fit) == SP_ERR_INVALID);
}

/* A knot budget too small for the lobe: capped, and said so. */
TEST(capped)
{
    sp_material m = {0.0, 0.1, 1.0, 5000, {1, 1, 1}};
    sp_light l = {SP_LIGHT_DIRECTIONAL, {0, 0, 1}, 1};
    sp_shade_lights L = {0.0, 1, &l};
    sp_aniso_point a = {v3(0, 0, -30), v3(0, 0, 1), sp_shade_phong(), &m, &L, 1, 0.1};
    double knots[16];
    sp_aniso_fit fit;
    CHECK(sp_aniso_knots(&a, -5, 5, 1e-3, 16, knots, &fit) == SP_OK);
    CHECK(fit.nknots == 16 && fit.capped == 1);
    double big[SP_ANISO_MAX_KNOTS];
    CHECK(sp_aniso_knots(&a, -5, 5, 1e-3, SP_ANISO_MAX_KNOTS, big, &fit) == SP_OK);
    CHECK(fit.capped == 0 && fit.nknots > 16);
}

/* Closed surfaces: one emitter with knots, the dense regions kept.  Open
 * ones: one emitter per side seen, regions split where the plane meets the
 * hologram line, each side shaded with its own normal. */
TEST(emitters)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    sp_display_preset(&ctx, &d, "mark1");
    sp_material m = {0.1, 0.6, 0.8, 40, {1, 1, 1}};
    sp_light l = {SP_LIGHT_DIRECTIONAL, {0, 0, 1}, 1};
    sp_shade_lights L = {1.0, 1, &l};
    /* a face tilted about y: its plane meets the line at x = qx + nz qz / nx */
    sp_vec3 n = unit(v3(0.3, 0, 1));
    sp_aniso_point a = {v3(0, 0, -2), n, sp_shade_phong(), &m, &L, 1, 0.1};
    sp_emitter e = sp_emitter_make(0, -2, 1, 0.5);
    e.y = 0;
    sp_pointset ps;
    sp_pointset_init(&ps, 1);
    int added = 0;
    CHECK(sp_aniso_emit(&d, &a, 0, &e, &ps, 0, &added, NULL) == SP_OK);
    CHECK(added == 1 && ps.lines[0].count == 1);
    const sp_emitter *c = &ps.lines[0].pts[0];
    CHECK(c->amp.kind == SP_AMP_KNOTS && c->amp.nknots >= 3 && c->nregions == -1);
    CHECK(c->phase == 0.5);
    sp_aniso_stats st;
    memset(&st, 0, sizeof st);
    CHECK(sp_aniso_emit(&d, &a, 1, &e, &ps, 0, &added, &st) == SP_OK);
    CHECK(added == 2 && ps.lines[0].count == 3 && st.points == 2);
    const sp_emitter *f = &ps.lines[0].pts[1], *b = &ps.lines[0].pts[2];
    double cut = 0 + n.z * -2 / n.x;
    CHECK(f->nregions == 1 && b->nregions == 1);
    CHECK_NEAR(f->regions[0].start, cut, 1e-12);
    CHECK_NEAR(b->regions[0].end, cut, 1e-12);
    CHECK(f->nz > 0 && b->nz < 0);
    /* the back side is lit by a light behind it: ambient only */
    double lo, hi;
    sp_emitter_range(&d, b, &lo, &hi);
    CHECK(b->amp.kind == SP_AMP_CONSTANT);
    CHECK_NEAR(b->amplitude, sqrt(0.1), 1e-12);
    sp_pointset_free(&ps);
}

int main(void)
{
    RUN(knots_vs_per_sample_mark1);
    RUN(knots_vs_per_sample_mark2_seed);
    RUN(view_direction_and_amplitude);
    RUN(constant_and_interpolant);
    RUN(capped);
    RUN(emitters);
    return sp_test_summary();
}
