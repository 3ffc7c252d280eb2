/*
 * test_hiro_knots.c -- knotted amplitudes in point files: `knots N a0 ...
 * aN-1` after field 5 or after the regions; exact write/read round trips
 * (mixed with constant, linear and facet points); the strict (seed) format
 * refuses knots; every malformed case names file, line and field; `linear`
 * is untouched.  (The engine's interpolation: tests/fringe/test_fringe_knots.c.)
 */
#include "harness.h"
#include "scanplane.h"

static sp_status read_text(sp_context *ctx, const char *text, sp_pointset *ps)
{
    sp_test_write("io_knots.hiro", text);
    return sp_hiro_read(ctx, "io_knots.hiro", ps);
}

TEST(knots_parse_in_both_places)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    CHECK(read_text(&ctx,
                    "0 -0.5 -30 0.1 1 knots 3 0.25 1e-3 -2   # no region count\n"
                    "1 0.5 -31 0 0.5 2 -10 -1 1 10 knots 2 0.5 4\n"
                    "2 1.5 -32 0 2 linear 0.5\n"
                    "3 2.5 -33 0 1\n",
                    &ps) == SP_OK);
    CHECK(ps.nlines == 1 && ps.lines[0].count == 4);
    if (ps.nlines != 1 || ps.lines[0].count != 4)
        return;
    const sp_emitter *e = ps.lines[0].pts;
    CHECK(e[0].amp.kind == SP_AMP_KNOTS && e[0].amp.nknots == 3 && e[0].nregions == -1);
    CHECK(e[0].amp.knots[0] == 0.25 && e[0].amp.knots[1] == 1e-3 && e[0].amp.knots[2] == -2);
    CHECK(e[0].amplitude == 1); /* kept, not used by the engine */
    CHECK(e[1].amp.kind == SP_AMP_KNOTS && e[1].amp.nknots == 2 && e[1].nregions == 2 &&
          e[1].regions[1].start == 1 && e[1].amp.knots[1] == 4);
    CHECK(e[2].amp.kind == SP_AMP_LINEAR && e[2].amp.a_end == 0.5);
    CHECK(e[3].amp.kind == SP_AMP_CONSTANT);
    /* The knots live in the line's arena, not in the reader's scratch. */
    CHECK(e[0].amp.knots != e[1].amp.knots);
    sp_pointset_free(&ps);
}

static int same_emitter(const sp_emitter *a, const sp_emitter *b)
{
    int same = a->x == b->x && a->z == b->z && a->phase == b->phase &&
               a->amplitude == b->amplitude && a->amp.kind == b->amp.kind &&
               a->nregions == b->nregions && a->kind == b->kind;
    for (int k = 0; same && k < a->nregions; k++)
        same = a->regions[k].start == b->regions[k].start &&
               a->regions[k].end == b->regions[k].end;
    if (same && a->amp.kind == SP_AMP_LINEAR)
        same = a->amp.a_end == b->amp.a_end;
    if (same && a->amp.kind == SP_AMP_KNOTS) {
        same = a->amp.nknots == b->amp.nknots;
        for (int k = 0; same && k < a->amp.nknots; k++)
            same = a->amp.knots[k] == b->amp.knots[k];
    }
    if (same && a->kind == SP_EMIT_FACET)
        same = a->x2 == b->x2 && a->z2 == b->z2 && a->tilt == b->tilt;
    return same;
}

TEST(round_trip_is_exact)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps, back;
    sp_pointset_init(&ps, 4);
    unsigned long long rng = 11;
    double knots[40];
    for (int j = 0; j < 4; j += 3)
        for (int i = 0; i < 24; i++) {
            sp_emitter e = sp_emitter_make(-5 + 10 * sp_test_rand(&rng),
                                           -1 - 50 * sp_test_rand(&rng), sp_test_rand(&rng),
                                           6 * sp_test_rand(&rng));
            sp_extent reg[2] = {{-3 + sp_test_rand(&rng), 0.1}, {0.2, 4 * sp_test_rand(&rng) + 0.3}};
            if (i % 3 == 0) {
                e.nregions = 2;
                e.regions = reg;
            }
            if (i % 4 == 1) {
                e.amp.kind = SP_AMP_LINEAR;
                e.amp.a_end = sp_test_rand(&rng) / 3;
            } else if (i % 4 == 2) {
                e.kind = SP_EMIT_FACET;
                e.x2 = e.x + 1e-3;
                e.z2 = e.z - 1e-3;
            } else if (i % 4 == 3) {
                e.amp.kind = SP_AMP_KNOTS;
                e.amp.nknots = 2 + i % 37;
                for (int k = 0; k < e.amp.nknots; k++)
                    knots[k] = (sp_test_rand(&rng) - 0.2) / 7; /* not short decimals */
                e.amp.knots = knots;
            }
            CHECK(sp_pointset_add(&ps, j, &e) == SP_OK);
        }
    CHECK(sp_hiro_write(&ctx, "io_knots_rt.hiro", &ps, 0) == SP_OK);
    CHECK(sp_hiro_read(&ctx, "io_knots_rt.hiro", &back) == SP_OK);
    CHECK(back.nlines == ps.nlines);
    int same = back.nlines == ps.nlines;
    for (int j = 0; same && j < ps.nlines; j++) {
        same = back.lines[j].count == ps.lines[j].count;
        for (int i = 0; same && i < ps.lines[j].count; i++)
            same = same_emitter(&ps.lines[j].pts[i], &back.lines[j].pts[i]);
    }
    CHECK_MSG(same, "the file read back differs from what was written");
    char *text = sp_test_slurp("io_knots_rt.hiro");
    CHECK(text && strstr(text, " knots 5 "));
    free(text);
    sp_pointset_free(&back);
    sp_pointset_free(&ps);
}

TEST(strict_format_refuses_knots)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_pointset ps;
    sp_pointset_init(&ps, 1);
    const double k[3] = {1, 2, 3};
    sp_emitter e = sp_emitter_make(0, -10, 1, 0);
    e.amp.kind = SP_AMP_KNOTS;
    e.amp.nknots = 3;
    e.amp.knots = k;
    CHECK(sp_pointset_add(&ps, 0, &e) == SP_OK);
    remove("io_knots_strict.hiro");
    CHECK(sp_hiro_write(&ctx, "io_knots_strict.hiro", &ps, 1) == SP_ERR_INVALID);
    CHECK(strstr(ctx.error, "knot") && strstr(ctx.error, "non-strict"));
    FILE *f = fopen("io_knots_strict.hiro", "r");
    CHECK(!f); /* nothing half-written */
    if (f)
        fclose(f);
    CHECK(sp_hiro_write(&ctx, "io_knots_strict.hiro", &ps, 0) == SP_OK);
    sp_pointset_free(&ps);
}

/* Each bad line, the field its error must name, and a word of the reason. */
TEST(malformed_knots_name_line_and_field)
{
    static const struct {
        const char *text, *where, *word;
    } cases[] = {
        {"0 1 -5 0 1 knots\n", "io_knots.hiro:1: field 7 (knot count)", "missing"},
        {"0 1 -5 0 1 knots 1 0.5\n", "io_knots.hiro:1: field 7 (knot count)", "[2,"},
        {"0 1 -5 0 1 knots two 1 2\n", "io_knots.hiro:1: field 7 (knot count)", "'two'"},
        {"0 1 -5 0 1 knots 2.5 1 2\n", "io_knots.hiro:1: field 7 (knot count)", "integer"},
        {"# c\n0 1 -5 0 1 knots 3 1 2\n", "io_knots.hiro:2: field 10 (knot 2)", "3 knots"},
        {"0 1 -5 0 1 1 -1 1 knots 2 1 x\n", "io_knots.hiro:1: field 12 (knot 1)", "'x'"},
        {"0 1 -5 0 1 knots 2 1 inf\n", "io_knots.hiro:1: field 9 (knot 1)", "finite"},
        {"0 1 -5 0 1 knots 2 1 2 3\n", "io_knots.hiro:1: field 10 (amplitude function)",
         "'3'"},
        {"0 1 -5 0 1 knots 2 1 2 facet 1.1 -5\n", "io_knots.hiro:1: field 10 (facet)",
         "constant"},
        {"0 1 -5 0 1 knots 2 1 2 linear 3\n", "io_knots.hiro:1: field 10 (amplitude function)",
         "'linear'"},
        {"0 1 -5 0 1 linear 3 knots 2 1 2\n", "io_knots.hiro:1: field 8", "extra"},
        {"0 1 -5 0 1 knot 2 1 2\n", "io_knots.hiro:1: field 6", "did you mean 'knots'"},
        {"0 1 -5 0 1 1 -1 1 knts 2 1 2\n", "io_knots.hiro:1: field 9",
         "did you mean 'knots'"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        sp_context ctx;
        sp_context_init(&ctx);
        sp_pointset ps;
        sp_status s = read_text(&ctx, cases[c].text, &ps);
        CHECK_MSG(s == SP_ERR_PARSE, "case %zu: status %d", c, (int)s);
        CHECK_MSG(strstr(ctx.error, cases[c].where) && strstr(ctx.error, cases[c].word),
                  "case %zu: '%s' (want '%s' ... '%s')", c, ctx.error, cases[c].where,
                  cases[c].word);
        sp_pointset_free(&ps);
    }
}

int main(void)
{
    RUN(knots_parse_in_both_places);
    RUN(round_trip_is_exact);
    RUN(strict_format_refuses_knots);
    RUN(malformed_knots_name_line_and_field);
    return sp_test_summary();
}
