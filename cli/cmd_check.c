/* cmd_check.c - `tow check ENTRY.msl|DIR...`: judge entries against the rules.
 *
 * Students run it before they submit, the instructor over a whole folder.
 * Text output explains every verdict with the entry's numbers and source
 * lines; --json gives the same as data. Exit 0 when every entry is legal,
 * 1 when any breaks a rule, 2 when a file cannot be read or the call is
 * wrong. Also home of the report printing shared with `tow submit`. */
#include "check_report.h"
#include "commands.h"

#include <dirent.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- Rules ------------------------------------------------------------------ */

int tow_cli_load_rules(const char *prog, const char *path, tow_rules *out)
{
    char found[4096];
    if (!path) {
        if (tow_rules_find_data("rules.txt", found, sizeof found) < 0) {
            fprintf(stderr, "%s: cannot find the default rules file (constraints/rules.txt "
                            "beside the program, or $TOW_DATA_DIR/rules.txt); use --rules "
                            "FILE\n", prog);
            memset(out, 0, sizeof *out);
            return -1;
        }
        path = found;
    }
    tow_diag_list diag = {0};
    int rc = tow_rules_read(path, out, &diag);
    if (rc < 0) {
        fprintf(stderr, "%s: the rules file cannot be used:\n", prog);
        tow_diag_print(&diag, stderr);
    }
    tow_diag_free(&diag);
    return rc;
}

/* ---- Text ------------------------------------------------------------------------ */

static void print_located(FILE *out, const char *file, int line, const char *what,
                          const char *message)
{
    if (file && line > 0)
        fprintf(out, "%s:%d: %s%s\n", file, line, what, message);
    else if (file)
        fprintf(out, "%s: %s%s\n", file, what, message);
    else
        fprintf(out, "%s%s\n", what, message);
}

static const char *verdict(const tow_check_report *r)
{
    return r->read_failed ? "UNREADABLE" : r->valid ? "legal" : "ILLEGAL";
}

static void print_number(FILE *out, const char *label, double v, const char *unit, int *first)
{
    if (isnan(v))
        return;
    fprintf(out, "%s%s %.4g%s%s", *first ? "" : ", ", label, v, *unit ? " " : "", unit);
    *first = 0;
}

void tow_cli_print_report(FILE *out, const tow_check_report *r, int detailed)
{
    fprintf(out, "%s: %s: %s (%d rule%s broken, %d warning%s)\n", r->path,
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
        fprintf(out, "  %-7s %-20s %s\n",
                x->status == TOW_CHECK_FAIL ? "FAIL" : tow_check_status_name(x->status),
                tow_rule_name(x->rule), x->message);
    }
    const tow_check_derived *d = &r->derived;
    int first = 1;
    fprintf(out, "  derived: ");
    print_number(out, "area A", d->area_cm2, "cm^2", &first);
    print_number(out, "volume V", d->volume_cm3, "cm^3", &first);
    print_number(out, "vmax", d->vmax_per_s, "l0/s", &first);
    print_number(out, "power", d->power_W, "W", &first);
    print_number(out, "excitation integral", d->excitation_integral_s, "s", &first);
    fprintf(out, "%s%d excitation points\n", first ? "" : ", ", d->excitation_points);
}

/* One line per entry, for a folder of them; columns as wide as their longest value. */
static void print_summary(FILE *out, tow_check_report *reports, int n)
{
    int legal = 0, illegal = 0, unreadable = 0;
    int wpath = (int)strlen("entry"), wmuscle = (int)strlen("muscle");
    for (int i = 0; i < n; i++) {
        int lp = (int)strlen(reports[i].path);
        int lm = reports[i].muscle ? (int)strlen(reports[i].muscle) : 1;
        wpath = lp > wpath ? lp : wpath;
        wmuscle = lm > wmuscle ? lm : wmuscle;
    }
    fprintf(out, "\n%-*s  %-*s  %-10s  %s\n", wpath, "entry", wmuscle, "muscle", "verdict",
            "rules broken");
    for (int i = 0; i < n; i++) {
        const tow_check_report *r = &reports[i];
        fprintf(out, "%-*s  %-*s  %s", wpath, r->path, wmuscle, r->muscle ? r->muscle : "-",
                verdict(r));
        /* each broken rule once, in report order */
        int listed[TOW_RULE_COUNT] = {0};
        const char *sep = "";
        for (int k = 0; k < r->result_count; k++) {
            const tow_check_result *x = &r->results[k];
            if (x->status == TOW_CHECK_FAIL && !listed[x->rule]) {
                if (!*sep)
                    fprintf(out, "%*s", 12 - (int)strlen(verdict(r)), "");
                listed[x->rule] = 1;
                fprintf(out, "%s%s", sep, tow_rule_name(x->rule));
                sep = ", ";
            }
        }
        fputc('\n', out);
        if (r->read_failed)
            unreadable++;
        else if (r->valid)
            legal++;
        else
            illegal++;
    }
    fprintf(out, "%d entr%s: %d legal, %d illegal, %d unreadable\n", n, n == 1 ? "y" : "ies",
            legal, illegal, unreadable);
}

/* ---- JSON ------------------------------------------------------------------------ */

/* A JSON string even from bytes that are not UTF-8 (student file names). */
static json_t *jstr(const char *s)
{
    if (!s)
        return json_null();
    json_t *j = json_string(s);
    if (j)
        return j;
    char *copy = strdup(s);
    if (!copy)
        return NULL;
    for (char *p = copy; *p; p++)
        if ((unsigned char)*p >= 0x80)
            *p = '?';
    j = json_string(copy);
    free(copy);
    return j;
}

/* Numbers that are not finite (no value, no limit) become null. */
static json_t *jnum(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

/* json_object_set_new / json_array_append_new with NULL checks folded in:
 * a failure anywhere makes the whole object fail. */
static int set(json_t *obj, const char *key, json_t *value)
{
    return value && obj && json_object_set_new(obj, key, value) == 0 ? 0 : -1;
}

static int append(json_t *arr, json_t *value)
{
    return value && arr && json_array_append_new(arr, value) == 0 ? 0 : -1;
}

json_t *tow_cli_report_json(const tow_check_report *r)
{
    json_t *o = json_object(), *viol = json_array(), *warn = json_array(),
           *rules = json_array(), *derived = json_object();
    int bad = !o || !viol || !warn || !rules || !derived;
    for (int i = 0; !bad && i < r->result_count; i++) {
        const tow_check_result *x = &r->results[i];
        json_t *e = json_object();
        bad |= set(e, "rule", json_string(tow_rule_name(x->rule)));
        bad |= set(e, "status", json_string(tow_check_status_name(x->status)));
        bad |= set(e, "file", jstr(x->file));
        bad |= set(e, "line", json_integer(x->line));
        bad |= set(e, "value", jnum(x->value));
        bad |= set(e, "min", jnum(x->min));
        bad |= set(e, "max", jnum(x->max));
        bad |= set(e, "unit", json_string(x->unit));
        bad |= set(e, "message", jstr(x->message));
        if (x->status == TOW_CHECK_FAIL) {
            json_t *v = json_object();
            bad |= set(v, "rule", json_string(tow_rule_name(x->rule)));
            bad |= set(v, "file", jstr(x->file));
            bad |= set(v, "line", json_integer(x->line));
            bad |= set(v, "value", jnum(x->value));
            bad |= set(v, "limit", jnum(x->limit));
            bad |= set(v, "unit", json_string(x->unit));
            bad |= set(v, "message", jstr(x->message));
            bad |= append(viol, v);
        }
        bad |= append(rules, e);
    }
    for (int i = 0; !bad && i < r->warnings.count; i++) {
        const tow_diag *d = &r->warnings.items[i];
        json_t *w = json_object();
        bad |= set(w, "file", jstr(d->file));
        bad |= set(w, "line", json_integer(d->line));
        bad |= set(w, "message", jstr(d->message));
        bad |= append(warn, w);
    }
    const tow_check_derived *d = &r->derived;
    if (!bad) {
        bad |= set(derived, "area_cm2", jnum(d->area_cm2));
        bad |= set(derived, "volume_cm3", jnum(d->volume_cm3));
        bad |= set(derived, "vmax_per_s", jnum(d->vmax_per_s));
        bad |= set(derived, "power_W", jnum(d->power_W));
        bad |= set(derived, "excitation_integral_s", jnum(d->excitation_integral_s));
        bad |= set(derived, "excitation_points", json_integer(d->excitation_points));
        bad |= set(o, "file", jstr(r->path));
        bad |= set(o, "muscle", jstr(r->muscle));
        bad |= set(o, "valid", json_boolean(r->valid));
        bad |= set(o, "readable", json_boolean(!r->read_failed));
        bad |= set(o, "violations", json_incref(viol));
        bad |= set(o, "warnings", json_incref(warn));
        bad |= set(o, "derived", json_incref(derived));
        bad |= set(o, "rules", json_incref(rules));
    }
    json_decref(viol);
    json_decref(warn);
    json_decref(rules);
    json_decref(derived);
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

/* ---- Collecting the entries --------------------------------------------------------- */

typedef struct {
    char **paths;   /* entry files, in the order they will be checked (owned) */
    int count;      /* number of paths */
    int capacity;   /* allocated slots */
} path_list;

static int push_path(path_list *l, const char *path)
{
    if (l->count == l->capacity) {
        int cap = l->capacity ? 2 * l->capacity : 16;
        char **p = realloc(l->paths, (size_t)cap * sizeof *p);
        if (!p)
            return -1;
        l->paths = p;
        l->capacity = cap;
    }
    if (!(l->paths[l->count] = strdup(path)))
        return -1;
    l->count++;
    return 0;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int ends_with_msl(const char *name)
{
    size_t n = strlen(name);
    return n > 4 && !strcmp(name + n - 4, ".msl");
}

/* A directory contributes its *.msl files (not hidden ones, not recursive),
 * sorted so reports come out in the same order everywhere. Anything else is
 * taken as an entry file (a missing one is then reported unreadable). */
static int add_argument(path_list *l, const char *arg)
{
    struct stat st;
    if (stat(arg, &st) < 0 || !S_ISDIR(st.st_mode))
        return push_path(l, arg);
    DIR *dir = opendir(arg);
    if (!dir) {
        fprintf(stderr, "tow check: cannot open folder %s\n", arg);
        return -2;
    }
    int first = l->count, rc = 0;
    struct dirent *e;
    while (rc == 0 && (e = readdir(dir))) {
        if (e->d_name[0] == '.' || !ends_with_msl(e->d_name))
            continue;
        size_t len = strlen(arg) + strlen(e->d_name) + 2;
        char *p = malloc(len);
        if (!p) {
            rc = -1;
            break;
        }
        snprintf(p, len, "%s%s%s", arg, arg[strlen(arg) - 1] == '/' ? "" : "/", e->d_name);
        if (stat(p, &st) == 0 && S_ISREG(st.st_mode))
            rc = push_path(l, p);
        free(p);
    }
    closedir(dir);
    if (rc == 0 && l->count == first) {
        fprintf(stderr, "tow check: no .msl files in %s\n", arg);
        return -2;
    }
    qsort(l->paths + first, (size_t)(l->count - first), sizeof *l->paths, by_name);
    return rc;
}

static void free_paths(path_list *l)
{
    for (int i = 0; i < l->count; i++)
        free(l->paths[i]);
    free(l->paths);
}

/* ---- The command ----------------------------------------------------------------------- */

static void usage(FILE *out)
{
    fprintf(out,
            "usage: tow check [--rules FILE] [--json] [--summary] ENTRY.msl|DIR...\n\n"
            "Check tug-of-war entries against the class rules. For each entry: every\n"
            "rule with the entry's value, the limit and the verdict, with the source\n"
            "lines, and the derived area, volume, vmax, power and excitation integral.\n"
            "A folder stands for its *.msl files; several entries end with a table.\n\n"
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
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, "r:jsh", opts, NULL)) != -1) {
        switch (c) {
        case 'r': rules_path = optarg; break;
        case 'j': json = 1; break;
        case 's': summary = 1; break;
        case 'h': usage(stdout); return 0;
        default:
            fprintf(stderr, "tow check: bad option '%s'\n", argv[optind - 1]);
            usage(stderr);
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
    path_list paths = {0};
    int status = 0;
    for (int i = optind; i < argc && status == 0; i++) {
        int rc = add_argument(&paths, argv[i]);
        if (rc == -1)
            fprintf(stderr, "tow check: out of memory\n");
        if (rc < 0)
            status = 2;
    }
    tow_check_report *reports = NULL;
    if (status == 0 && !(reports = calloc((size_t)paths.count, sizeof *reports))) {
        fprintf(stderr, "tow check: out of memory\n");
        status = 2;
    }
    int checked = 0, any_unreadable = 0, any_illegal = 0;
    for (; status == 0 && checked < paths.count; checked++) {
        tow_check_report *r = &reports[checked];
        if (tow_check_path(&rules, paths.paths[checked], r) < 0) {
            fprintf(stderr, "tow check: out of memory checking %s\n", paths.paths[checked]);
            status = 2;
        }
        any_unreadable |= r->read_failed;
        any_illegal |= !r->valid;
    }
    if (status == 0) {
        if (json) {
            json_t *arr = json_array();
            for (int i = 0; arr && i < checked; i++)
                if (append(arr, tow_cli_report_json(&reports[i])) < 0) {
                    json_decref(arr);
                    arr = NULL;
                }
            if (!arr || json_dumpf(arr, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) < 0) {
                fprintf(stderr, "tow check: cannot write the JSON report\n");
                status = 2;
            } else {
                fputc('\n', stdout);
            }
            json_decref(arr);
        } else {
            printf("rules: %s\n", rules.path);
            for (int i = 0; i < checked; i++) {
                tow_cli_print_report(stdout, &reports[i], !summary);
                if (!summary && i + 1 < checked)
                    putchar('\n');
            }
            if (checked > 1 || summary)
                print_summary(stdout, reports, checked);
        }
    }
    if (status == 0)
        status = any_unreadable ? 2 : any_illegal ? 1 : 0;
    if (fflush(stdout) != 0 && status == 0)
        status = 2;
    for (int i = 0; i < checked; i++)
        tow_check_report_free(&reports[i]);
    free(reports);
    free_paths(&paths);
    tow_rules_free(&rules);
    return status;
}
