/* test_curves.c - the model's curves against SPEC sections 2 and 5 written
 * out (issue 29, item 2): the force-velocity curve g(v) and its inverse, the
 * active force-length curve, the tendon force-strain curve, both activation
 * laws and the stress sigma0. Every expected number here is typed from SPEC
 * (by hand, or by python3 from SPEC's formulas: the Forsythe-Malcolm-Moler
 * SPLINE and SEVAL routines over SPEC's points, in exact rational
 * arithmetic), never taken from the engine, so a constant planted wrong in
 * the engine (kv, fmax, s, a curve point, a time constant, sigma0) fails
 * here, not only in the x(1) snapshot windows of test_match.c and
 * test_contact.c, which stay as regression guards. */
#include "testutil.h"
#include "tow.h"
#include "tow_rules.h"

#include <stdlib.h>
#include <string.h>

#define RULES_PATH TOW_SOURCE_ROOT "/constraints/rules.txt"

/* |got - want| <= rtol |want| + atol */
#define assert_rel(got, want, rtol) assert_close((got), (want), (rtol) * fabs(want) + 1e-300)

/* ---- SPEC 2.7: g(v) = (1 + v)/(1 - v/kv) for v <= 0, (fmax v + s)/(v + s)
 * for v > 0, kv = 0.15, fmax = 1.4, s = 0.13 kv/(kv + 1) = 0.0195/1.15 = 39/2300. */

static void force_velocity_points(void **state)
{
    (void)state;
    /* v = -1: (1 - 1)/(1 + 1/0.15) = 0: no force at the maximum shortening speed. */
    assert_close(tow_force_velocity_g(-1.0), 0.0, 1e-15);
    /* v = -0.5: 0.5/(1 + 0.5/0.15) = 0.5 * 0.15/0.65 = 0.075/0.65 = 3/26. */
    assert_rel(tow_force_velocity_g(-0.5), 3.0 / 26.0, 1e-14);
    /* v = -0.25: 0.75/(1 + 0.25/0.15) = 0.75 * 0.15/0.4 = 9/32. */
    assert_rel(tow_force_velocity_g(-0.25), 9.0 / 32.0, 1e-14);
    /* v = 0: isometric, g = 1 on both branches. */
    assert_rel(tow_force_velocity_g(0.0), 1.0, 1e-15);
    assert_rel(tow_force_velocity_g(1e-300), 1.0, 1e-15);
    /* v = +0.5: (0.7 + 39/2300)/(0.5 + 39/2300) = (1610 + 39)/(1150 + 39) = 1649/1189. */
    assert_rel(tow_force_velocity_g(0.5), 1649.0 / 1189.0, 1e-14);
    /* v = +1: (1.4 + 39/2300)/(1 + 39/2300) = (3220 + 39)/(2300 + 39) = 3259/2339. */
    assert_rel(tow_force_velocity_g(1.0), 3259.0 / 2339.0, 1e-14);
    /* v = 10: (14 + 39/2300)/(10 + 39/2300) = (32200 + 39)/(23000 + 39) = 32239/23039. */
    assert_rel(tow_force_velocity_g(10.0), 32239.0 / 23039.0, 1e-14);
}

static void force_velocity_plateau(void **state)
{
    (void)state;
    /* g(v) = fmax - (fmax - 1) s/(v + s) -> 1.4 as v grows: the eccentric plateau.
     * At v = 1e6: 1.4 - 0.4 * (39/2300)/(1e6 + 39/2300) = 1.4 - 6.7826e-9. */
    assert_close(tow_force_velocity_g(1e6), 1.4 - 0.4 * (39.0 / 2300.0) / (1e6 + 39.0 / 2300.0),
                 1e-14);
    assert_close(tow_force_velocity_g(1e12), 1.4, 1e-12);
    /* Increasing on the way there, and never beyond fmax. */
    double prev = tow_force_velocity_g(0.0);
    for (double v = 0.01; v < 1e4; v *= 1.5) {
        double g = tow_force_velocity_g(v);
        assert_true(g > prev);
        assert_true(g < 1.4);
        prev = g;
    }
}

/* Second-order one-sided difference quotients at v = 0, step h. */
static double slope_right(double h)
{
    return (-3.0 * tow_force_velocity_g(0.0) + 4.0 * tow_force_velocity_g(h) -
            tow_force_velocity_g(2.0 * h)) / (2.0 * h);
}

static double slope_left(double h)
{
    return (3.0 * tow_force_velocity_g(0.0) - 4.0 * tow_force_velocity_g(-h) +
            tow_force_velocity_g(-2.0 * h)) / (2.0 * h);
}

static void force_velocity_slopes(void **state)
{
    (void)state;
    /* d/dv (1 + v)/(1 - v/kv) at 0 = 1 + 1/kv = 1 + 1/0.15 = 23/3. */
    assert_rel(slope_left(1e-6), 23.0 / 3.0, 1e-6);
    /* d/dv (fmax v + s)/(v + s) = s (fmax - 1)/(v + s)^2; at 0: (fmax - 1)/s
     * = 0.4 * 2300/39 = 920/39 = 23.59. (The curve is continuous at 0 but its
     * slope is not: 7.67 shortening, 23.6 lengthening.) */
    assert_rel(slope_right(1e-6), 920.0 / 39.0, 1e-6);
}

/* SPEC 2.7: v~ solves F = A g(v~) + d v~. F typed from the g values above. */
static void fiber_velocity_inverse(void **state)
{
    (void)state;
    const double d = 0.1;
    /* A = 1, v = -0.5: F = 3/26 - 0.05. */
    assert_close(tow_fiber_velocity_norm(3.0 / 26.0 - 0.05, 1.0, d), -0.5, 1e-12);
    /* A = 0.5, v = -0.25: F = 0.5 * 9/32 - 0.025. */
    assert_close(tow_fiber_velocity_norm(0.5 * 9.0 / 32.0 - 0.025, 0.5, d), -0.25, 1e-12);
    /* A = 1, v = +0.5: F = 1649/1189 + 0.05. */
    assert_close(tow_fiber_velocity_norm(1649.0 / 1189.0 + 0.05, 1.0, d), 0.5, 1e-12);
    /* A = 0.5, v = +1: F = 0.5 * 3259/2339 + 0.1. */
    assert_close(tow_fiber_velocity_norm(0.5 * 3259.0 / 2339.0 + 0.1, 0.5, d), 1.0, 1e-12);
    /* F = A: isometric, v = 0. */
    assert_close(tow_fiber_velocity_norm(0.7, 0.7, d), 0.0, 1e-14);
    /* F = -d at any A: v = -1 (g(-1) = 0), the edge of the middle branch. */
    assert_close(tow_fiber_velocity_norm(-0.1, 1.0, d), -1.0, 1e-12);
    /* F < -d: the damper alone, v = F/d = -3. */
    assert_close(tow_fiber_velocity_norm(-0.3, 1.0, d), -3.0, 1e-12);
    /* a = 0 (A = 0): v = F/d on both sides. */
    assert_close(tow_fiber_velocity_norm(0.05, 0.0, d), 0.5, 1e-12);
    assert_close(tow_fiber_velocity_norm(-0.05, 0.0, d), -0.5, 1e-12);
}

/* ---- A model-7 muscle from a file, as the tournament builds one: default
 * curves, damping 0.1. alpha0 = 30 deg, l0 = 0.1 m, lsT = 0.2 m (l~sT = 2). */
static const char *MUSCLE7 =
    "begindynamicparameters\ntimescale activation_timeconstant deactivation_timeconstant\n"
    "damping\nenddynamicparameters\n"
    "beginmuscle m\nmax_force 300\noptimal_fiber_length 0.1\ntendon_slack_length 0.2\n"
    "pennation_angle 30\ntimescale 0.2\nactivation_timeconstant 0.015\n"
    "deactivation_timeconstant 0.05\nmuscle_model 7\n"
    "beginexcitation time\n(0,0) (0.5,1)\nendexcitation\nendmuscle\n";

static const char *MUSCLE4 =
    "begindynamicparameters\ntimescale damping activation1 activation2\nenddynamicparameters\n"
    "beginmuscle m4\nmuscle_model 4\nmax_force 300\noptimal_fiber_length 0.1\n"
    "tendon_slack_length 0.2\npennation_angle 0\ntimescale 0.1\nactivation1 7.667\n"
    "activation2 1.459\nendmuscle\n";

static void build(const char *text, tow_muscle *m)
{
    tow_diag_list d;
    memset(&d, 0, sizeof d);
    tow_msl_file f;
    int rc = tow_msl_parse("curves.msl", text, (long)strlen(text), NULL, &f, &d);
    if (rc == 0)
        rc = f.muscle_count >= 1 ? tow_model_build(&f.muscles[0], m, &d) : -1;
    tow_msl_free(&f);
    if (rc != 0)
        tow_diag_print(&d, stderr);
    tow_diag_free(&d);
    assert_int_equal(rc, 0);
}

/* SPEC 2 default curves: (x, y) and the FMM slope b at each point, from
 * SPLINE over SPEC's points (end conditions: third derivatives of the cubics
 * through the first and last four points; no spacing below 1e-5). */
typedef struct { double x, y, slope; } knot;

static const knot ACTIVE[] = {
    {0.0, 0.0, -0.0015195953337018011},      {0.401, 0.0, 0.0015195953337018011},
    {0.402, 0.0, -0.0030429801819514867},    {0.4035, 0.0, 0.012935507909204733},
    {0.52725, 0.226667, 3.5857736199313832}, {0.62875, 0.636667, 3.5609274018540829},
    {0.71875, 0.856667, 1.4622552386016263}, {0.86125, 0.95, 0.38289592189163896},
    {1.045, 0.993333, -0.39762874387138197}, {1.2175, 0.77, -2.0375171478827179},
    {1.43875, 0.246667, -2.2660489674679996}, {1.61875, 0.0, -0.0072971820200651355},
    {1.62, 0.0, 0.0018827436570848775},      {1.621, 0.0, -0.00094013154945344994},
    {2.0, 0.0, 0.00094013154945344994},
};

static const knot TENDON[] = {
    {-1.0, 0.0, -0.48936980160228022},     {-0.002, 0.0, 0.48936980160228022},
    {-0.001, 0.0, -0.97922995370716792},   {0.0, 0.0, 3.4275500132263916},
    {0.00131, 0.0108, 10.180334605731376}, {0.00281, 0.0257, 10.520939799367518},
    {0.00431, 0.0435, 13.135906196798551}, {0.00581, 0.0652, 15.935435413438276},
    {0.00731, 0.0915, 19.12235214944835},  {0.00881, 0.123, 23.175155988768328},
    {0.0103, 0.161, 27.703575437085529},   {0.0118, 0.208, 36.506701727662403},
    {0.0123, 0.227, 38.74760358053841},    {9.2, 345.0, 0.0046868311083968286},
    {9.201, 345.0, -0.0013390604243847398}, {9.202, 345.0, 0.0006694105891421301},
    {12.0, 345.0, -0.0006694105891421301},
};

/* Between points: SEVAL of the same spline. */
static const knot ACTIVE_BETWEEN[] = {
    /* the optimum l~ = 1 is 1.0001979: the spline overshoots 1 a little
     * between 0.86125 and 1.045, still rising there */
    {1.0, 1.0001979005855892, 0.063351134367600301},
    {0.8, 0.92741887079866769, 0.4533274647467197},
    {1.3, 0.58357981177334883, -2.4223720952725647},
};

static const knot TENDON_BETWEEN[] = {
    {0.005, 0.052962504582298987, 14.320845868504341},
    {0.05, 1.6931877829276931, 39.033630500216127},
};

/* The spline has value y and FMM's slope at each x. */
static void check_points(const tow_function *f, const knot *k, int n)
{
    for (int i = 0; i < n; i++) {
        assert_close(tow_function_eval(f, k[i].x), k[i].y, 1e-12 * (1.0 + fabs(k[i].y)));
        assert_close(tow_function_slope(f, k[i].x), k[i].slope, 1e-9 * (1.0 + fabs(k[i].slope)));
    }
}

#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

static void active_force_length(void **state)
{
    (void)state;
    tow_muscle m;
    build(MUSCLE7, &m);
    const tow_function *f = &m.active_curve;
    /* The spline passes through every point SPEC lists, with FMM's slopes. */
    assert_int_equal(f->n, COUNT(ACTIVE));
    check_points(f, ACTIVE, COUNT(ACTIVE));
    check_points(f, ACTIVE_BETWEEN, COUNT(ACTIVE_BETWEEN));
    /* Outside the data: linear with the end slope. l~ = 2.5: 0 + 0.5 * 0.00094013. */
    assert_close(tow_function_eval(f, 2.5), 0.5 * 0.00094013154945344994, 1e-14);
    assert_close(tow_function_eval(f, -0.5), -0.5 * -0.0015195953337018011, 1e-14);

    /* SPEC 2.5: FA~ = max(0, fAL): at l~ = 0.3 the spline dips to -0.000115,
     * the model uses 0; at l~ = 1 it uses the curve. */
    assert_true(tow_function_eval(f, 0.3) < 0.0);
    tow_muscle_eval ev;
    tow_muscle_evaluate(&m, 0.0, 0.3, 0.0, 0.3, 0, NULL, &ev);
    assert_true(ev.active_fl_norm == 0.0);
    tow_muscle_evaluate(&m, 0.0, 0.3, 0.0, 1.0, 0, NULL, &ev);
    assert_close(ev.active_fl_norm, 1.0001979005855892, 1e-12);
    tow_muscle_free(&m);
}

static void tendon_force_strain(void **state)
{
    (void)state;
    tow_muscle m;
    build(MUSCLE7, &m);
    const tow_function *f = &m.tendon_curve;
    assert_int_equal(f->n, COUNT(TENDON));
    check_points(f, TENDON, COUNT(TENDON));
    check_points(f, TENDON_BETWEEN, COUNT(TENDON_BETWEEN));
    /* Beyond 12: linear with the end slope, 345 - 1 * 0.00066941. */
    assert_close(tow_function_eval(f, 13.0), 345.0 - 0.0006694105891421301, 1e-10);

    /* SPEC 2.3-2.4 through the geometry: h = sin 30 deg = 0.5; at l~ = 1,
     * cos(alpha) = sqrt(1 - 0.25); l~T = lMT/l0 - l~ cos(alpha);
     * strain e = (l~T - 2)/2, so lMT = l0 (sqrt(0.75) + 2 (1 + e)). */
    const double l0 = 0.1, along = sqrt(0.75);
    assert_close(tow_cos_pennation(&m, 1.0), along, 1e-15);
    /* e = 0.01: fT = 0.15281565265596764 (SEVAL between 0.0103 and 0.0118). */
    assert_close(tow_tendon_force_norm(&m, l0 * (along + 2.0 * 1.01), 1.0),
                 0.15281565265596764, 1e-9);
    /* e = 0.0123, the last point of the toe region: 0.227. */
    assert_close(tow_tendon_force_norm(&m, l0 * (along + 2.0 * 1.0123), 1.0), 0.227, 1e-9);
    /* e = 0.1: 3.6542384154914402. */
    assert_close(tow_tendon_force_norm(&m, l0 * (along + 2.0 * 1.1), 1.0), 3.6542384154914402,
                 1e-8);
    /* e <= 0: a slack tendon pulls with 0 (not the spline's -0.000... below 0). */
    assert_true(tow_tendon_force_norm(&m, l0 * (along + 2.0 * 0.999), 1.0) == 0.0);
    assert_true(tow_tendon_force_norm(&m, l0 * (along + 2.0 * 0.5), 1.0) == 0.0);
    /* The pennation floor: cos(alpha) >= 0.1 (l~ = 0.5 = h: the fiber is
     * fully pennated, cos would be 0). */
    assert_close(tow_cos_pennation(&m, 0.5), 0.1, 1e-15);
    tow_muscle_free(&m);
}

/* ---- SPEC 2.2, lab eq. 1-2: a' = (u - a)/tau, tau = (tau_act - tau_deact) u
 * + tau_deact when u > a, tau = tau_deact otherwise; tau_act = 15 ms,
 * tau_deact = 50 ms. */
static void activation_model7(void **state)
{
    (void)state;
    tow_muscle m;
    build(MUSCLE7, &m);
    /* u = 1, a = 0: tau = tau_act = 0.015 s, a' = 1/0.015 = 200/3 per second. */
    assert_rel(tow_activation_dot(&m, 1.0, 0.0), 200.0 / 3.0, 1e-14);
    /* u = 0.5, a = 0: tau = -0.035 * 0.5 + 0.05 = 0.0325 s, a' = 0.5/0.0325 = 200/13. */
    assert_rel(tow_activation_dot(&m, 0.5, 0.0), 200.0 / 13.0, 1e-14);
    /* u = 1, a = 0.4: tau = 0.015, a' = 0.6/0.015 = 40. */
    assert_rel(tow_activation_dot(&m, 1.0, 0.4), 40.0, 1e-14);
    /* u = 0.55, a = 0.5, just above a: rising, tau = -0.035 * 0.55 + 0.05 = 0.03075 s,
     * a' = 0.05/0.03075 = 200/123 (not 0.05/0.05 = 1). */
    assert_rel(tow_activation_dot(&m, 0.55, 0.5), 200.0 / 123.0, 1e-13);
    /* u = 0, a = 1: tau = tau_deact = 0.05 s, a' = -1/0.05 = -20. */
    assert_rel(tow_activation_dot(&m, 0.0, 1.0), -20.0, 1e-14);
    /* u = 0.2, a = 0.6: falling, tau_deact whatever u: -0.4/0.05 = -8. */
    assert_rel(tow_activation_dot(&m, 0.2, 0.6), -8.0, 1e-14);
    /* u = a: at rest. */
    assert_true(tow_activation_dot(&m, 0.5, 0.5) == 0.0);
    /* The slope in a (rising): d a'/da = -1/tau: at u = 0.5, -1/0.0325 = -400/13. */
    double h = 1e-6;
    double da = (tow_activation_dot(&m, 0.5, 0.1 + h) - tow_activation_dot(&m, 0.5, 0.1 - h)) /
                (2.0 * h);
    assert_rel(da, -400.0 / 13.0, 1e-8);
    /* Closed form while u is held: a(t) = u + (a0 - u) exp(-t/tau). From a = 0
     * with u = 1 for 15 ms (one tau_act): 1 - 1/e. */
    double k = tow_activation_rate(&m, 1.0, 0.0);
    assert_rel(k, 200.0 / 3.0, 1e-14);
    assert_rel(tow_activation_after(1.0, 0.0, k, 0.015), 1.0 - exp(-1.0), 1e-14);
    tow_muscle_free(&m);
}

/* SPEC 2.2, model 4: a' = (u - a)(c1 u + c2)/tau_c when u >= a, (u - a) c2/tau_c
 * otherwise; c1 = 7.667, c2 = 1.459, tau_c = 0.1 s. */
static void activation_model4(void **state)
{
    (void)state;
    tow_muscle m;
    build(MUSCLE4, &m);
    /* u = 1, a = 0: (7.667 + 1.459)/0.1 = 91.26. */
    assert_rel(tow_activation_dot(&m, 1.0, 0.0), 91.26, 1e-13);
    /* u = 0.5, a = 0: 0.5 (3.8335 + 1.459)/0.1 = 26.4625. */
    assert_rel(tow_activation_dot(&m, 0.5, 0.0), 26.4625, 1e-13);
    /* u = 0, a = 1: -1.459/0.1 = -14.59. */
    assert_rel(tow_activation_dot(&m, 0.0, 1.0), -14.59, 1e-13);
    tow_muscle_free(&m);
}

/* ---- SPEC 5: A = F0/sigma0 with sigma0 = 35 N/cm^2, V = A l0 <= 100 cm^3,
 * in the shipped rules file. */
static void stress_sigma0(void **state)
{
    (void)state;
    tow_rules r;
    tow_diag_list d;
    memset(&d, 0, sizeof d);
    int rc = tow_rules_read(RULES_PATH, &r, &d);
    if (rc != 0)
        tow_diag_print(&d, stderr);
    assert_int_equal(rc, 0);
    /* 350 N / 35 N/cm^2 = 10 cm^2. */
    assert_rel(tow_rules_area_cm2(&r, 350.0), 10.0, 1e-15);
    /* 350 N at l0 = 10 cm: 10 cm^2 x 10 cm = 100 cm^3, the limit (F0 l0 <= 3500 N cm). */
    assert_rel(tow_rules_volume_cm3(&r, 350.0, 0.1), 100.0, 1e-15);
    /* and back: the force at 100 cm^3 with l0 = 5 cm is 3500/5 = 700 N. */
    assert_rel(tow_rules_force_at_volume_N(&r, 100.0, 0.05), 700.0, 1e-15);
    tow_rules_free(&r);
    tow_diag_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(force_velocity_points),
        cmocka_unit_test(force_velocity_plateau),
        cmocka_unit_test(force_velocity_slopes),
        cmocka_unit_test(fiber_velocity_inverse),
        cmocka_unit_test(active_force_length),
        cmocka_unit_test(tendon_force_strain),
        cmocka_unit_test(activation_model7),
        cmocka_unit_test(activation_model4),
        cmocka_unit_test(stress_sigma0),
    };
    return cmocka_run_group_tests_name("curves", tests, NULL, NULL);
}
