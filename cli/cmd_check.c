/* cmd_check.c - `tow check ENTRY.msl|DIR...`: judge entries against the rules
 * (the judging and its text and JSON are entry/check_run.c's).
 *
 * Students run it before they submit, the instructor over a whole folder.
 * Text output explains every verdict with the entry's numbers and source
 * lines; --json gives the same as data. Exit 0 when every entry is legal,
 * 1 when any breaks a rule, 2 when a file cannot be read or the call is
 * wrong. */
#include "commands.h"
#include "cli_util.h"
#include "tow_entry.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>

/* ---- The command ----------------------------------------------------------------------- */

static void usage(FILE *out)
{
    fprintf(out,
            "usage: tow check [--rules FILE] [--json] [--summary] ENTRY.msl[:NAME]|DIR...\n\n"
            "Check tug-of-war entries against the class rules. For each entry: every\n"
            "rule with the entry's value, the limit and the verdict, with the source\n"
            "lines, and the derived area, volume, vmax, power and excitation integral.\n"
            "A folder stands for the files a tournament over it would play (the same\n"
            "scanner: *.msl in any letter case, not hidden, regular files, symlinks only\n"
            "inside the folder); the files it skips are listed with the reason. The\n"
            "verdict is the tournament's: a legal entry always builds and plays.\n"
            "FILE.msl:NAME checks the muscle NAME of a file with many (a SIMM model).\n"
            "Several entries end with a table.\n\n"
            "  --rules FILE  rules file (default: constraints/rules.txt beside the program)\n"
            "  --json        a JSON array, one object per entry: file, muscle, valid,\n"
            "                violations [{rule, line, value, limit, message}], warnings,\n"
            "                derived, rules (every rule with its status)\n"
            "  --summary     only the verdicts, violations and the table\n"
            "  --help        this text\n\n"
            "Exit status: 0 every entry legal, 1 some entry breaks a rule, 2 a file\n"
            "cannot be read or the call is wrong. Rule ids and the rules-file format:\n"
            "docs/rules.md.\n");
}

int cmd_check(int argc, char **argv)
{
    static const struct option opts[] = {
        {"rules", required_argument, NULL, 'r'},
        {"json", no_argument, NULL, 'j'},
        {"summary", no_argument, NULL, 's'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *rules_path = NULL;
    int json = 0, summary = 0, c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case 'r': rules_path = optarg; break;
        case 'j': json = 1; break;
        case 's': summary = 1; break;
        case 'h': usage(stdout); return 0;
        default:
            cli_bad_option_among("check", c, argc, argv, opts);
            return 2;
        }
    }
    if (optind >= argc) {
        fprintf(stderr, "tow check: no entry given\n");
        usage(stderr);
        return 2;
    }

    tow_rules rules;
    if (tow_cli_load_rules("tow check", rules_path, &rules) < 0)
        return 2;
    tow_check_run run;
    tow_diag_list diag = {0};
    const char *bad;
    int rc = tow_check_run_args(&run, argv + optind, argc - optind, &rules, &bad, &diag);
    cli_diag(&diag);
    if (rc == TOW_CHECK_RUN_MEMORY)
        fprintf(stderr, "tow check: out of memory\n");
    else if (rc == TOW_CHECK_RUN_EMPTY)
        tow_print_line(stderr, "tow check: no .msl files in '%s'", bad);
    else if (rc == TOW_CHECK_RUN_ENTRY_MEMORY)
        tow_print_line(stderr, "tow check: out of memory checking '%s'", bad);
    int status = rc ? 2 : 0;
    char *text = status == 0 && json ? tow_check_run_json(&run) : NULL;
    if (status == 0 && json && !text) {
        fprintf(stderr, "tow check: cannot write the JSON report\n");
        status = 2;
    } else if (text) {
        printf("%s\n", text);
    } else if (status == 0) {
        tow_check_run_text(stdout, &run, rules.path, summary);
    }
    free(text);
    if (status == 0)
        status = run.any_unreadable ? 2 : run.any_illegal ? 1 : 0;
    if (fflush(stdout) != 0 && status == 0)
        status = 2;
    tow_check_run_free(&run);
    tow_rules_free(&rules);
    return status;
}
