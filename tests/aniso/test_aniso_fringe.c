/*
 * test_aniso_fringe.c -- anisotropic points through the pipeline:
 *   - the fringe engine applies the knots: the amplitude read back from the
 *     fringe of one anisotropic point (the closed form of a unit point
 *     divided out) matches the shading evaluated per sample within the
 *     1e-3 tolerance (reference backend), and the fast backend agrees;
 *   - a scene's anisotropic points survive a point file (sp_hiro_write,
 *     sp_hiro_read): every field and knot exactly, and the fringe bit for
 *     bit;
 *   - a `table` profile equal to phong's gives the same amplitudes as
 *     `phong`, point for point and sample for sample;
 *   - an open anisotropic surface gives one emitter per side seen, with
 *     complementary regions and opposite normals; a closed one one emitter.
 */
#include "aniso/aniso_util.h"
#include "fringe/fringe_test_util.h"

static sp_context ctx;

static sp_display small_display(int samples)
{
    sp_display d;
    sp_display_preset(&ctx, &d, "mark1");
    d.samples = samples;
    d.scanplanes = 4;
    d.falloff = SP_FALLOFF_INVERSE_R;
    d.intensity = SP_INTENSITY_BIPOLAR;
    return d;
}

TEST(engine_reads_back_the_shading)
{
    sp_display d = small_display(16384);
    unsigned long long s = 31;
    double worst = 0, worst_fast = 0;
    int knotted = 0;
    static double out[16384], fast[16384];
    for (int t = 0; t < 40; t++) {
        scene_case c;
        random_case(&s, t, &c);
        c.a.p.x = 6 * sp_test_rand(&s) - 3; /* its range on the 16 mm line */
        c.a.p.z = -5 - 40 * sp_test_rand(&s);
        sp_emitter e = sp_emitter_make(c.a.p.x, c.a.p.z, 1, 6 * sp_test_rand(&s));
        sp_pointset ps;
        sp_pointset_init(&ps, 1);
        int added = 0;
        CHECK(sp_aniso_emit(&d, &c.a, 0, &e, &ps, 0, &added, NULL) == SP_OK && added == 1);
        const sp_emitter *p = &ps.lines[0].pts[0];
        knotted += p->amp.kind == SP_AMP_KNOTS;
        CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, out) == SP_OK);
        CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_FAST, fast) == SP_OK);
        double lo, hi, err = 0, peak = 0, diff = 0, norm = 0;
        sp_emitter_range(&d, p, &lo, &hi);
        for (int i = 0; i < d.samples; i++) {
            double x = ft_x(&d, i), want = sp_aniso_amplitude(&c.a, x);
            double unit_fringe = 2 * creal(ft_u(&d, p->x, p->z, 1.0, p->phase, x));
            diff = fmax(diff, fabs(fast[i] - out[i]));
            norm = fmax(norm, fabs(out[i]));
            if (x < lo || x > hi || fabs(unit_fringe) < 0.3 * 2 / hypot(x - p->x, p->z))
                continue;
            err = fmax(err, fabs(out[i] / unit_fringe - want));
            peak = fmax(peak, want);
        }
        worst = fmax(worst, peak > 0 ? err / peak : 0);
        worst_fast = fmax(worst_fast, norm > 0 ? diff / norm : 0);
        sp_pointset_free(&ps);
    }
    printf("  %d of 40 knotted; read back within %.3g of the peak; fast vs reference %.3g\n",
           knotted, worst, worst_fast);
    CHECK(knotted >= 20);
    CHECK_MSG(worst <= SP_ANISO_TOLERANCE, "read-back error %.3g", worst);
    CHECK_MSG(worst_fast <= 1e-4, "fast vs reference %.3g", worst_fast);
}

static const char *sphere_yaml =
    "display: {preset: mark1, samples: 8192, scanplanes: 8, scanplane_spacing_mm: 0.5}\n"
    "lights:\n"
    "  - ambient: 0.2\n"
    "  - point: {position: [-30, 10, 40], intensity: 0.9}\n"
    "  - directional: {direction: [1, 0.3, 1], intensity: 0.3}\n"
    "objects:\n"
    "  - name: ball\n"
    "    model: {shape: sphere, radius: 2.5, segments: 24, rings: 12}\n"
    "    transform: [{translate: [0.5, 0, -20]}]\n"
    "    material: %s\n"
    "    representation: anisotropic\n"
    "    surface: {density_per_mm: 8, gamma: 1.2}\n";

static int sphere_points(const char *material, sp_pointset *ps, sp_scene *sc)
{
    size_t size = strlen(sphere_yaml) + strlen(material) + 1;
    char *yaml = malloc(size);
    snprintf(yaml, size, sphere_yaml, material);
    int bad = du_scene("aniso_sphere", yaml, sc);
    free(yaml);
    CHECK(bad == 0);
    if (bad)
        return -1;
    sp_occlude_stats st;
    if (sp_occlude_scene(&ctx, sc, NULL, 0, NULL, ps, &st)) {
        fprintf(stderr, "%s\n", ctx.error);
        sp_scene_free(sc);
        return -1;
    }
    CHECK(st.points_aniso == st.points_dense && st.points_aniso > 100);
    CHECK(st.aniso_knotted > 20 && st.aniso_knots >= 5 * st.aniso_knotted);
    return 0;
}

static int same_emitter(const sp_emitter *a, const sp_emitter *b)
{
    if (a->x != b->x || a->z != b->z || a->phase != b->phase || a->amp.kind != b->amp.kind ||
        a->nregions != b->nregions)
        return 0;
    if (a->amp.kind == SP_AMP_KNOTS) {
        if (a->amp.nknots != b->amp.nknots)
            return 0;
        for (int k = 0; k < a->amp.nknots; k++)
            if (a->amp.knots[k] != b->amp.knots[k])
                return 0;
    } else if (a->amplitude != b->amplitude) {
        return 0;
    }
    for (int r = 0; r < a->nregions; r++)
        if (a->regions[r].start != b->regions[r].start || a->regions[r].end != b->regions[r].end)
            return 0;
    return 1;
}

TEST(point_file_round_trip)
{
    sp_pointset ps, back;
    sp_scene sc;
    if (sphere_points("{ambient: 0.3, diffuse: 0.5, specular: 0.9, shininess: 40}", &ps, &sc))
        return;
    const sp_display *d = &sc.display;
    char path[1024];
    sp_test_path(path, sizeof path, "SP_BINARY_DIR", "aniso_round_trip.hiro");
    CHECK(sp_hiro_write(&ctx, path, &ps, 0) == SP_OK);
    CHECK(sp_hiro_write(&ctx, path, &ps, 1) == SP_ERR_INVALID); /* the seed's format has no knots */
    CHECK(sp_hiro_read(&ctx, path, &back) == SP_OK);
    size_t n = 0, same = 0, knotted = 0;
    for (int j = 0; j < ps.nlines && j < back.nlines; j++)
        for (int i = 0; i < ps.lines[j].count && i < back.lines[j].count; i++) {
            n++;
            same += same_emitter(&ps.lines[j].pts[i], &back.lines[j].pts[i]);
            knotted += ps.lines[j].pts[i].amp.kind == SP_AMP_KNOTS;
        }
    CHECK(n == sp_pointset_count(&ps) && n == sp_pointset_count(&back));
    CHECK_MSG(same == n, "%zu of %zu emitters differ", n - same, n);
    CHECK(knotted > 20);
    size_t size = (size_t)d->scanplanes * d->samples;
    float *f0 = malloc(size * sizeof *f0), *f1 = malloc(size * sizeof *f1);
    CHECK(sp_fringe_frame(&ctx, d, &ps, f0) == SP_OK && sp_fringe_frame(&ctx, d, &back, f1) == SP_OK);
    CHECK(memcmp(f0, f1, size * sizeof *f0) == 0);
    double energy = 0;
    for (size_t i = 0; i < size; i++)
        energy += fabs(f0[i]);
    CHECK(energy > 0);
    free(f0);
    free(f1);
    sp_pointset_free(&ps);
    sp_pointset_free(&back);
    sp_scene_free(&sc);
}

/* Largest |a_1(x) - a_2(x)| over the samples of matching emitters, relative
 * to the largest amplitude. */
static double amplitude_difference(const sp_display *d, const sp_pointset *p1,
                                   const sp_pointset *p2, int *matched)
{
    double worst = 0, peak = 0;
    *matched = 1;
    for (int j = 0; j < p1->nlines; j++) {
        if (p1->lines[j].count != p2->lines[j].count) {
            *matched = 0;
            return HUGE_VAL;
        }
        for (int i = 0; i < p1->lines[j].count; i++) {
            const sp_emitter *a = &p1->lines[j].pts[i], *b = &p2->lines[j].pts[i];
            double lo, hi;
            if (a->x != b->x || a->z != b->z)
                *matched = 0;
            if (!sp_emitter_range(d, a, &lo, &hi))
                continue;
            for (double x = lo; x <= hi; x += 0.01) {
                double va = a->amp.kind == SP_AMP_KNOTS
                                ? sp_aniso_knot_value(a->amp.knots, a->amp.nknots, lo, hi, x)
                                : a->amplitude;
                double vb = b->amp.kind == SP_AMP_KNOTS
                                ? sp_aniso_knot_value(b->amp.knots, b->amp.nknots, lo, hi, x)
                                : b->amplitude;
                worst = fmax(worst, fabs(va - vb));
                peak = fmax(peak, va);
            }
        }
    }
    return peak > 0 ? worst / peak : worst;
}

TEST(table_equal_to_phong_in_a_scene)
{
    const double n = 30;
    char table[40000];
    int len = snprintf(table, sizeof table,
                       "{ambient: 0.3, diffuse: 0.5, specular: 0.9, shininess: 77, model: table, "
                       "profile: [");
    for (double deg = 0; deg <= 180; deg += 0.5)
        len += snprintf(table + len, sizeof table - len, "%s[%g, %.17g]", deg > 0 ? ", " : "",
                        deg, deg < 90 ? pow(cos(deg * M_PI / 180), n) : 0.0);
    snprintf(table + len, sizeof table - len, "]}");
    sp_pointset pp, pt;
    sp_scene sp, st;
    if (sphere_points("{ambient: 0.3, diffuse: 0.5, specular: 0.9, shininess: 30}", &pp, &sp))
        return;
    if (sphere_points(table, &pt, &st)) {
        sp_pointset_free(&pp);
        sp_scene_free(&sp);
        return;
    }
    int matched;
    double diff = amplitude_difference(&sp.display, &pp, &pt, &matched);
    CHECK(matched);
    /* each within 1e-3 of its shading, the table within ~1e-4 of phong */
    CHECK_MSG(diff <= 2.5e-3, "table vs phong: %.3g", diff);
    printf("  table vs phong amplitudes: largest difference %.3g of the peak\n", diff);
    /* and a different lobe does differ: blinn_phong with the same n */
    sp_pointset pb;
    sp_scene sb;
    if (!sphere_points("{ambient: 0.3, diffuse: 0.5, specular: 0.9, shininess: 30, "
                       "model: blinn_phong}",
                       &pb, &sb)) {
        CHECK(amplitude_difference(&sp.display, &pp, &pb, &matched) > 0.05);
        sp_pointset_free(&pb);
        sp_scene_free(&sb);
    }
    sp_pointset_free(&pp);
    sp_pointset_free(&pt);
    sp_scene_free(&sp);
    sp_scene_free(&st);
}

TEST(open_surface_gives_both_sides)
{
    /* a plate turned 70 degrees about y: its plane meets the hologram line
     * inside the hologram, so each point is seen from both sides */
    const char *yaml =
        "display: {preset: mark1, samples: 8192, scanplanes: 4}\n"
        "lights: [{ambient: 0.2}, {directional: {direction: [0.3, 0.2, 1], intensity: 0.8}}]\n"
        "objects:\n"
        "  - model: {shape: plate, size: [2, 2]}\n"
        "    transform: [{rotate: {axis: y, deg: 70}}, {translate: [0, 0, -6]}]\n"
        "    material: {ambient: 1, diffuse: 0.6, specular: 0.8, shininess: 20}\n"
        "    representation: anisotropic\n"
        "    surface: {backface_cull: false, density_per_mm: 5}\n";
    sp_scene sc;
    if (du_scene("aniso_open", yaml, &sc))
        return;
    sp_pointset ps;
    sp_occlude_stats st;
    CHECK(sp_occlude_scene(&ctx, &sc, NULL, 0, NULL, &ps, &st) == SP_OK);
    int pairs = 0, lonely = 0;
    for (int j = 0; j < ps.nlines; j++) {
        const sp_line *l = &ps.lines[j];
        for (int i = 0; i < l->count; i++) {
            const sp_emitter *a = &l->pts[i];
            const sp_emitter *b = i + 1 < l->count ? &l->pts[i + 1] : NULL;
            if (b && a->x == b->x && a->z == b->z && a->phase == b->phase) {
                pairs++;
                CHECK(a->nregions == 1 && b->nregions == 1);
                CHECK(a->regions[0].end == b->regions[0].start ||
                      a->regions[0].start == b->regions[0].end);
                CHECK_NEAR(a->nx, -b->nx, 1e-15);
                CHECK_NEAR(a->nz, -b->nz, 1e-15);
                i++;
            } else {
                lonely++;
            }
        }
    }
    CHECK_MSG(pairs > 10 && lonely == 0, "%d pairs, %d single", pairs, lonely);
    CHECK(st.points_aniso == st.points_dense && st.points_aniso == (size_t)(2 * pairs));
    sp_pointset_free(&ps);
    sp_scene_free(&sc);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(engine_reads_back_the_shading);
    RUN(point_file_round_trip);
    RUN(table_equal_to_phong_in_a_scene);
    RUN(open_surface_gives_both_sides);
    return sp_test_summary();
}
