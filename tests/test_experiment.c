/* test_experiment.c - the lab's ratio sweeps and the design sweep
 * (engine/experiment.c) against values known without the code under test:
 * the isometric equilibrium solved here by bisection on SPEC section 2's
 * equations, Zajac's ordering of rise times, the prescribed isokinetic path,
 * exact interpolation on a made-up trajectory, and the rules' budgets. */
#include "testutil.h"
#include "engine_fixture.h"
#include "tow_bracket.h"
#include "tow_experiment.h"

#include <stdlib.h>

static const double LAB_RATIOS[] = {0.5, 1.0, 2.0, 4.0, 8.0};
#define N_LAB_RATIOS 5

/* ---- The isometric equilibrium, from SPEC section 2 alone ---------------- */

/* cos(alpha) at normalized fiber length l, constant thickness h, floor 0.1. */
static double cos_pennation(double h, double l)
{
    double s = h / l;
    double c = s < 1.0 ? sqrt(1.0 - s * s) : 0.0;
    return c < 0.1 ? 0.1 : c;
}

/* Normalized tendon force at fiber length l for path mt (SPEC 2.4). */
static double tendon_force(const tow_muscle *m, double mt_m, double l)
{
    double h = sin(m->pennation_angle_rad);
    double lsT = m->tendon_slack_length_m / m->optimal_fiber_length_m;
    double lT = mt_m / m->optimal_fiber_length_m - l * cos_pennation(h, l);
    double strain = (lT - lsT) / lsT;
    return strain > 0.0 ? tow_function_eval(&m->tendon_curve, strain) : 0.0;
}

/* At steady state a = 1 and v = 0, so F = FT/cos - FP = fAL (SPEC 2.6-2.7,
 * g(0) = 1, no damping force): FT - (fAL + FP) cos = 0. The model-4 passive
 * curve is written out here, not taken from the engine. */
static double residual(const tow_muscle *m, double mt_m, double l, int passive_on)
{
    double fal = tow_function_eval(&m->active_curve, l);
    double fp = passive_on ? exp(8.0 * (l - 1.0)) / exp(4.0) : 0.0;
    return tendon_force(m, mt_m, l) - ((fal > 0 ? fal : 0) + fp) *
                                          cos_pennation(sin(m->pennation_angle_rad), l);
}

/* Walk down from the slack fiber length (where the tendon pulls nothing and
 * the residual is negative) to the first sign change, then bisect. The fiber
 * starts near slack and shortens, so this first root is where it stops. */
static double equilibrium_force_N(const tow_muscle *m, double mt_m, int passive_on)
{
    double h = sin(m->pennation_angle_rad);
    double along = mt_m / m->optimal_fiber_length_m -
                   m->tendon_slack_length_m / m->optimal_fiber_length_m;
    double hi = sqrt(along * along + h * h), lo = hi;
    assert_true(residual(m, mt_m, hi, passive_on) < 0.0);
    while (residual(m, mt_m, lo, passive_on) < 0.0) {
        hi = lo;
        lo -= 1e-3;
        assert_true(lo > 0.3);
    }
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (residual(m, mt_m, mid, passive_on) > 0.0) lo = mid; else hi = mid;
    }
    return m->max_force_N * tendon_force(m, mt_m, 0.5 * (lo + hi));
}

static void check_isometric_equilibrium(const tow_muscle *base, int passive_on)
{
    tow_ratio_options o;
    tow_ratio_options_default(&o);
    o.passive_on = passive_on;
    for (int i = 0; i < N_LAB_RATIOS; i++) {
        tow_ratio_result r;
        assert_int_equal(tow_ratio_run(base, LAB_RATIOS[i], &o, &r, NULL), 0);
        assert_true(r.settled);
        /* the built muscle is the lab's: lsT / l0 = ratio, lsT + l0 = 0.3 m */
        assert_close(r.muscle.tendon_slack_length_m / r.muscle.optimal_fiber_length_m,
                     LAB_RATIOS[i], 1e-12);
        assert_close(r.muscle.tendon_slack_length_m + r.muscle.optimal_fiber_length_m, 0.3, 1e-15);
        double expect = equilibrium_force_N(&r.muscle, 0.3, passive_on);
        assert_true(expect > 0.5 * base->max_force_N);
        if (getenv("TOW_TEST_VERBOSE"))
            printf("ratio %g passive %d: steady %.9f N, equilibrium %.9f N, rel %.2e\n",
                   LAB_RATIOS[i], passive_on, r.steady_force_N, expect,
                   fabs(r.steady_force_N - expect) / expect);
        assert_close(r.steady_force_N, expect, 1e-7 * expect);
        assert_close(r.rise_reference_N, r.steady_force_N, 0);
        tow_ratio_result_free(&r);
    }
}

/* The default base muscle (alpha0 = 0), passive force on (the experiments'
 * default) and off (the tournament's). */
static void isometric_steady_is_equilibrium(void **state)
{
    (void)state;
    tow_muscle base;
    assert_int_equal(tow_experiment_base_muscle(&base), 0);
    check_isometric_equilibrium(&base, 1);
    check_isometric_equilibrium(&base, 0);
    tow_muscle_free(&base);
}

/* A pennate muscle: the cosine enters both sides of the balance. */
static void isometric_steady_pennate(void **state)
{
    (void)state;
    tow_muscle base;
    fixture_muscle(&base, "pennate", 400, 0.1, 0.2, 20, 4, 0.012, 0.05, TOW_FN_STEP, NULL, NULL, 0);
    check_isometric_equilibrium(&base, 1);
    check_isometric_equilibrium(&base, 0);
    tow_muscle_free(&base);
}

/* Zajac 1989: the more compliant the tendon (larger lsT/l0 at a fixed
 * lsT + l0), the slower the isometric force develops. */
static void rise_times_grow_with_ratio(void **state)
{
    (void)state;
    tow_muscle base;
    assert_int_equal(tow_experiment_base_muscle(&base), 0);
    tow_ratio_options o;
    tow_ratio_options_default(&o);
    double t50_prev = 0, t90_prev = 0;
    for (int i = 0; i < N_LAB_RATIOS; i++) {
        tow_ratio_result r;
        assert_int_equal(tow_ratio_run(&base, LAB_RATIOS[i], &o, &r, NULL), 0);
        assert_true(isfinite(r.t50_s) && isfinite(r.t90_s));
        assert_true(r.t50_s > t50_prev);
        assert_true(r.t90_s > t90_prev);
        assert_true(r.t90_s > r.t50_s);
        /* activation alone (tau_act 15 ms) needs ln 2 tau_act to reach 50 % */
        assert_true(r.t50_s > log(2.0) * 0.015);
        t50_prev = r.t50_s;
        t90_prev = r.t90_s;
        tow_ratio_result_free(&r);
    }
    tow_muscle_free(&base);
}

/* Isokinetic: every sample of the block is at x0 + v t, moving at v. */
static void isokinetic_follows_prescription(void **state)
{
    (void)state;
    tow_muscle base;
    assert_int_equal(tow_experiment_base_muscle(&base), 0);
    tow_ratio_options o;
    tow_ratio_options_default(&o);
    o.motion = TOW_MOTION_SPEED;
    o.start_m = -0.05;
    o.speed_m_s = 0.1;
    const double ratios[] = {0.5, 1.0, 2.0};
    for (int i = 0; i < 3; i++) {
        tow_ratio_result r;
        assert_int_equal(tow_ratio_run(&base, ratios[i], &o, &r, NULL), 0);
        const tow_trajectory *tr = &r.run.trajectory;
        assert_int_equal(tr->count, 1001); /* 1 s at 1 ms, both ends */
        for (int k = 0; k < tr->count; k++) {
            assert_close(tr->rows[k].x_m, -0.05 + 0.1 * tr->rows[k].time_s, 1e-15);
            assert_close(tr->rows[k].x_dot_m_s, 0.1, 0);
        }
        assert_close(tr->rows[tr->count - 1].time_s, 1.0, 0);
        assert_true(isnan(r.steady_force_N));
        assert_close(r.rise_reference_N, r.active_peak_force_N, 0);
        tow_ratio_result_free(&r);
    }
    tow_muscle_free(&base);
}

/* Active and passive apart (issue 14, item 8). The lab's isokinetic run
 * starts with the fiber stretched (1.24 to 1.45 l0): with passive force on
 * it pulls at t = 0 before any activation, and at ratio 2 the whole force
 * is largest at t = 0. The passive part at t = 0 is FP~(l~) cos(alpha) F0,
 * computed here from the SPEC's formula exp(8 (l - 1)) / e^4 (alpha0 = 0);
 * the active part starts at 0 (a = 0) and peaks later, where the fiber
 * passes l0; with passive force off there is no passive part. */
static void isokinetic_active_and_passive(void **state)
{
    (void)state;
    tow_muscle base;
    assert_int_equal(tow_experiment_base_muscle(&base), 0);
    tow_ratio_options o;
    tow_ratio_options_default(&o);
    o.motion = TOW_MOTION_SPEED;
    o.start_m = -0.05;
    o.speed_m_s = 0.1;
    tow_ratio_result on, off;
    assert_int_equal(tow_ratio_run(&base, 2.0, &o, &on, NULL), 0);
    o.passive_on = 0;
    assert_int_equal(tow_ratio_run(&base, 2.0, &o, &off, NULL), 0);
    double l = on.run.trajectory.rows[0].fiber_length_m[1] / on.muscle.optimal_fiber_length_m;
    assert_close(on.passive_start_N, exp(8.0 * (l - 1.0)) / exp(4.0) * 350.0, 1e-9);
    assert_true(on.passive_start_N > 50.0);
    assert_close(on.peak_time_s, 0.0, 0);              /* the whole force: at t = 0 */
    assert_true(on.active_peak_time_s > 0.3);          /* the active part: later */
    assert_true(on.t50_s > 0.0 && on.t90_s > on.t50_s);
    assert_close(off.passive_start_N, 0.0, 0);
    assert_close(off.passive_peak_N, 0.0, 0);
    assert_close(off.active_peak_force_N, off.peak_force_N, 0);
    tow_ratio_result_free(&on);
    tow_ratio_result_free(&off);
    tow_muscle_free(&base);
}

/* Rise-time interpolation on a made-up trajectory: force 0, 100, 300 N at
 * t = 0, 1, 2 s reaches 50 N at 0.5 s, 200 N at 1.5 s, 300 N at 2 s, never 301. */
static void time_to_force_interpolates(void **state)
{
    (void)state;
    tow_sample rows[3];
    memset(rows, 0, sizeof rows);
    const double F[] = {0, 100, 300};
    for (int k = 0; k < 3; k++) {
        rows[k].time_s = k;
        rows[k].tendon_force_N[1] = F[k];
    }
    tow_trajectory tr = {3, 3, rows};
    assert_close(tow_trajectory_time_to_force(&tr, 1, 50.0), 0.5, 1e-15);
    assert_close(tow_trajectory_time_to_force(&tr, 1, 200.0), 1.5, 1e-15);
    assert_close(tow_trajectory_time_to_force(&tr, 1, 300.0), 2.0, 1e-15);
    assert_close(tow_trajectory_time_to_force(&tr, 1, 0.0), 0.0, 0);
    assert_true(isnan(tow_trajectory_time_to_force(&tr, 1, 301.0)));
    assert_true(isnan(tow_trajectory_time_to_force(&tr, 1, NAN)));
}

/* The ratio muscle: geometry from the ratio, full excitation from t = 0,
 * the base untouched (its own excitation kept). */
static void ratio_muscle_is_built_from_base(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.5}, u[] = {0.0, 1.0};
    tow_muscle base, m;
    fixture_muscle(&base, "b", 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 2);
    assert_int_equal(tow_ratio_muscle(&base, 4.0, 0.25, &m, NULL), 0);
    assert_close(m.optimal_fiber_length_m, 0.05, 1e-15);
    assert_close(m.tendon_slack_length_m, 0.2, 1e-15);
    assert_close(m.tendon_slack_norm, 4.0, 1e-12);
    assert_close(tow_muscle_excitation(&m, 0.0), 1.0, 0);
    assert_close(tow_muscle_excitation(&m, 0.3), 1.0, 0);
    assert_close(tow_muscle_excitation(&base, 0.3), 0.0, 0);
    assert_close(base.optimal_fiber_length_m, 0.1, 0);
    tow_muscle_free(&m);
    assert_int_equal(tow_ratio_muscle(&base, 0.0, 0.3, &m, NULL), -1);
    assert_int_equal(tow_ratio_muscle(&base, 1.0, -0.3, &m, NULL), -1);
    tow_muscle_free(&base);
}

/* Coupling: volume F0 l0 kept when F0 or l0 moves, power F0 l0 / tau_c when
 * the speed moves; time constants move alone; bad values refused. */
static void sweep_keeps_coupled_quantities(void **state)
{
    (void)state;
    tow_muscle base, m;
    fixture_house(&base, "h");
    const double volume = 350 * 0.1, power = 350 * 0.1 * 5;

    assert_int_equal(tow_muscle_copy(&m, &base), 0);
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_OPTIMAL_FIBER_LENGTH, 0.14, 1, NULL), 0);
    assert_close(m.optimal_fiber_length_m, 0.14, 0);
    assert_close(m.max_force_N * m.optimal_fiber_length_m, volume, 1e-12);
    assert_close(m.tendon_slack_norm, 0.2 / 0.14, 1e-12); /* derived constants redone */
    tow_muscle_free(&m);

    assert_int_equal(tow_muscle_copy(&m, &base), 0);
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_MAX_FORCE, 500, 1, NULL), 0);
    assert_close(m.max_force_N, 500, 0);
    assert_close(m.optimal_fiber_length_m, 0.07, 1e-15);
    tow_muscle_free(&m);

    assert_int_equal(tow_muscle_copy(&m, &base), 0);
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_VMAX, 8, 1, NULL), 0);
    assert_close(m.timescale_s, 0.125, 1e-15);
    assert_close(m.max_force_N * m.optimal_fiber_length_m / m.timescale_s, power, 1e-9);
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_TIMESCALE, 0.4, 1, NULL), 0);
    assert_close(m.max_force_N * m.optimal_fiber_length_m / m.timescale_s, power, 1e-9);
    tow_muscle_free(&m);

    assert_int_equal(tow_muscle_copy(&m, &base), 0);
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_OPTIMAL_FIBER_LENGTH, 0.14, 0, NULL), 0);
    assert_close(m.max_force_N, 350, 0); /* --coupling none */
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_TAU_ACT, 0.02, 1, NULL), 0);
    assert_close(m.tau_act_s, 0.02, 0);
    assert_close(m.tau_deact_s, 0.05, 0);
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_PENNATION_ANGLE, 30, 1, NULL), 0);
    assert_close(m.pennation_angle_rad, M_PI / 6, 1e-15);
    assert_close(m.thickness_norm, 0.5, 1e-15);
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_PENNATION_ANGLE, 90, 1, NULL), -1);
    assert_int_equal(tow_sweep_apply(&m, TOW_SWEEP_TENDON_SLACK_LENGTH, 0, 1, NULL), -1);
    tow_muscle_free(&m);

    assert_int_equal(tow_sweep_param_from_name("max_contraction_velocity"), TOW_SWEEP_VMAX);
    assert_int_equal(tow_sweep_param_from_name("deactivation_timeconstant"), TOW_SWEEP_TAU_DEACT);
    assert_int_equal(tow_sweep_param_from_name("damping"), -1);
    tow_muscle_free(&base);
}

/* The sweep's matches: the entry against itself at its own value is a tie
 * (equal forces: the block stays put to rounding, far inside the rules'
 * 1e-6 m); more force wins, with
 * the margin on the entry's side (the left, so x(1) < 0); the values run
 * evenly from lo to hi inclusive. */
static void sweep_margins(void **state)
{
    (void)state;
    tow_muscle entry;
    fixture_house(&entry, "h");
    tow_sweep_point pts[5];
    tow_sim_options sim;
    tow_match_sim_options(&sim, 0);
    assert_int_equal(tow_sweep_run(&entry, &entry, &sim, TOW_SWEEP_MAX_FORCE, 350, 550, 5, 0, pts,
                                   NULL), 0);
    for (int i = 0; i < 5; i++)
        assert_close(pts[i].value, 350 + 50 * i, 1e-12);
    assert_true(fabs(pts[0].x_final_m) <= 1e-12);
    for (int i = 1; i < 5; i++) {
        assert_true(pts[i].x_final_m < -1e-3);
        assert_close(pts[i].margin_m, -pts[i].x_final_m, 0);
        assert_true(pts[i].margin_m > pts[i - 1].margin_m); /* stronger pulls further */
    }
    assert_int_equal(tow_sweep_run(&entry, &entry, &sim, TOW_SWEEP_MAX_FORCE, 350, 550, 0, 0, pts,
                                   NULL), -1);
    tow_muscle_free(&entry);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(isometric_steady_is_equilibrium),
        cmocka_unit_test(isometric_steady_pennate),
        cmocka_unit_test(rise_times_grow_with_ratio),
        cmocka_unit_test(isokinetic_follows_prescription),
        cmocka_unit_test(isokinetic_active_and_passive),
        cmocka_unit_test(time_to_force_interpolates),
        cmocka_unit_test(ratio_muscle_is_built_from_base),
        cmocka_unit_test(sweep_keeps_coupled_quantities),
        cmocka_unit_test(sweep_margins),
    };
    return cmocka_run_group_tests_name("experiment", tests, NULL, NULL);
}
