/*
 * textcheck.h -- what can be checked about untrusted bytes before a parser
 * sees them: NUL bytes, UTF-8 validity (RFC 3629: no overlong forms, no
 * surrogates, nothing past U+10FFFF) and, for YAML, the characters YAML 1.2
 * allows (c-printable: TAB, LF, CR, U+0020..U+007E, U+0085, U+00A0..U+D7FF,
 * U+E000..U+FFFD, U+10000..U+10FFFF).  Streaming: feed the bytes in any
 * pieces; the first problem is kept with its 1-based line and column
 * (columns count characters).  And a bounded whole-file reader.
 */
#ifndef SP_CORE_TEXTCHECK_H
#define SP_CORE_TEXTCHECK_H

#include "scanplane.h"

enum {
    SP_TEXT_NO_NUL = 1,   /* a NUL byte is a problem                      */
    SP_TEXT_UTF8 = 2,     /* invalid UTF-8 is a problem                   */
    SP_TEXT_YAML = 4      /* a character YAML does not allow is a problem
                             (implies the two above)                     */
};

typedef struct sp_text_check {
    int flags;
    long line, col;        /* position of the next character            */
    int need;              /* continuation bytes still expected          */
    unsigned lo, hi;       /* allowed range of the next continuation     */
    unsigned long cp;      /* the code point being decoded               */
    long cp_line, cp_col;  /* where it started                           */
    int bad;               /* 1 once a problem was found                 */
    long bad_line, bad_col;
    char why[96];          /* the problem, e.g. "byte 0x89 is not valid UTF-8" */
} sp_text_check;

void sp_text_check_init(sp_text_check *t, int flags);
/* Feed n more bytes; returns 0 while no problem has been found. */
int sp_text_check_feed(sp_text_check *t, const unsigned char *p, size_t n);
/* End of input: a sequence cut short is a problem.  0 if all was fine. */
int sp_text_check_end(sp_text_check *t);
/* "path:line:col: <why> (<what> must be UTF-8 text)" into ctx->error. */
sp_status sp_text_check_fail(sp_context *ctx, const sp_text_check *t, const char *path,
                             const char *what);

/*
 * Read a whole file into a malloc'd buffer (NUL-terminated; *len excludes
 * the terminator).  More than max_bytes is an error naming the limit key;
 * a read error is an error, never an end of file.  With SP_TEXT_* flags
 * the bytes are checked while reading, so that /dev/zero or a binary file
 * stops at its first bad byte: the message names file:line:col.
 * "what" names the file's role in messages ("scene file").
 */
sp_status sp_read_file(sp_context *ctx, const char *path, size_t max_bytes,
                       const char *limit_key, int text_flags, const char *what,
                       char **buf, size_t *len);

#endif
