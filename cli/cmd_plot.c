/* cmd_plot.c - `tow plot`: columns of one or more OpenSim .mot files against
 * time or any other column, as PNG and SVG through gnuplot: the options here, the figure
 * engine/mot_plot.c's and plot/columns.c's.
 */
#include "cli_util.h"
#include "tow_util.h"
#include "commands.h"
#include "tow.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FILES PLOT_COLUMNS_MAX_TABLES
#define PLOT_WIDTH_PX PLOT_COLUMNS_WIDTH_PX
#define PANEL_HEIGHT_PX PLOT_COLUMNS_PANEL_HEIGHT_PX
#define MIN_HEIGHT_PX PLOT_COLUMNS_MIN_HEIGHT_PX

static void usage(FILE *out)
{
    fprintf(out,
          "usage: tow plot FILE.mot [FILE2.mot ...] [--y a,b,...] [--x COLUMN] [--out PREFIX]\n"
          "                [--size WxH] [--title T] [--force]\n"
          "Plot columns of OpenSim motion files against time to PREFIX.png and\n"
          "PREFIX.svg with gnuplot (Debian: gnuplot-nox; $TOW_GNUPLOT overrides the program).\n"
          "Several files are overlaid (lab VI-B 8: the original run against a changed\n"
          "copy): solid lines for the first file, dashed for the second, dotted for the\n"
          "third ...; one colour per muscle.\n\n"
          "Without --columns, a tug-of-war motion (tow simulate) gives the lab's Figure 3:\n"
          "(a) activations, (b) block translation x, (c) muscle (tendon) forces, and\n"
          "(d) the excitations, drawn as steps; a column that never changes (x of an\n"
          "isometric run) is left out. Any other file gets every column.\n"
          "Columns share a panel when they share a quantity: x (mm), x_dot (m/s),\n"
          "NAME_activation (0..1), NAME_excitation (0..1, its own panel),\n"
          "NAME_activation_dot (1/s), NAME_fiber_length (m), NAME_force (N); any other\n"
          "column goes into a panel of its own kind 'value' (in degrees when the file\n"
          "says inDegrees=yes). The title names the muscles (NAME of NAME_force).\n\n"
          "Any column against any other, as SIMM's Plot Maker does: --x names the\n"
          "abscissa (default time), --y the curves; e.g. force against fiber length:\n"
          "  tow plot forward.mot --x muscle_2_fiber_length --y muscle_2_force\n"
          "With --x, every file must have that column; it is scaled and labelled as its\n"
          "quantity (x in mm ...). The curves keep their time order.\n\n"
          "options:\n"
          "  --y a,b,...       columns to plot (names as in the files' headers; each must be\n"
          "                    in at least one file; a wrong name lists the file's columns)\n"
          "  --columns a,b,... the same as --y\n"
          "  --x COLUMN        the abscissa (default: time)\n"
          "  --out PREFIX      output name without extension (a trailing .png or .svg is\n"
          "                    taken off; default: FILE without .mot, and FILE_overlay\n"
          "                    for several files)\n"
          "  --size WxH        pixels (default %d wide, %d per panel, at least %d high)\n"
          "  --title T         figure title (default: the muscles' names)\n"
          "  --force           replace existing PREFIX.png/.svg; without it an existing\n"
          "                    file is kept as PREFIX.png.~N~ (numbered backup)\n\n"
          "Exit status: 0 written, 1 gnuplot failed or a figure could not be written,\n"
          "2 wrong call or a file that cannot be read.\n",
          PLOT_WIDTH_PX, PANEL_HEIGHT_PX, MIN_HEIGHT_PX);
}

typedef struct {
    const char *files[MAX_FILES]; /* the .mot files */
    int file_count;
    const char *columns;        /* --columns or --y text, or NULL */
    const char *x_column;       /* --x, or NULL for time */
    const char *prefix;         /* --out, or NULL */
    const char *title;          /* --title, or NULL */
    int force;                  /* --force */
    int width_px, height_px;    /* --size, 0 = default */
} plot_args;

static int parse(int argc, char **argv, plot_args *a)
{
    static const struct option opts[] = {
        {"columns", required_argument, NULL, 'c'},
        {"y", required_argument, NULL, 'c'},
        {"x", required_argument, NULL, 'x'},
        {"out", required_argument, NULL, 'o'},
        {"title", required_argument, NULL, 't'},
        {"size", required_argument, NULL, 's'},
        {"force", no_argument, NULL, 'F'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(a, 0, sizeof *a);
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        const char *v = optarg;
        switch (c) {
        case 'h': usage(stdout); return 1;
        case 'F': a->force = 1; break;
        case 'c':
            if (a->columns && strcmp(a->columns, v)) {
                fprintf(stderr, "tow plot: --y and --columns name the same thing; give one "
                                "list (found '%s' and '%s')\n", a->columns, v);
                return -1;
            }
            a->columns = v;
            break;
        case 'x': a->x_column = v; break;
        case 'o': a->prefix = v; break;
        case 't': a->title = v; break;
        case 's': {
            char *end;
            long w = strtol(v, &end, 10), h = 0;
            if (*end == 'x')
                h = strtol(end + 1, &end, 10);
            if (*end || w < 100 || h < 100 || w > 10000 || h > 10000) {
                fprintf(stderr, "tow plot: --size expects WIDTHxHEIGHT in pixels, each from "
                                "100 to 10000 (e.g. 900x900), found '%s'\n", v);
                return -1;
            }
            a->width_px = (int)w;
            a->height_px = (int)h;
            break;
        }
        default:
            cli_bad_option_among("plot", c, argc, argv, opts);
            return -1;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (a->file_count == MAX_FILES) {
            fprintf(stderr, "tow plot: at most %d motion files in one figure\n", MAX_FILES);
            return -1;
        }
        a->files[a->file_count++] = argv[i];
    }
    if (!a->file_count) {
        usage(stderr);
        return -1;
    }
    /* A muscle file is what a student has before the first simulation. */
    for (int i = 0; i < a->file_count; i++) {
        size_t n = strlen(a->files[i]);
        if (n >= 4 && !strcmp(a->files[i] + n - 4, ".msl")) {
            tow_print_line(stderr, "tow plot: '%s' is a muscle file, not a motion file: run "
                           "`tow simulate %s --out forward.mot` first, then `tow plot "
                           "forward.mot`", a->files[i], a->files[i]);
            return -1;
        }
    }
    return 0;
}

int cmd_plot(int argc, char **argv)
{
    plot_args a;
    int rc = parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    plot_columns_options o = {.columns = a.columns, .x_column = a.x_column, .title = a.title,
                              .width_px = a.width_px,
                              .height_px = a.height_px};
    plot_columns_size size;
    char prefix[4096];
    rc = tow_mot_plot(a.files, a.file_count, &o, a.prefix, a.force, prefix, sizeof prefix, &size);
    if (rc == 0)
        printf("wrote %s.png and %s.svg (%dx%d, %d panel%s, %d file%s)\n", prefix, prefix,
               size.width_px, size.height_px, size.panels, size.panels == 1 ? "" : "s",
               a.file_count, a.file_count == 1 ? "" : "s");
    return rc;
}
