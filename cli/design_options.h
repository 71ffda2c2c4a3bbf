/* design_options.h - the options `tow design` and `tow metagame` share, the
 * fields they load and the progress line (cli/design_options.c). The
 * commands only parse and print; the work is design/tow_design.h's. */
#ifndef TOW_DESIGN_OPTIONS_H
#define TOW_DESIGN_OPTIONS_H

#include <getopt.h>
#include <stdio.h>

#include "tow_design.h"

#define DESIGN_PATHS_MAX 256        /* --against or --validate paths */

/* Options of the search and its fields. */
typedef struct {
    const char *against[DESIGN_PATHS_MAX]; /* training opponents: files and folders */
    int against_count;          /* 0: the default training population */
    int archetypes;             /* --archetypes N: generated archetypes to add (-1: the
                                   default, 24 with the default population, 0 with --against) */
    const char *validate[DESIGN_PATHS_MAX]; /* --validate: a field never trained on */
    int validate_count;
    tow_design_objective objective; /* --objective */
    long evals;                 /* --evals: search budget */
    unsigned long seed;         /* --seed */
    tow_design_family family;   /* --family */
    int family_given;           /* 1 when --family was given */
    int shape;                  /* --pulses, --knots or --slots (0: the family's default) */
    char shape_option;          /* 'p', 'k' or 'g' for the option that set shape, else 0 */
    int variants;               /* --variants: perturbed copies per candidate */
    double global_fraction;     /* --global: ISRES share of the budget */
    int local_starts;           /* --local-starts */
    const char *rules;          /* --rules FILE, or NULL for the default */
    const char *name;           /* --name: muscle name (stem in the metagame) */
    int threads;                /* --jobs */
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

/* The training field (the default population without --against) and the
 * validation field, finished. Warnings printed. 0, or -1 after printing why. */
int design_load_fields(const char *cmd, const design_common *a, const tow_rules *rules,
                       tow_design_field *train, tow_design_field *validate);

/* The problem over a field: space, field, objective, variants, seed, threads. */
void design_problem(const design_common *a, const tow_design_space *space,
                    const tow_design_field *field, tow_design_problem *pb);

/* The search options of the arguments (budget, seed, global share, starts). */
void design_search_options(const design_common *a, tow_design_options *opt);

/* The option lines of the shared options for --help. */
void design_common_usage(FILE *out);

/* The progress line on stderr (one line rewritten on a terminal, tenths of
 * the budget otherwise); ctx is a design_progress. */
typedef struct {
    const char *prefix;         /* "design", "metagame round 2" */
    int tty;                    /* stderr is a terminal */
    double last_s;              /* when the line was last written (monotonic), s */
    long last_tenth;            /* last tenth of the budget reported (not a terminal) */
    const char *last_stage;     /* stage of the last line */
} design_progress;

void design_progress_init(design_progress *p, const char *prefix);
void design_on_progress(const tow_design_progress *p, void *ctx);

/* Monotonic seconds (reports only, never a file). */
double design_now_s(void);

#endif
