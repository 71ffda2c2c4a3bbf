/* tow_experiment.h - the lab's exploration sweeps (sections VII-C.1, VII-C.2)
 * and the design report's sensitivity study, as orchestration on top of
 * tow_simulate. Nothing here prints or writes files: the command line
 * (cli/cmd_experiment.c) decides what to show and where.
 *
 * Ratio sweeps (Zajac 1989). For each tendon-to-fiber length ratio r the
 * base muscle is copied with l0 = sum / (1 + r) and lsT = sum - l0 (so
 * lsT / l0 = r and lsT + l0 = sum), its excitation replaced by full
 * excitation from t = 0, and it is run alone as muscle 2 (the right side,
 * the lab's muscle_2) with the block either held at x0 (isometric) or moving
 * at constant speed from x0 (isokinetic).
 *
 * Design sweeps. One design parameter of an entry is varied over a range and
 * each variant plays a match against an opponent under tournament
 * conditions (1 s, free block from x = 0, passive force off), the entry as
 * muscle 1 (left). Coupled quantities are kept as tow_sweep_apply says. */
#ifndef TOW_EXPERIMENT_H
#define TOW_EXPERIMENT_H

#include "tow_diag.h"
#include "tow_model.h"
#include "tow_sim.h"

/* ---- Ratio sweeps ------------------------------------------------------- */

/* The documented base muscle of the experiments when no file is given: the
 * house muscle's physiology, named muscle_2 as in the lab (so its .mot
 * columns are muscle_2_force, ...): model 7, F0 350 N, alpha0 0 deg,
 * tau_c 0.2 s (vmax 5 l0/s), tau_act 15 ms, tau_deact 50 ms, damping 0.1,
 * SIMM's default curves, model 4's built-in passive force; l0 0.1 m and
 * lsT 0.2 m (a ratio sweep replaces both). No excitation (a sweep sets it).
 * 0, or -1 when memory runs out. */
int tow_experiment_base_muscle(tow_muscle *out);

typedef struct {
    tow_motion_kind motion;     /* TOW_MOTION_FIXED (isometric) or TOW_MOTION_SPEED (isokinetic) */
    double start_m;             /* x0: fixed block position, or where the motion starts */
    double speed_m_s;           /* block speed for TOW_MOTION_SPEED (+ = to the right,
                                   which shortens muscle 2) */
    double sum_length_m;        /* lsT + l0, held for every ratio (lab: 0.3 m) */
    double duration_s;          /* the recorded run (lab: 1 s) */
    int passive_on;             /* 1: passive fiber force on (the model); 0: off (tournament) */
    double sample_interval_s;   /* trajectory spacing of the recorded run (> 0) */
    double settle_s;            /* isometric: first length of the settling run that finds the
                                   steady force; doubled until settled, up to settle_max_s */
    double settle_max_s;        /* isometric: longest settling run tried */
    double settle_rel_tol;      /* isometric: settled when the force changed by at most this
                                   fraction over the last 10 % of the settling run */
    double rtol;                /* solver relative tolerance of the recorded run */
    double atol_x_m;            /* solver absolute tolerance on x of the recorded run */
    double settle_rtol;         /* the same for the settling run: tighter, because at
                                   steady state the solver takes long steps and a stiff
                                   tendon turns fiber-length error into ~100x the force
                                   error (1e-8 gives ~1e-6 N/N of noise, 1e-10 ~1e-8) */
    double settle_atol_x_m;     /* absolute tolerance on x of the settling run */
} tow_ratio_options;

/* Lab defaults: isometric at x0 = 0 for 1 s, sum 0.3 m, passive on, 1 ms
 * samples, settling from 10 s up to 160 s to 1e-7 relative at rtol 1e-10,
 * the engine's default tolerances for the recorded run. Callers change motion, start and speed for isokinetic runs. */
void tow_ratio_options_default(tow_ratio_options *opt);

typedef struct {
    double ratio;               /* lsT / l0 */
    double optimal_fiber_length_m; /* l0 = sum / (1 + ratio) */
    double tendon_slack_length_m;  /* lsT = sum - l0 */
    double final_force_N;       /* tendon force at the end of the recorded run */
    double steady_force_N;      /* isometric: tendon force at the end of the settling run
                                   (the isometric equilibrium); isokinetic: NAN, the muscle
                                   keeps changing length so there is no steady state */
    double settle_time_s;       /* isometric: length of the settling run used; else 0 */
    int settled;                /* isometric: 1 when the settling criterion was met */
    double peak_force_N;        /* largest sampled tendon force of the recorded run */
    double peak_time_s;         /* when it occurred (first such sample) */
    /* The tendon force split into what the passive fiber carries, FP~(l~)
     * cos(alpha) F0 at the sample's fiber length, and the rest, the active
     * part (a FA~ g(v) and the damping d v, along the tendon). With passive
     * force on, a stretched fiber pulls from t = 0 before any activation: the
     * lab asks about the active force's timing, so the active part gets its
     * own peak and the isokinetic rise times refer to it. */
    double passive_start_N;     /* passive part at t = 0, N (0 with passive force off) */
    double passive_peak_N;      /* largest passive part in the run, N */
    double active_peak_force_N; /* largest active part, N */
    double active_peak_time_s;  /* when it occurred (first such sample), s */
    double rise_reference_N;    /* the force the rise times refer to: steady_force_N
                                   (isometric, the whole force) or active_peak_force_N
                                   (isokinetic, the active part) */
    double t50_s;               /* first time that force (whole or active) reaches 50 % of
                                   rise_reference_N, interpolated between samples; NAN if never */
    double t90_s;               /* the same for 90 % */
    tow_muscle muscle;          /* the muscle as simulated (owned) */
    tow_sim_result run;         /* the recorded run, muscle in slot 1 (owned) */
} tow_ratio_result;

/* Build the muscle of one ratio from base (deep copy; base is not changed):
 * l0 and lsT from sum and ratio, excitation replaced by a step to 1 at t = 0.
 * 0, or -1 with an error in diag (non-positive ratio or sum, no memory). */
int tow_ratio_muscle(const tow_muscle *base, double ratio, double sum_length_m,
                     tow_muscle *out, tow_diag_list *diag);

/* Run one ratio: the recorded run, and for isometric motion the settling run.
 * 0, or -1 (diag says why; *out is still safe to free). */
int tow_ratio_run(const tow_muscle *base, double ratio, const tow_ratio_options *opt,
                  tow_ratio_result *out, tow_diag_list *diag);

void tow_ratio_result_free(tow_ratio_result *r);

/* What the passive fiber carries in sample k of r's recorded run, along the
 * tendon, N: FP~(l~) cos(alpha) F0 (0 with passive force off); the tendon
 * force less this is the active part. */
double tow_ratio_passive_N(const tow_ratio_result *r, int passive_on, int k);

/* Why a run made no force on side (0 left, 1 right; peak below 1e-6 F0), as
 * a phrase for a figure ("no force: fiber starts at 2.00 l0, beyond the
 * force-length curve (0.40 to 1.62 l0), and never shortens into it"), into
 * buf; "" when it made force. */
void tow_ratio_zero_force_why(const tow_muscle *m, const tow_trajectory *tr, int side,
                              char *buf, size_t size);

/* First time the sampled tendon force of side (0 left, 1 right) reaches
 * level_N, linearly interpolated between the two samples around the
 * crossing; NAN when it never does. */
double tow_trajectory_time_to_force(const tow_trajectory *tr, int side, double level_N);

/* ---- Design sweeps ------------------------------------------------------ */

typedef enum {
    TOW_SWEEP_MAX_FORCE = 0,        /* F0, N; l0 scaled to keep F0 l0 (the volume) */
    TOW_SWEEP_OPTIMAL_FIBER_LENGTH, /* l0, m; F0 scaled to keep F0 l0 (the volume) */
    TOW_SWEEP_TENDON_SLACK_LENGTH,  /* lsT, m; nothing coupled */
    TOW_SWEEP_PENNATION_ANGLE,      /* alpha0, degrees; nothing coupled */
    TOW_SWEEP_TIMESCALE,            /* tau_c, s; F0 scaled to keep F0 vmax l0 (the power) */
    TOW_SWEEP_VMAX,                 /* vmax = 1/tau_c, l0/s; F0 scaled to keep the power */
    TOW_SWEEP_TAU_ACT,              /* tau_act, s; tau_deact kept */
    TOW_SWEEP_TAU_DEACT,            /* tau_deact, s; tau_act kept */
    TOW_SWEEP_PARAM_COUNT
} tow_sweep_param;

/* Parameter by its .msl keyword (max_force, optimal_fiber_length,
 * tendon_slack_length, pennation_angle, timescale, vmax or
 * max_contraction_velocity, activation_timeconstant,
 * deactivation_timeconstant); -1 when unknown. */
int tow_sweep_param_from_name(const char *name);
const char *tow_sweep_param_name(tow_sweep_param p);  /* the keyword */
const char *tow_sweep_param_unit(tow_sweep_param p);  /* "N", "m", "deg", "s", "l0/s" */

/* Set parameter p of m to value (in the unit above), keeping the coupled
 * quantity of the rules when coupled != 0:
 *   max_force, optimal_fiber_length  keep the volume (F0 l0) by scaling the other;
 *                                    F0 vmax l0, the power, is then kept too
 *   timescale, vmax                  keep the power F0 vmax l0 by scaling F0
 *                                    (the volume changes with it)
 *   the others                       have no coupled rule quantity
 * and recompute the derived constants. -1 with an error in diag when the
 * value cannot be used (non-positive length, force or time constant;
 * pennation outside [0, 90) degrees). */
int tow_sweep_apply(tow_muscle *m, tow_sweep_param p, double value, int coupled,
                    tow_diag_list *diag);

typedef struct {
    double value;               /* the parameter's value, in tow_sweep_param_unit */
    double max_force_N;         /* F0 of the variant (after coupling) */
    double optimal_fiber_length_m; /* l0 of the variant */
    double timescale_s;         /* tau_c of the variant */
    double x_final_m;           /* x(1 s) of the match, entry on the left */
    double margin_m;            /* -x_final_m: how far the block ended on the entry's side */
    double x_integral_m_s;      /* integral of x over the match (tie-break 1) */
} tow_sweep_point;

/* n values evenly from lo to hi (n = 1: lo alone); each variant of entry
 * (copied, entry unchanged) plays opponent with the simulation options sim
 * (the caller passes tournament conditions: tow_match_sim_options). points
 * has room for n. 0, or -1 (diag says why). */
int tow_sweep_run(const tow_muscle *entry, const tow_muscle *opponent,
                  const tow_sim_options *sim, tow_sweep_param p, double lo, double hi, int n,
                  int coupled, tow_sweep_point *points, tow_diag_list *diag);

#endif
