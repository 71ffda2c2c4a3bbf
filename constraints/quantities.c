/* quantities.c - the quantities the rules limit, each formula once (tow_rules.h).
 *
 * The checker maps them to the file and line that set their inputs; the
 * design search and the sweep call the same functions, so "at the limit"
 * means the same to all of them. */
#include "tow_rules.h"

#include "tow_function.h"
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

double tow_rules_excitation_integral_s(const tow_rules *r, const tow_function *f)
{
    if (!f || f->n < 1)
        return 0.0;
    return tow_function_integral_clamped(f, r->excitation_from_s, r->excitation_to_s,
                                         TOW_EXCITATION_MIN, TOW_EXCITATION_MAX);
}
