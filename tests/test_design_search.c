/* test_design_search.c - the power and the determinism of the design search,
 * and the claims of the metagame (issue 13).
 *
 * Known without the code under test: a hand-written strong design and its
 * pulls, played by tow_match_play on the text the test wrote itself; the
 * matches of any written file, replayed from its text; and that a batch of
 * candidates must score each exactly as a batch of one does. The field is
 * three files of the repository (house, sprinter, steady) and the budgets
 * are small, so this file runs in seconds. */
#include "testutil.h"

#include "tow_design.h"
#include "tow_entry.h"

#include <stdlib.h>
#include <string.h>

#define ROOT TOW_SOURCE_ROOT

typedef struct {
    tow_rules rules;
    tow_design_space space;         /* train family, default knots */
    tow_design_field field;         /* house, sprinter, steady */
    tow_design_problem pb;          /* worst case, no variants */
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    tow_diag_list diag = {0};
    if (!f || tow_rules_read(ROOT "/constraints/rules.txt", &f->rules, &diag) != 0 ||
        tow_design_space_init(&f->space, &f->rules, TOW_EXC_TRAIN, 0, &diag) != 0)
        return -1;
    tow_design_field_init(&f->field);
    const char *files[] = {ROOT "/constraints/house.msl", ROOT "/entries/sprinter.msl",
                           ROOT "/entries/steady.msl"};
    for (int i = 0; i < 3; i++)
        if (tow_design_field_add_path(&f->field, &f->rules, files[i], files[0], &diag) != 0) {
            tow_diag_print(&diag, stderr);
            return -1;
        }
    tow_diag_free(&diag);
    tow_design_field_finish(&f->field);
    f->pb = (tow_design_problem){.space = &f->space, .opponents = f->field.entries,
                                 .opponent_count = f->field.count, .weights = NULL,
                                 .objective = TOW_DESIGN_OBJ_WORST, .variants = 0,
                                 .variant_seed = 1, .threads = 2, .name = "designed"};
    *state = f;
    return f->field.count == 3 ? 0 : -1;
}

static int teardown(void **state)
{
    fixture *f = *state;
    tow_design_field_free(&f->field);
    tow_rules_free(&f->rules);
    free(f);
    return 0;
}

/* The smallest pull of an entry's text against the first n members of a
 * field, played match by match with tow_match_play (not the batch code);
 * wins counted too. The text must be legal. */
static double replay_worst(const tow_rules *rules, const char *text,
                           const tow_bracket_entry *field, int n, int *wins)
{
    tow_entry e;
    tow_entry_options opt = {.rules = rules};
    assert_int_equal(tow_entry_load_text("x.msl", text, (long)strlen(text), NULL, NULL, &opt, &e), 0);
    assert_true(e.report.valid);
    tow_bracket_entry me;
    memset(&me, 0, sizeof me);
    snprintf(me.id, sizeof me.id, "x");
    me.muscle = &e.model;
    double worst = 1e9;
    *wins = 0;
    for (int i = 0; i < n; i++) {
        tow_match_result r;
        tow_match_play(&me, &field[i], 0, &r);
        assert_true(r.ok);
        double pull = tow_match_pull_m(&r, 0);
        worst = pull < worst ? pull : worst;
        *wins += r.winner_side == 0;
        tow_match_result_free(&r);
    }
    tow_entry_free(&e);
    return worst;
}

/* A strong design written by hand (issue 13's structure: the volume and
 * power corner at the shortest fiber, tau 10 / 50 ms, full pulses every
 * 20 ms at half duty). */
static char *known_strong_text(void)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    fputs("beginmuscle known\nbeginpoints\n0 0 0 segment ground\n0.3 0 0 segment block\n"
          "endpoints\nmuscle_model 7\nmax_force 700\noptimal_fiber_length 0.05\n"
          "tendon_slack_length 0.2445\npennation_angle 0\nmax_contraction_velocity 5\n"
          "activation_timeconstant 0.01\ndeactivation_timeconstant 0.05\n"
          "excitation_format step_function\nbeginexcitation time\n", f);
    for (int k = 0; k < 50; k++)
        fprintf(f, "(%.3f, 1)\n(%.3f, 0)\n", 0.02 * k, 0.02 * k + 0.0099);
    fputs("endexcitation\nendmuscle\n", f);
    fclose(f);
    return buf;
}

static void run_epochs(fixture *f, const tow_design_problem *pb, long evals, unsigned long seed,
                       long epoch, tow_design_result *res)
{
    tow_design_options opt;
    tow_design_options_default(&opt);
    opt.evals = evals;
    opt.epoch_evals = epoch;
    opt.seed = seed;
    tow_diag_list diag = {0};
    int rc = tow_design_run(pb, &opt, res, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    assert_int_equal(rc, 0);
    (void)f;
}

static void run(fixture *f, const tow_design_problem *pb, long evals, unsigned long seed,
                tow_design_result *res)
{
    run_epochs(f, pb, evals, seed, 0, res);
}

/* More budget never gives a worse answer: a budget of several epochs first
 * runs exactly what one epoch's budget alone runs. */
static void test_more_budget_is_never_worse(void **state)
{
    fixture *f = *state;
    tow_design_result *one = calloc(1, sizeof *one), *four = calloc(1, sizeof *four);
    run_epochs(f, &f->pb, 50, 1, 50, one);
    run_epochs(f, &f->pb, 200, 1, 50, four);
    assert_int_equal(one->epochs, 1);
    assert_true(four->epochs >= 2);
    assert_true(four->evals <= 200 && four->evals > one->evals);
    assert_true(four->best_eval.objective >= one->best_eval.objective);
    /* The first epoch is the same run: the same starts scored the same. */
    for (int i = 0; i < one->start_count; i++)
        assert_true(one->starts[i].objective == four->starts[i].objective);
    tow_design_result_free(one);
    tow_design_result_free(four);
    free(one);
    free(four);
}

/* Search power: with a small budget the search comes within 5 % of the
 * hand-made strong design's worst pull on this field. */
static void test_finds_a_known_strong_design(void **state)
{
    fixture *f = *state;
    char *text = known_strong_text();
    int wins;
    double known = replay_worst(&f->rules, text, f->field.entries, f->field.count, &wins);
    free(text);
    assert_int_equal(wins, 3);
    assert_true(known > 0.015);              /* it is strong: it beats all three clearly */
    tow_design_result *res = calloc(1, sizeof *res);
    run(f, &f->pb, 150, 1, res);
    assert_true(res->evals <= 150);
    /* The answer's claim is its text's, replayed independently. */
    char *best = tow_design_msl_text(&res->best, "designed", NULL);
    double found = replay_worst(&f->rules, best, f->field.entries, f->field.count, &wins);
    free(best);
    assert_true(found == res->best_eval.nominal_worst_pull_m);
    if (!(found >= 0.95 * known))
        fail_msg("search found a worst pull of %.6f m, the known design has %.6f m", found, known);
    tow_design_result_free(res);
    free(res);
}

/* A batch scores each candidate exactly as a batch of one does. */
static void test_batch_equals_singles(void **state)
{
    fixture *f = *state;
    tow_design_problem pb = f->pb;
    pb.variants = 2;
    tow_design_point *pts = malloc(TOW_DESIGN_STARTS_MAX * sizeof *pts);
    char (*names)[TOW_DESIGN_START_NAME_MAX] = malloc(TOW_DESIGN_STARTS_MAX * sizeof *names);
    int n = tow_design_structured_starts(&f->space, pts, names, TOW_DESIGN_STARTS_MAX);
    assert_true(n >= 4);
    tow_design_eval batch[4], one;
    assert_int_equal(tow_design_evaluate_batch(&pb, pts, 4, batch), 0);
    for (int c = 0; c < 4; c++) {
        assert_int_equal(tow_design_evaluate(&pb, &pts[c], &one), 0);
        assert_true(one.objective == batch[c].objective);
        assert_memory_equal(one.pull_m, batch[c].pull_m, 3 * sizeof(double));
        assert_memory_equal(one.nominal_pull_m, batch[c].nominal_pull_m, 3 * sizeof(double));
        /* The robust pull is never above the pull as written. */
        for (int i = 0; i < 3; i++)
            assert_true(batch[c].pull_m[i] <= batch[c].nominal_pull_m[i]);
        tow_design_eval_free(&one);
        tow_design_eval_free(&batch[c]);
    }
    free(pts);
    free(names);
}

/* Determinism: the same seed gives the same file, whatever the thread count,
 * with the variants on (their signs come from the seed). */
static void test_same_seed_same_text_any_threads(void **state)
{
    fixture *f = *state;
    tow_design_problem pb = f->pb;
    pb.variants = 2;
    pb.variant_seed = 5;
    tow_design_result *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
    pb.threads = 1;
    run(f, &pb, 60, 5, a);
    pb.threads = 3;
    run(f, &pb, 60, 5, b);
    char *ta = tow_design_msl_text(&a->best, "designed", a->found_by);
    char *tb = tow_design_msl_text(&b->best, "designed", b->found_by);
    assert_string_equal(ta, tb);
    assert_true(a->best_eval.objective == b->best_eval.objective);
    free(ta);
    free(tb);
    tow_design_result_free(a);
    tow_design_result_free(b);
    free(a);
    free(b);
}

/* The metagame claims what its files do: for every round, the written
 * design replayed against the members before it gives the claimed worst
 * pull and wins, and `ok` is exactly "beats every one of them". */
static void test_metagame_rounds_claim_what_they_do(void **state)
{
    fixture *f = *state;
    tow_design_field pop;
    tow_design_field_init(&pop);
    tow_diag_list diag = {0};
    assert_int_equal(tow_design_field_add_path(&pop, &f->rules, ROOT "/entries/sprinter.msl",
                                               NULL, &diag), 0);
    assert_int_equal(tow_design_field_add_path(&pop, &f->rules, ROOT "/entries/steady.msl",
                                               NULL, &diag), 0);
    tow_design_field_finish(&pop);
    tow_metagame_options mo;
    memset(&mo, 0, sizeof mo);
    mo.rounds = 3;
    mo.mode = TOW_META_POPULATION;
    mo.warm_start = 1;
    tow_design_options_default(&mo.search);
    mo.search.evals = 45;
    tow_metagame_result res;
    assert_int_equal(tow_metagame_run(&pop, &f->pb, &mo, NULL, NULL, &res, &diag), 0);
    tow_diag_print(&diag, stderr);
    assert_int_equal(res.round_count, 3);
    assert_int_equal(pop.count, 2 + 3);
    for (int r = 0; r < 3; r++) {
        const tow_metagame_round *rd = &res.rounds[r];
        assert_int_equal(rd->before_count, 2 + r);
        assert_int_equal(rd->member, 2 + r);
        int wins;
        double worst = replay_worst(&f->rules, pop.texts[rd->member], pop.entries,
                                    rd->before_count, &wins);
        assert_true(worst == rd->worst_pull_m);
        assert_int_equal(wins, rd->wins);
        assert_int_equal(rd->ok, worst > TOW_MATCH_TIE_X_M && wins == rd->before_count);
        /* The league ranks everyone in the population after the round. */
        assert_int_equal(rd->standing_count, rd->before_count + 1);
        /* The previous design against this one, replayed from its own text. */
        if (r > 0) {
            double back = replay_worst(&f->rules, pop.texts[rd->member - 1],
                                       &pop.entries[rd->member], 1, &wins);
            assert_true(back == rd->previous_vs_new_m);
        }
    }
    tow_metagame_result_free(&res);
    tow_design_field_free(&pop);
    tow_diag_free(&diag);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_finds_a_known_strong_design),
        cmocka_unit_test(test_batch_equals_singles),
        cmocka_unit_test(test_more_budget_is_never_worse),
        cmocka_unit_test(test_same_seed_same_text_any_threads),
        cmocka_unit_test(test_metagame_rounds_claim_what_they_do),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
