/* json.c - an entry's verdict as JSON (tow_entry.h): what `tow check --json`
 * prints for each entry and `tow serve` answers for an upload. */
#include "tow_entry.h"

#include <stdlib.h>

json_t *tow_entry_json(const tow_entry *e)
{
    const tow_check_report *r = &e->report;
    tow_json b = {0};
    json_t *o = tow_json_object(&b);
    /* Filled first, placed last (the keys keep their order in the text). */
    json_t *viol = tow_json_array(&b), *warn = tow_json_array(&b),
           *rules = tow_json_array(&b), *derived = tow_json_object(&b);
    for (int i = 0; !b.failed && i < r->result_count; i++) {
        const tow_check_result *x = &r->results[i];
        json_t *q = tow_json_object(&b);
        tow_json_set(&b, q, "rule", json_string(tow_rule_name(x->rule)));
        tow_json_set(&b, q, "status", json_string(tow_check_status_name(x->status)));
        tow_json_set(&b, q, "file", tow_json_str(x->file));
        tow_json_set(&b, q, "line", json_integer(x->line));
        tow_json_set(&b, q, "value", tow_json_num(x->value));
        tow_json_set(&b, q, "min", tow_json_num(x->min));
        tow_json_set(&b, q, "max", tow_json_num(x->max));
        tow_json_set(&b, q, "unit", json_string(x->unit ? x->unit : ""));
        tow_json_set(&b, q, "message", tow_json_str(x->message));
        if (x->status == TOW_CHECK_FAIL) {
            json_t *v = tow_json_object(&b);
            tow_json_set(&b, v, "rule", json_string(tow_rule_name(x->rule)));
            tow_json_set(&b, v, "file", tow_json_str(x->file));
            tow_json_set(&b, v, "line", json_integer(x->line));
            tow_json_set(&b, v, "value", tow_json_num(x->value));
            tow_json_set(&b, v, "limit", tow_json_num(x->limit));
            tow_json_set(&b, v, "unit", json_string(x->unit ? x->unit : ""));
            tow_json_set(&b, v, "message", tow_json_str(x->message));
            tow_json_append(&b, viol, v);
        }
        tow_json_append(&b, rules, q);
    }
    for (int i = 0; !b.failed && i < r->warnings.count; i++) {
        const tow_diag *d = &r->warnings.items[i];
        json_t *w = tow_json_object(&b);
        tow_json_set(&b, w, "file", tow_json_str(d->file));
        tow_json_set(&b, w, "line", json_integer(d->line));
        tow_json_set(&b, w, "message", tow_json_str(d->message));
        tow_json_append(&b, warn, w);
    }
    const tow_check_derived *d = &r->derived;
    if (!b.failed) {
        tow_json_set(&b, derived, "area_cm2", tow_json_num(d->area_cm2));
        tow_json_set(&b, derived, "volume_cm3", tow_json_num(d->volume_cm3));
        tow_json_set(&b, derived, "vmax_per_s", tow_json_num(d->vmax_per_s));
        tow_json_set(&b, derived, "power_W", tow_json_num(d->power_W));
        tow_json_set(&b, derived, "excitation_integral_s", tow_json_num(d->excitation_integral_s));
        tow_json_set(&b, derived, "excitation_points", json_integer(d->excitation_points));
        tow_json_set(&b, o, "file", tow_json_str(e->spec ? e->spec : r->path));
        tow_json_set(&b, o, "muscle", tow_json_str(r->muscle));
        tow_json_set(&b, o, "valid", json_boolean(r->valid));
        tow_json_set(&b, o, "readable", json_boolean(!r->read_failed));
        tow_json_set(&b, o, "sha256", e->sha256[0] ? json_string(e->sha256) : json_null());
        tow_json_set(&b, o, "bytes", json_integer(e->bytes));
    }
    tow_json_set(&b, o, "violations", viol);
    tow_json_set(&b, o, "warnings", warn);
    tow_json_set(&b, o, "derived", derived);
    tow_json_set(&b, o, "rules", rules);
    return tow_json_finish(&b, o);
}
