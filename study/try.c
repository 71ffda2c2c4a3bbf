/* try.c - one edited entry tried at once (tow_study.h): what the live
 * editor (`tow edit`, `/edit` and `/api/try` of `tow serve`) shows after
 * every change.
 *
 * The bytes go through the entry pipeline as `tow check` judges them
 * (tow_entry_load_text); a legal entry is then studied against every
 * opponent (tow_study_entry: the match seam, the chosen opponent's match
 * first and with its trajectory). For each design variable the interval of values
 * that keeps the rules on the model's numbers, the others held, is found
 * with the checker's own test (tow_rules_model_breaks) on a copy of the
 * model moved by the engine's setter (tow_sweep_apply): the page draws it
 * on the slider and never computes a rule itself. */
#include "tow_study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Where a slider can go (no rule: only where to look), file units. */
static const double slider_box[TOW_EDIT_VAR_COUNT][2] = {
    {10.0, 3000.0},     /* max_force, N */
    {0.01, 0.4},        /* optimal_fiber_length, m */
    {0.01, 0.6},        /* tendon_slack_length, m */
    {0.0, 60.0},        /* pennation_angle, degrees */
    {0.02, 1.0},        /* timescale, s */
    {0.001, 0.06},      /* activation_timeconstant, s */
    {0.005, 0.2},       /* deactivation_timeconstant, s */
};
static const char *const var_unit[TOW_EDIT_VAR_COUNT] = {"N", "m", "m", "deg", "s", "s", "s"};

#define LEGAL_GRID 400          /* values probed across a slider for the legal interval */
#define LEGAL_BISECT 60         /* bisection steps refining each end */

const char *tow_try_var_unit(tow_edit_var v)
{
    return (int)v >= 0 && v < TOW_EDIT_VAR_COUNT ? var_unit[v] : "";
}

/* Does m with variable p at value keep the model's rules? */
static int legal_at(const tow_rules *rules, tow_muscle *m, tow_sweep_param p, double value)
{
    tow_diag_list d = {0};
    int ok = tow_sweep_apply(m, p, value, 0, &d) == 0;
    tow_diag_free(&d);
    tow_rules_quantities q;
    return ok && tow_rules_model_breaks(rules, m, &q) < 0;
}

/* The legal interval of one variable around the grid's first legal run
 * that holds the current value (or the widest run when it is illegal). */
static void legal_interval(const tow_rules *rules, const tow_muscle *model, tow_try_var *v)
{
    tow_sweep_param p = (tow_sweep_param)tow_sweep_param_from_name(tow_edit_var_keyword(v->var));
    tow_muscle m;
    v->has_legal = 0;
    if ((int)p < 0 || tow_muscle_copy(&m, model) != 0)
        return;
    double lo = v->slider_lo, hi = v->slider_hi;
    int best_a = -1, best_b = -1, a = -1;
    int cur = (int)floor((v->value - lo) / (hi - lo) * (LEGAL_GRID - 1) + 0.5);
    for (int i = 0; i <= LEGAL_GRID; i++) {
        int ok = i < LEGAL_GRID && legal_at(rules, &m, p, lo + (hi - lo) * i / (LEGAL_GRID - 1));
        if (ok && a < 0)
            a = i;
        if (!ok && a >= 0) {
            int holds = cur >= a && cur <= i - 1;
            if (best_a < 0 || holds || (i - 1 - a > best_b - best_a &&
                                        !(cur >= best_a && cur <= best_b))) {
                best_a = a;
                best_b = i - 1;
            }
            a = -1;
        }
    }
    if (best_a >= 0) {
        /* Refine each end between the last legal and first illegal probe. */
        double in = lo + (hi - lo) * best_a / (LEGAL_GRID - 1);
        double out = best_a > 0 ? lo + (hi - lo) * (best_a - 1) / (LEGAL_GRID - 1) : in;
        for (int k = 0; k < LEGAL_BISECT && out != in; k++) {
            double mid = 0.5 * (in + out);
            if (legal_at(rules, &m, p, mid)) in = mid; else out = mid;
        }
        v->legal_lo = in;
        in = lo + (hi - lo) * best_b / (LEGAL_GRID - 1);
        out = best_b < LEGAL_GRID - 1 ? lo + (hi - lo) * (best_b + 1) / (LEGAL_GRID - 1) : in;
        for (int k = 0; k < LEGAL_BISECT && out != in; k++) {
            double mid = 0.5 * (in + out);
            if (legal_at(rules, &m, p, mid)) in = mid; else out = mid;
        }
        v->legal_hi = in;
        v->has_legal = 1;
    }
    tow_muscle_free(&m);
}

/* The values as the file writes them (so an untouched variable is sent
 * back bit for bit), or the model's where the file leaves one out. */
static void design_vars(const tow_try_options *opt, const tow_entry *e, const tow_muscle *m,
                        tow_try *out)
{
    tow_msl_file f;
    memset(&f, 0, sizeof f);
    tow_diag_list d = {0};
    int parsed = e->text && tow_msl_parse("entry", e->text, e->bytes, NULL, &f, &d) == 0 &&
                 f.muscle_count == 1;
    tow_diag_free(&d);
    const double model_value[TOW_EDIT_VAR_COUNT] = {
        m->max_force_N, m->optimal_fiber_length_m, m->tendon_slack_length_m,
        m->pennation_angle_rad * 180.0 / M_PI, m->timescale_s, m->tau_act_s, m->tau_deact_s};
    for (int i = 0; i < TOW_EDIT_VAR_COUNT; i++) {
        tow_try_var *v = &out->vars[i];
        v->var = (tow_edit_var)i;
        v->value = model_value[i];
        v->in_file = 0;
        if (parsed) {
            const tow_msl_muscle *mm = &f.muscles[0];
            const tow_msl_number *nums[TOW_EDIT_VAR_COUNT] = {
                &mm->max_force, &mm->optimal_fiber_length, &mm->tendon_slack_length,
                &mm->pennation_angle, &mm->timescale, &mm->activation_timeconstant,
                &mm->deactivation_timeconstant};
            if (nums[i]->given) {
                v->value = nums[i]->value;
                v->in_file = 1;
                v->line = nums[i]->where.line;
            }
        }
        /* The legal interval is searched over the whole box; the slider
         * then spans it with half its width to spare on each side (a
         * variable's own interval does not move while it is dragged: it
         * depends on the others only). */
        v->slider_lo = slider_box[i][0];
        v->slider_hi = slider_box[i][1];
        if (opt->rules)
            legal_interval(opt->rules, m, v);
        if (v->has_legal) {
            double pad = 0.5 * (v->legal_hi - v->legal_lo);
            if (!(pad > 1e-6 * fabs(v->value)))
                pad = 0.2 * fabs(v->value) + 1e-9;
            v->slider_lo = fmax(slider_box[i][0], v->legal_lo - pad);
            v->slider_hi = fmin(slider_box[i][1], v->legal_hi + pad);
        }
        v->slider_lo = fmin(v->slider_lo, v->value);
        v->slider_hi = fmax(v->slider_hi, v->value);
    }
    out->var_count = TOW_EDIT_VAR_COUNT;
    if (parsed) {
        const tow_msl_muscle *mm = &f.muscles[0];
        out->exc_format = mm->excitation_format == TOW_EXC_FORMAT_UNSET ? TOW_EXC_FORMAT_STEP
                                                                        : mm->excitation_format;
        out->exc_line = mm->excitation.where.line;
        int n = mm->excitation.given ? mm->excitation.n : 0;
        out->exc_t_s = n ? malloc((size_t)n * sizeof *out->exc_t_s) : NULL;
        out->exc_u = n ? malloc((size_t)n * sizeof *out->exc_u) : NULL;
        if (n && out->exc_t_s && out->exc_u) {
            memcpy(out->exc_t_s, mm->excitation.x, (size_t)n * sizeof *out->exc_t_s);
            memcpy(out->exc_u, mm->excitation.y, (size_t)n * sizeof *out->exc_u);
            out->exc_count = n;
        }
    }
    tow_msl_free(&f);
}

int tow_try_text(const char *name, const char *text, long length, const tow_try_options *opt,
                 tow_try *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    tow_entry_options eo = {.rules = opt->rules};
    if (tow_entry_load_text(name, text, length, NULL, NULL, &eo, &out->entry) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory judging the entry");
        return -1;
    }
    out->have_entry = 1;
    /* An illegal entry still has sliders: its model built without rules
     * (when it builds at all) gives their values and legal intervals. */
    const tow_muscle *model = out->entry.built ? &out->entry.model : NULL;
    if (!model) {
        tow_entry_options raw = {.rules = NULL};
        if (tow_entry_load_text(name, text, length, NULL, NULL, &raw, &out->unruled) != 0) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory judging the entry");
            return -1;
        }
        out->have_unruled = 1;
        model = out->unruled.built ? &out->unruled.model : NULL;
    }
    if (!model)
        return 0;
    design_vars(opt, &out->entry, model, out);
    const int legal = out->entry.report.valid && out->entry.built;
    if (legal)
        tow_match_entrant(&out->self, "you", name, &out->entry.model, out->entry.sha256);
    int n = opt->opponent_count;
    if (!legal || n <= 0) {     /* nothing to play: the curves alone */
        if (tow_study_shape_of(model, &out->study.shape) != 0) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory");
            return -1;
        }
        out->have_shape = 1;
        return 0;
    }
    /* The chosen opponent first, with its trajectory; the rest in one batch. */
    int first = opt->trajectory_of >= 0 && opt->trajectory_of < n ? opt->trajectory_of : 0;
    out->opponents = calloc((size_t)n, sizeof *out->opponents);
    if (!out->opponents) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory");
        return -1;
    }
    out->opponents[0] = opt->opponents[first];
    for (int i = 0, k = 1; i < n; i++)
        if (i != first)
            out->opponents[k++] = opt->opponents[i];
    tow_study_options so = {.field = out->opponents, .field_count = n,
                            .threads = opt->threads > 0 ? opt->threads : 1,
                            .with_trajectory = 1, .trajectory_first_only = 1};
    int rc = tow_study_entry(&out->self, &so, &out->study, diag);
    out->have_shape = rc == 0;
    if (rc == 0)
        tow_study_thin(&out->study);
    return rc;
}

void tow_try_free(tow_try *t)
{
    if (!t)
        return;
    tow_study_free(&t->study);
    free(t->opponents);
    free(t->exc_t_s);
    free(t->exc_u);
    if (t->have_entry)
        tow_entry_free(&t->entry);
    if (t->have_unruled)
        tow_entry_free(&t->unruled);
    memset(t, 0, sizeof *t);
}
