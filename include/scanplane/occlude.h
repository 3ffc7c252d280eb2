/*
 * occlude.h -- wireframe occlusion (the seed's OccFilt, chapter 4 and
 * Appendix A): world-space polygon meshes of one frame -> point sources on
 * the polygon edges, one line of emitters per scanplane, each with the
 * hologram regions (mm on the line, z = 0) through which it is visible.
 *
 * Owner: engineer "occlude".  Sources: src/slice (stages 1 and 4: points
 * from edges, obstructor masks) and src/occlude (stages 2, 3, 5, 6, 7).
 *
 * The seven stages, each callable alone:
 *   1. sp_slice_points      points from edges (steep: one per scanplane
 *                           crossed; shallow: a DDA at the scanplane spacing,
 *                           each point to its nearest scanplane); shared
 *                           edges give their points once.
 *   2. sp_occlude_cull      drop points that cannot reach the hologram
 *                           (empty Nyquist range, z >= z_max, outside the
 *                           configured x/z limits).
 *   3./4. sp_slice_masks    object bounding boxes give each object's range
 *                           of scanplanes; each face crossing a scanplane
 *                           gives an obstructor mask (a segment in x-z).
 *   5./6./7. sp_occlude_lines  shadows of the masks, projected from each
 *                           point onto z = 0, are union-inserted into the
 *                           point's occluded run-extent list; points occluded
 *                           over their whole contribution range are dropped;
 *                           the others get the visible regions: the complement
 *                           of the occluded list within the point's
 *                           contribution range (sp_emitter_range: its Nyquist
 *                           interval within the hologram; outside it the
 *                           fringe engine never uses the point).
 *   sp_occlude_meshes / sp_occlude_scene run all of them.
 *
 * Conventions: the frame, units and sign conventions of scanplane.h.
 * Polygon ids are scene-global: mesh i's polygon p has id base_i + p where
 * base_i is the sum of npolys of meshes 0..i-1.  Emitter object = mesh index.
 * Work is per scanplane ("temporally local") and parallel over scanplanes;
 * results do not depend on the thread count.
 */
#ifndef SCANPLANE_OCCLUDE_H
#define SCANPLANE_OCCLUDE_H

#include "../scanplane.h"
#include "scene.h"

SP_BEGIN_DECLS

typedef struct sp_occlude_opts {
    int backface_cull;     /* 0 (default): every polygon's edges give points.
                              1: a polygon whose front is visible from no
                              point of the hologram line gives no points (its
                              mask still occludes).                          */
    double z_min_mm;       /* points with z < z_min are culled (default -1e9) */
    double z_max_mm;       /* points with z >= z_max are culled (default 0;
                              must be <= 0: real images are not supported)   */
    double x_min_mm, x_max_mm; /* x limits (default -1e9, +1e9)              */
    double merge_tol_mm;   /* shadows closer than this are merged, and a
                              point is dropped when one shadow covers its
                              visibility span (below) to within this
                              (default 1e-6 mm = 1 nm, a thousandth of a
                              sample)                                        */
    int range_only;        /* 0 (default, the seed's rule): visibility is
                              judged over the whole hologram extent: a point
                              is dropped when its occluded regions cover the
                              whole hologram, and its visible regions are the
                              complement within the hologram.  1: only over
                              its contribution range (Nyquist interval within
                              the hologram), the only part the fringe uses:
                              fewer points and masks to handle, the same
                              fringe.                                        */
    double geom_eps_mm;    /* geometric snapping: a vertex this close to a
                              scanplane lies on it; a point this close to a
                              mask's line is collinear with it; duplicate
                              points this close merge (default 1e-9 mm)      */
    double amplitude;      /* amplitude of every edge point (default 1)     */
    int random_phase;      /* 1 (default): phase uniform in [0, 2 pi) from a
                              hash of (seed, scanplane, index): reproducible
                              and thread-count independent.  0: phase 0.     */
    unsigned long long seed; /* phase seed (default 1)                       */
    int accelerate;        /* 1 (default): the exact hierarchical path
                              (occlude_fast.c, docs/occlude.md): a tree of
                              each scanplane's masks walked once per group
                              of nearby points.  0: the plain all-pairs loop,
                              every point against every mask (the reference;
                              identical output).                              */
    int scanplane_first;   /* a band of scanplanes: only lines        */
    int scanplane_count;   /* scanplane_first .. scanplane_first +
                              scanplane_count - 1 (clipped to the display)
                              get points and masks; the others stay empty.
                              count 0 (the default): every scanplane.  A
                              line's points do not depend on the band, so a
                              frame can be computed band by band with the
                              same result (docs/mpi.md, streaming).         */
} sp_occlude_opts;

/* The band of o on d as lines *j0..*j1 (j0 > j1 when it holds none). */
void sp_occlude_band(const sp_display *d, const sp_occlude_opts *o, int *j0, int *j1);

void sp_occlude_opts_default(sp_occlude_opts *o);

/* Counts of one run (all scanplanes together). */
typedef struct sp_occlude_stats {
    size_t points_edges;   /* after stage 1 (shared edges once, duplicates
                              at vertices merged)                          */
    size_t points_culled;  /* removed in stage 2                            */
    size_t points_dropped; /* removed in stage 6 (fully occluded)           */
    size_t points_out;     /* written in stage 7                            */
    size_t points_dense;   /* points emitted by dense objects (docs/dense.md:
                              after view-zone culling and the plane limit,
                              before stage 2)                                */
    size_t points_facets;  /* microfacet facets made (docs/facet.md), one per
                              facet and light, before stage 2                */
    size_t masks;          /* obstructor masks over all scanplanes          */
    size_t tests;          /* point-mask pairs examined in stage 5           */
    size_t shadows;        /* shadows inserted                               */
    size_t nodes;          /* fast path: mask-tree nodes visited (per group)  */
    size_t groups;         /* fast path: point groups walked                  */
    size_t scratch_bytes;  /* fast path: peak scratch memory of stages 5-7,
                              all threads (the output point set excluded)    */
    size_t points_aniso;   /* of points_dense, the emitters of anisotropic
                              objects (docs/anisotropic.md)                  */
    size_t aniso_knotted;  /* of those, the ones with knots (the others have
                              a constant amplitude: no highlight)            */
    size_t aniso_knots;    /* amplitude knots they hold                      */
    size_t points_cloud;   /* vertices of points objects (representation:
                              points) placed on a scanplane, before stage 2 */
} sp_occlude_stats;

/* An obstructor mask: the cross-section of one face with one scanplane. */
typedef struct sp_mask {
    double x0, z0, x1, z1; /* segment ends, mm                               */
    int polygon;           /* scene-global parent polygon id                 */
    int object;            /* parent mesh index                              */
    double nx, nz;         /* the polygon normal's x-z part, normalised
                              (0 0 for a horizontal face)                    */
} sp_mask;

/* Where a mask's ends lie on its face's edges: end k (x_k, z_k) is on the
 * mesh edge from vertex v[k][0] to v[k][1] (mesh-local indices) at
 * parameter t[k] from the first, end = P[v0] + t (P[v1] - P[v0]); a vertex
 * on the scanplane has v[k][0] == v[k][1] and t 0.  Lets dense surfaces
 * interpolate vertex normals (Phong) and find model-space positions. */
typedef struct sp_mask_edge {
    int v[2][2];
    double t[2];
} sp_mask_edge;

typedef struct sp_mask_line {
    int count, cap;
    sp_mask *v;            /* owned */
    sp_mask_edge *edge;    /* owned; edge[i] belongs to v[i] (sp_slice_masks
                              fills it; NULL in masks made by hand)          */
} sp_mask_line;

/* Masks of every scanplane: lines[j] is scanplane j. */
typedef struct sp_maskset {
    int nlines;
    sp_mask_line *lines;   /* owned */
} sp_maskset;

/* Frees everything; accepts NULL or a zeroed set. */
void sp_maskset_free(sp_maskset *m);

/*
 * Stage 1.  Points on the edges of meshes[0..nmeshes-1] (world space).
 * *out is initialised by the call with d->scanplanes lines (free with
 * sp_pointset_free); emitters have nregions = -1, polygon[0..1] = the parent
 * polygons (polygon[1] = -1 for an edge of one polygon only), object = mesh
 * index, amplitude and phase per the options.  Points of each line are sorted
 * by x (then z).  stats may be NULL.
 */
sp_status sp_slice_points(sp_context *ctx, const sp_display *d,
                          const sp_mesh *meshes, int nmeshes,
                          const sp_occlude_opts *o, sp_pointset *out,
                          sp_occlude_stats *stats);

/*
 * Stages 3 and 4.  Obstructor masks of every face in every scanplane it
 * crosses.  *out is initialised by the call (free with sp_maskset_free).
 * A face lying in a scanplane gives its boundary edges as masks.
 */
sp_status sp_slice_masks(sp_context *ctx, const sp_display *d,
                         const sp_mesh *meshes, int nmeshes,
                         const sp_occlude_opts *o, sp_maskset *out);

/* Stage 2, in place: removes unusable points.  stats may be NULL. */
sp_status sp_occlude_cull(sp_context *ctx, const sp_display *d,
                          const sp_occlude_opts *o, sp_pointset *ps,
                          sp_occlude_stats *stats);

/*
 * The shadow of one mask on the hologram line as seen from point (px, pz),
 * clipped to [h_lo, h_hi].  Returns 1 and sets [*s0, *s1] (s0 <= s1) when
 * there is one, 0 when none (mask behind the point, collinear with it within
 * eps, degenerate, or shadow outside [h_lo, h_hi]).  Own-polygon skipping is
 * the caller's business.  Pure function.
 */
int sp_mask_shadow(double px, double pz, const sp_mask *m, double h_lo,
                   double h_hi, double eps, double *s0, double *s1);

/*
 * Stage 5 for one emitter: its occluded list -- the union of the shadows of
 * masks[0..n-1] (own polygons skipped), seen from e's source ((x, z), or a
 * facet's centre), and, when e->nregions >= 0, of the parts of the hologram
 * outside e's input regions -- into *occluded (cleared first; caller owns
 * it), merged within merge_tol_mm.  The plain all-pairs loop.  Returns
 * SP_ERR_NOMEM on allocation failure.
 */
sp_status sp_occlude_point(const sp_display *d, const sp_emitter *e,
                           const sp_mask *masks, int n,
                           const sp_occlude_opts *o, sp_extent_list *occluded);

/*
 * Stages 5-7 for all lines: pts (from stages 1-2) against masks -> *out
 * (initialised by the call; free with sp_pointset_free) holding the visible
 * points in their input order, each a copy of its input emitter with
 * nregions >= 1 visible regions within its visibility span (the hologram,
 * or with range_only its contribution range, sp_emitter_range).
 * Input regions: an emitter with nregions >= 0 brings its visibility before
 * occlusion; its output regions are those regions minus the shadows (the
 * hologram outside them counts as occluded; nregions 0 drops it); -1 means
 * the whole line.  A facet is projected from its centre.  Own polygons
 * (polygon[0], polygon[1]) never occlude.  o->accelerate picks the fast
 * path or the all-pairs loop; both give the same output.  Parallel over
 * scanplanes (and within a scanplane when there are few); the output does
 * not depend on the thread count.  Regions live in out's per-line arenas.
 * masks may be NULL (no occluders).  stats may be NULL; its counts are
 * added to.
 */
sp_status sp_occlude_lines(sp_context *ctx, const sp_display *d,
                           const sp_pointset *pts, const sp_maskset *masks,
                           const sp_occlude_opts *o, sp_pointset *out,
                           sp_occlude_stats *stats);

/* All seven stages on world-space meshes.  *out initialised by the call. */
sp_status sp_occlude_meshes(sp_context *ctx, const sp_display *d,
                            const sp_mesh *meshes, int nmeshes,
                            const sp_occlude_opts *o, sp_pointset *out,
                            sp_occlude_stats *stats);

/*
 * Frame `frame` of a scene -> visible emitters.  Each object gives emitters
 * by its representation: wireframe objects points on their edges (stages 1
 * and 2), dense ones shaded points on their faces (dense.h), anisotropic
 * ones the same points with amplitudes that follow the eye (aniso.h;
 * microfacet objects are wireframes until their stage exists).  Every
 * object's faces are masks (stages 3-4) that occlude every point of its
 * scanplane (stages 5-7), except points of `occlusion: plane` objects,
 * which keep their polygon-plane limit only.  Wireframe points use o->seed
 * and o->random_phase, dense points the scene's random_seed and their
 * `surface:` keys.  d: the display to use (NULL: sc->display).  *out
 * initialised by the call; free with sp_pointset_free.
 */
sp_status sp_occlude_scene(sp_context *ctx, const sp_scene *sc,
                           const sp_display *d, int frame,
                           const sp_occlude_opts *o, sp_pointset *out,
                           sp_occlude_stats *stats);

SP_END_DECLS
#endif
