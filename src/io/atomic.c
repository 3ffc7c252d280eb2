/*
 * atomic.c -- all-or-nothing outputs (docs/robustness.md "Outputs").
 *
 * One file: it is written to an unnamed temporary file in the target's
 * folder (open(dir, O_TMPFILE)), so a run killed at any moment leaves
 * nothing behind; at commit the data are flushed and fsync'ed, the file
 * gets a temporary name in the folder (linkat of /proc/self/fd/N), that
 * name is renamed over the target (atomic on POSIX file systems), and the
 * folder is fsync'ed so that the rename itself is durable.  Where O_TMPFILE
 * is not available (some network file systems) the temporary file is named
 * "<path>.tmp.<pid>.XXXXXX" from the start; temporaries of such names left
 * by processes that no longer run are removed when the next run writes
 * into the folder.
 *
 * Several files (a fringe, its sidecar, a frame's preview...): between
 * sp_commit_begin and sp_commit_end every committed file is kept open and
 * unnamed (past 256 files, named with a temporary name and closed), and at
 * the end either all get their names (first all are linked to temporary
 * names, then all renamed) or none does.
 */
#define _GNU_SOURCE /* O_TMPFILE, linkat */
#include "scanplane.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define KEEP_OPEN 256

#define MAX_DEPTH 32

struct sp_commit {
    int depth;             /* nesting of begin/end pairs                   */
    int mark[MAX_DEPTH];   /* files held when each open level began        */
    int failed;            /* a file could not be held: nothing will appear */
    int n, cap;
    sp_atomic_file *files;
};

/* The folder part of path ("." when none), into dir. */
static void folder_of(const char *path, char *dir, size_t n)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, n, ".");
    else if (slash == path)
        snprintf(dir, n, "/");
    else
        snprintf(dir, n, "%.*s", (int)(slash - path), path);
}

/* Remove "<base>.tmp.<pid>.*" in dir whose process has ended (the named
 * fallback's leftovers after a kill). */
static void sweep_stale(const char *dir, const char *base)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    size_t bl = strlen(base);
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *nm = e->d_name;
        if (strncmp(nm, base, bl) || strncmp(nm + bl, ".tmp.", 5))
            continue;
        char *end;
        long pid = strtol(nm + bl + 5, &end, 10);
        if (end == nm + bl + 5 || *end != '.' || pid <= 0 || pid == (long)getpid())
            continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
            continue; /* still running (or not ours to judge) */
        char full[8192];
        snprintf(full, sizeof full, "%s/%s", dir, nm);
        unlink(full);
    }
    closedir(d);
}

sp_status sp_atomic_open(sp_context *ctx, sp_atomic_file *a, const char *path)
{
    memset(a, 0, sizeof *a);
    a->fd = -1;
    if (!path || !*path)
        return sp_fail(ctx, SP_ERR_INVALID, "empty output path");
    if (strlen(path) + 32 >= sizeof a->tmp)
        return sp_fail(ctx, SP_ERR_INVALID, "%s: output path too long", path);
    snprintf(a->path, sizeof a->path, "%s", path);
    char dir[4096];
    folder_of(path, dir, sizeof dir);
    int fd = open(dir, O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
    if (fd >= 0) {
        a->unnamed = 1;
    } else if (errno == ENOENT || errno == ENOTDIR || errno == EACCES || errno == EROFS) {
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
    } else { /* no O_TMPFILE here: a named temporary */
        const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
        sweep_stale(dir, base);
        snprintf(a->tmp, sizeof a->tmp, "%.4000s.tmp.%ld.XXXXXX", path, (long)getpid());
        fd = mkstemp(a->tmp);
        if (fd < 0) {
            sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot create: %s", path,
                                  strerror(errno));
            a->tmp[0] = '\0';
            return s;
        }
        /* mkstemp makes the file 0600; an output file should be ordinary. */
        (void)fchmod(fd, 0644);
    }
    a->fd = fd;
    a->f = fdopen(fd, "wb");
    if (!a->f) {
        sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
        close(fd);
        if (a->tmp[0])
            remove(a->tmp);
        a->tmp[0] = '\0';
        a->fd = -1;
        return s;
    }
    return SP_OK;
}

/* Close and forget a file that will not be published. */
static void discard(sp_atomic_file *a)
{
    if (a->f)
        fclose(a->f);
    if (a->tmp[0])
        remove(a->tmp);
    a->f = NULL;
    a->fd = -1;
    a->tmp[0] = '\0';
}

/* Give an unnamed file a temporary name in its folder. */
static int link_named(sp_atomic_file *a)
{
    if (!a->unnamed)
        return 0;
    char proc[64];
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", a->fd);
    for (int attempt = 0; attempt < 100; attempt++) {
        /* unique in this process: the descriptor is ours until closed */
        if (snprintf(a->tmp, sizeof a->tmp, "%.4000s.tmp.%ld.%d_%d", a->path, (long)getpid(),
                     a->fd, attempt) >= (int)sizeof a->tmp)
            break; /* cannot happen: sp_atomic_open limits the length */
        if (linkat(AT_FDCWD, proc, AT_FDCWD, a->tmp, AT_SYMLINK_FOLLOW) == 0) {
            a->unnamed = 0;
            return 0;
        }
        if (errno != EEXIST)
            break;
    }
    int err = errno;
    a->tmp[0] = '\0';
    errno = err;
    return -1;
}

static void sync_folder(const char *path)
{
    char dir[4096];
    folder_of(path, dir, sizeof dir);
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd); /* best effort: some file systems refuse it */
        close(fd);
    }
}

/* Name the file (link + rename) and close it. */
static sp_status publish(sp_context *ctx, sp_atomic_file *a)
{
    if (link_named(a)) {
        sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot name the written file: %s",
                              a->path, strerror(errno));
        discard(a);
        return s;
    }
    if (rename(a->tmp, a->path) != 0) {
        sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot rename into place: %s", a->path,
                              strerror(errno));
        discard(a);
        return s;
    }
    a->tmp[0] = '\0';
    fclose(a->f);
    a->f = NULL;
    a->fd = -1;
    sync_folder(a->path);
    return SP_OK;
}

sp_status sp_atomic_close(sp_context *ctx, sp_atomic_file *a, int commit)
{
    if (!a->f) {
        discard(a);
        return commit ? sp_fail(ctx, SP_ERR_IO, "%s: file was not open", a->path) : SP_OK;
    }
    if (!commit) {
        discard(a);
        return SP_OK;
    }
    /* the data reach the disk before the name does */
    if (fflush(a->f) != 0 || ferror(a->f) || fsync(a->fd) != 0) {
        sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: write failed: %s", a->path,
                              strerror(errno ? errno : EIO));
        discard(a);
        return s;
    }
    struct sp_commit *g = ctx ? ctx->commit : NULL;
    if (!g)
        return publish(ctx, a);
    if (g->n == g->cap) {
        int cap = g->cap ? 2 * g->cap : 8;
        sp_atomic_file *v = realloc(g->files, (size_t)cap * sizeof *v);
        if (!v) {
            discard(a);
            g->failed = 1;
            return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", a->path);
        }
        g->files = v;
        g->cap = cap;
    }
    /* kept open and unnamed until the group ends; past KEEP_OPEN files a
     * file is named now and closed, so that a large group (a sweep of many
     * frames) does not run out of descriptors */
    if (g->n >= KEEP_OPEN) {
        if (link_named(a)) {
            sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot name the written file: %s",
                                  a->path, strerror(errno));
            discard(a);
            g->failed = 1;
            return s;
        }
        fclose(a->f);
        a->f = NULL;
        a->fd = -1;
    }
    g->files[g->n++] = *a;
    memset(a, 0, sizeof *a);
    a->fd = -1;
    return SP_OK;
}

sp_status sp_commit_begin(sp_context *ctx)
{
    struct sp_commit *g = ctx->commit;
    if (g) {
        if (g->depth >= MAX_DEPTH)
            return sp_fail(ctx, SP_ERR_INTERNAL, "commit groups nested too deeply");
        g->mark[g->depth++] = g->n;
        return SP_OK;
    }
    g = calloc(1, sizeof *g);
    if (!g)
        return sp_fail(ctx, SP_ERR_NOMEM, "out of memory");
    g->depth = 1;
    g->mark[0] = 0;
    ctx->commit = g;
    return SP_OK;
}

/* All files of the group get their names, or none. */
static sp_status publish_all(sp_context *ctx, struct sp_commit *g)
{
    for (int i = 0; i < g->n; i++)
        if (link_named(&g->files[i])) {
            sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot name the written file: %s",
                                  g->files[i].path, strerror(errno));
            for (int k = 0; k < g->n; k++)
                discard(&g->files[k]);
            return s;
        }
    for (int i = 0; i < g->n; i++) {
        sp_atomic_file *a = &g->files[i];
        if (rename(a->tmp, a->path) != 0) {
            /* Not expected once every name exists in the same folders;
             * the files renamed so far stay, and the message says so. */
            sp_status s = sp_fail(ctx, SP_ERR_IO, "%s: cannot rename into place: %s (%d of "
                                  "%d files of this result were written)", a->path,
                                  strerror(errno), i, g->n);
            for (int k = i; k < g->n; k++)
                discard(&g->files[k]);
            return s;
        }
        a->tmp[0] = '\0';
    }
    for (int i = 0; i < g->n; i++) {
        if (g->files[i].f)
            fclose(g->files[i].f);
        g->files[i].f = NULL;
        int seen = 0; /* one fsync per folder */
        char di[4096], dk[4096];
        folder_of(g->files[i].path, di, sizeof di);
        for (int k = 0; k < i && !seen; k++) {
            folder_of(g->files[k].path, dk, sizeof dk);
            seen = !strcmp(di, dk);
        }
        if (!seen)
            sync_folder(g->files[i].path);
    }
    return SP_OK;
}

sp_status sp_commit_end(sp_context *ctx, int ok)
{
    struct sp_commit *g = ctx->commit;
    if (!g)
        return ok ? SP_OK : SP_ERR_INVALID;
    int mark = g->mark[--g->depth];
    if (!ok) { /* this level's files are dropped; the levels above decide */
        for (int i = mark; i < g->n; i++)
            discard(&g->files[i]);
        g->n = mark;
    }
    if (g->depth > 0)
        return SP_OK;
    ctx->commit = NULL;
    sp_status s = SP_OK;
    if (g->failed) {
        for (int i = 0; i < g->n; i++)
            discard(&g->files[i]);
        if (ok) /* the caller missed an inner failure: say so */
            s = sp_fail(ctx, SP_ERR_IO, "nothing written: a part of this result failed");
    } else {
        s = publish_all(ctx, g);
    }
    free(g->files);
    free(g);
    return s;
}
