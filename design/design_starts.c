/* design_starts.c - structured starts at the corners of the constraint set
 * (tow_design.h).
 *
 * Why corners: plain global search from scratch stalls far below what strong
 * designs reach (issue 13); the structure has to be in the starts. Strong
 * designs sit where the volume, power and excitation-integral limits meet:
 * the most force the volume allows at a short fiber, the vmax at which the
 * power limit binds too (F0 l0 <= V sigma0 and F0 vmax l0 <= P give vmax =
 * P / (V sigma0), 5 l0/s by default), the fastest activation with the
 * slowest deactivation the gap allows (tau_act 10 ms, tau_deact 50 ms: a
 * pulse train then holds activation highest), no pennation (but for one
 * long, fully pennate body), and the tendon
 * that puts the fiber near its optimal length when the block is centred.
 * The starts vary what is not pinned by a corner: the fiber length, the
 * tendon, and how the excitation integral is spent over the match. Each is
 * repaired into the constraints (legal as given). */
#include "tow_design.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define START_PERIOD_S 0.02     /* a train start's period: well below tau_deact */
#define SHAPE_COUNT 4           /* excitation shapes per body */
#define BODY_COUNT 5            /* fiber length and pennation corners */
#define TENDON_SHORTER 0.1      /* the second tendon: the fiber this fraction of l0 longer
                                   at the start (stronger once the block moves its way) */

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* Architecture of a corner start at fiber length l0 and pennation
 * pennation_deg; tendon_shift moves the fiber's start length by that
 * fraction of l0 (0: at optimal length). */
static void corner_body(const tow_design_space *s, double *v, double l0, double pennation_deg,
                        double tendon_shift)
{
    const tow_rules *r = s->rules;
    v[TOW_DV_FIBER_LENGTH] = clampd(l0, s->lo[TOW_DV_FIBER_LENGTH], s->hi[TOW_DV_FIBER_LENGTH]);
    l0 = v[TOW_DV_FIBER_LENGTH];
    v[TOW_DV_PENNATION] = clampd(pennation_deg, s->lo[TOW_DV_PENNATION], s->hi[TOW_DV_PENNATION]);
    /* The fiber's length along the tendon at its start length l (constant
     * thickness h = l0 sin(alpha0)): sqrt(l^2 - h^2). */
    double l = l0 * (1.0 + tendon_shift), h = l0 * sin(v[TOW_DV_PENNATION] * M_PI / 180.0);
    v[TOW_DV_MAX_FORCE] = s->hi[TOW_DV_MAX_FORCE];   /* repair lowers it onto the limits */
    v[TOW_DV_TENDON_SLACK] = clampd(TOW_PATH_LENGTH_M - sqrt(l * l - h * h),
                                    s->lo[TOW_DV_TENDON_SLACK], s->hi[TOW_DV_TENDON_SLACK]);
    double vmax = sqrt(s->lo[TOW_DV_VMAX] * s->hi[TOW_DV_VMAX]);
    if (r->volume_cm3.has_max && r->power_W.has_max) {
        /* The vmax at which volume and power limit F0 together. */
        double f_vol = tow_rules_force_at_volume_N(r, r->volume_cm3.max, l0);
        vmax = r->power_W.max / (f_vol * l0);
    }
    v[TOW_DV_VMAX] = clampd(vmax, s->lo[TOW_DV_VMAX], s->hi[TOW_DV_VMAX]);
    /* Fastest activation, slowest deactivation the gap allows (repair
     * moves them into the gap if the rules' ranges disagree). */
    double ta = s->lo[TOW_DV_TAU_ACT], td = s->hi[TOW_DV_TAU_DEACT];
    if (r->tau_gap_s.has_max)
        td = fmin(td, ta + r->tau_gap_s.max);
    v[TOW_DV_TAU_ACT] = ta;
    v[TOW_DV_TAU_DEACT] = clampd(td, s->lo[TOW_DV_TAU_DEACT], s->hi[TOW_DV_TAU_DEACT]);
}

/* Shape k of the mean excitation over time (t in [0, 1] of the match),
 * before scaling into the integral: even, falling, falling steeply (on the
 * shortest period: what the longest searches here ended on), a late half.
 * Rising shapes were tried and never led anywhere: the first pull decides. */
static double shape_at(int k, double t)
{
    switch (k) {
    case 0:  return 1.0;
    case 1:  return 1.4 - 0.8 * t;
    case 2:  return 1.6 - 1.2 * t;
    default: return t >= 0.4 ? 1.0 : 0.1;
    }
}

static const char *shape_name(int k)
{
    static const char *names[SHAPE_COUNT] = {"even", "falling", "fast falling", "late"};
    return names[k];
}

/* The excitation of shape k in the family's variables (repair then scales
 * the amounts into the integral limit). */
static void shape_excitation(const tow_design_space *s, double *v, int k)
{
    int e = TOW_DV_ARCH_COUNT, M = s->shape_count;
    double T = s->duration_s;
    switch (s->family) {
    case TOW_EXC_TRAIN:
        v[e] = clampd(k == 2 ? s->lo[e] : START_PERIOD_S, s->lo[e], s->hi[e]);
        v[e + 1] = 0.0;
        v[e + 2] = s->hi[e + 2];
        for (int j = 0; j < M; j++)
            v[e + TOW_DESIGN_TRAIN_VARS + j] =
                clampd(0.5 * shape_at(k, M > 1 ? (double)j / (M - 1) : 0.5), 0.0, 1.0);
        break;
    case TOW_EXC_GRID:
        for (int j = 0; j < M; j++)
            v[e + j] = clampd(0.5 * shape_at(k, (j + 0.5) / M), s->lo[e + j], s->hi[e + j]);
        break;
    case TOW_EXC_PULSES: {
        /* The issue-6 starts: one long pulse (even: constant, late: the last
         * half), or full pulses at the end of 2 or K periods. */
        int K = s->shape_count, l0i = e + 2 * K;
        int pulses = k == 0 || k == 3 ? 1 : k == 1 ? (K < 2 ? K : 2) : K;
        for (int q = 0; q < K; q++) {
            int j = q - (K - pulses);           /* used pulses last, so they sort last */
            double on = 0.0, off = 0.0, level = s->hi[l0i + q];
            if (j >= 0 && (k == 0 || k == 3)) {
                on = k == 0 ? 0.0 : 0.5 * T;
                off = T;
                level = k == 0 ? 0.5 : 1.0;
            } else if (j >= 0) {
                off = T * (j + 1) / pulses;
                on = off - 0.5 * T / pulses;
                level = 1.0;
            }
            v[e + 2 * q] = on;
            v[e + 2 * q + 1] = off;
            v[l0i + q] = clampd(level, s->lo[l0i + q], s->hi[l0i + q]);
        }
        break;
    }
    }
}

int tow_design_structured_starts(const tow_design_space *s, tow_design_point *pts,
                                 char (*names)[TOW_DESIGN_START_NAME_MAX], int max)
{
    double lo = s->lo[TOW_DV_FIBER_LENGTH], hi = s->hi[TOW_DV_FIBER_LENGTH];
    double pennate = s->hi[TOW_DV_PENNATION];
    /* Short fibers first (where strong designs are against strong fields),
     * then toward the middle; last a long, fully pennate fiber, the other
     * corner: a 20x budget against the sample entries ended there (l0 16.6
     * cm, 30 deg), which no short-fiber start reaches by local search. */
    const double l0s[BODY_COUNT] = {lo, lo * 1.25, lo * 1.6, sqrt(lo * hi), lo + 0.75 * (hi - lo)};
    const double alphas[BODY_COUNT] = {0, 0, 0, 0, pennate};
    const double tendon[2] = {0.0, TENDON_SHORTER};
    int n = 0;
    for (int b = 0; b < BODY_COUNT; b++)
        for (int t = 0; t < 2; t++)
            for (int k = 0; k < SHAPE_COUNT && n < max; k++) {
                double l0 = clampd(l0s[b], lo, hi);
                if (b > 0 && l0 == clampd(l0s[b - 1], lo, hi) && alphas[b] == alphas[b - 1])
                    continue;                   /* a narrow range repeats a body */
                double v[TOW_DESIGN_VARS_MAX] = {0};
                corner_body(s, v, l0, alphas[b], tendon[t]);
                shape_excitation(s, v, k);
                tow_design_decode(s, v, &pts[n]);
                tow_design_repair(s, &pts[n]);  /* one that cannot be repaired is still tried */
                char pen[32] = "";
                if (v[TOW_DV_PENNATION] > 0)
                    snprintf(pen, sizeof pen, " %.3g deg", v[TOW_DV_PENNATION]);
                snprintf(names[n], TOW_DESIGN_START_NAME_MAX, "l0 %.3g cm%s%s, %s %s",
                         100 * l0, pen, t ? ", short tendon" : "", shape_name(k),
                         tow_design_family_name(s->family));
                n++;
            }
    return n;
}
