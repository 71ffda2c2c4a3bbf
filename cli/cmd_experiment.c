/* cmd_experiment.c - the lab's exploration phase as commands:
 *   tow isometric   lab VII-C.1, force development over tendon/fiber ratios
 *   tow isokinetic  lab VII-C.2, the same with the block moving at constant speed
 *   tow sweep       one design parameter of an entry against an opponent
 * The runs are engine/experiment.c; this file parses options, writes the
 * .mot files, the CSV tables and the overlay figures, and prints the table. */
#include "cli_util.h"
#include "commands.h"
#include "tow_bracket.h"
#include "tow_entry.h"
#include "tow_plot.h"
#include "tow_experiment.h"
#include "tow_rules.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_RATIOS 32
#define MAX_SWEEP_POINTS 1000
#define OVERLAY_WIDTH_PX 900
#define OVERLAY_HEIGHT_PX 800

/* ---- Shared pieces ------------------------------------------------------- */

/* mkdir -p: the output folder and its parents. */
static int make_dirs(const char *cmd, const char *path)
{
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
        fprintf(stderr, "tow %s: --out path too long\n", cmd);
        return -1;
    }
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || !*p) {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) && errno != EEXIST) {
                fprintf(stderr, "tow %s: cannot create folder %s: %s\n", cmd, buf, strerror(errno));
                return -1;
            }
            *p = c;
            if (!c)
                break;
        }
    }
    struct stat st;
    if (stat(path, &st) || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "tow %s: --out %s exists and is not a folder; give a folder\n", cmd, path);
        return -1;
    }
    return 0;
}

/* The output folder: its parents made as needed (mkdir -p), the folder
 * itself opened once and written through (util's output folder: atomic
 * files, no symlink followed, a manifest, a file of the user's kept as
 * NAME.~N~). NULL after printing why. */
static tow_outdir *open_out(const char *cmd, const char *path)
{
    if (make_dirs(cmd, path))
        return NULL;
    tow_diag_list diag = {0};
    tow_outdir *d = tow_outdir_open(path, 1, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    return d;
}

/* Write text as name in d; messages (and backups kept) on stderr. 0 or -1. */
static int out_write(tow_outdir *d, const char *name, const char *text)
{
    tow_diag_list diag = {0};
    int rc = text ? tow_outdir_write(d, name, text, strlen(text), &diag) : -1;
    if (!text)
        fprintf(stderr, "%s/%s: out of memory\n", tow_outdir_path(d), name);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    return rc;
}

/* Finish the folder (manifest, an earlier run's leftovers removed). */
static int out_finish(tow_outdir *d)
{
    tow_diag_list diag = {0};
    int rc = tow_outdir_finish(d, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    return rc;
}

/* "a,b,c" -> numbers; each must be positive, none repeated (they name files). */
static int parse_ratios(const char *cmd, const char *text, double *out, int *count)
{
    char *list = strdup(text), *save = NULL;
    if (!list)
        return -1;
    int n = 0;
    for (char *tok = strtok_r(list, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        double r;
        if (cli_double(cmd, "--ratios", tok, &r)) {
            free(list);
            return -1;
        }
        if (!(r > 0)) {
            fprintf(stderr, "tow %s: --ratios: lsT/l0 must be positive, found %g\n", cmd, r);
            free(list);
            return -1;
        }
        for (int k = 0; k < n; k++)
            if (out[k] == r) {
                fprintf(stderr, "tow %s: --ratios lists %g twice\n", cmd, r);
                free(list);
                return -1;
            }
        if (n == MAX_RATIOS) {
            fprintf(stderr, "tow %s: --ratios: at most %d ratios\n", cmd, MAX_RATIOS);
            free(list);
            return -1;
        }
        out[n++] = r;
    }
    free(list);
    if (n == 0) {
        fprintf(stderr, "tow %s: --ratios lists no ratio (e.g. --ratios 0.5,1,2)\n", cmd);
        return -1;
    }
    *count = n;
    return 0;
}

static int parse_on_off(const char *cmd, const char *opt, const char *v, int *out)
{
    if (strcmp(v, "on") && strcmp(v, "off")) {
        fprintf(stderr, "tow %s: %s takes on or off, found '%s'\n", cmd, opt, v);
        return -1;
    }
    *out = !strcmp(v, "on");
    return 0;
}

/* A CSV number: empty when not defined (NAN), so spreadsheets see a blank. */
static void csv_num(FILE *f, double v, const char *sep)
{
    if (isfinite(v))
        fprintf(f, "%.9g", v);
    fputs(sep, f);
}

/* ---- tow isometric / tow isokinetic -------------------------------------- */

typedef struct {
    const char *cmd;            /* "isometric" or "isokinetic" */
    const char *muscle_file;    /* --muscle, or NULL for the built-in base muscle */
    const char *out_dir;        /* --out */
    int plot;                   /* 0 with --no-plot */
    double ratios[MAX_RATIOS];  /* --ratios, lsT / l0 */
    int ratio_count;
    tow_ratio_options opt;      /* motion, sum, passive, duration, ... */
} ratio_args;

static void ratio_usage(const char *cmd, FILE *out)
{
    int iso = !strcmp(cmd, "isometric");
    fprintf(out, "usage: tow %s [options]\n", cmd);
    if (iso)
        fputs("Lab VII-C.1 (Zajac 1989): one muscle, the block held still, full excitation\n"
              "from t = 0, over tendon-to-fiber length ratios lsT/l0 at a fixed lsT + l0.\n", out);
    else
        fputs("Lab VII-C.2: one muscle, the block moving at constant speed (to the right,\n"
              "shortening the muscle), full excitation from t = 0, over ratios lsT/l0 at a\n"
              "fixed lsT + l0.\n", out);
    fprintf(out,
          "The muscle is muscle 2 (the right side, the lab's muscle_2): path 0.3 m - x.\n\n"
          "options:\n"
          "  --muscle FILE     base muscle (.msl with one muscle, or two: the second,\n"
          "                    or FILE.msl:NAME for one muscle of a whole model;\n"
          "                    muscle_2, is used). Default: muscle_2, model 7, F0 350 N,\n"
          "                    alpha0 0 deg, timescale 0.2 s (vmax 5 l0/s), tau_act 15 ms,\n"
          "                    tau_deact 50 ms, damping 0.1, SIMM's default curves.\n"
          "                    Its l0, lsT and excitation are replaced by the sweep's.\n"
          "  --ratios LIST     lsT/l0 values (default %s)\n"
          "  --sum M           lsT + l0 in metres, kept for every ratio (default 0.3)\n",
          iso ? "0.5,1,2,4,8" : "0.5,1,2");
    if (iso)
        fputs("  --start X0        where the block is held, metres (default 0)\n", out);
    else
        fputs("  --speed V         block speed in m/s, + = right (default 0.1)\n"
              "  --start X0        block position at t = 0, metres (default -0.05)\n", out);
    fprintf(out,
          "  --passive on|off  passive fiber force, model 4's exp(8 (l - 1)) / e^4 or the\n"
          "                    file's curve (default on; off is the tournament's setting)\n"
          "  --duration S      recorded run in seconds (default 1)\n"
          "  --interval S      sample spacing of the .mot files (default 0.001)\n"
          "  --rtol R          relative tolerance of the recorded run (default 3e-8)\n"
          "  --atol A          absolute tolerance on x of the recorded run, m (default 3e-10)\n"
          "  --out DIR         output folder (default %s; created if missing). Files an\n"
          "                    earlier run wrote there are replaced; any other file in the\n"
          "                    way is kept as NAME.~N~ (numbered backup)\n"
          "  --no-plot         skip the figure (no gnuplot needed)\n\n"
          "writes DIR/%s_ratio_R.mot per ratio R (OpenSim Storage), DIR/%s.csv and\n"
          "DIR/%s_force.png/.svg (force and l/l0 against time, one curve per ratio).\n\n"
          "columns: ratio, l0_m, lsT_m, steady_force_N, final_force_N, peak_force_N,\n"
          "peak_time_s, active_peak_force_N, active_peak_time_s, passive_start_N,\n"
          "passive_peak_N, t50_s, t90_s, rise_reference_N, settled, settle_time_s, mot.\n"
          "The tendon force is split into the passive fiber's share, FP~(l) cos(alpha) F0,\n"
          "and the active rest (a FA~ g(v) and the damping): the active_* columns.\n"
          "Exit status: 0 done; 1 a run failed or the plot could not be made; 2 a wrong\n"
          "call, a muscle file that cannot be used or an output that cannot be written.\n",
          cmd, cmd, cmd, cmd);
    if (iso)
        fputs("steady_force_N is the isometric equilibrium: the force at the end of a\n"
              "separate settling run of 10 s, doubled up to 160 s until the force changes\n"
              "by at most 1e-7 of itself over its last tenth, at solver tolerance 1e-10\n"
              "(settled = 1; compliant tendons settle slowly, so the 1 s run's final\n"
              "force can be below it).\n"
              "t50_s and t90_s: first time the force of the recorded run reaches 50 % and\n"
              "90 % of steady_force_N, interpolated linearly between samples; blank when it\n"
              "does not within --duration. peak_*: the largest sample and its time.\n", out);
    else
        fputs("There is no steady state (the fiber keeps changing length): steady_force_N\n"
              "and settled are blank, and t50_s, t90_s are the first times the active part\n"
              "of the force reaches 50 % and 90 % of its peak (interpolated between\n"
              "samples). With passive force on and the block starting left, the stretched\n"
              "fiber already pulls at t = 0 (passive_start_N), so the whole force may start\n"
              "high and peak at once; the active peak comes later.\n", out);
}

static int ratio_parse(const char *cmd, int argc, char **argv, ratio_args *a)
{
    memset(a, 0, sizeof *a);
    a->cmd = cmd;
    a->plot = 1;
    a->out_dir = cmd;
    tow_ratio_options_default(&a->opt);
    int iso = !strcmp(cmd, "isometric");
    static const double iso_ratios[] = {0.5, 1, 2, 4, 8}, kin_ratios[] = {0.5, 1, 2};
    a->ratio_count = iso ? 5 : 3;
    memcpy(a->ratios, iso ? iso_ratios : kin_ratios, (size_t)a->ratio_count * sizeof(double));
    if (iso) {
        a->opt.motion = TOW_MOTION_FIXED;
    } else {
        a->opt.motion = TOW_MOTION_SPEED;
        a->opt.speed_m_s = 0.1;
        a->opt.start_m = -0.05;
    }
    static const struct option opts[] = {
        {"muscle", required_argument, NULL, 'm'},
        {"out", required_argument, NULL, 'o'},
        {"ratios", required_argument, NULL, 'R'},
        {"passive", required_argument, NULL, 'p'},
        {"sum", required_argument, NULL, 'S'},
        {"start", required_argument, NULL, 's'},
        {"duration", required_argument, NULL, 'd'},
        {"interval", required_argument, NULL, 'i'},
        {"speed", required_argument, NULL, 'v'},
        {"rtol", required_argument, NULL, 'r'},
        {"atol", required_argument, NULL, 'a'},
        {"no-plot", no_argument, NULL, 'n'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    int c, idx;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
        const char *v = optarg;
        double x = 0;
        if (c && strchr("Ssdivra", c) && cli_double(cmd, opts[idx].name, v, &x))
            return -1;
        switch (c) {
        case 'h': ratio_usage(cmd, stdout); return 1;
        case 'n': a->plot = 0; break;
        case 'm': a->muscle_file = v; break;
        case 'o': a->out_dir = v; break;
        case 'R':
            if (parse_ratios(cmd, v, a->ratios, &a->ratio_count))
                return -1;
            break;
        case 'p':
            if (parse_on_off(cmd, "--passive", v, &a->opt.passive_on))
                return -1;
            break;
        case 'S': a->opt.sum_length_m = x; break;
        case 's': a->opt.start_m = x; break;
        case 'd': a->opt.duration_s = x; break;
        case 'i': a->opt.sample_interval_s = x; break;
        case 'r': a->opt.rtol = x; break;
        case 'a': a->opt.atol_x_m = x; break;
        case 'v':
            if (iso) {
                fprintf(stderr, "tow isometric: the block is held still; for a moving block use "
                                "tow isokinetic --speed\n");
                return -1;
            }
            a->opt.speed_m_s = x;
            break;
        default:
            cli_bad_option(cmd, c, argc, argv);
            return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "tow %s: unexpected argument '%s'; give the muscle with --muscle "
                        "FILE[:NAME]\n", cmd, argv[optind]);
        return -1;
    }
    if (!(a->opt.rtol > 0) || !(a->opt.atol_x_m > 0)) {
        fprintf(stderr, "tow %s: --rtol and --atol must be > 0\n", cmd);
        return -1;
    }
    if (!(a->opt.sum_length_m > 0) || !(a->opt.duration_s > 0) ||
        !(a->opt.sample_interval_s > 0) || a->opt.sample_interval_s > a->opt.duration_s) {
        fprintf(stderr, "tow %s: --sum and --duration must be > 0 and --interval in "
                        "(0, duration]\n", cmd);
        return -1;
    }
    /* The path 0.3 - x must stay positive for the whole run. */
    double x_end = a->opt.start_m + (iso ? 0.0 : a->opt.speed_m_s * a->opt.duration_s);
    if (fabs(a->opt.start_m) >= TOW_PATH_LENGTH_M || fabs(x_end) >= TOW_PATH_LENGTH_M) {
        fprintf(stderr, "tow %s: the block would be at x = %g m; keep |x| < %g m over the run "
                        "(change --start, --speed or --duration)\n", cmd,
                fabs(a->opt.start_m) >= TOW_PATH_LENGTH_M ? a->opt.start_m : x_end,
                TOW_PATH_LENGTH_M);
        return -1;
    }
    return 0;
}

/* The base muscle: from --muscle (one muscle, or the second of two), or built in. */
static int load_base(const char *cmd, const char *file, tow_muscle *base)
{
    if (!file) {
        if (tow_experiment_base_muscle(base)) {
            fprintf(stderr, "tow %s: out of memory\n", cmd);
            return -1;
        }
        return 0;
    }
    tow_diag_list diag = {0};
    tow_muscle *models = NULL;
    int n = tow_entry_load_models(file, &models, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    if (n < 0)
        return -1;
    int rc = -1;
    if (n == 1 || n == 2) {
        rc = tow_muscle_copy(base, &models[n - 1]);
        if (rc)
            fprintf(stderr, "tow %s: out of memory\n", cmd);
    } else {
        fprintf(stderr, "%s: error: expected one muscle (or two: the second is used), found %d\n",
                file, n);
    }
    tow_entry_free_models(models, n);
    return rc;
}

static void mot_name(char *buf, size_t n, const ratio_args *a, double ratio)
{
    snprintf(buf, n, "%s_ratio_%g.mot", a->cmd, ratio);
}

/* The table as CSV text (caller frees; NULL when out of memory). */
static char *csv_text(const ratio_args *a, const tow_ratio_result *res)
{
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    if (!f)
        return NULL;
    fputs("ratio,l0_m,lsT_m,steady_force_N,final_force_N,peak_force_N,peak_time_s,"
          "active_peak_force_N,active_peak_time_s,passive_start_N,passive_peak_N,t50_s,t90_s,"
          "rise_reference_N,settled,settle_time_s,mot\n", f);
    for (int i = 0; i < a->ratio_count; i++) {
        const tow_ratio_result *r = &res[i];
        char base[256];
        mot_name(base, sizeof base, a, r->ratio);
        int iso = a->opt.motion == TOW_MOTION_FIXED;
        fprintf(f, "%g,", r->ratio);
        csv_num(f, r->optimal_fiber_length_m, ",");
        csv_num(f, r->tendon_slack_length_m, ",");
        csv_num(f, r->steady_force_N, ",");
        csv_num(f, r->final_force_N, ",");
        csv_num(f, r->peak_force_N, ",");
        csv_num(f, r->peak_time_s, ",");
        csv_num(f, r->active_peak_force_N, ",");
        csv_num(f, r->active_peak_time_s, ",");
        csv_num(f, r->passive_start_N, ",");
        csv_num(f, r->passive_peak_N, ",");
        csv_num(f, r->t50_s, ",");
        csv_num(f, r->t90_s, ",");
        csv_num(f, r->rise_reference_N, ",");
        if (iso)
            fprintf(f, "%d,%g,", r->settled, r->settle_time_s);
        else
            fputs(",,", f);
        fprintf(f, "%s\n", base);
    }
    if (fclose(f)) {
        free(text);
        return NULL;
    }
    return text;
}

static void print_table(const ratio_args *a, const tow_muscle *base, const tow_ratio_result *res)
{
    int iso = a->opt.motion == TOW_MOTION_FIXED;
    printf("tow %s: %s (F0 %g N, alpha0 %g deg, vmax %g l0/s), lsT + l0 = %g m, passive force %s\n",
           a->cmd, base->name, base->max_force_N, base->pennation_angle_rad * 180.0 / M_PI,
           1.0 / base->timescale_s, a->opt.sum_length_m, a->opt.passive_on ? "on" : "off");
    if (iso)
        printf("block held at x = %g m, full excitation from t = 0, %g s recorded\n",
               a->opt.start_m, a->opt.duration_s);
    else
        printf("block from x = %g m at %g m/s, full excitation from t = 0, %g s recorded\n",
               a->opt.start_m, a->opt.speed_m_s, a->opt.duration_s);
    /* Active and passive apart (the lab times the active force); with
     * passive force off the passive columns are 0. */
    printf("%7s %8s %8s %11s %11s %10s %13s %10s %11s %9s %9s\n", "lsT/l0", "l0 (m)", "lsT (m)",
           iso ? "steady (N)" : "final (N)", "peak (N)", "t_peak (s)", "active pk (N)",
           "t_act (s)", "passive0 (N)", "t50 (s)", "t90 (s)");
    for (int i = 0; i < a->ratio_count; i++) {
        const tow_ratio_result *r = &res[i];
        char t50[32] = "-", t90[32] = "-";
        if (isfinite(r->t50_s)) snprintf(t50, sizeof t50, "%.4f", r->t50_s);
        if (isfinite(r->t90_s)) snprintf(t90, sizeof t90, "%.4f", r->t90_s);
        printf("%7g %8.4f %8.4f %11.3f %11.3f %10.3f %13.3f %10.3f %11.3f %9s %9s%s\n", r->ratio,
               r->optimal_fiber_length_m, r->tendon_slack_length_m,
               iso ? r->steady_force_N : r->final_force_N, r->peak_force_N, r->peak_time_s,
               r->active_peak_force_N, r->active_peak_time_s, r->passive_start_N, t50, t90,
               iso && !r->settled ? "  (not settled)" : "");
    }
    if (iso)
        printf("t50, t90: the whole force reaching 50 %% and 90 %% of its steady value\n");
    else
        printf("t50, t90: the active part reaching 50 %% and 90 %% of its peak (active pk, at "
               "t_act);\npassive0: what the passive fiber carries at t = 0\n");
}

/* Overlay: (a) force against time, (b) l/l0 against time, one colour per
 * ratio; isometric adds each ratio's steady force as a dotted line. */
static int overlay(const ratio_args *a, const tow_ratio_result *res, tow_outdir *out,
                   const char *name)
{
    plot_session ps;
    if (plot_begin(&ps, a->cmd))
        return -1;
    int rc = -1;
    char *body = NULL;
    size_t size = 0;
    char data[300];
    plot_path(&ps, "ratios.dat", data, sizeof data);
    FILE *d = fopen(data, "w");
    if (!d) {
        fprintf(stderr, "tow %s: cannot write the plot data %s\n", a->cmd, data);
        goto out;
    }
    /* One gnuplot data block per ratio (blocks separated by two blank lines). */
    for (int i = 0; i < a->ratio_count; i++) {
        const tow_trajectory *tr = &res[i].run.trajectory;
        fprintf(d, "# lsT/l0 = %g\n", res[i].ratio);
        for (int k = 0; k < tr->count; k++)
            fprintf(d, "%.10g %.10g %.10g\n", tr->rows[k].time_s, tr->rows[k].tendon_force_N[1],
                    tr->rows[k].fiber_length_m[1] / res[i].optimal_fiber_length_m);
        fputs("\n\n", d);
    }
    if (fclose(d)) {
        fprintf(stderr, "tow %s: cannot write the plot data %s\n", a->cmd, data);
        goto out;
    }
    FILE *f = open_memstream(&body, &size);
    if (!f)
        goto out;
    int iso = a->opt.motion == TOW_MOTION_FIXED;
    fputs("set grid\nset autoscale xfix\nset key outside right top\n"
          "set lmargin at screen 0.10\nset rmargin at screen 0.75\n", f);
    if (iso)
        fprintf(f, "set multiplot layout 2,1 title 'isometric, block at x = %g m, lsT + l0 = %g m, "
                   "passive force %s'\n", a->opt.start_m, a->opt.sum_length_m,
                a->opt.passive_on ? "on" : "off");
    else
        fprintf(f, "set multiplot layout 2,1 title 'isokinetic, x = %g m + %g m/s t, lsT + l0 = "
                   "%g m, passive force %s'\n", a->opt.start_m, a->opt.speed_m_s,
                a->opt.sum_length_m, a->opt.passive_on ? "on" : "off");
    fputs("set title '(a) muscle force'\nset ylabel 'tendon force (N)'\nunset xlabel\nplot ", f);
    for (int i = 0; i < a->ratio_count; i++) {
        if (i)
            fputs(", \\\n     ", f);
        plot_quote(f, data);
        fprintf(f, " index %d using 1:2 with lines lt %d lw 2 title 'lsT/l0 = %g'", i, i + 1,
                res[i].ratio);
        if (iso && isfinite(res[i].steady_force_N))
            fprintf(f, ", %.9g with lines lt %d dt 3 lw 1 notitle", res[i].steady_force_N, i + 1);
    }
    if (iso)
        fputs(", NaN with lines lt -1 dt 3 lw 1 title 'steady force'", f);
    fputs("\nset title '(b) fiber length'\nset ylabel 'fiber length / l0'\n"
          "set xlabel 'time (s)'\nplot ", f);
    for (int i = 0; i < a->ratio_count; i++) {
        if (i)
            fputs(", \\\n     ", f);
        plot_quote(f, data);
        fprintf(f, " index %d using 1:3 with lines lt %d lw 2 title 'lsT/l0 = %g'", i, i + 1,
                res[i].ratio);
    }
    fputs("\nunset multiplot\n", f);
    if (fclose(f))
        goto out;
    plot_dest dest = {out, TOW_REPLACE_BACKUP};
    rc = plot_render(&ps, name, &dest, OVERLAY_WIDTH_PX, OVERLAY_HEIGHT_PX, body);
out:
    free(body);
    plot_end(&ps);
    return rc;
}

static int run_ratios(const char *cmd, int argc, char **argv)
{
    ratio_args a;
    int rc = ratio_parse(cmd, argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    tow_muscle base;
    if (load_base(cmd, a.muscle_file, &base))
        return 2;
    tow_outdir *out = open_out(cmd, a.out_dir);
    if (!out) {
        tow_muscle_free(&base);
        return 2;
    }
    tow_ratio_result res[MAX_RATIOS];
    memset(res, 0, sizeof res);
    int status = 0, done = 0;
    tow_diag_list diag = {0};
    for (; done < a.ratio_count; done++) {
        if (tow_ratio_run(&base, a.ratios[done], &a.opt, &res[done], &diag)) {
            tow_diag_print(&diag, stderr);
            fprintf(stderr, "tow %s: the run at lsT/l0 = %g failed\n", cmd, a.ratios[done]);
            status = 1;
            done++;
            goto out;
        }
        char mot[256], title[128];
        mot_name(mot, sizeof mot, &a, a.ratios[done]);
        snprintf(title, sizeof title, "%s_%s_ratio_%g", res[done].muscle.name, cmd,
                 a.ratios[done]);
        char *text = tow_mot_text(title, &res[done].run.trajectory, NULL, res[done].muscle.name);
        int bad = out_write(out, mot, text);
        free(text);
        if (bad) {
            status = 2;
            done++;
            goto out;
        }
    }
    print_table(&a, &base, res);
    char name[256];
    snprintf(name, sizeof name, "%s.csv", cmd);
    char *csv = csv_text(&a, res);
    int bad = out_write(out, name, csv);
    free(csv);
    if (bad) {
        status = 2;
        goto out;
    }
    printf("wrote %d .mot files and %s/%s\n", a.ratio_count, a.out_dir, name);
    if (a.plot) {
        snprintf(name, sizeof name, "%s_force", cmd);
        if (overlay(&a, res, out, name)) {
            status = 1;
            goto out;
        }
        printf("wrote %s/%s.png and %s/%s.svg\n", a.out_dir, name, a.out_dir, name);
    }
    if (out_finish(out))
        status = 2;
out:
    for (int i = 0; i < done; i++)
        tow_ratio_result_free(&res[i]);
    tow_diag_free(&diag);
    tow_muscle_free(&base);
    tow_outdir_close(out);
    return status;
}

int cmd_isometric(int argc, char **argv) { return run_ratios("isometric", argc, argv); }
int cmd_isokinetic(int argc, char **argv) { return run_ratios("isokinetic", argc, argv); }

/* ---- tow sweep -------------------------------------------------------------- */

static void sweep_usage(FILE *out)
{
    fputs("usage: tow sweep ENTRY.msl --param NAME=LO:HI:N --against OPPONENT.msl [options]\n"
          "Vary one design parameter of ENTRY over N evenly spaced values from LO to HI;\n"
          "each variant plays OPPONENT under tournament conditions (1 s, block free from\n"
          "rest at x = 0, passive force off, each muscle's own excitation), ENTRY as\n"
          "muscle 1 on the left. The result is x(1) and the margin -x(1): how far the\n"
          "block ended on the entry's side (> 1e-6 m: the entry wins; within 1e-6 m: a\n"
          "tie, the tie-breaks are not applied here). The engine is mirror-symmetric,\n"
          "so sides do not change the outcome.\n\n"
          "NAME (units as in the .msl file) and what is kept (--coupling rules):\n"
          "  max_force N                  F0 l0 (the volume) kept: l0 = V / F0;\n"
          "                               the power F0 vmax l0 is then kept too\n"
          "  optimal_fiber_length m       the volume kept: F0 = V / l0 (and the power)\n"
          "  tendon_slack_length m        nothing coupled\n"
          "  pennation_angle deg          nothing coupled (F0 stays the fiber's force)\n"
          "  timescale s                  the power F0 l0 / timescale kept: F0 scales\n"
          "  vmax l0/s (or max_contraction_velocity)  the same, with vmax = 1/timescale\n"
          "  activation_timeconstant s    tau_deact kept (the gap tau_deact - tau_act moves)\n"
          "  deactivation_timeconstant s  tau_act kept\n"
          "Coupling keeps the entry's own budget: an entry at the volume and power limits\n"
          "stays at them, so the sweep compares designs a student could submit. The CSV\n"
          "shows each variant's volume and power and whether its architecture and time\n"
          "constants are within the rules (the excitation is the entry's, unchanged).\n\n"
          "options:\n"
          "  --param NAME=LO:HI:N  the parameter and its range (N from 1 to 1000)\n"
          "  --against FILE    the opponent (.msl with one muscle)\n"
          "  --coupling rules|none  keep the coupled quantities (default) or vary NAME alone\n"
          "  --rules FILE      rules for the volume and the within_rules column (default:\n"
          "                    the shipped constraints/rules.txt)\n"
          "  --out DIR         output folder (default sweep; created if missing). It collects\n"
          "                    sweeps: another parameter's files stay; a file tow did not\n"
          "                    write is kept as NAME.~N~\n"
          "  --no-plot         skip the figure\n\n"
          "writes DIR/sweep_NAME.csv (columns parameter, value, unit, max_force_N, l0_m,\n"
          "timescale_s, volume_cm3, power_W, within_rules, x1_m, margin_m, result) and\n"
          "DIR/sweep_NAME.png/.svg (margin in mm against the value, the entry as\n"
          "submitted circled, jumps not joined by a line).\n\n"
          "Exit status: 0 done; 1 a match failed or the plot could not be made; 2 a wrong\n"
          "call, a file that cannot be used or an output that cannot be written.\n",
          out);
}

typedef struct {
    const char *entry_file;     /* ENTRY.msl */
    const char *opponent_file;  /* --against */
    const char *rules_file;     /* --rules, or NULL for the shipped rules */
    const char *out_dir;        /* --out */
    int plot;                   /* 0 with --no-plot */
    int coupled;                /* --coupling rules (1) or none (0) */
    tow_sweep_param param;      /* from --param */
    double lo, hi;              /* range, in the parameter's unit */
    int n;                      /* number of values */
    double rtol;                /* --rtol, or 0 for the tournament's */
    double atol_x_m;            /* --atol, m, or 0 for the tournament's */
} sweep_args;

static int parse_param(const char *text, sweep_args *a)
{
    char name[128];
    const char *eq = strchr(text, '=');
    if (!eq || eq == text || (size_t)(eq - text) >= sizeof name) {
        fprintf(stderr, "tow sweep: --param expects NAME=LO:HI:N (e.g. "
                        "optimal_fiber_length=0.05:0.2:16), found '%s'\n", text);
        return -1;
    }
    snprintf(name, sizeof name, "%.*s", (int)(eq - text), text);
    int p = tow_sweep_param_from_name(name);
    if (p < 0) {
        fprintf(stderr, "tow sweep: '%s' is not a sweepable parameter; use one of", name);
        for (int k = 0; k < TOW_SWEEP_PARAM_COUNT; k++)
            fprintf(stderr, " %s", tow_sweep_param_name(k));
        fputc('\n', stderr);
        return -1;
    }
    a->param = p;
    char *end;
    errno = 0;
    a->lo = strtod(eq + 1, &end);
    int ok = end != eq + 1 && *end == ':';
    if (ok) {
        const char *s = end + 1;
        a->hi = strtod(s, &end);
        ok = end != s && *end == ':';
    }
    long n = 0;
    if (ok) {
        const char *s = end + 1;
        n = strtol(s, &end, 10);
        ok = end != s && !*end && errno == 0 && isfinite(a->lo) && isfinite(a->hi);
    }
    if (!ok || n < 1 || n > MAX_SWEEP_POINTS) {
        fprintf(stderr, "tow sweep: --param %s: expected LO:HI:N with N from 1 to %d after "
                        "the '=', found '%s'\n", name, MAX_SWEEP_POINTS, eq + 1);
        return -1;
    }
    a->n = (int)n;
    return 0;
}

static int sweep_parse(int argc, char **argv, sweep_args *a)
{
    memset(a, 0, sizeof *a);
    a->out_dir = "sweep";
    a->plot = 1;
    a->coupled = 1;
    int have_param = 0;
    static const struct option opts[] = {
        {"param", required_argument, NULL, 'P'},
        {"coupling", required_argument, NULL, 'c'},
        {"against", required_argument, NULL, 'A'},
        {"out", required_argument, NULL, 'o'},
        {"rules", required_argument, NULL, 'R'},
        {"rtol", required_argument, NULL, 'r'},
        {"atol", required_argument, NULL, 'a'},
        {"no-plot", no_argument, NULL, 'n'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    int c, idx;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
        const char *v = optarg;
        switch (c) {
        case 'h': sweep_usage(stdout); return 1;
        case 'n': a->plot = 0; break;
        case 'P':
            if (parse_param(v, a))
                return -1;
            have_param = 1;
            break;
        case 'c':
            if (strcmp(v, "rules") && strcmp(v, "none")) {
                fprintf(stderr, "tow sweep: --coupling takes rules or none, found '%s'\n", v);
                return -1;
            }
            a->coupled = !strcmp(v, "rules");
            break;
        case 'A': a->opponent_file = v; break;
        case 'o': a->out_dir = v; break;
        case 'R': a->rules_file = v; break;
        case 'r': case 'a': {
            double x;
            if (cli_double("sweep", opts[idx].name, v, &x))
                return -1;
            if (!(x > 0)) {
                fprintf(stderr, "tow sweep: --%s must be > 0\n", opts[idx].name);
                return -1;
            }
            if (c == 'r') a->rtol = x;
            else a->atol_x_m = x;
            break;
        }
        default:
            cli_bad_option("sweep", c, argc, argv);
            return -1;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (!a->entry_file) {
            a->entry_file = argv[i];
        } else {
            fprintf(stderr, "tow sweep: one entry at a time, found a second: '%s'\n", argv[i]);
            return -1;
        }
    }
    if (!a->entry_file || !have_param || !a->opponent_file) {
        fprintf(stderr, "tow sweep: needs ENTRY.msl, --param NAME=LO:HI:N and --against "
                        "OPPONENT.msl (see tow sweep --help)\n");
        return -1;
    }
    return 0;
}

/* Load a file that must hold exactly one muscle (an entry). */
static int load_entry(const char *file, tow_muscle *out)
{
    tow_diag_list diag = {0};
    int rc = tow_entry_load_one(file, out, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    return rc;
}

static const char *verdict(double margin_m)
{
    return margin_m > TOW_MATCH_TIE_X_M ? "entry" : margin_m < -TOW_MATCH_TIE_X_M ? "opponent"
                                                                            : "tie";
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

/* Is the step from point i - 1 to i a jump (a fiber falling off its
 * force-length curve), not a slope? More than five times the median step
 * and more than a tenth of the range: the figure does not join it. */
static int is_jump(const tow_sweep_point *pts, int n, int i)
{
    if (n < 3)
        return 0;
    double lo = INFINITY, hi = -INFINITY, *d = malloc((size_t)n * sizeof *d);
    if (!d)
        return 0;
    for (int k = 0; k < n; k++) {
        lo = fmin(lo, pts[k].margin_m);
        hi = fmax(hi, pts[k].margin_m);
        if (k)
            d[k - 1] = fabs(pts[k].margin_m - pts[k - 1].margin_m);
    }
    for (int a = 1; a < n - 1; a++)     /* insertion sort of n - 1 steps */
        for (int b = a; b > 0 && d[b - 1] > d[b]; b--) {
            double t = d[b]; d[b] = d[b - 1]; d[b - 1] = t;
        }
    double median = d[(n - 1) / 2], step = fabs(pts[i].margin_m - pts[i - 1].margin_m);
    free(d);
    return step > 5.0 * median && step > 0.1 * (hi - lo);
}

static int sweep_plot(const sweep_args *a, const tow_muscle *entry, const tow_muscle *opp,
                      const tow_sweep_point *pts, double own_margin_m, tow_outdir *out,
                      const char *name_out)
{
    plot_session ps;
    if (plot_begin(&ps, "sweep"))
        return -1;
    int rc = -1;
    char *body = NULL;
    size_t size = 0;
    char data[300], mark[300];
    plot_path(&ps, "sweep.dat", data, sizeof data);
    plot_path(&ps, "submitted.dat", mark, sizeof mark);
    FILE *d = fopen(data, "w");
    if (!d)
        goto out;
    /* Margins in mm (a class reads 12.3 mm, not 0.0123 m); a blank line
     * where the margin jumps, so gnuplot does not draw a slope there. */
    for (int i = 0; i < a->n; i++) {
        if (i && is_jump(pts, a->n, i))
            fputc('\n', d);
        fprintf(d, "%.12g %.12g\n", pts[i].value, 1000.0 * pts[i].margin_m);
    }
    if (fclose(d))
        goto out;
    d = fopen(mark, "w");
    if (!d)
        goto out;
    fprintf(d, "%.12g %.12g\n", own_value(entry, a->param), 1000.0 * own_margin_m);
    if (fclose(d))
        goto out;
    FILE *f = open_memstream(&body, &size);
    if (!f)
        goto out;
    const char *name = tow_sweep_param_name(a->param), *unit = tow_sweep_param_unit(a->param);
    fputs("set grid\nset autoscale xfix\nset offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\n"
          "set key below horizontal\nset title ", f);
    char title[512];
    snprintf(title, sizeof title, "%s (left) against %s: %s swept%s", entry->name, opp->name, name,
             a->coupled ? " (coupled quantities kept)" : " alone");
    plot_quote(f, title);
    fprintf(f, "\nset xlabel '%s (%s)'\n", name, unit);
    fputs("set ylabel 'margin -x(1 s) toward the entry (mm)'\n", f);
    fputs("plot 0 with lines lt -1 lw 1 title 'above 0: the entry wins', \\\n     ", f);
    plot_quote(f, data);
    fputs(" using 1:2 with linespoints lt 1 lw 2 pt 7 title ", f);
    plot_quote(f, entry->name);
    fputs(", \\\n     ", f);
    plot_quote(f, mark);
    fputs(" using 1:2 with points lt 7 pt 6 ps 3 lw 2 title 'as submitted'\n", f);
    if (fclose(f))
        goto out;
    plot_dest dest = {out, TOW_REPLACE_BACKUP};
    rc = plot_render(&ps, name_out, &dest, OVERLAY_WIDTH_PX, 550, body);
out:
    if (rc && !body)
        fprintf(stderr, "tow sweep: cannot write the plot data in %s\n", ps.dir);
    free(body);
    plot_end(&ps);
    return rc;
}

int cmd_sweep(int argc, char **argv)
{
    sweep_args a;
    int rc = sweep_parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    tow_muscle entry, opp;
    memset(&entry, 0, sizeof entry);
    memset(&opp, 0, sizeof opp);
    tow_rules rules;
    memset(&rules, 0, sizeof rules);
    tow_sweep_point *pts = NULL;
    tow_diag_list diag = {0};
    int status = 2;
    if (load_entry(a.entry_file, &entry) || load_entry(a.opponent_file, &opp))
        goto out;
    char rules_path[4096];
    if (a.rules_file)
        snprintf(rules_path, sizeof rules_path, "%s", a.rules_file);
    else if (tow_rules_find_data("rules.txt", rules_path, sizeof rules_path)) {
        fprintf(stderr, "tow sweep: cannot find the shipped rules.txt; give one with --rules "
                        "FILE or set TOW_DATA_DIR\n");
        goto out;
    }
    if (tow_rules_read(rules_path, &rules, &diag)) {
        tow_diag_print(&diag, stderr);
        goto out;
    }
    if (!(pts = calloc((size_t)a.n, sizeof *pts))) {
        fprintf(stderr, "tow sweep: out of memory\n");
        goto out;
    }
    /* Check every value before the first match, so a bad range fails at once. */
    for (int i = 0; i < a.n; i++) {
        double v = a.n == 1 ? a.lo : i == a.n - 1 ? a.hi : a.lo + (a.hi - a.lo) * i / (a.n - 1);
        tow_muscle probe;
        if (tow_muscle_copy(&probe, &entry)) {
            fprintf(stderr, "tow sweep: out of memory\n");
            goto out;
        }
        int bad = tow_sweep_apply(&probe, a.param, v, a.coupled, &diag);
        tow_muscle_free(&probe);
        if (bad) {
            tow_diag_print(&diag, stderr);
            goto out;
        }
    }
    tow_outdir *outd = open_out("sweep", a.out_dir);
    if (!outd)
        goto out;
    /* Tournament conditions (the one definition, match/match.c), with
     * the tolerances the user asked for. */
    tow_sim_options sim;
    tow_match_sim_options(&sim, 0);
    if (a.rtol > 0)
        sim.rtol = a.rtol;
    if (a.atol_x_m > 0)
        sim.atol_x_m = a.atol_x_m;
    if (tow_sweep_run(&entry, &opp, &sim, a.param, a.lo, a.hi, a.n, a.coupled, pts, &diag)) {
        tow_diag_print(&diag, stderr);
        status = 1;
        tow_outdir_close(outd);
        goto out;
    }
    /* The entry as submitted, for reference (the same conditions). */
    tow_sim_result base;
    if (tow_simulate(&entry, &opp, &sim, &base, &diag)) {
        tow_diag_print(&diag, stderr);
        tow_sim_result_free(&base);
        status = 1;
        tow_outdir_close(outd);
        goto out;
    }
    double own_margin = 0.0 - base.x_final_m;
    const char *name = tow_sweep_param_name(a.param), *unit = tow_sweep_param_unit(a.param);
    printf("tow sweep: %s (left, muscle 1) against %s (right), %s from %g to %g %s in %d "
           "values, %s\n", entry.name, opp.name, name, a.lo, a.hi, unit, a.n,
           a.coupled ? "coupled quantities kept" : "nothing else changed");
    printf("as submitted (%s = %g %s): x(1) = %+.6f m, margin %+.6f m (%s)\n", name,
           own_value(&entry, a.param), unit, base.x_final_m + 0.0, own_margin,
           verdict(own_margin));
    tow_sim_result_free(&base);
    char *csv = NULL;
    size_t csv_size = 0;
    FILE *f = open_memstream(&csv, &csv_size);
    if (!f) {
        tow_outdir_close(outd);
        goto out;
    }
    fputs("parameter,value,unit,max_force_N,l0_m,timescale_s,volume_cm3,power_W,within_rules,"
          "x1_m,margin_m,result\n", f);
    printf("%12s %10s %10s %10s %11s %9s %6s %11s %11s  %s\n", unit, "F0 (N)", "l0 (m)",
           "tau_c (s)", "V (cm^3)", "P (W)", "legal", "x(1) (m)", "margin (m)", "result");
    for (int i = 0; i < a.n; i++) {
        const tow_sweep_point *p = &pts[i];
        tow_muscle v;
        if (tow_muscle_copy(&v, &entry)) {
            fclose(f);
            free(csv);
            tow_outdir_close(outd);
            goto out;
        }
        tow_sweep_apply(&v, a.param, p->value, a.coupled, NULL);
        /* The rules' own formulas and range test (constraints/quantities.c). */
        tow_rules_quantities q;
        int legal = tow_rules_model_breaks(&rules, &v, &q) < 0;
        double volume = q.volume_cm3, power = q.power_W;
        tow_muscle_free(&v);
        fprintf(f, "%s,%.9g,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g,%s\n", name, p->value, unit,
                p->max_force_N, p->optimal_fiber_length_m, p->timescale_s, volume, power, legal,
                p->x_final_m, p->margin_m, verdict(p->margin_m));
        printf("%12.6g %10.3f %10.4f %10.4f %11.3f %9.3f %6s %+11.6f %+11.6f  %s\n", p->value,
               p->max_force_N, p->optimal_fiber_length_m, p->timescale_s, volume, power,
               legal ? "yes" : "no", p->x_final_m + 0.0, p->margin_m + 0.0, verdict(p->margin_m));
    }
    int bad = fclose(f);
    char file[256];
    snprintf(file, sizeof file, "sweep_%s.csv", name);
    /* The folder collects sweeps: each parameter's files stay until that
     * parameter is swept again. */
    if (bad || tow_outdir_keep_earlier(outd) || out_write(outd, file, bad ? NULL : csv)) {
        free(csv);
        tow_outdir_close(outd);
        goto out;
    }
    free(csv);
    printf("wrote %s/%s\n", a.out_dir, file);
    status = 0;
    if (a.plot) {
        snprintf(file, sizeof file, "sweep_%s", name);
        if (sweep_plot(&a, &entry, &opp, pts, own_margin, outd, file))
            status = 1;
        else
            printf("wrote %s/%s.png and %s/%s.svg\n", a.out_dir, file, a.out_dir, file);
    }
    if (out_finish(outd))
        status = 2;
    tow_outdir_close(outd);
out:
    free(pts);
    tow_rules_free(&rules);
    tow_diag_free(&diag);
    tow_muscle_free(&entry);
    tow_muscle_free(&opp);
    return status;
}
