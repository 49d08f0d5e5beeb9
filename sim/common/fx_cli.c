/* fx_cli.c — see fx_cli.h. */
#define _POSIX_C_SOURCE 200809L
#include "fx_cli.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef FX_VERSION
#error "FX_VERSION (the project's version) comes from the build: see FX_VERSION in the Makefile"
#endif
const char fx_cli_version[] = FX_VERSION;

/* What a shell reports for a program that SIGPIPE stopped: 128 + 13. */
#define FX_CLI_CLOSED_PIPE 141

static const char *prog_name = "fixel";
static const char *usage_text = "";
static char option_name[64] = "";

static void vline(const char *kind, const char *fmt, va_list ap, const char *tail)
{
    fflush(stdout); /* results before the message, when both go to one terminal */
    fprintf(stderr, "%s: ", kind);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "%s\n", tail);
}

void fx_cli_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vline("error", fmt, ap, "");
    va_end(ap);
    exit(1);
}

void fx_cli_usage_error(const char *fmt, ...)
{
    char tail[128];
    va_list ap;
    snprintf(tail, sizeof tail, " (see %s --help)", prog_name);
    va_start(ap, fmt);
    vline("error", fmt, ap, tail);
    va_end(ap);
    exit(2);
}

/* At exit: results that could not be written are a failure, unless the reader of a pipe
 * stopped reading (`| head -1`), which ends the program quietly. */
static void check_stdout(void)
{
    struct stat st;
    int failed = fflush(stdout) != 0, err = errno;
    if (!failed && !ferror(stdout))
        return;
    /* A write that failed earlier leaves no errno behind: a pipe's reader has gone. */
    if ((failed && err == EPIPE) ||
        (!failed && fstat(STDOUT_FILENO, &st) == 0 && (S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode))))
        _exit(FX_CLI_CLOSED_PIPE);
    fprintf(stderr, "error: cannot write standard output: %s\n", failed ? strerror(err) : "write error");
    _exit(1);
}

void fx_cli_init(const char *prog, const char *usage)
{
    prog_name = prog;
    usage_text = usage;
    /* EPIPE instead of a silent kill, so check_stdout decides (and a parent that set SIGPIPE
     * to ignored gets the same behaviour). */
    signal(SIGPIPE, SIG_IGN);
    atexit(check_stdout);
}

const char *fx_cli_option(void) { return option_name; }

static const struct option *find_val(const struct option *opts, int val)
{
    for (; opts->name; ++opts)
        if (opts->val == val)
            return opts;
    return NULL;
}

/* The option as typed, without `=value`. */
static void typed_name(const char *arg, char *out, size_t size)
{
    size_t n = strcspn(arg, "=");
    if (n >= size)
        n = size - 1;
    memcpy(out, arg, n);
    out[n] = '\0';
}

int fx_cli_getopt(int argc, char **argv, const struct option *opts)
{
    int index = -1;
    opterr = 0; /* every message is ours */
    int c = getopt_long(argc, argv, ":h", opts, &index);
    char typed[64];
    const struct option *o;
    switch (c) {
    case -1:
        return -1;
    case 'h':
    case FX_CLI_HELP:
        fputs(usage_text, stdout);
        exit(0);
    case FX_CLI_VERSION:
        printf("%s %s\n", prog_name, fx_cli_version);
        exit(0);
    case ':':
        o = find_val(opts, optopt);
        if (o)
            fx_cli_usage_error("option '--%s' needs a value", o->name);
        fx_cli_usage_error("option '%s' needs a value", argv[optind - 1]);
    case '?':
        if (optopt > 0 && optopt < FX_CLI_OPT) /* a short option (long ones are FX_CLI_OPT up) */
            fx_cli_usage_error("unrecognized option '-%c'", optopt);
        typed_name(argv[optind - 1], typed, sizeof typed);
        if (optopt && (o = find_val(opts, optopt)) != NULL) {
            const char *eq = strchr(argv[optind - 1], '=');
            fx_cli_usage_error("option '--%s' takes no value, got '%s'", o->name, eq ? eq + 1 : "");
        }
        if (strncmp(typed, "--", 2) == 0 && typed[2]) {
            char list[256] = "";
            int matches = 0;
            for (o = opts; o->name; ++o)
                if (strncmp(o->name, typed + 2, strlen(typed + 2)) == 0) {
                    size_t n = strlen(list);
                    snprintf(list + n, sizeof list - n, "%s--%s", matches++ ? ", " : "", o->name);
                }
            if (matches > 1)
                fx_cli_usage_error("ambiguous option '%s' (%s)", typed, list);
        }
        fx_cli_usage_error("unrecognized option '%s'", typed);
    default:
        if (index >= 0)
            snprintf(option_name, sizeof option_name, "--%s", opts[index].name);
        return c;
    }
}

long fx_cli_int(const char *value, long lo, long hi)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(value, &end, 10);
    if (end == value || *end || errno || v < lo || v > hi)
        fx_cli_usage_error("%s: expected an integer in [%ld, %ld], got '%s'", option_name, lo, hi, value);
    return v;
}

int fx_cli_pick(const char *value, const char *const *names, int count)
{
    char list[256] = "";
    for (int i = 0; i < count; ++i)
        if (strcmp(value, names[i]) == 0)
            return i;
    for (int i = 0; i < count; ++i) {
        strncat(list, names[i], sizeof list - strlen(list) - 1);
        if (i + 1 < count)
            strncat(list, "|", sizeof list - strlen(list) - 1);
    }
    fx_cli_usage_error("%s: expected %s, got '%s'", option_name, list, value);
}

void fx_cli_size(const char *value, int max_w, int max_h, int *w, int *h)
{
    char *end = NULL;
    long a = strtol(value, &end, 10), b = 0;
    int ok = end != value && (*end == 'x' || *end == 'X');
    if (ok) {
        const char *p = end + 1;
        b = strtol(p, &end, 10);
        ok = end != p && *end == '\0';
    }
    if (!ok || a < 1 || b < 1 || a > max_w || b > max_h) {
        if (max_w == max_h)
            fx_cli_usage_error("%s: expected WxH with 1 <= W, H <= %d, got '%s'", option_name, max_w, value);
        fx_cli_usage_error("%s: expected WxH with 1 <= W <= %d, 1 <= H <= %d, got '%s'", option_name, max_w,
                           max_h, value);
    }
    *w = (int)a;
    *h = (int)b;
}

void fx_cli_make_dir(const char *dir)
{
    char path[PATH_MAX];
    size_t n = strlen(dir);
    if (n == 0)
        return;
    if (n >= sizeof path)
        fx_cli_fail("%s: the path is too long", dir);
    memcpy(path, dir, n + 1);
    /* Each parent first, as mkdir -p: an existing folder is fine, anything else is not. */
    for (char *p = path + 1;; ++p) {
        if (*p != '/' && *p != '\0')
            continue;
        char keep = *p;
        struct stat st;
        *p = '\0';
        if (mkdir(path, 0777) != 0 && errno != EEXIST)
            fx_cli_fail("%s: cannot create the folder: %s", path, strerror(errno));
        if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
            fx_cli_fail("%s: cannot create the folder: %s is not a folder", dir, path);
        *p = keep;
        if (!keep)
            return;
    }
}

void fx_cli_make_parent(const char *file)
{
    char dir[PATH_MAX];
    const char *slash = strrchr(file, '/');
    size_t n = slash ? (size_t)(slash - file) : 0;
    if (n == 0)
        return; /* the current folder, or / */
    if (n >= sizeof dir)
        fx_cli_fail("%s: the path is too long", file);
    memcpy(dir, file, n);
    dir[n] = '\0';
    fx_cli_make_dir(dir);
}
