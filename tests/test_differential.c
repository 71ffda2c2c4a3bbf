/* test_differential.c - `tow check` says legal if and only if the tournament
 * plays the file (issue 12).
 *
 * Generated entries: random legal ones, each mutated the ways students and
 * editors do (extreme and far values, empty blocks, missing and duplicated
 * keywords, defaultmuscle overrides, a byte-order mark, CR line ends). For
 * every file:
 *   - the verdict of the text (tow_entry_load_text, what check and submit
 *     see) equals the tournament's: the file written into a folder and
 *     loaded as a field (tow_field_load, scanner and pipeline from disk)
 *     plays exactly when the verdict is legal;
 *   - a legal entry is built and plays a match against the house muscle to
 *     the end;
 *   - its reported excitation integral equals an independent quadrature of
 *     the excitation the built model evaluates (quadrature.h) to 1e-9.
 * The size is TOW_DIFF_FILES (default 4000 here; `make sweep` runs 100,000). */
#include "testutil.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tow.h"
#include "tow_bracket.h"
#include "tow_entry.h"
#include "tow_rules.h"
#include "random_entry.h"
#include "quadrature.h"

#define DEFAULT_FILES 4000
#define AGREE 1e-9

typedef struct {
    tow_strbuf text;
} gen;

static double pick(rnd_state *r, const double *v, int n) { return v[(int)rnd_uniform(r, 0, n) % n]; }

/* A value as written in a file: mostly plain, sometimes with every digit. */
static void put_number(tow_strbuf *b, rnd_state *r, double v)
{
    if (rnd_uniform(r, 0, 1) < 0.5)
        tow_strbuf_printf(b, "%.17g", v);
    else
        tow_strbuf_printf(b, "%.6g", v);
}

/* One keyword line, possibly mutated: left out, repeated, made extreme. */
typedef struct {
    const char *keyword;
    double value;
} kv;

static void emit_lines(tow_strbuf *b, rnd_state *r, kv *lines, int n, double mutate)
{
    static const double extremes[] = {0.0, -0.0, -1e-12, 1e-300, 1e300, -1.0, 1e10, 0.05, 0.2,
                                      30.0, 10.0, 2.0, 0.1, 0.01, 0.02, 0.04, 0.06, 100.0};
    for (int i = 0; i < n; i++) {
        double u = rnd_uniform(r, 0, 1);
        if (u < 0.02 * mutate)
            continue;                                   /* missing keyword */
        double v = lines[i].value;
        if (u < 0.06 * mutate)
            v = pick(r, extremes, (int)(sizeof extremes / sizeof extremes[0]));
        else if (u < 0.09 * mutate)
            v *= 1.0 + (rnd_uniform(r, 0, 1) < 0.5 ? -1 : 1) * pow(10.0, rnd_uniform(r, -12, -6));
        tow_strbuf_printf(b, "%s ", lines[i].keyword);
        put_number(b, r, v);
        tow_strbuf_puts(b, "\n");
        if (rnd_uniform(r, 0, 1) < 0.02 * mutate) {     /* duplicated keyword */
            tow_strbuf_printf(b, "%s ", lines[i].keyword);
            put_number(b, r, lines[i].value * rnd_uniform(r, 0.5, 1.5));
            tow_strbuf_puts(b, "\n");
        }
    }
}

static const char *format_name(int k)
{
    return k == 0 ? "step_function" : k == 1 ? "linear" : "spline_fit";
}

/* A random entry's text: legal before mutation (the design space of the
 * default rules), mutated with probability scale mutate. */
static char *make_entry(rnd_state *r, int index, double mutate)
{
    double l0 = rnd_uniform(r, 0.05, 0.2), vmax = rnd_uniform(r, 2.0, 10.0);
    double f_top = fmin(3500.0 / (l0 * 100.0), 175.0 / (vmax * l0));
    double f0 = f_top * rnd_uniform(r, 0.3, 1.0);
    double ta = rnd_uniform(r, 0.010, 0.020);
    double td = ta + rnd_uniform(r, fmax(0.03, 0.04 - ta), fmin(0.04, 0.06 - ta));
    kv arch[] = {{"max_force", f0},
                 {"optimal_fiber_length", l0},
                 {"tendon_slack_length", rnd_uniform(r, 0.1, 0.3)},
                 {"pennation_angle", rnd_uniform(r, 0, 30)},
                 {"timescale", 1.0 / vmax},
                 {"activation_timeconstant", ta},
                 {"deactivation_timeconstant", td}};
    int narch = (int)(sizeof arch / sizeof arch[0]);
    tow_strbuf b = {0};
    double u = rnd_uniform(r, 0, 1);
    if (u < 0.03 * mutate)
        tow_strbuf_puts(&b, "\xef\xbb\xbf");            /* byte-order mark */
    tow_strbuf_printf(&b, "/* generated entry %d */\n", index);
    tow_strbuf_puts(&b, "begindynamicparameters\ntimescale\nactivation_timeconstant\n"
                        "deactivation_timeconstant\ndamping\nenddynamicparameters\n");
    /* Some keywords go into defaultmuscle (inherited), some are overridden. */
    int split = rnd_uniform(r, 0, 1) < 0.3 * mutate ? (int)rnd_uniform(r, 1, narch) : 0;
    if (split) {
        tow_strbuf_puts(&b, "beginmuscle defaultmuscle\n");
        emit_lines(&b, r, arch, split, mutate);
        if (rnd_uniform(r, 0, 1) < 0.2)
            tow_strbuf_puts(&b, "damping 0.1\n");
        tow_strbuf_puts(&b, "endmuscle\n");
    }
    tow_strbuf_printf(&b, "beginmuscle m%d\n", index);
    if (split && rnd_uniform(r, 0, 1) < 0.5)
        emit_lines(&b, r, arch, 1, mutate);             /* an override of an inherited value */
    emit_lines(&b, r, arch + split, narch - split, mutate);
    if (rnd_uniform(r, 0, 1) < 0.05 * mutate)
        tow_strbuf_printf(&b, "max_contraction_velocity %.17g\n",
                          vmax * (1 + rnd_uniform(r, -2e-9, 2e-9)));
    if (rnd_uniform(r, 0, 1) < 0.03 * mutate)
        tow_strbuf_puts(&b, "damping 0.10000001\n");
    /* The excitation: a kind, points inside (sometimes far from) the match,
     * scaled so the clamped integral is about at most 0.5. */
    int kind = (int)rnd_uniform(r, 0, 3) % 3;
    int n = 1 + (int)rnd_uniform(r, 0, 12);
    double t[16], y[16];
    double level = rnd_uniform(r, 0.2, 1.0);
    for (int i = 0; i < n; i++) {
        t[i] = i == 0 ? rnd_uniform(r, 0.0, 0.3) : t[i - 1] + rnd_uniform(r, 0.01, 0.9 / n);
        y[i] = kind == 0 ? (i % 2 ? 0.0 : level * 0.5) : rnd_uniform(r, 0, 0.5);
    }
    double v = rnd_uniform(r, 0, 1);
    if (v < 0.05 * mutate)
        t[0] = -pow(10.0, rnd_uniform(r, 1, 300));      /* a far first point */
    else if (v < 0.08 * mutate && n > 1)
        t[n - 1] = pow(10.0, rnd_uniform(r, 1, 300));   /* a far last point */
    else if (v < 0.1 * mutate)
        y[(int)rnd_uniform(r, 0, n) % n] = rnd_uniform(r, 1.0, 3.0);  /* a point above 1 */
    if (rnd_uniform(r, 0, 1) >= 0.05 * mutate) {
        tow_strbuf_printf(&b, "excitation_format %s\nbeginexcitation time\n", format_name(kind));
        int empty = rnd_uniform(r, 0, 1) < 0.04 * mutate;
        for (int i = 0; i < n && !empty; i++)
            tow_strbuf_printf(&b, "(%.17g, %.17g)\n", t[i], y[i]);
        tow_strbuf_puts(&b, "endexcitation\n");
    }
    tow_strbuf_puts(&b, "endmuscle\n");
    char *text = tow_strbuf_finish(&b);
    assert_non_null(text);
    if (rnd_uniform(r, 0, 1) < 0.05 * mutate) {         /* CR line ends */
        tow_strbuf c = {0};
        for (const char *p = text; *p; p++) {
            if (*p == '\n')
                tow_strbuf_puts(&c, "\r\n");
            else
                tow_strbuf_add(&c, p, 1);
        }
        free(text);
        text = tow_strbuf_finish(&c);
        assert_non_null(text);
    }
    return text;
}

static void test_check_legal_iff_tournament_plays(void **state)
{
    (void)state;
    const char *env = getenv("TOW_DIFF_FILES");
    int files = env ? atoi(env) : DEFAULT_FILES;
    assert_true(files > 0);
    tow_rules rules;
    tow_diag_list d = {0};
    assert_int_equal(tow_rules_read(TOW_SOURCE_ROOT "/constraints/rules.txt", &rules, &d), 0);
    tow_entry house;
    tow_entry_options opt = {.rules = &rules};
    assert_int_equal(tow_entry_load(TOW_SOURCE_ROOT "/constraints/house.msl", &opt, &house), 0);
    assert_true(house.built);

    char dir[256];
    tow_test_tmp_path(dir, sizeof dir, "tow-diff-XXXXXX");
    assert_non_null(mkdtemp(dir));
    /* Verdicts of the texts, in file order. */
    char *valid = calloc((size_t)files, 1);
    assert_non_null(valid);
    rnd_state r = {12121212};
    int legal = 0, matches = 0, integrals = 0;
    double worst = 0.0;
    for (int i = 0; i < files; i++) {
        double mutate = i % 4 == 0 ? 0.0 : 1.0 + 3.0 * (i % 3);   /* some clean, most mutated */
        char *text = make_entry(&r, i, mutate);
        char name[64], path[320];
        snprintf(name, sizeof name, "e%06d.msl", i);
        snprintf(path, sizeof path, "%s/%s", dir, name);
        FILE *f = fopen(path, "wb");
        assert_non_null(f);
        assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
        assert_int_equal(fclose(f), 0);
        tow_entry e;
        assert_int_equal(tow_entry_load_text(name, text, (long)strlen(text), NULL, NULL, &opt, &e), 0);
        valid[i] = (char)e.report.valid;
        if (e.report.valid) {
            legal++;
            assert_true(e.built);
            /* the reported integral is the integral of what the model evaluates */
            double q = quadrature(&e.model);
            double diff = fabs(q - e.report.derived.excitation_integral_s);
            if (diff > worst)
                worst = diff;
            if (!(diff <= AGREE))
                fprintf(stderr, "%s: integral %.17g, quadrature %.17g\n%s\n", name,
                        e.report.derived.excitation_integral_s, q, text);
            assert_true(diff <= AGREE);
            integrals++;
            tow_bracket_entry a, b;
            memset(&a, 0, sizeof a);
            memset(&b, 0, sizeof b);
            snprintf(a.id, sizeof a.id, "e%d", i);
            snprintf(b.id, sizeof b.id, "house");
            a.muscle = &e.model;
            b.muscle = &house.model;
            tow_match_result m;
            tow_match_play(&a, &b, 0, &m);
            if (!m.ok)
                fprintf(stderr, "%s: a legal entry's match failed: %s\n%s\n", name,
                        m.failure ? m.failure : "?", text);
            assert_true(m.ok);
            tow_match_result_free(&m);
            matches++;
        }
        tow_entry_free(&e);
        free(text);
    }
    /* The tournament's view of the same files, from disk. */
    tow_field field;
    assert_int_equal(tow_field_load(dir, &opt, NULL, NULL, &field, &d), 0);
    assert_int_equal(field.file_count, files);
    char *plays = calloc((size_t)files, 1);
    assert_non_null(plays);
    for (int k = 0; k < field.entrant_count; k++)
        plays[atoi(field.entrants[k].id + 1)] = 1;
    int disagree = 0;
    for (int i = 0; i < files; i++)
        if (plays[i] != valid[i]) {
            fprintf(stderr, "e%06d.msl: check says %s, the tournament %s\n", i,
                    valid[i] ? "legal" : "illegal", plays[i] ? "plays it" : "does not");
            disagree++;
        }
    printf("differential: %d files, %d legal (each built and played to the end), %d illegal, "
           "%d disagreements between check and tournament; integral vs quadrature over %d "
           "legal files: worst %.3g\n", files, legal, files - legal, disagree, integrals, worst);
    assert_int_equal(disagree, 0);
    assert_true(legal > files / 5 && legal < files);     /* both verdicts well represented */
    assert_int_equal(matches, legal);
    tow_field_free(&field);
    for (int i = 0; i < files; i++) {
        char path[320];
        snprintf(path, sizeof path, "%s/e%06d.msl", dir, i);
        unlink(path);
    }
    rmdir(dir);
    free(plays);
    free(valid);
    tow_entry_free(&house);
    tow_rules_free(&rules);
    tow_diag_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_check_legal_iff_tournament_plays),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
