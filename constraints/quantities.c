/* quantities.c - the quantities the rules limit, each formula once (tow_rules.h).
 *
 * The checker maps them to the file and line that set their inputs; the
 * design search and the sweep call the same functions, so "at the limit"
 * means the same to all of them. */
#include "tow_rules.h"

#include "tow_function.h"

#include <math.h>
#include "tow_model.h"


double tow_rules_area_cm2(const tow_rules *r, double max_force_N)
{
    return max_force_N / r->sigma0_N_per_cm2;
}

double tow_rules_volume_cm3(const tow_rules *r, double max_force_N, double optimal_fiber_length_m)
{
    return tow_rules_area_cm2(r, max_force_N) * (optimal_fiber_length_m * 100.0);
}

double tow_rules_vmax_per_s(double timescale_s)
{
    return 1.0 / timescale_s;
}

double tow_rules_power_W(double max_force_N, double vmax_per_s, double optimal_fiber_length_m)
{
    return max_force_N * vmax_per_s * optimal_fiber_length_m;
}

double tow_rules_tau_gap_s(double tau_act_s, double tau_deact_s)
{
    return tau_deact_s - tau_act_s;
}

double tow_rules_force_at_volume_N(const tow_rules *r, double volume_cm3,
                                   double optimal_fiber_length_m)
{
    return volume_cm3 * r->sigma0_N_per_cm2 / (optimal_fiber_length_m * 100.0);
}

double tow_rules_force_at_power_N(double power_W, double vmax_per_s, double optimal_fiber_length_m)
{
    return power_W / (vmax_per_s * optimal_fiber_length_m);
}

double tow_rules_excitation_integral_s(const tow_rules *r, const tow_function *f)
{
    if (!f || f->n < 1)
        return 0.0;
    return tow_function_integral_clamped(f, r->excitation_from_s, r->excitation_to_s,
                                         TOW_EXCITATION_MIN, TOW_EXCITATION_MAX);
}

int tow_rules_model_breaks(const tow_rules *r, const tow_muscle *m, tow_rules_quantities *q)
{
    q->area_cm2 = tow_rules_area_cm2(r, m->max_force_N);
    q->volume_cm3 = tow_rules_volume_cm3(r, m->max_force_N, m->optimal_fiber_length_m);
    q->vmax_per_s = tow_rules_vmax_per_s(m->timescale_s);
    q->power_W = tow_rules_power_W(m->max_force_N, q->vmax_per_s, m->optimal_fiber_length_m);
    q->pennation_deg = m->pennation_angle_rad * (180.0 / M_PI);
    q->tau_gap_s = tow_rules_tau_gap_s(m->tau_act_s, m->tau_deact_s);
    const struct {
        tow_rule_id rule;
        const tow_rules_range *range;
        double value;
    } judged[] = {
        {TOW_RULE_VOLUME, &r->volume_cm3, q->volume_cm3},
        {TOW_RULE_FIBER_LENGTH, &r->fiber_length_m, m->optimal_fiber_length_m},
        {TOW_RULE_TENDON_SLACK_LENGTH, &r->tendon_slack_length_m, m->tendon_slack_length_m},
        {TOW_RULE_PENNATION, &r->pennation_deg, q->pennation_deg},
        {TOW_RULE_VMAX, &r->vmax_per_s, q->vmax_per_s},
        {TOW_RULE_POWER, &r->power_W, q->power_W},
        {TOW_RULE_TAU_ACT, &r->tau_act_s, m->tau_act_s},
        {TOW_RULE_TAU_DEACT, &r->tau_deact_s, m->tau_deact_s},
        {TOW_RULE_TAU_GAP, &r->tau_gap_s, q->tau_gap_s},
    };
    for (size_t i = 0; i < sizeof judged / sizeof judged[0]; i++)
        if (!tow_rules_in_range(r, judged[i].range, judged[i].value))
            return (int)judged[i].rule;
    return -1;
}

int tow_rules_activation_integral_s(const tow_rules *r, const tow_muscle *m, double *out,
                                    tow_diag_list *diag)
{
    return tow_muscle_activation_integral(m, r->excitation_from_s, r->excitation_to_s, 1e-10,
                                          out, diag);
}
