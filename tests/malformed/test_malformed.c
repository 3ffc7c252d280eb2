/*
 * test_malformed.c -- the malformed-input corpus (issue 13): every case of
 * tests/malformed/cases.tsv through the command line, as a user would meet
 * it.  Each must end in exit status 1 (not a signal, not the time limit),
 * within the time limit, with its expected located message on stderr and
 * nothing in its output folder.  The corpus and the table must agree:
 * every file in the corpus folders takes part (as a case, or as a model or
 * sidecar that a case reaches), and there are at least 50 cases.
 */
#include "harness.h"

#include <dirent.h>
#include <errno.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

/* Seconds a case may take: the guarded parsers stop a loop after
 * yaml_cpu_s / model_cpu_s, but every corpus case is refused by a check
 * long before that; the margin is for a loaded machine and sanitizers. */
#define CASE_LIMIT_S 60

enum { MAX_CASES = 512 };

typedef struct {
    char file[256], how[16], extra[256], expected[512];
    int line;
} mcase;

static mcase cases[MAX_CASES];
static int ncases;
static char corpus[1024], outroot[1024];

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Split a table line at tabs into exactly four fields. */
static int parse_case(char *s, mcase *c)
{
    char *f[4];
    for (int k = 0; k < 4; k++) {
        f[k] = s;
        char *tab = strchr(s, '\t');
        if (k < 3) {
            if (!tab)
                return 0;
            *tab = '\0';
            s = tab + 1;
        }
    }
    s[strcspn(s, "\r\n")] = '\0';
    snprintf(c->file, sizeof c->file, "%.255s", f[0]);
    snprintf(c->how, sizeof c->how, "%.15s", f[1]);
    snprintf(c->extra, sizeof c->extra, "%.255s", f[2]);
    snprintf(c->expected, sizeof c->expected, "%.511s", f[3]);
    return c->file[0] && c->expected[0];
}

static void load_table(void)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/cases.tsv", corpus);
    FILE *f = fopen(path, "r");
    CHECK_MSG(f, "cannot open %s", path);
    if (!f)
        return;
    char buf[2048];
    int line = 0;
    while (fgets(buf, sizeof buf, f)) {
        line++;
        if (buf[0] == '#' || buf[0] == '\n')
            continue;
        CHECK_MSG(ncases < MAX_CASES, "more than %d cases", MAX_CASES);
        if (ncases >= MAX_CASES)
            break;
        mcase *c = &cases[ncases];
        CHECK_MSG(parse_case(buf, c), "cases.tsv:%d: not FILE<TAB>HOW<TAB>EXTRA<TAB>EXPECTED",
                  line);
        c->line = line;
        ncases++;
    }
    fclose(f);
}

/* The command line of a case, run from the corpus folder. */
static int command(const mcase *c, const char *out, char *cmd, size_t n)
{
    char args[2048];
    if (!strcmp(c->how, "points"))
        snprintf(args, sizeof args, "fringe '%.255s' -o '%.1200s/out.npy'", c->file, out);
    else if (!strcmp(c->how, "display"))
        snprintf(args, sizeof args, "fringe points/ok.hiro --display '%.255s' -o '%.1200s/out.npy'",
                 c->file, out);
    else if (!strcmp(c->how, "scene"))
        snprintf(args, sizeof args, "occlude '%.255s' -o '%.1200s/out.hiro'", c->file, out);
    else if (!strcmp(c->how, "fringe"))
        snprintf(args, sizeof args, "view '%.255s' -o '%.1200s/out.png'", c->file, out);
    else
        return 0;
    snprintf(cmd, n, "cd '%.1024s' && timeout -s KILL %d '%.1024s' %.2048s -q %.255s "
             "2>'%.1200s/../stderr' >/dev/null",
             corpus, CASE_LIMIT_S, sp_test_cli(), args, c->extra, out);
    return 1;
}

static int folder_is_empty(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(d);
    return n == 0;
}

/* At most this many cases run at once: each is mostly process start-up. */
#define PARALLEL 4

typedef struct {
    pid_t pid;
    double t0;
} running;

static int status_of[MAX_CASES];
static double seconds_of[MAX_CASES];

static void case_dirs(int i, char *parent, size_t np, char *out, size_t no)
{
    snprintf(parent, np, "%s/%03d", outroot, i);
    snprintf(out, no, "%s/%03d/out", outroot, i);
}

static pid_t start_case(int i)
{
    char parent[1200], out[1300], cmd[8192];
    case_dirs(i, parent, sizeof parent, out, sizeof out);
    mkdir(parent, 0755);
    mkdir(out, 0755);
    if (!command(&cases[i], out, cmd, sizeof cmd))
        return -1;
    pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    return pid;
}

/* Wait for one of the running cases; record its status and time. */
static void reap_one(running *run, int *nrun, int *which)
{
    int st;
    pid_t pid = wait(&st);
    for (int k = 0; k < *nrun; k++)
        if (run[k].pid == pid) {
            int i = which[k];
            status_of[i] = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
            seconds_of[i] = now() - run[k].t0;
            run[k] = run[*nrun - 1];
            which[k] = which[*nrun - 1];
            (*nrun)--;
            return;
        }
}

static void check_case(int i)
{
    const mcase *c = &cases[i];
    char parent[1200], out[1300], errpath[1300];
    case_dirs(i, parent, sizeof parent, out, sizeof out);
    snprintf(errpath, sizeof errpath, "%s/stderr", parent);
    char *err = sp_test_slurp(errpath);
    int rc = status_of[i];
    CHECK_MSG(rc == 1, "cases.tsv:%d: %s: exit status %d (137: killed at the %d s limit), "
              "stderr: %s", c->line, c->file, rc, CASE_LIMIT_S, err ? err : "");
    CHECK_MSG(err && strstr(err, c->expected), "cases.tsv:%d: %s:\n  expected: %s\n  got:      %s",
              c->line, c->file, c->expected, err ? err : "(nothing)");
    CHECK_MSG(folder_is_empty(out), "cases.tsv:%d: %s: the run left files in its output folder",
              c->line, c->file);
    CHECK_MSG(seconds_of[i] < CASE_LIMIT_S, "cases.tsv:%d: %s took %.1f s", c->line, c->file,
              seconds_of[i]);
    free(err);
}

TEST(the_corpus)
{
    load_table();
    CHECK_MSG(ncases >= 50, "only %d cases (issue 13 asks for at least 50)", ncases);
    running run[PARALLEL];
    int which[PARALLEL], nrun = 0;
    for (int i = 0; i < ncases; i++) {
        if (nrun == PARALLEL)
            reap_one(run, &nrun, which);
        status_of[i] = -2;
        pid_t pid = start_case(i);
        CHECK_MSG(pid > 0, "cases.tsv:%d: unknown HOW '%s' (or fork failed)", cases[i].line,
                  cases[i].how);
        if (pid > 0) {
            run[nrun].pid = pid;
            run[nrun].t0 = now();
            which[nrun++] = i;
        }
    }
    while (nrun > 0)
        reap_one(run, &nrun, which);
    for (int i = 0; i < ncases; i++)
        if (status_of[i] != -2)
            check_case(i);
}

/* Is `name` (a path relative to the corpus) used by a case: named as the
 * case file, or reached from one (a model in a scene, a sidecar)? */
static int used(const char *name)
{
    for (int i = 0; i < ncases; i++)
        if (!strcmp(cases[i].file, name))
            return 1;
    if (!strcmp(name, "points/ok.hiro") || !strcmp(name, "cases.tsv") ||
        !strcmp(name, "test_malformed.c"))
        return 1;
    const char *slash = strrchr(name, '/');
    const char *base = slash ? slash + 1 : name;
    if (!strncmp(name, "models/", 7)) {
        /* some scene case names it */
        for (int i = 0; i < ncases; i++) {
            if (strcmp(cases[i].how, "scene"))
                continue;
            char p[1300];
            snprintf(p, sizeof p, "%s/%s", corpus, cases[i].file);
            char *text = sp_test_slurp(p);
            int hit = text && strstr(text, base);
            free(text);
            if (hit)
                return 1;
        }
        return 0;
    }
    const char *dot = strrchr(base, '.');
    if (dot && !strcmp(dot, ".json")) {
        /* the sidecar of a fringe case with the same stem */
        size_t stem = (size_t)(dot - name);
        for (int i = 0; i < ncases; i++)
            if (!strcmp(cases[i].how, "fringe") && !strncmp(cases[i].file, name, stem) &&
                cases[i].file[stem] == '.')
                return 1;
    }
    return 0;
}

TEST(every_corpus_file_takes_part)
{
    static const char *const dirs[] = {"points", "display", "scene", "models", "npy"};
    int files = 0;
    for (size_t k = 0; k < sizeof dirs / sizeof dirs[0]; k++) {
        char p[1100];
        snprintf(p, sizeof p, "%s/%s", corpus, dirs[k]);
        DIR *d = opendir(p);
        CHECK_MSG(d, "no folder %s", p);
        if (!d)
            continue;
        struct dirent *e;
        while ((e = readdir(d))) {
            if (e->d_name[0] == '.')
                continue;
            char name[512];
            snprintf(name, sizeof name, "%s/%s", dirs[k], e->d_name);
            files++;
            CHECK_MSG(used(name), "%s is in the corpus but no case uses it", name);
        }
        closedir(d);
    }
    CHECK(files >= ncases);
}

int main(void)
{
    const char *src = getenv("SP_SOURCE_DIR"), *bin = getenv("SP_BINARY_DIR");
    snprintf(corpus, sizeof corpus, "%s/tests/malformed", src ? src : ".");
    snprintf(outroot, sizeof outroot, "%s/malformed-out", bin ? bin : ".");
    char rm[1200];
    snprintf(rm, sizeof rm, "rm -rf '%s'", outroot);
    if (system(rm) != 0)
        return 1;
    if (mkdir(outroot, 0755) && errno != EEXIST)
        return 1;
    RUN(the_corpus);
    RUN(every_corpus_file_takes_part);
    return sp_test_summary();
}
