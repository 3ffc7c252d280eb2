/*
 * example.c -- a program built against an installed libscanplane (see
 * docs/install.md): the fringe of one point on a small display, computed by
 * the library and checked against the closed form of the README's
 * conventions,
 *     2 A_R a / r cos(k r + phi - k x sin(theta)),  r = |(x - x0, z0)|,
 * at every sample inside the point's contribution range, zero outside it.
 * Prints the library version and "ok"; exits 1 on a mismatch.
 *
 *   cc example.c $(pkg-config --cflags --libs scanplane)
 *   or, in CMake: find_package(Scanplane) + Scanplane::scanplane
 */
#define _XOPEN_SOURCE 700 /* M_PI */
#include <scanplane.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int main(void)
{
    sp_context ctx;
    sp_display d;
    sp_context_init(&ctx);
    sp_display_default(&d);
    if (sp_display_set(&ctx, &d, "samples", "16384") ||
        sp_display_set(&ctx, &d, "scanplanes", "1") ||
        sp_display_set(&ctx, &d, "reference_angle_deg", "5") ||
        sp_display_validate(&ctx, &d)) {
        fprintf(stderr, "example: %s\n", ctx.error);
        return 1;
    }
    sp_line line = {0};
    sp_emitter e = sp_emitter_make(0.3, -12.0, 0.8, 1.1);
    line.count = line.cap = 1;
    line.pts = &e;
    double *out = malloc((size_t)d.samples * sizeof *out);
    if (!out || sp_fringe_line(&ctx, &d, &line, SP_BACKEND_REFERENCE, out)) {
        fprintf(stderr, "example: %s\n", out ? ctx.error : "out of memory");
        return 1;
    }
    double lo, hi, worst = 0.0;
    int inside = 0;
    if (!sp_emitter_range(&d, &e, &lo, &hi))
        return 1;
    double k = sp_display_k(&d), s = sin(d.reference_angle_deg * M_PI / 180.0);
    for (int i = 0; i < d.samples; i++) {
        double x = sp_display_sample_x(&d, i);
        double r = hypot(x - e.x, e.z);
        double want = x >= lo && x <= hi
                          ? 2.0 * e.amplitude / r * cos(k * r + e.phase - k * x * s)
                          : 0.0;
        inside += x >= lo && x <= hi;
        if (fabs(x - lo) > 1e-9 && fabs(x - hi) > 1e-9 && fabs(out[i] - want) > worst)
            worst = fabs(out[i] - want);
    }
    free(out);
    printf("libscanplane %s (built against %s): %d samples in range, "
           "largest difference %.3g\n", sp_version(), SP_VERSION_STRING, inside, worst);
    if (inside < 100 || worst > 1e-9 || inside == d.samples) {
        fprintf(stderr, "example: fringe differs from the closed form\n");
        return 1;
    }
    puts("ok");
    return 0;
}
