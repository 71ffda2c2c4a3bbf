/* json.c - an entry's verdict as JSON (tow_entry.h): what `tow check --json`
 * prints for each entry and `tow serve` answers for an upload. */
#include "tow_entry.h"

#include <math.h>
#include <stdlib.h>

/* A JSON string from any bytes (student file names): invalid UTF-8 and
 * control characters are replaced, never a failure. */
static json_t *jstr(const char *s)
{
    if (!s)
        return json_null();
    char *clean = tow_utf8_clean(s);
    json_t *j = clean ? json_string(clean) : NULL;
    free(clean);
    return j;
}

/* Numbers that are not finite (no value, no limit) become null. */
static json_t *jnum(double v)
{
    return isfinite(v) ? json_real(v == 0.0 ? 0.0 : v) : json_null();
}

/* json_object_set_new / json_array_append_new with NULL checks folded in:
 * a failure anywhere makes the whole object fail. */
static int set(json_t *obj, const char *key, json_t *value)
{
    if (!value || !obj || json_object_set_new(obj, key, value) != 0) {
        if (value && !obj)
            json_decref(value);
        return 1;
    }
    return 0;
}

static int append(json_t *arr, json_t *value)
{
    return value && arr && json_array_append_new(arr, value) == 0 ? 0 : 1;
}

json_t *tow_entry_json(const tow_entry *e)
{
    const tow_check_report *r = &e->report;
    json_t *o = json_object(), *viol = json_array(), *warn = json_array(),
           *rules = json_array(), *derived = json_object();
    int bad = !o || !viol || !warn || !rules || !derived;
    for (int i = 0; !bad && i < r->result_count; i++) {
        const tow_check_result *x = &r->results[i];
        json_t *q = json_object();
        bad |= set(q, "rule", json_string(tow_rule_name(x->rule)));
        bad |= set(q, "status", json_string(tow_check_status_name(x->status)));
        bad |= set(q, "file", jstr(x->file));
        bad |= set(q, "line", json_integer(x->line));
        bad |= set(q, "value", jnum(x->value));
        bad |= set(q, "min", jnum(x->min));
        bad |= set(q, "max", jnum(x->max));
        bad |= set(q, "unit", json_string(x->unit ? x->unit : ""));
        bad |= set(q, "message", jstr(x->message));
        if (x->status == TOW_CHECK_FAIL) {
            json_t *v = json_object();
            bad |= set(v, "rule", json_string(tow_rule_name(x->rule)));
            bad |= set(v, "file", jstr(x->file));
            bad |= set(v, "line", json_integer(x->line));
            bad |= set(v, "value", jnum(x->value));
            bad |= set(v, "limit", jnum(x->limit));
            bad |= set(v, "unit", json_string(x->unit ? x->unit : ""));
            bad |= set(v, "message", jstr(x->message));
            bad |= append(viol, v);
        }
        bad |= append(rules, q);
    }
    for (int i = 0; !bad && i < r->warnings.count; i++) {
        const tow_diag *d = &r->warnings.items[i];
        json_t *w = json_object();
        bad |= set(w, "file", jstr(d->file));
        bad |= set(w, "line", json_integer(d->line));
        bad |= set(w, "message", jstr(d->message));
        bad |= append(warn, w);
    }
    const tow_check_derived *d = &r->derived;
    if (!bad) {
        bad |= set(derived, "area_cm2", jnum(d->area_cm2));
        bad |= set(derived, "volume_cm3", jnum(d->volume_cm3));
        bad |= set(derived, "vmax_per_s", jnum(d->vmax_per_s));
        bad |= set(derived, "power_W", jnum(d->power_W));
        bad |= set(derived, "excitation_integral_s", jnum(d->excitation_integral_s));
        bad |= set(derived, "excitation_points", json_integer(d->excitation_points));
        bad |= set(o, "file", jstr(e->spec ? e->spec : r->path));
        bad |= set(o, "muscle", jstr(r->muscle));
        bad |= set(o, "valid", json_boolean(r->valid));
        bad |= set(o, "readable", json_boolean(!r->read_failed));
        bad |= set(o, "sha256", e->sha256[0] ? json_string(e->sha256) : json_null());
        bad |= set(o, "bytes", json_integer(e->bytes));
        bad |= set(o, "violations", json_incref(viol));
        bad |= set(o, "warnings", json_incref(warn));
        bad |= set(o, "derived", json_incref(derived));
        bad |= set(o, "rules", json_incref(rules));
    }
    json_decref(viol);
    json_decref(warn);
    json_decref(rules);
    json_decref(derived);
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}
