/* tow_match.h - one match and batches of matches (SPEC section 5).
 *
 * The one seam through which every match is played: a tournament, a
 * league, a qualifying pull, a design evaluation and a report all call
 * tow_match_play (one match) or tow_match_run_all (a batch). The physics is
 * the engine's (tow_simulate); this layer adds what makes a simulation a
 * match: the decision chain with its dead bands, the failure rule, the
 * certification replays, the mirror, the worker threads and the backend
 * that tow-mpi installs.
 *   match.c       one match: decide, mirror to the requested orientation
 *   match_runs.c  its simulations: the failure chain, the certification replays
 *   parallel.c    many independent matches on worker threads, results by index
 *
 * Determinism: a match result depends only on the two entries (never on
 * thread count, scheduling or which entry was asked for on the left), so every
 * output is byte-identical whatever --jobs is. */
#ifndef TOW_MATCH_H
#define TOW_MATCH_H

#include <stddef.h>
#include <stdint.h>

#include "tow.h"
#include "tow_entry.h"


/* ---- Rule constants of a match (SPEC section 5) ---- */

#define TOW_MATCH_DURATION_S       1.0    /* one second of pulling */
#define TOW_MATCH_TIE_X_M          1e-6   /* |x(1)| at or below this is a tie */
/* The tie-break quantities have dead bands too (SPEC 5): no difference a
 * student cannot see (a nanosecond trim of a step time, rounding noise)
 * may decide a match. Each band decides only when its quantity is certainly
 * outside it or certainly inside (tow_match_verdict_certain). */
#define TOW_MATCH_TIE_X_INTEGRAL_M_S 1e-6 /* |integral of x| at or below this: no side */
#define TOW_MATCH_TIE_EXCITATION_S 1e-6   /* excitation integrals that differ by this or
                                             less are equal */
#define TOW_MATCH_REPLAY_RTOL_FACTOR 0.01 /* a failed match is replayed at rtol times this */
#define TOW_MATCH_BDF_RTOL         1e-8   /* then with CVODE BDF at this rtol (where BDF was
                                             validated, README "Accuracy") */
/* Certification (issue 17): the a priori bound on |x(1) - the exact x(1)| of
 * one run at relative tolerance rtol that took N solver steps is
 * TOW_MATCH_BOUND_M_PER_RTOL_STEP * rtol * max(N, TOW_MATCH_BOUND_MIN_STEPS):
 * 1.35e-4 m at the default 3e-8 for an ordinary match (up to 300 steps).
 * The solvers control each step's error, so what a run gets wrong grows
 * with its steps (an entry with 999 excitation points takes 6,000 to 15,000):
 * the adversarial error searches' worst pair had 8.8e-4 m of error in 5,979
 * steps, 4.9 m per unit of rtol times steps, a third of this bound (README,
 * "Accuracy"). A verdict stands when every x(1) within the bound gives it;
 * otherwise the match is replayed at the next certification tolerance
 * (match_runs.c). */
#define TOW_MATCH_BOUND_M_PER_RTOL_STEP 15.0
#define TOW_MATCH_BOUND_MIN_STEPS  300    /* fewer steps count as this many */
#define TOW_MATCH_CERTIFY_RTOL_FIRST 1e-9 /* a match's first certification replay */
#define TOW_MATCH_CERTIFY_RTOL_1   1e-10  /* the next (the first of a ranked pull) */
#define TOW_MATCH_CERTIFY_RTOL_2   1e-12  /* the last: the reference tolerance */
#define TOW_MATCH_CERTIFY_MAX_STEPS 1000000 /* solver step limit of the replays */
#define TOW_MATCH_SAMPLE_S         0.001  /* trajectory sample spacing for .mot files, s */

#define TOW_BRACKET_ID_MAX         TOW_ENTRY_ID_MAX /* entry id buffer, bytes incl. NUL */
#define TOW_BRACKET_FILE_MAX       256    /* entry file name buffer, bytes incl. NUL */

/* ---- Entries ---- */

typedef struct {
    char id[TOW_BRACKET_ID_MAX];     /* output-safe identifier: [A-Za-z0-9._-] only, never
                                        starting with '.', unique within a run; from the file name */
    char file[TOW_BRACKET_FILE_MAX]; /* file name as found in the entries folder (display only;
                                        may hold any bytes: escape before showing) */
    char muscle_name[TOW_NAME_MAX];  /* name after beginmuscle (display only; untrusted) */
    int reference;                   /* 1 for the house muscle (qualifying pull only), else 0 */
    int seed;                        /* 1 = best; 0 until seeded */
    double qualifying_pull_m;        /* how far it pulled the block toward its own side at
                                        t = 1 s against the house muscle, m; NAN if not run */
    double qualifying_pull_bound_m;  /* bound on that pull's error after its certification
                                        replays, m (0 when exact or not run) */
    int lot_group;                   /* pull seeding: 1-based number of its group of equal
                                        pulls (within TOW_BRACKET_PULL_EQUAL_M) whose seeds
                                        were drawn by lot; 0 when its pull equals no other */
    int lot_among;                   /* the size of that group (0 when lot_group is 0) */
    char sha256[TOW_SHA256_HEX_SIZE];/* SHA-256 of the entry file's bytes as checked, 64 hex
                                        digits ("" when not known): provenance in the report */
    const tow_muscle *muscle;        /* the immutable model (not owned; shared by threads) */
} tow_bracket_entry;

/* The one way to make an entrant (match.c): id copied as given (the caller
 * makes it output-safe, e.g. tow_entry_make_id), file for display, the
 * model (not owned; NULL for one that does not play) and its muscle name,
 * sha256 of the bytes (NULL: not known, ""); not seeded, no qualifying pull
 * yet (NAN), not the reference (set reference = 1 for the house muscle). */
void tow_match_entrant(tow_bracket_entry *out, const char *id, const char *file,
                       const tow_muscle *muscle, const char *sha256);

/* ---- One match (match.c) ---- */

typedef enum {
    TOW_MATCH_TIEBREAK_NONE = 0,       /* decided by the side of x(1) */
    TOW_MATCH_TIEBREAK_X_INTEGRAL,     /* tie: the side the block spent more of the match on */
    TOW_MATCH_TIEBREAK_EXCITATION,     /* then: the smaller excitation integral */
    TOW_MATCH_TIEBREAK_SEED,           /* then: the better (lower) seed (in a seeded run equal
                                          pulls drew their seeds by lot); without seeds the
                                          smaller id */
    TOW_MATCH_TIEBREAK_FAILURE         /* no simulation finished; the side whose state
                                          stopped it lost (the failure rule) */
} tow_match_tiebreak;

/* The failure rule's verdict (docs/tournament.md, "Failure rule"). */
typedef enum {
    TOW_MATCH_SIMULATED = 0,           /* a simulation finished: x(1) decides */
    TOW_MATCH_FAILED_LEFT_LOSES,       /* every attempt failed; the left muscle's state
                                          (its floor events, a non-finite value, the largest
                                          local error) stopped it */
    TOW_MATCH_FAILED_RIGHT_LOSES,      /* the same for the right muscle */
    TOW_MATCH_FAILED_NO_SIDE           /* every attempt failed and no side's state is to
                                          blame: the better seed wins */
} tow_match_failure;

/* "none", "x_integral", "excitation_integral", "seed", "failure" (the results.json words). */
const char *tow_match_tiebreak_name(tow_match_tiebreak t);

/* Everything a match leaves behind, in the requested orientation: index 0 is
 * the left entry (muscle 1), index 1 the right entry (muscle 2). */
typedef struct {
    int ok;                          /* 1: simulated to t = 1 s (perhaps after a replay);
                                        0: every simulation failed, the failure rule decided */
    int replayed;                    /* 1 if the first simulation failed and it was run again
                                        (tighter tolerance, then CVODE BDF) */
    char *failure;                   /* why the simulation failed (first failure), NULL if it
                                        never did (owned) */
    tow_match_failure failure_rule;  /* TOW_MATCH_SIMULATED, or who the failure rule blamed */
    int runs;                        /* simulations played: 1, more for a replay or a
                                        certification */
    double decided_rtol;             /* relative tolerance of the run whose numbers decided;
                                        0 when the failure rule did */
    tow_solver_kind decided_solver;  /* its integrator */
    double x1_bound_m;               /* bound on |x1 - exact x(1)| for that run, m: the a priori
                                        tow_match_bound_m(rtol, its steps), or for a replay how
                                        far it moved x(1) from the looser run if that is more */
    double x_integral_bound_m_s;     /* the same for the x integral, m s (the excitation
                                        integrals need none: exact quadratures) */
    int certain;                     /* 1: every x(1) (and, for a tie, every x integral) within
                                        the bounds gives the same verdict; 0: the last
                                        certification tolerance decided without that */
    int exact_tie;                   /* 1: x(t) = 0 is the exact solution (the two entries
                                        build to the same physics, neither ever pulls, or the
                                        run stayed at x = 0 bit for bit): a certain tie from
                                        the first run, bounds 0 */
    double x1_m;                     /* block position at t = 1 s, m (+ = right); 0 on failure */
    double margin_m;                 /* |x1_m|, m */
    double x_dot1_m_s;               /* block velocity at t = 1 s, m/s */
    double x_integral_m_s;           /* integral of x over the match, m s (tie-break 1) */
    double excitation_integral_s[2]; /* integral of the clamped excitation per side, s (tie-break 2) */
    double peak_force_N[2];          /* largest tendon force per side, N */
    int support_hits;                /* times the block met a support */
    long steps;                      /* integrator steps, all runs */
    long events;                     /* mode changes (impacts, releases, a fiber reaching or
                                        leaving its floor), all runs */
    int winner_side;                 /* 0: left (muscle 1) won, 1: right won */
    tow_match_tiebreak tiebreak;     /* which rule decided */
    tow_trajectory trajectory;       /* samples, sides as above (empty without trajectory) */
} tow_match_result;

/* Simulation options of a tournament match: free motion from x = 0 for 1 s,
 * passive force off (the rules), the engine's default tolerances; samples
 * every TOW_MATCH_SAMPLE_S when with_trajectory, none otherwise. */
void tow_match_sim_options(tow_sim_options *opt, int with_trajectory);

/* Play one match. The engine simulates every pair in one canonical
 * orientation and mirrors it (tow_simulate), so swapping left and right
 * negates x1_m exactly and names the same winner. A failed simulation is
 * replayed at rtol * TOW_MATCH_REPLAY_RTOL_FACTOR, then with CVODE BDF; if
 * every attempt fails, the failure rule decides (failure_rule): the side
 * whose state stopped the simulation loses, or the better seed wins when no
 * side is to blame; x1 = 0, ok = 0, failure set. A verdict that is not
 * certain within the run's bound is replayed at TOW_MATCH_CERTIFY_RTOL_1,
 * then _2 (match_runs.c). Never fails itself: out is always decided (out of
 * memory only loses the trajectory). */
void tow_match_play(const tow_bracket_entry *left, const tow_bracket_entry *right,
                    int with_trajectory, tow_match_result *out);

/* tow_match_play, then at least `replays` certification replays (at most
 * 2: TOW_MATCH_CERTIFY_RTOL_1, _2) whatever its own verdict needs, unless
 * the tie is exact. For a number that must be known more precisely than the
 * match's verdict needs: the qualifying pulls, ranked against each other
 * (bracket/seeding.c). The same runs a match that needed them plays. */
void tow_match_play_replayed(const tow_bracket_entry *left, const tow_bracket_entry *right,
                             int with_trajectory, int replays, tow_match_result *out);

/* Apply the SPEC 5 decision chain to the numbers already in r (x1_m,
 * x_integral_m_s, excitation_integral_s, failure_rule) and the entries'
 * seeds: sets margin_m, winner_side and tiebreak. Pure; the unit tests call
 * it directly. */
void tow_match_decide(tow_match_result *r, const tow_bracket_entry *left,
                      const tow_bracket_entry *right);

/* The a priori bound on the x(1) error of one run at rtol that took steps
 * solver steps, m (see TOW_MATCH_BOUND_M_PER_RTOL_STEP). */
double tow_match_bound_m(double rtol, long steps);

/* 1 when every x(1) within x1_bound_m of x1_m gives the same verdict of
 * SPEC 5 (a win for one side, or a tie), and, for a certain tie, every x
 * integral within its bound the same first tie-break step (certainly
 * outside its dead band TOW_MATCH_TIE_X_INTEGRAL_M_S, or certainly inside).
 * The later steps need no bound: the excitation integrals are exact
 * quadratures of the clamped input (independent of the solver), the seeds
 * are integers. Pure. */
int tow_match_verdict_certain(double x1_m, double x1_bound_m, double x_integral_m_s,
                              double x_integral_bound_m_s);

/* Swap the orientation in place: negate x, velocity and x integral, exchange
 * every per-side value (also in the trajectory), flip winner_side. */
void tow_match_mirror(tow_match_result *r);

/* Keep only trajectory samples at multiples of interval_s (plus the last),
 * to embed a light copy in the page after the .mot is written. 0 or -1. */
int tow_match_thin_trajectory(tow_match_result *r, double interval_s);

/* How far the entry on `side` (0 left, 1 right) pulled the block toward its
 * own side at t = 1 s, m: -x1 for the left, +x1 for the right. A match the
 * failure rule decided against one side counts as the largest possible loss
 * for it (-TOW_SUPPORT_GAP_M) and win for the other, 0 when no side was
 * blamed, so a failure never earns league points or margin. */
double tow_match_pull_m(const tow_match_result *r, int side);

void tow_match_result_free(tow_match_result *r);

/* Free the calling thread's solver memory (matches keep one per thread). */
void tow_match_thread_done(void);

/* ---- Many matches in parallel (parallel.c) ---- */

/* How a batch plays one match; tow_match_play_fn is the real one, tests
 * pass synthetic ones. Must be thread-safe and fill *out completely. */
typedef void (*tow_match_fn)(const tow_bracket_entry *left, const tow_bracket_entry *right,
                             int with_trajectory, tow_match_result *out, void *ctx);

/* The tow_match_fn that calls tow_match_play (ctx unused). */
void tow_match_play_fn(const tow_bracket_entry *left, const tow_bracket_entry *right,
                       int with_trajectory, tow_match_result *out, void *ctx);

/* The tow_match_fn that calls tow_match_play_replayed; ctx points to the
 * int number of replays. */
void tow_match_play_replayed_fn(const tow_bracket_entry *left, const tow_bracket_entry *right,
                                int with_trajectory, tow_match_result *out, void *ctx);

typedef struct {
    const tow_bracket_entry *left;   /* muscle 1 */
    const tow_bracket_entry *right;  /* muscle 2 */
} tow_match_job;

/* Number of online processors (sysconf), at least 1: the --jobs default. */
int tow_match_default_threads(void);

/* Play jobs[0..n) on up to `threads` worker threads; out[i] receives the
 * result of jobs[i], whatever thread ran it, so the outcome cannot depend on
 * the thread count. Falls back to the calling thread if threads cannot be
 * started. Returns 0. With a batch backend installed (tow-mpi), the batch
 * goes to it instead (see below). */
int tow_match_run_all(const tow_match_job *jobs, int n, int threads, int with_trajectory,
                      tow_match_fn fn, void *ctx, tow_match_result *out);

/* The worker-thread pool itself, whatever backend is installed. */
int tow_match_run_local(const tow_match_job *jobs, int n, int threads, int with_trajectory,
                        tow_match_fn fn, void *ctx, tow_match_result *out);

/* ---- Where batches are played: a backend (tow-mpi's is mpi/) ----
 *
 * Every league, tournament, qualifying pull and design evaluation plays its
 * matches through tow_match_run_all, so that call is the one seam a
 * distributed program needs. A backend is installed once, before any batch,
 * by a program's main (plain tow installs none and plays on threads). Its
 * contract: every process of the program calls tow_match_run_all with the
 * same jobs in the same order (the same command on the same inputs), and
 * every process returns with out[i] holding the result of jobs[i], equal
 * bit for bit to what tow_match_run_local gives, except that a trajectory
 * is delivered to the root process only (the one that writes files). */
typedef struct {
    /* Play a batch, as tow_match_run_all. */
    int (*run_all)(void *self, const tow_match_job *jobs, int n, int threads,
                   int with_trajectory, tow_match_fn fn, void *ctx, tow_match_result *out);
    int (*is_root)(void *self);     /* 1 on the process that writes outputs and prints */
    int (*root_int)(void *self, int value); /* the root's value, returned on every process
                                               (collective) */
    void *self;                     /* the backend's state, passed back to both */
} tow_match_backend;

/* Install b (NULL: back to local threads). The struct must outlive its use. */
void tow_match_set_backend(const tow_match_backend *b);

/* 1 when this process writes outputs and prints them: always without a
 * backend, on one process of a distributed run. Consulted wherever a
 * command writes a file or a log line that every process would otherwise
 * write too (report/publish.c, the design's outputs). */
int tow_parallel_is_root(void);

/* The root's value of v, on every process (v itself without a backend).
 * For a decision only the root can make (whether the output folder could
 * be opened) that changes what the processes do next: they must keep
 * calling the same batches, so they all follow the root. Collective: every
 * process calls it at the same point. */
int tow_parallel_root_int(int v);

/* ---- One simulation as `tow simulate` runs it (simulate.c) ----
 * Not a match: any motion, one or two muscles from one or two files; two
 * entries run in tournament conditions by default, one file in the lab's
 * (tow_simulation_default_conditions). */

typedef struct {
    const char *files[2];       /* one .msl (one or two muscles) or two (one muscle each) */
    int file_count;
    int lone_left;              /* a single muscle goes left (muscle 1), else right */
    tow_sim_options sim;        /* motion, duration, passive force, tolerances, sampling */
} tow_simulation_options;

/* The engine's defaults (tow_sim_options_default), no files. */
void tow_simulation_defaults(tow_simulation_options *o);

/* The conditions a run takes when its caller did not choose passive force
 * (call it after the files are set): two entries play as a tournament match
 * does (passive force off, tow_match_sim_options), so a student testing an
 * entry against another sees the number the tournament will; one file keeps
 * the lab's (passive force on, as the model describes it). */
void tow_simulation_default_conditions(tow_simulation_options *o);

/* Which conditions a run has, for every output (terminal, JSON, .mot
 * header): "tournament" (passive force off) or "lab" (passive force on). */
const char *tow_simulation_conditions(const tow_simulation_options *o);

/* Options the engine cannot run (a duration, a tolerance not > 0, a negative
 * interval, a free block outside the supports): 0, or -1 with the message
 * (without the command's name) in msg. */
int tow_simulation_check(const tow_simulation_options *o, char *msg, size_t size);

typedef struct {
    tow_simulation_options opt; /* a copy of what was asked */
    tow_muscle *side[2];        /* muscle 1 (left) and muscle 2 (right), NULL when absent */
    tow_muscle *store[2];       /* the muscles of each file (owned) */
    int counts[2];              /* muscles in each file */
    tow_sim_result result;      /* the run (owned after tow_simulation_run) */
    int ran;                    /* 1 when result holds a run */
} tow_simulation;

/* Load the muscles through the entry pipeline without rules. 0, or -1
 * (diag: also a file with the wrong number of muscles, naming them).
 * Warnings go to diag as well. Free s in every case. */
int tow_simulation_load(tow_simulation *s, const tow_simulation_options *o,
                        tow_diag_list *diag);

/* Simulate. 0, or -1 (diag). */
int tow_simulation_run(tow_simulation *s, tow_diag_list *diag);

/* The summary as `tow simulate` prints it. */
void tow_simulation_text(const tow_simulation *s, FILE *out);

/* The summary as JSON (caller frees), or NULL when out of memory. */
char *tow_simulation_json(const tow_simulation *s);

/* The run as .mot text named after the muscles ("a_vs_b"); caller frees,
 * NULL when out of memory. */
char *tow_simulation_mot(const tow_simulation *s);

void tow_simulation_free(tow_simulation *s);

#endif
