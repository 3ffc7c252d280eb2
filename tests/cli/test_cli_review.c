/*
 * test_cli_review.c -- fixes from following the README and docs as a user,
 * run as a program (path in env SP_CLI): `render` names the real frame range
 * and checks --formats before it writes anything, `occlude` names the frame
 * range, `demo` and a single `view` say every file they wrote, each
 * verb's --help lists --backend only where it computes fringes, and
 * `preview` refuses an output name that does not end in .png, and
 * `--set preset=P` is applied before the other --set keys.
 */
#include "harness.h"
#include "scanplane.h"

#include <sys/stat.h>
#include <sys/wait.h>

#define run(args) SP_TEST_RUN(args, "cli_rv_out.txt")
#define cli() sp_test_cli()

static const char *output(void)
{
    static char buf[1 << 16];
    FILE *f = fopen("cli_rv_out.txt", "rb");
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    if (f)
        fclose(f);
    buf[n] = '\0';
    return buf;
}

/* 1 when the last run's output contains s (prints the output when not). */
static int output_has(const char *s)
{
    const char *buf = output();
    int ok = strstr(buf, s) != NULL;
    if (!ok)
        fprintf(stderr, "output lacks '%s':\n%s\n", s, buf);
    return ok;
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

#define SMALL "--set scanplanes=8 --set samples=4096"

TEST(render_frame_range_message)
{
    /* the default scene has 12 frames: the message names 0..11 (it said
     * 0..-1, the scene having been freed before the message was made) */
    CHECK(run("render -o cli_rv_r0 --frames 12 " SMALL) == 2 &&
          output_has("within 0..11"));
    CHECK(run("render -o cli_rv_r0 --frames 5-3 " SMALL) == 2 && output_has("within 0..11"));
    CHECK(!exists("cli_rv_r0"));
}

TEST(render_formats_checked_first)
{
    /* an unknown format is a usage error before any folder or file is made
     * (it used to fail after writing frame_0000.hiro) */
    CHECK(run("render -o cli_rv_r1 --formats npy,jpg --frames 0 --no-view " SMALL) == 2 &&
          output_has("unknown format 'jpg'"));
    CHECK(!exists("cli_rv_r1"));
    CHECK(!exists("cli_rv_r1/frame_0000.hiro"));
    /* the good formats still work, and the summary has a single slash */
    CHECK(run("render -o cli_rv_r2/ --formats npy --frames 0 --no-view --no-preview " SMALL) ==
          0);
    CHECK(exists("cli_rv_r2/frame_0000.npy") && !exists("cli_rv_r2/frame_0000.png"));
    CHECK(output_has("into cli_rv_r2/\n"));
}

TEST(occlude_frame_range_message)
{
    CHECK(run("occlude -o cli_rv_o.hiro --frame 12 " SMALL) == 2 &&
          output_has("has 12 frames (0..11)"));
    CHECK(!exists("cli_rv_o.hiro"));
}

TEST(demo_and_view_say_what_they_wrote)
{
    CHECK(run("demo -o cli_rv_demo " SMALL) == 0);
    CHECK(output_has("wrote cli_rv_demo/view.png") && output_has("wrote cli_rv_demo/view.json"));
    CHECK(exists("cli_rv_demo/view.json"));
    CHECK(run("view cli_rv_demo/fringe.npy --focus -60 -o cli_rv_v.png -o cli_rv_v.npy") == 0);
    CHECK(output_has("wrote cli_rv_v.png") && output_has("wrote cli_rv_v.npy"));
    CHECK(exists("cli_rv_v.json"));
    CHECK(run("view cli_rv_demo/fringe.npy -o cli_rv_q.png -q") == 0 && output()[0] == '\0');
}

TEST(help_lists_backend_only_where_fringes_are_computed)
{
    /* view: its backend picks the fast (shared-spectrum) or the direct path */
    const char *with[] = {"render", "fringe", "demo", "view"};
    const char *without[] = {"occlude", "occlude", "preview"};
    for (int k = 0; k < 4; k++) {
        char a[64];
        snprintf(a, sizeof a, "%s --help", with[k]);
        CHECK_MSG(run(a) == 0 && output_has("--backend B") && output_has("--threads N"), "%s",
                  with[k]);
        if (k == 3)
            break;
        snprintf(a, sizeof a, "%s --help", without[k]);
        CHECK_MSG(run(a) == 0 && !strstr(output(), "--backend B") &&
                      output_has("--display FILE"),
                  "%s", without[k]);
        /* still accepted, with no effect */
        CHECK_MSG(run(k == 1 ? "occlude --backend reference --help" : "preview --backend fast --help")
                      == 0,
                  "%s", without[k]);
    }
    CHECK(run("occlude --help") == 0 && output_has("--threads N"));
    CHECK(run("preview --help") == 0 && !strstr(output(), "--threads N"));
}

TEST(preview_output_must_be_png)
{
    /* it used to write a PNG under any name, e.g. a .jpg */
    CHECK(run("preview -o cli_rv_p.jpg --width 32 --height 24") == 2 &&
          output_has("must end in .png"));
    CHECK(!exists("cli_rv_p.jpg"));
    CHECK(run("preview -o cli_rv_p --frames all --width 32 --height 24") == 2);
    CHECK(!exists("cli_rv_p_0000"));
    CHECK(run("preview -o cli_rv_p.png --width 32 --height 24 -q") == 0 &&
          exists("cli_rv_p.png"));
}

TEST(set_preset_applies_before_the_other_keys)
{
    /* the help's own example, "--set samples=8192 --set preset=mark2": the
     * preset used to reset samples (to 262144) when written after it */
    sp_test_write("cli_rv_pt.hiro", "0 0.1 -20 0 1\n");
    sp_context ctx;
    sp_context_init(&ctx);
    for (int order = 0; order < 2; order++) {
        remove("cli_rv_pt.json");
        CHECK(run(order ? "fringe cli_rv_pt.hiro -o cli_rv_pt.npy --set samples=2048 "
                          "--set preset=mark1-192 -q"
                        : "fringe cli_rv_pt.hiro -o cli_rv_pt.npy --set preset=mark1-192 "
                          "--set samples=2048 -q") == 0);
        sp_display d;
        sp_display_default(&d);
        CHECK_MSG(sp_display_load(&ctx, &d, "cli_rv_pt.json") == SP_OK && d.samples == 2048 &&
                      d.scanplanes == 192,
                  "order %d: %d x %d", order, d.scanplanes, d.samples);
    }
}

int main(void)
{
    RUN(render_frame_range_message);
    RUN(render_formats_checked_first);
    RUN(occlude_frame_range_message);
    RUN(demo_and_view_say_what_they_wrote);
    RUN(help_lists_backend_only_where_fringes_are_computed);
    RUN(preview_output_must_be_png);
    RUN(set_preset_applies_before_the_other_keys);
    return sp_test_summary();
}
