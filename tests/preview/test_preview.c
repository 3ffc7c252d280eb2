/* test_preview.c -- the preview rasteriser: exact pixel coverage of an
 * axis-aligned square, an asymmetric scene that fails under any mirror,
 * depth order, shading against eq. 2.1 evaluated by hand, the wireframe
 * overlay (polygon edges, no diagonals), the volume frame, PNG output. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

/* The camera of preview.h written out again (independent of the code). */
typedef struct {
    int W, H;
    double D, f;
} cam;

static cam camera_for(const sp_display *d, const sp_scene_view *v)
{
    double wh = d->samples * d->pitch_mm, hh = d->scanplanes * d->scanplane_spacing_mm;
    double s1 = v->width / (1.25 * wh), s2 = v->height / (1.25 * hh);
    cam c = {v->width, v->height, d->viewer_distance_mm, v->zoom * d->viewer_distance_mm * (s1 < s2 ? s1 : s2)};
    return c;
}

static void project(const cam *c, double x, double y, double z, double *u, double *v)
{
    *u = 0.5 * c->W + c->f * x / (c->D - z);
    *v = 0.5 * c->H - c->f * y / (c->D - z);
}

/* Number of pixel centres k + 0.5 strictly inside (a, b). */
static int centres_inside(double a, double b)
{
    int n = 0;
    for (int k = (int)floor(a) - 1; k <= (int)ceil(b) + 1; k++)
        n += (k + 0.5 > a && k + 0.5 < b);
    return n;
}

static const char *scene_file(const char *name, const char *body)
{
    static char text[8192];
    snprintf(text, sizeof text,
             "display: {samples: 4096, pitch_mm: 0.008, scanplanes: 64, scanplane_spacing_mm: 0.4}\n"
             "view: {width: 320, height: 240, volume: false}\n%s",
             body);
    return sp_test_write(name, text);
}

typedef struct {
    sp_scene sc;
    unsigned char *rgb;
    int *obj;
    float *depth;
    cam c;
} render;

static int render_file(const char *path, render *r)
{
    memset(r, 0, sizeof *r);
    if (sp_scene_load(&ctx, path, &r->sc)) {
        fprintf(stderr, "%s\n", ctx.error);
        return 0;
    }
    int n = r->sc.view.width * r->sc.view.height;
    r->rgb = malloc(3 * (size_t)n);
    r->obj = malloc(sizeof(int) * (size_t)n);
    r->depth = malloc(sizeof(float) * (size_t)n);
    r->c = camera_for(&r->sc.display, &r->sc.view);
    sp_status s = sp_preview_render(&ctx, &r->sc, NULL, 0, r->rgb, r->obj, r->depth);
    if (s)
        fprintf(stderr, "%s\n", ctx.error);
    return s == SP_OK;
}

static void render_free(render *r)
{
    free(r->rgb);
    free(r->obj);
    free(r->depth);
    sp_scene_free(&r->sc);
}

TEST(square_coverage_is_exact)
{
    /* A 7.3 mm square plate facing the viewer, off-centre, at z = -23.7:
     * its image is an axis-aligned rectangle; the covered pixels must be
     * exactly those whose centre lies inside it. */
    scene_file("pv_square.yaml",
               "objects:\n  - model: {shape: square, size: 7.3}\n"
               "    transform: [{translate: [1.37, -0.81, -23.7]}]\n");
    render r;
    CHECK(render_file("pv_square.yaml", &r));
    if (!r.rgb)
        return;
    double u0, v0, u1, v1;
    project(&r.c, 1.37 - 3.65, -0.81 + 3.65, -23.7, &u0, &v0);
    project(&r.c, 1.37 + 3.65, -0.81 - 3.65, -23.7, &u1, &v1);
    int expect = centres_inside(u0, u1) * centres_inside(v0, v1), got = 0, outside = 0;
    for (int j = 0; j < r.c.H; j++)
        for (int i = 0; i < r.c.W; i++) {
            int in = i + 0.5 > u0 && i + 0.5 < u1 && j + 0.5 > v0 && j + 0.5 < v1;
            int hit = r.obj[j * r.c.W + i] == 0;
            got += hit;
            outside += hit && !in;
        }
    double area = (u1 - u0) * (v1 - v0);
    printf("  square: %d pixels covered, %d expected, exact area %.2f px^2\n", got, expect, area);
    CHECK(got == expect);
    CHECK(outside == 0);
    CHECK(fabs(got - area) <= (u1 - u0) + (v1 - v0) + 1);
    render_free(&r);
}

TEST(asymmetric_scene_not_mirrored)
{
    /* Object 0: small cube up and to the right, near.  Object 1: a larger
     * plate down and to the left, far.  Object 2: a plate straddling the
     * centre, behind object 3 which overlaps its right half. */
    scene_file("pv_asym.yaml",
               "objects:\n"
               "  - {model: {shape: cube, size: 2}, transform: [{translate: [6, 5, -15]}]}\n"
               "  - {model: {shape: square, size: 4}, transform: [{translate: [-7, -6, -45]}]}\n"
               "  - {model: {shape: square, size: 4}, transform: [{translate: [0, 0, -40]}]}\n"
               "  - {model: {shape: square, size: 4}, transform: [{translate: [2, 0, -20]}]}\n");
    render r;
    CHECK(render_file("pv_asym.yaml", &r));
    if (!r.rgb)
        return;
    double u, v;
    project(&r.c, 6, 5, -14, &u, &v); /* front face centre of the cube */
    CHECK(u > r.c.W / 2.0 && v < r.c.H / 2.0);
    CHECK(r.obj[(int)v * r.c.W + (int)u] == 0);
    CHECK_NEAR(r.depth[(int)v * r.c.W + (int)u], r.c.D + 14, 0.05);
    project(&r.c, -7, -6, -45, &u, &v);
    CHECK(r.obj[(int)v * r.c.W + (int)u] == 1);
    CHECK_NEAR(r.depth[(int)v * r.c.W + (int)u], r.c.D + 45, 1e-3);
    /* The mirror images of those places hold nothing. */
    project(&r.c, -6, 5, -14, &u, &v);
    CHECK(r.obj[(int)v * r.c.W + (int)u] == -1);
    project(&r.c, 6, -5, -14, &u, &v);
    CHECK(r.obj[(int)v * r.c.W + (int)u] == -1);
    /* Depth order: at x = 1 both plates 2 and 3 cover; 3 is nearer. */
    project(&r.c, 1, 0, -20, &u, &v);
    CHECK(r.obj[(int)v * r.c.W + (int)u] == 3);
    project(&r.c, -1.5, 0, -40, &u, &v);
    CHECK(r.obj[(int)v * r.c.W + (int)u] == 2);
    render_free(&r);
}

TEST(flat_shading_matches_eq_2_1)
{
    /* A plate facing +z; light at 60 degrees from the normal in the xz
     * plane: I = ka Ia + Il (kd cos 60 + ks max(0, R.V)^n) with
     * R = 2 (N.L) N - L = (-sin 60, 0, cos 60), so R.V = cos 60 for V
     * along +z (the centre pixel).  Colour tints ambient + diffuse only. */
    scene_file("pv_shade.yaml",
               "lights:\n  - ambient: 0.5\n"
               "  - directional: {direction: [0.8660254037844386, 0, 0.5], intensity: 0.8}\n"
               "objects:\n  - model: {shape: square, size: 6}\n"
               "    transform: [{translate: [0, 0, -30]}]\n"
               "    material: {ambient: 0.2, diffuse: 0.6, specular: 0.9, shininess: 5, color: [1, 0.5, 0.25]}\n"
               "  - model: {shape: square, size: 2}\n"
               "    transform: [{translate: [0, 11, -30]}]\n"
               "    material: {ambient: 0.2, diffuse: 0.6, specular: 0, color: [1, 0.5, 0.25]}\n");
    render r;
    CHECK(render_file("pv_shade.yaml", &r));
    if (!r.rgb)
        return;
    double I = 0.2 * 0.5 + 0.8 * 0.6 * 0.5, spec = 0.8 * 0.9 * pow(0.5, 5);
    const unsigned char *px = r.rgb + 3 * ((r.c.H / 2) * r.c.W + r.c.W / 2);
    CHECK_NEAR(px[0], 255 * (I * 1.0 + spec), 1.0);
    CHECK_NEAR(px[1], 255 * (I * 0.5 + spec), 1.0);
    CHECK_NEAR(px[2], 255 * (I * 0.25 + spec), 1.0);
    /* y = 11 lies inside the 25.6 mm slab: normal colours. */
    double u, v;
    project(&r.c, 0, 11, -30, &u, &v);
    px = r.rgb + 3 * ((int)v * r.c.W + (int)u);
    CHECK_NEAR(px[1], 255 * I * 0.5, 1.0);
    render_free(&r);

    /* Head-on light and viewer: highlight ks Il (R.V)^n with R.V ~ 1. */
    scene_file("pv_spec.yaml",
               "lights:\n  - directional: {direction: [0, 0, 1], intensity: 0.5}\n"
               "objects:\n  - model: {shape: square, size: 6}\n"
               "    transform: [{translate: [0, 0, -30]}]\n"
               "    material: {ambient: 0, diffuse: 0.4, specular: 0.6, shininess: 10, color: [1, 1, 1]}\n");
    CHECK(render_file("pv_spec.yaml", &r));
    if (!r.rgb)
        return;
    px = r.rgb + 3 * ((r.c.H / 2) * r.c.W + r.c.W / 2);
    CHECK_NEAR(px[0], 255 * 0.5 * (0.4 + 0.6), 1.5);
    render_free(&r);
}

TEST(outside_slab_is_marked)
{
    /* The slab is |y| <= 12.8 mm: a plate at y = 15 is not imaged. */
    scene_file("pv_slab.yaml",
               "lights:\n  - ambient: 1\n"
               "objects:\n  - model: {shape: square, size: 2}\n"
               "    transform: [{translate: [0, 15, -30]}]\n"
               "    material: {ambient: 1, diffuse: 0, specular: 0, color: [0.5, 0.5, 0.5]}\n");
    render r;
    CHECK(render_file("pv_slab.yaml", &r));
    if (!r.rgb)
        return;
    double u, v;
    project(&r.c, 0, 15, -30, &u, &v);
    const unsigned char *px = r.rgb + 3 * ((int)v * r.c.W + (int)u);
    CHECK(r.obj[(int)v * r.c.W + (int)u] == 0);
    CHECK(px[1] < 0.5 * 255 * 0.5 && px[0] > px[1] + 20);
    render_free(&r);
}

TEST(wireframe_draws_polygon_edges_only)
{
    sp_test_write("pv_wire.yaml",
               "view: {width: 320, height: 240, volume: false, wireframe: true}\n"
               "lights:\n  - ambient: 1\n"
               "objects:\n  - model: {shape: square, size: 10}\n"
               "    transform: [{translate: [0, 0, -30]}]\n"
               "    material: {ambient: 0.3, diffuse: 0, specular: 0, color: [0.3, 0.3, 1]}\n");
    render r;
    CHECK(render_file("pv_wire.yaml", &r));
    if (!r.rgb)
        return;
    double u0, v0, u1, v1;
    project(&r.c, -5, 5, -30, &u0, &v0);
    project(&r.c, 5, -5, -30, &u1, &v1);
    /* Left edge: the overlay's yellow; a point on the diagonal: surface. */
    int j = (int)(0.5 * (v0 + v1)), i = (int)floor(u0 + 0.5);
    const unsigned char *edge = r.rgb + 3 * (j * r.c.W + (int)floor(u0));
    const unsigned char *edge2 = r.rgb + 3 * (j * r.c.W + i);
    CHECK((edge[0] > 200 && edge[2] < 160) || (edge2[0] > 200 && edge2[2] < 160));
    double t = 0.3;
    int di = (int)(u0 + t * (u1 - u0)), dj = (int)(v0 + t * (v1 - v0));
    const unsigned char *diag = r.rgb + 3 * (dj * r.c.W + di);
    CHECK_NEAR(diag[2], 255 * 0.3, 1.0);
    CHECK_NEAR(diag[0], 255 * 0.09, 1.0);
    render_free(&r);
}

TEST(volume_frame_marks_hologram)
{
    /* No objects: the hologram rectangle's right edge at z = 0 is drawn. */
    sp_test_write("pv_vol.yaml",
                  "display: {samples: 4096, pitch_mm: 0.008}\n"
                  "view: {width: 400, height: 300}\nobjects: []\n");
    render r;
    CHECK(render_file("pv_vol.yaml", &r));
    if (!r.rgb)
        return;
    double u, v;
    project(&r.c, 4096 * 0.008 / 2, 0, 0, &u, &v);
    int found = 0;
    for (int di = -1; di <= 1; di++) {
        const unsigned char *px = r.rgb + 3 * ((int)v * r.c.W + (int)u + di);
        found |= px[1] > 150 && px[0] < 120;
    }
    CHECK(found);
    /* At zoom 1 the hologram spans 80% of the image's width or height,
     * whichever limits (here the height: 25.6 / 300 > 32.768 / 400). */
    double ut, vt;
    project(&r.c, 0, 25.6 / 2, 0, &ut, &vt);
    CHECK_NEAR(vt, 0.5 * 300 - 0.4 * 300, 1e-9);
    CHECK(u - 200 < 0.4 * 400);
    render_free(&r);
}

TEST(png_and_errors)
{
    sp_scene sc;
    CHECK(sp_scene_default(&ctx, &sc) == SP_OK);
    sp_scene_view v = sc.view;
    v.width = 64;
    v.height = 48;
    remove("pv_out.png");
    CHECK_MSG(sp_preview_write_png(&ctx, &sc, &v, 3, "pv_out.png") == SP_OK, "%s", ctx.error);
    FILE *f = fopen("pv_out.png", "rb");
    unsigned char sig[8] = {0};
    CHECK(f && fread(sig, 1, 8, f) == 8 && sig[1] == 'P' && sig[2] == 'N' && sig[3] == 'G');
    if (f)
        fclose(f);
    CHECK(sp_preview_write_png(&ctx, &sc, &v, sc.frames, "pv_bad.png") == SP_ERR_RANGE);
    CHECK(fopen("pv_bad.png", "rb") == NULL);
    CHECK(sp_preview_write_png(&ctx, &sc, &v, 0, "no_such_dir/x.png") != SP_OK);
    v.width = 0;
    unsigned char px[3];
    CHECK(sp_preview_render(&ctx, &sc, &v, 0, px, NULL, NULL) == SP_ERR_INVALID);
    sp_scene_free(&sc);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(square_coverage_is_exact);
    RUN(asymmetric_scene_not_mirrored);
    RUN(flat_shading_matches_eq_2_1);
    RUN(outside_slab_is_marked);
    RUN(wireframe_draws_polygon_edges_only);
    RUN(volume_frame_marks_hologram);
    RUN(png_and_errors);
    return sp_test_summary();
}
