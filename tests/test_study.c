/* test_study.c - an entry's study and `tow report`'s matches (issue 22 item
 * 4, issue 28 item 1): every match a report shows is the match the
 * tournament plays for the same pair, field by field, and a tie says it is
 * a tie. */
#include "rules_fixture.h"
#include "tow_report.h"
#include "tow_study.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define HOUSE TOW_SOURCE_ROOT "/constraints/house.msl"

/* Doubles compared bit for bit: the same computation, not a close one. */
#define assert_same_double(a, b)                                                  \
    do {                                                                          \
        double a_ = (a), b_ = (b);                                                \
        if (memcmp(&a_, &b_, sizeof a_) != 0)                                     \
            fail_msg("%s = %.17g but %s = %.17g", #a, a_, #b, b_);                \
    } while (0)

static void assert_same_match(const tow_match_result *a, const tow_match_result *b)
{
    assert_int_equal(a->ok, b->ok);
    assert_int_equal(a->replayed, b->replayed);
    assert_int_equal(a->failure != NULL, b->failure != NULL);
    if (a->failure)
        assert_string_equal(a->failure, b->failure);
    assert_int_equal(a->failure_rule, b->failure_rule);
    assert_int_equal(a->runs, b->runs);
    assert_same_double(a->decided_rtol, b->decided_rtol);
    assert_int_equal(a->decided_solver, b->decided_solver);
    assert_same_double(a->x1_bound_m, b->x1_bound_m);
    assert_same_double(a->x_integral_bound_m_s, b->x_integral_bound_m_s);
    assert_int_equal(a->certain, b->certain);
    assert_same_double(a->x1_m, b->x1_m);
    assert_same_double(a->margin_m, b->margin_m);
    assert_same_double(a->x_dot1_m_s, b->x_dot1_m_s);
    assert_same_double(a->x_integral_m_s, b->x_integral_m_s);
    for (int s = 0; s < 2; s++) {
        assert_same_double(a->excitation_integral_s[s], b->excitation_integral_s[s]);
        assert_same_double(a->peak_force_N[s], b->peak_force_N[s]);
    }
    assert_int_equal(a->support_hits, b->support_hits);
    assert_int_equal(a->steps, b->steps);
    assert_int_equal(a->events, b->events);
    assert_int_equal(a->winner_side, b->winner_side);
    assert_int_equal(a->tiebreak, b->tiebreak);
    assert_int_equal(a->trajectory.count, b->trajectory.count);
    for (int k = 0; k < a->trajectory.count; k++)
        assert_memory_equal(&a->trajectory.rows[k], &b->trajectory.rows[k],
                            sizeof a->trajectory.rows[k]);
}

/* The same bracket entry: what the match code reads of it. */
static void assert_same_entry(const tow_bracket_entry *a, const tow_bracket_entry *b)
{
    assert_string_equal(a->id, b->id);
    assert_int_equal(a->reference, b->reference);
    assert_int_equal(a->seed, b->seed);
    assert_string_equal(a->sha256, b->sha256);
}

static char *temp_dir(void)
{
    char path[4096];
    char *d = strdup(tow_test_tmp_path(path, sizeof path, "tow-study-XXXXXX"));
    assert_non_null(d);
    assert_non_null(mkdtemp(d));
    return d;
}

static void remove_dir(const char *d)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", d);
    assert_int_equal(system(cmd), 0);
}

/* `tow report entries/sprinter.msl` against the sample entries, and the
 * tournament over entries/ (its entrants as tow_competition_load makes
 * them, the house muscle as its qualifying pull uses it): every match of
 * the report is tow_match_play of the tournament's own pair, field by
 * field (the report's trajectories are the pages' thinned copy, so the
 * direct match is thinned the same way). */
static void test_report_matches_are_the_tournaments(void **state)
{
    (void)state;
    char *out = temp_dir();
    tow_entry_report_options opt = {.entry_path = TOW_SOURCE_ROOT "/entries/sprinter.msl",
                                    .out_dir = out, .rules = &rules,
                                    .house_path = HOUSE, .against_dir = TOW_SOURCE_ROOT "/entries",
                                    .threads = 2};
    tow_entry_report_result r;
    assert_int_equal(tow_entry_report_run(&opt, &r), 0);
    assert_int_equal(r.study.match_count, 10);    /* the house muscle and the 9 others */

    tow_competition_options co = {.entries_dir = TOW_SOURCE_ROOT "/entries", .rules = &rules,
                                  .threads = 1};
    tow_competition c;
    assert_int_equal(tow_competition_load(&co, &c), 0);
    tow_muscle house_model;
    tow_bracket_entry house;
    char house_path[4096];
    tow_diag_list diag = {0};
    assert_int_equal(tow_house_load(HOUSE, house_path, sizeof house_path, &house_model, &house,
                                    &diag), 0);
    const tow_bracket_entry *me = NULL;
    for (int i = 0; i < c.n; i++)
        if (!strcmp(c.entries[i].id, "sprinter"))
            me = &c.entries[i];
    assert_non_null(me);
    assert_same_entry(&r.me, me);

    for (int k = 0; k < r.study.match_count; k++) {
        const tow_study_match *m = &r.study.matches[k];
        const tow_bracket_entry *them = k == 0 ? &house : NULL;
        for (int i = 0; !them && i < c.n; i++)
            if (!strcmp(c.entries[i].id, m->opponent->id))
                them = &c.entries[i];
        assert_non_null(them);
        assert_same_entry(m->opponent, them);
        tow_match_result direct;
        tow_match_play(me, them, 1, &direct);
        tow_match_thin_trajectory(&direct, TOW_STUDY_PAGE_SAMPLE_S);
        assert_same_match(&m->result, &direct);
        tow_match_result_free(&direct);
    }
    /* The submitted margin of the page is the house match's pull. */
    assert_same_double(r.study.body.submitted_margin_m,
                       tow_match_pull_m(&r.study.matches[0].result, 0));

    tow_diag_free(&diag);
    tow_muscle_free(&house_model);
    tow_competition_free(&c);
    tow_entry_report_result_free(&r);
    tow_match_thread_done();
    remove_dir(out);
    free(out);
}

/* tow_study_entry keeps the full 1 ms trajectory, equal to the direct play. */
static void test_study_entry_equals_direct_play(void **state)
{
    (void)state;
    tow_entry_options eo = {.rules = &rules};
    tow_entry a, b;
    assert_int_equal(tow_entry_load(TOW_SOURCE_ROOT "/entries/feather.msl", &eo, &a), 0);
    assert_int_equal(tow_entry_load(TOW_SOURCE_ROOT "/entries/quickfire.msl", &eo, &b), 0);
    assert_true(a.built && b.built);
    tow_bracket_entry ea, eb;
    tow_bracket_entry_init(&ea, "feather", &a);
    tow_bracket_entry_init(&eb, "quickfire", &b);
    tow_study_options so = {.field = &eb, .field_count = 1, .threads = 1,
                            .with_trajectory = 1};
    tow_study s;
    tow_diag_list diag = {0};
    assert_int_equal(tow_study_entry(&ea, &so, &s, &diag), 0);
    assert_int_equal(s.match_count, 1);
    assert_ptr_equal(s.matches[0].opponent, &eb);
    assert_string_equal(s.matches[0].mot_name, "vs-quickfire.mot");
    assert_true(s.matches[0].result.trajectory.count > 900);  /* 1 ms samples over 1 s */
    tow_match_result direct;
    tow_match_play(&ea, &eb, 1, &direct);
    assert_same_match(&s.matches[0].result, &direct);
    assert_int_equal(s.has_body, 0);            /* not asked for */
    tow_match_result_free(&direct);
    tow_study_free(&s);
    tow_diag_free(&diag);
    tow_entry_free(&a);
    tow_entry_free(&b);
}

/* An exact copy of the house muscle pulls the block nowhere: the report
 * says the match against the house muscle is a tie and which tie-break
 * decided it, not "won" (issue 22: it used to "win" by id order). */
static void test_house_copy_report_says_tie(void **state)
{
    (void)state;
    char *dir = temp_dir(), copy[4200], out[4200], cmd[8600];
    snprintf(copy, sizeof copy, "%s/copy.msl", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", HOUSE, copy);
    assert_int_equal(system(cmd), 0);
    tow_entry_report_options opt = {.entry_path = copy, .out_dir = out, .rules = &rules,
                                    .house_path = HOUSE, .against_dir = TOW_SOURCE_ROOT "/entries",
                                    .threads = 1};
    tow_entry_report_result r;
    assert_int_equal(tow_entry_report_run(&opt, &r), 0);
    assert_true(r.study.match_count >= 1);
    const tow_study_match *m = &r.study.matches[0];
    assert_int_equal(m->opponent->reference, 1);
    assert_true(fabs(m->result.x1_m) <= TOW_MATCH_TIE_X_M);
    assert_int_not_equal(m->result.tiebreak, TOW_MATCH_TIEBREAK_NONE);
    assert_int_not_equal(m->result.tiebreak, TOW_MATCH_TIEBREAK_FAILURE);
    char text[96], want[96];
    tow_report_result_text(&m->result, 0, text, sizeof text);
    snprintf(want, sizeof want, "tie, %s on tie-break %s",
             m->result.winner_side == 0 ? "won" : "lost",
             tow_match_tiebreak_name(m->result.tiebreak));
    assert_string_equal(text, want);

    /* The page's matches table says the same. */
    char page[4300];
    snprintf(page, sizeof page, "%s/report.html", out);
    FILE *f = fopen(page, "rb");
    assert_non_null(f);
    static char html[1 << 22];
    size_t n = fread(html, 1, sizeof html - 1, f);
    fclose(f);
    html[n] = '\0';
    const char *row = strstr(html, "data-match=\"0\">house</a>");
    assert_non_null(row);
    const char *end = strstr(row, "</tr>");
    assert_non_null(end);
    char cell[200];
    snprintf(cell, sizeof cell, "<td class=\"l\">%s</td>", want);
    const char *hit = strstr(row, cell);
    assert_true(hit && hit < end);
    tow_entry_report_result_free(&r);
    tow_match_thread_done();
    remove_dir(dir);
    free(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_report_matches_are_the_tournaments),
        cmocka_unit_test(test_study_entry_equals_direct_play),
        cmocka_unit_test(test_house_copy_report_says_tie),
    };
    return cmocka_run_group_tests(tests, rules_setup, rules_teardown);
}
