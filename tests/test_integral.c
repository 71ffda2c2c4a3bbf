/* test_integral.c - the excitation integral the rules judge is the integral
 * of the function the simulator evaluates (issue 12, item 4).
 *
 * Property test: for thousands of random and adversarial point sets (times
 * far outside the match, spans of 1e17 s and more, near-duplicate times,
 * splines that overshoot [0, 1], single points, held ends), the exact
 * clamped integral (tow_rules_excitation_integral_s, what `tow check`
 * reports) equals an independent quadrature of the excitation exactly as
 * the engine evaluates it during a match (tow_muscle_excitation: the model's
 * function, clamped to [0, 1]) to 1e-9. The quadrature is adaptive
 * Gauss-Kronrod 7-15 (nodes and weights of QUADPACK's QK15), split at every
 * point time inside the window, so it knows nothing of the pieces, roots or
 * Gauss-Legendre rules the integral uses. The worst disagreement is printed. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "tow.h"
#include "tow_rules.h"
#include "random_entry.h"
#include "quadrature.h"

#define CASES_PER_FAMILY 4000
#define AGREE 1e-9

#include "rules_fixture.h"

/* ---- Point sets -------------------------------------------------------------- */

typedef enum {
    FAMILY_RANDOM = 0,      /* times around the match, values beyond [0, 1] */
    FAMILY_FAR,             /* some times far outside the match (up to 1e300 s) */
    FAMILY_HUGE_SPAN,       /* one point 1e6 to 1e17 s away, the others inside */
    FAMILY_NEAR_DUPLICATE,  /* times closer than the spline's 1e-5 guard */
    FAMILY_OVERSHOOT,       /* alternating 0 / 1 at short spacing: splines leave [0, 1] */
    FAMILY_COUNT
} family;

static const char *family_name[FAMILY_COUNT] = {"random", "far times", "huge spans",
                                                "near-duplicate times", "overshooting splines"};

static int make_points(family fam, rnd_state *r, double *t, double *u, int max)
{
    int n = 1 + (int)rnd_uniform(r, 0, 12);
    if (n > max)
        n = max;
    double x = rnd_uniform(r, -0.5, 0.6);
    for (int i = 0; i < n; i++) {
        double gap;
        switch (fam) {
        case FAMILY_NEAR_DUPLICATE:
            gap = rnd_uniform(r, 0, 1) < 0.5 ? pow(10.0, rnd_uniform(r, -13, -5)) : rnd_uniform(r, 0.01, 0.3);
            break;
        case FAMILY_OVERSHOOT:
            gap = rnd_uniform(r, 0.002, 0.08);
            break;
        default:
            gap = rnd_uniform(r, 0.01, 0.4);
        }
        t[i] = i == 0 ? x : t[i - 1] + gap;
        u[i] = fam == FAMILY_OVERSHOOT ? (double)(i % 2) : rnd_uniform(r, -0.4, 1.4);
    }
    if (fam == FAMILY_FAR && n >= 1) {
        /* the first and/or last point pushed far away */
        int which = (int)rnd_uniform(r, 0, 3);
        double far = pow(10.0, rnd_uniform(r, 2, 300));
        if (which != 1)
            t[0] = -far;
        if (which != 0 && n >= 2)
            t[n - 1] = far * rnd_uniform(r, 0.5, 1.0);
    }
    if (fam == FAMILY_HUGE_SPAN && n >= 2) {
        double far = pow(10.0, rnd_uniform(r, 6, 17));
        if (rnd_uniform(r, 0, 1) < 0.5)
            t[0] = -far;
        else
            t[n - 1] = far;
    }
    return n;
}

static void test_integral_equals_quadrature(void **state)
{
    (void)state;
    rnd_state r = {20261216};
    double worst_all = 0.0;
    int cases = 0, refused = 0;
    for (int fam = 0; fam < FAMILY_COUNT; fam++) {
        double worst = 0.0;
        for (int c = 0; c < CASES_PER_FAMILY; c++) {
            double t[16], u[16];
            int n = make_points((family)fam, &r, t, u, 16);
            tow_fn_kind kind = (tow_fn_kind)(c % 3);
            char why[256];
            if (!tow_function_points_usable(kind, t, u, n, why, sizeof why)) {
                refused++;  /* the rules refuse it (excitation_function): nothing to integrate */
                continue;
            }
            tow_muscle m;
            memset(&m, 0, sizeof m);
            m.has_excitation = 1;
            assert_int_equal(tow_function_init(&m.excitation, kind, TOW_EXTEND_HOLD, t, u, n), 0);
            double exact = tow_rules_excitation_integral_s(&rules, &m.excitation);
            double q = quadrature(&m);
            double d = fabs(exact - q);
            if (d > worst)
                worst = d;
            if (!(d <= AGREE)) {
                fprintf(stderr, "family %s, case %d, kind %d, %d points:", family_name[fam], c,
                        (int)kind, n);
                for (int i = 0; i < n; i++)
                    fprintf(stderr, " (%.17g, %.17g)", t[i], u[i]);
                fprintf(stderr, "\n  integral %.17g, quadrature %.17g\n", exact, q);
            }
            assert_true(d <= AGREE);
            assert_true(exact >= 0.0 && exact <= 1.0);
            tow_function_free(&m.excitation);
            cases++;
        }
        printf("integral vs quadrature, %-22s worst |difference| %.3g\n", family_name[fam], worst);
        if (worst > worst_all)
            worst_all = worst;
    }
    printf("integral vs quadrature: %d cases (%d point sets refused by the rules), worst %.3g\n",
           cases, refused, worst_all);
    assert_true(cases >= 19000);
}

/* Closed forms: held ends, one point, a line crossing both clamps. */
static void test_integral_closed_forms(void **state)
{
    (void)state;
    tow_function f;
    double t1[] = {-1e300}, u1[] = {0.75};
    assert_int_equal(tow_function_init(&f, TOW_FN_STEP, TOW_EXTEND_HOLD, t1, u1, 1), 0);
    assert_close(tow_rules_excitation_integral_s(&rules, &f), 0.75, 0.0);
    tow_function_free(&f);
    /* a line from -1 at t = 0 to 2 at t = 1: clamped, 0 until 1/3, then the
     * line until 2/3, then 1: 1/6 + 1/3 = 1/2 */
    double t2[] = {0.0, 1.0}, u2[] = {-1.0, 2.0};
    assert_int_equal(tow_function_init(&f, TOW_FN_LINEAR, TOW_EXTEND_HOLD, t2, u2, 2), 0);
    assert_close(tow_rules_excitation_integral_s(&rules, &f), 0.5, 1e-15);
    tow_function_free(&f);
    /* a step at 1e-17 s after the far point: still exactly the held value */
    double t3[] = {-1e17, 0.25}, u3[] = {1.0, 0.0};
    assert_int_equal(tow_function_init(&f, TOW_FN_STEP, TOW_EXTEND_HOLD, t3, u3, 2), 0);
    assert_close(tow_rules_excitation_integral_s(&rules, &f), 0.25, 0.0);
    tow_function_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_integral_closed_forms),
        cmocka_unit_test(test_integral_equals_quadrature),
    };
    return cmocka_run_group_tests(tests, rules_setup, rules_teardown);
}
