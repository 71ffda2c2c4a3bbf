/* cmd_tournament.c - `tow tournament DIR` and `tow league DIR`.
 *
 * The instructor's commands: the field of DIR (entry/: the scanner and the
 * entry pipeline, so the entrants are exactly what `tow check DIR` calls
 * legal), seeding, the competition (bracket/), and the output folder:
 * results.json, bracket.txt (also printed), matches/ *.mot and index.html.
 * Every file is written atomically inside --out (util's output folder: no
 * symlink followed, motion files first and results.json last), and a run
 * removes only files an earlier run made (the folder's manifest). */
#include "check_report.h"
#include "cli_util.h"
#include "commands.h"
#include "tow_bracket.h"
#include "tow_report.h"
#include "tow_entry.h"
#include "tow_rules.h"

#include <errno.h>
#include <getopt.h>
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
            "                     matches/*.mot, entries/*.msl, index.html; it must not be\n"
            "                     DIR. A file there that tow did not write is kept as NAME.~N~\n"
            "  --rules FILE       rules file (default: the shipped constraints/rules.txt)\n"
            "  --seeding HOW      pull (default: qualifying pull against the house muscle),\n"
            "                     random:SEED, list:FILE (ids or file names, best first), name\n"
            "  --house FILE       house muscle for the qualifying pull (default: the shipped\n"
            "                     constraints/house.msl)\n"
            "  --jobs N           matches played in parallel (default: all cores); results\n"
            "                     are identical whatever N\n"
            "  --no-motion        no matches/*.mot and no curves in the page (faster)\n"
            "Matches run under tournament conditions: passive force off.\n"
            "Progress goes to stderr; the text %s and the champion to stdout.\n"
            "Exit status: 0 written and someone won, 1 nothing qualified or a file could\n"
            "not be read or written, 2 wrong call. See docs/tournament.md, docs/report.md.\n",
            cmd,
            league ? "Every entry against every other (SPEC 5 matches): standings by points\n"
                     "(1 win, 0.5 tie, 0 loss), head-to-head, then total margin."
                   : "Single-elimination tournament (SPEC 5): standard seeding order, byes to\n"
                     "the top seeds, one-second matches decided by the block's side at t = 1 s.",
            league ? "league" : "tournament", league ? "table" : "bracket");
}

static int parse(int argc, char **argv, args *a)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, 'o'},
        {"rules", required_argument, NULL, 'r'},
        {"house", required_argument, NULL, 'H'},
        {"seeding", required_argument, NULL, 's'},
        {"jobs", required_argument, NULL, 'j'},
        {"no-motion", no_argument, NULL, 'n'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(a, 0, sizeof *a);
    a->cmd = argv[0];
    a->out = "out";
    a->threads = tow_match_default_threads();
    a->motion = 1;
    a->seeding.kind = TOW_BRACKET_SEEDING_PULL;
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        const char *v = optarg;
        char err[256];
        long n;
        switch (c) {
        case 'h': usage(stdout, a->cmd); return 1;
        case 'n': a->motion = 0; break;
        case 'o': case 'r': case 'H':
            if (!*v) {
                fprintf(stderr, "tow %s: %s needs a non-empty value\n", a->cmd,
                        c == 'o' ? "--out" : c == 'r' ? "--rules" : "--house");
                return -1;
            }
            if (c == 'o') a->out = v;
            else if (c == 'r') a->rules = v;
            else a->house = v;
            break;
        case 's':
            if (tow_bracket_seeding_parse(v, &a->seeding, err, sizeof err) != 0) {
                fprintf(stderr, "tow %s: %s\n", a->cmd, err);
                return -1;
            }
            break;
        case 'j':
            if (cli_long(a->cmd, "--jobs", v, 1, 1024, &n))
                return -1;
            a->threads = (int)n;
            break;
        default:
            cli_bad_option(a->cmd, c, argc, argv);
            return -1;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (!a->dir) {
            a->dir = argv[i];
        } else {
            fprintf(stderr, "tow %s: one entries folder expected, got '%s' too\n", a->cmd,
                    argv[i]);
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
    tow_field field;                /* the folder's entrants and the files that do not play */
    tow_bracket_entry *entries;     /* one per entrant, models shared from field (owned) */
} field;

static void field_progress(const char *file, int index, int count, int plays, void *ctx)
{
    const args *a = ctx;
    if (!plays)
        fprintf(stderr, "tow %s: %s does not play\n", a->cmd, file);
    if (count >= 100 && ((index + 1) % (count / 10) == 0 || index + 1 == count))
        fprintf(stderr, "tow %s: checked %d of %d files\n", a->cmd, index + 1, count);
}

static int load_field(const args *a, const tow_rules *rules, field *f)
{
    tow_entry_options opt = {rules};
    tow_diag_list diag = {0};
    if (tow_field_load(a->dir, &opt, field_progress, (void *)a, &f->field, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        tow_diag_free(&diag);
        return -1;
    }
    tow_diag_free(&diag);
    int n = f->field.entrant_count;
    f->entries = calloc((size_t)n + 1, sizeof *f->entries);
    if (!f->entries) {
        fprintf(stderr, "tow %s: out of memory\n", a->cmd);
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
static tow_outdir *prepare_out(const args *a, int motion, tow_outdir **matches)
{
    tow_diag_list diag = {0};
    *matches = NULL;
    struct stat so, sd;
    if (stat(a->out, &so) == 0 && stat(a->dir, &sd) == 0 && so.st_dev == sd.st_dev &&
        so.st_ino == sd.st_ino) {
        fprintf(stderr, "tow %s: --out '%s' is the entries folder; choose another folder\n",
                a->cmd, a->out);
        return NULL;
    }
    tow_outdir *out = tow_outdir_open(a->out, 1, &diag);
    if (out && motion && !(*matches = tow_outdir_sub(out, "matches", &diag))) {
        tow_outdir_close(out);
        out = NULL;
    }
    if (!out)
        tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    return out;
}

/* The main thread's per-match work: a progress line, the .mot, then a thin
 * copy of the trajectory for the page. */
typedef struct {
    const args *a;
    const tow_bracket_entry *entries;
    tow_outdir *matches;            /* where .mot files go; NULL: none are written */
    int failures;                   /* motion files that could not be written */
    int rounds;                     /* rounds of the bracket, for the match names (0: league) */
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
    char label[64], mm[32];
    if (m->round > 0)
        fprintf(stderr, "tow %s:   %s: %s beats %s, x(1) = %s mm%s%s\n", h->a->cmd,
                tow_report_match_label(m->round, m->index, h->rounds, label, sizeof label),
                h->entries[m->winner].id, m->winner == m->left ? r->id : l->id,
                tow_report_mm(m->result.x1_m, mm, sizeof mm),
                m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE ? ", tie-break " : "",
                m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE
                    ? tow_match_tiebreak_name(m->result.tiebreak) : "");
    if (!m->result.ok)
        fprintf(stderr, "tow %s:   %s vs %s: simulation failed (%s); decided by the failure rule\n",
                h->a->cmd, l->id, r->id, m->result.failure ? m->result.failure : "?");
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
        tow_diag_print(&diag, stderr);
        free(text);
        tow_diag_free(&diag);
    }
    tow_match_thin_trajectory(&m->result, PAGE_SAMPLE_S);
}

/* What the report says about where its results come from: the command
 * (without --jobs, which changes no result, so results.json stays the same
 * whatever it is), the rules and house files' SHA-256, and the entrants'
 * verdicts for the entry reports. The strings live in static buffers: one
 * report per run. */
static void report_provenance(const char *command, const tow_rules *rules, const field *f,
                              const tow_bracket_entry *house, tow_report *rep)
{
    static char rules_sha[TOW_SHA256_HEX_SIZE], house_sha[TOW_SHA256_HEX_SIZE];
    rep->command_line = command;
    if (rules->path && tow_sha256_file(rules->path, 1L << 24, rules_sha) == 0)
        rep->rules_sha256 = rules_sha;
    if (rep->house && tow_sha256_file(rep->house, 1L << 24, house_sha) == 0)
        rep->house_sha256 = house_sha;
    rep->field = &f->field;
    rep->rule_set = rules;
    rep->house_entry = house;
    rep->entry_link_dir = "entries";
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

static int write_outputs(const args *a, tow_outdir *out, const tow_report *rep, const field *f)
{
    tow_diag_list diag = {0};
    char *text = tow_report_text(rep);
    char *html = tow_report_html(rep);
    char *json = tow_report_results_json(rep);
    int rc = 0;
    if (!text || !html || !json) {
        fprintf(stderr, "tow %s: out of memory writing the report\n", a->cmd);
        rc = -1;
    }
    /* results.json last: it is the record of a finished run. Then the
     * manifest, which also removes what an earlier run made and this one
     * did not make again. */
    if (rc == 0 && (write_entry_copies(out, f, &diag) ||
                    tow_outdir_write(out, "bracket.txt", text, strlen(text), &diag) ||
                    tow_outdir_write(out, "index.html", html, strlen(html), &diag) ||
                    tow_outdir_write(out, "results.json", json, strlen(json), &diag) ||
                    tow_outdir_finish(out, &diag)))
        rc = -1;
    tow_diag_print(&diag, stderr);      /* errors, and files of the user's kept as backups */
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
    static char command[4096];  /* as typed: before getopt reorders argv */
    cli_command_line(command, sizeof command, argc, argv, "--jobs");
    int p = parse(argc, argv, &a);
    if (p != 0)
        return p > 0 ? 0 : 2;
    char prog[64];
    snprintf(prog, sizeof prog, "tow %s", a.cmd);

    /* The rules: an unreadable rules file stops everything (never "no rules"). */
    tow_rules rules;
    if (tow_cli_load_rules(prog, a.rules, &rules) != 0) {
        tow_rules_free(&rules);
        return 1;
    }
    struct stat st;
    if (stat(a.dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "%s: '%s' is not a folder of entries\n", prog, a.dir);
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
    int n = f.field.entrant_count;
    fprintf(stderr, "%s: %d file%s, %d play, %d do%s not\n", prog, f.field.file_count,
            f.field.file_count == 1 ? "" : "s", n, f.field.excluded_count,
            f.field.excluded_count == 1 ? "es" : "");

    long long pairs = (long long)n * (n - 1) / 2;
    int motion = a.motion;
    if (league && motion && pairs > LEAGUE_MOTION_MAX_MATCHES) {
        fprintf(stderr, "tow league: %lld matches: no motion files or curves (more than %d)\n",
                pairs, LEAGUE_MOTION_MAX_MATCHES);
        motion = 0;
    }
    tow_outdir *matches = NULL;
    tow_outdir *out = prepare_out(&a, motion, &matches);
    if (!out) {
        free_field(&f);
        tow_rules_free(&rules);
        return 1;
    }
    hook_ctx h = {&a, f.entries, matches, 0, 0};
    for (int size = 1; !league && size < n; size *= 2)
        h.rounds++;
    tow_bracket_run_options ro = {a.threads, motion, tow_match_play_fn, NULL,
                                  on_match, &h, progress};

    /* Seeding (the house muscle only for the qualifying pull). */
    tow_muscle house_model;
    memset(&house_model, 0, sizeof house_model);
    tow_bracket_entry house;
    memset(&house, 0, sizeof house);
    int have_house = 0, rc = 0;
    char house_path[PATH_MAX] = "";
    tow_diag_list diag = {0};
    if (a.seeding.kind == TOW_BRACKET_SEEDING_PULL && n > 0) {
        if (a.house)
            snprintf(house_path, sizeof house_path, "%s", a.house);
        else if (tow_rules_find_data("house.msl", house_path, sizeof house_path) != 0) {
            fprintf(stderr, "%s: cannot find the house muscle; give --house FILE or "
                            "--seeding name|random:SEED|list:FILE\n", prog);
            rc = 1;
        }
        if (rc == 0 && tow_entry_load_one(house_path, &house_model, &diag) != 0) {
            tow_diag_print(&diag, stderr);
            fprintf(stderr, "%s: the house muscle '%s' must load with exactly one muscle\n",
                    prog, house_path);
            rc = 1;
        }
        tow_diag_free(&diag);
        if (rc == 0) {
            have_house = 1;
            snprintf(house.id, sizeof house.id, "house");
            snprintf(house.file, sizeof house.file, "house.msl");
            snprintf(house.muscle_name, sizeof house.muscle_name, "%s", house_model.name);
            house.reference = 1;
            house.muscle = &house_model;
        }
    }
    int *order = calloc((size_t)n + 1, sizeof *order);
    if (rc == 0 && (!order || tow_bracket_seed(f.entries, n, &a.seeding,
                                               have_house ? &house : NULL, &ro, order,
                                               &diag) != 0)) {
        if (!order)
            fprintf(stderr, "%s: out of memory\n", prog);
        rc = 1;
    }
    tow_diag_print(&diag, stderr);       /* list warnings, failed qualifying pulls */
    tow_diag_free(&diag);

    tow_bracket bracket;
    tow_league lg;
    memset(&bracket, 0, sizeof bracket);
    memset(&lg, 0, sizeof lg);
    bracket.champion = -1;
    if (rc == 0) {
        int played = league ? tow_league_run(&lg, f.entries, n, &ro, LEAGUE_BATCH)
                            : tow_bracket_init(&bracket, order, n) ||
                                  tow_bracket_run(&bracket, f.entries, &ro);
        if (played != 0) {
            fprintf(stderr, "%s: out of memory\n", prog);
            rc = 1;
        }
    }
    if (rc == 0) {
        char date[32];
        tow_report rep = {.kind = league ? "league" : "tournament", .entries = f.entries,
                          .entry_count = n, .disq = f.field.excluded,
                          .disq_count = f.field.excluded_count,
                          .seeding = tow_bracket_seeding_name(a.seeding.kind),
                          .rules = rules.path, .house = have_house ? house_path : NULL,
                          .bracket = league ? NULL : &bracket, .league = league ? &lg : NULL,
                          .motion = motion, .date_utc = tow_report_date_utc(date, sizeof date)};
        report_provenance(command, &rules, &f, have_house ? &house : NULL, &rep);
        if (write_outputs(&a, out, &rep, &f) != 0 || h.failures > 0)
            rc = 1;
        if (rc == 0 && n == 0) {
            fprintf(stderr, "%s: no qualified entries\n", prog);
            rc = 1;
        }
        if (rc == 0)
            fprintf(stderr, "%s: wrote %s/results.json, bracket.txt, index.html%s\n", prog,
                    a.out, motion ? ", matches/" : "");
    }
    tow_bracket_free(&bracket);
    tow_league_free(&lg);
    free(order);
    if (have_house)
        tow_muscle_free(&house_model);
    tow_outdir_close(out);
    free_field(&f);
    tow_rules_free(&rules);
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
