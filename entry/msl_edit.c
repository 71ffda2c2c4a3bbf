/* msl_edit.c - an entry's text with new values of its design variables
 * (tow_entry.h), for the live editor (`tow edit`, `/edit`).
 *
 * The text is parsed once (the reader gives the line of every value); a
 * value that did not change leaves its line alone, a changed one has its
 * number replaced on its own line (the rest of the line, comments and
 * layout, kept), a value the muscle did not set (or inherited from
 * defaultmuscle) is added as a line before `endmuscle`, and a changed
 * excitation replaces its begin..endexcitation block. So a student's
 * comments survive every save of the editor. */
#include "tow_entry.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const keywords[TOW_EDIT_VAR_COUNT] = {
    "max_force", "optimal_fiber_length", "tendon_slack_length", "pennation_angle",
    "timescale", "activation_timeconstant", "deactivation_timeconstant"};

const char *tow_edit_var_keyword(tow_edit_var v)
{
    return (int)v >= 0 && v < TOW_EDIT_VAR_COUNT ? keywords[v] : "?";
}

static const tow_msl_number *number_of(const tow_msl_muscle *m, tow_edit_var v)
{
    switch (v) {
    case TOW_EDIT_MAX_FORCE: return &m->max_force;
    case TOW_EDIT_OPTIMAL_FIBER_LENGTH: return &m->optimal_fiber_length;
    case TOW_EDIT_TENDON_SLACK_LENGTH: return &m->tendon_slack_length;
    case TOW_EDIT_PENNATION_ANGLE: return &m->pennation_angle;
    case TOW_EDIT_TIMESCALE: return &m->timescale;
    case TOW_EDIT_TAU_ACT: return &m->activation_timeconstant;
    case TOW_EDIT_TAU_DEACT: return &m->deactivation_timeconstant;
    default: return NULL;
    }
}

const char *tow_edit_format_keyword(tow_exc_format f)
{
    switch (f) {
    case TOW_EXC_FORMAT_SPLINE_FIT: return "natural_cubic";
    case TOW_EXC_FORMAT_LINEAR: return "linear";
    case TOW_EXC_FORMAT_GCV: return "gcv_spline";
    case TOW_EXC_FORMAT_STEP:
    case TOW_EXC_FORMAT_UNSET:
    default: return "step_function";
    }
}

int tow_edit_format_parse(const char *word, tow_exc_format *out)
{
    /* A file's words (the reader's), and two short ones; a GCV spline is
     * no format an edit can give (the model takes none). */
    tow_exc_format f;
    if (!strcmp(word, "step"))
        f = TOW_EXC_FORMAT_STEP;
    else if (!strcmp(word, "spline"))
        f = TOW_EXC_FORMAT_SPLINE_FIT;
    else if (tow_msl_format_parse(word, &f) != 0 || f == TOW_EXC_FORMAT_GCV)
        return -1;
    *out = f;
    return 0;
}

void tow_entry_edits_free(tow_entry_edits *ed)
{
    free(ed->exc_t_s);
    free(ed->exc_u);
    memset(ed, 0, sizeof *ed);
}

/* ---- The edits as JSON: {"max_force": 400, ..., "excitation": {"format":
 * "linear", "points": [[0, 0], [0.5, 1]]}} ---- */

int tow_entry_edits_from_json(const char *json, size_t len, tow_entry_edits *ed, char *err,
                              size_t err_size)
{
    memset(ed, 0, sizeof *ed);
    json_error_t je;
    json_t *root = json_loadb(json, len, JSON_REJECT_DUPLICATES, &je);
    if (!root || !json_is_object(root)) {
        snprintf(err, err_size, "the edits are not a JSON object (%s)", root ? "not an object"
                                                                              : je.text);
        json_decref(root);
        return -1;
    }
    const char *key;
    json_t *v;
    json_object_foreach(root, key, v) {
        int k = -1;
        for (int i = 0; i < TOW_EDIT_VAR_COUNT; i++)
            if (!strcmp(key, keywords[i]))
                k = i;
        if (k >= 0) {
            if (!json_is_number(v) || !isfinite(json_number_value(v))) {
                snprintf(err, err_size, "%s must be a finite number", keywords[k]);
                goto fail;
            }
            ed->has[k] = 1;
            ed->value[k] = json_number_value(v);
            continue;
        }
        if (strcmp(key, "excitation") != 0) {
            snprintf(err, err_size, "unknown design variable '%.60s' (known: max_force, "
                     "optimal_fiber_length, tendon_slack_length, pennation_angle, timescale, "
                     "activation_timeconstant, deactivation_timeconstant, excitation)", key);
            goto fail;
        }
        json_t *fmt = json_object_get(v, "format"), *pts = json_object_get(v, "points");
        if (!json_is_object(v) || !json_is_string(fmt) || !json_is_array(pts)) {
            snprintf(err, err_size, "excitation must be {\"format\": \"step_function\" | "
                     "\"linear\" | \"natural_cubic\", \"points\": [[t, u], ...]}");
            goto fail;
        }
        if (tow_edit_format_parse(json_string_value(fmt), &ed->format) != 0) {
            snprintf(err, err_size, "excitation format '%.40s' is not step_function, linear "
                     "or natural_cubic", json_string_value(fmt));
            goto fail;
        }
        size_t n = json_array_size(pts);
        if (n < 1 || n > TOW_EDIT_MAX_POINTS) {
            snprintf(err, err_size, "the excitation needs 1 to %d points (it has %zu)",
                     TOW_EDIT_MAX_POINTS, n);
            goto fail;
        }
        ed->exc_t_s = malloc(n * sizeof *ed->exc_t_s);
        ed->exc_u = malloc(n * sizeof *ed->exc_u);
        if (!ed->exc_t_s || !ed->exc_u) {
            snprintf(err, err_size, "out of memory");
            goto fail;
        }
        for (size_t i = 0; i < n; i++) {
            json_t *p = json_array_get(pts, i);
            json_t *t = json_array_get(p, 0), *u = json_array_get(p, 1);
            if (!json_is_array(p) || json_array_size(p) != 2 || !json_is_number(t) ||
                !json_is_number(u) || !isfinite(json_number_value(t)) ||
                !isfinite(json_number_value(u))) {
                snprintf(err, err_size, "excitation point %zu must be [t, u], two finite "
                         "numbers", i + 1);
                goto fail;
            }
            ed->exc_t_s[i] = json_number_value(t);
            ed->exc_u[i] = json_number_value(u);
        }
        ed->has_excitation = 1;
        ed->exc_count = (int)n;
    }
    json_decref(root);
    return 0;
fail:
    json_decref(root);
    tow_entry_edits_free(ed);
    return -1;
}

/* ---- The text ---- */

typedef struct {
    const char *start;          /* the line's first byte in the text */
    size_t len;                 /* its bytes with its '\n' */
    char *replace;              /* new text for the whole line (owned), or NULL: kept */
    tow_strbuf before;          /* lines added before it */
} line_t;

/* Is the keyword kw at s[i] a whole word? */
static int word_at(const char *s, size_t n, size_t i, const char *kw)
{
    size_t k = strlen(kw);
    if (i + k > n || memcmp(s + i, kw, k) != 0)
        return 0;
    int before_ok = i == 0 || !(isalnum((unsigned char)s[i - 1]) || s[i - 1] == '_');
    int after_ok = i + k == n || !(isalnum((unsigned char)s[i + k]) || s[i + k] == '_');
    return before_ok && after_ok;
}

/* The line with the word after keyword kw replaced by value. NULL when kw
 * is not on the line. */
static char *replace_after(const char *s, size_t n, const char *kw, const char *value)
{
    for (size_t i = 0; i < n; i++) {
        if (!word_at(s, n, i, kw))
            continue;
        size_t j = i + strlen(kw);
        while (j < n && (s[j] == ' ' || s[j] == '\t'))
            j++;
        size_t e = j;
        while (e < n && !isspace((unsigned char)s[e]) && s[e] != '/')
            e++;
        if (e == j)
            return NULL;
        tow_strbuf b = {0};
        tow_strbuf_add(&b, s, j);
        tow_strbuf_puts(&b, value);
        tow_strbuf_add(&b, s + e, n - e);
        return tow_strbuf_finish(&b);
    }
    return NULL;
}

static void excitation_block(tow_strbuf *b, const tow_entry_edits *ed, const char *abscissa)
{
    char t[40], u[40];
    tow_strbuf_printf(b, "beginexcitation %s\n", abscissa ? abscissa : "time");
    for (int i = 0; i < ed->exc_count; i++)
        tow_strbuf_printf(b, "   (%s, %s)\n", tow_format_exact(t, sizeof t, ed->exc_t_s[i]),
                          tow_format_exact(u, sizeof u, ed->exc_u[i]));
    tow_strbuf_puts(b, "endexcitation\n");
}

static int same_excitation(const tow_msl_muscle *m, const tow_entry_edits *ed)
{
    tow_exc_format f = m->excitation_format == TOW_EXC_FORMAT_UNSET ? TOW_EXC_FORMAT_STEP
                                                                    : m->excitation_format;
    if (!m->excitation.given || m->excitation.n != ed->exc_count || f != ed->format)
        return 0;
    for (int i = 0; i < ed->exc_count; i++)
        if (m->excitation.x[i] != ed->exc_t_s[i] || m->excitation.y[i] != ed->exc_u[i])
            return 0;
    return 1;
}

/* The text as lines (each with its '\n'); count in *count. NULL when out of memory. */
static line_t *split_lines(const char *text, long length, int *count)
{
    int nlines = 2;
    for (long i = 0; i < length; i++)
        nlines += text[i] == '\n';
    line_t *lines = calloc((size_t)nlines, sizeof *lines);
    if (!lines)
        return NULL;
    int n = 0;
    for (long i = 0; i < length;) {
        long e = i;
        while (e < length && text[e] != '\n')
            e++;
        if (e < length)
            e++;
        lines[n].start = text + i;
        lines[n].len = (size_t)(e - i);
        n++;
        i = e;
    }
    *count = n;
    return lines;
}

/* The changed numbers: on their own line, or added before endmuscle. */
static int edit_numbers(const char *name, const tow_msl_muscle *m, const tow_entry_edits *ed,
                        line_t *lines, int count, tow_diag_list *diag)
{
    int end_line = m->end.line;
    for (int v = 0; v < TOW_EDIT_VAR_COUNT; v++) {
        if (!ed->has[v])
            continue;
        const tow_msl_number *num = number_of(m, (tow_edit_var)v);
        char value[40];
        tow_format_exact(value, sizeof value, ed->value[v]);
        if (num->given && !num->inherited && num->value == ed->value[v])
            continue;               /* unchanged: the line stays as the student wrote it */
        int ln = num->where.line;
        if (!(num->given && !num->inherited && ln >= 1 && ln <= count)) {
            tow_strbuf_printf(&lines[end_line - 1].before, "%s %s\n", keywords[v], value);
            continue;
        }
        line_t *l = &lines[ln - 1];
        char *rep = l->replace ? replace_after(l->replace, strlen(l->replace), keywords[v], value)
                               : replace_after(l->start, l->len, keywords[v], value);
        if (!rep) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, ln, "%s is set on this line in a way the "
                         "editor cannot rewrite; edit the line by hand", keywords[v]);
            return -1;
        }
        free(l->replace);
        l->replace = rep;
    }
    return 0;
}

/* The line of the endexcitation that closes the block opened at line bl,
 * or 0. */
static int excitation_end(const line_t *lines, int count, int bl)
{
    for (int el = bl; el <= count; el++) {
        const line_t *l = &lines[el - 1];
        for (size_t i = 0; i < l->len; i++)
            if (word_at(l->start, l->len, i, "endexcitation"))
                return el;
    }
    return 0;
}

/* A changed excitation: its block (or reference line) replaced, its format
 * word rewritten, or both added before endmuscle. */
static int edit_excitation(const char *name, const tow_msl_muscle *m, const tow_entry_edits *ed,
                           line_t *lines, int count, tow_diag_list *diag)
{
    if (!ed->has_excitation || same_excitation(m, ed))
        return 0;
    const tow_msl_curve *c = &m->excitation;
    /* The file gets the word every written file has (tow_msl_format_keyword). */
    const char *fmt = tow_msl_format_keyword(ed->format == TOW_EXC_FORMAT_UNSET
                                             ? TOW_EXC_FORMAT_STEP : ed->format);
    int end_line = m->end.line;
    int fl = m->excitation_format_where.line;
    int format_here = m->excitation_format != TOW_EXC_FORMAT_UNSET && fl >= 1 && fl <= count &&
                      fl > m->where.line && fl < end_line;
    /* The same format keeps the student's word for it (spline_fit and
     * natural_cubic say the same). */
    if (format_here && m->excitation_format != ed->format) {
        line_t *l = &lines[fl - 1];
        char *rep = replace_after(l->start, l->len, "excitation_format", fmt);
        if (rep) {
            free(l->replace);
            l->replace = rep;
        } else {
            format_here = 0;
        }
    }
    int bl = c->where.line;
    if (!(c->given && !c->inherited && bl >= 1 && bl <= count)) {
        tow_strbuf *b = &lines[end_line - 1].before;
        if (!format_here)
            tow_strbuf_printf(b, "excitation_format %s\n", fmt);
        excitation_block(b, ed, "time");
        return 0;
    }
    /* A named function's reference line is replaced by an inline block. */
    int el = c->function_name ? bl : excitation_end(lines, count, bl);
    if (el == 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, bl, "no endexcitation after this "
                     "beginexcitation");
        return -1;
    }
    tow_strbuf b = {0};
    if (!format_here)
        tow_strbuf_printf(&b, "excitation_format %s\n", fmt);
    excitation_block(&b, ed, m->excitation_abscissa);
    free(lines[bl - 1].replace);
    lines[bl - 1].replace = tow_strbuf_finish(&b);
    for (int k = bl + 1; k <= el; k++) {
        free(lines[k - 1].replace);
        lines[k - 1].replace = strdup("");
    }
    return 0;
}

int tow_entry_edit_text(const char *name, const char *text, long length,
                        const tow_entry_edits *ed, char **out, tow_diag_list *diag)
{
    *out = NULL;
    tow_msl_file f;
    memset(&f, 0, sizeof f);
    if (tow_msl_parse(name, text, length, NULL, &f, diag) != 0) {
        tow_msl_free(&f);
        return -1;
    }
    if (f.muscle_count != 1) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0,
                     "the editor changes a file of one muscle; this one has %d (take one out "
                     "with tow submit FILE.msl:NAME, or edit it by hand)", f.muscle_count);
        tow_msl_free(&f);
        return -1;
    }
    const tow_msl_muscle *m = &f.muscles[0];
    int count = 0;
    line_t *lines = split_lines(text, length, &count);
    int rc = lines ? 0 : -1;
    if (!lines)
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory");
    if (rc == 0 && (m->end.line < 1 || m->end.line > count)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "no endmuscle line found to add values "
                     "before");
        rc = -1;
    }
    if (rc == 0)
        rc = edit_numbers(name, m, ed, lines, count, diag);
    if (rc == 0)
        rc = edit_excitation(name, m, ed, lines, count, diag);
    if (rc == 0) {
        tow_strbuf b = {0};
        for (int i = 0; i < count; i++) {
            if (lines[i].before.len)
                tow_strbuf_add(&b, lines[i].before.data, lines[i].before.len);
            if (lines[i].replace)
                tow_strbuf_puts(&b, lines[i].replace);
            else
                tow_strbuf_add(&b, lines[i].start, lines[i].len);
        }
        *out = tow_strbuf_finish(&b);
        if (!*out) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory");
            rc = -1;
        }
    }
    for (int i = 0; lines && i < count; i++) {
        free(lines[i].replace);
        tow_strbuf_free(&lines[i].before);
    }
    free(lines);
    tow_msl_free(&f);
    return rc;
}
