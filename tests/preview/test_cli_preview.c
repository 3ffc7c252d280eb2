/* test_cli_preview.c -- `scanplane preview` end to end: PNG written, all
 * frames, exit codes and located messages on bad input, no partial file. */
#include "harness.h"

#include <sys/wait.h>
#include <unistd.h>

static char cli[4096], src[4096];

/* Run "CLI ARGS" with stderr captured into err.txt; the exit status. */
static int run(const char *args)
{
    char cmd[16384];
    snprintf(cmd, sizeof cmd, "\"%s\" %s 2> cli_preview_err.txt > /dev/null", cli, args);
    int r = system(cmd);
    return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}

static int err_has(const char *what)
{
    static char buf[8192];
    FILE *f = fopen("cli_preview_err.txt", "rb");
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    if (f)
        fclose(f);
    buf[n] = '\0';
    return strstr(buf, what) != NULL;
}

static int is_png(const char *path)
{
    unsigned char sig[8] = {0};
    FILE *f = fopen(path, "rb");
    int ok = f && fread(sig, 1, 8, f) == 8 && sig[0] == 0x89 && sig[1] == 'P';
    if (f)
        fclose(f);
    return ok;
}

TEST(preview_writes_png)
{
    char args[8192];
    remove("cli_torus.png");
    snprintf(args, sizeof args, "preview \"%s/examples/torus.yaml\" -o cli_torus.png --width 96 "
                                "--height 64 --shading flat --wireframe -q", src);
    CHECK(run(args) == 0);
    CHECK(is_png("cli_torus.png"));
    CHECK(run("preview --frames all -o cli_anim.png --width 32 --height 24 -q") == 0);
    CHECK(is_png("cli_anim_0000.png") && is_png("cli_anim_0011.png"));
    CHECK(!is_png("cli_anim_0012.png"));
    CHECK(run("preview --help") == 0);
}

TEST(preview_errors)
{
    sp_test_write("cli_bad.yaml", "objects:\n  - model: {shape: cube, size: [1, 2]}\n");
    remove("cli_bad.png");
    CHECK(run("preview cli_bad.yaml -o cli_bad.png") == 1);
    CHECK(err_has("cli_bad.yaml:2:33"));
    CHECK(!is_png("cli_bad.png"));
    CHECK(run("preview --frame 12 -o cli_bad.png") == 2);
    CHECK(run("preview --shading glossy") == 2);
    CHECK(run("preview --width") == 2);
    CHECK(run("preview no_such_scene.yaml") == 1);
    CHECK(err_has("no_such_scene.yaml"));
    CHECK(run("preview --set samples=0 -o cli_bad.png") == 1);
    CHECK(!is_png("cli_bad.png"));
}

int main(void)
{
    const char *c = getenv("SP_CLI");
    sp_test_path(src, sizeof src, "SP_SOURCE_DIR", "");
    snprintf(cli, sizeof cli, "%s", c ? c : "./scanplane");
    if (access(cli, X_OK) != 0) {
        printf("FAIL: the CLI %s is not built\n", cli);
        return 1;
    }
    RUN(preview_writes_png);
    RUN(preview_errors);
    return sp_test_summary();
}
