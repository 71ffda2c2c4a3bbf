/* json.c - JSON documents built with every jansson result checked
 * (tow_util.h).
 *
 * jansson's constructors return NULL when memory runs out and its set and
 * append calls return -1; a document built without looking at either is
 * silently incomplete (a results.json without its matches). The builder
 * records the first failure and tow_json_finish turns it into one NULL for
 * the caller, so a producer checks once, at the end. json_object_set_new and
 * json_array_append_new take the value's reference even when they fail, so
 * nothing leaks on these paths. */
#include "tow_util.h"

#include <math.h>
#include <stdlib.h>

json_t *tow_json_str(const char *s)
{
    if (!s)
        return json_null();
    char *clean = tow_utf8_clean(s);
    json_t *j = clean ? json_string(clean) : NULL;
    free(clean);
    return j;
}

json_t *tow_json_text(const char *s)
{
    if (!s)
        return json_null();
    char *clean = tow_utf8_clean_lines(s);
    json_t *j = clean ? json_string(clean) : NULL;
    free(clean);
    return j;
}

json_t *tow_json_num(double v)
{
    return isfinite(v) ? json_real(v == 0.0 ? 0.0 : v) : json_null();
}

json_t *tow_json_set(tow_json *b, json_t *obj, const char *key, json_t *value)
{
    if (!obj || !value) {
        json_decref(value);
        b->failed = 1;
        return NULL;
    }
    if (json_object_set_new(obj, key, value) != 0) {
        b->failed = 1;
        return NULL;
    }
    return value;
}

json_t *tow_json_append(tow_json *b, json_t *arr, json_t *value)
{
    if (!arr || !value) {
        json_decref(value);
        b->failed = 1;
        return NULL;
    }
    if (json_array_append_new(arr, value) != 0) {
        b->failed = 1;
        return NULL;
    }
    return value;
}

json_t *tow_json_object(tow_json *b)
{
    json_t *o = json_object();
    if (!o)
        b->failed = 1;
    return o;
}

json_t *tow_json_array(tow_json *b)
{
    json_t *a = json_array();
    if (!a)
        b->failed = 1;
    return a;
}

json_t *tow_json_finish(tow_json *b, json_t *root)
{
    if (b->failed || !root) {
        json_decref(root);
        return NULL;
    }
    return root;
}

char *tow_json_dump(tow_json *b, json_t *root, size_t flags)
{
    root = tow_json_finish(b, root);
    char *text = root ? json_dumps(root, flags) : NULL;
    json_decref(root);
    return text;
}
