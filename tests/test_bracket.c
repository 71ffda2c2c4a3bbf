/* test_bracket.c - the tournament stage: bracket order and byes, the
 * tie-break chain, exact mirror symmetry, seeding, league standings, the
 * report's escaping and determinism over thread counts.
 *
 * The bracket logic is tested with synthetic match functions (a match whose
 * outcome the test decides), so each property is checked against facts known
 * independently of the code: the standard 16-seed order from SPEC 5, "the
 * better seed always wins means seeds 1 and 2 meet in the final", and the
 * physical symmetry of identical muscles. */
#include "testutil.h"

#include "engine_fixture.h"
#include "sim_internal.h"   /* sim_simulate_oriented: one orientation, no mirror */
#include "tow_bracket.h"
#include "tow_report.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- Synthetic matches ---- */

/* ctx: strengths per entry, indexed by entry - base. x1 is the right's
 * strength minus the left's, in mm, so the stronger entry wins. */
typedef struct {
    const tow_bracket_entry *base;
    const double *strength;
} synth;

static void synth_play(const tow_bracket_entry *l, const tow_bracket_entry *r, int traj,
                       tow_match_result *out, void *ctx)
{
    (void)traj;
    const synth *s = ctx;
    memset(out, 0, sizeof *out);
    out->ok = 1;
    out->x1_m = 1e-3 * (s->strength[r - s->base] - s->strength[l - s->base]);
    out->excitation_integral_s[0] = out->excitation_integral_s[1] = 0.25;
    tow_match_decide(out, l, r);
}

/* Winner by a hash of the pair (any fixed outcome, upsets included). */
static void hash_play(const tow_bracket_entry *l, const tow_bracket_entry *r, int traj,
                      tow_match_result *out, void *ctx)
{
    (void)traj;
    unsigned salt = *(const unsigned *)ctx;
    unsigned a = (unsigned)(l->seed < r->seed ? l->seed : r->seed);
    unsigned b = (unsigned)(l->seed < r->seed ? r->seed : l->seed);
    unsigned h = (a * 2654435761u) ^ (b * 40503u) ^ (salt * 97u);
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    memset(out, 0, sizeof *out);
    out->ok = 1;
    int lower_left = l->seed < r->seed;
    int lower_wins = h & 1;
    out->x1_m = (lower_wins == lower_left) ? -0.01 : 0.01;
    tow_match_decide(out, l, r);
}

static void make_entries(tow_bracket_entry *e, int n)
{
    memset(e, 0, (size_t)n * sizeof *e);
    for (int i = 0; i < n; i++) {
        snprintf(e[i].id, sizeof e[i].id, "e%02d", i + 1);
        snprintf(e[i].file, sizeof e[i].file, "e%02d.msl", i + 1);
        e[i].seed = i + 1;
        e[i].qualifying_pull_m = NAN;
    }
}

static tow_bracket_run_options run_with(tow_match_fn fn, void *ctx, int threads)
{
    tow_bracket_run_options run;
    memset(&run, 0, sizeof run);
    run.threads = threads;
    run.play = fn;
    run.play_ctx = ctx;
    return run;
}

/* ---- Seeding order ---- */

static void test_seed_slots_16_known(void **state)
{
    (void)state;
    /* SPEC 5: 1 v 16, 8 v 9, ...: the standard order. */
    static const int want[16] = {1, 16, 8, 9, 4, 13, 5, 12, 2, 15, 7, 10, 3, 14, 6, 11};
    int slots[16];
    assert_int_equal(tow_bracket_seed_slots(16, slots), 0);
    for (int i = 0; i < 16; i++)
        assert_int_equal(slots[i], want[i]);
    assert_int_equal(tow_bracket_seed_slots(12, slots), -1);
    assert_int_equal(tow_bracket_size(0), 0);
    assert_int_equal(tow_bracket_size(1), 1);
    assert_int_equal(tow_bracket_size(5), 8);
    assert_int_equal(tow_bracket_size(33), 64);
}

static void test_bracket_sizes_1_to_33(void **state)
{
    (void)state;
    for (int n = 1; n <= 33; n++) {
        tow_bracket_entry e[33];
        make_entries(e, n);
        int order[33];
        for (int i = 0; i < n; i++)
            order[i] = i;                    /* seed s is entry s - 1 */
        double strength[33];
        for (int i = 0; i < n; i++)
            strength[i] = -(double)e[i].seed; /* the better seed always wins */
        synth s = {e, strength};
        tow_bracket b;
        assert_int_equal(tow_bracket_init(&b, order, n), 0);
        int size = 1;
        while (size < n)
            size *= 2;
        assert_int_equal(b.size, size);
        int *l0 = tow_bracket_level(&b, 0), byes = 0, seen[33] = {0};
        for (int k = 0; k < size; k++) {
            if (l0[k] >= 0) {
                assert_true(l0[k] < n);
                seen[l0[k]]++;
            }
        }
        for (int i = 0; i < n; i++)
            assert_int_equal(seen[i], 1);         /* every entrant exactly once */
        for (int k = 0; size > 1 && k < size / 2; k++) {
            int a = l0[2 * k], c = l0[2 * k + 1];
            assert_false(a < 0 && c < 0);         /* never a bye against a bye */
            if (a < 0 || c < 0) {
                byes++;
                int who = a >= 0 ? a : c;         /* byes go to the top seeds */
                assert_true(e[who].seed <= size - n);
            }
        }
        assert_int_equal(byes, size > 1 ? size - n : 0);
        tow_bracket_run_options run = run_with(synth_play, &s, 1);
        assert_int_equal(tow_bracket_run(&b, e, &run), 0);
        assert_int_equal(b.match_count, n - 1);   /* one loser per match */
        assert_int_equal(b.champion, 0);          /* seed 1 */
        if (n >= 2) {
            tow_bracket_match *f = &b.matches[b.match_count - 1];
            assert_int_equal(f->round, b.rounds);
            int a = e[f->left].seed, c = e[f->right].seed;
            assert_true((a == 1 && c == 2) || (a == 2 && c == 1));
            /* Favourites win: round r is played by seeds 1..size >> (r - 1). */
            for (int q = 0; q < b.match_count; q++) {
                int lim = size >> (b.matches[q].round - 1);
                assert_true(e[b.matches[q].left].seed <= lim);
                assert_true(e[b.matches[q].right].seed <= lim);
            }
        }
        tow_bracket_free(&b);
    }
}

static void test_seeds_1_2_meet_only_in_final(void **state)
{
    (void)state;
    for (int n = 2; n <= 33; n++) {
        for (unsigned salt = 0; salt < 40; salt++) {
            tow_bracket_entry e[33];
            make_entries(e, n);
            int order[33];
            for (int i = 0; i < n; i++)
                order[i] = i;
            tow_bracket b;
            assert_int_equal(tow_bracket_init(&b, order, n), 0);
            tow_bracket_run_options run = run_with(hash_play, &salt, 2);
            assert_int_equal(tow_bracket_run(&b, e, &run), 0);
            for (int q = 0; q < b.match_count; q++) {
                int a = e[b.matches[q].left].seed, c = e[b.matches[q].right].seed;
                if ((a == 1 && c == 2) || (a == 2 && c == 1))
                    assert_int_equal(b.matches[q].round, b.rounds);
            }
            tow_bracket_free(&b);
        }
    }
}

/* ---- Decision chain and mirror ---- */

static void test_decide_chain(void **state)
{
    (void)state;
    tow_bracket_entry e[2];
    make_entries(e, 2);                  /* e[0] seed 1, e[1] seed 2 */
    tow_match_result r;
    memset(&r, 0, sizeof r);

    r.x1_m = -2e-6;                      /* left's side */
    tow_match_decide(&r, &e[0], &e[1]);
    assert_int_equal(r.winner_side, 0);
    assert_int_equal(r.tiebreak, TOW_MATCH_TIEBREAK_NONE);
    r.x1_m = 0.05;
    tow_match_decide(&r, &e[0], &e[1]);
    assert_int_equal(r.winner_side, 1);
    assert_close(r.margin_m, 0.05, 0);

    r.x1_m = 1e-6;                       /* |x1| <= 1e-6 m is a tie (SPEC 5) */
    r.x_integral_m_s = 3e-5;             /* the block spent more time right */
    tow_match_decide(&r, &e[0], &e[1]);
    assert_int_equal(r.winner_side, 1);
    assert_int_equal(r.tiebreak, TOW_MATCH_TIEBREAK_X_INTEGRAL);

    r.x_integral_m_s = 0.0;
    r.excitation_integral_s[0] = 0.4;
    r.excitation_integral_s[1] = 0.3;    /* right is more economical */
    tow_match_decide(&r, &e[0], &e[1]);
    assert_int_equal(r.winner_side, 1);
    assert_int_equal(r.tiebreak, TOW_MATCH_TIEBREAK_EXCITATION);

    r.excitation_integral_s[1] = 0.4;    /* all equal: the better seed (left, seed 1) */
    tow_match_decide(&r, &e[0], &e[1]);
    assert_int_equal(r.winner_side, 0);
    assert_int_equal(r.tiebreak, TOW_MATCH_TIEBREAK_SEED);
    tow_match_decide(&r, &e[1], &e[0]);  /* and from the other side */
    assert_int_equal(r.winner_side, 1);
    assert_string_equal(tow_match_tiebreak_name(TOW_MATCH_TIEBREAK_EXCITATION),
                        "excitation_integral");
}

static void test_mirror_decision_synthetic(void **state)
{
    (void)state;
    tow_bracket_entry e[2];
    make_entries(e, 2);
    static const double xs[] = {-0.1, -1e-6, 0.0, 5e-7, 1e-6, 2e-6, 0.2};
    static const double xi[] = {-1e-3, 0.0, 1e-10, 1e-3};
    static const double ex[] = {0.2, 0.5};
    for (size_t a = 0; a < 7; a++)
        for (size_t b = 0; b < 4; b++)
            for (size_t c = 0; c < 2; c++) {
                tow_match_result r, m;
                memset(&r, 0, sizeof r);
                r.x1_m = xs[a];
                r.x_integral_m_s = xi[b];
                r.excitation_integral_s[0] = ex[c];
                r.excitation_integral_s[1] = 0.3;
                m = r;
                tow_match_decide(&r, &e[0], &e[1]);
                tow_match_mirror(&m);           /* the same match seen from the other side */
                tow_match_decide(&m, &e[1], &e[0]);
                assert_int_equal(m.winner_side, 1 - r.winner_side);
                assert_int_equal(m.tiebreak, r.tiebreak);
                assert_true(m.x1_m == -r.x1_m);
            }
}

/* Two entries with engine muscles. */
static void engine_entry(tow_bracket_entry *e, tow_muscle *m, const char *id, int seed)
{
    memset(e, 0, sizeof *e);
    snprintf(e->id, sizeof e->id, "%s", id);
    snprintf(e->file, sizeof e->file, "%s.msl", id);
    snprintf(e->muscle_name, sizeof e->muscle_name, "%.*s", (int)sizeof e->muscle_name - 1,
             m->name);
    e->seed = seed;
    e->muscle = m;
}

static void test_identical_entries_go_to_seed(void **state)
{
    (void)state;
    tow_muscle ma, mb;
    fixture_house(&ma, "same");
    fixture_house(&mb, "same");
    tow_bracket_entry a, b;
    engine_entry(&a, &ma, "zed", 2);
    engine_entry(&b, &mb, "amy", 1);
    tow_match_result r;
    tow_match_play(&a, &b, 0, &r);
    /* Identical muscles: by symmetry the block does not move, x integral is 0
     * and the excitation integrals are equal, so only the seed decides. */
    assert_int_equal(r.ok, 1);
    assert_true(fabs(r.x1_m) <= 1e-6);
    assert_int_equal(r.tiebreak, TOW_MATCH_TIEBREAK_SEED);
    assert_int_equal(r.winner_side, 1);          /* amy, seed 1, on the right */
    tow_match_result_free(&r);
    tow_match_play(&b, &a, 0, &r);
    assert_int_equal(r.winner_side, 0);          /* amy again, now on the left */
    tow_match_result_free(&r);
    tow_muscle_free(&ma);
    tow_muscle_free(&mb);
}

/* m (the match result of l on the left against r) against l and r
 * simulated directly in that orientation (sim_simulate_oriented: no
 * canonical order, no mirror): every field of the result the same to within
 * the solver's accuracy (the two runs differ by rounding only), the exact
 * quadratures and the counts the same. */
static void check_against_direct(const tow_muscle *l, const tow_muscle *r,
                                 const tow_match_result *m)
{
    tow_sim_options opt;
    tow_match_sim_options(&opt, 1);
    tow_sim_workspace *ws = tow_sim_workspace_create();
    assert_non_null(ws);
    tow_sim_result d;
    memset(&d, 0, sizeof d);
    assert_int_equal(sim_simulate_oriented(ws, l, r, &opt, &d, NULL), 0);
    tow_sim_workspace_free(ws);
    assert_true(d.ok && m->ok);
    assert_close(m->x1_m, d.x_final_m, 1e-7);
    assert_close(m->x_dot1_m_s, d.x_dot_final_m_s, 1e-6);
    assert_close(m->x_integral_m_s, d.x_integral_m_s, 1e-7);
    for (int k = 0; k < 2; k++) {
        assert_close(m->excitation_integral_s[k], d.excitation_integral[k], 1e-15);
        assert_close(m->peak_force_N[k], d.peak_force_N[k], 1e-4 * d.peak_force_N[k]);
    }
    assert_int_equal(m->support_hits, d.support_hits);
    assert_int_equal(m->winner_side, d.x_final_m < 0 ? 0 : 1);
    assert_int_equal(m->trajectory.count, d.trajectory.count);
    for (int i = 0; i < d.trajectory.count; i++) {
        const tow_sample *a = &m->trajectory.rows[i], *b = &d.trajectory.rows[i];
        assert_true(a->time_s == b->time_s);
        assert_close(a->x_m, b->x_m, 1e-7);
        assert_close(a->x_dot_m_s, b->x_dot_m_s, 1e-6);
        for (int k = 0; k < 2; k++) {
            assert_true(a->excitation[k] == b->excitation[k]);
            assert_close(a->activation[k], b->activation[k], 1e-7);
            assert_close(a->activation_dot[k], b->activation_dot[k], 1e-4);
            assert_close(a->fiber_length_m[k], b->fiber_length_m[k], 1e-8);
            assert_close(a->tendon_force_N[k], b->tendon_force_N[k], 1e-4);
        }
    }
    tow_sim_result_free(&d);
}

static void test_mirror_exact_engine(void **state)
{
    (void)state;
    static const double t1[] = {0.0, 0.3}, u1[] = {0.0, 0.8};
    static const double t2[] = {0.0, 0.5}, u2[] = {0.0, 1.0};
    tow_muscle ma, mb;
    fixture_muscle(&ma, "strong", 500, 0.07, 0.2, 10, 5, 0.012, 0.05, TOW_FN_STEP, t1, u1, 2);
    fixture_muscle(&mb, "house", 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t2, u2, 2);
    tow_bracket_entry a, b;
    engine_entry(&a, &ma, "strong", 1);
    engine_entry(&b, &mb, "house", 2);
    tow_match_result ab, ba;
    tow_match_play(&a, &b, 1, &ab);
    tow_match_play(&b, &a, 1, &ba);
    assert_int_equal(ab.ok, 1);
    assert_true(fabs(ab.x1_m) > 1e-3);           /* a real, decided match */
    assert_true(ab.x1_m == -ba.x1_m);            /* exactly mirrored */
    assert_true(ab.x_integral_m_s == -ba.x_integral_m_s);
    assert_int_equal(ab.winner_side, 1 - ba.winner_side);
    assert_int_equal(ab.trajectory.count, ba.trajectory.count);
    assert_true(ab.trajectory.count > 900);
    for (int i = 0; i < ab.trajectory.count; i++) {
        assert_true(ab.trajectory.rows[i].x_m == -ba.trajectory.rows[i].x_m);
        assert_true(ab.trajectory.rows[i].activation[0] == ba.trajectory.rows[i].activation[1]);
    }
    /* And the physics agrees, field by field: each orientation simulated
     * directly, with that orientation's own rounding (the engine's oriented
     * run, bypassing the canonical order and its mirror: one of the two
     * is the canonical run, the other a truly independent integration),
     * matches the match result of that orientation. */
    check_against_direct(&ma, &mb, &ab);
    check_against_direct(&mb, &ma, &ba);
    tow_match_result_free(&ab);
    tow_match_result_free(&ba);
    tow_muscle_free(&ma);
    tow_muscle_free(&mb);
}

static void test_parallel_same_results(void **state)
{
    (void)state;
    enum { N = 6 };
    tow_muscle m[N];
    tow_bracket_entry e[N];
    for (int i = 0; i < N; i++) {
        double t[] = {0.0, 0.1 * i}, u[] = {0.0, 1.0};
        char name[16];
        snprintf(name, sizeof name, "m%d", i);
        fixture_muscle(&m[i], name, 300 + 20 * i, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 2);
        engine_entry(&e[i], &m[i], name, i + 1);
    }
    tow_match_job jobs[N * (N - 1) / 2];
    int k = 0;
    for (int i = 0; i < N; i++)
        for (int j = i + 1; j < N; j++) {
            jobs[k].left = &e[i];
            jobs[k++].right = &e[j];
        }
    tow_match_result r1[N * (N - 1) / 2], r3[N * (N - 1) / 2];
    tow_match_run_all(jobs, k, 1, 0, tow_match_play_fn, NULL, r1);
    tow_match_run_all(jobs, k, 3, 0, tow_match_play_fn, NULL, r3);
    for (int q = 0; q < k; q++) {
        assert_memory_equal(&r1[q].x1_m, &r3[q].x1_m, sizeof(double));
        assert_int_equal(r1[q].winner_side, r3[q].winner_side);
        tow_match_result_free(&r1[q]);
        tow_match_result_free(&r3[q]);
    }
    for (int i = 0; i < N; i++)
        tow_muscle_free(&m[i]);
}

/* ---- Seeding ---- */

static void test_splitmix64_reference(void **state)
{
    (void)state;
    /* First outputs of Vigna's splitmix64.c from state 0. */
    uint64_t s = 0;
    assert_true(tow_bracket_splitmix64(&s) == 0xe220a8397b1dcdafULL);
    assert_true(tow_bracket_splitmix64(&s) == 0x6e789e6aa1b965f4ULL);
    assert_true(tow_bracket_splitmix64(&s) == 0x06c45d188009454fULL);
}

static void test_seeding_methods(void **state)
{
    (void)state;
    enum { N = 7 };
    tow_bracket_entry e[N];
    make_entries(e, N);
    /* Name order is the id order whatever the array order. */
    snprintf(e[0].id, sizeof e[0].id, "zz");
    int order[N];
    tow_bracket_seeding how;
    char err[256];
    tow_bracket_run_options run = run_with(synth_play, NULL, 1);
    assert_int_equal(tow_bracket_seeding_parse("name", &how, err, sizeof err), 0);
    assert_int_equal(tow_bracket_seed(e, N, &how, NULL, &run, order, NULL), 0);
    assert_int_equal(order[0], 1);
    assert_int_equal(order[N - 1], 0);
    assert_int_equal(e[0].seed, N);

    /* random: a permutation, the same for the same SEED. */
    int again[N], seen[N] = {0};
    assert_int_equal(tow_bracket_seeding_parse("random:42", &how, err, sizeof err), 0);
    assert_true(how.random_seed == 42);
    tow_bracket_seed(e, N, &how, NULL, &run, order, NULL);
    tow_bracket_seed(e, N, &how, NULL, &run, again, NULL);
    for (int i = 0; i < N; i++) {
        assert_int_equal(order[i], again[i]);
        seen[order[i]]++;
        assert_int_equal(e[order[i]].seed, i + 1);
    }
    for (int i = 0; i < N; i++)
        assert_int_equal(seen[i], 1);
    assert_int_equal(tow_bracket_seeding_parse("random:-1", &how, err, sizeof err), -1);
    assert_int_equal(tow_bracket_seeding_parse("random:x", &how, err, sizeof err), -1);
    assert_int_equal(tow_bracket_seeding_parse("best", &how, err, sizeof err), -1);

    /* list: listed first in the list's order, the rest in name order. */
    char path[59];                  /* "list:" and it fit arg[64] below */
    tow_test_tmp_path(path, sizeof path, "tow_seedlist_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char *text = "# seeds\ne05\n\ne03.msl   # by file name\nnobody\ne05\n";
    assert_true(write(fd, text, strlen(text)) == (ssize_t)strlen(text));
    close(fd);
    char arg[64];
    snprintf(arg, sizeof arg, "list:%s", path);
    assert_int_equal(tow_bracket_seeding_parse(arg, &how, err, sizeof err), 0);
    tow_diag_list diag = {0};
    assert_int_equal(tow_bracket_seed(e, N, &how, NULL, &run, order, &diag), 0);
    assert_string_equal(e[order[0]].id, "e05");
    assert_string_equal(e[order[1]].id, "e03");
    assert_string_equal(e[order[2]].id, "e02");
    assert_string_equal(e[order[N - 1]].id, "zz");
    assert_true(diag.count >= 2);               /* unknown name, duplicate, unlisted entries */
    tow_diag_free(&diag);
    unlink(path);

    /* pull: ranked by the pull against the house; equal pulls (e02 and e04
     * pull 1 mm each, e07 2 mm) by lot (below). */
    tow_bracket_entry all[N + 1];
    make_entries(all, N + 1);
    all[N].reference = 1;
    snprintf(all[N].id, sizeof all[N].id, "house");
    all[N].muscle = (const tow_muscle *)&all[N];  /* only non-NULL matters here */
    double strength[N + 1] = {3, 1, 5, 1, 4, 0, 2, 2};
    synth s = {all, strength};
    run = run_with(synth_play, &s, 2);
    assert_int_equal(tow_bracket_seeding_parse("pull", &how, err, sizeof err), 0);
    assert_int_equal(tow_bracket_seed(all, N, &how, &all[N], &run, order, NULL), 0);
    static const int want[N] = {2, 4, 0, 6, -1, -1, 5};  /* 5, 4, 3, 2 (e07), 1 (e02, e04), 0 */
    for (int i = 0; i < N; i++)
        if (want[i] >= 0)
            assert_int_equal(order[i], want[i]);
    assert_true((order[4] == 1 && order[5] == 3) || (order[4] == 3 && order[5] == 1));
    assert_int_equal(all[1].lot_group, 1);
    assert_int_equal(all[1].lot_among, 2);
    assert_int_equal(all[2].lot_group, 0);
    assert_close(all[2].qualifying_pull_m, 1e-3 * (5 - 2), 1e-15);
    assert_int_equal(tow_bracket_seed(all, N, &how, NULL, &run, order, NULL), -1);

    /* The lot among equal pulls (SPEC 5): from the draw seed, never by ids.
     * The two files' contents differ (their SHA-256); whichever ids they
     * carry, the same draw seed gives the same content the same seed, and
     * over draw seeds both orders occur. */
    snprintf(all[1].sha256, sizeof all[1].sha256, "%064d", 1);
    snprintf(all[3].sha256, sizeof all[3].sha256, "%064d", 2);
    int first_of[32], both[2] = {0, 0};
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {                 /* swap the ids of the two equal entries */
            snprintf(all[1].id, sizeof all[1].id, "e04");
            snprintf(all[3].id, sizeof all[3].id, "e02");
        }
        for (int d = 0; d < 32; d++) {
            how.draw_seed = (uint64_t)d * 0x9e3779b97f4a7c15ULL;
            assert_int_equal(tow_bracket_seed(all, N, &how, &all[N], &run, order, NULL), 0);
            if (pass == 0) {
                first_of[d] = order[4];
                both[order[4] == 1]++;
            } else {
                assert_int_equal(order[4], first_of[d]);
            }
        }
    }
    assert_true(both[0] > 0 && both[1] > 0);
}

/* ---- League ---- */

static void test_league_standings(void **state)
{
    (void)state;
    /* A beats B, B beats C, C beats A (all 1 point each, head-to-head 1
     * each) so total margin decides; D loses everything. */
    enum { N = 4 };
    tow_bracket_entry e[N];
    make_entries(e, N);
    tow_league lg;
    memset(&lg, 0, sizeof lg);
    lg.n = N;
    double p[N * N] = {0};
#define SET(i, j, v) (p[(i) * N + (j)] = (v), p[(j) * N + (i)] = -(v))
    SET(0, 1, 0.010);
    SET(1, 2, 0.030);
    SET(2, 0, 0.005);
    SET(0, 3, 0.001);
    SET(1, 3, 0.001);
    SET(2, 3, 0.001);
    lg.pull_m = p;
    assert_int_equal(tow_league_rank(&lg, e), 0);
    /* totals: A 0.010 - 0.005 + 0.001 = 0.006; B -0.010 + 0.030 + 0.001 = 0.021;
     * C -0.030 + 0.005 + 0.001 = -0.024. */
    assert_int_equal(lg.standings[0].entry, 1);
    assert_int_equal(lg.standings[1].entry, 0);
    assert_int_equal(lg.standings[2].entry, 2);
    assert_int_equal(lg.standings[3].entry, 3);
    assert_close(lg.standings[0].points, 2.0, 0);
    assert_close(lg.standings[3].points, 0.0, 0);

    /* Head-to-head beats total margin: A and B both have 2 points, A beat B
     * by a hair, B has by far the bigger total margin; A ranks first. D and
     * C have 1 point each and D beat C. */
    memset(p, 0, sizeof p);
    SET(0, 1, 0.001);
    SET(0, 2, -0.001);
    SET(0, 3, 0.001);
    SET(1, 2, 0.100);
    SET(1, 3, 0.100);
    SET(3, 2, 0.010);
    assert_int_equal(tow_league_rank(&lg, e), 0);
    static const int want[N] = {0, 1, 3, 2};
    for (int i = 0; i < N; i++) {
        assert_int_equal(lg.standings[i].entry, want[i]);
        assert_int_equal(lg.standings[i].rank, i + 1);
    }
    assert_close(lg.standings[0].points, 2.0, 0);
    assert_close(lg.standings[1].points, 2.0, 0);
    assert_true(lg.standings[1].total_margin_m > lg.standings[0].total_margin_m);

    /* A draw (|x1| <= 1e-6 m) is half a point each. */
    memset(p, 0, sizeof p);
    SET(0, 1, 5e-7);
#undef SET
    lg.n = 2;
    double p2[4] = {0, 5e-7, -5e-7, 0};
    lg.pull_m = p2;
    assert_int_equal(tow_league_rank(&lg, e), 0);
    assert_close(lg.standings[0].points, 0.5, 0);
    assert_int_equal(lg.standings[0].ties, 1);
    assert_close(lg.standings[1].points, 0.5, 0);
    free(lg.standings);
}

/* Total margins within the tie band (1e-6 m) of each other decide nothing:
 * three entries level on points and head-to-head whose margins differ by
 * rounding noise are ordered by seed (drawn by lot in pull seeding), and
 * margins chained through the band stay one group; margins farther apart
 * than the band still decide. */
static void test_league_margin_band(void **state)
{
    (void)state;
    enum { N = 4 };
    tow_bracket_entry e[N];
    make_entries(e, N);
    e[0].seed = 3;                   /* seeds against index order: the seed must decide */
    e[2].seed = 1;
    tow_league lg;
    memset(&lg, 0, sizeof lg);
    lg.n = N;
    double p[N * N] = {0};
#define SET(i, j, v) (p[(i) * N + (j)] = (v), p[(j) * N + (i)] = -(v))
    /* A, B and C draw with each other (x1 = 0) and beat D. */
    const double base = 0.001;
    const double noise[3][3] = {{0, 1e-9, -1e-9},           /* a nanometre: noise */
                                {0, 0.8e-6, 1.6e-6},         /* chained through the band */
                                {0, 2e-4, 4e-4}};            /* far apart: the margin decides */
    static const int want[3][3] = {{2, 1, 0}, {2, 1, 0}, {2, 1, 0}};
    static const int want_far[3] = {2, 1, 0};  /* largest margin first: C, B, A */
    for (int c = 0; c < 3; c++) {
        memset(p, 0, sizeof p);
        for (int k = 0; k < 3; k++)
            SET(k, 3, base + noise[c][k]);
        lg.pull_m = p;
        assert_int_equal(tow_league_rank(&lg, e), 0);
        for (int k = 0; k < 3; k++) {
            assert_close(lg.standings[k].points, 2.0, 0);
            assert_int_equal(lg.standings[k].entry, c < 2 ? want[c][k] : want_far[k]);
        }
        assert_int_equal(lg.standings[3].entry, 3);
    }
    /* The far case with the seeds the other way round: still by margin. */
    e[0].seed = 1;
    e[2].seed = 3;
    memset(p, 0, sizeof p);
    for (int k = 0; k < 3; k++)
        SET(k, 3, base + noise[2][k]);
#undef SET
    assert_int_equal(tow_league_rank(&lg, e), 0);
    assert_int_equal(lg.standings[0].entry, 2);
    /* And the near case follows the seeds: A first now. */
    memset(p, 0, sizeof p);
    for (int k = 0; k < 3; k++) {
        p[k * N + 3] = base + noise[0][k];
        p[3 * N + k] = -(base + noise[0][k]);
    }
    assert_int_equal(tow_league_rank(&lg, e), 0);   /* it frees the last standings */
    assert_int_equal(lg.standings[0].entry, 0);
    assert_int_equal(lg.standings[1].entry, 1);
    assert_int_equal(lg.standings[2].entry, 2);
    free(lg.standings);
}

static void test_league_run_synthetic(void **state)
{
    (void)state;
    enum { N = 5 };
    tow_bracket_entry e[N];
    make_entries(e, N);
    double strength[N] = {1, 5, 3, 2, 4};
    synth s = {e, strength};
    tow_bracket_run_options run = run_with(synth_play, &s, 2);
    tow_league lg;
    assert_int_equal(tow_league_run(&lg, e, N, &run, 3), 0);   /* batches of 3 */
    assert_int_equal(lg.match_count, N * (N - 1) / 2);
    static const int want[N] = {1, 4, 2, 3, 0};
    for (int i = 0; i < N; i++)
        assert_int_equal(lg.standings[i].entry, want[i]);
    /* Every number from the strengths: entry i pulls j by 1 mm per unit of
     * strength, so it has one point per weaker entry and a total margin of
     * 1 mm times the sum of its strength differences. */
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++)
            assert_close(lg.pull_m[i * N + j], 1e-3 * (strength[i] - strength[j]), 1e-15);
    for (int k = 0; k < N; k++) {
        const tow_league_standing *st = &lg.standings[k];
        double points = 0, margin = 0;
        for (int j = 0; j < N; j++) {
            points += strength[st->entry] > strength[j];
            margin += 1e-3 * (strength[st->entry] - strength[j]);
        }
        assert_close(st->points, points, 0);
        assert_int_equal(st->wins, (int)points);
        assert_int_equal(st->losses, N - 1 - (int)points);
        assert_close(st->total_margin_m, margin, 1e-15);
        assert_int_equal(st->rank, k + 1);
    }
    /* Matches in pair order (0,1) (0,2) ... (3,4). */
    assert_int_equal(lg.matches[0].left, 0);
    assert_int_equal(lg.matches[0].right, 1);
    assert_int_equal(lg.matches[N * (N - 1) / 2 - 1].left, 3);
    tow_league_free(&lg);
}

/* ---- Ids, report ---- */

static void test_ids(void **state)
{
    (void)state;
    char id[TOW_BRACKET_ID_MAX];
    tow_entry_make_id("alice.msl", id, sizeof id);
    assert_string_equal(id, "alice");
    tow_entry_make_id("<script>.msl", id, sizeof id);
    assert_string_equal(id, "_script_");
    tow_entry_make_id("..msl", id, sizeof id);
    assert_string_equal(id, "_");
    tow_entry_make_id(".msl", id, sizeof id);
    assert_string_equal(id, "entry");
    tow_entry_make_id("a b/c\xff.msl", id, sizeof id);
    assert_string_equal(id, "a_b_c_");
    char longname[300];
    memset(longname, 'x', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    tow_entry_make_id(longname, id, sizeof id);
    assert_true(strlen(id) < TOW_BRACKET_ID_MAX - 7);
    char ids[3][TOW_BRACKET_ID_MAX] = {"a_b", "a_b", "a_b"};
    tow_entry_unique_ids(ids, 3);
    assert_string_equal(ids[0], "a_b");
    assert_string_equal(ids[1], "a_b-2");
    assert_string_equal(ids[2], "a_b-3");
}

static void test_report_escaping_and_json(void **state)
{
    (void)state;
    enum { N = 3 };
    tow_bracket_entry e[N];
    make_entries(e, N);
    snprintf(e[0].muscle_name, sizeof e[0].muscle_name, "<script>alert(1)</script>");
    snprintf(e[1].file, sizeof e[1].file, "bad\xff\"name'<b>.msl");
    snprintf(e[2].muscle_name, sizeof e[2].muscle_name, "../../x");
    double strength[N] = {3, 2, 1};
    synth s = {e, strength};
    int order[N] = {0, 1, 2};
    tow_bracket b;
    tow_bracket_init(&b, order, N);
    tow_bracket_run_options run = run_with(synth_play, &s, 1);
    tow_bracket_run(&b, e, &run);
    char *reason = strdup("x.msl:3: error: expected </script><!-- here");
    tow_excluded dq = {"x", "x<i>.msl", 1, &reason};
    tow_report rep = {.kind = "tournament", .entries = e, .entry_count = N, .disq = &dq,
                      .disq_count = 1, .seeding = "name", .bracket = &b};

    char *html = tow_report_html(&rep);
    assert_non_null(html);
    assert_null(strstr(html, "<script>alert"));
    assert_null(strstr(html, "<i>"));
    assert_null(strstr(html, "<!-- here"));
    assert_non_null(strstr(html, "&lt;script&gt;alert(1)&lt;/script&gt;"));
    assert_non_null(strstr(html, "id=\"bracket\""));
    /* Exactly two script elements: the data and the viewer. */
    int opens = 0, closes = 0;
    for (const char *p = html; (p = strstr(p, "<script")); p++)
        opens++;
    for (const char *p = html; (p = strstr(p, "</script")); p++)
        closes++;
    assert_int_equal(opens, 2);
    assert_int_equal(closes, 2);
    /* Offline: no URL but the SVG namespace name, nothing loaded by src;
     * links only within the page or to the output folder's own files. */
    for (const char *p = html; (p = strstr(p, "http")); p++)
        assert_true(!strncmp(p, "http://www.w3.org/2000/svg", 26) ||
                    !strncmp(p, "http-equiv", 10));
    assert_null(strstr(html, "src="));
    for (const char *p = html; (p = strstr(p, "href=\"")); p++)
        assert_true(p[6] == '#' || !strncmp(p + 6, "matches/", 8) || !strncmp(p + 6, "entries/", 8));
    free(html);

    char *js = tow_report_results_json(&rep);
    assert_non_null(js);
    json_error_t jerr;
    json_t *root = json_loads(js, 0, &jerr);
    assert_non_null(root);
    json_t *ms = json_object_get(root, "matches");
    assert_int_equal(json_array_size(ms), 2);
    json_t *final = json_array_get(ms, 1);
    assert_int_equal(json_integer_value(json_object_get(final, "round")), 2);
    assert_string_equal(json_string_value(json_object_get(final, "winner")), "e01");
    assert_string_equal(json_string_value(json_object_get(final, "tiebreak")), "none");
    assert_true(json_is_real(json_object_get(final, "x1")));
    assert_string_equal(json_string_value(json_object_get(root, "champion")), "e01");
    json_t *dqs = json_object_get(root, "disqualified");
    assert_int_equal(json_array_size(dqs), 1);
    /* The invalid byte of the file name became U+FFFD, not a failed document. */
    json_t *ents = json_object_get(root, "entrants");
    assert_non_null(strstr(json_string_value(json_object_get(json_array_get(ents, 1), "file")),
                           "\xef\xbf\xbd"));
    json_decref(root);
    free(js);

    char *text = tow_report_text(&rep);
    assert_non_null(strstr(text, "Champion: e01"));
    free(text);
    free(reason);
    tow_bracket_free(&b);
}

/* results.json of a league: the streamed matches and margin matrix hold
 * exactly the league's numbers, one element per line; an entry id that
 * happens to hold the streaming placeholder makes the writer print the
 * ordinary tree instead, with the same content. */
static void check_league_json(const char *js, const tow_league *lg, const tow_bracket_entry *e,
                              const double *strength)
{
    json_error_t jerr;
    json_t *root = json_loads(js, 0, &jerr);
    if (!root)
        fail_msg("results.json does not parse: %s (line %d)", jerr.text, jerr.line);
    json_t *ms = json_object_get(root, "matches");
    assert_int_equal(json_array_size(ms), (size_t)lg->match_count);
    for (int k = 0; k < lg->match_count; k++) {
        json_t *m = json_array_get(ms, (size_t)k);
        assert_true(json_real_value(json_object_get(m, "x1")) == lg->matches[k].result.x1_m);
        assert_string_equal(json_string_value(json_object_get(m, "left")),
                            e[lg->matches[k].left].id);
        if (strength) {   /* what synth_play's strengths make of the pair */
            int l = lg->matches[k].left, r = lg->matches[k].right;
            assert_close(json_real_value(json_object_get(m, "x1")),
                         1e-3 * (strength[r] - strength[l]), 1e-15);
            assert_string_equal(json_string_value(json_object_get(m, "right")), e[r].id);
            assert_string_equal(json_string_value(json_object_get(m, "winner")),
                                e[strength[l] > strength[r] ? l : r].id);
        }
    }
    json_t *pull = json_object_get(json_object_get(root, "margin_matrix"), "pull");
    assert_int_equal(json_array_size(pull), (size_t)lg->n);
    for (int i = 0; i < lg->n; i++)
        for (int j = 0; j < lg->n; j++) {
            double v = json_number_value(json_array_get(json_array_get(pull, (size_t)i), (size_t)j));
            assert_true(v == lg->pull_m[i * lg->n + j]);
            if (strength)
                assert_close(v, 1e-3 * (strength[i] - strength[j]), 1e-15);
        }
    assert_string_equal(json_string_value(json_object_get(root, "champion")),
                        e[lg->standings[0].entry].id);
    json_decref(root);
}

static int count_lines_starting(const char *text, const char *prefix)
{
    int count = 0;
    size_t n = strlen(prefix);
    for (const char *p = text; p; p = strchr(p, '\n'), p = p ? p + 1 : NULL)
        count += strncmp(p, prefix, n) == 0;
    return count;
}

static void test_league_json_streamed(void **state)
{
    (void)state;
    enum { N = 6 };
    tow_bracket_entry e[N];
    make_entries(e, N);
    double strength[N] = {1, 5, 3, 2, 4, 3.5};
    synth s = {e, strength};
    tow_bracket_run_options run = run_with(synth_play, &s, 1);
    tow_league lg;
    assert_int_equal(tow_league_run(&lg, e, N, &run, 4), 0);
    tow_report rep = {.kind = "league", .entries = e, .entry_count = N, .seeding = "name",
                      .league = &lg};
    char *js = tow_report_results_json(&rep);
    assert_non_null(js);
    check_league_json(js, &lg, e, strength);
    assert_int_equal(count_lines_starting(js, "  {\"round\": "), N * (N - 1) / 2);
    assert_int_equal(count_lines_starting(js, "   [0.0, "), 1);   /* row 1: e01 vs itself first */
    assert_true(js[strlen(js) - 1] == '\n');
    free(js);
    /* The placeholder inside an id: no streaming, same document content. */
    snprintf(e[2].id, sizeof e[2].id, "\x1ftow:matches\x1f");
    js = tow_report_results_json(&rep);
    assert_non_null(js);
    check_league_json(js, &lg, e, strength);
    assert_int_equal(count_lines_starting(js, "  {\"round\": "), 0);
    free(js);
    tow_league_free(&lg);
}

static void test_thin_trajectory(void **state)
{
    (void)state;
    tow_match_result r;
    memset(&r, 0, sizeof r);
    r.trajectory.count = r.trajectory.capacity = 1001;
    r.trajectory.rows = calloc(1001, sizeof(tow_sample));
    for (int i = 0; i < 1001; i++)
        r.trajectory.rows[i].time_s = i * 0.001;
    assert_int_equal(tow_match_thin_trajectory(&r, 0.005), 0);
    assert_int_equal(r.trajectory.count, 201);
    assert_close(r.trajectory.rows[1].time_s, 0.005, 1e-12);
    assert_close(r.trajectory.rows[200].time_s, 1.0, 1e-12);
    tow_match_result_free(&r);
}

/* One naming of rounds and one rounding (issue 14): values known by hand. */
static void test_report_names_and_rounding(void **state)
{
    (void)state;
    char b[64];
    assert_string_equal(tow_report_round_name(1, 4, b, sizeof b), "Round 1");
    assert_string_equal(tow_report_round_name(2, 4, b, sizeof b), "Quarterfinals");
    assert_string_equal(tow_report_round_name(3, 4, b, sizeof b), "Semifinals");
    assert_string_equal(tow_report_round_name(4, 4, b, sizeof b), "Final");
    assert_string_equal(tow_report_round_name(2, 7, b, sizeof b), "Round 2");
    assert_string_equal(tow_report_match_label(2, 1, 4, b, sizeof b), "Quarterfinal 2");
    assert_string_equal(tow_report_match_label(3, 0, 4, b, sizeof b), "Semifinal 1");
    assert_string_equal(tow_report_match_label(4, 0, 4, b, sizeof b), "Final");
    assert_string_equal(tow_report_match_label(1, 4, 6, b, sizeof b), "Round 1, match 5");
    assert_string_equal(tow_report_match_label(0, 16, 0, b, sizeof b), "Match 17");
    assert_string_equal(tow_report_mm(-0.041657, b, sizeof b), "-41.657");
    assert_string_equal(tow_report_mm(0.000912, b, sizeof b), "+0.912");
    assert_string_equal(tow_report_mm(0.0, b, sizeof b), "+0.000");
    assert_string_equal(tow_report_mm(-0.0, b, sizeof b), "+0.000");    /* a mirrored tie */
    assert_string_equal(tow_report_mm(-4e-7, b, sizeof b), "-0.000");   /* a hair left */
    assert_string_equal(tow_report_mm(NAN, b, sizeof b), "n/a");
    setenv("SOURCE_DATE_EPOCH", "0", 1);
    assert_string_equal(tow_report_date_utc(b, sizeof b), "1970-01-01T00:00:00Z");
    setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
    assert_string_equal(tow_report_date_utc(b, sizeof b), "2023-11-14T22:13:20Z");
    unsetenv("SOURCE_DATE_EPOCH");
}

/* The page carries every module of report/page/ (compiled in at build
 * time) and the bracket's names as the text bracket has them. */
static void test_report_page_has_its_modules(void **state)
{
    (void)state;
    enum { N = 5 };
    tow_bracket_entry e[N];
    make_entries(e, N);
    double strength[N] = {5, 4, 3, 2, 1};
    synth s = {e, strength};
    int order[N] = {0, 1, 2, 3, 4};
    tow_bracket b;
    tow_bracket_init(&b, order, N);
    tow_bracket_run_options run = run_with(synth_play, &s, 1);
    tow_bracket_run(&b, e, &run);
    tow_report rep = {.kind = "tournament", .entries = e, .entry_count = N, .seeding = "name",
                      .bracket = &b};
    char *html = tow_report_html(&rep), *text = tow_report_text(&rep);
    assert_non_null(html);
    assert_non_null(text);
    assert_non_null(strstr(html, "var TowChart"));
    assert_non_null(strstr(html, "var TowViewer"));
    assert_non_null(strstr(html, "var TowEntry"));
    assert_non_null(strstr(html, "data-ready"));        /* page.js */
    assert_non_null(strstr(html, ":root {"));           /* page.css */
    /* 5 entrants: 3 rounds; both outputs call them the same. */
    assert_non_null(strstr(text, "\nQuarterfinals\n"));
    assert_non_null(strstr(html, ">Quarterfinals<"));
    assert_non_null(strstr(html, ">Final<"));
    assert_non_null(strstr(html, "id=\"legend\""));
    free(html);
    free(text);
    tow_bracket_free(&b);
}

/* e is the entrant of muscle m (not seeded, no qualifying pull yet). */
static void assert_entrant(const tow_bracket_entry *e, const char *id, const char *file,
                           const tow_muscle *m, const char *sha256, int reference)
{
    assert_string_equal(e->id, id);
    assert_string_equal(e->file, file);
    assert_string_equal(e->muscle_name, m->name);
    assert_string_equal(e->sha256, sha256);
    assert_int_equal(e->reference, reference);
    assert_int_equal(e->seed, 0);
    assert_true(isnan(e->qualifying_pull_m));
    assert_ptr_equal(e->muscle, m);
}

/* The one house loader: the file given, or $TOW_DATA_DIR/house.msl; the
 * reference entrant made by tow_match_entrant; one message when it fails. */
static void test_house_load(void **state)
{
    (void)state;
    char path[4096];
    tow_muscle m;
    tow_bracket_entry h;
    tow_diag_list d = {0};
    assert_int_equal(tow_house_load(TOW_SOURCE_ROOT "/constraints/house.msl", path, sizeof path,
                                    &m, &h, &d), 0);
    assert_int_equal(d.error_count, 0);
    assert_string_equal(path, TOW_SOURCE_ROOT "/constraints/house.msl");
    assert_entrant(&h, "house", "house.msl", &m, "", 1);
    assert_close(m.max_force_N, 350.0, 0.0);
    tow_muscle_free(&m);

    /* not given: found through $TOW_DATA_DIR */
    const char *old = getenv("TOW_DATA_DIR");
    char *saved = old ? strdup(old) : NULL;
    setenv("TOW_DATA_DIR", TOW_SOURCE_ROOT "/constraints", 1);
    assert_int_equal(tow_house_load(NULL, path, sizeof path, &m, &h, &d), 0);
    assert_string_equal(path, TOW_SOURCE_ROOT "/constraints/house.msl");
    assert_int_equal(h.reference, 1);
    tow_muscle_free(&m);
    /* nowhere to be found (nothing beside the test program either) */
    setenv("TOW_DATA_DIR", "/nonexistent", 1);
    assert_int_equal(tow_house_load(NULL, path, sizeof path, &m, &h, &d), -1);
    assert_int_equal(d.error_count, 1);
    assert_non_null(strstr(d.items[0].message, "cannot find the house muscle"));
    tow_diag_free(&d);
    if (saved)
        setenv("TOW_DATA_DIR", saved, 1);
    else
        unsetenv("TOW_DATA_DIR");
    free(saved);
    /* a file with no muscle: the reader's reasons, then the one line */
    assert_int_equal(tow_house_load(TOW_SOURCE_ROOT "/constraints/rules.txt", path, sizeof path,
                                    &m, &h, &d), -1);
    assert_true(d.error_count >= 1);
    assert_string_equal(d.items[d.count - 1].message,
                        "the house muscle must load with exactly one muscle");
    tow_diag_free(&d);
}

/* The entrant constructor copies what it is given and nothing else. */
static void test_match_entrant(void **state)
{
    (void)state;
    tow_muscle m;
    fixture_house(&m, "probe");
    tow_bracket_entry e;
    memset(&e, 0x5a, sizeof e);
    tow_match_entrant(&e, "alice", "alice file.msl", &m, "ab12");
    assert_entrant(&e, "alice", "alice file.msl", &m, "ab12", 0);
    tow_match_entrant(&e, "nobody", NULL, NULL, NULL);
    assert_string_equal(e.file, "");
    assert_string_equal(e.muscle_name, "");
    assert_string_equal(e.sha256, "");
    assert_null(e.muscle);
    tow_muscle_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_house_load),
        cmocka_unit_test(test_match_entrant),
        cmocka_unit_test(test_seed_slots_16_known),
        cmocka_unit_test(test_bracket_sizes_1_to_33),
        cmocka_unit_test(test_seeds_1_2_meet_only_in_final),
        cmocka_unit_test(test_decide_chain),
        cmocka_unit_test(test_mirror_decision_synthetic),
        cmocka_unit_test(test_identical_entries_go_to_seed),
        cmocka_unit_test(test_mirror_exact_engine),
        cmocka_unit_test(test_parallel_same_results),
        cmocka_unit_test(test_splitmix64_reference),
        cmocka_unit_test(test_seeding_methods),
        cmocka_unit_test(test_league_standings),
        cmocka_unit_test(test_league_margin_band),
        cmocka_unit_test(test_league_run_synthetic),
        cmocka_unit_test(test_ids),
        cmocka_unit_test(test_report_escaping_and_json),
        cmocka_unit_test(test_league_json_streamed),
        cmocka_unit_test(test_thin_trajectory),
        cmocka_unit_test(test_report_names_and_rounding),
        cmocka_unit_test(test_report_page_has_its_modules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
