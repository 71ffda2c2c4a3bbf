/* design_written.c - the designed muscle as a person writes it
 * (tow_design.h, issue 23 item 5).
 *
 * The search's answer holds 17-digit numbers and, for the train family, an
 * on/off pulse train of a hundred points or more: a file nobody writes by
 * hand or can defend line by line. What is written instead:
 *   - every value rounded to `digits` significant digits (a value below
 *     10^-digits of its range is 0: a pennation of 1e-18 degrees is 0);
 *     nearest first, and when that breaks a rule (an optimum sits on the
 *     volume, power and integral limits) rounded toward the inside of the
 *     limit: force and fiber length down, timescale up, a rise of the
 *     excitation later, a fall earlier, a level down;
 *   - the excitation with as few steps as keep the margin: the step function
 *     merged into M segments (Ward's criterion: the pair whose merge adds the
 *     least squared error, each merged level the segment's mean, so the
 *     integral is kept), for M = 1, 2, 3, 4, 6, ...; for a pulse train also
 *     the same train at 1.25 to 12.5 times its period; the fewest points
 *     whose objective as written is within 1 % of the unrounded answer's
 *     (and never closer than the tie band, 1e-6 m: a change below it
 *     decides no match), else every step, rounded;
 *   - every candidate judged as the tournament plays the file: through the
 *     entry pipeline (a candidate that breaks a rule is not chosen) and
 *     against the training field without variants, all in one batch. */
#include "tow_design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define WRITTEN_TOLERANCE 0.01   /* the margin fewer points may cost: 1 % */
#define WRITTEN_MAX_CANDIDATES 64  /* (17 merges + 11 periods + 1) x 2 roundings = 58 */

/* v rounded to digits significant digits, toward dir (0 nearest, -1 down,
 * +1 up); |v| below zero_below is 0 when that is the direction asked. The
 * result is the double nearest to a decimal of `digits` digits, so the file
 * shows exactly those digits. */
static double round_sig(double v, int digits, double zero_below, int dir)
{
    if (!isfinite(v) || v == 0.0)
        return v;
    if (fabs(v) < zero_below && (dir == 0 || (dir < 0) == (v > 0)))
        return 0.0;
    char buf[64];
    snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
    double r = strtod(buf, NULL);
    if ((dir < 0 && r > v) || (dir > 0 && r < v)) {
        double q = pow(10.0, floor(log10(fabs(r))) - digits + 1);
        snprintf(buf, sizeof buf, "%.*e", digits - 1, dir < 0 ? r - q : r + q);
        r = strtod(buf, NULL);
    }
    return r;
}

/* The same, kept within [lo, hi]: a direction that would leave the range
 * turns around (the bound itself is a round number of the rules). */
static double round_in(double v, int digits, double lo, double hi, int dir)
{
    double scale = fmax(fabs(lo), fabs(hi)) * pow(10.0, -digits);
    double r = round_sig(v, digits, scale, dir);
    if (r < lo || r > hi)
        r = round_sig(v, digits, scale, r < lo ? 1 : -1);
    return r < lo ? lo : r > hi ? hi : r;
}

/* The architecture of p rounded into w (which holds a copy of p). */
static void round_architecture(const tow_design_space *s, const tow_design_point *p, int digits,
                               int directed, tow_design_point *w)
{
    const double *lo = s->lo, *hi = s->hi;
    int down = directed ? -1 : 0, up = directed ? 1 : 0;
    w->max_force_N = round_in(p->max_force_N, digits, lo[TOW_DV_MAX_FORCE],
                              hi[TOW_DV_MAX_FORCE], down);
    w->optimal_fiber_length_m = round_in(p->optimal_fiber_length_m, digits,
                                         lo[TOW_DV_FIBER_LENGTH], hi[TOW_DV_FIBER_LENGTH], down);
    w->tendon_slack_length_m = round_in(p->tendon_slack_length_m, digits,
                                        lo[TOW_DV_TENDON_SLACK], hi[TOW_DV_TENDON_SLACK], 0);
    w->pennation_deg = round_in(p->pennation_deg, digits, lo[TOW_DV_PENNATION],
                                hi[TOW_DV_PENNATION], 0);
    w->timescale_s = round_in(p->timescale_s, digits, 1.0 / hi[TOW_DV_VMAX],
                              1.0 / lo[TOW_DV_VMAX], up);
    w->vmax_per_s = tow_rules_vmax_per_s(w->timescale_s);
    /* the gap tau_deact - tau_act: toward the middle of its range */
    double gap = tow_rules_tau_gap_s(p->tau_act_s, p->tau_deact_s), gap_lo = NAN, gap_hi = NAN;
    for (int c = 0; c < s->constraint_count; c++)
        if (s->constraints[c].quantity == TOW_DQ_TAU_GAP)
            *(s->constraints[c].is_max ? &gap_hi : &gap_lo) = s->constraints[c].limit;
    int widen = !isnan(gap_lo) && (isnan(gap_hi) || gap - gap_lo < gap_hi - gap);
    int gap_dir = !directed ? 0 : widen ? 1 : -1;
    w->tau_act_s = round_in(p->tau_act_s, digits, lo[TOW_DV_TAU_ACT], hi[TOW_DV_TAU_ACT],
                            -gap_dir);
    w->tau_deact_s = round_in(p->tau_deact_s, digits, lo[TOW_DV_TAU_DEACT],
                              hi[TOW_DV_TAU_DEACT], gap_dir);
    w->v[TOW_DV_MAX_FORCE] = w->max_force_N;
    w->v[TOW_DV_FIBER_LENGTH] = w->optimal_fiber_length_m;
    w->v[TOW_DV_TENDON_SLACK] = w->tendon_slack_length_m;
    w->v[TOW_DV_PENNATION] = w->pennation_deg;
    w->v[TOW_DV_VMAX] = w->vmax_per_s;
    w->v[TOW_DV_TAU_ACT] = w->tau_act_s;
    w->v[TOW_DV_TAU_DEACT] = w->tau_deact_s;
}

/* The step points t, u (n of them, t[0] = 0) rounded into w: a rise later
 * and a fall earlier when directed, levels down; a step that rounds onto the
 * one before replaces it, and a level equal to the one before is no step. */
static void round_excitation(const tow_design_space *s, const double *t, const double *u, int n,
                             int digits, int directed, tow_design_point *w)
{
    int k = 0;
    for (int i = 0; i < n; i++) {
        int rise = i > 0 && u[i] > u[i - 1];
        double ti = i == 0 ? 0.0
                           : round_in(t[i], digits, 0.0, s->duration_s,
                                      !directed ? 0 : rise ? 1 : -1);
        double ui = round_in(u[i], digits, s->level_min, 1.0, directed ? -1 : 0);
        if (k > 0 && ti <= w->point_t_s[k - 1]) {
            w->point_u[k - 1] = ui;     /* the step before has no width left */
        } else {
            w->point_t_s[k] = ti;
            w->point_u[k] = ui;
            k++;
        }
        if (k > 1 && w->point_u[k - 1] == w->point_u[k - 2])
            k--;                        /* no change of level: no step */
    }
    w->point_count = k;
}

/* The step function of p merged into m segments (Ward), into t and u:
 * returns how many points (min(m, p's)). */
static int merge_steps(const tow_design_point *p, double end_s, int m, double *t, double *u)
{
    int n = p->point_count;
    double w[TOW_DESIGN_POINTS_MAX];
    for (int i = 0; i < n; i++) {
        t[i] = p->point_t_s[i];
        u[i] = p->point_u[i];
        double next = i + 1 < n ? p->point_t_s[i + 1] : end_s;
        w[i] = next > t[i] ? next - t[i] : 0.0;
    }
    while (n > m && n > 1) {
        int best = 0;
        double best_cost = INFINITY;
        for (int i = 0; i + 1 < n; i++) {
            double sw = w[i] + w[i + 1];
            double cost = sw > 0 ? w[i] * w[i + 1] / sw * (u[i] - u[i + 1]) * (u[i] - u[i + 1])
                                 : 0.0;
            if (cost < best_cost) {
                best_cost = cost;
                best = i;
            }
        }
        double sw = w[best] + w[best + 1];
        u[best] = sw > 0 ? (u[best] * w[best] + u[best + 1] * w[best + 1]) / sw : u[best + 1];
        w[best] = sw;
        memmove(&t[best + 1], &t[best + 2], (size_t)(n - best - 2) * sizeof *t);
        memmove(&u[best + 1], &u[best + 2], (size_t)(n - best - 2) * sizeof *u);
        memmove(&w[best + 1], &w[best + 2], (size_t)(n - best - 2) * sizeof *w);
        n--;
    }
    return n;
}

/* One candidate for the written file. */
typedef struct {
    int faithful;               /* 1: every step of the answer, only rounded */
    int directed;               /* 1: rounded toward the inside of the limits */
    int digits;                 /* significant digits */
} candidate;

/* The excitations with fewer steps to try (each into shapes[k], its step
 * points): Ward merges of the answer's steps into M segments, and for a
 * pulse train the same train at a longer period (fewer, longer pulses; the
 * duty envelope kept, so nearly the same mean activation, which a merged
 * level would not keep: a pulse of full excitation rises at tau_act and
 * falls at the slower tau_deact). Returns how many. */
static int fewer_steps(const tow_design_space *s, const tow_design_point *best,
                       tow_design_point *shapes, int max)
{
    static const int steps[] = {1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 48, 64, 96, 128};
    static const double slower[] = {1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 12.5};
    int n = 0;
    for (size_t k = 0; k < sizeof steps / sizeof steps[0] && n < max; k++) {
        if (steps[k] >= best->point_count)
            break;
        shapes[n] = *best;
        shapes[n].point_count = merge_steps(best, s->duration_s, steps[k], shapes[n].point_t_s,
                                            shapes[n].point_u);
        n++;
    }
    if (s->family != TOW_EXC_TRAIN)
        return n;
    int period = TOW_DV_ARCH_COUNT;     /* the train's first variable */
    for (size_t k = 0; k < sizeof slower / sizeof slower[0] && n < max; k++) {
        double v[TOW_DESIGN_VARS_MAX];
        memcpy(v, best->v, sizeof v);
        v[period] = best->v[period] * slower[k];
        if (v[period] > s->hi[period])
            break;
        tow_design_decode(s, v, &shapes[n]);
        tow_design_repair(s, &shapes[n]);   /* the integral, if the pulses moved it */
        if (shapes[n].point_count < best->point_count)
            n++;
    }
    return n;
}

#define WRITTEN_SHAPES_MAX 28

int tow_design_write_point(const tow_design_problem *pb, const tow_design_point *best,
                           int digits, tow_design_written *out)
{
    const tow_design_space *s = pb->space;
    tow_design_problem asis = *pb;      /* the file as the tournament plays it: no variants */
    asis.variants = 0;
    memset(out, 0, sizeof *out);
    out->points_searched = best->point_count;
    if (digits <= 0 || digits > 17)
        digits = 17;
    candidate cand[WRITTEN_MAX_CANDIDATES];
    tow_design_point *pts = malloc((size_t)(WRITTEN_MAX_CANDIDATES + 1) * sizeof *pts);
    tow_design_point *shapes = malloc(WRITTEN_SHAPES_MAX * sizeof *shapes);
    tow_design_eval *ev = calloc(WRITTEN_MAX_CANDIDATES + 1, sizeof *ev);
    int rc = -1, count = 0, evaluated = 0;
    if (!pts || !ev || !shapes)
        goto done;
    int nshapes = fewer_steps(s, best, shapes, WRITTEN_SHAPES_MAX);
    /* slot 0: the answer itself, at full precision */
    pts[0] = *best;
    for (int d = digits; d <= 17 && rc != 0; d++) {
        count = 0;
        for (int k = 0; k <= nshapes; k++) {
            const tow_design_point *shape = k < nshapes ? &shapes[k] : best;
            if (d > digits && k < nshapes)
                continue;               /* more digits: only the faithful excitation */
            for (int directed = 0; directed < 2; directed++) {
                tow_design_point *w = &pts[1 + count];
                *w = *best;
                round_architecture(s, best, d, directed, w);
                round_excitation(s, shape->point_t_s, shape->point_u, shape->point_count, d,
                                 directed, w);
                cand[count++] = (candidate){k == nshapes, directed, d};
            }
        }
        for (int i = 0; i < evaluated; i++)
            tow_design_eval_free(&ev[i]);
        evaluated = 0;
        if (tow_design_evaluate_batch(&asis, pts, 1 + count, ev) != 0)
            goto done;
        evaluated = 1 + count;
        if (!ev[0].legal)
            goto done;                  /* (the search's answer is legal by construction) */
        double base = ev[0].objective;
        out->tolerance = fmax(WRITTEN_TOLERANCE * fabs(base), TOW_MATCH_TIE_X_M);
        /* the fewest points within the tolerance (nearest rounding first);
         * else the faithful excitation */
        int pick = -1, faithful = -1;
        for (int c = 0; c < count; c++) {
            if (!ev[1 + c].legal)
                continue;
            if (cand[c].faithful && faithful < 0)
                faithful = c;
            if (ev[1 + c].objective >= base - out->tolerance &&
                (pick < 0 || pts[1 + c].point_count < pts[1 + pick].point_count))
                pick = c;
        }
        if (pick < 0)
            pick = faithful;
        if (pick < 0)
            continue;                   /* nothing legal at d digits: one more */
        out->point = pts[1 + pick];
        out->digits = cand[pick].digits;
        out->directed = cand[pick].directed;
        out->within_tolerance = ev[1 + pick].objective >= base - out->tolerance;
        if (tow_design_eval_copy(&out->eval, &ev[1 + pick]) != 0 ||
            tow_design_eval_copy(&out->unrounded, &ev[0]) != 0)
            goto done;
        out->have = 1;
        rc = 0;
    }
done:
    for (int i = 0; i < evaluated; i++)
        tow_design_eval_free(&ev[i]);
    free(pts);
    free(shapes);
    free(ev);
    if (rc != 0)
        tow_design_written_free(out);
    return rc;
}

void tow_design_written_free(tow_design_written *w)
{
    if (w->have) {
        tow_design_eval_free(&w->eval);
        tow_design_eval_free(&w->unrounded);
    }
    memset(w, 0, sizeof *w);
}
