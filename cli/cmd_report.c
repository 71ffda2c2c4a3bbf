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
    int pdf;                    /* 0 with --no-pdf, or a --format without pdf */
    int md, docx;               /* --format names md / docx */
    const char *notes;          /* --notes NOTES.md, or NULL */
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
          "DIR/ENTRY.msl (the file as checked), DIR/matches/vs-NAME.mot and\n"
          "DIR/figures/ (the draft's gnuplot figures as PNG and SVG: the lab's Figure 3 of\n"
          "the match against the house muscle, the VII-C isometric and isokinetic\n"
          "overlays, the sensitivity).\n\n"
          "The draft is the student's to finish: --notes NOTES.md puts your own text in\n"
          "its sections. Headings name them: # Introduction, # Methods, # Results,\n"
          "# Discussion (numbering and case aside; # Conclusion is the Discussion); a\n"
          "heading that names none is kept, with its text, in the section it follows.\n"
          "The HTML and PDF show paragraphs, lists, headings, **bold**, *italic* and\n"
          "`code`; the Markdown and DOCX keep your Markdown as written. tow report\n"
          "counts the PDF's pages and prints the text alone (no figures, tables,\n"
          "references or appendix) to check the lab's \"two pages excluding figures\",\n"
          "with a warning when it is over.\n\n"
          "options:\n"
          "  --out DIR         output folder (default report; created if missing). A file\n"
          "                    there that tow did not write is kept as NAME.~N~\n"
          "  --rules FILE      rules (default: the shipped constraints/rules.txt)\n"
          "  --house FILE      the house muscle (default: the shipped constraints/house.msl)\n"
          "  --against DIR     opponents besides the house muscle: the legal .msl files of\n"
          "                    DIR (default: the shipped sample entries; at most 32)\n"
          "  --notes FILE      your text for the draft's sections (Markdown, see above)\n"
          "  --format LIST     what to write of the draft, from html,pdf,docx,md (default\n"
          "                    html,pdf; the HTML is always written, the PDF is printed\n"
          "                    from it). docx: lab_report.docx through pandoc (Debian:\n"
          "                    apt-get install pandoc; $TOW_PANDOC names another program),\n"
          "                    opens in Word; it is made from lab_report.md, which is\n"
          "                    then written too\n"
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
        {"notes", required_argument, NULL, 'N'},
        {"format", required_argument, NULL, 'f'},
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
        case 'N': a->notes = optarg; break;
        case 'f': {
            char list[256], *save = NULL;
            snprintf(list, sizeof list, "%s", optarg);
            a->pdf = a->md = a->docx = 0;
            for (char *t = strtok_r(list, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
                if (!strcmp(t, "pdf")) a->pdf = 1;
                else if (!strcmp(t, "md")) a->md = 1;
                else if (!strcmp(t, "docx")) a->docx = 1;
                else if (strcmp(t, "html")) {
                    fprintf(stderr, "tow report: --format takes html, pdf, docx and md "
                                    "(e.g. --format pdf,docx), found '%s'\n", t);
                    return -1;
                }
            }
            break;
        }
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
    if (r->docx_failed)
        fprintf(stderr, "tow report: the pages are written; the DOCX is not (leave docx out "
                        "of --format to skip it)\n");
    if (r->status == 0)
        tow_print_line(stdout, "wrote %s/report.html, lab_report.html%s%s%s, %s, figures/ and "
                       "matches/ (%d matches)", a->out, a->pdf ? ", lab_report.pdf" : "",
                       a->md || a->docx ? ", lab_report.md" : "",
                       a->docx ? ", lab_report.docx" : "", r->entry_name,
                       r->study.match_count);       /* names cleaned */
    if (a->notes && r->status == 0)
        tow_print_line(stdout, "notes: %s, %d words in the draft's sections", a->notes,
                       r->notes_words);
    if (r->pdf_pages > 0)
        printf("lab_report.pdf: %d pages; its text alone (no figures, tables, references or "
               "appendix): %d page%s%s\n", r->pdf_pages, r->text_pages,
               r->text_pages == 1 ? "" : "s",
               r->text_pages > TOW_REPORT_TEXT_PAGES_MAX ? "" : " (the lab allows 2)");
    if (r->text_pages > TOW_REPORT_TEXT_PAGES_MAX)
        fprintf(stderr, "tow report: warning: the text is %d pages; the lab asks for at most %d "
                        "pages excluding figures: shorten the notes\n", r->text_pages,
                TOW_REPORT_TEXT_PAGES_MAX);
}

int cmd_report(int argc, char **argv)
{
    report_args a;
    static char command[4096];  /* as typed: before getopt reorders argv */
    cli_command_line(command, sizeof command, argc, argv, NULL, 0);
    int p = parse(argc, argv, &a);
    if (p)
        return p > 0 ? 0 : 2;
    tow_rules rules;
    if (tow_cli_load_rules("tow report", a.rules, &rules) != 0)
        return 2;
    tow_entry_report_options opt = {.entry_path = a.entry, .out_dir = a.out, .rules = &rules,
                                    .house_path = a.house, .against_dir = a.against,
                                    .threads = 1, .command_line = command, .pdf = a.pdf,
                                    .md = a.md, .docx = a.docx, .notes_path = a.notes};
    tow_entry_report_result r;
    int status = tow_entry_report_run(&opt, &r);
    print_result(&a, &r);
    tow_entry_report_result_free(&r);
    tow_match_thread_done();
    tow_rules_free(&rules);
    return status;
}
