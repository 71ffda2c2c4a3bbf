/* test_msl.c - the .msl reader: preprocessor, parser, function resolution,
 * defaultmuscle inheritance and the file:line of every error. */
#include "testutil.h"
#include "tow_msl.h"

#include <stdlib.h>
#include <string.h>

#define FIX TOW_SOURCE_ROOT "/tests/msl"

/* ---- helpers --------------------------------------------------------------- */

static int parse_in(const char *text, const char *base_dir, tow_msl_file *f, tow_diag_list *d)
{
    memset(d, 0, sizeof *d);
    return tow_msl_parse("t.msl", text, (long)strlen(text), base_dir, f, d);
}

static int parse(const char *text, tow_msl_file *f, tow_diag_list *d)
{
    return parse_in(text, NULL, f, d);
}

/* The first diagnostic of that level whose message contains what. */
static const tow_diag *find(const tow_diag_list *d, tow_diag_level lv, const char *what)
{
    for (int i = 0; i < d->count; i++)
        if (d->items[i].level == lv && strstr(d->items[i].message, what))
            return &d->items[i];
    return NULL;
}

static int count_level(const tow_diag_list *d, tow_diag_level lv)
{
    int n = 0;
    for (int i = 0; i < d->count; i++)
        n += d->items[i].level == lv;
    return n;
}

/* Asserts a diagnostic with that text at file:line (file compared by suffix). */
static void expect_diag(const tow_diag_list *d, tow_diag_level lv, const char *what,
                        const char *file, int line)
{
    const tow_diag *g = find(d, lv, what);
    if (!g) {
        tow_diag_print(d, stderr);
        fail_msg("no %s containing \"%s\"", lv == TOW_DIAG_ERROR ? "error" : "warning", what);
    }
    assert_non_null(g->file);
    size_t a = strlen(g->file), b = strlen(file);
    if (a < b || strcmp(g->file + a - b, file) != 0)
        fail_msg("diagnostic in file '%s', expected '%s'", g->file, file);
    assert_int_equal(g->line, line);
}

static void expect_error(const char *text, const char *what, int line)
{
    tow_msl_file f;
    tow_diag_list d;
    assert_int_equal(parse(text, &f, &d), -1);
    expect_diag(&d, TOW_DIAG_ERROR, what, "t.msl", line);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void expect_max_force(const char *text, double value)
{
    tow_msl_file f;
    tow_diag_list d;
    int rc = parse(text, &f, &d);
    if (rc)
        tow_diag_print(&d, stderr);
    assert_int_equal(rc, 0);
    assert_int_equal(f.muscle_count, 1);
    assert_true(f.muscles[0].max_force.given);
    assert_close(f.muscles[0].max_force.value, value, 0);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

/* ---- preprocessor ---------------------------------------------------------- */

static void test_comments(void **state)
{
    (void)state;
    tow_msl_file f;
    tow_diag_list d;
    const char *text =
        "/* a comment\n"                    /* 1 */
        "   over lines, beginmuscle x */\n" /* 2 */
        "beginmuscle m /* inline */\n"      /* 3 */
        "max_force /* between */ 5 // not a comment\n" /* 4 */
        "optimal_fiber_length 0.1\n"        /* 5 */
        "endmuscle\n";
    assert_int_equal(parse(text, &f, &d), 0);
    assert_int_equal(f.muscle_count, 1);
    assert_string_equal(f.muscles[0].name, "m");
    assert_close(f.muscles[0].max_force.value, 5.0, 0);
    assert_int_equal(f.muscles[0].max_force.where.line, 4);
    assert_close(f.muscles[0].optimal_fiber_length.value, 0.1, 0);
    /* `//` is literal text in SIMM: an unknown keyword, rest of line skipped */
    expect_diag(&d, TOW_DIAG_WARNING, "unknown keyword '//'", "t.msl", 4);
    assert_int_equal(count_level(&d, TOW_DIAG_WARNING), 1);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_define_undef_ifdef(void **state)
{
    (void)state;
    expect_max_force("#define F 12.5\n"
                     "beginmuscle m max_force F endmuscle\n", 12.5);
    expect_max_force("#define F 12.5\n#undef F\n#ifdef F\n#define G 1\n#else\n#define G 2\n"
                     "#endif\nbeginmuscle m max_force G endmuscle\n", 2);
    expect_max_force("#ifndef F\n   #define F 3\n#endif\n"
                     "beginmuscle m max_force F endmuscle\n", 3);
    /* macros inside macros, and a name that only looks like one (1e2) */
    expect_max_force("#define e2 999\n#define A B\n#define B 1e2\n"
                     "beginmuscle m max_force A endmuscle\n", 100);
}

static void test_nested_if_elif(void **state)
{
    (void)state;
    const char *text =
        "#define LEVEL 2\n"
        "#if LEVEL == 1\n"
        "#define V 10\n"
        "#elif LEVEL == 2\n"
        "#  if defined(NOPE) || !defined LEVEL\n"
        "#define V 21\n"
        "#  elif (LEVEL * 3 + 1) % 4 == 3 && LEVEL >= 2 && LEVEL <= 2 && 1 < 2 && 2 > 1\n"
        "#define V 22\n"
        "#  else\n"
        "#define V 23\n"
        "#  endif\n"
        "#elif 1/0\n"   /* never evaluated: an earlier branch was taken */
        "#define V 30\n"
        "#else\n"
        "#define V 40\n"
        "#endif\n"
        "#if 0\n#if garbage (\n#endif\n#else\n#if -4 / 2 != -2 - 0\n#define V 99\n#endif\n#endif\n"
        "beginmuscle m max_force V endmuscle\n";
    expect_max_force(text, 22);
    /* undefined names count as 0, as in C */
    expect_max_force("#if UNDEFINED_NAME\n#define V 1\n#else\n#define V 2\n#endif\n"
                     "beginmuscle m max_force V endmuscle\n", 2);
}

static void test_brace_expression(void **state)
{
    (void)state;
    const char *text =
        "#define MASS 80\n"
        "#define F {0.3229 * MASS}\n"
        "beginmuscle m\n"
        "max_force F\n"
        "optimal_fiber_length { -(2 + 3) * 4 / 8 }\n"
        "endmuscle\n";
    tow_msl_file f;
    tow_diag_list d;
    assert_int_equal(parse(text, &f, &d), 0);
    assert_close(f.muscles[0].max_force.value, 25.832, 1e-12);
    assert_close(f.muscles[0].max_force.value, 0.3229 * 80, 0);
    assert_int_equal(f.muscles[0].max_force.where.line, 4);
    assert_close(f.muscles[0].optimal_fiber_length.value, -2.5, 0);
    tow_msl_free(&f);
    tow_diag_free(&d);
    expect_error("beginmuscle m\nmax_force {1 / 0}\nendmuscle\n", "division by zero", 2);
    expect_error("beginmuscle m\nmax_force {2 * X}\nendmuscle\n", "bad { expression }", 2);
    expect_error("beginmuscle m\nmax_force {2 * 3\nendmuscle\n", "expected '}'", 2);
}

static void test_include_relative(void **state)
{
    (void)state;
    tow_msl_file f;
    tow_diag_list d = { 0 };
    int rc = tow_msl_read(FIX "/include_main.msl", &f, &d);
    if (rc)
        tow_diag_print(&d, stderr);
    assert_int_equal(rc, 0);
    assert_int_equal(d.count, 0);
    /* the entry, inc/shared.msl twice, and inc/curves.msl once */
    assert_int_equal(f.file_count, 4);
    assert_true(f.has_default);
    const tow_msl_muscle *m = &f.muscles[0];
    assert_int_equal(f.muscle_count, 1);
    assert_close(m->activation_timeconstant.value, 0.015, 0);  /* macro from the include */
    assert_int_equal(m->activation_timeconstant.where.line, 7);
    /* values from included files point at the included file and its line */
    assert_true(m->muscle_model.inherited);
    assert_non_null(strstr(m->muscle_model.where.file, "inc/shared.msl"));
    assert_int_equal(m->muscle_model.where.line, 7);
    assert_true(m->active_force_length.inherited);
    assert_non_null(strstr(m->active_force_length.where.file, "inc/curves.msl"));
    assert_int_equal(m->active_force_length.where.line, 2);
    assert_int_equal(m->active_force_length.n, 3);
    assert_close(m->active_force_length.x[2], 1.6, 0);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_include_refused(void **state)
{
    (void)state;
    tow_msl_file f;
    tow_diag_list d;
    assert_int_equal(parse_in("beginmuscle m endmuscle\n#include \"/etc/passwd\"\n", FIX, &f, &d),
                     -1);
    expect_diag(&d, TOW_DIAG_ERROR, "refused: the path must be relative", "t.msl", 2);
    tow_msl_free(&f);
    tow_diag_free(&d);

    /* ../ that leaves the entry's folder, even though the file exists */
    assert_int_equal(parse_in("\n#include \"../include_main.msl\"\n", FIX "/inc", &f, &d), -1);
    expect_diag(&d, TOW_DIAG_ERROR, "outside the entry's folder", "t.msl", 2);
    tow_msl_free(&f);
    tow_diag_free(&d);

    memset(&d, 0, sizeof d);
    assert_int_equal(tow_msl_read(FIX "/sub/escape.msl", &f, &d), -1);
    expect_diag(&d, TOW_DIAG_ERROR, "outside the entry's folder", "sub/escape.msl", 2);
    tow_msl_free(&f);
    tow_diag_free(&d);

    /* no folder at all: includes refused */
    assert_int_equal(parse("#include \"x.msl\"\n", &f, &d), -1);
    expect_diag(&d, TOW_DIAG_ERROR, "refused", "t.msl", 1);
    tow_msl_free(&f);
    tow_diag_free(&d);

    /* a missing file, and a file that includes itself */
    assert_int_equal(parse_in("#include \"inc/none.msl\"\n", FIX, &f, &d), -1);
    expect_diag(&d, TOW_DIAG_ERROR, "cannot open #include", "t.msl", 1);
    tow_msl_free(&f);
    tow_diag_free(&d);
    assert_int_equal(parse_in("#include \"inc/self.msl\"\n", FIX, &f, &d), -1);
    expect_diag(&d, TOW_DIAG_ERROR, "nested more than 16 deep", "inc/self.msl", 1);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_recursive_define(void **state)
{
    (void)state;
    /* cpp's rule: a macro is not replaced inside itself, so A stays A */
    expect_error("#define A A\nbeginmuscle m\nmax_force A\nendmuscle\n",
                 "expected a finite number after max_force, found 'A'", 3);
    expect_error("#define B C\n#define C B\nbeginmuscle m\n\nmax_force B\nendmuscle\n",
                 "found 'B'", 5);
    /* exponential growth hits the expansion budget, with the line */
    char text[2048] = "#define E0\n";
    for (int i = 1; i <= 17; i++) {
        char line[64];
        snprintf(line, sizeof line, "#define E%d E%d E%d\n", i, i - 1, i - 1);
        strcat(text, line);
    }
    strcat(text, "beginmuscle m\nmax_force E17\nendmuscle\n");
    expect_error(text, "more than 100000 macro expansions", 20);
}

static void test_preprocessor_errors(void **state)
{
    (void)state;
    expect_error("beginmuscle m\n/* never\nclosed\nendmuscle\n", "unterminated comment", 2);
    expect_error("\n#if 1\nbeginmuscle m endmuscle\n", "unterminated #if", 2);
    expect_error("#endif\n", "#endif without #if", 1);
    expect_error("#if 1\n#else\n#elif 1\n#endif\n", "after #else", 3);
    expect_error("\n#if 1 +\n#endif\n", "bad #if expression", 2);
    expect_error("#define F(x) x\n", "function-like macro", 1);
    expect_error("\n\n#error stop here\n", "#error stop here", 3);
    /* a line beyond TOW_MSL_MAX_LINE_CHARS */
    size_t n = TOW_MSL_MAX_LINE_CHARS + 10;
    char *big = malloc(n + 20);
    strcpy(big, "\n\nbeginmuscle ");
    memset(big + strlen(big), 'x', n);
    big[n] = '\0';
    expect_error(big, "line longer than 4096", 3);
    free(big);
}

static void test_limits_and_directive_warnings(void **state)
{
    (void)state;
    tow_msl_file f;
    tow_diag_list d = { 0 };
    /* the size is checked before the text is looked at */
    assert_int_equal(tow_msl_parse("big.msl", "", TOW_MSL_MAX_FILE_BYTES + 1, NULL, &f, &d), -1);
    assert_non_null(find(&d, TOW_DIAG_ERROR, "file larger than"));
    tow_msl_free(&f);
    tow_diag_free(&d);
    assert_int_equal(parse("\n#pragma once\n#define X 1\n#define X 2\n", &f, &d), 0);
    expect_diag(&d, TOW_DIAG_WARNING, "unknown directive #pragma ignored", "t.msl", 2);
    expect_diag(&d, TOW_DIAG_WARNING, "macro X redefined (was '1', now '2')", "t.msl", 4);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_crlf_and_tabs(void **state)
{
    (void)state;
    expect_max_force("beginmuscle m\r\n\tmax_force\t7.5\r\nendmuscle\r\n", 7.5);
}

/* ---- keywords ---------------------------------------------------------------- */

static void test_lab_file(void **state)
{
    (void)state;
    tow_msl_file f;
    tow_diag_list d = { 0 };
    int rc = tow_msl_read(FIX "/lab_tug.msl", &f, &d);
    if (rc)
        tow_diag_print(&d, stderr);
    assert_int_equal(rc, 0);
    assert_int_equal(d.error_count, 0);
    assert_int_equal(d.count, 0);   /* no warning: every keyword is known */
    assert_int_equal(f.dynamic_param_count, 5);
    assert_string_equal(f.dynamic_params[4], "mass");
    assert_true(f.has_default);
    const tow_msl_muscle *dm = &f.defaultmuscle;
    assert_int_equal(dm->where.line, 19);
    assert_int_equal(dm->end.line, 67);
    assert_int_equal(dm->tendon_force_length.n, 17);
    assert_int_equal(dm->tendon_force_length.where.line, 20);
    assert_close(dm->tendon_force_length.x[16], 12.0, 0);
    assert_close(dm->tendon_force_length.y[16], 345.0, 0);
    assert_int_equal(dm->active_force_length.n, 15);
    assert_close(dm->active_force_length.x[9], 1.2175, 0);
    assert_close(dm->active_force_length.y[9], 0.77, 0);
    assert_int_equal(dm->active_force_length.kind, TOW_FN_NATURAL_CUBIC);
    assert_close(dm->max_contraction_velocity.value, 10.0, 0);
    assert_close(dm->muscle_model.value, 7, 0);
    assert_int_equal(dm->excitation_format, TOW_EXC_FORMAT_STEP);
    assert_int_equal(dm->excitation_format_where.line, 65);
    assert_false(dm->max_force.given);

    assert_int_equal(f.muscle_count, 1);
    const tow_msl_muscle *m = &f.muscles[0];
    assert_string_equal(m->name, "puller");
    assert_int_equal(m->where.line, 71);
    assert_int_equal(m->end.line, 102);
    assert_int_equal(m->point_count, 2);
    assert_close(m->max_force.value, 0.3229 * 80, 0);
    assert_int_equal(m->max_force.where.line, 78);
    assert_false(m->max_force.inherited);
    assert_close(m->optimal_fiber_length.value, 0.1, 0);
    assert_close(m->tendon_slack_length.value, 0.2, 0);
    assert_close(m->pennation_angle.value, 10.0, 0);
    assert_int_equal(m->pennation_angle.where.line, 84);
    assert_close(m->timescale.value, 0.2, 0);
    assert_close(m->activation_timeconstant.value, 0.015, 0);
    assert_close(m->deactivation_timeconstant.value, 0.050, 0);
    assert_int_equal(m->extra_param_count, 1);
    assert_string_equal(m->extra_params[0].name, "mass");
    assert_close(m->extra_params[0].number.value, 0.00286, 0);
    assert_int_equal(m->extra_params[0].number.where.line, 88);
    /* inherited from defaultmuscle */
    assert_true(m->damping.inherited);
    assert_close(m->damping.value, 0.1, 0);
    assert_int_equal(m->damping.where.line, 63);
    assert_true(m->muscle_model.inherited);
    assert_true(m->max_contraction_velocity.inherited);
    assert_true(m->tendon_force_length.inherited);
    assert_int_equal(m->tendon_force_length.n, 17);
    assert_int_equal(m->excitation_format, TOW_EXC_FORMAT_STEP);
    /* the excitation: step_function from defaultmuscle */
    const tow_msl_curve *e = &m->excitation;
    assert_true(e->given);
    assert_false(e->inherited);
    assert_int_equal(e->where.line, 95);
    assert_string_equal(m->excitation_abscissa, "time");
    assert_int_equal(e->kind, TOW_FN_STEP);
    assert_int_equal(e->n, 5);
    assert_null(e->function_name);
    double ex[] = { 0.0, 0.1, 0.5, 0.5, 1.0 }, ey[] = { 0.0, 1.0, 1.0, 0.0, 0.0 };
    for (int i = 0; i < 5; i++) {
        assert_close(e->x[i], ex[i], 0);
        assert_close(e->y[i], ey[i], 0);
    }
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_every_muscle_keyword(void **state)
{
    (void)state;
    const char *text =
        "begindynamicparameters timescale mass enddynamicparameters\n"  /* 1 */
        "beginmuscle m\n"                                               /* 2 */
        "beginpoints\n"
        "0 0 0 segment a\n"
        "f1(q) 0 0 segment b ranges 2 q (0, 1) r (-1,1)\n"
        "0 0 0 segment c\n"
        "endpoints\n"
        "begingroups g1\n g2 endgroups\n"                               /* 8-9 */
        "max_force 1\noptimal_fiber_length 2\ntendon_slack_length 3\n"  /* 10-12 */
        "pennation_angle 4\nmax_contraction_velocity 5\nmuscle_model 4\n" /* 13-15 */
        "timescale 6\nactivation_timeconstant 7\ndeactivation_timeconstant 8\n" /* 16-18 */
        "damping 9\nactivation1 10\nactivation2 11\nmass 12\n"          /* 19-22 */
        "begintendonforcelengthcurve (0,0) (1,1) endtendonforcelengthcurve\n" /* 23 */
        "beginactiveforcelengthcurve\n(0,0)\n( 1 , 1 )\n(1, 2)\n(2 ,3)\nendactiveforcelengthcurve\n" /* 24-29 */
        "beginpassiveforcelengthcurve (1, 0) (2, 1) endpassiveforcelengthcurve\n" /* 30 */
        "beginforcevelocitycurve (-1, 0) (0, 1) (1, 1.4) endforcevelocitycurve\n" /* 31 */
        "excitation_format linear\n"                                    /* 32 */
        "beginexcitation time (0, 0) (1, 1) endexcitation\n"             /* 33 */
        "wrapobject w1 hybrid range 1 2\n"
        "min_thickness 0.1\nmax_thickness 0.2\nactivation 1\nvisible yes\n"
        "min_material a\nmax_material b\noutput no\n"
        "endmuscle\n";                                                  /* 42 */
    tow_msl_file f;
    tow_diag_list d;
    int rc = parse(text, &f, &d);
    if (rc)
        tow_diag_print(&d, stderr);
    assert_int_equal(rc, 0);
    assert_int_equal(d.error_count, 0);
    assert_int_equal(d.count, 1);   /* only the force-velocity note */
    expect_diag(&d, TOW_DIAG_WARNING, "force-velocity curve is read and ignored: models 4 "
                "and 7 use the closed-form Hill relation", "t.msl", 31);
    const tow_msl_muscle *m = &f.muscles[0];
    assert_int_equal(m->point_count, 3);
    const tow_msl_number *nums[] = {
        &m->max_force, &m->optimal_fiber_length, &m->tendon_slack_length,
        &m->pennation_angle, &m->max_contraction_velocity, &m->muscle_model,
        &m->timescale, &m->activation_timeconstant, &m->deactivation_timeconstant,
        &m->damping, &m->activation1, &m->activation2, &m->extra_params[0].number,
    };
    for (int i = 0; i < 13; i++) {
        assert_true(nums[i]->given);
        assert_false(nums[i]->inherited);
        assert_close(nums[i]->value, i < 5 ? i + 1 : i == 5 ? 4 : i, 0);
        assert_int_equal(nums[i]->where.line, 10 + i);
        assert_string_equal(nums[i]->where.file, "t.msl");
    }
    assert_int_equal(m->tendon_force_length.n, 2);
    assert_int_equal(m->tendon_force_length.where.line, 23);
    assert_int_equal(m->active_force_length.n, 4);
    /* equal x values are kept for the rules checker */
    assert_close(m->active_force_length.x[1], 1, 0);
    assert_close(m->active_force_length.x[2], 1, 0);
    assert_close(m->active_force_length.y[2], 2, 0);
    assert_close(m->active_force_length.y[3], 3, 0);
    assert_int_equal(m->passive_force_length.n, 2);
    assert_int_equal(m->force_velocity.n, 3);
    assert_close(m->force_velocity.y[2], 1.4, 0);
    assert_int_equal(m->excitation_format, TOW_EXC_FORMAT_LINEAR);
    assert_int_equal(m->excitation_format_where.line, 32);
    assert_int_equal(m->excitation.kind, TOW_FN_LINEAR);
    assert_int_equal(m->excitation.n, 2);
    assert_int_equal(m->excitation.where.line, 33);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_excitation_formats(void **state)
{
    (void)state;
    static const struct { const char *word; tow_exc_format format; tow_fn_kind kind; int gcv; } c[] = {
        { "spline_fit", TOW_EXC_FORMAT_SPLINE_FIT, TOW_FN_NATURAL_CUBIC, 0 },
        { "natural_cubic", TOW_EXC_FORMAT_SPLINE_FIT, TOW_FN_NATURAL_CUBIC, 0 },
        { "step_function", TOW_EXC_FORMAT_STEP, TOW_FN_STEP, 0 },
        { "linear", TOW_EXC_FORMAT_LINEAR, TOW_FN_LINEAR, 0 },
        { "gcv_spline", TOW_EXC_FORMAT_GCV, TOW_FN_NATURAL_CUBIC, 1 },
        { NULL, TOW_EXC_FORMAT_UNSET, TOW_FN_STEP, 0 }, /* SIMM Pipeline default */
    };
    for (int i = 0; i < 6; i++) {
        char text[256];
        snprintf(text, sizeof text, "beginmuscle m\n%s%s\nbeginexcitation time (0,0) (1,1) "
                 "endexcitation\nendmuscle\n", c[i].word ? "excitation_format " : "",
                 c[i].word ? c[i].word : "");
        tow_msl_file f;
        tow_diag_list d;
        assert_int_equal(parse(text, &f, &d), 0);
        assert_int_equal(f.muscles[0].excitation_format, c[i].format);
        assert_int_equal(f.muscles[0].excitation.kind, c[i].kind);
        assert_int_equal(f.muscles[0].excitation.gcv, c[i].gcv);
        tow_msl_free(&f);
        tow_diag_free(&d);
    }
    expect_error("beginmuscle m\nexcitation_format cubic\nendmuscle\n",
                 "expected spline_fit, natural_cubic, step_function, linear or gcv_spline "
                 "after excitation_format, found 'cubic'", 2);
}

static void test_unknown_keyword_and_duplicates(void **state)
{
    (void)state;
    const char *text =
        "beginmuscle m\n"
        "max_force 1\n"
        "strange_keyword 1 2 max_force 99\n"
        "max_force 2\n"
        "endmuscle\n"
        "beginmuscle m\n"
        "endmuscle\n"
        "topjunk here\n";
    tow_msl_file f;
    tow_diag_list d;
    assert_int_equal(parse(text, &f, &d), 0);
    expect_diag(&d, TOW_DIAG_WARNING, "unknown keyword 'strange_keyword' in muscle 'm'",
                "t.msl", 3);
    expect_diag(&d, TOW_DIAG_WARNING, "max_force given twice", "t.msl", 4);
    expect_diag(&d, TOW_DIAG_WARNING, "two muscles are named 'm'", "t.msl", 6);
    expect_diag(&d, TOW_DIAG_WARNING, "unknown keyword 'topjunk' outside any muscle",
                "t.msl", 8);
    assert_int_equal(f.muscle_count, 2);
    assert_close(f.muscles[0].max_force.value, 2, 0);   /* the rest of line 3 was skipped */
    tow_msl_free(&f);
    tow_diag_free(&d);
}

/* ---- functions and inheritance ---------------------------------------------- */

static void test_function_style(void **state)
{
    (void)state;
    tow_msl_file f;
    tow_diag_list d = { 0 };
    int rc = tow_msl_read(FIX "/functions.msl", &f, &d);
    if (rc)
        tow_diag_print(&d, stderr);
    assert_int_equal(rc, 0);
    assert_int_equal(d.error_count, 0);
    expect_diag(&d, TOW_DIAG_WARNING, "force-velocity curve is read and ignored",
                "functions.msl", 22);
    expect_diag(&d, TOW_DIAG_WARNING, "excitation_format disagrees with the kind of "
                "function f8", "functions.msl", 49);
    assert_int_equal(d.count, 2);

    const tow_msl_muscle *dm = &f.defaultmuscle;
    assert_string_equal(dm->tendon_force_length.function_name, "f1");
    assert_int_equal(dm->tendon_force_length.where.line, 20);
    assert_int_equal(dm->tendon_force_length.n, 4);
    assert_close(dm->tendon_force_length.x[2], 0.0123, 0);
    assert_int_equal(dm->active_force_length.n, 4);       /* f3, defined before */
    assert_close(dm->active_force_length.y[2], 0.993333, 0);
    assert_int_equal(dm->force_velocity.n, 3);            /* beginfunction f4 */
    assert_int_equal(dm->force_velocity.kind, TOW_FN_NATURAL_CUBIC);
    assert_false(dm->active_force_length.inherited);

    assert_int_equal(f.muscle_count, 2);
    const tow_msl_muscle *l = &f.muscles[0], *r = &f.muscles[1];
    assert_int_equal(l->point_count, 2);
    assert_string_equal(l->excitation.function_name, "f7");
    assert_string_equal(l->excitation_abscissa, "time");
    assert_int_equal(l->excitation.kind, TOW_FN_STEP);
    assert_int_equal(l->excitation.where.line, 43);
    assert_int_equal(l->excitation.n, 3);
    assert_close(l->excitation.x[1], 0.2, 0);
    assert_close(l->excitation.y[1], 1.0, 0);
    assert_int_equal(l->excitation_format, TOW_EXC_FORMAT_UNSET);
    assert_true(l->active_force_length.inherited);
    assert_int_equal(l->active_force_length.where.line, 21);
    assert_string_equal(l->active_force_length.function_name, "f3");
    assert_int_equal(l->active_force_length.n, 4);
    assert_true(l->timescale.inherited);
    assert_close(l->activation1.value, 7.667, 0);
    assert_close(l->muscle_model.value, 4, 0);

    assert_int_equal(r->passive_force_length.kind, TOW_FN_LINEAR);
    assert_int_equal(r->passive_force_length.where.line, 48);
    assert_int_equal(r->excitation.kind, TOW_FN_STEP);    /* the function wins */
    assert_int_equal(r->excitation_format, TOW_EXC_FORMAT_STEP);
    assert_false(l->passive_force_length.given);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_function_errors(void **state)
{
    (void)state;
    expect_error("beginmuscle m\n\nactive_force_length_curve f9\nendmuscle\n"
                 "beginnaturalcubicspline f1 (0,0) endnaturalcubicspline\n",
                 "function f9 is not defined", 3);
    expect_error("beginmuscle m\nactive_force_length_curve 9\nendmuscle\n",
                 "expected a function name like f3 after active_force_length_curve, found '9'", 2);
    expect_error("beginmuscle m\nexcitation f7 time\nendmuscle\n",
                 "expected excitation fN(abscissa)", 2);
    expect_error("beginstepfunction f1 (0,0) endstepfunction\n"
                 "beginlinearfunction f1 (0,0) endlinearfunction\n", "f1 defined twice", 2);
    /* a gcv function: kind natural cubic, flagged, excitation_format set to gcv */
    tow_msl_file f;
    tow_diag_list d;
    assert_int_equal(parse("beginmuscle m\nexcitation f2(time)\nendmuscle\n"
                           "begingcvspline f2\ncutoff_frequency 6\n(0,0)\n(1,1)\nendgcvspline\n",
                           &f, &d), 0);
    assert_int_equal(f.muscles[0].excitation.gcv, 1);
    assert_int_equal(f.muscles[0].excitation.n, 2);
    assert_int_equal(f.muscles[0].excitation_format, TOW_EXC_FORMAT_GCV);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_inheritance(void **state)
{
    (void)state;
    const char *text =
        "beginmuscle defaultmuscle\n"                       /* 1 */
        "max_force 100\n"                                   /* 2 */
        "optimal_fiber_length 0.1\n"                        /* 3 */
        "beginexcitation time (0, 0.5) endexcitation\n"     /* 4 */
        "excitation_format linear\n"                        /* 5 */
        "endmuscle\n"
        "beginmuscle a\n"
        "max_force 200\n"                                   /* 8 */
        "endmuscle\n"
        "beginmuscle b\n"
        "excitation_format step_function\n"                 /* 11 */
        "endmuscle\n";
    tow_msl_file f;
    tow_diag_list d;
    assert_int_equal(parse(text, &f, &d), 0);
    const tow_msl_muscle *dm = &f.defaultmuscle, *a = &f.muscles[0], *b = &f.muscles[1];
    assert_false(dm->max_force.inherited);
    assert_int_equal(dm->max_force.where.line, 2);
    assert_false(a->max_force.inherited);
    assert_close(a->max_force.value, 200, 0);
    assert_int_equal(a->max_force.where.line, 8);
    assert_true(a->optimal_fiber_length.inherited);
    assert_int_equal(a->optimal_fiber_length.where.line, 3);
    assert_true(b->max_force.inherited);
    assert_close(b->max_force.value, 100, 0);
    assert_int_equal(b->max_force.where.line, 2);
    assert_false(b->tendon_slack_length.given);
    /* the excitation is a copy; its kind follows each muscle's own format */
    assert_true(a->excitation.inherited);
    assert_ptr_not_equal(a->excitation.x, dm->excitation.x);
    assert_close(a->excitation.y[0], 0.5, 0);
    assert_string_equal(a->excitation_abscissa, "time");
    assert_int_equal(a->excitation.kind, TOW_FN_LINEAR);
    assert_int_equal(b->excitation.kind, TOW_FN_STEP);
    assert_int_equal(b->excitation_format_where.line, 11);
    assert_int_equal(dm->excitation.kind, TOW_FN_LINEAR);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

/* ---- malformed input ------------------------------------------------------------ */

static void test_malformed(void **state)
{
    (void)state;
    expect_error("beginmuscle m1\n\nmax_force 1\n", "expected endmuscle before end of file "
                 "(muscle 'm1' began at line 1)", 3);
    expect_error("beginmuscle m1\nmax_force 1\nbeginmuscle m2\nendmuscle\n",
                 "expected endmuscle before beginmuscle (muscle 'm1' began at line 1)", 3);
    expect_error("beginmuscle m\nbeginactiveforcelengthcurve\n(0,0)\n(1,1)\n",
                 "expected endactiveforcelengthcurve before end of file "
                 "(beginactiveforcelengthcurve at line 2)", 4);
    expect_error("beginmuscle m\nbeginactiveforcelengthcurve\n(0,0)\nendmuscle\n",
                 "expected endactiveforcelengthcurve before endmuscle", 4);
    expect_error("beginmuscle m\nbeginpoints\n0 0 0 segment a\n",
                 "expected endpoints before end of file", 3);
    expect_error("beginmuscle m\nmax_force abc\nendmuscle\n",
                 "expected a finite number after max_force, found 'abc'", 2);
    expect_error("beginmuscle m\nmax_force 3N\nendmuscle\n", "found '3N'", 2);
    expect_error("beginmuscle m\nmax_force nan\nendmuscle\n", "found 'nan'", 2);
    expect_error("beginmuscle m\ntimescale inf\nendmuscle\n",
                 "expected a finite number after timescale, found 'inf'", 2);
    expect_error("beginmuscle m\nmax_force\noptimal_fiber_length 1\nendmuscle\n",
                 "expected a finite number after max_force, found 'optimal_fiber_length'", 2);
    expect_error("beginmuscle m\nmuscle_model 4.5\nendmuscle\n", "whole number", 2);
    expect_error("beginmuscle m\nbeginactiveforcelengthcurve\n(0,0)\nfoo\n"
                 "endactiveforcelengthcurve\nendmuscle\n",
                 "expected a number pair (x, y) in beginactiveforcelengthcurve, found 'foo'", 4);
    expect_error("beginmuscle m\nbegintendonforcelengthcurve\n(0,0)\n(1 2)\n"
                 "endtendonforcelengthcurve\nendmuscle\n", "found '(1 2)'", 4);
    expect_error("beginmuscle m\nbeginpassiveforcelengthcurve (0,nan) endpassiveforcelengthcurve\n"
                 "endmuscle\n", "found '(0,nan)'", 2);
    expect_error("beginmuscle m\nbeginexcitation time\n(0,0)\n(0.5,1)\n(0.4,1)\nendexcitation\n"
                 "endmuscle\n", "x values must not decrease in beginexcitation", 5);
    expect_error("beginmuscle m\nbeginexcitation\n(0,0)\nendexcitation\nendmuscle\n",
                 "expected the abscissa (e.g. time) after beginexcitation", 2);
    expect_error("beginmuscle m endmuscle\nbegindynamicparameters x enddynamicparameters\n",
                 "must come before", 2);
    expect_error("beginmuscle a endmuscle\nbeginmuscle defaultmuscle endmuscle\n",
                 "defaultmuscle must come before", 2);
    /* the struct is safe to free after an error, and after a missing file */
    tow_msl_file f;
    tow_diag_list d = { 0 };
    assert_int_equal(tow_msl_read(FIX "/no_such_file.msl", &f, &d), -1);
    expect_diag(&d, TOW_DIAG_ERROR, "cannot read the muscle file", "no_such_file.msl", 0);
    tow_msl_free(&f);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

static void test_error_in_included_file(void **state)
{
    (void)state;
    /* an error inside an include names the included file and its line */
    tow_msl_file f;
    tow_diag_list d;
    assert_int_equal(parse_in("beginmuscle m\n#include \"inc/curves.msl\"\n", FIX, &f, &d), -1);
    expect_diag(&d, TOW_DIAG_ERROR, "expected endmuscle before end of file", "inc/curves.msl", 6);
    tow_msl_free(&f);
    tow_diag_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_comments),
        cmocka_unit_test(test_define_undef_ifdef),
        cmocka_unit_test(test_nested_if_elif),
        cmocka_unit_test(test_brace_expression),
        cmocka_unit_test(test_include_relative),
        cmocka_unit_test(test_include_refused),
        cmocka_unit_test(test_recursive_define),
        cmocka_unit_test(test_preprocessor_errors),
        cmocka_unit_test(test_limits_and_directive_warnings),
        cmocka_unit_test(test_crlf_and_tabs),
        cmocka_unit_test(test_lab_file),
        cmocka_unit_test(test_every_muscle_keyword),
        cmocka_unit_test(test_excitation_formats),
        cmocka_unit_test(test_unknown_keyword_and_duplicates),
        cmocka_unit_test(test_function_style),
        cmocka_unit_test(test_function_errors),
        cmocka_unit_test(test_inheritance),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_error_in_included_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
