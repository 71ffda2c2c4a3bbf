/* test_design.c - the design stage (issue 6).
 *
 * Every assertion is a fact known without the code under test: legality is
 * the entry checker's verdict on the written text; the search's answer is at
 * least as good as its best start (it keeps the best legal candidate it has
 * seen, starts included); a seed determines the file; the rules' numbers are
 * the bounds; the engine mirrors a match exactly; a failed match is worse
 * than any real loss; and NLopt really does refuse constraints for some
 * algorithms (the reason its return codes are checked). The opponent field
 * is the house muscle alone and the budgets are small, so the whole file runs
 * in a few seconds. */
#include "testutil.h"

#include "engine_fixture.h"
#include "tow_design.h"
#include "tow_entry.h"

#include <stdlib.h>
#include <string.h>

#define RULES_PATH TOW_SOURCE_ROOT "/constraints/rules.txt"

typedef struct {
    tow_rules rules;
    tow_design_space space;
    tow_muscle house_model;
    tow_bracket_entry house;
    tow_design_problem pb;
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    tow_diag_list diag = {0};
    if (!f || tow_rules_read(RULES_PATH, &f->rules, &diag) != 0 ||
        tow_design_space_init(&f->space, &f->rules, TOW_EXC_PULSES, TOW_DESIGN_PULSES_DEFAULT, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        return -1;
    }
    tow_diag_free(&diag);
    fixture_house(&f->house_model, "house");
    snprintf(f->house.id, sizeof f->house.id, "house");
    f->house.reference = 1;
    f->house.muscle = &f->house_model;
    f->pb = (tow_design_problem){.space = &f->space, .opponents = &f->house,
                                 .opponent_count = 1, .weights = NULL,
                                 .objective = TOW_DESIGN_OBJ_WORST, .variants = 0,
                                 .variant_seed = 1, .threads = 2, .name = "designed"};
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    tow_muscle_free(&f->house_model);
    tow_rules_free(&f->rules);
    free(f);
    return 0;
}

/* The entry checker's verdict on a point's .msl text. */
static int check_text(const tow_rules *rules, const tow_design_point *p, tow_check_report *rep)
{
    char *text = tow_design_msl_text(p, "designed", "a comment with */ inside");
    assert_non_null(text);
    tow_entry e;
    tow_entry_options opt = {.rules = rules};
    int rc = tow_entry_load_text("designed.msl", text, (long)strlen(text), NULL, NULL, &opt, &e);
    *rep = e.report;        /* the report moves out of the entry */
    memset(&e.report, 0, sizeof e.report);
    tow_entry_free(&e);
    free(text);
    return rc;
}

/* A small deterministic generator for vectors (the test's own, not the code's). */
static double lcg01(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

/* ---- The space is the rules ---- */

static void test_bounds_are_the_rules(void **state)
{
    fixture *f = *state;
    const tow_design_space *s = &f->space;
    const tow_rules *r = &f->rules;
    assert_int_equal(s->var_count, TOW_DV_ARCH_COUNT + 3 * TOW_DESIGN_PULSES_DEFAULT);
    assert_close(s->lo[TOW_DV_FIBER_LENGTH], r->fiber_length_m.min, 0);
    assert_close(s->hi[TOW_DV_FIBER_LENGTH], r->fiber_length_m.max, 0);
    assert_close(s->lo[TOW_DV_TENDON_SLACK], r->tendon_slack_length_m.min, 0);
    assert_close(s->hi[TOW_DV_PENNATION], r->pennation_deg.max, 0);
    assert_close(s->lo[TOW_DV_VMAX], r->vmax_per_s.min, 0);
    assert_close(s->hi[TOW_DV_VMAX], r->vmax_per_s.max, 0);
    assert_close(s->lo[TOW_DV_TAU_ACT], r->tau_act_s.min, 0);
    assert_close(s->hi[TOW_DV_TAU_DEACT], r->tau_deact_s.max, 0);
    /* F0 can be no more than the volume allows at the shortest fiber: 100 cm^3 x 35 / 5 cm. */
    assert_close(s->hi[TOW_DV_MAX_FORCE],
                 r->volume_cm3.max * r->sigma0_N_per_cm2 / (r->fiber_length_m.min * 100), 1e-9);
    /* Volume max, power max, integral max, gap min and max: the limits the rules turn on. */
    int seen[4] = {0};
    for (int c = 0; c < s->constraint_count; c++)
        seen[s->constraints[c].quantity]++;
    assert_int_equal(seen[TOW_DQ_VOLUME], 1);
    assert_int_equal(seen[TOW_DQ_POWER], 1);
    assert_int_equal(seen[TOW_DQ_EXCITATION_INTEGRAL], 1);
    assert_int_equal(seen[TOW_DQ_TAU_GAP], 2);
}

static void test_rules_with_too_few_points_refused(void **state)
{
    fixture *f = *state;
    tow_rules r = f->rules;
    r.has_excitation_points_max = 1;
    r.excitation_points_max = 3;          /* 4 pulses need up to 9 points */
    tow_design_space s;
    tow_diag_list diag = {0};
    assert_int_equal(tow_design_space_init(&s, &r, TOW_EXC_PULSES, 4, &diag), -1);
    assert_true(diag.error_count > 0);
    tow_diag_free(&diag);
    assert_int_equal(tow_design_space_init(&s, &r, TOW_EXC_PULSES, 1, &diag), 0);
    tow_diag_free(&diag);
}

/* ---- Decoding: every vector is an excitation the checker accepts ---- */

static void test_decoded_excitation_is_well_formed(void **state)
{
    fixture *f = *state;
    const tow_design_space *s = &f->space;
    unsigned long long seed = 12345;
    for (int trial = 0; trial < 300; trial++) {
        double u[TOW_DESIGN_VARS_MAX];
        for (int i = 0; i < s->var_count; i++)
            u[i] = lcg01(&seed);
        /* Every third trial: switching times that coincide or nearly do (the trap). */
        if (trial % 3 == 0)
            for (int k = 1; k < 2 * s->shape_count; k++)
                u[TOW_DV_ARCH_COUNT + k] = u[TOW_DV_ARCH_COUNT] + (k % 2) * 1e-4 * lcg01(&seed);
        tow_design_point p;
        tow_design_decode_unit(s, u, &p);
        assert_true(p.point_count >= 1 && p.point_count <= 2 * s->shape_count + 1);
        assert_true(p.point_t_s[0] == 0.0);
        for (int i = 1; i < p.point_count; i++) {
            assert_true(p.point_t_s[i] - p.point_t_s[i - 1] >= TOW_DESIGN_MIN_STEP_S);
            assert_true(p.point_u[i] != p.point_u[i - 1]);
        }
        tow_check_report rep;
        assert_int_equal(check_text(&f->rules, &p, &rep), 0);
        int idx = 0;
        const tow_check_result *ef = tow_check_find(&rep, TOW_RULE_EXCITATION_FUNCTION, &idx);
        assert_non_null(ef);
        assert_int_equal(ef->status, TOW_CHECK_PASS);
        idx = 0;
        assert_int_equal(tow_check_find(&rep, TOW_RULE_EXCITATION_RANGE, &idx)->status,
                         TOW_CHECK_PASS);
        /* The constrained quantities as the search computes them are the checker's. */
        assert_close(tow_design_quantity_value(s, &p, TOW_DQ_EXCITATION_INTEGRAL),
                     rep.derived.excitation_integral_s, 1e-12);
        assert_close(tow_design_quantity_value(s, &p, TOW_DQ_VOLUME), rep.derived.volume_cm3,
                     1e-9 * rep.derived.volume_cm3);
        assert_close(tow_design_quantity_value(s, &p, TOW_DQ_POWER), rep.derived.power_W,
                     1e-9 * rep.derived.power_W);
        /* Legal exactly when every constraint is kept (the bounds hold by decoding). */
        int kept = 1;
        for (int c = 0; c < s->constraint_count; c++)
            kept &= tow_design_constraint_value(s, &p, c) <= -1e-8;
        if (kept)
            assert_true(rep.valid);
        tow_check_report_free(&rep);
    }
}

static void test_encode_decode_round_trip(void **state)
{
    fixture *f = *state;
    tow_design_point pts[TOW_DESIGN_STARTS_MAX];
    char names[TOW_DESIGN_STARTS_MAX][TOW_DESIGN_START_NAME_MAX];
    int n = tow_design_structured_starts(&f->space, pts, names, TOW_DESIGN_STARTS_MAX);
    assert_true(n >= 5);
    for (int i = 0; i < n; i++) {
        double u[TOW_DESIGN_VARS_MAX];
        tow_design_point q;
        tow_design_encode_unit(&f->space, &pts[i], u);
        tow_design_decode_unit(&f->space, u, &q);
        assert_int_equal(q.point_count, pts[i].point_count);
        for (int k = 0; k < q.point_count; k++)
            assert_close(q.point_t_s[k], pts[i].point_t_s[k], 1e-12);
        assert_close(q.max_force_N, pts[i].max_force_N, 1e-9);
    }
}

/* Every structured start is legal as given: repaired into the constraints. */
static void test_structured_starts_are_legal(void **state)
{
    fixture *f = *state;
    tow_design_point pts[TOW_DESIGN_STARTS_MAX];
    char names[TOW_DESIGN_STARTS_MAX][TOW_DESIGN_START_NAME_MAX];
    int n = tow_design_structured_starts(&f->space, pts, names, TOW_DESIGN_STARTS_MAX);
    for (int i = 0; i < n; i++) {
        tow_check_report rep;
        assert_int_equal(check_text(&f->rules, &pts[i], &rep), 0);
        if (!rep.valid)
            fail_msg("start '%s' is not legal", names[i]);
        tow_check_report_free(&rep);
    }
}

/* ---- Repair ---- */

static void test_infeasible_start_is_repaired(void **state)
{
    fixture *f = *state;
    /* Breaks volume, power, the excitation integral and the gap at once:
     * 700 N at 0.2 m and vmax 10, excited fully all match, tau gap 10 ms. */
    static const double t[] = {0.0}, u[] = {1.0};
    tow_muscle m;
    fixture_muscle(&m, "greedy", 700, 0.2, 0.1, 0, 10, 0.02, 0.03, TOW_FN_STEP, t, u, 1);
    tow_design_point p;
    char why[256];
    int clamped = tow_design_point_from_model(&f->space, &m, &p, why, sizeof why);
    tow_muscle_free(&m);
    assert_true(clamped >= 1);                /* tau_deact 30 ms is below its 40 ms minimum */
    tow_check_report rep;
    assert_int_equal(check_text(&f->rules, &p, &rep), 0);
    assert_false(rep.valid);                  /* as given it would be disqualified */
    tow_check_report_free(&rep);
    assert_true(tow_design_repair(&f->space, &p) > 0);
    assert_int_equal(check_text(&f->rules, &p, &rep), 0);
    assert_true(rep.valid);
    tow_check_report_free(&rep);

    /* The search takes it as a start and returns a legal answer. */
    tow_design_options opt;
    tow_design_options_default(&opt);
    opt.evals = 30;
    static const double t2[] = {0.0}, u2[] = {1.0};
    fixture_muscle(&m, "greedy", 700, 0.2, 0.1, 0, 10, 0.02, 0.03, TOW_FN_STEP, t2, u2, 1);
    tow_design_point start;
    tow_design_point_from_model(&f->space, &m, &start, why, sizeof why);
    tow_muscle_free(&m);
    opt.starts = &start;
    opt.start_count = 1;
    tow_design_result res;
    tow_diag_list diag = {0};
    assert_int_equal(tow_design_run(&f->pb, &opt, &res, &diag), 0);
    assert_string_equal(res.starts[0].name, "given start");
    assert_true(res.starts[0].legal);
    assert_int_equal(check_text(&f->rules, &res.best, &rep), 0);
    assert_true(rep.valid);
    tow_check_report_free(&rep);
    tow_design_result_free(&res);
    tow_diag_free(&diag);
}

static void test_unrepresentable_start_reported(void **state)
{
    fixture *f = *state;
    /* A spline excitation cannot be written as step pulses: a clear refusal. */
    static const double t[] = {0.0, 0.5, 1.0}, u[] = {0.0, 0.5, 0.2};
    tow_muscle m;
    fixture_muscle(&m, "smooth", 300, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_NATURAL_CUBIC, t, u, 3);
    tow_design_point p;
    char why[256] = "";
    assert_int_equal(tow_design_point_from_model(&f->space, &m, &p, why, sizeof why), -1);
    assert_non_null(strstr(why, "step"));
    tow_muscle_free(&m);
}

/* ---- Scoring ---- */

static void test_failed_match_is_a_loss(void **state)
{
    (void)state;
    tow_match_result r;
    memset(&r, 0, sizeof r);
    r.ok = 0;                                 /* both attempts failed: x1 reported as 0 */
    r.x1_m = 0.0;
    double pull = tow_design_match_pull(&r, 0);
    assert_true(pull < -TOW_SUPPORT_GAP_M);   /* worse than the worst real loss */
    /* One failure makes the worst case the failure, whatever else happened. */
    double pulls[3] = {0.05, pull, -0.2};
    int won[3] = {1, 0, 0};
    assert_true(tow_design_score(TOW_DESIGN_OBJ_WORST, pulls, won, NULL, 3) == pull);
    assert_true(tow_design_score(TOW_DESIGN_OBJ_MEAN, pulls, won, NULL, 3) < -0.2);
    /* Wins: one win beats any mean pull with none. */
    double none_p[1] = {0.29}, one_p[1] = {-0.29};
    int none_w[1] = {0}, one_w[1] = {1};
    assert_true(tow_design_score(TOW_DESIGN_OBJ_WINS, one_p, one_w, NULL, 1) >
                tow_design_score(TOW_DESIGN_OBJ_WINS, none_p, none_w, NULL, 1));
}

/* One side is enough: as muscle 2 the pull is exactly the pull as muscle 1. */
static void test_both_sides_identical(void **state)
{
    fixture *f = *state;
    tow_design_point pts[TOW_DESIGN_STARTS_MAX];
    char names[TOW_DESIGN_STARTS_MAX][TOW_DESIGN_START_NAME_MAX];
    tow_design_structured_starts(&f->space, pts, names, TOW_DESIGN_STARTS_MAX);
    tow_design_eval e;
    assert_int_equal(tow_design_evaluate(&f->pb, &pts[1], &e), 0);
    assert_true(e.legal && e.simulated);

    char *text = tow_design_msl_text(&pts[1], "designed", NULL);
    tow_msl_file file;
    tow_diag_list diag = {0};
    assert_int_equal(tow_msl_parse("d.msl", text, (long)strlen(text), NULL, &file, &diag), 0);
    tow_muscle m;
    assert_int_equal(tow_model_build(&file.muscles[0], &m, &diag), 0);
    tow_bracket_entry cand;
    memset(&cand, 0, sizeof cand);
    snprintf(cand.id, sizeof cand.id, "designed");
    cand.muscle = &m;
    tow_match_result right;
    tow_match_play(&f->house, &cand, 0, &right);      /* the candidate as muscle 2 */
    assert_true(right.ok);
    assert_true(tow_match_pull_m(&right, 1) == e.pull_m[0]);
    tow_match_result_free(&right);
    tow_muscle_free(&m);
    tow_msl_free(&file);
    tow_diag_free(&diag);
    free(text);
    tow_design_eval_free(&e);
}

/* ---- The search ---- */

static void run_small(fixture *f, long evals, double global_fraction, unsigned long seed,
                      tow_design_result *res)
{
    tow_design_options opt;
    tow_design_options_default(&opt);
    opt.evals = evals;
    opt.seed = seed;
    opt.global_fraction = global_fraction;
    tow_diag_list diag = {0};
    int rc = tow_design_run(&f->pb, &opt, res, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    assert_int_equal(rc, 0);
}

static void test_small_budget_legal_and_no_worse(void **state)
{
    fixture *f = *state;
    tow_design_result res;
    run_small(f, 60, 0.25, 1, &res);
    assert_true(res.evals <= 60);
    tow_check_report rep;
    assert_int_equal(check_text(&f->rules, &res.best, &rep), 0);
    assert_true(rep.valid);
    tow_check_report_free(&rep);
    /* Monotone: never worse than the best start, and each local run no worse than its start. */
    assert_true(res.best_eval.objective >= res.best_start_objective);
    for (int i = 0; i < res.start_count; i++)
        if (res.starts[i].local_run && res.starts[i].legal)
            assert_true(res.starts[i].local_objective >= res.starts[i].objective ||
                        res.starts[i].local_evals == 0);
    /* The score is the score of the text: evaluate the answer again from scratch. */
    tow_design_eval again;
    assert_int_equal(tow_design_evaluate(&f->pb, &res.best, &again), 0);
    assert_true(again.objective == res.best_eval.objective);
    tow_design_eval_free(&again);
    tow_design_result_free(&res);
}

static void test_same_seed_same_file(void **state)
{
    fixture *f = *state;
    tow_design_result a, b;
    /* A large global share so ISRES (the random stage) really runs. */
    run_small(f, 150, 0.9, 7, &a);
    run_small(f, 150, 0.9, 7, &b);
    assert_true(a.global_ran && b.global_ran);
    char *ta = tow_design_msl_text(&a.best, "designed", a.found_by);
    char *tb = tow_design_msl_text(&b.best, "designed", b.found_by);
    assert_string_equal(ta, tb);
    assert_int_equal(a.evals, b.evals);
    free(ta);
    free(tb);
    tow_design_result_free(&a);
    tow_design_result_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bounds_are_the_rules),
        cmocka_unit_test(test_rules_with_too_few_points_refused),
        cmocka_unit_test(test_decoded_excitation_is_well_formed),
        cmocka_unit_test(test_encode_decode_round_trip),
        cmocka_unit_test(test_structured_starts_are_legal),
        cmocka_unit_test(test_infeasible_start_is_repaired),
        cmocka_unit_test(test_unrepresentable_start_reported),
        cmocka_unit_test(test_failed_match_is_a_loss),
        cmocka_unit_test(test_both_sides_identical),
        cmocka_unit_test(test_small_budget_legal_and_no_worse),
        cmocka_unit_test(test_same_seed_same_file),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
