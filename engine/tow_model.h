/* tow_model.h - the immutable muscle model (SPEC section 2).
 *
 * Built once from a parsed description (tow_msl_muscle) and never changed by
 * a simulation, so one model can be shared by many matches and threads.
 * Everything is SI or normalized as its name says; derived constants are
 * computed here so the right-hand side does no repeated work. */
#ifndef TOW_MODEL_H
#define TOW_MODEL_H

#include "tow_diag.h"
#include "tow_function.h"
#include "tow_msl.h"

#define TOW_NAME_MAX 128

/* Fixed constants of the model (SPEC section 2). */
#define TOW_FV_KV          0.15   /* Hill curve shape, shortening side */
#define TOW_FV_FMAX        1.4    /* eccentric force plateau */
#define TOW_COS_ALPHA_MIN  0.1    /* pennation never beyond acos(0.1) */
#define TOW_FIBER_MIN_NORM 0.01   /* absolute floor of the normalized fiber length */
#define TOW_DEFAULT_DAMPING 0.1
#define TOW_EXCITATION_MIN 0.0   /* the excitation used is clamped to [MIN, MAX] (SPEC 3) */
#define TOW_EXCITATION_MAX 1.0

/* An excitation value clamped to [TOW_EXCITATION_MIN, TOW_EXCITATION_MAX]:
 * the one clamp the lookups and the simulator's piece shortcut share. */
static inline double tow_excitation_clamp(double u)
{
    return u < TOW_EXCITATION_MIN ? TOW_EXCITATION_MIN : u > TOW_EXCITATION_MAX ? TOW_EXCITATION_MAX : u;
}

typedef enum {
    TOW_ACTIVATION_MODEL7 = 7,  /* lab eq. 1-2: tau_act / tau_deact */
    TOW_ACTIVATION_MODEL4 = 4   /* Pipeline model 4: activation1 / activation2 over tau_c */
} tow_activation_kind;

typedef enum {
    TOW_PASSIVE_BUILTIN = 0,    /* model 4's exp(8 (l - 1)) / e^4 */
    TOW_PASSIVE_CURVE   = 1     /* the file's passive force-length curve */
} tow_passive_kind;

typedef struct {
    char name[TOW_NAME_MAX];        /* muscle name from the file */
    int model_number;               /* muscle_model as given (4 or 7) */
    tow_activation_kind activation; /* which activation law */

    /* Architecture (design variables). */
    double max_force_N;             /* F0 */
    double optimal_fiber_length_m;  /* l0 */
    double tendon_slack_length_m;   /* lsT */
    double pennation_angle_rad;     /* alpha0 at optimal fiber length */
    double timescale_s;             /* tau_c = 1/vmax */
    double tau_act_s;               /* activation time constant (model 7) */
    double tau_deact_s;             /* deactivation time constant (model 7) */
    double activation1;             /* c1 (model 4) */
    double activation2;             /* c2 (model 4) */
    double damping_norm;            /* d, normalized parallel damping */

    /* Curves, in normalized units. */
    tow_function tendon_curve;      /* fT(strain) -> tendon force / F0 */
    tow_function active_curve;      /* fAL(fiber length / l0) -> force / F0 */
    tow_passive_kind passive_kind;  /* where FP comes from when passive force is on */
    tow_function passive_curve;     /* used when passive_kind == TOW_PASSIVE_CURVE */

    /* Excitation u(t), held at its ends (clamping to [0,1] is done at use). */
    int has_excitation;             /* 0: excitation is 0 throughout */
    tow_function excitation;        /* the excitation function of time */

    /* Derived constants (computed by tow_model_build). */
    double thickness_norm;          /* h = sin(alpha0): fiber thickness / l0 */
    double fiber_length_min_norm;   /* l~min = max(0.01, h / sin(acos 0.1)) */
    double tendon_slack_norm;       /* l~sT = lsT / l0 */
    /* Reciprocals, so the right-hand side multiplies instead of dividing
     * (a division costs as much as a dozen multiplications). */
    double inv_optimal_fiber_length_per_m; /* 1 / l0 */
    double inv_tendon_slack_norm;   /* 1 / l~sT */
    double inv_timescale_per_s;     /* 1 / tau_c = vmax, in l0 per second */
    double inv_tau_deact_per_s;     /* 1 / tau_deact (model 7) */
    double inv_damping_norm;        /* 1 / d */
} tow_muscle;

/* Build a model from a parsed muscle. Units converted (degrees -> radians),
 * defaults applied (default SIMM curves, damping 0.1), and anything the model
 * cannot use refused with file:line in diag (missing parameter, unsupported
 * model, gcv_spline, excitation over a generalized coordinate, timescale and
 * max_contraction_velocity that disagree, non-positive lengths...). Returns 0
 * or -1. The model owns copies of everything; the parsed muscle can be freed. */
int tow_model_build(const tow_msl_muscle *src, tow_muscle *out, tow_diag_list *diag);

/* Do max_contraction_velocity vmax and timescale tau_c say the same thing
 * (vmax tau_c = 1 within 1e-9)? The builder and the rules check both ask
 * this (rule vmax_consistency), so they cannot disagree. */
int tow_vmax_agrees(double vmax_per_s, double timescale_s);
#define TOW_VMAX_AGREEMENT_REL 1e-9

/* Deep copy (e.g. to vary one parameter in a sweep). 0 or -1. */
int tow_muscle_copy(tow_muscle *dst, const tow_muscle *src);

/* Recompute the derived constants after changing an architecture field. */
void tow_muscle_update_derived(tow_muscle *m);

void tow_muscle_free(tow_muscle *m);

/* SIMM's default curves (SPEC section 2). */
int tow_default_tendon_curve(tow_function *out);
int tow_default_active_curve(tow_function *out);
extern const double tow_default_tendon_x[], tow_default_tendon_y[];
extern const double tow_default_active_x[], tow_default_active_y[];
extern const int tow_default_tendon_n, tow_default_active_n;

/* ---- Physics: pure functions of the state (engine/muscle.c). ---- */

/* Everything the model computes for one muscle at one instant. */
typedef struct {
    double excitation;          /* u, clamped to [0, 1] */
    double activation_dot;      /* da/dt, 1/s */
    double tendon_strain;       /* e = (l~T - l~sT) / l~sT */
    double tendon_force_norm;   /* FT~ */
    double tendon_force_N;      /* FT~ F0, the force on the block */
    double active_fl_norm;      /* FA~ = max(0, fAL(l~)) */
    double passive_force_norm;  /* FP~ (0 when passive force is off) */
    double fiber_velocity_free_norm; /* v~ from the force-velocity inverse alone */
    double fiber_velocity_norm; /* v~ in l0 / tau_c: the above, 0 when the fiber
                                   is at its floor and would shorten (SPEC 2.3) */
    double fiber_length_dot;    /* dl~/dt = v~ / tau_c, 1/s */
} tow_muscle_eval;

/* Activation derivative for excitation u (already clamped) and activation a. */
double tow_activation_dot(const tow_muscle *m, double u, double a);

/* Activation in closed form while the excitation u is held constant (a
 * step excitation between its points). Both activation laws are then
 * a' = (u - a) k with k constant: a approaches u monotonically and never
 * crosses it, so it stays on the branch (u > a or not) it started on, and
 * a(t0 + dt) = u + (a0 - u) exp(-k dt) exactly.
 * tow_activation_rate gives k, 1/s, for the branch of a0; tow_activation_after
 * gives a(t0 + dt), written as a0 + (a0 - u) expm1(-k dt) so that dt = 0
 * returns a0 itself and short times keep every digit. */
double tow_activation_rate(const tow_muscle *m, double u, double a0);
double tow_activation_after(double u, double a0, double rate_per_s, double dt_s);

/* When a linear excitation u0 + s t (t from 0, not clamped: inside one
 * linear piece) first meets the activation that starts at a0, s: where a'
 * changes branch (a kink the solver must not straddle, sim_next_kink).
 * Exact, from the closed-form solution of the branch a0 starts on. INFINITY
 * when they never meet (moving apart, s = 0, u0 = a0); NAN where the branch
 * has no such closed form (model 4 rising), when the caller must estimate. */
double tow_activation_meets_ramp(const tow_muscle *m, double u0, double slope_per_s, double a0);

/* Cosine of pennation at normalized fiber length (constant thickness, floor 0.1). */
double tow_cos_pennation(const tow_muscle *m, double fiber_length_norm);

/* Normalized tendon force for a musculotendon length and fiber length. */
double tow_tendon_force_norm(const tow_muscle *m, double mt_length_m,
                             double fiber_length_norm);

/* Passive fiber force FP~ at l~ (model 4 exponential or the file's curve). */
double tow_passive_force_norm(const tow_muscle *m, double fiber_length_norm);

/* Solve F = A g(v) + d v for v (closed form of SPEC 2.7). */
double tow_fiber_velocity_norm(double force_norm, double active_norm, double damping_norm);

/* Hill curve g(v) of SPEC 2.7 (for tests and plots). */
double tow_force_velocity_g(double v_norm);

/* Where the last lookups landed in one muscle's curves (segment indices,
 * see tow_function_eval_from). Mutable, so it lives in the caller's
 * simulation data, one per muscle and run, never in the shared model; it
 * only saves searches and never changes a value. Start with zeros. */
typedef struct {
    int excitation;             /* segment of the excitation u(t) */
    int tendon;                 /* segment of the tendon curve fT(strain) */
    int active;                 /* segment of the active force-length curve */
    int passive;                /* segment of the passive curve (when used) */
} tow_muscle_cursor;

/* All of the above for excitation u (clamped, from tow_muscle_excitation),
 * musculotendon length lMT, activation a and normalized fiber length;
 * passive_on selects FP~. cursor may be NULL. */
void tow_muscle_evaluate(const tow_muscle *m, double excitation, double mt_length_m,
                         double activation, double fiber_length_norm, int passive_on,
                         tow_muscle_cursor *cursor, tow_muscle_eval *out);

/* Excitation at time t, clamped to [0, 1] (0 without an excitation). */
double tow_muscle_excitation(const tow_muscle *m, double t);

/* The same with a cursor (NULL allowed); left_limit asks for the value just
 * before t, which differs only where a step excitation jumps. */
double tow_muscle_excitation_from(const tow_muscle *m, double t, int left_limit, int *segment);

/* Initial fiber length (SPEC 2.9): static equilibrium at zero activation. */
double tow_initial_fiber_length_norm(const tow_muscle *m, double mt_length_m, int passive_on);

/* Integral of the activation over [t0, t1] (0 <= t0 < t1), activation
 * starting from 0 at t = 0 as in every match, integrated alone (it does not
 * depend on the mechanics) with SUNDIALS at rtol (engine/activation.c).
 * 0, or -1 with the reason in diag. */
int tow_muscle_activation_integral(const tow_muscle *m, double t0, double t1, double rtol,
                                   double *integral, tow_diag_list *diag);

/* Integral of the clamped excitation over [t0, t1]. */
double tow_muscle_excitation_integral(const tow_muscle *m, double t0, double t1);

/* 1 when the muscle, from the initial state of SPEC 2.9 with its path held
 * at mt_length_m, pulls with exactly zero tendon force until duration_s:
 * passive force off, and its fiber (tendon at slack) cannot shorten because
 * it is held at its floor, has no active force at that length (FA~ = 0), or
 * has no excitation before duration_s. Two such muscles on a block at rest
 * leave it at rest: x(t) = 0 is then the exact solution, not a numerical
 * one, a tie with no numerical error to bound. Pure. */
int tow_muscle_never_pulls(const tow_muscle *m, double mt_length_m, int passive_on,
                           double duration_s);

#endif
