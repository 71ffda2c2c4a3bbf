/* design_space.c - the design variables and their bounds (tow_design.h).
 *
 * A design vector holds the seven architecture variables, then the
 * excitation variables of one family (design_excitation.c turns them into
 * step points):
 *   train   period (s), phase (fraction of a period), level, M duty knots
 *   pulses  2K switching times (s), K levels
 *   grid    M slot levels
 * Every vector in the box means some legal-looking excitation (the decoders
 * have no holes), so the optimizer never meets an undefined point.
 *
 * All limits come from the rules struct. A limit the rules switch off falls
 * back to the search box below, which is no rule, only where to look. */
#include "tow_design.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Search box where the rules give no limit (documented in docs/design.md). */
#define BOX_L0_MIN_M       0.01
#define BOX_L0_MAX_M       0.5
#define BOX_LST_MIN_M      0.01
#define BOX_LST_MAX_M      TOW_PATH_LENGTH_M /* longer than the path: slack for the whole match */
#define BOX_ALPHA_MAX_DEG  60.0
#define BOX_VMAX_MIN       1.0
#define BOX_VMAX_MAX       20.0
#define BOX_TAU_ACT_MIN_S  0.005
#define BOX_TAU_ACT_MAX_S  0.05
#define BOX_TAU_DEACT_MIN_S 0.01
#define BOX_TAU_DEACT_MAX_S 0.2
#define BOX_F0_MAX_N       5000.0
#define F0_RANGE_RATIO     1e-3   /* lowest F0 searched, as a fraction of the highest */

const char *tow_design_family_name(tow_design_family f)
{
    switch (f) {
    case TOW_EXC_TRAIN:  return "train";
    case TOW_EXC_PULSES: return "pulses";
    case TOW_EXC_GRID:   return "grid";
    }
    return "?";
}

int tow_design_family_parse(const char *word, tow_design_family *out)
{
    for (int f = 0; f < TOW_EXC_FAMILY_COUNT; f++)
        if (!strcmp(word, tow_design_family_name((tow_design_family)f))) {
            *out = (tow_design_family)f;
            return 0;
        }
    return -1;
}

static void range(const tow_rules_range *r, double box_lo, double box_hi, double *lo, double *hi)
{
    *lo = r->has_min ? r->min : box_lo;
    *hi = r->has_max ? r->max : box_hi;
}

static void add_constraint(tow_design_space *s, tow_design_quantity q, const tow_rules_range *r,
                           double typical, const char *name, const char *unit)
{
    for (int side = 0; side < 2; side++) {
        int has = side ? r->has_max : r->has_min;
        if (!has || s->constraint_count >= TOW_DESIGN_CONSTRAINTS_MAX)
            continue;
        tow_design_constraint *c = &s->constraints[s->constraint_count++];
        c->quantity = q;
        c->is_max = side;
        c->limit = side ? r->max : r->min;
        c->scale = fabs(c->limit) > 0 ? fabs(c->limit) : typical;
        c->name = name;
        c->unit = unit;
    }
}

/* The family's variables: their count, and whether the rules leave room. */
static int init_excitation(tow_design_space *s, int shape, tow_diag_list *diag)
{
    const tow_rules *rules = s->rules;
    int defaults[TOW_EXC_FAMILY_COUNT] = {TOW_DESIGN_KNOTS_DEFAULT, TOW_DESIGN_PULSES_DEFAULT,
                                          TOW_DESIGN_SLOTS_DEFAULT};
    int limits[TOW_EXC_FAMILY_COUNT] = {TOW_DESIGN_SHAPE_MAX, TOW_DESIGN_PULSES_MAX,
                                        TOW_DESIGN_SHAPE_MAX};
    int lowest[TOW_EXC_FAMILY_COUNT] = {1, 1, 1};
    const char *what[TOW_EXC_FAMILY_COUNT] = {"duty knots", "excitation pulses", "grid slots"};
    int f = (int)s->family;
    if (shape == 0)
        shape = defaults[f];
    if (shape < lowest[f] || shape > limits[f]) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: %d %s; %d to %d allowed", shape,
                     what[f], lowest[f], limits[f]);
        return -1;
    }
    s->shape_count = shape;
    int e = TOW_DV_ARCH_COUNT;
    /* The levels: the rules' point range within the clamp range [0, 1] (a
     * value outside [0, 1] would be clamped by the engine and only waste search). */
    double u_lo = rules->excitation_value.has_min ? fmax(0.0, rules->excitation_value.min) : 0.0;
    double u_hi = rules->excitation_value.has_max ? fmin(1.0, rules->excitation_value.max) : 1.0;
    s->level_min = u_lo;
    s->points_max = TOW_DESIGN_POINTS_MAX;
    if (rules->has_excitation_points_max && rules->excitation_points_max < s->points_max)
        s->points_max = rules->excitation_points_max;
    int need = 0;                       /* points the family may produce */
    switch (s->family) {
    case TOW_EXC_TRAIN: {
        s->var_count = e + TOW_DESIGN_TRAIN_VARS + shape;
        /* The shortest period whose pulses all fit in the points allowed:
         * at most 2 points per period, one at t = 0, and one more for a
         * pulse cut by t = 0. */
        double period_min = TOW_DESIGN_PERIOD_MIN_S;
        int periods_fit = (s->points_max - 3) / 2;
        if (periods_fit < 1) {
            need = 5;
            break;
        }
        if (s->duration_s / periods_fit > period_min)
            period_min = s->duration_s / periods_fit;
        s->lo[e] = period_min;
        s->hi[e] = fmax(period_min, TOW_DESIGN_PERIOD_MAX_S);
        s->lo[e + 1] = 0.0;             /* phase: a fraction of the period */
        s->hi[e + 1] = 1.0;
        s->lo[e + 2] = u_lo;            /* level of every pulse */
        s->hi[e + 2] = u_hi;
        for (int k = 0; k < shape; k++) {
            s->lo[e + 3 + k] = 0.0;     /* duty: on-time / period */
            s->hi[e + 3 + k] = 1.0;
        }
        break;
    }
    case TOW_EXC_PULSES:
        s->var_count = e + 3 * shape;
        for (int k = 0; k < 2 * shape; k++) {
            s->lo[e + k] = 0.0;
            s->hi[e + k] = s->duration_s;
        }
        for (int k = 0; k < shape; k++) {
            s->lo[e + 2 * shape + k] = u_lo;
            s->hi[e + 2 * shape + k] = u_hi;
        }
        need = 2 * shape + 1;
        break;
    case TOW_EXC_GRID:
        s->var_count = e + shape;
        for (int k = 0; k < shape; k++) {
            s->lo[e + k] = u_lo;
            s->hi[e + k] = u_hi;
        }
        need = shape + 1;
        break;
    }
    if (need > s->points_max) {
        tow_diag_add(diag, TOW_DIAG_ERROR, rules->path, 0,
                     "design: %d %s need up to %d excitation points; %d allowed (use fewer)",
                     shape, what[f], need, s->points_max);
        return -1;
    }
    return 0;
}

int tow_design_space_init(tow_design_space *s, const tow_rules *rules, tow_design_family family,
                          int shape, tow_diag_list *diag)
{
    memset(s, 0, sizeof *s);
    s->rules = rules;
    s->family = family;
    s->duration_s = TOW_MATCH_DURATION_S;
    if ((int)family < 0 || (int)family >= TOW_EXC_FAMILY_COUNT) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: unknown excitation family");
        return -1;
    }

    range(&rules->fiber_length_m, BOX_L0_MIN_M, BOX_L0_MAX_M, &s->lo[TOW_DV_FIBER_LENGTH],
          &s->hi[TOW_DV_FIBER_LENGTH]);
    range(&rules->tendon_slack_length_m, BOX_LST_MIN_M, BOX_LST_MAX_M, &s->lo[TOW_DV_TENDON_SLACK],
          &s->hi[TOW_DV_TENDON_SLACK]);
    range(&rules->pennation_deg, 0.0, BOX_ALPHA_MAX_DEG, &s->lo[TOW_DV_PENNATION],
          &s->hi[TOW_DV_PENNATION]);
    range(&rules->vmax_per_s, BOX_VMAX_MIN, BOX_VMAX_MAX, &s->lo[TOW_DV_VMAX], &s->hi[TOW_DV_VMAX]);
    range(&rules->tau_act_s, BOX_TAU_ACT_MIN_S, BOX_TAU_ACT_MAX_S, &s->lo[TOW_DV_TAU_ACT],
          &s->hi[TOW_DV_TAU_ACT]);
    range(&rules->tau_deact_s, BOX_TAU_DEACT_MIN_S, BOX_TAU_DEACT_MAX_S, &s->lo[TOW_DV_TAU_DEACT],
          &s->hi[TOW_DV_TAU_DEACT]);
    /* Lengths, speeds and time constants must be positive for the model to build. */
    if (s->lo[TOW_DV_FIBER_LENGTH] <= 0) s->lo[TOW_DV_FIBER_LENGTH] = BOX_L0_MIN_M;
    if (s->lo[TOW_DV_TENDON_SLACK] <= 0) s->lo[TOW_DV_TENDON_SLACK] = BOX_LST_MIN_M;
    if (s->hi[TOW_DV_TENDON_SLACK] < s->lo[TOW_DV_TENDON_SLACK])
        s->hi[TOW_DV_TENDON_SLACK] = s->lo[TOW_DV_TENDON_SLACK];
    if (s->lo[TOW_DV_VMAX] <= 0) s->lo[TOW_DV_VMAX] = BOX_VMAX_MIN;
    if (s->lo[TOW_DV_TAU_ACT] <= 0) s->lo[TOW_DV_TAU_ACT] = BOX_TAU_ACT_MIN_S;
    if (s->lo[TOW_DV_TAU_DEACT] <= 0) s->lo[TOW_DV_TAU_DEACT] = BOX_TAU_DEACT_MIN_S;

    /* F0 has no range of its own: the most force the volume and power limits
     * allow anywhere in the box (shortest, slowest fiber) bounds it. */
    double l0_lo = s->lo[TOW_DV_FIBER_LENGTH], vmax_lo = s->lo[TOW_DV_VMAX];
    double f_hi = BOX_F0_MAX_N;
    if (rules->volume_cm3.has_max && rules->sigma0_N_per_cm2 > 0)
        f_hi = fmin(f_hi, tow_rules_force_at_volume_N(rules, rules->volume_cm3.max, l0_lo));
    if (rules->power_W.has_max)
        f_hi = fmin(f_hi, tow_rules_force_at_power_N(rules->power_W.max, vmax_lo, l0_lo));
    s->hi[TOW_DV_MAX_FORCE] = f_hi;
    s->lo[TOW_DV_MAX_FORCE] = f_hi * F0_RANGE_RATIO;

    if (init_excitation(s, shape, diag) != 0)
        return -1;

    for (int i = 0; i < s->var_count; i++)
        if (!(s->lo[i] <= s->hi[i]) || !isfinite(s->lo[i]) || !isfinite(s->hi[i])) {
            char nb[32];
            tow_diag_add(diag, TOW_DIAG_ERROR, rules->path, 0,
                         "design: the rules leave no room for %s (from %g to %g)",
                         tow_design_var_name(s, i, nb, sizeof nb), s->lo[i], s->hi[i]);
            return -1;
        }
    if (!(rules->sigma0_N_per_cm2 > 0)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, rules->path, 0, "design: sigma0 must be positive");
        return -1;
    }

    add_constraint(s, TOW_DQ_VOLUME, &rules->volume_cm3, 100.0, "volume", "cm^3");
    add_constraint(s, TOW_DQ_POWER, &rules->power_W, 100.0, "power", "W");
    add_constraint(s, TOW_DQ_EXCITATION_INTEGRAL, &rules->excitation_integral_s, 0.5,
                   "excitation_integral", "s");
    add_constraint(s, TOW_DQ_TAU_GAP, &rules->tau_gap_s, 0.03, "tau_gap", "s");
    return 0;
}

const char *tow_design_var_name(const tow_design_space *s, int i, char *buf, size_t size)
{
    static const char *arch[TOW_DV_ARCH_COUNT] = {"F0_N", "l0_m", "lsT_m", "alpha0_deg",
                                                  "vmax_per_s", "tau_act_s", "tau_deact_s"};
    static const char *train[TOW_DESIGN_TRAIN_VARS] = {"period_s", "phase", "level"};
    int k = i - TOW_DV_ARCH_COUNT, K = s->shape_count;
    if (i < 0 || i >= s->var_count)
        snprintf(buf, size, "?");
    else if (k < 0)
        snprintf(buf, size, "%s", arch[i]);
    else if (s->family == TOW_EXC_TRAIN && k < TOW_DESIGN_TRAIN_VARS)
        snprintf(buf, size, "%s", train[k]);
    else if (s->family == TOW_EXC_TRAIN)
        snprintf(buf, size, "duty%d", k - TOW_DESIGN_TRAIN_VARS + 1);
    else if (s->family == TOW_EXC_PULSES && k < 2 * K)
        snprintf(buf, size, "switch%d_s", k + 1);
    else if (s->family == TOW_EXC_PULSES)
        snprintf(buf, size, "level%d", k - 2 * K + 1);
    else
        snprintf(buf, size, "slot%d", k + 1);
    return buf;
}

const char *tow_design_var_unit(const tow_design_space *s, int i)
{
    static const char *arch[TOW_DV_ARCH_COUNT] = {"N", "m", "m", "deg", "l0/s", "s", "s"};
    if (i >= 0 && i < TOW_DV_ARCH_COUNT)
        return arch[i];
    int k = i - TOW_DV_ARCH_COUNT;
    if ((s->family == TOW_EXC_TRAIN && k == 0) ||
        (s->family == TOW_EXC_PULSES && k < 2 * s->shape_count))
        return "s";
    return "";
}

void tow_design_amount_vars(const tow_design_space *s, int *first, int *count)
{
    int e = TOW_DV_ARCH_COUNT, K = s->shape_count;
    switch (s->family) {
    case TOW_EXC_TRAIN:  *first = e + TOW_DESIGN_TRAIN_VARS; *count = K; return;
    case TOW_EXC_PULSES: *first = e + 2 * K;                 *count = K; return;
    case TOW_EXC_GRID:   *first = e;                         *count = K; return;
    }
    *first = e;
    *count = 0;
}

void tow_design_decode(const tow_design_space *s, const double *v, tow_design_point *p)
{
    /* Only the used part of the point is cleared: it is about 9 KB. */
    memset(p->v, 0, sizeof p->v);
    for (int i = 0; i < s->var_count; i++) {
        double x = isfinite(v[i]) ? v[i] : s->lo[i];     /* NaN from an optimizer: the bound */
        p->v[i] = x < s->lo[i] ? s->lo[i] : x > s->hi[i] ? s->hi[i] : x;
    }
    p->max_force_N = p->v[TOW_DV_MAX_FORCE];
    p->optimal_fiber_length_m = p->v[TOW_DV_FIBER_LENGTH];
    p->tendon_slack_length_m = p->v[TOW_DV_TENDON_SLACK];
    p->pennation_deg = p->v[TOW_DV_PENNATION];
    /* The file gives timescale = 1/vmax and the checker inverts it again:
     * use that round trip here too, so both compute the same power. */
    p->timescale_s = 1.0 / p->v[TOW_DV_VMAX];
    p->vmax_per_s = tow_rules_vmax_per_s(p->timescale_s);
    p->tau_act_s = p->v[TOW_DV_TAU_ACT];
    p->tau_deact_s = p->v[TOW_DV_TAU_DEACT];
    tow_design_excitation_points(s, p->v, p);
}

void tow_design_decode_unit(const tow_design_space *s, const double *u, tow_design_point *p)
{
    double v[TOW_DESIGN_VARS_MAX];
    for (int i = 0; i < s->var_count; i++)
        v[i] = s->lo[i] + (isfinite(u[i]) ? u[i] : 0.0) * (s->hi[i] - s->lo[i]);
    tow_design_decode(s, v, p);
}

void tow_design_encode_unit(const tow_design_space *s, const tow_design_point *p, double *u)
{
    for (int i = 0; i < s->var_count; i++) {
        double w = s->hi[i] - s->lo[i];
        double x = w > 0 ? (p->v[i] - s->lo[i]) / w : 0.0;
        u[i] = x < 0 ? 0 : x > 1 ? 1 : x;
    }
}
