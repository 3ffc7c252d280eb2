/*
 * guard.c -- the guarded worker process for untrusted-input library calls
 * (design in guard.h and docs/robustness.md).
 *
 * The worker is a fork of the caller, so a job is an ordinary function of
 * the program: the request carries its address, which is the same in the
 * copy.  The worker sets its own limits before each job: RLIMIT_CPU at
 * (CPU used so far + cpu_s), so that the kernel stops a loop with SIGXCPU;
 * and, in builds without AddressSanitizer (whose shadow memory needs
 * terabytes of address space), RLIMIT_AS at (its size now + memory_mb), so
 * that an allocation past the limit fails inside the library.  The parent
 * watches the worker while it waits: its resident size (every 10 ms; this
 * is the memory limit of sanitizer builds) and the wall clock (a worker
 * blocked without using CPU).  The worker's standard streams are
 * /dev/null, it writes no core file, and it dies with its parent
 * (PR_SET_PDEATHSIG).
 */
#define _GNU_SOURCE /* close_range, malloc_trim, prctl */
#include "core/guard.h"

#include <errno.h>
#include <fcntl.h>
#include <malloc.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define GUARD_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(thread_sanitizer)
#define GUARD_SANITIZED 1
#endif
#endif
#ifndef GUARD_SANITIZED
#define GUARD_SANITIZED 0
#endif

/* Present only in sanitizer builds: libFuzzer's death callback must not run
 * in the worker (it would report the library's crash as the fuzzer's). */
extern void __sanitizer_set_death_callback(void (*cb)(void)) __attribute__((weak));

#define GUARD_MAGIC_REQ 0x53504752455131ull  /* "SPGREQ1" */
#define GUARD_MAGIC_RESP 0x53504752455331ull /* "SPGRES1" */
#define POLL_MS 10
/* A kept worker is replaced when it has grown by this share of the memory
 * limit (fragmentation and what libraries keep), so that old growth never
 * counts against a new call. */
#define KEEP_GROWTH_SHARE 0.25

struct sp_guard {
    pid_t pid;       /* 0: none running */
    int fd;          /* our end of the socket */
    long start_kb;   /* worker's resident size when it began */
    unsigned calls;  /* calls answered by this worker */
};

typedef struct {
    uint64_t magic;
    uint64_t job;
    double cpu_s, memory_mb;
    uint64_t len;
} req_head;

typedef struct {
    uint64_t magic;
    int32_t rc;
    int32_t unused;
    uint64_t len;
    uint64_t peak_kb; /* resident growth during the job */
    char msg[SP_ERROR_MAX];
} resp_head;

/* ---- buffers ------------------------------------------------------------ */

int sp_guard_buf_put(sp_guard_buf *b, const void *p, size_t n)
{
    if (n > SIZE_MAX - b->len || (b->max && b->len + n > b->max))
        return -1;
    if (b->len + n > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->len + n)
            cap = cap > SIZE_MAX / 2 ? b->len + n : 2 * cap;
        unsigned char *d = realloc(b->data, cap);
        if (!d)
            return -1;
        b->data = d;
        b->cap = cap;
    }
    if (n)
        memcpy(b->data + b->len, p, n);
    b->len += n;
    return 0;
}

void sp_guard_buf_free(sp_guard_buf *b)
{
    free(b->data);
    b->data = NULL;
    b->len = b->cap = 0;
}

/* ---- small system helpers --------------------------------------------- */

static int write_full(int fd, const void *p, size_t n)
{
    const unsigned char *c = p;
    while (n) {
        ssize_t w = send(fd, c, n, MSG_NOSIGNAL);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        c += w;
        n -= (size_t)w;
    }
    return 0;
}

static int read_full(int fd, void *p, size_t n)
{
    unsigned char *c = p;
    while (n) {
        ssize_t r = read(fd, c, n);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return -1;
        c += r;
        n -= (size_t)r;
    }
    return 0;
}

/* A "Name:  N kB" field of /proc/self/status, in kB (-1 if unknown). */
static long self_status_kb(const char *name)
{
    char buf[8192];
    int fd = open("/proc/self/status", O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return -1;
    ssize_t n = read(fd, buf, sizeof buf - 1);
    close(fd);
    if (n <= 0)
        return -1;
    buf[n] = '\0';
    size_t len = strlen(name);
    for (char *p = buf; (p = strstr(p, name)); p++)
        if ((p == buf || p[-1] == '\n') && p[len] == ':')
            return strtol(p + len + 1, NULL, 10);
    return -1;
}

/* Resident size of process pid in kB (-1 if unknown). */
static long rss_kb(pid_t pid)
{
    char path[64], buf[128];
    snprintf(path, sizeof path, "/proc/%d/statm", (int)pid);
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return -1;
    ssize_t n = read(fd, buf, sizeof buf - 1);
    close(fd);
    if (n <= 0)
        return -1;
    buf[n] = '\0';
    long size = 0, resident = 0;
    if (sscanf(buf, "%ld %ld", &size, &resident) != 2)
        return -1;
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the worker --------------------------------------------------------- */

static void worker_setup(int fd, pid_t parent)
{
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent)
        _exit(0); /* the parent died before the line above */
    int null = open("/dev/null", O_RDWR);
    if (null >= 0) {
        dup2(null, 0);
        dup2(null, 1);
        dup2(null, 2);
        if (null > 2)
            close(null);
    }
    if (fd != 3) {
        dup2(fd, 3);
        close(fd);
    }
    if (close_range(4, ~0u, 0) != 0)
        for (int k = 4; k < 1024; k++)
            close(k);
    signal(SIGPIPE, SIG_IGN);
    signal(SIGXCPU, SIG_DFL);
    signal(SIGALRM, SIG_DFL);
    /* A crash in the library ends the worker at once, with its signal.
     * Sanitizer and fuzzer builds install handlers for these, which would
     * write a report nobody reads (stderr is /dev/null) and start the
     * symbolizer first: about 50 ms per crash, the fuzzers' main cost on
     * inputs that crash libfyaml. */
    static const int crash_signals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP};
    for (size_t k = 0; k < sizeof crash_signals / sizeof crash_signals[0]; k++)
        signal(crash_signals[k], SIG_DFL);
    struct rlimit core = {0, 0};
    setrlimit(RLIMIT_CORE, &core);
    if (__sanitizer_set_death_callback)
        __sanitizer_set_death_callback(NULL);
}

/* CPU: stop the worker at (used so far + cpu_s) seconds. */
static void worker_cpu_limit(double cpu_s)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double used = (double)ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec +
                  (double)ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
    struct rlimit r;
    r.rlim_cur = (rlim_t)ceil(used + cpu_s);
    r.rlim_max = r.rlim_cur + 2; /* SIGKILL if SIGXCPU were ever caught */
    setrlimit(RLIMIT_CPU, &r);
}

/* Address space: (size now + memory_mb) for the job, unlimited after. */
static void worker_memory_limit(double memory_mb, int on)
{
    if (GUARD_SANITIZED)
        return;
    struct rlimit r;
    getrlimit(RLIMIT_AS, &r);
    long vm_kb = self_status_kb("VmSize");
    if (on && vm_kb > 0)
        r.rlim_cur = (rlim_t)vm_kb * 1024 + (rlim_t)(memory_mb * 1048576.0);
    else
        r.rlim_cur = r.rlim_max;
    if (r.rlim_max != RLIM_INFINITY && r.rlim_cur > r.rlim_max)
        r.rlim_cur = r.rlim_max;
    setrlimit(RLIMIT_AS, &r);
}

/* Reset the peak resident size (VmHWM) so that it measures one job. */
static void reset_peak(void)
{
    int fd = open("/proc/self/clear_refs", O_WRONLY | O_CLOEXEC);
    if (fd >= 0) {
        if (write(fd, "5", 1) < 0) {
            /* not available: the peak then spans several jobs, which only
             * makes the "out of memory" reading more cautious */
        }
        close(fd);
    }
}

static void worker_serve_one(int fd, const req_head *h)
{
    unsigned char *in = malloc(h->len ? h->len : 1);
    if (!in || read_full(fd, in, h->len))
        _exit(4);
    worker_cpu_limit(h->cpu_s);
    reset_peak();
    long before = rss_kb(getpid()); /* statm: cheaper than status */
    if (!GUARD_SANITIZED)
        worker_memory_limit(h->memory_mb, 1);
    sp_guard_buf out = {NULL, 0, 0, 0};
    resp_head r;
    memset(&r, 0, sizeof r);
    r.magic = GUARD_MAGIC_RESP;
    sp_guard_job job = (sp_guard_job)(uintptr_t)h->job;
    r.rc = job(in, h->len, &out, r.msg, sizeof r.msg);
    if (!GUARD_SANITIZED)
        worker_memory_limit(0, 0);
    /* the peak only matters to tell a failed allocation from a parse error */
    long peak = r.rc ? self_status_kb("VmHWM") : -1;
    r.peak_kb = peak > before && before >= 0 ? (uint64_t)(peak - before) : 0;
    r.len = r.rc ? 0 : out.len;
    r.msg[sizeof r.msg - 1] = '\0';
    if (write_full(fd, &r, sizeof r) || write_full(fd, out.data, r.len))
        _exit(5);
    free(in);
    sp_guard_buf_free(&out);
    malloc_trim(0);
}

static void worker_main(int fd, pid_t parent)
{
    worker_setup(fd, parent);
    fd = 3;
    for (;;) {
        req_head h;
        if (read_full(fd, &h, sizeof h))
            _exit(0); /* the parent closed its end: done */
        if (h.magic != GUARD_MAGIC_REQ)
            _exit(3);
        worker_serve_one(fd, &h);
    }
}

/* ---- the parent's side ---------------------------------------------------- */

static void stop_worker(struct sp_guard *g)
{
    if (g->pid <= 0)
        return;
    close(g->fd);
    int st;
    /* it exits on end of file; a worker still busy (a timed-out job) is
     * killed first by the caller */
    while (waitpid(g->pid, &st, 0) < 0 && errno == EINTR)
        ;
    g->pid = 0;
    g->fd = -1;
}

static sp_status start_worker(sp_context *ctx, const sp_guard_spec *spec, struct sp_guard *g)
{
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv))
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot start the guarded reader: %s", spec->path,
                       strerror(errno));
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        int err = errno;
        close(sv[0]);
        close(sv[1]);
        return sp_fail(ctx, SP_ERR_IO, "%s: cannot start the guarded reader (fork): %s",
                       spec->path, strerror(err));
    }
    if (pid == 0) {
        close(sv[0]);
        worker_main(sv[1], parent);
    }
    close(sv[1]);
    g->pid = pid;
    g->fd = sv[0];
    g->start_kb = rss_kb(pid);
    g->calls = 0;
    return SP_OK;
}

sp_status sp_guard_keep(sp_context *ctx)
{
    if (ctx->guard)
        return SP_OK;
    struct sp_guard *g = calloc(1, sizeof *g);
    if (!g)
        return sp_fail(ctx, SP_ERR_NOMEM, "guard: out of memory");
    g->fd = -1;
    ctx->guard = g; /* started on first use */
    return SP_OK;
}

void sp_guard_release(sp_context *ctx)
{
    if (!ctx || !ctx->guard)
        return;
    stop_worker(ctx->guard);
    free(ctx->guard);
    ctx->guard = NULL;
}

typedef enum { END_ANSWER, END_DIED, END_CPU_WALL, END_MEMORY, END_SYSTEM } end_kind;

static double wall_limit(const sp_guard_spec *spec)
{
    return spec->wall_s > 0 ? spec->wall_s : 4.0 * spec->cpu_s + 10.0;
}

/* Wait for and read the answer, watching the clock and the worker's size. */
static end_kind await_answer(struct sp_guard *g, const sp_guard_spec *spec, resp_head *r,
                             sp_guard_buf *out)
{
    long base_kb = -1;
    double wall = wall_limit(spec), t0 = now_s();
    long mem_kb = (long)(spec->memory_mb * 1024.0);
    size_t got = 0; /* bytes of header + data read so far */
    for (;;) {
        struct pollfd p = {g->fd, POLLIN, 0};
        int k = poll(&p, 1, POLL_MS);
        if (k < 0 && errno != EINTR)
            return END_SYSTEM;
        if (k > 0) {
            unsigned char buf[65536];
            ssize_t n = recv(g->fd, buf, sizeof buf, MSG_DONTWAIT);
            if (n < 0 && (errno == EAGAIN || errno == EINTR))
                continue;
            if (n <= 0)
                return END_DIED;
            size_t at = 0;
            if (got < sizeof *r) {
                size_t take = sizeof *r - got < (size_t)n ? sizeof *r - got : (size_t)n;
                memcpy((unsigned char *)r + got, buf, take);
                got += take;
                at = take;
                if (got == sizeof *r && r->magic != GUARD_MAGIC_RESP)
                    return END_SYSTEM;
            }
            if (at < (size_t)n && sp_guard_buf_put(out, buf + at, (size_t)n - at))
                return END_MEMORY;
            got += (size_t)n - at;
            if (got >= sizeof *r && out->len == r->len)
                return END_ANSWER;
            if (got >= sizeof *r && out->len > r->len)
                return END_SYSTEM;
            continue;
        }
        /* the worker's size when the job began, measured at the first tick
         * (a job that answers within one tick never needs it): growth in
         * that first tick is not counted, so the bound is the limit plus
         * what 10 ms of allocation can add */
        long rss = rss_kb(g->pid);
        if (base_kb < 0)
            base_kb = rss;
        else if (rss >= 0 && rss - base_kb > mem_kb)
            return END_MEMORY;
        if (now_s() - t0 > wall)
            return END_CPU_WALL;
    }
}

static const char *signal_name(int sig)
{
    const char *s = strsignal(sig);
    return s ? s : "unknown signal";
}

/* The message for a worker that ended without an answer. */
static sp_status died_error(sp_context *ctx, const sp_guard_spec *spec, int st)
{
    if (WIFSIGNALED(st) && WTERMSIG(st) == SIGXCPU)
        return sp_fail(ctx, SP_ERR_RANGE,
                       "%s: %s used more than %g s of CPU time on this file without finishing "
                       "(the file is probably malformed; the limit is %s, e.g. --limit %s=%g)",
                       spec->path, spec->library, spec->cpu_s, spec->cpu_key, spec->cpu_key,
                       4 * spec->cpu_s);
    if (WIFSIGNALED(st))
        return sp_fail(ctx, SP_ERR_PARSE,
                       "%s: %s crashed on this file (signal %d, %s): the file is malformed "
                       "or uses something it cannot read",
                       spec->path, spec->library, WTERMSIG(st), signal_name(WTERMSIG(st)));
    return sp_fail(ctx, SP_ERR_PARSE,
                   "%s: %s crashed on this file (it stopped with status %d before answering): "
                   "the file is malformed or uses something it cannot read",
                   spec->path, spec->library, WIFEXITED(st) ? WEXITSTATUS(st) : -1);
}

static sp_status limit_error(sp_context *ctx, const sp_guard_spec *spec, end_kind e)
{
    if (e == END_MEMORY)
        return sp_fail(ctx, SP_ERR_NOMEM,
                       "%s: %s needed more than %g MiB of memory for this file (the file is "
                       "malformed or too large; the limit is %s, e.g. --limit %s=%g)",
                       spec->path, spec->library, spec->memory_mb, spec->mem_key,
                       spec->mem_key, 4 * spec->memory_mb);
    return sp_fail(ctx, SP_ERR_RANGE,
                   "%s: %s did not finish within %g s of wall-clock time (4 x %s + 10 s): "
                   "stopped", spec->path, spec->library, wall_limit(spec), spec->cpu_key);
}

/* Send the request; a kept worker found dead is replaced once. */
static sp_status send_request(sp_context *ctx, const sp_guard_spec *spec, struct sp_guard *g,
                              sp_guard_job job, const void *in, size_t n)
{
    for (int attempt = 0;; attempt++) {
        int st;
        if (g->pid > 0 && waitpid(g->pid, &st, WNOHANG) == g->pid) {
            close(g->fd); /* died between calls */
            g->pid = 0;
        }
        sp_status s = g->pid > 0 ? SP_OK : start_worker(ctx, spec, g);
        if (s)
            return s;
        req_head h = {GUARD_MAGIC_REQ, (uint64_t)(uintptr_t)job, spec->cpu_s, spec->memory_mb,
                      (uint64_t)n};
        if (!write_full(g->fd, &h, sizeof h) && !write_full(g->fd, in, n))
            return SP_OK;
        /* the worker died reading the request: only the library's fault if
         * it was reading ours, and it reads nothing but bytes */
        kill(g->pid, SIGKILL);
        stop_worker(g);
        if (attempt >= 1)
            return sp_fail(ctx, SP_ERR_IO, "%s: the guarded reader stopped while receiving "
                           "the file", spec->path);
    }
}

sp_status sp_guard_call(sp_context *ctx, const sp_guard_spec *spec, sp_guard_job job,
                        const void *in, size_t n, sp_guard_buf *out)
{
    struct sp_guard tmp = {0, -1, 0, 0}, *g = ctx->guard ? ctx->guard : &tmp;
    out->len = 0;
    sp_status s = send_request(ctx, spec, g, job, in, n);
    if (s)
        return s;
    resp_head r;
    memset(&r, 0, sizeof r);
    end_kind e = await_answer(g, spec, &r, out);
    if (e != END_ANSWER && e != END_DIED)
        kill(g->pid, SIGKILL);
    int st = 0;
    if (e != END_ANSWER) {
        close(g->fd);
        while (waitpid(g->pid, &st, 0) < 0 && errno == EINTR)
            ;
        g->pid = 0;
        g->fd = -1;
    }
    if (e == END_DIED)
        s = died_error(ctx, spec, st);
    else if (e == END_MEMORY || e == END_CPU_WALL)
        s = limit_error(ctx, spec, e);
    else if (e == END_SYSTEM)
        s = sp_fail(ctx, SP_ERR_INTERNAL, "%s: the guarded reader gave a malformed answer",
                    spec->path);
    else if (r.rc && (double)r.peak_kb >= 0.75 * spec->memory_mb * 1024.0)
        s = limit_error(ctx, spec, END_MEMORY); /* an allocation failed at the limit */
    else if (r.rc)
        s = sp_fail(ctx, SP_ERR_PARSE, "%s", r.msg[0] ? r.msg : "the file could not be read");
    if (g == &tmp) {
        stop_worker(g);
    } else if (g->pid > 0 && ++g->calls % 16 == 0) { /* a look now and then */
        long now = rss_kb(g->pid);
        if (now >= 0 && g->start_kb >= 0 &&
            now - g->start_kb > (long)(KEEP_GROWTH_SHARE * spec->memory_mb * 1024.0))
            stop_worker(g);
    }
    return s;
}
