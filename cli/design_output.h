/* design_output.h - what `tow design` shows and writes: the comment at the
 * top of the designed entry, the text report, the JSON report and the
 * sensitivity plot (cli/design_output.c, cli/design_plot.c; the search
 * itself is design/tow_design.h). */
#ifndef TOW_DESIGN_OUTPUT_H
#define TOW_DESIGN_OUTPUT_H

#include <stdio.h>

#include "design_options.h"

#define DESIGN_ACTIVE_TOL 1e-3      /* a constraint within this fraction of its limit is
                                       active (a finite local search stops near, not on, a
                                       limit); a variable within this fraction of its range
                                       from a bound is at the bound */

/* The command line of `tow design`. */
typedef struct {
    design_common c;            /* the options shared with `tow metagame` */
    const char *start;          /* --start FILE, or NULL */
    const char *out;            /* --out: the entry to write */
    const char *plot;           /* --plot PREFIX: the sensitivity plot, or NULL */
} design_args;

/* Everything a report shows. */
typedef struct {
    const design_args *args;        /* the command line */
    const tow_rules *rules;         /* the rules judged by */
    const tow_design_problem *pb;   /* what was searched (space, field, variants) */
    const tow_design_field *field;  /* the training field */
    const tow_design_result *res;   /* the search's answer and its starts */
    const tow_design_sensitivity *rows; /* space->var_count rows */
    const tow_design_field *validate;   /* the --validate field (count 0: none) */
    const tow_design_eval *validation;  /* the answer as written against it, or NULL */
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

/* The sensitivity table as a bar chart PREFIX.png and PREFIX.svg
 * (cli/design_plot.c, through plot_render). 0, or -1 after printing why. */
int design_plot_sensitivity(const design_report *r, const char *prefix);

#endif
