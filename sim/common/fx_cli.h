/*
 * fx_cli.h — the command-line conventions every host program of fixel shares
 * (docs/fixel-cli.md, "Conventions"; the Python `fixel` command follows the same):
 *
 *   --help, --version      print to standard output, exit 0
 *   a usage error          one line `error: MESSAGE (see PROG --help)` on stderr, exit 2:
 *                          an unknown option, a missing or bad value (naming the option and
 *                          the value), a missing operand
 *   a failure              one line `error: MESSAGE` on stderr, exit 1
 *   warnings, progress     on stderr (`warning: ...`); results on standard output
 *   a closed output pipe   (`fixel-asset-check x.fxa | head -1`) ends quietly with status 141,
 *                          what a shell shows for a program stopped by SIGPIPE; any other
 *                          failure to write standard output is a failure
 *
 * Options are parsed by getopt_long (so `--name value`, `--name=value`, unambiguous prefixes
 * and operands anywhere; -h is --help). A program lists its long options, each with a val of
 * FX_CLI_OPT or more (values below are short options, all unknown but -h), and
 * FX_CLI_STANDARD_OPTIONS last:
 *
 *   enum { OPT_SIZE = FX_CLI_OPT };
 *   static const struct option opts[] = {{"size", required_argument, NULL, OPT_SIZE},
 *                                        FX_CLI_STANDARD_OPTIONS};
 *   fx_cli_init("fixel-rast", usage_text);
 *   for (int c; (c = fx_cli_getopt(argc, argv, opts)) != -1;)
 *       if (c == OPT_SIZE) fx_cli_size(optarg, 4096, 4096, &w, &h);
 *   ... argv[optind] ... argv[argc - 1]: the operands
 */
#ifndef FIXEL_SIM_FX_CLI_H
#define FIXEL_SIM_FX_CLI_H

#include <getopt.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { FX_CLI_OPT = 256, FX_CLI_HELP = 0x7F01, FX_CLI_VERSION = 0x7F02 };
#define FX_CLI_STANDARD_OPTIONS                                                                    \
    {"help", no_argument, NULL, FX_CLI_HELP}, {"version", no_argument, NULL, FX_CLI_VERSION}, {   \
        NULL, 0, NULL, 0                                                                           \
    }

/* The project's version (host_tools/fixel/__init__.py, the one place it is written). */
extern const char fx_cli_version[];

/* Names the program for --version and usage errors, keeps SIGPIPE from killing it and checks
 * standard output at exit (see above). usage: the whole --help text. */
void fx_cli_init(const char *prog, const char *usage);

/* getopt_long with the conventions: handles --help, --version and every usage error itself;
 * returns the option's val (its value in optarg), or -1 after the last option. */
int fx_cli_getopt(int argc, char **argv, const struct option *opts);

/* The option being parsed, as written on the command line's long form (`--size`). */
const char *fx_cli_option(void);

#if defined(__GNUC__)
#define FX_CLI_FORMAT __attribute__((format(printf, 1, 2)))
#define FX_CLI_NORETURN __attribute__((noreturn))
#else
#define FX_CLI_FORMAT
#define FX_CLI_NORETURN
#endif
/* One `error: ...` line, exit 1; fx_cli_usage_error adds `(see PROG --help)` and exits 2. */
void fx_cli_fail(const char *fmt, ...) FX_CLI_FORMAT FX_CLI_NORETURN;
void fx_cli_usage_error(const char *fmt, ...) FX_CLI_FORMAT FX_CLI_NORETURN;

/* Values of the current option; a bad one is a usage error naming the option and the value. */
long fx_cli_int(const char *value, long lo, long hi);
int fx_cli_pick(const char *value, const char *const *names, int count);
void fx_cli_size(const char *value, int max_w, int max_h, int *w, int *h);

/* Output folders: creates DIR (and its parents) / the folder FILE goes into; a failure to
 * do so is fx_cli_fail naming the folder and the reason. */
void fx_cli_make_dir(const char *dir);
void fx_cli_make_parent(const char *file);

#ifdef __cplusplus
}
#endif

#endif
