/* entry_analysis.c - what an entry report shows about one muscle besides its
 * matches: its own body in the lab's two experiments and how its margin
 * would move with its design.
 *
 * Every run is under tournament conditions (passive force off), so the
 * curves explain the matches: a fiber that is far off the force-length
 * curve's active range in the isokinetic run will also lose force in a
 * match. The numbers come from the engine (tow_simulate, tow_sweep_run);
 * this file only chooses the runs and turns them into page data. */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ISOK_SPEED_M_S 0.1      /* the lab's isokinetic speed (VII-C.2) */
#define ISOK_START_M (-0.05)    /* ... and start: the right muscle's path 0.35 -> 0.25 m */
#define SWEEP_HALF_RANGE 0.5    /* without rules: +-50 % of the entry's value */

void report_active_range(const tow_muscle *m, double *lo, double *hi)
{
    *lo = *hi = NAN;
    const tow_function *f = &m->active_curve;
    if (f->n < 1)
        return;
    double a = f->x[0], b = f->x[f->n - 1];
    int steps = 4000;
    for (int i = 0; i <= steps; i++) {
        double x = a + (b - a) * i / steps;
        if (tow_function_eval(f, x) > 1e-9) {
            if (isnan(*lo))
                *lo = x;
            *hi = x;
        }
    }
}

/* One body run: the entry alone as muscle 2 (the right side, path 0.3 - x),
 * full excitation from t = 0. */
static int body_run(const tow_muscle *m, int isokinetic, tow_sim_result *out)
{
    tow_muscle full;
    tow_diag_list diag = {0};
    memset(out, 0, sizeof *out);
    if (tow_muscle_copy(&full, m))
        return -1;
    static const double t0[] = {0.0}, one[] = {1.0};
    tow_function_free(&full.excitation);
    int rc = tow_function_init(&full.excitation, TOW_FN_STEP, TOW_EXTEND_HOLD, t0, one, 1);
    full.has_excitation = 1;
    tow_sim_options sim;
    tow_sim_options_default(&sim);
    sim.passive_on = 0;
    sim.duration_s = 1.0;
    sim.sample_interval_s = REPORT_CURVE_SAMPLE_S;
    sim.motion = isokinetic ? TOW_MOTION_SPEED : TOW_MOTION_FIXED;
    sim.start_m = isokinetic ? ISOK_START_M : 0.0;
    sim.speed_m_s = isokinetic ? ISOK_SPEED_M_S : 0.0;
    if (rc == 0)
        rc = tow_simulate(NULL, &full, &sim, out, &diag);
    tow_diag_free(&diag);
    tow_muscle_free(&full);
    return rc;
}

/* The range a sweep covers: the rules' limits for the parameter, else +-50 %. */
static void sweep_range(tow_sweep_param p, const tow_muscle *m, const tow_rules *rules,
                        double *lo, double *hi, double *own)
{
    const tow_rules_range *g = NULL;
    if (p == TOW_SWEEP_OPTIMAL_FIBER_LENGTH) {
        *own = m->optimal_fiber_length_m;
        g = rules ? &rules->fiber_length_m : NULL;
    } else {
        *own = m->tendon_slack_length_m;
        g = rules ? &rules->tendon_slack_length_m : NULL;
    }
    *lo = g && g->has_min ? g->min : *own * (1.0 - SWEEP_HALF_RANGE);
    *hi = g && g->has_max ? g->max : *own * (1.0 + SWEEP_HALF_RANGE);
    if (!(*hi > *lo)) {
        *lo = *own * (1.0 - SWEEP_HALF_RANGE);
        *hi = *own * (1.0 + SWEEP_HALF_RANGE);
    }
}

void report_analyse(const tow_muscle *m, const tow_muscle *opponent, const tow_rules *rules,
                    report_analysis *out)
{
    memset(out, 0, sizeof *out);
    out->iso_t90_s = out->isok_peak_N = out->isok_peak_time_s = NAN;
    out->submitted_margin_m = NAN;
    int ok = body_run(m, 0, &out->iso) == 0 && body_run(m, 1, &out->isok) == 0;
    if (ok) {
        /* The active peak of each run (item 8 of issue 14: with passive force
         * off every newton here is active). */
        double peak = -INFINITY;
        for (int k = 0; k < out->iso.trajectory.count; k++)
            if (out->iso.trajectory.rows[k].tendon_force_N[1] > peak)
                peak = out->iso.trajectory.rows[k].tendon_force_N[1];
        out->iso_t90_s = tow_trajectory_time_to_force(&out->iso.trajectory, 1, 0.9 * peak);
        peak = -INFINITY;
        for (int k = 0; k < out->isok.trajectory.count; k++)
            if (out->isok.trajectory.rows[k].tendon_force_N[1] > peak) {
                peak = out->isok.trajectory.rows[k].tendon_force_N[1];
                out->isok_peak_time_s = out->isok.trajectory.rows[k].time_s;
            }
        out->isok_peak_N = peak;
    }
    if (opponent) {
        tow_sim_options sim;
        tow_match_sim_options(&sim, 0);
        tow_sim_result r;
        tow_diag_list diag = {0};
        if (tow_simulate(m, opponent, &sim, &r, &diag) == 0)
            out->submitted_margin_m = -r.x_final_m;
        else
            ok = 0;
        tow_sim_result_free(&r);
        static const tow_sweep_param params[REPORT_SWEEP_COUNT] = {
            TOW_SWEEP_OPTIMAL_FIBER_LENGTH, TOW_SWEEP_TENDON_SLACK_LENGTH};
        for (int s = 0; s < REPORT_SWEEP_COUNT; s++) {
            report_sweep *w = &out->sweeps[out->sweep_count];
            double lo, hi;
            w->param = params[s];
            w->n = REPORT_SWEEP_POINTS;
            sweep_range(params[s], m, rules, &lo, &hi, &w->submitted);
            tow_sweep_point pts[REPORT_SWEEP_POINTS];
            tow_sim_options tournament;
            tow_match_sim_options(&tournament, 0);
            if (tow_sweep_run(m, opponent, &tournament, params[s], lo, hi, w->n, 1, pts,
                              &diag) != 0) {
                ok = 0;
                continue;
            }
            for (int i = 0; i < w->n; i++) {
                w->value[i] = pts[i].value;
                w->margin_m[i] = pts[i].margin_m;
            }
            out->sweep_count++;
        }
        tow_diag_free(&diag);
    }
    out->ok = ok;
}

void report_analysis_free(report_analysis *a)
{
    if (!a)
        return;
    tow_sim_result_free(&a->iso);
    tow_sim_result_free(&a->isok);
}

/* ---- Page data ---- */

static json_t *num_array(const double *v, int n, double scale)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++)
        json_array_append_new(a, jnum(scale * v[i]));
    return a;
}

/* t, force and l/l0 of side 1 of a body run. */
static json_t *body_json(const tow_sim_result *r, double l0)
{
    json_t *o = json_object(), *t = json_array(), *f = json_array(), *l = json_array();
    for (int k = 0; k < r->trajectory.count; k++) {
        const tow_sample *s = &r->trajectory.rows[k];
        json_array_append_new(t, jnum(s->time_s));
        json_array_append_new(f, jnum(s->tendon_force_N[1]));
        json_array_append_new(l, jnum(s->fiber_length_m[1] / l0));
    }
    json_object_set_new(o, "t", t);
    json_object_set_new(o, "f", f);
    json_object_set_new(o, "l", l);
    return o;
}

/* Mark jumps in a sweep so the chart does not join them with a line: a step
 * more than five times the median step and more than a tenth of the range
 * (a fiber falling off its force-length curve is a jump, not a slope). */
static json_t *sweep_breaks(const double *y, int n)
{
    json_t *a = json_array();
    double d[REPORT_SWEEP_POINTS], lo = INFINITY, hi = -INFINITY;
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (y[i] < lo) lo = y[i];
        if (y[i] > hi) hi = y[i];
        if (i > 0)
            d[m++] = fabs(y[i] - y[i - 1]);
    }
    double sorted[REPORT_SWEEP_POINTS];
    memcpy(sorted, d, (size_t)m * sizeof *d);
    for (int i = 1; i < m; i++)
        for (int j = i; j > 0 && sorted[j - 1] > sorted[j]; j--) {
            double t = sorted[j]; sorted[j] = sorted[j - 1]; sorted[j - 1] = t;
        }
    double median = m ? sorted[m / 2] : 0.0;
    json_array_append_new(a, json_false());
    for (int i = 1; i < n; i++)
        json_array_append_new(a, json_boolean(d[i - 1] > 5.0 * median &&
                                              d[i - 1] > 0.1 * (hi - lo)));
    return a;
}

json_t *report_entry_json(const char *id, const tow_muscle *m, int seed, const char *path_text,
                          const report_analysis *a, const char *opponent)
{
    json_t *o = json_object();
    json_object_set_new(o, "id", json_string(id));
    json_object_set_new(o, "path", jstr(path_text ? path_text : ""));
    json_object_set_new(o, "seed", json_integer(seed));
    if (!m)     /* an entry without a model (synthetic results): names only */
        return o;
    json_object_set_new(o, "muscle", jstr(m->name));
    json_object_set_new(o, "l0", jnum(m->optimal_fiber_length_m));
    double lo, hi;
    report_active_range(m, &lo, &hi);
    json_t *fal = json_array();
    json_array_append_new(fal, jnum(lo));
    json_array_append_new(fal, jnum(hi));
    json_object_set_new(o, "fal", isfinite(lo) ? fal : (json_decref(fal), json_null()));
    /* The excitation as defined: points of a step function, else samples
     * every 5 ms with the points themselves (so kinks show). */
    json_t *exc = json_object(), *et = json_array(), *eu = json_array();
    const tow_function *f = &m->excitation;
    if (m->has_excitation && f->kind == TOW_FN_STEP) {
        for (int i = 0; i < f->n; i++) {
            json_array_append_new(et, jnum(f->x[i]));
            json_array_append_new(eu, jnum(f->y[i]));
        }
    } else if (m->has_excitation) {
        int p = 0;
        for (int k = 0; k <= 200; k++) {
            double t = k * 0.005;
            while (p < f->n && f->x[p] < t - 1e-12) {
                if (f->x[p] > 0) {
                    json_array_append_new(et, jnum(f->x[p]));
                    json_array_append_new(eu, jnum(tow_function_eval(f, f->x[p])));
                }
                p++;
            }
            json_array_append_new(et, jnum(t));
            json_array_append_new(eu, jnum(tow_function_eval(f, t)));
        }
    } else {
        json_array_append_new(et, jnum(0.0));
        json_array_append_new(eu, jnum(0.0));
    }
    json_object_set_new(exc, "t", et);
    json_object_set_new(exc, "u", eu);
    json_object_set_new(exc, "step", json_boolean(!m->has_excitation || f->kind == TOW_FN_STEP));
    json_object_set_new(o, "exc", exc);
    if (!a) {
        json_object_set_new(o, "report", json_null());
        return o;
    }
    json_t *r = json_object();
    json_object_set_new(r, "opponent", jstr(opponent ? opponent : "the house muscle"));
    if (a->iso.trajectory.count && a->isok.trajectory.count) {
        json_t *iso = body_json(&a->iso, m->optimal_fiber_length_m);
        double peak = 0;
        for (int k = 0; k < a->iso.trajectory.count; k++)
            if (a->iso.trajectory.rows[k].tendon_force_N[1] > peak)
                peak = a->iso.trajectory.rows[k].tendon_force_N[1];
        json_object_set_new(iso, "t90", jnum(a->iso_t90_s));
        json_object_set_new(iso, "ref", jnum(peak));
        json_object_set_new(r, "iso", iso);
        json_t *isok = body_json(&a->isok, m->optimal_fiber_length_m);
        json_object_set_new(isok, "peak_f", jnum(a->isok_peak_N));
        json_object_set_new(isok, "peak_t", jnum(a->isok_peak_time_s));
        json_object_set_new(r, "isok", isok);
    }
    json_t *sw = json_array();
    for (int s = 0; s < a->sweep_count; s++) {
        const report_sweep *w = &a->sweeps[s];
        json_t *so = json_object();
        json_object_set_new(so, "param", json_string(tow_sweep_param_name(w->param)));
        json_object_set_new(so, "unit", json_string(tow_sweep_param_unit(w->param)));
        json_object_set_new(so, "coupled", json_string(w->param == TOW_SWEEP_OPTIMAL_FIBER_LENGTH
                                                           ? "volume F0 l0 kept"
                                                           : "nothing else changed"));
        json_object_set_new(so, "values", num_array(w->value, w->n, 1.0));
        json_object_set_new(so, "margin_mm", num_array(w->margin_m, w->n, 1000.0));
        json_object_set_new(so, "breaks", sweep_breaks(w->margin_m, w->n));
        json_object_set_new(so, "submitted", jnum(w->submitted));
        json_object_set_new(so, "submitted_mm", jnum(1000.0 * a->submitted_margin_m));
        json_array_append_new(sw, so);
    }
    json_object_set_new(r, "sweeps", sw);
    json_object_set_new(o, "report", r);
    return o;
}

void report_trajectory_json(json_t *o, const tow_trajectory *tr)
{
    if (tr->count <= 0)
        return;
    json_t *t = json_array(), *x = json_array();
    json_t *a[2] = {json_array(), json_array()}, *l[2] = {json_array(), json_array()};
    json_t *f[2] = {json_array(), json_array()};
    for (int k = 0; k < tr->count; k++) {
        const tow_sample *s = &tr->rows[k];
        json_array_append_new(t, jnum(s->time_s));
        json_array_append_new(x, jnum(s->x_m));
        for (int side = 0; side < 2; side++) {
            json_array_append_new(a[side], jnum(s->activation[side]));
            json_array_append_new(l[side], jnum(s->fiber_length_m[side]));
            json_array_append_new(f[side], jnum(s->tendon_force_N[side]));
        }
    }
    json_t *aa = json_array(), *ll = json_array(), *ff = json_array();
    for (int side = 0; side < 2; side++) {
        json_array_append_new(aa, a[side]);
        json_array_append_new(ll, l[side]);
        json_array_append_new(ff, f[side]);
    }
    json_object_set_new(o, "t", t);
    json_object_set_new(o, "x", x);
    json_object_set_new(o, "a", aa);
    json_object_set_new(o, "l", ll);
    json_object_set_new(o, "f", ff);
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
