/* sim.c - the tug-of-war driver (tow_sim.h).
 *
 * Integrates interval by interval between the excitation breakpoints (a
 * stop time at each, so no step straddles a jump or a kink; a restart only
 * where the excitation jumps or a mode changed: at a kink the solver goes on
 * with its step history, which saves one right-hand side evaluation per
 * point and changes no bit of the result) and lets the solver's
 * root finding place the events exactly: the block meeting and leaving a
 * support, a fiber reaching and leaving its floor (sim_modes.c). The solver
 * (ARKODE ERKStep or CVODE BDF, behind integrator.h) takes its own steps,
 * one call per step; trajectory samples are read from its dense output
 * between steps, so a run gives the same numbers bit for bit whether or not
 * it records and at every sample interval (issue 12). Every return code is
 * checked and reported by name; a failure names the muscle whose state
 * caused it when the run knows (tow_sim_blame). */
#include "sim_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Mode changes in one run before it is declared stuck. The modes cannot
 * re-trigger at one state (sim_modes.c), so no legal entry comes near this
 * (the adversarial searches of issue 17: README, "Events"); it only stops a
 * run that a bug would keep going for ever. */
#define TOW_MAX_EVENTS 10000
#define TOW_DEFAULT_MAX_STEPS 100000 /* solver steps in one run (tow_sim_options.max_steps) */
/* The largest solver step, s. The right-hand side has kinks no event marks
 * (a tendon going taut, activation's u = a switch); the error estimate of a
 * long step across one can miss most of the error: a quiet block let the
 * step grow to tens of ms, and a tendon going taut inside one put a legal
 * 2-point pair 2e-3 m off (issue 17's adversarial search; 3.6e-8 m with
 * this limit). 10 ms costs 1.4 % more steps on random pairs. */
#define TOW_MAX_STEP_S 0.01

/* ARKODE's adaptivity method of tow_sim_options.erk_controller (-1:
 * ERKStep's own default). The default, 0, is the explicit Gustafsson
 * controller (method 3): bench_controller's sweep over 1,000 random legal
 * pairs against rtol 1e-12 (three seeds) gave it 2.4 to 5.8 times less
 * worst x(1) error than ERKStep's default (at most 3.4e-7 m against up to
 * 2.0e-6 m), a fifth less mean error, for 0.7-0.9 % more RHS evaluations,
 * and 12 % fewer on 1000-point toggles. The I controller with ARKODE's
 * generic bias 1.5 costs 5 % fewer steps and 12 % fewer on toggles at a
 * like random-pair error, but bench_adversary's bound search drove it to
 * 0.82 of the certification bound in 212 s (1.26e-3 m of error on a legal
 * pair, a spline toggling within microseconds); this controller stays at
 * 0.11 in the same search (docs/sundials.md). */
static int erk_method(int controller)
{
    return controller == 0 ? 3 : controller == 1 ? -1 : controller - 2;
}

void tow_sim_options_default(tow_sim_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->motion = TOW_MOTION_FREE;
    opt->duration_s = 1.0;
    opt->passive_on = 1;
    opt->rtol = 3e-8;       /* convergence study: README, "Accuracy" */
    opt->atol_x_m = 3e-10;
    opt->sample_interval_s = 0.001;
    opt->max_steps = TOW_DEFAULT_MAX_STEPS;
    opt->solver = TOW_SOLVER_ERK;
    opt->track_work = 0;
}

/* The muscle a state component belongs to (the work states too). */
static tow_sim_blame blame_of_component(int k)
{
    if (k == IA(0) || k == IL(0) || k == IW1)
        return TOW_BLAME_MUSCLE1;
    if (k == IA(1) || k == IL(1) || k == IW2)
        return TOW_BLAME_MUSCLE2;
    return TOW_BLAME_NONE; /* the block's own states: no muscle in particular */
}

/* Whose state stopped the solver: a non-finite value seen in this call,
 * else the component with the largest weighted local error. */
static tow_sim_blame blame_solver(const sim_data *d, tow_integrator *it)
{
    if (d->nonfinite_side)
        return d->nonfinite_side == 1 ? TOW_BLAME_MUSCLE1 : TOW_BLAME_MUSCLE2;
    long steps = 0, rhs_evals = 0;
    if (it)
        tow_integ_stats(it, &steps, &rhs_evals);
    /* no step was ever tried (a setup error): no error estimate to read */
    return rhs_evals > 0 ? blame_of_component(tow_integ_worst_component(it)) : TOW_BLAME_NONE;
}

/* Too many events: the source with most of them, if it is a fiber. */
static tow_sim_blame blame_events(const sim_data *d)
{
    const long *e = d->events_by_source;
    if (e[SOURCE_FLOOR1] > e[SOURCE_FLOOR2] && e[SOURCE_FLOOR1] > e[SOURCE_SUPPORT])
        return TOW_BLAME_MUSCLE1;
    if (e[SOURCE_FLOOR2] > e[SOURCE_FLOOR1] && e[SOURCE_FLOOR2] > e[SOURCE_SUPPORT])
        return TOW_BLAME_MUSCLE2;
    return TOW_BLAME_NONE;
}

static int fail(tow_sim_result *r, tow_diag_list *diag, const tow_integrator *it,
                const char *what, int flag, double t, tow_sim_blame blame)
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
    r->failure_blame = blame;
    return -1;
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

/* One trajectory row at (t, y); a second row at the same instant replaces
 * the first (the right limit after a breakpoint wins). */
static int record(sim_data *d, double t, const double *y, tow_sim_result *r)
{
    tow_sample s;
    memset(&s, 0, sizeof s);
    s.time_s = t;
    s.x_m = sim_block_position(d, t, y);
    s.x_dot_m_s = sim_block_velocity(d, y);
    for (int i = 0; i < 2; i++) {
        if (!d->muscle[i])
            continue;
        tow_muscle_eval ev;
        sim_eval_muscle(d, i, t, y, s.x_m, &ev);
        s.excitation[i] = ev.excitation;
        s.activation[i] = y[IA(i)];
        s.activation_dot[i] = ev.activation_dot;
        s.fiber_length_m[i] = y[IL(i)] * d->muscle[i]->optimal_fiber_length_m;
        s.tendon_force_N[i] = ev.tendon_force_N;
        s.work_J[i] = d->nstate == NSTATE_WORK ? y[IW1 + i] : 0.0;
    }
    tow_trajectory *tr = &r->trajectory;
    if (tr->count > 0 && t <= tr->rows[tr->count - 1].time_s) {
        tr->rows[tr->count - 1] = s;
        return 0;
    }
    return trajectory_push(tr, &s);
}

/* The tendon forces at (t, y) into the peaks: at every breakpoint and at
 * the end (the roots see the end of every step), never at samples, so the
 * peaks do not depend on recording either. */
static void track_peaks(sim_data *d, double t, const double *y)
{
    double x = sim_block_position(d, t, y);
    for (int i = 0; i < 2; i++) {
        tow_muscle_eval ev;
        sim_eval_muscle(d, i, t, y, x, &ev);
        if (ev.tendon_force_N > d->peak_force_N[i])
            d->peak_force_N[i] = ev.tendon_force_N;
    }
}

/* ---- Workspaces ---------------------------------------------------------------- */

struct tow_sim_workspace {
    tow_integrator *integ[2][2];    /* [solver kind][track_work]: created on first use */
    sim_breaks breaks;              /* the run's stop times (see sim_breakpoints()) */
    double dense[NSTATE_WORK];      /* a state read from the dense output */
};

tow_sim_workspace *tow_sim_workspace_create(void) { return calloc(1, sizeof(tow_sim_workspace)); }

void tow_sim_workspace_free(tow_sim_workspace *ws)
{
    if (!ws)
        return;
    for (int k = 0; k < 2; k++)
        for (int w = 0; w < 2; w++)
            tow_integ_free(ws->integ[k][w]);
    free(ws->breaks.side_s[0]);
    free(ws->breaks.side_s[1]);
    free(ws->breaks.merged_s);
    free(ws);
}

static int options_valid(const tow_sim_options *opt)
{
    return opt->duration_s > 0.0 && opt->rtol > 0.0 && opt->atol_x_m > 0.0 &&
           isfinite(opt->duration_s) && isfinite(opt->start_m) && isfinite(opt->speed_m_s) &&
           (opt->solver == TOW_SOLVER_ERK || opt->solver == TOW_SOLVER_BDF) &&
           opt->erk_controller >= 0 && opt->erk_controller <= 7 &&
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
        double x = sim_block_position(d, 0.0, y);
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
    r->x_final_m = sim_block_position(d, T, y);
    r->x_dot_final_m_s = sim_block_velocity(d, y);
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
        sim_eval_muscle(d, i, T, y, r->x_final_m, &ev);
        r->final_force_N[i] = ev.tendon_force_N;
        if (d->peak_force_N[i] > r->peak_force_N[i])
            r->peak_force_N[i] = d->peak_force_N[i];
    }
}

int sim_simulate_oriented(tow_sim_workspace *ws, const tow_muscle *m1, const tow_muscle *m2,
                          const tow_sim_options *opt, tow_sim_result *r, tow_diag_list *diag)
{
    memset(r, 0, sizeof *r);
    if (!options_valid(opt)) {
        snprintf(r->failure, sizeof r->failure,
                 "duration and tolerances must be positive, the ERK controller 0 to 7, "
                 "the start finite and, "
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
    sim_modes_init(&d);
    /* A solver keeps its step controller: one made for another (only
     * bench_controller's sweep asks for others) is made anew. */
    tow_integrator **slot = &ws->integ[opt->solver][opt->track_work ? 1 : 0];
    const int method = erk_method(opt->erk_controller);
    if (*slot && tow_integ_controller(*slot) != method) {
        tow_integ_free(*slot);
        *slot = NULL;
    }
    if (!*slot && !(*slot = tow_integ_create(opt->solver, d.nstate, NROOTS)))
        return fail(r, diag, NULL, "creating the solver", 0, 0.0, TOW_BLAME_NONE);
    tow_integrator *it = *slot;
    double *y = tow_integ_state(it), atol[NSTATE_WORK];
    int flag;
    double t = 0.0;
    const double T = opt->duration_s;
    const long max_steps = opt->max_steps > 0 ? opt->max_steps : TOW_DEFAULT_MAX_STEPS;

#define CHECK(call, name)                                                        \
    do {                                                                         \
        if ((flag = (call)) < 0) {                                               \
            fail(r, diag, it, name, flag, t, blame_solver(&d, it));              \
            goto done;                                                           \
        }                                                                        \
    } while (0)
    initial_state(&d, y, r);
    tolerances(&d, atol);
    sim_begin_interval(&d, 0.0, 0.0); /* read the excitations at t = 0 */
    sim_refresh_modes(&d, 0.0, y, r); /* a path shorter than the tendon starts at the floor */
    memset(d.events_by_source, 0, sizeof d.events_by_source); /* the start is no event */
    CHECK(tow_integ_start(it, 0.0, opt->rtol, atol, max_steps, TOW_MAX_STEP_S, sim_rhs,
                          sim_roots, &d), "starting the solver");
    CHECK(tow_integ_set_controller(it, method), "choosing the step controller");
    CHECK(sim_set_root_directions(it, &d), "setting root directions");

    int nbp = sim_breakpoints(d.muscle, T, &ws->breaks);
    const double *bp = ws->breaks.merged_s;
    if (nbp < 0) {
        fail(r, diag, NULL, "breakpoints", 0, 0.0, TOW_BLAME_NONE);
        goto done;
    }
    const double dt = opt->sample_interval_s;
    const int keep = dt > 0.0;
    long next_sample = 0; /* index k of the next grid sample k*dt */
    for (int k = 0; k < nbp; k++) {
        double t_stop = bp[k];
        /* What the right-hand side reads at t, in the interval ending here
         * and in the one starting here: equal where the excitation is
         * continuous (a linear kink, a spline knot, a clamp crossing). */
        double u_before[2], u_after[2];
        for (int i = 0; i < 2; i++)
            u_before[i] = sim_excitation_seen(&d, i, t);
        sim_begin_interval(&d, t, t_stop);
        for (int i = 0; i < 2; i++)
            u_after[i] = sim_excitation_seen(&d, i, t);
        if (k > 0) {
            int changes = sim_refresh_modes(&d, t, y, r); /* only what the roots missed */
            r->events += changes;
            /* A restart forgets the solver's step history and evaluates the
             * right-hand side at t once more. Where nothing the solver sees
             * jumps at t (the excitations read the same bits on both sides,
             * no mode changed), the new stop time alone keeps steps from
             * straddling the kink; the right-hand side at t is the same
             * function of (t, y) before and after. */
            if (changes || u_before[0] != u_after[0] || u_before[1] != u_after[1]) {
                CHECK(tow_integ_restart(it, t), "restarting at a breakpoint");
                CHECK(sim_set_root_directions(it, &d), "setting root directions");
                r->restarts++;
            }
        }
        /* Inside the interval, stop also where a linear excitation is
         * predicted to meet its activation (sim_next_kink): once per muscle. */
        int kink_done[2] = {0, 0}, kink_of;
        double t_target = sim_next_kink(&d, t, y, t_stop, kink_done, &kink_of);
        CHECK(tow_integ_set_stop_time(it, t_target), "setting the stop time");
        track_peaks(&d, t, y);
        if (keep && record(&d, t, y, r)) { /* row at the interval start: right limit */
            fail(r, diag, NULL, "recording the trajectory", 0, t, TOW_BLAME_NONE);
            goto done;
        }
        while (keep && next_sample * dt <= t + 1e-12)
            next_sample++;
        while (t < t_stop) {
            long steps, rhs_evals;
            tow_integ_stats(it, &steps, &rhs_evals);
            if (steps >= max_steps) {
                snprintf(r->failure, sizeof r->failure,
                         "more than %ld solver steps before t = %.9g s", max_steps, t);
                tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: %s", r->failure);
                r->failure_blame = blame_solver(&d, it);
                goto done;
            }
            d.nonfinite_side = 0;
            /* Recording takes the solver's steps one by one to read its dense
             * output between them; without, one call goes to the stop time.
             * The steps are the same (tow_integ_step), so is every number. */
            if (keep) {
                flag = tow_integ_step(it, t_target, &t);
            } else {
                CHECK(tow_integ_set_max_steps(it, max_steps - steps), "setting the step limit");
                flag = tow_integ_advance(it, t_target, &t);
            }
            if (flag < 0) {
                fail(r, diag, it, "integration", flag, t, blame_solver(&d, it));
                goto done;
            }
            /* At the target the solver returns either its stop time or, having
             * reached tout, success; the time is made exact bitwise. */
            const int at_target = flag == TOW_INTEG_TSTOP || (flag == TOW_INTEG_OK && t >= t_target);
            if (at_target)
                t = t_target;
            /* Grid samples up to here from the dense output: the solver's
             * own steps are untouched by where we look. */
            for (double ts; keep && (ts = next_sample * dt) <= t && ts < t_stop - 1e-12;
                 next_sample++) {
                int dflag = tow_integ_dense(it, ts, ws->dense);
                if (dflag < 0) {
                    fail(r, diag, it, "reading the dense output", dflag, ts, TOW_BLAME_NONE);
                    goto done;
                }
                if (record(&d, ts, ws->dense, r)) {
                    fail(r, diag, NULL, "recording the trajectory", 0, ts, TOW_BLAME_NONE);
                    goto done;
                }
            }
            if (at_target && kink_of >= 0) { /* at a kink: on to the next target */
                kink_done[kink_of] = 1;
                t_target = sim_next_kink(&d, t, y, t_stop, kink_done, &kink_of);
                CHECK(tow_integ_set_stop_time(it, t_target), "setting the stop time");
                continue;
            }
            if (flag != TOW_INTEG_ROOT)
                continue;
            int changes = sim_handle_root(&d, it, t, y, r);
            if (changes < 0) {
                fail(r, diag, it, "reading the roots", changes, t, TOW_BLAME_NONE);
                goto done;
            }
            if (changes == 0)
                continue; /* nothing changed: go on without a restart */
            changes += sim_refresh_modes(&d, t, y, r);
            r->events += changes;
            if (r->events > TOW_MAX_EVENTS) {
                snprintf(r->failure, sizeof r->failure,
                         "more than %d events before t = %.9g s: the block or a fiber "
                         "keeps meeting a support or its floor", TOW_MAX_EVENTS, t);
                tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: %s", r->failure);
                r->failure_blame = blame_events(&d);
                goto done;
            }
            CHECK(tow_integ_restart(it, t), "restarting at an event");
            CHECK(sim_set_root_directions(it, &d), "setting root directions");
            CHECK(tow_integ_set_stop_time(it, t_target), "setting the stop time");
            r->restarts++;
        }
    }
    /* The end: left limits at T (the last interval's window still holds). */
    track_peaks(&d, T, y);
    if (keep && record(&d, T, y, r)) {
        fail(r, diag, NULL, "recording the trajectory", 0, T, TOW_BLAME_NONE);
        goto done;
    }
    finish(&d, y, r);
#undef CHECK
done:
    tow_integ_stats(it, &r->steps, &r->rhs_evals);
    return r->ok ? 0 : -1;
}

void tow_sim_result_free(tow_sim_result *r)
{
    if (!r)
        return;
    free(r->trajectory.rows);
    r->trajectory.rows = NULL;
    r->trajectory.count = r->trajectory.capacity = 0;
}
