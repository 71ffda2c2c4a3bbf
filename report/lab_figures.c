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
 *   fig1_match        Figure 1 of the draft as a picture (the HTML draft's
 *                     interactive charts, drawn for the DOCX and Markdown
 *                     drafts): the match against the house muscle, excitation,
 *                     activation, fiber length over l0 with the entry's active
 *                     range shaded, tendon force, block position
 *   fig3_entry        Figure 3 as a picture: the entry's own muscle isometric
 *                     and isokinetic (the study's body runs), force and fiber
 *                     length over l0 (the margin panels are Figure 4)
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
    "fig3_house", "isometric_force", "isokinetic_force", "sensitivity", "fig1_match",
    "fig3_entry"};

#define FIG1_WIDTH_PX 900
#define FIG1_HEIGHT_PX 1050
#define FIG3_WIDTH_PX 900
#define FIG3_HEIGHT_PX 720

/* What Figures 1 and 3 draw: the study, and each muscle's l0 (m) so fiber
 * lengths read as l/l0 as in the HTML draft. */
typedef struct {
    const tow_study *st;
    const char *left, *right;   /* the muscles' names (entry, house) */
    double l0_m[2];             /* optimal fiber length of the entry and of the house muscle, m */
} match_fig;

/* One block of a trajectory: t (s), excitation, activation, l/l0, force (N)
 * of each side, x (mm). */
static void trajectory_block(FILE *f, const tow_trajectory *tr, const double l0_m[2])
{
    for (int k = 0; k < tr->count; k++) {
        const tow_sample *s = &tr->rows[k];
        fprintf(f, "%.10g", s->time_s);
        for (int i = 0; i < 2; i++)
            fprintf(f, " %.10g %.10g %.10g %.10g", s->excitation[i], s->activation[i],
                    s->fiber_length_m[i] / l0_m[i], s->tendon_force_N[i]);
        fprintf(f, " %.10g\n", 1000.0 * s->x_m);
    }
}

static int fig1_data(FILE *const *out, const void *ctx)
{
    const match_fig *m = ctx;
    trajectory_block(out[0], &m->st->matches[0].result.trajectory, m->l0_m);
    return 0;
}

/* The entry's active range of l/l0 as a shaded band (green, as the HTML's). */
static void active_band(FILE *f, const tow_study_shape *sh)
{
    if (isfinite(sh->active_lo) && isfinite(sh->active_hi))
        fprintf(f, "set object 1 rect from graph 0, first %.6g to graph 1, first %.6g "
                   "fc rgb '#2e7d32' fs transparent solid 0.15 noborder behind\n",
                sh->active_lo, sh->active_hi);
}

/* Columns of trajectory_block: side i's quantity q (0 excitation .. 3 force). */
#define TCOL(i, q) (2 + 4 * (i) + (q))

/* The entry solid, the house muscle dashed (apart in greyscale and where
 * they coincide); the key (below) only where titled. */
static void two_curves(FILE *f, const char *path, int q, const match_fig *m, int steps,
                       int titled)
{
    fputs("plot ", f);
    for (int i = 0; i < 2; i++) {
        if (i)
            fputs(", ", f);
        plot_quote(f, path);
        fprintf(f, " using 1:%d with %s lt %d dt %d lw 2 ", TCOL(i, q), steps ? "steps" : "lines",
                i ? 2 : 1, i ? 2 : 1);
        if (titled) {
            fputs("title ", f);
            plot_quote(f, i ? m->right : m->left);
        } else {
            fputs("notitle", f);
        }
    }
    fputs("\n", f);
}

static void fig1_body(FILE *f, const char *const *paths, const void *ctx)
{
    const match_fig *m = ctx;
    const tow_match_result *r = &m->st->matches[0].result;
    plot_palette(f);
    fputs("set grid\nset key below horizontal\nset xrange [0:1]\n", f);
    char title[700];
    snprintf(title, sizeof title, "Figure 1: %s (left) against %s (right), x(1) = %.1f mm",
             m->left, m->right, 1000.0 * r->x1_m);
    fputs("set multiplot layout 5,1 title ", f);
    plot_quote(f, title);
    fputs("\nset title '(a) excitations'\nset ylabel 'excitation (0..1)'\nset yrange [-0.05:1.05]\n", f);
    two_curves(f, paths[0], 0, m, 1, 1);
    fputs("set title '(b) activations'\nset ylabel 'activation (0..1)'\n", f);
    two_curves(f, paths[0], 1, m, 0, 0);
    fputs("set autoscale y\nset offsets 0, 0, graph 0.05, graph 0.05\nset title '(c) fiber length over l0 (shaded: where the entry "
          "fiber can make active force)'\nset ylabel 'l / l0'\n", f);
    active_band(f, &m->st->shape);
    two_curves(f, paths[0], 2, m, 0, 0);
    fputs("unset object 1\nset offsets 0, 0, 0, 0\nset title '(d) tendon forces'\n"
          "set ylabel 'tendon force (N)'\n", f);
    two_curves(f, paths[0], 3, m, 0, 0);
    fputs("set title '(e) block position (below 0: toward the left muscle)'\n"
          "set ylabel 'x (mm)'\nset xlabel 'time (s)'\nplot ", f);
    plot_quote(f, paths[0]);
    fprintf(f, " using 1:%d with lines lt -1 lw 2 notitle, 0 with lines lt -1 dt 3 lw 1 "
               "notitle\nunset multiplot\n", TCOL(2, 0));
}

static int fig3_data(FILE *const *out, const void *ctx)
{
    const match_fig *m = ctx;
    const double l0[2] = {m->l0_m[0], m->l0_m[0]};  /* the entry on both sides' columns */
    trajectory_block(out[0], &m->st->body.iso, l0);
    trajectory_block(out[1], &m->st->body.isok, l0);
    return 0;
}

/* A panel with nothing to draw says why in its middle. */
static void why_label(FILE *f, const char *why)
{
    if (why && *why) {
        fputs("set label 2 ", f);
        plot_quote(f, why);
        fputs(" at graph 0.5, graph 0.75 center\n", f);
    }
}

static void fig3_body(FILE *f, const char *const *paths, const void *ctx)
{
    const match_fig *m = ctx;
    const tow_study_body *b = &m->st->body;
    plot_palette(f);
    fputs("set grid\nset key below horizontal\nset xrange [0:1]\n", f);
    char title[600];
    snprintf(title, sizeof title, "Figure 3: %s fully excited from t = 0, passive force off",
             m->left);
    fputs("set multiplot layout 3,1 title ", f);
    plot_quote(f, title);
    fputs("\nset title '(a) isometric: the block held at x = 0'\nset ylabel 'tendon force (N)'\n",
          f);
    why_label(f, b->iso_why);
    fputs("plot ", f);
    plot_quote(f, paths[0]);
    fprintf(f, " using 1:%d with lines lt 1 lw 2 notitle\nunset label 2\n", TCOL(1, 3));
    fputs("set title '(b) isokinetic: the block from x = -0.05 m at 0.1 m/s, the muscle "
          "shortening'\n", f);
    why_label(f, b->isok_why);
    fputs("plot ", f);
    plot_quote(f, paths[1]);
    fprintf(f, " using 1:%d with lines lt 3 dt 2 lw 2 notitle\nunset label 2\n", TCOL(1, 3));
    fputs("set title '(c) fiber length over l0 (shaded: where the fiber can make active force)'\n"
          "set ylabel 'l / l0'\nset xlabel 'time (s)'\nset key below horizontal height 1\nset offsets 0, 0, graph 0.05, graph 0.05\n", f);
    active_band(f, &m->st->shape);
    fputs("plot ", f);
    plot_quote(f, paths[0]);
    fprintf(f, " using 1:%d with lines lt 1 lw 2 title 'isometric', ", TCOL(1, 2));
    plot_quote(f, paths[1]);
    fprintf(f, " using 1:%d with lines lt 3 dt 2 lw 2 title 'isokinetic'\nunset multiplot\n",
            TCOL(1, 2));
}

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
                       const char *right, const tow_muscle *entry, const tow_study *st,
                       const tow_ratio_study *iso, const tow_ratio_study *isok, char **svg)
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
    /* Figures 1 and 3 as pictures: the house match's trajectory (the
     * pages' 5 ms copy) and the body runs. */
    int fig1 = house_mot && st->matches[0].result.trajectory.count > 1;
    int fig3 = st->has_body && st->body.iso.count > 1 && st->body.isok.count > 1;
    match_fig mf = {st, left, right,
                    {entry->optimal_fiber_length_m,
                     fig1 ? st->matches[0].opponent->muscle->optimal_fiber_length_m : 1.0}};
    if (fig1) {
        plot_figure fig = {"report", FIG1_WIDTH_PX, FIG1_HEIGHT_PX, 1, {"match.dat"},
                           fig1_data, fig1_body, &mf};
        bad |= plot_figure_render(&fig, report_lab_figure_names[4], &dest) != 0;
    }
    if (fig3) {
        plot_figure fig = {"report", FIG3_WIDTH_PX, FIG3_HEIGHT_PX, 2, {"iso.dat", "isok.dat"},
                           fig3_data, fig3_body, &mf};
        bad |= plot_figure_render(&fig, report_lab_figure_names[5], &dest) != 0;
    }
    if (bad)
        return -1;
    const int drawn[REPORT_LAB_FIGURES] = {house_mot != NULL, iso != NULL, isok != NULL,
                                           st->has_body, fig1, fig3};
    for (int k = 0; k < REPORT_LAB_FIGURES; k++)
        if (drawn[k])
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
