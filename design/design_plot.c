/* design_plot.c - the sensitivity of the design's objective to each
 * variable as a bar chart (tow_design.h), through plot_render.
 *
 * One pair of bars per variable: the objective change (mm) when it moves by
 * -5 % and +5 %. A move that is not possible (a bound, a broken rule, a zero
 * value) has no bar and is marked under the axis, so the active limits show
 * as missing bars on one side. */
#include "tow_design.h"
#include "tow_plot.h"

#include <stdlib.h>

int tow_design_plot_sensitivity(const tow_design_report *r, const char *prefix)
{
    const tow_design_space *sp = &r->job->space;
    const tow_design_sensitivity *rows = r->outcome->rows;
    plot_session ps;
    if (plot_begin(&ps, "design"))
        return -1;
    int rc = -1;
    char *body = NULL;
    size_t size = 0;
    char data[300];
    plot_path(&ps, "sensitivity.dat", data, sizeof data);
    FILE *d = fopen(data, "w");
    if (!d) {
        fprintf(stderr, "tow design: cannot write the plot data %s\n", data);
        goto out;
    }
    /* index, name, change at -5 % and +5 % in mm ("NaN": not possible). */
    for (int i = 0; i < sp->var_count; i++) {
        fprintf(d, "%d \"%s\"", i, rows[i].name);
        for (int k = 0; k < 2; k++) {
            if (rows[i].status[k] == TOW_SENS_LEGAL)
                fprintf(d, " %.9g", 1000.0 * rows[i].delta[k]);
            else
                fprintf(d, " NaN");
        }
        fputc('\n', d);
    }
    if (fclose(d)) {
        fprintf(stderr, "tow design: cannot write the plot data %s\n", data);
        goto out;
    }
    FILE *f = open_memstream(&body, &size);
    if (!f)
        goto out;
    fprintf(f, "set title 'sensitivity of the %s objective (%s, %d opponents): change when one "
               "variable moves by 5 %%'\n",
            tow_design_objective_name(r->opt->objective), tow_design_family_name(sp->family),
            r->outcome->res->best_eval.opponent_count);
    fputs("set grid ytics\nset ylabel 'objective change (mm)'\nset style data histograms\n"
          "set style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
          "set boxwidth 0.9\nset xtics rotate by -45 scale 0 font ',8'\nset key top right\n"
          "set datafile missing 'NaN'\nset xzeroaxis lt -1\n", f);
    fputs("plot ", f);
    plot_quote(f, data);
    fputs(" using 3:xtic(2) title '-5 %' lc rgb '#3b6fb6', '' using 4 title '+5 %' "
          "lc rgb '#d0682a'\n", f);
    if (fclose(f))
        goto out;
    plot_dest dest = {NULL, TOW_REPLACE_BACKUP};   /* a user-named file: old ones kept */
    rc = plot_render(&ps, prefix, &dest, 1000, 520, body);
out:
    free(body);
    plot_end(&ps);
    return rc;
}
