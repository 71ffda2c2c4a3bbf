/* tow_bracket.h - the competition formats: seeding, single elimination,
 * the league, and a whole competition over a folder (SPEC section 5).
 *
 * Orchestration only: who meets whom, in which order, and who wins. Every
 * match is played through the match seam (match/, tow_match.h); the report
 * stage (report/, tow_report.h) only reads the results held here.
 *   seeding.c      seed order: qualifying pull against the house muscle, random, list, name
 *   bracket.c      single elimination: standard seeding order, byes, rounds, champion
 *   league.c       every pair, standings, margin matrix
 *   competition.c  a folder of entries -> field, seeds, bracket or league */
#ifndef TOW_BRACKET_H
#define TOW_BRACKET_H

#include <stdint.h>
#include <stdio.h>

#include "tow_match.h"
#include "tow_rules.h"


/* ---- A played match placed in a competition ---- */

typedef struct {
    int round;                       /* 1-based round (tournament); 0 in a league or qualifying */
    int index;                       /* 0-based match number within its round (or the league) */
    int left;                        /* entry index of muscle 1 */
    int right;                       /* entry index of muscle 2 */
    int winner;                      /* entry index of the winner */
    char *mot_file;                  /* motion file relative to the output folder, NULL if none (owned) */
    tow_match_result result;         /* the match itself */
} tow_bracket_match;

/* Called on the main thread after each batch, for every match in order
 * (e.g. to write its .mot and thin its trajectory). May be NULL. */
typedef void (*tow_bracket_match_hook)(tow_bracket_match *m, void *ctx);

/* Called on the main thread to report progress ("round 2: 4 matches"). May be NULL. */
typedef void (*tow_bracket_progress)(const char *message, void *ctx);

typedef struct {
    int threads;                     /* worker threads (>= 1) */
    int with_trajectory;             /* 1: keep samples for .mot files and the page */
    tow_match_fn play;               /* how to play a match (tow_match_play_fn normally) */
    void *play_ctx;                  /* its context */
    tow_bracket_match_hook on_match; /* after each batch, per match, in order */
    void *hook_ctx;                  /* its context (also passed to progress) */
    tow_bracket_progress progress;   /* progress lines */
} tow_bracket_run_options;

/* ---- Entries of a competition (competition.c) ---- */

/* e as the entrant `id` whose verdict and built model are en (the model is
 * shared, not copied): tow_match_entrant with the path's last part as the
 * file name, the built model and the SHA-256 of its bytes. */
void tow_bracket_entry_init(tow_bracket_entry *e, const char *id, const tow_entry *en);

/* ---- Seeding (seeding.c) ---- */

typedef enum {
    TOW_BRACKET_SEEDING_PULL = 0,    /* qualifying pull against the house muscle (default) */
    TOW_BRACKET_SEEDING_RANDOM,      /* random:SEED, splitmix64 + Fisher-Yates over name order */
    TOW_BRACKET_SEEDING_LIST,        /* list:FILE, one entry id or file name per line */
    TOW_BRACKET_SEEDING_NAME         /* by entry id, byte order */
} tow_bracket_seeding_kind;

typedef struct {
    tow_bracket_seeding_kind kind;   /* method */
    uint64_t random_seed;            /* SEED of random:SEED */
    char list_path[4096];            /* FILE of list:FILE */
    uint64_t draw_seed;              /* pull: the draw seed of the lots among equal pulls
                                        (tow_competition_play fills it in) */
} tow_bracket_seeding;

/* Qualifying pulls within this of each other are equal (SPEC 5), m; equal
 * pulls are ordered by lot. */
#define TOW_BRACKET_PULL_EQUAL_M   1e-6

/* Parse "pull", "random:SEED", "list:FILE" or "name". 0, or -1 with a message in err. */
int tow_bracket_seeding_parse(const char *arg, tow_bracket_seeding *out, char *err, size_t err_size);

/* Parse a draw seed (--draw-seed N): a non-negative integer below 2^64, in
 * decimal, 0x hex or 0 octal, nothing before or after it (no sign, no
 * space). 0, or -1 (*out untouched). */
int tow_bracket_draw_seed_parse(const char *text, uint64_t *out);

/* "pull", "random", "list", "name". */
const char *tow_bracket_seeding_name(tow_bracket_seeding_kind k);

/* splitmix64 (Steele, Lea & Flood 2014; Vigna's constants): advance *state, return the next value. */
uint64_t tow_bracket_splitmix64(uint64_t *state);

/* Seed entries[0..n) (given in name order): sets entries[i].seed (1..n) and,
 * for pull seeding, qualifying_pull_m, its bound and the lot fields (house
 * must then be non-NULL). Pull seeding (SPEC 5):
 *  - each entry pulls against the house muscle (run->play); a pull whose
 *    order against another's is not certain within their bounds (equal
 *    within TOW_BRACKET_PULL_EQUAL_M, or farther apart than that) is
 *    replayed at the match's certification tolerances (tow_match_play_replayed,
 *    the real match whatever run->play is; a synthetic play with bounds 0
 *    needs none). Entries that build to the same physics pull exactly the same;
 *  - equal pulls form groups: a chain of pulls each within the band of the
 *    next is one group (equality must be an equivalence); failed pulls rank
 *    last, as one group;
 *  - each group of two or more is ordered by lot: Fisher-Yates driven by
 *    splitmix64 from how->draw_seed, one stream over the groups in seed
 *    order, over the group sorted by the SHA-256 of the entry files (only
 *    byte-identical files fall back to their id). Never by names, ids or
 *    file order otherwise.
 * Writes seed_order[s - 1] = entry index of seed s. Returns 0, or -1 with
 * an error in diag (unreadable list, no house). */
int tow_bracket_seed(tow_bracket_entry *entries, int n, const tow_bracket_seeding *how,
                     const tow_bracket_entry *house, const tow_bracket_run_options *run,
                     int *seed_order, tow_diag_list *diag);

/* ---- Single elimination (bracket.c) ---- */

/* Bracket size: the next power of two >= n (0 for n <= 0). */
int tow_bracket_size(int n);

/* Standard seeding order of a bracket of `size` slots (a power of two):
 * slots[i] = the seed placed in slot i; slots 2k and 2k+1 meet in round 1.
 * 1 v size, size/2 v size/2+1, ... so seeds 1 and 2 meet only in the final.
 * Returns 0, or -1 if size is not a power of two >= 1. */
int tow_bracket_seed_slots(int size, int *slots);

typedef struct {
    int entrant_count;               /* seeded entrants n */
    int size;                        /* slots in round 1: next power of two >= n */
    int rounds;                      /* log2(size); 0 when n <= 1 */
    int *slots;                      /* (rounds + 1) levels, level r (0-based) has size >> r
                                        slots, laid out level after level; each an entry index,
                                        -1 for a bye (level 0) or not yet decided (owned) */
    int match_count;                 /* matches played so far */
    tow_bracket_match *matches;      /* played matches, round by round, in slot order (owned) */
    int champion;                    /* entry index of the winner, -1 if none (n = 0) */
} tow_bracket;

/* Lay out the bracket for n entrants: seed_order[s - 1] = entry index of seed s.
 * Byes are the seeds above n, so they face the top seeds. 0 or -1 (memory). */
int tow_bracket_init(tow_bracket *b, const int *seed_order, int n);

/* Slot level r (0 = round-1 slots, rounds = the champion) as a pointer into b->slots. */
int *tow_bracket_level(const tow_bracket *b, int r);

/* Play every round (matches of a round in parallel); a bye advances its
 * opponent without a match. 0, or -1 (memory). */
int tow_bracket_run(tow_bracket *b, const tow_bracket_entry *entries,
                    const tow_bracket_run_options *run);

void tow_bracket_free(tow_bracket *b);

/* ---- League (league.c) ---- */

typedef struct {
    int entry;                       /* entry index */
    double points;                   /* 1 per win, 0.5 per tie (|x1| <= 1e-6 m), 0 per loss */
    double head_to_head;             /* points against the entries level on points with it */
    double total_margin_m;           /* sum of its pulls toward its own side over all matches, m */
    int margin_group;                /* among the entries level on points and head-to-head,
                                        which total-margin group (0 = largest margins): margins
                                        within TOW_MATCH_TIE_X_M of the next are one group,
                                        ordered by seed (league.c) */
    int wins, ties, losses;          /* counts by the position of the block */
    int rank;                        /* 1-based place in the standings */
} tow_league_standing;

typedef struct {
    int n;                           /* entrants */
    int match_count;                 /* n (n - 1) / 2 */
    tow_bracket_match *matches;      /* pair (i, j), i < j in seed order, row after row (owned) */
    double *pull_m;                  /* n x n, pull_m[i * n + j] = how far entry i pulled the
                                        block toward its side against j, m; 0 on the diagonal;
                                        pull_m[j * n + i] = -pull_m[i * n + j] (owned) */
    tow_league_standing *standings;  /* best first (owned) */
} tow_league;

/* Every pair of entries[0..n) (index order: entry i is on the left against j > i),
 * played in batches of at most batch matches (0: all at once), then standings.
 * 0, or -1 (memory). */
int tow_league_run(tow_league *lg, const tow_bracket_entry *entries, int n,
                   const tow_bracket_run_options *run, int batch);

/* Standings from the filled pull_m (points, then head-to-head among entries
 * level on points, then total margin outside the tie band, then seed, then id). Called by
 * tow_league_run; public for tests with synthetic results. 0 or -1. */
int tow_league_rank(tow_league *lg, const tow_bracket_entry *entries);

void tow_league_free(tow_league *lg);


/* ---- A whole competition over a folder (competition.c) ----
 *
 * What `tow tournament DIR --out OUT` and `tow league DIR` compute, from the
 * folder of entries to the played bracket or league, so that every door that
 * runs one (the two commands, the instructor's button of `tow serve`) runs the
 * same code:
 *   field      the folder's entrants (entry/: scanner and entry pipeline,
 *              exactly what `tow check DIR` calls legal)
 *   seeding    qualifying pull against the house muscle, or another method
 *   play       the bracket or the league, matches through the match seam
 * Writing the output folder is the report stage's (tow_report.h,
 * tow_competition_run), which calls these in order:
 *   tow_competition_load, (open the output folder), tow_competition_play.
 * Progress, warnings and errors are lines on a log stream, each prefixed
 * with the caller's program name. */

/* A league with more matches than this writes no motion files (each is
 * ~100 kB: 1,000 entries would be 50 GB) and keeps no curves. */
#define TOW_LEAGUE_MOTION_MAX_MATCHES 2000
#define TOW_COMPETITION_PATH_MAX 4096     /* path buffers, bytes incl. NUL */

typedef struct {
    int league;                     /* 0: single-elimination tournament, 1: league */
    const char *entries_dir;        /* the folder of entries */
    const char *out_dir;            /* the output folder (created one level deep; never
                                       the entries folder) */
    const tow_rules *rules;         /* entries are judged by these (required) */
    const char *house_path;         /* house muscle for pull seeding; NULL: the shipped
                                       constraints/house.msl */
    tow_bracket_seeding seeding;    /* how the bracket is seeded */
    int threads;                    /* matches played in parallel (>= 1) */
    int motion;                     /* 1: matches/ *.mot and curves in the page */
    FILE *log;                      /* progress, warnings and errors, one line each;
                                       NULL: silent */
    const char *prog;               /* prefix of every log line, e.g. "tow tournament" */
    const char *command_line;       /* the command as typed, for the report's provenance
                                       (without --jobs, which changes no result), published:
                                       absolute paths cut to their file names
                                       (cli_command_line); NULL: none */
    int draw_seed_given;            /* 1: draw_seed is the instructor's (--draw-seed) */
    uint64_t draw_seed;             /* the lots' draw seed when given; otherwise derived
                                       (tow_bracket_draw_seed) */
} tow_competition_options;

/* The default draw seed of pull seeding: the first 64 bits of the SHA-256
 * of the rules file's and the house muscle's SHA-256 (NULL: "none") and the
 * entrants' file hashes, sorted, so that a rerun with the same inputs draws
 * the same lots whatever the files are called. */
uint64_t tow_bracket_draw_seed(const tow_bracket_entry *entries, int n, const char *rules_sha256,
                               const char *house_sha256);

/* A competition, loaded and then played: everything its report reads. */
typedef struct {
    tow_field field;                /* the folder's entrants and the files that do not play */
    tow_bracket_entry *entries;     /* one per entrant, models shared from field (owned) */
    int n;                          /* entrants: field.entrant_count */
    int motion;                     /* 1: trajectories kept for motion files and curves (off
                                       for a league above TOW_LEAGUE_MOTION_MAX_MATCHES) */
    int rounds;                     /* rounds of the bracket, for match names (0: league) */
    int have_house;                 /* 1 when pull seeding loaded the house muscle */
    tow_muscle house_model;         /* its model (owned when have_house) */
    tow_bracket_entry house;        /* it as the reference entry of the qualifying pulls */
    char house_path[TOW_COMPETITION_PATH_MAX]; /* its file ("" without a house) */
    int *order;                     /* order[s - 1] = entry index of seed s (owned) */
    int have_draw;                  /* 1 for pull seeding: draw_seed drew the lots */
    int draw_seed_given;            /* 1 when draw_seed came from the options */
    uint64_t draw_seed;             /* the lots' draw seed */
    tow_bracket bracket;            /* the tournament (league == 0) */
    tow_league league;              /* the league (league == 1) */
    int winner;                     /* entry index of the champion or the league's leader,
                                       -1 if none */
    tow_diag_list notes;            /* file or muscle names that look alike
                                       (tow_field_lookalikes): the log and bracket.txt */
} tow_competition;

/* Load the folder's field into c (always initialized; free it with
 * tow_competition_free). 0, or -1 with the reasons on the log. */
int tow_competition_load(const tow_competition_options *opt, tow_competition *c);

/* Seed and play c: the house muscle, the seeding, then every match through
 * the match seam; on_match (may be NULL) sees each played match in order on
 * the main thread, progress the round lines. Sets c->winner. 0, or -1 with
 * the reasons on the log. */
int tow_competition_play(const tow_competition_options *opt, tow_competition *c,
                         tow_bracket_match_hook on_match, tow_bracket_progress progress,
                         void *hook_ctx);

void tow_competition_free(tow_competition *c);

/* The house muscle, the one loader: the file given, or the shipped
 * constraints/house.msl when given is NULL (tow_rules_find_data), into path;
 * loaded with exactly one muscle into *model (owned: tow_muscle_free); and
 * as the reference entry of the qualifying pulls into *entry (id "house",
 * file "house.msl", reference 1, entry->muscle = model, so *model must not
 * move). 0, or -1 with the reasons and one line that says what is wrong in
 * diag (nothing to free then). */
int tow_house_load(const char *given, char *path, size_t path_size, tow_muscle *model,
                   tow_bracket_entry *entry, tow_diag_list *diag);

/* One line "PROG: message" on opt->log (rank 0 alone under tow-mpi), written
 * at once so that other threads' lines never cut into it. */
void tow_competition_say(const tow_competition_options *opt, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* The diagnostics on opt->log (rank 0 alone). */
void tow_competition_say_diag(const tow_competition_options *opt, const tow_diag_list *diag);

#endif
