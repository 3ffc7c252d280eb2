/* test_view_tone.c -- the default tone mapping of view images: the auto
 * white (99th percentile of the lit pixels) against a sort written here, the
 * PNG grey levels it gives, that it shows a speckled object which the linear
 * mapping leaves nearly black, and the CLI's --tone. */
#include "view_test_util.h"
#include "io/io_internal.h"
#include "scanplane/view.h"

static sp_context ctx;

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* The definition, by sorting: the value at index floor(0.99 (n - 1)) of the
 * pixels above max / 1000, over all images. */
static double white_by_sort(const sp_view_image *ims, int n)
{
    double m = 0;
    size_t total = 0;
    for (int i = 0; i < n; i++)
        for (int q = 0; q < ims[i].rows * ims[i].cols; q++, total++)
            m = fmax(m, ims[i].data[q]);
    float *v = malloc(sizeof(float) * total);
    size_t k = 0;
    for (int i = 0; i < n; i++)
        for (int q = 0; q < ims[i].rows * ims[i].cols; q++)
            if (ims[i].data[q] > m * 1e-3)
                v[k++] = ims[i].data[q];
    qsort(v, k, sizeof *v, cmp_float);
    double w = k ? v[(size_t)floor(0.99 * (double)(k - 1))] : 0.0;
    free(v);
    return w;
}

static sp_view_image image(int rows, int cols)
{
    sp_view_image im;
    memset(&im, 0, sizeof im);
    im.rows = rows;
    im.cols = cols;
    im.data = calloc((size_t)rows * cols, sizeof(float));
    im.x_min_mm = -1;
    im.x_max_mm = 1;
    im.eye_z_mm = 600;
    return im;
}

TEST(auto_white_is_the_lit_percentile)
{
    unsigned long long seed = 11;
    sp_view_image ims[3];
    for (int i = 0; i < 3; i++) {
        ims[i] = image(17, 301 + i);
        for (int q = 0; q < ims[i].rows * ims[i].cols; q++) {
            double u = sp_test_rand(&seed);
            /* speckle (exponential) on a third of the pixels, dark elsewhere,
             * a few ties and one glint */
            ims[i].data[q] = q % 3 ? (float)(1e-7 * u)
                                   : (float)(-log(1.0 - u) * (i + 1));
            if (q % 97 == 0)
                ims[i].data[q] = 2.0f;
        }
    }
    ims[1].data[5] = 5000.0f; /* the glint: the max, but not the white */
    for (int n = 1; n <= 3; n++) {
        double w = sp_view_auto_white(ims, n), ref = white_by_sort(ims, n);
        CHECK_MSG(w == ref, "n %d: %.9g vs sort %.9g", n, w, ref);
    }
    CHECK(sp_view_auto_white(&ims[1], 1) < 100.0);
    sp_view_image black = image(4, 5);
    CHECK(sp_view_auto_white(&black, 1) == 0.0);
    sp_view_image one = image(1, 1);
    one.data[0] = 3.0f;
    CHECK(sp_view_auto_white(&one, 1) == 3.0);
    for (int i = 0; i < 3; i++)
        sp_view_image_free(&ims[i]);
    sp_view_image_free(&black);
    sp_view_image_free(&one);
}

/* A speckled object: on each of 12 scanplanes 200 points with random
 * phases along a 10 mm segment behind a small hologram, seen from the zone
 * centre, focused on it (a rough surface as the view shows one). */
static sp_view_image speckled_object(sp_display *d)
{
    CHECK(sp_display_preset(&ctx, d, "mark1") == SP_OK);
    d->samples = 8192;
    d->scanplanes = 12;
    float *f = calloc((size_t)d->samples * d->scanplanes, sizeof *f);
    unsigned long long seed = 5;
    double k = sp_display_k(d), st = sin(d->reference_angle_deg * M_PI / 180.0);
    double hlo, hhi;
    sp_display_extent(d, &hlo, &hhi);
    for (int j = 0; f && j < d->scanplanes; j++)
        for (int p = 0; p < 200; p++) {
            double x0 = -5.0 + 10.0 * p / 199.0, z0 = -40.0;
            double ph = 2 * M_PI * sp_test_rand(&seed), lo, hi;
            sp_nyquist_interval(d, x0, z0, &lo, &hi);
            float *line = f + (size_t)j * d->samples;
            for (int i = 0; i < d->samples; i++) {
                double x = sp_display_sample_x(d, i), r = hypot(x - x0, z0);
                if (x >= fmax(lo, hlo) && x <= fmin(hi, hhi))
                    line[i] += (float)(2.0 * cos(k * r + ph - k * x * st) / r);
            }
        }
    sp_view_opts o;
    sp_view_opts_default(&o);
    o.focus_mm = -40.0;
    sp_view_image im;
    CHECK(f && sp_view_render(&ctx, d, f, &o, &im) == SP_OK);
    free(f);
    return im;
}

static int cmp_int(const void *a, const void *b)
{
    return *(const int *)a - *(const int *)b;
}

/* Median grey (0..255) of the PNG's pixels whose columns image the middle
 * 8 mm of the segment; *max_level: the brightest pixel. */
static double object_grey(const char *path, const sp_view_image *im, const sp_display *d,
                          int *max_level)
{
    sp_png_image png;
    *max_level = 0;
    CHECK(sp_png_read_gray(&ctx, path, &png) == SP_OK);
    int rep = sp_view_row_repeat(d, im);
    CHECK(png.rows == im->rows * rep && png.cols == im->cols);
    double xa = vt_project(-4.0, -40, 0, 600, -40), xb = vt_project(4.0, -40, 0, 600, -40);
    int *g = malloc(sizeof(int) * (size_t)(png.rows > 0 ? png.rows : 1) * png.cols), n = 0;
    for (int r = 0; g && png.pixels && r < png.rows; r++)
        for (int c = 0; c < png.cols; c++) {
            int v = (int)sp_png_pixel(&png, r, c);
            *max_level = v > *max_level ? v : *max_level;
            double x = vt_col_x(im, c);
            if (x > xa && x < xb)
                g[n++] = v;
        }
    sp_png_image_free(&png);
    double med = 0;
    if (g && n) {
        qsort(g, (size_t)n, sizeof *g, cmp_int);
        med = g[n / 2];
    }
    free(g);
    return med;
}

TEST(auto_tone_shows_the_object)
{
    sp_display d;
    sp_view_image im = speckled_object(&d);
    if (!im.data)
        return;
    int lvl_auto, lvl_lin;
    CHECK(sp_view_write(&ctx, &d, &im, "vtone_auto.png", SP_VIEW_WHITE_AUTO, SP_VIEW_GAMMA_AUTO,
                        "t") == SP_OK);
    CHECK(sp_view_write(&ctx, &d, &im, "vtone_lin.png", 0, 1, "t") == SP_OK);
    double g_auto = object_grey("vtone_auto.png", &im, &d, &lvl_auto);
    double g_lin = object_grey("vtone_lin.png", &im, &d, &lvl_lin);
    /* measured 125 vs 42 (real scenes, docs/view.md: 95..157 vs 7..25) */
    CHECK_MSG(g_auto > 100 && g_lin < 50, "median grey on the object: auto %.0f, linear %.0f",
              g_auto, g_lin);
    CHECK(lvl_auto == 255 && lvl_lin == 255);
    /* grey levels are the documented formula, round(255 (I / white)^(1/2.2)) */
    double w = sp_view_auto_white(&im, 1);
    sp_png_image png;
    CHECK(sp_png_read_gray(&ctx, "vtone_auto.png", &png) == SP_OK);
    int rep = sp_view_row_repeat(&d, &im), bad = 0;
    for (int j = 0; png.pixels && j < im.rows; j++)
        for (int c = 0; c < im.cols; c++) {
            double u = fmin(1.0, im.data[(size_t)j * im.cols + c] / w);
            int want = (int)lrint(255.0 * pow(u, 1 / 2.2));
            bad += abs((int)sp_png_pixel(&png, j * rep, c) - want) > 1;
        }
    CHECK_MSG(bad == 0, "%d pixels off the formula", bad);
    sp_png_image_free(&png);
    char *js = sp_test_slurp("vtone_auto.json");
    const char *k = js ? strstr(js, "\"png_scale\": ") : NULL;
    CHECK(k && fabs(strtod(k + 13, NULL) / w - 1) < 1e-12);
    CHECK(js && strstr(js, "\"png_gamma\": 2.2"));
    free(js);
    sp_view_image_free(&im);
}

TEST(cli_tone_option)
{
    /* a faint row of 30 points and one glint 8 times as bright */
    char hiro[4096] = "0 0.3 -40 0 8\n";
    for (int i = 1; i <= 30; i++) {
        size_t n = strlen(hiro);
        snprintf(hiro + n, sizeof hiro - n, "%d %.3f -40 %.3f 1\n", i, -3.0 + 0.2 * i,
                 0.7 * i);
    }
    sp_test_write("vtone_pt.hiro", hiro);
    CHECK(SP_TEST_RUN("fringe vtone_pt.hiro -o vtone_f.npy --set scanplanes=1 "
                      "--set samples=8192", "vtone.log") == 0);
    CHECK(SP_TEST_RUN("view vtone_f.npy -q --focus -40 -o vtone_c1.png -o vtone_c1.npy",
                      "vtone.log") == 0);
    CHECK(SP_TEST_RUN("view vtone_f.npy -q --focus -40 --tone linear -o vtone_c2.png",
                      "vtone.log") == 0);
    float *v = NULL;
    int r, c;
    CHECK(sp_npy_read_f32(&ctx, "vtone_c1.npy", &v, &r, &c) == SP_OK);
    double m = 0;
    for (int i = 0; v && i < r * c; i++)
        m = fmax(m, v[i]);
    free(v);
    char *a = sp_test_slurp("vtone_c1.json"), *b = sp_test_slurp("vtone_c2.json");
    const char *sa = a ? strstr(a, "\"png_scale\": ") : NULL;
    const char *sb = b ? strstr(b, "\"png_scale\": ") : NULL;
    CHECK(sa && sb && strtod(sa + 13, NULL) < 0.9 * m);
    CHECK(sb && fabs(strtod(sb + 13, NULL) / m - 1) < 1e-6); /* linear: the maximum */
    CHECK(a && strstr(a, "\"png_gamma\": 2.2") && b && strstr(b, "\"png_gamma\": 1,"));
    free(a);
    free(b);
    CHECK(SP_TEST_RUN("view vtone_f.npy -q --tone linear --gamma 2 -o vtone_c3.png",
                      "vtone.log") == 0);
    b = sp_test_slurp("vtone_c3.json");
    CHECK(b && strstr(b, "\"png_gamma\": 2,"));
    free(b);
    CHECK(SP_TEST_RUN("view vtone_f.npy -q --tone lineer -o vtone_c4.png", "vtone.log") == 2);
    char *log = sp_test_slurp("vtone.log");
    CHECK_MSG(log && strstr(log, "did you mean 'linear'"), "%s", log ? log : "");
    free(log);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(auto_white_is_the_lit_percentile);
    RUN(auto_tone_shows_the_object);
    RUN(cli_tone_option);
    return sp_test_summary();
}
