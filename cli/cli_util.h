/* cli_util.h - small helpers shared by the subcommands: option values,
 * option errors and the rules file. (Loading muscles is the entry
 * pipeline's, entry/; a check's text is tow_check_report_text's.) */
#ifndef TOW_CLI_UTIL_H
#define TOW_CLI_UTIL_H

#include "tow.h"
#include "tow_rules.h"

#include <stddef.h>

/* Parse a finite number given to option opt ("--duration"); on error print
 * "tow CMD: --duration expects a number, found 'x'" and return -1. */
int cli_double(const char *cmd, const char *opt, const char *text, double *out);

/* Parse an integer in [lo, hi]; same contract. */
int cli_long(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out);

/* The same for an int option value: *out is set only when text is good. */
int cli_int(const char *cmd, const char *opt, const char *text, int lo, int hi, int *out);

/* A value that must not be empty (a path, a name): *out = v, or "tow CMD:
 * --out needs a non-empty value" and -1. */
int cli_text(const char *cmd, const char *opt, const char *v, const char **out);

/* A value that is one of two words (on|off, left|right): *out = 1 for
 * the first. On anything else print "tow CMD: --side takes left or right,
 * found 'x'" and return -1. */
int cli_word(const char *cmd, const char *opt, const char *v, const char *first,
             const char *second, int *out);

/* Before getopt_long: a fresh scan (glibc: optind 0), no messages of its
 * own (ours name the command). Option strings start with ':' so that a
 * missing value is told apart from an unknown option. */
void cli_getopt_reset(void);

/* After getopt_long returned '?' or ':': "tow CMD: unknown option '--x'; see
 * 'tow CMD --help'" or "tow CMD: --out needs a value". */
void cli_bad_option(const char *cmd, int c, int argc, char **argv);

/* The same, and for an unknown long option the nearest of opts (getopt_long's
 * table, ended by a NULL name) as "did you mean '--out'?". */
struct option;
void cli_bad_option_among(const char *cmd, int c, int argc, char **argv,
                          const struct option *opts);

/* The command as typed, for a report's provenance: "tow " and the words of
 * argv (argv[0] is the subcommand), each shell-quoted when it needs it,
 * leaving out the option `drop` and its value (--jobs N or --jobs=N; NULL
 * drops nothing). cut_paths, for what is published (results.json, the
 * class page): each absolute path, a word or the value after a word's
 * first '=', is cut to its file name before it is quoted, so the
 * instructor's folders are never named. Truncated to size. */
void cli_command_line(char *buf, size_t size, int argc, char **argv, const char *drop,
                      int cut_paths);

/* Print diag's messages on stderr and empty it. */
void cli_diag(tow_diag_list *diag);

/* tow_rules_load (--rules FILE, or the default rules file when path is NULL)
 * with its errors printed to stderr, prefixed with prog. 0, or -1 (out is
 * then freed already). */
int tow_cli_load_rules(const char *prog, const char *path, tow_rules *out);

#endif
