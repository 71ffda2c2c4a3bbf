/* msl_internal.h - private interface between the .msl preprocessor
 * (msl_preproc.c) and the parser (msl_read.c). Not part of the engine API.
 *
 * The preprocessor turns the entry file and its #includes into one text of
 * lines, with an origin for every output line, so the parser can say
 * "entries/inc/common.msl:7" for a token that came from an included file. */
#ifndef TOW_MSL_INTERNAL_H
#define TOW_MSL_INTERNAL_H

#include "tow_diag.h"

/* Where one output line came from. */
typedef struct {
    int file;                   /* index into tow_msl_pp_out.files */
    int line;                   /* 1-based line in that file */
} tow_msl_origin;

typedef struct {
    char *text;                 /* output lines, each ended by '\n', NUL-terminated (owned) */
    long length;                /* bytes in text, without the NUL */
    int line_count;             /* output lines */
    tow_msl_origin *origin;     /* origin[i] for output line i (owned) */
    int file_count;             /* the entry (index 0) and every included file */
    char **files;               /* their display paths (owned) */
} tow_msl_pp_out;

/* Preprocess text (the contents of the file called name). Includes resolve
 * relative to the including file's folder, the entry's folder being
 * base_dir, and must stay inside base_dir's tree (NULL: includes refused).
 * Returns 0, or -1 after adding an error naming file:line to diag. out is
 * always safe to pass to tow_msl_pp_free. */
int tow_msl_preprocess(const char *name, const char *text, long length,
                       const char *base_dir, tow_msl_pp_out *out,
                       tow_diag_list *diag);

void tow_msl_pp_free(tow_msl_pp_out *out);

/* Reads a whole regular file of at most TOW_MSL_MAX_FILE_BYTES into a
 * NUL-terminated buffer (owned by the caller), with tow_read_file's rules.
 * Returns 0, or -1 with the reason in why. */
int tow_msl_read_text(const char *path, char **text, long *length, char *why, size_t why_size);

#endif
