/* design_plot.c - the sensitivity of the design's objective to each
 * variable as a bar chart (tow_design.h), through plot_render.
 *
 * One pair of bars per variable: the objective change (mm) when it moves by
 * -5 % and +5 %. A move that is not possible (a bound, a broken rule, a zero
 * value) has no bar; a label where the bar would be says which, so it never
 * reads as a change of zero. */
#include "tow_design.h"
#include "tow_plot.h"


/* index, name, change at -5 % and +5 % in mm ("NaN": not possible). */
static int sensitivity_data(FILE *const *out, const void *ctx)
{
    const tow_design_report *r = ctx;
    const tow_design_sensitivity *rows = r->outcome->rows;
    FILE *d = out[0];
    for (int i = 0; i < r->job->space.var_count; i++) {
        fprintf(d, "%d \"%s\"", i, rows[i].name);
        for (int k = 0; k < 2; k++) {
            if (rows[i].status[k] == TOW_SENS_LEGAL)
                fprintf(d, " %.9g", 1000.0 * rows[i].delta[k]);
            else
                fprintf(d, " NaN");
        }
        fputc('\n', d);
    }
    return 0;
}

static void sensitivity_body(FILE *f, const char *const *paths, const void *ctx)
{
    const tow_design_report *r = ctx;
    int n = r->outcome->res->best_eval.opponent_count;
    fprintf(f, "set title 'sensitivity of the %s objective (%s, %d opponent%s): change when one "
               "variable moves by 5 %%'\n",
            tow_design_objective_name(r->opt->objective),
            tow_design_family_name(r->job->space.family), n, n == 1 ? "" : "s");
    fputs("set grid ytics\nset ylabel 'objective change (mm)'\nset style data histograms\n"
          "set style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
          "set boxwidth 0.9\nset xtics rotate by -45 scale 0 font ',8'\nset key top right\n"
          "set datafile missing 'NaN'\nset xzeroaxis lt -1\n", f);
    /* A move that cannot be played has no bar: say why where the bar would
     * be (a clustered histogram puts the pair of variable i at i -+ 1/6). */
    const tow_design_sensitivity *rows = r->outcome->rows;
    for (int i = 0; i < r->job->space.var_count; i++)
        for (int k = 0; k < 2; k++) {
            static const char *word[] = {"", "zero", "bound", "illegal"};
            if (rows[i].status[k] == TOW_SENS_LEGAL)
                continue;
            fprintf(f, "set label '%s' at first %.4f, graph 0.5 center rotate by 90 font ',8' "
                       "tc rgb '%s'\n", word[rows[i].status[k]], i + (k ? 1.0 : -1.0) / 6.0,
                    k ? "#a04a14" : "#2a4f86");
        }
    fputs("set label \"bound: the move leaves the rules' range;  illegal: it breaks a rule;  "
          "zero: a relative move of 0 is 0\" at graph 0.01, graph -0.22 font ',8'\n"
          "set bmargin 7\n", f);
    fputs("plot ", f);
    plot_quote(f, paths[0]);
    fputs(" using 3:xtic(2) title '-5 %' lc rgb '#3b6fb6', '' using 4 title '+5 %' "
          "lc rgb '#d0682a'\n", f);
}

int tow_design_plot_sensitivity(const tow_design_report *r, const char *prefix)
{
    plot_figure fig = {"design", 1000, 520, 1, {"sensitivity.dat"}, sensitivity_data,
                       sensitivity_body, r};
    plot_dest dest = {NULL, TOW_REPLACE_BACKUP};   /* a user-named file: old ones kept */
    return plot_figure_render(&fig, prefix, &dest);
}
