/* cmd_submit.c - `tow submit ENTRY.msl --to DIR [--as NAME]`: the student's way in.
 *
 * Options and printing only: entry/'s tow_submit reads the entry once
 * (FILE.msl:MUSCLE: that muscle written as a file of its own), judges those
 * very bytes as `tow check` and the tournament do and, when legal, stores
 * them as `tow serve` does (atomic; an earlier submission of the same name
 * kept as NAME.msl.~N~). The SHA-256 printed lets student and instructor
 * compare what was stored. Exit 0 stored (or unchanged), 1 refused (breaks
 * a rule), 2 unreadable or a wrong call or a failed write. */
#include "cli_util.h"
#include "commands.h"
#include "tow_entry.h"

#include <getopt.h>
#include <sys/stat.h>

#define PROG "tow submit"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: tow submit ENTRY.msl[:MUSCLE] --to DIR [--as NAME] [--rules FILE] [--json]\n\n"
            "Check an entry against the class rules and, when it is legal, store it as\n"
            "DIR/NAME.msl (NAME: the file's own name by default). An earlier submission\n"
            "of the same name is kept as NAME.msl.~1~, ~2~, ...; the store is atomic.\n"
            "Prints what was stored and its SHA-256 checksum. FILE.msl:MUSCLE stores the\n"
            "muscle MUSCLE of a file of several as a file of its own (what it inherits\n"
            "from defaultmuscle written out); that file is what is checked and stored.\n\n"
            "  --to DIR      the submissions folder (must exist)\n"
            "  --as NAME     store under this name (letters, digits, _ - .)\n"
            "  --rules FILE  rules file (default: constraints/rules.txt beside the program)\n"
            "  --json        print the outcome and the check as one JSON object\n"
            "  --help        this text\n\n"
            "Exit status: 0 stored (or already stored unchanged), 1 refused (the entry\n"
            "breaks a rule, e.g. self_contained: it #includes other files), 2 unreadable\n"
            "entry, wrong call or failed write. Nothing is written unless the exit status\n"
            "is 0.\n");
}

static int print_json(const tow_submission *s)
{
    const tow_entry *e = &s->entry;
    const tow_store_result *res = s->status == 0 ? &s->stored : NULL;
    tow_json b = {0};
    json_t *o = tow_json_object(&b);
    tow_json_set(&b, o, "status", json_string(s->outcome));
    if (res) {
        tow_json_set(&b, o, "stored", json_string(res->path));
        tow_json_set(&b, o, "bytes", json_integer(e->bytes));
        tow_json_set(&b, o, "sha256", json_string(e->sha256));
        tow_json_set(&b, o, "backup", res->backup[0] ? json_string(res->backup) : json_null());
    }
    tow_json_set(&b, o, "check", tow_entry_json(e));
    o = tow_json_finish(&b, o);
    int bad = !o || json_dumpf(o, stdout, JSON_INDENT(2)) < 0;
    json_decref(o);
    if (!bad)
        fputc('\n', stdout);
    return bad ? -1 : 0;
}

/* The submission name: --as NAME, or the entry file's own. 0, or -1 after saying why. */
static int submission_name(const char *as, const char *entry, char *name, size_t size)
{
    if (as && !tow_store_name_valid(as)) {
        tow_print_line(stderr, PROG ": --as '%s': a name has 1 to %d letters, digits, '_', '-' "
                               "and '.' (not first)", as, TOW_STORE_NAME_MAX);
        return -1;
    }
    if (as)
        snprintf(name, size, "%s", as);
    else if (tow_store_name_from_file(entry, name, size) != 0) {
        tow_print_line(stderr, PROG ": '%s': the file name gives no submission name (1 to %d "
                               "characters); use --as NAME", entry, TOW_STORE_NAME_MAX);
        return -1;
    }
    return 0;
}

/* The outcome as text; names are the student's: every line cleaned, file names quoted. */
static void print_text(const tow_submission *s, const char *entry)
{
    const tow_entry *e = &s->entry;
    int stored = s->status == 0;
    tow_check_report_text(stdout, &e->report, !stored);
    if (stored && e->written_out)
        tow_print_line(stdout, "'%s' stored as a file of its own: the muscle alone, with "
                               "what it inherits from defaultmuscle written out", e->spec);
    if (stored && s->stored.unchanged)
        tow_print_line(stdout, "already stored, unchanged: '%s' (%ld bytes, sha256 %s)",
                       s->stored.path, e->bytes, e->sha256);
    else if (stored)
        tow_print_line(stdout, "stored '%s' (%ld bytes, sha256 %s)", s->stored.path, e->bytes,
                       e->sha256);
    if (stored && s->stored.backup[0])
        tow_print_line(stdout, "previous submission kept as '%s'", s->stored.backup);
    if (!stored)
        tow_print_line(stdout, "'%s': nothing stored", entry);
}

int cmd_submit(int argc, char **argv)
{
    static const struct option opts[] = {
        {"to", required_argument, NULL, 't'},
        {"as", required_argument, NULL, 'a'},
        {"rules", required_argument, NULL, 'r'},
        {"json", no_argument, NULL, 'j'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *to = NULL, *as = NULL, *rules_path = NULL;
    int json = 0, c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case 't': to = optarg; break;
        case 'a': as = optarg; break;
        case 'r': rules_path = optarg; break;
        case 'j': json = 1; break;
        case 'h': usage(stdout); return 0;
        default:
            cli_bad_option_among("submit", c, argc, argv, opts);
            return 2;
        }
    }
    if (optind != argc - 1 || !to) {
        fprintf(stderr, PROG ": %s\n", optind >= argc ? "no entry given"
                                       : optind < argc - 1 ? "one entry at a time"
                                                           : "--to DIR is required");
        usage(stderr);
        return 2;
    }
    const char *entry = argv[optind];
    char name[TOW_STORE_NAME_MAX + 1];
    if (submission_name(as, entry, name, sizeof name) < 0)
        return 2;
    struct stat st;
    if (stat(to, &st) < 0 || !S_ISDIR(st.st_mode)) {
        /* not created here: a mistyped path must not become a stray folder */
        fprintf(stderr, PROG ": --to %s: no such folder (the instructor's submissions folder; "
                        "check the path, or create it with mkdir)\n", to);
        return 2;
    }
    tow_rules rules;
    if (tow_cli_load_rules(PROG, rules_path, &rules) < 0)
        return 2;
    tow_submission s;
    tow_diag_list diag = {0};
    int status = 2;
    if (tow_submit(entry, to, name, &rules, &s, &diag) < 0) {
        fprintf(stderr, PROG ": out of memory\n");
    } else {
        tow_diag_print(&diag, stderr);      /* why the store failed */
        status = s.status;
        if (!json)
            print_text(&s, entry);
        else if (print_json(&s) < 0 && status == 0)
            status = 2;
    }
    if (fflush(stdout) != 0 && status == 0)
        status = 2;
    tow_diag_free(&diag);
    tow_submission_free(&s);
    tow_rules_free(&rules);
    return status;
}
