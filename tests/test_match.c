/* test_match.c - fair matches (issue 17): certified winners, a failure no
 * side can exploit, zero printed as 0. The reference for every verdict is
 * the same engine at rtol 1e-12 (the criterion). */
#include "testutil.h"
#include "engine_fixture.h"
#include "random_entry.h"
#include "tow_bracket.h"
#include "match_reference.h"

#include <stdlib.h>
#include <string.h>

/* The verdict at rtol 1e-12, the tolerance issue 17's criterion names. */
static tow_match_result reference(const tow_bracket_entry *l, const tow_bracket_entry *r)
{
    int ok;
    tow_match_result m = ref_verdict(NULL, l, r, 1e-12, &ok);
    assert_true(ok);
    return m;
}

/* Play a against b with a on the left when side is 0, on the right when 1. */
static void play_from(int side, const tow_bracket_entry *a, const tow_bracket_entry *b,
                      tow_match_result *m)
{
    if (side == 0)
        tow_match_play(a, b, 0, m);
    else
        tow_match_play(b, a, 0, m);
}

/* Regression, issue 17: a steady-like entry (500 N, 7 cm fibers, 23 cm
 * tendon, 5 deg, step (0, 0.2700098037719728) (0.3, 0) (0.8, 1)) against
 * entries/steady.msl. At the default tolerance x(1) = 0.985e-6 m, inside the
 * tie band, and the x integral gave the match to the steady-like entry; at
 * rtol 1e-12 x(1) = 1.0029e-6 m: steady wins outright. */
static void wrong_winner_near_the_band(void **state)
{
    (void)state;
    static const double t1[] = {0, 0.3, 0.8}, u1[] = {0.2700098037719728, 0, 1};
    static const double t2[] = {0, 0.5}, u2[] = {0, 1};
    tow_muscle a, b;
    fixture_muscle(&a, "like", 500, 0.07, 0.23, 5, 5, 0.01, 0.04, TOW_FN_STEP, t1, u1, 3);
    fixture_muscle(&b, "steady", 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t2, u2, 2);
    tow_bracket_entry ea, eb;
    ref_entry(&ea, &a, "like", 1);
    ref_entry(&eb, &b, "steady", 2);
    tow_match_result ref = reference(&ea, &eb);
    assert_true(ref.x1_m > 1.0028e-6 && ref.x1_m < 1.0030e-6);
    for (int side = 0; side < 2; side++) {
        tow_match_result m;
        play_from(side, &ea, &eb, &m);
        assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_NONE);
        assert_int_equal(m.winner_side, side == 0 ? ref.winner_side : 1 - ref.winner_side);
        /* the first run alone could not tell; the last tolerance decides */
        assert_true(m.runs >= 2);
        assert_true(m.certain || m.decided_rtol == TOW_MATCH_CERTIFY_RTOL_2);
        assert_true(fabs(fabs(m.x1_m) - ref.x1_m) <= m.x1_bound_m);
        tow_match_result_free(&m);
    }
    tow_muscle_free(&a);
    tow_muscle_free(&b);
}

/* Regression, issue 17: tests/msl/adversary_spline999.msl against a steady
 * of 300.482177734375 N. The first run (today's code too) put the block on
 * the right (+5.3e-5 m before, +5.9e-4 m now: 8,300 solver steps); at rtol
 * 1e-12 it is -6.16e-5 m, the left wins outright. Its bound grows with its
 * steps, so it is replayed, and the winner is the reference's. */
static void wrong_winner_of_a_999_point_entry(void **state)
{
    (void)state;
    tow_msl_file f;
    tow_diag_list d = {0};
    tow_muscle a, b;
    assert_int_equal(tow_msl_read(TOW_SOURCE_ROOT "/tests/msl/adversary_spline999.msl", &f, &d), 0);
    assert_int_equal(tow_model_build(&f.muscles[0], &a, &d), 0);
    tow_msl_free(&f);
    tow_diag_free(&d);
    static const double t2[] = {0, 0.5}, u2[] = {0, 1};
    fixture_muscle(&b, "steady", 300.482177734375, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP,
                   t2, u2, 2);
    tow_bracket_entry ea, eb;
    ref_entry(&ea, &a, "spline999", 1);
    ref_entry(&eb, &b, "steady", 2);
    tow_match_result ref = reference(&ea, &eb);
    assert_true(ref.x1_m < -6.1e-5 && ref.x1_m > -6.2e-5);
    tow_match_result m;
    tow_match_play(&ea, &eb, 0, &m);
    assert_int_equal(m.winner_side, 0);
    assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_NONE);
    assert_true(m.runs >= 2);
    assert_true(fabs(m.x1_m - ref.x1_m) <= m.x1_bound_m);
    tow_match_result_free(&m);
    tow_muscle_free(&a);
    tow_muscle_free(&b);
}

/* Near-ties built by bisection: for random legal pairs, the opponent's
 * excitation level is bisected until |x(1)| < 1e-5 m at the default
 * tolerance, on either side of 0 and of the band's edges. Every certified
 * winner equals the winner at rtol 1e-12, whichever side it is played from. */
static void near_ties_have_the_reference_winner(void **state)
{
    (void)state;
    rnd_state r = {2024};
    int built = 0, replayed = 0;
    for (int trial = 0; trial < 60 && built < 12; trial++) {
        tow_muscle a, b;
        random_legal_muscle(&a, "a", &r);
        random_legal_muscle(&b, "b", &r);
        tow_bracket_entry ea, eb;
        ref_entry(&ea, &a, "a", 1);
        ref_entry(&eb, &b, "b", 2);
        /* b's excitation times s in [0, 1]: at s = 0 b cannot pull */
        int n = b.excitation.n;
        double t[12], u0[12], y[12];
        memcpy(t, b.excitation.x, (size_t)n * sizeof *t);
        memcpy(u0, b.excitation.y, (size_t)n * sizeof *u0);
        tow_fn_kind kind = b.excitation.kind;
        tow_sim_options o;
        tow_match_sim_options(&o, 0);
        double lo = 0.0, hi = 1.0, x = 1.0, x_lo = 0.0;
        /* aim at |x(1)| below 1e-5 m times a factor from 0.05 to 1 */
        double aim = 1e-5 * (0.05 + 0.95 * (trial % 7) / 6.0);
        for (int it = 0; it < 64; it++) {
            double s = it == 0 ? 0.0 : it == 1 ? 1.0 : 0.5 * (lo + hi);
            for (int q = 0; q < n; q++)
                y[q] = u0[q] * s;
            tow_function_free(&b.excitation);
            tow_function_init(&b.excitation, kind, TOW_EXTEND_HOLD, t, y, n);
            tow_sim_result res;
            assert_int_equal(tow_simulate(&a, &b, &o, &res, NULL), 0);
            x = res.x_final_m;
            if (it == 0)
                x_lo = x;
            else if (it == 1 && (x < 0) == (x_lo < 0))
                break; /* no sign change: no near-tie in this pair */
            else if (it >= 2 && fabs(x) < aim)
                break;
            else if (it >= 2 && (x < 0) == (x_lo < 0))
                lo = s;
            else if (it >= 2)
                hi = s;
        }
        if (fabs(x) < 1e-5) {
            built++;
            tow_match_result ref = reference(&ea, &eb), m1, m2;
            tow_match_play(&ea, &eb, 0, &m1);
            tow_match_play(&eb, &ea, 0, &m2);
            assert_int_equal(m1.winner_side, ref.winner_side);
            assert_int_equal(m2.winner_side, 1 - ref.winner_side);
            assert_true(m2.x1_m == -m1.x1_m);
            replayed += m1.runs > 1;
            tow_match_result_free(&m1);
            tow_match_result_free(&m2);
        }
        tow_muscle_free(&a);
        tow_muscle_free(&b);
    }
    assert_true(built >= 10);
    assert_int_equal(replayed, built); /* |x(1)| < 1e-5 m is within the first run's bound */
}

/* Ordinary matches far from the band are decided by their first run, with
 * the a priori bound of the default tolerance (1.35e-4 m at rtol 3e-8 up to
 * 300 steps, in proportion to the steps above). */
static void far_matches_are_decided_once(void **state)
{
    (void)state;
    rnd_state r = {99};
    int once = 0;
    for (int k = 0; k < 30; k++) {
        tow_muscle a, b;
        random_legal_muscle(&a, "a", &r);
        random_legal_muscle(&b, "b", &r);
        tow_bracket_entry ea, eb;
        ref_entry(&ea, &a, "a", 1);
        ref_entry(&eb, &b, "b", 2);
        tow_match_result m;
        tow_match_play(&ea, &eb, 0, &m);
        if (fabs(m.x1_m) > 1e-3) {
            assert_int_equal(m.runs, 1);
            assert_true(m.certain);
            assert_true(m.decided_rtol == 3e-8);
            /* the bound bounds: the reference at rtol 1e-12 is within it */
            tow_match_result ref = reference(&ea, &eb);
            assert_true(fabs(m.x1_m - ref.x1_m) <= m.x1_bound_m);
            assert_int_equal(m.winner_side, ref.winner_side);
            assert_true(m.x1_bound_m >= 1.35e-4 - 1e-18); /* README: 1.35e-4 m at 3e-8 */
            once++;
        }
        tow_match_result_free(&m);
        tow_muscle_free(&a);
        tow_muscle_free(&b);
    }
    assert_true(once >= 25);
}

/* The sample entries and the house muscle: every one of the 55 pairs
 * simulates at the first attempt (a spline excitation starting at 0 once
 * made a clamp crossing at t = 5e-324 a stop time, which every solver
 * refused), and is decided by it unless it is within its bound of the band. */
static void sample_entries_never_fail(void **state)
{
    (void)state;
    static const char *names[] = {"alternator", "early_bird", "feather", "longfiber",
                                  "pennate30", "quickfire", "slowtwitch", "spline_pulse",
                                  "sprinter", "steady"};
    tow_muscle m[11];
    tow_bracket_entry e[11];
    for (int i = 0; i < 11; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s.msl", TOW_SOURCE_ROOT,
                 i < 10 ? names[i] : "constraints/house");
        if (i < 10)
            snprintf(path, sizeof path, "%s/entries/%s.msl", TOW_SOURCE_ROOT, names[i]);
        tow_msl_file f;
        tow_diag_list d = {0};
        assert_int_equal(tow_msl_read(path, &f, &d), 0);
        assert_int_equal(tow_model_build(&f.muscles[0], &m[i], &d), 0);
        tow_msl_free(&f);
        tow_diag_free(&d);
        ref_entry(&e[i], &m[i], i < 10 ? names[i] : "house", i + 1);
    }
    for (int i = 0; i < 11; i++)
        for (int j = i + 1; j < 11; j++) {
            tow_match_result r;
            tow_match_play(&e[i], &e[j], 0, &r);
            assert_true(r.ok);
            assert_false(r.replayed);
            assert_true(r.runs == 1 || fabs(fabs(r.x1_m) - TOW_MATCH_TIE_X_M) <=
                                           tow_match_bound_m(3e-8, r.steps));
            tow_match_result_free(&r);
        }
    for (int i = 0; i < 11; i++)
        tow_muscle_free(&m[i]);
}

/* Regression, issue 17: x(1) of an exact zero in a mirrored match printed
 * as -0.0 in results.json and -0.000 mm in bracket.txt. Two different
 * muscles that never pull (no excitation, slack tendons) leave the block at
 * exactly 0; in both orientations x1, its velocity and integral are +0. */
static void exact_zero_is_positive(void **state)
{
    (void)state;
    tow_muscle a, b;
    fixture_muscle(&a, "a", 300, 0.1, 0.25, 0, 5, 0.015, 0.05, TOW_FN_STEP, NULL, NULL, 0);
    fixture_muscle(&b, "b", 200, 0.08, 0.26, 10, 4, 0.012, 0.045, TOW_FN_STEP, NULL, NULL, 0);
    tow_bracket_entry ea, eb;
    ref_entry(&ea, &a, "a", 1);
    ref_entry(&eb, &b, "b", 2);
    for (int side = 0; side < 2; side++) {
        tow_match_result m;
        play_from(side, &ea, &eb, &m);
        assert_true(m.x1_m == 0.0 && !signbit(m.x1_m));
        assert_true(!signbit(m.x_dot1_m_s) && !signbit(m.x_integral_m_s));
        assert_true(!signbit(tow_match_pull_m(&m, 0)) && !signbit(tow_match_pull_m(&m, 1)));
        tow_match_result_free(&m);
    }
    tow_muscle_free(&a);
    tow_muscle_free(&b);
}

/* A muscle whose state cannot be simulated (damping 0: the force-velocity
 * inverse divides by it, so its fiber velocity is not a number from the
 * first evaluation; no rules file allows it, the engine must still cope).
 * Every attempt fails (ERK, ERK tighter, CVODE BDF); the engine knows it
 * was that muscle, and it loses, from either side. Before, the failure made
 * a tie decided by the smaller excitation integral, which it had. */
static void failure_loses_for_the_side_that_caused_it(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.6}, u[] = {0.0, 0.2};
    tow_muscle broken, house;
    fixture_muscle(&broken, "broken", 300, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 2);
    broken.damping_norm = 0.0;
    tow_muscle_update_derived(&broken);
    fixture_house(&house, "house");
    tow_bracket_entry eb, eh;
    ref_entry(&eb, &broken, "broken", 1); /* even the better seed */
    ref_entry(&eh, &house, "house", 2);
    for (int side = 0; side < 2; side++) {
        tow_match_result m;
        play_from(side, &eb, &eh, &m);
        assert_false(m.ok);
        assert_true(m.replayed);
        assert_int_equal(m.runs, 3);
        assert_non_null(m.failure);
        assert_int_equal(m.failure_rule,
                         side == 0 ? TOW_MATCH_FAILED_LEFT_LOSES : TOW_MATCH_FAILED_RIGHT_LOSES);
        assert_int_equal(m.winner_side, side == 0 ? 1 : 0);
        assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_FAILURE);
        assert_true(tow_match_pull_m(&m, side) == -TOW_SUPPORT_GAP_M);
        assert_true(tow_match_pull_m(&m, 1 - side) == TOW_SUPPORT_GAP_M);
        assert_string_equal(tow_match_tiebreak_name(m.tiebreak), "failure");
        tow_match_result_free(&m);
    }
    tow_muscle_free(&broken);
    tow_muscle_free(&house);
}

/* A qualifying pull that cannot be simulated ranks last, below entries that
 * lose to the house muscle (before: counted as 0 m, above every loss). */
static void failed_qualifying_pull_ranks_last(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.7}, u[] = {0.0, 0.3};
    tow_muscle m[4], house;
    for (int i = 0; i < 3; i++) /* weak: each loses to the house */
        fixture_muscle(&m[i], "weak", 100 + 20 * i, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP,
                       t, u, 2);
    fixture_muscle(&m[3], "broken", 300, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 2);
    m[3].damping_norm = 0.0;
    tow_muscle_update_derived(&m[3]);
    fixture_house(&house, "house");
    tow_bracket_entry e[4], eh;
    const char *ids[4] = {"a_weak", "b_weak", "c_weak", "d_broken"};
    for (int i = 0; i < 4; i++)
        ref_entry(&e[i], &m[i], ids[i], 0);
    ref_entry(&eh, &house, "house", 0);
    eh.reference = 1;
    tow_bracket_seeding how = {.kind = TOW_BRACKET_SEEDING_PULL};
    tow_bracket_run_options run = {.threads = 1, .play = tow_match_play_fn};
    int order[4];
    tow_diag_list d = {0};
    assert_int_equal(tow_bracket_seed(e, 4, &how, &eh, &run, order, &d), 0);
    for (int i = 0; i < 3; i++)
        assert_true(e[i].qualifying_pull_m < 0.0);
    assert_int_equal(e[3].seed, 4);
    assert_int_equal(order[3], 3);
    assert_true(d.count >= 1); /* a warning says so */
    tow_diag_free(&d);
    for (int i = 0; i < 4; i++)
        tow_muscle_free(&m[i]);
    tow_muscle_free(&house);
    tow_match_thread_done();
}

/* Issue 22's seeding reproducer: copies of one design and a copy whose
 * pulse starts 3 ns later. Its qualifying pull is about 1e-12 m larger,
 * which made it seed 1 (and the bye) by rounding, while the run's own bound
 * was 1.35e-4 m. Now the pulls are replayed until they are certainly within
 * 1e-6 m of each other: one group of equal pulls, ordered by lot, so the
 * trim's seed follows the draw seed, and over a few draws it is not always
 * the best; the same draw seed always draws the same. */
static void equal_pulls_are_certified_and_drawn_by_lot(void **state)
{
    (void)state;
    enum { N = 5 };
    static const double t[] = {0.0, 0.3}, u[] = {0.0, 0.9};
    static const double tt[] = {0.0, 0.300000003}, ut[] = {0.0, 0.9};
    tow_muscle m[N], house;
    for (int i = 0; i < N - 1; i++)
        fixture_muscle(&m[i], "copy", 300, 0.1, 0.2, 5, 5, 0.012, 0.048, TOW_FN_STEP, t, u, 2);
    fixture_muscle(&m[N - 1], "trim", 300, 0.1, 0.2, 5, 5, 0.012, 0.048, TOW_FN_STEP, tt, ut, 2);
    fixture_house(&house, "house");
    tow_bracket_entry e[N], eh;
    static const char *ids[N] = {"a", "b", "c", "d", "trim"};
    for (int i = 0; i < N; i++) {
        ref_entry(&e[i], &m[i], ids[i], 0);
        /* the files differ only by their muscle name: distinct contents */
        snprintf(e[i].sha256, sizeof e[i].sha256, "%064d", i);
    }
    ref_entry(&eh, &house, "house", 0);
    eh.reference = 1;
    tow_bracket_run_options run = {.threads = 2, .play = tow_match_play_fn};
    int best[N] = {0}, order[N], again[N];
    for (uint64_t draw = 0; draw < 8; draw++) {
        tow_bracket_seeding how = {.kind = TOW_BRACKET_SEEDING_PULL, .draw_seed = draw};
        assert_int_equal(tow_bracket_seed(e, N, &how, &eh, &run, order, NULL), 0);
        for (int i = 0; i < N; i++) {
            assert_int_equal(e[i].lot_group, 1);
            assert_int_equal(e[i].lot_among, N);
            for (int j = 0; j < N; j++)   /* certainly equal (SPEC 5: within 1e-6 m) */
                assert_true(fabs(e[i].qualifying_pull_m - e[j].qualifying_pull_m) +
                                e[i].qualifying_pull_bound_m + e[j].qualifying_pull_bound_m <=
                            TOW_BRACKET_PULL_EQUAL_M);
        }
        assert_true(e[N - 1].qualifying_pull_m != e[0].qualifying_pull_m); /* not the same run */
        best[order[0]]++;
        assert_int_equal(tow_bracket_seed(e, N, &how, &eh, &run, again, NULL), 0);
        assert_memory_equal(order, again, sizeof order);
    }
    assert_true(best[N - 1] < 8);   /* the trim is not seed 1 whatever the draw */
    int winners = 0;
    for (int i = 0; i < N; i++)
        winners += best[i] > 0;
    assert_true(winners >= 2);
    for (int i = 0; i < N; i++)
        tow_muscle_free(&m[i]);
    tow_muscle_free(&house);
    tow_match_thread_done();
}

/* Muscles that never pull (tow_muscle_never_pulls): fibers beyond the
 * active range at slack (l0 6 cm on a 30 cm path with a 19 cm tendon:
 * l~ = 1.83, where the default fAL is at most 0), a tendon longer than the
 * path (fiber at its floor), no excitation at all, or only zeros. (At
 * l~ = 4 the default curve's extrapolation is positive again: that fiber
 * pulls, weakly.) Two of them leave the block at rest,
 * x(t) = 0 exactly, which the tightest run shows as well; the tie is then
 * certain from the first run (it used to take two replays and stay
 * uncertain: a bound can never shrink to an exact 0). A muscle that pulls,
 * or passive force, is none of them. */
static void ties_of_muscles_that_never_pull_are_exact(void **state)
{
    (void)state;
    static const double t_on[] = {0, 0.2}, u_on[] = {1, 1};
    static const double t_off[] = {0, 0.5}, u_off[] = {0, 0};
    enum { N = 4 };
    tow_muscle m[N + 1];
    fixture_muscle(&m[0], "beyond", 900, 0.06, 0.19, 0, 5, 0.01, 0.04, TOW_FN_STEP, t_on, u_on, 2);
    fixture_muscle(&m[1], "slack", 900, 0.10, 0.32, 10, 5, 0.01, 0.04, TOW_FN_STEP, t_on, u_on, 2);
    fixture_muscle(&m[2], "none", 350, 0.10, 0.20, 0, 5, 0.015, 0.05, TOW_FN_STEP, NULL, NULL, 0);
    fixture_muscle(&m[3], "zeros", 350, 0.10, 0.20, 0, 5, 0.015, 0.05, TOW_FN_STEP, t_off, u_off, 2);
    fixture_house(&m[N], "house");
    const double path = TOW_PATH_LENGTH_M;
    double l_beyond = tow_initial_fiber_length_norm(&m[0], path, 0);
    assert_true(l_beyond > 1.62 && l_beyond < 2.0); /* fAL <= 0 there */
    assert_true(tow_initial_fiber_length_norm(&m[1], path, 0) == m[1].fiber_length_min_norm);
    for (int i = 0; i < N; i++) {
        assert_true(tow_muscle_never_pulls(&m[i], path, 0, 1.0));
        assert_false(tow_muscle_never_pulls(&m[i], path, 1, 1.0)); /* passive force on */
    }
    assert_false(tow_muscle_never_pulls(&m[N], path, 0, 1.0));
    assert_true(tow_muscle_never_pulls(&m[N], path, 0, 0.5)); /* the house is off until 0.5 s */
    tow_muscle far;
    fixture_muscle(&far, "far", 900, 0.05, 0.10, 0, 5, 0.01, 0.04, TOW_FN_STEP, t_on, u_on, 2);
    assert_true(tow_initial_fiber_length_norm(&far, path, 0) == 4.0);
    assert_false(tow_muscle_never_pulls(&far, path, 0, 1.0));
    tow_muscle_free(&far);

    static const char *ids[N + 1] = {"beyond", "slack", "none", "zeros", "house"};
    tow_bracket_entry e[N + 1];
    for (int i = 0; i <= N; i++)
        ref_entry(&e[i], &m[i], ids[i], i + 1);
    tow_sim_options tight;
    tow_match_sim_options(&tight, 0);
    tight.rtol = 1e-12;
    tight.atol_x_m = 1e-14;
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            if (i == j)
                continue;
            tow_sim_result res;
            assert_int_equal(tow_simulate(&m[i], &m[j], &tight, &res, NULL), 0);
            assert_true(res.x_final_m == 0.0 && res.x_integral_m_s == 0.0);
            assert_true(res.peak_force_N[0] == 0.0 && res.peak_force_N[1] == 0.0);
            tow_sim_result_free(&res);
            tow_match_result ref = reference(&e[i], &e[j]), got;
            tow_match_play(&e[i], &e[j], 0, &got);
            assert_int_equal(got.runs, 1);
            assert_true(got.certain);
            assert_true(got.x1_m == 0.0 && got.x_integral_m_s == 0.0);
            assert_true(got.x1_bound_m == 0.0);
            assert_int_equal(got.winner_side, ref.winner_side);
            assert_int_equal(got.tiebreak, ref.tiebreak);
            assert_true(got.tiebreak == TOW_MATCH_TIEBREAK_EXCITATION ||
                        got.tiebreak == TOW_MATCH_TIEBREAK_SEED);
            tow_match_result_free(&ref);
            tow_match_result_free(&got);
        }
        /* against a muscle that pulls: an ordinary match */
        tow_match_result got;
        tow_match_play(&e[i], &e[N], 0, &got);
        assert_true(got.x1_m > 1e-3 && got.x1_bound_m > 0.0);
        tow_match_result_free(&got);
    }
    for (int i = 0; i <= N; i++)
        tow_muscle_free(&m[i]);
}

/* The certainty test itself, on numbers: the verdict stands only when the
 * whole interval x1 +- bound is on one side of each band edge. */
static void certainty_of_a_verdict(void **state)
{
    (void)state;
    /* wins */
    assert_true(tow_match_verdict_certain(-2e-6, 0.9e-6, 0.0, 0.0));
    assert_false(tow_match_verdict_certain(-2e-6, 1.1e-6, 0.0, 0.0));
    assert_true(tow_match_verdict_certain(0.3, 1e-5, 0.0, 0.0));
    /* ties: then the x integral's dead band (SPEC 5: 1e-6 m s) */
    assert_true(tow_match_verdict_certain(0.0, 0.5e-6, 1e-3, 1e-4));
    assert_false(tow_match_verdict_certain(0.0, 0.5e-6, 1e-3, 2e-3));
    assert_true(tow_match_verdict_certain(0.0, 0.5e-6, 0.0, 0.5e-9));
    assert_false(tow_match_verdict_certain(0.9e-6, 0.2e-6, 1e-3, 1e-6));
    assert_true(tow_match_verdict_certain(0.0, 1e-7, 1.5e-6, 0.4e-6));  /* certainly outside */
    assert_false(tow_match_verdict_certain(0.0, 1e-7, 1.2e-6, 0.4e-6)); /* straddles 1e-6 */
    assert_true(tow_match_verdict_certain(0.0, 1e-7, 5e-7, 4e-7));      /* certainly inside */
    assert_true(tow_match_verdict_certain(0.0, 1e-7, -5e-7, 4e-7));
}

/* SPEC 5's tie chain on hand-made numbers: x(1) = 0, the x integral
 * +3e-5 m s (the block spent more of the match on the right), excitation
 * integrals 0.3 s (left) and 0.4 s (right). The x integral comes first:
 * the right wins. (Swapped, the excitation would give it to the left.)
 * Then each band: 1e-6 m s for the x integral, 1e-6 s for the excitation
 * integrals, then the better seed. */
static void tie_break_order_and_bands_of_spec(void **state)
{
    (void)state;
    tow_bracket_entry l, r;
    ref_entry(&l, NULL, "l", 2);
    ref_entry(&r, NULL, "r", 1);
    tow_match_result m;
    memset(&m, 0, sizeof m);
    m.ok = 1;
    m.x1_m = 0.0;
    m.x_integral_m_s = 3e-5;
    m.excitation_integral_s[0] = 0.3;
    m.excitation_integral_s[1] = 0.4;
    tow_match_decide(&m, &l, &r);
    assert_int_equal(m.winner_side, 1);
    assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_X_INTEGRAL);
    /* within the x integral's band (|integral| <= 1e-6 m s): the excitation */
    m.x_integral_m_s = 0.9e-6;
    tow_match_decide(&m, &l, &r);
    assert_int_equal(m.winner_side, 0);
    assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_EXCITATION);
    m.x_integral_m_s = -1.1e-6; /* outside it, on the left */
    tow_match_decide(&m, &l, &r);
    assert_int_equal(m.winner_side, 0);
    assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_X_INTEGRAL);
    /* excitation integrals 0.9e-6 s apart are equal: the better seed (right) */
    m.x_integral_m_s = 0.0;
    m.excitation_integral_s[1] = 0.3 + 0.9e-6;
    tow_match_decide(&m, &l, &r);
    assert_int_equal(m.winner_side, 1);
    assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_SEED);
    m.excitation_integral_s[1] = 0.3 + 1.1e-6; /* 1.1e-6 s: the left is more economical */
    tow_match_decide(&m, &l, &r);
    assert_int_equal(m.winner_side, 0);
    assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_EXCITATION);
}

/* Issue 22's reproducer: `zed`, the house muscle with its excitation step
 * at 0.500000003 s instead of 0.5 s, against copies of the house muscle.
 * zed is physically no stronger (x(1) about 1.6e-10 m, within the tie band)
 * and its excitation integral is 3e-9 s smaller: it won every match by
 * excitation_integral when the band was 1e-9 s. A difference no student can
 * see decides nothing: the tie goes to the better seed, whichever side zed
 * plays, and the verdict is certified (replayed until the x integral is
 * certainly inside its 1e-6 m s band). */
static void nanosecond_trim_buys_no_economy(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.500000003}, u[] = {0.0, 1.0};
    tow_muscle zed, copy;
    fixture_muscle(&zed, "zed", 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 2);
    fixture_house(&copy, "house");
    assert_true(fabs(tow_muscle_excitation_integral(&copy, 0, 1) -
                     tow_muscle_excitation_integral(&zed, 0, 1) - 3e-9) < 1e-12);
    for (int zed_seed = 1; zed_seed <= 2; zed_seed++) {
        tow_bracket_entry ez, ec;
        ref_entry(&ez, &zed, "zed", zed_seed);
        ref_entry(&ec, &copy, "copy", 3 - zed_seed);
        for (int side = 0; side < 2; side++) {
            tow_match_result m;
            play_from(side, &ez, &ec, &m);
            int zed_side = side;
            assert_true(m.ok);
            assert_true(fabs(m.x1_m) < 1e-9);
            assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_SEED);
            assert_int_equal(m.winner_side == zed_side, zed_seed == 1);
            assert_true(m.certain);
            assert_false(m.exact_tie);          /* not the same physics */
            assert_true(m.runs >= 2);            /* 1.35e-4 m of bound first */
            assert_true(fabs(m.x_integral_m_s) + m.x_integral_bound_m_s <=
                        TOW_MATCH_TIE_X_INTEGRAL_M_S);
            tow_match_result_free(&m);
        }
    }
    tow_muscle_free(&zed);
    tow_muscle_free(&copy);
}

/* Identical entries (the normal case: `tow design` gives every student the
 * same muscle) tie certainly in one run: the same physics under other
 * names, x(t) = 0 exactly. So does a muscle whose file differs only beyond
 * the match (an excitation point at 1.5 s): the run stays at x = 0 bit for
 * bit. Issue 22: each such match took three runs and stayed uncertain. */
static void identical_entries_tie_certainly_in_one_run(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.5, 1.5}, u[] = {0.0, 1.0, 1.0};
    tow_muscle a, b, later;
    fixture_house(&a, "alice");
    fixture_house(&b, "bob");
    fixture_muscle(&later, "later", 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 3);
    assert_true(tow_entry_same_physics(&a, &b));
    assert_false(tow_entry_same_physics(&a, &later));
    tow_bracket_entry ea, eb, el;
    ref_entry(&ea, &a, "alice", 2);
    ref_entry(&eb, &b, "bob", 1);
    ref_entry(&el, &later, "later", 3);
    const tow_bracket_entry *pairs[2][2] = {{&ea, &eb}, {&ea, &el}};
    for (int p = 0; p < 2; p++)
        for (int side = 0; side < 2; side++) {
            tow_match_result m;
            play_from(side, pairs[p][0], pairs[p][1], &m);
            assert_int_equal(m.runs, 1);
            assert_true(m.certain && m.exact_tie);
            assert_true(m.x1_m == 0.0 && m.x_integral_m_s == 0.0 && m.x1_bound_m == 0.0);
            assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_SEED);
            /* the better seed: bob against alice, alice against later */
            assert_int_equal(m.winner_side, p == 0 ? 1 - side : side);
            tow_match_result_free(&m);
        }
    /* a qualifying-pull style replay request changes nothing for them */
    tow_match_result m;
    tow_match_play_replayed(&ea, &eb, 0, 2, &m);
    assert_int_equal(m.runs, 1);
    tow_match_result_free(&m);
    tow_muscle_free(&a);
    tow_muscle_free(&b);
    tow_muscle_free(&later);
}

/* Issue 27: a replay certifies the first run's numbers. Two house muscles
 * (350 and 354 N) with 1000-point linear toggles (0/1 every 1 ms): x(1) is
 * about 2.5e-4 m, inside the first run's a priori bound (15 rtol N, over
 * 4e-3 m for its ~10,000 steps), so the match is replayed; the replay's
 * bound plus how far it moved x(1) certifies the first run, whose numbers
 * the match keeps bit for bit, with an honest bound (against rtol 1e-12)
 * far below the a priori one. The toggles' 999 kinks are continuous: no
 * solver restart at any. */
static void a_replay_certifies_the_first_run(void **state)
{
    (void)state;
    double t[1000], u[1000];
    for (int k = 0; k < 1000; k++) {
        t[k] = k / 1000.0;
        u[k] = k % 2;
    }
    tow_muscle a, b;
    fixture_muscle(&a, "h350", 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_LINEAR, t, u, 1000);
    fixture_muscle(&b, "h354", 354, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_LINEAR, t, u, 1000);
    tow_bracket_entry ea, eb;
    ref_entry(&ea, &a, "h350", 1);
    ref_entry(&eb, &b, "h354", 2);
    tow_sim_options o;
    tow_match_sim_options(&o, 0);
    tow_sim_result first;
    assert_int_equal(tow_simulate(&a, &b, &o, &first, NULL), 0);
    assert_int_equal(first.restarts, 0);
    double prior_m = tow_match_bound_m(o.rtol, first.steps);
    assert_true(fabs(first.x_final_m) + TOW_MATCH_TIE_X_M < prior_m); /* not certain alone */
    tow_match_result ref = reference(&ea, &eb), m;
    tow_match_play(&ea, &eb, 0, &m);
    assert_true(m.runs >= 2 && m.certain);
    assert_int_equal(m.winner_side, ref.winner_side);
    assert_true(m.decided_rtol == o.rtol);
    assert_true(m.x1_m == first.x_final_m && m.x_integral_m_s == first.x_integral_m_s);
    assert_true(fabs(m.x1_m - ref.x1_m) <= m.x1_bound_m);
    assert_true(m.x1_bound_m < 0.1 * prior_m);
    tow_match_result_free(&m);
    tow_sim_result_free(&first);
    tow_muscle_free(&a);
    tow_muscle_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(wrong_winner_near_the_band),
        cmocka_unit_test(wrong_winner_of_a_999_point_entry),
        cmocka_unit_test(near_ties_have_the_reference_winner),
        cmocka_unit_test(far_matches_are_decided_once),
        cmocka_unit_test(sample_entries_never_fail),
        cmocka_unit_test(exact_zero_is_positive),
        cmocka_unit_test(failure_loses_for_the_side_that_caused_it),
        cmocka_unit_test(failed_qualifying_pull_ranks_last),
        cmocka_unit_test(certainty_of_a_verdict),
        cmocka_unit_test(ties_of_muscles_that_never_pull_are_exact),
        cmocka_unit_test(tie_break_order_and_bands_of_spec),
        cmocka_unit_test(nanosecond_trim_buys_no_economy),
        cmocka_unit_test(identical_entries_tie_certainly_in_one_run),
        cmocka_unit_test(equal_pulls_are_certified_and_drawn_by_lot),
        cmocka_unit_test(a_replay_certifies_the_first_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
