/*
 * test_cli_field.c -- `scanplane fringe POINTS --field FIELD.npy`: the
 * complex object field through the program equals the library's
 * sp_fringe_field_line (so: before interference, without the reference's
 * factor), with or without -o outputs, with knotted points in the file;
 * its sidecar says what it is; a field that is not .npy, or that shares
 * its stem (sidecar) with an -o output, is refused with exit status 2 and
 * no file written.
 */
#include "harness.h"
#include "scanplane.h"

#include <unistd.h>

static const char POINTS[] = "0 -0.5 -30 0.1 1\n"
                             "1 0.7 -20 1.3 0.5 knots 4 0.2 0.9 0.4 1.1\n"
                             "2 -1.2 -45 0 0.8 1 -3 0.5 linear 0.1\n";

/* The complex64 payload of an .npy (after its header) into out[2 n]. */
static int read_c64(const char *path, float *out, int n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    unsigned char pre[10];
    int ok = fread(pre, 1, 10, f) == 10;
    int hlen = pre[8] | pre[9] << 8;
    char dict[512] = "";
    ok = ok && hlen < 512 && fread(dict, 1, (size_t)hlen, f) == (size_t)hlen &&
         strstr(dict, "'<c8'") != NULL;
    ok = ok && fread(out, sizeof(float), 2 * (size_t)n, f) == 2 * (size_t)n;
    fclose(f);
    return ok;
}

TEST(field_through_the_program_equals_the_library)
{
    sp_test_write("cli_field.hiro", POINTS);
    remove("cli_field_u.npy");
    remove("cli_field_u.json");
    CHECK(SP_TEST_RUN("fringe cli_field.hiro --field cli_field_u.npy --set scanplanes=1 "
                      "--set samples=8192 --set reference_angle_deg=-9.1 --backend reference -q",
                      "cli_field.log") == 0);
    static float got[2 * 8192];
    CHECK(read_c64("cli_field_u.npy", got, 8192));
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, "cli_field.hiro", &ps) == SP_OK);
    sp_display d;
    sp_display_default(&d);
    d.scanplanes = 1;
    d.samples = 8192;
    d.reference_angle_deg = -9.1;
    static double re[8192], im[8192];
    CHECK(sp_fringe_field_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, re, im) == SP_OK);
    double worst = 0, peak = 0;
    for (int i = 0; i < 8192; i++) {
        worst = fmax(worst, fabs(got[2 * i] - re[i]) + fabs(got[2 * i + 1] - im[i]));
        peak = fmax(peak, hypot(re[i], im[i]));
    }
    CHECK(peak > 1e-3);
    CHECK_MSG(worst <= 1e-6 * peak, "worst %.3g of peak %.3g", worst, peak);
    char *js = sp_test_slurp("cli_field_u.json");
    CHECK(js && strstr(js, "scanplane-field") && strstr(js, "complex64") &&
          strstr(js, "\"backend\": \"reference\""));
    free(js);
    sp_pointset_free(&ps);
    /* With fringe outputs beside it: both written, sidecars apart. */
    CHECK(SP_TEST_RUN("fringe cli_field.hiro -o cli_field_f.npy --field cli_field_u2.npy "
                      "--set scanplanes=1 --set samples=8192 -q",
                      "cli_field.log") == 0);
    CHECK(access("cli_field_f.npy", F_OK) == 0 && access("cli_field_f.json", F_OK) == 0 &&
          access("cli_field_u2.npy", F_OK) == 0 && access("cli_field_u2.json", F_OK) == 0);
}

TEST(bad_field_paths_are_refused)
{
    sp_test_write("cli_field.hiro", POINTS);
    static const char *const bad[] = {
        "fringe cli_field.hiro --field cli_field_bad.png",
        "fringe cli_field.hiro --field cli_field_bad",
        "fringe cli_field.hiro -o cli_field_bad.png --field cli_field_bad.npy",
        "fringe cli_field.hiro --field cli_field_bad.npy --field cli_field_bad2.npy",
        "fringe cli_field.hiro --field",
    };
    for (size_t c = 0; c < sizeof bad / sizeof bad[0]; c++) {
        remove("cli_field_bad.npy");
        remove("cli_field_bad.png");
        CHECK_MSG(SP_TEST_RUN(bad[c], "cli_field_bad.log") == 2, "case %zu: '%s'", c, bad[c]);
        CHECK(access("cli_field_bad.npy", F_OK) != 0 && access("cli_field_bad.png", F_OK) != 0);
    }
    char *log = NULL;
    SP_TEST_RUN(bad[2], "cli_field_bad.log");
    log = sp_test_slurp("cli_field_bad.log");
    CHECK(log && strstr(log, "share the stem") && strstr(log, "cli_field_bad_field.npy"));
    free(log);
}

int main(void)
{
    if (access(sp_test_cli(), X_OK) != 0) {
        printf("skip: no scanplane executable at %s\n", sp_test_cli());
        return 0;
    }
    RUN(field_through_the_program_equals_the_library);
    RUN(bad_field_paths_are_refused);
    return sp_test_summary();
}
