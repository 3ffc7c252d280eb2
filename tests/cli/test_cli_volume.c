/*
 * test_cli_volume.c -- honest refusals and `scanplane info`, run as a
 * program (SP_CLI): a scene wholly outside the imaged volume is an error
 * (exit 1) naming each object and where it is, with nothing written, unless
 * --allow-empty; an object partly outside gets a warning with the share of
 * its points lost; `info` prints and `info --json` gives each object's
 * polygons, bounds, scanplanes and verdict.
 */
#include "harness.h"
#include "scanplane.h"

#include <sys/stat.h>
#include <unistd.h>

#define run(args) SP_TEST_RUN(args, "cli_vol_out.txt")

static const char *output(void)
{
    static char buf[1 << 16];
    FILE *f = fopen("cli_vol_out.txt", "rb");
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    if (f)
        fclose(f);
    buf[n] = '\0';
    return buf;
}

static int has(const char *s)
{
    int ok = strstr(output(), s) != NULL;
    if (!ok)
        fprintf(stderr, "output lacks '%s':\n%s\n", s, output());
    return ok;
}

static int exists(const char *p) { return access(p, F_OK) == 0; }

static const char *OUTSIDE =
    "display: {preset: mark1}\nobjects:\n"
    "  - name: lefty\n    model: {shape: cube, size: 8}\n"
    "    transform: [{translate: [-120, 0, -30]}]\n"
    "  - name: high\n    model: {shape: cube, size: 4}\n"
    "    transform: [{translate: [0, 30, -30]}]\n"
    "  - name: low\n    model: {shape: cube, size: 4}\n"
    "    transform: [{translate: [0, -30, -30]}]\n"
    "  - name: front\n    model: {shape: sphere, radius: 3}\n"
    "    transform: [{translate: [0, 0, 10]}]\n";

TEST(wholly_outside_is_refused)
{
    sp_test_write("vol_out.yaml", OUTSIDE);
    system("rm -rf vol_out_dir vol_out.hiro");
    CHECK(run("render vol_out.yaml -o vol_out_dir --no-view") == 1);
    CHECK(!exists("vol_out_dir"));
    CHECK(has("images nothing") && has("object 'lefty': beside the window, to its left") &&
          has("object 'high': above every scanplane") && has("object 'low': below every scanplane") &&
          has("object 'front': in front of the hologram") && has("--allow-empty"));
    CHECK(has("its x spans -124.0..-116.0 mm")); /* where, against the window */
    CHECK(run("occlude vol_out.yaml -o vol_out.hiro") == 1);
    CHECK(!exists("vol_out.hiro"));
    CHECK(has("object 'front'"));
    /* --allow-empty: written, with the same description as a warning */
    CHECK(run("occlude vol_out.yaml -o vol_out.hiro --allow-empty") == 0);
    CHECK(exists("vol_out.hiro") && has("warning") && has("writing it anyway"));
    CHECK(run("render vol_out.yaml -o vol_out_dir --no-view --no-preview --formats npy "
              "--allow-empty") == 0);
    CHECK(exists("vol_out_dir/frame_0000.npy"));
    /* a stated depth range can leave nothing too */
    sp_test_write("vol_deep.yaml", "objects:\n  - model: {shape: cube, size: 4}\n"
                                   "    transform: [{translate: [0, 0, -60]}]\n");
    CHECK(run("occlude vol_deep.yaml -o vol_deep.hiro --z-min -40") == 1);
    CHECK(has("behind the depth range") && has("the depth range starts at -40.0 mm"));
    CHECK(!exists("vol_deep.hiro"));
}

TEST(partly_outside_warns_with_the_share)
{
    /* 100 points, 30 of them above the 25.6 mm stack */
    FILE *f = fopen("vol_part.xyz", "w");
    for (int i = 0; i < 100; i++)
        fprintf(f, "%g %g -30\n", 0.1 * i - 5, i < 30 ? 20.0 : 0.1 * i - 7);
    fclose(f);
    sp_test_write("vol_part.yaml", "display: {preset: mark1}\nobjects:\n"
                                   "  - name: cloud\n    model: vol_part.xyz\n"
                                   "    representation: points\n");
    CHECK(run("occlude vol_part.yaml -o vol_part.hiro") == 0);
    CHECK(has("warning: object 'cloud': 30.0% of its 100 points lie outside the imaged volume") &&
          has("above every scanplane 30.0%"));
    CHECK(has("70 points from point clouds"));
    /* a second object wholly outside beside an imaged one: a warning */
    sp_test_write("vol_two.yaml", "display: {preset: mark1}\nobjects:\n"
                                  "  - name: ok\n    model: {shape: cube, size: 4}\n"
                                  "    transform: [{translate: [0, 0, -30]}]\n"
                                  "  - name: gone\n    model: {shape: cube, size: 4}\n"
                                  "    transform: [{translate: [0, 40, -30]}]\n");
    CHECK(run("occlude vol_two.yaml -o vol_two.hiro") == 0);
    CHECK(has("object 'gone': 100.0% of its") && !strstr(output(), "object 'ok'"));
    /* an animation: the worst frame is named */
    sp_test_write("vol_anim.yaml", "display: {preset: mark1}\nanimation: {frames: 3}\nobjects:\n"
                                   "  - name: riser\n    model: {shape: cube, size: 4}\n"
                                   "    transform: [{translate: [0, 8, -30]}]\n"
                                   "    animate: [{translate: [0, 2, 0]}]\n");
    CHECK(run("occlude vol_anim.yaml -o vol_anim.hiro --frames all") == 0);
    CHECK(has("object 'riser' in frame 2:"));
    /* -q silences the warning */
    CHECK(run("occlude vol_part.yaml -o vol_part.hiro -q") == 0);
    CHECK(!strstr(output(), "warning"));
}

TEST(info_text_and_json)
{
    sp_test_write("vol_info.yaml",
                  "display: {preset: mark1}\nobjects:\n"
                  "  - name: box\n    model: {shape: box, size: [4, 4, 2]}\n"
                  "    transform: [{translate: [0, 3, -30]}]\n"
                  "  - name: far\n    model: {shape: cube, size: 4}\n"
                  "    transform: [{translate: [-120, 0, -30]}]\n");
    CHECK(run("info vol_info.yaml") == 0);
    CHECK(has("object 'box'") && has("polygons    6 (0 triangles, 6 quads, 0 larger), 8 vertices"));
    CHECK(has("bounds      x -2.00..2.00  y 1.00..5.00  z -31.00..-29.00 mm"));
    CHECK(has("scanplanes  19..29 (11 of 64"));
    CHECK(has("imaged      inside: all"));
    CHECK(has("object 'far'") && has("imaged      outside: beside the window, to its left"));
    CHECK(run("info vol_info.yaml --json") == 0);
    CHECK(has("\"name\": \"box\"") && has("\"polygons\": 6") && has("\"quads\": 6") &&
          has("\"scanplanes\": {\"first\": 19, \"last\": 29, \"count\": 11}") &&
          has("\"imaged\": \"inside\"") && has("\"imaged\": \"outside\""));
    CHECK(has("\"bounds_mm\": {\"min\": [-2, 1, -31], \"max\": [2, 5, -29]}"));
    CHECK(has("\"depth_z_mm\": [null, 0]"));
    /* info of an object wholly outside exits 0: it is a report */
    sp_test_write("vol_info2.yaml", OUTSIDE);
    CHECK(run("info vol_info2.yaml") == 0);
    CHECK(has("scanplanes  none (above the stack)"));
    CHECK(run("info vol_info.yaml --frame 3") == 1);
    CHECK(run("info vol_info.yaml --bogus") == 2);
    CHECK(run("info --help") == 0 && has("imaged volume"));
    CHECK(run("help") == 0 && has("info"));
}

int main(void)
{
    RUN(wholly_outside_is_refused);
    RUN(partly_outside_warns_with_the_share);
    RUN(info_text_and_json);
    return sp_test_summary();
}
