/*
 * fuzz_points.c -- point files ("Hiroshified" text, src/io/hiro.c): any
 * bytes through the reader; what it accepts must write and read back to
 * the same points, and must go through the fringe engine on a small
 * display (every line of the file, points placed anywhere) without harm.
 */
#include "fuzz_common.h"
#include "scanplane/facet.h"

static int same_points(const sp_pointset *a, const sp_pointset *b)
{
    if (sp_pointset_count(a) != sp_pointset_count(b))
        return 0;
    for (int j = 0; j < a->nlines && j < b->nlines; j++) {
        if (a->lines[j].count != b->lines[j].count)
            return 0;
        for (int i = 0; i < a->lines[j].count; i++) {
            const sp_emitter *p = &a->lines[j].pts[i], *q = &b->lines[j].pts[i];
            if (p->x != q->x || p->z != q->z || p->amplitude != q->amplitude ||
                p->phase != q->phase || p->nregions != q->nregions || p->kind != q->kind)
                return 0;
        }
    }
    return 1;
}

/* The fringe check's bounds: a small display, and per line the leading
 * emitters while their work (1 per point, sp_facet_piece_count per facet:
 * up to 2^20 for a long facet reaching the hologram plane, seconds each)
 * stays within VIEW_WORK.  Every emitter kind and value still gets there;
 * only the count is bounded, which the reader's own limits test. */
enum { VIEW_LINES = 8, VIEW_SAMPLES = 64, VIEW_WORK = 512 };

static sp_pointset bounded_view(const sp_display *d, const sp_pointset *ps, sp_line *lines)
{
    sp_facet_opts o;
    sp_facet_opts_default(&o);
    sp_pointset view = {ps->nlines < VIEW_LINES ? ps->nlines : VIEW_LINES, lines};
    long work = 0;
    for (int j = 0; j < view.nlines; j++) {
        lines[j] = ps->lines[j];
        int n = 0;
        while (n < lines[j].count && work < VIEW_WORK) {
            const sp_emitter *e = &lines[j].pts[n];
            int cost = e->kind == SP_EMIT_FACET ? sp_facet_piece_count(d, e, &o) : 1;
            if (work + cost > VIEW_WORK)
                break;
            work += cost;
            n++;
        }
        lines[j].count = n;
    }
    return view;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sp_context *ctx = fz_ctx();
    FILE *f = fmemopen((void *)data, size ? size : 1, "rb");
    if (!f)
        return 0;
    if (!size)
        fgetc(f); /* an empty stream */
    sp_pointset ps;
    sp_status s = sp_hiro_read_stream(ctx, f, "fuzz.hiro", &ps);
    fclose(f);
    if (s)
        return 0;
    /* round trip through the writer (non-strict: every extension) */
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    sp_status w = m ? sp_hiro_write_stream(ctx, m, "fuzz.hiro", &ps, 0) : SP_ERR_NOMEM;
    if (m)
        fclose(m);
    if (w == SP_OK) {
        FILE *in = fmemopen(text, len, "rb");
        sp_pointset back;
        FZ_ASSERT(in && sp_hiro_read_stream(ctx, in, "back.hiro", &back) == SP_OK);
        fclose(in);
        FZ_ASSERT(same_points(&ps, &back));
        sp_pointset_free(&back);
    }
    free(text);
    /* the fringe engine on a small display: errors are fine, harm is not */
    sp_display d;
    sp_display_default(&d);
    d.samples = VIEW_SAMPLES;
    sp_line lines[VIEW_LINES];
    sp_pointset view = bounded_view(&d, &ps, lines);
    d.scanplanes = view.nlines < 1 ? 1 : view.nlines;
    float frame[VIEW_LINES * VIEW_SAMPLES];
    sp_fringe_frame(ctx, &d, &view, frame);
    sp_pointset_free(&ps);
    return 0;
}
