/*
 * frames.c -- one frame selection and one frame-file naming scheme for every
 * verb that writes a file per frame (render, occlude, preview) or per view
 * of a sweep (view --sweep / --focus-sweep):
 *   --frames SPEC   all | N | A-B   (0-based, inclusive)
 *   --frame N       one frame, the same as --frames N
 *   NAME_NNNN.ext   the frame (or sweep view) index, zero-padded to 4 digits
 *                   (more digits past 9999), before the extension
 */
#include "cli/cli.h"
#include "core/suggest.h"

#include <stdlib.h>
#include <string.h>

/* A whole number in [0, 2^30] from the whole of s. */
static int frame_number(const char *s, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < 0 || v > (1L << 30) || s[0] == '+' || s[0] == ' ')
        return 0;
    *out = (int)v;
    return 1;
}

/* SPEC as [a, b]; b = -1 for "all".  0 when malformed. */
static int parse_spec(const char *spec, int *a, int *b)
{
    if (!strcmp(spec, "all")) {
        *a = 0;
        *b = -1;
        return 1;
    }
    char buf[64];
    if (strlen(spec) >= sizeof buf)
        return 0;
    snprintf(buf, sizeof buf, "%s", spec);
    char *dash = strchr(buf, '-');
    if (!dash)
        return frame_number(buf, a) && (*b = *a, 1);
    *dash = '\0';
    return frame_number(buf, a) && frame_number(dash + 1, b) && *a <= *b;
}

int sp_cli_frames_arg(const char **spec, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--all-frames"))
        return sp_cli_usage(argv[0], "unknown option '--all-frames' (did you mean "
                            "'--frames all'?)"), -1;
    if (strcmp(a, "--frames") && strcmp(a, "--frame"))
        return 0;
    if (*i + 1 >= argc)
        return sp_cli_usage(argv[0], "%s needs a value", a), -1;
    const char *v = argv[++*i];
    int f0, f1;
    if (!strcmp(a, "--frame") && !frame_number(v, &f0))
        return sp_cli_usage(argv[0], "--frame expects one frame number >= 0, got '%s'%s", v,
                            parse_spec(v, &f0, &f1) ? " (for several frames write "
                                                      "--frames SPEC)" : ""), -1;
    *spec = v; /* checked against the scene's frames by sp_cli_frames_resolve */
    return 1;
}

int sp_cli_frames_resolve(const char *verb, const char *spec, const char *scene, int nframes,
                          int *f0, int *f1, int *numbered)
{
    int a = 0, b = 0;
    if (!parse_spec(spec, &a, &b))
        return sp_cli_usage(verb, "--frames expects all, N or A-B (A <= B) within 0..%d, got "
                            "'%s'", nframes - 1, spec);
    *numbered = strcmp(spec, "all") == 0 || strchr(spec, '-') != NULL;
    if (b < 0)
        b = nframes - 1;
    if (b >= nframes)
        return sp_cli_usage(verb, "frame %d: %s has %d frame%s (0..%d); --frames expects all, "
                            "N or A-B within 0..%d", b, scene ? scene : "the default scene",
                            nframes, nframes == 1 ? "" : "s", nframes - 1, nframes - 1);
    *f0 = a;
    *f1 = b;
    return 0;
}

void sp_cli_frame_path(char *buf, size_t n, const char *base, int index)
{
    const char *slash = strrchr(base, '/');
    const char *dot = strrchr(base, '.');
    /* no extension, or a dot that starts the file name (".hidden") */
    if (!dot || (slash && dot < slash) || dot == (slash ? slash + 1 : base))
        dot = base + strlen(base);
    snprintf(buf, n, "%.*s_%04d%s", (int)(dot - base), base, index, dot);
}
