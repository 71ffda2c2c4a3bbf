/* design_output.h - what `tow design` shows and writes: the comment at the
 * top of the designed entry, the text report and the JSON report
 * (cli/design_output.c; the search itself is design/tow_design.h). */
#ifndef TOW_DESIGN_OUTPUT_H
#define TOW_DESIGN_OUTPUT_H

#include <stdio.h>

#include "tow_design.h"

#define DESIGN_AGAINST_MAX 256      /* --against paths */
#define DESIGN_ACTIVE_TOL 1e-3      /* a constraint within this fraction of its limit is
                                       active (a finite local search stops near, not on, a
                                       limit); a variable within this fraction of its range
                                       from a bound is at the bound */

/* The command line of `tow design`. */
typedef struct {
    const char *against[DESIGN_AGAINST_MAX]; /* opponent files and folders */
    int against_count;          /* 0: the default field */
    tow_design_objective objective; /* --objective */
    long evals;                 /* --evals: search budget */
    unsigned long seed;         /* --seed */
    int pulses;                 /* --pulses: K */
    const char *start;          /* --start FILE, or NULL */
    const char *out;            /* --out: the entry to write */
    const char *name;           /* --name: its muscle name */
    const char *rules;          /* --rules FILE, or NULL for the default */
    int threads;                /* --jobs */
    int json;                   /* --json */
    int quiet;                  /* --quiet: no progress line */
} design_args;

/* The opponents, loaded and checked. */
typedef struct {
    int count, cap;             /* opponents held, slots allocated */
    tow_bracket_entry *entries; /* count entries; entries[i].muscle = &models[i] (owned) */
    tow_muscle *models;         /* their models (owned) */
} design_field;

/* Everything a report shows. */
typedef struct {
    const design_args *args;
    const tow_rules *rules;
    const tow_design_space *space;
    const design_field *field;
    const tow_design_result *res;
    const tow_design_sensitivity *rows; /* space->var_count rows */
    double search_s;            /* wall time of the search, s (reports only, never the file) */
    long sensitivity_evals;     /* evaluations the sensitivity table used */
    const tow_check_report *check; /* the written file's check (set before printing) */
} design_report;

/* The comment for the top of the entry (caller frees): objective against
 * each opponent, active constraints, how it was found, seed and budget.
 * Deterministic: nothing from the clock or the thread count. NULL on memory. */
char *design_comment(const design_report *r);

void design_print_text(const design_report *r, FILE *out);
void design_print_json(const design_report *r, FILE *out);

#endif
