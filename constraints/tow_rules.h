/* tow_rules.h - the class rules (SPEC section 5) and the entry check.
 *
 * Stage between the reader and the model: a parsed .msl description
 * (tow_msl_file) is judged against a rules file and turned into a report
 * that lists every rule with the entry's value, the limit and the verdict,
 * plus the derived quantities (area, volume, vmax, power, excitation
 * integral). Nothing here prints: the command line decides how a report is
 * shown (text or JSON), the tournament uses it to disqualify entries.
 *
 * Every limit is data, read from a rules file (constraints/rules.txt is the
 * default, docs/rules.md its format), so next year's class can change them
 * without touching code. */
#ifndef TOW_RULES_H
#define TOW_RULES_H

#include <stddef.h>

#include "tow_diag.h"
#include "tow_model.h"
#include "tow_msl.h"

/* ---- The rules ---------------------------------------------------------- */

/* A lower and/or upper limit. A side that is `off` in the rules file does
 * not apply. Values are in the unit the field name says. */
typedef struct {
    int has_min;        /* 1 when the lower limit applies */
    double min;         /* lower limit (inclusive, with the boundary tolerance) */
    int line_min;       /* rules-file line of the `_min` key (0: not read from a file) */
    int has_max;        /* 1 when the upper limit applies */
    double max;         /* upper limit (inclusive, with the boundary tolerance) */
    int line_max;       /* rules-file line of the `_max` key */
} tow_rules_range;

typedef struct {
    char *path;                         /* the rules file read (owned) */

    /* Boundary tolerance: a value v passes an upper limit L when
     * v <= L + tolerance_relative * |L| + tolerance_absolute (and the mirror
     * for lower limits), so a value exactly at a limit passes whatever binary
     * rounding did to it, and one 1e-6 relative past it fails. */
    double tolerance_relative;          /* fraction of |limit|, 0 <= it <= 1e-7 */
    double tolerance_absolute;          /* in the limit's own unit (m, s, deg, cm^3, W, l0/s) */

    double sigma0_N_per_cm2;            /* max isometric stress: area A = F0 / sigma0, cm^2 */
    tow_rules_range volume_cm3;         /* rule `volume`: V = A l0, cm^3 */
    tow_rules_range fiber_length_m;     /* rule `fiber_length`: l0, m */
    tow_rules_range tendon_slack_length_m; /* rule `tendon_slack_length`: lsT, m */
    tow_rules_range pennation_deg;      /* rule `pennation`: alpha0, degrees */
    tow_rules_range vmax_per_s;         /* rule `vmax`: 1/timescale, optimal fiber lengths per s */
    tow_rules_range power_W;            /* rule `power`: F0 vmax l0, W */

    double excitation_from_s;           /* the excitation integral runs from here ... */
    double excitation_to_s;             /* ... to here (the match), s */
    tow_rules_range excitation_integral_s; /* rule `excitation_integral`: integral of the
                                           clamped excitation, s (excitation is unitless) */
    tow_rules_range excitation_value;   /* rule `excitation_range`: every point's value, unitless */
    tow_rules_range excitation_spacing_s; /* optional rule `excitation_spacing`: the least time
                                           between two excitation points, s (min side only;
                                           off when the rules file does not give it) */
    tow_rules_range activation_integral_s; /* optional rule `activation_integral`: integral of
                                           the activation over the excitation window, s (max
                                           side only; off when not given) */
    int has_excitation_points_max;      /* 1 when the point count is limited */
    int excitation_points_max;          /* rule `excitation_points`: most points allowed */

    tow_rules_range tau_act_s;          /* rule `tau_act`: activation time constant, s */
    tow_rules_range tau_deact_s;        /* rule `tau_deact`: deactivation time constant, s */
    tow_rules_range tau_gap_s;          /* rule `tau_gap`: tau_deact - tau_act, s */

    int has_fixed_damping;              /* 1: damping must be absent or equal to ... */
    double fixed_damping_norm;          /* ... this (rule `fixed_damping`), normalized */
    int line_fixed_damping;             /* its rules-file line */
    int has_fixed_model;                /* 1: muscle_model must be absent or equal to ... */
    int fixed_muscle_model;             /* ... this (rule `fixed_model`) */
    int line_fixed_model;               /* its rules-file line */
    int tendon_curve_default;           /* 1: tendon curve absent or the default (rule `fixed_curve`) */
    int active_curve_default;           /* 1: active curve absent or the default (rule `fixed_curve`) */
    int passive_curve_absent;           /* 1: no passive curve allowed (rule `fixed_curve`) */
} tow_rules;

/* Read a rules file. Returns 0, or -1 with errors naming file:line in diag
 * (unknown, duplicate or missing key, bad number, wrong unit, min > max...).
 * On -1 *out is still safe to pass to tow_rules_free. */
int tow_rules_read(const char *path, tow_rules *out, tow_diag_list *diag);

/* The same from memory; name is used in messages. */
int tow_rules_parse(const char *name, const char *text, size_t length,
                    tow_rules *out, tow_diag_list *diag);

void tow_rules_free(tow_rules *r);

/* Find a file shipped beside the default rules (NAME = "rules.txt" or
 * "house.msl"): $TOW_DATA_DIR/NAME, then next to the running program
 * (../constraints/NAME for a build tree, ../share/tow/NAME installed).
 * Writes the path to buf and returns 0, or -1 when none exists. */
int tow_rules_find_data(const char *name, char *buf, size_t size);

/* The rules a command judges by: the file at path, or the default rules
 * file (tow_rules_find_data("rules.txt")) when path is NULL. Every command
 * that judges entries (check, submit, tournament, design, serve) loads its
 * rules here, so they cannot differ in what they read. 0, or -1 with the
 * reasons in diag (a missing default file is one error without a file;
 * a bad rules file gives its file:line errors). *out is safe to free
 * either way. */
int tow_rules_load(const char *path, tow_rules *out, tow_diag_list *diag);

/* Does value pass limit on this side, with the rules' boundary tolerance? */
int tow_rules_within_max(const tow_rules *r, double value, double max);
int tow_rules_within_min(const tow_rules *r, double value, double min);

/* Does value keep the range (each side that applies, with the boundary
 * tolerance)? The one test behind every verdict on a number. */
int tow_rules_in_range(const tow_rules *r, const tow_rules_range *range, double value);

/* ---- The quantities the rules limit (quantities.c) ------------------------ */

/* Each formula once, used by the checker, the design search and the sweep,
 * so a design at the limit is legal for all of them or for none. */
double tow_rules_area_cm2(const tow_rules *r, double max_force_N);            /* A = F0 / sigma0 */
double tow_rules_volume_cm3(const tow_rules *r, double max_force_N,
                            double optimal_fiber_length_m);                   /* V = A l0 */
double tow_rules_vmax_per_s(double timescale_s);                              /* 1 / tau_c */
double tow_rules_power_W(double max_force_N, double vmax_per_s,
                         double optimal_fiber_length_m);                      /* F0 vmax l0 */
double tow_rules_tau_gap_s(double tau_act_s, double tau_deact_s);             /* tau_deact - tau_act */
/* The same formulas solved for F0: the force at which a fiber of length l0
 * (and speed vmax) has the given volume (power). */
double tow_rules_force_at_volume_N(const tow_rules *r, double volume_cm3,
                                   double optimal_fiber_length_m);
double tow_rules_force_at_power_N(double power_W, double vmax_per_s,
                                  double optimal_fiber_length_m);

/* The integral over the rules' window (excitation_from_s .. excitation_to_s)
 * of an excitation exactly as the simulator evaluates it: ends held,
 * clamped to [0, 1] (SPEC 3), for any finite point times. f may be NULL (no
 * excitation: 0). */
double tow_rules_excitation_integral_s(const tow_rules *r, const tow_function *f);

/* The quantities of a built model (what a sweep or a design search varies). */
typedef struct {
    double area_cm2;            /* A = F0 / sigma0 */
    double volume_cm3;          /* V = A l0 */
    double vmax_per_s;          /* 1 / timescale */
    double power_W;             /* F0 vmax l0 */
    double pennation_deg;       /* alpha0 */
    double tau_gap_s;           /* tau_deact - tau_act */
} tow_rules_quantities;

/* Measure m into q and judge its numbers by the rules on them (volume,
 * fiber_length, tendon_slack_length, pennation, vmax, power, tau_act,
 * tau_deact, tau_gap) with the checker's formulas and range test. Returns
 * the first rule broken, or -1 when it keeps them all. (The excitation and
 * the fixed values are not a model's numbers: the checker judges them.) */
int tow_rules_model_breaks(const tow_rules *r, const tow_muscle *m, tow_rules_quantities *q);

/* The activation integral over the rules' excitation window of a built
 * model (tow_muscle_activation_integral at rtol 1e-10). 0, or -1 (diag). */
int tow_rules_activation_integral_s(const tow_rules *r, const tow_muscle *m, double *out,
                                    tow_diag_list *diag);

/* ---- The check report --------------------------------------------------- */

/* Rule ids, as they appear in reports and JSON (tow_rule_name). */
typedef enum {
    TOW_RULE_VOLUME = 0,
    TOW_RULE_FIBER_LENGTH,
    TOW_RULE_TENDON_SLACK_LENGTH,
    TOW_RULE_PENNATION,
    TOW_RULE_VMAX,
    TOW_RULE_POWER,
    TOW_RULE_EXCITATION_INTEGRAL,
    TOW_RULE_EXCITATION_RANGE,
    TOW_RULE_EXCITATION_POINTS,
    TOW_RULE_EXCITATION_FUNCTION,   /* excitation usable at all: over time, supported
                                       format, strictly increasing times */
    TOW_RULE_TAU_ACT,
    TOW_RULE_TAU_DEACT,
    TOW_RULE_TAU_GAP,
    TOW_RULE_FIXED_DAMPING,
    TOW_RULE_FIXED_CURVE,
    TOW_RULE_FIXED_MODEL,
    TOW_RULE_VMAX_CONSISTENCY,
    TOW_RULE_ONE_MUSCLE,
    TOW_RULE_MISSING_PARAMETER,
    TOW_RULE_UNREADABLE,
    TOW_RULE_SELF_CONTAINED,        /* an entry is one file: no #include */
    TOW_RULE_MODEL,                 /* the engine's model builder refuses the muscle
                                       (added by the entry pipeline, entry/) */
    TOW_RULE_EXCITATION_SPACING,    /* optional: the closest excitation points, s */
    TOW_RULE_ACTIVATION_INTEGRAL,   /* optional: integral of the activation, s (judged by
                                       the entry pipeline on the built model) */
    TOW_RULE_COUNT
} tow_rule_id;

/* "volume", "fiber_length", ... ; "?" for an id out of range. */
const char *tow_rule_name(tow_rule_id id);

typedef enum {
    TOW_CHECK_PASS = 0,     /* the entry keeps the rule */
    TOW_CHECK_FAIL,         /* the entry breaks the rule: a violation */
    TOW_CHECK_SKIPPED,      /* not checked: a value it needs is missing or already broken */
    TOW_CHECK_OFF           /* the rules file switches this rule off */
} tow_check_status;

const char *tow_check_status_name(tow_check_status s);   /* "pass", "fail", "skipped", "off" */

/* One rule applied to the entry. A rule may appear more than once (one
 * `missing_parameter` per missing keyword, one `fixed_curve` per curve). */
typedef struct {
    tow_rule_id rule;           /* which rule */
    tow_check_status status;    /* the verdict */
    double value;               /* the entry's value, in unit; NAN when there is none */
    double min, max;            /* the limits that apply, in unit; NAN for a side without one */
    double limit;               /* for a failure the limit broken, else NAN */
    const char *unit;           /* unit of value and limits ("cm^3", "m", "s", ...; "" unitless) */
    char *file;                 /* source of the value (owned; NULL when not tied to a file) */
    int line;                   /* its 1-based line; 0 when not tied to a line */
    char *message;              /* one line explaining the verdict with the numbers (owned) */
} tow_check_result;

/* Values computed from the entry; NAN when they cannot be computed. */
typedef struct {
    double area_cm2;            /* A = F0 / sigma0 */
    double volume_cm3;          /* V = A l0 */
    double vmax_per_s;          /* 1 / timescale, optimal fiber lengths per second */
    double power_W;             /* F0 vmax l0 */
    double excitation_integral_s; /* integral of the clamped excitation over the match */
    int excitation_points;      /* points in the excitation (0 without one) */
} tow_check_derived;

typedef struct {
    char *path;                 /* the entry file (owned) */
    char *muscle;               /* the entry's muscle name (owned; NULL when none or several) */
    int read_failed;            /* 1: the reader refused the file (rule `unreadable`) */
    int file_count;             /* files the reader used: the entry and its #includes */
    int valid;                  /* 1: read, and no rule broken */
    int violation_count;        /* results with status TOW_CHECK_FAIL */
    int result_count;           /* entries in results */
    int result_capacity;        /* allocated slots */
    tow_check_result *results;  /* every rule applied, in a fixed order (owned) */
    tow_diag_list warnings;     /* reader and checker warnings (never make an entry illegal) */
    tow_check_derived derived;  /* area, volume, vmax, power, excitation integral */
} tow_check_report;

/* Judge a parsed entry. Pure: reads only rules and file. Returns 0, or -1
 * when memory runs out (the report is then incomplete and not valid).
 * Commands do not call this directly: the entry pipeline (entry/tow_entry.h)
 * reads, checks and builds in one path, so its verdict includes what the
 * model builder refuses. */
int tow_check_msl(const tow_rules *rules, const tow_msl_file *file,
                  tow_check_report *out);

/* ---- The entry pipeline's findings (entry/entry.c) ----------------------- */
/* The checker writes every report; the pipeline gives it what it found
 * besides the rules through these. Each returns 0, or -1 when memory ran
 * out (the report is then incomplete and not valid). */

/* An empty report of path (no results, not valid yet), derived values NAN. */
int tow_check_report_start(tow_check_report *r, const char *path, int file_count);

/* A violation of rule found outside the rules' checks (the muscle
 * selection, rule `one_muscle`): the report is not valid. */
int tow_check_violation(tow_check_report *r, tow_rule_id rule, const char *file, int line,
                        const char *message);

/* The verdict on a file the reader refused: a new report, read_failed, the
 * reader's errors as `unreadable` violations and its warnings kept. */
int tow_check_unreadable(tow_check_report *r, const char *path, const tow_diag_list *diag);

/* The builder's refusals (errors of diag) as `model` violations. */
int tow_check_unbuildable(tow_check_report *r, const char *path, const tow_diag_list *diag);

/* A new report of a file read without rules: valid, the muscle's name. */
int tow_check_unjudged(tow_check_report *r, const char *path, int file_count,
                       const char *muscle);

/* Memory ran out while the report was made: it is incomplete, not valid. */
void tow_check_incomplete(tow_check_report *r);

/* Add the warnings of diag (its errors left out) before (prepend) or after
 * the report's own. */
void tow_check_keep_warnings(tow_check_report *r, const tow_diag_list *diag, int prepend);

/* The optional rule activation_integral, judged on the built model m (the
 * activation is simulated, which tow_check_msl never does): nothing when
 * the rules switch it off, else one result, a pass or a violation, at the
 * excitation's file and line. */
int tow_check_activation(const tow_rules *rules, const tow_muscle *m, tow_check_report *r);

/* Results of one rule: the first one at or after *index, or NULL. */
const tow_check_result *tow_check_find(const tow_check_report *r, tow_rule_id rule, int *index);

void tow_check_report_free(tow_check_report *r);

#endif
