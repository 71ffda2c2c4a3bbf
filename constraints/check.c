/* check.c - judge a parsed entry against the rules (SPEC section 5).
 *
 * Pure: a tow_msl_file and a tow_rules in, a tow_check_report out, nothing
 * printed. Every rule appears in the report with the entry's value, the
 * limit and the verdict, so a student sees how close to each limit the
 * design is, not only what broke. A rule whose inputs are missing or
 * already broken is reported as skipped rather than failed, so an entry that
 * breaks one rule reports exactly that one rule.
 *
 * The checker is the one writer of a tow_check_report: what the entry
 * pipeline finds besides the rules (an unreadable file, the muscle
 * selection, the builder's refusals, the optional activation integral,
 * which needs the built model) goes in through the tow_check_* functions at
 * the end of this file, with the same fields and the same count.
 *
 * The excitation integral is computed on the very function the simulator
 * builds (tow_function with held ends, integrated clamped to [0, 1] by
 * tow_function_integral_clamped): no second integrator that could disagree
 * with the matches at the 0.5 boundary. */
#include "tow_rules.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tow_function.h"
#include "tow_model.h"
#include "tow_util.h"


static const char *const rule_names[TOW_RULE_COUNT] = {
    [TOW_RULE_VOLUME] = "volume",
    [TOW_RULE_FIBER_LENGTH] = "fiber_length",
    [TOW_RULE_TENDON_SLACK_LENGTH] = "tendon_slack_length",
    [TOW_RULE_PENNATION] = "pennation",
    [TOW_RULE_VMAX] = "vmax",
    [TOW_RULE_POWER] = "power",
    [TOW_RULE_EXCITATION_INTEGRAL] = "excitation_integral",
    [TOW_RULE_EXCITATION_RANGE] = "excitation_range",
    [TOW_RULE_EXCITATION_POINTS] = "excitation_points",
    [TOW_RULE_EXCITATION_FUNCTION] = "excitation_function",
    [TOW_RULE_TAU_ACT] = "tau_act",
    [TOW_RULE_TAU_DEACT] = "tau_deact",
    [TOW_RULE_TAU_GAP] = "tau_gap",
    [TOW_RULE_FIXED_DAMPING] = "fixed_damping",
    [TOW_RULE_FIXED_CURVE] = "fixed_curve",
    [TOW_RULE_FIXED_MODEL] = "fixed_model",
    [TOW_RULE_VMAX_CONSISTENCY] = "vmax_consistency",
    [TOW_RULE_ONE_MUSCLE] = "one_muscle",
    [TOW_RULE_MISSING_PARAMETER] = "missing_parameter",
    [TOW_RULE_UNREADABLE] = "unreadable",
    [TOW_RULE_SELF_CONTAINED] = "self_contained",
    [TOW_RULE_MODEL] = "model",
    [TOW_RULE_EXCITATION_SPACING] = "excitation_spacing",
    [TOW_RULE_ACTIVATION_INTEGRAL] = "activation_integral",
};

const char *tow_rule_name(tow_rule_id id)
{
    return id >= 0 && id < TOW_RULE_COUNT ? rule_names[id] : "?";
}

const char *tow_check_status_name(tow_check_status s)
{
    switch (s) {
    case TOW_CHECK_PASS: return "pass";
    case TOW_CHECK_FAIL: return "fail";
    case TOW_CHECK_SKIPPED: return "skipped";
    case TOW_CHECK_OFF: return "off";
    }
    return "?";
}

/* ---- Building the report ------------------------------------------------- */

typedef struct {
    const tow_rules *rules;
    const tow_msl_file *file;
    tow_check_report *report;
    int out_of_memory;          /* set when any allocation failed */
} ctx;

/* The one place a result enters a report: the checker's rules below and
 * the entry pipeline's findings (the tow_check_* functions at the end) both
 * come through here. A failure counts as a violation. 0, or -1 when memory
 * ran out (nothing appended). */
static int append(tow_check_report *r, tow_rule_id rule, tow_check_status status, double value,
                  double min, double max, double limit, const char *unit, const char *file,
                  int line, const char *message)
{
    if (r->result_count == r->result_capacity) {
        int cap = r->result_capacity ? 2 * r->result_capacity : 32;
        tow_check_result *items = realloc(r->results, (size_t)cap * sizeof *items);
        if (!items)
            return -1;
        r->results = items;
        r->result_capacity = cap;
    }
    tow_check_result *res = &r->results[r->result_count];
    res->rule = rule;
    res->status = status;
    res->value = value;
    res->min = min;
    res->max = max;
    res->limit = limit;
    res->unit = unit;
    res->file = file ? strdup(file) : NULL;
    res->line = line;
    res->message = strdup(message);
    if (!res->message || (file && !res->file)) {
        free(res->file);
        free(res->message);
        return -1;
    }
    r->result_count++;
    if (status == TOW_CHECK_FAIL)
        r->violation_count++;
    return 0;
}

/* Where a value was written; the entry itself when it was not. */
static tow_srcloc loc_or_file(const ctx *c, tow_srcloc where)
{
    if (!where.file) {
        where.file = c->file ? c->file->path : c->report->path;
        where.line = 0;
    }
    return where;
}

static void add_result(ctx *c, tow_rule_id rule, tow_check_status status, double value,
                       double min, double max, double limit, const char *unit,
                       tow_srcloc where, const char *fmt, ...)
    __attribute__((format(printf, 10, 11)));

static void add_result(ctx *c, tow_rule_id rule, tow_check_status status, double value,
                       double min, double max, double limit, const char *unit,
                       tow_srcloc where, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    where = loc_or_file(c, where);
    if (append(c->report, rule, status, value, min, max, limit, unit, where.file, where.line,
               buf) != 0)
        c->out_of_memory = 1;
}

/* A result with no numbers (pass/skip/off notes, shape rules). */
#define add_note(c, rule, status, where, ...) \
    add_result(c, rule, status, NAN, NAN, NAN, NAN, "", where, __VA_ARGS__)

static void warn(ctx *c, tow_srcloc where, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void warn(ctx *c, tow_srcloc where, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    where = loc_or_file(c, where);
    tow_diag_add(&c->report->warnings, TOW_DIAG_WARNING, where.file, where.line, "%s", buf);
}

/* a and b with the fewest digits (at least 4) that tell them apart, so
 * "0.0400000004 > 0.04" never shows as "0.04 > 0.04". */
static void format_pair(char *sa, char *sb, size_t size, double a, double b)
{
    tow_format_pair(sa, sb, size, a, b, 4);
}

/* v as the shortest text that reads back to it ("0.1", "0.10000001"):
 * inputs in messages are shown exactly, never rounded to 6 digits. */
#define EXACT(v) tow_format_exact((char[40]){0}, 40, (v))

/* ---- Range rules ---------------------------------------------------------- */

typedef struct {
    tow_rule_id rule;       /* which rule */
    const char *label;      /* what is measured, as the .msl keyword or quantity */
    const char *unit;       /* unit of the stored value and limits */
    const char *shown_unit; /* unit in the message */
    double shown_scale;     /* message number = stored value * shown_scale */
    int as_written;         /* 1: the value is a number of the file, shown exactly as read
                               (0: derived, shown with the fewest digits that tell it from
                               the limit) */
    char file_unit;         /* the value is a number of the file in seconds ('s') or
                               metres ('m'): a value 100 or 1000 times too large is told
                               what the student probably meant; 0: no such hint */
} range_rule;

static const range_rule R_VOLUME = {TOW_RULE_VOLUME, "volume", "cm^3", "cm^3", 1, 0, 0};
static const range_rule R_FIBER = {TOW_RULE_FIBER_LENGTH, "optimal_fiber_length", "m", "m", 1,
                                   1, 'm'};
static const range_rule R_SLACK = {TOW_RULE_TENDON_SLACK_LENGTH, "tendon_slack_length", "m",
                                   "m", 1, 1, 'm'};
static const range_rule R_PENNATION = {TOW_RULE_PENNATION, "pennation_angle", "deg", "deg", 1,
                                       1, 0};
static const range_rule R_VMAX = {TOW_RULE_VMAX, "vmax", "l0/s", "l0/s", 1, 0, 0};
static const range_rule R_POWER = {TOW_RULE_POWER, "power", "W", "W", 1, 0, 0};
static const range_rule R_INTEGRAL = {TOW_RULE_EXCITATION_INTEGRAL, "excitation integral", "s",
                                      "s", 1, 0, 0};
static const range_rule R_SPACING = {TOW_RULE_EXCITATION_SPACING, "closest excitation points",
                                     "s", "ms", 1000, 0, 0};
static const range_rule R_TAU_ACT = {TOW_RULE_TAU_ACT, "activation_timeconstant", "s", "ms",
                                     1000, 0, 's'};
static const range_rule R_TAU_DEACT = {TOW_RULE_TAU_DEACT, "deactivation_timeconstant", "s",
                                       "ms", 1000, 0, 's'};
static const range_rule R_TAU_GAP = {TOW_RULE_TAU_GAP, "tau_deact - tau_act", "s", "ms",
                                     1000, 0, 0};

/* A value and its limit in a message: a number of the file exactly as read,
 * a derived one with the fewest digits that tell it from the limit. */
static void shown_pair(const range_rule *rr, char *sv, char *sl, size_t size, double v,
                       double limit)
{
    if (rr->as_written && rr->shown_scale == 1) {
        tow_format_exact(sv, size, v);
        tow_format_exact(sl, size, limit);
    } else {
        format_pair(sv, sl, size, v, limit);
    }
}

/* A value of the file above its limit that would be within it divided by
 * 1000 (milliseconds written for seconds) or by 100 or 1000 (centimetres or
 * millimetres written for metres): "; .msl times are in seconds, so 10 is
 * 10 s: for 10 ms write 0.01". "" otherwise (buf). */
static const char *unit_hint(const range_rule *rr, const tow_rules_range *lim, double value,
                             char *buf, size_t size)
{
    buf[0] = '\0';
    if (!rr->file_unit || !lim->has_max || !(value > lim->max))
        return buf;
    static const struct { char unit; double factor; const char *what, *small; } slips[] = {
        {'s', 1000, "times are in seconds", "ms"},
        {'m', 100, "lengths are in metres", "cm"},
        {'m', 1000, "lengths are in metres", "mm"},
    };
    for (size_t i = 0; i < sizeof slips / sizeof slips[0]; i++) {
        double meant = value / slips[i].factor;
        if (slips[i].unit != rr->file_unit || (lim->has_min && meant < lim->min) ||
            meant > lim->max)
            continue;
        char written[40], fixed[40];
        tow_format_exact(written, sizeof written, value);
        tow_format_exact(fixed, sizeof fixed, meant);
        snprintf(buf, size, "; .msl %s, so %s is %s %s: for %s %s write %s", slips[i].what,
                 written, written, rr->file_unit == 's' ? "s" : "m", written, slips[i].small,
                 fixed);
        return buf;
    }
    return buf;
}

/* Judge value against lim; detail (may be NULL) says how value was derived.
 * Returns 1 when the value passes (or the rule is off). */
static int check_range(ctx *c, const range_rule *rr, const tow_rules_range *lim, double value,
                       tow_srcloc where, const char *detail)
{
    double min = lim->has_min ? lim->min : NAN;
    double max = lim->has_max ? lim->max : NAN;
    const char *u = rr->shown_unit;
    double k = rr->shown_scale;
    char sv[64], sl[64], sl2[64];
    char extra[512] = "";
    if (detail)
        snprintf(extra, sizeof extra, " (%s)", detail);
    if (!lim->has_min && !lim->has_max) {
        add_result(c, rr->rule, TOW_CHECK_OFF, value, min, max, NAN, rr->unit, where,
                   "%s: no limit in the rules", rr->label);
        return 1;
    }
    if (lim->has_max && !tow_rules_within_max(c->rules, value, lim->max)) {
        char hint[256];
        shown_pair(rr, sv, sl, sizeof sv, value * k, lim->max * k);
        add_result(c, rr->rule, TOW_CHECK_FAIL, value, min, max, lim->max, rr->unit, where,
                   "%s %s %s > %s %s%s%s", rr->label, sv, u, sl, u, extra,
                   unit_hint(rr, lim, value, hint, sizeof hint));
        return 0;
    }
    if (lim->has_min && !tow_rules_within_min(c->rules, value, lim->min)) {
        shown_pair(rr, sv, sl, sizeof sv, value * k, lim->min * k);
        add_result(c, rr->rule, TOW_CHECK_FAIL, value, min, max, lim->min, rr->unit, where,
                   "%s %s %s < %s %s%s", rr->label, sv, u, sl, u, extra);
        return 0;
    }
    snprintf(sv, sizeof sv, "%.4g", value * k);
    if (lim->has_min && lim->has_max) {
        snprintf(sl, sizeof sl, "%.4g", lim->min * k);
        snprintf(sl2, sizeof sl2, "%.4g", lim->max * k);
        add_result(c, rr->rule, TOW_CHECK_PASS, value, min, max, NAN, rr->unit, where,
                   "%s %s %s within [%s, %s] %s%s", rr->label, sv, u, sl, sl2, u, extra);
    } else {
        snprintf(sl, sizeof sl, "%.4g", (lim->has_max ? lim->max : lim->min) * k);
        add_result(c, rr->rule, TOW_CHECK_PASS, value, min, max, NAN, rr->unit, where,
                   "%s %s %s %s %s %s%s", rr->label, sv, u, lim->has_max ? "<=" : ">=", sl, u,
                   extra);
    }
    return 1;
}

static void skip(ctx *c, tow_rule_id rule, tow_srcloc where, const char *why)
{
    add_note(c, rule, TOW_CHECK_SKIPPED, where, "%s: not checked, %s", tow_rule_name(rule), why);
}

/* ---- Entry shape ------------------------------------------------------------ */

static int check_one_muscle(ctx *c)
{
    const tow_msl_file *f = c->file;
    tow_srcloc where = {f->path, 0};
    if (f->muscle_count == 1) {
        add_note(c, TOW_RULE_ONE_MUSCLE, TOW_CHECK_PASS, f->muscles[0].where,
                 "one muscle besides defaultmuscle: %s", f->muscles[0].name);
        return 1;
    }
    if (f->muscle_count == 0) {
        add_note(c, TOW_RULE_ONE_MUSCLE, TOW_CHECK_FAIL, where,
                 "no muscle besides defaultmuscle: an entry has exactly one");
        return 0;
    }
    char names[256] = "";
    for (int i = 0; i < f->muscle_count; i++) {
        size_t used = strlen(names);
        snprintf(names + used, sizeof names - used, "%s%s", i ? ", " : "",
                 f->muscles[i].name ? f->muscles[i].name : "?");
    }
    add_note(c, TOW_RULE_ONE_MUSCLE, TOW_CHECK_FAIL, f->muscles[1].where,
             "%d muscles besides defaultmuscle (%s): an entry has exactly one",
             f->muscle_count, names);
    return 0;
}

/* An entry is one file: what is stored and played is that file alone, so an
 * #include (which `tow submit` could not store with it) breaks a rule. */
static void check_self_contained(ctx *c)
{
    const tow_msl_file *f = c->file;
    tow_srcloc where = {f->path, 0};
    if (f->file_count <= 1) {
        add_note(c, TOW_RULE_SELF_CONTAINED, TOW_CHECK_PASS, where, "one self-contained file");
        return;
    }
    add_note(c, TOW_RULE_SELF_CONTAINED, TOW_CHECK_FAIL, where,
             "the entry #includes %d other file%s (%s%s): an entry is one self-contained "
             "file; paste the included text into it", f->file_count - 1,
             f->file_count == 2 ? "" : "s", f->files[1], f->file_count > 2 ? ", ..." : "");
}

/* The reader's misspelling of keyword in muscle m or its defaultmuscle
 * (`max_forse`), or NULL: a missing parameter is then reported where the
 * student wrote it. */
static const tow_msl_misspelling *misspelling_of(const ctx *c, const tow_msl_muscle *m,
                                                 const char *keyword)
{
    const tow_msl_file *f = c->file;
    for (int pass = 0; f && pass < 2; pass++)
        for (int i = 0; i < f->misspelling_count; i++) {
            const tow_msl_misspelling *x = &f->misspellings[i];
            if (!strcmp(x->meant, keyword) &&
                !strcmp(x->muscle, pass == 0 ? (m->name ? m->name : "") : "defaultmuscle"))
                return x;
        }
    return NULL;
}

/* Every design parameter must be given by the muscle or its defaultmuscle. */
static void check_missing(ctx *c, const tow_msl_muscle *m)
{
    const struct {
        const tow_msl_number *n;
        const char *keyword;
    } need[] = {
        {&m->max_force, "max_force"},
        {&m->optimal_fiber_length, "optimal_fiber_length"},
        {&m->tendon_slack_length, "tendon_slack_length"},
        {&m->pennation_angle, "pennation_angle"},
        {&m->activation_timeconstant, "activation_timeconstant"},
        {&m->deactivation_timeconstant, "deactivation_timeconstant"},
    };
    int missing = 0;
    for (size_t i = 0; i < sizeof need / sizeof need[0]; i++)
        if (!need[i].n->given) {
            const tow_msl_misspelling *typo = misspelling_of(c, m, need[i].keyword);
            if (typo)
                add_note(c, TOW_RULE_MISSING_PARAMETER, TOW_CHECK_FAIL, typo->where,
                         "muscle %s: missing %s: this line says '%s' (did you mean %s?)",
                         m->name, need[i].keyword, typo->keyword, typo->meant);
            else
                add_note(c, TOW_RULE_MISSING_PARAMETER, TOW_CHECK_FAIL, m->where,
                         "muscle %s: missing %s (give it in the muscle or in defaultmuscle)",
                         m->name, need[i].keyword);
            missing++;
        }
    if (!m->timescale.given && !m->max_contraction_velocity.given) {
        const tow_msl_misspelling *typo = misspelling_of(c, m, "timescale");
        if (!typo)
            typo = misspelling_of(c, m, "max_contraction_velocity");
        if (typo)
            add_note(c, TOW_RULE_MISSING_PARAMETER, TOW_CHECK_FAIL, typo->where,
                     "muscle %s: missing timescale (or max_contraction_velocity): this line "
                     "says '%s' (did you mean %s?)", m->name, typo->keyword, typo->meant);
        else
            add_note(c, TOW_RULE_MISSING_PARAMETER, TOW_CHECK_FAIL, m->where,
                     "muscle %s: missing timescale (or max_contraction_velocity): vmax is a "
                     "design variable", m->name);
        missing++;
    }
    if (!missing)
        add_note(c, TOW_RULE_MISSING_PARAMETER, TOW_CHECK_PASS, m->where,
                 "every design parameter is given");
}

/* ---- Architecture ------------------------------------------------------------ */

static void check_architecture(ctx *c, const tow_msl_muscle *m)
{
    const tow_rules *r = c->rules;
    tow_check_derived *d = &c->report->derived;
    const tow_msl_number *f0 = &m->max_force, *l0 = &m->optimal_fiber_length;
    int force_ok = f0->given && f0->value > 0 && isfinite(f0->value);
    char detail[512];

    /* volume = (F0 / sigma0) * l0 */
    if (!f0->given || !l0->given) {
        skip(c, TOW_RULE_VOLUME, m->where, "needs max_force and optimal_fiber_length");
    } else if (!force_ok) {
        add_result(c, TOW_RULE_VOLUME, TOW_CHECK_FAIL, NAN, NAN, NAN, NAN, "cm^3", f0->where,
                   "max_force %s N: a muscle needs a positive, finite force", EXACT(f0->value));
    } else {
        d->area_cm2 = tow_rules_area_cm2(r, f0->value);
        d->volume_cm3 = tow_rules_volume_cm3(r, f0->value, l0->value);
        snprintf(detail, sizeof detail, "max_force %s N x optimal_fiber_length %.12g cm / %s N/cm^2",
                 EXACT(f0->value), l0->value * 100.0, EXACT(r->sigma0_N_per_cm2));
        check_range(c, &R_VOLUME, &r->volume_cm3, d->volume_cm3, f0->where, detail);
    }

    if (l0->given)
        check_range(c, &R_FIBER, &r->fiber_length_m, l0->value, l0->where, NULL);
    else
        skip(c, TOW_RULE_FIBER_LENGTH, m->where, "optimal_fiber_length missing");

    if (m->tendon_slack_length.given)
        check_range(c, &R_SLACK, &r->tendon_slack_length_m, m->tendon_slack_length.value,
                    m->tendon_slack_length.where, NULL);
    else
        skip(c, TOW_RULE_TENDON_SLACK_LENGTH, m->where, "tendon_slack_length missing");

    if (m->pennation_angle.given)
        check_range(c, &R_PENNATION, &r->pennation_deg, m->pennation_angle.value,
                    m->pennation_angle.where, NULL);
    else
        skip(c, TOW_RULE_PENNATION, m->where, "pennation_angle missing");

    /* vmax: 1/timescale, or max_contraction_velocity; both must then agree. */
    const tow_msl_number *ts = &m->timescale, *mcv = &m->max_contraction_velocity;
    int vmax_known = 0;
    if (ts->given && mcv->given) {
        double from_ts = 1.0 / ts->value;
        char a[64], b[64];
        tow_format_exact(a, sizeof a, mcv->value);      /* as written */
        tow_format_exact(b, sizeof b, from_ts);
        if (tow_vmax_agrees(mcv->value, ts->value)) {
            add_result(c, TOW_RULE_VMAX_CONSISTENCY, TOW_CHECK_PASS, mcv->value, NAN, NAN, NAN,
                       "l0/s", mcv->where, "max_contraction_velocity %s l0/s = 1 / timescale "
                       "(%s s)", a, EXACT(ts->value));
            vmax_known = 1;
        } else {
            add_result(c, TOW_RULE_VMAX_CONSISTENCY, TOW_CHECK_FAIL, mcv->value, NAN, NAN,
                       from_ts, "l0/s", mcv->where,
                       "max_contraction_velocity %s l0/s disagrees with 1 / timescale = %s l0/s "
                       "(timescale %s s, line %d): give one of the two, or make "
                       "vmax x timescale = 1 within %g", a, b, EXACT(ts->value), ts->where.line,
                       TOW_VMAX_AGREEMENT_REL);
        }
    } else {
        add_note(c, TOW_RULE_VMAX_CONSISTENCY, TOW_CHECK_PASS, ts->given ? ts->where : mcv->where,
                 "only one of timescale and max_contraction_velocity is given");
        vmax_known = ts->given || mcv->given;
    }
    tow_srcloc vmax_where = ts->given ? ts->where : mcv->where;
    int vmax_ok = 0;
    if (!vmax_known) {
        skip(c, TOW_RULE_VMAX, vmax_where, ts->given || mcv->given
             ? "timescale and max_contraction_velocity disagree"
             : "timescale (or max_contraction_velocity) missing");
    } else if (ts->given && !(ts->value > 0 && isfinite(ts->value))) {
        add_result(c, TOW_RULE_VMAX, TOW_CHECK_FAIL, NAN, NAN, NAN, NAN, "l0/s", ts->where,
                   "timescale %s s: must be positive and finite (vmax = 1 / timescale)",
                   EXACT(ts->value));
    } else {
        d->vmax_per_s = ts->given ? tow_rules_vmax_per_s(ts->value) : mcv->value;
        if (ts->given)
            snprintf(detail, sizeof detail, "1 / timescale %s s", EXACT(ts->value));
        check_range(c, &R_VMAX, &r->vmax_per_s, d->vmax_per_s, vmax_where,
                    ts->given ? detail : NULL);
        vmax_ok = d->vmax_per_s > 0 && isfinite(d->vmax_per_s);
    }

    /* power = F0 vmax l0 */
    if (!force_ok || !l0->given || !vmax_ok) {
        skip(c, TOW_RULE_POWER, f0->where,
             "needs a valid max_force, optimal_fiber_length and vmax");
    } else {
        d->power_W = tow_rules_power_W(f0->value, d->vmax_per_s, l0->value);
        snprintf(detail, sizeof detail, "max_force %s N x vmax %s l0/s x optimal_fiber_length %s m",
                 EXACT(f0->value), EXACT(d->vmax_per_s), EXACT(l0->value));
        check_range(c, &R_POWER, &r->power_W, d->power_W, f0->where, detail);
    }
}

/* ---- Excitation ------------------------------------------------------------------ */

/* The excitation must be something the simulator can use: a function of
 * time, in a supported format, with strictly increasing times (two points
 * at the same time make a step ambiguous and a spline or line ill-defined).
 * Returns 1 when usable. */
static int check_excitation_function(ctx *c, const tow_msl_muscle *m)
{
    const tow_msl_curve *e = &m->excitation;
    if (m->excitation_abscissa && strcmp(m->excitation_abscissa, "time")) {
        add_note(c, TOW_RULE_EXCITATION_FUNCTION, TOW_CHECK_FAIL, e->where,
                 "excitation over `%s`: the simulator only uses excitations over time",
                 m->excitation_abscissa);
        return 0;
    }
    if (m->excitation_format == TOW_EXC_FORMAT_GCV || e->gcv) {
        add_note(c, TOW_RULE_EXCITATION_FUNCTION, TOW_CHECK_FAIL,
                 m->excitation_format_where.file ? m->excitation_format_where : e->where,
                 "excitation_format gcv_spline is not supported (use step_function, linear or "
                 "spline_fit)");
        return 0;
    }
    /* What the model builder requires of any curve (the same function). */
    char why[256];
    if (!tow_function_points_usable(e->kind, e->x, e->y, e->n, why, sizeof why)) {
        add_note(c, TOW_RULE_EXCITATION_FUNCTION, TOW_CHECK_FAIL, e->where,
                 "excitation: %s", why);
        return 0;
    }
    for (int i = 1; i < e->n; i++) {
        if (!(e->x[i] > e->x[i - 1])) {
            add_note(c, TOW_RULE_EXCITATION_FUNCTION, TOW_CHECK_FAIL, e->where,
                     "excitation points %d and %d are at times %.17g and %.17g s: times must "
                     "increase strictly", i, i + 1, e->x[i - 1], e->x[i]);
            return 0;
        }
    }
    add_note(c, TOW_RULE_EXCITATION_FUNCTION, TOW_CHECK_PASS, e->where,
             "excitation of time with %d strictly increasing points", e->n);
    return 1;
}

/* Returns 1 when the point count is within the limit (or unlimited). */
static int check_excitation_points(ctx *c, const tow_msl_curve *e)
{
    const tow_rules *r = c->rules;
    if (!r->has_excitation_points_max) {
        add_result(c, TOW_RULE_EXCITATION_POINTS, TOW_CHECK_OFF, e->n, NAN, NAN, NAN, "",
                   e->where, "excitation points: no limit in the rules");
    } else if (e->n > r->excitation_points_max) {
        add_result(c, TOW_RULE_EXCITATION_POINTS, TOW_CHECK_FAIL, e->n, NAN,
                   r->excitation_points_max, r->excitation_points_max, "", e->where,
                   "%d excitation points > %d: the rules bound the work one entry may cause; "
                   "describe the excitation with fewer points", e->n,
                   r->excitation_points_max);
        return 0;
    } else {
        add_result(c, TOW_RULE_EXCITATION_POINTS, TOW_CHECK_PASS, e->n, NAN,
                   r->excitation_points_max, NAN, "", e->where, "%d excitation points <= %d",
                   e->n, r->excitation_points_max);
    }
    return 1;
}

/* Every point's value within the rules' range. Returns 1 when all are. */
static int check_excitation_range(ctx *c, const tow_msl_curve *e)
{
    const tow_rules_range *g = &c->rules->excitation_value;
    double min = g->has_min ? g->min : NAN, max = g->has_max ? g->max : NAN;
    if (!g->has_min && !g->has_max) {
        add_note(c, TOW_RULE_EXCITATION_RANGE, TOW_CHECK_OFF, e->where,
                 "excitation values: no limit in the rules");
        return 1;
    }
    int bad = 0, first = -1;
    double first_limit = NAN;
    for (int i = 0; i < e->n; i++) {
        int low = g->has_min && !tow_rules_within_min(c->rules, e->y[i], g->min);
        int high = g->has_max && !tow_rules_within_max(c->rules, e->y[i], g->max);
        if (!isfinite(e->y[i]) || low || high) {
            if (first < 0) {
                first = i;
                first_limit = high ? g->max : g->has_min ? g->min : g->max;
            }
            bad++;
        }
    }
    char lo[32] = "-inf", hi[32] = "inf";
    if (g->has_min)
        snprintf(lo, sizeof lo, "%g", g->min);
    if (g->has_max)
        snprintf(hi, sizeof hi, "%g", g->max);
    if (bad) {
        add_result(c, TOW_RULE_EXCITATION_RANGE, TOW_CHECK_FAIL, e->y[first], min, max,
                   first_limit, "", e->where,
                   "%d of %d excitation points outside [%s, %s]; the first is point %d "
                   "(t %g s, value %g)", bad, e->n, lo, hi, first + 1, e->x[first], e->y[first]);
        return 0;
    }
    add_result(c, TOW_RULE_EXCITATION_RANGE, TOW_CHECK_PASS, NAN, min, max, NAN, "", e->where,
               "all %d excitation points within [%s, %s]", e->n, lo, hi);
    return 1;
}

static const char *kind_name(tow_fn_kind k)
{
    switch (k) {
    case TOW_FN_NATURAL_CUBIC: return "natural cubic spline";
    case TOW_FN_LINEAR: return "linear";
    case TOW_FN_STEP: return "step function";
    }
    return "?";
}

/* Optional rule: the least time between two excitation points (a class
 * may forbid the fast on/off trains that hold activation high). */
static void check_spacing(ctx *c, const tow_msl_curve *e)
{
    const tow_rules_range *lim = &c->rules->excitation_spacing_s;
    if (!lim->has_min) {
        add_note(c, TOW_RULE_EXCITATION_SPACING, TOW_CHECK_OFF, e->where,
                 "excitation point spacing: no limit in the rules");
        return;
    }
    if (!e->given || e->n < 2) {
        add_note(c, TOW_RULE_EXCITATION_SPACING, TOW_CHECK_PASS, e->where,
                 "fewer than two excitation points");
        return;
    }
    int at = 1;
    for (int i = 2; i < e->n; i++)
        if (e->x[i] - e->x[i - 1] < e->x[at] - e->x[at - 1])
            at = i;
    char detail[160];
    snprintf(detail, sizeof detail, "points %d and %d, at %s and %s s", at, at + 1,
             EXACT(e->x[at - 1]), EXACT(e->x[at]));
    check_range(c, &R_SPACING, lim, e->x[at] - e->x[at - 1], e->where, detail);
}

static void check_excitation(ctx *c, const tow_msl_muscle *m)
{
    const tow_rules *r = c->rules;
    const tow_msl_curve *e = &m->excitation;
    tow_check_derived *d = &c->report->derived;
    char detail[256];
    snprintf(detail, sizeof detail, "clamped to [0, 1], from %g to %g s, as simulated",
             r->excitation_from_s, r->excitation_to_s);

    if (!e->given || e->n == 0) {
        /* No warning here: the model's builder gives it (SPEC 3), for every
         * entry the pipeline judges, with rules or without; two would say
         * the same twice. */
        d->excitation_integral_s = 0;
        d->excitation_points = 0;
        add_note(c, TOW_RULE_EXCITATION_FUNCTION, TOW_CHECK_PASS, m->where, "no excitation");
        add_result(c, TOW_RULE_EXCITATION_POINTS, TOW_CHECK_PASS, 0, NAN,
                   r->has_excitation_points_max ? r->excitation_points_max : NAN, NAN, "",
                   m->where, "no excitation points");
        add_note(c, TOW_RULE_EXCITATION_RANGE, TOW_CHECK_PASS, m->where, "no excitation points");
        check_range(c, &R_INTEGRAL, &r->excitation_integral_s, 0.0, m->where,
                    "no excitation: 0 throughout");
        check_spacing(c, e);
        return;
    }
    d->excitation_points = e->n;
    check_spacing(c, e);
    int usable = check_excitation_function(c, m);
    int few_enough = check_excitation_points(c, e);
    int in_range = check_excitation_range(c, e);
    if (!usable) {
        skip(c, TOW_RULE_EXCITATION_INTEGRAL, e->where, "the excitation cannot be simulated");
        return;
    }
    /* An entry over the point limit is out anyway: building its function
     * and integrating it would only let it cost time (issue 8). */
    if (!few_enough) {
        skip(c, TOW_RULE_EXCITATION_INTEGRAL, e->where, "too many excitation points");
        return;
    }
    /* All points outside the match: legal (the end values hold), but rarely
     * what the student meant. */
    if (e->x[0] >= r->excitation_to_s || e->x[e->n - 1] <= r->excitation_from_s)
        warn(c, e->where, "no excitation point lies inside the match (%g to %g s): the "
             "excitation is %g throughout; move the points into the match",
             r->excitation_from_s, r->excitation_to_s,
             e->x[0] >= r->excitation_to_s ? e->y[0] : e->y[e->n - 1]);

    /* The simulator's own function: same points, same kind, ends held. */
    tow_function f;
    if (tow_function_init(&f, e->kind, TOW_EXTEND_HOLD, e->x, e->y, e->n) < 0) {
        c->out_of_memory = 1;
        return;
    }
    d->excitation_integral_s = tow_rules_excitation_integral_s(r, &f);
    check_range(c, &R_INTEGRAL, &r->excitation_integral_s, d->excitation_integral_s, e->where,
                detail);

    /* Points all inside [0, 1] but the curve between them outside: legal
     * (the simulator clamps), but the student should know the curve they
     * drew is not the one that runs. */
    double where_s, extreme;
    if (in_range && tow_function_find_excursion(&f, r->excitation_from_s, r->excitation_to_s,
                                                TOW_EXCITATION_MIN, TOW_EXCITATION_MAX, &where_s,
                                                &extreme))
        warn(c, e->where, "the excitation (%s) leaves [0, 1] between its points: it reaches "
             "%.4g at t = %.4g s; the simulator clamps it to [0, 1] and the integral counts "
             "the clamped value", kind_name(e->kind), extreme, where_s);
    tow_function_free(&f);
}

/* ---- Activation dynamics ------------------------------------------------------ */

static void check_time_constants(ctx *c, const tow_msl_muscle *m)
{
    const tow_rules *r = c->rules;
    const tow_msl_number *ta = &m->activation_timeconstant, *td = &m->deactivation_timeconstant;
    if (ta->given)
        check_range(c, &R_TAU_ACT, &r->tau_act_s, ta->value, ta->where, NULL);
    else
        skip(c, TOW_RULE_TAU_ACT, m->where, "activation_timeconstant missing");
    if (td->given)
        check_range(c, &R_TAU_DEACT, &r->tau_deact_s, td->value, td->where, NULL);
    else
        skip(c, TOW_RULE_TAU_DEACT, m->where, "deactivation_timeconstant missing");
    if (ta->given && td->given) {
        char detail[256];
        snprintf(detail, sizeof detail,
                 "deactivation_timeconstant %s ms - activation_timeconstant %s ms",
                 EXACT(td->value * 1000), EXACT(ta->value * 1000));
        check_range(c, &R_TAU_GAP, &r->tau_gap_s, tow_rules_tau_gap_s(ta->value, td->value),
                    td->where, detail);
    } else {
        skip(c, TOW_RULE_TAU_GAP, m->where, "needs both time constants");
    }
}

/* ---- Values fixed by the rules ------------------------------------------------- */

static int same_number(const tow_rules *r, double a, double b)
{
    return tow_rules_within_max(r, a, b) && tow_rules_within_min(r, a, b);
}

/* An entry's curve against SIMM's default, point for point. */
static void check_default_curve(ctx *c, const char *what, const tow_msl_curve *cv,
                                const double *x, const double *y, int n)
{
    if (!cv->given) {
        add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_PASS, cv->where,
                 "%s curve not given: SIMM's default applies", what);
        return;
    }
    if (cv->kind != TOW_FN_NATURAL_CUBIC || cv->gcv) {
        add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_FAIL, cv->where,
                 "%s curve is a %s; the rules fix SIMM's default natural cubic spline", what,
                 cv->gcv ? "GCV smoothing spline" : kind_name(cv->kind));
        return;
    }
    if (cv->n != n) {
        add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_FAIL, cv->where,
                 "%s curve has %d points; the rules fix SIMM's default (%d points)", what,
                 cv->n, n);
        return;
    }
    for (int i = 0; i < n; i++)
        if (!same_number(c->rules, cv->x[i], x[i]) || !same_number(c->rules, cv->y[i], y[i])) {
            char ax[64], bx[64], ay[64], by[64];
            format_pair(ax, bx, sizeof ax, cv->x[i], x[i]);
            format_pair(ay, by, sizeof ay, cv->y[i], y[i]);
            add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_FAIL, cv->where,
                     "%s curve point %d is (%s, %s); the rules fix SIMM's default (%s, %s)",
                     what, i + 1, ax, ay, bx, by);
            return;
        }
    add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_PASS, cv->where,
             "%s curve equals SIMM's default", what);
}

static void check_fixed(ctx *c, const tow_msl_muscle *m)
{
    const tow_rules *r = c->rules;
    const tow_msl_number *dmp = &m->damping, *mdl = &m->muscle_model;

    if (!r->has_fixed_damping)
        add_note(c, TOW_RULE_FIXED_DAMPING, TOW_CHECK_OFF, dmp->where, "damping: free");
    else if (!dmp->given)
        add_result(c, TOW_RULE_FIXED_DAMPING, TOW_CHECK_PASS, NAN, r->fixed_damping_norm,
                   r->fixed_damping_norm, NAN, "", m->where,
                   "damping not given: the engine's default applies");
    else if (same_number(r, dmp->value, r->fixed_damping_norm))
        add_result(c, TOW_RULE_FIXED_DAMPING, TOW_CHECK_PASS, dmp->value, r->fixed_damping_norm,
                   r->fixed_damping_norm, NAN, "", dmp->where, "damping %s = %s", EXACT(dmp->value),
                   EXACT(r->fixed_damping_norm));
    else {
        char sv[64], sl[64];
        format_pair(sv, sl, sizeof sv, dmp->value, r->fixed_damping_norm);
        add_result(c, TOW_RULE_FIXED_DAMPING, TOW_CHECK_FAIL, dmp->value, r->fixed_damping_norm,
                   r->fixed_damping_norm, r->fixed_damping_norm, "", dmp->where,
                   "damping %s: the rules fix it at %s (leave damping out, or give %s)", sv, sl,
                   sl);
    }

    if (!r->has_fixed_model)
        add_note(c, TOW_RULE_FIXED_MODEL, TOW_CHECK_OFF, mdl->where, "muscle_model: free");
    else if (!mdl->given || mdl->value == r->fixed_muscle_model)
        add_result(c, TOW_RULE_FIXED_MODEL, TOW_CHECK_PASS, mdl->given ? mdl->value : NAN,
                   r->fixed_muscle_model, r->fixed_muscle_model, NAN, "",
                   mdl->given ? mdl->where : m->where, "muscle_model %s%d",
                   mdl->given ? "" : "not given: ", r->fixed_muscle_model);
    else
        add_result(c, TOW_RULE_FIXED_MODEL, TOW_CHECK_FAIL, mdl->value, r->fixed_muscle_model,
                   r->fixed_muscle_model, r->fixed_muscle_model, "", mdl->where,
                   "muscle_model %s: the rules fix model %d", EXACT(mdl->value),
                   r->fixed_muscle_model);
    if ((m->activation1.given || m->activation2.given) &&
        (!mdl->given || mdl->value != TOW_ACTIVATION_MODEL4))
        warn(c, m->activation1.given ? m->activation1.where : m->activation2.where,
             "activation1/activation2 are model-4 parameters: model 7 ignores them");

    if (r->tendon_curve_default)
        check_default_curve(c, "tendon force-length", &m->tendon_force_length,
                            tow_default_tendon_x, tow_default_tendon_y, tow_default_tendon_n);
    else
        add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_OFF, m->tendon_force_length.where,
                 "tendon force-length curve: free");
    if (r->active_curve_default)
        check_default_curve(c, "active force-length", &m->active_force_length,
                            tow_default_active_x, tow_default_active_y, tow_default_active_n);
    else
        add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_OFF, m->active_force_length.where,
                 "active force-length curve: free");
    if (!r->passive_curve_absent)
        add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_OFF, m->passive_force_length.where,
                 "passive force-length curve: free");
    else if (m->passive_force_length.given)
        add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_FAIL, m->passive_force_length.where,
                 "passive force-length curve given: the rules switch passive force off, so an "
                 "entry may not give one%s", m->passive_force_length.inherited
                 ? " (it comes from defaultmuscle)" : "");
    else
        add_note(c, TOW_RULE_FIXED_CURVE, TOW_CHECK_PASS, m->where,
                 "no passive force-length curve");

    if (m->force_velocity.given)
        warn(c, m->force_velocity.where, "force-velocity curve given: the engine ignores it "
             "(closed-form Hill curve); not a rules violation");
}

/* ---- Entry points ------------------------------------------------------------------ */

int tow_check_report_start(tow_check_report *r, const char *path, int file_count)
{
    memset(r, 0, sizeof *r);
    r->derived.area_cm2 = NAN;
    r->derived.volume_cm3 = NAN;
    r->derived.vmax_per_s = NAN;
    r->derived.power_W = NAN;
    r->derived.excitation_integral_s = NAN;
    r->file_count = file_count;
    r->path = strdup(path ? path : "(entry)");
    return r->path ? 0 : -1;
}

static int finish(ctx *c)
{
    tow_check_report *r = c->report;
    r->valid = !r->read_failed && r->violation_count == 0 && !c->out_of_memory;
    return c->out_of_memory ? -1 : 0;
}

int tow_check_msl(const tow_rules *rules, const tow_msl_file *file, tow_check_report *out)
{
    ctx c = {.rules = rules, .file = file, .report = out, .out_of_memory = 0};
    if (tow_check_report_start(out, file->path, file->file_count) != 0)
        c.out_of_memory = 1;
    if (!check_one_muscle(&c))
        return finish(&c);
    check_self_contained(&c);
    const tow_msl_muscle *m = &file->muscles[0];
    if (m->name && !(out->muscle = strdup(m->name)))
        c.out_of_memory = 1;
    check_missing(&c, m);
    check_architecture(&c, m);
    check_excitation(&c, m);
    check_time_constants(&c, m);
    check_fixed(&c, m);
    return finish(&c);
}

/* ---- The entry pipeline's findings ---------------------------------------------- */

int tow_check_violation(tow_check_report *r, tow_rule_id rule, const char *file, int line,
                        const char *message)
{
    r->valid = 0;
    return append(r, rule, TOW_CHECK_FAIL, NAN, NAN, NAN, NAN, "", file, line,
                  message ? message : "broken");
}

int tow_check_unreadable(tow_check_report *r, const char *path, const tow_diag_list *diag)
{
    int rc = tow_check_report_start(r, path, 0);
    r->read_failed = 1;
    for (int i = 0; i < diag->count; i++) {
        const tow_diag *d = &diag->items[i];
        if (d->level == TOW_DIAG_ERROR)
            rc |= tow_check_violation(r, TOW_RULE_UNREADABLE, d->file ? d->file : path, d->line,
                                      d->message);
        else
            tow_diag_add(&r->warnings, TOW_DIAG_WARNING, d->file, d->line, "%s", d->message);
    }
    if (r->violation_count == 0)
        rc |= tow_check_violation(r, TOW_RULE_UNREADABLE, path, 0, "the file cannot be read");
    return rc;
}

int tow_check_unbuildable(tow_check_report *r, const char *path, const tow_diag_list *diag)
{
    int rc = 0, added = 0;
    for (int i = 0; i < diag->count; i++) {
        const tow_diag *d = &diag->items[i];
        if (d->level != TOW_DIAG_ERROR)
            continue;
        rc |= tow_check_violation(r, TOW_RULE_MODEL, d->file ? d->file : path, d->line,
                                  d->message);
        added++;
    }
    if (!added)
        rc |= tow_check_violation(r, TOW_RULE_MODEL, path, 0, "the model cannot be built");
    return rc;
}

int tow_check_unjudged(tow_check_report *r, const char *path, int file_count,
                       const char *muscle)
{
    if (tow_check_report_start(r, path, file_count) != 0 ||
        (muscle && !(r->muscle = strdup(muscle))))
        return -1;
    r->valid = 1;
    return 0;
}

void tow_check_incomplete(tow_check_report *r)
{
    r->valid = 0;
}

void tow_check_keep_warnings(tow_check_report *r, const tow_diag_list *diag, int prepend)
{
    tow_diag_list w = {0};
    for (int i = 0; i < diag->count; i++) {
        const tow_diag *d = &diag->items[i];
        if (d->level == TOW_DIAG_WARNING)
            tow_diag_add(&w, TOW_DIAG_WARNING, d->file, d->line, "%s", d->message);
    }
    if (prepend) {
        tow_diag_move(&w, &r->warnings);
        r->warnings = w;
    } else {
        tow_diag_move(&r->warnings, &w);
        tow_diag_free(&w);
    }
}

int tow_check_activation(const tow_rules *rules, const tow_muscle *m, tow_check_report *r)
{
    const tow_rules_range *lim = &rules->activation_integral_s;
    if (!lim->has_max)
        return 0;
    /* The result points where the excitation is written. */
    int i = 0;
    const tow_check_result *exc = tow_check_find(r, TOW_RULE_EXCITATION_INTEGRAL, &i);
    const char *file = exc ? exc->file : r->path;   /* the string, not the slot: append may */
    int line = exc ? exc->line : 0;                 /* move the results, not their strings */
    double v;
    tow_diag_list d = {0};
    char msg[600];
    int rc;
    if (tow_rules_activation_integral_s(rules, m, &v, &d) != 0) {
        snprintf(msg, sizeof msg, "activation integral: %s",
                 d.count ? d.items[0].message : "cannot be computed");
        rc = tow_check_violation(r, TOW_RULE_ACTIVATION_INTEGRAL, file, line, msg);
    } else {
        char sv[64], sl[64];
        tow_format_pair(sv, sl, sizeof sv, v, lim->max, 4);
        int ok = tow_rules_in_range(rules, lim, v);
        snprintf(msg, sizeof msg, "activation integral %s s %s %s s (from %g to %g s, "
                 "activation from 0 at the start of the match)", sv, ok ? "<=" : ">", sl,
                 rules->excitation_from_s, rules->excitation_to_s);
        rc = append(r, TOW_RULE_ACTIVATION_INTEGRAL, ok ? TOW_CHECK_PASS : TOW_CHECK_FAIL, v,
                    NAN, lim->max, ok ? NAN : lim->max, "s", file, line, msg);
        if (!ok || rc != 0)
            r->valid = 0;
    }
    tow_diag_free(&d);
    return rc;
}

const tow_check_result *tow_check_find(const tow_check_report *r, tow_rule_id rule, int *index)
{
    for (int i = index ? *index : 0; i < r->result_count; i++)
        if (r->results[i].rule == rule) {
            if (index)
                *index = i + 1;
            return &r->results[i];
        }
    return NULL;
}

void tow_check_report_free(tow_check_report *r)
{
    if (!r)
        return;
    for (int i = 0; i < r->result_count; i++) {
        free(r->results[i].file);
        free(r->results[i].message);
    }
    free(r->results);
    free(r->path);
    free(r->muscle);
    tow_diag_free(&r->warnings);
    memset(r, 0, sizeof *r);
}
