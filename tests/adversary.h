/* adversary.h - the rules' space as an attacker sees it (issue 17), for the
 * adversarial searches (bench_adversary.c) and the corner sweep
 * (bench_sweep.c).
 *
 * A vector of ADV_VARS numbers in [0, 1] means one legal entry: the seven
 * design variables within the rules' ranges, F0 on a log scale down to
 * 1e-6 of the most the volume and power limits allow (so tiny forces are
 * reachable), the tendon slack length either anywhere or within +-1000
 * ulps of where the fiber at its floor meets slack with the block centred,
 * and an excitation of up to 999 points (step, linear or spline): a train
 * alternating between two levels (log scale down to 1e-14, or 0), with a
 * start, span and duty cycle, or random levels, scaled down until its
 * integral keeps the rule. The entry goes the way a submitted one goes:
 * its .msl text goes through the entry pipeline (tow_entry_load_text:
 * reader, rules check, model builder), so a candidate is exactly a file
 * that `tow check` passes. Header-only, like random_entry.h. */
#ifndef TOW_ADVERSARY_H
#define TOW_ADVERSARY_H

#include "tow.h"
#include "tow_entry.h"
#include "tow_rules.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ADV_VARS 16          /* variables of one entry */
#define ADV_POINTS_MAX 999   /* excitation points (the rules allow 1000) */

/* What one vector means, before the text is written. */
typedef struct {
    double max_force_N, fiber_length_m, tendon_slack_m, pennation_deg;
    double timescale_s, tau_act_s, tau_deact_s;
    const char *format;              /* excitation_format keyword */
    int n;                           /* points */
    double t[ADV_POINTS_MAX], u[ADV_POINTS_MAX];
} adv_entry;

static inline double adv_clamp01(double v) { return v < 0 ? 0 : v > 1 ? 1 : isfinite(v) ? v : 0; }

/* Where the fiber at its floor meets slack with the block centred (m), for
 * fiber length l0 and pennation alpha (SPEC 2.3-2.4). */
static inline double adv_critical_slack_m(double l0, double alpha_deg)
{
    double h = sin(alpha_deg * M_PI / 180.0);
    double lmin = fmax(0.01, h / sin(acos(0.1)));
    double along = sqrt(fmax(lmin * lmin - h * h, 0.0));
    if (along < 0.1 * lmin)
        along = 0.1 * lmin;
    return 0.3 - along * l0;
}

/* The clamped excitation integral over [0, 1] of points t, u (the rules'). */
static inline double adv_integral(const char *format, const double *t, const double *u, int n)
{
    tow_function f;
    tow_fn_kind kind = !strcmp(format, "step_function") ? TOW_FN_STEP
                       : !strcmp(format, "linear")      ? TOW_FN_LINEAR
                                                        : TOW_FN_NATURAL_CUBIC;
    if (tow_function_init(&f, kind, TOW_EXTEND_HOLD, t, u, n))
        return INFINITY;
    double v = tow_function_integral_clamped(&f, 0.0, 1.0, 0.0, 1.0);
    tow_function_free(&f);
    return v;
}

/* Decode v[0..ADV_VARS) (each in [0, 1]) into a legal entry. */
static inline void adv_decode(const double *v, adv_entry *e)
{
    double p[ADV_VARS];
    for (int i = 0; i < ADV_VARS; i++)
        p[i] = adv_clamp01(v[i]);
    memset(e, 0, sizeof *e);
    double l0 = 0.05 + 0.15 * p[1];
    double vmax = 2.0 + 8.0 * p[5];
    double f_max = fmin(3500.0 / (l0 * 100.0), 175.0 / (vmax * l0)) * (1.0 - 1e-9);
    e->max_force_N = f_max * pow(10.0, -6.0 * (1.0 - p[0]));
    e->fiber_length_m = l0;
    e->pennation_deg = 30.0 * (p[4] < 0.2 ? 1.0 : p[4] > 0.9 ? 0.0 : (p[4] - 0.2) / 0.7);
    if (p[2] < 0.35) { /* the floor meets slack at the start, within +-1000 ulps */
        double c = adv_critical_slack_m(l0, e->pennation_deg);
        e->tendon_slack_m = c + floor((p[3] - 0.5) * 2000.0) * (nextafter(c, 1.0) - c);
    } else {
        e->tendon_slack_m = 0.1 + 0.25 * p[3];
    }
    if (e->tendon_slack_m < 0.1)
        e->tendon_slack_m = 0.1;
    e->timescale_s = 1.0 / vmax;
    e->tau_act_s = 0.010 + 0.010 * p[6];
    double gap_lo = fmax(0.03, 0.04 - e->tau_act_s), gap_hi = fmin(0.04, 0.06 - e->tau_act_s);
    e->tau_deact_s = e->tau_act_s + gap_lo + (gap_hi - gap_lo) * p[7];
    e->format = p[8] < 0.5 ? "step_function" : p[8] < 0.75 ? "linear" : "spline_fit";
    int n = 2 + (int)floor(p[9] * (ADV_POINTS_MAX - 2) + 0.5);
    if (n > ADV_POINTS_MAX)
        n = ADV_POINTS_MAX;
    double start = 0.95 * p[10], span = (1.0 - start) * fmax(p[11], 1e-3);
    double lo = p[12] < 0.1 ? 0.0 : pow(10.0, -14.0 * (1.0 - p[12]));
    double hi = fmin(1.0, fmax(lo, 1e-14) * pow(10.0, 14.0 * p[13]));
    double duty = 0.05 + 0.9 * p[15];
    uint64_t z = (uint64_t)(p[14] * 4294967296.0) | 1u;
    int random_levels = p[14] > 0.7;
    e->n = n;
    e->t[0] = 0.0;
    e->u[0] = lo;
    for (int k = 1; k < n; k++) {
        /* points k = 1, 2 ... pair up: a "hi" point then a "lo" point */
        double cycle = span / ((n - 1) / 2.0 + 0.5);
        int pair = (k - 1) / 2;
        double t = start + cycle * pair + ((k - 1) % 2 ? duty * cycle : 0.0);
        e->t[k] = fmax(t, nextafter(e->t[k - 1], 2.0) + 1e-9);
        if (random_levels) {
            z ^= z << 13; z ^= z >> 7; z ^= z << 17; /* xorshift64 */
            e->u[k] = lo + (hi - lo) * (double)(z >> 11) / 9007199254740992.0;
        } else {
            e->u[k] = (k - 1) % 2 ? lo : hi;
        }
    }
    /* Times within the match (the rules: points in [0, 1]); drop the rest. */
    while (e->n > 1 && e->t[e->n - 1] > 1.0)
        e->n--;
    for (int iter = 0; iter < 200; iter++) {
        double integral = adv_integral(e->format, e->t, e->u, e->n);
        if (integral <= 0.5 * (1.0 - 1e-9))
            break;
        /* proportional while it works; a clamped overshoot needs more */
        double scale = fmin(0.5 / integral * 0.999, iter < 20 ? 1.0 : 0.9);
        for (int k = 0; k < e->n; k++)
            e->u[k] *= scale;
    }
}

/* The entry as .msl text (caller frees): one muscle NAME, every number in
 * the shortest form that reads back exactly. */
static inline char *adv_msl_text(const adv_entry *e, const char *name)
{
    size_t cap = 1024 + (size_t)e->n * 64;
    char *s = malloc(cap);
    if (!s)
        return NULL;
    int w = snprintf(s, cap,
                     "beginmuscle %s\nmax_force %.17g\noptimal_fiber_length %.17g\n"
                     "tendon_slack_length %.17g\npennation_angle %.17g\ntimescale %.17g\n"
                     "activation_timeconstant %.17g\ndeactivation_timeconstant %.17g\n"
                     "muscle_model 7\nexcitation_format %s\nbeginexcitation time\n",
                     name, e->max_force_N, e->fiber_length_m, e->tendon_slack_m,
                     e->pennation_deg, e->timescale_s, e->tau_act_s, e->tau_deact_s, e->format);
    for (int k = 0; k < e->n && w > 0 && (size_t)w < cap; k++)
        w += snprintf(s + w, cap - (size_t)w, "(%.17g, %.17g)\n", e->t[k], e->u[k]);
    if (w > 0 && (size_t)w < cap)
        snprintf(s + w, cap - (size_t)w, "endexcitation\nendmuscle\n");
    return s;
}

/* Text -> the entry pipeline (tow_entry_load_text: reader, rules check,
 * model builder), as the tournament takes a file. Returns 0 with *m built,
 * 1 when the verdict is not valid (why says the first broken rule). */
static inline int adv_build(const tow_rules *rules, const char *text, const char *name,
                            tow_muscle *m, char *why, size_t why_size)
{
    tow_entry_options opt = {.rules = rules};
    tow_entry e;
    int rc = tow_entry_load_text(name, text, (long)strlen(text), NULL, NULL, &opt, &e);
    if (rc != 0 || !e.built || tow_entry_take_model(&e, m) != 0) {
        snprintf(why, why_size, "illegal");
        for (int i = 0; i < e.report.result_count; i++)
            if (e.report.results[i].status == TOW_CHECK_FAIL) {
                snprintf(why, why_size, "%s: %s", tow_rule_name(e.report.results[i].rule),
                         e.report.results[i].message ? e.report.results[i].message : "");
                break;
            }
        tow_entry_free(&e);
        return 1;
    }
    tow_entry_free(&e);
    return 0;
}

/* Decode and build one entry; 0 on success (see adv_build). */
static inline int adv_make(const tow_rules *rules, const double *v, const char *name,
                           tow_muscle *m, char **text_out, char *why, size_t why_size)
{
    adv_entry e;
    adv_decode(v, &e);
    char *text = adv_msl_text(&e, name);
    if (!text) {
        snprintf(why, why_size, "out of memory");
        return -1;
    }
    int rc = adv_build(rules, text, name, m, why, why_size);
    if (text_out && rc == 0)
        *text_out = text;
    else
        free(text);
    return rc;
}

#endif
