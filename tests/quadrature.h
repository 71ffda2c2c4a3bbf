/* quadrature.h - an independent quadrature of an excitation exactly as the
 * engine evaluates it (tow_muscle_excitation: the model's function, clamped
 * to [0, 1]), for the tests that hold the rules' integral against it
 * (test_integral.c, test_differential.c). It knows nothing of the pieces,
 * roots or Gauss-Legendre rules of function/function.c: adaptive Gauss-Kronrod
 * 7-15 (QUADPACK's QK15 nodes, weights and error estimate), split at the
 * point times and at the clamp's kinks, which it finds itself by a scan and
 * golden-section searches on the evaluated values. */
#ifndef TOW_TEST_QUADRATURE_H
#define TOW_TEST_QUADRATURE_H

#include <math.h>
#include <stdlib.h>

#include "tow.h"

static const double xgk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                              0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                              0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                              0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double wgk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                              0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                              0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                              0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                             0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

static double excitation(const tow_muscle *m, double t) { return tow_muscle_excitation(m, t); }

/* Gauss-Kronrod 15 on [a, b]: the estimate, and QUADPACK's error estimate
 * (the difference to the embedded 7-point Gauss rule, scaled by the
 * function's variation over the interval). */
static double qk15(const tow_muscle *m, double a, double b, double *err)
{
    double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double fc = excitation(m, c), fv1[7], fv2[7];
    double rk = fc * wgk[7], rg = fc * wg[3];
    for (int j = 0; j < 7; j++) {
        fv1[j] = excitation(m, c - h * xgk[j]);
        fv2[j] = excitation(m, c + h * xgk[j]);
        rk += wgk[j] * (fv1[j] + fv2[j]);
        if (j % 2 == 1)
            rg += wg[j / 2] * (fv1[j] + fv2[j]);
    }
    double mean = 0.5 * rk, asc = wgk[7] * fabs(fc - mean);
    for (int j = 0; j < 7; j++)
        asc += wgk[j] * (fabs(fv1[j] - mean) + fabs(fv2[j] - mean));
    asc *= fabs(h);
    double e = fabs((rk - rg) * h);
    if (asc != 0.0 && e != 0.0)
        e = asc * fmin(1.0, pow(200.0 * e / asc, 1.5));
    *err = e;
    return rk * h;
}

/* Adaptive bisection until each piece's error estimate is below tol
 * (relative to its share of the interval) or the piece is tiny. */
static double adapt(const tow_muscle *m, double a, double b, double tol, int depth)
{
    double err, q = qk15(m, a, b, &err);
    if (err <= tol || depth > 60 || b - a < 1e-15)
        return q;
    double mid = 0.5 * (a + b);
    return adapt(m, a, mid, 0.5 * tol, depth + 1) + adapt(m, mid, b, 0.5 * tol, depth + 1);
}

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* Where, between a and b, the excitation as the engine evaluates it before
 * clamping (tow_function_eval) crosses level: bisection on its values. */
static double bisect_crossing(const tow_function *f, double level, double a, double b)
{
    int below = tow_function_eval(f, a) < level;
    for (int it = 0; it < 2100; it++) {
        double mid = 0.5 * (a + b);
        if (mid <= a || mid >= b)
            break;
        if ((tow_function_eval(f, mid) < level) == below)
            a = mid;
        else
            b = mid;
    }
    return b;
}

/* The extremum of the evaluated function on [a, b], found by golden-section
 * search (maximum when want_max, else minimum). */
static double golden_extremum(const tow_function *f, double a, double b, int want_max)
{
    const double g = 0.6180339887498949;
    double sign = want_max ? -1.0 : 1.0;
    double c = b - g * (b - a), d = a + g * (b - a);
    for (int it = 0; it < 200 && b - a > 1e-16 * (1 + fabs(a)); it++) {
        if (sign * tow_function_eval(f, c) < sign * tow_function_eval(f, d))
            b = d;
        else
            a = c;
        c = b - g * (b - a);
        d = a + g * (b - a);
    }
    return 0.5 * (a + b);
}

#define SCAN_CELLS 512

static int push_cut(double **cuts, int *nc, int *cap, double t)
{
    if (*nc == *cap) {
        *cap *= 2;
        double *p = realloc(*cuts, (size_t)*cap * sizeof *p);
        if (!p)
            return -1;
        *cuts = p;
    }
    (*cuts)[(*nc)++] = t;
    return 0;
}

/* Integral over [0, 1] of the excitation the engine evaluates, split at
 * every point time inside (0, 1) (where a step jumps) and at every place
 * the unclamped value crosses 0 or 1 (where the clamp puts a kink, which
 * a Gauss-Kronrod rule cannot see when it falls between its last node and
 * the end of an interval). Crossings are found independently of the
 * function's pieces: a scan of SCAN_CELLS cells per interval for sign
 * changes, and golden-section searches for the extrema between samples
 * (so two crossings inside one cell are found too). */
static double quadrature(const tow_muscle *m)
{
    const tow_function *f = &m->excitation;
    int cap = 64, nc = 0;
    double *knots = malloc(((size_t)f->n + 2) * sizeof *knots), *cuts = malloc((size_t)cap * sizeof *cuts);
    assert_non_null(knots);
    assert_non_null(cuts);
    int nk = 0;
    knots[nk++] = 0.0;
    knots[nk++] = 1.0;
    for (int i = 0; i < f->n; i++)
        if (f->x[i] > 0.0 && f->x[i] < 1.0)
            knots[nk++] = f->x[i];
    qsort(knots, (size_t)nk, sizeof *knots, cmp_double);
    static const double levels[2] = {TOW_EXCITATION_MIN, TOW_EXCITATION_MAX};
    for (int i = 0; i + 1 < nk; i++) {
        double a = knots[i], b = knots[i + 1];
        assert_int_equal(push_cut(&cuts, &nc, &cap, a), 0);
        if (!(b > a) || f->kind == TOW_FN_STEP)
            continue;
        double xs[SCAN_CELLS + 1], fs[SCAN_CELLS + 1];
        for (int k = 0; k <= SCAN_CELLS; k++) {
            /* inside the open interval: the values there, not at its ends */
            xs[k] = k == 0 ? nextafter(a, b) : k == SCAN_CELLS ? nextafter(b, a)
                                                 : a + (b - a) * k / SCAN_CELLS;
            fs[k] = tow_function_eval(f, xs[k]);
        }
        for (int k = 0; k < SCAN_CELLS; k++) {
            for (int l = 0; l < 2; l++)
                if ((fs[k] < levels[l]) != (fs[k + 1] < levels[l]))
                    assert_int_equal(push_cut(&cuts, &nc, &cap,
                                              bisect_crossing(f, levels[l], xs[k], xs[k + 1])), 0);
            if (k > 0 && (fs[k] - fs[k - 1]) * (fs[k + 1] - fs[k]) < 0) {
                /* an extremum between xs[k-1] and xs[k+1]: the level may be
                 * crossed twice in there */
                int is_max = fs[k] > fs[k - 1];
                double xe = golden_extremum(f, xs[k - 1], xs[k + 1], is_max), fe = tow_function_eval(f, xe);
                for (int l = 0; l < 2; l++) {
                    if ((fe < levels[l]) != (fs[k - 1] < levels[l]))
                        assert_int_equal(push_cut(&cuts, &nc, &cap,
                                                  bisect_crossing(f, levels[l], xs[k - 1], xe)), 0);
                    if ((fe < levels[l]) != (fs[k + 1] < levels[l]))
                        assert_int_equal(push_cut(&cuts, &nc, &cap,
                                                  bisect_crossing(f, levels[l], xe, xs[k + 1])), 0);
                }
            }
        }
    }
    assert_int_equal(push_cut(&cuts, &nc, &cap, 1.0), 0);
    qsort(cuts, (size_t)nc, sizeof *cuts, cmp_double);
    double sum = 0.0;
    for (int i = 0; i + 1 < nc; i++)
        if (cuts[i + 1] > cuts[i])
            sum += adapt(m, cuts[i], cuts[i + 1], 1e-14, 0);
    free(knots);
    free(cuts);
    return sum;
}

#endif
