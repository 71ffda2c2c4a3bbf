/* muscle.c - the muscle physics of SPEC section 2: pure functions of the
 * state. No I/O, no allocation, no integration: the simulator calls these
 * from the CVODE right-hand side. */
#include "tow_model.h"

#include <math.h>

/* s of the Hill curve: 0.13 kv / (kv + 1) (SPEC 2.7). */
#define TOW_FV_S (0.13 * TOW_FV_KV / (TOW_FV_KV + 1.0))

double tow_muscle_excitation_from(const tow_muscle *m, double t, int left_limit, int *segment)
{
    if (!m->has_excitation)
        return 0.0;
    double u = left_limit ? tow_function_left_limit_from(&m->excitation, t, segment)
                          : tow_function_eval_from(&m->excitation, t, segment);
    return tow_excitation_clamp(u);
}

double tow_muscle_excitation(const tow_muscle *m, double t)
{
    return tow_muscle_excitation_from(m, t, 0, NULL);
}

double tow_muscle_excitation_integral(const tow_muscle *m, double t0, double t1)
{
    if (!m->has_excitation)
        return 0.0;
    return tow_function_integral_clamped(&m->excitation, t0, t1, TOW_EXCITATION_MIN,
                                         TOW_EXCITATION_MAX);
}

double tow_activation_dot(const tow_muscle *m, double u, double a)
{
    if (m->activation == TOW_ACTIVATION_MODEL4) {
        /* Pipeline model 4: rates c1 u + c2 (rising) and c2 (falling), over tau_c. */
        if (u >= a)
            return (u - a) * (m->activation1 * u + m->activation2) * m->inv_timescale_per_s;
        return (u - a) * m->activation2 * m->inv_timescale_per_s;
    }
    /* Lab eq. 1-2: the time constant moves from tau_deact toward tau_act with u. */
    if (u > a)
        return (u - a) / ((m->tau_act_s - m->tau_deact_s) * u + m->tau_deact_s);
    return (u - a) * m->inv_tau_deact_per_s;
}

double tow_activation_rate(const tow_muscle *m, double u, double a0)
{
    /* The rates of tow_activation_dot, branch for branch. */
    if (m->activation == TOW_ACTIVATION_MODEL4)
        return u >= a0 ? (m->activation1 * u + m->activation2) * m->inv_timescale_per_s
                       : m->activation2 * m->inv_timescale_per_s;
    return u > a0 ? 1.0 / ((m->tau_act_s - m->tau_deact_s) * u + m->tau_deact_s)
                  : m->inv_tau_deact_per_s;
}

double tow_activation_after(double u, double a0, double rate_per_s, double dt_s)
{
    double a = a0 + (a0 - u) * expm1(-rate_per_s * dt_s);
    /* Rounding could carry a past u by an ulp; the exact solution never
     * gets there, and crossing would put it on the other branch. */
    return a0 <= u ? (a < u ? a : u) : (a > u ? a : u);
}

/* log1p(x) / x and expm1(x) / x, both 1 at x = 0 and exact in the limit. */
static double log1p_over(double x) { return x == 0.0 ? 1.0 : log1p(x) / x; }
static double expm1_over(double x) { return x == 0.0 ? 1.0 : expm1(x) / x; }

double tow_activation_meets_ramp(const tow_muscle *m, double u0, double slope_per_s, double a0)
{
    const double s = slope_per_s, e0 = u0 - a0;
    if (!(s != 0.0) || e0 == 0.0 || (e0 > 0.0) == (s > 0.0))
        return INFINITY; /* apart, or level: on a ramp u - a crosses zero only toward s */
    /* Until they meet, a stays on the branch of e0 = u0 - a0. Where its time
     * constant is linear in u, tau(t) = tau0 + alpha s t, e = u - a obeys
     * e' = s - e / tau(t), whose solution with r = tau / tau0 and k = 1 /
     * (alpha s) is e r^k = e0 + tau0 (r^(k+1) - 1) / (alpha (k+1)). Its zero:
     * ln r = (alpha / beta) ln(1 - e0 beta / tau0), beta = alpha + 1 / s,
     * t = tau0 (r - 1) / (alpha s); written with log1p(x)/x and expm1(x)/x
     * it has no division by alpha or beta and holds as either vanishes
     * (alpha = 0: the constant rate 1 / tau0, t = tau0 ln(1 - e0 / (s tau0))). */
    double tau0, alpha;
    if (m->activation == TOW_ACTIVATION_MODEL4) {
        if (e0 >= 0.0) /* rising, rate (c1 u + c2) / tau_c: not of this form */
            return NAN;
        tau0 = 1.0 / (m->activation2 * m->inv_timescale_per_s);
        alpha = 0.0;
    } else if (e0 > 0.0) { /* rising: tau = (tau_act - tau_deact) u + tau_deact */
        alpha = m->tau_act_s - m->tau_deact_s;
        tau0 = alpha * u0 + m->tau_deact_s;
    } else {
        tau0 = m->tau_deact_s;
        alpha = 0.0;
    }
    double x = -e0 * (alpha + 1.0 / s) / tau0;
    if (!(tau0 > 0.0) || !(x > -1.0))
        return INFINITY; /* the time constant would reach zero first: no meeting */
    double phi = log1p_over(x);
    double L = -alpha * e0 / tau0 * phi;
    double t = -e0 / s * phi * expm1_over(L);
    return t > 0.0 && isfinite(t) ? t : INFINITY;
}

/* Pennation at normalized fiber length l, with constant thickness
 * h = l sin(alpha) and alpha never beyond acos(0.1): the fiber's length
 * along the tendon, l cos(alpha) = sqrt(l^2 - h^2), and 1 / cos(alpha).
 * Written so that the square root needs no division before it: the
 * right-hand side waits for this on every evaluation. */
static void pennation(const tow_muscle *m, double l, double *along_norm, double *inv_cos)
{
    double h = m->thickness_norm;
    if (h <= 0.0) {
        *along_norm = l;
        *inv_cos = 1.0;
        return;
    }
    double r2 = l * l - h * h;
    double r = r2 > 0.0 ? sqrt(r2) : 0.0;
    if (l > 0.0 && r > TOW_COS_ALPHA_MIN * l) {
        *along_norm = r;
        *inv_cos = l / r;
    } else {
        *along_norm = TOW_COS_ALPHA_MIN * l;
        *inv_cos = 1.0 / TOW_COS_ALPHA_MIN;
    }
}

double tow_cos_pennation(const tow_muscle *m, double fiber_length_norm)
{
    double along, inv_cos;
    pennation(m, fiber_length_norm, &along, &inv_cos);
    /* The floor exactly (1 / (1 / 0.1) need not round back to 0.1). */
    return inv_cos == 1.0 / TOW_COS_ALPHA_MIN ? TOW_COS_ALPHA_MIN : 1.0 / inv_cos;
}

/* tow_tendon_force_norm with a segment cursor on the tendon curve, and
 * 1 / cos(alpha) for the caller. */
static double tendon_force_norm_from(const tow_muscle *m, double mt_length_m,
                                     double fiber_length_norm, int *segment,
                                     double *strain_out, double *inv_cos_out)
{
    double along, inv_cos;
    pennation(m, fiber_length_norm, &along, &inv_cos);
    double tendon_norm = mt_length_m * m->inv_optimal_fiber_length_per_m - along;
    double strain = (tendon_norm - m->tendon_slack_norm) * m->inv_tendon_slack_norm;
    if (strain_out)
        *strain_out = strain;
    if (inv_cos_out)
        *inv_cos_out = inv_cos;
    return strain > 0.0 ? tow_function_eval_from(&m->tendon_curve, strain, segment) : 0.0;
}

double tow_tendon_force_norm(const tow_muscle *m, double mt_length_m, double fiber_length_norm)
{
    return tendon_force_norm_from(m, mt_length_m, fiber_length_norm, NULL, NULL, NULL);
}

static double passive_force_norm_from(const tow_muscle *m, double fiber_length_norm,
                                      int *segment)
{
    if (m->passive_kind == TOW_PASSIVE_CURVE)
        return tow_function_eval_from(&m->passive_curve, fiber_length_norm, segment);
    return exp(8.0 * (fiber_length_norm - 1.0)) / exp(4.0);
}

double tow_passive_force_norm(const tow_muscle *m, double fiber_length_norm)
{
    return passive_force_norm_from(m, fiber_length_norm, NULL);
}

double tow_force_velocity_g(double v)
{
    if (v <= 0.0)
        return (1.0 + v) / (1.0 - v / TOW_FV_KV);
    return (TOW_FV_FMAX * v + TOW_FV_S) / (v + TOW_FV_S);
}

/* Closed-form inverse of F = A g(v) + d v (SPEC 2.7): a quadratic on each
 * side of v = 0, and the pure damper below v = -1 where g would be negative.
 * inv_d = 1 / d, from the model, so the hot path does not divide. */
static double fiber_velocity(double F, double A, double d, double inv_d)
{
    if (F < -d)
        return F * inv_d;
    if (F < A) {
        double c = TOW_FV_KV * (F - A) * inv_d;
        double b = -(F + TOW_FV_KV * (A + d)) * inv_d;
        return (-b - sqrt(b * b - 4.0 * c)) * 0.5;
    }
    double c = -TOW_FV_S * (F - A) * inv_d;
    double b = -((F - TOW_FV_FMAX * A) * inv_d - TOW_FV_S);
    return (-b + sqrt(b * b - 4.0 * c)) * 0.5;
}

double tow_fiber_velocity_norm(double F, double A, double d)
{
    return fiber_velocity(F, A, d, 1.0 / d);
}

void tow_muscle_evaluate(const tow_muscle *m, double u, double mt_length_m, double a,
                         double l, int passive_on, tow_muscle_cursor *cursor,
                         tow_muscle_eval *out)
{
    tow_muscle_cursor none = {0, 0, 0, 0};
    if (!cursor)
        cursor = &none;
    out->excitation = u;
    out->activation_dot = tow_activation_dot(m, u, a);
    double inv_cos;
    out->tendon_force_norm = tendon_force_norm_from(m, mt_length_m, l, &cursor->tendon,
                                                    &out->tendon_strain, &inv_cos);
    out->tendon_force_N = out->tendon_force_norm * m->max_force_N;
    double fal = tow_function_eval_from(&m->active_curve, l, &cursor->active);
    out->active_fl_norm = fal > 0.0 ? fal : 0.0;
    out->passive_force_norm = passive_on ? passive_force_norm_from(m, l, &cursor->passive) : 0.0;
    double F = out->tendon_force_norm * inv_cos - out->passive_force_norm;
    double A = a * out->active_fl_norm;
    double v = fiber_velocity(F, A, m->damping_norm, m->inv_damping_norm);
    out->fiber_velocity_free_norm = v;
    if (l <= m->fiber_length_min_norm && v < 0.0)
        v = 0.0; /* the fiber never gets shorter than its floor */
    out->fiber_velocity_norm = v;
    out->fiber_length_dot = v * m->inv_timescale_per_s;
}

double tow_initial_fiber_length_norm(const tow_muscle *m, double mt_length_m, int passive_on)
{
    /* Tendon exactly at slack: l cos(alpha) = lMT/l0 - lsT/l0 with l sin(alpha) = h. */
    double l_min = m->fiber_length_min_norm;
    double along = mt_length_m / m->optimal_fiber_length_m - m->tendon_slack_norm;
    if (along <= 0.0)
        return l_min;
    double h = m->thickness_norm;
    double l_slack = sqrt(along * along + h * h);
    if (l_slack < l_min)
        l_slack = l_min;
    /* In floating point the tendon at l_slack may come out a few ulps taut;
     * lengthen the fiber by ulps until its force is exactly zero, as SPEC 2.9
     * says it is at the start. */
    for (int i = 0; i < 64 && tow_tendon_force_norm(m, mt_length_m, l_slack) > 0.0; i++)
        l_slack = nextafter(l_slack, INFINITY);
    if (!passive_on)
        return l_slack;
    /* With passive force: tendon force = FP cos(alpha). The difference falls
     * monotonically with l (the tendon shortens, the fiber stretches); at
     * l_slack the tendon is slack, so the root is in [l_min, l_slack]. */
    double lo = l_min, hi = l_slack;
    double g_lo = tow_tendon_force_norm(m, mt_length_m, lo) -
                  tow_passive_force_norm(m, lo) * tow_cos_pennation(m, lo);
    if (g_lo <= 0.0)
        return lo;
    for (int i = 0; i < 200 && hi - lo > 1e-15; i++) {
        double mid = 0.5 * (lo + hi);
        double g = tow_tendon_force_norm(m, mt_length_m, mid) -
                   tow_passive_force_norm(m, mid) * tow_cos_pennation(m, mid);
        if (g > 0.0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

int tow_muscle_never_pulls(const tow_muscle *m, double mt_length_m, int passive_on,
                           double duration_s)
{
    if (passive_on)
        return 0; /* the passive force may hold the tendon taut from the start */
    double l = tow_initial_fiber_length_norm(m, mt_length_m, 0);
    if (tow_tendon_force_norm(m, mt_length_m, l) != 0.0)
        return 0; /* (never: the initial state has the tendon at slack) */
    /* With no tendon force, F = 0 in SPEC 2.7 and the fiber velocity is 0
     * for A = 0, negative for A > 0: then only a fiber held at its floor
     * stays. Where it stays, the tendon stays slack, so F stays 0. */
    if (l <= m->fiber_length_min_norm)
        return 1;
    if (tow_function_eval(&m->active_curve, l) <= 0.0)
        return 1;
    return tow_muscle_excitation_integral(m, 0.0, duration_s) == 0.0;
}
