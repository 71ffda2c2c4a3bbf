/* tow_entry.h - the one path from a file to a playable entry.
 *
 * Every command that takes a muscle file goes this way, and none repeats a
 * step of it (check, submit, tournament, league, design, sweep, serve,
 * simulate, the experiments):
 *
 *   load     the file's bytes: a regular file, bounded, never blocking
 *            (util/file.c); its SHA-256
 *   read     the reader (msl/msl_*.c): the parsed description; a UTF-8
 *            byte-order mark is skipped with a warning
 *   select   FILE.msl:NAME takes one muscle out of a whole model (Delp's
 *            leg, an arm); a file of several muscles without NAME lists them
 *   check    the rules (constraints/): every rule with value, limit,
 *            verdict, file and line
 *   build    the model builder (engine/model.c); anything it refuses is a
 *            violation of rule `model` with its file and line, so a file
 *            `tow check` calls legal always builds and plays
 *
 * and one verdict, tow_entry. The folder scanner decides, once for every
 * command, which files of a folder are entrants and why each other file that
 * looks like one is not; a field is a scanned folder loaded entry by entry.
 * The store keeps a submission the way `tow submit` and `tow serve` do. */
#ifndef TOW_ENTRY_H
#define TOW_ENTRY_H

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>
#include <time.h>

#include "tow.h"
#include "tow_rules.h"
#include "tow_util.h"

/* ---- One entry ------------------------------------------------------------ */

typedef struct {
    const tow_rules *rules;     /* judge by these; NULL: no rules (a SIMM muscle simulated
                                   as its file says: read, select and build only) */
} tow_entry_options;

typedef struct {
    char *spec;                 /* as given: "FILE" or "FILE:NAME" (owned) */
    char *path;                 /* the file (owned) */
    char *select;               /* NAME of FILE:NAME, or NULL (owned) */
    char *text;                 /* the bytes read, NUL-terminated: what was checked is what
                                   `tow submit` stores (owned; NULL when unreadable) */
    long bytes;                 /* their number */
    char sha256[TOW_SHA256_HEX_SIZE]; /* SHA-256 of the bytes ("" when unreadable) */
    tow_check_report report;    /* the verdict: valid, every rule, violations with rule id,
                                   file and line, warnings, derived quantities. Without
                                   rules: only reader and builder problems (rules "unreadable",
                                   "one_muscle", "model") */
    int written_out;            /* 1: text is the selected muscle of spec written as a file
                                   of its own, and the verdict is that text's
                                   (tow_entry_load_alone) */
    int built;                  /* 1: model holds the built muscle (report.valid) */
    tow_muscle model;           /* the immutable model, when built (owned) */
} tow_entry;

/* Split "FILE.msl:NAME" into the file and the muscle name. The part after
 * the last ':' is a name when the part before it ends in .msl (any letter
 * case) and the whole spec is not itself an existing file. Writes the file
 * to path (and NAME to name, "" when none). 0, or -1 when a buffer is too small. */
int tow_entry_split_spec(const char *spec, char *path, size_t path_size, char *name,
                         size_t name_size);

/* Load, read, select, check and build the entry at spec. Always fills out
 * (free it with tow_entry_free); the verdict is out->report (read_failed
 * for a file that cannot be read or parsed). Returns 0, or -1 when memory
 * ran out (then the verdict is not valid). */
int tow_entry_load(const char *spec, const tow_entry_options *opt, tow_entry *out);

/* The same for bytes already in memory (a design candidate, an upload).
 * name is used in messages; base_dir resolves #include (NULL refuses it;
 * an entry may not #include anyway when judged by rules); select may be NULL. */
int tow_entry_load_text(const char *name, const char *text, long length, const char *base_dir,
                        const char *select, const tow_entry_options *opt, tow_entry *out);

/* The entry as `tow submit` and `tow serve` store it: what is judged is
 * what is stored. For FILE (no :NAME) that is tow_entry_load. For
 * FILE.msl:NAME whose selection is legal, the selected muscle is written
 * as a file of its own (tow_entry_muscle_text), that text is judged by
 * the same pipeline under the name name (the stored file's, for messages),
 * and it must be legal and build the same muscle as the selection (else the
 * selection's verdict gets a one_muscle violation that says how to extract
 * the muscle by hand); out->text is then the text to store. An illegal selection keeps its own verdict. 0, or -1 when
 * memory ran out. */
int tow_entry_load_alone(const char *spec, const char *name, const tow_entry_options *opt,
                         tow_entry *out);

/* Muscle k of a parsed file as the text of a file of its own that builds
 * the same muscle: what it inherits from defaultmuscle written out, its
 * dynamic parameters declared, curves and excitation with their kinds and
 * points (numbers exact), named functions after it; attachment points,
 * display keywords and wrap objects left out. comment (may be NULL) opens
 * the file. Caller frees; NULL when a number has no text (inf, nan) or
 * memory runs out. (msl_write.c) */
char *tow_entry_muscle_text(const tow_msl_file *f, int k, const char *comment);

/* ---- New values of an entry's design variables (msl_edit.c) ---- */

/* The design variables the live editor (`tow edit`) moves, by their .msl
 * keywords, in the file's units. */
typedef enum {
    TOW_EDIT_MAX_FORCE = 0,             /* max_force, N */
    TOW_EDIT_OPTIMAL_FIBER_LENGTH,      /* optimal_fiber_length, m */
    TOW_EDIT_TENDON_SLACK_LENGTH,       /* tendon_slack_length, m */
    TOW_EDIT_PENNATION_ANGLE,           /* pennation_angle, degrees */
    TOW_EDIT_TIMESCALE,                 /* timescale = 1/vmax, s */
    TOW_EDIT_TAU_ACT,                   /* activation_timeconstant, s */
    TOW_EDIT_TAU_DEACT,                 /* deactivation_timeconstant, s */
    TOW_EDIT_VAR_COUNT
} tow_edit_var;

#define TOW_EDIT_MAX_POINTS 100000      /* most excitation points an edit may carry (the
                                           rules' excitation_points judges the rest) */

/* What to change: each variable with has[v], and the excitation. */
typedef struct {
    int has[TOW_EDIT_VAR_COUNT];        /* 1: set variable v to value[v] */
    double value[TOW_EDIT_VAR_COUNT];   /* the new values, in the file's units (above) */
    int has_excitation;                 /* 1: the excitation becomes the points below */
    tow_exc_format format;              /* its interpolation (excitation_format) */
    int exc_count;                      /* its points */
    double *exc_t_s;                    /* their times, s (owned) */
    double *exc_u;                      /* their values, 0..1 (owned) */
} tow_entry_edits;

/* The .msl keyword of v ("max_force"). */
const char *tow_edit_var_keyword(tow_edit_var v);
/* The editor's word for f ("step_function", "linear", "natural_cubic"), as
 * its page and the try JSON name a format; a file gets tow_msl_format_keyword's. */
const char *tow_edit_format_keyword(tow_exc_format f);
/* Parse a format word: a file's (tow_msl_format_parse, but gcv_spline) or
 * "step", "spline". 0 or -1. */
int tow_edit_format_parse(const char *word, tow_exc_format *out);

/* The edits from JSON: {"max_force": 400, ..., "excitation": {"format":
 * "linear", "points": [[t, u], ...]}}, every number finite. 0, or -1 with
 * what is wrong in err (then *ed is empty). */
int tow_entry_edits_from_json(const char *json, size_t len, tow_entry_edits *ed, char *err,
                              size_t err_size);
void tow_entry_edits_free(tow_entry_edits *ed);

/* text (a file of one muscle, name for messages) with the edits applied,
 * keeping every line whose value did not change as it was written: a
 * changed value is replaced on its own line (its comment kept), a value
 * the muscle does not set itself is added before endmuscle, a changed
 * excitation replaces its beginexcitation..endexcitation block (and the
 * word of its excitation_format line). Numbers are written exactly
 * (tow_format_exact). *out allocated (caller frees). 0, or -1 with the
 * reasons in diag (the text does not parse, several muscles, a value set
 * in a way that cannot be rewritten). */
int tow_entry_edit_text(const char *name, const char *text, long length,
                        const tow_entry_edits *ed, char **out, tow_diag_list *diag);

/* Move the built model out of the entry (the caller owns it then). 0, or -1
 * when the entry was not built. */
int tow_entry_take_model(tow_entry *e, tow_muscle *model);

void tow_entry_free(tow_entry *e);

/* Every error of the verdict as "file:line: rule: message" diagnostics. */
void tow_entry_errors(const tow_entry *e, tow_diag_list *diag);

/* The verdict as one JSON object: file, muscle, valid, readable, sha256,
 * bytes, violations [{rule, file, line, value, limit, unit, message}],
 * warnings [{file, line, message}], derived, rules (every rule with its
 * status). What `tow check --json` prints per entry and `tow serve`
 * answers. New reference; NULL when memory runs out. */
json_t *tow_entry_json(const tow_entry *e);

/* Do two built models describe the same muscle for the simulator: the
 * same activation law and parameters, the same points of every curve and
 * of the excitation (compared exactly), whatever their names, comments or
 * layout? (compare.c; the instructor's duplicate finder.) 1 or 0. */
int tow_entry_same_physics(const tow_muscle *a, const tow_muscle *b);

/* ---- Every muscle of a file (no rules) -------------------------------------- */

/* Read spec and build each of its muscles (the selected one for
 * FILE:NAME), as `tow simulate` uses a SIMM file with two muscles.
 * *models is allocated (tow_entry_free_models). Returns the number of
 * muscles, or -1 with the reasons in diag. Warnings go to diag either way. */
int tow_entry_load_models(const char *spec, tow_muscle **models, tow_diag_list *diag);
void tow_entry_free_models(tow_muscle *models, int count);

/* A file that must hold exactly one muscle (or FILE:NAME): the house
 * muscle, a design start, a sweep entry without rules. 0 or -1 (diag). */
int tow_entry_load_one(const char *spec, tow_muscle *model, tow_diag_list *diag);

/* ---- The folder scanner (scan.c) ------------------------------------------------ */

/* One file of a folder that looks like an entry (its name ends in .msl,
 * in any letter case). */
typedef struct {
    char *name;                 /* the file name in the folder (owned; any bytes) */
    char *path;                 /* folder/name (owned) */
    char *skip_reason;          /* why it is not an entrant (owned), NULL for an entrant */
} tow_scan_item;

typedef struct {
    int count;                  /* files that look like entries */
    tow_scan_item *items;       /* sorted by name, byte order (owned) */
    int entrant_count;          /* items without a skip reason */
} tow_scan;

/* The one set of rules for what in a folder is an entrant:
 *   - a name ending in .msl, .MSL or any other letter case of it;
 *   - not hidden (a name starting with '.' is listed, skipped);
 *   - a regular file (folders, FIFOs, devices, sockets are listed, skipped);
 *   - a symbolic link is followed only when its target stays inside the
 *     folder and is a regular file (else listed, skipped), as #include is
 *     confined;
 *   - not recursive.
 * (An entry that #includes another file is an entrant that breaks rule
 * `self_contained`: the pipeline says so, not the scanner.)
 * 0, or -1 when the folder cannot be read (diag). */
int tow_entry_scan(const char *dir, tow_scan *out, tow_diag_list *diag);
void tow_scan_free(tow_scan *s);

/* ---- A field: the entrants of a folder, loaded (field.c) ---------------------------- */

#define TOW_ENTRY_ID_MAX 64     /* entrant id buffer, bytes incl. NUL */

/* A file of the folder that does not play, with every reason. */
typedef struct {
    char id[TOW_ENTRY_ID_MAX];  /* sanitized id of the file name */
    char *file;                 /* file name as found (owned; any bytes) */
    int reason_count;
    char **reasons;             /* "file:line: rule: message" lines (owned) */
} tow_excluded;

/* One entrant that plays. */
typedef struct {
    char id[TOW_ENTRY_ID_MAX];  /* output-safe id: [A-Za-z0-9._-], never starting with '.',
                                   unique in the field; from the file name */
    tow_entry entry;            /* its verdict (valid) and built model */
} tow_field_entrant;

typedef struct {
    char *dir;                  /* the folder (owned) */
    int file_count;             /* files that looked like entries */
    int entrant_count;
    tow_field_entrant *entrants;/* in file-name order (owned; the array never moves after
                                   tow_field_load, so models can be shared by pointer) */
    int excluded_count;
    tow_excluded *excluded;     /* skipped and disqualified files, in file-name order (owned) */
} tow_field;

/* Called after each file is judged (progress); may be NULL. */
typedef void (*tow_field_progress)(const char *file, int index, int count, int plays, void *ctx);

/* Scan dir and load every entrant with opt (rules required). Files that are
 * skipped or break a rule are excluded with their reasons. 0, or -1 when
 * the folder cannot be read or memory runs out (diag). */
int tow_field_load(const char *dir, const tow_entry_options *opt, tow_field_progress progress,
                   void *ctx, tow_field *out, tow_diag_list *diag);
void tow_field_free(tow_field *f);

/* Entrant ids from file names: the stem without ".msl", every byte outside
 * [A-Za-z0-9._-] replaced by '_', leading dots replaced, at most
 * TOW_ENTRY_ID_MAX - 8 bytes (room for a "-N" suffix), "entry" if empty. */
void tow_entry_make_id(const char *file_name, char *id, size_t id_size);

/* Make ids unique in place, in time linear in n. An id without a clash
 * stays as it is. Of the entries that share an id, the first (in array
 * order) keeps it; each later one gets BASE-K (BASE: the id's first
 * TOW_ENTRY_ID_MAX - 13 bytes) with the smallest K >= 2 that is neither an
 * id of the input nor given to an earlier entry: "a", "a", "a-2" become
 * "a", "a-3", "a-2", since a file named a-2.msl keeps its own name. 0, or
 * -1 when memory runs out (then the ids may still clash). */
int tow_entry_unique_ids(char (*ids)[TOW_ENTRY_ID_MAX], int n);

/* ---- Names that look alike (lookalike.c) ---------------------------------------------- */

/* Which of n names look alike: the same skeleton under Unicode TR39 (ICU's
 * uspoof; "аlice" with a Cyrillic а and "alice", "paypa1" and "paypal")
 * while their bytes differ. group[i] is the index of the first name of
 * name i's group, -1 when it looks like no other name; equal names alone
 * make no group. Returns the number of groups, or -1 when ICU or memory
 * fails (then every group[i] is -1). */
int tow_entry_lookalikes(const char *const *names, int n, int *group);

/* The same as notes: one warning per group, "WHAT 'a' (who[i]), 'b' (...)
 * look alike ...", each different name once, cleaned (tow_strbuf_clean);
 * who (may be NULL) says whose each name is. The number of groups, or -1. */
int tow_entry_lookalike_notes(const char *what, const char *const *names,
                              const char *const *who, int n, tow_diag_list *notes);

/* Notes on a loaded field: file names (entrants and excluded files) that
 * look alike, then muscle names of entrants that do, each with its id.
 * What `tow tournament` and `tow league` print and add to bracket.txt.
 * The number of groups, or -1. */
int tow_field_lookalikes(const tow_field *f, tow_diag_list *notes);

/* ---- The submission store (store.c) ---------------------------------------------------- */

#define TOW_STORE_NAME_MAX 100  /* longest submission name, without .msl */

/* Is name a valid submission name: 1 to TOW_STORE_NAME_MAX characters of
 * letters, digits, '_', '-', '.', not starting with '.'? */
int tow_store_name_valid(const char *name);

/* A submission name from a file name: its last component without .msl,
 * other bytes replaced by '_', a leading '.' replaced. 0, or -1 when empty
 * or too long. */
int tow_store_name_from_file(const char *file, char *name, size_t size);

typedef struct {
    char path[4200];            /* DIR/NAME.msl */
    char backup[4300];          /* DIR/NAME.msl.~N~ when an earlier version was kept, else "" */
    int unchanged;              /* 1: the same bytes were already stored; nothing written */
    int disk_full;              /* 1: the store failed because the disk or the user's quota
                                   is full (ENOSPC, EDQUOT); nothing changed */
} tow_store_result;

/* Store the bytes of a checked entry as dir/NAME.msl: atomic (temporary
 * file, fsync, rename, folder fsync), an earlier different version kept as
 * NAME.msl.~N~, under an exclusive lock of the name (flock of the hidden
 * dir/.NAME.msl.lock), so concurrent stores of one name lose nothing. The caller has judged the entry (tow_entry_load_text of
 * these very bytes). 0, or -1 with the reason in diag (nothing changed). */
int tow_store_submission(const char *dir, const char *name, const char *text, long length,
                         tow_store_result *out, tow_diag_list *diag);

/* What `tow submit` did with one entry (tow_submit). */
typedef struct {
    tow_entry entry;            /* the entry as judged: its verdict, text, bytes and SHA-256
                                   (owned: tow_submission_free) */
    tow_store_result stored;    /* where it went; meaningful when status is 0 */
    const char *outcome;        /* "stored", "unchanged", "refused" (breaks a rule),
                                   "unreadable" or "failed" (the store failed); static text */
    int status;                 /* the exit status it means: 0 stored or already stored
                                   unchanged, 1 refused, 2 unreadable or failed */
} tow_submission;

/* Submit the entry at spec ("FILE" or "FILE.msl:MUSCLE") to the store
 * folder dir under name (tow_store_name_valid): read once and judged by
 * rules as the file NAME.msl (tow_entry_load_alone: for FILE.msl:MUSCLE,
 * the muscle written as a file of its own), and only when legal stored
 * (tow_store_submission, whose failure reasons go to diag). Always fills
 * out (free it with tow_submission_free). 0, or -1 when memory ran out. */
int tow_submit(const char *spec, const char *dir, const char *name, const tow_rules *rules,
               tow_submission *out, tow_diag_list *diag);
void tow_submission_free(tow_submission *s);

/* ---- Reading the store: the only code that knows its file names ---- */

#define TOW_STORE_CURRENT 0     /* the version number of the current entry */

/* One stored version of a submission. */
typedef struct {
    long number;                /* TOW_STORE_CURRENT for the current entry; N >= 1 for the
                                   N-th version kept (1 the oldest) */
    char file[TOW_STORE_NAME_MAX + 32]; /* its file name in the folder (for pages and logs;
                                   only the store builds or parses it) */
    time_t stored;              /* when it was stored (the file's modification time), s */
    long stored_ns;             /* the nanoseconds of that time (0 to 999,999,999) */
    unsigned long inode;        /* its inode number: with file, bytes and the time, what
                                   tells a reader the file is the one it saw before */
    long bytes;                 /* its size */
} tow_store_version;

/* The versions of name in dir in the order they were stored: the kept ones
 * oldest first, then the current entry (the last stored) when there is one.
 * Only regular files count (a symbolic link or folder of such a name is not
 * a version). *out is allocated (free it); returns the count (0: nothing
 * stored), or -1 with the reason in diag (folder unreadable, out of memory). */
int tow_store_versions(const char *dir, const char *name, tow_store_version **out,
                       tow_diag_list *diag);

/* A page of name's versions, for a reader that shows the newest first:
 * of the versions in tow_store_versions' order, the limit (>= 0) that come
 * offset from the newest on, still in that order (oldest of the page
 * first). Only these are looked at (stat), so a page costs one read of the
 * folder however many versions there are; *total (may be NULL) is the
 * number of all of them. *current (may be NULL) is the current entry from
 * that same read, whichever page this is (number -1: none stored), so a
 * later page need not list the folder again to show it. The count on the
 * page, or -1 (diag). */
int tow_store_versions_page(const char *dir, const char *name, int offset, int limit,
                            tow_store_version **out, int *total, tow_store_version *current,
                            tow_diag_list *diag);

/* The folder, under dir, where tow_store_archive moves old versions. */
#define TOW_STORE_ARCHIVE "archive"

/* A per-student quota: when name has more than keep versions in dir (the
 * current entry and the kept ones), the oldest kept ones are moved (never
 * deleted, never replacing a file) into dir/archive/ (TOW_STORE_ARCHIVE,
 * made when needed; the tournament never reads it, and the instructor may
 * delete it) until keep are left, under the name's lock. keep >= 2 (the
 * newest kept version stays, so the numbering goes on); 0 means no quota.
 * The number moved, or -1 with the reason in diag (disk_full set when the
 * disk is full). */
int tow_store_archive(const char *dir, const char *name, int keep, int *disk_full,
                      tow_diag_list *diag);

/* The bytes of version number (TOW_STORE_CURRENT, or N) of name in dir, at
 * most TOW_MSL_MAX_FILE_BYTES, NUL-terminated in *text (free it), their
 * number in *length. 0, or -1 with the reason in diag (no such version, not
 * a regular file, unreadable); *text is NULL then. */
int tow_store_read(const char *dir, const char *name, long number, char **text, long *length,
                   tow_diag_list *diag);

/* Which version of name the file name file in a store folder is:
 * TOW_STORE_CURRENT, N for a kept one, -1 when it is not one of name's. */
long tow_store_version_of(const char *file, const char *name);

/* The current entry's file name, NAME.msl: what the messages about a
 * submission call it (the label tow_entry_load_text gets). 0, or -1 when
 * size is too small. */
int tow_store_label(const char *name, char *buf, size_t size);

/* ---- `tow check` over files and folders (check_run.c) -------------------------------------- */

/* The report as text: the verdict line, each violation and warning as
 * "file:line: message", then (when detailed) every rule and the derived
 * values. The one text form of a check (tow check, tow submit, tow report). */
void tow_check_report_text(FILE *out, const tow_check_report *r, int detailed);

typedef struct {
    tow_entry *entries;         /* the entries judged, in order (owned) */
    int count;
    tow_scan_item *skipped;     /* files of the folders that are not entrants (owned) */
    int skipped_count;
    int any_unreadable;         /* some entry could not be read */
    int any_illegal;            /* some entry breaks a rule (or could not be read) */
    char **specs;               /* every entry spec collected, in order (owned) */
    int spec_count, spec_capacity;
} tow_check_run;

#define TOW_CHECK_RUN_MEMORY (-1)       /* out of memory collecting the arguments */
#define TOW_CHECK_RUN_SCAN (-2)         /* a folder cannot be read (diag) */
#define TOW_CHECK_RUN_EMPTY (-3)        /* a folder holds no .msl file */
#define TOW_CHECK_RUN_ENTRY_MEMORY (-4) /* out of memory judging an entry */

/* Judge args[0 .. n-1]: each a file (FILE or FILE:NAME, a missing one is
 * reported unreadable) or a folder, which stands for the entrants the
 * tournament's scanner finds in it (in name order; the files it skips are
 * listed with their reasons). Stops at the first argument that fails:
 * 0, or a code above with *bad naming the argument (or the entry). Free run
 * in every case. */
int tow_check_run_args(tow_check_run *run, char *const *args, int n, const tow_rules *rules,
                       const char **bad, tow_diag_list *diag);
void tow_check_run_free(tow_check_run *run);

/* What `tow check` prints: the rules' path, each entry's report (detailed
 * unless summary), the skipped files, and the table when several. */
void tow_check_run_text(FILE *out, const tow_check_run *run, const char *rules_path, int summary);

/* The verdicts as a JSON array (caller frees; NULL when out of memory):
 * tow_entry_json per entry, then {file, valid, entrant, skipped} per skipped file. */
char *tow_check_run_json(const tow_check_run *run);

#endif
