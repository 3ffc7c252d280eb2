/*
 * test_aniso_examples.c -- the examples of examples/anisotropic/ load and
 * give what they promise: every object anisotropic, knotted points in a
 * band of scanplanes through the object's middle (sp_occlude_opts band),
 * and the three-line point file holds the seed's three lines (64
 * scanplanes, outer lines constant 0.5 and 1, the middle one 5 knots from
 * 0.5 to 1).
 */
#include "aniso/aniso_util.h"

static sp_context ctx;

static const char *const scenes[] = {"torus.yaml", "sphere.yaml", "bunny.yaml"};

TEST(scenes_give_knotted_points)
{
    for (size_t e = 0; e < sizeof scenes / sizeof scenes[0]; e++) {
        char path[1024], rel[256];
        snprintf(rel, sizeof rel, "examples/anisotropic/%s", scenes[e]);
        sp_test_path(path, sizeof path, "SP_SOURCE_DIR", rel);
        FILE *probe = fopen("/usr/share/glmark2/models/bunny.obj", "rb");
        if (!probe && strstr(scenes[e], "bunny")) {
            printf("  skip %s: glmark2-data is not installed\n", scenes[e]);
            continue;
        }
        if (probe)
            fclose(probe);
        sp_scene sc;
        sp_status s = sp_scene_load(&ctx, path, &sc);
        CHECK_MSG(s == SP_OK, "%s: %s", scenes[e], ctx.error);
        if (s)
            continue;
        for (int i = 0; i < sc.nobjects; i++)
            CHECK(sc.objects[i].representation == SP_REPR_ANISOTROPIC);
        sp_occlude_opts o;
        sp_occlude_opts_default(&o);
        o.scanplane_first = sc.display.scanplanes / 2 - 4;
        o.scanplane_count = 8;
        sp_pointset ps;
        sp_occlude_stats st;
        CHECK_MSG(sp_occlude_scene(&ctx, &sc, NULL, 0, &o, &ps, &st) == SP_OK, "%s: %s",
                  scenes[e], ctx.error);
        printf("  %-12s 8 middle scanplanes: %zu anisotropic points, %zu knotted (%.1f knots "
               "each)\n",
               scenes[e], st.points_aniso, st.aniso_knotted,
               st.aniso_knotted ? (double)st.aniso_knots / st.aniso_knotted : 0.0);
        CHECK(st.points_aniso > 500 && st.aniso_knotted > st.points_aniso / 10);
        sp_pointset_free(&ps);
        sp_scene_free(&sc);
    }
}

TEST(three_line_point_file)
{
    char path[1024];
    sp_test_path(path, sizeof path, "SP_SOURCE_DIR", "examples/anisotropic/three_lines.hiro");
    sp_pointset ps;
    CHECK_MSG(sp_hiro_read(&ctx, path, &ps) == SP_OK, "%s", ctx.error);
    CHECK(ps.nlines == 64);
    for (int j = 0; j < ps.nlines; j++) {
        const sp_line *l = &ps.lines[j];
        CHECK(l->count == 3);
        if (l->count != 3)
            continue;
        CHECK(l->pts[0].x == -3 && l->pts[1].x == 0 && l->pts[2].x == 3);
        CHECK(l->pts[0].z == -20 && l->pts[1].z == -20 && l->pts[2].z == -20);
        CHECK(l->pts[0].amp.kind == SP_AMP_CONSTANT && l->pts[0].amplitude == 0.5);
        CHECK(l->pts[2].amp.kind == SP_AMP_CONSTANT && l->pts[2].amplitude == 1.0);
        const sp_emitter *m = &l->pts[1];
        CHECK(m->amp.kind == SP_AMP_KNOTS && m->amp.nknots == 5);
        if (m->amp.kind == SP_AMP_KNOTS && m->amp.nknots == 5)
            for (int k = 0; k < 5; k++)
                CHECK(fabs(m->amp.knots[k] - (0.5 + 0.125 * k)) < 1e-15);
    }
    sp_pointset_free(&ps);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(scenes_give_knotted_points);
    RUN(three_line_point_file);
    return sp_test_summary();
}
