/* cmd_design.c - `tow design`: search for a strong legal muscle (issue 6).
 *
 * The command line of the design stage (bracket/tow_design.h): load the
 * rules and the opponent field, run the search, write the answer as a
 * commented entry, check the written file as `tow check` would, and report
 * the margins, the search and a sensitivity table. The output file depends
 * only on the inputs, the seed and the budget (never on timing or --jobs),
 * so the same seed gives the same bytes; timings go to stdout only. */
#include "cli_util.h"
#include "tow_entry.h"
#include "commands.h"
#include "check_report.h"
#include "design_output.h"

#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static void usage(FILE *out)
{
    fputs("usage: tow design [options]\n\n"
          "Search the rules' design space (F0, l0, lsT, alpha0, vmax, tau_act, tau_deact and a\n"
          "K-pulse step excitation) for the muscle that pulls the block furthest toward its own\n"
          "side at t = 1 s against an opponent field: structured starts, NLopt ISRES (global),\n"
          "then NLopt COBYLA (local) from the best starts, then a polish. See docs/design.md.\n\n"
          "options:\n"
          "  --against PATH...  opponents: .msl files and folders of them (default: entries/\n"
          "                     and the house muscle); illegal ones are skipped with a warning\n"
          "  --objective O      worst (default: the smallest pull over the field), mean, or\n"
          "                     wins (matches won, the mean pull ordering equal counts)\n"
          "  --evals N          search budget in evaluations (default 2000; one evaluation\n"
          "                     plays every opponent once)\n"
          "  --seed S           random seed of the global stage (default 1): same seed, same file\n"
          "  --pulses K         excitation pulses (default 4; 1 to 8)\n"
          "  --start FILE.msl   also start from this muscle (repaired into the rules if needed)\n"
          "  --out FILE         the entry to write (default designed.msl)\n"
          "  --name NAME        its muscle name (default designed)\n"
          "  --rules FILE       rules file (default: the shipped constraints/rules.txt)\n"
          "  --jobs N           matches of one evaluation in parallel (default: all cores)\n"
          "  --json             print the report as JSON\n"
          "  --quiet            no progress line on stderr\n\n"
          "Exit status: 0 a legal design was written; 1 the search failed (or found\n"
          "nothing legal); 2 a wrong call or a file that cannot be used.\n",
          out);
}

static int parse(int argc, char **argv, design_args *a)
{
    memset(a, 0, sizeof *a);
    a->evals = 2000;
    a->seed = 1;
    a->pulses = TOW_DESIGN_PULSES_DEFAULT;
    a->out = "designed.msl";
    a->name = "designed";
    a->threads = tow_match_default_threads();
    a->objective = TOW_DESIGN_OBJ_WORST;
    static const struct option opts[] = {
        {"against", required_argument, NULL, 'A'},
        {"objective", required_argument, NULL, 'O'},
        {"evals", required_argument, NULL, 'e'},
        {"seed", required_argument, NULL, 's'},
        {"pulses", required_argument, NULL, 'p'},
        {"jobs", required_argument, NULL, 'j'},
        {"out", required_argument, NULL, 'o'},
        {"name", required_argument, NULL, 'n'},
        {"rules", required_argument, NULL, 'r'},
        {"start", required_argument, NULL, 'S'},
        {"json", no_argument, NULL, 'J'},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    int c, idx;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
        const char *v = optarg;
        long n;
        switch (c) {
        case 'h': usage(stdout); return 1;
        case 'J': a->json = 1; break;
        case 'q': a->quiet = 1; break;
        case 'A':
            /* --against PATH [PATH...]: the paths up to the next option. */
            for (;;) {
                if (a->against_count == DESIGN_AGAINST_MAX) {
                    fprintf(stderr, "tow design: at most %d --against paths\n", DESIGN_AGAINST_MAX);
                    return -1;
                }
                a->against[a->against_count++] = v;
                if (optind >= argc || argv[optind][0] == '-')
                    break;
                v = argv[optind++];
            }
            break;
        case 'O':
            if (tow_design_objective_parse(v, &a->objective) != 0) {
                fprintf(stderr, "tow design: --objective takes worst, mean or wins, found '%s'\n", v);
                return -1;
            }
            break;
        case 'e': case 's': case 'p': case 'j': {
            long lo = 1, hi = c == 'p' ? TOW_DESIGN_PULSES_MAX : c == 'j' ? 1024 : 100000000L;
            char opt[32];
            snprintf(opt, sizeof opt, "--%s", opts[idx].name);
            if (c == 's')
                lo = 0, hi = 2147483647L;
            if (cli_long("design", opt, v, lo, hi, &n))
                return -1;
            if (c == 'e') a->evals = n;
            else if (c == 's') a->seed = (unsigned long)n;
            else if (c == 'p') a->pulses = (int)n;
            else a->threads = (int)n;
            break;
        }
        case 'o': case 'n': case 'r': case 'S':
            if (!*v) {
                fprintf(stderr, "tow design: --%s needs a non-empty value\n", opts[idx].name);
                return -1;
            }
            if (c == 'o') a->out = v;
            else if (c == 'n') a->name = v;
            else if (c == 'r') a->rules = v;
            else a->start = v;
            break;
        default:
            cli_bad_option("design", c, argc, argv);
            return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "tow design: unexpected argument '%s' (see tow design --help)\n",
                argv[optind]);
        return -1;
    }
    /* The name becomes a keyword argument in the file: keep it one plain token. */
    for (const char *ch = a->name; *ch; ch++)
        if (!((*ch >= 'A' && *ch <= 'Z') || (*ch >= 'a' && *ch <= 'z') || (*ch >= '0' && *ch <= '9') ||
              *ch == '_' || *ch == '-' || *ch == '.')) {
            fprintf(stderr, "tow design: --name may hold only letters, digits, '_', '-' and '.'\n");
            return -1;
        }
    if (!strcmp(a->name, "defaultmuscle")) {
        fprintf(stderr, "tow design: --name defaultmuscle is SIMM's inherited-values muscle\n");
        return -1;
    }
    return 0;
}

/* ---- The opponent field ---- */

static void field_free(design_field *f)
{
    for (int i = 0; i < f->count; i++)
        tow_muscle_free(&f->models[i]);
    free(f->models);
    free(f->entries);
    memset(f, 0, sizeof *f);
}

static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    return a && b && stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

/* Add one built entry (its model moves into the field). */
static int field_push(design_field *f, tow_entry *en, const char *id, const char *house)
{
    if (f->count == f->cap) {
        int cap = f->cap ? 2 * f->cap : 16;
        tow_muscle *m = realloc(f->models, (size_t)cap * sizeof *m);
        if (m) f->models = m;
        tow_bracket_entry *e = realloc(f->entries, (size_t)cap * sizeof *e);
        if (e) f->entries = e;
        if (!m || !e) {
            fprintf(stderr, "tow design: out of memory\n");
            return -1;
        }
        f->cap = cap;
    }
    tow_entry_take_model(en, &f->models[f->count]);
    tow_bracket_entry *e = &f->entries[f->count];
    memset(e, 0, sizeof *e);
    const char *base = strrchr(en->path, '/');
    base = base ? base + 1 : en->path;
    snprintf(e->id, sizeof e->id, "%s", id);
    snprintf(e->file, sizeof e->file, "%s", base);
    snprintf(e->muscle_name, sizeof e->muscle_name, "%s", f->models[f->count].name);
    e->reference = same_file(en->path, house);  /* oriented as in a tournament's qualifying pull */
    e->qualifying_pull_m = NAN;
    f->count++;
    return 0;
}

/* An opponent is what a tournament would play: the entry pipeline's
 * verdict decides (an illegal opponent would be disqualified, so it is no
 * opponent), for a file (FILE or FILE:NAME) and for every file of a folder
 * (the tournament's scanner). */
static int field_add(design_field *f, const tow_rules *rules, const char *spec, const char *house)
{
    tow_entry_options opt = {rules};
    tow_entry en;
    if (tow_entry_load(spec, &opt, &en) != 0) {
        tow_entry_free(&en);
        fprintf(stderr, "tow design: out of memory\n");
        return -1;
    }
    int rc = 0;
    if (!en.report.valid) {
        fprintf(stderr, "tow design: warning: opponent %s skipped: it breaks the rules "
                        "(see tow check %s)\n", spec, spec);
    } else {
        char id[TOW_ENTRY_ID_MAX];
        const char *base = strrchr(en.path, '/');
        tow_entry_make_id(base ? base + 1 : en.path, id, sizeof id);
        rc = field_push(f, &en, id, house);
    }
    tow_entry_free(&en);
    return rc;
}

static int field_add_dir(design_field *f, const tow_rules *rules, const char *dir,
                         const char *house)
{
    tow_entry_options opt = {rules};
    tow_field fd;
    tow_diag_list diag = {0};
    if (tow_field_load(dir, &opt, NULL, NULL, &fd, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        tow_diag_free(&diag);
        return -1;
    }
    tow_diag_free(&diag);
    int rc = 0;
    for (int i = 0; i < fd.excluded_count; i++)
        fprintf(stderr, "tow design: warning: opponent %s/%s skipped: %s\n", dir,
                fd.excluded[i].file, fd.excluded[i].reason_count ? fd.excluded[i].reasons[0]
                                                                 : "it does not play");
    for (int i = 0; rc == 0 && i < fd.entrant_count; i++)
        rc = field_push(f, &fd.entrants[i].entry, fd.entrants[i].id, house);
    tow_field_free(&fd);
    return rc;
}

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static int load_field(const design_args *a, const tow_rules *rules, design_field *f)
{
    char house[PATH_MAX] = "";
    int have_house = tow_rules_find_data("house.msl", house, sizeof house) == 0;
    if (a->against_count == 0) {
        /* Default: the class's entries (here, or beside the shipped rules) and the house. */
        char dir[PATH_MAX + 16] = "entries";
        char rules_path[PATH_MAX];
        if (!is_dir(dir) && tow_rules_find_data("rules.txt", rules_path, sizeof rules_path) == 0) {
            char *slash = strrchr(rules_path, '/');
            if (slash)
                *slash = '\0';
            snprintf(dir, sizeof dir, "%s/../entries", slash ? rules_path : ".");
        }
        if (is_dir(dir) && field_add_dir(f, rules, dir, house) != 0)
            return -1;
        if (have_house && field_add(f, rules, house, house) != 0)
            return -1;
    } else {
        for (int i = 0; i < a->against_count; i++) {
            int rc = is_dir(a->against[i]) ? field_add_dir(f, rules, a->against[i], house)
                                           : field_add(f, rules, a->against[i], house);
            if (rc)
                return -1;
        }
    }
    if (f->count == 0) {
        fprintf(stderr, "tow design: no legal opponent to design against (give --against)\n");
        return -1;
    }
    char (*ids)[TOW_BRACKET_ID_MAX] = malloc((size_t)f->count * sizeof *ids);
    if (!ids)
        return -1;
    for (int i = 0; i < f->count; i++) {
        memcpy(ids[i], f->entries[i].id, sizeof ids[i]);
        f->entries[i].muscle = &f->models[i];    /* the array no longer moves */
    }
    tow_entry_unique_ids(ids, f->count);
    for (int i = 0; i < f->count; i++)
        memcpy(f->entries[i].id, ids[i], sizeof ids[i]);
    free(ids);
    return 0;
}

/* ---- Progress ---- */

typedef struct {
    int tty;                    /* stderr is a terminal: one line rewritten in place */
    double last_s;              /* when the line was last written (monotonic), s */
    long last_tenth;            /* last tenth of the budget reported (not a terminal) */
    const char *last_stage;     /* stage of the last line */
} progress_state;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void on_progress(const tow_design_progress *p, void *ctx)
{
    progress_state *ps = ctx;
    double t = now_s();
    long tenth = p->budget > 0 ? 10 * p->evals / p->budget : 0;
    int stage_changed = ps->last_stage != p->stage;
    if (ps->tty ? !(stage_changed || t - ps->last_s >= 0.2) : !(stage_changed || tenth != ps->last_tenth))
        return;
    ps->last_s = t;
    ps->last_tenth = tenth;
    ps->last_stage = p->stage;
    fprintf(stderr, "%sdesign: %5ld/%ld evaluations  %-22.22s %-26.26s best %+.6f%s",
            ps->tty ? "\r" : "", p->evals, p->budget, p->stage, p->start ? p->start : "",
            p->best_objective, ps->tty ? "" : "\n");
    fflush(stderr);
}


/* A --start file as a design point (architecture and step excitation). */
static int load_start(const design_args *a, const tow_design_space *sp, tow_design_point *p)
{
    tow_diag_list diag = {0};
    tow_muscle start;
    int rc = tow_entry_load_one(a->start, &start, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    if (rc) {
        fprintf(stderr, "tow design: --start %s must load as exactly one muscle\n", a->start);
        return -1;
    }
    char why[256];
    int clamped = tow_design_point_from_model(sp, &start, p, why, sizeof why);
    tow_muscle_free(&start);
    if (clamped < 0) {
        fprintf(stderr, "tow design: --start %s: %s\n", a->start, why);
        return -1;
    }
    if (clamped > 0)
        fprintf(stderr, "tow design: warning: --start %s: %d variable%s moved into the rules' "
                        "ranges\n", a->start, clamped, clamped == 1 ? "" : "s");
    return 0;
}

int cmd_design(int argc, char **argv)
{
    design_args a;
    int rc = parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    tow_rules rules;
    if (tow_cli_load_rules("tow design", a.rules, &rules) != 0)
        return 2;
    int status = 2;
    design_field field = {0};
    tow_design_result res;
    memset(&res, 0, sizeof res);
    tow_design_sensitivity rows[TOW_DESIGN_VARS_MAX];
    char *text = NULL, *comment = NULL;
    tow_diag_list diag = {0};
    tow_design_space space;
    if (tow_design_space_init(&space, &rules, a.pulses, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        goto out;
    }
    if (load_field(&a, &rules, &field) != 0)
        goto out;
    tow_design_point start;
    if (a.start && load_start(&a, &space, &start) != 0)
        goto out;

    tow_design_problem pb = {&space, field.entries, field.count, a.objective, a.threads, a.name};
    tow_design_options opt;
    tow_design_options_default(&opt);
    opt.evals = a.evals;
    opt.seed = a.seed;
    opt.start = a.start ? &start : NULL;
    progress_state ps = {isatty(fileno(stderr)), 0.0, -1, NULL};
    if (!a.quiet) {
        opt.progress = on_progress;
        opt.progress_ctx = &ps;
    }
    double t0 = now_s();
    int run = tow_design_run(&pb, &opt, &res, &diag);
    double search_s = now_s() - t0;
    if (!a.quiet && ps.tty)
        fputc('\n', stderr);
    tow_diag_print(&diag, stderr);
    if (run != 0) {
        status = 1;
        goto out;
    }
    long sens_evals = tow_design_sensitivity_table(&pb, &res.best, res.best_eval.objective, rows);
    if (sens_evals < 0) {
        fprintf(stderr, "tow design: out of memory\n");
        goto out;
    }

    design_report rep = {&a, &rules, &space, &field, &res, rows, search_s, sens_evals, NULL};
    comment = design_comment(&rep);
    text = comment ? tow_design_msl_text(&res.best, a.name, comment) : NULL;
    if (!text) {
        fprintf(stderr, "tow design: out of memory\n");
        goto out;
    }
    /* Never destroy a user's file: an existing --out is kept as FILE.~N~. */
    char kept[4400] = "";
    if (tow_write_file(a.out, text, strlen(text), TOW_REPLACE_BACKUP, kept, sizeof kept, NULL,
                       &diag) != 0) {
        tow_diag_print(&diag, stderr);
        goto out;
    }
    if (kept[0])
        fprintf(stderr, "tow design: the previous %s is kept as %s\n", a.out, kept);
    /* The written file, judged exactly as `tow check` judges it. */
    tow_entry chk;
    tow_entry_options judge = {&rules};
    if (tow_entry_load(a.out, &judge, &chk) != 0 || !chk.report.valid) {
        fprintf(stderr, "tow design: internal error: the written entry %s does not pass the "
                        "check (see tow check %s)\n", a.out, a.out);
        tow_entry_free(&chk);
        status = 1;
        goto out;
    }
    rep.check = &chk.report;
    if (a.json)
        design_print_json(&rep, stdout);
    else
        design_print_text(&rep, stdout);
    tow_entry_free(&chk);
    status = 0;
out:
    free(text);
    free(comment);
    tow_design_result_free(&res);
    field_free(&field);
    tow_diag_free(&diag);
    tow_rules_free(&rules);
    return status;
}
