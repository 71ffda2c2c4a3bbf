/* test_contact.c - contact modes without chatter (issue 17): the fiber floor
 * and the supports, entered and left by conditions that cannot re-trigger
 * at one state, so no legal entry reaches the engine's event or step caps. */
#include "testutil.h"
#include "engine_fixture.h"
#include "random_entry.h"
#include "tow_bracket.h"

#include <stdlib.h>

#define FIX TOW_SOURCE_ROOT "/tests/msl"
#define ENTRIES TOW_SOURCE_ROOT "/entries"

/* Read a file with one muscle and build its model. */
static void load_one(const char *path, tow_muscle *m)
{
    tow_msl_file f;
    tow_diag_list d = {0};
    assert_int_equal(tow_msl_read(path, &f, &d), 0);
    assert_int_equal(f.muscle_count, 1);
    assert_int_equal(tow_model_build(&f.muscles[0], m, &d), 0);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

/* A muscle of at most F0 newtons moves a 20 kg block by at most
 * F0 T^2 / (2 m) in T seconds: whatever it does, x(1) stays within that of
 * the opponent's pull alone. */
static double force_bound_m(double F0) { return F0 * 1.0 / (2.0 * TOW_BLOCK_MASS_KG); }

/* Regression, issue 17: the "ghost" (tests/msl/ghost_floor.msl, 0.001 N)
 * against entries/steady.msl stopped with "more than 10000 events" at the
 * default tolerance and at the replay's tighter ones, and the failure rule
 * made the 0.001 N muscle win. Now every tolerance and both solvers finish,
 * in both orientations, within 2.5e-5 m of steady pulling alone. */
static void ghost_entry_finishes(void **state)
{
    (void)state;
    tow_muscle ghost, steady;
    load_one(FIX "/ghost_floor.msl", &ghost);
    load_one(ENTRIES "/steady.msl", &steady);
    tow_sim_options o;
    tow_sim_options_default(&o);
    o.passive_on = 0;
    o.sample_interval_s = 0;
    tow_sim_result alone, r;
    o.rtol = 1e-10;
    o.atol_x_m = 1e-12;
    assert_int_equal(tow_simulate(NULL, &steady, &o, &alone, NULL), 0);
    assert_true(alone.x_final_m > 0.1); /* steady alone pulls the block 10+ cm right */
    const double rtol[] = {3e-8, 3e-10, 1e-12};
    for (int solver = 0; solver < 2; solver++)
        for (int k = 0; k < 3; k++) {
            if (solver == 1 && k == 2)
                continue; /* BDF at 1e-12 takes minutes (README) */
            o.solver = solver ? TOW_SOLVER_BDF : TOW_SOLVER_ERK;
            o.rtol = rtol[k];
            o.atol_x_m = rtol[k] / 100.0;
            assert_int_equal(tow_simulate(&ghost, &steady, &o, &r, NULL), 0);
            assert_true(r.ok);
            assert_close(r.x_final_m, alone.x_final_m, force_bound_m(0.001));
            assert_int_equal(tow_simulate(&steady, &ghost, &o, &r, NULL), 0);
            assert_close(r.x_final_m, -alone.x_final_m, force_bound_m(0.001));
        }
    /* As a tournament match: decided by the simulation, steady wins outright. */
    tow_bracket_entry eg = {0}, es = {0};
    snprintf(eg.id, sizeof eg.id, "ghost");
    snprintf(es.id, sizeof es.id, "steady");
    eg.muscle = &ghost;
    es.muscle = &steady;
    tow_match_result m;
    tow_match_play(&eg, &es, 0, &m);
    assert_true(m.ok);
    assert_false(m.replayed);
    assert_int_equal(m.winner_side, 1);
    assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_NONE);
    tow_match_result_free(&m);
    tow_muscle_free(&ghost);
    tow_muscle_free(&steady);
}

/* Ghosts of every kind: tiny forces, the tendon slack length within a few
 * hundred ulps of where the fiber at its floor meets slack (either side),
 * pennation at the limits, trains of up to 999 tiny step excitations. Each
 * finishes against each sample-like opponent, with no more mode changes than
 * two per excitation interval (one floor cycle each), and within the force
 * bound of the opponent alone. */
static void ghosts_do_not_chatter(void **state)
{
    (void)state;
    rnd_state r = {17017};
    tow_muscle opp;
    fixture_house(&opp, "house");
    tow_sim_options o;
    tow_sim_options_default(&o);
    o.passive_on = 0;
    o.sample_interval_s = 0;
    tow_sim_result alone;
    assert_int_equal(tow_simulate(NULL, &opp, &o, &alone, NULL), 0);
    static double t[999], u[999];
    for (int trial = 0; trial < 24; trial++) {
        double l0 = rnd_uniform(&r, 0.05, 0.2), alpha = trial % 2 ? 30.0 : rnd_uniform(&r, 0, 30);
        double h = sin(alpha * M_PI / 180.0);
        double lmin = fmax(0.01, h / sqrt(1.0 - 0.01));
        double crit = TOW_PATH_LENGTH_M - 0.1 * lmin * l0; /* fiber at floor meets slack */
        if (h <= 0.0)
            crit = TOW_PATH_LENGTH_M - lmin * l0;
        double ulps = floor(rnd_uniform(&r, -300, 300));
        double lsT = crit + ulps * (nextafter(crit, 1.0) - crit);
        double lo = pow(10.0, rnd_uniform(&r, -13, -6)), hi = lo * rnd_uniform(&r, 1.5, 10);
        int n = 2 + (int)rnd_uniform(&r, 0, 998);
        double period = rnd_uniform(&r, 0.8, 1.0) / n;
        for (int k = 0; k < n; k++) {
            t[k] = k == 0 ? 0.0 : 0.01 + (k - 1) * period;
            u[k] = k % 2 ? hi : lo;
        }
        tow_muscle g;
        double F0 = pow(10.0, rnd_uniform(&r, -3, 0));
        fixture_muscle(&g, "ghost", F0, l0, lsT, alpha, 10, 0.0106, 0.0406, TOW_FN_STEP, t, u, n);
        tow_sim_result res;
        assert_int_equal(tow_simulate(&g, &opp, &o, &res, NULL), 0);
        assert_true(res.events <= 2 * (long)n);
        assert_close(res.x_final_m, alone.x_final_m, force_bound_m(F0));
        tow_muscle_free(&g);
    }
    tow_muscle_free(&opp);
}

/* Regression, issue 17 (the adversarial search's worst pair for the
 * certification bound): a legal 700 N muscle, 5 cm fibers at 30 deg, whose
 * tendon goes taut while the block coasts; the solver's step had grown to
 * tens of ms and one step across the tendon's kink put x(1) 2.3e-4 m off
 * (2e-3 m when the fiber then dipped 3.3 % below its floor unseen). At the
 * default tolerance x(1) is now within 1e-6 m of rtol 1e-12, and the fiber
 * never goes below its floor. */
static void tendon_going_taut_in_a_long_step(void **state)
{
    (void)state;
    static const double tl[] = {0.0, 0.65593532815895739}, ul[] = {0.4995, 0.4995};
    static const double tr[] = {0.0, 1e-9}, ur[] = {0.0, 0.2519858035398177};
    tow_muscle a, b;
    fixture_muscle(&a, "left", 0.019228356718045514, 0.19907587909113911, 0.348125, 0,
                   1.0 / 0.19993051278633772, 0.02, 0.05994988705100357, TOW_FN_NATURAL_CUBIC,
                   tl, ul, 2);
    fixture_muscle(&b, "right", 699.9999993, 0.05, 0.26607877683283865, 30,
                   1.0 / 0.38888736500998961, 0.01, 0.04, TOW_FN_NATURAL_CUBIC, tr, ur, 2);
    tow_sim_options o;
    tow_sim_options_default(&o);
    o.passive_on = 0;
    o.sample_interval_s = 0.0005;
    tow_sim_result def, ref;
    assert_int_equal(tow_simulate(&a, &b, &o, &def, NULL), 0);
    o.rtol = 1e-12;
    o.atol_x_m = 1e-14;
    o.sample_interval_s = 0;
    assert_int_equal(tow_simulate(&a, &b, &o, &ref, NULL), 0);
    assert_true(ref.x_final_m > 0.0711 && ref.x_final_m < 0.0712);
    assert_close(def.x_final_m, ref.x_final_m, 1e-6);
    double floor_m = b.fiber_length_min_norm * b.optimal_fiber_length_m;
    for (int k = 0; k < def.trajectory.count; k++)
        assert_true(def.trajectory.rows[k].fiber_length_m[1] >= floor_m * (1.0 - 1e-9));
    tow_sim_result_free(&def);
    tow_muscle_free(&a);
    tow_muscle_free(&b);
}

/* The block never passes a support, also when it leaves one and comes back:
 * random strong (not legal) pairs driven into the left support, one pulling
 * back from the right, sampled every 0.1 ms. */
static void block_never_passes_a_support(void **state)
{
    (void)state;
    rnd_state r = {300300};
    int hits = 0;
    for (int trial = 0; trial < 40; trial++) {
        double t1[] = {0.0, rnd_uniform(&r, 0.3, 0.6)}, u1[] = {1.0, 0.0};
        double t2[] = {0.0, rnd_uniform(&r, 0.3, 0.9)}, u2[] = {0.0, rnd_uniform(&r, 0.5, 1.0)};
        tow_muscle a, b;
        fixture_muscle(&a, "a", rnd_uniform(&r, 2000, 8000), 0.2, 0.1, 0, 10, 0.01, 0.04,
                       TOW_FN_STEP, t1, u1, 2);
        fixture_muscle(&b, "b", rnd_uniform(&r, 100, 2000), 0.15, rnd_uniform(&r, 0.3, 0.5), 0,
                       5, 0.01, 0.04, TOW_FN_STEP, t2, u2, 2);
        tow_sim_options o;
        tow_sim_options_default(&o);
        o.passive_on = 0;
        o.sample_interval_s = 1e-4;
        tow_sim_result res;
        assert_int_equal(tow_simulate(&a, &b, &o, &res, NULL), 0);
        hits += res.support_hits > 0;
        for (int k = 0; k < res.trajectory.count; k++)
            assert_true(fabs(res.trajectory.rows[k].x_m) <= TOW_SUPPORT_GAP_M);
        assert_true(res.events <= 4 * (res.support_hits + 1));
        tow_sim_result_free(&res);
        tow_muscle_free(&a);
        tow_muscle_free(&b);
    }
    assert_true(hits >= 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ghost_entry_finishes),
        cmocka_unit_test(ghosts_do_not_chatter),
        cmocka_unit_test(tendon_going_taut_in_a_long_step),
        cmocka_unit_test(block_never_passes_a_support),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
