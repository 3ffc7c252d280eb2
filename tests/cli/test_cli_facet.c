/*
 * test_cli_facet.c -- the facet verbs and files end to end through the
 * program: `scanplane fringe` renders a hand-written facet file exactly as
 * the library computes it.
 */
#include "harness.h"
#include "scanplane.h"

TEST(cli_fringe_renders_hand_written_facets)
{
    /* the same facets by file and by the library give the same frame */
    sp_test_write("io_facet_cli.hiro", "0 -0.5 -30 0.1 1 facet -0.45 -30.002 tilt 2.5\n"
                                       "1 0.7 -20 0 0.5 facet 0.71 -20.01\n");
    char args[512];
    snprintf(args, sizeof args,
             "fringe io_facet_cli.hiro -o io_facet_cli.npy --set scanplanes=1 --set samples=8192 "
             "--backend reference -q");
    CHECK(SP_TEST_RUN(args, "io_facet_cli.log") == 0);
    FILE *f = fopen("io_facet_cli.npy", "rb");
    CHECK(f != NULL);
    if (!f)
        return;
    char head[128];
    size_t hl = fread(head, 1, 10, f);
    int hlen = hl == 10 ? (unsigned char)head[8] | (unsigned char)head[9] << 8 : 0;
    fseek(f, 10 + hlen, SEEK_SET);
    static float got[8192];
    CHECK(fread(got, sizeof(float), 8192, f) == 8192);
    fclose(f);
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, "io_facet_cli.hiro", &ps) == SP_OK);
    sp_display d;
    sp_display_default(&d);
    d.scanplanes = 1;
    d.samples = 8192;
    double line[8192], worst = 0, peak = 0;
    CHECK(sp_fringe_line(&ctx, &d, &ps.lines[0], SP_BACKEND_REFERENCE, line) == SP_OK);
    for (int i = 0; i < 8192; i++) {
        worst = fmax(worst, fabs(got[i] - line[i]));
        peak = fmax(peak, fabs(line[i]));
    }
    CHECK(peak > 1e-3);
    CHECK_MSG(worst <= 1e-6 * peak, "worst %.3g of peak %.3g", worst, peak);
    sp_pointset_free(&ps);
}

int main(void)
{
    RUN(cli_fringe_renders_hand_written_facets);
    return sp_test_summary();
}
