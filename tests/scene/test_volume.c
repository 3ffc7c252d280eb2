/* test_volume.c -- the imaged volume (scene.h, docs/scene.md): the closed
 * form of sp_volume_locate against a brute-force search over hologram
 * positions that uses only the definitions (the local fringe frequency and
 * the straight ray to the eye), the order of the outside reasons, and the
 * per-object report (scanplanes spanned, shares of points) against hand
 * computations. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

/* Brute force: is there a sample position h of the window (fine grid)
 * where (i) the fringe frequency f = ((h - x)/r - sin theta)/lambda of the
 * point obeys the band and (ii) the ray from the point through h lands
 * inside the view zone at the viewer distance?  The view zone from its
 * definition: the band's direction sines from the hologram centre. */
static int brute_inside(const sp_display *d, double x, double z)
{
    double lam = sp_display_lambda_mm(d), fn = 1.0 / (2.0 * d->pitch_mm);
    double st = sin(d->reference_angle_deg * M_PI / 180.0);
    double f_lo = d->nyquist == SP_NYQUIST_SINGLE_SIDEBAND ? 0.0 : -fn, f_hi = fn;
    double s_lo = st + lam * f_lo, s_hi = st + lam * f_hi;
    s_lo = fmax(s_lo, -0.99);
    s_hi = fmin(s_hi, 0.99);
    double D = d->viewer_distance_mm;
    double e_lo = D * s_lo / sqrt(1 - s_lo * s_lo), e_hi = D * s_hi / sqrt(1 - s_hi * s_hi);
    double w = 0.5 * d->samples * d->pitch_mm;
    for (int k = 0; k <= 8000; k++) {
        double h = -w + 2 * w * k / 8000.0;
        double r = sqrt((h - x) * (h - x) + z * z);
        double f = ((h - x) / r - st) / lam;
        double xe = h + (h - x) * D / (-z);
        if (f >= f_lo && f <= f_hi && xe >= e_lo && xe <= e_hi)
            return 1;
    }
    return 0;
}

static void compare_display(sp_display *d, const char *what)
{
    sp_volume v;
    sp_volume_make(d, -HUGE_VAL, 0, -HUGE_VAL, HUGE_VAL, &v);
    unsigned long long seed = 3;
    int agree = 0, n = 0, inside = 0, near = 0;
    for (int i = 0; i < 1500; i++) {
        double x = (sp_test_rand(&seed) - 0.5) * 200, z = -1 - sp_test_rand(&seed) * 150;
        sp_volume_where w = sp_volume_locate(d, &v, (sp_vec3){x, 0, z}, NULL, NULL);
        int b = brute_inside(d, x, z);
        int same = (w == SP_VOL_INSIDE) == b;
        if (!same) {
            /* the grid may miss a sliver: accept only points within a grid
             * step of the boundary */
            int b2 = brute_inside(d, x + 0.02, z) || brute_inside(d, x - 0.02, z);
            near += b2 != b;
            same = b2 != b;
        }
        agree += same;
        inside += w == SP_VOL_INSIDE;
        if (w != SP_VOL_INSIDE)
            CHECK(w == SP_VOL_LEFT || w == SP_VOL_RIGHT);
        if (w == SP_VOL_LEFT)
            CHECK(x < 0);
        if (w == SP_VOL_RIGHT)
            CHECK(x > 0);
        n++;
    }
    CHECK_MSG(agree == n && inside > n / 10 && inside < n * 9 / 10,
              "%s: %d of %d agree (%d inside, %d at the boundary)", what, agree, n, inside, near);
}

TEST(locate_matches_brute_force)
{
    sp_display d;
    sp_display_default(&d); /* mark1: single sideband, tilted reference */
    compare_display(&d, "mark1");
    CHECK(sp_display_preset(&ctx, &d, "mark1-seed") == SP_OK);
    compare_display(&d, "mark1-seed");
    d.viewer_distance_mm = 300;
    d.reference_angle_deg = 5;
    compare_display(&d, "seed rule, 5 degrees, 300 mm");
}

TEST(reasons_in_order)
{
    sp_display d;
    sp_display_default(&d);
    sp_volume v;
    sp_volume_make(&d, -80, -5, -10, 12, &v);
    double top = 0.5 * d.scanplanes * d.scanplane_spacing_mm;
    CHECK_NEAR(v.y_hi, top, 0);
    struct {
        sp_vec3 p;
        sp_volume_where w;
    } cases[] = {
        {{0, 0, -30}, SP_VOL_INSIDE},
        {{0, 0, -4}, SP_VOL_FRONT},         /* in front of the depth range */
        {{0, 0, 3}, SP_VOL_FRONT},          /* in front of the hologram    */
        {{0, 50, 3}, SP_VOL_FRONT},         /* the first failed condition  */
        {{0, 0, -90}, SP_VOL_DEEP},
        {{0, top, -30}, SP_VOL_ABOVE},      /* half a spacing above the top scanplane */
        {{0, top - 1e-9, -30}, SP_VOL_INSIDE},
        {{0, -top, -30}, SP_VOL_BELOW},
        {{-11, 0, -30}, SP_VOL_LEFT},       /* the stated x range */
        {{13, 0, -30}, SP_VOL_RIGHT},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sp_volume_where w = sp_volume_locate(&d, &v, cases[i].p, NULL, NULL);
        CHECK_MSG(w == cases[i].w, "case %zu: %s, want %s", i, sp_volume_where_text(w),
                  sp_volume_where_text(cases[i].w));
    }
    /* beside the window, seen from the view zone: far to the left at a
     * shallow depth */
    sp_volume_make(&d, -HUGE_VAL, 0, -HUGE_VAL, HUGE_VAL, &v);
    CHECK(sp_volume_locate(&d, &v, (sp_vec3){-60, 0, -10}, NULL, NULL) == SP_VOL_LEFT);
    CHECK(sp_volume_locate(&d, &v, (sp_vec3){60, 0, -10}, NULL, NULL) == SP_VOL_RIGHT);
    double lo, hi;
    CHECK(sp_volume_locate(&d, &v, (sp_vec3){2, 0, -30}, &lo, &hi) == SP_VOL_INSIDE);
    CHECK(lo < hi && lo >= v.window_lo && hi <= v.window_hi);
    CHECK(!strcmp(sp_volume_where_text(SP_VOL_LEFT), "beside the window, to its left"));
}

TEST(report_of_a_plate)
{
    /* a 6 x 41 mm plate facing the viewer at z = -30: taller than the 25.6
     * mm stack.  Its points (docs/scene.md): 4 corners, 102 interior points
     * on each vertical edge (41 mm in ceil(41 / 0.4) = 103 steps) and 14 on
     * each horizontal one (6 mm in 15 steps).  Outside: the corners, the
     * horizontal edges, and on each vertical edge the points with
     * |y| = |-20.5 + 41 k / 103| >= 12.8: k <= 19 or k >= 84, 38 of them. */
    sp_test_write("vol_plate.yaml", "display: {preset: mark1}\nobjects:\n"
                                    "  - model: {shape: plate, size: [6, 41]}\n"
                                    "    transform: [{translate: [0, 0, -30]}]\n");
    sp_scene sc;
    if (sp_scene_load(&ctx, "vol_plate.yaml", &sc) != SP_OK) {
        CHECK_MSG(0, "%s", ctx.error);
        return;
    }
    sp_volume v;
    sp_volume_make(&sc.display, -HUGE_VAL, 0, -HUGE_VAL, HUGE_VAL, &v);
    sp_object_report r;
    CHECK(sp_scene_report(&ctx, &sc, &sc.display, 0, &v, &r) == SP_OK);
    CHECK(r.points == 4 + 2 * 102 + 2 * 14);
    CHECK(r.where[SP_VOL_ABOVE] == 2 + 14 + 2 * 19);
    CHECK(r.where[SP_VOL_BELOW] == 2 + 14 + 2 * 19);
    CHECK(r.where[SP_VOL_INSIDE] == r.points - 2 * (2 + 14 + 2 * 19));
    CHECK(r.npolys == 1 && r.polys_by_size[1] == 1 && r.nverts == 4);
    CHECK_NEAR(r.lo.y, -20.5, 1e-12);
    CHECK_NEAR(r.hi.z, -30, 1e-12);
    /* it spans every scanplane */
    CHECK(r.plane_first == 0 && r.plane_last == sc.display.scanplanes - 1);
    sp_scene_free(&sc);
    /* a cube between y = 1 and 5: rows j with y_j = (31.5 - j) 0.4 within
     * half a spacing: 1 - 0.2 < y_j < 5 + 0.2 -> 18.5 < j < 29.5 */
    sp_test_write("vol_cube.yaml", "display: {preset: mark1}\nobjects:\n"
                                   "  - model: {shape: cube, size: 4}\n"
                                   "    transform: [{translate: [0, 3, -30]}]\n");
    if (sp_scene_load(&ctx, "vol_cube.yaml", &sc) != SP_OK)
        return;
    CHECK(sp_scene_report(&ctx, &sc, &sc.display, 0, &v, &r) == SP_OK);
    CHECK_MSG(r.plane_first == 19 && r.plane_last == 29, "%d..%d", r.plane_first, r.plane_last);
    CHECK(r.where[SP_VOL_INSIDE] == r.points);
    sp_scene_free(&sc);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(locate_matches_brute_force);
    RUN(reasons_in_order);
    RUN(report_of_a_plate);
    return sp_test_summary();
}
