/* msl_read.c - the .msl parser: preprocessed text -> tow_msl_file.
 *
 * Mirrors SIMM's readmuscles.c: whitespace-separated tokens, top-level
 * begindynamicparameters / beginmuscle / function blocks, one big keyword
 * switch inside a muscle. Unlike SIMM it never falls back silently: a
 * value it cannot read is an error naming file:line and what was
 * expected; a keyword it does not know is a warning and the rest of that
 * line is skipped. After the whole file is read it resolves function-style
 * curves (`active_force_length_curve f3`, `excitation f7(time)`) against the
 * function blocks, which may come before or after the muscle, and then
 * applies defaultmuscle inheritance. */
#include "msl_internal.h"
#include "tow_msl.h"
#include "tow_util.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PAIR_MAX_CHARS 256      /* one "(x, y)" written with generous spaces */
#define PAIR_MAX_TOKENS 8       /* "( x , y )" is 5 tokens at most */

/* Bounds on what one file may make the reader hold or say. Real SIMM files
 * have at most a few hundred muscles and functions, tens of points per
 * curve; these are far above that and far below what would let one hostile
 * entry stall a tournament or fill its memory (a defaultmuscle curve is
 * copied into every muscle, so copies count against the point budget). */
#define PARSE_MAX_MUSCLES   1000        /* muscles besides defaultmuscle */
#define PARSE_MAX_FUNCTIONS 1000        /* beginnaturalcubicspline fN ... blocks */
#define PARSE_MAX_PARAMS    64          /* names in begindynamicparameters */
#define PARSE_MAX_POINTS    2000000L    /* curve points held, copies included */
#define PARSE_MAX_ERRORS    100         /* then reading stops */
#define PARSE_MAX_WARNINGS  100         /* then one "further warnings" note */
#define FV_WARNING "force-velocity curve is read and ignored: models 4 and 7 use the " \
                   "closed-form Hill relation"

typedef struct {
    char *s;                    /* NUL-terminated, points into the preprocessed text */
    int line;                   /* output line index (origin map) */
} tok;

/* A function block: beginnaturalcubicspline f3 ... endnaturalcubicspline. */
typedef struct {
    int number;                 /* 3 for f3 */
    tow_fn_kind kind;
    int gcv;
    int n;
    double *x, *y;
    tow_srcloc where;
} fn_def;

typedef struct {
    tow_msl_file *f;
    tow_diag_list *diag;
    tow_msl_pp_out pp;
    tok *toks;
    int ntok, pos;
    fn_def *fns;
    int nfn;
    int errors;                 /* errors this parse found (diag may be shared) */
    int warnings;               /* warnings this parse found */
    long points;                /* curve points held so far (PARSE_MAX_POINTS) */
    int muscle_cap;
} parser;

/* Which tokens end a muscle: inside a block they mean "end tag forgotten". */
static int ends_muscle(const char *s)
{
    return strcmp(s, "endmuscle") == 0 || strcmp(s, "beginmuscle") == 0;
}

/* ---- locations and diagnostics ----------------------------------------- */

static tow_srcloc loc_of(const parser *p, int t)
{
    tow_srcloc w = { NULL, 0 };
    if (p->ntok == 0)
        return (tow_srcloc){ p->f->files ? p->f->files[0] : NULL, 0 };
    if (t >= p->ntok)
        t = p->ntok - 1;        /* "end of file" is reported at the last token */
    const tow_msl_origin *o = &p->pp.origin[p->toks[t].line];
    w.file = p->f->files[o->file];
    w.line = o->line;
    return w;
}

/* Adds a diagnostic, at most PARSE_MAX_ERRORS errors and PARSE_MAX_WARNINGS
 * warnings (a file of a million unknown keywords must not make a million
 * messages), with control characters from the file made harmless. */
static void vreport(parser *p, tow_diag_level lv, tow_srcloc w, const char *fmt, va_list ap)
{
    int error = lv == TOW_DIAG_ERROR;
    int n = error ? ++p->errors : ++p->warnings;
    int max = error ? PARSE_MAX_ERRORS : PARSE_MAX_WARNINGS;
    if (n > max)
        return;
    char msg[900];
    if (n == max)
        snprintf(msg, sizeof msg, "more than %d %s: the rest are not shown%s", max - 1,
                 error ? "errors" : "warnings", error ? "; reading stops here" : "");
    else
        vsnprintf(msg, sizeof msg, fmt, ap);
    /* an escape sequence in a name must not reach a terminal: the one cleaner */
    char *clean = tow_utf8_clean(msg);
    tow_diag_add(p->diag, lv, w.file, w.line, "%s", clean ? clean : "(out of memory)");
    free(clean);
}

/* Has reading gone on long enough to be pointless? */
static int too_many_errors(const parser *p) { return p->errors >= PARSE_MAX_ERRORS; }

/* Counts n more points held; -1 (after an error at w) when over budget. */
static int budget_points(parser *p, long n, tow_srcloc w);

static void error_at(parser *p, tow_srcloc w, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void error_at(parser *p, tow_srcloc w, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vreport(p, TOW_DIAG_ERROR, w, fmt, ap);
    va_end(ap);
}

static void warn_at(parser *p, tow_srcloc w, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void warn_at(parser *p, tow_srcloc w, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vreport(p, TOW_DIAG_WARNING, w, fmt, ap);
    va_end(ap);
}

/* "line 12", or "a.msl:12" when the other location is in another file. */
static const char *describe_line(const tow_srcloc *w, const tow_srcloc *here, char *buf,
                                 size_t n)
{
    if (w->file && here->file && strcmp(w->file, here->file) != 0)
        snprintf(buf, n, "%s:%d", w->file, w->line);
    else
        snprintf(buf, n, "line %d", w->line);
    return buf;
}

static int budget_points(parser *p, long n, tow_srcloc w)
{
    if (n <= PARSE_MAX_POINTS - p->points) {
        p->points += n;
        return 0;
    }
    error_at(p, w, "more than %ld curve points in this file (defaultmuscle's and named "
             "functions' points count once for every muscle that uses them): an entry needs "
             "tens; remove generated points", PARSE_MAX_POINTS);
    p->points = PARSE_MAX_POINTS;   /* one message, whatever comes next */
    return -1;
}

/* ---- tokens ---------------------------------------------------------------- */

/* Splits the preprocessed text in place into tokens. */
static int tokenize(parser *p)
{
    int cap = 0;
    char *s = p->pp.text;
    for (int line = 0; line < p->pp.line_count; line++) {
        char *eol = strchr(s, '\n');
        if (!eol)
            break;
        *eol = '\0';
        for (char *q = s; *q;) {
            while (isspace((unsigned char)*q))
                *q++ = '\0';
            if (!*q)
                break;
            if (p->ntok == cap) {
                cap = cap ? 2 * cap : 1024;
                tok *t = realloc(p->toks, (size_t)cap * sizeof *t);
                if (!t)
                    return -1;
                p->toks = t;
            }
            p->toks[p->ntok].s = q;
            p->toks[p->ntok].line = line;
            p->ntok++;
            while (*q && !isspace((unsigned char)*q))
                q++;
        }
        s = eol + 1;
    }
    return 0;
}

static int same_line(const parser *p, int a, int b)
{
    return a < p->ntok && b < p->ntok && p->toks[a].line == p->toks[b].line;
}

static void skip_rest_of_line(parser *p, int t)
{
    while (p->pos < p->ntok && same_line(p, p->pos, t))
        p->pos++;
}

/* ---- numbers --------------------------------------------------------------- */

/* strtod that must use the whole text and give a finite value. */
static int parse_finite(const char *s, double *v)
{
    char *end;
    if (!*s || isspace((unsigned char)*s))
        return -1;
    *v = strtod(s, &end);
    return *end == '\0' && isfinite(*v) ? 0 : -1;
}

/* Reads the number after the keyword at token kw. On error the bad token is
 * consumed only when it is on the keyword's line (so a forgotten value does
 * not swallow the next keyword). */
static int read_number(parser *p, int kw, double *v)
{
    const char *what = p->toks[kw].s;
    if (p->pos >= p->ntok) {
        error_at(p, loc_of(p, kw), "expected a finite number after %s, found end of file",
                 what);
        return -1;
    }
    if (parse_finite(p->toks[p->pos].s, v) == 0) {
        p->pos++;
        return 0;
    }
    error_at(p, loc_of(p, kw), "expected a finite number after %s, found '%s'", what,
             p->toks[p->pos].s);
    if (same_line(p, p->pos, kw))
        p->pos++;
    return -1;
}

/* Parses "(x, y)" (spaces anywhere, comma required). */
static int parse_pair(const char *s, double *x, double *y)
{
    char *end;
    const char *q = s;
    while (isspace((unsigned char)*q)) q++;
    if (*q++ != '(')
        return -1;
    *x = strtod(q, &end);
    if (end == q || !isfinite(*x))
        return -1;
    for (q = end; isspace((unsigned char)*q); q++)
        ;
    if (*q++ != ',')
        return -1;
    *y = strtod(q, &end);
    if (end == q || !isfinite(*y))
        return -1;
    for (q = end; isspace((unsigned char)*q); q++)
        ;
    if (*q++ != ')')
        return -1;
    while (isspace((unsigned char)*q)) q++;
    return *q ? -1 : 0;
}

/* Joins the tokens of one pair, from the '(' token to the one holding ')',
 * on the same line, into buf. Returns 1 when a ')' was found; *used gets
 * the tokens taken either way (at least 1). At most PAIR_MAX_TOKENS are
 * looked at, and never an end tag: a line of 2000 "(" must cost 2000
 * steps, not 2000 squared. */
static int gather_pair(parser *p, const char *end_tag, char *buf, size_t n, int *used)
{
    int first = p->pos, k = 0;
    buf[0] = '\0';
    while (k < PAIR_MAX_TOKENS && first + k < p->ntok && same_line(p, first, first + k)) {
        const char *s = p->toks[first + k].s;
        if (k > 0 && (strcmp(s, end_tag) == 0 || ends_muscle(s)))
            break;
        size_t len = strlen(buf);
        snprintf(buf + len, n - len, "%s%s", k ? " " : "", s);
        k++;
        if (strchr(s, ')')) {
            *used = k;
            return 1;
        }
    }
    *used = k > 0 ? k : 1;
    return 0;
}

static int push_point(int *n, int *cap, double **x, double **y, double xv, double yv)
{
    if (*n == *cap) {
        int c = *cap ? 2 * *cap : 16;
        double *nx = realloc(*x, (size_t)c * sizeof *nx);
        if (!nx)
            return -1;
        *x = nx;
        double *ny = realloc(*y, (size_t)c * sizeof *ny);
        if (!ny)
            return -1;
        *y = ny;
        *cap = c;
    }
    (*x)[*n] = xv;
    (*y)[*n] = yv;
    (*n)++;
    return 0;
}

/* Reads "(x, y)" pairs up to end_tag. begin is the token that opened the
 * block (for messages). Returns 0; -1 after a recoverable error (the block
 * was read to its end, or ended at endmuscle/beginmuscle, not consumed);
 * -2 when the file ends first. x must be non-decreasing; equal x values
 * are kept (the rules checker judges them). */
static int read_pairs(parser *p, int begin, const char *end_tag, int *n, double **x,
                      double **y)
{
    const char *what = p->toks[begin].s;
    int cap = 0, bad = 0, rc = 0;
    char buf[PAIR_MAX_CHARS];
    *n = 0;
    for (;;) {
        if (p->pos >= p->ntok) {
            error_at(p, loc_of(p, p->pos), "expected %s before end of file (%s at line %d)",
                     end_tag, what, loc_of(p, begin).line);
            return -2;
        }
        const char *s = p->toks[p->pos].s;
        if (strcmp(s, end_tag) == 0) {
            p->pos++;
            return rc;
        }
        if (ends_muscle(s)) {
            error_at(p, loc_of(p, p->pos), "expected %s before %s (%s at line %d)", end_tag,
                     s, what, loc_of(p, begin).line);
            return -1;
        }
        /* gcv functions may carry a cutoff frequency: not a point */
        if (strcmp(s, "cutoff_frequency") == 0) {
            double dummy;
            int kw = p->pos++;
            if (read_number(p, kw, &dummy))
                rc = -1;
            continue;
        }
        int k = 1;
        int whole = s[0] == '(' && gather_pair(p, end_tag, buf, sizeof buf, &k);
        double xv, yv;
        if (!whole || parse_pair(buf, &xv, &yv) != 0) {
            if (!bad++)     /* one message per block: the rest is usually the same mistake */
                error_at(p, loc_of(p, p->pos), "expected a number pair (x, y) in %s, "
                         "found '%s'", what, s[0] == '(' ? buf : s);
            p->pos += k;
            rc = -1;
            continue;
        }
        if (*n > 0 && xv < (*x)[*n - 1] && !bad++) {
            error_at(p, loc_of(p, p->pos), "x values must not decrease in %s: %.17g comes "
                     "after %.17g", what, xv, (*x)[*n - 1]);
            rc = -1;
        }
        if (budget_points(p, 1, loc_of(p, p->pos)))
            return -2;
        if (push_point(n, &cap, x, y, xv, yv)) {
            error_at(p, loc_of(p, p->pos), "out of memory");
            return -2;
        }
        p->pos += k;
    }
}

/* Skips a block up to end_tag, counting tokens equal to count_word (the
 * "segment" of each attachment point) when count is not NULL. Same return
 * values as read_pairs. */
static int skip_block(parser *p, int begin, const char *end_tag, const char *count_word,
                      int *count)
{
    for (;;) {
        if (p->pos >= p->ntok) {
            error_at(p, loc_of(p, p->pos), "expected %s before end of file (%s at line %d)",
                     end_tag, p->toks[begin].s, loc_of(p, begin).line);
            return -2;
        }
        const char *s = p->toks[p->pos].s;
        if (strcmp(s, end_tag) == 0) {
            p->pos++;
            return 0;
        }
        if (ends_muscle(s)) {
            error_at(p, loc_of(p, p->pos), "expected %s before %s (%s at line %d)", end_tag,
                     s, p->toks[begin].s, loc_of(p, begin).line);
            return -1;
        }
        if (count && strcmp(s, count_word) == 0)
            (*count)++;
        p->pos++;
    }
}

/* "f3" -> 3; -1 if s is not f followed by digits only. */
static int function_number(const char *s, size_t n)
{
    if (n < 2 || n > 10 || s[0] != 'f')
        return -1;
    long v = 0;
    for (size_t i = 1; i < n; i++) {
        if (!isdigit((unsigned char)s[i]))
            return -1;
        v = 10 * v + (s[i] - '0');
    }
    return (int)v;
}

/* ---- tables ------------------------------------------------------------------ */

typedef struct {
    const char *keyword;
    size_t offset;              /* of the tow_msl_number in tow_msl_muscle */
} number_field;

static const number_field number_fields[] = {
    { "max_force", offsetof(tow_msl_muscle, max_force) },
    { "optimal_fiber_length", offsetof(tow_msl_muscle, optimal_fiber_length) },
    { "tendon_slack_length", offsetof(tow_msl_muscle, tendon_slack_length) },
    { "pennation_angle", offsetof(tow_msl_muscle, pennation_angle) },
    { "max_contraction_velocity", offsetof(tow_msl_muscle, max_contraction_velocity) },
    { "muscle_model", offsetof(tow_msl_muscle, muscle_model) },
    /* dynamic parameters with a meaning: accepted even when not declared */
    { "timescale", offsetof(tow_msl_muscle, timescale) },
    { "activation_timeconstant", offsetof(tow_msl_muscle, activation_timeconstant) },
    { "deactivation_timeconstant", offsetof(tow_msl_muscle, deactivation_timeconstant) },
    { "damping", offsetof(tow_msl_muscle, damping) },
    { "activation1", offsetof(tow_msl_muscle, activation1) },
    { "activation2", offsetof(tow_msl_muscle, activation2) },
};
#define NUMBER_FIELDS ((int)(sizeof number_fields / sizeof number_fields[0]))

typedef struct {
    const char *begin, *end;    /* inline block tags */
    const char *by_name;        /* function-style keyword */
    size_t offset;              /* of the tow_msl_curve in tow_msl_muscle */
} curve_field;

static const curve_field curve_fields[] = {
    { "begintendonforcelengthcurve", "endtendonforcelengthcurve", "tendon_force_length_curve",
      offsetof(tow_msl_muscle, tendon_force_length) },
    { "beginactiveforcelengthcurve", "endactiveforcelengthcurve", "active_force_length_curve",
      offsetof(tow_msl_muscle, active_force_length) },
    { "beginpassiveforcelengthcurve", "endpassiveforcelengthcurve",
      "passive_force_length_curve", offsetof(tow_msl_muscle, passive_force_length) },
    { "beginforcevelocitycurve", "endforcevelocitycurve", "force_velocity_curve",
      offsetof(tow_msl_muscle, force_velocity) },
};
#define CURVE_FIELDS ((int)(sizeof curve_fields / sizeof curve_fields[0]))

/* Every curve of a muscle, for resolution, inheritance and freeing. */
static const size_t all_curves[] = {
    offsetof(tow_msl_muscle, tendon_force_length),
    offsetof(tow_msl_muscle, active_force_length),
    offsetof(tow_msl_muscle, passive_force_length),
    offsetof(tow_msl_muscle, force_velocity),
    offsetof(tow_msl_muscle, excitation),
};
#define ALL_CURVES ((int)(sizeof all_curves / sizeof all_curves[0]))

typedef struct {
    const char *begin, *end;
    tow_fn_kind kind;
    int gcv;
} function_block;

static const function_block function_blocks[] = {
    { "beginnaturalcubicspline", "endnaturalcubicspline", TOW_FN_NATURAL_CUBIC, 0 },
    { "beginfunction", "endfunction", TOW_FN_NATURAL_CUBIC, 0 },   /* old style: SIMM's natural cubic */
    { "beginstepfunction", "endstepfunction", TOW_FN_STEP, 0 },
    { "beginlinearfunction", "endlinearfunction", TOW_FN_LINEAR, 0 },
    { "begingcvspline", "endgcvspline", TOW_FN_NATURAL_CUBIC, 1 },
};
#define FUNCTION_BLOCKS ((int)(sizeof function_blocks / sizeof function_blocks[0]))

/* Keywords that only change SIMM's drawing: their one value is skipped. */
static const char *const display_keywords[] = {
    "min_thickness", "max_thickness", "activation", "visible",
    "min_material", "max_material", "output",
};
#define DISPLAY_KEYWORDS ((int)(sizeof display_keywords / sizeof display_keywords[0]))

#define FIELD(m, type, off) ((type *)((char *)(m) + (off)))

/* ---- muscle contents -------------------------------------------------------- */

static void set_number(parser *p, tow_msl_muscle *m, tow_msl_number *num, int kw,
                       double v)
{
    tow_srcloc here = loc_of(p, kw);
    if (num->given) {
        char buf[300];
        warn_at(p, here, "%s given twice in muscle '%s' (also at %s); this value is used",
                p->toks[kw].s, m->name, describe_line(&num->where, &here, buf, sizeof buf));
    }
    num->given = 1;
    num->inherited = 0;
    num->value = v;
    num->where = here;
}

static void clear_curve(tow_msl_curve *c)
{
    free(c->x);
    free(c->y);
    free(c->function_name);
    memset(c, 0, sizeof *c);
}

/* A curve set a second time replaces the first, with a warning. */
static void start_curve(parser *p, tow_msl_muscle *m, tow_msl_curve *c, int kw,
                        const char *what)
{
    tow_srcloc here = loc_of(p, kw);
    if (c->given) {
        char buf[300];
        warn_at(p, here, "%s given twice in muscle '%s' (also at %s); this one is used",
                what, m->name, describe_line(&c->where, &here, buf, sizeof buf));
    }
    clear_curve(c);
    c->given = 1;
    c->kind = TOW_FN_NATURAL_CUBIC;
    c->where = here;
}

static int read_inline_curve(parser *p, tow_msl_muscle *m, tow_msl_curve *c, int kw,
                             const char *end_tag, const char *what)
{
    start_curve(p, m, c, kw, what);
    return read_pairs(p, kw, end_tag, &c->n, &c->x, &c->y);
}

/* `active_force_length_curve f3`: remembered by name, resolved at the end. */
static int read_curve_reference(parser *p, tow_msl_muscle *m, tow_msl_curve *c, int kw)
{
    const char *s = p->pos < p->ntok && same_line(p, p->pos, kw) ? p->toks[p->pos].s : NULL;
    if (!s || function_number(s, strlen(s)) < 0) {
        error_at(p, loc_of(p, kw), "expected a function name like f3 after %s, found '%s'",
                 p->toks[kw].s, s ? s : "end of line");
        skip_rest_of_line(p, kw);
        return -1;
    }
    start_curve(p, m, c, kw, p->toks[kw].s);
    p->pos++;
    if (!(c->function_name = strdup(s))) {
        error_at(p, loc_of(p, kw), "out of memory");
        return -2;
    }
    return 0;
}

static int set_abscissa(parser *p, tow_msl_muscle *m, const char *name, size_t n, int kw)
{
    int control = tow_text_has_control(name, n);
    if (n == 0 || n > TOW_MSL_MAX_NAME_CHARS || control) {
        error_at(p, loc_of(p, kw), "expected the excitation's abscissa (time or a "
                 "coordinate name of at most %d characters, no control characters)",
                 TOW_MSL_MAX_NAME_CHARS);
        return -1;
    }
    free(m->excitation_abscissa);
    if (!(m->excitation_abscissa = malloc(n + 1))) {
        error_at(p, loc_of(p, kw), "out of memory");
        return -2;
    }
    memcpy(m->excitation_abscissa, name, n);
    m->excitation_abscissa[n] = '\0';
    return 0;
}

/* beginexcitation ABSCISSA (x, y) ... endexcitation */
static int read_inline_excitation(parser *p, tow_msl_muscle *m, int kw)
{
    const char *s = p->pos < p->ntok ? p->toks[p->pos].s : NULL;
    if (!s || s[0] == '(' || ends_muscle(s) || strcmp(s, "endexcitation") == 0) {
        error_at(p, loc_of(p, kw), "expected the abscissa (e.g. time) after beginexcitation, "
                 "found '%s'", s ? s : "end of file");
        if (!s)
            return -2;
    } else {
        int rc = set_abscissa(p, m, s, strlen(s), kw);
        if (rc == -2)
            return rc;
        p->pos++;
    }
    start_curve(p, m, &m->excitation, kw, "excitation");
    return read_pairs(p, kw, "endexcitation", &m->excitation.n, &m->excitation.x,
                      &m->excitation.y);
}

/* `excitation f7(time)`: SIMM reads the rest of the line, so spaces are
 * allowed anywhere: `excitation f7( time )`, `excitation f7 (time)`. */
static int read_excitation_reference(parser *p, tow_msl_muscle *m, int kw)
{
    char buf[2 * TOW_MSL_MAX_NAME_CHARS + 16];
    size_t used = 0;
    int overflow = 0;
    while (p->pos < p->ntok && same_line(p, p->pos, kw)) {
        const char *s = p->toks[p->pos++].s;
        size_t n = strlen(s);
        if (used + n >= sizeof buf)
            overflow = 1;
        else {
            memcpy(buf + used, s, n);
            used += n;
        }
    }
    buf[used] = '\0';
    const char *open = strchr(buf, '(');
    size_t len = strlen(buf);
    int num = open ? function_number(buf, (size_t)(open - buf)) : -1;
    if (overflow || num < 0 || len < 4 || buf[len - 1] != ')' ||
        strchr(open + 1, '(') || strchr(open + 1, ')') != buf + len - 1) {
        error_at(p, loc_of(p, kw), "expected excitation fN(abscissa), e.g. excitation "
                 "f7(time), found '%s'", overflow ? "(too long)" : buf);
        return -1;
    }
    int rc = set_abscissa(p, m, open + 1, (size_t)(buf + len - 1 - open - 1), kw);
    if (rc)
        return rc;
    start_curve(p, m, &m->excitation, kw, "excitation");
    if (!(m->excitation.function_name = malloc((size_t)(open - buf) + 1))) {
        error_at(p, loc_of(p, kw), "out of memory");
        return -2;
    }
    memcpy(m->excitation.function_name, buf, (size_t)(open - buf));
    m->excitation.function_name[open - buf] = '\0';
    return 0;
}

/* The excitation_format words, the first of each format the one written. */
static const struct { const char *name; tow_exc_format format; } format_words[] = {
    { "spline_fit", TOW_EXC_FORMAT_SPLINE_FIT },
    { "natural_cubic", TOW_EXC_FORMAT_SPLINE_FIT },
    { "step_function", TOW_EXC_FORMAT_STEP },
    { "linear", TOW_EXC_FORMAT_LINEAR },
    { "gcv_spline", TOW_EXC_FORMAT_GCV },
};

int tow_msl_format_parse(const char *word, tow_exc_format *out)
{
    for (size_t i = 0; i < sizeof format_words / sizeof format_words[0]; i++)
        if (strcmp(word, format_words[i].name) == 0) {
            *out = format_words[i].format;
            return 0;
        }
    return -1;
}

const char *tow_msl_format_keyword(tow_exc_format f)
{
    for (size_t i = 0; i < sizeof format_words / sizeof format_words[0]; i++)
        if (format_words[i].format == f)
            return format_words[i].name;
    return NULL;
}

static int read_excitation_format(parser *p, tow_msl_muscle *m, int kw)
{
    const char *s = p->pos < p->ntok && same_line(p, p->pos, kw) ? p->toks[p->pos].s : "";
    tow_exc_format f;
    if (tow_msl_format_parse(s, &f) == 0) {
        p->pos++;
        m->excitation_format = f;
        m->excitation_format_where = loc_of(p, kw);
        return 0;
    }
    error_at(p, loc_of(p, kw), "expected " TOW_MSL_FORMAT_WORDS " after excitation_format, "
             "found '%s'", *s ? s : "end of line");
    skip_rest_of_line(p, kw);
    return -1;
}

static int is_declared(const parser *p, const char *s)
{
    for (int i = 0; i < p->f->dynamic_param_count; i++)
        if (strcmp(p->f->dynamic_params[i], s) == 0)
            return 1;
    return 0;
}

/* A declared dynamic parameter with no field of its own (e.g. `mass`). */
static int read_extra_param(parser *p, tow_msl_muscle *m, int kw)
{
    double v;
    if (read_number(p, kw, &v))
        return -1;
    const char *name = p->toks[kw].s;
    for (int i = 0; i < m->extra_param_count; i++)
        if (strcmp(m->extra_params[i].name, name) == 0) {
            set_number(p, m, &m->extra_params[i].number, kw, v);
            return 0;
        }
    tow_msl_param *e = realloc(m->extra_params,
                               (size_t)(m->extra_param_count + 1) * sizeof *e);
    if (!e) {
        error_at(p, loc_of(p, kw), "out of memory");
        return -2;
    }
    m->extra_params = e;
    tow_msl_param *x = &e[m->extra_param_count];
    memset(x, 0, sizeof *x);
    if (!(x->name = strdup(name))) {
        error_at(p, loc_of(p, kw), "out of memory");
        return -2;
    }
    m->extra_param_count++;
    set_number(p, m, &x->number, kw, v);
    return 0;
}

/* The known keyword nearest to s inside a muscle (a slip of the keyboard),
 * or NULL: every keyword read_muscle_keyword knows and the declared
 * dynamic parameters. */
static const char *nearest_muscle_keyword(const parser *p, const char *s)
{
    static const char *const others[] = {
        "beginexcitation", "endexcitation", "excitation", "excitation_format", "beginpoints",
        "begingroups", "wrapobject", "endmuscle",
    };
    tow_suggestion sg;
    tow_suggest_init(&sg, s);
    for (int i = 0; i < NUMBER_FIELDS; i++)
        tow_suggest_consider(&sg, number_fields[i].keyword);
    for (int i = 0; i < CURVE_FIELDS; i++) {
        tow_suggest_consider(&sg, curve_fields[i].begin);
        tow_suggest_consider(&sg, curve_fields[i].by_name);
    }
    for (size_t i = 0; i < sizeof others / sizeof others[0]; i++)
        tow_suggest_consider(&sg, others[i]);
    for (int i = 0; i < DISPLAY_KEYWORDS; i++)
        tow_suggest_consider(&sg, display_keywords[i]);
    for (int i = 0; i < p->f->dynamic_param_count; i++)
        tow_suggest_consider(&sg, p->f->dynamic_params[i]);
    return sg.best;
}

/* What an unknown word at the start of a line is, in words a student acts
 * on: a C++ comment, or a slip of a known keyword. "" when neither. */
static void unknown_hint(const char *s, const char *meant, char *buf, size_t n)
{
    if (!strncmp(s, "//", 2))
        snprintf(buf, n, " (SIMM comments are /* ... */, as in C; '//' is not a comment)");
    else if (meant)
        snprintf(buf, n, " (did you mean %s?)", meant);
    else
        buf[0] = '\0';
}

/* Remember a misspelling of meant at token kw in muscle (for the checker). */
static int add_misspelling(parser *p, int kw, const char *muscle, const char *meant)
{
    tow_msl_file *f = p->f;
    tow_msl_misspelling *ms = realloc(f->misspellings,
                                      (size_t)(f->misspelling_count + 1) * sizeof *ms);
    if (!ms) {
        error_at(p, loc_of(p, kw), "out of memory");
        return -2;
    }
    f->misspellings = ms;
    tow_msl_misspelling *x = &ms[f->misspelling_count];
    x->keyword = strdup(p->toks[kw].s);
    x->meant = strdup(meant);
    x->muscle = strdup(muscle ? muscle : "");
    x->where = loc_of(p, kw);
    if (!x->keyword || !x->meant || !x->muscle) {
        free(x->keyword);
        free(x->meant);
        free(x->muscle);
        error_at(p, loc_of(p, kw), "out of memory");
        return -2;
    }
    f->misspelling_count++;
    return 0;
}

/* An unknown keyword in muscle m: the warning, with what it probably is.
 * 0, or -2 when memory ran out. */
static int unknown_keyword(parser *p, int kw, const tow_msl_muscle *m)
{
    const char *s = p->toks[kw].s;
    /* Past the warnings shown nothing more is said, so nothing is guessed:
     * a file of a million unknown words costs no million searches. */
    const char *meant = strncmp(s, "//", 2) && p->warnings < PARSE_MAX_WARNINGS
                        ? nearest_muscle_keyword(p, s) : NULL;
    char hint[200];
    unknown_hint(s, meant, hint, sizeof hint);
    warn_at(p, loc_of(p, kw), "unknown keyword '%s' in muscle '%s'%s: the rest of the line "
            "is skipped", s, m->name, hint);
    if (meant && p->f->misspelling_count < PARSE_MAX_WARNINGS)
        return add_misspelling(p, kw, m->name, meant);
    return 0;
}

/* One keyword inside a muscle (token kw, already consumed). Returns 0, -1
 * (error reported, reading goes on) or -2 (cannot go on). */
static int read_muscle_keyword(parser *p, tow_msl_muscle *m, int kw)
{
    const char *s = p->toks[kw].s;
    for (int i = 0; i < NUMBER_FIELDS; i++) {
        if (strcmp(s, number_fields[i].keyword) == 0) {
            double v;
            if (read_number(p, kw, &v))
                return -1;
            /* later stages convert it to int: out of int's range that is undefined */
            if (number_fields[i].offset == offsetof(tow_msl_muscle, muscle_model) &&
                (v != floor(v) || fabs(v) > 1e6)) {
                error_at(p, loc_of(p, kw), "expected a model number after muscle_model "
                         "(a whole number such as 7), found '%s'", p->toks[p->pos - 1].s);
                return -1;
            }
            set_number(p, m, FIELD(m, tow_msl_number, number_fields[i].offset), kw, v);
            return 0;
        }
    }
    for (int i = 0; i < CURVE_FIELDS; i++) {
        const curve_field *cf = &curve_fields[i];
        tow_msl_curve *c = FIELD(m, tow_msl_curve, cf->offset);
        int inline_block = strcmp(s, cf->begin) == 0;
        if (!inline_block && strcmp(s, cf->by_name) != 0)
            continue;
        if (cf->offset == offsetof(tow_msl_muscle, force_velocity))
            warn_at(p, loc_of(p, kw), FV_WARNING);
        return inline_block ? read_inline_curve(p, m, c, kw, cf->end, cf->begin)
                            : read_curve_reference(p, m, c, kw);
    }
    if (strcmp(s, "beginexcitation") == 0)
        return read_inline_excitation(p, m, kw);
    if (strcmp(s, "excitation") == 0)
        return read_excitation_reference(p, m, kw);
    if (strcmp(s, "excitation_format") == 0)
        return read_excitation_format(p, m, kw);
    if (strcmp(s, "beginpoints") == 0)
        return skip_block(p, kw, "endpoints", "segment", &m->point_count);
    if (strcmp(s, "begingroups") == 0)
        return skip_block(p, kw, "endgroups", NULL, NULL);
    if (strcmp(s, "wrapobject") == 0) {
        skip_rest_of_line(p, kw);   /* name [method] [range a b]: paths are not simulated */
        return 0;
    }
    for (int i = 0; i < DISPLAY_KEYWORDS; i++) {
        if (strcmp(s, display_keywords[i]) == 0) {
            if (p->pos < p->ntok && same_line(p, p->pos, kw))
                p->pos++;
            return 0;
        }
    }
    if (is_declared(p, s))
        return read_extra_param(p, m, kw);
    if (unknown_keyword(p, kw, m) == -2)
        return -2;
    skip_rest_of_line(p, kw);
    return 0;
}

/* Reads a muscle body, after its name, up to endmuscle. */
static int read_muscle(parser *p, tow_msl_muscle *m)
{
    int rc = 0;
    for (;;) {
        if (p->pos >= p->ntok) {
            error_at(p, loc_of(p, p->pos), "expected endmuscle before end of file (muscle "
                     "'%s' began at line %d)", m->name, m->where.line);
            return -2;
        }
        int kw = p->pos;
        const char *s = p->toks[kw].s;
        if (strcmp(s, "endmuscle") == 0) {
            p->pos++;
            m->end = loc_of(p, kw);
            return rc;
        }
        if (strcmp(s, "beginmuscle") == 0) {
            error_at(p, loc_of(p, kw), "expected endmuscle before beginmuscle (muscle '%s' "
                     "began at line %d)", m->name, m->where.line);
            return -1;
        }
        p->pos++;
        int r = read_muscle_keyword(p, m, kw);
        if (r == -2 || too_many_errors(p))
            return -2;
        if (r)
            rc = -1;
    }
}

/* ---- top level ------------------------------------------------------------------ */

static int read_dynamic_parameters(parser *p, int kw)
{
    tow_msl_file *f = p->f;
    if (f->has_default || f->muscle_count > 0)
        error_at(p, loc_of(p, kw), "begindynamicparameters must come before "
                 "defaultmuscle and every other muscle");
    for (;;) {
        if (p->pos >= p->ntok) {
            error_at(p, loc_of(p, p->pos), "expected enddynamicparameters before end of "
                     "file (begindynamicparameters at line %d)", loc_of(p, kw).line);
            return -2;
        }
        const char *s = p->toks[p->pos].s;
        if (strcmp(s, "enddynamicparameters") == 0) {
            p->pos++;
            return 0;
        }
        if (strlen(s) > TOW_MSL_MAX_NAME_CHARS) {
            error_at(p, loc_of(p, p->pos), "dynamic parameter name longer than %d "
                     "characters", TOW_MSL_MAX_NAME_CHARS);
        } else if (f->dynamic_param_count >= PARSE_MAX_PARAMS && !is_declared(p, s)) {
            error_at(p, loc_of(p, p->pos), "more than %d dynamic parameters declared: "
                     "declare only the ones the muscles use", PARSE_MAX_PARAMS);
            return -2;
        } else if (!is_declared(p, s)) {
            char **d = realloc(f->dynamic_params,
                               (size_t)(f->dynamic_param_count + 1) * sizeof *d);
            if (!d || !(d[f->dynamic_param_count] = strdup(s))) {
                if (d)
                    f->dynamic_params = d;
                error_at(p, loc_of(p, p->pos), "out of memory");
                return -2;
            }
            f->dynamic_params = d;
            f->dynamic_param_count++;
        }
        p->pos++;
    }
}

static void free_muscle(tow_msl_muscle *m)
{
    free(m->name);
    for (int i = 0; i < m->extra_param_count; i++)
        free(m->extra_params[i].name);
    free(m->extra_params);
    for (int i = 0; i < ALL_CURVES; i++)
        clear_curve(FIELD(m, tow_msl_curve, all_curves[i]));
    free(m->excitation_abscissa);
    memset(m, 0, sizeof *m);
}

/* Picks where a muscle read at token kw is stored: the default slot, a new
 * slot in muscles[], or (for a misplaced or repeated defaultmuscle) a
 * scratch muscle that is read for its diagnostics and thrown away. */
static tow_msl_muscle *muscle_slot(parser *p, const char *name, int kw,
                                   tow_msl_muscle *scratch)
{
    tow_msl_file *f = p->f;
    tow_srcloc here = loc_of(p, kw);
    char buf[300];
    if (strcmp(name, "defaultmuscle") == 0) {
        if (f->has_default) {
            warn_at(p, here, "defaultmuscle defined again (first at %s); this definition "
                    "is ignored", describe_line(&f->defaultmuscle.where, &here, buf,
                                                sizeof buf));
            return scratch;
        }
        if (f->muscle_count > 0) {
            error_at(p, here, "defaultmuscle must come before every other muscle");
            return scratch;
        }
        f->has_default = 1;
        return &f->defaultmuscle;
    }
    for (int i = 0; i < f->muscle_count; i++)
        if (strcmp(f->muscles[i].name, name) == 0) {
            warn_at(p, here, "two muscles are named '%s' (the other at %s)", name,
                    describe_line(&f->muscles[i].where, &here, buf, sizeof buf));
            break;
        }
    if (f->muscle_count == p->muscle_cap) {
        int cap = p->muscle_cap ? 2 * p->muscle_cap : 4;
        tow_msl_muscle *ms = realloc(f->muscles, (size_t)cap * sizeof *ms);
        if (!ms)
            return NULL;
        f->muscles = ms;
        p->muscle_cap = cap;
    }
    tow_msl_muscle *m = &f->muscles[f->muscle_count++];
    memset(m, 0, sizeof *m);
    return m;
}

static int read_beginmuscle(parser *p, int kw)
{
    const char *name = p->pos < p->ntok ? p->toks[p->pos].s : NULL;
    if (!name || ends_muscle(name)) {
        error_at(p, loc_of(p, kw), "expected a muscle name after beginmuscle");
        return name ? -1 : -2;
    }
    tow_msl_muscle scratch;
    memset(&scratch, 0, sizeof scratch);
    char bad[160] = "";
    if (strlen(name) > TOW_MSL_MAX_NAME_CHARS)
        snprintf(bad, sizeof bad, "muscle name longer than %d characters "
                 "(TOW_MSL_MAX_NAME_CHARS): use a shorter name", TOW_MSL_MAX_NAME_CHARS);
    else if (tow_text_has_control(name, strlen(name)))  /* names reach terminals and pages:
                                                            no escapes, no bidi reordering */
        snprintf(bad, sizeof bad, "muscle name contains a control character: use letters, "
                 "digits and _");
    p->pos++;
    if (*bad) {
        /* Read the body anyway, for its own messages, and throw it away:
         * left unread, every keyword in it would be "outside any muscle". */
        error_at(p, loc_of(p, kw), "%s", bad);
        if (!(scratch.name = strdup("(bad name)"))) {
            error_at(p, loc_of(p, kw), "out of memory");
            return -2;
        }
        scratch.where = loc_of(p, kw);
        int rc = read_muscle(p, &scratch);
        free_muscle(&scratch);
        return rc == -2 ? -2 : -1;
    }
    if (p->f->muscle_count >= PARSE_MAX_MUSCLES && strcmp(name, "defaultmuscle") != 0) {
        error_at(p, loc_of(p, kw), "more than %d muscles in one file: a tournament entry "
                 "has one; split the model", PARSE_MAX_MUSCLES);
        return -2;
    }
    tow_msl_muscle *m = muscle_slot(p, name, kw, &scratch);
    if (!m || !(m->name = strdup(name))) {
        error_at(p, loc_of(p, kw), "out of memory");
        return -2;
    }
    m->where = loc_of(p, kw);
    int rc = read_muscle(p, m);
    if (m == &scratch)
        free_muscle(&scratch);
    return rc;
}

static int read_function_block(parser *p, int kw, const function_block *fb)
{
    const char *name = p->pos < p->ntok && same_line(p, p->pos, kw) ? p->toks[p->pos].s : "";
    int number = function_number(name, strlen(name));
    if (number < 0) {
        error_at(p, loc_of(p, kw), "expected a function name like f3 after %s, found '%s'",
                 fb->begin, *name ? name : "end of line");
        /* read the points anyway, to find the block's end */
    } else {
        p->pos++;
    }
    fn_def d;
    memset(&d, 0, sizeof d);
    d.number = number;
    d.kind = fb->kind;
    d.gcv = fb->gcv;
    d.where = loc_of(p, kw);
    int rc = read_pairs(p, kw, fb->end, &d.n, &d.x, &d.y);
    for (int i = 0; number >= 0 && i < p->nfn; i++) {
        if (p->fns[i].number == number) {
            error_at(p, d.where, "function f%d defined twice (also at line %d)", number,
                     p->fns[i].where.line);
            number = -1;
        }
    }
    if (number >= 0 && p->nfn >= PARSE_MAX_FUNCTIONS) {
        error_at(p, d.where, "more than %d functions in one file: define only the ones the "
                 "muscles use", PARSE_MAX_FUNCTIONS);
        rc = -2;
    }
    if (number < 0 || rc == -2) {
        free(d.x);
        free(d.y);
        return rc ? rc : -1;
    }
    fn_def *fns = realloc(p->fns, (size_t)(p->nfn + 1) * sizeof *fns);
    if (!fns) {
        free(d.x);
        free(d.y);
        error_at(p, d.where, "out of memory");
        return -2;
    }
    p->fns = fns;
    p->fns[p->nfn++] = d;
    return rc;
}

/* Skips a top-level block the engine has no use for (ligaments). */
static int skip_top_block(parser *p, int kw, const char *end_tag)
{
    warn_at(p, loc_of(p, kw), "%s ... %s is not used by this engine and is skipped",
            p->toks[kw].s, end_tag);
    while (p->pos < p->ntok && strcmp(p->toks[p->pos].s, end_tag) != 0)
        p->pos++;
    if (p->pos >= p->ntok) {
        error_at(p, loc_of(p, p->pos), "expected %s before end of file (%s at line %d)",
                 end_tag, p->toks[kw].s, loc_of(p, kw).line);
        return -2;
    }
    p->pos++;
    return 0;
}

static int read_top_level(parser *p)
{
    while (p->pos < p->ntok) {
        int kw = p->pos++;
        const char *s = p->toks[kw].s;
        int rc = 0, handled = 1;
        if (strcmp(s, "beginmuscle") == 0)
            rc = read_beginmuscle(p, kw);
        else if (strcmp(s, "begindynamicparameters") == 0)
            rc = read_dynamic_parameters(p, kw);
        else if (strcmp(s, "beginmusclesurface") == 0)
            rc = skip_top_block(p, kw, "endmusclesurface");
        else if (strcmp(s, "beginligament") == 0)
            rc = skip_top_block(p, kw, "endligament");
        else
            handled = 0;
        for (int i = 0; !handled && i < FUNCTION_BLOCKS; i++)
            if (strcmp(s, function_blocks[i].begin) == 0) {
                rc = read_function_block(p, kw, &function_blocks[i]);
                handled = 1;
            }
        if (!handled) {
            static const char *const top[] = {
                "beginmuscle", "begindynamicparameters", "beginmusclesurface",
                "beginligament",
            };
            tow_suggestion sg;
            tow_suggest_init(&sg, p->warnings < PARSE_MAX_WARNINGS ? s : NULL);
            for (size_t i = 0; sg.word && i < sizeof top / sizeof top[0]; i++)
                tow_suggest_consider(&sg, top[i]);
            for (int i = 0; sg.word && i < FUNCTION_BLOCKS; i++)
                tow_suggest_consider(&sg, function_blocks[i].begin);
            char hint[200];
            unknown_hint(s, strncmp(s, "//", 2) ? sg.best : NULL, hint, sizeof hint);
            warn_at(p, loc_of(p, kw), "unknown keyword '%s' outside any muscle%s: the rest "
                    "of the line is skipped", s, hint);
            skip_rest_of_line(p, kw);
        }
        if (rc == -2 || too_many_errors(p))
            return -2;
    }
    return 0;
}

/* ---- after reading: functions, inheritance, excitation kinds ------------------ */

static int copy_points(tow_msl_curve *c, int n, const double *x, const double *y)
{
    c->n = 0;
    c->x = malloc((size_t)(n > 0 ? n : 1) * sizeof *c->x);
    c->y = malloc((size_t)(n > 0 ? n : 1) * sizeof *c->y);
    if (!c->x || !c->y)
        return -1;
    if (n > 0) {
        memcpy(c->x, x, (size_t)n * sizeof *x);
        memcpy(c->y, y, (size_t)n * sizeof *y);
    }
    c->n = n;
    return 0;
}

static const fn_def *find_function(const parser *p, int number)
{
    for (int i = 0; i < p->nfn; i++)
        if (p->fns[i].number == number)
            return &p->fns[i];
    return NULL;
}

static void resolve_muscle(parser *p, tow_msl_muscle *m)
{
    for (int i = 0; i < ALL_CURVES; i++) {
        tow_msl_curve *c = FIELD(m, tow_msl_curve, all_curves[i]);
        if (!c->given || !c->function_name || c->x)
            continue;
        const char *fname = c->function_name;
        const fn_def *d = find_function(p, function_number(fname, strlen(fname)));
        if (!d) {
            error_at(p, c->where, "function %s is not defined in this file (expected "
                     "beginnaturalcubicspline %s ... endnaturalcubicspline, or a step, "
                     "linear or gcv function of that name)", fname, fname);
            continue;
        }
        if (budget_points(p, d->n, c->where))
            return;
        if (copy_points(c, d->n, d->x, d->y)) {
            error_at(p, c->where, "out of memory");
            continue;
        }
        c->kind = d->kind;
        c->gcv = d->gcv;
    }
}

static void inherit_number(tow_msl_number *dst, const tow_msl_number *src)
{
    if (dst->given || !src->given)
        return;
    *dst = *src;
    dst->inherited = 1;
}

static int inherit_curve(parser *p, tow_msl_curve *dst, const tow_msl_curve *src,
                         tow_srcloc muscle)
{
    if (dst->given || !src->given)
        return 0;
    if (budget_points(p, src->n, muscle))
        return -2;
    *dst = *src;
    dst->x = dst->y = NULL;
    dst->function_name = NULL;
    dst->inherited = 1;
    if (src->function_name && !(dst->function_name = strdup(src->function_name)))
        return -1;
    return src->x ? copy_points(dst, src->n, src->x, src->y) : 0;
}

static int inherit_extras(tow_msl_muscle *m, const tow_msl_muscle *d)
{
    for (int i = 0; i < d->extra_param_count; i++) {
        int found = 0;
        for (int j = 0; j < m->extra_param_count; j++)
            found |= strcmp(m->extra_params[j].name, d->extra_params[i].name) == 0;
        if (found)
            continue;
        tow_msl_param *e = realloc(m->extra_params,
                                   (size_t)(m->extra_param_count + 1) * sizeof *e);
        if (!e)
            return -1;
        m->extra_params = e;
        tow_msl_param *x = &e[m->extra_param_count];
        x->number = d->extra_params[i].number;
        x->number.inherited = 1;
        if (!(x->name = strdup(d->extra_params[i].name)))
            return -1;
        m->extra_param_count++;
    }
    return 0;
}

/* Every field a muscle does not set comes from defaultmuscle (a copy).
 * Returns 0, -1 (out of memory) or -2 (point budget spent, reported). */
static int inherit(parser *p, tow_msl_muscle *m, const tow_msl_muscle *d)
{
    for (int i = 0; i < NUMBER_FIELDS; i++)
        inherit_number(FIELD(m, tow_msl_number, number_fields[i].offset),
                       FIELD(d, tow_msl_number, number_fields[i].offset));
    int inherits_excitation = !m->excitation.given && d->excitation.given;
    for (int i = 0; i < ALL_CURVES; i++) {
        int rc = inherit_curve(p, FIELD(m, tow_msl_curve, all_curves[i]),
                               FIELD(d, tow_msl_curve, all_curves[i]), m->where);
        if (rc)
            return rc;
    }
    if (inherits_excitation && d->excitation_abscissa) {
        free(m->excitation_abscissa);
        if (!(m->excitation_abscissa = strdup(d->excitation_abscissa)))
            return -1;
    }
    if (m->excitation_format == TOW_EXC_FORMAT_UNSET) {
        m->excitation_format = d->excitation_format;
        m->excitation_format_where = d->excitation_format_where;
    }
    return inherit_extras(m, d);
}

/* No excitation_format anywhere (muscle or defaultmuscle) means a step
 * function: SIMM's Pipeline sets that default (readmuscles.c,
 * init_default_muscle) before it reads the first muscle. */
static tow_fn_kind kind_of_format(tow_exc_format f)
{
    return f == TOW_EXC_FORMAT_UNSET || f == TOW_EXC_FORMAT_STEP ? TOW_FN_STEP
         : f == TOW_EXC_FORMAT_LINEAR ? TOW_FN_LINEAR : TOW_FN_NATURAL_CUBIC;
}

static tow_exc_format format_of_kind(tow_fn_kind k, int gcv)
{
    return gcv ? TOW_EXC_FORMAT_GCV
         : k == TOW_FN_STEP ? TOW_EXC_FORMAT_STEP
         : k == TOW_FN_LINEAR ? TOW_EXC_FORMAT_LINEAR : TOW_EXC_FORMAT_SPLINE_FIT;
}

/* Inline excitations take excitation_format (unset: a step function, as
 * SIMM's Pipeline). A named function's own block decides; a disagreeing
 * excitation_format is reported and then made to agree, so that later
 * stages can trust either field. */
static void settle_excitation_kind(parser *p, tow_msl_muscle *m)
{
    tow_msl_curve *e = &m->excitation;
    if (!e->given || (e->function_name && !e->x))
        return;     /* nothing, or an unresolved reference (already an error) */
    if (!e->function_name) {
        e->kind = kind_of_format(m->excitation_format);
        e->gcv = m->excitation_format == TOW_EXC_FORMAT_GCV;
        return;
    }
    tow_exc_format wanted = format_of_kind(e->kind, e->gcv);
    if (m->excitation_format != TOW_EXC_FORMAT_UNSET && m->excitation_format != wanted) {
        warn_at(p, m->excitation_format_where, "excitation_format disagrees with the "
                "kind of function %s (line %d) in muscle '%s': the function's kind is used",
                e->function_name, e->where.line, m->name);
        m->excitation_format = wanted;
    }
    if (e->gcv && m->excitation_format == TOW_EXC_FORMAT_UNSET) {
        m->excitation_format = TOW_EXC_FORMAT_GCV;
        m->excitation_format_where = e->where;
    }
}

static void finish(parser *p)
{
    tow_msl_file *f = p->f;
    if (f->has_default)
        resolve_muscle(p, &f->defaultmuscle);
    for (int i = 0; i < f->muscle_count; i++)
        resolve_muscle(p, &f->muscles[i]);
    for (int i = 0; i < f->muscle_count; i++) {
        int rc = f->has_default ? inherit(p, &f->muscles[i], &f->defaultmuscle) : 0;
        if (rc == -1)
            error_at(p, f->muscles[i].where, "out of memory");
        if (rc)
            return;
        settle_excitation_kind(p, &f->muscles[i]);
    }
    if (f->has_default)
        settle_excitation_kind(p, &f->defaultmuscle);
}

/* ---- public ------------------------------------------------------------------ */

int tow_msl_parse(const char *name, const char *text, long length,
                  const char *base_dir, tow_msl_file *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    parser p;
    memset(&p, 0, sizeof p);
    p.f = out;
    p.diag = diag;
    int rc = tow_msl_preprocess(name, text, length, base_dir, &p.pp, diag);
    /* the file list moves to out: every tow_srcloc points into it */
    out->files = p.pp.files;
    out->file_count = p.pp.file_count;
    p.pp.files = NULL;
    p.pp.file_count = 0;
    if (!(out->path = strdup(name ? name : "(text)"))) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory");
        rc = -1;
    }
    if (rc == 0) {
        if (tokenize(&p)) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory");
            rc = -1;
        } else if (read_top_level(&p) == 0) {
            finish(&p);
        }
        if (p.errors)
            rc = -1;
    }
    for (int i = 0; i < p.nfn; i++) {
        free(p.fns[i].x);
        free(p.fns[i].y);
    }
    free(p.fns);
    free(p.toks);
    tow_msl_pp_free(&p.pp);
    return rc;
}

int tow_msl_read(const char *path, tow_msl_file *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    char *text = NULL;
    long length = 0;
    char why[256] = "";
    if (!path) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "no muscle file given");
        return -1;
    }
    if (tow_msl_read_text(path, &text, &length, why, sizeof why)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot read the muscle file: %s", why);
        return -1;
    }
    /* includes resolve relative to the entry's own folder */
    const char *slash = strrchr(path, '/');
    char *dir = slash ? malloc((size_t)(slash - path) + 2) : strdup(".");
    if (!dir) {
        free(text);
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "out of memory");
        return -1;
    }
    if (slash) {
        size_t n = slash == path ? 1 : (size_t)(slash - path);
        memcpy(dir, path, n);
        dir[n] = '\0';
    }
    int rc = tow_msl_parse(path, text, length, dir, out, diag);
    free(text);
    free(dir);
    return rc;
}

void tow_msl_free(tow_msl_file *f)
{
    if (!f)
        return;
    free(f->path);
    for (int i = 0; i < f->file_count; i++)
        free(f->files[i]);
    free(f->files);
    for (int i = 0; i < f->dynamic_param_count; i++)
        free(f->dynamic_params[i]);
    free(f->dynamic_params);
    free_muscle(&f->defaultmuscle);
    for (int i = 0; i < f->muscle_count; i++)
        free_muscle(&f->muscles[i]);
    free(f->muscles);
    for (int i = 0; i < f->misspelling_count; i++) {
        free(f->misspellings[i].keyword);
        free(f->misspellings[i].meant);
        free(f->misspellings[i].muscle);
    }
    free(f->misspellings);
    memset(f, 0, sizeof *f);
}
