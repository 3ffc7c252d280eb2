/*
 * test_cli_conventions.c -- what every verb shares, run as a program (path
 * in env SP_CLI): one frame-file naming scheme, NAME_NNNN.ext, for render,
 * occlude, preview and view's sweeps, one frame selection (--frames SPEC,
 * --frame N); --version and -V; `scanplane help VERB` = `VERB --help`;
 * --threads 0 = all cores (the same result as one thread); render says
 * "frame n of N".
 */
#include "harness.h"
#include "scanplane.h"

#include <sys/stat.h>

#define OUT "cli_cv_out.txt"
#define run(args) SP_TEST_RUN(args, OUT)
#define SMALL "--set scanplanes=4 --set samples=2048 --set preset=mark1"

static char *out_text;

static const char *output(void)
{
    free(out_text);
    out_text = sp_test_slurp(OUT);
    return out_text ? out_text : "";
}

static int output_has(const char *s)
{
    int ok = strstr(output(), s) != NULL;
    if (!ok)
        fprintf(stderr, "output lacks '%s':\n%s\n", s, output());
    return ok;
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

TEST(version)
{
    char want[64];
    snprintf(want, sizeof want, "scanplane %s\n", SP_VERSION_STRING);
    CHECK(run("--version") == 0 && !strcmp(output(), want));
    CHECK(run("-V") == 0 && !strcmp(output(), want));
}

TEST(help_verb_is_verb_help)
{
    const char *verbs[] = {"render", "fringe", "occlude", "preview", "view", "demo", "bench"};
    for (int k = 0; k < 7; k++) {
        char a[64];
        snprintf(a, sizeof a, "%s --help", verbs[k]);
        CHECK(run(a) == 0);
        char *direct = sp_test_slurp(OUT);
        snprintf(a, sizeof a, "help %s", verbs[k]);
        CHECK_MSG(run(a) == 0 && direct && !strcmp(output(), direct) &&
                      strstr(direct, "usage: scanplane"),
                  "scanplane help %s differs from scanplane %s --help", verbs[k], verbs[k]);
        free(direct);
    }
    CHECK(run("help") == 0 && output_has("usage: scanplane VERB"));
    CHECK(run("help rendr") == 2 && output_has("did you mean 'render'?"));
    CHECK(run("rendr") == 2 && output_has("did you mean 'render'?"));
}

TEST(threads_zero_means_all_cores)
{
    sp_test_write("cli_cv.hiro", "0 0.1 -10 0 1\n1 -0.3 -14 1 0.5\nscanplane 3\n0 0.2 -9 2 1\n");
    CHECK(run("fringe cli_cv.hiro -o cli_cv_t0.npy --threads 0 -q " SMALL) == 0);
    CHECK(run("fringe cli_cv.hiro -o cli_cv_t1.npy --threads 1 -q " SMALL) == 0);
    sp_context ctx;
    sp_context_init(&ctx);
    float *a = NULL, *b = NULL;
    int r0 = 0, c0 = 0, r1 = 0, c1 = 0;
    CHECK(sp_npy_read_f32(&ctx, "cli_cv_t0.npy", &a, &r0, &c0) == SP_OK);
    CHECK(sp_npy_read_f32(&ctx, "cli_cv_t1.npy", &b, &r1, &c1) == SP_OK);
    CHECK(a && b && r0 == 4 && c0 == 2048 && r1 == r0 && c1 == c0 &&
          !memcmp(a, b, (size_t)r0 * c0 * sizeof *a));
    free(a);
    free(b);
    CHECK(run("fringe cli_cv.hiro -o cli_cv_tm.npy --threads -1 " SMALL) == 2 &&
          output_has("0 (all cores)"));
    CHECK(!exists("cli_cv_tm.npy"));
    CHECK(run("fringe --help") == 0 && output_has("0 = all cores"));
}

TEST(occlude_and_preview_frames)
{
    CHECK(run("occlude -o cli_cv_o.hiro --frames 2-3 -q " SMALL) == 0);
    CHECK(exists("cli_cv_o_0002.hiro") && exists("cli_cv_o_0003.hiro"));
    CHECK(!exists("cli_cv_o_0001.hiro") && !exists("cli_cv_o_0004.hiro") &&
          !exists("cli_cv_o.hiro"));
    /* one frame by number: the file as named */
    CHECK(run("occlude -o cli_cv_o1.hiro --frame 5 -q " SMALL) == 0 && exists("cli_cv_o1.hiro"));
    CHECK(run("occlude -o cli_cv_o2.hiro --frames 5 -q " SMALL) == 0 && exists("cli_cv_o2.hiro"));
    CHECK(run("preview -o cli_cv_p.png --frames 10-11 --width 16 --height 12 -q") == 0);
    CHECK(exists("cli_cv_p_0010.png") && exists("cli_cv_p_0011.png") && !exists("cli_cv_p.png"));
    /* the retired spellings say what to write */
    CHECK(run("occlude -o cli_cv_x.hiro --all-frames " SMALL) == 2 &&
          output_has("did you mean '--frames all'?"));
    CHECK(run("preview -o cli_cv_x.png --frame all") == 2 && output_has("--frames SPEC"));
    CHECK(run("render -o cli_cv_xd --all-frames " SMALL) == 2 && output_has("--frames all"));
    CHECK(!exists("cli_cv_x.hiro") && !exists("cli_cv_x.png") && !exists("cli_cv_xd"));
    CHECK(run("preview -o cli_cv_x.png --frames 3-1") == 2 && output_has("within 0..11"));
}

TEST(render_frames_and_progress)
{
    CHECK(run("render -o cli_cv_r --frames 3-4 --view-count 2 --formats npy " SMALL) == 0);
    const char *want[] = {"frame_0003.npy", "frame_0003.json", "frame_0003.hiro",
                          "preview_0003.png", "view_0003.gif", "frame_0004.npy",
                          "view_0004.gif"};
    for (int k = 0; k < 7; k++) {
        char p[256];
        snprintf(p, sizeof p, "cli_cv_r/%s", want[k]);
        CHECK_MSG(exists(p), "missing %s", p);
    }
    CHECK(!exists("cli_cv_r/frame_0002.npy") && !exists("cli_cv_r/frame_0005.npy"));
    CHECK(output_has("frame 1 of 2 (frame_0003)") && output_has("frame 2 of 2 (frame_0004)"));
}

TEST(view_sweep_frames)
{
    CHECK(run("demo -o cli_cv_demo -q " SMALL) == 0);
    CHECK(run("view cli_cv_demo/fringe.npy --sweep 2 -o cli_cv_s.png -o cli_cv_s.npy -q") == 0);
    CHECK(exists("cli_cv_s.gif") && exists("cli_cv_s_0000.png") && exists("cli_cv_s_0001.png") &&
          exists("cli_cv_s_0000.npy") && exists("cli_cv_s_0001.json"));
    CHECK(!exists("cli_cv_s_0002.png") && !exists("cli_cv_s_000.png"));
    CHECK(run("view cli_cv_demo/fringe.npy --focus-sweep -5:-10:3 -o cli_cv_f.png -q") == 0);
    CHECK(exists("cli_cv_f_0000.png") && exists("cli_cv_f_0002.png") && exists("cli_cv_f.gif"));
}

int main(void)
{
    RUN(version);
    RUN(help_verb_is_verb_help);
    RUN(threads_zero_means_all_cores);
    RUN(occlude_and_preview_frames);
    RUN(render_frames_and_progress);
    RUN(view_sweep_frames);
    free(out_text);
    return sp_test_summary();
}
