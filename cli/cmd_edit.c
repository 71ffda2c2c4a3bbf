/* cmd_edit.c - `tow edit ENTRY.msl`: the live muscle editor.
 *
 * Options only; the editor's server is the library's (server/edit.c). */
#include "cli_util.h"
#include "commands.h"
#include "tow_match.h"
#include "tow_server.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define PROG "tow edit"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: tow edit ENTRY.msl [--against FILE|DIR] [--port N] [options]\n\n"
            "A live editor for one muscle, in your browser: every design variable as a\n"
            "slider and a number field with its rule limit drawn on it, the volume, power,\n"
            "excitation integral and tau gap beside them (red, with the rule's message,\n"
            "the moment a limit is crossed), the excitation drawn and edited directly,\n"
            "and on every change the muscle checked as `tow check` checks it and played\n"
            "against the house muscle and the opponents: the margins as bars, and the\n"
            "Figure 3 plots and the animated block for the opponent you choose. Undo,\n"
            "redo, save (the file written back, the previous version kept as\n"
            "ENTRY.msl.~N~, your comments and layout kept where values did not change),\n"
            "save as, and the OpenSim model (tow export-osim). Works offline.\n\n"
            "  --against FILE|DIR  opponents after the house muscle: one entry, or every\n"
            "                      entrant of a folder (default: entries/ when it is a\n"
            "                      folder here, else the house muscle alone)\n"
            "  --port N            port on 127.0.0.1 (default 0: any free port)\n"
            "  --rules FILE        rules file (default: the shipped constraints/rules.txt)\n"
            "  --house FILE        house muscle (default: the shipped constraints/house.msl)\n"
            "  --jobs N            matches in parallel per change (default: 2 at most)\n"
            "  --help              this text\n\n"
            "Prints `editor at http://127.0.0.1:PORT/` on stdout: open it in a browser on\n"
            "this machine (the server listens on loopback only and answers only its own\n"
            "page). Ctrl-C stops it. The API (POST /api/try, the multipart field `file`)\n"
            "is the one of `tow serve` (docs/edit.md).\n\n"
            "Exit status: 0 stopped by SIGTERM or SIGINT, 1 cannot start (file, rules,\n"
            "opponents or port: it says which), 2 wrong call.\n");
}

int cmd_edit(int argc, char **argv)
{
    static const struct option opts[] = {
        {"against", required_argument, NULL, 'a'},
        {"port", required_argument, NULL, 'p'},
        {"rules", required_argument, NULL, 'R'},
        {"house", required_argument, NULL, 'H'},
        {"jobs", required_argument, NULL, 'j'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    tow_edit_options o;
    tow_edit_default_options(&o);
    int jobs = tow_match_default_threads();
    o.threads = jobs < 2 ? jobs : 2;
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case 'a': o.against = optarg; break;
        case 'R': o.rules_path = optarg; break;
        case 'H': o.house_path = optarg; break;
        case 'p':
            if (cli_int("edit", "--port", optarg, 0, 65535, &o.port))
                return 2;
            break;
        case 'j':
            if (cli_int("edit", "--jobs", optarg, 1, 1024, &o.threads))
                return 2;
            break;
        case 'h':
            usage(stdout);
            return 0;
        default:
            cli_bad_option("edit", c, argc, argv);
            return 2;
        }
    }
    if (optind >= argc) {
        fprintf(stderr, PROG ": which file? give ENTRY.msl; see 'tow edit --help'\n");
        return 2;
    }
    if (optind + 1 < argc) {
        fprintf(stderr, PROG ": one file at a time ('%s' is one too many); see 'tow edit "
                        "--help'\n", argv[optind + 1]);
        return 2;
    }
    o.entry_path = argv[optind];
    struct stat st;
    if (!o.against && stat("entries", &st) == 0 && S_ISDIR(st.st_mode))
        o.against = "entries";
    return tow_edit_run(&o);
}
