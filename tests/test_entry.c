/* test_entry.c - the entry pipeline (entry/): one verdict for check,
 * submit, tournament, league and design.
 *
 * Each case measured in issue 12 as an entry whose `tow check` verdict and
 * tournament fate differed, or whose integral was wrong; each assertion
 * here failed on the code before the pipeline (the checker passed what the
 * builder refused, or the clamped integral lost the far points). The
 * integral values are closed forms (a step held at 1 over [0, 1] s
 * integrates to exactly 1). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "tow.h"
#include "tow_bracket.h"
#include "tow_entry.h"
#include "tow_rules.h"

#include "rules_fixture.h"

/* The house muscle's text with its excitation block (and format) replaced,
 * and extra lines inside the muscle. */
static char *entry_text(const char *format, const char *points, const char *extra,
                        const char *pennation, const char *prefix)
{
    static const char tmpl[] =
        "%sbegindynamicparameters\ntimescale\nactivation_timeconstant\n"
        "deactivation_timeconstant\nenddynamicparameters\n"
        "beginmuscle probe\nmuscle_model 7\nmax_force 350.0\noptimal_fiber_length 0.1\n"
        "tendon_slack_length 0.2\npennation_angle %s\ntimescale 0.2\n"
        "activation_timeconstant 0.015\ndeactivation_timeconstant 0.05\n%s\n"
        "excitation_format %s\nbeginexcitation time\n%s\nendexcitation\nendmuscle\n";
    size_t n = sizeof tmpl + strlen(format) + strlen(points) + strlen(extra) +
               strlen(pennation) + strlen(prefix) + 16;
    char *s = malloc(n);
    assert_non_null(s);
    snprintf(s, n, tmpl, prefix, pennation, extra, format, points);
    return s;
}

/* The verdict on text, as every command gets it. */
static void judge(const char *text, tow_entry *e)
{
    tow_entry_options opt = {.rules = &rules};
    assert_int_equal(tow_entry_load_text("probe.msl", text, (long)strlen(text), NULL, NULL, &opt, e), 0);
}

static int broke(const tow_entry *e, tow_rule_id rule)
{
    int i = 0;
    const tow_check_result *r;
    while ((r = tow_check_find(&e->report, rule, &i)))
        if (r->status == TOW_CHECK_FAIL)
            return 1;
    return 0;
}

/* A legal verdict must come with a model that plays a match to the end. */
static void assert_plays(tow_entry *e)
{
    assert_true(e->report.valid);
    assert_true(e->built);
    tow_entry house;
    tow_entry_options opt = {.rules = &rules};
    assert_int_equal(tow_entry_load(TOW_SOURCE_ROOT "/constraints/house.msl", &opt, &house), 0);
    assert_true(house.built);
    tow_bracket_entry a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    snprintf(a.id, sizeof a.id, "probe");
    snprintf(b.id, sizeof b.id, "house");
    a.muscle = &e->model;
    b.muscle = &house.model;
    tow_match_result r;
    tow_match_play(&a, &b, 0, &r);
    assert_true(r.ok);
    tow_match_result_free(&r);
    tow_entry_free(&house);
}

/* (-1e17, 1) (0.5, 1) is 1 for the whole match: integral 1 > 0.5, illegal.
 * The old checker reported 0.5 and called it legal. */
static void test_far_step_point_counts(void **state)
{
    (void)state;
    char *text = entry_text("step_function", "(-1e17, 1)\n(0.5, 1)", "", "0.0", "");
    tow_entry e;
    judge(text, &e);
    assert_close(e.report.derived.excitation_integral_s, 1.0, 1e-15);
    assert_true(broke(&e, TOW_RULE_EXCITATION_INTEGRAL));
    assert_false(e.report.valid);
    tow_entry_free(&e);
    free(text);
}

/* One point (-1e300, 1): the excitation is 1 throughout (old: integral 0). */
static void test_single_far_point_integral(void **state)
{
    (void)state;
    char *text = entry_text("step_function", "(-1e300, 1)", "", "0.0", "");
    tow_entry e;
    judge(text, &e);
    assert_close(e.report.derived.excitation_integral_s, 1.0, 0.0);
    assert_false(e.report.valid);
    tow_entry_free(&e);
    free(text);
}

/* Linear and spline excitations with far points: exact too. A line from
 * (-1e6, 0) to (1e6, 1) is 0.5 + t / 2e6 on [0, 1]: integral 0.5 + 1/4e6. */
static void test_far_linear_and_spline(void **state)
{
    (void)state;
    char *text = entry_text("linear", "(-1e6, 0)\n(1e6, 1)", "", "0.0", "");
    tow_entry e;
    judge(text, &e);
    assert_close(e.report.derived.excitation_integral_s, 0.5 + 0.25e-6, 1e-12);
    tow_entry_free(&e);
    free(text);
    /* A two-point spline is the same line (SPEC 2). */
    text = entry_text("natural_cubic", "(-1e6, 0)\n(1e6, 1)", "", "0.0", "");
    judge(text, &e);
    assert_close(e.report.derived.excitation_integral_s, 0.5 + 0.25e-6, 1e-12);
    tow_entry_free(&e);
    free(text);
}

/* A legal spline excitation whose last point is 2e84 s away: FMM's slope
 * at the knot before it, computed from the 2e84 s segment, was rounding
 * noise, the excitation jumped there and the match failed (found by the
 * differential test). Each knot's slope now comes from its shorter
 * neighbour, and the entry plays. */
static void test_far_spline_point_plays(void **state)
{
    (void)state;
    char *text = entry_text("spline_fit",
                            "(0.26179714430967016, 0.3393311538916694)\n"
                            "(0.36818630674418296, 0.09042246782031782)\n"
                            "(0.46643019550020132, 0.23815733049734711)\n"
                            "(0.49437468565734172, 0.49505813144916044)\n"
                            "(0.55527685536486682, 0.022284189633070495)\n"
                            "(0.62229464609296359, 0.37510688234790174)\n"
                            "(0.73355468158556847, 0.49682894688888668)\n"
                            "(2.1544963242231841e+84, 0.17145460528244028)", "", "0.0", "");
    tow_entry e;
    judge(text, &e);
    /* continuous at the knot before the far point */
    double t6 = 0.73355468158556847;
    assert_close(tow_muscle_excitation(&e.model, nextafter(t6, 0)),
                 tow_muscle_excitation(&e.model, nextafter(t6, 1)), 1e-12);
    assert_plays(&e);
    tow_entry_free(&e);
    free(text);
}

/* An empty excitation block: the checker called it "no excitation" and
 * legal, the builder refused it. Now both read it as excitation 0 with a
 * warning, and it plays. */
static void test_empty_excitation_block_plays(void **state)
{
    (void)state;
    char *text = entry_text("step_function", "", "", "0.0", "");
    tow_entry e;
    judge(text, &e);
    assert_true(e.report.valid);
    assert_close(e.report.derived.excitation_integral_s, 0.0, 0.0);
    /* Said once (the checker and the builder both used to say it). */
    int said = 0;
    for (int i = 0; i < e.report.warnings.count; i++)
        said += strstr(e.report.warnings.items[i].message, "no excitation") != NULL;
    assert_int_equal(said, 1);
    assert_plays(&e);
    tow_entry_free(&e);
    free(text);
}

/* pennation_angle -1e-12 passes the rules' boundary tolerance but no model
 * has a negative angle: illegal at check time (rule model), file:line. */
static void test_negative_pennation_is_illegal_at_check(void **state)
{
    (void)state;
    char *text = entry_text("step_function", "(0, 0)\n(0.5, 1)", "", "-1e-12", "");
    tow_entry e;
    judge(text, &e);
    assert_false(e.report.valid);
    assert_true(broke(&e, TOW_RULE_MODEL));
    int i = 0;
    const tow_check_result *r = tow_check_find(&e.report, TOW_RULE_MODEL, &i);
    assert_non_null(r);
    assert_int_equal(r->line, 11);          /* the pennation_angle line */
    assert_non_null(strstr(r->message, "pennation_angle"));
    tow_entry_free(&e);
    free(text);
}

/* Points (-1e308, 0) (0.5, 1) (1e308, 1): the builder cannot interpolate
 * them; the checker now asks the builder's own question. */
static void test_overflowing_span_is_illegal_at_check(void **state)
{
    (void)state;
    char *text = entry_text("step_function", "(-1e308, 0)\n(0.5, 1)\n(1e308, 1)", "", "0.0", "");
    tow_entry e;
    judge(text, &e);
    assert_false(e.report.valid);
    assert_true(broke(&e, TOW_RULE_EXCITATION_FUNCTION));
    tow_entry_free(&e);
    free(text);
}

/* max_contraction_velocity 5.0000000050005 with timescale 0.2: inside the
 * rules' 1e-9 boundary tolerance, outside the builder's agreement test.
 * One function decides both now: vmax_consistency fails at check. */
static void test_vmax_consistency_is_the_builders(void **state)
{
    (void)state;
    char *text = entry_text("step_function", "(0, 0)\n(0.5, 1)",
                            "max_contraction_velocity 5.0000000050005", "0.0", "");
    tow_entry e;
    judge(text, &e);
    assert_false(e.report.valid);
    assert_true(broke(&e, TOW_RULE_VMAX_CONSISTENCY));
    tow_entry_free(&e);
    free(text);
    /* 1/0.2 written exactly agrees, and plays. */
    text = entry_text("step_function", "(0, 0)\n(0.5, 1)", "max_contraction_velocity 5", "0.0", "");
    judge(text, &e);
    assert_plays(&e);
    tow_entry_free(&e);
    free(text);
}

/* A UTF-8 byte-order mark before the first keyword made a legal file "no
 * muscle"; now it is skipped with a warning on line 1. */
static void test_byte_order_mark_is_skipped(void **state)
{
    (void)state;
    char *text = entry_text("step_function", "(0, 0)\n(0.5, 1)", "", "0.0", "\xef\xbb\xbf");
    tow_entry e;
    judge(text, &e);
    assert_true(e.report.valid);
    int warned = 0;
    for (int i = 0; i < e.report.warnings.count; i++)
        warned |= e.report.warnings.items[i].line == 1 &&
                  strstr(e.report.warnings.items[i].message, "byte-order mark") != NULL;
    assert_true(warned);
    assert_plays(&e);
    tow_entry_free(&e);
    free(text);
}

/* damping 0.10000001: the message shows the value that breaks the rule,
 * not "damping 0.1: the rules fix it at 0.1". */
static void test_messages_show_the_exact_value(void **state)
{
    (void)state;
    char *text = entry_text("step_function", "(0, 0)\n(0.5, 1)", "damping 0.10000001", "0.0", "");
    tow_entry e;
    judge(text, &e);
    int i = 0;
    const tow_check_result *r = tow_check_find(&e.report, TOW_RULE_FIXED_DAMPING, &i);
    assert_non_null(r);
    assert_int_equal(r->status, TOW_CHECK_FAIL);
    assert_non_null(strstr(r->message, "0.10000001"));
    tow_entry_free(&e);
    free(text);
}

/* An entry may not #include: the same rule for check as for submit and
 * the tournament (text without a folder cannot include at all; from a
 * file it breaks self_contained, see tests/rules/self_contained_fail.msl). */
static void test_include_breaks_self_contained(void **state)
{
    (void)state;
    tow_entry e;
    tow_entry_options opt = {.rules = &rules};
    assert_int_equal(tow_entry_load(TOW_SOURCE_ROOT "/tests/rules/self_contained_fail.msl", &opt,
                                    &e), 0);
    assert_false(e.report.valid);
    assert_true(broke(&e, TOW_RULE_SELF_CONTAINED));
    tow_entry_free(&e);
}

/* FILE.msl:NAME takes one muscle out of a file with many; without NAME the
 * error names them all. */
static void test_select_a_muscle_of_a_whole_model(void **state)
{
    (void)state;
    const char *model = TOW_SOURCE_ROOT "/tests/msl/whole_model.msl";
    tow_entry e;
    tow_entry_options opt = {.rules = &rules};
    assert_int_equal(tow_entry_load(model, &opt, &e), 0);
    assert_false(e.report.valid);
    assert_true(broke(&e, TOW_RULE_ONE_MUSCLE));
    int i = 0;
    const tow_check_result *r = tow_check_find(&e.report, TOW_RULE_ONE_MUSCLE, &i);
    assert_non_null(strstr(r->message, "soleus"));
    assert_non_null(strstr(r->message, "tib_ant"));
    assert_non_null(strstr(r->message, ":NAME"));
    tow_entry_free(&e);

    char spec[512];
    snprintf(spec, sizeof spec, "%s:tib_ant", model);
    assert_int_equal(tow_entry_load(spec, &opt, &e), 0);
    assert_string_equal(e.report.muscle, "tib_ant");
    assert_true(e.report.valid);
    assert_string_equal(e.model.name, "tib_ant");
    assert_plays(&e);
    tow_entry_free(&e);

    snprintf(spec, sizeof spec, "%s:nosuch", model);
    assert_int_equal(tow_entry_load(spec, &opt, &e), 0);
    assert_false(e.report.valid);
    i = 0;
    r = tow_check_find(&e.report, TOW_RULE_ONE_MUSCLE, &i);
    assert_non_null(r);
    assert_non_null(strstr(r->message, "no muscle named 'nosuch'"));
    tow_entry_free(&e);

    /* Without rules (tow simulate): every muscle of the file, or the one named. */
    tow_diag_list d = {0};
    tow_muscle *models = NULL;
    int n = tow_entry_load_models(model, &models, &d);
    assert_true(n >= 5);
    tow_entry_free_models(models, n);
    snprintf(spec, sizeof spec, "%s:soleus", model);
    tow_muscle one;
    assert_int_equal(tow_entry_load_one(spec, &one, &d), 0);
    assert_string_equal(one.name, "soleus");
    tow_muscle_free(&one);
    assert_int_equal(tow_entry_load_one(model, &one, &d), -1);
    tow_diag_free(&d);
}

/* The activation integral against its closed form: a step excitation held
 * at U from t = 0 gives a = U (1 - exp(-t / tau)) with tau = (tau_act -
 * tau_deact) U + tau_deact (SPEC 2.2, u > a throughout), so over [0, 1] s
 * the integral is U (1 - tau (1 - exp(-1 / tau))). */
static void test_activation_integral_closed_form(void **state)
{
    (void)state;
    double U = 0.45;
    char pts[64];
    snprintf(pts, sizeof pts, "(0, %.17g)", U);
    char *text = entry_text("step_function", pts, "", "0.0", "");
    tow_entry e;
    judge(text, &e);
    assert_true(e.built);
    double tau = (0.015 - 0.05) * U + 0.05, v;
    assert_int_equal(tow_muscle_activation_integral(&e.model, 0.0, 1.0, 1e-10, &v, NULL), 0);
    assert_close(v, U * (1.0 - tau * (1.0 - exp(-1.0 / tau))), 1e-9);
    /* over [0.25, 1]: the same curve's integral from 0.25 */
    assert_int_equal(tow_muscle_activation_integral(&e.model, 0.25, 1.0, 1e-10, &v, NULL), 0);
    assert_close(v, U * (0.75 - tau * (exp(-0.25 / tau) - exp(-1.0 / tau))), 1e-9);
    tow_entry_free(&e);
    free(text);
    /* The house: off until 0.5 s, then 1 (tau = tau_act = 15 ms). */
    text = entry_text("step_function", "(0, 0)\n(0.5, 1)", "", "0.0", "");
    judge(text, &e);
    assert_int_equal(tow_muscle_activation_integral(&e.model, 0.0, 1.0, 1e-10, &v, NULL), 0);
    assert_close(v, 0.5 - 0.015 * (1.0 - exp(-0.5 / 0.015)), 1e-9);
    tow_entry_free(&e);
    free(text);
}

/* The instructors' optional rules, switched on: a 1 kHz on/off train (an
 * excitation integral of 0.5, the limit) holds activation far above its mean
 * excitation; it breaks both, the house keeps both. */
static void test_optional_rules_close_the_loophole(void **state)
{
    (void)state;
    char *rtext, err[256];
    long rlen;
    assert_int_equal(tow_read_file(TOW_SOURCE_ROOT "/constraints/rules.txt", 1 << 20, &rtext,
                                   &rlen, err, sizeof err), 0);
    tow_strbuf b = {0};
    const char *p = rtext;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p + 1) : strlen(p);
        if (!strncmp(p, "excitation_spacing_min", 22))
            tow_strbuf_puts(&b, "excitation_spacing_min 20 ms\n");
        else if (!strncmp(p, "activation_integral_max", 23))
            tow_strbuf_puts(&b, "activation_integral_max 0.5 s\n");
        else
            tow_strbuf_add(&b, p, n);
        p += n;
    }
    char *strict_text = tow_strbuf_finish(&b);
    tow_rules strict;
    tow_diag_list d = {0};
    assert_int_equal(tow_rules_parse("strict.txt", strict_text, strlen(strict_text), &strict, &d), 0);
    tow_entry_options opt = {.rules = &strict};

    tow_strbuf t = {0};
    for (int i = 0; i < 1000; i++)      /* the rules' most points: on 1 ms, off 1 ms */
        tow_strbuf_printf(&t, "(%.17g, %d)\n", i * 0.001, i % 2 == 0);
    char *train = tow_strbuf_finish(&t);
    char *text = entry_text("step_function", train, "", "0.0", "");
    tow_entry e;
    assert_int_equal(tow_entry_load_text("train.msl", text, (long)strlen(text), NULL, NULL, &opt, &e), 0);
    assert_close(e.report.derived.excitation_integral_s, 0.5, 1e-12);
    assert_true(broke(&e, TOW_RULE_EXCITATION_SPACING));
    assert_true(broke(&e, TOW_RULE_ACTIVATION_INTEGRAL));
    assert_false(broke(&e, TOW_RULE_EXCITATION_INTEGRAL));
    int i = 0;
    const tow_check_result *r = tow_check_find(&e.report, TOW_RULE_ACTIVATION_INTEGRAL, &i);
    assert_true(r->value > 0.7);                /* a 0.5 excitation budget buys 0.7+ s of activation */
    tow_entry_free(&e);
    /* the same entry under the lab's rules: legal */
    tow_entry_options lab = {.rules = &rules};
    assert_int_equal(tow_entry_load_text("train.msl", text, (long)strlen(text), NULL, NULL, &lab, &e), 0);
    assert_true(e.report.valid);
    tow_entry_free(&e);
    free(text);

    text = entry_text("step_function", "(0, 0)\n(0.5, 1)", "", "0.0", "");
    assert_int_equal(tow_entry_load_text("house.msl", text, (long)strlen(text), NULL, NULL, &opt, &e), 0);
    assert_true(e.report.valid);
    i = 0;
    r = tow_check_find(&e.report, TOW_RULE_ACTIVATION_INTEGRAL, &i);
    assert_non_null(r);
    assert_int_equal(r->status, TOW_CHECK_PASS);
    assert_close(r->value, 0.5 - 0.015 * (1.0 - exp(-0.5 / 0.015)), 1e-9);
    tow_entry_free(&e);
    free(text);
    free(train);
    free(strict_text);
    free(rtext);
    tow_rules_free(&strict);
    tow_diag_free(&d);
}

/* ---- One muscle stored alone (issue 22 item 5) ---- */

/* Every muscle of the sample models and entries, written as a file of its
 * own, builds the same muscle and gets the same verdict (valid, and the
 * same rules broken) as the selection it came from. */
static void test_muscle_written_alone(void **state)
{
    (void)state;
    const char *files[] = {"tests/msl/whole_model.msl", "tests/msl/functions.msl",
                           "tests/msl/lab_tug.msl", "tests/msl/ghost_floor.msl",
                           "tests/msl/adversary_spline999.msl", "entries/sprinter.msl",
                           "constraints/house.msl", "tests/msl/include_main.msl"};
    int written = 0;
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", TOW_SOURCE_ROOT, files[f]);
        tow_msl_file parsed;
        tow_diag_list d = {0};
        if (tow_msl_read(path, &parsed, &d) != 0) {
            tow_msl_free(&parsed);
            tow_diag_free(&d);
            continue;
        }
        tow_diag_free(&d);
        for (int k = 0; k < parsed.muscle_count; k++) {
            char spec[700];
            snprintf(spec, sizeof spec, "%s:%s", path, parsed.muscles[k].name);
            tow_entry sel, alone;
            tow_entry_options none = {.rules = NULL}, opt = {.rules = &rules};
            /* the physics: without rules, every muscle that builds */
            assert_int_equal(tow_entry_load(spec, &none, &sel), 0);
            char *text = tow_entry_muscle_text(&parsed, k, "a comment with */ in it");
            assert_non_null(text);
            assert_int_equal(tow_entry_load_text("alone.msl", text, (long)strlen(text), NULL,
                                                 NULL, &none, &alone), 0);
            assert_int_equal(sel.built, alone.built);
            if (sel.built) {
                assert_true(tow_entry_same_physics(&sel.model, &alone.model));
                written++;
            }
            tow_entry_free(&sel);
            tow_entry_free(&alone);
            /* the verdict under the rules */
            assert_int_equal(tow_entry_load(spec, &opt, &sel), 0);
            assert_int_equal(tow_entry_load_text("alone.msl", text, (long)strlen(text), NULL,
                                                 NULL, &opt, &alone), 0);
            if (!broke(&sel, TOW_RULE_SELF_CONTAINED)) {
                assert_int_equal(sel.report.valid, alone.report.valid);
                for (int r = 0; r < TOW_RULE_COUNT; r++)
                    assert_int_equal(broke(&sel, (tow_rule_id)r), broke(&alone, (tow_rule_id)r));
            }
            tow_entry_free(&sel);
            tow_entry_free(&alone);
            free(text);
        }
        tow_msl_free(&parsed);
    }
    assert_true(written >= 8);
}

/* The reproducer: two.msl holds a legal `good` (inheriting from
 * defaultmuscle, its excitation a named function) and an illegal `other`.
 * tow submit two.msl:good used to store the whole file, which is illegal
 * (one_muscle); now the verdict is the stored text's, and it is legal. */
static void test_load_alone(void **state)
{
    (void)state;
    char dir[] = "/tmp/tow_alone_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[600], spec[700];
    snprintf(path, sizeof path, "%s/two.msl", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("begindynamicparameters\ntimescale\nactivation_timeconstant\n"
          "deactivation_timeconstant\nenddynamicparameters\n"
          "#define F0 350.0\n"
          "beginmuscle defaultmuscle\nmuscle_model 7\noptimal_fiber_length 0.1\n"
          "tendon_slack_length 0.2\npennation_angle 0.0\ntimescale 0.2\n"
          "activation_timeconstant 0.015\ndeactivation_timeconstant 0.05\nendmuscle\n"
          "beginmuscle good\nmax_force F0\nexcitation f1(time)\nendmuscle\n"
          "beginmuscle other\nmax_force 9000\nbeginexcitation time\n(0, 1)\nendexcitation\n"
          "endmuscle\n"
          "beginstepfunction f1\n(0.0, 0.0)\n(0.5, 1.0)\nendstepfunction\n", f);
    fclose(f);
    tow_entry_options opt = {.rules = &rules};
    tow_entry e, stored;
    snprintf(spec, sizeof spec, "%s:good", path);
    assert_int_equal(tow_entry_load_alone(spec, "carl.msl", &opt, &e), 0);
    assert_true(e.report.valid);
    assert_true(e.written_out);
    assert_string_equal(e.spec, spec);
    assert_string_equal(e.path, "carl.msl");
    assert_null(strstr(e.text, "other"));
    assert_null(strstr(e.text, "defaultmuscle\n"));
    /* what is stored, judged alone, is what submit said */
    assert_int_equal(tow_entry_load_text("carl.msl", e.text, e.bytes, NULL, NULL, &opt, &stored),
                     0);
    assert_true(stored.report.valid);
    assert_string_equal(stored.sha256, e.sha256);
    assert_plays(&stored);
    tow_entry_free(&stored);
    tow_entry_free(&e);
    /* an illegal selection keeps its own verdict; nothing is written out */
    snprintf(spec, sizeof spec, "%s:other", path);
    assert_int_equal(tow_entry_load_alone(spec, "dan.msl", &opt, &e), 0);
    assert_false(e.report.valid);
    assert_false(e.written_out);
    assert_true(broke(&e, TOW_RULE_VOLUME));
    tow_entry_free(&e);
    /* a whole file is judged as it is */
    assert_int_equal(tow_entry_load_alone(path, "two.msl", &opt, &e), 0);
    assert_false(e.report.valid);
    assert_true(broke(&e, TOW_RULE_ONE_MUSCLE));
    assert_false(e.written_out);
    tow_entry_free(&e);
    unlink(path);
    rmdir(dir);
}

/* ---- Unique ids (issue 22 item 7) ---- */

/* The rule as it was (quadratic per clash, cubic in all): the reference the
 * linear one must agree with, id for id. */
static void unique_ids_reference(char (*ids)[TOW_ENTRY_ID_MAX], int n)
{
    for (int i = 1; i < n; i++) {
        int clash = 0;
        for (int j = 0; j < i && !clash; j++)
            clash = !strcmp(ids[i], ids[j]);
        if (!clash)
            continue;
        char base[TOW_ENTRY_ID_MAX];
        memcpy(base, ids[i], sizeof base);
        for (int k = 2; clash; k++) {
            snprintf(ids[i], TOW_ENTRY_ID_MAX, "%.*s-%d", TOW_ENTRY_ID_MAX - 13, base, k);
            clash = 0;
            for (int j = 0; j < n && !clash; j++)
                clash = j != i && !strcmp(ids[i], ids[j]);
        }
    }
}

/* Random fields over names built to clash (an id that is another's
 * suffixed form, long ids that clash once truncated) give the same ids as
 * the old rule. */
static void test_unique_ids_as_before(void **state)
{
    (void)state;
    static const char *pool[] = {"a", "a-2", "a-3", "a-2-2", "b", "a_b", "entry", "a-10",
                                 "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx1",
                                 "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx2",
                                 "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx-2"};
    enum { POOL = sizeof pool / sizeof pool[0], N = 24 };
    char a[N][TOW_ENTRY_ID_MAX], b[N][TOW_ENTRY_ID_MAX];
    unsigned seed = 12345;
    for (int trial = 0; trial < 2000; trial++) {
        int n = 1 + trial % N;
        for (int i = 0; i < n; i++) {
            seed = seed * 1103515245u + 12345u;
            snprintf(a[i], sizeof a[i], "%s", pool[(seed >> 16) % POOL]);
            memcpy(b[i], a[i], sizeof b[i]);
        }
        assert_int_equal(tow_entry_unique_ids(a, n), 0);
        unique_ids_reference(b, n);
        for (int i = 0; i < n; i++)
            assert_string_equal(a[i], b[i]);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < i; j++)
                assert_string_not_equal(a[i], a[j]);
    }
    char c[3][TOW_ENTRY_ID_MAX] = {"a", "a", "a-2"};
    assert_int_equal(tow_entry_unique_ids(c, 3), 0);
    assert_string_equal(c[0], "a");
    assert_string_equal(c[1], "a-3");
    assert_string_equal(c[2], "a-2");
}

/* Issue 22: 2,025 files whose names are two non-ASCII characters all have
 * the id "____"; making them unique took 3.5 s (cubic). 4,000 of them now
 * take well under a second (the old rule: over a minute). */
static void test_unique_ids_linear(void **state)
{
    (void)state;
    enum { N = 4000 };
    char (*ids)[TOW_ENTRY_ID_MAX] = calloc(N, sizeof *ids);
    assert_non_null(ids);
    for (int i = 0; i < N; i++)
        tow_entry_make_id("\xc3\xa9\xc3\xa8.msl", ids[i], sizeof ids[i]);
    assert_string_equal(ids[0], "____");
    clock_t t0 = clock();
    assert_int_equal(tow_entry_unique_ids(ids, N), 0);
    double s = (double)(clock() - t0) / CLOCKS_PER_SEC;
    assert_true(s < 1.0);
    assert_string_equal(ids[0], "____");
    assert_string_equal(ids[1], "____-2");
    assert_string_equal(ids[N - 1], "____-4000");
    free(ids);
}

/* ---- Names that look alike (issue 22 item 6) ---- */

/* "аlice" (Cyrillic а) is "alice" on a screen; "paypa1" is "paypal" (TR39
 * maps 1 to l); equal names are one name, not a look-alike. */
static void test_lookalikes(void **state)
{
    (void)state;
    const char *names[] = {"alice", "bob", "\xd0\xb0lice", "paypal", "bob", "paypa1", "carol"};
    enum { N = sizeof names / sizeof names[0] };
    int group[N];
    assert_int_equal(tow_entry_lookalikes(names, N, group), 2);
    assert_int_equal(group[0], 0);
    assert_int_equal(group[2], 0);
    assert_int_equal(group[3], 3);
    assert_int_equal(group[5], 3);
    assert_int_equal(group[1], -1);         /* "bob" twice: the same name */
    assert_int_equal(group[4], -1);
    assert_int_equal(group[6], -1);
    tow_diag_list notes = {0};
    const char *who[N] = {"a", "b", "c", "d", "e", "f", "g"};
    assert_int_equal(tow_entry_lookalike_notes("muscles", names, who, N, &notes), 2);
    assert_int_equal(notes.count, 2);
    assert_non_null(strstr(notes.items[0].message,
                           "muscles 'alice' (a), '\xd0\xb0lice' (c) look alike"));
    assert_non_null(strstr(notes.items[1].message, "'paypal' (d), 'paypa1' (f)"));
    tow_diag_free(&notes);
    /* a control in a name is cleaned in the note, and the name still compared */
    const char *evil[] = {"x\xe2\x80\xaey", "x?y"};
    assert_int_equal(tow_entry_lookalike_notes("files", evil, NULL, 2, &notes), 1);
    assert_null(strstr(notes.items[0].message, "\xe2\x80\xae"));
    tow_diag_free(&notes);
}

/* The spec splits at the last ':' only after a .msl name. */
static void test_split_spec(void **state)
{
    (void)state;
    char path[256], name[64];
    assert_int_equal(tow_entry_split_spec("a/b.msl:soleus", path, sizeof path, name, sizeof name), 0);
    assert_string_equal(path, "a/b.msl");
    assert_string_equal(name, "soleus");
    assert_int_equal(tow_entry_split_spec("C:x.MSL:r", path, sizeof path, name, sizeof name), 0);
    assert_string_equal(path, "C:x.MSL");
    assert_string_equal(name, "r");
    assert_int_equal(tow_entry_split_spec("plain.msl", path, sizeof path, name, sizeof name), 0);
    assert_string_equal(path, "plain.msl");
    assert_string_equal(name, "");
    assert_int_equal(tow_entry_split_spec("dir:x/file", path, sizeof path, name, sizeof name), 0);
    assert_string_equal(path, "dir:x/file");
    assert_string_equal(name, "");
}

/* The lab's rules with activation_integral_max set to limit ("off" too). */
static void rules_with_activation_max(const char *limit, tow_rules *out)
{
    char *rtext, err[256];
    long rlen;
    assert_int_equal(tow_read_file(TOW_SOURCE_ROOT "/constraints/rules.txt", 1 << 20, &rtext,
                                   &rlen, err, sizeof err), 0);
    tow_strbuf b = {0};
    for (const char *p = rtext; *p;) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p + 1) : strlen(p);
        if (!strncmp(p, "activation_integral_max", 23))
            tow_strbuf_printf(&b, "activation_integral_max %s\n", limit);
        else
            tow_strbuf_add(&b, p, n);
        p += n;
    }
    char *text = tow_strbuf_finish(&b);
    tow_diag_list d = {0};
    assert_int_equal(tow_rules_parse("activation.txt", text, strlen(text), out, &d), 0);
    tow_diag_free(&d);
    free(text);
    free(rtext);
}

/* Judge text under opt, expecting valid (legal and built, or neither) and
 * this many violations; the activation_integral result, at most one, or NULL. */
static const tow_check_result *activation_of(const char *text, const tow_entry_options *opt,
                                             int valid, int violations, tow_entry *e)
{
    assert_int_equal(tow_entry_load_text("probe.msl", text, (long)strlen(text), NULL, NULL, opt,
                                         e), 0);
    assert_int_equal(e->report.valid, valid);
    assert_int_equal(e->built, valid);
    assert_int_equal(e->report.violation_count, violations);
    int i = 0;
    const tow_check_result *r = tow_check_find(&e->report, TOW_RULE_ACTIVATION_INTEGRAL, &i);
    assert_null(tow_check_find(&e->report, TOW_RULE_ACTIVATION_INTEGRAL, &i));
    return r;
}

/* Rule activation_integral (rules.txt, optional), judged on the built model:
 * off -> no result; kept -> one pass with its value and limit; broken -> one
 * violation; a pass beside another rule's violation leaves that one the only
 * violation. Its result points where the excitation is written. */
static void test_activation_verdicts(void **state)
{
    (void)state;
    tow_rules off, half, tight;
    rules_with_activation_max("off", &off);
    rules_with_activation_max("0.5 s", &half);
    rules_with_activation_max("0.45 s", &tight);
    tow_entry_options o_off = {.rules = &off}, o_half = {.rules = &half};
    tow_entry_options o_tight = {.rules = &tight}, none = {.rules = NULL};
    char *house = entry_text("step_function", "(0, 0)\n(0.5, 1)", "", "0.0", "");
    char *pennate = entry_text("step_function", "(0, 0)\n(0.5, 1)", "", "40.0", "");
    /* a constant 0.5 excitation (integral 0.5, the limit) holds the activation
     * at 0.5 after its rise: integral 0.5 (1 - tau (1 - e^-1/tau)), tau 32.5 ms */
    char *steady = entry_text("step_function", "(0, 0.5)", "", "0.0", "");
    const double tau = 0.05 - 0.035 * 0.5;
    tow_entry e;

    /* off: not judged at all */
    assert_null(activation_of(house, &o_off, 1, 0, &e));
    tow_entry_free(&e);

    /* kept: one pass with the numbers, where the excitation is written */
    const tow_check_result *r = activation_of(house, &o_half, 1, 0, &e);
    int i = 0;
    const tow_check_result *exc = tow_check_find(&e.report, TOW_RULE_EXCITATION_INTEGRAL, &i);
    assert_non_null(r);
    assert_int_equal(r->status, TOW_CHECK_PASS);
    assert_close(r->value, 0.5 - 0.015 * (1.0 - exp(-0.5 / 0.015)), 1e-9);
    assert_close(r->max, 0.5, 0.0);
    assert_true(isnan(r->min) && isnan(r->limit));
    assert_string_equal(r->unit, "s");
    assert_string_equal(r->file, exc->file);
    assert_int_equal(r->line, exc->line);
    assert_true(r->line > 0);
    assert_non_null(strstr(r->message, "activation integral 0.485"));
    assert_non_null(strstr(r->message, "s <= 0.5 s (from 0 to 1 s"));
    tow_entry_free(&e);

    /* a pass beside a broken pennation: the pennation is the one violation */
    r = activation_of(pennate, &o_half, 0, 1, &e);
    assert_true(broke(&e, TOW_RULE_PENNATION));
    assert_int_equal(r->status, TOW_CHECK_PASS);
    tow_entry_free(&e);

    /* broken under a limit of 0.45 s: that rule only */
    r = activation_of(steady, &o_tight, 0, 1, &e);
    assert_int_equal(r->status, TOW_CHECK_FAIL);
    assert_close(r->value, 0.5 * (1.0 - tau * (1.0 - exp(-1.0 / tau))), 1e-9);
    assert_close(r->limit, 0.45, 0.0);
    assert_close(r->max, 0.45, 0.0);
    assert_string_equal(r->unit, "s");
    assert_non_null(strstr(r->message, "s > 0.45 s (from 0 to 1 s"));
    tow_entry_free(&e);
    /* the same entry under the limit of 0.5 s: legal, a pass */
    r = activation_of(steady, &o_half, 1, 0, &e);
    assert_int_equal(r->status, TOW_CHECK_PASS);
    tow_entry_free(&e);
    /* without rules: nothing judged */
    assert_null(activation_of(steady, &none, 1, 0, &e));
    assert_int_equal(e.report.result_count, 0);
    tow_entry_free(&e);

    free(house);
    free(pennate);
    free(steady);
    tow_rules_free(&off);
    tow_rules_free(&half);
    tow_rules_free(&tight);
}

/* ---- The submission store ---- */

static void store(const char *dir, const char *name, const char *text, size_t len)
{
    tow_store_result res;
    tow_diag_list d = {0};
    assert_int_equal(tow_store_submission(dir, name, text, (long)len, &res, &d), 0);
    assert_int_equal(d.count, 0);
}

static void assert_version_bytes(const char *dir, const char *name, long number,
                                 const char *want, size_t len)
{
    char *text;
    long n;
    tow_diag_list d = {0};
    assert_int_equal(tow_store_read(dir, name, number, &text, &n, &d), 0);
    assert_int_equal(n, (long)len);
    assert_memory_equal(text, want, len);
    assert_int_equal(text[len], '\0');
    free(text);
    assert_int_equal(d.count, 0);
}

/* Remove the test's store folder: exactly these files are in it. */
static void remove_store(const char *dir, const char *const *files, int n)
{
    char path[256];
    for (int i = 0; i < n; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        assert_int_equal(unlink(path), 0);
    }
    assert_int_equal(rmdir(dir), 0);
}

/* Three uploads of one name: listed oldest first, the current entry (the
 * last stored) last; every version reads back byte for byte. */
static void test_store_versions_in_order(void **state)
{
    (void)state;
    char dir[] = "/tmp/tow-store-XXXXXX";
    assert_non_null(mkdtemp(dir));
    /* bytes a text reader could change: CR LF, a byte above 127, no final newline */
    static const char v1[] = "first\r\nversion \xe9", v2[] = "second\n", v3[] = "third";
    store(dir, "alice", v1, sizeof v1 - 1);
    store(dir, "alice", v2, sizeof v2 - 1);
    store(dir, "alice", v2, sizeof v2 - 1);     /* the same bytes again: no new version */
    store(dir, "alice", v3, sizeof v3 - 1);
    store(dir, "alice2", v1, sizeof v1 - 1);    /* another name that starts the same */

    tow_store_version *v;
    tow_diag_list d = {0};
    assert_int_equal(tow_store_versions(dir, "alice", &v, &d), 3);
    assert_int_equal(v[0].number, 1);
    assert_int_equal(v[1].number, 2);
    assert_int_equal(v[2].number, TOW_STORE_CURRENT);
    assert_int_equal(v[0].bytes, (long)sizeof v1 - 1);
    assert_int_equal(v[1].bytes, (long)sizeof v2 - 1);
    assert_int_equal(v[2].bytes, (long)sizeof v3 - 1);
    assert_true(v[0].stored > 0);
    for (int i = 0; i < 3; i++)
        assert_int_equal(tow_store_version_of(v[i].file, "alice"), v[i].number);
    free(v);
    assert_version_bytes(dir, "alice", TOW_STORE_CURRENT, v3, sizeof v3 - 1);
    assert_version_bytes(dir, "alice", 1, v1, sizeof v1 - 1);
    assert_version_bytes(dir, "alice", 2, v2, sizeof v2 - 1);
    assert_int_equal(tow_store_versions(dir, "alice2", &v, &d), 1);
    assert_int_equal(v[0].number, TOW_STORE_CURRENT);
    free(v);
    assert_int_equal(tow_store_versions(dir, "bob", &v, &d), 0);
    free(v);
    assert_int_equal(d.count, 0);

    const char *files[] = {"alice.msl", "alice.msl.~1~", "alice.msl.~2~", "alice2.msl",
                           ".alice.msl.lock", ".alice2.msl.lock"};
    remove_store(dir, files, 6);
}

/* A version that is not there is an error with a message, and no text. */
static void test_store_missing_version(void **state)
{
    (void)state;
    char dir[] = "/tmp/tow-store-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char *text = (char *)"unset";
    long n = -5;
    tow_diag_list d = {0};
    assert_int_equal(tow_store_read(dir, "carol", TOW_STORE_CURRENT, &text, &n, &d), -1);
    assert_null(text);
    assert_int_equal(n, 0);
    assert_int_equal(d.error_count, 1);
    assert_non_null(strstr(d.items[0].message, "carol has no current entry"));
    tow_diag_free(&d);
    store(dir, "carol", "one", 3);
    store(dir, "carol", "two", 3);
    assert_int_equal(tow_store_read(dir, "carol", 2, &text, &n, &d), -1);
    assert_null(text);
    assert_non_null(strstr(d.items[0].message, "carol has no version 2"));
    tow_diag_free(&d);
    assert_version_bytes(dir, "carol", 1, "one", 3);
    assert_int_equal(tow_store_read(dir, "carol", -1, &text, &n, &d), -1);
    assert_int_equal(d.error_count, 1);
    tow_diag_free(&d);
    /* a folder that is not there: listing fails with a message */
    tow_store_version *v;
    assert_int_equal(tow_store_versions("/nonexistent/tow-store", "carol", &v, &d), -1);
    assert_null(v);
    assert_int_equal(d.error_count, 1);
    tow_diag_free(&d);
    const char *files[] = {"carol.msl", "carol.msl.~1~", ".carol.msl.lock"};
    remove_store(dir, files, 3);
}

/* Which version a file name is: only the exact names count. */
static void test_store_version_of(void **state)
{
    (void)state;
    assert_int_equal(tow_store_version_of("dave.msl", "dave"), TOW_STORE_CURRENT);
    assert_int_equal(tow_store_version_of("dave.msl.~12~", "dave"), 12);
    assert_int_equal(tow_store_version_of("dave.msl.~0~", "dave"), -1);
    assert_int_equal(tow_store_version_of("dave.msl.~1", "dave"), -1);
    assert_int_equal(tow_store_version_of("dave.msl~", "dave"), -1);
    assert_int_equal(tow_store_version_of("dave.MSL", "dave"), -1);
    assert_int_equal(tow_store_version_of("dave2.msl", "dave"), -1);
    assert_int_equal(tow_store_version_of(".dave.msl.lock", "dave"), -1);
    char label[16];
    assert_int_equal(tow_store_label("dave", label, sizeof label), 0);
    assert_string_equal(label, "dave.msl");
    assert_int_equal(tow_store_label("dave", label, 8), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_far_step_point_counts),
        cmocka_unit_test(test_single_far_point_integral),
        cmocka_unit_test(test_far_linear_and_spline),
        cmocka_unit_test(test_far_spline_point_plays),
        cmocka_unit_test(test_empty_excitation_block_plays),
        cmocka_unit_test(test_negative_pennation_is_illegal_at_check),
        cmocka_unit_test(test_overflowing_span_is_illegal_at_check),
        cmocka_unit_test(test_vmax_consistency_is_the_builders),
        cmocka_unit_test(test_byte_order_mark_is_skipped),
        cmocka_unit_test(test_messages_show_the_exact_value),
        cmocka_unit_test(test_include_breaks_self_contained),
        cmocka_unit_test(test_select_a_muscle_of_a_whole_model),
        cmocka_unit_test(test_split_spec),
        cmocka_unit_test(test_muscle_written_alone),
        cmocka_unit_test(test_load_alone),
        cmocka_unit_test(test_unique_ids_as_before),
        cmocka_unit_test(test_unique_ids_linear),
        cmocka_unit_test(test_lookalikes),
        cmocka_unit_test(test_activation_integral_closed_form),
        cmocka_unit_test(test_optional_rules_close_the_loophole),
        cmocka_unit_test(test_activation_verdicts),
        cmocka_unit_test(test_store_versions_in_order),
        cmocka_unit_test(test_store_missing_version),
        cmocka_unit_test(test_store_version_of),
    };
    return cmocka_run_group_tests(tests, rules_setup, rules_teardown);
}
