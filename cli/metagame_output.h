/* metagame_output.h - what `tow metagame` shows and writes (cli/metagame_output.c):
 * the per-round table (text and CSV), the standings, metagame.json, the
 * final population as .msl files and the plot of margins over rounds. */
#ifndef TOW_METAGAME_OUTPUT_H
#define TOW_METAGAME_OUTPUT_H

#include <stdio.h>

#include "design_options.h"
#include "tow_util.h"

/* The command line of `tow metagame`. */
typedef struct {
    design_common c;            /* the options shared with `tow design` */
    int rounds;                 /* --rounds */
    tow_metagame_mode mode;     /* --mode */
    int warm_start;             /* 0 with --cold: no start from the previous design */
    const char *out;            /* --out DIR */
    int plot;                   /* 0 with --no-plot */
} metagame_args;

/* The header line and one row of the per-round table (text). */
void metagame_table_header(FILE *out);
void metagame_table_row(FILE *out, const tow_metagame_round *r, const tow_design_field *pop);

/* The top `top` standings after a round (0: all). */
void metagame_standings(FILE *out, const tow_metagame_round *r, const tow_design_field *pop,
                        int top);

/* Write everything into the output folder: rounds.txt, rounds.csv,
 * standings.txt, metagame.json, population/NN_ID.msl for every member of the
 * final population and (unless --no-plot) margins.png and margins.svg.
 * 0, or -1 after printing why. */
int metagame_write(const metagame_args *a, const tow_metagame_result *res,
                   const tow_design_field *pop);

#endif
