/* test_recording.c - results independent of recording (issue 12, item 5):
 * the trajectory is read from the solver's dense output between its own
 * steps, so a match's numbers are bit-identical with and without a
 * trajectory and at every sample interval, and the qualifying pull (played
 * without one) equals the same match played with motion files. */
#include "testutil.h"
#include "engine_fixture.h"
#include "random_entry.h"
#include "tow_bracket.h"

#include <stdlib.h>
#include <string.h>

/* Every number a match reports, compared bit for bit. */
static void assert_same_result(const tow_sim_result *a, const tow_sim_result *b)
{
    assert_int_equal(a->ok, b->ok);
    assert_memory_equal(&a->x_final_m, &b->x_final_m, sizeof(double));
    assert_memory_equal(&a->x_dot_final_m_s, &b->x_dot_final_m_s, sizeof(double));
    assert_memory_equal(&a->x_integral_m_s, &b->x_integral_m_s, sizeof(double));
    assert_memory_equal(a->peak_force_N, b->peak_force_N, sizeof a->peak_force_N);
    assert_memory_equal(a->final_force_N, b->final_force_N, sizeof a->final_force_N);
    assert_int_equal(a->steps, b->steps);
    assert_int_equal(a->support_hits, b->support_hits);
    assert_int_equal(a->events, b->events);
}

/* 300 random legal pairs (a third of them meet a support or a floor),
 * tournament conditions, both solvers: no trajectory, 1 ms samples, 0.37 ms
 * samples (not a divisor of any breakpoint spacing) give the same bits. The
 * two recordings read one interpolant: where their grids meet (every 37 ms)
 * they agree to 1e-9 m, and no sample is beyond a support. */
static void same_bits_with_and_without_trajectory(void **state)
{
    (void)state;
    rnd_state r = {1212};
    tow_sim_workspace *ws = tow_sim_workspace_create();
    assert_non_null(ws);
    int pairs = 0;
    for (int k = 0; k < 300; k++) {
        tow_muscle a, b;
        random_legal_muscle(&a, "a", &r);
        random_legal_muscle(&b, "b", &r);
        tow_sim_options o;
        tow_match_sim_options(&o, 0);
        if (k % 10 == 9) { /* BDF at the tolerance it was validated at */
            o.solver = TOW_SOLVER_BDF;
            o.rtol = 1e-8;
            o.atol_x_m = 1e-10;
        }
        tow_sim_result none, ms, odd;
        assert_int_equal(tow_simulate_in(ws, &a, &b, &o, &none, NULL), 0);
        o.sample_interval_s = 0.001;
        assert_int_equal(tow_simulate_in(ws, &a, &b, &o, &ms, NULL), 0);
        o.sample_interval_s = 0.00037;
        assert_int_equal(tow_simulate_in(ws, &a, &b, &o, &odd, NULL), 0);
        assert_same_result(&none, &ms);
        assert_same_result(&none, &odd);
        assert_true(ms.trajectory.count >= 1001);
        assert_true(odd.trajectory.count >= 2703);
        const tow_sample *last = &ms.trajectory.rows[ms.trajectory.count - 1];
        assert_true(last->time_s == 1.0 && last->x_m == none.x_final_m);
        int met = 0;
        for (int s = 0, q = 0; s < odd.trajectory.count; s++) {
            const tow_sample *p = &odd.trajectory.rows[s];
            assert_true(fabs(p->x_m) <= TOW_SUPPORT_GAP_M);
            while (q < ms.trajectory.count && ms.trajectory.rows[q].time_s < p->time_s - 1e-12)
                q++;
            if (q < ms.trajectory.count && fabs(ms.trajectory.rows[q].time_s - p->time_s) <= 1e-12) {
                assert_close(ms.trajectory.rows[q].x_m, p->x_m, 1e-9);
                met++;
            }
        }
        assert_true(met >= 27);
        tow_sim_result_free(&ms);
        tow_sim_result_free(&odd);
        tow_muscle_free(&a);
        tow_muscle_free(&b);
        pairs++;
    }
    assert_int_equal(pairs, 300);
    tow_sim_workspace_free(ws);
}

/* The qualifying pull of an entry against the house muscle is played
 * without a trajectory; the same pair played as a bracket match with motion
 * files gives the same x(1) bit for bit (and its mirror exactly -x(1)). */
static void qualifying_pull_equals_the_match(void **state)
{
    (void)state;
    rnd_state r = {4711};
    tow_muscle house;
    fixture_house(&house, "house");
    tow_bracket_entry eh = {0};
    snprintf(eh.id, sizeof eh.id, "house");
    eh.reference = 1;
    eh.muscle = &house;
    for (int k = 0; k < 40; k++) {
        tow_muscle m;
        random_legal_muscle(&m, "e", &r);
        tow_bracket_entry e = {0};
        snprintf(e.id, sizeof e.id, "e%02d", k);
        e.muscle = &m;
        tow_match_result pull, played, mirrored;
        tow_match_play(&e, &eh, 0, &pull);
        tow_match_play(&e, &eh, 1, &played);
        tow_match_play(&eh, &e, 1, &mirrored);
        assert_memory_equal(&pull.x1_m, &played.x1_m, sizeof(double));
        assert_true(mirrored.x1_m == -played.x1_m);
        assert_int_equal(pull.winner_side, played.winner_side);
        assert_int_equal(mirrored.winner_side, 1 - played.winner_side);
        assert_true(played.trajectory.count > 1000);
        tow_match_result_free(&pull);
        tow_match_result_free(&played);
        tow_match_result_free(&mirrored);
        tow_muscle_free(&m);
    }
    tow_muscle_free(&house);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(same_bits_with_and_without_trajectory),
        cmocka_unit_test(qualifying_pull_equals_the_match),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
