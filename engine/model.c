/* model.c - parsed description -> immutable muscle model (tow_model.h).
 *
 * The only place that turns file units into model units and decides what a
 * missing value means. Everything refused here is refused with the file and
 * line the value came from, so a student can find it. */
#include "tow_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* SIMM's default muscle curves (SPEC section 2). */
const double tow_default_tendon_x[] = {-1.0, -0.002, -0.001, 0.0, 0.00131, 0.00281,
    0.00431, 0.00581, 0.00731, 0.00881, 0.0103, 0.0118, 0.0123, 9.2, 9.201, 9.202, 12.0};
const double tow_default_tendon_y[] = {0.0, 0.0, 0.0, 0.0, 0.0108, 0.0257, 0.0435,
    0.0652, 0.0915, 0.123, 0.161, 0.208, 0.227, 345.0, 345.0, 345.0, 345.0};
const int tow_default_tendon_n = 17;
const double tow_default_active_x[] = {0.0, 0.401, 0.402, 0.4035, 0.52725, 0.62875,
    0.71875, 0.86125, 1.045, 1.2175, 1.43875, 1.61875, 1.62, 1.621, 2.0};
const double tow_default_active_y[] = {0.0, 0.0, 0.0, 0.0, 0.226667, 0.636667, 0.856667,
    0.95, 0.993333, 0.77, 0.246667, 0.0, 0.0, 0.0, 0.0};
const int tow_default_active_n = 15;

int tow_default_tendon_curve(tow_function *out)
{
    return tow_function_init(out, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_SLOPE, tow_default_tendon_x,
                             tow_default_tendon_y, tow_default_tendon_n);
}

int tow_default_active_curve(tow_function *out)
{
    return tow_function_init(out, TOW_FN_NATURAL_CUBIC, TOW_EXTEND_SLOPE, tow_default_active_x,
                             tow_default_active_y, tow_default_active_n);
}

void tow_muscle_update_derived(tow_muscle *m)
{
    m->thickness_norm = sin(m->pennation_angle_rad);
    double sin_alpha_max = sqrt(1.0 - TOW_COS_ALPHA_MIN * TOW_COS_ALPHA_MIN);
    double floor_pennation = m->thickness_norm / sin_alpha_max;
    m->fiber_length_min_norm = floor_pennation > TOW_FIBER_MIN_NORM ? floor_pennation
                                                                   : TOW_FIBER_MIN_NORM;
    m->tendon_slack_norm = m->tendon_slack_length_m / m->optimal_fiber_length_m;
    m->inv_optimal_fiber_length_per_m = 1.0 / m->optimal_fiber_length_m;
    m->inv_tendon_slack_norm = 1.0 / m->tendon_slack_norm;
    m->inv_timescale_per_s = 1.0 / m->timescale_s;
    m->inv_tau_deact_per_s = 1.0 / m->tau_deact_s;
    m->inv_damping_norm = 1.0 / m->damping_norm;
}

void tow_muscle_free(tow_muscle *m)
{
    if (!m)
        return;
    tow_function_free(&m->tendon_curve);
    tow_function_free(&m->active_curve);
    tow_function_free(&m->passive_curve);
    tow_function_free(&m->excitation);
    memset(m, 0, sizeof *m);
}

int tow_muscle_copy(tow_muscle *dst, const tow_muscle *src)
{
    *dst = *src;
    memset(&dst->tendon_curve, 0, sizeof dst->tendon_curve);
    memset(&dst->active_curve, 0, sizeof dst->active_curve);
    memset(&dst->passive_curve, 0, sizeof dst->passive_curve);
    memset(&dst->excitation, 0, sizeof dst->excitation);
    if (tow_function_copy(&dst->tendon_curve, &src->tendon_curve) ||
        tow_function_copy(&dst->active_curve, &src->active_curve) ||
        tow_function_copy(&dst->passive_curve, &src->passive_curve) ||
        tow_function_copy(&dst->excitation, &src->excitation)) {
        tow_muscle_free(dst);
        return -1;
    }
    return 0;
}

/* ---- Building ----------------------------------------------------------- */

typedef struct {
    const tow_msl_muscle *src;
    tow_diag_list *diag;
    int failed;
} build_ctx;

static void fail_at(build_ctx *b, tow_srcloc where, const char *fmt, const char *what,
                    double value)
{
    char msg[512];
    snprintf(msg, sizeof msg, fmt, what, value);
    const char *file = where.file ? where.file : b->src->where.file;
    int line = where.line ? where.line : b->src->where.line;
    tow_diag_add(b->diag, TOW_DIAG_ERROR, file, line, "muscle '%s': %s", b->src->name, msg);
    b->failed = 1;
}

/* A required value, > 0 (or >= 0 when zero_ok). */
static double need(build_ctx *b, const tow_msl_number *n, const char *keyword, int zero_ok)
{
    if (!n->given) {
        fail_at(b, b->src->where, "no %s given (add '%s VALUE' inside the muscle or defaultmuscle)",
                keyword, 0);
        return NAN;
    }
    if (!isfinite(n->value) || n->value < 0 || (!zero_ok && n->value == 0)) {
        fail_at(b, n->where, zero_ok ? "%s must be >= 0, found %g" : "%s must be > 0, found %g",
                keyword, n->value);
        return NAN;
    }
    return n->value;
}

static int build_curve(build_ctx *b, const tow_msl_curve *c, const char *what,
                       tow_fn_extend extend, tow_function *out)
{
    if (c->n < 1) {
        fail_at(b, c->where, "%s has no points", what, 0);
        return -1;
    }
    if (c->gcv) {
        fail_at(b, c->where,
                "%s is a GCV smoothing spline, which is not supported: use a natural cubic "
                "spline, linear or step function", what, 0);
        return -1;
    }
    char why[256], msg[400];
    if (!tow_function_points_usable(c->kind, c->x, c->y, c->n, why, sizeof why)) {
        snprintf(msg, sizeof msg, "%%s: %s", why);
        fail_at(b, c->where, msg, what, 0);
        return -1;
    }
    if (tow_function_init(out, c->kind, extend, c->x, c->y, c->n)) {
        fail_at(b, c->where, "out of memory building %s", what, 0);
        return -1;
    }
    return 0;
}

static void build_excitation(build_ctx *b, tow_muscle *m)
{
    const tow_msl_muscle *s = b->src;
    const tow_msl_curve *e = &s->excitation;
    if (!e->given || e->n == 0) {
        /* An empty beginexcitation block is no excitation (SPEC 3: 0, and a
         * warning), as the rules check reads it too. */
        tow_diag_add(b->diag, TOW_DIAG_WARNING, s->where.file, s->where.line,
                     "muscle '%s' has no excitation%s: its excitation is 0 throughout", s->name,
                     e->given ? " (its excitation block has no points)" : "");
        m->has_excitation = 0;
        return;
    }
    if (s->excitation_format == TOW_EXC_FORMAT_GCV || e->gcv) {
        fail_at(b, s->excitation_format_where.line ? s->excitation_format_where : e->where,
                "%s excitations are not supported: use step_function, linear or spline_fit",
                "gcv_spline", 0);
        return;
    }
    if (s->excitation_abscissa && strcmp(s->excitation_abscissa, "time") != 0) {
        char what[TOW_MSL_MAX_NAME_CHARS + 64];
        snprintf(what, sizeof what, "an excitation over the generalized coordinate '%.128s'",
                 s->excitation_abscissa);
        fail_at(b, e->where, "%s is not supported: excitations must be functions of time", what, 0);
        return;
    }
    /* The reader resolved the kind (excitation_format, or the named function's own). */
    if (build_curve(b, e, "the excitation", TOW_EXTEND_HOLD, &m->excitation) == 0)
        m->has_excitation = 1;
}

int tow_vmax_agrees(double vmax_per_s, double timescale_s)
{
    return fabs(vmax_per_s * timescale_s - 1.0) <= TOW_VMAX_AGREEMENT_REL;
}

int tow_model_build(const tow_msl_muscle *s, tow_muscle *m, tow_diag_list *diag)
{
    build_ctx b = {.src = s, .diag = diag, .failed = 0};
    memset(m, 0, sizeof *m);
    snprintf(m->name, sizeof m->name, "%s", s->name ? s->name : "muscle");

    int model = 7;
    if (s->muscle_model.given) {
        double v = s->muscle_model.value;
        /* compare before converting: a value outside int's range has no int */
        model = v == 4.0 ? 4 : v == 7.0 ? 7 : 0;
        if (model == 0) {
            fail_at(&b, s->muscle_model.where,
                    "%s %g is unsupported: this engine runs muscle_model 7 (lab) and 4 (Pipeline)",
                    "muscle_model", s->muscle_model.value);
            return -1;
        }
    } else {
        tow_diag_add(diag, TOW_DIAG_WARNING, s->where.file, s->where.line,
                     "muscle '%s' gives no muscle_model: using model 7", s->name);
    }
    m->model_number = model;
    m->activation = model == 4 ? TOW_ACTIVATION_MODEL4 : TOW_ACTIVATION_MODEL7;

    m->max_force_N = need(&b, &s->max_force, "max_force", 0);
    m->optimal_fiber_length_m = need(&b, &s->optimal_fiber_length, "optimal_fiber_length", 0);
    m->tendon_slack_length_m = need(&b, &s->tendon_slack_length, "tendon_slack_length", 0);
    double alpha_deg = need(&b, &s->pennation_angle, "pennation_angle", 1);
    if (isfinite(alpha_deg) && alpha_deg >= 90.0)
        fail_at(&b, s->pennation_angle.where, "%s must be below 90 degrees, found %g",
                "pennation_angle", alpha_deg);
    m->pennation_angle_rad = alpha_deg * M_PI / 180.0;

    /* timescale and max_contraction_velocity say the same thing (tau_c = 1/vmax). */
    if (s->timescale.given) {
        m->timescale_s = need(&b, &s->timescale, "timescale", 0);
        if (s->max_contraction_velocity.given && isfinite(m->timescale_s)) {
            double vmax = need(&b, &s->max_contraction_velocity, "max_contraction_velocity", 0);
            if (isfinite(vmax) && !tow_vmax_agrees(vmax, m->timescale_s))
                fail_at(&b, s->max_contraction_velocity.where,
                        "%s %g disagrees with timescale (must equal 1/timescale)",
                        "max_contraction_velocity", vmax);
        }
    } else if (s->max_contraction_velocity.given) {
        m->timescale_s = 1.0 / need(&b, &s->max_contraction_velocity, "max_contraction_velocity", 0);
    } else {
        fail_at(&b, s->where, "no %s given (add 'timescale SECONDS' = 1/vmax)", "timescale", 0);
    }

    if (m->activation == TOW_ACTIVATION_MODEL7) {
        m->tau_act_s = need(&b, &s->activation_timeconstant, "activation_timeconstant", 0);
        m->tau_deact_s = need(&b, &s->deactivation_timeconstant, "deactivation_timeconstant", 0);
    } else {
        m->activation1 = need(&b, &s->activation1, "activation1", 1);
        m->activation2 = need(&b, &s->activation2, "activation2", 0);
    }
    m->damping_norm = s->damping.given ? need(&b, &s->damping, "damping", 0) : TOW_DEFAULT_DAMPING;

    if (s->tendon_force_length.given)
        build_curve(&b, &s->tendon_force_length, "the tendon force-length curve", TOW_EXTEND_SLOPE,
                    &m->tendon_curve);
    else if (tow_default_tendon_curve(&m->tendon_curve))
        b.failed = 1;
    if (s->active_force_length.given)
        build_curve(&b, &s->active_force_length, "the active force-length curve", TOW_EXTEND_SLOPE,
                    &m->active_curve);
    else if (tow_default_active_curve(&m->active_curve))
        b.failed = 1;
    m->passive_kind = TOW_PASSIVE_BUILTIN;
    if (s->passive_force_length.given &&
        build_curve(&b, &s->passive_force_length, "the passive force-length curve",
                    TOW_EXTEND_SLOPE, &m->passive_curve) == 0)
        m->passive_kind = TOW_PASSIVE_CURVE;

    build_excitation(&b, m);

    if (b.failed) {
        tow_muscle_free(m);
        return -1;
    }
    tow_muscle_update_derived(m);
    return 0;
}
