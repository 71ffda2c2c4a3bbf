/* test_chain.c - the decision chain of SPEC 5 pinned by conflicts (issue 29,
 * item 1): for every pair of rules a case where the two disagree, with the
 * winner SPEC names. SPEC 5: x(1) (|x(1)| <= 1e-6 m is a tie), then the sign
 * of the x integral when it exceeds 1e-6 m s, then the smaller excitation
 * integral when the two differ by more than 1e-6 s, then the better seed
 * (drawn by lot among equal pulls); the failure rule before all of them
 * (docs/tournament.md, "Failure rule"). And the league's standings chain
 * (docs/tournament.md: points, head-to-head, total margin outside the tie
 * band, seed, id).
 *
 * The expected winners come from SPEC's rule applied to quantities known
 * without the chain: the numbers typed here; for real muscles the step
 * excitations' integrals (sums of step lengths), x(1) and the x integral
 * from the sampled trajectory (a trapezoid sum of its own, not the engine's
 * integral), muscles that cannot pull (x(t) = 0 exactly). */
#include "testutil.h"
#include "engine_fixture.h"
#include "match_reference.h"
#include "tow_bracket.h"

#include <stdlib.h>
#include <string.h>

/* ---- The chain on typed numbers, from both sides ---- */

typedef struct {
    const char *what;
    double x1_m, x_integral_m_s, exc_left_s, exc_right_s;
    tow_match_failure failure;
    int seed_left, seed_right;      /* 0: unseeded */
    int winner_side;                /* SPEC's */
    tow_match_tiebreak tiebreak;    /* SPEC's */
} chain_case;

static const chain_case cases[] = {
    /* x(1) against each later rule */
    {"x(1) left, x integral right", -2e-6, +0.05, 0.3, 0.3, TOW_MATCH_SIMULATED, 0, 0, 0,
     TOW_MATCH_TIEBREAK_NONE},
    {"x(1) right, x integral left", +2e-6, -0.05, 0.3, 0.3, TOW_MATCH_SIMULATED, 0, 0, 1,
     TOW_MATCH_TIEBREAK_NONE},
    {"x(1) left, excitation right", -1.5e-6, 0, 0.5, 0.1, TOW_MATCH_SIMULATED, 0, 0, 0,
     TOW_MATCH_TIEBREAK_NONE},
    {"x(1) right, seed left", +1.5e-6, 0, 0.3, 0.3, TOW_MATCH_SIMULATED, 1, 2, 1,
     TOW_MATCH_TIEBREAK_NONE},
    /* x(1) on its band's edge is a tie: the x integral decides */
    {"x(1) = -1e-6 m is a tie", -1e-6, +0.05, 0.3, 0.3, TOW_MATCH_SIMULATED, 0, 0, 1,
     TOW_MATCH_TIEBREAK_X_INTEGRAL},
    {"x(1) = 0.9e-6 m is a tie", 0.9e-6, -2e-6, 0.3, 0.3, TOW_MATCH_SIMULATED, 0, 0, 0,
     TOW_MATCH_TIEBREAK_X_INTEGRAL},
    /* the x integral against the excitation integral and the seed */
    {"x integral left, excitation right", 0, -2e-6, 0.5, 0.1, TOW_MATCH_SIMULATED, 2, 1, 0,
     TOW_MATCH_TIEBREAK_X_INTEGRAL},
    {"x integral right, seed left", 0, +2e-6, 0.3, 0.3, TOW_MATCH_SIMULATED, 1, 2, 1,
     TOW_MATCH_TIEBREAK_X_INTEGRAL},
    {"x integral -1e-6 m s is in its band", 0, -1e-6, 0.5, 0.1, TOW_MATCH_SIMULATED, 1, 2, 1,
     TOW_MATCH_TIEBREAK_EXCITATION},
    /* the excitation integral against the seed */
    {"excitation left, seed right", 0, 0, 0.3, 0.3 + 2e-6, TOW_MATCH_SIMULATED, 2, 1, 0,
     TOW_MATCH_TIEBREAK_EXCITATION},
    {"excitations 0.999e-6 s apart are equal", 0, 0, 0.3, 0.3 + 0.999e-6, TOW_MATCH_SIMULATED,
     2, 1, 1, TOW_MATCH_TIEBREAK_SEED},
    /* the seed against the id (unseeded entries only) */
    {"seed right against the smaller id", 0, 0, 0.3, 0.3, TOW_MATCH_SIMULATED, 2, 1, 1,
     TOW_MATCH_TIEBREAK_SEED},
    /* the failure rule against each */
    {"failure left against x(1) left", -0.2, -0.05, 0.1, 0.5, TOW_MATCH_FAILED_LEFT_LOSES, 1, 2,
     1, TOW_MATCH_TIEBREAK_FAILURE},
    {"failure right against x integral right", 0, +0.05, 0.5, 0.1, TOW_MATCH_FAILED_RIGHT_LOSES,
     2, 1, 0, TOW_MATCH_TIEBREAK_FAILURE},
    {"failure left against excitation and seed left", 0, 0, 0.1, 0.5,
     TOW_MATCH_FAILED_LEFT_LOSES, 1, 2, 1, TOW_MATCH_TIEBREAK_FAILURE},
    {"failure of no side: seed right, not x integral or excitation left", 0, -0.05, 0.1, 0.5,
     TOW_MATCH_FAILED_NO_SIDE, 2, 1, 1, TOW_MATCH_TIEBREAK_SEED},
    {"failure of no side: seed left against x(1) right", 0.2, 0.05, 0.5, 0.1,
     TOW_MATCH_FAILED_NO_SIDE, 1, 2, 0, TOW_MATCH_TIEBREAK_SEED},
};

/* The case as typed (left, right) and its mirror (sides exchanged, x
 * negated): SPEC names the same entry either way. Entries "b" on the left
 * and "a" on the right, so the id (smaller wins among unseeded) is on the
 * right when typed. */
static void decide_case(const chain_case *c, int mirrored, tow_match_result *m)
{
    tow_bracket_entry l, r;
    ref_entry(&l, NULL, mirrored ? "a" : "b", mirrored ? c->seed_right : c->seed_left);
    ref_entry(&r, NULL, mirrored ? "b" : "a", mirrored ? c->seed_left : c->seed_right);
    memset(m, 0, sizeof *m);
    double k = mirrored ? -1.0 : 1.0;
    m->ok = c->failure == TOW_MATCH_SIMULATED;
    m->x1_m = k * c->x1_m;
    m->x_integral_m_s = k * c->x_integral_m_s;
    m->excitation_integral_s[0] = mirrored ? c->exc_right_s : c->exc_left_s;
    m->excitation_integral_s[1] = mirrored ? c->exc_left_s : c->exc_right_s;
    m->failure_rule = c->failure;
    if (mirrored && c->failure == TOW_MATCH_FAILED_LEFT_LOSES)
        m->failure_rule = TOW_MATCH_FAILED_RIGHT_LOSES;
    else if (mirrored && c->failure == TOW_MATCH_FAILED_RIGHT_LOSES)
        m->failure_rule = TOW_MATCH_FAILED_LEFT_LOSES;
    tow_match_decide(m, &l, &r);
}

static void every_pair_of_rules_in_conflict(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const chain_case *c = &cases[i];
        for (int mirrored = 0; mirrored < 2; mirrored++) {
            tow_match_result m;
            decide_case(c, mirrored, &m);
            int want = mirrored ? 1 - c->winner_side : c->winner_side;
            if (m.winner_side != want || m.tiebreak != c->tiebreak)
                fail_msg("%s%s: winner side %d by %s, SPEC: %d by %s", c->what,
                         mirrored ? " (mirrored)" : "", m.winner_side,
                         tow_match_tiebreak_name(m.tiebreak), want,
                         tow_match_tiebreak_name(c->tiebreak));
            assert_true(m.margin_m == fabs(m.x1_m));
        }
    }
}

/* tow_match_mirror of a decided result is the result of the mirrored
 * match: the same entry wins by the same rule, every per-side value on the
 * other side (issue 29 item 3, on typed numbers). */
static void mirror_of_a_decided_result(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        tow_match_result a, b;
        decide_case(&cases[i], 0, &a);
        decide_case(&cases[i], 1, &b);
        a.peak_force_N[0] = 310.5;
        a.peak_force_N[1] = 290.25;
        a.x_dot1_m_s = 0.125;
        tow_match_mirror(&a);
        assert_int_equal(a.winner_side, b.winner_side);
        assert_int_equal(a.tiebreak, b.tiebreak);
        assert_int_equal(a.failure_rule, b.failure_rule);
        assert_true(a.x1_m == b.x1_m && a.x_integral_m_s == b.x_integral_m_s);
        assert_true(a.excitation_integral_s[0] == b.excitation_integral_s[0]);
        assert_true(a.excitation_integral_s[1] == b.excitation_integral_s[1]);
        assert_true(a.peak_force_N[0] == 290.25 && a.peak_force_N[1] == 310.5);
        assert_true(a.x_dot1_m_s == -0.125);
    }
}

/* ---- Real muscles ---- */

/* The house muscle's numbers (350 N, 0.1 m, 0.2 m, 0 deg, vmax 5, 15/50 ms)
 * with a step excitation of n points and a tendon slack length lsT. */
static void stepped(tow_muscle *m, const char *name, double lsT, const double *t,
                    const double *u, int n)
{
    fixture_muscle(m, name, 350, 0.1, lsT, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, n);
}

/* x(1) and the trapezoid sum of x over the sampled trajectory (1 ms). */
static void from_samples(const tow_match_result *m, double *x1, double *integral)
{
    const tow_trajectory *t = &m->trajectory;
    assert_true(t->count > 900);
    double s = 0;
    for (int i = 1; i < t->count; i++)
        s += 0.5 * (t->rows[i].x_m + t->rows[i - 1].x_m) * (t->rows[i].time_s - t->rows[i - 1].time_s);
    assert_true(fabs(t->rows[t->count - 1].time_s - 1.0) < 1e-12);
    *x1 = t->rows[t->count - 1].x_m;
    *integral = s;
}

/* x(1) against the x integral and the seed: "early" is on from 0 to 0.4 s
 * and pulls the block well onto its side, "late" is on from 0.2 to 0.6 s and
 * pulls it back over the line by t = 1 s (x(1) about 1.8 cm toward it) while
 * the block spent more of the match on early's side (x integral about
 * -0.02 m s with early on the left). Equal excitation integrals (0.4 s),
 * early the better seed: only x(1) names late, and late wins. */
static void x1_beats_x_integral_and_seed(void **state)
{
    (void)state;
    static const double te[] = {0, 0.4}, ue[] = {1, 0};
    static const double tl[] = {0, 0.2, 0.6}, ul[] = {0, 1, 0};
    tow_muscle early, late;
    stepped(&early, "early", 0.2, te, ue, 2);
    stepped(&late, "late", 0.2, tl, ul, 3);
    tow_bracket_entry ee, el;
    ref_entry(&ee, &early, "early", 1);
    ref_entry(&el, &late, "late", 2);
    for (int side = 0; side < 2; side++) {
        tow_match_result m;
        tow_match_play(side ? &el : &ee, side ? &ee : &el, 1, &m);
        assert_true(m.ok);
        double x1, integral, k = side ? -1.0 : 1.0;   /* k: + with early on the left */
        from_samples(&m, &x1, &integral);
        assert_true(k * x1 > 0.01);                    /* x(1) on late's side */
        assert_true(k * integral < -0.01);             /* more time on early's side */
        assert_close(m.x_integral_m_s, integral, 1e-5);
        assert_close(m.excitation_integral_s[0], 0.4, 1e-15);
        assert_close(m.excitation_integral_s[1], 0.4, 1e-15);
        assert_int_equal(m.winner_side, 1 - side);     /* late */
        assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_NONE);
        tow_match_result_free(&m);
    }
    tow_muscle_free(&early);
    tow_muscle_free(&late);
}

/* "late" of x1_beats_x_integral_and_seed switched on at t_s for 0.4 s
 * against early on for 0.45 s; returns x(1) at rtol 1e-12. */
static double late_at(double t_s, tow_muscle *late)
{
    const double t[] = {0, t_s, t_s + 0.4}, u[] = {0, 1, 0};
    static const double te[] = {0, 0.45}, ue[] = {1, 0};
    tow_muscle early;
    stepped(&early, "early", 0.2, te, ue, 2);
    stepped(late, "late", 0.2, t, u, 3);
    tow_bracket_entry ee, el;
    ref_entry(&ee, &early, "early", 2);
    ref_entry(&el, late, "late", 1);
    int ok;
    tow_match_result m = ref_verdict(NULL, &ee, &el, 1e-12, &ok);
    assert_true(ok);
    tow_muscle_free(&early);
    return m.x1_m;
}

/* The x integral against the excitation integral and the seed: late's
 * switch-on time bisected until x(1) = 0 within 1e-9 m (a tie, certain). The
 * block spent the match mostly on early's side (x integral about -0.026 m s),
 * late has the smaller excitation integral (0.4 s against 0.45 s) and the
 * better seed: SPEC gives the match to early, by the x integral. */
static void x_integral_beats_excitation_and_seed(void **state)
{
    (void)state;
    double lo = 0.2, hi = 0.21;           /* x(1) > 0 at 0.2 s, < 0 at 0.21 s */
    tow_muscle late;
    assert_true(late_at(lo, &late) > 0);
    tow_muscle_free(&late);
    assert_true(late_at(hi, &late) < 0);
    tow_muscle_free(&late);
    double x1 = 1;
    for (int k = 0; k < 80 && fabs(x1) > 1e-9; k++) {
        double mid = 0.5 * (lo + hi);
        x1 = late_at(mid, &late);
        tow_muscle_free(&late);
        if (x1 > 0)
            lo = mid;
        else
            hi = mid;
    }
    assert_true(fabs(x1) <= 1e-9);
    x1 = late_at(x1 > 0 ? lo : hi, &late);
    static const double te[] = {0, 0.45}, ue[] = {1, 0};
    tow_muscle early;
    stepped(&early, "early", 0.2, te, ue, 2);
    tow_bracket_entry ee, el;
    ref_entry(&ee, &early, "early", 2);
    ref_entry(&el, &late, "late", 1);
    for (int side = 0; side < 2; side++) {
        tow_match_result m;
        tow_match_play(side ? &el : &ee, side ? &ee : &el, 1, &m);
        assert_true(m.ok);
        double sx1, integral, k = side ? -1.0 : 1.0;
        from_samples(&m, &sx1, &integral);
        assert_true(fabs(m.x1_m) <= 1e-7);             /* a tie by x(1) */
        assert_true(k * integral < -0.01);             /* early's side */
        assert_close(m.excitation_integral_s[side], 0.45, 1e-12);      /* early's */
        assert_close(m.excitation_integral_s[1 - side], 0.4, 1e-12);   /* late's */
        assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_X_INTEGRAL);
        assert_int_equal(m.winner_side, side);         /* early */
        tow_match_result_free(&m);
    }
    tow_muscle_free(&early);
    tow_muscle_free(&late);
}

/* The excitation integral against the seed: two muscles whose tendons
 * (32 cm) are longer than their path (30 cm) never pull, so x(t) = 0
 * exactly and the x integral is 0; one is on from 0.5 s (0.5 s of
 * excitation), the other from 0.7 s (0.3 s) with the worse seed: the
 * smaller excitation integral wins. From 0.5000005 s (5e-7 s less) the
 * difference is inside the band: the better seed wins. */
static void excitation_beats_seed_and_its_band(void **state)
{
    (void)state;
    static const double t5[] = {0, 0.5}, t7[] = {0, 0.7}, tn[] = {0, 0.5000005},
                        u[] = {0, 1};
    tow_muscle a, b, c;
    stepped(&a, "a", 0.32, t5, u, 2);
    stepped(&b, "b", 0.32, t7, u, 2);
    stepped(&c, "c", 0.32, tn, u, 2);
    tow_bracket_entry ea, eb, ec;
    ref_entry(&ea, &a, "a", 1);
    ref_entry(&eb, &b, "b", 2);
    ref_entry(&ec, &c, "c", 2);
    const tow_bracket_entry *other[2] = {&eb, &ec};
    for (int o = 0; o < 2; o++)
        for (int side = 0; side < 2; side++) {
            tow_match_result m;
            tow_match_play(side ? other[o] : &ea, side ? &ea : other[o], 0, &m);
            assert_true(m.ok && m.x1_m == 0.0 && m.x_integral_m_s == 0.0);
            assert_close(m.excitation_integral_s[side], 0.5, 1e-15);    /* a's */
            assert_close(m.excitation_integral_s[1 - side], o == 0 ? 0.3 : 0.4999995, 1e-12);
            if (o == 0) {   /* b: 0.2 s less, the worse seed: b wins */
                assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_EXCITATION);
                assert_int_equal(m.winner_side, 1 - side);
            } else {        /* c: 5e-7 s less, within the band: a, the better seed */
                assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_SEED);
                assert_int_equal(m.winner_side, side);
            }
            tow_match_result_free(&m);
        }
    tow_muscle_free(&a);
    tow_muscle_free(&b);
    tow_muscle_free(&c);
}

/* The failure rule against x(1)'s absence, the excitation integral and the
 * seed: a muscle with damping 0 cannot be simulated (its fiber velocity
 * divides by the damping); it has the smaller excitation integral (0.08 s
 * against the house's 0.5 s) and the better seed, and loses from either
 * side. */
static void failure_beats_excitation_and_seed(void **state)
{
    (void)state;
    static const double t[] = {0.0, 0.6}, u[] = {0.0, 0.2};
    tow_muscle broken, house;
    stepped(&broken, "broken", 0.2, t, u, 2);
    broken.damping_norm = 0.0;
    tow_muscle_update_derived(&broken);
    fixture_house(&house, "house");
    tow_bracket_entry eb, eh;
    ref_entry(&eb, &broken, "broken", 1);
    ref_entry(&eh, &house, "house", 2);
    for (int side = 0; side < 2; side++) {
        tow_match_result m;
        tow_match_play(side ? &eh : &eb, side ? &eb : &eh, 0, &m);
        assert_false(m.ok);
        assert_true(m.excitation_integral_s[side] < m.excitation_integral_s[1 - side] - 0.1 ||
                    m.excitation_integral_s[side] == 0.0);
        assert_int_equal(m.tiebreak, TOW_MATCH_TIEBREAK_FAILURE);
        assert_int_equal(m.winner_side, 1 - side);
        tow_match_result_free(&m);
    }
    tow_muscle_free(&broken);
    tow_muscle_free(&house);
}

/* ---- Seeds and lots ---- */

/* The pull against the lot: pull seeding ranks unequal pulls by pull,
 * whatever the draw; pulls within 1e-6 m of each other (here two muscles
 * that never pull: exactly equal) are ordered by the draw, never by id. */
static void pull_beats_lot_and_lot_beats_id(void **state)
{
    (void)state;
    static const double t5[] = {0, 0.5}, t7[] = {0, 0.7}, u[] = {0, 1};
    static const double te[] = {0, 0.4}, ue[] = {1, 0};
    enum { N = 3 };
    tow_muscle m[N], house;
    stepped(&m[0], "slack_a", 0.32, t5, u, 2);
    stepped(&m[1], "slack_b", 0.32, t7, u, 2);
    stepped(&m[2], "early", 0.2, te, ue, 2);
    fixture_house(&house, "house");
    tow_bracket_entry e[N], eh;
    static const char *const ids[N] = {"aaa", "bbb", "zzz"};
    for (int i = 0; i < N; i++) {
        ref_entry(&e[i], &m[i], ids[i], 0);
        snprintf(e[i].sha256, sizeof e[i].sha256, "%064d", i);
    }
    ref_entry(&eh, &house, "house", 0);
    eh.reference = 1;
    tow_bracket_run_options run = {.threads = 1, .play = tow_match_play_fn};
    int first_of_slack[2] = {0, 0};
    for (uint64_t draw = 1; draw <= 8; draw++) {
        tow_bracket_seeding how = {.kind = TOW_BRACKET_SEEDING_PULL, .draw_seed = draw};
        int order[N];
        assert_int_equal(tow_bracket_seed(e, N, &how, &eh, &run, order, NULL), 0);
        /* early pulls against the house (it is on first), the slack ones do not */
        assert_int_equal(order[0], 2);
        assert_int_equal(e[2].seed, 1);
        assert_true(e[2].qualifying_pull_m > e[0].qualifying_pull_m + 1e-3);
        assert_true(fabs(e[0].qualifying_pull_m - e[1].qualifying_pull_m) <= TOW_BRACKET_PULL_EQUAL_M);
        assert_int_equal(e[0].lot_among, 2);
        first_of_slack[order[1]]++;
    }
    assert_true(first_of_slack[0] > 0 && first_of_slack[1] > 0);   /* the lot, not the id */
    for (int i = 0; i < N; i++)
        tow_muscle_free(&m[i]);
    tow_muscle_free(&house);
    tow_match_thread_done();
}

/* ---- The league's standings chain ---- */

static void league_entries(tow_bracket_entry *e, int n)
{
    static const char *const ids[] = {"e0", "e1", "e2", "e3"};
    for (int i = 0; i < n; i++) {
        ref_entry(&e[i], NULL, ids[i], i + 1);
    }
}

/* Standings of n entries from a pull matrix given for i < j. */
static void rank(tow_league *lg, const tow_bracket_entry *e, int n, double *p)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++)
            p[i * n + j] = -p[j * n + i];
    memset(lg, 0, sizeof *lg);
    lg->n = n;
    lg->pull_m = p;
    assert_int_equal(tow_league_rank(lg, e), 0);
}

static void league_chain_in_conflict(void **state)
{
    (void)state;
    tow_league lg;
    tow_bracket_entry e[4];
    league_entries(e, 4);
    enum { N = 4 };
    /* Points against head-to-head and margin: e0 beats e1, e2, but loses to
     * e3; e1 beats e3 and e2 by a lot. e0 2 points, e1 2 points, e3 1 point, e2 1.
     * Points first: e3 beat e0 head-to-head but has fewer points. */
    {
        double p[N * N] = {0};
        p[0 * N + 1] = 0.001; p[0 * N + 2] = 0.001; p[0 * N + 3] = -0.001;
        p[1 * N + 2] = 0.2;   p[1 * N + 3] = 0.2;   p[2 * N + 3] = 0.001;
        rank(&lg, e, N, p);
        static const int want[N] = {0, 1, 2, 3};
        /* e0, e1: 2 points, e0 won head-to-head though e1's margin is far larger;
         * e2, e3: 1 point, e2 beat e3 head-to-head */
        for (int i = 0; i < N; i++)
            assert_int_equal(lg.standings[i].entry, want[i]);
        assert_true(lg.standings[1].total_margin_m > lg.standings[0].total_margin_m + 0.1);
        free(lg.standings);
    }
    /* Points against head-to-head: e3 beat e0, but e0 has more points. */
    {
        double p[N * N] = {0};
        p[0 * N + 1] = 0.01; p[0 * N + 2] = 0.01; p[0 * N + 3] = -0.01;
        p[1 * N + 2] = 0.01; p[1 * N + 3] = 0.01; p[2 * N + 3] = 0.01;
        rank(&lg, e, N, p);   /* e0 2, e1 2, e2 1, e3 1; e0 beat e1 */
        assert_int_equal(lg.standings[0].entry, 0);
        assert_true(lg.standings[0].points == 2.0);
        assert_int_equal(lg.standings[3].entry, 3);   /* beat e0, fewest points with e2, lost to it */
        free(lg.standings);
    }
    /* Total margin against seed: e0, e1, e2 draw each other (|x1| <= 1e-6 m:
     * half a point each) and beat e3; the worst seed e2 has the largest
     * margin (2e-4 m more), so it leads; margins within 1e-6 m of each other
     * are equal and the seed orders them. */
    {
        double p[N * N] = {0};
        p[0 * N + 3] = 0.001; p[1 * N + 3] = 0.001 + 1e-4; p[2 * N + 3] = 0.001 + 2e-4;
        p[0 * N + 1] = 4e-7;  p[1 * N + 2] = -4e-7;        /* draws */
        rank(&lg, e, N, p);
        for (int i = 0; i < 3; i++)
            assert_true(lg.standings[i].points == 2.0);
        assert_int_equal(lg.standings[0].entry, 2);
        assert_int_equal(lg.standings[1].entry, 1);
        assert_int_equal(lg.standings[2].entry, 0);
        free(lg.standings);
        memset(p, 0, sizeof p);
        p[0 * N + 3] = 0.001; p[1 * N + 3] = 0.001 + 0.5e-6; p[2 * N + 3] = 0.001 + 0.9e-6;
        rank(&lg, e, N, p);
        for (int i = 0; i < 3; i++)
            assert_int_equal(lg.standings[i].entry, i);   /* by seed */
        free(lg.standings);
    }
    /* Seed against id: seeds against the ids' order. */
    {
        e[0].seed = 4; e[1].seed = 3; e[2].seed = 2; e[3].seed = 1;
        double p[N * N] = {0};   /* all draws: 1.5 points each, margins 0 */
        rank(&lg, e, N, p);
        for (int i = 0; i < N; i++)
            assert_int_equal(lg.standings[i].entry, N - 1 - i);
        free(lg.standings);
        for (int i = 0; i < N; i++)
            e[i].seed = 0;
        rank(&lg, e, N, p);       /* unseeded: by id */
        for (int i = 0; i < N; i++)
            assert_int_equal(lg.standings[i].entry, i);
        free(lg.standings);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_pair_of_rules_in_conflict),
        cmocka_unit_test(mirror_of_a_decided_result),
        cmocka_unit_test(x1_beats_x_integral_and_seed),
        cmocka_unit_test(x_integral_beats_excitation_and_seed),
        cmocka_unit_test(excitation_beats_seed_and_its_band),
        cmocka_unit_test(failure_beats_excitation_and_seed),
        cmocka_unit_test(pull_beats_lot_and_lot_beats_id),
        cmocka_unit_test(league_chain_in_conflict),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
