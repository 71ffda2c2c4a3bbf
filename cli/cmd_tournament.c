/* cmd_tournament.c - `tow tournament DIR` and `tow league DIR`.
 *
 * The instructor's commands: options parsed here, the run itself is the
 * library's (bracket/competition.c and report/publish.c: the field of DIR exactly as `tow check DIR`
 * judges it, seeding, the competition, and the output folder: results.json,
 * bracket.txt (also printed), matches/ *.mot and index.html, written
 * atomically inside --out, an earlier run's files removed only when that
 * run made them). `tow serve` publishes through the same call. */
#include "cli_util.h"
#include "commands.h"
#include "tow_bracket.h"
#include "tow_report.h"
#include "tow_entry.h"
#include "tow_rules.h"
#include "tow_util.h"

#include <errno.h>
#include <getopt.h>
#include <sys/stat.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *cmd;                /* "tournament" or "league" */
    const char *dir;                /* entries folder */
    const char *out;                /* output folder */
    const char *rules;              /* --rules FILE, or NULL for the default */
    const char *house;              /* --house FILE, or NULL for the default */
    tow_bracket_seeding seeding;    /* --seeding */
    int threads;                    /* --jobs */
    int motion;                     /* 0 with --no-motion */
    int draw_seed_given;            /* 1 with --draw-seed */
    uint64_t draw_seed;             /* --draw-seed N */
    int present;                    /* 1 with --present: print OUT/index.html#present */
} args;

static void usage(FILE *out, const char *cmd)
{
    int league = !strcmp(cmd, "league");
    fprintf(out,
            "usage: tow %s DIR [options]\n\n"
            "%s\n"
            "Entrants are the .msl files in DIR (sorted by name); entries that do not load or\n"
            "break a rule are disqualified with their reasons and the %s goes on.\n\n"
            "options:\n"
            "  --out DIR          output folder (default %s): results.json, bracket.txt,\n"
            "                     matches/*.mot, entries/*.msl, index.html; it must not be\n"
            "                     DIR. A file there that tow did not write is kept as NAME.~N~\n"
            "  --rules FILE       rules file (default: the shipped constraints/rules.txt)\n"
            "  --seeding HOW      pull (default: qualifying pull against the house muscle),\n"
            "                     random:SEED, list:FILE (ids or file names, best first), name\n"
            "  --house FILE       house muscle for the qualifying pull (default: the shipped\n"
            "                     constraints/house.msl)\n"
            "  --draw-seed N      seed of the lots that order equal qualifying pulls (within\n"
            "                     0.001 mm); default: derived from the entry files' and the\n"
            "                     rules' SHA-256, so a rerun draws the same (results.json)\n"
            "  --jobs N           matches played in parallel (default: all cores); results\n"
            "                     are identical whatever N\n"
            "  --no-motion        no matches/*.mot and no curves in the page (faster)\n"
            "%s"
            "Matches run under tournament conditions: passive force off.\n"
            "Progress goes to stderr; the text %s and the champion to stdout.\n"
            "Exit status: 0 the report was written and someone won; 1 nothing qualified\n"
            "or an output could not be written; 2 a wrong call, or DIR or the rules file\n"
            "cannot be read.\n"
            "See docs/tournament.md and docs/report.md.\n",
            cmd,
            league ? "Every entry against every other (SPEC 5 matches): standings by points\n"
                     "(1 win, 0.5 tie, 0 loss), head-to-head, then total margin."
                   : "Single-elimination tournament (SPEC 5): standard seeding order, byes to\n"
                     "the top seeds, one-second matches decided by the block's side at t = 1 s.",
            league ? "league" : "tournament", league ? "league" : "out",
            league ? "" : "  --present          after the run, print OUT/index.html#present: open it in a\n"
                          "                     browser for class mode (match by match on a projector;\n"
                          "                     space next, b back, r replay, f full screen, Esc leaves)\n",
            league ? "table" : "bracket");
}

static int parse(int argc, char **argv, args *a)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, 'o'},
        {"rules", required_argument, NULL, 'r'},
        {"house", required_argument, NULL, 'H'},
        {"draw-seed", required_argument, NULL, 'd'},
        {"seeding", required_argument, NULL, 's'},
        {"jobs", required_argument, NULL, 'j'},
        {"no-motion", no_argument, NULL, 'n'},
        {"present", no_argument, NULL, 'p'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(a, 0, sizeof *a);
    a->cmd = argv[0];
    a->out = strcmp(a->cmd, "league") ? "out" : "league";   /* a league never replaces
                                                              a tournament's page */
    a->threads = tow_match_default_threads();
    a->motion = 1;
    a->seeding.kind = TOW_BRACKET_SEEDING_PULL;
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        const char *v = optarg;
        char err[256];
        switch (c) {
        case 'h': usage(stdout, a->cmd); return 1;
        case 'n': a->motion = 0; break;
        case 'p':
            if (!strcmp(a->cmd, "league")) {
                fprintf(stderr, "tow league: --present is for a tournament (class mode steps "
                                "through a bracket); run tow tournament DIR --present\n");
                return -1;
            }
            a->present = 1;
            break;
        case 'o': case 'r': case 'H':
            if (cli_text(a->cmd, c == 'o' ? "--out" : c == 'r' ? "--rules" : "--house", v,
                         c == 'o' ? &a->out : c == 'r' ? &a->rules : &a->house))
                return -1;
            break;
        case 's':
            if (tow_bracket_seeding_parse(v, &a->seeding, err, sizeof err) != 0) {
                fprintf(stderr, "tow %s: %s\n", a->cmd, err);
                return -1;
            }
            break;
        case 'd':
            if (tow_bracket_draw_seed_parse(v, &a->draw_seed) != 0) {
                fprintf(stderr, "tow %s: --draw-seed wants a non-negative integer below 2^64, "
                                "got '%s'\n", a->cmd, v);
                return -1;
            }
            a->draw_seed_given = 1;
            break;
        case 'j':
            if (cli_int(a->cmd, "--jobs", v, 1, 1024, &a->threads))
                return -1;
            break;
        default:
            cli_bad_option_among(a->cmd, c, argc, argv, opts);
            return -1;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (!a->dir) {
            a->dir = argv[i];
        } else {
            fprintf(stderr, "tow %s: one entries folder expected, got '%s' too\n", a->cmd,
                    argv[i]);
            return -1;
        }
    }
    if (!a->dir) {
        usage(stderr, a->cmd);
        return -1;
    }
    return 0;
}

/* ---- The commands ---- */

static int run(int argc, char **argv, int league)
{
    args a;
    static char command[4096];  /* as typed, before getopt reorders argv; without --jobs,
                                   so results.json is the same whatever it is; published,
                                   so without the folders of absolute paths */
    cli_command_line(command, sizeof command, argc, argv, "--jobs", 1);
    int p = parse(argc, argv, &a);
    if (p != 0)
        return p > 0 ? 0 : 2;
    char prog[64];
    snprintf(prog, sizeof prog, "tow %s", a.cmd);

    /* An input that cannot be read is exit 2, as in every command: the
     * folder first, then the rules (an unreadable rules file stops
     * everything, never "no rules"). */
    struct stat st;
    int missing = stat(a.dir, &st) != 0;
    int err = errno;
    if (missing || !S_ISDIR(st.st_mode)) {
        tow_print_line(stderr, "%s: '%s' is not a folder of entries (%s): give the folder "
                       "that holds the .msl files", prog, a.dir,
                       missing ? strerror(err) : "it is a file");
        return 2;
    }
    tow_rules rules;
    if (tow_cli_load_rules(prog, a.rules, &rules) != 0)
        return 2;
    tow_competition_options opt = {league, a.dir, a.out, &rules, a.house, a.seeding,
                                   a.threads, a.motion, stderr, prog, command,
                                   a.draw_seed_given, a.draw_seed};
    tow_competition_result res;
    int rc = tow_competition_run(&opt, &res) == 0 ? 0 : 1;
    if (res.text)
        fputs(res.text, stdout);    /* the bracket, or the league table, and the champion */
    if (rc == 0 && a.present)       /* the page was written: where class mode opens */
        tow_print_line(stdout, "%s/index.html#present", a.out);
    if (fflush(stdout) != 0)
        rc = 1;
    tow_competition_result_free(&res);
    tow_rules_free(&rules);
    return rc;
}

int cmd_tournament(int argc, char **argv)
{
    return run(argc, argv, 0);
}

int cmd_league(int argc, char **argv)
{
    return run(argc, argv, 1);
}
