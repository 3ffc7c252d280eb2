/*
 * flat.h -- a flat interface for callers through a foreign-function layer
 * (Python's ctypes: python/scanplane, docs/python.md): one opaque handle
 * holding a context, a display, a scene, a point set, a fringe frame, a view
 * image and the last error message.  Only ints, longs, doubles, strings and
 * caller-allocated arrays cross it, so no struct layout has to be mirrored
 * in another language, and fields added to the library's structs change
 * nothing here.
 *
 * Pattern: sp_flat_new; set display keys and options; read, occlude or give
 * points; ask for the sizes; allocate; copy out; sp_flat_free.  Every call
 * returning int returns an sp_status (0 = SP_OK); after a failure
 * sp_flat_error(h) holds the library's message (file:line and reason for
 * input errors), and what the handle held before the call is unchanged
 * unless the call says otherwise.  One handle per thread; handles share
 * nothing.
 *
 * Arrays (row-major, C order):
 *   points   npoints x 5 doubles, rows (scanplane, x_mm, z_mm, phase_rad,
 *            amplitude): the point file's columns (README "Point files");
 *            the scanplane column holds whole numbers; rows in scanplane
 *            order, file order within one.
 *   nreg     npoints ints: a point's count of visible regions (-1: visible
 *            over the whole line, 0: nowhere, k > 0: the next k rows of
 *            `regions`).
 *   regions  nregions x 2 doubles (start_mm, end_mm), hologram x, the
 *            regions of the points in row order.
 *   a_end    npoints doubles: for an amplitude linear across the point's
 *            contribution range, its value at the high-x end (the
 *            `amplitude` column is the low-x end); NaN for a constant one.
 *   frame    scanplanes x samples floats, row 0 = the top scanplane (as
 *            sp_fringe_frame).
 *   image    rows x cols floats (the view image, as sp_view_render).
 */
#ifndef SCANPLANE_FLAT_H
#define SCANPLANE_FLAT_H

#include "../scanplane.h"

SP_BEGIN_DECLS

typedef struct sp_flat sp_flat;

/* A new handle: default display (sp_display_default), default context
 * (all cores, fast backend), default occlusion and view options.  NULL when
 * out of memory.  Free with sp_flat_free (accepts NULL). */
sp_flat *sp_flat_new(void);
void sp_flat_free(sp_flat *h);

/* The last error message, "" when none; owned by h, valid until the next
 * call on h.  NULL h gives "no handle". */
const char *sp_flat_error(const sp_flat *h);

/* ---------------------------------------------------------------- */
/* Display                                                           */
/* ---------------------------------------------------------------- */

/* Back to the default display. */
int sp_flat_display_reset(sp_flat *h);
/* One display key as text (sp_display_set; "preset" loads a preset, so
 * set it before the other keys). */
int sp_flat_display_set(sp_flat *h, const char *key, const char *value);
/* A display file (sp_display_load) over the current display. */
int sp_flat_display_load(sp_flat *h, const char *path);
/* Validate the display and give its frame size. */
int sp_flat_display_shape(sp_flat *h, int *scanplanes, int *samples);
/* The display as a JSON object of its keys (sp_display_write_json); owned
 * by h, valid until the next call on h; NULL when out of memory (the
 * error says so). */
const char *sp_flat_display_json(sp_flat *h);

/* ---------------------------------------------------------------- */
/* Options, by name, value as text                                   */
/* ---------------------------------------------------------------- */

/* Context: "threads" (0: all cores; 0..1024), "backend" (fast |
 * reference), "quiet" (0 | 1: no warnings on stderr). */
int sp_flat_option(sp_flat *h, const char *key, const char *value);
/* Occlusion (sp_occlude_opts fields): backface_cull, z_min_mm, z_max_mm,
 * x_min_mm, x_max_mm, merge_tol_mm, range_only, geom_eps_mm, amplitude,
 * random_phase, seed, accelerate.  Booleans are 0 or 1. */
int sp_flat_occlude_option(sp_flat *h, const char *key, const char *value);
/* View (sp_view_opts fields): eye_x_mm, eye_z_mm, focus_mm, pupil_mm,
 * columns, x_min_mm, x_max_mm, virtual_only. */
int sp_flat_view_option(sp_flat *h, const char *key, const char *value);
/* Back to the defaults (sp_occlude_opts_default, sp_view_opts_default). */
void sp_flat_options_reset(sp_flat *h);

/* ---------------------------------------------------------------- */
/* Points                                                            */
/* ---------------------------------------------------------------- */

/* Read a point file into the handle's point set (replacing it). */
int sp_flat_points_read(sp_flat *h, const char *path);
/* Load a scene file (NULL or "": the built-in tumbling cubes); the
 * handle's display becomes the scene's (set keys after this call to
 * override it).  *frames (may be NULL) = its animation frame count. */
int sp_flat_scene_load(sp_flat *h, const char *path, int *frames);
/* OccFilt on frame `frame` of the loaded scene with the handle's display
 * and occlusion options (sp_occlude_scene): the visible points become the
 * handle's point set. */
int sp_flat_occlude(sp_flat *h, int frame);
/* Sizes of the handle's point set: rows and total regions. */
int sp_flat_points_count(sp_flat *h, long *npoints, long *nregions);
/* Copy the point set out into arrays sized by sp_flat_points_count
 * (nreg, regions and a_end may be NULL to skip them).  SP_ERR_UNSUPPORTED
 * for an emitter the arrays cannot describe (knot or custom amplitude, a
 * facet), naming it. */
int sp_flat_points_get(sp_flat *h, double *points, int *nreg,
                       double *regions, double *a_end);
/* Replace the point set by arrays as above.  nreg NULL: every point
 * visible over the whole line (regions ignored); a_end NULL: constant
 * amplitudes.  Checks the scanplane column (a whole number in
 * [0, 65535]), finite values, region counts and their total. */
int sp_flat_points_set(sp_flat *h, const double *points, long npoints,
                       const int *nreg, const double *regions, long nregions,
                       const double *a_end);

/* ---------------------------------------------------------------- */
/* Fringes and views                                                 */
/* ---------------------------------------------------------------- */

/* The fringe of the point set on the display (sp_fringe_frame) into
 * frame, which holds n floats: n must be scanplanes x samples.  Points in
 * scanplanes the display does not have are an error. */
int sp_flat_fringe(sp_flat *h, float *frame, long n);
/* Read a fringe file (sp_fringe_read: .npy, .png, .raw with its sidecar)
 * into the handle; the display becomes the file's.  *rows, *cols its
 * size; copy it out with sp_flat_fringe_get. */
int sp_flat_fringe_read(sp_flat *h, const char *path, int *rows, int *cols);
int sp_flat_fringe_get(sp_flat *h, float *frame, long n);
/* One eye view (sp_view_render) of `frame` (rows x cols floats, which must
 * be the display's scanplanes x samples) with the view options; the image
 * stays in the handle: *out_rows, *out_cols its size. */
int sp_flat_view(sp_flat *h, const float *frame, int rows, int cols,
                 int *out_rows, int *out_cols);
/* Copy the view image (n = rows x cols floats) and, where not NULL, its
 * column span: column c is centred at x_min + (c + 0.5) (x_max - x_min) /
 * cols on the focus plane; eye[0..3] = eye_x_mm, eye_z_mm, focus_mm,
 * pupil_mm as used (defaults resolved). */
int sp_flat_view_get(sp_flat *h, float *image, long n, double *x_min_mm,
                     double *x_max_mm, double *eye);

SP_END_DECLS
#endif
