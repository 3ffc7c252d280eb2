/*
 * test_facet_scene_full.c -- microfacet surfaces in scenes (full tier): a
 * rough plate's reflected lobe in the viewer (energy in a 3 mm pupil 600 mm
 * away against its position, sp_view_render) widens as the facets' angle
 * spread grows: 0.25, 1 and 3 degrees (Gaussian).  Expected rms widths
 * about 2 sigma 630 mm: 5.5, 22, 66 mm (the last cut by the +-90 mm span).
 */
#include "facet_plate_util.h"

enum { NEYE = 49 }; /* eyes every 3.75 mm from -90 to 90 */

TEST(rough_lobe_widens_with_the_angle_spread)
{
    static const char *const angles[] = {"{gaussian_deg: 0.25}", "{gaussian_deg: 1}",
                                         "{gaussian_deg: 3}"};
    double widths[3];
    for (int a = 0; a < 3; a++) {
        double x[NEYE], en[NEYE], c;
        free(lobe(angles[a], x, en, NEYE));
        widths[a] = lobe_width(x, en, NEYE, &c);
        printf("angle %s: lobe centre %.1f mm, rms width %.1f mm\n", angles[a], c, widths[a]);
    }
    /* a facet tilted by a reflects by 2a: rms width ~ 2 sigma (630 mm) */
    double expect0 = 2 * 0.25 * M_PI / 180 * 630;
    CHECK_MSG(fabs(widths[0] - expect0) < 0.3 * expect0, "%.2f vs %.2f", widths[0], expect0);
    CHECK(widths[1] > 1.5 * widths[0]);
    CHECK(widths[2] > 1.5 * widths[1]);
}

int main(void)
{
    sp_context_init(&ctx_);
    ctx_.quiet = 1;
    RUN(rough_lobe_widens_with_the_angle_spread);
    return sp_test_summary();
}
