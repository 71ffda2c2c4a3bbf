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

static void model4_closed_form(void **state)
{
    (void)state;
    tow_muscle m;
    fixture_muscle(&m, "m4", 300, 0.1, 0.2, 0, 10, 0.015, 0.05, TOW_FN_STEP, NULL, NULL, 0);
    m.model_number = 4;
    m.activation = TOW_ACTIVATION_MODEL4;
    m.activation1 = 7.667;
    m.activation2 = 1.459;
    tow_muscle_update_derived(&m);
    check_muscle(&m);
    /* model 4 counts u = a as rising: (c1 u + c2) / tau_c */
    assert_close(tow_activation_rate(&m, 0.3, 0.3), (7.667 * 0.3 + 1.459) * 10.0, 1e-9);
    assert_close(tow_activation_rate(&m, 0.2, 0.3), 1.459 * 10.0, 1e-12);
    tow_muscle_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(model7_closed_form),
        cmocka_unit_test(model4_closed_form),
    };
    return cmocka_run_group_tests_name("activation", tests, NULL, NULL);
}
