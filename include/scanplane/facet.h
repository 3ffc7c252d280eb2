/*
 * facet.h -- the microfacet stage (the seed's chapter 6, appendices B, C):
 *   (1) one facet (a straight segment radiating uniformly) -> its field on
 *       the hologram line, in closed form with the complex error function,
 *       and by adaptive quadrature as the reference;
 *   (2) (to come) microfacet distributions -> random facets, statistics,
 *       tilings of a segment by facets chained end to end.
 *
 * Units: millimetres on the hologram side (facet ends, x), radians for
 * phases and angles; a distribution's lengths are in whatever unit the user
 * writes (micrometres in scenes) and its statistics come out in that unit.
 * Frame and phase sign: scanplane.h (a point's field is a g(r) exp(+i (k r +
 * phi))).  docs/facet.md explains every formula and its measured error.
 *
 * The field of a facet from end P1 = (x, z) to end P2 = (x2, z2) of total
 * amplitude E0, phase phi and tilt psi at hologram point X = (x_h, 0):
 *     E(x_h) = integral_0^1 E0 g(r(t)) exp(+i (k r(t) + phi + psi t)) dt,
 *     r(t) = |P1 + t (P2 - P1) - X|,
 * so that a facet of vanishing length is the point source of amplitude E0.
 */
#ifndef SCANPLANE_FACET_H
#define SCANPLANE_FACET_H

#include "../scanplane.h"

SP_BEGIN_DECLS

/* ------------------------------------------------------------------ */
/* The complex error function                                          */
/* ------------------------------------------------------------------ */

/* erf(z) for any complex z = re + i im, by libcerf (relative error ~1e-13
 * and better, the reference of every other erf here). */
void sp_erf_complex(double re, double im, double *out_re, double *out_im);

/*
 * erf(e^{i pi/4} r) for r >= 0 (the 45-degree line, where every argument of
 * the seed's facet formula lies), by the seed's asymptotic expansion
 * (Appendix B, eq. B.10) with `nterms` >= 1 terms:
 *     erf(z) ~ 1 - exp(-z^2) / (z sqrt(pi)) sum_{n<N} (-1)^n (2n-1)!! / (2 z^2)^n.
 * Poor below |z| ~ 3 whatever the number of terms (docs/facet.md, table).
 * r = 0 gives 0 (the expansion itself diverges there).
 */
void sp_erf45_asymptotic(double r, int nterms, double *re, double *im);

/*
 * erf(e^{i pi/4} r) for r >= 0 by the fast approximation of facet_erf45.c:
 * erf = 1 - exp(-i r^2) erfcx(e^{i pi/4} r), with erfcx (smooth and slowly
 * varying on the line) interpolated by cubic Hermite polynomials from a
 * table of exact values and derivatives below r = 6, and its asymptotic
 * series above.  Absolute error bound in docs/facet.md (tested against
 * libcerf).
 */
void sp_erf45_fast(double r, double *re, double *im);

/* ------------------------------------------------------------------ */
/* The field of one facet                                              */
/* ------------------------------------------------------------------ */

typedef enum sp_facet_form {
    SP_FACET_FORM_CENTRE = 0, /* (default) r(t) expanded to second order about
                                 the facet's centre, the fall-off's linear
                                 variation along it kept (as a complex linear
                                 phase), F evaluated by regime (series for
                                 small beta, erf/erfcx otherwise)            */
    SP_FACET_FORM_SEED        /* the seed's eqs. 6.4-6.6 literally: expanded
                                 about end 1, g(|p|) constant, the difference
                                 of two erfs on the 45-degree line, the
                                 first-order (sinc) limit below beta = 1e-6 */
} sp_facet_form;

typedef enum sp_facet_beta {
    SP_FACET_BETA_EXACT = 0, /* beta = k (|L|^2 - (L.p^)^2) / (2 |p|): the
                                exact second-order coefficient (default)  */
    SP_FACET_BETA_SEED       /* beta = k |L|^2 / (2 |p|): the seed's, wrong
                                for a facet along the line of sight        */
} sp_facet_beta;

typedef enum sp_facet_erf {
    SP_FACET_ERF_LIBCERF = 0, /* libcerf (default)                         */
    SP_FACET_ERF_ASYMPTOTIC,  /* the seed's expansion, asym_terms terms
                                 (SP_FACET_FORM_SEED only)                  */
    SP_FACET_ERF_FAST45       /* sp_erf45_fast (SP_FACET_FORM_SEED only)    */
} sp_facet_erf;

typedef struct sp_facet_opts {
    sp_facet_form form;
    sp_facet_beta beta;
    sp_facet_erf erf;
    int asym_terms;   /* terms of the asymptotic erf (default 8)            */
    double split_tol; /* rad.  A facet whose third-order phase term could
                         exceed this, k |L|^3 / (24 sqrt(3) R^2) with R its
                         least distance to the line, is cut into n equal
                         pieces each below it (their closed forms summed);
                         default 0.01; 0 never cuts (the bare closed form) */
} sp_facet_opts;

/* Defaults: centre form, exact beta, libcerf, 8 terms, split_tol 0.01. */
void sp_facet_opts_default(sp_facet_opts *o);

/*
 * The field E(x) of emitter e at hologram position x (mm), without the
 * reference wave, in closed form: *re + i *im.  e is a facet
 * (SP_EMIT_FACET: e->x, e->z to e->x2, e->z2, e->amplitude = E0, e->phase,
 * e->tilt) or a point (its own field a g(r) exp(i (k r + phi))); both ends
 * behind the hologram (z < 0).  The amplitude kind is ignored (E0 =
 * e->amplitude).  d gives k and the fall-off g.  No Nyquist limit is applied
 * here.  Pure function, thread-safe.
 */
void sp_facet_field(const sp_display *d, const sp_emitter *e, double x,
                    const sp_facet_opts *o, double *re, double *im);

/*
 * The same integral by adaptive Gauss-Kronrod (7-15) quadrature with the
 * exact r(t), to an absolute error below tol * |E0| g(r_min) (tol >= 1e-14).
 * The reference the closed form is measured against.  SP_ERR_RANGE when the
 * subdivision limit is reached before the tolerance (not for facets of the
 * documented regime); *re, *im hold the best estimate anyway.
 */
sp_status sp_facet_field_quadrature(const sp_display *d, const sp_emitter *e,
                                    double x, double tol, double *re,
                                    double *im);

/*
 * The facet integral of the centre form, exposed for tests and the fringe
 * stage:  F(a, b) = integral_{-1/2}^{1/2} exp(i (a u + b u^2)) du, for
 * complex a = a_re + i a_im (|a_im| small: it carries the fall-off's slope)
 * and real b >= 0.
 */
void sp_facet_F(double a_re, double a_im, double b, double *re, double *im);

/* One piece of a facet, as the fringe stage sums it: centre (xc, zc), the
 * vector L from its end 1 to its end 2, amplitude E0, phase at its centre
 * (phi + psi t_c) and tilt across it. */
typedef struct sp_facet_piece {
    double xc, zc, lx, lz, amplitude, phase, tilt;
} sp_facet_piece;

/* Number of pieces facet e is cut into under o (>= 1; 1 for a point). */
int sp_facet_piece_count(const sp_display *d, const sp_emitter *e,
                         const sp_facet_opts *o);
/* Piece i of n (n from sp_facet_piece_count). */
void sp_facet_piece_get(const sp_emitter *e, int i, int n, sp_facet_piece *p);

/*
 * The complex envelope of a piece at hologram x, centre form: its field
 * divided by the carrier exp(i (k R + phase)), R = |(xc - x, zc)|:
 *     G(x) = E0 R^alpha F(alpha', beta),
 * alpha' = k L.q^ + tilt - i alpha_f L.q^ / R, beta by `beta`, q the vector
 * from (x, 0) to the centre and alpha_f the fall-off exponent (-1, -1/2, 0).
 * *R_out gets R.  The fringe stage interpolates it across blocks.
 */
void sp_facet_piece_envelope(const sp_facet_piece *p, double k, double alpha_f,
                             sp_facet_beta beta, double x, double *re,
                             double *im, double *R_out);

SP_END_DECLS
#endif
