/* tow_msl.h - the parsed muscle description: what a SIMM .msl file says.
 *
 * Stage 1 of the data path (.msl text -> parsed description -> rules check ->
 * immutable model -> simulation). The reader only records what the file
 * says, with the file and line of every value, so later stages can explain
 * their verdicts ("entries/x.msl:14: volume ..."). It never simulates and
 * never judges the rules; it does resolve SIMM's own mechanics:
 * the preprocessor, `defaultmuscle` inheritance and function-style curves
 * (`active_force_length_curve f3` -> the points of `beginnaturalcubicspline f3`). */
#ifndef TOW_MSL_H
#define TOW_MSL_H

#include "tow_diag.h"
#include "tow_function.h"

/* Where a value came from. file points into tow_msl_file.files (owned there). */
typedef struct {
    const char *file;           /* source file (the entry or an #included file); NULL if not given */
    int line;                   /* 1-based line; 0 when the value was not given */
} tow_srcloc;

/* A scalar keyword such as `max_force 350.0`. */
typedef struct {
    int given;                  /* 1 if the muscle or defaultmuscle set it */
    int inherited;              /* 1 if the value came from defaultmuscle */
    double value;               /* the number as written (units of the file: see below) */
    tow_srcloc where;           /* the line that set it */
} tow_msl_number;

/* A curve or excitation as points, after resolving function names. */
typedef struct {
    int given;                  /* 1 if present (inline block or named function) */
    int inherited;              /* 1 if it came from defaultmuscle */
    tow_fn_kind kind;           /* interpolation: inline curves are natural cubic;
                                   named functions take the kind of their begin... block;
                                   inline excitations take excitation_format (unset: step) */
    int n;                      /* number of points */
    double *x, *y;              /* the points, in file order (owned) */
    tow_srcloc where;           /* the begin... line, or the `... fN` reference line */
    char *function_name;        /* "f3" when given as a named function, else NULL (owned) */
    int gcv;                    /* 1 when SIMM would fit a GCV smoothing spline (a begingcvspline
                                   function, or an excitation with excitation_format gcv_spline):
                                   kind then says natural cubic, and the model builder refuses it */
} tow_msl_curve;

typedef enum {
    TOW_EXC_FORMAT_UNSET = 0,   /* no excitation_format keyword: a step function, as SIMM's
                                   Pipeline defaults it */
    TOW_EXC_FORMAT_SPLINE_FIT,  /* spline_fit or natural_cubic */
    TOW_EXC_FORMAT_STEP,        /* step_function */
    TOW_EXC_FORMAT_LINEAR,      /* linear */
    TOW_EXC_FORMAT_GCV          /* gcv_spline: recorded, refused by the model builder */
} tow_exc_format;

/* A dynamic parameter not among the named fields below (declared in
 * begindynamicparameters, e.g. a student's own). */
typedef struct {
    char *name;                 /* owned */
    tow_msl_number number;
} tow_msl_param;

typedef struct {
    char *name;                 /* muscle name as written after beginmuscle (owned) */
    tow_srcloc where;           /* the beginmuscle line */
    tow_srcloc end;             /* the endmuscle line */

    /* Architecture, in the file's units: N, m, m, degrees, fiber lengths/s. */
    tow_msl_number max_force;               /* F0, N */
    tow_msl_number optimal_fiber_length;    /* l0, m */
    tow_msl_number tendon_slack_length;     /* lsT, m */
    tow_msl_number pennation_angle;         /* alpha0, degrees */
    tow_msl_number max_contraction_velocity;/* vmax, optimal fiber lengths per second */
    tow_msl_number muscle_model;            /* model number (7 or 4 supported) */

    /* Dynamic parameters with a meaning in the model (seconds or normalized). */
    tow_msl_number timescale;               /* tau_c = 1/vmax, s */
    tow_msl_number activation_timeconstant; /* tau_act, s */
    tow_msl_number deactivation_timeconstant;/* tau_deact, s */
    tow_msl_number damping;                 /* d, normalized */
    tow_msl_number activation1;             /* c1 of model 4 */
    tow_msl_number activation2;             /* c2 of model 4 */
    int extra_param_count;                  /* other dynamic parameters */
    tow_msl_param *extra_params;            /* (owned) */

    /* Curves: x then y as in SIMM (tendon: strain; others: normalized length or velocity). */
    tow_msl_curve tendon_force_length;      /* begintendonforcelengthcurve / tendon_force_length_curve fN */
    tow_msl_curve active_force_length;      /* beginactiveforcelengthcurve / active_force_length_curve fN */
    tow_msl_curve passive_force_length;     /* beginpassiveforcelengthcurve / passive_force_length_curve fN */
    tow_msl_curve force_velocity;           /* beginforcevelocitycurve: read, unused by models 4 and 7 */

    /* Excitation. */
    tow_msl_curve excitation;               /* beginexcitation ABSCISSA ... / excitation fN(ABSCISSA) */
    char *excitation_abscissa;              /* "time", or a generalized coordinate name (owned; NULL if none) */
    tow_exc_format excitation_format;       /* excitation_format keyword */
    tow_srcloc excitation_format_where;     /* its line */

    int point_count;                        /* attachment points read (ignored by the engine) */
} tow_msl_muscle;

/* A keyword the reader did not know that is one slip from one it knows
 * (`max_forse` for max_force): kept so that the checker reports "missing
 * max_force" at the misspelled line, with the misspelling. */
typedef struct {
    char *keyword;              /* as written (owned) */
    char *meant;                /* the known keyword nearest to it (owned) */
    char *muscle;               /* the muscle it was written in (owned; "defaultmuscle" there) */
    tow_srcloc where;           /* its line */
} tow_msl_misspelling;

typedef struct {
    char *path;                 /* the file that was read (owned) */
    int file_count;             /* files read: the entry and its includes */
    char **files;               /* their paths; tow_srcloc.file points here (owned) */
    int dynamic_param_count;    /* names declared in begindynamicparameters */
    char **dynamic_params;      /* (owned) */
    int has_default;            /* 1 if the file has beginmuscle defaultmuscle */
    tow_msl_muscle defaultmuscle;  /* as written (no inheritance applied) */
    int muscle_count;           /* muscles other than defaultmuscle */
    tow_msl_muscle *muscles;    /* in file order, defaultmuscle inheritance applied:
                                   every field not set by the muscle but set by
                                   defaultmuscle is a copy with inherited = 1 */
    int misspelling_count;      /* unknown keywords that look like known ones */
    tow_msl_misspelling *misspellings; /* in file order (owned) */
} tow_msl_file;

/* Read and parse a .msl file. Returns 0 on success, -1 when the file cannot be
 * used (then diag holds at least one error naming file:line). Warnings (unknown
 * keywords, ignored force-velocity curve, ...) go to diag either way. On -1 the
 * struct is still safe to pass to tow_msl_free. */
int tow_msl_read(const char *path, tow_msl_file *out, tow_diag_list *diag);

/* Parse from memory; name is used in messages and #include resolves
 * relative to base_dir (NULL: includes refused). Same contract as tow_msl_read. */
int tow_msl_parse(const char *name, const char *text, long length,
                  const char *base_dir, tow_msl_file *out, tow_diag_list *diag);

void tow_msl_free(tow_msl_file *f);

/* The excitation_format words of a file (SPEC 1.3; spline_fit and
 * natural_cubic say the same): the format word names, 0, or -1 for a word
 * that is none of them. */
int tow_msl_format_parse(const char *word, tow_exc_format *out);

/* The word written for f: spline_fit, step_function, linear or gcv_spline
 * (NULL for TOW_EXC_FORMAT_UNSET). */
const char *tow_msl_format_keyword(tow_exc_format f);

/* The words tow_msl_format_parse takes, for a message:
 * "spline_fit, natural_cubic, step_function, linear or gcv_spline". */
#define TOW_MSL_FORMAT_WORDS "spline_fit, natural_cubic, step_function, linear or gcv_spline"

/* Limits the reader enforces, each with a clear error when exceeded. */
#define TOW_MSL_MAX_FILE_BYTES    (8L * 1024 * 1024)  /* one file */
#define TOW_MSL_MAX_LINE_CHARS    4096
#define TOW_MSL_MAX_INCLUDE_DEPTH 16
#define TOW_MSL_MAX_MACRO_EXPANSIONS 100000
#define TOW_MSL_MAX_NAME_CHARS    128

#endif
