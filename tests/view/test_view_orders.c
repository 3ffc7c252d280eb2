/* test_view_orders.c -- what the view shows besides the virtual image: the
 * zero order of a full-intensity fringe (a plane wave: an eye focused at
 * any finite depth sees a blur of the pupil's own width D) and light aliased
 * by a fringe computed past its Nyquist interval. */
#include "view_test_util.h"

static sp_context ctx;

static double window_energy(const sp_view_image *im, double xa, double xb)
{
    double e, m, sd;
    vt_moments(im, 0, xa, xb, &e, &m, &sd);
    return e;
}

TEST(zero_order_of_full_fringe)
{
    sp_display d;
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d.reference_angle_deg = 0.0;
    d.samples = 8192;
    d.scanplanes = 1;
    d.intensity = SP_INTENSITY_FULL;
    vt_point p = vt_pt(2.5, -30.0, 1.0);
    float *t = calloc((size_t)d.samples, sizeof *t);
    vt_full_line(&d, &p, 1, t);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = -0.7; /* inside the undiffracted beam (|x| < 4.1 mm) */
    o.focus_mm = -30.0;
    sp_view_image im, vo, far;
    CHECK(sp_view_render(&ctx, &d, t, &o, &im) == SP_OK);
    o.virtual_only = 1;
    CHECK(sp_view_render(&ctx, &d, t, &o, &vo) == SP_OK);
    o.virtual_only = 0;
    o.eye_x_mm = 60.0; /* outside it */
    CHECK(sp_view_render(&ctx, &d, t, &o, &far) == SP_OK);
    double D = o.pupil_mm, xc = -0.7, e, m, sd;
    vt_moments(&im, 0, xc - D, xc + D, &e, &m, &sd);
    double total = window_energy(&im, -1e9, 1e9);
    CHECK_MSG(e > 0.9 * total, "zero order holds %g of %g", e, total);
    CHECK_MSG(fabs(sqrt(12.0) * sd - D) < 0.2 * D, "zero-order blur %g, pupil %g",
              sqrt(12.0) * sd, D);
    CHECK_MSG(fabs(m - xc) < 0.05 * D, "zero order centred at %g, eye %g", m, xc);
    double evo = window_energy(&vo, xc - D, xc + D);
    CHECK_MSG(evo < 1e-3 * e, "virtual-only keeps %g of %g", evo, e);
    double efar = window_energy(&far, -1e9, 1e9);
    CHECK_MSG(efar < 1e-2 * total, "eye outside the beam: %g vs %g", efar, total);
    sp_view_image_free(&im);
    sp_view_image_free(&vo);
    sp_view_image_free(&far);
    free(t);
}

/* A point 5 mm behind the line, its fringe summed over the whole line: past
 * |x - x0| = 5 tan(18.4 deg) = 1.66 mm the local frequency exceeds 1/(2
 * pitch) and aliases to f - 1/pitch, sending light to the left.  An eye at
 * x = -100 then sees a ghost besides the point and its twin; with the
 * Nyquist-limited fringe it sees only those two. */
TEST(aliasing_is_shown)
{
    sp_display d;
    sp_display_default(&d);
    d.nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d.reference_angle_deg = 0.0;
    d.samples = 8192;
    d.scanplanes = 1;
    vt_point p = vt_pt(0.0, -5.0, 1.0), q = p;
    q.unclipped = 1;
    float *clip = calloc((size_t)d.samples, sizeof *clip);
    float *alias = calloc((size_t)d.samples, sizeof *alias);
    vt_fringe_line(&d, &p, 1, clip);
    vt_fringe_line(&d, &q, 1, alias);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = -100.0;
    o.focus_mm = -5.0;
    sp_view_image a, b;
    CHECK(sp_view_render(&ctx, &d, clip, &o, &a) == SP_OK);
    CHECK(sp_view_render(&ctx, &d, alias, &o, &b) == SP_OK);
    double twin = vt_project(p.x, -p.z, o.eye_x_mm, 600.0, o.focus_mm);
    double w = 1.0; /* ~8 elements: sinc^2 tails beyond hold ~1% */
    double ea = window_energy(&a, -1e9, 1e9), eb = window_energy(&b, -1e9, 1e9);
    double pa = window_energy(&a, p.x - w, p.x + w) + window_energy(&a, twin - w, twin + w);
    double pb = window_energy(&b, p.x - w, p.x + w) + window_energy(&b, twin - w, twin + w);
    CHECK_MSG(ea - pa < 3e-2 * pa, "clipped fringe: %g outside point and twin (%g)", ea - pa,
              pa);
    CHECK_MSG(eb - pb > 0.2 * pb, "aliased fringe: ghost %g vs point and twin %g", eb - pb, pb);
    CHECK_MSG(fabs(pb / pa - 1) < 0.05, "point and twin unchanged: %g vs %g", pb, pa);
    sp_view_image_free(&a);
    sp_view_image_free(&b);
    free(clip);
    free(alias);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(zero_order_of_full_fringe);
    RUN(aliasing_is_shown);
    return sp_test_summary();
}
