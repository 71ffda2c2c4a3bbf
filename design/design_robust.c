/* design_robust.c - the perturbed copies a candidate is judged with
 * (tow_design.h).
 *
 * Why: margins between strong designs are knife-edged (issue 13: moving lsT
 * by 0.25 mm flipped a match by 30 mm against a near-mirror body). A search
 * that scores only the exact vector finds such edges and sits on them; what
 * a student then writes, rounded, or what meets a slightly different
 * opponent, loses. So each candidate is also played as a few copies moved by
 * the precision a student writes, and its score per opponent is the worst of
 * them: an edge is worth nothing unless the neighbourhood holds it too.
 *
 * The copies come in mirrored pairs (+delta, -delta) so that they bracket
 * the candidate; the signs per variable come from splitmix64 of the user's
 * seed, so the same seed always judges by the same copies. */
#include "tow_design.h"

#include <string.h>

/* The precision of a student's file, per kind of variable. */
#define PREC_FORCE_N       0.5     /* F0 written to the half newton */
#define PREC_LENGTH_M      2.5e-4  /* lengths to a quarter millimetre */
#define PREC_ANGLE_DEG     0.25    /* pennation to a quarter degree */
#define PREC_VMAX          0.025   /* vmax (a timescale of 0.2 s to 1 ms) */
#define PREC_TIME_S        2.5e-4  /* time constants and periods to a quarter millisecond */
#define PREC_SWITCH_S      5e-4    /* a switching time to half a millisecond */
#define PREC_FRACTION      0.005   /* levels, duties: half a percent */
#define PREC_PHASE         0.02    /* a train's phase: 2 % of its period */

double tow_design_precision(const tow_design_space *s, int i)
{
    switch (i) {
    case TOW_DV_MAX_FORCE:    return PREC_FORCE_N;
    case TOW_DV_FIBER_LENGTH: return PREC_LENGTH_M;
    case TOW_DV_TENDON_SLACK: return PREC_LENGTH_M;
    case TOW_DV_PENNATION:    return PREC_ANGLE_DEG;
    case TOW_DV_VMAX:         return PREC_VMAX;
    case TOW_DV_TAU_ACT:      return PREC_TIME_S;
    case TOW_DV_TAU_DEACT:    return PREC_TIME_S;
    default: break;
    }
    int k = i - TOW_DV_ARCH_COUNT;
    switch (s->family) {
    case TOW_EXC_TRAIN:
        return k == 0 ? PREC_TIME_S : k == 1 ? PREC_PHASE : PREC_FRACTION;
    case TOW_EXC_PULSES:
        return k < 2 * s->shape_count ? PREC_SWITCH_S : PREC_FRACTION;
    case TOW_EXC_GRID:
        return PREC_FRACTION;
    }
    return 0.0;
}

/* splitmix64 of (seed, pair, variable): one independent bit per variable. */
static int sign_of(uint64_t seed, int pair, int var)
{
    uint64_t state = seed ^ (0x9E3779B97F4A7C15ull * (uint64_t)(pair + 1)) ^
                     ((uint64_t)(var + 1) << 32);
    return (tow_bracket_splitmix64(&state) >> 63) ? 1 : -1;
}

void tow_design_variant(const tow_design_space *s, const tow_design_point *p, uint64_t seed,
                        int j, tow_design_point *out)
{
    int pair = (j - 1) / 2, mirrored = (j - 1) % 2;
    double v[TOW_DESIGN_VARS_MAX];
    memcpy(v, p->v, sizeof v);
    for (int i = 0; i < s->var_count; i++) {
        double d = sign_of(seed, pair, i) * tow_design_precision(s, i);
        v[i] += mirrored ? -d : d;
    }
    tow_design_decode(s, v, out);       /* clamps to the box */
    /* A student's rounded file must be legal too (and the pipeline plays no
     * illegal file): a copy that left a limit goes back inside it. */
    tow_design_repair(s, out);
}
