/*
 * test_yaml_guard.c -- YAML/JSON files through sp_yaml_load: the bytes of
 * issue 13 that crashed or hung libfyaml end in located errors within
 * seconds; values are strict (a quoted number is a type error); empty
 * files, aliases, tags, complex keys and oversized files get clear
 * messages; a good file still loads.
 */
#include "core/yaml.h"
#include "harness.h"

#include <time.h>

static sp_context ctx;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Load bytes as a display file; the status (message in ctx.error). */
static sp_status load_display(const char *name, const char *bytes, size_t n, sp_display *d)
{
    FILE *f = fopen(name, "wb");
    if (f) {
        fwrite(bytes, 1, n, f);
        fclose(f);
    }
    sp_display_default(d);
    double t0 = now();
    sp_status s = sp_display_load(&ctx, d, name);
    CHECK_MSG(now() - t0 < 10, "%s took %g s", name, now() - t0);
    remove(name);
    return s;
}

#define LOAD(name, lit, d) load_display(name, lit, sizeof lit - 1, d)
#define HAS(text) CHECK_MSG(strstr(ctx.error, text), "got: %s", ctx.error)

TEST(issue_13_bytes)
{
    sp_display d;
    /* segfaulted in libfyaml's parser cleanup */
    CHECK(LOAD("crash.yaml", "? x:\t\0", &d) == SP_ERR_PARSE);
    HAS("crash.yaml:1:6: NUL byte");
    /* an endless loop on a % directive with a non-UTF-8 byte */
    CHECK(LOAD("loop.yaml", "%\x89", &d) == SP_ERR_PARSE);
    HAS("loop.yaml:1:2: byte 0x89 is not valid UTF-8");
    /* a control character, an overlong form, a surrogate, a cut sequence */
    CHECK(LOAD("c0.yaml", "display:\n  samples: 1\x01", &d) == SP_ERR_PARSE);
    HAS("c0.yaml:2:13: control character 0x01");
    CHECK(LOAD("over.yaml", "a: \xC0\xAF", &d) == SP_ERR_PARSE);
    HAS("over.yaml:1:4: byte 0xC0 is not valid UTF-8");
    CHECK(LOAD("surr.yaml", "a: \xED\xA0\x80", &d) == SP_ERR_PARSE);
    HAS("surr.yaml:1:4: byte 0xA0 breaks a UTF-8 sequence");
    CHECK(LOAD("cut.yaml", "a: b\n\xE2\x82", &d) == SP_ERR_PARSE);
    HAS("cut.yaml:2:1: UTF-8 sequence cut short");
    /* valid UTF-8 (a BOM, accents, an emoji in a comment) is fine */
    CHECK_MSG(LOAD("utf8.yaml", "\xEF\xBB\xBF# caf\xC3\xA9 \xF0\x9F\x98\x80\ndisplay:\n"
                                "  samples: 2048\n", &d) == SP_OK, "%s", ctx.error);
    CHECK(d.samples == 2048);
}

TEST(dev_zero_stops_at_once)
{
    sp_display d;
    sp_display_default(&d);
    double t0 = now();
    CHECK(sp_display_load(&ctx, &d, "/dev/zero") == SP_ERR_PARSE);
    HAS("/dev/zero:1:1: NUL byte");
    CHECK(now() - t0 < 10);
}

TEST(strict_values)
{
    sp_display d;
    CHECK(LOAD("q.yaml", "display:\n  samples: \"1024\"\n", &d) == SP_ERR_PARSE);
    HAS("q.yaml:2:");
    HAS("'samples' must be an integer, not the quoted string \"1024\"");
    CHECK(LOAD("q2.yaml", "display:\n  pitch_mm: '0.001'\n", &d) == SP_ERR_PARSE);
    HAS("'pitch_mm' must be a number, not the quoted string \"0.001\"");
    CHECK(LOAD("q.json", "{\"display\": {\"wavelength_nm\": \"632.8\"}}", &d) == SP_ERR_PARSE);
    HAS("'wavelength_nm' must be a number");
    /* words may be quoted */
    CHECK_MSG(LOAD("w.yaml", "display:\n  falloff: \"none\"\n  samples: 4096\n", &d) == SP_OK,
              "%s", ctx.error);
    CHECK(d.falloff == SP_FALLOFF_NONE && d.samples == 4096);
}

TEST(empty_and_unsupported)
{
    sp_display d;
    CHECK(LOAD("empty.yaml", "", &d) == SP_ERR_PARSE);
    HAS("empty.yaml: the file is empty (0 bytes)");
    CHECK(LOAD("blank.yaml", "# nothing\n\n   \n", &d) == SP_ERR_PARSE);
    HAS("blank.yaml: the file is empty (only blanks and comments)");
    CHECK(LOAD("alias.yaml", "base: &b 1024\ndisplay:\n  samples: *b\n", &d) ==
          SP_ERR_UNSUPPORTED);
    HAS("alias.yaml:3:13: YAML aliases");
    CHECK(LOAD("tag.yaml", "display:\n  samples: !!int 1024\n", &d) == SP_ERR_UNSUPPORTED);
    HAS("tag.yaml:2:");
    HAS("YAML tags");
    CHECK(LOAD("key.yaml", "display:\n  [a, b]: 1\n", &d) == SP_ERR_PARSE);
    HAS("key.yaml:2:4: a key must be a single word");
    CHECK(LOAD("syntax.yaml", "display:\n  samples: [1, 2\n", &d) == SP_ERR_PARSE);
    HAS("syntax.yaml:");
    HAS("YAML syntax error");
    /* located where the error is (libfyaml counts from 1) */
    CHECK(LOAD("tick.yaml", "a: b\nc: `x\n", &d) == SP_ERR_PARSE);
    HAS("tick.yaml:2:4: YAML syntax error: plain scalar cannot start with '`'");
}

TEST(size_limit)
{
    sp_display d;
    sp_context_init(&ctx);
    ctx.quiet = 1;
    CHECK(sp_limits_set(&ctx, &ctx.limits, "yaml_file_mb", "0.0001") == SP_OK);
    char big[400];
    memset(big, '#', sizeof big);
    big[sizeof big - 1] = '\n';
    CHECK(load_display("big.yaml", big, sizeof big, &d) == SP_ERR_RANGE);
    HAS("big.yaml: the YAML/JSON file is larger than");
    HAS("yaml_file_mb");
    sp_context_init(&ctx);
    ctx.quiet = 1;
}

TEST(deep_nesting)
{
    /* libfyaml's own depth limit answers; nothing overflows a stack */
    char *deep = malloc(200001);
    for (int i = 0; i < 100000; i++)
        deep[i] = '[';
    for (int i = 0; i < 100000; i++)
        deep[100000 + i] = ']';
    sp_display d;
    CHECK(load_display("deep.yaml", deep, 200000, &d) != SP_OK);
    HAS("deep.yaml");
    free(deep);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(issue_13_bytes);
    RUN(dev_zero_stops_at_once);
    RUN(strict_values);
    RUN(empty_and_unsupported);
    RUN(size_limit);
    RUN(deep_nesting);
    return sp_test_summary();
}
