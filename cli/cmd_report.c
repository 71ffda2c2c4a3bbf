/* cmd_report.c - `tow report ENTRY.msl --out DIR`: a student's entry on its
 * own, as a page and a lab-report draft (HTML and PDF).
 *
 * Parsing and files only: the entry goes through the entry pipeline
 * (tow_entry_load: verdict, model, SHA-256), the opponents are the house
 * muscle and the legal sample entries (tow_field_load), the matches and
 * the pages are the report library's (report/, tow_report.h), the PDF is
 * Chromium's print (pdf_print.c). Everything lands in DIR through util's
 * output folder: atomic files, a manifest, a user's file kept as NAME.~N~. */
#include "check_report.h"
#include "cli_util.h"
#include "commands.h"
#include "tow_plot.h"
#include "tow_entry.h"
#include "tow_report.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define SAMPLE_MAX 32           /* sample entries used as opponents at most */

typedef struct {
    const char *entry;          /* ENTRY.msl (or FILE.msl:NAME) */
    const char *out;            /* --out DIR */
    const char *rules;          /* --rules FILE, or NULL for the shipped rules */
    const char *house;          /* --house FILE, or NULL for the shipped house muscle */
    const char *against;        /* --against DIR, or NULL for the shipped sample entries */
    int pdf;                    /* 0 with --no-pdf */
} report_args;

static void usage(FILE *out)
{
    fputs("usage: tow report ENTRY.msl [--out DIR] [options]\n"
          "A student's entry on its own: checked against the rules, played against the\n"
          "house muscle and the sample entries under tournament conditions (1 s, block\n"
          "free from rest at x = 0, passive force off; the entry is muscle 1, on the\n"
          "left), its own muscle in the lab's isometric and isokinetic experiments, and\n"
          "the sensitivity of its margin against the house muscle to its fiber length\n"
          "and tendon slack length.\n\n"
          "writes DIR/report.html (the page: verdict, parameters against every limit,\n"
          "matches with a viewer, figures), DIR/lab_report.html and DIR/lab_report.pdf\n"
          "(a draft with the lab's sections, tables and figures in place, to finish),\n"
          "DIR/ENTRY.msl (the file as checked) and DIR/matches/vs-NAME.mot.\n\n"
          "options:\n"
          "  --out DIR         output folder (default report; created if missing). A file\n"
          "                    there that tow did not write is kept as NAME.~N~\n"
          "  --rules FILE      rules (default: the shipped constraints/rules.txt)\n"
          "  --house FILE      the house muscle (default: the shipped constraints/house.msl)\n"
          "  --against DIR     opponents besides the house muscle: the legal .msl files of\n"
          "                    DIR (default: the shipped sample entries; at most 32)\n"
          "  --no-pdf          no lab_report.pdf (no Chromium needed; $TOW_CHROMIUM names\n"
          "                    another program)\n\n"
          "Exit status: 0 written (also for an illegal entry: the page says why, as tow\n"
          "check does); 1 a file could not be written or the PDF not printed; 2 wrong\n"
          "call, or an entry, rules or house file that cannot be used.\n",
          out);
}

static int parse(int argc, char **argv, report_args *a)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, 'o'},
        {"rules", required_argument, NULL, 'r'},
        {"house", required_argument, NULL, 'H'},
        {"against", required_argument, NULL, 'a'},
        {"no-pdf", no_argument, NULL, 'n'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(a, 0, sizeof *a);
    a->out = "report";
    a->pdf = 1;
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case 'h': usage(stdout); return 1;
        case 'n': a->pdf = 0; break;
        case 'o': a->out = optarg; break;
        case 'r': a->rules = optarg; break;
        case 'H': a->house = optarg; break;
        case 'a': a->against = optarg; break;
        default: cli_bad_option("report", c, argc, argv); return -1;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (a->entry) {
            fprintf(stderr, "tow report: one entry at a time, found a second: '%s'\n", argv[i]);
            return -1;
        }
        a->entry = argv[i];
    }
    if (!a->entry) {
        usage(stderr);
        return -1;
    }
    return 0;
}

/* The shipped sample entries: beside the rules file (share/tow/entries when
 * installed, the repository's entries/ in a build tree). */
static int find_samples(const char *rules_path, char *buf, size_t size)
{
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s", rules_path);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    static const char *const candidates[] = {"entries", "../entries"};
    for (size_t i = 0; i < sizeof candidates / sizeof candidates[0]; i++) {
        struct stat st;
        if (snprintf(buf, size, "%s/%s", dir, candidates[i]) >= (int)size)
            continue;
        if (stat(buf, &st) == 0 && S_ISDIR(st.st_mode))
            return 0;
    }
    return -1;
}

static int write_one(tow_outdir *d, const char *name, const char *data, size_t len)
{
    tow_diag_list diag = {0};
    int rc = data ? tow_outdir_write(d, name, data, len, &diag) : -1;
    if (!data)
        fprintf(stderr, "tow report: out of memory writing %s\n", name);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    return rc;
}

int cmd_report(int argc, char **argv)
{
    report_args a;
    static char command[4096];  /* as typed: before getopt reorders argv */
    cli_command_line(command, sizeof command, argc, argv, NULL);
    int p = parse(argc, argv, &a);
    if (p)
        return p > 0 ? 0 : 2;
    int status = 2;
    tow_rules rules;
    tow_entry entry;
    tow_field samples;
    tow_muscle house;
    tow_entry_report_runs runs;
    memset(&entry, 0, sizeof entry);
    memset(&samples, 0, sizeof samples);
    memset(&house, 0, sizeof house);
    memset(&runs, 0, sizeof runs);
    tow_outdir *out = NULL, *matches = NULL;
    tow_muscle *opponents = NULL;
    const char **names = NULL;
    char *html = NULL, *lab = NULL;
    tow_diag_list diag = {0};
    if (tow_cli_load_rules("tow report", a.rules, &rules) != 0)
        goto done;
    char rules_sha[TOW_SHA256_HEX_SIZE] = "";
    tow_sha256_file(rules.path, 1L << 24, rules_sha);

    /* The entry, through the one pipeline. */
    tow_entry_options eo = {&rules};
    if (tow_entry_load(a.entry, &eo, &entry) != 0) {
        fprintf(stderr, "tow report: out of memory\n");
        goto done;
    }
    if (!entry.built && entry.text) {
        /* Illegal, but perhaps simulable: build it without rules, so the
         * student sees how it would play (the page says it would not). */
        tow_entry loose;
        if (tow_entry_load(a.entry, NULL, &loose) == 0 && loose.built &&
            tow_entry_take_model(&loose, &entry.model) == 0)
            entry.built = 1;
        tow_entry_free(&loose);
    }
    if (!entry.built) {
        tow_cli_print_report(stderr, &entry.report, 0);
        fprintf(stderr, "tow report: %s cannot be simulated, so there is nothing to report "
                        "beyond the check above\n", a.entry);
        goto done;
    }
    tow_print_line(stdout, "'%s': %s: %s", a.entry, entry.model.name,
                   entry.report.valid ? "legal" : "ILLEGAL");      /* names cleaned */
    if (!entry.report.valid)
        tow_cli_print_report(stdout, &entry.report, 0);

    /* The opponents: the house muscle and the legal sample entries. */
    char house_path[PATH_MAX];
    if (a.house)
        snprintf(house_path, sizeof house_path, "%s", a.house);
    else if (tow_rules_find_data("house.msl", house_path, sizeof house_path) != 0) {
        fprintf(stderr, "tow report: cannot find the house muscle; give --house FILE\n");
        goto done;
    }
    if (tow_entry_load_one(house_path, &house, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        goto done;
    }
    char sample_dir[PATH_MAX];
    int have_samples = a.against ? (snprintf(sample_dir, sizeof sample_dir, "%s", a.against), 1)
                                 : find_samples(rules.path, sample_dir, sizeof sample_dir) == 0;
    if (have_samples && tow_field_load(sample_dir, &eo, NULL, NULL, &samples, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        goto done;
    }
    int n_opp = 0;
    opponents = calloc(SAMPLE_MAX + 1, sizeof *opponents);
    names = calloc(SAMPLE_MAX + 1, sizeof *names);
    if (!opponents || !names)
        goto done;
    for (int k = 0; k < samples.entrant_count && n_opp < SAMPLE_MAX; k++) {
        if (!strcmp(samples.entrants[k].entry.sha256, entry.sha256))
            continue;   /* the entry itself, if it is one of them */
        opponents[n_opp] = samples.entrants[k].entry.model;  /* shared, not owned */
        names[n_opp++] = samples.entrants[k].id;
    }

    /* The output folder, then the matches (their .mot files at 1 ms). */
    if (mkdir(a.out, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "tow report: cannot create %s: %s\n", a.out, strerror(errno));
        goto done;
    }
    if (!(out = tow_outdir_open(a.out, 1, &diag)) ||
        !(matches = tow_outdir_sub(out, "matches", &diag))) {
        tow_diag_print(&diag, stderr);
        goto done;
    }
    status = 1;
    char date[32];
    tow_report_date_utc(date, sizeof date);
    const char *slash = strrchr(entry.path, '/');
    const char *entry_name = slash ? slash + 1 : entry.path;
    tow_entry_report_input in = {
        .entry = &entry, .entry_file_link = entry_name, .rules = &rules,
        .rules_sha256 = rules_sha[0] ? rules_sha : NULL, .house = &house, .house_name = house_path,
        .opponents = opponents, .opponent_names = names, .opponent_count = n_opp,
        .date_utc = date, .command_line = command, .mot_dir = "matches"};
    if (tow_entry_report_play(&in, &runs, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        goto done;
    }
    for (int k = 0; k < runs.match_count; k++) {
        tow_entry_report_match *m = &runs.matches[k];
        char title[300];
        snprintf(title, sizeof title, "%s_vs_%s", entry.model.name, m->opponent);
        char *text = tow_mot_text(title, &m->result.trajectory, entry.model.name, m->opponent);
        int bad = write_one(matches, m->mot_name, text, text ? strlen(text) : 0);
        free(text);
        if (bad)
            goto done;
        tow_match_thin_trajectory(&m->result, 0.005);   /* the pages' copy */
        char mm[32];
        printf("  against %-20s x(1) = %s mm: %s\n", m->opponent,
               tow_report_mm(m->result.x1_m, mm, sizeof mm),
               m->result.winner_side == 0 ? "won" : "lost");
    }
    html = tow_entry_report_html(&in, &runs);
    lab = tow_entry_report_lab_html(&in, &runs);
    if (write_one(out, entry_name, entry.text, (size_t)entry.bytes) ||
        write_one(out, "report.html", html, html ? strlen(html) : 0) ||
        write_one(out, "lab_report.html", lab, lab ? strlen(lab) : 0))
        goto done;
    if (a.pdf) {
        char abs[PATH_MAX], page[PATH_MAX + 32];
        char *pdf = NULL;
        long len = 0;
        if (!realpath(a.out, abs)) {
            fprintf(stderr, "tow report: %s: %s\n", a.out, strerror(errno));
            goto done;
        }
        snprintf(page, sizeof page, "%s/lab_report.html", abs);
        if (pdf_print("report", page, &pdf, &len) != 0) {
            fprintf(stderr, "tow report: the pages are written; the PDF is not (--no-pdf skips "
                            "it)\n");
            goto done;
        }
        int bad = write_one(out, "lab_report.pdf", pdf, (size_t)len);
        free(pdf);
        if (bad)
            goto done;
    }
    if (tow_outdir_finish(out, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        goto done;
    }
    printf("wrote %s/report.html, lab_report.html%s, %s and matches/ (%d matches)\n", a.out,
           a.pdf ? ", lab_report.pdf" : "", entry_name, runs.match_count);
    status = 0;
done:
    tow_diag_free(&diag);
    free(html);
    free(lab);
    tow_entry_report_runs_free(&runs);
    tow_match_thread_done();
    tow_outdir_close(matches);
    tow_outdir_close(out);
    free(opponents);
    free(names);
    tow_field_free(&samples);
    tow_muscle_free(&house);
    tow_entry_free(&entry);
    tow_rules_free(&rules);
    return status;
}
