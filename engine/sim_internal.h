/* sim_internal.h - what the parts of the simulator share (private to engine/).
 *
 *   sim.c             the driver: initial state, stop intervals, solver steps,
 *                     dense-output samples, the result, the workspace
 *   sim_system.c      the system at (t, y): the block, both muscles, the right-hand side
 *   sim_modes.c       contact modes: the supports and the fiber floors, their roots
 *   sim_excitation.c  breakpoints of both excitations, merged once per run, and
 *                     the excitation window of each stop interval
 *   sim_mirror.c      the canonical orientation of a pair and its mirror image
 *
 * State vector (free or prescribed motion alike):
 *   0 x (m)   1 x_dot (m/s)   2 integral of x (m s)
 *   3 + 2i activation of muscle i   4 + 2i normalized fiber length of muscle i
 *   7, 8 work of muscle 1 and 2 on the block (J), with track_work only
 * Absent muscles keep their slots (constant zeros) so indices stay fixed. */
#ifndef TOW_SIM_INTERNAL_H
#define TOW_SIM_INTERNAL_H

#include "integrator.h"
#include "tow_sim.h"

enum { IX = 0, IV = 1, IXINT = 2, IM = 3, IW1 = 7, IW2 = 8 };
#define NSTATE_CORE 7   /* x, x_dot, integral of x, two (activation, fiber length) */
#define NSTATE_WORK 9   /* ... and the two tendons' work (track_work) */
#define IA(i) (IM + 2 * (i))
#define IL(i) (IM + 2 * (i) + 1)
#define NROOTS 6        /* 0, 1: the supports; 2-5: the fiber floors (sim_modes.c) */

#define TOW_MIN_INTERVAL_S 1e-10 /* shortest stop interval, s */

typedef enum {
    PHASE_FREE = 0,         /* block moving (or free to move) */
    PHASE_AT_LEFT = 1,      /* resting against the left support, x = -gap */
    PHASE_AT_RIGHT = 2      /* resting against the right support, x = +gap */
} block_phase;

/* Event sources, for counting and for naming the side a failure belongs to. */
enum { SOURCE_SUPPORT = 0, SOURCE_FLOOR1 = 1, SOURCE_FLOOR2 = 2, SOURCE_COUNT = 3 };

/* Mutable per-run data; the muscle models are only read. */
typedef struct {
    int nstate;                     /* NSTATE_CORE or NSTATE_WORK */
    const tow_muscle *muscle[2];    /* NULL when a side has no muscle */
    const tow_sim_options *opt;     /* the run's options */
    block_phase phase;              /* the block's contact mode */
    int fiber_at_floor[2];          /* 1 while muscle i's fiber is held at l~min */
    double floor_offset_norm[2];    /* a quarter of the spacing of doubles just above
                                       l~min: keeps the floor's root function off zero */
    double support_offset_m;        /* the same for the supports at |x| = gap, m */
    double excitation_from_s[2];    /* muscle i's excitation is read at times clamped */
    double excitation_to_s[2];      /* to [from, to]: the stop interval (begin_interval) */
    int excitation_held[2];         /* 1: it is constant on (from, to] */
    double excitation_inside[2];    /* that constant (clamped excitation, unitless) */
    int excitation_has_piece[2];    /* 1: on (from, to] it is one piece of its function */
    tow_fn_piece excitation_piece[2]; /* that piece (tow_function_piece_on), unclamped */
    int next_point[2];              /* index of muscle i's first excitation point after the
                                       current interval's start (cursor; only moves on) */
    double peak_force_N[2];         /* largest tendon force at the solver's steps so far */
    tow_muscle_cursor cursor[2];    /* muscle i's curve segments last looked up (speed only) */
    int nonfinite_side;             /* 1 + muscle index whose evaluation gave a non-finite
                                       value during the current solver call, 0 none */
    long events_by_source[SOURCE_COUNT]; /* mode changes so far, per source */
    /* The tendon forces of the last right-hand side evaluation, for the
     * root functions (the solvers evaluate both at the end of a step, at
     * the same (t, y)). A tendon force is a function of the block position
     * and the fiber length alone, so those are the key. */
    int rhs_cached;                 /* 1 when the fields below hold an evaluation */
    double rhs_x_m;                 /* the block position it was made at, m */
    double rhs_fiber_length_norm[2]; /* the fiber lengths, normalized by l0 */
    double rhs_tendon_force_N[2];   /* the tendon forces it computed, N */
} sim_data;

/* ---- sim_system.c ---- */

/* Block position and velocity the muscles see: prescribed, pinned or the state. */
double sim_block_position(const sim_data *d, double t, const double *y);
double sim_block_velocity(const sim_data *d, const double *y);

/* Muscle i at (t, x) with activation a and normalized fiber length l; the
 * fiber velocity is 0 while the fiber is held at its floor. A side without
 * a muscle evaluates to zeros. */
void sim_eval_muscle_at(sim_data *d, int i, double t, double x, double a, double l,
                        tow_muscle_eval *ev);

/* The same with a and l from the state y. */
void sim_eval_muscle(sim_data *d, int i, double t, const double *y, double x,
                     tow_muscle_eval *ev);

/* Muscle i's excitation as the right-hand side reads it at t in the current
 * stop interval (clamped to the interval's window: right limit at its
 * start, left limit inside), unitless; 0 without a muscle. */
double sim_excitation_seen(sim_data *d, int i, double t);

/* F2 - F1 at (t, y), N: positive pulls the block right. */
double sim_net_force_N(sim_data *d, double t, const double *y);

/* The right-hand side (tow_integ_rhs). Returns 1 (recoverable) when a
 * muscle's values are not finite, naming it in nonfinite_side. */
int sim_rhs(double t, const double *y, double *ydot, void *user);

/* ---- sim_modes.c ---- */

/* Offsets of the root functions for the models and supports of d. */
void sim_modes_init(sim_data *d);

/* The root functions (tow_integ_roots). */
int sim_roots(double t, const double *y, double *g, void *user);

/* Root directions for the current modes. */
int sim_set_root_directions(tow_integrator *it, const sim_data *d);

/* A root was found at t: change modes (and the state, e.g. the velocity
 * after an impact). Returns the number of mode changes (0: none, no restart
 * needed), or -1 when the root information cannot be read. */
int sim_handle_root(sim_data *d, tow_integrator *it, double t, double *y, tow_sim_result *r);

/* At a restart: put every mode in agreement with the state by the same
 * entry and exit conditions the roots use. Returns the number of changes. */
int sim_refresh_modes(sim_data *d, double t, double *y, tow_sim_result *r);

/* ---- sim_excitation.c ---- */

/* Buffers for the breakpoints, kept by the workspace (grown as needed, so
 * a match allocates nothing once its thread has played one like it). */
typedef struct {
    double *side_s[2];              /* each muscle's breakpoint times, in order, s */
    int side_capacity[2];           /* entries allocated there */
    double *merged_s;               /* both merged, then T: the run's stop times, s */
    int merged_capacity;            /* entries allocated there */
} sim_breaks;

/* Breakpoints in (0, T) of both excitations (sim_excitation.c), merged, those
 * closer than TOW_MIN_INTERVAL_S merged into one, then T, into
 * b->merged_s. Returns the count, or -1 when out of memory. Linear in the
 * points. */
int sim_breakpoints(const tow_muscle *m[2], double T, sim_breaks *b);

/* Start the stop interval [t_start, t_stop]: where each excitation is read.
 * Intervals must come in order: the point cursors only move forward. */
void sim_begin_interval(sim_data *d, double t_start, double t_stop);

/* The earliest time in (t, t_stop) where a linear excitation piece is
 * predicted to meet its muscle's activation (an activation kink), among
 * the muscles with done[i] == 0; *which is that muscle. t_stop (and *which
 * -1) when none is. */
double sim_next_kink(sim_data *d, double t, const double *y, double t_stop, const int done[2],
                     int *which);

/* ---- sim_mirror.c ---- */

/* The simulation of (m1, m2) in the orientation asked for (sim.c). */
int sim_simulate_oriented(tow_sim_workspace *ws, const tow_muscle *m1, const tow_muscle *m2,
                          const tow_sim_options *opt, tow_sim_result *r, tow_diag_list *diag);

#endif
