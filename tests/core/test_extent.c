/* test_extent.c -- run-extent insertion (the seed's four cases) and the
 * complement, checked against a brute-force boolean occupancy grid. */
#include "harness.h"
#include "scanplane.h"

#define GRID 2000 /* cells over [0, 100) mm */

static int list_is_minimal(const sp_extent_list *l, double tol)
{
    for (int i = 0; i < l->count; i++) {
        if (l->v[i].start > l->v[i].end)
            return 0;
        if (i > 0 && !(l->v[i].start > l->v[i - 1].end + tol))
            return 0;
    }
    return 1;
}

static int covered(const sp_extent_list *l, double x)
{
    for (int i = 0; i < l->count; i++)
        if (x >= l->v[i].start && x <= l->v[i].end)
            return 1;
    return 0;
}

TEST(four_cases)
{
    sp_extent_list l;
    sp_extents_init(&l);
    sp_extents_insert(&l, 10, 20, 0);
    sp_extents_insert(&l, 40, 50, 0);
    sp_extents_insert(&l, 70, 80, 0);
    CHECK(l.count == 3);
    sp_extents_insert(&l, 25, 30, 0); /* 1: disjoint, sorted position */
    CHECK(l.count == 4 && l.v[1].start == 25);
    sp_extents_insert(&l, 22, 35, 0); /* 2: straddles [25,30] */
    CHECK(l.count == 4 && l.v[1].start == 22 && l.v[1].end == 35);
    sp_extents_insert(&l, 45, 75, 0); /* 3: links [40,50] and [70,80] */
    CHECK(l.count == 3 && l.v[2].start == 40 && l.v[2].end == 80);
    sp_extents_insert(&l, 5, 15, 0);  /* 4: overlaps one end */
    CHECK(l.count == 3 && l.v[0].start == 5 && l.v[0].end == 20);
    sp_extents_insert(&l, 35.0005, 39.9995, 0.001); /* touching within tol */
    CHECK(l.count == 2 && l.v[1].start == 22 && l.v[1].end == 80);
    sp_extents_insert(&l, 90, 85, 0); /* reversed input is swapped */
    CHECK(l.count == 3 && l.v[2].start == 85 && l.v[2].end == 90);
    sp_extents_free(&l);
}

TEST(random_unions_match_grid)
{
    unsigned long long seed = 12345;
    for (int trial = 0; trial < 200; trial++) {
        sp_extent_list l, c;
        sp_extents_init(&l);
        sp_extents_init(&c);
        static unsigned char grid[GRID];
        memset(grid, 0, sizeof grid);
        int n = 1 + (int)(sp_test_rand(&seed) * 30);
        for (int k = 0; k < n; k++) {
            double a = sp_test_rand(&seed) * 100, w = sp_test_rand(&seed) * 15;
            sp_extents_insert(&l, a, a + w, 0);
            for (int g = 0; g < GRID; g++) {
                double x = (g + 0.5) * 100.0 / GRID;
                if (x >= a && x <= a + w)
                    grid[g] = 1;
            }
        }
        CHECK(list_is_minimal(&l, 0));
        sp_extents_complement(&l, 0, 100, &c);
        int bad = 0;
        for (int g = 0; g < GRID; g++) {
            double x = (g + 0.5) * 100.0 / GRID;
            if (covered(&l, x) != grid[g])
                bad++;
            /* the complement holds exactly the uncovered cells (interior) */
            if (!grid[g] && !covered(&c, x))
                bad++;
        }
        CHECK_MSG(bad == 0, "trial %d: %d cells disagree", trial, bad);
        sp_extents_free(&l);
        sp_extents_free(&c);
    }
}

TEST(complement_and_covers)
{
    sp_extent_list l, c;
    sp_extents_init(&l);
    sp_extents_init(&c);
    sp_extents_complement(&l, -5, 5, &c);
    CHECK(c.count == 1 && c.v[0].start == -5 && c.v[0].end == 5);
    sp_extents_insert(&l, -10, -2, 0);
    sp_extents_insert(&l, 1, 3, 0);
    sp_extents_complement(&l, -5, 5, &c);
    CHECK(c.count == 2);
    CHECK(c.v[0].start == -2 && c.v[0].end == 1);
    CHECK(c.v[1].start == 3 && c.v[1].end == 5);
    CHECK(!sp_extents_covers(&l, -5, 5, 0));
    sp_extents_insert(&l, -3, 8, 0);
    CHECK(sp_extents_covers(&l, -5, 5, 0));
    sp_extents_complement(&l, -5, 5, &c);
    CHECK(c.count == 0);
    sp_extents_free(&l);
    sp_extents_free(&c);
}

TEST(pointset_owns_regions)
{
    sp_pointset ps;
    CHECK(sp_pointset_init(&ps, 2) == SP_OK);
    sp_extent r[2] = {{-1, 0}, {0.5, 2}};
    sp_emitter e = sp_emitter_make(1, -10, 1, 0);
    e.nregions = 2;
    e.regions = r;
    CHECK(sp_pointset_add(&ps, 5, &e) == SP_OK); /* grows the line count */
    r[0].start = 99; /* the set holds its own copy */
    CHECK(ps.nlines == 6 && ps.lines[5].count == 1);
    CHECK(ps.lines[5].pts[0].regions[0].start == -1);
    CHECK(sp_pointset_count(&ps) == 1);
    sp_pointset_free(&ps);
    sp_pointset_free(&ps); /* a freed set is zeroed: freeing again is safe */
}

TEST(emitter_range_is_clipped_nyquist)
{
    sp_display d;
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d.reference_angle_deg = 0.0;
    sp_emitter e = sp_emitter_make(2.0, -10.0, 1, 0);
    double lo, hi, a, b, h0, h1;
    CHECK(sp_emitter_range(&d, &e, &lo, &hi));
    sp_nyquist_interval(&d, 2.0, -10.0, &a, &b);
    sp_display_extent(&d, &h0, &h1);
    CHECK_NEAR(lo, fmax(a, h0), 0);
    CHECK_NEAR(hi, fmin(b, h1), 0);
    /* half-width |z| tan(asin(lambda / 2p)) for theta = 0 */
    double s = 632.8e-6 / 0.002;
    CHECK_NEAR(b - 2.0, 10.0 * s / sqrt(1 - s * s), 1e-12);
    e.x = 200.0; /* far off to the side: misses the hologram */
    CHECK(!sp_emitter_range(&d, &e, &lo, &hi));
    e.x = 0;
    e.z = 1.0; /* in front of the hologram */
    CHECK(!sp_emitter_range(&d, &e, &lo, &hi));
}

int main(void)
{
    RUN(four_cases);
    RUN(random_unions_match_grid);
    RUN(complement_and_covers);
    RUN(pointset_owns_regions);
    RUN(emitter_range_is_clipped_nyquist);
    return sp_test_summary();
}
