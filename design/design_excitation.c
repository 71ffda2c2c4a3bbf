/* design_excitation.c - the excitation families (tow_design.h): variables ->
 * step points, and a model's excitation -> variables.
 *
 * Why a pulse train is the default family: the rules limit the integral of
 * the excitation, not activation, and activation rises with tau_act (10 ms)
 * but falls with tau_deact (up to 50 ms). A train that switches fully on for
 * a duty d of every period holds the mean activation near
 *   (d / tau_act) / (d / tau_act + (1 - d) / tau_deact)
 * (0.83 for d = 0.5, 10 ms and 50 ms) while its excitation integral is d: a
 * constant excitation of 0.5 only reaches 0.5. Issue 13 measured it: strong
 * designs switch on and off quickly for the whole match. The duty envelope
 * (M knots, linear between them) lets the search shape when the excitation
 * is spent (front- or back-loaded, a late burst) with few variables, which
 * free switching times (the pulses family) cannot do at this rate.
 *
 * Every family writes a step function: its integral and breakpoints are
 * exact, and the checker and the engine read it the same way. Points closer
 * than TOW_DESIGN_MIN_STEP_S merge (the checker refuses equal times), and
 * never more than the space's points_max are written. */
#include "tow_design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TRAIN_START_PERIOD_S 0.02   /* period of a train start made from a model's excitation */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Append a step point; one closer than TOW_DESIGN_MIN_STEP_S to the last
 * overwrites it (the short glitch between them disappears), and a point that
 * does not change the value is not written. Returns 0, or -1 when the
 * points allowed are used up (the point is then not written). */
static int push_point(const tow_design_space *s, tow_design_point *p, double t, double u)
{
    int n = p->point_count;
    if (t - p->point_t_s[n - 1] < TOW_DESIGN_MIN_STEP_S) {
        p->point_u[n - 1] = u;
        if (n >= 2 && p->point_u[n - 2] == u)
            p->point_count--;
        return 0;
    }
    if (u == p->point_u[n - 1])
        return 0;
    if (n >= s->points_max)
        return -1;
    p->point_t_s[n] = t;
    p->point_u[n] = u;
    p->point_count++;
    return 0;
}

/* Duty at time t: linear between M knots spread evenly over the match
 * (knot j at j T / (M - 1)); one knot is a constant duty. */
static double duty_at(const tow_design_space *s, const double *duty, double t)
{
    int M = s->shape_count;
    if (M == 1)
        return duty[0];
    double x = t / s->duration_s * (M - 1);
    if (x <= 0)
        return duty[0];
    if (x >= M - 1)
        return duty[M - 1];
    int j = (int)x;
    double f = x - j;
    return duty[j] + f * (duty[j + 1] - duty[j]);
}

/* Pulse k of the train starts at (phase + k) period, k from -1 so that a
 * pulse cut by t = 0 is kept; it lasts duty(start) periods. */
static void train_points(const tow_design_space *s, const double *v, tow_design_point *p)
{
    const double *x = &v[TOW_DV_ARCH_COUNT];
    double period = x[0], phase = x[1], level = x[2];
    const double *duty = &x[TOW_DESIGN_TRAIN_VARS];
    double T = s->duration_s, base = s->level_min;
    if (!(period > 0) || level == base)
        return;
    for (int k = -1;; k++) {
        double on = (phase + k) * period;
        if (on >= T)
            break;
        double d = duty_at(s, duty, on > 0 ? on : 0.0);
        double off = on + d * period;
        double a = on > 0 ? on : 0.0, b = off < T ? off : T;
        if (b - a < TOW_DESIGN_MIN_STEP_S)
            continue;
        /* Room for the pulse and its end, or it is not started. */
        if (p->point_count + 2 > s->points_max)
            break;
        push_point(s, p, a, level);
        if (b < T)                      /* a pulse reaching the end holds to the end */
            push_point(s, p, b, base);
    }
}

/* The 2K switching times sorted and paired (t1, t2), (t3, t4), ...: level k
 * on the k-th interval in time order, the base level elsewhere. */
static void pulse_points(const tow_design_space *s, const double *v, tow_design_point *p)
{
    int K = s->shape_count;
    double t[2 * TOW_DESIGN_PULSES_MAX];
    memcpy(t, &v[TOW_DV_ARCH_COUNT], (size_t)(2 * K) * sizeof t[0]);
    qsort(t, (size_t)(2 * K), sizeof t[0], cmp_double);
    const double *level = &v[TOW_DV_ARCH_COUNT + 2 * K];
    double base = s->level_min;
    for (int k = 0; k < K; k++) {
        double on = t[2 * k], off = t[2 * k + 1];
        if (off - on < TOW_DESIGN_MIN_STEP_S || level[k] == base)
            continue;
        push_point(s, p, on, level[k]);
        if (off < s->duration_s)
            push_point(s, p, off, base);
    }
}

/* Slot j holds its level over [j T / M, (j + 1) T / M). */
static void grid_points(const tow_design_space *s, const double *v, tow_design_point *p)
{
    int M = s->shape_count;
    const double *level = &v[TOW_DV_ARCH_COUNT];
    for (int j = 0; j < M; j++)
        push_point(s, p, s->duration_s * j / M, level[j]);
}

void tow_design_excitation_points(const tow_design_space *s, const double *v,
                                  tow_design_point *p)
{
    p->point_count = 1;
    p->point_t_s[0] = 0.0;
    p->point_u[0] = s->level_min;
    switch (s->family) {
    case TOW_EXC_TRAIN:  train_points(s, v, p); break;
    case TOW_EXC_PULSES: pulse_points(s, v, p); break;
    case TOW_EXC_GRID:   grid_points(s, v, p); break;
    }
}

/* ---- From a model ---- */

/* Mean of the clamped excitation over [a, b] (0 without one). */
static double mean_excitation(const tow_muscle *m, double a, double b)
{
    if (!m->has_excitation || b <= a)
        return 0.0;
    return tow_function_integral_clamped(&m->excitation, a, b, TOW_EXCITATION_MIN,
                                         TOW_EXCITATION_MAX) / (b - a);
}

/* The pulses family: each segment of a step excitation above the base level
 * is one pulse; the empty pulses sit at t = 0 and sort first, so level k
 * meets the k-th interval in time order. */
static int pulses_from_model(const tow_design_space *s, const tow_muscle *m, double *v,
                             char *why, size_t why_size)
{
    int K = s->shape_count, t0 = TOW_DV_ARCH_COUNT, l0i = TOW_DV_ARCH_COUNT + 2 * K;
    for (int k = 0; k < K; k++)
        v[l0i + k] = s->hi[l0i + k];
    if (!m->has_excitation)
        return 0;
    const tow_function *f = &m->excitation;
    if (f->kind != TOW_FN_STEP && f->n > 1) {
        snprintf(why, why_size, "its excitation is not a step function: the pulses "
                                "family (K step pulses) cannot start from it (try --family grid)");
        return -1;
    }
    double on[TOW_DESIGN_PULSES_MAX], off[TOW_DESIGN_PULSES_MAX], lev[TOW_DESIGN_PULSES_MAX];
    int used = 0;
    for (int i = 0; i < f->n; i++) {
        double a = i == 0 ? 0.0 : fmax(0.0, f->x[i]);
        double b = i + 1 < f->n ? fmin(s->duration_s, f->x[i + 1]) : s->duration_s;
        double u = fmin(1.0, fmax(0.0, f->y[i]));
        if (b <= a || u <= s->level_min)
            continue;
        if (used == K) {
            snprintf(why, why_size, "its excitation has more than %d pulses above %g "
                                    "(use --pulses to allow more, or --family grid)", K,
                     s->level_min);
            return -1;
        }
        on[used] = a;
        off[used] = b;
        lev[used++] = u;
    }
    for (int j = 0; j < used; j++) {
        int k = K - used + j;
        v[t0 + 2 * k] = on[j];
        v[t0 + 2 * k + 1] = off[j];
        v[l0i + k] = lev[j];
    }
    return 0;
}

int tow_design_point_from_model(const tow_design_space *s, const tow_muscle *m,
                                tow_design_point *p, char *why, size_t why_size)
{
    double v[TOW_DESIGN_VARS_MAX] = {0};
    int e = TOW_DV_ARCH_COUNT, M = s->shape_count;
    double T = s->duration_s;
    v[TOW_DV_MAX_FORCE] = m->max_force_N;
    v[TOW_DV_FIBER_LENGTH] = m->optimal_fiber_length_m;
    v[TOW_DV_TENDON_SLACK] = m->tendon_slack_length_m;
    v[TOW_DV_PENNATION] = m->pennation_angle_rad * 180.0 / M_PI;
    v[TOW_DV_VMAX] = m->timescale_s > 0 ? 1.0 / m->timescale_s : s->lo[TOW_DV_VMAX];
    v[TOW_DV_TAU_ACT] = m->tau_act_s;
    v[TOW_DV_TAU_DEACT] = m->tau_deact_s;
    switch (s->family) {
    case TOW_EXC_PULSES:
        if (pulses_from_model(s, m, v, why, why_size) != 0)
            return -1;
        break;
    case TOW_EXC_GRID:                  /* each slot: the file's mean over it (exact) */
        for (int j = 0; j < M; j++)
            v[e + j] = mean_excitation(m, T * j / M, T * (j + 1) / M);
        break;
    case TOW_EXC_TRAIN:
        /* Full pulses whose duty follows the file's mean excitation around
         * each knot: the same integral, spent at the same times. */
        v[e] = TRAIN_START_PERIOD_S;
        v[e + 1] = 0.0;
        v[e + 2] = s->hi[e + 2];
        for (int j = 0; j < M; j++) {
            double half = M > 1 ? 0.5 * T / (M - 1) : 0.5 * T;
            double c = M > 1 ? T * j / (M - 1) : 0.5 * T;
            double mean = mean_excitation(m, fmax(0.0, c - half), fmin(T, c + half));
            v[e + TOW_DESIGN_TRAIN_VARS + j] = v[e + 2] > 0 ? fmin(1.0, mean / v[e + 2]) : 0.0;
        }
        break;
    }
    tow_design_decode(s, v, p);
    int clamped = 0;
    for (int i = 0; i < TOW_DV_ARCH_COUNT; i++)
        clamped += p->v[i] != v[i];
    return clamped;
}
