/* test_fringe_frame.c -- the frame driver: row j is scanplane j (each row
 * equals sp_fringe_line of its own line, rows differ for an asymmetric
 * scene), 1 and 2 threads give bit-identical frames for both backends,
 * missing lines are empty, the update count matches a brute-force count, and
 * bad emitters (z >= 0, non-finite values, malformed regions) are rejected
 * with a message and no partial work. */
#include "harness.h"
#include "fringe/fringe.h"
#include "fringe_test_util.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

static sp_context ctx;

/* A custom amplitude: 1 + x^2 (x in mm). */
static void bowl_fill(const sp_emitter *e, const void *params, double x_lo,
                      double x_hi, double x_first, double dx, int n, float *out)
{
    for (int i = 0; i < n; i++) {
        double x = x_first + i * dx;
        out[i] = (float)(1.0 + x * x);
    }
}

/* An asymmetric "F"-like scene: line j holds j + 1 points at x and depth
 * growing with j, so that swapped or mirrored rows differ. */
static void f_scene(sp_pointset *ps, int lines)
{
    sp_pointset_init(ps, lines);
    for (int j = 0; j < lines; j++)
        for (int p = 0; p <= j; p++) {
            sp_emitter e = sp_emitter_make(-1.0 + 0.35 * p + 0.05 * j,
                                           -(1.5 + 0.7 * j + 0.2 * p), 1.0, 0.3 * p);
            if (p == 1) {
                e.amp.kind = SP_AMP_LINEAR;
                e.amp.a_end = 2.0;
            } else if (p == 2) {
                e.amp.kind = SP_AMP_CUSTOM;
                e.amp.fill = bowl_fill;
            }
            sp_pointset_add(ps, j, &e);
        }
}

TEST(rows_are_scanplanes_and_threads_agree)
{
    sp_display d = ft_display(2048, 3.0);
    d.scanplanes = 7;
    sp_pointset ps;
    f_scene(&ps, 6); /* one line fewer than the display: row 6 is empty */
    size_t n = (size_t)d.scanplanes * d.samples;
    float *f1 = malloc(n * sizeof *f1), *f2 = malloc(n * sizeof *f2);
    double *line = malloc(d.samples * sizeof *line);
    for (int b = 0; b < 2; b++) {
        ctx.backend = b ? SP_BACKEND_REFERENCE : SP_BACKEND_FAST;
        ctx.threads = 1;
        CHECK(sp_fringe_frame(&ctx, &d, &ps, f1) == SP_OK);
        ctx.threads = 2;
        CHECK(sp_fringe_frame(&ctx, &d, &ps, f2) == SP_OK);
        CHECK(memcmp(f1, f2, n * sizeof *f1) == 0);
        for (int j = 0; j < ps.nlines; j++) {
            CHECK(sp_fringe_line(&ctx, &d, &ps.lines[j], ctx.backend, line) == SP_OK);
            int same = 1;
            for (int i = 0; i < d.samples; i++)
                same &= f1[(size_t)j * d.samples + i] == (float)line[i];
            CHECK_MSG(same, "backend %d row %d differs from its line", b, j);
        }
        int empty = 1, differ = 0;
        for (int i = 0; i < d.samples; i++) {
            empty &= f1[6 * (size_t)d.samples + i] == 0.0f;
            differ |= f1[i] != f1[5 * (size_t)d.samples + i];
        }
        CHECK(empty);
        CHECK(differ);
    }
    /* Full intensity: an empty line is A_R^2. */
    d.intensity = SP_INTENSITY_FULL;
    d.reference_amplitude = 0.5;
    ctx.backend = SP_BACKEND_FAST;
    CHECK(sp_fringe_frame(&ctx, &d, &ps, f1) == SP_OK);
    CHECK_NEAR(f1[6 * (size_t)d.samples + 17], 0.25, 1e-7);
    free(f1);
    free(f2);
    free(line);
    sp_pointset_free(&ps);
    ctx.threads = 0;
}

TEST(update_count_is_brute_force)
{
    sp_display d = ft_display(2048, -4.0);
    sp_pointset ps;
    f_scene(&ps, 5);
    sp_extent reg[2] = {{-0.9, -0.3}, {-0.3, 0.2}}; /* touching: shared sample once */
    sp_emitter e = sp_emitter_make(-0.5, -2.0, 1.0, 0.0);
    e.nregions = 2;
    e.regions = reg;
    sp_pointset_add(&ps, 4, &e);
    for (int j = 0; j < ps.nlines; j++) {
        size_t want = 0;
        for (int p = 0; p < ps.lines[j].count; p++) {
            const sp_emitter *q = &ps.lines[j].pts[p];
            for (int i = 0; i < d.samples; i++) {
                double x = ft_x(&d, i);
                int vis = q->nregions < 0;
                for (int r = 0; r < q->nregions; r++)
                    vis |= x >= q->regions[r].start && x <= q->regions[r].end;
                want += vis && ft_inside_nyquist(&d, q->x, q->z, x);
            }
        }
        CHECK_MSG(sp_fringe_line_updates(&d, &ps.lines[j]) == want, "line %d", j);
    }
    sp_pointset_free(&ps);
}

static int rejects(sp_emitter e, const char *needle)
{
    sp_display d = ft_display(1024, 0.0);
    sp_pointset ps;
    sp_pointset_init(&ps, 2);
    sp_emitter ok = sp_emitter_make(0.1, -1.0, 1.0, 0.0);
    sp_pointset_add(&ps, 0, &ok);
    sp_pointset_add(&ps, 1, &e);
    float *frame = malloc(sizeof(float) * 4 * 1024);
    for (int i = 0; i < 4 * 1024; i++)
        frame[i] = 42.0f;
    ctx.error[0] = 0;
    sp_status st = sp_fringe_frame(&ctx, &d, &ps, frame);
    int untouched = frame[0] == 42.0f; /* rejected before any work */
    double line[1024];
    sp_status st2 = sp_fringe_line(&ctx, &d, &ps.lines[1], SP_BACKEND_FAST, line);
    int named = strstr(ctx.error, needle) != NULL;
    if (!named)
        fprintf(stderr, "  message: %s\n", ctx.error);
    free(frame);
    sp_pointset_free(&ps);
    return st != SP_OK && st2 != SP_OK && untouched && named;
}

TEST(bad_emitters_are_rejected)
{
    CHECK(rejects(sp_emitter_make(0.0, 0.0, 1.0, 0.0), "z must be < 0"));
    CHECK(rejects(sp_emitter_make(0.0, 3.0, 1.0, 0.0), "real-image"));
    CHECK(rejects(sp_emitter_make(NAN, -1.0, 1.0, 0.0), "non-finite"));
    CHECK(rejects(sp_emitter_make(0.0, -1.0, INFINITY, 0.0), "non-finite"));
    sp_emitter e = sp_emitter_make(0.0, -1.0, 1.0, 0.0);
    e.amp.kind = SP_AMP_CUSTOM;
    CHECK(rejects(e, "fill"));
    sp_extent bad[2] = {{0.2, 0.4}, {0.1, 0.3}};
    e = sp_emitter_make(0.0, -1.0, 1.0, 0.0);
    e.nregions = 2;
    e.regions = bad;
    CHECK(rejects(e, "sorted"));
    CHECK(rejects(sp_emitter_make(0.0, -2e5, 1.0, 0.0), "too far"));
    /* The frame message names the scanplane. */
    CHECK(rejects(sp_emitter_make(0.0, 0.5, 1.0, 0.0), "emitter 0"));
    sp_display d = ft_display(1024, 0.0);
    sp_pointset ps;
    sp_pointset_init(&ps, 5); /* more lines than the display's 4 */
    float frame[4 * 1024];
    CHECK(sp_fringe_frame(&ctx, &d, &ps, frame) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "scanplanes") != NULL);
    sp_pointset_free(&ps);
    d.samples = 0;
    double line[8];
    sp_line empty = {0, 0, NULL, NULL};
    CHECK(sp_fringe_line(&ctx, &d, &empty, SP_BACKEND_FAST, line) == SP_ERR_INVALID);
}

TEST(frame_message_names_scanplane)
{
    sp_display d = ft_display(1024, 0.0);
    sp_pointset ps;
    sp_pointset_init(&ps, 3);
    sp_emitter e = sp_emitter_make(0.0, 1.0, 1.0, 0.0);
    sp_pointset_add(&ps, 2, &e);
    float frame[4 * 1024];
    CHECK(sp_fringe_frame(&ctx, &d, &ps, frame) == SP_ERR_RANGE);
    CHECK(strstr(ctx.error, "scanplane 2") != NULL);
    sp_pointset_free(&ps);
}

typedef struct progress_log {
    int calls, off_master, not_monotonic, wrong_stage;
    double last;
} progress_log;

static void log_progress(void *user, const char *stage, double f)
{
    progress_log *p = user;
    p->calls++;
    p->off_master += omp_get_thread_num() != 0;
    p->not_monotonic += f < p->last;
    p->wrong_stage += strcmp(stage, "fringe") != 0;
    p->last = f;
}

/* Progress: from the master thread only, stage "fringe", non-decreasing,
 * ending at 1. */
TEST(progress_from_master_only)
{
    sp_display d = ft_display(1024, 0.0);
    d.scanplanes = 9;
    sp_pointset ps;
    f_scene(&ps, 9);
    progress_log log = {0, 0, 0, 0, 0.0};
    sp_context c;
    sp_context_init(&c);
    c.threads = 2;
    c.progress = log_progress;
    c.progress_user = &log;
    float *frame = malloc(sizeof(float) * 9 * 1024);
    CHECK(sp_fringe_frame(&c, &d, &ps, frame) == SP_OK);
    CHECK(log.calls >= 2);
    CHECK(log.off_master == 0);
    CHECK(log.not_monotonic == 0);
    CHECK(log.wrong_stage == 0);
    CHECK_NEAR(log.last, 1.0, 0);
    free(frame);
    sp_pointset_free(&ps);
}

int main(void)
{
    sp_context_init(&ctx);
    RUN(rows_are_scanplanes_and_threads_agree);
    RUN(update_count_is_brute_force);
    RUN(bad_emitters_are_rejected);
    RUN(frame_message_names_scanplane);
    RUN(progress_from_master_only);
    return sp_test_summary();
}
