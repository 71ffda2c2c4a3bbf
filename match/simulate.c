/* simulate.c - one simulation of one or two .msl files, as `tow simulate`
 * runs and shows it (tow_match.h): the muscles through the entry pipeline,
 * the engine's run, the summary as text or JSON, the .mot text. */
#include "tow_match.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void tow_simulation_defaults(tow_simulation_options *o)
{
    memset(o, 0, sizeof *o);
    tow_sim_options_default(&o->sim);
}

void tow_simulation_default_conditions(tow_simulation_options *o)
{
    tow_sim_options match;
    tow_match_sim_options(&match, 0);
    o->sim.passive_on = o->file_count == 2 ? match.passive_on : 1;
}

const char *tow_simulation_conditions(const tow_simulation_options *o)
{
    return o->sim.passive_on ? "lab" : "tournament";
}

/* The line that says it, in words. */
static const char *conditions_text(const tow_simulation_options *o)
{
    return o->sim.passive_on
           ? "lab (passive fiber force on, as the lab's experiments; tournament matches "
             "run with it off: --passive off)"
           : "tournament (passive fiber force off, as every tournament match)";
}

int tow_simulation_check(const tow_simulation_options *o, char *msg, size_t size)
{
    const tow_sim_options *s = &o->sim;
    if (!(s->duration_s > 0) || !(s->rtol > 0) || !(s->atol_x_m > 0) || s->sample_interval_s < 0) {
        snprintf(msg, size, "--duration, --rtol and --atol must be > 0, --interval >= 0");
        return -1;
    }
    if (s->motion == TOW_MOTION_FREE && fabs(s->start_m) > TOW_SUPPORT_GAP_M) {
        snprintf(msg, size, "--start must be within the supports, |x0| <= %g m",
                 TOW_SUPPORT_GAP_M);
        return -1;
    }
    return 0;
}

/* The muscle names of a file, for the message that asks to pick some. */
static void list_names(const tow_muscle *m, int n, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int i = 0; i < n; i++) {
        size_t used = strlen(buf);
        if (used + 8 >= size) {
            snprintf(buf + used, size - used, ", ...");
            return;
        }
        snprintf(buf + used, size - used, "%s%s", i ? ", " : "", m[i].name);
    }
}

/* Two files: one muscle each, the first on the left. */
static int pick_two(tow_simulation *s, tow_diag_list *diag)
{
    char names[1024];
    const tow_simulation_options *o = &s->opt;
    for (int f = 0; f < 2; f++)
        if (s->counts[f] != 1) {
            list_names(s->store[f], s->counts[f], names, sizeof names);
            tow_diag_add(diag, TOW_DIAG_ERROR, o->files[f], 0,
                         "an entry file must hold exactly one muscle besides defaultmuscle; "
                         "this one has %d%s%s%s: name one as %s:NAME", s->counts[f],
                         s->counts[f] ? " (" : "", names, s->counts[f] ? ")" : "", o->files[f]);
            return -1;
        }
    s->side[0] = &s->store[0][0];
    s->side[1] = &s->store[1][0];
    return 0;
}

int tow_simulation_load(tow_simulation *s, const tow_simulation_options *o,
                        tow_diag_list *diag)
{
    memset(s, 0, sizeof *s);
    s->opt = *o;
    for (int f = 0; f < o->file_count; f++) {
        s->counts[f] = tow_entry_load_models(o->files[f], &s->store[f], diag);
        if (s->counts[f] < 0)
            return -1;
    }
    if (o->file_count == 2)
        return pick_two(s, diag);
    int n = s->counts[0];
    if (n == 0 || n > 2) {
        char names[1024];
        list_names(s->store[0], n, names, sizeof names);
        tow_diag_add(diag, TOW_DIAG_ERROR, o->files[0], 0,
                     "expected one or two muscles besides defaultmuscle, found %d%s%s%s: pick "
                     "them as %s:NAME [%s:NAME]", n, n ? " (" : "", names, n ? ")" : "",
                     o->files[0], o->files[0]);
        return -1;
    }
    if (n == 2) {
        s->side[0] = &s->store[0][0];
        s->side[1] = &s->store[0][1];
    } else {
        s->side[o->lone_left ? 0 : 1] = &s->store[0][0];
    }
    return 0;
}

int tow_simulation_run(tow_simulation *s, tow_diag_list *diag)
{
    s->ran = 1;     /* the result is the engine's to free even after a failure */
    return tow_simulate(s->side[0], s->side[1], &s->opt.sim, &s->result, diag) ? -1 : 0;
}

static const char *motion_name(tow_motion_kind k)
{
    return k == TOW_MOTION_FIXED ? "fixed" : k == TOW_MOTION_SPEED ? "constant speed" : "free";
}

void tow_simulation_text(const tow_simulation *s, FILE *out)
{
    const tow_sim_options *o = &s->opt.sim;
    const tow_sim_result *r = &s->result;
    tow_muscle *const *side = s->side;
    const char *n1 = side[0] ? side[0]->name : "(none)", *n2 = side[1] ? side[1]->name : "(none)";
    tow_print_line(out, "left (muscle 1): %s    right (muscle 2): %s", n1, n2); /* names cleaned */
    fprintf(out, "conditions: %s\n", conditions_text(&s->opt));
    fprintf(out, "motion: %s, %g s, passive force %s, rtol %g\n", motion_name(o->motion),
            o->duration_s, o->passive_on ? "on" : "off", o->rtol);
    double x1 = r->x_final_m;
    const char *verdict = fabs(x1) <= TOW_MATCH_TIE_X_M ? "a tie (|x| <= 1e-6 m)"
                          : x1 < 0        ? "left side: muscle 1 wins"
                                          : "right side: muscle 2 wins";
    fprintf(out, "x(%g s) = %+.9f m   %s\n", o->duration_s, x1,
            o->motion == TOW_MOTION_FREE ? verdict : "(prescribed motion)");
    for (int i = 0; i < 2; i++)
        if (side[i])
            fprintf(out, "%-6s %-20s peak force %9.3f N   final %9.3f N   excitation integral "
                         "%.6f\n", i ? "right" : "left", side[i]->name, r->peak_force_N[i],
                    r->final_force_N[i], r->excitation_integral[i]);
    fprintf(out, "solver: %ld steps, %ld RHS evaluations, %ld restarts (%ld events), %d support "
                 "hits\n", r->steps, r->rhs_evals, r->restarts, r->events, r->support_hits);
}

#define SET(o, k, v) tow_json_set(&b, (o), (k), (v))

char *tow_simulation_json(const tow_simulation *s)
{
    const tow_sim_options *opt = &s->opt.sim;
    const tow_sim_result *r = &s->result;
    tow_json b = {0};
    json_t *o = tow_json_object(&b);
    SET(o, "x1", json_real(r->x_final_m));
    SET(o, "x_dot_final", json_real(r->x_dot_final_m_s));
    SET(o, "x_integral", json_real(r->x_integral_m_s));
    SET(o, "duration", json_real(opt->duration_s));
    SET(o, "motion", json_string(motion_name(opt->motion)));
    SET(o, "passive", json_boolean(opt->passive_on));
    SET(o, "conditions", json_string(tow_simulation_conditions(&s->opt)));
    const char *winner = fabs(r->x_final_m) <= TOW_MATCH_TIE_X_M ? "tie"
                         : r->x_final_m < 0                 ? "left" : "right";
    SET(o, "winner_side", json_string(winner));
    for (int i = 0; i < 2; i++) {
        json_t *m = SET(o, i ? "right" : "left", s->side[i] ? tow_json_object(&b) : json_null());
        if (!s->side[i])
            continue;
        SET(m, "name", tow_json_str(s->side[i]->name));
        SET(m, "peak_force", json_real(r->peak_force_N[i]));
        SET(m, "final_force", json_real(r->final_force_N[i]));
        SET(m, "excitation_integral", json_real(r->excitation_integral[i]));
    }
    json_t *sv = SET(o, "solver", tow_json_object(&b));
    SET(sv, "steps", json_integer(r->steps));
    SET(sv, "rhs_evals", json_integer(r->rhs_evals));
    SET(sv, "restarts", json_integer(r->restarts));
    SET(sv, "events", json_integer(r->events));
    SET(sv, "support_hits", json_integer(r->support_hits));
    return tow_json_dump(&b, o, JSON_INDENT(2) | JSON_REAL_PRECISION(12));
}

char *tow_simulation_mot(const tow_simulation *s)
{
    /* The motion's name line names the muscles ("design_vs_house"), so a
     * plot of it is titled by what was simulated. */
    tow_muscle *const *side = s->side;
    char title[2 * TOW_NAME_MAX + 8];
    if (side[0] && side[1])
        snprintf(title, sizeof title, "%s_vs_%s", side[0]->name, side[1]->name);
    else
        snprintf(title, sizeof title, "%s", side[0] ? side[0]->name : side[1]->name);
    /* Each muscle's l0 in the header, so `tow view` shows l/l0; then the
     * conditions (readers skip key=value lines they do not know), so the
     * file says how it was run. */
    char how[512];
    snprintf(how, sizeof how, "conditions=%s\npassive_force=%s\n",
             tow_simulation_conditions(&s->opt), s->opt.sim.passive_on ? "on" : "off");
    return tow_mot_text_l0(title, &s->result.trajectory, side[0] ? side[0]->name : NULL,
                           side[1] ? side[1]->name : NULL,
                           side[0] ? side[0]->optimal_fiber_length_m : NAN,
                           side[1] ? side[1]->optimal_fiber_length_m : NAN, how);
}

void tow_simulation_free(tow_simulation *s)
{
    if (s->ran)
        tow_sim_result_free(&s->result);
    for (int f = 0; f < 2; f++)
        tow_entry_free_models(s->store[f], s->counts[f] > 0 ? s->counts[f] : 0);
    memset(s, 0, sizeof *s);
}
