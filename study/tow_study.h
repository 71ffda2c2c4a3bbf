/* tow_study.h - what a report shows about one entry, computed before any
 * page is written (issue 28 item 1, issue 22 item 4).
 *
 * A study gathers, for one entry:
 *   - its shape: where its active force-length curve is above zero and its
 *     excitation as the page draws it;
 *   - its body: its own muscle in the lab's isometric and isokinetic
 *     experiments (full excitation, passive force off), and the
 *     sensitivity of its margin against the house muscle to its fiber
 *     length (volume kept) and tendon slack length;
 *   - its matches against the house muscle and a field of opponents, played
 *     only through the match seam (tow_match_run_all, one batch), with the
 *     ids, certification and tie chain of a tournament: a study's match is
 *     the same pair's match in a competition, field by field.
 * The report stage (report/) only reads these structs. Every process of
 * tow-mpi computes the same studies (the matches are one batch of the
 * seam, called in the same order everywhere); the root renders them.
 *   study.c   shape, body experiments and sweeps, matches */
#ifndef TOW_STUDY_H
#define TOW_STUDY_H

#include "tow_bracket.h"
#include "tow_design.h"
#include "tow_experiment.h"

#define TOW_STUDY_SWEEP_POINTS 9      /* values per sensitivity sweep */
#define TOW_STUDY_SWEEP_COUNT 2       /* fiber length (volume kept), tendon slack length */
#define TOW_STUDY_CURVE_SAMPLE_S 0.005 /* sample spacing of the body runs, s */
#define TOW_STUDY_PAGE_SAMPLE_S 0.005 /* the pages' light copy of a match trajectory, s
                                         (the .mot files keep TOW_MATCH_SAMPLE_S) */
#define TOW_STUDY_ISOK_SPEED_M_S 0.1  /* the lab's isokinetic speed (VII-C.2), m/s */
#define TOW_STUDY_ISOK_START_M (-0.05) /* ... and start, m: the right muscle's path
                                          0.35 -> 0.25 m */

/* Where the curves a page draws of a muscle come from. */
typedef struct {
    double active_lo;               /* smallest l~ (fiber length / l0) where the active
                                       force-length curve is above zero; NAN if nowhere */
    double active_hi;               /* largest such l~; NAN if nowhere */
    int exc_step;                   /* 1: the excitation is a step function (or absent), the
                                       points are its steps; 0: samples of a smooth curve */
    int exc_count;                  /* points in exc_t_s / exc_u */
    double *exc_t_s;                /* times of the excitation as drawn, s (owned) */
    double *exc_u;                  /* its values there, 0..1 unclamped as defined (owned) */
} tow_study_shape;

/* One sensitivity sweep: the margin against the house muscle as one
 * parameter moves over the rules' range (or +-50 % without rules). */
typedef struct {
    tow_sweep_param param;          /* which parameter */
    const char *coupled;            /* what moves with it ("volume F0 l0 kept", "nothing
                                       else changed"; static) */
    int n;                          /* values run, TOW_STUDY_SWEEP_POINTS */
    double value[TOW_STUDY_SWEEP_POINTS];    /* the parameter, in tow_sweep_param_unit */
    double margin_m[TOW_STUDY_SWEEP_POINTS]; /* -x(1) against the house muscle there, m */
    double submitted;               /* the entry's own value, in tow_sweep_param_unit */
} tow_study_sweep;

/* The entry's own muscle in the lab's experiments (tournament conditions:
 * passive force off), the entry on the right (muscle 2, path 0.3 - x). */
typedef struct {
    int ok;                         /* 1 when every run below (and the house match) finished */
    tow_trajectory iso;             /* block held at x = 0, full excitation from t = 0, 1 s,
                                       samples every TOW_STUDY_CURVE_SAMPLE_S (owned) */
    tow_trajectory isok;            /* block from -0.05 m at +0.1 m/s, full excitation, 1 s
                                       (owned) */
    double iso_peak_N;              /* largest isometric tendon force, N (0 when none) */
    double iso_t90_s;               /* first time the isometric force reaches 90 % of its
                                       largest value in the run, s (NAN if never) */
    double isok_peak_N;             /* largest isokinetic tendon force, N (NAN if no run) */
    double isok_peak_time_s;        /* when, s (NAN if no run) */
    char iso_why[200];              /* why the isometric run made no force (the fiber beyond
                                       its force-length curve ...), or "" when it made some */
    char isok_why[200];             /* the same for the isokinetic run */
    double submitted_margin_m;      /* the entry as submitted against the house muscle: its
                                       pull in the study's house match (tow_match_pull_m), m;
                                       NAN without a house muscle */
    int sweep_count;                /* sweeps that ran (0 without a house muscle) */
    tow_study_sweep sweeps[TOW_STUDY_SWEEP_COUNT]; /* fiber length, then tendon slack */
} tow_study_body;

/* One match of a study: the entry on the left (muscle 1). */
typedef struct {
    const tow_bracket_entry *opponent; /* who it met (the house muscle or a field entry;
                                       not owned) */
    tow_study_shape opponent_shape; /* the opponent's curves as drawn (owned) */
    char mot_name[192];             /* a safe .mot file name for it: "vs-ID.mot" */
    tow_match_result result;        /* the match, as tow_match_play gives it (owned) */
} tow_study_match;

/* What a report shows about one entry. */
typedef struct {
    tow_study_shape shape;          /* its curves as drawn */
    int has_body;                   /* 1 when body below was computed */
    tow_study_body body;            /* its experiments and sweeps */
    int match_count;                /* matches: (house ? 1 : 0) + field_count */
    tow_study_match *matches;       /* the house muscle's first, then the field's in order
                                       (owned) */
} tow_study;

/* What to study. */
typedef struct {
    const tow_bracket_entry *house; /* the house muscle as the reference entry
                                       (tow_house_load), or NULL: no house match, no sweeps */
    const tow_bracket_entry *field; /* more opponents, played after the house muscle; NULL
                                       for none */
    int field_count;                /* their number */
    const tow_rules *rules;         /* the sweeps' ranges, or NULL (+-50 %) */
    int body;                       /* 1: run the body experiments and sweeps */
    int threads;                    /* worker threads for the matches (>= 1) */
    int with_trajectory;            /* 1: keep the matches' trajectories (1 ms samples, for
                                       .mot files; on the root process only under tow-mpi) */
    int trajectory_first_only;      /* with with_trajectory: only each entry's first match
                                       keeps its trajectory (the one the editor shows) */
} tow_study_options;

/* Study one entry: its shape, its body when opt->body, and its matches
 * against opt->house and opt->field in one batch of the match seam. Always
 * fills out (free with tow_study_free). 0, or -1 on memory failure (diag). */
int tow_study_entry(const tow_bracket_entry *entry, const tow_study_options *opt,
                    tow_study *out, tow_diag_list *diag);

/* Study entries[0..n) the same way, all their matches in one batch of the
 * seam (a competition's page: every entrant against the house muscle).
 * out[0..n) is always filled. 0, or -1 on memory failure (diag). */
int tow_study_entries(const tow_bracket_entry *entries, int n, const tow_study_options *opt,
                      tow_study *out, tow_diag_list *diag);

/* The shape alone (no simulation). 0, or -1 on memory failure. */
int tow_study_shape_of(const tow_muscle *m, tow_study_shape *out);

/* After the .mot files are written: thin every match's trajectory to the
 * pages' copy (TOW_STUDY_PAGE_SAMPLE_S). */
void tow_study_thin(tow_study *s);

void tow_study_free(tow_study *s);

/* The lab's VII-C experiments as the handout runs them, for the lab-report
 * draft: tow isometric and tow isokinetic with their defaults (the built-in
 * base muscle, passive force on, ratios 0.5 ... 8 and 0.5, 1, 2). Fills
 * both (free with tow_ratio_study_free, also after a failure). 0, or -1
 * (diag says why). */
int tow_study_lab_ratios(tow_ratio_study *iso, tow_ratio_study *isok, tow_diag_list *diag);
void tow_study_free_all(tow_study *s, int n);

/* ---- One edited entry tried at once (try.c): the live editor ---- */

/* One design variable as the editor shows it. */
typedef struct {
    tow_edit_var var;               /* which (its keyword: tow_edit_var_keyword) */
    double value;                   /* its value as the file writes it, in the file's unit
                                       (tow_try_var_unit); the model's when the file leaves
                                       it out */
    int in_file;                    /* 1: the muscle sets it itself (line below) */
    int line;                       /* its line in the file (0 when not in the file) */
    double slider_lo, slider_hi;    /* where a slider goes: the legal interval with half its
                                       width to spare each side, within a fixed search box
                                       (the box alone when no value is legal); widened to
                                       hold value. No rule: only where to look */
    int has_legal;                  /* 1: some value in the slider's range keeps every rule
                                       on the model's numbers with the others held */
    double legal_lo, legal_hi;      /* that interval (the one holding value, if legal) */
} tow_try_var;

/* The unit of a variable as the file writes it: "N", "m", "deg", "s". */
const char *tow_try_var_unit(tow_edit_var v);

/* What trying an entry found. */
typedef struct {
    int have_entry;                 /* 1: entry below holds the verdict */
    tow_entry entry;                /* the verdict, exactly `tow check`'s (owned) */
    int have_unruled;               /* 1: unruled below was loaded (entry was not built) */
    tow_entry unruled;              /* the same text built without rules, for the sliders of
                                       an illegal entry (owned) */
    int var_count;                  /* design variables below (0 when the text does not
                                       build even without rules) */
    tow_try_var vars[TOW_EDIT_VAR_COUNT];
    tow_exc_format exc_format;      /* the excitation as the file writes it: its format */
    int exc_line;                   /* its beginexcitation line (0: none) */
    int exc_count;                  /* its points */
    double *exc_t_s, *exc_u;        /* times (s) and values (owned) */
    int have_shape;                 /* 1: study.shape holds the entry's curves as drawn */
    tow_bracket_entry self;         /* the entry as the left entrant (id "you") */
    tow_bracket_entry *opponents;   /* the opponents in the order played: the chosen one
                                       first, then the others in their order (owned copy) */
    tow_study study;                /* its shape, and when legal its matches against every
                                       opponent (tow_study_entry), the first with its
                                       trajectory thinned to TOW_STUDY_PAGE_SAMPLE_S (owned) */
} tow_try;

/* How to try. */
typedef struct {
    const tow_rules *rules;         /* judge by these (required for the legal intervals) */
    const tow_bracket_entry *opponents; /* whom to meet, the house muscle first by custom */
    int opponent_count;             /* their number */
    int trajectory_of;              /* the opponent whose match is kept with its trajectory
                                       and comes first (an index; out of range: 0) */
    int threads;                    /* worker threads for the batch (>= 1) */
} tow_try_options;

/* Judge text as `tow check` does (name for messages; no #include) and,
 * when legal, play every opponent through the match seam (one batch, the
 * entry on the left), finding each design variable's legal interval.
 * Never stores anything. Always fills out (tow_try_free). 0, or -1 on
 * memory failure (diag). */
int tow_try_text(const char *name, const char *text, long length, const tow_try_options *opt,
                 tow_try *out, tow_diag_list *diag);
void tow_try_free(tow_try *t);

/* ---- Whom an entry meets outside a competition (opponents.c) ---- */

/* What tow_opponents_load loads. */
typedef struct {
    const char *house_path;         /* the house muscle's file (NULL: the default,
                                       tow_house_load) */
    const char *against;            /* a folder (its legal entrants, as a tournament scans
                                       it; the others left out) or one entry file, which
                                       must be legal; NULL: the house muscle alone */
    const tow_rules *rules;         /* judge them by these */
    const char *skip_path;          /* a folder's file that is this file (the one being
                                       edited) is left out; NULL: none */
    const char *skip_sha256;        /* so is one with these bytes (the entry studied, when
                                       it is one of the folder's); NULL: none */
    int max_count;                  /* the folder's entrants kept at most, in name order
                                       (0: all) */
} tow_opponents_options;

/* The opponents of `tow report` and of the editor: the house muscle, then
 * the folder's entrants or the one file. Must not move once loaded (list
 * points into it). */
typedef struct {
    int have_house;                 /* 1 once house below is loaded */
    char house_path[4096];          /* the house muscle's file */
    tow_muscle house_model;         /* its model (owned) */
    tow_bracket_entry house;        /* it as the reference entry */
    int have_field;                 /* 1: field below is loaded */
    tow_field field;                /* against as a folder (owned) */
    int have_single;                /* 1: single below is loaded */
    tow_entry single;               /* against as one file (owned) */
    int count;                      /* opponents in list */
    tow_bracket_entry *list;        /* the house muscle first, then the others (owned) */
} tow_opponents;

/* 0, or -1 with the reasons in diag (house muscle, folder or file unusable).
 * Always safe to free. */
int tow_opponents_load(const tow_opponents_options *opt, tow_opponents *out,
                       tow_diag_list *diag);
void tow_opponents_free(tow_opponents *o);

#endif
