/* publish.c - a competition's output folder (tow_report.h): play the
 * competition of bracket/ and write what it leaves behind.
 *
 *   OUT/matches/ *.mot   every match's motion (written as matches finish, so a
 *                        big league never holds every trajectory at once)
 *   OUT/entries/ID.msl   the bytes each entrant was judged by
 *   OUT/bracket.txt, index.html, results.json, then the folder's manifest
 * Every file is written atomically inside the output folder (util's output
 * folder: no symlink followed). What the page shows of each entrant is
 * studied (study/) before anything renders. Under tow-mpi every rank plays
 * and studies, and rank 0 alone writes. */
#include "tow_report.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define say tow_competition_say
#define say_diag tow_competition_say_diag

/* One run: its options and what the hooks need. */
typedef struct {
    const tow_competition_options *opt;
    const tow_bracket_entry *entries; /* the entrants (owned by the competition) */
    tow_outdir *matches;            /* where .mot files go; NULL: none are written */
    int failures;                   /* motion files that could not be written */
    int rounds;                     /* rounds of the bracket, for the match names (0: league) */
} run_ctx;

/* ---- Output folder ---- */

/* Open out (created one level deep) and, with motion, out/matches; refuse
 * the entries folder itself. Nothing is ever written through a symlink
 * inside out. */
static tow_outdir *prepare_out(const tow_competition_options *opt, int motion,
                               tow_outdir **matches)
{
    tow_diag_list diag = {0};
    *matches = NULL;
    struct stat so, sd;
    if (stat(opt->out_dir, &so) == 0 && stat(opt->entries_dir, &sd) == 0 &&
        so.st_dev == sd.st_dev && so.st_ino == sd.st_ino) {
        say(opt, "--out '%s' is the entries folder; choose another folder", opt->out_dir);
        return NULL;
    }
    tow_outdir *out = tow_outdir_open(opt->out_dir, 1, &diag);
    if (out && motion && !(*matches = tow_outdir_sub(out, "matches", &diag))) {
        tow_outdir_close(out);
        out = NULL;
    }
    if (!out)
        say_diag(opt, &diag);
    tow_diag_free(&diag);
    return out;
}

/* The main thread's per-match work: a progress line, the .mot, then a thin
 * copy of the trajectory for the page. */
static void progress(const char *message, void *ctx)
{
    const run_ctx *h = ctx;
    say(h->opt, "%s", message);
}

static void on_match(tow_bracket_match *m, void *ctx)
{
    run_ctx *h = ctx;
    const tow_bracket_entry *l = &h->entries[m->left], *r = &h->entries[m->right];
    char label[64], mm[32];
    /* Named and rounded as the page, bracket.txt and results.json do. */
    if (m->round > 0)
        say(h->opt, "  %s: %s beats %s, x(1) = %s mm%s%s",
            tow_report_match_label(m->round, m->index, h->rounds, label, sizeof label),
            h->entries[m->winner].id, m->winner == m->left ? r->id : l->id,
            tow_report_mm(m->result.x1_m, mm, sizeof mm),
            m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE ? ", tie-break " : "",
            m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE
                ? tow_report_tiebreak_text(m, h->entries) : "");
    if (!m->result.ok)
        say(h->opt, "  %s vs %s: simulation failed (%s); decided by the failure rule", l->id,
            r->id, m->result.failure ? m->result.failure : "?");
    if (h->matches && m->result.trajectory.count > 0) {
        char name[300], title[300];
        if (m->round > 0)
            snprintf(name, sizeof name, "r%d-m%02d-%s-vs-%s.mot", m->round, m->index + 1,
                     l->id, r->id);
        else
            snprintf(name, sizeof name, "league-%05d-%s-vs-%s.mot", m->index + 1, l->id, r->id);
        snprintf(title, sizeof title, "%s_vs_%s", l->id, r->id);
        tow_diag_list diag = {0};
        char *text = tow_mot_text(title, &m->result.trajectory, l->id, r->id);
        if (text && tow_outdir_write(h->matches, name, text, strlen(text), &diag) == 0) {
            char rel[320];
            snprintf(rel, sizeof rel, "matches/%s", name);
            m->mot_file = strdup(rel);
        } else {
            if (!text)
                tow_diag_add(&diag, TOW_DIAG_ERROR, name, 0, "out of memory");
            h->failures++;
        }
        say_diag(h->opt, &diag);
        free(text);
        tow_diag_free(&diag);
    }
    tow_match_thin_trajectory(&m->result, TOW_STUDY_PAGE_SAMPLE_S);
}

/* OUT/entries/ID.msl: the bytes each entrant was judged by, so the page's
 * links work when the folder is copied elsewhere. */
static int write_entry_copies(tow_outdir *out, const tow_field *f, tow_diag_list *diag)
{
    tow_outdir *dir = tow_outdir_sub(out, "entries", diag);
    if (!dir)
        return -1;
    int rc = 0;
    for (int k = 0; k < f->entrant_count && rc == 0; k++) {
        const tow_field_entrant *en = &f->entrants[k];
        char name[TOW_ENTRY_ID_MAX + 8];
        snprintf(name, sizeof name, "%s.msl", en->id);
        if (en->entry.text)
            rc = tow_outdir_write(dir, name, en->entry.text, (size_t)en->entry.bytes, diag);
    }
    tow_outdir_close(dir);
    return rc;
}

/* The page, rendered on its own thread (write_outputs). */
typedef struct {
    const tow_report *rep;          /* read only, shared */
    char *html;                     /* the page, NULL when out of memory */
} page_job;

static void *render_page(void *p)
{
    page_job *job = p;
    job->html = tow_report_html(job->rep);
    return NULL;
}

/* bracket.txt's text with the competition's notes (names that look alike)
 * after it; the notes' names are cleaned already. Takes text. */
static char *with_notes(char *text, const tow_diag_list *notes)
{
    if (!text || notes->count == 0)
        return text;
    tow_strbuf b = {0};
    tow_strbuf_puts(&b, text);
    free(text);
    tow_strbuf_printf(&b, "\nNotes (%d):\n", notes->count);
    for (int i = 0; i < notes->count; i++)
        tow_strbuf_printf(&b, "  - %s\n", notes->items[i].message);
    return tow_strbuf_finish(&b);
}

/* entries/, bracket.txt, index.html, results.json (last: the record of a
 * finished run), then the manifest, which also removes what an earlier run
 * made and this one did not make again. On success the text moves to *text. */
static int write_outputs(const tow_competition_options *opt, tow_outdir *out,
                         const tow_report *rep, const tow_field *f, const tow_diag_list *notes,
                         char **text_out)
{
    tow_diag_list diag = {0};
    /* The page and results.json are pure functions of the report and each
     * takes seconds for a large league (a 1,000-entry league: 96 MB and
     * 322 MB): with --jobs above 1 the page renders on a second thread
     * meanwhile. The bytes are the same either way. */
    page_job job = {rep, NULL};
    pthread_t page_thread;
    int threaded = opt->threads > 1 && pthread_create(&page_thread, NULL, render_page, &job) == 0;
    if (!threaded)
        render_page(&job);
    char *text = with_notes(tow_report_text(rep), notes);
    char *json = tow_report_results_json(rep);
    if (threaded)
        pthread_join(page_thread, NULL);
    char *html = job.html;
    int rc = 0;
    if (!text || !html || !json) {
        say(opt, "out of memory writing the report");
        rc = -1;
    }
    if (rc == 0 && (write_entry_copies(out, f, &diag) ||
                    tow_outdir_write(out, "bracket.txt", text, strlen(text), &diag) ||
                    tow_outdir_write(out, "index.html", html, strlen(html), &diag) ||
                    tow_outdir_write(out, "results.json", json, strlen(json), &diag) ||
                    tow_outdir_finish(out, &diag)))
        rc = -1;
    say_diag(opt, &diag);      /* errors, and files of the user's kept as backups */
    tow_diag_free(&diag);
    if (rc == 0) {
        *text_out = text;
        text = NULL;
    }
    free(text);
    free(html);
    free(json);
    return rc;
}

/* ---- What a published file may say of the machine ----
 * results.json and index.html are for the class (tow serve publishes them
 * with no login): they name the rules file and the house muscle by file
 * name and SHA-256, and the command as the front end gave it, with every
 * absolute path already cut to its file name (cli_command_line), never the
 * folders of the instructor's machine. */

/* The report of a played competition, with its provenance (issue 14):
 * what the results come from. */
static int publish(const tow_competition_options *opt, tow_outdir *dir,
                   const tow_competition *c, const tow_study *studies, char **text_out)
{
    char rules_sha[TOW_SHA256_HEX_SIZE], house_sha[TOW_SHA256_HEX_SIZE], date[32];
    int have_rules_sha = opt->rules->path &&
                         tow_sha256_file(opt->rules->path, 1L << 24, rules_sha) == 0;
    int have_house_sha = c->have_house && tow_sha256_file(c->house_path, 1L << 24, house_sha) == 0;
    tow_report rep = {.kind = opt->league ? "league" : "tournament", .entries = c->entries,
                      .entry_count = c->n, .disq = c->field.excluded,
                      .disq_count = c->field.excluded_count,
                      .seeding = tow_bracket_seeding_name(opt->seeding.kind),
                      .rules = tow_path_file_name(opt->rules->path, NULL),
                      .rules_sha256 = have_rules_sha ? rules_sha : NULL,
                      .house = c->have_house ? tow_path_file_name(c->house_path, NULL) : NULL,
                      .house_sha256 = have_house_sha ? house_sha : NULL,
                      .bracket = opt->league ? NULL : &c->bracket,
                      .league = opt->league ? &c->league : NULL, .motion = c->motion,
                      .command_line = opt->command_line,
                      .date_utc = tow_report_date_utc(date, sizeof date),
                      .field = &c->field, .studies = studies, .entry_link_dir = "entries",
                      .have_draw = c->have_draw, .draw_seed_given = c->draw_seed_given,
                      .draw_seed = c->draw_seed};
    return write_outputs(opt, dir, &rep, &c->field, &c->notes, text_out);
}

/* What the page shows of every entrant (its curves and, up to
 * TOW_REPORT_MAX_ENTRY_REPORTS entrants, its entry report: body, sweeps and
 * the match against the house muscle), studied on every rank of tow-mpi
 * before rank 0 renders: the house matches are one batch of the seam. NULL
 * on memory failure (logged). */
static tow_study *study_entrants(const tow_competition_options *opt, const tow_competition *c)
{
    tow_study *studies = calloc((size_t)c->n + 1, sizeof *studies);
    int reports = c->n <= TOW_REPORT_MAX_ENTRY_REPORTS;
    tow_study_options so = {.house = reports && c->have_house ? &c->house : NULL,
                            .rules = opt->rules, .body = reports,
                            .threads = opt->threads > 0 ? opt->threads : 1};
    tow_diag_list diag = {0};
    if (!studies || tow_study_entries(c->entries, c->n, &so, studies, &diag) != 0) {
        if (!studies)
            say(opt, "out of memory");
        say_diag(opt, &diag);
        tow_study_free_all(studies, c->n);
        free(studies);
        studies = NULL;
    }
    tow_diag_free(&diag);
    return studies;
}

int tow_competition_run(const tow_competition_options *opt, tow_competition_result *out)
{
    memset(out, 0, sizeof *out);
    tow_competition c;
    if (tow_competition_load(opt, &c) != 0) {
        tow_competition_free(&c);
        return -1;
    }
    out->file_count = c.field.file_count;
    out->entrant_count = c.n;
    out->excluded_count = c.field.excluded_count;
    out->motion = c.motion;
    /* Under tow-mpi every rank plays, rank 0 alone writes: only it opens the
     * folder, and the others follow its success or failure. */
    tow_outdir *matches = NULL;
    tow_outdir *dir = tow_parallel_is_root() ? prepare_out(opt, c.motion, &matches) : NULL;
    if (!tow_parallel_root_int(dir != NULL)) {
        tow_outdir_close(dir);
        tow_competition_free(&c);
        return -1;
    }
    run_ctx h = {.opt = opt, .entries = c.entries, .matches = matches, .failures = 0,
                 .rounds = c.rounds};
    int played = tow_competition_play(opt, &c, on_match, progress, &h);
    tow_study *studies = played == 0 ? study_entrants(opt, &c) : NULL;
    int rc = played == 0 && studies ? 0 : -1;
    /* Every other rank of tow-mpi played and studied its share; rank 0 reports. */
    if (rc == 0 && tow_parallel_is_root() &&
        (publish(opt, dir, &c, studies, &out->text) != 0 || h.failures > 0))
        rc = -1;
    tow_study_free_all(studies, c.n);
    free(studies);
    if (played == 0 && c.winner >= 0)
        snprintf(out->winner, sizeof out->winner, "%s", c.entries[c.winner].id);
    if (rc == 0 && tow_parallel_is_root()) {
        if (c.n == 0) {
            say(opt, "no qualified entries");
            rc = -1;
        } else {
            say(opt, "wrote %s/results.json, bracket.txt, index.html, entries/%s", opt->out_dir,
                c.motion ? ", matches/" : "");
        }
    }
    tow_outdir_close(dir);
    tow_competition_free(&c);
    return rc;
}

void tow_competition_result_free(tow_competition_result *r)
{
    free(r->text);
    r->text = NULL;
}
