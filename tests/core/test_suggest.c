/* test_suggest.c -- the did-you-mean helper (core/suggest.h): its edit
 * distance against a plain recursive evaluation of the same definition,
 * and the suggestion rule (alias table first and only where its right side
 * is accepted, then the nearest spelling within the limit). */
#include "harness.h"
#include "core/suggest.h"

#include <ctype.h>

/* The optimal-string-alignment distance by its recursive definition
 * (exponential, fine for short words): an independent evaluation. */
static int fold_c(char c) { return c == '-' || c == ' ' ? '_' : tolower((unsigned char)c); }
static int osa(const char *a, int i, const char *b, int j)
{
    if (i == 0)
        return j;
    if (j == 0)
        return i;
    int best = osa(a, i - 1, b, j) + 1;
    int t = osa(a, i, b, j - 1) + 1;
    best = t < best ? t : best;
    t = osa(a, i - 1, b, j - 1) + (fold_c(a[i - 1]) != fold_c(b[j - 1]));
    best = t < best ? t : best;
    if (i > 1 && j > 1 && fold_c(a[i - 1]) == fold_c(b[j - 2]) &&
        fold_c(a[i - 2]) == fold_c(b[j - 1])) {
        t = osa(a, i - 2, b, j - 2) + 1;
        best = t < best ? t : best;
    }
    return best;
}

TEST(distance_known_values)
{
    CHECK(sp_edit_distance("kitten", "sitting") == 3);
    CHECK(sp_edit_distance("", "abc") == 3);
    CHECK(sp_edit_distance("abc", "") == 3);
    CHECK(sp_edit_distance("ca", "ac") == 1);      /* one swap */
    CHECK(sp_edit_distance("ca", "abc") == 3);     /* OSA, not full Damerau (2) */
    CHECK(sp_edit_distance("Color", "colour") == 1);
    CHECK(sp_edit_distance("volume-depth", "volume_depth") == 0);
    CHECK(sp_edit_distance("same", "same") == 0);
}

TEST(distance_matches_recursive_definition)
{
    unsigned long long seed = 7;
    const char alpha[] = "abcA-_";
    for (int trial = 0; trial < 400; trial++) {
        char a[8], b[8];
        int la = (int)(sp_test_rand(&seed) * 7), lb = (int)(sp_test_rand(&seed) * 7);
        for (int i = 0; i < la; i++)
            a[i] = alpha[(int)(sp_test_rand(&seed) * 6)];
        for (int i = 0; i < lb; i++)
            b[i] = alpha[(int)(sp_test_rand(&seed) * 6)];
        a[la] = b[lb] = '\0';
        int fast = sp_edit_distance(a, b), ref = osa(a, la, b, lb);
        CHECK_MSG(fast == ref, "'%s' '%s': %d vs %d", a, b, fast, ref);
        CHECK(sp_edit_distance(b, a) == fast); /* symmetric */
    }
}

TEST(suggestions)
{
    static const char *const material[] = {"ambient", "diffuse", "specular", "shininess",
                                           "color", NULL};
    static const char *const rotate[] = {"axis", "deg", "about", NULL};
    static const char *const lights[] = {"position", "intensity", NULL};
    const char *s = sp_suggest("colour", material, NULL);
    CHECK(s && !strcmp(s, "color"));
    s = sp_suggest("shinyness", material, NULL);
    CHECK(s && !strcmp(s, "shininess"));
    s = sp_suggest("Diffuse", material, NULL);
    CHECK(s && !strcmp(s, "diffuse"));
    /* far in edit distance, found through the alias table */
    s = sp_suggest("degrees", rotate, NULL);
    CHECK(s && !strcmp(s, "deg"));
    s = sp_suggest("angle", rotate, NULL);
    CHECK(s && !strcmp(s, "deg"));
    /* the table's `centre -> about` applies in rotate only */
    s = sp_suggest("centre", rotate, NULL);
    CHECK(s && !strcmp(s, "about"));
    CHECK(sp_suggest("degrees", lights, NULL) == NULL);
    /* nothing close */
    CHECK(sp_suggest("wibble", material, NULL) == NULL);
    CHECK(sp_suggest("zz", rotate, NULL) == NULL);
    /* prefix relation */
    static const char *const shape[] = {"segments", "sides", NULL};
    s = sp_suggest("segment", shape, NULL);
    CHECK(s && !strcmp(s, "segments"));
    /* a caller's own table goes first */
    static const sp_alias mine[] = {{"wibble", "color"}, {NULL, NULL}};
    s = sp_suggest("wibble", material, mine);
    CHECK(s && !strcmp(s, "color"));
    /* the message form, and no message */
    char buf[64];
    CHECK(!strcmp(sp_did_you_mean("colour", material, NULL, buf, sizeof buf),
                  " (did you mean 'color'?)"));
    CHECK(!strcmp(sp_did_you_mean("wibble", material, NULL, buf, sizeof buf), ""));
    char small[8];
    sp_did_you_mean("colour", material, NULL, small, sizeof small);
    CHECK(strlen(small) == 7);
    CHECK(!strcmp(sp_join_words(rotate, buf, sizeof buf), "axis, deg, about"));
}

TEST(alias_table_is_consistent)
{
    /* every entry suggests a different spelling, and no entry maps a word
     * to itself */
    for (int i = 0; sp_known_aliases[i].wrong; i++)
        CHECK_MSG(strcmp(sp_known_aliases[i].wrong, sp_known_aliases[i].right) != 0, "%s",
                  sp_known_aliases[i].wrong);
}

int main(void)
{
    RUN(distance_known_values);
    RUN(distance_matches_recursive_definition);
    RUN(suggestions);
    RUN(alias_table_is_consistent);
    return sp_test_summary();
}
