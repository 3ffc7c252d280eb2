/*
 * suggest.c -- "did you mean ...?": edit distance plus a table of known
 * other names (suggest.h has the rule).
 *
 * The distance is the optimal-string-alignment variant of Damerau-
 * Levenshtein (each insertion, deletion, substitution or swap of two
 * neighbours costs 1; a substring is not edited twice), by the usual
 * dynamic programme over three rows, O(|a| |b|) time.  Words here are keys
 * and values of a few dozen characters, so words longer than 63 characters
 * are compared by their first 63 only.
 */
#include "core/suggest.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

/* Other names for the accepted spellings: keys and values of scene files
 * (docs/scene.md) and the spellings earlier versions accepted.  Sorted by
 * the section they belong to; `right` must be the one accepted spelling. */
const sp_alias sp_known_aliases[] = {
    /* model: shapes and their parameters */
    {"type", "shape"},
    {"kind", "shape"},
    {"square_plate", "square"},
    {"revolution", "revolve"},
    {"surface_of_revolution", "revolve"},
    {"lathe", "revolve"},
    {"inline", "mesh"},
    {"ball", "sphere"},
    {"donut", "torus"},
    {"doughnut", "torus"},
    {"cuboid", "box"},
    {"major_radius", "major"},
    {"minor_radius", "minor"},
    {"tube_radius", "minor"},
    {"ring_radius", "major"},
    {"r", "radius"},
    {"file", "model"},
    {"path", "model"},
    /* transform steps */
    {"degrees", "deg"},
    {"angle", "deg"},
    {"angle_deg", "deg"},
    {"rotation", "rotate"},
    {"rotate_deg", "rotate"},
    {"translation", "translate"},
    {"move", "translate"},
    {"offset", "translate"},
    {"scaling", "scale"},
    {"center", "about"},
    {"centre", "about"},
    {"pivot", "about"},
    {"origin", "about"},
    /* objects */
    {"animation", "animate"},
    {"anim", "animate"},
    {"mesh", "model"},
    {"shape", "model"},
    {"placement", "transform"},
    {"transforms", "transform"},
    {"repr", "representation"},
    {"colour", "color"},
    {"rgb", "color"},
    {"centre", "center"},
    {"size", "size_mm"},
    {"scale", "size_mm"},
    {"up_axis", "up"},
    /* representation values */
    {"point", "points"},
    {"point_cloud", "points"},
    {"pointcloud", "points"},
    {"cloud", "points"},
    {"wire", "wireframe"},
    {"edges", "wireframe"},
    /* up values */
    {"+x", "x"},
    {"+y", "y"},
    {"+z", "z"},
    /* materials */
    {"ka", "ambient"},
    {"kd", "diffuse"},
    {"ks", "specular"},
    {"exponent", "shininess"},
    {"specular_exponent", "shininess"},
    {"shine", "shininess"},
    /* lights */
    {"sun", "directional"},
    {"distant", "directional"},
    {"omni", "point"},
    {"dir", "direction"},
    {"pos", "position"},
    {"level", "ambient"},
    {"strength", "intensity"},
    {"power", "intensity"},
    /* the scene's top level */
    {"light", "lights"},
    {"object", "objects"},
    {"models", "objects"},
    {"camera", "view"},
    {"preview", "view"},
    {"anim", "animation"},
    {"frame_count", "frames"},
    {"nframes", "frames"},
    {"n_frames", "frames"},
    {"num_frames", "frames"},
    {NULL, NULL}};

#define WORD_MAX 64

/* The character as compared: lower case, '-' and ' ' as '_'. */
static int fold(int c)
{
    if (c == '-' || c == ' ')
        return '_';
    return tolower((unsigned char)c);
}

static int min3(int a, int b, int c)
{
    int m = a < b ? a : b;
    return m < c ? m : c;
}

int sp_edit_distance(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > WORD_MAX - 1)
        la = WORD_MAX - 1;
    if (lb > WORD_MAX - 1)
        lb = WORD_MAX - 1;
    /* rows i-2, i-1 and i of the table d[i][j] = distance(a[0..i), b[0..j)) */
    int r2[WORD_MAX], r1[WORD_MAX], r0[WORD_MAX];
    for (int j = 0; j <= lb; j++)
        r1[j] = j;
    for (int i = 1; i <= la; i++) {
        r0[0] = i;
        for (int j = 1; j <= lb; j++) {
            int same = fold(a[i - 1]) == fold(b[j - 1]);
            r0[j] = min3(r1[j] + 1, r0[j - 1] + 1, r1[j - 1] + !same);
            if (i > 1 && j > 1 && fold(a[i - 1]) == fold(b[j - 2]) &&
                fold(a[i - 2]) == fold(b[j - 1]) && r2[j - 2] + 1 < r0[j])
                r0[j] = r2[j - 2] + 1; /* a swap of neighbours */
        }
        memcpy(r2, r1, sizeof r1);
        memcpy(r1, r0, sizeof r0);
    }
    return r1[lb];
}

static int is_known(const char *w, const char *const *known)
{
    for (int i = 0; known[i]; i++)
        if (!strcmp(w, known[i]))
            return 1;
    return 0;
}

static const char *from_table(const char *word, const char *const *known,
                              const sp_alias *t)
{
    for (int i = 0; t && t[i].wrong; i++)
        if (!strcmp(word, t[i].wrong) && is_known(t[i].right, known))
            return t[i].right;
    return NULL;
}

/* One is a prefix of the other (compared folded), the shorter >= 3 long. */
static int prefix_related(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), n = la < lb ? la : lb;
    if (n < 3)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (fold(a[i]) != fold(b[i]))
            return 0;
    return 1;
}

const char *sp_suggest(const char *word, const char *const *known,
                       const sp_alias *aliases)
{
    if (!word || !known)
        return NULL;
    const char *t = from_table(word, known, aliases);
    if (!t)
        t = from_table(word, known, sp_known_aliases);
    if (t)
        return t;
    int limit = ((int)strlen(word) + 2) / 3, best = -1;
    if (limit < 1)
        limit = 1;
    const char *pick = NULL;
    for (int i = 0; known[i]; i++) {
        int dist = sp_edit_distance(word, known[i]);
        int close = dist <= limit || prefix_related(word, known[i]);
        if (close && (best < 0 || dist < best)) {
            best = dist;
            pick = known[i];
        }
    }
    return pick;
}

const char *sp_did_you_mean(const char *word, const char *const *known,
                            const sp_alias *aliases, char *buf, size_t size)
{
    const char *s = sp_suggest(word, known, aliases);
    if (size == 0)
        return buf;
    if (s)
        snprintf(buf, size, " (did you mean '%s'?)", s);
    else
        buf[0] = '\0';
    return buf;
}

const char *sp_join_words(const char *const *words, char *buf, size_t size)
{
    if (size == 0)
        return buf;
    buf[0] = '\0';
    for (int i = 0; words && words[i]; i++) {
        size_t used = strlen(buf);
        snprintf(buf + used, size - used, "%s%s", i ? ", " : "", words[i]);
    }
    return buf;
}
