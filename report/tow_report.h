/* tow_report.h - the report stage: what people read after a competition or
 * about one entry.
 *
 * The last stage of the data path (README "How the code is laid out"): it
 * reads finished results (bracket/, tow_bracket.h) and the entries' verdicts
 * (entry/, tow_entry.h) and turns them into text. It never changes a result.
 *   report.c        results.json and bracket.txt
 *   report_html.c   index.html: bracket, legend, placements, provenance,
 *                   the match viewer and an entry report per entrant
 *   entry_report.c  one entry's report (parameters, limits, its body's
 *                   isometric and isokinetic curves, matches, sensitivity);
 *                   also `tow report`'s page and lab-report draft
 *   publish.c       a competition's output folder: plays it (bracket/) and
 *                   writes matches/, entries/, bracket.txt, index.html,
 *                   results.json
 *   names.c         the one naming of rounds and the one rounding of
 *                   positions, used by every output and the terminal
 *   page/           the page's script and style, compiled in (scripts/embed-pages)
 * Nothing here depends on timing or thread count except the date, which
 * stands on a line of its own (and follows SOURCE_DATE_EPOCH when set). */
#ifndef TOW_REPORT_H
#define TOW_REPORT_H

#include <stddef.h>

#include "tow_bracket.h"
#include "tow_entry.h"
#include "tow_rules.h"

/* ---- Names and numbers, one way everywhere (names.c) ---- */

/* Column heading of round r of a bracket with `rounds` rounds: "Final",
 * "Semifinals", "Quarterfinals", else "Round r". Returns buf. */
const char *tow_report_round_name(int round, int rounds, char *buf, size_t size);

/* One match's name: "Final", "Semifinal 2", "Quarterfinal 3",
 * "Round 1, match 5" (index is 0-based within the round); round 0 (a
 * league) gives "Match N". Returns buf. */
const char *tow_report_match_label(int round, int index, int rounds, char *buf, size_t size);

/* A block position in millimetres, the one rounding of every output:
 * three decimals, always signed ("-41.657", "+0.912", "+0.000" for -0), no
 * unit. "n/a" when not finite. Returns buf (16 bytes are enough). */
const char *tow_report_mm(double x_m, char *buf, size_t size);

/* 1 when the seed tie-break decided m between two entries whose seeds were
 * drawn by lot in one group of equal qualifying pulls (entries: the match's
 * entrants, indexed by m->left and m->right). */
int tow_report_seed_drawn(const tow_bracket_match *m, const tow_bracket_entry *entries);

/* The rule that decided m as every output names it: the results.json word
 * (tow_match_tiebreak_name), or "seed (drawn)" when tow_report_seed_drawn. */
const char *tow_report_tiebreak_text(const tow_bracket_match *m, const tow_bracket_entry *entries);

/* The date of a run, UTC ISO 8601 ("2026-12-16T05:41:39Z"): now, or
 * SOURCE_DATE_EPOCH when it is set (reproducible outputs). buf >= 21 bytes. */
const char *tow_report_date_utc(char *buf, size_t size);

/* ---- A competition's report (report.c, report_html.c) ---- */

typedef struct {
    const char *kind;                /* "tournament" or "league" */
    const tow_bracket_entry *entries;/* qualified entrants; match left/right index this */
    int entry_count;                 /* their number */
    const tow_excluded *disq;        /* files that do not play (skipped or disqualified),
                                        with their reasons (entry/tow_entry.h) */
    int disq_count;                  /* their number */
    const char *seeding;             /* seeding method name */
    const char *rules;               /* rules file as given, or NULL (built-in / load only) */
    const char *rules_sha256;        /* SHA-256 of the rules file, or NULL */
    const char *house;               /* house muscle file name, or NULL when not used */
    const char *house_sha256;        /* SHA-256 of the house muscle file, or NULL */
    const tow_bracket *bracket;      /* when kind is "tournament" */
    const tow_league *league;        /* when kind is "league" */
    int motion;                      /* 1 if the matches/ motion files were written */
    const char *command_line;        /* the command as typed (without --jobs, which does not
                                        change results), or NULL */
    const char *date_utc;            /* when the run was made (tow_report_date_utc), or NULL */
    const tow_field *field;          /* the entrants' verdicts in entries order (entries[k] is
                                        field->entrants[k]), for the entry reports; NULL: the
                                        page has no entry reports */
    const tow_rules *rule_set;       /* the rules the entries were judged by (limits shown in
                                        the entry reports), or NULL */
    const tow_bracket_entry *house_entry; /* the house muscle, the entry reports' sweep
                                        opponent; NULL: no sweeps */
    const char *entry_link_dir;      /* folder (relative to the page) holding copies of the
                                        entry files as ID.msl, or NULL for no links */
    int have_draw;                   /* 1 for pull seeding: equal pulls were ordered by lot
                                        (the entries' lot_group, lot_among) */
    int draw_seed_given;             /* 1 when the draw seed was given (--draw-seed) */
    uint64_t draw_seed;              /* the draw seed */
} tow_report;

/* results.json text (caller frees). NULL on memory failure. Contains nothing
 * that depends on the run's timing or thread count but the "date" line. */
char *tow_report_results_json(const tow_report *rep);

/* The text bracket (or league table) and the champion (caller frees). */
char *tow_report_text(const tow_report *rep);

/* The self-contained page (caller frees). Runs the entry reports'
 * experiments (a few short simulations per entrant) when rep->field is set. */
char *tow_report_html(const tow_report *rep);

/* ---- One entry's report (entry_report.c) ---- */

/* What `tow report` needs besides the entry. */
typedef struct {
    const tow_entry *entry;          /* the entry's verdict and model (built) */
    const char *entry_file_link;     /* link to the .msl from the page, or NULL */
    const tow_rules *rules;          /* limits to show, or NULL */
    const char *rules_sha256;        /* provenance, or NULL */
    const tow_muscle *house;         /* the house muscle (opponent and sweep reference) */
    const char *house_name;          /* its file name, for the page */
    const tow_muscle *opponents;     /* more opponents (the sample entries), may be NULL */
    const char *const *opponent_names; /* their names */
    int opponent_count;              /* their number */
    const char *date_utc;            /* when, or NULL */
    const char *command_line;        /* as typed, or NULL */
    const char *mot_dir;             /* folder (relative to the page) where the matches'
                                        .mot files are written, or NULL for none */
} tow_entry_report_input;

/* One match of the entry report (entry on the left, as muscle 1). */
typedef struct {
    char opponent[128];              /* opponent's name */
    char mot_name[192];              /* the .mot file name for it (a safe file name) */
    tow_match_result result;         /* the match (with its 1 ms trajectory) */
} tow_entry_report_match;

/* The entry report computed: matches against the house muscle and each
 * opponent under tournament conditions (passive force off). */
typedef struct {
    int match_count;                 /* 1 + opponent_count */
    tow_entry_report_match *matches; /* house first (owned) */
} tow_entry_report_runs;

/* Play the report's matches. 0, or -1 (memory; diag). */
int tow_entry_report_play(const tow_entry_report_input *in, tow_entry_report_runs *out,
                          tow_diag_list *diag);
void tow_entry_report_runs_free(tow_entry_report_runs *r);

/* The student's page (report.html) and the lab-report draft
 * (lab_report.html, printed to PDF by the command): caller frees; NULL on
 * memory failure. */
char *tow_entry_report_html(const tow_entry_report_input *in, const tow_entry_report_runs *runs);
char *tow_entry_report_lab_html(const tow_entry_report_input *in,
                                const tow_entry_report_runs *runs);

/* ---- A competition's output folder (publish.c) ---- */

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

/* Play the competition opt describes (tow_competition_load and _play) and
 * write its output folder. Always fills out (free it with
 * tow_competition_result_free). 0 when everything was written and somebody
 * played; -1 otherwise, with the reasons on the log (a folder without a
 * qualified entry still gets its report, which lists why each file does not
 * play: out->text is then set). */
int tow_competition_run(const tow_competition_options *opt, tow_competition_result *out);

void tow_competition_result_free(tow_competition_result *r);

#endif
