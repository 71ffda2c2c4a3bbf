/* test_rules.c - the rules file, the entry check and `tow check --json`.
 *
 * Expected values come from the rules themselves (SPEC section 5) and hand
 * arithmetic, never from the program's output: 360 N x 10 cm / 35 N/cm^2 =
 * 102.857 cm^3 must fail, 350 N x 10 cm / 35 = 100 cm^3 must pass; a spline
 * through points of a parabola is that parabola (FMM end conditions
 * reproduce cubics), so its integral is known in closed form. */
#include "testutil.h"

#include <dirent.h>
#include <jansson.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "tow.h"
#include "tow_rules.h"
#include "tow_entry.h"
#include "quadrature.h"

#define RULES_PATH TOW_SOURCE_ROOT "/constraints/rules.txt"
#define FIXTURES TOW_SOURCE_ROOT "/tests/rules"

/* ---- Helpers ------------------------------------------------------------------ */

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    if (buf) {
        buf[n] = '\0';
        if (len)
            *len = (size_t)n;
    }
    return buf;
}

static void load_default_rules(tow_rules *r)
{
    tow_diag_list d = {0};
    int rc = tow_rules_read(RULES_PATH, r, &d);
    if (rc != 0)
        tow_diag_print(&d, stderr);
    tow_diag_free(&d);
    assert_int_equal(rc, 0);
}

/* The distinct rule ids an entry breaks, sorted, space-separated; "legal" when none. */
static void broken_rules(const tow_check_report *rep, char *out, size_t size)
{
    int hit[TOW_RULE_COUNT] = {0};
    for (int i = 0; i < rep->result_count; i++)
        if (rep->results[i].status == TOW_CHECK_FAIL)
            hit[rep->results[i].rule] = 1;
    const char *names[TOW_RULE_COUNT];
    int n = 0;
    for (int k = 0; k < TOW_RULE_COUNT; k++)
        if (hit[k])
            names[n++] = tow_rule_name((tow_rule_id)k);
    for (int i = 1; i < n; i++) /* insertion sort by name */
        for (int j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
            const char *t = names[j];
            names[j] = names[j - 1];
            names[j - 1] = t;
        }
    out[0] = '\0';
    for (int i = 0; i < n; i++) {
        size_t used = strlen(out);
        snprintf(out + used, size - used, "%s%s", i ? " " : "", names[i]);
    }
    if (n == 0)
        snprintf(out, size, "legal");
}

static const tow_check_result *first_failure(const tow_check_report *rep, tow_rule_id rule)
{
    for (int i = 0; i < rep->result_count; i++)
        if (rep->results[i].rule == rule && rep->results[i].status == TOW_CHECK_FAIL)
            return &rep->results[i];
    return NULL;
}

static tow_check_status status_of(const tow_check_report *rep, tow_rule_id rule)
{
    const tow_check_result *r = tow_check_find(rep, rule, NULL);
    assert_non_null(r);
    return r->status;
}

/* ---- An entry built in memory (independent of the reader) ----------------------------- */

typedef struct {
    tow_msl_file file;
    tow_msl_muscle muscle;
    double ex[8], ey[8];    /* excitation points */
} entry;

static tow_msl_number num(double v, int line)
{
    tow_msl_number n = {1, 0, v, {"mem.msl", line}};
    return n;
}

/* The house muscle: F0 350 N, l0 0.1 m, lsT 0.2 m, 0 deg, timescale 0.2 s,
 * tau 15/50 ms, step on at 0.5 s. Lines 10.. so messages can be located. */
static void house(entry *e)
{
    memset(e, 0, sizeof *e);
    e->file.path = "mem.msl";
    e->file.muscle_count = 1;
    e->file.muscles = &e->muscle;
    tow_msl_muscle *m = &e->muscle;
    m->name = "mem";
    m->where = (tow_srcloc){"mem.msl", 9};
    m->max_force = num(350.0, 10);
    m->optimal_fiber_length = num(0.1, 11);
    m->tendon_slack_length = num(0.2, 12);
    m->pennation_angle = num(0.0, 13);
    m->timescale = num(0.2, 14);
    m->activation_timeconstant = num(0.015, 15);
    m->deactivation_timeconstant = num(0.05, 16);
    e->ex[0] = 0.0, e->ey[0] = 0.0;
    e->ex[1] = 0.5, e->ey[1] = 1.0;
    m->excitation.given = 1;
    m->excitation.kind = TOW_FN_STEP;
    m->excitation.n = 2;
    m->excitation.x = e->ex;
    m->excitation.y = e->ey;
    m->excitation.where = (tow_srcloc){"mem.msl", 20};
    m->excitation_format = TOW_EXC_FORMAT_STEP;
}

static void set_excitation(entry *e, tow_fn_kind kind, const double *x, const double *y, int n)
{
    memcpy(e->ex, x, (size_t)n * sizeof *x);
    memcpy(e->ey, y, (size_t)n * sizeof *y);
    e->muscle.excitation.kind = kind;
    e->muscle.excitation.n = n;
}

static void check(const entry *e, tow_check_report *rep)
{
    tow_rules r;
    load_default_rules(&r);
    assert_int_equal(tow_check_msl(&r, &e->file, rep), 0);
    tow_rules_free(&r);
}

/* ---- The rules file ----------------------------------------------------------------------- */

static void test_default_rules_are_spec_section_5(void **state)
{
    (void)state;
    tow_rules r;
    load_default_rules(&r);
    assert_true(r.sigma0_N_per_cm2 == 35.0);
    assert_true(r.volume_cm3.has_max && r.volume_cm3.max == 100.0 && !r.volume_cm3.has_min);
    assert_true(r.fiber_length_m.min == 0.05 && r.fiber_length_m.max == 0.2);
    assert_true(r.tendon_slack_length_m.has_min && r.tendon_slack_length_m.min == 0.1);
    assert_false(r.tendon_slack_length_m.has_max);
    assert_true(r.pennation_deg.min == 0.0 && r.pennation_deg.max == 30.0);
    assert_true(r.vmax_per_s.min == 2.0 && r.vmax_per_s.max == 10.0);
    assert_true(r.power_W.max == 175.0 && !r.power_W.has_min);
    assert_true(r.excitation_from_s == 0.0 && r.excitation_to_s == 1.0);
    assert_true(r.excitation_integral_s.max == 0.5 && !r.excitation_integral_s.has_min);
    assert_true(r.excitation_value.min == 0.0 && r.excitation_value.max == 1.0);
    assert_true(r.has_excitation_points_max && r.excitation_points_max == 1000);
    /* written in ms: converted by division, so exactly the doubles of 0.01 ... */
    assert_true(r.tau_act_s.min == 0.010 && r.tau_act_s.max == 0.020);
    assert_true(r.tau_deact_s.min == 0.040 && r.tau_deact_s.max == 0.060);
    assert_true(r.tau_gap_s.min == 0.030 && r.tau_gap_s.max == 0.040);
    assert_true(r.has_fixed_damping && r.fixed_damping_norm == 0.1);
    assert_true(r.has_fixed_model && r.fixed_muscle_model == 7);
    assert_true(r.tendon_curve_default && r.active_curve_default && r.passive_curve_absent);
    assert_true(r.tolerance_relative > 0 && r.tolerance_relative < 1e-6);
    tow_rules_free(&r);
}

/* Replace the line of the default file starting with `key ` by repl (or
 * append repl when key is NULL); parse; expect an error on the line of
 * repl (0 for errors of the whole file) whose message contains want. */
static void expect_rules_error(const char *key, const char *repl, int want_line_of_repl,
                               const char *want)
{
    size_t len;
    char *text = slurp(RULES_PATH, &len);
    assert_non_null(text);
    char *out = malloc(len + strlen(repl) + 4);
    assert_non_null(out);
    out[0] = '\0';
    int line = 0, repl_line = 0;
    /* Rebuild line by line, keeping empty lines so line numbers are real. */
    size_t klen = key ? strlen(key) : 0;
    line = 0;
    char *p = text;
    while (*p) {
        char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        line++;
        if (key && !repl_line && !strncmp(p, key, klen) && (p[klen] == ' ' || p[klen] == '\t')) {
            strcat(out, repl);
            repl_line = line;
        } else {
            size_t used = strlen(out);
            memcpy(out + used, p, n); /* the line without its newline */
            out[used + n] = '\0';
        }
        strcat(out, "\n");
        p += n + (nl ? 1 : 0);
    }
    if (!key) {
        strcat(out, repl);
        strcat(out, "\n");
        repl_line = line + 1;
    }
    assert_true(repl_line > 0);
    tow_rules r;
    tow_diag_list d = {0};
    assert_int_equal(tow_rules_parse("x.rules", out, strlen(out), &r, &d), -1);
    int found = 0;
    for (int i = 0; i < d.count; i++)
        if (d.items[i].level == TOW_DIAG_ERROR &&
            d.items[i].line == (want_line_of_repl ? repl_line : 0) &&
            !strcmp(d.items[i].file, "x.rules") && strstr(d.items[i].message, want))
            found = 1;
    if (!found) {
        tow_diag_print(&d, stderr);
        fail_msg("no error on line %d containing '%s'", want_line_of_repl ? repl_line : 0, want);
    }
    tow_diag_free(&d);
    tow_rules_free(&r);
    free(out);
    free(text);
}

static void test_malformed_rules_name_file_and_line(void **state)
{
    (void)state;
    expect_rules_error(NULL, "volume_maximum 100 cm^3", 1, "unknown key");
    expect_rules_error(NULL, "power_max 180 W", 1, "given twice");
    expect_rules_error("volume_max", "volume_max lots cm^3", 1, "expected a number");
    expect_rules_error("volume_max", "volume_max 100 m", 1, "unit `m` does not fit");
    expect_rules_error("fiber_length_min", "fiber_length_min 0.05", 1, "needs a unit");
    expect_rules_error("excitation_points_max", "excitation_points_max 2.5", 1,
                       "positive whole number");
    expect_rules_error("tendon_curve", "tendon_curve mine", 1, "expected `default` or `off`");
    expect_rules_error("volume_max", "volume_max 100 cm^3 extra", 1, "unexpected `extra`");
    expect_rules_error("vmax_max", "vmax_max 1 l0/s", 1, "below the matching _min");
    expect_rules_error("power_max", "# power_max removed", 0, "missing key `power_max`");
    expect_rules_error("tolerance_relative", "tolerance_relative 1e-6", 0, "only absorbs");
    expect_rules_error("rules_format", "rules_format 2", 1, "not known");
}

static void test_rules_file_not_found(void **state)
{
    (void)state;
    tow_rules r;
    tow_diag_list d = {0};
    assert_int_equal(tow_rules_read("/nonexistent/rules.txt", &r, &d), -1);
    assert_int_equal(d.error_count, 1);
    assert_string_equal(d.items[0].file, "/nonexistent/rules.txt");
    tow_diag_free(&d);
    tow_rules_free(&r);
}

/* ---- Boundary tolerance ---------------------------------------------------------------------- */

static void test_boundary_tolerance(void **state)
{
    (void)state;
    tow_rules r;
    load_default_rules(&r);
    double gap = 0.058 - 0.018;
    assert_true(gap > 0.04); /* the rounding the tolerance exists for */
    assert_true(tow_rules_within_max(&r, gap, 0.04));
    assert_false(tow_rules_within_max(&r, 0.04 * (1 + 1e-6), 0.04));
    assert_true(tow_rules_within_min(&r, 0.03 * (1 - 1e-12), 0.03));
    assert_false(tow_rules_within_min(&r, 0.03 * (1 - 1e-6), 0.03));
    assert_false(tow_rules_within_max(&r, NAN, 1.0));
    assert_false(tow_rules_within_min(&r, NAN, 0.0));
    assert_true(tow_rules_within_min(&r, 0.0, 0.0));
    tow_rules_free(&r);
}

/* ---- The checker on in-memory entries ------------------------------------------------------------ */

static void test_house_is_legal_on_three_limits(void **state)
{
    (void)state;
    entry e;
    house(&e);
    tow_check_report rep;
    check(&e, &rep);
    char broken[256];
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "legal");
    assert_true(rep.valid);
    assert_close(rep.derived.area_cm2, 10.0, 1e-12);
    assert_close(rep.derived.volume_cm3, 100.0, 1e-12);
    assert_close(rep.derived.vmax_per_s, 5.0, 1e-12);
    assert_close(rep.derived.power_W, 175.0, 1e-12);
    assert_close(rep.derived.excitation_integral_s, 0.5, 1e-12);
    assert_int_equal(rep.warnings.count, 0);
    tow_check_report_free(&rep);
}

static void test_volume_message_names_line_and_numbers(void **state)
{
    (void)state;
    entry e;
    house(&e);
    e.muscle.max_force.value = 360.0;
    e.muscle.timescale.value = 0.25; /* vmax 4: power 144 W stays legal */
    tow_check_report rep;
    check(&e, &rep);
    char broken[256];
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "volume");
    const tow_check_result *v = first_failure(&rep, TOW_RULE_VOLUME);
    assert_non_null(v);
    assert_close(v->value, 360.0 * 10.0 / 35.0, 1e-9);
    assert_close(v->limit, 100.0, 0);
    assert_string_equal(v->file, "mem.msl");
    assert_int_equal(v->line, 10);
    assert_non_null(strstr(v->message, "volume 102.9 cm^3 > 100 cm^3 (max_force 360 N x "
                                       "optimal_fiber_length 10 cm / 35 N/cm^2)"));
    assert_false(rep.valid);
    tow_check_report_free(&rep);
}

/* 1e-6 relative past each limit fails; exactly at it passes. */
static void test_each_limit_exact_and_just_past(void **state)
{
    (void)state;
    /* (which value, value at the limit, value 1e-6 relative past it, rules then broken) */
    typedef struct {
        const char *what;
        int which;          /* 0 l0, 1 lsT, 2 pennation, 3 tau_act, 4 tau_deact, 5 timescale */
        double at, past;
        const char *rules_past;
    } row;
    const row rows[] = {
        {"l0 max", 0, 0.2, 0.2 * (1 + 1e-6), "fiber_length"},
        {"l0 min", 0, 0.05, 0.05 * (1 - 1e-6), "fiber_length"},
        {"lsT min", 1, 0.1, 0.1 * (1 - 1e-6), "tendon_slack_length"},
        {"pennation max", 2, 30.0, 30.0 * (1 + 1e-6), "pennation"},
        {"tau_act max", 3, 0.02, 0.02 * (1 + 1e-6), "tau_act"},
        {"tau_deact max", 4, 0.06, 0.06 * (1 + 1e-6), "tau_deact tau_gap"},
        /* vmax 10 at F0 175 N also puts power on its limit: both move together */
        {"vmax max", 5, 0.1, 0.1 / (1 + 1e-6), "power vmax"},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        for (int past = 0; past < 2; past++) {
            entry e;
            house(&e);
            tow_msl_muscle *m = &e.muscle;
            double v = past ? rows[i].past : rows[i].at;
            if (rows[i].which == 0) {
                m->optimal_fiber_length.value = v;
                m->max_force.value = 100.0; /* keep volume and power inside */
            } else if (rows[i].which == 1) {
                m->tendon_slack_length.value = v;
            } else if (rows[i].which == 2) {
                m->pennation_angle.value = v;
            } else if (rows[i].which == 3) {
                m->activation_timeconstant.value = v;
                m->deactivation_timeconstant.value = 0.055; /* gap 35 ms */
            } else if (rows[i].which == 4) {
                m->deactivation_timeconstant.value = v;
                m->activation_timeconstant.value = 0.02; /* gap 40 ms: on its limit too */
            } else {
                m->timescale.value = v;
                m->max_force.value = 175.0;
            }
            tow_check_report rep;
            check(&e, &rep);
            char broken[256];
            broken_rules(&rep, broken, sizeof broken);
            const char *want = past ? rows[i].rules_past : "legal";
            if (strcmp(broken, want))
                fail_msg("%s %s: broke '%s', wanted '%s'", rows[i].what,
                         past ? "1e-6 past" : "at limit", broken, want);
            tow_check_report_free(&rep);
        }
    }
}

static void test_tau_gap_rounding_passes(void **state)
{
    (void)state;
    entry e;
    house(&e);
    e.muscle.activation_timeconstant.value = 0.01;
    e.muscle.deactivation_timeconstant.value = 0.05;
    tow_check_report rep;
    check(&e, &rep);
    assert_true(rep.valid);
    assert_int_equal(status_of(&rep, TOW_RULE_TAU_GAP), TOW_CHECK_PASS);
    tow_check_report_free(&rep);

    /* 58 ms - 18 ms is 0.04000000000000001 in binary: above 40 ms, must pass */
    house(&e);
    e.muscle.activation_timeconstant.value = 0.018;
    e.muscle.deactivation_timeconstant.value = 0.058;
    assert_true(0.058 - 0.018 > 0.04);
    check(&e, &rep);
    assert_true(rep.valid);
    tow_check_report_free(&rep);

    house(&e);
    e.muscle.activation_timeconstant.value = 0.015;
    e.muscle.deactivation_timeconstant.value = 0.015 + 0.04 * (1 + 1e-6);
    check(&e, &rep);
    char broken[256];
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "tau_gap");
    tow_check_report_free(&rep);
}

static void test_missing_parameter_skips_dependent_rules(void **state)
{
    (void)state;
    entry e;
    house(&e);
    e.muscle.max_force.given = 0;
    tow_check_report rep;
    check(&e, &rep);
    char broken[256];
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "missing_parameter");
    assert_int_equal(rep.violation_count, 1);
    assert_non_null(strstr(first_failure(&rep, TOW_RULE_MISSING_PARAMETER)->message,
                           "max_force"));
    assert_int_equal(status_of(&rep, TOW_RULE_VOLUME), TOW_CHECK_SKIPPED);
    assert_int_equal(status_of(&rep, TOW_RULE_POWER), TOW_CHECK_SKIPPED);
    assert_true(isnan(rep.derived.volume_cm3));
    tow_check_report_free(&rep);

    /* vmax from max_contraction_velocity alone is enough */
    house(&e);
    e.muscle.timescale.given = 0;
    e.muscle.max_contraction_velocity = num(5.0, 14);
    check(&e, &rep);
    assert_true(rep.valid);
    assert_close(rep.derived.vmax_per_s, 5.0, 0);
    tow_check_report_free(&rep);
}

static void test_vmax_consistency(void **state)
{
    (void)state;
    entry e;
    house(&e);
    e.muscle.max_contraction_velocity = num(5.0 * (1 + 1e-6), 17);
    tow_check_report rep;
    check(&e, &rep);
    char broken[256];
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "vmax_consistency");
    assert_int_equal(first_failure(&rep, TOW_RULE_VMAX_CONSISTENCY)->line, 17);
    assert_int_equal(status_of(&rep, TOW_RULE_VMAX), TOW_CHECK_SKIPPED);
    tow_check_report_free(&rep);

    house(&e);
    e.muscle.timescale.value = 0.3;
    e.muscle.max_contraction_velocity = num(10.0 / 3.0, 17);
    check(&e, &rep);
    assert_int_equal(status_of(&rep, TOW_RULE_VMAX_CONSISTENCY), TOW_CHECK_PASS);
    tow_check_report_free(&rep);
}

static void test_one_muscle(void **state)
{
    (void)state;
    entry e;
    house(&e);
    tow_msl_muscle two[2] = {e.muscle, e.muscle};
    two[1].name = "other";
    two[1].where.line = 40;
    e.file.muscles = two;
    e.file.muscle_count = 2;
    tow_check_report rep;
    check(&e, &rep);
    char broken[256];
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "one_muscle");
    assert_int_equal(rep.result_count, 1);
    assert_int_equal(rep.results[0].line, 40);
    tow_check_report_free(&rep);

    e.file.muscle_count = 0;
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "one_muscle");
    tow_check_report_free(&rep);
}

static void test_fixed_values(void **state)
{
    (void)state;
    entry e;
    tow_check_report rep;
    char broken[256];

    house(&e);
    e.muscle.damping = num(0.1, 18);
    e.muscle.muscle_model = num(7, 19);
    check(&e, &rep);
    assert_true(rep.valid);
    tow_check_report_free(&rep);

    house(&e);
    e.muscle.damping = num(0.1 * (1 + 1e-6), 18);
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "fixed_damping");
    tow_check_report_free(&rep);

    house(&e);
    e.muscle.muscle_model = num(4, 19);
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "fixed_model");
    tow_check_report_free(&rep);

    /* the default curves written out pass; one changed point or a passive curve fails */
    double tx[32], ty[32];
    memcpy(tx, tow_default_tendon_x, sizeof(double) * (size_t)tow_default_tendon_n);
    memcpy(ty, tow_default_tendon_y, sizeof(double) * (size_t)tow_default_tendon_n);
    house(&e);
    tow_msl_curve *t = &e.muscle.tendon_force_length;
    t->given = 1;
    t->kind = TOW_FN_NATURAL_CUBIC;
    t->n = tow_default_tendon_n;
    t->x = tx;
    t->y = ty;
    t->where = (tow_srcloc){"mem.msl", 30};
    check(&e, &rep);
    assert_true(rep.valid);
    tow_check_report_free(&rep);

    ty[7] = 0.07;
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "fixed_curve");
    assert_int_equal(first_failure(&rep, TOW_RULE_FIXED_CURVE)->line, 30);
    tow_check_report_free(&rep);

    ty[7] = tow_default_tendon_y[7];
    t->kind = TOW_FN_LINEAR;
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "fixed_curve");
    tow_check_report_free(&rep);

    house(&e);
    double px[2] = {1.0, 2.0}, py[2] = {0.0, 1.0};
    tow_msl_curve *p = &e.muscle.passive_force_length;
    p->given = 1;
    p->n = 2;
    p->x = px;
    p->y = py;
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "fixed_curve");
    tow_check_report_free(&rep);

    /* a force-velocity curve is only a warning */
    house(&e);
    e.muscle.force_velocity.given = 1;
    e.muscle.force_velocity.n = 2;
    e.muscle.force_velocity.x = px;
    e.muscle.force_velocity.y = py;
    e.muscle.force_velocity.where = (tow_srcloc){"mem.msl", 33};
    check(&e, &rep);
    assert_true(rep.valid);
    assert_int_equal(rep.warnings.count, 1);
    assert_int_equal(rep.warnings.items[0].line, 33);
    tow_check_report_free(&rep);
}

/* ---- Excitation ----------------------------------------------------------------------------------------- */

static double trapezoid(const double *x, const double *y, int n)
{
    double s = 0;
    for (int i = 1; i < n; i++)
        s += 0.5 * (y[i] + y[i - 1]) * (x[i] - x[i - 1]);
    return s;
}

static void test_spline_overshoot_integral_fails(void **state)
{
    (void)state;
    /* Points on u(t) = 3.2 t (1 - t): the straight-line integral is 0.474,
     * the spline (which is that parabola) integrates to 3.2 / 6 = 0.533. */
    double x[4] = {0, 1.0 / 3, 2.0 / 3, 1}, y[4];
    for (int i = 0; i < 4; i++)
        y[i] = 3.2 * x[i] * (1 - x[i]);
    assert_true(trapezoid(x, y, 4) < 0.5);
    entry e;
    house(&e);
    set_excitation(&e, TOW_FN_NATURAL_CUBIC, x, y, 4);
    tow_check_report rep;
    check(&e, &rep);
    assert_close(rep.derived.excitation_integral_s, 3.2 / 6, 1e-9);
    char broken[256];
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "excitation_integral");
    assert_int_equal(rep.warnings.count, 0); /* peak 0.8: stays inside [0, 1] */
    tow_check_report_free(&rep);
}

static void test_spline_leaving_unit_band_is_clamped_and_warned(void **state)
{
    (void)state;
    /* u(t) = 4.4 t (1 - t) peaks at 1.1 at t = 0.5; every point is inside [0, 1]. */
    const double a = 4.4;
    double x[4] = {0, 1.0 / 3, 2.0 / 3, 1}, y[4];
    for (int i = 0; i < 4; i++)
        y[i] = a * x[i] * (1 - x[i]);
    entry e;
    house(&e);
    set_excitation(&e, TOW_FN_NATURAL_CUBIC, x, y, 4);
    tow_check_report rep;
    check(&e, &rep);
    /* clamped integral: a/6 minus the part above 1 between the roots t1, t2 of u = 1 */
    double s = sqrt(1 - 4 / a), t1 = (1 - s) / 2, t2 = (1 + s) / 2;
    double above = a * ((t2 * t2 - t1 * t1) / 2 - (t2 * t2 * t2 - t1 * t1 * t1) / 3) - (t2 - t1);
    assert_close(rep.derived.excitation_integral_s, a / 6 - above, 1e-9);
    assert_int_equal(rep.warnings.count, 1);
    assert_int_equal(rep.warnings.items[0].line, 20);
    assert_non_null(strstr(rep.warnings.items[0].message, "1.1 at t = 0.5 s"));
    tow_check_report_free(&rep);
}

static void test_linear_last_point_before_end_counts_held_value(void **state)
{
    (void)state;
    entry e;
    tow_check_report rep;
    char broken[256];
    /* ramp 0 -> 0.5 over 0.2..0.4 s (0.05), then 0.5 held to 1 s (0.3) */
    double x[3] = {0, 0.2, 0.4}, y[3] = {0, 0, 0.5};
    house(&e);
    set_excitation(&e, TOW_FN_LINEAR, x, y, 3);
    check(&e, &rep);
    assert_close(rep.derived.excitation_integral_s, 0.35, 1e-12);
    assert_true(rep.valid);
    tow_check_report_free(&rep);
    /* ramp 0 -> 0.8 over 0.2..0.3 s (0.04), then 0.8 held for 0.7 s (0.56) */
    double y2[3] = {0, 0, 0.8}, x2[3] = {0, 0.2, 0.3};
    house(&e);
    set_excitation(&e, TOW_FN_LINEAR, x2, y2, 3);
    check(&e, &rep);
    assert_close(rep.derived.excitation_integral_s, 0.6, 1e-12);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "excitation_integral");
    tow_check_report_free(&rep);
}

static void test_step_integral_boundary(void **state)
{
    (void)state;
    entry e;
    tow_check_report rep;
    char broken[256];
    /* on from 0.5 s - 0.5e-6 s: integral 0.5 (1 + 1e-6) */
    double x[2] = {0, 0.5 - 0.5e-6}, y[2] = {0, 1};
    house(&e);
    set_excitation(&e, TOW_FN_STEP, x, y, 2);
    check(&e, &rep);
    assert_close(rep.derived.excitation_integral_s, 0.5 + 0.5e-6, 1e-12);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "excitation_integral");
    tow_check_report_free(&rep);
}

static void test_excitation_shape_rules(void **state)
{
    (void)state;
    entry e;
    tow_check_report rep;
    char broken[256];

    /* a point above 1 breaks excitation_range; the clamped integral is fine */
    double x[3] = {0, 0.9, 0.95}, y[3] = {0, 0, 1.2};
    house(&e);
    set_excitation(&e, TOW_FN_STEP, x, y, 3);
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "excitation_range");
    assert_close(rep.derived.excitation_integral_s, 0.05, 1e-12);
    tow_check_report_free(&rep);

    /* two points at the same time */
    double x2[3] = {0, 0.5, 0.5}, y2[3] = {0, 0, 1};
    house(&e);
    set_excitation(&e, TOW_FN_STEP, x2, y2, 3);
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "excitation_function");
    assert_int_equal(status_of(&rep, TOW_RULE_EXCITATION_INTEGRAL), TOW_CHECK_SKIPPED);
    tow_check_report_free(&rep);

    /* over a generalized coordinate */
    house(&e);
    e.muscle.excitation_abscissa = "knee_angle";
    check(&e, &rep);
    broken_rules(&rep, broken, sizeof broken);
    assert_string_equal(broken, "excitation_function");
    tow_check_report_free(&rep);

    /* none at all: integral 0, legal (the warning is the builder's:
     * test_entry's empty excitation block) */
    house(&e);
    e.muscle.excitation.given = 0;
    e.muscle.excitation.n = 0;
    check(&e, &rep);
    assert_true(rep.valid);
    assert_close(rep.derived.excitation_integral_s, 0.0, 0);
    assert_int_equal(rep.warnings.count, 0);
    tow_check_report_free(&rep);
}

static void test_excitation_points_limit(void **state)
{
    (void)state;
    static double x[1001], y[1001];
    for (int i = 0; i < 1001; i++)
        x[i] = i / 1000.0, y[i] = 0;
    entry e;
    tow_check_report rep;
    char broken[256];
    for (int n = 1000; n <= 1001; n++) {
        house(&e);
        e.muscle.excitation.x = x;
        e.muscle.excitation.y = y;
        e.muscle.excitation.n = n;
        check(&e, &rep);
        broken_rules(&rep, broken, sizeof broken);
        assert_string_equal(broken, n == 1000 ? "legal" : "excitation_points");
        tow_check_report_free(&rep);
    }
}

/* The check's integral is the simulator's excitation integrated: typed
 * values for the step (0.5 s) and the linear excitation (0 until 0.1 s, then
 * trapezoids 0.035 + 0.12, then 0.5 held for 0.6 s: 0.455 s), and for the
 * splines an independent Gauss-Kronrod quadrature of the model's clamped
 * excitation as the simulator evaluates it (quadrature.h), not the closed
 * form both the checker and the model call. */
static void test_integral_is_the_simulators(void **state)
{
    (void)state;
    const struct {
        tow_fn_kind kind;
        int n;
        double x[6], y[6];
    } cases[] = {
        {TOW_FN_STEP, 2, {0, 0.5}, {0, 1}},
        {TOW_FN_LINEAR, 3, {0.1, 0.2, 0.4}, {0, 0.7, 0.5}},
        {TOW_FN_NATURAL_CUBIC, 6, {0, 0.2, 0.3, 0.5, 0.8, 0.9}, {0, 1, 0, 1, 0.2, 0}},
        {TOW_FN_NATURAL_CUBIC, 4, {0.2, 0.4, 0.6, 1.5}, {0, 0.9, 0.1, 0.6}},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        entry e;
        house(&e);
        set_excitation(&e, cases[i].kind, cases[i].x, cases[i].y, cases[i].n);
        tow_check_report rep;
        check(&e, &rep);
        tow_muscle model;
        tow_diag_list d = {0};
        assert_int_equal(tow_model_build(&e.muscle, &model, &d), 0);
        double want = i == 0 ? 0.5 : i == 1 ? 0.455 : quadrature(&model);
        assert_close(rep.derived.excitation_integral_s, want, 1e-9);
        /* and the match's tie-break integral (the engine's) is the same */
        assert_close(tow_muscle_excitation_integral(&model, 0.0, 1.0), want, 1e-9);
        tow_muscle_free(&model);
        tow_diag_free(&d);
        tow_check_report_free(&rep);
    }
}

/* The optional spacing rule judges the closest two points: with
 * `excitation_spacing_min 20 ms`, steps at 0, 0.3, 0.5 and 0.505 s break it
 * with 5 ms (the widest gap, 0.3 s, would pass), steps 30 ms apart at the
 * closest keep it. */
static void test_spacing_rule_judges_the_closest_points(void **state)
{
    (void)state;
    static const double x1[] = {0, 0.3, 0.5, 0.505}, y1[] = {0, 1, 0, 1};
    static const double x2[] = {0, 0.3, 0.33, 0.6}, y2[] = {0, 1, 0, 1};
    const double *xs[2] = {x1, x2}, *ys[2] = {y1, y2};
    for (int k = 0; k < 2; k++) {
        entry e;
        house(&e);
        set_excitation(&e, TOW_FN_STEP, xs[k], ys[k], 4);
        tow_rules r;
        load_default_rules(&r);
        r.excitation_spacing_s.has_min = 1;
        r.excitation_spacing_s.min = 0.020;
        tow_check_report rep;
        assert_int_equal(tow_check_msl(&r, &e.file, &rep), 0);
        if (k == 0) {
            const tow_check_result *f = first_failure(&rep, TOW_RULE_EXCITATION_SPACING);
            assert_non_null(f);
            assert_close(f->value, 0.005, 1e-12);
        } else {
            assert_int_equal(status_of(&rep, TOW_RULE_EXCITATION_SPACING), TOW_CHECK_PASS);
        }
        tow_check_report_free(&rep);
        tow_rules_free(&r);
    }
}

/* ---- Fixtures, read by the real reader ------------------------------------------------------------------ */

/* The `expect:` line of a fixture, normalized: sorted words. */
static int fixture_expectation(const char *path, char *out, size_t size)
{
    char *text = slurp(path, NULL);
    if (!text)
        return -1;
    char *p = strstr(text, "expect:");
    if (!p) {
        free(text);
        return -1;
    }
    p += strlen("expect:");
    char *end = strstr(p, "*/");
    char *nl = strchr(p, '\n');
    if (!end || (nl && nl < end))
        end = nl;
    *end = '\0';
    char *words[TOW_RULE_COUNT];
    int n = 0;
    char *save = NULL;
    for (char *w = strtok_r(p, " \t", &save); w && n < TOW_RULE_COUNT;
         w = strtok_r(NULL, " \t", &save))
        words[n++] = w;
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && strcmp(words[j - 1], words[j]) > 0; j--) {
            char *t = words[j];
            words[j] = words[j - 1];
            words[j - 1] = t;
        }
    out[0] = '\0';
    for (int i = 0; i < n; i++) {
        size_t used = strlen(out);
        snprintf(out + used, size - used, "%s%s", i ? " " : "", words[i]);
    }
    free(text);
    return 0;
}

static int check_folder(const char *dir, int need_expect, int *count)
{
    tow_rules r;
    load_default_rules(&r);
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    struct dirent *ent;
    int bad = 0;
    *count = 0;
    while ((ent = readdir(d))) {
        size_t n = strlen(ent->d_name);
        if (n < 5 || strcmp(ent->d_name + n - 4, ".msl"))
            continue;
        char path[1024], want[512] = "legal", got[512];
        snprintf(path, sizeof path, "%s/%s", dir, ent->d_name);
        if (need_expect && fixture_expectation(path, want, sizeof want) < 0) {
            fprintf(stderr, "%s: no expect: line\n", path);
            bad++;
            continue;
        }
        tow_entry ent_;
        tow_entry_options opt = {.rules = &r};
        assert_int_equal(tow_entry_load(path, &opt, &ent_), 0);
        tow_check_report rep = ent_.report;     /* the report moves out of the ent_ */
        memset(&ent_.report, 0, sizeof ent_.report);
        tow_entry_free(&ent_);
        broken_rules(&rep, got, sizeof got);
        if (strcmp(want, got)) {
            fprintf(stderr, "%s: expected [%s], broke [%s]\n", path, want, got);
            for (int i = 0; i < rep.result_count; i++)
                if (rep.results[i].status == TOW_CHECK_FAIL)
                    fprintf(stderr, "   %s:%d: %s\n", rep.results[i].file, rep.results[i].line,
                            rep.results[i].message);
            bad++;
        }
        if (!strcmp(want, "unreadable") != !!rep.read_failed) {
            fprintf(stderr, "%s: read_failed %d\n", path, rep.read_failed);
            bad++;
        }
        tow_check_report_free(&rep);
        (*count)++;
    }
    closedir(d);
    tow_rules_free(&r);
    return bad;
}

static void test_fixtures_break_exactly_their_rules(void **state)
{
    (void)state;
    int count;
    assert_int_equal(check_folder(FIXTURES, 1, &count), 0);
    /* one violating and one passing entry for each rule id */
    assert_true(count >= 2 * (TOW_RULE_COUNT - 1));
    for (int k = 0; k < TOW_RULE_COUNT; k++) {
        /* the instructors' optional rules are off in the shipped rules the
         * fixtures are judged by: tests/test_entry.c switches them on */
        if (k == TOW_RULE_EXCITATION_SPACING || k == TOW_RULE_ACTIVATION_INTEGRAL)
            continue;
        char path[512];
        snprintf(path, sizeof path, "%s/%s_fail.msl", FIXTURES, tow_rule_name((tow_rule_id)k));
        FILE *f = fopen(path, "r");
        if (!f)
            fail_msg("no fixture %s", path);
        fclose(f);
        snprintf(path, sizeof path, "%s/%s_pass.msl", FIXTURES, tow_rule_name((tow_rule_id)k));
        if (!(f = fopen(path, "r")))
            fail_msg("no fixture %s", path);
        fclose(f);
    }
}

static void test_sample_entries_and_house_are_legal(void **state)
{
    (void)state;
    int count;
    assert_int_equal(check_folder(TOW_SOURCE_ROOT "/entries", 0, &count), 0);
    assert_int_equal(check_folder(TOW_SOURCE_ROOT "/constraints", 0, &count), 0);
    assert_int_equal(count, 1); /* house.msl */
}

/* ---- tow check --json, parsed --------------------------------------------------------------------------- */

/* Line number of the first line of path that starts with prefix. */
static int line_of(const char *path, const char *prefix)
{
    char *text = slurp(path, NULL);
    assert_non_null(text);
    int line = 1, found = 0;
    for (char *p = text; *p && !found; line++) {
        if (!strncmp(p, prefix, strlen(prefix)))
            found = line;
        char *nl = strchr(p, '\n');
        if (!nl)
            break;
        p = nl + 1;
    }
    free(text);
    return found;
}

static void test_cli_json(void **state)
{
    (void)state;
    const char *tow = getenv("TOW");
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' check --json '%s/volume_fail.msl' '%s/house_copy.msl'",
             tow ? tow : TOW_SOURCE_ROOT "/bin/tow", FIXTURES, FIXTURES);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    json_error_t err;
    json_t *root = json_loadf(p, 0, &err);
    int status = pclose(p);
    if (!root)
        fail_msg("not JSON: %s (line %d)", err.text, err.line);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 1);
    assert_true(json_is_array(root));
    assert_int_equal(json_array_size(root), 2);

    json_t *bad = json_array_get(root, 0), *good = json_array_get(root, 1);
    assert_false(json_is_true(json_object_get(bad, "valid")));
    assert_string_equal(json_string_value(json_object_get(bad, "muscle")), "volume_fail");
    json_t *viol = json_object_get(bad, "violations");
    assert_int_equal(json_array_size(viol), 1);
    json_t *v = json_array_get(viol, 0);
    assert_string_equal(json_string_value(json_object_get(v, "rule")), "volume");
    assert_close(json_number_value(json_object_get(v, "value")), 360.0 * 10 / 35, 1e-9);
    assert_close(json_number_value(json_object_get(v, "limit")), 100.0, 0);
    assert_int_equal(json_integer_value(json_object_get(v, "line")),
                     line_of(FIXTURES "/volume_fail.msl", "max_force"));
    assert_non_null(strstr(json_string_value(json_object_get(v, "message")), "102.9 cm^3"));
    assert_true(json_is_array(json_object_get(bad, "warnings")));

    assert_true(json_is_true(json_object_get(good, "valid")));
    assert_int_equal(json_array_size(json_object_get(good, "violations")), 0);
    json_t *d = json_object_get(good, "derived");
    assert_close(json_number_value(json_object_get(d, "area_cm2")), 10.0, 1e-12);
    assert_close(json_number_value(json_object_get(d, "volume_cm3")), 100.0, 1e-12);
    assert_close(json_number_value(json_object_get(d, "vmax_per_s")), 5.0, 1e-12);
    assert_close(json_number_value(json_object_get(d, "power_W")), 175.0, 1e-12);
    assert_close(json_number_value(json_object_get(d, "excitation_integral_s")), 0.5, 1e-12);
    json_decref(root);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_rules_are_spec_section_5),
        cmocka_unit_test(test_malformed_rules_name_file_and_line),
        cmocka_unit_test(test_rules_file_not_found),
        cmocka_unit_test(test_boundary_tolerance),
        cmocka_unit_test(test_house_is_legal_on_three_limits),
        cmocka_unit_test(test_volume_message_names_line_and_numbers),
        cmocka_unit_test(test_each_limit_exact_and_just_past),
        cmocka_unit_test(test_tau_gap_rounding_passes),
        cmocka_unit_test(test_missing_parameter_skips_dependent_rules),
        cmocka_unit_test(test_vmax_consistency),
        cmocka_unit_test(test_one_muscle),
        cmocka_unit_test(test_fixed_values),
        cmocka_unit_test(test_spline_overshoot_integral_fails),
        cmocka_unit_test(test_spline_leaving_unit_band_is_clamped_and_warned),
        cmocka_unit_test(test_linear_last_point_before_end_counts_held_value),
        cmocka_unit_test(test_step_integral_boundary),
        cmocka_unit_test(test_excitation_shape_rules),
        cmocka_unit_test(test_excitation_points_limit),
        cmocka_unit_test(test_spacing_rule_judges_the_closest_points),
        cmocka_unit_test(test_integral_is_the_simulators),
        cmocka_unit_test(test_fixtures_break_exactly_their_rules),
        cmocka_unit_test(test_sample_entries_and_house_are_legal),
        cmocka_unit_test(test_cli_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
