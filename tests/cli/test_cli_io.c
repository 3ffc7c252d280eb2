/*
 * test_cli_io.c -- the `fringe` and `demo` verbs, run as a program (path in
 * env SP_CLI): help, usage and input errors with their exit codes and
 * messages, all three output formats, and the demo folder.
 */
#include "harness.h"
#include "scanplane.h"

#include <sys/stat.h>
#include <sys/wait.h>

#define run(args) SP_TEST_RUN(args, "cli_io_out.txt")
#define cli() sp_test_cli()

/* 1 when the last run's output contains s. */
static int output_has(const char *s)
{
    FILE *f = fopen("cli_io_out.txt", "rb");
    if (!f)
        return 0;
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    int ok = strstr(buf, s) != NULL;
    if (!ok)
        fprintf(stderr, "output lacks '%s':\n%s\n", s, buf);
    return ok;
}

static long file_size(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 ? (long)st.st_size : -1;
}

#define SMALL "--set scanplanes=3 --set samples=2048 -q"

TEST(help)
{
    CHECK(run("fringe --help") == 0 && output_has("usage: scanplane fringe") &&
          output_has("--png-bits") && output_has("--threads"));
    CHECK(run("demo --help") == 0 && output_has("usage: scanplane demo") &&
          output_has("points.hiro"));
}

TEST(usage_errors)
{
    CHECK(run("fringe") == 2 && output_has("missing the point file"));
    sp_test_write("cli_io_ok.hiro", "0 0.1 -20 0 1\n");
    CHECK(run("fringe cli_io_ok.hiro") == 2 && output_has("missing an output"));
    CHECK(run("fringe cli_io_ok.hiro -o x.npy --png-bits 12") == 2 &&
          output_has("--png-bits expects 8 or 16"));
    CHECK(run("fringe cli_io_ok.hiro -o x.npy --clip 60") == 2 && output_has("--clip"));
    CHECK(run("fringe cli_io_ok.hiro -o x.npy --bogus") == 2 && output_has("unknown option"));
    CHECK(run("fringe cli_io_ok.hiro -o x.tiff " SMALL) == 1 &&
          output_has("unknown output format"));
    CHECK(run("demo stray") == 2);
}

TEST(input_errors)
{
    sp_test_write("cli_io_bad.hiro", "# comment\n0 0.1 -20 0 1\n1 0.2 -20 zz 1\n");
    CHECK(run("fringe cli_io_bad.hiro -o cli_io_bad.npy " SMALL) == 1);
    CHECK(output_has("cli_io_bad.hiro:3: field 4 (phase): 'zz' is not a number"));
    CHECK(file_size("cli_io_bad.npy") == -1);
    CHECK(run("fringe cli_io_missing.hiro -o cli_io_bad.npy " SMALL) == 1 &&
          output_has("cli_io_missing.hiro"));
    /* scanplane 5 on a 3-line display */
    sp_test_write("cli_io_tall.hiro", "scanplane 5\n0 0.1 -20 0 1\n");
    CHECK(run("fringe cli_io_tall.hiro -o cli_io_bad.npy " SMALL) == 1 &&
          output_has("scanplane 5") && output_has("3 scanplanes"));
    CHECK(run("fringe cli_io_ok.hiro -o cli_io_bad.npy --set samples=0 -q") == 1 &&
          output_has("samples"));
}

TEST(fringe_all_formats)
{
    /* asymmetric: different points per line */
    sp_test_write("cli_io_pts.hiro", "0 0.2 -20 0 1\n1 0.25 -22 0 1\n0 -0.3 -35 1 0.5 1 -0.5 0.5\n"
                                     "scanplane 2\n0 0.4 -50 2 2 linear 1\n");
    remove("cli_io_f.npy");
    CHECK(run("fringe cli_io_pts.hiro -o cli_io_f.npy -o cli_io_f.png -o cli_io_f.raw "
              "--clip 1 " SMALL) == 0);
    CHECK(file_size("cli_io_f.raw") == 3 * 2048);
    CHECK(file_size("cli_io_f.png") > 0 && file_size("cli_io_f.json") > 0);
    sp_context ctx;
    sp_context_init(&ctx);
    float *v = NULL;
    int r = 0, c = 0;
    CHECK(sp_npy_read_f32(&ctx, "cli_io_f.npy", &v, &r, &c) == SP_OK);
    CHECK(r == 3 && c == 2048);
    /* every row lit, and the rows differ (asymmetric scene) */
    double e[3] = {0, 0, 0};
    for (int i = 0; v && i < 3 * 2048; i++)
        e[i / 2048] += (double)v[i] * v[i];
    CHECK(e[0] > 0 && e[1] > 0 && e[2] > 0 && e[0] != e[1] && e[1] != e[2]);
    free(v);
    sp_display d;
    sp_display_default(&d);
    CHECK(sp_display_load(&ctx, &d, "cli_io_f.json") == SP_OK && d.scanplanes == 3 &&
          d.samples == 2048);
    /* the same file read back through the png: the recorded display */
    CHECK(sp_fringe_read(&ctx, "cli_io_f.png", &v, &r, &c, &d) == SP_OK && r == 3 &&
          c == 2048);
    free(v);
}


/* The plumbing end to end: a two-line file through the CLI against the
 * closed form 2 A_R a cos(k r + phi - k x sin(theta)) / r (bipolar, 1/r,
 * every sample inside the Nyquist interval for these depths), with the
 * second line's point visible only on [-0.5, 0.3] mm. */
TEST(fringe_closed_form)
{
    sp_test_write("cli_io_cf.hiro", "0 0.2 -20 0.7 1.5\n0 -0.1 -30 0 1 1 -0.5 0.3\n");
    CHECK(run("fringe cli_io_cf.hiro -o cli_io_cf.npy --set scanplanes=2 --set samples=2048 "
              "--set preset=mark1-seed --set reference_angle_deg=3 --threads 1 --backend reference -q") == 0);
    sp_context ctx;
    sp_context_init(&ctx);
    float *v = NULL;
    int r = 0, c = 0;
    CHECK(sp_npy_read_f32(&ctx, "cli_io_cf.npy", &v, &r, &c) == SP_OK && r == 2 && c == 2048);
    const double k = 2 * M_PI / 632.8e-6, st = sin(3 * M_PI / 180);
    double maxerr = 0;
    int outside_nonzero = 0;
    for (int i = 0; v && i < 2048; i++) {
        double x = (i - 1023.5) * 0.001;
        double r0 = hypot(x - 0.2, 20.0), r1 = hypot(x + 0.1, 30.0);
        double want0 = 2 * 1.5 * cos(k * r0 + 0.7 - k * x * st) / r0;
        double want1 = 2 * cos(k * r1 - k * x * st) / r1;
        maxerr = fmax(maxerr, fabs(v[i] - want0));
        if (x > -0.499 && x < 0.299)
            maxerr = fmax(maxerr, fabs(v[2048 + i] - want1));
        else if (x < -0.501 || x > 0.301)
            outside_nonzero += v[2048 + i] != 0;
    }
    CHECK_MSG(maxerr < 2e-5, "max error %g", maxerr);
    CHECK(outside_nonzero == 0);
    free(v);
}

TEST(demo)
{
    CHECK(run("demo -o cli_io_demo/sub --set scanplanes=8 --set samples=4096") == 0);
    CHECK(output_has("wrote cli_io_demo/sub/fringe.npy"));
    const char *names[] = {"points.hiro", "fringe.npy", "fringe.png", "fringe.raw",
                           "fringe.json"};
    for (int k = 0; k < 5; k++) {
        char p[256];
        snprintf(p, sizeof p, "cli_io_demo/sub/%s", names[k]);
        CHECK_MSG(file_size(p) > 0, "%s missing", p);
    }
    CHECK(file_size("cli_io_demo/sub/fringe.raw") == 8 * 4096);
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, "cli_io_demo/sub/points.hiro", &ps) == SP_OK);
    CHECK(ps.nlines <= 8 && sp_pointset_count(&ps) > 10);
    sp_pointset_free(&ps);
    /* an output folder that cannot be made */
    sp_test_write("cli_io_file", "x");
    CHECK(run("demo -o cli_io_file/sub -q") == 1 && output_has("cli_io_file/sub"));
}

int main(void)
{
    RUN(help);
    RUN(usage_errors);
    RUN(input_errors);
    RUN(fringe_all_formats);
    RUN(fringe_closed_form);
    RUN(demo);
    return sp_test_summary();
}
