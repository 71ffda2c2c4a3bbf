/* design_options.h - the options `tow design` and `tow metagame` share, the
 * setup they share and the progress line (cli/design_options.c). The
 * commands only parse and print; the work is design/tow_design.h's. */
#ifndef TOW_DESIGN_OPTIONS_H
#define TOW_DESIGN_OPTIONS_H

#include <getopt.h>
#include <stdio.h>

#include "tow_design.h"

/* Options of the search and its fields: the job's (design/tow_design.h) and
 * how the command shows it. */
typedef struct {
    tow_design_job_options job; /* fields, objective, budget, seed, family, ... */
    int family_given;           /* 1 when --family was given */
    char shape_option;          /* 'p', 'k' or 'g' for the option that set job.shape, else 0 */
    const char *rules;          /* --rules FILE, or NULL for the default */
    int json;                   /* --json */
    int quiet;                  /* --quiet: no progress line */
} design_common;

/* The long options of design_common, to copy into a command's table (the
 * table ends with an all-zero entry; DESIGN_COMMON_COUNT excludes it). */
extern const struct option DESIGN_COMMON_OPTIONS[];
extern const int DESIGN_COMMON_COUNT;

void design_common_defaults(design_common *a);

/* Handle option c (from DESIGN_COMMON_OPTIONS) with value v. Returns 1 when
 * handled, 0 when c is not a common option, -1 after printing an error. */
int design_common_option(const char *cmd, int c, const char *v, int argc, char **argv,
                         design_common *a);

/* After parsing: the family a shape option implies, name checks. 0 or -1. */
int design_common_finish(const char *cmd, design_common *a);

/* A command's own option c (a val of its own table) with value v (NULL
 * for a flag), named name ("--out"): 0, or -1 after printing an error. */
typedef int (*design_own_option)(int c, char *v, const char *name, void *ctx);
#define DESIGN_OWN_MAX 31

/* The whole command line of `tow CMD`: the shared options into a, the
 * command's own (own, ended by a NULL name; vals 1 to DESIGN_OWN_MAX, below
 * getopt's ':' and '?') given to take with ctx, -h/--help printing usage, no
 * other arguments, then design_common_finish. 0, 1 after --help, -1 after
 * an error (printed). */
int design_parse(const char *cmd, int argc, char **argv, const struct option *own,
                 design_own_option take, void *ctx, void (*usage)(FILE *), design_common *a);

/* The shared setup of `tow design` and `tow metagame`: the rules and the job
 * (space, fields, problem, search options), warnings and errors printed.
 * 0, or the exit status 2; free rules and job in either case. */
int design_setup(const char *cmd, const design_common *a, tow_rules *rules, tow_design_job *job);

/* The option lines of the shared options for --help. */
void design_common_usage(FILE *out);


#endif
