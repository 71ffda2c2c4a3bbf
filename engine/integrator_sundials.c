/* integrator_sundials.c - tow_integrator on ARKODE ERKStep and CVODE BDF.
 *
 * The two back ends differ only in creation and in the names of their
 * calls; everything else (contexts, vectors, error capture, counters) is
 * shared here, after the shape of SUNDIALS' serial examples. */
#include "integrator.h"
#include "integrator_vector.h"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <math.h>
#include <stdio.h>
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

/* Error test failures in a row before a step is given up (SUNDIALS: 7).
 * Where a fiber hovers at its floor with its tendon at slack, three kinks
 * of the right-hand side meet (the tendon curve starting at strain 0, the
 * pennation cosine reaching its floor 0.1, the floor itself); at rtol 1e-12
 * a step there was cut 7 times and the run failed (issue 17's adversarial
 * search). A few more cuts get past; runs that passed before are unchanged. */
#define TOW_MAX_ERROR_TEST_FAILS 20

_Static_assert(CV_SUCCESS == TOW_INTEG_OK && ARK_SUCCESS == TOW_INTEG_OK, "success codes");
_Static_assert(CV_TSTOP_RETURN == TOW_INTEG_TSTOP && ARK_TSTOP_RETURN == TOW_INTEG_TSTOP, "tstop");
_Static_assert(CV_ROOT_RETURN == TOW_INTEG_ROOT && ARK_ROOT_RETURN == TOW_INTEG_ROOT, "root");

struct tow_integrator {
    tow_solver_kind kind;       /* which SUNDIALS integrator */
    int n;                      /* number of states */
    int nroots;                 /* number of root functions */
    SUNContext ctx;
    N_Vector y;                 /* the state */
    N_Vector atol;              /* absolute tolerances */
    N_Vector dense;             /* dense output and error estimates are read into this */
    N_Vector weight;            /* the solver's error weights, read for a failure's cause */
    SUNMatrix A;                /* BDF only: Newton matrix */
    SUNLinearSolver LS;         /* BDF only: dense direct solver */
    void *mem;                  /* CVODE or ERKStep memory */
    int started;                /* mem has been initialized once */
    int controller;             /* ERK: ARKODE adaptivity method set, -1 ERKStep's default */
    double rtol;                /* ERK: relative tolerance of this run (error_weights) */
    tow_integ_rhs rhs;          /* the caller's right-hand side */
    tow_integ_roots roots;      /* the caller's root functions */
    void *user;                 /* their data */
    long total[3];              /* steps, RHS and linear-solver RHS evaluations this run */
    long seen[3];               /* the libraries' counters when last read */
    char message[200];          /* SUNDIALS' last error text */
};

/* ---- Callbacks: array views of the vectors ---------------------------------- */

/* Every vector here is a serial one (ours, or a clone of ours), so its
 * data is read with nvector_serial's macro: N_VGetArrayPointer is two calls
 * into Debian's unoptimized library, on every evaluation. */
static int rhs_adapter(sunrealtype t, N_Vector y, N_Vector ydot, void *p)
{
    tow_integrator *it = p;
    return it->rhs(t, NV_DATA_S(y), NV_DATA_S(ydot), it->user);
}

static int roots_adapter(sunrealtype t, N_Vector y, sunrealtype *g, void *p)
{
    tow_integrator *it = p;
    return it->roots(t, NV_DATA_S(y), g, it->user);
}

/* ERK's error weights, w_i = 1 / (rtol |y_i| + atol_i), the formula of
 * ARKODE's own arkEwtSetSV with the same operations in the same order (so
 * the same bits) in one pass: that routine makes three calls through the
 * vector's table and a fourth to check a minimum that is positive whenever
 * every atol_i is, as here (tow_integ_start); 2 % of a match's instructions. */
static int error_weights(N_Vector y, N_Vector w, void *p)
{
    const tow_integrator *it = p;
    const sunrealtype *yd = NV_DATA_S(y), *ad = NV_DATA_S(it->atol);
    sunrealtype *wd = NV_DATA_S(w);
    const sunrealtype rtol = it->rtol;
    for (int i = 0; i < it->n; i++)
        wd[i] = 1.0 / (rtol * fabs(yd[i]) + ad[i]);
    return 0;
}

/* SUNDIALS prints its errors on stderr by default; keep the text instead so
 * the caller reports it once, with the match it belongs to. */
#if SUNDIALS_VERSION_MAJOR >= 7
static void keep_error(int line, const char *func, const char *file, const char *msg,
                       SUNErrCode code, void *p, SUNContext ctx)
{
    (void)line; (void)file; (void)code; (void)ctx;
    tow_integrator *it = p;
    snprintf(it->message, sizeof it->message, "%s: %s", func ? func : "", msg ? msg : "");
}
#else
static void keep_error(int code, const char *module, const char *func, char *msg, void *p)
{
    (void)code; (void)module;
    tow_integrator *it = p;
    snprintf(it->message, sizeof it->message, "%s: %s", func ? func : "", msg ? msg : "");
}
#endif

/* ---- Life cycle ------------------------------------------------------------- */

tow_integrator *tow_integ_create(tow_solver_kind kind, int n, int nroots)
{
    tow_integrator *it = calloc(1, sizeof *it);
    if (!it)
        return NULL;
    it->kind = kind;
    it->controller = -1;
    it->n = n;
    it->nroots = nroots;
    if (SUNContext_Create(TOW_SUN_COMM, &it->ctx) != 0)
        goto fail;
#if SUNDIALS_VERSION_MAJOR >= 7
    if (SUNContext_ClearErrHandlers(it->ctx) || SUNContext_PushErrHandler(it->ctx, keep_error, it))
        goto fail;
#endif
    it->y = N_VNew_Serial(n, it->ctx);
    it->atol = N_VNew_Serial(n, it->ctx);
    it->dense = N_VNew_Serial(n, it->ctx);
    it->weight = N_VNew_Serial(n, it->ctx);
    if (!it->y || !it->atol || !it->dense || !it->weight)
        goto fail;
    N_VConst(0.0, it->y);
    N_VConst(0.0, it->dense); /* a failure before any step leaves no estimates */
    N_VConst(0.0, it->weight);
    /* Fused vector operations: with 7-9 states, the per-call overhead of
     * separate N_VLinearSum calls is most of an explicit step's cost. The
     * solvers' work vectors are clones of y and inherit the setting. */
    if (N_VEnableFusedOps_Serial(it->y, SUNTRUE) != 0)
        goto fail;
    /* ... and the hot kernels compiled with optimization (integrator_vector.c:
     * Debian's SUNDIALS is built without), same values bit for bit. */
    if (tow_vector_use_fast_kernels(it->y) || tow_vector_use_fast_kernels(it->atol))
        goto fail;
    if (kind == TOW_SOLVER_BDF) {
        it->A = SUNDenseMatrix(n, n, it->ctx);
        it->LS = it->A ? SUNLinSol_Dense(it->y, it->A, it->ctx) : NULL;
        if (!it->LS)
            goto fail;
        it->mem = CVodeCreate(CV_BDF, it->ctx);
    } else {
        it->mem = ERKStepCreate(rhs_adapter, 0.0, it->y, it->ctx);
    }
    if (!it->mem)
        goto fail;
    return it;
fail:
    tow_integ_free(it);
    return NULL;
}

void tow_integ_free(tow_integrator *it)
{
    if (!it)
        return;
    if (it->mem) {
        if (it->kind == TOW_SOLVER_BDF)
            CVodeFree(&it->mem);
        else
            ERKStepFree(&it->mem);
    }
    if (it->LS) SUNLinSolFree(it->LS);
    if (it->A) SUNMatDestroy(it->A);
    if (it->atol) N_VDestroy(it->atol);
    if (it->dense) N_VDestroy(it->dense);
    if (it->weight) N_VDestroy(it->weight);
    if (it->y) N_VDestroy(it->y);
    if (it->ctx) SUNContext_Free(&it->ctx);
    free(it);
}

double *tow_integ_state(tow_integrator *it) { return N_VGetArrayPointer(it->y); }

/* ---- Counters: the totals since tow_integ_start are folded in at every
 * restart and at the end, each counter on its own (see tow_integ_restart
 * for what CVODE resets when). ------------------------------------------ */

enum { COUNT_STEPS, COUNT_RHS, COUNT_LS_RHS, NCOUNT };

static void read_counts(tow_integrator *it, long c[NCOUNT])
{
    c[COUNT_STEPS] = c[COUNT_RHS] = c[COUNT_LS_RHS] = 0;
    if (it->kind == TOW_SOLVER_BDF) {
        if (CVodeGetNumSteps(it->mem, &c[COUNT_STEPS]) != CV_SUCCESS) c[COUNT_STEPS] = 0;
        if (CVodeGetNumRhsEvals(it->mem, &c[COUNT_RHS]) != CV_SUCCESS) c[COUNT_RHS] = 0;
        if (CVodeGetNumLinRhsEvals(it->mem, &c[COUNT_LS_RHS]) != CVLS_SUCCESS) c[COUNT_LS_RHS] = 0;
    } else {
        if (ERKStepGetNumSteps(it->mem, &c[COUNT_STEPS]) != ARK_SUCCESS) c[COUNT_STEPS] = 0;
        if (ERKStepGetNumRhsEvals(it->mem, &c[COUNT_RHS]) != ARK_SUCCESS) c[COUNT_RHS] = 0;
    }
}

/* Fold the counters' movement since the last look into the totals. */
static void update_counts(tow_integrator *it)
{
    long c[NCOUNT];
    read_counts(it, c);
    for (int k = 0; k < NCOUNT; k++) {
        /* a counter that went back was reset: all of its new value is new work */
        it->total[k] += c[k] >= it->seen[k] ? c[k] - it->seen[k] : c[k];
        it->seen[k] = c[k];
    }
}

void tow_integ_stats(tow_integrator *it, long *steps, long *rhs_evals)
{
    update_counts(it);
    *steps = it->total[COUNT_STEPS];
    *rhs_evals = it->total[COUNT_RHS] + it->total[COUNT_LS_RHS];
}

/* ---- Runs -------------------------------------------------------------------- */

int tow_integ_start(tow_integrator *it, double t0, double rtol, const double *atol,
                    long max_steps, double max_step, tow_integ_rhs rhs,
                    tow_integ_roots roots, void *user)
{
    int flag;
    it->rhs = rhs;
    it->roots = roots;
    it->user = user;
    it->message[0] = 0;
    memcpy(N_VGetArrayPointer(it->atol), atol, (size_t)it->n * sizeof *atol);
    if (it->kind == TOW_SOLVER_BDF) {
        if (!it->started) {
            if ((flag = CVodeInit(it->mem, rhs_adapter, t0, it->y)) < 0) return flag;
            if ((flag = CVodeSetLinearSolver(it->mem, it->LS, it->A)) < 0) return flag;
            if ((flag = CVodeRootInit(it->mem, it->nroots, roots_adapter)) < 0) return flag;
            if ((flag = CVodeSetNoInactiveRootWarn(it->mem)) < 0) return flag;
#if SUNDIALS_VERSION_MAJOR < 7
            if ((flag = CVodeSetErrHandlerFn(it->mem, keep_error, it)) < 0) return flag;
#endif
        } else if ((flag = CVodeReInit(it->mem, t0, it->y)) < 0) {
            return flag;
        }
        if ((flag = CVodeSetUserData(it->mem, it)) < 0) return flag;
        if ((flag = CVodeSVtolerances(it->mem, rtol, it->atol)) < 0) return flag;
        if ((flag = CVodeSetMaxNumSteps(it->mem, max_steps)) < 0) return flag;
        if ((flag = CVodeSetMaxErrTestFails(it->mem, TOW_MAX_ERROR_TEST_FAILS)) < 0) return flag;
        if ((flag = CVodeSetMaxStep(it->mem, max_step)) < 0) return flag;
    } else {
        if (!it->started) {
            if ((flag = ERKStepSetTableNum(it->mem, ARKODE_CASH_KARP_6_4_5)) < 0) return flag;
            if ((flag = ERKStepRootInit(it->mem, it->nroots, roots_adapter)) < 0) return flag;
            if ((flag = ERKStepSetNoInactiveRootWarn(it->mem)) < 0) return flag;
#if SUNDIALS_VERSION_MAJOR < 7
            if ((flag = ERKStepSetErrHandlerFn(it->mem, keep_error, it)) < 0) return flag;
#endif
        }
        /* ReInit, not Reset: a run must not inherit the step-size
         * controller's history from the previous run on this workspace, or
         * results would depend on which match a thread played before. */
        if ((flag = ERKStepReInit(it->mem, rhs_adapter, t0, it->y)) < 0) return flag;
        if ((flag = ERKStepSetUserData(it->mem, it)) < 0) return flag;
        for (int i = 0; i < it->n; i++)
            if (!(atol[i] > 0.0))
                return ARK_ILL_INPUT; /* the weights' denominator must stay positive */
        it->rtol = rtol;
        if ((flag = ERKStepWFtolerances(it->mem, error_weights)) < 0) return flag;
        if ((flag = ERKStepSetMaxNumSteps(it->mem, max_steps)) < 0) return flag;
        /* Let the step grow whenever the controller asks. ARKODE's default
         * keeps h unless it can grow 1.5-fold, which for this problem costs
         * 14 % more steps at the same accuracy (README, "Performance"). */
        if ((flag = ERKStepSetFixedStepBounds(it->mem, 1.0, 1.0)) < 0) return flag;
        if ((flag = ERKStepSetMaxErrTestFails(it->mem, TOW_MAX_ERROR_TEST_FAILS)) < 0) return flag;
        if ((flag = ERKStepSetMaxStep(it->mem, max_step)) < 0) return flag;
    }
    it->started = 1;
    read_counts(it, it->seen); /* counters that survive a reset start from here */
    if (it->kind == TOW_SOLVER_BDF) /* ... which CVODE's do not (see tow_integ_restart) */
        memset(it->seen, 0, sizeof it->seen);
    memset(it->total, 0, sizeof it->total);
    return 0;
}

int tow_integ_restart(tow_integrator *it, double t)
{
    update_counts(it);
    int flag = it->kind == TOW_SOLVER_BDF ? CVodeReInit(it->mem, t, it->y)
                                          : ERKStepReset(it->mem, t, it->y);
    /* CVodeReInit zeroes its counters now and the linear solver's at the
     * next integration call, before anything is counted again. */
    if (it->kind == TOW_SOLVER_BDF)
        memset(it->seen, 0, sizeof it->seen);
    return flag;
}

int tow_integ_set_controller(tow_integrator *it, int method)
{
    if (method == it->controller)
        return 0;
    if (method < 0 || it->controller >= 0)
        return -1; /* ERKStep's default cannot be had back */
    it->controller = method;
    if (it->kind == TOW_SOLVER_BDF)
        return 0;
    return ERKStepSetAdaptivityMethod(it->mem, method, SUNTRUE, SUNFALSE, NULL);
}

int tow_integ_controller(const tow_integrator *it) { return it->controller; }

int tow_integ_set_stop_time(tow_integrator *it, double t_stop)
{
    return it->kind == TOW_SOLVER_BDF ? CVodeSetStopTime(it->mem, t_stop)
                                      : ERKStepSetStopTime(it->mem, t_stop);
}

int tow_integ_set_root_directions(tow_integrator *it, int *directions)
{
    return it->kind == TOW_SOLVER_BDF ? CVodeSetRootDirection(it->mem, directions)
                                      : ERKStepSetRootDirection(it->mem, directions);
}

int tow_integ_advance(tow_integrator *it, double tout, double *t_reached)
{
    sunrealtype t = *t_reached;
    int flag = it->kind == TOW_SOLVER_BDF ? CVode(it->mem, tout, it->y, &t, CV_NORMAL)
                                          : ERKStepEvolve(it->mem, tout, it->y, &t, ARK_NORMAL);
    *t_reached = t;
    /* Both libraries number their successes alike: 0 success, 1 stop time, 2 root. */
    return flag;
}

int tow_integ_step(tow_integrator *it, double tout, double *t_reached)
{
    sunrealtype t = *t_reached;
    int flag = it->kind == TOW_SOLVER_BDF ? CVode(it->mem, tout, it->y, &t, CV_ONE_STEP)
                                          : ERKStepEvolve(it->mem, tout, it->y, &t, ARK_ONE_STEP);
    *t_reached = t;
    return flag;
}

int tow_integ_set_max_steps(tow_integrator *it, long max_steps)
{
    return it->kind == TOW_SOLVER_BDF ? CVodeSetMaxNumSteps(it->mem, max_steps)
                                      : ERKStepSetMaxNumSteps(it->mem, max_steps);
}

int tow_integ_dense(tow_integrator *it, double t, double *y_out)
{
    int flag = it->kind == TOW_SOLVER_BDF ? CVodeGetDky(it->mem, t, 0, it->dense)
                                          : ERKStepGetDky(it->mem, t, 0, it->dense);
    if (flag < 0)
        return flag;
    memcpy(y_out, N_VGetArrayPointer(it->dense), (size_t)it->n * sizeof *y_out);
    return 0;
}

int tow_integ_worst_component(tow_integrator *it)
{
    int flag;
    if (it->kind == TOW_SOLVER_BDF) {
        if ((flag = CVodeGetEstLocalErrors(it->mem, it->dense)) < 0 ||
            (flag = CVodeGetErrWeights(it->mem, it->weight)) < 0)
            return -1;
    } else if ((flag = ERKStepGetEstLocalErrors(it->mem, it->dense)) < 0 ||
               (flag = ERKStepGetErrWeights(it->mem, it->weight)) < 0) {
        return -1;
    }
    const double *e = N_VGetArrayPointer(it->dense), *w = N_VGetArrayPointer(it->weight);
    int worst = -1;
    double most = 0.0;
    for (int i = 0; i < it->n; i++) {
        double v = fabs(e[i] * w[i]);
        if (isnan(v))
            return i; /* a state that is no number any more is the cause */
        if (v > most) {
            most = v;
            worst = i;
        }
    }
    return worst;
}

int tow_integ_roots_found(tow_integrator *it, int *found)
{
    return it->kind == TOW_SOLVER_BDF ? CVodeGetRootInfo(it->mem, found)
                                      : ERKStepGetRootInfo(it->mem, found);
}

void tow_integ_flag_name(const tow_integrator *it, int flag, char *buf, size_t size)
{
    /* SUNDIALS allocates the name; copy it and give it back. */
    char *name = it->kind == TOW_SOLVER_BDF ? CVodeGetReturnFlagName(flag)
                                            : ERKStepGetReturnFlagName(flag);
    snprintf(buf, size, "%s", name ? name : "unknown");
    free(name);
}

const char *tow_integ_message(const tow_integrator *it) { return it->message; }
