/* cmd_report.c - `tow report ENTRY.msl --out DIR`: a student's entry on its
 * own, as a page and a lab-report draft (HTML and PDF).
 *
 * Parsing and printing only: the whole workflow (the entry, the house
 * muscle, the opponents, the study with its matches through the match
 * seam, the pages, the PDF) is one library call, tow_entry_report_run
 * (report/entry_run.c), which `tow serve` and the editor can call too. */
#include "cli_util.h"
#include "commands.h"
#include "tow_report.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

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
        default: cli_bad_option_among("report", c, argc, argv, opts); return -1;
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

/* What the run did, on the terminal: the verdict, each match, the files. */
static void print_result(const report_args *a, const tow_entry_report_result *r)
{
    if (!tow_parallel_is_root())
        return;
    if (!r->entry.built) {
        tow_check_report_text(stderr, &r->entry.report, 0);
        tow_diag_print(&r->diag, stderr);
        tow_print_line(stderr, "tow report: '%s' cannot be simulated, so there is nothing to "
                               "report beyond the check above", a->entry);
        return;
    }
    tow_print_line(stdout, "'%s': %s: %s", a->entry, r->entry.model.name,
                   r->entry.report.valid ? "legal" : "ILLEGAL");      /* names cleaned */
    if (!r->entry.report.valid)
        tow_check_report_text(stdout, &r->entry.report, 0);
    for (int k = 0; k < r->study.match_count; k++) {
        const tow_study_match *m = &r->study.matches[k];
        char mm[32], result[96];
        printf("  against %-20s x(1) = %s mm: %s\n", m->opponent->id,
               tow_report_mm(m->result.x1_m, mm, sizeof mm),
               tow_report_result_text(&m->result, 0, result, sizeof result));
    }
    tow_diag_print(&r->diag, stderr);
    if (r->pdf_failed)
        fprintf(stderr, "tow report: the pages are written; the PDF is not (--no-pdf skips "
                        "it)\n");
    if (r->status == 0)
        tow_print_line(stdout, "wrote %s/report.html, lab_report.html%s, %s and matches/ "
                       "(%d matches)", a->out, a->pdf ? ", lab_report.pdf" : "",
                       r->entry_name, r->study.match_count);       /* names cleaned */
}

int cmd_report(int argc, char **argv)
{
    report_args a;
    static char command[4096];  /* as typed: before getopt reorders argv */
    cli_command_line(command, sizeof command, argc, argv, NULL);
    int p = parse(argc, argv, &a);
    if (p)
        return p > 0 ? 0 : 2;
    tow_rules rules;
    if (tow_cli_load_rules("tow report", a.rules, &rules) != 0)
        return 2;
    tow_entry_report_options opt = {.entry_path = a.entry, .out_dir = a.out, .rules = &rules,
                                    .house_path = a.house, .against_dir = a.against,
                                    .threads = 1, .command_line = command, .pdf = a.pdf};
    tow_entry_report_result r;
    int status = tow_entry_report_run(&opt, &r);
    print_result(&a, &r);
    tow_entry_report_result_free(&r);
    tow_match_thread_done();
    tow_rules_free(&rules);
    return status;
}
