/* experiment.c - the lab's ratio sweeps and the design sweep (tow_experiment.h).
 *
 * Orchestration only: every number comes from tow_simulate on muscles built
 * here by copying a base muscle and changing a few fields. The physics is in
 * muscle.c and sim.c; the files and tables are the command line's. */
#include "tow_experiment.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- The base muscle ------------------------------------------------------ */

int tow_experiment_base_muscle(tow_muscle *m)
{
    memset(m, 0, sizeof *m);
    snprintf(m->name, sizeof m->name, "muscle_2");
    m->model_number = 7;
    m->activation = TOW_ACTIVATION_MODEL7;
    m->max_force_N = 350.0;
    m->optimal_fiber_length_m = 0.1;
    m->tendon_slack_length_m = 0.2;
    m->pennation_angle_rad = 0.0;
    m->timescale_s = 0.2;
    m->tau_act_s = 0.015;
    m->tau_deact_s = 0.05;
    m->damping_norm = TOW_DEFAULT_DAMPING;
    m->passive_kind = TOW_PASSIVE_BUILTIN;
    if (tow_default_tendon_curve(&m->tendon_curve) || tow_default_active_curve(&m->active_curve)) {
        tow_muscle_free(m);
        return -1;
    }
    tow_muscle_update_derived(m);
    return 0;
}

/* ---- Ratio sweeps ---------------------------------------------------------- */

void tow_ratio_options_default(tow_ratio_options *opt)
{
    tow_sim_options sim;
    tow_sim_options_default(&sim);
    memset(opt, 0, sizeof *opt);
    opt->motion = TOW_MOTION_FIXED;
    opt->start_m = 0.0;
    opt->speed_m_s = 0.0;
    opt->sum_length_m = 0.3;
    opt->duration_s = 1.0;
    opt->passive_on = 1;
    opt->sample_interval_s = 0.001;
    /* The most compliant tendon of the lab's sweep (ratio 8) is still
     * creeping after a few seconds (tests/test_engine.c needs 6 s), so the
     * steady force comes from a run of its own, lengthened until it settles. */
    opt->settle_s = 10.0;
    opt->settle_max_s = 160.0;
    opt->settle_rel_tol = 1e-7;
    opt->rtol = sim.rtol;
    opt->atol_x_m = sim.atol_x_m;
    opt->settle_rtol = 1e-10;
    opt->settle_atol_x_m = 1e-12;
}

int tow_ratio_muscle(const tow_muscle *base, double ratio, double sum_length_m,
                     tow_muscle *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    if (!(ratio > 0.0) || !isfinite(ratio) || !(sum_length_m > 0.0) || !isfinite(sum_length_m)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                     "tendon-to-fiber ratio %g and length sum %g m must both be positive",
                     ratio, sum_length_m);
        return -1;
    }
    if (tow_muscle_copy(out, base)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "out of memory copying muscle '%s'",
                     base->name);
        return -1;
    }
    out->optimal_fiber_length_m = sum_length_m / (1.0 + ratio);
    out->tendon_slack_length_m = sum_length_m - out->optimal_fiber_length_m;
    /* Full excitation from t = 0 (lab VII-C): one step point, held. */
    static const double t0[] = {0.0}, one[] = {1.0};
    tow_function_free(&out->excitation);
    if (tow_function_init(&out->excitation, TOW_FN_STEP, TOW_EXTEND_HOLD, t0, one, 1)) {
        tow_muscle_free(out);
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "out of memory building the excitation");
        return -1;
    }
    out->has_excitation = 1;
    tow_muscle_update_derived(out);
    return 0;
}

double tow_trajectory_time_to_force(const tow_trajectory *tr, int side, double level_N)
{
    if (!isfinite(level_N))
        return NAN;
    for (int k = 0; k < tr->count; k++) {
        double F = tr->rows[k].tendon_force_N[side];
        if (F < level_N)
            continue;
        if (k == 0)
            return tr->rows[0].time_s;
        const tow_sample *a = &tr->rows[k - 1], *b = &tr->rows[k];
        double Fa = a->tendon_force_N[side];
        /* Fa < level_N <= F, so the denominator is positive. */
        return a->time_s + (level_N - Fa) / (F - Fa) * (b->time_s - a->time_s);
    }
    return NAN;
}

static void sim_options_for(const tow_ratio_options *opt, tow_sim_options *sim)
{
    tow_sim_options_default(sim);
    sim->motion = opt->motion;
    sim->start_m = opt->start_m;
    sim->speed_m_s = opt->motion == TOW_MOTION_SPEED ? opt->speed_m_s : 0.0;
    sim->duration_s = opt->duration_s;
    sim->passive_on = opt->passive_on;
    sim->sample_interval_s = opt->sample_interval_s;
    sim->rtol = opt->rtol;
    sim->atol_x_m = opt->atol_x_m;
}

/* Isometric steady force: run for T with ten samples and call it settled
 * when the last tenth changed the force by at most settle_rel_tol; else
 * double T. The force approaches its equilibrium monotonically (no mass in
 * the fixed-block system), so a small last-tenth change means it is there. */
static int settle(const tow_muscle *m, const tow_ratio_options *opt, tow_ratio_result *out,
                  tow_diag_list *diag)
{
    tow_sim_options sim;
    sim_options_for(opt, &sim);
    sim.rtol = opt->settle_rtol;
    sim.atol_x_m = opt->settle_atol_x_m;
    double T = opt->settle_s > opt->duration_s ? opt->settle_s : opt->duration_s;
    for (;;) {
        sim.duration_s = T;
        sim.sample_interval_s = T / 10.0;
        tow_sim_result r;
        if (tow_simulate(NULL, m, &sim, &r, diag)) {
            tow_sim_result_free(&r);
            return -1;
        }
        double F_end = r.final_force_N[1];
        double F_before = r.trajectory.count >= 2
                              ? r.trajectory.rows[r.trajectory.count - 2].tendon_force_N[1]
                              : 0.0;
        tow_sim_result_free(&r);
        out->steady_force_N = F_end;
        out->settle_time_s = T;
        out->settled = fabs(F_end - F_before) <= opt->settle_rel_tol * fabs(F_end) + 1e-12;
        if (out->settled || 2.0 * T > opt->settle_max_s)
            return 0;
        T *= 2.0;
    }
}

int tow_ratio_run(const tow_muscle *base, double ratio, const tow_ratio_options *opt,
                  tow_ratio_result *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    out->ratio = ratio;
    out->steady_force_N = out->t50_s = out->t90_s = NAN;
    out->rise_reference_N = NAN;
    if (opt->motion != TOW_MOTION_FIXED && opt->motion != TOW_MOTION_SPEED) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                     "a ratio sweep prescribes the block: fixed or constant speed");
        return -1;
    }
    if (!(opt->sample_interval_s > 0.0)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                     "a ratio sweep needs a positive sample interval for its rise times");
        return -1;
    }
    if (tow_ratio_muscle(base, ratio, opt->sum_length_m, &out->muscle, diag))
        return -1;
    out->optimal_fiber_length_m = out->muscle.optimal_fiber_length_m;
    out->tendon_slack_length_m = out->muscle.tendon_slack_length_m;

    tow_sim_options sim;
    sim_options_for(opt, &sim);
    if (tow_simulate(NULL, &out->muscle, &sim, &out->run, diag))
        return -1;
    out->final_force_N = out->run.final_force_N[1];

    /* Peak from the samples, so its time is a sample time. */
    const tow_trajectory *tr = &out->run.trajectory;
    out->peak_force_N = -INFINITY;
    for (int k = 0; k < tr->count; k++)
        if (tr->rows[k].tendon_force_N[1] > out->peak_force_N) {
            out->peak_force_N = tr->rows[k].tendon_force_N[1];
            out->peak_time_s = tr->rows[k].time_s;
        }

    /* Active and passive parts of every sample. */
    out->active_peak_force_N = -INFINITY;
    out->passive_start_N = out->passive_peak_N = 0.0;
    double *active = malloc(((size_t)tr->count + 1) * sizeof *active);
    if (!active) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "out of memory");
        return -1;
    }
    for (int k = 0; k < tr->count; k++) {
        double passive = tow_ratio_passive_N(out, opt->passive_on, k);
        active[k] = tr->rows[k].tendon_force_N[1] - passive;
        if (k == 0)
            out->passive_start_N = passive;
        if (passive > out->passive_peak_N)
            out->passive_peak_N = passive;
        if (active[k] > out->active_peak_force_N) {
            out->active_peak_force_N = active[k];
            out->active_peak_time_s = tr->rows[k].time_s;
        }
    }
    if (opt->motion == TOW_MOTION_FIXED) {
        free(active);
        if (settle(&out->muscle, opt, out, diag))
            return -1;
        out->rise_reference_N = out->steady_force_N;
        out->t50_s = tow_trajectory_time_to_force(tr, 1, 0.5 * out->rise_reference_N);
        out->t90_s = tow_trajectory_time_to_force(tr, 1, 0.9 * out->rise_reference_N);
        return 0;
    }
    /* Isokinetic: the length keeps changing, so the rise is toward the
     * active peak, timed on the active part. */
    out->rise_reference_N = out->active_peak_force_N;
    out->t50_s = out->t90_s = NAN;
    for (int level = 0; level < 2; level++) {
        double target = (level ? 0.9 : 0.5) * out->rise_reference_N, t = NAN;
        for (int k = 0; k < tr->count && isnan(t); k++) {
            if (active[k] < target)
                continue;
            if (k == 0)
                t = tr->rows[0].time_s;
            else
                t = tr->rows[k - 1].time_s + (target - active[k - 1]) / (active[k] - active[k - 1]) *
                                                 (tr->rows[k].time_s - tr->rows[k - 1].time_s);
        }
        if (level)
            out->t90_s = t;
        else
            out->t50_s = t;
    }
    free(active);
    return 0;
}

double tow_ratio_passive_N(const tow_ratio_result *r, int passive_on, int k)
{
    const tow_muscle *m = &r->muscle;
    double l = r->run.trajectory.rows[k].fiber_length_m[1] / m->optimal_fiber_length_m;
    return passive_on ? tow_passive_force_norm(m, l) * tow_cos_pennation(m, l) * m->max_force_N
                      : 0.0;
}

void tow_ratio_zero_force_why(const tow_muscle *m, const tow_trajectory *tr, int side,
                              char *buf, size_t size)
{
    buf[0] = '\0';
    if (tr->count < 1 || !(m->optimal_fiber_length_m > 0))
        return;
    double peak = 0.0, lmin = INFINITY, lmax = -INFINITY;
    for (int k = 0; k < tr->count; k++) {
        double f = fabs(tr->rows[k].tendon_force_N[side]);
        double l = tr->rows[k].fiber_length_m[side] / m->optimal_fiber_length_m;
        peak = f > peak ? f : peak;
        lmin = l < lmin ? l : lmin;
        lmax = l > lmax ? l : lmax;
    }
    if (peak >= 1e-6 * m->max_force_N)
        return;
    /* Where the active force-length curve is above zero (as study/ draws it). */
    const tow_function *f = &m->active_curve;
    double lo = NAN, hi = NAN;
    for (int i = 0; f->n > 0 && i <= 4000; i++) {
        double x = f->x[0] + (f->x[f->n - 1] - f->x[0]) * i / 4000.0;
        if (tow_function_eval(f, x) > 1e-9) {
            if (isnan(lo))
                lo = x;
            hi = x;
        }
    }
    double l0 = tr->rows[0].fiber_length_m[side] / m->optimal_fiber_length_m;
    if (isnan(lo))
        snprintf(buf, size, "no force: the active force-length curve is zero everywhere");
    else if (lmin > hi)
        snprintf(buf, size, "no force: fiber starts at %.2f l0, beyond the force-length curve "
                            "(%.2f to %.2f l0), and never shortens into it", l0, lo, hi);
    else if (lmax < lo)
        snprintf(buf, size, "no force: fiber starts at %.2f l0, short of the force-length curve "
                            "(%.2f to %.2f l0), and never lengthens into it", l0, lo, hi);
    else
        snprintf(buf, size, "no force: the fiber (%.2f to %.2f l0) made none; is the muscle "
                            "excited?", lmin, lmax);
}

void tow_ratio_result_free(tow_ratio_result *r)
{
    if (!r)
        return;
    tow_muscle_free(&r->muscle);
    tow_sim_result_free(&r->run);
}

/* ---- Design sweeps --------------------------------------------------------- */

static const struct {
    const char *name;           /* .msl keyword */
    const char *unit;           /* unit of the swept value */
} sweep_params[TOW_SWEEP_PARAM_COUNT] = {
    [TOW_SWEEP_MAX_FORCE] = {"max_force", "N"},
    [TOW_SWEEP_OPTIMAL_FIBER_LENGTH] = {"optimal_fiber_length", "m"},
    [TOW_SWEEP_TENDON_SLACK_LENGTH] = {"tendon_slack_length", "m"},
    [TOW_SWEEP_PENNATION_ANGLE] = {"pennation_angle", "deg"},
    [TOW_SWEEP_TIMESCALE] = {"timescale", "s"},
    [TOW_SWEEP_VMAX] = {"vmax", "l0/s"},
    [TOW_SWEEP_TAU_ACT] = {"activation_timeconstant", "s"},
    [TOW_SWEEP_TAU_DEACT] = {"deactivation_timeconstant", "s"},
};

int tow_sweep_param_from_name(const char *name)
{
    if (!strcmp(name, "max_contraction_velocity"))
        return TOW_SWEEP_VMAX;
    for (int p = 0; p < TOW_SWEEP_PARAM_COUNT; p++)
        if (!strcmp(name, sweep_params[p].name))
            return p;
    return -1;
}

const char *tow_sweep_param_name(tow_sweep_param p)
{
    return (unsigned)p < TOW_SWEEP_PARAM_COUNT ? sweep_params[p].name : "?";
}

const char *tow_sweep_param_unit(tow_sweep_param p)
{
    return (unsigned)p < TOW_SWEEP_PARAM_COUNT ? sweep_params[p].unit : "?";
}

int tow_sweep_apply(tow_muscle *m, tow_sweep_param p, double value, int coupled,
                    tow_diag_list *diag)
{
    const char *name = tow_sweep_param_name(p);
    if (!isfinite(value) ||
        (p == TOW_SWEEP_PENNATION_ANGLE ? !(value >= 0.0 && value < 90.0) : !(value > 0.0))) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "%s = %g %s cannot be simulated: %s", name,
                     value, tow_sweep_param_unit(p),
                     p == TOW_SWEEP_PENNATION_ANGLE ? "use 0 <= angle < 90 degrees"
                                                    : "use a positive value");
        return -1;
    }
    switch (p) {
    case TOW_SWEEP_MAX_FORCE:
        /* Same volume A l0 = F0 l0 / sigma0: more force means shorter fibers. */
        if (coupled)
            m->optimal_fiber_length_m *= m->max_force_N / value;
        m->max_force_N = value;
        break;
    case TOW_SWEEP_OPTIMAL_FIBER_LENGTH:
        if (coupled)
            m->max_force_N *= m->optimal_fiber_length_m / value;
        m->optimal_fiber_length_m = value;
        break;
    case TOW_SWEEP_TENDON_SLACK_LENGTH:
        m->tendon_slack_length_m = value;
        break;
    case TOW_SWEEP_PENNATION_ANGLE:
        m->pennation_angle_rad = value * M_PI / 180.0;
        break;
    case TOW_SWEEP_TIMESCALE:
    case TOW_SWEEP_VMAX: {
        double tau = p == TOW_SWEEP_VMAX ? 1.0 / value : value;
        /* Same power F0 l0 / tau_c: faster fibers cost force. */
        if (coupled)
            m->max_force_N *= tau / m->timescale_s;
        m->timescale_s = tau;
        break;
    }
    case TOW_SWEEP_TAU_ACT:
        m->tau_act_s = value;
        break;
    case TOW_SWEEP_TAU_DEACT:
        m->tau_deact_s = value;
        break;
    default:
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "unknown sweep parameter %d", (int)p);
        return -1;
    }
    tow_muscle_update_derived(m);
    return 0;
}

int tow_sweep_run(const tow_muscle *entry, const tow_muscle *opponent,
                  const tow_sim_options *sim, tow_sweep_param p, double lo, double hi, int n,
                  int coupled, tow_sweep_point *points, tow_diag_list *diag)
{
    if (n < 1) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "a sweep needs at least one value");
        return -1;
    }
    for (int i = 0; i < n; i++) {
        /* lo + i step, with the end exactly hi (no accumulated rounding) */
        double value = n == 1 ? lo : i == n - 1 ? hi : lo + (hi - lo) * i / (n - 1);
        tow_muscle v;
        if (tow_muscle_copy(&v, entry)) {
            tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "out of memory copying '%s'", entry->name);
            return -1;
        }
        if (tow_sweep_apply(&v, p, value, coupled, diag)) {
            tow_muscle_free(&v);
            return -1;
        }
        tow_sim_result r;
        int rc = tow_simulate(&v, opponent, sim, &r, diag);
        tow_sweep_point *pt = &points[i];
        pt->value = value;
        pt->max_force_N = v.max_force_N;
        pt->optimal_fiber_length_m = v.optimal_fiber_length_m;
        pt->timescale_s = v.timescale_s;
        pt->x_final_m = r.x_final_m;
        pt->margin_m = -r.x_final_m;
        pt->x_integral_m_s = r.x_integral_m_s;
        tow_sim_result_free(&r);
        tow_muscle_free(&v);
        if (rc) {
            tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "the match at %s = %g %s failed",
                         tow_sweep_param_name(p), value, tow_sweep_param_unit(p));
            return -1;
        }
    }
    return 0;
}
