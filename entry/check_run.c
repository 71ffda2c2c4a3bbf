/* check_run.c - `tow check` over files and folders (tow_entry.h): the
 * arguments collected as the tournament's scanner sees a folder, every
 * entry judged through the pipeline, and the verdicts as text or JSON.
 * (The checker itself, constraints/, prints nothing; this is the one place
 * that turns a report into text, so `tow check`, `tow submit` and
 * `tow report` say the same thing the same way.) */
#include "tow_entry.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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

void tow_check_report_text(FILE *out, const tow_check_report *r, int detailed)
{
    if (r->read_failed)     /* no rule was judged: say so, not "1 rule broken" */
        tow_print_line(out, "'%s': cannot be read as a muscle file, so no rule was checked:", r->path);
    else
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

/* Append an entry spec to check. 0 or -1. */
static int push_spec(tow_check_run *l, const char *spec)
{
    if (l->spec_count == l->spec_capacity) {
        int cap = l->spec_capacity ? 2 * l->spec_capacity : 16;
        char **p = realloc(l->specs, (size_t)cap * sizeof *p);
        if (!p)
            return -1;
        l->specs = p;
        l->spec_capacity = cap;
    }
    if (!(l->specs[l->spec_count] = strdup(spec)))
        return -1;
    l->spec_count++;
    return 0;
}

/* A folder contributes its entrants as the tournament's scanner finds
 * them (entry/scan.c), in name order; the files it skips are listed with
 * their reasons. Anything else is an entry spec (a missing file is then
 * reported unreadable). 0 or a TOW_CHECK_RUN_ code. */
static int add_argument(tow_check_run *run, const char *arg, tow_diag_list *diag)
{
    struct stat st;
    if (stat(arg, &st) < 0 || !S_ISDIR(st.st_mode))
        return push_spec(run, arg) ? TOW_CHECK_RUN_MEMORY : 0;
    tow_scan scan;
    tow_diag_list why = {0};     /* only a folder that cannot be read is reported */
    int bad = tow_entry_scan(arg, &scan, &why) != 0;
    if (bad)
        tow_diag_move(diag, &why);
    tow_diag_free(&why);
    if (bad)
        return TOW_CHECK_RUN_SCAN;
    int rc = 0;
    for (int i = 0; rc == 0 && i < scan.count; i++) {
        tow_scan_item *it = &scan.items[i];
        if (!it->skip_reason) {
            rc = push_spec(run, it->path) ? TOW_CHECK_RUN_MEMORY : 0;
            continue;
        }
        tow_scan_item *p = realloc(run->skipped, (size_t)(run->skipped_count + 1) * sizeof *p);
        if (!p) {
            rc = TOW_CHECK_RUN_MEMORY;
            break;
        }
        run->skipped = p;
        run->skipped[run->skipped_count++] = *it;     /* the item moves */
        memset(it, 0, sizeof *it);
    }
    if (rc == 0 && scan.count == 0)
        rc = TOW_CHECK_RUN_EMPTY;
    tow_scan_free(&scan);
    return rc;
}

/* Judge every spec into run->entries. 0 or TOW_CHECK_RUN_ENTRY_MEMORY (*bad: the spec). */
static int judge(tow_check_run *run, const tow_rules *rules, const char **bad)
{
    if (!(run->entries = calloc((size_t)run->spec_count + 1, sizeof *run->entries)))
        return TOW_CHECK_RUN_MEMORY;
    tow_entry_options opt = {.rules = rules};
    for (; run->count < run->spec_count; run->count++) {
        tow_entry *e = &run->entries[run->count];
        if (tow_entry_load(run->specs[run->count], &opt, e) < 0) {
            *bad = run->specs[run->count++];
            return TOW_CHECK_RUN_ENTRY_MEMORY;
        }
        run->any_unreadable |= e->report.read_failed;
        run->any_illegal |= !e->report.valid;
    }
    return 0;
}

int tow_check_run_args(tow_check_run *run, char *const *args, int n, const tow_rules *rules,
                       const char **bad, tow_diag_list *diag)
{
    memset(run, 0, sizeof *run);
    int rc = 0;
    *bad = NULL;
    for (int i = 0; rc == 0 && i < n; i++)
        if ((rc = add_argument(run, args[i], diag)) != 0)
            *bad = args[i];
    return rc ? rc : judge(run, rules, bad);
}

void tow_check_run_free(tow_check_run *run)
{
    for (int i = 0; i < run->count; i++)
        tow_entry_free(&run->entries[i]);
    free(run->entries);
    for (int i = 0; i < run->spec_count; i++)
        free(run->specs[i]);
    free(run->specs);
    for (int i = 0; i < run->skipped_count; i++) {
        free(run->skipped[i].name);
        free(run->skipped[i].path);
        free(run->skipped[i].skip_reason);
    }
    free(run->skipped);
    memset(run, 0, sizeof *run);
}

void tow_check_run_text(FILE *out, const tow_check_run *run, const char *rules_path, int summary)
{
    tow_print_line(out, "rules: '%s'", rules_path);
    for (int i = 0; i < run->count; i++) {
        tow_check_report_text(out, &run->entries[i].report, !summary);
        if (!summary && i + 1 < run->count)
            fputc('\n', out);
    }
    for (int i = 0; i < run->skipped_count; i++) {
        if (i == 0 && run->count)
            fputc('\n', out);
        tow_print_line(out, "'%s': not an entrant: %s", run->skipped[i].path,
                       run->skipped[i].skip_reason);
    }
    if (run->count > 1 || summary)
        print_summary(out, run->entries, run->count);
}

char *tow_check_run_json(const tow_check_run *run)
{
    tow_json b = {0};
    json_t *arr = tow_json_array(&b);
    for (int i = 0; i < run->count; i++)
        tow_json_append(&b, arr, tow_entry_json(&run->entries[i]));
    for (int i = 0; i < run->skipped_count; i++) {
        json_t *o = tow_json_append(&b, arr, tow_json_object(&b));
        tow_json_set(&b, o, "file", tow_json_str(run->skipped[i].path));
        tow_json_set(&b, o, "valid", json_false());
        tow_json_set(&b, o, "entrant", json_false());
        tow_json_set(&b, o, "skipped", tow_json_str(run->skipped[i].skip_reason));
    }
    return tow_json_dump(&b, arr, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
}
