/* cmd_simulate.c - `tow simulate`: one simulation, a summary, a .mot file. */
#include "cli_util.h"
#include "commands.h"
#include "tow_bracket.h"
#include "tow_entry.h"

#include <getopt.h>
#include <jansson.h>
#include <math.h>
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
          "The model runs as its file describes it: passive force ON by default (the\n"
          "lab's experiments); --passive off gives tournament conditions.\n\n"
          "options:\n"
          "  --out FILE        motion file to write (OpenSim .mot); without it no file is\n"
          "                    written. An existing FILE is kept as FILE.~N~ (numbered\n"
          "                    backup) unless --force\n"
          "  --force           replace an existing --out file without a backup\n"
          "  --duration S      simulated time in seconds (default 1)\n"
          "  --fixed X0        isometric: the block held at X0 metres\n"
          "  --speed V         isokinetic: the block moves at V m/s ...\n"
          "  --start X0        ... from X0 metres (also the free block's start; default 0)\n"
          "  --passive on|off  passive fiber force (default on, as the model; the\n"
          "                    tournament rules switch it off)\n"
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
    const char *files[2];       /* one or two .msl paths */
    int file_count;
    const char *out_path;       /* .mot to write, NULL for none */
    int force;                  /* --force: replace out_path without a backup */
    int lone_left;              /* a single muscle goes left */
    int json;                   /* summary as JSON */
    tow_sim_options sim;
} sim_args;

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
    tow_sim_options_default(&a->sim);
    a->out_path = NULL;
    int have_speed = 0, have_fixed = 0, c, idx;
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
        case 'd': a->sim.duration_s = x; break;
        case 'x': a->sim.start_m = x; have_fixed = 1; break;
        case 'v': a->sim.speed_m_s = x; have_speed = 1; break;
        case 's': a->sim.start_m = x; break;
        case 'r': a->sim.rtol = x; break;
        case 'a': a->sim.atol_x_m = x; break;
        case 'i': a->sim.sample_interval_s = x; break;
        case 'p':
            if (strcmp(v, "on") && strcmp(v, "off")) {
                fprintf(stderr, "tow simulate: --passive takes on or off, found '%s'\n", v);
                return -1;
            }
            a->sim.passive_on = !strcmp(v, "on");
            break;
        case 'S':
            if (strcmp(v, "left") && strcmp(v, "right")) {
                fprintf(stderr, "tow simulate: --side takes left or right, found '%s'\n", v);
                return -1;
            }
            a->lone_left = !strcmp(v, "left");
            break;
        default:
            cli_bad_option("simulate", c, argc, argv);
            return -1;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (a->file_count < 2) {
            a->files[a->file_count++] = argv[i];
        } else {
            fprintf(stderr, "tow simulate: at most two .msl files, found a third: '%s'\n",
                    argv[i]);
            return -1;
        }
    }
    if (a->file_count == 0) {
        usage(stderr);
        return -1;
    }
    if (have_fixed && have_speed) {
        fprintf(stderr, "tow simulate: --fixed and --speed exclude each other\n");
        return -1;
    }
    if (!(a->sim.duration_s > 0) || !(a->sim.rtol > 0) || !(a->sim.atol_x_m > 0) ||
        a->sim.sample_interval_s < 0) {
        fprintf(stderr, "tow simulate: --duration, --rtol and --atol must be > 0, --interval >= 0\n");
        return -1;
    }
    a->sim.motion = have_fixed ? TOW_MOTION_FIXED : have_speed ? TOW_MOTION_SPEED : TOW_MOTION_FREE;
    if (a->sim.motion == TOW_MOTION_FREE && fabs(a->sim.start_m) > TOW_SUPPORT_GAP_M) {
        fprintf(stderr, "tow simulate: --start must be within the supports, |x0| <= %g m\n",
                TOW_SUPPORT_GAP_M);
        return -1;
    }
    if (!a->out_path)
        a->sim.sample_interval_s = a->sim.sample_interval_s > 0 ? a->sim.sample_interval_s : 0;
    return 0;
}

/* The muscle names of a file, for the message that asks to pick some. */
static void list_names(const tow_muscle *m, int n, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int i = 0; i < n; i++) {
        size_t used = strlen(buf);
        if (used + 8 >= size) {
            snprintf(buf + used, size - used, ", ...");
            return;
        }
        snprintf(buf + used, size - used, "%s%s", i ? ", " : "", m[i].name);
    }
}

/* Load the muscles (the entry pipeline without rules): side[0] left
 * (muscle 1), side[1] right (muscle 2). */
static int load(const sim_args *a, tow_muscle *side[2], tow_muscle *store[2], int counts[2],
                tow_diag_list *diag)
{
    char names[1024];
    for (int f = 0; f < a->file_count; f++) {
        counts[f] = tow_entry_load_models(a->files[f], &store[f], diag);
        if (counts[f] < 0)
            return -1;
    }
    if (a->file_count == 2) {
        for (int f = 0; f < 2; f++)
            if (counts[f] != 1) {
                list_names(store[f], counts[f], names, sizeof names);
                tow_diag_add(diag, TOW_DIAG_ERROR, a->files[f], 0,
                             "an entry file must hold exactly one muscle besides defaultmuscle; "
                             "this one has %d%s%s%s: name one as %s:NAME", counts[f],
                             counts[f] ? " (" : "", names, counts[f] ? ")" : "", a->files[f]);
                return -1;
            }
        side[0] = &store[0][0];
        side[1] = &store[1][0];
        return 0;
    }
    if (counts[0] == 0 || counts[0] > 2) {
        list_names(store[0], counts[0], names, sizeof names);
        tow_diag_add(diag, TOW_DIAG_ERROR, a->files[0], 0,
                     "expected one or two muscles besides defaultmuscle, found %d%s%s%s: pick "
                     "them as %s:NAME [%s:NAME]", counts[0], counts[0] ? " (" : "", names,
                     counts[0] ? ")" : "", a->files[0], a->files[0]);
        return -1;
    }
    if (counts[0] == 2) {
        side[0] = &store[0][0];
        side[1] = &store[0][1];
    } else {
        side[a->lone_left ? 0 : 1] = &store[0][0];
    }
    return 0;
}

static const char *motion_name(tow_motion_kind k)
{
    return k == TOW_MOTION_FIXED ? "fixed" : k == TOW_MOTION_SPEED ? "constant speed" : "free";
}

static void print_text(const sim_args *a, tow_muscle *side[2], const tow_sim_result *r)
{
    const char *n1 = side[0] ? side[0]->name : "(none)", *n2 = side[1] ? side[1]->name : "(none)";
    tow_print_line(stdout, "left (muscle 1): %s    right (muscle 2): %s", n1, n2);  /* names cleaned */
    printf("motion: %s, %g s, passive force %s, rtol %g\n", motion_name(a->sim.motion),
           a->sim.duration_s, a->sim.passive_on ? "on" : "off", a->sim.rtol);
    double x1 = r->x_final_m;
    const char *verdict = fabs(x1) <= TOW_MATCH_TIE_X_M ? "a tie (|x| <= 1e-6 m)"
                          : x1 < 0        ? "left side: muscle 1 wins"
                                          : "right side: muscle 2 wins";
    printf("x(%g s) = %+.9f m   %s\n", a->sim.duration_s, x1,
           a->sim.motion == TOW_MOTION_FREE ? verdict : "(prescribed motion)");
    for (int i = 0; i < 2; i++)
        if (side[i])
            printf("%-6s %-20s peak force %9.3f N   final %9.3f N   excitation integral %.6f\n",
                   i ? "right" : "left", side[i]->name, r->peak_force_N[i], r->final_force_N[i],
                   r->excitation_integral[i]);
    printf("solver: %ld steps, %ld RHS evaluations, %ld restarts (%ld events), %d support hits\n",
           r->steps, r->rhs_evals, r->restarts, r->events, r->support_hits);
}

static void print_json(const sim_args *a, tow_muscle *side[2], const tow_sim_result *r)
{
    json_t *o = json_object();
    json_object_set_new(o, "x1", json_real(r->x_final_m));
    json_object_set_new(o, "x_dot_final", json_real(r->x_dot_final_m_s));
    json_object_set_new(o, "x_integral", json_real(r->x_integral_m_s));
    json_object_set_new(o, "duration", json_real(a->sim.duration_s));
    json_object_set_new(o, "motion", json_string(motion_name(a->sim.motion)));
    json_object_set_new(o, "passive", json_boolean(a->sim.passive_on));
    const char *winner = fabs(r->x_final_m) <= TOW_MATCH_TIE_X_M ? "tie" : r->x_final_m < 0 ? "left" : "right";
    json_object_set_new(o, "winner_side", json_string(winner));
    for (int i = 0; i < 2; i++) {
        json_t *m = json_null();
        if (side[i]) {
            m = json_object();
            json_object_set_new(m, "name", json_string(side[i]->name));
            json_object_set_new(m, "peak_force", json_real(r->peak_force_N[i]));
            json_object_set_new(m, "final_force", json_real(r->final_force_N[i]));
            json_object_set_new(m, "excitation_integral", json_real(r->excitation_integral[i]));
        }
        json_object_set_new(o, i ? "right" : "left", m);
    }
    json_t *s = json_object();
    json_object_set_new(s, "steps", json_integer(r->steps));
    json_object_set_new(s, "rhs_evals", json_integer(r->rhs_evals));
    json_object_set_new(s, "restarts", json_integer(r->restarts));
    json_object_set_new(s, "events", json_integer(r->events));
    json_object_set_new(s, "support_hits", json_integer(r->support_hits));
    json_object_set_new(o, "solver", s);
    json_dumpf(o, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(12));
    fputc('\n', stdout);
    json_decref(o);
}

int cmd_simulate(int argc, char **argv)
{
    sim_args a;
    int rc = parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    if (!a.out_path)
        a.sim.sample_interval_s = 0;
    tow_diag_list diag = {0};
    tow_muscle *side[2] = {NULL, NULL}, *store[2] = {NULL, NULL};
    int counts[2] = {0, 0};
    int status = 0;
    if (load(&a, side, store, counts, &diag)) {
        tow_diag_print(&diag, stderr);
        status = 2;
        goto out;
    }
    tow_diag_print(&diag, stderr); /* warnings */
    tow_diag_free(&diag);
    tow_sim_result r;
    if (tow_simulate(side[0], side[1], &a.sim, &r, &diag)) {
        tow_diag_print(&diag, stderr);
        tow_sim_result_free(&r);
        status = 1;
        goto out;
    }
    if (a.json)
        print_json(&a, side, &r);
    else
        print_text(&a, side, &r);
    if (a.out_path) {
        /* The motion's name line names the muscles ("design_vs_house"), so a
         * plot of it is titled by what was simulated. */
        char title[2 * TOW_NAME_MAX + 8];
        if (side[0] && side[1])
            snprintf(title, sizeof title, "%s_vs_%s", side[0]->name, side[1]->name);
        else
            snprintf(title, sizeof title, "%s", side[0] ? side[0]->name : side[1]->name);
        char *text = tow_mot_text(title, &r.trajectory, side[0] ? side[0]->name : NULL,
                                  side[1] ? side[1]->name : NULL);
        char kept[4400] = "";
        if (!text || tow_write_file(a.out_path, text, strlen(text),
                                    a.force ? TOW_REPLACE_FORCE : TOW_REPLACE_BACKUP, kept,
                                    sizeof kept, NULL, &diag)) {
            if (!text)
                fprintf(stderr, "tow simulate: out of memory\n");
            tow_diag_print(&diag, stderr);
            status = 2;
        } else if (!a.json) {
            printf("wrote %s (%d rows)%s%s\n", a.out_path, r.trajectory.count,
                   kept[0] ? "; the previous file is kept as " : "", kept);
        }
        free(text);
    } else if (!a.json) {
        printf("no motion file written (give --out FILE.mot for one)\n");
    }
    tow_sim_result_free(&r);
out:
    for (int f = 0; f < 2; f++)
        tow_entry_free_models(store[f], counts[f] > 0 ? counts[f] : 0);
    tow_diag_free(&diag);
    return status;
}
