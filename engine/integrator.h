/* integrator.h - the ODE solvers behind the simulation (private to engine/).
 *
 * A thin interface over two SUNDIALS integrators, so the driver in sim.c is
 * written once and the integrator is chosen by measurement (README,
 * "Performance"): ARKODE's explicit Cash-Karp 5(4) (ERKStep) and CVODE's
 * BDF with a dense direct solver. Both give root finding, stop times and
 * dense output; every SUNDIALS return code is passed back for the caller to
 * report by name. An integrator is created once and restarted for each run,
 * so a workspace reused across matches allocates nothing per match. */
#ifndef TOW_INTEGRATOR_H
#define TOW_INTEGRATOR_H

#include "tow_sim.h"

typedef int (*tow_integ_rhs)(double t, const double *y, double *ydot, void *user);
typedef int (*tow_integ_roots)(double t, const double *y, double *g, void *user);

typedef struct tow_integrator tow_integrator;

/* Result of tow_integ_advance (negative values are SUNDIALS error codes). */
enum { TOW_INTEG_OK = 0, TOW_INTEG_TSTOP = 1, TOW_INTEG_ROOT = 2 };

/* A solver for n states and nroots root functions; NULL when out of memory. */
tow_integrator *tow_integ_create(tow_solver_kind kind, int n, int nroots);
void tow_integ_free(tow_integrator *it);

/* The state vector the solver integrates (n values, owned by the solver). */
double *tow_integ_state(tow_integrator *it);

/* Start a run at t0 from the current state: (re)initialize, tolerances
 * (rtol and one absolute tolerance per state), step limit, the largest step
 * size (0: none), callbacks. The step and evaluation counters start from
 * zero. */
int tow_integ_start(tow_integrator *it, double t0, double rtol, const double *atol,
                    long max_steps, double max_step, tow_integ_rhs rhs,
                    tow_integ_roots roots, void *user);

/* ERK only (BDF ignores it): the step-size controller, ARKODE's adaptivity
 * method 0-5 with its generic parameters, or -1 for ERKStep's own default
 * (which no ERKStepSetAdaptivityMethod call restores: method 0 there takes
 * the generic parameters). Set once per solver (a call with the method it
 * has returns at once): a solver keeps it (tow_integ_controller says which). */
int tow_integ_set_controller(tow_integrator *it, int method);
int tow_integ_controller(const tow_integrator *it);

/* Restart at t from the current state (after a jump or a mode change). */
int tow_integ_restart(tow_integrator *it, double t);

int tow_integ_set_stop_time(tow_integrator *it, double t_stop);
int tow_integ_set_root_directions(tow_integrator *it, int *directions);

/* Integrate toward tout (never past the stop time); *t_reached is where it
 * stopped; the state is updated. Returns TOW_INTEG_* or a negative code. */
int tow_integ_advance(tow_integrator *it, double tout, double *t_reached);

/* Take one internal step toward tout (SUNDIALS' one-step mode): *t_reached
 * is the end of that step, a root or the stop time, whichever comes first;
 * the state is updated. The solvers take the very steps tow_integ_advance
 * takes toward the same tout (both apply the stop time to the next step
 * after every step), so a caller that looks between steps (dense output)
 * gets the result of one that does not, bit for bit. */
int tow_integ_step(tow_integrator *it, double tout, double *t_reached);

/* Most steps the next tow_integ_advance may take (mxstep). */
int tow_integ_set_max_steps(tow_integrator *it, long max_steps);

/* Dense output: the solver's interpolant of the last step at t (within that
 * step) into y_out (n values). Reads only; the integration is untouched. */
int tow_integ_dense(tow_integrator *it, double t, double *y_out);

/* The state whose weighted local error estimate was largest in the last
 * step attempted (what stopped a failing run), or -1 if none is known. */
int tow_integ_worst_component(tow_integrator *it);

/* After TOW_INTEG_ROOT: found[i] != 0 for each root function that fired. */
int tow_integ_roots_found(tow_integrator *it, int *found);

/* Steps and right-hand-side evaluations since tow_integ_start. */
void tow_integ_stats(tow_integrator *it, long *steps, long *rhs_evals);

/* Name of a return code (e.g. "CV_CONV_FAILURE") into buf, and SUNDIALS'
 * last message. */
void tow_integ_flag_name(const tow_integrator *it, int flag, char *buf, size_t size);
const char *tow_integ_message(const tow_integrator *it);

#endif
