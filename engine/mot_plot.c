/* mot_plot.c - motion files as figures (tow_sim.h): the files read back
 * (motion.c) and handed to plot/'s column figure as tables. */
#include "tow_sim.h"

#include <stdio.h>
#include <string.h>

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

int tow_mot_plot(const char *const *paths, int n, const plot_columns_options *o,
                 const char *prefix, int force, char *prefix_out, size_t size,
                 plot_columns_size *out)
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
        figure_prefix(paths, n, prefix, prefix_out, size);
        plot_dest dest = {NULL, force ? TOW_REPLACE_FORCE : TOW_REPLACE_BACKUP};
        rc = plot_columns(pt, nf, o, prefix_out, &dest, out);
    }
    for (int i = 0; i < n; i++)
        tow_mot_free(&t[i]);
    return rc;
}
