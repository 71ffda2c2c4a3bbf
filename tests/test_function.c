/* test_function.c - the FMM spline, linear and step functions, and the exact
 * clamped integral, against closed-form values. */
#include "testutil.h"
#include "tow_function.h"

/* A cubic: the FMM end conditions reproduce any cubic exactly (the third
 * derivatives at the ends are those of the cubics through four points). */
static double cubic(double x) { return 0.3 - 1.2 * x + 0.7 * x * x + 0.25 * x * x * x; }
static double cubic_slope(double x) { return -1.2 + 1.4 * x + 0.75 * x * x; }

static void spline_reproduces_cubic(void **state)
{
    (void)state;
    double x[] = {-1.0, -0.3, 0.2, 0.9, 1.5, 2.6}, y[6];
    for (int i = 0; i < 6; i++)
        y[i] = cubic(x[i]);
    tow_function f;
    assert_int_equal(tow_function_init(&f, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_SLOPE, x, y, 6), 0);
    for (double t = -1.0; t <= 2.6; t += 0.01)
        assert_close(tow_function_eval(&f, t), cubic(t), 1e-11);
    /* Outside: straight lines with the end slopes. */
    assert_close(tow_function_eval(&f, -2.0), cubic(-1.0) - cubic_slope(-1.0), 1e-10);
    assert_close(tow_function_eval(&f, 3.6), cubic(2.6) + cubic_slope(2.6), 1e-10);
    assert_close(tow_function_slope(&f, 5.0), cubic_slope(2.6), 1e-10);
    tow_function_free(&f);
}

static void spline_interpolates_points(void **state)
{
    (void)state;
    double x[] = {0.0, 0.401, 0.402, 0.4035, 0.52725, 0.62875, 0.71875, 0.86125, 1.045};
    double y[] = {0.0, 0.0, 0.0, 0.0, 0.226667, 0.636667, 0.856667, 0.95, 0.993333};
    tow_function f;
    tow_function_init(&f, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_SLOPE, x, y, 9);
    for (int i = 0; i < 9; i++)
        assert_close(tow_function_eval(&f, x[i]), y[i], 1e-12);
    tow_function_free(&f);
}

static void two_points_are_a_line(void **state)
{
    (void)state;
    double x[] = {1.0, 3.0}, y[] = {2.0, 6.0};
    tow_function f;
    tow_function_init(&f, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_SLOPE, x, y, 2);
    assert_close(tow_function_eval(&f, 2.0), 4.0, 1e-14);
    assert_close(tow_function_eval(&f, 0.0), 0.0, 1e-14);
    assert_close(tow_function_eval(&f, 10.0), 20.0, 1e-13);
    tow_function_free(&f);
}

/* Three points, no end correction: FMM's end rows force equal second
 * derivatives at the first two and the last two knots, so the spline is the
 * parabola through the three points (Lagrange). */
static void three_points_are_the_parabola(void **state)
{
    (void)state;
    double x[] = {0.0, 1.0, 3.0}, y[] = {1.0, 0.0, 4.0};
    tow_function f;
    tow_function_init(&f, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_SLOPE, x, y, 3);
    for (double t = 0.0; t <= 3.0; t += 0.05) {
        double L = 1.0 * (t - 1) * (t - 3) / ((0 - 1) * (0 - 3)) +
                   4.0 * (t - 0) * (t - 1) / ((3 - 0) * (3 - 1));
        assert_close(tow_function_eval(&f, t), L, 1e-12);
    }
    tow_function_free(&f);
}

static void coincident_knots_are_guarded(void **state)
{
    (void)state;
    double x[] = {0.0, 0.5, 0.5, 1.0}, y[] = {0.0, 0.0, 1.0, 1.0};
    tow_function f;
    tow_function_init(&f, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_HOLD, x, y, 4);
    /* Finite everywhere, and still the data's curve: through its end
     * points, held beyond them, and point-symmetric about (0.5, 0.5) as the
     * data is (f(t) + f(1 - t) = 1; the spline of SPEC 2 is unchanged by
     * reflecting its data, guard included). */
    for (double t = -0.5; t <= 1.5; t += 0.01) {
        double v = tow_function_eval(&f, t);
        assert_true(isfinite(v));
        assert_close(v + tow_function_eval(&f, 1.0 - t), 1.0, 1e-8);
    }
    assert_true(tow_function_eval(&f, 0.0) == 0.0 && tow_function_eval(&f, 1.0) == 1.0);
    assert_true(tow_function_eval(&f, -0.5) == 0.0 && tow_function_eval(&f, 1.5) == 1.0);
    tow_function_free(&f);
}

static void step_and_linear(void **state)
{
    (void)state;
    double x[] = {0.2, 0.5, 0.8}, y[] = {0.0, 1.0, 0.25};
    tow_function s, l;
    tow_function_init(&s, TOW_FN_STEP, TOW_EXTEND_HOLD, x, y, 3);
    tow_function_init(&l, TOW_FN_LINEAR, TOW_EXTEND_HOLD, x, y, 3);
    assert_close(tow_function_eval(&s, 0.0), 0.0, 0);   /* held before the first point */
    assert_close(tow_function_eval(&s, 0.5), 1.0, 0);   /* the last point at or before t */
    assert_close(tow_function_eval(&s, 0.4999), 0.0, 0);
    assert_close(tow_function_eval(&s, 2.0), 0.25, 0);  /* held after the last */
    assert_close(tow_function_eval(&l, 0.35), 0.5, 1e-15);
    assert_close(tow_function_eval(&l, 0.65), 0.625, 1e-15);
    assert_close(tow_function_eval(&l, 5.0), 0.25, 0);
    /* Integrals on [0, 1]: step 0.3*1 + 0.2*0.25; linear 0.15 + 0.1875 + 0.05. */
    assert_close(tow_function_integral_clamped(&s, 0, 1, 0, 1), 0.35, 1e-15);
    assert_close(tow_function_integral_clamped(&l, 0, 1, 0, 1), 0.15 + 0.1875 + 0.05, 1e-15);
    tow_function_free(&s);
    tow_function_free(&l);
}

/* The segment cursor (tow_function_eval_from) only saves the search: from
 * any starting segment, walking forward, backward or jumping, the values are
 * those of tow_function_eval bit for bit, on every kind, with coincident
 * points, at the points themselves and on both extensions; and the left
 * limit is the value just below. */
static void cursor_gives_the_same_values(void **state)
{
    (void)state;
    double x[] = {0.0, 0.1, 0.35, 0.35, 0.6, 0.9, 1.2}, y[] = {0.1, 0.8, 0.3, 0.5, 0.9, 0.2, 0.4};
    const tow_fn_kind kinds[] = {TOW_FN_NATURAL_CUBIC, TOW_FN_LINEAR, TOW_FN_STEP};
    const int counts[] = {1, 2, 7};
    for (int ik = 0; ik < 3; ik++)
        for (int e = 0; e < 2; e++)
            for (int ic = 0; ic < 3; ic++) {
                tow_function f;
                assert_int_equal(tow_function_init(&f, kinds[ik], e ? TOW_EXTEND_HOLD
                                                                    : TOW_EXTEND_SLOPE,
                                                   x, y, counts[ic]), 0);
                int walk = 0, starts[] = {-7, 0, 1, 3, 5, 6, 40};
                for (int pass = 0; pass < 3; pass++)
                    for (int j = 0; j <= 400; j++) {
                        /* forward, backward, then scattered; every 25th t a point */
                        int jj = pass == 0 ? j : pass == 1 ? 400 - j : (j * 137) % 401;
                        double t = jj % 25 == 0 ? x[(jj / 25) % 7] : -0.5 + 2.2 * jj / 400.0;
                        double want = tow_function_eval(&f, t);
                        double got = tow_function_eval_from(&f, t, &walk);
                        assert_memory_equal(&want, &got, sizeof want);
                        int start = starts[jj % 7];
                        got = tow_function_eval_from(&f, t, &start);
                        assert_memory_equal(&want, &got, sizeof want);
                        /* the left limit is the value just below t: for a
                         * step exactly; for a curve to rounding (also at the
                         * coincident points, where the curve jumps) */
                        double below = tow_function_eval(&f, nextafter(t, -INFINITY));
                        start = starts[(jj + 3) % 7];
                        got = tow_function_left_limit_from(&f, t, &start);
                        if (kinds[ik] == TOW_FN_STEP)
                            assert_memory_equal(&below, &got, sizeof below);
                        else
                            assert_close(got, below, 1e-10);
                    }
                tow_function_free(&f);
            }
    /* Known values: a step's left limit at a point is the level before it;
     * a curve continues past its last point with its end slope. */
    tow_function st, sp;
    tow_function_init(&st, TOW_FN_STEP, TOW_EXTEND_HOLD, x, y, 7);
    tow_function_init(&sp, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_SLOPE, x, y, 7);
    int k = 0;
    assert_close(tow_function_left_limit_from(&st, 0.6, &k), 0.5, 0);
    assert_close(tow_function_eval_from(&st, 0.6, &k), 0.9, 0);
    assert_close(tow_function_left_limit_from(&st, 0.0, &k), 0.1, 0); /* held before */
    /* Knots closer than the 1e-5 guard: the pieces are computed with the
     * guarded spacing and do not meet; the left limit is the left piece's
     * end, y[k] + dx (b + dx (c + dx d)), not the next point's value. */
    static const double cx[] = {0.0, 0.3, 0.3 + 2e-6, 0.6, 1.0}, cy[] = {0.0, 0.2, 0.8, 0.4, 0.1};
    tow_function close;
    tow_function_init(&close, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_HOLD, cx, cy, 5);
    double dx = cx[2] - cx[1];
    double end = cy[1] + dx * (close.b[1] + dx * (close.c[1] + dx * close.d[1]));
    k = 0;
    assert_true(fabs(end - cy[2]) > 0.1); /* a real jump at the second knot */
    assert_close(tow_function_left_limit_from(&close, cx[2], &k), end, 1e-15);
    assert_close(tow_function_eval(&close, nextafter(cx[2], -INFINITY)), end, 1e-10);
    assert_close(tow_function_eval_from(&close, cx[2], &k), cy[2], 0);
    tow_function_free(&close);
    assert_close(tow_function_eval_from(&sp, 1.7, &k),
                 0.4 + 0.5 * tow_function_slope(&sp, 1.2), 1e-15);
    assert_close(tow_function_eval_from(&sp, -0.5, &k),
                 0.1 - 0.5 * tow_function_slope(&sp, 0.0), 1e-15);
    tow_function_free(&st);
    tow_function_free(&sp);
}

/* Clamping: a line from -1 to 2 over [0, 1], clamped to [0, 1], has
 * integral = the area of the part between 1/3 and 2/3 (1/6) + 1 * 1/3 = 1/2.
 * Its worst excursion is the larger of 1 below and 1 above: both are 1, so
 * the line from -1 to 2.5 is used for that (1.5 above wins). */
static void clamped_integral_of_a_line(void **state)
{
    (void)state;
    double x[] = {0.0, 1.0}, y[] = {-1.0, 2.0};
    tow_function f;
    tow_function_init(&f, TOW_FN_LINEAR, TOW_EXTEND_HOLD, x, y, 2);
    assert_close(tow_function_integral_clamped(&f, 0, 1, 0, 1), 0.5, 1e-14);
    tow_function_free(&f);
    double y2[] = {-1.0, 2.5}, where, extreme;
    tow_function_init(&f, TOW_FN_LINEAR, TOW_EXTEND_HOLD, x, y2, 2);
    assert_true(tow_function_find_excursion(&f, 0, 1, 0, 1, &where, &extreme));
    assert_close(extreme, 2.5, 1e-15);
    assert_close(where, 1.0, 1e-15);
    tow_function_free(&f);
}

/* A spline through points in [0,1] that overshoots 1 between them: the exact
 * clamped integral against a fine midpoint sum of the clamped values. */
static void clamped_integral_of_an_overshooting_spline(void **state)
{
    (void)state;
    double x[] = {0.0, 0.1, 0.2, 0.5, 0.55, 1.0}, y[] = {0.0, 1.0, 1.0, 0.0, 1.0, 0.0};
    tow_function f;
    tow_function_init(&f, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_HOLD, x, y, 6);
    const int N = 2000000;
    double sum = 0.0;
    for (int i = 0; i < N; i++) {
        double v = tow_function_eval(&f, (i + 0.5) / N);
        sum += (v < 0 ? 0 : v > 1 ? 1 : v) / N;
    }
    assert_close(tow_function_integral_clamped(&f, 0, 1, 0, 1), sum, 1e-9);
    double where, extreme;
    assert_true(tow_function_find_excursion(&f, 0, 1, 0, 1, &where, &extreme));
    assert_true(extreme > 1.0 || extreme < 0.0);
    tow_function_free(&f);
}

/* tow_function_piece_on / tow_fn_piece_value (issue 27): the piece the
 * simulator evaluates inside one segment gives the hint-free left limit bit
 * for bit, at random points of random functions (coincident knots and knots
 * closer than SIMM's 1e-5 guard included), and is refused where one piece
 * does not cover the interval. */
static unsigned long piece_rng = 2027;
static double piece_uniform(void)
{
    piece_rng = piece_rng * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(piece_rng >> 11) / 9007199254740992.0;
}

static void piece_gives_the_left_limit(void **state)
{
    (void)state;
    const tow_fn_kind kinds[] = {TOW_FN_NATURAL_CUBIC, TOW_FN_LINEAR, TOW_FN_STEP};
    long checked = 0;
    for (int rep = 0; rep < 60; rep++)
        for (int ik = 0; ik < 3; ik++)
            for (int e = 0; e < 2; e++) {
                int n = 2 + rep % 9;
                double x[12], y[12];
                x[0] = -0.3 + piece_uniform();
                y[0] = 2.0 * piece_uniform() - 0.5;
                for (int i = 1; i < n; i++) {
                    double r = piece_uniform(); /* wide, narrow, sub-guard or coincident */
                    double gap = r < 0.1 ? 0.0 : r < 0.2 ? 4e-6 * piece_uniform() : 0.4 * r;
                    x[i] = x[i - 1] + gap;
                    y[i] = 2.0 * piece_uniform() - 0.5;
                }
                tow_function f;
                assert_int_equal(tow_function_init(&f, kinds[ik], e ? TOW_EXTEND_HOLD
                                                                    : TOW_EXTEND_SLOPE,
                                                   x, y, n), 0);
                for (int k = 0; k + 1 < n; k++) {
                    if (!(x[k] < x[k + 1]))
                        continue;
                    double a = x[k] + (x[k + 1] - x[k]) * piece_uniform() * 0.5;
                    double b = x[k + 1] - (x[k + 1] - x[k]) * piece_uniform() * 0.5;
                    double from = k % 3 == 0 ? x[k] : a, to = k % 4 == 0 ? x[k + 1] : b;
                    if (!(from < to))
                        continue;
                    tow_fn_piece p;
                    assert_int_equal(tow_function_piece_on(&f, from, to, &p), 1);
                    for (int j = 0; j < 40; j++) {
                        double t = j == 0 ? to : j == 1 ? nextafter(from, INFINITY)
                                 : from + (to - from) * piece_uniform();
                        if (!(t > from))
                            continue;
                        int none = -1;
                        double want = tow_function_left_limit_from(&f, t, &none);
                        double got = tow_fn_piece_value(&p, t);
                        assert_memory_equal(&want, &got, sizeof want);
                        checked++;
                    }
                    /* across the next point, or reaching before the first:
                     * no single piece */
                    if (k + 2 < n && x[k + 1] < x[k + 2])
                        assert_int_equal(tow_function_piece_on(&f, from, x[k + 2], &p), 0);
                    assert_int_equal(tow_function_piece_on(&f, x[0] - 0.1, to, &p), 0);
                }
                tow_function_free(&f);
            }
    assert_true(checked > 10000);
    /* A known value: the line through (0, 0.2) and (2, 1.0) at 0.5 is 0.4. */
    double lx[] = {0.0, 2.0, 3.0}, ly[] = {0.2, 1.0, 0.0};
    tow_function lin;
    assert_int_equal(tow_function_init(&lin, TOW_FN_LINEAR, TOW_EXTEND_HOLD, lx, ly, 3), 0);
    tow_fn_piece p;
    assert_int_equal(tow_function_piece_on(&lin, 0.25, 2.0, &p), 1);
    assert_close(tow_fn_piece_value(&p, 0.5), 0.4, 1e-15);
    assert_close(tow_fn_piece_value(&p, 2.0), 1.0, 1e-15); /* the left piece's end */
    assert_int_equal(tow_function_piece_on(&lin, 0.25, 0.25, &p), 0); /* empty */
    assert_int_equal(tow_function_piece_on(&lin, 2.5, 3.5, &p), 0); /* past the last point */
    tow_function_free(&lin);
}

/* The clamp crossings of straight pieces (issue 27: found from the line's
 * own crossing, not by sixty halvings): each is the first double where the
 * function as evaluated passes the level (the double before it is on the
 * other side), and it is within rounding of the exact crossing of the line
 * through the two points. */
static void line_crossings_are_the_flip_points(void **state)
{
    (void)state;
    long checked = 0;
    for (int rep = 0; rep < 200; rep++) {
        int n = 2 + rep % 30;
        double x[32], y[32];
        x[0] = -1.0 + 2.0 * piece_uniform();
        for (int i = 0; i < n; i++) {
            if (i > 0)
                x[i] = x[i - 1] + (rep % 5 == 0 ? 1e-3 : 0.5) * (0.01 + piece_uniform());
            y[i] = 2.0 * piece_uniform() - 0.5;
        }
        tow_function f;
        assert_int_equal(tow_function_init(&f, TOW_FN_LINEAR, TOW_EXTEND_HOLD, x, y, n), 0);
        for (int k = 0; k + 1 < n; k++) {
            double out[TOW_FN_SEGMENT_CROSSINGS_MAX];
            int nc = tow_function_segment_crossings(&f, k, 0.0, 1.0, out);
            int want = 0;
            const double levels[2] = {0.0, 1.0};
            for (int l = 0; l < 2; l++) {
                double L = levels[l];
                if (fabs(y[k] - L) < 1e-9 || fabs(y[k + 1] - L) < 1e-9)
                    goto next; /* an end on the level: inside or not is rounding */
                if ((y[k] < L) != (y[k + 1] < L)) {
                    double exact = x[k] + (L - y[k]) / (y[k + 1] - y[k]) * (x[k + 1] - x[k]);
                    int hit = 0;
                    for (int i = 0; i < nc; i++)
                        if (fabs(out[i] - exact) < 1e-12) {
                            double before = tow_function_eval(&f, nextafter(out[i], -INFINITY));
                            double at = tow_function_eval(&f, out[i]);
                            assert_true((before < L) != (at < L));
                            hit = 1;
                            checked++;
                        }
                    assert_true(hit);
                    want++;
                }
            }
            assert_int_equal(nc, want);
        next:;
        }
        tow_function_free(&f);
    }
    assert_true(checked > 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(spline_reproduces_cubic),
        cmocka_unit_test(spline_interpolates_points),
        cmocka_unit_test(two_points_are_a_line),
        cmocka_unit_test(three_points_are_the_parabola),
        cmocka_unit_test(coincident_knots_are_guarded),
        cmocka_unit_test(step_and_linear),
        cmocka_unit_test(cursor_gives_the_same_values),
        cmocka_unit_test(clamped_integral_of_a_line),
        cmocka_unit_test(clamped_integral_of_an_overshooting_spline),
        cmocka_unit_test(piece_gives_the_left_limit),
        cmocka_unit_test(line_crossings_are_the_flip_points),
    };
    return cmocka_run_group_tests_name("function", tests, NULL, NULL);
}
