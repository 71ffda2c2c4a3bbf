/* sweep_study.c - one design parameter of an entry against an opponent
 * (`tow sweep`; tow_design.h): the variants' matches are engine/experiment.c's
 * tow_sweep_run under tournament conditions; this adds the entry as
 * submitted, the rules' verdict on each variant, and the table, CSV and
 * figure the command shows and writes. */
#include "tow_design.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SWEEP_WIDTH_PX 900
#define SWEEP_HEIGHT_PX 550

int tow_sweep_study_parse_param(const char *text, tow_sweep_study_options *o, char *msg,
                                size_t size)
{
    char name[128];
    const char *eq = strchr(text, '=');
    if (!eq || eq == text || (size_t)(eq - text) >= sizeof name) {
        snprintf(msg, size, "--param expects NAME=LO:HI:N (e.g. "
                            "optimal_fiber_length=0.05:0.2:16), found '%s'", text);
        return -1;
    }
    snprintf(name, sizeof name, "%.*s", (int)(eq - text), text);
    int p = tow_sweep_param_from_name(name);
    if (p < 0) {
        int len = snprintf(msg, size, "'%s' is not a sweepable parameter; use one of", name);
        for (int k = 0; k < TOW_SWEEP_PARAM_COUNT && len >= 0 && (size_t)len < size; k++)
            len += snprintf(msg + len, size - (size_t)len, " %s", tow_sweep_param_name(k));
        return -1;
    }
    o->param = p;
    char *end;
    errno = 0;
    o->lo = strtod(eq + 1, &end);
    int ok = end != eq + 1 && *end == ':';
    if (ok) {
        const char *s = end + 1;
        o->hi = strtod(s, &end);
        ok = end != s && *end == ':';
    }
    long n = 0;
    if (ok) {
        const char *s = end + 1;
        n = strtol(s, &end, 10);
        ok = end != s && !*end && errno == 0 && isfinite(o->lo) && isfinite(o->hi);
    }
    if (!ok || n < 1 || n > TOW_SWEEP_STUDY_MAX_POINTS) {
        snprintf(msg, size, "--param %s: expected LO:HI:N with N from 1 to %d after the '=', "
                            "found '%s'", name, TOW_SWEEP_STUDY_MAX_POINTS, eq + 1);
        return -1;
    }
    o->n = (int)n;
    return 0;
}

/* The entry's own value of the swept parameter, in its unit. */
static double own_value(const tow_muscle *m, tow_sweep_param p)
{
    switch (p) {
    case TOW_SWEEP_MAX_FORCE: return m->max_force_N;
    case TOW_SWEEP_OPTIMAL_FIBER_LENGTH: return m->optimal_fiber_length_m;
    case TOW_SWEEP_TENDON_SLACK_LENGTH: return m->tendon_slack_length_m;
    case TOW_SWEEP_PENNATION_ANGLE: return m->pennation_angle_rad * 180.0 / M_PI;
    case TOW_SWEEP_TIMESCALE: return m->timescale_s;
    case TOW_SWEEP_VMAX: return 1.0 / m->timescale_s;
    case TOW_SWEEP_TAU_ACT: return m->tau_act_s;
    case TOW_SWEEP_TAU_DEACT: return m->tau_deact_s;
    default: return NAN;
    }
}

/* Value i of the range: lo and hi exactly at the ends. */
static double value_at(const tow_sweep_study_options *o, int i)
{
    return o->n == 1 ? o->lo : i == o->n - 1 ? o->hi : o->lo + (o->hi - o->lo) * i / (o->n - 1);
}

/* The entry moved to value v (coupled as asked) in *out. 0, or -1 (diag). */
static int variant(const tow_sweep_study *s, double v, tow_muscle *out, tow_diag_list *diag)
{
    if (tow_muscle_copy(out, &s->entry)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "sweep: out of memory");
        return -1;
    }
    int bad = tow_sweep_apply(out, s->opt.param, v, s->opt.coupled, diag);
    if (bad)
        tow_muscle_free(out);
    return bad ? -1 : 0;
}

/* The rules, the rows, and every value of the range tried on the entry. */
static int prepare(tow_sweep_study *s, tow_diag_list *diag)
{
    const tow_sweep_study_options *o = &s->opt;
    char path[4096];
    if (o->rules_file)
        snprintf(path, sizeof path, "%s", o->rules_file);
    else if (tow_rules_find_data("rules.txt", path, sizeof path))
        return TOW_SWEEP_STUDY_NO_RULES;
    if (tow_rules_read(path, &s->rules, diag))
        return TOW_SWEEP_STUDY_FAILED;
    if (!(s->rows = calloc((size_t)o->n, sizeof *s->rows))) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "sweep: out of memory");
        return TOW_SWEEP_STUDY_FAILED;
    }
    for (int i = 0; i < o->n; i++) {
        tow_muscle probe;
        if (variant(s, value_at(o, i), &probe, diag))
            return TOW_SWEEP_STUDY_FAILED;
        tow_muscle_free(&probe);
    }
    return 0;
}

int tow_sweep_study_init(tow_sweep_study *s, const tow_sweep_study_options *o,
                         tow_diag_list *diag)
{
    memset(s, 0, sizeof *s);
    s->opt = *o;
    if (tow_entry_load_one(o->entry_file, &s->entry, diag) ||
        tow_entry_load_one(o->opponent_file, &s->opponent, diag))
        return TOW_SWEEP_STUDY_FAILED;
    /* The rules and the range: their warnings are not this command's to
     * show (tow check shows a rules file's), only an error and what led to it. */
    tow_diag_list quiet = {0};
    int rc = prepare(s, &quiet);
    if (rc != 0)
        tow_diag_move(diag, &quiet);
    tow_diag_free(&quiet);
    if (rc != 0)
        return rc;
    s->own_value = own_value(&s->entry, o->param);
    return 0;
}

int tow_sweep_study_run(tow_sweep_study *s, tow_diag_list *diag)
{
    const tow_sweep_study_options *o = &s->opt;
    /* Tournament conditions (the one definition, match/match.c), with
     * the tolerances the user asked for. */
    tow_sim_options sim;
    tow_match_sim_options(&sim, 0);
    if (o->rtol > 0)
        sim.rtol = o->rtol;
    if (o->atol_x_m > 0)
        sim.atol_x_m = o->atol_x_m;
    tow_sweep_point *pts = calloc((size_t)o->n, sizeof *pts);
    if (!pts) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "sweep: out of memory");
        return -1;
    }
    int rc = tow_sweep_run(&s->entry, &s->opponent, &sim, o->param, o->lo, o->hi, o->n,
                           o->coupled, pts, diag);
    /* The entry as submitted, for reference (the same conditions). */
    if (rc == 0) {
        tow_sim_result base;
        rc = tow_simulate(&s->entry, &s->opponent, &sim, &base, diag);
        s->own_x_final_m = base.x_final_m;
        tow_sim_result_free(&base);
    }
    /* The rules' own formulas and range test (constraints/quantities.c). */
    for (int i = 0; rc == 0 && i < o->n; i++) {
        tow_sweep_row *row = &s->rows[i];
        row->match = pts[i];
        tow_muscle v;
        if ((rc = variant(s, pts[i].value, &v, diag)) != 0)
            break;
        tow_rules_quantities q;
        row->legal = tow_rules_model_breaks(&s->rules, &v, &q) < 0;
        row->volume_cm3 = q.volume_cm3;
        row->power_W = q.power_W;
        tow_muscle_free(&v);
    }
    free(pts);
    return rc ? -1 : 0;
}

const char *tow_sweep_verdict(double margin_m)
{
    return margin_m > TOW_MATCH_TIE_X_M ? "entry" : margin_m < -TOW_MATCH_TIE_X_M ? "opponent"
                                                                                 : "tie";
}

const char *tow_sweep_study_param_name(const tow_sweep_study *s)
{
    return tow_sweep_param_name(s->opt.param);
}

void tow_sweep_study_table(const tow_sweep_study *s, FILE *out)
{
    const tow_sweep_study_options *o = &s->opt;
    const char *name = tow_sweep_param_name(o->param), *unit = tow_sweep_param_unit(o->param);
    double own_margin = 0.0 - s->own_x_final_m;
    fprintf(out, "tow sweep: %s (left, muscle 1) against %s (right), %s from %g to %g %s in %d "
                 "values, %s\n", s->entry.name, s->opponent.name, name, o->lo, o->hi, unit, o->n,
            o->coupled ? "coupled quantities kept" : "nothing else changed");
    fprintf(out, "as submitted (%s = %g %s): x(1) = %+.6f m, margin %+.6f m (%s)\n", name,
            s->own_value, unit, s->own_x_final_m + 0.0, own_margin, tow_sweep_verdict(own_margin));
    fprintf(out, "%12s %10s %10s %10s %11s %9s %6s %11s %11s  %s\n", unit, "F0 (N)", "l0 (m)",
            "tau_c (s)", "V (cm^3)", "P (W)", "legal", "x(1) (m)", "margin (m)", "result");
    for (int i = 0; i < o->n; i++) {
        const tow_sweep_row *r = &s->rows[i];
        const tow_sweep_point *p = &r->match;
        fprintf(out, "%12.6g %10.3f %10.4f %10.4f %11.3f %9.3f %6s %+11.6f %+11.6f  %s\n",
                p->value, p->max_force_N, p->optimal_fiber_length_m, p->timescale_s,
                r->volume_cm3, r->power_W, r->legal ? "yes" : "no", p->x_final_m + 0.0,
                p->margin_m + 0.0, tow_sweep_verdict(p->margin_m));
    }
}

char *tow_sweep_study_csv(const tow_sweep_study *s)
{
    const char *name = tow_sweep_param_name(s->opt.param), *unit = tow_sweep_param_unit(s->opt.param);
    tow_strbuf b = {0};
    tow_strbuf_puts(&b, "parameter,value,unit,max_force_N,l0_m,timescale_s,volume_cm3,power_W,"
                        "within_rules,x1_m,margin_m,result\n");
    for (int i = 0; i < s->opt.n; i++) {
        const tow_sweep_row *r = &s->rows[i];
        const tow_sweep_point *p = &r->match;
        tow_strbuf_printf(&b, "%s,%.9g,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g,%s\n", name,
                          p->value, unit, p->max_force_N, p->optimal_fiber_length_m,
                          p->timescale_s, r->volume_cm3, r->power_W, r->legal, p->x_final_m,
                          p->margin_m, tow_sweep_verdict(p->margin_m));
    }
    return tow_strbuf_finish(&b);
}

/* Is the step from row i - 1 to i a jump (a fiber falling off its
 * force-length curve), not a slope? More than five times the median step
 * and more than a tenth of the range: the figure does not join it. */
static int is_jump(const tow_sweep_row *rows, int n, int i)
{
    if (n < 3)
        return 0;
    double lo = INFINITY, hi = -INFINITY, *d = malloc((size_t)n * sizeof *d);
    if (!d)
        return 0;
    for (int k = 0; k < n; k++) {
        lo = fmin(lo, rows[k].match.margin_m);
        hi = fmax(hi, rows[k].match.margin_m);
        if (k)
            d[k - 1] = fabs(rows[k].match.margin_m - rows[k - 1].match.margin_m);
    }
    for (int a = 1; a < n - 1; a++)     /* insertion sort of n - 1 steps */
        for (int b = a; b > 0 && d[b - 1] > d[b]; b--) {
            double t = d[b]; d[b] = d[b - 1]; d[b - 1] = t;
        }
    double median = d[(n - 1) / 2];
    double step = fabs(rows[i].match.margin_m - rows[i - 1].match.margin_m);
    free(d);
    return step > 5.0 * median && step > 0.1 * (hi - lo);
}

/* The data files: margins in mm (a class reads 12.3 mm, not 0.0123 m),
 * a blank line where the margin jumps so gnuplot draws no slope there; and
 * the entry as submitted. */
static int sweep_data(FILE *const *out, const void *ctx)
{
    const tow_sweep_study *s = ctx;
    for (int i = 0; i < s->opt.n; i++) {
        if (i && is_jump(s->rows, s->opt.n, i))
            fputc('\n', out[0]);
        fprintf(out[0], "%.12g %.12g\n", s->rows[i].match.value,
                1000.0 * s->rows[i].match.margin_m);
    }
    fprintf(out[1], "%.12g %.12g\n", s->own_value, 1000.0 * (0.0 - s->own_x_final_m));
    return 0;
}

static void sweep_body(FILE *f, const char *const *paths, const void *ctx)
{
    const tow_sweep_study *s = ctx;
    const char *data = paths[0], *mark = paths[1];
    const char *name = tow_sweep_param_name(s->opt.param), *unit = tow_sweep_param_unit(s->opt.param);
    fputs("set grid\nset autoscale xfix\nset offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\n"
          "set key below horizontal\nset title ", f);
    char title[512];
    snprintf(title, sizeof title, "%s (left) against %s: %s swept%s", s->entry.name,
             s->opponent.name, name, s->opt.coupled ? " (coupled quantities kept)" : " alone");
    plot_quote(f, title);
    fprintf(f, "\nset xlabel '%s (%s)'\n", name, unit);
    fputs("set ylabel 'margin -x(1 s) toward the entry (mm)'\n", f);
    fputs("plot 0 with lines lt -1 lw 1 title 'above 0: the entry wins', \\\n     ", f);
    plot_quote(f, data);
    fputs(" using 1:2 with linespoints lt 1 lw 2 pt 7 title ", f);
    plot_quote(f, s->entry.name);
    fputs(", \\\n     ", f);
    plot_quote(f, mark);
    fputs(" using 1:2 with points lt 7 pt 6 ps 3 lw 2 title 'as submitted'\n", f);
}

int tow_sweep_study_plot(const tow_sweep_study *s, tow_outdir *dir, const char *name)
{
    plot_figure fig = {"sweep", SWEEP_WIDTH_PX, SWEEP_HEIGHT_PX, 2,
                       {"sweep.dat", "submitted.dat"}, sweep_data, sweep_body, s};
    plot_dest dest = {dir, TOW_REPLACE_BACKUP};
    return plot_figure_render(&fig, name, &dest);
}

void tow_sweep_study_free(tow_sweep_study *s)
{
    free(s->rows);
    s->rows = NULL;
    tow_rules_free(&s->rules);
    tow_muscle_free(&s->entry);
    tow_muscle_free(&s->opponent);
}

int tow_sweep_study_write_folder(const tow_sweep_study_options *o, const char *out_dir, int plot,
                                 FILE *out, FILE *err)
{
    tow_sweep_study st;
    tow_diag_list diag = {0};
    int rc = tow_sweep_study_init(&st, o, &diag);
    tow_diag_print(&diag, err);
    tow_diag_free(&diag);
    if (rc == TOW_SWEEP_STUDY_NO_RULES)
        fprintf(err, "tow sweep: cannot find the shipped rules.txt; give one with --rules "
                     "FILE or set TOW_DATA_DIR\n");
    tow_outdir *dir = rc ? NULL : tow_study_open_folder("sweep", out_dir, err);
    int status = dir ? 0 : 2;
    if (status == 0 && tow_sweep_study_run(&st, &diag)) {
        tow_diag_print(&diag, err);
        status = 3;     /* a match failed: exit 1, the folder left as it is */
    }
    tow_diag_free(&diag);
    char file[256];
    snprintf(file, sizeof file, "sweep_%s.csv", tow_sweep_study_param_name(&st));
    /* The folder collects sweeps: each parameter's files stay until that
     * parameter is swept again. */
    char *csv = status ? NULL : (tow_sweep_study_table(&st, out), tow_sweep_study_csv(&st));
    if (status == 0 && (!csv || tow_outdir_keep_earlier(dir)
                        || tow_study_folder_write(dir, file, csv, err)))
        status = 2;
    free(csv);
    if (status == 0)
        fprintf(out, "wrote %s/%s\n", out_dir, file);
    snprintf(file, sizeof file, "sweep_%s", tow_sweep_study_param_name(&st));
    if (status == 0 && plot && tow_sweep_study_plot(&st, dir, file))
        status = 1;
    else if (status == 0 && plot)
        fprintf(out, "wrote %s/%s.png and %s/%s.svg\n", out_dir, file, out_dir, file);
    if (dir && status < 2 && tow_study_folder_finish(dir, err))
        status = 2;
    tow_outdir_close(dir);
    tow_sweep_study_free(&st);
    return status == 3 ? 1 : status;
}
