/* cmd_tournament.c - `tow tournament DIR` and `tow league DIR` (issue 4).
 *
 * The instructor's commands: load every .msl in DIR, disqualify what does
 * not load or breaks a rule (with the reasons), seed, play, and write the
 * output folder: results.json, bracket.txt (also printed), matches/ *.mot and
 * index.html. Every file goes through a temporary name and a rename, the
 * motion files first and results.json last, so an interrupted run never
 * leaves a half-written file, and nothing is written outside --out. */
#include "cli_util.h"
#include "commands.h"
#include "tow_bracket.h"
#include "tow_rules.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* A league with more matches than this writes no motion files (each is
 * ~100 kB: 1,000 entries would be 50 GB) and keeps no curves. */
#define LEAGUE_MOTION_MAX_MATCHES 2000
#define LEAGUE_BATCH 4096           /* matches per parallel batch of a league */
#define PAGE_SAMPLE_S 0.005         /* the page's copy of each trajectory: 5 ms */

typedef struct {
    const char *cmd;                /* "tournament" or "league" */
    const char *dir;                /* entries folder */
    const char *out;                /* output folder */
    const char *rules;              /* --rules FILE, or NULL for the default */
    const char *house;              /* --house FILE, or NULL for the default */
    tow_bracket_seeding seeding;    /* --seeding */
    int threads;                    /* --jobs */
    int motion;                     /* 0 with --no-motion */
} args;

static void usage(FILE *out, const char *cmd)
{
    int league = !strcmp(cmd, "league");
    fprintf(out,
            "usage: tow %s DIR [options]\n\n"
            "%s\n"
            "Entrants are the .msl files in DIR (sorted by name); entries that do not load or\n"
            "break a rule are disqualified with their reasons and the %s goes on.\n\n"
            "options:\n"
            "  --out DIR          output folder (default out): results.json, bracket.txt,\n"
            "                     matches/*.mot, index.html; it must not be DIR\n"
            "  --rules FILE       rules file (default: the shipped constraints/rules.txt)\n"
            "  --seeding HOW      pull (default: qualifying pull against the house muscle),\n"
            "                     random:SEED, list:FILE (ids or file names, best first), name\n"
            "  --house FILE       house muscle for the qualifying pull (default: the shipped\n"
            "                     constraints/house.msl)\n"
            "  --jobs N           matches played in parallel (default: all cores); results\n"
            "                     are identical whatever N\n"
            "  --no-motion        no matches/*.mot and no curves in the page (faster)\n"
            "Progress goes to stderr; the text %s and the champion to stdout.\n"
            "See docs/tournament.md.\n",
            cmd,
            league ? "Every entry against every other (SPEC 5 matches): standings by points\n"
                     "(1 win, 0.5 tie, 0 loss), head-to-head, then total margin."
                   : "Single-elimination tournament (SPEC 5): standard seeding order, byes to\n"
                     "the top seeds, one-second matches decided by the block's side at t = 1 s.",
            league ? "league" : "tournament", league ? "table" : "bracket");
}

static int parse(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    a->cmd = argv[0];
    a->out = "out";
    a->threads = tow_match_default_threads();
    a->motion = 1;
    a->seeding.kind = TOW_BRACKET_SEEDING_PULL;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v;
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            usage(stdout, a->cmd);
            return 1;
        } else if (!strcmp(o, "--no-motion")) {
            a->motion = 0;
        } else if (!strcmp(o, "--out") || !strcmp(o, "--rules") || !strcmp(o, "--house")) {
            if (!(v = cli_value(a->cmd, argc, argv, &i)))
                return -1;
            if (!*v) {
                fprintf(stderr, "tow %s: %s needs a non-empty value\n", a->cmd, o);
                return -1;
            }
            if (!strcmp(o, "--out")) a->out = v;
            else if (!strcmp(o, "--rules")) a->rules = v;
            else a->house = v;
        } else if (!strcmp(o, "--seeding")) {
            char err[256];
            if (!(v = cli_value(a->cmd, argc, argv, &i)))
                return -1;
            if (tow_bracket_seeding_parse(v, &a->seeding, err, sizeof err) != 0) {
                fprintf(stderr, "tow %s: %s\n", a->cmd, err);
                return -1;
            }
        } else if (!strcmp(o, "--jobs")) {
            long n;
            if (!(v = cli_value(a->cmd, argc, argv, &i)) ||
                cli_long(a->cmd, o, v, 1, 1024, &n))
                return -1;
            a->threads = (int)n;
        } else if (o[0] == '-') {
            fprintf(stderr, "tow %s: unknown option '%s'; see 'tow %s --help'\n", a->cmd, o,
                    a->cmd);
            return -1;
        } else if (!a->dir) {
            a->dir = o;
        } else {
            fprintf(stderr, "tow %s: one entries folder expected, got '%s' too\n", a->cmd, o);
            return -1;
        }
    }
    if (!a->dir) {
        usage(stderr, a->cmd);
        return -1;
    }
    return 0;
}

/* ---- Entrants ---- */

typedef struct {
    int file_count;                 /* .msl files found */
    char **names;                   /* their names in DIR, sorted (owned) */
    char (*ids)[TOW_BRACKET_ID_MAX];/* sanitized unique ids, per file (owned) */
    tow_muscle *models;             /* per qualified entry (owned) */
    tow_bracket_entry *entries;     /* qualified entries (owned) */
    int entry_count;
    tow_bracket_disq *disq;         /* disqualified files (owned) */
    int disq_count;
} field;

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int list_entries(const char *dir, field *f)
{
    DIR *d = opendir(dir);
    if (!d) {
        fprintf(stderr, "tow: cannot open entries folder '%s': %s\n", dir, strerror(errno));
        return -1;
    }
    int cap = 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t n = strlen(de->d_name);
        if (n < 4 || strcmp(de->d_name + n - 4, ".msl"))
            continue;
        if (f->file_count == cap) {
            cap = cap ? 2 * cap : 32;
            char **p = realloc(f->names, (size_t)cap * sizeof *p);
            if (!p)
                break;
            f->names = p;
        }
        if (!(f->names[f->file_count] = strdup(de->d_name)))
            break;
        f->file_count++;
    }
    closedir(d);
    if (f->file_count > 1)      /* qsort's array must not be NULL, even for 0 items */
        qsort(f->names, (size_t)f->file_count, sizeof *f->names, by_name);
    return 0;
}

/* Disqualify file k with the error lines of diag (or one message). */
static void disqualify(field *f, int k, const tow_diag_list *diag, const char *message)
{
    tow_bracket_disq *d = &f->disq[f->disq_count++];
    memset(d, 0, sizeof *d);
    snprintf(d->id, sizeof d->id, "%s", f->ids[k]);
    snprintf(d->file, sizeof d->file, "%s", f->names[k]);
    int n = diag ? diag->count : 0;
    d->reasons = calloc((size_t)n + 1, sizeof *d->reasons);
    if (!d->reasons)
        return;
    for (int i = 0; i < n; i++) {
        const tow_diag *g = &diag->items[i];
        if (g->level != TOW_DIAG_ERROR)
            continue;
        char line[1400];
        if (g->file && g->line > 0)
            snprintf(line, sizeof line, "%s:%d: %s", g->file, g->line, g->message);
        else if (g->file)
            snprintf(line, sizeof line, "%s: %s", g->file, g->message);
        else
            snprintf(line, sizeof line, "%s", g->message);
        d->reasons[d->reason_count++] = strdup(line);
        if (!d->reasons[d->reason_count - 1])
            d->reason_count--;
    }
    if (d->reason_count == 0)
        d->reasons[d->reason_count++] = strdup(message ? message : "cannot be used");
}

/* The checker's violations as diagnostics (rule name first). */
static void violations(const tow_check_report *rep, tow_diag_list *diag)
{
    for (int i = 0; i < rep->result_count; i++) {
        const tow_check_result *r = &rep->results[i];
        if (r->status == TOW_CHECK_FAIL)
            tow_diag_add(diag, TOW_DIAG_ERROR, r->file, r->line, "%s: %s",
                         tow_rule_name(r->rule), r->message ? r->message : "broken");
    }
}

/* Load one file: reader, rules check, model. 0 when it qualifies. */
static int load_entry(const char *path, const tow_rules *rules, tow_muscle *model,
                      tow_diag_list *diag)
{
    tow_msl_file file;
    memset(&file, 0, sizeof file);
    if (tow_msl_read(path, &file, diag) != 0) {
        tow_msl_free(&file);
        return -1;
    }
    tow_check_report rep;
    memset(&rep, 0, sizeof rep);
    if (tow_check_msl(rules, &file, &rep) != 0 || !rep.valid) {
        violations(&rep, diag);
        if (diag->error_count == 0)
            tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "breaks the rules");
        tow_check_report_free(&rep);
        tow_msl_free(&file);
        return -1;
    }
    tow_check_report_free(&rep);
    if (file.muscle_count != 1) {  /* the checker says so too; never index past the end */
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "an entry has exactly one muscle, found %d",
                     file.muscle_count);
        tow_msl_free(&file);
        return -1;
    }
    int rc = tow_model_build(&file.muscles[0], model, diag);
    tow_msl_free(&file);
    return rc;
}

static int load_field(const args *a, const tow_rules *rules, field *f)
{
    if (list_entries(a->dir, f) != 0)
        return -1;
    int n = f->file_count;
    f->ids = calloc((size_t)n + 1, sizeof *f->ids);
    f->models = calloc((size_t)n + 1, sizeof *f->models);
    f->entries = calloc((size_t)n + 1, sizeof *f->entries);
    f->disq = calloc((size_t)n + 1, sizeof *f->disq);
    if (!f->ids || !f->models || !f->entries || !f->disq) {
        fprintf(stderr, "tow %s: out of memory\n", a->cmd);
        return -1;
    }
    for (int k = 0; k < n; k++)
        tow_bracket_make_id(f->names[k], f->ids[k], sizeof f->ids[k]);
    tow_bracket_unique_ids(f->ids, n);
    for (int k = 0; k < n; k++) {
        char path[PATH_MAX];
        tow_diag_list diag = {0};
        if ((size_t)snprintf(path, sizeof path, "%s/%s", a->dir, f->names[k]) >= sizeof path) {
            disqualify(f, k, NULL, "path too long");
            continue;
        }
        tow_muscle *m = &f->models[f->entry_count];
        if (load_entry(path, rules, m, &diag) != 0) {
            disqualify(f, k, &diag, "cannot be used");
            fprintf(stderr, "tow %s: disqualified %s (%d reason%s)\n", a->cmd, f->ids[k],
                    f->disq[f->disq_count - 1].reason_count,
                    f->disq[f->disq_count - 1].reason_count == 1 ? "" : "s");
            tow_diag_free(&diag);
            continue;
        }
        tow_diag_free(&diag);
        tow_bracket_entry *e = &f->entries[f->entry_count++];
        snprintf(e->id, sizeof e->id, "%s", f->ids[k]);
        snprintf(e->file, sizeof e->file, "%s", f->names[k]);
        snprintf(e->muscle_name, sizeof e->muscle_name, "%s", m->name);
        e->qualifying_pull_m = NAN;
        e->muscle = m;
    }
    return 0;
}

static void free_field(field *f)
{
    for (int i = 0; i < f->file_count; i++)
        free(f->names[i]);
    free(f->names);
    free(f->ids);
    for (int i = 0; i < f->entry_count; i++)
        tow_muscle_free(&f->models[i]);
    free(f->models);
    free(f->entries);
    for (int i = 0; i < f->disq_count; i++)
        tow_bracket_disq_free(&f->disq[i]);
    free(f->disq);
}

/* ---- Output folder ---- */

/* Create out (one level) and out/matches; refuse the entries folder itself. */
static int prepare_out(const args *a)
{
    if (mkdir(a->out, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "tow %s: cannot create output folder '%s': %s\n", a->cmd, a->out,
                strerror(errno));
        return -1;
    }
    struct stat st;
    if (stat(a->out, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "tow %s: --out '%s' is not a folder\n", a->cmd, a->out);
        return -1;
    }
    char ro[PATH_MAX], rd[PATH_MAX];
    if (!realpath(a->out, ro) || !realpath(a->dir, rd)) {
        fprintf(stderr, "tow %s: cannot resolve '%s': %s\n", a->cmd, a->out, strerror(errno));
        return -1;
    }
    if (!strcmp(ro, rd)) {
        fprintf(stderr, "tow %s: --out '%s' is the entries folder; choose another folder\n",
                a->cmd, a->out);
        return -1;
    }
    char m[PATH_MAX];
    snprintf(m, sizeof m, "%s/matches", a->out);
    if (mkdir(m, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "tow %s: cannot create '%s': %s\n", a->cmd, m, strerror(errno));
        return -1;
    }
    return 0;
}

/* Remove motion files of an earlier run that this run did not write (so the
 * folder describes one run), and temporary leftovers of a killed run: in
 * OUT/matches only *.mot and *.tmp.* names, in OUT only the report's own
 * temporary names. */
static void prune_matches(const args *a, char **keep, int keep_count)
{
    /* Our own temporaries in OUT itself (report.c names them .NAME.tmp.PID). */
    static const char *const ours[] = {".results.json.tmp.", ".bracket.txt.tmp.",
                                       ".index.html.tmp."};
    DIR *top = opendir(a->out);
    struct dirent *te;
    while (top && (te = readdir(top))) {
        for (size_t i = 0; i < sizeof ours / sizeof ours[0]; i++) {
            char p[PATH_MAX];
            if (!strncmp(te->d_name, ours[i], strlen(ours[i])) &&
                (size_t)snprintf(p, sizeof p, "%s/%s", a->out, te->d_name) < sizeof p)
                unlink(p);
        }
    }
    if (top)
        closedir(top);
    char m[PATH_MAX];
    snprintf(m, sizeof m, "%s/matches", a->out);
    DIR *d = opendir(m);
    if (!d)
        return;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t n = strlen(de->d_name);
        int mot = n > 4 && !strcmp(de->d_name + n - 4, ".mot");
        int tmp = strstr(de->d_name, ".tmp.") != NULL;
        if (!mot && !tmp)
            continue;
        int kept = 0;
        for (int i = 0; mot && !tmp && i < keep_count && !kept; i++)
            kept = keep[i] && !strcmp(keep[i] + strlen("matches/"), de->d_name);
        if (!kept) {
            char p[PATH_MAX];
            if ((size_t)snprintf(p, sizeof p, "%s/%s", m, de->d_name) < sizeof p)
                unlink(p);
        }
    }
    closedir(d);
}

/* The main thread's per-match work: a progress line, the .mot, then a thin
 * copy of the trajectory for the page. */
typedef struct {
    const args *a;
    const tow_bracket_entry *entries;
    int motion;                     /* write .mot files */
    int failures;                   /* motion files that could not be written */
} hook_ctx;

static void progress(const char *message, void *ctx)
{
    const hook_ctx *h = ctx;
    fprintf(stderr, "tow %s: %s\n", h->a->cmd, message);
}

static void on_match(tow_bracket_match *m, void *ctx)
{
    hook_ctx *h = ctx;
    const tow_bracket_entry *l = &h->entries[m->left], *r = &h->entries[m->right];
    if (m->round > 0)
        fprintf(stderr, "tow %s:   %s beats %s, x(1) = %+.3f mm%s%s\n", h->a->cmd,
                h->entries[m->winner].id, m->winner == m->left ? r->id : l->id,
                1000.0 * m->result.x1_m,
                m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE ? ", tie-break " : "",
                m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE
                    ? tow_match_tiebreak_name(m->result.tiebreak) : "");
    if (!m->result.ok)
        fprintf(stderr, "tow %s:   %s vs %s: simulation failed (%s); decided by the failure rule\n",
                h->a->cmd, l->id, r->id, m->result.failure ? m->result.failure : "?");
    if (h->motion && m->result.trajectory.count > 0) {
        char name[300], path[PATH_MAX], title[300];
        if (m->round > 0)
            snprintf(name, sizeof name, "matches/r%d-m%02d-%s-vs-%s.mot", m->round, m->index + 1,
                     l->id, r->id);
        else
            snprintf(name, sizeof name, "matches/league-%05d-%s-vs-%s.mot", m->index + 1, l->id,
                     r->id);
        snprintf(path, sizeof path, "%s/%s", h->a->out, name);
        snprintf(title, sizeof title, "%s_vs_%s", l->id, r->id);
        tow_diag_list diag = {0};
        if (tow_mot_write(path, title, &m->result.trajectory, l->id, r->id, &diag) == 0) {
            m->mot_file = strdup(name);
        } else {
            tow_diag_print(&diag, stderr);
            h->failures++;
        }
        tow_diag_free(&diag);
    }
    tow_match_thin_trajectory(&m->result, PAGE_SAMPLE_S);
}

static int write_outputs(const args *a, const tow_bracket_report *rep, char **mots, int nmots)
{
    tow_diag_list diag = {0};
    char *text = tow_bracket_text(rep);
    char *html = tow_bracket_html(rep);
    char *json = tow_bracket_results_json(rep);
    int rc = 0;
    if (!text || !html || !json) {
        fprintf(stderr, "tow %s: out of memory writing the report\n", a->cmd);
        rc = -1;
    }
    prune_matches(a, mots, nmots);
    /* results.json last: it is the record of a finished run. */
    if (rc == 0 && (tow_bracket_write_atomic(a->out, "bracket.txt", text, strlen(text), &diag) ||
                    tow_bracket_write_atomic(a->out, "index.html", html, strlen(html), &diag) ||
                    tow_bracket_write_atomic(a->out, "results.json", json, strlen(json), &diag))) {
        tow_diag_print(&diag, stderr);
        rc = -1;
    }
    if (rc == 0)
        fputs(text, stdout);
    tow_diag_free(&diag);
    free(text);
    free(html);
    free(json);
    return rc;
}

/* ---- The commands ---- */

static int run(int argc, char **argv, int league)
{
    args a;
    int p = parse(argc, argv, &a);
    if (p != 0)
        return p > 0 ? 0 : 2;

    /* The rules: an unreadable rules file stops everything (never "no rules"). */
    char rules_path[PATH_MAX], house_path[PATH_MAX];
    if (a.rules)
        snprintf(rules_path, sizeof rules_path, "%s", a.rules);
    else if (tow_rules_find_data("rules.txt", rules_path, sizeof rules_path) != 0) {
        fprintf(stderr, "tow %s: cannot find the default rules; give --rules FILE\n", a.cmd);
        return 1;
    }
    tow_rules rules;
    memset(&rules, 0, sizeof rules);
    tow_diag_list diag = {0};
    if (tow_rules_read(rules_path, &rules, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        tow_diag_free(&diag);
        tow_rules_free(&rules);
        return 1;
    }
    tow_diag_free(&diag);

    struct stat st;
    if (stat(a.dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "tow %s: '%s' is not a folder of entries\n", a.cmd, a.dir);
        tow_rules_free(&rules);
        return 1;
    }
    if (prepare_out(&a) != 0) {
        tow_rules_free(&rules);
        return 1;
    }
    field f;
    memset(&f, 0, sizeof f);
    if (load_field(&a, &rules, &f) != 0) {
        free_field(&f);
        tow_rules_free(&rules);
        return 1;
    }
    tow_rules_free(&rules);
    fprintf(stderr, "tow %s: %d file%s, %d qualified, %d disqualified\n", a.cmd, f.file_count,
            f.file_count == 1 ? "" : "s", f.entry_count, f.disq_count);

    int rc = 0;
    long long pairs = (long long)f.entry_count * (f.entry_count - 1) / 2;
    int motion = a.motion;
    if (league && motion && pairs > LEAGUE_MOTION_MAX_MATCHES) {
        fprintf(stderr, "tow league: %lld matches: no motion files or curves (more than %d)\n",
                pairs, LEAGUE_MOTION_MAX_MATCHES);
        motion = 0;
    }
    hook_ctx h = {&a, f.entries, motion, 0};
    tow_bracket_run_options ro = {a.threads, motion, tow_match_play_fn, NULL,
                                  on_match, &h, progress};

    /* Seeding (the house muscle only for the qualifying pull). */
    tow_muscle house_model;
    memset(&house_model, 0, sizeof house_model);
    tow_bracket_entry house;
    memset(&house, 0, sizeof house);
    int have_house = 0;
    const char *house_shown = NULL;
    if (a.seeding.kind == TOW_BRACKET_SEEDING_PULL && f.entry_count > 0) {
        if (a.house)
            snprintf(house_path, sizeof house_path, "%s", a.house);
        else if (tow_rules_find_data("house.msl", house_path, sizeof house_path) != 0) {
            fprintf(stderr, "tow %s: cannot find the house muscle; give --house FILE or "
                            "--seeding name|random:SEED|list:FILE\n", a.cmd);
            free_field(&f);
            return 1;
        }
        if (cli_load_one_muscle(house_path, &house_model, &diag)) {
            tow_diag_print(&diag, stderr);
            fprintf(stderr, "tow %s: the house muscle '%s' must load with exactly one muscle\n",
                    a.cmd, house_path);
            tow_diag_free(&diag);
            free_field(&f);
            return 1;
        }
        tow_diag_free(&diag);
        have_house = 1;
        snprintf(house.id, sizeof house.id, "house");
        snprintf(house.file, sizeof house.file, "house.msl");
        snprintf(house.muscle_name, sizeof house.muscle_name, "%s", house_model.name);
        house.reference = 1;
        house.muscle = &house_model;
        house_shown = house_path;
    }
    int *order = calloc((size_t)f.entry_count + 1, sizeof *order);
    if (!order ||
        tow_bracket_seed(f.entries, f.entry_count, &a.seeding, have_house ? &house : NULL, &ro,
                         order, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        tow_diag_free(&diag);
        free(order);
        if (have_house)
            tow_muscle_free(&house_model);
        free_field(&f);
        return 1;
    }
    tow_diag_print(&diag, stderr);       /* list warnings, failed qualifying pulls */
    tow_diag_free(&diag);

    tow_bracket bracket;
    tow_league lg;
    memset(&bracket, 0, sizeof bracket);
    memset(&lg, 0, sizeof lg);
    bracket.champion = -1;
    int played;
    if (league)
        played = tow_league_run(&lg, f.entries, f.entry_count, &ro, LEAGUE_BATCH);
    else
        played = tow_bracket_init(&bracket, order, f.entry_count) ||
                 tow_bracket_run(&bracket, f.entries, &ro);
    if (played != 0) {
        fprintf(stderr, "tow %s: out of memory\n", a.cmd);
        rc = 1;
    }

    if (rc == 0) {
        int nm = league ? lg.match_count : bracket.match_count;
        tow_bracket_match *ms = league ? lg.matches : bracket.matches;
        char **mots = calloc((size_t)nm + 1, sizeof *mots);
        for (int i = 0; mots && i < nm; i++)
            mots[i] = ms[i].mot_file;
        tow_bracket_report rep = {league ? "league" : "tournament", f.entries, f.entry_count,
                                  f.disq, f.disq_count,
                                  tow_bracket_seeding_name(a.seeding.kind), rules_path,
                                  house_shown, league ? NULL : &bracket, league ? &lg : NULL,
                                  motion};
        if (!mots || write_outputs(&a, &rep, mots, nm) != 0)
            rc = 1;
        free(mots);
        if (h.failures > 0)
            rc = 1;
        if (rc == 0 && f.entry_count == 0) {
            fprintf(stderr, "tow %s: no qualified entries\n", a.cmd);
            rc = 1;
        }
        if (rc == 0)
            fprintf(stderr, "tow %s: wrote %s/results.json, bracket.txt, index.html%s\n", a.cmd,
                    a.out, motion ? ", matches/" : "");
    }
    tow_bracket_free(&bracket);
    tow_league_free(&lg);
    free(order);
    if (have_house)
        tow_muscle_free(&house_model);
    free_field(&f);
    return rc;
}

int cmd_tournament(int argc, char **argv)
{
    return run(argc, argv, 0);
}

int cmd_league(int argc, char **argv)
{
    return run(argc, argv, 1);
}
