/* tow_design.h - the design stage (issues 6 and 13): search the rules'
 * design space for a strong legal muscle, hand it back as a commented .msl
 * entry, and play designers against each other (the metagame).
 *
 * Orchestration on top of matches, one concern per file:
 *   design_space.c       the variables and their bounds (from the rules), decoding a
 *                        vector into a muscle, names
 *   design_excitation.c  the excitation families: a periodic pulse train with a duty
 *                        envelope, K free pulses, a grid of slots; each decodes to a step
 *   design_constraint.c  the rules' inequality constraints as numbers, and repair
 *   design_text.c        a candidate as .msl text (what is scored is what is written)
 *   design_robust.c      the perturbed copies a candidate is judged with (the precision
 *                        a student writes), derived from the user's seed
 *   design_eval.c        a batch of candidates: .msl text -> the entry pipeline ->
 *                        models -> every match through tow_match_run_all -> scores
 *   design_starts.c      structured starts at the corners of the constraint set
 *   design_search.c      the search: starts, optional NLopt ISRES, multi-start NLopt
 *                        COBYLA by successive halving, polish
 *   design_sensitivity.c the objective change when one variable moves by +-5 %
 *   design_field.c       an opponent field: files, folders, generated archetypes, the
 *                        shipped strong designs
 *   design_population.c  the archetypes: what a strong class submits, generated from
 *                        the rules
 *   design_metagame.c    iterated best responses over a population
 *   design_job.c         the setup `tow design` and `tow metagame` share, and the design
 *                        search with its sensitivity and validation
 *   design_report.c      the designed entry's comment, the text and JSON reports
 *   design_plot.c        the sensitivity bar chart
 *   metagame_report.c    the metagame's tables, files and margins plot
 *   ratio_study.c        the lab's isometric and isokinetic experiments: runs, tables, files
 *   sweep_study.c        one design parameter of an entry against an opponent
 * docs/design.md explains the choices and the traps.
 *
 * Determinism, and the seam for another backend: every batch of matches is one
 * tow_match_run_all call whose results land by index and are reduced in a
 * fixed order; the only random numbers come from the user's seed (ISRES,
 * the perturbation signs). So a seed gives the same file whatever the
 * thread count, and a backend that plays a batch elsewhere (MPI) gives the
 * same bits as long as it fills the same slots. Nothing here prints but the
 * reports and studies at the end: into the stream their caller gives, and a
 * figure that cannot be made says why on stderr (as plot/ does). */
#ifndef TOW_DESIGN_H
#define TOW_DESIGN_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "tow_bracket.h"
#include "tow_experiment.h"
#include "tow_plot.h"
#include "tow_rules.h"

/* ---- Parameterization (design_space.c, design_excitation.c) ---- */

/* Architecture variables, in this order at the start of a design vector. */
enum {
    TOW_DV_MAX_FORCE = 0,       /* F0, N */
    TOW_DV_FIBER_LENGTH,        /* l0, m */
    TOW_DV_TENDON_SLACK,        /* lsT, m */
    TOW_DV_PENNATION,           /* alpha0, degrees */
    TOW_DV_VMAX,                /* vmax = 1 / timescale, optimal fiber lengths per s */
    TOW_DV_TAU_ACT,             /* tau_act, s */
    TOW_DV_TAU_DEACT,           /* tau_deact, s */
    TOW_DV_ARCH_COUNT           /* = 7; the excitation variables follow */
};

/* How the excitation variables describe the excitation (always written as a
 * step function, the format whose integral and breakpoints are exact). */
typedef enum {
    TOW_EXC_TRAIN = 0,          /* a periodic pulse train: period (s), phase (fraction of a
                                   period), level, and M duty knots spread evenly over the
                                   match (duty = on-time / period, linear between knots) */
    TOW_EXC_PULSES,             /* K pulses: 2K switching times (s), sorted and paired into
                                   on-intervals, and K levels (issue 6's parameterization) */
    TOW_EXC_GRID                /* M equal time slots, one level each: a staircase */
} tow_design_family;

#define TOW_EXC_FAMILY_COUNT 3

/* "train", "pulses", "grid"; parse returns -1 for another word. */
const char *tow_design_family_name(tow_design_family f);
int tow_design_family_parse(const char *word, tow_design_family *out);

#define TOW_DESIGN_PULSES_DEFAULT 4    /* K of the pulses family */
#define TOW_DESIGN_PULSES_MAX     8
#define TOW_DESIGN_KNOTS_DEFAULT  6    /* M duty knots of the train family */
#define TOW_DESIGN_SLOTS_DEFAULT  20   /* M slots of the grid family */
#define TOW_DESIGN_SHAPE_MAX      48   /* most knots or slots */
#define TOW_DESIGN_TRAIN_VARS     3    /* period, phase, level before the duty knots */
#define TOW_DESIGN_VARS_MAX       (TOW_DV_ARCH_COUNT + TOW_DESIGN_TRAIN_VARS + TOW_DESIGN_SHAPE_MAX)
#define TOW_DESIGN_POINTS_MAX     512  /* excitation points a decoded candidate may have */
#define TOW_DESIGN_MIN_STEP_S     1e-3 /* shortest pulse or gap kept by the decoder, s */
#define TOW_DESIGN_PERIOD_MIN_S   0.01 /* train period range, s: below 10 ms the ripple of */
#define TOW_DESIGN_PERIOD_MAX_S   0.25 /* activation no longer changes (tau_act >= 10 ms)
                                          while every breakpoint costs a solver restart */
#define TOW_DESIGN_FAIL_PULL_M    (-2.0 * TOW_SUPPORT_GAP_M) /* a failed match: worse than
                                        any real loss (the block cannot go beyond 0.3 m) */
#define TOW_DESIGN_CONSTRAINTS_MAX 10  /* min and max of volume, power, integral, gap, spare */

/* Quantities the rules limit by inequality (beyond the variables' bounds). */
typedef enum {
    TOW_DQ_VOLUME = 0,          /* V = F0 / sigma0 * l0, cm^3 */
    TOW_DQ_POWER,               /* F0 vmax l0, W */
    TOW_DQ_EXCITATION_INTEGRAL, /* integral of the excitation over the rules' window, s */
    TOW_DQ_TAU_GAP              /* tau_deact - tau_act, s */
} tow_design_quantity;

/* One inequality constraint: sign * (quantity - limit) / scale <= 0. */
typedef struct {
    tow_design_quantity quantity; /* what is limited */
    int is_max;                 /* 1: quantity <= limit; 0: quantity >= limit */
    double limit;               /* the rules' limit, in the quantity's unit */
    double scale;               /* divides the excess so constraints are O(1): |limit|
                                   or the quantity's typical size when the limit is 0 */
    const char *name;           /* rule name as in tow check ("volume", "power", ...) */
    const char *unit;           /* "cm^3", "W", "s" */
} tow_design_constraint;

/* The search box and the constraints, all taken from a rules file. */
typedef struct {
    const tow_rules *rules;     /* the rules (not owned; must outlive the space) */
    tow_design_family family;   /* how the excitation variables read */
    int shape_count;            /* K pulses (pulses), M duty knots (train) or M slots (grid) */
    int var_count;              /* n: TOW_DV_ARCH_COUNT + the family's variables */
    double lo[TOW_DESIGN_VARS_MAX]; /* lower bound of each variable, in its unit */
    double hi[TOW_DESIGN_VARS_MAX]; /* upper bound of each variable, in its unit */
    double duration_s;          /* the match: the excitation is designed over [0, duration_s] */
    double level_min;           /* lowest excitation value allowed (the rules' range within
                                   [0, 1]): the excitation between pulses */
    int points_max;             /* most excitation points a candidate may have: the rules'
                                   limit and TOW_DESIGN_POINTS_MAX */
    int constraint_count;       /* entries in constraints */
    tow_design_constraint constraints[TOW_DESIGN_CONSTRAINTS_MAX];
} tow_design_space;

/* A decoded candidate: the variables as given, and the muscle they mean.
 * About 9 KB: hold many of them on the heap. */
typedef struct {
    double v[TOW_DESIGN_VARS_MAX]; /* the variables in their units (clamped to the box) */
    double max_force_N;         /* F0 */
    double optimal_fiber_length_m; /* l0 */
    double tendon_slack_length_m;  /* lsT */
    double pennation_deg;       /* alpha0 */
    double timescale_s;         /* tau_c = 1 / vmax, as written to the file */
    double vmax_per_s;          /* 1 / timescale_s, as the checker computes it */
    double tau_act_s;           /* activation time constant */
    double tau_deact_s;         /* deactivation time constant */
    int point_count;            /* excitation points (step function), >= 1 */
    double point_t_s[TOW_DESIGN_POINTS_MAX]; /* their times: first 0, strictly increasing by
                                      at least TOW_DESIGN_MIN_STEP_S */
    double point_u[TOW_DESIGN_POINTS_MAX];   /* their values, in the rules' excitation range */
} tow_design_point;

/* Build the space from the rules: bounds from the rules' ranges (a limit the
 * rules switch off falls back to a documented search box), F0's range from
 * the volume and power limits, the inequality constraints. shape = K, or M
 * (0: the family's default). Returns 0, or -1 with the reason in diag (rules
 * that leave no room, too few excitation points allowed, shape out of range). */
int tow_design_space_init(tow_design_space *s, const tow_rules *rules, tow_design_family family,
                          int shape, tow_diag_list *diag);

/* Name of variable i ("F0_N", "l0_m", ..., "period_s", "duty3", "switch3_s", "level2"). */
const char *tow_design_var_name(const tow_design_space *s, int i, char *buf, size_t size);

/* Unit of variable i ("N", "m", "deg", "l0/s", "s", "" for fractions and levels). */
const char *tow_design_var_unit(const tow_design_space *s, int i);

/* Index of the first excitation variable whose total the excitation
 * integral grows with (duties, levels) and their number: what repair
 * scales to meet the integral limit. */
void tow_design_amount_vars(const tow_design_space *s, int *first, int *count);

/* Decode a vector of variables in their units: clamped to the box (NaN to
 * the lower bound), the architecture copied, the excitation built by the
 * family (design_excitation.c) as step points strictly increasing by at least
 * TOW_DESIGN_MIN_STEP_S, at most points_max of them. Never fails. */
void tow_design_decode(const tow_design_space *s, const double *v, tow_design_point *p);

/* The same from a vector normalized to [0, 1]^n (what NLopt sees). */
void tow_design_decode_unit(const tow_design_space *s, const double *u, tow_design_point *p);

/* The normalized vector of p's variables. */
void tow_design_encode_unit(const tow_design_space *s, const tow_design_point *p, double *u);

/* The step points of the excitation that variables v (in their units,
 * already in the box) describe (design_excitation.c). */
void tow_design_excitation_points(const tow_design_space *s, const double *v,
                                  tow_design_point *p);

/* ---- Constraints (design_constraint.c) ---- */

/* Value of a limited quantity for p, in the quantity's unit: the rules' own
 * formulas (constraints/quantities.c) on the numbers the file will hold. */
double tow_design_quantity_value(const tow_design_space *s, const tow_design_point *p,
                                 tow_design_quantity q);

/* Constraint c at p: sign * (value - limit) / scale, <= 0 when kept. */
double tow_design_constraint_value(const tow_design_space *s, const tow_design_point *p,
                                   int c);

/* Move p into the constraints: F0 lowered to meet volume and power, the
 * amount variables (duties or levels) scaled to meet the excitation integral,
 * time constants moved to meet the gap, each with a 1e-9 relative margin
 * inside the limit. Returns the number of variables changed, or -1 when no
 * point of the box keeps the constraints (e.g. a gap the time-constant
 * ranges cannot make). */
int tow_design_repair(const tow_design_space *s, tow_design_point *p);

/* A start from an existing muscle model (e.g. an entry to improve): its
 * architecture, and its excitation when the family can express it (pulses:
 * a step function with at most K pulses; grid: any excitation sampled at the
 * slot centres; train: a constant or step excitation's mean as duty). Values
 * outside the box are clamped; the constraints are not enforced
 * (tow_design_repair does that). Returns the number of clamped architecture
 * variables, or -1 with the reason in why. */
int tow_design_point_from_model(const tow_design_space *s, const tow_muscle *m,
                                tow_design_point *p, char *why, size_t why_size);

/* ---- The .msl text (design_text.c) ---- */

/* The entry as .msl text (caller frees): one muscle NAME, the comment (may be
 * NULL; "* /" inside it is broken up) at the top, numbers written in the
 * shortest form that reads back exactly. NULL when memory runs out. */
char *tow_design_msl_text(const tow_design_point *p, const char *name, const char *comment);

/* ---- Robustness (design_robust.c) ---- */

#define TOW_DESIGN_VARIANTS_MAX 8      /* perturbed copies judged with a candidate */
#define TOW_DESIGN_VARIANTS_DEFAULT 2  /* one pair of opposite perturbations */

/* How far variable i may be off in a student's file: the precision a
 * student writes (lsT to a quarter millimetre, F0 to half a newton, a time
 * to half a millisecond, ...), in the variable's unit. */
double tow_design_precision(const tow_design_space *s, int i);

/* Variant j (1..variants) of p: every variable moved by its precision,
 * with signs from splitmix64 of the seed and the pair index; variant 2k is
 * variant 2k-1 mirrored, so each pair brackets p. Clamped to the box and
 * repaired into the constraints (a rounded student file must be legal too,
 * and the pipeline plays no illegal file). */
void tow_design_variant(const tow_design_space *s, const tow_design_point *p, uint64_t seed,
                        int j, tow_design_point *out);

/* ---- A batch of candidates against the field (design_eval.c) ---- */

typedef enum {
    TOW_DESIGN_OBJ_WORST = 0,   /* the smallest pull over the field (default) */
    TOW_DESIGN_OBJ_MEAN,        /* the (weighted) mean pull */
    TOW_DESIGN_OBJ_WINS         /* wins, plus the mean pull / (4 |FAIL pull|) to order
                                   equal win counts (|that| <= 0.25 < one win) */
} tow_design_objective;

/* "worst", "mean", "wins"; parse returns -1 for another word. */
const char *tow_design_objective_name(tow_design_objective o);
int tow_design_objective_parse(const char *word, tow_design_objective *out);

/* What the search works on: the space, the opponents, how to score. */
typedef struct {
    const tow_design_space *space;      /* variables and constraints */
    const tow_bracket_entry *opponents; /* the field (models not owned) */
    int opponent_count;                 /* >= 1 */
    const double *weights;              /* per opponent weight of the mean (fictitious
                                           play), NULL for equal weights; not owned */
    tow_design_objective objective;     /* how pulls become one number */
    int variants;                       /* perturbed copies judged with each candidate
                                           (0..TOW_DESIGN_VARIANTS_MAX; 0: as written only) */
    uint64_t variant_seed;              /* their signs (from the user's seed) */
    int threads;                        /* matches of one batch in parallel (>= 1) */
    const char *name;                   /* the candidate's muscle name (and entry id) */
} tow_design_problem;

/* Everything one evaluation finds. */
typedef struct {
    int legal;                  /* 1: the .msl text passed the entry check */
    char why[256];              /* when !legal: the first rule broken, with its numbers */
    int simulated;              /* 1: the matches were played (model built) */
    double objective;           /* the score (higher is better) of the robust pulls */
    double worst_pull_m;        /* smallest robust pull over the field, m */
    double mean_pull_m;         /* (weighted) mean robust pull, m */
    double nominal_worst_pull_m;/* smallest pull of the candidate as written, m */
    int wins;                   /* matches won as written (decided as in a tournament) */
    int failures;               /* matches (any variant) whose simulation failed */
    int opponent_count;         /* entries in the arrays below */
    double *pull_m;             /* per opponent: the robust pull, the smallest over the
                                   candidate and its variants, m (owned) */
    double *nominal_pull_m;     /* per opponent: how far the candidate as written pulled the
                                   block toward its own side at t = 1 s, m;
                                   TOW_DESIGN_FAIL_PULL_M on failure (owned) */
    int *won;                   /* per opponent: 1 won as written, 0 lost (owned) */
    double *x_integral_m_s;     /* per opponent: integral of x as written, oriented like
                                   pull (owned) */
} tow_design_eval;

/* Pull of the entry on `side` from a match, with a failed match a loss of
 * TOW_DESIGN_FAIL_PULL_M, never 0 (a 0 would be a tie the search could seek). */
double tow_design_match_pull(const tow_match_result *r, int side);

/* Score pulls and wins of n matches as objective o (weights may be NULL).
 * Sums run in opponent order, so a score never depends on scheduling. */
double tow_design_score(tow_design_objective o, const double *pull_m, const int *won,
                        const double *weights, int n);

/* Evaluate count candidates in one batch: each candidate's text and those of
 * its variants go through the entry pipeline (read, check, build), then every
 * (model, opponent) match is one job of a single tow_match_run_all call, the
 * candidate as muscle 1 (the engine mirrors matches exactly, so as muscle 2
 * the pulls would be identical). The pipeline builds no model for a file
 * that breaks a rule, as a tournament plays none: such a candidate (legal =
 * 0, why says which rule) loses every match by TOW_DESIGN_FAIL_PULL_M, and
 * NLopt learns the limit from the constraint functions. out[0..count) are
 * filled (free each with tow_design_eval_free). 0, or -1 when memory runs out. */
int tow_design_evaluate_batch(const tow_design_problem *pb, const tow_design_point *pts,
                              int count, tow_design_eval *out);

/* A batch of one. */
int tow_design_evaluate(const tow_design_problem *pb, const tow_design_point *p,
                        tow_design_eval *out);

/* Matches one evaluation plays: opponents x (1 + variants). */
long tow_design_matches_per_eval(const tow_design_problem *pb);

int tow_design_eval_copy(tow_design_eval *dst, const tow_design_eval *src);
void tow_design_eval_free(tow_design_eval *e);

/* ---- The search (design_starts.c, design_search.c) ---- */

/* Progress, reported after every evaluation (the callback decides how often to show it). */
typedef struct {
    const char *stage;          /* "starts", "global", "local", "polish" */
    const char *start;          /* the local stage's current start name, else NULL */
    long evals;                 /* evaluations done */
    long budget;                /* the search budget */
    double best_objective;      /* the best legal score so far (-inf before one) */
} tow_design_progress;

typedef void (*tow_design_progress_fn)(const tow_design_progress *p, void *ctx);

#define TOW_DESIGN_STARTS_MAX 48
#define TOW_DESIGN_RESULT_STARTS_MAX 128 /* starts of all epochs a result lists */
#define TOW_DESIGN_START_NAME_MAX 48
#define TOW_DESIGN_EVALS_DEFAULT 1500  /* the budget of `tow design` without --evals */
#define TOW_DESIGN_LOCAL_STARTS_DEFAULT 8 /* starts the successive halving begins with */

typedef struct {
    long evals;                 /* search budget: evaluations of starts + global + local */
    unsigned long seed;         /* nlopt_srand and the variants' signs: same seed, same file */
    double global_fraction;     /* share of the budget for NLopt ISRES (0: no global stage,
                                   the default: it never paid here, docs/design.md) */
    int local_starts;           /* starts the successive halving begins with (0: as many as
                                   give each a real run) */
    long epoch_evals;           /* budget of one epoch (0: TOW_DESIGN_EVALS_DEFAULT); a larger
                                   budget runs the first epoch exactly as that budget alone
                                   would, then more epochs from the best point and the starts
                                   not yet searched, so more budget never gives a worse answer */
    const tow_design_point *starts; /* extra starts tried first (a --start file, the last
                                   round's design), repaired first; may be NULL */
    const char (*start_names)[TOW_DESIGN_START_NAME_MAX]; /* their names (NULL: "given start") */
    int start_count;            /* entries in starts */
    tow_design_progress_fn progress; /* may be NULL */
    void *progress_ctx;         /* its context */
} tow_design_options;

void tow_design_options_default(tow_design_options *o);

/* One start of the local stage and what came of it. */
typedef struct {
    char name[TOW_DESIGN_START_NAME_MAX]; /* "corner l0 5 cm, train", ... */
    double objective;           /* its score as given (after repair) */
    int legal;                  /* it passed the check */
    int local_run;              /* 1 if a local search started from it */
    double local_objective;     /* best legal score of its local runs (NAN if none) */
    long local_evals;           /* evaluations its local runs used, all rounds */
    int nlopt_code;             /* COBYLA's return code of its last run (nlopt_result) */
} tow_design_start;

typedef struct {
    tow_design_point best;      /* the answer: legal, the best score found */
    tow_design_eval best_eval;  /* its evaluation (pulls per opponent) */
    char found_by[96];          /* which stage and start produced it */
    double best_start_objective;/* best score among the starts as given */
    int start_count;            /* entries in starts */
    tow_design_start starts[TOW_DESIGN_RESULT_STARTS_MAX]; /* the starts, the global stage's
                                   result, and each later epoch's restarts */
    int winning_start;          /* index in starts of the local run that found best, -1 if
                                   it came from the starts or the global stage directly */
    long evals;                 /* evaluations used by the search (<= options.evals) */
    long evals_global;          /* of which by ISRES */
    int global_code;            /* ISRES's return code (0 when the stage was skipped) */
    int global_ran;             /* 1 if the global stage ran */
    long evals_polish;          /* evaluations used by the polishes */
    int epochs;                 /* epochs run (1 unless the budget exceeds one epoch's) */
    long batches;               /* tow_match_run_all calls the search made */
} tow_design_result;

/* Run the search. Returns 0 with a legal best, or -1 with the reason in diag
 * (no legal candidate at all, an NLopt call refused: a constraint an
 * algorithm would otherwise silently ignore, out of memory). */
int tow_design_run(const tow_design_problem *pb, const tow_design_options *opt,
                   tow_design_result *out, tow_diag_list *diag);

void tow_design_result_free(tow_design_result *r);

/* The structured starts (design_starts.c, documented in docs/design.md):
 * writes up to max repaired points and their names, returns how many. */
int tow_design_structured_starts(const tow_design_space *s, tow_design_point *pts,
                                 char (*names)[TOW_DESIGN_START_NAME_MAX], int max);

/* ---- Sensitivity (design_sensitivity.c) ---- */

typedef enum {
    TOW_SENS_LEGAL = 0,         /* moved, legal: delta holds the score change */
    TOW_SENS_ZERO,              /* the value is 0: a relative move changes nothing */
    TOW_SENS_BOUND,             /* the move leaves the variable's range */
    TOW_SENS_ILLEGAL            /* the moved muscle breaks a rule (why says which) */
} tow_design_sens_status;

/* One variable moved by +-5 %: the score change each way, or why not. */
typedef struct {
    char name[32];              /* the variable ("F0_N", ...) */
    double value;               /* its value at the optimum, in its unit */
    tow_design_sens_status status[2]; /* [0] for -5 %, [1] for +5 % */
    double delta[2];            /* objective change (moved - optimum) when legal */
    char why[2][256];           /* when not legal: the rule or bound it breaks */
} tow_design_sensitivity;

#define TOW_DESIGN_SENS_STEP 0.05  /* the relative move of the sensitivity table */

/* Rows for every variable (var_count of them, caller's array), all moved
 * candidates evaluated as one batch. Not counted against the search budget.
 * Returns evaluations used, -1 on memory. */
long tow_design_sensitivity_table(const tow_design_problem *pb, const tow_design_point *best,
                                  double best_objective, tow_design_sensitivity *rows);

/* ---- The file as a person writes it (design_written.c) ---- */

#define TOW_DESIGN_DIGITS_DEFAULT 4    /* significant digits of the written file */

/* The answer of a search rounded to what a person writes and judged again
 * as the tournament plays the file. */
typedef struct {
    int have;                   /* 1 when the fields below hold a result */
    tow_design_point point;     /* what the file holds: every value rounded, the excitation
                                   with as few steps as keep the margin */
    int digits;                 /* significant digits used: the ones asked, more only when
                                   every rounding at those broke a rule */
    int directed;               /* 1: rounded toward the inside of the limits (nearest
                                   broke one) */
    int points_searched;        /* excitation points of the search's answer */
    double tolerance;           /* how much worse the objective as written may be with
                                   fewer points, m: 1 % of the unrounded answer's, at least
                                   the tie band (TOW_MATCH_TIE_X_M) */
    int within_tolerance;       /* 1: the written file's worst pull is within it */
    tow_design_eval eval;       /* the written file against the training field, as written
                                   (no variants) */
    tow_design_eval unrounded;  /* the search's answer the same way, for comparison */
} tow_design_written;

/* Round best to digits significant digits (1..17), try its excitation with
 * fewer steps, judge every candidate through the entry pipeline against
 * pb's field without variants (one batch), and keep the fewest steps within
 * the tolerance (else every step, rounded). 0, or -1 on memory (out freed). */
int tow_design_write_point(const tow_design_problem *pb, const tow_design_point *best,
                           int digits, tow_design_written *out);

void tow_design_written_free(tow_design_written *w);

/* ---- An opponent field (design_field.c, design_population.c) ---- */

/* Opponents loaded through the entry pipeline, with the text each came from. */
typedef struct {
    int count, cap;             /* members held, slots allocated */
    tow_bracket_entry *entries; /* count entries; entries[i].muscle = &models[i] after
                                   tow_design_field_finish (owned) */
    tow_muscle *models;         /* their models (owned) */
    char **texts;               /* each member's .msl text, as read or generated (owned) */
    char **sources;             /* where each came from: a path, "archetype", "shipped",
                                   "round 3" (owned) */
    int skipped;                /* files that were not added: they break the rules */
} tow_design_field;

void tow_design_field_init(tow_design_field *f);
void tow_design_field_free(tow_design_field *f);

/* Add an entry from its text (id: output-safe, made unique by finish). One
 * that breaks the rules is skipped with a warning in diag (a tournament would
 * disqualify it): returns 1 then, 0 when added, -1 on memory. */
int tow_design_field_add_text(tow_design_field *f, const tow_rules *rules, const char *id,
                              const char *file, const char *text, const char *source,
                              tow_diag_list *diag);

/* Add a file (FILE or FILE:NAME) or every entrant of a folder (the
 * tournament's scanner). house: the house muscle's path, which plays as the
 * reference entry (oriented as in a qualifying pull), or NULL. 0, or -1
 * when the path cannot be read at all or memory runs out (diag). */
int tow_design_field_add_path(tow_design_field *f, const tow_rules *rules, const char *path,
                              const char *house, tow_diag_list *diag);

#define TOW_DESIGN_ARCHETYPES_DEFAULT 24

/* Add the first count archetypes (design_population.c). 0 or -1 (diag). */
int tow_design_field_add_archetypes(tow_design_field *f, const tow_rules *rules, int count,
                                    tow_diag_list *diag);

/* Add the shipped strong designs: every entrant of the data folder
 * "population" beside the shipped rules (constraints/population/, designs
 * found by `tow metagame` over the archetypes). Returns how many were added
 * (0 when the folder is not there), or -1 (diag). */
int tow_design_field_add_shipped(tow_design_field *f, const tow_rules *rules,
                                 tow_diag_list *diag);

/* The default training population of `tow design` and `tow metagame`: the
 * default number of archetypes and the shipped strong designs. 0 or -1. */
int tow_design_field_default(tow_design_field *f, const tow_rules *rules, tow_diag_list *diag);

/* Point every entry at its model (the arrays no longer move until the next
 * add) and make the ids unique. Call after adding and before playing. */
void tow_design_field_finish(tow_design_field *f);

/* Archetype i (0-based; any i >= 0 gives one, cycling through the habits
 * with varied bodies) as .msl text (caller frees), its id into id. Legal by
 * construction under the rules given (the field adds it only after the check
 * agrees). NULL on memory, or when the rules leave no room for it. */
char *tow_design_archetype_text(const tow_rules *rules, int i, char *id, size_t id_size);

/* ---- The metagame (design_metagame.c) ---- */

typedef enum {
    TOW_META_POPULATION = 0,    /* each round best-responds to the whole current population
                                   (worst case over everything before it) */
    TOW_META_FICTITIOUS         /* fictitious play: the mean over the history, every round's
                                   design weighted like the whole initial population */
} tow_metagame_mode;

const char *tow_metagame_mode_name(tow_metagame_mode m);
int tow_metagame_mode_parse(const char *word, tow_metagame_mode *out);

typedef struct {
    int rounds;                 /* designs to add (>= 1) */
    tow_metagame_mode mode;     /* who each round designs against, and how */
    tow_design_options search;  /* budget and seed of each round (the round's seed is the
                                   user's seed + round - 1) */
    int warm_start;             /* 1: each round also starts from the previous design */
} tow_metagame_options;

/* One member's place in the league of the population after a round
 * (tow_league_run: every pair once, points 1 / 0.5 / 0, then head-to-head,
 * then total margin). */
typedef struct {
    int member;                 /* index in the population field */
    double points;              /* league points against the other members */
    int wins;                   /* matches won against them (by the block's side) */
    double worst_pull_m;        /* its smallest pull against them, m */
    double mean_pull_m;         /* its mean pull against them, m */
    int rank;                   /* 1-based place in the league */
} tow_metagame_standing;

typedef struct {
    int round;                  /* 1-based */
    int member;                 /* the new design's index in the population field */
    int before_count;           /* members it was designed against (the population before it) */
    int ok;                     /* 1: it beats every one of them as written (worst pull > the
                                   tie band); 0: the round failed to find such a design */
    double objective;           /* its training score (robust, the round's objective) */
    double worst_pull_m;        /* its smallest pull as written against the population before
                                   it, m: what `ok` is judged on */
    double mean_pull_m;         /* its mean pull against them, m */
    int wins;                   /* of before_count matches, won as written */
    int worst_opponent;         /* member index of the opponent it pulls least against */
    double previous_vs_new_m;   /* the previous round's design's pull against it, m (NAN in
                                   round 1) */
    long evals;                 /* evaluations its search used */
    int standing_count;         /* members ranked after the round */
    tow_metagame_standing *standings; /* best first (owned) */
} tow_metagame_round;

typedef void (*tow_metagame_round_fn)(const tow_metagame_round *r, const tow_design_field *pop,
                                      void *ctx);

typedef struct {
    int round_count;            /* rounds played */
    tow_metagame_round *rounds; /* (owned) */
    int initial_count;          /* members of the population before round 1 */
} tow_metagame_result;

/* Play the rounds: the population pop (finished) grows by one design per
 * round (its text added with source "round N"). template gives the space,
 * objective, variants, threads and name stem (the opponents are set per
 * round). on_round (may be NULL) is called after each round. 0, or -1 with
 * the reason in diag (a round whose search fails outright). */
int tow_metagame_run(tow_design_field *pop, const tow_design_problem *template,
                     const tow_metagame_options *opt, tow_metagame_round_fn on_round,
                     void *ctx, tow_metagame_result *out, tow_diag_list *diag);

void tow_metagame_result_free(tow_metagame_result *r);

/* ---- A design job: the setup `tow design` and `tow metagame` share (design_job.c) ---- */

#define TOW_DESIGN_PATHS_MAX 256    /* --against or --validate paths */

/* What a job is asked for (the front ends' options, parsed). */
typedef struct {
    const char *against[TOW_DESIGN_PATHS_MAX]; /* training opponents: files and folders */
    int against_count;          /* 0: the default training population */
    int archetypes;             /* generated archetypes to add (-1: the default,
                                   TOW_DESIGN_ARCHETYPES_DEFAULT without against, 0 with) */
    const char *validate[TOW_DESIGN_PATHS_MAX]; /* a field never trained on */
    int validate_count;
    tow_design_objective objective; /* what the search maximizes */
    long evals;                 /* search budget, evaluations */
    unsigned long seed;         /* the variants' signs and ISRES */
    tow_design_family family;   /* the excitation family */
    int shape;                  /* pulses, knots or slots of the family (0: its default) */
    int variants;               /* perturbed copies per candidate */
    double global_fraction;     /* ISRES share of the budget */
    int local_starts;           /* starts of the successive halving */
    const char *rules_path;     /* the rules file as given (NULL: the shipped one), for reports */
    const char *name;           /* the muscle's name (the name stem in the metagame) */
    int threads;                /* matches of one batch in parallel */
    int digits;                 /* significant digits `tow design` writes (1..17;
                                   TOW_DESIGN_DIGITS_DEFAULT) */
} tow_design_job_options;

/* Can name be a designed muscle's name? It becomes a keyword argument in
 * the written file, so it is one plain token (letters, digits, '_', '-',
 * '.'), and not "defaultmuscle" (SIMM's inherited-values muscle). 0, or -1
 * with why ("may hold only ...") in why. */
int tow_design_name_check(const char *name, char *why, size_t why_size);

/* The defaults of `tow design`: worst case, TOW_DESIGN_EVALS_DEFAULT, seed 1,
 * the train family, all cores. */
void tow_design_job_options_default(tow_design_job_options *o);

/* The space, the fields and the problem of a job. problem points into the
 * job itself (space, train), so a job is not moved after tow_design_job_init. */
typedef struct {
    tow_design_space space;     /* the rules' design space for the family */
    tow_design_field train;     /* the training field, finished */
    tow_design_field validate;  /* the validation field, finished (count 0: none) */
    tow_design_problem problem; /* the search's problem over train */
    tow_design_options search;  /* budget, seed, global share, starts */
    int digits;                 /* significant digits of the written file */
} tow_design_job;

#define TOW_DESIGN_JOB_FAILED (-1)      /* diag says why */
#define TOW_DESIGN_JOB_NO_OPPONENT (-2) /* no legal opponent in the training field */
#define TOW_DESIGN_JOB_NO_VALIDATE (-3) /* validation paths given, no legal entry in them */

/* Set up a job: the space, the training field (the default population
 * without against), the validation field, the problem and the search
 * options. Warnings go to diag. 0, or one of the codes above; free the job
 * in every case. */
int tow_design_job_init(tow_design_job *job, const tow_design_job_options *o,
                        const tow_rules *rules, tow_diag_list *diag);
void tow_design_job_free(tow_design_job *job);

/* A muscle file (exactly one muscle) as a design point of the job's space,
 * moved into the rules' ranges. Returns how many variables were moved (>= 0),
 * -1 when the file does not load as one muscle (diag), or -2 when it cannot
 * be a point of the space (why says so). */
int tow_design_job_start_point(const tow_design_job *job, const char *path,
                               tow_design_point *p, char *why, size_t why_size,
                               tow_diag_list *diag);

/* What `tow design` reports about a search: the answer, its sensitivity and
 * its pulls against the validation field. */
typedef struct {
    tow_design_result *res;     /* the search's answer (owned) */
    tow_design_sensitivity rows[TOW_DESIGN_VARS_MAX]; /* space.var_count rows */
    long sensitivity_evals;     /* evaluations the table used */
    tow_design_written written; /* the file: the answer rounded, fewer steps, judged again */
    tow_design_eval validation; /* the written file against job->validate */
    tow_design_eval validation_unrounded; /* the search's answer against it, for comparison */
    int have_validation;        /* 1 when the two validations hold something */
    double search_s;            /* wall time of the search, s (reports only, never a file) */
} tow_design_outcome;

#define TOW_DESIGN_RUN_FAILED (-1)  /* the search failed (diag) */
#define TOW_DESIGN_RUN_MEMORY (-2)  /* out of memory */

/* Run the job's search (job->search, with its starts and progress), then the
 * written file (tow_design_write_point at job->digits), the sensitivity
 * table and the validation of both. 0 or a code above; free the outcome
 * in every case. */
int tow_design_job_run(const tow_design_job *job, tow_design_outcome *out, tow_diag_list *diag);
void tow_design_outcome_free(tow_design_outcome *out);

/* Monotonic seconds (for reports, never for a file). */
double tow_design_now_s(void);

/* A progress line on stderr for a search (one line rewritten on a terminal,
 * tenths of the budget otherwise); ctx of tow_design_progress_print. */
typedef struct {
    const char *prefix;         /* "design", "metagame round 2" */
    int tty;                    /* stderr is a terminal */
    double last_s;              /* when the line was last written (monotonic), s */
    long last_tenth;            /* last tenth of the budget reported (not a terminal) */
    const char *last_stage;     /* stage of the last line */
} tow_design_progress_line;

/* A fresh line of that prefix (tty: is stderr a terminal). */
void tow_design_progress_line_init(tow_design_progress_line *p, const char *prefix);

/* The search's progress callback: writes the line when the stage changes, or
 * every 0.2 s on a terminal, every tenth of the budget otherwise. */
void tow_design_progress_print(const tow_design_progress *p, void *ctx);

/* ---- What `tow design` writes and shows (design_report.c, design_plot.c) ---- */

#define TOW_DESIGN_ACTIVE_TOL 1e-3  /* a constraint within this fraction of its limit is
                                       active (a finite local search stops near, not on, a
                                       limit); a variable within this fraction of its range
                                       from a bound is at the bound */

typedef struct {
    const char *out;            /* the entry file (named in the comment and the reports) */
    const char *plot;           /* the sensitivity plot's prefix, or NULL */
    const tow_rules *rules;     /* the rules judged by */
    const tow_design_job_options *opt; /* what was asked */
    const tow_design_job *job;  /* the space, the fields, the problem */
    const tow_design_outcome *outcome; /* what the search found */
    const tow_check_report *check; /* the written file's check (for the reports) */
} tow_design_report;

/* The comment for the top of the entry (caller frees): objective against
 * each opponent, active constraints, how it was found, seed and budget.
 * Deterministic: nothing from the clock or the thread count. NULL on memory. */
char *tow_design_report_comment(const tow_design_report *r);

/* Write the designed entry text to path (an existing file kept as
 * FILE.~N~, said on err) and judge the written file exactly as `tow check`
 * judges it into chk (free it with tow_entry_free in every case). 0, 1 (the
 * written file does not pass: an internal error, printed) or 2 (it cannot
 * be written; printed on err). */
int tow_design_write_entry(const char *path, const char *text, const tow_rules *rules,
                           tow_entry *chk, FILE *err);

/* The text report, printed to out. */
void tow_design_report_text(const tow_design_report *r, FILE *out);

/* The JSON report (caller frees), or NULL when out of memory. */
char *tow_design_report_json(const tow_design_report *r);

/* The sensitivity table as a bar chart PREFIX.png and PREFIX.svg (an
 * existing file kept as a numbered backup). 0, or -1 after printing why. */
int tow_design_plot_sensitivity(const tow_design_report *r, const char *prefix);

/* ---- What `tow metagame` shows and writes (metagame_report.c) ---- */

/* The header line and one row of the per-round table (text). */
void tow_metagame_table_header(FILE *out);
void tow_metagame_table_row(FILE *out, const tow_metagame_round *r, const tow_design_field *pop);

/* The top `top` standings after a round (0: all). */
void tow_metagame_standings(FILE *out, const tow_metagame_round *r, const tow_design_field *pop,
                            int top);

/* Write the folder dir: rounds.txt, rounds.csv, standings.txt, metagame.json,
 * population/NN_ID.msl for every member of the final population and (when
 * plot) margins.png and margins.svg. mode and o say what was played. 0, or
 * -1 with the reason in diag (or printed, for the plot). */
int tow_metagame_write(const char *dir, int plot, tow_metagame_mode mode,
                       const tow_design_job_options *o, const tow_metagame_result *res,
                       const tow_design_field *pop, tow_diag_list *diag);

/* ---- The lab's exploration experiments as studies (ratio_study.c, sweep_study.c) ----
 * `tow isometric`, `tow isokinetic` and `tow sweep`: the runs are
 * engine/experiment.c's; a study loads the muscles, runs them, and lays out
 * what the commands show and write (tables, CSV, .mot text, figures). */

#define TOW_RATIO_STUDY_MAX 32      /* ratios of one study */

/* What a ratio study is asked for. */
typedef struct {
    const char *name;           /* "isometric" or "isokinetic": names the files and the table */
    const char *muscle_file;    /* base muscle (one muscle, or the second of two), or NULL for
                                   the built-in one (tow_experiment_base_muscle) */
    double ratios[TOW_RATIO_STUDY_MAX]; /* lsT / l0 values, positive, none repeated */
    int ratio_count;
    tow_ratio_options opt;      /* motion, sum, passive, duration, tolerances */
} tow_ratio_study_options;

/* The defaults of `tow isometric` (isometric = 1: block held at 0, ratios
 * 0.5,1,2,4,8) or `tow isokinetic` (0: from -0.05 m at 0.1 m/s, ratios 0.5,1,2). */
void tow_ratio_study_defaults(tow_ratio_study_options *o, const char *name, int isometric);

/* "a,b,c" as the study's ratios: numbers, each positive, none repeated
 * (they name the files), at most TOW_RATIO_STUDY_MAX. 0, or -1 with the
 * message (without the command's name) in msg. */
int tow_ratio_study_parse_ratios(tow_ratio_study_options *o, const char *text, char *msg,
                                 size_t size);

/* Options a study cannot run with (non-positive tolerances, lengths or
 * durations, a block that would leave the path): 0, or -1 with the message
 * (without the command's name) in msg. */
int tow_ratio_study_check(const tow_ratio_study_options *o, char *msg, size_t size);

typedef struct {
    tow_ratio_study_options opt; /* a copy of what was asked */
    tow_muscle base;            /* the base muscle (owned) */
    tow_ratio_result res[TOW_RATIO_STUDY_MAX]; /* res[0 .. done - 1] (owned) */
    int done;                   /* ratios run */
} tow_ratio_study;

/* Load the base muscle. 0, or -1 (diag). Free the study in every case. */
int tow_ratio_study_init(tow_ratio_study *s, const tow_ratio_study_options *o,
                         tow_diag_list *diag);

/* Run the next ratio (s->opt.ratios[s->done]). 0, or -1 (diag). */
int tow_ratio_study_run_next(tow_ratio_study *s, tow_diag_list *diag);

/* The .mot file name of ratio i ("isometric_ratio_2.mot"). */
void tow_ratio_study_mot_name(const tow_ratio_study *s, int i, char *buf, size_t size);

/* The recorded run of result i as .mot text (caller frees; NULL on memory). */
char *tow_ratio_study_mot_text(const tow_ratio_study *s, int i);

/* The table of every ratio run, as the command prints it. */
void tow_ratio_study_table(const tow_ratio_study *s, FILE *out);

/* The table as CSV text (caller frees; NULL on memory). */
char *tow_ratio_study_csv(const tow_ratio_study *s);

/* The overlay (force and l/l0 against time, one curve per ratio) as NAME.png
 * and NAME.svg in dir. 0, or -1 after printing why. */
int tow_ratio_study_plot(const tow_ratio_study *s, tow_outdir *dir, const char *name);

void tow_ratio_study_free(tow_ratio_study *s);

/* The output folder of a study command `tow CMD --out path`: its parents
 * made as needed (mkdir -p), the folder itself opened once and written
 * through (util's output folder: atomic files, no symlink followed, a
 * manifest, a file of the user's kept as NAME.~N~). NULL after printing why
 * on err. */
tow_outdir *tow_study_open_folder(const char *cmd, const char *path, FILE *err);

/* Write text (NULL: out of memory) as name in d; messages (and backups kept)
 * on err. 0 or -1. */
int tow_study_folder_write(tow_outdir *d, const char *name, const char *text, FILE *err);

/* Finish the folder (manifest, an earlier run's leftovers removed), messages
 * on err. 0 or -1. */
int tow_study_folder_finish(tow_outdir *d, FILE *err);

/* The whole of `tow isometric` / `tow isokinetic` after parsing: load the
 * muscle, run every ratio writing its .mot file into the folder out_dir, print
 * the table to out, write NAME.csv and (plot = 1) the NAME_force figure,
 * finish the folder; "wrote ..." lines on out, messages on err. The exit
 * status: 0 done, 1 a run or the plot failed, 2 a muscle or an output that
 * cannot be used. */
int tow_ratio_study_write_folder(const tow_ratio_study_options *o, const char *out_dir, int plot,
                                 FILE *out, FILE *err);

#define TOW_SWEEP_STUDY_MAX_POINTS 1000

/* What a sweep is asked for. */
typedef struct {
    const char *entry_file;     /* the entry (one muscle), muscle 1 on the left */
    const char *opponent_file;  /* the opponent (one muscle) */
    const char *rules_file;     /* rules for the volume and within_rules, or NULL: shipped */
    tow_sweep_param param;      /* the parameter swept */
    double lo, hi;              /* its range, in its unit */
    int n;                      /* values, 1 to TOW_SWEEP_STUDY_MAX_POINTS */
    int coupled;                /* 1: keep the coupled quantities (the rules' budget) */
    double rtol;                /* solver tolerance, or 0 for the tournament's */
    double atol_x_m;            /* absolute tolerance on x, m, or 0 for the tournament's */
} tow_sweep_study_options;

/* "NAME=LO:HI:N" into o's param, lo, hi and n. 0, or -1 with the message
 * (without the command's name) in msg. */
int tow_sweep_study_parse_param(const char *text, tow_sweep_study_options *o, char *msg,
                                size_t size);

/* One value of the sweep with what the rules say of it. */
typedef struct {
    tow_sweep_point match;      /* the variant and its match */
    double volume_cm3;          /* its volume (the rules' formula) */
    double power_W;             /* its power F0 vmax l0 */
    int legal;                  /* 1: its architecture and time constants are within the rules */
} tow_sweep_row;

typedef struct {
    tow_sweep_study_options opt; /* a copy of what was asked */
    tow_muscle entry, opponent; /* (owned) */
    tow_rules rules;            /* (owned) */
    tow_sweep_row *rows;        /* opt.n rows after the run (owned) */
    double own_value;           /* the entry's own value of the parameter */
    double own_x_final_m;       /* x(1) of the entry as submitted against the opponent */
} tow_sweep_study;

#define TOW_SWEEP_STUDY_FAILED (-1)     /* diag says why */
#define TOW_SWEEP_STUDY_NO_RULES (-2)   /* no rules file given and no shipped one found */

/* Load both muscles and the rules, and check every value of the range
 * before any match, so a bad range fails at once. 0 or a code above; free
 * the study in every case. */
int tow_sweep_study_init(tow_sweep_study *s, const tow_sweep_study_options *o,
                         tow_diag_list *diag);

/* Play every variant and the entry as submitted, under tournament
 * conditions (with the tolerances asked for), and judge each variant by the
 * rules. 0, or -1 (diag). */
int tow_sweep_study_run(tow_sweep_study *s, tow_diag_list *diag);

/* The margin's verdict: "entry", "opponent" or "tie" (within the tie band). */
const char *tow_sweep_verdict(double margin_m);

/* The header lines and the table, as `tow sweep` prints them. */
void tow_sweep_study_table(const tow_sweep_study *s, FILE *out);

/* The parameter's name (the files are sweep_NAME.csv, sweep_NAME.png). */
const char *tow_sweep_study_param_name(const tow_sweep_study *s);

/* The table as CSV text (caller frees; NULL on memory). */
char *tow_sweep_study_csv(const tow_sweep_study *s);

/* The margin against the value as NAME.png and NAME.svg in dir, the entry
 * as submitted circled, jumps not joined. 0, or -1 after printing why. */
int tow_sweep_study_plot(const tow_sweep_study *s, tow_outdir *dir, const char *name);

void tow_sweep_study_free(tow_sweep_study *s);

/* The whole of `tow sweep` after parsing: load, play every value, print the
 * table to out and write sweep_NAME.csv and (plot = 1) the sweep_NAME figure
 * into the folder out_dir, which collects sweeps (other parameters' files
 * stay); "wrote ..." lines on out, messages on err. The exit status: 0 done,
 * 1 a match or the plot failed (the folder left as it is when a match
 * failed), 2 a file or an output that cannot be used. */
int tow_sweep_study_write_folder(const tow_sweep_study_options *o, const char *out_dir, int plot,
                                 FILE *out, FILE *err);

#endif
