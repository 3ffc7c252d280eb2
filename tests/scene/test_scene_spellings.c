/* test_scene_spellings.c -- one spelling per key and value (COMMON.md):
 * the spellings earlier versions also accepted are now errors located at
 * the key or value, each suggesting the accepted spelling, and the
 * accepted spelling gives the intended scene. */
#include "harness.h"
#include "scanplane.h"

static sp_context ctx;

/* Load a scene from text; 1 on success. */
static int load(const char *text, sp_scene *sc)
{
    sp_test_write("spell_scene.yaml", text);
    return sp_scene_load(&ctx, "spell_scene.yaml", sc) == SP_OK;
}

/* The scene must fail at line:col with a message holding `want`. */
static void expect_error(const char *text, const char *where, const char *want)
{
    sp_scene sc;
    int ok = load(text, &sc);
    CHECK_MSG(!ok, "accepted: %s", text);
    if (ok) {
        sp_scene_free(&sc);
        return;
    }
    char loc[64];
    snprintf(loc, sizeof loc, "spell_scene.yaml:%s:", where);
    CHECK_MSG(strstr(ctx.error, loc) != NULL, "want %s in: %s", loc, ctx.error);
    CHECK_MSG(strstr(ctx.error, want) != NULL, "want \"%s\" in: %s", want, ctx.error);
}

TEST(model_spellings)
{
    /* a bare shape name is not a file: the error says how to write it */
    expect_error("objects:\n  - model: torus\n", "2:12", "did you mean the built-in shape: 'model: {shape: torus}'");
    expect_error("objects:\n  - model: toruss\n", "2:12", "'model: {shape: torus}'");
    expect_error("objects:\n  - model: {type: box, size: 2}\n", "2:13", "did you mean 'shape'?");
    expect_error("objects:\n  - model: {torus: {major: 9}}\n", "2:13", "'{shape: torus, ...}'");
    expect_error("objects:\n  - model: {file: quad.obj}\n", "2:13", "'model: FILE'");
    expect_error("objects:\n  - model: {shape: square_plate}\n", "2:20", "did you mean 'square'?");
    expect_error("objects:\n  - model: {shape: surface_of_revolution, profile: [[1, 0], [1, 1]]}\n",
                 "2:20", "did you mean 'revolve'?");
    expect_error("objects:\n  - model: {shape: inline}\n", "2:20", "did you mean 'mesh'?");
    expect_error("objects:\n  - model: {shape: sphre}\n", "2:20", "did you mean 'sphere'?");
    expect_error("objects:\n  - model: {shape: torus, major_radius: 9}\n", "2:27",
                 "did you mean 'major'?");
    expect_error("objects:\n  - model: {shape: torus, minor_radius: 9}\n", "2:27",
                 "did you mean 'minor'?");
    /* the accepted spelling */
    sp_scene sc;
    CHECK(load("objects:\n  - model: {shape: torus, major: 9, minor: 2}\n", &sc));
    if (sc.nobjects == 1) {
        double xmax = 0;
        for (int v = 0; v < sc.objects[0].model.nverts; v++)
            xmax = fmax(xmax, sc.objects[0].model.vert[v].x);
        CHECK_NEAR(xmax, 11.0, 1e-9); /* outer radius major + minor */
        sp_scene_free(&sc);
    }
}

TEST(transform_spellings)
{
    const char *head = "objects:\n  - model: {shape: cube}\n    transform:\n";
    char text[512];
    snprintf(text, sizeof text, "%s      - rotate: {axis: y, degrees: 30}\n", head);
    expect_error(text, "4:27", "did you mean 'deg'?");
    snprintf(text, sizeof text, "%s      - rotate: {axis: y, angle: 30}\n", head);
    expect_error(text, "4:27", "did you mean 'deg'?");
    snprintf(text, sizeof text, "%s      - rotate: {axis: Y, deg: 30}\n", head);
    expect_error(text, "4:24", "did you mean 'y'?");
    snprintf(text, sizeof text, "%s      - rotate: {axis: [0, 1, 0], deg: 30}\n", head);
    expect_error(text, "4:25", "not a vector");
    snprintf(text, sizeof text, "%s      - rotation: {axis: y, deg: 30}\n", head);
    expect_error(text, "4:9", "did you mean 'rotate'?");
    snprintf(text, sizeof text, "%s      - translation: [0, 0, -20]\n", head);
    expect_error(text, "4:9", "did you mean 'translate'?");
    /* per-frame increments are `animate:` (`animation:` is the top level) */
    expect_error("animation: {frames: 3}\nobjects:\n  - model: {shape: cube}\n"
                 "    animation: [{translate: [1, 0, 0]}]\n", "4:5", "did you mean 'animate'?");
    expect_error("animation: {frame_count: 3}\nobjects:\n  - model: {shape: cube}\n", "1:13",
                 "did you mean 'frames'?");
}

TEST(object_and_material_spellings)
{
    expect_error("objects:\n  - model: {shape: cube}\n    material: {colour: [1, 0, 0]}\n",
                 "3:16", "did you mean 'color'?");
    expect_error("objects:\n  - model: {shape: cube}\n    material: {shinyness: 3}\n", "3:16",
                 "did you mean 'shininess'?");
    expect_error("objects:\n  - model: {shape: cube}\n    representation: wire\n", "3:21",
                 "did you mean 'wireframe'?");
    expect_error("objects:\n  - model: {shape: cube}\n    transfrom: []\n", "3:5",
                 "did you mean 'transform'?");
    expect_error("object:\n  - model: {shape: cube}\n", "1:1", "did you mean 'objects'?");
    expect_error("view: {shading: smoth}\nobjects:\n  - model: {shape: cube}\n", "1:17",
                 "did you mean 'smooth'?");
}

TEST(light_spellings)
{
    const char *objs = "objects:\n  - model: {shape: cube}\n";
    char text[512];
    snprintf(text, sizeof text, "%slights:\n  - {type: point, position: [1, 2, 3]}\n", objs);
    expect_error(text, "4:6", "unknown key 'type' in a light");
    snprintf(text, sizeof text, "%slights:\n  ambient: 0.3\n", objs);
    expect_error(text, "4:3", "must be a list");
    snprintf(text, sizeof text, "%slights:\n  - sun: {direction: [0, 0, 1]}\n", objs);
    expect_error(text, "4:5", "did you mean 'directional'?");
    snprintf(text, sizeof text, "%slights:\n  - point: {pos: [0, 0, 1]}\n", objs);
    expect_error(text, "4:13", "did you mean 'position'?");
    snprintf(text, sizeof text, "%slights:\n  - point: [{position: [0, 0, 1]}]\n", objs);
    expect_error(text, "4:14", "must be a mapping");
    /* the accepted spelling */
    snprintf(text, sizeof text,
             "%slights:\n  - ambient: 0.3\n  - point: {position: [1, 2, 3], intensity: 0.5}\n"
             "  - directional: {direction: [0, 0, 2], intensity: 0.7}\n", objs);
    sp_scene sc;
    CHECK(load(text, &sc));
    if (sc.nlights == 2) {
        CHECK_NEAR(sc.ambient, 0.3, 0);
        CHECK(sc.lights[0].kind == SP_LIGHT_POINT && sc.lights[1].kind == SP_LIGHT_DIRECTIONAL);
        CHECK_NEAR(sc.lights[0].v.z, 3.0, 0);
        CHECK_NEAR(sc.lights[1].v.z, 1.0, 1e-15); /* normalised direction */
        CHECK_NEAR(sc.lights[1].intensity, 0.7, 0);
    } else {
        CHECK_MSG(0, "%d lights", sc.nlights);
    }
    sp_scene_free(&sc);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(model_spellings);
    RUN(transform_spellings);
    RUN(object_and_material_spellings);
    RUN(light_spellings);
    return sp_test_summary();
}
