/* mot_plot.c - motion files as figures (tow_sim.h): the files read back
 * (motion.c) and handed to plot/'s column figure, with what each column of
 * a motion is (SPEC 6: x, x_dot, NAME_excitation, NAME_activation, ...).
 *
 * Columns are grouped into panels by the quantity their name says
 * (x -> block translation in mm ... NAME_force -> tendon force in N), one
 * panel per quantity, because curves sharing an axis must share a unit.
 * Without --columns a tug-of-war motion gives the lab's Figure 3:
 * (a) activations, (b) block translation, (c) muscle forces, then
 * (d) excitations in a panel of their own, drawn as steps where they step
 * (a dashed line on top of an activation, or on the 0 and 1 of the frame,
 * could not be read). A column that never changes (x of an isometric run)
 * is left out of the default figure. One colour per muscle. */
#include "tow_sim.h"

#include <stdio.h>
#include <string.h>

/* A quantity: which columns it covers, its axis label and panel title. */
typedef struct {
    const char *name;           /* exact column name, or NULL to match by suffix */
    const char *suffix;         /* column name ending (when name is NULL) */
    const char *axis;           /* y axis label with unit */
    const char *title;          /* panel title */
    double scale;               /* plotted value = column value x scale (m -> mm) */
    int unit_range;             /* 1: values in [0, 1]: a little room beyond the frame */
    int default_plot;           /* position in the default figure (1-based), 0: not in it */
} quantity;

/* _activation_dot must come before _activation so the longer suffix wins. */
static const quantity quantities[] = {
    {NULL, "_activation_dot", "activation rate (1/s)", "activation rates", 1, 0, 0},
    {NULL, "_activation", "activation (0..1)", "activations", 1, 1, 1},
    {"x", NULL, "x (mm)", "block translation", 1000, 0, 2},
    {NULL, "_force", "tendon force (N)", "muscle forces", 1, 0, 3},
    {NULL, "_excitation", "excitation (0..1)", "excitations", 1, 1, 4},
    {"x_dot", NULL, "x_dot (m/s)", "block velocity", 1, 0, 0},
    {NULL, "_fiber_length", "fiber length (m)", "fiber lengths", 1, 0, 0},
};
#define NQ ((int)(sizeof quantities / sizeof quantities[0]))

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
    return NQ;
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

/* A motion column as plot/ draws it; a column no quantity names is a value
 * of its own kind. */
static void motion_style(const plot_table *t, int column, plot_column_style *out)
{
    const char *col = t->columns[column];
    int q = quantity_of(col);
    memset(out, 0, sizeof *out);
    if (q == NQ) {
        out->axis = t->in_degrees ? "value (deg where angular)" : "value";
        out->title = "other columns";
        out->scale = 1;
        return;
    }
    const quantity *k = &quantities[q];
    *out = (plot_column_style){.axis = k->axis, .title = k->title, .scale = k->scale,
                               .unit_range = k->unit_range, .default_order = k->default_plot,
                               .black = k->name != NULL,
                               .steps = k->suffix && !strcmp(k->suffix, "_excitation")};
    muscle_of(col, q, out->group, sizeof out->group);
}

/* The muscles of a motion, in order: "a" or "a (left) vs b (right)". */
static void muscles_text(const tow_mot_table *t, char *buf, size_t size)
{
    char seen[4][128];
    int n = 0;
    buf[0] = '\0';
    for (int c = 0; c < t->column_count && n < 4; c++) {
        if (!ends_with(t->columns[c], "_force"))
            continue;
        char m[128];
        muscle_of(t->columns[c], quantity_of(t->columns[c]), m, sizeof m);
        snprintf(seen[n++], sizeof seen[0], "%s", m);
    }
    if (n == 1)
        snprintf(buf, size, "%s", seen[0]);
    else if (n >= 2)
        snprintf(buf, size, "%s (left) vs %s (right)", seen[0], seen[1]);
}

/* The figure's name: the prefix given (a trailing .png or .svg taken off),
 * else the first file without .mot or .sto, with _overlay for several. */
static void figure_prefix(const char *const *paths, int n, const char *given, char *buf,
                          size_t size)
{
    if (given) {
        snprintf(buf, size, "%s", given);
        plot_strip_extension(buf);
        return;
    }
    snprintf(buf, size, "%s", paths[0]);
    char *dot = strrchr(buf, '.'), *slash = strrchr(buf, '/');
    if (dot && (!slash || dot > slash) && (!strcmp(dot, ".mot") || !strcmp(dot, ".sto")))
        *dot = '\0';
    if (n > 1)
        strncat(buf, "_overlay", size - strlen(buf) - 1);
}

/* Read one file as a table with something to plot. 0, or -1 after printing why. */
static int read_table(const char *path, tow_mot_table *t, plot_table *pt)
{
    tow_diag_list diag = {0};
    int bad = tow_mot_read(path, t, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    if (bad)
        return -1;
    if (t->row_count < 1 || t->column_count < 2) {
        fprintf(stderr, "tow plot: %s has %d rows and %d columns; a plot needs at least one "
                        "row and a column besides time\n", path, t->row_count, t->column_count);
        return -1;
    }
    *pt = (plot_table){.path = path, .title = t->title, .column_count = t->column_count,
                       .columns = t->columns, .row_count = t->row_count, .values = t->values,
                       .in_degrees = t->in_degrees};
    return 0;
}

/* Read every file and plot them as name at dest. */
static int plot_files(const char *const *paths, int n, const plot_columns_options *o,
                      const char *prefix, int force, char *prefix_out, size_t size,
                      const plot_dest *given, plot_columns_size *out)
{
    tow_mot_table t[PLOT_COLUMNS_MAX_TABLES];
    plot_table pt[PLOT_COLUMNS_MAX_TABLES];
    memset(t, 0, sizeof t);
    int nf = 0, rc = 2;
    if (n > PLOT_COLUMNS_MAX_TABLES)
        n = PLOT_COLUMNS_MAX_TABLES;
    while (nf < n && read_table(paths[nf], &t[nf], &pt[nf]) == 0)
        nf++;
    if (nf == n) {
        if (given)
            snprintf(prefix_out, size, "%s", prefix);
        else
            figure_prefix(paths, n, prefix, prefix_out, size);
        plot_dest dest = given ? *given
                               : (plot_dest){NULL, force ? TOW_REPLACE_FORCE : TOW_REPLACE_BACKUP};
        char who[512];
        muscles_text(&t[0], who, sizeof who);
        plot_columns_options mo = *o;
        mo.style = motion_style;
        mo.subject = who;
        rc = plot_columns(pt, nf, &mo, prefix_out, &dest, out);
    }
    for (int i = 0; i < n; i++)
        tow_mot_free(&t[i]);
    return rc;
}

int tow_mot_plot(const char *const *paths, int n, const plot_columns_options *o,
                 const char *prefix, int force, char *prefix_out, size_t size,
                 plot_columns_size *out)
{
    return plot_files(paths, n, o, prefix, force, prefix_out, size, NULL, out);
}

int tow_mot_plot_to(const char *const *paths, int n, const plot_columns_options *o,
                    const plot_dest *dest, const char *name, plot_columns_size *out)
{
    char used[4096];
    return plot_files(paths, n, o, name, 0, used, sizeof used, dest, out);
}
