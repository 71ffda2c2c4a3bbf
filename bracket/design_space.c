/* design_space.c - the design stage's parameterization (tow_design.h).
 *
 * A design vector holds the seven architecture variables, 2K excitation
 * switching times and K excitation levels. The times are sorted and paired
 * (t1, t2), (t3, t4), ...: the excitation is level k on the k-th interval and
 * the rules' lowest value (0) elsewhere, a step function. Sorting makes every
 * vector mean some excitation, so the optimizer never meets a hole in the
 * space; pulses and gaps shorter than TOW_DESIGN_MIN_STEP_S are removed so
 * two switching times never coincide (the checker refuses equal times).
 *
 * All limits come from the rules struct. A limit the rules switch off falls
 * back to the search box below, which is no rule, only where to look. */
#include "tow_design.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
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
#define REPAIR_MARGIN      1e-9   /* repaired values sit this far (relative) inside a limit */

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

int tow_design_space_init(tow_design_space *s, const tow_rules *rules, int pulses,
                          tow_diag_list *diag)
{
    memset(s, 0, sizeof *s);
    s->rules = rules;
    if (pulses < 1 || pulses > TOW_DESIGN_PULSES_MAX) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: %d excitation pulses; 1 to %d allowed",
                     pulses, TOW_DESIGN_PULSES_MAX);
        return -1;
    }
    s->pulse_count = pulses;
    s->var_count = TOW_DV_ARCH_COUNT + 3 * pulses;
    s->duration_s = TOW_MATCH_DURATION_S;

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

    int t0 = TOW_DV_ARCH_COUNT, l0i = TOW_DV_ARCH_COUNT + 2 * pulses;
    for (int k = 0; k < 2 * pulses; k++) {
        s->lo[t0 + k] = 0.0;
        s->hi[t0 + k] = s->duration_s;
    }
    /* Levels: the rules' point range within the clamp range [0, 1] (a value
     * outside [0, 1] would be clamped by the engine and only waste search). */
    double u_lo = rules->excitation_value.has_min ? fmax(0.0, rules->excitation_value.min) : 0.0;
    double u_hi = rules->excitation_value.has_max ? fmin(1.0, rules->excitation_value.max) : 1.0;
    for (int k = 0; k < pulses; k++) {
        s->lo[l0i + k] = u_lo;
        s->hi[l0i + k] = u_hi;
    }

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
    if (rules->has_excitation_points_max && rules->excitation_points_max < 2 * pulses + 1) {
        tow_diag_add(diag, TOW_DIAG_ERROR, rules->path, 0,
                     "design: %d pulses need up to %d excitation points; the rules allow %d "
                     "(use fewer pulses)", pulses, 2 * pulses + 1, rules->excitation_points_max);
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
    if (i >= 0 && i < TOW_DV_ARCH_COUNT)
        snprintf(buf, size, "%s", arch[i]);
    else if (i < TOW_DV_ARCH_COUNT + 2 * s->pulse_count)
        snprintf(buf, size, "switch%d_s", i - TOW_DV_ARCH_COUNT + 1);
    else if (i < s->var_count)
        snprintf(buf, size, "level%d", i - TOW_DV_ARCH_COUNT - 2 * s->pulse_count + 1);
    else
        snprintf(buf, size, "?");
    return buf;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Append a step point; one closer than TOW_DESIGN_MIN_STEP_S to the last
 * overwrites it (the short glitch between them disappears), and a point that
 * does not change the value is not written. */
static void push_point(tow_design_point *p, double t, double u)
{
    int n = p->point_count;
    if (t - p->point_t_s[n - 1] < TOW_DESIGN_MIN_STEP_S) {
        p->point_u[n - 1] = u;
        if (n >= 2 && p->point_u[n - 2] == u)
            p->point_count--;
        return;
    }
    if (u == p->point_u[n - 1])
        return;
    p->point_t_s[n] = t;
    p->point_u[n] = u;
    p->point_count++;
}

void tow_design_decode(const tow_design_space *s, const double *v, tow_design_point *p)
{
    memset(p, 0, sizeof *p);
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

    int k_count = s->pulse_count;
    double t[2 * TOW_DESIGN_PULSES_MAX];
    memcpy(t, &p->v[TOW_DV_ARCH_COUNT], (size_t)(2 * k_count) * sizeof t[0]);
    qsort(t, (size_t)(2 * k_count), sizeof t[0], cmp_double);
    const double *level = &p->v[TOW_DV_ARCH_COUNT + 2 * k_count];
    double base = s->lo[TOW_DV_ARCH_COUNT + 2 * k_count];   /* the lowest level allowed */
    p->point_count = 1;
    p->point_t_s[0] = 0.0;
    p->point_u[0] = base;
    for (int k = 0; k < k_count; k++) {
        double on = t[2 * k], off = t[2 * k + 1];
        if (off - on < TOW_DESIGN_MIN_STEP_S || level[k] == base)
            continue;
        push_point(p, on, level[k]);
        if (off < s->duration_s)          /* a pulse reaching the end holds to the end */
            push_point(p, off, base);
    }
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

/* Integral of the step excitation over [a, b], the value clamped to [0, 1]
 * as the engine uses it; before the first point the first value holds. */
/* The excitation integral of the point's step excitation: the rules' own
 * integral (constraints/quantities.c) of the very function the written
 * file describes, so the search and the checker agree at the limit. */
static double step_integral(const tow_design_space *s, const tow_design_point *p)
{
    if (p->point_count < 1)
        return 0.0;
    tow_function f;
    if (tow_function_init(&f, TOW_FN_STEP, TOW_EXTEND_HOLD, p->point_t_s, p->point_u,
                          p->point_count) != 0)
        return NAN;
    double v = tow_rules_excitation_integral_s(s->rules, &f);
    tow_function_free(&f);
    return v;
}

double tow_design_quantity_value(const tow_design_space *s, const tow_design_point *p,
                                 tow_design_quantity q)
{
    switch (q) {
    case TOW_DQ_VOLUME:
        return tow_rules_volume_cm3(s->rules, p->max_force_N, p->optimal_fiber_length_m);
    case TOW_DQ_POWER:
        return tow_rules_power_W(p->max_force_N, p->vmax_per_s, p->optimal_fiber_length_m);
    case TOW_DQ_EXCITATION_INTEGRAL:
        return step_integral(s, p);
    case TOW_DQ_TAU_GAP:
        return tow_rules_tau_gap_s(p->tau_act_s, p->tau_deact_s);
    }
    return NAN;
}

double tow_design_constraint_value(const tow_design_space *s, const tow_design_point *p, int c)
{
    const tow_design_constraint *k = &s->constraints[c];
    double excess = tow_design_quantity_value(s, p, k->quantity) - k->limit;
    return (k->is_max ? excess : -excess) / k->scale;
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* Lowest and highest allowed value of quantity q by the constraints. */
static void quantity_limits(const tow_design_space *s, tow_design_quantity q, double *lo,
                            double *hi)
{
    *lo = -INFINITY;
    *hi = INFINITY;
    for (int c = 0; c < s->constraint_count; c++) {
        const tow_design_constraint *k = &s->constraints[c];
        if (k->quantity != q)
            continue;
        if (k->is_max) *hi = fmin(*hi, k->limit - REPAIR_MARGIN * k->scale);
        else *lo = fmax(*lo, k->limit + REPAIR_MARGIN * k->scale);
    }
}

int tow_design_repair(const tow_design_space *s, tow_design_point *p)
{
    double v[TOW_DESIGN_VARS_MAX];
    memcpy(v, p->v, sizeof v);
    int changed = 0;
    const int A = TOW_DV_TAU_ACT, D = TOW_DV_TAU_DEACT, F = TOW_DV_MAX_FORCE;

    /* Time-constant gap: move tau_deact first, tau_act when tau_deact hits its bound. */
    double glo, ghi;
    quantity_limits(s, TOW_DQ_TAU_GAP, &glo, &ghi);
    double gap = v[D] - v[A];
    if (gap > ghi || gap < glo) {
        double want = gap > ghi ? ghi : glo;
        v[D] = clampd(v[A] + want, s->lo[D], s->hi[D]);
        v[A] = clampd(v[D] - want, s->lo[A], s->hi[A]);
        changed += 2;
    }

    /* Volume and power are both proportional to F0 at fixed l0 and vmax. */
    tow_design_point q;
    tow_design_decode(s, v, &q);
    double f = q.max_force_N;
    const tow_design_quantity fq[2] = {TOW_DQ_VOLUME, TOW_DQ_POWER};
    double flo = s->lo[F], fhi = s->hi[F];
    for (int i = 0; i < 2; i++) {
        double lo, hi, per_newton = tow_design_quantity_value(s, &q, fq[i]) / f;
        quantity_limits(s, fq[i], &lo, &hi);
        if (per_newton > 0) {
            fhi = fmin(fhi, hi / per_newton);
            flo = fmax(flo, lo / per_newton);
        }
    }
    if (f > fhi || f < flo) {
        v[F] = f > fhi ? fhi : flo;
        changed++;
    }

    /* Excitation integral: linear in the levels above the base level 0. */
    tow_design_decode(s, v, &q);
    double ilo, ihi, integral = tow_design_quantity_value(s, &q, TOW_DQ_EXCITATION_INTEGRAL);
    quantity_limits(s, TOW_DQ_EXCITATION_INTEGRAL, &ilo, &ihi);
    if ((integral > ihi || integral < ilo) && integral > 0) {
        double factor = (integral > ihi ? ihi : ilo) / integral;
        int l0i = TOW_DV_ARCH_COUNT + 2 * s->pulse_count;
        for (int k = 0; k < s->pulse_count; k++)
            v[l0i + k] = clampd(v[l0i + k] * factor, s->lo[l0i + k], s->hi[l0i + k]);
        changed += s->pulse_count;
    }

    tow_design_decode(s, v, p);
    for (int c = 0; c < s->constraint_count; c++)
        if (tow_design_constraint_value(s, p, c) > 0)
            return -1;
    return changed;
}

int tow_design_point_from_model(const tow_design_space *s, const tow_muscle *m,
                                tow_design_point *p, char *why, size_t why_size)
{
    double v[TOW_DESIGN_VARS_MAX] = {0};
    int K = s->pulse_count, t0 = TOW_DV_ARCH_COUNT, l0i = TOW_DV_ARCH_COUNT + 2 * K;
    v[TOW_DV_MAX_FORCE] = m->max_force_N;
    v[TOW_DV_FIBER_LENGTH] = m->optimal_fiber_length_m;
    v[TOW_DV_TENDON_SLACK] = m->tendon_slack_length_m;
    v[TOW_DV_PENNATION] = m->pennation_angle_rad * 180.0 / M_PI;
    v[TOW_DV_VMAX] = m->timescale_s > 0 ? 1.0 / m->timescale_s : s->lo[TOW_DV_VMAX];
    v[TOW_DV_TAU_ACT] = m->tau_act_s;
    v[TOW_DV_TAU_DEACT] = m->tau_deact_s;
    for (int k = 0; k < K; k++)
        v[l0i + k] = s->hi[l0i + k];            /* empty pulses at t = 0, as the starts */
    double base = s->lo[l0i];
    if (m->has_excitation) {
        const tow_function *f = &m->excitation;
        if (f->kind != TOW_FN_STEP && f->n > 1) {
            snprintf(why, why_size, "its excitation is not a step function: the design "
                                    "parameterization (K step pulses) cannot start from it");
            return -1;
        }
        /* Segment i: value y[i] from x[i] (0 for the first) to x[i + 1] (the end for the last). */
        double on[TOW_DESIGN_PULSES_MAX], off[TOW_DESIGN_PULSES_MAX], lev[TOW_DESIGN_PULSES_MAX];
        int used = 0;
        for (int i = 0; i < f->n; i++) {
            double a = i == 0 ? 0.0 : fmax(0.0, f->x[i]);
            double b = i + 1 < f->n ? fmin(s->duration_s, f->x[i + 1]) : s->duration_s;
            double u = fmin(1.0, fmax(0.0, f->y[i]));
            if (b <= a || u <= base)
                continue;
            if (used == K) {
                snprintf(why, why_size, "its excitation has more than %d pulses above %g "
                                        "(use --pulses to allow more)", K, base);
                return -1;
            }
            on[used] = a;
            off[used] = b;
            lev[used++] = u;
        }
        /* The empty pulses sit at t = 0 and sort first: the real ones go last,
         * so level k meets the k-th interval in time order (tow_design_decode). */
        for (int j = 0; j < used; j++) {
            int k = K - used + j;
            v[t0 + 2 * k] = on[j];
            v[t0 + 2 * k + 1] = off[j];
            v[l0i + k] = lev[j];
        }
    }
    tow_design_decode(s, v, p);
    int clamped = 0;
    for (int i = 0; i < TOW_DV_ARCH_COUNT; i++)
        clamped += p->v[i] != v[i];
    return clamped;
}

/* ---- The .msl text ---- */

/* Shortest %g form of x that reads back as exactly x. */
static void fmt_exact(char *buf, size_t size, double x)
{
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, size, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            return;
    }
}

typedef struct {
    char *data;                 /* text so far (owned) */
    size_t len, cap;            /* bytes used, allocated */
    int failed;                 /* 1 after an allocation failed */
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (b->failed)
        return;
    va_list ap;
    va_start(ap, fmt);
    int need = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (need < 0) {
        b->failed = 1;
        return;
    }
    if (b->len + (size_t)need + 1 > b->cap) {
        size_t cap = (b->cap ? b->cap * 2 : 4096) + (size_t)need;
        char *d = realloc(b->data, cap);
        if (!d) {
            b->failed = 1;
            return;
        }
        b->data = d;
        b->cap = cap;
    }
    va_start(ap, fmt);
    vsnprintf(b->data + b->len, b->cap - b->len, fmt, ap);
    va_end(ap);
    b->len += (size_t)need;
}

/* The comment, with every "*" "/" pair broken so it cannot end the comment. */
static void sb_comment(sbuf *b, const char *text)
{
    sb_printf(b, "/*\n");
    for (const char *c = text; *c; c++) {
        if (c[0] == '*' && c[1] == '/')
            sb_printf(b, "* ");
        else
            sb_printf(b, "%c", *c);
    }
    if (text[0] && text[strlen(text) - 1] != '\n')
        sb_printf(b, "\n");
    sb_printf(b, "*/\n\n");
}

char *tow_design_msl_text(const tow_design_point *p, const char *name, const char *comment)
{
    sbuf b = {0};
    char n1[32], n2[32];
    if (comment)
        sb_comment(&b, comment);
    sb_printf(&b, "begindynamicparameters\ntimescale\nactivation_timeconstant\n"
                  "deactivation_timeconstant\nenddynamicparameters\n\n");
    sb_printf(&b, "beginmuscle %s\n", name);
    sb_printf(&b, "/* Attachment points are ignored: the engine places an entry as muscle 1 or 2. */\n"
                  "beginpoints\n-0.3500 0.0000 0.0000 segment ground\n"
                  "-0.0500 0.0000 0.0000 segment block\nendpoints\n\n");
    sb_printf(&b, "muscle_model 7   /* the rules' model: tau_act / tau_deact activation */\n");
    fmt_exact(n1, sizeof n1, p->max_force_N);
    sb_printf(&b, "max_force %s   /* F0, N */\n", n1);
    fmt_exact(n1, sizeof n1, p->optimal_fiber_length_m);
    sb_printf(&b, "optimal_fiber_length %s   /* l0, m */\n", n1);
    fmt_exact(n1, sizeof n1, p->tendon_slack_length_m);
    sb_printf(&b, "tendon_slack_length %s   /* lsT, m */\n", n1);
    fmt_exact(n1, sizeof n1, p->pennation_deg);
    sb_printf(&b, "pennation_angle %s   /* alpha0, degrees */\n", n1);
    fmt_exact(n1, sizeof n1, p->timescale_s);
    fmt_exact(n2, sizeof n2, p->vmax_per_s);
    sb_printf(&b, "timescale %s   /* tau_c = 1 / vmax, s (vmax = %s l0/s) */\n", n1, n2);
    fmt_exact(n1, sizeof n1, p->tau_act_s);
    sb_printf(&b, "activation_timeconstant %s   /* tau_act, s */\n", n1);
    fmt_exact(n1, sizeof n1, p->tau_deact_s);
    sb_printf(&b, "deactivation_timeconstant %s   /* tau_deact, s */\n\n", n1);
    sb_printf(&b, "/* A step function: each value holds from its time to the next point;\n"
                  "   the last one holds to the end of the match. */\n");
    sb_printf(&b, "excitation_format step_function\nbeginexcitation time\n");
    for (int i = 0; i < p->point_count; i++) {
        fmt_exact(n1, sizeof n1, p->point_t_s[i]);
        fmt_exact(n2, sizeof n2, p->point_u[i]);
        sb_printf(&b, "(%s, %s)\n", n1, n2);
    }
    sb_printf(&b, "endexcitation\nendmuscle\n");
    if (b.failed) {
        free(b.data);
        return NULL;
    }
    return b.data;
}
