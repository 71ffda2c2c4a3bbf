/* lab_figures.c - the lab-report draft's figures as files (`tow report`):
 * DIR/figures/NAME.png and .svg through gnuplot (plot/), so the DOCX and
 * Markdown drafts can show them, and the HTML draft embeds the SVGs:
 *   fig3_house        the entry against the house muscle as the lab's
 *                     Figure 3: (a) activations, (b) block translation,
 *                     (c) muscle forces (engine/mot_plot.c's figure of the
 *                     match's .mot)
 *   isometric_force   lab VII-C.1 and VII-C.2 (design/ratio_study.c's
 *   isokinetic_force  overlays of the studies, study/)
 *   sensitivity       the margin against the house muscle over each swept
 *                     parameter (the entry's study), the submitted design marked
 * Reads finished results; renders only. */
#include "report_internal.h"
#include "tow_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SENS_WIDTH_PX 900
#define SENS_HEIGHT_PX 420

const char *const report_lab_figure_names[REPORT_LAB_FIGURES] = {
    "fig3_house", "isometric_force", "isokinetic_force", "sensitivity"};

/* One block per sweep: value, margin (mm); then one block of the submitted points. */
static int sens_data(FILE *const *out, const void *ctx)
{
    const tow_study_body *b = ctx;
    for (int s = 0; s < b->sweep_count; s++) {
        const tow_study_sweep *w = &b->sweeps[s];
        for (int i = 0; i < w->n; i++)
            fprintf(out[0], "%.10g %.10g\n", w->value[i], 1000.0 * w->margin_m[i]);
        fputs("\n\n", out[0]);
    }
    for (int s = 0; s < b->sweep_count; s++)
        fprintf(out[0], "%.10g %.10g\n\n\n", b->sweeps[s].submitted, 1000.0 * b->submitted_margin_m);
    return 0;
}

static void sens_body(FILE *f, const char *const *paths, const void *ctx)
{
    const tow_study_body *b = ctx;
    plot_palette(f);
    fprintf(f, "set grid\nset key below\nset multiplot layout 1,%d title "
               "'Sensitivity: the margin against the house muscle (above 0: the entry wins)'\n",
            b->sweep_count > 0 ? b->sweep_count : 1);
    for (int s = 0; s < b->sweep_count; s++) {
        const tow_study_sweep *w = &b->sweeps[s];
        char title[300], xl[200];
        snprintf(title, sizeof title, "(%c) %s (%s)", 'a' + s, tow_sweep_param_name(w->param),
                 w->coupled);
        snprintf(xl, sizeof xl, "%s (%s)", tow_sweep_param_name(w->param),
                 tow_sweep_param_unit(w->param));
        fputs("set title ", f);
        plot_quote(f, title);
        fputs("\nset xlabel ", f);
        plot_quote(f, xl);
        fputs("\nset ylabel 'margin (mm)'\nplot ", f);
        plot_quote(f, paths[0]);
        fprintf(f, " index %d using 1:2 with linespoints lt 3 pt 7 ps 0.8 lw 2 title 'margin', "
                   "0 with lines lt -1 dt 2 lw 1 notitle, ", s);
        plot_quote(f, paths[0]);
        fprintf(f, " index %d using 1:2 with points lt 2 pt 6 ps 2 lw 2 title 'as submitted'\n",
                b->sweep_count + s);
    }
    if (b->sweep_count == 0)
        fputs("set label 1 'no sweep: no house muscle' at graph 0.5, graph 0.5 center\n"
              "plot NaN notitle\n", f);
    fputs("unset multiplot\n", f);
}

/* Read DIR/figures/NAME.svg back for the HTML draft. */
static char *read_svg(tow_outdir *figs, const char *name)
{
    char path[4400], *data = NULL, err[200];
    long len = 0;
    snprintf(path, sizeof path, "%s/%s.svg", tow_outdir_path(figs), name);
    if (tow_read_file(path, 1L << 26, &data, &len, err, sizeof err) != 0)
        return NULL;
    return data;
}

int report_lab_figures(tow_outdir *figs, const char *house_mot, const char *left,
                       const char *right, const tow_study *st, const tow_ratio_study *iso,
                       const tow_ratio_study *isok, char **svg)
{
    plot_dest dest = {figs, TOW_REPLACE_BACKUP};
    int bad = 0;
    for (int k = 0; k < REPORT_LAB_FIGURES; k++)
        svg[k] = NULL;
    if (house_mot) {
        /* Figure 3 (a-c): the columns as the .mot names them (equal names
         * get _left and _right, engine/motion.c). */
        char l[300], r[300];
        int same = !strcmp(left, right);
        snprintf(l, sizeof l, same ? "%s_left" : "%s", left);
        snprintf(r, sizeof r, same ? "%s_right" : "%s", right);
        char cols[1600];
        snprintf(cols, sizeof cols, "%s_activation,%s_activation,x,%s_force,%s_force", l, r, l,
                 r);
        plot_columns_options o = {.columns = cols};
        plot_columns_size size;
        const char *paths[1] = {house_mot};
        bad |= tow_mot_plot_to(paths, 1, &o, &dest, report_lab_figure_names[0], &size) != 0;
    }
    if (iso)
        bad |= tow_ratio_study_plot(iso, figs, report_lab_figure_names[1]) != 0;
    if (isok)
        bad |= tow_ratio_study_plot(isok, figs, report_lab_figure_names[2]) != 0;
    if (st->has_body) {
        plot_figure fig = {"report", SENS_WIDTH_PX, SENS_HEIGHT_PX, 1, {"sens.dat"},
                           sens_data, sens_body, &st->body};
        bad |= plot_figure_render(&fig, report_lab_figure_names[3], &dest) != 0;
    }
    if (bad)
        return -1;
    for (int k = 0; k < REPORT_LAB_FIGURES; k++)
        if ((k == 0 && house_mot) || (k == 1 && iso) || (k == 2 && isok) || (k == 3 && st->has_body))
            svg[k] = read_svg(figs, report_lab_figure_names[k]);
    return 0;
}

/* Base64 (RFC 4648) of n bytes, for a data: URI. */
static void base64(tow_strbuf *b, const unsigned char *p, size_t n)
{
    static const char abc[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)p[i] << 16 | (i + 1 < n ? (unsigned)p[i + 1] << 8 : 0) |
                     (i + 2 < n ? p[i + 2] : 0);
        char q[4] = {abc[v >> 18 & 63], abc[v >> 12 & 63], i + 1 < n ? abc[v >> 6 & 63] : '=',
                     i + 2 < n ? abc[v & 63] : '='};
        tow_strbuf_add(b, q, 4);
    }
}

void report_figure_html(tow_strbuf *b, const char *svg, const char *alt, const char *caption)
{
    tow_strbuf_puts(b, "<figure class=\"fig\">");
    if (svg) {
        tow_strbuf_puts(b, "<img alt=\"");
        html_esc(b, alt);
        tow_strbuf_puts(b, "\" src=\"data:image/svg+xml;base64,");
        base64(b, (const unsigned char *)svg, strlen(svg));
        tow_strbuf_puts(b, "\">");
    } else {
        tow_strbuf_puts(b, "<p class=\"note\">(not drawn: gnuplot did not run)</p>");
    }
    tow_strbuf_puts(b, "<figcaption>");
    tow_strbuf_puts(b, caption);    /* the caller's own markup */
    tow_strbuf_puts(b, "</figcaption></figure>\n");
}
