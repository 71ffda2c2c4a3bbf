/* cmd_check.c - `tow check ENTRY.msl|DIR...`: judge entries against the rules.
 *
 * Students run it before they submit, the instructor over a whole folder.
 * Text output explains every verdict with the entry's numbers and source
 * lines; --json gives the same as data. Exit 0 when every entry is legal,
 * 1 when any breaks a rule, 2 when a file cannot be read or the call is
 * wrong. Also home of the report printing shared with `tow submit`. */
#include "check_report.h"
#include "commands.h"
#include "cli_util.h"
#include "tow_entry.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- Rules ------------------------------------------------------------------ */

int tow_cli_load_rules(const char *prog, const char *path, tow_rules *out)
{
    tow_diag_list diag = {0};
    int rc = tow_rules_load(path, out, &diag);
    if (rc < 0 && diag.count == 1 && !diag.items[0].file) {
        fprintf(stderr, "%s: %s\n", prog, diag.items[0].message);   /* no default file */
    } else if (rc < 0) {
        fprintf(stderr, "%s: the rules file cannot be used:\n", prog);
        tow_diag_print(&diag, stderr);
    }
    tow_diag_free(&diag);
    return rc;
}

/* ---- Text ------------------------------------------------------------------------ */

/* Every line below goes through tow_print_line: file names, muscle names
 * and messages that quote them are the entrants' bytes, and no control in
 * them reaches the terminal. File names in sentences are quoted; a
 * location stays "file:line:" as compilers print it. */
static void print_located(FILE *out, const char *file, int line, const char *what,
                          const char *message)
{
    if (file && line > 0)
        tow_print_line(out, "%s:%d: %s%s", file, line, what, message);
    else if (file)
        tow_print_line(out, "%s: %s%s", file, what, message);
    else
        tow_print_line(out, "%s%s", what, message);
}

static const char *verdict(const tow_check_report *r)
{
    return r->read_failed ? "UNREADABLE" : r->valid ? "legal" : "ILLEGAL";
}

static void add_number(tow_strbuf *b, const char *label, double v, const char *unit)
{
    if (isnan(v))
        return;
    tow_strbuf_printf(b, "%s%s %.4g%s%s", b->len > 0 ? ", " : "", label, v, *unit ? " " : "",
                      unit);
}

void tow_cli_print_report(FILE *out, const tow_check_report *r, int detailed)
{
    tow_print_line(out, "'%s': %s: %s (%d rule%s broken, %d warning%s)", r->path,
                   r->muscle ? r->muscle : "-", verdict(r), r->violation_count,
                   r->violation_count == 1 ? "" : "s", r->warnings.count,
                   r->warnings.count == 1 ? "" : "s");
    for (int i = 0; i < r->result_count; i++)
        if (r->results[i].status == TOW_CHECK_FAIL)
            print_located(out, r->results[i].file, r->results[i].line, "",
                          r->results[i].message);
    for (int i = 0; i < r->warnings.count; i++)
        print_located(out, r->warnings.items[i].file, r->warnings.items[i].line, "warning: ",
                      r->warnings.items[i].message);
    if (!detailed || r->read_failed)
        return;
    for (int i = 0; i < r->result_count; i++) {
        const tow_check_result *x = &r->results[i];
        tow_print_line(out, "  %-7s %-20s %s",
                       x->status == TOW_CHECK_FAIL ? "FAIL" : tow_check_status_name(x->status),
                       tow_rule_name(x->rule), x->message);
    }
    const tow_check_derived *d = &r->derived;
    tow_strbuf b = {0};
    add_number(&b, "area A", d->area_cm2, "cm^2");
    add_number(&b, "volume V", d->volume_cm3, "cm^3");
    add_number(&b, "vmax", d->vmax_per_s, "l0/s");
    add_number(&b, "power", d->power_W, "W");
    add_number(&b, "excitation integral", d->excitation_integral_s, "s");
    tow_strbuf_printf(&b, "%s%d excitation points", b.len > 0 ? ", " : "", d->excitation_points);
    char *numbers = tow_strbuf_finish(&b);
    tow_print_line(out, "  derived: %s", numbers ? numbers : "?");
    free(numbers);
}

/* Characters of UTF-8 text s (its bytes that do not continue a sequence):
 * the columns it takes, near enough for names. */
static int columns(const char *s)
{
    int n = 0;
    for (; s && *s; s++)
        n += ((unsigned char)*s & 0xc0) != 0x80;
    return n;
}

/* s and the spaces that fill its column to width. */
static void add_padded(tow_strbuf *b, const char *s, int width)
{
    tow_strbuf_puts(b, s);
    for (int k = columns(s); k < width; k++)
        tow_strbuf_puts(b, " ");
}

/* One line per entry, for a folder of them; columns as wide as their longest
 * value as shown (cleaned). */
static void print_summary(FILE *out, const tow_entry *entries, int n)
{
    int legal = 0, illegal = 0, unreadable = 0;
    int wpath = (int)strlen("entry"), wmuscle = (int)strlen("muscle");
    char **spec = calloc((size_t)n + 1, sizeof *spec), **muscle = calloc((size_t)n + 1,
                                                                            sizeof *muscle);
    for (int i = 0; spec && muscle && i < n; i++) {
        spec[i] = tow_utf8_clean(entries[i].spec);
        muscle[i] = tow_utf8_clean(entries[i].report.muscle ? entries[i].report.muscle : "-");
        int lp = spec[i] ? columns(spec[i]) : 1, lm = muscle[i] ? columns(muscle[i]) : 1;
        wpath = lp > wpath ? lp : wpath;
        wmuscle = lm > wmuscle ? lm : wmuscle;
    }
    tow_print_line(out, "%s", "");
    tow_print_line(out, "%-*s  %-*s  %-10s  %s", wpath, "entry", wmuscle, "muscle", "verdict",
                   "rules broken");
    for (int i = 0; i < n; i++) {
        const tow_check_report *r = &entries[i].report;
        tow_strbuf b = {0};
        add_padded(&b, spec && spec[i] ? spec[i] : "?", wpath + 2);
        add_padded(&b, muscle && muscle[i] ? muscle[i] : "?", wmuscle + 2);
        tow_strbuf_puts(&b, verdict(r));
        /* each broken rule once, in report order */
        int listed[TOW_RULE_COUNT] = {0};
        const char *sep = "";
        for (int k = 0; k < r->result_count; k++) {
            const tow_check_result *x = &r->results[k];
            if (x->status == TOW_CHECK_FAIL && !listed[x->rule]) {
                if (!*sep)
                    tow_strbuf_printf(&b, "%*s", 12 - (int)strlen(verdict(r)), "");
                listed[x->rule] = 1;
                tow_strbuf_printf(&b, "%s%s", sep, tow_rule_name(x->rule));
                sep = ", ";
            }
        }
        char *line = tow_strbuf_finish(&b);
        tow_print_line(out, "%s", line ? line : "?");
        free(line);
        if (r->read_failed)
            unreadable++;
        else if (r->valid)
            legal++;
        else
            illegal++;
    }
    for (int i = 0; spec && muscle && i < n; i++) {
        free(spec[i]);
        free(muscle[i]);
    }
    free(spec);
    free(muscle);
    tow_print_line(out, "%d entr%s: %d legal, %d illegal, %d unreadable", n, n == 1 ? "y" : "ies",
                   legal, illegal, unreadable);
}

/* json_array_append_new with the NULL check folded in. */
static int append(json_t *arr, json_t *value)
{
    return value && arr && json_array_append_new(arr, value) == 0 ? 0 : -1;
}

/* ---- Collecting the entries --------------------------------------------------------- */

/* What to check: entry specs (FILE or FILE:NAME), and files of a folder
 * that do not play, with the scanner's reason. */
typedef struct {
    char **specs;       /* entries, in the order they are checked (owned) */
    int count;
    int capacity;
    tow_scan_item *skipped; /* files of the folders that are not entrants (owned) */
    int skipped_count;
} spec_list;

static int push_spec(spec_list *l, const char *spec)
{
    if (l->count == l->capacity) {
        int cap = l->capacity ? 2 * l->capacity : 16;
        char **p = realloc(l->specs, (size_t)cap * sizeof *p);
        if (!p)
            return -1;
        l->specs = p;
        l->capacity = cap;
    }
    if (!(l->specs[l->count] = strdup(spec)))
        return -1;
    l->count++;
    return 0;
}

/* A folder contributes its entrants as the tournament's scanner finds
 * them (entry/scan.c), in name order; the files it skips are listed with
 * their reasons. Anything else is an entry spec (a missing file is then
 * reported unreadable). */
static int add_argument(spec_list *l, const char *arg)
{
    struct stat st;
    if (stat(arg, &st) < 0 || !S_ISDIR(st.st_mode))
        return push_spec(l, arg);
    tow_scan scan;
    tow_diag_list diag = {0};
    if (tow_entry_scan(arg, &scan, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        tow_diag_free(&diag);
        return -2;
    }
    tow_diag_free(&diag);
    int rc = 0;
    for (int i = 0; rc == 0 && i < scan.count; i++) {
        tow_scan_item *it = &scan.items[i];
        if (!it->skip_reason) {
            rc = push_spec(l, it->path);
            continue;
        }
        tow_scan_item *p = realloc(l->skipped, (size_t)(l->skipped_count + 1) * sizeof *p);
        if (!p) {
            rc = -1;
            break;
        }
        l->skipped = p;
        l->skipped[l->skipped_count++] = *it;     /* the item moves */
        memset(it, 0, sizeof *it);
    }
    if (rc == 0 && scan.count == 0) {
        tow_print_line(stderr, "tow check: no .msl files in '%s'", arg);
        rc = -2;
    }
    tow_scan_free(&scan);
    return rc;
}

static void free_specs(spec_list *l)
{
    for (int i = 0; i < l->count; i++)
        free(l->specs[i]);
    free(l->specs);
    for (int i = 0; i < l->skipped_count; i++) {
        free(l->skipped[i].name);
        free(l->skipped[i].path);
        free(l->skipped[i].skip_reason);
    }
    free(l->skipped);
}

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
            cli_bad_option("check", c, argc, argv);
            return 2;
        }
    }
    if (optind >= argc) {
        fprintf(stderr, "tow check: no entry given\n");
        usage(stderr);
        return 2;
    }

    tow_rules rules;
    if (tow_cli_load_rules("tow check", rules_path, &rules) < 0) {
        tow_rules_free(&rules);
        return 2;
    }
    spec_list specs = {0};
    int status = 0;
    for (int i = optind; i < argc && status == 0; i++) {
        int rc = add_argument(&specs, argv[i]);
        if (rc == -1)
            fprintf(stderr, "tow check: out of memory\n");
        if (rc < 0)
            status = 2;
    }
    tow_entry *entries = NULL;
    if (status == 0 && !(entries = calloc((size_t)specs.count + 1, sizeof *entries))) {
        fprintf(stderr, "tow check: out of memory\n");
        status = 2;
    }
    tow_entry_options opt = {&rules};
    int checked = 0, any_unreadable = 0, any_illegal = 0;
    for (; status == 0 && checked < specs.count; checked++) {
        tow_entry *e = &entries[checked];
        if (tow_entry_load(specs.specs[checked], &opt, e) < 0) {
            tow_print_line(stderr, "tow check: out of memory checking '%s'", specs.specs[checked]);
            status = 2;
        }
        any_unreadable |= e->report.read_failed;
        any_illegal |= !e->report.valid;
    }
    if (status == 0) {
        if (json) {
            json_t *arr = json_array();
            for (int i = 0; arr && i < checked; i++)
                if (append(arr, tow_entry_json(&entries[i])) < 0) {
                    json_decref(arr);
                    arr = NULL;
                }
            for (int i = 0; arr && i < specs.skipped_count; i++) {
                json_t *o = json_pack("{s:s, s:b, s:b, s:s}", "file", specs.skipped[i].path,
                                      "valid", 0, "entrant", 0, "skipped",
                                      specs.skipped[i].skip_reason);
                if (append(arr, o) < 0) {
                    json_decref(arr);
                    arr = NULL;
                }
            }
            if (!arr || json_dumpf(arr, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) < 0) {
                fprintf(stderr, "tow check: cannot write the JSON report\n");
                status = 2;
            } else {
                fputc('\n', stdout);
            }
            json_decref(arr);
        } else {
            tow_print_line(stdout, "rules: '%s'", rules.path);
            for (int i = 0; i < checked; i++) {
                tow_cli_print_report(stdout, &entries[i].report, !summary);
                if (!summary && i + 1 < checked)
                    putchar('\n');
            }
            for (int i = 0; i < specs.skipped_count; i++) {
                if (i == 0 && checked)
                    putchar('\n');
                tow_print_line(stdout, "'%s': not an entrant: %s", specs.skipped[i].path,
                               specs.skipped[i].skip_reason);
            }
            if (checked > 1 || summary)
                print_summary(stdout, entries, checked);
        }
    }
    if (status == 0)
        status = any_unreadable ? 2 : any_illegal ? 1 : 0;
    if (fflush(stdout) != 0 && status == 0)
        status = 2;
    for (int i = 0; i < checked; i++)
        tow_entry_free(&entries[i]);
    free(entries);
    free_specs(&specs);
    tow_rules_free(&rules);
    return status;
}
