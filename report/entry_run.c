/* entry_run.c - `tow report ENTRY.msl --out DIR` as one library call
 * (tow_entry_report_run), for the command, the server and the editor alike.
 *
 * The entry goes through the entry pipeline (tow_entry_load: verdict,
 * model, SHA-256), the house muscle through the one house loader
 * (tow_house_load), the opponents are the legal sample entries
 * (tow_field_load); the study (study/) plays every match through the match
 * seam before anything is written. Everything lands in DIR through util's
 * output folder: atomic files, a manifest, a user's file kept as NAME.~N~. */
#include "report_internal.h"
#include "tow_plot.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The shipped sample entries: beside the rules file (share/tow/entries when
 * installed, the repository's entries/ in a build tree). */
static int find_samples(const char *rules_path, char *buf, size_t size)
{
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s", rules_path ? rules_path : "");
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

/* The entry, judged by the rules; an illegal one that can still be built
 * is built without them, so the student sees how it would play (the page
 * says it would not). 0 when built. */
static int load_entry(const tow_entry_report_options *opt, tow_entry_report_result *out)
{
    tow_entry_options eo = {.rules = opt->rules};
    if (tow_entry_load(opt->entry_path, &eo, &out->entry) != 0) {
        tow_diag_add(&out->diag, TOW_DIAG_ERROR, NULL, 0, "out of memory");
        return -1;
    }
    if (!out->entry.built && out->entry.text) {
        tow_entry loose;
        if (tow_entry_load(opt->entry_path, NULL, &loose) == 0 && loose.built &&
            tow_entry_take_model(&loose, &out->entry.model) == 0)
            out->entry.built = 1;
        tow_entry_free(&loose);
    }
    if (!out->entry.built)
        return -1;
    const char *slash = strrchr(out->entry.path, '/');
    snprintf(out->entry_name, sizeof out->entry_name, "%s", slash ? slash + 1 : out->entry.path);
    char id[TOW_ENTRY_ID_MAX];
    tow_entry_make_id(out->entry_name, id, sizeof id);
    tow_bracket_entry_init(&out->me, id, &out->entry);
    return 0;
}

/* The house muscle and the legal sample entries (not the entry itself,
 * if it is one of them), TOW_REPORT_OPPONENTS_MAX at most. */
static int load_opponents(const tow_entry_report_options *opt, tow_entry_report_result *out)
{
    char dir[PATH_MAX];
    int have = opt->against_dir ? (snprintf(dir, sizeof dir, "%s", opt->against_dir), 1)
                                : find_samples(opt->rules->path, dir, sizeof dir) == 0;
    tow_opponents_options oo = {.house_path = opt->house_path, .against = have ? dir : NULL,
                                .rules = opt->rules, .skip_sha256 = out->entry.sha256,
                                .max_count = TOW_REPORT_OPPONENTS_MAX};
    return tow_opponents_load(&oo, &out->opponents, &out->diag);
}

static int write_one(tow_outdir *d, const char *name, const char *data, size_t len,
                     tow_diag_list *diag)
{
    if (!data) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory");
        return -1;
    }
    return tow_outdir_write(d, name, data, len, diag);
}

/* matches/vs-ID.mot at 1 ms, then the pages' light copy of each trajectory. */
static int write_motion(tow_outdir *matches, tow_entry_report_result *out)
{
    for (int k = 0; k < out->study.match_count; k++) {
        tow_study_match *m = &out->study.matches[k];
        char title[300];
        snprintf(title, sizeof title, "%s_vs_%s", out->entry.model.name, m->opponent->id);
        char *text = tow_mot_text_l0(title, &m->result.trajectory, out->entry.model.name,
                                     m->opponent->id, out->entry.model.optimal_fiber_length_m,
                                     m->opponent->muscle->optimal_fiber_length_m, NULL);
        int bad = write_one(matches, m->mot_name, text, text ? strlen(text) : 0, &out->diag);
        free(text);
        if (bad)
            return -1;
    }
    tow_study_thin(&out->study);
    return 0;
}

/* Pages of a PDF: its page objects ("/Type /Page", not "/Pages"). */
static int pdf_page_count(const char *pdf, long len)
{
    int n = 0;
    for (long i = 0; i + 10 < len; i++)
        if (pdf[i] == '/' && !memcmp(pdf + i, "/Type", 5)) {
            long k = i + 5;
            while (k < len && (pdf[k] == ' ' || pdf[k] == '\n' || pdf[k] == '\r'))
                k++;
            if (k + 5 <= len && !memcmp(pdf + k, "/Page", 5) && (k + 5 == len || pdf[k + 5] != 's'))
                n++;
        }
    return n;
}

/* The draft's text alone, printed: the page with body class "text-only"
 * (page.css hides figures, tables, references and the appendix) in a
 * temporary folder. Its pages, or 0 when it could not be printed. */
static int text_pages(const char *lab_html)
{
    const char *body = strstr(lab_html, "<body>");
    const char *tmp = getenv("TMPDIR");
    char dir[512], page[600];
    snprintf(dir, sizeof dir, "%s/tow_text_XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!body || !mkdtemp(dir))
        return 0;
    snprintf(page, sizeof page, "%s/text.html", dir);
    FILE *f = fopen(page, "w");
    int pages = 0;
    if (f) {
        int bad = fwrite(lab_html, 1, (size_t)(body - lab_html), f) != (size_t)(body - lab_html);
        bad |= fputs("<body class=\"text-only\">", f) < 0;
        bad |= fputs(body + 6, f) < 0;
        bad |= fclose(f) != 0;
        char *pdf = NULL;
        long len = 0;
        if (!bad && pdf_print("report", page, &pdf, &len) == 0)
            pages = pdf_page_count(pdf, len);
        free(pdf);
    }
    unlink(page);
    rmdir(dir);
    return pages;
}

/* lab_report.md and, from it, lab_report.docx through pandoc. */
static int write_documents(const tow_entry_report_options *opt, tow_outdir *dir,
                           const tow_entry_report_input *in, tow_entry_report_result *out)
{
    char *md = tow_entry_report_lab_md(in);
    int rc = write_one(dir, "lab_report.md", md, md ? strlen(md) : 0, &out->diag);
    free(md);
    if (rc || !opt->docx)
        return rc;
    char abs[PATH_MAX], md_path[PATH_MAX + 32], *docx = NULL;
    long len = 0;
    if (!realpath(opt->out_dir, abs)) {
        tow_diag_add(&out->diag, TOW_DIAG_ERROR, opt->out_dir, 0, "cannot resolve the folder");
        return -1;
    }
    snprintf(md_path, sizeof md_path, "%s/lab_report.md", abs);
    if (doc_convert("report", md_path, abs, "docx", &docx, &len) != 0) {
        out->docx_failed = 1;
        return -1;
    }
    rc = write_one(dir, "lab_report.docx", docx, (size_t)len, &out->diag);
    free(docx);
    return rc;
}

/* The lab report's figures into DIR/figures; svg[] their SVG text. */
static int write_figures(tow_outdir *dir, const tow_entry_report_options *opt,
                         tow_entry_report_result *out, char **svg)
{
    if (tow_study_lab_ratios(&out->lab_iso, &out->lab_isok, &out->diag))
        return -1;
    tow_outdir *figs = tow_outdir_sub(dir, "figures", &out->diag);
    if (!figs)
        return -1;
    char house_mot[PATH_MAX + 300];
    const tow_study *st = &out->study;
    int have = st->match_count > 0 && st->matches[0].opponent == &out->opponents.house;
    if (have)
        snprintf(house_mot, sizeof house_mot, "%s/matches/%s", opt->out_dir,
                 st->matches[0].mot_name);
    int rc = report_lab_figures(figs, have ? house_mot : NULL, out->entry.model.name,
                                out->opponents.house.id, &out->entry.model, st, &out->lab_iso, &out->lab_isok, svg);
    tow_outdir_close(figs);
    return rc;
}

/* DIR/ENTRY.msl, report.html, lab_report.html, the figures, and as asked
 * lab_report.pdf (its pages and its text's pages counted), .md and .docx. */
static int write_pages(const tow_entry_report_options *opt, tow_outdir *dir,
                       tow_entry_report_result *out)
{
    char rules_sha[TOW_SHA256_HEX_SIZE] = "", date[32];
    tow_sha256_file(opt->rules->path, 1L << 24, rules_sha);
    char *svg[REPORT_LAB_FIGURES] = {NULL};
    if (write_figures(dir, opt, out, svg))   /* the pages still say what is missing */
        tow_diag_add(&out->diag, TOW_DIAG_WARNING, opt->out_dir, 0, "the draft's figures "
                     "(Figures 1 to 6 as files) are not drawn: see the message above (gnuplot)");
    tow_entry_report_input in = {
        .entry = &out->entry, .me = &out->me, .study = &out->study,
        .entry_file_link = out->entry_name, .rules = opt->rules,
        .rules_sha256 = rules_sha[0] ? rules_sha : NULL,
        .date_utc = tow_report_date_utc(date, sizeof date), .command_line = opt->command_line,
        .mot_dir = "matches", .notes = opt->notes_path ? &out->notes : NULL,
        .lab_iso = &out->lab_iso, .lab_isok = &out->lab_isok, .figure_svg = svg,
        .figure_dir = "figures"};
    char *html = tow_entry_report_html(&in), *lab = tow_entry_report_lab_html(&in);
    int rc = write_one(dir, out->entry_name, out->entry.text, (size_t)out->entry.bytes,
                       &out->diag) ||
             write_one(dir, "report.html", html, html ? strlen(html) : 0, &out->diag) ||
             write_one(dir, "lab_report.html", lab, lab ? strlen(lab) : 0, &out->diag);
    if (rc == 0 && (opt->md || opt->docx))
        rc = write_documents(opt, dir, &in, out) ? -1 : 0;
    for (int k = 0; k < REPORT_LAB_FIGURES; k++)
        free(svg[k]);
    free(html);
    if (rc || !opt->pdf) {
        free(lab);
        return rc ? -1 : 0;
    }
    char abs[PATH_MAX], page[PATH_MAX + 32], *pdf = NULL;
    long len = 0;
    if (!realpath(opt->out_dir, abs)) {
        tow_diag_add(&out->diag, TOW_DIAG_ERROR, opt->out_dir, 0, "cannot resolve the folder");
        free(lab);
        return -1;
    }
    snprintf(page, sizeof page, "%s/lab_report.html", abs);
    if (pdf_print("report", page, &pdf, &len) != 0) {
        out->pdf_failed = 1;
        free(lab);
        return -1;
    }
    out->pdf_pages = pdf_page_count(pdf, len);
    rc = write_one(dir, "lab_report.pdf", pdf, (size_t)len, &out->diag);
    free(pdf);
    if (rc == 0)
        out->text_pages = text_pages(lab);
    free(lab);
    return rc;
}

int tow_entry_report_run(const tow_entry_report_options *opt, tow_entry_report_result *out)
{
    memset(out, 0, sizeof *out);
    out->status = 2;
    if (opt->notes_path && tow_report_notes_read(opt->notes_path, &out->notes, &out->diag) != 0)
        return out->status;
    out->notes_words = tow_report_notes_words(&out->notes);
    if (load_entry(opt, out) != 0 || load_opponents(opt, out) != 0)
        return out->status;
    /* Under tow-mpi every process studies, the root alone writes: only it
     * opens the folder, and the others follow its success or failure. */
    tow_outdir *dir = NULL, *matches = NULL;
    if (tow_parallel_is_root() && (dir = tow_outdir_open(opt->out_dir, 1, &out->diag)))
        matches = tow_outdir_sub(dir, "matches", &out->diag);
    if (!tow_parallel_root_int(matches != NULL)) {
        tow_outdir_close(dir);
        return out->status;
    }
    out->status = 1;
    tow_study_options so = {.house = &out->opponents.house, .field = out->opponents.list + 1,
                            .field_count = out->opponents.count - 1, .rules = opt->rules,
                            .body = 1,
                            .threads = opt->threads > 0 ? opt->threads : 1,
                            .with_trajectory = 1};
    int rc = tow_study_entry(&out->me, &so, &out->study, &out->diag);
    if (rc == 0 && tow_parallel_is_root())
        rc = write_motion(matches, out) || write_pages(opt, dir, out) ||
             tow_outdir_finish(dir, &out->diag);
    if (rc == 0)
        out->status = 0;
    tow_outdir_close(matches);
    tow_outdir_close(dir);
    return out->status;
}

void tow_entry_report_result_free(tow_entry_report_result *r)
{
    tow_study_free(&r->study);
    tow_ratio_study_free(&r->lab_iso);
    tow_ratio_study_free(&r->lab_isok);
    tow_report_notes_free(&r->notes);
    tow_opponents_free(&r->opponents);
    tow_entry_free(&r->entry);
    tow_diag_free(&r->diag);
    memset(r, 0, sizeof *r);
}
