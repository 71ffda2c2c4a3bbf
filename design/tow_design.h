/* tow_design.h - the design stage (issue 6): search the rules' design space
 * for a strong legal muscle and hand it back as a commented .msl entry.
 *
 * Orchestration on top of matches, in three layers:
 *   design_space.c  the parameterization: variables and their bounds (from the
 *                   rules), decoding a vector into a muscle, the rule
 *                   constraints as numbers, repair, the .msl text
 *   design_eval.c   one candidate: .msl text -> tow_msl_parse -> the entry
 *                   checker -> model -> matches against the opponent field
 *                   (in parallel) -> one objective value
 *   design.c        the search: structured starts, NLopt ISRES (global), then
 *                   NLopt COBYLA (local) from the starts by successive halving,
 *                   a polish, and the sensitivity table
 * docs/design.md explains the choices and the traps.
 *
 * Every candidate is simulated from the very .msl text that would be written
 * out, after it passed the same check as a submitted entry, so the file the
 * search returns is exactly the muscle it scored. Nothing here prints. */
#ifndef TOW_DESIGN_H
#define TOW_DESIGN_H

#include "tow_bracket.h"
#include "tow_rules.h"

/* ---- Parameterization (design_space.c) ---- */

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

#define TOW_DESIGN_PULSES_DEFAULT 4    /* K: excitation pulses (2K switching times, K levels) */
#define TOW_DESIGN_PULSES_MAX     8
#define TOW_DESIGN_VARS_MAX       (TOW_DV_ARCH_COUNT + 3 * TOW_DESIGN_PULSES_MAX)
#define TOW_DESIGN_POINTS_MAX     (2 * TOW_DESIGN_PULSES_MAX + 1) /* excitation points */
#define TOW_DESIGN_MIN_STEP_S     1e-3 /* shortest pulse or gap kept by the decoder, s */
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
    int pulse_count;            /* K */
    int var_count;              /* n = 7 + 3K */
    double lo[TOW_DESIGN_VARS_MAX]; /* lower bound of each variable, in its unit */
    double hi[TOW_DESIGN_VARS_MAX]; /* upper bound of each variable, in its unit */
    double duration_s;          /* the match: switching times lie in [0, duration_s] */
    int constraint_count;       /* entries in constraints */
    tow_design_constraint constraints[TOW_DESIGN_CONSTRAINTS_MAX];
} tow_design_space;

/* A decoded candidate: the variables as given, and the muscle they mean. */
typedef struct {
    double v[TOW_DESIGN_VARS_MAX]; /* the variables in their units (clamped to the box):
                                      7 architecture, 2K switching times (s), K levels */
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
 * the volume and power limits, the inequality constraints. pulses = K in
 * 1..TOW_DESIGN_PULSES_MAX. Returns 0, or -1 with the reason in diag (rules
 * that leave no room, too few excitation points allowed, K out of range). */
int tow_design_space_init(tow_design_space *s, const tow_rules *rules, int pulses,
                          tow_diag_list *diag);

/* Name of variable i ("F0_N", "l0_m", ..., "switch3_s", "level2"). */
const char *tow_design_var_name(const tow_design_space *s, int i, char *buf, size_t size);

/* Decode a vector of variables in their units (clamped to the box; the
 * switching times sorted and paired, pulses shorter than, and gaps shorter
 * than, TOW_DESIGN_MIN_STEP_S removed). Never fails. */
void tow_design_decode(const tow_design_space *s, const double *v, tow_design_point *p);

/* The same from a vector normalized to [0, 1]^n (what NLopt sees). */
void tow_design_decode_unit(const tow_design_space *s, const double *u, tow_design_point *p);

/* The normalized vector of p's variables. */
void tow_design_encode_unit(const tow_design_space *s, const tow_design_point *p, double *u);

/* Value of a limited quantity for p, in the quantity's unit. */
double tow_design_quantity_value(const tow_design_space *s, const tow_design_point *p,
                                 tow_design_quantity q);

/* Constraint c at p: sign * (value - limit) / scale, <= 0 when kept. */
double tow_design_constraint_value(const tow_design_space *s, const tow_design_point *p,
                                   int c);

/* Move p into the constraints: F0 lowered to meet volume and power, levels
 * scaled to meet the excitation integral, time constants moved to meet the
 * gap, each with a 1e-9 relative margin inside the limit. Returns the number
 * of variables changed, or -1 when no point of the box keeps the
 * constraints (e.g. a gap the time-constant ranges cannot make). */
int tow_design_repair(const tow_design_space *s, tow_design_point *p);

/* A start from an existing muscle model (e.g. an entry to improve): its
 * architecture, and its excitation if that is a step function with at most
 * K pulses above the lowest level (each segment of the step is one pulse).
 * Values outside the search box are clamped; the constraints are not
 * enforced (tow_design_repair does that). Returns the number of clamped
 * variables, or -1 with the reason in why (an excitation the parameterization
 * cannot express). */
int tow_design_point_from_model(const tow_design_space *s, const tow_muscle *m,
                                tow_design_point *p, char *why, size_t why_size);

/* The entry as .msl text (caller frees): one muscle NAME, the comment (may be
 * NULL; "* /" inside it is broken up) at the top, numbers written in the
 * shortest form that reads back exactly. NULL when memory runs out. */
char *tow_design_msl_text(const tow_design_point *p, const char *name, const char *comment);

/* ---- One candidate against the field (design_eval.c) ---- */

typedef enum {
    TOW_DESIGN_OBJ_WORST = 0,   /* the smallest pull over the field (default) */
    TOW_DESIGN_OBJ_MEAN,        /* the mean pull */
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
    tow_design_objective objective;     /* how pulls become one number */
    int threads;                        /* matches of one evaluation in parallel (>= 1) */
    const char *name;                   /* the candidate's muscle name (and entry id) */
} tow_design_problem;

/* Everything one evaluation finds. */
typedef struct {
    int legal;                  /* 1: the .msl text passed the entry check */
    char why[256];              /* when !legal: the first rule broken, with its numbers */
    int simulated;              /* 1: the matches were played (model built) */
    double objective;           /* the score (higher is better); see tow_design_objective */
    double worst_pull_m;        /* smallest pull over the field, m */
    double mean_pull_m;         /* mean pull, m */
    int wins;                   /* matches won (decided as in a tournament) */
    int failures;               /* matches whose simulation failed (each scored as a loss) */
    int opponent_count;         /* entries in the arrays below */
    double *pull_m;             /* per opponent: how far it pulled the block toward its own
                                   side at t = 1 s, m; TOW_DESIGN_FAIL_PULL_M on failure (owned) */
    int *won;                   /* per opponent: 1 won, 0 lost (owned) */
    double *x_integral_m_s;     /* per opponent: integral of x, oriented like pull (owned) */
} tow_design_eval;

/* Pull of the entry on `side` from a match, with a failed match a loss of
 * TOW_DESIGN_FAIL_PULL_M, never 0 (a 0 would be a tie the search could seek). */
double tow_design_match_pull(const tow_match_result *r, int side);

/* Score pulls and wins of n matches as objective o. */
double tow_design_score(tow_design_objective o, const double *pull_m, const int *won, int n);

/* Evaluate p: write its text, parse it, check it against the rules, build
 * the model and play every opponent (in parallel), the candidate as muscle 1.
 * The engine mirrors matches exactly (tow_match_play), so as muscle 2 the
 * pulls would be identical: one side is played. A candidate that breaks a
 * rule is still simulated when its model builds (NLopt needs to see what the
 * constraint costs), but legal = 0 keeps it from being the answer; one that
 * does not build scores as losing every match. Returns 0, or -1 when memory
 * runs out. Free out with tow_design_eval_free. */
int tow_design_evaluate(const tow_design_problem *pb, const tow_design_point *p,
                        tow_design_eval *out);

int tow_design_eval_copy(tow_design_eval *dst, const tow_design_eval *src);
void tow_design_eval_free(tow_design_eval *e);

/* ---- The search (design.c) ---- */

/* Progress, reported after every evaluation (the callback decides how often to show it). */
typedef struct {
    const char *stage;          /* "starts", "global", "local", "polish" */
    const char *start;          /* the local stage's current start name, else NULL */
    long evals;                 /* evaluations done */
    long budget;                /* the search budget */
    double best_objective;      /* the best legal score so far (-inf before one) */
} tow_design_progress;

typedef void (*tow_design_progress_fn)(const tow_design_progress *p, void *ctx);

typedef struct {
    long evals;                 /* search budget: evaluations for starts + global + local */
    unsigned long seed;         /* nlopt_srand: same seed, same file */
    double global_fraction;     /* share of the budget for the global stage (0..1) */
    const tow_design_point *start; /* an extra start (e.g. from --start), may break the
                                      constraints (repaired first), or NULL */
    tow_design_progress_fn progress; /* may be NULL */
    void *progress_ctx;         /* its context */
} tow_design_options;

void tow_design_options_default(tow_design_options *o);

#define TOW_DESIGN_STARTS_MAX 12
#define TOW_DESIGN_START_NAME_MAX 48

/* One start of the local stage and what came of it. */
typedef struct {
    char name[TOW_DESIGN_START_NAME_MAX]; /* "constant 0.5", "late pulse", ... */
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
    tow_design_start starts[TOW_DESIGN_STARTS_MAX];
    int winning_start;          /* index in starts of the local run that found best, -1 if
                                   it came from the starts or the global stage directly */
    long evals;                 /* evaluations used by the search (<= options.evals) */
    long evals_global;          /* of which by ISRES */
    int global_code;            /* ISRES's return code (0 when the stage was skipped) */
    int global_ran;             /* 1 if the global stage ran */
    long evals_polish;          /* evaluations used by the final polish */
} tow_design_result;

/* Run the search. Returns 0 with a legal best, or -1 with the reason in diag
 * (no legal candidate at all, an NLopt call refused: a constraint an
 * algorithm would otherwise silently ignore, out of memory). */
int tow_design_run(const tow_design_problem *pb, const tow_design_options *opt,
                   tow_design_result *out, tow_diag_list *diag);

void tow_design_result_free(tow_design_result *r);

/* The structured starts (documented in docs/design.md): writes up to max
 * repaired points and their names, returns how many. */
int tow_design_structured_starts(const tow_design_space *s, tow_design_point *pts,
                                 char (*names)[TOW_DESIGN_START_NAME_MAX], int max);

/* ---- Sensitivity (design.c) ---- */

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
    char why[2][96];            /* when not legal: the rule or bound it breaks */
} tow_design_sensitivity;

/* Rows for every variable (var_count of them, caller's array). Evaluations
 * are not counted against the search budget. Returns evaluations used, -1 on memory. */
long tow_design_sensitivity_table(const tow_design_problem *pb, const tow_design_point *best,
                                  double best_objective, tow_design_sensitivity *rows);

#endif
