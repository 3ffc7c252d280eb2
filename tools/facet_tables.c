/*
 * facet_tables.c -- prints the tables of docs/facet.md (markdown):
 *   1. the seed's asymptotic erf on the 45-degree line: absolute error
 *      against libcerf by number of terms and |z|;
 *   2. the closed form's error against adaptive quadrature, mapped over
 *      facet length 1-100 um and distance 20-200 mm (Mark I, 632.8 nm),
 *      worst over orientations, tilts and hologram positions, for the
 *      default centre form and the seed form with the exact and the seed's
 *      beta.
 * Build and run:  cmake --build build --target facet_tables &&
 *                 build/facet_tables
 */
#include "scanplane.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>

static void asymptotic_table(void)
{
    static const double R[] = {0.5, 1, 2, 3, 4, 5, 6, 8, 10};
    static const int N[] = {1, 2, 3, 4, 6, 8, 10, 15, 20};
    printf("| terms |");
    for (size_t i = 0; i < sizeof R / sizeof R[0]; i++)
        printf(" r = %g |", R[i]);
    printf("\n|---|");
    for (size_t i = 0; i < sizeof R / sizeof R[0]; i++)
        printf("---|");
    printf("\n");
    for (size_t j = 0; j < sizeof N / sizeof N[0]; j++) {
        printf("| %d |", N[j]);
        for (size_t i = 0; i < sizeof R / sizeof R[0]; i++) {
            double re, im, cr, ci;
            sp_erf45_asymptotic(R[i], N[j], &re, &im);
            sp_erf_complex(R[i] * M_SQRT1_2, R[i] * M_SQRT1_2, &cr, &ci);
            printf(" %.1e |", cabs((re + I * im) - (cr + I * ci)));
        }
        printf("\n");
    }
}

/* Worst |closed - quadrature| / (E0 g(R)) for one length and distance. */
static double worst_error(const sp_display *d, const sp_facet_opts *o, double len,
                          double dist)
{
    double k = sp_display_k(d), worst = 0;
    for (int a = 0; a < 12; a++)
        for (int xc = -1; xc <= 1; xc++)
            for (int ti = 0; ti < 2; ti++)
                for (int xi = -2; xi <= 2; xi++) {
                    double ang = a * M_PI / 12, lx = len * cos(ang), lz = len * sin(ang);
                    double cx = 10.0 * xc, x = 8.0 * xi;
                    sp_emitter e = sp_emitter_make(cx - lx / 2, -dist - lz / 2, 1.0, 0.3);
                    e.kind = SP_EMIT_FACET;
                    e.x2 = cx + lx / 2;
                    e.z2 = -dist + lz / 2;
                    e.tilt = ti * 0.7 * k * len;
                    double re, im, qr, qi;
                    sp_facet_field(d, &e, x, o, &re, &im);
                    sp_facet_field_quadrature(d, &e, x, 1e-13, &qr, &qi);
                    double err = cabs((re + I * im) - (qr + I * qi)) * hypot(cx - x, dist);
                    worst = fmax(worst, err);
                }
    return worst;
}

static void error_map(const char *title, const sp_facet_opts *o)
{
    static const double L[] = {1, 2, 5, 10, 20, 50, 100};
    static const double D[] = {20, 50, 100, 200};
    sp_display d;
    sp_display_default(&d);
    printf("\n%s\n\n| length | ", title);
    for (size_t i = 0; i < 4; i++)
        printf(" R = %g mm |", D[i]);
    printf("\n|---|---|---|---|---|\n");
    for (size_t j = 0; j < sizeof L / sizeof L[0]; j++) {
        printf("| %g um |", L[j]);
        for (size_t i = 0; i < 4; i++)
            printf(" %.1e |", worst_error(&d, o, L[j] * 1e-3, D[i]));
        printf("\n");
    }
}

int main(void)
{
    asymptotic_table();
    sp_facet_opts o;
    sp_facet_opts_default(&o);
    error_map("centre form, exact beta (default)", &o);
    o.form = SP_FACET_FORM_SEED;
    error_map("seed form (eq. 6.6), exact beta, libcerf", &o);
    o.beta = SP_FACET_BETA_SEED;
    error_map("seed form (eq. 6.6), the seed's beta, libcerf", &o);
    return 0;
}
