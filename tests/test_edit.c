/* test_edit.c - the live editor's library (issue 26): new values into a
 * .msl keeping the student's lines (entry/msl_edit.c), and one try of an
 * entry (study/try.c): its verdict, its legal intervals against the rules'
 * closed forms, its matches through the seam. */
#include "rules_fixture.h"
#include "tow_entry.h"
#include "tow_study.h"

#include <string.h>

static const char *const ENTRY =
    "/* mine - a comment the editor must keep */\n"
    "begindynamicparameters\ntimescale\nactivation_timeconstant\ndeactivation_timeconstant\n"
    "enddynamicparameters\n"
    "beginmuscle mine\n"
    "max_force 400   /* N, my guess */\n"
    "optimal_fiber_length 0.08\n"
    "tendon_slack_length 0.23\n"
    "pennation_angle 25\n"
    "timescale 0.2\n"
    "activation_timeconstant 0.012\n"
    "deactivation_timeconstant 0.045\n"
    "excitation_format linear\n"
    "beginexcitation time\n(0, 0)\n(0.5, 0)\n(0.7, 1)\n(1, 1)\nendexcitation\n"
    "endmuscle\n";

static char *edited(const char *text, const char *json)
{
    tow_entry_edits ed;
    char err[200];
    assert_int_equal(tow_entry_edits_from_json(json, strlen(json), &ed, err, sizeof err), 0);
    char *out = NULL;
    tow_diag_list d = {0};
    int rc = tow_entry_edit_text("mine.msl", text, (long)strlen(text), &ed, &out, &d);
    tow_diag_print(&d, stderr);
    tow_diag_free(&d);
    tow_entry_edits_free(&ed);
    assert_int_equal(rc, 0);
    return out;
}

/* The values the file already has leave it byte for byte. */
static void unchanged_values_keep_every_byte(void **state)
{
    (void)state;
    char *out = edited(ENTRY, "{\"max_force\": 400, \"optimal_fiber_length\": 0.08, "
                              "\"excitation\": {\"format\": \"linear\", \"points\": "
                              "[[0, 0], [0.5, 0], [0.7, 1], [1, 1]]}}");
    assert_string_equal(out, ENTRY);
    free(out);
}

/* One changed value: its line with its comment, nothing else. */
static void a_change_rewrites_its_number_only(void **state)
{
    (void)state;
    char *out = edited(ENTRY, "{\"max_force\": 412.5}");
    const char *want_line = "max_force 412.5   /* N, my guess */\n";
    assert_non_null(strstr(out, want_line));
    /* the rest is the original with that line swapped */
    const char *at = strstr(ENTRY, "max_force 400");
    size_t head = (size_t)(at - ENTRY);
    assert_memory_equal(out, ENTRY, head);
    assert_string_equal(out + head + strlen(want_line), strchr(at, '\n') + 1);
    free(out);
}

/* A value the muscle does not set goes in before endmuscle; one inherited
 * from defaultmuscle too (defaultmuscle itself is not touched). */
static void missing_and_inherited_values_are_added(void **state)
{
    (void)state;
    const char *text =
        "begindynamicparameters\ntimescale\nactivation_timeconstant\n"
        "deactivation_timeconstant\nenddynamicparameters\n"
        "beginmuscle defaultmuscle\npennation_angle 5\nendmuscle\n"
        "beginmuscle mine\nmax_force 300\noptimal_fiber_length 0.1\n"
        "tendon_slack_length 0.2\ntimescale 0.2\nactivation_timeconstant 0.015\n"
        "deactivation_timeconstant 0.05\nendmuscle\n";
    char *out = edited(text, "{\"pennation_angle\": 10}");
    assert_non_null(strstr(out, "beginmuscle defaultmuscle\npennation_angle 5\nendmuscle\n"));
    assert_non_null(strstr(out, "deactivation_timeconstant 0.05\npennation_angle 10\nendmuscle\n"));
    /* and it reads back with the new value */
    tow_msl_file f;
    tow_diag_list d = {0};
    assert_int_equal(tow_msl_parse("x", out, (long)strlen(out), NULL, &f, &d), 0);
    assert_true(f.muscles[0].pennation_angle.value == 10.0);
    assert_false(f.muscles[0].pennation_angle.inherited);
    tow_msl_free(&f);
    tow_diag_free(&d);
    free(out);
}

/* A new excitation replaces the block and the format word, exactly. */
static void excitation_block_and_format_are_replaced(void **state)
{
    (void)state;
    char *out = edited(ENTRY, "{\"excitation\": {\"format\": \"step_function\", \"points\": "
                              "[[0, 0], [0.30000000000000004, 1]]}}");
    assert_non_null(strstr(out, "excitation_format step_function\nbeginexcitation time\n"
                                "   (0, 0)\n   (0.30000000000000004, 1)\nendexcitation\n"
                                "endmuscle\n"));
    assert_null(strstr(out, "(0.7, 1)"));
    assert_non_null(strstr(out, "/* mine - a comment the editor must keep */"));
    tow_msl_file f;
    tow_diag_list d = {0};
    assert_int_equal(tow_msl_parse("x", out, (long)strlen(out), NULL, &f, &d), 0);
    assert_int_equal(f.muscles[0].excitation.n, 2);
    assert_true(f.muscles[0].excitation.x[1] == 0.30000000000000004);   /* exact round trip */
    assert_int_equal(f.muscles[0].excitation_format, TOW_EXC_FORMAT_STEP);
    tow_msl_free(&f);
    tow_diag_free(&d);
    free(out);
}

/* New points in the same format keep the student's word for it: a file
 * that says spline_fit is not rewritten to natural_cubic (the same format). */
static void same_format_keeps_its_word(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text, "%s", ENTRY);
    char *at = strstr(text, "excitation_format linear");
    assert_non_null(at);
    snprintf(at, sizeof text - (size_t)(at - text), "excitation_format spline_fit\n%s",
             strstr(ENTRY, "beginexcitation"));
    char *out = edited(text, "{\"excitation\": {\"format\": \"natural_cubic\", \"points\": "
                             "[[0, 0], [0.5, 1], [1, 0]]}}");
    assert_non_null(strstr(out, "excitation_format spline_fit\n"));
    assert_null(strstr(out, "natural_cubic"));
    assert_null(strstr(out, "(0.7, 1)"));
    free(out);
}

/* What the reader would refuse never gets in: NaN, text, unknown keys. */
static void bad_edits_are_refused(void **state)
{
    (void)state;
    const char *bad[] = {"{\"max_force\": \"big\"}", "{\"max_force\": NaN}", "[1]",
                         "{\"max_forse\": 3}", "{\"excitation\": {\"format\": \"gcv\", "
                         "\"points\": [[0, 1]]}}", "{\"excitation\": {\"format\": \"linear\", "
                         "\"points\": []}}", "{\"excitation\": {\"format\": \"linear\", "
                         "\"points\": [[0]]}}"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        tow_entry_edits ed;
        char err[200] = "";
        assert_int_equal(tow_entry_edits_from_json(bad[i], strlen(bad[i]), &ed, err,
                                                   sizeof err), -1);
        assert_true(err[0] != '\0');
    }
}

static void several_muscles_are_refused(void **state)
{
    (void)state;
    const char *two = "beginmuscle a\nmax_force 1\nendmuscle\nbeginmuscle b\nmax_force 2\n"
                      "endmuscle\n";
    tow_entry_edits ed = {0};
    ed.has[TOW_EDIT_MAX_FORCE] = 1;
    ed.value[TOW_EDIT_MAX_FORCE] = 5;
    char *out = NULL;
    tow_diag_list d = {0};
    assert_int_equal(tow_entry_edit_text("two.msl", two, (long)strlen(two), &ed, &out, &d), -1);
    assert_null(out);
    assert_true(d.count > 0 && strstr(d.items[0].message, "one muscle"));
    tow_diag_free(&d);
}

/* The legal interval of max_force is the rules' closed form: the least of
 * F0 at the volume limit (V sigma0 / l0) and at the power limit
 * (P / (vmax l0)); of l0 likewise, and the fiber-length range. */
static void legal_intervals_are_the_rules_closed_forms(void **state)
{
    (void)state;
    tow_try_options opt = {.rules = &rules};
    tow_try t;
    tow_diag_list d = {0};
    assert_int_equal(tow_try_text("mine.msl", ENTRY, (long)strlen(ENTRY), &opt, &t, &d), 0);
    assert_true(t.entry.report.valid);
    assert_int_equal(t.var_count, TOW_EDIT_VAR_COUNT);
    double l0 = 0.08, vmax = 5.0;
    double f_vol = rules.volume_cm3.max * rules.sigma0_N_per_cm2 / (100.0 * l0);
    double f_pow = rules.power_W.max / (vmax * l0);
    const tow_try_var *f = &t.vars[TOW_EDIT_MAX_FORCE], *l = &t.vars[TOW_EDIT_OPTIMAL_FIBER_LENGTH];
    assert_true(f->has_legal);
    assert_close(f->legal_hi, fmin(f_vol, f_pow), 1e-6 * f_vol);
    assert_true(f->value == 400.0 && f->line == 8);   /* the max_force line */
    double l_vol = rules.volume_cm3.max * rules.sigma0_N_per_cm2 / (100.0 * 400.0);
    double l_pow = rules.power_W.max / (vmax * 400.0);
    assert_close(l->legal_lo, rules.fiber_length_m.min, 1e-9);
    assert_close(l->legal_hi, fmin(fmin(l_vol, l_pow), rules.fiber_length_m.max), 1e-9);
    /* tau_act's interval: its own range and the gap tau_deact - tau_act in range */
    const tow_try_var *a = &t.vars[TOW_EDIT_TAU_ACT];
    assert_close(a->legal_lo, fmax(rules.tau_act_s.min, 0.045 - rules.tau_gap_s.max), 1e-9);
    assert_close(a->legal_hi, fmin(rules.tau_act_s.max, 0.045 - rules.tau_gap_s.min), 1e-9);
    /* every slider holds its value and its legal interval */
    for (int i = 0; i < t.var_count; i++) {
        assert_true(t.vars[i].slider_lo <= t.vars[i].value && t.vars[i].value <= t.vars[i].slider_hi);
        if (t.vars[i].has_legal)
            assert_true(t.vars[i].slider_lo <= t.vars[i].legal_lo &&
                        t.vars[i].legal_hi <= t.vars[i].slider_hi);
    }
    assert_int_equal(t.study.match_count, 0);     /* no opponents given */
    tow_try_free(&t);
    tow_diag_free(&d);
}

/* Against the house muscle: the match the seam plays, first, with its
 * trajectory; the mirror of it is the house's own view. An illegal entry
 * plays nothing but keeps its sliders. */
static void try_plays_through_the_seam(void **state)
{
    (void)state;
    tow_muscle house_model;
    tow_bracket_entry house;
    char path[4096];
    tow_diag_list d = {0};
    assert_int_equal(tow_house_load(TOW_SOURCE_ROOT "/constraints/house.msl", path, sizeof path,
                                    &house_model, &house, &d), 0);
    tow_try_options opt = {.rules = &rules, .opponents = &house, .opponent_count = 1,
                           .threads = 1};
    tow_try t;
    assert_int_equal(tow_try_text("mine.msl", ENTRY, (long)strlen(ENTRY), &opt, &t, &d), 0);
    assert_int_equal(t.study.match_count, 1);
    tow_match_result direct;
    tow_match_play(&t.self, &house, 0, &direct);
    assert_true(t.study.matches[0].result.x1_m == direct.x1_m);       /* the same match, bit for bit */
    assert_true(t.study.matches[0].result.trajectory.count > 0);
    tow_match_result_free(&direct);
    tow_try_free(&t);

    const char *big = "{\"max_force\": 500}";
    tow_entry_edits ed;
    char err[100], *text = NULL;
    assert_int_equal(tow_entry_edits_from_json(big, strlen(big), &ed, err, sizeof err), 0);
    assert_int_equal(tow_entry_edit_text("mine.msl", ENTRY, (long)strlen(ENTRY), &ed, &text, &d), 0);
    assert_int_equal(tow_try_text("mine.msl", text, (long)strlen(text), &opt, &t, &d), 0);
    assert_false(t.entry.report.valid);
    assert_int_equal(t.study.match_count, 0);
    assert_int_equal(t.var_count, TOW_EDIT_VAR_COUNT);
    assert_true(t.vars[TOW_EDIT_MAX_FORCE].value == 500.0);
    tow_try_free(&t);
    tow_entry_edits_free(&ed);
    free(text);
    tow_muscle_free(&house_model);
    tow_diag_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(unchanged_values_keep_every_byte),
        cmocka_unit_test(a_change_rewrites_its_number_only),
        cmocka_unit_test(missing_and_inherited_values_are_added),
        cmocka_unit_test(excitation_block_and_format_are_replaced),
        cmocka_unit_test(same_format_keeps_its_word),
        cmocka_unit_test(bad_edits_are_refused),
        cmocka_unit_test(several_muscles_are_refused),
        cmocka_unit_test(legal_intervals_are_the_rules_closed_forms),
        cmocka_unit_test(try_plays_through_the_seam),
    };
    return cmocka_run_group_tests(tests, rules_setup, rules_teardown);
}
