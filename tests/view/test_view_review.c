/* test_view_review.c -- review fixes of the view stage: a non-finite fringe
 * sample is refused by name (not an image of NaNs), an eye too far for the
 * padded spectrum is refused (no int overflow), `--eye X,Z` with Z <= 0
 * is a usage error (not a silent move to the viewer distance), and a .npy
 * fringe with a plain display file beside it is viewed on that display. */
#include "view_test_util.h"

#include <sys/wait.h>
#include <unistd.h>

static sp_context ctx;

static void small(sp_display *d)
{
    sp_display_default(d);
    d->nyquist = SP_NYQUIST_SEED; /* the seed's rule (preset mark1-seed) */
    d->reference_angle_deg = 0.0;
    d->samples = 4096;
    d->scanplanes = 3;
}

/* NaN or infinity anywhere in the frame: SP_ERR_RANGE naming scanplane and
 * sample, for the image and for the pupil-field diagnostic. */
TEST(non_finite_fringe_refused)
{
    sp_display d;
    small(&d);
    vt_point p = vt_pt(0.4, -30.0, 1.0);
    const vt_point *l[3] = {&p, NULL, &p};
    int n[3] = {1, 0, 1};
    float *f = vt_frame(&d, l, n);
    CHECK(f != NULL);
    if (!f)
        return;
    sp_view_opts o;
    sp_view_opts_default(&o);
    sp_view_image im;
    CHECK(sp_view_render(&ctx, &d, f, &o, &im) == SP_OK);
    sp_view_image_free(&im);
    f[2 * 4096 + 17] = NAN;
    CHECK(sp_view_render(&ctx, &d, f, &o, &im) == SP_ERR_RANGE);
    CHECK_MSG(strstr(ctx.error, "sample 17 of scanplane 2") != NULL, "%s", ctx.error);
    sp_view_image_free(&im);
    f[2 * 4096 + 17] = 0;
    f[5] = INFINITY;
    CHECK(sp_view_render(&ctx, &d, f, &o, &im) == SP_ERR_RANGE);
    sp_view_image_free(&im);
    double p0, dp, *field = NULL;
    int np;
    CHECK(sp_view_pupil_field(&ctx, &d, f, &o, &p0, &dp, &np, &field) == SP_ERR_RANGE);
    CHECK(field == NULL);
    free(field);
    CHECK(sp_view_pupil_field(&ctx, &d, f + 4096, &o, &p0, &dp, &np, &field) == SP_OK);
    free(field);
    free(f);
}

/* An absurdly distant eye is a clear error, not an int overflow of the
 * padded length (UB) or a multi-gigabyte allocation; a far but sane eye works. */
TEST(distant_eye)
{
    sp_display d;
    small(&d);
    float *f = calloc((size_t)d.scanplanes * d.samples, sizeof *f);
    CHECK(f != NULL);
    if (!f)
        return;
    sp_view_opts o;
    sp_view_opts_default(&o);
    sp_view_image im;
    const double far[2] = {1e20, 1e10};
    for (int i = 0; i < 2; i++) {
        o.eye_z_mm = far[i];
        CHECK(sp_view_render(&ctx, &d, f, &o, &im) == SP_ERR_RANGE);
        CHECK_MSG(strstr(ctx.error, "too far") != NULL, "%s", ctx.error);
        sp_view_image_free(&im);
    }
    o.eye_z_mm = 2e4;
    CHECK(sp_view_render(&ctx, &d, f, &o, &im) == SP_OK);
    sp_view_image_free(&im);
    /* a span whose width overflows would give NaN column positions */
    o.eye_z_mm = 0;
    o.x_min_mm = -1e308;
    o.x_max_mm = 1e308;
    CHECK(sp_view_render(&ctx, &d, f, &o, &im) == SP_ERR_INVALID);
    sp_view_image_free(&im);
    free(f);
}

TEST(cli_eye_z_and_plain_display)
{
    const char *cli = getenv("SP_CLI");
    if (!cli || access(cli, X_OK) != 0) {
        printf("skip cli: no scanplane executable\n");
        return;
    }
    const char *b = getenv("SP_BINARY_DIR");
    char dir[512], path[700], cmd[3000];
    snprintf(dir, sizeof dir, "%s/view_review_out", b ? b : "/tmp");
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", dir, dir);
    CHECK(system(cmd) == 0);
    sp_display d;
    small(&d);
    d.wavelength_nm = 532.0;
    vt_point p = vt_pt(0.4, -30.0, 1.0);
    const vt_point *l[3] = {NULL, &p, NULL};
    int n[3] = {0, 1, 0};
    float *f = vt_frame(&d, l, n);
    snprintf(path, sizeof path, "%s/fr.npy", dir);
    CHECK(f && sp_npy_write_f32(&ctx, path, f, d.scanplanes, d.samples) == SP_OK);
    free(f);
    /* a plain display file as the sidecar (no "format" / "files") */
    snprintf(path, sizeof path, "%s/fr.json", dir);
    FILE *j = fopen(path, "w");
    CHECK(j != NULL);
    if (j) {
        fprintf(j, "{\"display\": {\"samples\": 4096, \"scanplanes\": 3, "
                   "\"wavelength_nm\": 532, \"preset\": \"mark1-seed\"}}\n");
        fclose(j);
    }
    snprintf(cmd, sizeof cmd, "'%s' view '%s/fr.npy' -q --focus -30 -o '%s/v.npy'", cli, dir,
             dir);
    CHECK(system(cmd) == 0);
    snprintf(path, sizeof path, "%s/v.json", dir);
    char *s = sp_test_slurp(path);
    CHECK_MSG(s && strstr(s, "\"wavelength_nm\": 532,"), "view.json: %s", s ? s : "(none)");
    free(s);
    /* an eye at or behind the hologram is refused, nothing written */
    snprintf(cmd, sizeof cmd, "'%s' view '%s/fr.npy' -q --eye 0,-5 -o '%s/bad.npy' 2>/dev/null",
             cli, dir, dir);
    CHECK(WEXITSTATUS(system(cmd)) == 2);
    snprintf(cmd, sizeof cmd, "'%s' view '%s/fr.npy' -q --eye 3,0 -o '%s/bad.npy' 2>/dev/null",
             cli, dir, dir);
    CHECK(WEXITSTATUS(system(cmd)) == 2);
    snprintf(path, sizeof path, "%s/bad.npy", dir);
    CHECK(access(path, F_OK) != 0);
    /* a sweep asked for as .npy also writes the float32 frames */
    snprintf(cmd, sizeof cmd, "'%s' view '%s/fr.npy' -q --sweep 2 -o '%s/sw.npy'", cli, dir,
             dir);
    CHECK(system(cmd) == 0);
    const char *want[4] = {"sw.gif", "sw_0001.png", "sw_0000.npy", "sw_0001.npy"};
    for (int k = 0; k < 4; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, want[k]);
        CHECK_MSG(access(path, F_OK) == 0, "missing %s", want[k]);
    }
    float *sv = NULL;
    int sr = 0, sc = 0;
    snprintf(path, sizeof path, "%s/sw_0001.npy", dir);
    CHECK(sp_npy_read_f32(&ctx, path, &sv, &sr, &sc) == SP_OK && sr == 3 && sc > 0);
    free(sv);
    /* --sweep 1: the one eye sits at the view-zone centre, not its edge */
    snprintf(cmd, sizeof cmd, "'%s' view '%s/fr.npy' -q --sweep 1 -o '%s/one.gif'", cli, dir,
             dir);
    CHECK(system(cmd) == 0);
    snprintf(path, sizeof path, "%s/one_0000.json", dir);
    s = sp_test_slurp(path);
    const char *ex = s ? strstr(s, "\"eye_x_mm\": ") : NULL;
    CHECK_MSG(ex && fabs(strtod(ex + 12, NULL)) < 1e-9, "%s", s ? s : "(none)");
    free(s);
    /* a positive Z is still honoured */
    snprintf(cmd, sizeof cmd, "'%s' view '%s/fr.npy' -q --eye 2,450 -o '%s/ok.npy'", cli, dir,
             dir);
    CHECK(system(cmd) == 0);
    snprintf(path, sizeof path, "%s/ok.json", dir);
    s = sp_test_slurp(path);
    CHECK(s && strstr(s, "\"eye_z_mm\": 450,"));
    free(s);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(non_finite_fringe_refused);
    RUN(distant_eye);
    RUN(cli_eye_z_and_plain_display);
    return sp_test_summary();
}
