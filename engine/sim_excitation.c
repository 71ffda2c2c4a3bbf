/* sim_excitation.c - where the excitations make the solver stop (SPEC 3).
 *
 * A breakpoint is where the excitation as simulated (clamped to [0, 1]) is
 * not smooth: a point where a step jumps, a linear piece changes slope or a
 * spline changes its cubic (or starts or stops holding its end value), and
 * a time where a linear piece or a spline crosses 0 or 1 (the clamp kinks
 * there). The solver stops and restarts exactly there. A point that changes
 * nothing the solver could see (a step to the same clamped value, a linear
 * point between pieces of equal slope) costs no stop. The two muscles' breakpoints are merged once per run
 * (each list is sorted already) and each stop interval finds its points
 * through a cursor that only moves forward, so a run costs time linear in
 * the number of points (issue 17: two 1000-point entries cost 200 times a
 * 2-point match, every breakpoint rescanning every point). */
#include "sim_internal.h"

#include <math.h>
#include <stdlib.h>

static const tow_function *excitation_of(const tow_muscle *m)
{
    return m && m->has_excitation ? &m->excitation : NULL;
}

static double clamp01(double u) { return u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u; }

/* Slope of the linear piece k (between points k and k + 1) as simulated:
 * 0 where clamping holds the whole piece at 0 or 1. */
static double linear_slope(const tow_function *f, int k)
{
    double a = f->y[k], b = f->y[k + 1];
    if ((a <= 0.0 && b <= 0.0) || (a >= 1.0 && b >= 1.0))
        return 0.0;
    return f->b[k];
}

/* Is point k of excitation f a breakpoint (see the top of this file)? */
static int is_breakpoint(const tow_function *f, int k)
{
    int n = f->n;
    if (n < 2)
        return 0; /* one point: a constant */
    switch (f->kind) {
    case TOW_FN_STEP:
        /* before the first point its value holds: no jump there */
        return k > 0 && clamp01(f->y[k]) != clamp01(f->y[k - 1]);
    case TOW_FN_LINEAR:
        if (k == 0)
            return linear_slope(f, 0) != 0.0;
        if (k == n - 1)
            return linear_slope(f, n - 2) != 0.0;
        return linear_slope(f, k - 1) != linear_slope(f, k);
    case TOW_FN_NATURAL_CUBIC:
        /* Every knot: the ends are kinks, and inside, the third derivative
         * jumps (or, for knots closer than SIMM's guard of 1e-5, the pieces
         * do not even meet). Stepping across the knots of a 607-point
         * spline took a third more steps and had 60 times the error of
         * stopping at each (issue 17's adversarial search). */
        return 1;
    }
    return 1;
}

/* Muscle i's breakpoint times, in order: its breakpoint points and the
 * clamp crossings inside each segment (a linear piece or a spline crossing
 * 0 or 1 kinks there; a wild spline between close knots crosses so steeply
 * that the clamped excitation all but jumps: issue 17's adversarial search
 * found 8.5e-5 m of error at the default tolerance from such crossings
 * stepped across). Returns the count, -1 when out of memory. */
static int side_breakpoints(const tow_function *f, sim_breaks *b, int i)
{
    int n = f ? f->n : 0, need = (TOW_FN_SEGMENT_CROSSINGS_MAX + 1) * n + 1;
    if (need > b->side_capacity[i]) {
        double *grown = realloc(b->side_s[i], (size_t)need * sizeof *grown);
        if (!grown)
            return -1;
        b->side_s[i] = grown;
        b->side_capacity[i] = need;
    }
    double *out = b->side_s[i];
    int m = 0;
    for (int k = 0; k < n; k++) {
        if (is_breakpoint(f, k))
            out[m++] = f->x[k];
        if (k + 1 < n)
            m += tow_function_segment_crossings(f, k, 0.0, 1.0, out + m);
    }
    return m;
}

int sim_breakpoints(const tow_muscle *m[2], double T, sim_breaks *b)
{
    int n[2];
    for (int i = 0; i < 2; i++)
        if ((n[i] = side_breakpoints(excitation_of(m[i]), b, i)) < 0)
            return -1;
    int need = n[0] + n[1] + 1;
    if (need > b->merged_capacity) {
        double *grown = realloc(b->merged_s, (size_t)need * sizeof *grown);
        if (!grown)
            return -1;
        b->merged_s = grown;
        b->merged_capacity = need;
    }
    const double *s0 = b->side_s[0], *s1 = b->side_s[1];
    double *out = b->merged_s;
    int u = 0;
    for (int i0 = 0, i1 = 0; i0 < n[0] || i1 < n[1];) {
        double t = i1 >= n[1] || (i0 < n[0] && s0[i0] <= s1[i1]) ? s0[i0++] : s1[i1++];
        /* Breakpoints closer than TOW_MIN_INTERVAL_S merge: the solver cannot
         * step across a vanishing interval, and a value held that briefly
         * moves nothing measurably. The start 0 and the end T stand alone for
         * the same reason (a spline starting at 0 crosses it at t = 5e-324). */
        if (t > TOW_MIN_INTERVAL_S && t < T - TOW_MIN_INTERVAL_S &&
            (u == 0 || t > out[u - 1] + TOW_MIN_INTERVAL_S))
            out[u++] = t;
    }
    out[u++] = T;
    return u;
}

/* Excitation points closer than TOW_MIN_INTERVAL_S to a breakpoint were
 * merged into it (sim_breakpoints); a jump 1e-10 s after the interval's
 * start or before the match's end would sit inside every step there, and no
 * step size passes the error test across it. So the excitation is read at
 * times clamped to [from, to]: from = the last point merged into the start,
 * to = the first point dropped before the end. That moves a jump by less
 * than 1e-10 s; without such points the window is the interval itself. A
 * step excitation (or none) is then constant on (from, to], and the
 * right-hand side takes that value without a lookup. */
void sim_begin_interval(sim_data *d, double t_start, double t_stop)
{
    for (int i = 0; i < 2; i++) {
        const tow_muscle *m = d->muscle[i];
        const tow_function *f = excitation_of(m);
        int n = f ? f->n : 0, k = d->next_point[i];
        double from = t_start, to = t_stop;
        while (k < n && f->x[k] <= t_start) /* behind us */
            k++;
        for (; k < n && f->x[k] <= t_start + TOW_MIN_INTERVAL_S && f->x[k] < t_stop; k++)
            if (is_breakpoint(f, k))
                from = f->x[k]; /* merged into the start */
        d->next_point[i] = k;
        int held = m && (!f || f->kind == TOW_FN_STEP);
        for (int j = k; j < n && f->x[j] < t_stop; j++) {
            if (!is_breakpoint(f, j))
                continue; /* the excitation is smooth (a step: constant) across it */
            if (f->x[j] >= t_stop - TOW_MIN_INTERVAL_S) {
                to = f->x[j]; /* dropped before the end */
                break;
            }
            held = 0; /* not expected: every breakpoint is a stop or merged */
        }
        d->excitation_from_s[i] = from;
        d->excitation_to_s[i] = to;
        d->excitation_held[i] = held;
        /* Inside one segment the right-hand side evaluates the piece itself
         * (the same arithmetic as the lookup, without its search). */
        d->excitation_has_piece[i] =
            f && !held && tow_function_piece_on(f, from, to, &d->excitation_piece[i]);
        d->excitation_inside[i] =
            m ? tow_muscle_excitation_from(m, to, 1, &d->cursor[i].excitation) : 0.0;
    }
}

/* Where a linear excitation piece meets the activation (u = a) inside a
 * stop interval, the activation's rate changes branch (tau_act on one
 * side, tau_deact on the other: tow_activation_dot): a' stays continuous
 * but a'' jumps, and a step straddling that kink fails the error test
 * again and again (issue 27: a quarter of the 1000-point toggle's step
 * attempts). On a linear piece u - a crosses zero at most once, toward u's
 * slope s (where u - a = 0, (u - a)' = s), and where it does follows from
 * (t, y) in closed form (tow_activation_meets_ramp); stopping there (no
 * restart: nothing the solver sees jumps) leaves every step smooth. The
 * one branch without a closed form (model 4 rising) gets no stop: its
 * steps straddle the kink as before. */
double sim_next_kink(sim_data *d, double t, const double *y, double t_stop, const int done[2],
                     int *which)
{
    double best = t_stop;
    *which = -1;
    for (int i = 0; i < 2; i++) {
        const tow_muscle *m = d->muscle[i];
        if (!m || done[i] || !d->excitation_has_piece[i] ||
            d->excitation_piece[i].kind != TOW_FN_LINEAR)
            continue;
        double s = d->excitation_piece[i].b0; /* du/dt on this piece, 1/s */
        double tau = tow_activation_meets_ramp(m, sim_excitation_seen(d, i, t), s, y[IA(i)]);
        if (!isfinite(tau))
            continue; /* moving apart, or (model 4 rising) no closed form: no stop */
        double tk = t + tau;
        if (tk > t + TOW_MIN_INTERVAL_S && tk < best - TOW_MIN_INTERVAL_S) {
            best = tk;
            *which = i;
        }
    }
    return best;
}
