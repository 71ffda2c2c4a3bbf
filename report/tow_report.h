/* tow_report.h - the report stage: what people read after a competition or
 * about one entry.
 *
 * The last stage of the data path (README "How the code is laid out"): it
 * reads finished results (bracket/, tow_bracket.h) and the entries' verdicts
 * (entry/, tow_entry.h) and turns them into text. It never changes a result.
 *   report.c        results.json and bracket.txt
 *   report_html.c   index.html: bracket, legend, placements, provenance,
 *                   the match viewer and an entry report per entrant
 *   entry_data.c    an entry's page data and tables, from its study (study/)
 *   entry_report.c  `tow report`'s page and lab-report draft for one entry
 *   view_page.c     `tow view`'s page: any motion file in the match viewer
 *   entry_run.c     `tow report` as one call: load, study, write
 *   publish.c       a competition's output folder: plays it (bracket/),
 *                   studies every entrant (study/) and writes matches/,
 *                   entries/, bracket.txt, index.html, results.json
 * Nothing here simulates or plays a match: what a page shows is computed
 * before it is rendered (bracket/ and study/), on every process of tow-mpi.
 *   names.c         the one naming of rounds and the one rounding of
 *                   positions, used by every output and the terminal
 *   page/           the page's script and style, compiled in (scripts/embed-pages)
 * Nothing here depends on timing or thread count except the date, which
 * stands on a line of its own (and follows SOURCE_DATE_EPOCH when set). */
#ifndef TOW_REPORT_H
#define TOW_REPORT_H

#include <stddef.h>
#include <stdio.h>

#include "tow_bracket.h"
#include "tow_entry.h"
#include "tow_rules.h"
#include "tow_study.h"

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
    const tow_study *studies;        /* one per entry (tow_study_entries: its curves, and its
                                        body and sweeps against the house muscle), read by the
                                        page's entry data and reports; NULL: names only */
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

/* Entry reports (their studies' bodies) are on the page up to this many
 * entrants (each adds ~10 kB and about twenty short simulations to study). */
#define TOW_REPORT_MAX_ENTRY_REPORTS 256

/* The self-contained page (caller frees). Entry reports when rep->field and
 * rep->studies are set and there are at most TOW_REPORT_MAX_ENTRY_REPORTS
 * entrants. */
char *tow_report_html(const tow_report *rep);

/* ---- The student's notes (notes.c) ---- */

#define TOW_NOTES_SECTIONS 4        /* Introduction, Methods, Results, Discussion */
#define TOW_NOTES_MAX_BYTES (1L << 20) /* largest notes file read, bytes */

/* NOTES.md split into the lab report's sections by its # and ## headings
 * (their first word, numbering and case aside: introduction, methods,
 * results, discussion or conclusion); other headings and their text stay
 * in the section they follow, text before any heading is the
 * Introduction's. */
typedef struct {
    const char *path;           /* the file (not owned) */
    char *section[TOW_NOTES_SECTIONS]; /* Markdown of each section without its heading
                                   (owned), NULL when the notes have none */
    int line[TOW_NOTES_SECTIONS]; /* line of each section's heading, 0 if none */
    int kept_headings;          /* # or ## headings that name no section (kept as text) */
} tow_report_notes;

int tow_report_notes_read(const char *path, tow_report_notes *out, tow_diag_list *diag);
void tow_report_notes_free(tow_report_notes *n);
int tow_report_notes_words(const tow_report_notes *n); /* words of every section */

/* ---- One entry's report (entry_report.c, entry_run.c) ---- */

/* What one entry's pages read. */
typedef struct {
    const tow_entry *entry;          /* the entry's verdict and model (built) */
    const tow_bracket_entry *me;     /* it as a competition entry (id, muscle) */
    const tow_study *study;          /* its study: body, and matches house first */
    const char *entry_file_link;     /* link to the .msl from the page, or NULL */
    const tow_rules *rules;          /* limits to show, or NULL */
    const char *rules_sha256;        /* provenance, or NULL */
    const char *date_utc;            /* when, or NULL */
    const char *command_line;        /* as typed, or NULL */
    const char *mot_dir;             /* folder (relative to the page) where the matches'
                                        .mot files are written, or NULL for none */
    const tow_report_notes *notes;   /* the student's text for the draft's sections, or
                                        NULL: "To write" boxes */
    const tow_ratio_study *lab_iso;  /* lab VII-C.1 and VII-C.2 as the handout runs them
                                        (tow_study_lab_ratios), or NULL */
    const tow_ratio_study *lab_isok;
    char *const *figure_svg;         /* the draft's figure files as SVG text
                                        (REPORT_LAB_FIGURES of them, entries may be NULL),
                                        or NULL: none */
    const char *figure_dir;          /* folder (relative to the draft) of their PNG files */
} tow_entry_report_input;

/* The student's page (report.html) and the lab-report draft
 * (lab_report.html): caller frees; NULL on memory failure. */
char *tow_entry_report_html(const tow_entry_report_input *in);
char *tow_entry_report_lab_html(const tow_entry_report_input *in);

/* The draft as Markdown (lab_report.md, the source of the DOCX): the same
 * sections, the student's notes as written, tables as pipe tables, the
 * figures as in->figure_dir's PNG files. Caller frees; NULL on memory
 * failure. */
char *tow_entry_report_lab_md(const tow_entry_report_input *in);

/* How one match ended for side (0 left, 1 right), as `tow report` says it:
 * "won", "lost", "tie, won on tie-break seed" (a tie: |x(1)| <= 1e-6 m, and
 * the tie-break that decided), "lost on tie-break failure" (the failure
 * rule). Returns buf (64 bytes are enough). */
const char *tow_report_result_text(const tow_match_result *r, int side, char *buf, size_t size);

/* `tow report ENTRY.msl --out DIR` as one call. */
typedef struct {
    const char *entry_path;          /* ENTRY.msl (or FILE.msl:NAME) */
    const char *out_dir;             /* the output folder (created one level deep) */
    const tow_rules *rules;          /* the entry is judged by these (required) */
    const char *house_path;          /* the house muscle; NULL: the shipped one */
    const char *against_dir;         /* opponents besides the house muscle (its legal .msl
                                        files, at most TOW_REPORT_OPPONENTS_MAX); NULL: the
                                        shipped sample entries beside the rules */
    int threads;                     /* matches played in parallel (>= 1) */
    const char *command_line;        /* as typed, for the provenance; NULL: none */
    int pdf;                         /* 1: print lab_report.pdf (headless Chromium,
                                        plot/'s pdf_print); 0: no PDF */
    int md, docx;                    /* 1: write lab_report.md / lab_report.docx (pandoc
                                        from the .md, which is then written too) */
    const char *notes_path;          /* NOTES.md: the student's sections, or NULL */
} tow_entry_report_options;

#define TOW_REPORT_TEXT_PAGES_MAX 2  /* the lab: at most two pages of text besides figures */

#define TOW_REPORT_OPPONENTS_MAX 32  /* sample entries used as opponents at most */

/* What it did, for the front end to print. */
typedef struct {
    int status;                      /* 0 written; 1 a file could not be written or the PDF
                                        not printed (pdf_failed); 2 an entry or house file
                                        that cannot be used */
    tow_entry entry;                 /* the entry's verdict; built when it could be simulated
                                        (an illegal entry is built without rules) */
    tow_bracket_entry me;            /* it as a competition entry */
    tow_study study;                 /* its study: matches against the house muscle first,
                                        then the opponents (trajectories thinned) */
    int pdf_failed;                  /* 1: the pages are written, the PDF is not */
    int docx_failed;                 /* 1: the pages are written, the DOCX is not (pandoc) */
    int pdf_pages;                   /* pages of lab_report.pdf (0: not printed) */
    int text_pages;                  /* pages of its text alone: the draft printed without
                                        figures, tables, references and appendix (0: not
                                        measured); over TOW_REPORT_TEXT_PAGES_MAX the lab's
                                        limit is broken */
    int notes_words;                 /* words of the student's notes (0: none) */
    tow_report_notes notes;          /* the notes read (owned) */
    tow_ratio_study lab_iso, lab_isok; /* the VII-C experiments of the draft (owned) */
    char entry_name[256];            /* the entry file's name (DIR/NAME is its copy) */
    tow_diag_list diag;              /* errors and warnings, in order */
    tow_opponents opponents;         /* the house muscle, then the sample entries played
                                        (owned) */
} tow_entry_report_result;

/* Load the entry (with the rules; an illegal one is built without them so
 * the page shows how it would play), the house muscle (tow_house_load) and
 * the opponents, study the entry (tow_study_entry: its body and every match
 * through the match seam), and write DIR/report.html, lab_report.html,
 * lab_report.pdf, ENTRY.msl and matches/vs-ID.mot. Under tow-mpi every
 * process studies, the root alone writes. Always fills out (free it with
 * tow_entry_report_result_free). Returns out->status. */
int tow_entry_report_run(const tow_entry_report_options *opt, tow_entry_report_result *out);
void tow_entry_report_result_free(tow_entry_report_result *r);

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

/* ---- `tow view` (view_page.c) ---- */

#define TOW_VIEW_MAX_FILES 16       /* motion files in one page */

/* The motion viewer page of motions m[0 .. n-1] read from paths (caller
 * frees; NULL on memory failure). */
char *tow_view_html(const tow_motion *m, const char *const *paths, int n);

/* `tow view` as one call: read paths[0 .. n-1] as motions
 * (tow_mot_read_motion), write the page to out_path (an existing file kept
 * as NAME.~N~ unless force). Messages to err. 0 written, 1 the page could
 * not be written, 2 a file cannot be read as a motion or n out of range. */
int tow_view_write(const char *const *paths, int n, const char *out_path, int force, FILE *err);

/* What the live editor is told after a change (try_json.c): `tow check
 * --json`'s object for the entry plus "text" (edited_text, when not NULL:
 * the file as the edits left it), "design" (every variable with value,
 * unit, line, slider_min/max, legal_min/max), "excitation" (format, line,
 * points) and "matches" (opponent, x1_m, x1_mm, pull_m, winner, won,
 * tiebreak, certain, ok; the first with its "trajectory" {t, x, a, l, f}
 * and both "entries" as the match viewer reads them). An illegal entry has
 * "matches": [] (and "design": [] when it does not even build). Caller frees; NULL when out of memory. */
char *tow_try_json(const tow_try *t, const char *edited_text);

#endif
