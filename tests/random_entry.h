/* random_entry.h - random legal tug-of-war muscles (SPEC section 5's
 * default rules), for the convergence study, the benchmark and the
 * robustness sweep. Deterministic: splitmix64 from a seed. */
#ifndef TOW_RANDOM_ENTRY_H
#define TOW_RANDOM_ENTRY_H

#include "engine_fixture.h"

#include <stdint.h>

typedef struct {
    uint64_t state;
} rnd_state;

static inline double rnd_uniform(rnd_state *r, double lo, double hi)
{
    uint64_t z = (r->state += 0x9E3779B97F4A7C15ull); /* splitmix64 */
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (double)(z >> 11) / 9007199254740992.0;
}

/* A legal muscle: every limit of the default rules respected, with a random
 * excitation of one of three kinds (on/off steps, linear, spline) scaled so
 * that its clamped integral over the match is at most 0.5. */
static inline void random_legal_muscle(tow_muscle *m, const char *name, rnd_state *r)
{
    double l0 = rnd_uniform(r, 0.05, 0.2);
    double vmax = rnd_uniform(r, 2.0, 10.0);
    double f_vol = 3500.0 / (l0 * 100.0), f_pow = 175.0 / (vmax * l0);
    double fmax = f_vol < f_pow ? f_vol : f_pow;
    double F0 = fmax * rnd_uniform(r, 0.3, 1.0);
    double lsT = rnd_uniform(r, 0.1, 0.3);
    double alpha = rnd_uniform(r, 0.0, 30.0);
    double ta = rnd_uniform(r, 0.010, 0.020);
    double gap_lo = 0.04 - ta > 0.03 ? 0.04 - ta : 0.03;
    double gap_hi = 0.06 - ta < 0.04 ? 0.06 - ta : 0.04;
    double td = ta + rnd_uniform(r, gap_lo, gap_hi);
    int kind_pick = (int)rnd_uniform(r, 0.0, 3.0);
    tow_fn_kind kind = kind_pick == 0 ? TOW_FN_STEP : kind_pick == 1 ? TOW_FN_LINEAR
                                                                     : TOW_FN_NATURAL_CUBIC;
    double t[12], u[12];
    int n = 2 + (int)rnd_uniform(r, 0.0, 9.0);
    for (int i = 0; i < n; i++) {
        t[i] = i == 0 ? 0.0 : t[i - 1] + rnd_uniform(r, 0.02, 2.0 / n);
        u[i] = kind == TOW_FN_STEP ? (rnd_uniform(r, 0, 1) < 0.5 ? 0.0 : 1.0) : rnd_uniform(r, 0, 1);
    }
    fixture_muscle(m, name, F0, l0, lsT, alpha, vmax, ta, td, kind, t, u, n);
    for (int iter = 0; iter < 20; iter++) {
        double integral = tow_muscle_excitation_integral(m, 0.0, 1.0);
        if (integral <= 0.5)
            break;
        /* scale the levels down (steps become partial excitations) */
        double scale = 0.5 / integral * 0.999;
        for (int i = 0; i < n; i++)
            u[i] *= scale;
        tow_function_free(&m->excitation);
        tow_function_init(&m->excitation, kind, TOW_EXTEND_HOLD, t, u, n);
    }
}

#endif
