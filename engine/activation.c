/* activation.c - the integral of a muscle's activation over a time window.
 *
 * For the instructors' optional rule `activation_integral` (docs/rules.md):
 * the rules limit the excitation integral, but because tau_act < tau_deact a
 * fast on/off excitation holds activation well above its mean excitation.
 * Activation depends only on the excitation and its own state (SPEC 2.2: no
 * mechanics), so it is integrated alone: the state (a, integral of a) from
 * a = 0 at t = 0 (the start of every match), with SUNDIALS ARKODE through
 * integrator.h like every integration of the engine, stopping at every
 * excitation point so no step straddles a step function's jump. */
#include "tow_model.h"

#include "integrator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct {
    const tow_muscle *m;        /* the muscle (read only) */
    double from_s;              /* start of the current stop interval */
    int segment;                /* excitation cursor (speed only) */
} act_data;

/* a' from the excitation as a right limit at the interval's start and a
 * left limit inside it, as the match simulation reads it; (integral)' = a. */
static int act_rhs(double t, const double *y, double *yd, void *user)
{
    act_data *d = user;
    double u = tow_muscle_excitation_from(d->m, t, t > d->from_s, &d->segment);
    yd[0] = tow_activation_dot(d->m, u, y[0]);
    yd[1] = y[0];
    return isfinite(yd[0]) ? 0 : 1;
}

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

int tow_muscle_activation_integral(const tow_muscle *m, double t0, double t1, double rtol,
                                   double *integral, tow_diag_list *diag)
{
    *integral = NAN;
    if (!(t1 > t0) || t0 < 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "activation integral: the window must be "
                     "within the match, from t >= 0, and not empty");
        return -1;
    }
    if (!m->has_excitation) {       /* excitation 0: activation stays 0 */
        *integral = 0.0;
        return 0;
    }
    /* Stop times: every excitation point inside (0, t1), and t0, t1. */
    const tow_function *f = &m->excitation;
    double *stops = malloc(((size_t)f->n + 2) * sizeof *stops);
    tow_integrator *it = tow_integ_create(TOW_SOLVER_ERK, 2, 0);
    if (!stops || !it) {
        free(stops);
        tow_integ_free(it);
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "out of memory");
        return -1;
    }
    int ns = 0;
    for (int i = 0; i < f->n; i++)
        if (f->x[i] > 0.0 && f->x[i] < t1)
            stops[ns++] = f->x[i];
    stops[ns++] = t0;
    stops[ns++] = t1;
    qsort(stops, (size_t)ns, sizeof *stops, cmp_double);

    act_data d = {m, 0.0, 0};
    double *y = tow_integ_state(it);
    y[0] = 0.0;
    y[1] = 0.0;
    double atol[2] = {rtol * 1e-2, rtol * 1e-2};
    int rc = tow_integ_start(it, 0.0, rtol, atol, 1000000, 0.0, act_rhs, NULL, &d);
    double t = 0.0, at_t0 = 0.0;
    for (int k = 0; rc >= 0 && k < ns; k++) {
        double stop = stops[k];
        if (stop > t) {
            rc = tow_integ_set_stop_time(it, stop);
            if (rc >= 0)
                rc = tow_integ_advance(it, stop, &t);
            if (rc >= 0 && t < stop)
                rc = -1;
        }
        if (rc < 0)
            break;
        if (stop == t0)
            at_t0 = y[1];
        /* Restart at the stop: the excitation may jump there. */
        d.from_s = t;
        if (k + 1 < ns)
            rc = tow_integ_restart(it, t);
    }
    if (rc < 0) {
        char name[64];
        tow_integ_flag_name(it, rc, name, sizeof name);
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "activation integral of '%s' failed at t = "
                     "%g s (%s: %s)", m->name, t, name, tow_integ_message(it));
    } else {
        *integral = y[1] - at_t0;
    }
    free(stops);
    tow_integ_free(it);
    return rc < 0 ? -1 : 0;
}
