/* test_design_families.c - the excitation families, repair and the robust
 * variants of the design search (issue 13).
 *
 * What is asserted is known without the code under test: the entry
 * checker's verdict on the written text, the checker's own derived numbers,
 * the rules' limits, the arithmetic of a pulse train (its integral is the sum
 * of its on-times), and the definition of a mirrored pair of variants. */
#include "testutil.h"

#include "engine_fixture.h"
#include "tow_design.h"
#include "tow_entry.h"

#include <stdlib.h>
#include <string.h>

#define RULES_PATH TOW_SOURCE_ROOT "/constraints/rules.txt"

typedef struct {
    tow_rules rules;
    tow_design_space space[TOW_EXC_FAMILY_COUNT];   /* one per family, default shapes */
    tow_design_point *p, *q;                        /* scratch points (heap: ~9 KB each) */
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    tow_diag_list diag = {0};
    if (!f || tow_rules_read(RULES_PATH, &f->rules, &diag) != 0)
        return -1;
    for (int k = 0; k < TOW_EXC_FAMILY_COUNT; k++)
        if (tow_design_space_init(&f->space[k], &f->rules, (tow_design_family)k, 0, &diag) != 0) {
            tow_diag_print(&diag, stderr);
            return -1;
        }
    f->p = malloc(sizeof *f->p);
    f->q = malloc(sizeof *f->q);
    *state = f;
    return f->p && f->q ? 0 : -1;
}

static int teardown(void **state)
{
    fixture *f = *state;
    tow_rules_free(&f->rules);
    free(f->p);
    free(f->q);
    free(f);
    return 0;
}

/* The entry checker's verdict on a point's .msl text. */
static void check_text(const tow_rules *rules, const tow_design_point *p, tow_check_report *rep)
{
    char *text = tow_design_msl_text(p, "designed", NULL);
    assert_non_null(text);
    tow_entry e;
    tow_entry_options opt = {.rules = rules};
    assert_int_equal(tow_entry_load_text("designed.msl", text, (long)strlen(text), NULL, NULL,
                                         &opt, &e), 0);
    *rep = e.report;
    memset(&e.report, 0, sizeof e.report);
    tow_entry_free(&e);
    free(text);
}

static double lcg01(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

/* Every vector of every family decodes to an excitation the checker
 * accepts as a function, with the checker's integral, volume and power. */
static void test_every_vector_is_an_excitation(void **state)
{
    fixture *f = *state;
    unsigned long long seed = 99;
    for (int k = 0; k < TOW_EXC_FAMILY_COUNT; k++) {
        const tow_design_space *s = &f->space[k];
        for (int trial = 0; trial < 120; trial++) {
            double u[TOW_DESIGN_VARS_MAX];
            for (int i = 0; i < s->var_count; i++)
                u[i] = lcg01(&seed);
            if (trial % 4 == 0)               /* the shortest periods: the most points */
                u[TOW_DV_ARCH_COUNT] = 0.0;
            tow_design_decode_unit(s, u, f->p);
            const tow_design_point *p = f->p;
            assert_true(p->point_count >= 1 && p->point_count <= s->points_max);
            assert_true(p->point_t_s[0] == 0.0);
            for (int i = 1; i < p->point_count; i++) {
                assert_true(p->point_t_s[i] - p->point_t_s[i - 1] >= TOW_DESIGN_MIN_STEP_S);
                assert_true(p->point_u[i] != p->point_u[i - 1]);
            }
            tow_check_report rep;
            check_text(&f->rules, p, &rep);
            int idx = 0;
            assert_int_equal(tow_check_find(&rep, TOW_RULE_EXCITATION_FUNCTION, &idx)->status,
                             TOW_CHECK_PASS);
            idx = 0;
            assert_int_equal(tow_check_find(&rep, TOW_RULE_EXCITATION_POINTS, &idx)->status,
                             TOW_CHECK_PASS);
            assert_close(tow_design_quantity_value(s, p, TOW_DQ_EXCITATION_INTEGRAL),
                         rep.derived.excitation_integral_s, 1e-12);
            assert_close(tow_design_quantity_value(s, p, TOW_DQ_VOLUME), rep.derived.volume_cm3,
                         1e-9 * rep.derived.volume_cm3);
            /* Repaired, it is legal by the checker's verdict. */
            if (tow_design_repair(s, f->p) >= 0) {
                tow_check_report_free(&rep);
                check_text(&f->rules, f->p, &rep);
                if (!rep.valid)
                    fail_msg("family %s trial %d: repaired point is illegal",
                             tow_design_family_name((tow_design_family)k), trial);
            }
            tow_check_report_free(&rep);
        }
    }
}

/* A train of full pulses: its integral is the sum of its on-times, and
 * there is one pulse per period (the arithmetic, not the decoder's code). */
static void test_train_arithmetic(void **state)
{
    fixture *f = *state;
    const tow_design_space *s = &f->space[TOW_EXC_TRAIN];
    double v[TOW_DESIGN_VARS_MAX] = {0};
    v[TOW_DV_MAX_FORCE] = 300;
    v[TOW_DV_FIBER_LENGTH] = 0.1;
    v[TOW_DV_TENDON_SLACK] = 0.2;
    v[TOW_DV_VMAX] = 5;
    v[TOW_DV_TAU_ACT] = 0.01;
    v[TOW_DV_TAU_DEACT] = 0.045;
    int e = TOW_DV_ARCH_COUNT;
    v[e] = 0.025;                            /* 40 periods of 25 ms */
    v[e + 1] = 0.0;
    v[e + 2] = 1.0;
    for (int j = 0; j < s->shape_count; j++)
        v[e + TOW_DESIGN_TRAIN_VARS + j] = 0.4; /* 10 ms on in each */
    tow_design_decode(s, v, f->p);
    assert_int_equal(f->p->point_count, 2 * 40);  /* on and off per pulse (the first on is t = 0) */
    assert_close(tow_design_quantity_value(s, f->p, TOW_DQ_EXCITATION_INTEGRAL), 40 * 0.010, 1e-12);
    assert_close(f->p->point_t_s[2], 0.025, 1e-15);
    assert_close(f->p->point_t_s[1], 0.010, 1e-15);
    /* Duty 1 everywhere: the gaps vanish and the excitation is 1 all match. */
    for (int j = 0; j < s->shape_count; j++)
        v[e + TOW_DESIGN_TRAIN_VARS + j] = 1.0;
    tow_design_decode(s, v, f->p);
    assert_int_equal(f->p->point_count, 1);
    assert_true(f->p->point_u[0] == 1.0);
    /* ... which breaks the integral rule; repair scales the duty back to 0.5 s. */
    assert_true(tow_design_repair(s, f->p) > 0);
    double integral = tow_design_quantity_value(s, f->p, TOW_DQ_EXCITATION_INTEGRAL);
    assert_true(integral <= f->rules.excitation_integral_s.max);
    assert_true(integral > f->rules.excitation_integral_s.max - 1e-6);
}

/* The grid: M slots of 1/M s, each at its level; the integral is the mean level. */
static void test_grid_arithmetic(void **state)
{
    fixture *f = *state;
    const tow_design_space *s = &f->space[TOW_EXC_GRID];
    double v[TOW_DESIGN_VARS_MAX] = {0};
    v[TOW_DV_MAX_FORCE] = 300;
    v[TOW_DV_FIBER_LENGTH] = 0.1;
    v[TOW_DV_TENDON_SLACK] = 0.2;
    v[TOW_DV_VMAX] = 5;
    v[TOW_DV_TAU_ACT] = 0.01;
    v[TOW_DV_TAU_DEACT] = 0.045;
    int M = s->shape_count;
    double sum = 0;
    for (int j = 0; j < M; j++) {
        v[TOW_DV_ARCH_COUNT + j] = (j % 3) * 0.25;
        sum += (j % 3) * 0.25;
    }
    tow_design_decode(s, v, f->p);
    assert_close(tow_design_quantity_value(s, f->p, TOW_DQ_EXCITATION_INTEGRAL), sum / M, 1e-12);
    assert_close(f->p->point_t_s[1], 1.0 / M, 1e-15);
}

/* Variants come in mirrored pairs around the candidate, moved by at most the
 * precision per variable, and are legal (repaired). */
static void test_variants_bracket_and_are_legal(void **state)
{
    fixture *f = *state;
    const tow_design_space *s = &f->space[TOW_EXC_TRAIN];
    tow_design_point *pts = malloc(TOW_DESIGN_STARTS_MAX * sizeof *pts);
    char (*names)[TOW_DESIGN_START_NAME_MAX] = malloc(TOW_DESIGN_STARTS_MAX * sizeof *names);
    int n = tow_design_structured_starts(s, pts, names, TOW_DESIGN_STARTS_MAX);
    assert_true(n >= 8);
    /* A point away from every bound, so nothing is clamped. */
    double v[TOW_DESIGN_VARS_MAX];
    memcpy(v, pts[0].v, sizeof v);
    v[TOW_DV_MAX_FORCE] = 300;
    v[TOW_DV_FIBER_LENGTH] = 0.1;
    v[TOW_DV_PENNATION] = 10;
    v[TOW_DV_VMAX] = 4;
    v[TOW_DV_TAU_ACT] = 0.015;
    v[TOW_DV_TAU_DEACT] = 0.05;
    v[TOW_DV_ARCH_COUNT + 1] = 0.5;
    v[TOW_DV_ARCH_COUNT + 2] = 0.9;
    for (int j = 0; j < s->shape_count; j++)
        v[TOW_DV_ARCH_COUNT + TOW_DESIGN_TRAIN_VARS + j] = 0.4;
    tow_design_decode(s, v, f->p);
    tow_design_point *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    tow_design_variant(s, f->p, 7, 1, a);
    tow_design_variant(s, f->p, 7, 2, b);
    int moved = 0;
    for (int i = 0; i < s->var_count; i++) {
        double d = a->v[i] - f->p->v[i];
        assert_close(fabs(d), tow_design_precision(s, i), 1e-12 * (1 + fabs(f->p->v[i])));
        assert_close(b->v[i] - f->p->v[i], -d, 1e-12 * (1 + fabs(f->p->v[i])));
        moved += d != 0;
    }
    assert_int_equal(moved, s->var_count);
    /* Same seed, same variant; another seed, other signs somewhere. */
    tow_design_variant(s, f->p, 7, 1, b);
    assert_memory_equal(a->v, b->v, sizeof a->v);
    tow_design_variant(s, f->p, 8, 1, b);
    assert_true(memcmp(a->v, b->v, sizeof a->v) != 0);
    /* At the corners (the starts) the variants are legal too. */
    for (int k = 0; k < n; k++)
        for (int j = 1; j <= 2; j++) {
            tow_design_variant(s, &pts[k], 1, j, a);
            tow_check_report rep;
            check_text(&f->rules, a, &rep);
            if (!rep.valid)
                fail_msg("variant %d of start '%s' is illegal", j, names[k]);
            tow_check_report_free(&rep);
        }
    free(a);
    free(b);
    free(pts);
    free(names);
}

/* The starts of every family are legal and sit on the volume and power
 * limits (the corner), within the repair margin. */
static void test_starts_are_legal_corners(void **state)
{
    fixture *f = *state;
    tow_design_point *pts = malloc(TOW_DESIGN_STARTS_MAX * sizeof *pts);
    char (*names)[TOW_DESIGN_START_NAME_MAX] = malloc(TOW_DESIGN_STARTS_MAX * sizeof *names);
    for (int k = 0; k < TOW_EXC_FAMILY_COUNT; k++) {
        const tow_design_space *s = &f->space[k];
        int n = tow_design_structured_starts(s, pts, names, TOW_DESIGN_STARTS_MAX);
        assert_true(n >= 8 && n <= TOW_DESIGN_STARTS_MAX);
        for (int i = 0; i < n; i++) {
            tow_check_report rep;
            check_text(&f->rules, &pts[i], &rep);
            if (!rep.valid)
                fail_msg("%s start '%s' is illegal", tow_design_family_name(s->family), names[i]);
            assert_close(rep.derived.volume_cm3, f->rules.volume_cm3.max, 1e-6);
            assert_close(rep.derived.power_W, f->rules.power_W.max, 1e-6);
            tow_check_report_free(&rep);
        }
    }
    free(pts);
    free(names);
}

/* A model's excitation as a start: the grid keeps its integral exactly,
 * the train keeps it to within the period's rounding. */
static void test_start_from_model(void **state)
{
    fixture *f = *state;
    static const double t[] = {0.0, 0.3, 0.7}, u[] = {0.0, 1.0, 0.25};
    tow_muscle m;
    fixture_muscle(&m, "m", 300, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 3);
    double want = tow_muscle_excitation_integral(&m, 0.0, 1.0);   /* 0.4 + 0.075 */
    char why[256];
    assert_true(tow_design_point_from_model(&f->space[TOW_EXC_GRID], &m, f->p, why, sizeof why) >= 0);
    assert_close(tow_design_quantity_value(&f->space[TOW_EXC_GRID], f->p, TOW_DQ_EXCITATION_INTEGRAL),
                 want, 1e-12);
    assert_true(tow_design_point_from_model(&f->space[TOW_EXC_TRAIN], &m, f->p, why, sizeof why) >= 0);
    assert_close(tow_design_quantity_value(&f->space[TOW_EXC_TRAIN], f->p, TOW_DQ_EXCITATION_INTEGRAL),
                 want, 0.05);
    assert_close(f->p->max_force_N, 300, 0);
    tow_muscle_free(&m);
}

/* The rules' point limit bounds the train's period from below. */
static void test_points_limit_bounds_the_period(void **state)
{
    fixture *f = *state;
    tow_rules r = f->rules;
    r.has_excitation_points_max = 1;
    r.excitation_points_max = 43;             /* 20 periods fit: 50 ms */
    tow_design_space s;
    tow_diag_list diag = {0};
    assert_int_equal(tow_design_space_init(&s, &r, TOW_EXC_TRAIN, 0, &diag), 0);
    assert_close(s.lo[TOW_DV_ARCH_COUNT], 0.05, 1e-15);
    double u[TOW_DESIGN_VARS_MAX];
    for (int i = 0; i < s.var_count; i++)
        u[i] = 0.5;
    u[TOW_DV_ARCH_COUNT] = 0.0;
    tow_design_decode_unit(&s, u, f->p);
    assert_true(f->p->point_count <= 43);
    r.excitation_points_max = 2;
    assert_int_equal(tow_design_space_init(&s, &r, TOW_EXC_GRID, 0, &diag), -1);
    assert_true(diag.error_count > 0);
    tow_diag_free(&diag);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_vector_is_an_excitation),
        cmocka_unit_test(test_train_arithmetic),
        cmocka_unit_test(test_grid_arithmetic),
        cmocka_unit_test(test_variants_bracket_and_are_legal),
        cmocka_unit_test(test_starts_are_legal_corners),
        cmocka_unit_test(test_start_from_model),
        cmocka_unit_test(test_points_limit_bounds_the_period),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
