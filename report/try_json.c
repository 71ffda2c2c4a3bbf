/* try_json.c - what the live editor is told after a change (tow_report.h):
 * `tow check --json`'s object for the entry (tow_entry_json), then what
 * trying it found (study/try.c): the design variables with their sliders
 * and legal intervals, the excitation as written, the matches and, for the
 * first, its thinned trajectory and both entries' curves in the shape the
 * match viewer reads (viewer.js). Reads structs, writes bytes. */
#include "report_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static json_t *match_json(tow_json *j, const tow_try *t, const tow_study_match *m, int first)
{
    const tow_match_result *r = &m->result;
    json_t *o = tow_json_object(j);
    char mm[48];
    tow_json_set(j, o, "opponent", tow_json_str(m->opponent->id));
    tow_json_set(j, o, "opponent_muscle", tow_json_str(m->opponent->muscle_name));
    tow_json_set(j, o, "x1_m", tow_json_num(r->x1_m));
    tow_json_set(j, o, "x1_mm", json_string(tow_report_mm(r->x1_m, mm, sizeof mm)));
    tow_json_set(j, o, "pull_m", tow_json_num(tow_match_pull_m(r, 0)));
    tow_json_set(j, o, "winner", tow_json_str(r->winner_side == 0 ? t->self.id
                                                                  : m->opponent->id));
    tow_json_set(j, o, "won", json_boolean(r->winner_side == 0));
    tow_json_set(j, o, "tiebreak", json_string(tow_match_tiebreak_name(r->tiebreak)));
    tow_json_set(j, o, "certain", json_boolean(r->certain));
    tow_json_set(j, o, "ok", json_boolean(r->ok));
    if (first && r->trajectory.count > 0) {
        json_t *tr = tow_json_set(j, o, "trajectory", tow_json_object(j));
        report_trajectory_json(j, tr, &r->trajectory);
        json_t *ents = tow_json_set(j, o, "entries", tow_json_array(j));
        tow_json_append(j, ents, report_entry_json(j, t->self.id, &t->entry.model, 0, "",
                                                   &t->study.shape, NULL, NULL));
        tow_json_append(j, ents, report_entry_json(j, m->opponent->id, m->opponent->muscle, 0,
                                                   "", &m->opponent_shape, NULL, NULL));
    }
    return o;
}

char *tow_try_json(const tow_try *t, const char *edited_text)
{
    tow_json b = {0};
    json_t *o = t->have_entry ? tow_entry_json(&t->entry) : tow_json_object(&b);
    if (!o)
        return NULL;
    if (edited_text)
        tow_json_set(&b, o, "text", tow_json_text(edited_text));
    json_t *vars = tow_json_set(&b, o, "design", tow_json_array(&b));
    for (int i = 0; i < t->var_count; i++) {
        const tow_try_var *v = &t->vars[i];
        json_t *q = tow_json_append(&b, vars, tow_json_object(&b));
        tow_json_set(&b, q, "key", json_string(tow_edit_var_keyword(v->var)));
        tow_json_set(&b, q, "unit", json_string(tow_try_var_unit(v->var)));
        tow_json_set(&b, q, "value", tow_json_num(v->value));
        tow_json_set(&b, q, "line", json_integer(v->line));
        tow_json_set(&b, q, "slider_min", tow_json_num(v->slider_lo));
        tow_json_set(&b, q, "slider_max", tow_json_num(v->slider_hi));
        tow_json_set(&b, q, "legal_min", v->has_legal ? tow_json_num(v->legal_lo) : json_null());
        tow_json_set(&b, q, "legal_max", v->has_legal ? tow_json_num(v->legal_hi) : json_null());
    }
    if (t->var_count > 0) {
        json_t *e = tow_json_set(&b, o, "excitation", tow_json_object(&b));
        tow_json_set(&b, e, "format", json_string(tow_edit_format_keyword(t->exc_format)));
        tow_json_set(&b, e, "line", json_integer(t->exc_line));
        json_t *pts = tow_json_set(&b, e, "points", tow_json_array(&b));
        for (int i = 0; i < t->exc_count; i++) {
            json_t *p = tow_json_append(&b, pts, tow_json_array(&b));
            tow_json_append(&b, p, tow_json_num(t->exc_t_s[i]));
            tow_json_append(&b, p, tow_json_num(t->exc_u[i]));
        }
    }
    if (t->have_shape) {
        /* the excitation as the simulator evaluates it, sampled (splines) */
        json_t *c = tow_json_set(&b, o, "curve", tow_json_object(&b));
        json_t *ct = tow_json_set(&b, c, "t", tow_json_array(&b));
        json_t *cu = tow_json_set(&b, c, "u", tow_json_array(&b));
        for (int i = 0; i < t->study.shape.exc_count; i++) {
            tow_json_append(&b, ct, tow_json_num(t->study.shape.exc_t_s[i]));
            tow_json_append(&b, cu, tow_json_num(t->study.shape.exc_u[i]));
        }
        tow_json_set(&b, c, "step", json_boolean(t->study.shape.exc_step));
    }
    json_t *ms = tow_json_set(&b, o, "matches", tow_json_array(&b));
    for (int k = 0; k < t->study.match_count; k++)
        tow_json_append(&b, ms, match_json(&b, t, &t->study.matches[k], k == 0));
    return tow_json_dump(&b, o, JSON_COMPACT | JSON_REAL_PRECISION(17));
}
