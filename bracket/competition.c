/* competition.c - a tournament or a league over a folder: the field, the
 * house muscle, the seeds and every match (tow_bracket.h).
 *
 * Moved here from cli/cmd_tournament.c so that `tow serve` plays the very
 * competition `tow tournament` plays; the output folder is the report
 * stage's (report/publish.c). */
#include "tow_bracket.h"
#include "tow_util.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define LEAGUE_BATCH 4096           /* matches per parallel batch of a league */

void tow_competition_say(const tow_competition_options *opt, const char *fmt, ...)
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
    /* names of files and muscles in it are the entrants': cleaned */
    tow_print_line(opt->log, "%s: %s", opt->prog ? opt->prog : "tow", line);
}

void tow_competition_say_diag(const tow_competition_options *opt, const tow_diag_list *diag)
{
    if (opt->log && tow_parallel_is_root())
        tow_diag_print(diag, opt->log);
}

#define say tow_competition_say
#define say_diag tow_competition_say_diag

/* ---- Entrants ---- */

static void field_progress(const char *file, int index, int count, int plays, void *ctx)
{
    const tow_competition_options *opt = ctx;
    if (!plays)
        say(opt, "'%s' does not play", file);
    if (count >= 100 && ((index + 1) % (count / 10) == 0 || index + 1 == count))
        say(opt, "checked %d of %d files", index + 1, count);
}

static int load_field(const tow_competition_options *opt, tow_competition *c)
{
    tow_entry_options eo = {.rules = opt->rules};
    tow_diag_list diag = {0};
    if (tow_field_load(opt->entries_dir, &eo, field_progress, (void *)opt, &c->field,
                       &diag) != 0) {
        say_diag(opt, &diag);
        tow_diag_free(&diag);
        return -1;
    }
    tow_diag_free(&diag);
    int n = c->field.entrant_count;
    c->entries = calloc((size_t)n + 1, sizeof *c->entries);
    if (!c->entries) {
        say(opt, "out of memory");
        return -1;
    }
    for (int k = 0; k < n; k++)
        tow_bracket_entry_init(&c->entries[k], c->field.entrants[k].id,
                               &c->field.entrants[k].entry);
    c->n = n;
    return 0;
}

int tow_competition_load(const tow_competition_options *opt, tow_competition *c)
{
    memset(c, 0, sizeof *c);
    c->bracket.champion = -1;
    c->winner = -1;
    struct stat st;
    if (stat(opt->entries_dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        say(opt, "'%s' is not a folder of entries", opt->entries_dir);
        return -1;
    }
    if (load_field(opt, c) != 0)
        return -1;
    int n = c->n;
    say(opt, "%d file%s, %d play, %d do%s not", c->field.file_count,
        c->field.file_count == 1 ? "" : "s", n, c->field.excluded_count,
        c->field.excluded_count == 1 ? "es" : "");
    /* Names that look alike (the same TR39 skeleton) are noted, in the
     * log and in bracket.txt: they play, the instructor checks who is who. */
    if (tow_field_lookalikes(&c->field, &c->notes) < 0)
        say(opt, "note: the names could not be compared for look-alikes (ICU failed)");
    for (int i = 0; i < c->notes.count; i++)
        say(opt, "note: %s", c->notes.items[i].message);
    long long pairs = (long long)n * (n - 1) / 2;
    c->motion = opt->motion;
    if (opt->league && c->motion && pairs > TOW_LEAGUE_MOTION_MAX_MATCHES) {
        say(opt, "%lld matches: no motion files or curves (more than %d)", pairs,
            TOW_LEAGUE_MOTION_MAX_MATCHES);
        c->motion = 0;
    }
    for (int size = 1; !opt->league && size < n; size *= 2)
        c->rounds++;
    return 0;
}

/* ---- Seeding's house muscle ---- */

void tow_bracket_entry_init(tow_bracket_entry *e, const char *id, const tow_entry *en)
{
    const char *slash = strrchr(en->path, '/');
    tow_match_entrant(e, id, slash ? slash + 1 : en->path, &en->model, en->sha256);
}

int tow_house_load(const char *given, char *path, size_t path_size, tow_muscle *model,
                   tow_bracket_entry *entry, tow_diag_list *diag)
{
    if (given)
        snprintf(path, path_size, "%s", given);
    else if (tow_rules_find_data("house.msl", path, path_size) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "cannot find the house muscle "
                     "(constraints/house.msl beside the program, or $TOW_DATA_DIR/house.msl); "
                     "give --house FILE");
        return -1;
    }
    if (tow_entry_load_one(path, model, diag) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "the house muscle must load with exactly "
                     "one muscle");
        return -1;
    }
    tow_match_entrant(entry, "house", "house.msl", model, NULL);
    entry->reference = 1;
    return 0;
}

/* Load the house muscle (only pull seeding needs one) into c. 1 when loaded,
 * 0 when not needed, -1 on error (logged). */
static int load_house(const tow_competition_options *opt, tow_competition *c)
{
    if (opt->seeding.kind != TOW_BRACKET_SEEDING_PULL || c->n == 0)
        return 0;
    tow_diag_list diag = {0};
    int rc = tow_house_load(opt->house_path, c->house_path, sizeof c->house_path,
                            &c->house_model, &c->house, &diag);
    say_diag(opt, &diag);
    tow_diag_free(&diag);
    if (rc != 0) {
        say(opt, "pull seeding needs the house muscle (or seed with --seeding "
                 "name|random:SEED|list:FILE)");
        return -1;
    }
    return 1;
}

/* ---- The play ---- */

int tow_competition_play(const tow_competition_options *opt, tow_competition *c,
                         tow_bracket_match_hook on_match, tow_bracket_progress progress,
                         void *hook_ctx)
{
    int n = c->n;
    tow_bracket_run_options ro = {.threads = opt->threads > 0 ? opt->threads : 1,
                                  .with_trajectory = c->motion, .play = tow_match_play_fn,
                                  .play_ctx = NULL, .on_match = on_match,
                                  .hook_ctx = hook_ctx, .progress = progress};
    int have_house = load_house(opt, c);
    if (have_house < 0)
        return -1;
    c->have_house = have_house;

    /* The lots among equal pulls: the instructor's draw seed, or one derived
     * from the inputs (the same inputs draw the same lots). */
    tow_bracket_seeding seeding = opt->seeding;
    if (seeding.kind == TOW_BRACKET_SEEDING_PULL) {
        char rules_sha[TOW_SHA256_HEX_SIZE] = "", house_sha[TOW_SHA256_HEX_SIZE] = "";
        if (!opt->draw_seed_given) {
            if (opt->rules && opt->rules->path &&
                tow_sha256_file(opt->rules->path, 1L << 24, rules_sha) != 0)
                rules_sha[0] = '\0';
            if (c->have_house && tow_sha256_file(c->house_path, 1L << 24, house_sha) != 0)
                house_sha[0] = '\0';
        }
        c->have_draw = 1;
        c->draw_seed_given = opt->draw_seed_given;
        c->draw_seed = opt->draw_seed_given
                           ? opt->draw_seed
                           : tow_bracket_draw_seed(c->entries, n, rules_sha, house_sha);
        seeding.draw_seed = c->draw_seed;
    }
    tow_diag_list diag = {0};
    int rc = 0;
    c->order = calloc((size_t)n + 1, sizeof *c->order);
    if (!c->order || tow_bracket_seed(c->entries, n, &seeding,
                                      c->have_house ? &c->house : NULL, &ro, c->order,
                                      &diag) != 0) {
        if (!c->order)
            say(opt, "out of memory");
        rc = -1;
    }
    say_diag(opt, &diag);       /* list warnings, failed qualifying pulls */
    tow_diag_free(&diag);
    if (rc != 0)
        return -1;

    int played = opt->league ? tow_league_run(&c->league, c->entries, n, &ro, LEAGUE_BATCH)
                             : tow_bracket_init(&c->bracket, c->order, n) ||
                                   tow_bracket_run(&c->bracket, c->entries, &ro);
    if (played != 0) {
        say(opt, "out of memory");
        return -1;
    }
    c->winner = opt->league ? (n > 0 && c->league.standings ? c->league.standings[0].entry : -1)
                            : c->bracket.champion;
    if (c->winner >= n)
        c->winner = -1;
    return 0;
}

void tow_competition_free(tow_competition *c)
{
    tow_bracket_free(&c->bracket);
    tow_league_free(&c->league);
    free(c->order);
    if (c->have_house)
        tow_muscle_free(&c->house_model);
    tow_field_free(&c->field);
    free(c->entries);
    tow_diag_free(&c->notes);
    memset(c, 0, sizeof *c);
}
