/* report_internal.h - shared by the files of report/ (not public). */
#ifndef TOW_REPORT_INTERNAL_H
#define TOW_REPORT_INTERNAL_H

#include "tow_report.h"
#include "tow_util.h"

#include <jansson.h>
#include <stddef.h>

/* The results.json object of one match; NULL when out of memory. */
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

/* ---- One entry's page data (entry_data.c) ---- */

/* The page data of an entry: id, path, seed, then muscle, l0, fal and exc
 * from its shape (names only without a model or a shape), and report (its
 * study's body) when a is not NULL. Steps go through the builder j. */
json_t *report_entry_json(tow_json *j, const char *id, const tow_muscle *m, int seed,
                          const char *path_text, const tow_study_shape *shape,
                          const tow_study_body *a, const char *opponent);

/* Static tables of an entry: parameters, and every rule with value, limits and
 * verdict (check may be NULL). */
void report_entry_tables(tow_strbuf *b, const tow_muscle *m, const tow_check_report *check);

/* The sample trajectory of a match in the page data (its 5 ms copy) as
 * keys t, x, a, l, f of o. */
void report_trajectory_json(tow_json *j, json_t *o, const tow_trajectory *tr);

/* A section of the student's notes (Markdown) as the HTML draft shows it:
 * paragraphs, lists, headings (as h3 and below), **bold**, *italic*,
 * `code`, all text escaped (notes.c). */
void report_notes_html(tow_strbuf *b, const char *md);

/* ---- The lab-report draft's figures (lab_figures.c) ---- */

#define REPORT_LAB_FIGURES 6    /* Figure 3 against the house, isometric, isokinetic,
                                   sensitivity, then Figures 1 and 3 of the draft as pictures */
extern const char *const report_lab_figure_names[REPORT_LAB_FIGURES];

/* Draw the figures into figs (NAME.png and NAME.svg): the lab's Figure 3 of
 * house_mot (the match against the house muscle, muscles named left and
 * right; NULL: none), the VII-C overlays of iso and isok (NULL: none), the
 * sensitivity of st's body, and the draft's Figures 1 (st's house match,
 * st->matches[0], with its trajectory) and 3 (st's body runs of entry, the
 * entry's model) as pictures. svg[k] receives figure k's SVG text (caller
 * frees; NULL when not drawn). 0, or -1 after printing why. */
int report_lab_figures(tow_outdir *figs, const char *house_mot, const char *left,
                       const char *right, const tow_muscle *entry, const tow_study *st,
                       const tow_ratio_study *iso, const tow_ratio_study *isok, char **svg);

/* A figure of the HTML draft: the SVG as an image (a data: URI, so the page
 * stays one file), its caption (caller's markup), kept on one page. */
void report_figure_html(tow_strbuf *b, const char *svg, const char *alt, const char *caption);

/* ---- The bracket (bracket_html.c) ---- */

void report_bracket_html(tow_strbuf *b, const tow_report *rep);

/* A VII-C ratio study's table with its caption (entry_report.c), as HTML
 * (markdown 0) or as a Markdown pipe table (markdown 1): one layout of the
 * columns and their rounding for the draft's HTML/PDF and its .md/.docx. */
void report_ratio_table(tow_strbuf *b, const tow_ratio_study *st, const char *caption,
                            int markdown);

#endif
