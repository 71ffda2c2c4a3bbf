/* test_model.c - parsed description -> model: units, defaults, refusals
 * with file:line, and model 4's activation law through a real file. */
#include "testutil.h"
#include "tow.h"

#include <stdlib.h>
#include <string.h>

static const char *HEAD =
    "begindynamicparameters\ntimescale activation_timeconstant deactivation_timeconstant\n"
    "damping activation1 activation2\nenddynamicparameters\n";

/* Parse text (HEAD prepended) and build its first muscle. */
static int build(const char *body, tow_muscle *m, tow_diag_list *d)
{
    char text[4096];
    snprintf(text, sizeof text, "%s%s", HEAD, body);
    memset(d, 0, sizeof *d);
    tow_msl_file f;
    int rc = tow_msl_parse("m.msl", text, (long)strlen(text), NULL, &f, d);
    if (rc == 0)
        rc = f.muscle_count >= 1 ? tow_model_build(&f.muscles[0], m, d) : -1;
    tow_msl_free(&f);
    return rc;
}

static const tow_diag *find(const tow_diag_list *d, tow_diag_level lv, const char *what)
{
    for (int i = 0; i < d->count; i++)
        if (d->items[i].level == lv && strstr(d->items[i].message, what))
            return &d->items[i];
    return NULL;
}

static void expect_refusal(const char *body, const char *what, int line)
{
    tow_muscle m;
    tow_diag_list d;
    assert_int_equal(build(body, &m, &d), -1);
    const tow_diag *g = find(&d, TOW_DIAG_ERROR, what);
    if (!g) {
        tow_diag_print(&d, stderr);
        fail_msg("no error containing '%s'", what);
    }
    assert_int_equal(g->line, line);
    tow_diag_free(&d);
}

/* Lines of HEAD: 4; the body's first line is line 5. */
#define MUSCLE(extra)                                                                     \
    "beginmuscle m\nmax_force 300\noptimal_fiber_length 0.1\ntendon_slack_length 0.2\n"   \
    "pennation_angle 30\ntimescale 0.2\nactivation_timeconstant 0.015\n"                   \
    "deactivation_timeconstant 0.05\n" extra "endmuscle\n"

static void units_and_defaults(void **state)
{
    (void)state;
    tow_muscle m;
    tow_diag_list d;
    assert_int_equal(build(MUSCLE("beginexcitation time\n(0,0) (0.5,1)\nendexcitation\n"
                                  "excitation_format step_function\n"),
                           &m, &d),
                     0);
    assert_close(m.pennation_angle_rad, M_PI / 6, 1e-15);
    assert_close(m.thickness_norm, 0.5, 1e-15);
    assert_close(m.tendon_slack_norm, 2.0, 1e-15);
    assert_close(m.damping_norm, 0.1, 0);           /* default damping */
    assert_int_equal(m.tendon_curve.n, 17);         /* SIMM's default curves */
    assert_int_equal(m.active_curve.n, 15);
    assert_int_equal(m.passive_kind, TOW_PASSIVE_BUILTIN);
    assert_int_equal(m.model_number, 7);            /* absent: model 7, with a warning */
    assert_non_null(find(&d, TOW_DIAG_WARNING, "muscle_model"));
    assert_close(tow_muscle_excitation(&m, 0.49), 0.0, 0);
    assert_close(tow_muscle_excitation(&m, 0.5), 1.0, 0);
    /* model 4's built-in passive curve: exp(8 (l - 1)) / e^4 */
    assert_close(tow_passive_force_norm(&m, 1.5), exp(0.0), 1e-14);
    tow_muscle_free(&m);
    tow_diag_free(&d);
}

static void refusals_name_the_line(void **state)
{
    (void)state;
    /* body line 1 = file line 5 */
    expect_refusal(MUSCLE("muscle_model 3\n"), "unsupported", 13);
    expect_refusal(MUSCLE("muscle_model 1e300\n"), "muscle_model", 13); /* beyond int */
    expect_refusal(MUSCLE("beginexcitation time\n(-1.7e308, 0) (1.7e308, 1)\nendexcitation\n"),
                   "too wide a range", 13); /* the spacing overflows */
    expect_refusal("beginmuscle m\nmax_force 300\noptimal_fiber_length 0.1\n"
                   "tendon_slack_length 0.2\npennation_angle 0\ntimescale 0.2\n"
                   "deactivation_timeconstant 0.05\nendmuscle\n",
                   "activation_timeconstant", 5);
    expect_refusal(MUSCLE("max_contraction_velocity 4\n"), "disagrees with timescale", 13);
    expect_refusal(MUSCLE("excitation_format gcv_spline\nbeginexcitation time\n(0,0) (1,1)\n"
                          "endexcitation\n"),
                   "gcv_spline", 13);
    expect_refusal(MUSCLE("beginexcitation knee_angle\n(0,0) (1,1)\nendexcitation\n"),
                   "generalized coordinate", 13);
    expect_refusal("beginmuscle m\nmax_force -3\noptimal_fiber_length 0.1\n"
                   "tendon_slack_length 0.2\npennation_angle 0\ntimescale 0.2\n"
                   "activation_timeconstant 0.015\ndeactivation_timeconstant 0.05\nendmuscle\n",
                   "max_force must be > 0", 6);
}

static void no_excitation_is_zero_with_a_warning(void **state)
{
    (void)state;
    tow_muscle m;
    tow_diag_list d;
    assert_int_equal(build(MUSCLE(""), &m, &d), 0);
    assert_non_null(find(&d, TOW_DIAG_WARNING, "no excitation"));
    assert_close(tow_muscle_excitation(&m, 0.3), 0.0, 0);
    assert_close(tow_muscle_excitation_integral(&m, 0, 1), 0.0, 0);
    tow_muscle_free(&m);
    tow_diag_free(&d);
}

static void vmax_alone_sets_the_timescale(void **state)
{
    (void)state;
    tow_muscle m;
    tow_diag_list d;
    assert_int_equal(build("beginmuscle m\nmax_force 300\noptimal_fiber_length 0.1\n"
                           "tendon_slack_length 0.2\npennation_angle 0\n"
                           "max_contraction_velocity 8\nactivation_timeconstant 0.015\n"
                           "deactivation_timeconstant 0.05\nendmuscle\n",
                           &m, &d),
                     0);
    assert_close(m.timescale_s, 0.125, 1e-16);
    tow_muscle_free(&m);
    tow_diag_free(&d);
}

/* Model 4: with u = 1 from a = 0, a' = (1 - a)(c1 + c2)/tau_c, so
 * a(t) = 1 - exp(-(c1 + c2) t / tau_c); with u = 0, a decays at c2 / tau_c. */
static void model4_activation(void **state)
{
    (void)state;
    tow_muscle m;
    tow_diag_list d;
    assert_int_equal(build("beginmuscle m4\nmuscle_model 4\nmax_force 300\n"
                           "optimal_fiber_length 0.1\ntendon_slack_length 0.2\n"
                           "pennation_angle 0\ntimescale 0.1\nactivation1 7.667\n"
                           "activation2 1.459\nexcitation_format step_function\n"
                           "beginexcitation time\n(0,1) (0.3,0)\nendexcitation\nendmuscle\n",
                           &m, &d),
                     0);
    tow_sim_options o;
    tow_sim_options_default(&o);
    o.motion = TOW_MOTION_FIXED;
    o.duration_s = 0.6;
    o.rtol = 1e-10; /* a fast law (91/s): check the law, not the default tolerance */
    o.atol_x_m = 1e-12;
    tow_sim_result r;
    assert_int_equal(tow_simulate(NULL, &m, &o, &r, NULL), 0);
    double rate_on = (7.667 + 1.459) / 0.1, rate_off = 1.459 / 0.1;
    double a03 = 1.0 - exp(-rate_on * 0.3);
    for (int k = 0; k < r.trajectory.count; k++) {
        const tow_sample *s = &r.trajectory.rows[k];
        double expect = s->time_s < 0.3 - 1e-12 ? 1.0 - exp(-rate_on * s->time_s)
                                                : a03 * exp(-rate_off * (s->time_s - 0.3));
        assert_close(s->activation[1], expect, 1e-7);
    }
    tow_sim_result_free(&r);
    tow_muscle_free(&m);
    tow_diag_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(units_and_defaults),
        cmocka_unit_test(refusals_name_the_line),
        cmocka_unit_test(no_excitation_is_zero_with_a_warning),
        cmocka_unit_test(vmax_alone_sets_the_timescale),
        cmocka_unit_test(model4_activation),
    };
    return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
