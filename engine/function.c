/* function.c - curves and excitations given by points (see tow_function.h).
 *
 * Natural cubic: the Forsythe-Malcolm-Moler SPLINE routine as SIMM and
 * OpenSim's NaturalCubicSpline write it, with every knot spacing guarded by
 * max(1e-5, dx) so coincident points do not divide by zero. Each piece is a
 * polynomial in s = t - x[k], which is also what lets the clamped integral be
 * computed exactly (section "clamped integral" below). */
#include "tow_function.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TOW_SPLINE_MIN_DX 1e-5  /* SIMM's TINY_NUMBER guard on knot spacing */

static double guard_dx(double dx) { return dx > TOW_SPLINE_MIN_DX ? dx : TOW_SPLINE_MIN_DX; }

/* FMM SPLINE: b, c, d for n >= 2 points (b = y', c = y''/2, d = y'''/6 per knot). */
static void fmm_coefficients(int n, const double *x, const double *y, double *b,
                             double *c, double *d)
{
    if (n == 2) {
        double t = guard_dx(x[1] - x[0]);
        b[0] = b[1] = (y[1] - y[0]) / t;
        c[0] = c[1] = d[0] = d[1] = 0.0;
        return;
    }
    int nm1 = n - 1, nm2 = n - 2;
    /* Tridiagonal system: b = diagonal, d = off-diagonal, c = right-hand side. */
    d[0] = guard_dx(x[1] - x[0]);
    c[1] = (y[1] - y[0]) / d[0];
    for (int i = 1; i < nm1; i++) {
        d[i] = guard_dx(x[i + 1] - x[i]);
        b[i] = 2.0 * (d[i - 1] + d[i]);
        c[i + 1] = (y[i + 1] - y[i]) / d[i];
        c[i] = c[i + 1] - c[i];
    }
    /* End conditions: third derivatives at the ends match those of the cubics
     * through the first and last four points (none with three points). */
    b[0] = -d[0];
    b[nm1] = -d[nm2];
    c[0] = c[nm1] = 0.0;
    if (n > 3) {
        double d31 = guard_dx(x[3] - x[1]), d20 = guard_dx(x[2] - x[0]);
        double d1 = guard_dx(x[nm1] - x[n - 3]), d2 = guard_dx(x[nm2] - x[n - 4]);
        double d30 = guard_dx(x[3] - x[0]), d3 = guard_dx(x[nm1] - x[n - 4]);
        c[0] = c[2] / d31 - c[1] / d20;
        c[nm1] = c[nm2] / d1 - c[n - 3] / d2;
        c[0] = c[0] * d[0] * d[0] / d30;
        c[nm1] = -c[nm1] * d[nm2] * d[nm2] / d3;
    }
    for (int i = 1; i < n; i++) { /* forward elimination */
        double t = d[i - 1] / b[i - 1];
        b[i] -= t * d[i - 1];
        c[i] -= t * c[i - 1];
    }
    c[nm1] /= b[nm1]; /* back substitution */
    for (int i = nm2; i >= 0; i--)
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    /* Polynomial coefficients. */
    b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1]);
    for (int i = 0; i < nm1; i++) {
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
        d[i] = (c[i + 1] - c[i]) / d[i];
        c[i] *= 3.0;
    }
    c[nm1] *= 3.0;
    d[nm1] = d[nm2];
}

int tow_function_init(tow_function *f, tow_fn_kind kind, tow_fn_extend extend,
                      const double *x, const double *y, int n)
{
    memset(f, 0, sizeof *f);
    if (n < 1)
        return -1;
    size_t sz = (size_t)n * sizeof(double);
    f->x = malloc(sz); f->y = malloc(sz);
    f->b = calloc((size_t)n, sizeof(double));
    f->c = calloc((size_t)n, sizeof(double));
    f->d = calloc((size_t)n, sizeof(double));
    if (!f->x || !f->y || !f->b || !f->c || !f->d) {
        tow_function_free(f);
        return -1;
    }
    memcpy(f->x, x, sz);
    memcpy(f->y, y, sz);
    f->kind = kind;
    f->extend = extend;
    f->n = n;
    if (n >= 2 && kind == TOW_FN_NATURAL_CUBIC) {
        fmm_coefficients(n, x, y, f->b, f->c, f->d);
    } else if (n >= 2 && kind == TOW_FN_LINEAR) {
        for (int i = 0; i + 1 < n; i++)
            f->b[i] = (y[i + 1] - y[i]) / guard_dx(x[i + 1] - x[i]);
        f->b[n - 1] = f->b[n - 2];
    }
    return 0;
}

int tow_function_copy(tow_function *dst, const tow_function *src)
{
    memset(dst, 0, sizeof *dst);
    if (src->n < 1)
        return 0;
    size_t sz = (size_t)src->n * sizeof(double);
    dst->x = malloc(sz); dst->y = malloc(sz);
    dst->b = malloc(sz); dst->c = malloc(sz); dst->d = malloc(sz);
    if (!dst->x || !dst->y || !dst->b || !dst->c || !dst->d) {
        tow_function_free(dst);
        return -1;
    }
    memcpy(dst->x, src->x, sz); memcpy(dst->y, src->y, sz);
    memcpy(dst->b, src->b, sz); memcpy(dst->c, src->c, sz); memcpy(dst->d, src->d, sz);
    dst->kind = src->kind;
    dst->extend = src->extend;
    dst->n = src->n;
    return 0;
}

void tow_function_free(tow_function *f)
{
    if (!f)
        return;
    free(f->x); free(f->y); free(f->b); free(f->c); free(f->d);
    memset(f, 0, sizeof *f);
}

/* ---- Pieces -------------------------------------------------------------
 * The function is a sequence of polynomial pieces p(s) = a0 + a1 s + a2 s^2 +
 * a3 s^3, s = t - origin, valid on [lo, hi): the left extension, one piece per
 * segment, the right extension. Evaluation, the integral and the excursion
 * search all walk these pieces, so they agree by construction. */
typedef struct {
    double t_lo, t_hi;  /* validity interval (may be infinite at the ends) */
    double origin;      /* s = t - origin */
    double a[4];        /* polynomial coefficients in s */
} fn_piece;

/* Does point k come before t: x[k] <= t, or x[k] < t for a left limit? */
static int before(const tow_function *f, int k, double t, int left_limit)
{
    return left_limit ? f->x[k] < t : f->x[k] <= t;
}

/* Index of the last point that comes before t (see before()), in [0, n-1];
 * -1 if none does. */
static int last_before(const tow_function *f, double t, int left_limit)
{
    if (!before(f, 0, t, left_limit))
        return -1;
    int lo = 0, hi = f->n - 1; /* invariant: point lo comes before t */
    if (before(f, hi, t, left_limit))
        return hi;
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (before(f, mid, t, left_limit))
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

static int last_at_or_before(const tow_function *f, double t) { return last_before(f, t, 0); }

/* The segment k (x[k] before t, x[k+1] not) for a t strictly inside the
 * points. The right-hand side asks for nearby abscissae over and over, so
 * the caller's remembered segment and the next one are tried first; the
 * answer is the same as the search's whatever *segment held. */
static int find_segment(const tow_function *f, double t, int *segment, int left_limit)
{
    int k = segment ? *segment : -1, last = f->n - 1;
    if (k >= 0 && k < last && before(f, k, t, left_limit)) {
        if (!before(f, k + 1, t, left_limit))
            return k;
        if (k + 1 < last && !before(f, k + 2, t, left_limit))
            return *segment = k + 1;
    }
    k = last_before(f, t, left_limit);
    if (segment)
        *segment = k;
    return k;
}

/* Piece number p: 0 = left extension, 1..n-1 = segments, n = right extension. */
static void get_piece(const tow_function *f, int p, fn_piece *out)
{
    int n = f->n;
    memset(out, 0, sizeof *out);
    if (p == 0) {
        out->t_lo = -INFINITY; out->t_hi = f->x[0]; out->origin = f->x[0];
        out->a[0] = f->y[0];
        if (f->extend == TOW_EXTEND_SLOPE && f->kind != TOW_FN_STEP && n >= 2)
            out->a[1] = f->b[0];
        return;
    }
    if (p >= n) {
        out->t_lo = f->x[n - 1]; out->t_hi = INFINITY; out->origin = f->x[n - 1];
        out->a[0] = f->y[n - 1];
        if (f->extend == TOW_EXTEND_SLOPE && f->kind != TOW_FN_STEP && n >= 2)
            out->a[1] = f->b[n - 1];
        return;
    }
    int k = p - 1;
    out->t_lo = f->x[k]; out->t_hi = f->x[k + 1]; out->origin = f->x[k];
    out->a[0] = f->y[k];
    if (f->kind == TOW_FN_NATURAL_CUBIC) {
        out->a[1] = f->b[k]; out->a[2] = f->c[k]; out->a[3] = f->d[k];
    } else if (f->kind == TOW_FN_LINEAR) {
        out->a[1] = f->b[k];
    }
}

static double poly(const double a[4], double s) { return a[0] + s * (a[1] + s * (a[2] + s * a[3])); }
static double poly_slope(const double a[4], double s) { return a[1] + s * (2.0 * a[2] + 3.0 * s * a[3]); }

/* Piece containing t: the last point at or before t starts it; at or past the
 * last point, the right extension. */
static int piece_of(const tow_function *f, double t)
{
    int k = last_at_or_before(f, t);
    if (k < 0)
        return 0;
    if (k >= f->n - 1)
        return f->n;
    return k + 1;
}

/* The hot path of the right-hand side. Inside the points: the segment's
 * polynomial; outside: the end value, plus the end slope for a curve that
 * extends with its slope (get_piece's extension pieces, written out). */
static double eval_from(const tow_function *f, double t, int *segment, int left_limit)
{
    int n = f->n;
    if (n < 1)
        return 0.0;
    int inside = left_limit ? t > f->x[0] && t <= f->x[n - 1] : t >= f->x[0] && t < f->x[n - 1];
    if (n >= 2 && inside) {
        int k = find_segment(f, t, segment, left_limit);
        double dx = t - f->x[k];
        switch (f->kind) {
        case TOW_FN_NATURAL_CUBIC: return f->y[k] + dx * (f->b[k] + dx * (f->c[k] + dx * f->d[k]));
        case TOW_FN_LINEAR: return f->y[k] + dx * f->b[k];
        default: return f->y[k];
        }
    }
    int right = !before(f, 0, t, left_limit) ? 0 : 1; /* which extension */
    int end = right ? n - 1 : 0;
    if (f->extend == TOW_EXTEND_SLOPE && f->kind != TOW_FN_STEP && n >= 2)
        return f->y[end] + (t - f->x[end]) * f->b[end];
    return f->y[end];
}

double tow_function_eval(const tow_function *f, double t) { return eval_from(f, t, NULL, 0); }

double tow_function_eval_from(const tow_function *f, double t, int *segment)
{
    return eval_from(f, t, segment, 0);
}

double tow_function_left_limit_from(const tow_function *f, double t, int *segment)
{
    /* The piece that ends at t, evaluated at its end. A step function jumps
     * at its points; a spline or linear function whose points are closer
     * than SIMM's guard of 1e-5 is computed with the guarded spacing, so its
     * pieces do not meet there either, and elsewhere the end of the left
     * piece differs from the next point's value by rounding only. */
    return eval_from(f, t, segment, 1);
}

double tow_function_slope(const tow_function *f, double t)
{
    if (f->n < 1)
        return 0.0;
    fn_piece pc;
    get_piece(f, piece_of(f, t), &pc);
    return poly_slope(pc.a, t - pc.origin);
}

/* ---- Clamped integral ---------------------------------------------------
 * On each piece the cubic is split at its critical points into monotone
 * runs; in each run the crossings of lo and hi are found by bisection to
 * machine precision; between crossings the clamped function is either a
 * constant or the polynomial itself, integrated in closed form. */

static double poly_antideriv(const double a[4], double s)
{
    return s * (a[0] + s * (a[1] / 2.0 + s * (a[2] / 3.0 + s * a[3] / 4.0)));
}

/* Critical points of the cubic in (s0, s1), sorted; returns their count (<= 2). */
static int critical_points(const double a[4], double s0, double s1, double out[2])
{
    double A = 3.0 * a[3], B = 2.0 * a[2], C = a[1];
    double r[2];
    int m = 0;
    if (A == 0.0) {
        if (B != 0.0)
            r[m++] = -C / B;
    } else {
        double disc = B * B - 4.0 * A * C;
        if (disc >= 0.0) {
            double sq = sqrt(disc);
            double q = -0.5 * (B + (B >= 0 ? sq : -sq)); /* stable quadratic roots */
            r[m++] = q / A;
            if (q != 0.0)
                r[m++] = C / q;
        }
    }
    int k = 0;
    for (int i = 0; i < m; i++)
        if (r[i] > s0 && r[i] < s1)
            out[k++] = r[i];
    if (k == 2 && out[0] > out[1]) {
        double t = out[0]; out[0] = out[1]; out[1] = t;
    }
    return k;
}

/* Root of p(s) = level in [s0, s1] where p is monotone and changes side. */
static double bisect_level(const double a[4], double level, double s0, double s1)
{
    double f0 = poly(a, s0) - level;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (s0 + s1);
        if (mid <= s0 || mid >= s1)
            break;
        double fm = poly(a, mid) - level;
        if ((fm < 0) == (f0 < 0)) {
            s0 = mid; f0 = fm;
        } else {
            s1 = mid;
        }
    }
    return 0.5 * (s0 + s1);
}

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* Integral of clamp(p(s), lo, hi) for s in [s0, s1] (finite). */
static double clamped_poly_integral(const double a[4], double s0, double s1, double lo,
                                    double hi)
{
    double cuts[16];
    int nc = 0;
    double crit[2];
    int ncrit = critical_points(a, s0, s1, crit);
    double run[4];
    int nrun = 0;
    run[nrun++] = s0;
    for (int i = 0; i < ncrit; i++)
        run[nrun++] = crit[i];
    run[nrun++] = s1;
    cuts[nc++] = s0;
    for (int r = 0; r + 1 < nrun; r++) {
        double levels[2] = {lo, hi};
        for (int l = 0; l < 2; l++) {
            double fa = poly(a, run[r]) - levels[l], fb = poly(a, run[r + 1]) - levels[l];
            if ((fa < 0) != (fb < 0))
                cuts[nc++] = bisect_level(a, levels[l], run[r], run[r + 1]);
        }
        cuts[nc++] = run[r + 1];
    }
    qsort(cuts, (size_t)nc, sizeof cuts[0], cmp_double);
    double sum = 0.0;
    for (int i = 0; i + 1 < nc; i++) {
        double u = cuts[i], v = cuts[i + 1];
        if (v <= u)
            continue;
        double mid = poly(a, 0.5 * (u + v));
        if (mid <= lo)
            sum += lo * (v - u);
        else if (mid >= hi)
            sum += hi * (v - u);
        else
            sum += poly_antideriv(a, v) - poly_antideriv(a, u);
    }
    return sum;
}

double tow_function_integral_clamped(const tow_function *f, double t0, double t1,
                                     double lo, double hi)
{
    if (!(t1 > t0))
        return 0.0;
    if (f->n < 1) /* no function: the value 0, clamped */
        return (0.0 < lo ? lo : 0.0 > hi ? hi : 0.0) * (t1 - t0);
    double sum = 0.0;
    for (int p = 0; p <= f->n; p++) {
        fn_piece pc;
        get_piece(f, p, &pc);
        double u = pc.t_lo > t0 ? pc.t_lo : t0;
        double v = pc.t_hi < t1 ? pc.t_hi : t1;
        if (v > u)
            sum += clamped_poly_integral(pc.a, u - pc.origin, v - pc.origin, lo, hi);
    }
    return sum;
}

int tow_function_segment_crossings(const tow_function *f, int k, double lo, double hi,
                                   double out[6])
{
    if (k < 0 || k >= f->n - 1 || f->kind == TOW_FN_STEP)
        return 0; /* a step function is constant on its segments */
    fn_piece pc;
    get_piece(f, k + 1, &pc);
    double s1 = pc.t_hi - pc.origin, crit[2];
    int ncrit = critical_points(pc.a, 0.0, s1, crit);
    double run[4];
    int nrun = 0, nc = 0;
    run[nrun++] = 0.0;
    for (int i = 0; i < ncrit; i++)
        run[nrun++] = crit[i];
    run[nrun++] = s1;
    for (int r = 0; r + 1 < nrun; r++) {
        double found[2];
        int nf = 0;
        const double levels[2] = {lo, hi};
        for (int l = 0; l < 2; l++) {
            double fa = poly(pc.a, run[r]) - levels[l], fb = poly(pc.a, run[r + 1]) - levels[l];
            if ((fa < 0) != (fb < 0))
                found[nf++] = bisect_level(pc.a, levels[l], run[r], run[r + 1]);
        }
        if (nf == 2 && found[1] < found[0]) {
            double t = found[0]; found[0] = found[1]; found[1] = t;
        }
        for (int i = 0; i < nf; i++) {
            double t = found[i] + pc.origin;
            if (t > f->x[k] && t < f->x[k + 1] && (nc == 0 || t > out[nc - 1]))
                out[nc++] = t;
        }
    }
    return nc;
}

int tow_function_find_excursion(const tow_function *f, double t0, double t1,
                                double lo, double hi, double *where_x, double *extreme_y)
{
    int found = 0;
    double worst = 0.0; /* distance outside the band */
    for (int p = 0; f->n >= 1 && p <= f->n; p++) {
        fn_piece pc;
        get_piece(f, p, &pc);
        double u = pc.t_lo > t0 ? pc.t_lo : t0;
        double v = pc.t_hi < t1 ? pc.t_hi : t1;
        if (!(v >= u))
            continue;
        double cand[4];
        int nc = 0;
        cand[nc++] = u - pc.origin;
        cand[nc++] = v - pc.origin;
        double crit[2];
        int k = critical_points(pc.a, u - pc.origin, v - pc.origin, crit);
        for (int i = 0; i < k; i++)
            cand[nc++] = crit[i];
        for (int i = 0; i < nc; i++) {
            double y = poly(pc.a, cand[i]);
            double out = y < lo ? lo - y : y > hi ? y - hi : 0.0;
            if (out > worst) {
                worst = out;
                found = 1;
                if (where_x) *where_x = cand[i] + pc.origin;
                if (extreme_y) *extreme_y = y;
            }
        }
    }
    return found;
}
