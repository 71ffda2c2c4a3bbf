/* test_activation.c - activation in closed form (issue 16) against the
 * activation law integrated: while a step excitation holds u constant, both
 * laws of SPEC 2.2 are linear in a on one branch, and tow_activation_after
 * must agree with the integrated tow_activation_dot to 1e-10 for every
 * interval length, rising and falling, at the branch's edge (u = a), with
 * u clamped at 0 and 1, for model 7 and model 4. */
#include "engine_fixture.h"
#include "testutil.h"
#include "tow.h"

/* a after dt under a' = tow_activation_dot(u, a), by classic RK4 with
 * 20,000 steps: its error, about (k h)^4 / 120 per unit, is far below 1e-14. */
static double integrated(const tow_muscle *m, double u, double a, double dt)
{
    const int steps = 20000;
    double h = dt / steps;
    for (int i = 0; i < steps; i++) {
        double k1 = tow_activation_dot(m, u, a);
        double k2 = tow_activation_dot(m, u, a + 0.5 * h * k1);
        double k3 = tow_activation_dot(m, u, a + 0.5 * h * k2);
        double k4 = tow_activation_dot(m, u, a + h * k3);
        a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return a;
}

static void check_muscle(const tow_muscle *m)
{
    const double us[] = {0.0, 0.05, 0.3, 0.5, 0.999, 1.0};
    const double a0s[] = {0.0, 1e-9, 0.05, 0.3, 0.7, 1.0};
    const double dts[] = {0.0, 1e-6, 1e-3, 0.013, 0.1, 0.7};
    for (size_t i = 0; i < sizeof us / sizeof us[0]; i++)
        for (size_t j = 0; j < sizeof a0s / sizeof a0s[0]; j++) {
            double u = us[i], a0 = a0s[j];
            double k = tow_activation_rate(m, u, a0);
            assert_true(k > 0.0 && isfinite(k));
            for (size_t q = 0; q < sizeof dts / sizeof dts[0]; q++) {
                double dt = dts[q];
                double closed = tow_activation_after(u, a0, k, dt);
                assert_close(closed, integrated(m, u, a0, dt), 1e-10);
                /* it approaches u and stays on its side of it */
                assert_true(a0 <= u ? closed >= a0 && closed <= u : closed <= a0 && closed >= u);
            }
            /* no time, no change: exactly a0 */
            assert_true(tow_activation_after(u, a0, k, 0.0) == a0);
        }
}

static void model7_closed_form(void **state)
{
    (void)state;
    tow_muscle m;
    fixture_muscle(&m, "m7", 300, 0.1, 0.2, 10, 5, 0.012, 0.048, TOW_FN_STEP, NULL, NULL, 0);
    check_muscle(&m);
    /* rising: the lab's time constant (tau_act - tau_deact) u + tau_deact */
    assert_close(tow_activation_rate(&m, 0.5, 0.1), 1.0 / ((0.012 - 0.048) * 0.5 + 0.048), 1e-12);
    /* falling, and at the edge u = a: tau_deact */
    assert_close(tow_activation_rate(&m, 0.1, 0.5), 1.0 / 0.048, 1e-12);
    assert_close(tow_activation_rate(&m, 0.3, 0.3), 1.0 / 0.048, 1e-12);
    tow_muscle_free(&m);
}

/* A pipeline model 4 muscle: activation1 7.667, activation2 1.459, tau_c 0.1 s. */
static void model4_muscle(tow_muscle *m)
{
    fixture_muscle(m, "m4", 300, 0.1, 0.2, 0, 10, 0.015, 0.05, TOW_FN_STEP, NULL, NULL, 0);
    m->model_number = 4;
    m->activation = TOW_ACTIVATION_MODEL4;
    m->activation1 = 7.667;
    m->activation2 = 1.459;
    tow_muscle_update_derived(m);
}

static void model4_closed_form(void **state)
{
    (void)state;
    tow_muscle m;
    model4_muscle(&m);
    check_muscle(&m);
    /* model 4 counts u = a as rising: (c1 u + c2) / tau_c */
    assert_close(tow_activation_rate(&m, 0.3, 0.3), (7.667 * 0.3 + 1.459) * 10.0, 1e-9);
    assert_close(tow_activation_rate(&m, 0.2, 0.3), 1.459 * 10.0, 1e-12);
    tow_muscle_free(&m);
}

/* u - a after dt under a' = tow_activation_dot(u0 + s t, a) from a0, by
 * classic RK4 with 20,000 steps (the ramp is smooth on each branch, and
 * the steps end before the crossing or just past it). */
static double ramp_gap(const tow_muscle *m, double u0, double s, double a, double dt)
{
    const int steps = 20000;
    double h = dt / steps, t = 0.0;
    for (int i = 0; i < steps; i++, t += h) {
        double k1 = tow_activation_dot(m, u0 + s * t, a);
        double k2 = tow_activation_dot(m, u0 + s * (t + 0.5 * h), a + 0.5 * h * k1);
        double k3 = tow_activation_dot(m, u0 + s * (t + 0.5 * h), a + 0.5 * h * k2);
        double k4 = tow_activation_dot(m, u0 + s * (t + h), a + h * k3);
        a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return u0 + s * dt - a;
}

/* A ramp meets the activation where the integrated u - a is zero: at the
 * predicted time the gap is gone (to 1e-11 of the unit activation), and
 * 1 % earlier it still has its starting sign. Rising (u from below) and
 * falling (u from above), slow and fast ramps (the 1000-point toggle's
 * 1000 per second), at the rules' extreme time constants. */
static void check_ramps(const tow_muscle *m, int rising_has_closed_form)
{
    const double slopes[] = {1000.0, 40.0, 2.0, -2.0, -40.0, -1000.0};
    const double gaps[] = {1e-6, 0.01, 0.3, 0.9};
    for (size_t i = 0; i < sizeof slopes / sizeof slopes[0]; i++)
        for (size_t j = 0; j < sizeof gaps / sizeof gaps[0]; j++) {
            double s = slopes[i], g = gaps[j];
            /* u starts g away from a, on the side it moves away from */
            double u0 = s > 0.0 ? 0.05 : 0.95, a0 = s > 0.0 ? u0 + g : u0 - g;
            if (a0 > 1.0 || a0 < 0.0)
                continue;
            double t = tow_activation_meets_ramp(m, u0, s, a0);
            if (!rising_has_closed_form && u0 > a0) {
                assert_true(isnan(t));
                continue;
            }
            assert_true(t > 0.0 && isfinite(t));
            assert_true(fabs(ramp_gap(m, u0, s, a0, t)) < 1e-11);
            double before = ramp_gap(m, u0, s, a0, 0.99 * t);
            assert_true(s > 0.0 ? before < 0.0 : before > 0.0);
            /* moving apart, or level: they never meet */
            assert_true(isinf(tow_activation_meets_ramp(m, a0, s, u0)));
            assert_true(isinf(tow_activation_meets_ramp(m, u0, 0.0, a0)));
            assert_true(isinf(tow_activation_meets_ramp(m, a0, s, a0)));
        }
}

static void ramp_meets_activation(void **state)
{
    (void)state;
    tow_muscle m7, m4;
    fixture_muscle(&m7, "m7", 300, 0.1, 0.2, 10, 5, 0.010, 0.050, TOW_FN_STEP, NULL, NULL, 0);
    check_ramps(&m7, 1);
    m7.tau_act_s = 0.020; /* the other corner of the rules, and equal constants */
    m7.tau_deact_s = 0.050;
    tow_muscle_update_derived(&m7);
    check_ramps(&m7, 1);
    m7.tau_act_s = m7.tau_deact_s = 0.030;
    tow_muscle_update_derived(&m7);
    check_ramps(&m7, 1);
    model4_muscle(&m4);
    check_ramps(&m4, 0);
    tow_muscle_free(&m7);
    tow_muscle_free(&m4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(model7_closed_form),
        cmocka_unit_test(model4_closed_form),
        cmocka_unit_test(ramp_meets_activation),
    };
    return cmocka_run_group_tests_name("activation", tests, NULL, NULL);
}
