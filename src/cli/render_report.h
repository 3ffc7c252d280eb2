/*
 * render_report.h -- the HTML report of `scanplane render` (index.html in
 * the output directory; render_report.c) and the view stage of render that
 * feeds it (render_views.c).  CLI-internal.
 *
 * The report is self-contained: one HTML file with its style and script
 * inline, images by relative path (the files render writes beside it), no
 * network.  Per frame: the preview beside the reconstruction from the
 * view-zone centre, the eye sweep with a slider (each view's eye position,
 * focus and pupil written beside it), the occlusion statistics; for the run:
 * the display parameters and the stage timings.  It is written once, at the
 * end of a successful run (atomically); a run that fails leaves none.
 */
#ifndef SP_CLI_RENDER_REPORT_H
#define SP_CLI_RENDER_REPORT_H

#include "scanplane.h"
#include "scanplane/view.h"

/* Stages timed per frame, in the report's column order. */
typedef enum sp_rr_stage {
    SP_RR_OCCLUDE = 0, /* slice + OccFilt                   */
    SP_RR_POINTS,      /* the point file                    */
    SP_RR_FRINGE,      /* the fringe computation            */
    SP_RR_ENCODE,      /* npy / png / raw fringe files      */
    SP_RR_PREVIEW,     /* the 2-D preview                   */
    SP_RR_VIEWS,       /* the eye sweep, its PNGs and GIF   */
    SP_RR_NSTAGES
} sp_rr_stage;

typedef struct sp_render_report sp_render_report;

/* Monotonic seconds, for stage timings. */
double sp_rr_now(void);

/* A report for outdir (scene: its file, or NULL for the built-in scene). */
sp_status sp_rr_create(sp_context *ctx, sp_render_report **r, const char *outdir,
                       const char *scene, const sp_display *d, int view_count);
void sp_rr_free(sp_render_report *r);

/* Start frame f (subsequent calls describe it). */
sp_status sp_rr_frame(sp_context *ctx, sp_render_report *r, int f);
void sp_rr_stage_time(sp_render_report *r, sp_rr_stage s, double seconds);
/* The frame's occlusion statistics line (plain text). */
void sp_rr_stats(sp_render_report *r, const char *text);
/* The preview file (a path under outdir). */
void sp_rr_preview(sp_render_report *r, const char *path);
/* Why the frame has no views ("no visible points", ...). */
void sp_rr_no_views(sp_render_report *r, const char *why);

/* The frame's eye sweep: n images written as pngs[i] (paths under
 * outdir); eye `centre` (the one nearest the view-zone centre) also written
 * as centre_png, the reconstruction; the animation gif; the tone (white,
 * gamma) they were all written with. */
sp_status sp_rr_views(sp_context *ctx, sp_render_report *r, const sp_view_image *ims, int n,
                      char *const *pngs, int centre, const char *centre_png, const char *gif,
                      double white, double gamma);

/* Write outdir/index.html (atomic). */
sp_status sp_rr_write(sp_context *ctx, const sp_render_report *r);

/* A distributed run (MPI, docs/mpi.md): the frames of r as bytes for
 * another process (*buf malloc'd); the frames packed by another process
 * added to r, which keeps its frames in frame order; and the collective
 * step that brings every process's frames into rank 0's report
 * (render_par.c). */
sp_status sp_rr_pack(sp_context *ctx, const sp_render_report *r, char **buf, size_t *len);
sp_status sp_rr_merge(sp_context *ctx, sp_render_report *r, const char *buf, size_t len);
sp_status sp_rr_gather(sp_context *ctx, sp_render_report *r);

/* A frame of `render --stream` (render_stream.c): occlusion, point file
 * stem.hiro and fringe files stem.<each of formats> (encoded by eo) band by
 * band, with the bytes of the whole-frame render; *st the whole frame's
 * statistics. */
sp_status sp_render_stream_frame(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                                 const sp_occlude_opts *o, int frame, const char *stem,
                                 const char *formats, const sp_encode_opts *eo,
                                 sp_occlude_stats *st);

/* The statistics of two bands summed into *t (render_stream.c). */
void sp_cli_add_stats(sp_occlude_stats *t, const sp_occlude_stats *b);

/* A frame of `mpirun -np N render` shared by all N processes, used when
 * there are fewer frames than processes (render_share.c): collective.  On
 * rank 0 it writes stem.hiro and, with formats (--stream), the fringe
 * files band by band, or else puts the frame's rows into fr; *st, *depth
 * (the mean z of the visible points, 0 when none) and *points are the
 * frame's on rank 0. */
sp_status sp_render_share_frame(sp_context *ctx, const sp_scene *sc, const sp_display *d,
                                const sp_occlude_opts *o, int frame, const char *stem,
                                const char *formats, const sp_encode_opts *eo, float *fr,
                                sp_occlude_stats *st, double *depth, size_t *points);

/* The view stage of render (render_views.c): the sweep of `count` eyes
 * across the view zone focused at `focus`, written as
 *   view_NNNN.gif (animation), view_eyeKK_NNNN.png (+ .json) for each eye,
 *   view_NNNN.png (+ .json): the eye at the zone centre (or the nearest),
 * in the default tone, and entered in the report (r may be NULL).  A
 * display whose view zone is narrower than the pupil gets a warning, no
 * views. */
sp_status sp_render_views(sp_context *ctx, const sp_display *d, const float *fr, double focus,
                          int count, const char *outdir, int frame, sp_render_report *r);

#endif
