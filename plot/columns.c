/* columns.c - columns of time-series tables against time as one figure of
 * panels (tow_plot.h). What a column is (its axis, unit, scale, colour
 * group, place in the default figure) is the caller's: a style function
 * says it, so this file knows tables and panels, not what they hold.
 * Columns that share an axis share a panel, in the order they come; without
 * a column list the default figure is the columns a style places in it,
 * in that order, leaving out any that never changes. Several tables are
 * overlaid: one line style per table, one colour per group. */
#include "tow_plot.h"

#include <stdlib.h>
#include <string.h>

#define MAX_PANELS 8
#define PLOT_WIDTH_PX PLOT_COLUMNS_WIDTH_PX

static int table_column(const plot_table *t, const char *name)
{
    for (int i = 0; i < t->column_count; i++)
        if (strcmp(t->columns[i], name) == 0)
            return i;
    return -1;
}

/* One file with the columns chosen from it. */
typedef struct {
    const char *path;
    plot_table t;               /* (a copy of the caller's: pointers only) */
    int time_col;
    int nsel;
    int *sel;                   /* column indices */
    plot_column_style *style;   /* every column's, from the options' style function */
} plot_file;

/* Does column c change at all over the file? */
static int varies(const plot_table *t, int c)
{
    for (int r = 1; r < t->row_count; r++)
        if (t->values[(size_t)r * t->column_count + c] != t->values[c])
            return 1;
    return 0;
}

/* Choose the columns of one file: --columns (those it has), else the
 * default figure (columns that vary), else every column but time. */
static int select_columns(const plot_columns_options *a, plot_file *pf)
{
    const plot_table *t = &pf->t;
    int n = 0;
    pf->sel = malloc(((size_t)t->column_count + 1) * 4 * sizeof *pf->sel);
    if (!pf->sel)
        return -1;
    if (a->columns) {
        char *list = strdup(a->columns), *save = NULL;
        if (!list)
            return -1;
        for (char *name = strtok_r(list, ",", &save); name; name = strtok_r(NULL, ",", &save)) {
            int c = table_column(t, name);
            if (c >= 0 && n < 4 * t->column_count)
                pf->sel[n++] = c;
        }
        free(list);
        pf->nsel = n;
        return 0;
    }
    for (int order = 1; order <= PLOT_COLUMNS_MAX_ORDER; order++)
        for (int c = 0; c < t->column_count; c++)
            if (c != pf->time_col && pf->style[c].default_order == order && varies(t, c))
                pf->sel[n++] = c;
    if (n == 0)     /* no column in the default figure, or nothing moves: every column */
        for (int c = 0; c < t->column_count; c++)
            if (c != pf->time_col)
                pf->sel[n++] = c;
    pf->nsel = n;
    return 0;
}

/* The columns of a table, for a message: " a b c". */
static void list_columns(const plot_table *t)
{
    for (int k = 0; k < t->column_count; k++)
        fprintf(stderr, " %s", t->columns[k]);
    fputc('\n', stderr);
}

/* Every --columns name must be in at least one file. */
static int check_columns(const plot_columns_options *a, const plot_file *files, int nf)
{
    if (!a->columns)
        return 0;
    char *list = strdup(a->columns), *save = NULL;
    int rc = 0, n = 0;
    for (char *name = strtok_r(list, ",", &save); name && !rc; name = strtok_r(NULL, ",", &save)) {
        n++;
        int found = 0;
        for (int f = 0; f < nf; f++)
            found |= table_column(&files[f].t, name) >= 0;
        if (!found) {
            fprintf(stderr, "tow plot: %s has no column '%s'; its columns are:", files[0].path, name);
            list_columns(&files[0].t);
            rc = -1;
        }
    }
    free(list);
    if (!rc && n == 0) {
        fprintf(stderr, "tow plot: --columns lists no column\n");
        rc = -1;
    }
    return rc;
}

/* Panels: one per distinct axis label, in the order the columns come. */
typedef struct {
    const char *axis;           /* y axis label (with unit) */
    const char *title;          /* panel title */
    int unit_range;             /* its values lie in [0, 1] */
} panel;

static int panel_of(panel *p, int *np, const plot_file *pf, int c)
{
    const char *axis = pf->style[c].axis;
    int k = 0;
    while (k < *np && strcmp(p[k].axis, axis))
        k++;
    if (k == *np) {
        if (*np == MAX_PANELS) {
            fprintf(stderr, "tow plot: at most %d kinds of quantity in one figure; plot the "
                            "others with a second --columns\n", MAX_PANELS);
            return -1;
        }
        p[k].axis = axis;
        p[k].title = pf->style[c].title;
        p[k].unit_range = pf->style[c].unit_range;
        (*np)++;
    }
    return k;
}

/* What a figure of columns draws from. */
typedef struct {
    const plot_columns_options *o;
    const plot_file *files;
    int nf;
    const panel *panels;
    int np;
} figure;

/* A data file per table for gnuplot: time then the selected columns, scaled. */
static int write_data(FILE *const *out, const void *ctx)
{
    const figure *fg = ctx;
    for (int fi = 0; fi < fg->nf; fi++) {
        const plot_file *pf = &fg->files[fi];
        const plot_table *t = &pf->t;
        for (int r = 0; r < t->row_count; r++) {
            const double *row = t->values + (size_t)r * t->column_count;
            fprintf(out[fi], "%.12g", row[pf->time_col] *
                                          (fg->o->x_column ? pf->style[pf->time_col].scale : 1.0));
            for (int s = 0; s < pf->nsel; s++)
                fprintf(out[fi], " %.12g", row[pf->sel[s]] * pf->style[pf->sel[s]].scale);
            fputc('\n', out[fi]);
        }
    }
    return 0;
}

static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* The figure's title: the one given, else the muscles and the file(s). */
static void figure_title(const plot_columns_options *a, const plot_file *files, int nf,
                         char *title, size_t size)
{
    const char *who = a->subject ? a->subject : "";
    if (a->x_column && !a->title) {
        plot_columns_options plain = *a;
        plain.x_column = NULL;
        figure_title(&plain, files, nf, title, size);
        size_t used = strlen(title);
        if (used < size)
            snprintf(title + used, size - used, ", against %s", a->x_column);
        return;
    }
    if (a->title)
        snprintf(title, size, "%s", a->title);
    else if (nf > 1)
        snprintf(title, size, "%s%s%s (solid) and %d more file%s (dashed, dotted ...)",
                 who, who[0] ? ": " : "", base_name(files[0].path), nf - 1, nf > 2 ? "s" : "");
    else if (who[0])
        snprintf(title, size, "%s (%s)", who, base_name(files[0].path));
    else
        snprintf(title, size, "%s", files[0].t.title && *files[0].t.title
                                        ? files[0].t.title : base_name(files[0].path));
}

/* Panel k's title, axis, range and (on the last) the time label. */
static void panel_header(FILE *f, const panel *p, int k, int np, const plot_file *files,
                         const plot_columns_options *o)
{
    fprintf(f, "set title '(%c) %s'\nset ylabel ", 'a' + k, p[k].title);
    plot_quote(f, p[k].axis);
    fputc('\n', f);
    /* 0..1 quantities get room beyond the frame, so a curve at 0 or 1
     * is not hidden by it. */
    if (p[k].unit_range)
        fputs("set yrange [-0.05:1.05]\n", f);
    else
        fputs("set autoscale y\n", f);
    if (k == np - 1) {
        /* The key below the time label, not on it. */
        fputs("set key below horizontal height 1\nset xlabel ", f);
        char xl[600];
        const plot_column_style *xs = &files[0].style[files[0].time_col];
        if (o->x_column && strcmp(xs->axis, "value") && strncmp(xs->axis, "value ", 6))
            snprintf(xl, sizeof xl, "%s: %s", o->x_column, xs->axis);
        else
            snprintf(xl, sizeof xl, "%s", files[0].time_col == table_column(&files[0].t, "time")
                                              ? "time (s)" : files[0].t.columns[files[0].time_col]);
        plot_quote(f, xl);
        fputc('\n', f);
    } else {
        fputs("unset xlabel\n", f);
    }
}

/* Muscles in order of first appearance over all files, for stable colours. */
typedef struct {
    char names[16][160];
    int count;
} palette;

/* The colour of a muscle (gnuplot line types start at 1); 0 for none. */
static int colour_of(palette *pal, const char *muscle)
{
    if (!muscle[0])
        return 0;
    int colour = 0;
    while (colour < pal->count && strcmp(pal->names[colour], muscle))
        colour++;
    if (colour == pal->count && pal->count < 16)
        snprintf(pal->names[pal->count++], sizeof pal->names[0], "%s", muscle);
    return colour + 1;
}

/* The plot command of one panel: every selected column on its axis. */
static void panel_curves(FILE *f, const plot_file *files, int nf, const panel *pk,
                         const char *const *data, palette *pal)
{
    fputs("plot ", f);
    int first = 1;
    for (int fi = 0; fi < nf; fi++) {
        const plot_file *pf = &files[fi];
        for (int s = 0; s < pf->nsel; s++) {
            const char *col = pf->t.columns[pf->sel[s]];
            const plot_column_style *st = &pf->style[pf->sel[s]];
            if (strcmp(st->axis, pk->axis))
                continue;
            int colour = colour_of(pal, st->group);
            if (!first)
                fputs(", \\\n     ", f);
            first = 0;
            plot_quote(f, data[fi]);
            fprintf(f, " using 1:%d with %s", s + 2, st->steps ? "steps" : "lines");
            if (colour)
                fprintf(f, " lt %d", colour);
            else if (st->black)
                fputs(" lt -1", f);
            fprintf(f, " dt %d lw 2 title ", fi + 1);
            char key[600];
            if (nf > 1)
                snprintf(key, sizeof key, "%s: %s", base_name(pf->path), col);
            else
                snprintf(key, sizeof key, "%s", col);
            plot_quote(f, key);
        }
    }
    fputc('\n', f);
}

static void make_body(FILE *f, const char *const *data, const void *ctx)
{
    const figure *fg = ctx;
    char title[1024];
    figure_title(fg->o, fg->files, fg->nf, title, sizeof title);
    plot_palette(f);
    /* Each panel's key below it, in rows (as the ratio overlays'), so the
     * panels keep the figure's width whatever the column names. */
    fputs("set grid\nset autoscale xfix\nset key below horizontal\n"
          "set lmargin at screen 0.10\nset rmargin at screen 0.96\n", f);
    fprintf(f, "set multiplot layout %d,1 title ", fg->np);
    plot_quote(f, title);
    fputc('\n', f);
    palette pal = {.count = 0};
    for (int k = 0; k < fg->np; k++) {
        panel_header(f, fg->panels, k, fg->np, fg->files, fg->o);
        panel_curves(f, fg->files, fg->nf, &fg->panels[k], data, &pal);
    }
    fputs("unset multiplot\n", f);
}

/* Without a style function every column is a value of its own kind. */
static void plain_style(const plot_table *t, int column, plot_column_style *out)
{
    memset(out, 0, sizeof *out);
    out->axis = t->in_degrees ? "value (deg where angular)" : "value";
    out->title = "other columns";
    out->scale = 1;
}

/* Every column's style. 0 or -1 (memory). */
static int styles(const plot_columns_options *o, plot_file *pf)
{
    if (!(pf->style = calloc((size_t)pf->t.column_count + 1, sizeof *pf->style)))
        return -1;
    for (int c = 0; c < pf->t.column_count; c++)
        (o->style ? o->style : plain_style)(&pf->t, c, &pf->style[c]);
    return 0;
}

/* Choose every table's columns and the panels they make. 0, or -1 after
 * printing why. */
static int layout(const plot_columns_options *o, plot_file *files, int nf, panel *panels, int *np)
{
    for (int fi = 0; fi < nf; fi++) {
        plot_file *pf = &files[fi];
        pf->time_col = table_column(&pf->t, o->x_column ? o->x_column : "time");
        if (pf->time_col < 0 && o->x_column) {
            fprintf(stderr, "tow plot: %s has no column '%s' for --x; its columns are:",
                    pf->path, o->x_column);
            list_columns(&pf->t);
            return -1;
        }
        if (pf->time_col < 0)
            pf->time_col = 0; /* not a Storage time series: the first column is the abscissa */
        if (styles(o, pf) || select_columns(o, pf)) {
            fprintf(stderr, "tow plot: out of memory\n");
            return -1;
        }
    }
    if (check_columns(o, files, nf))
        return -1;
    *np = 0;
    for (int fi = 0; fi < nf; fi++)
        for (int s = 0; s < files[fi].nsel; s++)
            if (panel_of(panels, np, &files[fi], files[fi].sel[s]) < 0)
                return -1;
    return 0;
}

/* The data files and the script, rendered. 0, or 1 (gnuplot) or 2 after printing why. */
static int draw(const plot_columns_options *o, const plot_file *files, int nf,
                const panel *panels, int np, const char *prefix, const plot_dest *dest,
                plot_columns_size *size)
{
    static const char *names[] = {"data0.dat", "data1.dat", "data2.dat", "data3.dat",
                                  "data4.dat", "data5.dat", "data6.dat", "data7.dat"};
    figure fg = {o, files, nf, panels, np};
    size->width_px = o->width_px ? o->width_px : PLOT_WIDTH_PX;
    size->height_px = o->height_px ? o->height_px
                                   : (np * PLOT_COLUMNS_PANEL_HEIGHT_PX > PLOT_COLUMNS_MIN_HEIGHT_PX
                                          ? np * PLOT_COLUMNS_PANEL_HEIGHT_PX
                                          : PLOT_COLUMNS_MIN_HEIGHT_PX);
    size->panels = np;
    plot_figure fig = {"plot", size->width_px, size->height_px, nf, {NULL}, write_data,
                       make_body, &fg};
    for (int fi = 0; fi < nf; fi++)
        fig.files[fi] = names[fi];
    int rc = plot_figure_render(&fig, prefix, dest);
    return rc == 0 ? 0 : rc == -1 ? 1 : 2;
}

int plot_columns(const plot_table *tables, int n, const plot_columns_options *o,
                 const char *prefix, const plot_dest *dest, plot_columns_size *size)
{
    plot_file files[PLOT_COLUMNS_MAX_TABLES];
    memset(files, 0, sizeof files);
    int nf = n < PLOT_COLUMNS_MAX_TABLES ? n : PLOT_COLUMNS_MAX_TABLES;
    for (int fi = 0; fi < nf; fi++) {
        files[fi].path = tables[fi].path;
        files[fi].t = tables[fi];
    }
    panel panels[MAX_PANELS];
    int np = 0;
    int rc = layout(o, files, nf, panels, &np) ? 2 : draw(o, files, nf, panels, np, prefix,
                                                          dest, size);
    for (int fi = 0; fi < nf; fi++) {
        free(files[fi].sel);
        free(files[fi].style);
    }
    return rc;
}
