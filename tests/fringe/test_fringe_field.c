/* test_fringe_field.c -- the object field before interference
 * (sp_fringe_field_line / _frame, sp_field_write):
 *   - the reference field equals the direct complex sum written here,
 *     U = sum a g e^{i(kr + phi)} over each point's Nyquist samples, with NO
 *     e^{-ikx sin theta} factor (a tilted reference makes that matter);
 *   - the bipolar fringe is 2 A_R Re(U e^{-ikx sin theta}), full intensity
 *     |U|^2 + A_R^2 + 2 A_R Re(U e^{-ikx sin theta}), for both backends;
 *   - fast vs reference field, relative RMS <= 1e-5;
 *   - frame rows = lines, 1 and 2 threads bit-identical;
 *   - the written .npy is complex64 with the right shape and values, and its
 *     sidecar says what it is. */
#include "harness.h"
#include "fringe_test_util.h"

#include <complex.h>
#include <stdint.h>
#include <stdlib.h>

static sp_context ctx;

static const double PTS[5][4] = {{-0.4, -2.5, 1.0, 0.1},
                                 {0.9, -11.0, 0.7, 2.0},
                                 {1.7, -0.8, 0.3, -1.0},
                                 {-2.5, -40.0, 1.4, 0.5},
                                 {0.1, -6.0, 0.9, 3.0}};

static void five_points(sp_pointset *ps)
{
    sp_pointset_init(ps, 1);
    for (int p = 0; p < 5; p++) {
        sp_emitter e = sp_emitter_make(PTS[p][0], PTS[p][1], PTS[p][2], PTS[p][3]);
        CHECK(sp_pointset_add(ps, 0, &e) == SP_OK);
    }
}

static double rel_rms_c(const double *ar, const double *ai, const double complex *b, int n)
{
    double num = 0, den = 0;
    for (int i = 0; i < n; i++) {
        double complex d = ar[i] + I * ai[i] - b[i];
        num += creal(d * conj(d));
        den += creal(b[i] * conj(b[i]));
    }
    return sqrt(num / den);
}

TEST(reference_field_is_the_direct_sum)
{
    const double thetas[2] = {-9.1, 12.0};
    for (int t = 0; t < 2; t++) {
        sp_display d = ft_display(4096, thetas[t]);
        d.nyquist = t ? SP_NYQUIST_SEED : SP_NYQUIST_SINGLE_SIDEBAND;
        sp_pointset ps;
        five_points(&ps);
        double *re = malloc(sizeof(double) * d.samples), *im = malloc(sizeof(double) * d.samples);
        double complex *u = malloc(sizeof(double complex) * d.samples);
        double k = 2 * M_PI / (d.wavelength_nm * 1e-6);
        for (int i = 0; i < d.samples; i++) {
            double x = ft_x(&d, i);
            u[i] = 0;
            for (int p = 0; p < 5; p++)
                if (ft_inside_nyquist(&d, PTS[p][0], PTS[p][1], x)) {
                    double r = hypot(x - PTS[p][0], PTS[p][1]);
                    u[i] += PTS[p][2] * ft_g(&d, r) * cexp(I * (k * r + PTS[p][3]));
                }
        }
        CHECK(sp_fringe_field_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, re, im) ==
              SP_OK);
        double e = rel_rms_c(re, im, u, d.samples);
        /* double rounding of phases ~1e5 rad: ~1e-11 */
        CHECK_MSG(e <= 1e-10, "theta %g: relative RMS %.3g from the direct sum", thetas[t], e);
        /* With the reference's factor folded in it would be far off. */
        double num = 0, den = 0, st = sin(thetas[t] * M_PI / 180);
        for (int i = 0; i < d.samples; i++) {
            double complex v = u[i] * cexp(-I * k * ft_x(&d, i) * st);
            num += cabs(re[i] + I * im[i] - v) * cabs(re[i] + I * im[i] - v);
            den += cabs(v) * cabs(v);
        }
        CHECK(sqrt(num / den) > 0.5);
        CHECK(sp_fringe_field_line(&ctx, &d, &ps.lines[0], SP_BACKEND_FAST, re, im) == SP_OK);
        e = rel_rms_c(re, im, u, d.samples);
        CHECK_MSG(e <= 1e-5, "theta %g: fast field relative RMS %.3g", thetas[t], e);
        free(re);
        free(im);
        free(u);
        sp_pointset_free(&ps);
    }
}

TEST(fringe_follows_from_the_field)
{
    const sp_backend backends[2] = {SP_BACKEND_REFERENCE, SP_BACKEND_FAST};
    for (int b = 0; b < 2; b++)
        for (int in = 0; in < 2; in++) {
            sp_display d = ft_display(4096, 7.0);
            d.intensity = (sp_intensity)in;
            d.reference_amplitude = 0.8;
            sp_pointset ps;
            five_points(&ps);
            double re[4096], im[4096], fr[4096];
            CHECK(sp_fringe_field_line(&ctx, &d, &ps.lines[0], backends[b], re, im) == SP_OK);
            CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], backends[b], fr) == SP_OK);
            double k = 2 * M_PI / (d.wavelength_nm * 1e-6), st = sin(7.0 * M_PI / 180);
            double want[4096];
            for (int i = 0; i < d.samples; i++) {
                double complex u = re[i] + I * im[i];
                double v = creal(u * cexp(-I * k * ft_x(&d, i) * st));
                double A = d.reference_amplitude;
                want[i] = in ? creal(u * conj(u)) + A * A + 2 * A * v : 2 * A * v;
            }
            double e = ft_rel_rms(fr, want, d.samples);
            CHECK_MSG(e <= (b ? 1e-6 : 1e-12), "backend %d intensity %d: %.3g", b, in, e);
            sp_pointset_free(&ps);
        }
}

TEST(frame_rows_are_lines_and_threads_agree)
{
    sp_display d = ft_display(3000, -9.1);
    d.scanplanes = 3;
    sp_pointset ps;
    sp_pointset_init(&ps, 2); /* row 2 empty */
    for (int j = 0; j < 2; j++)
        for (int p = 0; p < 4; p++) {
            sp_emitter e = sp_emitter_make(PTS[p][0] + 0.1 * j, PTS[p][1], PTS[p][2], PTS[p][3]);
            CHECK(sp_pointset_add(&ps, j, &e) == SP_OK);
        }
    float *f1 = malloc(sizeof(float) * 2 * 3 * d.samples), *f2 = malloc(sizeof(float) * 2 * 3 * d.samples);
    double re[3000], im[3000];
    for (int b = 0; b < 2; b++) {
        ctx.backend = b ? SP_BACKEND_FAST : SP_BACKEND_REFERENCE;
        ctx.threads = 1;
        CHECK(sp_fringe_field_frame(&ctx, &d, &ps, f1) == SP_OK);
        ctx.threads = 2;
        CHECK(sp_fringe_field_frame(&ctx, &d, &ps, f2) == SP_OK);
        CHECK(!memcmp(f1, f2, sizeof(float) * 2 * 3 * d.samples));
        for (int j = 0; j < 2; j++) {
            CHECK(sp_fringe_field_line(&ctx, &d, &ps.lines[j], ctx.backend, re, im) == SP_OK);
            double worst = 0;
            for (int i = 0; i < d.samples; i++)
                worst = fmax(worst, fabs(f1[2 * (j * d.samples + i)] - re[i]) +
                                        fabs(f1[2 * (j * d.samples + i) + 1] - im[i]));
            CHECK_MSG(worst <= 1e-6, "backend %d row %d: %.3g", b, j, worst);
        }
        int zero = 1;
        for (int i = 0; i < 2 * d.samples; i++)
            zero &= f1[2 * 2 * d.samples + i] == 0.0f;
        CHECK(zero);
    }
    ctx.threads = 0;
    ctx.backend = SP_BACKEND_FAST;
    free(f1);
    free(f2);
    sp_pointset_free(&ps);
}

TEST(field_file_is_complex64_with_its_sidecar)
{
    sp_display d = ft_display(256, -9.1);
    d.scanplanes = 2;
    float field[2 * 2 * 256];
    for (int i = 0; i < 2 * 2 * 256; i++)
        field[i] = (float)(i % 7) - 0.25f * (float)(i % 3);
    remove("field_t.npy");
    CHECK(sp_field_write(&ctx, &d, field, SP_BACKEND_REFERENCE, "field_t.npy") == SP_OK);
    FILE *f = fopen("field_t.npy", "rb");
    CHECK(f != NULL);
    if (f) {
        unsigned char pre[10];
        CHECK(fread(pre, 1, 10, f) == 10 && !memcmp(pre, "\x93NUMPY\x01\x00", 8));
        int hlen = pre[8] | pre[9] << 8;
        char dict[256] = "";
        CHECK(hlen < 256 && fread(dict, 1, (size_t)hlen, f) == (size_t)hlen);
        CHECK(strstr(dict, "'descr': '<c8'") && strstr(dict, "'shape': (2, 256)") &&
              strstr(dict, "'fortran_order': False"));
        CHECK((10 + hlen) % 64 == 0);
        float back[2 * 2 * 256];
        CHECK(fread(back, sizeof(float), 2 * 2 * 256, f) == 2 * 2 * 256);
        CHECK(!memcmp(back, field, sizeof back)); /* little-endian host */
        CHECK(fgetc(f) == EOF);
        fclose(f);
    }
    char *js = sp_test_slurp("field_t.json");
    CHECK(js && strstr(js, "\"format\": \"scanplane-field\"") &&
          strstr(js, "\"dtype\": \"complex64\"") && strstr(js, "\"shape\": [2, 256]") &&
          strstr(js, "no reference wave") && strstr(js, "\"backend\": \"reference\"") &&
          strstr(js, "\"samples\": 256"));
    free(js);
    /* The sidecar is a display file too. */
    sp_display back;
    sp_display_default(&back);
    CHECK(sp_display_load(&ctx, &back, "field_t.json") == SP_OK);
    CHECK(back.samples == 256 && back.reference_angle_deg == -9.1);
    CHECK(sp_field_write(&ctx, &d, field, SP_BACKEND_FAST, "field_t.png") == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, ".npy"));
}

int main(void)
{
    sp_context_init(&ctx);
    RUN(reference_field_is_the_direct_sum);
    RUN(fringe_follows_from_the_field);
    RUN(frame_rows_are_lines_and_threads_agree);
    RUN(field_file_is_complex64_with_its_sidecar);
    return sp_test_summary();
}
