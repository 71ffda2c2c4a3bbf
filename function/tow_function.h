/* tow_function.h - one-variable functions given by points: the muscle curves
 * and the excitations.
 *
 * SIMM stores both as point lists interpolated one of three ways. Natural
 * cubic is the Forsythe-Malcolm-Moler spline (FMM 1977, routines SPLINE and
 * SEVAL) exactly as SIMM and OpenSim's NaturalCubicSpline compute it: end
 * conditions matching third derivatives of the cubics through the first and
 * last four points, knot spacings guarded by max(1e-5, dx). Outside the data
 * a curve is extended with its end slope; an excitation holds its end values
 * (SPEC sections 2 and 3). */
#ifndef TOW_FUNCTION_H
#define TOW_FUNCTION_H

typedef enum {
    TOW_FN_NATURAL_CUBIC = 0,   /* FMM spline ("spline_fit", "natural_cubic") */
    TOW_FN_LINEAR        = 1,   /* straight lines between points */
    TOW_FN_STEP          = 2    /* value of the last point whose x <= t */
} tow_fn_kind;

typedef enum {
    TOW_EXTEND_SLOPE = 0,       /* outside the points: continue with the end slope (curves) */
    TOW_EXTEND_HOLD  = 1        /* outside the points: hold the end values (excitations) */
} tow_fn_extend;

typedef struct {
    tow_fn_kind kind;           /* interpolation between points */
    tow_fn_extend extend;       /* behaviour outside [x[0], x[n-1]] */
    int n;                      /* number of points (>= 1) */
    double *x;                  /* abscissae, non-decreasing (owned) */
    double *y;                  /* ordinates (owned) */
    double *b, *c, *d;          /* per-segment coefficients: y + b dx + c dx^2 + d dx^3
                                   (owned; for linear and step b is the slope, c = d = 0) */
} tow_function;

/* Build a function from n points (copied). Returns 0, or -1 when n < 1 or
 * memory runs out. The x values must be non-decreasing (the reader checks
 * and reports; this routine does not reorder). */
int tow_function_init(tow_function *f, tow_fn_kind kind, tow_fn_extend extend,
                      const double *x, const double *y, int n);

/* Can n points be interpolated at all: finite numbers, x non-decreasing,
 * spans that do not overflow, and (for a spline) finite coefficients (FMM's
 * end conditions multiply spacings: points 1e300 apart overflow)? 1, or 0
 * with the reason in why.
 * The model builder refuses what this refuses, and the rules check calls
 * the same function, so the two cannot disagree. */
int tow_function_points_usable(tow_fn_kind kind, const double *x, const double *y, int n,
                               char *why, unsigned long why_size);

/* Deep copy; returns 0 or -1 (out of memory). */
int tow_function_copy(tow_function *dst, const tow_function *src);

void tow_function_free(tow_function *f);

/* Value at x. */
double tow_function_eval(const tow_function *f, double x);

/* Value at x, the search for x's segment starting from *segment, which is
 * updated. The right-hand side evaluates each curve many times at nearby
 * abscissae; a segment remembered between calls (in the caller's mutable
 * data, never in the shared function) saves the binary search. Returns the
 * same value as tow_function_eval whatever *segment holds. */
double tow_function_eval_from(const tow_function *f, double x, int *segment);

/* Left limit at x: the value just before x, from the piece that ends at x.
 * The same as the value except exactly at a point: a step function's value
 * before the jump, a spline's or linear function's left piece at its end
 * (which differs from the value by rounding, or by a jump where points are
 * closer than the 1e-5 guard). *segment as for tow_function_eval_from. */
double tow_function_left_limit_from(const tow_function *f, double x, int *segment);

/* One piece of a function, handed to a caller that evaluates it many times
 * on an interval inside one segment (the simulator, once per stop
 * interval): the same coefficients and the same arithmetic as
 * tow_function_left_limit_from there, so the same bits, without the search
 * for the segment or the tests for the ends. */
typedef struct {
    tow_fn_kind kind;           /* the function's interpolation */
    int split;                  /* 1: a spline piece evaluated from its right
                                   point where dx + dx > h (FMM's SEVAL, SPEC 2) */
    double x0_s;                /* the segment's left point x[k] (abscissa unit) */
    double y0, b0, c0;          /* y, b, c at x[k] (ordinate unit, per abscissa^1, ^2) */
    double d;                   /* the segment's cubic coefficient d[k] (per abscissa^3) */
    double h;                   /* x[k+1] - x[k] (abscissa unit) */
    double x1_s;                /* the right point x[k+1] (abscissa unit) */
    double y1, b1, c1;          /* y, b, c at x[k+1], for the split half */
} tow_fn_piece;

/* The piece giving the left limit at every x in (x_from, x_to]: 1 when that
 * interval (x_from < x_to) lies in one segment [x[k], x[k+1]] of f's points
 * (n >= 2), the piece written to *out; 0 otherwise (out untouched), when the
 * caller must use tow_function_left_limit_from. */
int tow_function_piece_on(const tow_function *f, double x_from, double x_to, tow_fn_piece *out);

/* Value of piece p at x in its interval (x_from, x_to]: bit for bit
 * tow_function_left_limit_from(f, x, ...) there. Inline: the right-hand
 * side's hot path. */
static inline double tow_fn_piece_value(const tow_fn_piece *p, double x)
{
    double dx = x - p->x0_s;
    switch (p->kind) {
    case TOW_FN_NATURAL_CUBIC:
        if (p->split && dx + dx > p->h) {
            double r = x - p->x1_s;
            return p->y1 + r * (p->b1 + r * (p->c1 + r * p->d));
        }
        return p->y0 + dx * (p->b0 + dx * (p->c0 + dx * p->d));
    case TOW_FN_LINEAR: return p->y0 + dx * p->b0;
    default: return p->y0;
    }
}

/* First derivative at x (0 on held ends and on step functions). */
double tow_function_slope(const tow_function *f, double x);

/* Integral over [t0, t1] of the function clamped to [lo, hi], computed
 * exactly piece by piece (crossings of lo and hi located to machine
 * precision), so the rules check and the simulator agree to 1e-12. */
double tow_function_integral_clamped(const tow_function *f, double t0, double t1,
                                     double lo, double hi);

/* The abscissae strictly inside segment k (between points k and k + 1,
 * 0 <= k < n - 1) where the function crosses lo or hi: the kinks of the
 * function clamped to [lo, hi] away from its points. Located as the clamped
 * integral locates them (monotone runs of each piece, bisection in t to
 * adjacent doubles), in increasing order into out; returns their count. */
#define TOW_FN_SEGMENT_CROSSINGS_MAX 12 /* two pieces, three runs, two levels */
int tow_function_segment_crossings(const tow_function *f, int k, double lo, double hi,
                                   double out[TOW_FN_SEGMENT_CROSSINGS_MAX]);

/* Where the function leaves [lo, hi] on (t0, t1): writes the abscissa of the
 * most extreme value outside the band to *where_x and that value to
 * *extreme_y, returns 1; returns 0 when it stays inside. */
int tow_function_find_excursion(const tow_function *f, double t0, double t1,
                                double lo, double hi, double *where_x,
                                double *extreme_y);

#endif
