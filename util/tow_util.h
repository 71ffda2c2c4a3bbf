/* tow_util.h - the small helpers every layer shares, each written once.
 *
 * The bottom layer of the project (with tow_diag.h): no physics, no rules,
 * no tournament. What lives here had grown copies in several folders; one
 * copy each now:
 *   strbuf.c   a growing string
 *   text.c     bytes made safe for JSON and terminals, exact number text
 *   file.c     bounded reads of regular files, SHA-256
 *   outdir.c   writes confined to an output folder: atomic, no symlink
 *              followed, a manifest of what a run made, numbered backups */
#ifndef TOW_UTIL_H
#define TOW_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <jansson.h>

#include "tow_diag.h"

/* ---- A growing string (strbuf.c) ---------------------------------------- */

/* NUL-terminated text that grows as it is written. After a failed
 * allocation every call is a no-op and tow_strbuf_finish returns NULL, so a
 * writer checks once, at the end. Start with {0}. */
typedef struct {
    char *data;                 /* the text (owned until tow_strbuf_finish) */
    size_t len;                 /* bytes used, without the NUL */
    size_t cap;                 /* bytes allocated */
    int failed;                 /* 1 after an allocation failure */
} tow_strbuf;

void tow_strbuf_add(tow_strbuf *b, const char *s, size_t n);
void tow_strbuf_puts(tow_strbuf *b, const char *s);
void tow_strbuf_printf(tow_strbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The text (caller frees; "" when nothing was written), or NULL after a failure. */
char *tow_strbuf_finish(tow_strbuf *b);
/* Drop the text without returning it. */
void tow_strbuf_free(tow_strbuf *b);

/* ---- JSON with every jansson result checked (json.c) -------------------------- */

/* The state of one document being built: set, append and the constructors
 * below record a failure (memory) instead of returning it, so a producer
 * builds the whole document and checks once, in tow_json_finish. */
typedef struct {
    int failed;                 /* 1 once any step failed; the document is then dropped */
} tow_json;

/* A JSON string from any bytes (file names, muscle names): cleaned by
 * tow_utf8_clean; null for NULL; NULL when out of memory. */
json_t *tow_json_str(const char *s);
/* The same keeping newlines and tabs (tow_utf8_clean_lines): a file's text. */
json_t *tow_json_text(const char *s);

/* A number; NaN and infinities (no value, no limit) become null, -0 becomes
 * 0. NULL when out of memory. */
json_t *tow_json_num(double v);

/* obj[key] = value, taking value's reference; a NULL obj or value, or a
 * failed set, marks b failed (and releases value). Returns value, or NULL. */
json_t *tow_json_set(tow_json *b, json_t *obj, const char *key, json_t *value);

/* Append value to arr, taking its reference; as tow_json_set. */
json_t *tow_json_append(tow_json *b, json_t *arr, json_t *value);

/* A new object or array; NULL (and b failed) when out of memory. */
json_t *tow_json_object(tow_json *b);
json_t *tow_json_array(tow_json *b);

/* root if nothing failed; otherwise releases root and returns NULL. */
json_t *tow_json_finish(tow_json *b, json_t *root);

/* tow_json_finish, then json_dumps with flags and release root: the text
 * (caller frees), or NULL if any step failed. */
char *tow_json_dump(tow_json *b, json_t *root, size_t flags);

/* ---- Text (text.c) ----------------------------------------------------------- */

/* The one cleaner for untrusted bytes (file names, muscle names, messages
 * quoting them, a file's text). Appends s to b as valid UTF-8 (an invalid
 * byte, such as a raw 0x80-0x9F, becomes U+FFFD) with every control a
 * terminal or a renderer acts on replaced by a visible '?': C0 (U+0000-
 * U+001F), DEL, C1 (U+0080-U+009F; U+009B is an 8-bit CSI) and the bidi
 * controls U+200E, U+200F, U+202A-U+202E, U+2066-U+2069. keep_lines 1
 * keeps '\n', '\t' and "\r\n" (a file's text shown in HTML); 0 makes one
 * line. */
void tow_strbuf_clean(tow_strbuf *b, const char *s, int keep_lines);

/* Does s (its first n bytes, or up to its NUL) hold a control the cleaner
 * replaces: C0 (tabs and newlines too), DEL, C1 as UTF-8 or as a raw byte,
 * a bidi control? The reader refuses such muscle names with it. */
int tow_text_has_control(const char *s, size_t n);

/* A fresh copy of s cleaned as one line (tow_strbuf_clean, keep_lines 0):
 * untrusted names can then go into JSON, HTML, logs and terminals. NULL
 * when out of memory. */
char *tow_utf8_clean(const char *s);

/* The same keeping newlines and tabs (keep_lines 1). NULL when out of memory. */
char *tow_utf8_clean_lines(const char *s);

/* s as HTML text or attribute value: cleaned keeping newlines and tabs
 * (harmless in HTML, and a file's lines stay lines), then & < > " '
 * escaped. Marks b failed when memory runs out. The one HTML escaper of
 * the pages (report/) and the server (server/). */
void tow_html_escape(tow_strbuf *b, const char *s);

/* Print one line to out: the formatted text cleaned as one line (no
 * control of any argument reaches the terminal or the log; a name cannot
 * start a line of its own) and '\n', in one write. Terminal messages put
 * file names in quotes: "'%s' does not play". */
void tow_print_line(FILE *out, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Write a number so that it reads back to the same double (the shortest
 * %.*g of 1 to 17 digits that does), and -0 as 0: a mirrored tie is 0, not
 * -0. Non-finite values as "nan", "inf", "-inf". Returns buf. */
char *tow_format_exact(char *buf, size_t size, double v);

/* The fewest digits (at least min_digits) that tell a and b apart, so a
 * message never says "0.04 > 0.04": writes both. */
void tow_format_pair(char *sa, char *sb, size_t size, double a, double b, int min_digits);

/* ---- Did you mean (suggest.c) ------------------------------------------------------- */

/* The edit distance of a and b: the fewest single-byte insertions,
 * deletions, replacements and swaps of two neighbours that turn one into
 * the other ("simualte" -> "simulate" is 1, "max_forse" -> "max_force" 1). */
int tow_edit_distance(const char *a, const char *b);

/* The nearest candidate to a word seen so far, for "did you mean X?". A
 * candidate counts only when it reads as a slip of the keyboard: at most 1
 * edit for a word of up to 4 characters, 2 up to 8, 3 beyond, and never the
 * word itself; the first of equally near ones is kept. Start with
 * tow_suggest_init, offer each known word to tow_suggest_consider; best is
 * then the suggestion or NULL. */
typedef struct {
    const char *word;           /* what the user typed (not owned) */
    const char *best;           /* the nearest candidate so far, or NULL (not owned) */
    int distance;               /* its edit distance from word, in edits */
} tow_suggestion;

void tow_suggest_init(tow_suggestion *s, const char *word);
void tow_suggest_consider(tow_suggestion *s, const char *candidate);

/* The same over an array of n candidates: the suggestion or NULL. */
const char *tow_suggest(const char *word, const char *const *candidates, size_t n);

/* ---- Files (file.c) -------------------------------------------------------------- */

/* Read a whole regular file, at most max_bytes. Opens without blocking (a
 * FIFO or a device is refused, never waited on), follows a symlink the user
 * named. *text is NUL-terminated (caller frees). Returns 0, or -1 with the
 * reason in err ("is a folder", "is a FIFO, not a file", "larger than ...",
 * the system's message). */
int tow_read_file(const char *path, long max_bytes, char **text, long *length, char *err,
                  size_t err_size);

/* SHA-256 of data as 64 lower-case hex digits and a NUL. */
#define TOW_SHA256_HEX_SIZE 65
void tow_sha256_hex(const void *data, size_t len, char hex[TOW_SHA256_HEX_SIZE]);

/* The last component of path: "subs" of "/home/ann/subs/" (trailing
 * slashes are not part of it), the whole of a path without '/'. A pointer
 * into path, its length in *len (may be NULL; then, for a path that does
 * not end in '/', the component is the NUL-terminated rest). NULL for NULL. */
const char *tow_path_file_name(const char *path, size_t *len);

/* SHA-256 of a whole file (read with tow_read_file's rules). 0 or -1. */
int tow_sha256_file(const char *path, long max_bytes, char hex[TOW_SHA256_HEX_SIZE]);

/* ---- Output folders (outdir.c) ------------------------------------------------------ */

/* An output folder opened once: every later write is relative to its file
 * descriptor, so a path component swapped for a symlink cannot redirect it,
 * and no name written may be a symlink (O_NOFOLLOW) or leave the folder
 * (names are single components). The folder keeps a manifest of the files
 * it wrote (tow_outdir_finish), so a later run removes only what an earlier
 * run made, never a file the user put there. */
typedef struct tow_outdir tow_outdir;

/* Open (creating one level when create is 1) the folder at path. The path
 * itself may be a symlink the user made (followed once, here); what is
 * opened is then fixed. NULL with the reason in diag. */
tow_outdir *tow_outdir_open(const char *path, int create, tow_diag_list *diag);

/* mkdir -p: make the folder path and every missing parent (mode 0777, less
 * the umask). 0 when path is a folder afterwards. -1 with errno:
 * ENAMETOOLONG when path has 4096 bytes or more; the errno of a mkdir that
 * failed, with that folder's path in failed (of size); or, when path exists
 * and is not a folder, ENOTDIR with failed "". */
int tow_make_dirs(const char *path, char *failed, size_t size);

/* A subfolder (one name, no '/'), created when missing; refused when the
 * name is a symlink or not a folder. Its writes are in the parent's manifest
 * as "name/file". NULL with the reason in diag. */
tow_outdir *tow_outdir_sub(tow_outdir *parent, const char *name, tow_diag_list *diag);

/* The path the folder was opened with ("out", "out/matches"), for messages. */
const char *tow_outdir_path(const tow_outdir *d);

/* Write data as name (one component) atomically: a temporary file in the
 * folder (O_EXCL, O_NOFOLLOW), fsync, rename over name, fsync the folder.
 * Readers see the old file or the whole new one. An existing name that is
 * a symlink or not a regular file is refused. Recorded in the manifest.
 * 0, or -1 with the reason in diag (then nothing changed). */
int tow_outdir_write(tow_outdir *d, const char *name, const void *data, size_t len,
                     tow_diag_list *diag);

/* Has this run written name (a manifest entry "name" or "sub/name")? */
int tow_outdir_wrote(const tow_outdir *d, const char *name);

/* For the top folder: remove the files that the previous run's manifest
 * lists and this run did not write again (in the folder and its
 * subfolders, only regular files, never through a symlink), remove
 * temporary files of a killed run of ours, then write the new manifest
 * (.tow-manifest) atomically. 0 or -1 (diag). */
int tow_outdir_finish(tow_outdir *d, tow_diag_list *diag);

/* Keep what the previous run made, even if this run does not write it
 * again: it stays in the new manifest and tow_outdir_finish leaves it.
 * For a folder that collects results of several runs (tow sweep: one file
 * per parameter). 0, or -1 when memory runs out. */
int tow_outdir_keep_earlier(tow_outdir *d);

/* Close (subfolders before their parent). NULL is allowed. */
void tow_outdir_close(tow_outdir *d);

/* Remove the temporaries a killed writer left in folder (".NAME.tmp.PID.N"
 * of tow_write_file and output folders, whose PID is no running process;
 * a live writer's are kept). How many were removed (0 if folder cannot be
 * read). */
int tow_remove_stale_temps(const char *folder);

/* The manifest's file name in an output folder. */
#define TOW_OUTDIR_MANIFEST ".tow-manifest"

/* ---- One file the user named (outdir.c) ------------------------------------------------ */

/* How a command treats a file it is about to replace. */
typedef enum {
    TOW_REPLACE_BACKUP = 0,     /* keep the old one as NAME.~N~ (numbered, as GNU cp
                                   --backup=numbered), unless its bytes are the same */
    TOW_REPLACE_FORCE,          /* replace it (the user said --force) */
    TOW_REPLACE_REFUSE          /* refuse: an error that says to use --force */
} tow_replace_policy;

/* Write data to path atomically (temporary file beside it, fsync, rename,
 * fsync the folder). An existing file is handled by policy; a numbered
 * backup is a hard link made before the rename, so the name exists at every
 * instant and nothing is lost. backup (may be NULL) receives the backup's
 * path or "". *unchanged (may be NULL) is set when the file already held
 * these bytes (then nothing is written). 0, or -1 with the reason in diag
 * and errno that of the failing call (ENOSPC: the disk is full). */
int tow_write_file(const char *path, const void *data, size_t len, tow_replace_policy policy,
                   char *backup, size_t backup_size, int *unchanged, tow_diag_list *diag);

/* Which of name's numbered backups (TOW_REPLACE_BACKUP) the file name file
 * is: 0 for name itself, N for name.~N~ (N >= 1), -1 for any other name. */
long tow_backup_number(const char *file, const char *name);

#endif
