/* test_fringe_full.c -- full tier: a whole Mark I frame (64 x 32768) of
 * random scanplanes, the fast backend on all threads held to the reference
 * on every line (relative RMS <= 1e-4), and the reference itself held to a
 * direct sum written out here from the seed's rule at random samples. */
#include "harness.h"
#include "fringe/fringe_test_util.h"

enum { POINTS = 48, PROBES = 256 };

static void random_line(sp_pointset *ps, int j, unsigned long long *seed)
{
    for (int k = 0; k < POINTS; k++) {
        double x = -20 + 40 * sp_test_rand(seed), z = -80 + 77 * sp_test_rand(seed);
        sp_emitter e = sp_emitter_make(x, z, 0.5 + sp_test_rand(seed),
                                       2 * M_PI * sp_test_rand(seed));
        sp_extent reg[2];
        double u = sp_test_rand(seed);
        if (u < 0.3) { /* two visible regions */
            double a = -16 + 12 * sp_test_rand(seed), b = a + 8 * sp_test_rand(seed);
            reg[0] = (sp_extent){a, b};
            reg[1] = (sp_extent){b + 1, b + 1 + 10 * sp_test_rand(seed)};
            e.nregions = 2;
            e.regions = reg;
        } else if (u < 0.45) {
            e.amp.kind = SP_AMP_LINEAR;
            e.amp.a_end = 2 * sp_test_rand(seed);
        }
        CHECK(sp_pointset_add(ps, j, &e) == SP_OK);
    }
}

/* The bipolar sample at x by direct sum over the points' own rules. */
static double direct_sample(const sp_display *d, const sp_line *l, double x)
{
    double sum = 0, h0, h1;
    sp_display_extent(d, &h0, &h1);
    for (int k = 0; k < l->count; k++) {
        const sp_emitter *e = &l->pts[k];
        if (x < h0 || x > h1 || !ft_inside_nyquist(d, e->x, e->z, x))
            continue;
        int vis = e->nregions < 0;
        for (int r = 0; r < e->nregions; r++)
            vis |= x >= e->regions[r].start && x <= e->regions[r].end;
        if (!vis)
            continue;
        double a = e->amplitude, lo, hi;
        if (e->amp.kind == SP_AMP_LINEAR && sp_emitter_range(d, e, &lo, &hi))
            a = e->amplitude + (e->amp.a_end - e->amplitude) * (x - lo) / (hi - lo);
        sum += 2 * d->reference_amplitude * creal(ft_u(d, e->x, e->z, a, e->phase, x));
    }
    return sum;
}

TEST(mark1_frame)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    sp_display_default(&d);
    d.reference_angle_deg = 4.0;
    unsigned long long seed = 2601;
    sp_pointset ps;
    CHECK(sp_pointset_init(&ps, d.scanplanes) == SP_OK);
    for (int j = 0; j < d.scanplanes; j++)
        random_line(&ps, j, &seed);
    size_t n = (size_t)d.scanplanes * d.samples;
    float *frame = malloc(n * sizeof *frame);
    double *ref = malloc((size_t)d.samples * sizeof *ref);
    CHECK(frame && ref);
    if (!frame || !ref)
        return;
    ctx.backend = SP_BACKEND_FAST;
    CHECK(sp_fringe_frame(&ctx, &d, &ps, frame) == SP_OK);
    double worst = 0, worst_direct = 0;
    int lit = 0; /* probes where some point contributes */
    for (int j = 0; j < d.scanplanes; j++) {
        CHECK(sp_fringe_line(&ctx, &d, &ps.lines[j], SP_BACKEND_REFERENCE, ref) == SP_OK);
        double num = 0, den = 0;
        for (int i = 0; i < d.samples; i++) {
            double e = frame[(size_t)j * d.samples + i] - ref[i];
            num += e * e;
            den += ref[i] * ref[i];
        }
        worst = fmax(worst, sqrt(num / den));
        if (j % 16 == 0)
            for (int p = 0; p < PROBES; p++) {
                int i = (int)(sp_test_rand(&seed) * d.samples);
                double want = direct_sample(&d, &ps.lines[j], ft_x(&d, i));
                worst_direct = fmax(worst_direct, fabs(ref[i] - want));
                lit += want != 0;
            }
    }
    printf("  fast vs reference: worst relative RMS %.3g over %d lines\n", worst, d.scanplanes);
    printf("  reference vs direct sum: worst |diff| %.3g at %d samples\n", worst_direct,
           4 * PROBES);
    CHECK(worst <= 1e-4);
    CHECK(worst_direct <= 1e-9);
    CHECK_MSG(lit > 3 * PROBES, "only %d of %d probes lit", lit, 4 * PROBES);
    free(frame);
    free(ref);
    sp_pointset_free(&ps);
}

int main(void)
{
    RUN(mark1_frame);
    return sp_test_summary();
}
