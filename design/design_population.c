/* design_population.c - the archetypes of the default training population
 * (tow_design.h): what a strong class submits, generated from the rules.
 *
 * Why: trained on the sample entries (weak, and few), the search over-fits
 * and loses to what strong students submit (issue 13). The archetypes span
 * the rule space the way a class does: every excitation habit students have
 * (constant half, late and early steps, pulse trains of several periods,
 * ramps, splines, bursts, front- and back-loaded trains, partial levels),
 * on bodies at the corners strong students find (the most force the volume
 * and power allow at their fiber length and speed) with fiber lengths from
 * short to long, some pennation, tendons around the fiber's optimal start,
 * and the whole range of legal time constants. Archetype i takes habit
 * i mod HABITS and a body from a fixed splitmix64 stream, so the population
 * is the same for everyone (it is not the user's seed: a seed must not
 * change what "the default field" means).
 *
 * Every archetype is written as text and goes through the entry pipeline
 * like any opponent (design_field.c); the numbers below are chosen inside
 * the rules, and the excitation is scaled into the integral limit with the
 * rules' own integral. */
#include "tow_design.h"
#include "tow_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define POPULATION_SEED 0x70776d75736331ull /* fixed: the default field is one field */
#define MAX_POINTS 160                       /* excitation points of one archetype */
#define INTEGRAL_MARGIN 1e-6                 /* archetypes stay this far (relative) inside */

typedef struct {
    const char *name;           /* id stem */
    const char *what;           /* one line for the file's comment */
} habit;

static const habit HABITS[] = {
    {"half", "constant half excitation for the whole match"},
    {"late_step", "off, then fully on from mid-match"},
    {"train20", "full pulses every 20 ms, half duty"},
    {"ramp", "a linear ramp from 0 to full"},
    {"train50", "full pulses every 50 ms, half duty"},
    {"spline", "a smooth spline rising to a late plateau"},
    {"back_loaded", "a 25 ms train whose duty grows from 0.3 to 0.7"},
    {"early_step", "fully on for the first half, then off"},
    {"front_loaded", "a 25 ms train whose duty falls from 0.7 to 0.3"},
    {"burst_train", "a full burst at the start, then a thinner train"},
    {"middle", "fully on over the middle half"},
    {"train100", "full pulses every 100 ms, phase 30 ms"},
    {"two_bursts", "two full bursts, early and late"},
    {"partial_train", "pulses at level 0.8 every 15 ms"},
    {"late_train", "off for 0.3 s, then a dense train"},
    {"linear_wave", "a linear zig-zag between 0.2 and 0.8"},
};
#define HABIT_COUNT ((int)(sizeof HABITS / sizeof HABITS[0]))

static double uniform(uint64_t *state)
{
    return (double)(tow_bracket_splitmix64(state) >> 11) / 9007199254740992.0;
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* A range's side, or a fallback when the rules switch it off. */
static double lo_of(const tow_rules_range *r, double fallback)
{
    return r->has_min ? r->min : fallback;
}

static double hi_of(const tow_rules_range *r, double fallback)
{
    return r->has_max ? r->max : fallback;
}

typedef struct {
    tow_fn_kind kind;           /* excitation format */
    int n;                      /* points */
    double t[MAX_POINTS];       /* times, s */
    double u[MAX_POINTS];       /* values */
} excitation;

static void add(excitation *e, double t, double u)
{
    if (e->n < MAX_POINTS) {
        e->t[e->n] = t;
        e->u[e->n] = u;
        e->n++;
    }
}

/* A train of pulses at `level`, period P, phase ph (s), duty from d0 at the
 * start to d1 at the end, from t_on to the end of the match. */
static void train(excitation *e, double P, double ph, double d0, double d1, double level,
                  double t_on)
{
    e->kind = TOW_FN_STEP;
    add(e, 0.0, 0.0);
    for (double on = t_on + ph; on < 1.0 - 1e-3 && e->n + 2 <= MAX_POINTS; on += P) {
        double d = d0 + (d1 - d0) * on;
        double off = on + d * P;
        if (on <= 0.0)
            e->u[0] = level;
        else
            add(e, on, level);
        if (off < 1.0)
            add(e, off, 0.0);
    }
}

static void make_excitation(int h, excitation *e)
{
    memset(e, 0, sizeof *e);
    e->kind = TOW_FN_STEP;
    switch (h) {
    case 0: add(e, 0.0, 0.5); break;
    case 1: add(e, 0.0, 0.0); add(e, 0.5, 1.0); break;
    case 2: train(e, 0.02, 0.0, 0.5, 0.5, 1.0, 0.0); break;
    case 3: e->kind = TOW_FN_LINEAR; add(e, 0.0, 0.0); add(e, 1.0, 1.0); break;
    case 4: train(e, 0.05, 0.0, 0.5, 0.5, 1.0, 0.0); break;
    case 5:
        e->kind = TOW_FN_NATURAL_CUBIC;
        add(e, 0.0, 0.0); add(e, 0.2, 0.15); add(e, 0.45, 0.55); add(e, 0.7, 0.8);
        add(e, 1.0, 0.75);
        break;
    case 6: train(e, 0.025, 0.0, 0.3, 0.7, 1.0, 0.0); break;
    case 7: add(e, 0.0, 1.0); add(e, 0.5, 0.0); break;
    case 8: train(e, 0.025, 0.0, 0.7, 0.3, 1.0, 0.0); break;
    case 9:
        add(e, 0.0, 1.0);
        for (double on = 0.15; on < 0.99; on += 0.03) {
            add(e, on - 0.03 * 0.65, 0.0);   /* each period ends with its off part */
            add(e, on, 1.0);
        }
        e->u[0] = 1.0;
        break;
    case 10: add(e, 0.0, 0.0); add(e, 0.25, 1.0); add(e, 0.75, 0.0); break;
    case 11: train(e, 0.1, 0.03, 0.5, 0.5, 1.0, 0.0); break;
    case 12: add(e, 0.0, 0.0); add(e, 0.1, 1.0); add(e, 0.35, 0.0); add(e, 0.65, 1.0);
             add(e, 0.9, 0.0); break;
    case 13: train(e, 0.015, 0.0, 0.625, 0.625, 0.8, 0.0); break;
    case 14: train(e, 0.02, 0.0, 0.71, 0.71, 1.0, 0.3); break;
    default:
        e->kind = TOW_FN_LINEAR;
        for (int k = 0; k <= 10; k++)
            add(e, 0.1 * k, k % 2 ? 0.8 : 0.2);
        break;
    }
}

/* Scale the excitation's values into the rules' integral limit (the rules'
 * own integral of exactly this function), and into the value range. */
static int fit_excitation(const tow_rules *rules, excitation *e)
{
    double vmax = hi_of(&rules->excitation_value, 1.0), vmin = lo_of(&rules->excitation_value, 0.0);
    for (int i = 0; i < e->n; i++)
        e->u[i] = clampd(e->u[i], fmax(0.0, vmin), fmin(1.0, vmax));
    if (!rules->excitation_integral_s.has_max)
        return 0;
    double limit = rules->excitation_integral_s.max * (1.0 - INTEGRAL_MARGIN);
    for (int iter = 0; iter < 8; iter++) {
        tow_function f;
        if (tow_function_init(&f, e->kind, TOW_EXTEND_HOLD, e->t, e->u, e->n) != 0)
            return -1;
        double integral = tow_rules_excitation_integral_s(rules, &f);
        tow_function_free(&f);
        if (integral <= limit)
            return 0;
        for (int i = 0; i < e->n; i++)      /* a spline can overshoot: scale and look again */
            e->u[i] *= limit / integral;
    }
    return -1;
}

char *tow_design_archetype_text(const tow_rules *rules, int i, char *id, size_t id_size)
{
    if (i < 0)
        return NULL;
    int h = i % HABIT_COUNT;
    uint64_t state = POPULATION_SEED + (uint64_t)i;
    tow_bracket_splitmix64(&state);
    /* The body: a fiber length from short to long (short ones more often,
     * as in a strong class), a speed around the volume-power corner, F0 the
     * most both limits allow, a tendon around the fiber's optimal start. */
    double l0_lo = lo_of(&rules->fiber_length_m, 0.05), l0_hi = hi_of(&rules->fiber_length_m, 0.2);
    double x = uniform(&state);
    double l0 = clampd(round(l0_lo * pow(l0_hi / l0_lo, x * x) * 1e4) / 1e4, l0_lo, l0_hi);
    double vmax_lo = lo_of(&rules->vmax_per_s, 1.0), vmax_hi = hi_of(&rules->vmax_per_s, 20.0);
    double vmax_corner = 5.0;
    if (rules->volume_cm3.has_max && rules->power_W.has_max)
        vmax_corner = rules->power_W.max /
                      (tow_rules_force_at_volume_N(rules, rules->volume_cm3.max, l0) * l0);
    double vmax = clampd(vmax_corner * pow(1.6, 2.0 * uniform(&state) - 1.0), vmax_lo, vmax_hi);
    double f0 = 2000.0;
    if (rules->volume_cm3.has_max)
        f0 = fmin(f0, tow_rules_force_at_volume_N(rules, rules->volume_cm3.max, l0));
    if (rules->power_W.has_max)
        f0 = fmin(f0, tow_rules_force_at_power_N(rules->power_W.max, vmax, l0));
    f0 = floor(f0 * (1.0 - 1e-6) * 100.0) / 100.0;  /* a student's two decimals, inside */
    double alpha_hi = hi_of(&rules->pennation_deg, 30.0);
    double alpha = uniform(&state) < 0.7 ? 0.0 : clampd(round(alpha_hi * uniform(&state)), 0.0, alpha_hi);
    double shift = -0.05 + 0.2 * uniform(&state);
    double lst = clampd(TOW_PATH_LENGTH_M - l0 * (1.0 + shift), lo_of(&rules->tendon_slack_length_m, 0.01),
                        hi_of(&rules->tendon_slack_length_m, TOW_PATH_LENGTH_M));
    /* Time constants anywhere legal: tau_act in its range, tau_deact in
     * its range and in the gap. */
    double ta_lo = lo_of(&rules->tau_act_s, 0.01), ta_hi = hi_of(&rules->tau_act_s, 0.02);
    double td_lo = lo_of(&rules->tau_deact_s, 0.04), td_hi = hi_of(&rules->tau_deact_s, 0.06);
    double ta = ta_lo + (ta_hi - ta_lo) * round(4.0 * uniform(&state)) / 4.0;
    double g_lo = rules->tau_gap_s.has_min ? rules->tau_gap_s.min : 0.0;
    double g_hi = rules->tau_gap_s.has_max ? rules->tau_gap_s.max : td_hi - ta;
    double d_lo = fmax(td_lo, ta + g_lo), d_hi = fmin(td_hi, ta + g_hi);
    if (d_lo > d_hi)
        return NULL;
    double td = d_lo + (d_hi - d_lo) * uniform(&state);
    td = round(td * 1e4) / 1e4;
    if (td < d_lo || td > d_hi)
        td = d_lo;

    excitation e;
    make_excitation(h, &e);
    if (fit_excitation(rules, &e) != 0)
        return NULL;
    if (rules->has_excitation_points_max && e.n > rules->excitation_points_max)
        return NULL;

    snprintf(id, id_size, "arch%02d_%s", i + 1, HABITS[h].name);
    static const char *formats[] = {"natural_cubic", "linear", "step_function"};
    tow_strbuf b = {0};
    char n1[32];
    tow_strbuf_printf(&b, "/* %s - archetype %d of the default training population of\n"
                          "   `tow design` (design/design_population.c): %s.\n"
                          "   Generated from the rules; not a file to edit. */\n\n",
                      id, i + 1, HABITS[h].what);
    tow_strbuf_puts(&b, "begindynamicparameters\ntimescale\nactivation_timeconstant\n"
                        "deactivation_timeconstant\nenddynamicparameters\n\n");
    tow_strbuf_printf(&b, "beginmuscle %s\nbeginpoints\n0 0 0 segment ground\n"
                          "0.3 0 0 segment block\nendpoints\nmuscle_model 7\n", id);
    tow_strbuf_printf(&b, "max_force %s\n", tow_format_exact(n1, sizeof n1, f0));
    tow_strbuf_printf(&b, "optimal_fiber_length %s\n", tow_format_exact(n1, sizeof n1, l0));
    tow_strbuf_printf(&b, "tendon_slack_length %s\n", tow_format_exact(n1, sizeof n1, round(lst * 1e4) / 1e4));
    tow_strbuf_printf(&b, "pennation_angle %s\n", tow_format_exact(n1, sizeof n1, alpha));
    tow_strbuf_printf(&b, "timescale %s\n", tow_format_exact(n1, sizeof n1, 1.0 / vmax));
    tow_strbuf_printf(&b, "activation_timeconstant %s\n", tow_format_exact(n1, sizeof n1, ta));
    tow_strbuf_printf(&b, "deactivation_timeconstant %s\n", tow_format_exact(n1, sizeof n1, td));
    tow_strbuf_printf(&b, "excitation_format %s\nbeginexcitation time\n", formats[e.kind]);
    for (int k = 0; k < e.n; k++) {
        char n2[32];
        tow_strbuf_printf(&b, "(%s, %s)\n", tow_format_exact(n1, sizeof n1, e.t[k]),
                          tow_format_exact(n2, sizeof n2, e.u[k]));
    }
    tow_strbuf_puts(&b, "endexcitation\nendmuscle\n");
    return tow_strbuf_finish(&b);
}
