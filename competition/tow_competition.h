/* tow_competition.h - a whole competition over a folder, as one call.
 *
 * What `tow tournament DIR --out OUT` and `tow league DIR` do, from the
 * folder of entries to the published output folder, so that every door
 * that runs one (the two commands, the instructor's button of `tow serve`)
 * runs the same code and writes the same files:
 *
 *   field      the folder's entrants (entry/: scanner and entry pipeline,
 *              exactly what `tow check DIR` calls legal)
 *   seeding    qualifying pull against the house muscle, or another method
 *   play       the bracket or the league (bracket/), matches in parallel
 *   report     matches/ *.mot, entries/ *.msl, bracket.txt, index.html (report/,
 *              tow_report.h), results.json and the
 *              folder's manifest, every file written atomically inside the
 *              output folder (util's output folder: no symlink followed)
 *
 * Progress, warnings and errors are lines on a log stream, each prefixed
 * with the caller's program name. */
#ifndef TOW_COMPETITION_H
#define TOW_COMPETITION_H

#include <stdio.h>

#include "tow_bracket.h"
#include "tow_entry.h"
#include "tow_rules.h"

/* A league with more matches than this writes no motion files (each is
 * ~100 kB: 1,000 entries would be 50 GB) and keeps no curves. */
#define TOW_LEAGUE_MOTION_MAX_MATCHES 2000

typedef struct {
    int league;                     /* 0: single-elimination tournament, 1: league */
    const char *entries_dir;        /* the folder of entries */
    const char *out_dir;            /* the output folder (created one level deep; never
                                       the entries folder) */
    const tow_rules *rules;         /* entries are judged by these (required) */
    const char *house_path;         /* house muscle for pull seeding; NULL: the shipped
                                       constraints/house.msl */
    tow_bracket_seeding seeding;    /* how the bracket is seeded */
    int threads;                    /* matches played in parallel (>= 1) */
    int motion;                     /* 1: matches/ *.mot and curves in the page */
    FILE *log;                      /* progress, warnings and errors, one line each;
                                       NULL: silent */
    const char *prog;               /* prefix of every log line, e.g. "tow tournament" */
    const char *command_line;       /* the command as typed, for the report's provenance
                                       (without --jobs, which changes no result); NULL: none */
} tow_competition_options;

typedef struct {
    int file_count;                 /* files of the folder that looked like entries */
    int entrant_count;              /* of them, the entrants that played */
    int excluded_count;             /* of them, the files that did not play */
    int motion;                     /* 1 if the matches/ motion files were written (a big
                                       league turns them off) */
    char *text;                     /* bracket.txt (or the league table), as written; NULL
                                       when the report was not written (owned) */
    char winner[TOW_ENTRY_ID_MAX];  /* id of the champion (or the league's leader), "" if none */
} tow_competition_result;

/* Run the competition opt describes and write its output folder. Always
 * fills out (free it with tow_competition_result_free). 0 when everything
 * was written and somebody played; -1 otherwise, with the reasons on the
 * log (a folder without a qualified entry still gets its report, which
 * lists why each file does not play: out->text is then set). */
int tow_competition_run(const tow_competition_options *opt, tow_competition_result *out);

void tow_competition_result_free(tow_competition_result *r);

#endif
