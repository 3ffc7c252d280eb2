/*
 * test_dense_view_full.c -- dense surfaces as an eye sees them (numerical
 * reconstruction, sp_view_sweep): brightness independent of the point
 * density, and the seed's density test (section 5.1.1): with zero phase at
 * 320 points/mm the brightness of a square changes by far more than 3x
 * across the view zone (the coherent array's wiping band), with random
 * phase by less than 1.5x.
 *
 * Display: Mark I optics, single sideband with the reference tilted by
 * -9.1 degrees, so the virtual image can be kept alone (--virtual-only);
 * set here explicitly, whatever the defaults become.
 */
#include "dense/dense_util.h"

#include <time.h>

/* Total image intensity for each of n eyes across the view zone. */
static int sweep_brightness(const char *name, const char *yaml, int n, double *out)
{
    sp_scene sc;
    if (du_scene(name, yaml, &sc))
        return -1;
    sp_context ctx;
    sp_context_init(&ctx);
    const sp_display *d = &sc.display;
    sp_pointset ps;
    float *frame = malloc((size_t)d->scanplanes * d->samples * sizeof *frame);
    sp_view_image *ims = calloc((size_t)n, sizeof *ims);
    int rc = -1;
    if (frame && ims && !sp_occlude_scene(&ctx, &sc, NULL, 0, NULL, &ps, NULL)) {
        sp_view_opts vo;
        sp_view_opts_default(&vo);
        vo.focus_mm = -35;
        vo.virtual_only = 1;
        double lo, hi;
        if (!sp_fringe_frame(&ctx, d, &ps, frame) &&
            !sp_view_zone(&ctx, d, 0, vo.pupil_mm, &lo, &hi) &&
            !sp_view_sweep(&ctx, d, frame, &vo, SP_SWEEP_EYE, lo, hi, n, ims)) {
            for (int k = 0; k < n; k++) {
                double s = 0;
                for (size_t i = 0; i < (size_t)ims[k].rows * ims[k].cols; i++)
                    s += ims[k].data[i];
                out[k] = s;
            }
            rc = 0;
        }
        sp_pointset_free(&ps);
    }
    if (rc)
        fprintf(stderr, "%s: %s\n", name, ctx.error);
    for (int k = 0; ims && k < n; k++)
        sp_view_image_free(&ims[k]);
    free(ims);
    free(frame);
    sp_scene_free(&sc);
    return rc;
}

static const char *display_yaml =
    "display: {preset: mark1, scanplanes: %d, nyquist: single_sideband,\n"
    "          reference_angle_deg: -9.1, falloff: inverse_r, intensity: bipolar}\n";

TEST(brightness_independent_of_density)
{
    const double rho[] = {5, 10, 20, 40};
    double mean[4];
    for (int k = 0; k < 4; k++) {
        char yaml[2048], head[512];
        snprintf(head, sizeof head, display_yaml, 16);
        snprintf(yaml, sizeof yaml,
                 "%s"
                 "lights: [{ambient: 0.4}, {directional: {direction: [-1, 1, 2], intensity: 0.8}}]\n"
                 "objects:\n"
                 "  - model: {shape: plate, size: [8, 6.8]}\n"
                 "    transform: [{rotate: {axis: y, deg: 20}}, {translate: [0, 0, -35]}]\n"
                 "    material: {ambient: 1, diffuse: 0.7, specular: 0.3}\n"
                 "    representation: dense\n"
                 "    surface: {density_per_mm: %g}\n",
                 head, rho[k]);
        double b[5];
        CHECK(sweep_brightness("dense_bright", yaml, 5, b) == 0);
        mean[k] = (b[0] + b[1] + b[2] + b[3] + b[4]) / 5;
    }
    printf("  mean brightness at 5, 10, 20, 40 points/mm: %.4g %.4g %.4g %.4g\n", mean[0],
           mean[1], mean[2], mean[3]);
    double lo = fmin(fmin(mean[0], mean[1]), fmin(mean[2], mean[3]));
    double hi = fmax(fmax(mean[0], mean[1]), fmax(mean[2], mean[3]));
    CHECK_MSG(hi <= 1.1 * lo, "brightness varies %.3fx between 5 and 40 points/mm", hi / lo);
}

TEST(seed_density_test)
{
    const char *phase[] = {"zero", "random"};
    double ratio[2];
    for (int k = 0; k < 2; k++) {
        char yaml[2048], head[512];
        snprintf(head, sizeof head, display_yaml, 8);
        snprintf(yaml, sizeof yaml,
                 "%s"
                 "lights: [{ambient: 1}]\n"
                 "objects:\n"
                 "  - model: {shape: square, size: 6}\n"
                 "    transform: [{translate: [0, 0, -35]}]\n"
                 "    material: {ambient: 1, diffuse: 0, specular: 0}\n"
                 "    representation: dense\n"
                 "    surface: {density_per_mm: 320, phase: %s}\n",
                 head, phase[k]);
        double b[9];
        CHECK(sweep_brightness("dense_density", yaml, 9, b) == 0);
        double lo = b[0], hi = b[0];
        for (int i = 1; i < 9; i++)
            lo = fmin(lo, b[i]), hi = fmax(hi, b[i]);
        ratio[k] = hi / lo;
    }
    printf("  320 points/mm, brightness max/min over 9 eyes: zero phase %.3g, random %.3g\n",
           ratio[0], ratio[1]);
    CHECK_MSG(ratio[0] > 3, "zero phase: only %.3gx across the sweep", ratio[0]);
    CHECK_MSG(ratio[1] < 1.5, "random phase: %.3gx across the sweep", ratio[1]);
}

int main(void)
{
    clock_t t0 = clock();
    RUN(brightness_independent_of_density);
    RUN(seed_density_test);
    printf("  %.1f s CPU\n", (double)(clock() - t0) / CLOCKS_PER_SEC);
    return sp_test_summary();
}
