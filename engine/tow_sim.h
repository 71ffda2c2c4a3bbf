/* tow_sim.h - the mechanical system and its integration (SPEC section 1).
 *
 * A 20 kg block between two rigid supports, pulled by muscle 1 (left) and
 * muscle 2 (right), integrated with SUNDIALS CVODE. The simulation reads the
 * immutable tow_muscle models and writes only its own tow_sim_result. */
#ifndef TOW_SIM_H
#define TOW_SIM_H

#include "tow_diag.h"
#include "tow_model.h"
#include "tow_plot.h"

/* The mechanical system (SPEC section 1). */
#define TOW_BLOCK_MASS_KG      20.0
#define TOW_PATH_LENGTH_M      0.3    /* each muscle path with the block centred */
#define TOW_SUPPORT_GAP_M      0.3    /* |x| at which a block face meets a support */

typedef enum {
    TOW_MOTION_FREE  = 0,       /* m x'' = F2 - F1 with rigid supports */
    TOW_MOTION_FIXED = 1,       /* x = x0 (isometric) */
    TOW_MOTION_SPEED = 2        /* x = x0 + v t (isokinetic) */
} tow_motion_kind;

typedef enum {
    TOW_SOLVER_ERK = 0,         /* ARKODE ERKStep, Cash-Karp 5(4): the default (fastest
                                   at the required accuracy, README "Performance") */
    TOW_SOLVER_BDF = 1          /* CVODE BDF with a dense direct linear solver */
} tow_solver_kind;

typedef struct {
    tow_motion_kind motion;     /* free, fixed or constant speed */
    double start_m;             /* x0: initial (or fixed) block position */
    double speed_m_s;           /* v for TOW_MOTION_SPEED */
    double duration_s;          /* simulated time, from t = 0 */
    int passive_on;             /* 1: passive fiber force FP~ on; 0: off (tournament rules) */
    double rtol;                /* CVODE relative tolerance */
    double atol_x_m;            /* absolute tolerance on block position (other states scaled from it) */
    double sample_interval_s;   /* trajectory sample spacing; 0 = no trajectory */
    long max_steps;             /* solver step limit for the whole run (0: the default,
                                   100,000); reaching it fails the run */
    tow_solver_kind solver;     /* which SUNDIALS integrator */
    int track_work;             /* 1: integrate each tendon's work on the block (two more
                                   states; tow_sample.work_J and result.work_J) */
    int erk_controller;         /* ERK's step-size controller: 0 the default, ARKODE's
                                   explicit Gustafsson controller (bench_controller's
                                   accuracy sweep, docs/sundials.md); 1 ERKStep's own
                                   default (a PI with ERKStep's parameters: before issue
                                   27); 2 + an ARKODE adaptivity method with its generic
                                   parameters: 2 PID, 3 PI, 4 I, 5 explicit Gustafsson
                                   (= 0), 6 implicit Gustafsson, 7 ImEx Gustafsson */
} tow_sim_options;

/* Defaults: free motion from x = 0 for 1 s, passive on, tolerances from the
 * convergence study in README, 1 ms samples. */
void tow_sim_options_default(tow_sim_options *opt);

/* One sample of the trajectory: the columns of a .mot row. */
typedef struct {
    double time_s;
    double x_m, x_dot_m_s;
    double excitation[2];       /* per side (0 = muscle 1, 1 = muscle 2) */
    double activation[2];
    double activation_dot[2];   /* 1/s */
    double fiber_length_m[2];
    double tendon_force_N[2];
    double work_J[2];           /* work done on the block so far by each tendon */
} tow_sample;

typedef struct {
    int count, capacity;
    tow_sample *rows;           /* strictly increasing time (owned) */
} tow_trajectory;

/* Which muscle's state stopped a failed run (tow_sim_result.failure_blame). */
typedef enum {
    TOW_BLAME_NONE = 0,         /* no failure, or nothing points at one muscle (the block) */
    TOW_BLAME_MUSCLE1 = 1,      /* muscle 1's fiber or activation: its floor events, a
                                   non-finite value, or the largest local error */
    TOW_BLAME_MUSCLE2 = 2       /* the same for muscle 2 */
} tow_sim_blame;

typedef struct {
    int ok;                     /* 1 if the integration reached duration_s */
    char failure[256];          /* when !ok: the CVODE return code by name and where */
    tow_sim_blame failure_blame; /* when !ok: whose state caused the failure */
    double x_final_m;           /* x at the end (the match decider) */
    double x_dot_final_m_s;     /* block velocity at the end */
    double x_integral_m_s;      /* integral of x over the run (tie-break 1) */
    double excitation_integral[2]; /* integral of clamped excitation per side */
    double peak_force_N[2];     /* largest tendon force per side, N, over the samples, the
                                   breakpoints and the end of every solver step */
    double final_force_N[2];    /* tendon force at the end */
    double work_J[2];           /* work done on the block by each tendon (with track_work) */
    int support_hits;           /* times the block met a support */
    long steps;                 /* solver steps, summed over restarts */
    long rhs_evals;             /* right-hand-side evaluations, incl. Jacobian differencing */
    long restarts;              /* solver restarts (excitation jumps, impacts, releases,
                                   floor; not the kinks of a continuous excitation) */
    long events;                /* of which mode changes: impacts, releases, a fiber
                                   reaching or leaving its floor */
    tow_trajectory trajectory;  /* samples (empty when sample_interval_s == 0) */
} tow_sim_result;

/* Solver memory kept between simulations (one per thread): reusing it
 * means a match allocates nothing but its result. */
typedef struct tow_sim_workspace tow_sim_workspace;
tow_sim_workspace *tow_sim_workspace_create(void);
void tow_sim_workspace_free(tow_sim_workspace *ws);

/* tow_simulate with a workspace (not shared between threads). */
int tow_simulate_in(tow_sim_workspace *ws, const tow_muscle *muscle1,
                    const tow_muscle *muscle2, const tow_sim_options *opt,
                    tow_sim_result *result, tow_diag_list *diag);

/* Run one simulation. Either muscle may be NULL (absent: no force). Returns 0
 * when the run finished; -1 when CVODE failed (result->ok = 0, failure says
 * why, diag holds the same as an error). Every SUNDIALS return code is checked. */
int tow_simulate(const tow_muscle *muscle1, const tow_muscle *muscle2,
                 const tow_sim_options *opt, tow_sim_result *result,
                 tow_diag_list *diag);

void tow_sim_result_free(tow_sim_result *r);

/* ---- Motion files (engine/motion.c): OpenSim Storage text, SPEC section 6. ---- */

/* A trajectory as .mot text (caller frees; NULL when out of memory), with
 * the columns below. */
/* The muscles' names as the columns of a .mot file begin (NAME_activation):
 * the names, with _left and _right when both are equal. Either may be NULL
 * (then its prefix is left alone). */
void tow_mot_column_prefixes(const char *n1, const char *n2, char p1[TOW_NAME_MAX + 8],
                             char p2[TOW_NAME_MAX + 8]);

/* The tug of war as an OpenSim 4 model (osim.c): ground with the two
 * supports 0.7 m apart, the 20 kg block on a SliderJoint whose coordinate
 * is `x` (the .mot files' column), left (muscle 1) and right (muscle 2)
 * as Schutte1993Muscle_Deprecated named as the .mot columns name them
 * (tow_mot_column_prefixes), with their parameters, curves and the path
 * points the engine gives them. right may be NULL (one muscle). Caller
 * frees; NULL when out of memory. */
char *tow_osim_text(const tow_muscle *left, const tow_muscle *right);

char *tow_mot_text(const char *title, const tow_trajectory *traj, const char *name1,
                   const char *name2);

/* The same with each muscle's optimal fiber length l0 (m) as a header line
 * PREFIX_optimal_fiber_length=VALUE before endheader (OpenSim's Storage
 * reader skips key=value lines it does not know), so a reader (`tow view`)
 * can show fiber length over l0. A NAN or non-positive l0 writes no line;
 * the columns are those of tow_mot_text, byte for byte. extra_header (may
 * be NULL): more header lines, each "key=value\n", after those and before
 * endheader (how the motion was run, say). */
char *tow_mot_text_l0(const char *title, const tow_trajectory *traj, const char *name1,
                      const char *name2, double l0_1_m, double l0_2_m,
                      const char *extra_header);

/* Write a trajectory as .mot with columns time, x, x_dot, then per present
 * muscle NAME_excitation, NAME_activation, NAME_activation_dot,
 * NAME_fiber_length, NAME_force. Equal names get suffixes _left / _right.
 * Written atomically (util's writer), replacing path. Returns 0 or -1 (diag
 * says why). A caller that must not replace a user's file checks first. */
int tow_mot_write(const char *path, const char *title, const tow_trajectory *traj,
                  const char *name1, const char *name2, tow_diag_list *diag);

/* A motion file read back: column names and a row-major table. */
typedef struct {
    char *title;                /* first line (owned) */
    int column_count;
    char **columns;             /* (owned) */
    int row_count;
    double *values;             /* row_count x column_count (owned) */
    int in_degrees;             /* inDegrees=yes */
    int header_count;           /* header lines between the name line and endheader */
    char **header;              /* those lines as written, without the newline (owned) */
} tow_mot_table;

#define TOW_MOT_MAX_FILE_BYTES (1024L * 1024 * 1024)  /* largest motion file read, bytes */
int tow_mot_read(const char *path, tow_mot_table *out, tow_diag_list *diag);
int tow_mot_column(const tow_mot_table *t, const char *name); /* index or -1 */
void tow_mot_free(tow_mot_table *t);

/* A motion file as a tug of war to watch (`tow view`): its rows as a
 * trajectory and which side each muscle is on. The muscles are the column
 * prefixes NAME of NAME_force (with NAME_activation and NAME_fiber_length;
 * NAME_excitation and NAME_activation_dot when present), in column order:
 * two muscles are sides 0 (left, muscle 1) and 1 (right, muscle 2); one
 * muscle is side 1, the right, as the lab's isometric and isokinetic runs
 * put it. time and x are required, x_dot is optional; an absent quantity
 * is 0. */
typedef struct {
    tow_trajectory trajectory;  /* every row of the file, in its order (owned) */
    int present[2];             /* 1 when side s (0 left, 1 right) has a muscle */
    char name[2][TOW_NAME_MAX + 8]; /* its column prefix ("" when absent) */
    char title[256];            /* the file's name line */
    double optimal_fiber_length_m[2]; /* side s's l0 from the header line
                                   NAME_optimal_fiber_length=VALUE, m; NAN when the file
                                   has none (files not written by tow) */
} tow_motion;

/* Read path as a motion to watch. 0, or -1 with diag saying why (not a
 * Storage file, no time or x column, no muscle, time not increasing). */
int tow_mot_read_motion(const char *path, tow_motion *out, tow_diag_list *diag);
void tow_motion_free(tow_motion *m);

/* `tow plot`: read the motion files paths[0 .. n-1] (at most
 * PLOT_COLUMNS_MAX_TABLES) and plot their columns against time
 * (plot_columns, engine/mot_plot.c) as PREFIX.png and PREFIX.svg. prefix:
 * the name given (a trailing .png or .svg is taken off), or NULL for the
 * first file without .mot or .sto (FILE_overlay for several); the name used
 * goes to prefix_out. force: replace existing files, else keep them as
 * numbered backups. Returns 0, 1 or 2 as plot_columns (2 also for a file
 * that cannot be read or holds nothing to plot), after printing why. */
int tow_mot_plot(const char *const *paths, int n, const plot_columns_options *o,
                 const char *prefix, int force, char *prefix_out, size_t size,
                 plot_columns_size *out);

/* The same figure as name at dest (e.g. a file in an output folder). */
int tow_mot_plot_to(const char *const *paths, int n, const plot_columns_options *o,
                    const plot_dest *dest, const char *name, plot_columns_size *out);

#endif
