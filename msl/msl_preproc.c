/* msl_preproc.c - the C-style preprocessor SIMM runs over a .msl file.
 *
 * SIMM pipes muscle files through cpp before reading them, then evaluates
 * its own `{ expression }` arithmetic. This file does both, line by line:
 *   - slash-star comments (`//` is NOT a comment in SIMM: it stays literal);
 *   - object-like #define / #undef, macro replacement on identifiers in
 *     normal text, with a guard against self-reference (`#define A A`)
 *     and a global expansion budget;
 *   - #if / #ifdef / #ifndef / #elif / #else / #endif, nested, with integer
 *     expressions and defined();
 *   - #include "file" relative to the including file, confined (after
 *     realpath) to the entry's folder tree;
 *   - `{ expr }` floating-point arithmetic, replaced by the value (%.17g).
 * Every output line records the file and line it came from, so the parser
 * can report the real location. The first error stops the run: a file the
 * preprocessor cannot read faithfully is not worth parsing. */
#include "msl_internal.h"
#include "tow_util.h"
#include "tow_msl.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

/* Private bounds (the public ones are in tow_msl.h). Each keeps one hostile
 * entry from costing the tournament more than a fraction of a second or a
 * few hundred MB: without them a file could include itself in a tree,
 * nest parentheses until the stack overflows, or define a million macros. */
#define PP_MAX_EXPANDED_CHARS (16 * TOW_MSL_MAX_LINE_CHARS) /* one line after expansion */
#define PP_MAX_OUTPUT_BYTES   (2 * TOW_MSL_MAX_FILE_BYTES)  /* all output together */
#define PP_MAX_INPUT_BYTES    (4 * TOW_MSL_MAX_FILE_BYTES)  /* the entry and all its includes */
#define PP_MAX_FILES          256                           /* the entry and its includes */
#define PP_MAX_MACROS         10000                         /* distinct #define names */
#define PP_MAX_MACRO_NESTING  256                           /* macro inside macro inside ... */
#define PP_MAX_COND_DEPTH     256                           /* nested #if in one file */
#define PP_MAX_EXPR_DEPTH     100                           /* ( and unary operators in one expression */
#define PP_MAX_WARNINGS       100                           /* then one "further warnings" note */
#define PP_STR_(x) #x
#define PP_STR(x) PP_STR_(x)                                /* a bound in a static message */

/* ---- growable byte buffer with a size cap ---------------------------- */

typedef struct {
    char *data;
    size_t len, cap, max;       /* max: refuse to grow past this many bytes */
} strbuf;

static int sb_putn(strbuf *b, const char *s, size_t n)
{
    if (b->len + n + 1 > b->max)
        return -1;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->len + n + 1)
            cap *= 2;
        char *d = realloc(b->data, cap);
        if (!d)
            return -1;
        b->data = d;
        b->cap = cap;
    }
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
    return 0;
}

static int sb_puts(strbuf *b, const char *s) { return sb_putn(b, s, strlen(s)); }

/* ---- state -------------------------------------------------------------- */

typedef struct {
    char *name;
    char *value;                /* NULL after #undef (the name keeps its hash slot) */
} pp_macro;

typedef struct {
    int parent_active;          /* was the enclosing region active? */
    int active;                 /* is this branch being emitted? */
    int taken;                  /* has some branch of this #if been taken? */
    int seen_else;              /* #else already seen (a later #elif/#else is an error) */
    int line;                   /* the #if line, for "unterminated #if" */
} pp_cond;

typedef struct {
    tow_msl_pp_out *out;
    tow_diag_list *diag;
    strbuf text;                /* the output being built */
    int origin_cap;
    pp_macro *macros;
    int macro_count, macro_cap;
    int *slots;                 /* hash table of indices into macros, -1 empty: a
                                   linear search made a file of many macros quadratic */
    size_t slot_count;          /* a power of two, at least twice macro_count */
    char *root;                 /* realpath of the entry's folder; NULL: includes refused */
    long expansions;            /* macro replacements so far (budget) */
    long input_bytes;           /* bytes read: the entry and its includes (budget) */
    int warnings;               /* warnings added (capped at PP_MAX_WARNINGS) */
    int utf8_warned;            /* 1 once the file's first non-UTF-8 line was reported */
} pp_state;

static char *xstrndup(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

/* Control characters from the file (an escape sequence in a macro name,
 * say) must not reach the user's terminal through a message: each message
 * goes through the one cleaner (util) on its way into the list. */
static void add_clean(tow_diag_list *diag, tow_diag_level level, const char *file, int line,
                      const char *msg)
{
    char *clean = tow_utf8_clean(msg);
    tow_diag_add(diag, level, file, line, "%s", clean ? clean : "(out of memory)");
    free(clean);
}
/* All diagnostics name the file (by index) and the line. */
static int pp_error(pp_state *st, int fi, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int pp_error(pp_state *st, int fi, int line, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    const char *file = fi >= 0 && fi < st->out->file_count ? st->out->files[fi] : NULL;
    add_clean(st->diag, TOW_DIAG_ERROR, file, line, msg);
    return -1;
}

static void pp_warning(pp_state *st, int fi, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void pp_warning(pp_state *st, int fi, int line, const char *fmt, ...)
{
    if (st->warnings >= PP_MAX_WARNINGS)
        return;
    char msg[768];
    if (++st->warnings == PP_MAX_WARNINGS) {
        snprintf(msg, sizeof msg, "more than %d preprocessor warnings: the rest are not "
                 "shown; fix these first", PP_MAX_WARNINGS - 1);
    } else {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, sizeof msg, fmt, ap);
        va_end(ap);
    }
    add_clean(st->diag, TOW_DIAG_WARNING, st->out->files[fi], line, msg);
}

/* Adds a display path to the file list; returns its index or -1. */
static int add_file(tow_msl_pp_out *out, const char *path)
{
    char **files = realloc(out->files, (size_t)(out->file_count + 1) * sizeof *files);
    if (!files)
        return -1;
    out->files = files;
    if (!(files[out->file_count] = strdup(path)))
        return -1;
    return out->file_count++;
}

/* Appends one output line (without its '\n') with its origin. */
static int emit_line(pp_state *st, const char *s, size_t n, int fi, int line)
{
    tow_msl_pp_out *out = st->out;
    if (out->line_count == st->origin_cap) {
        int cap = st->origin_cap ? 2 * st->origin_cap : 256;
        tow_msl_origin *o = realloc(out->origin, (size_t)cap * sizeof *o);
        if (!o)
            return pp_error(st, fi, line, "out of memory");
        out->origin = o;
        st->origin_cap = cap;
    }
    if (sb_putn(&st->text, s, n) || sb_putn(&st->text, "\n", 1))
        return pp_error(st, fi, line, "the preprocessed text is larger than %ld bytes "
                        "(or memory ran out): do macros or includes repeat the same text "
                        "many times?", PP_MAX_OUTPUT_BYTES);
    out->origin[out->line_count].file = fi;
    out->origin[out->line_count].line = line;
    out->line_count++;
    return 0;
}

/* ---- macros ------------------------------------------------------------- */

/* FNV-1a: the names are short, any decent spread will do. */
static size_t hash_name(const char *name, size_t n)
{
    size_t h = 2166136261u;
    for (size_t i = 0; i < n; i++)
        h = (h ^ (unsigned char)name[i]) * 16777619u;
    return h;
}

/* The slot holding name, or the empty slot where it would go. */
static size_t find_slot(const pp_state *st, const char *name, size_t n)
{
    size_t mask = st->slot_count - 1;
    for (size_t i = hash_name(name, n) & mask;; i = (i + 1) & mask) {
        int k = st->slots[i];
        if (k < 0 || (strlen(st->macros[k].name) == n && memcmp(st->macros[k].name, name, n) == 0))
            return i;
    }
}

/* The macro called name (n bytes), or NULL when it is not defined. */
static pp_macro *find_macro(pp_state *st, const char *name, size_t n)
{
    if (st->slot_count == 0)
        return NULL;
    int k = st->slots[find_slot(st, name, n)];
    return k >= 0 && st->macros[k].value ? &st->macros[k] : NULL;
}

/* Doubles the hash table (kept at most half full, so probes stay short). */
static int grow_slots(pp_state *st)
{
    size_t count = st->slot_count ? 2 * st->slot_count : 64;
    int *slots = malloc(count * sizeof *slots);
    if (!slots)
        return -1;
    for (size_t i = 0; i < count; i++)
        slots[i] = -1;
    free(st->slots);
    st->slots = slots;
    st->slot_count = count;
    for (int k = 0; k < st->macro_count; k++) {
        const char *name = st->macros[k].name;
        slots[find_slot(st, name, strlen(name))] = k;
    }
    return 0;
}

static int define_macro(pp_state *st, const char *name, const char *value, int fi, int line)
{
    size_t n = strlen(name);
    int k = st->slot_count ? st->slots[find_slot(st, name, n)] : -1;
    char *v = strdup(value);
    if (!v)
        return pp_error(st, fi, line, "out of memory");
    if (k >= 0) {
        pp_macro *m = &st->macros[k];
        /* cpp warns on a changed redefinition; the new value wins. */
        if (m->value && strcmp(m->value, value) != 0)
            pp_warning(st, fi, line, "macro %s redefined (was '%.200s', now '%.200s')", name,
                       m->value, value);
        free(m->value);
        m->value = v;
        return 0;
    }
    if (st->macro_count >= PP_MAX_MACROS) {
        free(v);
        return pp_error(st, fi, line, "more than %d different macros defined: a muscle file "
                        "needs a few dozen; define fewer names", PP_MAX_MACROS);
    }
    if (st->macro_count == st->macro_cap) {
        int cap = st->macro_cap ? 2 * st->macro_cap : 16;
        pp_macro *ms = realloc(st->macros, (size_t)cap * sizeof *ms);
        if (!ms) {
            free(v);
            return pp_error(st, fi, line, "out of memory");
        }
        st->macros = ms;
        st->macro_cap = cap;
    }
    char *nm = strdup(name);
    if (!nm) {
        free(v);
        return pp_error(st, fi, line, "out of memory");
    }
    st->macros[st->macro_count].name = nm;
    st->macros[st->macro_count].value = v;
    st->macro_count++;
    if ((size_t)st->macro_count * 2 > st->slot_count) {
        if (grow_slots(st))     /* rehashes every macro, the new one included */
            return pp_error(st, fi, line, "out of memory");
    } else {
        st->slots[find_slot(st, nm, n)] = st->macro_count - 1;
    }
    return 0;
}

/* The name keeps its slot (open addressing has no cheap delete); only the
 * value goes, which find_macro reads as "not defined". */
static void undef_macro(pp_state *st, const char *name)
{
    pp_macro *m = find_macro(st, name, strlen(name));
    if (!m)
        return;
    free(m->value);
    m->value = NULL;
}

static int is_ident_start(int c) { return isalpha(c) || c == '_'; }
static int is_ident_char(int c) { return isalnum(c) || c == '_'; }

/* Length of the pp-number at s (a digit, or '.' then digit, then more), so
 * that the "e5" of 1e5 is never taken for a macro name. */
static size_t ppnumber_len(const char *s, size_t n)
{
    size_t j = 1;
    while (j < n && (is_ident_char((unsigned char)s[j]) || s[j] == '.' ||
                     ((s[j] == '+' || s[j] == '-') && strchr("eEpP", s[j - 1]))))
        j++;
    return j;
}

static int starts_ppnumber(const char *s, size_t i, size_t n)
{
    return isdigit((unsigned char)s[i]) ||
           (s[i] == '.' && i + 1 < n && isdigit((unsigned char)s[i + 1]));
}

/* Copies s[0..n) to out, replacing every identifier that names a macro by
 * its value, itself expanded. A macro being expanded is not replaced again
 * inside itself (cpp's rule), which is what makes `#define A A` stop. */
static int expand(pp_state *st, const char *s, size_t n, strbuf *out,
                  const char **active, int nactive, int fi, int line)
{
    size_t i = 0;
    while (i < n) {
        size_t j;
        if (starts_ppnumber(s, i, n)) {
            j = i + ppnumber_len(s + i, n - i);
        } else if (is_ident_start((unsigned char)s[i])) {
            for (j = i + 1; j < n && is_ident_char((unsigned char)s[j]); j++)
                ;
            pp_macro *m = find_macro(st, s + i, j - i);
            int blocked = 0;
            for (int k = 0; m && k < nactive; k++)
                blocked |= active[k] == m->name;
            if (m && !blocked) {
                if (++st->expansions > TOW_MSL_MAX_MACRO_EXPANSIONS)
                    return pp_error(st, fi, line, "more than %d macro expansions in all "
                                    "(TOW_MSL_MAX_MACRO_EXPANSIONS): is a macro defined in "
                                    "terms of itself, or does each define double the one "
                                    "before? Write the values out",
                                    TOW_MSL_MAX_MACRO_EXPANSIONS);
                if (nactive >= PP_MAX_MACRO_NESTING)
                    return pp_error(st, fi, line, "macros nested more than %d deep "
                                    "(expanding %s)", PP_MAX_MACRO_NESTING, m->name);
                active[nactive] = m->name;
                if (expand(st, m->value, strlen(m->value), out, active, nactive + 1, fi, line))
                    return -1;
                i = j;
                continue;
            }
        } else {
            j = i + 1;
        }
        if (sb_putn(out, s + i, j - i))
            return pp_error(st, fi, line, "line longer than %d characters after macro "
                            "expansion: does each define double the one before? Write the "
                            "values out", PP_MAX_EXPANDED_CHARS);
        i = j;
    }
    return 0;
}

static int expand_line(pp_state *st, const char *s, size_t n, strbuf *out, int fi, int line)
{
    const char *active[PP_MAX_MACRO_NESTING];
    return expand(st, s, n, out, active, 0, fi, line);
}

/* ---- { expression }: floating point ------------------------------------ */

typedef struct {
    const char *p;
    const char *err;            /* first problem found, NULL if none */
    int depth;                  /* recursion depth: "((((...1" must not overflow the stack */
} fexpr;

static void fx_skip(fexpr *e) { while (isspace((unsigned char)*e->p)) e->p++; }

static double fx_sum(fexpr *e);

static double fx_primary(fexpr *e)
{
    fx_skip(e);
    if (*e->p == '(') {
        e->p++;
        double v = fx_sum(e);
        fx_skip(e);
        if (*e->p != ')') {
            if (!e->err) e->err = "expected ')'";
            return 0;
        }
        e->p++;
        return v;
    }
    if (isdigit((unsigned char)*e->p) || *e->p == '.') {
        char *end;
        double v = strtod(e->p, &end);
        if (end == e->p) {
            if (!e->err) e->err = "expected a number";
            return 0;
        }
        e->p = end;
        return v;
    }
    if (!e->err)
        e->err = is_ident_start((unsigned char)*e->p)
                     ? "a name that is not a defined macro"
                     : "expected a number or '('";
    return 0;
}

/* Every recursion (parentheses, unary signs) passes through here. */
static double fx_unary(fexpr *e)
{
    if (e->err)
        return 0;
    if (e->depth >= PP_MAX_EXPR_DEPTH) {
        e->err = "nested more than " PP_STR(PP_MAX_EXPR_DEPTH) " levels deep (parentheses "
                 "or signs); simplify it";
        return 0;
    }
    e->depth++;
    double v;
    fx_skip(e);
    if (*e->p == '-') { e->p++; v = -fx_unary(e); }
    else if (*e->p == '+') { e->p++; v = fx_unary(e); }
    else v = fx_primary(e);
    e->depth--;
    return v;
}

static double fx_product(fexpr *e)
{
    double v = fx_unary(e);
    for (;;) {
        fx_skip(e);
        if (*e->p == '*') { e->p++; v *= fx_unary(e); }
        else if (*e->p == '/') {
            e->p++;
            double d = fx_unary(e);
            if (d == 0 && !e->err) e->err = "division by zero";
            v = d != 0 ? v / d : 0;
        } else return v;
    }
}

static double fx_sum(fexpr *e)
{
    double v = fx_product(e);
    for (;;) {
        fx_skip(e);
        if (*e->p == '+') { e->p++; v += fx_product(e); }
        else if (*e->p == '-') { e->p++; v -= fx_product(e); }
        else return v;
    }
}

/* Replaces every { expr } of in by its value. */
static int eval_braces(pp_state *st, const strbuf *in, strbuf *out, int fi, int line)
{
    const char *s = in->data ? in->data : "";
    while (*s) {
        const char *open = strchr(s, '{');
        size_t lead = open ? (size_t)(open - s) : strlen(s);
        if (sb_putn(out, s, lead))
            return pp_error(st, fi, line, "line too long after { } evaluation");
        if (!open)
            break;
        const char *close = strpbrk(open + 1, "{}");
        if (!close || *close == '{')
            return pp_error(st, fi, line, close ? "nested '{' in a { expression }"
                                                : "expected '}' to close the { expression }");
        char *expr = xstrndup(open + 1, (size_t)(close - open - 1));
        if (!expr)
            return pp_error(st, fi, line, "out of memory");
        fexpr e = { expr, NULL, 0 };
        double v = fx_sum(&e);
        fx_skip(&e);
        if (!e.err && *e.p)
            e.err = "unexpected text";
        if (!e.err && !isfinite(v))
            e.err = "the result is not a finite number";
        if (e.err) {
            /* the reason first: the expression may be thousands of characters */
            pp_error(st, fi, line, "bad { expression }: %s%s%.40s%s in '{%.80s%s}'", e.err,
                     *e.p ? " at '" : "", e.p, *e.p ? "'" : "", expr,
                     strlen(expr) > 80 ? "..." : "");
            free(expr);
            return -1;
        }
        free(expr);
        char num[64];
        snprintf(num, sizeof num, "%.17g", v);
        if (sb_puts(out, num))
            return pp_error(st, fi, line, "line too long after { } evaluation");
        s = close + 1;
    }
    return 0;
}

/* ---- #if expressions: integers ---------------------------------------- */

typedef struct {
    const char *p;
    const char *err;
    int depth;                  /* recursion depth, bounded like fexpr's */
} iexpr;

static void ix_skip(iexpr *e) { while (isspace((unsigned char)*e->p)) e->p++; }

static int ix_eat(iexpr *e, const char *op)
{
    ix_skip(e);
    size_t n = strlen(op);
    if (strncmp(e->p, op, n) != 0)
        return 0;
    /* "<" must not eat the first half of "<=", "=" is never an operator alone */
    if (n == 1 && (op[0] == '<' || op[0] == '>' || op[0] == '!') && e->p[1] == '=')
        return 0;
    if (n == 1 && (op[0] == '&' || op[0] == '|') && e->p[1] == op[0])
        return 0;
    e->p += n;
    return 1;
}

static long long ix_or(iexpr *e, int live);

/* #if arithmetic wraps around in two's complement (as gcc's cpp does)
 * instead of overflowing, which is undefined behaviour for signed types. */
static long long wrap_add(long long a, long long b)
{
    return (long long)((unsigned long long)a + (unsigned long long)b);
}

static long long wrap_mul(long long a, long long b)
{
    return (long long)((unsigned long long)a * (unsigned long long)b);
}

static long long wrap_neg(long long a) { return (long long)(0ULL - (unsigned long long)a); }

static long long ix_primary(iexpr *e, int live)
{
    ix_skip(e);
    if (*e->p == '(') {
        e->p++;
        long long v = ix_or(e, live);
        if (!ix_eat(e, ")") && !e->err)
            e->err = "expected ')'";
        return v;
    }
    if (isdigit((unsigned char)*e->p)) {
        char *end;
        errno = 0;
        long long v = strtoll(e->p, &end, 0);
        if (errno == ERANGE && !e->err)
            e->err = "integer out of range";
        while (*end == 'u' || *end == 'U' || *end == 'l' || *end == 'L')
            end++;
        if ((is_ident_char((unsigned char)*end) || *end == '.') && !e->err)
            e->err = "expected an integer (#if takes integer expressions only)";
        e->p = end;
        return v;
    }
    if (is_ident_start((unsigned char)*e->p)) {
        /* As in C: a name left after macro expansion counts as 0. */
        while (is_ident_char((unsigned char)*e->p))
            e->p++;
        return 0;
    }
    if (!e->err)
        e->err = *e->p ? "expected a number, a name or '('" : "expected an expression";
    return 0;
}

/* Every recursion (parentheses, unary operators) passes through here. */
static long long ix_unary(iexpr *e, int live)
{
    if (e->err)
        return 0;
    if (e->depth >= PP_MAX_EXPR_DEPTH) {
        e->err = "nested more than " PP_STR(PP_MAX_EXPR_DEPTH) " levels deep (parentheses "
                 "or operators); simplify it";
        return 0;
    }
    e->depth++;
    long long v;
    if (ix_eat(e, "!")) v = !ix_unary(e, live);
    else if (ix_eat(e, "-")) v = wrap_neg(ix_unary(e, live));
    else if (ix_eat(e, "+")) v = ix_unary(e, live);
    else v = ix_primary(e, live);
    e->depth--;
    return v;
}

static long long ix_product(iexpr *e, int live)
{
    long long v = ix_unary(e, live);
    for (;;) {
        int op = ix_eat(e, "*") ? '*' : ix_eat(e, "/") ? '/' : ix_eat(e, "%") ? '%' : 0;
        if (!op)
            return v;
        long long r = ix_unary(e, live);
        if (op == '*') { v = wrap_mul(v, r); continue; }
        if (r == 0) {
            /* only an evaluated division is an error: `0 && 1/0` is fine in C */
            if (live && !e->err) e->err = "division by zero";
            v = 0;
        } else if (v == LLONG_MIN && r == -1) {
            v = LLONG_MIN;  /* no trap on the one overflowing case */
        } else {
            v = op == '/' ? v / r : v % r;
        }
    }
}

static long long ix_sum(iexpr *e, int live)
{
    long long v = ix_product(e, live);
    for (;;) {
        if (ix_eat(e, "+")) v = wrap_add(v, ix_product(e, live));
        else if (ix_eat(e, "-")) v = wrap_add(v, wrap_neg(ix_product(e, live)));
        else return v;
    }
}

static long long ix_rel(iexpr *e, int live)
{
    long long v = ix_sum(e, live);
    for (;;) {
        if (ix_eat(e, "<=")) v = v <= ix_sum(e, live);
        else if (ix_eat(e, ">=")) v = v >= ix_sum(e, live);
        else if (ix_eat(e, "<")) v = v < ix_sum(e, live);
        else if (ix_eat(e, ">")) v = v > ix_sum(e, live);
        else return v;
    }
}

static long long ix_eq(iexpr *e, int live)
{
    long long v = ix_rel(e, live);
    for (;;) {
        if (ix_eat(e, "==")) v = v == ix_rel(e, live);
        else if (ix_eat(e, "!=")) v = v != ix_rel(e, live);
        else return v;
    }
}

static long long ix_and(iexpr *e, int live)
{
    long long v = ix_eq(e, live);
    while (ix_eat(e, "&&")) {
        long long r = ix_eq(e, live && v);
        v = v && r;
    }
    return v;
}

static long long ix_or(iexpr *e, int live)
{
    long long v = ix_and(e, live);
    while (ix_eat(e, "||")) {
        long long r = ix_and(e, live && !v);
        v = v || r;
    }
    return v;
}

/* Replaces `defined X` and `defined(X)` by 1 or 0, before macro expansion
 * (X itself must not be expanded). */
static int replace_defined(pp_state *st, const char *s, strbuf *out, int fi, int line)
{
    size_t n = strlen(s), i = 0;
    while (i < n) {
        size_t j;
        if (starts_ppnumber(s, i, n)) {
            j = i + ppnumber_len(s + i, n - i);
        } else if (is_ident_start((unsigned char)s[i])) {
            for (j = i + 1; j < n && is_ident_char((unsigned char)s[j]); j++)
                ;
            if (j - i == 7 && memcmp(s + i, "defined", 7) == 0) {
                size_t k = j;
                while (k < n && isspace((unsigned char)s[k])) k++;
                int paren = k < n && s[k] == '(';
                if (paren)
                    for (k++; k < n && isspace((unsigned char)s[k]); k++)
                        ;
                size_t name = k;
                while (k < n && is_ident_char((unsigned char)s[k])) k++;
                if (k == name || !is_ident_start((unsigned char)s[name]))
                    return pp_error(st, fi, line, "expected a macro name after 'defined'");
                size_t name_end = k;
                if (paren) {
                    while (k < n && isspace((unsigned char)s[k])) k++;
                    if (k >= n || s[k] != ')')
                        return pp_error(st, fi, line, "expected ')' after 'defined(%.*s'",
                                        (int)(name_end - name), s + name);
                    k++;
                }
                int def = find_macro(st, s + name, name_end - name) != NULL;
                if (sb_puts(out, def ? " 1 " : " 0 "))
                    return pp_error(st, fi, line, "#if line too long");
                i = k;
                continue;
            }
        } else {
            j = i + 1;
        }
        if (sb_putn(out, s + i, j - i))
            return pp_error(st, fi, line, "#if line too long");
        i = j;
    }
    return 0;
}

/* Evaluates the expression of an #if or #elif; *value gets 0 or 1. */
static int eval_condition(pp_state *st, const char *expr, int *value, int fi, int line,
                          const char *directive)
{
    strbuf a = { NULL, 0, 0, PP_MAX_EXPANDED_CHARS }, b = a;
    int rc = -1;
    if (replace_defined(st, expr, &a, fi, line) == 0 &&
        expand_line(st, a.data ? a.data : "", a.len, &b, fi, line) == 0) {
        iexpr e = { b.data ? b.data : "", NULL, 0 };
        long long v = ix_or(&e, 1);
        ix_skip(&e);
        if (!e.err && *e.p)
            e.err = "unexpected text";
        if (e.err) {
            pp_error(st, fi, line, "bad #%s expression: %s in '%.80s%s'", directive, e.err,
                     expr, strlen(expr) > 80 ? "..." : "");
        } else {
            *value = v != 0;
            rc = 0;
        }
    }
    free(a.data);
    free(b.data);
    return rc;
}

/* ---- comments -------------------------------------------------------------- */

/* Copies line to out with comments replaced by one space; *in_comment
 * carries an unfinished comment over to the next line and *comment_line
 * remembers where it began. */
static void strip_comments(const char *line, size_t n, char *out, int *in_comment,
                           int *comment_line, int line_no)
{
    size_t o = 0;
    for (size_t i = 0; i < n; i++) {
        if (*in_comment) {
            if (line[i] == '*' && i + 1 < n && line[i + 1] == '/') {
                *in_comment = 0;
                i++;
                out[o++] = ' ';
            }
        } else if (line[i] == '/' && i + 1 < n && line[i + 1] == '*') {
            *in_comment = 1;
            *comment_line = line_no;
            i++;
        } else {
            out[o++] = line[i];
        }
    }
    out[o] = '\0';
}

/* Reports the first line of text (comments removed) that is not UTF-8:
 * the reader takes the bytes as they are, but names and messages will show
 * them as '?' in JSON and on the page. Once per run, not once per line. */
static void check_utf8(pp_state *st, const char *s, int fi, int line)
{
    if (st->utf8_warned)
        return;
    const unsigned char *c = (const unsigned char *)s;
    while (*c) {
        int len = *c < 0x80 ? 1 : (*c & 0xe0) == 0xc0 && *c >= 0xc2 ? 2
                : (*c & 0xf0) == 0xe0 ? 3 : (*c & 0xf8) == 0xf0 && *c <= 0xf4 ? 4 : 0;
        int ok = len > 0;
        for (int k = 1; ok && k < len; k++)
            ok = (c[k] & 0xc0) == 0x80;
        /* overlong 3-byte forms and UTF-16 surrogates are not UTF-8 either */
        if (ok && len == 3)
            ok = !(c[0] == 0xe0 && c[1] < 0xa0) && !(c[0] == 0xed && c[1] >= 0xa0);
        if (ok && len == 4)
            ok = !(c[0] == 0xf0 && c[1] < 0x90) && !(c[0] == 0xf4 && c[1] >= 0x90);
        if (!ok) {
            st->utf8_warned = 1;
            pp_warning(st, fi, line, "bytes that are not UTF-8 at column %d: names and "
                       "messages show them as '?'; save the file as UTF-8",
                       (int)((const char *)c - s) + 1);
            return;
        }
        c += len;
    }
}

/* ---- files ------------------------------------------------------------------ */

/* (see msl_internal.h) */
int tow_msl_read_text(const char *path, char **text, long *length, char *why, size_t why_size)
{
    /* One bounded reader for every file the project reads: a FIFO dropped
     * among the entries is refused, never waited on. */
    return tow_read_file(path, TOW_MSL_MAX_FILE_BYTES, text, length, why, why_size);
}

/* The folder part of a display path ("" when it has none). */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? xstrndup(path, (size_t)(slash - path + (slash == path))) : strdup("");
}

static char *join_path(const char *dir, const char *name)
{
    if (!*dir || strcmp(dir, ".") == 0)
        return strdup(name);
    size_t a = strlen(dir), b = strlen(name);
    char *p = malloc(a + b + 2);
    if (p) {
        memcpy(p, dir, a);
        p[a] = '/';
        memcpy(p + a + 1, name, b + 1);
    }
    return p;
}

/* Is the resolved path real inside the folder root (both from realpath)? */
static int inside_root(const char *root, const char *real)
{
    size_t n = strlen(root);
    if (strncmp(root, real, n) != 0)
        return 0;
    return (n > 0 && root[n - 1] == '/') || real[n] == '/' || real[n] == '\0';
}

static int process_text(pp_state *st, int fi, const char *text, long length,
                        const char *dir, int depth);

static int do_include(pp_state *st, const char *args, const char *dir, int depth,
                      int fi, int line)
{
    while (isspace((unsigned char)*args)) args++;
    if (*args != '"') {
        return pp_error(st, fi, line, *args == '<'
                        ? "#include <...> is not supported: write #include \"file\""
                        : "expected #include \"file\"");
    }
    const char *end = strchr(args + 1, '"');
    if (!end || end == args + 1)
        return pp_error(st, fi, line, "expected #include \"file\" with a closing quote");
    char *name = xstrndup(args + 1, (size_t)(end - args - 1));
    if (!name)
        return pp_error(st, fi, line, "out of memory");
    int rc = -1;
    char *joined = NULL, *real = NULL, *text = NULL, *subdir = NULL;
    char why[256] = "";
    long length = 0;
    if (!st->root)
        pp_error(st, fi, line, "#include \"%s\" refused: this text was given without a "
                 "folder to include from", name);
    else if (name[0] == '/')
        pp_error(st, fi, line, "#include \"%s\" refused: the path must be relative to the "
                 "including file's folder", name);
    else if (depth + 1 > TOW_MSL_MAX_INCLUDE_DEPTH)
        pp_error(st, fi, line, "#include \"%s\" refused: includes nested more than %d deep "
                 "(TOW_MSL_MAX_INCLUDE_DEPTH); does a file include itself? Remove the loop",
                 name, TOW_MSL_MAX_INCLUDE_DEPTH);
    else if (st->out->file_count >= PP_MAX_FILES)
        pp_error(st, fi, line, "#include \"%s\" refused: more than %d files included in "
                 "all; include each shared file once", name, PP_MAX_FILES - 1);
    else if (!(joined = join_path(dir, name)))
        pp_error(st, fi, line, "out of memory");
    else if (!(real = realpath(joined, NULL)))
        pp_error(st, fi, line, "cannot open #include \"%s\" (%s: %s)", name, joined,
                 strerror(errno));
    else if (!inside_root(st->root, real))
        pp_error(st, fi, line, "#include \"%s\" refused: it resolves to %s, outside the "
                 "entry's folder %s", name, real, st->root);
    else if (tow_msl_read_text(real, &text, &length, why, sizeof why))
        pp_error(st, fi, line, "cannot read #include \"%s\" (%s: %s)", name, joined, why);
    else if ((st->input_bytes += length) > PP_MAX_INPUT_BYTES)
        pp_error(st, fi, line, "#include \"%s\" refused: the entry and its includes "
                 "exceed %ld bytes in all; include each shared file once", name,
                 PP_MAX_INPUT_BYTES);
    else {
        int sub = add_file(st->out, joined);
        if (sub < 0 || !(subdir = dir_of(joined)))
            pp_error(st, fi, line, "out of memory");
        else
            rc = process_text(st, sub, text, length, subdir, depth + 1);
    }
    free(name);
    free(joined);
    free(real);
    free(text);
    free(subdir);
    return rc;
}

/* Reads an identifier at *p (after spaces); returns its length, 0 if none. */
static size_t read_ident(const char **p)
{
    while (isspace((unsigned char)**p)) (*p)++;
    if (!is_ident_start((unsigned char)**p))
        return 0;
    size_t n = 1;
    while (is_ident_char((unsigned char)(*p)[n])) n++;
    return n;
}

static void trim_right(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
}

/* Handles a conditional directive; returns 1 if d is one, 0 if not, -1 on error. */
static int do_conditional(pp_state *st, const char *d, size_t dn, const char *args,
                          pp_cond **stack, int *depth, int *cap, int fi, int line)
{
    int is_if = dn == 2 && !memcmp(d, "if", 2);
    int is_ifdef = dn == 5 && !memcmp(d, "ifdef", 5);
    int is_ifndef = dn == 6 && !memcmp(d, "ifndef", 6);
    int is_elif = dn == 4 && !memcmp(d, "elif", 4);
    int is_else = dn == 4 && !memcmp(d, "else", 4);
    int is_endif = dn == 5 && !memcmp(d, "endif", 5);
    if (!(is_if || is_ifdef || is_ifndef || is_elif || is_else || is_endif))
        return 0;
    int active = *depth == 0 || (*stack)[*depth - 1].active;
    if (is_if || is_ifdef || is_ifndef) {
        if (*depth >= PP_MAX_COND_DEPTH)
            return pp_error(st, fi, line, "#if nested more than %d deep", PP_MAX_COND_DEPTH);
        if (*depth == *cap) {
            int ncap = *cap ? 2 * *cap : 8;
            pp_cond *s = realloc(*stack, (size_t)ncap * sizeof *s);
            if (!s)
                return pp_error(st, fi, line, "out of memory");
            *stack = s;
            *cap = ncap;
        }
        int value = 0;
        if (active) {   /* conditions in skipped regions are not evaluated (as cpp) */
            if (is_if) {
                if (eval_condition(st, args, &value, fi, line, "if"))
                    return -1;
            } else {
                const char *p = args;
                size_t n = read_ident(&p);
                if (!n)
                    return pp_error(st, fi, line, "expected a macro name after #%.*s",
                                    (int)dn, d);
                value = (find_macro(st, p, n) != NULL) == is_ifdef;
            }
        }
        pp_cond c = { active, active && value, active && value, 0, line };
        (*stack)[(*depth)++] = c;
        return 1;
    }
    if (*depth == 0)
        return pp_error(st, fi, line, "#%.*s without #if", (int)dn, d);
    pp_cond *c = &(*stack)[*depth - 1];
    if (is_endif) {
        (*depth)--;
        return 1;
    }
    if (c->seen_else)
        return pp_error(st, fi, line, "#%.*s after #else (the #if is at line %d)",
                        (int)dn, d, c->line);
    if (is_else) {
        c->seen_else = 1;
        c->active = c->parent_active && !c->taken;
        c->taken = c->taken || c->active;
        return 1;
    }
    int value = 0;   /* #elif */
    if (c->parent_active && !c->taken && eval_condition(st, args, &value, fi, line, "elif"))
        return -1;
    c->active = c->parent_active && !c->taken && value;
    c->taken = c->taken || c->active;
    return 1;
}

/* Handles a non-conditional directive in an active region. */
static int do_directive(pp_state *st, const char *d, size_t dn, const char *args,
                        const char *dir, int depth, int fi, int line)
{
    if (dn == 6 && !memcmp(d, "define", 6)) {
        const char *p = args;
        size_t n = read_ident(&p);
        if (!n)
            return pp_error(st, fi, line, "expected a macro name after #define");
        if (n > TOW_MSL_MAX_NAME_CHARS)
            return pp_error(st, fi, line, "macro name longer than %d characters",
                            TOW_MSL_MAX_NAME_CHARS);
        if (p[n] == '(')
            return pp_error(st, fi, line, "function-like macro %.*s(...) is not supported; "
                            "only #define NAME value", (int)n, p);
        char name[TOW_MSL_MAX_NAME_CHARS + 1];
        memcpy(name, p, n);
        name[n] = '\0';
        const char *v = p + n;
        while (isspace((unsigned char)*v)) v++;
        char *value = strdup(v);
        if (!value)
            return pp_error(st, fi, line, "out of memory");
        trim_right(value);
        int rc = define_macro(st, name, value, fi, line);
        free(value);
        return rc;
    }
    if (dn == 5 && !memcmp(d, "undef", 5)) {
        const char *p = args;
        size_t n = read_ident(&p);
        if (!n)
            return pp_error(st, fi, line, "expected a macro name after #undef");
        char name[TOW_MSL_MAX_NAME_CHARS + 1];
        if (n > TOW_MSL_MAX_NAME_CHARS)
            return 0;   /* cannot have been defined */
        memcpy(name, p, n);
        name[n] = '\0';
        undef_macro(st, name);
        return 0;
    }
    if (dn == 7 && !memcmp(d, "include", 7))
        return do_include(st, args, dir, depth, fi, line);
    if (dn == 5 && !memcmp(d, "error", 5))
        return pp_error(st, fi, line, "#error%s", args);
    pp_warning(st, fi, line, "unknown directive #%.*s ignored", (int)dn, d);
    return 0;
}

/* Preprocesses one file's text: fi is its index in the file list, dir its
 * folder (for its own includes), depth its include depth. */
static int process_text(pp_state *st, int fi, const char *text, long length,
                        const char *dir, int depth)
{
    char *clean = malloc(TOW_MSL_MAX_LINE_CHARS + 2);
    strbuf expanded = { NULL, 0, 0, PP_MAX_EXPANDED_CHARS };
    strbuf evaluated = expanded;
    pp_cond *stack = NULL;
    int cdepth = 0, ccap = 0, in_comment = 0, comment_line = 0, line = 0, rc = 0;
    if (!clean)
        return pp_error(st, fi, 0, "out of memory");
    long pos = 0;
    /* A UTF-8 byte-order mark, as Windows editors write one: not part of
     * the first keyword. */
    if (length >= 3 && !memcmp(text, "\xef\xbb\xbf", 3)) {
        pos = 3;
        tow_diag_add(st->diag, TOW_DIAG_WARNING, st->out->files[fi], 1,
                     "the file starts with a UTF-8 byte-order mark; ignored");
    }
    while (rc == 0 && pos < length) {
        line++;
        const char *start = text + pos;
        const char *nl = memchr(start, '\n', (size_t)(length - pos));
        size_t n = nl ? (size_t)(nl - start) : (size_t)(length - pos);
        pos += (long)n + (nl ? 1 : 0);
        if (n > 0 && start[n - 1] == '\r')
            n--;    /* DOS line ends */
        if (memchr(start, '\0', n)) {
            rc = pp_error(st, fi, line, "the file contains a NUL byte: a muscle file is "
                          "plain text; save it as text (UTF-8 or ASCII)");
            break;
        }
        if (n > TOW_MSL_MAX_LINE_CHARS) {
            rc = pp_error(st, fi, line, "line longer than %d characters (%zu; the limit is "
                          "TOW_MSL_MAX_LINE_CHARS): break it into shorter lines",
                          TOW_MSL_MAX_LINE_CHARS, n);
            break;
        }
        strip_comments(start, n, clean, &in_comment, &comment_line, line);
        const char *p = clean;
        while (isspace((unsigned char)*p)) p++;
        int active = cdepth == 0 || stack[cdepth - 1].active;
        if (*p == '#') {
            const char *d = p + 1;
            size_t dn = read_ident(&d);
            if (dn == 0)
                continue;   /* the null directive, or a stray '#': cpp ignores it */
            int c = do_conditional(st, d, dn, d + dn, &stack, &cdepth, &ccap, fi, line);
            if (c < 0)
                rc = -1;
            else if (c == 0 && active)
                rc = do_directive(st, d, dn, d + dn, dir, depth, fi, line);
            continue;
        }
        if (!active || !*p)
            continue;
        check_utf8(st, clean, fi, line);
        expanded.len = evaluated.len = 0;
        if (expand_line(st, clean, strlen(clean), &expanded, fi, line) ||
            eval_braces(st, &expanded, &evaluated, fi, line))
            rc = -1;
        else if (evaluated.len > 0)
            rc = emit_line(st, evaluated.data, evaluated.len, fi, line);
    }
    if (rc == 0 && in_comment)
        rc = pp_error(st, fi, comment_line, "unterminated comment: expected */ before end "
                      "of file");
    if (rc == 0 && cdepth > 0)
        rc = pp_error(st, fi, stack[cdepth - 1].line, "unterminated #if: expected #endif "
                      "before end of file");
    free(clean);
    free(expanded.data);
    free(evaluated.data);
    free(stack);
    return rc;
}

int tow_msl_preprocess(const char *name, const char *text, long length,
                       const char *base_dir, tow_msl_pp_out *out,
                       tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    pp_state st;
    memset(&st, 0, sizeof st);
    st.out = out;
    st.diag = diag;
    st.text.max = (size_t)PP_MAX_OUTPUT_BYTES;
    if (!name)
        name = "(text)";
    if (add_file(out, name) < 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "out of memory");
        return -1;
    }
    int rc;
    if (!text || length < 0) {
        rc = pp_error(&st, 0, 0, "no text to read");
    } else if (length > TOW_MSL_MAX_FILE_BYTES) {
        rc = pp_error(&st, 0, 0, "file larger than %ld bytes (%ld; the limit is "
                      "TOW_MSL_MAX_FILE_BYTES): a muscle file is a few kilobytes, remove "
                      "generated data", TOW_MSL_MAX_FILE_BYTES, length);
    } else {
        st.input_bytes = length;
        if (base_dir && !(st.root = realpath(*base_dir ? base_dir : ".", NULL)))
            tow_diag_add(diag, TOW_DIAG_WARNING, name, 0, "folder %s not found: #include "
                         "will be refused", base_dir);
        char *dir = strdup(base_dir ? base_dir : "");
        rc = dir ? process_text(&st, 0, text, length, dir, 0)
                 : pp_error(&st, 0, 0, "out of memory");
        free(dir);
    }
    if (rc == 0 && sb_putn(&st.text, "", 0))
        rc = pp_error(&st, 0, 0, "out of memory");
    out->text = st.text.data;
    out->length = (long)st.text.len;
    for (int i = 0; i < st.macro_count; i++) {
        free(st.macros[i].name);
        free(st.macros[i].value);
    }
    free(st.macros);
    free(st.slots);
    free(st.root);
    return rc;
}

void tow_msl_pp_free(tow_msl_pp_out *out)
{
    if (!out)
        return;
    free(out->text);
    free(out->origin);
    for (int i = 0; i < out->file_count; i++)
        free(out->files[i]);
    free(out->files);
    memset(out, 0, sizeof *out);
}
