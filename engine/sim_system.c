/* sim_system.c - the tug-of-war system at one instant (SPEC section 1): the
 * block, the two muscles on their paths, and the right-hand side. */
#include "sim_internal.h"

#include <math.h>
#include <string.h>

double sim_block_position(const sim_data *d, double t, const double *y)
{
    switch (d->opt->motion) {
    case TOW_MOTION_FIXED: return d->opt->start_m;
    case TOW_MOTION_SPEED: return d->opt->start_m + d->opt->speed_m_s * t;
    default: break;
    }
    if (d->phase == PHASE_AT_LEFT)
        return -TOW_SUPPORT_GAP_M;
    if (d->phase == PHASE_AT_RIGHT)
        return TOW_SUPPORT_GAP_M;
    return y[IX];
}

double sim_block_velocity(const sim_data *d, const double *y)
{
    if (d->opt->motion == TOW_MOTION_FIXED)
        return 0.0;
    if (d->opt->motion == TOW_MOTION_SPEED)
        return d->opt->speed_m_s;
    return d->phase == PHASE_FREE ? y[IV] : 0.0;
}

/* Excitations are evaluated as right limits at the start of a stop interval
 * and as left limits inside it, so the RHS at a step time belongs to the
 * interval being integrated. Between breakpoints both are the same value. */
double sim_excitation_seen(sim_data *d, int i, double t)
{
    const tow_muscle *m = d->muscle[i];
    if (!m)
        return 0.0;
    double from = d->excitation_from_s[i], to = d->excitation_to_s[i];
    double te = t < from ? from : t > to ? to : t;
    int inside = te > from;
    if (inside && d->excitation_held[i])
        return d->excitation_inside[i];
    if (inside && d->excitation_has_piece[i]) {
        /* tow_muscle_excitation_from's value: the left limit, clamped */
        return tow_excitation_clamp(tow_fn_piece_value(&d->excitation_piece[i], te));
    }
    return tow_muscle_excitation_from(m, te, inside, &d->cursor[i].excitation);
}

void sim_eval_muscle_at(sim_data *d, int i, double t, double x, double a, double l,
                        tow_muscle_eval *ev)
{
    const tow_muscle *m = d->muscle[i];
    if (!m) {
        memset(ev, 0, sizeof *ev);
        return;
    }
    double mt_length = i == 0 ? TOW_PATH_LENGTH_M + x : TOW_PATH_LENGTH_M - x;
    tow_muscle_cursor *cur = &d->cursor[i];
    double u = sim_excitation_seen(d, i, t);
    tow_muscle_evaluate(m, u, mt_length, a, l, d->opt->passive_on, cur, ev);
    /* The fiber floor is a mode, entered and left at roots (sim_modes.c), so
     * the right-hand side stays smooth within each step: clamping inside it
     * makes the Newton iteration chatter at tight tolerances. */
    ev->fiber_velocity_norm = d->fiber_at_floor[i] ? 0.0 : ev->fiber_velocity_free_norm;
    ev->fiber_length_dot = ev->fiber_velocity_norm * m->inv_timescale_per_s;
}

void sim_eval_muscle(sim_data *d, int i, double t, const double *y, double x,
                     tow_muscle_eval *ev)
{
    sim_eval_muscle_at(d, i, t, x, y[IA(i)], y[IL(i)], ev);
}

double sim_net_force_N(sim_data *d, double t, const double *y)
{
    double x = sim_block_position(d, t, y);
    tow_muscle_eval ev[2];
    sim_eval_muscle(d, 0, t, y, x, &ev[0]);
    sim_eval_muscle(d, 1, t, y, x, &ev[1]);
    return ev[1].tendon_force_N - ev[0].tendon_force_N;
}

int sim_rhs(double t, const double *y, double *yd, void *user)
{
    sim_data *d = user;
    /* The common case first: a free block moving (what sim_block_position
     * and sim_block_velocity return then, without their tests). */
    const int free_block = d->opt->motion == TOW_MOTION_FREE && d->phase == PHASE_FREE;
    double x = free_block ? y[IX] : sim_block_position(d, t, y);
    double v = free_block ? y[IV] : sim_block_velocity(d, y);
    tow_muscle_eval ev[2];
    for (int i = 0; i < 2; i++) {
        sim_eval_muscle(d, i, t, y, x, &ev[i]);
        yd[IA(i)] = ev[i].activation_dot;
        yd[IL(i)] = ev[i].fiber_length_dot;
    }
    double F1 = ev[0].tendon_force_N, F2 = ev[1].tendon_force_N;
    d->rhs_cached = 1;
    d->rhs_x_m = x;
    d->rhs_fiber_length_norm[0] = y[IL(0)];
    d->rhs_fiber_length_norm[1] = y[IL(1)];
    d->rhs_tendon_force_N[0] = F1;
    d->rhs_tendon_force_N[1] = F2;
    /* A value that is no number any more belongs to one muscle's state: the
     * solver may retry a smaller step; if the run fails, the driver knows
     * whose state it was (tow_sim_result.failure_blame). One sum is checked
     * on the hot path; it is not finite when any term is not. */
    if (!isfinite(yd[IA(0)] + yd[IL(0)] + F1 + yd[IA(1)] + yd[IL(1)] + F2)) {
        for (int i = 0; i < 2; i++)
            if (!(isfinite(yd[IA(i)]) && isfinite(yd[IL(i)]) && isfinite(ev[i].tendon_force_N))) {
                d->nonfinite_side = 1 + i;
                return 1;
            }
    }
    yd[IX] = free_block ? y[IV] : (d->opt->motion == TOW_MOTION_SPEED ? d->opt->speed_m_s : 0.0);
    yd[IV] = free_block ? (F2 - F1) / TOW_BLOCK_MASS_KG : 0.0;
    yd[IXINT] = x;
    if (d->nstate == NSTATE_WORK) {
        yd[IW1] = -F1 * v; /* muscle 1 pulls toward -x */
        yd[IW2] = F2 * v;
    }
    return 0;
}
