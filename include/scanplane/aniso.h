/*
 * aniso.h -- anisotropic point sources (the seed's section 5.3): a point
 * of a shaded surface whose amplitude depends on the hologram position x
 * through which it is seen, so that its specular highlight follows the eye
 * -> an emitter whose amplitude is tabulated at evenly spaced knots across
 * its contribution range (SP_AMP_KNOTS), interpolated by the fringe engine.
 *
 * Owner: engineer "aniso".  Code: src/aniso/.  Documentation:
 * docs/anisotropic.md.  Objects with `representation: anisotropic` are
 * dense objects (dense.h: every `surface:` key applies) whose points
 * sp_dense_emit gives to sp_aniso_emit.
 *
 * The model.  A point p = (x0, y, z0) (y its scanplane's) with unit normal
 * N is seen from hologram position x along the direction from p through
 * (x, y, 0): V(x) = (x - x0, 0, -z0) / |(x - x0, -z0)| (HPO: every ray
 * stays in its scanplane).  Its amplitude there is
 *     a(x) = sp_shade_amplitude(I(V(x)), gamma, spacing)
 * with I the material's shading model (shade.h) for the scene's lights:
 * ambient and diffuse do not depend on x, specular does; the same
 * intensity-to-amplitude rule (gamma, density normalisation) as dense
 * points.
 *
 * Frame and units of scanplane.h.
 */
#ifndef SCANPLANE_ANISO_H
#define SCANPLANE_ANISO_H

#include "../scanplane.h"
#include "scene.h"
#include "shade.h"

SP_BEGIN_DECLS

/* One anisotropic point: what its amplitude function needs. */
typedef struct sp_aniso_point {
    sp_vec3 p;                     /* position; p.y = its scanplane's y (mm) */
    sp_vec3 n;                     /* unit normal of the side that is seen   */
    const sp_shade_model *model;   /* sp_shade_model_of(material)            */
    const sp_material *material;
    const sp_shade_lights *lights;
    double gamma;                  /* surface gamma (amplitude = I^(gamma/2)) */
    double spacing_mm;             /* contour spacing the point stands for    */
} sp_aniso_point;

/* The knot error allowed: the largest difference between the interpolated
 * amplitude and a per-sample evaluation, relative to the point's peak
 * amplitude over its contribution range. */
#define SP_ANISO_TOLERANCE 1e-3

/* Most knots one point may get (a point needing more keeps this many and is
 * counted as capped: its error may exceed the tolerance). */
#define SP_ANISO_MAX_KNOTS 4096

/* Most knots the anisotropic points of one object may hold in one frame
 * (8 bytes each: 2 GiB); beyond, emission fails with SP_ERR_RANGE. */
#define SP_ANISO_MAX_OBJECT_KNOTS 268435456.0

/* V(x): the unit direction from a->p through hologram position x. */
sp_vec3 sp_aniso_view_dir(const sp_aniso_point *a, double x);

/* a(x), the amplitude seen through hologram position x (per-sample
 * evaluation: the reference the knots are held to). */
double sp_aniso_amplitude(const sp_aniso_point *a, double x);

/*
 * The fringe engine's interpolant of n >= 2 knots evenly spaced over
 * [x_lo, x_hi] (knot 0 at x_lo, knot n-1 at x_hi), at x: the C1 cubic of
 * docs/fringe.md, "Knotted amplitudes" (n == 1: knots[0]).
 */
double sp_aniso_knot_value(const double *knots, int n, double x_lo, double x_hi, double x);

/* What sp_aniso_knots decided for one point. */
typedef struct sp_aniso_fit {
    int nknots;      /* knots written; 1: the amplitude is constant (knots[0]) */
    double peak;     /* largest amplitude seen (knots and check points)        */
    double bound;    /* the interpolant's error bound (estimated derivatives),
                        relative to peak                                     */
    double checked;  /* the largest error found at the interval midpoints,
                        relative to peak                                     */
    int capped;      /* 1: max_knots were not enough for the tolerance          */
    int evaluations; /* shading evaluations spent                              */
} sp_aniso_fit;

/*
 * Tabulate a's amplitude at knots evenly spaced over [x_lo, x_hi] (its
 * contribution range), choosing their number from the error bound of the
 * engine's interpolant, |a - S| <= D^3/12 max|a'''| + D^4/384 max|a''''|
 * (D the knot spacing): start from a spacing of a quarter of the smallest
 * feature the model can make (|z0| x sp_shade_view_scale), estimate the
 * derivatives from the knots' third and fourth differences, refine until
 * each term is at most a quarter of tol x peak and the interpolant's error
 * at every interval midpoint (evaluated) is at most half of it.
 At most max_knots knots (>= 2,
 * <= SP_ANISO_MAX_KNOTS) are written to knots[].  A constant amplitude (no
 * specular light, or none that reaches any x) gives fit->nknots = 1.
 * SP_ERR_INVALID for a malformed call (no model, x_hi < x_lo, max_knots out
 * of range).
 */
sp_status sp_aniso_knots(const sp_aniso_point *a, double x_lo, double x_hi, double tol,
                         int max_knots, double *knots, sp_aniso_fit *fit);

/* Statistics of the anisotropic points of one emission. */
typedef struct sp_aniso_stats {
    size_t points;     /* emitters made                                     */
    size_t constant;   /* of which with a constant amplitude                */
    size_t knots;      /* knots stored                                      */
    size_t capped;     /* points whose knots hit SP_ANISO_MAX_KNOTS         */
    double worst;      /* largest relative error at the checked midpoints   */
} sp_aniso_stats;

/*
 * Append the anisotropic emitters of one dense point to line j of out.
 * `e` is the point as the dense stage made it (position, phase, polygons,
 * object, y, normal, regions); a->n its outward normal.  A closed surface
 * (two_sided = 0) gives one emitter: knots across its contribution range
 * for the normal as given (it is seen only where its face is front-facing:
 * its regions).  An open one (two_sided = 1) is lit and seen on either
 * side: one emitter for each side seen from some hologram position, with
 * that side's normal and, as its regions, the hologram positions from which
 * that side is seen (the plane limit of N and of -N, within e's regions),
 * so that the amplitude jumps where the eye crosses the surface's plane
 * without an interpolant having to follow the jump.  *added is the number
 * of emitters appended (0, 1 or 2); stats (may be NULL) is increased (not
 * thread-safe: one per thread).  SP_ERR_NOMEM when out of memory.
 */
sp_status sp_aniso_emit(const sp_display *d, const sp_aniso_point *a, int two_sided,
                        const sp_emitter *e, sp_pointset *out, int j, int *added,
                        sp_aniso_stats *stats);

SP_END_DECLS
#endif
