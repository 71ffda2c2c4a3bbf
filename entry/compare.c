/* compare.c - are two built muscles the same muscle (tow_entry.h)?
 *
 * The instructor's duplicate finder asks this of every pair of students'
 * entries: a copy with another muscle name, other comments, another
 * layout or the same numbers written differently builds the same model and
 * plays every match identically, so it counts as a copy. The comparison is
 * of what the simulator uses: the parameters, and every point of every
 * curve and of the excitation, compared exactly (a changed digit is a
 * different muscle; the instructor judges near-copies). */
#include "tow_entry.h"

#include <string.h>

static int same_function(const tow_function *a, const tow_function *b)
{
    if (a->kind != b->kind || a->extend != b->extend || a->n != b->n)
        return 0;
    /* The coefficients follow from the points and the kind. */
    for (int i = 0; i < a->n; i++)
        if (a->x[i] != b->x[i] || a->y[i] != b->y[i])
            return 0;
    return 1;
}

int tow_entry_same_physics(const tow_muscle *a, const tow_muscle *b)
{
    if (a->activation != b->activation || a->max_force_N != b->max_force_N ||
        a->optimal_fiber_length_m != b->optimal_fiber_length_m ||
        a->tendon_slack_length_m != b->tendon_slack_length_m ||
        a->pennation_angle_rad != b->pennation_angle_rad || a->timescale_s != b->timescale_s ||
        a->damping_norm != b->damping_norm)
        return 0;
    /* Each activation law reads only its own two constants. */
    if (a->activation == TOW_ACTIVATION_MODEL7 &&
        (a->tau_act_s != b->tau_act_s || a->tau_deact_s != b->tau_deact_s))
        return 0;
    if (a->activation == TOW_ACTIVATION_MODEL4 &&
        (a->activation1 != b->activation1 || a->activation2 != b->activation2))
        return 0;
    if (!same_function(&a->tendon_curve, &b->tendon_curve) ||
        !same_function(&a->active_curve, &b->active_curve) || a->passive_kind != b->passive_kind ||
        (a->passive_kind == TOW_PASSIVE_CURVE &&
         !same_function(&a->passive_curve, &b->passive_curve)))
        return 0;
    if (a->has_excitation != b->has_excitation)
        return 0;
    return !a->has_excitation || same_function(&a->excitation, &b->excitation);
}
