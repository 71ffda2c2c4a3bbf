/* dp45.h - the baseline issue 16 measures the match against: a
 * hand-written Dormand-Prince 5(4) integrator of the same model at the
 * engine's tolerance (bench_match times it on the same pairs, interleaved
 * with the matches, so both see the same machine).
 *
 * A benchmark, never used by the product (the engine integrates with
 * SUNDIALS only). It is what a careful programmer writes without a library:
 * the physics is the engine's own pure functions (tow_muscle_evaluate), the
 * integrator is the textbook one (Hairer, Norsett & Wanner, "Solving ODEs
 * I", II.4-5: the DOPRI5 tableau, first-same-as-last, the scaled RMS error
 * norm, a PI step controller, the starting step of II.4), stopping at every
 * excitation breakpoint. The fiber floor is the SPEC's clamp inside the
 * right-hand side; a support contact (none of the bench pairs has one) is
 * found by halving the step and held while the net force presses. Same
 * tolerances as the engine: rtol 3e-8, 3e-10 m on x, ten times that on
 * the velocity, the largest step 10 ms. */
#ifndef TOW_DP45_H
#define TOW_DP45_H

#include "tow_bracket.h"

#include <math.h>
#include <string.h>

#define DP_N 7                         /* x, v, integral of x, a1, l1, a2, l2 */
#define DP_RTOL 3e-8
#define DP_ATOL_X 3e-10
#define DP_MAX_STEP_S 0.01

typedef struct {
    const tow_muscle *m[2];         /* muscle 1 (left), muscle 2 (right) */
    tow_muscle_cursor cur[2];       /* curve segments last looked up */
    double t0;                      /* start of the current stop interval, s */
    int at_support;                 /* 0 free, -1 resting at the left, +1 at the right */
    long rhs_evals;                 /* right-hand-side evaluations */
} dp_system;

/* The model's right-hand side: excitations as right limits at the
 * interval's start, left limits inside it (as the engine reads them). */
static void dp_rhs(dp_system *s, double t, const double *y, double *f, double *net_force)
{
    double x = s->at_support ? s->at_support * TOW_SUPPORT_GAP_M : y[0];
    double F[2];
    for (int i = 0; i < 2; i++) {
        double u = tow_muscle_excitation_from(s->m[i], t, t > s->t0, &s->cur[i].excitation);
        double mt = i == 0 ? TOW_PATH_LENGTH_M + x : TOW_PATH_LENGTH_M - x;
        tow_muscle_eval ev;
        tow_muscle_evaluate(s->m[i], u, mt, y[3 + 2 * i], y[4 + 2 * i], 0, &s->cur[i], &ev);
        f[3 + 2 * i] = ev.activation_dot;
        f[4 + 2 * i] = ev.fiber_length_dot;
        F[i] = ev.tendon_force_N;
    }
    double net = F[1] - F[0];
    *net_force = net;
    if (s->at_support) {
        f[0] = f[1] = 0.0;
    } else {
        f[0] = y[1];
        f[1] = net / TOW_BLOCK_MASS_KG;
    }
    f[2] = x;
    s->rhs_evals++;
}

/* Dormand-Prince 5(4) (DOPRI5). */
static const double C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9;
static const double A21 = 1.0 / 5;
static const double A31 = 3.0 / 40, A32 = 9.0 / 40;
static const double A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9;
static const double A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561,
                    A54 = -212.0 / 729;
static const double A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247,
                    A64 = 49.0 / 176, A65 = -5103.0 / 18656;
static const double A71 = 35.0 / 384, A73 = 500.0 / 1113, A74 = 125.0 / 192,
                    A75 = -2187.0 / 6784, A76 = 11.0 / 84;
static const double E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920,
                    E5 = -17253.0 / 339200, E6 = 22.0 / 525, E7 = -1.0 / 40;

static double dp_atol_of(int i)
{
    return i == 1 ? 10.0 * DP_ATOL_X : DP_ATOL_X;
}

/* One step of size h from (t, y) with k1 = f(t, y): the new state, k7 = f
 * there, and the scaled RMS norm of the error estimate. */
static double dp_step(dp_system *s, double t, const double *y, const double *k1, double h,
                      double *ynew, double *k7)
{
    double k2[DP_N], k3[DP_N], k4[DP_N], k5[DP_N], k6[DP_N], w[DP_N], net;
    for (int i = 0; i < DP_N; i++) w[i] = y[i] + h * A21 * k1[i];
    dp_rhs(s, t + C2 * h, w, k2, &net);
    for (int i = 0; i < DP_N; i++) w[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    dp_rhs(s, t + C3 * h, w, k3, &net);
    for (int i = 0; i < DP_N; i++) w[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    dp_rhs(s, t + C4 * h, w, k4, &net);
    for (int i = 0; i < DP_N; i++)
        w[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    dp_rhs(s, t + C5 * h, w, k5, &net);
    for (int i = 0; i < DP_N; i++)
        w[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    dp_rhs(s, t + h, w, k6, &net);
    for (int i = 0; i < DP_N; i++)
        ynew[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] +
                              A76 * k6[i]);
    dp_rhs(s, t + h, ynew, k7, &net);
    double sum = 0.0;
    for (int i = 0; i < DP_N; i++) {
        double e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] +
                        E7 * k7[i]);
        double sc = dp_atol_of(i) + DP_RTOL * fmax(fabs(y[i]), fabs(ynew[i]));
        sum += (e / sc) * (e / sc);
    }
    return sqrt(sum / DP_N);
}

/* Hairer's starting step (II.4): from the sizes of y, f and an Euler step. */
static double dp_initial_step(dp_system *s, double t, const double *y, const double *f0,
                           double h_max)
{
    double d0 = 0, d1 = 0, y1[DP_N], f1[DP_N], net;
    for (int i = 0; i < DP_N; i++) {
        double sc = dp_atol_of(i) + DP_RTOL * fabs(y[i]);
        d0 += (y[i] / sc) * (y[i] / sc);
        d1 += (f0[i] / sc) * (f0[i] / sc);
    }
    d0 = sqrt(d0 / DP_N);
    d1 = sqrt(d1 / DP_N);
    double h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    h0 = fmin(h0, h_max);
    for (int i = 0; i < DP_N; i++) y1[i] = y[i] + h0 * f0[i];
    dp_rhs(s, t + h0, y1, f1, &net);
    double d2 = 0;
    for (int i = 0; i < DP_N; i++) {
        double sc = dp_atol_of(i) + DP_RTOL * fabs(y[i]);
        d2 += ((f1[i] - f0[i]) / sc) * ((f1[i] - f0[i]) / sc);
    }
    d2 = sqrt(d2 / DP_N) / h0;
    double dm = fmax(d1, d2);
    double h1 = dm <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / dm, 1.0 / 5);
    return fmin(fmin(100 * h0, h1), h_max);
}

/* Breakpoints of both excitations in (0, 1), then 1. */
static int dp_breakpoints(const tow_muscle *m[2], double *out, int cap)
{
    int n = 0;
    for (int i = 0; i < 2; i++)
        for (int k = 0; m[i]->has_excitation && k < m[i]->excitation.n; k++) {
            double t = m[i]->excitation.x[k];
            if (t > 1e-10 && t < 1.0 - 1e-10 && n < cap - 1)
                out[n++] = t;
        }
    for (int i = 1; i < n; i++) /* insertion sort: a dozen points */
        for (int j = i; j > 0 && out[j] < out[j - 1]; j--) {
            double tmp = out[j];
            out[j] = out[j - 1];
            out[j - 1] = tmp;
        }
    int u = 0;
    for (int i = 0; i < n; i++)
        if (u == 0 || out[i] > out[u - 1] + 1e-10)
            out[u++] = out[i];
    out[u++] = 1.0;
    return u;
}

typedef struct {
    double x1_m;                    /* x at t = 1 s */
    long steps, rhs_evals;          /* accepted steps, evaluations */
} dp45_result;

static int dp45_simulate(const tow_muscle *m1, const tow_muscle *m2, dp45_result *out)
{
    dp_system s;
    memset(&s, 0, sizeof s);
    s.m[0] = m1;
    s.m[1] = m2;
    double y[DP_N] = {0}, f[DP_N], ynew[DP_N], fnew[DP_N], net;
    y[4] = tow_initial_fiber_length_norm(m1, TOW_PATH_LENGTH_M, 0);
    y[6] = tow_initial_fiber_length_norm(m2, TOW_PATH_LENGTH_M, 0);
    const tow_muscle *m[2] = {m1, m2};
    double bp[64];
    int nbp = dp_breakpoints(m, bp, 64);
    double t = 0.0, err_old = 1e-4;
    long steps = 0;
    for (int k = 0; k < nbp; k++) {
        double t_stop = bp[k];
        s.t0 = t;
        dp_rhs(&s, t, y, f, &net);                 /* right limits at the restart */
        double h = dp_initial_step(&s, t, y, f, fmin(DP_MAX_STEP_S, t_stop - t));
        while (t < t_stop) {
            int last = t + h >= t_stop - 1e-14 * fmax(1.0, fabs(t));
            double hh = last ? t_stop - t : h;
            double err = dp_step(&s, t, y, f, hh, ynew, fnew);
            if (!isfinite(err))
                return -1;
            if (err > 1.0) {                    /* rejected: shrink, no PI memory */
                h = hh * fmax(0.2, 0.9 * pow(err, -0.2));
                continue;
            }
            if (!s.at_support && fabs(ynew[0]) > TOW_SUPPORT_GAP_M) {
                /* The block would pass a support: halve toward the contact. */
                if (hh > 1e-12) {
                    h = hh / 2;
                    continue;
                }
                s.at_support = ynew[0] > 0 ? 1 : -1;
                ynew[0] = s.at_support * TOW_SUPPORT_GAP_M;
                ynew[1] = 0.0;                  /* perfectly inelastic */
            }
            double fac = 0.9 * pow(err, -0.7 / 5) * pow(err_old, 0.4 / 5); /* PI */
            fac = fmin(10.0, fmax(0.2, fac));
            err_old = fmax(err, 1e-4);
            t = last ? t_stop : t + hh;
            memcpy(y, ynew, sizeof y);
            memcpy(f, fnew, sizeof f);          /* first same as last */
            steps++;
            if (s.at_support) {                 /* leaves when the force pulls it away */
                dp_rhs(&s, t, y, f, &net);
                if (net * s.at_support < 0)
                    s.at_support = 0;
            }
            h = fmin(DP_MAX_STEP_S, hh * fac);
        }
    }
    out->x1_m = s.at_support ? s.at_support * TOW_SUPPORT_GAP_M : y[0];
    out->steps = steps;
    out->rhs_evals = s.rhs_evals;
    return 0;
}

#endif
