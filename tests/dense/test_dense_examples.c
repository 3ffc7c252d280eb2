/*
 * test_dense_examples.c -- the dense examples load, hold dense objects, and
 * the loader's point estimate (sp_scene_dense_estimate, the cap's check)
 * agrees with the exact count from the contours (sp_dense_plan_count)
 * within the rounding of each contour to a whole number of points.
 */
#include "dense/dense_util.h"

static const char *const examples[] = {
    "bunny_dense.yaml",       "champagne_glass.yaml",     "torus.yaml",
    "tori.yaml",              "density_test.yaml",        "density/density_1.25.yaml",
    "density/density_2.5.yaml", "density/density_5.yaml", "density/density_10.yaml",
    "density/density_20.yaml", "density/density_40.yaml", "density/density_80.yaml",
    "density/density_160.yaml", "density/density_320.yaml",
    "density/density_320_random.yaml"};

TEST(examples_estimate_exact)
{
    sp_context ctx;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    for (size_t e = 0; e < sizeof examples / sizeof examples[0]; e++) {
        char path[1024], rel[256];
        snprintf(rel, sizeof rel, "examples/%s", examples[e]);
        sp_test_path(path, sizeof path, "SP_SOURCE_DIR", rel);
        FILE *probe = fopen("/usr/share/glmark2/models/bunny.obj", "rb");
        if (!probe && strstr(examples[e], "bunny")) {
            printf("  skip %s: glmark2-data is not installed\n", examples[e]);
            continue;
        }
        if (probe)
            fclose(probe);
        sp_scene sc;
        sp_status s = sp_scene_load(&ctx, path, &sc);
        CHECK_MSG(s == SP_OK, "%s: %s", examples[e], ctx.error);
        if (s)
            continue;
        const sp_display *d = &sc.display;
        sp_mesh *m = du_meshes(&sc, 0);
        sp_occlude_opts o;
        sp_occlude_opts_default(&o);
        sp_maskset ms;
        CHECK(sp_slice_masks(&ctx, d, m, sc.nobjects, &o, &ms) == SP_OK);
        sp_dense_object obj[16];
        int nd = 0, base = 0;
        double est = 0;
        for (int i = 0; i < sc.nobjects; base += m[i].npolys, i++)
            if (sc.objects[i].representation == SP_REPR_DENSE && nd < 16) {
                obj[nd++] = sp_dense_object_of(&sc, i, base, &m[i]);
                est += sp_scene_dense_estimate(&sc, d, i, 0);
            }
        CHECK_MSG(nd == sc.nobjects, "%s: %d of %d objects dense", examples[e], nd, sc.nobjects);
        sp_dense_plan *plan = NULL;
        CHECK(sp_dense_plan_make(&ctx, d, obj, nd, &ms, &plan) == SP_OK);
        double exact = (double)sp_dense_plan_count(plan);
        /* at most one point per contour either way; contours are few */
        CHECK_MSG(fabs(exact - est) <= 0.01 * est + 2 * d->scanplanes * nd,
                  "%s: estimate %.0f, exact %.0f", examples[e], est, exact);
        CHECK(exact > 500 && exact < SP_DENSE_MAX_POINTS);
        printf("  %-34s %8.0f points (estimate %8.0f)\n", examples[e], exact, est);
        sp_dense_plan_free(plan);
        sp_maskset_free(&ms);
        du_meshes_free(m, sc.nobjects);
        sp_scene_free(&sc);
    }
}

int main(void)
{
    RUN(examples_estimate_exact);
    return sp_test_summary();
}
