/* sim_mirror.c - mirror symmetry by construction (tow_sim.h).
 *
 * The system is symmetric under x -> -x with the muscles swapped, but the
 * integrator's rounding is not. So every pair runs in one canonical
 * orientation (the "smaller" muscle on the left, by a total order on the
 * model's numbers and points), and the other orientation is its exact mirror:
 * swapping two muscles negates x(t) bit for bit. */
#include "sim_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int cmp_num(double a, double b) { return (a > b) - (a < b); }

static int cmp_function(const tow_function *a, const tow_function *b)
{
    int c = (a->n > b->n) - (a->n < b->n);
    if (c) return c;
    if ((c = (a->kind > b->kind) - (a->kind < b->kind))) return c;
    for (int i = 0; i < a->n; i++)
        if ((c = cmp_num(a->x[i], b->x[i])) || (c = cmp_num(a->y[i], b->y[i])))
            return c;
    return 0;
}

static int cmp_muscle(const tow_muscle *a, const tow_muscle *b)
{
    if (!a || !b)
        return (a != NULL) - (b != NULL);
    const double na[] = {a->max_force_N, a->optimal_fiber_length_m, a->tendon_slack_length_m,
        a->pennation_angle_rad, a->timescale_s, a->tau_act_s, a->tau_deact_s, a->activation1,
        a->activation2, a->damping_norm, (double)a->activation, (double)a->passive_kind,
        (double)a->has_excitation};
    const double nb[] = {b->max_force_N, b->optimal_fiber_length_m, b->tendon_slack_length_m,
        b->pennation_angle_rad, b->timescale_s, b->tau_act_s, b->tau_deact_s, b->activation1,
        b->activation2, b->damping_norm, (double)b->activation, (double)b->passive_kind,
        (double)b->has_excitation};
    int c;
    for (size_t i = 0; i < sizeof na / sizeof na[0]; i++)
        if ((c = cmp_num(na[i], nb[i])))
            return c;
    if ((c = cmp_function(&a->excitation, &b->excitation))) return c;
    if ((c = cmp_function(&a->tendon_curve, &b->tendon_curve))) return c;
    if ((c = cmp_function(&a->active_curve, &b->active_curve))) return c;
    return cmp_function(&a->passive_curve, &b->passive_curve);
}

static void swap2(double v[2]) { double t = v[0]; v[0] = v[1]; v[1] = t; }

/* -v, but +0 for a zero: 0 - v is exact and never -0 (an exact tie must
 * print as 0, not -0). */
static double negate(double v) { return 0.0 - v; }

static void mirror_result(tow_sim_result *r)
{
    r->x_final_m = negate(r->x_final_m);
    r->x_dot_final_m_s = negate(r->x_dot_final_m_s);
    r->x_integral_m_s = negate(r->x_integral_m_s);
    if (r->failure_blame != TOW_BLAME_NONE)
        r->failure_blame = r->failure_blame == TOW_BLAME_MUSCLE1 ? TOW_BLAME_MUSCLE2
                                                                 : TOW_BLAME_MUSCLE1;
    swap2(r->excitation_integral);
    swap2(r->peak_force_N);
    swap2(r->final_force_N);
    swap2(r->work_J);
    for (int k = 0; k < r->trajectory.count; k++) {
        tow_sample *s = &r->trajectory.rows[k];
        s->x_m = negate(s->x_m);
        s->x_dot_m_s = negate(s->x_dot_m_s);
        swap2(s->excitation); swap2(s->activation); swap2(s->activation_dot);
        swap2(s->fiber_length_m); swap2(s->tendon_force_N); swap2(s->work_J);
    }
}

int tow_simulate_in(tow_sim_workspace *ws, const tow_muscle *m1, const tow_muscle *m2,
                    const tow_sim_options *opt, tow_sim_result *r, tow_diag_list *diag)
{
    if (cmp_muscle(m1, m2) <= 0)
        return sim_simulate_oriented(ws, m1, m2, opt, r, diag);
    tow_sim_options mirrored = *opt;
    mirrored.start_m = -opt->start_m;
    mirrored.speed_m_s = -opt->speed_m_s;
    int rc = sim_simulate_oriented(ws, m2, m1, &mirrored, r, diag);
    mirror_result(r);
    return rc;
}

int tow_simulate(const tow_muscle *m1, const tow_muscle *m2, const tow_sim_options *opt,
                 tow_sim_result *r, tow_diag_list *diag)
{
    tow_sim_workspace *ws = tow_sim_workspace_create();
    if (!ws) {
        memset(r, 0, sizeof *r);
        snprintf(r->failure, sizeof r->failure, "out of memory");
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: out of memory");
        return -1;
    }
    int rc = tow_simulate_in(ws, m1, m2, opt, r, diag);
    tow_sim_workspace_free(ws);
    return rc;
}

