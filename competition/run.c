/* run.c - a tournament or a league over a folder, field to output folder
 * (tow_competition.h).
 *
 * Moved here from cli/cmd_tournament.c so that `tow serve` publishes the
 * very page `tow tournament` writes: the commands only parse options. */
#include "tow_competition.h"
#include "tow_report.h"

#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define LEAGUE_BATCH 4096           /* matches per parallel batch of a league */
#define PAGE_SAMPLE_S 0.005         /* the page's copy of each trajectory: 5 ms */

/* One run: its options and what the hooks need. */
typedef struct {
    const tow_competition_options *opt;
    const tow_bracket_entry *entries; /* the entrants (owned by the field below) */
    tow_outdir *matches;            /* where .mot files go; NULL: none are written */
    int failures;                   /* motion files that could not be written */
    int rounds;                     /* rounds of the bracket, for the match names (0: league) */
} run_ctx;

static void say(const tow_competition_options *opt, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

static void say(const tow_competition_options *opt, const char *fmt, ...)
{
    if (!opt->log || !tow_parallel_is_root())   /* tow-mpi: rank 0 speaks for all */
        return;
    /* One write per line, so that lines of other threads writing to the
     * same stream (a server's log) never cut into it. */
    char line[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    fprintf(opt->log, "%s: %s\n", opt->prog ? opt->prog : "tow", line);
}

static void say_diag(const tow_competition_options *opt, const tow_diag_list *diag)
{
    if (opt->log && tow_parallel_is_root())
        tow_diag_print(diag, opt->log);
}

/* ---- Entrants ---- */

typedef struct {
    tow_field field;                /* the folder's entrants and the files that do not play */
    tow_bracket_entry *entries;     /* one per entrant, models shared from field (owned) */
} field;

static void field_progress(const char *file, int index, int count, int plays, void *ctx)
{
    const tow_competition_options *opt = ctx;
    if (!plays)
        say(opt, "%s does not play", file);
    if (count >= 100 && ((index + 1) % (count / 10) == 0 || index + 1 == count))
        say(opt, "checked %d of %d files", index + 1, count);
}

static int load_field(const tow_competition_options *opt, field *f)
{
    tow_entry_options eo = {opt->rules};
    tow_diag_list diag = {0};
    if (tow_field_load(opt->entries_dir, &eo, field_progress, (void *)opt, &f->field,
                       &diag) != 0) {
        say_diag(opt, &diag);
        tow_diag_free(&diag);
        return -1;
    }
    tow_diag_free(&diag);
    int n = f->field.entrant_count;
    f->entries = calloc((size_t)n + 1, sizeof *f->entries);
    if (!f->entries) {
        say(opt, "out of memory");
        return -1;
    }
    for (int k = 0; k < n; k++) {
        tow_field_entrant *en = &f->field.entrants[k];
        tow_bracket_entry *e = &f->entries[k];
        const char *slash = strrchr(en->entry.path, '/');
        snprintf(e->id, sizeof e->id, "%s", en->id);
        snprintf(e->file, sizeof e->file, "%s", slash ? slash + 1 : en->entry.path);
        snprintf(e->muscle_name, sizeof e->muscle_name, "%s", en->entry.model.name);
        snprintf(e->sha256, sizeof e->sha256, "%s", en->entry.sha256);
        e->qualifying_pull_m = NAN;
        e->muscle = &en->entry.model;
    }
    return 0;
}

static void free_field(field *f)
{
    tow_field_free(&f->field);
    free(f->entries);
}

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
    /* Named and rounded as the page, bracket.txt and results.json do (report/). */
    if (m->round > 0)
        say(h->opt, "  %s: %s beats %s, x(1) = %s mm%s%s",
            tow_report_match_label(m->round, m->index, h->rounds, label, sizeof label),
            h->entries[m->winner].id, m->winner == m->left ? r->id : l->id,
            tow_report_mm(m->result.x1_m, mm, sizeof mm),
            m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE ? ", tie-break " : "",
            m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE
                ? tow_match_tiebreak_name(m->result.tiebreak) : "");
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
    tow_match_thin_trajectory(&m->result, PAGE_SAMPLE_S);
}

/* OUT/entries/ID.msl: the bytes each entrant was judged by, so the page's
 * links work when the folder is copied elsewhere. */
static int write_entry_copies(tow_outdir *out, const field *f, tow_diag_list *diag)
{
    tow_outdir *dir = tow_outdir_sub(out, "entries", diag);
    if (!dir)
        return -1;
    int rc = 0;
    for (int k = 0; k < f->field.entrant_count && rc == 0; k++) {
        const tow_field_entrant *en = &f->field.entrants[k];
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

/* entries/, bracket.txt, index.html, results.json (last: the record of a
 * finished run), then the manifest, which also removes what an earlier run
 * made and this one did not make again. On success the text moves to *text. */
static int write_outputs(const tow_competition_options *opt, tow_outdir *out,
                         const tow_report *rep, const field *f, char **text_out)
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
    char *text = tow_report_text(rep);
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

/* ---- Seeding's house muscle ---- */

/* Load the house muscle (only pull seeding needs one) into house_model and
 * describe it as the reference entry house. 1 when loaded, 0 when not
 * needed, -1 on error (logged). */
static int load_house(const tow_competition_options *opt, int n, tow_muscle *house_model,
                      tow_bracket_entry *house, char *house_path, size_t path_size)
{
    if (opt->seeding.kind != TOW_BRACKET_SEEDING_PULL || n == 0)
        return 0;
    if (opt->house_path)
        snprintf(house_path, path_size, "%s", opt->house_path);
    else if (tow_rules_find_data("house.msl", house_path, path_size) != 0) {
        say(opt, "cannot find the house muscle; give --house FILE or "
                 "--seeding name|random:SEED|list:FILE");
        return -1;
    }
    tow_diag_list diag = {0};
    int rc = tow_entry_load_one(house_path, house_model, &diag);
    if (rc != 0) {
        say_diag(opt, &diag);
        say(opt, "the house muscle '%s' must load with exactly one muscle", house_path);
    }
    tow_diag_free(&diag);
    if (rc != 0)
        return -1;
    snprintf(house->id, sizeof house->id, "house");
    snprintf(house->file, sizeof house->file, "house.msl");
    snprintf(house->muscle_name, sizeof house->muscle_name, "%s", house_model->name);
    house->reference = 1;
    house->muscle = house_model;
    return 1;
}

/* ---- The run ---- */

int tow_competition_run(const tow_competition_options *opt, tow_competition_result *out)
{
    memset(out, 0, sizeof *out);
    struct stat st;
    if (stat(opt->entries_dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        say(opt, "'%s' is not a folder of entries", opt->entries_dir);
        return -1;
    }
    field f;
    memset(&f, 0, sizeof f);
    if (load_field(opt, &f) != 0) {
        free_field(&f);
        return -1;
    }
    int n = f.field.entrant_count;
    out->file_count = f.field.file_count;
    out->entrant_count = n;
    out->excluded_count = f.field.excluded_count;
    say(opt, "%d file%s, %d play, %d do%s not", f.field.file_count,
        f.field.file_count == 1 ? "" : "s", n, f.field.excluded_count,
        f.field.excluded_count == 1 ? "es" : "");

    long long pairs = (long long)n * (n - 1) / 2;
    int motion = opt->motion;
    if (opt->league && motion && pairs > TOW_LEAGUE_MOTION_MAX_MATCHES) {
        say(opt, "%lld matches: no motion files or curves (more than %d)", pairs,
            TOW_LEAGUE_MOTION_MAX_MATCHES);
        motion = 0;
    }
    out->motion = motion;
    /* Under tow-mpi every rank plays, rank 0 alone writes: only it opens the
     * folder, and the others follow its success or failure. */
    tow_outdir *matches = NULL;
    tow_outdir *dir = tow_parallel_is_root() ? prepare_out(opt, motion, &matches) : NULL;
    if (!tow_parallel_root_int(dir != NULL)) {
        tow_outdir_close(dir);
        free_field(&f);
        return -1;
    }
    run_ctx h = {opt, f.entries, matches, 0, 0};
    for (int size = 1; !opt->league && size < n; size *= 2)
        h.rounds++;
    tow_bracket_run_options ro = {opt->threads > 0 ? opt->threads : 1, motion,
                                  tow_match_play_fn, NULL, on_match, &h, progress};

    tow_muscle house_model;
    memset(&house_model, 0, sizeof house_model);
    tow_bracket_entry house;
    memset(&house, 0, sizeof house);
    char house_path[PATH_MAX] = "";
    int have_house = load_house(opt, n, &house_model, &house, house_path, sizeof house_path);
    int rc = have_house < 0 ? -1 : 0;
    have_house = have_house > 0;

    tow_diag_list diag = {0};
    int *order = calloc((size_t)n + 1, sizeof *order);
    if (rc == 0 && (!order || tow_bracket_seed(f.entries, n, &opt->seeding,
                                               have_house ? &house : NULL, &ro, order,
                                               &diag) != 0)) {
        if (!order)
            say(opt, "out of memory");
        rc = -1;
    }
    say_diag(opt, &diag);       /* list warnings, failed qualifying pulls */
    tow_diag_free(&diag);

    tow_bracket bracket;
    tow_league lg;
    memset(&bracket, 0, sizeof bracket);
    memset(&lg, 0, sizeof lg);
    bracket.champion = -1;
    if (rc == 0) {
        int played = opt->league ? tow_league_run(&lg, f.entries, n, &ro, LEAGUE_BATCH)
                                 : tow_bracket_init(&bracket, order, n) ||
                                       tow_bracket_run(&bracket, f.entries, &ro);
        if (played != 0) {
            say(opt, "out of memory");
            rc = -1;
        }
    }
    if (rc == 0 && !tow_parallel_is_root()) {
        /* Another rank of tow-mpi: it played its share; rank 0 reports. */
        int winner = opt->league ? (n > 0 && lg.standings ? lg.standings[0].entry : -1)
                                 : bracket.champion;
        if (winner >= 0 && winner < n)
            snprintf(out->winner, sizeof out->winner, "%s", f.entries[winner].id);
    } else if (rc == 0) {
        /* Provenance: what the results come from (issue 14). */
        char rules_sha[TOW_SHA256_HEX_SIZE], house_sha[TOW_SHA256_HEX_SIZE], date[32];
        int have_rules_sha = opt->rules->path &&
                             tow_sha256_file(opt->rules->path, 1L << 24, rules_sha) == 0;
        int have_house_sha = have_house && tow_sha256_file(house_path, 1L << 24, house_sha) == 0;
        tow_report rep = {.kind = opt->league ? "league" : "tournament", .entries = f.entries,
                          .entry_count = n, .disq = f.field.excluded,
                          .disq_count = f.field.excluded_count,
                          .seeding = tow_bracket_seeding_name(opt->seeding.kind),
                          .rules = opt->rules->path,
                          .rules_sha256 = have_rules_sha ? rules_sha : NULL,
                          .house = have_house ? house_path : NULL,
                          .house_sha256 = have_house_sha ? house_sha : NULL,
                          .bracket = opt->league ? NULL : &bracket,
                          .league = opt->league ? &lg : NULL, .motion = motion,
                          .command_line = opt->command_line,
                          .date_utc = tow_report_date_utc(date, sizeof date),
                          .field = &f.field, .rule_set = opt->rules,
                          .house_entry = have_house ? &house : NULL,
                          .entry_link_dir = "entries"};
        if (write_outputs(opt, dir, &rep, &f, &out->text) != 0 || h.failures > 0)
            rc = -1;
        int winner = opt->league ? (n > 0 && lg.standings ? lg.standings[0].entry : -1)
                                 : bracket.champion;
        if (winner >= 0 && winner < n)
            snprintf(out->winner, sizeof out->winner, "%s", f.entries[winner].id);
        if (rc == 0 && n == 0) {
            say(opt, "no qualified entries");
            rc = -1;
        }
        if (rc == 0)
            say(opt, "wrote %s/results.json, bracket.txt, index.html, entries/%s", opt->out_dir,
                motion ? ", matches/" : "");
    }
    tow_bracket_free(&bracket);
    tow_league_free(&lg);
    free(order);
    if (have_house)
        tow_muscle_free(&house_model);
    tow_outdir_close(dir);
    free_field(&f);
    return rc;
}

void tow_competition_result_free(tow_competition_result *r)
{
    free(r->text);
    r->text = NULL;
}
