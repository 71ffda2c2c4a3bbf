/* cmd_view.c - `tow view FILE.mot [FILE.mot ...] [--out PAGE.html]`: any
 * motion file (tow simulate, a report's matches/, tow isometric, tow
 * isokinetic) in the match viewer, as one offline page. Parsing and
 * printing only: reading the files and writing the page is
 * tow_view_write (report/view_page.c). */
#include "cli_util.h"
#include "commands.h"
#include "tow_report.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
          "usage: tow view FILE.mot [FILE2.mot ...] [--out PAGE.html] [--force]\n"
          "Watch a motion file as SIMM animates one (lab VI-B 6, \"load forward.mot and\n"
          "animate the motion\"): an offline HTML page with the block between its\n"
          "supports and both muscles coloured by activation (blue at 0, red at 1), a\n"
          "play button, a speed control (gear: 1/20 of real time to 2x), a time slider,\n"
          "and the file's excitations, activations, fiber lengths, tendon forces and\n"
          "block position against time with a cursor at the animation's time. Fiber\n"
          "length is shown over l0 when the file's header gives it\n"
          "(NAME_optimal_fiber_length=, as tow writes it), else in mm.\n"
          "Any motion tow writes: tow simulate, a report's matches/vs-NAME.mot, tow\n"
          "isometric and tow isokinetic (one muscle: shown on the right, as the lab\n"
          "runs it). Several files: one page, a menu to choose among them (at most %d).\n\n"
          "options:\n"
          "  --out PAGE.html   the page (default: the first FILE with .mot replaced by\n"
          "                    .html, e.g. forward.mot -> forward.html); open it in any\n"
          "                    browser, it loads nothing from the network\n"
          "  --force           replace an existing page; without it the old one is kept\n"
          "                    as PAGE.html.~N~ (numbered backup)\n\n"
          "Exit status: 0 written, 1 the page could not be written, 2 wrong call or a\n"
          "file that cannot be read as a motion (no time or x column, no muscle).\n",
          TOW_VIEW_MAX_FILES);
}

int cmd_view(int argc, char **argv)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, 'o'},
        {"force", no_argument, NULL, 'F'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *out = NULL;
    int force = 0, c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case 'h': usage(stdout); return 0;
        case 'o': out = optarg; break;
        case 'F': force = 1; break;
        default: cli_bad_option("view", c, argc, argv); return 2;
        }
    }
    int n = argc - optind;
    if (n < 1) {
        usage(stderr);
        return 2;
    }
    if (n > TOW_VIEW_MAX_FILES) {
        fprintf(stderr, "tow view: at most %d motion files in one page, found %d\n",
                TOW_VIEW_MAX_FILES, n);
        return 2;
    }
    const char *const *paths = (const char *const *)argv + optind;
    char page[4096];
    if (!out) {
        const char *first = paths[0], *slash = strrchr(first, '/'), *dot = strrchr(first, '.');
        size_t stem = dot && (!slash || dot > slash) && (!strcmp(dot, ".mot") || !strcmp(dot, ".sto"))
                          ? (size_t)(dot - first) : strlen(first);
        if (snprintf(page, sizeof page, "%.*s.html", (int)stem, first) >= (int)sizeof page) {
            fprintf(stderr, "tow view: file name too long: %s\n", first);
            return 2;
        }
        out = page;
    }
    int rc = tow_view_write(paths, n, out, force, stderr);
    if (rc == 0)
        tow_print_line(stdout, "wrote %s (%d motion file%s): open it in a browser", out, n,
                       n == 1 ? "" : "s");
    return rc;
}
