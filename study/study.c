/* study.c - one entry's study (tow_study.h): its curves, its own muscle in
 * the lab's experiments, its sensitivity and its matches.
 *
 * Every run is under tournament conditions (passive force off), so the
 * curves explain the matches: a fiber that is far off the force-length
 * curve's active range in the isokinetic run will also lose force in a
 * match. The experiments are the engine's (tow_simulate with prescribed
 * motion, tow_sweep_run); the matches are the match seam's
 * (tow_match_run_all), so a report says what a tournament would. */
#include "tow_study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SWEEP_HALF_RANGE 0.5    /* without rules: +-50 % of the entry's value */
#define EXC_SAMPLES 200         /* a smooth excitation drawn every 5 ms over 1 s */

/* ---- Shape ---- */

static void active_range(const tow_muscle *m, double *lo, double *hi)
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

static void exc_add(tow_study_shape *s, double t, double u)
{
    s->exc_t_s[s->exc_count] = t;
    s->exc_u[s->exc_count++] = u;
}

int tow_study_shape_of(const tow_muscle *m, tow_study_shape *out)
{
    memset(out, 0, sizeof *out);
    active_range(m, &out->active_lo, &out->active_hi);
    const tow_function *f = &m->excitation;
    out->exc_step = !m->has_excitation || f->kind == TOW_FN_STEP;
    /* The excitation as defined: points of a step function, else samples
     * every 5 ms with the points themselves (so kinks show). */
    size_t cap = (size_t)(m->has_excitation ? f->n : 0) + EXC_SAMPLES + 2;
    out->exc_t_s = malloc(cap * sizeof *out->exc_t_s);
    out->exc_u = malloc(cap * sizeof *out->exc_u);
    if (!out->exc_t_s || !out->exc_u)
        return -1;
    if (m->has_excitation && f->kind == TOW_FN_STEP) {
        for (int i = 0; i < f->n; i++)
            exc_add(out, f->x[i], f->y[i]);
    } else if (m->has_excitation) {
        int p = 0;
        for (int k = 0; k <= EXC_SAMPLES; k++) {
            double t = k * 0.005;
            while (p < f->n && f->x[p] < t - 1e-12) {
                if (f->x[p] > 0)
                    exc_add(out, f->x[p], tow_function_eval(f, f->x[p]));
                p++;
            }
            exc_add(out, t, tow_function_eval(f, t));
        }
    } else {
        exc_add(out, 0.0, 0.0);
    }
    return 0;
}

/* ---- Body ---- */

/* One body run: the entry alone as muscle 2 (the right side, path 0.3 - x),
 * full excitation from t = 0. The trajectory moves to *traj. */
static int body_run(const tow_muscle *m, int isokinetic, tow_trajectory *traj)
{
    tow_muscle full;
    tow_diag_list diag = {0};
    tow_sim_result res;
    memset(traj, 0, sizeof *traj);
    memset(&res, 0, sizeof res);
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
    sim.sample_interval_s = TOW_STUDY_CURVE_SAMPLE_S;
    sim.motion = isokinetic ? TOW_MOTION_SPEED : TOW_MOTION_FIXED;
    sim.start_m = isokinetic ? TOW_STUDY_ISOK_START_M : 0.0;
    sim.speed_m_s = isokinetic ? TOW_STUDY_ISOK_SPEED_M_S : 0.0;
    if (rc == 0)
        rc = tow_simulate(NULL, &full, &sim, &res, &diag);
    *traj = res.trajectory;
    memset(&res.trajectory, 0, sizeof res.trajectory);
    tow_sim_result_free(&res);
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

/* The peaks of the two runs (with passive force off every newton here is
 * active: issue 14 item 8). */
static void body_peaks(tow_study_body *b)
{
    double peak = -INFINITY;
    b->iso_peak_N = 0.0;
    for (int k = 0; k < b->iso.count; k++) {
        double f = b->iso.rows[k].tendon_force_N[1];
        peak = f > peak ? f : peak;
        b->iso_peak_N = f > b->iso_peak_N ? f : b->iso_peak_N;
    }
    b->iso_t90_s = tow_trajectory_time_to_force(&b->iso, 1, 0.9 * peak);
    peak = -INFINITY;
    for (int k = 0; k < b->isok.count; k++)
        if (b->isok.rows[k].tendon_force_N[1] > peak) {
            peak = b->isok.rows[k].tendon_force_N[1];
            b->isok_peak_time_s = b->isok.rows[k].time_s;
        }
    b->isok_peak_N = peak;
}

static int sweeps(const tow_muscle *m, const tow_muscle *house, const tow_rules *rules,
                  tow_study_body *b)
{
    static const tow_sweep_param params[TOW_STUDY_SWEEP_COUNT] = {
        TOW_SWEEP_OPTIMAL_FIBER_LENGTH, TOW_SWEEP_TENDON_SLACK_LENGTH};
    tow_diag_list diag = {0};
    int ok = 1;
    for (int s = 0; s < TOW_STUDY_SWEEP_COUNT; s++) {
        tow_study_sweep *w = &b->sweeps[b->sweep_count];
        double lo, hi;
        w->param = params[s];
        w->coupled = params[s] == TOW_SWEEP_OPTIMAL_FIBER_LENGTH ? "volume F0 l0 kept"
                                                                 : "nothing else changed";
        w->n = TOW_STUDY_SWEEP_POINTS;
        sweep_range(params[s], m, rules, &lo, &hi, &w->submitted);
        tow_sweep_point pts[TOW_STUDY_SWEEP_POINTS];
        tow_sim_options tournament;
        tow_match_sim_options(&tournament, 0);
        if (tow_sweep_run(m, house, &tournament, params[s], lo, hi, w->n, 1, pts, &diag) != 0) {
            ok = 0;
            continue;
        }
        for (int i = 0; i < w->n; i++) {
            w->value[i] = pts[i].value;
            w->margin_m[i] = pts[i].margin_m;
        }
        b->sweep_count++;
    }
    tow_diag_free(&diag);
    return ok;
}

/* The body of s's entry m; the house match (if any) is s->matches[0]. */
static void body(const tow_muscle *m, const tow_study_options *opt, tow_study *s)
{
    tow_study_body *b = &s->body;
    memset(b, 0, sizeof *b);
    b->iso_t90_s = b->isok_peak_N = b->isok_peak_time_s = NAN;
    b->submitted_margin_m = NAN;
    int ok = body_run(m, 0, &b->iso) == 0;
    ok = body_run(m, 1, &b->isok) == 0 && ok;
    if (ok) {
        body_peaks(b);
        tow_ratio_zero_force_why(m, &b->iso, 1, b->iso_why, sizeof b->iso_why);
        tow_ratio_zero_force_why(m, &b->isok, 1, b->isok_why, sizeof b->isok_why);
    }
    if (opt->house && s->match_count > 0) {
        const tow_match_result *r = &s->matches[0].result;
        b->submitted_margin_m = tow_match_pull_m(r, 0);
        ok = ok && r->ok;
        ok = sweeps(m, opt->house->muscle, opt->rules, b) && ok;
    }
    b->ok = ok;
    s->has_body = 1;
}

/* ---- Matches ---- */

static const tow_bracket_entry *opponent_of(const tow_study_options *opt, int k)
{
    return opt->house ? (k == 0 ? opt->house : &opt->field[k - 1]) : &opt->field[k];
}

/* The n x per matches of jobs into res. With trajectory_first_only, each
 * entry's first match (with its trajectory) in one batch, then the others
 * (without) in another: the jobs put in that order, the results put back. */
static int play(const tow_match_job *jobs, tow_match_result *res, int n, int per,
                const tow_study_options *opt)
{
    const int threads = opt->threads > 0 ? opt->threads : 1;
    const size_t total = (size_t)n * (size_t)per;
    if (!opt->with_trajectory || !opt->trajectory_first_only || per < 2) {
        tow_match_run_all(jobs, (int)total, threads, opt->with_trajectory, tow_match_play_fn,
                          NULL, res);
        return 0;
    }
    tow_match_job *order = calloc(total, sizeof *order);
    tow_match_result *got = calloc(total, sizeof *got);
    if (!order || !got) {
        free(order);
        free(got);
        return -1;
    }
    /* position of job (i, k): the firsts 0..n-1, then the others entry by entry */
#define AT(i, k) ((k) == 0 ? (size_t)(i) : (size_t)n + (size_t)(i) * (per - 1) + (k) - 1)
    for (int i = 0; i < n; i++)
        for (int k = 0; k < per; k++)
            order[AT(i, k)] = jobs[(size_t)i * per + k];
    tow_match_run_all(order, n, threads, 1, tow_match_play_fn, NULL, got);
    tow_match_run_all(order + n, (int)(total - (size_t)n), threads, 0, tow_match_play_fn, NULL,
                      got + n);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < per; k++)
            res[(size_t)i * per + k] = got[AT(i, k)];
#undef AT
    free(order);
    free(got);
    return 0;
}

int tow_study_entries(const tow_bracket_entry *entries, int n, const tow_study_options *opt,
                      tow_study *out, tow_diag_list *diag)
{
    memset(out, 0, (size_t)(n > 0 ? n : 0) * sizeof *out);
    int per = (opt->house ? 1 : 0) + (opt->field ? opt->field_count : 0);
    size_t total = (size_t)n * (size_t)per;
    tow_match_job *jobs = calloc(total + 1, sizeof *jobs);
    tow_match_result *res = calloc(total + 1, sizeof *res);
    int rc = jobs && res ? 0 : -1;
    for (int i = 0; rc == 0 && i < n; i++) {
        out[i].matches = calloc((size_t)per + 1, sizeof *out[i].matches);
        if (!out[i].matches)
            rc = -1;
        for (int k = 0; rc == 0 && k < per; k++) {
            jobs[(size_t)i * per + k].left = &entries[i];
            jobs[(size_t)i * per + k].right = opponent_of(opt, k);
        }
    }
    /* One batch, on every process of tow-mpi alike (rc is the same there:
     * memory permitting, which the seam cannot tell apart anyway); two when
     * only the first matches keep their trajectories. */
    if (rc == 0 && total > 0)
        rc = play(jobs, res, n, per, opt);
    for (int i = 0; rc == 0 && i < n; i++) {
        for (int k = 0; k < per; k++) {
            tow_study_match *m = &out[i].matches[k];
            m->opponent = opponent_of(opt, k);
            snprintf(m->mot_name, sizeof m->mot_name, "vs-%s.mot", m->opponent->id);
            if (tow_study_shape_of(m->opponent->muscle, &m->opponent_shape) != 0)
                rc = -1;
            m->result = res[(size_t)i * per + k];
            memset(&res[(size_t)i * per + k], 0, sizeof *res);
            out[i].match_count++;
        }
    }
    for (int i = 0; rc == 0 && i < n; i++) {
        if (tow_study_shape_of(entries[i].muscle, &out[i].shape) != 0)
            rc = -1;
        else if (opt->body)
            body(entries[i].muscle, opt, &out[i]);
    }
    for (size_t j = 0; res && j < total; j++)
        tow_match_result_free(&res[j]);
    free(res);
    free(jobs);
    if (rc != 0)
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "out of memory");
    return rc;
}

int tow_study_entry(const tow_bracket_entry *entry, const tow_study_options *opt,
                    tow_study *out, tow_diag_list *diag)
{
    return tow_study_entries(entry, 1, opt, out, diag);
}

void tow_study_thin(tow_study *s)
{
    for (int k = 0; k < s->match_count; k++)
        tow_match_thin_trajectory(&s->matches[k].result, TOW_STUDY_PAGE_SAMPLE_S);
}

void tow_study_free(tow_study *s)
{
    if (!s)
        return;
    free(s->shape.exc_t_s);
    free(s->shape.exc_u);
    free(s->body.iso.rows);
    free(s->body.isok.rows);
    for (int k = 0; k < s->match_count; k++) {
        tow_match_result_free(&s->matches[k].result);
        free(s->matches[k].opponent_shape.exc_t_s);
        free(s->matches[k].opponent_shape.exc_u);
    }
    free(s->matches);
    memset(s, 0, sizeof *s);
}

void tow_study_free_all(tow_study *s, int n)
{
    for (int i = 0; s && i < n; i++)
        tow_study_free(&s[i]);
}

/* ---- The lab's VII-C experiments ---- */

int tow_study_lab_ratios(tow_ratio_study *iso, tow_ratio_study *isok, tow_diag_list *diag)
{
    tow_ratio_study_options o;
    memset(iso, 0, sizeof *iso);
    memset(isok, 0, sizeof *isok);
    for (int k = 0; k < 2; k++) {
        tow_ratio_study *st = k ? isok : iso;
        tow_ratio_study_defaults(&o, k ? "isokinetic" : "isometric", !k);
        if (tow_ratio_study_init(st, &o, diag))
            return -1;
        while (st->done < st->opt.ratio_count)
            if (tow_ratio_study_run_next(st, diag))
                return -1;
    }
    return 0;
}
