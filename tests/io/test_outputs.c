/*
 * test_outputs.c -- outputs all or nothing (src/io/atomic.c): a file is
 * invisible until committed and leaves nothing when dropped or when its
 * process is killed; a commit group publishes all its files or none, an
 * inner level drops only its own; sp_encode_check refuses a PNG past its
 * size limit before any work, and `scanplane fringe` then writes nothing.
 */
#include "harness.h"
#include "scanplane.h"

#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static sp_context ctx;

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

/* Entries of dir (other than . and ..). */
static int entries(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    if (d)
        closedir(d);
    return n;
}

static void fresh_dir(const char *dir)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir '%s'", dir, dir);
    CHECK(system(cmd) == 0);
}

static sp_status write_text(const char *path, const char *text)
{
    sp_atomic_file a;
    sp_status s = sp_atomic_open(&ctx, &a, path);
    if (s)
        return s;
    fputs(text, a.f);
    return sp_atomic_close(&ctx, &a, 1);
}

TEST(single_file_invisible_until_commit)
{
    fresh_dir("out_single");
    sp_atomic_file a;
    CHECK(sp_atomic_open(&ctx, &a, "out_single/a.txt") == SP_OK);
    fputs("hello", a.f);
    fflush(a.f);
    CHECK(entries("out_single") == 0); /* not even a temporary name */
    CHECK(sp_atomic_close(&ctx, &a, 1) == SP_OK);
    CHECK(exists("out_single/a.txt") && entries("out_single") == 1);
}

TEST(killed_writer_leaves_nothing)
{
    fresh_dir("out_killed");
    pid_t pid = fork();
    if (pid == 0) {
        sp_atomic_file a;
        if (sp_atomic_open(&ctx, &a, "out_killed/big.npy") == SP_OK) {
            for (int i = 0; i < 100000; i++)
                fputs("0123456789", a.f);
            fflush(a.f);
        }
        raise(SIGKILL); /* killed mid-write, before any commit */
        _exit(0);
    }
    int st;
    waitpid(pid, &st, 0);
    CHECK(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
    CHECK_MSG(entries("out_killed") == 0, "%d entries left", entries("out_killed"));
}

TEST(group_all_or_nothing)
{
    fresh_dir("out_group");
    /* committed: both appear, at the end only */
    CHECK(sp_commit_begin(&ctx) == SP_OK);
    CHECK(write_text("out_group/a.npy", "A") == SP_OK);
    CHECK(write_text("out_group/a.json", "{}") == SP_OK);
    CHECK(entries("out_group") == 0);
    CHECK(sp_commit_end(&ctx, 1) == SP_OK);
    CHECK(exists("out_group/a.npy") && exists("out_group/a.json"));
    CHECK(ctx.commit == NULL);

    /* a failure after the first file: neither appears, the old ones stay */
    CHECK(sp_commit_begin(&ctx) == SP_OK);
    CHECK(write_text("out_group/b.npy", "B") == SP_OK);
    CHECK(write_text("out_group/a.npy", "A2") == SP_OK);
    sp_atomic_file a;
    CHECK(sp_atomic_open(&ctx, &a, "out_group/b.json") == SP_OK);
    CHECK(sp_atomic_close(&ctx, &a, 0) == SP_OK); /* the writer failed */
    CHECK(sp_commit_end(&ctx, 0) == SP_OK);
    CHECK(!exists("out_group/b.npy") && entries("out_group") == 2);
    char *t = sp_test_slurp("out_group/a.npy");
    CHECK(t && !strcmp(t, "A"));
    free(t);

    /* nested: an inner level that fails drops only its own files */
    CHECK(sp_commit_begin(&ctx) == SP_OK);
    CHECK(write_text("out_group/c.npy", "C") == SP_OK);
    CHECK(sp_commit_begin(&ctx) == SP_OK);
    CHECK(write_text("out_group/c_view.png", "V") == SP_OK);
    CHECK(sp_commit_end(&ctx, 0) == SP_OK);
    CHECK(sp_commit_begin(&ctx) == SP_OK);
    CHECK(write_text("out_group/c_side.json", "S") == SP_OK);
    CHECK(sp_commit_end(&ctx, 1) == SP_OK);
    CHECK(entries("out_group") == 2);
    CHECK(sp_commit_end(&ctx, 1) == SP_OK);
    CHECK(exists("out_group/c.npy") && exists("out_group/c_side.json") &&
          !exists("out_group/c_view.png"));

    /* a large group (more files than it keeps open) still all-or-nothing */
    fresh_dir("out_many");
    CHECK(sp_commit_begin(&ctx) == SP_OK);
    for (int i = 0; i < 260; i++) {
        char p[64];
        snprintf(p, sizeof p, "out_many/f%03d.txt", i);
        CHECK(write_text(p, "x") == SP_OK);
    }
    CHECK(sp_commit_end(&ctx, 0) == SP_OK);
    CHECK(entries("out_many") == 0);
    CHECK(sp_commit_begin(&ctx) == SP_OK);
    for (int i = 0; i < 260; i++) {
        char p[64];
        snprintf(p, sizeof p, "out_many/f%03d.txt", i);
        CHECK(write_text(p, "x") == SP_OK);
    }
    CHECK(sp_commit_end(&ctx, 1) == SP_OK);
    CHECK(entries("out_many") == 260);
}

TEST(encode_check_before_work)
{
    sp_display d;
    sp_display_default(&d);
    d.scanplanes = 1;
    d.samples = 1 << 26;
    const char *bad[] = {"out_enc.npy", "out_enc.png"};
    CHECK(sp_encode_check(&ctx, &d, NULL, bad, 2) == SP_ERR_RANGE);
    CHECK_MSG(strstr(ctx.error, "out_enc.png: a PNG holds at most 16777216 columns"), "%s",
              ctx.error);
    d.samples = 1 << 24; /* at the limit: fine */
    CHECK(sp_encode_check(&ctx, &d, NULL, bad, 2) == SP_OK);
    const char *dir[] = {"no_such_folder_q/x.npy"};
    CHECK(sp_encode_check(&ctx, &d, NULL, dir, 1) == SP_ERR_IO);
    CHECK_MSG(strstr(ctx.error, "the folder 'no_such_folder_q/' does not exist"), "%s",
              ctx.error);
    mkdir("out_isdir.npy", 0777);
    const char *isdir[] = {"out_isdir.npy"};
    CHECK(sp_encode_check(&ctx, &d, NULL, isdir, 1) == SP_ERR_IO);
    CHECK_MSG(strstr(ctx.error, "is a folder"), "%s", ctx.error);
}

TEST(cli_fringe_writes_nothing_on_a_bad_output)
{
    fresh_dir("out_cli");
    sp_test_write("out_cli_pts.hiro", "0 0 -10 0 1\n");
    /* the .npy first: before, it was written and left without a sidecar */
    int rc = SP_TEST_RUN("fringe out_cli_pts.hiro --set scanplanes=1 --set samples=67108864 "
                         "-o out_cli/f.npy -o out_cli/f.png",
                         "out_cli.log");
    char *log = sp_test_slurp("out_cli.log");
    CHECK(rc == 1);
    CHECK_MSG(log && strstr(log, "out_cli/f.png: a PNG holds at most"), "%s", log);
    CHECK(entries("out_cli") == 0);
    free(log);
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(single_file_invisible_until_commit);
    RUN(killed_writer_leaves_nothing);
    RUN(group_all_or_nothing);
    RUN(encode_check_before_work);
    RUN(cli_fringe_writes_nothing_on_a_bad_output);
    return sp_test_summary();
}
