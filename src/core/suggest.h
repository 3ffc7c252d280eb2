/*
 * suggest.h -- "did you mean ...?" for near-miss spellings of keys, values
 * and options.  The project accepts one spelling for every key and value an
 * issue names (COMMON.md); anything else is an error, and this helper finds
 * the spelling to suggest in it.
 *
 * A suggestion for an unknown `word` among the spellings `known` (the ones
 * accepted where the word was found) is, in order:
 *   1. an entry of the known-alias table (sp_known_aliases below, or the
 *      caller's own table) whose `wrong` equals the word and whose `right`
 *      is one of `known`: other names people use for the same thing
 *      (`degrees` for `deg`, `major_radius` for `major`), which edit
 *      distance alone would not find.  An entry whose right side is not
 *      accepted here is skipped, so one table serves every context;
 *   2. else the known spelling at the smallest edit distance (optimal
 *      string alignment: insertions, deletions, substitutions and
 *      transpositions of neighbours, each 1; letters compared without case;
 *      '-', '_' and ' ' count as the same character), when that distance is
 *      at most max(1, (strlen(word) + 2) / 3) (one slip in three letters),
 *      or when one of the two is a prefix of the other and the shorter has
 *      at least 3 characters (`segment` -> `segments`); ties go to the
 *      spelling listed first;
 *   3. else none.
 *
 * Usage in a key parser:
 *     char hint[160];
 *     sp_did_you_mean(key, allowed, NULL, hint, sizeof hint);
 *     return sp_fail(ctx, SP_ERR_PARSE, "unknown key '%s'%s", key, hint);
 * which reads "unknown key 'colour' (did you mean 'color'?)".
 * sp_yaml_check_keys (core/yaml.h) does this for every key of a mapping.
 */
#ifndef SP_CORE_SUGGEST_H
#define SP_CORE_SUGGEST_H

#include <stddef.h>

typedef struct sp_alias {
    const char *wrong; /* a spelling that is not accepted            */
    const char *right; /* the accepted spelling to suggest instead   */
} sp_alias;

/* Project-wide table of other names for accepted keys and values,
 * terminated by {NULL, NULL}.  Add an entry when a key or value gets a
 * common synonym that is far from it in edit distance. */
extern const sp_alias sp_known_aliases[];

/* Edit distance of a and b as defined above (case-, '-'/'_'-insensitive). */
int sp_edit_distance(const char *a, const char *b);

/*
 * The spelling to suggest for `word`: one of `known` (NULL-terminated), or
 * NULL when nothing is close.  `aliases`: a table like sp_known_aliases
 * searched before it (NULL: only sp_known_aliases).
 */
const char *sp_suggest(const char *word, const char *const *known,
                       const sp_alias *aliases);

/*
 * Writes " (did you mean 'X'?)" into buf when sp_suggest finds X, else ""
 * (always NUL-terminated, truncated to size).  Returns buf.
 */
const char *sp_did_you_mean(const char *word, const char *const *known,
                            const sp_alias *aliases, char *buf, size_t size);

/* "a, b, c": the NULL-terminated list joined into buf (truncated to size,
 * always NUL-terminated).  Returns buf. */
const char *sp_join_words(const char *const *words, char *buf, size_t size);

#endif
