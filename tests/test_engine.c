/* test_engine.c - the muscle physics and the system, against closed-form
 * results, conservation of energy and symmetry (SPEC sections 1-2). */
#include "testutil.h"
#include "engine_fixture.h"
#include "random_entry.h"

#include <stdlib.h>
#include <unistd.h>

static const double ON_T[] = {0.0}, ON_U[] = {1.0};

/* Every test runs under both integrators (see main). */
static tow_solver_kind g_solver = TOW_SOLVER_ERK;

static tow_sim_options opts(tow_motion_kind motion, double duration, int passive)
{
    tow_sim_options o;
    tow_sim_options_default(&o);
    o.solver = g_solver;
    o.track_work = 1;
    if (g_solver == TOW_SOLVER_BDF) { /* the tolerance BDF was validated at (README) */
        o.rtol = 1e-8;
        o.atol_x_m = 1e-10;
    }
    o.motion = motion;
    o.duration_s = duration;
    o.passive_on = passive;
    return o;
}

/* With u = 1 from a = 0, tau = tau_act: a(t) = 1 - exp(-t / tau_act). With
 * u = 0 afterwards, tau = tau_deact: a decays as exp(-(t - t0) / tau_deact).
 * The solver controls the local error per step to rtol; the global error
 * over the run is held to 10 rtol (3e-7 for ERK at its default, 1e-7 BDF). */
static void activation_closed_form(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.4}, u[] = {1.0, 0.0};
    tow_muscle m;
    fixture_muscle(&m, "m", 300, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 2);
    tow_sim_options o = opts(TOW_MOTION_FIXED, 0.8, 0);
    tow_sim_result r;
    assert_int_equal(tow_simulate(NULL, &m, &o, &r, NULL), 0);
    double a_off = NAN, tol = 10.0 * o.rtol;
    for (int k = 0; k < r.trajectory.count; k++) {
        const tow_sample *s = &r.trajectory.rows[k];
        if (s->time_s < 0.4 - 1e-12) {
            assert_close(s->activation[1], 1.0 - exp(-s->time_s / 0.015), tol);
        } else if (s->time_s < 0.4 + 1e-12) {
            a_off = s->activation[1];
            assert_close(a_off, 1.0 - exp(-0.4 / 0.015), tol);
        } else {
            assert_close(s->activation[1], a_off * exp(-(s->time_s - 0.4) / 0.05), tol);
        }
    }
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
}

/* Step points closer than the shortest stop interval to a breakpoint or to
 * the end: u jumps 0 -> 1 at 0.3 s, 1 -> 0.5 at 0.3 s + 5e-11 s and 0.5 -> 0
 * 5e-11 s before the end. A jump that close inside a step fails every error
 * test, so the engine moves it onto the breakpoint (or past the end) by less
 * than 1e-10 s. From a = 0 at 0.3 s with u = 0.5: tau = (tau_act - tau_deact)
 * 0.5 + tau_deact, a(t) = 0.5 (1 - exp(-(t - 0.3) / tau)) to the end; the
 * moved 5e-11 s change a by about 3e-9. */
static void merged_step_points(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.3, 0.3 + 5e-11, 0.6 - 5e-11}, u[] = {0.0, 1.0, 0.5, 0.0};
    tow_muscle m;
    fixture_muscle(&m, "m", 300, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 4);
    tow_sim_options o = opts(TOW_MOTION_FIXED, 0.6, 0);
    tow_sim_result r;
    assert_int_equal(tow_simulate(NULL, &m, &o, &r, NULL), 0);
    const double tau = (0.015 - 0.05) * 0.5 + 0.05;
    int checked = 0;
    for (int k = 0; k < r.trajectory.count; k++) {
        const tow_sample *s = &r.trajectory.rows[k];
        if (s->time_s < 0.3) {
            assert_close(s->activation[1], 0.0, 0);
        } else if (s->time_s > 0.31) {
            assert_close(s->activation[1], 0.5 * (1.0 - exp(-(s->time_s - 0.3) / tau)),
                         10.0 * o.rtol + 1e-8);
            checked++;
        }
    }
    assert_true(checked > 200);
    assert_close(r.trajectory.rows[r.trajectory.count - 1].time_s, 0.6, 0);
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
}

/* g with the damper-only region below v = -1, as SPEC 2.7 defines it. */
static double hill_force(double v, double A, double d)
{
    double g = v < -1.0 ? 0.0 : tow_force_velocity_g(v);
    return A * g + d * v;
}

static void force_velocity_inverse(void **state)
{
    (void)state;
    const double d = 0.1;
    const double As[] = {0.0, 0.05, 0.3, 1.0, 1.3};
    for (size_t i = 0; i < sizeof As / sizeof As[0]; i++)
        for (double F = -1.0; F <= 2.5; F += 0.00731) {
            double v = tow_fiber_velocity_norm(F, As[i], d);
            assert_true(isfinite(v));
            assert_close(hill_force(v, As[i], d), F, 1e-12);
        }
    /* Continuity at F = A (v = 0) and at F = -d (v = -1). */
    for (size_t i = 0; i < sizeof As / sizeof As[0]; i++) {
        double A = As[i], e = 1e-12;
        assert_close(tow_fiber_velocity_norm(A - e, A, d), tow_fiber_velocity_norm(A + e, A, d), 1e-9);
        assert_close(tow_fiber_velocity_norm(A, A, d), 0.0, 1e-15);
        assert_close(tow_fiber_velocity_norm(-d - e, A, d), -1.0, 1e-9);
        assert_close(tow_fiber_velocity_norm(-d + e, A, d), -1.0, 1e-9);
    }
}

/* Initial state: zero activation, tendon exactly at slack (force 0). */
static void initial_state_at_slack(void **state)
{
    (void)state;
    tow_muscle m;
    fixture_muscle(&m, "m", 300, 0.1, 0.2, 20, 5, 0.015, 0.05, TOW_FN_STEP, ON_T, ON_U, 1);
    double l = tow_initial_fiber_length_norm(&m, 0.3, 0);
    double h = sin(20 * M_PI / 180);
    assert_close(l, sqrt(1.0 * 1.0 + h * h), 1e-15); /* (0.3/0.1 - 2)^2 + h^2 */
    assert_close(tow_tendon_force_norm(&m, 0.3, l), 0.0, 1e-15);
    tow_sim_options o = opts(TOW_MOTION_FREE, 0.05, 0);
    tow_sim_result r;
    assert_int_equal(tow_simulate(&m, &m, &o, &r, NULL), 0);
    assert_close(r.trajectory.rows[0].tendon_force_N[0], 0.0, 0);
    assert_close(r.trajectory.rows[0].activation[0], 0.0, 0);
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
}

/* A path shorter than the tendon: the fiber starts at, and never goes below,
 * its floor h / sin(acos 0.1); the pennation cosine stays >= 0.1. */
static void pennation_floor(void **state)
{
    (void)state;
    tow_muscle m;
    fixture_muscle(&m, "m", 300, 0.1, 0.35, 30, 5, 0.015, 0.05, TOW_FN_STEP, ON_T, ON_U, 1);
    double floor_norm = 0.5 / sqrt(1.0 - 0.01);
    assert_close(m.fiber_length_min_norm, floor_norm, 1e-15);
    assert_close(tow_initial_fiber_length_norm(&m, 0.3, 0), floor_norm, 1e-15);
    assert_close(tow_cos_pennation(&m, floor_norm), 0.1, 1e-12);
    assert_close(tow_cos_pennation(&m, 0.2), 0.1, 0);
    tow_sim_options o = opts(TOW_MOTION_FIXED, 0.5, 0);
    tow_sim_result r;
    assert_int_equal(tow_simulate(NULL, &m, &o, &r, NULL), 0);
    for (int k = 0; k < r.trajectory.count; k++)
        assert_true(r.trajectory.rows[k].fiber_length_m[1] >= floor_norm * 0.1 * (1 - 1e-9));
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
}

/* Isometric at full excitation: at steady state v = 0 and a = 1, so
 * FT = fAL(l*) cos(alpha(l*)) with FT the tendon force at l*. Solved here by
 * a scan and bisection on that equation alone. */
static double steady_length(const tow_muscle *m, double mt)
{
    double slack = tow_initial_fiber_length_norm(m, mt, 0);
    double hi = slack, lo = slack;
    /* walk down from slack until the tendon out-pulls the fibers */
    for (;;) {
        lo = hi - 1e-3;
        double g = tow_tendon_force_norm(m, mt, lo) -
                   tow_function_eval(&m->active_curve, lo) * tow_cos_pennation(m, lo);
        if (g > 0)
            break;
        hi = lo;
    }
    for (int i = 0; i < 100; i++) {
        double mid = 0.5 * (lo + hi);
        double g = tow_tendon_force_norm(m, mt, mid) -
                   tow_function_eval(&m->active_curve, mid) * tow_cos_pennation(m, mid);
        if (g > 0) lo = mid; else hi = mid;
    }
    return 0.5 * (lo + hi);
}

static void isometric_steady_force(void **state)
{
    (void)state;
    const double ratios[] = {0.5, 1.0, 2.0, 4.0, 8.0};
    for (int i = 0; i < 5; i++) {
        double l0 = 0.3 / (1 + ratios[i]), lsT = 0.3 - l0;
        tow_muscle m;
        fixture_muscle(&m, "m", 400, l0, lsT, 10, 5, 0.015, 0.05, TOW_FN_STEP, ON_T, ON_U, 1);
        /* long enough for the most compliant tendon to settle (Zajac) */
        tow_sim_options o = opts(TOW_MOTION_FIXED, 6.0, 0);
        o.sample_interval_s = 0;
        tow_sim_result r;
        assert_int_equal(tow_simulate(NULL, &m, &o, &r, NULL), 0);
        double l = steady_length(&m, 0.3);
        double expect = 400 * tow_function_eval(&m.active_curve, l) * tow_cos_pennation(&m, l);
        assert_close(r.final_force_N[1], expect, 2e-6 * expect);
        tow_sim_result_free(&r);
        tow_muscle_free(&m);
    }
}

static void two_muscles(tow_muscle *a, tow_muscle *b)
{
    static const double ta[] = {0.0, 0.5}, ua[] = {0.0, 1.0};
    static const double tb[] = {0.0, 0.15, 0.4, 0.7}, ub[] = {0.2, 0.9, 0.1, 0.8};
    fixture_muscle(a, "a", 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, ta, ua, 2);
    fixture_muscle(b, "b", 280, 0.12, 0.18, 15, 4, 0.012, 0.048, TOW_FN_NATURAL_CUBIC, tb, ub, 4);
}

/* Swapping the muscles negates x(t). */
static void mirror_symmetry(void **state)
{
    (void)state;
    tow_muscle a, b;
    two_muscles(&a, &b);
    tow_sim_options o = opts(TOW_MOTION_FREE, 1.0, 0);
    tow_sim_result ab, ba;
    assert_int_equal(tow_simulate(&a, &b, &o, &ab, NULL), 0);
    assert_int_equal(tow_simulate(&b, &a, &o, &ba, NULL), 0);
    assert_int_equal(ab.trajectory.count, ba.trajectory.count);
    for (int k = 0; k < ab.trajectory.count; k++)
        assert_close(ab.trajectory.rows[k].x_m, -ba.trajectory.rows[k].x_m, 1e-9);
    assert_true(fabs(ab.x_final_m) > 1e-3); /* a real pull, not a trivial zero */
    tow_sim_result_free(&ab); tow_sim_result_free(&ba);
    tow_muscle_free(&a); tow_muscle_free(&b);
}

/* Energy: the tendons' work on the block equals its kinetic energy. */
static void energy_conservation(void **state)
{
    (void)state;
    tow_muscle a, b;
    two_muscles(&a, &b);
    tow_sim_options o = opts(TOW_MOTION_FREE, 1.0, 0);
    tow_sim_result r;
    assert_int_equal(tow_simulate(&a, &b, &o, &r, NULL), 0);
    assert_int_equal(r.support_hits, 0);
    /* relative to the largest kinetic energy of the match: early on both
     * are near zero and only an absolute comparison means anything */
    double ke_max = 0;
    for (int k = 0; k < r.trajectory.count; k++) {
        double v = r.trajectory.rows[k].x_dot_m_s;
        if (0.5 * TOW_BLOCK_MASS_KG * v * v > ke_max)
            ke_max = 0.5 * TOW_BLOCK_MASS_KG * v * v;
    }
    assert_true(ke_max > 1e-3);
    for (int k = 0; k < r.trajectory.count; k++) {
        const tow_sample *s = &r.trajectory.rows[k];
        double ke = 0.5 * TOW_BLOCK_MASS_KG * s->x_dot_m_s * s->x_dot_m_s;
        assert_close(s->work_J[0] + s->work_J[1], ke, 1e-6 * ke_max);
    }
    tow_sim_result_free(&r);
    tow_muscle_free(&a); tow_muscle_free(&b);
}

/* Step times are rows; the activation derivative jumps there. */
static void step_times_are_rows(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.2505}, u[] = {0.0, 1.0};
    tow_muscle m;
    fixture_muscle(&m, "m", 300, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 2);
    tow_sim_options o = opts(TOW_MOTION_FREE, 0.5, 0);
    tow_sim_result r;
    assert_int_equal(tow_simulate(&m, NULL, &o, &r, NULL), 0);
    char path[4096];
    tow_test_tmp_path(path, sizeof path, "tow_test_XXXXXX.mot");
    int fd = mkstemps(path, 4);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(tow_mot_write(path, "step", &r.trajectory, m.name, NULL, NULL), 0);
    tow_mot_table tab;
    assert_int_equal(tow_mot_read(path, &tab, NULL), 0);
    remove(path);
    int ct = tow_mot_column(&tab, "time"), cad = tow_mot_column(&tab, "m_activation_dot");
    assert_true(ct == 0 && cad >= 0);
    assert_int_equal(tab.column_count, 8);
    int found = 0;
    for (int k = 1; k < tab.row_count; k++) {
        double tk = tab.values[k * tab.column_count + ct];
        if (fabs(tk - 0.2505) < 1e-12) {
            found = 1;
            assert_close(tab.values[(k - 1) * tab.column_count + cad], 0.0, 1e-12);
            assert_close(tab.values[k * tab.column_count + cad], 1.0 / 0.015, 1e-6);
        }
    }
    assert_true(found);
    tow_mot_free(&tab);
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
}

/* Driven into the left support with no opponent: the block stops there
 * (x = -0.3 m exactly, zero speed) and rests for the rest of the match. */
static void support_stops_the_block(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.3}, u[] = {1.0, 0.0};
    tow_muscle m;
    fixture_muscle(&m, "pusher", 8000, 0.2, 0.1, 0, 10, 0.01, 0.04, TOW_FN_STEP, t, u, 2);
    tow_sim_options o = opts(TOW_MOTION_FREE, 1.0, 0);
    tow_sim_result r;
    assert_int_equal(tow_simulate(&m, NULL, &o, &r, NULL), 0);
    assert_int_equal(r.support_hits, 1);
    int resting = 0;
    for (int k = 0; k < r.trajectory.count; k++) {
        const tow_sample *s = &r.trajectory.rows[k];
        assert_true(s->x_m >= -TOW_SUPPORT_GAP_M);
        if (s->x_m == -TOW_SUPPORT_GAP_M) {
            resting++;
            assert_true(s->x_dot_m_s == 0.0);
        } else {
            assert_int_equal(resting, 0); /* once there it stays */
        }
    }
    assert_true(resting > 100);
    assert_true(r.x_final_m == -TOW_SUPPORT_GAP_M);
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
}

/* Driven into the support against an opponent whose stretched tendon pulls
 * back: the impact stops the block (no bounce: it leaves from rest, its speed
 * growing only as the net force accelerates it) and it moves away. */
static void support_release(void **state)
{
    (void)state;
    static const double t1[] = {0.0, 0.3}, u1[] = {1.0, 0.0};
    static const double t2[] = {0.0, 0.6}, u2[] = {0.0, 1.0};
    tow_muscle a, b;
    fixture_muscle(&a, "pusher", 8000, 0.2, 0.1, 0, 10, 0.01, 0.04, TOW_FN_STEP, t1, u1, 2);
    fixture_muscle(&b, "puller", 1000, 0.15, 0.45, 0, 5, 0.01, 0.04, TOW_FN_STEP, t2, u2, 2);
    tow_sim_options o = opts(TOW_MOTION_FREE, 1.0, 0);
    tow_sim_result r;
    assert_int_equal(tow_simulate(&a, &b, &o, &r, NULL), 0);
    assert_int_equal(r.support_hits, 1);
    double x_min = 0;
    int k_min = 0;
    for (int k = 0; k < r.trajectory.count; k++)
        if (r.trajectory.rows[k].x_m < x_min) {
            x_min = r.trajectory.rows[k].x_m;
            k_min = k;
        }
    assert_true(x_min >= -TOW_SUPPORT_GAP_M && x_min > -TOW_SUPPORT_GAP_M - 1e-12);
    /* right after the impact the block moves right, slowly: |v| <= F2 dt / m */
    const tow_sample *after = &r.trajectory.rows[k_min + 1];
    assert_true(after->x_dot_m_s >= 0.0);
    assert_true(after->x_dot_m_s <= 0.002 * 200.0 / TOW_BLOCK_MASS_KG);
    assert_true(r.x_final_m > -0.2);
    tow_sim_result_free(&r);
    tow_muscle_free(&a); tow_muscle_free(&b);
}

/* A fiber resting at its floor on a slack tendon, with no excitation, must
 * lift off when the moving block pulls the tendon taut: the fiber then
 * lengthens with the path (its damper gives way), ending near path - lsT. */
static void slack_fiber_lifts_off_floor(void **state)
{
    (void)state;
    tow_muscle m;
    fixture_muscle(&m, "m", 300, 0.1, 0.35, 0, 5, 0.015, 0.05, TOW_FN_STEP, NULL, NULL, 0);
    tow_sim_options o = opts(TOW_MOTION_SPEED, 1.0, 0);
    o.speed_m_s = -0.2; /* muscle 2's path grows from 0.3 m to 0.5 m */
    tow_sim_result r;
    assert_int_equal(tow_simulate(NULL, &m, &o, &r, NULL), 0);
    const tow_sample *end = &r.trajectory.rows[r.trajectory.count - 1];
    assert_close(r.trajectory.rows[0].fiber_length_m[1], 0.01 * 0.1, 1e-15);
    assert_true(end->fiber_length_m[1] > 0.12 && end->fiber_length_m[1] < 0.15);
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
}

/* A workspace reused across runs gives bit-for-bit the result of a fresh
 * one: nothing of one match (step-size history, counters) leaks into the
 * next, which is what makes tournament results independent of --jobs. */
static void workspace_reuse_is_exact(void **state)
{
    (void)state;
    tow_muscle a, b;
    two_muscles(&a, &b);
    static const double t[] = {0.0, 0.1}, u[] = {1.0, 0.3};
    tow_muscle c;
    fixture_muscle(&c, "c", 500, 0.07, 0.23, 5, 5, 0.01, 0.04, TOW_FN_STEP, t, u, 2);
    tow_sim_options o = opts(TOW_MOTION_FREE, 1.0, 0);
    o.sample_interval_s = 0;
    tow_sim_workspace *ws = tow_sim_workspace_create();
    assert_non_null(ws);
    tow_sim_result warm, fresh;
    assert_int_equal(tow_simulate_in(ws, &c, &a, &o, &warm, NULL), 0); /* history */
    assert_int_equal(tow_simulate_in(ws, &a, &b, &o, &warm, NULL), 0);
    assert_int_equal(tow_simulate(&a, &b, &o, &fresh, NULL), 0);
    assert_true(warm.x_final_m == fresh.x_final_m);
    assert_int_equal(warm.steps, fresh.steps);
    assert_int_equal(warm.rhs_evals, fresh.rhs_evals);
    tow_sim_workspace_free(ws);
    tow_muscle_free(&a); tow_muscle_free(&b); tow_muscle_free(&c);
}

/* The peak tendon force is reported without a trajectory too (the league
 * plays without one): it matches the largest force of a finely sampled run
 * to 1 %, and is never below the forces at those samples by more than that. */
static void peak_force_without_samples(void **state)
{
    (void)state;
    tow_muscle a, b;
    two_muscles(&a, &b);
    tow_sim_options o = opts(TOW_MOTION_FREE, 1.0, 0);
    o.sample_interval_s = 0.0002;
    tow_sim_result fine, none;
    assert_int_equal(tow_simulate(&a, &b, &o, &fine, NULL), 0);
    o.sample_interval_s = 0;
    assert_int_equal(tow_simulate(&a, &b, &o, &none, NULL), 0);
    for (int i = 0; i < 2; i++) {
        double sampled = 0;
        for (int k = 0; k < fine.trajectory.count; k++)
            if (fine.trajectory.rows[k].tendon_force_N[i] > sampled)
                sampled = fine.trajectory.rows[k].tendon_force_N[i];
        assert_true(sampled > 1.0);
        assert_close(none.peak_force_N[i], sampled, 0.01 * sampled);
    }
    tow_sim_result_free(&fine);
    tow_muscle_free(&a); tow_muscle_free(&b);
}

/* Regression: a fiber settling just above its floor, at a loose tolerance,
 * crossed l~min again and again; each crossing restarted the solver a few
 * ulps later and the match never ended (pair 49 of seed 4242 under BDF at
 * rtol 1e-5). An event that changes nothing must not restart the solver. */
static void floor_crossings_do_not_chatter(void **state)
{
    (void)state;
    rnd_state r = {4242};
    tow_muscle m[100];
    for (int i = 0; i < 100; i++)
        random_legal_muscle(&m[i], "m", &r);
    tow_sim_options o = opts(TOW_MOTION_FREE, 1.0, 0);
    o.rtol = 1e-5;
    o.atol_x_m = 1e-7;
    o.sample_interval_s = 0;
    tow_sim_result res;
    assert_int_equal(tow_simulate(&m[98], &m[99], &o, &res, NULL), 0);
    assert_true(res.restarts < 100);
    /* and the run that no longer chatters is still right: within the a
     * priori bound of its tolerance and steps of the tightest run */
    double got = res.x_final_m, bound = 15.0 * o.rtol * (res.steps > 300 ? res.steps : 300);
    tow_sim_result_free(&res);
    o.rtol = 1e-12;
    o.atol_x_m = 1e-14;
    o.max_steps = 1000000;
    assert_int_equal(tow_simulate(&m[98], &m[99], &o, &res, NULL), 0);
    assert_true(fabs(got - res.x_final_m) <= bound);
    assert_true(res.restarts < 100);
    tow_sim_result_free(&res);
    for (int i = 0; i < 100; i++)
        tow_muscle_free(&m[i]);
}

/* Regression from the 100,000-pair sweep (pair seed 1027606): a fiber
 * released from its floor hovered exactly on it, its root function stayed
 * at zero and ARKODE stopped with "root found at and very near t". */
static void fiber_hovering_on_its_floor(void **state)
{
    (void)state;
    rnd_state r = {1027606ull};
    tow_muscle a, b;
    random_legal_muscle(&a, "a", &r);
    random_legal_muscle(&b, "b", &r);
    tow_sim_options o = opts(TOW_MOTION_FREE, 1.0, 0);
    o.sample_interval_s = 0;
    tow_sim_result res;
    assert_int_equal(tow_simulate(&a, &b, &o, &res, NULL), 0);
    assert_true(res.ok && isfinite(res.x_final_m));
    /* the same x(1) as the tightest run, within the default run's a priori
     * bound (1.35e-4 m up to 300 steps): the hovering fiber was handled,
     * not skipped */
    double got = res.x_final_m, bound = 15.0 * o.rtol * (res.steps > 300 ? res.steps : 300);
    tow_sim_result_free(&res);
    o.rtol = 1e-12;
    o.atol_x_m = 1e-14;
    o.max_steps = 1000000;
    assert_int_equal(tow_simulate(&a, &b, &o, &res, NULL), 0);
    assert_true(fabs(got - res.x_final_m) <= bound);
    tow_sim_result_free(&res);
    tow_muscle_free(&a);
    tow_muscle_free(&b);
}

/* Isokinetic: the block follows x0 + v t exactly. */
static void isokinetic_prescription(void **state)
{
    (void)state;
    tow_muscle m;
    fixture_muscle(&m, "m", 300, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, ON_T, ON_U, 1);
    tow_sim_options o = opts(TOW_MOTION_SPEED, 1.0, 1);
    o.start_m = -0.05;
    o.speed_m_s = 0.1;
    tow_sim_result r;
    assert_int_equal(tow_simulate(NULL, &m, &o, &r, NULL), 0);
    for (int k = 0; k < r.trajectory.count; k++) {
        const tow_sample *s = &r.trajectory.rows[k];
        assert_close(s->x_m, -0.05 + 0.1 * s->time_s, 1e-15);
        assert_close(s->x_dot_m_s, 0.1, 0);
    }
    assert_close(r.x_final_m, 0.05, 1e-15);
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(activation_closed_form),
        cmocka_unit_test(merged_step_points),
        cmocka_unit_test(force_velocity_inverse),
        cmocka_unit_test(initial_state_at_slack),
        cmocka_unit_test(pennation_floor),
        cmocka_unit_test(isometric_steady_force),
        cmocka_unit_test(mirror_symmetry),
        cmocka_unit_test(energy_conservation),
        cmocka_unit_test(step_times_are_rows),
        cmocka_unit_test(support_stops_the_block),
        cmocka_unit_test(support_release),
        cmocka_unit_test(slack_fiber_lifts_off_floor),
        cmocka_unit_test(isokinetic_prescription),
        cmocka_unit_test(workspace_reuse_is_exact),
        cmocka_unit_test(floor_crossings_do_not_chatter),
        cmocka_unit_test(peak_force_without_samples),
        cmocka_unit_test(fiber_hovering_on_its_floor),
    };
    g_solver = TOW_SOLVER_ERK;
    int failed = cmocka_run_group_tests_name("engine (ARKODE ERK)", tests, NULL, NULL);
    g_solver = TOW_SOLVER_BDF;
    failed += cmocka_run_group_tests_name("engine (CVODE BDF)", tests, NULL, NULL);
    return failed;
}
