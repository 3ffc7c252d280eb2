/*
 * yaml.h -- internal helpers over libfyaml: load a YAML/JSON file with
 * errors as file:line:column, locate a node, read typed scalars.
 * Lines and columns are 1-based in every message.
 */
#ifndef SP_CORE_YAML_H
#define SP_CORE_YAML_H

#include "scanplane.h"
#include <libfyaml.h>

/* Parse `path` (docs/robustness.md): bytes bounded by yaml_file_mb and held
 * to YAML's characters, a probe parse in the guarded worker, then the parse
 * here.  Errors: "path:line:col: reason"; an empty file, aliases, tags and
 * non-scalar keys are errors too.  *doc is owned by the caller:
 * fy_document_destroy().  The only way to parse a file with libfyaml. */
sp_status sp_yaml_load(sp_context *ctx, const char *path,
                       struct fy_document **doc);

/* The value under scalar key `key` of a mapping (NULL if absent or map is
 * not a mapping).  Use it instead of fy_node_mapping_lookup_by_string,
 * which parses the key text as YAML. */
struct fy_node *sp_yaml_lookup(struct fy_node *map, const char *key);

/* 1-based line and column where node n starts (0, 0 if unknown). */
void sp_yaml_where(struct fy_node *n, int *line, int *col);

/* Fail with "path:line:col: <formatted message>" at node n. */
sp_status sp_yaml_fail(sp_context *ctx, sp_status s, const char *path,
                       struct fy_node *n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Copy a scalar's text into buf (NUL-terminated); SP_ERR_PARSE naming
 * `what` when n is not a scalar or does not fit. */
sp_status sp_yaml_text(sp_context *ctx, const char *path, struct fy_node *n,
                       const char *what, char *buf, size_t size);
/* A plain (unquoted) scalar: numbers and booleans must be written without
 * quotes, so `samples: "1024"` is a type error ("'samples' must be an
 * integer, not the quoted string ...").  `type` names what is expected. */
sp_status sp_yaml_plain(sp_context *ctx, const char *path, struct fy_node *n,
                        const char *what, const char *type);
/* A finite number (plain). */
sp_status sp_yaml_double(sp_context *ctx, const char *path, struct fy_node *n,
                         const char *what, double *out);
/* An integer in [lo, hi] (plain). */
sp_status sp_yaml_int(sp_context *ctx, const char *path, struct fy_node *n,
                      const char *what, long lo, long hi, long *out);
/* A sequence of exactly `count` finite numbers. */
sp_status sp_yaml_doubles(sp_context *ctx, const char *path, struct fy_node *n,
                          const char *what, int count, double *out);

/*
 * Every key of `map` must be one of `allowed` (NULL-terminated); `what`
 * names the mapping in the message ("a material").  An unknown key is
 * SP_ERR_PARSE at the key: "path:line:col: unknown key 'colour' in a
 * material (did you mean 'color'?; expected one of: ambient, ...)", the
 * suggestion from sp_suggest (core/suggest.h) with sp_known_aliases.
 * A key that is not a scalar is reported as such.
 */
sp_status sp_yaml_check_keys(sp_context *ctx, const char *path,
                             struct fy_node *map, const char *what,
                             const char *const *allowed);

/*
 * The error for a value that is not one of `allowed`: "path:line:col:
 * unknown <what> 'cubee' (did you mean 'cube'?; one of: cube, box, ...)".
 * Returns SP_ERR_PARSE.
 */
sp_status sp_yaml_unknown_value(sp_context *ctx, const char *path,
                                struct fy_node *n, const char *what,
                                const char *value, const char *const *allowed);

/* The text of scalar n: NULL when n is not a scalar; else a pointer to it
 * (libfyaml's, valid with the document, or buf) and its length in *len.
 * A single-quoted scalar with '' escapes is unescaped here into buf (NUL-
 * terminated; NULL when it does not fit in size bytes): libfyaml 0.7.12
 * leaks a buffer of its atom iterator when it formats one
 * (docs/robustness.md).  Every scalar's text is read through this. */
const char *sp_yaml_scalar(struct fy_node *n, char *buf, size_t size, size_t *len);

/* The key text of a mapping pair ("" if not a scalar). */
const char *sp_yaml_key(struct fy_node_pair *p, char *buf, size_t size);

/* Parse a number from text strictly (whole string, finite). 0 on failure. */
int sp_parse_double(const char *s, double *out);
int sp_parse_long(const char *s, long *out);

/* Apply every key of a `display:` mapping node to *d (sp_display_set), with
 * errors located at the offending node. */
sp_status sp_display_from_yaml(sp_context *ctx, sp_display *d,
                               struct fy_node *map, const char *path);

#endif
