/*
 * facet.h -- the microfacet stage (the seed's chapter 6, appendices B, C):
 *   (1) one facet (a straight segment radiating uniformly) -> its field on
 *       the hologram line, in closed form with the complex error function,
 *       and by adaptive quadrature as the reference;
 *   (2) microfacet distributions (lengths x angles) -> random facets, their
 *       statistics (mean width and height, their variances), and tilings of
 *       a segment by facets chained end to end.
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
/* Before the guard: scanplane.h includes scene.h, which needs this
 * header's types, whichever of the three a file includes first. */
#include "../scanplane.h"

#ifndef SCANPLANE_FACET_H
#define SCANPLANE_FACET_H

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

/* ------------------------------------------------------------------ */
/* Distributions of facet length and angle (seed 6.3.2, Appendix C)    */
/* ------------------------------------------------------------------ */

#define SP_FACET_MAX_VALUES 256

typedef enum sp_facet_length_kind {
    SP_FLEN_UNIFORM = 0,  /* uniform on [lo, hi]                          */
    SP_FLEN_LINEAR,       /* density linear on [lo, hi], f(hi)/f(lo) = ratio */
    SP_FLEN_DISCRETE,     /* values[] with relative likelihoods weights[]  */
    SP_FLEN_NONE          /* fixed by the angle distribution (beckmann5)   */
} sp_facet_length_kind;

typedef enum sp_facet_angle_kind {
    SP_FANG_UNIFORM = 0,  /* uniform on [lo, hi] (radians)                 */
    SP_FANG_GAUSSIAN,     /* N(0, sigma^2) truncated to +-pi/2             */
    SP_FANG_DISCRETE,     /* values[] (radians) with weights[], symmetric  */
    SP_FANG_LENGTH_DEP,   /* uniform on +-theta_m(l), theta_m(l) =
                             pi/2 - pi (l - l_lo) / (3 (l_hi - l_lo))      */
    SP_FANG_BECKMANN5     /* Beckmann's five-angle surface (Appendix C.3) */
} sp_facet_angle_kind;

/* A discrete mass function: n values, probabilities prob[] (normalised from
 * the relative likelihoods given) and their cumulative partition cum[]
 * (cum[i] = prob[0] + ... + prob[i], cum[n-1] = 1). */
typedef struct sp_facet_pmf {
    int n;
    double values[SP_FACET_MAX_VALUES];
    double prob[SP_FACET_MAX_VALUES];
    double cum[SP_FACET_MAX_VALUES];
} sp_facet_pmf;

typedef struct sp_facet_dist {
    sp_facet_length_kind length;
    double len_lo, len_hi;  /* UNIFORM, LINEAR (and LENGTH_DEP's l-, l+)    */
    double len_ratio;       /* LINEAR: f(len_hi) / f(len_lo) > 0            */
    sp_facet_pmf len_pmf;   /* DISCRETE                                     */
    sp_facet_angle_kind angle;
    double ang_lo, ang_hi;  /* UNIFORM, radians, -pi/2 <= lo < hi <= pi/2   */
    double ang_sigma;       /* GAUSSIAN, radians > 0                        */
    int ang_renormalise;    /* GAUSSIAN: 1 (default) the truncated density
                               is rescaled to unit mass; 0 the seed's
                               unrescaled density: a draw beyond +-pi/2
                               yields no facet (width = height = 0)        */
    sp_facet_pmf ang_pmf;   /* DISCRETE                                     */
    long long samples;      /* Monte-Carlo facets for the statistics        */
    unsigned long long seed;
} sp_facet_dist;

/* The default distribution: length uniform on [1, 16], angle uniform on
 * [-pi/2, pi/2], 100000 samples, seed 1. */
void sp_facet_dist_default(sp_facet_dist *f);

/* Build the partitions of a pmf from relative likelihoods (any positive
 * scale; zero allowed, negative or all-zero refused): SP_ERR_INVALID with a
 * message naming the offending value, `what` naming the key. */
sp_status sp_facet_pmf_set(sp_context *ctx, sp_facet_pmf *p, const double *values,
                           const double *weights, int n, const char *what);

/* A one-line description of the distribution, for messages and reports. */
void sp_facet_dist_describe(const sp_facet_dist *f, char *buf, size_t n);

/* Check a distribution (ranges, symmetry of discrete angles, beckmann5
 * without lengths, a positive mean width).  Names the offending key. */
sp_status sp_facet_dist_validate(sp_context *ctx, const sp_facet_dist *f);

/*
 * Parse the `facets:` mapping of a YAML or JSON file (`scanplane facets`):
 *     facets:
 *       length: {uniform: [lo, hi]} | {linear: {range: [lo, hi], ratio: R}}
 *             | {discrete: {values: [...], weights: [...]}}
 *       angle:  {uniform_deg: [lo, hi]} | {gaussian_deg: S, renormalise: B}
 *             | {discrete_deg: {values: [...], weights: [...]}}
 *             | {length_dependent: true} | {beckmann5: true}
 *       samples: N
 *       seed: S
 * Keys not given keep the defaults.  Errors carry file:line:column.
 */
sp_status sp_facet_dist_load(sp_context *ctx, const char *path, sp_facet_dist *f);

/* A random generator for facets: xoshiro256** seeded by splitmix64. */
typedef struct sp_facet_rng {
    unsigned long long s[4];
} sp_facet_rng;

/* Seed from a seed and a stream id (e.g. a hash of object, polygon,
 * scanplane): distinct streams are independent and reproducible. */
void sp_facet_rng_seed(sp_facet_rng *r, unsigned long long seed,
                       unsigned long long stream);
/* A uniform deviate in [0, 1) (53 bits). */
double sp_facet_rng_uniform(sp_facet_rng *r);

/*
 * One random facet: its length and angle (radians, from the tangent toward
 * the outward normal).  Consumes exactly two uniform deviates, u1 for the
 * length and u2 for the angle (the seed's partition method for discrete
 * mass functions: the first cumulative bound above the deviate); beckmann5
 * draws its pair from u2.  Returns 0 when the draw yields no facet (a
 * non-renormalised Gaussian beyond +-pi/2), 1 otherwise.
 */
int sp_facet_draw(const sp_facet_dist *f, sp_facet_rng *r, double *length,
                  double *angle);

/* One statistic: the analytic value, the Monte-Carlo estimate and its
 * standard error. */
typedef struct sp_facet_stat {
    double analytic, sampled, std_error;
} sp_facet_stat;

typedef struct sp_facet_stats {
    sp_facet_stat mean_width, mean_height, var_width, var_height;
    const char *method;  /* how the analytic values were found: "closed
                            form", "exact sum", "numerical integration"   */
    long long samples;   /* facets drawn                                  */
} sp_facet_stats;

/*
 * eta_w = E[l cos theta], eta_h = E[l sin theta], sigma_w^2, sigma_h^2:
 * analytic (closed form, exact sum over a pmf, or Gauss-Legendre
 * integration where no closed form exists), and from f->samples facets
 * drawn with f->seed.  Draws that yield no facet count as width = height =
 * 0 (so that both agree for the seed's non-renormalised Gaussian).
 */
sp_status sp_facet_stats_compute(sp_context *ctx, const sp_facet_dist *f,
                                 sp_facet_stats *out);

/* Analytic statistics only (no sampling). */
sp_status sp_facet_stats_analytic(sp_context *ctx, const sp_facet_dist *f,
                                  sp_facet_stats *out);

/* ------------------------------------------------------------------ */
/* Tiling a segment                                                    */
/* ------------------------------------------------------------------ */

/* One facet of a tiling in the segment's local frame: from (w0, h0) to
 * (w1, h1), w along the segment from end A, h along its outward normal. */
typedef struct sp_facet_tile {
    double w0, h0, w1, h1;
} sp_facet_tile;

typedef struct sp_facet_tiling {
    int count, cap;
    sp_facet_tile *v; /* owned; free with sp_facet_tiling_free */
} sp_facet_tiling;

void sp_facet_tiling_free(sp_facet_tiling *t);

/*
 * Tile a segment of length `width` (in the distribution's length unit times
 * `unit`: e.g. width in mm with lengths in um and unit = 1e-3) by facets
 * chained end to end from w = 0: each a random length and angle from f
 * (sp_facet_draw with r), until the chain reaches w = width.  The last
 * facet is cut where it crosses w = width, and the chain's height there,
 * h_end, is removed by the shear h -> h - h_end w / width applied to every
 * facet end, so the tiling starts at (0, 0) and ends exactly at (width, 0).
 * *t is cleared first (its storage reused).  SP_ERR_RANGE when more than
 * max_facets would be needed.
 */
sp_status sp_facet_tile_segment(sp_context *ctx, const sp_facet_dist *f,
                                double unit, double width, sp_facet_rng *r,
                                long max_facets, sp_facet_tiling *t);

SP_END_DECLS
#endif
