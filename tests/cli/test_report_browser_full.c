/*
 * test_report_browser_full.c -- the render report in a real browser:
 * headless Chromium loads tests/cli/report_check.html from disk, which
 * opens a fresh `scanplane render` report (index.html) in an iframe and
 * checks that every image decodes and that each sweep's slider changes the
 * view (file, pixels, caption); --dump-dom hands back its verdict.  The
 * checker must also fail: on a copy of the report with one sweep image
 * deleted, and on a copy whose slider script does nothing.
 *
 * Chromium: $SP_CHROMIUM, else /usr/bin/chromium (Debian's package, which
 * scripts/install-deps.sh installs).  Without it the test is skipped (exit
 * 77, CTest's SKIP_RETURN_CODE); with it, any failure is a failure.
 */
#include "harness.h"

#include <sys/stat.h>
#include <unistd.h>

#define OUT "report_browser_out"

static const char *chromium(void)
{
    const char *c = getenv("SP_CHROMIUM");
    return c && *c ? c : "/usr/bin/chromium";
}

/* Run the checker page on dir/index.html; the verdict line, malloc'd. */
static char *check_report(const char *dir, const char *tag)
{
    char cwd[1024], cmd[8192], dom[600], prof[1200];
    if (!getcwd(cwd, sizeof cwd))
        return NULL;
    const char *src = getenv("SP_SOURCE_DIR");
    snprintf(dom, sizeof dom, "report_browser_%s.dom", tag);
    snprintf(prof, sizeof prof, "%s/report_browser_profile_%s", cwd, tag);
    snprintf(cmd, sizeof cmd,
             "rm -rf '%s' && timeout 150 '%s' --headless --no-sandbox --disable-gpu "
             "--disable-quic --no-first-run --disable-background-networking "
             "--disable-component-update --disable-sync --user-data-dir='%s' "
             "--allow-file-access-from-files --virtual-time-budget=20000 --dump-dom "
             "'file://%s/tests/cli/report_check.html?report=file://%s/%s/index.html' "
             "> '%s' 2> '%s.err'; rm -rf '%s'",
             prof, chromium(), prof, src ? src : "..", cwd, dir, dom, dom, prof);
    int rc = system(cmd);
    CHECK_MSG(WIFEXITED(rc) && WEXITSTATUS(rc) == 0, "chromium exited with %d (see %s.err)",
              WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, dom);
    char *s = sp_test_slurp(dom);
    const char *p = s ? strstr(s, "<pre id=\"result\">") : NULL;
    char *verdict = NULL;
    if (p) {
        p += strlen("<pre id=\"result\">");
        const char *e = strchr(p, '<');
        size_t n = e ? (size_t)(e - p) : strlen(p);
        verdict = malloc(n + 1);
        if (verdict) {
            memcpy(verdict, p, n);
            verdict[n] = '\0';
        }
    }
    free(s);
    printf("%s: %s\n", tag, verdict ? verdict : "(no verdict in the DOM)");
    return verdict;
}

TEST(report_works_in_chromium)
{
    CHECK(system("rm -rf " OUT " " OUT "_missing " OUT "_dead") == 0);
    CHECK(SP_TEST_RUN("render -o " OUT " --frames 0-1 --set scanplanes=12 --set samples=8192 "
                      "--view-count 4 -q", "report_browser.log") == 0);
    char *v = check_report(OUT, "good");
    CHECK_MSG(v && !strncmp(v, "PASS images=6 sweeps=2 steps=8", 30), "%s", v ? v : "");
    free(v);
    /* the checker fails when an image of a sweep is missing ... */
    CHECK(system("cp -r " OUT " " OUT "_missing && rm " OUT "_missing/view_eye01_0001.png") == 0);
    v = check_report(OUT "_missing", "missing");
    CHECK_MSG(v && !strncmp(v, "FAIL", 4) && strstr(v, "view_eye01_0001.png"), "%s",
              v ? v : "");
    free(v);
    /* ... and when the slider does not change the view */
    CHECK(system("cp -r " OUT " " OUT "_dead && sed -i 's/sl.addEventListener/void/' "
                 OUT "_dead/index.html") == 0);
    v = check_report(OUT "_dead", "dead");
    CHECK_MSG(v && !strncmp(v, "FAIL", 4), "%s", v ? v : "");
    free(v);
}

int main(void)
{
    if (access(chromium(), X_OK) != 0) {
        printf("skip: no chromium at %s\n", chromium());
        return 77;
    }
    RUN(report_works_in_chromium);
    return sp_test_summary();
}
