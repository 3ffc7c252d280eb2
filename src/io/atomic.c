/*
 * atomic.c -- all-or-nothing file writing: write "<path>.tmp.XXXXXX" in the
 * same directory, then rename it over <path> (atomic on POSIX file systems)
 * only when every byte reached the file; on failure the temp file is
 * removed, so no half-written file ever carries the final name.
 */
#include "scanplane.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

sp_status sp_atomic_open(sp_context *ctx, sp_atomic_file *a, const char *path)
{
    memset(a, 0, sizeof *a);
    if (!path || !*path)
        return sp_fail(ctx, SP_ERR_INVALID, "empty output path");
    if (strlen(path) + 12 >= sizeof a->tmp)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: output path too long", path);
    snprintf(a->path, sizeof a->path, "%s", path);
    snprintf(a->tmp, sizeof a->tmp, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(a->tmp);
    if (fd < 0) {
        sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot create: %s", path,
                              strerror(errno));
        a->tmp[0] = '\0';
        return s;
    }
    /* mkstemp makes the file 0600; an output file should be ordinary. */
    (void)fchmod(fd, 0644);
    a->f = fdopen(fd, "wb");
    if (!a->f) {
        sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot open: %s", path,
                              strerror(errno));
        close(fd);
        remove(a->tmp);
        a->tmp[0] = '\0';
        return s;
    }
    return SP_OK;
}

sp_status sp_atomic_close(sp_context *ctx, sp_atomic_file *a, int commit)
{
    sp_status s = SP_OK;
    if (!a->f) {
        if (a->tmp[0])
            remove(a->tmp);
        a->tmp[0] = '\0';
        return commit ? sp_fail(ctx, SP_ERR_IO, "%s: file was not open", a->path) : SP_OK;
    }
    int bad = fflush(a->f) != 0 || ferror(a->f);
    int err = errno;
    if (fclose(a->f) != 0 && !bad) {
        bad = 1;
        err = errno;
    }
    a->f = NULL;
    if (commit && bad)
        s = sp_fail(ctx, SP_ERR_IO, "%s: write failed: %s", a->path, strerror(err));
    if (commit && !bad && rename(a->tmp, a->path) != 0)
        s = sp_fail(ctx, SP_ERR_IO, "%s: cannot rename into place: %s", a->path,
                    strerror(errno));
    if (!commit || s)
        remove(a->tmp);
    a->tmp[0] = '\0';
    return s;
}
