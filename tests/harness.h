/*
 * harness.h -- a tiny test harness: one executable per test file.
 *
 *   TEST(name) { CHECK(cond); CHECK_NEAR(a, b, tol); ... }
 *   int main(void) { RUN(name); ...; return sp_test_summary(); }
 *
 * A failing check prints file:line, the expression and the values, and the
 * test continues; the executable exits non-zero if any check failed.
 * SP_SOURCE_DIR / SP_BINARY_DIR / SP_CLI come from CTest's environment.
 */
#ifndef SP_TEST_HARNESS_H
#define SP_TEST_HARNESS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

static int sp_test_failures;
static int sp_test_checks;
static const char *sp_test_current = "";

#define TEST(name) static void test_##name(void)
#define RUN(name)                                                            \
    do {                                                                     \
        int before_ = sp_test_failures;                                      \
        sp_test_current = #name;                                             \
        test_##name();                                                       \
        printf("%s %s\n", sp_test_failures == before_ ? "ok  " : "FAIL", #name); \
    } while (0)

#define CHECK(cond)                                                          \
    do {                                                                     \
        sp_test_checks++;                                                    \
        if (!(cond)) {                                                       \
            sp_test_failures++;                                              \
            fprintf(stderr, "%s:%d: [%s] check failed: %s\n", __FILE__,      \
                    __LINE__, sp_test_current, #cond);                       \
        }                                                                    \
    } while (0)

#define CHECK_MSG(cond, ...)                                                 \
    do {                                                                     \
        sp_test_checks++;                                                    \
        if (!(cond)) {                                                       \
            sp_test_failures++;                                              \
            fprintf(stderr, "%s:%d: [%s] check failed: %s: ", __FILE__,      \
                    __LINE__, sp_test_current, #cond);                       \
            fprintf(stderr, __VA_ARGS__);                                    \
            fputc('\n', stderr);                                             \
        }                                                                    \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                \
    do {                                                                     \
        double a_ = (a), b_ = (b), t_ = (tol);                               \
        sp_test_checks++;                                                    \
        if (!(fabs(a_ - b_) <= t_)) {                                        \
            sp_test_failures++;                                              \
            fprintf(stderr, "%s:%d: [%s] %s = %.17g, %s = %.17g, |diff| %.3g > %.3g\n", \
                    __FILE__, __LINE__, sp_test_current, #a, a_, #b, b_,     \
                    fabs(a_ - b_), t_);                                      \
        }                                                                    \
    } while (0)

static inline int sp_test_summary(void)
{
    printf("%d checks, %d failed\n", sp_test_checks, sp_test_failures);
    return sp_test_failures ? 1 : 0;
}

/* A path under the source tree (tests/data, examples) or the build tree. */
static inline const char *sp_test_path(char *buf, size_t n, const char *env,
                                       const char *rel)
{
    const char *root = getenv(env);
    snprintf(buf, n, "%s/%s", root ? root : ".", rel);
    return buf;
}

/* Write text to a file (for malformed-input tests); returns path. */
static inline const char *sp_test_write(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
    return path;
}

/* The scanplane program under test (CTest sets SP_CLI). */
static inline const char *sp_test_cli(void)
{
    const char *p = getenv("SP_CLI");
    return p ? p : "./scanplane";
}

/* Run "scanplane ARGS" with stdout and stderr into `out`; its exit status
 * (-1 if it did not exit normally). */
#define SP_TEST_RUN(args, out) sp_test_run_((args), (out))
static inline int sp_test_run_(const char *args, const char *out)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' %s > '%s' 2>&1", sp_test_cli(), args, out);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The first 64 KiB of a file as a NUL-terminated string (malloc'd; NULL if
 * it cannot be read). */
static inline char *sp_test_slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *s = calloc(1, 1 << 16);
    if (s && fread(s, 1, (1 << 16) - 1, f) == 0 && ferror(f)) {
        free(s);
        s = NULL;
    }
    fclose(f);
    return s;
}

/* Deterministic random numbers for tests (xorshift64*). */
static inline double sp_test_rand(unsigned long long *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

#endif
