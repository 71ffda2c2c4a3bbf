/* sim.c - the tug-of-war system integrated with CVODE (tow_sim.h).
 *
 * Shape of the driver (after SUNDIALS' cvRoberts_dns.c): create the context,
 * vector, solver, dense matrix and linear solver once; integrate interval by
 * interval between the excitation breakpoints (CVodeSetStopTime, then
 * CVodeReInit, so no step straddles a jump); let CVODE's root finding place
 * the block's impacts on the supports and its release exactly. Every return
 * code is checked and reported by name.
 *
 * State vector (free or prescribed motion alike):
 *   0 x (m)   1 x_dot (m/s)   2 integral of x (m s)
 *   3 work of muscle 1 on the block (J)   4 work of muscle 2 (J)
 *   5 + 2i activation of muscle i   6 + 2i normalized fiber length of muscle i
 * Absent muscles keep their slots (constant zeros) so indices stay fixed. */
#include "tow_sim.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#if SUNDIALS_VERSION_MAJOR >= 7
#define TOW_SUN_COMM SUN_COMM_NULL
#else
#define TOW_SUN_COMM NULL
#endif

enum { IX = 0, IV = 1, IXINT = 2, IW1 = 3, IW2 = 4, IM = 5, NSTATE = 9 };
#define TOW_MIN_INTERVAL_S 1e-10 /* shortest stop interval */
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
    const tow_muscle *muscle[2];    /* NULL when a side has no muscle */
    const tow_sim_options *opt;
    block_phase phase;
    int fiber_at_floor[2];          /* 1 while muscle i's fiber rests at l~min */
    double interval_start_s;        /* the current stop interval begins here */
    char solver_message[200];       /* CVODE's last error text (kept, not printed) */
} sim_data;

void tow_sim_options_default(tow_sim_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->motion = TOW_MOTION_FREE;
    opt->duration_s = 1.0;
    opt->passive_on = 1;
    opt->rtol = 1e-8;       /* convergence study: README, "Accuracy" */
    opt->atol_x_m = 1e-10;
    opt->sample_interval_s = 0.001;
    opt->max_steps = 100000;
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
static void eval_muscle(const sim_data *d, int i, double t, const double *y, double x,
                        tow_muscle_eval *ev)
{
    memset(ev, 0, sizeof *ev);
    const tow_muscle *m = d->muscle[i];
    if (!m)
        return;
    double mt_length = i == 0 ? TOW_PATH_LENGTH_M + x : TOW_PATH_LENGTH_M - x;
    double t_exc = t;
    if (t > d->interval_start_s && m->has_excitation &&
        m->excitation.kind == TOW_FN_STEP) {
        /* left limit: nudge below t by less than any step separation */
        t_exc = nextafter(t, -INFINITY);
    }
    tow_muscle_evaluate(m, t_exc, mt_length, y[IA(i)], y[IL(i)], d->opt->passive_on, ev);
    /* The fiber floor is a mode, entered and left at roots (see roots()),
     * so the right-hand side stays smooth within each step: clamping inside
     * it makes the Newton iteration chatter at tight tolerances. */
    ev->fiber_velocity_norm = d->fiber_at_floor[i] ? 0.0 : ev->fiber_velocity_free_norm;
    ev->fiber_length_dot = ev->fiber_velocity_norm / m->timescale_s;
}

static int rhs(sunrealtype t, N_Vector yv, N_Vector ydotv, void *user)
{
    const sim_data *d = user;
    const double *y = N_VGetArrayPointer(yv);
    double *yd = N_VGetArrayPointer(ydotv);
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
    yd[IW1] = -F1 * v; /* muscle 1 pulls toward -x */
    yd[IW2] = F2 * v;
    return 0;
}

static double net_force_N(const sim_data *d, double t, const double *y)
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
static int roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *user)
{
    const sim_data *d = user;
    const double *y = N_VGetArrayPointer(yv);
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

/* CVODE would print its errors on stderr; keep the text for the failure
 * message instead, so a tournament's output is not interleaved with it. */
#if SUNDIALS_VERSION_MAJOR >= 7
static void keep_error(int line, const char *func, const char *file, const char *msg,
                       SUNErrCode code, void *user, SUNContext ctx)
{
    sim_data *d = user;
    snprintf(d->solver_message, sizeof d->solver_message, "%s", msg ? msg : "");
}
#else
static void keep_error(int code, const char *module, const char *func, char *msg, void *user)
{
    (void)code;
    (void)module;
    sim_data *d = user;
    snprintf(d->solver_message, sizeof d->solver_message, "%s: %s", func ? func : "",
             msg ? msg : "");
}
#endif

/* ---- Driver -------------------------------------------------------------- */

typedef struct {
    SUNContext ctx;
    N_Vector y, abstol;
    SUNMatrix A;
    SUNLinearSolver LS;
    void *cvode;
} solver;

static void solver_free(solver *s)
{
    if (s->cvode) CVodeFree(&s->cvode);
    if (s->LS) SUNLinSolFree(s->LS);
    if (s->A) SUNMatDestroy(s->A);
    if (s->abstol) N_VDestroy(s->abstol);
    if (s->y) N_VDestroy(s->y);
    if (s->ctx) SUNContext_Free(&s->ctx);
    memset(s, 0, sizeof *s);
}

static int fail(tow_sim_result *r, tow_diag_list *diag, const char *what, long flag, double t)
{
    snprintf(r->failure, sizeof r->failure, "%s failed with %s at t = %.9g s", what,
             flag ? CVodeGetReturnFlagName(flag) : "no memory", t);
    tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: %s", r->failure);
    r->ok = 0;
    return -1;
}

/* Breakpoints in (0, T): every excitation point time (steps jump there,
 * linear pieces kink, splines start and stop holding). Sorted, unique. */
static int breakpoints(const tow_muscle *m[2], double T, double **out)
{
    int cap = 2;
    for (int i = 0; i < 2; i++)
        if (m[i] && m[i]->has_excitation)
            cap += m[i]->excitation.n;
    double *b = malloc((size_t)cap * sizeof *b);
    if (!b)
        return -1;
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
    *out = b;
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
static int record(const sim_data *d, double t, const double *y, tow_sim_result *r, int keep)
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
        s.work_J[i] = y[IW1 + i];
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

static void accumulate_stats(solver *s, tow_sim_result *r)
{
    long nst = 0, nfe = 0, nfeLS = 0;
    if (CVodeGetNumSteps(s->cvode, &nst) == CV_SUCCESS) r->steps += nst;
    if (CVodeGetNumRhsEvals(s->cvode, &nfe) == CV_SUCCESS) r->rhs_evals += nfe;
    if (CVodeGetNumLinRhsEvals(s->cvode, &nfeLS) == CVLS_SUCCESS) r->rhs_evals += nfeLS;
}

/* Root directions for the phase: free -> faces moving into the supports;
 * pinned left -> net force rising through 0; pinned right -> falling. */
static int set_phase_roots(solver *s, const sim_data *d)
{
    int dir[NROOTS] = {-1, -1, -1, -1};
    if (d->phase == PHASE_AT_LEFT) dir[0] = +1;
    if (d->phase == PHASE_AT_RIGHT) dir[0] = -1;
    for (int i = 0; i < 2; i++)
        dir[2 + i] = d->fiber_at_floor[i] ? +1 : -1;
    return CVodeSetRootDirection(s->cvode, dir);
}

/* Decide whether muscle i's fiber sits at its floor at (t, y): at or below
 * l~min and about to shorten. Entering the floor puts it exactly there. */
static void update_floor(sim_data *d, int i, double t, double *y)
{
    const tow_muscle *m = d->muscle[i];
    if (!m)
        return;
    d->fiber_at_floor[i] = 0;
    if (y[IL(i)] > m->fiber_length_min_norm * (1.0 + 1e-12))
        return;
    tow_muscle_eval ev;
    y[IL(i)] = m->fiber_length_min_norm;
    eval_muscle(d, i, t, y, block_position(d, t, y), &ev);
    /* <= 0: a fiber resting at the floor with zero drive (a = 0 at t = 0)
     * must stay there once activation makes it want to shorten; the root
     * could not see that crossing, as it starts at exactly zero. */
    d->fiber_at_floor[i] = ev.fiber_velocity_free_norm <= TOW_RELEASE_VELOCITY_NORM;
}

/* At a restart where the excitations jump, the roots cannot see a mode
 * change (the root functions jump rather than cross): decide afresh. */
static void refresh_modes(sim_data *d, double t, double *y)
{
    for (int i = 0; i < 2; i++)
        update_floor(d, i, t, y);
    if (d->phase != PHASE_FREE) {
        double F = net_force_N(d, t, y);
        if ((d->phase == PHASE_AT_LEFT && F > TOW_RELEASE_FORCE_N) ||
            (d->phase == PHASE_AT_RIGHT && F < -TOW_RELEASE_FORCE_N))
            d->phase = PHASE_FREE;
    }
}

/* A root was found at t: impact on a support or release from it. */
static void handle_root(sim_data *d, solver *s, double t, double *y, tow_sim_result *r)
{
    int found[NROOTS] = {0, 0, 0, 0};
    if (CVodeGetRootInfo(s->cvode, found) != CV_SUCCESS)
        return;
    for (int i = 0; i < 2; i++)
        if (found[2 + i]) {
            if (d->fiber_at_floor[i])
                d->fiber_at_floor[i] = 0; /* the fiber lengthens again */
            else
                update_floor(d, i, t, y);
        }
    if (!found[0] && !found[1])
        return;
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
}

static int simulate_oriented(const tow_muscle *m1, const tow_muscle *m2,
                             const tow_sim_options *opt, tow_sim_result *r,
                             tow_diag_list *diag)
{
    memset(r, 0, sizeof *r);
    sim_data d;
    memset(&d, 0, sizeof d);
    d.muscle[0] = m1;
    d.muscle[1] = m2;
    d.opt = opt;
    d.phase = PHASE_FREE;
    solver s;
    memset(&s, 0, sizeof s);
    double *bp = NULL;
    int flag;
    const double T = opt->duration_s;
    if (!(T > 0.0) || !(opt->rtol > 0.0) || !(opt->atol_x_m > 0.0) ||
        !isfinite(opt->start_m) || !isfinite(opt->speed_m_s) ||
        (opt->motion == TOW_MOTION_FREE && fabs(opt->start_m) > TOW_SUPPORT_GAP_M)) {
        snprintf(r->failure, sizeof r->failure,
                 "duration and tolerances must be positive, the start finite and, "
                 "for free motion, between the supports (|x0| <= %g m)", TOW_SUPPORT_GAP_M);
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "simulation: %s", r->failure);
        return -1;
    }

    if ((flag = SUNContext_Create(TOW_SUN_COMM, &s.ctx)) != 0)
        return fail(r, diag, "SUNContext_Create", flag, 0.0);
    s.y = N_VNew_Serial(NSTATE, s.ctx);
    s.abstol = N_VNew_Serial(NSTATE, s.ctx);
    if (!s.y || !s.abstol) {
        solver_free(&s);
        return fail(r, diag, "N_VNew_Serial", 0, 0.0);
    }
    double *y = N_VGetArrayPointer(s.y), *atol = N_VGetArrayPointer(s.abstol);

    /* Initial state: block at x0 at rest (or at its prescribed speed), muscles
     * at zero activation with the fiber in static equilibrium (SPEC 2.9). */
    memset(y, 0, NSTATE * sizeof *y);
    y[IX] = opt->start_m;
    y[IV] = opt->motion == TOW_MOTION_SPEED ? opt->speed_m_s : 0.0;
    for (int i = 0; i < 2; i++) {
        const tow_muscle *m = d.muscle[i];
        if (!m)
            continue;
        double x = block_position(&d, 0.0, y);
        double mt = i == 0 ? TOW_PATH_LENGTH_M + x : TOW_PATH_LENGTH_M - x;
        y[IL(i)] = tow_initial_fiber_length_norm(m, mt, opt->passive_on);
        r->excitation_integral[i] = tow_muscle_excitation_integral(m, 0.0, T);
    }
    /* Absolute tolerances scaled from the block's: a metre-scale position,
     * a unit-scale activation and normalized fiber length. */
    atol[IX] = opt->atol_x_m;
    atol[IV] = opt->atol_x_m * 10.0;
    atol[IXINT] = opt->atol_x_m;
    atol[IW1] = atol[IW2] = opt->atol_x_m * 1e3;
    for (int i = 0; i < 2; i++) {
        atol[IA(i)] = opt->atol_x_m;
        atol[IL(i)] = opt->atol_x_m;
    }

    s.cvode = CVodeCreate(CV_BDF, s.ctx);
    if (!s.cvode) {
        solver_free(&s);
        return fail(r, diag, "CVodeCreate", 0, 0.0);
    }
#define CHECK(call, name, t)                                                     \
    do {                                                                         \
        if ((flag = (call)) < 0) {                                               \
            accumulate_stats(&s, r);                                             \
            fail(r, diag, name, flag, t);                                        \
            goto done;                                                           \
        }                                                                        \
    } while (0)
    d.interval_start_s = 0.0;
    refresh_modes(&d, 0.0, y); /* a path shorter than the tendon starts at the floor */
    CHECK(CVodeInit(s.cvode, rhs, 0.0, s.y), "CVodeInit", 0.0);
    CHECK(CVodeSetUserData(s.cvode, &d), "CVodeSetUserData", 0.0);
#if SUNDIALS_VERSION_MAJOR >= 7
    CHECK(SUNContext_ClearErrHandlers(s.ctx), "SUNContext_ClearErrHandlers", 0.0);
    CHECK(SUNContext_PushErrHandler(s.ctx, keep_error, &d), "SUNContext_PushErrHandler", 0.0);
#else
    CHECK(CVodeSetErrHandlerFn(s.cvode, keep_error, &d), "CVodeSetErrHandlerFn", 0.0);
#endif
    CHECK(CVodeSVtolerances(s.cvode, opt->rtol, s.abstol), "CVodeSVtolerances", 0.0);
    CHECK(CVodeSetMaxNumSteps(s.cvode, opt->max_steps > 0 ? opt->max_steps : 100000),
          "CVodeSetMaxNumSteps", 0.0);
    s.A = SUNDenseMatrix(NSTATE, NSTATE, s.ctx);
    s.LS = s.A ? SUNLinSol_Dense(s.y, s.A, s.ctx) : NULL;
    if (!s.LS) {
        fail(r, diag, "SUNLinSol_Dense", 0, 0.0);
        goto done;
    }
    CHECK(CVodeSetLinearSolver(s.cvode, s.LS, s.A), "CVodeSetLinearSolver", 0.0);
    CHECK(CVodeRootInit(s.cvode, NROOTS, roots), "CVodeRootInit", 0.0);
    CHECK(CVodeSetNoInactiveRootWarn(s.cvode), "CVodeSetNoInactiveRootWarn", 0.0);
    CHECK(set_phase_roots(&s, &d), "CVodeSetRootDirection", 0.0);

    int nbp = breakpoints(d.muscle, T, &bp);
    if (nbp < 0) {
        fail(r, diag, "breakpoints", 0, 0.0);
        goto done;
    }
    const double dt = opt->sample_interval_s;
    const int keep = dt > 0.0;
    long next_sample = 0; /* index k of the next grid sample k*dt */
    double t = 0.0;
    for (int k = 0; k < nbp; k++) {
        double t_stop = bp[k];
        if (k > 0) {
            accumulate_stats(&s, r);
            refresh_modes(&d, t, y); /* the excitations jumped: modes may change */
            CHECK(CVodeReInit(s.cvode, t, s.y), "CVodeReInit", t);
            CHECK(set_phase_roots(&s, &d), "CVodeSetRootDirection", t);
            r->restarts++;
        }
        d.interval_start_s = t;
        CHECK(CVodeSetStopTime(s.cvode, t_stop), "CVodeSetStopTime", t);
        if (record(&d, t, y, r, keep)) { /* row at the interval start: right limit */
            fail(r, diag, "trajectory", 0, t);
            goto done;
        }
        while (keep && next_sample * dt <= t + 1e-12)
            next_sample++;
        while (t < t_stop) {
            double t_sample = next_sample * dt;
            double tout = keep && t_sample < t_stop - 1e-12 ? t_sample : t_stop;
            double t_reached = t;
            flag = CVode(s.cvode, tout, s.y, &t_reached, CV_NORMAL);
            if (flag < 0) {
                accumulate_stats(&s, r);
                fail(r, diag, "CVode", flag, t_reached);
                if (d.solver_message[0]) /* CVODE's own words, after the code's name */
                    snprintf(r->failure + strlen(r->failure),
                             sizeof r->failure - strlen(r->failure), " (%s)", d.solver_message);
                goto done;
            }
            t = t_reached;
            if (flag == CV_ROOT_RETURN) {
                handle_root(&d, &s, t, y, r);
                accumulate_stats(&s, r);
                CHECK(CVodeReInit(s.cvode, t, s.y), "CVodeReInit", t);
                CHECK(set_phase_roots(&s, &d), "CVodeSetRootDirection", t);
                CHECK(CVodeSetStopTime(s.cvode, t_stop), "CVodeSetStopTime", t);
                r->restarts++;
                continue;
            }
            if (flag == CV_TSTOP_RETURN)
                t = t_stop; /* CVODE returns exactly tstop; make it so bitwise */
            if (keep && t >= t_sample && t < t_stop) {
                if (record(&d, t, y, r, keep)) {
                    fail(r, diag, "trajectory", 0, t);
                    goto done;
                }
                next_sample++;
            }
        }
    }
    /* The end: left limits at T. */
    d.interval_start_s = -1.0;
    if (record(&d, T, y, r, keep)) {
        fail(r, diag, "trajectory", 0, T);
        goto done;
    }
    accumulate_stats(&s, r);
    r->ok = 1;
    r->x_final_m = block_position(&d, T, y);
    r->x_dot_final_m_s = block_velocity(&d, y);
    r->x_integral_m_s = y[IXINT];
    if (opt->motion == TOW_MOTION_SPEED)
        r->x_integral_m_s = opt->start_m * T + 0.5 * opt->speed_m_s * T * T;
    else if (opt->motion == TOW_MOTION_FIXED)
        r->x_integral_m_s = opt->start_m * T;
    r->work_J[0] = y[IW1];
    r->work_J[1] = y[IW2];
    {
        tow_muscle_eval ev;
        for (int i = 0; i < 2; i++) {
            eval_muscle(&d, i, T, y, r->x_final_m, &ev);
            r->final_force_N[i] = ev.tendon_force_N;
        }
    }
#undef CHECK
done:
    free(bp);
    solver_free(&s);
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

int tow_simulate(const tow_muscle *m1, const tow_muscle *m2, const tow_sim_options *opt,
                 tow_sim_result *r, tow_diag_list *diag)
{
    if (cmp_muscle(m1, m2) <= 0)
        return simulate_oriented(m1, m2, opt, r, diag);
    tow_sim_options mirrored = *opt;
    mirrored.start_m = -opt->start_m;
    mirrored.speed_m_s = -opt->speed_m_s;
    int rc = simulate_oriented(m2, m1, &mirrored, r, diag);
    mirror_result(r);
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
