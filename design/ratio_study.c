/* ratio_study.c - the lab's exploration phase over tendon-to-fiber ratios
 * (lab VII-C.1 isometric, VII-C.2 isokinetic; tow_design.h): the base
 * muscle, one run per ratio (engine/experiment.c), and what `tow isometric`
 * and `tow isokinetic` show and write: the table, the CSV, the .mot text
 * and the overlay figure. */
#include "tow_design.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define OVERLAY_WIDTH_PX 900
#define OVERLAY_HEIGHT_PX 900

void tow_ratio_study_defaults(tow_ratio_study_options *o, const char *name, int isometric)
{
    static const double iso_ratios[] = {0.5, 1, 2, 4, 8}, kin_ratios[] = {0.5, 1, 2};
    memset(o, 0, sizeof *o);
    o->name = name;
    tow_ratio_options_default(&o->opt);
    o->ratio_count = isometric ? 5 : 3;
    memcpy(o->ratios, isometric ? iso_ratios : kin_ratios, (size_t)o->ratio_count * sizeof(double));
    if (isometric) {
        o->opt.motion = TOW_MOTION_FIXED;
    } else {
        o->opt.motion = TOW_MOTION_SPEED;
        o->opt.speed_m_s = 0.1;
        o->opt.start_m = -0.05;
    }
}

int tow_ratio_study_parse_ratios(tow_ratio_study_options *o, const char *text, char *msg,
                                 size_t size)
{
    char *list = strdup(text), *save = NULL, *end;
    int n = 0, rc = 0;
    if (!list)
        rc = snprintf(msg, size, "out of memory");
    for (char *tok = list ? strtok_r(list, ",", &save) : NULL; tok && !rc;
         tok = strtok_r(NULL, ",", &save)) {
        errno = 0;
        double r = strtod(tok, &end);
        if (end == tok || *end || errno == ERANGE || !isfinite(r))
            rc = snprintf(msg, size, "--ratios expects a number, found '%s'", tok);
        else if (!(r > 0))
            rc = snprintf(msg, size, "--ratios: lsT/l0 must be positive, found %g", r);
        for (int k = 0; k < n && !rc; k++)
            if (o->ratios[k] == r)
                rc = snprintf(msg, size, "--ratios lists %g twice", r);
        if (!rc && n == TOW_RATIO_STUDY_MAX)
            rc = snprintf(msg, size, "--ratios: at most %d ratios", TOW_RATIO_STUDY_MAX);
        if (!rc)
            o->ratios[n++] = r;
    }
    free(list);
    if (!rc && n == 0)
        rc = snprintf(msg, size, "--ratios lists no ratio (e.g. --ratios 0.5,1,2)");
    if (rc)
        return -1;
    o->ratio_count = n;
    return 0;
}

int tow_ratio_study_check(const tow_ratio_study_options *o, char *msg, size_t size)
{
    const tow_ratio_options *r = &o->opt;
    if (!(r->rtol > 0) || !(r->atol_x_m > 0)) {
        snprintf(msg, size, "--rtol and --atol must be > 0");
        return -1;
    }
    if (!(r->sum_length_m > 0) || !(r->duration_s > 0) || !(r->sample_interval_s > 0) ||
        r->sample_interval_s > r->duration_s) {
        snprintf(msg, size, "--sum and --duration must be > 0 and --interval in (0, duration]");
        return -1;
    }
    /* The path 0.3 - x must stay positive for the whole run. */
    double x_end = r->start_m + (r->motion == TOW_MOTION_FIXED ? 0.0 : r->speed_m_s * r->duration_s);
    if (fabs(r->start_m) >= TOW_PATH_LENGTH_M || fabs(x_end) >= TOW_PATH_LENGTH_M) {
        snprintf(msg, size, "the block would be at x = %g m; keep |x| < %g m over the run "
                            "(change --start, --speed or --duration)",
                 fabs(r->start_m) >= TOW_PATH_LENGTH_M ? r->start_m : x_end, TOW_PATH_LENGTH_M);
        return -1;
    }
    return 0;
}

int tow_ratio_study_init(tow_ratio_study *s, const tow_ratio_study_options *o,
                         tow_diag_list *diag)
{
    memset(s, 0, sizeof *s);
    s->opt = *o;
    if (!o->muscle_file) {
        if (tow_experiment_base_muscle(&s->base) == 0)
            return 0;
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "%s: out of memory", o->name);
        return -1;
    }
    /* One muscle, or two: the second (the lab's muscle_2) is used. */
    tow_muscle *models = NULL;
    int n = tow_entry_load_models(o->muscle_file, &models, diag);
    if (n < 0)
        return -1;
    int rc = -1;
    if (n == 1 || n == 2) {
        rc = tow_muscle_copy(&s->base, &models[n - 1]);
        if (rc)
            tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "%s: out of memory", o->name);
    } else {
        tow_diag_add(diag, TOW_DIAG_ERROR, o->muscle_file, 0,
                     "expected one muscle (or two: the second is used), found %d", n);
    }
    tow_entry_free_models(models, n);
    return rc;
}

int tow_ratio_study_run_next(tow_ratio_study *s, tow_diag_list *diag)
{
    int i = s->done++;
    return tow_ratio_run(&s->base, s->opt.ratios[i], &s->opt.opt, &s->res[i], diag);
}

void tow_ratio_study_mot_name(const tow_ratio_study *s, int i, char *buf, size_t size)
{
    snprintf(buf, size, "%s_ratio_%g.mot", s->opt.name, s->opt.ratios[i]);
}

char *tow_ratio_study_mot_text(const tow_ratio_study *s, int i)
{
    const tow_ratio_result *r = &s->res[i];
    char title[128];
    snprintf(title, sizeof title, "%s_%s_ratio_%g", r->muscle.name, s->opt.name, r->ratio);
    return tow_mot_text_l0(title, &r->run.trajectory, NULL, r->muscle.name, NAN,
                           r->muscle.optimal_fiber_length_m, NULL);
}

void tow_ratio_study_table(const tow_ratio_study *s, FILE *out)
{
    const tow_ratio_options *o = &s->opt.opt;
    const tow_muscle *base = &s->base;
    int iso = o->motion == TOW_MOTION_FIXED;
    fprintf(out, "tow %s: %s (F0 %g N, alpha0 %g deg, vmax %g l0/s), lsT + l0 = %g m, passive "
                 "force %s\n", s->opt.name, base->name, base->max_force_N,
            base->pennation_angle_rad * 180.0 / M_PI, 1.0 / base->timescale_s, o->sum_length_m,
            o->passive_on ? "on" : "off");
    if (iso)
        fprintf(out, "block held at x = %g m, full excitation from t = 0, %g s recorded\n",
                o->start_m, o->duration_s);
    else
        fprintf(out, "block from x = %g m at %g m/s, full excitation from t = 0, %g s recorded\n",
                o->start_m, o->speed_m_s, o->duration_s);
    /* Active and passive apart (the lab times the active force); with
     * passive force off the passive columns are 0. */
    fprintf(out, "%7s %8s %8s %11s %11s %10s %13s %10s %11s %9s %9s\n", "lsT/l0", "l0 (m)",
            "lsT (m)", iso ? "steady (N)" : "final (N)", "peak (N)", "t_peak (s)",
            "active pk (N)", "t_act (s)", "passive0 (N)", "t50 (s)", "t90 (s)");
    for (int i = 0; i < s->done; i++) {
        const tow_ratio_result *r = &s->res[i];
        char t50[32] = "-", t90[32] = "-";
        if (isfinite(r->t50_s)) snprintf(t50, sizeof t50, "%.4f", r->t50_s);
        if (isfinite(r->t90_s)) snprintf(t90, sizeof t90, "%.4f", r->t90_s);
        fprintf(out, "%7g %8.4f %8.4f %11.3f %11.3f %10.3f %13.3f %10.3f %11.3f %9s %9s%s\n",
                r->ratio, r->optimal_fiber_length_m, r->tendon_slack_length_m,
                iso ? r->steady_force_N : r->final_force_N, r->peak_force_N, r->peak_time_s,
                r->active_peak_force_N, r->active_peak_time_s, r->passive_start_N, t50, t90,
                iso && !r->settled ? "  (not settled)" : "");
    }
    if (iso)
        fprintf(out, "t50, t90: the whole force reaching 50 %% and 90 %% of its steady value\n");
    else
        fprintf(out, "t50, t90: the active part reaching 50 %% and 90 %% of its peak (active pk, "
                     "at t_act);\npassive0: what the passive fiber carries at t = 0\n");
}

/* A CSV number: empty when not defined (NAN), so spreadsheets see a blank. */
static void csv_num(tow_strbuf *b, double v)
{
    if (isfinite(v))
        tow_strbuf_printf(b, "%.9g", v);
    tow_strbuf_puts(b, ",");
}

char *tow_ratio_study_csv(const tow_ratio_study *s)
{
    tow_strbuf b = {0};
    tow_strbuf_puts(&b, "ratio,l0_m,lsT_m,steady_force_N,final_force_N,peak_force_N,peak_time_s,"
                        "active_peak_force_N,active_peak_time_s,passive_start_N,passive_peak_N,"
                        "t50_s,t90_s,rise_reference_N,settled,settle_time_s,mot\n");
    for (int i = 0; i < s->done; i++) {
        const tow_ratio_result *r = &s->res[i];
        char mot[256];
        tow_ratio_study_mot_name(s, i, mot, sizeof mot);
        tow_strbuf_printf(&b, "%g,", r->ratio);
        const double cols[] = {r->optimal_fiber_length_m, r->tendon_slack_length_m,
                               r->steady_force_N, r->final_force_N, r->peak_force_N,
                               r->peak_time_s, r->active_peak_force_N, r->active_peak_time_s,
                               r->passive_start_N, r->passive_peak_N, r->t50_s, r->t90_s,
                               r->rise_reference_N};
        for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++)
            csv_num(&b, cols[k]);
        if (s->opt.opt.motion == TOW_MOTION_FIXED)
            tow_strbuf_printf(&b, "%d,%g,", r->settled, r->settle_time_s);
        else
            tow_strbuf_puts(&b, ",,");
        tow_strbuf_printf(&b, "%s\n", mot);
    }
    return tow_strbuf_finish(&b);
}

/* Two gnuplot data files. ratios.dat: one block per ratio (blocks
 * separated by two blank lines): time, tendon force, its active part, its
 * passive part, l/l0. marks.dat: one block per ratio of the marked points:
 * t50, t90 and the peak, each "time force" (a missing one is left out). */
static int overlay_data(FILE *const *out, const void *ctx)
{
    const tow_ratio_study *s = ctx;
    int passive_on = s->opt.opt.passive_on, iso = s->opt.opt.motion == TOW_MOTION_FIXED;
    for (int i = 0; i < s->done; i++) {
        const tow_ratio_result *r = &s->res[i];
        const tow_trajectory *tr = &r->run.trajectory;
        fprintf(out[0], "# lsT/l0 = %g\n", r->ratio);
        for (int k = 0; k < tr->count; k++) {
            double passive = tow_ratio_passive_N(r, passive_on, k);
            fprintf(out[0], "%.10g %.10g %.10g %.10g %.10g\n", tr->rows[k].time_s,
                    tr->rows[k].tendon_force_N[1], tr->rows[k].tendon_force_N[1] - passive,
                    passive, tr->rows[k].fiber_length_m[1] / r->optimal_fiber_length_m);
        }
        fputs("\n\n", out[0]);
        /* The rise times are on the force they refer to: the whole force
         * (isometric) or its active part (isokinetic); the peak likewise. */
        fprintf(out[1], "# lsT/l0 = %g: t50, t90, peak\n", r->ratio);
        if (isfinite(r->t50_s))
            fprintf(out[1], "%.10g %.10g\n", r->t50_s, 0.5 * r->rise_reference_N);
        else
            fputs("NaN NaN\n", out[1]);
        if (isfinite(r->t90_s))
            fprintf(out[1], "%.10g %.10g\n", r->t90_s, 0.9 * r->rise_reference_N);
        else
            fputs("NaN NaN\n", out[1]);
        if (iso)
            fprintf(out[1], "%.10g %.10g\n", r->peak_time_s, r->peak_force_N);
        else
            fprintf(out[1], "%.10g %.10g\n", r->active_peak_time_s, r->active_peak_force_N);
        fputs("\n\n", out[1]);
    }
    return 0;
}

/* Is there any passive force to draw (passive on and more than 1 mN)? */
static int any_passive(const tow_ratio_study *s)
{
    if (!s->opt.opt.passive_on)
        return 0;
    for (int i = 0; i < s->done; i++)
        if (s->res[i].passive_peak_N > 1e-3)
            return 1;
    return 0;
}

/* The script: (a) force against time, active solid and passive dashed, with
 * t50 (circle), t90 (triangle) and the peak (square) marked and, isometric,
 * each ratio's steady force dash-dotted; (b) l/l0 against time. One colour
 * and one marker per ratio (plot_palette: readable on white and in
 * greyscale); one legend, below the panels. A ratio that made no force
 * says why in panel (a). */
static void overlay_body(FILE *f, const char *const *paths, const void *ctx)
{
    const tow_ratio_study *s = ctx;
    const char *data = paths[0], *marks = paths[1];
    const tow_ratio_options *o = &s->opt.opt;
    int iso = o->motion == TOW_MOTION_FIXED, passive = any_passive(s);
    int key_rows = 2 + (s->done + 3) / 4;
    double key_h = 0.03 * key_rows, bottom = 0.07 + key_h;
    double mid = bottom + (0.90 - bottom) * 0.45;
    plot_palette(f);
    fputs("set grid\nset autoscale xfix\nunset key\nset lmargin at screen 0.10\n"
          "set rmargin at screen 0.96\n", f);
    fputs("set multiplot title ", f);
    char title[300];
    if (iso)
        snprintf(title, sizeof title, "isometric, block at x = %g m, lsT + l0 = %g m, passive "
                 "force %s", o->start_m, o->sum_length_m, o->passive_on ? "on" : "off");
    else
        snprintf(title, sizeof title, "isokinetic, x = %g m + %g m/s t, lsT + l0 = %g m, "
                 "passive force %s", o->start_m, o->speed_m_s, o->sum_length_m,
                 o->passive_on ? "on" : "off");
    plot_quote(f, title);
    fprintf(f, "\nset tmargin at screen 0.90\nset bmargin at screen %.3f\n", mid + 0.085);
    fprintf(f, "set title '(a) muscle force%s'\nset ylabel 'tendon force (N)'\nunset xlabel\n",
            passive ? ": active (solid) and passive (dashed)" : "");
    /* Why a ratio made no force, in the panel. */
    int why_line = 0;
    for (int i = 0; i < s->done; i++) {
        char why[400];
        tow_ratio_zero_force_why(&s->res[i].muscle, &s->res[i].run.trajectory, 1, why,
                                 sizeof why);
        if (!why[0])
            continue;
        char label[460];
        snprintf(label, sizeof label, "lsT/l0 = %g: %s", s->res[i].ratio, why);
        fprintf(f, "set label %d ", ++why_line);
        plot_quote(f, label);
        fprintf(f, " at graph 0.02, graph %.3f left front tc lt %d font ',9'\n", 0.92 - 0.08 * why_line,
                i + 1);
    }
    int all_zero = why_line == s->done;
    if (all_zero)
        fputs("set yrange [-1:10]\n", f);
    fputs("plot ", f);
    for (int i = 0; i < s->done; i++) {
        const tow_ratio_result *r = &s->res[i];
        if (i)
            fputs(", \\\n     ", f);
        plot_quote(f, data);
        fprintf(f, " index %d using 1:3 with lines lt %d lw 2 notitle", i, i + 1);
        if (passive) {
            fputs(", ", f);
            plot_quote(f, data);
            fprintf(f, " index %d using 1:4 with lines lt %d dt 2 lw 1.5 notitle", i, i + 1);
        }
        if (iso && isfinite(r->steady_force_N))
            fprintf(f, ", %.9g with lines lt %d dt 4 lw 1.2 notitle", r->steady_force_N, i + 1);
        fputs(", ", f);
        plot_quote(f, marks);
        fprintf(f, " index %d every ::0::0 using 1:2 with points lt %d pt 6 ps 1.6 lw 2 notitle"
                   ", ", i, i + 1);
        plot_quote(f, marks);
        fprintf(f, " index %d every ::1::1 using 1:2 with points lt %d pt 8 ps 1.6 lw 2 notitle"
                   ", ", i, i + 1);
        plot_quote(f, marks);
        fprintf(f, " index %d every ::2::2 using 1:2 with points lt %d pt 5 ps 1.3 notitle", i,
                i + 1);
    }
    fputs("\nunset label\nset autoscale y\n", f);
    fprintf(f, "set tmargin at screen %.3f\nset bmargin at screen %.3f\n", mid, bottom + 0.04);
    fputs("set title '(b) fiber length'\nset ylabel 'fiber length / l0'\n"
          "set xlabel 'time (s)'\n", f);
    /* The one legend, below both panels: a line and a marker per ratio,
     * then what the line styles and markers mean. */
    fprintf(f, "set key at screen 0.5, screen %.3f center top horizontal maxcols 4 "
               "width 2 samplen 3 box opaque\nplot ", key_h + 0.03);
    for (int i = 0; i < s->done; i++) {
        if (i)
            fputs(", \\\n     ", f);
        plot_quote(f, data);
        /* Markers unlike those of t50, t90 and the peak (circle, triangle, square). */
        static const int ratio_pt[] = {2, 1, 3, 12, 13, 14, 15, 10};
        fprintf(f, " index %d using 1:5 with linespoints lt %d pt %d pi -151 ps 1.3 lw 2 "
                   "title 'lsT/l0 = %g'", i, i + 1, ratio_pt[i % 8], s->res[i].ratio);
    }
    fprintf(f, ", NaN with lines lt -1 lw 2 title '%s'", passive ? "active force" :
            "tendon force");
    if (passive)
        fputs(", NaN with lines lt -1 dt 2 lw 1.5 title 'passive force'", f);
    if (iso)
        fputs(", NaN with lines lt -1 dt 4 lw 1.2 title 'steady force'", f);
    fprintf(f, ", NaN with points lt -1 pt 6 ps 1.6 lw 2 title 't50 (50 %% of %s)'"
               ", NaN with points lt -1 pt 8 ps 1.6 lw 2 title 't90'"
               ", NaN with points lt -1 pt 5 ps 1.3 title '%s'",
            iso ? "steady" : "active peak", iso ? "peak force" : "active peak");
    fputs("\nunset multiplot\n", f);
}

int tow_ratio_study_plot(const tow_ratio_study *s, tow_outdir *dir, const char *name)
{
    plot_figure fig = {s->opt.name, OVERLAY_WIDTH_PX, OVERLAY_HEIGHT_PX, 2,
                       {"ratios.dat", "marks.dat"},
                       overlay_data, overlay_body, s};
    plot_dest dest = {dir, TOW_REPLACE_BACKUP};
    return plot_figure_render(&fig, name, &dest);
}

void tow_ratio_study_free(tow_ratio_study *s)
{
    for (int i = 0; i < s->done; i++)
        tow_ratio_result_free(&s->res[i]);
    s->done = 0;
    tow_muscle_free(&s->base);
}

/* ---- The study into an output folder ------------------------------------- */

tow_outdir *tow_study_open_folder(const char *cmd, const char *path, FILE *err)
{
    char failed[4096];
    if (tow_make_dirs(path, failed, sizeof failed)) {
        if (errno == ENAMETOOLONG)
            fprintf(err, "tow %s: --out path too long\n", cmd);
        else if (failed[0])
            fprintf(err, "tow %s: cannot create folder %s: %s\n", cmd, failed, strerror(errno));
        else
            fprintf(err, "tow %s: --out %s exists and is not a folder; give a folder\n", cmd,
                    path);
        return NULL;
    }
    tow_diag_list diag = {0};
    tow_outdir *d = tow_outdir_open(path, 1, &diag);
    tow_diag_print(&diag, err);
    tow_diag_free(&diag);
    return d;
}

int tow_study_folder_write(tow_outdir *d, const char *name, const char *text, FILE *err)
{
    tow_diag_list diag = {0};
    int rc = text ? tow_outdir_write(d, name, text, strlen(text), &diag) : -1;
    if (!text)
        fprintf(err, "%s/%s: out of memory\n", tow_outdir_path(d), name);
    tow_diag_print(&diag, err);
    tow_diag_free(&diag);
    return rc;
}

int tow_study_folder_finish(tow_outdir *d, FILE *err)
{
    tow_diag_list diag = {0};
    int rc = tow_outdir_finish(d, &diag);
    tow_diag_print(&diag, err);
    tow_diag_free(&diag);
    return rc;
}

/* Run every ratio, writing each one's .mot file as it comes. 0 or the exit status. */
static int run_each(const char *cmd, tow_ratio_study *st, tow_outdir *dir, FILE *err)
{
    tow_diag_list diag = {0};
    while (st->done < st->opt.ratio_count) {
        int i = st->done;
        if (tow_ratio_study_run_next(st, &diag)) {
            tow_diag_print(&diag, err);
            tow_diag_free(&diag);
            fprintf(err, "tow %s: the run at lsT/l0 = %g failed\n", cmd, st->opt.ratios[i]);
            return 1;
        }
        char mot[256];
        tow_ratio_study_mot_name(st, i, mot, sizeof mot);
        char *text = tow_ratio_study_mot_text(st, i);
        int bad = tow_study_folder_write(dir, mot, text, err);
        free(text);
        if (bad)
            return 2;
    }
    tow_diag_free(&diag);
    return 0;
}

int tow_ratio_study_write_folder(const tow_ratio_study_options *o, const char *out_dir, int plot,
                                 FILE *out, FILE *err)
{
    const char *cmd = o->name;
    tow_ratio_study st;
    tow_diag_list diag = {0};
    int rc = tow_ratio_study_init(&st, o, &diag);
    tow_diag_print(&diag, err);
    tow_diag_free(&diag);
    tow_outdir *dir = rc ? NULL : tow_study_open_folder(cmd, out_dir, err);
    int status = dir ? run_each(cmd, &st, dir, err) : 2;
    char name[256];
    snprintf(name, sizeof name, "%s.csv", cmd);
    if (status == 0) {
        tow_ratio_study_table(&st, out);
        char *csv = tow_ratio_study_csv(&st);
        status = tow_study_folder_write(dir, name, csv, err) ? 2 : 0;
        free(csv);
    }
    if (status == 0)
        fprintf(out, "wrote %d .mot files and %s/%s\n", st.opt.ratio_count, out_dir, name);
    snprintf(name, sizeof name, "%s_force", cmd);
    if (status == 0 && plot && tow_ratio_study_plot(&st, dir, name))
        status = 1;
    else if (status == 0 && plot)
        fprintf(out, "wrote %s/%s.png and %s/%s.svg\n", out_dir, name, out_dir, name);
    if (status == 0 && tow_study_folder_finish(dir, err))
        status = 2;
    tow_ratio_study_free(&st);
    tow_outdir_close(dir);
    return status;
}
