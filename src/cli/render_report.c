/*
 * render_report.c -- index.html of `scanplane render` (render_report.h).
 *
 * One self-contained HTML5 file: inline style and script, images by
 * relative path (the files render writes beside it), no network, no
 * external fonts.  Each frame's sweep is a <script type="application/json">
 * list of views (file, eye x and z, focus, pupil); a range input picks the
 * view, and the script swaps the <img> and rewrites its caption.  Without
 * script the page still shows the preview, the reconstruction and the
 * centre view of each sweep.  Written atomically at the end of a run.
 */
#include "cli/render_report.h"
#include "scanplane/encode.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct rr_view {
    char *png;
    double x, z, focus, pupil;
    int twin;
} rr_view;

typedef struct rr_frame {
    int frame;
    char *stats, *preview, *centre, *gif, *no_views;
    double t[SP_RR_NSTAGES];
    int timed[SP_RR_NSTAGES];
    int nviews, centre_index;
    rr_view *views;
    double white, gamma;
    int twin, virtual_only;
} rr_frame;

struct sp_render_report {
    char *outdir, *scene;
    sp_display d;
    int view_count;
    int n, cap;
    rr_frame *f;
    double t0;
};

static const char *const STAGE_NAMES[SP_RR_NSTAGES] = {
    "occlusion", "point file", "fringe", "encode", "preview", "views"};

double sp_rr_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static char *dup_str(const char *s)
{
    if (!s)
        return NULL;
    char *d = malloc(strlen(s) + 1);
    if (d)
        strcpy(d, s);
    return d;
}

/* The file name relative to the output directory (render writes every
 * file directly in it). */
static char *relative(const sp_render_report *r, const char *path)
{
    size_t n = strlen(r->outdir);
    if (!strncmp(path, r->outdir, n) && path[n] == '/')
        return dup_str(path + n + 1);
    const char *slash = strrchr(path, '/');
    return dup_str(slash ? slash + 1 : path);
}

sp_status sp_rr_create(sp_context *ctx, sp_render_report **out, const char *outdir,
                       const char *scene, const sp_display *d, int view_count)
{
    sp_render_report *r = calloc(1, sizeof *r);
    *out = NULL;
    if (!r || !(r->outdir = dup_str(outdir)) ||
        !(r->scene = dup_str(scene ? scene : "built-in scene (tumbling cubes)"))) {
        sp_rr_free(r);
        return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory (report)");
    }
    size_t n = strlen(r->outdir);
    while (n > 1 && r->outdir[n - 1] == '/')
        r->outdir[--n] = '\0';
    r->d = *d;
    r->view_count = view_count;
    r->t0 = sp_rr_now();
    *out = r;
    return SP_OK;
}

static void frame_free(rr_frame *f)
{
    free(f->stats);
    free(f->preview);
    free(f->centre);
    free(f->gif);
    free(f->no_views);
    for (int i = 0; i < f->nviews; i++)
        free(f->views[i].png);
    free(f->views);
}

void sp_rr_free(sp_render_report *r)
{
    if (!r)
        return;
    for (int i = 0; i < r->n; i++)
        frame_free(&r->f[i]);
    free(r->f);
    free(r->outdir);
    free(r->scene);
    free(r);
}

sp_status sp_rr_frame(sp_context *ctx, sp_render_report *r, int f)
{
    if (r->n == r->cap) {
        int cap = r->cap ? 2 * r->cap : 16;
        rr_frame *g = realloc(r->f, sizeof *g * (size_t)cap);
        if (!g)
            return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory (report)");
        r->f = g;
        r->cap = cap;
    }
    memset(&r->f[r->n], 0, sizeof r->f[r->n]);
    r->f[r->n++].frame = f;
    return SP_OK;
}

static rr_frame *current(sp_render_report *r) { return r->n ? &r->f[r->n - 1] : NULL; }

void sp_rr_stage_time(sp_render_report *r, sp_rr_stage s, double seconds)
{
    rr_frame *f = current(r);
    if (f && (unsigned)s < SP_RR_NSTAGES) {
        f->t[s] += seconds;
        f->timed[s] = 1;
    }
}

static void set_text(char **slot, const char *text)
{
    free(*slot);
    *slot = dup_str(text);
}

void sp_rr_stats(sp_render_report *r, const char *text)
{
    if (current(r))
        set_text(&current(r)->stats, text);
}

void sp_rr_preview(sp_render_report *r, const char *path)
{
    rr_frame *f = current(r);
    if (f) {
        free(f->preview);
        f->preview = relative(r, path);
    }
}

void sp_rr_no_views(sp_render_report *r, const char *why)
{
    if (current(r))
        set_text(&current(r)->no_views, why);
}

sp_status sp_rr_views(sp_context *ctx, sp_render_report *r, const sp_view_image *ims, int n,
                      char *const *pngs, int centre, const char *centre_png, const char *gif,
                      double white, double gamma)
{
    rr_frame *f = current(r);
    if (!f)
        return sp_fail(ctx, SP_ERR_INTERNAL, "render report: views before a frame");
    f->views = calloc((size_t)n, sizeof *f->views);
    if (!f->views)
        return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory (report)");
    f->nviews = n;
    for (int i = 0; i < n; i++) {
        rr_view *v = &f->views[i];
        v->png = relative(r, pngs[i]);
        v->x = ims[i].eye_x_mm;
        v->z = ims[i].eye_z_mm;
        v->focus = ims[i].focus_mm;
        v->pupil = ims[i].pupil_mm;
        v->twin = ims[i].twin_visible;
        f->twin |= v->twin;
        f->virtual_only = ims[i].virtual_only;
        if (!v->png)
            return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory (report)");
    }
    f->centre_index = centre;
    f->centre = relative(r, centre_png);
    f->gif = relative(r, gif);
    f->white = white;
    f->gamma = gamma;
    return f->centre && f->gif ? SP_OK
                               : sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory (report)");
}

/* ------------------------------------------------------------------ */
/* HTML                                                                 */
/* ------------------------------------------------------------------ */

static void put_escaped(FILE *o, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", o); break;
        case '<': fputs("&lt;", o); break;
        case '>': fputs("&gt;", o); break;
        case '"': fputs("&quot;", o); break;
        case '\'': fputs("&#39;", o); break;
        default: fputc(*s, o);
        }
    }
}

/* A JSON string inside <script type="application/json">: quotes,
 * backslashes and "<" (so that no "</script" can appear) escaped. */
static void put_json_string(FILE *o, const char *s)
{
    fputc('"', o);
    for (; s && *s; s++) {
        if (*s == '"' || *s == '\\')
            fprintf(o, "\\%c", *s);
        else if (*s == '<')
            fputs("\\u003c", o);
        else if ((unsigned char)*s >= 0x20)
            fputc(*s, o);
    }
    fputc('"', o);
}

static const char STYLE[] =
    "body{font-family:sans-serif;margin:1.5em;background:#f4f4f2;color:#222;max-width:1700px}"
    "h1{margin-bottom:.2em}h2{margin-top:1.6em;border-bottom:1px solid #bbb}"
    "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:.2em .6em;"
    "text-align:right}th{background:#e4e4e0}td.k,th.k{text-align:left}"
    ".row{display:flex;flex-wrap:wrap;gap:1em;align-items:flex-start}"
    "figure{margin:0;background:#111;padding:.5em;border-radius:4px;flex:1 1 40%;"
    "min-width:320px;max-width:820px}figure img{width:100%;display:block;background:#000}"
    "figcaption{color:#ddd;font-size:.9em;padding-top:.4em}"
    ".sweep input{width:100%;margin:.6em 0 0}.note{background:#fff3c4;padding:.3em .6em;"
    "border-left:4px solid #d9a400}.stats{font-family:monospace;font-size:.9em}"
    "code{background:#e8e8e4;padding:0 .2em}";

/* Wires every sweep: the range input picks the view, the caption follows. */
static const char SCRIPT[] =
    "function spCaption(v,i,n){return 'eye '+(i+1)+' of '+n+': x = '+v.x.toFixed(1)+"
    "' mm, z = '+v.z.toFixed(0)+' mm; focus z = '+v.focus.toFixed(1)+' mm; pupil '+"
    "v.pupil.toFixed(1)+' mm'+(v.twin?' (twin image reaches this eye)':'');}\n"
    "document.querySelectorAll('.sweep').forEach(function(s){\n"
    "  var views=JSON.parse(document.getElementById(s.dataset.views).textContent);\n"
    "  var img=s.querySelector('img'),cap=s.querySelector('figcaption'),"
    "sl=s.querySelector('input');\n"
    "  function show(i){var v=views[i];img.src=v.src;img.alt='view '+spCaption(v,i,views.length);"
    "cap.textContent=spCaption(v,i,views.length);}\n"
    "  sl.addEventListener('input',function(){show(+sl.value);});\n"
    "  show(+sl.value);\n"
    "});\n";

/* The display keys as sp_display_write_json writes them, one row each. */
static void display_rows(FILE *o, const sp_display *d)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m)
        return;
    sp_display_write_json(d, m, 2);
    fclose(m);
    for (char *line = strtok(buf, "\n"); line; line = strtok(NULL, "\n")) {
        char *q1 = strchr(line, '"'), *q2 = q1 ? strchr(q1 + 1, '"') : NULL;
        char *colon = q2 ? strchr(q2, ':') : NULL;
        if (!colon)
            continue;
        *q2 = '\0';
        char *v = colon + 1;
        while (*v == ' ' || *v == '"')
            v++;
        size_t n = strlen(v);
        while (n && (v[n - 1] == ',' || v[n - 1] == '"' || v[n - 1] == ' '))
            v[--n] = '\0';
        fputs("<tr><td class=\"k\"><code>", o);
        put_escaped(o, q1 + 1);
        fputs("</code></td><td class=\"k\">", o);
        put_escaped(o, v);
        fputs("</td></tr>\n", o);
    }
    free(buf);
}

static void write_display(FILE *o, const sp_render_report *r)
{
    const sp_display *d = &r->d;
    fputs("<section id=\"display\"><h2>Display</h2><table>\n"
          "<tr><th class=\"k\">key</th><th class=\"k\">value</th></tr>\n", o);
    display_rows(o, d);
    double hlo, hhi, lo, hi;
    sp_display_extent(d, &hlo, &hhi);
    sp_context quiet;
    sp_context_init(&quiet);
    fprintf(o, "<tr><td class=\"k\">hologram</td><td class=\"k\">%.4g x %.4g mm</td></tr>\n",
            hhi - hlo, d->scanplanes * d->scanplane_spacing_mm);
    if (!sp_view_zone(&quiet, d, 0.0, 3.0, &lo, &hi))
        fprintf(o, "<tr><td class=\"k\">view zone at %g mm (3 mm pupil)</td>"
                   "<td class=\"k\">eye x from %.1f to %.1f mm</td></tr>\n",
                d->viewer_distance_mm, lo, hi);
    fprintf(o, "<tr><td class=\"k\">fringe rule</td><td class=\"k\">%s</td></tr>\n",
            d->nyquist == SP_NYQUIST_SINGLE_SIDEBAND
                ? "single sideband: views keep the virtual image alone"
                : "the seed's (both sidebands): the twin image overlaps every view");
    fputs("</table></section>\n", o);
}

static void write_timings(FILE *o, const sp_render_report *r)
{
    double total[SP_RR_NSTAGES] = {0}, all = 0;
    fputs("<section id=\"timings\"><h2>Stage timings</h2>\n<table>\n<tr><th>frame</th>", o);
    for (int s = 0; s < SP_RR_NSTAGES; s++)
        fprintf(o, "<th>%s</th>", STAGE_NAMES[s]);
    fputs("<th>frame total</th></tr>\n", o);
    for (int i = 0; i < r->n; i++) {
        const rr_frame *f = &r->f[i];
        double sum = 0;
        fprintf(o, "<tr><td><a href=\"#frame-%04d\">%d</a></td>", f->frame, f->frame);
        for (int s = 0; s < SP_RR_NSTAGES; s++) {
            if (f->timed[s])
                fprintf(o, "<td>%.1f ms</td>", 1e3 * f->t[s]);
            else
                fputs("<td>-</td>", o);
            sum += f->t[s];
            total[s] += f->t[s];
        }
        all += sum;
        fprintf(o, "<td>%.1f ms</td></tr>\n", 1e3 * sum);
    }
    fputs("<tr><th>all</th>", o);
    for (int s = 0; s < SP_RR_NSTAGES; s++)
        fprintf(o, "<th>%.1f ms (%.0f%%)</th>", 1e3 * total[s],
                all > 0 ? 100.0 * total[s] / all : 0.0);
    fprintf(o, "<th>%.1f ms</th></tr>\n</table>\n", 1e3 * all);
    fprintf(o, "<p>Wall-clock time per stage; the run took %.2f s in all.</p></section>\n",
            sp_rr_now() - r->t0);
}

static void write_sweep(FILE *o, const rr_frame *f)
{
    fprintf(o, "<script type=\"application/json\" id=\"views-%04d\">[", f->frame);
    for (int i = 0; i < f->nviews; i++) {
        const rr_view *v = &f->views[i];
        fputs(i ? ",\n{\"src\": " : "\n{\"src\": ", o);
        put_json_string(o, v->png);
        fprintf(o, ", \"x\": %.6g, \"z\": %.6g, \"focus\": %.6g, \"pupil\": %.6g, "
                   "\"twin\": %s}", v->x, v->z, v->focus, v->pupil, v->twin ? "true" : "false");
    }
    fputs("]</script>\n", o);
    const rr_view *c = &f->views[f->centre_index];
    fprintf(o, "<figure class=\"sweep\" data-views=\"views-%04d\">", f->frame);
    fputs("<img src=\"", o);
    put_escaped(o, c->png);
    fprintf(o, "\" alt=\"view from eye %d\"><figcaption>eye %d of %d: x = %.1f mm, z = %.0f mm; "
               "focus z = %.1f mm; pupil %.1f mm</figcaption>",
            f->centre_index + 1, f->centre_index + 1, f->nviews, c->x, c->z, c->focus,
            c->pupil);
    fprintf(o, "<input type=\"range\" min=\"0\" max=\"%d\" step=\"1\" value=\"%d\" "
               "aria-label=\"eye position across the view zone\"></figure>\n",
            f->nviews - 1, f->centre_index);
}

static void write_frame(FILE *o, const rr_frame *f)
{
    fprintf(o, "<section class=\"frame\" id=\"frame-%04d\"><h2>Frame %d</h2>\n", f->frame,
            f->frame);
    if (f->stats) {
        fputs("<p class=\"stats\">", o);
        put_escaped(o, f->stats);
        fputs("</p>\n", o);
    }
    fputs("<div class=\"row\">\n", o);
    if (f->preview) {
        fputs("<figure><img src=\"", o);
        put_escaped(o, f->preview);
        fprintf(o, "\" alt=\"preview of frame %d\"><figcaption>Preview: the scene seen from "
                   "the view-zone centre (ordinary rendering)</figcaption></figure>\n",
                f->frame);
    }
    if (f->nviews) {
        const rr_view *c = &f->views[f->centre_index];
        fputs("<figure><img src=\"", o);
        put_escaped(o, f->centre);
        fprintf(o, "\" alt=\"reconstruction of frame %d\"><figcaption>Reconstruction: what "
                   "an eye sees of the hologram, x = %.1f mm, z = %.0f mm; focus z = %.1f mm "
                   "(the points' mean depth); pupil %.1f mm</figcaption></figure>\n",
                f->frame, c->x, c->z, c->focus, c->pupil);
    }
    fputs("</div>\n", o);
    if (f->nviews) {
        fprintf(o, "<h3>Eye sweep across the view zone (%d eyes)</h3>\n<div class=\"row\">\n",
                f->nviews);
        write_sweep(o, f);
        fputs("</div>\n<p>", o);
        fputs("<a href=\"", o);
        put_escaped(o, f->gif);
        fprintf(o, "\">animation (GIF)</a>. Tone: grey = (I / %.4g)<sup>1/%.3g</sup>, one white "
                   "for the whole sweep (docs/view.md, Tone); %s.</p>\n",
                f->white, f->gamma,
                f->virtual_only ? "filtered to the virtual image (--virtual-only)"
                                : "all the light, unfiltered");
        if (f->twin)
            fputs("<p class=\"note\">The twin image reaches these eyes (the fringe uses the "
                  "seed's rule, nyquist: seed): every edge shows a ghost. The default "
                  "display (preset mark1) shows the image alone.</p>\n", o);
    } else {
        fputs("<p class=\"note\">No views: ", o);
        put_escaped(o, f->no_views ? f->no_views : "skipped (--no-view)");
        fputs("</p>\n", o);
    }
    fputs("</section>\n", o);
}

sp_status sp_rr_write(sp_context *ctx, const sp_render_report *r)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/index.html", r->outdir);
    sp_atomic_file a;
    sp_status s = sp_atomic_open(ctx, &a, path);
    if (s)
        return s;
    FILE *o = a.f;
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
          "<title>Scanplane render: ", o);
    put_escaped(o, r->scene);
    fprintf(o, "</title>\n<style>%s</style></head><body>\n<h1>Scanplane render</h1>\n", STYLE);
    fputs("<p>Scene: <code>", o);
    put_escaped(o, r->scene);
    fprintf(o, "</code>; %d frame%s", r->n, r->n == 1 ? "" : "s");
    if (r->n)
        fprintf(o, " (%d to %d)", r->f[0].frame, r->f[r->n - 1].frame);
    fprintf(o, "; %d eyes per sweep; scanplane %s. The fringe files, point files and "
               "sidecars of each frame lie beside this page.</p>\n",
            r->view_count, sp_version());
    fputs("<p>Frames:", o);
    for (int i = 0; i < r->n; i++)
        fprintf(o, " <a href=\"#frame-%04d\">%d</a>", r->f[i].frame, r->f[i].frame);
    fputs("</p>\n", o);
    write_display(o, r);
    write_timings(o, r);
    for (int i = 0; i < r->n; i++)
        write_frame(o, &r->f[i]);
    fprintf(o, "<script>\n%s</script>\n</body></html>\n", SCRIPT);
    return sp_atomic_close(ctx, &a, 1);
}

/* ------------------------------------------------------------------ */
/* Frames between processes (MPI: rank 0 writes every rank's frames)    */
/* ------------------------------------------------------------------ */

/* Native byte order and sizes: the processes of one run are one program
 * on machines of one kind.  A string: its length + 1 (0: NULL), bytes. */
static void put_str(FILE *o, const char *s)
{
    unsigned long long n = s ? strlen(s) + 1 : 0;
    fwrite(&n, sizeof n, 1, o);
    if (n > 1)
        fwrite(s, 1, (size_t)n - 1, o);
}

static void put_frame(FILE *o, const rr_frame *f)
{
    fwrite(&f->frame, sizeof f->frame, 1, o);
    put_str(o, f->stats);
    put_str(o, f->preview);
    put_str(o, f->centre);
    put_str(o, f->gif);
    put_str(o, f->no_views);
    fwrite(f->t, sizeof f->t, 1, o);
    fwrite(f->timed, sizeof f->timed, 1, o);
    int ints[5] = {f->nviews, f->centre_index, f->twin, f->virtual_only, 0};
    fwrite(ints, sizeof ints, 1, o);
    double tone[2] = {f->white, f->gamma};
    fwrite(tone, sizeof tone, 1, o);
    for (int i = 0; i < f->nviews; i++) {
        const rr_view *v = &f->views[i];
        put_str(o, v->png);
        double xyz[4] = {v->x, v->z, v->focus, v->pupil};
        fwrite(xyz, sizeof xyz, 1, o);
        fwrite(&v->twin, sizeof v->twin, 1, o);
    }
}

sp_status sp_rr_pack(sp_context *ctx, const sp_render_report *r, char **buf, size_t *len)
{
    *buf = NULL;
    *len = 0;
    FILE *o = open_memstream(buf, len);
    if (!o)
        return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory (report)");
    fwrite(&r->n, sizeof r->n, 1, o);
    for (int i = 0; i < r->n; i++)
        put_frame(o, &r->f[i]);
    if (fclose(o)) {
        free(*buf);
        *buf = NULL;
        return sp_fail(ctx, SP_ERR_NOMEM, "render: out of memory (report)");
    }
    return SP_OK;
}

/* A reader over packed bytes; every read checked against what is left. */
typedef struct rr_reader {
    const char *p, *end;
    int bad;
} rr_reader;

static void take(rr_reader *rd, void *dst, size_t n)
{
    if (rd->bad || (size_t)(rd->end - rd->p) < n) {
        rd->bad = 1;
        memset(dst, 0, n);
        return;
    }
    memcpy(dst, rd->p, n);
    rd->p += n;
}

static char *take_str(rr_reader *rd)
{
    unsigned long long n = 0;
    take(rd, &n, sizeof n);
    if (rd->bad || n == 0)
        return NULL;
    if (n - 1 > (unsigned long long)(rd->end - rd->p)) {
        rd->bad = 1;
        return NULL;
    }
    char *s = malloc((size_t)n);
    if (!s) {
        rd->bad = 1;
        return NULL;
    }
    memcpy(s, rd->p, (size_t)n - 1);
    s[n - 1] = '\0';
    rd->p += n - 1;
    return s;
}

static void take_frame(rr_reader *rd, rr_frame *f)
{
    memset(f, 0, sizeof *f);
    take(rd, &f->frame, sizeof f->frame);
    f->stats = take_str(rd);
    f->preview = take_str(rd);
    f->centre = take_str(rd);
    f->gif = take_str(rd);
    f->no_views = take_str(rd);
    take(rd, f->t, sizeof f->t);
    take(rd, f->timed, sizeof f->timed);
    int ints[5];
    take(rd, ints, sizeof ints);
    double tone[2];
    take(rd, tone, sizeof tone);
    f->centre_index = ints[1];
    f->twin = ints[2];
    f->virtual_only = ints[3];
    f->white = tone[0];
    f->gamma = tone[1];
    if (rd->bad || ints[0] < 0 || ints[0] > 1000 || (ints[0] && (ints[1] < 0 || ints[1] >= ints[0]))) {
        rd->bad = 1;
        return;
    }
    f->views = ints[0] ? calloc((size_t)ints[0], sizeof *f->views) : NULL;
    if (ints[0] && !f->views) {
        rd->bad = 1;
        return;
    }
    f->nviews = ints[0];
    for (int i = 0; i < f->nviews; i++) {
        rr_view *v = &f->views[i];
        v->png = take_str(rd);
        double xyz[4];
        take(rd, xyz, sizeof xyz);
        take(rd, &v->twin, sizeof v->twin);
        v->x = xyz[0];
        v->z = xyz[1];
        v->focus = xyz[2];
        v->pupil = xyz[3];
        rd->bad |= !v->png;
    }
}

static int by_frame(const void *a, const void *b)
{
    int fa = ((const rr_frame *)a)->frame, fb = ((const rr_frame *)b)->frame;
    return (fa > fb) - (fa < fb);
}

sp_status sp_rr_merge(sp_context *ctx, sp_render_report *r, const char *buf, size_t len)
{
    rr_reader rd = {buf, buf + len, 0};
    int n = 0;
    take(&rd, &n, sizeof n);
    for (int i = 0; !rd.bad && i < n; i++) {
        rr_frame f;
        take_frame(&rd, &f);
        if (!rd.bad && sp_rr_frame(ctx, r, f.frame)) {
            frame_free(&f);
            return SP_ERR_NOMEM;
        }
        if (rd.bad) {
            frame_free(&f);
            break;
        }
        r->f[r->n - 1] = f;
    }
    if (rd.bad || rd.p != rd.end)
        return sp_fail(ctx, SP_ERR_INTERNAL, "render report: the frames of another process "
                       "came back damaged or out of memory");
    qsort(r->f, (size_t)r->n, sizeof *r->f, by_frame);
    return SP_OK;
}
