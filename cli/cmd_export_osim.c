/* cmd_export_osim.c - `tow export-osim`: the tug of war as an OpenSim 4
 * model, so the .mot files tow writes load and animate in the OpenSim GUI.
 *
 * The muscles are loaded as `tow simulate` loads them (match/simulate.c:
 * the entry pipeline without rules, one .msl with two muscles or one file
 * per side), so the model's muscle names are the .mot files' columns; the
 * model's XML is the engine's (tow_osim_text); the file is written with a
 * numbered backup of an earlier one. */
#include "cli_util.h"
#include "commands.h"
#include "tow_match.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PROG "tow export-osim"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: tow export-osim FILE.msl [RIGHT.msl] [--out tug_of_war.osim] [--side S]\n\n"
            "Write the tug of war as an OpenSim 4 model: the ground with the two\n"
            "supports 0.7 m apart, the 20 kg block on a slider joint whose coordinate is\n"
            "`x`, and the muscles as Schutte1993Muscle_Deprecated with their parameters,\n"
            "curves and path points, named as the columns of the .mot files `tow\n"
            "simulate --out` writes for the same files, so those load and animate in the\n"
            "OpenSim GUI (File > Load Motion). The muscles are taken as `tow simulate`\n"
            "takes them: one file with two muscles (left, right), two files of one\n"
            "muscle each, or one muscle alone (on the right unless --side left).\n\n"
            "  --out FILE   where to write (default tug_of_war.osim; an earlier file is\n"
            "               kept as FILE.~N~)\n"
            "  --side left|right  where a lone muscle goes (default right, as tow simulate)\n"
            "  --help       this text\n\n"
            "Exit status: 0 written, 1 the model cannot be written, 2 a wrong call or a\n"
            "muscle file that cannot be used.\n"
            "docs/osim.md says what OpenSim shows and what it cannot.\n");
}

int cmd_export_osim(int argc, char **argv)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, 'o'},
        {"side", required_argument, NULL, 's'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *out = "tug_of_war.osim";
    tow_simulation_options so;
    tow_simulation_defaults(&so);
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 's':
            if (strcmp(optarg, "left") && strcmp(optarg, "right")) {
                fprintf(stderr, PROG ": --side takes left or right, not '%s'\n", optarg);
                return 2;
            }
            so.lone_left = !strcmp(optarg, "left");
            break;
        case 'h':
            usage(stdout);
            return 0;
        default:
            cli_bad_option("export-osim", c, argc, argv);
            return 2;
        }
    }
    int n = argc - optind;
    if (n < 1 || n > 2) {
        fprintf(stderr, PROG ": give one .msl (one or two muscles) or two; see 'tow "
                        "export-osim --help'\n");
        return 2;
    }
    so.file_count = n;
    so.files[0] = argv[optind];
    so.files[1] = n > 1 ? argv[optind + 1] : NULL;
    tow_simulation s;
    tow_diag_list diag = {0};
    int rc = tow_simulation_load(&s, &so, &diag);
    cli_diag(&diag);
    if (rc != 0) {
        tow_simulation_free(&s);
        return 2;
    }
    char *xml = tow_osim_text(s.side[0], s.side[1]); /* named as the .mot columns */
    if (!xml) {
        fprintf(stderr, PROG ": out of memory\n");
        tow_simulation_free(&s);
        return 1;
    }
    char backup[4200] = "";
    int unchanged = 0;
    rc = tow_write_file(out, xml, strlen(xml), TOW_REPLACE_BACKUP, backup, sizeof backup,
                        &unchanged, &diag);
    cli_diag(&diag);
    free(xml);
    if (rc == 0) {
        tow_print_line(stdout, "wrote %s%s%s%s", out, unchanged ? " (unchanged)" : "",
                       backup[0] ? "; the previous one is kept as " : "", backup);
        for (int side = 0; side < 2; side++)
            if (s.side[side])
                tow_print_line(stdout, "  muscle %d (%s): %s", side + 1,
                               side ? "right" : "left", s.side[side]->name);
    }
    tow_simulation_free(&s);
    return rc == 0 ? 0 : 1;
}
