/* cmd_simulate.c - `tow simulate`: one simulation, a summary, a .mot file. */
#include "cli_util.h"
#include "commands.h"
#include "tow_match.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fputs("usage: tow simulate FILE.msl [options]          (a file with two muscles: the\n"
          "                                                 first is muscle 1, on the left)\n"
          "       tow simulate LEFT.msl RIGHT.msl [options] (two entries, one muscle each)\n"
          "A file with a single muscle is simulated alone, as muscle 2 (the lab's\n"
          "exploration muscle) unless --side left. FILE.msl:NAME takes the muscle NAME\n"
          "out of a file with many (a whole SIMM model).\n\n"
          "Conditions: two entries (LEFT.msl RIGHT.msl) run as a tournament match does,\n"
          "passive fiber force OFF, so x(1) is the tournament's number for the pair; one\n"
          "file runs as the lab's experiments, passive force ON, as its file describes\n"
          "it. --passive on|off chooses; every output (terminal, JSON, .mot header)\n"
          "says which conditions ran.\n\n"
          "options:\n"
          "  --out FILE        motion file to write (OpenSim .mot); without it no file is\n"
          "                    written. An existing FILE is kept as FILE.~N~ (numbered\n"
          "                    backup) unless --force\n"
          "  --force           replace an existing --out file without a backup\n"
          "  --duration S      simulated time in seconds (default 1)\n"
          "  --fixed X0        isometric: the block held at X0 metres\n"
          "  --speed V         isokinetic: the block moves at V m/s ...\n"
          "  --start X0        ... from X0 metres (also the free block's start; default 0)\n"
          "  --passive on|off  passive fiber force (default: off for two entries, as the\n"
          "                    tournament rules; on for one file, as the model)\n"
          "  --rtol R          relative tolerance of the integrator (default 3e-8)\n"
          "  --atol A          absolute tolerance on x in metres (default 3e-10)\n"
          "  --interval S      .mot sample spacing in seconds (default 0.001)\n"
          "  --side left|right where a lone muscle goes (default right)\n"
          "  --json            print the summary as JSON\n\n"
          "Exit status: 0 simulated, 1 the simulation failed, 2 wrong call, a file that\n"
          "cannot be used, or a motion file that cannot be written.\n",
          out);
}

typedef struct {
    const char *out_path;       /* .mot to write, NULL for none */
    int force;                  /* --force: replace out_path without a backup */
    int json;                   /* summary as JSON */
    tow_simulation_options run; /* the files, the side of a lone muscle, the engine's options */
} sim_args;

/* After the options: the files, the motion, the engine's limits. 0 or -1. */
static int finish(int argc, char **argv, int have_fixed, int have_speed, int passive_given,
                  sim_args *a)
{
    for (int i = optind; i < argc; i++) {
        if (a->run.file_count < 2) {
            a->run.files[a->run.file_count++] = argv[i];
        } else {
            fprintf(stderr, "tow simulate: at most two .msl files, found a third: '%s'\n",
                    argv[i]);
            return -1;
        }
    }
    if (a->run.file_count == 0) {
        usage(stderr);
        return -1;
    }
    if (have_fixed && have_speed) {
        fprintf(stderr, "tow simulate: --fixed and --speed exclude each other\n");
        return -1;
    }
    if (!passive_given)
        tow_simulation_default_conditions(&a->run);
    a->run.sim.motion = have_fixed ? TOW_MOTION_FIXED : have_speed ? TOW_MOTION_SPEED
                                                                : TOW_MOTION_FREE;
    char msg[256];
    if (tow_simulation_check(&a->run, msg, sizeof msg)) {
        fprintf(stderr, "tow simulate: %s\n", msg);
        return -1;
    }
    return 0;
}

static int parse(int argc, char **argv, sim_args *a)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, 'o'},
        {"force", no_argument, NULL, 'F'},
        {"duration", required_argument, NULL, 'd'},
        {"fixed", required_argument, NULL, 'x'},
        {"speed", required_argument, NULL, 'v'},
        {"start", required_argument, NULL, 's'},
        {"rtol", required_argument, NULL, 'r'},
        {"atol", required_argument, NULL, 'a'},
        {"interval", required_argument, NULL, 'i'},
        {"passive", required_argument, NULL, 'p'},
        {"side", required_argument, NULL, 'S'},
        {"json", no_argument, NULL, 'j'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(a, 0, sizeof *a);
    tow_simulation_defaults(&a->run);
    int have_speed = 0, have_fixed = 0, passive_given = 0, c, idx;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
        const char *v = optarg;
        double x = 0;
        if (strchr("dxvsrai", c) && c && cli_double("simulate", opts[idx].name, v, &x))
            return -1;
        switch (c) {
        case 'h': usage(stdout); return 1;
        case 'j': a->json = 1; break;
        case 'F': a->force = 1; break;
        case 'o': a->out_path = strcmp(v, "-") ? v : NULL; break;
        case 'd': a->run.sim.duration_s = x; break;
        case 'x': a->run.sim.start_m = x; have_fixed = 1; break;
        case 'v': a->run.sim.speed_m_s = x; have_speed = 1; break;
        case 's': a->run.sim.start_m = x; break;
        case 'r': a->run.sim.rtol = x; break;
        case 'a': a->run.sim.atol_x_m = x; break;
        case 'i': a->run.sim.sample_interval_s = x; break;
        case 'p':
            if (cli_word("simulate", "--passive", v, "on", "off", &a->run.sim.passive_on))
                return -1;
            passive_given = 1;
            break;
        case 'S':
            if (cli_word("simulate", "--side", v, "left", "right", &a->run.lone_left))
                return -1;
            break;
        default:
            cli_bad_option_among("simulate", c, argc, argv, opts);
            return -1;
        }
    }
    return finish(argc, argv, have_fixed, have_speed, passive_given, a);
}

/* The run as the --out .mot file. 0, or 2 after printing why. */
static int write_motion(const sim_args *a, const tow_simulation *run)
{
    char *text = tow_simulation_mot(run);
    char kept[4400] = "";
    tow_diag_list diag = {0};
    int rc = 0;
    if (!text || tow_write_file(a->out_path, text, strlen(text),
                                a->force ? TOW_REPLACE_FORCE : TOW_REPLACE_BACKUP, kept,
                                sizeof kept, NULL, &diag)) {
        if (!text)
            fprintf(stderr, "tow simulate: out of memory\n");
        tow_diag_print(&diag, stderr);
        rc = 2;
    } else if (!a->json) {
        printf("wrote %s (%d rows)%s%s\n", a->out_path, run->result.trajectory.count,
               kept[0] ? "; the previous file is kept as " : "", kept);
    }
    tow_diag_free(&diag);
    free(text);
    return rc;
}

int cmd_simulate(int argc, char **argv)
{
    sim_args a;
    int rc = parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    if (!a.out_path)
        a.run.sim.sample_interval_s = 0;
    tow_diag_list diag = {0};
    tow_simulation run;
    int status = tow_simulation_load(&run, &a.run, &diag) ? 2 : 0;
    cli_diag(&diag); /* the errors, or the warnings */
    if (status == 0 && tow_simulation_run(&run, &diag)) {
        tow_diag_print(&diag, stderr);
        status = 1;
    }
    char *json = status == 0 && a.json ? tow_simulation_json(&run) : NULL;
    if (json)
        printf("%s\n", json);
    else if (status == 0 && !a.json)
        tow_simulation_text(&run, stdout);
    free(json);
    if (status == 0 && a.out_path)
        status = write_motion(&a, &run);
    else if (status == 0 && !a.json)
        printf("no motion file written (give --out FILE.mot for one)\n");
    tow_simulation_free(&run);
    tow_diag_free(&diag);
    return status;
}
