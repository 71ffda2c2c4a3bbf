/* tow.c - the `tow` program: git-style dispatch to one subcommand.
 * tow_main is the whole program; main (cli/main.c for bin/tow,
 * mpi/tow_mpi_main.c for bin/tow-mpi) only sets up around it. */
#include "commands.h"
#include "tow.h"
#include "tow_util.h"

#include <stdio.h>
#include <string.h>

#ifndef TOW_SUNDIALS /* the Makefile says which SUNDIALS built the program */
#define TOW_SUNDIALS "unknown"
#endif

typedef struct {
    const char *name;                   /* subcommand as typed */
    int (*run)(int argc, char **argv);  /* its entry point */
    const char *summary;                /* one line for `tow --help` */
} tow_command;

static const tow_command commands[] = {
    {"simulate",   cmd_simulate,   "simulate one .msl with two muscles, or LEFT.msl RIGHT.msl"},
    {"check",      cmd_check,      "check entries against the class rules"},
    {"submit",     cmd_submit,     "check an entry and store it in the submissions folder"},
    {"tournament", cmd_tournament, "single-elimination tournament over a folder of entries"},
    {"league",     cmd_league,     "every entry against every other, with standings"},
    {"isometric",  cmd_isometric,  "lab VII-C.1: isometric force over tendon/fiber ratios"},
    {"isokinetic", cmd_isokinetic, "lab VII-C.2: isokinetic force over tendon/fiber ratios"},
    {"sweep",      cmd_sweep,      "vary one design parameter against an opponent"},
    {"plot",       cmd_plot,       "plot columns of a .mot file to PNG and SVG"},
    {"view",       cmd_view,       "animate .mot files (block, muscles by activation) in a page"},
    {"design",     cmd_design,     "search for a strong legal muscle (NLopt)"},
    {"metagame",   cmd_metagame,   "designers against each other: iterated best responses"},
    {"serve",      cmd_serve,      "the class's submission server (upload, check, store, publish)"},
    {"roster",     cmd_roster,     "make a roster with fresh tokens for tow serve"},
    {"report",     cmd_report,     "an entry's report and lab-report draft (HTML, PDF, DOCX)"},
    {"edit",       cmd_edit,       "a live editor for one muscle in the browser (sliders, matches)"},
    {"export-osim", cmd_export_osim, "the tug of war as an OpenSim 4 model (.osim)"},
};

static void usage(FILE *out)
{
    fprintf(out, "usage: tow COMMAND [options]   (tow COMMAND --help, or tow help COMMAND, for "
                 "details)\n\n"
                 "Virtual muscle tug of war: Hill-type muscles from SIMM .msl files pull a\n"
                 "20 kg block for one second.\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(out, "  %-11s %s\n", commands[i].name, commands[i].summary);
    fprintf(out, "\nA muscle file is FILE.msl, or FILE.msl:NAME for the muscle NAME of a file\n"
                 "with many. Exit status: 0 success, 1 a negative result (an illegal entry, a\n"
                 "failed run), 2 a wrong call or a file that cannot be used; each command's\n"
                 "--help says which.\n");
}

/* "tow: 'simualte' is not a command (did you mean 'simulate'?); see 'tow --help'" */
static int not_a_command(const char *prog, const char *word)
{
    tow_suggestion s;
    tow_suggest_init(&s, word);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        tow_suggest_consider(&s, commands[i].name);
    tow_suggest_consider(&s, "help");
    if (s.best)
        tow_print_line(stderr, "%s: '%s' is not a command (did you mean '%s'?); see 'tow --help'",
                       prog, word, s.best);
    else
        tow_print_line(stderr, "%s: '%s' is not a command; see 'tow --help'", prog, word);
    return 2;
}

int tow_main(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
        (!strcmp(argv[1], "help") && argc == 2)) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    /* `tow help CMD` is `tow CMD --help`. */
    if (!strcmp(argv[1], "help")) {
        char help[] = "--help";
        char *args[3] = {argv[2], help, NULL};
        for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
            if (!strcmp(argv[2], commands[i].name))
                return commands[i].run(2, args);
        return not_a_command("tow help", argv[2]);
    }
    if (!strcmp(argv[1], "--version")) {
        printf("tow %s\nSUNDIALS %s\n", TOW_VERSION, TOW_SUNDIALS);
        return 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    return not_a_command("tow", argv[1]);
}
