/* sim_modes.c - contact modes: the block against a support, a fiber at its
 * floor (SPEC 1 and 2.3), each a mode with an entry and an exit condition.
 *
 * Both are written so that no event can fire twice at one state: every
 * root function starts a mode a finite distance from zero, on the side the
 * mode belongs to, and only a real change of the state brings it back.
 *
 * Fiber floor of muscle i (l = l~min while held, v~ = 0):
 *   entry  the fiber reaches its floor while the force-velocity inverse at
 *          the floor would shorten it (v_free(l~min) <= 0), seen by either
 *          of two roots: g = l - l~min + q falls through 0 (at least one
 *          rounding step below the floor; q, a quarter of the spacing of
 *          doubles there, keeps g off zero), or g = max(l - l~min + q,
 *          v_free(l)) falls through 0 (below the floor, the inverse turns
 *          to shortening). Then l := l~min, held. The first alone can see a
 *          fiber that dips below its floor while rising (within rounding),
 *          which is no entry; the second alone misses a fiber whose step
 *          lands below the floor where pennation's cosine floor pushes it
 *          back up (the adversarial search found one 3.3 % below its floor
 *          and 2e-3 m of error from it).
 *   exit   g = v_free(l~min) - V_REL rises through 0: the inverse asks for
 *          lengthening at V_REL = 1e-12 l0/tau_c or faster.
 *   After an exit both entry functions start at q or V_REL, above zero;
 *   after an entry v_free(l~min) <= 0, so the exit function starts at
 *   -V_REL or less. Leaving and coming back needs v_free at the floor to
 *   travel from >= V_REL to <= 0: a fiber hovering on its floor within
 *   rounding, or moved by activations and forces too small to lift it by a
 *   rounding step, causes no event (at most a root return that changes
 *   nothing). Holding a fiber whose v_free is in (0, V_REL) changes its
 *   tendon force by less than 24 V_REL F0 (the slope of the Hill curve at 0
 *   is 23.6), under 2e-8 N for any legal muscle.
 *
 * Block at the left support (the right one mirrors it):
 *   entry  g = x + gap + q_x falls through 0: the face one rounding step
 *          into the support. Then x := -gap, x' := 0 (perfectly inelastic),
 *          resting while F2 - F1 <= F_REL (it presses or cannot pull off).
 *   exit   g = F2 - F1 - F_REL rises through 0, F_REL = 1e-9 N.
 *   After an exit g_entry = q_x > 0 and the block accelerates away.
 *
 * With the offsets no root function is ever exactly zero where its mode
 * changes, so the solvers never switch one off ("root found at and very
 * near t") or miss a crossing from zero. */
#include "sim_internal.h"

#include <math.h>

#define V_REL_NORM 1e-12   /* fiber leaves its floor at v_free >= this, l0/tau_c */
#define F_REL_N    1e-9    /* block leaves a support at a net pull >= this, N */

/* A quarter of the spacing of doubles just above v (v > 0): below any
 * difference two nearby doubles can have, so v' - v + offset is never 0. */
static double quarter_spacing(double v) { return 0.25 * (nextafter(v, INFINITY) - v); }

void sim_modes_init(sim_data *d)
{
    d->support_offset_m = quarter_spacing(TOW_SUPPORT_GAP_M);
    for (int i = 0; i < 2; i++)
        d->floor_offset_norm[i] = d->muscle[i] ? quarter_spacing(d->muscle[i]->fiber_length_min_norm)
                                               : 0.0;
}

/* v_free of muscle i with its fiber at length l, the rest from y. */
static double free_velocity(sim_data *d, int i, double t, const double *y, double l)
{
    tow_muscle_eval ev;
    sim_eval_muscle_at(d, i, t, sim_block_position(d, t, y), y[IA(i)], l, &ev);
    return ev.fiber_velocity_free_norm;
}

int sim_roots(double t, const double *y, double *g, void *user)
{
    sim_data *d = user;
    const double gap = TOW_SUPPORT_GAP_M;
    double x = sim_block_position(d, t, y);
    if (d->opt->motion != TOW_MOTION_FREE) {
        g[0] = g[1] = 1.0;
    } else if (d->phase == PHASE_FREE) {
        g[0] = y[IX] + gap + d->support_offset_m;
        g[1] = gap - y[IX] + d->support_offset_m;
    } else {
        double F = sim_net_force_N(d, t, y);
        g[0] = d->phase == PHASE_AT_LEFT ? F - F_REL_N : F + F_REL_N;
        g[1] = 1.0;
    }
    for (int i = 0; i < 2; i++) {
        const tow_muscle *m = d->muscle[i];
        if (!m) {
            g[2 + i] = g[4 + i] = 1.0;
            continue;
        }
        /* The solvers call this at the end of every accepted step (and at
         * root-finding points), so it is where the peak tendon force is
         * tracked, the same with or without a trajectory. */
        double mt = i == 0 ? TOW_PATH_LENGTH_M + x : TOW_PATH_LENGTH_M - x;
        /* The last right-hand side evaluation's force when it was made at
         * this block position and fiber length (the solvers evaluate the
         * right-hand side at the end of each step, then the roots there):
         * the same function of the same numbers, so the same bits. */
        double F = d->rhs_cached && d->rhs_x_m == x && d->rhs_fiber_length_norm[i] == y[IL(i)]
                       ? d->rhs_tendon_force_N[i]
                       : tow_tendon_force_norm(m, mt, y[IL(i)]) * m->max_force_N;
        if (F > d->peak_force_N[i])
            d->peak_force_N[i] = F;
        if (d->fiber_at_floor[i]) {
            g[2 + i] = free_velocity(d, i, t, y, y[IL(i)]) - V_REL_NORM;
            g[4 + i] = 1.0;
        } else {
            /* max(l - l~min + q, v_free): v_free is needed only at or below
             * the floor, where the first term is not positive; above it the
             * first term alone has the same sign, and the function stays
             * continuous wherever it changes sign. */
            double above = y[IL(i)] - m->fiber_length_min_norm + d->floor_offset_norm[i];
            g[2 + i] = above;
            if (above > 0.0) {
                g[4 + i] = above;
            } else {
                double v = free_velocity(d, i, t, y, y[IL(i)]);
                g[4 + i] = v > above ? v : above;
            }
        }
        if (!isfinite(g[2 + i]) || !isfinite(g[4 + i]) || !isfinite(F)) {
            d->nonfinite_side = 1 + i;
            return -1;
        }
    }
    return isfinite(g[0]) && isfinite(g[1]) ? 0 : -1;
}

int sim_set_root_directions(tow_integrator *it, const sim_data *d)
{
    int dir[NROOTS] = {-1, -1, -1, -1, -1, -1};
    if (d->phase == PHASE_AT_LEFT) dir[0] = +1;
    if (d->phase == PHASE_AT_RIGHT) dir[0] = -1;
    for (int i = 0; i < 2; i++)
        dir[2 + i] = d->fiber_at_floor[i] ? +1 : -1;
    return tow_integ_set_root_directions(it, dir);
}

/* Muscle i's fiber reached its floor: held there, exactly at l~min, if the
 * inverse at the floor would shorten it. Returns 1 when it was put on its
 * floor, 0 when it is rising (a dip within rounding: nothing changes). */
static int enter_floor(sim_data *d, int i, double t, double *y)
{
    const double l_min = d->muscle[i]->fiber_length_min_norm;
    if (free_velocity(d, i, t, y, l_min) > 0.0)
        return 0;
    y[IL(i)] = l_min;
    d->fiber_at_floor[i] = 1;
    d->events_by_source[SOURCE_FLOOR1 + i]++;
    return 1;
}

/* The block meets a support: it stops there, and rests unless the net
 * force already pulls it off (then it leaves from rest). */
static void impact(sim_data *d, int left, double t, double *y, tow_sim_result *r)
{
    r->support_hits++;
    d->events_by_source[SOURCE_SUPPORT]++;
    y[IX] = left ? -TOW_SUPPORT_GAP_M : TOW_SUPPORT_GAP_M;
    y[IV] = 0.0; /* perfectly inelastic */
    d->phase = left ? PHASE_AT_LEFT : PHASE_AT_RIGHT;
    double F = sim_net_force_N(d, t, y);
    if ((left && F > F_REL_N) || (!left && F < -F_REL_N))
        d->phase = PHASE_FREE;
}

int sim_handle_root(sim_data *d, tow_integrator *it, double t, double *y, tow_sim_result *r)
{
    int found[NROOTS] = {0, 0, 0, 0, 0, 0};
    int changes = 0;
    if (tow_integ_roots_found(it, found) < 0)
        return -1;
    for (int i = 0; i < 2; i++) {
        if ((!found[2 + i] && !found[4 + i]) || !d->muscle[i])
            continue;
        if (d->fiber_at_floor[i]) {
            d->fiber_at_floor[i] = 0; /* the fiber lengthens again */
            d->events_by_source[SOURCE_FLOOR1 + i]++;
            changes++;
        } else {
            changes += enter_floor(d, i, t, y);
        }
    }
    if (found[0] || found[1]) {
        if (d->phase == PHASE_FREE) {
            impact(d, found[0] != 0, t, y, r);
        } else {
            d->phase = PHASE_FREE; /* the net force turned: the block leaves */
            d->events_by_source[SOURCE_SUPPORT]++;
        }
        changes++;
    }
    return changes;
}

int sim_refresh_modes(sim_data *d, double t, double *y, tow_sim_result *r)
{
    int changes = 0;
    for (int i = 0; i < 2; i++) {
        const tow_muscle *m = d->muscle[i];
        if (!m)
            continue;
        double l_min = m->fiber_length_min_norm;
        if (d->fiber_at_floor[i]) {
            if (free_velocity(d, i, t, y, l_min) >= V_REL_NORM) {
                d->fiber_at_floor[i] = 0;
                d->events_by_source[SOURCE_FLOOR1 + i]++;
                changes++;
            }
        } else if (y[IL(i)] <= l_min && free_velocity(d, i, t, y, l_min) <= 0.0) {
            /* At or below the floor and shortening (a path shorter than the
             * tendon at t = 0 starts here). */
            y[IL(i)] = l_min;
            d->fiber_at_floor[i] = 1;
            d->events_by_source[SOURCE_FLOOR1 + i]++;
            changes++;
        }
    }
    if (d->opt->motion != TOW_MOTION_FREE)
        return changes;
    const double gap = TOW_SUPPORT_GAP_M;
    if (d->phase == PHASE_FREE) {
        /* Only if a crossing was missed: treat it as the impact it was. */
        if (y[IX] + gap + d->support_offset_m < 0.0 || gap - y[IX] + d->support_offset_m < 0.0) {
            impact(d, y[IX] < 0.0, t, y, r);
            changes++;
        }
    } else {
        double F = sim_net_force_N(d, t, y);
        if ((d->phase == PHASE_AT_LEFT && F > F_REL_N) ||
            (d->phase == PHASE_AT_RIGHT && F < -F_REL_N)) {
            d->phase = PHASE_FREE;
            d->events_by_source[SOURCE_SUPPORT]++;
            changes++;
        }
    }
    return changes;
}
