/*
 * test_stream_render.c -- `scanplane render --stream` (band by band:
 * occlusion, point file, fringe rows into a spill, encoders at the end)
 * writes the files of the whole-frame render byte for byte: the point files,
 * .npy .png .raw and their sidecars, the previews; on the tumbling cubes
 * (wireframe, 3 frames) and the dense bunny (when glmark2-data's bunny is
 * installed), on displays whose line counts are not a multiple of the band
 * (so that the last band is short), with 1 and 2 threads; and with
 * --clip 2.5 --png-bits 16 (the percentiles gathered band by band).  The report says
 * why there are no views, and no spill file is left behind.
 */
#include "harness.h"
#include "scanplane.h"

#include <dirent.h>
#include <string.h>
#include <sys/stat.h>

#define run(args) SP_TEST_RUN(args, "stream_render_out.txt")

/* The whole of a file (malloc'd, *n bytes), or NULL. */
static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc(len > 0 ? (size_t)len : 1);
    *n = buf ? fread(buf, 1, (size_t)len, f) : 0;
    fclose(f);
    return buf;
}

/* Every file of dir a but index.html is in b with the same bytes; b holds
 * nothing else but index.html. */
static int same_files(const char *a, const char *b)
{
    DIR *da = opendir(a), *db = opendir(b);
    int ok = da && db, files = 0;
    for (struct dirent *e; ok && (e = readdir(da));) {
        if (e->d_name[0] == '.' || !strcmp(e->d_name, "index.html") ||
            !strncmp(e->d_name, "view_", 5))
            continue;
        char pa[4200], pb[4200];
        snprintf(pa, sizeof pa, "%s/%s", a, e->d_name);
        snprintf(pb, sizeof pb, "%s/%s", b, e->d_name);
        size_t na = 0, nb = 0;
        char *x = slurp(pa, &na), *y = slurp(pb, &nb);
        ok = x && y && na == nb && !memcmp(x, y, na);
        if (!ok)
            fprintf(stderr, "%s differs from %s\n", pb, pa);
        free(x);
        free(y);
        files++;
    }
    for (struct dirent *e; ok && (e = readdir(db));)
        if (strstr(e->d_name, "spill") || !strncmp(e->d_name, "view_", 5) ||
            strstr(e->d_name, ".tmp")) {
            fprintf(stderr, "%s/%s: not a file of the render\n", b, e->d_name);
            ok = 0;
        }
    if (da)
        closedir(da);
    if (db)
        closedir(db);
    return ok && files >= 6;
}

static void check_scene(const char *scene, const char *frames, const char *display,
                        const char *tag)
{
    char args[2048], whole[64], streamed[64];
    snprintf(whole, sizeof whole, "stream_whole_%s", tag);
    for (int th = 1; th <= 2; th++) {
        snprintf(streamed, sizeof streamed, "stream_band_%s_%d", tag, th);
        snprintf(args, sizeof args, "render %s -o %s --frames %s %s --no-view -q --threads 2",
                 scene, whole, frames, display);
        if (th == 1)
            CHECK_MSG(run(args) == 0, "%s", args);
        snprintf(args, sizeof args, "render %s -o %s --frames %s %s --stream -q --threads %d",
                 scene, streamed, frames, display, th);
        CHECK_MSG(run(args) == 0, "%s", args);
        CHECK_MSG(same_files(whole, streamed), "%s: --stream with %d threads", tag, th);
        char path[128];
        snprintf(path, sizeof path, "%s/index.html", streamed);
        char *html = sp_test_slurp(path);
        CHECK(html && strstr(html, "--stream: the eye views need the whole frame"));
        free(html);
    }
}

TEST(wireframe_frames)
{
    /* 4096 samples: bands of 16 lines, 40 lines = 16 + 16 + 8 */
    check_scene("", "0-2", "--set preset=mark1 --set scanplanes=40 --set samples=4096",
                "cubes");
}

TEST(clip_and_16_bits)
{
    /* the byte mapping from the clip percentiles (gathered band by band), 16-bit PNG */
    check_scene("", "1", "--set preset=mark1 --set scanplanes=40 --set samples=4096 --clip 2.5 "
                "--png-bits 16", "clip");
    /* and they do change the files: not the min-max 8-bit ones */
    size_t na = 0, nb = 0;
    char *a = slurp("stream_whole_clip/frame_0001.raw", &na);
    CHECK(run("render -o stream_whole_plain --frames 1 --set preset=mark1 --set scanplanes=40 "
              "--set samples=4096 --no-view -q") == 0);
    char *b = slurp("stream_whole_plain/frame_0001.raw", &nb);
    CHECK(a && b && na == nb && memcmp(a, b, na) != 0);
    free(a);
    free(b);
    CHECK(run("render -o stream_bad_clip --clip 50 --stream -q") == 2);
    CHECK(run("render -o stream_bad_clip --png-bits 12 --stream -q") == 2);
}

TEST(dense_bunny)
{
    struct stat st;
    if (stat("/usr/share/glmark2/models/bunny.obj", &st)) {
        fprintf(stderr, "skipped: glmark2-data's bunny.obj is not installed\n");
        return;
    }
    char scene[4200];
    snprintf(scene, sizeof scene, "%s/examples/bunny_dense.yaml",
             getenv("SP_SOURCE_DIR") ? getenv("SP_SOURCE_DIR") : "..");
    /* 2^21 / 65536 = 32 -> 16-line bands over 37 lines */
    check_scene(scene, "0", "--set preset=mark1 --set scanplanes=37 --set samples=65536",
                "bunny");
}

TEST(stream_errors_leave_nothing)
{
    /* an output folder that cannot take files: an error, no files */
    CHECK(run("render -o /proc/stream_render_nowhere --stream --frames 0 -q") != 0);
}

int main(void)
{
    RUN(wireframe_frames);
    RUN(clip_and_16_bits);
    RUN(dense_bunny);
    RUN(stream_errors_leave_nothing);
    return sp_test_summary();
}
