/* engine_fixture.h - muscles built in code for the engine tests, so the
 * physics is tested without the reader. */
#ifndef TOW_ENGINE_FIXTURE_H
#define TOW_ENGINE_FIXTURE_H

#include "tow.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* A model-7 muscle with the default curves and the given excitation points
 * (n may be 0: no excitation). */
static inline void fixture_muscle(tow_muscle *m, const char *name, double F0, double l0,
                                  double lsT, double alpha_deg, double vmax, double tau_act,
                                  double tau_deact, tow_fn_kind kind, const double *t,
                                  const double *u, int n)
{
    memset(m, 0, sizeof *m);
    snprintf(m->name, sizeof m->name, "%s", name);
    m->model_number = 7;
    m->activation = TOW_ACTIVATION_MODEL7;
    m->max_force_N = F0;
    m->optimal_fiber_length_m = l0;
    m->tendon_slack_length_m = lsT;
    m->pennation_angle_rad = alpha_deg * M_PI / 180.0;
    m->timescale_s = 1.0 / vmax;
    m->tau_act_s = tau_act;
    m->tau_deact_s = tau_deact;
    m->damping_norm = 0.1;
    tow_default_tendon_curve(&m->tendon_curve);
    tow_default_active_curve(&m->active_curve);
    m->passive_kind = TOW_PASSIVE_BUILTIN;
    if (n > 0) {
        tow_function_init(&m->excitation, kind, TOW_EXTEND_HOLD, t, u, n);
        m->has_excitation = 1;
    }
    tow_muscle_update_derived(m);
}

/* The house muscle of the rules: 350 N, 0.1 m, 0.2 m, 0 deg, vmax 5, on at 0.5 s. */
static inline void fixture_house(tow_muscle *m, const char *name)
{
    static const double t[] = {0.0, 0.5}, u[] = {0.0, 1.0};
    fixture_muscle(m, name, 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, 2);
}

#endif
