/* test_view_write.c -- view outputs: .npy round trip, the .json sidecar
 * (keys and the display read back), PNG size with the row repeat, the
 * animated GIF (frames, loop block, delay) read back with giflib, atomic
 * failure, and the `scanplane view` verb end to end when the CLI is built. */
#include "view_test_util.h"

#include <gif_lib.h>
#include <unistd.h>

static sp_context ctx;
static char dir[512];

static void setup_dir(void)
{
    const char *b = getenv("SP_BINARY_DIR");
    snprintf(dir, sizeof dir, "%s/view_test_out", b ? b : "/tmp");
    char cmd[600];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    CHECK(system(cmd) == 0);
}

static void small(sp_display *d, float **frame)
{
    sp_display_default(d);
    d->samples = 4096;
    d->scanplanes = 3;
    vt_point p = vt_pt(0.4, -30.0, 1.0);
    const vt_point *l[3] = {&p, NULL, &p};
    int n[3] = {1, 0, 1};
    *frame = vt_frame(d, l, n);
}

TEST(npy_json_png)
{
    sp_display d;
    float *f;
    small(&d, &f);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.eye_x_mm = 5.0;
    o.focus_mm = -30.0;
    sp_view_image im;
    CHECK(sp_view_render(&ctx, &d, f, &o, &im) == SP_OK);
    char path[700], json[700];
    snprintf(path, sizeof path, "%s/v.npy", dir);
    snprintf(json, sizeof json, "%s/v.json", dir);
    CHECK(sp_view_write(&ctx, &d, &im, path, 0, 1, "src.npy") == SP_OK);
    float *back = NULL;
    int r, c;
    CHECK(sp_npy_read_f32(&ctx, path, &back, &r, &c) == SP_OK);
    CHECK(back && r == im.rows && c == im.cols);
    if (back && r == im.rows && c == im.cols)
        CHECK(memcmp(back, im.data, sizeof(float) * (size_t)r * c) == 0);
    free(back);
    char *js = sp_test_slurp(json);
    CHECK(js != NULL);
    const char *keys[] = {"\"x_min_mm\"", "\"x_max_mm\"", "\"focus_mm\": -30", "\"eye_x_mm\": 5",
                          "\"eye_z_mm\": 600", "\"pupil_mm\": 3", "\"wavelength_nm\""};
    for (int k = 0; js && k < 7; k++)
        CHECK_MSG(strstr(js, keys[k]) != NULL, "sidecar lacks %s", keys[k]);
    free(js);
    sp_display d2;
    sp_display_default(&d2);
    CHECK(sp_display_load(&ctx, &d2, json) == SP_OK);
    CHECK(d2.samples == 4096 && d2.scanplanes == 3);
    /* PNG: IHDR width and height (big endian at bytes 16 and 20) */
    snprintf(path, sizeof path, "%s/v.png", dir);
    CHECK(sp_view_write(&ctx, &d, &im, path, 0, 2.2, "src.npy") == SP_OK);
    unsigned char h[24] = {0};
    FILE *pf = fopen(path, "rb");
    CHECK(pf && fread(h, 1, 24, pf) == 24);
    if (pf)
        fclose(pf);
    long w = (long)h[16] << 24 | h[17] << 16 | h[18] << 8 | h[19];
    long ht = (long)h[20] << 24 | h[21] << 16 | h[22] << 8 | h[23];
    int rep = sp_view_row_repeat(&d, &im);
    double want = d.scanplane_spacing_mm * (630.0 / 600.0) /
                  ((im.x_max_mm - im.x_min_mm) / im.cols);
    CHECK(fabs(rep - want) <= 0.5 || rep == 64);
    CHECK(w == im.cols && ht == (long)im.rows * rep);
    /* a failed write leaves nothing behind */
    CHECK(sp_view_write(&ctx, &d, &im, "/nonexistent-dir/v.npy", 0, 1, "") == SP_ERR_IO);
    CHECK(access("/nonexistent-dir/v.npy", F_OK) != 0);
    CHECK(sp_view_write(&ctx, &d, &im, path, 0, 1, "") == SP_OK);
    snprintf(path, sizeof path, "%s/v.txt", dir);
    CHECK(sp_view_write(&ctx, &d, &im, path, 0, 1, "") == SP_ERR_INVALID);
    sp_view_image_free(&im);
    free(f);
}

TEST(gif_sweep)
{
    sp_display d;
    float *f;
    small(&d, &f);
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.focus_mm = -30.0;
    sp_view_image ims[3];
    double lo, hi;
    CHECK(sp_view_zone(&ctx, &d, 0, o.pupil_mm, &lo, &hi) == SP_OK);
    CHECK(sp_view_sweep(&ctx, &d, f, &o, SP_SWEEP_EYE, lo, hi, 3, ims) == SP_OK);
    CHECK(ims[0].cols == ims[2].cols);
    CHECK_NEAR(ims[0].eye_x_mm, lo, 1e-12);
    CHECK_NEAR(ims[1].eye_x_mm, 0.5 * (lo + hi), 1e-9);
    char path[700];
    snprintf(path, sizeof path, "%s/s.gif", dir);
    CHECK(sp_view_write_gif(&ctx, &d, ims, 3, path, 0, 1, 7) == SP_OK);
    int err = 0;
    GifFileType *g = DGifOpenFileName(path, &err);
    CHECK(g != NULL);
    if (g) {
        CHECK(DGifSlurp(g) == GIF_OK);
        CHECK(g->ImageCount == 3);
        CHECK(g->SWidth == ims[0].cols);
        CHECK(g->SHeight == ims[0].rows * sp_view_row_repeat(&d, &ims[0]));
        /* giflib files the blocks before an image with that image */
        int loop = 0, nb = g->ImageCount ? g->SavedImages[0].ExtensionBlockCount : 0;
        const ExtensionBlock *eb = g->ImageCount ? g->SavedImages[0].ExtensionBlocks : NULL;
        for (int i = 0; i < nb; i++)
            if (eb[i].Function == APPLICATION_EXT_FUNC_CODE && eb[i].ByteCount == 11 &&
                !memcmp(eb[i].Bytes, "NETSCAPE2.0", 11) && i + 1 < nb &&
                eb[i + 1].ByteCount == 3 && eb[i + 1].Bytes[0] == 1)
                loop = 1;
        CHECK(loop);
        GraphicsControlBlock gcb;
        CHECK(g->ImageCount < 2 || DGifSavedExtensionToGCB(g, 1, &gcb) == GIF_OK);
        CHECK(g->ImageCount < 2 || gcb.DelayTime == 7);
        DGifCloseFile(g, &err);
    }
    /* frames of different sizes are refused */
    ims[1].cols--;
    CHECK(sp_view_write_gif(&ctx, &d, ims, 3, path, 0, 1, 7) == SP_ERR_INVALID);
    ims[1].cols++;
    /* focus sweep: equal column counts although spans differ */
    sp_view_image fs[2];
    CHECK(sp_view_sweep(&ctx, &d, f, &o, SP_SWEEP_FOCUS, -10.0, -90.0, 2, fs) == SP_OK);
    CHECK(fs[0].cols == fs[1].cols && fs[1].focus_mm == -90.0);
    for (int i = 0; i < 3; i++)
        sp_view_image_free(&ims[i]);
    for (int i = 0; i < 2; i++)
        sp_view_image_free(&fs[i]);
    free(f);
}

/* `scanplane view` on a fringe file written by the io stage. */
TEST(cli_view)
{
    const char *cli = getenv("SP_CLI");
    if (!cli || access(cli, X_OK) != 0) {
        printf("skip cli_view: no scanplane executable\n");
        return;
    }
    sp_display d;
    float *f;
    small(&d, &f);
    char fr[700], cmd[3000], js[700];
    snprintf(fr, sizeof fr, "%s/fr.npy", dir);
    sp_encode_opts eo;
    sp_encode_opts_default(&eo);
    const char *paths[1] = {fr};
    CHECK(sp_encode_write(&ctx, &d, f, &eo, paths, 1) == SP_OK);
    snprintf(cmd, sizeof cmd,
             "'%s' view '%s' --eye 5,500 --focus -30 --pupil 2 -q -o '%s/c.npy' -o '%s/c.png'",
             cli, fr, dir, dir);
    CHECK(system(cmd) == 0);
    snprintf(js, sizeof js, "%s/c.json", dir);
    char *s = sp_test_slurp(js);
    CHECK(s && strstr(s, "\"eye_z_mm\": 500") && strstr(s, "\"pupil_mm\": 2"));
    free(s);
    snprintf(cmd, sizeof cmd, "'%s' view '%s' --sweep 2 -q -o '%s/sw.gif'", cli, fr, dir);
    CHECK(system(cmd) == 0);
    snprintf(js, sizeof js, "%s/sw_0001.png", dir);
    CHECK(access(js, F_OK) == 0);
    snprintf(cmd, sizeof cmd, "'%s' view '%s' --pupil -2 -q 2>/dev/null", cli, fr);
    CHECK(system(cmd) != 0);
    snprintf(cmd, sizeof cmd, "'%s' view '%s/missing.npy' -q 2>/dev/null", cli, dir);
    CHECK(system(cmd) != 0);
    free(f);
}

static double json_number(const char *js, const char *key)
{
    const char *p = js ? strstr(js, key) : NULL;
    return p ? strtod(p + strlen(key), NULL) : NAN;
}

/* The whole pipeline through the CLI: `scanplane fringe` (the fringe stage,
 * not the direct sum of these tests) then `scanplane view`: the point is
 * seen where it was put, on its own scanplane only. */
TEST(cli_fringe_then_view)
{
    const char *cli = getenv("SP_CLI");
    if (!cli || access(cli, X_OK) != 0) {
        printf("skip cli_fringe_then_view: no scanplane executable\n");
        return;
    }
    char pts[700], cmd[3000], npy[700], js[700];
    snprintf(pts, sizeof pts, "%s/one.hiro", dir);
    FILE *f = fopen(pts, "w");
    CHECK(f != NULL);
    if (!f)
        return;
    fprintf(f, "scanplane 1\n0 1.3 -40 0 1\n");
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "'%s' fringe '%s' --set samples=8192 --set scanplanes=3 -q -o '%s/one.npy' && "
             "'%s' view '%s/one.npy' --eye 30 --focus -40 --pupil 6 -q -o '%s/onev.npy'",
             cli, pts, dir, cli, dir, dir);
    CHECK(system(cmd) == 0);
    snprintf(npy, sizeof npy, "%s/onev.npy", dir);
    snprintf(js, sizeof js, "%s/onev.json", dir);
    float *v = NULL;
    int r = 0, c = 0;
    CHECK(sp_npy_read_f32(&ctx, npy, &v, &r, &c) == SP_OK);
    char *s = sp_test_slurp(js);
    double x0 = json_number(s, "\"x_min_mm\": "), x1 = json_number(s, "\"x_max_mm\": ");
    free(s);
    if (v && r == 3 && c > 2 && x1 > x0) {
        sp_view_image im = {0};
        im.rows = r;
        im.cols = c;
        im.data = v;
        im.x_min_mm = x0;
        im.x_max_mm = x1;
        double res = 0.6328e-3 * 640.0 / 6.0;
        double x = vt_peak_x(&im, 1, -100, 100);
        CHECK_MSG(fabs(x - 1.3) < 0.25 * res, "peak %g, point 1.3, element %g", x, res);
        CHECK(vt_row_max(&im, 0) < 1e-6 * vt_row_max(&im, 1));
        CHECK(vt_row_max(&im, 2) < 1e-6 * vt_row_max(&im, 1));
    } else {
        CHECK_MSG(0, "view file %d x %d, span %g..%g", r, c, x0, x1);
    }
    free(v);
}

/* SP_AMP_LINEAR through the real fringe stage (`linear A_END` in the point
 * file): eyes looking through the two ends of the point's range see
 * energies in the ratio of the amplitudes squared there (symmetric
 * geometry: equal 1/r falloff). */
TEST(cli_linear_amplitude)
{
    const char *cli = getenv("SP_CLI");
    if (!cli || access(cli, X_OK) != 0) {
        printf("skip cli_linear_amplitude: no scanplane executable\n");
        return;
    }
    char pts[700], cmd[3000];
    snprintf(pts, sizeof pts, "%s/lin.hiro", dir);
    FILE *f = fopen(pts, "w");
    CHECK(f != NULL);
    if (!f)
        return;
    fprintf(f, "0 0 -30 0 1 linear 0.4\n");
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "'%s' fringe '%s' --set samples=8192 --set scanplanes=1 -q -o '%s/lin.npy'", cli,
             pts, dir);
    CHECK(system(cmd) == 0);
    double en[2], xh[2] = {-4.096 + 0.5, 4.096 - 0.5};
    for (int t = 0; t < 2; t++) {
        snprintf(cmd, sizeof cmd,
                 "'%s' view '%s/lin.npy' --eye %.9g --focus -30 -q -o '%s/lin%d.npy'", cli, dir,
                 xh[t] * 630.0 / 30.0, dir, t);
        CHECK(system(cmd) == 0);
        char npy[700], js[700];
        snprintf(npy, sizeof npy, "%s/lin%d.npy", dir, t);
        snprintf(js, sizeof js, "%s/lin%d.json", dir, t);
        sp_view_image im = {0};
        char *s = sp_test_slurp(js);
        im.x_min_mm = json_number(s, "\"x_min_mm\": ");
        im.x_max_mm = json_number(s, "\"x_max_mm\": ");
        free(s);
        CHECK(sp_npy_read_f32(&ctx, npy, &im.data, &im.rows, &im.cols) == SP_OK);
        double m, sd;
        en[t] = 0;
        if (im.data)
            vt_moments(&im, 0, -0.6, 0.6, &en[t], &m, &sd);
        free(im.data);
    }
    /* amplitude at the looked-through points, linear over [-4.096, 4.096] */
    double a0 = 1.0 - 0.6 * (xh[0] + 4.096) / 8.192, a1 = 1.0 - 0.6 * (xh[1] + 4.096) / 8.192;
    double want = a0 * a0 / (a1 * a1);
    CHECK_MSG(en[1] > 0 && fabs(en[0] / en[1] / want - 1) < 0.1, "ratio %g, amplitudes^2 %g",
              en[0] / en[1], want);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    setup_dir();
    RUN(npy_json_png);
    RUN(gif_sweep);
    RUN(cli_view);
    RUN(cli_fringe_then_view);
    RUN(cli_linear_amplitude);
    return sp_test_summary();
}
