/* design_constraint.c - the rules' inequality constraints on a candidate,
 * and repair (tow_design.h).
 *
 * Every quantity is computed by the rules' own functions
 * (constraints/quantities.c) on the numbers the written file will hold, so
 * the search and `tow check` agree at the limit. */
#include "tow_design.h"

#include <math.h>
#include <string.h>

#define REPAIR_MARGIN      1e-9   /* repaired values sit this far (relative) inside a limit */
#define REPAIR_BISECTIONS  60     /* halvings of the amount scale (to below 1e-18) */

/* The excitation integral of the point's step excitation: the rules'
 * integral of the very function the written file describes. */
static double step_integral(const tow_design_space *s, const tow_design_point *p)
{
    if (p->point_count < 1)
        return 0.0;
    tow_function f;
    if (tow_function_init(&f, TOW_FN_STEP, TOW_EXTEND_HOLD, p->point_t_s, p->point_u,
                          p->point_count) != 0)
        return NAN;
    double v = tow_rules_excitation_integral_s(s->rules, &f);
    tow_function_free(&f);
    return v;
}

double tow_design_quantity_value(const tow_design_space *s, const tow_design_point *p,
                                 tow_design_quantity q)
{
    switch (q) {
    case TOW_DQ_VOLUME:
        return tow_rules_volume_cm3(s->rules, p->max_force_N, p->optimal_fiber_length_m);
    case TOW_DQ_POWER:
        return tow_rules_power_W(p->max_force_N, p->vmax_per_s, p->optimal_fiber_length_m);
    case TOW_DQ_EXCITATION_INTEGRAL:
        return step_integral(s, p);
    case TOW_DQ_TAU_GAP:
        return tow_rules_tau_gap_s(p->tau_act_s, p->tau_deact_s);
    }
    return NAN;
}

double tow_design_constraint_value(const tow_design_space *s, const tow_design_point *p, int c)
{
    const tow_design_constraint *k = &s->constraints[c];
    double excess = tow_design_quantity_value(s, p, k->quantity) - k->limit;
    return (k->is_max ? excess : -excess) / k->scale;
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* Lowest and highest allowed value of quantity q by the constraints. */
static void quantity_limits(const tow_design_space *s, tow_design_quantity q, double *lo,
                            double *hi)
{
    *lo = -INFINITY;
    *hi = INFINITY;
    for (int c = 0; c < s->constraint_count; c++) {
        const tow_design_constraint *k = &s->constraints[c];
        if (k->quantity != q)
            continue;
        if (k->is_max) *hi = fmin(*hi, k->limit - REPAIR_MARGIN * k->scale);
        else *lo = fmax(*lo, k->limit + REPAIR_MARGIN * k->scale);
    }
}

/* The integral with the amount variables (duties or levels) scaled by f. */
static double integral_scaled(const tow_design_space *s, const double *v, double f,
                              tow_design_point *q)
{
    double w[TOW_DESIGN_VARS_MAX];
    int first, count;
    memcpy(w, v, sizeof w);
    tow_design_amount_vars(s, &first, &count);
    for (int k = first; k < first + count; k++)
        w[k] = clampd(s->level_min + (v[k] - s->level_min) * f, s->lo[k], s->hi[k]);
    tow_design_decode(s, w, q);
    return tow_design_quantity_value(s, q, TOW_DQ_EXCITATION_INTEGRAL);
}

/* Scale the amount variables into the integral's limits. The integral grows
 * with the scale (it is linear in levels, and in duties but for pulses
 * merging or vanishing at 1 ms), so bisection finds the largest scale below
 * the upper limit; a lower limit is met by growing toward full amounts. */
static int repair_integral(const tow_design_space *s, double *v, tow_design_point *q)
{
    double ilo, ihi;
    quantity_limits(s, TOW_DQ_EXCITATION_INTEGRAL, &ilo, &ihi);
    double integral = integral_scaled(s, v, 1.0, q);
    if (integral <= ihi && integral >= ilo)
        return 0;
    double good, bad;
    if (integral > ihi) {
        good = 0.0;
        bad = 1.0;
        if (integral_scaled(s, v, 0.0, q) > ihi)
            return 0;                   /* nothing to scale: repair reports failure */
    } else {
        /* Too little: grow (at most to the full range) until the minimum is met. */
        double f = 1.0;
        for (int i = 0; i < 40 && integral_scaled(s, v, f, q) < ilo; i++)
            f *= 2.0;
        good = f;
        bad = f / 2.0;
    }
    for (int i = 0; i < REPAIR_BISECTIONS; i++) {
        double mid = 0.5 * (good + bad);
        double val = integral_scaled(s, v, mid, q);
        if (val <= ihi && val >= ilo)
            good = mid;
        else
            bad = mid;
        if (good == bad)
            break;
    }
    int first, count;
    tow_design_amount_vars(s, &first, &count);
    for (int k = first; k < first + count; k++)
        v[k] = clampd(s->level_min + (v[k] - s->level_min) * good, s->lo[k], s->hi[k]);
    return count;
}

int tow_design_repair(const tow_design_space *s, tow_design_point *p)
{
    double v[TOW_DESIGN_VARS_MAX];
    memcpy(v, p->v, sizeof v);
    int changed = 0;
    const int A = TOW_DV_TAU_ACT, D = TOW_DV_TAU_DEACT, F = TOW_DV_MAX_FORCE;

    /* Time-constant gap: move tau_deact first, tau_act when tau_deact hits its bound. */
    double glo, ghi;
    quantity_limits(s, TOW_DQ_TAU_GAP, &glo, &ghi);
    double gap = v[D] - v[A];
    if (gap > ghi || gap < glo) {
        double want = gap > ghi ? ghi : glo;
        v[D] = clampd(v[A] + want, s->lo[D], s->hi[D]);
        v[A] = clampd(v[D] - want, s->lo[A], s->hi[A]);
        changed += 2;
    }

    /* Volume and power are both proportional to F0 at fixed l0 and vmax. */
    tow_design_point *q = p;            /* scratch: p is rewritten at the end anyway */
    tow_design_decode(s, v, q);
    double f = q->max_force_N;
    const tow_design_quantity fq[2] = {TOW_DQ_VOLUME, TOW_DQ_POWER};
    double flo = s->lo[F], fhi = s->hi[F];
    for (int i = 0; i < 2; i++) {
        double lo, hi, per_newton = tow_design_quantity_value(s, q, fq[i]) / f;
        quantity_limits(s, fq[i], &lo, &hi);
        if (per_newton > 0) {
            fhi = fmin(fhi, hi / per_newton);
            flo = fmax(flo, lo / per_newton);
        }
    }
    if (f > fhi || f < flo) {
        v[F] = f > fhi ? fhi : flo;
        changed++;
    }

    changed += repair_integral(s, v, q);

    tow_design_decode(s, v, p);
    for (int c = 0; c < s->constraint_count; c++)
        if (tow_design_constraint_value(s, p, c) > 0)
            return -1;
    return changed;
}
