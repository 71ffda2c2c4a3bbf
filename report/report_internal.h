/* report_internal.h - shared by the files of report/ (not public). */
#ifndef TOW_REPORT_INTERNAL_H
#define TOW_REPORT_INTERNAL_H

#include "tow_experiment.h"
#include "tow_report.h"
#include "tow_util.h"

#include <jansson.h>
#include <stddef.h>

json_t *jstr(const char *s);    /* string from untrusted bytes (cleaned to UTF-8) */
json_t *jnum(double v);         /* number, null when not finite */

/* The results.json object of one match. */
json_t *report_match_json(const tow_report *rep, const tow_bracket_match *m);

/* ---- HTML pieces (html.c) ---- */

/* Untrusted s, cleaned and HTML-escaped (also safe in attributes): util's
 * tow_html_escape, which keeps newlines and tabs (a file's lines). */
void html_esc(tow_strbuf *b, const char *s);

/* <!DOCTYPE> to <body>: charset, the Content Security Policy (no network),
 * the title and the page's style sheet. */
void html_head(tow_strbuf *b, const char *title);

/* The data element (JSON with '<', '>' and '&' as \u escapes, so no name
 * can end the script element) and the one script element holding every
 * module of report/page/, then </body></html>. Takes root (decref'd). */
void html_tail(tow_strbuf *b, json_t *root);

/* The match viewer's markup (viewer.js fills it): a select of the matches
 * (labels[i] for match i of the page data), charts, the animation. */
void html_viewer(tow_strbuf *b, const char *const *labels, int count);

/* ---- One entry's analysis (entry_analysis.c) ---- */

#define REPORT_SWEEP_POINTS 9       /* values per sensitivity sweep */
#define REPORT_SWEEP_COUNT 2        /* fiber length (volume kept), tendon slack length */
#define REPORT_CURVE_SAMPLE_S 0.005 /* samples of the body curves in the page */

typedef struct {
    tow_sweep_param param;          /* which parameter */
    int n;                          /* values */
    double value[REPORT_SWEEP_POINTS];   /* the parameter, in tow_sweep_param_unit */
    double margin_m[REPORT_SWEEP_POINTS];/* -x(1) against the opponent, m */
    double submitted;               /* the entry's own value */
} report_sweep;

typedef struct {
    int ok;                         /* 1 when every run below finished */
    tow_sim_result iso;             /* block held at x = 0, full excitation, 1 s */
    tow_sim_result isok;            /* block from -0.05 m at +0.1 m/s, full excitation, 1 s */
    double iso_t90_s;               /* first time the isometric force reaches 90 % of its
                                       largest value in the run, s (NAN if never) */
    double isok_peak_N;             /* largest isokinetic force, N */
    double isok_peak_time_s;        /* when, s */
    double submitted_margin_m;      /* the entry as submitted against the opponent, m */
    int sweep_count;                /* sweeps run (0 without an opponent) */
    report_sweep sweeps[REPORT_SWEEP_COUNT];
} report_analysis;

/* The fiber lengths over l0 between which the active force-length curve is
 * above zero: lo, hi (NAN, NAN if never). */
void report_active_range(const tow_muscle *m, double *lo, double *hi);

/* Run the entry's experiments: its body isometric and isokinetic (passive
 * force off, tournament conditions), and with an opponent the sweeps of
 * fiber length (volume kept) and tendon slack length over the rules' range
 * (or +-50 % without rules). Always fills out; free with report_analysis_free. */
void report_analyse(const tow_muscle *m, const tow_muscle *opponent, const tow_rules *rules,
                    report_analysis *out);
void report_analysis_free(report_analysis *a);

/* The page data of an entry: id, muscle, seed, l0, fal, exc, and report
 * (the analysis) when a is not NULL. */
json_t *report_entry_json(const char *id, const tow_muscle *m, int seed, const char *path_text,
                          const report_analysis *a, const char *opponent);

/* Static tables of an entry: parameters, and every rule with value, limits and
 * verdict (check may be NULL). */
void report_entry_tables(tow_strbuf *b, const tow_muscle *m, const tow_check_report *check);

/* The sample trajectory of a match in the page data (5 ms copy). */
void report_trajectory_json(json_t *o, const tow_trajectory *tr);

/* ---- The bracket (bracket_html.c) ---- */

void report_bracket_html(tow_strbuf *b, const tow_report *rep);

#endif
