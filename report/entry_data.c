/* entry_data.c - an entry's page data and its static tables: what a study
 * (study/, tow_study.h) found about its muscle, as the page's JSON, and its
 * parameters against every limit as HTML. Reads structs, writes bytes. */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- Page data ---- */

static json_t *num_array(tow_json *j, const double *v, int n, double scale)
{
    json_t *a = tow_json_array(j);
    for (int i = 0; i < n; i++)
        tow_json_append(j, a, tow_json_num(scale * v[i]));
    return a;
}

/* t, force and l/l0 of side 1 of a body run. */
static json_t *body_json(tow_json *j, const tow_trajectory *tr, double l0)
{
    json_t *o = tow_json_object(j);
    json_t *t = tow_json_set(j, o, "t", tow_json_array(j));
    json_t *f = tow_json_set(j, o, "f", tow_json_array(j));
    json_t *l = tow_json_set(j, o, "l", tow_json_array(j));
    for (int k = 0; k < tr->count; k++) {
        const tow_sample *s = &tr->rows[k];
        tow_json_append(j, t, tow_json_num(s->time_s));
        tow_json_append(j, f, tow_json_num(s->tendon_force_N[1]));
        tow_json_append(j, l, tow_json_num(s->fiber_length_m[1] / l0));
    }
    return o;
}

/* Mark jumps in a sweep so the chart does not join them with a line: a step
 * more than five times the median step and more than a tenth of the range
 * (a fiber falling off its force-length curve is a jump, not a slope). */
static json_t *sweep_breaks(tow_json *j, const double *y, int n)
{
    json_t *a = tow_json_array(j);
    double d[TOW_STUDY_SWEEP_POINTS], lo = INFINITY, hi = -INFINITY;
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (y[i] < lo) lo = y[i];
        if (y[i] > hi) hi = y[i];
        if (i > 0)
            d[m++] = fabs(y[i] - y[i - 1]);
    }
    double sorted[TOW_STUDY_SWEEP_POINTS];
    memcpy(sorted, d, (size_t)m * sizeof *d);
    for (int i = 1; i < m; i++)
        for (int k = i; k > 0 && sorted[k - 1] > sorted[k]; k--) {
            double t = sorted[k]; sorted[k] = sorted[k - 1]; sorted[k - 1] = t;
        }
    double median = m ? sorted[m / 2] : 0.0;
    tow_json_append(j, a, json_false());
    for (int i = 1; i < n; i++)
        tow_json_append(j, a, json_boolean(d[i - 1] > 5.0 * median &&
                                           d[i - 1] > 0.1 * (hi - lo)));
    return a;
}

static json_t *shape_json(tow_json *j, json_t *o, const tow_study_shape *sh)
{
    if (isfinite(sh->active_lo)) {
        json_t *fal = tow_json_set(j, o, "fal", tow_json_array(j));
        tow_json_append(j, fal, tow_json_num(sh->active_lo));
        tow_json_append(j, fal, tow_json_num(sh->active_hi));
    } else {
        tow_json_set(j, o, "fal", json_null());
    }
    json_t *exc = tow_json_set(j, o, "exc", tow_json_object(j));
    json_t *et = tow_json_set(j, exc, "t", num_array(j, sh->exc_t_s, sh->exc_count, 1.0));
    tow_json_set(j, exc, "u", num_array(j, sh->exc_u, sh->exc_count, 1.0));
    tow_json_set(j, exc, "step", json_boolean(sh->exc_step));
    return et;
}

static void sweeps_json(tow_json *j, json_t *r, const tow_study_body *a)
{
    json_t *sw = tow_json_set(j, r, "sweeps", tow_json_array(j));
    for (int s = 0; s < a->sweep_count; s++) {
        const tow_study_sweep *w = &a->sweeps[s];
        json_t *so = tow_json_append(j, sw, tow_json_object(j));
        tow_json_set(j, so, "param", json_string(tow_sweep_param_name(w->param)));
        tow_json_set(j, so, "unit", json_string(tow_sweep_param_unit(w->param)));
        tow_json_set(j, so, "coupled", json_string(w->coupled));
        tow_json_set(j, so, "values", num_array(j, w->value, w->n, 1.0));
        tow_json_set(j, so, "margin_mm", num_array(j, w->margin_m, w->n, 1000.0));
        tow_json_set(j, so, "breaks", sweep_breaks(j, w->margin_m, w->n));
        tow_json_set(j, so, "submitted", tow_json_num(w->submitted));
        tow_json_set(j, so, "submitted_mm", tow_json_num(1000.0 * a->submitted_margin_m));
    }
}

json_t *report_entry_json(tow_json *j, const char *id, const tow_muscle *m, int seed,
                          const char *path_text, const tow_study_shape *shape,
                          const tow_study_body *a, const char *opponent)
{
    json_t *o = tow_json_object(j);
    tow_json_set(j, o, "id", json_string(id));
    tow_json_set(j, o, "path", tow_json_str(path_text ? path_text : ""));
    tow_json_set(j, o, "seed", json_integer(seed));
    if (!m || !shape)   /* an entry without a model (synthetic results): names only */
        return o;
    tow_json_set(j, o, "muscle", tow_json_str(m->name));
    tow_json_set(j, o, "l0", tow_json_num(m->optimal_fiber_length_m));
    shape_json(j, o, shape);
    if (!a) {
        tow_json_set(j, o, "report", json_null());
        return o;
    }
    json_t *r = tow_json_set(j, o, "report", tow_json_object(j));
    tow_json_set(j, r, "opponent", tow_json_str(opponent ? opponent : "the house muscle"));
    if (a->iso.count && a->isok.count) {
        json_t *iso = tow_json_set(j, r, "iso", body_json(j, &a->iso, m->optimal_fiber_length_m));
        tow_json_set(j, iso, "t90", tow_json_num(a->iso_t90_s));
        tow_json_set(j, iso, "ref", tow_json_num(a->iso_peak_N));
        if (a->iso_why[0])
            tow_json_set(j, iso, "why", tow_json_str(a->iso_why));
        json_t *isok = tow_json_set(j, r, "isok",
                                    body_json(j, &a->isok, m->optimal_fiber_length_m));
        tow_json_set(j, isok, "peak_f", tow_json_num(a->isok_peak_N));
        tow_json_set(j, isok, "peak_t", tow_json_num(a->isok_peak_time_s));
        if (a->isok_why[0])
            tow_json_set(j, isok, "why", tow_json_str(a->isok_why));
    }
    sweeps_json(j, r, a);
    return o;
}

void report_trajectory_json(tow_json *j, json_t *o, const tow_trajectory *tr)
{
    if (tr->count <= 0)
        return;
    json_t *t = tow_json_set(j, o, "t", tow_json_array(j));
    json_t *x = tow_json_set(j, o, "x", tow_json_array(j));
    json_t *aa = tow_json_set(j, o, "a", tow_json_array(j));
    json_t *ll = tow_json_set(j, o, "l", tow_json_array(j));
    json_t *ff = tow_json_set(j, o, "f", tow_json_array(j));
    json_t *a[2], *l[2], *f[2];
    for (int side = 0; side < 2; side++) {
        a[side] = tow_json_append(j, aa, tow_json_array(j));
        l[side] = tow_json_append(j, ll, tow_json_array(j));
        f[side] = tow_json_append(j, ff, tow_json_array(j));
    }
    for (int k = 0; k < tr->count; k++) {
        const tow_sample *s = &tr->rows[k];
        tow_json_append(j, t, tow_json_num(s->time_s));
        tow_json_append(j, x, tow_json_num(s->x_m));
        for (int side = 0; side < 2; side++) {
            tow_json_append(j, a[side], tow_json_num(s->activation[side]));
            tow_json_append(j, l[side], tow_json_num(s->fiber_length_m[side]));
            tow_json_append(j, f[side], tow_json_num(s->tendon_force_N[side]));
        }
    }
}

/* ---- Static tables ---- */

static void row(tow_strbuf *b, const char *name, const char *fmt_value, double v, const char *unit)
{
    tow_strbuf_printf(b, "<tr><td class=\"l\">%s</td><td>", name);
    if (isfinite(v))
        tow_strbuf_printf(b, fmt_value, v);
    else
        tow_strbuf_puts(b, "-");
    tow_strbuf_printf(b, "</td><td class=\"l\">%s</td></tr>\n", unit);
}

static void limit_cell(tow_strbuf *b, double v)
{
    if (isfinite(v))
        tow_strbuf_printf(b, "<td>%.6g</td>", v);
    else
        tow_strbuf_puts(b, "<td>-</td>");
}

void report_entry_tables(tow_strbuf *b, const tow_muscle *m, const tow_check_report *check)
{
    tow_strbuf_puts(b, "<div class=\"entry-grid\"><table class=\"params\"><tr><th class=\"l\">"
                       "parameter</th><th>value</th><th class=\"l\">unit</th></tr>\n");
    row(b, "max_force F0", "%.6g", m->max_force_N, "N");
    row(b, "optimal_fiber_length l0", "%.6g", m->optimal_fiber_length_m, "m");
    row(b, "tendon_slack_length lsT", "%.6g", m->tendon_slack_length_m, "m");
    row(b, "lsT / l0", "%.4g", m->tendon_slack_length_m / m->optimal_fiber_length_m, "");
    row(b, "pennation_angle alpha0", "%.6g", m->pennation_angle_rad * 180.0 / M_PI, "deg");
    row(b, "vmax = 1 / timescale", "%.6g", 1.0 / m->timescale_s, "l0/s");
    row(b, "activation_timeconstant", "%.6g", m->tau_act_s, "s");
    row(b, "deactivation_timeconstant", "%.6g", m->tau_deact_s, "s");
    row(b, "damping", "%.6g", m->damping_norm, "");
    row(b, "excitation points", "%.0f", m->has_excitation ? (double)m->excitation.n : 0.0, "");
    tow_strbuf_puts(b, "</table>\n");
    if (check) {
        tow_strbuf_puts(b, "<table class=\"limits\"><tr><th class=\"l\">rule</th><th>value</th>"
                           "<th>min</th><th>max</th><th class=\"l\">unit</th><th>use of the "
                           "nearer limit</th><th class=\"l\">verdict</th></tr>\n");
        for (int i = 0; i < check->result_count; i++) {
            const tow_check_result *r = &check->results[i];
            if (!isfinite(r->value) && r->status == TOW_CHECK_PASS)
                continue;   /* a rule about form, not a number: shown by tow check */
            /* How much of the allowance is used: value / max (or min / value). */
            double use = NAN;
            if (isfinite(r->min) && isfinite(r->max) && r->min == r->max)
                ;   /* a fixed value (damping, model): kept or not, no allowance */
            else {
                /* The nearer limit counts: value / max, or min / value. */
                if (isfinite(r->value) && isfinite(r->max) && r->max > 0)
                    use = r->value / r->max;
                if (isfinite(r->value) && isfinite(r->min) && r->min > 0 && r->value > 0 &&
                    (isnan(use) || r->min / r->value > use))
                    use = r->min / r->value;
            }
            const char *cls = r->status == TOW_CHECK_FAIL ? " class=\"fail\""
                              : isfinite(use) && use > 0.999 ? " class=\"near\"" : "";
            tow_strbuf_printf(b, "<tr%s><td class=\"l\">%s</td>", cls, tow_rule_name(r->rule));
            limit_cell(b, r->value);
            limit_cell(b, r->min);
            limit_cell(b, r->max);
            tow_strbuf_printf(b, "<td class=\"l\">%s</td>", r->unit ? r->unit : "");
            if (isfinite(use))
                tow_strbuf_printf(b, "<td>%.1f %%</td>", 100.0 * use);
            else
                tow_strbuf_puts(b, "<td>-</td>");
            tow_strbuf_printf(b, "<td class=\"l\">%s</td></tr>\n",
                              tow_check_status_name(r->status));
        }
        tow_strbuf_puts(b, "</table>\n");
    }
    tow_strbuf_puts(b, "</div>\n");
}
