/*
 * scanplane.h -- the public interface of libscanplane.
 *
 * Scanplane computes the fringe patterns of horizontal-parallax-only (HPO)
 * holograms: a stack of independent 1-D hologram lines ("scanplanes"), each
 * receiving light only from the part of the scene in its own plane y = y_j.
 *
 * Conventions (every stage relies on them):
 *   - Right-handed frame: x to the viewer's right, y up, z toward the viewer.
 *   - The hologram lies in z = 0, centred on x = 0.  Sample i of N sits at
 *     x_i = (i - (N-1)/2) * pitch.  Scanplane j of M sits at
 *     y_j = ((M-1)/2 - j) * scanplane_spacing  (row 0 is the top line).
 *   - Scene points lie behind the hologram (z < 0).  Points with z >= 0 are
 *     rejected with SP_ERR_RANGE (real-image points are not supported).
 *   - Lengths in millimetres, phases in radians, angles in radians unless a
 *     name says _deg; the display's wavelength key is in nanometres.
 *   - Waves carry time dependence exp(-i w t).  A point (x0, z0) of amplitude
 *     a and phase phi has field O = a g(r) exp(+i (k r + phi)) on the line;
 *     the reference is R = A_R exp(+i k x sin(theta)), theta measured from
 *     the z axis toward +x.  Their interference term is
 *         2 Re(O R*) = 2 A_R a g(r) cos(k r + phi - k x sin(theta)).
 *
 * Ownership: a function that allocates says so above its prototype; every
 * *_free / *_destroy accepts NULL or a zeroed struct.
 * Errors: every fallible call returns sp_status; the message (with file:line
 * for input errors) is in ctx->error.  The library never aborts on bad input.
 */
#ifndef SCANPLANE_H
#define SCANPLANE_H

#include <stddef.h>
#include <stdio.h>

/*
 * The public API.  libscanplane is compiled with -fvisibility=hidden: the
 * shared library exports exactly the functions and variables declared
 * between SP_BEGIN_DECLS and SP_END_DECLS in the installed headers
 * (include/scanplane.h, include/scanplane/<stage>.h), with C linkage for
 * C++ callers.  A new public header wraps its declarations in the pair; a
 * function declared in a private header (src/) stays internal.  SP_API
 * exports one declaration outside such a block.  tests/install/
 * check_exports.py holds the exported symbols equal to the declared ones.
 */
#if defined(__GNUC__)
#define SP_API __attribute__((visibility("default")))
#define SP_VISIBILITY_PUSH_ _Pragma("GCC visibility push(default)")
#define SP_VISIBILITY_POP_ _Pragma("GCC visibility pop")
#else
#define SP_API
#define SP_VISIBILITY_PUSH_
#define SP_VISIBILITY_POP_
#endif
#ifdef __cplusplus
#define SP_BEGIN_DECLS SP_VISIBILITY_PUSH_ extern "C" {
#define SP_END_DECLS } SP_VISIBILITY_POP_
#else
#define SP_BEGIN_DECLS SP_VISIBILITY_PUSH_
#define SP_END_DECLS SP_VISIBILITY_POP_
#endif

/* The library's version, as "MAJOR.MINOR.PATCH" (SP_VERSION_STRING when the
 * program was compiled; sp_version() for the library actually loaded). */
#define SP_VERSION_MAJOR 0
#define SP_VERSION_MINOR 1
#define SP_VERSION_PATCH 0
#define SP_VERSION_STRING "0.1.0"

SP_BEGIN_DECLS

/* The version of the loaded library, "MAJOR.MINOR.PATCH"; static storage. */
const char *sp_version(void);

/* ------------------------------------------------------------------ */
/* Status and context                                                  */
/* ------------------------------------------------------------------ */

typedef enum sp_status {
    SP_OK = 0,
    SP_ERR_NOMEM,       /* allocation failed or a size overflowed      */
    SP_ERR_IO,          /* a file could not be opened, read or written */
    SP_ERR_PARSE,       /* malformed input file                         */
    SP_ERR_INVALID,     /* an argument or configuration value is wrong  */
    SP_ERR_RANGE,       /* a value is outside what can be computed      */
    SP_ERR_UNSUPPORTED, /* a feature or format that is not available    */
    SP_ERR_INTERNAL     /* a bug: an invariant did not hold             */
} sp_status;

const char *sp_strerror(sp_status s);

typedef enum sp_backend {
    SP_BACKEND_FAST = 0,  /* vectorised, float trig after double phase */
    SP_BACKEND_REFERENCE  /* plain double precision libm, obviously right */
} sp_backend;

/* Progress callback: stage name and fraction done in [0, 1]. */
typedef void (*sp_progress_fn)(void *user, const char *stage, double fraction);

#define SP_ERROR_MAX 1024

typedef struct sp_context sp_context;

/*
 * Limits on untrusted input (docs/robustness.md).  Model files and YAML/JSON
 * files are parsed by third-party libraries in a guarded child process
 * (src/core/guard.h) under the CPU and memory limits below; our own readers
 * enforce the size limits.  A field <= 0 means its default.  Set from the
 * command line with --limit KEY=VALUE (the keys are the field names).
 */
typedef struct sp_limits {
    double model_cpu_s;     /* CPU seconds to import one model file (30)       */
    double model_memory_mb; /* MiB one model import may allocate (4096)        */
    double yaml_cpu_s;      /* CPU seconds to parse one YAML/JSON file (10)    */
    double yaml_memory_mb;  /* MiB one YAML/JSON parse may allocate (1024)     */
    double yaml_file_mb;    /* largest YAML/JSON file, MiB (64)                */
    double point_line_mb;   /* longest point-file line, MiB (64: about 1.3e6
                               regions written at full precision)          */
    double point_count;     /* most points in one point file (2e7, ~3.4 GB) */
} sp_limits;

/* The defaults above. */
void sp_limits_default(sp_limits *l);
/* One limit from text ("model_cpu_s", "30"); SP_ERR_INVALID naming the key
 * (and suggesting the right spelling) for an unknown key or a value that is
 * not a positive number. */
sp_status sp_limits_set(sp_context *ctx, sp_limits *l, const char *key, const char *value);
/* The value in force for one field (its default when the field is <= 0). */
double sp_limit(const sp_limits *l, const double *field);

struct sp_guard;  /* a kept worker process (src/core/guard.c)         */
struct sp_commit; /* an open group of outputs (scanplane/encode.h)   */

/*
 * The context: options and the last error.  No global mutable state exists;
 * pass one context per thread of control.  Library code never writes the
 * error from inside a parallel region (errors are gathered and set after).
 */
struct sp_context {
    int threads;              /* 0: all cores                          */
    sp_backend backend;
    int quiet;                /* nonzero: no progress, no warnings      */
    sp_progress_fn progress;  /* may be NULL                            */
    void *progress_user;
    char error[SP_ERROR_MAX]; /* last error message, "" if none         */
    sp_limits limits;         /* untrusted-input limits (defaults set by
                                 sp_context_init)                       */
    struct sp_guard *guard;   /* NULL: each guarded call forks its own
                                 worker; else a kept one (sp_guard_keep) */
    struct sp_commit *commit; /* NULL, or the commit group that outputs
                                 join (sp_commit_begin)                 */
};

void sp_context_init(sp_context *ctx);

/* Keep one guarded worker process for ctx's guarded calls (model imports,
 * YAML parses) instead of forking one per call: for programs that load many
 * files (a fuzzer).  A crashed worker is replaced on the next call.
 * sp_guard_release ends it (safe when none is kept).  Not for concurrent use
 * from several threads. */
sp_status sp_guard_keep(sp_context *ctx);
void sp_guard_release(sp_context *ctx);

/* Record a formatted message in ctx->error and return s (so that callers can
 * write `return sp_fail(ctx, SP_ERR_PARSE, "%s:%d: ...", ...)`). */
sp_status sp_fail(sp_context *ctx, sp_status s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Print a warning to stderr unless ctx->quiet. */
void sp_warn(const sp_context *ctx, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Report progress through ctx->progress when set. */
void sp_progress(const sp_context *ctx, const char *stage, double fraction);

/* Number of threads the context asks for (resolves 0 to all cores). */
int sp_context_threads(const sp_context *ctx);

/* ------------------------------------------------------------------ */
/* Display configuration                                               */
/* ------------------------------------------------------------------ */

typedef enum sp_falloff {
    SP_FALLOFF_INVERSE_R = 0,  /* g(r) = 1/r (mm^-1), as in the seed   */
    SP_FALLOFF_INVERSE_SQRT_R, /* g(r) = 1/sqrt(r): a 2-D (cylindrical) wave */
    SP_FALLOFF_NONE            /* g(r) = 1                               */
} sp_falloff;

typedef enum sp_intensity {
    SP_INTENSITY_BIPOLAR = 0, /* the interference term 2 Re(O R*) only */
    SP_INTENSITY_FULL         /* |O + R|^2                              */
} sp_intensity;

typedef enum sp_nyquist {
    SP_NYQUIST_SEED = 0,      /* |f| <= 1/(2 pitch)                     */
    SP_NYQUIST_SINGLE_SIDEBAND /* 0 <= f <= 1/(2 pitch)                  */
} sp_nyquist;

/*
 * The display.  Field names follow the configuration keys (units in the
 * names); see README "Display configuration".
 */
typedef struct sp_display {
    int scanplanes;              /* number of hologram lines (rows)        */
    int samples;                 /* samples per line                       */
    double pitch_mm;             /* sample spacing                         */
    double wavelength_nm;
    double reference_angle_deg;  /* from the z axis toward +x              */
    double scanplane_spacing_mm; /* vertical distance between lines        */
    double viewer_distance_mm;   /* nominal eye distance in front (z > 0)  */
    sp_falloff falloff;
    sp_intensity intensity;
    double reference_amplitude;  /* A_R                                    */
    sp_nyquist nyquist;
} sp_display;

/* MIT Mark I, 64 lines, clean fringes (the default = preset "mark1"):
 * nyquist single_sideband, reference_angle_deg =
 * sp_display_centred_reference_deg (-9.1024 degrees). */
void sp_display_default(sp_display *d);

/* Presets: "mark1" (= default), "mark1-192", "mark2": single-sideband with
 * the band centred (clean views); "mark1-seed", "mark1-192-seed",
 * "mark2-seed": the same geometry with the seed's rule (nyquist seed,
 * reference at 0 degrees: what the seed computed; the twin overlaps). */
sp_status sp_display_preset(sp_context *ctx, sp_display *d, const char *name);

/* The reference angle (degrees) that centres the single-sideband band on
 * the hologram normal: -asin(lambda / (4 pitch)); 0 if lambda >= 4 pitch. */
double sp_display_centred_reference_deg(const sp_display *d);

/* Set one key from text, as from --set KEY=VALUE.  Unknown keys and
 * unparsable values are SP_ERR_INVALID naming the key.  The key "preset"
 * loads a preset. */
sp_status sp_display_set(sp_context *ctx, sp_display *d, const char *key,
                         const char *value);

/* Check a display for nonsense (zero samples, negative pitch, a reference
 * angle that leaves no usable frequency band...).  Names the key. */
sp_status sp_display_validate(sp_context *ctx, const sp_display *d);

/* Load a YAML or JSON file whose top level holds a `display:` mapping
 * (a bare mapping of display keys is accepted too).  Keys not given keep the
 * value already in *d.  Errors carry file:line:column. */
sp_status sp_display_load(sp_context *ctx, sp_display *d, const char *path);

/* Write the display as a JSON object (the configuration keys) to f, with
 * `indent` spaces before each key and indent - 2 before the closing brace
 * (an object nested one level in a 2-space-indented document).  Readable back by sp_display_load when
 * wrapped as {"display": ...}. */
void sp_display_write_json(const sp_display *d, FILE *f, int indent);

/* Geometry helpers. */
double sp_display_k(const sp_display *d);          /* 2 pi / lambda, rad/mm */
double sp_display_lambda_mm(const sp_display *d);
double sp_display_sample_x(const sp_display *d, int i);    /* mm */
double sp_display_scanplane_y(const sp_display *d, int j); /* mm */
/* Hologram extent [-N pitch / 2, +N pitch / 2]: the outer edges of the
 * first and last sample cells.  Regions and shadows are clipped to it. */
void sp_display_extent(const sp_display *d, double *x_lo, double *x_hi);

/*
 * The anti-aliasing interval of a point (x0, z0), z0 < 0: the x on the line
 * (unbounded, not clipped to the hologram) where the local fringe frequency
 *     f(x) = (1/lambda) ((x - x0)/r - sin(theta)),  r = |(x - x0, z0)|
 * obeys the display's Nyquist policy.  With s = (x - x0)/r the condition is
 * s in [s_lo, s_hi], and x = x0 + |z0| s / sqrt(1 - s^2): a closed form for
 * any theta.  Unbounded ends come back as -HUGE_VAL / +HUGE_VAL.  Returns 0
 * when the interval is empty (only possible for a display that fails
 * validation), 1 otherwise.
 */
int sp_nyquist_interval(const sp_display *d, double x0, double z0,
                        double *x_lo, double *x_hi);

/* ------------------------------------------------------------------ */
/* Run extents: sorted, disjoint [start, end] intervals on the line    */
/* ------------------------------------------------------------------ */

typedef struct sp_extent {
    double start, end; /* mm on the hologram line, start <= end */
} sp_extent;

typedef struct sp_extent_list {
    int count, cap;
    sp_extent *v; /* owned; sorted by start, pairwise disjoint */
} sp_extent_list;

void sp_extents_init(sp_extent_list *l);
void sp_extents_free(sp_extent_list *l);
void sp_extents_clear(sp_extent_list *l);
/* Union-insert [start, end]: the seed's four cases (disjoint, straddling,
 * linking, overlapping one end).  Intervals that touch within `tol` mm are
 * merged, so the list stays minimal.  A reversed interval is swapped. */
sp_status sp_extents_insert(sp_extent_list *l, double start, double end,
                            double tol);
/* out = [lo, hi] minus l (out is cleared first). */
sp_status sp_extents_complement(const sp_extent_list *l, double lo, double hi,
                                sp_extent_list *out);
/* out = l intersected with r[0..n-1] (sorted, disjoint); out is cleared
 * first.  Pieces of zero length are dropped. */
sp_status sp_extents_intersect(const sp_extent_list *l, const sp_extent *r, int n,
                               sp_extent_list *out);
/* 1 when one extent of l contains [lo, hi] (within tol). */
int sp_extents_covers(const sp_extent_list *l, double lo, double hi,
                      double tol);

/* ------------------------------------------------------------------ */
/* Emitters and point sets                                             */
/* ------------------------------------------------------------------ */

typedef struct sp_emitter sp_emitter;

/*
 * An amplitude function evaluated over a run of samples: out[i] = amplitude
 * at x = x_first + i dx (mm), for i < n.  Called from worker threads: it must
 * only read e and params.  (x_lo, x_hi) is the emitter's contribution range
 * (see below).
 */
typedef void (*sp_amp_fill_fn)(const sp_emitter *e, const void *params,
                               double x_lo, double x_hi, double x_first,
                               double dx, int n, float *out);

typedef enum sp_amp_kind {
    SP_AMP_CONSTANT = 0, /* e->amplitude everywhere                           */
    SP_AMP_LINEAR,       /* e->amplitude at x_lo, amp.a_end at x_hi, linear    */
    SP_AMP_CUSTOM,       /* amp.fill(e, amp.params, ...)                       */
    SP_AMP_KNOTS         /* amp.knots[0..nknots-1] (nknots >= 2) at evenly
                            spaced x across the contribution range, knot 0 at
                            x_lo and the last at x_hi, interpolated between
                            them (docs/fringe.md); e->amplitude is ignored    */
} sp_amp_kind;

typedef struct sp_amplitude {
    sp_amp_kind kind;
    int nknots;          /* SP_AMP_KNOTS only */
    double a_end;        /* SP_AMP_LINEAR only */
    sp_amp_fill_fn fill; /* SP_AMP_CUSTOM only */
    const void *params;  /* SP_AMP_CUSTOM only; not owned */
    const double *knots; /* SP_AMP_KNOTS only; in a point set, owned by its
                            line's arena (sp_pointset_add copies them)     */
} sp_amplitude;

/*
 * The SP_AMP_KNOTS interpolant (docs/fringe.md "Knotted amplitudes"): the
 * amplitude at fraction w of the contribution range (0 at x_lo, 1 at x_hi)
 * of knots[0..nknots-1] -- a uniform cubic Hermite spline through the knots
 * with central-difference slopes and one-sided second-order slopes at the
 * ends (the straight line for 2 knots).  NaN for fewer than 2 knots.
 */
double sp_amp_knots_eval(const double *knots, int nknots, double w);
/* Its error bound for knots sampled from a smooth amplitude f across a
 * range of range_mm: D^3/12 max|f'''| + D^4/384 max|f''''| with D =
 * range_mm / (nknots - 1) (derivatives per mm; docs/fringe.md). */
double sp_amp_knots_error_bound(int nknots, double range_mm, double max_d3,
                                double max_d4);

/* What kind of source an emitter is. */
typedef enum sp_emitter_kind {
    SP_EMIT_POINT = 0,   /* a point source at (x, z)                          */
    SP_EMIT_FACET        /* a uniformly radiating straight facet from end 1
                            (x, z) to end 2 (x2, z2), total amplitude
                            `amplitude`, with a linear phase `tilt` along it
                            (docs/facet.md)                                   */
} sp_emitter_kind;

/*
 * A point source in one scanplane.  Its contribution range is its Nyquist
 * interval clipped to the hologram extent; it is summed over that range
 * intersected with its visible regions.
 */
struct sp_emitter {
    double x, z;       /* mm; z < 0                                      */
    double amplitude;  /* a (at x_lo for SP_AMP_LINEAR)                  */
    double phase;      /* phi, rad                                       */
    sp_amplitude amp;
    int nregions;      /* -1: visible over the whole line; 0: nowhere   */
    sp_extent *regions;/* nregions visible intervals (hologram x, mm),
                          sorted and disjoint; in a point set, owned by
                          its line's arena                                */
    int polygon[2];    /* parent polygon ids (scene-global), -1 if none  */
    int object;        /* parent object index, -1 if none                */
    double y;          /* the scanplane's y (mm), for 3-D shading and
                          lights; 0 when unknown                          */
    double nx, ny, nz; /* optional 3-D unit surface normal; 0 0 0: none  */
    sp_emitter_kind kind;
    double x2, z2;     /* SP_EMIT_FACET: the second end, mm              */
    double tilt;       /* SP_EMIT_FACET: phase added linearly along the
                          facet, 0 at end 1 and tilt (rad) at end 2       */
};

/* Storage for the regions and knots of one line's emitters: a chain of
 * blocks, so that pointers into it stay valid as it grows (pointset.c). */
typedef struct sp_arena_block sp_arena_block;

/* The emitters of one scanplane. */
typedef struct sp_line {
    int count, cap;
    sp_emitter *pts;
    sp_arena_block *arena; /* owned; NULL until something is stored       */
} sp_line;


/* Emitters of all scanplanes: lines[j] is scanplane j (row j). */
typedef struct sp_pointset {
    int nlines;
    sp_line *lines;
} sp_pointset;

/* Allocates nlines empty lines; free with sp_pointset_free. */
sp_status sp_pointset_init(sp_pointset *ps, int nlines);
void sp_pointset_free(sp_pointset *ps);
/* Grow to at least nlines lines (new ones empty). */
sp_status sp_pointset_reserve_lines(sp_pointset *ps, int nlines);
/* Append a copy of *e to line j; e->nregions regions (and, for
 * SP_AMP_KNOTS, e->amp.nknots knots) are copied into the line's arena (the
 * caller keeps its own arrays). */
sp_status sp_pointset_add(sp_pointset *ps, int j, const sp_emitter *e);
/* Copy n bytes (8-byte aligned) into line j's arena; NULL when out of
 * memory.  The copy lives until sp_pointset_free. */
void *sp_pointset_store(sp_pointset *ps, int j, const void *src, size_t n);
/* A constant-amplitude emitter visible over the whole line. */
sp_emitter sp_emitter_make(double x, double z, double amplitude, double phase);
/* Total number of emitters. */
size_t sp_pointset_count(const sp_pointset *ps);

/* The contribution range of e (Nyquist interval clipped to the hologram);
 * returns 0 when empty. */
int sp_emitter_range(const sp_display *d, const sp_emitter *e, double *x_lo,
                     double *x_hi);

/* ------------------------------------------------------------------ */
/* Point files ("Hiroshified" text, see README "Point files")          */
/* ------------------------------------------------------------------ */

/* Read a point file into *ps (initialised by the call; free with
 * sp_pointset_free).  Errors name file:line:field and the reason. */
sp_status sp_hiro_read(sp_context *ctx, const char *path, sp_pointset *ps);
/* Where the points of a point file came from: line[j][i] is the 1-based
 * line of the file that gave point i of scanplane j (for errors found
 * later, at the fringe stage). */
typedef struct sp_hiro_origin {
    int nlines;
    long **line;
    int *count, *cap;
} sp_hiro_origin;
/* sp_hiro_read that also fills *origin (allocated by the call; free with
 * sp_hiro_origin_free, also safe after a failure).  origin may be NULL. */
sp_status sp_hiro_read_origin(sp_context *ctx, const char *path, sp_pointset *ps,
                              sp_hiro_origin *origin);
/* The line of point i of scanplane j; 0 when unknown. */
long sp_hiro_origin_line(const sp_hiro_origin *o, int j, int i);
void sp_hiro_origin_free(sp_hiro_origin *o);
/* Same, from an open stream; `name` is used in messages. */
sp_status sp_hiro_read_stream(sp_context *ctx, FILE *f, const char *name,
                              sp_pointset *ps);
/* Write *ps atomically (temp file + rename).  strict != 0 writes the
 * seed's format only (no comments, no scanplane directives, no amplitude
 * functions: an error if they would be needed). */
sp_status sp_hiro_write(sp_context *ctx, const char *path,
                        const sp_pointset *ps, int strict);
sp_status sp_hiro_write_stream(sp_context *ctx, FILE *f, const char *name,
                               const sp_pointset *ps, int strict);

/* ------------------------------------------------------------------ */
/* Fringe computation                                                  */
/* ------------------------------------------------------------------ */

/*
 * One scanplane: out[i] for i < d->samples.
 *   bipolar: out = 2 A_R Re(U),            U = sum of O R* / A_R
 *   full:    out = |U|^2 + A_R^2 + 2 A_R Re(U)
 * Thread-safe on separate outputs.  Emitters with z >= 0 are an error.
 */
sp_status sp_fringe_line(sp_context *ctx, const sp_display *d,
                         const sp_line *line, sp_backend backend, double *out);

/*
 * All scanplanes into frame[j * samples + i] (row 0 = top scanplane), in
 * parallel over lines with ctx->threads threads.  ps->nlines may be smaller
 * than d->scanplanes (missing lines are empty) but not larger.
 */
sp_status sp_fringe_frame(sp_context *ctx, const sp_display *d,
                          const sp_pointset *ps, float *frame);

/*
 * The object field of one scanplane before interference, for other
 * holography tools (docs/fringe.md "Object field"):
 *     U(x_i) = sum_e a_e(x_i) g(r) exp(+i (k r + phi_e)),
 * each emitter summed over the same samples as in sp_fringe_line (its
 * contribution range intersected with its visible regions), but WITHOUT the
 * reference's factor exp(-i k x_i sin(theta)) that the fringe folds in: the
 * bipolar fringe is 2 A_R Re(U(x_i) exp(-i k x_i sin(theta))).  re[i] and
 * im[i] for i < d->samples.  Thread-safe on separate outputs.
 */
sp_status sp_fringe_field_line(sp_context *ctx, const sp_display *d,
                               const sp_line *line, sp_backend backend, double *re,
                               double *im);

/*
 * All scanplanes: field[2 (j samples + i)] = Re U, field[2 (j samples + i) + 1]
 * = Im U (the complex64 layout; row 0 = top scanplane), in parallel over
 * lines with ctx->threads threads and ctx->backend.  ps as sp_fringe_frame.
 */
sp_status sp_fringe_field_frame(sp_context *ctx, const sp_display *d,
                                const sp_pointset *ps, float *field);

SP_END_DECLS

/* Stage interfaces, one header each (input -> output in its first comment). */
#include "scanplane/encode.h"  /* fringe frames -> npy / png / raw + sidecar */
#include "scanplane/facet.h"   /* microfacets: facet field, distributions    */
#include "scanplane/scene.h"   /* scene files, meshes, transforms, animation */
#include "scanplane/preview.h" /* scene -> 2-D preview image                 */
#include "scanplane/occlude.h" /* scene -> emitters with visible regions     */
#include "scanplane/view.h"    /* fringe -> simulated eye images             */
#include "scanplane/shade.h"   /* point, normal, material, lights -> intensity */
#include "scanplane/aniso.h"   /* anisotropic points: amplitude knots per view */
#include "scanplane/dense.h"   /* dense objects -> shaded points with regions  */
#include "scanplane/flat.h"    /* one handle, flat arrays: for ctypes/FFI    */
#include "scanplane/stream.h"  /* a frame band by band: rows of the fringe */

#endif /* SCANPLANE_H */
