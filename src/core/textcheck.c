/*
 * textcheck.c -- streaming NUL / UTF-8 / YAML-character checks and a
 * bounded file reader (textcheck.h).
 *
 * UTF-8 by the table of RFC 3629 section 4: the lead byte fixes the length
 * and the range of the first continuation byte (E0: A0..BF against
 * overlong forms, ED: 80..9F against surrogates, F0: 90..BF, F4: 80..8F
 * against code points past U+10FFFF); C0, C1 and F5..FF never occur.
 */
#include "core/textcheck.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sp_text_check_init(sp_text_check *t, int flags)
{
    memset(t, 0, sizeof *t);
    if (flags & SP_TEXT_YAML)
        flags |= SP_TEXT_UTF8 | SP_TEXT_NO_NUL;
    t->flags = flags;
    t->line = 1;
    t->col = 1;
}

static int problem(sp_text_check *t, long line, long col, const char *why, unsigned v)
{
    t->bad = 1;
    t->bad_line = line;
    t->bad_col = col;
    snprintf(t->why, sizeof t->why, why, v);
    return 1;
}

static int yaml_printable(unsigned long c)
{
    return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0x7E) || c == 0x85 ||
           (c >= 0xA0 && c <= 0xD7FF) || (c >= 0xE000 && c <= 0xFFFD) ||
           (c >= 0x10000 && c <= 0x10FFFF);
}

/* A complete character c at (line, col). */
static int character(sp_text_check *t, unsigned long c, long line, long col)
{
    if (c == 0 && (t->flags & SP_TEXT_NO_NUL))
        return problem(t, line, col, "NUL byte (not a text file?)", 0);
    if ((t->flags & SP_TEXT_YAML) && !yaml_printable(c))
        return problem(t, line, col,
                       c < 0x100 ? "control character 0x%02X (not allowed in YAML)"
                                 : "character U+%04X (not allowed in YAML)",
                       (unsigned)c);
    if (c == '\n') {
        t->line++;
        t->col = 1;
    } else {
        t->col++;
    }
    return 0;
}

/* Lead byte b: 1 and the sequence's shape set, or 0 if b never leads. */
static int lead(sp_text_check *t, unsigned b)
{
    t->lo = 0x80;
    t->hi = 0xBF;
    if (b >= 0xC2 && b <= 0xDF) {
        t->need = 1;
        t->cp = b & 0x1F;
    } else if (b >= 0xE0 && b <= 0xEF) {
        t->need = 2;
        t->cp = b & 0x0F;
        t->lo = b == 0xE0 ? 0xA0 : 0x80;
        t->hi = b == 0xED ? 0x9F : 0xBF;
    } else if (b >= 0xF0 && b <= 0xF4) {
        t->need = 3;
        t->cp = b & 0x07;
        t->lo = b == 0xF0 ? 0x90 : 0x80;
        t->hi = b == 0xF4 ? 0x8F : 0xBF;
    } else {
        return 0;
    }
    return 1;
}

int sp_text_check_feed(sp_text_check *t, const unsigned char *p, size_t n)
{
    if (t->bad)
        return 1;
    int utf8 = t->flags & SP_TEXT_UTF8;
    for (size_t i = 0; i < n; i++) {
        unsigned b = p[i];
        if (!utf8) {
            if (character(t, b, t->line, t->col))
                return 1;
            continue;
        }
        if (t->need) {
            if (b < t->lo || b > t->hi)
                return problem(t, t->cp_line, t->cp_col,
                               "byte 0x%02X breaks a UTF-8 sequence (not valid UTF-8)", b);
            t->cp = t->cp << 6 | (b & 0x3F);
            t->lo = 0x80;
            t->hi = 0xBF;
            if (--t->need == 0 && character(t, t->cp, t->cp_line, t->cp_col))
                return 1;
            continue;
        }
        if (b < 0x80) {
            if (character(t, b, t->line, t->col))
                return 1;
            continue;
        }
        t->cp_line = t->line;
        t->cp_col = t->col;
        if (!lead(t, b))
            return problem(t, t->line, t->col, "byte 0x%02X is not valid UTF-8", b);
    }
    return 0;
}

int sp_text_check_end(sp_text_check *t)
{
    if (!t->bad && t->need)
        return problem(t, t->cp_line, t->cp_col,
                       "UTF-8 sequence cut short by the end of the file%.0u", 0);
    return t->bad;
}

sp_status sp_text_check_fail(sp_context *ctx, const sp_text_check *t, const char *path,
                             const char *what)
{
    return sp_fail(ctx, SP_ERR_PARSE, "%s:%ld:%ld: %s (a %s must be %s)", path, t->bad_line,
                   t->bad_col, t->why, what,
                   t->flags & SP_TEXT_UTF8 ? "UTF-8 text" : "text");
}

sp_status sp_read_file(sp_context *ctx, const char *path, size_t max_bytes,
                       const char *limit_key, int text_flags, const char *what, char **buf,
                       size_t *len)
{
    *buf = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    sp_text_check tc;
    sp_text_check_init(&tc, text_flags);
    size_t cap = 0, n = 0;
    char *data = NULL;
    sp_status s = SP_OK;
    for (;;) {
        if (n + 65536 + 1 > cap) {
            size_t want = cap ? 2 * cap : 65536 + 1;
            if (want > max_bytes + 65536 + 1)
                want = max_bytes + 65536 + 1;
            char *d = want > cap ? realloc(data, want) : NULL;
            if (!d) {
                s = sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory reading the %s", path, what);
                break;
            }
            data = d;
            cap = want;
        }
        size_t room = cap - 1 - n < 65536 ? cap - 1 - n : 65536;
        errno = 0;
        size_t got = fread(data + n, 1, room, f);
        if (text_flags && sp_text_check_feed(&tc, (unsigned char *)data + n, got)) {
            s = sp_text_check_fail(ctx, &tc, path, what);
            break;
        }
        n += got;
        if (n > max_bytes) {
            s = sp_fail(ctx, SP_ERR_RANGE, "%s: the %s is larger than %g MiB (limit "
                        "%s; raise it with --limit %s=MIB)", path, what,
                        (double)max_bytes / 1048576.0, limit_key, limit_key);
            break;
        }
        if (got < room) {
            if (ferror(f))
                s = sp_fail(ctx, SP_ERR_IO, "%s: read error after %zu bytes: %s", path, n,
                            strerror(errno ? errno : EIO));
            break;
        }
    }
    fclose(f);
    if (!s && text_flags && sp_text_check_end(&tc))
        s = sp_text_check_fail(ctx, &tc, path, what);
    if (s) {
        free(data);
        return s;
    }
    data[n] = '\0';
    *buf = data;
    *len = n;
    return SP_OK;
}
