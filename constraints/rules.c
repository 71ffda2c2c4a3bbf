/* rules.c - the rules-file reader (format: docs/rules.md).
 *
 * One `KEY VALUE [UNIT]` per line, `#` comments. The reader is strict on
 * purpose: the rules decide who may play, so an unknown key, a key given
 * twice, a missing key or a unit that does not fit is an error with
 * file:line rather than a silently different tournament. */
#include "tow_rules.h"
#include "tow_util.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- Units: every quantity is stored in one base unit per dimension. ---- */

typedef enum {
    DIM_NONE = 0,   /* unitless: no unit token allowed */
    DIM_LENGTH,     /* stored in m */
    DIM_TIME,       /* stored in s */
    DIM_ANGLE,      /* stored in degrees */
    DIM_VOLUME,     /* stored in cm^3 */
    DIM_STRESS,     /* stored in N/cm^2 */
    DIM_POWER,      /* stored in W */
    DIM_RATE        /* stored in optimal fiber lengths per second */
} dimension;

typedef struct {
    dimension dim;      /* what the unit measures */
    const char *name;   /* as written in the file */
    double divisor;     /* value in base unit = written value / divisor (a division,
                           so "10 ms" gives exactly the double nearest 0.01) */
} unit_def;

static const unit_def units[] = {
    {DIM_LENGTH, "m", 1},    {DIM_LENGTH, "cm", 100},  {DIM_LENGTH, "mm", 1000},
    {DIM_TIME, "s", 1},      {DIM_TIME, "ms", 1000},
    {DIM_ANGLE, "deg", 1},
    {DIM_VOLUME, "cm^3", 1},
    {DIM_STRESS, "N/cm^2", 1},
    {DIM_POWER, "W", 1},
    {DIM_RATE, "l0/s", 1},   {DIM_RATE, "1/s", 1},
};

static const char *dim_units[] = {
    [DIM_NONE] = "no unit", [DIM_LENGTH] = "m, cm or mm", [DIM_TIME] = "s or ms",
    [DIM_ANGLE] = "deg", [DIM_VOLUME] = "cm^3", [DIM_STRESS] = "N/cm^2",
    [DIM_POWER] = "W", [DIM_RATE] = "l0/s (or 1/s)",
};

/* ---- Keys ---------------------------------------------------------------- */

typedef enum {
    K_FORMAT,       /* rules_format: must be 1 */
    K_NUMBER,       /* a required number (double at offset) */
    K_MIN,          /* lower side of a tow_rules_range at offset, or off */
    K_MAX,          /* upper side of a tow_rules_range at offset, or off */
    K_COUNT,        /* excitation_points_max: positive integer or off */
    K_DAMPING,      /* fixed damping: number or off */
    K_MODEL,        /* fixed muscle model: integer or off */
    K_CURVE,        /* tendon/active curve: default or off (int flag at offset) */
    K_PASSIVE       /* passive curve: absent or off (int flag at offset) */
} key_kind;

typedef struct {
    const char *name;   /* key as written */
    key_kind kind;      /* how its value is read */
    dimension dim;      /* unit dimension of the value */
    size_t offset;      /* field in tow_rules */
    int optional;       /* 1: may be left out (then off): the instructors' optional rules,
                           added after rules_format 1, so earlier rules files stay valid */
} key_def;

#define RANGE(name, field, dim)                                   \
    {name "_min", K_MIN, dim, offsetof(tow_rules, field), 0},     \
    {name "_max", K_MAX, dim, offsetof(tow_rules, field), 0}

static const key_def keys[] = {
    {"rules_format", K_FORMAT, DIM_NONE, 0, 0},
    {"tolerance_relative", K_NUMBER, DIM_NONE, offsetof(tow_rules, tolerance_relative), 0},
    {"tolerance_absolute", K_NUMBER, DIM_NONE, offsetof(tow_rules, tolerance_absolute), 0},
    {"sigma0", K_NUMBER, DIM_STRESS, offsetof(tow_rules, sigma0_N_per_cm2), 0},
    RANGE("volume", volume_cm3, DIM_VOLUME),
    RANGE("fiber_length", fiber_length_m, DIM_LENGTH),
    RANGE("tendon_slack_length", tendon_slack_length_m, DIM_LENGTH),
    RANGE("pennation", pennation_deg, DIM_ANGLE),
    RANGE("vmax", vmax_per_s, DIM_RATE),
    RANGE("power", power_W, DIM_POWER),
    {"excitation_from", K_NUMBER, DIM_TIME, offsetof(tow_rules, excitation_from_s), 0},
    {"excitation_to", K_NUMBER, DIM_TIME, offsetof(tow_rules, excitation_to_s), 0},
    RANGE("excitation_integral", excitation_integral_s, DIM_TIME),
    RANGE("excitation_value", excitation_value, DIM_NONE),
    {"excitation_points_max", K_COUNT, DIM_NONE, 0, 0},
    RANGE("tau_act", tau_act_s, DIM_TIME),
    RANGE("tau_deact", tau_deact_s, DIM_TIME),
    RANGE("tau_gap", tau_gap_s, DIM_TIME),
    {"damping", K_DAMPING, DIM_NONE, 0, 0},
    {"muscle_model", K_MODEL, DIM_NONE, 0, 0},
    {"tendon_curve", K_CURVE, DIM_NONE, offsetof(tow_rules, tendon_curve_default), 0},
    {"active_curve", K_CURVE, DIM_NONE, offsetof(tow_rules, active_curve_default), 0},
    {"passive_curve", K_PASSIVE, DIM_NONE, offsetof(tow_rules, passive_curve_absent), 0},
    {"excitation_spacing_min", K_MIN, DIM_TIME, offsetof(tow_rules, excitation_spacing_s), 1},
    {"activation_integral_max", K_MAX, DIM_TIME, offsetof(tow_rules, activation_integral_s), 1},
};
#define KEY_COUNT ((int)(sizeof keys / sizeof keys[0]))

/* The tolerance only absorbs rounding: anything near 1e-6 would let a value
 * 1e-6 relative past a limit pass, which the rules promise never happens. */
#define TOLERANCE_RELATIVE_MAX 1e-7
#define TOLERANCE_ABSOLUTE_MAX 1e-9

/* ---- Parsing helpers ---------------------------------------------------- */

/* Parse a whole token as a finite number. */
static int parse_number(const char *tok, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(tok, &end);
    if (end == tok || *end != '\0' || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int parse_int(const char *tok, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(tok, &end, 10);
    if (end == tok || *end != '\0' || errno == ERANGE || v < INT_MIN || v > INT_MAX)
        return -1;
    *out = v;
    return 0;
}

/* Convert value written with unit (NULL: none) to the base unit of dim. */
static int apply_unit(dimension dim, const char *unit, double *value)
{
    if (dim == DIM_NONE)
        return unit ? -1 : 0;
    if (!unit)
        return -1;
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (units[i].dim == dim && !strcmp(units[i].name, unit)) {
            *value /= units[i].divisor;
            return 0;
        }
    return -1;
}

static double *field_double(tow_rules *r, size_t offset)
{
    return (double *)((char *)r + offset);
}

static int *field_int(tow_rules *r, size_t offset)
{
    return (int *)((char *)r + offset);
}

static tow_rules_range *field_range(tow_rules *r, size_t offset)
{
    return (tow_rules_range *)((char *)r + offset);
}

/* Apply one `key value [unit]` line. Returns 0 or -1 after adding an error. */
static int apply_key(tow_rules *r, const key_def *k, char **tok, int ntok,
                     const char *name, int line, tow_diag_list *diag)
{
    const char *value = tok[1];
    const char *unit = ntok > 2 ? tok[2] : NULL;
    int is_off = !strcmp(value, "off");
    if (ntok > 3) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, line,
                     "`%s`: unexpected `%s` after the value and unit", k->name, tok[3]);
        return -1;
    }
    switch (k->kind) {
    case K_CURVE:
    case K_PASSIVE: {
        const char *on = k->kind == K_CURVE ? "default" : "absent";
        if (unit || (!is_off && strcmp(value, on))) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, line,
                         "`%s`: expected `%s` or `off`", k->name, on);
            return -1;
        }
        *field_int(r, k->offset) = !is_off;
        return 0;
    }
    case K_FORMAT:
    case K_COUNT:
    case K_MODEL: {
        long n;
        if (k->kind != K_FORMAT && is_off && !unit) {
            if (k->kind == K_COUNT)
                r->has_excitation_points_max = 0;
            else
                r->has_fixed_model = 0;
            return 0;
        }
        if (unit || parse_int(value, &n) < 0 || (k->kind != K_MODEL && n < 1)) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, line, "`%s`: expected %s, not `%s%s%s`",
                         k->name, k->kind == K_FORMAT ? "1" :
                         k->kind == K_COUNT ? "a positive whole number or `off`" :
                         "a model number or `off`", value, unit ? " " : "", unit ? unit : "");
            return -1;
        }
        if (k->kind == K_FORMAT && n != 1) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, line,
                         "rules_format %ld is not known (this program reads format 1)", n);
            return -1;
        }
        if (k->kind == K_COUNT) {
            r->has_excitation_points_max = 1;
            r->excitation_points_max = (int)n;
        } else if (k->kind == K_MODEL) {
            r->has_fixed_model = 1;
            r->fixed_muscle_model = (int)n;
            r->line_fixed_model = line;
        }
        return 0;
    }
    case K_NUMBER:
    case K_MIN:
    case K_MAX:
    case K_DAMPING: {
        double v;
        if (is_off && k->kind != K_NUMBER) {
            if (unit) {
                tow_diag_add(diag, TOW_DIAG_ERROR, name, line,
                             "`%s off` takes no unit", k->name);
                return -1;
            }
            if (k->kind == K_MIN)
                field_range(r, k->offset)->has_min = 0;
            else if (k->kind == K_MAX)
                field_range(r, k->offset)->has_max = 0;
            else
                r->has_fixed_damping = 0;
            return 0;
        }
        if (parse_number(value, &v) < 0) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, line, "`%s`: expected a number%s, not `%s`",
                         k->name, k->kind == K_NUMBER ? "" : " or `off`", value);
            return -1;
        }
        if (apply_unit(k->dim, unit, &v) < 0) {
            if (unit)
                tow_diag_add(diag, TOW_DIAG_ERROR, name, line,
                             "`%s`: unit `%s` does not fit (expected %s)", k->name, unit,
                             dim_units[k->dim]);
            else
                tow_diag_add(diag, TOW_DIAG_ERROR, name, line,
                             "`%s`: the value needs a unit (%s)", k->name, dim_units[k->dim]);
            return -1;
        }
        if (k->kind == K_NUMBER) {
            *field_double(r, k->offset) = v;
        } else if (k->kind == K_MIN) {
            tow_rules_range *g = field_range(r, k->offset);
            g->has_min = 1;
            g->min = v;
            g->line_min = line;
        } else if (k->kind == K_MAX) {
            tow_rules_range *g = field_range(r, k->offset);
            g->has_max = 1;
            g->max = v;
            g->line_max = line;
        } else {
            r->has_fixed_damping = 1;
            r->fixed_damping_norm = v;
            r->line_fixed_damping = line;
        }
        return 0;
    }
    }
    return -1;
}

/* Split line (modified in place) into at most max whitespace-separated tokens
 * before any `#`. Returns the token count, max + 1 when there were more. */
static int tokenize(char *line, char **tok, int max)
{
    char *hash = strchr(line, '#');
    if (hash)
        *hash = '\0';
    int n = 0;
    char *save = NULL;
    for (char *p = strtok_r(line, " \t\r\v\f", &save); p;
         p = strtok_r(NULL, " \t\r\v\f", &save)) {
        if (n == max)
            return max + 1;
        tok[n++] = p;
    }
    return n;
}

/* Relations between keys, checked once every key has been read. */
static int check_consistency(const tow_rules *r, const char *name, tow_diag_list *diag)
{
    int bad = 0;
    for (int i = 0; i < KEY_COUNT; i++) {
        if (keys[i].kind != K_MAX)
            continue;
        const tow_rules_range *g = (const tow_rules_range *)((const char *)r + keys[i].offset);
        if (g->has_min && g->has_max && g->min > g->max) {
            tow_diag_add(diag, TOW_DIAG_ERROR, name, g->line_max,
                         "`%s` %g is below the matching _min %g (line %d)", keys[i].name,
                         g->max, g->min, g->line_min);
            bad = 1;
        }
    }
    if (!(r->tolerance_relative >= 0 && r->tolerance_relative <= TOLERANCE_RELATIVE_MAX)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0,
                     "tolerance_relative %g must lie in [0, %g]: it only absorbs rounding",
                     r->tolerance_relative, TOLERANCE_RELATIVE_MAX);
        bad = 1;
    }
    if (!(r->tolerance_absolute >= 0 && r->tolerance_absolute <= TOLERANCE_ABSOLUTE_MAX)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0,
                     "tolerance_absolute %g must lie in [0, %g]: it only absorbs rounding",
                     r->tolerance_absolute, TOLERANCE_ABSOLUTE_MAX);
        bad = 1;
    }
    if (!(r->sigma0_N_per_cm2 > 0)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0, "sigma0 must be positive");
        bad = 1;
    }
    if (!(r->excitation_to_s > r->excitation_from_s)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, name, 0,
                     "excitation_to (%g s) must be after excitation_from (%g s)",
                     r->excitation_to_s, r->excitation_from_s);
        bad = 1;
    }
    return bad ? -1 : 0;
}

int tow_rules_parse(const char *name, const char *text, size_t length,
                    tow_rules *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    const char *shown = name ? name : "(rules)";
    out->path = strdup(shown);
    if (!out->path) {
        tow_diag_add(diag, TOW_DIAG_ERROR, shown, 0, "out of memory");
        return -1;
    }
    int seen_line[KEY_COUNT] = {0};
    int errors = 0;
    size_t pos = 0;
    for (int line = 1; pos < length; line++) {
        size_t end = pos;
        while (end < length && text[end] != '\n')
            end++;
        size_t len = end - pos;
        if (memchr(text + pos, '\0', len)) {
            tow_diag_add(diag, TOW_DIAG_ERROR, shown, line, "NUL byte in the rules file");
            errors++;
            pos = end + 1;
            continue;
        }
        char *buf = malloc(len + 1);
        if (!buf) {
            tow_diag_add(diag, TOW_DIAG_ERROR, shown, line, "out of memory");
            return -1;
        }
        memcpy(buf, text + pos, len);
        buf[len] = '\0';
        pos = end + 1;

        char *tok[4];
        int ntok = tokenize(buf, tok, 4);
        if (ntok == 0) {
            free(buf);
            continue;
        }
        int k = 0;
        while (k < KEY_COUNT && strcmp(keys[k].name, tok[0]))
            k++;
        if (k == KEY_COUNT) {
            tow_diag_add(diag, TOW_DIAG_ERROR, shown, line, "unknown key `%s`", tok[0]);
            errors++;
        } else if (seen_line[k]) {
            tow_diag_add(diag, TOW_DIAG_ERROR, shown, line,
                         "`%s` given twice (first on line %d)", tok[0], seen_line[k]);
            errors++;
        } else if (ntok < 2) {
            seen_line[k] = line;
            tow_diag_add(diag, TOW_DIAG_ERROR, shown, line, "`%s` needs a value", tok[0]);
            errors++;
        } else {
            seen_line[k] = line;
            if (apply_key(out, &keys[k], tok, ntok > 4 ? 4 : ntok, shown, line, diag) < 0)
                errors++;
        }
        free(buf);
    }
    for (int k = 0; k < KEY_COUNT; k++)
        if (!seen_line[k] && !keys[k].optional) {
            tow_diag_add(diag, TOW_DIAG_ERROR, shown, 0,
                         "missing key `%s` (every key must be given; `%s off` switches a "
                         "limit off)", keys[k].name, keys[k].name);
            errors++;
        }
    if (!errors && check_consistency(out, shown, diag) < 0)
        errors++;
    return errors ? -1 : 0;
}

int tow_rules_read(const char *path, tow_rules *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    /* A rules file is a page of text; refuse anything that is not (a FIFO
     * is refused, never waited on). */
    enum { MAX_BYTES = 1 << 20 };
    char *text, err[256];
    long n;
    if (tow_read_file(path, MAX_BYTES, &text, &n, err, sizeof err) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot read the rules file: %s", err);
        return -1;
    }
    int rc = tow_rules_parse(path, text, (size_t)n, out, diag);
    free(text);
    return rc;
}

void tow_rules_free(tow_rules *r)
{
    if (!r)
        return;
    free(r->path);
    memset(r, 0, sizeof *r);
}

static double slack(const tow_rules *r, double limit)
{
    return r->tolerance_relative * fabs(limit) + r->tolerance_absolute;
}

/* Written so that NaN never passes. */
int tow_rules_within_max(const tow_rules *r, double value, double max)
{
    return value <= max + slack(r, max);
}

int tow_rules_within_min(const tow_rules *r, double value, double min)
{
    return value >= min - slack(r, min);
}

int tow_rules_in_range(const tow_rules *r, const tow_rules_range *range, double value)
{
    return (!range->has_min || tow_rules_within_min(r, value, range->min)) &&
           (!range->has_max || tow_rules_within_max(r, value, range->max));
}

static int file_exists(const char *path)
{
    return access(path, R_OK) == 0;
}

int tow_rules_find_data(const char *name, char *buf, size_t size)
{
    const char *dir = getenv("TOW_DATA_DIR");
    if (dir && *dir) {
        int n = snprintf(buf, size, "%s/%s", dir, name);
        if (n > 0 && (size_t)n < size && file_exists(buf))
            return 0;
    }
    /* Next to the program: bin/tow in a build tree, PREFIX/bin/tow installed. */
    char exe[4096];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0)
        return -1;
    exe[len] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash)
        return -1;
    *slash = '\0';
    static const char *const beside[] = {"../constraints", "../share/tow"};
    for (size_t i = 0; i < sizeof beside / sizeof beside[0]; i++) {
        int n = snprintf(buf, size, "%s/%s/%s", exe, beside[i], name);
        if (n > 0 && (size_t)n < size && file_exists(buf))
            return 0;
    }
    return -1;
}

int tow_rules_load(const char *path, tow_rules *out, tow_diag_list *diag)
{
    char found[4096];
    if (!path) {
        if (tow_rules_find_data("rules.txt", found, sizeof found) < 0) {
            memset(out, 0, sizeof *out);
            tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                         "cannot find the default rules file (constraints/rules.txt beside "
                         "the program, or $TOW_DATA_DIR/rules.txt); use --rules FILE");
            return -1;
        }
        path = found;
    }
    return tow_rules_read(path, out, diag);
}
