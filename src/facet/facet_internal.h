/*
 * facet_internal.h -- complex-valued helpers shared by the facet stage's
 * files and the fringe stage's facet path (not part of the public
 * interface, which passes complex numbers as re/im pairs).
 */
#ifndef SP_FACET_INTERNAL_H
#define SP_FACET_INTERNAL_H

#include "scanplane.h"
#include "scanplane/facet.h"

#include <complex.h>

/* libcerf's erf and erfcx (facet_erf.c). */
double complex fc_erf(double complex z);
double complex fc_erfcx(double complex z);
/* erf(e^{i pi/4} r), r >= 0: the seed's asymptotic series with nterms
 * terms, and the fast table-based approximation (facet_erf45.c). */
double complex fc_erf45_asymptotic(double r, int nterms);
double complex fc_erf45_fast(double r);

/* F(a, b) = integral_{-1/2}^{1/2} exp(i (a u + b u^2)) du, b >= 0
 * (facet_field.c). */
double complex fc_facet_F(double complex a, double b);

/* The fall-off exponent of a display: g(r) = r^alpha, alpha = -1, -1/2, 0. */
double fc_falloff_alpha(const sp_display *d);

/* The envelope of a piece (sp_facet_piece_envelope) as a complex number. */
double complex fc_piece_envelope(const sp_facet_piece *p, double k, double alpha_f,
                                 sp_facet_beta beta, double x, double *R_out);

/* erfinv(y) for y in [-1, 1] (facet_dist.c); +-inf at +-1. */
double fc_erfinv(double y);
/* The range [l-, l+] of a distribution's lengths; theta_m(l) of the
 * length-dependent angle distribution (eq. 6.25). */
void fc_length_range(const sp_facet_dist *f, double *lo, double *hi);
double fc_theta_max(const sp_facet_dist *f, double l);

#endif
