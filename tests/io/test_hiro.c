/*
 * test_hiro.c -- point files: a hand-written strict seed file parses to the
 * points it spells out; write/read round trips every field exactly; every
 * malformed case gives its documented error naming line and field; random
 * bytes and truncations never crash the reader.
 */
#include "harness.h"
#include "scanplane.h"

#include <sys/stat.h>

static sp_context g_ctx_unused; /* keeps the harness's static helpers used */

static int same_emitter(const sp_emitter *a, const sp_emitter *b)
{
    if (a->x != b->x || a->z != b->z || a->phase != b->phase || a->amplitude != b->amplitude ||
        a->nregions != b->nregions || a->amp.kind != b->amp.kind)
        return 0;
    if (a->amp.kind == SP_AMP_LINEAR && a->amp.a_end != b->amp.a_end)
        return 0;
    for (int k = 0; k < a->nregions; k++)
        if (a->regions[k].start != b->regions[k].start || a->regions[k].end != b->regions[k].end)
            return 0;
    return 1;
}

static int same_pointset(const sp_pointset *a, const sp_pointset *b)
{
    if (a->nlines != b->nlines)
        return 0;
    for (int j = 0; j < a->nlines; j++) {
        if (a->lines[j].count != b->lines[j].count)
            return 0;
        for (int i = 0; i < a->lines[j].count; i++)
            if (!same_emitter(&a->lines[j].pts[i], &b->lines[j].pts[i]))
                return 0;
    }
    return 1;
}

/* Seed format, as Appendix A gives it: two scanplanes. */
TEST(strict_seed_file)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_test_write("io_seed.hiro",
                  "0 -1.5 -40 0.25 1 1 -3 2.5\n"
                  "1 2 -55.5 3.0 0.5 2 -8 -1 1 8\n"
                  "2 0.125 -60 0 2 0\n"
                  "0 7 -30 1.5 0.75 1 -16.384 16.384\n");
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, "io_seed.hiro", &ps) == SP_OK);
    CHECK(ps.nlines == 2);
    if (ps.nlines != 2)
        return;
    CHECK(ps.lines[0].count == 3 && ps.lines[1].count == 1);
    const sp_emitter *e = ps.lines[0].pts;
    CHECK(e[0].x == -1.5 && e[0].z == -40 && e[0].phase == 0.25 && e[0].amplitude == 1);
    CHECK(e[0].nregions == 1 && e[0].regions[0].start == -3 && e[0].regions[0].end == 2.5);
    CHECK(e[0].amp.kind == SP_AMP_CONSTANT);
    CHECK(e[1].x == 2 && e[1].z == -55.5 && e[1].phase == 3.0 && e[1].amplitude == 0.5);
    CHECK(e[1].nregions == 2 && e[1].regions[1].start == 1 && e[1].regions[1].end == 8);
    CHECK(e[2].nregions == 0 && e[2].amplitude == 2);
    e = ps.lines[1].pts;
    CHECK(e[0].x == 7 && e[0].z == -30 && e[0].regions[0].end == 16.384);
    /* strict write: the seed format only, readable back to the same set */
    CHECK(sp_hiro_write(&ctx, "io_seed_out.hiro", &ps, 1) == SP_OK);
    FILE *f = fopen("io_seed_out.hiro", "r");
    char line[512];
    int lines = 0, bad = 0;
    while (f && fgets(line, sizeof line, f)) {
        lines++;
        /* the seed's rules, checked here independently: only numbers (no
         * comments, directives or words), an integer ordinal and count,
         * then exactly 2 n more numbers */
        bad += strpbrk(line, "#abcdfghijklmnopqrstuvwxyz") != NULL;
        int ntok = 0, ord = -1, n = -1;
        for (char *t = strtok(line, " \n"); t; t = strtok(NULL, " \n"), ntok++) {
            char *end;
            double v = strtod(t, &end);
            bad += *end != '\0';
            if (ntok == 0)
                ord = (int)v;
            if (ntok == 5)
                n = (int)v;
        }
        bad += ord < 0 || n < 0 || ntok != 6 + 2 * n;
    }
    if (f)
        fclose(f);
    CHECK(lines == 4 && bad == 0);
    sp_pointset back;
    CHECK(sp_hiro_read(&ctx, "io_seed_out.hiro", &back) == SP_OK);
    CHECK(same_pointset(&ps, &back));
    sp_pointset_free(&back);
    sp_pointset_free(&ps);
}

TEST(extensions)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_test_write("io_ext.hiro",
                  "# a comment line\n"
                  "\n"
                  "scanplane 2\n"
                  "0 1 -10 0 1   # five fields: visible everywhere\n"
                  "1 2 -20 0 1 1 -1 1 linear 3.5\n"
                  "0 -3 -30 0 1 0\n"
                  "   \t\n"
                  "scanplane 7\n"
                  "5 4 -40 0 2\n"
                  "0 5 -50 0 2\n");
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, "io_ext.hiro", &ps) == SP_OK);
    CHECK(ps.nlines == 9);
    if (ps.nlines != 9)
        return;
    int counts[9] = {0, 0, 2, 1, 0, 0, 0, 1, 1};
    for (int j = 0; j < 9; j++)
        CHECK_MSG(ps.lines[j].count == counts[j], "line %d has %d", j, ps.lines[j].count);
    CHECK(ps.lines[2].pts[0].nregions == -1);
    CHECK(ps.lines[2].pts[1].amp.kind == SP_AMP_LINEAR && ps.lines[2].pts[1].amp.a_end == 3.5);
    CHECK(ps.lines[3].pts[0].nregions == 0 && ps.lines[3].pts[0].x == -3);
    CHECK(ps.lines[7].pts[0].x == 4 && ps.lines[8].pts[0].x == 5);
    /* the first point after a directive stays in it whatever its ordinal */
    sp_test_write("io_ext2.hiro", "scanplane 1\n0 1 -1 0 1\n");
    sp_pointset p2;
    CHECK(sp_hiro_read(&ctx, "io_ext2.hiro", &p2) == SP_OK);
    CHECK(p2.nlines == 2 && p2.lines[1].count == 1);
    sp_pointset_free(&p2);
    /* empty file, comments only: zero points */
    sp_test_write("io_empty.hiro", "# nothing\n\n");
    CHECK(sp_hiro_read(&ctx, "io_empty.hiro", &p2) == SP_OK);
    CHECK(sp_pointset_count(&p2) == 0);
    sp_pointset_free(&p2);
    sp_pointset_free(&ps);
}

/* Random sets, every kind of point, with gaps and trailing empty lines. */
TEST(round_trip)
{
    sp_context ctx;
    sp_context_init(&ctx);
    unsigned long long seed = 12345;
    sp_pointset ps;
    sp_pointset_init(&ps, 11);
    for (int j = 0; j < 11; j++) {
        if (j == 0 || j == 4 || j == 5 || j == 10)
            continue; /* empty first, middle and last scanplanes */
        int n = 1 + (int)(sp_test_rand(&seed) * 6);
        for (int i = 0; i < n; i++) {
            sp_emitter e = sp_emitter_make(40 * sp_test_rand(&seed) - 20,
                                           -1 - 300 * sp_test_rand(&seed),
                                           sp_test_rand(&seed) * 1e-3 + 0.1,
                                           2 * M_PI * sp_test_rand(&seed));
            sp_extent reg[4];
            int kind = (i + j) % 4;
            if (kind >= 1) {
                e.nregions = kind - 1; /* 0, 1 or 2 regions */
                double x = -30;
                for (int k = 0; k < e.nregions; k++) {
                    reg[k].start = x + sp_test_rand(&seed);
                    reg[k].end = reg[k].start + 5 * sp_test_rand(&seed);
                    x = reg[k].end + 0.1;
                }
                e.regions = reg;
            }
            if (i % 3 == 2) {
                e.amp.kind = SP_AMP_LINEAR;
                e.amp.a_end = sp_test_rand(&seed) / 3;
            }
            CHECK(sp_pointset_add(&ps, j, &e) == SP_OK);
        }
    }
    CHECK(sp_hiro_write(&ctx, "io_rt.hiro", &ps, 0) == SP_OK);
    sp_pointset back;
    CHECK(sp_hiro_read(&ctx, "io_rt.hiro", &back) == SP_OK);
    CHECK(same_pointset(&ps, &back));
    sp_pointset_free(&back);
    /* strict refuses what it cannot represent, and leaves no file */
    remove("io_rt_strict.hiro");
    CHECK(sp_hiro_write(&ctx, "io_rt_strict.hiro", &ps, 1) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "empty scanplane 0") != NULL);
    struct stat st;
    CHECK(stat("io_rt_strict.hiro", &st) != 0);
    sp_pointset_free(&ps);
    /* strict: linear amplitude is an error; nregions -1 becomes one wide region */
    sp_pointset_init(&ps, 1);
    sp_emitter e = sp_emitter_make(1, -2, 1, 0);
    sp_pointset_add(&ps, 0, &e);
    CHECK(sp_hiro_write(&ctx, "io_rt_strict.hiro", &ps, 1) == SP_OK);
    CHECK(sp_hiro_read(&ctx, "io_rt_strict.hiro", &back) == SP_OK);
    CHECK(back.nlines == 1 && back.lines[0].count == 1 && back.lines[0].pts[0].nregions == 1 &&
          back.lines[0].pts[0].regions[0].start == -1e9 &&
          back.lines[0].pts[0].regions[0].end == 1e9);
    sp_pointset_free(&back);
    ps.lines[0].pts[0].amp.kind = SP_AMP_LINEAR;
    CHECK(sp_hiro_write(&ctx, "io_rt_strict.hiro", &ps, 1) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "linear") != NULL);
    ps.lines[0].pts[0].amp.kind = SP_AMP_CUSTOM;
    CHECK(sp_hiro_write(&ctx, "io_rt_strict.hiro", &ps, 0) == SP_ERR_INVALID);
    sp_pointset_free(&ps);
}

/* Each malformed input: its line and field (or reason) in the message. */
TEST(malformed)
{
    sp_context ctx;
    sp_context_init(&ctx);
    struct {
        const char *text, *want;
    } cases[] = {
        {"0 1 -2 0 1\n0 1 abc 0 1\n", "io_bad.hiro:2: field 3 (z): 'abc' is not a number"},
        {"0 1 -2 0\n", "io_bad.hiro:1: field 5 (amplitude): missing"},
        {"0 1\n", ":1: field 3 (z): missing"},
        {"x 1 -2 0 1\n", ":1: field 1 (ordinal): 'x' is not an integer"},
        {"-1 1 -2 0 1\n", ":1: field 1 (ordinal):"},
        {"0 1 -2 0 1 -1\n", ":1: field 6 (regions): region count -1 is negative"},
        {"0 1 -2 0 1 2 -1 1 3\n", ":1: field 6 (regions): 2 regions need 4 numbers"},
        {"0 1 -2 0 1 1 -1 1 7\n", ":1: field 9 (amplitude function): unexpected '7'"},
        {"0 1 -2 0 1 1 -1 1 linear\n", ":1: field 9 (amplitude function): 'linear' needs"},
        {"0 1 -2 0 1 1 -1 1 linear 2 3\n", ":1: field 11 (amplitude function): extra token"},
        {"0 1 -2 0 1 1 -1 1 linear z\n", ":1: field 10 (amplitude function): 'z' is not"},
        {"0 1 -2 0 1 1 3 1\n", ":1: field 8 (region 1 end): end '1' is before"},
        {"0 1 -2 0 1 2 -3 1 0.5 2\n", ":1: field 9 (region 2 start): start '0.5' overlaps"},
        {"0 1 -2 0 1 2 -3 1 1 2\n", ":1: field 9 (region 2 start): start '1' overlaps"},
        {"0 1 -2 0 1 1 -3 nan\n", ":1: field 8 (region 1 end): 'nan' is not finite"},
        {"0 inf -2 0 1\n", ":1: field 2 (x): 'inf' is not finite"},
        {"0 1 -2 1e999 1\n", ":1: field 4 (phase): '1e999' is not finite"},
        {"0 1 0 0 1\n", ":1: field 3 (z): z must be < 0"},
        {"0 1 5 0 1\n", ":1: field 3 (z): z must be < 0"},
        {"0 1 -2 0 1 1.5\n", ":1: field 6 (regions): '1.5' is not an integer"},
        {"scanplane 3\n0 1 -2 0 1\nscanplane 2\n", ":3: field 2 (scanplane index): scanplane 2 "
                                                   "does not come after"},
        {"0 1 -2 0 1\nscanplane 0\n", ":2: field 2 (scanplane index): scanplane 0"},
        {"scanplane\n", ":1: field 2 (scanplane index): missing"},
        {"scanplane 1 2\n", ":1: field 3 (scanplane index): extra token"},
        {"scanplane -1\n", ":1: field 2 (scanplane index): '-1' is not an integer"},
        {"scanplane 99999999\n", ":1: field 2 (scanplane index)"},
        {"0 1 -2 0 1 99999999999\n", ":1: field 6 (regions):"},
        {"0 1 -2 0 1 linear\n", ":1: field 6 (amplitude function): 'linear' needs"},
        {"0 1 -2 0 1 linear 1 2\n", ":1: field 8 (amplitude function): extra token"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        sp_test_write("io_bad.hiro", cases[k].text);
        sp_pointset ps;
        ctx.error[0] = '\0';
        sp_status s = sp_hiro_read(&ctx, "io_bad.hiro", &ps);
        CHECK_MSG(s == SP_ERR_PARSE, "case %zu: status %d", k, (int)s);
        CHECK_MSG(strstr(ctx.error, cases[k].want) != NULL, "case %zu: '%s' lacks '%s'", k,
                  ctx.error, cases[k].want);
        CHECK(ps.nlines == 0 && ps.lines == NULL);
        sp_pointset_free(&ps);
    }
    /* NUL byte */
    FILE *f = fopen("io_bad.hiro", "wb");
    fwrite("0 1 -2 0 1\n0 1\0 -2 0 1\n", 1, 23, f);
    fclose(f);
    sp_pointset ps;
    CHECK(sp_hiro_read(&ctx, "io_bad.hiro", &ps) == SP_ERR_PARSE);
    CHECK(strstr(ctx.error, "io_bad.hiro:2: NUL byte") != NULL);
    CHECK(sp_hiro_read(&ctx, "io_missing.hiro", &ps) == SP_ERR_IO);
    CHECK(strstr(ctx.error, "io_missing.hiro") != NULL);
    /* a very long line (1 MB of regions) is read safely */
    f = fopen("io_long.hiro", "wb");
    fprintf(f, "0 0 -10 0 1 50000");
    for (int k = 0; k < 50000; k++)
        fprintf(f, " %d %d.5", 2 * k, 2 * k);
    fprintf(f, "\n");
    fclose(f);
    CHECK(sp_hiro_read(&ctx, "io_long.hiro", &ps) == SP_OK);
    CHECK(ps.nlines == 1 && ps.lines[0].pts[0].nregions == 50000 &&
          ps.lines[0].pts[0].regions[49999].end == 99998.5);
    sp_pointset_free(&ps);
}

/* Random bytes, random token soup and truncations of a valid file: the
 * reader returns OK or PARSE, never crashes or leaks (run under ASan). */
TEST(fuzz)
{
    sp_context ctx;
    sp_context_init(&ctx);
    unsigned long long seed = 777;
    const char *valid = "# c\nscanplane 1\n0 1.5 -40 0.25 1 2 -3 -1 0 2.5 linear 2\n"
                        "1 2 -5 3 0.5\n0 -7 -3e1 1 1 0\n";
    const char *soup[] = {"0", "1", "-2", "1e3", "nan", "#", "\n", " ", "scanplane",
                          "linear", "-1e300", "\t", "3", "x", ".", "-", "0x1p3", "\r\n"};
    char buf[600];
    for (int it = 0; it < 1500; it++) {
        size_t n = 0;
        int mode = it % 3;
        if (mode == 0) {
            n = (size_t)(sp_test_rand(&seed) * sizeof buf);
            for (size_t i = 0; i < n; i++)
                buf[i] = (char)(sp_test_rand(&seed) * 256);
        } else if (mode == 1) {
            while (n < sizeof buf - 20) {
                const char *t = soup[(int)(sp_test_rand(&seed) * 18)];
                memcpy(buf + n, t, strlen(t));
                n += strlen(t);
                buf[n++] = sp_test_rand(&seed) < 0.7 ? ' ' : '\n';
            }
        } else {
            n = (size_t)(sp_test_rand(&seed) * strlen(valid));
            memcpy(buf, valid, n);
        }
        FILE *f = fopen("io_fuzz.hiro", "wb");
        fwrite(buf, 1, n, f);
        fclose(f);
        sp_pointset ps;
        sp_status s = sp_hiro_read(&ctx, "io_fuzz.hiro", &ps);
        CHECK_MSG(s == SP_OK || s == SP_ERR_PARSE, "iteration %d: status %d", it, (int)s);
        if (s == SP_OK) {
            /* whatever parsed must write and read back identically */
            sp_pointset back;
            CHECK(sp_hiro_write(&ctx, "io_fuzz_out.hiro", &ps, 0) == SP_OK);
            CHECK(sp_hiro_read(&ctx, "io_fuzz_out.hiro", &back) == SP_OK);
            CHECK(same_pointset(&ps, &back));
            sp_pointset_free(&back);
        }
        sp_pointset_free(&ps);
    }
}

int main(void)
{
    (void)g_ctx_unused;
    RUN(strict_seed_file);
    RUN(extensions);
    RUN(round_trip);
    RUN(malformed);
    RUN(fuzz);
    return sp_test_summary();
}
