/*
 * lineread.c -- bounded line reading for our own text readers (point
 * files): a line longer than the limit, a NUL byte and a read error are
 * errors, never an end of file, and memory stays within the line limit
 * whatever the stream (/dev/zero stops at its first byte).
 */
#include "io/io_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

void sp_lines_init(sp_lines *r, FILE *f, size_t max_line)
{
    memset(r, 0, sizeof *r);
    r->f = f;
    r->max = max_line;
}

void sp_lines_free(sp_lines *r)
{
    free(r->line);
    free(r->buf);
    r->line = NULL;
    r->buf = NULL;
}

/* Append n bytes of the current line. */
static int append(sp_lines *r, const unsigned char *p, size_t n)
{
    if (r->len + n > r->max) {
        r->why = SP_LINES_TOO_LONG;
        return -1;
    }
    if (r->len + n + 1 > r->cap) {
        size_t cap = r->cap ? r->cap : 256;
        while (cap < r->len + n + 1)
            cap *= 2;
        char *l = realloc(r->line, cap);
        if (!l) {
            r->why = SP_LINES_NOMEM; /* (the caller counts the line) */
            return -1;
        }
        r->line = l;
        r->cap = cap;
    }
    memcpy(r->line + r->len, p, n);
    r->len += n;
    r->line[r->len] = '\0';
    return 0;
}

int sp_lines_next(sp_lines *r)
{
    if (!r->buf && !(r->buf = malloc(SP_LINES_CHUNK))) {
        r->number++;
        r->why = SP_LINES_NOMEM;
        return -1;
    }
    r->len = 0;
    if (r->line)
        r->line[0] = '\0';
    int any = 0;
    for (;;) {
        if (r->at == r->end) {
            errno = 0;
            r->end = fread(r->buf, 1, SP_LINES_CHUNK, r->f);
            r->at = 0;
            if (r->end == 0) {
                if (ferror(r->f)) {
                    r->number++;
                    r->err = errno ? errno : EIO;
                    r->why = SP_LINES_READ_ERROR;
                    return -1;
                }
                if (!any)
                    return 0;
                r->number++;
                return append(r, (const unsigned char *)"", 0) ? -1 : 1;
            }
        }
        any = 1;
        const unsigned char *p = r->buf + r->at;
        size_t n = r->end - r->at;
        const unsigned char *nl = memchr(p, '\n', n);
        size_t take = nl ? (size_t)(nl - p) + 1 : n;
        if (memchr(p, '\0', take)) {
            r->number++;
            r->why = SP_LINES_NUL;
            return -1;
        }
        if (append(r, p, take)) {
            r->number++;
            return -1;
        }
        r->at += take;
        if (nl) {
            r->number++;
            return 1;
        }
    }
}
