/* cmd_experiment.c - the lab's exploration phase as commands:
 *   tow isometric   lab VII-C.1, force development over tendon/fiber ratios
 *   tow isokinetic  lab VII-C.2, the same with the block moving at constant speed
 *   tow sweep       one design parameter of an entry against an opponent
 * The studies and their output folders are design/'s (ratio_study.c,
 * sweep_study.c); this file parses the options and hands them over. */
#include "cli_util.h"
#include "commands.h"
#include "tow_design.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- tow isometric / tow isokinetic -------------------------------------- */

typedef struct {
    const char *out_dir;        /* --out */
    int plot;                   /* 0 with --no-plot */
    tow_ratio_study_options study; /* the muscle, the ratios, motion, sum, passive, ... */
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
    a->plot = 1;
    a->out_dir = cmd;
    int iso = !strcmp(cmd, "isometric");
    tow_ratio_study_defaults(&a->study, cmd, iso);
    tow_ratio_options *o = &a->study.opt;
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
    char msg[256];
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
        const char *v = optarg;
        double x = 0;
        if (c && strchr("Ssdivra", c) && cli_double(cmd, opts[idx].name, v, &x))
            return -1;
        switch (c) {
        case 'h': ratio_usage(cmd, stdout); return 1;
        case 'n': a->plot = 0; break;
        case 'm': a->study.muscle_file = v; break;
        case 'o': a->out_dir = v; break;
        case 'R':
            if (tow_ratio_study_parse_ratios(&a->study, v, msg, sizeof msg)) {
                fprintf(stderr, "tow %s: %s\n", cmd, msg);
                return -1;
            }
            break;
        case 'p':
            if (cli_word(cmd, "--passive", v, "on", "off", &o->passive_on))
                return -1;
            break;
        case 'S': o->sum_length_m = x; break;
        case 's': o->start_m = x; break;
        case 'd': o->duration_s = x; break;
        case 'i': o->sample_interval_s = x; break;
        case 'r': o->rtol = x; break;
        case 'a': o->atol_x_m = x; break;
        case 'v':
            if (iso) {
                fprintf(stderr, "tow isometric: the block is held still; for a moving block use "
                                "tow isokinetic --speed\n");
                return -1;
            }
            o->speed_m_s = x;
            break;
        default:
            cli_bad_option_among(cmd, c, argc, argv, opts);
            return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "tow %s: unexpected argument '%s'; give the muscle with --muscle "
                        "FILE[:NAME]\n", cmd, argv[optind]);
        return -1;
    }
    if (tow_ratio_study_check(&a->study, msg, sizeof msg)) {
        fprintf(stderr, "tow %s: %s\n", cmd, msg);
        return -1;
    }
    return 0;
}

static int run_ratios(const char *cmd, int argc, char **argv)
{
    ratio_args a;
    int rc = ratio_parse(cmd, argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    return tow_ratio_study_write_folder(&a.study, a.out_dir, a.plot, stdout, stderr);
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
    const char *out_dir;        /* --out */
    int plot;                   /* 0 with --no-plot */
    tow_sweep_study_options study; /* the entry, --against, --rules, --param, ... */
} sweep_args;

static int sweep_parse(int argc, char **argv, sweep_args *a)
{
    memset(a, 0, sizeof *a);
    a->out_dir = "sweep";
    a->plot = 1;
    a->study.coupled = 1;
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
    char msg[512];
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
        const char *v = optarg;
        switch (c) {
        case 'h': sweep_usage(stdout); return 1;
        case 'n': a->plot = 0; break;
        case 'P':
            if (tow_sweep_study_parse_param(v, &a->study, msg, sizeof msg)) {
                fprintf(stderr, "tow sweep: %s\n", msg);
                return -1;
            }
            have_param = 1;
            break;
        case 'c':
            if (cli_word("sweep", "--coupling", v, "rules", "none", &a->study.coupled))
                return -1;
            break;
        case 'A': a->study.opponent_file = v; break;
        case 'o': a->out_dir = v; break;
        case 'R': a->study.rules_file = v; break;
        case 'r': case 'a': {
            double x;
            if (cli_double("sweep", opts[idx].name, v, &x))
                return -1;
            if (!(x > 0)) {
                fprintf(stderr, "tow sweep: --%s must be > 0\n", opts[idx].name);
                return -1;
            }
            if (c == 'r') a->study.rtol = x;
            else a->study.atol_x_m = x;
            break;
        }
        default:
            cli_bad_option_among("sweep", c, argc, argv, opts);
            return -1;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (!a->study.entry_file) {
            a->study.entry_file = argv[i];
        } else {
            fprintf(stderr, "tow sweep: one entry at a time, found a second: '%s'\n", argv[i]);
            return -1;
        }
    }
    if (!a->study.entry_file || !have_param || !a->study.opponent_file) {
        fprintf(stderr, "tow sweep: needs ENTRY.msl, --param NAME=LO:HI:N and --against "
                        "OPPONENT.msl (see tow sweep --help)\n");
        return -1;
    }
    return 0;
}

int cmd_sweep(int argc, char **argv)
{
    sweep_args a;
    int rc = sweep_parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    return tow_sweep_study_write_folder(&a.study, a.out_dir, a.plot, stdout, stderr);
}
