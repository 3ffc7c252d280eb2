/*
 * test_render_report.c -- the HTML report of `scanplane render`
 * (index.html), read as text: every image and link it names is a file the
 * run wrote beside it (relative paths, no network), each sweep lists its
 * eyes with the positions their sidecars record, the display and the stage
 * timings are there, --no-report writes none, and a run that fails leaves
 * none (not even an earlier run's).  The browser test is
 * test_report_browser_full.c.
 */
#include "harness.h"
#include "scanplane.h"

#include <sys/stat.h>
#include <unistd.h>

#define OUT "render_report_out"
#define RENDER_ARGS "--frames 0-1 --set scanplanes=12 --set samples=8192 --view-count 3 -q"

static int exists(const char *dir, const char *name)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%.*s", dir, 900, name);
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

/* Every value of attribute attr="..." in html must name a file in dir
 * (relative, no scheme, no ".."); returns how many there were. */
static int check_refs(const char *html, const char *attr, const char *dir)
{
    char key[32];
    snprintf(key, sizeof key, " %s=\"", attr);
    int n = 0;
    for (const char *p = strstr(html, key); p; p = strstr(p + 1, key)) {
        const char *v = p + strlen(key), *e = strchr(v, '"');
        if (!e)
            break;
        char name[512];
        snprintf(name, sizeof name, "%.*s", (int)(e - v), v);
        if (name[0] == '#')
            continue; /* a link inside the page */
        n++;
        CHECK_MSG(!strchr(name, ':') && name[0] != '/' && !strstr(name, ".."),
                  "%s=\"%s\" is not a plain relative path", attr, name);
        CHECK_MSG(exists(dir, name), "%s=\"%s\": no such file", attr, name);
    }
    return n;
}

/* The eye positions in the report's list for frame f against the sidecars
 * view_eyeKK_NNNN.json. */
static void check_sweep_list(const char *html, int f, int count)
{
    char id[64];
    snprintf(id, sizeof id, "id=\"views-%04d\">", f);
    const char *p = strstr(html, id);
    CHECK_MSG(p != NULL, "no view list for frame %d", f);
    for (int k = 0; p && k < count; k++) {
        char src[64], side[600];
        snprintf(src, sizeof src, "{\"src\": \"view_eye%02d_%04d.png\", \"x\": ", k, f);
        const char *q = strstr(p, src);
        CHECK_MSG(q != NULL, "frame %d lacks eye %d", f, k);
        if (!q)
            continue;
        double x = strtod(q + strlen(src), NULL);
        snprintf(side, sizeof side, OUT "/view_eye%02d_%04d.json", k, f);
        char *js = sp_test_slurp(side);
        const char *e = js ? strstr(js, "\"eye_x_mm\": ") : NULL;
        CHECK_MSG(e && fabs(strtod(e + 12, NULL) - x) < 1e-4 * (1 + fabs(x)),
                  "eye %d: report x %g vs sidecar", k, x);
        free(js);
    }
}

TEST(report_names_only_files_beside_it)
{
    CHECK(system("rm -rf " OUT) == 0);
    CHECK(SP_TEST_RUN("render -o " OUT " " RENDER_ARGS, "render_report.log") == 0);
    char *html = sp_test_slurp(OUT "/index.html");
    CHECK(html != NULL);
    if (!html)
        return;
    CHECK(!strncmp(html, "<!DOCTYPE html>", 15) && strstr(html, "</html>"));
    int nimg = check_refs(html, "src", OUT), nlink = check_refs(html, "href", OUT);
    CHECK_MSG(nimg == 6 && nlink == 2, "%d images, %d links", nimg, nlink);
    CHECK(!strstr(html, "http:") && !strstr(html, "https:") && !strstr(html, "src=\"//"));
    const char *want[] = {"preview_0000.png", "view_0000.png", "view_0001.gif",
                          "reference_angle_deg", "single_sideband", "occlusion", "fringe",
                          "encode", "views", "type=\"range\"", "frame-0001"};
    for (size_t i = 0; i < sizeof want / sizeof *want; i++)
        CHECK_MSG(strstr(html, want[i]) != NULL, "report lacks %s", want[i]);
    for (int f = 0; f < 2; f++)
        check_sweep_list(html, f, 3);
    /* the sweep's files exist too (the list is read by the page's script) */
    CHECK(exists(OUT, "view_eye00_0001.png") && exists(OUT, "view_eye02_0001.png"));
    free(html);
}

TEST(no_report_and_failed_runs)
{
    CHECK(system("rm -rf " OUT "2") == 0);
    CHECK(SP_TEST_RUN("render -o " OUT "2 --no-report " RENDER_ARGS, "render_report.log") == 0);
    CHECK(!exists(OUT "2", "index.html") && exists(OUT "2", "frame_0001.npy"));
    /* an earlier report, then a run that fails at frame 1 (its point file
     * cannot be written: a directory stands in the way) */
    sp_test_write(OUT "2/index.html", "<!DOCTYPE html><title>stale</title>");
    CHECK(system("rm -f " OUT "2/frame_0001.hiro && mkdir " OUT "2/frame_0001.hiro") == 0);
    CHECK(SP_TEST_RUN("render -o " OUT "2 " RENDER_ARGS, "render_report.log") == 1);
    CHECK(!exists(OUT "2", "index.html"));
}

int main(void)
{
    RUN(report_names_only_files_beside_it);
    RUN(no_report_and_failed_runs);
    return sp_test_summary();
}
