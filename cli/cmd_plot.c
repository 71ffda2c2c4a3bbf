/* cmd_plot.c - `tow plot`: columns of any OpenSim .mot against time, as PNG
 * and SVG through gnuplot.
 *
 * Columns are read with tow_mot_read, so any Storage file works, not only
 * ours. They are grouped into panels by the quantity their name says
 * (x -> block translation in m, NAME_force -> tendon force in N, ...), one
 * panel per quantity, because curves sharing an axis must share a unit.
 * Without --columns a tug-of-war motion gives the lab's Figure 3:
 * (a) activations, (b) block translation, (c) muscle forces. */
#include "cli_util.h"
#include "commands.h"
#include "plot_render.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_PANELS 8
#define PLOT_WIDTH_PX 900       /* default figure width */
#define PANEL_HEIGHT_PX 300     /* default height per panel ... */
#define MIN_HEIGHT_PX 450       /* ... and at least this */

static void usage(FILE *out)
{
    fprintf(out,
          "usage: tow plot FILE.mot [--columns a,b,...] [--out PREFIX] [--size WxH] [--title T]\n"
          "Plot columns of an OpenSim motion file against time to PREFIX.png and\n"
          "PREFIX.svg with gnuplot (Debian: gnuplot-nox; $TOW_GNUPLOT overrides the program).\n\n"
          "Without --columns, a tug-of-war motion (tow simulate) gives the lab's Figure 3:\n"
          "(a) activations (solid) and excitations (dashed), (b) block translation x,\n"
          "(c) muscle (tendon) forces; any other file gets every column.\n"
          "Columns share a panel when they share a quantity: x (m), x_dot (m/s),\n"
          "NAME_excitation and NAME_activation (0..1), NAME_activation_dot (1/s),\n"
          "NAME_fiber_length (m), NAME_force (N); any other column goes into a panel\n"
          "of its own kind 'value' (in degrees when the file says inDegrees=yes).\n\n"
          "options:\n"
          "  --columns a,b,... columns to plot (names as in the file's header)\n"
          "  --out PREFIX      output name without extension (default: FILE without .mot)\n"
          "  --size WxH        pixels (default %d wide, %d per panel, at least %d high)\n"
          "  --title T         figure title (default: the file's name line)\n\n"
          "Exit status: 0 written; 1 gnuplot failed; 2 a wrong call or a file that\n"
          "cannot be read.\n",
          PLOT_WIDTH_PX, PANEL_HEIGHT_PX, MIN_HEIGHT_PX);
}

/* A quantity: which columns it covers, its axis label and panel title. */
typedef struct {
    const char *name;           /* exact column name, or NULL to match by suffix */
    const char *suffix;         /* column name ending (when name is NULL) */
    const char *axis;           /* y axis label with unit */
    const char *title;          /* panel title */
    int default_plot;           /* 1: part of the default tug-of-war figure */
} quantity;

/* Order is the panel order of the default figure; _activation_dot must
 * come before _activation so the longer suffix wins. */
static const quantity quantities[] = {
    {NULL, "_activation_dot", "activation rate (1/s)", "activation rates", 0},
    {NULL, "_activation", "activation, excitation (0..1)", "activations", 1},
    {NULL, "_excitation", "activation, excitation (0..1)", "activations", 1},
    {"x", NULL, "x (m)", "block translation", 1},
    {"x_dot", NULL, "x_dot (m/s)", "block velocity", 0},
    {NULL, "_fiber_length", "fiber length (m)", "fiber lengths", 0},
    {NULL, "_force", "tendon force (N)", "muscle forces", 1},
};
#define NQ ((int)(sizeof quantities / sizeof quantities[0]))
#define Q_OTHER NQ              /* a column no quantity names */

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n > k && !strcmp(s + n - k, suffix);
}

static int quantity_of(const char *column)
{
    for (int q = 0; q < NQ; q++)
        if (quantities[q].name ? !strcmp(column, quantities[q].name)
                               : ends_with(column, quantities[q].suffix))
            return q;
    return Q_OTHER;
}

/* The muscle a per-muscle column belongs to ("muscle_2" of "muscle_2_force"),
 * so one muscle keeps one colour across panels. Copies into buf; "" if none. */
static void muscle_of(const char *column, int q, char *buf, size_t n)
{
    buf[0] = '\0';
    if (q < NQ && !quantities[q].name) {
        size_t len = strlen(column) - strlen(quantities[q].suffix);
        snprintf(buf, n, "%.*s", (int)len, column);
    }
}

typedef struct {
    const char *file;           /* the .mot */
    const char *columns;        /* --columns text, or NULL */
    const char *prefix;         /* --out, or NULL */
    const char *title;          /* --title, or NULL */
    int width_px, height_px;    /* --size, 0 = default */
} plot_args;

static int parse(int argc, char **argv, plot_args *a)
{
    static const struct option opts[] = {
        {"columns", required_argument, NULL, 'c'},
        {"out", required_argument, NULL, 'o'},
        {"title", required_argument, NULL, 't'},
        {"size", required_argument, NULL, 's'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(a, 0, sizeof *a);
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        const char *v = optarg;
        switch (c) {
        case 'h': usage(stdout); return 1;
        case 'c': a->columns = v; break;
        case 'o': a->prefix = v; break;
        case 't': a->title = v; break;
        case 's': {
            char *end;
            long w = strtol(v, &end, 10), h = 0;
            if (*end == 'x')
                h = strtol(end + 1, &end, 10);
            if (*end || w < 100 || h < 100 || w > 10000 || h > 10000) {
                fprintf(stderr, "tow plot: --size expects WIDTHxHEIGHT in pixels, each from "
                                "100 to 10000 (e.g. 900x900), found '%s'\n", v);
                return -1;
            }
            a->width_px = (int)w;
            a->height_px = (int)h;
            break;
        }
        default:
            cli_bad_option("plot", c, argc, argv);
            return -1;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (!a->file) {
            a->file = argv[i];
        } else {
            fprintf(stderr, "tow plot: one motion file at a time, found a second: '%s'\n",
                    argv[i]);
            return -1;
        }
    }
    if (!a->file) {
        usage(stderr);
        return -1;
    }
    return 0;
}

/* Choose the columns: --columns, else the default figure, else all but time.
 * Fills sel (column indices) and returns their count, or -1 on a bad name. */
static int select_columns(const plot_args *a, const tow_mot_table *t, int time_col, int *sel)
{
    int n = 0;
    if (a->columns) {
        char *list = strdup(a->columns), *save = NULL;
        if (!list)
            return -1;
        for (char *name = strtok_r(list, ",", &save); name; name = strtok_r(NULL, ",", &save)) {
            int c = tow_mot_column(t, name);
            if (c < 0) {
                fprintf(stderr, "tow plot: %s has no column '%s'; its columns are:", a->file, name);
                for (int k = 0; k < t->column_count; k++)
                    fprintf(stderr, " %s", t->columns[k]);
                fputc('\n', stderr);
                free(list);
                return -1;
            }
            if (n == 4 * t->column_count) {
                fprintf(stderr, "tow plot: --columns lists too many names (at most %d)\n", n);
                free(list);
                return -1;
            }
            sel[n++] = c;
        }
        free(list);
        if (n == 0)
            fprintf(stderr, "tow plot: --columns lists no column\n");
        return n ? n : -1;
    }
    /* The default figure, panel by panel in quantity order. */
    for (int q = 0; q < NQ; q++)
        if (quantities[q].default_plot)
            for (int c = 0; c < t->column_count; c++)
                if (c != time_col && quantity_of(t->columns[c]) == q)
                    sel[n++] = c;
    if (n > 0)
        return n;
    for (int c = 0; c < t->column_count; c++)
        if (c != time_col)
            sel[n++] = c;
    if (n == 0)
        fprintf(stderr, "tow plot: %s has no column to plot besides time\n", a->file);
    return n ? n : -1;
}

/* Panels: one per distinct axis label, in the order the columns come. */
typedef struct {
    const char *axis;           /* y axis label (with unit) */
    const char *title;          /* panel title */
    int count;                  /* columns in this panel */
    int members[64];            /* positions in the selection */
} panel;

static const char *other_axis(const tow_mot_table *t)
{
    return t->in_degrees ? "value (deg where angular)" : "value";
}

static int make_panels(const tow_mot_table *t, const int *sel, int nsel, panel *p)
{
    int np = 0;
    for (int s = 0; s < nsel; s++) {
        int q = quantity_of(t->columns[sel[s]]);
        const char *axis = q < NQ ? quantities[q].axis : other_axis(t);
        const char *title = q < NQ ? quantities[q].title : "other columns";
        int k = 0;
        while (k < np && strcmp(p[k].axis, axis))
            k++;
        if (k == np) {
            if (np == MAX_PANELS) {
                fprintf(stderr, "tow plot: at most %d kinds of quantity in one figure; "
                                "plot the others with a second --columns\n", MAX_PANELS);
                return -1;
            }
            p[np].axis = axis;
            p[np].title = title;
            p[np].count = 0;
            np++;
        }
        if (p[k].count == (int)(sizeof p[k].members / sizeof p[k].members[0])) {
            fprintf(stderr, "tow plot: too many columns in one panel (at most 64)\n");
            return -1;
        }
        p[k].members[p[k].count++] = s;
    }
    return np;
}

/* Data file for gnuplot: abscissa then the selected columns. */
static int write_data(const char *path, const tow_mot_table *t, int time_col, const int *sel,
                      int nsel)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    for (int r = 0; r < t->row_count; r++) {
        const double *row = t->values + (size_t)r * t->column_count;
        fprintf(f, "%.12g", row[time_col]);
        for (int s = 0; s < nsel; s++)
            fprintf(f, " %.12g", row[sel[s]]);
        fputc('\n', f);
    }
    return fclose(f);
}

static char *make_body(const plot_args *a, const tow_mot_table *t, int time_col, const int *sel,
                       const panel *p, int np, const char *data)
{
    char *body = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&body, &size);
    if (!f)
        return NULL;
    /* Muscles in order of first appearance, for stable colours. */
    char muscles[16][160];
    int nm = 0;
    const char *title = a->title ? a->title : t->title && *t->title ? t->title : a->file;
    fputs("set grid\nset autoscale xfix\nset key outside right top\n"
          "set lmargin at screen 0.10\nset rmargin at screen 0.72\n", f);
    fprintf(f, "set multiplot layout %d,1 title ", np);
    plot_quote(f, title);
    fputc('\n', f);
    for (int k = 0; k < np; k++) {
        fprintf(f, "set title '(%c) %s'\nset ylabel ", 'a' + k, p[k].title);
        plot_quote(f, p[k].axis);
        fputc('\n', f);
        if (k == np - 1) {
            fputs("set xlabel ", f);
            plot_quote(f, time_col == tow_mot_column(t, "time") ? "time (s)" : t->columns[time_col]);
            fputc('\n', f);
        } else {
            fputs("unset xlabel\n", f);
        }
        fputs("plot ", f);
        for (int j = 0; j < p[k].count; j++) {
            int s = p[k].members[j];
            const char *col = t->columns[sel[s]];
            int q = quantity_of(col);
            char m[160];
            muscle_of(col, q, m, sizeof m);
            int colour = 0;
            if (m[0]) {
                while (colour < nm && strcmp(muscles[colour], m))
                    colour++;
                if (colour == nm && nm < 16)
                    snprintf(muscles[nm++], sizeof muscles[0], "%s", m);
                colour++; /* gnuplot line types start at 1 */
            }
            if (j)
                fputs(", \\\n     ", f);
            plot_quote(f, data);
            fprintf(f, " using 1:%d with lines", s + 2);
            if (colour)
                fprintf(f, " lt %d", colour);
            else if (q < NQ && quantities[q].name)
                fputs(" lt -1", f); /* x, x_dot: the block, in black */
            if (q < NQ && !strcmp(quantities[q].suffix ? quantities[q].suffix : "", "_excitation"))
                fputs(" dt 2 lw 1", f);
            else
                fputs(" lw 2", f);
            fputs(" title ", f);
            plot_quote(f, col);
        }
        fputc('\n', f);
    }
    fputs("unset multiplot\n", f);
    if (fclose(f)) {
        free(body);
        return NULL;
    }
    return body;
}

int cmd_plot(int argc, char **argv)
{
    plot_args a;
    int rc = parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    tow_diag_list diag = {0};
    tow_mot_table t;
    memset(&t, 0, sizeof t);
    if (tow_mot_read(a.file, &t, &diag)) {
        tow_diag_print(&diag, stderr);
        tow_diag_free(&diag);
        tow_mot_free(&t);
        return 2;
    }
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    int status = 2;
    int *sel = NULL;
    char *body = NULL;
    plot_session ps;
    memset(&ps, 0, sizeof ps);
    char prefix[4096];
    if (a.prefix) {
        snprintf(prefix, sizeof prefix, "%s", a.prefix);
    } else {
        snprintf(prefix, sizeof prefix, "%s", a.file);
        char *dot = strrchr(prefix, '.'), *slash = strrchr(prefix, '/');
        if (dot && (!slash || dot > slash) && (!strcmp(dot, ".mot") || !strcmp(dot, ".sto")))
            *dot = '\0';
    }
    if (t.row_count < 1 || t.column_count < 2) {
        fprintf(stderr, "tow plot: %s has %d rows and %d columns; a plot needs at least one "
                        "row and a column besides time\n", a.file, t.row_count, t.column_count);
        goto out;
    }
    int time_col = tow_mot_column(&t, "time");
    if (time_col < 0)
        time_col = 0; /* not a Storage time series: the first column is the abscissa */
    sel = malloc((size_t)t.column_count * 4 * sizeof *sel + sizeof *sel);
    if (!sel)
        goto out;
    int nsel = select_columns(&a, &t, time_col, sel);
    if (nsel < 0)
        goto out;
    panel panels[MAX_PANELS];
    int np = make_panels(&t, sel, nsel, panels);
    if (np < 0)
        goto out;
    if (plot_begin(&ps, "plot"))
        goto out;
    char data[300];
    plot_path(&ps, "data.dat", data, sizeof data);
    if (write_data(data, &t, time_col, sel, nsel)) {
        fprintf(stderr, "tow plot: cannot write the plot data %s\n", data);
        goto out;
    }
    if (!(body = make_body(&a, &t, time_col, sel, panels, np, data))) {
        fprintf(stderr, "tow plot: out of memory\n");
        goto out;
    }
    int w = a.width_px ? a.width_px : PLOT_WIDTH_PX;
    int h = a.height_px ? a.height_px
                        : (np * PANEL_HEIGHT_PX > MIN_HEIGHT_PX ? np * PANEL_HEIGHT_PX
                                                                : MIN_HEIGHT_PX);
    if (plot_render(&ps, prefix, w, h, body)) {
        status = 1;
        goto out;
    }
    printf("wrote %s.png and %s.svg (%dx%d, %d panel%s)\n", prefix, prefix, w, h, np,
           np == 1 ? "" : "s");
    status = 0;
out:
    plot_end(&ps);
    free(body);
    free(sel);
    tow_mot_free(&t);
    return status;
}
