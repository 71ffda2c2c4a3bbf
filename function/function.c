/* function.c - curves and excitations given by points (see tow_function.h).
 *
 * Natural cubic: the Forsythe-Malcolm-Moler SPLINE routine as SIMM and
 * OpenSim's NaturalCubicSpline write it, with every knot spacing guarded by
 * max(1e-5, dx) so coincident points do not divide by zero. Each piece is a
 * polynomial in s = t - x[k], which is also what lets the clamped integral be
 * computed exactly (section "clamped integral" below). */
#include "tow_function.h"

#include <math.h>
#include <stdio.h>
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

/* The slope at knot i from the segment on its left, FMM's formula for the
 * last knot applied to any (c holds 3 sigma here): used where that segment
 * is the shorter neighbour, whose rounding error is the smaller. */
static void hold_slopes(int n, const double *x, const double *y, double *b, const double *c)
{
    for (int i = 1; i + 1 < n; i++) {
        double hl = x[i] - x[i - 1], hr = x[i + 1] - x[i];
        if (hl < hr && hl > TOW_SPLINE_MIN_DX && hr > TOW_SPLINE_MIN_DX)
            b[i] = (y[i] - y[i - 1]) / hl + hl * (2.0 * c[i] + c[i - 1]) / 3.0;
    }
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
        if (extend == TOW_EXTEND_HOLD && n >= 3)
            hold_slopes(n, x, y, f->b, f->c);
    } else if (n >= 2 && kind == TOW_FN_LINEAR) {
        for (int i = 0; i + 1 < n; i++)
            f->b[i] = (y[i + 1] - y[i]) / guard_dx(x[i + 1] - x[i]);
        f->b[n - 1] = f->b[n - 2];
    }
    return 0;
}

int tow_function_points_usable(tow_fn_kind kind, const double *x, const double *y, int n,
                               char *why, unsigned long why_size)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i]) || !isfinite(y[i])) {
            snprintf(why, why_size, "point %d (%g, %g) is not a pair of finite numbers", i + 1,
                     x[i], y[i]);
            return 0;
        }
    for (int i = 1; i < n; i++)
        if (x[i] < x[i - 1]) {
            snprintf(why, why_size, "points %d and %d are not in increasing x order (%.17g, "
                     "%.17g)", i, i + 1, x[i - 1], x[i]);
            return 0;
        }
    if (n > 0 && (!isfinite(x[n - 1] - x[0]) || !isfinite(y[n - 1] - y[0]))) {
        snprintf(why, why_size, "the points span too wide a range to interpolate (from %g to "
                 "%g); keep them within about 1e300 of each other", x[0], x[n - 1]);
        return 0;
    }
    if (kind == TOW_FN_STEP || n < 3)
        return 1;
    tow_function f;
    if (tow_function_init(&f, kind, TOW_EXTEND_HOLD, x, y, n) != 0) {
        snprintf(why, why_size, "out of memory");
        return 0;
    }
    int finite = 1;
    for (int i = 0; i < n && finite; i++)
        finite = isfinite(f.b[i]) && isfinite(f.c[i]) && isfinite(f.d[i]);
    tow_function_free(&f);
    if (!finite)
        snprintf(why, why_size, "the spline through these points cannot be computed (its "
                 "coefficients overflow: the points span %g to %g); keep them closer together",
                 x[0], x[n - 1]);
    return finite;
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
 * a3 s^3, s = t - origin, valid on [lo, hi): the left extension, one or two
 * pieces per segment, the right extension. Evaluation, the integral and the
 * excursion search all walk these pieces, so they agree by construction.
 *
 * Why two pieces: an excitation's points may lie anywhere in time, and a
 * spline segment from a point far before the match (t = -1e6 s) to one inside
 * it, evaluated from its left knot, adds terms of size |b| s, |c| s^2 ... that
 * cancel to a value near 1: every digit of that cancellation is lost, and so
 * is the excitation the muscle sees. So each half of a spline excitation's
 * segment is evaluated from its nearer knot: the right half from x[k+1]
 * with that knot's coefficients (value y[k+1], slope b[k+1], half curvature
 * c[k+1], the segment's own third-derivative term d[k]: the same cubic in
 * exact arithmetic, as the spline is twice continuously differentiable).
 * And each knot's slope comes from its shorter neighbouring segment
 * (hold_slopes): FMM computes b[i] from segment i, whose rounding error
 * grows with that segment's length, so a knot between a short segment and
 * one 1e80 s long would get a slope that is pure rounding. A segment whose
 * spacing was guarded (closer than TOW_SPLINE_MIN_DX) keeps its left form:
 * its two forms are not the same cubic. Curves (extended by slope) keep
 * SIMM's SEVAL form and FMM's slopes exactly. */
typedef struct {
    double t_lo, t_hi;  /* validity interval (may be infinite at the ends) */
    double origin;      /* s = t - origin */
    double a[4];        /* polynomial coefficients in s */
} fn_piece;

/* Is segment k of f evaluated from its right knot when dx = t - x[k]? (A
 * spline excitation's half segment, from its nearer knot.) */
static int from_right(const tow_function *f, int k, double dx)
{
    if (f->kind != TOW_FN_NATURAL_CUBIC || f->extend != TOW_EXTEND_HOLD)
        return 0;
    double h = f->x[k + 1] - f->x[k];
    return h > TOW_SPLINE_MIN_DX && dx + dx > h;
}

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

/* Pieces are numbered 0 = left extension, 1 + 2k + half for segment k
 * (half 0 from its left knot, half 1 from its right knot, empty when the
 * segment is not split), 2n - 1 = right extension: 2n in all. Returns 0 when
 * piece p is empty. */
static int piece_count(const tow_function *f) { return 2 * f->n; }

static int get_piece(const tow_function *f, int p, fn_piece *out)
{
    int n = f->n;
    memset(out, 0, sizeof *out);
    if (p == 0) {
        out->t_lo = -INFINITY; out->t_hi = f->x[0]; out->origin = f->x[0];
        out->a[0] = f->y[0];
        if (f->extend == TOW_EXTEND_SLOPE && f->kind != TOW_FN_STEP && n >= 2)
            out->a[1] = f->b[0];
        return 1;
    }
    if (p >= 2 * n - 1) {
        out->t_lo = f->x[n - 1]; out->t_hi = INFINITY; out->origin = f->x[n - 1];
        out->a[0] = f->y[n - 1];
        if (f->extend == TOW_EXTEND_SLOPE && f->kind != TOW_FN_STEP && n >= 2)
            out->a[1] = f->b[n - 1];
        return 1;
    }
    int k = (p - 1) / 2, half = (p - 1) % 2;
    double h = f->x[k + 1] - f->x[k];
    int split = from_right(f, k, h);    /* dx = h: split iff the segment is split at all */
    /* The split point: the first t with dx + dx > h, as from_right decides
     * (dx = t - x[k] in floating point, so it is found, not computed: a
     * bisection between a t it rejects and one it accepts). */
    double mid = f->x[k + 1];
    if (split) {
        double lo = f->x[k];                    /* from_right rejects it (dx = 0) */
        for (int it = 0; it < 2100; it++) {     /* enough halvings for any two doubles */
            double m = lo + 0.5 * (mid - lo);
            if (m <= lo || m >= mid)
                break;
            if (from_right(f, k, m - f->x[k]))
                mid = m;
            else
                lo = m;
        }
    }
    if (half == 1 && !split)
        return 0;
    out->t_lo = half ? mid : f->x[k];
    out->t_hi = split && !half ? mid : f->x[k + 1];
    out->origin = half ? f->x[k + 1] : f->x[k];
    int j = half ? k + 1 : k;
    out->a[0] = f->y[j];
    if (f->kind == TOW_FN_NATURAL_CUBIC) {
        out->a[1] = f->b[j]; out->a[2] = f->c[j]; out->a[3] = f->d[k];
    } else if (f->kind == TOW_FN_LINEAR) {
        out->a[1] = f->b[k];
    }
    return out->t_hi > out->t_lo;
}

static double poly(const double a[4], double s) { return a[0] + s * (a[1] + s * (a[2] + s * a[3])); }
static double poly_slope(const double a[4], double s) { return a[1] + s * (2.0 * a[2] + 3.0 * s * a[3]); }

/* Piece containing t: the last point at or before t starts its segment; at
 * or past the last point, the right extension. */
static int piece_of(const tow_function *f, double t)
{
    int k = last_at_or_before(f, t);
    if (k < 0)
        return 0;
    if (k >= f->n - 1)
        return 2 * f->n - 1;
    return 1 + 2 * k + from_right(f, k, t - f->x[k]);
}

/* The hot path of the right-hand side. Inside the points: the segment's
 * polynomial; outside: the end value, plus the end slope for a curve that
 * extends with its slope (get_piece's extension pieces, written out). */
static inline double segment_value(const tow_function *f, int k, double t)
{
    double dx = t - f->x[k];
    switch (f->kind) {
    case TOW_FN_NATURAL_CUBIC:
        if (from_right(f, k, dx)) {
            double r = t - f->x[k + 1];
            return f->y[k + 1] + r * (f->b[k + 1] + r * (f->c[k + 1] + r * f->d[k]));
        }
        return f->y[k] + dx * (f->b[k] + dx * (f->c[k] + dx * f->d[k]));
    case TOW_FN_LINEAR: return f->y[k] + dx * f->b[k];
    default: return f->y[k];
    }
}

static double eval_from(const tow_function *f, double t, int *segment, int left_limit)
{
    int n = f->n;
    /* The remembered segment first: when it holds t, t is inside the
     * points (x[0] <= x[k], x[k+1] <= x[n-1]) and find_segment would
     * return it, so the ends need no test. */
    if (segment) {
        int k = *segment;
        if (k >= 0 && k < n - 1 && before(f, k, t, left_limit) && !before(f, k + 1, t, left_limit))
            return segment_value(f, k, t);
    }
    if (n < 1)
        return 0.0;
    int inside = left_limit ? t > f->x[0] && t <= f->x[n - 1] : t >= f->x[0] && t < f->x[n - 1];
    if (n >= 2 && inside)
        return segment_value(f, find_segment(f, t, segment, left_limit), t);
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

int tow_function_piece_on(const tow_function *f, double x_from, double x_to, tow_fn_piece *out)
{
    int n = f->n;
    if (n < 2 || !(x_from < x_to) || !(x_from >= f->x[0]) || !(x_to <= f->x[n - 1]))
        return 0;
    int k = last_before(f, x_to, 1); /* x[k] < x_to <= x[k+1]: the left limit's segment */
    if (k < 0 || k >= n - 1 || !(f->x[k] <= x_from))
        return 0;
    /* eval_from's tests, decided once: every x in (x_from, x_to] is inside
     * the points and in segment k, so only from_right remains, and it is
     * the same comparison on the same h. */
    double h = f->x[k + 1] - f->x[k];
    tow_fn_piece p = {
        .kind = f->kind,
        .split = f->kind == TOW_FN_NATURAL_CUBIC && f->extend == TOW_EXTEND_HOLD &&
                 h > TOW_SPLINE_MIN_DX,
        .x0_s = f->x[k], .y0 = f->y[k], .b0 = f->b[k], .c0 = f->c[k], .d = f->d[k],
        .h = h,
        .x1_s = f->x[k + 1], .y1 = f->y[k + 1], .b1 = f->b[k + 1], .c1 = f->c[k + 1],
    };
    *out = p;
    return 1;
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
 * Exact piece by piece, in time t rather than in s = t - origin: a piece
 * whose origin is far from the match (a point at t = -1e17 s) would lose
 * every digit of t - origin, so lengths are always differences of times
 * inside [t0, t1]. On each piece the cubic is split at its critical points
 * into monotone runs; in each run the crossings of lo and hi are found by
 * bisection (in t, to adjacent doubles) on the value the simulator computes;
 * between crossings the clamped function is a constant, or the cubic itself,
 * integrated by three-point Gauss-Legendre, which is exact for cubics and,
 * unlike differences of an antiderivative, never cancels. */

static double piece_value(const fn_piece *pc, double t) { return poly(pc->a, t - pc->origin); }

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

/* A t in [t0, t1] where the piece's value crosses level (it is on one side
 * at t0 and on the other at t1). */
static double bisect_level(const fn_piece *pc, double level, double t0, double t1)
{
    int below0 = piece_value(pc, t0) < level;
    /* A straight piece (a[2] = a[3] = 0, a[1] != 0) evaluates to a[0] + s a[1]
     * exactly, monotone in t in floating point (every operation is rounded
     * monotonically), so "below the level" flips at one pair of adjacent
     * doubles, which any search that keeps t0 on one side and t1 on the
     * other ends at. Start near the line's exact crossing and widen by
     * doubling steps until the flip is bracketed: the halvings below then
     * take a few steps instead of sixty, and end at the same pair. Infinite
     * or huge ends keep the plain halvings (their midpoints overflow). */
    if (pc->a[2] == 0.0 && pc->a[3] == 0.0 && pc->a[1] != 0.0 && fabs(t0) < 1e300 &&
        fabs(t1) < 1e300) {
        double g = pc->origin + (level - pc->a[0]) / pc->a[1];
        if (!(g > t0)) /* rounding put it at or past an end: start beside that end */
            g = nextafter(t0, t1);
        if (!(g < t1))
            g = nextafter(t1, t0);
        if (g > t0 && g < t1) {
            double step = fabs(g) * 0x1p-50 + 0x1p-1000;
            if ((piece_value(pc, g) < level) == below0) { /* the flip is above g */
                t0 = g;
                for (double up = g + step; up < t1; step += step, up = t0 + step) {
                    if ((piece_value(pc, up) < level) != below0) {
                        t1 = up;
                        break;
                    }
                    t0 = up;
                }
            } else { /* at or below g */
                t1 = g;
                for (double dn = g - step; dn > t0; step += step, dn = t1 - step) {
                    if ((piece_value(pc, dn) < level) == below0) {
                        t0 = dn;
                        break;
                    }
                    t1 = dn;
                }
            }
        }
    }
    for (int it = 0; it < 2100; it++) {     /* enough halvings for any two doubles */
        double mid = 0.5 * (t0 + t1);
        if (mid <= t0 || mid >= t1)
            break;
        if ((piece_value(pc, mid) < level) == below0)
            t0 = mid;
        else
            t1 = mid;
    }
    return t1;
}

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* Three-point Gauss-Legendre on [u, v]: exact for polynomials of degree 5. */
static double gauss3(const fn_piece *pc, double u, double v)
{
    static const double node = 0.7745966692414833770359;  /* sqrt(3/5) */
    double mid = 0.5 * (u + v), half = 0.5 * (v - u);
    return half * ((5.0 / 9.0) * piece_value(pc, mid - half * node) +
                   (8.0 / 9.0) * piece_value(pc, mid) +
                   (5.0 / 9.0) * piece_value(pc, mid + half * node));
}

/* Integral of clamp(piece, lo, hi) over [u, v] (finite, u < v). */
static double clamped_piece_integral(const fn_piece *pc, double u, double v, double lo,
                                     double hi)
{
    if (pc->a[1] == 0.0 && pc->a[2] == 0.0 && pc->a[3] == 0.0) {  /* a constant */
        double y = pc->a[0];
        return (y < lo ? lo : y > hi ? hi : y) * (v - u);
    }
    double run[4];
    int nrun = 0;
    run[nrun++] = u;
    double crit[2];
    int ncrit = critical_points(pc->a, u - pc->origin, v - pc->origin, crit);
    for (int i = 0; i < ncrit; i++) {
        double t = pc->origin + crit[i];
        if (t > run[nrun - 1] && t < v)
            run[nrun++] = t;
    }
    run[nrun++] = v;
    double cuts[16];
    int nc = 0;
    cuts[nc++] = u;
    for (int r = 0; r + 1 < nrun; r++) {
        double levels[2] = {lo, hi};
        for (int l = 0; l < 2; l++) {
            int a = piece_value(pc, run[r]) < levels[l], b = piece_value(pc, run[r + 1]) < levels[l];
            if (a != b)
                cuts[nc++] = bisect_level(pc, levels[l], run[r], run[r + 1]);
        }
        cuts[nc++] = run[r + 1];
    }
    qsort(cuts, (size_t)nc, sizeof cuts[0], cmp_double);
    double sum = 0.0;
    for (int i = 0; i + 1 < nc; i++) {
        double a = cuts[i], b = cuts[i + 1];
        if (!(b > a))
            continue;
        double mid = piece_value(pc, 0.5 * (a + b));
        if (mid <= lo)
            sum += lo * (b - a);
        else if (mid >= hi)
            sum += hi * (b - a);
        else
            sum += gauss3(pc, a, b);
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
    for (int p = 0; p < piece_count(f); p++) {
        fn_piece pc;
        if (!get_piece(f, p, &pc))
            continue;
        double u = pc.t_lo > t0 ? pc.t_lo : t0;
        double v = pc.t_hi < t1 ? pc.t_hi : t1;
        if (v > u)
            sum += clamped_piece_integral(&pc, u, v, lo, hi);
    }
    return sum;
}

int tow_function_segment_crossings(const tow_function *f, int k, double lo, double hi,
                                   double out[TOW_FN_SEGMENT_CROSSINGS_MAX])
{
    if (k < 0 || k >= f->n - 1 || f->kind == TOW_FN_STEP)
        return 0; /* a step function is constant on its segments */
    int nc = 0;
    for (int half = 0; half < 2; half++) { /* the segment's one or two pieces, in order */
        fn_piece pc;
        if (!get_piece(f, 1 + 2 * k + half, &pc))
            continue;
        double run[4];
        int nrun = 0;
        run[nrun++] = pc.t_lo;
        double crit[2];
        int ncrit = critical_points(pc.a, pc.t_lo - pc.origin, pc.t_hi - pc.origin, crit);
        for (int i = 0; i < ncrit; i++) {
            double t = pc.origin + crit[i];
            if (t > run[nrun - 1] && t < pc.t_hi)
                run[nrun++] = t;
        }
        run[nrun++] = pc.t_hi;
        for (int r = 0; r + 1 < nrun; r++) {
            double found[2];
            int nf = 0;
            const double levels[2] = {lo, hi};
            for (int l = 0; l < 2; l++) {
                int a = piece_value(&pc, run[r]) < levels[l];
                int b = piece_value(&pc, run[r + 1]) < levels[l];
                if (a != b)
                    found[nf++] = bisect_level(&pc, levels[l], run[r], run[r + 1]);
            }
            if (nf == 2 && found[1] < found[0]) {
                double t = found[0]; found[0] = found[1]; found[1] = t;
            }
            for (int i = 0; i < nf; i++)
                if (found[i] > f->x[k] && found[i] < f->x[k + 1] &&
                    (nc == 0 || found[i] > out[nc - 1]) && nc < TOW_FN_SEGMENT_CROSSINGS_MAX)
                    out[nc++] = found[i];
        }
    }
    return nc;
}

int tow_function_find_excursion(const tow_function *f, double t0, double t1,
                                double lo, double hi, double *where_x, double *extreme_y)
{
    int found = 0;
    double worst = 0.0; /* distance outside the band */
    for (int p = 0; f->n >= 1 && p < piece_count(f); p++) {
        fn_piece pc;
        if (!get_piece(f, p, &pc))
            continue;
        double u = pc.t_lo > t0 ? pc.t_lo : t0;
        double v = pc.t_hi < t1 ? pc.t_hi : t1;
        if (!(v >= u))
            continue;
        double cand[4];
        int nc = 0;
        cand[nc++] = u;
        cand[nc++] = v;
        double crit[2];
        int k = critical_points(pc.a, u - pc.origin, v - pc.origin, crit);
        for (int i = 0; i < k; i++) {
            double t = pc.origin + crit[i];
            cand[nc++] = t < u ? u : t > v ? v : t;
        }
        for (int i = 0; i < nc; i++) {
            double y = piece_value(&pc, cand[i]);
            double out = y < lo ? lo - y : y > hi ? y - hi : 0.0;
            if (out > worst) {
                worst = out;
                found = 1;
                if (where_x) *where_x = cand[i];
                if (extreme_y) *extreme_y = y;
            }
        }
    }
    return found;
}
