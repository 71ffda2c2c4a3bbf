/* test_design_population.c - the training population of the design search
 * (issue 13): the generated archetypes, the shipped strong designs, fields.
 *
 * Legality is `tow check`'s verdict (the entry pipeline) on the very text;
 * variety is measured on the built models; the held-out field's files must
 * never be part of the default training population. */
#include "testutil.h"

#include "tow_design.h"
#include "tow_entry.h"

#include <stdlib.h>
#include <string.h>

#define ROOT TOW_SOURCE_ROOT
#define ARCHETYPES_TESTED 64   /* more than the default: every habit several times */

static tow_rules rules;

static int setup(void **state)
{
    (void)state;
    tow_diag_list diag = {0};
    return tow_rules_read(ROOT "/constraints/rules.txt", &rules, &diag);
}

static int teardown(void **state)
{
    (void)state;
    tow_rules_free(&rules);
    return 0;
}

/* Every archetype is legal by the checker, generated the same way twice,
 * and has a distinct id. */
static void test_archetypes_legal_and_fixed(void **state)
{
    (void)state;
    char ids[ARCHETYPES_TESTED][64];
    for (int i = 0; i < ARCHETYPES_TESTED; i++) {
        char *a = tow_design_archetype_text(&rules, i, ids[i], sizeof ids[i]);
        char again_id[64];
        char *b = tow_design_archetype_text(&rules, i, again_id, sizeof again_id);
        assert_non_null(a);
        assert_non_null(b);
        assert_string_equal(a, b);
        tow_entry e;
        tow_entry_options opt = {.rules = &rules};
        assert_int_equal(tow_entry_load_text(ids[i], a, (long)strlen(a), NULL, NULL, &opt, &e), 0);
        if (!e.report.valid) {
            tow_diag_list d = {0};
            tow_entry_errors(&e, &d);
            tow_diag_print(&d, stderr);
            fail_msg("archetype %d (%s) is illegal", i, ids[i]);
        }
        tow_entry_free(&e);
        free(a);
        free(b);
        for (int j = 0; j < i; j++)
            assert_string_not_equal(ids[i], ids[j]);
    }
}

/* The default archetypes span the rule space: short and long fibers,
 * pennate and not, several time-constant pairs, several excitation formats. */
static void test_archetypes_are_varied(void **state)
{
    (void)state;
    tow_design_field f;
    tow_design_field_init(&f);
    tow_diag_list diag = {0};
    assert_int_equal(tow_design_field_add_archetypes(&f, &rules, TOW_DESIGN_ARCHETYPES_DEFAULT,
                                                     &diag), 0);
    assert_int_equal(f.count, TOW_DESIGN_ARCHETYPES_DEFAULT);
    double l0_min = 1, l0_max = 0, alpha_max = 0, tau_min = 1, tau_max = 0;
    int formats[3] = {0};
    for (int i = 0; i < f.count; i++) {
        const tow_muscle *m = &f.models[i];
        l0_min = fmin(l0_min, m->optimal_fiber_length_m);
        l0_max = fmax(l0_max, m->optimal_fiber_length_m);
        alpha_max = fmax(alpha_max, m->pennation_angle_rad);
        tau_min = fmin(tau_min, m->tau_deact_s);
        tau_max = fmax(tau_max, m->tau_deact_s);
        formats[m->excitation.kind]++;
        assert_string_equal(f.sources[i], "archetype");
    }
    assert_true(l0_min < 0.06 && l0_max > 0.1);
    assert_true(alpha_max > 10 * M_PI / 180);
    assert_true(tau_max - tau_min > 0.005);
    assert_true(formats[TOW_FN_STEP] > 0 && formats[TOW_FN_LINEAR] > 0 &&
                formats[TOW_FN_NATURAL_CUBIC] > 0);
    tow_design_field_free(&f);
    tow_diag_free(&diag);
}

/* The held-out field is not in the default training population: no member
 * has the text of a held-out file. */
static void test_default_population_excludes_the_heldout_field(void **state)
{
    (void)state;
    tow_design_field train, held;
    tow_design_field_init(&train);
    tow_design_field_init(&held);
    tow_diag_list diag = {0};
    assert_int_equal(tow_design_field_default(&train, &rules, &diag), 0);
    /* The shipped designs, from the source tree (the test binary is not beside the rules). */
    assert_int_equal(tow_design_field_add_path(&train, &rules, ROOT "/constraints/population",
                                               NULL, &diag), 0);
    assert_int_equal(tow_design_field_add_path(&held, &rules, ROOT "/tests/heldout", NULL, &diag), 0);
    assert_true(held.count >= 12);
    assert_int_equal(held.skipped, 0);          /* every held-out entry is legal */
    for (int i = 0; i < held.count; i++)
        for (int j = 0; j < train.count; j++)
            assert_string_not_equal(held.texts[i], train.texts[j]);
    tow_design_field_free(&train);
    tow_design_field_free(&held);
    tow_diag_free(&diag);
}

/* A field skips an illegal entry with a warning and keeps the rest;
 * finish makes ids unique. */
static void test_field_skips_illegal_and_unique_ids(void **state)
{
    (void)state;
    tow_design_field f;
    tow_design_field_init(&f);
    tow_diag_list diag = {0};
    char id[64];
    char *good = tow_design_archetype_text(&rules, 0, id, sizeof id);
    assert_int_equal(tow_design_field_add_text(&f, &rules, "same", "a.msl", good, "t", &diag), 0);
    assert_int_equal(tow_design_field_add_text(&f, &rules, "same", "b.msl", good, "t", &diag), 0);
    /* Twice the volume: the checker refuses it. */
    char *bad = strdup(good);
    char *mf = strstr(bad, "max_force ");
    assert_non_null(mf);
    memcpy(mf, "max_force 9", 11);
    assert_int_equal(tow_design_field_add_text(&f, &rules, "bad", "c.msl", bad, "t", &diag), 1);
    assert_int_equal(f.count, 2);
    assert_int_equal(f.skipped, 1);
    assert_true(diag.count > diag.error_count);   /* the warning */
    tow_design_field_finish(&f);
    assert_string_not_equal(f.entries[0].id, f.entries[1].id);
    assert_ptr_equal(f.entries[1].muscle, &f.models[1]);
    free(good);
    free(bad);
    tow_design_field_free(&f);
    tow_diag_free(&diag);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_archetypes_legal_and_fixed),
        cmocka_unit_test(test_archetypes_are_varied),
        cmocka_unit_test(test_default_population_excludes_the_heldout_field),
        cmocka_unit_test(test_field_skips_illegal_and_unique_ids),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
