/*
 * test_hiro_facet.c -- facets in point files: `facet X2 Z2 [tilt PSI]` at
 * the end of a point line (after its regions, or after field 5) or on the
 * line after it; exact write/read round trips; every malformed case names
 * its line and field; the strict (seed) format refuses facets; random token
 * soup with facet words never crashes the reader.  (`scanplane fringe` on
 * such a file: tests/cli/test_cli_facet.c.)
 */
#include "harness.h"
#include "scanplane.h"

static sp_status read_text(sp_context *ctx, const char *text, sp_pointset *ps)
{
    sp_test_write("io_facet.hiro", text);
    return sp_hiro_read(ctx, "io_facet.hiro", ps);
}

TEST(both_placements_parse)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    CHECK(read_text(&ctx,
                    "0 -0.5 -30 0.1 1 facet -0.49 -30.002 tilt 2.5\n"
                    "1 0.5 -31 0 0.5 2 -10 -1 1 10 facet 0.51 -31.5\n"
                    "2 1.5 -32 0 2\n"
                    "facet 1.52 -32.01 tilt -1   # continuation line\n"
                    "3 2.5 -33 0 1\n"
                    "# blank and comment lines may stand between\n\n"
                    "facet 2.51 -33\n",
                    &ps) == SP_OK);
    CHECK(ps.nlines == 1 && ps.lines[0].count == 4);
    if (ps.nlines != 1 || ps.lines[0].count != 4)
        return;
    const sp_emitter *e = ps.lines[0].pts;
    CHECK(e[0].kind == SP_EMIT_FACET && e[0].x == -0.5 && e[0].z == -30 && e[0].x2 == -0.49 &&
          e[0].z2 == -30.002 && e[0].tilt == 2.5 && e[0].amplitude == 1 && e[0].nregions == -1);
    CHECK(e[1].kind == SP_EMIT_FACET && e[1].x2 == 0.51 && e[1].z2 == -31.5 && e[1].tilt == 0 &&
          e[1].nregions == 2 && e[1].regions[1].end == 10);
    CHECK(e[2].kind == SP_EMIT_FACET && e[2].x2 == 1.52 && e[2].z2 == -32.01 && e[2].tilt == -1);
    CHECK(e[3].kind == SP_EMIT_FACET && e[3].x2 == 2.51);
    sp_pointset_free(&ps);
}

TEST(round_trip_is_exact)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps, back;
    sp_pointset_init(&ps, 3);
    unsigned long long rng = 5;
    for (int j = 0; j < 3; j += 2)
        for (int i = 0; i < 20; i++) {
            sp_emitter e = sp_emitter_make(-5 + 10 * sp_test_rand(&rng), -1 - 50 * sp_test_rand(&rng),
                                           sp_test_rand(&rng), 6 * sp_test_rand(&rng));
            if (i % 2 == 0) {
                e.kind = SP_EMIT_FACET;
                e.x2 = e.x + 1e-3 * sp_test_rand(&rng);
                e.z2 = e.z - 1e-3 * sp_test_rand(&rng);
                e.tilt = i % 4 ? 0.0 : 10 * sp_test_rand(&rng) - 5;
            }
            sp_extent reg = {-1.0 / 3.0, 2.0 / 7.0};
            if (i % 3 == 0) {
                e.nregions = 1;
                e.regions = &reg;
            }
            CHECK(sp_pointset_add(&ps, j, &e) == SP_OK);
        }
    CHECK(sp_hiro_write(&ctx, "io_facet_rt.hiro", &ps, 0) == SP_OK);
    CHECK(sp_hiro_read(&ctx, "io_facet_rt.hiro", &back) == SP_OK);
    CHECK(back.nlines == 3);
    for (int j = 0; j < 3 && back.nlines == 3; j++) {
        CHECK(back.lines[j].count == ps.lines[j].count);
        for (int i = 0; i < ps.lines[j].count && i < back.lines[j].count; i++) {
            const sp_emitter *a = &ps.lines[j].pts[i], *b = &back.lines[j].pts[i];
            CHECK(a->kind == b->kind && a->x == b->x && a->z == b->z && a->phase == b->phase &&
                  a->amplitude == b->amplitude && a->nregions == b->nregions);
            if (a->kind == SP_EMIT_FACET)
                CHECK(a->x2 == b->x2 && a->z2 == b->z2 && a->tilt == b->tilt);
        }
    }
    /* the seed's strict format cannot say "facet" */
    CHECK(sp_hiro_write(&ctx, "io_facet_strict.hiro", &ps, 1) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "facet") != NULL);
    sp_pointset_free(&ps);
    sp_pointset_free(&back);
}

TEST(errors_name_line_and_field)
{
    static const struct {
        const char *text, *want;
    } cases[] = {
        {"0 0 -30 0 1 facet 1 2\n", ":1: field 8 (facet end z): must be < 0"},
        {"0 0 -30 0 1 facet 1\n", ":1: field 8 (facet end z): missing"},
        {"0 0 -30 0 1 facet\n", ":1: field 7 (facet end x): missing"},
        {"0 0 -30 0 1 facet abc -2\n", ":1: field 7 (facet end x): not a number: 'abc'"},
        {"0 0 -30 0 1 facet 1 -2 tilt\n", ":1: field 10 (tilt): missing"},
        {"0 0 -30 0 1 facet 1 -2 tilt inf\n", ":1: field 10 (tilt): not finite"},
        {"0 0 -30 0 1 facet 1 -2 tilt 1 x\n", ":1: field 11 (facet): unexpected token"},
        {"0 0 -30 0 1 facet 1 -2 tlit 1\n", ":1: field 9 (facet): unexpected token"},
        {"0 0 -30 0 1 linear 2 facet 1 -2\n", ":1: field 8 (amplitude function): 'facet': a facet "
                                             "takes a constant amplitude"},
        {"facet 1 -2\n", ":1: field 1 (facet): a 'facet X2 Z2 [tilt PSI]' line must "
                         "follow the point line"},
        {"0 0 -30 0 1\nscanplane 3\nfacet 1 -2\n", ":3: field 1 (facet)"},
        {"0 0 -30 0 1 facet 1 -2\nfacet 1 -2\n", "already a facet"},
        {"0 0 -30 0 1\nfacet 1 -2 tilt\n", ":2: field 5 (tilt): missing"},
        {"0 0 -30 0 1 1 -1 1 facit 1 -2\n", ":1: field 9 (amplitude function): unexpected 'facit'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sp_context ctx;
        sp_context_init(&ctx);
        sp_pointset ps;
        sp_status st = read_text(&ctx, cases[i].text, &ps);
        CHECK_MSG(st == SP_ERR_PARSE && strstr(ctx.error, cases[i].want),
                  "case %zu: status %d, message '%s', want '%s'", i, (int)st, ctx.error,
                  cases[i].want);
        CHECK(ps.nlines == 0 && ps.lines == NULL);
    }
}

TEST(token_soup_never_crashes)
{
    static const char *const words[] = {"facet", "tilt", "linear", "0", "1", "-2", "-30",
                                        "x", "\n", "\n", "scanplane", "3", "nan", "2", " "};
    unsigned long long rng = 11;
    char buf[512];
    for (int trial = 0; trial < 3000; trial++) {
        size_t n = 0;
        buf[0] = '\0';
        int nw = 1 + (int)(30 * sp_test_rand(&rng));
        for (int w = 0; w < nw; w++) {
            const char *t = words[(int)(15 * sp_test_rand(&rng)) % 15];
            n += (size_t)snprintf(buf + n, sizeof buf - n, "%s ", t);
            if (n >= sizeof buf - 16)
                break;
        }
        sp_context ctx;
        sp_context_init(&ctx);
        sp_pointset ps;
        if (read_text(&ctx, buf, &ps) == SP_OK)
            for (int j = 0; j < ps.nlines; j++)
                for (int i = 0; i < ps.lines[j].count; i++)
                    CHECK(ps.lines[j].pts[i].kind != SP_EMIT_FACET ||
                          (ps.lines[j].pts[i].z2 < 0 && isfinite(ps.lines[j].pts[i].tilt)));
        sp_pointset_free(&ps);
    }
}

int main(void)
{
    RUN(both_placements_parse);
    RUN(round_trip_is_exact);
    RUN(errors_name_line_and_field);
    RUN(token_soup_never_crashes);
    return sp_test_summary();
}
