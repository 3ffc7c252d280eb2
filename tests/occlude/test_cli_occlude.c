/*
 * test_cli_occlude.c -- the `occlude` and `render` verbs end to end: the
 * point file they write equals the library's result read back, frame
 * naming, and errors (exit status, message, no output file left).
 */
#include "harness.h"
#include "scanplane.h"

#include <sys/stat.h>
#include <sys/wait.h>

static char dir[1024];

static int run(const char *fmt, const char *a)
{
    char cmd[20000], cli[2048];
    const char *c = getenv("SP_CLI");
    snprintf(cli, sizeof cli, "%s", c ? c : "./scanplane");
    snprintf(cmd, sizeof cmd, fmt, cli, a);
    int s = system(cmd);
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

TEST(occlude_matches_library)
{
    char path[4096], cmd[8192];
    snprintf(path, sizeof path, "%s/p.hiro", dir);
    remove(path);
    snprintf(cmd, sizeof cmd, "-o %s --set scanplanes=16 --frame 3 -q", path);
    CHECK(run("%s occlude %s", cmd) == 0);
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset file, lib;
    CHECK(sp_hiro_read(&ctx, path, &file) == SP_OK);
    sp_scene sc;
    CHECK(sp_scene_default(&ctx, &sc) == SP_OK);
    sp_display d = sc.display;
    d.scanplanes = 16;
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    CHECK(sp_occlude_scene(&ctx, &sc, &d, 3, &o, &lib, NULL) == SP_OK);
    CHECK(sp_pointset_count(&lib) > 20);
    CHECK(sp_pointset_count(&file) == sp_pointset_count(&lib));
    int same = 1;
    for (int j = 0; j < lib.nlines && j < file.nlines && same; j++)
        for (int i = 0; i < lib.lines[j].count && same; i++) {
            const sp_emitter *a = &lib.lines[j].pts[i], *b = &file.lines[j].pts[i];
            same = fabs(a->x - b->x) < 1e-6 && fabs(a->z - b->z) < 1e-6 &&
                   a->nregions == b->nregions;
        }
    CHECK(same);
    sp_pointset_free(&file);
    sp_pointset_free(&lib);
    sp_scene_free(&sc);
}

TEST(all_frames_naming)
{
    char cmd[4096], p[2048];
    snprintf(cmd, sizeof cmd, "-o %s/anim.hiro --set scanplanes=8 --frames all -q", dir);
    CHECK(run("%s occlude %s", cmd) == 0);
    snprintf(p, sizeof p, "%s/anim_0000.hiro", dir);
    CHECK(exists(p));
    snprintf(p, sizeof p, "%s/anim_0011.hiro", dir);
    CHECK(exists(p)); /* the tumbling cubes have 12 frames */
}

TEST(errors)
{
    char cmd[4096], p[2048];
    snprintf(p, sizeof p, "%s/never.hiro", dir);
    remove(p);
    snprintf(cmd, sizeof cmd, "%s/no_such_scene.yaml -o %s 2>/dev/null", dir, p);
    CHECK(run("%s occlude %s", cmd) == 1);
    CHECK(!exists(p));
    snprintf(cmd, sizeof cmd, "-o %s --frame 99 2>/dev/null", p);
    CHECK(run("%s occlude %s", cmd) == 2); /* a usage error, as in render and preview */
    CHECK(!exists(p));
    CHECK(run("%s occlude %s", "--bogus 2>/dev/null") == 2);
    /* one spelling: near misses are usage errors that name the right one */
    const char *bf[] = {"--backface-cull", ""};
    for (int k = 0; k < 2; k++) {
        snprintf(cmd, sizeof cmd, "-o %s/bf%d.hiro --set scanplanes=16 %s -q", dir, k, bf[k]);
        CHECK(run("%s occlude %s", cmd) == 0);
    }
    char cmp[8192];
    snprintf(cmp, sizeof cmp, "cmp -s %s/bf0.hiro %s/bf1.hiro", dir, dir);
    CHECK(system(cmp) != 0); /* culling changes the tumbling cubes' points */
    const char *near[] = {"--backface-culling", "--cull-backfaces"};
    for (int k = 0; k < 2; k++) {
        char out[1100], args[1100];
        snprintf(args, sizeof args, "occlude -o %s/bfx.hiro %s", dir, near[k]);
        snprintf(out, sizeof out, "%s/bfx.txt", dir);
        CHECK(SP_TEST_RUN(args, out) == 2);
        char *msg = sp_test_slurp(out);
        CHECK(msg && strstr(msg, "unknown option"));
        if (k == 0) /* a near miss names the one spelling */
            CHECK(msg && strstr(msg, "did you mean '--backface-cull'"));
        free(msg);
    }
    snprintf(cmd, sizeof cmd, "-o %s --amplitude inf 2>/dev/null", p);
    CHECK(run("%s occlude %s", cmd) == 2); /* refused up front, not at writing */
    CHECK(!exists(p));
    CHECK(run("%s occlude %s", "2>/dev/null") == 2); /* no -o */
    CHECK(run("%s occlude %s", "--help >/dev/null") == 0);
    CHECK(run("%s render %s", "--help >/dev/null") == 0);
    CHECK(run("%s render %s", "--frames 40 -o /nonexistent_dir_x 2>/dev/null") == 2);
}

TEST(render_one_frame)
{
    char cmd[4096], p[2048];
    snprintf(cmd, sizeof cmd,
             "-o %s/r --frames 2 --set samples=4096 --set scanplanes=8 --no-view -q", dir);
    CHECK(run("%s render %s", cmd) == 0);
    const char *files[] = {"frame_0002.npy", "frame_0002.png", "frame_0002.raw",
                           "frame_0002.json", "frame_0002.hiro", "preview_0002.png"};
    for (int k = 0; k < 6; k++) {
        snprintf(p, sizeof p, "%s/r/%s", dir, files[k]);
        CHECK_MSG(exists(p), "%s missing", p);
    }
    snprintf(p, sizeof p, "%s/r/frame_0001.npy", dir);
    CHECK(!exists(p));
    /* --frame N selects one frame, as in occlude and preview */
    snprintf(cmd, sizeof cmd,
             "-o %s/r1 --frame 1 --set samples=4096 --set scanplanes=8 --no-view "
             "--no-preview -q", dir);
    CHECK(run("%s render %s", cmd) == 0);
    snprintf(p, sizeof p, "%s/r1/frame_0001.npy", dir);
    CHECK(exists(p));
    snprintf(p, sizeof p, "%s/r1/frame_0000.npy", dir);
    CHECK(!exists(p));
}

/* README: scene objects that reach z >= 0 get a warning (occlude, not only
 * preview) with the share of their points lost (the imaged-volume check,
 * docs/scene.md); those points are culled, the file is still written. */
TEST(warns_in_front)
{
    char scene[2048], cmd[8192], p[2048], log[2048];
    snprintf(scene, sizeof scene, "%s/front.yaml", dir);
    snprintf(p, sizeof p, "%s/front.hiro", dir);
    snprintf(log, sizeof log, "%s/front.log", dir);
    sp_test_write(scene, "objects:\n  - name: nosy\n    model: {shape: cube, size: 4}\n"
                         "    transform: [{translate: [0, 0, 1]}]\n");
    snprintf(cmd, sizeof cmd, "%s -o %s --set scanplanes=16 2>%s", scene, p, log);
    CHECK(run("%s occlude %s", cmd) == 0);
    CHECK(exists(p));
    FILE *f = fopen(log, "r");
    char text[4096] = "";
    if (f) {
        size_t n = fread(text, 1, sizeof text - 1, f);
        text[n] = '\0';
        fclose(f);
    }
    CHECK_MSG(strstr(text, "nosy") && strstr(text, "in front of the hologram") &&
                  strstr(text, "% of its"), "stderr: %s", text);
}

int main(void)
{
    sp_test_path(dir, sizeof dir, "SP_BINARY_DIR", "test_cli_occlude_tmp");
    mkdir(dir, 0777);
    RUN(occlude_matches_library);
    RUN(all_frames_naming);
    RUN(errors);
    RUN(render_one_frame);
    RUN(warns_in_front);
    return sp_test_summary();
}
