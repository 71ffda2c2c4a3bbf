/* cli_util.h - small helpers shared by the subcommands: option values and
 * loading muscles from .msl files (reader + model builder, diagnostics shown). */
#ifndef TOW_CLI_UTIL_H
#define TOW_CLI_UTIL_H

#include "tow.h"

/* Parse a finite number given to option opt ("--duration"); on error print
 * "tow CMD: --duration expects a number, found 'x'" and return -1. */
int cli_double(const char *cmd, const char *opt, const char *text, double *out);

/* Parse an integer in [lo, hi]; same contract. */
int cli_long(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out);

/* Value of an option that takes one: argv[*i + 1], advancing *i; prints an
 * error and returns NULL when it is missing. */
const char *cli_value(const char *cmd, int argc, char **argv, int *i);

/* Read a .msl file and build a model for each of its muscles (defaultmuscle
 * excluded). *models is allocated (free with cli_free_models). Diagnostics
 * are appended to diag. Returns the number of muscles, or -1 if the file or
 * a muscle cannot be used. */
int cli_load_models(const char *path, tow_muscle **models, tow_diag_list *diag);
void cli_free_models(tow_muscle *models, int count);

/* Read a file that must hold exactly one muscle (an entry, the house
 * muscle, a design start) and move its model into *out. Returns 0, or -1
 * with the reason in diag (the reader's, or how many muscles there were). */
int cli_load_one_muscle(const char *path, tow_muscle *out, tow_diag_list *diag);

#endif
