/* sim.c - the tug-of-war system and its integration (tow_sim.h).
 *
 * The driver integrates interval by interval between the excitation
 * breakpoints (stop time, then restart, so no step straddles a jump) and
 * lets the solver's root finding place the events exactly: the block meeting
 * and leaving a support, a fiber reaching and leaving its floor. The solver
 * itself (ARKODE ERKStep or CVODE BDF) sits behind integrator.h; every return
 * code is checked and reported by name.
 *
 * State vector (free or prescribed motion alike):
 *   0 x (m)   1 x_dot (m/s)   2 integral of x (m s)
 *   3 + 2i activation of muscle i   4 + 2i normalized fiber length of muscle i
 *   7, 8 work of muscle 1 and 2 on the block (J), with track_work only
 * Absent muscles keep their slots (constant zeros) so indices stay fixed. */
#include "tow_sim.h"

#include "integrator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { IX = 0, IV = 1, IXINT = 2, IM = 3, IW1 = 7, IW2 = 8 };
#define NSTATE_CORE 7   /* x, x_dot, integral of x, two (activation, fiber length) */
#define NSTATE_WORK 9   /* ... and the two tendons' work (track_work) */
#define TOW_MIN_INTERVAL_S 1e-10 /* shortest stop interval */
#define TOW_MAX_RESTARTS 10000  /* events in one run before it is declared stuck */
/* Release thresholds. A root function that sits at exactly zero (a block at
 * rest between two slack tendons; a slack fiber at its floor with zero
 * activation) is switched off by CVODE and would miss the later crossing, so
 * the release functions are offset by amounts far below anything measurable. */
#define TOW_RELEASE_FORCE_N 1e-9        /* net force that pulls the block off a support */
#define TOW_RELEASE_VELOCITY_NORM 1e-12 /* fiber velocity that lifts a fiber off its floor */
#define IA(i) (IM + 2 * (i))
#define IL(i) (IM + 2 * (i) + 1)

typedef enum {
    PHASE_FREE = 0,         /* block moving (or free to move) */
    PHASE_AT_LEFT = 1,      /* resting against the left support, x = -gap */
    PHASE_AT_RIGHT = 2      /* resting against the right support, x = +gap */
} block_phase;

/* Mutable per-run data; the muscle models are only read. */
typedef struct {
    int nstate;                     /* NSTATE_CORE or NSTATE_WORK */
    const tow_muscle *muscle[2];    /* NULL when a side has no muscle */
    const tow_sim_options *opt;
    block_phase phase;
    int fiber_at_floor[2];          /* 1 while muscle i's fiber rests at l~min */
    double excitation_from_s[2];    /* muscle i's excitation is read at times clamped */
    double excitation_to_s[2];      /* to [from, to]: the stop interval (begin_interval) */
    int excitation_held[2];         /* 1: it is constant on (from, to] */
    double excitation_inside[2];    /* that constant */
    double peak_force_N[2];         /* largest tendon force at the solver's steps so far */
    tow_muscle_cursor cursor[2];    /* muscle i's curve segments last looked up (speed only) */
} sim_data;

void tow_sim_options_default(tow_sim_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->motion = TOW_MOTION_FREE;
    opt->duration_s = 1.0;
    opt->passive_on = 1;
    opt->rtol = 3e-8;       /* convergence study: README, "Accuracy" */
    opt->atol_x_m = 3e-10;
    opt->sample_interval_s = 0.001;
    opt->max_steps = 100000;
    opt->solver = TOW_SOLVER_ERK;
    opt->track_work = 0;
}

/* ---- Evaluation of the system at (t, y) -------------------------------- */

/* Block position the muscles see: prescribed, pinned, or the state. */
static double block_position(const sim_data *d, double t, const double *y)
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

static double block_velocity(const sim_data *d, const double *y)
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
static void eval_muscle(sim_data *d, int i, double t, const double *y, double x,
                        tow_muscle_eval *ev)
{
    const tow_muscle *m = d->muscle[i];
    if (!m) {
        memset(ev, 0, sizeof *ev);
        return;
    }
    double mt_length = i == 0 ? TOW_PATH_LENGTH_M + x : TOW_PATH_LENGTH_M - x;
    tow_muscle_cursor *cur = &d->cursor[i];
    double from = d->excitation_from_s[i], to = d->excitation_to_s[i];
    double te = t < from ? from : t > to ? to : t;
    int inside = te > from;
    double u = inside && d->excitation_held[i]
                   ? d->excitation_inside[i]
                   : tow_muscle_excitation_from(m, te, inside, &cur->excitation);
    tow_muscle_evaluate(m, u, mt_length, y[IA(i)], y[IL(i)], d->opt->passive_on, cur, ev);
    /* The fiber floor is a mode, entered and left at roots (see roots()),
     * so the right-hand side stays smooth within each step: clamping inside
     * it makes the Newton iteration chatter at tight tolerances. */
    ev->fiber_velocity_norm = d->fiber_at_floor[i] ? 0.0 : ev->fiber_velocity_free_norm;
    ev->fiber_length_dot = ev->fiber_velocity_norm * m->inv_timescale_per_s;
}

/* Start a stop interval [t_start, t_stop]: where each excitation is read.
 * Excitation points closer than TOW_MIN_INTERVAL_S to a breakpoint were
 * merged into it (breakpoints()); a jump 1e-10 s after the interval's start
 * or before the match's end would sit inside every step there, and no step
 * size passes the error test across it. So the excitation is read at times
 * clamped to [from, to]: from = the last point merged into the start, to =
 * the first point dropped before the end. That moves a jump by less than
 * 1e-10 s; without such points the window is the interval itself. A step
 * excitation (or none) is then constant on (from, to], and the right-hand
 * side takes that value without a lookup. */
static void begin_interval(sim_data *d, double t_start, double t_stop)
{
    for (int i = 0; i < 2; i++) {
        const tow_muscle *m = d->muscle[i];
        double from = t_start, to = t_stop;
        const tow_function *f = m && m->has_excitation ? &m->excitation : NULL;
        for (int k = 0; f && k < f->n; k++)
            if (f->x[k] > from && f->x[k] <= t_start + TOW_MIN_INTERVAL_S && f->x[k] < t_stop)
                from = f->x[k];
        for (int k = 0; f && k < f->n; k++)
            if (f->x[k] > from && f->x[k] < to && f->x[k] >= t_stop - TOW_MIN_INTERVAL_S)
                to = f->x[k];
        int held = m && (!f || f->kind == TOW_FN_STEP);
        for (int k = 0; f && k < f->n; k++)
            if (f->x[k] > from && f->x[k] < to)
                held = 0; /* not expected: every point is a breakpoint or merged */
        d->excitation_from_s[i] = from;
        d->excitation_to_s[i] = to;
        d->excitation_held[i] = held;
        d->excitation_inside[i] = m ? tow_muscle_excitation_from(m, to, 1, NULL) : 0.0;
    }
}

static int rhs(double t, const double *y, double *yd, void *user)
{
    sim_data *d = user;
    double x = block_position(d, t, y), v = block_velocity(d, y);
    tow_muscle_eval ev[2];
    for (int i = 0; i < 2; i++) {
        eval_muscle(d, i, t, y, x, &ev[i]);
        yd[IA(i)] = ev[i].activation_dot;
        yd[IL(i)] = ev[i].fiber_length_dot;
    }
    double F1 = ev[0].tendon_force_N, F2 = ev[1].tendon_force_N;
    int free_block = d->opt->motion == TOW_MOTION_FREE && d->phase == PHASE_FREE;
    yd[IX] = free_block ? y[IV] : (d->opt->motion == TOW_MOTION_SPEED ? d->opt->speed_m_s : 0.0);
    yd[IV] = free_block ? (F2 - F1) / TOW_BLOCK_MASS_KG : 0.0;
    yd[IXINT] = x;
    if (d->nstate == NSTATE_WORK) {
        yd[IW1] = -F1 * v; /* muscle 1 pulls toward -x */
        yd[IW2] = F2 * v;
    }
    return 0;
}

static double net_force_N(sim_data *d, double t, const double *y)
{
    double x = block_position(d, t, y);
    tow_muscle_eval ev[2];
    eval_muscle(d, 0, t, y, x, &ev[0]);
    eval_muscle(d, 1, t, y, x, &ev[1]);
    return ev[1].tendon_force_N - ev[0].tendon_force_N;
}

/* Root functions.
 * 0, 1 (free motion only): free block -> the faces meeting the supports;
 *       at a support -> the net force turning away from it (1 is inert).
 * 2, 3: muscle i's fiber -> reaching its floor l~min; at the floor -> the
 *       force-velocity inverse turning non-negative (the fiber lengthens). */
#define NROOTS 4
static int roots(double t, const double *y, double *g, void *user)
{
    sim_data *d = user;
    if (d->opt->motion != TOW_MOTION_FREE) {
        g[0] = g[1] = 1.0;
    } else if (d->phase == PHASE_FREE) {
        g[0] = y[IX] + TOW_SUPPORT_GAP_M;
        g[1] = TOW_SUPPORT_GAP_M - y[IX];
    } else if (d->phase == PHASE_AT_LEFT) {
        g[0] = net_force_N(d, t, y) - TOW_RELEASE_FORCE_N;
        g[1] = 1.0;
    } else {
        g[0] = net_force_N(d, t, y) + TOW_RELEASE_FORCE_N;
        g[1] = 1.0;
    }
    double x = block_position(d, t, y);
    for (int i = 0; i < 2; i++) {
        const tow_muscle *m = d->muscle[i];
        if (m) {
            /* The solvers call this at the end of every accepted step (and
             * at root-finding points), so it is where the peak tendon force
             * is tracked when no trajectory is sampled. */
            double mt = i == 0 ? TOW_PATH_LENGTH_M + x : TOW_PATH_LENGTH_M - x;
            double F = tow_tendon_force_norm(m, mt, y[IL(i)]) * m->max_force_N;
            if (F > d->peak_force_N[i])
                d->peak_force_N[i] = F;
        }
        if (!m) {
            g[2 + i] = 1.0;
        } else if (!d->fiber_at_floor[i]) {
            g[2 + i] = y[IL(i)] - m->fiber_length_min_norm;
        } else {
            tow_muscle_eval ev;
            eval_muscle(d, i, t, y, x, &ev);
            g[2 + i] = ev.fiber_velocity_free_norm - TOW_RELEASE_VELOCITY_NORM;
        }
    }
    return 0;
}

static int fail(tow_sim_result *r, tow_diag_list *diag, const tow_integrator *it,
                const char *what, int flag, double t)
{
    char name[64] = "no memory";
    if (flag && it)
        tow_integ_flag_name(it, flag, name, sizeof name);
    snprintf(r->failure, sizeof r->failure, "%s failed with %s at t = %.9g s", what, name, t);
    const char *msg = it ? tow_integ_message(it) : "";
    if (msg[0]) /* SUNDIALS' own words, after the code's name */
        snprintf(r->failure + strlen(r->failure), sizeof r->failure - strlen(r->failure),
                 " (%s)", msg);
    tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: %s", r->failure);
    r->ok = 0;
    return -1;
}

/* Breakpoints in (0, T): every excitation point time (steps jump there,
 * linear pieces kink, splines start and stop holding). Sorted, unique, then
 * T itself, in *buf (grown as needed and kept by the workspace, so a match
 * allocates nothing once its thread has played one like it). Returns the
 * count, or -1 when out of memory. */
static int breakpoints(const tow_muscle *m[2], double T, double **buf, int *cap)
{
    int need = 2;
    for (int i = 0; i < 2; i++)
        if (m[i] && m[i]->has_excitation)
            need += m[i]->excitation.n;
    if (need > *cap) {
        double *grown = realloc(*buf, (size_t)need * sizeof *grown);
        if (!grown)
            return -1;
        *buf = grown;
        *cap = need;
    }
    double *b = *buf;
    int n = 0;
    for (int i = 0; i < 2; i++)
        if (m[i] && m[i]->has_excitation)
            for (int k = 0; k < m[i]->excitation.n; k++) {
                double t = m[i]->excitation.x[k];
                if (t > 0.0 && t < T)
                    b[n++] = t;
            }
    /* insertion sort: a handful of points */
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && b[j] < b[j - 1]; j--) {
            double tmp = b[j]; b[j] = b[j - 1]; b[j - 1] = tmp;
        }
    /* Breakpoints closer than TOW_MIN_INTERVAL_S merge: CVODE cannot step
     * across a vanishing interval, and a value held that briefly moves
     * nothing measurably. The end T stands alone for the same reason. */
    int u = 0;
    for (int i = 0; i < n; i++)
        if ((u == 0 || b[i] > b[u - 1] + TOW_MIN_INTERVAL_S) && b[i] < T - TOW_MIN_INTERVAL_S)
            b[u++] = b[i];
    b[u++] = T;
    return u;
}

static int trajectory_push(tow_trajectory *tr, const tow_sample *s)
{
    if (tr->count == tr->capacity) {
        int cap = tr->capacity ? 2 * tr->capacity : 1024;
        tow_sample *rows = realloc(tr->rows, (size_t)cap * sizeof *rows);
        if (!rows)
            return -1;
        tr->rows = rows;
        tr->capacity = cap;
    }
    tr->rows[tr->count++] = *s;
    return 0;
}

/* Record one sample at (t, y) and update the peaks. */
static int record(sim_data *d, double t, const double *y, tow_sim_result *r, int keep)
{
    tow_sample s;
    memset(&s, 0, sizeof s);
    s.time_s = t;
    s.x_m = block_position(d, t, y);
    s.x_dot_m_s = block_velocity(d, y);
    for (int i = 0; i < 2; i++) {
        tow_muscle_eval ev;
        eval_muscle(d, i, t, y, s.x_m, &ev);
        if (!d->muscle[i])
            continue;
        s.excitation[i] = ev.excitation;
        s.activation[i] = y[IA(i)];
        s.activation_dot[i] = ev.activation_dot;
        s.fiber_length_m[i] = y[IL(i)] * d->muscle[i]->optimal_fiber_length_m;
        s.tendon_force_N[i] = ev.tendon_force_N;
        s.work_J[i] = d->nstate == NSTATE_WORK ? y[IW1 + i] : 0.0;
        if (ev.tendon_force_N > r->peak_force_N[i])
            r->peak_force_N[i] = ev.tendon_force_N;
    }
    if (!keep)
        return 0;
    if (r->trajectory.count > 0 && t <= r->trajectory.rows[r->trajectory.count - 1].time_s)
        r->trajectory.rows[r->trajectory.count - 1] = s; /* same instant: right limit wins */
    else if (trajectory_push(&r->trajectory, &s))
        return -1;
    return 0;
}

/* Root directions for the phase: free -> faces moving into the supports;
 * pinned left -> net force rising through 0; pinned right -> falling. */
static int set_phase_roots(tow_integrator *it, const sim_data *d)
{
    int dir[NROOTS] = {-1, -1, -1, -1};
    if (d->phase == PHASE_AT_LEFT) dir[0] = +1;
    if (d->phase == PHASE_AT_RIGHT) dir[0] = -1;
    for (int i = 0; i < 2; i++)
        dir[2 + i] = d->fiber_at_floor[i] ? +1 : -1;
    return tow_integ_set_root_directions(it, dir);
}

/* Decide whether muscle i's fiber sits at its floor at (t, y): at or below
 * l~min and about to shorten. Entering the floor puts it exactly there. */
static int update_floor(sim_data *d, int i, double t, double *y, int at_root)
{
    const tow_muscle *m = d->muscle[i];
    if (!m)
        return 0;
    int was = d->fiber_at_floor[i];
    d->fiber_at_floor[i] = 0;
    /* At its root the fiber has reached the floor, even if the located time
     * leaves it a hair above: a fiber creeping down at a tiny velocity sat
     * there and its root function stayed at zero ("root found at and very
     * near t"). Elsewhere only a fiber at the floor can be held there. */
    if (!at_root && y[IL(i)] > m->fiber_length_min_norm * (1.0 + 1e-12))
        return was;
    tow_muscle_eval ev;
    double l = y[IL(i)];
    y[IL(i)] = m->fiber_length_min_norm;
    eval_muscle(d, i, t, y, block_position(d, t, y), &ev);
    /* <= 0: a fiber resting at the floor with zero drive (a = 0 at t = 0)
     * must stay there once activation makes it want to shorten; the root
     * could not see that crossing, as it starts at exactly zero. */
    d->fiber_at_floor[i] = ev.fiber_velocity_free_norm <= TOW_RELEASE_VELOCITY_NORM;
    if (!d->fiber_at_floor[i])
        y[IL(i)] = l; /* not held: the state stays as integrated */
    /* A fiber left exactly on its floor keeps its root function at exactly
     * zero; the solver would stop with "root found at and very near t" on
     * the next step unless restarted (at a restart a zero root function is
     * merely switched off until it moves). */
    int on_floor_exactly = at_root && l == m->fiber_length_min_norm;
    return d->fiber_at_floor[i] != was || y[IL(i)] != l || on_floor_exactly;
}

/* At a restart where the excitations jump, the roots cannot see a mode
 * change (the root functions jump rather than cross): decide afresh. */
static void refresh_modes(sim_data *d, double t, double *y)
{
    for (int i = 0; i < 2; i++)
        (void)update_floor(d, i, t, y, 0);
    if (d->phase != PHASE_FREE) {
        double F = net_force_N(d, t, y);
        if ((d->phase == PHASE_AT_LEFT && F > TOW_RELEASE_FORCE_N) ||
            (d->phase == PHASE_AT_RIGHT && F < -TOW_RELEASE_FORCE_N))
            d->phase = PHASE_FREE;
    }
}

/* A root was found at t: impact on a support or release from it, a fiber
 * reaching or leaving its floor. Returns 1 when a mode or the state changed
 * (the solver must restart), 0 when the event changes nothing: a fiber
 * that meets its floor but is not shortening any more. Restarting there
 * anyway made a fiber that settles just above its floor chatter: one
 * restart per crossing, each a few ulps later than the last. */
static int handle_root(sim_data *d, tow_integrator *it, double t, double *y,
                       tow_sim_result *r)
{
    int found[NROOTS] = {0, 0, 0, 0};
    int changed = 0;
    if (tow_integ_roots_found(it, found) < 0)
        return 1;
    for (int i = 0; i < 2; i++)
        if (found[2 + i]) {
            if (d->fiber_at_floor[i]) {
                d->fiber_at_floor[i] = 0; /* the fiber lengthens again */
                changed = 1;
            } else {
                changed |= update_floor(d, i, t, y, 1);
            }
        }
    if (!found[0] && !found[1])
        return changed;
    changed = 1;
    if (d->phase == PHASE_FREE) {
        int left = found[0] != 0;
        r->support_hits++;
        y[IX] = left ? -TOW_SUPPORT_GAP_M : TOW_SUPPORT_GAP_M;
        y[IV] = 0.0; /* perfectly inelastic */
        d->phase = left ? PHASE_AT_LEFT : PHASE_AT_RIGHT;
        double F = net_force_N(d, t, y);
        /* It rests there only while the net force presses it on the support. */
        if ((left && F > TOW_RELEASE_FORCE_N) || (!left && F < -TOW_RELEASE_FORCE_N))
            d->phase = PHASE_FREE;
    } else if (found[0]) {
        d->phase = PHASE_FREE; /* the net force turned: the block leaves */
    }
    return changed;
}

/* ---- Workspaces ---------------------------------------------------------------- */

struct tow_sim_workspace {
    tow_integrator *integ[2][2];    /* [solver kind][track_work]: created on first use */
    double *breakpoint_s;           /* the run's stop times (see breakpoints()) */
    int breakpoint_capacity;        /* entries allocated there */
};

tow_sim_workspace *tow_sim_workspace_create(void) { return calloc(1, sizeof(tow_sim_workspace)); }

void tow_sim_workspace_free(tow_sim_workspace *ws)
{
    if (!ws)
        return;
    for (int k = 0; k < 2; k++)
        for (int w = 0; w < 2; w++)
            tow_integ_free(ws->integ[k][w]);
    free(ws->breakpoint_s);
    free(ws);
}

static int options_valid(const tow_sim_options *opt)
{
    return opt->duration_s > 0.0 && opt->rtol > 0.0 && opt->atol_x_m > 0.0 &&
           isfinite(opt->duration_s) && isfinite(opt->start_m) && isfinite(opt->speed_m_s) &&
           (opt->solver == TOW_SOLVER_ERK || opt->solver == TOW_SOLVER_BDF) &&
           !(opt->motion == TOW_MOTION_FREE && fabs(opt->start_m) > TOW_SUPPORT_GAP_M);
}

/* Initial state: block at x0 at rest (or at its prescribed speed), muscles
 * at zero activation with the fiber in static equilibrium (SPEC 2.9). */
static void initial_state(sim_data *d, double *y, tow_sim_result *r)
{
    const tow_sim_options *opt = d->opt;
    memset(y, 0, (size_t)d->nstate * sizeof *y);
    y[IX] = opt->start_m;
    y[IV] = opt->motion == TOW_MOTION_SPEED ? opt->speed_m_s : 0.0;
    for (int i = 0; i < 2; i++) {
        const tow_muscle *m = d->muscle[i];
        if (!m)
            continue;
        double x = block_position(d, 0.0, y);
        double mt = i == 0 ? TOW_PATH_LENGTH_M + x : TOW_PATH_LENGTH_M - x;
        y[IL(i)] = tow_initial_fiber_length_norm(m, mt, opt->passive_on);
        r->excitation_integral[i] = tow_muscle_excitation_integral(m, 0.0, opt->duration_s);
    }
}

/* Absolute tolerances scaled from the block's: a metre-scale position, a
 * unit-scale activation and normalized fiber length; the work (J) is a
 * by-product and gets a looser one. */
static void tolerances(const sim_data *d, double *atol)
{
    double a = d->opt->atol_x_m;
    atol[IX] = a;
    atol[IV] = a * 10.0;
    atol[IXINT] = a;
    for (int i = 0; i < 2; i++)
        atol[IA(i)] = atol[IL(i)] = a;
    if (d->nstate == NSTATE_WORK)
        atol[IW1] = atol[IW2] = a * 1e3;
}

static void finish(sim_data *d, const double *y, tow_sim_result *r)
{
    const tow_sim_options *opt = d->opt;
    const double T = opt->duration_s;
    r->ok = 1;
    r->x_final_m = block_position(d, T, y);
    r->x_dot_final_m_s = block_velocity(d, y);
    r->x_integral_m_s = y[IXINT];
    if (opt->motion == TOW_MOTION_SPEED) /* prescribed: the exact integral */
        r->x_integral_m_s = opt->start_m * T + 0.5 * opt->speed_m_s * T * T;
    else if (opt->motion == TOW_MOTION_FIXED)
        r->x_integral_m_s = opt->start_m * T;
    if (d->nstate == NSTATE_WORK) {
        r->work_J[0] = y[IW1];
        r->work_J[1] = y[IW2];
    }
    for (int i = 0; i < 2; i++) {
        tow_muscle_eval ev;
        eval_muscle(d, i, T, y, r->x_final_m, &ev);
        r->final_force_N[i] = ev.tendon_force_N;
    }
}

static int simulate_oriented(tow_sim_workspace *ws, const tow_muscle *m1,
                             const tow_muscle *m2, const tow_sim_options *opt,
                             tow_sim_result *r, tow_diag_list *diag)
{
    memset(r, 0, sizeof *r);
    if (!options_valid(opt)) {
        snprintf(r->failure, sizeof r->failure,
                 "duration and tolerances must be positive, the start finite and, "
                 "for free motion, between the supports (|x0| <= %g m)", TOW_SUPPORT_GAP_M);
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: %s", r->failure);
        return -1;
    }
    sim_data d;
    memset(&d, 0, sizeof d);
    d.nstate = opt->track_work ? NSTATE_WORK : NSTATE_CORE;
    d.muscle[0] = m1;
    d.muscle[1] = m2;
    d.opt = opt;
    d.phase = PHASE_FREE;
    tow_integrator **slot = &ws->integ[opt->solver][opt->track_work ? 1 : 0];
    if (!*slot && !(*slot = tow_integ_create(opt->solver, d.nstate, NROOTS)))
        return fail(r, diag, NULL, "creating the solver", 0, 0.0);
    tow_integrator *it = *slot;
    double *y = tow_integ_state(it), atol[NSTATE_WORK];
    int flag;
    double t = 0.0;
    const double T = opt->duration_s;

#define CHECK(call, name)                                                        \
    do {                                                                         \
        if ((flag = (call)) < 0) {                                               \
            fail(r, diag, it, name, flag, t);                                    \
            goto done;                                                           \
        }                                                                        \
    } while (0)
    initial_state(&d, y, r);
    tolerances(&d, atol);
    begin_interval(&d, 0.0, 0.0); /* read the excitations at t = 0 */
    refresh_modes(&d, 0.0, y); /* a path shorter than the tendon starts at the floor */
    CHECK(tow_integ_start(it, 0.0, opt->rtol, atol, opt->max_steps > 0 ? opt->max_steps : 100000,
                          rhs, roots, &d), "starting the solver");
    CHECK(set_phase_roots(it, &d), "setting root directions");

    int nbp = breakpoints(d.muscle, T, &ws->breakpoint_s, &ws->breakpoint_capacity);
    const double *bp = ws->breakpoint_s;
    if (nbp < 0) {
        fail(r, diag, NULL, "breakpoints", 0, 0.0);
        goto done;
    }
    const double dt = opt->sample_interval_s;
    const int keep = dt > 0.0;
    long next_sample = 0; /* index k of the next grid sample k*dt */
    for (int k = 0; k < nbp; k++) {
        double t_stop = bp[k];
        begin_interval(&d, t, t_stop);
        if (k > 0) {
            refresh_modes(&d, t, y); /* the excitations jumped: modes may change */
            CHECK(tow_integ_restart(it, t), "restarting at a breakpoint");
            CHECK(set_phase_roots(it, &d), "setting root directions");
            r->restarts++;
        }
        CHECK(tow_integ_set_stop_time(it, t_stop), "setting the stop time");
        if (record(&d, t, y, r, keep)) { /* row at the interval start: right limit */
            fail(r, diag, NULL, "recording the trajectory", 0, t);
            goto done;
        }
        while (keep && next_sample * dt <= t + 1e-12)
            next_sample++;
        while (t < t_stop) {
            double t_sample = next_sample * dt;
            double tout = keep && t_sample < t_stop - 1e-12 ? t_sample : t_stop;
            double t_reached = t;
            flag = tow_integ_advance(it, tout, &t_reached);
            if (flag < 0) {
                t = t_reached;
                fail(r, diag, it, "integration", flag, t);
                goto done;
            }
            t = t_reached;
            if (flag == TOW_INTEG_ROOT) {
                if (!handle_root(&d, it, t, y, r))
                    continue; /* nothing changed: go on without a restart */
                if (r->restarts >= TOW_MAX_RESTARTS) {
                    snprintf(r->failure, sizeof r->failure,
                             "more than %d events before t = %.9g s: the block or a fiber "
                             "keeps meeting a support or its floor", TOW_MAX_RESTARTS, t);
                    tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: %s", r->failure);
                    goto done;
                }
                CHECK(tow_integ_restart(it, t), "restarting at an event");
                CHECK(set_phase_roots(it, &d), "setting root directions");
                CHECK(tow_integ_set_stop_time(it, t_stop), "setting the stop time");
                r->restarts++;
                continue;
            }
            if (flag == TOW_INTEG_TSTOP)
                t = t_stop; /* the solver returns exactly tstop; make it so bitwise */
            if (keep && t >= t_sample && t < t_stop) {
                if (record(&d, t, y, r, keep)) {
                    fail(r, diag, NULL, "recording the trajectory", 0, t);
                    goto done;
                }
                next_sample++;
            }
        }
    }
    /* The end: left limits at T (the last interval's window still holds). */
    if (record(&d, T, y, r, keep)) {
        fail(r, diag, NULL, "recording the trajectory", 0, T);
        goto done;
    }
    finish(&d, y, r);
    for (int i = 0; i < 2; i++)
        if (d.peak_force_N[i] > r->peak_force_N[i])
            r->peak_force_N[i] = d.peak_force_N[i];
#undef CHECK
done:
    tow_integ_stats(it, &r->steps, &r->rhs_evals);
    return r->ok ? 0 : -1;
}

/* ---- Mirror symmetry ---------------------------------------------------------
 * The system is symmetric under x -> -x with the muscles swapped, but the
 * integrator's rounding is not. So every pair runs in one canonical
 * orientation (the "smaller" muscle on the left, by a total order on the
 * model's numbers and points), and the other orientation is its exact mirror:
 * swapping two muscles negates x(t) bit for bit. */

static int cmp_num(double a, double b) { return (a > b) - (a < b); }

static int cmp_function(const tow_function *a, const tow_function *b)
{
    int c = (a->n > b->n) - (a->n < b->n);
    if (c) return c;
    if ((c = (a->kind > b->kind) - (a->kind < b->kind))) return c;
    for (int i = 0; i < a->n; i++)
        if ((c = cmp_num(a->x[i], b->x[i])) || (c = cmp_num(a->y[i], b->y[i])))
            return c;
    return 0;
}

static int cmp_muscle(const tow_muscle *a, const tow_muscle *b)
{
    if (!a || !b)
        return (a != NULL) - (b != NULL);
    const double na[] = {a->max_force_N, a->optimal_fiber_length_m, a->tendon_slack_length_m,
        a->pennation_angle_rad, a->timescale_s, a->tau_act_s, a->tau_deact_s, a->activation1,
        a->activation2, a->damping_norm, (double)a->activation, (double)a->passive_kind,
        (double)a->has_excitation};
    const double nb[] = {b->max_force_N, b->optimal_fiber_length_m, b->tendon_slack_length_m,
        b->pennation_angle_rad, b->timescale_s, b->tau_act_s, b->tau_deact_s, b->activation1,
        b->activation2, b->damping_norm, (double)b->activation, (double)b->passive_kind,
        (double)b->has_excitation};
    int c;
    for (size_t i = 0; i < sizeof na / sizeof na[0]; i++)
        if ((c = cmp_num(na[i], nb[i])))
            return c;
    if ((c = cmp_function(&a->excitation, &b->excitation))) return c;
    if ((c = cmp_function(&a->tendon_curve, &b->tendon_curve))) return c;
    if ((c = cmp_function(&a->active_curve, &b->active_curve))) return c;
    return cmp_function(&a->passive_curve, &b->passive_curve);
}

static void swap2(double v[2]) { double t = v[0]; v[0] = v[1]; v[1] = t; }

static void mirror_result(tow_sim_result *r)
{
    r->x_final_m = -r->x_final_m;
    r->x_dot_final_m_s = -r->x_dot_final_m_s;
    r->x_integral_m_s = -r->x_integral_m_s;
    swap2(r->excitation_integral);
    swap2(r->peak_force_N);
    swap2(r->final_force_N);
    swap2(r->work_J);
    for (int k = 0; k < r->trajectory.count; k++) {
        tow_sample *s = &r->trajectory.rows[k];
        s->x_m = -s->x_m;
        s->x_dot_m_s = -s->x_dot_m_s;
        swap2(s->excitation); swap2(s->activation); swap2(s->activation_dot);
        swap2(s->fiber_length_m); swap2(s->tendon_force_N); swap2(s->work_J);
    }
}

int tow_simulate_in(tow_sim_workspace *ws, const tow_muscle *m1, const tow_muscle *m2,
                    const tow_sim_options *opt, tow_sim_result *r, tow_diag_list *diag)
{
    if (cmp_muscle(m1, m2) <= 0)
        return simulate_oriented(ws, m1, m2, opt, r, diag);
    tow_sim_options mirrored = *opt;
    mirrored.start_m = -opt->start_m;
    mirrored.speed_m_s = -opt->speed_m_s;
    int rc = simulate_oriented(ws, m2, m1, &mirrored, r, diag);
    mirror_result(r);
    return rc;
}

int tow_simulate(const tow_muscle *m1, const tow_muscle *m2, const tow_sim_options *opt,
                 tow_sim_result *r, tow_diag_list *diag)
{
    tow_sim_workspace *ws = tow_sim_workspace_create();
    if (!ws) {
        memset(r, 0, sizeof *r);
        snprintf(r->failure, sizeof r->failure, "out of memory");
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: out of memory");
        return -1;
    }
    int rc = tow_simulate_in(ws, m1, m2, opt, r, diag);
    tow_sim_workspace_free(ws);
    return rc;
}

void tow_sim_result_free(tow_sim_result *r)
{
    if (!r)
        return;
    free(r->trajectory.rows);
    r->trajectory.rows = NULL;
    r->trajectory.count = r->trajectory.capacity = 0;
}
