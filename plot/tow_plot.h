/* tow_plot.h - pictures and printouts made by other programs: figures
 * through gnuplot (plot_render.c; columns.c lays out columns of tables
 * against time) and pages printed to PDF by headless
 * Chromium (pdf_print.c). Both run their program as a subprocess and check
 * its exit status, so a missing program is an error with a message, never a
 * silently absent figure. */
#ifndef TOW_PLOT_H
#define TOW_PLOT_H

/* plot_render.h - figures through gnuplot, shared by `tow plot` and the
 * experiments. The caller writes its data into a private temporary folder
 * and a gnuplot script body (plot commands only); plot_render adds the
 * terminals and runs gnuplot once for PREFIX.png (pngcairo) and PREFIX.svg.
 *
 * gnuplot runs as a subprocess (posix_spawnp of $TOW_GNUPLOT, default
 * "gnuplot") and its exit status is checked, so a broken script or a missing
 * program is an error with a message, never a silently absent figure. */

#include <stddef.h>
#include <stdio.h>

#include "tow_util.h"

typedef struct {
    const char *cmd;            /* subcommand name for messages ("plot", "isometric") */
    char dir[256];              /* temporary folder for data files and the script */
    int keep;                   /* 1: leave dir in place (set when gnuplot failed) */
} plot_session;

/* Create the temporary folder. 0, or -1 after printing why. */
int plot_begin(plot_session *s, const char *cmd);

/* Path of a file NAME inside the session folder (into buf of size n). */
void plot_path(const plot_session *s, const char *name, char *buf, size_t n);

/* Print s as a gnuplot single-quoted string literal ('' doubles a quote). */
void plot_quote(FILE *out, const char *s);

/* Where a figure goes. gnuplot draws into the session's temporary folder;
 * the files are then written the project's one way (util/): into an output
 * folder (atomic, confined, in its manifest) or as files the user named
 * (atomic, an existing one kept as NAME.~N~ unless the policy says). */
typedef struct {
    tow_outdir *dir;            /* write NAME.png and NAME.svg into this folder; or NULL: */
    tow_replace_policy policy;  /* write PREFIX.png and PREFIX.svg with this policy */
} plot_dest;

/* Render body to name.png and name.svg, width x height pixels (name is a
 * file name in dest->dir, or a path prefix without dest->dir). body is
 * gnuplot commands that draw one figure (multiplot allowed); it runs once
 * per terminal after a `reset`. Backups made are reported on stderr. 0, or
 * -1 after printing what went wrong and what to do. */
int plot_render(plot_session *s, const char *name, const plot_dest *dest, int width, int height,
                const char *body);

/* A PREFIX the user gave as a file name: a trailing ".png" or ".svg" is
 * taken off in place, so `--out fig.png` writes fig.png and fig.svg, not
 * fig.png.png. */
void plot_strip_extension(char *prefix);

/* The project's line colours, as gnuplot `set linetype` commands for line
 * types 1 to PLOT_PALETTE_SIZE: dark, saturated colours that read on white
 * and stay apart in greyscale (no pale yellow); a figure whose curves must
 * also be told apart in print adds markers or dashes. */
#define PLOT_PALETTE_SIZE 8
void plot_palette(FILE *out);

/* Remove the temporary folder (unless keep). */
void plot_end(plot_session *s);

/* A whole figure the one way: a session, its data files written by data(),
 * the script by body() (it names the data files by their paths), rendered
 * as for plot_render, the session removed. */
#define PLOT_FIGURE_FILES_MAX 8
typedef struct {
    const char *cmd;            /* for messages ("tow CMD: ...") */
    int width_px, height_px;    /* the figure's size */
    int file_count;             /* data files, 1 to PLOT_FIGURE_FILES_MAX */
    const char *files[PLOT_FIGURE_FILES_MAX]; /* their names in the session folder */
    int (*data)(FILE *const *out, const void *ctx); /* write them (open for writing, closed
                                   and checked afterwards); 0 or -1 */
    void (*body)(FILE *out, const char *const *paths, const void *ctx); /* the script */
    const void *ctx;            /* passed to both */
} plot_figure;

/* Make fig as name (see plot_render). 0, or after printing why -1 when
 * gnuplot or the figure's files failed, -2 when the data or the script
 * could not be written. */
int plot_figure_render(const plot_figure *fig, const char *name, const plot_dest *dest);

/* pdf_print.h - a page printed to PDF by headless Chromium (`tow report`'s
 * lab-report draft). Chromium runs as a subprocess ($TOW_CHROMIUM, else
 * chromium, else chromium-browser) with a fresh profile, no network
 * services, and a time limit; its exit status and its output are checked. */


/* Print the page at html_path (an absolute path) to a PDF; *pdf receives the
 * bytes (caller frees), *len their number. 0, or -1 after printing why
 * (prefixed "tow CMD:") and what to do. */
int pdf_print(const char *cmd, const char *html_path, char **pdf, long *len);

/* doc_convert.c - a Markdown file converted by pandoc ($TOW_PANDOC, else
 * pandoc; Debian package pandoc) to format ("docx"), images found under
 * resource_dir. Raw HTML and TeX in the Markdown stay text. *out receives
 * the bytes (caller frees), *len their number. 0, or -1 after printing why
 * (prefixed "tow CMD:") and what to do. */
int doc_convert(const char *cmd, const char *md_path, const char *resource_dir,
                const char *format, char **out, long *len);

/* ---- Columns of tables against time, in panels (columns.c) ---- */

/* A table of time series as read from a file (a .mot: engine/motion.c reads
 * it): column names and a row-major table. Not owned: pointers into the
 * caller's data. */
typedef struct {
    const char *path;           /* where it came from (keys, titles, messages) */
    const char *title;          /* its name line, or NULL */
    int column_count;
    char **columns;             /* column names */
    int row_count;
    const double *values;       /* row_count x column_count */
    int in_degrees;             /* angles in degrees (a Storage file's inDegrees=yes) */
} plot_table;

#define PLOT_COLUMNS_MAX_TABLES 8   /* tables overlaid in one figure */
#define PLOT_COLUMNS_WIDTH_PX 900   /* default figure width */
#define PLOT_COLUMNS_PANEL_HEIGHT_PX 260 /* default height per panel ... */
#define PLOT_COLUMNS_MIN_HEIGHT_PX 450   /* ... and at least this */

/* How one column is drawn: which panel (columns with one axis share one),
 * how its values are scaled, its colour group and its place in the
 * default figure. Axis and title must outlive the figure (literals). */
typedef struct {
    const char *axis;           /* y axis label with unit */
    const char *title;          /* the title of its panel */
    double scale;               /* plotted value = column value x scale (m -> mm) */
    int unit_range;             /* 1: values in [0, 1]: a little room beyond the frame */
    int steps;                  /* 1: drawn as steps (it steps where its rows step) */
    int black;                  /* 1: drawn in black when it has no group */
    char group[160];            /* curves of one group share a colour ("": none) */
    int default_order;          /* position in the default figure, 1 to
                                   PLOT_COLUMNS_MAX_ORDER; 0: not in it */
} plot_column_style;

#define PLOT_COLUMNS_MAX_ORDER 16

typedef void (*plot_column_style_fn)(const plot_table *t, int column, plot_column_style *out);

typedef struct {
    const char *columns;        /* "a,b,c": the columns to plot (each in some table), or NULL
                                   for the default figure */
    const char *x_column;       /* the abscissa: a column every table has (Plot Maker's "x
                                   variable": force against fiber length ...), or NULL:
                                   time (the first column when a table has no "time") */
    const char *title;          /* figure title, or NULL: from the subject and the files */
    int width_px, height_px;    /* figure size, 0: the defaults above */
    plot_column_style_fn style; /* what each column is; NULL: every one a plain value */
    const char *subject;        /* what the first table shows, for the default title
                                   ("a (left) vs b (right)"), or NULL */
} plot_columns_options;

typedef struct {
    int width_px, height_px;    /* the figure's size */
    int panels;                 /* panels drawn */
} plot_columns_size;

/* Plot the columns of tables[0 .. n-1] (at most PLOT_COLUMNS_MAX_TABLES)
 * against time (or o->x_column, scaled and labelled by its style) as PREFIX.png and PREFIX.svg (dest as for plot_render);
 * messages are `tow plot`'s. Returns 0 (size filled), 1 when gnuplot or the
 * files failed, 2 when the call cannot be drawn (a column no table has, an
 * x column one table lacks (the message lists that table's columns), too
 * many kinds of quantity), after printing why. */
int plot_columns(const plot_table *tables, int n, const plot_columns_options *o,
                 const char *prefix, const plot_dest *dest, plot_columns_size *size);

#endif
